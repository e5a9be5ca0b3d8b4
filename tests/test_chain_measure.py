"""Measurement functions on synthetic signals with known answers."""

from types import SimpleNamespace

import numpy as np
import pytest

from lwa.chain import hertz_chain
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
