"""Cost of a damped run against the elastic one at the same time step (1000 beads).

A struck steel chain (1.37 m/s, no gravity, no wall), 1 ms, one dt for every run: the
elastic default (bm4, T_min / 60), a sample every 10 us. Timed: the integration wall
time of the elastic run (bm4) and of each dissipative law (RK4 with located events) and
the CPU time of the whole ``simulate`` call (less sensitive to a loaded machine),
interleaved over the repetitions so that a change of load falls on all alike. Reported:
the best of the repetitions and its ratio to the elastic run at the same dt, and the
median of the ratios to the elastic run of the same repetition.

Usage: ``python benchmarks/bench_chain_damped.py [--repeat 3] [--json OUT.json]
[--markdown OUT.md]``
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from _common import machine, write_results  # noqa: E402

LAWS = [
    None,
    "viscoelastic:tau=1e-7",
    "dashpot:gamma=0.5",
    "hunt-crossley:alpha=0.1",
    "power:gamma=5,alpha=1.75",
    "tsuji:eta=0.05",
]


def main(argv=None) -> int:
    """Run the benchmark; print (and optionally write) the table."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--beads", type=int, default=1000)
    p.add_argument("--json", default=None)
    p.add_argument("--markdown", default=None)
    args = p.parse_args(argv)
    from lwa.chain import Record, hertz_chain, simulate
    from lwa.chain.simulate import auto_timestep

    ch = hertz_chain("steel", beads=args.beads, wall=False, gravity=False)
    dt = auto_timestep(ch, 1.37)
    kw = {"t_end": 1e-3, "dt": dt, "record": Record(interval=1e-5), "energy_tolerance": 1.0}
    for law in LAWS:  # compile / load the kernels
        simulate(ch, 1.37, t_end=2e-5, dt=dt, damping=law, energy_tolerance=1.0)
    wall = {str(law): [] for law in LAWS}
    cpu = {str(law): [] for law in LAWS}
    windows = {}
    loads = []
    for _ in range(args.repeat):
        for law in LAWS:
            loads.append(os.getloadavg()[0])
            c0 = time.thread_time()
            r = simulate(ch, 1.37, damping=law, **kw)
            cpu[str(law)].append(time.thread_time() - c0)
            wall[str(law)].append(r.wall_time)
            windows[str(law)] = r.parameters.get("refined_windows", "")
    best = {law: min(t) for law, t in wall.items()}
    base_w = np.array(wall["None"])
    base_c = np.array(cpu["None"])
    rows = []
    for law in wall:
        w = np.array(wall[law])
        c = np.array(cpu[law])
        rows.append(
            f"| {law} | {w.min() * 1e3:.1f} | {w.min() / base_w.min():.2f} | "
            f"{np.median(w / base_w):.2f} | {c.min() * 1e3:.1f} | {np.median(c / base_c):.2f} "
            f"| {windows[law]} |"
        )
    m = machine()
    text = "\n".join(
        [
            f"# Damped against elastic at equal dt ({args.beads} beads, 1 ms, dt = {dt:.3g} s)",
            "",
            f"Machine: {m['cpu']}, {m['nproc']} cores, load {min(loads):.1f}-{max(loads):.1f}.",
            "",
            f"| law | integration (ms, best of {args.repeat}) | / elastic (best) | "
            "/ elastic (median of the same repetition) | CPU of the call (ms, best) | "
            "CPU / elastic (median) | refined windows |",
            "|---|---|---|---|---|---|---|",
            *rows,
            "",
        ]
    )
    write_results(
        {"best_s": best, "wall_s": wall, "cpu_s": cpu, "dt_s": dt, "machine": m},
        text,
        args.json,
        args.markdown,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
