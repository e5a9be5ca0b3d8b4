"""Measurement primitives: refined peaks, half-maximum crossings, time of flight.

The one home of these algorithms: the chain's sensor measurements
(:mod:`lwa.measure.sensors`), the settled-pulse measurement of :mod:`lwa.compare`, the
theory's sensor FWHM (:func:`lwa.theory.fwhm_sensor`) and the paper checks all use them.

Conventions: ``x`` is the abscissa (time or position, any units; strictly increasing),
``y`` the signal, ``i`` the index of its peak sample. A half-maximum crossing is the
sample pair nearest to ``i`` on each side between which ``y`` falls below the level; it is
*unresolved* (NaN) if the record ends first.

Interpolants
------------
Without derivatives (the default), a peak is the vertex of the parabola through three
samples and a crossing is linear between two: errors O(h^2) for sample spacing h.
With the slopes ``dy`` (and curvatures ``d2y``) at the samples, e.g. a sensor force's
``dF/dt`` and ``d^2F/dt^2`` from the recorded velocities and accelerations
(:meth:`lwa.chain.SimulationResult.sensor_force_rate`), every sample interval carries
the cubic (quintic) Hermite interpolant, which matches the values and derivatives at
both ends: values to O(h^4) (O(h^6)), peak times to O(h^3) (O(h^5)). The recorded
derivatives are exact for the recorded state, so the measurement is as accurate as the
integrator. A sample whose ``d2y`` is not finite (NaN: e.g. an open contact, where the
force is not smooth) makes its two intervals cubic; a non-finite ``dy`` falls back to
the sample-based interpolant.

Cubic pieces
------------
:func:`cubic_max` and :func:`cubic_root` work on many cubic pieces at once: ``c`` of shape
``(4, m)``, highest power first, ``p(s) = ((c[0] s + c[1]) s + c[2]) s + c[3]`` in a local
coordinate ``s`` (the layout of ``scipy.interpolate.CubicSpline.c``). The not-a-knot cubic
spline through a profile (:func:`not_a_knot_slopes`, :func:`spline_pieces`) is that of
``CubicSpline(x, y)`` (its default), computed with numpy alone.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "largest_sensor_force",
    "largest_sensor_force_of",
    "hermite_coefficients",
    "hermite_value",
    "refine_peak",
    "refine_peaks",
    "level_walk",
    "level_bracket",
    "crossings",
    "fwhm",
    "time_of_flight",
    "cubic_critical_points",
    "cubic_value",
    "cubic_max",
    "cubic_root",
    "not_a_knot_slopes",
    "spline_pieces",
]


def hermite_coefficients(h, y0, y1, m0, m1, c0=None, c1=None) -> np.ndarray:
    """Power-basis coefficients of the Hermite interpolant on one interval.

    The polynomial ``p(s) = sum_k coef[k] s^k``, ``s = (x - x0) / h`` in [0, 1], matches
    the values ``y0, y1``, the slopes ``m0, m1`` (dy/dx) and, if given, the curvatures
    ``c0, c1`` (d^2y/dx^2) at both ends: cubic (4 coefficients) or quintic (6).

    Examples
    --------
    >>> c = hermite_coefficients(2.0, 0.0, 8.0, 0.0, 12.0, 0.0, 12.0)   # y = x^3
    >>> np.round(c, 12).tolist()   # 8 s^3
    [0.0, 0.0, 0.0, 8.0, 0.0, 0.0]
    """
    m0, m1 = m0 * h, m1 * h
    if c0 is None or c1 is None:
        return np.array(
            [y0, m0, 3.0 * (y1 - y0) - 2.0 * m0 - m1, 2.0 * (y0 - y1) + m0 + m1], dtype=float
        )
    c0, c1 = c0 * h * h, c1 * h * h
    r0 = y1 - y0 - m0 - 0.5 * c0
    r1 = m1 - m0 - c0
    r2 = c1 - c0
    return np.array(
        [
            y0,
            m0,
            0.5 * c0,
            10.0 * r0 - 4.0 * r1 + 0.5 * r2,
            -15.0 * r0 + 7.0 * r1 - r2,
            6.0 * r0 - 3.0 * r1 + 0.5 * r2,
        ],
        dtype=float,
    )


def _interval(x, y, dy, d2y, j):
    """``(x_j, h, coef)`` of the Hermite interpolant on ``[x_j, x_{j+1}]`` or None."""
    if dy is None or not (math.isfinite(dy[j]) and math.isfinite(dy[j + 1])):
        return None
    h = float(x[j + 1] - x[j])
    curv = d2y is not None and math.isfinite(d2y[j]) and math.isfinite(d2y[j + 1])
    coef = hermite_coefficients(
        h,
        float(y[j]),
        float(y[j + 1]),
        float(dy[j]),
        float(dy[j + 1]),
        float(d2y[j]) if curv else None,
        float(d2y[j + 1]) if curv else None,
    )
    return float(x[j]), h, coef


def _unit_roots(coef) -> list[float]:
    """Real roots of ``sum coef[k] s^k`` in [0, 1], polished by Newton's method."""
    P = np.polynomial.polynomial
    c = np.trim_zeros(np.asarray(coef, float), "b")
    if c.size < 2:
        return []
    scale = float(np.max(np.abs(c)))
    if scale == 0.0:
        return []
    dc = P.polyder(c)
    out = []
    for r in P.polyroots(c):
        if abs(r.imag) > 1e-6 * max(1.0, abs(r.real)) or not -1e-6 <= r.real <= 1 + 1e-6:
            continue
        s = float(r.real)
        for _ in range(3):
            d = float(P.polyval(s, dc))
            if d == 0.0:
                break
            s -= float(P.polyval(s, c)) / d
        if -1e-9 <= s <= 1 + 1e-9:
            out.append(min(max(s, 0.0), 1.0))
    return out


def hermite_value(x, y, dy, d2y, xq) -> np.ndarray:
    """Hermite interpolant of the samples (values, slopes ``dy``, curvatures ``d2y`` or
    None) at the points ``xq`` (inside ``[x[0], x[-1]]``); see the module conventions.

    Examples
    --------
    >>> x = np.linspace(0.0, 1.0, 5)
    >>> float(hermite_value(x, np.sin(x), np.cos(x), -np.sin(x), [0.3])[0] - np.sin(0.3)) < 1e-8
    True
    """
    x = np.asarray(x, float)
    xq = np.atleast_1d(np.asarray(xq, float))
    if np.any(xq < x[0]) or np.any(xq > x[-1]):
        raise ValueError(f"xq={xq.tolist()!r} is outside the record [{x[0]}, {x[-1]}]")
    out = np.empty(xq.shape)
    P = np.polynomial.polynomial
    for n, q in enumerate(xq):
        j = min(int(np.searchsorted(x, q, side="right")) - 1, x.size - 2)
        iv = _interval(x, y, dy, d2y, j)
        if iv is None:  # linear
            out[n] = y[j] + (q - x[j]) * (y[j + 1] - y[j]) / (x[j + 1] - x[j])
        else:
            x0, h, coef = iv
            out[n] = P.polyval((q - x0) / h, coef)
    return out


def _parabola_peak(t, y, i):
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


def refine_peak(t: np.ndarray, y: np.ndarray, i: int, *, dy=None, d2y=None) -> tuple[float, float]:
    """Refined maximum ``(time, value)`` near sample ``i``.

    Without ``dy``: the vertex of the parabola through samples i-1, i, i+1 (any
    spacing); ``(t[i], y[i])`` at the ends of the record, if the three points are not
    concave, or if the vertex falls outside ``[t[i-1], t[i+1]]``.

    With the slopes ``dy`` (and curvatures ``d2y``) at the samples: the largest value of
    the cubic (quintic) Hermite interpolant on ``[t[i-1], t[i+1]]`` (module conventions),
    accurate to the order of the derivatives; the parabola where they are not finite.

    Examples
    --------
    >>> t = np.arange(10.0); y = -(t - 4.3) ** 2
    >>> [round(x, 12) for x in refine_peak(t, y, 4)]
    [4.3, 0.0]
    >>> t = np.linspace(0.0, 3.0, 13)   # sin(t): its maximum is at pi/2, between samples
    >>> tp, yp = refine_peak(t, np.sin(t), 6, dy=np.cos(t), d2y=-np.sin(t))
    >>> bool(abs(tp - np.pi / 2) < 1e-7 and abs(yp - 1) < 1e-8)   # the parabola: 3e-4, 4e-5
    True
    """
    if dy is None:
        return _parabola_peak(t, y, i)
    n = len(y)
    P = np.polynomial.polynomial
    best = (float(t[i]), float(y[i]))
    for j in (i - 1, i):
        if j < 0 or j + 1 >= n:
            continue
        iv = _interval(t, y, dy, d2y, j)
        if iv is None:
            return _parabola_peak(t, y, i)
        x0, h, coef = iv
        for s in _unit_roots(P.polyder(coef)):
            val = float(P.polyval(s, coef))
            if val > best[1]:
                best = (x0 + s * h, val)
    return best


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


def crossings(
    x: np.ndarray, y: np.ndarray, i: int, level: float, *, dy=None, d2y=None
) -> tuple[float, float]:
    """Where ``y`` crosses ``level`` nearest to sample ``i`` on each side.

    Linear between the bracketing samples without ``dy``; with the slopes ``dy`` (and
    curvatures ``d2y``), the crossing of the cubic (quintic) Hermite interpolant on that
    sample interval nearest to the peak (module conventions). ``(nan, nan)`` if a
    crossing is unresolved.

    Examples
    --------
    >>> crossings(np.arange(6.0), np.array([0, 1, 3, 4, 2, 0.5]), 3, 2.0)
    (1.5, 4.0)
    >>> x = np.linspace(-2.0, 2.0, 9)   # exp(-x^2) = 1/2 at x = +-sqrt(ln 2) = +-0.8326
    >>> y = np.exp(-x * x)
    >>> xl, xr = crossings(x, y, 4, 0.5, dy=-2 * x * y, d2y=(4 * x * x - 2) * y)
    >>> round(xl, 4), round(xr, 4)
    (-0.8326, 0.8326)
    """
    br = level_bracket(y, i, level)
    if br is None:
        return math.nan, math.nan
    lo, hi = br
    xl = _crossing(x, y, dy, d2y, lo, level, last=True)
    xr = _crossing(x, y, dy, d2y, hi - 1, level, last=False)
    return float(xl), float(xr)


def _crossing(x, y, dy, d2y, j, level, *, last):
    """Crossing of ``level`` on ``[x_j, x_{j+1}]`` (whose samples bracket it): the last
    (``last``) or first one of the interpolant; linear without derivatives."""
    iv = _interval(x, y, dy, d2y, j)
    if iv is not None:
        x0, h, coef = iv
        c = coef.copy()
        c[0] -= level
        roots = _unit_roots(c)
        if roots:
            return x0 + (max(roots) if last else min(roots)) * h
    return x[j] + (level - y[j]) * (x[j + 1] - x[j]) / (y[j + 1] - y[j])


def fwhm(x: np.ndarray, y: np.ndarray, i: int, peak: float, *, dy=None, d2y=None) -> float:
    """Full width at half of ``peak`` around sample ``i`` (units of x); NaN if unresolved.

    ``dy``, ``d2y``: optional derivatives at the samples for Hermite crossings
    (:func:`crossings`).

    Examples
    --------
    >>> x = np.linspace(-3, 3, 6001)
    >>> round(fwhm(x, np.exp(-x**2), 3000, 1.0), 6), round(2 * float(np.sqrt(np.log(2))), 6)
    (1.665109, 1.665109)
    """
    xl, xr = crossings(x, y, i, 0.5 * peak, dy=dy, d2y=d2y)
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


def cubic_critical_points(c, lo_s, hi_s):
    """Real roots of the derivative of cubic pieces ``c`` (module section "Cubic pieces"),
    clipped to ``[lo_s, hi_s]``: two arrays of shape (m,) (``lo_s`` where there is none).

    Examples
    --------
    >>> c = np.array([[1.0], [0.0], [-3.0], [0.0]])   # s^3 - 3 s: critical points +-1
    >>> [float(r[0]) for r in cubic_critical_points(c, -2.0, 2.0)]
    [1.0, -1.0]
    """
    a3, a2, a1 = 3.0 * c[0], 2.0 * c[1], c[2]
    lo_s = np.broadcast_to(np.asarray(lo_s, float), a1.shape)
    hi_s = np.broadcast_to(np.asarray(hi_s, float), a1.shape)
    with np.errstate(all="ignore"):
        disc = a2 * a2 - 4.0 * a3 * a1
        sq = np.sqrt(np.maximum(disc, 0.0))
        quad = (np.abs(a3) > 0) & (disc >= 0)
        lin = (np.abs(a3) == 0) & (a2 != 0)
        out = []
        for sign in (1.0, -1.0):
            r = np.where(quad, (-a2 + sign * sq) / np.where(quad, 2.0 * a3, 1.0), lo_s)
            r = np.where(lin, -a1 / np.where(lin, a2, 1.0), r)
            r = np.where(np.isfinite(r), r, lo_s)
            out.append(np.clip(r, lo_s, hi_s))
    return out


def cubic_value(c, s):
    """Value of the cubic pieces ``c`` (4, m) at ``s`` (broadcast against (m,))."""
    return ((c[0] * s + c[1]) * s + c[2]) * s + c[3]


def cubic_max(c, piece, lo_s, hi_s):
    """Largest value of cubic pieces ``c`` on ``s in [lo_s, hi_s]`` and its abscissa
    ``piece + s``: the ends and the critical points inside.

    Returns
    -------
    x, value : ndarray, shape (m,)

    Examples
    --------
    >>> c = np.array([[-1.0], [0.0], [0.75], [0.0]])   # -s^3 + 3 s / 4: max at s = 1/2
    >>> x, v = cubic_max(c, 2.0, 0.0, 1.0)
    >>> float(x[0]), float(v[0])
    (2.5, 0.25)
    """
    lo_b = np.broadcast_to(np.asarray(lo_s, float), c[0].shape)
    hi_b = np.broadcast_to(np.asarray(hi_s, float), c[0].shape)
    s = np.stack([lo_b, hi_b, *cubic_critical_points(c, lo_s, hi_s)])
    v = cubic_value(c, s)
    j = np.argmax(v, axis=0)
    cols = np.arange(v.shape[1])
    return piece + s[j, cols], v[j, cols]


def cubic_root(c, level, lo_s, hi_s, last=False, iterations=60):
    """The smallest (``last=False``) or largest root of ``cubic - level`` in
    ``[lo_s, hi_s]`` per column (NaN where the cubic does not cross ``level`` there).

    The interval is cut at the critical points into pieces on which the cubic is
    monotonic; the root is found in the first (last) piece whose ends lie on both sides
    of ``level``, by Newton steps kept inside a shrinking bracket (a bisection step
    wherever Newton would leave it), to round-off.

    Examples
    --------
    >>> c = np.array([[1.0], [0.0], [-1.0], [0.0]])   # s^3 - s: roots -1, 0, 1
    >>> float(cubic_root(c, 0.0, -0.5, 2.0)[0]), float(cubic_root(c, 0.0, -0.5, 2.0, last=True)[0])
    (0.0, 1.0)
    """
    lo_b = np.broadcast_to(np.asarray(lo_s, float), c[0].shape)
    hi_b = np.broadcast_to(np.asarray(hi_s, float), c[0].shape)
    r1, r2 = cubic_critical_points(c, lo_s, hi_s)
    br = np.stack([lo_b, np.minimum(r1, r2), np.maximum(r1, r2), hi_b])
    f = cubic_value(c, br) - level
    change = (np.sign(f[:-1]) != np.sign(f[1:])) | (f[1:] == 0)
    order = [2, 1, 0] if last else [0, 1, 2]
    pick = np.full(f.shape[1], -1)
    for j in order[::-1]:  # the first in ``order`` wins
        pick = np.where(change[j], j, pick)
    cols = np.arange(f.shape[1])
    pj = np.maximum(pick, 0)
    a, b = br[pj, cols], br[pj + 1, cols]
    fa = f[pj, cols]
    s = 0.5 * (a + b)
    for _ in range(iterations):
        fs = cubic_value(c, s) - level
        same = np.sign(fs) == np.sign(fa)
        a, fa = np.where(same, s, a), np.where(same, fs, fa)
        b = np.where(same, b, s)
        with np.errstate(all="ignore"):
            ds = fs / ((3.0 * c[0] * s + 2.0 * c[1]) * s + c[2])
        nxt = s - ds
        inside = np.isfinite(nxt) & (nxt >= np.minimum(a, b)) & (nxt <= np.maximum(a, b))
        nxt = np.where(inside, nxt, 0.5 * (a + b))
        moved = np.abs(nxt - s) > 4e-16 * np.maximum(np.abs(s), 1.0)
        s = nxt
        if not np.any(moved & (pick >= 0)):
            break
    return np.where(pick >= 0, s, np.nan)


def not_a_knot_slopes(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Slopes dy/dx at the knots of the not-a-knot cubic spline through ``(x, y)``.

    The spline of ``scipy.interpolate.CubicSpline(x, y)`` (its default boundary
    condition): continuous second derivative at every interior knot, continuous third
    derivative at the second and the second-last. Two points give the line, three the
    parabola through them. ``x`` strictly increasing, ``x.size >= 2``. A dense solve:
    meant for profiles of up to a few hundred knots (:func:`spline_pieces` windows).

    Examples
    --------
    >>> x = np.arange(6.0)
    >>> np.round(not_a_knot_slopes(x, x**3), 12).tolist()   # a cubic is reproduced
    [0.0, 3.0, 12.0, 27.0, 48.0, 75.0]
    """
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    n = x.size
    if n < 2 or y.shape != x.shape:
        raise ValueError(f"x, y: need two or more matching points (got {x.size} and {y.size})")
    dx = np.diff(x)
    sl = np.diff(y) / dx
    if n == 2:
        return np.array([sl[0], sl[0]])
    if n == 3:  # the parabola through the three points
        a = (sl[1] - sl[0]) / (x[2] - x[0])
        return np.array([sl[0] - a * dx[0], sl[0] + a * dx[0], sl[1] + a * dx[1]])
    M = np.zeros((n, n))
    b = np.empty(n)
    i = np.arange(1, n - 1)
    M[i, i - 1] = dx[1:]
    M[i, i] = 2.0 * (dx[:-1] + dx[1:])
    M[i, i + 1] = dx[:-1]
    b[1:-1] = 3.0 * (dx[1:] * sl[:-1] + dx[:-1] * sl[1:])
    d = x[2] - x[0]
    M[0, 0], M[0, 1] = dx[1], d
    b[0] = ((dx[0] + 2.0 * d) * dx[1] * sl[0] + dx[0] ** 2 * sl[1]) / d
    d = x[-1] - x[-3]
    M[-1, -2], M[-1, -1] = d, dx[-2]
    b[-1] = (dx[-1] ** 2 * sl[-2] + (2.0 * d + dx[-1]) * dx[-2] * sl[-1]) / d
    return np.linalg.solve(M, b)


def spline_pieces(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Cubic pieces (module section "Cubic pieces") of the not-a-knot spline through
    ``(x, y)``, shape (4, n-1): piece j in the local coordinate ``s = (x - x_j) / h_j``
    in [0, 1], ``h_j = x_{j+1} - x_j``.

    Examples
    --------
    >>> x = np.arange(5.0)
    >>> c = spline_pieces(x, x**2)
    >>> float(cubic_value(c[:, 2:3], 0.5)[0])   # x = 2.5
    6.25
    """
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    m = not_a_knot_slopes(x, y)
    h = np.diff(x)
    y0, y1, m0, m1 = y[:-1], y[1:], m[:-1] * h, m[1:] * h
    return np.stack([2.0 * (y0 - y1) + m0 + m1, 3.0 * (y1 - y0) - 2.0 * m0 - m1, m0, y0])


# The largest dynamic sensor force of a record (lwa.measure.sensors re-exports these;
# they live here so that lwa.chain uses them without importing the measure layer).


def largest_sensor_force(result) -> float:
    """Largest dynamic sensor force of any bead over the record (N).

    The maximum of ``result.sensor_forces()`` (over the recorded beads for a record of
    some particles, ``simulate(record=Record(beads=...))``), the same number, found without the
    samples x beads matrix of forces: the largest overlap of every contact over the
    samples gives, for bead j, the bound ``(F_{j-1}^max + F_j^max) / 2`` on its sensor
    force and, at the samples where they occur, exact values; the force is then
    evaluated only where both contacts' overlaps can still reach the best value found
    (a few samples per bead for a pulse). Memory O(n_s) per block of beads; cached on a
    :class:`lwa.chain.SimulationResult` as its ``largest_sensor_force``. A run with
    :class:`lwa.chain.StreamPeaks` measured it during the run, over every bead (that value).
    """
    streamed = getattr(result, "streamed", None)
    if streamed is not None:
        return streamed.largest_sensor_force
    n = result.chain.n_beads
    u = getattr(result, "u", None)
    if (
        u is None
        or getattr(result, "particles", None) is not None
        or getattr(result, "damped", False)
    ):  # a damped run's total forces need the velocities: bead by bead
        beads = getattr(result, "recorded_beads", range(1, n + 1))
        return max(float(np.max(result.sensor_force(int(j)))) for j in beads)
    W = result.static.forces
    return largest_sensor_force_of(u, result.chain.stiffness, result.chain.exponent, W)


def largest_sensor_force_of(u: np.ndarray, A: np.ndarray, k: float, W: np.ndarray) -> float:
    """Largest dynamic sensor force (N) of samples ``u`` (n_s, n+1) of a whole chain.

    As :func:`largest_sensor_force`, from the arrays: contact stiffnesses ``A`` (n+1,;
    ``A[n]`` the wall, 0 without one), exponent ``k``, static contact forces ``W``.
    """
    A = np.asarray(A, float)
    k = float(k)
    s0 = 0.5 * (W[:-1] + W[1:])  # static sensor force of beads 1..n
    ns, n1 = u.shape
    n = n1 - 1
    rows = max(1, min(ns, 1_000_000 // n1))
    buf = np.empty((rows, n1))

    def overlaps(lo, c0=0, c1=n1):  # u_c - u_{c+1}, contacts c0..c1-1 (u_{n+1} = 0: wall)
        blk = u[lo : lo + rows]
        d = buf[: blk.shape[0], : c1 - c0]
        hi = min(c1, n1 - 1)
        np.subtract(blk[:, c0:hi], blk[:, c0 + 1 : hi + 1], out=d[:, : hi - c0])
        if c1 == n1:
            d[:, -1] = blk[:, -1]
        return d

    # (1) the largest overlap of every contact over the samples: a bound per bead
    dmax = np.full(n1, -np.inf)
    for lo in range(0, ns, rows):
        np.maximum(dmax, np.max(overlaps(lo), axis=0), out=dmax)
    fmax = A * np.maximum(dmax, 0.0) ** k  # the largest force of every contact
    upper = 0.5 * (fmax[:-1] + fmax[1:]) - s0  # bound on the sensor force of each bead
    # (2) the exact sensor forces of the beads with the largest bounds: the best so far
    top = np.argsort(upper)[-8:] + 1
    every = np.arange(ns)
    best = max(float(np.max(_sensor_exact(u, A, k, s0, every, int(j)))) for j in top)
    # (3) the rest: only where both overlaps of a bead can still give more than ``best``
    need = upper > best
    need[top - 1] = False
    if not np.any(need):
        return best
    with np.errstate(divide="ignore", invalid="ignore"):
        th_lo = _overlap_threshold(2.0 * (best + s0) - fmax[1:], A[:-1], k)
        th_hi = _overlap_threshold(2.0 * (best + s0) - fmax[:-1], A[1:], k)
    th_lo[~need] = np.inf
    j0, j1 = int(np.argmax(need)), n - int(np.argmax(need[::-1]))  # beads j0+1 .. j1
    for lo in range(0, ns, rows):
        d = overlaps(lo, j0, j1 + 1)  # contacts j0 .. j1
        r, c = np.nonzero((d[:, :-1] >= th_lo[j0:j1]) & (d[:, 1:] >= th_hi[j0:j1]))
        if r.size:
            j = j0 + c + 1
            best = max(best, float(np.max(_sensor_exact(u, A, k, s0, lo + r, j))))
    return best


def _overlap_threshold(force, A, k):
    """Overlap at which ``A delta^k`` reaches ``force`` (-inf where any overlap does,
    +inf where none does: ``A = 0``)."""
    out = np.where(force > 0, (np.maximum(force, 0.0) / A) ** (1.0 / k), -np.inf)
    return np.where((A > 0) | ~(force > 0), out, np.inf)


def _sensor_exact(u, A, k, s0, r, j):
    """Dynamic sensor force of beads ``j`` at samples ``r`` (N), as ``sensor_force``."""
    lower = np.where(j < u.shape[1] - 1, u[r, np.minimum(j + 1, u.shape[1] - 1)], 0.0)
    d_lo = np.maximum(u[r, j - 1] - u[r, j], 0.0)
    d_hi = np.maximum(u[r, j] - lower, 0.0)
    return 0.5 * (A[j - 1] * d_lo**k + A[j] * d_hi**k) - s0[j - 1]
