"""Dissipative terms of the long-wave PDE (lwa.symbolic.damping) and ``coeffs --damping``."""

import json

import pytest
import sympy as sp

from lwa.chain.contacts import CONTACT_LAWS
from lwa.cli import main
from lwa.symbolic import damping as dmod
from lwa.symbolic import derive_cell
from lwa.symbolic.damping import (
    DAMPING_LAWS,
    REFUSED,
    RateAlgebra,
    damping_law,
    derive_damping,
    viscoelastic_identity,
)
from tests.support import REPO  # noqa: E402

m1, m2, m3 = sp.symbols("m1 m2 m3", positive=True)

CELLS = {
    "monomer": (m1,),
    "dimer": (m1, m2),
    "trimer": (1, sp.Rational(1, 2), sp.Rational(1, 3)),
}


def _all_zero(res) -> bool:
    parts = list(res["forces"]) + list(res["E"])
    parts += [x for per in res["closures"].values() for x in per]
    return all(not x for x in parts)


@pytest.mark.parametrize("k", ["3/2", "2", "k"])
@pytest.mark.parametrize("cell", list(CELLS))
def test_viscoelastic_terms_are_tau_dt_of_the_elastic_ones_at_every_order(cell, k):
    res = viscoelastic_identity(CELLS[cell], k=k, order=4)
    # every order of the series is compared: forces to D^3, E (N >= 2) to D^3, P_0..P_2
    assert len(res["forces"]) == len(CELLS[cell])
    assert all(len(per) == 3 for per in res["closures"].values())
    assert _all_zero(res)
    # and what is compared is not trivially zero: the viscoelastic forces and terms exist
    dm = dmod._damped(
        tuple(sp.sympify(m) for m in CELLS[cell]),
        False,
        dmod.normalise_k(k),
        4,
        dmod.normalise_k(k) - 1,
        sp.Integer(1),
    )
    P = dm.closure(None, 2)
    assert all(dm.rho) and P[0] and P[2]


def test_viscoelastic_identity_symbolic_trimer_unequal_stiffness_and_order_6():
    assert _all_zero(viscoelastic_identity((m1, m2, m3), k="3/2", order=4))
    assert _all_zero(viscoelastic_identity((1, 2, 3), (1, 3, 2), k="3/2", order=4))
    assert _all_zero(viscoelastic_identity((m1, m2), k="3/2", order=6))


def test_viscoelastic_identity_detects_a_wrong_time_derivative(monkeypatch):
    # without the d_t of the normalised derivatives (only the k f of d_t u_x^k) the check
    # must fail: the identity tests the series, not itself
    monkeypatch.setattr(RateAlgebra, "dt", lambda self, f: self.kk * f)
    res = viscoelastic_identity((m1, m2), k="3/2", order=4)
    assert not _all_zero(res)
    assert any(res["forces"])


def test_viscoelastic_leftovers_sit_where_the_elastic_leftovers_do():
    # the dimer's elastic leftovers at D^(k+3): the viscoelastic ones are at D^3 too, and
    # vanish with them at m1 = m2
    d = derive_damping((m1, m2), k="k", law="viscoelastic")
    assert list(d.leftovers) == [3]
    mono = derive_damping((m1, m1), k="k", law="viscoelastic")
    assert mono.leftovers == {}


def test_monomer_dashpot_against_the_hand_derivation():
    # m u_tt = gamma [(u_t(x+D) - u_t(x)) - (u_t(x) - u_t(x-D))] = 2 gamma (cosh(D d_x) - 1) u_t
    # = gamma sum_j 2 D^(2j) / (2j)! d_x^(2j) u_t
    z = sp.Symbol("z")
    hand = sp.series(2 * sp.cosh(z) - 2, z, 0, 9).removeO()
    d = derive_damping((m1,), k="k", law="dashpot", order=8)
    gamma, D = sp.Symbol("gamma", positive=True), sp.Symbol("D", positive=True)
    assert d.prefactor == gamma * D**2 / m1
    for n in range(7):
        want = hand.coeff(z, n + 2)
        got = d.terms["m1"][n]
        if want == 0:
            assert got == {}
        else:
            name = {2: "u_xxt", 3: "u_xxxt"}.get(n + 2, f"u_{n + 2}xt")
            assert got == {sp.Symbol(name): want}
    # leading term: gamma D^2 u_xxt / m
    assert d.terms["m1"][0] == {sp.Symbol("u_xxt"): 1}


@pytest.mark.parametrize("cell", ["dimer", "trimer"])
def test_dashpot_terms_are_the_linear_part_of_the_elastic_terms(cell):
    # the dashpot is the linear spring acting on u_t: its P_n (s -> r) is the part of the
    # elastic Q_n linear in the r's, for every closure; and it leaves no leftover
    masses = CELLS[cell]
    d = derive_damping(masses, k="3/2", law="dashpot")
    assert d.leftovers == {}
    rs = {sp.Symbol(f"s{n}"): sp.Symbol(f"r{n}") for n in range(2, 6)}
    rsyms = [sp.Symbol(f"r{n}") for n in range(2, 6)]
    for closure, per in d.p.items():
        q = derive_cell(masses, k="3/2", order=4, closure=closure, cache=False).q
        for n, p in per.items():
            poly = sp.Poly(sp.expand(q[n]), *rsyms)
            linear = sum(
                (c * sp.Mul(*(g**e for g, e in zip(rsyms, mon))))
                for mon, c in poly.terms()
                if sum(mon) == 1
            )
            assert sp.expand(p.subs(rs) - linear) == 0, (closure, n)


def test_nonlinear_laws_leading_terms_monomer():
    k = sp.Symbol("k", positive=True)
    ux, uxx, uxt, uxxt = sp.symbols("u_x u_xx u_xt u_xxt")
    ux = sp.Symbol("u_x", positive=True)
    # Hunt-Crossley: A alpha d_x(delta^k w) -> d_x(u_x^k u_xt) = k u_x^(k-1) u_xx u_xt + u_x^k u_xxt
    hc = derive_damping((m1,), k="k", law="hunt-crossley")
    assert hc.terms["m1"][0] == {ux ** (k - 1) * uxt * uxx: k, ux**k * uxxt: 1}
    # power law: d_x(sign(u_xt)|u_xt|^alpha) = alpha |u_xt|^(alpha-1) u_xxt
    pw = derive_damping((m1,), k="3/2", law="power", values={"alpha": 1.75})
    ((mon, c),) = pw.terms["m1"][0].items()
    val = {uxt: sp.Rational(3, 10), uxxt: sp.Rational(7, 5)}
    assert (
        sp.simplify(
            (c * mon).subs(val) - (sp.Rational(7, 4) * uxt ** sp.Rational(3, 4) * uxxt).subs(val)
        )
        == 0
    )
    # the power law with alpha = 1 is the dashpot
    one = derive_damping((m1, m2), k="3/2", law="power", values={"alpha": 1})
    assert one.terms == derive_damping((m1, m2), k="3/2", law="dashpot").terms


def test_every_registered_law_is_derived_or_refused_with_the_registry_parameters():
    for name, spec in CONTACT_LAWS.items():
        assert (name in DAMPING_LAWS) != (name in REFUSED), name
        if name in DAMPING_LAWS:
            assert [p for p, _, _ in DAMPING_LAWS[name][0]] == list(spec.params)


def test_refusals():
    with pytest.raises(ValueError, match="stiffness=.*dashpot.*not allowed"):
        derive_damping((1, 2), (1, 3), k="3/2", law="dashpot")
    with pytest.raises(ValueError, match="restitution"):
        damping_law("restitution")
    with pytest.raises(ValueError, match="choose one of"):
        damping_law("spring")
    with pytest.raises(ValueError, match="parameter 'e' is not allowed"):
        damping_law("dashpot", {"e": 1})
    with pytest.raises(ValueError, match="gamma=-1"):
        damping_law("dashpot", {"gamma": -1})
    with pytest.raises(ValueError, match="order=1"):
        derive_damping((m1,), law="dashpot", order=1)


def test_generated_table_and_document_are_fresh(monkeypatch):
    from lwa.symbolic.damping_document import damping_markdown, render_json

    monkeypatch.setenv("LWA_NO_CACHE", "1")
    text = (REPO / "lwa" / "symbolic" / "generated" / "damping.json").read_text()
    assert "Do not edit: generated by derivations/generate.py" in text[:300]
    assert text == render_json(), "damping.json is stale: run python derivations/generate.py"
    doc = (REPO / "derivations" / "damping_dimer.md").read_text()
    assert "Generated by `derivations/generate.py --damping-derivation`" in doc[:400]
    assert doc == damping_markdown(), (
        "damping_dimer.md is stale: run python derivations/generate.py --damping-derivation"
    )
    assert "monomer: zero, dimer: zero" in doc


def run(capsys, *argv):
    rc = main(list(argv))
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_coeffs_damping_text_and_json(capsys, monkeypatch):
    monkeypatch.setenv("LWA_NO_CACHE", "1")
    rc, out, _ = run(capsys, "coeffs", "--k", "3/2", "--damping", "dashpot")
    assert rc == 0
    assert "G = -D**2*m1**2/(24*(m1 + m2)**2)" in out  # the elastic ones first
    assert "prefactor = 2*D**2*gamma/(m1 + m2)" in out
    assert "D^0  u_xxt:  1" in out and "damping conventions:" in out
    rc, out, _ = run(
        capsys, "coeffs", "--k", "3/2", "--masses", "1", "--damping", "viscoelastic:tau=1e-6",
        "--format", "json",
    )  # fmt: skip
    assert rc == 0
    data = json.loads(out)
    assert data["I"] == "D**2/12"
    damp = data["damping"]
    assert damp["law"] == "viscoelastic" and damp["parameters"] == {"tau": "1/1000000"}
    assert damp["prefactor"] == "3*D**(5/2)/2000000"
    assert damp["terms"]["0"] == {"u_xt*u_xx/sqrt(u_x)": "1/2", "sqrt(u_x)*u_xxt": "1"}
    assert "first order in the damping" in damp["conventions"]
    rc, out, _ = run(
        capsys, "coeffs", "--k", "2", "--damping", "hunt-crossley", "--format", "latex"
    )
    assert rc == 0 and out.count("\\begin{align*}") == 2
    assert "\\text{coefficient of } D^{0}\\,u_{x}^{2} u_{xxt} &= 1" in out
    assert "\\text{dissipative leftover } D^{3}\\,E_{2}" in out


@pytest.mark.parametrize(
    "value, needle",
    [
        ("spring", "give a contact law with a damping term"),
        ("elastic", "no damping term"),
        ("restitution:e=0.5", "impact velocity"),
        ("dashpot:gamma=-1", "gamma=-1"),
        ("dashpot:gamma=1e", "not allowed"),
        ("dashpot:gamma.steel=2", "per-material"),
    ],
)
def test_coeffs_damping_refuses_bad_input(capsys, value, needle):
    rc, out, err = run(capsys, "coeffs", "--damping", value)
    assert rc == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "--damping" in lines[0] and needle in lines[0]


def test_coeffs_damping_refuses_unequal_contacts_and_numeric_masses(capsys):
    rc, _, err = run(
        capsys, "coeffs", "--damping", "dashpot", "--masses", "1,2", "--stiffness", "1,3"
    )
    assert rc == 2 and "--damping" in err and "stiffness" in err
    rc, _, err = run(capsys, "coeffs", "--damping", "dashpot", "--order", "1")
    assert rc == 2 and "--order=1" in err and "--damping" in err
    rc, _, err = run(capsys, "coeffs", "--damping", "dashpot", "--m1", "1")
    assert rc == 2 and "--m1" in err and "--damping" in err


@pytest.mark.parametrize("law", list(DAMPING_LAWS))
def test_dimer_closures_agree_in_the_linear_terms_and_where_no_leftover(law):
    d = derive_damping((m1, m2), k="k", law=law)
    gens = [sp.Symbol(f"{c}{n}") for c in "rs" for n in range(2, 6)]

    def linear(p):
        poly = sp.Poly(sp.expand(p), *gens)
        return {mon: sp.factor(c) for mon, c in poly.terms() if sum(mon) == 1}

    lin = {c: linear(per[2]) for c, per in d.p.items()}
    assert lin["m1"] == lin["m2"] == lin["sum"] and lin["m1"]
    # the nonlinear laws' closures differ where the D^3 leftovers are not zero ...
    if law in ("hunt-crossley", "power", "viscoelastic"):
        assert sp.expand(d.p["m1"][2] - d.p["m2"][2]) != 0 and 3 in d.leftovers
    else:  # the dashpot leaves none: one PDE
        assert d.leftovers == {} and d.p["m1"] == d.p["m2"] == d.p["sum"]
    # ... and agree for equal masses, where there is no leftover
    eq = derive_damping((m1, m1), k="k", law=law)
    assert eq.leftovers == {}
    assert eq.p["m1"] == eq.p["m2"] == eq.p["sum"]


def _lattice_check(masses, law, values):
    """Relative errors at D = 0.02 and 0.01 of the series force on bead 1 (to D^3 relative)
    against the lattice's damping force on bead 1, evaluated directly (mpmath, 50 digits)
    on smooth fields u(x) = x + sin(x)/5, u_t(x) = x/2 + 3 sin(13 x/10)/10 at x = 2/5 with
    the other beads placed by the ansatz (bead 2 at w = S u, the next cells shifted)."""
    import mpmath as mp

    mp.mp.dps = 50
    x = sp.Symbol("x")
    fields = (x + sp.sin(x) / 5, x / 2 + sp.Rational(3, 10) * sp.sin(sp.Rational(13, 10) * x))
    order = 4
    kk = dmod.normalise_k("3/2")
    spec = damping_law(law, values, kk)
    dm = dmod._damped(tuple(sp.S(m) for m in masses), False, kk, order, spec.a, spec.b)
    a, b, N = mp.mpf(sp.Rational(spec.a)), mp.mpf(sp.Rational(spec.b)), len(masses)
    U, V = (
        [mp.mpf(sp.N(sp.diff(f, x, j).subs(x, sp.Rational(2, 5)), 50)) for j in range(12)]
        for f in fields
    )

    def rational(c):
        return mp.mpf(int(c.numerator)) / int(c.denominator)

    def series(p, D):
        tot = mp.mpf(0)
        for m, c in p.terms():
            t = rational(c) * D ** m[0]
            for n, e in zip(range(2, order + 2), m[1 : 1 + order]):
                t *= (U[n] / U[1]) ** e
            for n, e in zip(range(2, order + 2), m[1 + order :]):
                t *= (V[n] / V[1]) ** e
            tot += t
        return tot

    def bead(i, shift, dd, D):  # w_(i+1)(x + shift D) = sum_n b_n D^n d^n u (x + shift D)
        taylor = [
            sum(dd[n + j] * (shift * D) ** j / mp.factorial(j) for j in range(8)) for n in range(5)
        ]
        return sum(rational(c) * D**n * taylor[n] for n, c in enumerate(dm.ops[i]) if c)

    def force(d, w):
        return d**a * mp.sign(w) * abs(w) ** b

    errs = []
    for D in (mp.mpf("0.02"), mp.mpf("0.01")):
        right = [bead(1, 0, f, D) if N > 1 else bead(0, 1, f, D) for f in (U, V)]
        here = [bead(0, 0, f, D) for f in (U, V)]
        left = [bead(N - 1, -N, f, D) for f in (U, V)]
        direct = force(right[0] - here[0], right[1] - here[1])
        direct -= force(here[0] - left[0], here[1] - left[1])
        approx = D ** (a + b) * U[1] ** a * V[1] ** b * series(dm.rho[0], D)
        errs.append(abs(direct - approx) / abs(direct))
    return errs


@pytest.mark.parametrize(
    "law, values",
    [("dashpot", {}), ("viscoelastic", {}), ("hunt-crossley", {}), ("power", {"alpha": 1.75})],
)
@pytest.mark.parametrize("masses, power", [((1,), 4), ((1, sp.Rational(1, 2)), 3)])
def test_series_against_the_lattice_damping_force(masses, power, law, values):
    # the series holds every order to D^3 relative: its error falls as D^4 for the monomer
    # (whose odd orders vanish) and as D^3 for the dimer; a wrong term at any order kept
    # would make it fall no faster than D^3 (monomer) or D^2 (dimer)
    e1, e2 = _lattice_check(masses, law, values)
    assert e1 < 1e-5
    assert abs(float(e1 / e2) / 2**power - 1) < 0.05
