"""The damped pulse against the adiabatic attenuation law: ``lwa compare --damping``.

For each mass ratio, the non-dimensional chain of :func:`lwa.measure.pulse.measure_pulse`
(masses 1 and ``omega``, contact force ``delta^k``, unit stiffness, bead 1 kicked, no wall,
no gravity) is integrated with a dissipative contact law (:mod:`lwa.chain.contacts`) by
:func:`lwa.chain.simulate`. The peak dynamic sensor force of every bead is measured
(:func:`lwa.measure.sensors.peak_table`: the mean of the bead's two total contact forces,
elastic + damping, clipped at zero). The law (:func:`lwa.exact.attenuation.attenuation`)
starts from the simulated peak force at bead ``start`` and predicts the peak force at the
beads ``start + after``; the comparison gives the relative error
``(law - simulated) / simulated`` there.

Which travelling wave the law uses (``wave``): the exact one of :mod:`lwa.exact` where it
exists (the monomer, ``omega = 1``, and the dimers at an anti-resonance), else the
long-wave arch of the ``m1`` closure ("longwave"). See docs/dissipation_theory.md for
where the adiabatic law breaks (strong damping, the shelf behind the pulse, radiation).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..validate import check_k, check_positive

__all__ = ["DampedComparison", "compare_damped", "DEFAULT_AFTER", "DEFAULT_START"]

#: First bead of the comparison: the law starts from the simulated peak force there.
DEFAULT_START = 20
#: Beads after ``start`` at which the law is held against the chain.
DEFAULT_AFTER = (50, 130)
#: Anti-resonant mass ratios (k = 3/2) within which the exact dimer wave is used.
_EXACT_TOL = 1e-4


@dataclass
class DampedComparison:
    """Simulated against predicted peak sensor force of a damped pulse at one omega.

    Attributes
    ----------
    omega, k : float
        Mass ratio (bead 1 has mass 1) and contact exponent of the chain.
    damping : str
        The contact law, ``"LAW:PARAM=VALUE[,...]"`` (non-dimensional parameters).
    velocity : float
        Kick velocity of bead 1 (non-dimensional).
    beads : list of int
        ``start`` and the compared beads.
    simulated, predicted : list of float
        Peak dynamic sensor force at ``beads`` (non-dimensional: contact force
        ``delta^k`` with unit stiffness), from the chain and from the law (equal at
        ``start`` by construction).
    wave : str
        The travelling wave the law used: ``"exact monomer"``, ``"exact dimer"`` (an
        anti-resonance) or ``"long-wave m1 arch"``.
    dissipated_fraction : float
        Energy dissipated by the end of the run over the initial energy.
    energy_drift : float
        Closure of kinetic + elastic + dissipated energy against the initial energy.
    curve : dict
        The simulated peak force of every bead from ``start`` on (``beads``, ``force``)
        and the law on the beads of the start bead's type (``law_beads``, ``law_force``).
    """

    omega: float
    k: float
    damping: str
    velocity: float
    beads: list
    simulated: list
    predicted: list
    wave: str
    dissipated_fraction: float
    energy_drift: float
    curve: dict = field(repr=False, default_factory=dict)

    @property
    def errors(self) -> list:
        """Relative errors ``(predicted - simulated) / simulated`` at ``beads[1:]``."""
        return [(p - s) / s for s, p in zip(self.simulated[1:], self.predicted[1:])]

    @property
    def fall(self) -> float:
        """Fraction of the peak force lost between the first and the last compared bead."""
        return 1.0 - self.simulated[-1] / self.simulated[0]

    def to_dict(self) -> dict:
        """JSON-ready dict (the curve included)."""
        d = {f: getattr(self, f) for f in self.__dataclass_fields__}
        d["errors"] = self.errors
        d["fall"] = self.fall
        return d

    def plot(self, ax=None):
        """Simulated peak force of every bead (dots) and the law from ``start`` (line).

        Returns the axes.
        """
        from ..plots.compare import plot_damped

        return plot_damped(self, ax=ax)


def _wave_for(omega: float, k: float) -> str:
    """ "exact" where lwa.exact has the wave (monomer; dimer anti-resonances), else
    "longwave"."""
    if omega == 1.0:
        return "exact"
    from ..exact.attenuation import travelling_wave

    try:
        travelling_wave(omega, k, wave="exact")
    except ValueError:
        return "longwave"
    return "exact"


def _simulated_peaks(omega, k, damping, velocity, beads, start, cell):
    """Peak dynamic sensor force of beads ``start..beads-10`` of the damped chain."""
    from ..chain import BeadKick, nondimensional_chain, simulate
    from ..measure.pulse import cell_masses
    from ..measure.sensors import peak_table

    chain = nondimensional_chain(cell_masses(omega, cell), beads, k=k)
    res = simulate(chain, BeadKick(velocity), damping=damping, progress=False)
    tab = peak_table(res, range(start, beads - 9))
    return chain, res, [int(b) for b in tab["beads"]], [float(f) for f in tab["force"]]


def compare_damped(
    omega: float,
    k: float = 1.5,
    damping: str = "viscoelastic:tau=0.005",
    *,
    velocity: float = 1.0,
    beads: int = 160,
    start: int = DEFAULT_START,
    after=DEFAULT_AFTER,
    wave: str | None = None,
) -> DampedComparison:
    """Hold the adiabatic attenuation law against the damped 1:1 dimer (or monomer).

    Parameters
    ----------
    omega : float
        Mass of the even beads (bead 1 has mass 1), > 0; 1 is the monomer.
    k : float
        Contact exponent, > 1.
    damping : str or lwa.chain.contacts.ContactLaw
        A dissipative contact law with non-dimensional parameters (e.g.
        ``"viscoelastic:tau=0.005"``, ``"dashpot:gamma=0.01"``).
    velocity : float
        Kick velocity of bead 1 (> 0).
    beads : int
        Chain length; it must reach 10 beads past the last compared bead.
    start : int
        The bead the law starts from (>= 5).
    after : sequence of int
        Beads after ``start`` to compare (increasing, > 0).
    wave : {"exact", "longwave"}, optional
        The law's travelling wave (default: exact where it exists, see the module).

    Returns
    -------
    DampedComparison

    Examples
    --------
    >>> c = compare_damped(1.0, 1.5, "viscoelastic:tau=0.005", beads=80, after=(30,))
    >>> c.wave, abs(c.errors[0]) < 0.05
    ('exact monomer', True)
    """
    from ..chain.contacts import parse_contact_law
    from ..exact.attenuation import Damping, attenuation

    k = check_k(k)
    omega = check_positive(omega, "omega", "a finite mass ratio > 0")
    velocity = check_positive(velocity, "velocity", "a finite kick velocity > 0")
    law = parse_contact_law(damping)
    if law.elastic:
        raise ValueError(
            f"damping={damping!r} is elastic; give a dissipative law such as "
            "'viscoelastic:tau=0.005' (lwa.chain.contacts)"
        )
    if law.materials:
        raise ValueError(
            f"damping={damping!r} has per-material values; the non-dimensional chain has "
            "none: give one value"
        )
    after = [int(a) for a in np.atleast_1d(after)]
    if isinstance(start, bool) or int(start) != start or start < 5:
        raise ValueError(f"start={start!r} is not allowed; give an integer bead >= 5")
    if not after or any(a <= 0 for a in after) or sorted(set(after)) != after:
        raise ValueError(f"after={after!r} is not allowed; give increasing integers > 0")
    last = int(start) + after[-1]
    if isinstance(beads, bool) or int(beads) != beads or beads < last + 10:
        raise ValueError(
            f"beads={beads!r} is not allowed; the chain must reach bead {last + 10} "
            f"(10 beads past the last compared bead {last})"
        )
    if wave is None:
        wave = _wave_for(omega, k)
    elif wave not in ("exact", "longwave"):
        raise ValueError(f"wave={wave!r} is not allowed; use 'exact' or 'longwave'")
    _, res, bs, fs = _simulated_peaks(omega, k, law, velocity, int(beads), int(start), (1, 1))
    by = dict(zip(bs, fs))
    listed = [int(start)] + [int(start) + a for a in after]
    dmp = Damping.from_contact_law(law, k=k, velocity=velocity)
    pred = attenuation(omega, k, damping=dmp, beads=listed, force=by[listed[0]], wave=wave)
    step = 1 if omega == 1.0 else 2  # the beads of the start bead's type
    along = list(range(listed[0], bs[-1] + 1, step))
    line = attenuation(omega, k, damping=dmp, beads=along, force=by[listed[0]], wave=wave)
    return DampedComparison(
        omega=float(omega),
        k=float(k),
        damping=str(law),
        velocity=float(velocity),
        beads=listed,
        simulated=[by[b] for b in listed],
        predicted=[float(x) for x in pred.peak_force],
        wave=pred.wave,
        dissipated_fraction=float(res.dissipated_fraction),
        energy_drift=float(res.energy_drift),
        curve={
            "beads": bs,
            "force": fs,
            "law_beads": along,
            "law_force": [float(x) for x in line.peak_force],
        },
    )
