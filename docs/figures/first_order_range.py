"""How far the first order about an anti-resonance holds (docs/pulse_models.md, "The
range of the first order").

Usage::

    python docs/figures/first_order_range.py [-o docs]

Simulates the 1:1 dimer (``lwa.compare.sweep``: 250 beads, kicks 0.5, 1, 2, the
settled pulse of ``lwa compare``) at light/heavy ``eps_n + d`` about an anti-resonance
``eps_n``, for ``|d|`` up to 0.02, and holds the ``core`` model (first order in ``d``)
against it: the strain FWHM, its excess over the first order (chain minus core, less the
same at the anchor), and ``decay_per_100``. The excess's exponent is the least-squares
slope of ``ln|excess|`` against ``ln|d|`` on ``0.005 <= |d| <= 0.02``, on each side,
where the excess keeps one sign, exceeds 2e-3 D, and the pulse is settled. Rewrites the
block of docs/pulse_models.md between the ``first-order-range`` markers (about 15 s on
2 cores).
"""

from __future__ import annotations

import argparse
import importlib.util
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
#: (k, index n of eps_n, 1 = the largest anti-resonance)
ANCHORS = ((2.0, 2), (2.0, 1), (2.5, 2))
DS = (-0.019, -0.015, -0.01, -0.005, -0.002, -0.001, 0.0, 0.001, 0.002, 0.005, 0.01, 0.015,
      0.02)  # fmt: skip
#: |d| of the excess's exponent fit, and the smallest excess it uses (D).
FIT = (0.005, 0.02)
FLOOR = 2e-3


def _rewrite_block():
    spec = importlib.util.spec_from_file_location("radiation_doc", HERE / "radiation.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.rewrite_block


def measure(k: float, n: int) -> tuple[float, list[dict]]:
    """eps_n and one row per d: the chain's and the core model's FWHM and decay."""
    from lwa.compare import sweep
    from lwa.exact.radiation import antiresonance_epsilons

    eps = float(antiresonance_epsilons(k)[n - 1])
    sw = sweep([eps + d for d in DS], k, models=("core",), progress=False)
    rows = []
    for d, r in zip(DS, sw.rows()):
        p = next(p for p in r["predictions"] if p["labelling"] == "heavy")
        rows.append(
            dict(
                d=d,
                fwhm=r["fwhm_strain"],
                core_fwhm=p["fwhm_strain"],
                decay=r["decay_per_100"],
                core_decay=p["decay_per_100"],
                settled=bool(r["settled"]),
            )
        )
    return eps, rows


def excess(rows: list[dict], r: dict) -> float:
    """Chain minus core FWHM at ``r``, less the same at the anchor (d = 0: the chain's
    measurement against the exact wave's grid, 3e-4 to 1e-3 D)."""
    r0 = next(q for q in rows if q["d"] == 0.0)
    return (r["fwhm"] - r["core_fwhm"]) - (r0["fwhm"] - r0["core_fwhm"])


def exponents(rows: list[dict]) -> dict:
    """The slope of ln|excess| against ln|d| on FIT, below (d < 0) and above (d > 0), over
    the settled rows whose excess exceeds FLOOR, or why not: "small" (below FLOOR at every
    row of that side), "sign" (the excess of those rows changes sign: no power of |d|),
    "few" (fewer than three of them)."""
    out = {}
    for side, sign in (("below", -1.0), ("above", 1.0)):
        sel = [
            r
            for r in rows
            if r["d"] * sign > 0 and FIT[0] <= abs(r["d"]) <= FIT[1] and r["settled"]
        ]
        if all(abs(excess(rows, r)) < FLOOR for r in rows if r["d"] * sign > 0):
            out[side] = "small"
            continue
        big = [(r, e) for r in sel if abs(e := excess(rows, r)) >= FLOOR]
        if len({e > 0 for _, e in big}) > 1:
            out[side] = "sign"
            continue
        if len(big) < 3:
            out[side] = "few"
            continue
        sel, ex = [r for r, _ in big], [e for _, e in big]
        x = np.log([abs(r["d"]) for r in sel])
        out[side] = float(np.polyfit(x, np.log(np.abs(ex)), 1)[0])
    return out


def table(k: float, n: int) -> str:
    eps, rows = measure(k, n)
    head = (
        f"k = {k:g}, about eps_{n} = {eps:.7g}:\n\n"
        "| d | chain FWHM | core FWHM | error | excess | chain decay / 100 "
        "| core decay / 100 | error | settled |\n|---|---|---|---|---|---|---|---|---|\n"
    )
    body = ""
    for r in rows:
        e = r["core_fwhm"] / r["fwhm"] - 1.0
        de = (r["core_decay"] / r["decay"] - 1.0) if r["d"] != 0.0 else float("nan")
        body += (
            f"| {r['d']:+.3f} | {r['fwhm']:.4f} | {r['core_fwhm']:.4f} | {100 * e:+.1f} % | "
            f"{excess(rows, r):+.4f} | {100 * r['decay']:.4g} % | "
            f"{100 * r['core_decay']:.4g} % | "
            + ("–" if r["d"] == 0.0 else f"{100 * de:+.0f} %")
            + f" | {'yes' if r['settled'] else 'no'} |\n"
        )
    x = exponents(rows)
    slope = (rows[DS.index(0.001)]["fwhm"] - rows[DS.index(-0.001)]["fwhm"]) / 0.002
    core_slope = (rows[DS.index(0.001)]["core_fwhm"] - rows[DS.index(-0.001)]["core_fwhm"]) / 0.002

    def grows(side):
        p = x[side]
        if p == "small":
            return f"stays below {FLOOR:g} D"
        if p == "sign":
            return "changes sign (not a power of |d|)"
        if p == "few":
            return f"exceeds {FLOOR:g} D at fewer than three settled rows (not fitted)"
        return f"grows like |d|^{p:.2f}"

    tail = (
        f"\nThe chain's FWHM slope at the anchor (d = ±0.001) {slope:.2f} D per unit eps, the "
        f"core's {core_slope:.2f}; on |d| = {FIT[0]:g}–{FIT[1]:g} (settled rows) the excess "
        f"{grows('below')} below and {grows('above')} above.\n"
    )
    return head + body + tail


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-o", "--output", default=str(HERE.parent), help="docs folder")
    args = ap.parse_args(argv)
    text = "\n".join(table(k, n) for k, n in ANCHORS).rstrip("\n")
    _rewrite_block()(Path(args.output) / "pulse_models.md", "first-order-range", text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
