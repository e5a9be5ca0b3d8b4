"""Run the discrete chain: initial state, time step, integration, results.

The initial condition follows the paper ("Numerical simulations"): all beads
at rest in static equilibrium (:mod:`lwa.chain.statics`), the striker just
touching bead 1 (zero overlap) and moving towards the wall with the impact
velocity. When gravity is on the striker feels it too (it is part of the
vertical experiment), and its weight enters the energy through the
gravitational potential. Alternatively (``kick="bead1"``) bead 1 is given the
initial velocity and the striker (if any) is left at rest.

Examples
--------
>>> from lwa.chain import hertz_chain, simulate
>>> res = simulate(hertz_chain("steel:ptfe", cell="1:1", beads=38), velocity=1.37)
>>> res.energy_drift < 1e-8
True
"""

from __future__ import annotations

import math
import time
import warnings

import numpy as np

from ..progress import progress_bar
from .io import SimulationResult, package_version
from .lattice import Chain
from .methods import METHODS, law_kind, method_coefficients
from .statics import contact_forces_numpy, potential_energy_numpy, static_state

__all__ = [
    "DEFAULT_STEPS_PER_PERIOD",
    "DEFAULT_EVENT_REFINEMENT",
    "SimulationResult",
    "simulate",
    "estimate_peak_force",
    "auto_timestep",
    "shortest_period",
    "default_t_end",
    "arrival_estimate",
    "package_version",
]

#: Default number of time steps per shortest linearised contact period, per method: each
#: method's default run stays within the default ``energy_tolerance = 1e-6``. Largest
#: relative energy drift over seven runs (steel, 40 beads, at 1 and 5 m/s; steel:PTFE 1:1,
#: 80 beads; steel:PTFE 2:1, 60 beads, no gravity; bronze:glass, steel:rubber and
#: steel:nylon 1:1, 40 beads; striker, wall, gravity otherwise): bm4 at 60 3.4e-9; verlet
#: at 600 4.4e-6 (exceeded it), at 1500 7.3e-7; yoshida4 at 120 1.3e-6 (exceeded it), at
#: 150 2.0e-7.
DEFAULT_STEPS_PER_PERIOD = {"verlet": 1500, "yoshida4": 150, "bm4": 60}

#: Largest number of samples x particles recorded per array by default.
_MAX_RECORD = 4_000_000

#: Default contact-event refinement per method (``simulate(event_refinement=None)``).
#: An event (a contact opening or closing inside a step) costs a method an error
#: O(dt^(k+1)) per event (the force ``delta^k`` has a singular derivative of order
#: ``ceil(k)`` there), against its smooth error O(dt^p). With ``k > 1`` (every chain of
#: the package), ``k + 1 > 2``, so velocity Verlet (p = 2) keeps its order without the
#: refinement and gains little from it; the order-4 methods lose their order at
#: events for k < 3 and gain 10^2-10^3 from it. Measured (tests/chain/test_physics.py,
#: test_event_refinement_default_per_method; 12-bead dimer m2/m1 = 1/2, striker, largest
#: error of the final positions and velocities, 2000-16000 steps for verlet and 500-4000
#: for bm4): error with / without the refinement, verlet 0.90-0.99 (k = 1.5), 0.76-0.86
#: (k = 1.2), 0.94-0.99 (k = 2), slope 2.0 both ways; bm4 1/470-1/2060 (k = 1.5),
#: 1/49-1/205 (k = 2), slopes 3.4 with and 2.7 without (k = 1.5).
DEFAULT_EVENT_REFINEMENT = {"verlet": 1, "yoshida4": 16, "bm4": 16}

#: Event refinement: steps refined ahead of a predicted and after an actual contact event.
EVENT_LOOKAHEAD = 2
EVENT_TAIL = 2

#: Beads refined on each side of an event contact (0: the kernels' default, passes + 1).
_EVENT_MARGIN = 0

#: Integrate the refined start on the particles its numerical cone reaches only.
_LOCAL_STARTUP = True

#: Default cap on the memory of the recorded arrays (bytes), see simulate(max_record_bytes).
DEFAULT_MAX_RECORD_BYTES = 2e9


def _check_velocity(velocity) -> float:
    if not (
        isinstance(velocity, (int, float, np.floating)) and math.isfinite(velocity) and velocity > 0
    ):
        raise ValueError(
            f"velocity={velocity!r} is not allowed; the impact velocity must be > 0 "
            "(m/s, towards the wall)"
        )
    return float(velocity)


def _kicked(chain: Chain, kick: str) -> int:
    if kick not in ("striker", "bead1"):
        raise ValueError(f"kick={kick!r} is not allowed; use 'striker' or 'bead1'")
    if kick == "striker" and not chain.has_striker:
        raise ValueError("kick='striker' but the chain has no striker; use kick='bead1'")
    return 0 if kick == "striker" else 1


def estimate_peak_force(chain: Chain, velocity: float, kick: str = "striker") -> float:
    """Peak force of the first two-body impact (N), Hertz impact theory.

    Energy balance for the kicked particle of mass ``m_a`` hitting its
    neighbour ``m_b`` through contact ``A``: ``mu v^2 / 2 = A delta^(k+1)/(k+1)``
    with ``mu = m_a m_b/(m_a+m_b)``, so ``F = A delta_max^k``.
    """
    v = _check_velocity(velocity)
    i = _kicked(chain, kick)
    k = chain.exponent
    A = chain.stiffness[i]
    m = chain.masses
    if A <= 0:
        return 0.0
    mu = m[i] * m[i + 1] / (m[i] + m[i + 1]) if i + 1 < m.size else m[i]
    delta = ((k + 1) * mu * v * v / (2 * A)) ** (1 / (k + 1))
    return float(A * delta**k)


def _linear_frequencies(chain: Chain, force: float) -> np.ndarray:
    """Linearised angular frequency sqrt(dF/ddelta / m_reduced) of every contact (rad/s)."""
    k = chain.exponent
    A = chain.stiffness
    m = chain.masses
    mu = m.copy()  # the wall contact: the bead mass
    mu[:-1] = m[:-1] * m[1:] / (m[:-1] + m[1:])
    with np.errstate(divide="ignore", invalid="ignore"):
        klin = np.where(A > 0, k * A ** (1 / k) * force ** ((k - 1) / k), 0.0)
    return np.sqrt(klin / mu)


def shortest_period(chain: Chain, velocity: float, kick: str = "striker") -> float:
    """Shortest linearised contact period ``T_min = 2 pi / max_c omega_c`` (s).

    ``omega_c = sqrt(dF/ddelta / mu_c)`` (``mu_c`` the reduced mass of the two
    particles, the bead mass for the wall contact) evaluated at the force
    ``2 F_impact + W_max``: twice the Hertz impact estimate of
    :func:`estimate_peak_force` (covering the doubling at the wall) plus the
    largest static load.
    """
    f = 2.0 * estimate_peak_force(chain, velocity, kick) + float(np.max(static_state(chain).forces))
    w = float(np.max(_linear_frequencies(chain, f)))
    if not (w > 0 and math.isfinite(w)):
        raise ValueError("cannot estimate a time step: no loaded contact; give dt explicitly")
    return 2 * math.pi / w


def auto_timestep(
    chain: Chain,
    velocity: float,
    *,
    method: str = "bm4",
    steps_per_period: float | None = None,
    kick: str = "striker",
) -> float:
    """Automatic time step (s): ``dt = T_min / steps_per_period``.

    ``T_min`` from :func:`shortest_period`; ``steps_per_period`` defaults to
    :data:`DEFAULT_STEPS_PER_PERIOD` for the method.
    """
    if method not in METHODS:
        method_coefficients(method)  # raises the standard error
    spp = DEFAULT_STEPS_PER_PERIOD[method] if steps_per_period is None else steps_per_period
    if not (spp > 0):
        raise ValueError(f"steps_per_period={steps_per_period!r} is not allowed; it must be > 0")
    return shortest_period(chain, velocity, kick) / spp


def default_t_end(chain: Chain, velocity: float, kick: str = "striker") -> float:
    """Default duration (s): about 1.6 times the time the pulse needs to reach the wall.

    Estimated as ``2 sum_c sqrt(m_c / k_c)`` with ``k_c`` the linearised
    stiffness of contact c at half the impact force (a travel time of
    roughly 0.8 of the true one for Hertz chains), so the record shows the
    incident pulse at every bead and the reflection from the wall.
    """
    f = 0.5 * estimate_peak_force(chain, velocity, kick)
    f += float(np.max(static_state(chain).forces))
    k = chain.exponent
    A = chain.stiffness[1:]
    m = 0.5 * (chain.masses[1:] + np.concatenate([chain.masses[2:], chain.masses[-1:]]))
    ok = A > 0
    klin = k * A[ok] ** (1 / k) * f ** ((k - 1) / k)
    return float(2.0 * np.sum(np.sqrt(m[ok] / klin)))


def arrival_estimate(chain: Chain, velocity: float, bead: int, kick: str = "striker") -> float:
    """Rough time (s) for the pulse to reach ``bead``: the part of :func:`default_t_end`'s
    sum over the contacts above the bead, ``sum_{c <= bead} sqrt(m_c / k_c)``.

    The true arrival is 1.1-1.9 times this on the paper's and the theory's chains; it
    sizes the record of a run with ``stop_at_bead``.
    """
    f = 0.5 * estimate_peak_force(chain, velocity, kick)
    f += float(np.max(static_state(chain).forces))
    k = chain.exponent
    A = chain.stiffness[1 : bead + 1]
    m = 0.5 * (chain.masses[1:] + np.concatenate([chain.masses[2:], chain.masses[-1:]]))
    m = m[:bead]
    ok = A > 0
    klin = k * A[ok] ** (1 / k) * f ** ((k - 1) / k)
    return float(np.sum(np.sqrt(m[ok] / klin)))


def _progress_bar(total: int, progress):
    return progress_bar(total, progress, unit="step", unit_scale=True)


def _grow(arr: np.ndarray, rows: int) -> np.ndarray:
    out = np.empty((rows,) + arr.shape[1:], dtype=arr.dtype)
    out[: arr.shape[0]] = arr
    return out


def simulate(
    chain: Chain,
    velocity: float,
    *,
    t_end: float | None = None,
    dt: float | None = None,
    method: str = "bm4",
    steps_per_period: float | None = None,
    sample_interval: float | None = None,
    kick: str = "striker",
    stop_at_bead: int | None = None,
    record_velocities: bool = True,
    energy_tolerance: float = 1e-6,
    startup_refinement: int = 16,
    startup_periods: float = 2.0,
    event_refinement: int | None = None,
    event_speed: float | None = None,
    max_record_bytes: float = DEFAULT_MAX_RECORD_BYTES,
    record_beads=None,
    stream_peaks: bool = False,
    progress: bool | None = None,
    damping=None,
    drag: float = 0.0,
) -> SimulationResult:
    """Integrate the chain's equations of motion (eq. (motion), general exponent k).

    Parameters
    ----------
    chain : Chain
        From :func:`lwa.chain.hertz_chain` or :func:`lwa.chain.nondimensional_chain`.
    velocity : float
        Impact velocity of the striker (``kick="striker"``) or initial
        velocity of bead 1 (``kick="bead1"``), towards the wall (m/s), > 0.
    t_end : float, optional
        Duration (s). Default: long enough for the incident pulse to reach
        the end of the chain, decided during one integration: starting from
        :func:`default_t_end`, the run is extended (to twice the duration, or
        1.3 t_W if that is longer) until, with a wall, ``t_W`` is inside the
        record with 20 % margin, ``t_W`` the time of the first sample at which the
        dynamic wall force has a local maximum of at least half its maximum so far
        (once it exceeds 1 % of the largest dynamic sensor force); without a wall, the
        same with ``t_E``, the first such maximum of the dynamic force of the last
        contact (beads n-1 and n, against 1 % of the largest dynamic contact force),
        the run extended to 1.3 t_E once t_E is known, else to the time at which the
        front (the largest dynamic contact force at the last sample) extrapolates to the
        last contact, plus 25 % (between 1.2 and 2 times the duration). At most 7
        extensions. The sample interval is chosen for the first duration. A record that
        would exceed ``max_record_bytes`` is a ValueError that says so: give t_end.
    dt : float, optional
        Time step (s). Default :func:`auto_timestep`.
    method : {"bm4", "yoshida4", "verlet"}
        Integrator (see :mod:`lwa.chain.kernels`).
    steps_per_period : float, optional
        Steps per shortest contact period for the automatic dt
        (default :data:`DEFAULT_STEPS_PER_PERIOD`).
    sample_interval : float, optional
        Time between recorded samples (s), rounded to a multiple of dt.
        Default: every step, coarsened so that at most ~4e6 numbers are
        stored per array; if the default duration extends the run beyond that,
        the record is thinned (every other sample kept) and the interval doubled
        as often as needed, so the cap holds for the whole record
        (``parameters["record_thinned"]`` counts the halvings).
    kick : {"striker", "bead1"}
        Which particle gets the initial velocity.
    stop_at_bead : int, optional
        Stop at the first sample at which the largest dynamic contact force
        is at the contact below bead ``stop_at_bead`` or further down
        (i.e. the pulse peak has reached that bead). The run still ends at
        ``t_end`` at the latest (default then: 50 x default_t_end; the record grows
        as needed from twice ``arrival_estimate``, so a generous t_end costs no
        memory). Tested about every 512 steps
        (every sample when samples are 64 or more steps apart).
    record_velocities : bool
        Record the velocities (else ``result.v`` is None).
    energy_tolerance : float
        Warn (``RuntimeWarning``) if the relative energy drift exceeds this.
    startup_refinement : int
        The first ``startup_periods`` shortest contact periods after the
        impact are integrated with ``dt / startup_refinement`` (the impact
        starts at zero overlap, where the Hertz force is not smooth, and
        dominates the energy error otherwise). 1 disables it.
    startup_periods : float
        Length of the refined start, in units of :func:`shortest_period`.
    event_refinement : int, optional
        Contact events (a contact opening or closing during a step with a
        relative speed above ``event_speed``) are integrated with steps
        ``dt / event_refinement``: the force ``delta^k`` is not smooth at zero
        overlap and a collision inside a coarse step would otherwise dominate
        the energy error. Only a window of beads around the contact is refined,
        for the step of the event and the ``EVENT_TAIL = 2`` steps after it, and
        from the end of a step at which linear extrapolation of the overlap predicts
        an event within ``EVENT_LOOKAHEAD = 2`` steps, for the next
        ``EVENT_LOOKAHEAD + EVENT_TAIL`` steps, except the steps through which those
        contacts stay open (no force: after an opening, before a closing)
        (see :mod:`lwa.chain.kernels`, "Contact events"). The coarse time grid
        is unchanged. 1 disables it. Default (None): 16 for ``"bm4"`` and
        ``"yoshida4"``, 1 for ``"verlet"`` (``lwa.chain.simulate.DEFAULT_EVENT_REFINEMENT``: an
        event's error O(dt^(k+1)) is below Verlet's O(dt^2) for every k > 1, and the
        refinement was measured to change Verlet's error by at most a factor 1.5 while
        costing it up to 5x in the rattling wake of a pulse).
    event_speed : float, optional
        Threshold relative speed (m/s) for the event refinement; default
        ``1e-3 * velocity``.
    max_record_bytes : float
        Largest memory (bytes) the recorded arrays (u, and v if recorded) may
        take; a run that would exceed it stops with a ValueError naming the
        estimate before integrating (or, for runs that grow their record, when
        the record would grow beyond it). Default 2e9.
    record_beads : sequence of int, optional
        Record only what the sensor forces of these beads need (the particles
        ``j-2 .. j+2`` of each and the wall contact's two, see
        :mod:`lwa.chain.record`) instead of the full history: memory O(N + samples x
        beads), so long chains can be recorded every step. The result's
        measurements at those beads (forces, rates, curvatures, peaks, speed,
        temporal FWHM) are those of a full record; the other beads and whole-chain
        profiles are not available (a ValueError names the particle). Needs
        ``t_end``; not with ``stop_at_bead``. Default: every particle.
    stream_peaks : bool
        Measure the peak of every bead's dynamic sensor force during the run
        (:mod:`lwa.chain.stream`: an observer updated after every recorded sample, O(1)
        numbers per bead): ``result.streamed`` (a ``lwa.chain.stream.StreamedPeaks``)
        holds the peak times (s) and forces (N) of beads 1..n before the reflection
        cut-off, the cut-off t_R (s) and the largest dynamic sensor force (N), the
        numbers :func:`lwa.measure.sensors.bead_peaks` (Hermite interpolant, fraction
        0.5) gives on a full record, to round-off; those measurements then use them, so
        with ``record_beads`` every bead's peak is known without its history. Needs a
        fixed sample grid: ``t_end`` or ``sample_interval``, and no ``stop_at_bead``.
        Costs about 8 ns per bead and recorded sample at 1000 beads (some 3 force
        passes; benchmarks/RESULTS_stream.md). Default False.
    progress : bool, optional
        tqdm progress bar; default: on only if stderr is a terminal.
    damping : str or lwa.chain.contacts.ContactLaw, optional
        A dissipative contact law, ``"LAW:PARAM=VALUE[,PARAM=VALUE]"`` (e.g.
        ``"viscoelastic:tau=1e-6"``, :mod:`lwa.chain.contacts` and docs/dissipation.md),
        or None / ``"elastic"`` for the paper's elastic law. With a dissipative law or
        ``drag > 0`` the run uses the fourth-order Runge-Kutta integrator of
        :mod:`lwa.chain.dissipative` (``method`` "bm4", the default, or "rk4"; dt by
        default T_min / 200), records every particle and the velocities (the total
        forces need them; ``record_velocities`` and ``progress`` do not apply; not with
        ``record_beads``,
        ``stream_peaks`` or ``stop_at_bead``), and its default duration is twice
        :func:`default_t_end`; ``startup_refinement`` and ``startup_periods`` do not
        apply (contact events are located, see that module; events slower than
        ``event_speed`` are not).
        The sensor force of a bead is then the mean of its two total contact forces
        (elastic + damping, after the clip at zero). ``result.energy`` is kinetic +
        elastic - external work potential + dissipated energy, so ``energy_drift`` is
        the closure of the energy balance; ``result.dissipated`` (J, per sample),
        ``dissipated_fraction``, ``dissipated_J`` and ``dissipated_contacts`` (J per
        contact) give the losses.
    drag : float
        On-site drag coefficient C (kg/s): a force ``-C v_j`` on every particle, the
        striker included (air, the walls of a guide). Default 0.

    Returns
    -------
    SimulationResult

    Examples
    --------
    >>> from lwa.chain import nondimensional_chain, simulate
    >>> ch = nondimensional_chain([1.0, 0.5], beads=200, k=1.5)
    >>> r = simulate(ch, 1.0, kick="bead1", stop_at_bead=150, sample_interval=1.0)
    >>> r.stopped_early, r.energy_drift < 1e-8
    (True, True)
    """
    law = _dissipative_law(damping, drag)
    if law is not None:
        res = _simulate_dissipative(
            chain, velocity, law, float(drag), t_end=t_end, dt=dt, method=method,
            steps_per_period=steps_per_period, sample_interval=sample_interval, kick=kick,
            record_velocities=record_velocities, event_refinement=event_refinement,
            max_record_bytes=max_record_bytes, event_speed=event_speed,
            refused={"stop_at_bead": stop_at_bead, "record_beads": record_beads,
                     "stream_peaks": stream_peaks or None},
        )  # fmt: skip
        _warn_drift(res, energy_tolerance)
        return res
    res = _simulate_once(
        chain,
        velocity,
        t_end=t_end,
        dt=dt,
        method=method,
        steps_per_period=steps_per_period,
        sample_interval=sample_interval,
        kick=kick,
        stop_at_bead=stop_at_bead,
        record_velocities=record_velocities,
        energy_tolerance=energy_tolerance,
        startup_refinement=startup_refinement,
        startup_periods=startup_periods,
        event_refinement=event_refinement,
        event_speed=event_speed,
        max_record_bytes=max_record_bytes,
        record_beads=record_beads,
        stream_peaks=stream_peaks,
        progress=progress,
    )
    _warn_drift(res, energy_tolerance)
    return res


def _dissipative_law(damping, drag):
    """The contact law of a dissipative run, or None for the elastic path."""
    if (
        isinstance(drag, bool)
        or not isinstance(drag, (int, float, np.floating))
        or not (math.isfinite(drag) and drag >= 0)
    ):
        raise ValueError(f"drag={drag!r} is not allowed; the drag coefficient must be >= 0 (kg/s)")
    from .contacts import ContactLaw, parse_contact_law

    law = None
    if damping is not None:
        law = damping if isinstance(damping, ContactLaw) else parse_contact_law(damping)
    if (law is None or law.elastic) and drag == 0:
        return None
    return law if law is not None else parse_contact_law("elastic")


def _simulate_dissipative(chain, velocity, law, drag, *, t_end, dt, method, steps_per_period,
                          sample_interval, kick, record_velocities, event_refinement,
                          max_record_bytes, event_speed, refused):  # fmt: skip
    """simulate() with a dissipative law or drag (see its ``damping``)."""
    from . import dissipative as dis

    v0 = _check_velocity(velocity)
    i_kick = _kicked(chain, kick)
    for name, val in refused.items():
        if val is not None:
            raise ValueError(
                f"{name}={val!r} is not allowed with damping={str(law)!r} or drag={drag:g}; "
                "a damped run records every particle on a fixed sample grid"
            )
    if method not in ("bm4", "rk4"):
        raise ValueError(
            f"method={method!r} is not allowed with a dissipative law or drag; use 'rk4' "
            "(the default 'bm4' selects it): the symplectic methods assume position forces"
        )
    period = shortest_period(chain, v0, kick)
    if dt is None:
        spp = dis.DEFAULT_STEPS_PER_PERIOD if steps_per_period is None else steps_per_period
        if not (spp > 0):
            raise ValueError(
                f"steps_per_period={steps_per_period!r} is not allowed; it must be > 0"
            )
        dt = period / spp
    elif not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt={dt!r} is not allowed; the time step must be > 0 (s)")
    if t_end is None:
        t_end = 2.0 * default_t_end(chain, v0, kick)
    elif not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end={t_end!r} is not allowed; the duration must be > 0 (s)")
    n_steps = max(1, int(math.ceil(t_end / dt - 1e-9)))
    n1 = chain.n_beads + 1
    if sample_interval is None:
        every = max(1, int(math.ceil(n_steps / max(1, _MAX_RECORD // n1))))
    elif not (math.isfinite(sample_interval) and sample_interval > 0):
        raise ValueError(f"sample_interval={sample_interval!r} is not allowed; it must be > 0 (s)")
    else:
        every = max(1, int(round(sample_interval / dt)))
    n_steps = every * int(math.ceil(n_steps / every))
    _check_record(n_steps // every + 1, n1, True, max_record_bytes, every, dt)
    ref = dis.DEFAULT_REFINE if event_refinement is None else event_refinement
    if isinstance(ref, bool) or not isinstance(ref, (int, np.integer)) or ref < 1:
        raise ValueError(f"event_refinement={ref!r} is not allowed; use an integer >= 1")
    out = dis.run_dissipative(
        chain, law, drag, v0, i_kick, dt=dt, n_steps=n_steps, every=every, period=period,
        record_velocities=True, refine=int(ref), event_speed=event_speed,
        force_scale=estimate_peak_force(chain, v0, kick),
    )  # fmt: skip
    ns = out["u"].shape[0]
    E = out["energy"]
    drift = float(np.max(np.abs(E - E[0])) / out["scale"]) if out["scale"] > 0 else 0.0
    params = {
        "t_end_s": n_steps * dt,
        "sample_interval_s": every * dt,
        "steps_per_period": steps_per_period,
        "event_refinement": int(ref),
        "event_speed_m_per_s": 1e-3 * v0 if event_speed is None else float(event_speed),
        "mapped_time_after_closing_s": dis.DEFAULT_TAU_PERIODS * period,
        **out["counters"],
        "contact_law": str(law),
        "drag_kg_per_s": drag,
        "drag_dissipated_J": out["drag_J"],
    }
    return SimulationResult(
        chain=chain,
        t=np.arange(ns) * (every * dt),
        u=out["u"],
        v=out["v"],
        energy=E,
        energy_drift=drift,
        energy_scale=out["scale"],
        dt=float(dt),
        n_steps=n_steps,
        method="rk4",
        velocity=v0,
        kick=kick,
        static=out["static"],
        wall_time=out["wall_time"],
        parameters=params,
        contact_law=law,
        drag=drag,
        dissipated=out["dissipated"],
        dissipated_contacts=out["per_contact"],
        law_parameters=(out["p1"], out["p2"]),
    )


def _warn_drift(res, energy_tolerance, stacklevel=3):
    if res.energy_drift > energy_tolerance:
        warnings.warn(
            f"relative energy drift {res.energy_drift:.3g} exceeds energy_tolerance="
            f"{energy_tolerance:g} (method={res.method}, dt={res.dt:.3g} s); use a smaller dt, "
            "a larger steps_per_period or method='bm4'",
            RuntimeWarning,
            stacklevel=stacklevel,
        )


class _AutoDuration:
    """The default duration's test, updated with each new block of samples (see simulate)."""

    def __init__(self, chain: Chain, static_forces: np.ndarray):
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


def _record_bytes(rows: int, n1: int, record_velocities: bool) -> int:
    return rows * n1 * 8 * (2 if record_velocities else 1) + rows * 8


def _check_record(rows, n1, record_velocities, max_record_bytes, every, dt, why=None):
    need = _record_bytes(rows, n1, record_velocities)
    if need > max_record_bytes:
        what = f"sample_interval={every * dt:.4g} s" if why is None else why + " with samples"
        what += "" if why is None else f" every {every * dt:.4g} s"
        raise ValueError(
            f"{what} would record {rows} samples x {n1} "
            f"particles = {need / 1e9:.3g} GB (u{' and v' if record_velocities else ''}), above "
            f"max_record_bytes={max_record_bytes:.3g}; use "
            + ("an explicit t_end or stop_at_bead, " if why else "")
            + "a larger sample_interval, record_velocities=False, a shorter t_end, "
            "record_beads or a larger max_record_bytes"
        )


def _simulate_once(
    chain,
    velocity,
    *,
    t_end,
    dt,
    method,
    steps_per_period,
    sample_interval,
    kick,
    stop_at_bead,
    record_velocities,
    energy_tolerance,
    startup_refinement,
    startup_periods,
    event_refinement,
    event_speed,
    max_record_bytes,
    progress,
    record_beads=None,
    stream_peaks=False,
):
    v0 = _check_velocity(velocity)
    i_kick = _kicked(chain, kick)
    kicks, drifts = method_coefficients(method)
    n = chain.n_beads
    if stop_at_bead is not None and (
        isinstance(stop_at_bead, bool)
        or not isinstance(stop_at_bead, (int, np.integer))
        or not 1 <= stop_at_bead <= n
    ):
        raise ValueError(f"stop_at_bead={stop_at_bead!r} is outside the chain; allowed: 1..{n}")
    if dt is None:
        dt = auto_timestep(chain, v0, method=method, steps_per_period=steps_per_period, kick=kick)
    elif not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt={dt!r} is not allowed; the time step must be > 0 (s)")
    cols = None
    if record_beads is not None:
        from .record import sensor_particles

        cols = sensor_particles(record_beads, n)
        if t_end is None or stop_at_bead is not None:
            raise ValueError(
                f"record_beads={record_beads!r} needs t_end and no stop_at_bead (the default "
                "duration and the stop test look at every bead)"
            )
    if not isinstance(stream_peaks, (bool, np.bool_)):
        raise ValueError(f"stream_peaks={stream_peaks!r} is not allowed; use True or False")
    if stream_peaks and (stop_at_bead is not None or (t_end is None and sample_interval is None)):
        raise ValueError(
            f"stream_peaks=True with t_end={t_end!r}, sample_interval={sample_interval!r}, "
            f"stop_at_bead={stop_at_bead!r} is not allowed; it needs a fixed sample grid: "
            "give t_end or sample_interval, and no stop_at_bead"
        )
    n_rec = n + 1 if cols is None else cols.size
    auto = t_end is None and stop_at_bead is None
    if t_end is None:
        t_end = default_t_end(chain, v0, kick)
        if stop_at_bead is not None:
            t_end *= 50.0
    elif not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end={t_end!r} is not allowed; the duration must be > 0 (s)")
    if not (max_record_bytes > 0):
        raise ValueError(f"max_record_bytes={max_record_bytes!r} is not allowed; it must be > 0")
    n_steps_max = max(1, int(math.ceil(t_end / dt - 1e-9)))
    if sample_interval is None:
        every = max(1, int(math.ceil(n_steps_max / max(1, _MAX_RECORD // n_rec))))
    else:
        if not (math.isfinite(sample_interval) and sample_interval > 0):
            raise ValueError(
                f"sample_interval={sample_interval!r} is not allowed; it must be > 0 (s)"
            )
        every = max(1, int(round(sample_interval / dt)))
    cap = max(1, _MAX_RECORD // n_rec)
    n_samples = int(math.ceil(n_steps_max / every))
    if (
        isinstance(startup_refinement, bool)
        or not isinstance(startup_refinement, (int, np.integer))
        or startup_refinement < 1
    ):
        raise ValueError(
            f"startup_refinement={startup_refinement!r} is not allowed; use an integer >= 1"
        )
    if event_refinement is None:
        event_refinement = DEFAULT_EVENT_REFINEMENT[method]
    for name, val in (("event_refinement", event_refinement),):
        if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < 1:
            raise ValueError(f"{name}={val!r} is not allowed; use an integer >= 1")
    wmin = 1e-3 * v0 if event_speed is None else float(event_speed)
    if not (wmin >= 0):
        raise ValueError(f"event_speed={event_speed!r} is not allowed; it must be >= 0 (m/s)")
    startup_steps = int(math.ceil(startup_periods * shortest_period(chain, v0, kick) / dt))
    startup_samples = int(math.ceil(startup_steps / every)) if startup_refinement > 1 else 0
    if not (energy_tolerance > 0):
        raise ValueError(f"energy_tolerance={energy_tolerance!r} is not allowed; it must be > 0")

    from .kernels import accelerations, overlap_signs  # numba: on first use only
    from .runner import event_arrays, make_block_runner

    st = static_state(chain)
    m = np.ascontiguousarray(chain.masses, dtype=float)
    inv_m = 1.0 / m
    A = np.ascontiguousarray(chain.stiffness, dtype=float)
    k = float(chain.exponent)
    kind = law_kind(k)
    fext = np.ascontiguousarray(chain.external_forces, dtype=float)
    u = st.displacements.copy()
    v = np.zeros(n + 1)
    v[i_kick] = v0
    a = accelerations(u, A, k, kind, inv_m, fext)
    # event bookkeeping (see kernels.refine_step), shared by the start-up and main runners
    evs = event_arrays(n + 1)
    sgn, state = evs[0], evs[3]
    signs_set = False

    # With a stop condition the run usually ends long before n_samples: the record is
    # allocated for twice the estimated arrival at the bead (it grows by doubling if the
    # pulse is slower), not for the whole (generous) t_end; rows beyond the samples
    # taken are never written, so they take no memory.
    if stop_at_bead is None:
        rows = n_samples + 1
    else:
        t_stop = 2.0 * arrival_estimate(chain, v0, stop_at_bead, kick)
        rows = min(n_samples + 1, int(math.ceil(t_stop / (every * dt))) + 64)
    why = f"the default duration t_end={t_end:.4g} s" if auto else None
    _check_record(rows, n_rec, record_velocities, max_record_bytes, every, dt, why)
    out_u = np.empty((rows, n_rec))
    out_v = np.empty((rows, n_rec) if record_velocities else (0, n_rec))
    out_E = np.empty(rows)
    out_u[0] = u if cols is None else u[cols]
    if record_velocities:
        out_v[0] = v if cols is None else v[cols]
    e_kin0 = 0.5 * float(np.sum(m * v * v))
    e_el0 = float(potential_energy_numpy(u, A, k))
    out_E[0] = e_kin0 + e_el0 - float(np.sum(fext * u))
    e_scale = e_kin0 + e_el0
    stream = None
    observer = None
    if stream_peaks:
        from .stream import StreamState

        stream = StreamState(chain, st.forces, every * dt)
        stream.observe(u, v)
        observer = ((u, v), stream.observer_args())

    # The refined start integrates only the particles that its numerical cone can reach
    # (each force evaluation couples nearest neighbours): beyond them the chain is at
    # rest in static equilibrium, and the first particle outside is held there (its
    # static contact force acts as a constant external force on the last one inside).
    # Same result as integrating the whole chain, to round-off; much cheaper for long ones.
    startup_sub = None
    W = startup_samples * every * int(startup_refinement) * drifts.size + 3
    if _LOCAL_STARTUP and startup_samples > 0 and W < n:
        A_sub = A[:W].copy()
        A_sub[W - 1] = 0.0
        f_sub = fext[:W].copy()
        f_sub[W - 1] -= st.forces[W - 1]
        e_sub0 = (
            0.5 * float(np.sum(m[:W] * v[:W] ** 2))
            + float(potential_energy_numpy(u[:W], A_sub, k))
            - float(np.sum(f_sub * u[:W]))
        )
        startup_sub = (W, A_sub, f_sub, out_E[0] - e_sub0)
    ev_cfg = dict(event_speed=wmin, lookahead=EVENT_LOOKAHEAD, tail=EVENT_TAIL)
    ev_cfg.update(margin=_EVENT_MARGIN, events=evs, columns=cols, observer=observer)
    run_main = make_block_runner(m, A, fext, k, method, refine=int(event_refinement), **ev_cfg)
    if startup_sub is None:
        run_start = make_block_runner(m, A, fext, k, method, refine=1, **ev_cfg)
    else:  # the startup on the particles its numerical cone can reach
        W = startup_sub[0]
        run_start = make_block_runner(
            m[:W], startup_sub[1], startup_sub[2], k, method, refine=1, **ev_cfg
        )

    bar = _progress_bar(n_samples * every, progress)
    if stop_at_bead is not None:
        # test the stop condition every ~512 steps (at least every 64 samples)
        block = max(1, min(64, 512 // every))
    elif bar is not None:
        block = max(1, n_samples // 200)
    else:
        block = n_samples
    done = 0
    stopped = False
    attempts = 1
    watch = _AutoDuration(chain, st.forces) if auto else None
    watched = 0
    thinned = 0
    startup_steps_rec = startup_samples * every
    static_F = st.forces
    t0 = time.perf_counter()
    try:
        while True:
            while done < n_samples:
                nb = min(block, n_samples - done)
                if done + 1 + nb > out_u.shape[0]:  # grow the record
                    rows = min(n_samples + 1, max(2 * out_u.shape[0], done + 1 + nb))
                    why = None
                    if auto:
                        why = (
                            f"the default duration, extended to t_end={t_end:.4g} s "
                            f"({'the wall force has not peaked' if chain.wall else 'the pulse has not reached the last bead'})"  # noqa: E501
                        )
                    _check_record(rows, n_rec, record_velocities, max_record_bytes, every, dt, why)
                    out_u = _grow(out_u, rows)
                    out_E = _grow(out_E, rows)
                    if record_velocities:
                        out_v = _grow(out_v, rows)
                sub = None
                if done < startup_samples:
                    nb = min(nb, startup_samples - done)
                    r = int(startup_refinement)
                    h, nsub, runner = dt / r, every * r, run_start
                    sub = startup_sub
                else:
                    if not signs_set:
                        overlap_signs(u, sgn)
                        signs_set = True
                    h, nsub, runner = dt, every, run_main
                W = u.size if sub is None else sub[0]
                runner(u[:W], v[:W], a[:W], h, nb, nsub, (out_u, out_v, out_E), done + 1)
                if sub is not None:
                    rows_ = slice(done + 1, done + 1 + nb)
                    if cols is None:
                        out_u[rows_, W:] = u[W:]
                        if record_velocities:
                            out_v[rows_, W:] = v[W:]
                    else:  # the recorded particles outside the start-up window
                        q = np.flatnonzero(cols >= W)
                        out_u[rows_, q] = u[cols[q]]
                        if record_velocities:
                            out_v[rows_, q] = v[cols[q]]
                    out_E[rows_] += sub[3]
                if bar is not None:
                    bar.update(nb * every)
                if stop_at_bead is not None:
                    # cheap test on the block's last sample; only then search the block for
                    # the first sample whose largest dynamic contact force is at/past the bead
                    last = out_u[done + nb : done + 1 + nb]
                    Fl = contact_forces_numpy(last, A, k) - static_F
                    if block <= 8 or int(np.argmax(Fl[0])) >= stop_at_bead:
                        Fd = contact_forces_numpy(out_u[done + 1 : done + 1 + nb], A, k)
                        hit = np.nonzero(np.argmax(Fd - static_F, axis=1) >= stop_at_bead)[0]
                        if hit.size:
                            done += int(hit[0]) + 1
                            stopped = True
                            break
                done += nb
            if watch is None or stopped:
                break
            # default duration: extend the same run until the test passes
            watch.update(out_u[watched : done + 1])
            watched = done + 1
            t_rec = done * every * dt
            if chain.wall:
                tw = watch.wall_peak_time(np.arange(done + 1) * (every * dt), out_u[: done + 1, n])
                if (math.isfinite(tw) and t_rec >= 1.2 * tw) or attempts >= 8:
                    break
                t_end = max(2 * t_end, 1.3 * tw) if math.isfinite(tw) else 2 * t_end
            else:
                te = watch.end_peak_time(
                    np.arange(done + 1) * (every * dt),
                    out_u[: done + 1, n - 1],
                    out_u[: done + 1, n],
                )
                if (math.isfinite(te) and t_rec >= 1.2 * te) or attempts >= 8:
                    break
                if math.isfinite(te):
                    t_end = max(1.3 * te, 1.05 * t_end)
                else:  # extrapolate the front's progress to the last contact, 25 % margin
                    p = max(1, watch.front(out_u[done]))
                    t_end = min(2 * t_end, max(1.2 * t_end, 1.25 * t_rec * (n - 1) / p))
            attempts += 1
            n_steps_max = max(1, int(math.ceil(t_end / dt - 1e-9)))
            # automatic sampling: the cap holds for the whole record (thin it by 2 and
            # double the interval as often as needed; the refined start is over)
            while (
                sample_interval is None
                and done >= max(startup_samples, 2)
                and math.ceil(n_steps_max / every) > cap
            ):
                extra = None
                if done % 2:  # one more sample, so that the record ends on the coarser grid
                    extra = (
                        np.empty((1, n + 1)),
                        np.empty((1 if record_velocities else 0, n + 1)),
                        np.empty(1),
                    )
                    run_main(u, v, a, dt, 1, every, extra, 0)
                    if bar is not None:
                        bar.update(every)
                keep = (done + 2) // 2
                out_u[:keep] = out_u[0 : done + 1 : 2].copy()
                out_E[:keep] = out_E[0 : done + 1 : 2].copy()
                if record_velocities:
                    out_v[:keep] = out_v[0 : done + 1 : 2].copy()
                done = keep - 1
                if extra is not None:
                    done += 1
                    out_u[done], out_E[done] = extra[0][0], extra[2][0]
                    if record_velocities:
                        out_v[done] = extra[1][0]
                every *= 2
                watched = done
                thinned += 1
                startup_samples = 0  # over (the refined start is counted in samples)
            n_samples = int(math.ceil(n_steps_max / every))
            block = n_samples if bar is None else max(1, n_samples // 200)
            if bar is not None:
                bar.total = n_samples * every
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - t0
    ns = done + 1
    # a record thinned beyond its samples is copied, releasing the rest (the rows of a
    # grown or generously allocated record beyond ``ns`` were never written)
    copy = thinned > 0 and out_u.shape[0] > 1.25 * ns
    trim = (lambda x: x[:ns].copy()) if copy else (lambda x: x[:ns])
    out_u = trim(out_u)
    out_v = trim(out_v) if record_velocities else None
    out_E = trim(out_E)
    t = np.arange(ns) * (every * dt)
    drift = float(np.max(np.abs(out_E - out_E[0])) / e_scale) if e_scale > 0 else 0.0
    params = {
        "t_end_s": float(t_end),
        "sample_interval_s": every * dt,
        "steps_per_period": steps_per_period,
        "stop_at_bead": stop_at_bead,
        "energy_tolerance": energy_tolerance,
        "startup_refinement": int(startup_refinement),
        "event_refinement": int(event_refinement),
        "event_speed_m_per_s": wmin,
        "refined_steps": int(state[1]),
        "refined_windows": int(state[2]),
        "refined_bead_substeps": int(state[3]),
        "startup_steps": min(startup_steps_rec, (ns - 1) * every),
        "record_beads": None if cols is None else [int(j) for j in np.atleast_1d(record_beads)],
        "stream_peaks": bool(stream_peaks),
    }
    if auto:
        params["t_end_attempts"] = attempts
        params["record_thinned"] = thinned
    return SimulationResult(
        chain=chain,
        t=t,
        u=out_u,
        v=out_v,
        energy=out_E,
        energy_drift=drift,
        energy_scale=e_scale,
        dt=float(dt),
        n_steps=(ns - 1) * every,
        method=method,
        velocity=v0,
        kick=kick,
        static=st,
        stopped_early=stopped,
        wall_time=wall,
        parameters=params,
        particles=cols,
        streamed=None if stream is None else stream.finish(every * dt, chain.wall, ns),
    )
