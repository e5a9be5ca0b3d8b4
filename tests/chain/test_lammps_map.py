"""The map between LAMMPS's granular damping models and lwa's contact laws
(lwa.chain.lammps_map) and the Tsuji law it needs; no LAMMPS is used: the LAMMPS side is
written here from its formulas (gran_sub_mod_damping.cpp, version 22 Jul 2025)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lwa.chain import Record, hertz_chain, simulate
from lwa.chain.contacts import parse_contact_law
from lwa.chain.lammps_map import (
    LAMMPS_DAMPING,
    lammps_contact_values,
    lammps_from_lwa,
    lwa_from_lammps,
    restitution_eta,
    tsuji_eta,
)
from tests.support import DISSIPATIVE

pytestmark = DISSIPATIVE  # tests.support: one xdist worker compiles the kernels

COEFFS = {
    "velocity": 0.5,
    "mass_velocity": 4000.0,
    "viscoelastic": 1e8,
    "tsuji": 0.9,
    "coeff_restitution": 0.9,
}


def _chain(name):
    if ":" in name:
        return hertz_chain(name, cell="1:1", beads=12, gravity=False, wall=False)
    return hertz_chain(name, beads=12, gravity=False, wall=False)


def _meff(ch):
    m = ch.masses
    return m[:-1] * m[1:] / (m[:-1] + m[1:])


def _e_eff(ch):
    c = [(1 - m.poisson_ratio**2) / m.youngs_modulus for m in ch.materials]
    return 1 / (np.array(c[:-1]) + np.array(c[1:]))


def _lammps_damping_force(ch, model, coeff, c, d, w):
    """LAMMPS's F_damp = -eta_n v_n (v_n = -w) on contact c, from its formulas."""
    R = ch.radii
    reff = R[c] * R[c + 1] / (R[c] + R[c + 1])
    meff = _meff(ch)[c]
    a = math.sqrt(reff * d)
    fne = 4.0 / 3.0 * _e_eff(ch)[c] * a * d
    eta = {
        "velocity": lambda: coeff,
        "mass_velocity": lambda: coeff * meff,
        "viscoelastic": lambda: coeff * meff * a,
        "tsuji": lambda: tsuji_eta(coeff) * math.sqrt(meff * fne / d),
        "coeff_restitution": lambda: restitution_eta(coeff) * math.sqrt(meff * fne / d),
    }[model]()
    return eta * w, fne


@pytest.mark.parametrize("name", ["steel", "steel:ptfe"])
@pytest.mark.parametrize("model", list(COEFFS))
def test_lwa_law_is_lammps_force(name, model):
    """On the first two contacts (steel-steel, and steel-PTFE on the dimer), at two
    overlaps and two rates, lwa's mapped law gives LAMMPS's elastic + damping force to
    1e-12 of it; LAMMPS's viscoelastic damping on the dimer has no lwa law (refused)."""
    ch = _chain(name)
    if model == "viscoelastic" and name == "steel:ptfe":
        with pytest.raises(ValueError, match="viscoelastic: no positive per-material tau"):
            lwa_from_lammps(ch, model, COEFFS[model])
        return
    law = lwa_from_lammps(ch, model, COEFFS[model])
    assert law.name == LAMMPS_DAMPING[model][0]
    p1, p2, _ = law.contact_parameters(ch, 1.37)
    for c in (0, 1):
        for d in (1e-7, 2e-6):
            for w in (0.3, -0.2):
                fd, fne = _lammps_damping_force(ch, model, COEFFS[model], c, d, w)
                F, fe = law.forces(d, w, ch.stiffness[c], ch.exponent, p1[c], p2[c], clip=False)
                assert abs(float(fe) - fne) < 1e-12 * fne
                assert abs(float(F) - (fne + fd)) < 1e-12 * (fne + abs(fd))


@pytest.mark.parametrize(
    ("name", "model"),
    [(n, m) for n in ("steel", "steel:ptfe") for m in COEFFS
     if (n, m) != ("steel:ptfe", "viscoelastic")],  # no lwa law: test above
)  # fmt: skip
def test_round_trip(name, model):
    """LAMMPS's coefficient -> lwa's law -> LAMMPS's coefficient on every contact."""
    ch = _chain(name)
    c = COEFFS[model]
    back = lammps_from_lwa(ch, lwa_from_lammps(ch, model, c), model)
    assert np.isnan(back[-1])  # no wall: no last contact
    np.testing.assert_allclose(back[:-1], c, rtol=1e-12, atol=0)


def test_parameter_formulas():
    """The mapped parameters in closed form: dashpot gamma = eta_n0 (velocity) and
    eta_n0 m_a / 2 per material (mass_velocity: its harmonic mean is eta_n0 m_eff);
    viscoelastic tau = eta_n0 m_eff / (2 E_eff); tsuji eta = P(e)."""
    ch = _chain("steel:ptfe")
    m_s, m_p = ch.masses[1], ch.masses[2]
    law = lwa_from_lammps(ch, "mass_velocity", 4000.0)
    assert law.params["gamma"] == pytest.approx(4000.0 * m_s / 2, rel=1e-14)
    assert law.materials["gamma"]["ptfe"] == pytest.approx(4000.0 * m_p / 2, rel=1e-14)
    np.testing.assert_allclose(
        lammps_contact_values(ch, "mass_velocity", 4000.0)[:-1], 4000.0 * _meff(ch), rtol=1e-15
    )
    assert str(lwa_from_lammps(ch, "velocity", 0.5)) == "dashpot:gamma=0.5"
    st = _chain("steel")
    tau = lwa_from_lammps(st, "viscoelastic", 1e8).params["tau"]
    assert tau == pytest.approx(1e8 * _meff(st)[1] / (2 * _e_eff(st)[1]), rel=1e-13)
    eta = lwa_from_lammps(ch, "tsuji", 0.5).params["eta"]
    poly = 1.2728 - 4.2783 * 0.5 + 11.087 * 0.25 - 22.348 / 8 + 27.467 / 16 - 18.022 / 32
    assert eta == pytest.approx(poly + 4.8218 / 64, rel=1e-14)
    assert tsuji_eta(0.5, sqrt2=True) == pytest.approx(math.sqrt(2) * eta, rel=1e-15)


def test_restitution_eta():
    """coeff_restitution: -sqrt(5) ln e / sqrt(pi^2 + ln^2 e) for Hertz, -2 ln e / ... for
    Hooke; 0 at e = 1; the inverse gives e back."""
    for e in (0.1, 0.5, 0.9, 0.99):
        L = math.log(e)
        assert restitution_eta(e) == pytest.approx(-math.sqrt(5) * L / math.hypot(math.pi, L))
        assert restitution_eta(e, 1.0) == pytest.approx(-2 * L / math.hypot(math.pi, L))
    assert restitution_eta(1.0) == 0.0
    ch = _chain("steel")
    law = parse_contact_law(f"tsuji:eta={restitution_eta(0.3)!r}")
    assert lammps_from_lwa(ch, law, "coeff_restitution")[0] == pytest.approx(0.3, rel=1e-13)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda ch: lwa_from_lammps(ch, "hooke", 1.0), "model='hooke' is not allowed"),
        (lambda ch: lwa_from_lammps(ch, "tsuji", 1.5), "tsuji: e=1.5 is not allowed"),
        (lambda ch: lwa_from_lammps(ch, "velocity", -1.0), "velocity: coeff=-1.0"),
        (
            lambda ch: lammps_from_lwa(ch, "dashpot:gamma=1", "tsuji"),
            "not allowed for LAMMPS's damping tsuji; give tsuji",
        ),
        (
            lambda ch: lammps_from_lwa(ch, "tsuji:eta=5", "tsuji"),
            "tsuji: eta=5.0 is outside",
        ),
        (
            lambda ch: restitution_eta(0.5, 2.0),
            "coeff_restitution: k=2.0 is not allowed",
        ),
    ],
)
def test_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call(_chain("steel"))


def test_tsuji_law_parameters():
    """The Tsuji law's per-contact p1 is eta sqrt(m_eff A) (the bead's own mass at a wall),
    and its force rate is d/dt of its force (finite differences)."""
    ch = hertz_chain("steel:ptfe", beads=6, gravity=False)  # with a wall
    law = parse_contact_law("tsuji:eta=0.2,eta.ptfe=0.4")
    p1, _, code = law.contact_parameters(ch, 1.0)
    assert code == 5
    mix = 2 * 0.2 * 0.4 / 0.6
    m = ch.masses
    assert p1[0] == pytest.approx(0.2 * math.sqrt(m[0] * m[1] / (m[0] + m[1]) * ch.stiffness[0]))
    assert p1[1] == pytest.approx(mix * math.sqrt(m[1] * m[2] / (m[1] + m[2]) * ch.stiffness[1]))
    wall_eta = 2 * 0.4 * 0.2 / 0.6 if ch.names[-1] == "ptfe" else 0.2
    assert p1[-1] == pytest.approx(wall_eta * math.sqrt(m[-1] * ch.stiffness[-1]))
    d0, w0, a0, h = 1e-6, 0.3, -2e5, 1e-9
    A, k = ch.stiffness[1], ch.exponent

    def F(t):
        return float(law.forces(d0 + w0 * t + a0 * t * t / 2, w0 + a0 * t, A, k, p1[1], 0.0)[0])

    rate = float(law.force_rates(d0, w0, a0, A, k, p1[1], 0.0))
    assert rate == pytest.approx((F(h) - F(-h)) / (2 * h), rel=1e-6)


def test_tsuji_chain_against_dop853():
    """A struck 8-bead steel:PTFE chain against a wall with the Tsuji law: the state after
    0.1 ms agrees with DOP853 to 1e-8 of the striker's speed at 800 steps per period,
    and the energy balance closes."""
    from lwa.chain.simulate import shortest_period
    from tests.support.dissipative_reference import reference

    ch = hertz_chain("steel:ptfe", beads=8, gravity=False)
    spec = f"tsuji:eta={restitution_eta(0.9)!r}"
    law = parse_contact_law(spec)
    T = shortest_period(ch, 1.0)
    r = simulate(ch, 1.0, t_end=1e-4, damping=spec, dt=T / 800, record=Record(interval=1e-4))
    _, v, _, _, _ = reference(ch, law, 1.0, r.t, restart=False)
    assert np.max(np.abs(r.v[-1] - v[-1])) < 1e-8
    assert r.energy_drift < 1e-8
    assert 0.01 < r.dissipated_fraction < 0.9
