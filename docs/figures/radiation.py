"""Table and figure of the "Radiation rate" section of docs/pulse_models.md.

Usage::

    python docs/figures/radiation.py [--measure] [-o docs]

The chain's ``decay_per_100`` (fraction of the peak strain lost per 100 beads, k = 3/2)
is read from ``docs/figures/radiation_chain.json``; ``--measure`` first rewrites that file
from :func:`lwa.compare.sweep` (250 beads, kicks 0.5, 1, 2: the same decay to 1e-12, the
chain being scale invariant) on :data:`OMEGAS`, and from :func:`lwa.measure.measure_pulse`
(250 beads, kick 1) on :data:`NEAR` (ratios within 0.02 of eps_1, the small-d check);
about 3 min on a loaded 2-core machine.

Predictions (:mod:`lwa.exact.radiation`), each ``1 - exp(-C_n (eps - eps_n)^2)`` about
the bracketing anti-resonance whose expansion radiates least:

* **A (tangent chain)**: the registered prediction (``branch`` model): the whole chain
  linearized about the exact wave of eps_n, forced by the light beads' change of mass;
  the tail it leaves behind carries the energy away.
* **B (light-bead passage)**: the same with the heavy beads held on the exact wave (only
  the light bead is driven through the pulse).

Both are shown wherever the light bead is slaved (``lwa.models.branch.slaving_ratio``
< 1); A is registered with that rule, so it is null beyond. The target (stated before
the comparison): within 20 % of the chain, or within 1 %/100 beads absolute where the
chain loses less than 1 %/100, on the ratios that radiate measurably (chain decay above
1e-4 %/100 beads); at the anti-resonances the prediction must be 0 (the chain: <= 1e-4 %).
The script rewrites the part of docs/pulse_models.md between the ``radiation`` markers
and ``docs/figures/radiation.png``.
"""

from __future__ import annotations

import argparse
import json
import math
import re
from pathlib import Path

import numpy as np

K = 1.5
OMEGAS = (0.1, 0.154754, 0.2, 0.25, 0.27, 0.3, 0.342846, 0.35, 0.4, 0.45, 0.5, 0.6, 0.7)
#: Ratios near eps_1 (the small-d check): k -> omegas, one kick each.
NEAR = {
    1.5: (0.3228, 0.3328, 0.3378, 0.3478, 0.3528, 0.3628),
    2.0: tuple(0.3308562435930891 + d for d in (-0.01, -0.005, -0.0025, 0.0025, 0.005, 0.01)),
    2.5: tuple(0.3285713 + d for d in (-0.01, -0.005, -0.0025, 0.0025, 0.005, 0.01)),
}
HERE = Path(__file__).resolve().parent
CACHE = HERE / "radiation_chain.json"
#: The sweeps of docs/pulse_models.md (k = 2, 5/2 rows are shown from there).
SWEEPS = HERE / "pulse_models_chain.json"
SWEEP_OMEGAS = (0.1, 0.2, 0.25, 0.3, 0.4, 0.5)
#: Chain decay (fraction per 100 beads) below which a ratio does not radiate measurably:
#: 1e-4 %/100, above the floor at the anti-resonances (1.2e-7 and 8.0e-7 at eps_2, eps_1).
MEASURABLE = 1e-6


def measure() -> dict:
    """``{k: rows}``: the chain's decay on OMEGAS (sweep, k = 3/2) and NEAR (one kick)."""
    from lwa.compare import sweep
    from lwa.measure.pulse import measure_pulse

    out = {}
    for c in sweep(OMEGAS, K, models="m1", progress=False, workers=1).comparisons:
        m = c.measured()
        out.setdefault(repr(K), []).append(dict(omega=c.omega, source="sweep", **m))
    for k, oms in NEAR.items():
        for w in oms:
            m = measure_pulse(w, k=k, velocity=1.0)
            out.setdefault(repr(k), []).append(
                dict(
                    omega=w,
                    source="measure_pulse",
                    decay_per_100=m.decay_per_100,
                    settled=m.settled,
                    unsettled=list(m.unsettled),
                )
            )
    return out


def rows_of(k: float) -> list[dict]:
    """The measured rows of ``k`` (the cache; for k != 3/2 also the sweep's rows)."""
    data = json.loads(CACHE.read_text())
    rows = list(data.get(repr(k), []))
    if k != K and SWEEPS.exists():
        for r in json.loads(SWEEPS.read_text()).get(repr(k), []):
            if r["omega"] in SWEEP_OMEGAS:
                rows.append(dict(r, source="sweep"))
    return rows


def _candidates(tails, eps):
    below = max((t for t in tails if t.epsilon <= eps), key=lambda t: t.epsilon)
    above = [t for t in tails if t.epsilon > eps]
    return [below] + ([min(above, key=lambda t: t.epsilon)] if above else [])


def predictions(omega: float, k: float = K) -> dict:
    """A (registered, via the branch model) and B (prescribed heavy beads) at one ratio."""
    from lwa.cell import Cell
    from lwa.exact.radiation import antiresonance_tails, tail_response
    from lwa.models import get_model
    from lwa.models.branch import slaving_ratio

    eps = min(omega, 1 / omega)
    p = get_model("branch").predict(Cell((1.0, eps), k))
    a = p.extra["decay_per_100"]
    out = dict(A=math.nan if a is None else a, anchor=p.extra["radiation_anchor"], B=math.nan)
    out["regime"] = p.extra["regime"]
    out["slaving_ratio"] = slaving_ratio(k, eps)
    tails = antiresonance_tails(k)
    if p.extra["regime"] == "exact":
        out["B"] = 0.0
    elif out["slaving_ratio"] < 1 and eps >= tails[-1].epsilon:
        pres = [
            tail_response(k, t.epsilon, t.n, heavy="prescribed") for t in _candidates(tails, eps)
        ]
        out["B"] = min(t.decay_per_100(eps) for t in pres)
    return out


def _pct(x):
    return "–" if not math.isfinite(x) else f"{100 * x:.3g} %"


def _settled(r):
    if r.get("settled") is None:
        return "–"
    return "yes" if r["settled"] else "no (" + ", ".join(r["unsettled"]) + ")"


def _err(pred, chain):
    """Error text and verdict: ``"rel"`` (within 20 %), ``"abs"`` (only the absolute
    clause: within 1 %/100 where the chain loses less than 1 %/100), ``"no"``, or None
    (no prediction)."""
    if not math.isfinite(pred):
        return "null", None
    ok_abs = chain < 0.01 and abs(pred - chain) <= 0.01
    if chain < MEASURABLE:  # does not radiate measurably: the absolute clause only
        return f"{100 * (pred - chain):+.1e} % abs", "abs" if ok_abs else "no"
    rel = pred / chain - 1
    return f"{100 * rel:+.0f} %", "rel" if abs(rel) <= 0.2 else ("abs" if ok_abs else "no")


def table(rows: list[dict], k: float = K) -> tuple[str, list[dict]]:
    """The Markdown table of the rows of ``k`` and the points (for the figure)."""
    lines = [
        "| omega | source | chain decay / 100 | settled | slaving ratio | anchor eps_n | "
        "A: tangent chain | error | B: light-bead passage | error |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    pts = []
    for r in sorted(rows, key=lambda r: r["omega"]):
        w, chain = r["omega"], r["decay_per_100"]
        p = predictions(w, k)
        ea, oka = _err(p["A"], chain)
        eb, okb = _err(p["B"], chain)
        mark = {"rel": " ✓", "abs": " ✓ (abs)", "no": " ✗", None: ""}
        anchor = "–" if p["anchor"] is None else f"{p['anchor']:.6f}"
        lines.append(
            f"| {w:.6g} | {r['source']} | {_pct(chain)} | {_settled(r)} | "
            f"{p['slaving_ratio']:.2f} | {anchor} | {_pct(p['A'])} | {ea}{mark[oka]} | "
            f"{_pct(p['B'])} | {eb}{mark[okb]} |"
        )
        pts.append(dict(omega=w, chain=chain, **p, ok_A=oka, ok_B=okb))

    def count(key):
        own = [p[key] for p in pts if p[key] is not None]
        return (
            f"{sum(v == 'rel' for v in own)} within 20 % and {sum(v == 'abs' for v in own)} "
            f"by the absolute clause only, of the {len(own)} ratios it predicts"
        )

    summary = f"A meets the target at {count('ok_A')}; B at {count('ok_B')}."
    return "\n".join(lines) + "\n\n" + summary, pts


def figure(pts: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lwa.exact.radiation import antiresonance_tails, tail_response
    from lwa.models.branch import slaving_ratio

    tails = antiresonance_tails(K)
    grid = np.linspace(tails[-1].epsilon, 0.75, 300)
    rho = np.array([slaving_ratio(K, g) for g in grid])
    A, B = [], []
    for g in grid:
        cands = _candidates(tails, g)
        A.append(min(t.decay_per_100(g) for t in cands))
        pres = [tail_response(K, t.epsilon, t.n, heavy="prescribed") for t in cands]
        B.append(min(t.decay_per_100(g) for t in pres))
    A, B = np.array(A), np.array(B)
    slaved = rho < 1
    fig, ax = plt.subplots(figsize=(7, 4))
    floor = 1e-6
    ax.semilogy(grid[slaved], np.maximum(A[slaved], floor), "C0-", label="A: tangent chain")
    ax.semilogy(grid[slaved], np.maximum(B[slaved], floor), "C1--", label="B: light-bead passage")
    w = np.array([p["omega"] for p in pts])
    c = np.array([p["chain"] for p in pts])
    ax.semilogy(w, np.maximum(c, floor), "ko", ms=4, label="chain (250 beads)")
    for t in tails:
        ax.axvline(t.epsilon, color="0.6", lw=0.8)
        ax.text(t.epsilon, 2e-6, f" eps_{t.n}", color="0.4", fontsize=8)
    edge = grid[np.argmax(~slaved)] if np.any(~slaved) else None
    if edge is not None:
        ax.axvspan(edge, grid[-1], color="0.92", zorder=0)
        ax.text(edge, 0.5, " light bead not slaved:\n no prediction", fontsize=8, va="top")
    ax.set_xlabel("omega = light/heavy mass ratio")
    ax.set_ylabel("decay_per_100 (fraction of the peak strain)")
    ax.set_ylim(floor, 1.5)
    ax.set_title("radiation of the dimer pulse, k = 3/2 (values below 1e-6 drawn at 1e-6)")
    ax.legend(loc="lower right", fontsize=8)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--measure", action="store_true", help="rerun the chain and rewrite the cache")
    ap.add_argument("-o", "--output", default=str(HERE.parent), help="docs folder")
    args = ap.parse_args(argv)
    if args.measure:
        CACHE.write_text(json.dumps(measure(), indent=1) + "\n")
    text, pts = table(rows_of(K))
    for k in (2.0, 2.5):
        t, _ = table(rows_of(k), k)
        text += f"\n\nk = {k:g}:\n\n" + t
    docs = Path(args.output)
    page = docs / "pulse_models.md"
    body = page.read_text()
    new = re.sub(
        r"(<!-- radiation:begin -->\n).*?(<!-- radiation:end -->)",
        lambda m: m.group(1) + text + "\n" + m.group(2),
        body,
        flags=re.S,
    )
    page.write_text(new)
    figure(pts, docs / "figures" / "radiation.png")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
