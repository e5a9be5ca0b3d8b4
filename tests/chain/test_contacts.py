"""Contact laws: the registry, the parser of LAW:PARAM=VALUE and its refusals, the mixing
rule, and the refusals of simulate / lwa simulate with a dissipative law."""

from __future__ import annotations

import numpy as np
import pytest

from lwa.chain import Record, StopAtBead, StreamPeaks, hertz_chain, simulate
from lwa.chain.contacts import CONTACT_LAWS, parse_contact_law, restitution_beta
from tests.support import DISSIPATIVE

pytestmark = DISSIPATIVE  # tests.support: one xdist worker compiles the kernels


def test_registry_and_parse():
    assert {"elastic", "viscoelastic", "dashpot", "hunt-crossley", "power", "restitution"} <= set(
        CONTACT_LAWS
    )
    law = parse_contact_law("power:gamma=5,alpha=1.75")
    assert law.params == {"gamma": 5.0, "alpha": 1.75}
    assert str(parse_contact_law("viscoelastic:tau=1e-6,tau.ptfe=5e-6")) == (
        "viscoelastic:tau=1e-06,tau.ptfe=5e-06"
    )
    assert parse_contact_law("elastic").elastic


@pytest.mark.parametrize(
    "text, message",
    [
        ("viscous:tau=1", "contact law 'viscous' is not allowed; choose one of"),
        ("viscoelastic:tau=__import__('os')", "is not allowed; give a decimal number"),
        ("viscoelastic:tau=1/2", "tau='1/2' is not allowed; give a decimal number"),
        ("viscoelastic:tau=-1e-6", "tau=-1e-06 is not allowed; it must be >= 0 (s)"),
        ("viscoelastic:tau=inf", "tau='inf' is not allowed"),
        ("viscoelastic", "parameter 'tau' is missing"),
        ("viscoelastic:gamma=1", "parameter 'gamma' is not allowed; allowed: tau"),
        ("viscoelastic:tau=1,tau=2", "parameter 'tau' is given twice"),
        ("viscoelastic:tau", "'tau' is not allowed; give PARAM=VALUE"),
        ("dashpot:gamma=-0.1", "gamma=-0.1 is not allowed; it must be >= 0 (kg/s)"),
        ("restitution:e=1.5", "e=1.5 is not allowed; it must be > 0 and <= 1 (1)"),
        ("restitution:e=0", "e=0 is not allowed; it must be > 0"),
        ("power:gamma=1", "parameter 'alpha' is missing"),
        ("power:gamma=1,alpha=0", "alpha=0 is not allowed; it must be > 0 and <= 4"),
        ("power:gamma=1,alpha=1.75,alpha.steel=2", "per-material 'alpha' is not allowed"),
        ("", "give LAW:PARAM=VALUE"),
    ],
)
def test_parse_refusals(text, message):
    with pytest.raises(ValueError) as e:
        parse_contact_law(text)
    assert message in str(e.value)


def test_per_material_harmonic_mean():
    ch = hertz_chain("steel:ptfe", beads=4)
    law = parse_contact_law("viscoelastic:tau=1e-6,tau.ptfe=3e-6")
    p1, _, _ = law.contact_parameters(ch, 1.0)
    # contacts: striker-steel, steel-ptfe, ptfe-steel, steel-ptfe, ptfe-wall(steel)
    h = 2 * 1e-6 * 3e-6 / 4e-6
    assert np.allclose(p1, [1e-6, h, h, h, h])
    with pytest.raises(ValueError, match="tau.glass names no material of the chain"):
        parse_contact_law("viscoelastic:tau=1e-6,tau.glass=1e-6").contact_parameters(ch, 1.0)


def test_restitution_beta_monotone():
    b = [restitution_beta(e, 1.5) for e in (0.95, 0.9, 0.5)]
    assert restitution_beta(1.0, 1.5) == 0.0 and 0 < b[0] < b[1] < b[2]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"drag": -1.0}, "drag=-1.0 is not allowed; the drag coefficient must be >= 0 (kg/s)"),
        ({"method": "verlet"}, "method='verlet' is not allowed with a dissipative law"),
        (
            {"observers": [StopAtBead(3)]},
            "observers=[StopAtBead(bead=3)] is not allowed with damping=",
        ),
        (
            {"observers": [StreamPeaks()], "t_end": 1e-5},
            "observers=[StreamPeaks(fraction=0.5)] is not allowed with damping=",
        ),
        (
            {"record": Record(beads=[2]), "t_end": 1e-5},
            "Record(beads=(2,)) is not allowed with damping=",
        ),
    ],
)
def test_simulate_refusals(kwargs, message):
    ch = hertz_chain("steel", beads=5)
    kw = {"damping": "dashpot:gamma=1", **kwargs}
    with pytest.raises(ValueError) as e:
        simulate(ch, 1.0, **kw)
    assert message in str(e.value)


def test_cli_damping(capsys):
    import json

    from lwa.cli.command import main

    code = main(
        ["simulate", "--materials", "steel", "--beads", "20", "--velocity", "1", "--no-gravity",
         "--no-wall", "--t-end", "1.5e-4", "--sensors", "5,12", "--damping",
         "viscoelastic:tau=1e-7", "--format", "json", "--no-progress",
         "--dissipated-per-contact"]
    )  # fmt: skip
    out = json.loads(capsys.readouterr().out)
    assert code == 0
    assert out["contact_law"]["law"] == "viscoelastic"
    assert 0 < out["dissipated_fraction"] < 1 and out["dissipated_J"] > 0
    assert (
        abs(sum(out["dissipated_per_contact_J"]) - out["dissipated_J"]) < 1e-9 * out["dissipated_J"]
    )
    assert out["energy_drift"] < 1e-8
    code = main(["simulate", "--beads", "5", "--velocity", "1", "--damping", "dashpot:gamma=x"])
    assert code == 2
    assert "gamma='x' is not allowed" in capsys.readouterr().err
