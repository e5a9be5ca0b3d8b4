"""Compiled integrator for dissipative contact laws and drag (velocity-dependent forces).

The equations of motion are eq. (motion) with a contact law of :mod:`lwa.chain.contacts`
and an optional on-site drag,

    m_j u_j'' = F_{j-1} - F_j + f_j - C u_j',
    F_c = max(0, F_el(delta_c) + F_damp(delta_c, w_c))  while delta_c > 0, else 0,

with ``w_c = u_c' - u_{c+1}'``. The symplectic schemes of :mod:`lwa.chain.kernels`
assume forces of the positions alone, so this path uses the classical fourth-order
Runge-Kutta method on ``(u, v, W_c, Q_j)``: ``W_c`` is the work of contact c's total
force on its relative motion, ``d W_c/dt = F_c w_c`` (constant while the force is zero,
so no singular integrand at an opening), and the energy dissipated in the contact is
``W_c - A_c delta_c^(k+1)/(k+1)``; ``Q_j`` is the drag's, ``d Q_j/dt = C v_j^2``. They
are integrated to the method's order with the motion, so kinetic + elastic + dissipated
energy closes to the integrator's accuracy. A piston (:mod:`lwa.chain.piston`) is
particle 0 with ``1/m_0 = 0``; its drag slot ``Q_0`` then holds its work,
``d Q_0/dt = F_0 v_0`` (:func:`_piston_stage`, :func:`_piston_window`).

A step is four passes over the chain (one per stage), each computing the stage state,
the contact forces and the accelerations; each also compares every contact's regime
(0: no force, open or clipped; 1: pushing; 3: pushing with ``w < 0`` for the power law,
whose ``|w|^alpha`` is not smooth at ``w = 0``) with the one stored at the step's start.

Contact events
--------------
Where a contact's regime changes (an event) the force is not smooth: it closes
(``F ~ (t - t*)^k``, and ``(t - t*)^(k-1)`` for the viscoelastic law; a jump for the
dashpot), is clipped (a kink) or, for the power law, ``w`` changes sign. Such a step is
integrated again on a window of beads around the contact (``c - M .. c + 1 + M``,
``M = 5``: the four stages reach 4 beads), the two beads just outside following the
quintic Hermite interpolant of their coarse step. In the window the step is split into
``refine`` sub-steps, and a sub-step in which a regime changes is split at the event,
located by the Illinois method on the contact's switching function (``min(delta /
delta_ref, F_pre / F_ref)`` with ``F_pre`` the force before the clip, or ``w``) to
``1e-13`` of a step. After a closing at ``t*`` the window is integrated in the variable
``s`` with ``t = t* + tau s^4`` for ``tau`` (default one shortest contact
period, ``4 refine tau / dt`` uniform steps in s per unit s, never coarser than the
sub-steps; at stage states with ``delta <= 0`` the contact that just closed uses its
pushing branch): ``delta^(1/2)``, ``delta^(3/2)`` and the dashpot's jump are then smooth
in s, so the integration keeps its order through the closing
(tests/chain/test_dissipative.py measures the slope). Events at a relative speed below
``event_speed`` (the soft closings ahead of a pulse, the chatter of a wake) are neither
located nor refined, as in :mod:`lwa.chain.kernels`. The steps within ``tau`` after a
closing are refined the same way (the pending contacts). Openings are clip events for
the viscoelastic and dashpot laws (the total force reaches zero before the overlap does)
and need only their location;
the elastic and Hunt-Crossley openings at ``delta = 0`` and the power law's ``w = 0``
are located but integrated in plain sub-steps (their singular side precedes the event).

Kernels are built by :func:`make_stepper` (a factory closing over the law's constants
around the compiled kernel, which takes them as one array and is cached on disk); the
state is a few arrays: ``u, v``, ``en`` (rows ``W_c`` and ``Q_j``),
``par`` (rows ``A``, ``1/m``, ``f``, the law's ``p1`` and ``p2`` per contact), ``reg``
(regimes), ``tstar`` (last closing time of each contact) and the scratch ``work``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["make_stepper", "new_state", "MARGIN"]

#: Beads refined on each side of an event contact.
MARGIN = 5

# cfg entries
_H, _TAU, _REF, _DREF, _FREF, _T, _WMIN = 0, 1, 2, 3, 4, 5, 6


@njit(cache=True, inline="always")
def _contact(d, w, Aj, p1, p2, code, kind, k):  # pragma: no cover - compiled
    """(total force, elastic force, force before the clip) of one contact."""
    if d <= 0.0 or Aj == 0.0:
        return 0.0, 0.0, math.inf
    if kind == 0:
        s = math.sqrt(d)
        fe = Aj * d * s
        dk1 = s
    elif kind == 1:
        fe = Aj * d * d
        dk1 = d
    else:
        fe = Aj * d**k
        dk1 = d ** (k - 1.0)
    if code == 1:
        g = fe + Aj * p1 * k * dk1 * w
    elif code == 2:
        g = fe + p1 * w
    elif code == 3:
        g = fe * (1.0 + p1 * w)
    elif code == 4:
        g = fe + p1 * math.copysign(abs(w) ** p2, w)
    elif code == 5:  # Tsuji: p1 = eta sqrt(m_eff A), damping ~ delta^((k-1)/2)
        g = fe + p1 * math.sqrt(dk1) * w
    else:
        g = fe
    return max(g, 0.0), fe, g


@njit(cache=True, inline="always")
def _regime(F, w, code):  # pragma: no cover - compiled
    if F <= 0.0:
        return 0
    if code == 4 and w < 0.0:
        return 3
    return 1


@njit(cache=True)
def _stage(u0, v0, aU, aV, cf, par, law, aout, pw, qw, reg):  # pragma: no cover
    """One RK4 stage over the chain at ``U = u0 + cf0 v0 + cf1 aU``, ``V = v0 + cf2 aV``:
    accelerations into ``aout``, powers ``pw`` (contacts) and ``qw`` (drag) accumulated
    with weight ``cf3`` (``cf4 = 1``: overwritten); returns the count of contacts whose
    regime differs from ``reg``."""
    code = int(law[0])
    kind = int(law[1])
    k = law[2]
    drag = law[3]
    cu, cuu, cv, wp = cf[0], cf[1], cf[2], cf[3]
    first = cf[4] > 0.0
    A = par[0]
    im = par[1]
    fx = par[2]
    q1 = par[3]
    q2 = par[4]
    n1 = u0.size
    Uc = u0[0] + cu * v0[0] + cuu * aU[0]
    Vc = v0[0] + cv * aV[0]
    fa = 0.0
    cnt = 0
    for c in range(n1):
        if c < n1 - 1:
            Un = u0[c + 1] + cu * v0[c + 1] + cuu * aU[c + 1]
            Vn = v0[c + 1] + cv * aV[c + 1]
            d = Uc - Un
            w = Vc - Vn
        else:
            Un = 0.0
            Vn = 0.0
            d = Uc
            w = Vc
        F, fe, g = _contact(d, w, A[c], q1[c], q2[c], code, kind, k)
        aout[c] = (fa - F + fx[c] - drag * Vc) * im[c]
        P = F * w
        Q = drag * Vc * Vc
        if first:
            pw[c] = P
            qw[c] = Q
        else:
            pw[c] += wp * P
            qw[c] += wp * Q
        cnt += _regime(F, w, code) != reg[c]
        fa = F
        Uc = Un
        Vc = Vn
    if im[0] == 0.0:  # a piston (lwa.chain.piston): its drag slot holds its power F_0 V
        _piston_stage(u0, v0, aU, aV, cf, par, law, qw)
    return cnt


@njit(cache=True)
def _piston_stage(u0, v0, aU, aV, cf, par, law, qw):  # pragma: no cover - compiled
    """Replace the drag power of particle 0 in ``qw`` (a stage of :func:`_stage`) by the
    power ``F_0 V`` of a piston (``1/m_0 = 0``: no acceleration, no drag on the chain)."""
    cu, cuu, cv, wp = cf[0], cf[1], cf[2], cf[3]
    U0 = u0[0] + cu * v0[0] + cuu * aU[0]
    V0 = v0[0] + cv * aV[0]
    U1 = u0[1] + cu * v0[1] + cuu * aU[1]
    V1 = v0[1] + cv * aV[1]
    F = _contact(U0 - U1, V0 - V1, par[0, 0], par[3, 0], par[4, 0], int(law[0]), int(law[1]),
                 law[2])[0]  # fmt: skip
    if cf[4] > 0.0:
        qw[0] = F * V0
    else:
        qw[0] += wp * (F * V0 - law[3] * V0 * V0)


@njit(cache=True)
def _coarse(u, v, en, work, par, law, h, reg):  # pragma: no cover - compiled
    """One RK4 step of the whole chain from (u, v) into work[0], work[1] (u, v untouched);
    en += the step's dissipated energies. Returns (mismatches at the start, in the step)."""
    a1, a2, a3, a4 = work[2], work[3], work[4], work[5]
    pw, qw = work[6], work[7]
    cf = np.zeros(5)
    cf[4] = 1.0
    c1 = _stage(u, v, a1, a1, cf, par, law, a1, pw, qw, reg)
    cf[:] = (0.5 * h, 0.0, 0.5 * h, 2.0, 0.0)
    c2 = _stage(u, v, a1, a1, cf, par, law, a2, pw, qw, reg)
    cf[:] = (0.5 * h, 0.25 * h * h, 0.5 * h, 2.0, 0.0)
    c3 = _stage(u, v, a1, a2, cf, par, law, a3, pw, qw, reg)
    cf[:] = (h, 0.5 * h * h, h, 1.0, 0.0)
    c4 = _stage(u, v, a2, a3, cf, par, law, a4, pw, qw, reg)
    u1, v1 = work[0], work[1]
    h6 = h / 6.0
    hh6 = h * h / 6.0
    for j in range(u.size):
        u1[j] = u[j] + h * v[j] + hh6 * (a1[j] + a2[j] + a3[j])
        v1[j] = v[j] + h6 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j])
        en[0, j] += h6 * pw[j]
        en[1, j] += h6 * qw[j]
    return c1, c2 + c3 + c4


@njit(cache=True)
def _regime_of(u, v, j, par, law):  # pragma: no cover - compiled
    """Regime of contact j in the state (u, v)."""
    n1 = u.size
    d = u[j] - u[j + 1] if j < n1 - 1 else u[j]
    w = v[j] - v[j + 1] if j < n1 - 1 else v[j]
    F, fe, g = _contact(d, w, par[0, j], par[3, j], par[4, j], int(law[0]), int(law[1]), law[2])
    return _regime(F, w, int(law[0]))


@njit(cache=True)
def _acc_at(u, v, j, par, law):  # pragma: no cover - compiled
    """Acceleration of particle j in the state (u, v)."""
    n1 = u.size
    code, kind, k = int(law[0]), int(law[1]), law[2]
    fa = 0.0
    if j > 0:
        fa = _contact(
            u[j - 1] - u[j], v[j - 1] - v[j], par[0, j - 1], par[3, j - 1], par[4, j - 1],
            code, kind, k,
        )[0]  # fmt: skip
    d = u[j] - u[j + 1] if j < n1 - 1 else u[j]
    w = v[j] - v[j + 1] if j < n1 - 1 else v[j]
    f = _contact(d, w, par[0, j], par[3, j], par[4, j], code, kind, k)[0]
    return (fa - f + par[2, j] - law[3] * v[j]) * par[1, j]


@njit(cache=True, inline="always")
def _quintic(h, th, y0, v0, a0, y1, v1, a1):  # pragma: no cover - compiled
    """Position and velocity at ``th`` of the quintic Hermite interpolant on [0, h]."""
    s = th / h
    s2 = s * s
    s3 = s2 * s
    s4 = s3 * s
    s5 = s4 * s
    h00 = 1 - 10 * s3 + 15 * s4 - 6 * s5
    h10 = s - 6 * s3 + 8 * s4 - 3 * s5
    h20 = 0.5 * (s2 - 3 * s3 + 3 * s4 - s5)
    h01 = 10 * s3 - 15 * s4 + 6 * s5
    h11 = -4 * s3 + 7 * s4 - 3 * s5
    h21 = 0.5 * (s3 - 2 * s4 + s5)
    y = h00 * y0 + h10 * h * v0 + h20 * h * h * a0 + h01 * y1 + h11 * h * v1 + h21 * h * h * a1
    d00 = (-30 * s2 + 60 * s3 - 30 * s4) / h
    d10 = 1 - 18 * s2 + 32 * s3 - 15 * s4
    d20 = 0.5 * h * (2 * s - 9 * s2 + 12 * s3 - 5 * s4)
    d01 = (30 * s2 - 60 * s3 + 30 * s4) / h
    d11 = -12 * s2 + 28 * s3 - 15 * s4
    d21 = 0.5 * h * (3 * s2 - 8 * s3 + 5 * s4)
    vv = d00 * y0 + d10 * v0 + d20 * a0 + d01 * y1 + d11 * v1 + d21 * a1
    return y, vv


@njit(cache=True)
def _wderiv(U, V, wp, law, gl, gh, fc, dV, dE, dQ):  # pragma: no cover - compiled
    """Window derivatives: accelerations of the non-ghost particles, contact powers
    (contacts 0..L-2, and L-1 unless the last particle is a ghost), drag powers."""
    L = U.size
    code, kind, k, drag = int(law[0]), int(law[1]), law[2], law[3]
    fa = 0.0
    last = L - 2 if gh else L - 1
    for c in range(last + 1):
        if c < L - 1:
            d = U[c] - U[c + 1]
            w = V[c] - V[c + 1]
        else:
            d = U[c]
            w = V[c]
        if c == fc and d <= 0.0:  # just closed: the pushing branch at delta = 0+
            F, fe, g = _contact(1e-300, w, wp[0, c], wp[3, c], wp[4, c], code, kind, k)
        else:
            F, fe, g = _contact(d, w, wp[0, c], wp[3, c], wp[4, c], code, kind, k)
        dE[c] = F * w
        dV[c] = (fa - F + wp[2, c] - drag * V[c]) * wp[1, c]
        dQ[c] = drag * V[c] * V[c]
        fa = F
    if gh:
        dV[L - 1] = 0.0
        dE[L - 1] = 0.0
        dQ[L - 1] = 0.0
    if gl:
        dV[0] = 0.0
        dQ[0] = 0.0
    elif wp[1, 0] == 0.0:  # particle 0 is a piston: its power F_0 V (see _piston_stage)
        dQ[0] = _piston_window(U, V, wp, law, fc) * V[0]


@njit(cache=True)
def _piston_window(U, V, wp, law, fc):  # pragma: no cover - compiled
    """Force of window contact 0 on the piston (as :func:`_wderiv` computes it)."""
    d = U[0] - U[1]
    if fc == 0 and d <= 0.0:
        d = 1e-300
    return _contact(d, V[0] - V[1], wp[0, 0], wp[3, 0], wp[4, 0], int(law[0]), int(law[1]),
                    law[2])[0]  # fmt: skip


@njit(cache=True)
def _set_ghosts(U, V, t, gd, gl, gh, h):  # pragma: no cover - compiled
    L = U.size
    if gl:
        U[0], V[0] = _quintic(h, t, gd[0], gd[1], gd[2], gd[3], gd[4], gd[5])
    if gh:
        U[L - 1], V[L - 1] = _quintic(h, t, gd[6], gd[7], gd[8], gd[9], gd[10], gd[11])


@njit(cache=True)
def _wint(y, ta, tb, ts, fc, cfg, wp, law, gd, gl, gh, sc):  # pragma: no cover - compiled
    """Integrate the window state ``y`` (rows U, V, E, Q) from ta to tb (times within
    the coarse step); ``ts`` the latest closing (relative time; -inf: none): within
    ``tau`` after it the variable s of ``t = ts + tau s^4`` is stepped uniformly; ``fc``
    the window contact that closed at ts in this step (its pushing branch is used at
    stage states with ``delta <= 0``), or -1."""
    h, tau, r = cfg[_H], cfg[_TAU], cfg[_REF]
    if tb <= ta:
        return
    L = y.shape[1]
    n_plain = max(1, int(math.ceil(r * (tb - ta) / h - 1e-9)))
    mapped = ta - ts < tau
    if mapped:
        sa = (max(ta - ts, 0.0) / tau) ** 0.25
        sb = ((tb - ts) / tau) ** 0.25
        ns = max(n_plain, int(math.ceil((sb - sa) * 4.0 * r * tau / h - 1e-9)))
        ds = (sb - sa) / ns
    else:
        sa = ta
        ns = n_plain
        ds = (tb - ta) / ns
    U, V, E, Q = y[0], y[1], y[2], y[3]
    Us, Vs = sc[0], sc[1]
    kU, kV, kE, kQ = sc[2:6], sc[6:10], sc[10:14], sc[14:18]
    dV, dE, dQ = sc[18], sc[19], sc[20]
    cs = (0.0, 0.5, 0.5, 1.0)
    for i in range(ns):
        s0 = sa + i * ds
        for st in range(4):
            s = s0 + cs[st] * ds
            if mapped:
                s2 = s * s
                t = ts + tau * s2 * s2
                jac = 4.0 * tau * s2 * s
            else:
                t = s
                jac = 1.0
            for j in range(L):
                if st == 0:
                    Us[j] = U[j]
                    Vs[j] = V[j]
                else:
                    Us[j] = U[j] + cs[st] * ds * kU[st - 1, j]
                    Vs[j] = V[j] + cs[st] * ds * kV[st - 1, j]
            _set_ghosts(Us, Vs, t, gd, gl, gh, h)
            _wderiv(Us, Vs, wp, law, gl, gh, fc, dV, dE, dQ)
            for j in range(L):
                kU[st, j] = jac * Vs[j]
                kV[st, j] = jac * dV[j]
                kE[st, j] = jac * dE[j]
                kQ[st, j] = jac * dQ[j]
        for j in range(L):
            U[j] += ds / 6.0 * (kU[0, j] + 2.0 * kU[1, j] + 2.0 * kU[2, j] + kU[3, j])
            V[j] += ds / 6.0 * (kV[0, j] + 2.0 * kV[1, j] + 2.0 * kV[2, j] + kV[3, j])
            E[j] += ds / 6.0 * (kE[0, j] + 2.0 * kE[1, j] + 2.0 * kE[2, j] + kE[3, j])
            Q[j] += ds / 6.0 * (kQ[0, j] + 2.0 * kQ[1, j] + 2.0 * kQ[2, j] + kQ[3, j])
    t_end = ts + tau * (sa + ns * ds) ** 4 if mapped else tb
    _set_ghosts(U, V, t_end, gd, gl, gh, h)


@njit(cache=True)
def _wstate(y, c, wp, law, cfg):  # pragma: no cover - compiled
    """(regime, switching function, overlap, rate) of window contact c in y."""
    U, V = y[0], y[1]
    L = U.size
    d = U[c] - U[c + 1] if c < L - 1 else U[c]
    w = V[c] - V[c + 1] if c < L - 1 else V[c]
    code = int(law[0])
    F, fe, g = _contact(d, w, wp[0, c], wp[3, c], wp[4, c], code, int(law[1]), law[2])
    reg = _regime(F, w, code)
    psi = d / cfg[_DREF]
    if d > 0.0:
        psi = min(psi, g / cfg[_FREF])
    return reg, psi, d, w


@njit(cache=True)
def _locate(y0, ta, tb, ts, fc, c, r0, r1, cfg, wp, law, gd, gl, gh, sc, ytr):  # pragma: no cover
    """Earliest time in (ta, tb] at which window contact c leaves regime r0 (Illinois on
    its switching function); returns it, ``ytr`` holding the state just after it."""
    wsign = int(law[0]) == 4 and r0 + r1 == 4  # 1 <-> 3: the sign of w
    _, p, d, w = _wstate(y0, c, wp, law, cfg)
    plo = w if wsign else p
    if plo == 0.0 and not wsign:
        ytr[:] = y0
        return ta
    lo, hi = ta, tb
    ytr[:] = y0
    _wint(ytr, ta, tb, ts, fc, cfg, wp, law, gd, gl, gh, sc)
    _, p, d, w = _wstate(ytr, c, wp, law, cfg)
    phi = w if wsign else p
    yhi = ytr.copy()
    side = 0
    for _ in range(80):
        if hi - lo <= 1e-13 * cfg[_H] or phi == plo:
            break
        th = (lo * phi - hi * plo) / (phi - plo)
        if not (lo < th < hi):
            th = 0.5 * (lo + hi)
        ytr[:] = y0
        _wint(ytr, ta, th, ts, fc, cfg, wp, law, gd, gl, gh, sc)
        _, p, d, w = _wstate(ytr, c, wp, law, cfg)
        q = w if wsign else p
        if (q > 0.0) == (phi > 0.0) and q != 0.0:
            hi = th
            phi = q
            yhi[:] = ytr
            if side == 1:
                plo *= 0.5
            side = 1
        else:
            lo = th
            plo = q
            if side == -1:
                phi *= 0.5
            side = -1
    ytr[:] = yhi
    return hi


@njit(cache=True)
def _window(u, v, en, work, par, law, cfg, reg, tstar, lo, hi, new):  # pragma: no cover
    """Integrate particles lo..hi again over the step (see the module docstring);
    returns the number of closings found (their contacts in ``new``)."""
    n = u.size - 1
    h, t0 = cfg[_H], cfg[_T]
    gl = lo > 0
    gh = hi < n
    g0 = lo - 1 if gl else lo
    g1 = hi + 1 if gh else hi
    L = g1 - g0 + 1
    u1, v1, a1 = work[0], work[1], work[2]
    pw, qw = work[6], work[7]
    wp = np.empty((5, L))
    for i in range(5):
        for j in range(L):
            wp[i, j] = par[i, g0 + j]
    gd = np.zeros(12)
    if gl:
        gd[0], gd[1], gd[2] = u[g0], v[g0], a1[g0]
        gd[3], gd[4], gd[5] = u1[g0], v1[g0], _acc_at(u1, v1, g0, par, law)
    if gh:
        gd[6], gd[7], gd[8] = u[g1], v[g1], a1[g1]
        gd[9], gd[10], gd[11] = u1[g1], v1[g1], _acc_at(u1, v1, g1, par, law)
    y = np.zeros((4, L))
    for j in range(L):
        y[0, j] = u[g0 + j]
        y[1, j] = v[g0 + j]
    sc = np.empty((21, L))
    yb = np.empty((4, L))
    ytr = np.empty((4, L))
    best = np.empty((4, L))
    c_lo = 1 if gl else 0  # window contacts checked for events: both particles real
    c_hi = L - 2 if gh else L - 1
    rw = np.empty(L, dtype=np.int8)
    ts = -math.inf
    fc = -1
    for c in range(L):
        if tstar[g0 + c] - t0 > ts and c_lo <= c <= c_hi:
            ts = tstar[g0 + c] - t0
        rw[c] = reg[g0 + c]
    r = cfg[_REF]
    nnew = 0
    ta = 0.0
    guard = 0
    while ta < h and guard < 10000:
        guard += 1
        tb = min(h, (math.floor(ta / h * r + 1e-9) + 1.0) * h / r)
        yb[:] = y
        _wint(yb, ta, tb, ts, fc, cfg, wp, law, gd, gl, gh, sc)
        tev = math.inf
        cev = -1
        for c in range(c_lo, c_hi + 1):
            rb, _, _, wb = _wstate(yb, c, wp, law, cfg)
            if rb != rw[c] and abs(wb) <= cfg[_WMIN]:
                rw[c] = rb  # too slow to matter: not located
            elif rb != rw[c]:
                te = _locate(y, ta, tb, ts, fc, c, rw[c], rb, cfg, wp, law, gd, gl, gh, sc, ytr)
                if te < tev:
                    tev = te
                    cev = c
                    best[:] = ytr
        if cev < 0:
            y[:] = yb
            ta = tb
            continue
        y[:] = best
        r_new = _wstate(y, cev, wp, law, cfg)[0]
        if r_new == rw[cev]:  # at the boundary itself: the regime after it
            r_new = _wstate(yb, cev, wp, law, cfg)[0]
        d_before = rw[cev] == 0
        rw[cev] = r_new
        if cev == fc:
            fc = -1
        if d_before and r_new != 0:
            # a closing if the overlap is (about) zero here: a singular point for the map
            dd = _wstate(y, cev, wp, law, cfg)[2]
            if dd <= 1e-6 * cfg[_DREF]:
                ts = tev
                fc = cev
                tstar[g0 + cev] = t0 + tev
                new[nnew] = g0 + cev
                nnew += 1
        ta = tev
    # write back
    for j in range(lo, hi + 1):
        u1[j] = y[0, j - g0]
        v1[j] = y[1, j - g0]
        en[1, j] += y[3, j - g0] - h / 6.0 * qw[j]
    for c in range(g0, hi + 1):
        en[0, c] += y[2, c - g0] - h / 6.0 * pw[c]
    for c in range(g0, hi + 1):
        reg[c] = _regime_of(u1, v1, c, par, law)
    return nnew


@njit(cache=True)
def _refine(u, v, en, work, par, law, cfg, reg, tstar, plist, ist, scan):  # pragma: no cover
    """Refine the step just taken around its events and the pending closings."""
    n1 = u.size
    n = n1 - 1
    h, t0, tau = cfg[_H], cfg[_T], cfg[_TAU]
    u1, v1, a1, a2, a3 = work[0], work[1], work[2], work[3], work[4]
    mark = np.zeros(n1, dtype=np.bool_)
    Us = np.empty(n1)
    Vs = np.empty(n1)
    wmin = cfg[_WMIN]
    for st in range(4 if scan else 0):
        for j in range(n1):
            if st == 0:
                Us[j] = u[j] + 0.5 * h * v[j]
                Vs[j] = v[j] + 0.5 * h * a1[j]
            elif st == 1:
                Us[j] = u[j] + 0.5 * h * v[j] + 0.25 * h * h * a1[j]
                Vs[j] = v[j] + 0.5 * h * a2[j]
            elif st == 2:
                Us[j] = u[j] + h * v[j] + 0.5 * h * h * a2[j]
                Vs[j] = v[j] + h * a3[j]
            else:
                Us[j] = u1[j]
                Vs[j] = v1[j]
        for c in range(n1):
            if not mark[c] and _regime_of(Us, Vs, c, par, law) != reg[c]:
                w = Vs[c] - Vs[c + 1] if c < n else Vs[c]
                if abs(w) > wmin:  # slower events: their force is too small to matter
                    mark[c] = True
                elif st == 3:
                    reg[c] = _regime_of(Us, Vs, c, par, law)
    npend = ist[0]
    for i in range(npend):
        mark[plist[i]] = True
    M = MARGIN
    new = np.empty(n1, dtype=np.int64)
    nnew = 0
    c = 0
    while c < n1:
        if not mark[c]:
            c += 1
            continue
        lo = max(0, c - M)
        hi = min(n, c + 1 + M)
        c2 = c + 1
        while c2 < n1 and c2 - M - hi <= 2 * M:
            if mark[c2]:
                hi = min(n, c2 + 1 + M)
            c2 += 1
        nnew += _window(u, v, en, work, par, law, cfg, reg, tstar, lo, hi, new[nnew:])
        ist[2] += 1
        c = c2
    ist[1] += 1
    # pending closings: still within tau after the step
    j = 0
    for i in range(npend):
        p = plist[i]
        if tstar[p] + tau > t0 + h:
            plist[j] = p
            j += 1
    for i in range(nnew):
        p = new[i]
        dup = False
        for q in range(j):
            if plist[q] == p:
                dup = True
                break
        if not dup and tstar[p] + tau > t0 + h:
            plist[j] = p
            j += 1
    ist[0] = j
    ist[3] += nnew


@njit(cache=True)
def _late(u, v, par, law, cfg, reg, tstar, plist, ist, t):  # pragma: no cover - compiled
    """Regimes that changed unseen (within round-off of a step end): stored anew; a
    contact that closed becomes pending from t."""
    for c in range(u.size):
        r = _regime_of(u, v, c, par, law)
        if r != reg[c]:
            w = v[c] - v[c + 1] if c < u.size - 1 else v[c]
            if reg[c] == 0 and abs(w) > cfg[_WMIN]:
                tstar[c] = t
                dup = False
                for q in range(ist[0]):
                    if plist[q] == c:
                        dup = True
                if not dup:
                    plist[ist[0]] = c
                    ist[0] += 1
            reg[c] = r


@njit(cache=True)
def advance_rk4(u, v, en, work, par, law, cfg, reg, tstar, plist, ist, nsteps):  # pragma: no cover
    """``nsteps`` RK4 steps of size cfg[0] with event refinement (``cfg[2] > 0``);
    cfg[5] is the time, advanced."""
    h = cfg[_H]
    detect = cfg[_REF] > 0
    for _ in range(nsteps):
        c1, cnt = _coarse(u, v, en, work, par, law, h, reg)
        if detect and c1 > 0:
            _late(u, v, par, law, cfg, reg, tstar, plist, ist, cfg[_T])
            cnt = 1
        if detect and (cnt > 0 or ist[0] > 0):
            _refine(u, v, en, work, par, law, cfg, reg, tstar, plist, ist, cnt > 0)
        u[:] = work[0]
        v[:] = work[1]
        cfg[_T] += h


def new_state(n1: int):
    """Scratch and bookkeeping arrays for :func:`advance_rk4` on n1 particles."""
    return {
        "en": np.zeros((2, n1)),
        "work": np.zeros((8, n1)),
        "reg": np.zeros(n1, dtype=np.int8),
        "tstar": np.full(n1, -np.inf),
        "plist": np.zeros(n1, dtype=np.int64),
        "ist": np.zeros(4, dtype=np.int64),
    }


def make_stepper(code: int, k: float, drag: float, method: str = "rk4"):
    """A compiled stepper for a dissipative law (the factory of this module).

    Parameters
    ----------
    code : int
        Kernel code of the law (:func:`lwa.chain.contacts.law_code`).
    k : float
        Contact exponent.
    drag : float
        On-site drag C (kg/s).
    method : {"rk4"}
        The integrator (classical fourth-order Runge-Kutta).

    Returns
    -------
    callable
        ``step(u, v, state, par, cfg, nsteps)``: advances ``nsteps`` steps in place;
        ``state`` from :func:`new_state`, ``par`` the per-contact rows, ``cfg``
        ``[dt, tau, refine, delta_ref, F_ref, t]``.
    """
    if method != "rk4":
        raise ValueError(f"method={method!r} is not allowed for a dissipative law; use 'rk4'")
    from .methods import law_kind

    return _stepper(int(code), int(law_kind(k)), float(k), float(drag))


def _stepper(code: int, kind: int, k: float, drag: float):
    # A Python closure over the law's constants around the compiled kernel: a numba
    # closure would be compiled again in every process (it cannot be cached on disk;
    # about 10 s per law on a loaded 2-core machine), the cached kernel once.
    law = np.array([float(code), float(kind), k, drag])

    def run(u, v, state, par, cfg, nsteps):
        s = state
        advance_rk4(u, v, s["en"], s["work"], par, law, cfg, s["reg"], s["tstar"], s["plist"],
                    s["ist"], nsteps)  # fmt: skip

    run.law = (code, kind, k, drag)
    return run


#: Default steps per shortest contact period of the dissipative path (RK4), chosen so
#: that the default runs close their energy balance to 1e-8 (docs/dissipation.md).
DEFAULT_STEPS_PER_PERIOD = 200

#: Default sub-steps per step in a refined window, and the length of the mapped
#: integration after a closing in shortest contact periods.
DEFAULT_REFINE = 4
DEFAULT_TAU_PERIODS = 1.0


def _piston_energy(m, u, v, A, k, fext, en):
    """(balance, dissipated, kinetic + elastic) of a piston-driven chain.

    The balance is kinetic + elastic - external work potential + dissipated - W_p of the
    beads (particles 1..n), ``W_p = en[1, 0] = int F_0 V dt`` the piston's work (the
    drag slot of particle 0, :func:`_piston_stage`); it stays at its initial value.
    """
    from .statics import potential_energy_numpy

    kin = 0.5 * float(np.sum(m[1:] * v[1:] * v[1:]))
    pot = float(potential_energy_numpy(u, A, k))
    diss = float(en[0].sum() + en[1, 1:].sum()) - pot
    bal = kin + pot - float(np.sum(fext[1:] * u[1:])) + diss - float(en[1, 0])
    return bal, diss, kin + pot


def _contact_energies(u, A, k):
    d = np.maximum(u - np.append(u[1:], 0.0), 0.0)
    return A * d ** (k + 1.0) / (k + 1.0)


def run_dissipative(chain, law, drag, excitation, *, dt, n_steps, every, period,
                    record_velocities=True, refine=DEFAULT_REFINE,
                    tau_periods=DEFAULT_TAU_PERIODS, event_speed=None,
                    force_scale=1.0):  # fmt: skip
    """Integrate a chain with a dissipative law (see the module docstring), started by
    ``excitation`` (an :class:`lwa.chain.Excitation`: its initial state from the static
    equilibrium, and its velocity, m/s, which sets the law's parameters).

    ``force_scale`` (N) scales the switching functions of the event location (the
    impact force estimate, :func:`lwa.chain.simulate.estimate_peak_force`).
    ``piston=True``: particle 0 is a piston moving at ``velocity`` (:mod:`lwa.chain.piston`;
    ``i_kick`` must be 0), and ``energy`` subtracts its work (:func:`_piston_energy`).

    Returns a dict of the record: ``u``, ``v``, ``energy`` (kinetic + elastic - external
    work potential + dissipated, J; with a piston minus its work), ``dissipated`` (J, per
    sample), ``per_contact`` (J, dissipated in each contact by the end), ``drag_J``,
    ``piston_work`` (J, by the end; 0 without a piston), ``static``, ``p1``, ``p2``,
    ``counters`` and ``wall_time``.
    """
    import time

    from .statics import potential_energy_numpy, static_state

    st = static_state(chain)
    n1 = chain.n_beads + 1
    m = np.ascontiguousarray(chain.masses, dtype=float)
    A = np.ascontiguousarray(chain.stiffness, dtype=float)
    k = float(chain.exponent)
    fext = np.ascontiguousarray(chain.external_forces, dtype=float)
    velocity = excitation.velocity
    p1, p2, code = law.contact_parameters(chain, velocity)
    par = np.ascontiguousarray(np.stack([A, 1.0 / m, fext, p1, p2]))
    u, v = excitation.initial_state(chain, st)
    piston = excitation.prescribed
    if piston:  # infinite mass: never accelerated, u_0 = u_0(0) + V t
        par[1, 0] = 0.0
    stepper = make_stepper(code, k, float(drag))
    event_speed = 1e-3 * velocity if event_speed is None else float(event_speed)
    state = new_state(n1)
    # regimes of the static state (contacts loaded by gravity / precompression push)
    from .contacts import _forces

    lower = np.append(u[1:], 0.0)
    F0, _ = _forces(code, u - lower, v - np.append(v[1:], 0.0), A, k, p1, p2)
    state["reg"][:] = (F0 > 0).astype(np.int8)
    fref = max(float(force_scale), 1e-300)
    Amax = float(np.max(A[A > 0])) if np.any(A > 0) else 1.0
    dref = (fref / Amax) ** (1.0 / k)
    cfg = np.array([dt, tau_periods * period, float(refine), dref, fref, 0.0, event_speed])
    if refine <= 0:
        cfg[_REF] = 0.0
    n_samples = int(math.ceil(n_steps / every))
    rows = n_samples + 1
    out_u = np.empty((rows, n1))
    out_v = np.empty((rows, n1)) if record_velocities else None
    out_E = np.empty(rows)
    out_D = np.empty(rows)

    def energy():
        # en[0, c] is the work of contact c's total force on its relative motion,
        # W_c = int F_c w_c dt (constant while the force is zero, so no singular
        # integrand at an opening); the energy dissipated in it is W_c - its elastic
        # energy. en[1, j] is the drag's dissipated energy of particle j.
        kin = 0.5 * float(np.sum(m * v * v))
        pot = float(potential_energy_numpy(u, A, k))
        if piston:
            return _piston_energy(m, u, v, A, k, fext, state["en"])
        diss = float(state["en"].sum()) - pot
        return kin + pot - float(np.sum(fext * u)) + diss, diss, kin + pot

    e0, _, scale = energy()  # a piston's run: also the largest work it did (below)
    out_u[0] = u
    if record_velocities:
        out_v[0] = v
    out_E[0] = e0
    out_D[0] = 0.0
    t0 = time.perf_counter()
    for s in range(n_samples):
        stepper(u, v, state, par, cfg, every)
        out_u[s + 1] = u
        if record_velocities:
            out_v[s + 1] = v
        out_E[s + 1], out_D[s + 1], _ = energy()
        if piston:
            scale = max(scale, float(state["en"][1, 0]))
    wall = time.perf_counter() - t0
    ist = state["ist"]
    return {
        "u": out_u,
        "v": out_v,
        "energy": out_E,
        "dissipated": out_D,
        "per_contact": state["en"][0] - _contact_energies(u, A, k),
        "drag_J": float(state["en"][1, int(piston) :].sum()),
        "piston_work": float(state["en"][1, 0]) if piston else 0.0,
        "static": st,
        "p1": p1,
        "p2": p2,
        "scale": scale,
        "n_steps": n_samples * every,
        "counters": {
            "refined_steps": int(ist[1]),
            "refined_windows": int(ist[2]),
            "closings_located": int(ist[3]),
        },
        "wall_time": wall,
    }
