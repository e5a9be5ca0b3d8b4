"""Speed of the symbolic engine, its disk cache and the numeric beta (a script, not a test).

Usage::

    python benchmarks/bench_symbolic.py [--json out.json] [--markdown RESULTS.md]
                                        [--baseline-src DIR] [--repeat 3] [--orders 4,6,8]

Measures, in one run (every derivation in a fresh interpreter with SymPy already
imported and the disk cache off, ``LWA_NO_CACHE=1``):

* ``derive(k, N, "m1")`` cold for k in ``"k"``, ``"3/2"``, ``"7/3"`` and N in ``--orders``,
  with and without the import of the
  engine (the two-bead cell solved in polynomial arithmetic over ``QQ(m1, m2[, k])``,
  targeted rewrites), against the targets 1 s (order 4) and 10 s (order 8);
* what a user's first ``derive(k, 4, "m1")`` costs (``"k"``, ``"3/2"``, ``"7/3"``; every
  derivation is derived, none ships), against the target 1 s; with and without
  the import of the engine's modules;
* with ``--baseline-src DIR`` (a checkout of an earlier version, e.g. the main branch) the
  same derivations by that code, run from DIR;
* a second process's ``lwa coeffs --k 3/2`` (order 4, the default), ``--k k --order 6``
  and ``--k 3/2 --order 8`` with a
  warm disk cache (a temporary ``LWA_CACHE_DIR`` filled by a first run), against the
  target 0.3 s and against ``python -c "import numpy"`` and ``lwa coeffs --help`` (the
  fixed cost of any command) measured in the same run; and the first run (cache empty);
* child processes run from temporary copies of the package with their bytecode cached,
  as an installed package has it;
* beta evaluations per second of ``lwa.theory.beta`` on 10^7 mass ratios, against the
  paper's unsimplified k = 3/2 closed form lambdified with numpy (target >= 1e7 per s).

Figures are medians of ``--repeat`` runs, the routes interleaved (the slow routes run once
at order 8); only ratios within one run are meaningful, and the load (``uptime``) is
printed with them.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parents[1]

COLD = r"""
import sys, time, sympy
route, k, order = sys.argv[1], sys.argv[2], int(sys.argv[3])
import lwa
t0 = time.perf_counter()
from lwa.symbolic import derive
t = time.perf_counter()
derive(k, order, "m1")
t1 = time.perf_counter()
print(lwa.__file__, t1 - t, t1 - t0)
"""

TARGETS = {4: 1.0, 8: 10.0}

#: exponents of the cold derivations: symbolic, one of the generated tables, one not in them
COLD_KS = ("k", "3/2", "7/3")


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


#: Source trees the child processes run from: copies of the package (made by
#: :func:`_copy_sources`), so that their bytecode is cached as an installed package's is
#: (with PYTHONDONTWRITEBYTECODE every process would compile the package's sources again)
#: without writing into the source trees.
_TREES: dict = {}


def _copy_sources(tmp: Path, src: Path, tag: str) -> Path:
    dest = tmp / tag
    shutil.copytree(src / "lwa", dest / "lwa", ignore=shutil.ignore_patterns("__pycache__"))
    _TREES[src] = dest
    return dest


def _cwd(src: Path | None = None) -> str:
    """Working directory of a child: its tree (``python -c`` / ``-m`` put the working
    directory first on sys.path, before PYTHONPATH)."""
    src = src or ROOT
    return str(_TREES.get(src, src))


def _env(src: Path | None = None, **extra) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = _cwd(src)
    env.pop("LWA_NO_CACHE", None)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env.update(extra)
    return env


def cold_derive_both(
    route: str, order: int, src: Path | None = None, k: str = "k"
) -> tuple[float, float]:
    """(seconds of ``derive(k, order)``, the same with the import of
    ``lwa.symbolic.derive``) in a fresh interpreter with SymPy imported, disk cache off."""
    # LWA_NO_SHIPPED: a baseline tree that shipped derivations (54205c7 and before) reads
    # them otherwise, and its "cold" derive would time a file read; this tree ships none
    extra = {"LWA_NO_CACHE": "1", "LWA_NO_SHIPPED": "1"}
    out = subprocess.run(
        [sys.executable, "-c", COLD, route, k, str(order)],
        capture_output=True,
        text=True,
        check=True,
        env=_env(src, **extra),
        cwd=_cwd(src),
    )
    where, seconds, with_import = out.stdout.split()[-3:]
    if not where.startswith(_cwd(src)):  # pragma: no cover - a wrong tree was imported
        raise RuntimeError(f"the child imported {where}, not the tree {_cwd(src)}")
    return float(seconds), float(with_import)


def wall(argv, env) -> float:
    """Wall seconds of one process (its output discarded), run in its tree."""
    t = time.perf_counter()
    subprocess.run(
        argv,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        check=True,
        env=env,
        cwd=env["PYTHONPATH"],
    )
    return time.perf_counter() - t


def load() -> str:
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    except OSError:  # pragma: no cover
        return "load: " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:  # pragma: no cover
        pass
    return platform.processor() or "unknown CPU"


def median(xs):
    return statistics.median(xs)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="write the figures to this file")
    ap.add_argument("--markdown", help="write a results page (Markdown) to this file")
    ap.add_argument("--baseline-src", help="source tree of an earlier version to time too")
    ap.add_argument("--repeat", type=int, default=3, help="runs per figure (median)")
    ap.add_argument("--orders", default="4,6,8", help="orders of derive('k', N) to time")
    ap.add_argument("--n", type=int, default=10_000_000, help="beta evaluations per timing")
    args = ap.parse_args(argv)
    orders = [int(x) for x in args.orders.split(",")]
    base = Path(args.baseline_src).resolve() if args.baseline_src else None
    tmp = Path(tempfile.mkdtemp(prefix="lwa_bench_"))
    _copy_sources(tmp, ROOT, "tree")
    if base is not None:
        _copy_sources(tmp, base, "base")
    for src in (ROOT, base) if base else (ROOT,):  # compile the copies once
        wall([sys.executable, "-m", "lwa.cli", "coeffs", "--help"], _env(src))
    res: dict = {"load_before": load(), "cpu": cpu_name(), "cores": os.cpu_count()}
    res["python"] = platform.python_version()
    res["sympy"] = sp.__version__

    # -- derive, cold, every route ------------------------------------------------------
    derive_rows = []
    for k in COLD_KS:
        for order in orders:
            row = {"k": k, "order": order, "target_s": TARGETS.get(order)}
            runs: dict = {"now": [], "baseline": []}
            for _ in range(args.repeat):  # interleaved, so that a change of load hits all
                runs["now"].append(cold_derive_both("default", order, k=k))
                if base is not None:
                    runs["baseline"].append(cold_derive_both("default", order, base, k=k))
            row["runs"] = runs
            for route, times in runs.items():
                if times:
                    row[f"{route}_s"] = median([t[0] for t in times])
                    row[f"{route}_with_import_s"] = median([t[1] for t in times])
            derive_rows.append(row)
            print(
                f"derive({k!r}, order {order}) cold: {row['now_s']:.3f} s "
                f"({row['now_with_import_s']:.3f} s with the import)"
                + (f", previous {row['baseline_s']:.3f} s" if base else "")
                + (f"  (target {row['target_s']:g} s)" if row["target_s"] else ""),
                flush=True,
            )
    res["derive"] = derive_rows

    # -- a user's first derive(k, 4): nothing ships, every exponent is derived ---------
    first_rows = []
    cases = ("k", "3/2", "7/3")
    runs = {k: [] for k in cases}
    for _ in range(args.repeat):  # interleaved
        for k in cases:
            runs[k].append(cold_derive_both("default", 4, k=k))
    for k in cases:
        row = {
            "k": k,
            "runs": runs[k],
            "derive_s": median([r[0] for r in runs[k]]),
            "with_import_s": median([r[1] for r in runs[k]]),
            "target_s": 1.0,
        }
        first_rows.append(row)
        print(
            f"first derive({k!r}, 4) (derived): "
            f"{row['derive_s']:.3f} s, {row['with_import_s']:.3f} s with the engine's import "
            "(target 1 s)",
            flush=True,
        )
    res["first_derive"] = first_rows

    # -- lwa coeffs, second process, warm disk cache ------------------------------------
    coeff_rows = []
    with tempfile.TemporaryDirectory() as cache:
        env = _env(LWA_CACHE_DIR=cache)
        numpy_s = median(
            [wall([sys.executable, "-c", "import numpy"], env) for _ in range(args.repeat + 2)]
        )
        help_s = median(
            [
                wall([sys.executable, "-m", "lwa.cli", "coeffs", "--help"], env)
                for _ in range(args.repeat + 2)
            ]
        )
        res["python_import_numpy_s"] = numpy_s
        res["lwa_coeffs_help_s"] = help_s
        for k, order in (("3/2", 4), ("k", 6), ("3/2", 8)):
            cmd = [sys.executable, "-m", "lwa.cli", "coeffs", "--k", k, "--order", str(order)]
            first = wall(cmd, env)  # derives and fills the cache
            warm = median([wall(cmd, env) for _ in range(args.repeat + 2)])
            row = {"k": k, "order": order, "first_s": first, "warm_s": warm, "target_s": 0.3}
            if base is not None:
                row["baseline_s"] = wall(cmd, _env(base, LWA_NO_CACHE="1"))
            coeff_rows.append(row)
            print(
                f"lwa coeffs --k {k} --order {order}: first {first:.2f} s, second process "
                f"(warm cache) {warm:.3f} s (target 0.3 s; import numpy {numpy_s:.3f} s, "
                f"coeffs --help {help_s:.3f} s)"
                + (f", baseline {row['baseline_s']:.2f} s" if base else ""),
                flush=True,
            )
    res["coeffs"] = coeff_rows

    # -- numeric beta -------------------------------------------------------------------
    from lwa import theory

    omega = np.random.default_rng(0).uniform(0, 4, args.n)
    t_ours = best_of(lambda: theory.beta(omega, 1.5, 1.0))
    paper = paper_beta_k32()
    with np.errstate(invalid="ignore"):
        t_paper = best_of(lambda: paper(omega, 1.0))
    res["beta_evals_per_s"] = args.n / t_ours
    res["paper_formula_evals_per_s"] = args.n / t_paper
    print(
        f"beta evaluations: {res['beta_evals_per_s']:.3g} /s (target >= 1e7); paper's k=3/2 "
        f"formula (numpy) {res['paper_formula_evals_per_s']:.3g} /s"
    )
    res["load_after"] = load()
    print(f"load before: {res['load_before']}\nload after : {res['load_after']}")
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=2) + "\n")
    if args.markdown:
        Path(args.markdown).write_text(markdown(res, base))
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


def markdown(res: dict, base: Path | None) -> str:
    L = [
        "# Symbolic engine: benchmark results",
        "",
        "Written by `python benchmarks/bench_symbolic.py --markdown benchmarks/RESULTS_symbolic.md"
        + (" --baseline-src <previous version>" if base else "")
        + "`. Medians of the runs; only ratios within this run are meaningful.",
        "",
        f"Machine: {res['cores']} cores, {res['cpu']}; Python {res['python']}, "
        f"SymPy {res['sympy']}.",
        "",
        f"Load before: `{res['load_before']}`  ",
        f"Load after: `{res['load_after']}`",
        "",
        '## `derive(k, N, "m1")` cold: fresh interpreter, SymPy imported, disk cache off',
        "",
        "`now`: the default route (consistency solve, PDE and travelling-wave reduction in "
        "polynomial arithmetic with targeted rewrites); `with import`: the same with the "
        "import of the engine (`from lwa.symbolic import derive`)"
        + ("; `previous`: the previous version, run from its own tree" if base else "")
        + ". Routes interleaved.",
        "",
    ]
    head = "| k | order | now [s] | now with import [s] |"
    sep = "|---|---|---|---|"
    if base:
        head += " previous [s] | previous with import [s] | previous / now |"
        sep += "---|---|---|"
    head += " target [s] | met (with import) |"
    sep += "---|---|"
    L += [head, sep]
    for r in res["derive"]:
        t = r["target_s"]
        line = f"| {r['k']} | {r['order']} | {r['now_s']:.3f} | {r['now_with_import_s']:.3f} |"
        if base:
            line += (
                f" {r['baseline_s']:.3f} | {r['baseline_with_import_s']:.3f} | "
                f"{r['baseline_s'] / r['now_s']:.1f}x |"
            )
        met = "yes" if t and r["now_with_import_s"] <= t else "no"
        line += f" {t:g} | {met} |" if t else " - | - |"
        L.append(line)
    L += [
        "",
        '## A first `derive(k, 4, "m1")`',
        "",
        "Fresh interpreter, SymPy imported, disk cache off. No derivation ships with the "
        "package: the one engine derives every cell (and a first `lwa coeffs` derives "
        "too, then stores the derivation in the disk cache the next processes print from). "
        "`derive`: the call; `with import`: the call and the import of the engine's "
        "modules (`from lwa.symbolic import derive`).",
        "",
        "| k | how | derive [s] | with import [s] | target [s] | met |",
        "|---|---|---|---|---|---|",
    ]
    for r in res["first_derive"]:
        L.append(
            f"| {r['k']} | derived | {r['derive_s']:.3f} | {r['with_import_s']:.3f} | 1 | "
            f"{'yes' if r['with_import_s'] <= 1.0 else 'no'} |"
        )
    L += [
        "",
        "## `lwa coeffs`, a second process with a warm disk cache",
        "",
        "`first`: the first process (cache empty: derives and stores); `second`: the next "
        "processes (print from the cache without importing SymPy). Bytecode cached, as "
        "for an installed package. Fixed cost of any "
        f'process in this run: `python -c "import numpy"` {res["python_import_numpy_s"]:.3f} s, '
        f"`lwa coeffs --help` {res['lwa_coeffs_help_s']:.3f} s.",
        "",
    ]
    head = "| command | first [s] | second [s] | target [s] | met |"
    sep = "|---|---|---|---|---|"
    if base:
        head += " previous [s] |"
        sep += "---|"
    L += [head, sep]
    for r in res["coeffs"]:
        line = (
            f"| `lwa coeffs --k {r['k']} --order {r['order']}` | {r['first_s']:.2f} | "
            f"{r['warm_s']:.3f} | 0.3 | {'yes' if r['warm_s'] <= 0.3 else 'no'} |"
        )
        if base:
            line += f" {r['baseline_s']:.2f} |"
        L.append(line)
    L += [
        "",
        "## Numeric beta",
        "",
        f"`lwa.theory.beta`: {res['beta_evals_per_s']:.3g} evaluations/s (target >= 1e7); "
        f"the paper's k = 3/2 closed form lambdified with numpy: "
        f"{res['paper_formula_evals_per_s']:.3g} /s.",
        "",
    ]
    return "\n".join(L)


if __name__ == "__main__":
    raise SystemExit(main())
