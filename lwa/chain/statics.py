"""Static equilibrium of the chain under gravity and precompression.

The paper (section "Numerical simulations") solves the statics bottom-up.
Its eq. (staticsetup) writes the wall force as ``F_2 = m_n A_{n,n+1}
(u_n - u_{n+1})^{3/2}``; the factor ``m_n`` is a typo: ``A (delta)^{3/2}``
is already a force (N), ``m_n A delta^{3/2}`` would be kg N, and the paper's
own eq. (equilib) drops it. We use the physically right statics:

* the contact below bead ``j`` (contact ``c = j``, between bead ``j`` and
  ``j+1``, or the wall for ``j = n``) carries the load
  ``W_j = F_0 + g sum_{i=1}^{j} m_i`` (precompression ``F_0`` plus the weight
  of beads ``1..j``),
* its overlap is ``delta_j = (W_j / A_j)^{1/k}``,
* displacements follow bottom-up: ``u_n = delta_n`` (wall at ``u_{n+1} = 0``),
  ``u_j = u_{j+1} + delta_j`` (eq. (equilib) with the correct load).

The striker (particle 0) is placed just touching bead 1 (zero overlap,
``u_0 = u_1``): it is not part of the static load, it arrives with its impact
velocity. Without a wall there is no static compression (the chain falls
freely, which does not change the relative motion), so all overlaps are 0.

Examples
--------
>>> from lwa.chain import hertz_chain, static_state
>>> st = static_state(hertz_chain("steel", beads=10))
>>> round(float(st.forces[10] / (10 * 0.45e-3 * 9.80665)), 12)   # wall carries 10 weights
1.0
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .lattice import Chain

__all__ = [
    "StaticState",
    "static_state",
    "static_residual",
    "contact_forces_numpy",
    "potential_energy_numpy",
]


def contact_forces_numpy(u: np.ndarray, A: np.ndarray, k: float, wall: bool = True) -> np.ndarray:
    """Contact forces F_c = A_c max(u_c - u_{c+1}, 0)^k (N) for ``u`` of shape (..., n+1).

    Plain numpy (no numba); ``u_{n+1} = 0`` is the wall (``A_n = 0`` without one, so
    ``wall`` is not needed and kept for compatibility).
    """
    u = np.asarray(u, float)
    lower = np.concatenate([u[..., 1:], np.zeros(u.shape[:-1] + (1,))], axis=-1)
    d = np.maximum(u - lower, 0.0)
    return A * d**k


def potential_energy_numpy(u: np.ndarray, A: np.ndarray, k: float) -> np.ndarray:
    """Elastic energy sum_c A_c delta_c^(k+1)/(k+1) (J), plain numpy."""
    u = np.asarray(u, float)
    lower = np.concatenate([u[..., 1:], np.zeros(u.shape[:-1] + (1,))], axis=-1)
    d = np.maximum(u - lower, 0.0)
    return np.sum(A * d ** (k + 1) / (k + 1), axis=-1)


@dataclass(frozen=True)
class StaticState:
    """Static equilibrium of a chain.

    Attributes
    ----------
    displacements : ndarray, shape (n+1,)
        Equilibrium displacements u_j (m, towards the wall); ``u_0 = u_1``.
    overlaps : ndarray, shape (n+1,)
        Static overlap of contact c (m); ``overlaps[0] = 0`` (striker).
    forces : ndarray, shape (n+1,)
        Static contact forces W_c (N); ``forces[n]`` is the wall force.
    """

    displacements: np.ndarray
    overlaps: np.ndarray
    forces: np.ndarray


def static_state(chain: Chain) -> StaticState:
    """Solve the statics bottom-up (see module docstring for the equations).

    Parameters
    ----------
    chain : Chain

    Returns
    -------
    StaticState
    """
    n = chain.n_beads
    k = chain.exponent
    loads = np.zeros(n + 1)
    if chain.wall:
        f = chain.external_forces
        f[0] = 0.0  # the striker is not resting on the chain
        loads[1:] = np.cumsum(f[1:])
    A = chain.stiffness
    overlaps = np.zeros(n + 1)
    nz = loads > 0
    if np.any(nz & (A <= 0)):
        raise ValueError("a loaded contact has zero stiffness; cannot solve the statics")
    overlaps[nz] = (loads[nz] / A[nz]) ** (1.0 / k)
    u = np.zeros(n + 1)
    u[n] = overlaps[n]
    for j in range(n - 1, 0, -1):
        u[j] = u[j + 1] + overlaps[j]
    u[0] = u[1]
    return StaticState(displacements=u, overlaps=overlaps, forces=loads)


def static_residual(chain: Chain, displacements: np.ndarray) -> np.ndarray:
    """Net force on every particle (N) at the given displacements.

    Zero (to rounding) for beads 1..n at :func:`static_state`; the striker's
    entry is its weight (it is in flight).
    """
    F = contact_forces_numpy(
        np.asarray(displacements, float), chain.stiffness, chain.exponent, chain.wall
    )
    net = chain.external_forces.copy()
    net[1:] += F[:-1]
    net -= F
    return net
