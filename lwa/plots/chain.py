"""Figures of chain simulations: force-time offset curves and space-time diagrams.

Both functions draw on a given Axes (``ax=None`` creates a figure) and
return what they drew. To write files use :func:`save_figure` (Agg backend,
no display needed).

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> from lwa.chain import hertz_chain, simulate
>>> from lwa.plots.chain import plot_forces, plot_spacetime
>>> r = simulate(hertz_chain("steel:ptfe", beads=20), 1.37)
>>> ax, lines = plot_forces(r, [5, 10, 15])
>>> len(lines)   # three beads and the wall
4
"""

from __future__ import annotations

import numpy as np

__all__ = ["plot_forces", "plot_spacetime", "save_figure"]


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6.0, 4.5))
    return ax


def plot_forces(
    result,
    beads=None,
    *,
    ax=None,
    offset: float | None = None,
    wall: bool = True,
    dynamic: bool = True,
    time_unit: float = 1e-6,
    labels: bool = True,
):
    """Sensor force F_m(t) of chosen beads as vertically offset curves (paper's figures).

    Parameters
    ----------
    result : SimulationResult
    beads : sequence of int, optional
        Beads to show (default: 4 evenly spaced beads).
    ax : matplotlib Axes, optional
    offset : float, optional
        Vertical offset between curves (N); default 1.1 x the largest force.
    wall : bool
        Also draw the dynamic wall force as the lowest curve.
    dynamic : bool
        Subtract the static force (default True).
    time_unit : float
        Time unit of the x axis in s (default microseconds).
    labels : bool
        Label each curve with "bead (material)".

    Returns
    -------
    (Axes, list of Line2D)
    """
    ax = _axes(ax)
    ch = result.chain
    n = ch.n_beads
    if beads is None:
        beads = sorted({max(1, round(x)) for x in np.linspace(1, n, 5)[:-1]})
    beads = [int(j) for j in beads]
    curves = [(ch.bead_label(j), result.sensor_force(j, dynamic)) for j in beads]
    if wall and ch.wall:
        w = result.wall_force - (result.static.forces[-1] if dynamic else 0.0)
        curves.append(("wall", w))
    fmax = max(float(np.max(c)) for _, c in curves) or 1.0
    off = 1.1 * fmax if offset is None else float(offset)
    t = result.t / time_unit
    lines = []
    for i, (lab, f) in enumerate(curves):
        y0 = (len(curves) - 1 - i) * off
        (ln,) = ax.plot(t, f + y0, lw=1.0, label=lab)
        lines.append(ln)
        if labels:
            ax.annotate(
                lab,
                xy=(t[-1], y0),
                xytext=(3, 2),
                textcoords="offset points",
                fontsize=8,
                ha="right",
                va="bottom",
                color=ln.get_color(),
            )
    unit = {1e-6: "µs", 1e-3: "ms", 1.0: "s"}.get(time_unit, f"{time_unit:g} s")
    force_unit = "N" if ch.units == "SI" else "model units"
    ax.set_xlabel(f"time ({unit})")
    ax.set_ylabel(f"force ({force_unit}), curves offset by {off:.3g}")
    ax.set_title(" : ".join(dict.fromkeys(ch.names[1:])) + f", {n} beads")
    return ax, lines


def plot_spacetime(
    result,
    *,
    ax=None,
    quantity: str = "force",
    time_unit: float = 1e-6,
    cmap: str = "viridis",
    colorbar: bool = True,
    vmax: float | None = None,
):
    """Space-time diagram: bead index (y) against time (x), colour = force.

    Parameters
    ----------
    quantity : {"force", "overlap", "velocity"}
        Dynamic sensor force F_m (N), contact overlap below each bead (m), or
        bead velocity (m/s).
    vmax : float, optional
        Top of the colour scale; default the 99.9th percentile (so that the
        impact at bead 1 does not saturate the scale).

    Returns
    -------
    (Axes, AxesImage)
    """
    ax = _axes(ax)
    n = result.chain.n_beads
    if quantity == "force":
        z, lab = result.sensor_forces(), "dynamic force F_m"
    elif quantity == "overlap":
        z, lab = result.overlaps[:, 1:], "overlap δ"
    elif quantity == "velocity":
        if result.v is None:
            raise ValueError("quantity='velocity' needs a run with Record(velocities=True)")
        z, lab = result.v[:, 1:], "velocity"
    else:
        raise ValueError(f"quantity={quantity!r} is not allowed; use force, overlap or velocity")
    t = result.t / time_unit
    vmax = float(np.percentile(z, 99.9)) if vmax is None else vmax
    im = ax.imshow(
        z.T,
        aspect="auto",
        origin="lower",
        cmap=cmap,
        interpolation="nearest",
        extent=(t[0], t[-1], 0.5, n + 0.5),
        vmax=vmax,
    )
    unit = {1e-6: "µs", 1e-3: "ms", 1.0: "s"}.get(time_unit, f"{time_unit:g} s")
    ax.set_xlabel(f"time ({unit})")
    ax.set_ylabel("bead index")
    if colorbar:
        ax.figure.colorbar(im, ax=ax, label=lab)
    return ax, im


def save_figure(ax, path, dpi: int = 150) -> None:
    """Save the figure of ``ax`` to ``path`` (Agg backend) and close it."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig = ax.figure
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
