"""Figures of the report (matplotlib, Agg backend): beta vs omega^(1/3), force-time panels
of the paper's force-time figures, space-time diagrams of the long chains, V_s vs F_m with
the fitted exponent, FWHM vs bead number with the three theory lines.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["FORCE_PANELS", "make_figures", "power_law_fit", "draw_speed_force"]

#: name: (materials, cell, beads, striker, velocity, beads to plot, paper figure)
FORCE_PANELS = {
    "1to1_steel_ptfe": ("steel:ptfe", "1:1", 38, "steel", 1.37, [5, 13, 24, 34], "oneone(b)"),
    "1to1_steel_rubber": ("steel:rubber", "1:1", 19, "steel", 1.37, [1, 6, 12, 18], "oneone(d)"),
    "1to1_steel_bronze": ("steel:bronze", "1:1", 38, "steel", 1.21, [5, 13, 24, 34], "oneone2(b)"),
    "1to1_ptfe_glass": ("ptfe:glass", "1:1", 34, "glass", 1.17, [5, 12, 23, 30], "oneone2(d)"),
    "2to1_steel_ptfe": ("steel:ptfe", "2:1", 38, "steel", 1.37, [5, 13, 24, 34], "none(b)"),
    "5to1_steel_ptfe": ("steel:ptfe", "5:1", 38, "steel", 1.37, [5, 13, 24, 34], "none(d)"),
    "1to2_steel_ptfe": ("steel:ptfe", "1:2", 38, "steel", 1.37, [5, 14, 27, 34], "onen(b)"),
    "1to5_steel_ptfe": ("steel:ptfe", "1:5", 38, "steel", 1.37, [5, 14, 26, 34], "onen(d)"),
    "trimer_steel_bronze_ptfe": (
        "steel:bronze:ptfe",
        "1:1:1",
        36,
        "steel",
        0.54,
        [12, 20, 28],
        "oneoneone(c)",
    ),
    "trimer_steel_glass_nylon": (
        "steel:glass:nylon",
        "1:1:1",
        33,
        "steel",
        0.89,
        [13, 25, 31],
        "othertrimers(b)",
    ),
    "trimer_steel_ptfe_rubber": (
        "steel:ptfe:rubber",
        "1:1:1",
        27,
        "steel",
        1.72,
        [7, 17, 24],
        "othertrimers(d)",
    ),
}


def power_law_fit(F, V) -> tuple[float, float]:
    """Least-squares line in (log F, log V): ``V = c F^gamma``; returns (gamma, c).

    Examples
    --------
    >>> F = np.array([1.0, 10.0, 100.0])
    >>> g, c = power_law_fit(F, 3 * F ** (1 / 6))
    >>> round(g, 12), round(c, 12)
    (0.166666666667, 3.0)
    """
    gamma, logc = np.polyfit(np.log(F), np.log(V), 1)
    return float(gamma), float(np.exp(logc))


def draw_speed_force(ax, F, V, marker, label):
    """Measured V_s(F_m), its power-law fit and the theory's F^(1/6) through the same mean.

    The lines are drawn as power laws (straight on log-log axes) from the fit in log F.
    Returns ``(gamma, c, fit_line)``.
    """
    F = np.asarray(F, float)
    V = np.asarray(V, float)
    gamma, c = power_law_fit(F, V)
    (pts,) = ax.loglog(F, V, marker, ms=5, label=f"numerics, {label}")
    ff = np.geomspace(F.min(), F.max(), 50)
    (fit,) = ax.loglog(
        ff,
        c * ff**gamma,
        "-",
        lw=1,
        color=pts.get_color(),
        label=f"fit V_s = {c:.4g} F_m^{gamma:.4f}, {label}",
    )
    # the theory's exponent 1/6, through the geometric mean of the points
    c6 = float(np.exp(np.mean(np.log(V) - np.log(F) / 6)))
    ax.loglog(
        ff,
        c6 * ff ** (1 / 6),
        ":",
        lw=1,
        color=pts.get_color(),
        label=f"theory V_s ~ F_m^(1/6), {label}",
    )
    return gamma, c, fit


def _log_ticks(ax):
    """Plain-number ticks at 1, 2, 5 x 10^n on both axes (no overlapping minor labels)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
        axis.set_minor_formatter(NullFormatter())
        axis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v:g}"))


def _save(fig, path):
    fig.savefig(path, dpi=110, bbox_inches="tight")
    import matplotlib.pyplot as plt

    plt.close(fig)
    return str(path)


def make_figures(ctx, outdir) -> list[str]:
    """Write every figure into ``outdir``; return the file names written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lwa import theory
    from lwa.plots.chain import plot_forces, plot_spacetime
    from lwa.plots.theory import plot_beta

    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    files = []

    from lwa.symbolic import CLOSURES

    data = plot_beta((1.5,), CLOSURES)
    data.ax.set_title("beta vs omega^(1/3), R1 = 1, R2 = omega^(1/3), D = R1 + R2 (Fig. beta_fig1)")
    files.append(_save(data.ax.figure, out / "beta_vs_omega.png"))

    for name, (m, c, n, st, v, beads, figname) in FORCE_PANELS.items():
        r = ctx.run(m, c, n, striker=st, velocity=v)
        fig, ax = plt.subplots(figsize=(6, 4))
        plot_forces(r, beads, ax=ax)
        ax.set_title(f"{m} {c}, {n} beads, {st} striker {v} m/s (paper Fig. {figname})", fontsize=9)
        files.append(_save(fig, out / f"forces_{name}.png"))

    for key, title in (
        ("long_15to1", "15:1 steel:PTFE, 1000 beads, steel striker 1.37 m/s, g = 0"),
        ("long_1to10", "1:10 steel:PTFE, 500 beads, PTFE striker 1.37 m/s, g = 0"),
    ):
        r = ctx.figures.get(key)
        if r is None:
            continue
        fig, ax = plt.subplots(figsize=(7, 5))
        plot_spacetime(r, ax=ax)
        ax.set_title(title + " (Fig. longchains)", fontsize=9)
        files.append(_save(fig, out / f"spacetime_{key}.png"))

    from .sec_comparison import fwhm_profile, scaling_sweep, theory_lines

    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    for grav, mk in ((False, "o"), (True, "s")):
        d = scaling_sweep(ctx, gravity=grav)
        draw_speed_force(ax, d["force"], d["speed"], mk, f"{'with' if grav else 'no'} gravity")
    ax.set_xlabel("F_m = (F_15 + F_34)/2 (N)")
    ax.set_ylabel("V_s, time of flight 15 -> 34 (m/s)")
    ax.set_title(
        "V_s vs F_m, steel:PTFE 1:1, 38 beads, drops 5 mm - 1.2 m (Fig. compare(a))", fontsize=9
    )
    _log_ticks(ax)
    ax.legend(fontsize=7)
    files.append(_save(fig, out / "speed_vs_force.png"))

    tab = fwhm_profile(ctx)
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    b, w = tab["beads"], tab["fwhm_beads"]
    ax.plot(b[b % 2 == 1], w[b % 2 == 1], "o-", ms=4, label="numerics, steel beads")
    ax.plot(b[b % 2 == 0], w[b % 2 == 0], "s-", ms=4, label="numerics, PTFE beads")
    labels = {"heavy": "(1) m1 >> m2", "true": "(2) omega = 0.273", "equal": "(3) m1 = m2"}
    for kind, ls in (("sensor", "-"), ("force", "--"), ("strain", ":")):
        T = theory_lines(kind)
        for i, (k, lab) in enumerate(labels.items()):
            ax.axhline(
                T[k], ls=ls, color=f"C{i + 2}", lw=1, label=f"{lab}, {kind} FWHM = {T[k]:.2f}"
            )
    ax.set_xlabel("bead number")
    ax.set_ylabel("FWHM (beads = D)")
    ax.set_title("FWHM along the 1:1 steel:PTFE chain (Fig. compare(b)); m1 closure", fontsize=9)
    ax.legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    files.append(_save(fig, out / "fwhm_vs_bead.png"))
    _ = theory
    return [Path(f).name for f in files]
