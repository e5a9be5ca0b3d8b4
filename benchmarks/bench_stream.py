"""Benchmark of the streamed peaks: the observer's cost against the plain recording loop.

Both runs integrate the same chain (steel:PTFE 1:1 dimer, gravity, the striker's
impact, event refinement on as in :func:`lwa.chain.simulate`) from the same state with
the same dt, and record the same columns (the particles of sensors n/3 and 2n/3,
:func:`lwa.chain.record.sensor_particles`): ``plain`` is
:func:`lwa.chain.kernels.run_block_columns`, ``stream`` is
:func:`lwa.chain.stream.run_block_stream` (the same loop with the observer of every
bead after each sample). Samples every step (the observer's worst case: the default of
``simulate(record=Record(beads=...))`` on short runs) and every 10 steps. Figures: time per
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
        head = ((u, v, a), (m, A, inv, f), (k, kind), (kicks, drifts), dt, nsamp, every)
        rec = (cols, out_u, out_v, out_E)
        evs = (sgn, pend, plist, state)
        cfg = (16, 1.37e-3, EVENT_LOOKAHEAD, EVENT_TAIL, 0)
        if stream:
            obs = StreamState(ch, st.forces, every * dt)
            obs.observe(u, v)
            args = (*head, rec, 1, evs, cfg, (u, v), obs.observer_args())
            return lambda: run_block_stream(*args)
        args = (*head, rec, 1, evs, cfg)
        return lambda: run_block_columns(*args)

    return prepare


def _memory_case(beads: int) -> dict:
    """Every bead's peak, from a full record (``bead_peaks``) and streamed with only the
    sensors recorded, on the same sample grid: peak traced memory (tracemalloc: numpy's
    arrays included) and wall time of each, and their largest relative difference."""
    import dataclasses
    import tracemalloc

    from lwa.chain import Record, StreamPeaks, default_t_end, simulate
    from lwa.measure.sensors import bead_peaks

    ch = hertz_chain("steel:ptfe", cell="1:1", beads=beads)
    t_end = 1.5 * default_t_end(ch, 1.37)
    out = {"beads": beads}
    small = hertz_chain("steel:ptfe", cell="1:1", beads=20)  # compile outside the tracing
    for rb, obs in ((None, ()), ([5, 10], (StreamPeaks(),))):
        rec = Record(interval=1e-6, beads=rb)
        simulate(small, 1.37, t_end=1e-5, record=rec, observers=obs, progress=False)
    grid = None
    for name in ("full", "stream"):
        tracemalloc.start()
        t0 = time.perf_counter()
        if name == "full":
            r = simulate(ch, 1.37, t_end=t_end, progress=False)
            grid = r.parameters["sample_interval_s"]
            p = bead_peaks(dataclasses.replace(r, streamed=None))
            times, forces = p.times, p.forces
        else:
            sens = [beads // 3, 2 * beads // 3]
            r = simulate(
                ch, 1.37, t_end=t_end, record=Record(interval=grid, beads=sens),
                observers=[StreamPeaks()], progress=False,
            )  # fmt: skip
            times, forces = r.streamed.times, r.streamed.forces
        out[f"{name}_s"] = time.perf_counter() - t0
        out[f"{name}_peak_MB"] = tracemalloc.get_traced_memory()[1] / 1e6
        tracemalloc.stop()
        out[f"{name}_samples"] = int(r.t.size)
        out[f"{name}_times"], out[f"{name}_forces"] = times, forces
        del r
    out["max_rel_time"] = float(
        np.max(np.abs(out["stream_times"] - out["full_times"]) / out["full_times"])
    )
    out["max_rel_force"] = float(
        np.max(np.abs(out["stream_forces"] - out["full_forces"]) / out["full_forces"])
    )
    for key in ("full_times", "full_forces", "stream_times", "stream_forces"):
        del out[key]
    return out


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
    mem = [_memory_case(b) for b in (300, 1000)]
    for r in mem:
        print(r, file=sys.stderr, flush=True)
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
    lines += [
        "",
        "## Every bead's peak: full record against streamed with the sensors recorded",
        "",
        "Same chain, `t_end` = 1.5 default duration (the reflection included), the same "
        "sample grid (that of the full record's default); `full`: `simulate` then "
        "`bead_peaks` of every bead on the record; `stream`: `simulate(record=Record(beads=[n/3, "
        "2n/3]), observers=[StreamPeaks()])`. Peak memory traced by tracemalloc (numpy arrays "
        "included) during the run and the measurement; wall time.",
        "",
        "| beads | samples | full: peak memory (MB) | stream: peak memory (MB) | full (s) "
        "| stream (s) | max rel. difference time / force |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in mem:
        lines.append(
            f"| {r['beads']} | {r['full_samples']} | {r['full_peak_MB']:.1f} | "
            f"{r['stream_peak_MB']:.1f} | {r['full_s']:.2f} | {r['stream_s']:.2f} | "
            f"{r['max_rel_time']:.1e} / {r['max_rel_force']:.1e} |"
        )
    lines.append("")
    res = {"machine": info, "load_end": end, "rows": rows, "memory": mem}
    write_results(res, "\n".join(lines) + "\n", args.json, args.markdown)
    return res


if __name__ == "__main__":
    main()
