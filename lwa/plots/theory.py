"""Figures of the theory: beta versus omega^(1/3) (the paper's Fig. beta_fig1).

Each function takes ``ax=None`` and returns a small data object holding the Axes, the
artists and the data drawn, so tests can check the numbers behind a figure.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..models import get_model

__all__ = ["BetaFigureData", "beta_curves", "plot_beta", "draw_beta"]


@dataclass
class BetaFigureData:
    """Curves of beta versus omega^(1/3) for R1 = 1, R2 = omega^(1/3), equal densities.

    Attributes
    ----------
    cube_root_omega : ndarray
        The abscissa omega^(1/3) = R2/R1.
    curves : dict
        ``{(k, model): beta array}``, beta in units of 1/R1 with D = R1 + R2.
    ax, inset : matplotlib Axes or None
    lines : list
    """

    cube_root_omega: np.ndarray
    curves: dict
    ax: object = None
    inset: object = None
    lines: list = field(default_factory=list)


def beta_curves(ks=(1.5,), models=("m1",), r2_max=10.0, n=2001) -> BetaFigureData:
    """The data of the figure: with R1 = 1 and equal densities, omega = R2^3, D = 1 + R2.

    ``models`` are registered model names (:func:`lwa.models.model_names`) that have a
    beta; where a model has no arch the curve holds NaN.
    """
    x = np.linspace(0.0, r2_max, n)
    omega = x**3
    D = 1.0 + x
    curves = {}
    for k in ks:
        for c in models:
            curves[(float(k), c)] = get_model(c).curve("beta", omega, float(k)) / D
    return BetaFigureData(x, curves)


def plot_beta(ks=(1.5,), models=("m1",), ax=None, inset=True, r2_max=10.0, n=2001):
    """Plot beta against omega^(1/3) with an inset near the minimum (paper Fig. beta_fig1).

    Parameters
    ----------
    ks : sequence of float
        Contact exponents to overlay.
    models : sequence of str
        Registered models to overlay (the closures ``m1``, ``m2``, ``sum``, ...).
    ax : matplotlib Axes, optional
    inset : bool
        Draw the inset over omega^(1/3) in [0, 1.2].

    Returns
    -------
    BetaFigureData
    """
    return draw_beta(beta_curves(ks, models, r2_max, n), ax=ax, inset=inset, r2_max=r2_max)


def draw_beta(data: BetaFigureData, ax=None, inset=True, r2_max=10.0) -> BetaFigureData:
    """Draw the curves of a :class:`BetaFigureData` (the layer under :func:`plot_beta`)."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 4.4))
    for (k, c), y in data.curves.items():
        label = f"k = {k:g}, model {c}" if isinstance(k, float) else f"k = {k}, {c}"
        (line,) = ax.plot(data.cube_root_omega, y, label=label)
        data.lines.append(line)
    ax.set_xlabel(r"$\omega^{1/3} = R_2/R_1$")
    ax.set_ylabel(r"$\beta$  [$1/R_1$],  $D = R_1 + R_2$")
    ax.set_xlim(0, r2_max)
    ax.set_title(r"$\beta$ versus $\omega^{1/3}$, $\rho_2/\rho_1 = 1$, $R_1 = 1$")
    ax.legend(loc="upper right", fontsize="small")
    if inset:
        ins = ax.inset_axes([0.45, 0.35, 0.35, 0.35])
        sel = data.cube_root_omega <= 1.2
        for (_k, _c), y in data.curves.items():
            ins.plot(data.cube_root_omega[sel], y[sel])
        ins.axhline(1 / np.sqrt(10), color="0.6", lw=0.8, ls="--")
        ins.set_xlim(0, 1.2)
        ins.tick_params(labelsize="x-small")
        ins.set_title(r"near the minimum; dashed: $1/\sqrt{10}$", fontsize="x-small")
        data.inset = ins
    data.ax = ax
    return data
