"""The dissipative chain fitted once on steel:PTFE and its verdicts on the experiments."""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import pytest

from paper_checks import experiments as ex
from paper_checks.context import Context
from paper_checks.registry import TOLERANCES, decide
from paper_checks.runner import load_sections
from tests.support import DISSIPATIVE

pytestmark = DISSIPATIVE  # tests.support: one xdist worker compiles the kernels


def _fake_predict(factor=None, calls=None):
    """A chain whose speed is 200 (tau/1e-5)^-0.3 m/s on the fit chain, and ``factor`` times
    each row's experimental number elsewhere (the physics is not the point here)."""
    reg = load_sections()
    exp = {}
    for claim, _ in reg.values():
        if claim.kind == "experiment":
            exp.setdefault(claim.id.rsplit(".", 1)[0], {})[claim.id.rsplit(".", 1)[1]] = claim.paper

    def predict(ctx, chain, model, value):
        if calls is not None:
            calls.append((chain, model, value))
        speed = 200.0 * (value / 1e-5) ** -0.3 if value is not None else 250.0
        key = tuple(chain[:5]) + (tuple(chain[5]),)
        if key != ex.FIT_CHAIN and factor is not None:
            return SimpleNamespace(speed_m_per_s=factor * 100.0, fwhm_beads_mean=factor * 2.0)
        return SimpleNamespace(speed_m_per_s=speed, fwhm_beads_mean=2.0)

    return predict


def test_fit_reproduces_the_target_and_its_sensitivity(monkeypatch):
    monkeypatch.setattr(ex, "predict", _fake_predict())
    f = ex.fit_model(Context(quick=True), "viscoelastic")
    want = 1e-5 * (ex.FIT_TARGET / 200.0) ** (-1 / 0.3)
    assert f.speed == pytest.approx(ex.FIT_TARGET, rel=1e-3)
    assert f.value == pytest.approx(want, rel=2 * ex.XTOL_LOG)
    assert f.slope == pytest.approx(-0.3, rel=1e-9)
    lo, hi = f.band  # V = target (1 -+ 2 %) <-> tau = want (1 -+ 2 %)^(-1/0.3)
    assert lo == pytest.approx(want * 0.98 ** (-1 / 0.3), rel=3e-3)
    assert hi == pytest.approx(want * 1.02 ** (-1 / 0.3), rel=3e-3)
    assert "a sensitivity, not a statistical error" in f.describe()


def test_fit_without_a_sign_change_says_so(monkeypatch):
    monkeypatch.setattr(ex, "predict", lambda *a: SimpleNamespace(speed_m_per_s=300.0))
    with pytest.raises(ValueError, match="no sign change over tau"):
        ex.fit_model(Context(quick=True), "viscoelastic")
    with pytest.raises(ValueError, match="model='dashpot'"):
        ex.law_text("dashpot", 1.0)


def test_the_fit_on_a_real_chain_reaches_its_target():
    """A 14-bead steel:PTFE chain: a target made at tau = 5e-5 s is fitted back."""
    ctx = Context(quick=True)
    chain = ("steel:ptfe", "1:1", 14, "steel", 1.37, (4, 10))
    target = ex.predict(ctx, chain, "viscoelastic", 5e-5).speed_m_per_s
    f = ex.fit_model(ctx, "viscoelastic", chain=chain, target=target)
    assert abs(f.speed - target) / target < 1e-3 < ex.TARGET_BAND
    assert f.value == pytest.approx(5e-5, rel=0.05)


def _row(cid):
    return load_sections()[cid]


def test_one_fit_is_shared_by_every_row(monkeypatch):
    monkeypatch.setattr(ex, "predict", _fake_predict(1.0))
    fits = []
    real = ex.fit_model
    monkeypatch.setattr(ex, "fit_model", lambda ctx, model: fits.append(model) or real(ctx, model))
    ctx = Context(quick=False)
    ids = [c for c, (claim, _) in load_sections().items() if claim.kind == "experiment"]
    assert len(ids) >= 8
    outs = [_row(c)[1](ctx) for c in ids + ids]
    assert len({o.extra["fit"]["value"] for o in outs}) == 1
    assert sorted(fits) == ["restitution", "viscoelastic"]  # each fitted once for the run


@pytest.mark.parametrize("factor, verdict", [(1.05, "reproduced"), (1.15, "not reproduced")])
def test_a_rows_verdict_follows_the_experiment_class(monkeypatch, factor, verdict):
    monkeypatch.setattr(ex, "predict", _fake_predict(factor))
    ctx = Context(quick=False)
    claim, f = _row("dimer11.steel_bronze.speed_exp")
    assert claim.tolerance == TOLERANCES["experiment"][0] == 0.10 and claim.long
    claim = dataclasses.replace(claim, paper=100.0)
    row = decide(claim, f(ctx))
    assert row.verdict == verdict
    assert row.computed == pytest.approx(100.0 * factor)
    assert row.sensitivity["lwa elastic"] == pytest.approx(100.0 * factor)
    assert row.sensitivity["paper simulation"] == 544.0


def test_the_fit_chains_own_row_is_not_a_verdict(monkeypatch):
    monkeypatch.setattr(ex, "predict", _fake_predict(1.0))
    claim, f = _row("dimer11.steel_ptfe.speed_exp")
    row = decide(claim, f(Context(quick=False)))
    assert row.verdict == "not checkable" and "the fit's target" in row.reason
    assert math.isclose(row.computed, ex.FIT_TARGET, rel_tol=1e-3)
