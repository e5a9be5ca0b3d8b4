"""Tables and figure of docs/pulse_models.md: every model of the pulse against the chain.

Usage::

    python docs/figures/pulse_models.py [--cache docs/figures/pulse_models_chain.json]
        [--no-passage] [-o docs]

Runs :func:`lwa.compare.sweep` (250 beads, velocities 0.5, 1, 2) for k = 3/2 on the
omega list below and for k = 2, 5/2 on a shorter sweep (``--cache`` reuses or writes
the measured numbers; about 3 min on a loaded 2-core machine), evaluates every model
on the same cells (m1 with the heavy bead as m1, as in the paper) and rewrites the part
of ``docs/pulse_models.md`` between the ``tables`` markers, and the figure
``docs/figures/pulse_models.png``. Errors are (model - chain)/chain.

Targets (per row): where the chain has a localized travelling wave (the exact model
exists: monomer, anti-resonances) 1 % on the strain FWHM and 1 % on ``B/V_s^p``; where
the chain's pulse is settled (:func:`lwa.measure.settled_failures`: it loses <= 5 % per
100 beads and its width has converged) 5 % / 3 %; none elsewhere.

The *passage estimate* of the radiation (a direction measured here, not a registered
model; ``--no-passage`` skips it): the heavy beads move as the best localized profile of
:func:`lwa.exact.dimer_wave` prescribes, a light bead starts at rest ahead of the pulse
and is integrated through it (its own equation, Hertz contacts); the energy it keeps,
``e``, is taken from the pulse once per cell (2 beads), ``E ~ B^(k+1)``, so
``decay_per_100 = 1 - exp(-50 e / ((k+1) E))`` with ``E`` the wave's energy. The same
with the light beads prescribed and a heavy bead integrated gives ``e_heavy``. Third,
the heavy beads move as the *exact* wave of a neighbouring anti-resonance ``eps_n`` and
the light bead of mass omega is integrated (the pulse near ``eps_n`` as the exact wave
with a light bead of the wrong mass; zero at ``eps_n`` by construction).
"""

from __future__ import annotations

import argparse
import json
import math
import re
from pathlib import Path

import numpy as np

from lwa.cell import Cell
from lwa.models import get_model

MODELS = ("m1", "twofield", "pade", "exact", "branch", "core")
#: k -> omegas; for k = 3/2 the list of the question plus points in the radiating bands.
OMEGAS = {
    1.5: (0.05, 0.1, 0.154754, 0.2, 0.25, 0.27, 0.3, 0.342846, 0.4, 0.45, 0.5, 0.6, 0.7,
          0.8, 0.85, 0.9, 0.95, 1.0, 3.7037),
    2.0: (0.05, 0.1, 0.118981, 0.2, 0.25, 0.3, 0.330856, 0.4, 0.5, 0.7, 0.8, 0.9, 0.95, 1.0),
    2.5: (0.05, 0.1, 0.112922, 0.2, 0.25, 0.3, 0.328571, 0.4, 0.5, 0.7, 0.8, 0.9, 0.95, 1.0),
}  # fmt: skip
QUESTION = (0.05, 0.1, 0.154754, 0.2, 0.3, 0.342846, 0.4, 0.8, 0.9, 1.0, 3.7037)
PASSAGE_OMEGAS = (0.1, 0.154754, 0.2, 0.25, 0.27, 0.3, 0.342846, 0.4, 0.45, 0.5)
#: The first anti-resonances (Fourier minima of lwa.exact.antiresonances, docs/exact.md).
ANTIRESONANCES = {
    1.5: (0.3428458, 0.1547515, 0.0901278),
    2.0: (0.3308563, 0.1189814, 0.0679564),
    2.5: (0.3285713, 0.1129219, 0.0622467),
}


def measured(cache: Path | None) -> dict:
    """``{k: [row, ...]}``: omega, fwhm_strain, amplitude_constant, decay_per_100, settled."""
    if cache is not None and cache.exists():
        data = json.loads(cache.read_text())
        return {float(k): rows for k, rows in data.items()}
    from lwa.compare import sweep

    out = {}
    for k, oms in OMEGAS.items():
        sw = sweep(oms, k, models="m1", progress=False)
        out[k] = [
            dict(
                omega=c.omega,
                fwhm_strain=c.fwhm_strain,
                fwhm_force=c.fwhm_force,
                amplitude_constant=c.amplitude_constant,
                settled=c.settled,
                unsettled=list(c.unsettled),
                decay_per_100=c.measured()["decay_per_100"],
            )
            for c in sw.comparisons
        ]
    if cache is not None:
        cache.write_text(json.dumps({str(k): v for k, v in out.items()}, indent=1))
    return out


def cell_of(model: str, omega: float, k: float) -> Cell:
    """The cell a model is given: m1 with the heavy bead first, the others as labelled."""
    if omega == 1.0:
        return Cell.monomer(k)
    return Cell.dimer(min(omega, 1.0 / omega) if model == "m1" else omega, k)


def target(row: dict, k: float) -> tuple[float, float] | None:
    """(FWHM, amplitude) tolerance of a row, or None (see the module docstring)."""
    if get_model("exact").exists(cell_of("exact", row["omega"], k)):
        return 0.01, 0.01
    if row["settled"]:
        return 0.05, 0.03
    return None


def errors(data: dict) -> dict:
    """``{(k, omega, model): (err_fwhm, err_amp, decay_prediction, symmetric)}``."""
    out = {}
    for k, rows in data.items():
        for r in rows:
            w = r["omega"]
            for m in MODELS:
                model = get_model(m)
                p = model.predict(cell_of(m, w, k))
                ef = p.fwhm_strain / r["fwhm_strain"] - 1
                ea = p.amplitude_constant / r["amplitude_constant"] - 1
                if w == 1.0:
                    sym = True
                else:
                    q = model.predict(Cell.dimer(1.0 / w, k))
                    pp = model.predict(Cell.dimer(w, k))
                    same = (pp.fwhm_strain, pp.amplitude_constant)
                    other = (q.fwhm_strain, q.amplitude_constant)
                    close = [
                        abs(a - b) <= 1e-9 * abs(a) or not (math.isfinite(a) or math.isfinite(b))
                        for a, b in zip(same, other, strict=True)
                    ]
                    sym = all(close)
                out[k, w, m] = (ef, ea, p.extra.get("decay_per_100"), sym)
    return out


def _pct(x, digits=1):
    return "–" if x is None or not math.isfinite(x) else f"{100 * x:+.{digits}f} %"


def _mark(e, tol):
    if tol is None or not math.isfinite(e[0]) or not math.isfinite(e[1]):
        return ""
    ok = abs(e[0]) <= tol[0] and abs(e[1]) <= tol[1]
    return " ✓" if ok else " ✗"


def row_table(data: dict, errs: dict, k: float) -> str:
    """One row per omega: the chain and each model's FWHM / amplitude errors."""
    head = ["omega", "chain FWHM (D)", "chain B/V_s^p", "decay / 100", "settled", "target"]
    head += [f"{m}: FWHM / B/V_s^p" for m in MODELS]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in data[k]:
        w, tol = r["omega"], target(r, k)
        st = "yes" if r["settled"] else "no (" + ", ".join(r["unsettled"]) + ")"
        tt = "–" if tol is None else f"{tol[0]:.0%} / {tol[1]:.0%}"
        cells = [
            f"{w:g}" + (" *" if k == 1.5 and w in QUESTION else ""),
            f"{r['fwhm_strain']:.4f}",
            f"{r['amplitude_constant']:.4f}",
            f"{100 * r['decay_per_100']:.2f} %",
            st,
            tt,
        ]
        for m in MODELS:
            e = errs[k, w, m]
            txt = "no wave" if not math.isfinite(e[0]) else f"{_pct(e[0])} / {_pct(e[1])}"
            cells.append(txt + _mark(e, tol))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def summary(data: dict, errs: dict, question_only: bool) -> str:
    """Per model and k: targets met over the rows that have one, worst miss, symmetry."""
    head = ["model", "k", "rows with a target", "met", "missed (omega: FWHM / B/V_s^p)"]
    head += ["omega <-> 1/omega (1e-9)", "predicts decay_per_100"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m in MODELS:
        for k, rows in data.items():
            n = met = 0
            missed, sym, dec = [], True, False
            for r in rows:
                w = r["omega"]
                e = errs[k, w, m]
                sym &= e[3]
                dec |= e[2] is not None
                tol = target(r, k)
                if tol is None or (question_only and k == 1.5 and w not in QUESTION):
                    continue
                n += 1
                if _mark(e, tol) == " ✓":
                    met += 1
                else:
                    txt = "no wave" if not math.isfinite(e[0]) else f"{_pct(e[0])} / {_pct(e[1])}"
                    missed.append(f"{w:g}: {txt}")
            lines.append(
                f"| {m} | {k:g} | {n} | {met} | {'; '.join(missed) or 'none'} | "
                f"{'same' if sym else 'differs'} | {'yes' if dec else 'no (null)'} |"
            )
    return "\n".join(lines)


def passage(k: float, eps: float, eps_n: float | None = None) -> dict:
    """The passage estimate of the radiation (module docstring).

    With ``eps_n``: the heavy beads move as the exact wave of the anti-resonance
    ``eps_n`` and the light bead (mass ``eps``) is integrated through it (``light``;
    ``heavy`` is then not computed).
    """
    from scipy.integrate import solve_ivp
    from scipy.interpolate import CubicSpline

    from lwa.exact import dimer_wave

    d = dimer_wave(k, eps if eps_n is None else eps_n)
    xi, s = d.xi, d.strain
    L = xi[-1] - xi[0]

    def sa(z):
        return np.interp(z, xi, s, 0.0, 0.0)

    def F(r):
        return np.maximum(r, 0.0) ** k

    def V(r):
        return np.maximum(r, 0.0) ** (k + 1) / (k + 1)

    # heavy bead 0: u0(t) - u0(t - 2) = s_a(-t) + s_b(1 - t), s_b(x) = s_a(-x), c = 1
    t0, t1 = -L / 2 - 2, L / 2 + 4
    J = np.arange(0, int(L) + 4)
    tg = np.arange(t0 - 4, t1 + 6, 0.005)
    U0 = CubicSpline(tg, (sa(2 * J[None, :] - tg[:, None]) + sa(tg[:, None] - 2 * J - 1)).sum(1))

    def light(t):  # the light bead 1 of the profile: u0 - s_a(-t)
        return U0(t) - sa(-t)

    sol = solve_ivp(
        lambda t, y: [y[1], (F(U0(t) - y[0]) - F(y[0] - U0(t - 2))) / eps],
        (t0, t1),
        [0.0, 0.0],
        rtol=1e-10,
        atol=1e-13,
        max_step=0.02,
    )
    u1, v1 = sol.y[:, -1]
    e_light = 0.5 * eps * v1**2 + V(U0(t1) - u1) + V(u1 - U0(t1 - 2))
    tq = np.arange(t0, t1, 0.01)
    vh_, vl_ = U0.derivative()(tq), U0.derivative()(tq) + np.gradient(sa(-tq), tq)
    dens = 0.5 * vh_**2 + 0.5 * eps * vl_**2 + V(sa(-tq)) + V(sa(tq - 1))
    E = 0.5 * np.trapezoid(dens, tq)  # sum over the cells at one time, c = 1, cell 2 D

    def rate(e):
        return 1.0 - math.exp(-50.0 * e / ((k + 1) * E))

    if eps_n is not None:
        return dict(light=rate(float(e_light)))
    sol = solve_ivp(
        lambda t, y: [y[1], F(light(t) - y[0]) - F(y[0] - light(t - 2))],
        (t0, t1 + 2),
        [0.0, 0.0],
        rtol=1e-10,
        atol=1e-13,
        max_step=0.02,
    )
    uh, vh = sol.y[:, -1]
    rest = U0(t1)  # where the profile leaves the heavy bead
    e_heavy = (
        0.5 * vh**2
        + V(light(t1 + 2) - uh)
        + V(uh - light(t1))
        - V(light(t1 + 2) - rest)
        - V(rest - light(t1))
    )
    return dict(
        residual=d.residual,
        tail=d.tail_amplitude,
        light=rate(float(e_light)),
        heavy=rate(float(e_heavy)),
    )


def passage_table(data: dict) -> str:
    """The passage estimates against the chain's decay at k = 3/2."""
    rows = {r["omega"]: r for r in data[1.5]}
    lines = [
        "| omega | chain decay / 100 | best localized profile: light bead | "
        "same: heavy bead | exact wave of the anti-resonance above | "
        "exact wave of the anti-resonance below | dimer_wave residual | tail_amplitude |",
        "|---|---|---|---|---|---|---|---|",
    ]

    def est(w, en, chain):
        if en is None:
            return "–"
        d = passage(1.5, w, en)["light"]
        rel = f", {_pct(d / chain - 1, 0)}" if chain > 0.005 else ""
        return f"{100 * d:.3g} % (eps_n = {en:g}{rel})"

    for w in PASSAGE_OMEGAS:
        p = passage(1.5, w)
        chain = rows[w]["decay_per_100"]
        above = min((e for e in ANTIRESONANCES[1.5] if e > w * (1 + 1e-4)), default=None)
        below = max((e for e in ANTIRESONANCES[1.5] if e < w * (1 - 1e-4)), default=None)
        lines.append(
            f"| {w:g} | {100 * chain:.2f} % | {100 * p['light']:.3g} % | "
            f"{100 * p['heavy']:.3g} % | {est(w, above, chain)} | {est(w, below, chain)} | "
            f"{p['residual']:.2g} | {p['tail']:.2g} |"
        )
    return "\n".join(lines)


def nearest_table(data: dict) -> str:
    """The exact wave of the nearest anti-resonance (in omega) against the settled chain.

    Rows: the settled omega from the lowest tabulated anti-resonance to 0.45 (the slaved
    side of the radiating band).
    """
    from lwa.exact import dimer_wave

    lines = [
        "| k | omega | nearest eps_n | FWHM | B/V_s^p | target met |",
        "|---|---|---|---|---|---|",
    ]
    for k in sorted(data):
        ars = ANTIRESONANCES[k]
        for r in data[k]:
            w = r["omega"]
            if not r["settled"] or not min(ars) <= w <= 0.45:
                continue
            e = min(ars, key=lambda a: abs(a - w))
            x = dimer_wave(k, e)
            err = (
                x.fwhm_strain / r["fwhm_strain"] - 1,
                x.amplitude_constant / r["amplitude_constant"] - 1,
            )
            lines.append(
                f"| {k:g} | {w:g} | {e:g} | {_pct(err[0])} | {_pct(err[1])} |"
                f"{_mark(err, target(r, k)) or ' –'} |"
            )
    return "\n".join(lines)


def figure(data: dict, path: Path):
    """FWHM, amplitude constant and decay against omega; anti-resonances marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ks = sorted(data)
    fig, axes = plt.subplots(3, len(ks), figsize=(4.4 * len(ks), 9), sharex=True)
    grid = np.linspace(0.03, 1.0, 98)
    for j, k in enumerate(ks):
        rows = [r for r in data[k] if r["omega"] <= 1]
        om = np.array([r["omega"] for r in rows])
        st = np.array([r["settled"] for r in rows])
        for i, q in enumerate(("fwhm_strain", "amplitude_constant")):
            ax = axes[i, j]
            v = np.array([r[q] for r in rows])
            ax.plot(om[st], v[st], "ko", label="chain, settled")
            ax.plot(om[~st], v[~st], "o", mfc="none", mec="0.5", label="chain, not settled")
            for m in ("m1", "twofield", "pade", "branch", "core"):
                model = get_model(m)
                ys = [getattr(model.predict(cell_of(m, w, k)), q) for w in grid]
                ax.plot(grid, ys, label=m, **dict(model.style))
            ex = [r for r in rows if target(r, k) == (0.01, 0.01)]
            for r in ex:
                ax.axvline(r["omega"], color="0.85", lw=0.8, zorder=0)
            ax.set_ylabel("strain FWHM (D)" if i == 0 else "B / V_s^(2/(k-1))")
            if i == 0:
                ax.set_title(f"k = {k:g}")
                ax.set_ylim(0.8, 4.0)
            else:
                ax.set_ylim(0.8 * min(v[st]), 1.15 * max(v[st]))
        ax = axes[2, j]
        d = np.array([max(r["decay_per_100"], 1e-6) for r in rows])
        ax.semilogy(om, 100 * d, "ko-", ms=3)
        ax.axhline(5, color="r", lw=0.8)
        ax.set_ylabel("chain: decay per 100 beads (%)")
        ax.set_xlabel("omega = m_light / m_heavy")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cache", type=Path)
    ap.add_argument("--no-passage", action="store_true")
    ap.add_argument("-o", "--output", type=Path, default=Path(__file__).parents[1])
    args = ap.parse_args(argv)
    data = measured(args.cache)
    errs = errors(data)
    parts = ["Summary over the question's omega list (k = 3/2, marked *) and the sweeps "
             "(k = 2, 5/2):", "", summary(data, errs, True), ""]  # fmt: skip
    for k in sorted(data):
        title = f"k = {k:g} (✓/✗: the row's target met/missed):"
        parts += [title, "", row_table(data, errs, k), ""]
    if not args.no_passage:
        parts += ["Passage estimate of the radiation, k = 3/2:", "", passage_table(data), ""]
    parts += [
        "The exact wave of the nearest anti-resonance (a direction, not registered):",
        "",
        nearest_table(data),
        "",
    ]
    doc = args.output / "pulse_models.md"
    text = doc.read_text()
    block = "<!-- tables:begin -->\n" + "\n".join(parts) + "<!-- tables:end -->"
    doc.write_text(re.sub(r"<!-- tables:begin -->.*<!-- tables:end -->", block, text, flags=re.S))
    figure(data, args.output / "figures" / "pulse_models.png")


if __name__ == "__main__":
    main()
