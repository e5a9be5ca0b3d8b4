"""The front of a piston-driven shock at one contact: oscillations, overshoot, width,
and the damping at which the oscillations stop (a bisection).

Definitions (all at one contact ``c``, well inside the chain, from a run of
:class:`lwa.chain.Piston`):

* ``x(t) = delta_c(t) / delta_c^f``: the overlap over its value behind a steady shock,
  ``delta_c^f = (F_f / A_c)^(1/k)`` with the front force ``F_f`` of
  :func:`lwa.chain.piston.front_state` (Rankine-Hugoniot; ``r_f`` of
  :func:`lwa.exact.shock.shock_state` for unit stiffness);
* the arrival ``t_a``: the first sample with ``x >= 1/2`` (linear between samples);
* the **width** (contacts): ``c_b (t_90 - t_10)``, the 10-90 % rise of ``x`` in time
  (first crossings, linear between samples) times the front speed ``c_b`` in contacts
  per unit time, i.e. the rise measured in contacts of the steady front;
* the **overshoot**: ``max x - 1`` over the samples after ``t_a`` (negative when the
  front approaches from below: then ``1 - max x``, the gap left at the end of the run);
* the **oscillations**: the number of sign changes of ``x - 1`` over the samples after
  ``t_a`` at which ``|x - 1| > threshold`` (samples closer to 1 are skipped), i.e. the
  number of half-oscillations about the state behind the shock larger than the
  threshold; 0 for a monotone front. The front arrives from below, so 1 or more iff the
  overshoot exceeds the threshold or an excursion below follows one above;
* the **settling width** (contacts): ``c_b (t_s - t_10)``, from the 10 % crossing to the
  last sample at which ``|x - 1| > threshold`` (the rise and the oscillations behind it);
* the **far state** ``x_end - 1``: its value at the end of the record.

The threshold must exceed what does not relax within the record: after the start of
the piston a long-wave remnant relaxes slowly behind the front (about 2e-5 of
``delta^f`` at k = 3/2 and 1e-4 at k = 2, 40-80 contacts behind the front, with the
dashpot law near the transition), so the default is 1e-3.

:func:`tail_exponents` fits the exponents ``lambda`` of ``x - 1 ~ exp(-lambda s)`` behind the
front (``s`` in contacts behind the arrival) by a matrix pencil, to hold them against the
lattice roots of :func:`lwa.exact.shock.front_exponents`.

:func:`bisect_transition` finds the damping at which the count drops to zero: the
bracket ``[lo, hi]`` (oscillating at lo, none at hi) is halved until
``hi - lo <= resolution`` (absolute, in the unit of the damping parameter).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..chain.piston import front_state

__all__ = [
    "FrontMeasure",
    "measure_front",
    "measure_series",
    "count_oscillations",
    "bisect_transition",
    "tail_exponents",
]

#: Default threshold of the oscillation count (relative to delta^f).
DEFAULT_THRESHOLD = 1e-3


@dataclass(frozen=True)
class FrontMeasure:
    """The front of a piston-driven shock at one contact (module docstring).

    Attributes
    ----------
    contact : int
        Contact index c (between beads c and c + 1; lwa.chain.lattice conventions).
    oscillations : int
        Half-oscillations of ``x - 1`` larger than ``threshold``.
    overshoot : float
        ``max x - 1`` after the arrival (relative to ``delta^f``).
    width : float
        10-90 % rise, in contacts.
    settling : float
        From the 10 % crossing to the last excursion beyond ``threshold``, in contacts.
    far_state : float
        ``x - 1`` at the end of the record.
    arrival : float
        ``t_a`` (the record's time unit).
    threshold : float
        The threshold of ``oscillations``.
    """

    contact: int
    oscillations: int
    overshoot: float
    width: float
    settling: float
    far_state: float
    arrival: float
    threshold: float


def _first_crossing(t, x, level):
    i = int(np.argmax(x >= level))
    if x[i] < level:
        return math.nan
    if i == 0:
        return float(t[0])
    f = (level - x[i - 1]) / (x[i] - x[i - 1])
    return float(t[i - 1] + f * (t[i] - t[i - 1]))


def count_oscillations(y, threshold: float) -> int:
    """Sign changes of ``y`` over its samples with ``|y| > threshold``.

    Examples
    --------
    >>> count_oscillations(np.array([-0.5, -0.1, 0.02, -0.0005, 0.003, -0.002]), 1e-3)
    2
    """
    y = np.asarray(y, dtype=float)
    s = np.sign(y[np.abs(y) > threshold])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def _check_threshold(threshold) -> float:
    if isinstance(threshold, bool) or not (
        isinstance(threshold, (int, float)) and math.isfinite(threshold) and 0 < threshold < 1
    ):
        raise ValueError(
            f"threshold={threshold!r} is not allowed; give a fraction of the overlap behind "
            "the shock, 0 < threshold < 1"
        )
    return float(threshold)


def measure_front(result, contact: int, threshold: float = DEFAULT_THRESHOLD) -> FrontMeasure:
    """Measure the shock front at ``contact`` of a piston-driven run (module docstring).

    Parameters
    ----------
    result : SimulationResult
        From :class:`lwa.chain.Piston` (``kick == "piston"``).
    contact : int
        Contact c, 1 <= c <= n - 1 (between beads c and c + 1).
    threshold : float
        Threshold of the oscillation count, relative to ``delta^f``, in (0, 1).

    Returns
    -------
    FrontMeasure
    """
    if getattr(result, "kick", None) != "piston":
        raise ValueError(
            f"result.kick={getattr(result, 'kick', None)!r} is not allowed; measure_front needs "
            "a piston-driven run (lwa.chain.simulate with lwa.chain.Piston)"
        )
    th = _check_threshold(threshold)
    ch = result.chain
    n = ch.n_beads
    if isinstance(contact, bool) or not isinstance(contact, (int, np.integer)):
        raise ValueError(f"contact={contact!r} is not allowed; give an integer in 1..{n - 1}")
    if not 1 <= contact <= n - 1:
        raise ValueError(f"contact={contact!r} is not allowed; give an integer in 1..{n - 1}")
    c = int(contact)
    F, speed = front_state(ch, result.velocity)
    d_f = (F / ch.stiffness[c]) ** (1.0 / ch.exponent)
    x = (result.u[:, result._col(c)] - result.u[:, result._col(c + 1)]) / d_f
    t = result.t
    where = f"contact {c}"
    m = _series(t, x, th, (
        f"the front has not reached {where} by the end of the run (t = {t[-1]:.6g}); give a "
        "longer t_end or a contact nearer the piston",
        f"the front at {where} has not settled within threshold={th!r} by the end of the "
        "run (x - 1 = {dev}); give a longer t_end or a larger threshold",
    ))  # fmt: skip
    return FrontMeasure(
        contact=c,
        oscillations=m["oscillations"],
        overshoot=m["overshoot"],
        width=float(speed * m["rise"]),
        settling=float(speed * m["settle"]),
        far_state=m["far_state"],
        arrival=m["arrival"],
        threshold=th,
    )


def _series(t, x, th, errors):
    """The measures of the module docstring on a sampled ``x(t)`` (durations in t).

    ``errors``: the caller's messages for "x never reaches 1/2" and "x - 1 is not
    within ``th`` at the end" (in the second, ``{dev}`` is replaced by the last x - 1).
    """
    ta = _first_crossing(t, x, 0.5)
    if math.isnan(ta):
        raise ValueError(errors[0])
    after = t >= ta
    y = x[after] - 1.0
    t10 = _first_crossing(t, x, 0.1)
    rise = _first_crossing(t, x, 0.9) - t10
    out = np.nonzero(np.abs(y) > th)[0]
    t_s = t[after][out[-1]] if out.size else ta
    if out.size and out[-1] == y.size - 1:
        raise ValueError(errors[1].replace("{dev}", f"{y[-1]:.3g}"))
    return {
        "oscillations": count_oscillations(y, th),
        "overshoot": float(np.max(y)),
        "rise": rise,
        "settle": t_s - t10,
        "far_state": float(y[-1]),
        "arrival": ta,
    }


def measure_series(s, x, threshold: float = DEFAULT_THRESHOLD, *,
                   what: str = "the profile") -> FrontMeasure:  # fmt: skip
    """Measure a front given as a sampled profile ``x(s)`` (module docstring).

    The same definitions as :func:`measure_front`, for a front known as a function of
    ``s``, the front's travel past the point in contacts (``s = c_b t`` up to a
    constant: a steady profile ``x(xi)`` read at ``s = -xi``), e.g. the long-wave
    front of :func:`lwa.exact.shock_profile.front_profile`.

    Parameters
    ----------
    s : array_like
        Increasing, in contacts.
    x : array_like
        The overlap over its value behind the front, at ``s``.
    threshold : float
        Threshold of the oscillation count, in (0, 1).
    what : str
        The series as the error messages name it (e.g. "the long-wave front at g=0.2").

    Returns
    -------
    FrontMeasure
        ``contact`` 0 (no contact), widths in contacts, ``arrival`` the ``s`` of x = 1/2.

    Examples
    --------
    >>> s = np.linspace(0, 40, 4001)
    >>> m = measure_series(s, 1 - np.exp(-s) * np.cos(2 * s))
    >>> m.oscillations  # below, then 4 excursions beyond 1e-3 (at s = pi/2, pi, ...)
    4
    """
    th = _check_threshold(threshold)
    s = np.asarray(s, dtype=float)
    x = np.asarray(x, dtype=float)
    if s.ndim != 1 or s.shape != x.shape or s.size < 2 or np.any(np.diff(s) <= 0):
        raise ValueError(
            f"s, x of shapes {s.shape}, {x.shape} are not allowed; give two 1-d arrays of "
            "the same length, s increasing"
        )
    m = _series(s, x, th, (
        f"x never reaches 1/2 in {what} (s up to {s[-1]:.6g}): the front has not arrived "
        "within it; give a series that contains the front",
        f"x - 1 = {{dev}} at the end of {what} (s = {s[-1]:.6g}) is not within "
        f"threshold={th!r}; give a longer series or a larger threshold",
    ))  # fmt: skip
    return FrontMeasure(
        contact=0,
        oscillations=m["oscillations"],
        overshoot=m["overshoot"],
        width=float(m["rise"]),
        settling=float(m["settle"]),
        far_state=m["far_state"],
        arrival=m["arrival"],
        threshold=th,
    )


def bisect_transition(oscillates, lo: float, hi: float, resolution: float):
    """Bisect the damping at which a front stops oscillating.

    Parameters
    ----------
    oscillates : callable
        ``oscillates(p) -> bool``: whether the front at damping ``p`` oscillates (e.g.
        ``measure_front(...).oscillations > 0``).
    lo, hi : float
        A bracket: ``oscillates(lo)`` true, ``oscillates(hi)`` false (checked).
    resolution : float
        Stop when ``hi - lo <= resolution`` (> 0).

    Returns
    -------
    tuple of float
        ``(lo, hi)``, the final bracket; the transition is reported as its midpoint
        with the half-width as its resolution.
    """
    lo, hi = float(lo), float(hi)
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise ValueError(f"lo={lo!r}, hi={hi!r} is not a bracket; give finite lo < hi")
    if not (isinstance(resolution, (int, float)) and math.isfinite(resolution) and resolution > 0):
        raise ValueError(f"resolution={resolution!r} is not allowed; give a number > 0")
    if not oscillates(lo):
        raise ValueError(f"lo={lo!r} is not a bracket: the front does not oscillate there")
    if oscillates(hi):
        raise ValueError(f"hi={hi!r} is not a bracket: the front still oscillates there")
    while hi - lo > resolution:
        mid = 0.5 * (lo + hi)
        if oscillates(mid):
            lo = mid
        else:
            hi = mid
    return lo, hi


def tail_exponents(result, contact: int, window=(3.0, 11.0), order: int = 4, *,
                   late=(15.0, 80.0), stride: int = 4):  # fmt: skip
    """Exponents of the approach to the state behind the front, by a matrix pencil.

    ``x - 1`` at ``contact`` against ``s = c_b (t - t_a)`` (contacts behind the arrival)
    is detrended by a cubic in s fitted over ``late`` (where the fast modes have decayed
    below round-off and the slowly relaxing remnant of the piston's start is left), then
    every ``stride``-th sample in ``window`` is fitted by ``order`` exponentials
    (matrix pencil: the SVD of the Hankel matrix, the ``order`` leading right singular
    vectors). Returns the ``lambda`` (per contact; ``x - 1 ~ exp(-lambda s)``) with
    ``Im >= 0``, sorted by real part; a complex pair is listed once. The fit needs the
    record to cover ``late`` and the modes to stand above the detrending's error: a
    measurement to compare with, not a replacement for the roots.
    """
    from ..chain.piston import front_state

    ch = result.chain
    F, speed = front_state(ch, result.velocity)
    c = int(contact)
    d_f = (F / ch.stiffness[c]) ** (1.0 / ch.exponent)
    x = (result.u[:, result._col(c)] - result.u[:, result._col(c + 1)]) / d_f
    ta = _first_crossing(result.t, x, 0.5)
    s = speed * (result.t - ta)
    lt = (s >= late[0]) & (s <= late[1])
    if s[-1] < late[1] or np.count_nonzero(lt) < 8:
        raise ValueError(
            f"late={late!r} is not covered: the record ends {s[-1]:.3g} contacts behind the "
            f"front at contact {c}"
        )
    y = x - 1.0 - np.polyval(np.polyfit(s[lt], x[lt] - 1.0, 3), s)
    idx = np.nonzero((s >= window[0]) & (s <= window[1]))[0][::stride]
    seg = y[idx]
    h = s[idx[1]] - s[idx[0]]
    L = seg.size // 2
    Y = np.array([seg[i : i + L + 1] for i in range(seg.size - L)])
    _, _, Vh = np.linalg.svd(Y, full_matrices=False)
    V = Vh[:order].conj().T
    z = np.linalg.eigvals(np.linalg.pinv(V[:-1]) @ V[1:]).astype(complex)
    lam = -np.log(z) / h
    out = []
    for w in sorted(lam, key=lambda w: (w.real, abs(w.imag))):
        w = complex(w.real, abs(w.imag))
        if all(abs(w - v) > 1e-9 * max(1.0, abs(w)) for v in out):
            out.append(w)
    return out
