"""The damped pulse against the adiabatic attenuation law (lwa.compare.damped)."""

import json

import numpy as np
import pytest

from lwa.compare.damped import compare_damped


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
