"""The first-order core response about an exact dimer wave (lwa.exact.pulse_core)."""

import numpy as np
import pytest

from lwa.exact import pulse_core as pc
from lwa.exact.radiation import antiresonance_tails

K = 2.0


def _eps1():
    return antiresonance_tails(K)[0]


def _first_order_defect(h):
    """max |R(s + h w, eps_n + h) - R(s, eps_n)| over the equations of the first-order
    problem, for the first-order profile and for the unchanged wave (w = 0)."""
    e = _eps1().epsilon
    r = pc.core_response(K, e)
    ext, m, pad, n = pc._grid()
    sa, sb = pc._anchor_profiles(K, e, ext), pc._anchor_profiles(K, e, -ext)
    wa, wb = np.zeros(ext.size), np.zeros(ext.size)
    wa[pad : pad + n], wb[pad : pad + n] = r.w_a, r.w_b
    x = ext[m + 2 : ext.size - m - 2]
    rows = (x >= pc.XI_BEHIND + 1.5) & (x <= pc.XI_AHEAD + 0.5)
    R0 = np.concatenate(pc.residual_equations(K, e, sa, sb))
    R1 = np.concatenate(pc.residual_equations(K, e + h, sa + h * wa, sb + h * wb))
    Rw = np.concatenate(pc.residual_equations(K, e + h, sa, sb))
    rows = np.concatenate([rows, rows])
    return np.max(np.abs(R1 - R0)[rows]), np.max(np.abs(Rw - R0)[rows])


def test_first_order_profile_is_the_derivative():
    # the nonlinear equations at eps_n + h with the profile s + h w: the change of the
    # residual is O(h^2) (a finite difference of the whole problem), against O(h) for
    # the unchanged wave
    d1, base1 = _first_order_defect(1e-3)
    d2, base2 = _first_order_defect(1e-4)
    # measured: 0.022 and 0.0022 of the unchanged wave's change, 100x between the steps
    assert d1 < 0.05 * base1 and d2 < 0.005 * base2
    assert 50 < d1 / d2 < 200  # second order: 100x for 10x smaller h (O(h) would give 10x)


def test_tail_is_the_tangent_chain_tail():
    # radiation condition: the ramp behind the pulse is the strain of beads keeping the
    # tangent chain's velocities (an independent time-domain integration, tabulated)
    t = _eps1()
    r = pc.core_response(K, t.epsilon)
    assert r.tail_slope == pytest.approx(-(t.v_heavy - t.v_light), rel=2e-3)
    assert r.residual < 1e-9


def test_prediction_is_linear_in_the_distance():
    t = _eps1()
    r = pc.core_coefficients(K, t.epsilon)  # the table's (a fresh solve differs by 1e-12)
    p = pc.first_order_pulse(K, 0.4)
    assert p.anchor == t.epsilon and p.other == 1.0
    assert p.fwhm_strain == pytest.approx(r.fwhm_strain + (0.4 - t.epsilon) * r.dfwhm, rel=1e-14)
    assert pc.first_order_pulse(K, 2.5).fwhm_strain == p.fwhm_strain  # omega <-> 1/omega


@pytest.mark.slow
def test_monomer_derivative_vanishes():
    # the chain at omega and 1/omega is the same: the kinds' derivatives cancel
    r = pc.core_response(K, 1.0)
    assert abs(r.dfwhm_kinds[0]) > 0.05
    # measured 6e-6 (k = 2), against the kinds' +-0.15
    assert abs(r.dfwhm) < 1e-4 and abs(r.damplitude) < 1e-4


def test_refuses_heavy_over_light():
    with pytest.raises(ValueError, match="epsilon"):
        pc.core_response(K, 1.5)


def test_generated_table_is_current():
    # the checked-in table (python -m lwa.exact.pulse_core) against a fresh solve of one
    # of its anchors; stale versions make the table unread (and this test fail)
    e = _eps1().epsilon
    table = pc._table()
    assert (K, e) in table, "pulse_core_table.json is stale: run python -m lwa.exact.pulse_core"
    fresh = pc._solve_coefficients(K, e)
    # a fresh exact wave (another number of solver iterations) moves the table's numbers
    # by round-off, up to 2e-9 relative (damplitude); a stale table differs by far more
    names = ("fwhm_strain", "amplitude_constant", "dfwhm", "damplitude", "tail_slope")
    for name in names + ("rear_w_a", "rear_w_b", "energy"):
        assert getattr(table[(K, e)], name) == pytest.approx(getattr(fresh, name), rel=1e-6)
    assert {a for (k, a) in table if k == K} == set(pc._anchors(K))


@pytest.mark.slow
def test_docs_overlap_block_is_the_scripts(tmp_path):
    """docs/pulse_models.md's read-out tables of the tail's overlap are what
    docs/figures/overlap_readout.py writes."""
    import importlib.util
    import re
    import shutil
    from pathlib import Path

    docs = Path(__file__).parents[2] / "docs"
    path = docs / "figures/overlap_readout.py"
    spec = importlib.util.spec_from_file_location("overlap_doc", path)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    shutil.copy(docs / "pulse_models.md", tmp_path / "pulse_models.md")
    script.main(["-o", str(tmp_path)])
    block = re.compile(r"<!-- overlap:begin -->.*<!-- overlap:end -->", re.S)
    new = block.search((tmp_path / "pulse_models.md").read_text()).group(0)
    assert new == block.search((docs / "pulse_models.md").read_text()).group(0)


def _range_script():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).parents[2] / "docs/figures/first_order_range.py"
    spec = importlib.util.spec_from_file_location("first_order_range_doc", path)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    return script


def test_first_order_range_exponent_fit():
    """The exponent of docs/figures/first_order_range.py on rows with a known excess: a
    power of |d| is recovered, a change of sign or an excess below the floor is said."""
    script = _range_script()

    def rows(excess):
        return [dict(d=d, fwhm=2.0 + excess(d), core_fwhm=2.0, settled=True) for d in script.DS]

    assert script.exponents(rows(lambda d: -3.0 * abs(d) ** 1.5)) == pytest.approx(
        {"below": 1.5, "above": 1.5}, abs=1e-9
    )
    # above: -0.014, -0.008, +0.018, +0.064 D on FIT, every one over the floor
    x = script.exponents(rows(lambda d: d * (d - 0.012) * 400.0 if d > 0 else 1e-4 * d))
    assert x == {"below": "small", "above": "sign"}
    # a change of sign under the floor is noise, not a verdict; below: two rows over it
    x = script.exponents(rows(lambda d: 1e-3 * (d > 0.012) - 5e-4 if d > 0 else -10.0 * d * d))
    assert x == {"below": "few", "above": "small"}


@pytest.mark.slow
def test_docs_first_order_range_block_is_the_scripts(tmp_path):
    """docs/pulse_models.md's range-of-the-first-order tables are what
    docs/figures/first_order_range.py writes (chain runs of lwa.compare.sweep)."""
    import re
    import shutil
    from pathlib import Path

    docs = Path(__file__).parents[2] / "docs"
    shutil.copy(docs / "pulse_models.md", tmp_path / "pulse_models.md")
    _range_script().main(["-o", str(tmp_path)])
    block = re.compile(r"<!-- first-order-range:begin -->.*<!-- first-order-range:end -->", re.S)
    new = block.search((tmp_path / "pulse_models.md").read_text()).group(0)
    assert new == block.search((docs / "pulse_models.md").read_text()).group(0)
