"""How fast the 1:1 dimer's pulse radiates near the monomer: the tangent chain about the
monomer's exact wave.

:mod:`lwa.exact.radiation` expands the dimer's pulse about the exact wave of an
anti-resonance ``eps_n``. The monomer (``eps = 1``) carries an exact localized wave as
well (:mod:`lwa.exact.monomer`), so the same expansion holds about it: at light mass
``eps = 1 + d`` (light/heavy, ``d < 0``) the odd beads' change of mass ``d`` forces the
chain linearized about the monomer's wave, and the tail it leaves behind (every bead at
a constant velocity, ``d v_H`` and ``d v_L`` with ``v_H + v_L = 0``) takes the energy
``d^2 e_2`` per cell, ``e_2 = (v_H^2 + v_L^2)/2``. Hence, as there,

    decay_per_100 = 1 - exp(-C_0 d^2),   C_0 = 50 e_2 / ((k+1) E),

the fraction of the peak strain lost per 100 beads, second order in ``d`` and with
nothing measured from the chain. The tangent chain, its integration and the tail's
read-out are those of :mod:`lwa.exact.radiation` (its ``CHAIN_BEADS``, ``START``,
``RTOL``, ``TAIL_BEADS``); the monomer's wave is :func:`lwa.exact.monomer_wave` at
lattice speed 1. This is the extended regime of :mod:`lwa.models.branch` (the light bead
not slaved), where :func:`lwa.exact.radiation.radiation_rate` has no anchor.

Measured (k = 3/2; docs/dissipation_theory.md): ``C_0 = 0.0016`` (tail velocities
``+-0.0151 d``), a decay of 1.6e-5 per 100 beads at omega = 0.9 where the undamped chain
loses 2.8e-2; the chain's ``-ln(1 - decay)/d^2`` is 1.3-2.9 for omega = 0.98-0.9 and
does not tend to ``C_0``. At k = 3/2 the tail's velocities are not what drains the
kicked pulse near the monomer: the overlap its contacts keep behind the pulse is
(:func:`lwa.exact.pulse_core.core_decay`, its ``|d|^(k+1)`` term: -20 % of the chain at
omega = 0.8-0.95; its ``-ln(1 - decay)/d^2`` grows like ``|d|^(k-1)``, 2.24x from
``|d|`` = 0.02 to 0.1, as the chain's 1.3 -> 2.9).
:func:`lwa.compare.damped.theory_radiation` uses both (``core_decay``) where the
nearest exact wave is the monomer. At k = 2 and 5/2 the first-order tail is 44-51x
larger (``v_H = -v_L = 0.663`` and ``0.775`` per unit ``d``) and this prediction alone
is within 5-34 % of the chain for omega = 0.8-0.95 (docs/pulse_models.md, "Radiation
rate"); the ``core`` model's ``decay_per_100`` about the monomer is it plus the overlap
term (:mod:`lwa.models.core`).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..validate import check_k, check_positive

__all__ = ["monomer_tail_response", "near_monomer_decay"]


def _response(k: float):
    from . import radiation as rad
    from .monomer import monomer_wave

    w = monomer_wave(k, convergence=False)
    x, s = np.asarray(w.xi, float), np.asarray(w.strain, float)
    v, light = rad._tangent_chain(k, 1.0, x, s)
    lo, hi = rad.TAIL_BEADS
    seg = np.arange(lo, hi)
    vh, vl = v[seg[~light[seg]]], v[seg[light[seg]]]
    v_h, v_l = float(np.mean(vh)), float(np.mean(vl))
    spread = max(np.ptp(vl) / abs(v_l), np.ptp(vh) / abs(v_h))
    e2 = 0.5 * (v_h**2 + v_l**2)
    E = rad.wave_energy(k, 1.0, x, s)
    return rad.TailResponse(
        k=k,
        epsilon=1.0,
        n=0,
        energy=E,
        tail_energy=e2,
        v_heavy=v_h,
        v_light=v_l,
        coefficient=50.0 * e2 / ((k + 1) * E),
        peak_strain=float(np.max(s)),
        spread=float(spread),
        residual=float(w.residual),
    )


def monomer_tail_response(k: float):
    """The tangent chain's tail about the monomer's exact wave (``eps_n = 1``).

    Parameters
    ----------
    k : float
        Contact exponent, > 1.

    Returns
    -------
    lwa.exact.radiation.TailResponse
        With ``epsilon = 1`` and ``n = 0``; its ``coefficient`` is ``C_0`` and its
        :meth:`~lwa.exact.radiation.TailResponse.decay_per_100` the predicted decay.
        Disk-cached as the anti-resonances' responses are (~5-20 s cold).
    """
    return _monomer_memo(check_k(k))


@lru_cache(maxsize=8)
def _monomer_memo(k):  # k checked by monomer_tail_response
    from . import radiation as rad

    key = f"tail response about the monomer k={k!r}"
    return rad._cached(key, lambda: _response(k), lambda e: rad.TailResponse(**e))


def near_monomer_decay(k: float, omega: float) -> float:
    """Predicted fraction of the pulse's peak strain lost per 100 beads near the monomer.

    ``1 - exp(-C_0 (eps - 1)^2)``, ``eps = min(omega, 1/omega)`` (module docstring).

    Parameters
    ----------
    k : float
        Contact exponent, > 1.
    omega : float
        Mass ratio of the 1:1 dimer, > 0.

    Returns
    -------
    float
        ``decay_per_100`` (0 at the monomer).
    """
    k = check_k(k)
    omega = check_positive(omega, "omega", "a mass ratio > 0")
    eps = min(omega, 1.0 / omega)
    if eps == 1.0:
        return 0.0
    return float(-math.expm1(-monomer_tail_response(k).coefficient * (eps - 1.0) ** 2))
