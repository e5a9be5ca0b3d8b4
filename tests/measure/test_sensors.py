"""Measurement functions on synthetic signals with known answers."""

from types import SimpleNamespace

import numpy as np
import pytest

from lwa.chain import BeadKick, Record, hertz_chain
from lwa.measure.sensors import (
    bead_peaks,
    first_peak,
    refine_peak,
    spatial_fwhm,
    summarize,
    temporal_fwhm,
    time_of_flight_speed,
)


def test_refine_peak_parabola_exact():
    t = np.linspace(0, 1, 11)
    y = 3.0 - 5.0 * (t - 0.537) ** 2
    tp, yp = refine_peak(t, y, int(np.argmax(y)))
    assert tp == pytest.approx(0.537, abs=1e-12) and yp == pytest.approx(3.0, abs=1e-12)


def test_first_peak_skips_small_precursor_and_later_larger():
    t = np.linspace(0, 10, 2001)
    y = 0.2 * np.exp(-((t - 1) ** 2) / 0.01) + np.exp(-((t - 4) ** 2) / 0.1)
    y += 2.0 * np.exp(-((t - 8) ** 2) / 0.1)
    p = first_peak(t, y, t_max=6.0)
    assert p.time == pytest.approx(4.0, abs=1e-6)
    assert p.value == pytest.approx(1.0, rel=1e-5)


def test_temporal_fwhm_sech2_and_cos4():
    t = np.linspace(-6, 6, 4001)
    tau = 0.7
    assert temporal_fwhm(t, np.cosh(t / tau) ** -2) == pytest.approx(
        2 * tau * np.arccosh(np.sqrt(2)), rel=1e-5
    )
    L = 1.3
    y = np.where(np.abs(t) < L * np.pi / 2, np.cos(t / L) ** 4, 0.0)
    assert temporal_fwhm(t, y) == pytest.approx(2 * L * np.arccos(2**-0.25), rel=1e-5)


def test_spatial_fwhm_interpolated():
    x = np.arange(0, 60.0)
    w = 3.0
    prof = np.cosh((x - 30.4) / w) ** -2
    exact = 2 * w * np.arccosh(np.sqrt(2))
    assert spatial_fwhm(prof) == pytest.approx(exact, abs=0.01)  # cubic spline
    # linear interpolation on a unit grid: accurate to a few percent of a bead
    assert spatial_fwhm(prof, interpolation="linear") == pytest.approx(exact, abs=0.05)
    # a pulse 2 beads wide (like the solitary waves): accurate when its peak sits on a
    # bead, overestimated by up to ~0.25 bead when the peak is midway (documented)
    w2 = 1.0 / np.arccosh(np.sqrt(2))
    got = np.array([spatial_fwhm(np.cosh((x - x0) / w2) ** -2) for x0 in np.linspace(30, 31, 7)])
    assert abs(got[0] - 2.0) < 0.01 and abs(got[-1] - 2.0) < 0.01
    assert np.all(got >= 2.0 - 0.01) and np.all(got < 2.3)
    fine = np.linspace(0, 60, 6001)
    assert spatial_fwhm(np.cosh((fine - 30.4) / w) ** -2, fine) == pytest.approx(
        2 * w * np.arccosh(np.sqrt(2)), rel=1e-5
    )


class _FakeResult:
    """A travelling sech^2 pulse F_m(j, t) = F0 sech^2((t - t0 - j d / c) / tau), no wall."""

    def __init__(self, n=30, c=150.0, tau=4e-5, F0=5.0):
        self.chain = hertz_chain("steel", beads=n, wall=False, gravity=False)
        self.t = np.linspace(0, 1.2 * n * 4.76e-3 / c, 20001)
        self.c, self.tau, self.F0 = c, tau, F0
        self.static = SimpleNamespace(forces=np.zeros(n + 1))
        self.energy_drift, self.n_steps, self.dt, self.method = 0.0, 1, 1.0, "fake"

    def sensor_force(self, j, dynamic=True):
        arg = (self.t - 1e-4 - j * 4.76e-3 / self.c) / self.tau
        return self.F0 / np.cosh(arg) ** 2

    def sensor_forces(self, beads=None, dynamic=True):
        beads = range(1, self.chain.n_beads + 1) if beads is None else beads
        return np.stack([self.sensor_force(j) for j in beads], axis=1)

    def sensor_forces_at(self, time, dynamic=True, interpolate=True):
        i = int(np.argmin(np.abs(self.t - time)))
        return self.sensor_forces()[i]


def test_speed_and_fwhm_on_synthetic_pulse():
    r = _FakeResult()
    assert time_of_flight_speed(r, 5, 25) == pytest.approx(150.0, rel=1e-7)
    p = bead_peaks(r, [5, 25])
    np.testing.assert_allclose(p.forces, 5.0, rtol=1e-7)
    s = summarize(r, [5, 25])
    fwhm_t = 2 * r.tau * np.arccosh(np.sqrt(2))
    assert s.fwhm_time_s == pytest.approx([fwhm_t, fwhm_t], rel=1e-5)
    assert s.fwhm_beads_mean == pytest.approx(fwhm_t * 150.0 / 4.76e-3, rel=1e-5)
    # spatial width at an instant equals the temporal width times c / d (up to the grid)
    assert s.spatial_fwhm_beads == pytest.approx(fwhm_t * 150.0 / 4.76e-3, abs=0.03)


def test_peak_table_uniform_chain():
    """Per-bead table on the uniform steel chain: steady FWHM ~2.1 beads, ~700 m/s."""
    from lwa.chain import hertz_chain, simulate
    from lwa.measure.sensors import peak_table

    r = simulate(hertz_chain("steel", beads=38, gravity=False), 1.37)
    tab = peak_table(r, range(10, 31))
    assert list(tab["beads"]) == list(range(10, 31))
    # measured: FWHM 2.069 beads and 697.4 m/s (paper: "2.06 beads", "almost 700 m/s")
    assert np.nanmean(tab["fwhm_beads"]) == pytest.approx(2.07, abs=0.03)
    assert np.nanmean(tab["speed"]) == pytest.approx(697, rel=0.01)
    assert np.all(np.diff(tab["time"]) > 0)


# -- records of the sensors only, and the capped automatic record ---------------------------


def test_record_beads_holds_the_full_records_columns():
    """simulate(record=Record(beads=...)) records bitwise the columns a full record holds, and
    the sensor measurements at those beads are the full record's."""
    from lwa.chain import simulate
    from lwa.chain.record import sensor_particles

    ch = hertz_chain("steel:ptfe", "1:1", 38, striker="steel")
    full = simulate(ch, 1.37, t_end=2e-3)
    part = simulate(ch, 1.37, t_end=2e-3, record=Record(beads=[13, 24]))
    cols = sensor_particles([13, 24], 38)
    assert (
        part.particles.tolist() == cols.tolist() == [11, 12, 13, 14, 15, 22, 23, 24, 25, 26, 37, 38]
    )
    assert part.u.shape == (full.u.shape[0], cols.size)
    np.testing.assert_array_equal(part.u, full.u[:, cols])
    np.testing.assert_array_equal(part.v, full.v[:, cols])
    np.testing.assert_array_equal(part.energy, full.energy)
    a, b = summarize(full, [13, 24]), summarize(part, [13, 24])
    assert (a.speed_m_per_s, a.peak_force_N, a.fwhm_time_s, a.reflection_time_s) == (
        b.speed_m_per_s,
        b.peak_force_N,
        b.fwhm_time_s,
        b.reflection_time_s,
    )
    assert np.isnan(b.spatial_fwhm_beads) and np.isfinite(a.spatial_fwhm_beads)
    np.testing.assert_array_equal(part.wall_force, full.wall_force)
    assert part.recorded_beads.tolist() == [13, 24]
    with pytest.raises(ValueError, match="particle 2 was not recorded"):
        part.sensor_force(2)
    with pytest.raises(ValueError, match="contact_forces needs every particle"):
        part.contact_forces  # noqa: B018


def test_record_beads_save_load_and_bad_input(tmp_path):
    from lwa.chain import simulate
    from lwa.chain.io import load_result

    ch = hertz_chain("steel", beads=12, gravity=False)
    r = simulate(ch, 1.0, t_end=5e-5, record=Record(beads=[6]))
    path = tmp_path / "r.npz"
    r.save(path)
    back = load_result(path)
    assert back.particles.tolist() == r.particles.tolist() == [4, 5, 6, 7, 8, 11, 12]
    np.testing.assert_array_equal(back.sensor_force(6), r.sensor_force(6))
    with pytest.raises(ValueError, match=r"Record\(beads=\(6,\)\) is not allowed with the default"):
        simulate(ch, 1.0, record=Record(beads=[6]))
    with pytest.raises(ValueError, match="bead 13 is outside the chain"):
        simulate(ch, 1.0, t_end=1e-5, record=Record(beads=[13]))
    with pytest.raises(ValueError, match=r"Record\(beads=\[\]\) is not allowed"):
        Record(beads=[])


def test_automatic_record_stays_within_its_cap(monkeypatch):
    """When the default duration extends a run, the automatic record is thinned so that
    the cap holds; the measurements (Hermite) are those of an every-step record."""
    import importlib

    sim = importlib.import_module("lwa.chain.simulate")  # the module, not the function

    ch = hertz_chain("steel:ptfe", "1:1", 38, striker="steel")
    ref = sim.simulate(ch, 1.37)  # ~7900 samples x 39: under the default cap
    assert ref.parameters["record_thinned"] == 0 and ref.parameters["sample_interval_s"] == ref.dt
    monkeypatch.setattr(sim, "_MAX_RECORD", 39 * 2000)
    r = sim.simulate(ch, 1.37)
    assert r.parameters["t_end_attempts"] >= 2 and r.parameters["record_thinned"] >= 1
    assert r.u.shape[0] <= 2001
    every = round(r.parameters["sample_interval_s"] / r.dt)
    assert every % 2 ** r.parameters["record_thinned"] == 0  # the reference: every step
    # the same time grid as the reference's samples, and the same duration
    np.testing.assert_allclose(r.t, ref.t[::every][: r.t.size], rtol=1e-12)
    assert r.t[-1] == pytest.approx(ref.t[-1], rel=1e-12)
    a, b = summarize(ref, [13, 24]), summarize(r, [13, 24])
    assert b.speed_m_per_s == pytest.approx(a.speed_m_per_s, rel=1e-8)
    np.testing.assert_allclose(b.peak_force_N, a.peak_force_N, rtol=1e-8)
    np.testing.assert_allclose(b.fwhm_time_s, a.fwhm_time_s, rtol=1e-7)


def _spatial_fwhm_scipy(y, x):
    """The SciPy search spatial_fwhm replaced (CubicSpline, bounded Brent, brentq)."""
    from scipy.interpolate import CubicSpline
    from scipy.optimize import brentq, minimize_scalar

    from lwa.measure.primitives import level_bracket

    i = int(np.argmax(y))
    cs = CubicSpline(x, y)
    opt = minimize_scalar(
        lambda z: -cs(z),
        bounds=(x[max(i - 1, 0)], x[min(i + 1, y.size - 1)]),
        method="bounded",
        options={"xatol": 1e-10},
    )
    xm, half = float(opt.x), -0.5 * float(opt.fun)
    br = level_bracket(y, i, half)
    if br is None:
        return np.nan
    lo, hi = br
    f = lambda z: float(cs(z)) - half  # noqa: E731
    xl = brentq(f, x[lo], min(x[lo + 1], xm), xtol=1e-12)
    xr = brentq(f, max(x[hi - 1], xm), x[hi], xtol=1e-12)
    return xr - xl


#: spatial_fwhm against the SciPy search on the whole profile (beads): the bounded Brent
#: search stops within 1e-10 + 1.5e-8 |x| of the maximum (its value is off by O(that^2)),
#: brentq at 1e-12 in the crossings; largest difference seen 5e-10 bead at 1000 beads.
SPATIAL_TOL = 1e-9


@pytest.mark.parametrize("n", [12, 60, 1000])
def test_spatial_fwhm_matches_the_scipy_spline(n):
    rng = np.random.default_rng(n)
    x = np.arange(1, n + 1, dtype=float)
    for x0 in np.linspace(0.3 * n, 0.3 * n + 1, 5):
        w = rng.uniform(0.9, 3.0)
        # a pulse with an oscillating wake behind it and noise: the window's ends matter
        prof = np.cosh((x - x0) / w) ** -2 + 0.05 * np.sin(x) * (x < x0 - 3 * w)
        prof += 1e-3 * rng.normal(size=n)
        assert spatial_fwhm(prof, x) == pytest.approx(_spatial_fwhm_scipy(prof, x), abs=SPATIAL_TOL)
    xs = np.cumsum(rng.uniform(0.5, 1.5, n))  # uneven spacing
    prof = np.cosh((xs - xs[n // 2]) / 2.0) ** -2
    assert spatial_fwhm(prof, xs) == pytest.approx(_spatial_fwhm_scipy(prof, xs), abs=SPATIAL_TOL)


def test_spatial_fwhm_of_a_chain_profile_matches_the_scipy_spline():
    from lwa.chain import simulate
    from lwa.measure.sensors import spatial_fwhm_at

    r = simulate(hertz_chain("steel:ptfe", cell="1:1", beads=38), 1.37)
    x = np.arange(1, 39, dtype=float)
    for tp in bead_peaks(r, [10, 20, 30]).times:
        prof = r.sensor_forces_at(float(tp))
        got = spatial_fwhm_at(r, float(tp))
        assert 1.0 < got < 4.0
        assert got == pytest.approx(_spatial_fwhm_scipy(prof, x), abs=SPATIAL_TOL)


def test_spatial_fwhm_unresolved_and_bad_input():
    assert np.isnan(spatial_fwhm(np.array([0.0, 1.0, 2.0, 3.0])))  # never falls below half
    with pytest.raises(ValueError, match="interpolation='quad'"):
        spatial_fwhm(np.ones(5), interpolation="quad")
    with pytest.raises(ValueError, match="profile"):
        spatial_fwhm(np.ones(1))


@pytest.mark.parametrize(
    "make, velocity, kw",
    [
        (lambda: hertz_chain("steel:ptfe", cell="1:1", beads=38), 1.37, {}),
        (lambda: hertz_chain("steel", beads=60, precompression=2.0), 0.5, {}),
        (lambda: hertz_chain("steel", beads=20), 1.0, {"t_end": 2e-5}),  # before the wall
        (
            lambda: hertz_chain("steel:ptfe", cell="2:1", beads=90, gravity=False, wall=False),
            1.0,
            {"t_end": 6e-4},
        ),
    ],
)
def test_largest_sensor_force_is_the_maximum_of_the_matrix(make, velocity, kw):
    from lwa.chain import simulate
    from lwa.measure.sensors import largest_sensor_force

    r = simulate(make(), velocity, **kw)
    assert largest_sensor_force(r) == float(np.max(r.sensor_forces()))
    assert r.largest_sensor_force == largest_sensor_force(r)  # cached on the result


def test_largest_sensor_force_of_a_travelling_pulse_everywhere_alike():
    """Every bead with nearly the same peak: the bound prunes little, the value is exact."""
    from lwa.chain import nondimensional_chain, simulate
    from lwa.measure.sensors import largest_sensor_force

    r = simulate(nondimensional_chain([1.0], beads=200, k=1.5), BeadKick(1.0), t_end=150.0)
    assert largest_sensor_force(r) == float(np.max(r.sensor_forces()))
