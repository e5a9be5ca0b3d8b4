"""The adiabatic attenuation law of a solitary wave under weak dissipation.

For weak damping the pulse stays close to the elastic travelling wave of its current
speed; only its speed drifts. The energy balance of that wave gives the drift:

    dE/dn = -W(c),    E(c) = E_1 c^(2(k+1)/(k-1)),

with ``n`` the bead (contact) index the pulse has reached, ``c`` its lattice speed
(contacts per unit time) and ``W(c)`` the energy dissipated while the pulse advances by
one contact, averaged over the cell. Hence ``dc/dn = -W(c) / E'(c)``.

Conventions (non-dimensional chain of :func:`lwa.chain.nondimensional_chain`)
----------------------------------------------------------------------------
* unit contact stiffness and spacing ``D = 1``; bead masses per cell (1 for the
  monomer, ``(1, omega)`` for the 1:1 dimer); time in the unit these fix.
* Overlap ``r_j`` of contact ``j`` (between beads ``j`` and ``j + 1``), relative velocity
  ``rdot_j = v_j - v_{j+1}``; elastic force ``r^k``.
* Damping force of a contact, acting only while ``r > 0``:
  ``f = eta r^b rdot |rdot|^(a-1)``, and the total force ``max(0, r^k + f)`` (no
  attraction). Every registered dissipative law is of this form:

  ============== ============ ======= ===
  law            eta          b       a
  ============== ============ ======= ===
  viscoelastic   tau k        k - 1   1
  dashpot        gamma        0       1
  hunt-crossley  alpha        k       1
  power          gamma        0       alpha
  ============== ============ ======= ===

  On-site drag ``-C v`` on every bead adds ``C sum v_j^2`` to the dissipated power.
* The power dissipated by a contact is ``(F_total - r^k) rdot = max(-r^k, f) rdot``.

The wave
--------
``wave="exact"``: the numerically exact travelling wave of :mod:`lwa.exact` (the
monomer for any k, to round-off; the 1:1 dimer at its anti-resonances, where a localized
wave exists). ``wave="longwave"``: the arch ``B cos^(2/(k-1))(beta xi)`` of the paper's
eq6 (closure m1 of :mod:`lwa.theory`), the same strain on every contact.
``wave="branch"``: the extended-zone wave of :mod:`lwa.models.branch` (the nonlocal
one-branch equation, exact at the monomer), the same strain on every contact, for 1:1
dimers in that model's extended regime (the light bead not slaved, near the monomer;
its folded regime's one field is the strain around a slaved light bead, not each
contact's own, and is refused). The chain state
of the wave (strains, relative velocities, bead velocities summed from the front, where
the chain is at rest) is sampled on the lattice at a set of phases over one cell, and
``E_1``, ``W`` and the peak sensor force are averaged (``W``) or maximized (force) over
the phases.

Closed form
-----------
Without the clip, ``W = w_1 c^p`` with ``p = (2b + a(k+1) + 2)/(k-1)`` (drag: a = 1,
b = 0), so ``dc/dn = -K c^q``, ``q = (2b + (a-1)(k+1))/(k-1)``,
``K = w_1 (k-1) / (2(k+1) E_1)``, and

    c^(1-q) = c_0^(1-q) - (1-q) K (n - n_0)   (q != 1),   c = c_0 exp(-K (n - n_0)).

Viscoelastic (q = 2): ``1/c = 1/c_0 + K (n - n_0)``; dashpot and drag (q = 0): ``c``
falls linearly with ``n``. The prediction itself integrates the clipped ``W(c)`` by
quadrature (the closed form is reported beside it); both hold the peak sensor force at
``f_1 c^(2k/(k-1))``.

Radiation
---------
Between the anti-resonances the elastic pulse radiates: it loses a fixed fraction of its
amplitude per bead whatever its amplitude (the chain is scale free). Given that rate
(``radiation``, the fraction of the peak strain lost per 100 beads), the balance becomes
``dE/dn = -W(c) - (k+1) R E``, ``R = -ln(1 - radiation)/100``, i.e. ``dc/dn =
-W/E' - (k-1) R c / 2``; the closed form gains the term ``K = (k-1) R / 2, q = 1``.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..validate import check_k, check_positive
from .monomer import trig_interpolant

__all__ = [
    "LAW_FAMILY",
    "Damping",
    "TravellingWave",
    "Attenuation",
    "travelling_wave",
    "attenuation",
    "attenuation_si",
    "SI_PARAMETERS",
    "WAVES",
]

#: ``(eta, b, a)`` of each law as a function of its parameters and k (module docstring).
LAW_FAMILY = {
    "viscoelastic": (("tau",), lambda p, k: (p["tau"] * k, k - 1.0, 1.0)),
    "dashpot": (("gamma",), lambda p, k: (p["gamma"], 0.0, 1.0)),
    "hunt-crossley": (("alpha",), lambda p, k: (p["alpha"], k, 1.0)),
    "power": (("gamma", "alpha"), lambda p, k: (p["gamma"], 0.0, p["alpha"])),
}


@dataclass(frozen=True)
class Damping:
    """A dissipative contact law and on-site drag in non-dimensional units.

    Parameters
    ----------
    law : str or None
        One of :data:`LAW_FAMILY` (None: no contact damping).
    params : dict
        The law's parameters (non-dimensional: ``tau`` in the time unit, ``gamma``,
        ``alpha`` as in the module docstring).
    drag : float
        On-site drag coefficient C (force ``-C v`` on every bead), >= 0.
    """

    law: str | None = None
    params: dict = field(default_factory=dict)
    drag: float = 0.0

    def __post_init__(self):
        if self.law is not None:
            if self.law not in LAW_FAMILY:
                raise ValueError(
                    f"law={self.law!r} is not allowed; give one of {sorted(LAW_FAMILY)}"
                )
            names = LAW_FAMILY[self.law][0]
            if set(self.params) != set(names):
                raise ValueError(
                    f"params={self.params!r} is not allowed for law {self.law!r}; "
                    f"give exactly {', '.join(names)}"
                )
            for n, v in self.params.items():
                if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                    raise ValueError(f"{n}={v!r} is not allowed; give a finite number >= 0")
            if self.law == "power" and self.params["alpha"] <= 0:
                raise ValueError(f"alpha={self.params['alpha']!r} is not allowed; give alpha > 0")
        if not (math.isfinite(self.drag) and self.drag >= 0):
            raise ValueError(f"drag={self.drag!r} is not allowed; give a finite C >= 0")

    @classmethod
    def from_contact_law(cls, law, drag: float = 0.0, *, k: float, velocity=None, chain=None):
        """The damping of a :class:`lwa.chain.contacts.ContactLaw` (or its text).

        Parameters
        ----------
        law : str or ContactLaw
            ``"LAW:PARAM=VALUE[,...]"`` of :mod:`lwa.chain.contacts`; ``restitution`` is
            its Hunt-Crossley law with ``alpha = beta(e, k) / velocity``.
        drag : float
            On-site drag C.
        k : float
            Contact exponent.
        velocity : float, optional
            The impact velocity (needed by ``restitution`` only).
        chain : lwa.chain.Chain, optional
            Where per-material parameters are given: the chain whose first contact
            (bead 1 and bead 2, mixed by the law's rule) the wave's contacts share.
        """
        from ..chain.contacts import CONTACT_LAWS, parse_contact_law, restitution_beta

        law = parse_contact_law(law)
        if law.elastic:
            return cls(None, {}, drag)
        if law.name == "restitution":
            if velocity is None:
                raise ValueError(
                    "damping=restitution needs the impact velocity it is calibrated at; "
                    "give velocity="
                )
            a = restitution_beta(law.params["e"], k) / check_positive(velocity, "velocity")
            return cls("hunt-crossley", {"alpha": a}, drag)
        params = dict(law.params)
        if law.materials:
            if chain is None:
                raise ValueError(f"damping={str(law)!r}: per-material values need the chain")
            p1, _, _ = law.contact_parameters(chain, 1.0 if velocity is None else velocity)
            params[CONTACT_LAWS[law.name].per_material[0]] = float(p1[1])
        return cls(law.name, params, drag)

    def terms(self, k: float) -> tuple[float, float, float] | None:
        """``(eta, b, a)`` of the contact damping, or None."""
        if self.law is None:
            return None
        return LAW_FAMILY[self.law][1](self.params, k)


@dataclass(frozen=True)
class TravellingWave:
    """A scale-free elastic travelling wave sampled on the lattice at lattice speed 1.

    Attributes
    ----------
    k : float
    masses : tuple of float
        Bead masses of the cell (bead ``j`` has ``masses[j % len(masses)]``).
    source : str
        Which wave: ``"exact monomer"``, ``"exact dimer"``, ``"branch extended"`` or
        ``"long-wave m1 arch"``.
    r, rdot : ndarray, shape (phases, contacts)
        Overlaps and relative velocities at ``c = 1``, for each phase ``s`` of the wave
        over one cell (``r_j = S(j - s)``).
    v : ndarray, shape (phases, contacts + 1)
        Bead velocities (bead ``j`` is left of contact ``j``; the last bead, ahead of
        the wave, is at rest).
    bead_masses : ndarray
        The masses of the sampled beads.
    energy : float
        ``E_1``, the phase-averaged energy of the wave at ``c = 1``.
    energy_spread : float
        Max minus min of the energy over the phases, over ``E_1`` (round-off for an exact
        wave; the long-wave arch is not an exact solution).
    sensor_peak : dict
        Peak sensor force ``max over phases of (F_{j-1} + F_j)/2`` at ``c = 1`` for each
        bead of the cell (key: index in the cell).
    """

    k: float
    masses: tuple
    source: str
    r: np.ndarray = field(repr=False)
    rdot: np.ndarray = field(repr=False)
    v: np.ndarray = field(repr=False)
    bead_masses: np.ndarray = field(repr=False)
    energy: float = 0.0
    energy_spread: float = 0.0
    sensor_peak: dict = field(default_factory=dict)

    def loss_per_contact(self, c: float, damping: Damping, clip: bool = True) -> float:
        """``W(c)``: energy dissipated per contact the wave advances, phase-averaged."""
        k = self.k
        e = 2.0 / (k - 1.0)
        r = self.r * c**e
        rd = self.rdot * c ** (1.0 + e)
        power = np.zeros(r.shape[0])
        t = damping.terms(k)
        if t is not None:
            eta, b, a = t
            on = r > 0
            f = np.where(on, eta * np.abs(r) ** b * rd * np.abs(rd) ** (a - 1.0), 0.0)
            if clip:
                f = np.maximum(-(np.where(on, r, 0.0) ** k), f)
            power += np.sum(f * rd, axis=1)
        if damping.drag:
            power += damping.drag * np.sum((self.v * c ** (1.0 + e)) ** 2, axis=1)
        return float(np.mean(power)) / c

    def closed_form(self, damping: Damping) -> list[tuple[float, float]]:
        """``[(K_i, q_i)]``: ``dc/dn = -sum K_i c^q_i`` without the clip."""
        k = self.k
        e_prime = self.energy * 2.0 * (k + 1.0) / (k - 1.0)
        out = []
        t = damping.terms(k)
        if t is not None:
            eta, b, a = t
            only = Damping(damping.law, dict(damping.params), 0.0)
            w1 = self.loss_per_contact(1.0, only, clip=False)
            out.append((w1 / e_prime, (2 * b + (a - 1.0) * (k + 1.0)) / (k - 1.0)))
        if damping.drag:
            w1 = self.loss_per_contact(1.0, Damping(None, {}, damping.drag), clip=False)
            out.append((w1 / e_prime, 0.0))
        return out


def _sample(k, masses, profiles, half, phases, source) -> TravellingWave:
    """Sample the wave of contact profiles ``profiles[j % P](xi) -> (S, S')`` at c = 1."""
    P = len(masses)
    j = np.arange(-half, half + 1)
    s = np.arange(phases) * (P / phases)
    xi = j[None, :] - s[:, None]
    r = np.zeros(xi.shape)
    rp = np.zeros(xi.shape)
    for t, prof in enumerate(profiles):
        cols = (j % P) == t
        val, der = prof(xi[:, cols])
        r[:, cols], rp[:, cols] = val, der
    r = np.maximum(r, 0.0)
    rdot = -rp  # xi = j - c t at c = 1
    # v_j = v_{j+1} + rdot_j, the bead ahead of the last contact at rest
    v = np.concatenate([np.cumsum(rdot[:, ::-1], axis=1)[:, ::-1], np.zeros((phases, 1))], 1)
    beads = np.arange(-half, half + 2)
    m = np.asarray(masses, float)[beads % P]
    en = 0.5 * np.sum(m * v**2, axis=1) + np.sum(r ** (k + 1), axis=1) / (k + 1)
    F = r**k
    sensor = {}
    for t in range(P):
        inner = [i for i in range(1, j.size) if beads[i] % P == t]
        sensor[t] = float(np.max(0.5 * (F[:, [i - 1 for i in inner]] + F[:, inner])))
    E = float(np.mean(en))
    return TravellingWave(
        k=k,
        masses=tuple(float(x) for x in masses),
        source=source,
        r=r,
        rdot=rdot,
        v=v,
        bead_masses=m,
        energy=E,
        energy_spread=float((en.max() - en.min()) / E),
        sensor_peak=sensor,
    )


#: The waves :func:`travelling_wave` builds (module docstring).
WAVES = ("exact", "branch", "longwave")


def travelling_wave(omega: float = 1.0, k: float = 1.5, *, wave: str = "exact", phases=64):
    """The elastic travelling wave whose energy balance gives the attenuation law.

    Parameters
    ----------
    omega : float
        Mass ratio m2/m1 of the 1:1 dimer (1: the monomer). ``wave="exact"`` needs the
        monomer or an anti-resonance (a localized exact wave; checked by its residual).
    k : float
        Contact exponent, > 1.
    wave : {"exact", "branch", "longwave"}
        The exact wave of :mod:`lwa.exact`, the one-branch nonlocal wave of
        :mod:`lwa.models.branch` (folded or extended zone by its slaving rule; exact at
        the monomer) or the long-wave arch of eq6 (closure m1).
    phases : int
        Phases sampled over one cell (the average over them converges spectrally).

    Returns
    -------
    TravellingWave

    Examples
    --------
    >>> w = travelling_wave(1.0, 1.5)
    >>> round(w.energy, 6), w.energy_spread < 1e-10
    (2.823487, True)
    """
    k = check_k(k)
    omega = check_positive(omega, "omega", "a mass ratio > 0")
    if wave not in WAVES:
        raise ValueError(f"wave={wave!r} is not allowed; give one of {', '.join(WAVES)}")
    return _travelling_wave(omega, k, wave, int(phases))


def _branch_wave(omega: float, k: float, phases: int) -> TravellingWave:
    """The branch model's wave (the same strain profile on every contact) at c = 1."""
    from ..models.branch import branch_wave, slaving_ratio

    eps = min(omega, 1.0 / omega)
    if slaving_ratio(k, eps) < 1.0:
        raise ValueError(
            f"omega={omega!r}: the branch model is in its folded regime (the light bead "
            "slaved), whose one-field strain does not give each contact's own strain; "
            "give wave='longwave' (or 'exact' at an anti-resonance)"
        )
    w = branch_wave(k, eps, "extended")
    # solved at lambda = M_bar c^2 = 1 for the masses (1, eps); the chain's masses (1, omega)
    # are those times max(1, omega), so at c = 1 lambda is their mean, (1 + omega)/2, and
    # the strain scales as lambda^(1/(k-1))
    y = np.asarray(w["y"]) * (0.5 * (1.0 + omega)) ** (1.0 / (k - 1.0))
    x = np.asarray(w["x"])
    f = trig_interpolant(np.roll(y, y.size // 2 - int(np.argmax(y))), x[1] - x[0])
    # the grid is 64 D periodic: 28 contacts either side hold the tails to < 1e-3 of E_1
    return _sample(k, (1.0, omega), [f, f], 28, phases, "branch extended")


@lru_cache(maxsize=32)
def _travelling_wave(omega: float, k: float, wave: str, phases: int):
    """:func:`travelling_wave` after its checks (cached)."""
    if wave == "exact" and omega == 1.0:
        from .monomer import monomer_wave

        w = monomer_wave(k, convergence=False)
        f = trig_interpolant(np.asarray(w.strain), w.xi[1] - w.xi[0])
        half = int(w.length // 2)
        return _sample(k, (1.0,), [f], half, phases, "exact monomer")
    if wave == "exact":
        from .dimer import dimer_wave

        eps = min(omega, 1.0 / omega)
        d = dimer_wave(k, eps)
        scale = max(1.0, float(np.max(np.abs(d.strain))))
        if d.residual > 1e-6 or d.tail_amplitude > 1e-6 * scale:
            raise ValueError(
                f"omega={omega!r} has no localized exact travelling wave (residual "
                f"{d.residual:.2g}, tail {d.tail_amplitude:.2g}); give an anti-resonance "
                "(lwa exact --antiresonances), wave='branch' near the monomer or wave='longwave'"
            )
        fa = trig_interpolant(np.asarray(d.strain), d.xi[1] - d.xi[0])

        def fb(x):
            val, der = fa(-x)
            return val, -der

        half = int(d.length // 2)
        return _sample(k, (1.0, eps), [fa, fb], half, phases, "exact dimer")
    if wave == "branch":
        return _branch_wave(omega, k, phases)
    from .. import theory

    if not bool(theory.exists(omega, k)):
        raise ValueError(f"omega={omega!r}: the long-wave arch (closure m1) does not exist")
    beta = float(theory.beta(omega, k))
    Vs = 1.0 / math.sqrt(2 * k / (1.0 + omega))  # c = 1
    B = float(theory.amplitude(Vs, omega, k))
    p = 2.0 / (k - 1.0)

    def arch(x):
        ph = beta * x
        inside = np.abs(ph) < 0.5 * math.pi
        cs = np.where(inside, np.cos(ph), 0.0)
        val = B * cs**p
        der = np.where(inside, -B * p * beta * cs ** (p - 1) * np.sin(ph), 0.0)
        return val, der

    half = int(math.ceil(0.5 * math.pi / beta)) + 2
    return _sample(k, (1.0, omega), [arch, arch], half, phases, "long-wave m1 arch")


@dataclass(frozen=True)
class Attenuation:
    """Predicted peak sensor force and speed of a weakly damped pulse, bead by bead.

    Attributes
    ----------
    beads : ndarray of int
        The listed beads (the first is where the pulse is given).
    peak_force : ndarray
        Peak sensor force at each bead (non-dimensional, or N when ``units="SI"``).
    speed : ndarray
        Pulse speed at each bead: lattice speed c (contacts per time unit), or m/s.
    closed_form_peak_force, closed_form_speed : ndarray
        The same from the closed form (no clip).
    wave : str
        The wave used (:attr:`TravellingWave.source`).
    units : str
        ``"nondimensional"`` or ``"SI"``.
    """

    beads: np.ndarray
    peak_force: np.ndarray
    speed: np.ndarray
    closed_form_peak_force: np.ndarray
    closed_form_speed: np.ndarray
    wave: str
    units: str = "nondimensional"
    info: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-ready dict (``peak_force_N`` / ``speed_m_per_s`` when SI)."""
        si = self.units == "SI"
        f, v = ("peak_force_N", "speed_m_per_s") if si else ("peak_force", "speed")
        return {
            "beads": [int(b) for b in self.beads],
            f: [float(x) for x in self.peak_force],
            v: [float(x) for x in self.speed],
            "closed_form_" + f: [float(x) for x in self.closed_form_peak_force],
            "closed_form_" + v: [float(x) for x in self.closed_form_speed],
            "wave": self.wave,
            "units": self.units,
            **self.info,
        }

    def plot(self, ax=None):
        """Peak sensor force against bead; returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots()
        unit = " (N)" if self.units == "SI" else ""
        ax.plot(self.beads, self.peak_force, "o-", label="adiabatic law (" + self.wave + ")")
        ax.plot(self.beads, self.closed_form_peak_force, "--", label="closed form (no clip)")
        ax.set_xlabel("bead")
        ax.set_ylabel("peak sensor force" + unit)
        ax.legend()
        return ax


def _closed_speed(c0, terms, dn):
    if len(terms) != 1:
        from scipy.integrate import solve_ivp

        def rhs(_, c):
            return [-sum(K * c[0] ** q for K, q in terms)]

        sol = solve_ivp(rhs, (0, dn[-1]), [c0], t_eval=dn, rtol=1e-12, atol=1e-14)
        return sol.y[0]
    K, q = terms[0]
    if abs(q - 1.0) < 1e-14:
        return c0 * np.exp(-K * dn)
    base = c0 ** (1.0 - q) - (1.0 - q) * K * dn
    return np.where(base > 0, np.abs(base) ** (1.0 / (1.0 - q)), 0.0)


def attenuation(
    omega: float = 1.0,
    k: float = 1.5,
    *,
    damping: Damping,
    beads,
    force: float | None = None,
    speed: float | None = None,
    bead_type: int | None = None,
    wave: str = "exact",
    radiation: float = 0.0,
) -> Attenuation:
    """Peak sensor force and speed of a weakly damped pulse at the listed beads.

    Non-dimensional chain (module conventions). The pulse is given at ``beads[0]`` by
    its peak sensor force or its lattice speed.

    Parameters
    ----------
    omega, k, wave
        As :func:`travelling_wave`.
    damping : Damping
        The dissipative law and drag (non-dimensional).
    beads : sequence of int
        Increasing bead indices.
    force, speed : float
        Peak sensor force at ``beads[0]`` or lattice speed there (exactly one).
    bead_type : int, optional
        Which bead of the cell the sensors are (default: that of ``beads[0]``, counting
        bead 1 as the cell's first bead); the force of every listed bead is that of its
        own type.
    radiation : float
        Fraction of the elastic pulse's amplitude (peak strain) lost per 100 beads by
        radiation, 0 <= radiation < 1 (``decay_per_100`` of :mod:`lwa.measure.pulse`).
        Scale free, it adds ``(k+1) R E`` to the loss per bead, ``R = -ln(1 -
        radiation)/100``: ``dc/dn = -W(c)/E'(c) - (k-1) R c / 2``.

    Returns
    -------
    Attenuation
        Where the integrated speed falls below 1e-9 of its value at ``beads[0]`` the
        pulse is gone: the speed and peak force are 0 at the beads beyond (a dashpot
        stops a pulse at a finite bead).

    Examples
    --------
    >>> a = attenuation(1.0, 1.5, damping=Damping("viscoelastic", {"tau": 0.01}),
    ...                 beads=[10, 110], speed=1.0)
    >>> bool(a.speed[1] < a.speed[0])
    True
    """
    w = travelling_wave(omega, k, wave=wave)
    b = np.asarray(beads, dtype=int)
    if b.ndim != 1 or b.size < 1 or np.any(np.diff(b) <= 0) or b[0] < 1:
        raise ValueError(f"beads={list(beads)!r} is not allowed; give increasing indices >= 1")
    if (force is None) == (speed is None):
        raise ValueError("give exactly one of force= and speed= (the pulse at beads[0])")
    P = len(w.masses)
    types = (b - 1) % P if bead_type is None else np.full(b.size, bead_type)
    pf = 2.0 * k / (k - 1.0)
    if force is not None:
        force = check_positive(force, "force", "a peak sensor force > 0")
        c0 = (force / w.sensor_peak[int(types[0])]) ** (1.0 / pf)
    else:
        c0 = check_positive(speed, "speed", "a lattice speed > 0")
    if not (isinstance(radiation, numbers.Real) and 0.0 <= radiation < 1.0):
        raise ValueError(
            f"radiation={radiation!r} is not allowed; give a fraction per 100 beads in [0, 1)"
        )
    from scipy.integrate import solve_ivp

    e_prime = 2.0 * (k + 1.0) / (k - 1.0) * w.energy
    rad = -0.5 * (k - 1.0) * math.log1p(-radiation) / 100.0  # d ln c / dn of radiation

    def rhs(_, c):
        cc = max(c[0], 1e-10 * c0)  # below the extinction event (no underflow)
        loss = w.loss_per_contact(cc, damping) / (e_prime * cc ** ((k + 3.0) / (k - 1.0)))
        return [-loss - rad * cc]

    def extinct(_, c):  # the pulse is gone: 1e-9 of its starting speed
        return c[0] - 1e-9 * c0

    extinct.terminal = True
    dn = (b - b[0]).astype(float)
    if dn[-1] > 0:
        sol = solve_ivp(rhs, (0.0, dn[-1]), [c0], t_eval=dn, rtol=1e-10, atol=1e-14 * c0,
                        events=extinct)  # fmt: skip
        c = np.zeros(dn.size)  # beyond the extinction: no pulse (0)
        c[: sol.y.shape[1]] = sol.y[0]
    else:
        c = np.array([c0])
    terms = w.closed_form(damping) + ([(rad, 1.0)] if rad > 0 else [])
    cf = _closed_speed(c0, terms, dn) if dn[-1] > 0 and terms else np.full(dn.shape, c0)
    fpk = np.array([w.sensor_peak[int(t)] for t in types])
    return Attenuation(
        beads=b,
        peak_force=fpk * c**pf,
        speed=c,
        closed_form_peak_force=fpk * cf**pf,
        closed_form_speed=cf,
        wave=w.source,
        info={
            "energy_spread": w.energy_spread,
            "closed_form_terms": [{"K": K, "q": q} for K, q in terms],
            "radiation_per_100": float(radiation),
            "conventions": "peak sensor force: max over time of the mean of a bead's two "
            "contact forces; speed: the pulse's speed at the bead; closed_form_terms: "
            "dc/dn = -sum K c^q (non-dimensional lattice speed c, contacts per time unit); "
            "radiation_per_100: the elastic pulse's amplitude lost per 100 beads",
        },
    )


#: How each SI parameter maps to the non-dimensional one: a function of
#: ``(value, T0, m, A, D, k)`` (time unit ``T0 = sqrt(m / (A D^(k-1)))``, mass unit m,
#: length unit D, force unit ``A D^k``) and the SI unit.
SI_PARAMETERS = {
    "tau": (lambda x, T0, m, A, D, k: x / T0, "s"),
    "gamma": (lambda x, T0, m, A, D, k: x * T0 / m, "kg/s"),
    "alpha": (lambda x, T0, m, A, D, k: x * D / T0, "s/m"),
    "drag": (lambda x, T0, m, A, D, k: x * T0 / m, "kg/s"),
}


def _si_scales(materials, k):
    """``(T0, m, A, D, omega)`` of a monomer or 1:1 dimer of equal diameters."""
    from ..chain.materials import get_material, hertz_coefficient

    mats = [get_material(x, parameter="materials") for x in materials]
    if len(mats) not in (1, 2):
        raise ValueError(
            f"materials={list(materials)!r} is not allowed; give one material (a monomer) "
            "or two (a 1:1 dimer)"
        )
    if len({x.diameter for x in mats}) != 1:
        raise ValueError("materials of different diameters are not allowed here")
    A = hertz_coefficient(mats[0], mats[-1])
    m, D = mats[0].mass, mats[0].diameter
    T0 = math.sqrt(m / (A * D ** (k - 1.0)))
    omega = mats[-1].mass / m
    return T0, m, A, D, omega


def attenuation_si(
    materials, *, damping: Damping, beads, force: float, wave="exact", radiation: float = 0.0
):
    """:func:`attenuation` of a Hertzian chain of real beads, in SI units.

    Parameters
    ----------
    materials : sequence of str or Material
        One material (a monomer) or two (a 1:1 dimer, bead 1 of the first); equal
        diameters (the spacing D is the diameter). Contact exponent 3/2, stiffness of
        the paper's eq motion.
    damping : Damping
        The law and drag with SI parameters: ``tau`` (s), ``gamma`` (kg/s; for the power
        law N (s/m)^alpha), ``alpha`` (s/m for Hunt-Crossley; the exponent of the power
        law), ``drag`` (kg/s).
    beads : sequence of int
    force : float
        Peak sensor force (N) at ``beads[0]``.
    wave, radiation
        As :func:`attenuation`.

    Returns
    -------
    Attenuation
        ``peak_force`` in N and ``speed`` in m/s.

    Examples
    --------
    >>> a = attenuation_si(["steel"], damping=Damping("viscoelastic", {"tau": 5e-8}),
    ...                    beads=[10, 140], force=45.7)
    >>> bool(a.peak_force[1] < 45.7)
    True
    """
    k = 1.5
    T0, m, A, D, omega = _si_scales(materials, k)
    params = {}
    for n, v in damping.params.items():
        if damping.law == "power" and n == "alpha":
            params[n] = v
        elif damping.law == "power" and n == "gamma":
            a = damping.params["alpha"]
            params[n] = v * (D / T0) ** a / (A * D**k)
        else:
            params[n] = SI_PARAMETERS[n][0](v, T0, m, A, D, k)
    drag = SI_PARAMETERS["drag"][0](damping.drag, T0, m, A, D, k)
    nd = Damping(damping.law, params, drag)
    force = check_positive(force, "force", "a peak sensor force > 0 (N)")
    res = attenuation(
        omega, k, damping=nd, beads=beads, force=force / (A * D**k), wave=wave, radiation=radiation
    )
    fs, vs = A * D**k, D / T0
    return Attenuation(
        beads=res.beads,
        peak_force=res.peak_force * fs,
        speed=res.speed * vs,
        closed_form_peak_force=res.closed_form_peak_force * fs,
        closed_form_speed=res.closed_form_speed * vs,
        wave=res.wave,
        units="SI",
        info={**res.info, "time_unit_s": T0, "force_unit_N": fs, "nondimensional": nd.params},
    )
