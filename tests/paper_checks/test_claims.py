"""Tests of paper_checks: claim coverage, verdict logic, and the quick report."""

from __future__ import annotations

import json
import math
from types import SimpleNamespace

import pytest

from paper_checks.registry import ISSUE_TOPICS, Claim, Outcome, decide
from paper_checks.report import RESULTS_KEYS, ROW_KEYS
from paper_checks.runner import EXPERIMENT_SKIP, QUICK_SKIP, load_sections

#: Claims the checks must cover -> an id that must exist in the registry.
REQUIRED_IDS = [
    "theory.b1",
    "theory.b2",
    "theory.b3",
    "theory.b4",
    "theory.tau",
    "theory.G",
    "theory.H",
    "theory.I",
    "theory.p",
    "theory.a",
    "theory.mu",
    "theory.eta",
    "theory.sigma",
    "theory.eq6_solution",
    "theory.beta_closed_form_k32",
    "theory.monomer_beta",
    "theory.monomer_width",
    "theory.heavy_beta",
    "theory.heavy_width",
    "theory.B_scaling",
    "theory.F_scaling",
    "theory.fig_beta_omega0",
    "theory.fig_beta_omega1",
    "theory.fig_local_symmetry",
    "theory.omega_symmetry",
    "dimer11.uniform.speed",
    "dimer11.uniform.fwhm",
    "dimer11.steel_ptfe.speed",
    "dimer11.steel_rubber.wider_slower",
    "dimer11.steel_bronze.speed",
    "dimer11.steel_bronze.fwhm",
    "dimer11.ptfe_glass.speed",
    "dimer11.ptfe_glass.fwhm",
    "dimer11.ptfe_nylon.difficulty",
    "dimer11.formation",
    "dimerN.speed_increases",
    "dimerN.stabilization_2to1",
    "dimerN.stabilization_3to1",
    "dimerN.stabilization_4to1",
    "dimerN.stabilization_5to1",
    "dimerN.1to5_trains",
    "dimerN.robust_N1_22",
    "dimerN.long_15to1_localized",
    "dimerN.long_1to10",
    "trimer.sbp.speed",
    "trimer.sgn.speed",
    "trimer.spr.speed",
    "comparison.gamma_no_gravity",
    "comparison.gamma_gravity_lower",
    "comparison.fwhm_error_equal",
    "comparison.fwhm_error_heavy",
    "comparison.fwhm_error_true",
    "comparison.fwhm_steady_bead4",
    # inconsistencies found in the paper
    "setup.staticsetup_units",
    "setup.delta1_striker",
    "dimer11.steel_bronze.bead_count",
    "dimer11.steel_bronze.drop_height",
    "trimer.name_typo",
    "setup.sensor_beads",
]


def test_every_issue_topic_and_required_claim_has_a_row():
    reg = load_sections()
    covered = {t for claim, _ in reg.values() for t in claim.topics}
    assert set(ISSUE_TOPICS) <= covered, set(ISSUE_TOPICS) - covered
    missing = [i for i in REQUIRED_IDS if i not in reg]
    assert not missing


def test_claims_are_complete():
    for cid, (c, f) in load_sections().items():
        assert c.section and c.location and c.claim, cid
        assert callable(f)
        if c.comparator in ("rel", "abs"):
            assert c.tolerance_reason, cid
        assert c.comparator in ("rel", "abs", "exact", "bool", "le", "ge", "none"), cid


def _claim(**kw):
    base = dict(
        id="x",
        section="s",
        location="l",
        claim="c",
        paper=100.0,
        comparator="rel",
        tolerance=0.02,
        tolerance_reason="r",
    )
    base.update(kw)
    return Claim(**base)


@pytest.mark.parametrize(
    "computed, verdict",
    [
        (101.0, "reproduced"),
        (98.0, "reproduced"),
        (103.0, "not reproduced"),
        (50.0, "not reproduced"),
    ],
)
def test_relative_verdict(computed, verdict):
    assert decide(_claim(), Outcome(computed)).verdict == verdict


@pytest.mark.parametrize("bad", [None, math.nan, math.inf])
def test_missing_value_never_passes(bad):
    assert decide(_claim(), Outcome(bad)).verdict == "not reproduced"


def test_errors_and_bad_types_never_pass():
    assert decide(_claim(), None, error="boom").verdict == "not reproduced"
    assert decide(_claim(), Outcome("text")).verdict == "not reproduced"
    assert decide(_claim(comparator="exact"), Outcome("m1 - m2")).verdict == "not reproduced"
    assert decide(_claim(comparator="exact"), Outcome(True)).verdict == "reproduced"


def test_bool_le_abs_and_not_checkable():
    assert decide(_claim(comparator="bool", paper=True), Outcome(False)).verdict == "not reproduced"
    assert decide(_claim(comparator="bool", paper=True), Outcome(True)).verdict == "reproduced"
    assert (
        decide(_claim(comparator="le", paper=4, tolerance=0.125), Outcome(9)).verdict
        == "not reproduced"
    )
    assert (
        decide(_claim(comparator="le", paper=10, tolerance=0), Outcome(9)).verdict == "reproduced"
    )
    assert (
        decide(_claim(comparator="abs", paper=0.2, tolerance=0.01), Outcome(0.25)).verdict
        == "not reproduced"
    )
    r = decide(_claim(), Outcome(100.0, not_checkable="experiment"))
    assert r.verdict == "not checkable" and r.reason == "experiment"
    assert decide(_claim(), None, skipped=QUICK_SKIP).verdict == "not checkable"


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    from paper_checks.cli import run

    out = tmp_path_factory.mktemp("report")
    args = SimpleNamespace(
        quick=True,
        output=str(out),
        only=None,
        no_figures=False,
        no_progress=True,
        format="text",
        jobs=1,
    )
    assert run(args) == 0
    return out


def test_quick_run_writes_report(quick_report):
    out = quick_report
    payload = json.loads((out / "results.json").read_text())
    assert set(RESULTS_KEYS) <= set(payload)
    assert payload["quick"] is True
    reg = load_sections()
    assert len(payload["rows"]) == len(reg)
    for row in payload["rows"]:
        assert set(ROW_KEYS) <= set(row)
        assert row["verdict"] in ("reproduced", "not reproduced", "not checkable")
        claim = reg[row["id"]][0]
        if claim.long:
            skip = EXPERIMENT_SKIP if claim.kind == "experiment" else QUICK_SKIP
            assert row["verdict"] == "not checkable" and row["reason"] == skip
    c = payload["counts"]
    assert c["reproduced"] + c["not reproduced"] + c["not checkable"] == len(reg)
    md = (out / "report.md").read_text()
    assert "## Table" in md and "## Discussion" in md
    for f in payload["figures"]:
        assert (out / f).exists()
    assert "beta_vs_omega.png" in payload["figures"] and "fwhm_vs_bead.png" in payload["figures"]


def test_no_row_failed_to_compute(quick_report):
    rows = json.loads((quick_report / "results.json").read_text())["rows"]
    crashed = [r["id"] for r in rows if r["reason"].startswith("computation failed")]
    assert not crashed


def test_verdicts_and_values_match_the_baseline(quick_report):
    """A changed verdict or a moved number fails (baseline: paper_checks/expected_quick.json)."""
    from paper_checks.expected import BASELINE, differences, snapshot

    rows = json.loads((quick_report / "results.json").read_text())["rows"]
    expected = json.loads(BASELINE.read_text())
    diff = differences(expected, snapshot(rows))
    assert not diff, "paper-check results changed:\n" + "\n".join(diff)


def test_baseline_differences_are_detected():
    from paper_checks.expected import differences

    base = {"a": {"verdict": "reproduced", "computed": 1.0}}
    assert differences(base, base) == []
    assert differences(base, {"a": {"verdict": "reproduced", "computed": 1.0 + 1e-9}}) == []
    assert differences(base, {"a": {"verdict": "reproduced", "computed": 1.001}})
    assert differences(base, {"a": {"verdict": "not reproduced", "computed": 1.0}})
    assert differences(base, {}) == ["a: claim removed"]


def test_context_cache_is_bounded_and_reintegrates_the_same_numbers():
    """Results beyond cache_bytes are dropped (the newest kept); one requested again is
    integrated again, to the same numbers; summaries are kept for the whole run."""
    import numpy as np

    from paper_checks.context import Context, result_bytes

    ctx = Context(quick=True, cache_bytes=0)
    kw = dict(striker="steel", gravity=False)
    a = ctx.run("steel", "1", 12, velocity=1.0, **kw)
    assert ctx.run("steel", "1", 12, velocity=1.0, **kw) is a  # the newest stays
    s = ctx.summary("steel", "1", 12, (4, 8), velocity=1.0, **kw)
    ctx.run("steel", "1", 12, velocity=2.0, **kw)  # drops the first
    assert ctx.integrations == 2 and ctx.reintegrations == 0
    assert ctx.summary("steel", "1", 12, [4, 8], velocity=1.0, **kw) is s  # memoised
    b = ctx.run("steel", "1", 12, velocity=1.0, **kw)
    assert b is not a and ctx.integrations == 3 and ctx.reintegrations == 1
    np.testing.assert_array_equal(a.u, b.u)
    assert result_bytes(a) >= a.u.nbytes + a.v.nbytes
    big = Context(quick=True)
    r1 = big.run("steel", "1", 12, velocity=1.0, **kw)
    big.run("steel", "1", 12, velocity=2.0, **kw)
    assert big.run("steel", "1", 12, velocity=1.0, **kw) is r1 and big.integrations == 2
    with pytest.raises(ValueError, match="cache_bytes=-1"):
        Context(cache_bytes=-1)


def test_the_claim_helpers_register_what_they_say():
    from paper_checks import claims
    from paper_checks.registry import REGISTRY, TOLERANCES

    chain = ("steel:ptfe", "1:1", 38, "steel", 1.37, [13, 24])
    ids = ["t.statement", "t.chain.speed", "t.chain.fwhm", "t.chain.speed_exp", "t.chain.fwhm_exp"]
    try:
        claims.statement("t.statement", section="S", location="L", claim="C")(lambda ctx: None)
        q = claims.Quote(1.0, "c", "l", reason="why")
        claims.chain_numbers(
            "t.chain", chain, section="S", topics=(), speed=q, fwhm=q, speed_exp=q, fwhm_exp=q
        )
        assert [i for i in REGISTRY if i.startswith("t.")] == ids  # in this order
        s = REGISTRY["t.statement"][0]
        assert (s.paper, s.comparator) == (True, "bool")
        speed, fwhm = REGISTRY["t.chain.speed"][0], REGISTRY["t.chain.fwhm"][0]
        assert (speed.unit, speed.tolerance) == ("m/s", TOLERANCES["speed"][0])
        assert speed.tolerance_reason.endswith("; why")
        assert (fwhm.unit, fwhm.tolerance) == ("beads", TOLERANCES["fwhm"][0])
        for i, unit in (("t.chain.speed_exp", "m/s"), ("t.chain.fwhm_exp", "beads")):
            c = REGISTRY[i][0]
            assert (c.kind, c.unit, c.paper) == ("experiment", unit, 1.0)
        with pytest.raises(ValueError, match="duplicate"):
            claims.chain_numbers("t.chain", chain, section="S", topics=(), speed=q)
    finally:
        for i in ids:
            REGISTRY.pop(i, None)


def test_settled_speed_tells_a_settled_pulse_from_a_forming_one():
    from paper_checks.context import Context
    from paper_checks.sec_dimersN import settled_speed

    ctx = Context(quick=True)
    long = ctx.run("steel:ptfe", "1:1", 64, striker="steel", velocity=1.37, gravity=False)
    s = settled_speed(long, 33, 53, mid=43)
    assert s["settled"] and s["halves"] < 0.01 and s["peak_rule"] < 1e-3
    assert s["speed"] == pytest.approx(163.66, rel=1e-3)
    # the paper's 38-bead 7:1 chain: the first peak above half maximum at bead 13 runs
    # ahead of the pulse, whose largest peak moves at about 159 m/s
    short = settled_speed(ctx.run("steel:ptfe", "7:1", 38, striker="steel", velocity=1.37), 13, 21)
    assert not short["settled"]
    assert short["speed"] > 300 and short["largest_peak_speed"] == pytest.approx(159.0, rel=1e-2)
