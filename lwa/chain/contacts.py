"""Contact laws of the chain: the force between two beads, elastic or dissipative.

Every law acts on a contact only while its overlap is positive (``delta > 0``) and its
total force is clipped at zero, ``F = max(0, F_elastic + F_damping)``: beads push, they
never pull (no attraction at the end of an unloading). ``delta`` is the overlap of the
contact (m), ``w = d delta / dt`` its rate (m/s, > 0 while loading), ``A`` the contact
coefficient (N/m^k) and ``k`` the exponent of the chain (:mod:`lwa.chain.lattice`).

======================  =========================================================  ========
law                     total force while delta > 0                                 unit
======================  =========================================================  ========
``elastic``             ``A delta^k`` (eq. (motion) of the paper)                   --
``viscoelastic:tau``    ``max(0, A (delta^k + tau d(delta^k)/dt))``                 tau: s
                        ``= max(0, A delta^k + A tau k delta^(k-1) w)``
``dashpot:gamma``       ``max(0, A delta^k + gamma w)``                             kg/s
``hunt-crossley:alpha`` ``max(0, A delta^k (1 + alpha w))``                         s/m
``power:gamma,alpha``    ``max(0, A delta^k + gamma sign(w) |w|^alpha)``             N (s/m)^alpha
``tsuji:eta``           ``max(0, A delta^k + eta sqrt(m_eff A delta^(k-1)) w)``     1
``restitution:e``       Hunt-Crossley with ``alpha`` calibrated to the coefficient  --
                        of restitution ``e`` at the impact velocity (below)
======================  =========================================================  ========

``power`` is the power law in the velocity difference fitted to chain experiments
by Carretero-Gonzalez, Khatri, Porter, Kevrekidis and Daraio (PRL 102, 024102, 2009),
whose exponent was about 1.75 (``gamma`` in units N (s/m)^alpha of the chain's units).
The elastic power law of the paper is registered as ``elastic`` (``hertz``).
``tsuji`` is the damping of Tsuji, Tanaka and Ishida (Powder Technol. 71, 239, 1992) in
LAMMPS's form (``pair_style granular``, ``damping tsuji`` and ``coeff_restitution``):
the damping coefficient is ``eta sqrt(m_eff F_el / delta)``, with ``m_eff`` the reduced
mass of the pair (the bead's mass at the wall) and ``F_el = A delta^k``; for Hertz it
grows as ``delta^(1/4)``. ``eta`` is dimensionless (:mod:`lwa.chain.lammps_map` gives
it from LAMMPS's coefficient of restitution).

On-site drag ``-C v_j`` on every particle (striker included; C in kg/s) is a separate
option (``simulate(drag=C)``), not a contact law.

Per-material parameters
-----------------------
``PARAM.MATERIAL=VALUE`` sets the parameter of one material (e.g.
``viscoelastic:tau=1e-6,tau.ptfe=5e-6``); ``PARAM=VALUE`` is the value of every other
material. A contact between two beads of materials a and b uses the harmonic mean
``2 p_a p_b / (p_a + p_b)`` (0 if either is 0): the contact is in series, and the less
dissipative side dominates; the wall contact uses the bead's and the wall material's
values alike. This mixing rule is a convention of this package, not a result of the
literature; give one value for every material to avoid it. The power-law exponent
``alpha`` of ``power`` is one number for the chain (the experiments found the same
exponent for every material).

Restitution
-----------
``restitution:e=E`` is a Hunt-Crossley law whose ``alpha`` is calibrated so that two
particles meeting at the run's impact velocity ``v0`` (the striker's) part with a
relative velocity ``E v0``. For Hunt-Crossley the collision of any two particles in
the reduced coordinates ``delta = X xi``, ``t = T s`` (``X / T = v0``) is
``xi'' = -xi^k max(0, 1 + beta xi')`` with ``beta = alpha v0`` alone, so one ``alpha``
gives the same coefficient of restitution to every pair (masses and stiffnesses drop
out) at that relative speed; at other speeds ``e`` varies as Hunt-Crossley's does.
``beta(e, k)`` is found by solving that collision numerically (SciPy DOP853,
rtol 1e-13, with the rebound located as an event) and a root search in ``beta``.

Examples
--------
>>> from lwa.chain.contacts import parse_contact_law
>>> law = parse_contact_law("viscoelastic:tau=1e-6")
>>> law.name, law.params
('viscoelastic', {'tau': 1e-06})
>>> parse_contact_law("dashpot:gamma=-1")
Traceback (most recent call last):
...
ValueError: dashpot: gamma=-1 is not allowed; it must be >= 0 (kg/s)
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "CONTACT_LAWS",
    "ContactLaw",
    "parse_contact_law",
    "contact_law",
    "restitution_beta",
    "law_code",
    "reduced_masses",
]

_NUMBER = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")
_KEY = re.compile(r"([a-z][a-z0-9_]*)(?:\.([A-Za-z0-9_=+.-]+))?")


@dataclass(frozen=True)
class _Spec:
    """A law's parameters: name -> (unit, lower bound, upper bound, strict lower)."""

    code: int
    params: dict
    formula: str
    per_material: tuple = ()
    lammps: str = ""


#: Registered laws: name -> specification (kernel code, parameters with units, formula).
CONTACT_LAWS: dict[str, _Spec] = {
    "elastic": _Spec(0, {}, "A delta^k", lammps="none (pair granular hertz, no damping)"),
    "viscoelastic": _Spec(
        1,
        {"tau": ("s", 0.0, math.inf, False)},
        "max(0, A delta^k + A tau k delta^(k-1) w)",
        ("tau",),
        "viscoelastic (Hertz: tau = eta_n0 m_eff / (2 E_eff); lwa.chain.lammps_map)",
    ),
    "dashpot": _Spec(
        2,
        {"gamma": ("kg/s", 0.0, math.inf, False)},
        "max(0, A delta^k + gamma w)",
        ("gamma",),
        "velocity (eta_n0 = gamma); mass_velocity (eta_n0 m_eff = gamma)",
    ),
    "hunt-crossley": _Spec(
        3,
        {"alpha": ("s/m", 0.0, math.inf, False)},
        "max(0, A delta^k (1 + alpha w))",
        ("alpha",),
        "none (not in LAMMPS's damping models)",
    ),
    "power": _Spec(
        4,
        {"gamma": ("N (s/m)^alpha", 0.0, math.inf, False), "alpha": ("1", 0.0, 4.0, True)},
        "max(0, A delta^k + gamma sign(w) |w|^alpha)",
        ("gamma",),
        "none (not in LAMMPS's damping models)",
    ),
    "restitution": _Spec(
        3,
        {"e": ("1", 0.0, 1.0, True)},
        "Hunt-Crossley, alpha = beta(e, k) / v0",
        (),
        "none (LAMMPS's coeff_restitution is the tsuji law with eta(e), see docs)",
    ),
    "tsuji": _Spec(
        5,
        {"eta": ("1", 0.0, math.inf, False)},
        "max(0, A delta^k + eta sqrt(m_eff A delta^(k-1)) w)",
        ("eta",),
        "tsuji (eta = Marshall's polynomial of e) and coeff_restitution (eta from e)",
    ),
}

_ALIASES = {"hertz": "elastic", "power-law": "power", "hc": "hunt-crossley", "kk": "viscoelastic"}


def law_code(name: str) -> int:
    """Kernel code of a registered law (0 elastic, 1 viscoelastic, 2 dashpot,
    3 Hunt-Crossley, 4 power law, 5 Tsuji)."""
    return CONTACT_LAWS[name].code


@dataclass(frozen=True)
class ContactLaw:
    """A registered contact law with its parameters (see the module docstring).

    Attributes
    ----------
    name : str
        Registry name (``CONTACT_LAWS``).
    params : dict
        Parameter -> value (units in ``CONTACT_LAWS[name].params``).
    materials : dict
        Parameter -> {material: value} for per-material values.
    """

    name: str
    params: dict = field(default_factory=dict)
    materials: dict = field(default_factory=dict)

    @property
    def code(self) -> int:
        """Kernel code (:func:`law_code`)."""
        return law_code(self.name)

    @property
    def elastic(self) -> bool:
        """Whether the law is the elastic power law (no dissipation)."""
        return self.code == 0 or (self.name == "restitution" and self.params["e"] == 1.0)

    @property
    def formula(self) -> str:
        """The total force while delta > 0."""
        return CONTACT_LAWS[self.name].formula

    def to_dict(self) -> dict:
        """JSON description: name, parameters (SI) and units, formula."""
        spec = CONTACT_LAWS[self.name]
        return {
            "law": self.name,
            "parameters": dict(self.params),
            "per_material": {p: dict(v) for p, v in self.materials.items()},
            "units": {p: u[0] for p, u in spec.params.items()},
            "formula": spec.formula,
            "clipped": "F = max(0, ...) while delta > 0, else 0 (no attraction)",
        }

    def __str__(self) -> str:
        items = [f"{p}={v:g}" for p, v in self.params.items()]
        items += [f"{p}.{m}={v:g}" for p, d in self.materials.items() for m, v in d.items()]
        return self.name + (":" + ",".join(items) if items else "")

    def contact_parameters(self, chain, velocity: float) -> tuple[np.ndarray, np.ndarray, int]:
        """Per-contact parameter arrays ``(p1, p2)`` (shape (n+1,)) and the kernel code.

        ``p1``: tau (viscoelastic), gamma (dashpot, power law), alpha (Hunt-Crossley and
        restitution), ``eta sqrt(m_eff A)`` (Tsuji; kg^(1/2) N^(1/2) m^(-k/2), with
        ``m_eff`` the pair's reduced mass, the bead's own at the wall); ``p2``: the
        power-law exponent. Unlike pairs mix by the harmonic mean (module docstring).
        ``velocity``: the impact velocity (for restitution).
        """
        n1 = chain.n_beads + 1
        p1 = np.zeros(n1)
        p2 = np.zeros(n1)
        if self.name == "restitution":
            p1[:] = restitution_beta(self.params["e"], chain.exponent) / velocity
        elif self.code != 0:
            key = CONTACT_LAWS[self.name].per_material[0]
            names = list(chain.names)
            lower = names[1:] + [chain.wall_material or ""]
            known = set(names) | {chain.wall_material}
            per = self.materials.get(key, {})
            for mat in per:
                if mat not in known:
                    raise ValueError(
                        f"{self.name}: {key}.{mat} names no material of the chain; "
                        f"allowed: {', '.join(sorted(x for x in known if x))}"
                    )
            base = self.params.get(key, 0.0)
            for c in range(n1):
                a = per.get(names[c], base)
                b = per.get(lower[c], base)
                p1[c] = 2 * a * b / (a + b) if a + b > 0 else 0.0
            if self.name == "power":
                p2[:] = self.params["alpha"]
            elif self.name == "tsuji":
                p1 *= np.sqrt(reduced_masses(chain) * chain.stiffness)
        return p1, p2, self.code

    def forces(self, d, w, A, k, p1, p2, clip=True):
        """Total and elastic contact forces (N) for overlaps ``d`` and rates ``w``
        (arrays broadcasting with the per-contact ``A, p1, p2``); numpy reference of the
        compiled kernels. ``clip=False``: the total force before the clip at zero (it
        may be negative, an attraction; the kernels never use it)."""
        return _forces(self.code, d, w, A, k, p1, p2, clip)

    def force_rates(self, d, w, dw, A, k, p1, p2):
        """d/dt of the total force (N/s) given ``d``, ``w`` and ``dw = d w / dt``; 0 where
        the force is clipped or the contact open."""
        return _rates(self.code, d, w, dw, A, k, p1, p2)


def reduced_masses(chain) -> np.ndarray:
    """Reduced mass ``m_c m_(c+1) / (m_c + m_(c+1))`` of each contact (kg), shape (n+1,);
    the wall contact (the last) has the bead's own mass (the wall does not move)."""
    m = np.asarray(chain.masses, float)
    out = np.empty(m.size)
    out[:-1] = m[:-1] * m[1:] / (m[:-1] + m[1:])
    out[-1] = m[-1]
    return out


def _forces(code, d, w, A, k, p1, p2, clip=True):
    d = np.asarray(d, float)
    closed = d > 0
    dp = np.where(closed, d, 0.0)
    fe = A * dp**k
    with np.errstate(invalid="ignore", divide="ignore"):
        if code == 0:
            g = fe
        elif code == 1:
            g = fe + A * p1 * k * dp ** (k - 1.0) * w
        elif code == 2:
            g = fe + p1 * w
        elif code == 3:
            g = fe * (1.0 + p1 * w)
        elif code == 5:
            g = fe + p1 * dp ** (0.5 * (k - 1.0)) * w
        else:
            g = fe + p1 * np.sign(w) * np.abs(w) ** p2
    F = np.where(closed, np.maximum(g, 0.0) if clip else g, 0.0)
    return F, np.where(closed, fe, 0.0)


def _rates(code, d, w, dw, A, k, p1, p2):
    d = np.asarray(d, float)
    F, _ = _forces(code, d, w, A, k, p1, p2)
    dp = np.where(d > 0, d, 1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        fe1 = A * k * dp ** (k - 1.0) * w  # d/dt A delta^k
        if code == 0:
            r = fe1
        elif code == 1:
            r = fe1 + A * p1 * k * ((k - 1.0) * dp ** (k - 2.0) * w * w + dp ** (k - 1.0) * dw)
        elif code == 2:
            r = fe1 + p1 * dw
        elif code == 3:
            r = fe1 * (1.0 + p1 * w) + A * dp**k * p1 * dw
        elif code == 5:
            h = 0.5 * (k - 1.0)
            r = fe1 + p1 * (h * dp ** (h - 1.0) * w * w + dp**h * dw)
        else:
            r = fe1 + p1 * p2 * np.abs(w) ** (p2 - 1.0) * dw
    return np.where(F > 0, r, 0.0)


def _number(law: str, key: str, text: str) -> float:
    if not _NUMBER.fullmatch(text.strip()):
        raise ValueError(
            f"{law}: {key}={text!r} is not allowed; give a decimal number such as 1e-6"
        )
    return float(text)


def _check_value(law: str, key: str, value: float, spec: tuple) -> None:
    unit, lo, hi, strict = spec
    ok = math.isfinite(value) and (value > lo if strict else value >= lo) and value <= hi
    if not ok:
        rel = ">" if strict else ">="
        top = "" if hi == math.inf else f" and <= {hi:g}"
        raise ValueError(
            f"{law}: {key}={value:g} is not allowed; it must be {rel} {lo:g}{top} ({unit})"
        )


def contact_law(name: str, **params) -> ContactLaw:
    """A :class:`ContactLaw` from its registry name and parameters (SI).

    Per-material values as ``{"tau": {"ptfe": 5e-6}}`` under the key ``materials``.
    """
    name = _ALIASES.get(name, name)
    if name not in CONTACT_LAWS:
        raise ValueError(
            f"contact law {name!r} is not allowed; choose one of {', '.join(CONTACT_LAWS)}"
        )
    spec = CONTACT_LAWS[name]
    materials = params.pop("materials", {}) or {}
    for key, value in params.items():
        if key not in spec.params:
            allowed = ", ".join(spec.params) or "none"
            raise ValueError(f"{name}: parameter {key!r} is not allowed; allowed: {allowed}")
        _check_value(name, key, float(value), spec.params[key])
    for key, per in materials.items():
        if key not in spec.per_material:
            allowed = ", ".join(spec.per_material) or "none"
            raise ValueError(f"{name}: per-material {key!r} is not allowed; allowed: {allowed}")
        for mat, value in per.items():
            _check_value(name, f"{key}.{mat}", float(value), spec.params[key])
    missing = [p for p in spec.params if p not in params and p not in materials]
    if missing:
        raise ValueError(
            f"{name}: parameter {missing[0]!r} is missing; give "
            + ",".join(f"{p}=VALUE" for p in spec.params)
        )
    return ContactLaw(
        name,
        {k: float(v) for k, v in params.items()},
        {k: {m: float(x) for m, x in d.items()} for k, d in materials.items()},
    )


def parse_contact_law(text: str) -> ContactLaw:
    """Parse ``LAW:PARAM=VALUE[,PARAM=VALUE...]`` (numbers are decimals, never evaluated).

    ``PARAM.MATERIAL=VALUE`` gives a material its own value (module docstring).
    """
    if isinstance(text, ContactLaw):
        return text
    if not isinstance(text, str) or not text.strip():
        raise ValueError(
            f"contact law {text!r} is not allowed; give LAW:PARAM=VALUE[,PARAM=VALUE] "
            f"with LAW one of {', '.join(CONTACT_LAWS)}"
        )
    name, _, rest = text.strip().partition(":")
    name = name.strip().lower()
    params: dict = {}
    materials: dict = {}
    for item in filter(None, (x.strip() for x in rest.split(","))) if rest else ():
        key, eq, value = item.partition("=")
        m = _KEY.fullmatch(key.strip())
        if not eq or m is None:
            raise ValueError(
                f"{name}: {item!r} is not allowed; give PARAM=VALUE or PARAM.MATERIAL=VALUE"
            )
        x = _number(name, key.strip(), value)
        if m.group(2):
            materials.setdefault(m.group(1), {})[m.group(2).lower()] = x
        else:
            if m.group(1) in params:
                raise ValueError(f"{name}: parameter {m.group(1)!r} is given twice")
            params[m.group(1)] = x
    if materials:
        params["materials"] = materials
    return contact_law(name, **params)


_BETA_CACHE: dict = {}


def _restitution_of(beta: float, k: float) -> float:
    """Coefficient of restitution of ``xi'' = -xi^k max(0, 1 + beta xi')``, xi(0) = 0,
    xi'(0) = 1: minus xi' when the force ends (xi = 0, or the clip 1 + beta xi' = 0)."""
    from scipy.integrate import solve_ivp

    def rhs(s, y):
        x = max(y[0], 0.0)
        return [y[1], -(x**k) * max(0.0, 1.0 + beta * y[1])]

    def back(s, y):  # the overlap returns to zero
        return y[0]

    def clip(s, y):  # the force vanishes before (only if beta xi' reaches -1)
        return 1.0 + beta * y[1]

    back.terminal = clip.terminal = True
    back.direction = clip.direction = -1
    r = solve_ivp(
        rhs, (0.0, 100.0), [0.0, 1.0], method="DOP853", rtol=1e-13, atol=1e-16,
        events=(back, clip), first_step=1e-6,
    )  # fmt: skip
    y = r.y_events[0][0] if r.t_events[0].size else r.y_events[1][0]
    return float(-y[1])


def restitution_beta(e: float, k: float) -> float:
    """``beta = alpha v0`` of the Hunt-Crossley law whose collision has restitution e."""
    if e >= 1.0:
        return 0.0
    key = (float(e), float(k))
    if key not in _BETA_CACHE:
        from scipy.optimize import brentq

        hi = 1.0
        while _restitution_of(hi, k) > e:
            hi *= 4.0
            if hi > 1e8:
                raise ValueError(f"restitution: e={e:g} is too small to calibrate")
        _BETA_CACHE[key] = brentq(lambda b: _restitution_of(b, k) - e, 0.0, hi, xtol=1e-15,
                                  rtol=1e-15)  # fmt: skip
    return _BETA_CACHE[key]
