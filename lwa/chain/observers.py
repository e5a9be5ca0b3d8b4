"""Observers of a run of :func:`lwa.chain.simulate`: small objects the driver calls as it
integrates (the shape of py-pde's trackers).

The driver integrates the chain in blocks of samples into the record and calls every
observer's hooks; each hook has a default that does nothing, so an observer overrides
only those it needs. In the order of a run:

``check(run)``
    Refuse, with a ValueError naming the options, a run this observer cannot observe
    (called once the options are known, before anything is integrated).
``default_duration(run)``
    The duration t_end (s) when none is given, or None.
``start(run)``
    Called before the record is allocated; may lower ``run.rows`` (the rows allocated
    first; the record grows by doubling when they are full).
``block_size(run)``
    The largest number of samples per block it wants, or None (stopping observers'
    sizes take precedence over the others').
``kernel_args(run)``
    Only for an observer with ``streams = True`` (at most one per run): the trailing
    arguments of the streaming kernel, which then replaces the recording one and calls
    the observer inside the compiled loop after every sample.
``after_block(run, first, last)``
    Rows ``first .. last`` of the record were just written. Return None to go on, or
    the row of the last sample to keep to stop the run there.
``extend(run)``
    The sample grid is exhausted: return a longer t_end (s) to continue the same run,
    or None.
``on_thin(run)``
    The record was thinned (every other sample kept): rows were renumbered.
``record_reason(run, grown)``
    Text naming why the record is as long as it is, for the error of a record above
    ``Record.max_bytes``, or None.
``finish(run, fields)``
    Add to the result: ``fields`` holds ``parameters`` (dict) and the other keyword
    arguments of :class:`lwa.chain.SimulationResult`.
``close(run)``
    Called at the end of the run, also when it failed.

``run`` is the driver's state (:class:`lwa.chain.simulate.Run`): ``chain``,
``excitation``, ``dt`` (s), ``every`` (steps per sample), ``t_end`` (s), ``n_samples``
(samples of the grid), ``done`` (samples taken), ``steps`` (steps taken), ``out_u``,
``out_v``, ``out_E`` (the record, row 0 the initial state), ``u``, ``v`` (the current
state), ``A``, ``k`` (contact law), ``static`` (lwa.chain.StaticState), ``record``
(:class:`lwa.chain.Record`), ``cols`` (the recorded particles or None), ``observers``,
``block``, ``thinned``.

Observers
---------
- :class:`StopAtBead`: stop when the pulse peak reaches a bead.
- :class:`StreamPeaks`: every bead's peak, measured inside the compiled loop.
- :class:`UntilReflection`: the default duration (the driver adds it when ``t_end`` is
  None and no stopping observer is given).
- :class:`ProgressBar`: a tqdm progress bar (the driver adds one for ``progress``).

Adding an observer is one subclass of :class:`Observer`.

Examples
--------
>>> from lwa.chain import BeadKick, StopAtBead, nondimensional_chain, simulate
>>> ch = nondimensional_chain([1.0, 0.5], beads=100)
>>> r = simulate(ch, BeadKick(1.0), observers=[StopAtBead(60)])
>>> r.stopped_early, r.parameters["stop_at_bead"]
(True, 60)
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from ..progress import progress_bar
from .estimates import arrival_estimate, default_t_end
from .statics import contact_forces_numpy

__all__ = ["Observer", "StopAtBead", "StreamPeaks", "UntilReflection", "ProgressBar"]


class Observer:
    """Base class of the observers: every hook does nothing (see the module docstring).

    Observers compare and hash by their settings (the public attributes); the state of a
    run (private attributes) is reset by :meth:`start`, so one observer may serve
    several runs, one after the other.

    Attributes
    ----------
    stops : bool
        True for an observer that ends the run itself (then no :class:`UntilReflection`
        is added for a run without ``t_end``).
    streams : bool
        True for the observer that runs inside the compiled loop (:meth:`kernel_args`).
    """

    stops: ClassVar[bool] = False
    streams: ClassVar[bool] = False

    def _settings(self) -> tuple:
        return tuple((k, v) for k, v in vars(self).items() if not k.startswith("_"))

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self._settings())
        return f"{type(self).__name__}({args})"

    def __eq__(self, other) -> bool:  # the settings, not the state of a run
        return type(other) is type(self) and other._settings() == self._settings()

    def __hash__(self) -> int:
        return hash((type(self).__name__, self._settings()))

    def check(self, run) -> None:
        """Raise ValueError if this observer cannot observe ``run``."""

    def default_duration(self, run) -> float | None:
        """t_end (s) for a run without one, or None."""
        return None

    def start(self, run) -> None:
        """Called before the record is allocated."""

    def block_size(self, run) -> int | None:
        """Largest number of samples per block this observer wants, or None."""
        return None

    def kernel_args(self, run) -> tuple:
        """Trailing arguments of the streaming kernel (observers with ``streams``)."""
        raise NotImplementedError

    def after_block(self, run, first: int, last: int) -> int | None:
        """Rows ``first .. last`` were written: None, or the last row to keep (stop)."""
        return None

    def extend(self, run) -> float | None:
        """A longer t_end (s) to continue the run once its grid is exhausted, or None."""
        return None

    def on_thin(self, run) -> None:
        """The record was thinned (every other sample kept)."""

    def record_reason(self, run, grown: bool) -> str | None:
        """Why the record is this long (for the error of a record above its cap)."""
        return None

    def finish(self, run, fields: dict) -> None:
        """Add to the result's fields (``fields["parameters"]`` is the parameters dict)."""

    def close(self, run) -> None:
        """The run ended (or failed)."""


def _one_of(run, cls) -> Observer | None:
    found = [o for o in run.observers if isinstance(o, cls)]
    return found[0] if found else None


class StopAtBead(Observer):
    """Stop at the first sample at which the largest dynamic contact force is at the
    contact below ``bead`` or further down (the pulse peak has reached the bead).

    The run still ends at ``t_end`` at the latest (default then: 50 x
    :func:`lwa.chain.default_t_end`; the record grows as needed from twice
    ``lwa.chain.simulate.arrival_estimate``, so a generous t_end costs no memory).
    Tested about every 512 steps (every sample when samples are 64 or more steps
    apart). Needs the whole record: not with ``Record(beads=...)``.

    Parameters
    ----------
    bead : int
        The bead (1..n).

    Examples
    --------
    >>> from lwa.chain import StopAtBead, hertz_chain, simulate
    >>> r = simulate(hertz_chain("steel", beads=60), 1.0, observers=[StopAtBead(40)])
    >>> r.stopped_early
    True
    """

    stops = True

    def __init__(self, bead: int):
        if isinstance(bead, bool) or not isinstance(bead, (int, np.integer)) or bead < 1:
            raise ValueError(f"StopAtBead(bead={bead!r}) is not allowed; use a bead 1..n")
        self.bead = int(bead)

    def check(self, run) -> None:
        n = run.chain.n_beads
        if self.bead > n:
            raise ValueError(
                f"StopAtBead(bead={self.bead!r}) is outside the chain; allowed: 1..{n}"
            )
        if run.record.beads is not None:
            raise ValueError(
                f"{self!r} is not allowed with Record(beads={run.record.beads!r}): the stop "
                "test looks at every bead; record every particle or give t_end"
            )

    def default_duration(self, run) -> float:
        return default_t_end(run.chain, run.excitation) * 50.0

    def start(self, run) -> None:
        # the run usually ends long before its grid: the record is allocated for twice the
        # estimated arrival at the bead (it grows by doubling if the pulse is slower); rows
        # beyond the samples taken are never written, so they take no memory
        t_stop = 2.0 * arrival_estimate(run.chain, run.excitation, self.bead)
        run.rows = min(run.rows, int(math.ceil(t_stop / (run.every * run.dt))) + 64)

    def block_size(self, run) -> int:
        # test the stop condition every ~512 steps (at least every 64 samples)
        return max(1, min(64, 512 // run.every))

    def after_block(self, run, first: int, last: int) -> int | None:
        # cheap test on the block's last sample; only then search the block for the first
        # sample whose largest dynamic contact force is at/past the bead
        static_F = run.static.forces
        Fl = contact_forces_numpy(run.out_u[last : last + 1], run.A, run.k) - static_F
        if run.block <= 8 or int(np.argmax(Fl[0])) >= self.bead:
            Fd = contact_forces_numpy(run.out_u[first : last + 1], run.A, run.k)
            hit = np.nonzero(np.argmax(Fd - static_F, axis=1) >= self.bead)[0]
            if hit.size:
                return first + int(hit[0])
        return None

    def finish(self, run, fields: dict) -> None:
        fields["parameters"]["stop_at_bead"] = self.bead


class StreamPeaks(Observer):
    """Measure the peak of every bead's dynamic sensor force during the run.

    Wraps ``lwa.chain.stream.StreamState`` (O(1) numbers per bead, updated inside
    the compiled loop after every recorded sample): ``result.streamed`` (a
    ``lwa.chain.stream.StreamedPeaks``) holds the peak times (s) and forces (N) of
    beads 1..n before the reflection cut-off, the cut-off t_R (s) and the largest dynamic
    sensor force (N), the numbers :func:`lwa.measure.sensors.bead_peaks` (Hermite
    interpolant) gives on a full record, to round-off; those measurements then use
    them, so with ``Record(beads=...)`` every bead's peak is known without its history.
    Needs a fixed sample grid: not with :class:`StopAtBead`, and with the default
    duration only with ``Record(interval=...)`` (the automatic record may be thinned).
    Costs about 8 ns per bead and recorded sample at 1000 beads
    (benchmarks/RESULTS_stream.md).

    Parameters
    ----------
    fraction : float
        Threshold of the first peak relative to the maximum, in (0, 1]; default 0.5
        (that of :func:`lwa.measure.sensors.bead_peaks`).

    Examples
    --------
    >>> from lwa.chain import StreamPeaks, hertz_chain, simulate
    >>> r = simulate(hertz_chain("steel", beads=20), 1.0, t_end=2e-4, observers=[StreamPeaks()])
    >>> r.streamed.times.shape
    (20,)
    """

    streams = True

    def __init__(self, fraction: float = 0.5):
        if isinstance(fraction, bool) or not (
            isinstance(fraction, (int, float, np.floating)) and 0 < fraction <= 1
        ):
            raise ValueError(
                f"StreamPeaks(fraction={fraction!r}) is not allowed; it must lie in (0, 1]"
            )
        self.fraction = float(fraction)
        self._state = None

    def check(self, run) -> None:
        stop = _one_of(run, StopAtBead)
        if stop is not None or (
            _one_of(run, UntilReflection) is not None and run.record.interval is None
        ):
            why = f"with {stop!r}" if stop is not None else "with the default duration"
            raise ValueError(
                f"{self!r} {why} and Record(interval={run.record.interval!r}) is not "
                "allowed; it needs a fixed sample grid: give t_end or Record(interval=...), "
                "and no StopAtBead"
            )

    def start(self, run) -> None:
        from .stream import StreamState

        self._state = StreamState(run.chain, run.static.forces, run.every * run.dt, self.fraction)
        self._state.observe(run.u, run.v)

    def kernel_args(self, run) -> tuple:
        return self._state.observer_args()

    def finish(self, run, fields: dict) -> None:
        ns = run.done + 1
        fields["streamed"] = self._state.finish(run.every * run.dt, run.chain.wall, ns)
        fields["parameters"]["stream_peaks"] = True


class UntilReflection(Observer):
    """The default duration: extend the run until the pulse has reached the end.

    Starting from :func:`lwa.chain.default_t_end` (or the given ``t_end``), the
    run is extended (to twice the duration, or 1.3 t_W if that is longer) until, with a
    wall, ``t_W`` is inside the record with 20 % margin, ``t_W`` the time of the first
    sample at which the dynamic wall force has a local maximum of at least half its
    maximum so far (once it exceeds 1 % of the largest dynamic sensor force); without a
    wall, the same with ``t_E``, the first such maximum of the dynamic force of the last
    contact (beads n-1 and n, against 1 % of the largest dynamic contact force), the run
    extended to 1.3 t_E once t_E is known, else to the time at which the front (the
    largest dynamic contact force at the last sample) extrapolates to the last contact,
    plus 25 % (between 1.2 and 2 times the duration). At most 7 extensions
    (``parameters["t_end_attempts"]`` counts the durations tried). The sample interval
    is chosen for the first duration; an automatic record is thinned to stay within its
    cap (``parameters["record_thinned"]``). A record that would exceed
    ``Record.max_bytes`` is a ValueError that says so: give t_end.

    :func:`lwa.chain.simulate` adds it when ``t_end`` is None and no stopping observer
    (:class:`StopAtBead`) is given. Needs the whole record: not with ``Record(beads=...)``.

    Examples
    --------
    >>> from lwa.chain import hertz_chain, simulate
    >>> r = simulate(hertz_chain("steel", beads=20), 1.0)
    >>> r.parameters["t_end_attempts"] >= 1
    True
    """

    #: Durations tried at most.
    ATTEMPTS = 8

    def __init__(self):
        self._watch = None
        self._watched = 0
        self._attempts = 1

    def check(self, run) -> None:
        stop = _one_of(run, StopAtBead)
        if stop is not None:
            raise ValueError(
                f"UntilReflection() is not allowed with {stop!r}: the stop ends the run"
            )
        if run.record.beads is not None:
            raise ValueError(
                f"Record(beads={run.record.beads!r}) is not allowed with the default "
                "duration (UntilReflection, t_end=None): it looks at every bead; give t_end"
            )

    def default_duration(self, run) -> float:
        return default_t_end(run.chain, run.excitation)

    def start(self, run) -> None:
        self._watch = _AutoDuration(run.chain, run.static.forces)
        self._watched = 0
        self._attempts = 1

    def record_reason(self, run, grown: bool) -> str:
        if not grown:
            return f"the default duration t_end={run.t_end:.4g} s"
        why = "the pulse has not reached the last bead"
        if run.chain.wall:
            why = "the wall force has not peaked"
        return f"the default duration, extended to t_end={run.t_end:.4g} s ({why})"

    def on_thin(self, run) -> None:
        self._watched = run.done

    def extend(self, run) -> float | None:
        done, h, n = run.done, run.every * run.dt, run.chain.n_beads
        u = run.out_u
        self._watch.update(u[self._watched : done + 1])
        self._watched = done + 1
        t_rec = done * run.every * run.dt
        t_end = run.t_end
        t = np.arange(done + 1) * h
        if run.chain.wall:
            tw = self._watch.wall_peak_time(t, u[: done + 1, n])
            if (math.isfinite(tw) and t_rec >= 1.2 * tw) or self._attempts >= self.ATTEMPTS:
                return None
            t_end = max(2 * t_end, 1.3 * tw) if math.isfinite(tw) else 2 * t_end
        else:
            te = self._watch.end_peak_time(t, u[: done + 1, n - 1], u[: done + 1, n])
            if (math.isfinite(te) and t_rec >= 1.2 * te) or self._attempts >= self.ATTEMPTS:
                return None
            if math.isfinite(te):
                t_end = max(1.3 * te, 1.05 * t_end)
            else:  # extrapolate the front's progress to the last contact, 25 % margin
                p = max(1, self._watch.front(u[done]))
                t_end = min(2 * t_end, max(1.2 * t_end, 1.25 * t_rec * (n - 1) / p))
        self._attempts += 1
        return t_end

    def finish(self, run, fields: dict) -> None:
        fields["parameters"]["t_end_attempts"] = self._attempts
        fields["parameters"]["record_thinned"] = run.thinned


class ProgressBar(Observer):
    """A tqdm progress bar of the steps (on stderr).

    Parameters
    ----------
    show : bool, optional
        True: always; None: only if stderr is a terminal (the default of
        ``simulate(progress=None)``); False: never.

    Examples
    --------
    >>> from lwa.chain import ProgressBar, hertz_chain, simulate
    >>> r = simulate(hertz_chain("steel", beads=10), 1.0, t_end=5e-5,
    ...              observers=[ProgressBar(show=False)])
    """

    def __init__(self, show: bool | None = True):
        if show is not None and not isinstance(show, (bool, np.bool_)):
            raise ValueError(f"ProgressBar(show={show!r}) is not allowed; use True, False or None")
        self.show = show
        self._bar = None
        self._shown = 0

    def start(self, run) -> None:
        self._shown = 0
        self._bar = progress_bar(run.n_samples * run.every, self.show, unit="step", unit_scale=True)

    def block_size(self, run) -> int | None:
        return None if self._bar is None else max(1, run.n_samples // 200)

    def _update(self, run) -> None:
        if self._bar is not None:
            self._bar.total = run.n_samples * run.every
            self._bar.update(run.steps - self._shown)
            self._shown = run.steps

    def after_block(self, run, first: int, last: int) -> None:
        self._update(run)

    def close(self, run) -> None:
        if self._bar is not None:
            self._update(run)
            self._bar.close()
            self._bar = None


class _AutoDuration:
    """The default duration's test, updated with each new block of samples."""

    def __init__(self, chain, static_forces: np.ndarray):
        self.chain = chain
        self.A = chain.stiffness
        self.k = chain.exponent
        self.W = static_forces
        self.sensor_static = 0.5 * (static_forces[:-1] + static_forces[1:])
        self.ref = 0.0  # largest dynamic sensor force so far (with a wall)
        self.dmax = None  # largest overlap of every contact so far (without one)

    def update(self, u_rows: np.ndarray) -> None:
        n1 = u_rows.shape[1]
        step = max(1, 2_000_000 // n1)
        for i in range(0, u_rows.shape[0], step):
            blk = u_rows[i : i + step]
            if self.chain.wall:  # the same maximum as of the sensor-force matrix
                from ..measure.primitives import largest_sensor_force_of

                self.ref = max(self.ref, largest_sensor_force_of(blk, self.A, self.k, self.W))
            else:  # the largest overlap of every contact (cheap: no power)
                d = np.max(blk[:, :-1] - blk[:, 1:], axis=0)
                self.dmax = d if self.dmax is None else np.maximum(self.dmax, d)

    def front(self, u_row: np.ndarray) -> int:
        """Contact of the largest dynamic contact force in one sample (no wall)."""
        F = contact_forces_numpy(u_row[None, :], self.A, self.k)[0, :-1] - self.W[:-1]
        return int(np.argmax(F))

    def end_peak_time(self, t: np.ndarray, u_last: np.ndarray, u_end: np.ndarray) -> float:
        """t_E (s) or inf without a wall: the first local maximum of the dynamic force of
        the last contact (beads n-1 and n) >= half its maximum, once that maximum exceeds
        1 % of the largest dynamic contact force so far."""
        c = self.chain.n_beads - 1
        w = self.A[c] * np.maximum(u_last - u_end, 0.0) ** self.k - self.W[c]
        ref = float(np.max(self.A[:-1] * np.maximum(self.dmax, 0.0) ** self.k - self.W[:-1]))
        return _first_peak_time(t, w, ref)

    def wall_peak_time(self, t: np.ndarray, u_wall: np.ndarray) -> float:
        """t_W (s) or inf: first local maximum of the dynamic wall force >= half its max."""
        w = self.A[-1] * np.maximum(u_wall, 0.0) ** self.k - self.W[-1]
        return _first_peak_time(t, w, self.ref)


def _first_peak_time(t: np.ndarray, w: np.ndarray, ref: float) -> float:
    """Time of the first local maximum of ``w`` >= half its maximum (s), or inf if there
    is none or the maximum is not above 1 % of ``ref``."""
    wmax = float(np.max(w))
    if not wmax > 0.01 * ref:
        return math.inf
    i = np.nonzero(
        (w >= 0.5 * wmax) & (w >= np.append(w[1:], -np.inf)) & (w > np.append(np.inf, w[:-1]))
    )[0]
    return float(t[i[0]]) if i.size else math.inf
