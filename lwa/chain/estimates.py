"""Estimates of a run from the chain and its excitation, before integrating: the impact
force, the shortest contact period, the automatic time step, the default duration and
the pulse's arrival at a bead (:func:`lwa.chain.simulate` uses them).

Each takes ``(chain, excitation)``: an :class:`lwa.chain.Excitation` or a velocity > 0
(m/s), which means ``Striker(velocity)`` (:func:`lwa.chain.excitations.as_excitation`).

Examples
--------
>>> from lwa.chain import BeadKick, hertz_chain
>>> from lwa.chain.estimates import default_t_end, estimate_peak_force
>>> ch = hertz_chain("steel", beads=20)
>>> estimate_peak_force(ch, 1.0) > estimate_peak_force(ch, BeadKick(0.5))
True
>>> 0 < default_t_end(ch, 1.0) < 1e-3
True
"""

from __future__ import annotations

import math

import numpy as np

from .excitations import as_excitation
from .lattice import Chain
from .methods import METHODS, method_coefficients
from .statics import static_state

__all__ = [
    "DEFAULT_STEPS_PER_PERIOD",
    "estimate_peak_force",
    "shortest_period",
    "auto_timestep",
    "default_t_end",
    "arrival_estimate",
]

#: Default number of time steps per shortest linearised contact period, per method: each
#: method's default run stays within the default ``energy_tolerance = 1e-6``. Largest
#: relative energy drift over seven runs (steel, 40 beads, at 1 and 5 m/s; steel:PTFE 1:1,
#: 80 beads; steel:PTFE 2:1, 60 beads, no gravity; bronze:glass, steel:rubber and
#: steel:nylon 1:1, 40 beads; striker, wall, gravity otherwise): bm4 at 60 3.4e-9; verlet
#: at 600 4.4e-6 (exceeded it), at 1500 7.3e-7; yoshida4 at 120 1.3e-6 (exceeded it), at
#: 150 2.0e-7.
DEFAULT_STEPS_PER_PERIOD = {"verlet": 1500, "yoshida4": 150, "bm4": 60}


def estimate_peak_force(chain: Chain, excitation) -> float:
    """Peak force of the first two-body impact (N), Hertz impact theory.

    Energy balance for the kicked particle of mass ``m_a`` hitting its
    neighbour ``m_b`` through contact ``A``: ``mu v^2 / 2 = A delta^(k+1)/(k+1)``
    with ``mu = m_a m_b/(m_a+m_b)``, so ``F = A delta_max^k``.

    Parameters
    ----------
    chain : Chain
    excitation : Excitation or float
        The excitation, or an impact velocity > 0 (m/s) of the striker.
    """
    exc = as_excitation(chain, excitation)
    v = exc.velocity
    i = exc.particle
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


def shortest_period(chain: Chain, excitation) -> float:
    """Shortest linearised contact period ``T_min = 2 pi / max_c omega_c`` (s).

    ``omega_c = sqrt(dF/ddelta / mu_c)`` (``mu_c`` the reduced mass of the two
    particles, the bead mass for the wall contact) evaluated at the force
    ``2 F_impact + W_max``: twice the Hertz impact estimate of
    :func:`estimate_peak_force` (covering the doubling at the wall) plus the
    largest static load.
    """
    f = 2.0 * estimate_peak_force(chain, excitation) + float(np.max(static_state(chain).forces))
    w = float(np.max(_linear_frequencies(chain, f)))
    if not (w > 0 and math.isfinite(w)):
        raise ValueError("cannot estimate a time step: no loaded contact; give dt explicitly")
    return 2 * math.pi / w


def auto_timestep(
    chain: Chain,
    excitation,
    *,
    method: str = "bm4",
    steps_per_period: float | None = None,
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
    return shortest_period(chain, excitation) / spp


def _travel_terms(chain: Chain, excitation, contacts: slice) -> np.ndarray:
    """``sqrt(m_c / k_c)`` (s) of the loaded contacts in ``contacts`` (1-based, upper
    bound exclusive), ``k_c`` linearised at half the impact force plus the largest
    static load, ``m_c`` the mean mass of the two beads."""
    f = 0.5 * estimate_peak_force(chain, excitation)
    f += float(np.max(static_state(chain).forces))
    k = chain.exponent
    A = chain.stiffness[contacts]
    m = 0.5 * (chain.masses[1:] + np.concatenate([chain.masses[2:], chain.masses[-1:]]))
    m = m[: A.size]
    ok = A > 0
    klin = k * A[ok] ** (1 / k) * f ** ((k - 1) / k)
    return np.sqrt(m[ok] / klin)


def default_t_end(chain: Chain, excitation) -> float:
    """Default duration (s): about 1.6 times the time the pulse needs to reach the wall.

    Estimated as ``2 sum_c sqrt(m_c / k_c)`` with ``k_c`` the linearised
    stiffness of contact c at half the impact force (a travel time of
    roughly 0.8 of the true one for Hertz chains), so the record shows the
    incident pulse at every bead and the reflection from the wall.
    """
    return float(2.0 * np.sum(_travel_terms(chain, excitation, slice(1, None))))


def arrival_estimate(chain: Chain, excitation, bead: int) -> float:
    """Rough time (s) for the pulse to reach ``bead``: the part of :func:`default_t_end`'s
    sum over the contacts above the bead, ``sum_{c <= bead} sqrt(m_c / k_c)``.

    The true arrival is 1.1-1.9 times this on the paper's and the theory's chains; it
    sizes the record of a run with :class:`lwa.chain.StopAtBead`.
    """
    return float(np.sum(_travel_terms(chain, excitation, slice(1, bead + 1))))
