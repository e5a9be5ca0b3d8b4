"""Benchmark of the chain solver: kernels, event refinement and the simulate() path.

Every figure is a ratio against a baseline measured in the same run, on the same
chain (steel:PTFE 1:1 dimer, no gravity) and dt:

* ``numpy``: a plain vectorised-numpy velocity Verlet (the baseline of issue 12);
* ``fused loop``: a minimal fused single-pass leapfrog written in numba in this
  file (no event test, no energy, no recording): the per-bead ceiling;
* ``old``: the kernels as they were before the fused rewrite, kept verbatim in
  ``benchmarks/_old_kernels.py`` (whole-chain event refinement with copies).

Units: "bead-steps/s" = force evaluations of one bead per second (a step of a
method with s force evaluations on n+1 particles counts s (n+1)). Timings are the
best of ``--repeat`` runs after a warm-up (compilation excluded); the kernel and event
sections take thread CPU time (``time.thread_time``: time spent descheduled on a shared
machine does not count), and the event-cost runs with and without refinement alternate
(``5 x --repeat`` rounds of runs 5x shorter).

Usage::

    python benchmarks/bench_chain.py [--repeat 3] [--quick] [--json out.json]
        [--markdown benchmarks/RESULTS_chain.md]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
from numba import njit

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import _old_kernels as old  # noqa: E402
from _common import machine, write_results  # noqa: E402

from lwa.chain import BeadKick, Record, hertz_chain, simulate  # noqa: E402
from lwa.chain.kernels import (  # noqa: E402
    accelerations,
    advance,
    law_kind,
    method_coefficients,
    overlap_signs,
)
from lwa.chain.simulate import auto_timestep  # noqa: E402
from lwa.chain.statics import static_state  # noqa: E402

__all__ = ["main"]


# --- baselines -------------------------------------------------------------------------


@njit(cache=False)
def fused_loop(u, v, a, A, inv_m, fext, h, nsteps):  # pragma: no cover - compiled
    """Minimal fused leapfrog (k = 3/2): the per-bead ceiling the kernels are held to.

    Without external forces (the benchmark chain has none) it does not read ``fext``,
    as the library's kernel does not either (``fused_pass_free``)."""
    if np.any(fext != 0.0):
        _fused_loop_ext(u, v, a, A, inv_m, fext, h, nsteps)
        return
    n1 = u.size
    hh = 0.5 * h
    for j in range(n1):
        v[j] += hh * a[j]
    for s in range(nsteps):
        kick = hh if s == nsteps - 1 else h
        u0 = u[0] + h * v[0]
        u[0] = u0
        fa = 0.0
        for j in range(n1 - 1):
            u1 = u[j + 1] + h * v[j + 1]
            u[j + 1] = u1
            d = max(u0 - u1, 0.0)
            f = A[j] * d * math.sqrt(d)
            v[j] += kick * ((fa - f) * inv_m[j])
            fa = f
            u0 = u1
        j = n1 - 1
        d = max(u0, 0.0)
        f = A[j] * d * math.sqrt(d)
        v[j] += kick * ((fa - f) * inv_m[j])


@njit(cache=False)
def _fused_loop_ext(u, v, a, A, inv_m, fext, h, nsteps):  # pragma: no cover - compiled
    n1 = u.size
    hh = 0.5 * h
    for j in range(n1):
        v[j] += hh * a[j]
    for s in range(nsteps):
        kick = hh if s == nsteps - 1 else h
        u0 = u[0] + h * v[0]
        u[0] = u0
        fa = 0.0
        for j in range(n1 - 1):
            u1 = u[j + 1] + h * v[j + 1]
            u[j + 1] = u1
            d = max(u0 - u1, 0.0)
            f = A[j] * d * math.sqrt(d)
            v[j] += kick * ((fa - f + fext[j]) * inv_m[j])
            fa = f
            u0 = u1
        j = n1 - 1
        d = max(u0, 0.0)
        f = A[j] * d * math.sqrt(d)
        v[j] += kick * ((fa - f + fext[j]) * inv_m[j])


def numpy_verlet(u, v, A, inv_m, fext, h, nsteps):
    """Plain vectorised-numpy velocity Verlet (k = 3/2)."""

    def acc(u):
        d = np.maximum(u - np.append(u[1:], 0.0), 0.0)
        F = A * d * np.sqrt(d)
        a = fext - F
        a[1:] += F[:-1]
        return a * inv_m

    a = acc(u)
    for _ in range(nsteps):
        v += 0.5 * h * a
        u += h * v
        a = acc(u)
        v += 0.5 * h * a
    return u, v


# --- set-ups ---------------------------------------------------------------------------


def _chain(n, quiet=False):
    """The benchmark chain. ``quiet``: precompressed, small-amplitude motion, so that no
    contact opens or closes (the no-event case)."""
    if quiet:
        return hertz_chain(
            "steel:ptfe", cell="1:1", beads=n, gravity=False, precompression=5.0, striker=None
        )
    return hertz_chain("steel:ptfe", cell="1:1", beads=n, gravity=False)


def _state(ch, quiet=False):
    u = static_state(ch).displacements.copy()
    v = np.zeros(ch.n_beads + 1)
    if quiet:
        v[1::2] = 1e-4  # small relative motion: contacts stay closed
    else:
        v[0] = 1.37
    return u, v


def _best(fn, repeat, clock=time.perf_counter):
    """Best time of ``repeat`` runs after a warm-up (wall clock unless told)."""
    return _best_of({"t": fn}, repeat, clock)["t"]


def _cpu(fn, repeat):
    """:func:`_best` in thread CPU time (``time.thread_time``: time spent descheduled on a
    shared machine does not count); the kernel and event sections use it."""
    return _best(fn, repeat, time.thread_time)


def _best_of(fns, repeat, clock=time.thread_time):
    """Best time of each of ``fns`` (name -> run), the runs interleaved (one of each per
    round) so that a ratio compares runs made at the same time."""
    for fn in fns.values():
        fn(warm=True)
    best = dict.fromkeys(fns, math.inf)
    for _ in range(repeat):
        for name, fn in fns.items():
            t0 = clock()
            fn(warm=False)
            best[name] = min(best[name], clock() - t0)
    return best


def _new_kernel(ch, u0, v0, dt, method, steps, refine):
    k = ch.exponent
    m, A, f = ch.masses, ch.stiffness, ch.external_forces
    inv = 1.0 / m
    kicks, drifts = method_coefficients(method)
    n1 = u0.size

    def run(warm):
        u, v = u0.copy(), v0.copy()
        a = accelerations(u, A, k, law_kind(k), inv, f)
        sgn = np.zeros(n1, dtype=np.bool_)
        overlap_signs(u, sgn)
        pend = np.zeros(n1, dtype=np.int64)
        plist = np.zeros(n1, dtype=np.int64)
        st = np.zeros(4, dtype=np.int64)
        ns = 2 if warm else steps
        advance(
            (u, v, a), (m, A, inv, f), (k, law_kind(k)), (kicks, drifts), dt, ns,
            (sgn, pend, plist, st), (refine, 1.37e-3, 2, 2, 0),
        )  # fmt: skip
        run.refined = int(st[1])

    return run


def _old_kernel(ch, u0, v0, dt, method, steps, refine):
    k = ch.exponent
    m, A, f = ch.masses, ch.stiffness, ch.external_forces
    inv = 1.0 / m
    kicks, drifts = method_coefficients(method)
    n1 = u0.size

    def run(warm):
        u, v = u0.copy(), v0.copy()
        a = old.accelerations(u, A, k, law_kind(k), inv, f)
        n = old.run_block(
            u, v, a, np.zeros(n1), inv, m, A, k, law_kind(k), f, dt, kicks, drifts, 1,
            2 if warm else steps, np.empty((1, n1)), np.empty((0, n1)), np.empty(1), 0,
            refine, 1.37e-3, 2 if refine > 1 else 0, 2 if refine > 1 else 0,
        )  # fmt: skip
        run.refined = int(n)

    return run


def _fused(ch, u0, v0, dt, steps):
    A, f, inv = ch.stiffness, ch.external_forces, 1.0 / ch.masses

    def run(warm):
        u, v = u0.copy(), v0.copy()
        a = accelerations(u, A, ch.exponent, 0, inv, f)
        fused_loop(u, v, a, A, inv, f, dt, 2 if warm else steps)

    return run


def _numpy(ch, u0, v0, dt, steps):
    A, f, inv = ch.stiffness, ch.external_forces, 1.0 / ch.masses

    def run(warm):
        numpy_verlet(u0.copy(), v0.copy(), A, inv, f, dt, 2 if warm else steps)

    return run


# --- benchmarks ------------------------------------------------------------------------


def bench_kernels(n, steps, repeat):
    """Rates (bead-steps/s) of every kernel on the impact set-up, event refinement off."""
    ch = _chain(n)
    u0, v0 = _state(ch)
    dt = auto_timestep(ch, 1.37)
    per = {"verlet": 1, "bm4": 6}
    out = {}
    out["fused loop"] = steps * (n + 1) / _cpu(_fused(ch, u0, v0, dt, steps), repeat)
    np_steps = max(4, steps // 20)
    out["numpy verlet"] = np_steps * (n + 1) / _cpu(_numpy(ch, u0, v0, dt, np_steps), repeat)
    for method in ("verlet", "bm4"):
        s = steps // per[method]
        evals = s * per[method] * (n + 1)
        out[f"new {method}"] = evals / _cpu(_new_kernel(ch, u0, v0, dt, method, s, 1), repeat)
        out[f"old {method}"] = evals / _cpu(_old_kernel(ch, u0, v0, dt, method, s, 1), repeat)
    return out


def bench_event_cost(n, steps, repeat):
    """Event refinement on a run where no contact opens or closes: time(on) / time(off)."""
    ch = _chain(n, quiet=True)
    u0, v0 = _state(ch, quiet=True)
    dt = auto_timestep(ch, BeadKick(1e-3))
    out = {}
    for method, s in (("verlet", steps), ("bm4", max(1, steps // 6))):
        for name, mk in (("new", _new_kernel), ("old", _old_kernel)):
            on = mk(ch, u0, v0, dt, method, s, 16)
            t = _best_of({"on": on, "off": mk(ch, u0, v0, dt, method, s, 1)}, repeat)
            assert on.refined == 0, f"{name} {method}: events in the quiet set-up"
            out[f"{name} {method}"] = t["on"] / t["off"]
    return out


def bench_event_run(n, steps, repeat):
    """The impact (events happen): default refinement, time new / old, refined steps."""
    ch = _chain(n)
    u0, v0 = _state(ch)
    dt = auto_timestep(ch, 1.37)
    out = {}
    for method, s in (("verlet", steps), ("bm4", max(1, steps // 6))):
        new = _new_kernel(ch, u0, v0, dt, method, s, 16)
        oldk = _old_kernel(ch, u0, v0, dt, method, s, 16)
        t_new, t_old = _cpu(new, repeat), _cpu(oldk, repeat)
        out[method] = {
            "steps": s,
            "new_s": t_new,
            "old_s": t_old,
            "speedup": t_old / t_new,
            "refined_new": new.refined,
            "refined_old": oldk.refined,
        }
    return out


def bench_simulate(n, repeat):
    """simulate() defaults (bm4, event refinement, recording): marginal ms per simulated
    ms from runs of 1 and 2 ms, against the numpy Verlet at the same dt."""
    ch = _chain(n)
    simulate(ch, 1.37, t_end=2e-5, progress=False)  # warm-up

    def timed(t_end):
        best = math.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            r = simulate(ch, 1.37, t_end=t_end, progress=False)
            best = min(best, time.perf_counter() - t0)
        return best, r

    t1, _ = timed(1e-3)
    t2, r = timed(2e-3)
    marginal = (t2 - t1) / 1.0  # s per simulated ms
    u0, v0 = _state(ch)
    k = 400
    per_step = _best(_numpy(ch, u0, v0, r.dt, k), repeat) / k
    t_np = per_step * 1e-3 / r.dt
    # equal or better accuracy: Verlet at its own default dt (10x smaller) is still less
    # accurate than bm4 (energy drift of the same algorithm in the numba kernel, 2 ms)
    dt_v = auto_timestep(ch, 1.37, method="verlet")
    rv = simulate(ch, 1.37, t_end=2e-3, method="verlet", progress=False, energy_tolerance=1.0)
    t_np_v = per_step * 1e-3 / dt_v
    return {
        "dt_s": r.dt,
        "marginal_ms_per_ms": marginal * 1e3,
        "numpy_verlet_ms_per_ms": t_np * 1e3,
        "ratio": t_np / marginal,
        "refined_steps_2ms": r.parameters["refined_steps"],
        "energy_drift_2ms": r.energy_drift,
        "verlet_dt_s": dt_v,
        "numpy_verlet_default_dt_ms_per_ms": t_np_v * 1e3,
        "ratio_verlet_default_dt": t_np_v / marginal,
        "verlet_energy_drift_2ms": rv.energy_drift,
    }


def bench_big(n=1_000_000, t_end=1e-3):
    """One default simulate() (bm4, refinement, velocities not recorded) of an n-bead chain
    for t_end: wall time and peak memory of the process (issue 12: 10^6 beads, 1 ms,
    <= 1 GB and <= 60 s on one core)."""
    import resource

    ch = _chain(n)
    t0 = time.perf_counter()
    r = simulate(ch, 1.37, t_end=t_end, record=Record(velocities=False), progress=False)
    wall = time.perf_counter() - t0
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6  # kB -> GB (Linux)
    return {
        "beads": n,
        "t_end_s": t_end,
        "wall_s": wall,
        "steps": r.n_steps,
        "refined_steps": r.parameters["refined_steps"],
        "peak_rss_GB": rss,
        "energy_drift": r.energy_drift,
    }


def bench_fixed_cost(repeat):
    """Wall time of a tiny simulate() in a fresh process minus ``import numpy``."""
    code = (
        "from lwa.chain import hertz_chain, simulate;"
        "simulate(hertz_chain('steel', beads=10), 1.0, t_end=1e-5, progress=False)"
    )
    env = dict(os.environ)

    def run(c):
        best = math.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-c", c], check=True, env=env)
            best = min(best, time.perf_counter() - t0)
        return best

    base = run("import numpy")
    full = run(code)
    return {"numpy_s": base, "simulate_s": full, "above_numpy_s": full - base}


def _md(res) -> str:
    m0, m1 = res["machine_start"], res["machine_end"]
    lines = [
        "# Chain solver benchmark (generated by benchmarks/bench_chain.py)",
        "",
        f"Machine: {m0['nproc']} cores, {m0['cpu']}; Python {m0['python']}. "
        f"Load average (1/5/15 min) at start {m0['load_1_5_15']}, at end {m1['load_1_5_15']}. "
        f"Best of {res['repeat']} runs (kernel and event sections: thread CPU time; event "
        f"cost: {5 * res['repeat']} interleaved rounds of runs with and without); ratios are "
        "taken within this run.",
        "",
        "## Kernels (bead force evaluations per second, impact set-up, refinement off)",
        "",
        "The chain has no gravity: the new kernels and the fused loop skip the external "
        "forces; the old kernels and numpy read them.",
        "",
        "| beads | fused loop | new verlet | new bm4 | old verlet | old bm4 | numpy verlet "
        "| new verlet / fused | new bm4 / fused | new verlet / numpy | new bm4 / old bm4 |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for n, r in res["kernels"].items():
        f = r["fused loop"]
        lines.append(
            f"| {n} | {f:.3g} | {r['new verlet']:.3g} | {r['new bm4']:.3g} | "
            f"{r['old verlet']:.3g} | {r['old bm4']:.3g} | {r['numpy verlet']:.3g} | "
            f"{r['new verlet'] / f:.2f} | {r['new bm4'] / f:.2f} | "
            f"{r['new verlet'] / r['numpy verlet']:.0f} | {r['new bm4'] / r['old bm4']:.2f} |"
        )
    lines += [
        "",
        "Targets (issue 12): verlet >= 6e8 bead-steps/s at 1000 and 100000 beads; "
        "bm4 >= 70 % of the fused loop per force evaluation.",
        "",
        "## Event refinement when no event happens (time with / without; precompressed chain)",
        "",
        "| beads | new verlet | new bm4 | old verlet | old bm4 |",
        "|---|---|---|---|---|",
    ]
    for n, r in res["event_cost"].items():
        lines.append(
            f"| {n} | {r['new verlet']:.3f} | {r['new bm4']:.3f} | {r['old verlet']:.3f} | "
            f"{r['old bm4']:.3f} |"
        )
    lines += [
        "",
        "Target: <= 1.05.",
        "",
        "## Event refinement during the impact (events happen), old / new time",
        "",
        "| beads | method | steps | new (s) | old (s) | old / new | refined steps new / old |",
        "|---|---|---|---|---|---|---|",
    ]
    for n, rr in res["event_run"].items():
        for method, r in rr.items():
            lines.append(
                f"| {n} | {method} | {r['steps']} | {r['new_s']:.3g} | {r['old_s']:.3g} | "
                f"{r['speedup']:.1f} | {r['refined_new']} / {r['refined_old']} |"
            )
    s = res["simulate"]
    lines += [
        "",
        "## simulate() defaults (bm4, refinement, every sample recorded), 1000 beads",
        "",
        f"dt = {s['dt_s']:.3g} s; marginal cost {s['marginal_ms_per_ms']:.2f} ms per simulated "
        f"ms; numpy velocity Verlet at the same dt {s['numpy_verlet_ms_per_ms']:.1f} ms per "
        f"simulated ms: ratio {s['ratio']:.1f}x (target >= 5x). 2 ms run: "
        f"{s['refined_steps_2ms']} refined steps, energy drift {s['energy_drift_2ms']:.2g}.",
        "",
        f"At equal or better accuracy: numpy Verlet at Verlet's default dt = "
        f"{s['verlet_dt_s']:.3g} s costs {s['numpy_verlet_default_dt_ms_per_ms']:.0f} ms per "
        f"simulated ms, {s['ratio_verlet_default_dt']:.1f}x the bm4 run, and is still less "
        f"accurate (energy drift of Verlet at that dt over 2 ms: "
        f"{s['verlet_energy_drift_2ms']:.2g}).",
        "",
    ]
    fc = res["fixed_cost"]
    lines += [
        f"Fixed cost: a 10-bead simulate() in a fresh process {fc['simulate_s']:.2f} s, "
        f"`python -c 'import numpy'` {fc['numpy_s']:.2f} s: {fc['above_numpy_s']:.2f} s above "
        "numpy (target <= 0.6 s; `import numba` and loading the cached kernels dominate; "
        "SymPy is not imported).",
        "",
        *(
            [
                f"10^6 beads, 1 ms, defaults (velocities not recorded): {b['wall_s']:.1f} s, "
                f"peak memory {b['peak_rss_GB']:.2f} GB (target <= 60 s, <= 1 GB), "
                f"{b['steps']} steps, {b['refined_steps']} refined, drift "
                f"{b['energy_drift']:.2g}.",
                "",
            ]
            if (b := res.get("big"))
            else []
        ),
        f"LAMMPS: {res['lammps']}",
        "",
    ]
    return "\n".join(lines)


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--quick", action="store_true", help="fewer steps (noisier)")
    p.add_argument("--json", default=None, help="write the figures to this JSON file")
    p.add_argument(
        "--markdown",
        default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "RESULTS_chain.md"),
        help="write the results table here (default benchmarks/RESULTS_chain.md; '' for none)",
    )
    p.add_argument("--render", default=None, help="only re-render the markdown from a JSON")
    p.add_argument("--big", action="store_true", help="also the 10^6-bead, 1 ms run (~1-2 min)")
    args = p.parse_args(argv)
    if args.render:
        with open(args.render) as fh:
            res = json.load(fh)
        write_results(res, _md(res), None, args.markdown)
        return res
    q = 4 if args.quick else 1
    res = {"repeat": args.repeat, "machine_start": machine()}
    res["kernels"] = {
        n: bench_kernels(n, s // q, args.repeat)
        for n, s in ((38, 600_000), (1000, 60_000), (100_000, 1200))
    }
    res["event_cost"] = {  # 5x shorter runs, 5x more of them (interleaved on / off)
        n: bench_event_cost(n, s // q // 5, 5 * args.repeat)
        for n, s in ((1000, 60_000), (100_000, 1200))
    }
    res["event_run"] = {
        n: bench_event_run(n, s // q, args.repeat) for n, s in ((1000, 12_000), (100_000, 1800))
    }
    res["simulate"] = bench_simulate(1000, args.repeat)
    res["fixed_cost"] = bench_fixed_cost(args.repeat)
    if args.big:
        res["big"] = bench_big()
    res["lammps"] = (
        "the comparison with LAMMPS (trajectory agreement and speed at equal dt) is "
        "benchmarks/bench_lammps.py, run by benchmarks/bench_simulate.py "
        "(results in benchmarks/RESULTS_simulate.md)"
    )
    res["machine_end"] = machine()
    write_results(res, _md(res), args.json, args.markdown)
    return res


if __name__ == "__main__":
    main()
