"""Numeric theory (lwa.theory) against the exact engine and the paper's limits."""

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from lwa import theory
from lwa.symbolic import SYMBOLS, derive


def test_monomer_and_light_limit_k32():
    assert theory.beta(1.0, 1.5, 1.0) == pytest.approx(np.sqrt(10) / 5, rel=1e-15)
    assert theory.beta(0.0, 1.5, 1.0) == pytest.approx(1 / np.sqrt(10), rel=1e-15)
    # "pulses extending to 5 pi/sqrt(10) ~ 5 sites" and "sqrt(10) pi ~ 10 sites"
    assert theory.width(1.0) == pytest.approx(5 * np.pi / np.sqrt(10), rel=1e-15)
    assert theory.width(0.0) == pytest.approx(np.sqrt(10) * np.pi, rel=1e-15)


@pytest.mark.parametrize("k", [1.5, 2.0, 2.5, 3.0])
@pytest.mark.parametrize("closure", ["m1", "m2", "sum"])
def test_numeric_matches_exact(k, closure):
    d = derive(sp.Rational(str(k)), 4, closure)
    omega = np.array([0.05, 0.2733, 0.5, 1.0, 1.7])
    expr = sp.lambdify(SYMBOLS["omega"], d.beta_omega.subs(SYMBOLS["D"], 1), "numpy")
    with np.errstate(invalid="ignore"):
        want = np.asarray(expr(omega), dtype=complex)
    got = theory.beta(omega, k, 1.0, closure, on_missing="nan")
    real = np.abs(want.imag) < 1e-14
    arch = theory.exists(omega, k, closure)
    assert not np.any(arch & ~real)  # no arch where beta is not real
    np.testing.assert_allclose(got[arch], want.real[arch], rtol=1e-13)
    assert np.all(np.isnan(got[~arch]))


def test_fwhm_definitions():
    # strain: cos^4 = 1/2 at beta xi = arccos(2^-1/4); force: cos^6 = 1/2
    b = theory.beta(0.3)
    assert theory.fwhm_strain(0.3) == pytest.approx(2 * np.arccos(2**-0.25) / b, rel=1e-14)
    assert theory.fwhm_force(0.3) == pytest.approx(2 * np.arccos(2 ** (-1 / 6)) / b, rel=1e-14)
    assert theory.fwhm_force(0.3) < theory.fwhm_strain(0.3) < theory.width(0.3)


def test_scales_with_D():
    assert theory.beta(0.4, 2.0, 3.0) == pytest.approx(theory.beta(0.4, 2.0, 1.0) / 3, rel=1e-14)
    assert theory.fwhm_force(0.4, 2.0, 3.0) == pytest.approx(
        3 * theory.fwhm_force(0.4, 2.0), rel=1e-14
    )


def test_exponents():
    assert theory.amplitude_exponent(1.5) == 4.0
    assert theory.force_exponent(1.5) == pytest.approx(1 / 6)  # V_s ~ F_m^(1/6)


def test_amplitude_monomer_k32():
    # closure m1, omega = 1: B = (15/8)^2 V_s^4 = 225/64 V_s^4
    assert theory.amplitude_constant(1.0) == pytest.approx(225 / 64, rel=1e-14)
    assert theory.amplitude(2.0, 1.0) == pytest.approx(225 / 64 * 16, rel=1e-14)


def test_speed_conversion_round_trip():
    c = theory.physical_speed(1.3, 1.5, 1.0, 1.0, 0.5)
    assert c == pytest.approx(1.3 * np.sqrt(2 * 1.5 / 1.5))
    assert theory.rescaled_speed(c, 1.5, 1.0, 1.0, 0.5) == pytest.approx(1.3)


def test_profile_is_single_arch():
    b = theory.beta(0.5)
    xi = np.linspace(-3 * np.pi / b, 3 * np.pi / b, 2001)
    v = theory.profile(xi, 1.0, 0.5)
    assert v.max() == pytest.approx(theory.amplitude(1.0, 0.5), rel=1e-6)
    assert np.all(v[np.abs(xi) > np.pi / (2 * b)] == 0)


def test_no_solution_raises_with_condition_and_values():
    with pytest.raises(theory.NoSolitaryWave, match=r"k=3, omega=8.*G \+ H \+ I"):
        theory.beta(8.0, 3.0)
    assert np.isnan(theory.beta([1.0, 8.0], 3.0, on_missing="nan")[1])
    # B not finite/positive: k = 2, closure m1, omega > 2 (2(G+H+I) - (k-1)(H+(4-k)I) <= 0)
    with pytest.raises(theory.NoSolitaryWave, match="B is not finite"):
        theory.amplitude_constant(2.5, 2.0)
    with pytest.raises(theory.NoSolitaryWave, match="B is not finite"):
        theory.width(2.5, 2.0)
    # closure m2 at k = 3/2, omega = 0.6: beta is real but B is not positive
    assert np.isnan(theory.width(0.6, 1.5, closure="m2", on_missing="nan"))
    assert not theory.exists(0.6, 1.5, closure="m2")


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"omega": -0.1}, "omega"),
        ({"omega": 1.0, "k": 1.0}, "k"),
        ({"omega": 1.0, "D": 0}, "D"),
        ({"omega": 1.0, "closure": "x"}, "closure"),
        ({"omega": np.nan}, "omega"),
    ],
)
def test_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=f"{name}="):
        theory.beta(**kwargs)


def test_mpmath_precision():
    val = theory.beta(1, 1.5, 1, precision=60)
    with mpmath.workdps(60):
        assert abs(val - mpmath.sqrt(10) / 5) < mpmath.mpf("1e-55")


@settings(max_examples=60, deadline=None)
@given(omega=st.floats(0, 50), k=st.floats(1.01, 4.0), closure=st.sampled_from(["m1", "m2", "sum"]))
def test_beta_is_finite_positive_where_it_exists(omega, k, closure):
    ok = theory.exists(omega, k, closure)
    b = theory.beta(omega, k, closure=closure, on_missing="nan")
    if ok:
        assert np.isfinite(b) and b > 0
    assert bool(ok) == bool(np.isfinite(b))  # beta, width, FWHMs exist exactly where exists()


def test_vectorised_broadcasting():
    out = theory.beta(np.array([[0.1], [1.0]]), np.array([1.5, 2.0, 2.5]))
    assert out.shape == (2, 3)
    assert out[1, 0] == pytest.approx(np.sqrt(10) / 5)


@pytest.mark.parametrize("kw", [{"m1": -1.0}, {"m2": 0.0}, {"D": 0.0}])
def test_bad_masses(kw):
    args = {"Vs": 1.0, "k": 1.5, "D": 1.0, "m1": 1.0, "m2": 0.5} | kw
    with pytest.raises(ValueError, match=f"{next(iter(kw))}="):
        theory.physical_speed(**args)
    if "D" not in kw:
        with pytest.raises(ValueError, match=f"{next(iter(kw))}="):
            derive("3/2").subs(**kw)


def test_fwhm_sensor_like_for_like():
    # monomer, k = 3/2: the averaged force of two contacts D apart, against a direct
    # brute-force evaluation on a very fine grid
    b = theory.beta(1.0)
    x = np.linspace(-6, 6, 2_000_001)

    def F(y):
        return np.where(np.abs(b * y) < np.pi / 2, np.cos(b * y).clip(0) ** 6, 0.0)

    g = 0.5 * (F(x - 0.5) + F(x + 0.5))
    i = np.flatnonzero(g >= g.max() / 2)
    assert theory.fwhm_sensor(1.0) == pytest.approx(x[i[-1]] - x[i[0]], abs=2e-5)
    assert theory.fwhm_sensor(1.0) > theory.fwhm_force(1.0)
    out = theory.fwhm_sensor([0.0, 0.2733, 8.0], 3.0, on_missing="nan")
    assert np.isfinite(out[:2]).all() and np.isnan(out[2])


def test_precision_path_masks_missing_arch():
    b = theory.beta([1.0, 8.0], 3.0, precision=20, on_missing="nan")
    with mpmath.workdps(20):
        assert abs(b[0] - mpmath.sqrt(2)) < mpmath.mpf("1e-18") and mpmath.isnan(b[1])
    a = theory.amplitude_constant([1.0, 2.5], 2.0, on_missing="nan", precision=15)
    assert mpmath.isnan(a[1])
    with pytest.raises(ValueError, match="on_missing='bogus'"):
        theory.beta(1.0, on_missing="bogus")


def test_no_false_missing_arch_at_large_omega():
    # k = 3/2, closure m1: 2(G+H+I) - (k-1)(H+(4-k)I) = 2 D^2 / (3 (1+omega)^2) > 0 exactly;
    # the generated code collects powers of omega, so no cancellation makes it negative
    assert np.all(theory.exists(np.geomspace(1, 1e12, 50), 1.5))


def test_list_inputs_and_scalar_returns():
    assert theory.profile(0.0, 1.0, 1.0, k=[1.5])[0] == pytest.approx(225 / 64)
    assert theory.physical_speed(1.0, [1.5], [1.0], 1.0, 1.0)[0] == pytest.approx(np.sqrt(1.5))
    assert isinstance(theory.fwhm_strain(0.5), float) and isinstance(theory.fwhm_force(0.5), float)
    with pytest.raises(ValueError, match="n=3"):
        theory.fwhm_sensor(1.0, n=3)
    with pytest.raises(ValueError, match="Vs=nan"):
        theory.amplitude(np.nan, 1.0)
