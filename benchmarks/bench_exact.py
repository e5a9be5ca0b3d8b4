"""Benchmark of lwa.exact: the monomer wave to round-off, the anti-resonance search.

Rows (wall-clock seconds, best of ``--repeat`` for the monomer; the machine load is
printed with them, as ``os.getloadavg()``):

* ``monomer k``: :func:`lwa.exact.solve_monomer` plus the FWHMs and residual at the
  default grid (what the model ``exact`` computes on a cache miss); the residual must be
  below 1e-12. Baseline in the same run: one ``numpy.linalg.solve`` of the same size
  (the Newton step's dense solve), so the ratio says how many such solves the wave costs.
* ``antiresonance n``: :func:`lwa.exact.antiresonances` for k = 3/2 (the decay scan is
  shared, so the first row carries it); target < 30 s each on 2 cores.
* ``dimer sweep k``: the cold-start dimer solves of ``lwa compare --omega 0.05:1:20``
  (19 ratios below 1, both grids of :data:`lwa.exact.dimer.SEARCH_GRIDS`, no disk cache)
  by the current solver and by the previous one (``tests/support/old_dimer.py``) in the same
  run, with the largest relative difference of each reported quantity.

Usage::

    python benchmarks/bench_exact.py [--repeat 3] [--antiresonances 3] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from lwa.exact import antiresonances, default_grid, solve_monomer
from lwa.exact.dimer import decay_rate
from lwa.exact.monomer import _quantities, residual

__all__ = ["bench_monomer", "bench_antiresonances", "bench_dimer_sweep", "main"]

HERE = os.path.dirname(os.path.abspath(__file__))
DIMER_FIELDS = (
    "residual",
    "tail_amplitude",
    "peak_strain",
    "fwhm_strain",
    "fwhm_force",
    "amplitude_constant",
)


def bench_monomer(k: float, repeat: int = 3) -> dict:
    """Best wall time of one monomer wave (solve, FWHMs, residual) and its baseline."""
    L, n = default_grid(k)
    best = np.inf
    res = np.nan
    for _ in range(repeat):
        t = time.perf_counter()
        x, r, _ = solve_monomer(k, L, n)
        _quantities(x, r, k)
        res = residual(x, r, k)
        best = min(best, time.perf_counter() - t)
    m = n // 2 + 1
    a = np.random.default_rng(0).standard_normal((m, m)) + m * np.eye(m)
    b = np.ones(m)
    base = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        np.linalg.solve(a, b)
        base = min(base, time.perf_counter() - t)
    return {"k": k, "seconds": best, "residual": res, "n": n, "solve_ratio": best / base}


def bench_antiresonances(k: float = 1.5, count: int = 3) -> list[dict]:
    """Wall time to each anti-resonance (cumulative, cold cache)."""
    decay_rate.cache_clear()
    t0 = time.perf_counter()
    found = antiresonances(k, count)
    total = time.perf_counter() - t0
    return [
        {"n": a.n, "epsilon": a.epsilon, "decay_per_100": a.decay_per_100, "width": a.width}
        for a in found
    ] + [{"total_seconds": total, "per_antiresonance": total / count}]


def bench_dimer_sweep(k: float, omegas=None) -> dict:
    """Cold dimer solves (both grids) of the compare ratios: current against previous."""
    import sys

    sys.path.append(os.path.dirname(HERE))  # the repository root, for tests.support
    from lwa.exact import monomer_wave
    from lwa.exact._threads import single_thread
    from lwa.exact.dimer import SEARCH_GRIDS, _dimer_wave_inner
    from tests.support import old_dimer as _old_dimer

    om = np.linspace(0.05, 1.0, 20)[:-1] if omegas is None else np.asarray(omegas, float)
    monomer_wave(k, convergence=False)  # the guess, shared by both
    _dimer_wave_inner(k, 0.5, 40.0, 64, 2)  # load the compiled kernel
    t_old = t_new = 0.0
    worst = dict.fromkeys(DIMER_FIELDS, 0.0)
    exact_old = exact_new = 0
    with single_thread():
        for e in om:
            for L, n in SEARCH_GRIDS:
                t = time.perf_counter()
                a = _old_dimer._dimer_wave_inner(k, float(e), L, n, 80)
                t1 = time.perf_counter()
                b = _dimer_wave_inner(k, float(e), L, n, 80)
                t2 = time.perf_counter()
                t_old += t1 - t
                t_new += t2 - t1
                exact_old += a.residual < 1e-8
                exact_new += b.residual < 1e-8
                for f in DIMER_FIELDS:
                    worst[f] = max(worst[f], abs(getattr(b, f) / getattr(a, f) - 1))
    return {
        "k": k,
        "ratios": int(om.size),
        "old_s": t_old,
        "new_s": t_new,
        "speedup": t_old / t_new,
        "max_rel_diff": worst,
        "exact_old": int(exact_old),
        "exact_new": int(exact_new),
    }


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--antiresonances", type=int, default=3)
    p.add_argument("--json")
    p.add_argument("--dimer", type=int, default=1, help="0: skip the dimer sweep")
    a = p.parse_args(argv)
    load = os.getloadavg()
    out = {"load": load, "monomer": [], "antiresonances": []}
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    solve_monomer(2.0)  # warm up numpy/scipy
    for k in (1.5, 2.0, 2.5):
        row = bench_monomer(k, a.repeat)
        out["monomer"].append(row)
        print(
            f"monomer k={k:g}: {row['seconds'] * 1e3:8.1f} ms  residual {row['residual']:.1e}"
            f"  n={row['n']}  = {row['solve_ratio']:.0f} dense solves"
        )
    if a.antiresonances:
        rows = bench_antiresonances(1.5, a.antiresonances)
        out["antiresonances"] = rows
        for r in rows[:-1]:
            print(f"eps_{r['n']} = {r['epsilon']:.6f}  decay {r['decay_per_100']:.1e}")
        print(
            f"anti-resonances: {rows[-1]['total_seconds']:.1f} s total, "
            f"{rows[-1]['per_antiresonance']:.1f} s each"
        )
    if a.dimer:
        out["dimer_sweep"] = []
        for k in (1.5, 2.0):
            r = bench_dimer_sweep(k)
            out["dimer_sweep"].append(r)
            diffs = ", ".join(f"{f} {v:.1e}" for f, v in r["max_rel_diff"].items())
            print(
                f"dimer sweep k={k:g} ({r['ratios']} ratios x 2 grids, cold): previous "
                f"{r['old_s']:.2f} s, current {r['new_s']:.2f} s ({r['speedup']:.2f}x); "
                f"exact waves {r['exact_old']}/{r['exact_new']}; max relative difference: " + diffs
            )
    print(f"load average {os.getloadavg()[0]:.2f} (after)")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
