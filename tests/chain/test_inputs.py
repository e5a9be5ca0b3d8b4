"""Input validation, I/O and CLI of lwa.chain."""

import argparse
import json

import numpy as np
import pytest

from lwa.chain import Material, StopAtBead, hertz_chain, nondimensional_chain, simulate
from lwa.chain.io import load_metadata, load_result
from lwa.cli import main as lwa_main
from lwa.cli.simulate import add_parsers
from lwa.measure.sensors import summarize


def main(argv):
    return lwa_main(["simulate", *argv])


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(materials="steel:unobtainium", beads=5), "materials='unobtainium'"),
        (dict(materials="steel", beads=0), "beads=0"),
        (dict(materials="steel", beads=-3), "beads=-3"),
        (dict(materials="steel:ptfe", cell="1:1:1", beads=5), "cell='1:1:1'"),
        (dict(materials="steel:ptfe", cell="a:b", beads=5), "cell='a:b'"),
        (dict(materials="steel", beads=5, striker="cheese"), "striker='cheese'"),
        (dict(materials="steel", beads=5, precompression=-1.0), "precompression"),
        (dict(materials="steel", beads=5, wall=False, precompression=1.0), "requires a wall"),
    ],
)
def test_bad_chain_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        hertz_chain(**kwargs)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(masses=[1, 0.5], beads=10, k=1.0), "k=1.0"),
        (dict(masses=[1, 0.5], beads=10, k=0.5), "k=0.5"),
        (dict(masses=[1, -0.5], beads=10), "masses"),
        (dict(masses=[1, 0.0], beads=10), "masses"),
        (dict(masses=[1, 0.5], beads=0), "beads=0"),
    ],
)
def test_bad_nondimensional_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        nondimensional_chain(**kwargs)


def test_bad_material_and_run_input():
    with pytest.raises(ValueError, match="mass"):
        Material("x", mass=-1.0, youngs_modulus=1e9, poisson_ratio=0.3)
    ch = hertz_chain("steel", beads=5)
    for v in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="velocity"):
            simulate(ch, v)
    with pytest.raises(ValueError, match="method='rk4'"):
        simulate(ch, 1.0, method="rk4")
    with pytest.raises(ValueError, match=r"StopAtBead\(bead=9\) is outside the chain"):
        simulate(ch, 1.0, observers=[StopAtBead(9)])
    r = simulate(ch, 1.0)
    with pytest.raises(ValueError, match="outside the chain"):
        r.sensor_force(6)
    with pytest.raises(ValueError, match="outside the chain"):
        summarize(r, [2, 7])
    with pytest.raises(ValueError, match="j1 < j2"):
        summarize(r, [4, 2])


def test_user_material_by_density():
    m = Material.from_density("alu", 2700.0, 70e9, 0.33)
    ch = hertz_chain([m, "steel"], beads=4)
    assert ch.names[1] == "alu"
    assert ch.masses[1] == pytest.approx(2700.0 * 4 / 3 * np.pi * (2.38e-3) ** 3)


def test_save_and_load(tmp_path):
    r = simulate(hertz_chain("steel:ptfe", beads=8), 1.0)
    path = tmp_path / "run.npz"
    r.save(path)
    meta = load_metadata(path)
    assert meta["chain"]["names"][1:3] == ["steel", "ptfe"]
    assert meta["velocity_m_per_s"] == 1.0 and "version" in meta
    back = load_result(path)
    np.testing.assert_array_equal(back.u, r.u)
    np.testing.assert_array_equal(back.sensor_force(3), r.sensor_force(3))


def test_cli_json_and_figures(tmp_path, capsys):
    out = tmp_path / "run.npz"
    rc = main(
        [
            "--materials",
            "steel:ptfe",
            "--cell",
            "1:1",
            "--beads",
            "38",
            "--striker",
            "steel",
            "--velocity",
            "1.37",
            "--sensors",
            "13,24",
            "--format",
            "json",
            "-o",
            str(out),
            "--plot",
            str(tmp_path / "f.png"),
            "--spacetime",
            str(tmp_path / "st.png"),
        ]
    )
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("speed_m_per_s", "fwhm_beads", "peak_force_N", "energy_drift", "n_steps", "dt"):
        assert key in d
    assert len(d["peak_force_N"]) == 2 and d["energy_drift"] < 1e-8
    assert 155 < d["speed_m_per_s"] < 180
    assert out.exists() and (tmp_path / "f.png").stat().st_size > 1000
    assert (tmp_path / "st.png").stat().st_size > 1000


def test_cli_nondimensional_text(capsys):
    rc = main(
        [
            "--k",
            "2",
            "--masses",
            "1,0.5",
            "--beads",
            "60",
            "--velocity",
            "1",
            "--no-wall",
            "--sensors",
            "10,30",
            "--stop-at-bead",
            "40",
        ]
    )
    assert rc == 0
    text = capsys.readouterr().out
    argv = ["--k", "2", "--masses", "1,0.5", "--beads", "60", "--velocity", "1", "--no-wall"]
    assert main([*argv, "--sensors", "10,30", "--stop-at-bead", "40", "--format", "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    # the text prints the numbers of the JSON summary, in the non-dimensional units
    assert f"speed       : {d['speed_m_per_s']:.4g} D per time unit" in text
    assert f"peak dynamic force {d['peak_force_N'][0]:.4g} (non-dimensional force)" in text
    assert 0.7 < d["speed_m_per_s"] < 0.85  # measured 0.7673 D per time unit


def test_add_parser_registers_simulate(capsys):
    parser = argparse.ArgumentParser(prog="lwa")
    add_parsers(parser.add_subparsers(dest="command"))
    args = parser.parse_args(
        ["simulate", "--beads", "10", "--velocity", "1", "--format", "json", "--no-gravity"]
    )
    assert args.func(args) == 0
    assert "speed_m_per_s" in json.loads(capsys.readouterr().out)


def test_cli_drop_height(capsys):
    """--height h gives the impact velocity sqrt(2 g h); --velocity and --height exclude."""
    from lwa.chain import drop_velocity

    assert drop_velocity(0.04) == pytest.approx(0.8857, abs=1e-4)  # caption: 0.89 m/s
    argv = ["--materials", "steel", "--beads", "12", "--no-gravity", "--format", "json"]
    assert main([*argv, "--height", "0.095"]) == 0
    by_height = json.loads(capsys.readouterr().out)
    assert main([*argv, "--velocity", str(drop_velocity(0.095))]) == 0
    by_velocity = json.loads(capsys.readouterr().out)
    assert by_height["speed_m_per_s"] == pytest.approx(by_velocity["speed_m_per_s"], rel=1e-12)
    with pytest.raises(ValueError, match="height=-1"):
        drop_velocity(-1)
