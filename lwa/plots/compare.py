"""Figures of theory versus simulation (:mod:`lwa.compare`).

Every function takes ``ax=None`` (a new figure) and returns a :class:`CompareFigureData`
holding the Axes, the artists and the numbers drawn, so tests can check the data behind a
figure. Measured points are filled where the pulse settled and open where it did not;
theory lines are solid for the labelling m1 = heavy bead (theory at min(omega, 1/omega))
and dashed for m1 = light bead (max(omega, 1/omega)), one colour per registered model
(its ``style``). The functions read the result objects of :mod:`lwa.compare` by their
attributes and never import it (the comparison layer draws through this module).

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> from lwa.compare import sweep
>>> from lwa.plots.compare import plot_fwhm
>>> s = sweep([0.5, 1.0], 1.5, velocities=(1.0,), beads=160, workers=1, models="m1")
>>> fig = plot_fwhm(s)
>>> sorted(fig.curves)
[('heavy', 'm1'), ('light', 'm1')]
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..cell import Cell
from ..measure.arch import cos_arch
from ..models import get_model
from ..models.base import Model

__all__ = [
    "CompareFigureData",
    "theory_curves",
    "plot_fwhm",
    "plot_amplitude_constant",
    "plot_errors",
    "plot_profile",
    "model_colour",
    "save_all",
    "figure_path",
    "prepare",
    "draw",
    "FIGURES",
    "LAYOUTS",
]

STYLES = {"heavy": "-", "light": "--"}
_QUANTITIES = ("fwhm_strain", "fwhm_force", "width", "amplitude_constant")
_LAB = {"heavy": "m1 = heavy", "light": "m1 = light"}
_YLABELS = {
    "fwhm_strain": "FWHM of the strain  [D]",
    "fwhm_force": "FWHM of the force  [D]",
    "width": r"width $\pi/\beta$  [D]",
}


def model_colour(name: str, sw=None) -> str:
    """Colour of a model's lines: its registered ``style``, else the next of the cycle."""
    style = get_model(name).style
    if "color" in style:
        return style["color"]
    names = list(sw.models) if sw is not None else [name]
    return f"C{(4 + names.index(name)) % 10}"


@dataclass
class CompareFigureData:
    """What a comparison figure drew.

    Attributes
    ----------
    ax : matplotlib Axes
    omega : ndarray
        Mass ratios of the measured points.
    measured : ndarray
        Measured values (or errors, for :func:`plot_errors`) at ``omega``.
    settled : ndarray of bool
    grid : ndarray
        Dense omega grid of the theory lines.
    curves : dict
        ``{(labelling, model): values on grid}`` (NaN where no solution); for
        :func:`plot_errors` the errors at ``omega``.
    artists : list
    """

    ax: object
    omega: np.ndarray
    measured: np.ndarray
    settled: np.ndarray
    grid: np.ndarray
    curves: dict
    artists: list = field(default_factory=list)


def _axes(ax, figsize=(6.6, 4.4)):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=figsize)
    return ax


def _grid(omegas, n=400):
    lo, hi = float(np.min(omegas)), float(np.max(omegas))
    if hi / lo > 8:
        return np.geomspace(lo, hi, n)
    return np.linspace(lo, hi, n)


def _theory_on(grid, labelling):
    return np.minimum(grid, 1 / grid) if labelling == "heavy" else np.maximum(grid, 1 / grid)


def theory_curves(sw, quantity: str, grid=None) -> tuple[np.ndarray, dict]:
    """Each model's ``quantity`` on a dense omega grid for each labelling.

    ``quantity``: ``"fwhm_strain"``, ``"fwhm_force"``, ``"width"`` or
    ``"amplitude_constant"``. Returns ``(grid, {(labelling, model): values})``, NaN
    wherever the model has no pulse (:meth:`lwa.models.Model.curve`).
    """
    if quantity not in _QUANTITIES:
        raise ValueError(
            f"quantity={quantity!r} is not allowed; use fwhm_strain, "
            "fwhm_force, width or amplitude_constant"
        )
    grid = _grid(sw.omegas) if grid is None else np.asarray(grid, float)
    out = {}
    for lab in sw.labellings:
        ot = _theory_on(grid, lab)
        for name in sw.models:
            m = get_model(name)
            if type(m).curve is Model.curve:  # the loop over predict: every quantity at once
                out[(lab, name)] = _predicted(m, float(sw.k), ot.tobytes())[quantity].copy()
            else:  # the model's own curve (closed forms, or branch's costly solves)
                out[(lab, name)] = _own_curve(m, quantity, float(sw.k), ot.tobytes()).copy()
    return grid, out


@lru_cache(maxsize=64)
def _own_curve(m, quantity: str, k: float, omega: bytes) -> np.ndarray:
    """:meth:`Model.curve` of a model that defines its own, as a read-only array: kept,
    like :func:`_predicted`, so that the figures draw the curves :func:`prepare` computed
    while the sweep ran instead of computing them again."""
    a = np.array(m.curve(quantity, np.frombuffer(omega, dtype=float), k), dtype=float)
    a.setflags(write=False)
    return a


@lru_cache(maxsize=16)
def _predicted(m, k: float, omega: bytes) -> dict:
    """``{quantity: values}`` of :meth:`Model.curve`'s default (one :meth:`Model.predict`
    per ratio) for every quantity of :func:`theory_curves` (read-only arrays)."""
    om = np.frombuffer(omega, dtype=float)
    preds = [m.predict(Cell((1.0, float(o)), k)) for o in om]
    out = {}
    for q in _QUANTITIES:
        a = np.array([getattr(p, q) for p in preds], dtype=float)
        a.setflags(write=False)
        out[q] = a
    return out


def _points(ax, x, y, settled, label, color="k"):
    arts = []
    s = np.asarray(settled, bool)
    if np.any(s):
        arts.append(ax.plot(x[s], y[s], "o", color=color, ms=5, label=label, zorder=5)[0])
    if np.any(~s):
        arts.append(
            ax.plot(
                x[~s],
                y[~s],
                "o",
                mfc="none",
                color=color,
                ms=5,
                label=label + " (not settled)",
                zorder=5,
            )[0]
        )
    return arts


def log_ticks(axis) -> None:
    """Plain-number ticks at 1, 2, 5 x 10^n on a log axis (``ax.xaxis``), no minor labels."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    axis.set_minor_formatter(NullFormatter())
    axis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v:g}"))


def _decorate(ax, sw, x):
    if np.max(x) / np.min(x) > 8:
        ax.set_xscale("log")
        log_ticks(ax.xaxis)
    ax.set_xlabel(r"$\omega = m_2/m_1$ of the simulated chain (bead 1 has mass 1)")
    if np.min(x) < 1 < np.max(x):
        ax.axvline(1.0, color="0.8", lw=0.8, zorder=0)


def _plot_vs_omega(sw, quantity, ylabel, ax, ylim_factor=2.5):
    ax = _axes(ax)
    x = sw.omegas
    meas = np.array([getattr(c, quantity) for c in sw.comparisons])
    grid, curves = theory_curves(sw, quantity)
    data = CompareFigureData(ax, x, meas, sw.settled, grid, curves)
    for (lab, c), y in curves.items():
        (ln,) = ax.plot(
            grid,
            y,
            STYLES[lab],
            color=model_colour(c, sw),
            lw=1.4,
            label=f"theory {c} ({_LAB[lab]})",
        )
        data.artists.append(ln)
    data.artists += _points(ax, x, meas, sw.settled, "discrete chain")
    _decorate(ax, sw, x)
    ax.set_ylabel(ylabel)
    finite = meas[np.isfinite(meas)]
    if finite.size:
        ax.set_ylim(0, ylim_factor * float(np.max(finite)))
    # y given: matplotlib then skips the search for a free place above the axes (a
    # bounding-box pass over every tick label; none are on top, so the place is the same)
    ax.set_title(f"k = {sw.k:g}: discrete chain versus long-wavelength theory", y=1.0)
    ax.legend(fontsize="x-small", ncol=2, loc="best")
    return data


def plot_fwhm(sw, ax=None, quantity: str = "fwhm_strain") -> CompareFigureData:
    """FWHM versus omega: measured points, one theory line per closure and labelling.

    Parameters
    ----------
    sw : Sweep
    ax : matplotlib Axes, optional
    quantity : {"fwhm_strain", "fwhm_force"}

    Returns
    -------
    CompareFigureData
    """
    if quantity not in ("fwhm_strain", "fwhm_force"):
        raise ValueError(f"quantity={quantity!r} is not allowed; use fwhm_strain or fwhm_force")
    return _plot_vs_omega(sw, quantity, _YLABELS[quantity], ax, ylim_factor=1.6)


def plot_amplitude_constant(sw, ax=None) -> CompareFigureData:
    """``B / V_s^(2/(k-1))`` versus omega (theory lines clipped to the plot range)."""
    return _plot_vs_omega(
        sw,
        "amplitude_constant",
        r"$B\,/\,V_s^{2/(k-1)}$  ($V_s$ in the rescaled time $\tau$)",
        ax,
        ylim_factor=1.8,
    )


def plot_errors(sw, ax=None, quantity: str = "fwhm_strain") -> CompareFigureData:
    """Relative error (theory - measured)/measured of each model and labelling vs omega.

    Points where no arch exists are absent; open markers: pulse not settled.
    """
    ax = _axes(ax)
    x = sw.omegas
    curves = {}
    data = CompareFigureData(ax, x, np.full(x.shape, np.nan), sw.settled, x, curves)
    s = sw.settled
    for lab in sw.labellings:
        for c in sw.models:
            e = sw.errors(quantity, lab, c)
            curves[(lab, c)] = e
            col = model_colour(c, sw)
            (ln,) = ax.plot(x, 100 * e, STYLES[lab], color=col, lw=1.0, label=f"{c} ({_LAB[lab]})")
            data.artists.append(ln)
            data.artists.append(ax.plot(x[s], 100 * e[s], "o", color=col, ms=3.5)[0])
            if np.any(~s):
                data.artists.append(
                    ax.plot(x[~s], 100 * e[~s], "o", mfc="none", color=col, ms=3.5)[0]
                )
    # values beyond the +-60 % range: a triangle at the edge instead of nothing
    lim = 60.0
    edge = []
    for (_lab, c), e in curves.items():
        out = np.isfinite(e) & (np.abs(100 * e) > lim)
        if np.any(out):
            y = np.sign(e[out]) * 0.95 * lim
            edge.append(
                ax.plot(x[out], y, "^" if y[0] > 0 else "v", color=model_colour(c, sw), ms=6)[0]
            )
    if edge:
        edge[0].set_label(f"beyond $\\pm${lim:.0f} % (drawn at the edge)")
        data.artists += edge
    ax.axhline(0, color="k", lw=0.6)
    _decorate(ax, sw, x)
    name = {
        "fwhm_strain": "FWHM (strain)",
        "fwhm_force": "FWHM (force)",
        "amplitude_constant": r"$B/V_s^{2/(k-1)}$",
        "beta": r"$\beta$ (vs fit)",
    }[quantity]
    ax.set_ylabel(f"relative error of {name}  [%]")
    ax.set_ylim(-lim, lim)
    ax.set_title(f"k = {sw.k:g}: (theory - measured) / measured; open: not settled", y=1.0)
    ax.legend(fontsize="x-small", ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.14))
    return data


def plot_profile(measurement, ax=None, models=None) -> CompareFigureData:
    """Measured co-moving strain profile (mean and spread), the fitted arch, and each
    model's profile (:meth:`lwa.models.Model.profile`) for both labellings at the
    measured V_s, centred on the fitted arch. ``models``: names (default: every registered
    model).

    ``measured`` holds the binned mean profile, ``curves`` the profiles on ``grid``.
    """
    m = measurement
    ax = _axes(ax)
    p = m.profile
    ok = p.count > 0
    data = CompareFigureData(ax, np.array([m.omega]), p.strain, np.array([m.settled]), p.xi, {})
    data.artists.append(
        ax.fill_between(
            p.xi[ok],
            (p.strain - p.spread)[ok],
            (p.strain + p.spread)[ok],
            color="0.85",
            label="samples: mean $\\pm$ std",
        )
    )
    data.artists.append(ax.plot(p.xi[ok], p.strain[ok], "k-", lw=1.6, label="discrete chain")[0])
    power = 2.0 / (m.k - 1.0)
    f = m.fit
    fitted = cos_arch(p.xi, f.B, f.beta, power, f.xi0)
    data.curves["fit"] = fitted
    data.artists.append(
        ax.plot(
            p.xi,
            fitted,
            ":",
            color="C1",
            lw=2,
            label=f"fit: beta = {f.beta:.3f}, rms {f.rms_mean:.1%}",
        )[0]
    )
    if models is None:
        from ..models import model_names

        models = model_names()
    for lab in STYLES:
        if lab == "light" and m.omega == 1:
            continue
        ot = min(m.omega, 1 / m.omega) if lab == "heavy" else max(m.omega, 1 / m.omega)
        cell = Cell((1.0, ot), m.k)
        for c in models:
            model = get_model(c)
            if not model.exists(cell):
                continue
            y = model.profile(p.xi - f.xi0, cell, m.Vs)
            data.curves[(lab, c)] = y
            data.artists.append(
                ax.plot(
                    p.xi,
                    y,
                    STYLES[lab],
                    color=model_colour(c),
                    lw=1,
                    label=f"theory {c} ({_LAB[lab]})",
                )[0]
            )
    ax.set_xlim(-8, 6)
    ax.set_ylim(0, 1.4 * np.nanmax(p.strain))
    ax.set_xlabel(r"$\xi = x - X(t)$  [D]  (pulse moves to the right)")
    ax.set_ylabel("strain = overlap / D")
    ax.set_title(
        f"k = {m.k:g}, omega = {m.omega:.3g}: co-moving profile"
        + ("" if m.settled else " (pulse not settled)"),
        y=1.0,
    )
    ax.legend(fontsize="x-small")
    return data


#: Fixed subplot parameters (left, right, bottom, top, wspace) of the figures of
#: :func:`save_all`: the margins ``tight_layout`` finds for them (k = 3/2, 20 ratios) plus
#: a little room for wider tick labels. A fixed layout costs no extra draw (``tight_layout``
#: renders the figure once more to measure it: ~45 % of the time of a figure).
LAYOUTS = {
    "fwhm": (0.11, 0.975, 0.135, 0.915, 0.2),
    "fwhm_force": (0.11, 0.975, 0.135, 0.915, 0.2),
    "amplitude_constant": (0.11, 0.975, 0.135, 0.915, 0.2),
    "errors": (0.065, 0.952, 0.335, 0.915, 0.255),
    "profile": (0.12, 0.97, 0.135, 0.915, 0.2),
}

#: The figures :func:`save_all` writes, in order (``<name>.png``).
FIGURES = tuple(LAYOUTS)


def _profile_index(sw) -> int:
    """The settled run nearest omega = 0.27 (any run if none settled)."""
    dist = np.abs(np.log(sw.omegas / 0.27))
    if np.any(sw.settled):
        dist = np.where(sw.settled, dist, np.inf)
    return int(np.argmin(dist))


def draw(sw, name: str):
    """The Axes of figure ``name`` of :func:`save_all` (one of :data:`FIGURES`), laid out.

    Examples
    --------
    >>> draw(None, "map")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: name='map' is not allowed; use one of fwhm, fwhm_force, ...
    """
    if name not in LAYOUTS:
        raise ValueError(f"name={name!r} is not allowed; use one of {', '.join(FIGURES)}")
    import matplotlib.pyplot as plt

    if name == "fwhm":
        ax = plot_fwhm(sw).ax
    elif name == "fwhm_force":
        ax = plot_fwhm(sw, quantity="fwhm_force").ax
    elif name == "amplitude_constant":
        ax = plot_amplitude_constant(sw).ax
    elif name == "errors":
        _, axs = plt.subplots(1, 2, figsize=(12, 4.4))
        plot_errors(sw, axs[0], "fwhm_strain")
        plot_errors(sw, axs[1], "amplitude_constant")
        ax = axs[0]
    else:
        ax = plot_profile(sw.comparisons[_profile_index(sw)].runs[0], models=sw.models).ax
    left, right, bottom, top, wspace = LAYOUTS[name]
    ax.figure.subplots_adjust(left=left, right=right, bottom=bottom, top=top, wspace=wspace)
    return ax


def prepare(plan=None) -> None:
    """Import what :func:`save_all` needs (matplotlib with the Agg backend, pyplot, the
    font list) and, given the plan of a sweep, compute the theory curves its figures draw
    (:func:`theory_curves` keeps them), so that a caller can do both while it waits for
    the results: ``lwa compare`` passes it to :func:`lwa.compare.sweep` as
    ``while_running``. The figures are the same either way.

    Parameters
    ----------
    plan : lwa.compare.SweepPlan or lwa.compare.Sweep, optional
        The sweep's mass ratios, k, models and labellings.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot  # noqa: F401
    from matplotlib import font_manager

    font_manager.findfont(font_manager.FontProperties())
    if plan is not None:
        for q in ("fwhm_strain", "fwhm_force", "amplitude_constant"):
            theory_curves(plan, q)


def figure_path(outdir, name: str) -> str:
    """The file :func:`save_all` writes figure ``name`` to."""
    return os.path.join(outdir, f"{name}.png")


def save_all(sw, outdir, dpi: int = 130, names=None) -> dict:
    """Write fwhm.png, fwhm_force.png, amplitude_constant.png, errors.png and profile.png.

    ``errors.png`` has two panels (FWHM of the strain; amplitude constant); the profile is
    the settled run nearest omega = 0.27 (any run if none settled). ``names``: a subset
    of :data:`FIGURES` to write (default all). Each figure has the fixed layout of
    :data:`LAYOUTS`. Returns ``{name: path}``.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    names = FIGURES if names is None else tuple(names)
    for n in names:
        if n not in LAYOUTS:
            raise ValueError(f"names={n!r} is not allowed; use a subset of {', '.join(FIGURES)}")
    os.makedirs(outdir, exist_ok=True)
    out = {}
    for n in names:
        out[n] = figure_path(outdir, n)
        ax = draw(sw, n)
        ax.figure.savefig(out[n], dpi=dpi)
        plt.close(ax.figure)
    return out


def plot_damped(comparison, ax=None):
    """The damped pulse's peak sensor force along the chain against the attenuation law.

    Dots: the simulated peak force of every bead (for a dimer, the beads of the start
    bead's type, filled, and the others, open); line: the law from the start bead
    (:class:`lwa.compare.damped.DampedComparison`). Returns the axes.
    """
    ax = _axes(ax)
    c = comparison.curve
    b = np.asarray(c["beads"])
    f = np.asarray(c["force"])
    same = np.isin(b, c["law_beads"])
    (dots,) = ax.plot(b[same], f[same], ".", ms=4, label=f"chain, omega = {comparison.omega:g}")
    if not same.all():
        ax.plot(b[~same], f[~same], ".", ms=3, mfc="none", color=dots.get_color())
    ax.plot(c["law_beads"], c["law_force"], "-", lw=1, color=dots.get_color(),
            label=f"attenuation law ({comparison.wave})")  # fmt: skip
    ax.set_xlabel("bead")
    ax.set_ylabel("peak dynamic sensor force (non-dimensional)")
    ax.set_title(f"k = {comparison.k:g}, {comparison.damping}", fontsize=9)
    ax.legend(fontsize=7)
    return ax
