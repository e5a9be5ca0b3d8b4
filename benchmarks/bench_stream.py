"""Benchmark of the streamed peaks: the observer's cost against the plain recording loop.

Both runs integrate the same chain (steel:PTFE 1:1 dimer, gravity, the striker's
impact, event refinement on as in :func:`lwa.chain.simulate`) from the same state with
the same dt, and record the same columns (the particles of sensors n/3 and 2n/3,
:func:`lwa.chain.record.sensor_particles`): ``plain`` is
:func:`lwa.chain.kernels.run_block_columns`, ``stream`` is
:func:`lwa.chain.stream.run_block_stream` (the same loop with the observer of every
bead after each sample). Samples every step (the observer's worst case: the default of
``simulate(record_beads=...)`` on short runs) and every 10 steps. Figures: time per
step of each, and their ratio; thread CPU time, best of ``--repeat`` interleaved
rounds after a warm-up (compilation excluded). Only the ratios are meaningful; the
load is stated.

Usage::

    python benchmarks/bench_stream.py [--repeat 5] [--json out.json]
        [--markdown benchmarks/RESULTS_stream.md]
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from _common import machine, write_results  # noqa: E402

from lwa.chain import hertz_chain  # noqa: E402
from lwa.chain.kernels import (  # noqa: E402
    accelerations,
    law_kind,
    method_coefficients,
    overlap_signs,
    run_block_columns,
)
from lwa.chain.record import sensor_particles  # noqa: E402
from lwa.chain.simulate import EVENT_LOOKAHEAD, EVENT_TAIL, auto_timestep  # noqa: E402
from lwa.chain.statics import static_state  # noqa: E402
from lwa.chain.stream import StreamState, run_block_stream  # noqa: E402

__all__ = ["main"]


def _runner(ch, method, every, steps, stream):
    """``prepare(warm)``: the arrays of a run of ``steps`` steps sampled every ``every``
    from the impact, and a function that runs it."""
    st = static_state(ch)
    n = ch.n_beads
    m = np.ascontiguousarray(ch.masses, float)
    inv = 1.0 / m
    A = np.ascontiguousarray(ch.stiffness, float)
    f = np.ascontiguousarray(ch.external_forces, float)
    k = float(ch.exponent)
    kind = law_kind(k)
    kicks, drifts = method_coefficients(method)
    dt = auto_timestep(ch, 1.37, method=method)
    cols = sensor_particles([max(1, n // 3), max(2, 2 * n // 3)], n)
    ns = steps // every

    def prepare(warm=False):
        """The arrays of one run (allocated outside the timing), and the run."""
        u = st.displacements.copy()
        v = np.zeros(n + 1)
        v[0] = 1.37
        a = accelerations(u, A, k, kind, inv, f)
        sgn = np.zeros(n + 1, np.bool_)
        overlap_signs(u, sgn)
        pend = np.zeros(n + 1, np.int64)
        plist = np.zeros(n + 1, np.int64)
        state = np.zeros(4, np.int64)
        rows = 2 if warm else ns + 1
        out_u = np.empty((rows, cols.size))
        out_v = np.empty((rows, cols.size))
        out_E = np.empty(rows)
        nsamp = 1 if warm else ns
        head = (u, v, a, m, A, inv, f, k, kind, dt, kicks, drifts, nsamp, every, cols)
        ev = (sgn, pend, plist, state, 16, 1.37e-3, EVENT_LOOKAHEAD, EVENT_TAIL, 0)
        if stream:
            obs = StreamState(ch, st.forces)
            obs.observe(u, v)
            args = (*head, out_u, out_v, out_E, 1, *ev, u, v, *obs.observer_args())
            return lambda: run_block_stream(*args)
        args = (*head, out_u, out_v, out_E, 1, *ev)
        return lambda: run_block_columns(*args)

    return prepare


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--json")
    ap.add_argument("--markdown")
    args = ap.parse_args(argv)
    info = machine()
    rows = []
    for beads, steps in ((1000, 4000), (100000, 100)):
        ch = hertz_chain("steel:ptfe", cell="1:1", beads=beads)
        for method in ("bm4", "verlet"):
            for every in (1, 10):
                fns = {
                    "plain": _runner(ch, method, every, steps, False),
                    "stream": _runner(ch, method, every, steps, True),
                }
                for fn in fns.values():
                    fn(warm=True)()
                best = dict.fromkeys(fns, math.inf)
                for _ in range(args.repeat):
                    for name, fn in fns.items():
                        go = fn()
                        t0 = time.thread_time()
                        go()
                        best[name] = min(best[name], time.thread_time() - t0)
                rows.append(
                    {
                        "beads": beads,
                        "method": method,
                        "every": every,
                        "steps": steps,
                        "plain_s_per_step": best["plain"] / steps,
                        "stream_s_per_step": best["stream"] / steps,
                        "ratio": best["stream"] / best["plain"],
                    }
                )
                print(rows[-1], file=sys.stderr, flush=True)
    end = machine()["load_1_5_15"]
    lines = [
        "# Streamed peaks: observer cost (generated by benchmarks/bench_stream.py)",
        "",
        f"Machine: {info['nproc']} cores, {info['cpu']}; Python {info['python']}. Load "
        f"average (1/5/15 min) at start {info['load_1_5_15']}, at end {end}. Thread CPU "
        f"time, best of {args.repeat} interleaved rounds; ratios are taken within this run.",
        "",
        "Steel:PTFE 1:1 dimer with gravity, striker impact, event refinement on; both loops "
        "record the particles of sensors n/3 and 2n/3; `stream` adds the observer of every "
        "bead after each sample (lwa.chain.stream).",
        "",
        "| beads | method | sample every (steps) | steps | plain (s/step) | stream (s/step) "
        "| stream / plain |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['beads']} | {r['method']} | {r['every']} | {r['steps']} | "
            f"{r['plain_s_per_step']:.3g} | {r['stream_s_per_step']:.3g} | {r['ratio']:.2f} |"
        )
    lines.append("")
    res = {"machine": info, "load_end": end, "rows": rows}
    write_results(res, "\n".join(lines) + "\n", args.json, args.markdown)
    return res


if __name__ == "__main__":
    main()
