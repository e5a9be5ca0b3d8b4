"""Numerically exact travelling waves (lwa.exact, model "exact", lwa/exact/cli.py).

Measured values stand beside each bound; every tolerance says why it is what it is.
"""

import argparse
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lwa.cell import Cell
from lwa.exact import monomer_wave, solve_monomer
from lwa.exact.cli import add_arguments, run
from lwa.exact.monomer import _quantities, residual
from lwa.models import get_model, model_names

KS = (1.5, 2.0, 2.5)


@pytest.mark.parametrize("k", KS)
def test_monomer_residual_round_off(k):
    w = monomer_wave(k)
    assert w.residual < 1e-12  # measured 2.7e-13 .. 3.9e-13
    c = w.convergence
    for part in ("resolution", "length"):
        for q in ("fwhm_strain", "fwhm_force", "peak_strain"):
            assert abs(c[part][q]) < 1e-13, (part, q)  # measured <= 3e-15


@pytest.mark.parametrize("k", KS)
def test_monomer_integral_form_by_quadrature(k):
    # independent of the FFT: r(xi) = integral of max(0, 1 - |xi - s|) r(s)^k ds (c = 1),
    # evaluated by adaptive quadrature of the spectral interpolant off the grid
    from scipy.integrate import quad

    w = monomer_wave(k)
    for xi in (0.0, 0.37, 1.21, 2.9):

        def f(s, xi=xi):
            return (1 - abs(xi - s)) * w.profile(np.array([s]))[0] ** k

        val = quad(f, xi - 1, xi, epsabs=1e-14, epsrel=1e-13)[0]
        val += quad(f, xi, xi + 1, epsabs=1e-14, epsrel=1e-13)[0]
        r = w.profile(np.array([xi]))[0]
        assert val == pytest.approx(r, rel=1e-11, abs=1e-14)  # measured rel < 1e-13


def test_monomer_spectral_convergence_in_resolution():
    # fixed domain; the error of the FWHM falls exponentially in n (a straight line in
    # log(error) against n with negative slope) until round-off
    k = 1.5
    L = 30.0
    ref = _quantities(*solve_monomer(k, L, 1024)[:2], k)[1]
    ns = np.array([40, 48, 56, 64, 72])
    err = np.array([abs(_quantities(*solve_monomer(k, L, int(n))[:2], k)[1] - ref) for n in ns])
    slope = np.polyfit(ns, np.log(err), 1)[0]
    assert slope < -0.2  # measured -0.39 per grid point: spectral, not algebraic
    # an algebraic rate n^-p would give d log(err)/dn = -p/n ~ -p/56: p > 11 here
    assert abs(_quantities(*solve_monomer(k, L, 256)[:2], k)[1] - ref) < 1e-13


def test_monomer_convergence_in_length():
    # fixed spacing 1/16 D; the truncation error falls double-exponentially with L:
    # -log10(err) = 2.8, 5.3, 8.6, 12.9 for L = 4, 5, 6, 7 (k = 3/2); the increments grow
    # by ~1.3 per D (the tail exp(-a k^|xi|) at |xi| = L/2 predicts sqrt(k) = 1.22)
    k = 1.5
    ref = _quantities(*solve_monomer(k, 16.0, 256)[:2], k)[1]
    Ls = [4.0, 5.0, 6.0, 7.0]
    err = [abs(_quantities(*solve_monomer(k, L, int(16 * L))[:2], k)[1] - ref) for L in Ls]
    lg = -np.log10(err)
    inc = np.diff(lg)
    assert err[0] > 1e-4 and err[-1] < 1e-12  # measured 1.6e-3 .. 1.2e-13
    assert np.all(inc[1:] / inc[:-1] > 1.1)  # measured 1.32, 1.30: faster than exponential


@settings(max_examples=12, deadline=None)
@given(
    k=st.floats(1.2, 4.0),
    c=st.floats(0.05, 20.0),
)
def test_scaling_law(k, c):
    # r_c(xi) = c^(2/(k-1)) r_1(xi) solves c^2 r'' = Delta F(r) (residual at round-off)
    x, r, _ = solve_monomer(k)
    rc = r * c ** (2.0 / (k - 1.0))
    assert residual(x, rc, k, c) < 1e-11  # measured ~3e-13
    assert residual(x, rc, k, 1.1 * c) > 1e-3  # a wrong speed does not solve it


@pytest.mark.parametrize("k", KS)
def test_simulation_agrees_with_exact_monomer(k):
    # the settled pulse of lwa.measure.measure_pulse (omega = 1) against the exact wave:
    # this checks the measurement. Measured relative differences:
    #   k=1.5: fwhm_strain 8.6e-5, fwhm_force 1.4e-4, amplitude_constant 4e-7
    #   k=2.0: 7.2e-5, 1.5e-4, 3e-7;  k=2.5: 5.4e-5, 1.7e-4, 2e-7
    # (the FWHMs carry the linear interpolation of the half-maximum crossings between
    # time steps, ~20 per bead passage; the amplitude constant the parabolic peak)
    from lwa.measure import measure_pulse

    m = measure_pulse(1.0, k=k)
    w = monomer_wave(k)
    assert abs(m.fwhm_strain / w.fwhm_strain - 1) < 1e-3
    assert abs(m.fwhm_force / w.fwhm_force - 1) < 1e-3
    assert abs(m.amplitude_constant / w.amplitude_constant - 1) < 1e-3
    assert abs(m.amplitude_constant / w.amplitude_constant - 1) < 1e-5  # 4e-7 measured


@pytest.mark.parametrize("k", KS)
def test_model_exact_monomer(k):
    assert "exact" in model_names()
    p = get_model("exact").predict(Cell.monomer(k))
    w = monomer_wave(k)
    assert p.exists and p.reason == ""
    assert p.fwhm_strain == w.fwhm_strain and p.amplitude_constant == w.amplitude_constant
    assert p.extra["residual"] < 1e-12 and p.extra["tail_amplitude"] == 0.0
    d = p.to_dict()
    assert d["beta"] is None and d["model"] == "exact"
    # the profile at V_s: peak B = amplitude_constant * V_s^(2/(k-1))
    Vs = 0.7
    prof = get_model("exact").profile(np.array([0.0, 0.5]), Cell.monomer(k), Vs=Vs)
    assert prof[0] == pytest.approx(w.amplitude_constant * Vs ** (2 / (k - 1)), rel=1e-12)
    assert prof[1] < prof[0]


def test_model_exact_differs_from_closure():
    # the LWA arch (m1) is a different wave: the exact FWHM is 4.6 % narrower at k = 3/2
    c = Cell.monomer(1.5)
    e, m1 = get_model("exact").predict(c), get_model("m1").predict(c)
    assert (m1.fwhm_strain - e.fwhm_strain) / e.fwhm_strain == pytest.approx(0.0479, abs=1e-3)


def _args(argv):
    p = argparse.ArgumentParser()
    add_arguments(p)
    return p.parse_args(argv)


def test_cli_json_monomer(capsys, tmp_path):
    csv = tmp_path / "p.csv"
    assert run(_args(["--k", "3/2", "--format", "json", "-o", str(csv)])) == 0
    out = json.loads(capsys.readouterr().out)
    for key in (
        "k",
        "omega",
        "exists",
        "fwhm_strain",
        "fwhm_force",
        "amplitude_constant",
        "residual",
        "tail_amplitude",
        "conventions",
    ):
        assert key in out
    assert out["k"] == 1.5 and out["omega"] == 1.0 and out["exists"] is True
    assert out["tail_amplitude"] == 0.0 and out["residual"] < 1e-12
    assert out["fwhm_strain"] == pytest.approx(1.7257126690, rel=1e-9)
    rows = csv.read_text().splitlines()
    assert rows[0] == "xi,strain" and len(rows) == 1 + out["n"]


def test_cli_text_and_plot(capsys, tmp_path):
    png = tmp_path / "p.png"
    assert run(_args(["--k", "2", "--plot", str(png)])) == 0
    text = capsys.readouterr().out
    assert "fwhm_strain" in text and "D" in text
    assert png.stat().st_size > 1000


@pytest.mark.parametrize(
    "argv, name",
    [
        (["--k", "1"], "k="),
        (["--k", "abc"], "k="),
        (["--omega", "-1"], "omega="),
        (["--omega", "nan"], "omega="),
        (["--antiresonances", "0"], "antiresonances="),
        (["-o", "/nonexistent-dir/x.csv"], "output="),
    ],
)
def test_cli_bad_input(argv, name):
    with pytest.raises(ValueError) as exc:
        run(_args(argv))
    msg = str(exc.value)
    assert name in msg and "\n" not in msg


@pytest.mark.slow
def test_dimer_model_no_wave_away_from_antiresonance():
    p = get_model("exact").predict(Cell.dimer(0.25))
    assert not p.exists and "anti-resonance" in p.reason
    # measured: residual 1.7e-2, tail 5.8e-2 at eps = 0.25
    assert p.extra["residual"] > 1e-3 and p.extra["tail_amplitude"] > 1e-2
    assert math.isnan(p.fwhm_strain)


@pytest.mark.slow
def test_dimer_exact_wave_at_eps1_converged_and_matches_simulation():
    # eps_1 = 0.3428458 (the Fourier minimum): the least-squares profile is exact
    # (residual 4.8e-10, limited by the 7 digits of eps) and resolved: the quantities
    # agree to 1e-9 on 256, 384 points (measured 1e-10)
    from lwa.exact import dimer_wave
    from lwa.measure import measure_pulse

    w = dimer_wave(1.5, 0.3428458)
    w2 = dimer_wave(1.5, 0.3428458, length=40.0, n=384)
    assert w.residual < 1e-8 and w2.residual < 1e-8
    for q in ("peak_strain", "fwhm_strain", "amplitude_constant"):
        assert getattr(w2, q) == pytest.approx(getattr(w, q), rel=1e-8)
    # the relabelled chain (1, 1/eps) is the same wave
    p = get_model("exact").predict(Cell.dimer(1 / 0.3428458))
    assert p.exists and p.amplitude_constant == pytest.approx(w.amplitude_constant, rel=1e-12)
    # simulation at eps_1 (measured: amplitude constant 4e-6, FWHM 4e-4 relative; the
    # dimer's time histories are less smooth than the monomer's, so the linear
    # half-maximum interpolation errs more; the bound is the measurement's 1e-3)
    m = measure_pulse(0.3428458, k=1.5)
    assert abs(m.amplitude_constant / w.amplitude_constant - 1) < 1e-4
    assert abs(m.fwhm_strain / w.fwhm_strain - 1) < 1e-3
    assert abs(m.decay_per_100) < 1e-5


@pytest.mark.slow
def test_dimer_least_squares_near_published_antiresonances():
    # the residual of the best localized profile: 5e-10 at eps_1 = 0.3428458, 1.6e-6 at
    # the published 4 digits 0.3428, and 1.7e-3 / 3.9e-4 at 0.33 / 0.36 (default grids;
    # away from eps_n the value depends on the grid: 1.9e-3 / 6.1e-4 on 32 D). The
    # bounds separate "exact", "4 digits off" and "not a solitary wave" by >= 10x.
    from lwa.exact import dimer_wave

    assert dimer_wave(1.5, 0.3428458).residual < 1e-8
    assert 1e-7 < dimer_wave(1.5, 0.3428).residual < 2e-5
    for eps in (0.33, 0.36):
        assert dimer_wave(1.5, eps).residual > 1e-4


@pytest.mark.slow
def test_antiresonances_k32_published_and_simulated():
    # Jayaprakash et al., PRE 83, 036606 (2011): 0.3428, 0.1548, 0.0901 (Hertz).
    # Fourier minima (measured): 0.3428458, 0.1547515, 0.0901278 (residuals 1.8e-10,
    # 7.9e-10, 1.1e-9); simulated decay minima 0.342848, 0.154771, 0.090008.
    from lwa.exact import antiresonances

    found = antiresonances(1.5, 3)
    eps = [a.epsilon for a in found]
    assert eps == sorted(eps, reverse=True)
    for a, pub in zip(found, (0.3428, 0.1548, 0.0901)):
        assert round(a.epsilon, 4) == pub, (a.epsilon, pub)  # the printed digits
        assert a.residual < 1e-8  # an exact localized wave
        assert a.decay_per_100 < 1e-5  # the simulated pulse does not decay there
        # the two methods: measured |difference| 2e-6, 2e-5, 1.2e-4 (the simulated
        # minimum drifts from the exact one as eps falls; cause not established)
        assert abs(a.epsilon_simulation - a.epsilon) < 2.5e-4


def test_model_exact_curve_solves_nothing_new():
    # a dense plot grid: the monomer point is evaluated, dimer ratios are NaN
    m = get_model("exact")
    g = np.array([0.123456, 0.5, 1.0])
    c = m.curve("fwhm_strain", g, 1.5)
    assert np.isnan(c[:2]).all() and c[2] == monomer_wave(1.5).fwhm_strain


@pytest.mark.slow
def test_model_exact_at_eps2():
    # eps_2 = 0.1547515 (Fourier minimum): the cold start on 40 D / 256 points falls
    # into a wrong basin (residual 1.2e-2); the best of the two grids is exact
    p = get_model("exact").predict(Cell.dimer(0.1547515))
    assert p.exists and p.extra["residual"] < 1e-8


def test_existence_threshold_has_a_stated_scale():
    """The residual grows linearly with the relative distance from an anti-resonance, and
    DIMER_TOLERANCE accepts ratios within 2e-5 relative of one: every 6-significant-digit
    rounding of eps_1, eps_2, eps_3 (k = 3/2) and 0.154754 (1.6e-5 from eps_2) are waves;
    the published four digits 0.1548 (3.1e-4 from eps_2) and a ratio between
    anti-resonances are not."""
    from lwa.exact.dimer import dimer_wave
    from lwa.models.exact import DIMER_TOLERANCE

    assert DIMER_TOLERANCE == 1e-6
    eps2 = 0.1547515
    r = [dimer_wave(1.5, eps2 * (1 + d)).residual for d in (1e-5, 1e-4)]
    assert 5 < r[1] / r[0] < 20  # linear (measured 15.3: 2.2e-7, 3.4e-6)
    assert r[1] / 1e-4 < 0.05  # R_2 = residual per relative distance (measured 0.034)
    model = get_model("exact")
    for eps in (0.342846, 0.154752, 0.0901278, 0.154754):
        p = model.predict(Cell.dimer(eps, 1.5))
        assert p.exists, (eps, p.extra["residual"])
        assert p.extra["residual"] < DIMER_TOLERANCE
    for eps in (0.1548, 0.25):
        p = model.predict(Cell.dimer(eps, 1.5))
        assert not p.exists and p.extra["residual"] > 5 * DIMER_TOLERANCE, eps
        assert "2e-5 relative" in p.reason


@pytest.mark.slow
def test_cli_antiresonances_json(capsys):
    assert run(_args(["--k", "3/2", "--antiresonances", "2", "--format", "json"])) == 0
    out = json.loads(capsys.readouterr().out)
    eps = [a["epsilon"] for a in out["antiresonances"]]
    assert len(eps) == 2 and eps[0] > eps[1] and all(0 < e < 1 for e in eps)
    for a in out["antiresonances"]:
        assert a["measure"] == "residual" and a["residual"] < 1e-8
    assert "antiresonances" in out["conventions"]


def test_cli_text_prints_no_numbers_for_a_missing_wave(capsys):
    """Away from an anti-resonance the text names the residual and prints no NaN widths."""
    from lwa.cli import main

    assert main(["exact", "--k", "3/2", "--omega", "0.5"]) == 0
    out = capsys.readouterr().out
    import re

    assert "exists = False" in out and re.search(r"^  fwhm_strain", out, re.M) is None
    assert re.search(r"\bnan\b", out) is None
    # the radiating pulse instead (tests/exact/test_radiation.py): its core's width, its tail
    assert "core_fwhm_strain" in out and "tail_amplitude_radiated" in out
    assert "residual             0.0456" in out  # measured: 0.0456 (tail 0.0735 of the peak)


# -- the fast dimer solver against the previous one (tests/support/old_dimer.py) -------------------
# The same Levenberg-Marquardt iteration; J^T J is now assembled from fixed grid products
# and the damped step solved by Cholesky, so the two differ by round-off in every step;
# and the current solver stops where the sum of squares stagnates (lwa.exact.dimer.
# _stalled), the old one at its 80-step cap or when one step gains < 1e-12 of it.
# * Against the old path cut at the same iteration (the old solver with the new one's
#   iteration count as cap), round-off only: exact waves (residual < 1e-8) <= 4e-14
#   relative on peak, FWHMs, amplitude constant, 1.7e-7 on the residual (a number at the
#   1e-10 level); no localized wave <= 9.3e-9 on the residual, 3e-9 on the tail
#   amplitude, 9e-10 on peak, FWHMs, amplitude constant and profile.
# * Against the old solver at its cap: exact waves the same (the stop is at the
#   round-off floor); no localized wave: the residual moved by <= 4.5e-4 relative, the tail
#   amplitude 6.6e-4, peak, FWHMs, amplitude constant and profile 3.3e-4.
# (Measured for k = 3/2 and 2, 14 ratios, both grids.) The bounds are 10x those.
_NEW_OLD_FIELDS = ("peak_strain", "fwhm_strain", "fwhm_force", "amplitude_constant")


def _new_and_old(k, eps, length, n):
    """The current solve, the old one at the 80-step cap and the old one cut where the
    current one stopped."""
    from lwa.exact._threads import single_thread
    from lwa.exact.dimer import _dimer_wave_inner
    from tests.support import old_dimer as _old_dimer

    with single_thread():
        b = _dimer_wave_inner(k, eps, length, n, 80)
        a80 = _old_dimer._dimer_wave_inner(k, eps, length, n, 80)
        cut = _old_dimer._dimer_wave_inner(k, eps, length, n, b.iterations)
    return a80, cut, b


def _rel(a, b, f):
    return abs(getattr(b, f) / getattr(a, f) - 1)


def _profile_rel(a, b):
    np.testing.assert_array_equal(a.xi, b.xi)
    return float(np.max(np.abs(b.strain - a.strain)) / np.max(a.strain))


def _check_new_old(a80, cut, b, where):
    assert (a80.residual < 1e-8) == (b.residual < 1e-8), where  # the verdict
    if a80.residual >= 1e-8:  # the stagnation stop: never later than the old solver's
        assert b.iterations <= a80.iterations, where
    # (an exact wave stops at the round-off floor, at an iteration that depends on the
    # platform's round-off: 19 and 21 for the two solvers on one CPU, 21 and 19 on
    # another; what must agree there is the wave, checked below)
    for a in (cut, a80):
        if a80.residual < 1e-8:  # an exact wave: the same minimum
            assert abs(b.residual - a.residual) < 1e-11, where  # measured <= 1e-16
            # the two solves stop at the round-off floor, which certifies the wave to
            # its residual (~5e-10): measured <= 4e-14 on one CPU, 1.25e-12 on another
            for f in _NEW_OLD_FIELDS:
                assert _rel(a, b, f) < b.residual, (where, f)
            assert _profile_rel(a, b) < b.residual, where
    if a80.residual >= 1e-8:
        # the old path cut at the same iteration: round-off
        assert _rel(cut, b, "residual") < 1e-7, where
        assert _rel(cut, b, "tail_amplitude") < 3e-8, where
        for f in _NEW_OLD_FIELDS:
            assert _rel(cut, b, f) < 1e-8, (where, f)
        assert _profile_rel(cut, b) < 1e-8, where
        # the old solver at its cap: what the stagnation stop moved
        assert _rel(a80, b, "residual") < 5e-3, where
        assert _rel(a80, b, "tail_amplitude") < 7e-3, where
        for f in _NEW_OLD_FIELDS:
            assert _rel(a80, b, f) < 4e-3, (where, f)
        assert _profile_rel(a80, b) < 4e-3, where


@pytest.mark.parametrize(
    "k, eps, grid",
    [(1.5, 0.3428458, (40.0, 256)), (1.5, 0.1547515, (32.0, 256)), (2.0, 0.5, (40.0, 256))],
)
def test_dimer_fast_solver_matches_old_quick(k, eps, grid):
    _check_new_old(*_new_and_old(k, eps, *grid), (k, eps, grid))


@pytest.mark.slow
@pytest.mark.parametrize("k", [1.5, 2.0])
def test_dimer_fast_solver_matches_old_sweep(k):
    # the ratios of `lwa compare --omega 0.05:1:20` (but the monomer), both grids; the
    # speed as the lattice speed of the rescaled profile is 1 by construction, so the
    # speed enters through the amplitude constant B / V_s^(2/(k-1))
    for eps in np.linspace(0.05, 0.95, 7):
        for grid in ((40.0, 256), (32.0, 256)):
            _check_new_old(*_new_and_old(k, float(eps), *grid), (k, eps, grid))


def test_dimer_stall_criterion():
    # f[-1 - m] - f[-1] <= tol * f[-1] with m = STALL_ITERATIONS, tol = STALL_TOLERANCE
    from lwa.exact.dimer import STALL_ITERATIONS as m
    from lwa.exact.dimer import STALL_TOLERANCE as tol
    from lwa.exact.dimer import _stalled

    assert not _stalled([1.0] * m)  # fewer than m iterations: never
    assert _stalled([1.0] * (m + 1))  # no progress at all over m iterations
    f = 2.0
    assert _stalled([f * (1 + 0.99 * tol)] + [f] * m)  # gained just under tol
    assert not _stalled([f * (1 + 1.01 * tol)] + [f] * m)  # just over
    # only the last m steps count: a large early gain does not prevent the stop
    assert _stalled([10.0, f * (1 + 0.5 * tol)] + [f] * m)
    # a long slow descent at 1.01 tol per m steps never stalls
    g = [1.0]
    for _ in range(4 * m):
        g.append(g[-1] / (1 + 1.01 * tol) ** (1 / m))
        assert not _stalled(g)


def test_dimer_solver_stops_at_the_first_stall():
    # k = 2, eps = 0.5 (no localized wave): the solve stops at the first iteration where
    # the sum of squares stagnates, before the old solver's stop; with the stall stop
    # off (tolerance -1: never met) it runs the old solver's iterations
    from lwa.exact import dimer as dm
    from lwa.exact._threads import single_thread
    from tests.support import old_dimer as _old_dimer

    with single_thread():
        trace = []
        w = dm._dimer_wave_inner(2.0, 0.5, 40.0, 256, 80, trace=trace)
        assert len(trace) == w.iterations + 1 and w.residual > 1e-3
        assert dm._stalled(trace)
        assert not any(dm._stalled(trace[:i]) for i in range(len(trace)))
        assert all(b < a for a, b in zip(trace, trace[1:]))  # accepted steps only
        old = _old_dimer._dimer_wave_inner(2.0, 0.5, 40.0, 256, 80)
        assert w.iterations < old.iterations
        try:
            dm.STALL_TOLERANCE, saved = -1.0, dm.STALL_TOLERANCE
            off = dm._dimer_wave_inner(2.0, 0.5, 40.0, 256, 80)
        finally:
            dm.STALL_TOLERANCE = saved
    assert off.iterations == old.iterations
    assert abs(off.residual / old.residual - 1) < 5e-5  # round-off of the two paths


def test_dimer_normal_equations_equal_dense_product():
    # the compiled J^T J (its lower triangle, mirrored) equals the dense product of the
    # full Jacobian (the old path)
    from lwa.exact._kernels import assemble_normal, mirror_lower
    from lwa.exact.dimer import _normal_operators

    n, k, eps, L = 64, 1.5, 0.4, 20.0
    x, D2, A, D2T, AT, Ps, Q, QT, Rs = _normal_operators(eps, L, n)
    rng = np.random.default_rng(1)
    s = np.exp(-(x**2)) + 0.01 * rng.standard_normal(n)
    s0 = np.exp(-(x**2) / 2)
    u = s0 / np.sqrt(s0 @ s0)
    edge = (np.abs(x) > 0.5 * L - 3.0).astype(float)
    c2 = 1.3
    dG = k * np.maximum(s, 0.0) ** (k - 1)
    J = np.zeros((2 * n + 1, n + 1))
    J[:n, :n] = c2 * D2 - A * dG[None, :]
    J[:n, n] = D2 @ s
    J[n + np.arange(n), np.arange(n)] = edge
    J[2 * n, :n] = u
    ref = J.T @ J
    b = D2 @ s
    Mb = c2 * (D2T @ b) - dG * (AT @ b)
    H = np.full((n + 1, n + 1), np.nan)
    assemble_normal(Ps, Q, QT, Rs, u, edge, dG, c2, Mb, float(b @ b), H)
    low = np.tril_indices(n + 1)
    assert np.isnan(H[np.triu_indices(n + 1, 1)]).all()  # the upper triangle is not written
    assert np.max(np.abs(H[low] - ref[low])) < 1e-12 * np.max(np.abs(ref))  # round-off
    mirror_lower(H)
    assert np.array_equal(H, H.T)


def test_dimer_damped_solve_cholesky_and_lu_fallback():
    # (H + lam diag(H)) d = -g from the lower triangle of H: by Cholesky for a positive
    # definite H, by LU where the damped matrix is indefinite (Cholesky fails)
    from lwa.exact.dimer import _damped_solve

    rng = np.random.default_rng(2)
    m = 9
    B = rng.standard_normal((m, m))
    g = rng.standard_normal(m)
    for H in (B @ B.T + m * np.eye(m), B + B.T):  # positive definite; indefinite
        lam = 1e-3
        ref = np.linalg.solve(H + lam * np.diag(np.diag(H)), -g)
        lower = np.tril(H) + np.triu(np.full((m, m), np.nan), 1)  # only the lower is read
        d = _damped_solve(lower, lam, g, np.empty((m, m)))
        assert np.max(np.abs(d - ref)) < 1e-10 * np.max(np.abs(ref))


# -- the disk cache of solved dimer waves -----------------------------------------------------
def test_dimer_disk_cache_round_trip(tmp_path, monkeypatch):
    from lwa.exact import dimer as dm

    monkeypatch.setenv("LWA_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("LWA_NO_CACHE", raising=False)
    dm._dimer_wave.cache_clear()
    a = dm._dimer_wave(1.5, 0.5, 40.0, 128, 5)
    files = list(tmp_path.glob("*.json"))
    assert len(files) == 1 and files[0].stem == dm.cache_key(1.5, 0.5, 40.0, 128, 5)
    dm._dimer_wave.cache_clear()
    b = dm._dimer_wave(1.5, 0.5, 40.0, 128, 5)  # read back: the same numbers, bit for bit
    assert a.to_dict() == b.to_dict()
    np.testing.assert_array_equal(a.strain, b.strain)
    np.testing.assert_array_equal(a.xi, b.xi)
    assert not b.strain.flags.writeable
    # a corrupt or foreign entry is ignored and solved again
    files[0].write_text('{"k": 2.0')
    dm._dimer_wave.cache_clear()
    c = dm._dimer_wave(1.5, 0.5, 40.0, 128, 5)
    assert c.to_dict() == a.to_dict()
    dm._dimer_wave.cache_clear()


def test_dimer_disk_cache_off_and_keys(tmp_path, monkeypatch):
    from lwa.exact import dimer as dm

    monkeypatch.setenv("LWA_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("LWA_NO_CACHE", "1")
    dm._dimer_wave.cache_clear()
    dm._dimer_wave(1.5, 0.5, 40.0, 128, 3)
    assert not any(tmp_path.iterdir())
    dm._dimer_wave.cache_clear()
    key = dm.cache_key(1.5, 0.5, 40.0, 128, 3)
    others = {
        dm.cache_key(2.0, 0.5, 40.0, 128, 3),
        dm.cache_key(1.5, 0.5 + 1e-16, 40.0, 128, 3),
        dm.cache_key(1.5, 0.5, 32.0, 128, 3),
        dm.cache_key(1.5, 0.5, 40.0, 256, 3),
        dm.cache_key(1.5, 0.5, 40.0, 128, 80),
    }
    assert key not in others and len(others) == 5
    monkeypatch.setattr(dm, "SOLVER_VERSION", "other")
    assert dm.cache_key(1.5, 0.5, 40.0, 128, 3) != key


def test_single_thread_covers_scipy_blas_loaded_late():
    # a fresh process whose first SciPy linear algebra is inside the block: every BLAS
    # (NumPy's and SciPy's own) runs one thread there (SciPy's ran with all of them
    # before: the first dimer solve of a worker took 9 s instead of 0.2 s)
    import os
    import subprocess
    import sys

    code = (
        "from threadpoolctl import threadpool_info\n"
        "from lwa.exact._threads import single_thread\n"
        "with single_thread():\n"
        "    import scipy.linalg\n"
        "    print(max(i['num_threads'] for i in threadpool_info() if i['user_api'] == 'blas'))\n"
    )
    env = dict(os.environ, OPENBLAS_NUM_THREADS="", OMP_NUM_THREADS="")
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "1"
