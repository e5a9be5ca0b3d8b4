"""Options of a run of :func:`lwa.chain.simulate`: what is recorded (:class:`Record`) and
where the time step is refined (:class:`Refinement`).

Each is a small frozen dataclass that validates itself when made (a ValueError names the
field, its value and what is allowed).

Examples
--------
>>> from lwa.chain import Record, Refinement
>>> Record(interval=1e-7, beads=[13, 24]).beads
(13, 24)
>>> Refinement(startup=0)
Traceback (most recent call last):
...
ValueError: Refinement(startup=0) is not allowed; use an integer >= 1
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Record", "Refinement", "DEFAULT_MAX_RECORD_BYTES"]

#: Default cap on the memory of the recorded arrays (bytes), see :class:`Record`.
DEFAULT_MAX_RECORD_BYTES = 2e9


def _is_int(x) -> bool:
    return not isinstance(x, bool) and isinstance(x, (int, np.integer))


def _is_real(x) -> bool:
    return not isinstance(x, bool) and isinstance(x, (int, float, np.integer, np.floating))


@dataclass(frozen=True)
class Record:
    """What a run records at every sample.

    Parameters
    ----------
    interval : float, optional
        Time between recorded samples (s), rounded to a multiple of dt. Default: every
        step, coarsened so that at most ~4e6 numbers are stored per array; if the default
        duration (:class:`lwa.chain.UntilReflection`) extends the run beyond that, the
        record is thinned (every other sample kept) and the interval doubled as often as
        needed, so the cap holds for the whole record (``parameters["record_thinned"]``
        counts the halvings).
    beads : int or sequence of int, optional
        Record only what the sensor forces of these beads (1..n) need (the particles
        ``j-2 .. j+2`` of each and the wall contact's two, see :mod:`lwa.chain.record`)
        instead of the full history: memory O(N + samples x beads). The result's
        measurements at those beads (forces, rates, curvatures, peaks, speed, temporal
        FWHM) are those of a full record; the other beads and whole-chain profiles are
        not available (a ValueError names the particle). Needs ``t_end``; not with
        :class:`lwa.chain.StopAtBead` or :class:`lwa.chain.UntilReflection` (they look
        at every bead). Default: every particle.
    velocities : bool
        Record the velocities (else ``result.v`` is None). Default True.
    max_bytes : float
        Largest memory (bytes) the recorded arrays (u, and v if recorded) may take; a run
        that would exceed it stops with a ValueError naming the estimate before
        integrating (or, for runs that grow their record, when the record would grow
        beyond it). Default 2e9.

    Examples
    --------
    >>> from lwa.chain import Record, hertz_chain, simulate
    >>> r = simulate(hertz_chain("steel", beads=30), 1.0, t_end=1e-4, record=Record(beads=[10]))
    >>> r.particles.tolist()
    [8, 9, 10, 11, 12, 29, 30]
    """

    interval: float | None = None
    beads: tuple | None = None
    velocities: bool = True
    max_bytes: float = DEFAULT_MAX_RECORD_BYTES

    def __post_init__(self):
        iv = self.interval
        if iv is not None and not (_is_real(iv) and math.isfinite(iv) and iv > 0):
            raise ValueError(
                f"Record(interval={iv!r}) is not allowed; it must be a time > 0 (s) or None"
            )
        if self.beads is not None:
            beads = [self.beads] if np.isscalar(self.beads) else list(self.beads)
            if not beads or not all(_is_int(j) and j >= 1 for j in beads):
                raise ValueError(
                    f"Record(beads={self.beads!r}) is not allowed; give one or more bead "
                    "indices >= 1 (1..n, n the number of beads)"
                )
            object.__setattr__(self, "beads", tuple(int(j) for j in beads))
        if not isinstance(self.velocities, (bool, np.bool_)):
            raise ValueError(
                f"Record(velocities={self.velocities!r}) is not allowed; use True or False"
            )
        mb = self.max_bytes
        if not (_is_real(mb) and mb > 0):
            raise ValueError(f"Record(max_bytes={mb!r}) is not allowed; it must be > 0 (bytes)")


@dataclass(frozen=True)
class Refinement:
    """Where the integrator refines its time step (the coarse time grid is unchanged).

    Parameters
    ----------
    startup : int
        The first ``startup_periods`` shortest contact periods after the impact are
        integrated with ``dt / startup`` (the impact starts at zero overlap, where the
        Hertz force is not smooth, and dominates the energy error otherwise). 1 disables
        it. Default 16.
    startup_periods : float
        Length of the refined start, in units of ``lwa.chain.simulate.shortest_period``,
        >= 0. Default 2.
    events : int, optional
        Contact events (a contact opening or closing during a step with a relative speed
        above ``event_speed``) are integrated with steps ``dt / events``: the force
        ``delta^k`` is not smooth at zero overlap and a collision inside a coarse step
        would otherwise dominate the energy error. Only a window of beads around the
        contact is refined, for the step of the event and the ``EVENT_TAIL = 2`` steps
        after it, and from the end of a step at which linear extrapolation of the
        overlap predicts an event within ``EVENT_LOOKAHEAD = 2`` steps, for the next
        ``EVENT_LOOKAHEAD + EVENT_TAIL`` steps, except the steps through which those
        contacts stay open (see :mod:`lwa.chain.kernels`, "Contact events"). 1 disables
        it. Default (None): 16 for ``"bm4"`` and ``"yoshida4"``, 1 for ``"verlet"``
        (``lwa.chain.simulate.DEFAULT_EVENT_REFINEMENT``); for a damped run
        ``lwa.chain.dissipative.DEFAULT_REFINE``.
    event_speed : float, optional
        Threshold relative speed (m/s) of the event refinement, >= 0; default
        ``1e-3 * velocity``.

    Examples
    --------
    >>> from lwa.chain import Refinement, hertz_chain, simulate
    >>> r = simulate(hertz_chain("steel", beads=10), 1.0, t_end=5e-5,
    ...              refinement=Refinement(startup=1, events=1))
    >>> r.parameters["startup_refinement"], r.parameters["event_refinement"]
    (1, 1)
    """

    startup: int = 16
    startup_periods: float = 2.0
    events: int | None = None
    event_speed: float | None = None

    def __post_init__(self):
        for name in ("startup", "events"):
            val = getattr(self, name)
            if (val is not None or name == "startup") and not (_is_int(val) and val >= 1):
                raise ValueError(f"Refinement({name}={val!r}) is not allowed; use an integer >= 1")
        sp = self.startup_periods
        if not (_is_real(sp) and math.isfinite(sp) and sp >= 0):
            raise ValueError(
                f"Refinement(startup_periods={sp!r}) is not allowed; it must be >= 0 "
                "(shortest contact periods)"
            )
        es = self.event_speed
        if es is not None and not (_is_real(es) and es >= 0):
            raise ValueError(
                f"Refinement(event_speed={es!r}) is not allowed; it must be >= 0 (m/s) or None"
            )
