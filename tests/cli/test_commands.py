"""The command line (lwa coeffs | beta | plot-beta; a part of lwa simulate)."""

import json

import pytest
import sympy as sp

from lwa.chain import BeadKick
from lwa.cli import main, parse_omega
from lwa.symbolic import SYMBOLS


def run(capsys, *argv):
    rc = main(list(argv))
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_coeffs_json_paper_expressions(capsys):
    rc, out, _ = run(capsys, "coeffs", "--k", "3/2", "--format", "json")
    assert rc == 0
    data = json.loads(out)
    for key in (
        "b1",
        "b2",
        "b3",
        "b4",
        "G",
        "H",
        "I",
        "p1",
        "p2",
        "a",
        "mu",
        "eta",
        "sigma",
        "s",
        "beta",
        "B",
        "residuals",
    ):
        assert key in data
    loc = SYMBOLS | {"t": sp.Symbol("t", positive=True)}
    m1, m2, D = SYMBOLS["m1"], SYMBOLS["m2"], SYMBOLS["D"]
    assert (
        sp.simplify(
            sp.sympify(data["b4"], locals=loc)
            - m1 * (m1**2 - m1 * m2 + m2**2) / (3 * (m1 + m2) ** 3)
        )
        == 0
    )
    G = sp.sympify(data["G"], locals=loc)
    assert sp.simplify(G - D**2 * (2 - 3 * 1.5 + 1.5**2) * m1**2 / (6 * (m1 + m2) ** 2)) == 0
    assert set(data["residuals"]) == {"3"}


def test_coeffs_numeric(capsys):
    rc, out, _ = run(
        capsys, "coeffs", "--k", "3/2", "--m1", "1", "--m2", "1", "--D", "1", "--format", "json"
    )
    data = json.loads(out)
    assert data["numeric"]["b4"] == pytest.approx(1 / 24)
    assert data["numeric"]["beta"] == pytest.approx(10**0.5 / 5)


def test_coeffs_text_and_latex(capsys):
    import sympy as sp

    from lwa import derive

    d = derive("2", 5)
    rc, out, _ = run(capsys, "coeffs", "--k", "2", "--format", "latex")
    assert rc == 0 and out.startswith("\\begin{align*}")
    assert f"b_{{2}} &= {sp.latex(d.b[2])}" in out
    rc, out, _ = run(capsys, "coeffs", "--k", "2", "--order", "5")
    assert rc == 0 and f"b5 = {d.b[5]}" in out


def test_beta_monomer(capsys):
    rc, out, _ = run(capsys, "beta", "--k", "3/2", "--omega", "1", "--D", "1", "--format", "json")
    data = json.loads(out)
    assert data["beta_exact"] == "sqrt(10)/5"
    assert data["beta"] == pytest.approx(10**0.5 / 5, rel=1e-15)


def test_beta_range_and_missing(capsys):
    # k = 3, closure m1: G + H + I > 0 iff 12 + 2 omega (1 - omega) > 0 iff omega < 3
    rc, out, _ = run(capsys, "beta", "--k", "3", "--omega", "1,2.9,3.1,8", "--format", "json")
    data = json.loads(out)
    assert [r["exists"] for r in data["rows"]] == [True, True, False, False]


def test_parse_omega():
    assert list(parse_omega("0.1,0.2")) == [0.1, 0.2]
    assert len(parse_omega("0:1:20")) == 20


def test_plot_beta_writes_file(tmp_path, capsys):
    out = tmp_path / "beta.png"
    rc, _, _ = run(capsys, "plot-beta", "-o", str(out), "--k", "3/2", "2", "--closure", "m1", "sum")
    assert rc == 0 and out.stat().st_size > 10_000


def test_plot_data_behind_figure():
    import matplotlib

    matplotlib.use("Agg")
    import numpy as np

    from lwa.plots.theory import plot_beta

    data = plot_beta()
    y = data.curves[(1.5, "m1")]
    x = data.cube_root_omega
    # the figure's statements: beta = 1/sqrt(10) at omega = 0 and again at omega = 1
    assert y[0] == pytest.approx(1 / np.sqrt(10), rel=1e-12)
    assert np.interp(1.0, x, y) == pytest.approx(1 / np.sqrt(10), rel=1e-6)
    np.testing.assert_allclose(data.lines[0].get_ydata(), y)


def test_beta_text_names_the_failed_condition(capsys):
    rc, out, _ = run(capsys, "beta", "--k", "2", "--omega", "1,2.5")
    assert rc == 0 and "B is not finite and positive" in out  # k = 2, m1: B fails for omega > 2
    rc, out, _ = run(capsys, "beta", "--k", "3", "--omega", "1,8")
    assert "G + H + I = -0.205761 D^2 <= 0" in out


@pytest.mark.parametrize("which", ["hertz 2:1, gravity, precompression", "k = 2, no wall"])
def test_simulate_max_sensor_force_is_that_of_all_sensor_forces(which):
    # lwa simulate's reach test takes the largest dynamic sensor force block by block:
    # the same number as the maximum of the samples x beads matrix (gravity and
    # precompression give static forces to subtract; the second chain has no wall)
    import numpy as np

    from lwa.chain import hertz_chain, nondimensional_chain, simulate
    from lwa.cli.simulate import _max_sensor_force

    if which.startswith("hertz"):
        ch = hertz_chain("steel:ptfe", cell="2:1", beads=60, precompression=5.0)
        res = simulate(ch, 1.0, progress=False)
    else:
        ch = nondimensional_chain([1.0, 0.5], 120, k=2.0, wall=False)
        res = simulate(ch, BeadKick(1.0), t_end=150.0, progress=False)
    assert res.u.shape[0] > 100
    assert _max_sensor_force(res) == float(np.max(res.sensor_forces()))


def _simulate_json(capsys, *extra):
    rc, out, err = run(
        capsys,
        "simulate",
        "--materials",
        "steel:ptfe",
        "--cell",
        "1:1",
        "--beads",
        "60",
        "--velocity",
        "1.37",
        "--no-progress",
        "--format",
        "json",
        *extra,
    )
    return rc, (json.loads(out) if rc == 0 else None), err


def test_simulate_record_beads_measures_as_the_full_record(capsys):
    """--record-beads: the sensors' measurements of a full record, no spatial profile."""
    t_end = ["--t-end", "2.5e-3", "--sensors", "20,40"]  # the reflection included
    rc, full, _ = _simulate_json(capsys, *t_end)
    assert rc == 0
    for rec in ("sensors", "20,30,40"):
        rc, part, _ = _simulate_json(capsys, *t_end, "--record-beads", rec)
        assert rc == 0
        assert part["record_beads"] == ([20, 40] if rec == "sensors" else [20, 30, 40])
        assert full["record_beads"] is None
        for key in ("speed_m_per_s", "peak_force_N", "peak_time_s", "fwhm_time_s"):
            assert part[key] == pytest.approx(full[key], rel=1e-12, abs=0), key
        assert full["reflection_time_s"] > 0
        assert part["reflection_time_s"] == pytest.approx(full["reflection_time_s"], rel=1e-12)
        assert part["spatial_fwhm_beads"] is None and "spatial_fwhm_beads" in part["not_measured"]
        assert full["spatial_fwhm_beads"] > 1.0


def test_simulate_stream_peaks(capsys):
    """--stream-peaks: every bead's peak, those of a full record at the sensors."""
    t_end = ["--t-end", "2.5e-3", "--sensors", "20,40"]
    rc, full, _ = _simulate_json(capsys, *t_end)
    assert rc == 0 and "streamed_peaks" not in full
    rc, part, _ = _simulate_json(capsys, *t_end, "--stream-peaks", "--record-beads", "sensors")
    assert rc == 0
    sp = part["streamed_peaks"]
    assert sp["beads"] == list(range(1, 61)) and sp["not_measured"] == []
    assert len(sp["peak_time_s"]) == len(sp["peak_force_N"]) == 60
    for q, j in enumerate((20, 40)):
        assert sp["peak_time_s"][j - 1] == pytest.approx(full["peak_time_s"][q], rel=1e-12)
        assert sp["peak_force_N"][j - 1] == pytest.approx(full["peak_force_N"][q], rel=1e-12)
    assert sp["reflection_time_s"] == pytest.approx(full["reflection_time_s"], rel=1e-12)
    times = sp["peak_time_s"][:55:2]  # the steel beads
    assert all(b > a for a, b in zip(times, times[1:]))  # the pulse travels down the chain


def test_simulate_record_beads_memory_estimate_and_output(capsys, tmp_path):
    """The memory check counts the recorded columns only; -o saves the partial record."""
    from lwa.chain.io import load_result

    limit = ["--t-end", "1.5e-3", "--max-memory", "0.01"]  # the full record: ~17 MB
    rc, _, err = _simulate_json(capsys, *limit)
    assert rc == 2 and "--max-memory=0.01" in err
    path = str(tmp_path / "run.npz")
    rc, part, _ = _simulate_json(capsys, *limit, "--record-beads", "sensors", "-o", path)
    assert rc == 0 and part["output"] == path
    r = load_result(path)
    assert r.particles.tolist() == [18, 19, 20, 21, 22, 38, 39, 40, 41, 42, 59, 60]
