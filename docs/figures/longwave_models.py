"""Figure and table of docs/longwave_models.md: every long-wave model against the chain.

Usage::

    python docs/figures/longwave_models.py [--cache sweep.json] [-o docs/figures]

Runs :func:`lwa.compare.sweep` for k = 3/2, 2, 5/2 on omega = 0.05, 0.10, ..., 1 and 0.27
(about 1 min on 2 cores; ``--cache`` reuses or writes the measured numbers), evaluates
every registered model on the same cells (the m1 closure with the heavy bead as m1, as in
the paper) and writes ``longwave_models_fwhm.png`` and, to stdout, the Markdown tables:
the models' errors, the measured decay and settling of every omega, and the settled
widths that bound a model whose width does not increase with omega. Errors are
(model - measured)/measured; "worst" is over the settled omega <= 1 (settled: the
definition of :func:`lwa.measure.settled_failures`); the monomer columns are against the
exact travelling wave (:func:`lwa.exact.monomer_wave`).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from lwa.cell import Cell
from lwa.models import get_model

KS = (1.5, 2.0, 2.5)
MODELS = ("m1", "twofield", "pade")
OMEGAS = tuple(sorted({*np.round(np.linspace(0.05, 1.0, 20), 4).tolist(), 0.27}))


def measured(cache: Path | None) -> dict:
    """``{k: [row, ...]}`` with omega, fwhm_strain, fwhm_force, amplitude_constant, settled,
    unsettled (the failed criteria) and decay_per_100."""
    if cache is not None and cache.exists():
        data = json.loads(cache.read_text())
        return {float(k): rows for k, rows in data.items()}
    from lwa.compare import sweep

    out = {}
    for k in KS:
        sw = sweep(OMEGAS, k, models="m1", progress=False)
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


def predictions(model: str, omega: float, k: float) -> tuple[float, float, float]:
    """(fwhm_strain, fwhm_force, amplitude_constant) of a model, heavy bead first."""
    cell = Cell.dimer(min(omega, 1.0 / omega), k)
    p = get_model(model).predict(cell)
    return p.fwhm_strain, p.fwhm_force, p.amplitude_constant


def _pct(x):
    return "no solution" if not math.isfinite(x) else f"{100 * x:+.1f} %"


def table(data: dict) -> str:
    lines = [
        "| model | k | FWHM @ monomer | B/V_s^p @ monomer | FWHM @ 0.27 | B/V_s^p @ 0.27 "
        "| worst FWHM, settled omega | worst B/V_s^p, settled omega | no solution (settled) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for model in MODELS:
        for k in KS:
            rows = data[k]
            errs = []
            for r in rows:
                f, _, a = predictions(model, r["omega"], k)
                errs.append(
                    (r["omega"], f / r["fwhm_strain"] - 1, a / r["amplitude_constant"] - 1, r)
                )
            from lwa.exact import monomer_wave

            ex = monomer_wave(k)  # the monomer's exact travelling wave
            f1, _, a1 = predictions(model, 1.0, k)
            mono = (1.0, f1 / ex.fwhm_strain - 1, a1 / ex.amplitude_constant - 1)
            at27 = [e for e in errs if abs(e[0] - 0.27) < 1e-9][0]
            settled = [e for e in errs if e[3]["settled"]]
            ok = [e for e in settled if math.isfinite(e[1])]
            missing = [e[0] for e in settled if not math.isfinite(e[1])]
            wf = max(ok, key=lambda e: abs(e[1]))
            wa = max(ok, key=lambda e: abs(e[2]))
            miss = f"{min(missing):g}-{max(missing):g}" if missing else ""
            lines.append(
                f"| {model} | {k:g} | {_pct(mono[1])} | {_pct(mono[2])} | {_pct(at27[1])} "
                f"| {_pct(at27[2])} | {_pct(wf[1])} ({wf[0]:g}) | {_pct(wa[2])} ({wa[0]:g}) "
                f"| {miss} |"
            )
    return "\n".join(lines)


def settling_table(data: dict) -> str:
    """Decay per 100 beads and settled (and which criteria fail) at every omega and k;
    "without the decay bound": the verdict of the other criteria alone."""
    lines = [
        "| omega | " + " | ".join(f"k = {k:g}: decay / 100 beads, settled" for k in KS) + " |",
        "|---|" + "---|" * len(KS),
    ]
    for i, om in enumerate(data[KS[0]]):
        cells = [f"{om['omega']:g}"]
        for k in KS:
            r = data[k][i]
            others = [f for f in r["unsettled"] if f != "decay"]
            verdict = "yes" if r["settled"] else "no (" + ", ".join(r["unsettled"]) + ")"
            if not r["settled"] and not others:
                verdict += "; yes without the decay bound"
            cells.append(f"{100 * r['decay_per_100']:.2f} % {verdict}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def monotone_bound(data: dict, lo: float = 0.0, hi: float = 0.45, tol: float = 0.05) -> str:
    """For each k, the pair of settled omegas ``a < b`` in ``[lo, hi]`` that most constrains a
    model whose width does not increase with omega: such a model is within ``tol`` of both
    only if ``(1 + tol) w_a >= (1 - tol) w_b``."""
    lines = []
    for k in KS:
        rows = [r for r in data[k] if r["settled"] and lo <= r["omega"] <= hi]
        best = None
        for a in rows:
            for b in rows:
                if a["omega"] < b["omega"]:
                    gap = (1 - tol) * b["fwhm_strain"] - (1 + tol) * a["fwhm_strain"]
                    if best is None or gap > best[0]:
                        best = (gap, a, b)
        widths = ", ".join(f"{r['fwhm_strain']:.3f} ({r['omega']:g})" for r in rows)
        if best is None:
            lines.append(f"* k = {k:g}: fewer than two settled omegas in [{lo:g}, {hi:g}]")
            continue
        gap, a, b = best
        verdict = "excluded" if gap > 0 else "not excluded"
        lines.append(
            f"* k = {k:g}: settled widths {widths} D; strongest pair "
            f"{a['omega']:g} -> {b['omega']:g}: (1 + {tol:g}) x {a['fwhm_strain']:.3f} = "
            f"{(1 + tol) * a['fwhm_strain']:.3f} against (1 - {tol:g}) x "
            f"{b['fwhm_strain']:.3f} = {(1 - tol) * b['fwhm_strain']:.3f}: a model whose "
            f"width does not increase is {verdict}"
        )
    return "\n".join(lines)


def figure(data: dict, path: Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharex=True)
    grid = np.linspace(0.02, 1.0, 197)
    for j, k in enumerate(KS):
        rows = data[k]
        om = np.array([r["omega"] for r in rows])
        fw = np.array([r["fwhm_strain"] for r in rows])
        am = np.array([r["amplitude_constant"] for r in rows])
        st = np.array([r["settled"] for r in rows])
        for i, (vals, label) in enumerate(((fw, "strain FWHM (D)"), (am, "B / V_s^(2/(k-1))"))):
            ax = axes[i, j]
            ax.plot(om[st], vals[st], "ko", label="chain, settled")
            ax.plot(om[~st], vals[~st], "o", mfc="none", mec="0.5", label="chain, not settled")
            for model in MODELS:
                m = get_model(model)
                ys = np.array([predictions(model, w, k)[0 if i == 0 else 2] for w in grid])
                name = model + (" (heavy = m1)" if model == "m1" else "")
                ax.plot(grid, ys, label=name, **dict(m.style))
            ax.set_ylabel(label)
            if i == 0:
                ax.set_title(f"k = {k:g}")
                if k == 2.5:
                    ax.set_ylim(1.0, 4.2)
            else:
                ax.set_xlabel("omega = m_light / m_heavy")
                ax.set_ylim(np.nanmin(am) * 0.8, np.nanmax(am[st]) * 1.15)
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cache", type=Path)
    ap.add_argument("-o", "--output", type=Path, default=Path(__file__).parent)
    args = ap.parse_args(argv)
    data = measured(args.cache)
    print(table(data))
    print()
    print(settling_table(data))
    print()
    print(monotone_bound(data))
    figure(data, args.output / "longwave_models_fwhm.png")


if __name__ == "__main__":
    main()
