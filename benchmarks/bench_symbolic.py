"""Speed of the symbolic engine and of the numeric beta (a script, not a test).

Usage::

    python benchmarks/bench_symbolic.py [--json out.json]

Measures, in one run:

* derive(order 4, symbolic k): cold (a fresh interpreter, SymPy already imported) and
  cached (memoised), against targets of 3 s and 20 ms;
* beta evaluations per second of ``lwa.theory.beta`` on 10^7 mass ratios, against the
  baseline of the paper's unsimplified k = 3/2 closed form lambdified with numpy in the
  same run (target: at least 1e7 per second).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

import numpy as np
import sympy as sp

COLD = r"""
import time, sympy
t0 = time.perf_counter()
from lwa.symbolic import derive
t1 = time.perf_counter()
derive("k", 4, "m1")
t2 = time.perf_counter()
print(t1 - t0, t2 - t1)
"""


def paper_beta_k32():
    om, D = sp.symbols("omega D", positive=True)
    r = sp.sqrt(4 - 4 * om + 13 * om**2 - 18 * om**3 + 9 * om**4)
    inner = ((1 + om) ** 2 * (15 - 4 * om + 4 * om**2)) / (
        D**2 * (34 - 42 * om + 59 * om**2 - 34 * om**3 + 17 * om**4 + (-8 + 5 * om - 5 * om**2) * r)
    )
    expr = (30 - 8 * om + 8 * om**2) ** -1 * (
        sp.sqrt(3) * (8 - 5 * om + 5 * om**2 - r) * sp.sqrt(inner)
    )
    return sp.lambdify((om, D), expr, "numpy")


def best_of(f, repeat=5):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="write the figures to this file")
    ap.add_argument("--n", type=int, default=10_000_000, help="beta evaluations per timing")
    args = ap.parse_args(argv)
    colds = []
    for _ in range(3):
        out = subprocess.run(
            [sys.executable, "-c", COLD], capture_output=True, text=True, check=True
        ).stdout.split()
        colds.append(float(out[1]))
    from lwa import theory
    from lwa.symbolic import derive

    derive("k", 4, "m1")
    cached = best_of(lambda: derive("k", 4, "m1"), 1000)
    omega = np.random.default_rng(0).uniform(0, 4, args.n)
    t_ours = best_of(lambda: theory.beta(omega, 1.5, 1.0))
    paper = paper_beta_k32()
    with np.errstate(invalid="ignore"):
        t_paper = best_of(lambda: paper(omega, 1.0))
    res = {
        "derive_cold_s": min(colds),
        "derive_cold_target_s": 3.0,
        "derive_cached_s": cached,
        "derive_cached_target_s": 0.020,
        "beta_evals_per_s": args.n / t_ours,
        "beta_target_per_s": 1e7,
        "paper_formula_evals_per_s": args.n / t_paper,
        "speedup_vs_paper_formula": t_paper / t_ours,
    }
    print(f"derive(k, order 4, m1) cold   : {res['derive_cold_s']:.2f} s   (target < 3 s)")
    print(
        f"derive(k, order 4, m1) cached : {res['derive_cached_s'] * 1e6:.1f} us  (target < 20 ms)"
    )
    print(f"beta evaluations              : {res['beta_evals_per_s']:.3g} /s  (target >= 1e7)")
    print(
        f"paper's k=3/2 formula (numpy) : {res['paper_formula_evals_per_s']:.3g} /s  "
        f"(ours is {res['speedup_vs_paper_formula']:.1f}x)"
    )
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
