"""Tables and figures of docs/dissipation_theory.md: the adiabatic attenuation law and the
critical damping of shock fronts, each against the discrete chain.

Usage::

    python docs/figures/dissipation_theory.py [-o docs/figures] [--cache dissipation.json]

1. Attenuation: non-dimensional chains (k = 3/2, unit stiffness, bead 1 kicked at
   velocity 1, 160 beads, no wall), the monomer and the 1:1 dimers whose elastic pulse
   settles (omega = 0.3, 0.342846 = eps_1, 0.4, 0.9, 0.95, 1/0.9), undamped and with three
   viscoelastic damping strengths, simulated by :func:`lwa.chain.simulate` (its
   dissipative integrator). The law (:func:`lwa.exact.attenuation.attenuation`) starts
   from the simulated peak sensor force at bead 20 and predicts beads 70 and 150 (50 and
   130 beads on, the defaults of ``lwa compare --damping``), with each wave and each
   source of the elastic pulse's radiation.
2. The wave's dissipation over its energy at a given peak force, against the same
   quantity measured on the undamped chain's pulse.
3. Critical damping: ``g_c`` of :func:`lwa.exact.shock.critical_g` (lattice and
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
START, STOPS = 20, (70, 150)
TAUS = (0.002, 0.005, 0.01)
OMEGAS = (1.0, 0.342846, 0.3, 0.4, 0.9, 0.95, 1 / 0.9)
#: The window (contacts) of the undamped pulse over which its dissipation is measured.
G_WINDOW = (40, 128)


def _chain_rate(res) -> dict:
    """The undamped pulse's viscoelastic dissipation over its energy at its peak force.

    For the viscoelastic law the adiabatic law makes ``F^(-(k-1)/(2k))`` grow linearly in
    n at the rate ``G = P F^(-(k-1)/(2k)) / (E' c)`` (scale free; ``P`` the power the wave
    would dissipate at tau = 1, ``E' = 2(k+1)/(k-1) E``, ``c`` the speed). Measured on the
    record: at every sample with the peak contact in :data:`G_WINDOW`, the sums over the
    12 contacts either side of it of ``k r^(k-1) rdot^2`` (P) and of the energy (E),
    averaged over the window; c by time of flight and F the geometric mean of the peak
    sensor forces of the window's beads.
    """
    from lwa.measure.sensors import peak_table

    k = K
    u, v = res.u[:, 1:], res.v[:, 1:]
    r = np.maximum(u[:, :-1] - u[:, 1:], 0.0)
    rd = v[:, :-1] - v[:, 1:]
    lo, hi = G_WINDOW
    P, E = [], []
    for i in range(len(res.t)):
        j = int(np.argmax(r[i]))
        if not (lo <= j < hi) or r[i, j] <= 0:
            continue
        a, b = j - 12, j + 12
        P.append(np.sum(k * r[i, a:b] ** (k - 1) * rd[i, a:b] ** 2))
        m = res.chain.masses[a : b + 1]
        E.append(0.5 * np.sum(m * v[i, a : b + 1] ** 2) + np.sum(r[i, a:b] ** (k + 1)) / (k + 1))
    tab = peak_table(res, range(lo, hi))
    c = (tab["beads"][-1] - tab["beads"][0]) / (tab["time"][-1] - tab["time"][0])
    F = float(np.exp(np.mean(np.log(tab["force"]))))
    e_prime = 2 * (k + 1) / (k - 1) * float(np.mean(E))
    return {"G": float(np.mean(P)) * F ** (-(k - 1) / (2 * k)) / (e_prime * c)}


def simulated_peaks(omega: float, tau: float) -> dict:
    """Peak sensor force of every bead of the kicked, damped chain."""
    from lwa.chain import BeadKick, nondimensional_chain, simulate
    from lwa.measure.sensors import peak_table

    chain = nondimensional_chain((1.0, omega), BEADS, k=K)
    law = f"viscoelastic:tau={tau!r}" if tau > 0 else None
    res = simulate(chain, BeadKick(1.0), damping=law, progress=False)
    tab = peak_table(res, range(START, STOPS[-1] + 1))
    out = {
        "beads": [int(b) for b in tab["beads"]],
        "force": [float(f) for f in tab["force"]],
        "dissipated_fraction": float(getattr(res, "dissipated_fraction", np.nan)),
        "energy_drift": float(res.energy_drift),
    }
    if tau == 0:
        out.update(_chain_rate(res))
    return out


def wave_rate(omega: float, wave: str) -> float:
    """``G`` of :func:`_chain_rate` for the law's wave (tau = 1; geometric mean over the
    cell's sensors, as measured)."""
    from lwa.exact.attenuation import Damping, travelling_wave

    w = travelling_wave(omega, K, wave=wave)
    ((Kc, _),) = w.closed_form(Damping("viscoelastic", {"tau": 1.0}))
    f = float(np.exp(np.mean(np.log(list(w.sensor_peak.values())))))
    return Kc * f ** (-(K - 1) / (2 * K))


def _variants(omega: float, chain_rad: float) -> list:
    """``(wave, radiation, source)``: the arch or exact wave alone (the law before the
    branch wave), the default wave alone, with the theory's radiation, with the undamped
    chain's (hybrid)."""
    from lwa.compare.damped import default_wave, theory_radiation

    wave = default_wave(omega, K)
    if wave == "exact":
        return [("exact", 0.0, "none (exact wave)")]
    rad, source = theory_radiation(omega, K)
    out = [("longwave", 0.0, "none")]
    if wave != "longwave":
        out.append((wave, 0.0, "none"))
    if rad > 0:
        out.append((wave, rad, "theory: " + source))
    out.append((wave, chain_rad, "hybrid: undamped chain (measured)"))
    return out


def attenuation_rows(cache: Path | None) -> list:
    from lwa.compare.damped import radiation_from_peaks
    from lwa.exact.attenuation import Damping, attenuation

    stored = json.loads(cache.read_text()) if cache is not None and cache.exists() else {}
    rows = []
    for omega in OMEGAS:
        for tau in (0.0, *TAUS):
            key = f"{omega}:{tau}"
            if key not in stored:
                stored[key] = simulated_peaks(omega, tau)
        el = stored[f"{omega}:0.0"]
        b0, f0 = np.array(el["beads"]), np.array(el["force"])
        same = (b0 - START) % (1 if omega == 1.0 else 2) == 0
        chain_rad = radiation_from_peaks(b0[same], f0[same], K)
        for tau in TAUS:
            sim = stored[f"{omega}:{tau}"]
            by = dict(zip(sim["beads"], sim["force"]))
            beads = [START, *STOPS]
            for wave, rad, source in _variants(omega, chain_rad):
                pred = attenuation(
                    omega,
                    K,
                    damping=Damping("viscoelastic", {"tau": tau}),
                    beads=beads,
                    force=by[START],
                    wave=wave,
                    radiation=rad,
                )
                rows.append(
                    {
                        "omega": omega,
                        "tau": tau,
                        "wave": pred.wave,
                        "wave_key": wave,
                        "radiation": rad,
                        "source": source,
                        "simulated": [by[b] for b in beads],
                        "predicted": [float(x) for x in pred.peak_force],
                        "fall_130": 1 - by[STOPS[-1]] / by[START],
                        "curve": sim,
                    }
                )
    if cache is not None:
        cache.write_text(json.dumps(stored))
    return rows, stored


def attenuation_table(rows) -> str:
    out = [
        "| omega | tau | wave | radiation per 100 beads (source) | F(20) "
        "| F(70) sim / law (err) | F(150) sim / law (err) | fall over 130 beads |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        s, p = r["simulated"], r["predicted"]
        cells = [f"{s[i]:.4f} / {p[i]:.4f} ({(p[i] - s[i]) / s[i]:+.1%})" for i in (1, 2)]
        out.append(
            f"| {r['omega']:g} | {r['tau']:g} | {r['wave']} | {r['radiation']:.2%} "
            f"({r['source']}) | {s[0]:.4f} | {cells[0]} | {cells[1]} | {r['fall_130']:.0%} |"
        )
    return "\n".join(out)


def rate_table(stored) -> str:
    """``G`` of the waves against the undamped chain's, and the radiation."""
    from lwa.compare.damped import default_wave, radiation_from_peaks, theory_radiation

    out = [
        "| omega | G chain | G exact | G branch | G arch | decay per 100, chain | "
        "decay per 100, theory |",
        "|---|---|---|---|---|---|---|",
    ]
    for omega in OMEGAS:
        el = stored[f"{omega}:0.0"]
        b0, f0 = np.array(el["beads"]), np.array(el["force"])
        same = (b0 - START) % (1 if omega == 1.0 else 2) == 0
        g = el["G"]
        cells = []
        for wave in ("exact", "branch", "longwave"):
            try:
                gw = wave_rate(omega, wave)
            except ValueError:
                cells.append("-")
                continue
            cells.append(f"{gw:.4f} ({gw / g - 1:+.1%})")
        rad, source = theory_radiation(omega, K)
        if default_wave(omega, K) == "exact":
            theory = "0"
        else:
            theory = source if source.startswith("none") else f"{rad:.2%} ({source})"
        out.append(
            f"| {omega:g} | {g:.4f} | {' | '.join(cells)} | "
            f"{radiation_from_peaks(b0[same], f0[same], K):.2%} | {theory} |"
        )
    return "\n".join(out)


def steady_decay_table() -> str:
    """The undamped pulse's decay per 100 beads over successive stretches of a 620-bead
    chain (peak sensor forces of the odd beads, :func:`lwa.compare.damped.radiation_from_peaks`)."""
    from lwa.chain import BeadKick, nondimensional_chain, simulate
    from lwa.compare.damped import radiation_from_peaks
    from lwa.measure.sensors import peak_table

    spans = ((20, 100), (100, 200), (200, 400), (400, 600))
    out = ["| omega | " + " | ".join(f"beads {a}-{b}" for a, b in spans) + " |"]
    out.append("|---|" + "---|" * len(spans))
    for omega in (0.9, 0.95, 0.4):
        res = simulate(nondimensional_chain((1.0, omega), 620, k=K), BeadKick(1.0), progress=False)
        cells = []
        for a, b in spans:
            t = peak_table(res, range(a + 1, b + 1, 2))
            cells.append(f"{radiation_from_peaks(t['beads'], t['force'], K):.2%}")
        out.append(f"| {omega:g} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def wake_table() -> str:
    """What the undamped pulse leaves behind (400 beads, when its peak contact reaches
    350): over beads 100-300, the mean velocities of the odd (mass 1) and even (mass
    omega) beads, their rms about the mean, the fraction of closed contacts and the
    largest strain over the pulse's peak strain."""
    from lwa.chain import BeadKick, nondimensional_chain, simulate

    out = [
        "| omega | energy in the pulse (+-15 contacts) | mean v odd, even | rms v "
        "| closed contacts | largest strain / peak |",
        "|---|---|---|---|---|---|",
    ]
    for omega in (0.9, 0.4):
        chain = nondimensional_chain((1.0, omega), 400, k=K)
        res = simulate(chain, BeadKick(1.0), progress=False)
        u, v = res.u[:, 1:], res.v[:, 1:]
        r = np.maximum(u[:, :-1] - u[:, 1:], 0.0)
        peak = np.argmax(r, axis=1)
        i = int(np.nonzero(peak >= 350)[0][0])
        j = int(peak[i])
        m = np.asarray(chain.masses)[1:]
        e = 0.5 * m * v[i] ** 2 + np.r_[r[i] ** (K + 1) / (K + 1), 0.0]
        w = v[i, 100:300]  # bead 101 (index 100) is odd
        out.append(
            f"| {omega:g} | {e[j - 15 : j + 15].sum() / e.sum():.3f} of the total | "
            f"{w[0::2].mean():+.4f}, {w[1::2].mean():+.4f} | {w.std():.4f} | "
            f"{np.mean(r[i, 100:300] > 0):.0%} | {r[i, 100:300].max() / r[i, j]:.2f} |"
        )
    return "\n".join(out)


def start_table(stored) -> str:
    """The law started at bead 20, 30 or 40 (the default wave, no radiation), and the
    wave's peak total sensor force (elastic + viscoelastic) over its elastic one at the
    speeds of beads 20 and 150."""
    from lwa.compare.damped import default_wave
    from lwa.exact.attenuation import Damping, attenuation, travelling_wave

    out = [
        "| omega | tau | start 20: F(70), F(150) | start 30 | start 40 "
        "| total / elastic peak at beads 20, 150 |",
        "|---|---|---|---|---|---|",
    ]
    for omega in (1.0, 0.342846, 0.9):
        wave = default_wave(omega, K)
        w = travelling_wave(omega, K, wave=wave)
        for tau in TAUS:
            by = dict(zip(stored[f"{omega}:{tau}"]["beads"], stored[f"{omega}:{tau}"]["force"]))
            cells = []
            for st in (20, 30, 40):
                a = attenuation(omega, K, damping=Damping("viscoelastic", {"tau": tau}),
                                beads=[st, *STOPS], force=by[st], wave=wave)  # fmt: skip
                cells.append(
                    ", ".join(f"{p / by[b] - 1:+.2%}" for p, b in zip(a.peak_force[1:], STOPS))
                )
            ratio = []
            for b in (START, STOPS[-1]):
                t = (b - 1) % len(w.masses)
                c = (by[b] / w.sensor_peak[t]) ** ((K - 1) / (2 * K))
                F = np.maximum(w.r**K + tau * c * K * w.r ** (K - 1) * w.rdot, 0.0)
                sens = 0.5 * (F[:, :-1] + F[:, 1:])  # column i - 1: bead i - half
                half = (F.shape[1] - 1) // 2
                own = (np.arange(1, F.shape[1]) - half) % len(w.masses) == t
                ratio.append(np.max(sens[:, own]) / w.sensor_peak[t] - 1)
            out.append(
                f"| {omega:g} | {tau:g} | {' | '.join(cells)} | {ratio[0]:+.1e}, {ratio[1]:+.1e} |"
            )
    return "\n".join(out)


def monomer_radiation_table() -> str:
    """The undamped pulse's decay near the monomer (:func:`lwa.measure.measure_pulse`,
    200 beads) against the tangent chain about the monomer's exact wave, as
    ``C = -ln(1 - decay) / (eps - 1)^2``."""
    from lwa.exact.radiation_monomer import monomer_tail_response, near_monomer_decay
    from lwa.measure import measure_pulse

    c0 = monomer_tail_response(K).coefficient
    out = [
        "| omega | decay per 100, chain | C chain | decay per 100, tangent chain | C theory |",
        "|---|---|---|---|---|",
    ]
    for omega in (0.98, 0.97, 0.95, 0.9):
        m = measure_pulse(omega, k=K, beads=200).decay_per_100
        d2 = (omega - 1.0) ** 2
        out.append(
            f"| {omega:g} | {m:.2e} | {-np.log1p(-m) / d2:.2f} | "
            f"{near_monomer_decay(K, omega):.1e} | {c0:.4f} |"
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


def fit_table(stored) -> str:
    """The simulated attenuation along the chain fitted as an exponential and as a power
    law (the viscoelastic law predicts ``F ~ (n + n0)^(-2k/(k-1))``, exponent 6 at
    k = 3/2, from ``1/c`` linear in n)."""
    out = [
        "| omega | tau | exponential: L (beads), rms of ln F | power law: exponent, n0, "
        "rms of ln F | better |",
        "|---|---|---|---|---|",
    ]
    for omega in OMEGAS:
        for tau in TAUS:
            sim = stored[f"{omega}:{tau}"]
            b = np.array(sim["beads"], float)
            f = np.array(sim["force"])
            keep = (b >= START) & (((b - 1) % 2 == 0) if omega != 1.0 else True)
            q = _fits(b[keep], f[keep])
            better = "power law" if q["rms_pow"] < q["rms_exp"] else "exponential"
            out.append(
                f"| {omega:g} | {tau:g} | {q['L']:.0f}, {q['rms_exp']:.1e} | "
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


def figure(stored, outdir: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lwa.compare.damped import default_wave, theory_radiation
    from lwa.exact.attenuation import Damping, attenuation

    shown = (1.0, 0.342846, 0.4, 0.9)
    fig, axes = plt.subplots(1, len(shown), figsize=(4.2 * len(shown), 3.6), sharey=True)
    for ax, omega in zip(axes, shown):
        wave = default_wave(omega, K)
        rad, _ = theory_radiation(omega, K)
        for tau in TAUS:
            sim = stored[f"{omega}:{tau}"]
            b = np.array(sim["beads"])
            f = np.array(sim["force"])
            keep = (b >= START) & ((b - 1) % 2 == 0 if omega != 1.0 else True)
            b, f = b[keep], f[keep]  # dimers: the heavy beads (bead 1 is heavy)
            (line,) = ax.plot(b, f, ".", ms=3, label=f"chain, tau = {tau:g}")
            pred = attenuation(
                omega,
                K,
                damping=Damping("viscoelastic", {"tau": tau}),
                beads=b,
                force=f[0],
                wave=wave,
                radiation=rad,
            )
            ax.plot(pred.beads, pred.peak_force, "-", color=line.get_color(), lw=1)
        beads = "every bead" if omega == 1.0 else "heavy beads"
        extra = f", radiation {rad:.1%}/100" if rad > 0 else ""
        ax.set_title(f"omega = {omega:g} ({pred.wave}{extra}; {beads})", fontsize=8)
        ax.set_xlabel("bead")
    axes[0].set_ylabel("peak sensor force (k = 3/2, non-dimensional)")
    axes[0].legend(fontsize=7)
    fig.suptitle(
        "dots: simulated chain; lines: adiabatic attenuation law (theory only) from the "
        "first plotted bead",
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
    rows, stored = attenuation_rows(args.cache)
    print(attenuation_table(rows))
    print()
    print(rate_table(stored))
    print()
    print(monomer_radiation_table())
    print()
    print(steady_decay_table())
    print()
    print(wake_table())
    print()
    print(start_table(stored))
    print()
    print(fit_table(stored))
    print()
    print(critical_table())
    print(figure(stored, args.outdir))


if __name__ == "__main__":
    main()
