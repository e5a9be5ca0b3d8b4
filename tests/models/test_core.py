"""The registered model ``core``: first order about the nearest exact wave."""

import math

import numpy as np
import pytest

from lwa.cell import Cell
from lwa.exact.pulse_core import core_coefficients, first_order_pulse
from lwa.exact.radiation import antiresonance_tails
from lwa.models import get_model, model_names

K = 2.0


def test_registered_after_branch():
    names = model_names()
    assert "core" in names and names.index("core") == names.index("branch") + 1


def test_is_the_first_order_formula_in_both_labellings():
    m = get_model("core")
    p, q = m.predict(Cell((1.0, 0.4), K)), m.predict(Cell((1.0, 2.5), K))
    f = first_order_pulse(K, 0.4)
    assert p.fwhm_strain == q.fwhm_strain == f.fwhm_strain
    assert p.amplitude_constant == q.amplitude_constant == f.amplitude_constant
    assert p.extra["anchor"] == f.anchor and p.extra["d"] == pytest.approx(0.4 - f.anchor)
    for key in ("decay_per_100", "decay_first_order", "decay_overlap"):
        assert p.extra[key] == q.extra[key] > 0.0, key


@pytest.mark.parametrize("k", [2.0, 2.5])
def test_overlap_takes_the_contact_that_closes_on_each_side(k):
    """Above an anti-resonance (d > 0) the overlap d w_c is positive at the contact whose
    rear value is positive, below it at the other: the term is the formula of
    overlap_exponent with that contact alone, from the table's rear values."""
    from lwa.exact.pulse_core import core_decay

    e1 = antiresonance_tails(k)[0].epsilon
    c = core_coefficients(k, e1)
    assert c.rear_w_a < 0.0 < c.rear_w_b  # docs/pulse_models.md: -2.182, +2.007 at k = 2
    for d, w in ((+0.01, c.rear_w_b), (-0.01, c.rear_w_a)):
        r = core_decay(k, e1 + d)
        assert r.anchor == e1 and r.d == pytest.approx(d, abs=1e-12)
        x2 = 50.0 * (d * w) ** (k + 1) / (k + 1) / ((k + 1) * c.energy)
        assert r.overlap == pytest.approx(-math.expm1(-x2), rel=1e-12)
        x1 = -math.log1p(-r.first_order)
        assert r.decay_per_100 == pytest.approx(-math.expm1(-x1 - x2), rel=1e-12)


def test_exact_at_the_anchors():
    # at an anti-resonance given to 6 digits (d ~ 1e-6) and at the monomer the model is
    # the exact wave: the 1 % / 1 % target; measured within 1e-4 (the two solvers' grids)
    m, ex = get_model("core"), get_model("exact")
    e1 = antiresonance_tails(K)[0].epsilon
    for cell in (Cell((1.0, round(e1, 6)), K), Cell.monomer(K)):
        p, x = m.predict(cell), ex.predict(cell)
        assert p.fwhm_strain == pytest.approx(x.fwhm_strain, rel=3e-4)
        assert p.amplitude_constant == pytest.approx(x.amplitude_constant, rel=3e-4)
        assert p.extra["decay_per_100"] < 1e-8


def _rear_overlap_exponent(k, eps, d):
    """The overlap term recomputed from the first-order profile: the rear edge where the
    anchor's strain falls to REAR of its peak, found by interpolating xi against the
    strain on the falling side behind the peak."""
    from lwa.exact import pulse_core as pc

    r = pc.core_response(k, eps)
    ext, m, pad, n = pc._grid()
    P = 0.0
    for sign, w in ((1.0, r.w_a), (-1.0, r.w_b)):
        s = pc._anchor_profiles(k, eps, sign * ext)[pad : pad + n]
        i = int(np.argmax(np.where(np.abs(r.xi) <= pc.CORE, s, -np.inf)))
        j = i - int(np.argmax(s[i::-1] <= pc.REAR * s[i]))  # first point at the edge
        x_r = np.interp(pc.REAR * s[i], s[j : j + 2], r.xi[j : j + 2])
        P += max(d * float(np.interp(x_r, r.xi, w)), 0.0) ** (k + 1) / (k + 1)
    return 50.0 * P / ((k + 1) * r.energy)


@pytest.mark.slow
def test_decay_is_the_tail_velocities_and_overlap():
    t = antiresonance_tails(K)[0]
    p = get_model("core").predict(Cell((1.0, 0.3), K))
    d = 0.3 - t.epsilon
    assert p.extra["anchor"] == t.epsilon
    x1 = t.coefficient * d * d
    x2 = _rear_overlap_exponent(K, t.epsilon, d)
    assert x2 > 0.5 * x1  # at this d the overlap is not a small correction
    assert p.extra["decay_first_order"] == pytest.approx(-math.expm1(-x1), rel=1e-12)
    # rel 1e-6: the table's against a fresh solve (a fresh exact wave moves it by ~2e-9)
    assert p.extra["decay_overlap"] == pytest.approx(-math.expm1(-x2), rel=1e-6)
    assert p.extra["decay_per_100"] == pytest.approx(-math.expm1(-x1 - x2), rel=1e-6)
    # about the monomer: the tangent chain about the monomer's wave (its coefficient in
    # the table; the slow test below checks it against the tangent chain itself)
    from lwa.exact.pulse_core import tail_coefficient

    q = get_model("core").predict(Cell((1.0, 0.9), K))
    assert q.extra["anchor"] == 1.0
    c0 = tail_coefficient(K, 1.0)
    assert q.extra["decay_first_order"] == pytest.approx(-math.expm1(-c0 * 0.01), rel=1e-12)
    x2 = _rear_overlap_exponent(K, 1.0, -0.1)
    assert q.extra["decay_per_100"] == pytest.approx(-math.expm1(-c0 * 0.01 - x2), rel=1e-6)


def test_overlap_brings_the_monomer_rows_of_k_3_2_to_the_chain():
    """About the monomer at k = 3/2 the tail's velocities carry almost nothing (C_0 =
    0.0016); the overlap's contact energy is the prediction. Against the chain's decay
    stored for the docs (docs/figures/pulse_models_chain.json: 250 beads, lwa compare's
    measurement) at omega = 0.8-0.95: within the 30 % target, where the velocities alone
    are below 1 % of the chain."""
    import json
    from pathlib import Path

    rows = json.loads(
        (Path(__file__).parents[2] / "docs/figures/pulse_models_chain.json").read_text()
    )["1.5"]
    chain = {r["omega"]: r["decay_per_100"] for r in rows}
    for w in (0.8, 0.85, 0.9, 0.95):
        e = get_model("core").predict(Cell((1.0, w), 1.5)).extra
        assert e["anchor"] == 1.0
        assert e["decay_first_order"] < 0.01 * chain[w]
        assert e["decay_per_100"] == pytest.approx(chain[w], rel=0.3), w


@pytest.mark.slow
def test_monomer_tail_coefficient_is_the_monomer_tangent_chain():
    from lwa.exact.pulse_core import tail_coefficient
    from lwa.exact.radiation_monomer import monomer_tail_response

    assert tail_coefficient(K, 1.0) == pytest.approx(monomer_tail_response(K).coefficient, rel=1e-9)


def test_profile_has_the_predicted_peak_and_width():
    m = get_model("core")
    cell = Cell((1.0, 0.4), K)
    p = m.predict(cell)
    xi = np.linspace(-6.0, 6.0, 4801)
    Vs = 0.7
    y = m.profile(xi, cell, Vs)
    peak = p.amplitude_constant * Vs ** (2.0 / (K - 1.0))
    assert y.max() == pytest.approx(peak, rel=1e-3)
    above = xi[y >= y.max() / 2]
    assert above[-1] - above[0] == pytest.approx(p.fwhm_strain, abs=0.02)


def test_outside_its_scope():
    p = get_model("core").predict(Cell((1.0, 0.5, 0.25), K))
    assert not p.exists and "core model" in p.reason


def test_monomer_anchor_has_no_first_order():
    # omega and 1/omega are the same chain: the two kinds' derivatives cancel (table entry)
    c = core_coefficients(K, 1.0)
    assert abs(c.dfwhm) < 1e-4 and abs(c.damplitude) < 1e-4


def test_no_anchor_where_the_antiresonances_cannot_be_located(monkeypatch):
    # where lwa.exact.antiresonances fails (k = 1.05, 1.2 in practice: minutes) the model
    # says so at every dimer ratio and still has the monomer; theory_radiation reports no
    # source instead of failing
    from lwa.compare.damped import theory_radiation
    from lwa.exact import radiation

    def fail(k):
        raise radiation.NotLocated(f"the 4 largest anti-resonances could not be located at k={k:g}")

    monkeypatch.setattr(radiation, "antiresonance_epsilons", fail)
    monkeypatch.setattr(radiation, "antiresonance_tails", fail)
    k = 1.7654  # not cached by another test
    p = get_model("core").predict(Cell((1.0, 0.4), k))
    assert not p.exists and "could not be located at k=1.7654" in p.reason
    assert get_model("core").predict(Cell.monomer(k)).exists  # no tangent chain at d = 0
    from lwa.exact.cli import _first_order

    fo = _first_order(Cell((1.0, 0.4), k))  # lwa exact's block: no prediction, the reason
    assert fo["anchor"] is None and "could not be located" in fo["reason"]
    rate, source = theory_radiation(0.4, k)
    assert rate == 0.0 and source.startswith("none (") and "could not be located" in source
