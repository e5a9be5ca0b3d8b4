"""Streamed peaks (lwa.chain.stream): the measurement of a full record, during the run."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lwa.chain import (
    BeadKick,
    Record,
    StopAtBead,
    StreamPeaks,
    default_t_end,
    hertz_chain,
    nondimensional_chain,
    simulate,
)
from lwa.chain.stream import stream_first_peak
from lwa.measure.sensors import bead_peaks, first_peak, largest_sensor_force, reflection_time

#: The observer computes the sensor signals with the C library's pow, the full record's
#: measurement with numpy's (one unit in the last place apart in a few per cent of the
#: values): peak forces agree to a few ulp, peak times to ~1e-14 relative (measured:
#: <= 5e-15 and <= 2e-16 on these chains).
RTOL_TIME = 1e-13
RTOL_FORCE = 1e-14

CHAINS = {
    "monomer, wall, k=3/2": (lambda: hertz_chain("steel", beads=30, gravity=False), 1.0, {}),
    "dimer 1:1, wall, gravity, k=3/2": (
        lambda: hertz_chain("steel:ptfe", cell="1:1", beads=38),
        1.37,
        {},
    ),
    "dimer 2:1, wall, gravity, k=3/2": (
        lambda: hertz_chain("steel:ptfe", cell="2:1", beads=38),
        1.37,
        {},
    ),
    "dimer, wall, striker, k=2": (
        lambda: nondimensional_chain([1.0, 0.4], beads=50, k=2.0, striker_mass=2.0, wall=True),
        1.0,
        {},
    ),
    "dimer, no wall, k=2": (
        lambda: nondimensional_chain([1.0, 0.5], beads=60, k=2.0),
        BeadKick(1.0),
        {},
    ),
    "monomer, no wall, k=3/2": (
        lambda: nondimensional_chain([1.0], beads=60, k=1.5),
        BeadKick(1.0),
        {},
    ),
    "dimer, no wall, k=2, verlet, every 3rd step": (
        lambda: nondimensional_chain([1.0, 3.0], beads=40, k=2.0),
        BeadKick(1.0),
        {"method": "verlet", "every": 3, "energy_tolerance": 1e-5},
    ),
}


def _run(name, **extra):
    make, velocity, kw = CHAINS[name]
    kw = dict(kw)
    chain = make()
    t_end = 1.5 * default_t_end(chain, velocity)
    every = kw.pop("every", None)
    if every is not None:
        dt = simulate(chain, velocity, t_end=t_end * 1e-3, **kw).dt
        extra["record"] = Record(interval=every * dt)
    return simulate(
        chain, velocity, t_end=t_end, progress=False, observers=[StreamPeaks()], **kw, **extra
    )


@pytest.mark.parametrize("name", list(CHAINS))
def test_streamed_peaks_are_the_full_record_measurement(name):
    r = _run(name)
    s = r.streamed
    full = dataclasses.replace(r, streamed=None)  # the measurement of the record
    p = bead_peaks(full, interpolant="hermite")
    if r.chain.wall:
        assert math.isfinite(p.reflection_time)  # the window ends inside the record
    assert s.reflection_time == pytest.approx(reflection_time(full), rel=1e-15)
    assert s.largest_sensor_force == pytest.approx(largest_sensor_force(full), rel=RTOL_FORCE)
    assert s.overflowed.size == 0
    np.testing.assert_allclose(s.times, p.times, rtol=RTOL_TIME, atol=0)
    np.testing.assert_allclose(s.forces, p.forces, rtol=RTOL_FORCE, atol=0)
    # the same sample starts every refinement
    assert np.all(np.abs(r.t[s.index] - p.times) <= r.t[1])
    # the measurements use the streamed numbers
    q = bead_peaks(r)
    np.testing.assert_array_equal(q.times, s.times)
    assert reflection_time(r) == s.reflection_time


def test_stream_with_the_default_duration():
    """The default duration (extended during the run) with a fixed sample interval."""
    chain = hertz_chain("steel:ptfe", cell="1:1", beads=38)
    dt = simulate(chain, 1.37, t_end=1e-6, progress=False).dt
    r = simulate(
        chain, 1.37, progress=False, record=Record(interval=2 * dt), observers=[StreamPeaks()]
    )
    assert r.parameters["t_end_attempts"] >= 1 and r.parameters["record_thinned"] == 0
    p = bead_peaks(dataclasses.replace(r, streamed=None))
    assert math.isfinite(p.reflection_time)
    assert r.streamed.reflection_time == pytest.approx(p.reflection_time, rel=1e-15)
    np.testing.assert_allclose(r.streamed.times, p.times, rtol=RTOL_TIME, atol=0)
    np.testing.assert_allclose(r.streamed.forces, p.forces, rtol=RTOL_FORCE, atol=0)


def test_stream_leaves_the_trajectory_bitwise():
    make, velocity, _ = CHAINS["dimer 1:1, wall, gravity, k=3/2"]
    chain = make()
    a = simulate(chain, velocity, t_end=6e-4, progress=False)
    b = simulate(chain, velocity, t_end=6e-4, progress=False, observers=[StreamPeaks()])
    np.testing.assert_array_equal(a.u, b.u)
    np.testing.assert_array_equal(a.v, b.v)
    np.testing.assert_array_equal(a.energy, b.energy)
    assert a.streamed is None and b.streamed is not None


def test_record_beads_with_stream_gives_every_peak():
    make, velocity, _ = CHAINS["dimer 1:1, wall, gravity, k=3/2"]
    chain = make()
    t_end = 1.5 * default_t_end(chain, velocity)
    full = simulate(chain, velocity, t_end=t_end, progress=False, observers=[StreamPeaks()])
    few = simulate(
        chain,
        velocity,
        t_end=t_end,
        progress=False,
        record=Record(beads=[13, 24]),
        observers=[StreamPeaks()],
    )
    assert few.u.shape[1] < full.u.shape[1]
    p = bead_peaks(few)  # every bead, though only 13 and 24 were recorded
    np.testing.assert_array_equal(p.times, full.streamed.times)
    np.testing.assert_array_equal(p.forces, full.streamed.forces)
    with pytest.raises(ValueError, match="particle"):
        bead_peaks(few, interpolant="samples")  # the record cannot measure bead 1


def test_bad_stream_input():
    chain = hertz_chain("steel", beads=10, gravity=False)
    with pytest.raises(ValueError, match=r"StreamPeaks\(fraction='yes'\) is not allowed"):
        StreamPeaks("yes")
    with pytest.raises(TypeError, match=r"observers: 'yes' is not allowed"):
        simulate(chain, 1.0, t_end=1e-5, observers=["yes"])
    msg = r"StreamPeaks\(fraction=0.5\) with StopAtBead\(bead=5\) .* fixed sample grid"
    with pytest.raises(ValueError, match=msg):
        simulate(chain, 1.0, observers=[StopAtBead(5), StreamPeaks()])
    msg = r"with the default duration and Record\(interval=None\) .*give t_end"
    with pytest.raises(ValueError, match=msg):
        simulate(chain, 1.0, observers=[StreamPeaks()])
    r = simulate(chain, 1.0, t_end=5e-5, progress=False, observers=[StreamPeaks()])
    with pytest.raises(ValueError, match="bead 11 is outside the chain"):
        bead_peaks(r, [11])


@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.integers(-3, 6), min_size=2, max_size=40),
    st.sampled_from([0.5, 0.3, 1.0]),
)
def test_observer_state_machine_is_first_peak(values, fraction):
    """Plateaus, ties, maxima at either end, negative maxima: the observer of one signal
    picks the sample first_peak picks (when it keeps few enough candidates)."""
    y = np.array(values, float)
    dy = np.full(y.size, np.nan)  # no derivatives: the parabola around the sample
    got = stream_first_peak(1.0, y, dy, dy, fraction)
    t = np.arange(y.size, dtype=float)
    p = first_peak(t, y, fraction=fraction)
    if got is None:  # more than CANDIDATES records within the fraction of the maximum
        return
    assert (got[2], got[0], got[1]) == (p.index, p.time, p.value)


def test_observer_with_derivatives_and_overflow():
    t = np.arange(400) * 0.01
    y = np.exp(-((t - 2.0) ** 2)) + 0.3 * np.exp(-((t - 0.5) ** 2) / 0.01)
    dy = np.gradient(y, t)
    d2y = np.gradient(dy, t)
    tp, yp, i = stream_first_peak(0.01, y, dy, d2y)
    p = first_peak(t, y, dy=dy, d2y=d2y)
    assert (tp, yp, i) == (p.time, p.value, p.index)
    # a staircase of growing maxima, all within a factor 2: more than CANDIDATES live
    ramp = np.concatenate([[1.0 + 0.1 * q, 0.9] for q in range(8)])
    z = np.full(ramp.size, np.nan)
    assert stream_first_peak(1.0, ramp, z, z) is None


@pytest.mark.parametrize("name", ["dimer 1:1, wall, gravity, k=3/2", "dimer, no wall, k=2"])
def test_stream_signals_are_the_sensor_force_data(name):
    """The observer's signals: SimulationResult.sensor_force_data to round-off (C library
    pow/sqrt against numpy's power; measured: 1 ulp of the contact forces, rates equal,
    curvatures 2e-16 of their maximum where the pulse is), the same open contacts."""
    from lwa.chain.stream import StreamState, stream_signals

    make, velocity, kw = CHAINS[name]
    chain = make()
    t_end = 0.5 * default_t_end(chain, velocity)
    r = simulate(chain, velocity, t_end=t_end, progress=False)
    o = StreamState(chain, r.static.forces, float(r.t[1]))
    n = chain.n_beads
    z = np.empty((r.t.size, 3, n + 1))
    for i in range(r.t.size):
        stream_signals(r.u[i], r.v[i], o.masses, o.A, o.fext, o.k, o.kind, o.W, o.sw, o.zr, 0)
        z[i] = o.zr[0]
    eps = np.finfo(float).eps
    F, R = r.contact_forces, r.contact_force_rates
    big = r.largest_sensor_force
    reached = 0
    for j in range(1, n + 1):
        y, dy, d2y = r.sensor_force_data(j, derivatives=True)
        # y and dy: to the round-off of the two contacts' terms and of the static forces
        # subtracted from them (an open contact's term is 0, its static force is not)
        S = r.static.forces[j - 1] + r.static.forces[j]
        assert np.all(np.abs(z[:, 0, j - 1] - y) <= 4 * eps * (F[:, j - 1] + F[:, j] + S))
        assert np.all(np.abs(z[:, 1, j - 1] - dy) <= 4 * eps * (abs(R[:, j - 1]) + abs(R[:, j])))
        np.testing.assert_array_equal(np.isnan(z[:, 2, j - 1]), np.isnan(d2y))
        if np.max(y) > 1e-3 * big:  # where the pulse is (elsewhere the static loads cancel)
            reached += 1
            ok = np.isfinite(d2y)
            np.testing.assert_allclose(
                z[ok, 2, j - 1], d2y[ok], rtol=0, atol=1e-14 * np.max(np.abs(d2y[ok]))
            )
    assert reached >= n // 3
    wall = r.wall_force - r.static.forces[-1]
    assert np.all(np.abs(z[:, 0, n] - wall) <= 4 * eps * r.wall_force)


def test_streamed_peaks_are_saved(tmp_path):
    from lwa.chain.io import load_result

    chain = hertz_chain("steel", beads=12, gravity=False)
    r = simulate(
        chain,
        1.0,
        t_end=1e-4,
        progress=False,
        record=Record(beads=[4, 8]),
        observers=[StreamPeaks()],
    )
    r.save(tmp_path / "run.npz")
    back = load_result(tmp_path / "run.npz")
    for key in ("times", "forces", "index", "overflowed", "beads"):
        np.testing.assert_array_equal(getattr(back.streamed, key), getattr(r.streamed, key))
    for key in ("reflection_time", "largest_sensor_force", "fraction"):
        assert getattr(back.streamed, key) == getattr(r.streamed, key)
    np.testing.assert_array_equal(bead_peaks(back).times, r.streamed.times)
    r0 = simulate(chain, 1.0, t_end=1e-4, progress=False)
    r0.save(tmp_path / "plain.npz")
    assert load_result(tmp_path / "plain.npz").streamed is None


@settings(max_examples=300, deadline=None)
@given(
    st.integers(0, 5000),
    st.floats(0.1, 10.0),
    st.floats(0.0, 1.0),
    st.floats(0.0, 1.0),
    st.floats(1e-9, 1e-3),
)
def test_window_end_is_that_of_refine_peak(i, y1, a0, a2, h):
    """The stored window of a wall candidate: the samples t <= t_R, t_R the parabola's
    vertex through the samples i-1, i, i+1 (refine_peak), for local maxima at sample i."""
    from lwa.chain.stream import _window_end
    from lwa.measure.primitives import refine_peak

    y0, y2 = y1 * a0 * (1 - 1e-12), y1 * a2  # y1 > y0, y1 >= y2: a local maximum
    lo = max(i - 1, 0)
    t = np.arange(lo, i + 2) * h
    y = np.array([y0, y1, y2])[lo - i + 1 :]
    t_r = refine_peak(t, y, i - lo)[0]
    n = int(np.searchsorted(np.arange(i + 2) * h, t_r, side="right"))
    assert _window_end(i, y0, y1, y2, h) == (n if n <= i + 1 else -1)
