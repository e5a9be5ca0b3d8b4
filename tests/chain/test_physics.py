"""Physics and numerics of the discrete chain solver (lwa.chain)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lwa.chain import (
    MATERIALS,
    BeadKick,
    Record,
    Refinement,
    StopAtBead,
    hertz_chain,
    hertz_coefficient,
    nondimensional_chain,
    simulate,
    static_residual,
    static_state,
    wall_coefficient,
)
from lwa.chain.kernels import accelerations, law_kind
from lwa.measure.sensors import summarize


@pytest.fixture(scope="module")
def dimer_run():
    ch = hertz_chain("steel:ptfe", cell="1:1", beads=38, gravity=False)
    return simulate(ch, 1.37)


def test_hertz_coefficient_matches_eq_motion():
    s, p = MATERIALS["steel"], MATERIALS["ptfe"]
    R = s.radius
    expected = (
        4
        * s.youngs_modulus
        * p.youngs_modulus
        * np.sqrt(R * R / (2 * R))
        / (
            3
            * (
                p.youngs_modulus * (1 - s.poisson_ratio**2)
                + s.youngs_modulus * (1 - p.poisson_ratio**2)
            )
        )
    )
    assert hertz_coefficient(s, p) == pytest.approx(expected, rel=1e-14)
    assert hertz_coefficient(p, s) == pytest.approx(expected, rel=1e-14)
    # infinite-radius wall: R_eff = R_bead
    assert wall_coefficient(s, s) == pytest.approx(np.sqrt(2) * hertz_coefficient(s, s), 1e-14)


def test_chain_pattern_and_indexing():
    ch = hertz_chain("steel:ptfe", cell="2:1", beads=7, striker="glass")
    assert ch.names == ("glass", "steel", "steel", "ptfe", "steel", "steel", "ptfe", "steel")
    tri = hertz_chain("steel:bronze:ptfe", cell="1:1:1", beads=6)
    assert tri.names[1:] == ("steel", "bronze", "ptfe") * 2
    seq = hertz_chain(sequence=["ptfe", "steel"], striker=None)
    assert seq.n_beads == 2 and seq.stiffness[0] == 0
    assert ch.distance(1, 4) == pytest.approx(3 * 4.76e-3, rel=1e-12)


@pytest.mark.parametrize("gravity", [False, True])
def test_energy_drift_default_settings(gravity):
    ch = hertz_chain("steel:ptfe", cell="1:1", beads=38, gravity=gravity)
    r = simulate(ch, 1.37)
    assert r.energy_drift < 1e-8
    assert r.n_steps > 0 and r.t[-1] > 0


def test_energy_drift_warns():
    ch = hertz_chain("steel", beads=10, gravity=False)
    with pytest.warns(RuntimeWarning, match="energy drift"):
        simulate(ch, 1.0, method="verlet", steps_per_period=10, energy_tolerance=1e-9)


def test_momentum_conserved_before_wall(dimer_run):
    r = dimer_run
    m = r.chain.masses
    p = r.v @ m
    before = r.wall_force == 0
    before &= np.cumsum(~before) == 0  # until the wall is first touched
    assert before.sum() > 100
    np.testing.assert_allclose(p[before], m[0] * 1.37, rtol=1e-12)


def test_static_equilibrium_residual():
    ch = hertz_chain(
        "steel:ptfe", cell="2:1", beads=30, gravity=True, precompression=0.5, striker=None
    )
    st = static_state(ch)
    res = static_residual(ch, st.displacements)
    w = st.forces[-1]
    assert np.max(np.abs(res[1:])) < 1e-12 * w
    # wall carries weight of all beads + precompression
    assert w == pytest.approx(ch.masses[1:].sum() * ch.gravity + 0.5, rel=1e-14)
    a = accelerations(
        st.displacements,
        ch.stiffness,
        ch.exponent,
        law_kind(ch.exponent),
        1 / ch.masses,
        ch.external_forces,
    )
    assert np.max(np.abs(a[1:])) < 1e-9 * ch.gravity
    # overlaps follow (W/A)^(2/3), bottom-up
    assert st.overlaps[5] == pytest.approx((st.forces[5] / ch.stiffness[5]) ** (2 / 3), 1e-14)


def test_striker_starts_touching_and_feels_gravity():
    ch = hertz_chain("steel", beads=5, gravity=True)
    st = static_state(ch)
    assert st.displacements[0] == st.displacements[1]
    assert ch.external_forces[0] == pytest.approx(ch.masses[0] * ch.gravity)


def test_scale_invariance_without_gravity():
    ch = hertz_chain("steel:ptfe", cell="1:1", beads=30, gravity=False)
    lam = 8.0
    s1 = summarize(simulate(ch, 0.5), [10, 20])
    s2 = summarize(simulate(ch, 0.5 * lam), [10, 20])
    assert s2.speed_m_per_s / s1.speed_m_per_s == pytest.approx(lam**0.2, rel=1e-9)
    for f1, f2 in zip(s1.peak_force_N, s2.peak_force_N, strict=True):
        assert f2 / f1 == pytest.approx(lam**1.2, rel=1e-9)
    assert s2.fwhm_beads == pytest.approx(s1.fwhm_beads, rel=1e-9)


def _smooth_final(method, n_steps, t_end=2e-4):
    # strongly precompressed chain: contacts never open, the flow is smooth
    ch = hertz_chain(
        "steel:ptfe", cell="1:1", beads=8, gravity=False, precompression=20.0, striker=None
    )
    r = simulate(
        ch,
        BeadKick(0.02),
        method=method,
        t_end=t_end,
        dt=t_end / n_steps,
        energy_tolerance=1.0,
        refinement=Refinement(startup=1, events=1),
    )
    assert r.n_steps == n_steps
    return r.u[-1]


@pytest.mark.parametrize("method,order", [("verlet", 2), ("yoshida4", 4), ("bm4", 4)])
def test_order_of_convergence(method, order):
    ref = _smooth_final("bm4", 4000)
    steps = [50, 100, 200, 400] if method == "verlet" else [25, 50, 100, 200]
    errs = [np.max(np.abs(_smooth_final(method, n) - ref)) for n in steps]
    slope = -np.polyfit(np.log(steps), np.log(errs), 1)[0]
    assert abs(slope - order) < 0.25, (errs, slope)


def test_kernel_against_dop853():
    ch = hertz_chain("steel:ptfe", cell="1:1", beads=6, gravity=True, striker="steel")
    t_end = 1.5e-4
    r = simulate(ch, 1.0, t_end=t_end, record=Record(interval=5e-6))
    m, A, f = ch.masses, ch.stiffness, ch.external_forces
    n1 = m.size

    def rhs(t, y):
        u, v = y[:n1], y[n1:]
        lower = np.append(u[1:], 0.0)
        F = A * np.maximum(u - lower, 0.0) ** 1.5
        acc = f - F
        acc[1:] += F[:-1]
        return np.concatenate([v, acc / m])

    y0 = np.concatenate([r.u[0], r.v[0]])
    sol = solve_ivp(rhs, (0, r.t[-1]), y0, method="DOP853", t_eval=r.t, rtol=1e-12, atol=1e-18)
    scale = np.max(np.abs(sol.y[:n1]))
    np.testing.assert_allclose(r.u, sol.y[:n1].T, rtol=0, atol=1e-7 * scale)
    vscale = np.max(np.abs(sol.y[n1:]))
    np.testing.assert_allclose(r.v, sol.y[n1:].T, rtol=0, atol=1e-6 * vscale)


def test_nondimensional_dimer_general_k_and_stop():
    ch = nondimensional_chain([1.0, 0.5], beads=120, k=2.5)
    r = simulate(ch, BeadKick(1.0), record=Record(interval=0.5), observers=[StopAtBead(80)])
    assert r.stopped_early
    assert r.energy_drift < 1e-8
    Fd = r.contact_forces[-1, :-1]
    assert np.argmax(Fd) >= 80
    assert r.overlaps.shape == r.u.shape and r.v.shape == r.u.shape
    # the striker placeholder never moves
    assert np.all(r.u[:, 0] == 0)


def test_nondimensional_matches_equation_eq1():
    # m1 u'' = (w - u)^k - (u - w_prev)^k with the compressive sign convention
    ch = nondimensional_chain([1.0, 0.5], beads=4, k=2.0)
    u = np.array([0.0, 0.3, 0.1, 0.05, 0.0])
    a = accelerations(
        u, ch.stiffness, ch.exponent, law_kind(2.0), 1 / ch.masses, ch.external_forces
    )
    assert a[2] == pytest.approx(((0.3 - 0.1) ** 2 - (0.1 - 0.05) ** 2) / 0.5, rel=1e-14)


def test_paper_speeds_dimer_and_monomer():
    s = summarize(simulate(hertz_chain("steel:ptfe", cell="1:1", beads=38), 1.37), [13, 24])
    assert 155 < s.speed_m_per_s < 180  # paper: 168.1 m/s (numerics)
    m = summarize(simulate(hertz_chain("steel", beads=38), 1.37), [13, 24])
    assert 680 < m.speed_m_per_s < 720  # paper: "almost 700 m/s"
    assert m.fwhm_beads_mean == pytest.approx(2.06, abs=0.06)  # paper: 2.06 beads


def _event_final(k, method, n_steps, event_refinement, t_end=40.0):
    # a striker hits a 12-bead dimer: contacts close and open (events) and the beads
    # separate; the final state carries the error of every event
    ch = nondimensional_chain([1.0, 0.5], beads=12, k=k, striker_mass=1.0)
    r = simulate(
        ch,
        0.1,
        method=method,
        t_end=t_end,
        dt=t_end / n_steps,
        energy_tolerance=1.0,
        refinement=Refinement(events=event_refinement),
    )
    return np.concatenate([r.u[-1], r.v[-1]])


@pytest.mark.parametrize("k", [1.5, 2.0])
def test_event_refinement_default_per_method(k):
    """The default event refinement is on for bm4 and off for Verlet, as measured here.

    An event costs O(dt^(k+1)), below Verlet's O(dt^2) for k > 1: Verlet converges with
    slope 2 without the refinement and the refinement changes its error by less than a
    factor 1.5 (measured 0.90-0.99 at k = 1.5, 0.94-0.99 at k = 2); bm4 without it
    loses its order and the refinement gains more than 40x (measured 470-2060x at
    k = 1.5, 49-205x at k = 2).
    """
    ref = _event_final(k, "bm4", 64000, 16)
    steps = [2000, 4000, 8000]
    off = [np.max(np.abs(_event_final(k, "verlet", n, 1) - ref)) for n in steps]
    on = [np.max(np.abs(_event_final(k, "verlet", n, 16) - ref)) for n in steps]
    slope = -np.polyfit(np.log(steps), np.log(off), 1)[0]
    assert abs(slope - 2.0) < 0.1, (off, slope)
    for a, b in zip(on, off, strict=True):
        assert 1 / 1.5 < a / b < 1.5, (on, off)
    bm_off = [np.max(np.abs(_event_final(k, "bm4", n, 1) - ref)) for n in (500, 1000)]
    bm_on = [np.max(np.abs(_event_final(k, "bm4", n, 16) - ref)) for n in (500, 1000)]
    for a, b in zip(bm_on, bm_off, strict=True):
        assert a * 40 < b, (bm_on, bm_off)
    ch = nondimensional_chain([1.0, 0.5], beads=4, k=k, striker_mass=1.0)
    for method, expected in (("verlet", 1), ("bm4", 16), ("yoshida4", 16)):
        r = simulate(ch, 0.1, method=method, t_end=1.0, energy_tolerance=1.0)
        assert r.parameters["event_refinement"] == expected
