"""The critical damping of a steady shock: derived (:mod:`lwa.exact.shock`) against the
transition measured in piston-driven discrete chains (:mod:`lwa.measure.shock`).

A non-dimensional chain (unit stiffness, masses ``(1, omega)`` per cell, bead 1 of mass
1) is driven by a piston at ``velocity`` (:class:`lwa.chain.Piston`)
with a damping law whose linearised damping behind the shock is ``g``
(:func:`lwa.exact.shock.law_parameter`); the front is measured at one contact. The
problem is scale-free at fixed ``g`` for the dashpot, viscoelastic and Hunt-Crossley
laws (``r -> R r``, ``t -> R^(-(k-1)/2) t`` maps the runs of two piston speeds onto
each other), so ``velocity`` only sets the units. The measured critical ``g`` is the
midpoint of the final bisection bracket of :func:`lwa.measure.shock.bisect_transition`
on "the oscillation count is not zero".

Results and the discussion: docs/dissipation_theory.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..validate import check_count

__all__ = ["ShockTransition", "piston_front", "measured_critical_g"]

#: Defaults of the measurement (docs/dissipation_theory.md): chain length, contact,
#: samples per contact of front travel.
DEFAULT_BEADS = 120
DEFAULT_CONTACT = 40
SAMPLES_PER_CONTACT = 50


@dataclass(frozen=True)
class ShockTransition:
    """The measured and derived critical ``g`` of one chain and law.

    Attributes
    ----------
    k, omega : float
        Contact exponent and mass ratio.
    law : str
        Damping law.
    measured : float
        Midpoint of the final bracket (g).
    resolution : float
        Half-width of the final bracket (g).
    lattice, longwave : float
        :func:`lwa.exact.shock.critical_g` by the lattice roots and the long-wave form.
    contact, beads : int
        Where and on how long a chain it was measured.
    threshold : float
        Threshold of the oscillation count.
    """

    k: float
    omega: float
    law: str
    measured: float
    resolution: float
    lattice: float
    longwave: float
    contact: int
    beads: int
    threshold: float

    @property
    def lattice_difference(self) -> float:
        """``lattice / measured - 1``."""
        return self.lattice / self.measured - 1.0

    @property
    def longwave_difference(self) -> float:
        """``longwave / measured - 1``."""
        return self.longwave / self.measured - 1.0


def piston_front(k, g, *, omega=1.0, law="dashpot", velocity=0.1, beads=DEFAULT_BEADS,
                 contact=DEFAULT_CONTACT, threshold=None, steps_per_period=None,
                 masses=None):  # fmt: skip
    """Drive a non-dimensional chain with a piston and measure the front at ``contact``.

    The run lasts until the front is 5 contacts from the free end
    (``(beads - 5) / c``), sampled ``SAMPLES_PER_CONTACT`` times per contact of front
    travel.

    Parameters
    ----------
    k : float
        Contact exponent, > 1.
    g : float
        Linearised damping behind the front, ``gamma_eff c / kappa``, > 0
        (:func:`lwa.exact.shock.law_parameter`).
    omega : float
        Mass ratio of the 1:1 dimer ``(1, omega)`` (1: the monomer).
    law : {"dashpot", "viscoelastic", "hunt-crossley"}
        Damping law.
    velocity : float
        Piston speed (non-dimensional); sets the units only (module docstring).
    beads : int
        Beads of the chain; whole cells of the reduced cell
        (:meth:`lwa.cell.Cell.reduced`: ``(1, 1)`` is the monomer).
    contact : int
        The contact measured (:func:`lwa.measure.shock.measure_front`).
    threshold : float or None
        Threshold of the oscillation count (None: ``DEFAULT_THRESHOLD``).
    steps_per_period : int or None
        Of the integrator (:func:`lwa.chain.simulate`).
    masses : sequence of float or None
        The cell (bead 1 first; e.g. ``(1, 1, 0.5)``) in place of ``(1, omega)``,
        reduced to its shortest period; giving it with ``omega != 1`` is refused.

    Returns
    -------
    tuple
        ``(FrontMeasure, SimulationResult)``.
    """
    from ..chain import Piston, Record, nondimensional_chain, simulate
    from ..exact.shock import law_parameter, shock_state
    from ..measure.shock import DEFAULT_THRESHOLD, measure_front

    masses = _cell(omega, masses)
    beads = check_count(beads, "beads", minimum=len(masses))
    if beads % len(masses):
        raise ValueError(
            f"beads={beads!r} is not allowed for a cell of {len(masses)} beads: give whole "
            "cells (the measure's Rankine-Hugoniot reference is the whole chain's mean mass)"
        )
    st = shock_state(velocity, k=k, masses=masses)
    p = law_parameter(law, g, velocity, k=k, masses=masses)
    key = {"dashpot": "gamma", "viscoelastic": "tau", "hunt-crossley": "alpha"}[law]
    ch = nondimensional_chain(masses, beads=beads, k=k, striker_mass=1.0)
    res = simulate(
        ch, Piston(velocity), damping=f"{law}:{key}={p!r}", t_end=(beads - 5) / st.speed,
        record=Record(interval=1.0 / (SAMPLES_PER_CONTACT * st.speed)),
        steps_per_period=steps_per_period, progress=False,
    )  # fmt: skip
    th = DEFAULT_THRESHOLD if threshold is None else threshold
    return measure_front(res, contact, th), res


def _cell(omega, masses):
    """The chain's cell, reduced to its shortest period (:meth:`lwa.cell.Cell.reduced`)."""
    from ..cell import Cell

    if masses is None:
        return (1.0,) if omega == 1.0 else (1.0, float(omega))
    if omega != 1.0:
        raise ValueError(f"omega={omega!r} with masses={masses!r} is not allowed; give one")
    if isinstance(masses, (str, bytes)) or not hasattr(masses, "__len__"):
        raise ValueError(f"masses={masses!r} is not allowed; give a sequence of masses > 0")
    return Cell(tuple(float(m) for m in masses)).reduced().masses


def measured_critical_g(k, *, omega=1.0, law="dashpot", beads=DEFAULT_BEADS,
                        contact=DEFAULT_CONTACT, threshold=None, resolution=2e-3, lo=None,
                        hi=None, velocity=0.1, masses=None):  # fmt: skip
    """Bisect the ``g`` at which the front at ``contact`` stops oscillating.

    Parameters
    ----------
    k : float
        Contact exponent, > 1.
    omega, law, beads, contact, velocity
        As for :func:`piston_front`.
    threshold : float or None
        Threshold of the oscillation count (None: ``DEFAULT_THRESHOLD``).
    resolution : float
        The final bracket's width in g, > 0.
    lo, hi : float or None
        The bracket in g; default ``0.3`` and ``2`` times the larger derived value.
    masses : sequence of float or None
        The cell in place of ``(1, omega)`` (:func:`piston_front`); the derived values
        are then those of :func:`lwa.exact.shock.cell_critical_g` (``omega`` reported
        as nan).

    Returns
    -------
    ShockTransition
    """
    from ..exact.shock import cell_critical_g, critical_g
    from ..measure.shock import DEFAULT_THRESHOLD, bisect_transition

    if masses is None:
        lat, lw = critical_g(omega, k, "lattice"), critical_g(omega, k, "longwave")
    else:
        cell = _cell(omega, masses)
        lat = cell_critical_g(cell, k, "lattice")
        lw = cell_critical_g(cell, k, "longwave", law)
    th = DEFAULT_THRESHOLD if threshold is None else threshold
    lo = 0.3 * max(lat, lw) if lo is None else lo
    hi = 2.0 * max(lat, lw) if hi is None else hi

    def oscillates(g):
        m, _ = piston_front(k, g, omega=omega, law=law, velocity=velocity, beads=beads,
                            contact=contact, threshold=th, masses=masses)  # fmt: skip
        return m.oscillations > 0

    a, b = bisect_transition(oscillates, lo, hi, resolution)
    g = 0.5 * (a + b)
    if not math.isfinite(g):
        raise ValueError(f"no transition found in [{lo}, {hi}]")
    return ShockTransition(
        k=float(k), omega=float(omega) if masses is None else math.nan, law=law,
        measured=g, resolution=0.5 * (b - a),
        lattice=lat, longwave=lw, contact=int(contact), beads=int(beads), threshold=th,
    )  # fmt: skip
