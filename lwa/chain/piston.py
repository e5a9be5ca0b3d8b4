"""A piston at constant velocity driving bead 1 (:class:`lwa.chain.Piston`): steady shocks.

Particle 0 (the striker slot) becomes a piston of infinite mass: it moves at the
prescribed velocity ``V`` from the start, ``u_0(t) = u_0(0) + V t`` (``u_0(0)`` just
touching bead 1), and is never accelerated by the force of contact 0 (nor by drag or
gravity). Bead 1 and the rest of the chain start at rest in their static state. The
run uses the fourth-order Runge-Kutta integrator of :mod:`lwa.chain.dissipative` with
any contact law of :mod:`lwa.chain.contacts` (elastic included) and drag.

Energy: the piston's work ``W_p = int F_0 V dt`` (J; ``F_0`` the total force of contact
0) is integrated with the motion, so ``result.energy`` is kinetic + elastic - external
work potential + dissipated energy - W_p of the beads 1..n, constant to the integrator's
accuracy; ``energy_drift`` is its largest excursion over ``energy_scale``, the larger of
the beads' initial energy and the piston's largest work over the record (the initial
energy of a chain at rest without gravity is zero). ``result.parameters["piston_work_J"]``
is ``W_p`` at the end of the run.

The steady state behind the shock (used here only to size the time step, the event
thresholds and the default duration): every bead moves at ``V`` and every contact c
carries the same force ``F_f``, so the mass swept per unit time and the overlaps give

    F_f = (M V^2 / <A_c^(-1/k)>)^(k/(k+1)),   c_b = V / <(F_f / A_c)^(1/k)>,

with ``M`` the mean bead mass, ``<.>`` the mean over the contacts of the chain and
``c_b`` the front speed in beads per unit time (for unit stiffness,
:func:`lwa.exact.shock.shock_state`'s ``r_f^k`` and ``c``).

Examples
--------
>>> from lwa.chain import nondimensional_chain
>>> from lwa.chain import Piston, simulate
>>> ch = nondimensional_chain(1.0, beads=20, k=1.5, striker_mass=1.0)
>>> r = simulate(ch, Piston(0.1), damping="dashpot:gamma=0.1", t_end=40.0)
>>> bool(abs(r.u[-1, 0] - 0.1 * r.t[-1]) < 1e-12), r.energy_drift < 1e-8
(True, True)
"""

from __future__ import annotations

import math

import numpy as np

from .lattice import Chain

__all__ = ["run_piston", "front_state"]

#: Force of the linearised time-step estimate, in units of the front force F_f (the
#: overshoot behind an oscillatory front stays below it).
_PERIOD_FORCE = 2.0


def _check_velocity(velocity) -> float:
    if isinstance(velocity, bool) or not (
        isinstance(velocity, (int, float, np.floating)) and math.isfinite(velocity) and velocity > 0
    ):
        raise ValueError(
            f"velocity={velocity!r} is not allowed; the piston velocity must be finite and "
            "> 0 (m/s)"
        )
    return float(velocity)


def _check_chain(chain) -> Chain:
    if not isinstance(chain, Chain):
        raise ValueError(
            f"chain={chain!r} is not allowed; give a lwa.chain.Chain (hertz_chain or "
            "nondimensional_chain)"
        )
    if not chain.stiffness[0] > 0:
        raise ValueError(
            "the chain has no contact between particle 0 and bead 1 (stiffness[0] = 0): the "
            "piston pushes bead 1 through it; build the chain with a striker "
            "(nondimensional_chain(..., striker_mass=1.0), hertz_chain(..., striker=...)), "
            "whose mass the piston ignores"
        )
    return chain


def front_state(chain: Chain, velocity: float) -> tuple[float, float]:
    """``(F_f, c_b)``: the force behind a steady shock and its speed (module docstring).

    ``F_f`` in the chain's force unit (N), ``c_b`` in beads per unit time (1/s); the
    contacts are those between beads and the piston's (the wall's not counted).

    Examples
    --------
    >>> from lwa.chain import nondimensional_chain
    >>> ch = nondimensional_chain(1.0, beads=10, k=1.5, striker_mass=1.0)
    >>> F, c = front_state(ch, 0.1)
    >>> round(F ** (1 / 1.5) * c, 12)  # v_p = c r_f
    0.1
    """
    v = _check_velocity(velocity)
    _check_chain(chain)
    k = chain.exponent
    A = chain.stiffness[:-1]
    A = A[A > 0]
    M = float(np.mean(chain.masses[1:]))
    F = (M * v * v / float(np.mean(A ** (-1.0 / k)))) ** (k / (k + 1.0))
    c = v / float(np.mean((F / A) ** (1.0 / k)))
    return F, c


def _period(chain: Chain, force: float) -> float:
    """Shortest linearised contact period at ``force`` (s): the piston's contact with the
    bead mass (the piston does not move back), the others with the reduced mass."""
    k = chain.exponent
    A = chain.stiffness
    m = chain.masses
    mu = m.copy()
    mu[:-1] = m[:-1] * m[1:] / (m[:-1] + m[1:])
    mu[0] = m[1]
    ok = A > 0
    klin = k * A[ok] ** (1.0 / k) * force ** ((k - 1.0) / k)
    return 2.0 * math.pi / float(np.max(np.sqrt(klin / mu[ok])))


def _grid(chain, v, t_end, dt, steps_per_period, sample_interval):
    """(dt, n_steps, every, period, F_f) of a piston run, inputs checked."""
    from .dissipative import DEFAULT_STEPS_PER_PERIOD

    F, c = front_state(chain, v)
    period = _period(chain, _PERIOD_FORCE * F)
    if dt is None:
        spp = DEFAULT_STEPS_PER_PERIOD if steps_per_period is None else steps_per_period
        if isinstance(spp, bool) or not (isinstance(spp, (int, float)) and spp > 0):
            raise ValueError(f"steps_per_period={steps_per_period!r} is not allowed; give > 0")
        dt = period / spp
    elif isinstance(dt, bool) or not (
        isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0
    ):
        raise ValueError(f"dt={dt!r} is not allowed; the time step must be > 0 (s)")
    if t_end is None:
        t_end = chain.n_beads / c
    elif isinstance(t_end, bool) or not (
        isinstance(t_end, (int, float)) and math.isfinite(t_end) and t_end > 0
    ):
        raise ValueError(f"t_end={t_end!r} is not allowed; the duration must be > 0 (s)")
    n_steps = max(1, int(math.ceil(t_end / dt - 1e-9)))
    if sample_interval is None:
        every = max(1, int(math.ceil(n_steps / max(1, 4_000_000 // (chain.n_beads + 1)))))
    elif isinstance(sample_interval, bool) or not (
        isinstance(sample_interval, (int, float))
        and math.isfinite(sample_interval)
        and sample_interval > 0
    ):
        raise ValueError(f"sample_interval={sample_interval!r} is not allowed; it must be > 0 (s)")
    else:
        every = max(1, int(round(sample_interval / dt)))
    n_steps = every * int(math.ceil(n_steps / every))
    return float(dt), n_steps, every, period, F


def run_piston(chain: Chain, excitation, law, drag: float, *, t_end, dt, steps_per_period,
               record, refinement):  # fmt: skip
    """:func:`lwa.chain.simulate` for a :class:`lwa.chain.Piston` (module docstring).

    ``law`` a parsed :class:`lwa.chain.contacts.ContactLaw` (elastic included), ``drag``
    the beads' on-site drag (kg/s; the piston feels none). Defaults: ``t_end`` the time
    the steady front needs to cross the chain, ``n / c_b`` (:func:`front_state`); ``dt``
    the shortest linearised contact period at twice the front force over
    ``steps_per_period`` (default :data:`lwa.chain.dissipative.DEFAULT_STEPS_PER_PERIOD`);
    samples every ``record.interval`` (default every step, coarsened to about 4e6 numbers
    per array). Returns a SimulationResult with ``kick == "piston"``, ``velocity == V``;
    column 0 of ``u``, ``v`` is the piston.
    """
    from . import dissipative as dis
    from .io import SimulationResult

    v0 = excitation.velocity
    _check_chain(chain)
    dt, n_steps, every, period, F = _grid(chain, v0, t_end, dt, steps_per_period, record.interval)
    ref = dis.DEFAULT_REFINE if refinement.events is None else refinement.events
    event_speed = refinement.event_speed
    out = dis.run_dissipative(
        chain, law, float(drag), excitation, dt=dt, n_steps=n_steps, every=every,
        period=period, record_velocities=True, refine=int(ref), event_speed=event_speed,
        force_scale=F,
    )  # fmt: skip
    E = out["energy"]
    drift = float(np.max(np.abs(E - E[0])) / out["scale"]) if out["scale"] > 0 else 0.0
    params = {
        "excitation": "piston",
        "piston_velocity": v0,
        "piston_work_J": out["piston_work"],
        "front_force_estimate_N": F,
        "t_end_s": n_steps * dt,
        "sample_interval_s": every * dt,
        "steps_per_period": steps_per_period,
        "event_refinement": int(ref),
        "event_speed_m_per_s": 1e-3 * v0 if event_speed is None else float(event_speed),
        "mapped_time_after_closing_s": dis.DEFAULT_TAU_PERIODS * period,
        **out["counters"],
        "contact_law": str(law),
        "drag_kg_per_s": float(drag),
        "drag_dissipated_J": out["drag_J"],
    }
    res = SimulationResult(
        chain=chain, t=np.arange(out["u"].shape[0]) * (every * dt), u=out["u"], v=out["v"],
        energy=E, energy_drift=drift, energy_scale=out["scale"], dt=dt, n_steps=n_steps,
        method="rk4", velocity=v0, kick="piston", static=out["static"],
        wall_time=out["wall_time"], parameters=params, contact_law=law, drag=float(drag),
        dissipated=out["dissipated"], dissipated_contacts=out["per_contact"],
        law_parameters=(out["p1"], out["p2"]),
    )  # fmt: skip
    return res
