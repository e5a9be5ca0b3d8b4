"""Steady shocks of the damped chain (lwa.exact.shock): the Rankine-Hugoniot state, the
front exponents against an independent piston-driven integration, the critical damping."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lwa.exact.shock import (
    _det,
    critical_damping,
    critical_g,
    front_exponents,
    law_parameter,
    shock_state,
)


def _piston_chain(k, g, vp=0.1, beads=70, contacts=60.0):
    """Independent reference: a monomer driven by a piston (DOP853), dashpot contacts."""
    st = shock_state(vp, 1.0, k)
    gam = g * st.kappa / st.speed

    def rhs(t, y):
        uu = np.concatenate([[vp * t], y[:beads]])
        vv = np.concatenate([[vp], y[beads:]])
        r = np.maximum(uu[:-1] - uu[1:], 0)
        F = np.maximum(0, r**k + np.where(r > 0, gam * (vv[:-1] - vv[1:]), 0))
        acc = F.copy()
        acc[:-1] -= F[1:]
        return np.concatenate([y[beads:], acc])

    T = contacts / st.speed
    dt = 0.25 / st.speed
    ts = np.arange(0, T, dt)
    s = solve_ivp(rhs, (0, T), np.zeros(2 * beads), "DOP853", t_eval=ts, rtol=1e-12, atol=1e-15)
    return st, ts, s.y, dt


def _pencil(x, order):
    """Matrix-pencil exponents of a sampled sum of exponentials."""
    L = len(x) // 2
    Y = np.array([x[i : i + L + 1] for i in range(len(x) - L)])
    _, _, Vh = np.linalg.svd(Y, full_matrices=False)
    V = Vh[:order].conj().T
    return np.linalg.eigvals(np.linalg.pinv(V[:-1]) @ V[1:])


@pytest.mark.parametrize("k", [1.5, 2.0])
@pytest.mark.parametrize("omega", [1.0, 0.5])
def test_rankine_hugoniot(k, omega):
    st = shock_state(0.07, omega, k)
    assert st.speed * st.strain == pytest.approx(0.07, rel=1e-14)
    assert st.mean_mass * st.speed**2 * st.strain == pytest.approx(st.strain**k, rel=1e-14)


def test_piston_chain_reaches_the_rankine_hugoniot_state():
    st, ts, y, _ = _piston_chain(1.5, 0.5)
    r = (y[29] - y[30]) / st.strain  # contact 30, long after the front passed
    assert r[-1] == pytest.approx(1.0, abs=2e-3)


@pytest.mark.parametrize("g", [0.1, 0.2])
def test_front_exponent_is_the_lattice_root(g):
    """The decay and wavenumber of the front behind the shock (k = 3/2): a matrix-pencil
    fit of the strain at one contact after the front passes, against the lattice root."""
    k = 1.5
    st, ts, y, dt = _piston_chain(k, g)
    r = (y[34] - y[35]) / st.strain
    i0 = int(np.argmax(r > 0.999))
    x = r[i0 : i0 + int(18 / (st.speed * dt))] - 1
    lam = -np.log(_pencil(x, 5).astype(complex)) / (st.speed * dt)
    fitted = [z for z in lam if abs(z.imag) > 0.5]
    pred = front_exponents(g, 1.0, k)[0]
    assert pred.imag > 0
    best = min(fitted, key=lambda z: abs(complex(z.real, abs(z.imag)) - pred))
    assert abs(complex(best.real, abs(best.imag)) - pred) < 0.02 * abs(pred)


@pytest.mark.parametrize("omega", [1.0, 0.5])
@pytest.mark.parametrize("g", [0.05, 0.3, 1.0])
def test_roots_solve_the_lattice_equation(omega, g):
    roots = front_exponents(g, omega, 1.5)
    assert roots and all(z.real > 0 for z in roots)
    for z in roots:
        d, _ = _det(np.array([z]), g, omega, 1.5)
        assert abs(d[0]) < 1e-9 * (abs(z) ** 4 + abs(np.cosh(z)) ** 2 + 1)


@pytest.mark.parametrize("k", [1.5, 2.0, 2.5])
def test_longwave_critical_value_of_the_monomer(k):
    assert critical_g(1.0, k, "longwave") == pytest.approx(math.sqrt((k - 1) / (3 * k)), rel=1e-14)


def test_lattice_tends_to_longwave_as_k_tends_to_one():
    """Near k = 1 the front exponents are small (long waves): the two agree."""
    a, b = critical_g(1.0, 1.01, "longwave"), critical_g(1.0, 1.01, "lattice")
    assert b == pytest.approx(a, rel=0.01)
    # at k = 3/2 they do not (|lambda| ~ 2 per contact): stated in the docs
    assert critical_g(1.0, 1.5) == pytest.approx(0.26325, rel=1e-4)


def test_critical_parameters_of_the_laws():
    st = shock_state(0.1, 1.0, 1.5)
    g = critical_g(1.0, 1.5)
    assert critical_damping("dashpot", 0.1) == pytest.approx(g * st.kappa / st.speed)
    assert critical_damping("viscoelastic", 0.1) == pytest.approx(g / st.speed)
    assert critical_damping("hunt-crossley", 0.1) * st.strain**1.5 == pytest.approx(
        g * st.kappa / st.speed
    )
    with pytest.raises(ValueError, match="law='power'"):
        critical_damping("power", 0.1)


def test_law_parameter_inverts_the_linearised_damping():
    st = shock_state(0.1, 1.0, 2.0)
    assert law_parameter("dashpot", 0.3, 0.1, 1.0, 2.0) * st.speed / st.kappa == pytest.approx(0.3)
    assert law_parameter("hunt-crossley", 0.3, 0.1, 1.0, 2.0) * st.strain**2 == pytest.approx(
        0.3 * st.kappa / st.speed
    )
