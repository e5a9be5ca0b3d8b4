"""The fused numba kernels against independent plain-numpy integrators, and their order."""

import subprocess
import sys
import warnings

import numpy as np
import pytest

from lwa.chain import (
    BeadKick,
    Record,
    Refinement,
    Striker,
    hertz_chain,
    nondimensional_chain,
    simulate,
)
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
    evs = (sgn, pending, plist, state)
    e = advance(
        (u, v, a), (m, A, inv, f), (k, law_kind(k)), (kicks, drifts), h, nsteps, evs,
        (refine, 0.0, 2, 2, 0),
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
            ch, BeadKick(0.02), method=method, t_end=t_end, dt=t_end / n, energy_tolerance=1.0,
            refinement=Refinement(startup=1, events=1),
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
        exc = Striker(1.37)
    else:
        ch = nondimensional_chain((1.0, 0.5), 60, k=k, wall=True)
        exc = BeadKick(1.0)
    dt = auto_timestep(ch, exc)
    common = dict(t_end=2.0 * default_t_end(ch, exc), dt=dt)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        local = simulate(ch, exc, **common)
        off = simulate(ch, exc, refinement=Refinement(events=1), **common)
        monkeypatch.setattr(sim_module, "_EVENT_MARGIN", ch.n_beads + 1)
        whole = simulate(ch, exc, **common)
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
    with pytest.raises(ValueError, match=r"Record\(interval=.*Record\(max_bytes="):
        simulate(ch, 1.0, t_end=1e-3, record=Record(interval=1e-9, max_bytes=1e6))
    with pytest.raises(ValueError, match=r"Record\(max_bytes=0\) is not allowed"):
        Record(max_bytes=0)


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
    kw = dict(t_end=3e-5, refinement=Refinement(startup_periods=0.2))  # cone 1155 < 3001
    local = simulate(ch, 1.37, **kw)
    monkeypatch.setattr(sim_module, "_LOCAL_STARTUP", False)
    whole = simulate(ch, 1.37, **kw)
    np.testing.assert_array_equal(local.u, whole.u)
    np.testing.assert_allclose(local.v, whole.v, rtol=0, atol=1e-12 * np.abs(whole.v).max())
    np.testing.assert_allclose(local.energy, whole.energy, rtol=0, atol=1e-14 * whole.energy_scale)


# --- the event test folded into the last pass of a step --------------------------------


def _scan_count(u, v, sgn, horizon, wmin):
    """Contacts counted by ``scan_events`` (numpy, the same IEEE operations)."""
    d = u - np.append(u[1:], 0.0)
    w = v - np.append(v[1:], 0.0)
    pos = d > 0.0
    return int(np.sum((pos != sgn) | ((pos != (d + horizon * w > 0.0)) & (np.abs(w) > wmin))))


def _random_state(rng, n1, slow):
    """Overlaps and relative velocities scattered around zero (many sign changes and
    predictions); ``slow``: every |v| <= wmin / 2 = 0.5."""
    d = rng.choice([-1.0, 1.0], n1) * 10.0 ** rng.uniform(-6, -3, n1)
    d[rng.random(n1) < 0.1] = 0.0
    u = np.cumsum(d[::-1])[::-1]
    v = rng.uniform(-0.5, 0.5, n1) if slow else rng.normal(0.0, 3.0, n1)
    if not slow:
        v[rng.random(n1) < 0.2] = 0.0
    sgn = rng.random(n1) < 0.5
    return u, v, sgn


@pytest.mark.parametrize("k", [1.5, 2.0, 2.5])
@pytest.mark.parametrize("ext", [False, True])
@pytest.mark.parametrize("n1", [2, 3, 41])
def test_pass_event_test_equals_scan(k, ext, n1):
    """fused_pass_ev leaves bitwise the state of fused_pass; with ``full`` its count is
    scan_events'; without, it counts the sign changes and the particles faster than
    wmin / 2, and when there are none of the latter scan_events counts only the sign
    changes (the superset the kernel relies on)."""
    from lwa.chain.kernels import fused_pass, fused_pass_ev, fused_pass_free, fused_pass_free_ev

    rng = np.random.default_rng(int(10 * k) + 7 * ext + n1)
    kind = law_kind(k)
    A = rng.uniform(0.5, 2.0, n1)
    A[0] = 0.0 if n1 > 2 else A[0]
    inv_m = rng.uniform(0.5, 2.0, n1)
    fext = rng.normal(0.0, 1e-3, n1) if ext else np.zeros(n1)
    dk, ck, horizon, wmin = 2e-5, 3e-5, 2e-4, 1.0
    seen = {"sign": 0, "pred": 0, "slow": 0}
    for trial in range(150):
        slow = trial % 3 == 0
        u0, v0, sgn = _random_state(rng, n1, slow)
        u_ref, v_ref = u0.copy(), v0.copy()
        if ext:
            fused_pass(u_ref, v_ref, A, inv_m, fext, dk, ck, k, kind)
        else:
            fused_pass_free(u_ref, v_ref, A, inv_m, dk, ck, k, kind)
        exact = _scan_count(u_ref, v_ref, sgn, horizon, wmin)
        flips = int(np.sum((u_ref - np.append(u_ref[1:], 0.0) > 0.0) != sgn))
        fast = int(np.sum(np.abs(v_ref) > 0.5 * wmin))
        for full in (True, False):
            u, v = u0.copy(), v0.copy()
            if ext:
                cnt, nf = fused_pass_ev(
                    u, v, A, inv_m, fext, dk, ck, k, kind, sgn, horizon, wmin, full
                )
            else:
                args = (u, v, A, inv_m, dk, ck, k, kind, sgn, horizon, wmin, full)
                cnt, nf = fused_pass_free_ev(*args)
            np.testing.assert_array_equal(u, u_ref)
            np.testing.assert_array_equal(v, v_ref)
            assert nf == fast
            assert cnt == (exact if full else flips)
        if fast == 0:
            assert exact == flips  # no prediction without a particle faster than wmin / 2
            seen["slow"] += 1
        seen["sign"] += flips > 0
        seen["pred"] += exact > flips
    assert all(x > 0 for x in seen.values()), seen  # every branch was exercised


def _reference_advance(u, v, a, m, A, inv_m, fext, k, h, method, nsteps, sgn, pend, plist, st):
    """The previous algorithm: the step's passes, then scan_events after every step."""
    from lwa.chain.kernels import (
        _pass_final,
        energy_kernel,
        fused_pass,
        fused_pass_free,
        refine_step,
        scan_events,
    )

    kind = law_kind(k)
    kicks, drifts = method_coefficients(method)
    ns = drifts.size
    b0 = kicks[0] * h
    wmin, look, tail, refine = 1e-3, 2, 2, 16
    ev = np.empty(u.size, dtype=np.int64)
    energy = np.empty(1)
    free = not np.any(fext != 0.0)
    v += b0 * a
    for s in range(nsteps):
        last = s == nsteps - 1
        for i in range(ns):
            dk, ck = drifts[i] * h, kicks[i + 1] * h
            if i == ns - 1 and last:
                _pass_final(u, v, a, m, A, inv_m, fext, dk, ck, k, kind, energy)
                continue
            if i == ns - 1:
                ck += b0
            if free:
                fused_pass_free(u, v, A, inv_m, dk, ck, k, kind)
            else:
                fused_pass(u, v, A, inv_m, fext, dk, ck, k, kind)
        nev = scan_events(u, v, A, sgn, ev, wmin, look * h)
        if nev > 0 or st[0] > 0:
            refine_step(
                (u, v, a), (m, A, inv_m, fext), (k, kind), (kicks, drifts), h, not last,
                (sgn, pend, plist, st), ev, nev, (refine, wmin, look, tail, 0),
            )  # fmt: skip
            if last:
                energy[0] = energy_kernel(u, v, m, A, k, fext)
    return energy[0]


def _setups():
    out = []
    for k in (1.5, 2.0, 2.5):
        ch = nondimensional_chain((1.0, 0.4), 40, k=k, wall=True)
        u0 = static_state(ch).displacements.copy()
        v0 = np.zeros(ch.n_beads + 1)
        v0[1] = 1.0
        out.append((f"impact k={k}", ch, u0, v0, 1.0))
    for grav, pre, v_kick in ((True, 0.3, 1.0), (False, 5.0, 0.05)):
        ch = hertz_chain("steel:ptfe", cell="1:1", beads=40, gravity=grav, precompression=pre)
        u0 = static_state(ch).displacements.copy()
        v0 = np.zeros(ch.n_beads + 1)
        v0[0] = v_kick
        out.append((f"hertz gravity={grav} precompression={pre}", ch, u0, v0, v_kick))
    return out


@pytest.mark.parametrize("setup", _setups(), ids=lambda s: s[0])
@pytest.mark.parametrize("method", ["verlet", "yoshida4", "bm4"])
def test_advance_event_trigger_equals_scan_every_step(setup, method):
    """advance() (event test folded into the last pass, scan only when it fires) gives
    bitwise the trajectory, refinement bookkeeping and signs of the previous algorithm
    (scan_events after every step), in blocks of 1, 7 and 300 steps, and the stored
    signs are the overlap signs of the state."""
    from lwa.chain.simulate import auto_timestep

    _, ch, u0, v0, v_kick = setup
    k, m, A, f = ch.exponent, ch.masses, ch.stiffness, ch.external_forces
    inv = 1.0 / m
    kind = law_kind(k)
    kicks, drifts = method_coefficients(method)
    h = auto_timestep(ch, BeadKick(v_kick), method=method)
    n1 = u0.size
    refined = 0
    for blocks, every in ((300, 1), (1, 300), (43, 7)):
        runs = []
        for ref in (False, True):
            u, v = u0.copy(), v0.copy()
            a = accelerations(u, A, k, kind, inv, f)
            sgn = np.zeros(n1, dtype=np.bool_)
            overlap_signs(u, sgn)
            pend = np.zeros(n1, dtype=np.int64)
            plist = np.zeros(n1, dtype=np.int64)
            st = np.zeros(4, dtype=np.int64)
            es = []
            for _ in range(blocks):
                if ref:
                    e = _reference_advance(
                        u, v, a, m, A, inv, f, k, h, method, every, sgn, pend, plist, st
                    )
                else:
                    e = advance(
                        (u, v, a), (m, A, inv, f), (k, kind), (kicks, drifts), h, every,
                        (sgn, pend, plist, st), (16, 1e-3, 2, 2, 0),
                    )  # fmt: skip
                es.append(e)
            s2 = np.zeros(n1, dtype=np.bool_)
            overlap_signs(u, s2)
            np.testing.assert_array_equal(sgn, s2)
            runs.append((u, v, a, np.array(es), st, pend, sgn))
        for x, y in zip(*runs):
            np.testing.assert_array_equal(x, y)
        refined += runs[0][4][1]
    if "precompression=5.0" not in setup[0]:
        assert refined > 0  # events happened and were refined


def _event_state(n1, events, fast, steps_ahead, speed=5e-3):
    """Contacts far from contact (overlap +-0.01 alternating, at rest) except ``events``:
    contact c (the wall is c = n1 - 1) crosses zero during step ``steps_ahead`` at
    |w| = ``speed`` (h = 1e-2), opening if c is even, closing if odd. ``fast``: particle 2
    moves at 0.3 inside wide gaps (so the full test is used after the first step)."""
    d = np.where(np.arange(n1) % 2 == 0, 1e-2, -1e-2)
    w = np.zeros(n1)
    for c in events:
        w[c] = -speed if c % 2 == 0 else speed
        d[c] = -w[c] * 1e-2 * (steps_ahead - 0.5)
    v_add = np.zeros(n1)
    if fast:
        d[1], d[2] = -10.0, -10.0
        v_add[2] = 0.3
    u = np.cumsum(d[::-1])[::-1]
    v = np.cumsum(w[::-1])[::-1] + v_add
    return u, v


@pytest.mark.parametrize("k", [1.5, 2.0, 2.5])
@pytest.mark.parametrize("gravity", [False, True])
@pytest.mark.parametrize("fast", [False, True])
@pytest.mark.parametrize("when", [1, 2])
@pytest.mark.parametrize(
    "events",
    [(10, 21), (39,), tuple(range(6, 38, 3)), (15, 24)],
    ids=["open+close", "wall", "many", "slow"],
)
def test_advance_detects_and_refines_events(k, gravity, fast, when, events):
    """Openings and closings in the same step, many events in one step, the wall contact,
    with and without external forces, in the first or the second step of a block of
    ``when + 1`` steps, with the sign-only test (``fast=False``: every particle slower than wmin/2
    before the events) and the full one (a fast particle): every event is detected and
    refined (the same as the reference that scans after every step), the stored signs
    follow the state, and contacts away from the events are not refined. "slow": two
    contacts cross at |w| = 4e-4 < wmin / 2, not an event (nothing is refined), but the
    signs must follow."""
    n1 = 40
    m = np.ones(n1)
    A = np.ones(n1)
    fext = np.full(n1, 1e-9) if gravity else np.zeros(n1)
    kind = law_kind(k)
    kicks, drifts = method_coefficients("verlet")
    h = 1e-2
    slow = events == (15, 24)
    u0, v0 = _event_state(n1, events, fast, when, 4e-4 if slow else 5e-3)
    out = []
    for ref in (False, True):
        u, v = u0.copy(), v0.copy()
        a = accelerations(u, A, k, kind, 1 / m, fext)
        sgn = np.zeros(n1, dtype=np.bool_)
        overlap_signs(u, sgn)
        s0 = sgn.copy()
        pend = np.zeros(n1, dtype=np.int64)
        plist = np.zeros(n1, dtype=np.int64)
        st = np.zeros(4, dtype=np.int64)
        args = (u, v, a, m, A, 1 / m, fext, k)
        if ref:
            _reference_advance(*args, h, "verlet", when + 1, sgn, pend, plist, st)
        else:
            advance(
                (u, v, a), (m, A, 1 / m, fext), (k, kind), (kicks, drifts), h, when + 1,
                (sgn, pend, plist, st), (16, 1e-3, 2, 2, 0),
            )  # fmt: skip
        out.append((u, v, a, sgn, pend, st))
        np.testing.assert_array_equal(np.nonzero(sgn != s0)[0], events)  # all changed sign
        s2 = np.zeros(n1, dtype=np.bool_)
        overlap_signs(u, s2)
        np.testing.assert_array_equal(sgn, s2)
        if slow:
            assert st[1] == 0 and not np.any(pend)
            continue
        assert st[1] >= 1 and st[2] >= 1  # refined steps and windows
        assert np.all(pend[list(events)] > 0)  # still refined for the tail steps
        near = np.zeros(n1, dtype=bool)
        for c in events:
            near[max(0, c - 8) : c + 9] = True
        assert not np.any(pend[~near])
    for x, y in zip(*out):
        np.testing.assert_array_equal(x, y)


def test_open_side_steps_are_not_refined():
    """After a contact opens (and before one closes) its force is zero through the step:
    those steps keep the coarse step. A striker leaving bead 1 (equal masses, k = 3/2, the
    start not refined): the final velocities are those of the previous algorithm, which
    also refined the 2 tail steps after the opening (measured: 8 refined steps then, 5
    now; same final error 6.7e-9 at 200 steps), and the exchange of velocities is exact
    to the integrator's error."""
    ch = nondimensional_chain([1.0], beads=1, k=1.5, striker_mass=1.0)
    r = simulate(
        ch, 0.1, t_end=100.0, dt=0.5, energy_tolerance=1.0, refinement=Refinement(startup=1)
    )
    assert 0 < r.parameters["refined_steps"] <= 5
    np.testing.assert_allclose(r.v[-1], [0.0, 0.1], rtol=0, atol=1e-8)


@pytest.mark.parametrize("merged", [False, True])
def test_open_through_sees_a_touch_inside_the_step(merged):
    """``_open_through``: open at the end and at the start (quadratic back from the end
    state) is open; closed at the end, or closed only inside the step (a touch that the
    end values miss), is not."""
    from lwa.chain.kernels import _open_through

    A = np.array([1.0, 0.0])
    m = np.ones(2)
    h = 1.0
    b0 = 0.25 if merged else 0.0

    def state(d, w, acc):
        # particle 1 at rest, free, no force on it; particle 0 at u = d relative to it
        # with relative velocity w; a constant external force gives the acceleration
        f = np.array([acc, 0.0])
        v = np.array([w + b0 * acc if merged else w, 0.0])
        return np.array([d, 0.0]), v, f

    pc = np.array([0], dtype=np.int64)
    for d, w, acc, expected in (
        (-0.5, -0.1, 0.0, True),  # separating: open through the step
        (0.1, -0.1, 0.0, False),  # closed at the end
        (-0.1, -0.4, 0.0, False),  # was closed at the start (opened inside the step)
        (-0.05, -0.5, -1.0, False),  # touch: closed at s = 0.5, open at both ends
    ):
        u, v, f = state(d, w, acc)
        got = _open_through(u, v, A, 1.5, 0, 1.0 / m, f, pc, h, b0, merged)
        assert got is expected, (d, w, acc)
