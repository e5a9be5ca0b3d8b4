"""The piston excitation (lwa.chain.piston, lwa.chain.dissipative), the measured shock
front (lwa.measure.shock) and the measured critical damping (lwa.compare.shock)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lwa.chain import hertz_chain, nondimensional_chain, simulate
from lwa.chain.piston import Piston, front_state, simulate_piston
from lwa.compare.shock import piston_front
from lwa.exact.shock import critical_g, front_exponents, law_parameter, shock_state
from lwa.measure.shock import (
    bisect_transition,
    count_oscillations,
    measure_front,
    tail_exponents,
)

V = 0.1


def _chain(k=1.5, beads=30, masses=(1.0,)):
    return nondimensional_chain(masses, beads=beads, k=k, striker_mass=1.0)


@pytest.mark.parametrize(
    "law", ["dashpot:gamma=0.05", "viscoelastic:tau=0.3", "hunt-crossley:alpha=2", None]
)
def test_piston_moves_at_its_velocity_and_closes_the_energy_balance(law):
    """u_0 = V t (to round-off), v_0 = V exactly; kinetic + elastic + dissipated -
    piston work stays at 0 to 1e-8 of the piston's work."""
    r = simulate_piston(_chain(), V, damping=law, t_end=30.0)
    assert np.all(r.v[:, 0] == V)
    assert np.max(np.abs(r.u[:, 0] - V * r.t)) < 1e-12 * V * r.t[-1]
    assert r.energy_drift < 1e-8
    assert r.parameters["piston_work_J"] > 0
    assert r.energy_scale == pytest.approx(r.parameters["piston_work_J"], rel=1e-12)


def test_energy_closure_with_drag_and_a_dimer():
    """Drag on the beads (the piston feels none, moves at V) and a 1:1 dimer."""
    r = simulate_piston(_chain(masses=(1.0, 0.5)), V, damping="dashpot:gamma=0.05", drag=0.01,
                        t_end=30.0)  # fmt: skip
    assert np.all(r.v[:, 0] == V)
    assert r.energy_drift < 1e-8
    assert r.parameters["drag_dissipated_J"] > 0


def test_energy_closure_of_an_si_chain_with_gravity_and_a_wall():
    """Steel, 20 beads, gravity, wall: the piston's weight is not counted (it is driven);
    the closure holds through the reflection at the wall (3 crossing times)."""
    ch = hertz_chain("steel", beads=20, striker="steel")
    r = simulate_piston(ch, 0.1, damping="viscoelastic:tau=1e-6")
    assert r.energy_drift < 1e-8
    r = simulate_piston(ch, 0.1, damping="viscoelastic:tau=1e-6", t_end=3 * r.t[-1])
    assert r.energy_drift < 1e-8
    assert np.max(r.wall_force) > 2 * front_state(ch, 0.1)[0]


def test_piston_work_is_the_integral_of_the_contact_force():
    """W_p against the trapezoidal integral of V F_0 over the record of every step
    (independent of the integrator's accumulator; F_0(0+) = gamma V, the dashpot's jump at
    the closing). The quadrature's own error: 3.6e-8, 6.2e-9, 1.1e-9 at dt = 0.02, 0.01,
    0.005."""
    r = simulate_piston(_chain(), V, damping="dashpot:gamma=0.05", t_end=20.0, dt=0.01)
    F = r.contact_force(0)
    F[0] = 0.05 * V
    W = np.trapezoid(V * F, r.t)
    assert r.parameters["piston_work_J"] == pytest.approx(W, rel=2e-8)


def _reference(k, gamma, beads, t_eval):
    """Independent reference: SciPy DOP853 on the piston-driven monomer, dashpot."""

    def rhs(t, y):
        uu = np.concatenate([[V * t], y[:beads]])
        vv = np.concatenate([[V], y[beads:]])
        r = np.maximum(uu[:-1] - uu[1:], 0)
        F = np.maximum(0, r**k + np.where(r > 0, gamma * (vv[:-1] - vv[1:]), 0))
        acc = F.copy()
        acc[:-1] -= F[1:]
        return np.concatenate([y[beads:], acc])

    s = solve_ivp(rhs, (0, t_eval[-1]), np.zeros(2 * beads), "DOP853", t_eval=t_eval,
                  rtol=1e-12, atol=1e-15)  # fmt: skip
    return s.y[:beads].T


def test_piston_chain_against_an_independent_integration():
    beads, gamma = 25, 0.05
    r = simulate_piston(_chain(beads=beads), V, damping=f"dashpot:gamma={gamma}", t_end=20.0,
                        sample_interval=0.5)  # fmt: skip
    u_ref = _reference(1.5, gamma, beads, r.t)
    assert np.max(np.abs(r.u[:, 1:] - u_ref)) < 1e-8 * V * r.t[-1]


def test_far_state_is_the_rankine_hugoniot_state():
    """At contact 40 of 120 (g = 0.5, k = 3/2, monotone), when the front is 75 contacts
    on: the overlap is r_f and beads 1..34 move at V to 1e-4 (the slowly relaxing
    remnant of the piston's start is 3e-5 there)."""
    m, r = piston_front(1.5, 0.5)
    assert abs(m.far_state) < 1e-4
    assert np.max(np.abs(r.v[-1, 1:35] / V - 1)) < 1e-4
    F, c = front_state(r.chain, V)
    st = shock_state(V, 1.0, 1.5)
    assert F == pytest.approx(st.strain**1.5, rel=1e-13)
    assert c == pytest.approx(st.speed, rel=1e-13)


def test_measured_transition_k15():
    """The measured transition (docs/dissipation_theory.md): at k = 3/2, contact 40 of 120,
    threshold 1e-3, the oscillation count drops to zero at g = 0.2231 (bisection bracket
    +-0.0003): it oscillates at 0.2231 - 0.0015 and not at 0.2231 + 0.0015, i.e. 15 %
    below the lattice g_c = 0.2632 (and 33 % below the long-wave 1/3)."""
    lo, hi = piston_front(1.5, 0.2216)[0], piston_front(1.5, 0.2246)[0]
    assert lo.oscillations > 0 and lo.overshoot > 1e-3
    assert hi.oscillations == 0
    assert 0.2246 < 0.9 * critical_g(1.0, 1.5)


@pytest.mark.parametrize(
    "law, measured", [("dashpot", 0.2441), ("hunt-crossley", 0.3987)], ids=["dashpot", "hc"]
)
def test_measured_transition_k2(law, measured):
    """k = 2, contact 40 of 120, threshold 1e-3 (bisection bracket +-0.0003): the dashpot's
    count drops to zero at g = 0.2441, 39 % below the lattice g_c = 0.3979; the
    Hunt-Crossley law's at 0.3987, 0.2 % above it (docs/dissipation_theory.md)."""
    lo = piston_front(2.0, measured - 0.0015, law=law)[0]
    hi = piston_front(2.0, measured + 0.0015, law=law)[0]
    assert lo.oscillations > 0
    assert hi.oscillations == 0


def test_tail_holds_the_lattice_complex_root_where_the_count_is_zero():
    """k = 3/2, dashpot, g = 0.9 g_c (above the measured transition, 0.85 g_c): no
    half-oscillation beyond 1e-3, but the matrix pencil of the tail finds the lattice's
    complex root 1.804 + 2.610i (fitted 1.811 + 2.487i: 3.9 % of |lambda|; at 0.6 g_c the
    fit is within 0.1 %)."""
    g = 0.9 * critical_g(1.0, 1.5)
    m, r = piston_front(1.5, g, beads=160)
    assert m.oscillations == 0
    pred = front_exponents(g, 1.0, 1.5)[0]
    assert pred.imag > 0
    fit = [z for z in tail_exponents(r, 40) if z.imag > 0.5]
    assert min(abs(z - pred) for z in fit) < 0.05 * abs(pred)


def test_front_is_narrowest_near_the_transition():
    """k = 3/2, contact 30 of 70: the settling width (rise + oscillations beyond 1e-3) is
    11.19, 5.37 and 10.07 contacts at g = 0.1, 0.2, 0.3 (narrowest near the transition,
    0.22), while the 10-90 % rise grows with g (1.45, 2.23, 3.26)."""
    m = [piston_front(1.5, g, beads=70, contact=30)[0] for g in (0.1, 0.2, 0.3)]
    assert m[1].settling < 0.6 * min(m[0].settling, m[2].settling)
    assert m[0].width < m[1].width < m[2].width
    assert [x.oscillations > 0 for x in m] == [True, True, False]


@pytest.mark.parametrize("law", ["dashpot", "viscoelastic", "hunt-crossley"])
def test_front_is_scale_free(law):
    """At fixed g the front does not depend on the piston's speed (docs: r -> R r,
    t -> R^(-(k-1)/2) t): V = 0.1 and 0.7 give the same overshoot and widths to 1e-9."""
    a = piston_front(1.5, 0.2216, law=law, velocity=0.1, beads=70, contact=30)[0]
    b = piston_front(1.5, 0.2216, law=law, velocity=0.7, beads=70, contact=30)[0]
    assert a.oscillations == b.oscillations > 0
    assert abs(a.overshoot - b.overshoot) < 1e-9
    assert a.width == pytest.approx(b.width, rel=1e-9)
    assert a.settling == pytest.approx(b.settling, rel=1e-9)


def test_count_and_bisection():
    assert count_oscillations([-0.5, -0.1, 0.02, -0.0005, 0.003, -0.002], 1e-3) == 2
    assert count_oscillations([-0.5, -0.1, -0.01, -0.0001], 1e-3) == 0
    lo, hi = bisect_transition(lambda p: p < 0.3, 0.0, 1.0, 1e-3)
    assert lo < 0.3 <= hi and hi - lo <= 1e-3
    with pytest.raises(ValueError, match="lo=0.5"):
        bisect_transition(lambda p: p < 0.3, 0.5, 1.0, 1e-3)


def test_law_parameter_inverts_the_linearised_damping():
    st = shock_state(V, 1.0, 2.0)
    assert law_parameter("dashpot", 0.3, V, 1.0, 2.0) * st.speed / st.kappa == pytest.approx(0.3)
    assert law_parameter("hunt-crossley", 0.3, V, 1.0, 2.0) * st.strain**2 == pytest.approx(
        0.3 * st.kappa / st.speed
    )


def test_bad_inputs():
    with pytest.raises(ValueError, match="velocity=-1"):
        Piston(-1)
    with pytest.raises(ValueError, match="velocity=nan"):
        simulate_piston(_chain(), float("nan"))
    with pytest.raises(ValueError, match="stiffness\\[0\\] = 0"):
        simulate_piston(nondimensional_chain(1.0, beads=5), V)
    with pytest.raises(ValueError, match="t_end=-1"):
        simulate_piston(_chain(), V, t_end=-1.0)
    with pytest.raises(ValueError, match="chain="):
        simulate_piston("steel", V)
    r = simulate(_chain(beads=5), 0.1, t_end=5.0, damping="dashpot:gamma=0.01")
    with pytest.raises(ValueError, match="result.kick='striker'"):
        measure_front(r, 2)
    rp = Piston(V).run(_chain(beads=10), t_end=5.0)
    with pytest.raises(ValueError, match="contact=0"):
        measure_front(rp, 0)
    with pytest.raises(ValueError, match="has not reached contact 8"):
        measure_front(rp, 8)
    with pytest.raises(ValueError, match="threshold=2"):
        measure_front(rp, 1, threshold=2)
