"""Numba kernels: fused single-pass symplectic integrators with local event refinement.

The equations of motion are eq. (motion) of the paper with a general exponent k,

    m_j u_j'' = F_{j-1} - F_j + f_j,   F_c = A_c max(u_c - u_{c+1}, 0)^k,

(contact c below particle c, ``u_{n+1} = 0`` for the wall, ``f_j`` the constant external
force: weight and precompression). Methods (:data:`METHODS`): ``"verlet"`` (order 2, one
force pass per step), ``"yoshida4"`` (order 4, 3 passes), ``"bm4"`` (default; Blanes &
Moan's SRKN_6^b, order 4, 6 passes). Contacts that open or close within a step are
refined locally (:func:`refine_step`), so the order-4 methods keep their order through
the impacts. The state travels in a few tuples of arrays (``st``, ``ch``, ``law``,
``sch``, ``evs``, ``cfg``, ``rec``; see :func:`advance`), and
:func:`lwa.chain.runner.make_block_runner` builds the recording loop over one chain's
constants.

Contract: the trajectories are deterministic to the bit for given inputs (no
``fastmath``), and the event test folded into the last pass finds exactly the events of
a scan after every step. The algorithms, the event refinement and the measured costs are
described in docs/integrators.md.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .methods import METHODS, law_kind, method_coefficients
from .statics import contact_forces_numpy, potential_energy_numpy

__all__ = [
    "METHODS",
    "method_coefficients",
    "law_kind",
    "contact_forces_numpy",
    "potential_energy_numpy",
    "forces_kernel",
    "energy_kernel",
    "accelerations",
    "fused_pass",
    "fused_pass_free",
    "fused_pass_ev",
    "fused_pass_free_ev",
    "advance",
    "run_block",
    "run_block_columns",
    "refine_step",
    "overlap_signs",
    "scan_events",
]


@njit(cache=True, inline="always")
def _law(d, Aj, k, kind):  # pragma: no cover - compiled
    """A_j max(d, 0)^k, specialised for k = 3/2 (one sqrt) and k = 2."""
    d = max(d, 0.0)
    if kind == 0:
        return Aj * d * math.sqrt(d)
    if kind == 1:
        return Aj * d * d
    return Aj * d**k


@njit(cache=True)
def forces_kernel(u, A, k, kind, F):  # pragma: no cover - compiled
    """Fill F[c] = A[c] max(u[c]-u[c+1], 0)^k (wall: u[n+1] = 0)."""
    n1 = u.size
    for c in range(n1 - 1):
        F[c] = _law(u[c] - u[c + 1], A[c], k, kind)
    F[n1 - 1] = _law(u[n1 - 1], A[n1 - 1], k, kind)


@njit(cache=True, inline="always")
def _accel(u, A, k, kind, inv_m, fext, a):  # pragma: no cover - compiled
    n1 = u.size
    fa = 0.0
    for j in range(n1 - 1):
        f = _law(u[j] - u[j + 1], A[j], k, kind)
        a[j] = (fa - f + fext[j]) * inv_m[j]
        fa = f
    f = _law(u[n1 - 1], A[n1 - 1], k, kind)
    a[n1 - 1] = (fa - f + fext[n1 - 1]) * inv_m[n1 - 1]


@njit(cache=True)
def accelerations(u, A, k, kind, inv_m, fext):  # pragma: no cover - compiled
    """Accelerations at u (allocating; for initialisation and tests)."""
    a = np.empty_like(u)
    _accel(u, A, k, kind, inv_m, fext, a)
    return a


@njit(cache=True)
def energy_kernel(u, v, m, A, k, fext):  # pragma: no cover - compiled
    """Total energy: kinetic + elastic - external work potential (J)."""
    n1 = u.size
    kin = 0.0
    ext = 0.0
    for j in range(n1):
        kin += 0.5 * m[j] * v[j] * v[j]
        ext += fext[j] * u[j]
    pot = 0.0
    for c in range(n1):
        lo = u[c + 1] if c < n1 - 1 else 0.0
        d = max(u[c] - lo, 0.0)
        if d > 0.0:
            pot += A[c] * d ** (k + 1.0) / (k + 1.0)
    return kin + pot - ext


@njit(cache=True)
def fused_pass(u, v, A, inv_m, fext, dk, ck, k, kind):  # pragma: no cover - compiled
    """One drift (``dk``) + force + kick (``ck``) in a single pass over the chain."""
    n1 = u.size
    u0 = u[0] + dk * v[0]
    u[0] = u0
    fa = 0.0
    for j in range(n1 - 1):
        u1 = u[j + 1] + dk * v[j + 1]
        u[j + 1] = u1
        f = _law(u0 - u1, A[j], k, kind)
        v[j] += ck * ((fa - f + fext[j]) * inv_m[j])
        fa = f
        u0 = u1
    j = n1 - 1
    f = _law(u0, A[j], k, kind)
    v[j] += ck * ((fa - f + fext[j]) * inv_m[j])


@njit(cache=True)
def fused_pass_free(u, v, A, inv_m, dk, ck, k, kind):  # pragma: no cover - compiled
    """:func:`fused_pass` without external forces (no gravity, no precompression): one
    array fewer to stream; bitwise the same result as with ``fext = 0``."""
    n1 = u.size
    u0 = u[0] + dk * v[0]
    u[0] = u0
    fa = 0.0
    for j in range(n1 - 1):
        u1 = u[j + 1] + dk * v[j + 1]
        u[j + 1] = u1
        f = _law(u0 - u1, A[j], k, kind)
        v[j] += ck * ((fa - f + 0.0) * inv_m[j])
        fa = f
        u0 = u1
    j = n1 - 1
    f = _law(u0, A[j], k, kind)
    v[j] += ck * ((fa - f + 0.0) * inv_m[j])


@njit(cache=True, inline="always")
def _flag(d, w, s, horizon, wmin):  # pragma: no cover - compiled
    """1 if :func:`scan_events` counts the contact (overlap d, relative velocity w,
    stored sign s): its sign changed, or it is predicted to change above ``wmin``."""
    pos = d > 0.0
    return (pos != s) | ((pos != (d + horizon * w > 0.0)) & (abs(w) > wmin))


@njit(cache=True)
def fused_pass_ev(
    u, v, A, inv_m, fext, dk, ck, k, kind, sgn, horizon, wmin, full
):  # pragma: no cover - compiled
    """:func:`fused_pass` (same arithmetic, bitwise the same state) that also tests the
    state it leaves for contact events; ``sgn`` is only read. Needs two particles.

    Returns ``(cnt, nf)``: ``nf`` is the number of particles with ``|v| > wmin / 2``
    and ``cnt`` the number of contacts whose overlap sign differs from ``sgn`` or, if
    ``full``, the count of :func:`scan_events` (sign changes and predictions). Without
    ``full`` the predictions are not tested; they need ``|w| > wmin``, which
    ``nf = 0`` excludes (``|w| <= |v_c| + |v_c+1|``), so ``cnt > 0 or nf > 0`` is
    then a superset of a non-zero :func:`scan_events` count. With ``full`` the test
    of contact c needs the final ``v[c + 1]``: it is made one particle later, with the
    overlap and velocity above carried in registers. (The two tests are two functions:
    in one function LLVM vectorises only one of the loops.)
    """
    if full:
        return _pass_ev_full(u, v, A, inv_m, fext, dk, ck, k, kind, sgn, horizon, wmin)
    return _pass_ev_sign(u, v, A, inv_m, fext, dk, ck, k, kind, sgn, horizon, wmin)


@njit(cache=True)
def fused_pass_free_ev(
    u, v, A, inv_m, dk, ck, k, kind, sgn, horizon, wmin, full
):  # pragma: no cover - compiled
    """:func:`fused_pass_ev` without external forces (see :func:`fused_pass_free`)."""
    if full:
        return _pass_free_ev_full(u, v, A, inv_m, dk, ck, k, kind, sgn, horizon, wmin)
    return _pass_free_ev_sign(u, v, A, inv_m, dk, ck, k, kind, sgn, horizon, wmin)


@njit(cache=True)
def _pass_ev_full(
    u, v, A, inv_m, fext, dk, ck, k, kind, sgn, horizon, wmin
):  # pragma: no cover - compiled
    n1 = u.size
    vlim = 0.5 * wmin if wmin > 1e-300 else 0.0
    u0 = u[0] + dk * v[0]
    u[0] = u0
    u1 = u[1] + dk * v[1]
    u[1] = u1
    dp = u0 - u1
    fa = _law(dp, A[0], k, kind)
    vp = v[0] + ck * ((0.0 - fa + fext[0]) * inv_m[0])
    v[0] = vp
    u0 = u1
    nf = 0
    nf += abs(vp) > vlim
    cnt = 0
    for j in range(1, n1 - 1):
        u1 = u[j + 1] + dk * v[j + 1]
        u[j + 1] = u1
        d = u0 - u1
        f = _law(d, A[j], k, kind)
        vj = v[j] + ck * ((fa - f + fext[j]) * inv_m[j])
        v[j] = vj
        cnt += _flag(dp, vp - vj, sgn[j - 1], horizon, wmin)
        nf += abs(vj) > vlim
        fa = f
        u0 = u1
        dp = d
        vp = vj
    j = n1 - 1
    f = _law(u0, A[j], k, kind)
    vj = v[j] + ck * ((fa - f + fext[j]) * inv_m[j])
    v[j] = vj
    nf += abs(vj) > vlim
    cnt += _flag(dp, vp - vj, sgn[j - 1], horizon, wmin)
    cnt += _flag(u0, vj, sgn[j], horizon, wmin)
    return cnt, nf


@njit(cache=True)
def _pass_ev_sign(
    u, v, A, inv_m, fext, dk, ck, k, kind, sgn, horizon, wmin
):  # pragma: no cover - compiled
    n1 = u.size
    vlim = 0.5 * wmin if wmin > 1e-300 else 0.0
    u0 = u[0] + dk * v[0]
    u[0] = u0
    u1 = u[1] + dk * v[1]
    u[1] = u1
    dp = u0 - u1
    fa = _law(dp, A[0], k, kind)
    vp = v[0] + ck * ((0.0 - fa + fext[0]) * inv_m[0])
    v[0] = vp
    u0 = u1
    nf = 0
    nf += abs(vp) > vlim
    cnt = 0
    cnt += (dp > 0.0) != sgn[0]
    for j in range(1, n1 - 1):
        u1 = u[j + 1] + dk * v[j + 1]
        u[j + 1] = u1
        d = u0 - u1
        f = _law(d, A[j], k, kind)
        vj = v[j] + ck * ((fa - f + fext[j]) * inv_m[j])
        v[j] = vj
        cnt += (d > 0.0) != sgn[j]
        nf += abs(vj) > vlim
        fa = f
        u0 = u1
    j = n1 - 1
    f = _law(u0, A[j], k, kind)
    vj = v[j] + ck * ((fa - f + fext[j]) * inv_m[j])
    v[j] = vj
    nf += abs(vj) > vlim
    cnt += (u0 > 0.0) != sgn[j]
    return cnt, nf


@njit(cache=True)
def _pass_free_ev_full(
    u, v, A, inv_m, dk, ck, k, kind, sgn, horizon, wmin
):  # pragma: no cover - compiled
    n1 = u.size
    vlim = 0.5 * wmin if wmin > 1e-300 else 0.0
    u0 = u[0] + dk * v[0]
    u[0] = u0
    u1 = u[1] + dk * v[1]
    u[1] = u1
    dp = u0 - u1
    fa = _law(dp, A[0], k, kind)
    vp = v[0] + ck * ((0.0 - fa + 0.0) * inv_m[0])
    v[0] = vp
    u0 = u1
    nf = 0
    nf += abs(vp) > vlim
    cnt = 0
    for j in range(1, n1 - 1):
        u1 = u[j + 1] + dk * v[j + 1]
        u[j + 1] = u1
        d = u0 - u1
        f = _law(d, A[j], k, kind)
        vj = v[j] + ck * ((fa - f + 0.0) * inv_m[j])
        v[j] = vj
        cnt += _flag(dp, vp - vj, sgn[j - 1], horizon, wmin)
        nf += abs(vj) > vlim
        fa = f
        u0 = u1
        dp = d
        vp = vj
    j = n1 - 1
    f = _law(u0, A[j], k, kind)
    vj = v[j] + ck * ((fa - f + 0.0) * inv_m[j])
    v[j] = vj
    nf += abs(vj) > vlim
    cnt += _flag(dp, vp - vj, sgn[j - 1], horizon, wmin)
    cnt += _flag(u0, vj, sgn[j], horizon, wmin)
    return cnt, nf


@njit(cache=True)
def _pass_free_ev_sign(
    u, v, A, inv_m, dk, ck, k, kind, sgn, horizon, wmin
):  # pragma: no cover - compiled
    n1 = u.size
    vlim = 0.5 * wmin if wmin > 1e-300 else 0.0
    u0 = u[0] + dk * v[0]
    u[0] = u0
    u1 = u[1] + dk * v[1]
    u[1] = u1
    dp = u0 - u1
    fa = _law(dp, A[0], k, kind)
    vp = v[0] + ck * ((0.0 - fa + 0.0) * inv_m[0])
    v[0] = vp
    u0 = u1
    nf = 0
    nf += abs(vp) > vlim
    cnt = 0
    cnt += (dp > 0.0) != sgn[0]
    for j in range(1, n1 - 1):
        u1 = u[j + 1] + dk * v[j + 1]
        u[j + 1] = u1
        d = u0 - u1
        f = _law(d, A[j], k, kind)
        vj = v[j] + ck * ((fa - f + 0.0) * inv_m[j])
        v[j] = vj
        cnt += (d > 0.0) != sgn[j]
        nf += abs(vj) > vlim
        fa = f
        u0 = u1
    j = n1 - 1
    f = _law(u0, A[j], k, kind)
    vj = v[j] + ck * ((fa - f + 0.0) * inv_m[j])
    v[j] = vj
    nf += abs(vj) > vlim
    cnt += (u0 > 0.0) != sgn[j]
    return cnt, nf


@njit(cache=True)
def _pass_final(u, v, a, m, A, inv_m, fext, dk, ck, k, kind, energy):  # pragma: no cover
    """Last pass of a block: also stores ``a`` and the total energy (``energy[0]``).
    ``ck`` is the unmerged last kick, so ``v`` is synchronised."""
    n1 = u.size
    kp1 = k + 1.0
    kin = 0.0
    ext = 0.0
    pot = 0.0
    u0 = u[0] + dk * v[0]
    u[0] = u0
    fa = 0.0
    for j in range(n1):
        if j < n1 - 1:
            u1 = u[j + 1] + dk * v[j + 1]
            u[j + 1] = u1
            d = u0 - u1
        else:
            u1 = 0.0
            d = u0
        f = _law(d, A[j], k, kind)
        if d > 0.0:
            pot += f * d / kp1
        aj = (fa - f + fext[j]) * inv_m[j]
        a[j] = aj
        vj = v[j] + ck * aj
        v[j] = vj
        kin += 0.5 * m[j] * vj * vj
        ext += fext[j] * u0
        fa = f
        u0 = u1
    energy[0] = kin + pot - ext


@njit(cache=True)
def scan_events(u, v, A, sgn, ev, wmin, horizon):  # pragma: no cover - compiled
    """Event test after a step: contacts whose overlap changed sign since ``sgn`` (the
    signs are updated) with relative speed above ``wmin``, listed as ``c``, and contacts
    predicted by linear extrapolation to change sign within ``horizon`` (s), listed as
    ``-1 - c``. A branch-free counting loop (vectorisable) runs first; the listing loop
    only when it found something. Returns the number listed in ``ev``."""
    n1 = u.size
    cnt = 0
    for j in range(n1 - 1):
        d = u[j] - u[j + 1]
        w = v[j] - v[j + 1]
        pos = d > 0.0
        cnt += (pos != sgn[j]) | ((pos != (d + horizon * w > 0.0)) & (abs(w) > wmin))
    d = u[n1 - 1]
    w = v[n1 - 1]
    pos = d > 0.0
    cnt += (pos != sgn[n1 - 1]) | ((pos != (d + horizon * w > 0.0)) & (abs(w) > wmin))
    if cnt == 0:
        return 0
    return _list_events(u, v, A, sgn, ev, wmin, horizon)


@njit(cache=True)
def _list_events(u, v, A, sgn, ev, wmin, horizon):  # pragma: no cover - compiled
    """The listing loop of :func:`scan_events` (same arguments and result)."""
    n1 = u.size
    nev = 0
    for j in range(n1):
        d = u[j] - u[j + 1] if j < n1 - 1 else u[j]
        w = v[j] - v[j + 1] if j < n1 - 1 else v[j]
        pos = d > 0.0
        if pos != sgn[j]:
            sgn[j] = pos
            if A[j] != 0.0 and abs(w) > wmin:
                ev[nev] = j
                nev += 1
        elif pos != (d + horizon * w > 0.0) and A[j] != 0.0 and abs(w) > wmin:
            ev[nev] = -1 - j
            nev += 1
    return nev


@njit(cache=True)
def overlap_signs(u, sgn):  # pragma: no cover - compiled
    """sgn[c] = (delta_c > 0) for every contact (initialises the event test)."""
    n1 = u.size
    for c in range(n1 - 1):
        sgn[c] = u[c] - u[c + 1] > 0.0
    sgn[n1 - 1] = u[n1 - 1] > 0.0


# --- local refinement ------------------------------------------------------------------


@njit(cache=True)
def _acc_at(u, A, k, kind, inv_m, fext, j):  # pragma: no cover - compiled
    """Acceleration of particle j from the global arrays."""
    n1 = u.size
    fa = _law(u[j - 1] - u[j], A[j - 1], k, kind) if j > 0 else 0.0
    lo = u[j + 1] if j < n1 - 1 else 0.0
    f = _law(u[j] - lo, A[j], k, kind)
    return (fa - f + fext[j]) * inv_m[j]


@njit(cache=True, inline="always")
def _hermite_weights(h, th, wts):  # pragma: no cover - compiled
    """Weights of the quintic Hermite interpolant (positions, velocities, accelerations at
    both ends of a step of length h) at fraction ``th`` of the step, error O(h^6): the
    interpolant is :func:`_hermite_at` (the factors h and h^2 / 2 are in the weights).
    Computed once per substep for both ghosts of a window."""
    t2 = th * th
    t3 = t2 * th
    t4 = t3 * th
    t5 = t4 * th
    h2 = h * h
    wts[0] = 1 - 10 * t3 + 15 * t4 - 6 * t5
    wts[1] = (th - 6 * t3 + 8 * t4 - 3 * t5) * h
    wts[2] = 0.5 * (t2 - 3 * t3 + 3 * t4 - t5) * h2
    wts[3] = 10 * t3 - 15 * t4 + 6 * t5
    wts[4] = (-4 * t3 + 7 * t4 - 3 * t5) * h
    wts[5] = 0.5 * (t3 - 2 * t4 + t5) * h2


@njit(cache=True, inline="always")
def _hermite_at(wts, u0, v0, a0, u1, v1, a1):  # pragma: no cover - compiled
    return wts[0] * u0 + wts[1] * v0 + wts[2] * a0 + wts[3] * u1 + wts[4] * v1 + wts[5] * a1


@njit(cache=True)
def _window(st, ch, law, sch, h, merged, lo, hi, refine, sgn, wmin, new, nnew):  # pragma: no cover
    """Redo the last coarse step on beads lo..hi with ``refine`` substeps (docs/integrators.md).

    ``st = (u, v, a)``, ``ch = (m, A, inv_m, fext)``, ``law = (k, kind)``, ``sch = (kicks,
    drifts)`` (see :func:`advance`). Returns the updated count ``nnew`` of contacts with an
    event inside the refined step (listed in ``new``).
    """
    u, v, a = st
    m, A, inv_m, fext = ch
    k, kind = law
    kicks, drifts = sch
    n1 = u.size
    n = n1 - 1
    ns = drifts.size
    b0 = kicks[0] * h
    # 1. back to the start of the step on a region with a cone margin
    r0 = max(0, lo - ns - 3)
    r1 = min(n, hi + ns + 3)
    L = r1 - r0 + 1
    g0 = lo - 1 if lo > 0 else 0
    g1 = hi + 1 if hi < n else n
    W = g1 - g0 + 1
    # one work buffer (allocations dominated small windows): reversal region, window, weights
    buf = np.empty(4 * L + 4 * W + 6)
    ru = buf[0:L]
    rv = buf[L : 2 * L]
    rA = buf[2 * L : 3 * L]
    ra = buf[3 * L : 4 * L]
    wu = buf[4 * L : 4 * L + W]
    wv = buf[4 * L + W : 4 * L + 2 * W]
    wA = buf[4 * L + 2 * W : 4 * L + 3 * W]
    wa = buf[4 * L + 3 * W : 4 * L + 4 * W]
    wts = buf[4 * L + 4 * W :]
    for j in range(L):
        ru[j] = u[r0 + j]
        rv[j] = v[r0 + j]
        rA[j] = A[r0 + j]
    if r1 < n:
        rA[L - 1] = 0.0  # free end (wrong only inside the cone margin)
    rim = inv_m[r0 : r1 + 1]
    rf = fext[r0 : r1 + 1]
    for i in range(ns - 1, -1, -1):
        ck = kicks[i + 1] * h
        if i == ns - 1 and merged:
            ck += b0
        _accel(ru, rA, k, kind, rim, rf, ra)
        for j in range(L):
            rv[j] -= ck * ra[j]
            ru[j] -= drifts[i] * h * rv[j]
    _accel(ru, rA, k, kind, rim, rf, ra)
    # start state (true velocities) of the window and its ghosts g0 .. g1
    for j in range(W):
        q = g0 + j - r0
        wu[j] = ru[q]
        wv[j] = rv[q] - b0 * ra[q]
    top = lo > 0
    bot = hi < n
    # ghost end states (true velocities) from the coarse step
    ue0 = u[g0]
    ve0 = v[g0]
    ue1 = u[g1]
    ve1 = v[g1]
    aold0 = _acc_at(u, A, k, kind, inv_m, fext, g0)
    aold1 = _acc_at(u, A, k, kind, inv_m, fext, g1)
    if merged:
        ve0 -= b0 * aold0
        ve1 -= b0 * aold1
    us0 = wu[0]
    vs0 = wv[0]
    as0 = ra[g0 - r0]
    us1 = wu[W - 1]
    vs1 = wv[W - 1]
    as1 = ra[g1 - r0]
    # window start signs (for events inside the refined step)
    ssgn = np.empty(W, dtype=np.bool_)
    for j in range(W - 1):
        ssgn[j] = wu[j] - wu[j + 1] > 0.0
    ssgn[W - 1] = (wu[W - 1] > 0.0) if g1 == n else (u[g1] - u[g1 + 1] > 0.0)
    for j in range(W):
        wA[j] = A[g0 + j]
    if bot:
        wA[W - 1] = 0.0  # the ghost's own lower contact is not part of the window
    wim = inv_m[g0 : g1 + 1]
    wf = fext[g0 : g1 + 1]
    # 2. refined integration with Hermite ghosts: fused passes with merged kicks as in
    # advance(); before each pass a ghost gets the velocity that drifts it onto its
    # interpolated position (its own kick is discarded)
    hr = h / refine
    b0r = kicks[0] * hr
    _accel(wu, wA, k, kind, wim, wf, wa)
    for j in range(W):
        wv[j] += b0r * wa[j]
    th = 0.0
    for p in range(refine):
        for i in range(ns):
            dk = drifts[i] * hr
            ck = kicks[i + 1] * hr
            if i == ns - 1 and p < refine - 1:
                ck += b0r
            th += drifts[i]
            if top or bot:
                _hermite_weights(h, th / refine, wts)
            if top:
                wv[0] = (_hermite_at(wts, us0, vs0, as0, ue0, ve0, aold0) - wu[0]) / dk
            if bot:
                wv[W - 1] = (_hermite_at(wts, us1, vs1, as1, ue1, ve1, aold1) - wu[W - 1]) / dk
            fused_pass(wu, wv, wA, wim, wf, dk, ck, k, kind)
    # 3. write back beads lo..hi, then the merged half-kicks
    for j in range(lo, hi + 1):
        u[j] = wu[j - g0]
    for j in range(g0, g1 + 1):
        anew = _acc_at(u, A, k, kind, inv_m, fext, j)
        if lo <= j <= hi:
            v[j] = wv[j - g0] + (b0 * anew if merged else 0.0)
        elif merged:
            v[j] += b0 * (anew - (aold0 if j == g0 else aold1))
        if not merged:
            a[j] = anew
    # signs and events of the window's contacts
    for c in range(g0, g1 + 1):
        if c == g1 and g1 < n:
            break
        d = (u[c] - u[c + 1]) if c < n else u[c]
        pos = d > 0.0
        sgn[c] = pos
        if pos != ssgn[c - g0] and A[c] != 0.0:
            w = (wv[c - g0] - wv[c - g0 + 1]) if c < g1 else wv[c - g0]
            if abs(w) > wmin:
                new[nnew] = c
                nnew += 1
    return nnew


@njit(cache=True)
def _open_through(u, v, A, k, kind, inv_m, fext, pc, h, b0, merged):  # pragma: no cover
    """Whether every contact of ``pc`` was open (overlap <= 0) through the step just taken:
    open at its end (the stored sign, updated at every sign change, then says it was open
    at its start too, or the contact would be closed at one end), and the quadratic
    ``delta - w s + a s^2 / 2`` back from the end state stays <= 0 for ``0 <= s <= h``
    (no closing and opening within the step; error O(h^3), only a contact that barely
    touches could be misjudged, where the force is as small as the touch)."""
    n = u.size - 1
    for c in pc:
        d = (u[c] - u[c + 1]) if c < n else u[c]
        if d > 0.0:
            return False
        ac = _acc_at(u, A, k, kind, inv_m, fext, c)
        ac1 = _acc_at(u, A, k, kind, inv_m, fext, c + 1) if c < n else 0.0
        acc = ac - ac1
        w = (v[c] - v[c + 1]) if c < n else v[c]
        if merged:  # stored velocities hold the next step's first half-kick
            w -= b0 * acc
        if d - w * h + 0.5 * acc * h * h > 0.0:  # at the start of the step
            return False
        if acc < 0.0:  # a maximum of the quadratic inside the step
            s = w / acc
            if 0.0 < s < h and d - w * s + 0.5 * acc * s * s > 0.0:
                return False
    return True


@njit(cache=True)
def refine_step(st, ch, law, sch, h, merged, evs, ev, nev, cfg):  # pragma: no cover - compiled
    """Local refinement of the step just taken (docs/integrators.md).

    ``ev[:nev]`` are the contacts with an event in this step, ``plist[:state[0]]`` the
    contacts still to be refined (``pending[c]`` steps left, this one included).
    ``state`` holds ``[n_pending, refined_steps, windows, refined_bead_substeps]``.
    ``merged``: the step's last kick includes the next step's first one. Contacts
    predicted (listed as ``-1 - c``) to open or close within ``look`` steps are refined
    for the ``look + tail`` steps after this one. ``margin`` beads on each side of a
    contact are refined (``<= 0``: the default ``passes + 1``; ``>= n``: the whole chain).
    ``st, ch, law, sch`` as in :func:`advance`, ``evs = (sgn, pending, plist, state)``,
    ``cfg = (refine, wmin, look, tail, margin)``.
    """
    u, v, a = st
    m, A, inv_m, fext = ch
    k, kind = law
    kicks, drifts = sch
    sgn, pending, plist, state = evs
    refine, wmin, look, tail, margin = cfg
    n = u.size - 1
    ns = drifts.size
    npend = state[0]
    npred = 0
    for i in range(nev):
        c = ev[i]
        if c < 0:  # predicted: refined from the next step on (added below)
            npred += 1
            continue
        if pending[c] == 0:
            plist[npend] = c
            npend += 1
        pending[c] = max(pending[c], tail + 1)
    if npend == 0:
        _add_pending(ev, nev, -1, look + tail, pending, plist, state, 0)
        return
    for i in range(1, npend):  # insertion sort: the list is short
        x = plist[i]
        j = i - 1
        while j >= 0 and plist[j] > x:
            plist[j + 1] = plist[j]
            j -= 1
        plist[j + 1] = x
    M = margin if margin > 0 else ns + 1
    gap = 2 * (ns + 4) + 2  # windows closer than this would share a reversal region
    new = np.empty(min(n + 1, npend * (2 * M + gap + 6)), dtype=np.int64)
    nnew = 0
    i = 0
    refined = False
    while i < npend:
        i0 = i
        lo = max(0, plist[i] - M)
        hi = min(n, plist[i] + 1 + M)
        i += 1
        while i < npend and plist[i] - M - hi <= gap:
            hi = min(n, plist[i] + 1 + M)
            i += 1
        if _open_through(u, v, A, k, kind, inv_m, fext, plist[i0:i], h, kicks[0] * h, merged):
            # open side (the steps after an opening, before a closing): the pending
            # contacts exert no force through the step, the coarse step is kept
            continue
        refined = True
        nnew = _window(st, ch, law, sch, h, merged, lo, hi, refine, sgn, wmin, new, nnew)
        state[2] += 1
        state[3] += (hi - lo + 1) * refine
    if refined:
        state[1] += 1
    j = 0
    for i in range(npend):
        c = plist[i]
        pending[c] -= 1
        if pending[c] > 0:
            plist[j] = c
            j += 1
    npend = _add_pending(new, nnew, 1, tail, pending, plist, state, j)
    if npred > 0:
        _add_pending(ev, nev, -1, look + tail, pending, plist, state, npend)


@njit(cache=True)
def _add_pending(lst, nl, sign, count, pending, plist, state, npend):  # pragma: no cover
    """pending[c] >= count for the contacts of ``lst[:nl]`` with the given sign (-1: the
    predicted ones, stored as -1 - c); updates plist and state[0]; returns the count."""
    for i in range(nl):
        c = lst[i]
        if sign < 0:
            if c >= 0:
                continue
            c = -1 - c
        if count > 0 and pending[c] == 0:
            plist[npend] = c
            npend += 1
        pending[c] = max(pending[c], count)
    state[0] = npend
    return npend


@njit(cache=True)
def advance(st, ch, law, sch, h, nsteps, evs, cfg):  # pragma: no cover - compiled
    """Advance ``nsteps`` steps of size h; returns the total energy at the end (J).

    The state is in a few tuples of arrays (:func:`make_block_runner` builds them):

    * ``st = (u, v, a)``: positions (m), velocities (m/s), accelerations (m/s^2) of the
      particles 0..n (striker first), synchronised (``a`` valid at ``u``) on entry and on
      exit;
    * ``ch = (m, A, inv_m, fext)``: masses (kg), contact stiffnesses (N/m^k), inverse
      masses, constant external forces (N);
    * ``law = (k, kind)``: the exponent and its specialisation (:func:`law_kind`);
    * ``sch = (kicks, drifts)``: the method's coefficients (:func:`method_coefficients`);
    * ``evs = (sgn, pending, plist, state)``: the event bookkeeping (``state[0] = 0`` and
      ``pending = 0`` for a fresh run; ``sgn`` must hold the overlap signs of ``u``, see
      :func:`overlap_signs`);
    * ``cfg = (refine, wmin, look, tail, margin)``: ``refine > 1`` turns the event
      detection and local refinement on (:func:`refine_step`).
    """
    u, v, a = st
    m, A, inv_m, fext = ch
    k, kind = law
    kicks, drifts = sch
    sgn = evs[0]
    state = evs[3]
    refine, wmin, look = cfg[0], cfg[1], cfg[2]
    ns = drifts.size
    detect = refine > 1
    b0 = kicks[0] * h
    n1 = u.size
    ev = np.empty(n1 if detect else 0, dtype=np.int64)
    horizon = look * h
    energy = np.empty(1)
    for j in range(n1):
        v[j] += b0 * a[j]
    full = False  # event test of the last pass: with predictions (see fused_pass_ev)
    free = True
    for j in range(n1):
        if fext[j] != 0.0:
            free = False
            break
    for s in range(nsteps):
        last = s == nsteps - 1
        for i in range(ns - 1):
            if free:
                fused_pass_free(u, v, A, inv_m, drifts[i] * h, kicks[i + 1] * h, k, kind)
            else:
                fused_pass(u, v, A, inv_m, fext, drifts[i] * h, kicks[i + 1] * h, k, kind)
        dk = drifts[ns - 1] * h
        ck = kicks[ns] * h
        nev = 0
        if last:
            _pass_final(u, v, a, m, A, inv_m, fext, dk, ck, k, kind, energy)
            if detect:
                nev = scan_events(u, v, A, sgn, ev, wmin, horizon)
        elif not (detect and n1 > 1):
            if free:
                fused_pass_free(u, v, A, inv_m, dk, ck + b0, k, kind)
            else:
                fused_pass(u, v, A, inv_m, fext, dk, ck + b0, k, kind)
            if detect:
                nev = scan_events(u, v, A, sgn, ev, wmin, horizon)
        else:
            if free:
                if full:
                    cnt, nf = _pass_free_ev_full(
                        u, v, A, inv_m, dk, ck + b0, k, kind, sgn, horizon, wmin
                    )
                else:
                    cnt, nf = _pass_free_ev_sign(
                        u, v, A, inv_m, dk, ck + b0, k, kind, sgn, horizon, wmin
                    )
            elif full:
                cnt, nf = _pass_ev_full(
                    u, v, A, inv_m, fext, dk, ck + b0, k, kind, sgn, horizon, wmin
                )
            else:
                cnt, nf = _pass_ev_sign(
                    u, v, A, inv_m, fext, dk, ck + b0, k, kind, sgn, horizon, wmin
                )
            if full:
                if cnt > 0:
                    nev = _list_events(u, v, A, sgn, ev, wmin, horizon)
            elif cnt > 0 or nf > 0:
                nev = scan_events(u, v, A, sgn, ev, wmin, horizon)
            full = nf > 0
        if detect and (nev > 0 or state[0] > 0):
            refine_step(st, ch, law, sch, h, not last, evs, ev, nev, cfg)
            if last:
                energy[0] = energy_kernel(u, v, m, A, k, fext)
    return energy[0]


@njit(cache=True)
def run_block(st, ch, law, sch, h, n_samples, every, out, i0, evs, cfg):  # pragma: no cover
    """``n_samples`` blocks of ``every`` steps (:func:`advance`), recording after each.

    ``out = (out_u, out_v, out_E)``: recorded ``out_u[i0+s]``, ``out_v[i0+s]`` (if
    ``out_v.shape[0] > 0``) and the energy ``out_E[i0+s]``: :func:`run_block_columns`
    with every particle of ``u``.
    """
    rec = (np.arange(st[0].size), out[0], out[1], out[2])
    run_block_columns(st, ch, law, sch, h, n_samples, every, rec, i0, evs, cfg)


@njit(cache=True)
def run_block_columns(st, ch, law, sch, h, n_samples, every, rec, i0, evs, cfg):  # pragma: no cover
    """``n_samples`` blocks of ``every`` steps (:func:`advance`), recording after each
    the particles ``cols`` that lie in the integrated arrays.

    ``rec = (cols, out_u, out_v, out_E)``: recorded ``out_u[i0+s, q] = u[cols[q]]`` (and
    ``out_v`` if ``out_v.shape[0] > 0``) for ``cols[q] < u.size`` (the others are left to
    the caller: the particles outside a local start-up window), and the energy
    ``out_E[i0+s]``. The other arguments as in :func:`advance`.
    """
    u, v = st[0], st[1]
    cols, out_u, out_v, out_E = rec
    n1 = u.size
    rec_v = out_v.shape[0] > 0
    for s in range(n_samples):
        e = advance(st, ch, law, sch, h, every, evs, cfg)
        r = i0 + s
        for q in range(cols.size):
            p = cols[q]
            if p < n1:
                out_u[r, q] = u[p]
                if rec_v:
                    out_v[r, q] = v[p]
        out_E[r] = e
