"""Tables and figures of docs/dissipation_theory.md: the adiabatic attenuation law and the
critical damping of shock fronts, each against the discrete chain.

Usage::

    python docs/figures/dissipation_theory.py [-o docs/figures] [--cache dissipation.json]

1. Attenuation: non-dimensional chains (k = 3/2, unit stiffness, bead 1 kicked at
   velocity 1, 160 beads, no wall), the monomer and 1:1 dimers (omega = 0.342846, the
   first anti-resonance, and 0.9), three viscoelastic damping strengths each, simulated by
   :func:`lwa.chain.simulate` (its dissipative integrator). The law
   (:func:`lwa.exact.attenuation.attenuation`) starts from the simulated peak sensor
   force at bead 20 and predicts beads 50 (30 beads on) and 150 (130 beads on).
2. Critical damping: ``g_c`` of :func:`lwa.exact.shock.critical_g` (lattice and
   long-wave) for k = 3/2, 2, 5/2, the monomer and two dimers.

Writes ``dissipation_attenuation.png`` and prints the Markdown tables.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

K = 1.5
BEADS = 160
START, STOPS = 20, (50, 150)
CASES = {  # omega: (wave, taus)
    1.0: ("exact", (0.002, 0.005, 0.01)),
    0.342846: ("exact", (0.002, 0.005, 0.01)),
    0.9: ("longwave", (0.002, 0.005, 0.01)),
}


def simulated_peaks(omega: float, tau: float) -> dict:
    """Peak sensor force of every bead of the kicked, damped chain."""
    from lwa.chain import BeadKick, nondimensional_chain, simulate
    from lwa.measure.sensors import peak_table

    chain = nondimensional_chain((1.0, omega), BEADS, k=K)
    law = f"viscoelastic:tau={tau!r}" if tau > 0 else None
    res = simulate(chain, BeadKick(1.0), damping=law, progress=False)
    tab = peak_table(res, range(START, STOPS[-1] + 1))
    return {
        "beads": [int(b) for b in tab["beads"]],
        "force": [float(f) for f in tab["force"]],
        "dissipated_fraction": float(getattr(res, "dissipated_fraction", np.nan)),
        "energy_drift": float(res.energy_drift),
    }


def attenuation_rows(cache: Path | None) -> list:
    from lwa.exact.attenuation import Damping, attenuation

    stored = json.loads(cache.read_text()) if cache is not None and cache.exists() else {}
    rows = []
    for omega, (wave, taus) in CASES.items():
        for tau in (0.0, *taus):
            key = f"{omega}:{tau}"
            if key not in stored:
                stored[key] = simulated_peaks(omega, tau)
            sim = stored[key]
            by = dict(zip(sim["beads"], sim["force"]))
            beads = [START, *STOPS]
            pred = attenuation(
                omega,
                K,
                damping=Damping("viscoelastic", {"tau": tau}),
                beads=beads,
                force=by[START],
                wave=wave,
            )
            rows.append(
                {
                    "omega": omega,
                    "tau": tau,
                    "wave": pred.wave,
                    "simulated": [by[b] for b in beads],
                    "predicted": [float(x) for x in pred.peak_force],
                    "fall_130": 1 - by[STOPS[-1]] / by[START],
                    "dissipated_fraction": sim["dissipated_fraction"],
                    "energy_drift": sim["energy_drift"],
                    "curve": sim,
                }
            )
    if cache is not None:
        cache.write_text(json.dumps(stored))
    return rows


def attenuation_table(rows) -> str:
    out = [
        "| omega | tau | wave | F(20) | F(50) sim / law (err) | F(150) sim / law (err) "
        "| fall over 130 beads |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        s, p = r["simulated"], r["predicted"]
        cells = [f"{s[i]:.4f} / {p[i]:.4f} ({(p[i] - s[i]) / s[i]:+.1%})" for i in (1, 2)]
        out.append(
            f"| {r['omega']:g} | {r['tau']:g} | {r['wave']} | {s[0]:.4f} | {cells[0]} | "
            f"{cells[1]} | {r['fall_130']:.0%} |"
        )
    return "\n".join(out)


def _fits(b, f):
    """Least-squares fits of ln F(n): exponential ``a - n/L`` and power law
    ``a - p ln(n + n0)`` (n0 by a bounded scalar search); rms residuals of ln F."""
    from scipy.optimize import minimize_scalar

    y = np.log(f)
    A = np.vstack([np.ones_like(b), b]).T
    ce, *_ = np.linalg.lstsq(A, y, rcond=None)
    rms_e = float(np.sqrt(np.mean((A @ ce - y) ** 2)))

    def power(n0):
        X = np.vstack([np.ones_like(b), np.log(b + n0)]).T
        c, *_ = np.linalg.lstsq(X, y, rcond=None)
        return float(np.sqrt(np.mean((X @ c - y) ** 2))), c

    r = minimize_scalar(lambda n0: power(n0)[0], bounds=(-b[0] + 1e-3, 1e5), method="bounded")
    rms_p, cp = power(r.x)
    return {"L": -1 / ce[1], "rms_exp": rms_e, "p": -cp[1], "n0": r.x, "rms_pow": rms_p}


def fit_table(rows) -> str:
    """The simulated attenuation along the chain fitted as an exponential and as a power
    law (the viscoelastic law predicts ``F ~ (n + n0)^(-2k/(k-1))``, exponent 6 at
    k = 3/2, from ``1/c`` linear in n)."""
    out = [
        "| omega | tau | exponential: L (beads), rms of ln F | power law: exponent, n0, "
        "rms of ln F | better |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        if r["tau"] == 0:
            continue
        b = np.array(r["curve"]["beads"], float)
        f = np.array(r["curve"]["force"])
        keep = (b >= START) & (((b - 1) % 2 == 0) if r["omega"] != 1.0 else True)
        q = _fits(b[keep], f[keep])
        better = "power law" if q["rms_pow"] < q["rms_exp"] else "exponential"
        out.append(
            f"| {r['omega']:g} | {r['tau']:g} | {q['L']:.0f}, {q['rms_exp']:.1e} | "
            f"{q['p']:.2f}, {q['n0']:.0f}, {q['rms_pow']:.1e} | {better} |"
        )
    return "\n".join(out)


def critical_table() -> str:
    from lwa.exact.shock import critical_g

    out = [
        "| k | omega | g_c lattice | g_c long-wave | long-wave / lattice |",
        "|---|---|---|---|---|",
    ]
    for k in (1.5, 2.0, 2.5):
        for omega in (1.0, 0.9, 0.342846):
            a, b = critical_g(omega, k), critical_g(omega, k, "longwave")
            out.append(f"| {k:g} | {omega:g} | {a:.4f} | {b:.4f} | {b / a:.3f} |")
    return "\n".join(out)


def figure(rows, outdir: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lwa.exact.attenuation import Damping, attenuation

    fig, axes = plt.subplots(1, len(CASES), figsize=(4.2 * len(CASES), 3.6), sharey=True)
    for ax, omega in zip(axes, CASES):
        for r in (r for r in rows if r["omega"] == omega):
            b = np.array(r["curve"]["beads"])
            f = np.array(r["curve"]["force"])
            keep = (b >= START) & ((b - 1) % 2 == 0 if omega != 1.0 else True)
            b, f = b[keep], f[keep]  # dimers: the heavy beads (bead 1 is heavy)
            (line,) = ax.plot(b, f, ".", ms=3, label=f"chain, tau = {r['tau']:g}")
            pred = attenuation(
                omega,
                K,
                damping=Damping("viscoelastic", {"tau": r["tau"]}),
                beads=b,
                force=f[0],
                wave=CASES[omega][0],
            )
            ax.plot(pred.beads, pred.peak_force, "-", color=line.get_color(), lw=1)
        beads = "every bead" if omega == 1.0 else "heavy beads"
        ax.set_title(f"omega = {omega:g} ({r['wave']}; {beads})", fontsize=9)
        ax.set_xlabel("bead")
    axes[0].set_ylabel("peak sensor force (k = 3/2, non-dimensional)")
    axes[0].legend(fontsize=7)
    fig.suptitle(
        "dots: simulated chain; lines: adiabatic attenuation law from the first plotted bead",
        fontsize=10,
    )
    fig.tight_layout()
    path = outdir / "dissipation_attenuation.png"
    fig.savefig(path, dpi=120)
    return path


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--outdir", type=Path, default=Path(__file__).parent)
    ap.add_argument("--cache", type=Path, default=None)
    args = ap.parse_args(argv)
    rows = attenuation_rows(args.cache)
    print(attenuation_table(rows))
    print()
    print(fit_table(rows))
    print()
    print(critical_table())
    print(figure(rows, args.outdir))


if __name__ == "__main__":
    main()
