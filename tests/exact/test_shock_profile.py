"""The steady front of the dissipative long-wave PDE (lwa.exact.shock_profile): the
reduction from the engines, its linearisation against the closed forms, and the
node-focus change of its tail at its own linear g_c."""

import numpy as np
import pytest
import sympy as sp

from lwa.exact.shock import cell_critical_g, critical_g
from lwa.exact.shock_profile import (
    front_ode,
    front_profile,
    longwave_linear,
    longwave_transition,
)


@pytest.mark.parametrize("omega, k", [(1.0, 1.5), (0.5, 2.0)])
def test_longwave_criterion_of_the_engines_is_the_closed_form(omega, k):
    masses = (1.0,) if omega == 1.0 else (1.0, omega)
    for law in ("dashpot", "viscoelastic", "hunt-crossley"):
        got = cell_critical_g(masses, k, "longwave", law)
        assert abs(got - critical_g(omega, k, "longwave")) < 1e-12
    lin = longwave_linear(masses, k)
    assert lin.damping == pytest.approx(1.0, abs=1e-15)
    assert lin.constant == pytest.approx(1 - 1 / k, abs=1e-15)


@pytest.mark.parametrize("kk", [(3, 2), (5, 2)])
def test_front_ode_of_the_monomer(kk):
    """The reduction of the engines' PDE: y = 1 is a solution (Rankine-Hugoniot), and
    the dashpot term is k g y' with the elastic part
    k ((k-1) y^(k-2) y'^2/24 + y^(k-1) y''/12)."""
    k = sp.Rational(*kk)
    ode = front_ode((1.0,), float(k), "dashpot")
    y, g = sp.symbols("y g", positive=True)
    y1, y2 = sp.symbols("y1 y2")
    phi2 = (k - 1) * y ** (k - 2) * y1**2 / 24 + y ** (k - 1) * y2 / 12
    expect = y - y**k - k * phi2 + k * g * y1
    assert sp.simplify(ode.residual - expect) == 0
    assert ode.residual.subs({y: 1, y1: 0, y2: 0}) == 0
    assert front_ode((1.0,), float(k), "hunt-crossley").damping_power == k


def test_front_ode_depends_on_the_labelling_of_the_cell():
    # the sum closure's nonlinear term is bead 1's (docs/dissipation_theory.md): the
    # (0.5, 1) dimer has a y'^2 term that (1, 0.5) has not; the linear part is the same
    y, y1 = sp.Symbol("y", positive=True), sp.Symbol("y1")
    a = front_ode((1.0, 0.5), 1.5, "dashpot").residual
    b = front_ode((0.5, 1.0), 1.5, "dashpot").residual
    assert sp.expand(a).coeff(y1, 2) == 0
    assert sp.simplify(sp.expand(b).coeff(y1, 2) + 1 / (8 * sp.sqrt(y))) == 0
    with pytest.raises(ValueError, match="no compact leading edge for masses=\\(1.0, 0.5\\)"):
        front_profile(0.4, (1.0, 0.5), 3.5, "viscoelastic")


def test_bead_closures_are_refused():
    with pytest.raises(ValueError, match="not an exact derivative"):
        front_ode((1.0, 0.5), 1.5, "dashpot", closure="m1")
    with pytest.raises(ValueError, match="law='power'"):
        front_ode((1.0,), 1.5, "power")


def _crossings(p, floor=1e-10):
    """s of the zeros of y - 1 behind the arrival (linear between samples), up to the
    last sample with |y - 1| > floor (the integration's error is below it)."""
    after = p.s > p.measure.arrival
    z, s = p.y[after] - 1.0, p.s[after]
    end = np.nonzero(np.abs(z) > floor)[0][-1]
    z, s = z[: end + 1], s[: end + 1]
    i = np.nonzero(np.sign(z[1:]) * np.sign(z[:-1]) < 0)[0]
    zeros = s[i] - z[i] * (s[i + 1] - s[i]) / (z[i + 1] - z[i])
    return zeros, p.s[after], p.y[after] - 1.0


@pytest.mark.parametrize("factor", [0.85, 0.9])
def test_tail_crosses_every_half_period_below_the_linear_critical_g(factor):
    """Below the long-wave g_c the tail of the nonlinear front crosses y = 1 every
    pi / Im(lambda) (a focus), to 1e-3 (measured: 5.7e-4 at 0.85 g_c, 1.1e-4 at 0.9 g_c)."""
    lin = longwave_linear((1.0,), 1.5)
    g = factor * lin.critical_g()
    cr, _, _ = _crossings(front_profile(g, (1.0,), 1.5, length=20, rtol=1e-11))
    half = np.pi / lin.roots(g)[-1].imag
    assert cr.size >= 3
    assert np.diff(cr) == pytest.approx([half] * (cr.size - 1), rel=1e-3)


@pytest.mark.parametrize("factor", [1.05, 1.1])
def test_tail_decays_as_the_slow_root_above_the_linear_critical_g(factor):
    """Above the long-wave g_c the tail does not cross y = 1 and decays as the slow real
    root (a node), to 5e-5 (measured: 2.7e-5 at 1.05 g_c, 3.3e-6 at 1.1 g_c)."""
    lin = longwave_linear((1.0,), 1.5)
    g = factor * lin.critical_g()
    cr, s, z = _crossings(front_profile(g, (1.0,), 1.5, length=20, rtol=1e-11))
    assert cr.size == 0
    tail = (np.abs(z) > 1e-9) & (np.abs(z) < 1e-5)
    slope = np.polyfit(s[tail], np.log(np.abs(z[tail])), 1)[0]
    assert -slope == pytest.approx(lin.roots(g)[0].real, rel=5e-5)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"samples": 0}, "samples=0 is not allowed; give an integer >= 1"),
        ({"samples": 2.5}, "samples=2.5 is not allowed; give an integer >= 1"),
        ({"length": -1.0}, "length=-1.0 is not allowed"),
        ({"rtol": 0.0}, "rtol=0.0 is not allowed"),
        ({"rtol": 1.0}, r"rtol=1.0 is not allowed; give a number in \(0, 1.0\)"),
        ({"y_edge": 0.7}, r"y_edge=0.7 is not allowed; give a number in \(0, 0.5\)"),
        ({"y_edge": 0.0}, "y_edge=0.0 is not allowed"),
    ],
)
def test_front_profile_refuses_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        front_profile(0.2, **kwargs)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"lo": 0.3, "hi": 0.2}, "lo=0.3, hi=0.2 is not allowed; give a bracket 0 < lo < hi"),
        ({"lo": -0.1}, "lo=-0.1 is not allowed"),
        ({"hi": 0.0}, "hi=0.0 is not allowed"),
        ({"length": 0.0}, "length=0.0 is not allowed"),
    ],
)
def test_longwave_transition_refuses_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        longwave_transition(**kwargs)


def test_profile_measures():
    """Well below g_c the front oscillates, well above it is monotone and wider; the
    profile settles to the state behind (y -> 1)."""
    gc = critical_g(1.0, 1.5, "longwave")
    lo = front_profile(0.3 * gc, length=40).measure
    hi = front_profile(2.0 * gc, length=40).measure
    assert lo.oscillations >= 4 and hi.oscillations == 0
    assert hi.width > 2 * lo.width
    assert abs(lo.far_state) < 1e-8 and abs(hi.far_state) < 1e-8


@pytest.mark.slow
def test_profile_converges_in_its_numerical_parameters():
    """The start on the edge behaviour and the tolerance do not change the measures."""
    gc = critical_g(1.0, 1.5, "longwave")
    for law in ("dashpot", "hunt-crossley"):
        a = front_profile(0.6 * gc, law=law).measure
        b = front_profile(0.6 * gc, law=law, y_edge=1e-9, rtol=1e-12).measure
        assert a.oscillations == b.oscillations
        assert a.width == pytest.approx(b.width, rel=1e-4)
        assert a.overshoot == pytest.approx(b.overshoot, rel=1e-3)


@pytest.mark.slow
def test_hunt_crossley_front_overshoots_above_its_critical_g():
    """A node can overshoot once: the Hunt-Crossley front at g_c has one half-oscillation
    above 1e-3 but no oscillating tail."""
    lin = longwave_linear((1.0,), 1.5, "hunt-crossley")
    gc = lin.critical_g()
    p = front_profile(1.01 * gc, law="hunt-crossley", length=30, rtol=1e-12)
    cr, _, _ = _crossings(p)
    assert p.measure.oscillations == 1 and cr.size == 1


def test_k_as_an_exact_ratio():
    # 4/3 as a double is the ratio 4/3 (a 16-digit decimal made the expansion explode);
    # a decimal that no small ratio matches is refused, naming k
    from lwa.exact.shock_profile import _exact_k

    assert str(_exact_k(4 / 3)) == "4/3" and str(_exact_k(1.25)) == "5/4"
    with pytest.raises(ValueError, match="k=1.23456789 is not allowed"):
        _exact_k(1.23456789)
