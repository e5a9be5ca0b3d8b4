"""Streamed measurements: the peak of every bead's sensor force, found during the run.

:func:`run_block_stream` (run by :func:`lwa.chain.simulate` with the observer
:class:`lwa.chain.StreamPeaks`) is the recording loop of
:func:`lwa.chain.kernels.run_block_columns` (the same trajectory) with an observer
(:func:`observe_sample`) updated after every recorded sample. It holds O(1) numbers per
bead (:attr:`StreamState.nbytes`, about 0.9 kB per bead), whatever the number of samples,
and gives after the run what :func:`lwa.measure.sensors.bead_peaks` measures on a full
record (``interpolant="hermite"``, ``fraction=0.5``): the peak time (s) and peak force (N)
of every bead before the reflection cut-off ``t_R``, ``t_R`` itself and the largest
dynamic sensor force (N), to round-off (a few ulp; the powers are computed differently).

The signal of bead j is its dynamic sensor force ``(F_{j-1} + F_j) / 2 - static``; the
peak is the first local maximum above ``fraction`` of the maximum, refined on the quintic
Hermite interpolant. How the stream finds it with :data:`CANDIDATES` candidates per signal,
and when a peak is unknown (NaN, ``overflowed``): docs/integrators.md.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .kernels import run_block_columns

__all__ = [
    "CANDIDATES",
    "StreamState",
    "StreamedPeaks",
    "run_block_stream",
    "observe_sample",
    "finish_stream",
    "stream_signals",
    "stream_first_peak",
]

#: Candidates kept per signal (docs/integrators.md).
CANDIDATES = 4

_K = CANDIDATES
# float state, one row per field, one column per signal (beads 0..n-1, the wall n):
# running maximum, maximum of the local maxima, largest candidate dropped for room, the
# largest sample's three samples (y, dy, d2y at i-1, i, i+1) and the candidates' (K x 9)
_F_M, _F_L, _F_OV, _F_AZ, _F_QZ = 0, 1, 2, 3, 12
_NF = _F_QZ + 9 * _K
# int state: number of candidates, largest sample, candidate samples (K), their slots
# (K), slots in use (K)
_I_QN, _I_AI, _I_QI, _I_QS, _I_FM = 0, 1, 2, 2 + _K, 2 + 2 * _K
_NI = 2 + 3 * _K
#: Samples kept per signal (ring): the newest, the one being pushed and two before it.
_RING = 4


@njit(cache=True, inline="always")
def _powers(d, k, kind):  # pragma: no cover - compiled
    """``(d^k, d^(k-1), d^(k-2))`` for ``d > 0`` (k = 3/2: one sqrt; k = 2: none)."""
    if kind == 0:
        sq = math.sqrt(d)
        return d * sq, sq, 1.0 / sq
    if kind == 1:
        return d * d, d, 1.0
    return d**k, d ** (k - 1.0), d ** (k - 2.0)


@njit(cache=True, inline="always")
def _contact(d, A, k, kind, w, da):  # pragma: no cover - compiled
    """Rate and curvature of a contact force (N/s, N/s^2) and whether it is open."""
    if d > 0.0:
        _, dk1, dk2 = _powers(d, k, kind)
        kA = k * A
        return kA * dk1 * w, kA * ((k - 1.0) * dk2 * w * w + dk1 * da), False
    return 0.0, 0.0, A > 0.0


@njit(cache=True, inline="always")
def _force(d, A, k, kind):  # pragma: no cover - compiled
    if d > 0.0:
        return A * _powers(d, k, kind)[0]
    return A * 0.0


@njit(cache=True, error_model="numpy")
def stream_signals(u, v, masses, A, fext, k, kind, W, sw, zr, slot):  # pragma: no cover
    """Sensor signals of one state into ``zr[slot, :, s]``: ``(y, dy/dt, d^2y/dt^2)`` of
    bead s + 1 (N, N/s, N/s^2; NaN curvature where one of its contacts is open), as
    :meth:`lwa.chain.SimulationResult.sensor_force_data`, and ``zr[slot, 0, n]`` the
    dynamic wall force (N). ``W`` static contact forces, ``sw`` static sensor forces.
    One pass over the chain (accelerations and contact rates carried in registers)."""
    n1 = u.size
    n = n1 - 1
    zr[slot, 0, n] = _force(max(u[n], 0.0), A[n], k, kind) - W[n]
    zr[slot, 1, n] = 0.0
    zr[slot, 2, n] = 0.0
    fm1 = 0.0  # F_{c-1}, its overlap (0 where A = 0) and the acceleration of c-1
    dm1 = 0.0
    am1 = 0.0
    fm2 = 0.0  # F_{c-2}, the rate, curvature and openness of contact c-2
    rm2 = 0.0
    cm2 = 0.0
    om2 = False
    for c in range(n1):
        lo = u[c + 1] if c < n else 0.0
        d = max(u[c] - lo, 0.0)
        f = _force(d, A[c], k, kind)
        dcol = d if A[c] != 0.0 else 0.0
        if c == 0:
            acc = (fext[0] - f) / masses[0]
        else:
            acc = ((fext[c] - f) + fm1) / masses[c]
            r1, c1, o1 = _contact(dm1, A[c - 1], k, kind, v[c - 1] - v[c], am1 - acc)
            if c >= 2:  # bead c - 1: contacts c - 2 and c - 1
                s = c - 2
                zr[slot, 0, s] = 0.5 * (fm2 + fm1) - sw[s]
                zr[slot, 1, s] = 0.5 * (rm2 + r1)
                zr[slot, 2, s] = np.nan if (om2 or o1) else 0.5 * (cm2 + c1)
            fm2 = fm1
            rm2 = r1
            cm2 = c1
            om2 = o1
        fm1 = f
        dm1 = dcol
        am1 = acc
    r1, c1, o1 = _contact(dm1, A[n], k, kind, v[n], am1)  # the wall contact
    s = n - 1
    zr[slot, 0, s] = 0.5 * (fm2 + fm1) - sw[s]
    zr[slot, 1, s] = 0.5 * (rm2 + r1)
    zr[slot, 2, s] = np.nan if (om2 or o1) else 0.5 * (cm2 + c1)


@njit(cache=True, inline="always")
def _push(fs, is_, zr, s, p, frac, floor):  # pragma: no cover - compiled
    """Push sample p (in the ring) into the state of signal s. Returns the slot of a
    candidate added for sample p - 1 (-1: none). Local maxima y with ``2 y <= floor``
    are not candidates (the wall's: below half of 1 % of the largest sensor force, they
    cannot be t_R). With :data:`CANDIDATES` already kept, the oldest (smallest) one
    makes room; the largest dropped value is kept (``_answer``: a peak that it could
    have been is unknown)."""
    r0 = p % _RING
    r1 = (p + _RING - 1) % _RING
    r2 = (p + _RING - 2) % _RING
    y = zr[r0, 0, s]
    added = -1
    if p >= 1:
        y1 = zr[r1, 0, s]
        if (p == 1 or y1 > zr[r2, 0, s]) and y1 >= y:  # sample p-1 is a local maximum
            if y1 > fs[_F_L, s]:
                fs[_F_L, s] = y1
                if y1 >= frac * fs[_F_M, s] and 2.0 * y1 > floor:
                    q = is_[_I_QN, s]
                    if q == _K:  # drop the oldest
                        fs[_F_OV, s] = max(fs[_F_OV, s], fs[_F_QZ + 3, s])
                        is_[_I_FM + is_[_I_QS, s], s] = 0
                        _shift(fs, is_, s, q, 1)
                        q -= 1
                    slot = 0
                    while is_[_I_FM + slot, s] != 0:
                        slot += 1
                    is_[_I_FM + slot, s] = 1
                    is_[_I_QS + q, s] = slot
                    is_[_I_QI + q, s] = p - 1
                    b = _F_QZ + 9 * q
                    for t in range(3):
                        fs[b + t, s] = zr[r2, t, s]
                        fs[b + 3 + t, s] = zr[r1, t, s]
                        fs[b + 6 + t, s] = zr[r0, t, s]
                    is_[_I_QN, s] = q + 1
                    added = slot
        if is_[_I_AI, s] == p - 1:  # the sample after the largest one
            for t in range(3):
                fs[_F_AZ + 6 + t, s] = zr[r0, t, s]
    if p == 0 or y > fs[_F_M, s]:
        fs[_F_M, s] = y
        is_[_I_AI, s] = p
        for t in range(3):
            fs[_F_AZ + t, s] = zr[r1, t, s]
            fs[_F_AZ + 3 + t, s] = zr[r0, t, s]
        # drop the candidates that can no longer reach fraction * max
        thr = frac * y
        q = is_[_I_QN, s]
        drop = 0
        while drop < q and fs[_F_QZ + 9 * drop + 3, s] < thr:
            is_[_I_FM + is_[_I_QS + drop, s], s] = 0
            drop += 1
        if drop > 0:
            _shift(fs, is_, s, q, drop)
            is_[_I_QN, s] = q - drop
    return added


@njit(cache=True, inline="always")
def _shift(fs, is_, s, q, drop):  # pragma: no cover - compiled
    """Remove the first ``drop`` of the ``q`` candidates of signal s (slots not freed)."""
    for r in range(q - drop):
        is_[_I_QI + r, s] = is_[_I_QI + r + drop, s]
        is_[_I_QS + r, s] = is_[_I_QS + r + drop, s]
        for t in range(9):
            fs[_F_QZ + 9 * r + t, s] = fs[_F_QZ + 9 * (r + drop) + t, s]


@njit(cache=True, inline="always")
def _answer(fs, is_, zr, s, c, nxt_ok, frac, out, oi, ow):  # pragma: no cover - compiled
    """Peak of signal s over its pushed samples 0 .. c-1 into ``out[oi, ow, :, s]``: the
    sample index (-1: overflowed) and (y, dy, d2y) at the samples i-1, i, i+1 (NaN where
    absent); the sample c is in the ring if ``nxt_ok``."""
    if fs[_F_OV, s] >= frac * fs[_F_M, s]:  # a dropped candidate could be the peak
        out[oi, ow, 0, s] = -1.0
        for t in range(9):
            out[oi, ow, 1 + t, s] = np.nan
        return
    if is_[_I_QN, s] > 0:  # the first candidate (all are >= fraction * max)
        out[oi, ow, 0, s] = is_[_I_QI, s]
        for t in range(9):
            out[oi, ow, 1 + t, s] = fs[_F_QZ + t, s]
        return
    r1 = (c + _RING - 1) % _RING
    r2 = (c + _RING - 2) % _RING
    rn = c % _RING
    y1 = zr[r1, 0, s]
    if (c == 1 or y1 > zr[r2, 0, s]) and y1 >= frac * fs[_F_M, s]:  # the last, rising
        out[oi, ow, 0, s] = c - 1
        for t in range(3):
            out[oi, ow, 1 + t, s] = zr[r2, t, s] if c >= 2 else np.nan
            out[oi, ow, 4 + t, s] = zr[r1, t, s]
    else:  # no local maximum reaches the threshold: the largest sample
        out[oi, ow, 0, s] = is_[_I_AI, s]
        for t in range(6):
            out[oi, ow, 1 + t, s] = fs[_F_AZ + t, s]
        if is_[_I_AI, s] != c - 1:
            for t in range(3):
                out[oi, ow, 7 + t, s] = fs[_F_AZ + 6 + t, s]
            return
    for t in range(3):
        out[oi, ow, 7 + t, s] = zr[rn, t, s] if nxt_ok else np.nan


@njit(cache=True, error_model="numpy")
def _window_end(i, y0, y1, y2, h):  # pragma: no cover - compiled
    """Samples ``t <= t_R`` for the wall's maximum at sample i (samples i-1, i, i+1 of
    values y0, y1, y2, spacing h): t_R is the vertex of the parabola through them,
    :func:`lwa.measure.primitives.refine_peak`'s arithmetic, so i or i + 1 (-1: i + 2)."""
    if i <= 0:
        return 1
    t0 = (i - 1) * h
    t1 = i * h
    t2 = (i + 1) * h
    denom = (t0 - t1) * (t0 - t2) * (t1 - t2)
    a = (t2 * (y1 - y0) + t1 * (y0 - y2) + t0 * (y2 - y1)) / denom
    b = (t2 * t2 * (y0 - y1) + t1 * t1 * (y2 - y0) + t0 * t0 * (y1 - y2)) / denom
    tv = t1
    if a < 0:
        v = -b / (2 * a)
        if t0 <= v <= t2:
            tv = v
    if tv < t1:
        return i
    if tv < t2:
        return i + 1
    return -1


@njit(cache=True)
def observe_sample(u, v, law, obs):  # pragma: no cover - compiled
    """Observe one recorded state of the whole chain (docs/integrators.md).

    ``law = (k, kind)``; ``obs = (masses, A, fext, W, sw, frac, fs, is_, zr, snap, meta,
    big)`` (:meth:`StreamState.observer_args`): the chain's masses (kg), stiffnesses and
    external forces (N), the static contact and sensor forces (N), the threshold fraction
    and the observer's state arrays.
    ``meta[0]`` counts the samples observed, ``meta[1 + slot]`` the samples of the window
    whose peaks ``snap[slot]`` stores (the wall's candidate of that slot); ``fs, is_``
    the signal states (beads 0..n-1, the wall n), ``zr`` the ring of the last samples;
    ``big``: the largest bead maximum so far and the time between samples (s). The wall
    is pushed at once, the beads one sample late.
    """
    k, kind = law
    masses, A, fext, W, sw, frac, fs, is_, zr, snap, meta, big = obs
    n = u.size - 1
    m = meta[0]
    slot_m = m % _RING
    stream_signals(u, v, masses, A, fext, k, kind, W, sw, zr, slot_m)
    slot = _push(fs, is_, zr, n, m, frac, 0.01 * big[0])
    win = -2
    if slot >= 0:  # the window t <= t_R if the new wall candidate (sample m-1) is t_R
        i = m - 1
        y0 = zr[(m + _RING - 2) % _RING, 0, n]
        win = _window_end(i, y0, zr[(m + _RING - 1) % _RING, 0, n], zr[slot_m, 0, n], big[1])
        meta[1 + slot] = win
    if m >= 1:
        p = m - 1  # the beads' sample pushed now
        r0 = p % _RING
        r1 = (p + _RING - 1) % _RING
        r2 = (p + _RING - 2) % _RING
        for s in range(n):
            # the common case (no local maximum, no new maximum) without a call: a call
            # with array arguments costs tens of ns (reference counts)
            y = zr[r0, 0, s]
            y1 = zr[r1, 0, s]
            if not (
                slot >= 0
                or p <= 1
                or y > fs[_F_M, s]
                or (y1 >= y and y1 > zr[r2, 0, s] and y1 > fs[_F_L, s])
                or is_[_I_AI, s] == p - 1
            ):
                continue
            if win == m - 1:  # window 0 .. m-2 (without the wall's maximum at m-1)
                _answer(fs, is_, zr, s, m - 1, True, frac, snap, slot, 0)
            _push(fs, is_, zr, s, p, frac, -np.inf)
            if fs[_F_M, s] > big[0]:
                big[0] = fs[_F_M, s]
            if win == m:  # window 0 .. m-1
                _answer(fs, is_, zr, s, m, True, frac, snap, slot, 0)
    meta[0] = m + 1


@njit(cache=True)
def finish_stream(n, frac, fs, is_, zr, meta, out):  # pragma: no cover - compiled
    """Push the beads' last sample; ``out[0, 0, :, s]``: the peaks over the whole record
    (beads s < n, the wall s = n)."""
    m = meta[0]
    for s in range(n):
        _push(fs, is_, zr, s, m - 1, frac, -np.inf)
    for s in range(n + 1):
        _answer(fs, is_, zr, s, m, False, frac, out, 0, 0)


@njit(cache=True)
def run_block_stream(
    st, ch, law, sch, h, n_samples, every, rec, i0, evs, cfg, whole, obs
):  # pragma: no cover - compiled
    """:func:`lwa.chain.kernels.run_block_columns` (same arguments first, same trajectory
    and record) with :func:`observe_sample` on the whole chain (``whole = (uo, vo)``, of
    which ``st``'s ``u, v`` may be the leading part: the local start-up) after every
    sample; ``obs`` as in :func:`observe_sample`."""
    uo, vo = whole
    for s in range(n_samples):
        run_block_columns(st, ch, law, sch, h, 1, every, rec, i0 + s, evs, cfg)
        observe_sample(uo, vo, law, obs)


@njit(cache=True)
def _stream_series(y, dy, d2y, frac):  # pragma: no cover - compiled
    fs = np.zeros((_NF, 1))
    fs[_F_M, 0] = -np.inf
    fs[_F_L, 0] = -np.inf
    fs[_F_OV, 0] = -np.inf
    is_ = np.zeros((_NI, 1), dtype=np.int64)
    is_[_I_AI, 0] = -1
    zr = np.full((_RING, 3, 1), np.nan)
    for p in range(y.size):
        r = p % _RING
        zr[r, 0, 0] = y[p]
        zr[r, 1, 0] = dy[p]
        zr[r, 2, 0] = d2y[p]
        _push(fs, is_, zr, 0, p, frac, -np.inf)
    out = np.empty((1, 1, 10, 1))
    _answer(fs, is_, zr, 0, y.size, False, frac, out, 0, 0)
    return out[0, 0, :, 0]


def stream_first_peak(t_step: float, y, dy, d2y, fraction: float = 0.5):
    """The observer of one signal on a whole series: ``(time, value, index)`` of its peak
    (:func:`lwa.measure.sensors.first_peak` of the samples ``t = i t_step``, Hermite), or
    None if a candidate dropped for room (docs/integrators.md) could have been the peak.

    Examples
    --------
    >>> t = np.arange(50) * 0.1
    >>> y = np.exp(-((t - 2.0) ** 2))
    >>> tp, yp, i = stream_first_peak(0.1, y, -2 * (t - 2.0) * y, (4 * (t - 2.0) ** 2 - 2) * y)
    >>> round(tp, 9), round(yp, 9), i
    (2.0, 1.0, 20)
    """
    y, dy, d2y = (np.ascontiguousarray(x, dtype=float) for x in (y, dy, d2y))
    out = _stream_series(y, dy, d2y, float(fraction))
    i = int(out[0])
    if i < 0:
        return None
    tp, yp = _refine(i, out, y.size, float(t_step))
    return tp, yp, i


class StreamState:
    """The observer's arrays for a chain of n beads (docs/integrators.md).

    Parameters
    ----------
    chain : Chain
    static_forces : ndarray, shape (n+1,)
        Static contact forces (N), the reference of the dynamic forces.
    dt_sample : float
        Time between samples (s).
    fraction : float
        Threshold of the first peak relative to the maximum
        (:func:`lwa.measure.sensors.first_peak`), in (0, 1].
    """

    def __init__(self, chain, static_forces, dt_sample: float, fraction: float = 0.5):
        from .methods import law_kind

        if not (0 < fraction <= 1):
            raise ValueError(f"fraction={fraction!r} is not allowed; it must lie in (0, 1]")
        n = chain.n_beads
        self.n = n
        self.fraction = float(fraction)
        W = np.ascontiguousarray(static_forces, dtype=float)
        self.W = W
        self.sw = np.array([0.5 * (W[j - 1] + W[j]) for j in range(1, n + 1)])
        self.masses = np.ascontiguousarray(chain.masses, dtype=float)
        self.A = np.ascontiguousarray(chain.stiffness, dtype=float)
        self.fext = np.ascontiguousarray(chain.external_forces, dtype=float)
        self.k = float(chain.exponent)
        self.kind = law_kind(self.k)
        self.fs = np.zeros((_NF, n + 1))
        self.fs[_F_M] = -np.inf
        self.fs[_F_L] = -np.inf
        self.fs[_F_OV] = -np.inf
        self.is_ = np.zeros((_NI, n + 1), dtype=np.int64)
        self.is_[_I_AI] = -1
        self.zr = np.full((_RING, 3, n + 1), np.nan)
        self.snap = np.zeros((_K, 1, 10, n))
        self.meta = np.zeros(1 + _K, dtype=np.int64)
        self.big = np.array([-np.inf, float(dt_sample)])  # largest bead maximum, spacing

    @property
    def nbytes(self) -> int:
        """Memory of the observer's arrays (bytes)."""
        return sum(x.nbytes for x in (self.fs, self.is_, self.zr, self.snap, self.sw))

    def observer_args(self) -> tuple:
        """The argument ``obs`` of :func:`observe_sample` and :func:`run_block_stream`."""
        return (
            self.masses,
            self.A,
            self.fext,
            self.W,
            self.sw,
            self.fraction,
            self.fs,
            self.is_,
            self.zr,
            self.snap,
            self.meta,
            self.big,
        )

    def observe(self, u, v) -> None:
        """Observe one state of the whole chain (the initial one)."""
        observe_sample(u, v, (self.k, self.kind), self.observer_args())

    def finish(self, dt_sample: float, wall: bool, n_samples: int) -> StreamedPeaks:
        """The measurements after the last sample (``dt_sample``: time between samples, s;
        ``wall``: the chain has one; ``n_samples``: the samples of the record, which the
        observer must have seen)."""
        if int(self.meta[0]) != n_samples:
            raise RuntimeError(
                f"the observer saw {int(self.meta[0])} samples, the record has {n_samples}"
            )
        n = self.n
        out = np.empty((1, 1, 10, n + 1))
        finish_stream(n, self.fraction, self.fs, self.is_, self.zr, self.meta, out)
        ns = int(self.meta[0])
        largest = float(np.max(self.fs[_F_M, :n]))
        t_r = math.inf
        peaks = out[0, 0, :, :n]
        w_out = out[0, 0, :, n]
        if wall and self.fs[_F_M, n] > 0.01 * largest:
            i_w = int(w_out[0])
            if i_w < 0:
                raise ValueError(
                    f"StreamPeaks: the wall force had more than {CANDIDATES} candidate "
                    "maxima at once; measure the reflection time on a full record "
                    "(without StreamPeaks)"
                )
            t_r = _refine(i_w, w_out, ns, dt_sample, derivatives=False)[0]
            t = np.arange(ns) * dt_sample
            n_r = int(np.searchsorted(t, t_r, side="right"))
            if n_r < ns:  # the window ends before the record: the beads' stored peaks
                qn = int(self.is_[_I_QN, n])
                q = np.flatnonzero(self.is_[_I_QI : _I_QI + qn, n] == i_w)
                if q.size == 0 or n_r not in (i_w, i_w + 1):
                    raise ValueError(
                        f"StreamPeaks: no stored peaks for the reflection at sample {i_w} "
                        "(the wall force has no local maximum reaching half its maximum); "
                        "simulate without StreamPeaks"
                    )
                slot = int(self.is_[_I_QS + int(q[0]), n])
                if int(self.meta[1 + slot]) != n_r:
                    raise RuntimeError(
                        f"StreamPeaks: window of {int(self.meta[1 + slot])} samples stored, "
                        f"t_R = {t_r!r} s ends it after {n_r}"
                    )
                peaks = self.snap[slot, 0]
        times = np.full(n, np.nan)
        forces = np.full(n, np.nan)
        index = np.asarray(peaks[0], dtype=np.int64)
        for s in range(n):
            if index[s] >= 0:
                times[s], forces[s] = _refine(int(index[s]), peaks[:, s], ns, dt_sample)
        overflow = np.flatnonzero(index < 0) + 1
        return StreamedPeaks(
            beads=np.arange(1, n + 1),
            times=times,
            forces=forces,
            index=index,
            reflection_time=float(t_r),
            largest_sensor_force=largest,
            overflowed=overflow,
            fraction=self.fraction,
        )


def _refine(i: int, row: np.ndarray, ns: int, dt_sample: float, derivatives: bool = True):
    """Refined peak ``(time, value)`` of a stored peak (sample i and its neighbours), by
    :func:`lwa.measure.primitives.refine_peak` on those samples of the record."""
    from ..measure.primitives import refine_peak

    lo = max(i - 1, 0)
    hi = min(i + 1, ns - 1)
    idx = np.arange(lo, hi + 1)
    sel = idx - i + 1  # rows 0, 1, 2 of the stored samples i-1, i, i+1
    z = row[1:].reshape(3, 3)[sel]
    t = idx * dt_sample
    if derivatives:
        return refine_peak(t, z[:, 0], i - lo, dy=z[:, 1], d2y=z[:, 2])
    return refine_peak(t, z[:, 0], i - lo)


class StreamedPeaks:
    """Peaks of every bead measured during the run (``simulate(observers=[StreamPeaks()])``).

    The numbers :func:`lwa.measure.sensors.bead_peaks` gives on a full record with
    ``interpolant="hermite"`` and ``fraction=0.5`` (see :mod:`lwa.chain.stream`).

    Attributes
    ----------
    beads : ndarray of int, shape (n,)
        Beads 1..n.
    times : ndarray, shape (n,)
        Peak time of each bead's dynamic sensor force, ``t <= t_R`` (s, from the start of
        the run); NaN for a bead listed in ``overflowed``.
    forces : ndarray, shape (n,)
        Peak dynamic sensor force (N, positive in compression); NaN as ``times``.
    index : ndarray of int, shape (n,)
        Sample of each peak (the local maximum the refinement starts from; -1: none).
    reflection_time : float
        Reflection cut-off t_R (s), inf without a wall or before the pulse reached it.
    largest_sensor_force : float
        Largest dynamic sensor force of any bead over the record (N).
    overflowed : ndarray of int
        Beads whose peak is unknown: a candidate dropped for room (more than
        :data:`CANDIDATES` at once) could have been it.
    fraction : float
        Threshold of the first peak relative to the maximum.
    """

    def __init__(self, beads, times, forces, index, reflection_time, largest_sensor_force,
                 overflowed, fraction):  # fmt: skip
        self.beads = beads
        self.times = times
        self.forces = forces
        self.index = index
        self.reflection_time = reflection_time
        self.largest_sensor_force = largest_sensor_force
        self.overflowed = overflowed
        self.fraction = fraction

    def __repr__(self) -> str:
        return (
            f"StreamedPeaks(beads=1..{self.beads.size}, reflection_time="
            f"{self.reflection_time:.6g} s, largest_sensor_force="
            f"{self.largest_sensor_force:.6g} N, overflowed={self.overflowed.tolist()})"
        )
