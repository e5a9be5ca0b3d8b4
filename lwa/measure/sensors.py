"""Pulse measurements as in the paper: peak forces, time-of-flight speed, FWHM.

Definitions
-----------
Sensor force
    ``F_m(t)`` of bead j: mean of its two contact forces with the static
    value removed (:meth:`lwa.chain.SimulationResult.sensor_force`), as in the paper
    ("we averaged the force between adjacent beads").
Reflection cut-off ``t_R``
    The time of the first maximum of the dynamic wall force (the first local
    maximum exceeding half of the wall force's maximum over the record).
    After ``t_R`` the reflected pulse travels back up the chain, so every
    incident-pulse measurement uses samples with ``t <= t_R`` only. Without a
    wall, or if the wall force never exceeds 1 % of the largest sensor force
    (the pulse has not arrived yet), ``t_R = +inf``.
Peak of bead j
    The first local maximum of the samples of ``F_m(t)``, ``t <= t_R``, whose value
    is at least ``fraction`` (default 0.5) of the maximum of ``F_m`` over
    ``t <= t_R``; refined to the maximum of the interpolant between samples (below).
Interpolant between samples
    With the velocities recorded (the default), the quintic Hermite interpolant of
    ``F_m`` through its values, rates ``dF_m/dt`` and curvatures ``d^2F_m/dt^2`` at
    the samples (:meth:`lwa.chain.SimulationResult.sensor_force_data`, computed from
    the recorded positions, velocities and accelerations): its error is O(h^6) for
    sample spacing h, so peak times, peak forces and half-maximum crossings are as
    accurate as the integrator (order 4 for the default ``bm4``). Without velocities
    (``Record(velocities=False)``), or with ``interpolant="samples"``: the parabola
    through the three samples around the peak and straight lines between samples for
    the crossings, errors O(h^2). See :mod:`lwa.measure.primitives`, "Interpolants".
Time-of-flight speed
    ``V = (x_j2 - x_j1) / (t_j2 - t_j1)`` with peak times ``t_j`` and
    centre-to-centre distance ``x_j2 - x_j1`` in the just-touching chain; for
    equal beads (all of the paper's: d = 4.76 mm) this is the paper's
    ``(j2 - j1) d / (t_j2 - t_j1)``.
Temporal FWHM
    Duration for which ``F_m(t)`` stays above half its peak value around the
    peak: the half-maximum crossings nearest to the peak on either side, of the
    interpolant between samples.
FWHM in beads (temporal)
    ``FWHM_t(j) * V / d_j`` with ``d_j`` the local centre spacing
    ``(x_{j+1} - x_{j-1}) / 2`` (the bead diameter for equal beads).
Spatial FWHM
    At one instant, the width (in beads, i.e. bead-index units) of the
    profile ``j -> F_m(j)``, from the half-maximum crossings nearest to the
    largest value of a cubic spline through the beads. The bead grid limits
    its accuracy: for a sech^2 pulse 2 beads wide it is exact to 0.01 bead
    when the peak sits on a bead, but overestimated by up to ~0.25 bead when
    the peak is midway between two beads. :func:`summarize` therefore takes
    it at the peak time of the last sensor bead (peak on that bead), the profile
    interpolated in time to that instant
    (:meth:`lwa.chain.SimulationResult.sensor_forces_at`). The temporal FWHM has no
    such limitation.

Examples
--------
>>> import numpy as np
>>> from lwa.measure.sensors import temporal_fwhm
>>> t = np.linspace(-5, 5, 2001)
>>> round(temporal_fwhm(t, np.cosh(t) ** -2), 3)   # 2 arccosh(sqrt(2)) = 1.7627
1.763
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .primitives import (
    cubic_max,
    cubic_root,
    fwhm,
    largest_sensor_force,
    largest_sensor_force_of,
    level_bracket,
    refine_peak,
    spline_pieces,
    time_of_flight,
)

#: Knots of the spatial profile kept beyond its half-maximum crossings (spatial_fwhm).
_SPLINE_MARGIN = 24

#: Interpolants between samples (module docstring): "auto" = "hermite" when the
#: velocities were recorded, else "samples".
INTERPOLANTS = ("auto", "hermite", "samples")

__all__ = [
    "INTERPOLANTS",
    "Peak",
    "BeadPeaks",
    "PulseSummary",
    "refine_peak",
    "first_peak",
    "sensor_signal",
    "reflection_time",
    "largest_sensor_force",
    "largest_sensor_force_of",
    "bead_peaks",
    "time_of_flight_speed",
    "temporal_fwhm",
    "spatial_fwhm",
    "spatial_fwhm_at",
    "local_spacing",
    "summarize",
    "peak_table",
]


@dataclass(frozen=True)
class Peak:
    """A refined maximum: ``time`` (s), ``value`` (N), ``index`` (nearest sample)."""

    time: float
    value: float
    index: int


@dataclass(frozen=True)
class BeadPeaks:
    """Peaks of several beads: ``beads`` (indices), ``times`` (s), ``forces`` (N)."""

    beads: np.ndarray
    times: np.ndarray
    forces: np.ndarray
    reflection_time: float


def first_peak(
    t: np.ndarray,
    y: np.ndarray,
    *,
    fraction: float = 0.5,
    t_max: float = math.inf,
    dy: np.ndarray | None = None,
    d2y: np.ndarray | None = None,
) -> Peak:
    """First local maximum of y(t), t <= t_max, with value >= fraction * max.

    Parameters
    ----------
    t, y : ndarray
        Sample times (s) and signal (e.g. a sensor force, N).
    fraction : float
        Threshold relative to the maximum over the window, in (0, 1].
    t_max : float
        End of the window (s), e.g. the reflection cut-off.
    dy, d2y : ndarray, optional
        dy/dt and d^2y/dt^2 at the samples: the peak is refined on the cubic or quintic
        Hermite interpolant (:func:`lwa.measure.refine_peak`); without
        them, on the parabola through three samples.
    """
    if not (0 < fraction <= 1):
        raise ValueError(f"fraction={fraction!r} is not allowed; it must lie in (0, 1]")
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    n = int(np.searchsorted(t, t_max, side="right"))
    if n < 1:
        raise ValueError("no samples before t_max")
    w = y[:n]
    ymax = float(np.max(w))
    thr = fraction * ymax
    for i in range(n):
        if w[i] >= thr and (i == n - 1 or w[i] >= w[i + 1]) and (i == 0 or w[i] > w[i - 1]):
            # refine using the full record (the neighbour after the window is still valid data)
            tp, yp = refine_peak(t, y, i, dy=dy, d2y=d2y)
            return Peak(tp, yp, i)
    i = int(np.argmax(w))
    tp, yp = refine_peak(t, y, i, dy=dy, d2y=d2y)
    return Peak(tp, yp, i)


def _check_interpolant(interpolant: str) -> None:
    if interpolant not in INTERPOLANTS:
        raise ValueError(
            f"interpolant={interpolant!r} is not allowed; use one of {', '.join(INTERPOLANTS)}"
        )


def sensor_signal(result, j: int, interpolant: str = "auto"):
    """``(F_m, dF_m/dt, d^2F_m/dt^2)`` of bead j for the measurements (N, N/s, N/s^2).

    The derivatives are None for ``interpolant="samples"`` and, with ``"auto"``, when
    the velocities were not recorded; ``"hermite"`` without velocities is an error.
    """
    _check_interpolant(interpolant)
    recorded = getattr(result, "v", None) is not None
    if interpolant == "hermite" and not recorded:
        raise ValueError(
            "interpolant='hermite' needs the velocities; simulate with Record(velocities=True)"
        )
    if interpolant == "samples" or not recorded:
        return result.sensor_force(j), None, None
    return result.sensor_force_data(j, derivatives=True)


def reflection_time(result) -> float:
    """Reflection cut-off t_R (s): first maximum of the dynamic wall force (see module doc).

    The streamed value of a run with :class:`lwa.chain.StreamPeaks` (the same to round-off).
    """
    streamed = getattr(result, "streamed", None)
    if streamed is not None:
        return streamed.reflection_time
    ch = result.chain
    if not ch.wall:
        return math.inf
    wall = result.wall_force - result.static.forces[-1]
    ref = getattr(result, "largest_sensor_force", None)
    ref = largest_sensor_force(result) if ref is None else ref
    if not np.max(wall) > 0.01 * ref:
        return math.inf
    return first_peak(result.t, wall, fraction=0.5).time


def bead_peaks(
    result, beads=None, *, fraction: float = 0.5, interpolant: str = "auto"
) -> BeadPeaks:
    """Peak (refined) of the dynamic sensor force of each bead before the reflection.

    Parameters
    ----------
    result : SimulationResult
    beads : sequence of int, optional
        Beads 1..n; default all.
    fraction : float
        See :func:`first_peak`.
    interpolant : {"auto", "hermite", "samples"}
        Interpolant between samples (module docstring); "auto": quintic Hermite when
        the velocities were recorded, or when the peaks were streamed.

    Returns
    -------
    BeadPeaks
        ``times`` in s, ``forces`` in N, ``reflection_time`` t_R in s.

    Notes
    -----
    A run with ``simulate(observers=[StreamPeaks()])`` measured every bead's peak during the
    run (:mod:`lwa.chain.stream`, Hermite, fraction 0.5): with ``interpolant`` "auto"
    or "hermite" and ``fraction=0.5`` those numbers are returned (the measurement of
    the full record to round-off), also for beads whose history was not recorded.
    """
    _check_interpolant(interpolant)
    n = result.chain.n_beads
    beads = np.arange(1, n + 1) if beads is None else np.asarray(list(beads), int)
    streamed = getattr(result, "streamed", None)
    if streamed is not None and interpolant != "samples" and fraction == streamed.fraction:
        for j in beads:
            result._check_bead(int(j))
        bad = np.intersect1d(beads, streamed.overflowed)
        if bad.size:
            raise ValueError(
                f"beads {bad.tolist()}: the streamed peak is unknown (more candidate "
                "maxima than lwa.chain.stream.CANDIDATES); simulate without StreamPeaks"
            )
        return BeadPeaks(
            beads, streamed.times[beads - 1], streamed.forces[beads - 1], streamed.reflection_time
        )
    tr = reflection_time(result)
    times, forces = [], []
    for j in beads:
        y, dy, d2y = sensor_signal(result, int(j), interpolant)
        p = first_peak(result.t, y, fraction=fraction, t_max=tr, dy=dy, d2y=d2y)
        times.append(p.time)
        forces.append(p.value)
    return BeadPeaks(beads, np.array(times), np.array(forces), tr)


def time_of_flight_speed(
    result, j1: int, j2: int, *, fraction: float = 0.5, interpolant: str = "auto"
) -> float:
    """Pulse speed between beads j1 < j2 from their peak times (m/s).

    ``(x_j2 - x_j1) / (t_j2 - t_j1)``; see the module docstring (``interpolant`` as in
    :func:`bead_peaks`).
    """
    _check_pair(result, j1, j2)
    p = bead_peaks(result, [j1, j2], fraction=fraction, interpolant=interpolant)
    if not p.times[1] > p.times[0]:
        raise ValueError(f"peak at bead {j2} is not later than at bead {j1}; no speed")
    return time_of_flight([0.0, result.chain.distance(j1, j2)], p.times)


def _check_pair(result, j1, j2) -> None:
    n = result.chain.n_beads
    for name, j in (("j1", j1), ("j2", j2)):
        if isinstance(j, bool) or not isinstance(j, (int, np.integer)) or not 1 <= j <= n:
            raise ValueError(f"sensor {name}={j!r} is outside the chain; allowed: 1..{n}")
    if not j1 < j2:
        raise ValueError(f"sensors j1={j1}, j2={j2} are not allowed; need j1 < j2")


def temporal_fwhm(
    t: np.ndarray,
    y: np.ndarray,
    peak: Peak | None = None,
    *,
    dy: np.ndarray | None = None,
    d2y: np.ndarray | None = None,
) -> float:
    """Full width at half maximum of y(t) around its peak (s); NaN if not resolved.

    ``peak`` defaults to the global maximum (refined); the half level is half the
    peak value. The crossings are linear between samples, or of the cubic (quintic)
    Hermite interpolant given ``dy`` (and ``d2y``), the derivatives at the samples.
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    if peak is None:
        i = int(np.argmax(y))
        peak = Peak(*refine_peak(t, y, i, dy=dy, d2y=d2y), i)
    return fwhm(t, y, peak.index, peak.value, dy=dy, d2y=d2y)


def spatial_fwhm(
    profile: np.ndarray, x: np.ndarray | None = None, *, interpolation: str = "cubic"
) -> float:
    """FWHM of a spatial profile around its largest value, in units of x (default: index).

    The pulses are only ~2 beads wide, so by default the profile is
    interpolated by a cubic spline (``interpolation="cubic"``: the not-a-knot spline
    of ``lwa.measure.primitives.spline_pieces``, that of
    ``scipy.interpolate.CubicSpline``; its maximum on the two bead intervals around the
    largest value, and the half-maximum crossings nearest to it, solved on its cubic
    pieces to round-off); ``"linear"`` uses straight lines between beads. NaN if the
    profile does not fall below half the maximum on both sides.

    Examples
    --------
    >>> import numpy as np
    >>> j = np.arange(40.0)
    >>> w = spatial_fwhm(np.cosh((j - 20.0) / 1.2) ** -2)   # peak on a bead
    >>> bool(abs(w - 2 * 1.2 * np.arccosh(np.sqrt(2))) < 0.01)
    True
    """
    y = np.asarray(profile, float)
    x = np.arange(y.size, dtype=float) if x is None else np.asarray(x, float)
    i = int(np.argmax(y))
    if interpolation == "linear":
        _, ymax = refine_peak(x, y, i)
        return fwhm(x, y, i, ymax)
    if interpolation != "cubic":
        raise ValueError(f"interpolation={interpolation!r} is not allowed; use cubic or linear")
    if y.size < 2 or x.shape != y.shape:
        raise ValueError(f"profile: need two or more values matching x (got {y.size} and {x.size})")
    # The not-a-knot spline of the whole profile, evaluated on a window of knots around
    # the peak: the window's own not-a-knot ends change the spline inside it by a factor
    # (2 - sqrt 3)^m ~ 0.27^m at m knots from them, so with _SPLINE_MARGIN knots beyond
    # the half-maximum crossings the result is that of the whole profile to ~1e-13 of
    # the pulse (tests: against scipy.interpolate.CubicSpline on the whole profile).
    n = y.size
    w_lo, w_hi = max(0, i - 2 * _SPLINE_MARGIN), min(n - 1, i + 2 * _SPLINE_MARGIN)
    while True:
        xs = x[w_lo : w_hi + 1]
        c = spline_pieces(xs, y[w_lo : w_hi + 1])
        h = np.diff(xs)
        best = None  # the spline's maximum on [x[i-1], x[i+1]]: pieces i-1 and i
        for piece in (i - 1, i):
            q = piece - w_lo
            if 0 <= q < c.shape[1]:
                sm, vm = cubic_max(c[:, q : q + 1], 0.0, 0.0, 1.0)
                if best is None or vm[0] > best[0]:
                    best = (float(vm[0]), float(xs[q] + sm[0] * h[q]))
        ymax, xm = best
        half = 0.5 * ymax
        br = level_bracket(y, i, half)
        if br is None:
            return math.nan
        lo, hi = br
        need_lo, need_hi = max(0, lo - _SPLINE_MARGIN), min(n - 1, hi + _SPLINE_MARGIN)
        if need_lo >= w_lo and need_hi <= w_hi:
            break
        w_lo, w_hi = min(w_lo, need_lo), max(w_hi, need_hi)
    # the crossings nearest to the maximum: the last one on piece lo left of xm, the
    # first one on piece hi - 1 right of it
    ql, qr = lo - w_lo, hi - 1 - w_lo
    sl = cubic_root(c[:, ql : ql + 1], half, 0.0, min(1.0, (xm - xs[ql]) / h[ql]), last=True)
    sr = cubic_root(c[:, qr : qr + 1], half, max(0.0, (xm - xs[qr]) / h[qr]), 1.0)
    return float((xs[qr] + sr[0] * h[qr]) - (xs[ql] + sl[0] * h[ql]))


def spatial_fwhm_at(result, time: float, *, interpolant: str = "auto") -> float:
    """Spatial FWHM (beads) of the dynamic sensor-force profile at ``time`` (s).

    The profile at that instant (:meth:`lwa.chain.SimulationResult.sensor_forces_at`:
    interpolated in time with the recorded velocities), or at the sample nearest to it
    with ``interpolant="samples"`` or without velocities.
    """
    _check_interpolant(interpolant)
    prof = result.sensor_forces_at(float(time), interpolate=interpolant != "samples")
    return spatial_fwhm(prof, np.arange(1, result.chain.n_beads + 1, dtype=float))


def local_spacing(chain, j: int) -> float:
    """Local centre spacing d_j = (x_{j+1} - x_{j-1}) / 2 around bead j (m)."""
    x = chain.centres
    lo, hi = max(j - 1, 0), min(j + 1, chain.n_beads)
    return float((x[hi] - x[lo]) / (hi - lo))


@dataclass(frozen=True)
class PulseSummary:
    """Summary of a run (the CLI's JSON output). Units: SI (or D and model time units).

    Attributes
    ----------
    sensors : list of int
        Sensor beads (j1, j2, ...).
    speed_m_per_s : float
        Time-of-flight speed between the first and last sensor.
    peak_force_N, peak_time_s : list of float
        Peak dynamic sensor force and its time, per sensor.
    fwhm_time_s, fwhm_beads : list of float
        Temporal FWHM per sensor, and converted to beads with the speed.
    fwhm_beads_mean : float
        Mean of ``fwhm_beads``.
    spatial_fwhm_beads : float
        Spatial FWHM at the peak time of the last sensor (NaN for a record of the
        sensors only, ``simulate(record=Record(beads=...))``).
    reflection_time_s : float or None
        Reflection cut-off (None if none).
    energy_drift, n_steps, dt : float, int, float
        From the run.
    """

    sensors: list
    speed_m_per_s: float
    peak_force_N: list
    peak_time_s: list
    fwhm_time_s: list
    fwhm_beads: list
    fwhm_beads_mean: float
    spatial_fwhm_beads: float
    reflection_time_s: float | None
    energy_drift: float
    n_steps: int
    dt: float
    method: str
    units: str

    def to_dict(self) -> dict:
        """JSON-ready dictionary."""
        return asdict(self)


def summarize(
    result, sensors=None, *, fraction: float = 0.5, interpolant: str = "auto"
) -> PulseSummary:
    """Speed, peak forces and FWHM at the sensor beads (defaults: n/3 and 2n/3).

    ``interpolant``: between samples, as in :func:`bead_peaks` (module docstring).

    Examples
    --------
    >>> from lwa.chain import hertz_chain, simulate
    >>> from lwa.measure.sensors import summarize
    >>> s = summarize(simulate(hertz_chain("steel", beads=30, gravity=False), 1.0), [10, 20])
    >>> 600 < s.speed_m_per_s < 700
    True
    """
    n = result.chain.n_beads
    if sensors is None:
        sensors = [max(1, n // 3), max(2, (2 * n) // 3)]
    sensors = [int(j) for j in sensors]
    if len(sensors) < 2:
        raise ValueError(f"sensors={sensors!r} is not allowed; give at least two beads")
    for a, b in zip(sensors, sensors[1:], strict=False):
        _check_pair(result, a, b)
    p = bead_peaks(result, sensors, fraction=fraction, interpolant=interpolant)
    dtp = p.times[-1] - p.times[0]
    speed = result.chain.distance(sensors[0], sensors[-1]) / dtp if dtp > 0 else math.nan
    fw_t, fw_b = [], []
    for j, tp, fp in zip(sensors, p.times, p.forces, strict=True):
        f, df, d2f = sensor_signal(result, j, interpolant)
        i = int(np.argmin(np.abs(result.t - tp)))
        w = temporal_fwhm(result.t, f, Peak(tp, fp, i), dy=df, d2y=d2f)
        fw_t.append(w)
        fw_b.append(w * speed / local_spacing(result.chain, j))
    if getattr(result, "particles", None) is None:
        sp = spatial_fwhm_at(result, float(p.times[-1]), interpolant=interpolant)
    else:  # a record of the sensors only has no spatial profile
        sp = math.nan
    return PulseSummary(
        sensors=sensors,
        speed_m_per_s=float(speed),
        peak_force_N=[float(x) for x in p.forces],
        peak_time_s=[float(x) for x in p.times],
        fwhm_time_s=[float(x) for x in fw_t],
        fwhm_beads=[float(x) for x in fw_b],
        fwhm_beads_mean=float(np.mean(fw_b)),
        spatial_fwhm_beads=float(sp),
        reflection_time_s=None if math.isinf(p.reflection_time) else float(p.reflection_time),
        energy_drift=float(result.energy_drift),
        n_steps=int(result.n_steps),
        dt=float(result.dt),
        method=result.method,
        units=result.chain.units,
    )


def peak_table(result, beads=None, *, interpolant: str = "auto") -> dict:
    """Peak dynamic sensor force, peak time and temporal FWHM (in beads) per bead.

    The FWHM in beads is ``FWHM_t * V_local / d``, ``V_local`` the time-of-flight speed
    between the bead's neighbours ``j-1`` and ``j+1`` (one-sided only at the chain's
    ends), ``d`` the local bead spacing.

    Parameters
    ----------
    result : SimulationResult
    beads : iterable of int, optional
        Beads to tabulate (default: all). Their neighbours are measured as well, for the
        local speed.
    interpolant : {"auto", "hermite", "samples"}
        Between samples, as in :func:`bead_peaks`.

    Returns
    -------
    dict
        ``beads``, ``force`` (peak dynamic F_m, N), ``time`` (s), ``fwhm_time`` (s),
        ``fwhm_beads`` and ``speed`` (m/s), arrays over ``beads``.
    """
    n = result.chain.n_beads
    want = list(range(1, n + 1)) if beads is None else [int(b) for b in beads]
    beads = list(range(max(1, min(want) - 1), min(n, max(want) + 1) + 1))
    p = bead_peaks(result, beads, interpolant=interpolant)
    times = np.asarray(p.times, float)
    forces = np.asarray(p.forces, float)
    x = result.chain.centres
    speed = np.full(len(beads), np.nan)
    for i in range(len(beads)):
        lo, hi = max(i - 1, 0), min(i + 1, len(beads) - 1)
        if hi > lo and times[hi] > times[lo]:
            speed[i] = (x[beads[hi]] - x[beads[lo]]) / (times[hi] - times[lo])
    fw_t = np.full(len(beads), np.nan)
    fw_b = np.full(len(beads), np.nan)
    for i, j in enumerate(beads):
        if not math.isfinite(times[i]):
            continue
        f, df, d2f = sensor_signal(result, j, interpolant)
        k = int(np.argmin(np.abs(result.t - times[i])))
        try:
            fw_t[i] = temporal_fwhm(result.t, f, Peak(times[i], forces[i], k), dy=df, d2y=d2f)
        except (ValueError, IndexError):
            continue
        fw_b[i] = fw_t[i] * speed[i] / local_spacing(result.chain, j)
    keep = np.isin(beads, want)
    return {
        "beads": np.asarray(beads)[keep],
        "force": forces[keep],
        "time": times[keep],
        "fwhm_time": fw_t[keep],
        "fwhm_beads": fw_b[keep],
        "speed": speed[keep],
    }
