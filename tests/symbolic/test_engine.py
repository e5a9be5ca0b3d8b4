"""The symbolic engine against the paper (Porter et al., 'Highly nonlinear solitary waves
in heterogeneous periodic granular media', Theoretical Analysis, eq3-eq6, beq1-beq9a)."""

from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import example, given, settings
from hypothesis import strategies as st

from lwa.symbolic import SYMBOLS, arch_ode_residual, derive, reduce_travelling_wave
from lwa.symbolic.series import normalise_k
from tests.support import REPO
from tests.support import paper as P

k, m1, m2, D, om, Vs = (SYMBOLS[n] for n in ("k", "m1", "m2", "D", "omega", "V_s"))

# The paper's formulas (tests/support/paper.py), used only as the reference the derivation is
# compared against.
PAPER_B, PAPER_G, PAPER_H, PAPER_I, PAPER_TAU = P.B, P.G, P.H, P.I, P.TAU
paper_beta_k32 = P.beta_k32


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
@example(g=Fraction(0), h=Fraction(1), i=Fraction(97), kk=Fraction(3))  # condition 0: B infinite
@example(g=Fraction(0), h=Fraction(0), i=Fraction(97), kk=Fraction(3))
@example(g=Fraction(1, 3), h=Fraction(1), i=Fraction(97), kk=Fraction(3))  # complex roots
@given(
    g=st.fractions(-1, 1, max_denominator=50),
    h=st.fractions(-1, 1, max_denominator=50),
    i=st.fractions(1, 100, max_denominator=50) | st.fractions(1, 2, max_denominator=50),
    kk=st.fractions(1, 4, max_denominator=20).filter(lambda x: x > 1),
)
def test_both_roots_give_same_beta_and_B(g, h, i, kk):
    """beta and B from either root p of beq8 equal the root-free short forms (40 digits).

    The expressions are evaluated in mpmath (``lambdify``), not by SymPy substitution,
    whose exact powers of large rationals can take minutes to factor."""
    G, H, I = sp.symbols("G H I", positive=True)
    tw = reduce_travelling_wave(G, H, I, k)
    p = SYMBOLS["p"]
    args = (G, H, I, k, p, Vs)

    def f(expr):
        return sp.lambdify(args, expr, modules="mpmath")

    with mpmath.workdps(40):
        vals = [mpmath.mpf(g.numerator) / g.denominator, mpmath.mpf(h.numerator) / h.denominator]
        vals += [mpmath.mpf(i.numerator) / (100 * i.denominator)]
        vals += [mpmath.mpf(kk.numerator) / kk.denominator]
        # the condition is a polynomial in G, H, I, k: decided exactly, since at its zeros
        # (B infinite, e.g. G = 0, k = 3) the binary 0.97 of I leaves a round-off ~1e-40
        exact = dict(zip((G, H, I, k), (sp.Rational(g), sp.Rational(h), sp.Rational(i) / 100,
                                         sp.Rational(kk))))  # fmt: skip
        cond = tw.condition_B.subs(exact)
        if not (sum(vals[:3]) > 0) or not (cond > 0):
            return  # beta not real or B not positive: no arch (tested elsewhere)
        beta, B = f(tw.beta)(*vals, 0, 1), f(tw.B)(*vals, 0, 1)
        for root in (tw.p1, tw.p2):  # roots may be complex: beta and B are still the same
            r = f(root)(*vals, 0, 1)
            if abs(r * (vals[3] - 1) - 2) < 1e-30 or r == 0:
                continue  # s(s-1) = 0: the p-form is singular on this root
            beta_r = f(tw.beta_of_p)(*vals, r, 1)
            B_r = f(tw.B_of_p)(*vals, r, 1)
            assert abs(beta_r - beta) < 1e-25
            assert abs(B_r - B) < 1e-25 * (1 + abs(B_r))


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


# -- helpers ---------------------------------------------------------------------------


def _same(a, b) -> bool:
    """Equal and the same expression tree (so every printer prints them alike)."""
    return a == b and sp.srepr(a) == sp.srepr(b)


def _same_dict(a: dict, b: dict) -> bool:
    return list(a) == list(b) and all(_same(a[x], b[x]) for x in a)


@settings(max_examples=60, deadline=None)
@given(
    num=st.lists(st.integers(-3, 3), min_size=8, max_size=8),
    den=st.lists(st.integers(-3, 3), min_size=8, max_size=8),
    symbolic_k=st.booleans(),
)
def test_factored_is_sympy_factor(num, den, symbolic_k):
    # lwa.symbolic.consistency.factored against sympy.factor on the same rational function
    from sympy.polys.polyutils import _sort_gens

    from lwa.symbolic.consistency import factored

    gens = _sort_gens([m1, m2, k] if symbolic_k else [m1, m2])
    K = sp.QQ.frac_field(*gens).field
    x = K.gens

    def poly(c):
        mons = [x[0], x[1], x[0] * x[1], x[-1] ** 2, x[0] ** 2 * x[-1], x[1] ** 3, x[0] + x[1]]
        return c[0] + sum(ci * mi for ci, mi in zip(c[1:], mons)) * (x[0] + x[1])

    d = poly(den)
    if not d:
        return
    v = poly(num) / d
    want = sp.factor(v.as_expr())
    assert _same(factored(v), want)


@settings(max_examples=60, deadline=None)
@given(
    num=st.lists(st.integers(-3, 3), min_size=8, max_size=8),
    den=st.lists(st.integers(-3, 3), min_size=8, max_size=8),
    scale=st.sampled_from([1, 2, -3, sp.Rational(1, 6), sp.Rational(-4, 9)]),
    symbolic_k=st.booleans(),
)
def test_expanded_terms_are_sympy_expand_of_factored(num, den, scale, symbolic_k):
    # the consistency series' coefficients: built term by term against sympy.expand
    from sympy.polys.polyutils import _sort_gens

    from lwa.symbolic.consistency import expanded_terms, factored

    gens = _sort_gens([m1, m2, k] if symbolic_k else [m1, m2])
    K = sp.QQ.frac_field(*gens).field
    x = K.gens

    def poly(c):
        mons = [x[0], x[1], x[0] * x[1], x[-1] ** 2, x[0] ** 2 * x[-1], x[1] ** 3, x[0] + x[1]]
        return c[0] + sum(ci * mi for ci, mi in zip(c[1:], mons)) * (x[0] + x[1]) ** 2

    d = poly(den)
    if not d:
        return
    v = poly(num) * K(scale) / d
    r2, r3 = sp.symbols("r2 r3")
    want = sp.expand(factored(v) * r2 * r3**2)
    assert _same(sp.Add(*expanded_terms(v, r2 * r3**2)), want)


# -- the travelling-wave reduction: polynomial route against the simplify route ---------

#: exponents of the generated tables (lwa/symbolic/generated), one that is not in them (7/3), and
#: (generic wave only) exponents where simplify chooses other forms of mu and B_of_p
WAVE_KS = ["k", "3/2", 2, "5/2", 3, "7/3"]
WAVE_KS_MORE = [4, 5, 6, 10, 12, "5/4", "6/5", "11/3", "101/100"]


def _same_wave(a, b) -> bool:
    from lwa.symbolic.travelling import TravellingWave

    return all(_same(getattr(a, n), getattr(b, n)) for n in TravellingWave.__dataclass_fields__)


def _check_generic_wave(kk):
    # the reduction with G, H, I free symbols: every field the same tree as by simplify
    from lwa.symbolic.travelling import _G, _H, _I, reduce_travelling_wave_reference

    kv = normalise_k(kk)
    new = reduce_travelling_wave(_G, _H, _I, kv)
    old = reduce_travelling_wave_reference(_G, _H, _I, kv)
    assert _same_wave(new, old)
    assert new.B_over_Vs.has(_G) and new.mu.has(Vs)  # not a trivial object


@pytest.mark.parametrize("kk", WAVE_KS)
def test_generic_wave_equals_simplify_route(kk):
    _check_generic_wave(kk)


@pytest.mark.slow
@pytest.mark.parametrize("kk", WAVE_KS_MORE)
def test_generic_wave_equals_simplify_route_more_exponents(kk):
    _check_generic_wave(kk)


@pytest.mark.parametrize("kk", ["k", "3/2", 2])
@pytest.mark.parametrize("closure", ["m1", "m2", "sum"])
def test_derivation_is_the_two_bead_cell(kk, closure):
    # the dimer's derivation is the two-bead cell's, written in the paper's notation
    from lwa.symbolic.cell import derive_cell

    d = derive(kk, 4, closure, cache=False)
    c = derive_cell((m1, m2), k=kk, closure=closure, cache=False)
    assert _same_dict(d.b, c.b[2])
    assert all(_same(getattr(d, n), getattr(c, n)) for n in ("G", "H", "I"))
    assert _same(d.wave.beta, c.beta) and _same(d.wave.B_over_Vs, c.B_over_Vs)
    assert _same_dict(d.residuals[3], c.leftovers[3][2]) and set(c.leftovers) == {3}
    assert _same_dict(d.pde.q, c.q) and c.odd_terms == {}
    assert _same(sp.expand(d.tau), sp.expand(c.tau))


@pytest.mark.parametrize("closure", ["bead1", "sum"])
def test_cell_wave_equals_simplify_route(closure):
    # the trimer of derivations/cell_trimer_k3_2.md: its G, H, I in the share symbols,
    # reduced untidied (as CellDerivation.wave) and field by field (as its beta, B, ...)
    from lwa.symbolic.cell import derive_cell
    from lwa.symbolic.travelling import (
        TravellingWave,
        _wave_field,
        reduce_travelling_wave_reference,
    )

    d = derive_cell(sp.symbols("m1 m2 m3", positive=True), k="3/2", closure=closure, cache=False)
    G, H, I = d.ghi_shares
    new = reduce_travelling_wave(G, H, I, d.k, tidy=False)
    old = reduce_travelling_wave_reference(G, H, I, d.k, tidy=False)
    assert _same_wave(new, old)
    for name in TravellingWave.__dataclass_fields__:
        for tidy in (True, False):
            assert _same(
                _wave_field(name, G, H, I, d.k, tidy, False),
                _wave_field(name, G, H, I, d.k, tidy, True),
            ), (name, tidy)


def test_factor_cancel_is_sympy_factor_of_cancel():
    from lwa.symbolic.travelling import _factor_cancel, _is_rational_function

    x, y = sp.symbols("x y", positive=True)
    for e in (
        (x**2 - y**2) / (6 * x + 6 * y) + sp.Rational(1, 3),
        -((x - 2 * y) ** 3) / (4 * (x * y - 1)),
        (2 * x * k - k) / (3 * m1 - 3 * m2) ** 2,
    ):
        assert _is_rational_function(e)
        assert _same(_factor_cancel(e), sp.factor(sp.cancel(e)))
    for e in (sp.sqrt(x + 1) / (x + 1), x ** (k - 1) * (x + 1), sp.Abs(x - y) / 2, sp.sqrt(3)):
        assert _same(_factor_cancel(e), sp.factor(sp.cancel(e)))  # the SymPy route
    assert not _is_rational_function(sp.sqrt(x + 1) / (x + 1))
    assert not _is_rational_function(x ** (k - 1))


@settings(max_examples=60, deadline=None)
@given(
    num=st.lists(st.integers(-4, 4), min_size=6, max_size=6),
    den=st.lists(st.integers(-4, 4), min_size=6, max_size=6),
    scale=st.sampled_from([1, -1, sp.Rational(2, 3), sp.Rational(-5, 6)]),
)
def test_factor_cancel_matches_sympy_on_random_rational_functions(num, den, scale):
    from lwa.symbolic.travelling import _factor_cancel

    x = sp.Symbol("x", positive=True)
    mons = [1, x, m1, x * m1, k * m2**2, (x + m1) ** 2]

    def poly(c):
        return sum(ci * mi for ci, mi in zip(c, mons)) * (x - k)

    d = poly(den)
    if d == 0:
        return
    e = scale * poly(num) / d + sp.Rational(1, 2) / (x + m1)
    assert _same(_factor_cancel(e), sp.factor(sp.cancel(e)))


# -- the disk cache ---------------------------------------------------------------------


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    from lwa.symbolic.derive import _derive_cached

    monkeypatch.setenv("LWA_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("LWA_NO_CACHE", raising=False)
    _derive_cached.cache_clear()
    yield tmp_path
    _derive_cached.cache_clear()


def _forbid_deriving(monkeypatch):
    import importlib

    dmod = importlib.import_module("lwa.symbolic.derive")  # the module (the package's
    # attribute `derive` is the function)

    def fail(*args):
        raise AssertionError("derived although the cache holds the result")

    dmod._derive_cached.cache_clear()
    monkeypatch.setattr(dmod, "_derive_fresh", fail)


def test_cold_and_warm_cache_give_byte_identical_documents(cache_dir, monkeypatch):
    from pathlib import Path

    from lwa.symbolic import codegen
    from lwa.symbolic.document import derivation_markdown

    docs = REPO / "derivations"
    cold_doc = derivation_markdown("k", 4, "m1")
    cold_json = codegen.render_json(ks=("k", "3/2"))
    assert len(list(cache_dir.glob("*.json"))) == 6  # 2 exponents x 3 closures, stored
    _forbid_deriving(monkeypatch)
    warm_doc = derivation_markdown("k", 4, "m1")
    warm_json = codegen.render_json(ks=("k", "3/2"))
    assert warm_doc == cold_doc == (docs / "derivation_k.md").read_text()
    assert warm_json == cold_json
    shipped = (Path(codegen.__file__).parent / "generated" / "coefficients.json").read_text()
    import json

    for kk in ("k", "3/2"):
        assert json.loads(warm_json)["tables"][kk] == json.loads(shipped)["tables"][kk]


def test_cached_derivation_is_the_same_trees(cache_dir, monkeypatch):
    from lwa.symbolic import serial

    fresh = derive("5/2", 5, "sum")
    _forbid_deriving(monkeypatch)
    warm = derive("5/2", 5, "sum")
    assert warm is not fresh
    assert warm == fresh and warm.wave == fresh.wave and warm.pde == fresh.pde
    assert serial.encode_shared({"d": warm}) == serial.encode_shared({"d": fresh})
    assert warm.printed == fresh.printed
    for o, p in zip(warm.consistency.orders, fresh.consistency.orders):
        assert _same(o.solution, p.solution) and _same_dict(o.leftovers, p.leftovers)


def test_corrupt_cache_entry_is_derived_again(cache_dir):
    import json

    d = derive("3/2", 2, "m1")
    (entry,) = cache_dir.glob("*.json")
    # a node that is code, not the srepr of an atom: parsed (and refused), never run
    code = "__import__('os').system('true')"
    entry.write_text(json.dumps({"nodes": [code], "objects": {"value": {"n": 0}}}))
    from lwa.symbolic.derive import _derive_cached

    _derive_cached.cache_clear()
    assert derive("3/2", 2, "m1") == d
    assert "system" not in entry.read_text()  # rewritten with the fresh derivation


def test_no_cache_environment_writes_nothing(cache_dir, monkeypatch):
    monkeypatch.setenv("LWA_NO_CACHE", "1")
    derive("7/4", 2, "m1")
    derive("7/4", 2, "m2", cache=True)
    assert len(list(cache_dir.glob("*.json"))) == 1  # only the explicit cache=True


def test_serial_keeps_unevaluated_forms():
    from lwa.symbolic import serial

    p = SYMBOLS["p"]
    e = sp.Mul(sp.Rational(-1, 2), 3 * p - 2, evaluate=False)
    assert str(sp.sympify(str(e))) == "1 - 3*p/2"  # what a re-parse would print
    obj = {e: (1, None, "x"), sp.sqrt(2) * k: [sp.Abs(k - 1)], "f": sp.Float("0.1", 30)}
    back = serial.decode_shared(serial.encode_shared({"o": obj}))["o"]
    assert list(back) == list(obj) and str(list(back)[0]) == "-(3*p - 2)/2"
    assert back[sp.sqrt(2) * k] == (sp.Abs(k - 1),)  # sequences come back as tuples
    assert sp.srepr(back["f"]) == sp.srepr(obj["f"])
    bad = {"nodes": ["Integer(1)", ["sympify", 0]], "objects": {"o": {"n": 1}}}
    with pytest.raises(ValueError, match="not a SymPy class"):
        serial.decode_shared(bad)


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os').system('true')",
        "Symbol(__import__('os'))",
        "Integer(1) + Integer(2)",
        "Symbol('x', positive=print('hi'))",
        "exec",
        "Integer",
    ],
)
def test_serial_atoms_are_parsed_not_evaluated(text):
    from lwa.symbolic import serial

    with pytest.raises(ValueError, match="not the srepr of a SymPy atom"):
        serial.parse_atom(text)


def test_serial_atoms_round_trip():
    from lwa.symbolic import serial

    x = sp.Symbol("x", negative=True, integer=True)
    atoms = (x, k, sp.Rational(-3, 7), sp.Integer(-12), sp.Float("2.5", 40), sp.pi, sp.I, sp.zoo)
    for atom in atoms:
        back = serial.parse_atom(sp.srepr(atom))
        assert back == atom and sp.srepr(back) == sp.srepr(atom)


def test_shared_serial_form_keeps_unevaluated_forms():
    from lwa.symbolic import serial

    p = SYMBOLS["p"]
    e = sp.Mul(sp.Rational(-1, 2), 3 * p - 2, evaluate=False)
    data = serial.encode_shared({"a": {e: [e, k + 1]}, "b": (k + 1, None)})
    back = serial.decode_shared(data)
    assert str(list(back["a"])[0]) == "-(3*p - 2)/2"
    assert back["a"] == {e: (e, k + 1)} and back["b"] == (k + 1, None)
    assert serial.decode_shared(data, ["b"]) == {"b": (k + 1, None)}
    assert len(data["nodes"]) == len({repr(n) for n in data["nodes"]})  # each node once


# -- lwa coeffs from the cache ----------------------------------------------------------


def _coeffs_output(capsys, *argv):
    from lwa.cli.command import main

    assert main(["coeffs", *argv]) == 0
    return capsys.readouterr().out


@pytest.mark.parametrize("fmt", ["text", "json", "latex"])
def test_coeffs_from_cache_equals_derived(cache_dir, monkeypatch, capsys, fmt):
    argv = ("--k", "7/4", "--order", "5", "--closure", "m2", "--format", fmt)
    derived = _coeffs_output(capsys, *argv)
    _forbid_deriving(monkeypatch)
    import sys

    monkeypatch.setitem(sys.modules, "sympy", None)  # the cached route never imports SymPy
    assert _coeffs_output(capsys, *argv) == derived


def test_coeffs_order_estimates_come_from_the_measured_table(capsys):
    from lwa.cli import theory as th
    from lwa.cli.command import main
    from lwa.cli.limits import format_seconds

    assert [th._order_seconds(n) for n in th.ORDER_SECONDS] == list(th.ORDER_SECONDS.values())
    beyond = [th._order_seconds(n) for n in range(th.MAX_ORDER, th.MAX_ORDER + 4)]
    assert all(b > a for a, b in zip(beyond, beyond[1:]))
    order = th.MAX_ORDER + 1
    assert main(["coeffs", "--order", str(order)]) != 0
    err = capsys.readouterr().err
    assert f"--order={order} is not allowed" in err
    assert f"estimated {format_seconds(th._order_seconds(order))} for order {order}" in err
