"""Peak times to the integrator's order from the recorded forces and their rates."""

import numpy as np
import pytest

from lwa.chain import BeadKick, Record, Refinement, StopAtBead, hertz_chain, simulate
from lwa.measure import crossings, refine_peak
from lwa.measure.sensors import first_peak, summarize


def hermite_peak(t, y, dy, i):
    """Maximum of the cubic Hermite interpolant (values y, slopes dy) on the sample
    interval around sample i where dy changes sign from + to -. Reference helper for
    the test (a measurement primitive belongs in the measurement module)."""
    j = i if dy[i] > 0 >= dy[i + 1] else i - 1
    h = t[j + 1] - t[j]
    y0, y1, m0, m1 = y[j], y[j + 1], dy[j] * h, dy[j + 1] * h
    # p(s) = a s^3 + b s^2 + m0 s + y0 on s in [0, 1]
    a = 2 * y0 - 2 * y1 + m0 + m1
    b = -3 * y0 + 3 * y1 - 2 * m0 - m1
    # p'(s) = 3a s^2 + 2b s + m0 goes from m0 > 0 to m1 <= 0: one root in [0, 1]
    A, B, C = 3 * a, 2 * b, m0
    if abs(A) < 1e-14 * (abs(B) + abs(C)):
        s0 = -C / B
    else:
        disc = np.sqrt(max(B * B - 4 * A * C, 0.0))
        cands = [(-B + disc) / (2 * A), (-B - disc) / (2 * A)]
        s0 = min(cands, key=lambda z: abs(z - 0.5))
    return t[j] + s0 * h, a * s0**3 + b * s0**2 + m0 * s0 + y0


def hermite5_peak(t, y, dy, d2y, i):
    """Maximum of the quintic Hermite interpolant (values, slopes, curvatures)."""
    j = i if dy[i] > 0 >= dy[i + 1] else i - 1
    h = t[j + 1] - t[j]
    y0, y1 = y[j], y[j + 1]
    m0, m1 = dy[j] * h, dy[j + 1] * h
    c0, c1 = d2y[j] * h * h, d2y[j + 1] * h * h
    # quintic p(s) with p, p', p'' given at s = 0, 1 (power basis coefficients)
    M = np.array(
        [
            [1, 1, 1],
            [3, 4, 5],
            [6, 12, 20],
        ],
        float,
    )
    rhs = np.array([y1 - y0 - m0 - c0 / 2, m1 - m0 - c0, c1 - c0])
    c3, c4, c5 = np.linalg.solve(M, rhs)
    coef = np.array([y0, m0, c0 / 2, c3, c4, c5])  # ascending powers
    dcoef = coef[1:] * np.arange(1, 6)
    roots = np.polynomial.polynomial.polyroots(dcoef)
    s = [r.real for r in roots if abs(r.imag) < 1e-9 and -1e-9 <= r.real <= 1 + 1e-9]
    s0 = max(s, key=lambda z: np.polynomial.polynomial.polyval(z, coef))
    return t[j] + s0 * h, np.polynomial.polynomial.polyval(s0, coef)


def _run(dt):
    # precompressed: contacts stay closed, the flow is smooth (the order is visible)
    ch = hertz_chain("steel", beads=40, gravity=False, precompression=2.0, striker=None)
    return simulate(
        ch, BeadKick(0.05), dt=dt, t_end=1.2e-4, refinement=Refinement(startup=1, events=1)
    )


def test_hermite_peak_time_converges_at_integrator_order():
    """Peak time of a sensor force (bm4 run, every step recorded), against dt:
    parabola through three samples (what the measurements use today): slope ~2; cubic
    Hermite with dF/dt: slope ~3 (its derivative is O(dt^3)); quintic Hermite with
    d^2F/dt^2 too: the integrator's order or better (> 3.5)."""
    ref = _run(2.5e-9)
    j = 10
    f = ref.sensor_force(j)
    t_ref, _ = hermite5_peak(
        ref.t, f, ref.sensor_force_rate(j), ref.sensor_force_curvature(j), int(np.argmax(f))
    )
    dts = [1.28e-6, 6.4e-7, 3.2e-7]  # the automatic dt is 5.8e-7 s
    e3, e5, ep = [], [], []
    for dt in dts:
        r = _run(dt)
        f, df, d2f = r.sensor_force(j), r.sensor_force_rate(j), r.sensor_force_curvature(j)
        i = int(np.argmax(f))
        e3.append(abs(hermite_peak(r.t, f, df, i)[0] - t_ref))
        e5.append(abs(hermite5_peak(r.t, f, df, d2f, i)[0] - t_ref))
        ep.append(abs(first_peak(r.t, f).time - t_ref))
    slope = {
        name: np.polyfit(np.log(dts), np.log(e), 1)[0]
        for name, e in (("parabola", ep), ("cubic", e3), ("quintic", e5))
    }
    # measured: parabola 2.2, cubic 3.2, quintic 3.9; errors at 6.4e-7 s: 1.6e-9,
    # 3.7e-11, 7.0e-14 s
    assert 1.6 < slope["parabola"] < 2.6, (ep, slope)
    assert slope["cubic"] > 2.6, (e3, slope)
    assert slope["quintic"] > 3.5, (e5, slope)
    assert all(a < 1e-3 * b for a, b in zip(e5, ep, strict=True)), (e5, ep)


def test_contact_force_rates_match_finite_differences():
    r = simulate(hertz_chain("steel", beads=10, gravity=False), 1.0, t_end=3e-5, dt=2e-9)
    F, R = r.contact_force_rates, r.contact_forces
    fd = (R[2:] - R[:-2]) / (r.t[2:] - r.t[:-2])[:, None]
    # away from contact closing (F''' ~ delta^(-3/2) spoils the central difference there)
    d = r.overlaps
    dmin = 1e-2 * d.max()
    ok = (d[:-2] > dmin) & (d[1:-1] > dmin) & (d[2:] > dmin)
    scale = np.abs(F).max()
    # central differences are O(dt^2) accurate: at dt = 2 ns well below 1e-4 of the scale
    np.testing.assert_allclose(F[1:-1][ok], fd[ok], rtol=0, atol=1e-4 * scale)


def test_contact_force_rates_need_velocities():
    r = simulate(hertz_chain("steel", beads=5), 1.0, t_end=1e-5, record=Record(velocities=False))
    with pytest.raises(ValueError, match=r"Record\(velocities=True\)"):
        r.sensor_force_rate(2)


def test_contact_force_column_equals_matrix_column():
    """Per-contact forces (O(n_s) memory) are bitwise the columns of the full matrix."""
    r = simulate(hertz_chain("steel:ptfe", beads=12), 1.0, t_end=5e-5)
    cols = [r.contact_force(c) for c in range(r.u.shape[1])]
    wall = r.wall_force
    s3 = r.sensor_force(3)
    assert "contact_forces" not in r.__dict__  # nothing above built the full matrix
    F = r.contact_forces
    for c, col in enumerate(cols):
        np.testing.assert_array_equal(col, F[:, c])
    np.testing.assert_array_equal(wall, F[:, -1])
    np.testing.assert_array_equal(s3, r.sensor_force(3))
    with pytest.raises(ValueError, match="contact 13"):
        simulate(hertz_chain("steel", beads=12), 1.0, t_end=1e-6).contact_force(13)


def test_refine_peak_hermite_matches_reference_helpers():
    """The library's Hermite peaks are those of the independent helpers above."""
    r = _run(6.4e-7)
    j = 10
    f, df, d2f = r.sensor_force(j), r.sensor_force_rate(j), r.sensor_force_curvature(j)
    i = int(np.argmax(f))
    for got, want in (
        (refine_peak(r.t, f, i, dy=df), hermite_peak(r.t, f, df, i)),
        (refine_peak(r.t, f, i, dy=df, d2y=d2f), hermite5_peak(r.t, f, df, d2f, i)),
    ):
        assert got[0] == pytest.approx(want[0], rel=0, abs=1e-15)
        assert got[1] == pytest.approx(want[1], rel=1e-13)


def test_hermite_primitives_converge_at_their_orders():
    """Peak of exp(-x^2) and half-level crossing of sin(x) on grids h = 1/4 .. 1/32 that
    keep the point at the same place in its interval (clean slopes): quintic Hermite
    peak time O(h^5), peak value and crossing O(h^6); cubic O(h^3), O(h^4), O(h^4);
    the samples' parabola and straight line O(h^2) for the crossing."""
    hs = [1 / 4, 1 / 8, 1 / 16, 1 / 32]
    kinds = ("quintic", "cubic", "samples")
    err = {k: [] for k in kinds}
    for h in hs:
        x = (np.arange(-2 / h, 2 / h + 1) + 0.3) * h
        y = np.exp(-x * x)
        dy, d2y = -2 * x * y, (4 * x * x - 2) * y
        xs = np.pi / 6 + (np.arange(-3 / h, 3 / h + 1) + 0.3) * h
        for kind, kw, kws in (
            ("quintic", {"dy": dy, "d2y": d2y}, {"dy": np.cos(xs), "d2y": -np.sin(xs)}),
            ("cubic", {"dy": dy}, {"dy": np.cos(xs)}),
            ("samples", {}, {}),
        ):
            tp, yp = refine_peak(x, y, int(np.argmax(y)), **kw)
            xl, _ = crossings(xs, np.sin(xs), int(np.argmax(np.sin(xs))), 0.5, **kws)
            err[kind].append([abs(tp), abs(yp - 1), abs(xl - np.pi / 6)])
    slope = {k: _slopes(hs, np.array(e)) for k, e in err.items()}
    # measured: quintic 4.95 5.95 5.97; cubic 2.97 3.96 3.97; samples 3.0 3.9 1.96
    np.testing.assert_allclose(slope["quintic"], [5, 6, 6], atol=0.3)
    np.testing.assert_allclose(slope["cubic"], [3, 4, 4], atol=0.3)
    assert abs(slope["samples"][2] - 2) < 0.3, slope
    assert np.all(np.array(err["quintic"]) < np.array(err["samples"])), err


def test_hermite_falls_back_where_curvature_is_not_finite():
    """A NaN curvature (open contact) makes the interval cubic; a NaN slope, the parabola."""
    x = np.linspace(-2.0, 2.1, 17)
    y = np.exp(-x * x)
    dy, d2y = -2 * x * y, (4 * x * x - 2) * y
    i = int(np.argmax(y))
    bad = d2y.copy()
    bad[i] = np.nan
    assert refine_peak(x, y, i, dy=dy, d2y=bad) == refine_peak(x, y, i, dy=dy)
    bad = dy.copy()
    bad[i] = np.nan
    assert refine_peak(x, y, i, dy=bad, d2y=d2y) == refine_peak(x, y, i)


# -- measurements to the integrator's order on the paper's chain ---------------------------

#: The paper's 1:1 steel:PTFE dimer (38 beads, steel striker at 1.37 m/s, gravity),
#: sensors 13 and 24.
PAPER = dict(materials="steel:ptfe", cell="1:1", beads=38, striker="steel", gravity=True)
SENSORS = [13, 24]


def _quantities(r, interpolant):
    s = summarize(r, SENSORS, interpolant=interpolant)
    return np.array([s.speed_m_per_s, *s.peak_force_N, *s.fwhm_time_s, s.spatial_fwhm_beads])


def _errors(method, factors, ref_factor, interpolants=("hermite", "samples")):
    """Relative errors of speed, peak forces and FWHMs at dt = factor * default dt,
    against a run at ``ref_factor`` * default dt (same duration)."""
    ch = hertz_chain(PAPER["materials"], PAPER["cell"], PAPER["beads"], striker="steel")
    r0 = simulate(ch, 1.37, method=method)
    T, dt0 = float(r0.t[-1]), r0.dt
    ref = _quantities(simulate(ch, 1.37, method=method, dt=ref_factor * dt0, t_end=T), "hermite")
    out = {ip: [] for ip in interpolants}
    for f in factors:
        r = r0 if f == 1 else simulate(ch, 1.37, method=method, dt=f * dt0, t_end=T)
        for ip in interpolants:
            out[ip].append(np.abs(_quantities(r, ip) / ref - 1))
    return {ip: np.array(e) for ip, e in out.items()}


def _slopes(factors, err):
    return np.array([np.polyfit(np.log(factors), np.log(e), 1)[0] for e in err.T])


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_measurements_converge_at_the_order_of_bm4():
    """bm4 (default): speed, peak forces, temporal and spatial FWHM from the quintic
    Hermite interpolant converge at order 4 and are below 1e-6 relative at the default
    dt; from the samples (parabola and straight lines) the measurement limits them to
    order ~2 and ~1e-6. Reference: dt/8."""
    factors = [2.0, 1.0, 0.5]
    err = _errors("bm4", factors, 0.125)
    sl = _slopes(factors, err["hermite"])
    # measured slopes 3.95-4.4; errors at the default dt 2e-11 .. 1.3e-9
    assert np.all((sl > 3.5) & (sl < 4.7)), (sl, err["hermite"])
    assert np.all(err["hermite"][1] < 1e-7), err["hermite"][1]
    # the sample-based measurement: 1.4e-6 in speed at the default dt, slope ~2.4
    assert err["samples"][1][0] > 100 * err["hermite"][1][0], err
    assert _slopes(factors, err["samples"])[0] < 3.0


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_measurements_converge_at_the_order_of_verlet():
    """Velocity Verlet: the same measurements converge at its order 2 (reference dt/16)."""
    factors = [1.0, 0.5, 0.25]
    err = _errors("verlet", factors, 1 / 16, interpolants=("hermite",))
    sl = _slopes(factors, err["hermite"])
    # measured 2.03-2.05
    assert np.all((sl > 1.8) & (sl < 2.3)), (sl, err["hermite"])


def test_measurements_without_velocities_use_the_samples():
    ch = hertz_chain("steel", beads=20, gravity=False)
    r = simulate(ch, 1.0, record=Record(velocities=False))
    rv = simulate(ch, 1.0)
    assert summarize(r, [7, 14]) == summarize(rv, [7, 14], interpolant="samples")
    assert summarize(rv, [7, 14]) == summarize(rv, [7, 14], interpolant="hermite")
    with pytest.raises(ValueError, match="interpolant='hermite' needs the velocities"):
        summarize(r, [7, 14], interpolant="hermite")
    with pytest.raises(ValueError, match="interpolant='cubic' is not allowed"):
        summarize(rv, [7, 14], interpolant="cubic")


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_hermite_measurements_do_not_need_every_step():
    """With the quintic Hermite interpolant a record every 4 steps measures speed, peaks
    and FWHM as well as one every step (the integrator's error, ~1e-9, dominates); the
    samples' parabola and straight lines lose an order of magnitude."""
    ch = hertz_chain("steel:ptfe", "1:1", 38, striker="steel")
    r1 = simulate(ch, 1.37)
    r4 = simulate(ch, 1.37, t_end=float(r1.t[-1]), record=Record(interval=4 * r1.dt))
    ref = simulate(ch, 1.37, dt=r1.dt / 8, t_end=float(r1.t[-1]))
    q = _quantities(ref, "hermite")[:5]
    e1 = np.abs(_quantities(r1, "hermite")[:5] / q - 1)
    e4 = np.abs(_quantities(r4, "hermite")[:5] / q - 1)
    s4 = np.abs(_quantities(r4, "samples")[:5] / q - 1)
    # measured: e1 2e-10..1.3e-9, e4 1.3e-10..1.3e-9, s4 6e-7..3.8e-5
    assert np.all(e4 < 2 * e1 + 1e-10), (e1, e4)
    assert np.all(e4 < 1e-8) and np.max(s4) > 1e-5, (e4, s4)


def test_default_duration_without_a_wall_reaches_the_last_bead():
    """Free end, dimer: the largest contact force never sits at the last contact (the
    last bead flies off), so the duration ends after the last contact's first peak."""
    from lwa.measure.sensors import bead_peaks

    ch = hertz_chain("steel:ptfe", cell="1:1", beads=200, gravity=False, wall=False)
    r = simulate(ch, 1.37)
    assert r.parameters["t_end_attempts"] <= 3
    p = bead_peaks(r, [100, 199, 200])
    assert np.all(np.diff(p.times) > 0) and p.times[-1] < 0.95 * r.t[-1]
    assert r.t[-1] < 2.0 * p.times[-1]  # not doubled on and on


def test_default_duration_record_too_large_says_what_to_do():
    ch = hertz_chain("steel:ptfe", cell="1:1", beads=200, gravity=False, wall=False)
    dt = 3.2e-7
    with pytest.raises(ValueError, match=r"default duration t_end=.*GB.*explicit t_end"):
        simulate(ch, 1.37, dt=dt, record=Record(interval=dt, max_bytes=2.5e7))
    # the first duration fits, its extension (the pulse is not at the end yet) does not
    with pytest.raises(ValueError, match=r"default duration, extended to t_end=.*explicit t_end"):
        simulate(ch, 1.37, dt=dt, record=Record(interval=dt, max_bytes=7.5e7))


def test_stop_at_bead_record_sized_from_the_arrival_estimate():
    """The record of a StopAtBead run is allocated for the estimated arrival, not for
    t_end: a t_end whose record would not fit in Record.max_bytes runs, and gives the
    same record as a run whose record had to grow from a short t_end's size."""
    from lwa.chain import nondimensional_chain

    ch = nondimensional_chain([1.0, 0.5], 300, k=1.5)
    kw = dict(observers=[StopAtBead(250)])
    rec = Record(interval=0.05, velocities=False, max_bytes=3e7)  # 1e5 / 0.05 x 301 x 8 B
    r = simulate(ch, BeadKick(1.0), t_end=1e5, record=rec, **kw)
    assert r.stopped_early
    rec2 = Record(interval=0.05, velocities=False)
    r2 = simulate(ch, BeadKick(1.0), t_end=2 * r.t[-1], record=rec2, **kw)
    assert r2.stopped_early and np.array_equal(r.u, r2.u)
