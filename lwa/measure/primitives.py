"""Measurement primitives: refined peaks, half-maximum crossings, time of flight.

The one home of these algorithms: the chain's sensor measurements
(:mod:`lwa.measure.sensors`), the settled-pulse measurement of :mod:`lwa.compare`, the
theory's sensor FWHM (:func:`lwa.theory.fwhm_sensor`) and the paper checks all use them.

Conventions: ``x`` is the abscissa (time or position, any units; strictly increasing),
``y`` the signal, ``i`` the index of its peak sample. A half-maximum crossing is the
sample pair nearest to ``i`` on each side between which ``y`` falls below the level,
linearly interpolated; it is *unresolved* (NaN) if the record ends first.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "refine_peak",
    "refine_peaks",
    "level_walk",
    "level_bracket",
    "crossings",
    "fwhm",
    "time_of_flight",
]


def refine_peak(t: np.ndarray, y: np.ndarray, i: int) -> tuple[float, float]:
    """Vertex of the parabola through samples i-1, i, i+1 (any spacing).

    Returns ``(t[i], y[i])`` at the ends of the record, if the three points are not
    concave, or if the vertex falls outside ``[t[i-1], t[i+1]]``.

    Examples
    --------
    >>> t = np.arange(10.0); y = -(t - 4.3) ** 2
    >>> [round(x, 12) for x in refine_peak(t, y, 4)]
    [4.3, 0.0]
    """
    if i <= 0 or i >= len(y) - 1:
        return float(t[i]), float(y[i])
    t0, t1, t2 = t[i - 1], t[i], t[i + 1]
    y0, y1, y2 = y[i - 1], y[i], y[i + 1]
    denom = (t0 - t1) * (t0 - t2) * (t1 - t2)
    a = (t2 * (y1 - y0) + t1 * (y0 - y2) + t0 * (y2 - y1)) / denom
    b = (t2 * t2 * (y0 - y1) + t1 * t1 * (y2 - y0) + t0 * t0 * (y1 - y2)) / denom
    if a >= 0:
        return float(t1), float(y1)
    tv = -b / (2 * a)
    if not (t0 <= tv <= t2):
        return float(t1), float(y1)
    c = y1 - a * t1 * t1 - b * t1
    return float(tv), float(a * tv * tv + b * tv + c)


def refine_peaks(t: np.ndarray, d: np.ndarray):
    """Refined maximum of every column of ``d`` (samples x signals), uniform spacing.

    The parabola through the three samples around each column's largest sample (its
    vertex clipped to one sample either side).

    Returns
    -------
    times, values, index : ndarray
        Vertex time and value of each column, and the index of its largest sample.

    Examples
    --------
    >>> t = np.arange(10.0)
    >>> d = np.stack([-(t - 4.3) ** 2, -(t - 6.5) ** 2 + 1], axis=1)
    >>> tp, yp, i = refine_peaks(t, d)
    >>> tp.round(12).tolist(), yp.round(12).tolist(), i.tolist()
    ([4.3, 6.5], [0.0, 1.0], [4, 6])
    """
    i = np.argmax(d, axis=0)
    cols = np.arange(d.shape[1])
    i = np.clip(i, 1, d.shape[0] - 2)
    y0, y1, y2 = d[i - 1, cols], d[i, cols], d[i + 1, cols]
    h = t[1] - t[0]
    den = y0 - 2 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(den < 0, 0.5 * (y0 - y2) / den, 0.0)
    s = np.clip(s, -1, 1)
    return t[i] + s * h, y1 - 0.25 * (y0 - y2) * s, i


def level_walk(y: np.ndarray, i: int, level: float) -> tuple[int, int]:
    """Walk from sample ``i`` to the first sample below ``level`` on each side.

    Returns the indices ``(lo, hi)`` where the walks stopped: the first samples below
    ``level``, or the ends of the record if ``y`` stays at or above it.

    Examples
    --------
    >>> level_walk(np.array([0, 1, 3, 4, 2, 2.5]), 3, 2.0)
    (1, 5)
    """
    lo = i
    while lo > 0 and y[lo] >= level:
        lo -= 1
    hi = i
    n = len(y)
    while hi < n - 1 and y[hi] >= level:
        hi += 1
    return lo, hi


def level_bracket(y: np.ndarray, i: int, level: float) -> tuple[int, int] | None:
    """Indices ``(lo, hi)`` of the first samples below ``level`` on each side of ``i``.

    ``None`` if the record ends on either side before ``y`` falls below ``level``.

    Examples
    --------
    >>> level_bracket(np.array([0, 1, 3, 4, 2, 0.5]), 3, 2.0)
    (1, 5)
    """
    lo, hi = level_walk(y, i, level)
    if y[lo] >= level or y[hi] >= level:
        return None
    return lo, hi


def crossings(x: np.ndarray, y: np.ndarray, i: int, level: float) -> tuple[float, float]:
    """Where ``y`` crosses ``level`` nearest to sample ``i`` on each side (linear).

    ``(nan, nan)`` if a crossing is unresolved (see the module conventions).

    Examples
    --------
    >>> crossings(np.arange(6.0), np.array([0, 1, 3, 4, 2, 0.5]), 3, 2.0)
    (1.5, 4.0)
    """
    br = level_bracket(y, i, level)
    if br is None:
        return math.nan, math.nan
    lo, hi = br
    xl = x[lo] + (level - y[lo]) * (x[lo + 1] - x[lo]) / (y[lo + 1] - y[lo])
    xr = x[hi - 1] + (level - y[hi - 1]) * (x[hi] - x[hi - 1]) / (y[hi] - y[hi - 1])
    return float(xl), float(xr)


def fwhm(x: np.ndarray, y: np.ndarray, i: int, peak: float) -> float:
    """Full width at half of ``peak`` around sample ``i`` (units of x); NaN if unresolved.

    Examples
    --------
    >>> x = np.linspace(-3, 3, 6001)
    >>> round(fwhm(x, np.exp(-x**2), 3000, 1.0), 6), round(2 * float(np.sqrt(np.log(2))), 6)
    (1.665109, 1.665109)
    """
    xl, xr = crossings(x, y, i, 0.5 * peak)
    return xr - xl


def time_of_flight(positions, times) -> float:
    """Speed from peak arrival times: ``1/slope`` of the least-squares line ``t(x)``.

    With two points this is ``(x2 - x1) / (t2 - t1)``. Units: those of x per those of t.

    Raises
    ------
    ValueError
        If fewer than two points are given or the arrival times do not increase with x.

    Examples
    --------
    >>> time_of_flight([0.0, 10.0], [1.0, 3.0])
    5.0
    """
    x = np.asarray(positions, dtype=float)
    t = np.asarray(times, dtype=float)
    if x.size < 2 or x.shape != t.shape:
        raise ValueError(
            f"positions/times: need two or more matching points (got {x.size} and {t.size})"
        )
    slope = np.polyfit(x, t, 1)[0] if x.size > 2 else (t[1] - t[0]) / (x[1] - x[0])
    if not slope > 0:
        raise ValueError(
            f"times={t.tolist()!r}: the peak arrives no later downstream, so there is no speed"
        )
    return float(1.0 / slope)
