"""The two-field long-wave models (twofield, pade): derivation, limits, symmetry, accuracy."""

import math
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from lwa.cell import Cell
from lwa.generated import closed_forms
from lwa.generated import twofield as gen
from lwa.models import get_model
from lwa.models.twofield import split_wave_fwhm, split_wave_profile
from lwa.symbolic import SYMBOLS
from lwa.symbolic import twofield as tf

KS = (1.5, 2.0, 2.5)
MODELS = ("twofield", "pade")
NU, KAP = tf.SYMBOLS["nu"], tf.SYMBOLS["kappa"]


# -- derivation ---------------------------------------------------------------------------
def test_acoustic_branch_l1_is_the_papers_I():
    """Two independent derivations: the dimer's acoustic branch (det of the 2x2 strain
    operator) and the paper's consistency ansatz (beq7) give the same dispersion."""
    br = tf.acoustic_branch(2)
    I = sp.sympify(closed_forms.EXPRESSIONS["m1"]["I"], locals=SYMBOLS)  # fresh: test_generated
    l1 = br.l[1].subs({tf.m1: 1, tf.m2: SYMBOLS["omega"]})
    assert sp.simplify(I / SYMBOLS["D"] ** 2 - l1) == 0


def test_acoustic_branch_limits_are_the_monomer_series():
    """nu = 1: the monomer 4 sin^2(q/2)/q^2; nu -> 0: the effective monomer of spacing 2D,
    sin^2(q)/q^2 (both expanded here by SymPy, independently of the 2x2 derivation)."""
    q = sp.Symbol("q")
    br = tf.acoustic_branch(2)
    for nu, L in ((1, (sp.sin(q / 2) / (q / 2)) ** 2), (0, (sp.sin(q) / q) ** 2)):
        s = sp.series(L, q, 0, 6).removeO()
        assert br.l_nu[1].subs(NU, nu) == -s.coeff(q, 2)
        assert br.l_nu[2].subs(NU, nu) == s.coeff(q, 4)


def test_acoustic_branch_is_symmetric():
    br = tf.acoustic_branch(2)
    for e in br.l.values():
        assert sp.simplify(e - e.subs({tf.m1: tf.m2, tf.m2: tf.m1}, simultaneous=True)) == 0


def test_two_field_reduction_order_two():
    """a2 + b2 equals the acoustic branch's l1 (kappa^2 = 1 - nu); only kappa^2 enters."""
    red = tf.reduce_two_field(2)
    l1 = tf.acoustic_branch(2).l_nu[1]
    assert sp.simplify(red.dispersion - l1.subs(NU, 1 - KAP**2)) == 0
    assert red.a2 == KAP**2 / 8
    assert red.splits[2] == (red.a2, red.b2) and red.leftovers == {}
    assert not sp.expand(red.a2 + red.b2).has(KAP**3)


def test_pade_split_reproduces_the_branch_to_q4():
    a, b = tf.pade_split()
    br = tf.acoustic_branch(2)
    q2 = sp.Symbol("q2")
    s = sp.series((1 - b * q2) / (1 + a * q2), q2, 0, 3).removeO()
    assert sp.simplify(s.coeff(q2, 1) + br.l_nu[1]) == 0
    assert sp.simplify(s.coeff(q2, 2) - br.l_nu[2]) == 0


def test_generated_module_is_fresh():
    path = Path(gen.__file__)
    text = path.read_text()
    assert tf.HEADER in text[:300]
    assert text == tf.render_module(), "stale: run python derivations/generate_twofield.py"


@pytest.mark.parametrize("name", sorted(gen.EXPRESSIONS))
def test_generated_code_matches_mpmath(name):
    """Each generated numpy function against its expression lambdified at 30 digits."""
    args = [tf.SYMBOLS[a] for a in tf._ARGS[name]]
    expr = sp.sympify(gen.EXPRESSIONS[name], locals=tf.SYMBOLS)
    ref = sp.lambdify(args, expr, "mpmath")
    rng = np.random.default_rng(3)
    ranges = {"nu": (0.0, 1.0), "rho": (0.05, 2.0), "a": (0.0, 0.2), "b": (0.01, 0.3)}
    ranges["k"] = (1.05, 3.0)
    pts = [rng.uniform(*ranges[a], 50) for a in tf._ARGS[name]]
    got = gen.FUNCTIONS[name](*pts)
    with mpmath.workdps(30):
        want = np.array([float(ref(*map(mpmath.mpf, p))) for p in zip(*pts)])
    # relative 1e-12: the worst float cancellation among these short expressions
    assert np.allclose(got, want, rtol=1e-12, atol=1e-14)


# -- the travelling wave --------------------------------------------------------------------
@pytest.mark.parametrize("k", KS)
@pytest.mark.parametrize("a, b", [(1 / 30, 1 / 20), (1 / 8, 5 / 24), (0.0, 1 / 12)])
def test_quadrature_fwhm_matches_ode_integration(a, b, k):
    """FWHM from the first integral against integrating (b y^k + a y)'' = y - y^k from the
    peak (scipy, rtol 1e-11): agreement to 1e-7 relative."""
    top = float(gen.X_max(a, b, k)) ** (1 / (k - 1))

    def rhs(_, s):
        y, yp = s
        hy = a + b * k * y ** (k - 1)
        hyy = b * k * (k - 1) * y ** (k - 2)
        return [yp, (y - y**k - hyy * yp**2) / hy]

    ev = lambda _, s: s[0] - top / 2  # noqa: E731
    ev.terminal = True
    sol = solve_ivp(rhs, [0, 20], [top, 0.0], events=ev, rtol=1e-11, atol=1e-13)
    assert abs(2 * sol.t_events[0][0] / split_wave_fwhm(a, b, k) - 1) < 1e-7


def test_profile_has_its_fwhm():
    a, b, k = 1 / 30, 1 / 20, 1.5
    f = split_wave_fwhm(a, b, k)
    y = split_wave_profile([0.0, f / 2], a, b, k)
    assert abs(y[1] / y[0] - 0.5) < 1e-4  # linear interpolation of log y on the table


def test_nesterenko_limit_amplitude():
    """a = 0, b = 1/12 is Nesterenko's equation for the force: y_max^(k-1) = 2k/(k+1)."""
    for k in KS:
        assert math.isclose(float(gen.X_max(0.0, 1 / 12, k)), 2 * k / (k + 1), rel_tol=1e-14)


# -- limits and symmetry of the models -------------------------------------------------------
@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("k", KS)
@pytest.mark.parametrize("omega", [0.05, 0.1, 0.3, 0.8, 0.97])
def test_relabelling_symmetry_is_exact(model, k, omega):
    m = get_model(model)
    p, q = m.predict(Cell.dimer(omega, k)), m.predict(Cell.dimer(omega, k).relabelled())
    assert p.exists == q.exists
    for name in ("fwhm_strain", "fwhm_force", "amplitude_constant"):
        x, y = getattr(p, name), getattr(q, name)
        assert (math.isnan(x) and math.isnan(y)) or x == y  # bit for bit (nu is symmetric)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("k", KS)
def test_monomer_limit(model, k):
    m = get_model(model)
    p, q = m.predict(Cell.monomer(k)), m.predict(Cell.dimer(1.0, k))
    assert p.fwhm_strain == q.fwhm_strain and p.amplitude_constant == q.amplitude_constant
    near = m.predict(Cell.dimer(1 - 1e-7, k))
    assert abs(near.fwhm_strain / p.fwhm_strain - 1) < 1e-6


@pytest.mark.parametrize("k", KS)
def test_pade_effective_monomer_limit_is_exact(k):
    """omega -> 0: light beads quasi-static, an effective monomer of spacing 2D: the Pade
    model's width doubles exactly and its amplitude constant is the monomer's."""
    m = get_model("pade")
    mono, light = m.predict(Cell.monomer(k)), m.predict(Cell.dimer(1e-9, k))
    assert abs(light.fwhm_strain / (2 * mono.fwhm_strain) - 1) < 1e-7
    assert abs(light.amplitude_constant / mono.amplitude_constant - 1) < 1e-7


def test_twofield_effective_monomer_limit_at_its_order():
    """The O(D^2) model reproduces the effective monomer's dispersion (a + b = 4/12) but
    not its split: its omega -> 0 width is 1.79 (not 2) times its monomer width."""
    m = get_model("twofield")
    a0, b0 = m.split(Cell.dimer(1e-12))
    a1, b1 = m.split(Cell.monomer())
    assert math.isclose(a0 + b0, 4 * (a1 + b1), rel_tol=1e-10)
    ratio = m.predict(Cell.dimer(1e-9)).fwhm_strain / m.predict(Cell.monomer()).fwhm_strain
    assert 1.79 < ratio < 1.80


@pytest.mark.parametrize("omega, exists", [(0.114, True), (0.115, False), (0.684, False)])
def test_pade_existence_boundary(omega, exists):
    """l2 < 0 for 0.11442 < omega < 0.68408 (roots of omega^4 - 11 omega^3 + 21 omega^2 ...)."""
    ok, why = get_model("pade").existence(Cell.dimer(omega))
    assert ok is exists
    assert exists or "l2" in why


# -- agreement with the monomer's exact travelling wave ---------------------------------------
# (model, k) -> error (%) of strain FWHM and of B/V_s^(2/(k-1)) against lwa.exact.monomer_wave,
# as reached; the reference is exact to 1e-12, so the bound is the value +- 0.05 point.
REACHED_MONOMER = {
    ("pade", 1.5): (+2.20, -0.71),
    ("pade", 2.0): (+5.95, -1.69),
    ("pade", 2.5): (+9.69, -2.53),
    ("twofield", 1.5): (+14.79, -3.18),
    ("twofield", 2.0): (+25.83, -4.60),
    ("twofield", 2.5): (+34.64, -5.39),
}


@pytest.mark.parametrize("key", sorted(REACHED_MONOMER))
def test_errors_against_the_exact_monomer_wave(key):
    from lwa.exact import monomer_wave

    model, k = key
    ex = monomer_wave(k)
    p = get_model(model).predict(Cell.monomer(k))
    ef = 100 * (p.fwhm_strain / ex.fwhm_strain - 1)
    ea = 100 * (p.amplitude_constant / ex.amplitude_constant - 1)
    want_f, want_a = REACHED_MONOMER[key]
    assert abs(ef - want_f) < 0.05, (ef, want_f)
    assert abs(ea - want_a) < 0.05, (ea, want_a)


# -- agreement with the chain ----------------------------------------------------------------
# (model, k, omega) -> error of strain FWHM and of B/V_s^(2/(k-1)) against the settled pulse
# of lwa.measure.measure_pulse (250 beads, velocity 1), as measured; the bound is the
# measured value +- 0.3 points (run-to-run variation of the measurement is < 0.1 point).
REACHED = {
    ("pade", 1.5, 1.0): (+2.2, -0.7),
    ("pade", 2.0, 1.0): (+5.9, -1.7),
    ("pade", 2.5, 1.0): (+9.7, -2.5),
    ("pade", 1.5, 0.1): (+4.7, -1.6),
    ("pade", 1.5, 0.8): (+8.0, -0.9),
    ("twofield", 1.5, 1.0): (+14.8, -3.2),
    ("twofield", 1.5, 0.27): (-15.5, +1.5),
}


@pytest.mark.parametrize("key", sorted(REACHED))  # ~1 s each (250-bead chain)
def test_errors_against_the_chain(key):
    from lwa.measure import measure_pulse

    model, k, omega = key
    meas = measure_pulse(omega, k=k, velocity=1.0)
    p = get_model(model).predict(Cell.dimer(omega, k))
    ef = 100 * (p.fwhm_strain / meas.fwhm_strain - 1)
    ea = 100 * (p.amplitude_constant / meas.amplitude_constant - 1)
    want_f, want_a = REACHED[key]
    assert abs(ef - want_f) < 0.3, (ef, want_f)
    assert abs(ea - want_a) < 0.3, (ea, want_a)
