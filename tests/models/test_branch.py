"""The nonlocal branch models of the dimer pulse (lwa.models.branch)."""

import numpy as np
import pytest

from lwa.cell import Cell
from lwa.exact import monomer_wave
from lwa.models import get_model, model_names
from lwa.models.branch import branch_symbol, branch_wave, slaving_ratio
from tests.support import REPO


def test_registered():
    assert "branch" in model_names()


@pytest.mark.parametrize("kind", ["folded", "extended"])
def test_symbol_small_q_is_the_long_wave_limit(kind):
    # L(q) = 1 - l1 q^2 + O(q^4), l1 = (1 - eps + eps^2) / (3 (1 + eps)^2)
    eps, q = 0.3, np.array([1e-3])
    l1 = (1 - eps + eps**2) / (3 * (1 + eps) ** 2)
    assert branch_symbol(q, eps, kind)[0] == pytest.approx(1 - l1 * q[0] ** 2, abs=1e-10)


def test_symbols_differ_only_beyond_a_quarter_zone():
    q = np.linspace(0.01, 6.0, 600)
    f, e = branch_symbol(q, 0.4, "folded"), branch_symbol(q, 0.4, "extended")
    inner = np.cos(q) >= 0
    assert np.array_equal(f[inner], e[inner])
    assert np.all(e[~inner] > f[~inner])


def test_bad_kind_names_the_parameter():
    with pytest.raises(ValueError, match="kind='optical'"):
        branch_symbol([1.0], 0.5, "optical")


@pytest.mark.parametrize("k", [1.5, 2.0, 2.5])
def test_extended_is_the_exact_monomer_wave(k):
    w, ex = branch_wave(k, 1.0, "extended"), monomer_wave(k, convergence=False)
    assert w["change"] < 1e-10
    assert w["fwhm_strain"] == pytest.approx(ex.fwhm_strain, rel=2e-5)
    assert w["amplitude_constant"] == pytest.approx(ex.amplitude_constant, rel=1e-6)


def test_folded_tends_to_twice_the_monomer():
    # light beads massless: the monomer of spacing 2 D, same amplitude constant
    w, ex = branch_wave(1.5, 1e-4, "folded"), monomer_wave(1.5, convergence=False)
    assert w["fwhm_strain"] == pytest.approx(2 * ex.fwhm_strain, rel=1e-3)
    assert w["amplitude_constant"] == pytest.approx(ex.amplitude_constant, rel=1e-3)


def test_slaving_ratio_orders_the_regimes():
    assert slaving_ratio(1.5, 0.05) < slaving_ratio(1.5, 0.4) < 1 < slaving_ratio(1.5, 0.9)


@pytest.mark.parametrize(
    "w, regime", [(0.1, "folded"), (0.3, "folded"), (0.9, "extended"), (0.342846, "exact")]
)
def test_regime_and_relabelling(w, regime):
    m = get_model("branch")
    p, q = m.predict(Cell((1.0, w), 1.5)), m.predict(Cell((1.0, 1.0 / w), 1.5))
    assert p.extra["regime"] == q.extra["regime"] == regime
    assert p.fwhm_strain == q.fwhm_strain and p.amplitude_constant == q.amplitude_constant
    # the radiation (tests/exact/test_radiation.py): 0 for the exact wave, the tangent-chain
    # prediction where the light bead is slaved, None where it is not
    decay = p.extra["decay_per_100"]
    assert decay == q.extra["decay_per_100"]
    if regime == "exact":
        assert decay == 0.0
    elif regime == "folded":
        assert 0.0 < decay < 1.0
    else:
        assert decay is None


def test_exact_regime_is_the_exact_wave():
    cell = Cell((1.0, 0.342846), 1.5)
    p, ex = get_model("branch").predict(cell), get_model("exact").predict(cell)
    assert p.fwhm_strain == ex.fwhm_strain and p.amplitude_constant == ex.amplitude_constant


def test_profile_scales_with_speed():
    m, cell = get_model("branch"), Cell((1.0, 0.1), 2.0)
    xi = np.linspace(-3, 3, 61)
    v1, v2 = m.profile(xi, cell, 1.0), m.profile(xi, cell, 2.0)
    assert np.allclose(v2, v1 * 2.0 ** (2 / (2.0 - 1)))
    assert v1.max() == pytest.approx(m.predict(cell).amplitude_constant, rel=1e-3)


@pytest.mark.slow
def test_docs_tables_are_the_scripts(tmp_path):
    """docs/pulse_models.md's tables are what docs/figures/pulse_models.py writes."""
    import importlib.util
    import re
    import shutil

    docs = REPO / "docs"
    spec = importlib.util.spec_from_file_location("pulse_models", docs / "figures/pulse_models.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    shutil.copy(docs / "pulse_models.md", tmp_path / "pulse_models.md")
    (tmp_path / "figures").mkdir()
    script.main(["--cache", str(docs / "figures/pulse_models_chain.json"), "-o", str(tmp_path)])
    block = re.compile(r"<!-- tables:begin -->.*<!-- tables:end -->", re.S)
    new = block.search((tmp_path / "pulse_models.md").read_text()).group(0)
    assert new == block.search((docs / "pulse_models.md").read_text()).group(0)
