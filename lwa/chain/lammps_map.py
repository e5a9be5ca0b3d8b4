"""LAMMPS's granular damping models as lwa contact laws, and back.

LAMMPS (``pair_style granular``, ``damping`` sub-models, version 22 Jul 2025,
``src/GRANULAR/gran_sub_mod_damping.cpp``) writes the normal damping force of a contact
as ``F_damp = -eta_n v_n``, with ``v_n`` the normal relative velocity (``v_n = -w``,
``w = d delta / dt`` the rate of the overlap, > 0 while loading), so ``F_damp = eta_n w``
pushes the beads apart while they approach. The total normal force is
``F_el + F_damp``, clipped at zero with ``limit_damping`` (lwa always clips). With
``m_eff`` the pair's reduced mass (the bead's own mass at a wall), ``a = sqrt(R_eff
delta)`` the Hertz contact radius, ``F_el = A delta^k`` the elastic force (Hertz:
``A = 4/3 E_eff sqrt(R_eff)``, ``k = 3/2``; Hooke: ``k = 1``) and ``c`` the coefficient
given in ``pair_coeff`` (``eta_n0`` or the coefficient of restitution ``e``):

=====================  ===================================  ===============================
LAMMPS ``damping``     ``eta_n``                            lwa law and parameter
=====================  ===================================  ===============================
``velocity``           ``eta_n0`` (kg/s)                    ``dashpot``, ``gamma = eta_n0``
``mass_velocity``      ``eta_n0 m_eff`` (eta_n0: 1/s)       ``dashpot``,
                                                            ``gamma = eta_n0 m_eff``
``viscoelastic``       ``eta_n0 m_eff a`` (1/(m s))         ``viscoelastic`` (Hertz only),
                                                            ``tau = eta_n0 m_eff sqrt(R_eff)
                                                            / (k A) = eta_n0 m_eff /
                                                            (2 E_eff)``
``tsuji``              ``eta sqrt(m_eff F_el / delta)``,    ``tsuji``, ``eta = P(e)``
                       ``eta = P(e)`` (Marshall 2009,
                       eq. 53: a polynomial of degree 6)
``coeff_restitution``  the same with ``eta =                ``tsuji``, ``eta`` from ``e``
                       -sqrt(5) ln e / sqrt(pi^2 +
                       ln^2 e)`` (Hertz), ``-2 ln e /
                       sqrt(pi^2 + ln^2 e)`` (Hooke)
=====================  ===================================  ===============================

``eta_n`` is per contact: LAMMPS mixes the per-type ``pair_coeff i i`` coefficients of
unlike types by their geometric mean (unless ``pair_coeff i j`` is given), while lwa
gives a value per material and mixes unlike pairs by the harmonic mean of the values
(:mod:`lwa.chain.contacts`). :func:`lwa_from_lammps` therefore takes the per-contact
values LAMMPS uses and solves for the per-material lwa values whose harmonic means give
them; it raises if none do to 1e-12. With one value of ``eta_n0`` and one bead mass per
material, ``mass_velocity`` is always exact (the harmonic mean of ``eta_n0 m_a / 2``
and ``eta_n0 m_b / 2`` is ``eta_n0 m_eff``). ``viscoelastic`` is exact on a monodisperse
chain; on the steel:PTFE dimer it is not representable (the steel-PTFE contact's ``tau``
exceeds twice the steel-steel one's, beyond any harmonic mean).

LAMMPS versions after 22 Jul 2025 multiply Tsuji's ``P(e)`` by ``sqrt(2)`` ("effective
mass convention as in Tsuji 1992"): ``tsuji_sqrt2=True``. The benchmark
``benchmarks/bench_lammps_damped.py`` checks every row on isolated pairs.

Examples
--------
>>> from lwa.chain import hertz_chain
>>> ch = hertz_chain("steel", beads=10, gravity=False, wall=False)
>>> law = lwa_from_lammps(ch, "velocity", 0.5)
>>> law.name, law.params["gamma"]
('dashpot', 0.5)
>>> float(lammps_from_lwa(ch, law, "velocity")[1])
0.5
"""

from __future__ import annotations

import math

import numpy as np

from .contacts import ContactLaw, contact_law, reduced_masses

__all__ = [
    "LAMMPS_DAMPING",
    "tsuji_eta",
    "restitution_eta",
    "lammps_contact_values",
    "lwa_from_lammps",
    "lammps_from_lwa",
    "contact_radii",
]

#: LAMMPS damping model -> (lwa law, its parameter, unit of LAMMPS's coefficient).
LAMMPS_DAMPING = {
    "velocity": ("dashpot", "gamma", "kg/s"),
    "mass_velocity": ("dashpot", "gamma", "1/s"),
    "viscoelastic": ("viscoelastic", "tau", "1/(m s)"),
    "tsuji": ("tsuji", "eta", "1 (e)"),
    "coeff_restitution": ("tsuji", "eta", "1 (e)"),
}

# Marshall (J. Comput. Phys. 228, 1541, 2009), eq. 53, as in LAMMPS
_TSUJI = (1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218)
_ROOTTHREEBYTWO = 1.22474487139158894067  # LAMMPS's constants, coeff_restitution (Hertz)
_TWOROOTFIVEBYSIX = 1.82574185835055380345


def _check_e(e, name: str) -> float:
    e = float(e)
    if not (0.0 < e <= 1.0):
        raise ValueError(f"{name}: e={e!r} is not allowed; it must be > 0 and <= 1")
    return e


def tsuji_eta(e: float, sqrt2: bool = False) -> float:
    """LAMMPS's ``damping tsuji`` prefactor ``eta = P(e)`` (dimensionless).

    Parameters
    ----------
    e : float
        The coefficient of restitution given to LAMMPS (0 < e <= 1).
    sqrt2 : bool
        Multiply by sqrt(2) (LAMMPS versions after 22 Jul 2025).
    """
    e = _check_e(e, "tsuji")
    c = _TSUJI
    # LAMMPS's order of the terms and its powers (MathSpecial square, cube, powint): the
    # polynomial cancels (P(0.9) = 0.053 from terms up to 18), so the order shows
    e2 = e * e
    e4 = e2 * e2
    p = c[0] + c[1] * e + c[2] * e2
    p += c[3] * (e * e * e) + c[4] * e4
    p += c[5] * (e * e4) + c[6] * (e2 * e4)
    return p * math.sqrt(2.0) if sqrt2 else p


def restitution_eta(e: float, k: float = 1.5) -> float:
    """LAMMPS's ``damping coeff_restitution`` prefactor ``eta`` (dimensionless).

    ``-sqrt(3/2) 2 sqrt(5/6) ln e / sqrt(pi^2 + ln^2 e)`` for Hertz (``k = 3/2``),
    ``-2 ln e / sqrt(pi^2 + ln^2 e)`` for Hooke (``k = 1``).
    """
    e = _check_e(e, "coeff_restitution")
    L = math.log(e)
    if k == 1.0:
        return -2 * L / math.sqrt(math.pi * math.pi + L * L)
    if k == 1.5:
        return -_ROOTTHREEBYTWO * _TWOROOTFIVEBYSIX * L / math.sqrt(math.pi * math.pi + L * L)
    raise ValueError(f"coeff_restitution: k={k!r} is not allowed; LAMMPS has k = 1 and 1.5")


def _e_from_eta(eta: float, model: str, k: float, sqrt2: bool) -> float:
    """The coefficient of restitution that gives ``eta`` (inverse of the two above)."""
    if model == "coeff_restitution":
        c = 2.0 if k == 1.0 else _ROOTTHREEBYTWO * _TWOROOTFIVEBYSIX
        s = eta / c
        if not (0.0 <= s < 1.0):
            raise ValueError(f"coeff_restitution: eta={eta!r} is no e in (0, 1]")
        return math.exp(-s * math.pi / math.sqrt(1.0 - s * s))
    from scipy.optimize import brentq

    lo, hi = tsuji_eta(1e-9, sqrt2), tsuji_eta(1.0, sqrt2)
    if not (hi <= eta <= lo):
        raise ValueError(f"tsuji: eta={eta!r} is outside P((0, 1]) = [{hi:g}, {lo:g}]")
    return brentq(lambda e: tsuji_eta(e, sqrt2) - eta, 1e-9, 1.0, xtol=1e-16, rtol=1e-15)


def contact_radii(chain) -> np.ndarray:
    """``R_eff = R_c R_(c+1) / (R_c + R_(c+1))`` of each contact (m), shape (n+1,); the
    wall contact has the bead's own radius (LAMMPS's flat wall)."""
    r = np.asarray(chain.radii, float)
    out = np.empty(r.size)
    out[:-1] = r[:-1] * r[1:] / (r[:-1] + r[1:])
    out[-1] = r[-1]
    return out


def _model(model: str) -> tuple:
    if model not in LAMMPS_DAMPING:
        raise ValueError(
            f"model={model!r} is not allowed; choose one of {', '.join(LAMMPS_DAMPING)}"
        )
    return LAMMPS_DAMPING[model]


def _factor(chain, model: str) -> np.ndarray:
    """Per contact: lwa parameter = factor * LAMMPS coefficient (velocity-like models)."""
    n1 = chain.n_beads + 1
    if model == "velocity":
        return np.ones(n1)
    if model == "mass_velocity":
        return reduced_masses(chain)
    if chain.exponent != 1.5:
        raise ValueError(
            f"viscoelastic: the chain's k={chain.exponent!r} is not allowed; LAMMPS's "
            "viscoelastic damping (eta_n0 m_eff a) is lwa's viscoelastic law for Hertz, k = 1.5"
        )
    A = np.asarray(chain.stiffness, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        f = reduced_masses(chain) * np.sqrt(contact_radii(chain)) / (chain.exponent * A)
    return np.where(A > 0, f, 0.0)


def lammps_contact_values(chain, model: str, coeff, tsuji_sqrt2: bool = False) -> np.ndarray:
    """The lwa parameter each contact gets from LAMMPS's ``damping MODEL`` (shape (n+1,)).

    Parameters
    ----------
    chain : lwa.chain.Chain
        SI units (``hertz_chain``).
    model : str
        One of :data:`LAMMPS_DAMPING`.
    coeff : float or array_like
        LAMMPS's damping coefficient (``eta_n0``, or ``e`` for ``tsuji`` and
        ``coeff_restitution``), one value or one per contact (as LAMMPS mixed them).
    tsuji_sqrt2 : bool
        See :func:`tsuji_eta`.

    Returns
    -------
    ndarray
        gamma (kg/s) for ``velocity`` and ``mass_velocity``, tau (s) for
        ``viscoelastic``, eta (1) for ``tsuji`` and ``coeff_restitution``; 0 on
        contacts with ``A = 0`` (none).
    """
    _model(model)
    n1 = chain.n_beads + 1
    c = np.broadcast_to(np.asarray(coeff, float), (n1,))
    if model in ("tsuji", "coeff_restitution"):
        k = float(chain.exponent)
        f = tsuji_eta if model == "tsuji" else restitution_eta
        arg = tsuji_sqrt2 if model == "tsuji" else k
        vals = np.array([f(x, arg) for x in c])
    else:
        if np.any(~np.isfinite(c)) or np.any(c < 0):
            raise ValueError(f"{model}: coeff={coeff!r} is not allowed; it must be >= 0")
        vals = _factor(chain, model) * c
    return np.where(np.asarray(chain.stiffness) > 0, vals, 0.0)


def _contact_materials(chain):
    names = list(chain.names)
    lower = names[1:] + [chain.wall_material or ""]
    return names, lower


def lwa_from_lammps(chain, model: str, coeff, tsuji_sqrt2: bool = False) -> ContactLaw:
    """The lwa contact law equal to LAMMPS's ``damping MODEL`` with ``coeff`` on ``chain``.

    Solves for the per-material values whose harmonic means are the per-contact values
    of :func:`lammps_contact_values` (least squares in ``1/p``) and checks that the law
    reproduces every contact to 1e-12 relative.

    Raises
    ------
    ValueError
        For an unknown model, a bad coefficient, or a chain on which no per-material
        values reproduce LAMMPS's contacts.
    """
    law_name, key, _ = _model(model)
    target = lammps_contact_values(chain, model, coeff, tsuji_sqrt2)
    A = np.asarray(chain.stiffness, float)
    live = np.flatnonzero(A > 0)
    if np.all(target[live] == 0.0):
        return contact_law(law_name, **{key: 0.0})
    if np.any(target[live] <= 0.0):
        raise ValueError(f"{model}: zero and non-zero coefficients on one chain are not mapped")
    names, lower = _contact_materials(chain)
    per = _per_material(names, lower, live, target)
    if per is None or min(per.values()) <= 0:
        raise ValueError(f"{model}: no positive per-material {key} reproduces LAMMPS's contacts")
    base = per[names[1]]
    others = {m: v for m, v in per.items() if m != names[1] and v != base}
    law = contact_law(law_name, **{key: base}, materials={key: others} if others else {})
    got = _law_values(chain, law)
    err = np.max(np.abs(got[live] / target[live] - 1.0))
    if err > 1e-12:
        raise ValueError(
            f"{model}: lwa's per-material {key} (harmonic mean) cannot reproduce LAMMPS's "
            f"per-contact values on this chain (best fit off by {err:.2g} relative)"
        )
    return law


def _per_material(names, lower, live, target):
    """Per-material values whose harmonic means are ``target`` on the ``live`` contacts:
    like pairs first (exact), then unlike pairs with one side known; least squares in
    ``1/p`` for what remains. None if a value is not positive."""
    per = {}
    for c in live:
        if names[c] == lower[c]:
            per.setdefault(names[c], float(target[c]))
    for _ in range(len(live)):
        grown = False
        for c in live:
            a, b = names[c], lower[c]
            if (a in per) != (b in per):
                known, new = (a, b) if a in per else (b, a)
                x = 2.0 / target[c] - 1.0 / per[known]
                if x <= 0:
                    return None
                per[new] = float(1.0 / x)
                grown = True
        if not grown:
            break
    mats = sorted({names[c] for c in live} | {lower[c] for c in live})
    if all(m in per for m in mats):
        return per
    M = np.zeros((live.size, len(mats)))
    for row, c in enumerate(live):
        M[row, mats.index(names[c])] += 0.5
        M[row, mats.index(lower[c])] += 0.5
    x, *_ = np.linalg.lstsq(M, 1.0 / target[live], rcond=None)
    return None if np.any(x <= 0) else {m: float(1.0 / xm) for m, xm in zip(mats, x)}


def _law_values(chain, law: ContactLaw) -> np.ndarray:
    """The law's parameter per contact (``eta``, not ``eta sqrt(m_eff A)``, for Tsuji)."""
    if law.name == "tsuji":
        return contact_law("dashpot", gamma=law.params["eta"],
                           materials={"gamma": law.materials.get("eta", {})}
                           ).contact_parameters(chain, 1.0)[0]  # fmt: skip
    return law.contact_parameters(chain, 1.0)[0]


def lammps_from_lwa(chain, law, model: str, tsuji_sqrt2: bool = False) -> np.ndarray:
    """LAMMPS's coefficient for ``damping MODEL``, per contact, that gives ``law`` on
    ``chain`` (the inverse of :func:`lammps_contact_values`; NaN on contacts with no
    force).

    Raises
    ------
    ValueError
        If ``law`` is not the lwa law of ``model`` (:data:`LAMMPS_DAMPING`), or an
        ``eta`` has no coefficient of restitution.
    """
    from .contacts import parse_contact_law

    law = parse_contact_law(law)
    law_name, _, _ = _model(model)
    if law.name != law_name:
        raise ValueError(
            f"law={str(law)!r} is not allowed for LAMMPS's damping {model}; give {law_name}"
        )
    vals = _law_values(chain, law)
    live = np.asarray(chain.stiffness) > 0
    out = np.full(vals.size, np.nan)
    if model in ("tsuji", "coeff_restitution"):
        k = float(chain.exponent)
        for c in np.flatnonzero(live):
            out[c] = _e_from_eta(float(vals[c]), model, k, tsuji_sqrt2)
        return out
    f = _factor(chain, model)
    out[live] = vals[live] / f[live]
    return out
