"""Regenerate the figures and numbers of docs/exact.md (~5 minutes on 2 cores).

    python docs/figures/make_exact_figures.py

Writes docs/figures/exact_profile.png, exact_tail.png, exact_antiresonances.png,
exact_tail_measure.png and prints the numbers quoted in docs/exact.md.
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

import lwa.exact as ex  # noqa: E402
from lwa.cell import Cell  # noqa: E402
from lwa.measure import measure_pulse  # noqa: E402
from lwa.models import get_model  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
KS = (1.5, 2.0, 2.5)


def profile_figure():
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), sharey=True)
    rows = []
    for ax, k in zip(axes, KS):
        w = ex.monomer_wave(k)
        m = measure_pulse(1.0, k=k)
        cell = Cell.monomer(k)
        xi = np.linspace(-4, 4, 801)
        ax.plot(xi, w.profile(xi) / w.peak_strain, "k-", lw=2, label="exact")
        arch = get_model("m1").profile(xi, cell, Vs=1.0)
        ax.plot(xi, arch / arch.max(), "C0--", label="m1 arch cos$^{2/(k-1)}$")
        p = m.profile
        ok = p.count > 0
        ax.plot(p.xi[ok], p.strain[ok] / m.peak_strain, "C3.", ms=3, label="simulation")
        ax.set_title(f"k = {k:g}")
        ax.set_xlabel("xi (D)")
        ax.set_xlim(-4, 4)
        m1 = get_model("m1").predict(cell)
        rows.append((k, w, m, m1))
    axes[0].set_ylabel("strain / peak")
    axes[0].legend(fontsize=8)
    fig.savefig(os.path.join(HERE, "exact_profile.png"), dpi=110, bbox_inches="tight")
    plt.close(fig)
    print("| k | quantity | exact | simulated | (sim-exact)/exact | m1 | (m1-exact)/exact |")
    print("|---|---|---|---|---|---|---|")
    for k, w, m, m1 in rows:
        for q in ("fwhm_strain", "fwhm_force", "amplitude_constant"):
            e, s, t = getattr(w, q), getattr(m, q), getattr(m1, q)
            print(
                f"| {k:g} | {q} | {e:.7f} | {s:.7f} | {(s - e) / e:+.1e} | {t:.5f} | "
                f"{(t - e) / e:+.4f} |"
            )
        print(f"| {k:g} | energy (c = 1) | {w.energy:.7f} | | | | |")


def tail_figure():
    fig, ax = plt.subplots(figsize=(6, 4))
    for i, k in enumerate(KS):
        w = ex.monomer_wave(k, length=16.0, n=512)
        x, r = w.xi, w.strain / w.peak_strain
        sel = (x > 0.5) & (r > 1e-13) & (r < 0.5)
        y = np.log(-np.log(r[sel]))
        ax.plot(x[sel], y, f"C{i}-", label=f"k = {k:g}")
        fit = x[sel] > 1.5
        slope = np.polyfit(x[sel][fit], y[fit], 1)[0]
        print(
            f"k={k:g}: slope of log(-log(r/B)) over xi in [1.5, {x[sel].max():.2f}] = "
            f"{slope:.4f}; log k = {np.log(k):.4f}"
        )
        ax.plot(x[sel], np.log(k) * (x[sel] - x[sel][-1]) + y[-1], f"C{i}:", lw=1)
        last = x[sel] > x[sel].max() - 0.5
        local = np.polyfit(x[sel][last], y[last], 1)[0]
        print(f"k={k:g}: local slope over the last 0.5 D = {local:.4f}")
    ax.set_xlabel("xi (D)")
    ax.set_ylabel("log(-log(strain / peak))")
    ax.set_title("tail of the exact monomer wave (dotted: slope log k)")
    ax.legend()
    fig.savefig(os.path.join(HERE, "exact_tail.png"), dpi=110, bbox_inches="tight")
    plt.close(fig)


def antiresonance_figure():
    fig, ax = plt.subplots(figsize=(6, 4))
    found = {}
    for i, k in enumerate(KS):
        try:
            a = ex.antiresonances(k, 3)
        except ValueError as exc:  # the Fourier search did not converge: say so
            print(f"k={k:g}: {exc}; using the simulated minima")
            a = ex.antiresonances(k, 3, method="simulation")
        found[k] = a
        for x in a:
            print(
                f"  k={k:g} eps_{x.n} = {x.epsilon:.7f} ({x.method}, residual "
                f"{x.residual:.1e}), simulated {x.epsilon_simulation:.6f}, "
                f"decay {x.decay_per_100:.1e}"
            )
        n = np.array([x.n for x in a], float)
        eps = np.array([x.epsilon for x in a])
        ax.plot(n, 1 / np.sqrt(eps), f"C{i}o", label=f"k = {k:g}")
        b, c = np.polyfit(n, 1 / np.sqrt(eps), 1)
        nn = np.linspace(0.5, 3.5, 10)
        ax.plot(nn, b * nn + c, f"C{i}:")
        print(
            f"k={k:g}: eps_n = "
            + ", ".join(f"{e:.5f}" for e in eps)
            + f"; 1/sqrt(eps_n) ~ {b:.4f} n + {c:.4f}, max dev "
            f"{np.max(np.abs(b * n + c - 1 / np.sqrt(eps))):.4f}"
        )
    ax.set_xlabel("n")
    ax.set_ylabel("1 / sqrt(eps_n)")
    ax.set_title("anti-resonances of the 1:1 dimer")
    ax.legend()
    fig.savefig(os.path.join(HERE, "exact_antiresonances.png"), dpi=110, bbox_inches="tight")
    plt.close(fig)
    return found


def tail_measure_figure(found):
    fig, ax = plt.subplots(figsize=(6.5, 4))
    grid = np.geomspace(0.03, 0.7, 32)
    for i, k in enumerate(KS):
        d = [abs(ex.decay_rate(k, float(e))) for e in grid]
        ax.semilogy(grid, d, f"C{i}.-", label=f"decay per 100 beads, k = {k:g}")
        for a in found[k]:
            ax.axvline(a.epsilon, color=f"C{i}", lw=0.5)
    eps_ls = list(np.round(np.linspace(0.22, 0.48, 14), 4)) + [found[1.5][0].epsilon]
    eps_ls = sorted(eps_ls)
    res = [ex.dimer_wave(1.5, e).residual for e in eps_ls]
    tail = [ex.dimer_wave(1.5, e).tail_amplitude for e in eps_ls]
    ax.semilogy(eps_ls, res, "ks-", ms=4, label="Fourier LS residual, k = 3/2")
    ax.semilogy(eps_ls, tail, "k^--", ms=4, mfc="none", label="Fourier LS tail amplitude, k = 3/2")
    for e, r, t in zip(eps_ls, res, tail):
        print(f"LS k=1.5 eps={e}: residual {r:.3e}, tail {t:.3e}")
    ax.set_xscale("log")
    ax.set_xticks([0.03, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7])
    ax.set_xticklabels(["0.03", "0.05", "0.1", "0.2", "0.3", "0.5", "0.7"])
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("eps = light / heavy (vertical lines: the anti-resonances)")
    ax.set_ylabel("non-existence measure")
    ax.legend(fontsize=7)
    fig.savefig(os.path.join(HERE, "exact_tail_measure.png"), dpi=110, bbox_inches="tight")
    plt.close(fig)


if __name__ == "__main__":
    profile_figure()
    tail_figure()
    tail_measure_figure(antiresonance_figure())
