"""Theory versus simulation (lwa.compare, lwa compare, lwa.plots.compare).

The bounds below were measured with the stated chain (200 beads, window contacts 40..160,
kick velocities 0.5 and 1); the measured value stands beside each bound.
"""

import csv
import io
import json
import math

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from lwa import theory  # noqa: E402
from lwa.compare import (  # noqa: E402
    compare_point,
    markdown_table,
    sweep,
    symmetry_table,
    theory_predictions,
    write_csv,
)
from lwa.measure import measure_pulse  # noqa: E402
from lwa.models import parse_models  # noqa: E402

BEADS = 200
CLOSURES = ("m1", "m2", "sum")  # the paper's closures, registered as models


@pytest.fixture(scope="module")
def small_sweep():
    # three mass ratios including the monomer, two kick velocities, 2 worker processes
    return sweep(
        [0.1, 0.27, 1.0], 1.5, velocities=(0.5, 1.0), beads=BEADS, workers=2, progress=False
    )


def _cmp(sw, omega):
    return next(c for c in sw.comparisons if math.isclose(c.omega, omega))


def test_small_sweep_settles_and_exponent(small_sweep):
    for c in small_sweep.comparisons:
        # 0.27 lies between the first two anti-resonances: the pulse keeps its shape but
        # radiates 7.3 % of its amplitude per 100 beads (measured), more than a settled
        # pulse may lose
        assert c.settled == (c.omega != 0.27), c.omega
        assert c.unsettled == (() if c.settled else ("decay",)), c.omega
        assert (c.measured()["decay_per_100"] <= 0.05) == c.settled
        # the discrete chain is exactly scale invariant: B ~ V_s^(2/(k-1)) = V_s^4
        assert abs(c.exponent - 4.0) < 1e-6  # measured 4.0000000 (|dev| < 1e-8)
        assert all(r.energy_drift < 1e-5 for r in c.runs)  # measured <= 3.4e-7


def test_small_sweep_against_theory(small_sweep):
    sw = small_sweep
    c = _cmp(sw, 0.27)
    # FWHM of the strain (D): measured 3.084
    assert c.fwhm_strain == pytest.approx(3.084, rel=0.01)
    e = {
        (lab, cl): c.error("fwhm_strain", lab, cl) for lab in ("heavy", "light") for cl in CLOSURES
    }
    assert -0.12 < e[("heavy", "m1")] < -0.08  # measured -0.101
    assert -0.26 < e[("heavy", "sum")] < -0.21  # measured -0.236
    assert 0.00 < e[("light", "sum")] < 0.05  # measured +0.029
    assert 0.10 < e[("light", "m2")] < 0.16  # measured +0.132
    assert math.isnan(e[("heavy", "m2")])  # closure m2 has no arch at omega = 0.27
    # amplitude constant B / V_s^4: measured 3.238
    assert c.amplitude_constant == pytest.approx(3.238, rel=0.01)
    ea = c.error("amplitude_constant", "heavy", "m1")
    assert -0.04 < ea < -0.01  # measured -0.025
    # small contrast: closure m1 (m1 = heavy) within 2 % of the FWHM at omega = 0.1
    assert abs(_cmp(sw, 0.1).error("fwhm_strain", "heavy", "m1")) < 0.02  # measured +0.004
    assert abs(_cmp(sw, 0.1).error("amplitude_constant", "heavy", "m1")) < 0.03  # +0.014


def test_monomer_against_continuum_limit(small_sweep):
    c = _cmp(small_sweep, 1.0)
    k = 1.5
    beta_n = math.sqrt(6) * (k - 1) / math.sqrt(k * (k + 1))  # Nesterenko, D = 1
    assert beta_n == pytest.approx(math.sqrt(10) / 5, rel=1e-14)
    for cl in CLOSURES:  # every closure and labelling reduces to Nesterenko's
        for lab in ("heavy", "light"):
            tp = c.theory[(lab, cl)]
            assert tp.beta == pytest.approx(beta_n, rel=1e-12)
            assert tp.width == pytest.approx(5 * math.pi / math.sqrt(10), rel=1e-12)
    fw_theory = 2 * math.acos(2**-0.25) / beta_n  # FWHM of cos^4: 1.8084 D
    assert c.fwhm_strain == pytest.approx(1.7259, rel=2e-3)  # measured 1.7259 D
    assert 0.04 < (fw_theory - c.fwhm_strain) / c.fwhm_strain < 0.055  # measured +0.0478
    assert 0.04 < c.error("amplitude_constant", "heavy", "m1") < 0.06  # measured +0.0505
    assert -0.025 < (beta_n - c.beta_fit) / c.beta_fit < -0.015  # measured -0.0192
    r = c.runs[0]
    assert r.alternation == pytest.approx(0.0, abs=1e-6)  # one kind of contact
    assert r.fit.rms < 0.02  # measured 0.0118: the monomer pulse is close to cos^4
    assert abs(r.decay_per_100) < 1e-4  # measured 5e-8


def test_symmetry_omega_inverse():
    # the chain (1, w) is the chain (1, 1/w) relabelled (time scaled by sqrt(w)): the
    # measured widths and B / V_s^4 agree, the theory's labellings differ
    sw = sweep([0.27, 1 / 0.27], 1.5, velocities=(1.0,), beads=BEADS, workers=1, progress=False)
    (row,) = symmetry_table(sw)
    assert abs(row["fwhm_strain"]) < 1e-3  # measured 7e-6
    assert abs(row["fwhm_force"]) < 1e-3  # measured 1.2e-5
    assert abs(row["amplitude_constant"]) < 3e-3  # measured 6.9e-4
    a, b = sw.comparisons
    assert a.theory[("heavy", "m1")].omega == pytest.approx(0.27)
    assert b.theory[("heavy", "m1")].omega == pytest.approx(0.27)
    assert b.theory[("light", "m1")].omega == pytest.approx(1 / 0.27)
    assert a.theory[("heavy", "m1")].width == pytest.approx(b.theory[("heavy", "m1")].width)
    assert a.theory[("heavy", "m1")].width != pytest.approx(
        a.theory[("light", "m1")].width, rel=0.1
    )


def test_event_refinement_does_not_change_measurement():
    a = measure_pulse(0.27, 1.5, 1.0, beads=BEADS, event_refinement=1)
    b = measure_pulse(0.27, 1.5, 1.0, beads=BEADS, event_refinement=16)
    assert b.energy_drift < 1e-8  # measured 1.6e-9
    assert a.energy_drift < 1e-5  # measured 1.5e-7
    assert abs(a.fwhm_strain / b.fwhm_strain - 1) < 1e-6  # measured 1.5e-9
    assert abs(a.amplitude_constant / b.amplitude_constant - 1) < 1e-6  # measured 5e-10


def _numbers(d, pre=""):
    """Every leaf of a measurement's dict, keyed by its path."""
    out = {}
    for key, v in d.items():
        if isinstance(v, dict):
            out.update(_numbers(v, pre + key + "."))
        elif isinstance(v, (list, tuple)):
            for i, x in enumerate(v):
                out[f"{pre}{key}[{i}]"] = x
        else:
            out[pre + key] = v
    return out


@pytest.mark.parametrize(
    "omega, k",
    [(0.05, 1.5), (0.27, 1.5), (0.7, 1.5), (1.0, 1.5), (3.0, 1.5), (0.3, 2.5)],
)
def test_measurement_agrees_with_the_scalar_reference(omega, k):
    """The vectorised measurement against the per-contact / per-snapshot loops it replaced
    (tests/support/old_pulse.py, kept verbatim), on the same deterministic run: every field of
    the measurement and of its profile. The reference predates the stated definitions of
    the decay (a fraction of B per 100 beads, per kind of contact; the reference's is the
    log rate of all contacts together) and of settled (which now bounds the decay): those
    are checked against their definitions from the reference's numbers."""
    from lwa.measure.pulse import SETTLED_DECAY
    from tests.support import old_pulse as _old_pulse

    m = measure_pulse(omega, k, 1.0, beads=BEADS)
    new = _numbers(m.to_dict(profile=True))
    ref = _old_pulse.measure_pulse(omega, k, 1.0, beads=BEADS)
    old = _numbers(ref.to_dict(profile=True))
    assert set(new) == set(old) | {f"unsettled[{i}]" for i in range(len(m.unsettled))}
    # one rate for both kinds where the pulse is steady (to the ~1e-7 floor of the fit)
    assert m.decay_per_100 >= -np.expm1(-ref.decay_per_100) * (1 - 3e-4) - 1e-6
    if ref.settled and abs(m.decay_per_100) < 0.3:
        assert m.decay_per_100 == pytest.approx(-np.expm1(-ref.decay_per_100), rel=1e-3, abs=1e-6)
    assert m.settled == (ref.settled and m.decay_per_100 <= SETTLED_DECAY)
    compared = 0
    for key, a in old.items():
        b = new[key]
        if key in ("wall_time", "decay_per_100", "settled"):
            continue
        if a is None or isinstance(a, (bool, str)) or b is None:
            assert a == b, key
            continue
        # the arch fit converges to the same minimum from a different Jacobian (analytic
        # against finite differences): measured <= 1e-7 relative in B, beta, the rms and
        # 4e-11 absolute in xi0 (~1e-6); everything else is the same algorithm on the same
        # samples (measured <= 1.4e-13 relative)
        if key.startswith("fit.") and key not in ("fit.n", "fit.xi_range[0]", "fit.xi_range[1]"):
            assert b == pytest.approx(a, rel=1e-6, abs=1e-9), key
        else:
            assert b == pytest.approx(a, rel=1e-9, abs=1e-12), key
        compared += 1
    assert compared > 1000  # the profile's bins are compared too


def test_profile_bins_equal_digitize():
    # the arithmetic bin index of the co-moving profile is numpy's digitize on the grid,
    # also on the edges, one ulp either side of them and outside the range
    from lwa.measure.pulse import _BIN, _XI_RANGE, _bins

    edges = np.arange(-_XI_RANGE, _XI_RANGE + _BIN / 2, _BIN)
    rng = np.random.default_rng(7)
    xi = np.concatenate(
        [
            rng.uniform(-13, 13, 20000),
            edges,
            np.nextafter(edges, -np.inf),
            np.nextafter(edges, np.inf),
            [-1e9, 1e9, -_XI_RANGE, _XI_RANGE],
        ]
    )
    centres, which = _bins(xi)
    assert np.array_equal(which, np.clip(np.digitize(xi, edges) - 1, 0, edges.size - 2))
    assert np.allclose(centres, 0.5 * (edges[:-1] + edges[1:]), rtol=0, atol=1e-15)


def test_cubic_root_is_the_nearest_crossing():
    # the snapshot FWHM takes the crossing nearest to the maximum when a spline piece
    # crosses half maximum more than once: the smallest root on the right, the largest
    # on the left (against numpy.roots on random cubics)
    from lwa.measure.pulse import _cubic_root

    rng = np.random.default_rng(3)
    C = rng.normal(size=(4, 400))
    lo, hi = _cubic_root(C, 0.0, 0.0, 1.0), _cubic_root(C, 0.0, 0.0, 1.0, last=True)
    n_roots = 0
    for j in range(C.shape[1]):
        r = np.roots(C[:, j])
        r = np.sort(r[(np.abs(r.imag) < 1e-12) & (r.real >= 0) & (r.real <= 1)].real)
        if r.size == 0:
            continue
        n_roots += r.size
        assert lo[j] == pytest.approx(r[0], abs=1e-9)
        assert hi[j] == pytest.approx(r[-1], abs=1e-9)
    assert n_roots > 120  # measured 151 roots in [0, 1]; 8 columns have two or three


def test_snapshot_fwhm_takes_the_nearest_crossings():
    """The snapshot cross-check against a scalar reference of its definition: per snapshot,
    SciPy's not-a-knot spline of the 25 contacts around the largest overlap, its maximum
    on the two pieces around that sample, and of the spline's half-maximum crossings in
    the bracketing sample intervals the ones nearest to the maximum (all roots from
    ``CubicSpline.solve``). omega = 0.15 (250 beads) has snapshots whose spline crosses
    half maximum three times in one interval (a dip between two samples above it): there
    the scalar search the vectorised code replaced (Brent's method) returned whichever
    crossing it met first, and the mean moved by 0.67 %."""
    from scipy.interpolate import CubicSpline

    from lwa.measure.pulse import _contact_stats_masked, _snapshot_fwhm

    m = measure_pulse(0.15, 1.5, 1.0, keep_result=True)
    res = m.result
    lo, hi = m.window
    c0, c1 = lo - 15, min(hi + 15, m.beads - 1)
    d = np.maximum(res.u[:, c0 : c1 + 1] - res.u[:, c0 + 1 : c1 + 2], 0.0)
    contacts = np.arange(c0, c1 + 1)
    x = contacts + 0.5
    sel = (contacts >= lo) & (contacts <= hi)
    tpk = _contact_stats_masked(res.t, d, sel, 1.5)["tpk"][sel]
    widths, multiple = [], 0
    for s in np.unique(np.searchsorted(res.t, np.linspace(tpk[3], tpk[-4], 80))):
        prof = d[s]
        j = int(np.argmax(prof))
        if j - 12 <= 0 or j + 13 >= prof.size:
            continue
        y = prof[j - 12 : j + 13]
        cs = CubicSpline(np.arange(25.0), y)
        z = np.linspace(11, 13, 200001)
        xm = z[np.argmax(cs(z))]
        half = 0.5 * float(cs(xm))
        below = np.flatnonzero(y < half)
        lo_s, hi_s = below[below <= 12].max(), below[below >= 12].min()
        roots = cs.solve(half, extrapolate=False)
        left = roots[(roots >= lo_s) & (roots <= min(lo_s + 1, xm))]
        right = roots[(roots >= max(hi_s - 1, xm)) & (roots <= hi_s)]
        multiple += (left.size > 1) + (right.size > 1)
        widths.append(right.min() - left.max())
    assert multiple >= 1  # measured: 2 crossing intervals with three roots, 80 snapshots
    got = _snapshot_fwhm(res.t, d, x, tpk)
    # the reference's maximum is on a 1e-5 grid (the half-maximum level to ~1e-10)
    assert got == pytest.approx(float(np.mean(widths)), rel=1e-8)
    assert got == pytest.approx(m.fwhm_strain_snapshot, rel=1e-12)


def test_fit_and_profile_data(small_sweep):
    r = _cmp(small_sweep, 0.27).runs[1]
    p = r.profile
    assert p.xi.shape == p.strain.shape == p.count.shape
    assert np.nanmax(p.strain) == pytest.approx(r.peak_strain, rel=0.15)
    assert r.fit.beta > 0 and r.fit.xi_range[0] < 0 < r.fit.xi_range[1]
    assert 0.3 < r.fit.beta < 0.4  # measured 0.357
    assert r.fit.rms_mean < 0.09  # measured 0.068


def test_plot_data_matches_sweep(small_sweep):
    from lwa.plots.compare import plot_amplitude_constant, plot_errors, plot_fwhm

    sw = small_sweep
    fig = plot_fwhm(sw)
    np.testing.assert_allclose(fig.omega, [0.1, 0.27, 1.0])
    np.testing.assert_allclose(fig.measured, [c.fwhm_strain for c in sw.comparisons])
    g = fig.grid
    np.testing.assert_allclose(
        fig.curves[("heavy", "m1")], theory.fwhm_strain(np.minimum(g, 1 / g), 1.5, 1.0, "m1")
    )
    assert not np.any(np.isnan(fig.curves[("heavy", "m1")]))  # m1 exists for all omega
    np.testing.assert_allclose(
        fig.curves[("light", "sum")], theory.fwhm_strain(np.maximum(g, 1 / g), 1.5, 1.0, "sum")
    )
    assert np.all(np.isnan(fig.curves[("heavy", "m2")][g < 0.65]))  # no arch below 0.6547
    assert len(fig.curves) == 2 * len(sw.models)
    assert fig.settled.tolist() == [c.settled for c in sw.comparisons] == [True, False, True]
    if "exact" in sw.models:  # finite only at the monomer (dimer waves exist at isolated ratios)
        ex = fig.curves[("heavy", "exact")]
        assert np.all(np.isnan(ex[g != 1.0])) and ex[g == 1.0] == pytest.approx(1.7257127, abs=1e-7)
    fa = plot_amplitude_constant(sw)
    np.testing.assert_allclose(fa.measured, [c.amplitude_constant for c in sw.comparisons])
    fe = plot_errors(sw)
    np.testing.assert_allclose(fe.curves[("heavy", "m1")], sw.errors("fwhm_strain", "heavy", "m1"))
    matplotlib.pyplot.close("all")


def test_result_objects_plot_their_data(small_sweep):
    sw = small_sweep
    for q in ("fwhm_strain", "fwhm_force", "amplitude_constant"):
        fig = sw.plot(q)
        np.testing.assert_array_equal(fig.measured, [getattr(c, q) for c in sw.comparisons])
        assert set(fig.curves) == {(lab, m) for lab in sw.labellings for m in sw.models}
    fe = sw.plot_errors("amplitude_constant")
    np.testing.assert_array_equal(
        fe.curves[("heavy", "m1")], sw.errors("amplitude_constant", "heavy", "m1")
    )
    run = sw.comparisons[0].runs[0]
    fp = run.plot(models=["m1"])
    np.testing.assert_array_equal(fp.measured, run.profile.strain)
    assert ("heavy", "m1") in fp.curves
    matplotlib.pyplot.close("all")


def test_tables(small_sweep, tmp_path):
    text = write_csv(small_sweep, tmp_path / "t.csv")
    lines = text.strip().splitlines()
    assert len(lines) == 4
    head = lines[0].split(",")
    assert "heavy_m1_err_fwhm_strain" in head and "light_sum_amplitude_constant" in head
    row = next(csv.DictReader(io.StringIO(text)))  # reasons contain commas: quoted
    assert set(row) == set(head) and len(row) == len(head)
    assert row["heavy_m2_exists"] == "False" and row["heavy_m2_fwhm_strain"] == ""
    assert "G + H + I" in row["heavy_m2_reason"]
    md = markdown_table(small_sweep)
    assert "no solution" in md and "| 0.27 |" in md
    d = json.loads(json.dumps(small_sweep.to_dict()))
    assert d["k"] == 1.5 and len(d["rows"]) == 3


def test_theory_predictions_labellings_and_missing():
    p = theory_predictions(2.0, 1.5)
    assert p[("heavy", "m1")].omega == 0.5 and p[("light", "m1")].omega == 2.0
    assert p[("heavy", "m1")].width == pytest.approx(6.3985, abs=1e-4)
    assert p[("light", "m1")].width == pytest.approx(4.1006, abs=1e-4)
    q = theory_predictions(8.0, 3.0, ["m1"])[("light", "m1")]  # k = 3, omega = 8: none
    assert not q.exists and math.isnan(q.width) and q.reason
    assert not theory_predictions(0.1, 1.5)[("heavy", "m2")].exists


def test_any_k_and_executor():
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=1) as ex:
        sw = sweep(
            [1.0], 2.5, velocities=(1.0,), beads=160, executor=ex, progress=False, models="m1"
        )
    c = sw.comparisons[0]
    assert c.settled and sw.settings["workers"] == "ThreadPoolExecutor"
    tp = c.theory[("heavy", "m1")]
    beta_n = math.sqrt(6) * 1.5 / math.sqrt(2.5 * 3.5)
    assert tp.beta == pytest.approx(beta_n, rel=1e-12)
    assert 0.10 < c.error("fwhm_strain", "heavy", "m1") < 0.15  # measured +0.126


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"omega": -1.0}, "omega"),
        ({"omega": 0.0}, "omega"),
        ({"k": 1.0}, "k=1.0"),
        ({"k": "x"}, "k='x'"),
        ({"beads": 50}, "beads=50"),
        ({"velocity": 0.0}, "velocity"),
        ({"window": (10, 20)}, "window"),
    ],
)
def test_measure_pulse_bad_input(kwargs, match):
    args = {"omega": 0.5, "k": 1.5, "velocity": 1.0, "beads": 160} | kwargs
    with pytest.raises(ValueError, match=match):
        measure_pulse(args.pop("omega"), args.pop("k"), args.pop("velocity"), **args)


def test_bad_closure_and_velocities():
    with pytest.raises(ValueError, match="model='m3'.*m1, m2, sum"):
        parse_models("m3")
    with pytest.raises(ValueError, match="velocities"):
        compare_point(0.5, velocities=(-1.0,))
    with pytest.raises(ValueError, match="workers"):
        sweep([0.5], workers=0)


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--k", "1"], "--k='1'"),
        (["--omega", "0:1:3"], "--omega"),
        (["--omega", "a,b"], "--omega"),
        (["--closure", "m3"], "--model='m3'"),
        (["--model", "m1", "nosuch"], "--model='nosuch'"),
        (["--beads", "10"], "--beads=10"),
        (["--workers", "0"], "--workers=0"),
        (["--velocities", "1,-2"], "--velocities"),
    ],
)
def test_cli_bad_input(argv, match, capsys, tmp_path):
    from lwa.cli import main

    assert main(["compare", "-o", str(tmp_path), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("lwa compare: error:") and match in err


def test_cli_end_to_end(tmp_path, capsys):
    from lwa.cli import main

    out = tmp_path / "cmp"
    rc = main(
        [
            "compare",
            "--k",
            "2",
            "--omega",
            "0.5,1",
            "--velocities",
            "1",
            "--beads",
            "160",
            "--workers",
            "1",
            "-o",
            str(out),
            "--format",
            "json",
        ]
    )
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert d["k"] == 2.0 and len(d["rows"]) == 2
    for name in (
        "table.csv",
        "table.md",
        "sweep.json",
        "fwhm.png",
        "amplitude_constant.png",
        "errors.png",
        "profile.png",
    ):
        assert (out / name).stat().st_size > 0


def test_n1_n2_cells_reduce_to_the_monomer_and_label_by_weight():
    """A 2:1 cell at omega = 1 is the uniform chain: the measurement (three kinds of
    contacts instead of two) and every model agree with the 1:1 chain at omega = 1."""
    one = compare_point(1.0, 1.5, velocities=(1.0,), beads=160, models="m1")
    two = compare_point(1.0, 1.5, velocities=(1.0,), beads=160, models="m1", cell="2:1")
    assert two.runs[0].cell == (2, 1) and len(two.runs[0].fwhm_strain_kinds) == 3
    assert two.fwhm_strain == pytest.approx(one.fwhm_strain, rel=2e-4)  # kinds regrouped
    assert two.amplitude_constant == pytest.approx(one.amplitude_constant, rel=1e-9)
    assert two.theory[("heavy", "m1")].fwhm_strain == pytest.approx(
        one.theory[("heavy", "m1")].fwhm_strain, rel=1e-12
    )
    from lwa.compare import labelled_cell

    assert labelled_cell(0.5, 1.5, "heavy", "2:1").masses == (1.0, 1.0, 0.5)
    assert labelled_cell(0.5, 1.5, "light", "2:1").masses == (0.5, 1.0, 1.0)
    with pytest.raises(ValueError, match="cell='2:1:1'"):
        measure_pulse(0.5, 1.5, cell="2:1:1")


@pytest.mark.parametrize("k", [1.5, 2.0, 2.5, 1.3])
@pytest.mark.parametrize("noise", [0.0, 0.02])
def test_compiled_arch_fit_equals_the_numpy_one(k, noise):
    """The compiled Levenberg-Marquardt arch fit against the numpy one it replaced
    (tests/support/lm_numpy.py, kept verbatim): same parameters to the order of the sums
    (sequential against numpy's pairwise), same residuals; k = 1.3 takes the non-integer
    power path."""
    from lwa.measure.pulse import _levenberg_marquardt
    from tests.support import lm_numpy as _lm_numpy

    rng = np.random.default_rng(int(10 * k) + int(100 * noise))
    power = 2.0 / (k - 1.0)
    xi = np.sort(rng.uniform(-6, 6, 4000))
    y = 0.8 * np.clip(np.cos(0.45 * (xi - 0.2)), 0, None) ** power
    y = y + noise * rng.standard_normal(xi.size) * (y > 0)
    p0 = np.array([0.7, 0.5, 0.0])
    p_new, r_new = _levenberg_marquardt(xi, y, power, p0)
    p_old, r_old = _lm_numpy.levenberg_marquardt_numpy(xi, y, power, p0)
    np.testing.assert_allclose(p_new, p_old, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r_new, r_old, rtol=0, atol=1e-10 * np.max(np.abs(y)))
    if noise == 0:
        np.testing.assert_allclose(p_new, [0.8, 0.45, 0.2], rtol=1e-9)


def test_while_running_is_called_once_after_every_submit():
    """``sweep(while_running=...)`` runs once with the sweep's plan, after the last task is
    submitted (a pool has started its workers by then), or before the runs when serial;
    results as without."""
    from concurrent.futures import ThreadPoolExecutor

    class Counting(ThreadPoolExecutor):
        submitted = 0

        def submit(self, fn, /, *args, **kwargs):
            Counting.submitted += 1
            return super().submit(fn, *args, **kwargs)

    seen = []
    kw = dict(velocities=(1.0,), beads=BEADS, models=["m1"], progress=False)
    with Counting(max_workers=2) as ex:
        s = sweep(
            [0.3, 1.0],
            1.5,
            executor=ex,
            while_running=lambda plan: seen.append((Counting.submitted, plan)),
            **kw,
        )
    assert [n for n, _ in seen] == [4]  # 2 predictions and 2 runs
    plan = seen[0][1]
    assert plan.omegas.tolist() == [0.3, 1.0] and plan.k == 1.5 and plan.models == ("m1",)
    serial = []
    t = sweep([0.3, 1.0], 1.5, workers=1, while_running=lambda plan: serial.append(1), **kw)
    assert serial == [1]
    for a, b in zip(s.comparisons, t.comparisons, strict=True):
        assert a.fwhm_strain == b.fwhm_strain and a.amplitude_constant == b.amplitude_constant
