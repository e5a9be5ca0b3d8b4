"""Benchmark of lwa.exact: the monomer wave to round-off, the anti-resonance search.

Rows (wall-clock seconds, best of ``--repeat`` for the monomer; the machine load is
printed with them, as ``os.getloadavg()``):

* ``monomer k``: :func:`lwa.exact.solve_monomer` plus the FWHMs and residual at the
  default grid (what the model ``exact`` computes on a cache miss); the residual must be
  below 1e-12. Baseline in the same run: one ``numpy.linalg.solve`` of the same size
  (the Newton step's dense solve), so the ratio says how many such solves the wave costs.
* ``antiresonance n``: :func:`lwa.exact.antiresonances` for k = 3/2 (the decay scan is
  shared, so the first row carries it); target < 30 s each on 2 cores.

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

__all__ = ["bench_monomer", "bench_antiresonances", "main"]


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


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--antiresonances", type=int, default=3)
    p.add_argument("--json")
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
    print(f"load average {os.getloadavg()[0]:.2f} (after)")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
