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

__all__ = ["front_state", "front_scales"]

#: Force of the linearised time-step estimate, in units of the front force F_f (the
#: overshoot behind an oscillatory front stays below it).
_PERIOD_FORCE = 2.0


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
    from .excitations import Piston

    if not isinstance(chain, Chain):
        raise ValueError(
            f"chain={chain!r} is not allowed; give a lwa.chain.Chain (hertz_chain or "
            "nondimensional_chain)"
        )
    piston = Piston(velocity)  # checks the velocity
    piston.check(chain)  # and the contact the piston pushes through
    v = piston.velocity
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


def front_scales(chain: Chain, excitation) -> tuple[float, float, float]:
    """``(period, t_end, force)`` of a run driven by ``excitation`` (a Piston): the
    shortest linearised contact period at :data:`_PERIOD_FORCE` times the front force
    (s), the time the steady front needs to cross the chain, ``n / c_b`` (s, the default
    duration), and the front force ``F_f`` (N, the scale of the event location)."""
    F, c = front_state(chain, excitation.velocity)
    return _period(chain, _PERIOD_FORCE * F), chain.n_beads / c, F
