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
extended-zone wave of :mod:`lwa.models.branch` where that model is in its extended regime
(the light bead not slaved, near the monomer; "branch"), else the long-wave arch of the
``m1`` closure ("longwave").

Radiation (``radiation``): between the anti-resonances the elastic pulse itself radiates
at a scale-free rate, which adds to the dissipation in the energy balance
(:func:`lwa.exact.attenuation.attenuation`'s ``radiation``). ``"theory"`` (the default,
:func:`theory_radiation`): 0 where the exact wave exists; the tangent chain about the
bracketing anti-resonance where the light bead is slaved
(:func:`lwa.exact.radiation.radiation_rate`); in the extended regime, where the nearest
exact wave is the monomer's, the ``core`` model's decay about it (the tail's velocities,
the tangent chain about the monomer's exact wave of :mod:`lwa.exact.radiation_monomer`,
which alone falls short of the chain by about 10^3 at k = 3/2, and the contact energy of
the overlap the tail keeps; :func:`lwa.exact.pulse_core.core_decay`); none elsewhere in
the extended regime, where the law has the dissipation alone. ``"chain"`` measures the
radiation on the undamped chain of the same mass ratio (the peak sensor force of the
start bead's type, log-linear from ``start`` to the last compared bead): the damped
chain is then predicted from the undamped one, not from theory alone. ``"none"``: no
radiation. See docs/dissipation_theory.md for where the adiabatic law breaks (strong
damping, the shelf behind the pulse).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..validate import check_k, check_positive

__all__ = [
    "DampedComparison",
    "compare_damped",
    "default_wave",
    "theory_radiation",
    "radiation_from_peaks",
    "DEFAULT_AFTER",
    "DEFAULT_START",
    "RADIATION",
]

#: First bead of the comparison: the law starts from the simulated peak force there.
DEFAULT_START = 20
#: Beads after ``start`` at which the law is held against the chain.
DEFAULT_AFTER = (50, 130)
#: The sources of the elastic pulse's radiation (module docstring).
RADIATION = ("theory", "chain", "none")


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
        anti-resonance), ``"branch extended"`` or ``"long-wave m1 arch"``.
    radiation : str
        Where the elastic pulse's radiation came from (the source ``theory_radiation``
        of this module gives, ``"undamped chain (measured)"`` or ``"none"``).
    radiation_per_100 : float
        That radiation: the fraction of the elastic pulse's peak strain lost per 100 beads.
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
    radiation: str
    radiation_per_100: float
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


def default_wave(omega: float, k: float) -> str:
    """The attenuation law's default wave: "exact" where lwa.exact has the wave (monomer;
    dimer anti-resonances), else "branch" in the branch model's extended regime, else
    "longwave".

    Parameters
    ----------
    omega : float
        Mass ratio of the 1:1 dimer (1: the monomer).
    k : float
        Contact exponent, > 1.

    Returns
    -------
    str
        ``"exact"``, ``"branch"`` or ``"longwave"`` (the ``wave`` of
        :func:`lwa.exact.attenuation`).

    Examples
    --------
    >>> default_wave(1.0, 1.5)
    'exact'
    """
    k = check_k(k)
    omega = check_positive(omega, "omega", "a finite mass ratio > 0")
    if omega == 1.0:
        return "exact"
    from ..exact.attenuation import travelling_wave
    from ..models.branch import slaving_ratio

    try:  # the inputs are checked: its only refusal left is "no localized exact wave"
        travelling_wave(omega, k, wave="exact")
    except ValueError:
        return "longwave" if slaving_ratio(k, min(omega, 1.0 / omega)) < 1.0 else "branch"
    return "exact"


def theory_radiation(omega: float, k: float) -> tuple[float, str]:
    """The elastic pulse's predicted radiation and where it comes from.

    0 at the monomer and at the anti-resonances (an exact wave does not radiate); where
    the light bead is slaved (:func:`lwa.models.branch.slaving_ratio` < 1), the tangent
    chain about the bracketing anti-resonance (:func:`lwa.exact.radiation.radiation_rate`).
    In the extended regime, where the exact wave nearest in light/heavy ratio is the
    monomer's: the ``core`` model's decay about it (:func:`lwa.exact.pulse_core.core_decay`:
    the energy of the tail's velocities, about 10^3 below the chain's at k = 3/2, and the
    contact energy of the overlap it keeps behind the pulse, which carries the decay
    there; docs/pulse_models.md, "The tail's overlap"). Elsewhere in the extended regime
    (nearer to an anti-resonance than to the monomer) there is no prediction: 0 is
    returned and the source says so.

    Parameters
    ----------
    omega : float
        Mass ratio of the 1:1 dimer, > 0.
    k : float
        Contact exponent, > 1.

    Returns
    -------
    (float, str)
        ``decay_per_100`` (fraction of the peak strain lost per 100 beads) and its source.
    """
    from ..exact.radiation import NotLocated, radiation_rate
    from ..models.branch import slaving_ratio

    k = check_k(k)
    omega = check_positive(omega, "omega", "a finite mass ratio > 0")
    if default_wave(omega, k) == "exact":
        return 0.0, "exact wave (no radiation)"
    eps = min(omega, 1.0 / omega)
    if slaving_ratio(k, eps) >= 1.0:
        from ..exact.pulse_core import core_decay, nearest_anchor

        try:
            anchor, _ = nearest_anchor(k, eps)
        except NotLocated as exc:
            return 0.0, f"none ({exc})"
        if anchor != 1.0:  # decided before any anchor is solved
            return 0.0, "none (no theory in the extended regime this far from the monomer)"
        r = core_decay(k, eps)
        return r.decay_per_100, "tail velocities and overlap about the monomer (model core)"
    r = radiation_rate(k, eps)
    if r.anchor is None:
        return 0.0, f"none ({r.reason})"
    return float(r.decay_per_100), f"tangent chain about eps = {r.anchor.epsilon:.6g}"


def radiation_from_peaks(beads, force, k: float) -> float:
    """The fraction of the peak strain lost per 100 beads from peak sensor forces.

    ``1 - exp(100 s / k)``, ``s`` the least-squares slope of ``ln F`` against the bead
    (the force goes as the strain to the power k); 0 if the force does not fall.

    Parameters
    ----------
    beads : sequence of int
        Beads of one type (for a dimer, every other bead).
    force : sequence of float
        Their peak sensor forces.
    k : float
        Contact exponent.

    Returns
    -------
    float
    """
    b = np.asarray(beads, float)
    f = np.asarray(force, float)
    if b.size < 2 or b.shape != f.shape or np.any(f <= 0):
        raise ValueError("beads and force must be of the same length >= 2, forces > 0")
    slope = np.polyfit(b, np.log(f), 1)[0]
    return float(max(0.0, -np.expm1(100.0 * slope / k)))


def _chain_radiation(omega, k, velocity, beads, start, last) -> float:
    """The undamped chain's :func:`radiation_from_peaks` over the beads of the start
    bead's type from ``start`` to ``last``."""
    from ..chain import BeadKick, nondimensional_chain, simulate
    from ..measure.sensors import peak_table

    chain = nondimensional_chain((1.0, omega), beads, k=k)
    res = simulate(chain, BeadKick(velocity), progress=False)
    tab = peak_table(res, range(start, last + 1, 1 if omega == 1.0 else 2))
    return radiation_from_peaks(tab["beads"], tab["force"], k)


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
    radiation: str = "theory",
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
    wave : {"exact", "branch", "longwave"}, optional
        The law's travelling wave (default: exact where it exists, else the branch
        model's extended wave where it applies, else the arch; see the module).
    radiation : {"theory", "chain", "none"}
        Where the elastic pulse's radiation comes from (see the module); ``"chain"``
        runs the undamped chain as well.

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
    from ..exact.attenuation import WAVES, Damping, attenuation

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
        wave = default_wave(omega, k)
    elif wave not in WAVES:
        raise ValueError(f"wave={wave!r} is not allowed; use one of {', '.join(WAVES)}")
    if radiation not in RADIATION:
        raise ValueError(
            f"radiation={radiation!r} is not allowed; use one of {', '.join(RADIATION)}"
        )
    listed = [int(start)] + [int(start) + a for a in after]
    if radiation == "theory":
        rad, source = theory_radiation(omega, k)
    elif radiation == "chain":
        rad = _chain_radiation(omega, k, velocity, int(beads), listed[0], listed[-1])
        source = "undamped chain (measured)"
    else:
        rad, source = 0.0, "none"
    _, res, bs, fs = _simulated_peaks(omega, k, law, velocity, int(beads), int(start), (1, 1))
    by = dict(zip(bs, fs))
    dmp = Damping.from_contact_law(law, k=k, velocity=velocity)
    opts = {"damping": dmp, "force": by[listed[0]], "wave": wave, "radiation": rad}
    pred = attenuation(omega, k, beads=listed, **opts)
    step = 1 if omega == 1.0 else 2  # the beads of the start bead's type
    along = list(range(listed[0], bs[-1] + 1, step))
    line = attenuation(omega, k, beads=along, **opts)
    return DampedComparison(
        omega=float(omega),
        k=float(k),
        damping=str(law),
        velocity=float(velocity),
        beads=listed,
        simulated=[by[b] for b in listed],
        predicted=[float(x) for x in pred.peak_force],
        wave=pred.wave,
        radiation=source,
        radiation_per_100=float(rad),
        dissipated_fraction=float(res.dissipated_fraction),
        energy_drift=float(res.energy_drift),
        curve={
            "beads": bs,
            "force": fs,
            "law_beads": along,
            "law_force": [float(x) for x in line.peak_force],
        },
    )
