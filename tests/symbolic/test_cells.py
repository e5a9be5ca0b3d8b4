"""The long-wave theory of an N-bead cell (lwa.symbolic.cell) against exact reductions:
the 1:1 dimer engine, Nesterenko's monomer, the doubled dimer cell, the linear acoustic
dispersion of the lattice (an independent computation), and lwa.theory's numbers."""

import os
import subprocess
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp

from lwa import theory
from lwa.symbolic import arch_ode_residual, cell_cache, consistency
from lwa.symbolic import cell as cellmod
from lwa.symbolic.cell import cell_closures, cell_symbols, derive_cell, solve_cell_consistency
from lwa.symbolic.cell_numeric import cell_prediction
from lwa.symbolic.consistency import monomial
from lwa.symbolic.series import normalise_k
from tests.support import REPO
from tests.support import paper as P

k, D = sp.Symbol("k", positive=True), sp.Symbol("D", positive=True)
t = sp.Symbol("t", positive=True)
SLOW = pytest.mark.slow
# symbolic k and Hertz in the fast suite; the other exponents in the slow one
KS = ["k", "3/2", pytest.param(2, marks=SLOW), pytest.param("5/2", marks=SLOW)]


@pytest.fixture(autouse=True)
def _no_disk_cache(monkeypatch):
    monkeypatch.setenv("LWA_NO_CACHE", "1")


def _same(a, b):
    return sp.simplify(a - b) == 0


# -- N = 2 is the paper's dimer --------------------------------------------------------
@pytest.mark.parametrize("kk", KS)
@pytest.mark.parametrize("closure", ["m1", "m2", "sum"])
def test_two_bead_cell_is_the_papers_dimer(kk, closure):
    # beq1-beq4 for every closure, beq5-beq7 and eq4's time scale for the paper's m1
    (m1, m2), _ = cell_symbols(2)
    kv = normalise_k(kk)
    c = derive_cell((m1, m2), k=kk, closure=closure)
    rep = {P.k: kv, P.m1: m1, P.m2: m2, P.D: D}
    assert all(_same(c.b[2][n], P.B[n].subs(rep)) for n in range(1, 5))
    assert _same(c.tau, t * P.TAU.subs(rep))
    assert _same(c.I, P.I.subs(rep))  # I is common to the closures
    if closure == "m1":
        assert _same(c.G, P.G.subs(rep)) and _same(c.H, P.H.subs(rep))
    elif kv == 2:  # G ~ (k - 1)(k - 2): it vanishes at k = 2 for every closure
        assert c.G == 0 and _same(P.G.subs(rep), 0)
    else:  # the other closures differ from the paper's by multiples of the leftovers
        assert not _same(c.G, P.G.subs(rep))
        assert _same(c.G.subs(m2, m1), P.G.subs(rep).subs(m2, m1))
    # the ansatz first fails at D^(k+3), for the monomer it does not; no D^1 term
    assert set(c.leftovers) == {3} and set(c.leftovers[3]) == {2}
    assert all(_same(v.subs(m2, m1), 0) for v in c.leftovers[3][2].values())
    assert c.odd_terms == {}


def test_two_bead_cell_beta_is_the_papers_k32_formula():
    w = sp.Symbol("w", positive=True)
    c = derive_cell((1, w), k="3/2", closure="m1")
    paper = P.beta_k32().subs({P.om: w, P.D: D})
    assert sp.simplify(sp.radsimp(paper**2 - c.beta**2)) == 0
    for x in ("1/20", "2733/10000", "1", "37/10", "50"):
        diff = (paper - c.beta).subs({w: sp.Rational(x), D: 1})
        assert abs(sp.N(diff, 50)) < 1e-40
    assert _same(c.beta.subs(w, 1), sp.sqrt(10) / (5 * D))  # the monomer (the text)


def test_closure_names():
    assert cell_closures(1) == ("m1", "sum") and cell_closures(2) == ("m1", "m2", "sum")
    assert cell_closures(3) == ("bead1", "bead2", "bead3", "sum")
    assert derive_cell([1, 2], k="3/2", closure="m1") is derive_cell([1, 2], k="3/2")
    # a cell of three or more beads takes the paper's m1, m2 for its first two beads
    assert derive_cell([1, 2, 3], k="3/2", closure="m2") is derive_cell(
        [1, 2, 3], k="3/2", closure="bead2"
    )
    assert derive_cell([1, 2, 3], k="3/2").closure == "bead1"


# -- identical beads: Nesterenko ---------------------------------------------------------
@pytest.mark.parametrize("kk", KS)
@pytest.mark.parametrize("N", [1, 2, 3, 4])
def test_identical_beads_give_the_monomer(kk, N):
    m = sp.Symbol("m", positive=True)
    kv = normalise_k(kk)
    for closure in cell_closures(N):
        c = derive_cell([m] * N, k=kk, closure=closure)
        for i in range(2, N + 1):
            for n in range(1, 5):
                assert c.b[i][n] == sp.Rational((i - 1) ** n, sp.factorial(n)), (i, n)
        assert c.leftovers == {}
        assert _same(c.G, D**2 * (kv - 1) * (kv - 2) / 24)
        assert _same(c.H, D**2 * (kv - 1) / 6)
        assert _same(c.I, D**2 / 12)
        assert _same(c.tau, t * sp.sqrt(kv * D ** (kv + 1) / m))
        assert _same(c.beta, sp.sqrt(6) * (kv - 1) / (D * sp.sqrt(kv * (kv + 1))))


# -- the doubled dimer cell --------------------------------------------------------------
@pytest.mark.parametrize("kk", ["k", "3/2"])
@pytest.mark.parametrize(
    "c4, c2", [("bead1", "m1"), ("bead3", "m1"), ("bead2", "m2"), ("bead4", "m2"), ("sum", "sum")]
)
def test_cell_1w1w_is_the_dimer_1w(kk, c4, c2):
    w = sp.Symbol("w", positive=True)
    a = derive_cell([1, w, 1, w], k=kk, closure=c4)
    b = derive_cell([1, w], k=kk, closure=c2)
    for name in ("G", "H", "I", "tau", "beta", "B_over_Vs"):
        assert _same(getattr(a, name), getattr(b, name)), name
    # bead 3 is bead 1 of the next dimer: its series is the Taylor shift by 2D
    assert all(a.b[3][n] == sp.Rational(2**n, sp.factorial(n)) for n in range(1, 5))
    # bead 4 is the dimer's w shifted by 2D
    for n in range(1, 5):
        shifted = sum(
            (b.b[2].get(j, 1 if j == 0 else 0)) * sp.Rational(2 ** (n - j), sp.factorial(n - j))
            for j in range(0, n + 1)
        )
        assert _same(a.b[4][n], shifted), n


# -- the linear acoustic dispersion of the lattice (independent of the ansatz) -----------
def _bloch_branch(masses, kappas):
    """omega^2 = a2 q^2 + a4 q^4 + ... of the acoustic branch of the linear lattice with
    springs kappa_i (contact i: bead i to i+1), cell length N (D = 1)."""
    N = len(masses)
    q, lam, a2, a4 = sp.symbols("q lambda a2 a4")
    z = sp.exp(sp.I * q * N)
    Kmat = sp.zeros(N, N)
    for i in range(N):
        right, left = kappas[i], kappas[i - 1]
        Kmat[i, i] += right + left
        j = (i + 1) % N
        Kmat[i, j] -= right * (z if i == N - 1 else 1)
        Kmat[j, i] -= right * (1 / z if i == N - 1 else 1)
    P = (Kmat - lam * sp.diag(*masses)).det(method="berkowitz")
    P = sp.expand(P.subs(lam, a2 * q**2 + a4 * q**4))
    ser = sp.expand(sp.series(P, q, 0, 2 * N + 4).removeO())
    c_low = sp.Poly(ser, q).all_coeffs()[::-1]
    eqs = [sp.simplify(sp.expand(x)) for x in c_low if sp.simplify(x) != 0]
    s2 = sp.solve(eqs[0], a2)
    s2 = [s for s in s2 if s != 0][0]
    s4 = sp.solve(eqs[1].subs(a2, s2), a4)[0]
    return sp.simplify(s2), sp.simplify(s4)


@pytest.mark.parametrize(
    "masses, stiffness, kk",
    [
        ((1, 2), None, "3/2"),
        ((1, sp.Rational(1, 3), 2), None, "3/2"),
        pytest.param((1, 1, sp.Rational(1, 2)), (1, 8, 27), "3/2", marks=SLOW),  # A^(-2/3)
        ((3, 1, 2), (1, 4, 9), 2),  # A^(-1/2) = 1, 1/2, 1/3
        pytest.param((1, 2, 3, 4), (1, 8, 1, 27), 3, marks=SLOW),
    ],
)
def test_I_and_time_scale_match_the_lattice_dispersion(masses, stiffness, kk):
    kv = normalise_k(kk)
    N = len(masses)
    c = derive_cell(masses, stiffness, k=kk)
    shares = c.shares
    assert sp.nsimplify(sum(shares)) == N
    # linear spring of contact i about the uniform strain 1 (D = 1): k A_i c_i^(k-1) = k K / c_i
    kappas = [sp.nsimplify(kv * c.K / ci) for ci in shares]
    a2, a4 = _bloch_branch(masses, kappas)
    T2 = (c.tau / t) ** 2  # N k K D^(k+1) / M
    assert _same(a2, T2.subs(D, 1))
    for closure in cell_closures(N):
        cc = derive_cell(masses, stiffness, k=kk, closure=closure)
        assert _same(a4, -T2.subs(D, 1) * cc.I.subs(D, 1)), closure


def test_shares_and_effective_stiffness():
    c = derive_cell([1, 1], [1, 8], k=3)
    assert c.shares == (sp.Rational(4, 3), sp.Rational(2, 3))
    assert c.K == sp.Rational(64, 27)
    assert c.b[2][1] == sp.Rational(4, 3)
    # scaling every stiffness scales K and leaves the rest
    c7 = derive_cell([1, 1], [7, 56], k=3)
    assert c7.K == 7 * c.K and c7.G == c.G and c7.I == c.I


# -- relabelling and the odd term --------------------------------------------------------
@pytest.mark.parametrize("kk", [pytest.param("k", marks=SLOW), "3/2"])
def test_cyclic_relabelling_trimer(kk):
    (m1, m2, m3), _ = cell_symbols(3)
    a = derive_cell((m1, m2, m3), k=kk, closure="sum")
    b = derive_cell((m2, m3, m1), k=kk, closure="sum")
    # the same chain: the time scale and the dispersive I agree ...
    assert _same(a.tau, b.tau)
    assert _same(a.I, b.I)
    # ... the nonlinear G, H (hence beta) depend on which bead carries u
    assert not _same(a.G, b.G) and not _same(a.H, b.H)
    assert not _same(a.beta, b.beta)
    # both agree for the monomer
    rep = {m2: m1, m3: m1}
    assert _same(a.G.subs(rep), b.G.subs(rep))


def test_odd_term_only_without_mirror_symmetry():
    (m1, m2, m3), _ = cell_symbols(3)
    c = derive_cell((m1, m2, m3), k="k", closure="m1")
    ((mon, coeff),) = c.odd_terms.items()
    assert mon == monomial({2: 2}, k)  # u_x^(k-2) u_xx^2
    assert _same(coeff, -(k - 1) * (m2 - m3) / (2 * (m1 + m2 + m3)))
    # bead 1 between two equal neighbours: no odd term; the sum closure never has one
    assert derive_cell((m1, m2, m2), k="k", closure="bead1").odd_terms == {}
    assert derive_cell((m1, m2, m3), k="k", closure="sum").odd_terms == {}
    # the trimer's ansatz already fails at D^(k+2) (the dimer's at D^(k+3)), even for a
    # 2:1 cell; only identical beads are consistent there
    assert min(c.leftovers) == 2
    for left in c.leftovers[2].values():
        assert all(_same(v.subs({m2: m1, m3: m1}), 0) for v in left.values())
        assert all(not _same(v.subs(m3, m2), 0) for v in left.values())


# -- the travelling wave of a trimer solves its ODE ------------------------------------
@pytest.mark.parametrize("kk", ["3/2", 2])
def test_trimer_arch_solves_ode(kk):
    c = derive_cell([1, sp.Rational(1, 2), sp.Rational(1, 5)], k=kk, closure="sum")
    kv = normalise_k(kk)
    with mpmath.workdps(40):
        G, H, I = (mpmath.mpf(sp.N(getattr(c, n).subs(D, 1), 45)) for n in "GHI")
        beta = mpmath.mpf(sp.N(c.beta.subs(D, 1), 45))
        B = mpmath.mpf(sp.N(c.B_over_Vs, 45))
        kf = mpmath.mpf(kv.p) / kv.q
        for frac in ("0.1", "0.5", "0.9"):
            xi = mpmath.mpf(frac) * (mpmath.pi / 2) / beta
            res = arch_ode_residual(G, H, I, kf, beta, B, mpmath.mpf(1), xi)
            m = 2 / (kf - 1)
            scale = abs(B * m * beta * mpmath.cos(beta * xi) ** (m - 1) * mpmath.sin(beta * xi))
            assert abs(res) < mpmath.mpf("1e-30") * scale  # 40 digits: exact identity


# -- numbers: the same conventions as lwa.theory --------------------------------------------
@pytest.mark.parametrize("kk", [1.5, 2.0, 2.5])
@pytest.mark.parametrize("closure", ["m1", "m2", "sum"])
@pytest.mark.parametrize("w", [0.1, 0.6, 1.7])
def test_numbers_match_lwa_theory_for_dimers(kk, closure, w):
    p = cell_prediction([1, w], k=kk, closure=closure)
    ref = theory.beta(w, kk, 1.0, closure, on_missing="nan")
    if not np.isfinite(ref):
        assert not p.exists and p.beta is None and p.reason
        return
    # both evaluate the same exact expression, mpmath here and numpy there: 1e-12
    assert p.exists
    assert p.beta == pytest.approx(float(ref), rel=1e-12)
    assert p.width == pytest.approx(float(theory.width(w, kk, 1.0, closure)), rel=1e-12)
    assert p.fwhm_strain == pytest.approx(float(theory.fwhm_strain(w, kk, 1.0, closure)), rel=1e-12)
    assert p.fwhm_force == pytest.approx(float(theory.fwhm_force(w, kk, 1.0, closure)), rel=1e-12)
    ref_B = float(theory.amplitude_constant(w, kk, closure))
    assert p.amplitude_constant == pytest.approx(ref_B, rel=1e-10)
    # time scale: theory's rescaled_speed uses sqrt(2 k D^(k+1) / (m1 + m2))
    assert p.speed_factor_per_D == pytest.approx(float(np.sqrt(2 * kk / (1 + w))), rel=1e-14)


def test_numeric_unequal_stiffness_matches_exact():
    masses, stiffness = [1, 1, 0.5], [1, 0.6, 0.6]
    exact = derive_cell(masses, stiffness, k="3/2", closure="sum")
    p = cell_prediction(masses, stiffness, k=1.5, closure="sum")
    assert p.beta == pytest.approx(float(sp.N(exact.beta.subs(D, 1), 30)), rel=1e-13)
    assert p.K == pytest.approx(float(sp.N(exact.K, 30)), rel=1e-13)
    # only stiffness ratios enter beta
    p2 = cell_prediction(masses, [3 * a for a in stiffness], k=1.5, closure="sum")
    assert p2.beta == pytest.approx(p.beta, rel=1e-13)
    assert p2.K == pytest.approx(3 * p.K, rel=1e-13)


def test_prediction_reports_missing_arch():
    p = cell_prediction([1, 8], k=3, closure="m1")  # dimer k = 3, omega = 8: no arch
    assert not p.exists and p.beta is None and "G + H + I" in p.reason


# -- inputs -------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(masses=[]), "masses"),
        (dict(masses=[1, -1]), r"masses\[1\]=-1"),
        (dict(masses=[1, "x+"]), r"masses\[1\]"),
        (dict(masses=3), "masses=3"),
        (dict(masses=[1, 2], stiffness=[1]), "stiffness"),
        (dict(masses=[1, 2], stiffness=[1, 0]), r"stiffness\[1\]=0"),
        (dict(masses=[1, 2, 3], closure="bead4"), "closure='bead4'"),
        (dict(masses=[1, 2], closure="bead1"), "closure='bead1'"),
        (dict(masses=[1], closure="m2"), "closure='m2'"),
        (dict(masses=[1, 2], k=1), "k=1"),
        (dict(masses=[1, 2], order=0), "order=0"),
    ],
)
def test_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        derive_cell(**kwargs)


def test_consistency_doctest_values():
    res = solve_cell_consistency([2, 1, 1], k="3/2", order=3)
    assert res.b[2][1] == 1 and res.b[3][1] == 2


# -- disk cache ---------------------------------------------------------------------------
def test_disk_cache_round_trip(tmp_path, monkeypatch):
    monkeypatch.setenv("LWA_CACHE_DIR", str(tmp_path))
    cellmod._derive_cell_memo.cache_clear()
    first = derive_cell([1, 3, 2], k="5/2", closure="sum", cache=True)
    files = list(tmp_path.glob("*.json"))
    assert len(files) == 1
    cellmod._derive_cell_memo.cache_clear()
    second = derive_cell([1, 3, 2], k="5/2", closure="sum", cache=True)
    assert second is not first and second == first  # every field (dataclass equality)
    # a corrupt entry is derived again, not trusted
    files[0].write_bytes(b"not JSON")
    cellmod._derive_cell_memo.cache_clear()
    third = derive_cell([1, 3, 2], k="5/2", closure="sum", cache=True)
    assert third == first
    assert cell_cache.clear() == 1


@pytest.mark.parametrize("fmt", ["json", "text"])
def test_cached_cell_document_is_byte_identical(tmp_path, fmt):
    """``lwa coeffs`` prints the same document from a fresh and from a cached derivation.

    Symbolic k: a pickled entry came back as ``73/454 - 73*k/454`` where the derivation
    holds ``-73*(k - 1)/454`` (the rebuilt ``Mul`` distributes its number); the tree codec
    rebuilds the stored trees. Each run is a fresh process.
    """
    env = {**os.environ, "LWA_CACHE_DIR": str(tmp_path)}
    env.pop("LWA_NO_CACHE", None)
    cmd = [sys.executable, "-m", "lwa.cli", "coeffs", "--k", "k", "--masses", "1,1,0.27"]
    cmd += ["--order", "4", "--format", fmt]
    out = [subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout]
    assert len(list(tmp_path.glob("*.json"))) >= 1  # the cell derivation was stored
    out.append(subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout)
    assert out[0] == out[1]


@pytest.mark.parametrize("kk", ["k", "3/2"])
def test_solve_verified_by_full_recomputation(kk):
    # the solve probes the linear structure once; recomputing every E_i with all b's
    # substituted must leave no target monomial, and the forces must agree
    ms, _ = cell_symbols(3)
    targets, drho = consistency.verify(ms, False, normalise_k(kk), 4)
    assert targets and all(t == 0 for t in targets)
    assert all(d == 0 for d in drho)
    targets, drho = consistency.verify(
        tuple(sp.Integer(x) for x in (1, 2, 5)), True, normalise_k(kk), 4
    )
    assert all(t == 0 for t in targets) and all(d == 0 for d in drho)


# -- generated documents ------------------------------------------------------------------
def _generate_module():
    import importlib.util

    path = REPO / "derivations" / "generate.py"
    spec = importlib.util.spec_from_file_location("lwa_derivations_generate", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize(
    "name", ["cell_trimer_k3_2.md", pytest.param("paper_cells.md", marks=SLOW)]
)
def test_cell_documents_are_fresh(name):
    gen = _generate_module()
    text = (gen.HERE / name).read_text()
    assert "Do not edit: generated by derivations/generate.py" in text[:200]
    assert text == gen.DOCS[name](), f"derivations/{name} is stale: run generate.py"


def test_mirror_labelling_bead1_closure():
    # reflecting the chain maps the labelling (m1, m2, m3) to (m1, m3, m2): the bead-1
    # closure's even terms are reflection invariant, its odd term changes sign; the sum
    # closure (cell = the beads to the right of bead 1) is not invariant
    (m1, m2, m3), _ = cell_symbols(3)
    a = derive_cell((m1, m2, m3), k="3/2")
    b = derive_cell((m1, m3, m2), k="3/2")
    assert all(_same(getattr(a, n), getattr(b, n)) for n in ("G", "H", "I", "beta"))
    (ca,) = a.odd_terms.values()
    (cb,) = b.odd_terms.values()
    assert _same(ca, -cb) and not _same(ca, 0)
    sa = derive_cell((m1, m2, m3), k="3/2", closure="sum")
    sb = derive_cell((m1, m3, m2), k="3/2", closure="sum")
    assert not _same(sa.G, sb.G)


def test_to_dict_round_trips():
    import json

    c = derive_cell([1, 2, 3], [1, 4, 9], k=2, closure="sum")
    d = json.loads(json.dumps(c.to_dict()))
    assert _same(sp.sympify(d["G"], locals={"D": D}), c.G)
    assert _same(sp.sympify(d["beta"], locals={"D": D}), c.beta)
    assert d["closure"] == "sum" and d["stiffness"] == ["1", "4", "9"]
    assert set(d["b"]) == {"2", "3"} and set(d["b"]["2"]) == {"1", "2", "3", "4"}
    assert "mean bead spacing" in d["conventions"]


def test_no_arch_where_the_odd_term_is_not_zero():
    # (1, 1, 0.27): bead 1 sits between 0.27 and 1, so its equation carries the D^1 term
    # -(k - 1)(m2 - m3) / (2M) u_x^(k-2) u_xx^2 = -73/908 at k = 3/2, which eq4 lacks
    c = derive_cell([1, 1, 0.27], k="3/2", closure="m1")
    assert c.odd_terms == {monomial({2: 2}, sp.Rational(3, 2)): sp.Rational(-73, 908)}
    p = cell_prediction([1, 1, 0.27], closure="m1")
    assert not p.exists and p.beta is None and p.width is None
    assert "D^1 term" in p.reason and "-0.0803965" in p.reason
    assert p.odd_term == pytest.approx(73 / 908, rel=1e-15)
    # the sum closure has no odd term; bead 1 between equal neighbours neither
    assert cell_prediction([1, 1, 0.27], closure="sum").exists
    mirror = cell_prediction([1, 0.27, 0.27], closure="m1")
    assert mirror.exists and mirror.odd_term == 0 and mirror.beta > 0
    # contacts break the mirror too: bead 1's left contact (A_3) differs from its right (A_1)
    assert cell_prediction([1, 0.27, 0.27], [1, 2, 1], closure="m1").exists
    assert not cell_prediction([1, 0.27, 0.27], [2, 1, 1], closure="m1").exists
