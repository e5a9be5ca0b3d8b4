"""The house: Cell, validators, the model registry, and a toy model seen everywhere."""

import csv
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lwa import theory
from lwa.cell import Cell
from lwa.chain import BeadKick
from lwa.measure import fwhm
from lwa.models import Model, get_model, model_names, parse_models, register, unregister
from lwa.validate import check_k, check_masses, check_stiffness


# -- Cell and validators -----------------------------------------------------------------
def test_check_k_accepts_numpy_scalars_and_fractions():
    assert check_k(np.float64(1.5)) == 1.5 and check_k(np.int64(2)) == 2.0
    assert check_k("5/2") == 2.5
    for bad in (1, 0.5, "1", float("nan"), float("inf"), True, "abc", None):
        with pytest.raises(ValueError, match="k=.*is not allowed"):
            check_k(bad)


def test_check_masses_and_stiffness():
    assert check_masses([1, 2]) == (1.0, 2.0)
    with pytest.raises(ValueError, match="masses=.*got -1.0"):
        check_masses([1, -1])
    assert check_stiffness(2.0, 3) == (2.0, 2.0, 2.0)
    with pytest.raises(ValueError, match="one per contact"):
        check_stiffness([1, 2], 3)


def test_cell_relabelling_reduction_and_omega():
    c = Cell((1.0, 0.25), 2.0)
    assert c.omega == 0.25 and c.relabelled().omega == 4.0
    assert c.relabelled(2) == c
    assert Cell((1, 0.5, 1, 0.5)).reduced() == Cell((1, 0.5))
    assert Cell((2.0, 2.0), stiffness=(3, 3)).is_monomer
    assert not Cell((1, 1), stiffness=(1, 2)).is_monomer
    assert Cell((0.3, 1.0, 0.5)).heavy_first().masses == (1.0, 0.5, 0.3)
    assert Cell((0.3, 1.0, 0.5)).light_first().masses == (0.3, 1.0, 0.5)
    with pytest.raises(ValueError, match="two-bead"):
        _ = Cell((1, 2, 3)).omega
    with pytest.raises(ValueError, match="spacing=0"):
        Cell((1,), spacing=0)


# -- registry ----------------------------------------------------------------------------
def test_builtin_models_are_the_closures_in_order():
    assert model_names()[:3] == ("m1", "m2", "sum")
    assert parse_models("all")[:3] == ("m1", "m2", "sum")
    with pytest.raises(ValueError, match="model='m9'.*m1, m2, sum"):
        get_model("m9")
    with pytest.raises(ValueError, match="model=''"):
        parse_models("")


@pytest.mark.parametrize("k", [1.5, 2.0, 2.5])
@pytest.mark.parametrize("closure", ["m1", "m2", "sum"])
def test_closure_models_equal_theory(k, closure):
    """The registered closure models are lwa.theory, to the last bit, and NaN where no arch."""
    m = get_model(closure)
    for omega in (0.05, 0.27, 0.5, 1.0, 2.0, 7.0):
        p = m.predict(Cell((1.0, omega), k))
        ok = bool(theory.exists(omega, k, closure))
        assert p.exists is ok
        if ok:
            assert p.beta == theory.beta(omega, k, 1.0, closure)
            assert p.fwhm_strain == theory.fwhm_strain(omega, k, 1.0, closure)
            assert p.fwhm_force == theory.fwhm_force(omega, k, 1.0, closure)
            assert p.amplitude_constant == theory.amplitude_constant(omega, k, closure)
            assert p.reason == ""
        else:
            assert math.isnan(p.beta) and "no arch solution" in p.reason
    grid = np.array([0.05, 0.5, 1.0, 7.0])
    want = theory.beta(grid, k, 1.0, closure, on_missing="nan")
    np.testing.assert_array_equal(m.curve("beta", grid, k), want)


@pytest.mark.parametrize("closure", ["m1", "m2", "sum"])
def test_closure_models_on_any_cell(closure):
    """Cells other than the equal-stiffness dimer go through the N-bead engine; on a dimer
    that engine gives the closed forms' numbers, and a repeated cell is the same chain."""
    from lwa.models.longwave import _cell_prediction

    for omega in (0.27, 0.5, 2.0):
        p = _cell_prediction((1.0, omega), (1.0, 1.0), 1.5, closure)
        if not theory.exists(omega, 1.5, closure):
            assert not p.exists
            continue
        assert p.beta == pytest.approx(theory.beta(omega, 1.5, 1.0, closure), rel=1e-12)
        want = theory.amplitude_constant(omega, 1.5, closure)
        assert p.amplitude_constant == pytest.approx(want, rel=1e-12)
    m = get_model(closure)
    two = m.predict(Cell((1.0, 0.5)))
    four = m.predict(Cell((1.0, 0.5, 1.0, 0.5)))
    assert (four.beta, four.fwhm_strain) == (two.beta, two.fwhm_strain)
    tri = m.predict(Cell((1.0, 1.0, 0.27)))  # beads 1 and 2 have unequal neighbours:
    assert tri.exists == (closure == "sum")  # m1, m2 carry a D^1 term eq4 lacks, no arch
    assert not tri.exists or 2.0 < tri.fwhm_strain < 3.0  # engine: 2.547 (sum)
    hetero = m.predict(Cell((1.0, 0.5), stiffness=(1.0, 2.0)))
    assert hetero.exists != math.isnan(hetero.beta)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.02, 1.0), st.sampled_from([1.5, 2.0, 2.5]))
def test_profile_is_the_arch_with_its_fwhm(omega, k):
    """profile(xi) peaks at B = const * V_s^(2/(k-1)) and has the model's strain FWHM."""
    m, cell, Vs = get_model("m1"), Cell((1.0, omega), k), 1.7
    if not m.exists(cell):
        return
    p = m.predict(cell)
    xi = np.linspace(-p.width / 2, p.width / 2, 200001)
    v = m.profile(xi, cell, Vs)
    peak = p.amplitude_constant * Vs ** (2 / (k - 1))
    assert v.max() == pytest.approx(peak, rel=1e-12)
    # half-maximum crossings interpolated linearly: error O(dx^2) ~ 1e-10 here
    i = int(np.argmax(v))
    assert fwhm(xi, v, i, v[i]) == pytest.approx(p.fwhm_strain, rel=1e-8)


# -- a toy model plugs in everywhere without touching another file ----------------------
class Toy(Model):
    """beta = 1/2 for every cell (so width = 2 pi): a toy with known numbers."""

    name = "toy"
    description = "test model with beta = 1/2"
    style = {"color": "C9"}

    def existence(self, cell):
        return (True, "") if cell.n == 2 else (False, "toy: two-bead cells only")

    def beta(self, cell):
        return 0.5

    def fwhm_strain(self, cell):
        return 2.5

    def amplitude_constant(self, cell):
        return 3.0 + cell.omega

    def profile(self, xi, cell, Vs=1.0):
        return np.zeros_like(np.asarray(xi, float))


@pytest.fixture
def toy():
    register(Toy)
    yield get_model("toy")
    unregister("toy")


def test_toy_model_registration(toy):
    assert "toy" in model_names() and parse_models("all")[-1] == "toy"
    with pytest.raises(ValueError, match="already registered"):
        register(Toy)
    p = toy.predict(Cell((1.0, 0.5)))
    assert p.width == pytest.approx(2 * math.pi) and math.isnan(p.fwhm_force)
    d = p.to_dict()
    assert d["fwhm_force"] is None and d["amplitude_constant"] == 3.5


def test_toy_model_in_lwa_beta(toy, capsys):
    from lwa.cli import main

    assert main(["beta", "--omega", "0.5,2", "--model", "toy", "--format", "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["model"] == "toy"
    assert [r["beta"] for r in d["rows"]] == [0.5, 0.5]
    assert [r["amplitude_constant"] for r in d["rows"]] == [3.5, 5.0]


def test_toy_model_in_lwa_compare(toy, tmp_path, capsys):
    from lwa.cli import main

    argv = ["compare", "--k", "3/2", "--omega", "0.5", "--velocities", "1", "--beads", "160"]
    argv += ["--workers", "1", "--no-figures", "--no-progress", "-o", str(tmp_path)]
    assert main([*argv, "--model", "m1", "toy", "--format", "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["models"] == ["m1", "toy"]
    row = d["rows"][0]
    for key in ("fwhm_strain", "fwhm_force", "amplitude_constant", "settled", "decay_per_100"):
        assert key in row
    # the predictions live only in the list (the CSV flattens them)
    assert not [key for key in row if key.startswith(("heavy_", "light_"))]
    preds = {(p["model"], p["labelling"]): p for p in row["predictions"]}
    assert set(preds) == {(m, lab) for m in ("m1", "toy") for lab in ("heavy", "light")}
    # heavy labelling: the cell (1, 0.5); light: (1, 2)
    assert preds[("toy", "heavy")]["amplitude_constant"] == 3.5
    assert preds[("toy", "light")]["amplitude_constant"] == 5.0
    assert preds[("toy", "heavy")]["fwhm_force"] is None
    m1 = preds[("m1", "heavy")]
    assert m1["fwhm_strain"] == theory.fwhm_strain(0.5, 1.5)
    # the error columns of the table are (model - measured)/measured of the same run
    with open(tmp_path / "table.csv", newline="") as fh:
        got = next(csv.DictReader(fh))
    want = (2.5 - row["fwhm_strain"]) / row["fwhm_strain"]
    assert float(got["heavy_toy_err_fwhm_strain"]) == pytest.approx(want, rel=1e-7)
    assert preds[("toy", "heavy")]["err_fwhm_strain"] == pytest.approx(want, rel=1e-12)
    assert got["heavy_toy_fwhm_force"] == "" and preds[("toy", "heavy")]["err_fwhm_force"] is None


def test_lwa_beta_for_cells(capsys):
    """lwa beta for any cell; numbers from the N-bead engine (derivations/paper_cells.md)."""
    from lwa.cli import main
    from lwa.symbolic.cell_numeric import cell_prediction

    argv = ["beta", "--materials", "steel:ptfe", "--cell", "2:1", "--format", "json"]
    assert main([*argv, "--model", "sum"]) == 0
    d = json.loads(capsys.readouterr().out)
    c = Cell.from_materials("steel:ptfe", "2:1")
    want = cell_prediction(c.masses, c.stiffness, 1.5, "sum")
    assert d["width"] == want.width and round(d["width"], 2) == 11.28  # paper_cells.md
    # its m1 closure has a D^1 term eq4 lacks: no arch (paper_cells.md)
    assert main(argv) == 2 and "D^1 term" in capsys.readouterr().err
    assert d["D"] == pytest.approx(4.76e-3) and d["masses"] == [0.45e-3, 0.45e-3, 0.123e-3]
    assert main(["beta", "--masses", "1,1,0.27", "--model", "sum", "--format", "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["fwhm_strain"] == cell_prediction((1.0, 1.0, 0.27), None, 1.5, "sum").fwhm_strain


@pytest.mark.parametrize(
    "argv, text",
    [
        (["--materials", "steel:ptfe", "--cell", "2:1:1"], "--cell='2:1:1' is not allowed"),
        (["--masses", "1,,2"], "--masses='1,,2' is not allowed"),
        (["--masses", "1,2", "--stiffness", "1,2,3"], "--stiffness="),
        (["--masses", "1,2", "--omega", "0.5"], "--omega cannot be combined"),
        (["--materials", "steel:ptfe", "--k", "2"], "k = 3/2"),
    ],
)
def test_lwa_beta_cell_errors(argv, text, capsys):
    from lwa.cli import main

    assert main(["beta", *argv]) == 2
    err = capsys.readouterr().err
    assert text in err and err.count("\n") == 1


def test_result_objects_plot_the_data_they_hold():
    """Derivation.plot draws this derivation's beta(omega) (equal to lwa.theory's closed
    form), SimulationResult.plot the sensor forces it holds."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lwa import derive
    from lwa.chain import nondimensional_chain, simulate

    data = derive("3/2").plot()
    x, y = data.cube_root_omega, data.curves[("3/2", "m1")]
    ref = theory.beta(x**3, 1.5, 1.0 + x, "m1")
    np.testing.assert_allclose(y, ref, rtol=1e-13)
    np.testing.assert_array_equal(data.lines[0].get_ydata(), y)
    with pytest.raises(ValueError, match="numeric k"):
        derive("k").beta_curve()
    r = simulate(nondimensional_chain([1.0], 20, k=1.5), BeadKick(1.0))
    ax, _ = r.plot([5, 10])
    assert len(ax.lines) >= 2
    plt.close("all")
