"""The piston excitation (lwa.chain.piston, its path in lwa.chain.dissipative): motion at V,
the energy closure with the piston's work, an independent integration, inputs."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lwa.chain import Piston, Record, StopAtBead, hertz_chain, nondimensional_chain, simulate
from lwa.chain.piston import front_state
from tests.support import DISSIPATIVE

pytestmark = DISSIPATIVE  # tests.support: one xdist worker compiles the kernels

V = 0.1


def _chain(k=1.5, beads=30, masses=(1.0,)):
    return nondimensional_chain(masses, beads=beads, k=k, striker_mass=1.0)


def simulate_piston(chain, velocity, **kw):
    """The piston's run through lwa.chain.simulate (``sample_interval`` as a Record)."""
    if "sample_interval" in kw:
        kw["record"] = Record(interval=kw.pop("sample_interval"))
    return simulate(chain, Piston(velocity), progress=False, **kw)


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


def test_bad_inputs():
    with pytest.raises(ValueError, match="velocity=-1"):
        Piston(-1)
    with pytest.raises(ValueError, match="velocity=nan"):
        simulate_piston(_chain(), float("nan"))
    with pytest.raises(ValueError, match="stiffness\\[0\\] = 0"):
        simulate_piston(nondimensional_chain(1.0, beads=5), V)
    with pytest.raises(ValueError, match="t_end=-1"):
        simulate_piston(_chain(), V, t_end=-1.0)
    with pytest.raises(ValueError, match="StopAtBead.* is not allowed with Piston"):
        simulate_piston(_chain(), V, observers=[StopAtBead(5)])
    with pytest.raises(ValueError, match="method='verlet' is not allowed with Piston"):
        simulate_piston(_chain(), V, method="verlet")
    with pytest.raises(ValueError, match=r"Record\(.*beads=\(3,\).* is not allowed with Piston"):
        simulate_piston(_chain(), V, record=Record(beads=[3]))
