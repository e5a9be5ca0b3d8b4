"""The damped pulse against the adiabatic attenuation law (lwa.compare.damped)."""

import json

import numpy as np
import pytest

from lwa.compare.damped import compare_damped, radiation_from_peaks, theory_radiation
from tests.support import DISSIPATIVE

pytestmark = DISSIPATIVE  # tests.support: one xdist worker compiles the kernels


@pytest.fixture(scope="module")
def monomer():
    return compare_damped(1.0, 1.5, "viscoelastic:tau=0.005", beads=100, after=(30, 70))


def test_monomer_weak_damping_within_five_percent(monomer):
    """The project's target for the weakly damped monomer at k = 3/2: the law within 5 %
    of the chain at every compared bead (measured -0.3 % and -0.8 % after 50 and 130
    beads on 170 beads)."""
    assert monomer.wave == "exact monomer"
    assert monomer.predicted[0] == pytest.approx(monomer.simulated[0], rel=1e-12)  # its start
    assert 0.1 < monomer.fall < 0.5  # weak damping: at most half lost, but measurable
    assert all(abs(e) < 0.05 for e in monomer.errors), monomer.errors
    assert monomer.energy_drift < 1e-8
    assert 0 < monomer.dissipated_fraction < 1


def test_data_behind_the_plot(monomer):
    import matplotlib

    matplotlib.use("Agg")
    ax = monomer.plot()
    x, y = ax.lines[0].get_data()
    np.testing.assert_array_equal(x, monomer.curve["beads"])
    np.testing.assert_array_equal(y, monomer.curve["force"])
    lx, ly = ax.lines[-1].get_data()
    np.testing.assert_array_equal(lx, monomer.curve["law_beads"])
    np.testing.assert_allclose(ly[np.isin(lx, monomer.beads)], monomer.predicted, rtol=1e-12)
    d = json.loads(json.dumps(monomer.to_dict()))
    assert d["errors"] == monomer.errors


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"damping": "elastic"}, "is elastic"),
        ({"damping": "viscoelastic:tau.steel=2e-3"}, "per-material"),
        ({"after": (30, 10)}, "after="),
        ({"beads": 50}, "must reach bead 60"),
        ({"start": 2}, "start=2"),
        ({"wave": "nope"}, "wave='nope'"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, message):
    args = {"damping": "viscoelastic:tau=0.005", "beads": 100, "after": (30,)}
    args.update(kwargs)
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(".", r"\.")):
        compare_damped(1.0, 1.5, **args)


def test_radiation_from_peaks_reads_the_strain_decay():
    k = 1.5
    b = np.arange(20, 151, 2)
    f = 0.4 * (1 - 0.03) ** (k * (b - 20) / 100)
    assert radiation_from_peaks(b, f, k) == pytest.approx(0.03, rel=1e-10)
    assert radiation_from_peaks(b, np.full(b.shape, 0.4), k) == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="same length"):
        radiation_from_peaks(b, f[:-1], k)


def test_theory_radiation_by_regime():
    from lwa.exact.radiation import radiation_rate

    assert theory_radiation(1.0, 1.5) == (0.0, "exact wave (no radiation)")
    # extended regime, nearest exact wave the monomer's: the core model's decay about it
    from lwa.exact.pulse_core import core_decay

    rad, source = theory_radiation(0.9, 1.5)
    assert rad == core_decay(1.5, 0.9).decay_per_100 and "monomer" in source
    assert 0.02 < rad < 0.03  # the undamped chain loses 2.83 % per 100 beads
    assert theory_radiation(1 / 0.9, 1.5)[0] == rad
    rad, source = theory_radiation(0.6, 1.5)  # extended, nearer to eps_1 than to 1
    assert rad == 0.0 and "extended regime" in source
    rad, source = theory_radiation(0.4, 1.5)  # light bead slaved: about eps_1
    assert rad == radiation_rate(1.5, 0.4).decay_per_100 and "0.342846" in source
    assert 0.02 < rad < 0.05  # the undamped chain loses 3.8 % per 100 beads


def test_theory_radiation_solves_no_anchor_it_does_not_use(monkeypatch):
    # nearer to eps_1 than to the monomer in the extended regime: decided from the
    # anchors' positions, before any anchor's wave or tangent chain is solved
    from lwa.exact import pulse_core

    def solve(*args):
        raise AssertionError("an anchor was solved")

    for name in ("core_decay", "core_coefficients", "tail_coefficient"):
        monkeypatch.setattr(pulse_core, name, solve)
    assert theory_radiation(0.6, 1.5)[0] == 0.0


@pytest.mark.slow
def test_dimer_near_the_monomer_within_ten_percent():
    """The project's target for settled 1:1 dimers: the law within 10 % at every compared
    bead. omega = 0.9 (the elastic pulse loses 2.8 % of its amplitude per 100 beads),
    tau = 0.005, 170 beads: with the long-wave arch the law was +3.8 % / +10.0 % off; with
    the branch model's extended wave and no radiation +1.8 % / +4.7 %; with the core
    model's radiation about the monomer (pure theory, 2.27 % per 100 beads) measured
    +0.10 % / +0.28 %; with the undamped chain's radiation added (a hybrid) -0.3 % /
    -0.8 %."""
    c = compare_damped(0.9, 1.5, "viscoelastic:tau=0.005", beads=170)
    assert c.wave == "branch extended" and "monomer" in c.radiation
    assert 0.02 < c.radiation_per_100 < 0.025
    assert all(abs(e) < 0.01 for e in c.errors), c.errors
    n = compare_damped(0.9, 1.5, "viscoelastic:tau=0.005", beads=170, radiation="none")
    assert all(0 < e < 0.10 for e in n.errors), n.errors
    h = compare_damped(0.9, 1.5, "viscoelastic:tau=0.005", beads=170, radiation="chain")
    assert h.radiation == "undamped chain (measured)"
    assert 0.02 < h.radiation_per_100 < 0.04
    assert all(abs(e) < 0.02 for e in h.errors), h.errors
