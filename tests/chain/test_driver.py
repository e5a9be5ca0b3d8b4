"""The driver lwa.chain.simulate and its parts: excitations, Record, Refinement, observers."""

from __future__ import annotations

import numpy as np
import pytest

from lwa.chain import (
    BeadKick,
    Excitation,
    Observer,
    ProgressBar,
    Record,
    Refinement,
    StopAtBead,
    StreamPeaks,
    Striker,
    UntilReflection,
    estimate_peak_force,
    hertz_chain,
    nondimensional_chain,
    simulate,
)
from lwa.chain.simulate import arrival_estimate, auto_timestep, default_t_end, shortest_period
from lwa.chain.statics import contact_forces_numpy
from tests.support import DISSIPATIVE


def _steel(n=12, **kw):
    return hertz_chain("steel", beads=n, gravity=False, **kw)


def _dimer(n=60):
    return nondimensional_chain([1.0, 0.5], beads=n, k=1.5)


# --- excitations ---------------------------------------------------------------------


def test_striker_and_bead_kick_start_their_particle():
    ch = _steel()
    s = simulate(ch, Striker(1.5), t_end=2e-5)
    b = simulate(ch, BeadKick(0.5), t_end=2e-5)
    assert (s.kick, s.velocity, s.v[0, 0], s.v[0, 1]) == ("striker", 1.5, 1.5, 0.0)
    assert (b.kick, b.velocity, b.v[0, 0], b.v[0, 1]) == ("bead1", 0.5, 0.0, 0.5)
    np.testing.assert_array_equal(s.u[0], s.static.displacements)
    # a number is the striker's impact velocity: the same run
    f = simulate(ch, 1.5, t_end=2e-5)
    np.testing.assert_array_equal(f.u, s.u)
    assert f.parameters == s.parameters


def test_a_number_or_a_striker_is_refused_without_a_striker():
    ch = _dimer(10)
    with pytest.raises(ValueError, match=r"means Striker\(1.0\).*no striker; use BeadKick\(1.0\)"):
        simulate(ch, 1.0)
    msg = r"Striker\(velocity=1.0\) is not allowed.*BeadKick\(1.0\)"
    with pytest.raises(ValueError, match=msg):
        simulate(ch, Striker(1.0))
    with pytest.raises(ValueError, match="BeadKick"):
        default_t_end(ch, 1.0)


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), float("inf"), True, "1", None])
def test_excitation_velocity_is_validated(bad):
    for cls in (Striker, BeadKick):
        with pytest.raises(ValueError, match=rf"{cls.__name__}\(velocity=.*must be a finite"):
            cls(bad)
    with pytest.raises((ValueError, TypeError), match="excitation="):
        simulate(_steel(), bad)


def test_excitation_base_class_is_not_an_excitation():
    with pytest.raises(TypeError, match="base class"):
        Excitation(1.0)


def test_a_new_excitation_is_one_subclass():
    """The door the piston will use: a subclass naming its particle (here bead 2)."""
    from dataclasses import dataclass
    from typing import ClassVar

    @dataclass(frozen=True)
    class BeadTwoKick(Excitation):
        name: ClassVar[str] = "bead2"
        particle: ClassVar[int] = 2

    ch = nondimensional_chain([1.0, 0.5, 0.25], beads=30, k=1.5)
    r = simulate(ch, BeadTwoKick(1.0), t_end=20.0)
    assert r.kick == "bead2" and r.v[0].tolist().index(1.0) == 2
    assert r.energy_drift < 1e-8
    # the estimates use its particle: bead 2 hits bead 3 (masses 0.5 and 0.25)
    assert estimate_peak_force(ch, BeadTwoKick(1.0)) != estimate_peak_force(ch, BeadKick(1.0))


def test_estimates_take_the_excitation():
    ch = hertz_chain("steel:ptfe", cell="1:1", beads=20, striker="steel")
    for f in (estimate_peak_force, shortest_period, auto_timestep, default_t_end):
        assert f(ch, 1.0) == f(ch, Striker(1.0))
        assert f(ch, BeadKick(1.0)) != f(ch, Striker(1.0))  # steel-steel vs steel-PTFE
    assert arrival_estimate(ch, Striker(1.0), 10) < default_t_end(ch, Striker(1.0))


def test_old_keywords_are_gone():
    with pytest.raises(TypeError):
        simulate(_steel(), 1.0, kick="bead1")  # no alias
    with pytest.raises(TypeError):
        simulate(_steel(), velocity=1.0)


# --- Record and Refinement -----------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"interval": 0.0}, r"Record\(interval=0.0\) is not allowed"),
        ({"interval": float("nan")}, r"Record\(interval=nan\) is not allowed"),
        ({"beads": []}, r"Record\(beads=\[\]\) is not allowed"),
        ({"beads": [0, 3]}, r"Record\(beads=\[0, 3\]\) is not allowed.*>= 1"),
        ({"beads": [1.5]}, r"Record\(beads=\[1.5\]\)"),
        ({"velocities": "yes"}, r"Record\(velocities='yes'\) is not allowed; use True or False"),
        ({"max_bytes": 0}, r"Record\(max_bytes=0\) is not allowed; it must be > 0"),
    ],
)
def test_record_validates_itself(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Record(**kwargs)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"startup": 0}, r"Refinement\(startup=0\) is not allowed; use an integer >= 1"),
        ({"startup": 2.0}, r"Refinement\(startup=2.0\)"),
        ({"startup": True}, r"Refinement\(startup=True\)"),
        ({"events": 0}, r"Refinement\(events=0\) is not allowed"),
        ({"startup_periods": -1.0}, r"Refinement\(startup_periods=-1.0\) is not allowed"),
        ({"event_speed": -1e-3}, r"Refinement\(event_speed=-0.001\) is not allowed"),
    ],
)
def test_refinement_validates_itself(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Refinement(**kwargs)


def test_record_and_refinement_reach_the_run():
    ch = _steel(30)
    dt = auto_timestep(ch, 1.0)
    r = simulate(
        ch, 1.0, t_end=1e-4, dt=dt, record=Record(interval=3 * dt, beads=[10], velocities=False),
        refinement=Refinement(startup=4, events=2, event_speed=0.5),
    )  # fmt: skip
    assert r.v is None and r.particles.tolist() == [8, 9, 10, 11, 12, 29, 30]
    assert r.parameters["sample_interval_s"] == 3 * dt
    assert r.parameters["record_beads"] == [10]
    assert (r.parameters["startup_refinement"], r.parameters["event_refinement"]) == (4, 2)
    assert r.parameters["event_speed_m_per_s"] == 0.5
    with pytest.raises(TypeError, match=r"record=\{\} is not allowed; give a Record"):
        simulate(ch, 1.0, t_end=1e-5, record={})
    with pytest.raises(TypeError, match="give a Refinement"):
        simulate(ch, 1.0, t_end=1e-5, refinement=16)


# --- observers -----------------------------------------------------------------------


def test_stop_at_bead_stops_when_the_peak_reaches_the_bead():
    ch = _dimer(120)
    r = simulate(ch, BeadKick(1.0), record=Record(interval=0.5), observers=[StopAtBead(80)])
    assert r.stopped_early and r.parameters["stop_at_bead"] == 80
    F = contact_forces_numpy(r.u[-2:], ch.stiffness, ch.exponent) - r.static.forces
    assert np.argmax(F[1]) >= 80 > np.argmax(F[0])  # the first such sample
    free = simulate(ch, BeadKick(1.0), record=Record(interval=0.5), t_end=float(r.t[-1]) * 2)
    n = r.t.size
    np.testing.assert_array_equal(free.u[:n], r.u)  # the same trajectory up to the stop
    assert "t_end_attempts" not in r.parameters  # no UntilReflection with a stop


@pytest.mark.parametrize(
    "observers, record, message",
    [
        ([StopAtBead(13)], None, r"StopAtBead\(bead=13\) is outside the chain; allowed: 1..12"),
        (
            [StopAtBead(5)],
            Record(beads=[3]),
            r"StopAtBead\(bead=5\) is not allowed with Record\(beads=\(3,\)\)",
        ),
        ([StopAtBead(5), UntilReflection()], None, r"UntilReflection\(\) is not allowed with"),
        ([StopAtBead(5), StopAtBead(6)], None, "observers: two StopAtBead given; give one"),
        ([StreamPeaks(), StopAtBead(5)], None, r"StreamPeaks\(fraction=0.5\) with StopAtBead"),
        ([StreamPeaks()], None, "with the default duration and Record\\(interval=None\\)"),
    ],
)
def test_exclusions_are_checks(observers, record, message):
    with pytest.raises(ValueError, match=message):
        simulate(_steel(), 1.0, record=record, observers=observers)


def test_observer_arguments_are_validated():
    for bad in (0, -3, 2.5, True):
        with pytest.raises(ValueError, match=r"StopAtBead\(bead=.*use a bead 1..n"):
            StopAtBead(bad)
    for bad in (0.0, 1.5, "half"):
        with pytest.raises(ValueError, match=r"StreamPeaks\(fraction=.*\(0, 1\]"):
            StreamPeaks(bad)
    with pytest.raises(ValueError, match=r"ProgressBar\(show='yes'\)"):
        ProgressBar("yes")
    with pytest.raises(TypeError, match="observers: 3 is not allowed"):
        simulate(_steel(), 1.0, t_end=1e-5, observers=[3])


def test_record_beads_need_a_fixed_duration():
    with pytest.raises(ValueError, match=r"Record\(beads=\(3,\)\) is not allowed with the default"):
        simulate(_steel(), 1.0, record=Record(beads=[3]))


def test_stream_peaks_observes_without_touching_the_trajectory():
    ch = _steel(20)
    a = simulate(ch, 1.0, t_end=2e-4)
    b = simulate(ch, 1.0, t_end=2e-4, observers=[StreamPeaks()])
    np.testing.assert_array_equal(a.u, b.u)
    np.testing.assert_array_equal(a.energy, b.energy)
    assert a.streamed is None and b.parameters["stream_peaks"] is True
    assert b.streamed.times.shape == (20,) and np.isfinite(b.streamed.reflection_time)
    c = simulate(ch, 1.0, t_end=2e-4, observers=[StreamPeaks(0.8)])
    assert c.streamed.fraction == 0.8


def test_until_reflection_is_the_default_and_extends_a_given_t_end():
    ch = _steel(20)
    auto = simulate(ch, 1.0)
    assert auto.parameters["t_end_attempts"] >= 1 and auto.parameters["record_thinned"] == 0
    fixed = simulate(ch, 1.0, t_end=2e-5)
    assert "t_end_attempts" not in fixed.parameters and fixed.t[-1] < 2e-5 + fixed.t[1]
    # from a short t_end, extended until the wall force has peaked (the same integration)
    ext = simulate(ch, 1.0, t_end=2e-5, observers=[UntilReflection()])
    assert ext.parameters["t_end_attempts"] >= 2 and ext.t[-1] > 5 * 2e-5
    n = fixed.t.size
    np.testing.assert_array_equal(ext.u[:n], fixed.u)
    wall = ext.wall_force
    assert np.argmax(wall) < wall.size - 1  # the wall force peaked inside the record


def test_an_observer_serves_several_runs():
    ch = _steel(20)
    obs = UntilReflection()
    a = simulate(ch, 1.0, observers=[obs])
    b = simulate(ch, 1.0, observers=[obs])
    np.testing.assert_array_equal(a.u, b.u)
    assert a.parameters == {**b.parameters}


def test_observers_compare_by_their_settings():
    assert StopAtBead(3) == StopAtBead(3) and hash(StopAtBead(3)) == hash(StopAtBead(3))
    assert StopAtBead(3) != StopAtBead(4) and StreamPeaks() != StreamPeaks(0.4)
    assert repr(StopAtBead(3)) == "StopAtBead(bead=3)"


class _Watch(Observer):
    """Counts the blocks and stops at a given row (a stopping observer of one's own)."""

    stops = True

    def __init__(self, row=None):
        self.row = row

    def start(self, run):
        self._rows = []

    def block_size(self, run):
        return 7

    def after_block(self, run, first, last):
        self._rows.append((first, last))
        assert np.all(np.isfinite(run.out_u[first : last + 1]))
        if self.row is not None and first <= self.row <= last:
            return self.row
        return None

    def default_duration(self, run):
        return 50 * run.dt

    def finish(self, run, fields):
        fields["parameters"]["blocks"] = list(self._rows)


def test_an_observer_of_ones_own():
    ch = _steel(10)
    r = simulate(ch, 1.0, observers=[_Watch()])
    blocks = r.parameters["blocks"]
    # contiguous blocks of at most 7 samples from row 1 (the refined start ends a block)
    assert blocks[0][0] == 1 and blocks[-1][1] == r.t.size - 1
    assert all(b[0] == a[1] + 1 for a, b in zip(blocks, blocks[1:]))
    assert max(b - a + 1 for a, b in blocks) == 7
    assert not r.stopped_early and "t_end_attempts" not in r.parameters
    s = simulate(ch, 1.0, observers=[_Watch(row=20)])
    assert s.stopped_early and s.t.size == 21
    np.testing.assert_array_equal(s.u, r.u[:21])


def test_a_default_duration_is_needed_from_some_observer():
    class Stopper(Observer):
        stops = True

    with pytest.raises(ValueError, match="none of them gives a default duration; give t_end"):
        simulate(_steel(), 1.0, observers=[Stopper()])


def test_progress_bar(capsys):
    simulate(_steel(), 1.0, t_end=2e-5, observers=[ProgressBar()])
    assert "step" in capsys.readouterr().err
    simulate(_steel(), 1.0, t_end=2e-5, progress=False)
    assert capsys.readouterr().err == ""


@DISSIPATIVE  # tests.support: one xdist worker compiles the kernels
def test_damped_run_takes_the_same_excitations_and_refuses_observers():
    ch = _steel(10)
    r = simulate(ch, BeadKick(1.0), damping="viscoelastic:tau=1e-6", t_end=5e-5)
    assert r.kick == "bead1" and r.v[0, 1] == 1.0 and r.v[0, 0] == 0.0 and r.damped
    with pytest.raises(ValueError, match=r"observers=\[StopAtBead\(bead=3\)\] is not allowed"):
        simulate(ch, 1.0, damping="viscoelastic:tau=1e-6", observers=[StopAtBead(3)])
    with pytest.raises(ValueError, match=r"Record\(beads=\(3,\)\) is not allowed with damping"):
        simulate(ch, 1.0, drag=0.1, t_end=1e-5, record=Record(beads=[3]))
