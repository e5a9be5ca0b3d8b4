"""The symbolic engine against the paper (Porter et al., 'Highly nonlinear solitary waves
in heterogeneous periodic granular media', Theoretical Analysis, eq3-eq6, beq1-beq9a)."""

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from lwa.symbolic import SYMBOLS, arch_ode_residual, derive, reduce_travelling_wave
from lwa.symbolic.series import normalise_k

k, m1, m2, D, om, Vs = (SYMBOLS[n] for n in ("k", "m1", "m2", "D", "omega", "V_s"))

# The paper's formulas, used only as the reference the derivation is compared against.
PAPER_B = {
    1: sp.Integer(1),
    2: m1 / (m1 + m2),
    3: (2 * m1 - m2) / (3 * (m1 + m2)),
    4: m1 * (m1**2 - m1 * m2 + m2**2) / (3 * (m1 + m2) ** 3),
}
PAPER_G = D**2 * (2 - 3 * k + k**2) * m1**2 / (6 * (m1 + m2) ** 2)
PAPER_H = D**2 * 2 * (k - 1) * (2 * m1**2 + m1 * m2 - m2**2) / (6 * (m1 + m2) ** 2)
PAPER_I = D**2 * 2 * (m1**2 - m1 * m2 + m2**2) / (6 * (m1 + m2) ** 2)
PAPER_TAU = sp.sqrt(2 * k * D ** (k + 1) / (m1 + m2))


def paper_beta_k32():
    r = sp.sqrt(4 - 4 * om + 13 * om**2 - 18 * om**3 + 9 * om**4)
    inner = ((1 + om) ** 2 * (15 - 4 * om + 4 * om**2)) / (
        D**2 * (34 - 42 * om + 59 * om**2 - 34 * om**3 + 17 * om**4 + (-8 + 5 * om - 5 * om**2) * r)
    )
    return (30 - 8 * om + 8 * om**2) ** -1 * (
        sp.sqrt(3) * (8 - 5 * om + 5 * om**2 - r) * sp.sqrt(inner)
    )


@pytest.fixture(scope="module")
def dk():
    return derive("k", 4, "m1")


def test_b1_to_b4_match_paper(dk):
    for n, ref in PAPER_B.items():
        assert sp.simplify(dk.b[n] - ref) == 0, n


def test_G_H_I_tau_match_paper(dk):
    assert sp.simplify(dk.G - PAPER_G) == 0
    assert sp.simplify(dk.H - PAPER_H) == 0
    assert sp.simplify(dk.I - PAPER_I) == 0
    assert sp.simplify(dk.tau / sp.Symbol("t", positive=True) - PAPER_TAU) == 0


def test_no_odd_order_term_in_pde(dk):
    # eq4 has no D^1 correction: the derived q1 must vanish for every closure
    for c in ("m1", "m2", "sum"):
        assert derive("k", 4, c).pde.q[1] == 0


def test_paper_k32_closed_form_equals_short_form():
    short = derive("3/2").beta_omega
    assert sp.simplify(sp.radsimp(paper_beta_k32() ** 2 - short**2)) == 0
    for x in ("0", "0.05", "0.2733", "1", "3.7", "50"):
        diff = (paper_beta_k32() - short).subs({om: sp.Rational(x), D: 1})
        assert abs(sp.N(diff, 50)) < 1e-40


def test_short_closed_form_general_k(dk):
    expected = (
        sp.sqrt(6)
        * (k - 1)
        * (1 + om)
        / (2 * D * sp.sqrt(k * (k + 1) + 2 * (k - 2) * om * (1 - om)))
    )
    assert sp.simplify(dk.beta_omega - expected) == 0


def test_leftovers_at_order_k_plus_3(dk):
    # b4 enters only u_x^{k-1} u_4x; the two other monomials of order D^{k+3} do not vanish
    assert set(dk.residuals) == {3}
    left = dk.residuals[3]
    assert len(left) == 2
    for c in left.values():
        assert sp.simplify(c.subs(m2, m1)) == 0  # consistent for the monomer
        assert sp.simplify(c.subs({m1: 1, m2: sp.Rational(1, 2), k: sp.Rational(3, 2)})) != 0


@pytest.mark.parametrize("kk", ["k", "3/2", 2, "5/2", 3])
def test_monomer_limit_bn(kk):
    d = derive(kk, 6, "m1")
    for n, b in d.b.items():
        assert sp.simplify(b.subs(m2, m1) - sp.Rational(1, sp.factorial(n))) == 0
    assert d.residuals and all(
        sp.simplify(c.subs(m2, m1)) == 0 for left in d.residuals.values() for c in left.values()
    )


def test_order_6_works():
    d = derive("k", 6, "m1")
    assert len(d.b) == 6
    assert set(d.pde.q) == {0, 1, 2, 3, 4}


@pytest.mark.parametrize("kk", ["3/2", 2, "5/2", 3])
@pytest.mark.parametrize("closure", ["m1", "m2", "sum"])
def test_numeric_k_equals_symbolic_k(kk, closure):
    ds = derive("k", 4, closure)
    dn = derive(kk, 4, closure)
    kv = normalise_k(kk)
    for name in ("G", "H", "I"):
        assert sp.simplify(getattr(ds, name).subs(k, kv) - getattr(dn, name)) == 0
    assert sp.simplify(ds.beta_omega.subs(k, kv) - dn.beta_omega) == 0


def test_closures_differ_by_leftovers(dk):
    dsum = derive("k", 4, "sum")
    assert sp.simplify(dsum.I - dk.I) == 0  # I is common: the leftovers avoid u_4x
    assert sp.simplify(dsum.G - dk.G) != 0
    for c in ("m2", "sum"):
        d = derive("k", 4, c)
        assert sp.simplify((d.G - dk.G).subs(m2, m1)) == 0
        assert sp.simplify((d.H - dk.H).subs(m2, m1)) == 0


@settings(max_examples=25, deadline=None)
@given(
    g=st.fractions(-1, 1, max_denominator=50),
    h=st.fractions(-1, 1, max_denominator=50),
    i=st.fractions(1, 100, max_denominator=50) | st.fractions(1, 2, max_denominator=50),
    kk=st.fractions(1, 4, max_denominator=20).filter(lambda x: x > 1),
)
def test_both_roots_give_same_beta_and_B(g, h, i, kk):
    G, H, I = sp.symbols("G H I", positive=True)
    tw = reduce_travelling_wave(G, H, I, k)
    p = SYMBOLS["p"]
    vals = {G: sp.Rational(g), H: sp.Rational(h), I: sp.Rational(i) / 100, k: sp.Rational(kk)}
    if not (sp.Rational(g) + sp.Rational(h) + vals[I] > 0) or not (tw.condition_B.subs(vals) > 0):
        return  # beta not real or B not positive: no arch (tested elsewhere)
    for root in (tw.p1, tw.p2):  # roots may be complex: beta and B are still the same
        r = root.subs(vals)
        if sp.N(r * (kk - 1), 30) == 2 or r == 0:
            continue  # s(s-1) = 0: the p-form is singular on this root
        beta_r = sp.N(tw.beta_of_p.subs(vals).subs(p, r), 40)
        B_r = sp.N(tw.B_of_p.subs(vals).subs({p: r, Vs: 1}), 40)
        assert abs(beta_r - sp.N(tw.beta.subs(vals), 40)) < 1e-25
        assert abs(B_r - sp.N(tw.B.subs(vals).subs(Vs, 1), 40)) < 1e-25 * (1 + abs(B_r))


def test_arch_solves_ode_symbolically_k32():
    d = derive("3/2")
    xi = sp.Symbol("xi", real=True)
    rep = {m1: 1, m2: om}
    G, H, I = (sp.factor(getattr(d, n).subs(rep)) for n in ("G", "H", "I"))
    beta, B = sp.factor(d.wave.beta.subs(rep)), sp.factor(d.wave.B.subs(rep))
    Bs, bs = sp.symbols("B_s beta_s", positive=True)  # substituted after collecting
    res = arch_ode_residual(G, H, I, sp.Rational(3, 2), bs, Bs, Vs, xi)
    c, sn = sp.symbols("c sn", positive=True)
    reduced = sp.rem(sp.expand(res * c**10), sn**2 + c**2 - 1, sn)  # sin^2 = 1 - cos^2
    poly = sp.Poly(reduced, c, sn)
    assert len(poly.terms()) >= 2  # a genuine polynomial in cos and sin
    for _, coeff in poly.terms():
        val = sp.expand(sp.expand(coeff).subs({bs: beta, Bs: B}))
        # the only Abs is of 4 omega^2 - 4 omega + 15 = (2 omega - 1)^2 + 14 > 0
        assert sp.simplify(val.replace(sp.Abs, lambda a: a)) == 0


@settings(max_examples=40, deadline=None)
@given(
    kval=st.floats(1.01, 3.5),
    oval=st.floats(0.001, 4.0),
    closure=st.sampled_from(["m1", "m2", "sum"]),
    frac=st.floats(0.01, 0.99),
)
def test_arch_solves_ode_mpmath(kval, oval, closure, frac):
    d = derive("k", 4, closure)
    with mpmath.workdps(50):
        kv, ov = mpmath.mpf(kval), mpmath.mpf(oval)
        subs = {k: kv, m1: 1, m2: ov, D: 1}
        G, H, I = (mpmath.mpf(sp.N(getattr(d, n).subs(subs), 60)) for n in ("G", "H", "I"))
        if not (G + H + I > 0):
            return  # no arch here (checked separately)
        cond_B = mpmath.mpf(sp.N(d.wave.condition_B.subs(subs), 60))
        if not (cond_B > 0):
            return
        beta = (kv - 1) / (2 * mpmath.sqrt(G + H + I))
        B = mpmath.mpf(sp.N(d.wave.B.subs(subs).subs(Vs, 1), 60))
        xi = frac * (mpmath.pi / 2) / beta
        res = arch_ode_residual(G, H, I, kv, beta, B, mpmath.mpf(1), xi)
        # relative to the size of the V_s^2 v' term, so a tiny or huge B cannot hide it
        m = 2 / (kv - 1)
        scale = abs(B * m * beta * mpmath.cos(beta * xi) ** (m - 1) * mpmath.sin(beta * xi))
        assert abs(res) < mpmath.mpf("1e-30") * scale
        wrong = arch_ode_residual(G, H, I, kv, beta * (1 + mpmath.mpf("1e-6")), B, 1, xi)
        assert abs(wrong) > mpmath.mpf("1e-12") * scale  # the check can fail


def test_k3_omega8_has_no_solution(dk):
    val = dk.wave.condition_beta.subs({k: 3, m1: 1, m2: 8, D: 1})
    assert val < 0


@pytest.mark.parametrize("bad", [1, 0.5, -2, "abc", True])
def test_bad_k(bad):
    with pytest.raises(ValueError, match="k="):
        derive(bad)


@pytest.mark.parametrize("bad", [0, -1, 2.5, "4"])
def test_bad_order(bad):
    with pytest.raises(ValueError, match="order="):
        derive("3/2", bad)


def test_bad_closure():
    with pytest.raises(ValueError, match="closure='w'"):
        derive("3/2", 4, "w")


def test_float_k_is_exact_decimal():
    assert normalise_k(1.7) == sp.Rational(17, 10)
    assert derive(1.5) is derive("3/2")


def test_monomer_width_5_sites_and_limit_10_sites(dk):
    b_mono = dk.beta_omega.subs({om: 1, k: sp.Rational(3, 2)})
    b_lim = dk.beta_omega.subs({om: 0, k: sp.Rational(3, 2)})
    assert sp.simplify(b_mono - sp.sqrt(10) / (5 * D)) == 0
    assert sp.simplify(b_lim - 1 / (sp.sqrt(10) * D)) == 0
    assert np.isclose(float(sp.pi / (b_mono * D)), 5 * np.pi / np.sqrt(10), rtol=1e-14)
