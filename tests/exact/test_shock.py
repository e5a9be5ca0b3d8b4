"""Steady shocks of the damped chain (lwa.exact.shock): the Rankine-Hugoniot state, the
front exponents against an independent piston-driven integration, the critical damping."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lwa.exact.shock import (
    _det,
    cell_critical_g,
    cell_front_exponents,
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


# -- cells of N beads -----------------------------------------------------------------------
@pytest.mark.parametrize("omega", [1.0, 0.5, 0.9])
def test_cell_determinant_is_the_closed_form_for_one_and_two_beads(omega):
    """The N-bead matrix reproduces the monomer's and the dimer's determinants (values,
    derivatives) and their roots."""
    from lwa.exact.shock import _cell_det, cell_front_exponents

    masses = (1.0,) if omega == 1.0 else (1.0, omega)
    lam = np.array([0.3 + 0.2j, 1.7 + 2.9j, 2.5 - 1.1j, 0.9 + 0.0j])
    for g in (0.1, 0.4):
        d0, dd0 = _det(lam, g, omega, 1.5)
        d1, dd1, _ = _cell_det(lam, g, masses, 1.5)
        assert np.abs(d1 - d0).max() < 1e-12 * np.abs(d0).max()
        assert np.abs(dd1 - dd0).max() < 1e-12 * np.abs(dd0).max()
        a, b = front_exponents(g, omega, 1.5), cell_front_exponents(g, masses, 1.5)
        assert len(a) == len(b)
        assert max(abs(x - y) for x, y in zip(a, b)) < 1e-12


@pytest.mark.parametrize("omega, k", [pytest.param(1.0, 1.5, marks=pytest.mark.slow), (0.5, 1.5)])
def test_cell_critical_g_reproduces_the_monomer_and_the_dimer(omega, k):
    from lwa.exact.shock import cell_critical_g

    masses = (1.0, 1.0) if omega == 1.0 else (1.0, omega)  # (1, 1): reduced to (1,)
    assert abs(cell_critical_g(masses, k) - critical_g(omega, k)) < 1e-12


@pytest.mark.slow
@pytest.mark.parametrize("omega, k", [(1.0, 2.0), (0.9, 2.0), (0.342846, 1.5)])
def test_cell_critical_g_reproduces_more_dimers(omega, k):
    from lwa.exact.shock import cell_critical_g

    masses = (1.0,) if omega == 1.0 else (1.0, omega)
    assert abs(cell_critical_g(masses, k) - critical_g(omega, k)) < 1e-12


def _transfer_residual(lam, masses, k, g, vp=0.1):
    """|det(T - e^(N lambda))| / (|T| + |e^(N lambda)|)^2 for the cell's transfer matrix T
    built from the chain's dashpot contact law, linearised by finite differences at the
    state behind the shock (``u_n = a_n exp(-lambda c t)``, ``a_(n+N) = e^(N lambda) a_n``)."""
    from lwa.chain.contacts import contact_law
    from lwa.exact.shock import law_parameter

    st = shock_state(vp, k=k, masses=masses)
    gam = law_parameter("dashpot", g, vp, k=k, masses=masses)
    law = contact_law("dashpot", gamma=gam)
    r, h = st.strain, 1e-6 * st.strain

    def F(d, w):
        return float(law.forces(np.array([d]), np.array([w]), 1.0, k, gam, 0.0)[0][0])

    kappa = (F(r + h, 0.0) - F(r - h, 0.0)) / (2 * h)
    gamma = (F(r, h) - F(r, -h)) / (2 * h)
    c = st.speed
    T = np.eye(2, dtype=complex)
    for m in masses:  # a_(n+1) = (m lambda^2 c^2 / (kappa - gamma lambda c) + 2) a_n - a_(n-1)
        T = np.array([[m * lam**2 * c**2 / (kappa - gamma * lam * c) + 2, -1], [1, 0]]) @ T
    e = np.exp(len(masses) * lam)
    return abs(np.linalg.det(T - e * np.eye(2))) / (np.abs(T).max() + abs(e)) ** 2


@pytest.mark.parametrize("masses", [(1.0, 1.0, 0.5), (1.0, 0.5, 0.25)])
def test_trimer_roots_solve_the_linearised_chain(masses):
    """The trimer's roots of det A(lambda) against the transfer matrix of the chain's own
    contact law, linearised numerically (finite differences): a different formulation
    of the same linear problem."""
    from lwa.exact.shock import cell_front_exponents

    roots = cell_front_exponents(0.3, masses, 1.5)
    assert len(roots) >= 4
    for z in roots[:6]:
        assert _transfer_residual(z, masses, 1.5, 0.3) < 1e-8
    # and not at points that are not roots
    for z in (roots[0] + 0.05, roots[1] * 1.1):
        assert _transfer_residual(z, masses, 1.5, 0.3) > 1e-4


def test_cell_inputs():
    from lwa.exact.shock import cell_critical_g, law_parameter

    st = shock_state(0.1, k=1.5, masses=(1.0, 1.0, 0.5))
    assert st.mean_mass == pytest.approx(2.5 / 3, rel=1e-15)
    assert shock_state(0.1, 0.5, 1.5) == shock_state(0.1, k=1.5, masses=(1.0, 0.5, 1.0, 0.5))
    assert law_parameter("dashpot", 0.3, 0.1, k=1.5, masses=(1.0,)) == law_parameter(
        "dashpot", 0.3, 0.1, 1.0, 1.5
    )
    with pytest.raises(ValueError, match="method='exact'"):
        cell_critical_g((1.0, 0.5), 1.5, "exact")
    with pytest.raises(ValueError, match="masses"):
        cell_critical_g("1, 0.5", 1.5)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: cell_front_exponents(-0.1, (1.0, 0.5)), "g=-0.1 is not allowed"),
        (lambda: front_exponents(-0.1), "g=-0.1 is not allowed"),
        (lambda: cell_critical_g((1.0, 0.5), 1.5, "lattice", "bogus"), "law='bogus'"),
        (lambda: cell_critical_g((1.0, 0.5), 1.5, "longwave", "bogus"), "law='bogus'"),
        (lambda: shock_state(0.1, 0.5, masses=(1.0, 0.5)), "omega=0.5 with masses"),
        (lambda: law_parameter("dashpot", 0.3, 0.1, 0.5, masses=(1.0, 0.5)), "give one"),
    ],
)
def test_shock_inputs_are_checked(call, match):
    with pytest.raises(ValueError, match=match):
        call()
