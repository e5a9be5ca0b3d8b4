"""The dissipative path (lwa.chain.contacts, lwa.chain.dissipative) against an independent
integration (SciPy's DOP853 on the same ODE written in numpy,
tests/support/dissipative_reference.py), its convergence order through contact openings, its
energy balance and the restitution calibration."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lwa.chain import Record, Striker, hertz_chain, simulate
from lwa.chain.contacts import parse_contact_law
from lwa.chain.dissipative import run_dissipative
from lwa.chain.simulate import estimate_peak_force, shortest_period
from tests.support import DISSIPATIVE
from tests.support.dissipative_reference import _forces, reference

pytestmark = DISSIPATIVE  # tests.support: one xdist worker compiles the kernels

LAWS = [
    "viscoelastic:tau=1e-7",
    "dashpot:gamma=0.5",
    "hunt-crossley:alpha=0.1",
    "power:gamma=5,alpha=1.75",
    "restitution:e=0.9",
]


def _pair():
    return hertz_chain("steel", beads=1, wall=False, gravity=False)


def _slope(spps, errs):
    """Least-squares slope of log(error) against log(steps per period)."""
    return -float(np.polyfit(np.log(spps), np.log(errs), 1)[0])


def _pair_errors(spec, spps, periods=3.0, rtol=1e-12):
    ch = _pair()
    law = parse_contact_law(spec)
    T = shortest_period(ch, 1.0)
    t_end = periods * T
    _, v_ref, _, _, _ = reference(ch, law, 1.0, [t_end], rtol=rtol)
    errs = []
    for spp in spps:
        ns = int(round(periods * spp))
        out = run_dissipative(
            ch, law, 0.0, Striker(1.0), dt=t_end / ns, n_steps=ns, every=ns, period=T,
            force_scale=estimate_peak_force(ch, 1.0),
        )  # fmt: skip
        errs.append(abs(out["v"][-1, 1] - v_ref[-1, 1]))
    return np.array(errs)


@pytest.mark.parametrize("spec", ["viscoelastic:tau=1e-6", "dashpot:gamma=0.5"])
def test_fourth_order_through_closing_and_opening(spec):
    """Two steel beads collide and part (3 shortest periods: the closing, the clip at which
    the total force reaches zero, the opening, free flight): the final velocity's error
    against DOP853 falls with a log-log slope of about 4."""
    spps = np.array([30, 60, 120, 240])
    errs = _pair_errors(spec, spps)
    slope = _slope(spps, errs)
    # measured: viscoelastic 4.2, dashpot 4.0 over 30..240 steps per period
    assert slope > 3.6, (slope, errs)


@pytest.mark.parametrize(
    "spec",
    [
        "viscoelastic:tau=1e-6",
        "dashpot:gamma=0.5",
        "power:gamma=0.5,alpha=1.75",
        "hunt-crossley:alpha=0.3",
        "restitution:e=0.9",
        "elastic",
        "tsuji:eta=0.2",
    ],
)
def test_fourth_order_at_every_opening(spec):
    """Every law through the closing, the loading and the opening (3 shortest periods):
    the final velocity's error against DOP853 falls as dt^4. Hunt-Crossley, restitution
    and the elastic law open at delta = 0 with a force ~ (t* - t)^(3/2) (their clip
    cannot act first: in a collision 1 + alpha w stays positive), integrated in the
    mapped time before the predicted opening; the others (Tsuji too: its damping
    ~ delta^(1/4) outlasts the elastic force) open at their clip. Measured
    fits over 20..80 steps per period: viscoelastic 3.80, dashpot 3.70, power 3.71,
    Hunt-Crossley 4.17, restitution 3.78, elastic 3.76, Tsuji 3.94 (without the mapped time before
    the opening: 2.31, 2.41 and 3.06 for the last three, errors 6.3e-8, 3.7e-8 and 2.5e-7
    at 20 steps). The reference at rtol 1e-13: at 1e-12 its own error (6e-13 for
    Hunt-Crossley) is reached by 120 steps per period."""
    spps = np.array([20, 30, 40, 60, 80])
    errs = _pair_errors(spec, spps, rtol=1e-13)
    assert _slope(spps, errs) > 3.5, (spec, errs)
    assert errs[-1] < 3e-11, (spec, errs)  # measured 5.9e-12 to 1.8e-11


def test_fourth_order_at_the_closing_alone():
    """The closing (F ~ (t - t*)^(1/2) for the viscoelastic law, a jump for the dashpot)
    integrated in the mapped time keeps the order: slope ~4 over the loading, up to a
    quarter period after the closing (measured 3.96 and 3.88 over 30..240 steps per
    period; without the mapped time the dashpot's was 2.0)."""
    spps = np.array([30, 60, 120, 240])
    for spec in ("viscoelastic:tau=1e-6", "dashpot:gamma=0.5"):
        errs = _pair_errors(spec, spps, periods=0.25)
        assert _slope(spps, errs) > 3.7, (spec, errs)


def test_restitution_measured_back():
    """A restitution law calibrated to e: a striker and one bead (equal masses, at rest
    after the collision only through the law) part with relative velocity e v0."""
    ch = _pair()
    for e in (0.9, 0.5):
        r = simulate(ch, 1.0, t_end=4 * shortest_period(ch, 1.0), damping=f"restitution:e={e}")
        v = r.v[-1]
        assert abs((v[1] - v[0]) / 1.0 - e) < 1e-6, (e, v)


def _sensor_at(sol, law, ch, p1, p2, t, j):
    n1 = ch.n_beads + 1
    y = sol(t)
    u, v = y[:n1], y[n1 : 2 * n1]
    d = (u - np.append(u[1:], 0.0))[j - 1 : j + 1]
    w = (v - np.append(v[1:], 0.0))[j - 1 : j + 1]
    A = ch.stiffness[j - 1 : j + 1]
    F, _ = _forces(law, d, w, A, ch.exponent, p1[j - 1 : j + 1], p2[j - 1 : j + 1])
    return float(F.mean())


@pytest.mark.parametrize("spec", LAWS)
def test_thirty_bead_chain_against_dop853(spec):
    """The 30-bead steel chain (striker 1.37 m/s, no gravity, no wall, sensors 5 and 15,
    0.2 ms) at the default accuracy: peak forces, speed and dissipated fraction agree
    with DOP853 (rtol 1e-12, peaks refined on its dense output) to 1e-6, the energy
    balance closes to 1e-8, and the final state agrees to 1e-8 of the striker's speed at
    a quarter of the default step."""
    from scipy.optimize import minimize_scalar

    from lwa.measure.sensors import summarize

    ch = hertz_chain("steel", beads=30, wall=False, gravity=False)
    law = parse_contact_law(spec)
    r = simulate(ch, 1.37, t_end=2e-4, damping=spec)
    s = summarize(r, [5, 15])
    u, v, W, Q, _ = reference(ch, law, 1.37, r.t, restart=False)
    sol = reference.sol
    p1, p2, _ = law.contact_parameters(ch, 1.37)
    peaks = []
    for j in (5, 15):
        f = np.array([_sensor_at(sol, law, ch, p1, p2, t, j) for t in r.t])
        i = int(np.argmax(f))
        m = minimize_scalar(
            lambda t, j=j: -_sensor_at(sol, law, ch, p1, p2, t, j),
            bounds=(r.t[i - 1], r.t[i + 1]),
            method="bounded",
            options={"xatol": 1e-16},
        )
        peaks.append((m.x, -m.fun))
    speed = ch.distance(5, 15) / (peaks[1][0] - peaks[0][0])
    A, k = ch.stiffness, ch.exponent
    pot = np.sum(A * np.maximum(u[-1] - np.append(u[-1][1:], 0.0), 0.0) ** (k + 1) / (k + 1))
    frac = (W[-1] - pot + Q[-1]) / r.energy_scale
    for (_, f_ref), f in zip(peaks, s.peak_force_N, strict=True):
        assert abs(f - f_ref) / f_ref < 1e-6
    assert abs(s.speed_m_per_s - speed) / speed < 1e-6
    assert abs(r.dissipated_fraction - frac) / frac < 1e-6
    assert 0.05 < r.dissipated_fraction < 0.9  # dissipative indeed
    assert r.energy_drift < 1e-8


@pytest.mark.parametrize("spec", LAWS)
def test_small_chain_against_dop853_to_1e8(spec):
    """A struck 8-bead steel:PTFE chain against a wall (unlike pairs, the harmonic-mean
    mixing, reflections, many openings): the state after 0.1 ms agrees with DOP853 to 1e-8
    of the striker's speed (velocities) at 800 steps per shortest period."""
    ch = hertz_chain("steel:ptfe", beads=8, gravity=False)
    law = parse_contact_law(spec)
    T = shortest_period(ch, 1.0)
    r = simulate(ch, 1.0, t_end=1e-4, damping=spec, dt=T / 800, record=Record(interval=1e-4))
    _, v, _, _, _ = reference(ch, law, 1.0, r.t, restart=False)
    assert np.max(np.abs(r.v[-1] - v[-1])) < 1e-8


def test_drag_energy_and_reference():
    """On-site drag with the elastic law: the dissipated energy is that of DOP853 and the
    balance closes."""
    ch = hertz_chain("steel", beads=6, wall=False, gravity=False)
    law = parse_contact_law("elastic")
    r = simulate(ch, 1.0, t_end=1e-4, drag=1.0, record=Record(interval=1e-4))
    u, v, W, Q, _ = reference(ch, law, 1.0, r.t, drag=1.0, restart=False)
    assert abs(r.parameters["drag_dissipated_J"] - Q[-1]) / Q[-1] < 1e-6
    assert np.max(np.abs(r.v[-1] - v[-1])) < 1e-7
    assert r.energy_drift < 1e-8


def test_sensor_force_is_the_total_force():
    """The sensor force of a damped run is the mean of the two total contact forces."""
    ch = hertz_chain("steel", beads=10, wall=False, gravity=False)
    r = simulate(ch, 1.0, t_end=5e-5, damping="dashpot:gamma=2")
    j = 4
    law = r.contact_law
    p1, p2 = r.law_parameters
    d = r.u[:, j - 1 : j + 1] - r.u[:, j : j + 2]
    w = r.v[:, j - 1 : j + 1] - r.v[:, j : j + 2]
    F, fe = law.forces(d, w, ch.stiffness[j - 1 : j + 1], ch.exponent, p1[j - 1 : j + 1], 0.0)
    assert np.array_equal(r.sensor_force(j), F.mean(axis=1))
    assert not np.allclose(F, fe)  # the damping term is in it


def test_save_load_roundtrip(tmp_path):
    from lwa.chain.io import load_result

    ch = hertz_chain("steel", beads=5, wall=False, gravity=False)
    r = simulate(ch, 1.0, t_end=3e-5, damping="viscoelastic:tau=1e-7,tau.steel=2e-7")
    path = tmp_path / "run.npz"
    r.save(path)
    q = load_result(path)
    assert str(q.contact_law) == str(r.contact_law)
    assert q.dissipated_fraction == r.dissipated_fraction
    assert np.array_equal(q.sensor_force(3), r.sensor_force(3))


def test_elastic_damping_is_the_elastic_path():
    """damping='elastic' (or restitution e=1) without drag runs the symplectic elastic path."""
    ch = hertz_chain("steel", beads=5, wall=False, gravity=False)
    a = simulate(ch, 1.0, t_end=3e-5)
    b = simulate(ch, 1.0, t_end=3e-5, damping="elastic")
    assert b.method == a.method == "bm4" and np.array_equal(a.u, b.u)
    assert math.isclose(b.dissipated_fraction, 0.0)


@pytest.mark.parametrize("k, measured", [(2.0, 3.67), (2.5, 3.44)])
def test_tsuji_at_other_exponents_against_dop853(k, measured):
    """The Tsuji law (damping ~ delta^((k-1)/2), the branching force evaluation) at k = 2
    and 5/2: a non-dimensional striker on 3 beads, 3 shortest periods (closings, clips,
    openings): the largest velocity error against DOP853 at 20..80 steps per period
    falls with a slope of about 4 (measured 3.67 and 3.44; 1.2e-8 and 1.5e-8 at 80)."""
    from lwa.chain import nondimensional_chain

    ch = nondimensional_chain([1.0], beads=3, k=k, striker_mass=1.0)
    law = parse_contact_law("tsuji:eta=0.2")
    T = shortest_period(ch, 1.0)
    t_end = 3.0 * T
    _, v_ref, _, _, _ = reference(ch, law, 1.0, [t_end], rtol=1e-13)
    spps = np.array([20, 30, 40, 60, 80])
    errs = []
    for spp in spps:
        ns = int(round(3.0 * spp))
        out = run_dissipative(
            ch, law, 0.0, Striker(1.0), dt=t_end / ns, n_steps=ns, every=ns, period=T,
            force_scale=estimate_peak_force(ch, 1.0),
        )  # fmt: skip
        errs.append(np.max(np.abs(out["v"][-1] - v_ref[-1])))
    assert _slope(spps, errs) > measured - 0.15, (k, errs)
    assert errs[-1] < 3e-8, (k, errs)


@pytest.mark.parametrize("a", [0.25 * i for i in range(17)])
def test_quarter_power_is_pow_to_a_few_ulp(a):
    """The branch-free ``x^a`` of the power law's passes (square roots and products, for
    a multiple of 1/4 in [0, 4]) agrees with ``x**a`` to 4 ulp over 10 decades."""
    from lwa.chain.dissipative import _qpow

    x = np.concatenate([[0.0, 1.0], np.logspace(-6, 4, 201)])
    got = np.array([_qpow(float(xi), a) for xi in x])
    ref = x**a
    assert np.all(np.abs(got - ref) <= 4 * np.spacing(np.maximum(ref, 1e-300)))


def test_power_law_passes_against_the_general_passes(monkeypatch):
    """At k = 3/2 an exponent that is a multiple of 1/4 selects the branch-free passes,
    and they give the general passes' run (the branching force evaluation, with the same
    ``|w|^alpha``) to the bit: a struck 40-bead chain with gravity and a wall, 0.4 ms.
    Other exponents and k run the general passes."""
    from lwa.chain import dissipative

    assert dissipative.make_stepper(4, 1.5, 0.0, alpha=1.75).passes == "power"
    assert dissipative.make_stepper(4, 1.5, 0.0, alpha=1.7).passes == "general"
    assert dissipative.make_stepper(4, 2.0, 0.0, alpha=1.75).passes == "general"
    assert dissipative.make_stepper(4, 1.5, 0.0).passes == "general"
    ch = hertz_chain("steel", beads=40)
    spec = "power:gamma=5,alpha=1.75"
    fast = simulate(ch, 1.37, t_end=4e-4, damping=spec, record=Record(interval=1e-5))
    orig = dissipative.make_stepper

    calls = []

    def general(code, k, drag, method="rk4", alpha=None):
        s = orig(code, k, drag, method, alpha=None)
        calls.append(s.passes)
        return s

    monkeypatch.setattr(dissipative, "make_stepper", general)
    slow = simulate(ch, 1.37, t_end=4e-4, damping=spec, record=Record(interval=1e-5))
    assert calls == ["general"]  # the second run took the general passes
    assert np.array_equal(np.asarray(fast.overlaps), np.asarray(slow.overlaps))
    assert fast.dissipated_fraction == slow.dissipated_fraction > 0.05
