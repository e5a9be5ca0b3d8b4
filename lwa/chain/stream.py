"""Streamed measurements: the peak of every bead's sensor force, found during the run.

:func:`lwa.chain.simulate` with ``stream_peaks=True`` runs :func:`run_block_stream`, the
recording loop of :func:`lwa.chain.kernels.run_block_columns` (the same calls of
:func:`lwa.chain.kernels.advance`, so the same trajectory) with an observer updated after
every recorded sample. The observer holds O(1) numbers per bead, whatever the number of
samples, and gives, after the run, what :func:`lwa.measure.sensors.bead_peaks` measures on
a full record (``interpolant="hermite"``, ``fraction=0.5``): the peak time and peak
force of every bead before the reflection cut-off ``t_R``, ``t_R`` itself and the
largest dynamic sensor force (:func:`lwa.measure.sensors.largest_sensor_force`).

Definitions (those of :mod:`lwa.measure.sensors`)
-------------------------------------------------
The signal of bead j is its dynamic sensor force ``y = (F_{j-1} + F_j) / 2 - static``
with its rate and curvature (:meth:`lwa.chain.SimulationResult.sensor_force_data`), the
wall's the dynamic wall force. The peak of a signal over the samples ``0 .. n-1`` is the
first local maximum ``y_i >= fraction * max(y_0 .. y_{n-1})`` (sample ``n-1`` counts
when ``y_{n-1} > y_{n-2}``), refined on the quintic Hermite interpolant of the samples
``i-1, i, i+1`` of the whole record (:func:`lwa.measure.primitives.refine_peak`).

How the stream finds it
-----------------------
The first qualifying local maximum exceeds every earlier local maximum (those are below
the threshold), so only *records* (local maxima above all earlier ones) are candidates,
and a record below ``fraction`` times the running maximum can never qualify again (the
maximum only grows). Each signal keeps the candidates that can (at most
:data:`CANDIDATES`, increasing values between ``fraction * max`` and ``max``) with the
value, rate and curvature of their three samples, its running maximum, the maximum of its
local maxima and its last two samples: the first candidate is the peak of the record so
far. The window ``t <= t_R`` ends at the wall's first peak, known only at the end: the
wall's candidates are kept the same way, and whenever one is added (a wall local maximum
at sample i, seen at sample i + 1) the peaks of all beads for the windows ``0 .. i-1``
and ``0 .. i`` (``t_R`` is the vertex of the parabola through the wall's samples i-1, i,
i+1, so the window ends at one of them) are stored with it; a dropped wall candidate
frees its two stores. Bead states are therefore updated one sample late (the window
``0 .. i-1`` is needed when sample i + 1 arrives).

Memory: about ``(8 + 10 CANDIDATES + 20 CANDIDATES) x 8`` bytes per bead (states and the
two stores of every wall candidate): about 1 kB per bead, independent of the number of
samples. A signal with more than :data:`CANDIDATES` live candidates (a force that rises
in more than that many records within a factor 2, e.g. a train of growing pulses) is
flagged and its peak is NaN (a full record measures it).

Agreement with the measurement of a full record: the same samples, candidates and
interpolant; the signals are computed here with the arithmetic of
:meth:`lwa.chain.SimulationResult.sensor_force_data` but with the C library's ``pow``
where numpy uses its own vectorised one (they differ by one unit in the last place in a
few per cent of the values), so peak forces and times agree to round-off (tests:
``tests/test_chain_stream.py``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .kernels import advance

__all__ = [
    "CANDIDATES",
    "StreamState",
    "StreamedPeaks",
    "run_block_stream",
    "observe_sample",
    "stream_signals",
    "stream_first_peak",
    "finish_stream",
]

#: Candidates kept per signal (see the module docstring).
CANDIDATES = 4

_K = CANDIDATES
# float state per signal: M, L, last two samples (y, dy, d2y) x 2, argmax data (9),
# candidates (K x 9)
_F_M, _F_L, _F_P, _F_AZ, _F_QZ = 0, 1, 2, 8, 17
_NF = _F_QZ + 9 * _K
# int state per signal: queue length, argmax sample, overflow flag, candidate samples
# (K), candidate slots (K), slot in use (K)
_I_QN, _I_AI, _I_OV, _I_QI, _I_QS, _I_FM = 0, 1, 2, 3, 3 + _K, 3 + 2 * _K
_NI = 3 + 3 * _K


@njit(cache=True, inline="always")
def _pw(d, e):  # pragma: no cover - compiled
    """``d ** e`` with numpy's shortcuts for array ** scalar (1, -1, 0, 0.5, 2)."""
    if e == 1.0:
        return d
    if e == 2.0:
        return d * d
    if e == 0.5:
        return math.sqrt(d)
    if e == 0.0:
        return 1.0
    if e == -1.0:
        return 1.0 / d
    return d**e


@njit(cache=True)
def stream_signals(u, v, masses, A, fext, k, W, sw, F, dc, acc, z):  # pragma: no cover
    """Sensor signals of one state: ``z[j-1] = (y, dy/dt, d^2y/dt^2)`` of bead j (N, N/s,
    N/s^2; NaN curvature where one of its contacts is open) and ``z[n]`` the dynamic wall
    force with its derivatives. ``W`` static contact forces, ``sw`` static sensor forces;
    ``F, dc, acc`` scratch of n + 1 (contact forces, overlaps, accelerations)."""
    n1 = u.size
    n = n1 - 1
    for c in range(n1):
        lo = u[c + 1] if c < n else 0.0
        d = max(u[c] - lo, 0.0)
        F[c] = A[c] * _pw(d, k)
        dc[c] = d if A[c] != 0.0 else 0.0
    acc[0] = (fext[0] - F[0]) / masses[0]
    for p in range(1, n1):
        acc[p] = ((fext[p] - F[p]) + F[p - 1]) / masses[p]
    # contact rates and curvatures, then the beads' means (contacts j-1 and j)
    rp = 0.0
    cp = 0.0
    op = False
    for c in range(n1):
        d = dc[c]
        kA = k * A[c]
        w = v[c] - (v[c + 1] if c < n else 0.0)
        if d > 0.0:
            dk1 = _pw(d, k - 1.0)
            r = kA * dk1 * w
            da = acc[c] - (acc[c + 1] if c < n else 0.0)
            cu = kA * ((k - 1.0) * _pw(d, k - 2.0) * w * w + dk1 * da)
        else:
            r = 0.0
            cu = 0.0
        op_c = A[c] > 0.0 and not (d > 0.0)
        if c > 0:
            j = c  # bead j = c: contacts c-1 and c
            z[j - 1, 0] = 0.5 * (F[c - 1] + F[c]) - sw[j - 1]
            z[j - 1, 1] = 0.5 * (rp + r)
            z[j - 1, 2] = np.nan if (op or op_c) else 0.5 * (cp + cu)
        rp = r
        cp = cu
        op = op_c
    z[n, 0] = F[n] - W[n]
    z[n, 1] = rp
    z[n, 2] = cp


@njit(cache=True, inline="always")
def _push(fs, is_, s, y, dy, d2y, m, frac):  # pragma: no cover - compiled
    """Push sample m (y, dy, d2y) into the state of signal s. Returns the slot of a
    candidate added for sample m - 1 (-1: none)."""
    added = -1
    if m >= 1:
        y1 = fs[s, _F_P + 3]
        if (m == 1 or y1 > fs[s, _F_P]) and y1 >= y:  # sample m-1 is a local maximum
            if y1 > fs[s, _F_L]:
                fs[s, _F_L] = y1
                if y1 >= frac * fs[s, _F_M]:
                    q = is_[s, _I_QN]
                    if q == _K:
                        is_[s, _I_OV] = 1
                    else:
                        slot = 0
                        while is_[s, _I_FM + slot] != 0:
                            slot += 1
                        is_[s, _I_FM + slot] = 1
                        is_[s, _I_QS + q] = slot
                        is_[s, _I_QI + q] = m - 1
                        b = _F_QZ + 9 * q
                        for t in range(6):
                            fs[s, b + t] = fs[s, _F_P + t]
                        fs[s, b + 6] = y
                        fs[s, b + 7] = dy
                        fs[s, b + 8] = d2y
                        is_[s, _I_QN] = q + 1
                        added = slot
        if is_[s, _I_AI] == m - 1:  # the sample after the largest one
            fs[s, _F_AZ + 6] = y
            fs[s, _F_AZ + 7] = dy
            fs[s, _F_AZ + 8] = d2y
    if m == 0 or y > fs[s, _F_M]:
        fs[s, _F_M] = y
        is_[s, _I_AI] = m
        for t in range(3):
            fs[s, _F_AZ + t] = fs[s, _F_P + 3 + t]
        fs[s, _F_AZ + 3] = y
        fs[s, _F_AZ + 4] = dy
        fs[s, _F_AZ + 5] = d2y
        # drop the candidates that can no longer reach fraction * max
        thr = frac * y
        q = is_[s, _I_QN]
        drop = 0
        while drop < q and fs[s, _F_QZ + 9 * drop + 3] < thr:
            is_[s, _I_FM + is_[s, _I_QS + drop]] = 0
            drop += 1
        if drop > 0:
            for r in range(q - drop):
                is_[s, _I_QI + r] = is_[s, _I_QI + r + drop]
                is_[s, _I_QS + r] = is_[s, _I_QS + r + drop]
                for t in range(9):
                    fs[s, _F_QZ + 9 * r + t] = fs[s, _F_QZ + 9 * (r + drop) + t]
            is_[s, _I_QN] = q - drop
    for t in range(3):
        fs[s, _F_P + t] = fs[s, _F_P + 3 + t]
    fs[s, _F_P + 3] = y
    fs[s, _F_P + 4] = dy
    fs[s, _F_P + 5] = d2y
    return added


@njit(cache=True, inline="always")
def _answer(fs, is_, s, m, nxt, nxt_ok, frac, out):  # pragma: no cover - compiled
    """Peak of signal s over its pushed samples 0 .. m-1 into ``out`` (10,): the sample
    index (-1: overflowed) and (y, dy, d2y) at the samples i-1, i, i+1 (NaN if absent);
    ``nxt`` the sample m (``nxt_ok``: it exists)."""
    if is_[s, _I_OV] != 0:
        out[0] = -1.0
        for t in range(9):
            out[1 + t] = np.nan
        return
    thr = frac * fs[s, _F_M]
    if is_[s, _I_QN] > 0:  # the first candidate (all are >= thr)
        out[0] = is_[s, _I_QI]
        for t in range(9):
            out[1 + t] = fs[s, _F_QZ + t]
        return
    y1 = fs[s, _F_P + 3]
    if (m == 1 or y1 > fs[s, _F_P]) and y1 >= thr:  # the last sample, still rising
        out[0] = m - 1
        for t in range(6):
            out[1 + t] = fs[s, _F_P + t]
    else:  # no local maximum reaches the threshold: the largest sample
        out[0] = is_[s, _I_AI]
        for t in range(6):
            out[1 + t] = fs[s, _F_AZ + t]
        if is_[s, _I_AI] != m - 1:
            for t in range(3):
                out[7 + t] = fs[s, _F_AZ + 6 + t]
            return
    for t in range(3):
        out[7 + t] = nxt[t] if nxt_ok else np.nan


@njit(cache=True)
def observe_sample(
    u, v, masses, A, fext, k, W, sw, frac, fs, is_, buf, snap, meta, scr, z
):  # pragma: no cover - compiled
    """Observe one recorded state (see the module docstring). ``meta[0]`` counts the samples
    observed; ``fs, is_`` the signal states (beads 0..n-1, wall n), ``buf`` the beads'
    last sample (pushed one sample late), ``snap`` the beads' peaks stored with the wall's
    candidates, ``scr`` (3, n+1) and ``z`` (n+1, 3) scratch."""
    n = u.size - 1
    m = meta[0]
    stream_signals(u, v, masses, A, fext, k, W, sw, scr[0], scr[1], scr[2], z)
    slot = _push(fs, is_, n, z[n, 0], z[n, 1], z[n, 2], m, frac)
    if m >= 1:
        if slot >= 0:  # window 0 .. m-2 (the wall's maximum at m-1 not included)
            for s in range(n):
                _answer(fs, is_, s, m - 1, buf[s], True, frac, snap[slot, 0, s])
        for s in range(n):
            _push(fs, is_, s, buf[s, 0], buf[s, 1], buf[s, 2], m - 1, frac)
        if slot >= 0:  # window 0 .. m-1
            for s in range(n):
                _answer(fs, is_, s, m, z[s], True, frac, snap[slot, 1, s])
    for s in range(n):
        for t in range(3):
            buf[s, t] = z[s, t]
    meta[0] = m + 1


@njit(cache=True)
def finish_stream(n, frac, fs, is_, buf, meta, out):  # pragma: no cover - compiled
    """Push the beads' last sample; ``out`` (n+1, 10): the peaks over the whole record."""
    m = meta[0]
    for s in range(n):
        _push(fs, is_, s, buf[s, 0], buf[s, 1], buf[s, 2], m - 1, frac)
    dummy = np.empty(3)
    for s in range(n + 1):
        _answer(fs, is_, s, m, dummy, False, frac, out[s])


@njit(cache=True)
def run_block_stream(
    u,
    v,
    a,
    m,
    A,
    inv_m,
    fext,
    k,
    kind,
    dt,
    kicks,
    drifts,
    n_samples,
    every,
    cols,
    out_u,
    out_v,
    out_E,
    i0,
    sgn,
    pending,
    plist,
    state,
    refine,
    wmin,
    look,
    tail,
    margin,
    uo,
    vo,
    masses,
    Ao,
    fexto,
    ko,
    W,
    sw,
    frac,
    fs,
    is_,
    buf,
    snap,
    meta,
    scr,
    z,
):  # pragma: no cover - compiled
    """:func:`lwa.chain.kernels.run_block_columns` (same arguments first, same trajectory
    and record) with :func:`observe_sample` on the whole chain (``uo, vo`` of which
    ``u, v`` may be the leading part, the local start-up) after every sample."""
    n1 = u.size
    rec_v = out_v.shape[0] > 0
    for s in range(n_samples):
        e = advance(
            u,
            v,
            a,
            m,
            A,
            inv_m,
            fext,
            k,
            kind,
            dt,
            kicks,
            drifts,
            every,
            sgn,
            pending,
            plist,
            state,
            refine,
            wmin,
            look,
            tail,
            margin,
        )
        r = i0 + s
        for q in range(cols.size):
            p = cols[q]
            if p < n1:
                out_u[r, q] = u[p]
                if rec_v:
                    out_v[r, q] = v[p]
        out_E[r] = e
        observe_sample(uo, vo, masses, Ao, fexto, ko, W, sw, frac, fs, is_, buf, snap, meta, scr, z)


@njit(cache=True)
def _stream_series(y, dy, d2y, frac):  # pragma: no cover - compiled
    fs = np.zeros((1, _NF))
    fs[0, _F_M] = -np.inf
    fs[0, _F_L] = -np.inf
    fs[0, _F_P : _F_P + 6] = np.nan
    is_ = np.zeros((1, _NI), dtype=np.int64)
    is_[0, _I_AI] = -1
    for m in range(y.size):
        _push(fs, is_, 0, y[m], dy[m], d2y[m], m, frac)
    out = np.empty(10)
    _answer(fs, is_, 0, y.size, np.empty(3), False, frac, out)
    return out


def stream_first_peak(t_step: float, y, dy, d2y, fraction: float = 0.5):
    """The observer of one signal on a whole series: ``(time, value, index)`` of its peak
    (:func:`lwa.measure.sensors.first_peak` of the samples ``t = i t_step``, Hermite), or
    None if the series has more than :data:`CANDIDATES` candidates at once.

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
    """The observer's arrays for a chain of n beads (see the module docstring).

    Parameters
    ----------
    chain : Chain
    static_forces : ndarray, shape (n+1,)
        Static contact forces (N), the reference of the dynamic forces.
    fraction : float
        Threshold of the first peak relative to the maximum (:func:`first_peak`).
    """

    def __init__(self, chain, static_forces, fraction: float = 0.5):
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
        self.fs = np.zeros((n + 1, _NF))
        self.fs[:, _F_M] = -np.inf
        self.fs[:, _F_L] = -np.inf
        self.fs[:, _F_P : _F_P + 6] = np.nan
        self.is_ = np.zeros((n + 1, _NI), dtype=np.int64)
        self.is_[:, _I_AI] = -1
        self.buf = np.zeros((n, 3))
        self.snap = np.full((_K, 2, n, 10), np.nan)
        self.meta = np.zeros(2, dtype=np.int64)
        self.scr = np.empty((3, n + 1))
        self.z = np.empty((n + 1, 3))

    def observer_args(self) -> tuple:
        """The trailing arguments of :func:`run_block_stream` after ``uo, vo``."""
        return (
            self.masses,
            self.A,
            self.fext,
            self.k,
            self.W,
            self.sw,
            self.fraction,
            self.fs,
            self.is_,
            self.buf,
            self.snap,
            self.meta,
            self.scr,
            self.z,
        )

    def observe(self, u, v) -> None:
        """Observe one state of the whole chain (the initial one)."""
        observe_sample(u, v, *self.observer_args())

    def finish(self, dt_sample: float, wall: bool) -> StreamedPeaks:
        """The measurements after the last sample (``dt_sample``: time between samples)."""
        n = self.n
        out = np.empty((n + 1, 10))
        finish_stream(n, self.fraction, self.fs, self.is_, self.buf, self.meta, out)
        ns = int(self.meta[0])
        largest = float(np.max(self.fs[:n, _F_M]))
        t_r = math.inf
        peaks = out[:n]
        w_out = out[n]
        if wall and self.fs[n, _F_M] > 0.01 * largest:
            i_w = int(w_out[0])
            if i_w < 0:
                raise ValueError(
                    f"stream_peaks: the wall force has more than {CANDIDATES} candidate "
                    "maxima; measure the reflection time on a full record (stream_peaks=False)"
                )
            t_r = _refine(i_w, w_out, ns, dt_sample, derivatives=False)[0]
            t = np.arange(ns) * dt_sample
            n_r = int(np.searchsorted(t, t_r, side="right"))
            if n_r < ns:
                q = int(np.flatnonzero(self.is_[n, _I_QI : _I_QI + self.is_[n, _I_QN]] == i_w)[0])
                slot = int(self.is_[n, _I_QS + q])
                if n_r not in (i_w, i_w + 1):  # the parabola's vertex is within a sample
                    raise AssertionError(f"reflection window {n_r} not next to sample {i_w}")
                peaks = self.snap[slot, n_r - i_w]
        times = np.full(n, np.nan)
        forces = np.full(n, np.nan)
        index = np.asarray(peaks[:, 0], dtype=np.int64)
        for s in range(n):
            if index[s] >= 0:
                times[s], forces[s] = _refine(int(index[s]), peaks[s], ns, dt_sample)
        overflow = np.flatnonzero(self.is_[:n, _I_OV] != 0) + 1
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
    """Peaks of every bead measured during the run (``simulate(stream_peaks=True)``).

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
        Beads with more than :data:`CANDIDATES` candidate maxima at once (no peak).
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
