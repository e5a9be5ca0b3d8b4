"""Table and figure of the "Radiation rate" section of docs/pulse_models.md.

Usage::

    python docs/figures/radiation.py [--measure] [-o docs]

The chain's ``decay_per_100`` (fraction of the peak strain lost per 100 beads, k = 3/2)
is read from ``docs/figures/radiation_chain.json``; ``--measure`` first rewrites that file
from :func:`lwa.compare.sweep` (250 beads, kicks 0.5, 1, 2: the same decay to 1e-12, the
chain being scale invariant) on :data:`OMEGAS`, and from :func:`lwa.measure.measure_pulse`
(250 beads, kick 1) on :data:`NEAR` (ratios within 0.02 of eps_1, the small-d check);
about 3 min on a loaded 2-core machine.

Predictions (:mod:`lwa.exact.radiation`):

* **S (seeded chain)**: the chain's own equations at the actual mass (120 beads) started
  on the exact wave nearest in ratio (a located anti-resonance or the monomer), the energy
  left behind over ~90 beads measured (a simulation seeded by the theory; the chain
  itself, so no model's entry).
* **A (tangent chain)**: the registered prediction (``branch`` model's
  ``decay_per_100``): ``1 - exp(-C_n (eps - eps_n)^2)``, the chain linearized about the
  exact wave of eps_n, forced by the light beads' change of mass, about the bracketing
  anti-resonance whose expansion radiates least.
* **A2 (second order)**: A with the tail to second order in eps - eps_n, same rule.
* **core, velocities**: A about the *nearest* anchor, a located anti-resonance or the
  monomer (about the monomer the tangent chain of :mod:`lwa.exact.radiation_monomer`),
  at every ratio: the energy of the tail's velocities alone.
* **core**: the ``core`` model's ``decay_per_100``
  (:func:`lwa.exact.pulse_core.core_decay`): the same plus the contact energy of the
  overlap the first-order tail keeps at the pulse's rear edge (order ``|d|^(k+1)``).

S is computed at every ratio above the smallest located anti-resonance (seeded from the
nearest of the anti-resonances and the monomer); A and A2 are shown where the light bead
is slaved (``lwa.models.branch.slaving_ratio`` < 1), null beyond. The target (stated
before the comparison): within 30 % of the chain where the chain loses 0.5-30 % per 100
beads, and <= 0.2 %/100 at the anti-resonances; the other rows have no verdict.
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
SWEEP_OMEGAS = (0.05, 0.1, 0.2, 0.25, 0.3, 0.4, 0.5, 0.7, 0.8, 0.85, 0.9, 0.95)
#: The target's band of the chain's decay (fraction per 100 beads), its relative
#: tolerance, and the largest prediction allowed at an anti-resonance.
BAND = (0.005, 0.30)
TOLERANCE = 0.30
AT_ANTIRESONANCE = 0.002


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
    """The measured rows of ``k``: the cache, and the sweep's rows of SWEEP_OMEGAS and
    of the anti-resonances."""
    data = json.loads(CACHE.read_text())
    rows = list(data.get(repr(k), []))
    from lwa.exact.radiation import antiresonance_tails

    have = {round(r["omega"], 9) for r in rows}
    eps_n = [t.epsilon for t in antiresonance_tails(k)]
    if SWEEPS.exists():
        for r in json.loads(SWEEPS.read_text()).get(repr(k), []):
            w = r["omega"]
            wanted = w in SWEEP_OMEGAS or any(abs(w - e) < 1e-5 for e in eps_n)
            if wanted and round(w, 9) not in have:
                rows.append(dict(r, source="sweep"))
    return rows


def _candidates(tails, eps):
    below = max((t for t in tails if t.epsilon <= eps), key=lambda t: t.epsilon)
    above = [t for t in tails if t.epsilon > eps]
    return [below] + ([min(above, key=lambda t: t.epsilon)] if above else [])


def predictions(omega: float, k: float = K) -> dict:
    """S (the seeded chain), A (registered, the branch model's entry where the light bead
    is slaved) and A2."""
    from lwa.cell import Cell
    from lwa.exact.radiation import antiresonance_tails, radiation_rate
    from lwa.models import get_model
    from lwa.models.branch import slaving_ratio

    eps = min(omega, 1 / omega)
    p = get_model("branch").predict(Cell((1.0, eps), k))
    if p.extra["regime"] == "exact":
        out = dict(S=0.0, anchor=None)
    else:
        r = radiation_rate(k, eps, method="seeded")
        out = dict(S=r.decay_per_100, anchor=r.seed if math.isfinite(r.decay_per_100) else None)
    out["regime"] = p.extra["regime"]
    out["slaving_ratio"] = slaving_ratio(k, eps)
    tails = antiresonance_tails(k)
    out["A"] = out["A2"] = math.nan
    if p.extra["regime"] == "exact":
        out["A"] = out["A2"] = 0.0
    elif out["slaving_ratio"] < 1 and eps >= tails[-1].epsilon:
        out["A"] = radiation_rate(k, eps).decay_per_100
        out["A2"] = radiation_rate(k, eps, method="second").decay_per_100
    extra = get_model("core").predict(Cell((1.0, eps), k)).extra
    out["core1"], out["core"] = extra["decay_first_order"], extra["decay_per_100"]
    return out


def _pct(x):
    return "–" if not math.isfinite(x) else f"{100 * x:.3g} %"


def _settled(r):
    if r.get("settled") is None:
        return "–"
    return "yes" if r["settled"] else "no (" + ", ".join(r["unsettled"]) + ")"


def _err(pred, chain, exact):
    """Error text and verdict: ``"ok"``/``"no"`` where the target applies (the chain in
    BAND, or an anti-resonance), ``"-"`` where it does not, None (no prediction)."""
    if not math.isfinite(pred):
        return "null", None
    if exact:
        return f"{100 * pred:.2g} %", "ok" if pred <= AT_ANTIRESONANCE else "no"
    rel = pred / chain - 1 if chain > 0 else math.inf
    text = f"{100 * rel:+.0f} %" if math.isfinite(rel) else "–"
    if not BAND[0] <= chain <= BAND[1]:
        return text, "-"
    return text, "ok" if abs(rel) <= TOLERANCE else "no"


def table(rows: list[dict], k: float = K) -> tuple[str, list[dict]]:
    """The Markdown table of the rows of ``k`` and the points (for the figure)."""
    lines = [
        "| omega | source | chain decay / 100 | settled | slaving ratio | seed eps_n | "
        "S: seeded chain | error | A: tangent chain | error | A2: second order | error | "
        "core, velocities alone | error | core: velocities + overlap | error |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    mark = {"ok": " ✓", "no": " ✗", "-": "", None: ""}
    pts = []
    for r in sorted(rows, key=lambda r: r["omega"]):
        w, chain = r["omega"], r["decay_per_100"]
        p = predictions(w, k)
        exact = p["regime"] == "exact"
        cells = []
        for key in ("S", "A", "A2", "core1", "core"):
            e, ok = _err(p[key], chain, exact)
            cells.append(f"{_pct(p[key])} | {e}{mark[ok]}")
            p["ok_" + key] = ok
        anchor = "–" if p["anchor"] is None or exact else f"{p['anchor']:.6g}"
        lines.append(
            f"| {w:.6g} | {r['source']} | {_pct(chain)} | {_settled(r)} | "
            f"{p['slaving_ratio']:.2f} | {anchor} | " + " | ".join(cells) + " |"
        )
        in_band = exact or BAND[0] <= chain <= BAND[1]
        pts.append(dict(omega=w, chain=chain, in_band=in_band, **p))

    def count(key):
        own = [p["ok_" + key] for p in pts if p["in_band"]]
        return f"{sum(v == 'ok' for v in own)} of {len(own)}"

    n_null = sum(1 for p in pts if p["in_band"] and p["ok_S"] is None)
    summary = (
        f"Target rows (chain 0.5–30 %/100 beads, or an anti-resonance): S meets it at "
        f"{count('S')} ({n_null} null), A at {count('A')}, A2 at {count('A2')} (A and A2 "
        f"null where the light bead is not slaved), core at {count('core')} (its tail's "
        f"velocities alone: {count('core1')})."
    )
    return "\n".join(lines) + "\n\n" + summary, pts


def figure(pts_of: dict, path: Path) -> None:
    """decay_per_100 against omega for each k: chain, S (points), A and A2 (curves, where
    the light bead is slaved)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lwa.cell import Cell
    from lwa.exact.radiation import antiresonance_tails, second_order_tail
    from lwa.models import get_model
    from lwa.models.branch import slaving_ratio

    floor = 1e-6
    fig, axes = plt.subplots(1, len(pts_of), figsize=(5 * len(pts_of), 4), sharey=True)
    for ax, (k, pts) in zip(np.atleast_1d(axes), pts_of.items()):
        tails = antiresonance_tails(k)
        grid = np.linspace(tails[-1].epsilon, 0.95, 300)
        A, A2 = [], []
        for g in grid:
            cands = _candidates(tails, g)
            A.append(min(t.decay_per_100(g) for t in cands))
            A2.append(min(second_order_tail(k, t.epsilon, t.n).decay_per_100(g) for t in cands))
        slaved = np.array([slaving_ratio(k, g) for g in grid]) < 1
        A, A2 = np.where(slaved, A, np.nan), np.where(slaved, A2, np.nan)
        ax.semilogy(
            grid, np.maximum(A, floor), "C0-", lw=1, label="A: tangent chain (branch model)"
        )
        ax.semilogy(grid, np.maximum(A2, floor), "C2:", lw=1, label="A2: second order")
        cg = np.linspace(tails[-1].epsilon, 0.999, 300)
        ex = [get_model("core").predict(Cell((1.0, g), k)).extra for g in cg]
        core1 = [e["decay_first_order"] for e in ex]
        core = [e["decay_per_100"] for e in ex]
        ax.semilogy(cg, np.maximum(core1, floor), "C9:", lw=1, label="core: velocities alone")
        ax.semilogy(cg, np.maximum(core, floor), "C9-.", lw=1.2,
                    label="core: velocities + overlap")  # fmt: skip
        w = np.array([p["omega"] for p in pts])
        ax.semilogy(w, np.maximum([p["chain"] for p in pts], floor), "ko", ms=4,
                    label="chain (250 beads)")  # fmt: skip
        sv = np.array([p["S"] for p in pts])
        ok = np.isfinite(sv)
        ax.semilogy(w[ok], np.maximum(sv[ok], floor), "C3x", ms=7, label="S: seeded chain")
        for t in tails:
            ax.axvline(t.epsilon, color="0.6", lw=0.8)
            # staggered heights: the smaller anti-resonances lie close together
            ax.text(t.epsilon, 2e-6 * 4.0 ** (t.n - 1), f" eps_{t.n}", color="0.4", fontsize=8)
        ax.set_xlabel("omega = light/heavy mass ratio")
        ax.set_title(f"k = {k:g}")
        ax.set_ylim(floor, 1.5)
    np.atleast_1d(axes)[0].set_ylabel(
        "decay_per_100: fraction of the peak strain lost per 100 beads\n(below 1e-6 drawn at 1e-6)"
    )
    np.atleast_1d(axes)[0].legend(loc=(0.5, 0.1), fontsize=7)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def rewrite_block(page: Path, marker: str, text: str) -> None:
    """Replace what lies between the ``<!-- marker:begin -->`` and ``<!-- marker:end -->``
    lines of ``page`` with ``text``."""
    body = page.read_text()
    new = re.sub(
        rf"(<!-- {marker}:begin -->\n).*?(<!-- {marker}:end -->)",
        lambda m: m.group(1) + text + "\n" + m.group(2),
        body,
        flags=re.S,
    )
    page.write_text(new)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--measure", action="store_true", help="rerun the chain and rewrite the cache")
    ap.add_argument("-o", "--output", default=str(HERE.parent), help="docs folder")
    args = ap.parse_args(argv)
    if args.measure:
        CACHE.write_text(json.dumps(measure(), indent=1) + "\n")
    text, pts = table(rows_of(K))
    pts_of = {K: pts}
    for k in (2.0, 2.5):
        t, pts_of[k] = table(rows_of(k), k)
        text += f"\n\nk = {k:g}:\n\n" + t
    docs = Path(args.output)
    rewrite_block(docs / "pulse_models.md", "radiation", text)
    figure(pts_of, docs / "figures" / "radiation.png")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
