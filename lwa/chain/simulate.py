"""Run the discrete chain: the driver (excitation -> initial state -> kernels -> observers
-> result).

:func:`simulate` starts the chain with an excitation (:mod:`lwa.chain.excitations`: the
paper's :class:`~lwa.chain.Striker`, or :class:`~lwa.chain.BeadKick`), integrates it in
blocks of samples with the compiled kernels (:mod:`lwa.chain.kernels`) into a record
(:class:`~lwa.chain.Record`), with the refinements of :class:`~lwa.chain.Refinement`, and
calls its observers (:mod:`lwa.chain.observers`: stop at a bead, stream the peaks, extend
until the reflection, a progress bar) after every block. A dissipative contact law or a
drag (``damping``, ``drag``) runs the integrator of :mod:`lwa.chain.dissipative` with the
same excitation. See docs/chain.md, "The driver".

The initial condition follows the paper ("Numerical simulations"): all beads at rest in
static equilibrium (:mod:`lwa.chain.statics`), the striker just touching bead 1 (zero
overlap) and moving towards the wall with the impact velocity. When gravity is on the
striker feels it too (it is part of the vertical experiment), and its weight enters the
energy through the gravitational potential.

Examples
--------
>>> from lwa.chain import hertz_chain, simulate
>>> res = simulate(hertz_chain("steel:ptfe", cell="1:1", beads=38), 1.37)
>>> res.energy_drift < 1e-8
True
"""

from __future__ import annotations

import math
import time
import warnings

import numpy as np

from .estimates import (
    DEFAULT_STEPS_PER_PERIOD,
    arrival_estimate,
    auto_timestep,
    default_t_end,
    estimate_peak_force,
    shortest_period,
)
from .excitations import BeadKick, Excitation, Striker, as_excitation
from .io import SimulationResult, package_version
from .lattice import Chain
from .methods import law_kind, method_coefficients
from .observers import Observer, ProgressBar, StopAtBead, StreamPeaks, UntilReflection
from .options import DEFAULT_MAX_RECORD_BYTES, Record, Refinement
from .statics import potential_energy_numpy, static_state

__all__ = [
    "DEFAULT_STEPS_PER_PERIOD",
    "DEFAULT_EVENT_REFINEMENT",
    "DEFAULT_MAX_RECORD_BYTES",
    "SimulationResult",
    "Run",
    "simulate",
    "estimate_peak_force",
    "auto_timestep",
    "shortest_period",
    "default_t_end",
    "arrival_estimate",
    "package_version",
    "Excitation",
    "Striker",
    "BeadKick",
    "Record",
    "Refinement",
    "Observer",
    "StopAtBead",
    "StreamPeaks",
    "UntilReflection",
    "ProgressBar",
]

#: Largest number of samples x particles recorded per array by default.
_MAX_RECORD = 4_000_000

#: Default contact-event refinement per method (``Refinement(events=None)``).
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


def simulate(
    chain: Chain,
    excitation,
    *,
    t_end: float | None = None,
    dt: float | None = None,
    method: str = "bm4",
    steps_per_period: float | None = None,
    damping=None,
    drag: float = 0.0,
    record: Record | None = None,
    refinement: Refinement | None = None,
    observers=(),
    energy_tolerance: float = 1e-6,
    progress: bool | None = None,
) -> SimulationResult:
    """Integrate the chain's equations of motion (eq. (motion), general exponent k).

    Parameters
    ----------
    chain : Chain
        From :func:`lwa.chain.hertz_chain` or :func:`lwa.chain.nondimensional_chain`.
    excitation : Excitation or float
        How the run starts (:mod:`lwa.chain.excitations`): :class:`~lwa.chain.Striker`
        (the paper's: the striker moves at the impact velocity from zero overlap) or
        :class:`~lwa.chain.BeadKick` (bead 1 gets the velocity). A number > 0 (m/s)
        means ``Striker(velocity)`` and is refused on a chain without a striker.
    t_end : float, optional
        Duration (s). Default: long enough for the incident pulse to reach the end of
        the chain, decided during one integration (:class:`~lwa.chain.UntilReflection`,
        added by the driver when no stopping observer is given); with
        :class:`~lwa.chain.StopAtBead`, 50 x :func:`default_t_end`.
    dt : float, optional
        Time step (s). Default :func:`auto_timestep`.
    method : {"bm4", "yoshida4", "verlet"}
        Integrator (see :mod:`lwa.chain.kernels`).
    steps_per_period : float, optional
        Steps per shortest contact period for the automatic dt
        (default :data:`DEFAULT_STEPS_PER_PERIOD`).
    damping : str or lwa.chain.contacts.ContactLaw, optional
        A dissipative contact law, ``"LAW:PARAM=VALUE[,PARAM=VALUE]"`` (e.g.
        ``"viscoelastic:tau=1e-6"``, :mod:`lwa.chain.contacts` and docs/dissipation.md),
        or None / ``"elastic"`` for the paper's elastic law. With a dissipative law or
        ``drag > 0`` the run uses the fourth-order Runge-Kutta integrator of
        :mod:`lwa.chain.dissipative` (``method`` "bm4", the default, or "rk4"; dt by
        default T_min / 200), records every particle and the velocities (the total
        forces need them; ``Record(velocities=...)`` and ``progress`` do not apply; no
        ``Record(beads=...)`` and no observers), and its default duration is twice
        :func:`default_t_end`; ``Refinement(startup=..., startup_periods=...)`` do not
        apply (contact events are located, see that module; events slower than
        ``Refinement.event_speed`` are not). The sensor force of a bead is then the mean
        of its two total contact forces (elastic + damping, after the clip at zero).
        ``result.energy`` is kinetic + elastic - external work potential + dissipated
        energy, so ``energy_drift`` is the closure of the energy balance;
        ``result.dissipated`` (J, per sample), ``dissipated_fraction``,
        ``dissipated_J`` and ``dissipated_contacts`` (J per contact) give the losses.
    drag : float
        On-site drag coefficient C (kg/s): a force ``-C v_j`` on every particle, the
        striker included (air, the walls of a guide). Default 0.
    record : Record, optional
        What is recorded (:class:`~lwa.chain.Record`: sample interval, beads,
        velocities, memory cap). Default ``Record()``.
    refinement : Refinement, optional
        The refined start and contact events (:class:`~lwa.chain.Refinement`).
        Default ``Refinement()``.
    observers : sequence of Observer
        :mod:`lwa.chain.observers`: :class:`~lwa.chain.StopAtBead`,
        :class:`~lwa.chain.StreamPeaks`, :class:`~lwa.chain.UntilReflection`,
        :class:`~lwa.chain.ProgressBar` or your own :class:`~lwa.chain.Observer`. At
        most one of each class.
    energy_tolerance : float
        Warn (``RuntimeWarning``) if the relative energy drift exceeds this, > 0.
    progress : bool, optional
        tqdm progress bar (:class:`~lwa.chain.ProgressBar`, unless one is among the
        observers); default: on only if stderr is a terminal.

    Returns
    -------
    SimulationResult
        ``parameters`` holds the run's settings in SI units (``t_end_s``,
        ``sample_interval_s``, ``stop_at_bead``, ``record_beads``, ``stream_peaks``, the
        refinement counters, and with the default duration ``t_end_attempts`` and
        ``record_thinned``).

    Examples
    --------
    >>> from lwa.chain import BeadKick, Record, StopAtBead, nondimensional_chain, simulate
    >>> ch = nondimensional_chain([1.0, 0.5], beads=200, k=1.5)
    >>> r = simulate(ch, BeadKick(1.0), observers=[StopAtBead(150)], record=Record(interval=1.0))
    >>> r.stopped_early, r.energy_drift < 1e-8
    (True, True)
    """
    exc = as_excitation(chain, excitation)
    record = _option(record, Record, "record")
    refinement = _option(refinement, Refinement, "refinement")
    observers = _observer_list(observers)
    if not (energy_tolerance > 0):
        raise ValueError(f"energy_tolerance={energy_tolerance!r} is not allowed; it must be > 0")
    law = _dissipative_law(damping, drag)
    if exc.prescribed and law is None:  # a piston: the Runge-Kutta path, any law
        from .contacts import parse_contact_law

        law = parse_contact_law("elastic")
    if law is not None:
        res = _simulate_dissipative(
            chain, exc, law, float(drag), t_end=t_end, dt=dt, method=method,
            steps_per_period=steps_per_period, record=record, refinement=refinement,
            observers=observers,
        )  # fmt: skip
    else:
        run = Run(chain, exc, method, record, refinement, observers, progress)
        _set_up(run, t_end, dt, steps_per_period)
        try:
            for o in run.observers:
                o.start(run)
            _allocate(run)
            _integrate(run)
        finally:
            for o in run.observers:
                o.close(run)
        res = _result(run, energy_tolerance, steps_per_period)
    _warn_drift(res, energy_tolerance)
    return res


def _option(value, cls, name):
    if value is None:
        return cls()
    if not isinstance(value, cls):
        raise TypeError(f"{name}={value!r} is not allowed; give a {cls.__name__}(...) or None")
    return value


def _observer_list(observers) -> list:
    if isinstance(observers, Observer):
        observers = [observers]
    out = list(observers)
    seen = set()
    for o in out:
        if not isinstance(o, Observer):
            raise TypeError(
                f"observers: {o!r} is not allowed; give lwa.chain.Observer instances "
                "(StopAtBead, StreamPeaks, UntilReflection, ProgressBar)"
            )
        if type(o) in seen:
            raise ValueError(f"observers: two {type(o).__name__} given; give one")
        seen.add(type(o))
    if sum(o.streams for o in out) > 1:
        raise ValueError("observers: more than one observer streams inside the kernel")
    return out


class Run:
    """The state of one elastic run, passed to the observers' hooks.

    Attributes the observers may read (and ``rows``, which :meth:`Observer.start` may
    lower): ``chain``, ``excitation``, ``method``, ``record``, ``refinement``,
    ``observers``, ``dt`` (s), ``every`` (steps per sample), ``t_end`` (s),
    ``n_samples`` (samples of the grid), ``cap`` (samples of an automatic record),
    ``done`` (samples taken), ``steps`` (steps taken), ``block`` (samples per block),
    ``rows``, ``stopped``, ``thinned`` (halvings of the record), ``u``, ``v`` (state, m,
    m/s), ``A``, ``k``, ``kind`` (contact law), ``m``, ``inv_m``, ``fext``, ``static``,
    ``cols`` (recorded particles or None), ``out_u``, ``out_v``, ``out_E`` (the record).
    """

    def __init__(self, chain, excitation, method, record, refinement, observers, progress):
        self.chain = chain
        self.excitation = excitation
        self.method = method
        self.kicks, self.drifts = method_coefficients(method)
        self.record = record
        self.refinement = refinement
        self.observers = observers
        if not any(isinstance(o, ProgressBar) for o in observers):
            self.observers.append(ProgressBar(None if progress is None else bool(progress)))
        self.stream = next((o for o in observers if o.streams), None)
        self.done = self.steps = self.thinned = 0
        self.stopped = False
        self.a = None
        self.signs_set = False
        self.startup_sub = None
        self.runners = {}  # the recording loops of the run's phases (_runner)


def _set_up(run: Run, t_end, dt, steps_per_period) -> None:
    """Time step, observers' checks, duration, sample grid and refinements of ``run``."""
    chain, exc, n = run.chain, run.excitation, run.chain.n_beads
    if dt is None:
        dt = auto_timestep(chain, exc, method=run.method, steps_per_period=steps_per_period)
    elif not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt={dt!r} is not allowed; the time step must be > 0 (s)")
    run.dt = dt
    run.cols = None
    if run.record.beads is not None:
        from .record import sensor_particles

        run.cols = sensor_particles(list(run.record.beads), n)
    if t_end is None and not any(o.stops for o in run.observers):
        run.observers.append(UntilReflection())
    for o in run.observers:
        o.check(run)
    if t_end is None:
        t_end = next((d for o in run.observers if (d := o.default_duration(run))), None)
        if t_end is None:
            raise ValueError(
                f"t_end=None is not allowed with observers={run.observers!r}: none of them "
                "gives a default duration; give t_end (s)"
            )
    elif not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end={t_end!r} is not allowed; the duration must be > 0 (s)")
    run.t_end = t_end
    run.n_rec = n + 1 if run.cols is None else run.cols.size
    run.cap = max(1, _MAX_RECORD // run.n_rec)
    n_steps_max = max(1, int(math.ceil(t_end / dt - 1e-9)))
    if run.record.interval is None:
        run.every = max(1, int(math.ceil(n_steps_max / run.cap)))
    else:
        run.every = max(1, int(round(run.record.interval / dt)))
    run.n_samples = int(math.ceil(n_steps_max / run.every))
    ref = run.refinement
    run.startup_refinement = int(ref.startup)
    events = DEFAULT_EVENT_REFINEMENT[run.method] if ref.events is None else ref.events
    run.event_refinement = int(events)
    run.wmin = 1e-3 * exc.velocity if ref.event_speed is None else float(ref.event_speed)
    startup_steps = int(math.ceil(ref.startup_periods * shortest_period(chain, exc) / dt))
    run.startup_samples = (
        int(math.ceil(startup_steps / run.every)) if run.startup_refinement > 1 else 0
    )
    run.startup_steps_rec = run.startup_samples * run.every
    _initial_state(run)
    run.rows = run.n_samples + 1


def _initial_state(run: Run) -> None:
    """The excitation's initial state, the contact law's arrays and the event bookkeeping."""
    chain = run.chain
    n1 = chain.n_beads + 1
    run.static = static_state(chain)
    run.m = np.ascontiguousarray(chain.masses, dtype=float)
    run.inv_m = 1.0 / run.m
    run.A = np.ascontiguousarray(chain.stiffness, dtype=float)
    run.k = float(chain.exponent)
    run.kind = law_kind(run.k)
    run.fext = np.ascontiguousarray(chain.external_forces, dtype=float)
    run.u, run.v = run.excitation.initial_state(chain, run.static)
    _integrate_block(run, 0)  # the initial accelerations
    # event bookkeeping (see kernels.refine_step)
    run.sgn = np.zeros(n1, dtype=np.bool_)
    run.pending = np.zeros(n1, dtype=np.int64)
    run.plist = np.zeros(n1, dtype=np.int64)
    run.state = np.zeros(4, dtype=np.int64)


def _allocate(run: Run) -> None:
    """The record (``run.rows`` rows, its first the initial state), the energy scale, the
    start-up window and the block size."""
    _check_record(run, run.rows, grown=False)
    u, v, cols, rv = run.u, run.v, run.cols, run.record.velocities
    run.out_u = np.empty((run.rows, run.n_rec))
    run.out_v = np.empty((run.rows, run.n_rec) if rv else (0, run.n_rec))
    run.out_E = np.empty(run.rows)
    run.out_u[0] = u if cols is None else u[cols]
    if rv:
        run.out_v[0] = v if cols is None else v[cols]
    m, A, k, fext = run.m, run.A, run.k, run.fext
    e_kin0 = 0.5 * float(np.sum(m * v * v))
    e_el0 = float(potential_energy_numpy(u, A, k))
    run.out_E[0] = e_kin0 + e_el0 - float(np.sum(fext * u))
    run.e_scale = e_kin0 + e_el0
    _startup_window(run)
    run.block = _block_size(run)


def _startup_window(run: Run) -> None:
    """The particles the refined start integrates: those its numerical cone can reach
    (each force evaluation couples nearest neighbours). Beyond them the chain is at rest
    in static equilibrium, and the first particle outside is held there (its static
    contact force acts as a constant external force on the last one inside). Same result
    as integrating the whole chain, to round-off; much cheaper for long ones."""
    n = run.chain.n_beads
    W = run.startup_samples * run.every * run.startup_refinement * run.drifts.size + 3
    if _LOCAL_STARTUP and run.startup_samples > 0 and W < n:
        u, v, m, k = run.u, run.v, run.m, run.k
        A_sub = run.A[:W].copy()
        A_sub[W - 1] = 0.0
        f_sub = run.fext[:W].copy()
        f_sub[W - 1] -= run.static.forces[W - 1]
        e_sub0 = (
            0.5 * float(np.sum(m[:W] * v[:W] ** 2))
            + float(potential_energy_numpy(u[:W], A_sub, k))
            - float(np.sum(f_sub * u[:W]))
        )
        run.startup_sub = (W, A_sub, f_sub, run.out_E[0] - e_sub0)


def _block_size(run: Run) -> int:
    """Samples per block: the smallest size a stopping observer wants, else the smallest
    another wants, else the whole grid."""
    for group in (True, False):
        sizes = [s for o in run.observers if o.stops is group and (s := o.block_size(run))]
        if sizes:
            return min(sizes)
    return run.n_samples


def _integrate(run: Run) -> None:
    """Integrate the grid block by block; extend it while an observer asks."""
    run.t0 = time.perf_counter()
    while True:
        _run_blocks(run)
        if run.stopped:
            break
        t_new = next((t for o in run.observers if (t := o.extend(run)) is not None), None)
        if t_new is None:
            break
        run.t_end = t_new
        n_steps_max = max(1, int(math.ceil(t_new / run.dt - 1e-9)))
        _thin(run, n_steps_max)
        run.n_samples = int(math.ceil(n_steps_max / run.every))
        run.block = _block_size(run)
    run.wall_time = time.perf_counter() - run.t0


def _run_blocks(run: Run) -> None:
    """Integrate blocks until the grid is done or an observer stops the run."""
    while run.done < run.n_samples:
        nb = min(run.block, run.n_samples - run.done)
        if run.done + 1 + nb > run.out_u.shape[0]:
            _grow(run, nb)
        startup = run.done < run.startup_samples
        if startup:
            nb = min(nb, run.startup_samples - run.done)
        _integrate_block(run, nb, startup=startup)
        if startup and run.startup_sub is not None:
            _fill_outside_window(run, nb)
        run.steps += nb * run.every
        first, last = run.done + 1, run.done + nb
        stops = [s for o in run.observers if (s := o.after_block(run, first, last)) is not None]
        if stops:
            run.done = min(stops)
            run.stopped = True
            return
        run.done += nb


def _integrate_block(run: Run, nb: int, startup: bool = False, out=None) -> None:
    """Integrate ``nb`` samples of ``run``: every call into the compiled kernels is here.

    ``startup``: the refined start (steps ``dt / Refinement.startup``, no event
    refinement, on the particles of ``run.startup_sub`` if set); else coarse steps with
    the event refinement. ``out``: the ``(u, v, E)`` arrays of one sample, written at row
    0 instead of the record (the thinning's extra sample). ``nb = 0``: the initial
    accelerations only. The recording loops are built once per run and phase by
    :func:`lwa.chain.runner.make_block_runner`, sharing the event bookkeeping.
    """
    from .kernels import accelerations, overlap_signs  # numba: on first use only

    u, v = run.u, run.v
    if run.a is None:
        run.a = accelerations(u, run.A, run.k, run.kind, run.inv_m, run.fext)
    if nb == 0:
        return
    if startup:
        r = run.startup_refinement
        h, nsub, phase = run.dt / r, run.every * r, "startup"
    else:
        if not run.signs_set and out is None:
            overlap_signs(u, run.sgn)
            run.signs_set = True
        h, nsub, phase = run.dt, run.every, "main" if out is None else "extra"
    runner = _runner(run, phase)
    W = run.startup_sub[0] if startup and run.startup_sub is not None else u.size
    rows, i0 = ((run.out_u, run.out_v, run.out_E), run.done + 1) if out is None else (out, 0)
    runner(u[:W], v[:W], run.a[:W], h, nb, nsub, rows, i0)


def _runner(run: Run, phase: str):
    """The recording loop of one phase of ``run`` ("startup", "main", or "extra": the
    thinning's extra sample of every particle), built on first use."""
    from .runner import make_block_runner

    runners = run.runners
    if phase not in runners:
        evs = (run.sgn, run.pending, run.plist, run.state)
        opts = dict(event_speed=run.wmin, lookahead=EVENT_LOOKAHEAD, tail=EVENT_TAIL)
        opts.update(margin=_EVENT_MARGIN, events=evs)
        m, A, fext = run.m, run.A, run.fext
        if phase == "startup" and run.startup_sub is not None:
            W, A, fext = run.startup_sub[:3]
            m = m[:W]
        if phase != "extra":
            opts["columns"] = run.cols
            if run.stream is not None:
                opts["observer"] = ((run.u, run.v), run.stream.kernel_args(run))
        refine = 1 if phase == "startup" else run.event_refinement
        runners[phase] = make_block_runner(m, A, fext, run.k, run.method, refine=refine, **opts)
    return runners[phase]


def _fill_outside_window(run: Run, nb: int) -> None:
    """The recorded particles outside the start-up window (at rest) and its energy."""
    W, _, _, e_out = run.startup_sub
    rows = slice(run.done + 1, run.done + 1 + nb)
    u, v, cols, rv = run.u, run.v, run.cols, run.record.velocities
    if cols is None:
        run.out_u[rows, W:] = u[W:]
        if rv:
            run.out_v[rows, W:] = v[W:]
    else:
        q = np.flatnonzero(cols >= W)
        run.out_u[rows, q] = u[cols[q]]
        if rv:
            run.out_v[rows, q] = v[cols[q]]
    run.out_E[rows] += e_out


def _grow_rows(arr: np.ndarray, rows: int) -> np.ndarray:
    out = np.empty((rows,) + arr.shape[1:], dtype=arr.dtype)
    out[: arr.shape[0]] = arr
    return out


def _grow(run: Run, nb: int) -> None:
    """Grow the record (doubling) to hold the next ``nb`` samples."""
    rows = min(run.n_samples + 1, max(2 * run.out_u.shape[0], run.done + 1 + nb))
    _check_record(run, rows, grown=True)
    run.out_u = _grow_rows(run.out_u, rows)
    run.out_E = _grow_rows(run.out_E, rows)
    if run.record.velocities:
        run.out_v = _grow_rows(run.out_v, rows)


def _thin(run: Run, n_steps_max: int) -> None:
    """Keep an automatic record within its cap for a grid of ``n_steps_max`` steps:
    thin it by 2 and double the interval as often as needed (the refined start is over)."""
    rv = run.record.velocities
    while (
        run.record.interval is None
        and run.done >= max(run.startup_samples, 2)
        and math.ceil(n_steps_max / run.every) > run.cap
    ):
        done = run.done
        extra = None
        if done % 2:  # one more sample, so that the record ends on the coarser grid
            extra = (np.empty((1, run.n_rec)), np.empty((1 if rv else 0, run.n_rec)), np.empty(1))
            _integrate_block(run, 1, out=extra)
            run.steps += run.every
        keep = (done + 2) // 2
        run.out_u[:keep] = run.out_u[0 : done + 1 : 2].copy()
        run.out_E[:keep] = run.out_E[0 : done + 1 : 2].copy()
        if rv:
            run.out_v[:keep] = run.out_v[0 : done + 1 : 2].copy()
        done = keep - 1
        if extra is not None:
            done += 1
            run.out_u[done], run.out_E[done] = extra[0][0], extra[2][0]
            if rv:
                run.out_v[done] = extra[1][0]
        run.done = done
        run.every *= 2
        run.thinned += 1
        run.startup_samples = 0  # over (the refined start is counted in samples)
        for o in run.observers:
            o.on_thin(run)


def _result(run: Run, energy_tolerance, steps_per_period) -> SimulationResult:
    """The result of an elastic run: the record trimmed to its samples and the parameters."""
    ns = run.done + 1
    # a record thinned beyond its samples is copied, releasing the rest (the rows of a
    # grown or generously allocated record beyond ``ns`` were never written)
    copy = run.thinned > 0 and run.out_u.shape[0] > 1.25 * ns
    trim = (lambda x: x[:ns].copy()) if copy else (lambda x: x[:ns])
    out_u, out_E = trim(run.out_u), trim(run.out_E)
    out_v = trim(run.out_v) if run.record.velocities else None
    h = run.every * run.dt
    e_scale = run.e_scale
    drift = float(np.max(np.abs(out_E - out_E[0])) / e_scale) if e_scale > 0 else 0.0
    beads = run.record.beads
    params = {
        "t_end_s": float(run.t_end),
        "sample_interval_s": h,
        "steps_per_period": steps_per_period,
        "stop_at_bead": None,
        "energy_tolerance": energy_tolerance,
        "startup_refinement": run.startup_refinement,
        "event_refinement": run.event_refinement,
        "event_speed_m_per_s": run.wmin,
        "refined_steps": int(run.state[1]),
        "refined_windows": int(run.state[2]),
        "refined_bead_substeps": int(run.state[3]),
        "startup_steps": min(run.startup_steps_rec, (ns - 1) * run.every),
        "record_beads": None if run.cols is None else [int(j) for j in beads],
        "stream_peaks": False,
    }
    fields = {"parameters": params, "streamed": None}
    for o in run.observers:
        o.finish(run, fields)
    return SimulationResult(
        chain=run.chain, t=np.arange(ns) * h, u=out_u, v=out_v, energy=out_E,
        energy_drift=drift, energy_scale=e_scale, dt=float(run.dt), n_steps=(ns - 1) * run.every,
        method=run.method, velocity=run.excitation.velocity, kick=run.excitation.name,
        static=run.static, stopped_early=run.stopped, wall_time=run.wall_time,
        particles=run.cols, **fields,
    )  # fmt: skip


def _warn_drift(res, energy_tolerance, stacklevel=3):
    if res.energy_drift > energy_tolerance:
        warnings.warn(
            f"relative energy drift {res.energy_drift:.3g} exceeds energy_tolerance="
            f"{energy_tolerance:g} (method={res.method}, dt={res.dt:.3g} s); use a smaller dt, "
            "a larger steps_per_period or method='bm4'",
            RuntimeWarning,
            stacklevel=stacklevel,
        )


def _record_bytes(rows: int, n1: int, record_velocities: bool) -> int:
    return rows * n1 * 8 * (2 if record_velocities else 1) + rows * 8


def _record_error(rows, n1, velocities, max_bytes, interval, why=None) -> ValueError | None:
    """The error of a record of ``rows`` samples x ``n1`` particles above ``max_bytes``."""
    need = _record_bytes(rows, n1, velocities)
    if need <= max_bytes:
        return None
    what = f"Record(interval={interval:.4g} s)" if why is None else why + " with samples"
    what += "" if why is None else f" every {interval:.4g} s"
    return ValueError(
        f"{what} would record {rows} samples x {n1} "
        f"particles = {need / 1e9:.3g} GB (u{' and v' if velocities else ''}), above "
        f"Record(max_bytes={max_bytes:.3g}); use "
        + ("an explicit t_end or StopAtBead, " if why else "")
        + "a larger Record(interval=...), Record(velocities=False), a shorter t_end, "
        "Record(beads=...) or a larger Record(max_bytes=...)"
    )


def _check_record(run: Run, rows: int, grown: bool) -> None:
    why = next((w for o in run.observers if (w := o.record_reason(run, grown))), None)
    rec = run.record
    err = _record_error(rows, run.n_rec, rec.velocities, rec.max_bytes, run.every * run.dt, why)
    if err is not None:
        raise err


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


def _refuse_for_rk4(exc, law, drag, method, record, observers) -> None:
    """The options the Runge-Kutta path does not take (a piston's messages name it)."""
    refused = [o for o in observers if not isinstance(o, ProgressBar)]
    if exc.prescribed:
        if method not in ("bm4", "rk4"):
            raise ValueError(
                f"method={method!r} is not allowed with {exc!r}: a piston runs the "
                "fourth-order Runge-Kutta integrator of lwa.chain.dissipative (method "
                "'bm4', the default, or 'rk4')"
            )
        if refused or record.beads is not None or not record.velocities:
            what = refused[0] if refused else f"record={record!r}"
            raise ValueError(
                f"{what} is not allowed with {exc!r}: a piston's run records every "
                "particle and velocity, on its own grid (give t_end, dt, "
                "Record(interval=...))"
            )
        return
    if refused or record.beads is not None:
        what = f"observers={refused!r}" if refused else f"Record(beads={record.beads!r})"
        raise ValueError(
            f"{what} is not allowed with damping={str(law)!r} or drag={drag:g}; "
            "a damped run records every particle on a fixed sample grid"
        )
    if method not in ("bm4", "rk4"):
        raise ValueError(
            f"method={method!r} is not allowed with a dissipative law or drag; use 'rk4' "
            "(the default 'bm4' selects it): the symplectic methods assume position forces"
        )


def _dissipative_grid(chain, exc, law, drag, *, t_end, dt, method, steps_per_period, record,
                      observers):  # fmt: skip
    """``(dt, n_steps, every, period, force_scale)`` of a damped or piston-driven run, after
    its refusals. A piston's scales are those of its steady front
    (:func:`lwa.chain.piston.front_scales`); otherwise the shortest contact period, twice
    :func:`default_t_end` and :func:`estimate_peak_force`."""
    from . import dissipative as dis

    _refuse_for_rk4(exc, law, drag, method, record, observers)
    if exc.prescribed:
        from .piston import front_scales

        period, t_default, force_scale = front_scales(chain, exc)
    else:
        period = shortest_period(chain, exc)
        t_default = 2.0 * default_t_end(chain, exc)
        force_scale = estimate_peak_force(chain, exc)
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
        t_end = t_default
    elif not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end={t_end!r} is not allowed; the duration must be > 0 (s)")
    n_steps = max(1, int(math.ceil(t_end / dt - 1e-9)))
    n1 = chain.n_beads + 1
    if record.interval is None:
        every = max(1, int(math.ceil(n_steps / max(1, _MAX_RECORD // n1))))
    else:
        every = max(1, int(round(record.interval / dt)))
    n_steps = every * int(math.ceil(n_steps / every))
    err = _record_error(n_steps // every + 1, n1, True, record.max_bytes, every * dt)
    if err is not None:
        raise err
    return dt, n_steps, every, period, force_scale


def _simulate_dissipative(chain, exc, law, drag, *, t_end, dt, method, steps_per_period,
                          record, refinement, observers):  # fmt: skip
    """simulate() with a dissipative law, drag or a piston (see its ``damping``)."""
    from . import dissipative as dis

    dt, n_steps, every, period, force_scale = _dissipative_grid(
        chain, exc, law, drag, t_end=t_end, dt=dt, method=method,
        steps_per_period=steps_per_period, record=record, observers=observers,
    )  # fmt: skip
    ref = dis.DEFAULT_REFINE if refinement.events is None else refinement.events
    out = dis.run_dissipative(
        chain, law, drag, exc, dt=dt, n_steps=n_steps, every=every, period=period,
        record_velocities=True, refine=int(ref), event_speed=refinement.event_speed,
        force_scale=force_scale,
    )  # fmt: skip
    ns = out["u"].shape[0]
    E = out["energy"]
    drift = float(np.max(np.abs(E - E[0])) / out["scale"]) if out["scale"] > 0 else 0.0
    es = refinement.event_speed
    params = {}
    if exc.prescribed:  # the piston's velocity, its work by the end and its front force
        params.update(excitation=exc.name, piston_velocity=exc.velocity)
        params.update(piston_work_J=out["piston_work"], front_force_estimate_N=force_scale)
    params.update({
        "t_end_s": n_steps * dt,
        "sample_interval_s": every * dt,
        "steps_per_period": steps_per_period,
        "event_refinement": int(ref),
        "event_speed_m_per_s": 1e-3 * exc.velocity if es is None else float(es),
        "mapped_time_after_closing_s": dis.DEFAULT_TAU_PERIODS * period,
        **out["counters"],
        "contact_law": str(law),
        "drag_kg_per_s": drag,
        "drag_dissipated_J": out["drag_J"],
    })  # fmt: skip
    return SimulationResult(
        chain=chain, t=np.arange(ns) * (every * dt), u=out["u"], v=out["v"], energy=E,
        energy_drift=drift, energy_scale=out["scale"], dt=float(dt), n_steps=n_steps,
        method="rk4", velocity=exc.velocity, kick=exc.name, static=out["static"],
        wall_time=out["wall_time"], parameters=params, contact_law=law, drag=drag,
        dissipated=out["dissipated"], dissipated_contacts=out["per_contact"],
        law_parameters=(out["p1"], out["p2"]),
    )  # fmt: skip
