"""The adiabatic attenuation law (lwa.exact.attenuation) against exact waves, its own
closed form and an independent damped-chain integration (SciPy DOP853)."""

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lwa.exact import monomer_wave
from lwa.exact.attenuation import (
    Damping,
    attenuation,
    attenuation_si,
    travelling_wave,
)
from tests.support import DISSIPATIVE

pytestmark = DISSIPATIVE  # tests.support: one xdist worker compiles the kernels

LAWS = [
    ("viscoelastic", {"tau": 0.01}),
    ("dashpot", {"gamma": 0.01}),
    ("hunt-crossley", {"alpha": 0.01}),
    ("power", {"gamma": 0.01, "alpha": 1.75}),
]


@pytest.mark.parametrize("k", [1.5, 2.0, 2.5])
def test_sampled_energy_is_the_exact_wave_energy(k):
    w = travelling_wave(1.0, k)
    assert w.energy == pytest.approx(monomer_wave(k, convergence=False).energy, rel=1e-12)
    assert w.energy_spread < 1e-11  # an exact wave conserves energy at every phase


def test_exact_dimer_wave_conserves_energy_at_the_first_antiresonance():
    w = travelling_wave(0.342846, 1.5)
    assert w.source == "exact dimer"
    assert w.energy_spread < 1e-7
    assert set(w.sensor_peak) == {0, 1}


def test_no_exact_wave_between_antiresonances():
    with pytest.raises(ValueError, match="no localized exact travelling wave"):
        travelling_wave(0.25, 1.5)


@pytest.mark.parametrize("k", [1.5, 2.0])
@pytest.mark.parametrize("law,params", LAWS)
def test_loss_scales_with_the_stated_power_of_c(law, params, k):
    """W(c) = w1 c^p, p = (2b + a(k+1) + 2)/(k-1), measured as a log-log slope."""
    w = travelling_wave(1.0, k)
    d = Damping(law, params)
    _, b, a = d.terms(k)
    cs = np.array([0.5, 0.8, 1.3, 2.0])
    W = [w.loss_per_contact(c, d, clip=False) for c in cs]
    slope = np.polyfit(np.log(cs), np.log(W), 1)[0]
    assert slope == pytest.approx((2 * b + a * (k + 1) + 2) / (k - 1), rel=1e-10)


@pytest.mark.parametrize("law,params", LAWS)
def test_quadrature_and_closed_form_agree_without_clip_effect(law, params):
    a = attenuation(1.0, 1.5, damping=Damping(law, params), beads=[1, 60, 120], speed=1.0)
    # the clip acts only in the doubly exponential tails of the exact wave
    np.testing.assert_allclose(a.speed, a.closed_form_speed, rtol=2e-3)
    assert np.all(np.diff(a.speed) < 0)


def test_viscoelastic_closed_form_is_one_over_c_linear():
    d = Damping("viscoelastic", {"tau": 0.01})
    a = attenuation(1.0, 1.5, damping=d, beads=[1, 41, 81, 121], speed=1.0)
    inv = 1.0 / a.closed_form_speed
    np.testing.assert_allclose(np.diff(inv), np.diff(inv)[0], rtol=1e-10)


def test_no_damping_keeps_the_pulse():
    a = attenuation(1.0, 1.5, damping=Damping(), beads=[5, 100], force=2.0)
    np.testing.assert_allclose(a.peak_force, 2.0, rtol=1e-12)


def test_drag_decreases_speed_linearly():
    a = attenuation(1.0, 2.0, damping=Damping(drag=1e-3), beads=[1, 51, 101], speed=1.0)
    np.testing.assert_allclose(np.diff(a.speed), np.diff(a.speed)[0], rtol=1e-8)


def _damped_chain(k, law, params, beads, v0, t_end):
    """Independent reference: the damped chain by DOP853 (a kick of bead 1)."""
    eta, b, a = Damping(law, params).terms(k)
    n = beads

    def forces(u, v):
        r = np.maximum(u[:-1] - u[1:], 0.0)
        rd = v[:-1] - v[1:]
        f = np.where(r > 0, eta * r**b * rd * np.abs(rd) ** (a - 1), 0.0)
        return np.maximum(0.0, r**k + f)

    def rhs(_, y):
        F = forces(y[:n], y[n:])
        acc = np.zeros(n)
        acc[:-1] -= F
        acc[1:] += F
        return np.concatenate([y[n:], acc])

    y0 = np.zeros(2 * n)
    y0[n] = v0
    ts = np.linspace(0, t_end, int(t_end * 100))
    s = solve_ivp(rhs, (0, t_end), y0, method="DOP853", rtol=1e-10, atol=1e-13, t_eval=ts)
    F = forces(s.y[:n], s.y[n:])
    sensor = 0.5 * (F[:-1] + F[1:])  # row i: bead i + 2 (1-based)
    return sensor.max(axis=1)


@pytest.mark.parametrize(
    "law,params", [("viscoelastic", {"tau": 0.005}), ("dashpot", {"gamma": 0.004})]
)
def test_weakly_damped_monomer_against_an_independent_integration(law, params):
    """Peak sensor force of a kicked damped chain after 30 and 80 more beads (k = 3/2)."""
    beads = np.array([20, 50, 100])
    sim = _damped_chain(1.5, law, params, 110, 1.0, 150.0)[beads - 2]
    assert sim[-1] < 0.9 * sim[0]  # the damping is visible
    pred = attenuation(1.0, 1.5, damping=Damping(law, params), beads=beads, force=sim[0])
    np.testing.assert_allclose(pred.peak_force, sim, rtol=0.01)


def test_si_speed_of_the_elastic_steel_pulse():
    """Units: the peak sensor force of the 1.37 m/s steel chain gives its speed.

    lwa simulate --materials steel --cell 1 --beads 150 --striker steel --velocity 1.37
    --no-gravity --no-wall --sensors 10,50,100,140 measures 48.6166 N and 697.404 m/s.
    """
    a = attenuation_si(["steel"], damping=Damping(), beads=[10, 140], force=48.61659)
    assert a.speed[0] == pytest.approx(697.404, rel=1e-4)
    assert a.to_dict()["peak_force_N"][1] == pytest.approx(48.61659, rel=1e-12)


def test_si_parameters_map_to_the_time_unit():
    a = attenuation_si(
        ["steel"], damping=Damping("viscoelastic", {"tau": 5e-8}), beads=[1, 2], force=45.7
    )
    T0 = a.info["time_unit_s"]
    assert a.info["nondimensional"]["tau"] == pytest.approx(5e-8 / T0, rel=1e-15)
    from lwa.chain.materials import get_material, hertz_coefficient

    steel = get_material("steel")
    A = hertz_coefficient(steel, steel)
    assert a.info["force_unit_N"] == pytest.approx(A * steel.diameter**1.5, rel=1e-15)
    assert T0 == pytest.approx(math.sqrt(steel.mass / (A * steel.diameter**0.5)), rel=1e-15)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"beads": [10, 5], "force": 1.0}, "increasing"),
        ({"beads": [10, 20]}, "exactly one"),
        ({"beads": [10, 20], "force": -1.0}, "force"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, match):
    with pytest.raises(ValueError, match=match):
        attenuation(1.0, 1.5, damping=Damping(), **kwargs)


def test_bad_law_names_the_parameter():
    with pytest.raises(ValueError, match="law='viscous'"):
        Damping("viscous", {"tau": 1.0})
    with pytest.raises(ValueError, match="give exactly tau"):
        Damping("viscoelastic", {"gamma": 1.0})


def test_cli_json_si(capsys):
    from lwa.cli import main

    argv = "attenuation --materials steel --cell 1 --damping viscoelastic:tau=5e-8 --force 45.7"
    rc = main(argv.split() + ["--beads", "10,50,100,140", "--format", "json"])
    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and d["units"] == "SI" and d["wave"] == "exact monomer"
    assert d["peak_force_N"][0] == pytest.approx(45.7, rel=1e-12)
    ref = attenuation_si(
        ["steel"],
        damping=Damping("viscoelastic", {"tau": 5e-8}),
        beads=[10, 50, 100, 140],
        force=45.7,
    )
    np.testing.assert_allclose(d["peak_force_N"], ref.peak_force, rtol=1e-14)
    np.testing.assert_allclose(d["speed_m_per_s"], ref.speed, rtol=1e-14)
    assert np.all(np.diff(d["peak_force_N"]) < 0)


def test_contact_law_text_maps_to_the_family():
    d = Damping.from_contact_law("hunt-crossley:alpha=0.2", 0.1, k=1.5)
    assert (d.law, d.params, d.drag) == ("hunt-crossley", {"alpha": 0.2}, 0.1)
    assert Damping.from_contact_law("elastic", k=1.5).law is None


def test_plot_draws_the_data():
    import matplotlib

    matplotlib.use("Agg")
    a = attenuation(1.0, 1.5, damping=Damping("dashpot", {"gamma": 0.01}), beads=[1, 50], speed=1)
    ax = a.plot()
    np.testing.assert_allclose(ax.lines[0].get_ydata(), a.peak_force)
    np.testing.assert_allclose(ax.lines[0].get_xdata(), a.beads)


def test_branch_wave_is_the_exact_wave_at_the_monomer():
    """The extended-zone kernel is the monomer's exact one: the same energy and peak."""
    b, e = travelling_wave(1.0, 1.5, wave="branch"), travelling_wave(1.0, 1.5)
    assert b.source == "branch extended"
    assert b.energy == pytest.approx(e.energy, rel=1e-6)
    assert b.sensor_peak[0] == pytest.approx(e.sensor_peak[0], rel=1e-6)
    assert b.energy_spread < 1e-8


def test_branch_wave_near_the_monomer_and_refused_where_the_light_bead_is_slaved():
    w = travelling_wave(0.9, 1.5, wave="branch")
    assert w.source == "branch extended"
    assert w.sensor_peak[0] == w.sensor_peak[1]  # one strain profile on every contact
    assert w.energy_spread < 0.05  # not an exact wave (measured 3.5 %)
    with pytest.raises(ValueError, match="folded regime"):
        travelling_wave(0.4, 1.5, wave="branch")


def test_radiation_alone_takes_its_fraction_per_100_beads():
    """Without damping the peak strain (force^(1/k)) falls by the given fraction per 100
    beads, by quadrature and by the closed form."""
    k = 1.5
    a = attenuation(0.9, k, damping=Damping(), beads=[20, 120, 220], speed=1.0,
                    wave="branch", radiation=0.03)  # fmt: skip
    strain = a.peak_force ** (1 / k)
    np.testing.assert_allclose(strain[1:] / strain[:-1], 0.97, rtol=1e-8)
    np.testing.assert_allclose(a.closed_form_peak_force, a.peak_force, rtol=1e-8)
    assert a.info["radiation_per_100"] == 0.03


def test_radiation_and_dissipation_add():
    d = Damping("viscoelastic", {"tau": 0.005})
    kw = {"damping": d, "beads": [20, 150], "speed": 1.0, "wave": "branch"}
    alone = attenuation(0.9, 1.5, **kw)
    both = attenuation(0.9, 1.5, radiation=0.03, **kw)
    rad = attenuation(0.9, 1.5, damping=Damping(), beads=[20, 150], speed=1.0,
                      wave="branch", radiation=0.03)  # fmt: skip
    assert both.speed[1] < min(alone.speed[1], rad.speed[1])
    # two terms, dc/dn = -K c^2 - r c: the closed form's integration agrees
    np.testing.assert_allclose(both.closed_form_speed, both.speed, rtol=2e-3)
    with pytest.raises(ValueError, match="radiation=1.0"):
        attenuation(0.9, 1.5, radiation=1.0, **kw)


def test_cli_branch_wave_with_radiation(capsys):
    from lwa.cli import main

    argv = "attenuation --omega 0.9 --wave branch --damping viscoelastic:tau=0.005"
    rc = main(argv.split() + ["--force", "0.4256", "--beads", "20,150", "--radiation",
                              "0.0283", "--format", "json"])  # fmt: skip
    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and d["wave"] == "branch extended" and d["radiation_per_100"] == 0.0283
    ref = attenuation(0.9, 1.5, damping=Damping("viscoelastic", {"tau": 0.005}),
                      beads=[20, 150], force=0.4256, wave="branch", radiation=0.0283)  # fmt: skip
    np.testing.assert_allclose(d["peak_force"], ref.peak_force, rtol=1e-14)
    with pytest.raises(SystemExit) as exc:  # argparse's refusal of the option's value
        main(argv.split() + ["--force", "0.4", "--beads", "20,150", "--radiation", "1"])
    assert exc.value.code == 2
    assert "--radiation: '1' is not allowed; give theory or a fraction" in capsys.readouterr().err


def test_branch_wave_of_the_light_first_chain_is_rescaled():
    """Masses (1, 1/eps) are (eps, 1) times 1/eps: at c = 1 the same profile at
    lambda = (1 + omega)/2, so the strain is (1/eps)^(1/(k-1)) times that of (1, eps)."""
    k, eps = 1.5, 0.9
    a, b = travelling_wave(eps, k, wave="branch"), travelling_wave(1 / eps, k, wave="branch")
    np.testing.assert_allclose(b.r, a.r * (1 / eps) ** (1 / (k - 1)), rtol=1e-12, atol=1e-15)
    assert b.sensor_peak[0] == pytest.approx(a.sensor_peak[0] / eps ** (k / (k - 1)), rel=1e-12)


def test_a_pulse_stopped_by_a_dashpot_is_zero_beyond():
    # the dashpot's loss per energy grows as the pulse weakens: it stops at a finite
    # bead; beyond it the law gives 0 (it had divided by an underflowed c^9)
    from lwa.exact.attenuation import Damping, attenuation

    r = attenuation(1.0, 1.5, damping=Damping("dashpot", {"gamma": 0.05}),
                    beads=[1, 50, 200, 400, 800], speed=1.0)  # fmt: skip
    assert 0 < r.speed[2] < r.speed[1] < r.speed[0] == 1.0
    assert r.speed[3] == r.speed[4] == 0.0 and r.peak_force[4] == 0.0
