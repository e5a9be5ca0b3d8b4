"""The fused numba kernels against independent plain-numpy integrators, and their order."""

import subprocess
import sys
import warnings

import numpy as np
import pytest

from lwa.chain import hertz_chain, nondimensional_chain, simulate
from lwa.chain.kernels import (
    accelerations,
    advance,
    law_kind,
    method_coefficients,
    overlap_signs,
)
from lwa.chain.statics import static_state


def _numpy_composition(u, v, A, k, inv_m, fext, h, nsteps, method):
    """Plain numpy composition of kicks and drifts (no merging, no fusion): the reference."""
    kicks, drifts = method_coefficients(method)

    def acc(u):
        d = np.maximum(u - np.append(u[1:], 0.0), 0.0)
        F = A * d**k
        a = fext - F
        a[1:] += F[:-1]
        return a * inv_m

    u, v = u.copy(), v.copy()
    for _ in range(nsteps):
        for i in range(drifts.size):
            v += kicks[i] * h * acc(u)
            u += drifts[i] * h * v
        v += kicks[-1] * h * acc(u)
    return u, v


def _chain(k):
    if k == 1.5:
        return hertz_chain("steel:ptfe", cell="1:1", beads=30, gravity=True, precompression=0.3)
    return nondimensional_chain((1.0, 0.4), 30, k=k, wall=True)


def _advance(ch, u, v, h, nsteps, method, refine=1):
    k = ch.exponent
    inv = 1.0 / ch.masses
    A, f, m = ch.stiffness, ch.external_forces, ch.masses
    kicks, drifts = method_coefficients(method)
    u, v = u.copy(), v.copy()
    a = accelerations(u, A, k, law_kind(k), inv, f)
    n1 = u.size
    sgn = np.zeros(n1, dtype=np.bool_)
    overlap_signs(u, sgn)
    pending = np.zeros(n1, dtype=np.int64)
    plist = np.zeros(n1, dtype=np.int64)
    state = np.zeros(4, dtype=np.int64)
    e = advance(
        u, v, a, m, A, inv, f, k, law_kind(k), h, kicks, drifts, nsteps, sgn, pending, plist,
        state, refine, 0.0, 2, 2, 0,
    )  # fmt: skip
    return u, v, a, e, state


@pytest.mark.parametrize("k", [1.5, 2.0, 2.5])
@pytest.mark.parametrize("method", ["verlet", "yoshida4", "bm4"])
def test_fused_kernel_equals_numpy_composition(k, method):
    """Same algorithm, different association of the merged kicks: agreement to round-off.

    400 steps through the impact (contacts open and close, event refinement off); the
    tolerance 1e-10 of the state's scale allows round-off amplified over the run.
    """
    ch = _chain(k)
    n1 = ch.n_beads + 1
    u0 = static_state(ch).displacements.copy()
    v0 = np.zeros(n1)
    v0[0] = 1.0
    h = 2e-8 if k == 1.5 else 2e-2
    u1, v1, a1, e1, _ = _advance(ch, u0, v0, h, 400, method)
    u2, v2 = _numpy_composition(
        u0, v0, ch.stiffness, ch.exponent, 1 / ch.masses, ch.external_forces, h, 400, method
    )
    du = u2 - u0
    assert np.abs(du).max() > 0
    np.testing.assert_allclose(u1 - u0, du, rtol=0, atol=1e-10 * np.abs(du).max())
    np.testing.assert_allclose(v1, v2, rtol=0, atol=1e-10 * np.abs(v2).max())
    # a and the energy returned at the end are the ones of the final state
    a_ref = accelerations(
        u1, ch.stiffness, ch.exponent, law_kind(ch.exponent), 1 / ch.masses, ch.external_forces
    )
    np.testing.assert_allclose(a1, a_ref, rtol=1e-13, atol=1e-13 * np.abs(a_ref).max())
    d = np.maximum(u1 - np.append(u1[1:], 0.0), 0.0)
    e_ref = (
        0.5 * np.sum(ch.masses * v1**2)
        + np.sum(ch.stiffness * d ** (ch.exponent + 1) / (ch.exponent + 1))
        - np.sum(ch.external_forces * u1)
    )
    assert e1 == pytest.approx(e_ref, rel=1e-12, abs=1e-14 * abs(0.5 * ch.masses[0]))


@pytest.mark.parametrize("method,order", [("verlet", 2), ("yoshida4", 4), ("bm4", 4)])
def test_energy_error_convergence_slope(method, order):
    """Smooth flow (precompressed: contacts never open): max energy error ~ dt^order.

    bm4's leading error coefficient is tiny (that is its design), so at the dt where its
    error is still above round-off the next order dominates and the fitted slope is
    about 5.6: for it the test asks for at least the order.
    """
    ch = hertz_chain(
        "steel:ptfe", cell="1:1", beads=8, gravity=False, precompression=20.0, striker=None
    )
    t_end = 2e-4
    steps = {"verlet": [100, 200, 400, 800], "yoshida4": [20, 40, 80, 160]}.get(
        method, [10, 20, 40, 80]
    )
    errs = []
    for n in steps:
        r = simulate(
            ch, 0.02, kick="bead1", method=method, t_end=t_end, dt=t_end / n,
            startup_refinement=1, event_refinement=1, energy_tolerance=1.0,
        )  # fmt: skip
        errs.append(r.energy_drift)
    slope = -np.polyfit(np.log(steps), np.log(errs), 1)[0]
    if method == "bm4":
        assert slope > order - 0.3, (errs, slope)
    else:
        assert abs(slope - order) < 0.4, (errs, slope)  # measured 2.00 and 4.33


@pytest.mark.parametrize("k", [1.5, 2.5])
def test_local_event_refinement_matches_whole_chain_refinement(k, monkeypatch):
    """Refining a window around each event is as good as refining the whole chain.

    Reference: the same algorithm with the window widened to the whole chain (every
    bead re-integrated at dt/16 in event steps, as the previous kernels did). The local
    run must agree with it 10x better than the unrefined run does (measured: 1.8e4x for
    k = 3/2, 23x for k = 5/2, whose force is smoother at contact), with an energy drift
    within 1.5x of the reference's (measured 1.00x and 1.04x).
    """
    import importlib

    sim_module = importlib.import_module("lwa.chain.simulate")
    from lwa.chain.simulate import auto_timestep, default_t_end

    if k == 1.5:
        ch = hertz_chain("steel:ptfe", cell="1:1", beads=38, gravity=False)
        v0, kick = 1.37, "striker"
    else:
        ch = nondimensional_chain((1.0, 0.5), 60, k=k, wall=True)
        v0, kick = 1.0, "bead1"
    dt = auto_timestep(ch, v0, kick=kick)
    common = dict(kick=kick, t_end=2.0 * default_t_end(ch, v0, kick), dt=dt)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        local = simulate(ch, v0, **common)
        off = simulate(ch, v0, event_refinement=1, **common)
        monkeypatch.setattr(sim_module, "_EVENT_MARGIN", ch.n_beads + 1)
        whole = simulate(ch, v0, **common)
    assert local.parameters["refined_steps"] > 0
    scale = np.abs(whole.u).max()
    err_local = np.abs(local.u - whole.u).max() / scale
    err_off = np.abs(off.u - whole.u).max() / scale
    assert err_local * 10 < err_off, (err_local, err_off)
    assert local.energy_drift < 1.5 * whole.energy_drift, (local.energy_drift, whole.energy_drift)
    assert off.energy_drift > 5 * whole.energy_drift
    # only a window around each event is refined, not the chain
    per_window = local.parameters["refined_bead_substeps"] / local.parameters["refined_windows"]
    assert per_window < 16 * 0.6 * (ch.n_beads + 1)
    per_window = whole.parameters["refined_bead_substeps"] / whole.parameters["refined_windows"]
    assert per_window == 16 * (ch.n_beads + 1)


def test_auto_duration_single_run_contains_reflection():
    """The default duration is reached in one integration and holds 1.2 t_R (measure's)."""
    from lwa.measure.sensors import reflection_time

    ch = hertz_chain("steel:ptfe", cell="1:1", beads=38)
    r = simulate(ch, 1.37)
    tr = reflection_time(r)
    assert np.isfinite(tr) and r.t[-1] >= 1.2 * tr - r.t[1]
    assert r.parameters["t_end_attempts"] >= 1
    # the extended run is the same integration as one asked for directly
    r2 = simulate(ch, 1.37, t_end=r.t[-1])
    n = min(r.n_samples, r2.n_samples)
    np.testing.assert_array_equal(r.u[:n], r2.u[:n])


def test_record_cap_error():
    ch = hertz_chain("steel", beads=200)
    with pytest.raises(ValueError, match="sample_interval=.*max_record_bytes"):
        simulate(ch, 1.0, t_end=1e-3, sample_interval=1e-9, max_record_bytes=1e6)
    with pytest.raises(ValueError, match="max_record_bytes=0"):
        simulate(ch, 1.0, max_record_bytes=0)


def test_materials_and_chains_import_without_numba():
    code = (
        "import sys\n"
        "class B:\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name.split('.')[0] == 'numba': raise ImportError('no numba')\n"
        "sys.meta_path.insert(0, B())\n"
        "from lwa.chain.materials import get_material\n"
        "from lwa.chain import hertz_chain, static_state, auto_timestep\n"
        "ch = hertz_chain('steel', beads=5)\n"
        "print(get_material('steel').mass, auto_timestep(ch, 1.0) > 0, 'numba' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["0.00045", "True", "False"]


@pytest.mark.parametrize("gravity", [False, True])
def test_local_startup_equals_whole_chain_startup(gravity, monkeypatch):
    """The refined start on the particles its numerical cone reaches gives the whole-chain
    result: positions bitwise, velocities and energy to round-off (gravity: the static
    residual of the particles left out is of round-off size)."""
    import importlib

    sim_module = importlib.import_module("lwa.chain.simulate")
    ch = hertz_chain(
        "steel:ptfe", cell="1:1", beads=3000, gravity=gravity, precompression=0.5 * gravity
    )
    kw = dict(t_end=3e-5, startup_periods=0.2)  # cone 1155 particles < 3001
    local = simulate(ch, 1.37, **kw)
    monkeypatch.setattr(sim_module, "_LOCAL_STARTUP", False)
    whole = simulate(ch, 1.37, **kw)
    np.testing.assert_array_equal(local.u, whole.u)
    np.testing.assert_allclose(local.v, whole.v, rtol=0, atol=1e-12 * np.abs(whole.v).max())
    np.testing.assert_allclose(local.energy, whole.energy, rtol=0, atol=1e-14 * whole.energy_scale)
