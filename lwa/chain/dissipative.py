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
particle 0 with ``1/m_0 = 0`` (its acceleration is zero in every pass and window); its
drag slot ``Q_0`` then holds its work, ``d Q_0/dt = F_0 v_0`` (:func:`_piston_power`
after a coarse step, :func:`_piston_window` in a window), and :func:`energies` subtracts
it.

A step is four passes over the chain (one per stage), each computing the stage state,
the contact forces and the accelerations in one loop (the contact above a particle is
carried in a register, as in :mod:`lwa.chain.kernels`); the fourth also forms the step's
end state and adds its energies. The steps alternate between two state buffers, so
nothing is copied or allocated in a step. Each pass also counts the contacts whose
regime (0: no force, open or clipped; 1: pushing; 3: pushing with ``w < 0`` for the
power law, whose ``|w|^alpha`` is not smooth at ``w = 0``) differs from the one stored
at the step's start: a comparison without stores or branches; only when a count is not
zero are the contacts listed (:func:`_refine`). For the viscoelastic, dashpot and
Hunt-Crossley laws (and drag alone) at k = 3/2 the force is evaluated without branches
(:func:`_force`: the other laws' terms multiplied by exact zeros, the same result to the
bit), and for the Tsuji law and the power law at k = 3/2 by their own branch-free
variants, so LLVM vectorises the passes. The power law's ``|w|^alpha`` is then, for an
exponent that is a multiple of 1/4 in [0, 4] (7/4 in the experiments), formed from
square roots and products (:func:`_qpow`, its 0/1 masks formed once per pass from the
exponent, law[6], not per contact; in the passes, the windows and the general
evaluation at every k alike, so all evaluate the same force to the bit; within a few ulp
of ``pow``); other exponents use ``pow``, and other k the general passes with the
branching evaluation. The two extra square roots
per contact and stage are what that law's passes cost beyond the others (their
throughput bounds a pass; a contact-by-contact restriction to the pushing contacts was
tried and was slower, the wake of a damped pulse keeping many contacts closed; so were
passes in blocks of 16-256 contacts that skip the law's roots in a block without an
overlapping contact: numba's nested loops were not vectorised, 2.2-4.5 us against 1.2
us per 1000 contacts of the flat pass with 10 % of the contacts closed).
``W_c`` and ``Q_j`` are accumulated per contact and particle (an array store each; a
sum over the chain would be a floating-point reduction, which LLVM does not vectorise
without reassociation). Recording and the
energies of a sample are compiled too (:func:`record_rk4`, :func:`energies`).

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
the viscoelastic, dashpot and power laws (the total force reaches zero before the overlap
does: a kink) and need only their location. The elastic and Hunt-Crossley (restitution)
laws open at ``delta = 0`` with a force ``~ (t* - t)^k`` before the event (their clip
cannot act first where only the contact's own force separates the beads: ``1 + alpha w``
stays positive), so that side is integrated in the variable s of ``t = te - tau_o s^2``
(``s^4`` at k other than 3/2 and 2), ``te`` the predicted opening: every
``_PREDICT_EVERY`` steps the pushing contacts separating faster than ``event_speed`` whose
overlap's second-order extrapolation (the start accelerations) is not positive within
``tau_o`` (default a quarter of the shortest period) plus those steps are listed
(:func:`_openings`, a branch-free count first), their estimate ``te`` renewed at each
step's start and their windows refined until the contact exerts no force. Without it
the order at these openings was 2.3-2.4 (tests/chain/test_dissipative.py). The power
law's ``w = 0`` is located but integrated in plain sub-steps.

Kernels are built by :func:`make_stepper` (a factory closing over the law's constants
around the compiled kernel, which takes them as one array and is cached on disk); the
state is a few arrays: ``u, v``, ``en`` (rows ``W_c`` and ``Q_j``),
``par`` (rows ``A``, ``1/m``, ``f``, the law's ``p1`` and ``p2`` per contact), ``reg``
(regimes), ``tstar`` (rows: last closing time and predicted opening time of each
contact), ``plist`` (rows: pending closings and predicted openings), ``ist`` (counters)
and the scratch ``work``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["make_stepper", "new_state", "MARGIN"]

#: Beads refined on each side of an event contact.
MARGIN = 5

# cfg entries
_H, _TAU, _REF, _DREF, _FREF, _T, _WMIN, _TAUO = 0, 1, 2, 3, 4, 5, 6, 7

#: Steps between two tests for openings ahead (:func:`_openings`).
_PREDICT_EVERY = 2


# _contact, _regime and _quintic are compiled once and called (LLVM inlines them where
# it pays), not inlined by numba into every pass variant and window function: that took
# 152 s of numba's compilation on the first damped run against 82 s so, with the same
# machine code in the branch-free passes (which do not call them) and the same results
# to the bit (docs/dissipation.md, "The first run compiles the kernels").
@njit(cache=True)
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
        x = abs(w)
        quarter = 0.0 <= p2 <= 4.0 and 4.0 * p2 == math.floor(4.0 * p2)
        xa = _qpow(x, p2) if quarter else x**p2
        g = fe + p1 * math.copysign(xa, w)
    elif code == 5:  # Tsuji: p1 = eta sqrt(m_eff A), damping ~ delta^((k-1)/2)
        g = fe + p1 * math.sqrt(dk1) * w
    else:
        g = fe
    return max(g, 0.0), fe, g


@njit(cache=True, inline="always")
def _qmasks(a):  # pragma: no cover - compiled
    """The exact 0/1 masks of :func:`_qpow_m` for an exponent ``a`` (computed once per
    pass, outside the loop over the contacts): the fractional part's four cases, then
    the integer part's five."""
    n = math.floor(a)
    f = a - n
    return (
        (f == 0.0) * 1.0, (f == 0.25) * 1.0, (f == 0.5) * 1.0, (f == 0.75) * 1.0,
        (n == 0.0) * 1.0, (n == 1.0) * 1.0, (n == 2.0) * 1.0, (n == 3.0) * 1.0,
        (n == 4.0) * 1.0,
    )  # fmt: skip


@njit(cache=True, inline="always")
def _qpow_m(x, m):  # pragma: no cover - compiled
    """``x^a`` for ``x >= 0`` from the masks ``m = _qmasks(a)`` of an exponent ``a``, a
    multiple of 1/4 in [0, 4]: square roots and products, without branches or ``pow``."""
    s = math.sqrt(x)
    q = math.sqrt(s)
    fr = m[0] * 1.0 + m[1] * q + m[2] * s + m[3] * (s * q)
    x2 = x * x
    ip = m[4] * 1.0 + m[5] * x + m[6] * x2 + m[7] * (x2 * x)
    return (ip + m[8] * (x2 * x2)) * fr


@njit(cache=True, inline="always")
def _qpow(x, a):  # pragma: no cover - compiled
    """``x^a`` for ``x >= 0`` and ``a`` a multiple of 1/4 in [0, 4] (the power law's
    exponent, 7/4 in the experiments): :func:`_qpow_m` with the masks of ``a``, so the
    passes vectorise; within a few ulp of ``x**a`` (tests/chain/test_dissipative.py)."""
    return _qpow_m(x, _qmasks(a))


@njit(cache=True)
def _regime(F, w, code):  # pragma: no cover - compiled
    if F <= 0.0:
        return 0
    if code == 4 and w < 0.0:
        return 3
    return 1


@njit(cache=True, inline="always")
def _force(d, w, Aj, q1, q2, code, kind, k, lin, mk):  # pragma: no cover - compiled
    """Total force of one contact. ``lin`` (1: laws 0-3, 2: the Tsuji law, 3: the power
    law with ``alpha`` a multiple of 1/4, at k = 3/2):
    branch-free, so the passes vectorise, with the floating-point operations of
    :func:`_contact` (the terms of the other laws are multiplied by exact zeros; the same
    force to the bit). ``mk``: the masks :func:`_qmasks` of the power law's exponent
    (the same at every contact, law[6]), formed once per pass."""
    if lin == 3:  # the power law, alpha a multiple of 1/4: q1 = gamma, mk its masks
        dp = max(d, 0.0)
        s = math.sqrt(dp)
        fe = Aj * dp * s
        g = fe + q1 * math.copysign(_qpow_m(abs(w), mk), w)
        return max(g, 0.0) * ((d > 0.0) & (Aj != 0.0))
    if lin == 2:  # Tsuji: q1 = eta sqrt(m_eff A), damping q1 delta^(1/4) w
        dp = max(d, 0.0)
        s = math.sqrt(dp)
        fe = Aj * dp * s
        g = fe + q1 * math.sqrt(s) * w
        return max(g, 0.0) * ((d > 0.0) & (Aj != 0.0))
    if lin:
        f1 = 1.0 if code == 1 else 0.0
        f2 = 1.0 if code == 2 else 0.0
        f3 = 1.0 if code == 3 else 0.0
        dp = max(d, 0.0)
        s = math.sqrt(dp)
        fe = Aj * dp * s
        g = fe * (1.0 + f3 * q1 * w) + (Aj * (f1 * q1) * k * s + f2 * q1) * w
        # a product with the 0/1 mask, not a conditional expression: numba's IR of the
        # latter keeps LLVM from vectorising the loop
        return max(g, 0.0) * ((d > 0.0) & (Aj != 0.0))
    return _contact(d, w, Aj, q1, q2, code, kind, k)[0]


@njit(cache=True, inline="always")
def _mismatch(F, w, r, code, lin):  # pragma: no cover - compiled
    """1 if the regime of a contact (force F, rate w) differs from ``r``."""
    if lin == 3:  # the regimes of _regime for the power law, without branches
        return (F > 0.0) * (1 + 2 * (w < 0.0)) != r
    if lin:
        return (F > 0.0) != (r != 0)
    return _regime(F, w, code) != r


@njit(cache=True, inline="always")
def _stage_body(
    u, v, aU, aV, cu, cuu, cv, wp, aout, par, law, pq, reg, first, lin, dg
):  # pragma: no cover - compiled
    """One RK4 stage over the chain at ``U = u + cu v + cuu aU``, ``V = v + cv aV``
    (``first``: ``U = u``, ``V = v``): accelerations into ``aout``, the contact powers
    ``F w`` into ``pq[0]`` and the drag's ``C V^2`` into ``pq[1]`` (only if ``dg``)
    accumulated with weight ``wp`` (``first``: stored). Returns the number of contacts
    whose regime differs from ``reg``. One pass; the contact above is carried."""
    code = int(law[0])
    kind = int(law[1])
    k = law[2]
    mk = _qmasks(law[6])
    drag = law[3]
    A, im, fx, q1, q2 = par[0], par[1], par[2], par[3], par[4]
    pw, qw = pq[0], pq[1]
    n1 = u.size
    if first:
        Uc = u[0]
        Vc = v[0]
    else:
        Uc = u[0] + cu * v[0] + cuu * aU[0]
        Vc = v[0] + cv * aV[0]
    fa = 0.0
    cnt = 0
    for c in range(n1 - 1):
        if first:
            Un = u[c + 1]
            Vn = v[c + 1]
        else:
            Un = u[c + 1] + cu * v[c + 1] + cuu * aU[c + 1]
            Vn = v[c + 1] + cv * aV[c + 1]
        d = Uc - Un
        w = Vc - Vn
        F = _force(d, w, A[c], q1[c], q2[c], code, kind, k, lin, mk)
        aout[c] = (fa - F + fx[c] - drag * Vc) * im[c]
        if first:
            pw[c] = F * w
        else:
            pw[c] += wp * (F * w)
        if dg:
            if first:
                qw[c] = drag * Vc * Vc
            else:
                qw[c] += wp * (drag * Vc * Vc)
        cnt += _mismatch(F, w, reg[c], code, lin)
        fa = F
        Uc = Un
        Vc = Vn
    c = n1 - 1  # the wall contact (u_{n+1} = 0)
    F = _force(Uc, Vc, A[c], q1[c], q2[c], code, kind, k, lin, mk)
    aout[c] = (fa - F + fx[c] - drag * Vc) * im[c]
    if first:
        pw[c] = F * Vc
    else:
        pw[c] += wp * (F * Vc)
    if dg:
        if first:
            qw[c] = drag * Vc * Vc
        else:
            qw[c] += wp * (drag * Vc * Vc)
    cnt += _mismatch(F, Vc, reg[c], code, lin)
    return cnt


@njit(cache=True, inline="always")
def _last_body(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg, lin, dg):  # pragma: no cover
    """The fourth stage (``U = u + h v + h^2/2 a2``, ``V = v + h a3``) and, in the same
    pass, the step's end state into ``u1, v1`` and its energies into ``en``; returns the
    stage's regime mismatches."""
    code = int(law[0])
    kind = int(law[1])
    k = law[2]
    mk = _qmasks(law[6])
    drag = law[3]
    A, im, fx, q1, q2 = par[0], par[1], par[2], par[3], par[4]
    pw, qw = pq[0], pq[1]
    e0, e1 = en[0], en[1]
    cuu = 0.5 * h * h
    h6 = h / 6.0
    hh6 = h * h / 6.0
    n1 = u.size
    uc = u[0]
    vc = v[0]
    Uc = uc + h * vc + cuu * a2[0]
    Vc = vc + h * a3[0]
    fa = 0.0
    cnt = 0
    for c in range(n1 - 1):
        un = u[c + 1]
        vn = v[c + 1]
        Un = un + h * vn + cuu * a2[c + 1]
        Vn = vn + h * a3[c + 1]
        d = Uc - Un
        w = Vc - Vn
        F = _force(d, w, A[c], q1[c], q2[c], code, kind, k, lin, mk)
        a4 = (fa - F + fx[c] - drag * Vc) * im[c]
        u1[c] = uc + h * vc + hh6 * (a1[c] + a2[c] + a3[c])
        v1[c] = vc + h6 * (a1[c] + 2.0 * a2[c] + 2.0 * a3[c] + a4)
        p = pw[c] + F * w
        pw[c] = p
        e0[c] += h6 * p
        if dg:
            q = qw[c] + drag * Vc * Vc
            qw[c] = q
            e1[c] += h6 * q
        cnt += _mismatch(F, w, reg[c], code, lin)
        fa = F
        uc = un
        vc = vn
        Uc = Un
        Vc = Vn
    c = n1 - 1
    F = _force(Uc, Vc, A[c], q1[c], q2[c], code, kind, k, lin, mk)
    a4 = (fa - F + fx[c] - drag * Vc) * im[c]
    u1[c] = uc + h * vc + hh6 * (a1[c] + a2[c] + a3[c])
    v1[c] = vc + h6 * (a1[c] + 2.0 * a2[c] + 2.0 * a3[c] + a4)
    p = pw[c] + F * Vc
    pw[c] = p
    e0[c] += h6 * p
    if dg:
        q = qw[c] + drag * Vc * Vc
        qw[c] = q
        e1[c] += h6 * q
    cnt += _mismatch(F, Vc, reg[c], code, lin)
    return cnt


# The passes, one compiled function per variant: f(ast: laws 0-3 at k = 3/2, branch-free),
# t(suji at k = 3/2, branch-free) or g(eneral); d: with drag (the drag's power is
# accumulated). LLVM vectorises a loop only when it has a single variant of the body (as
# in lwa.chain.kernels).


@njit(cache=True)
def _s1_f(u, v, a, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, a, a, 0.0, 0.0, 0.0, 1.0, a, par, law, pq, reg, True, True, False)


@njit(cache=True)
def _s1_fd(u, v, a, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, a, a, 0.0, 0.0, 0.0, 1.0, a, par, law, pq, reg, True, True, True)


@njit(cache=True)
def _s1_t(u, v, a, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, a, a, 0.0, 0.0, 0.0, 1.0, a, par, law, pq, reg, True, 2, False)


@njit(cache=True)
def _s1_td(u, v, a, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, a, a, 0.0, 0.0, 0.0, 1.0, a, par, law, pq, reg, True, 2, True)


@njit(cache=True)
def _s1_p(u, v, a, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, a, a, 0.0, 0.0, 0.0, 1.0, a, par, law, pq, reg, True, 3, False)


@njit(cache=True)
def _s1_pd(u, v, a, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, a, a, 0.0, 0.0, 0.0, 1.0, a, par, law, pq, reg, True, 3, True)


@njit(cache=True)
def _s1_g(u, v, a, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, a, a, 0.0, 0.0, 0.0, 1.0, a, par, law, pq, reg, True, False, True)


@njit(cache=True)
def _s_f(u, v, aU, aV, cu, cuu, cv, aout, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, aU, aV, cu, cuu, cv, 2.0, aout, par, law, pq, reg, False, True,
                       False)  # fmt: skip


@njit(cache=True)
def _s_fd(u, v, aU, aV, cu, cuu, cv, aout, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, aU, aV, cu, cuu, cv, 2.0, aout, par, law, pq, reg, False, True,
                       True)  # fmt: skip


@njit(cache=True)
def _s_t(u, v, aU, aV, cu, cuu, cv, aout, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, aU, aV, cu, cuu, cv, 2.0, aout, par, law, pq, reg, False, 2,
                       False)  # fmt: skip


@njit(cache=True)
def _s_td(u, v, aU, aV, cu, cuu, cv, aout, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, aU, aV, cu, cuu, cv, 2.0, aout, par, law, pq, reg, False, 2,
                       True)  # fmt: skip


@njit(cache=True)
def _s_p(u, v, aU, aV, cu, cuu, cv, aout, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, aU, aV, cu, cuu, cv, 2.0, aout, par, law, pq, reg, False, 3,
                       False)  # fmt: skip


@njit(cache=True)
def _s_pd(u, v, aU, aV, cu, cuu, cv, aout, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, aU, aV, cu, cuu, cv, 2.0, aout, par, law, pq, reg, False, 3,
                       True)  # fmt: skip


@njit(cache=True)
def _s_g(u, v, aU, aV, cu, cuu, cv, aout, par, law, pq, reg):  # pragma: no cover - compiled
    return _stage_body(u, v, aU, aV, cu, cuu, cv, 2.0, aout, par, law, pq, reg, False, False,
                       True)  # fmt: skip


@njit(cache=True)
def _s4_f(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg):  # pragma: no cover - compiled
    return _last_body(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg, True, False)


@njit(cache=True)
def _s4_fd(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg):  # pragma: no cover - compiled
    return _last_body(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg, True, True)


@njit(cache=True)
def _s4_t(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg):  # pragma: no cover - compiled
    return _last_body(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg, 2, False)


@njit(cache=True)
def _s4_td(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg):  # pragma: no cover - compiled
    return _last_body(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg, 2, True)


@njit(cache=True)
def _s4_p(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg):  # pragma: no cover - compiled
    return _last_body(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg, 3, False)


@njit(cache=True)
def _s4_pd(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg):  # pragma: no cover - compiled
    return _last_body(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg, 3, True)


@njit(cache=True)
def _s4_g(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg):  # pragma: no cover - compiled
    return _last_body(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg, False, True)


@njit(cache=True)
def _coarse(u, v, u1, v1, en, work, par, law, h, reg):  # pragma: no cover - compiled
    """One RK4 step of the whole chain from (u, v) into (u1, v1) (u, v untouched), in
    four passes (the last also forms the end state); en += the step's energies.
    Returns (regime mismatches at the start, in the stages 2-4)."""
    a1, a2, a3 = work[2], work[3], work[4]
    pq = work[6:8]
    fast = law[4]
    dg = law[3] != 0.0
    hh = 0.5 * h
    piston = par[1, 0] == 0.0
    q0 = en[1, 0]
    if fast == 1.0 and not dg:
        c1 = _s1_f(u, v, a1, par, law, pq, reg)
        c2 = _s_f(u, v, a1, a1, hh, 0.0, hh, a2, par, law, pq, reg)
        c3 = _s_f(u, v, a1, a2, hh, 0.25 * h * h, hh, a3, par, law, pq, reg)
        c4 = _s4_f(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg)
    elif fast == 1.0:
        c1 = _s1_fd(u, v, a1, par, law, pq, reg)
        c2 = _s_fd(u, v, a1, a1, hh, 0.0, hh, a2, par, law, pq, reg)
        c3 = _s_fd(u, v, a1, a2, hh, 0.25 * h * h, hh, a3, par, law, pq, reg)
        c4 = _s4_fd(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg)
    elif fast == 2.0 and not dg:
        c1 = _s1_t(u, v, a1, par, law, pq, reg)
        c2 = _s_t(u, v, a1, a1, hh, 0.0, hh, a2, par, law, pq, reg)
        c3 = _s_t(u, v, a1, a2, hh, 0.25 * h * h, hh, a3, par, law, pq, reg)
        c4 = _s4_t(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg)
    elif fast == 2.0:
        c1 = _s1_td(u, v, a1, par, law, pq, reg)
        c2 = _s_td(u, v, a1, a1, hh, 0.0, hh, a2, par, law, pq, reg)
        c3 = _s_td(u, v, a1, a2, hh, 0.25 * h * h, hh, a3, par, law, pq, reg)
        c4 = _s4_td(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg)
    elif fast == 3.0 and not dg:
        c1 = _s1_p(u, v, a1, par, law, pq, reg)
        c2 = _s_p(u, v, a1, a1, hh, 0.0, hh, a2, par, law, pq, reg)
        c3 = _s_p(u, v, a1, a2, hh, 0.25 * h * h, hh, a3, par, law, pq, reg)
        c4 = _s4_p(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg)
    elif fast == 3.0:
        c1 = _s1_pd(u, v, a1, par, law, pq, reg)
        c2 = _s_pd(u, v, a1, a1, hh, 0.0, hh, a2, par, law, pq, reg)
        c3 = _s_pd(u, v, a1, a2, hh, 0.25 * h * h, hh, a3, par, law, pq, reg)
        c4 = _s4_pd(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg)
    else:
        c1 = _s1_g(u, v, a1, par, law, pq, reg)
        c2 = _s_g(u, v, a1, a1, hh, 0.0, hh, a2, par, law, pq, reg)
        c3 = _s_g(u, v, a1, a2, hh, 0.25 * h * h, hh, a3, par, law, pq, reg)
        c4 = _s4_g(u, v, a1, a2, a3, h, u1, v1, par, law, pq, en, reg)
    if piston:  # its drag slot: the work F_0 V instead of a drag power (see the passes)
        P = _piston_power(u, v, a1, a2, a3, h, par, law)
        pq[1, 0] = P
        en[1, 0] = q0 + h / 6.0 * P
    return c1, c2 + c3 + c4


@njit(cache=True)
def _piston_power(u, v, a1, a2, a3, h, par, law):  # pragma: no cover - compiled
    """The RK4-weighted sum ``P1 + 2 P2 + 2 P3 + P4`` of the piston's power ``F_0 V_0``
    at the four stage states of a coarse step (particle 0 with ``1/m_0 = 0``: the passes
    give it no acceleration; its drag slot, which they fill with a drag power or leave,
    holds its work). One contact per stage, after the passes, so they stay as they are."""
    code, kind, k = int(law[0]), int(law[1]), law[2]
    hh = 0.5 * h
    P = 0.0
    for st in range(4):
        if st == 0:
            cu, cuu, cv, aU, aV, wt = 0.0, 0.0, 0.0, a1, a1, 1.0
        elif st == 1:
            cu, cuu, cv, aU, aV, wt = hh, 0.0, hh, a1, a1, 2.0
        elif st == 2:
            cu, cuu, cv, aU, aV, wt = hh, 0.25 * h * h, hh, a1, a2, 2.0
        else:
            cu, cuu, cv, aU, aV, wt = h, 0.5 * h * h, h, a2, a3, 1.0
        U0 = u[0] + cu * v[0] + cuu * aU[0]
        V0 = v[0] + cv * aV[0]
        U1 = u[1] + cu * v[1] + cuu * aU[1]
        V1 = v[1] + cv * aV[1]
        F = _contact(U0 - U1, V0 - V1, par[0, 0], par[3, 0], par[4, 0], code, kind, k)[0]
        P += wt * (F * V0)
    return P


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


@njit(cache=True)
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
    elif wp[1, 0] == 0.0:  # particle 0 is a piston: its power F_0 V (see _piston_power)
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
def _wseg(y, ta, tb, mode, tr, fc, cfg, wp, law, gd, gl, gh, sc):  # pragma: no cover
    """Integrate the window state ``y`` (rows U, V, E, Q) from ta to tb (times within the
    coarse step) in uniform steps of t (``mode`` 0), of s with ``t = tr + tau s^4``
    (1: after a closing at tr) or with ``t = tr - tau s^4`` (2: before an opening at
    tr, ``tb <= tr``); ``fc`` the window contact that closed in this step (its pushing
    branch is used at stage states with ``delta <= 0``), or -1."""
    h, r = cfg[_H], cfg[_REF]
    tau = cfg[_TAU] if mode == 1 else cfg[_TAUO]
    if tb <= ta:
        return
    L = y.shape[1]
    n_plain = max(1, int(math.ceil(r * (tb - ta) / h - 1e-9)))
    mapped = mode != 0
    sg = 1.0 if mode == 1 else -1.0
    # the exponent of the map: 4 after a closing; 2 before an opening at k = 3/2 or 2
    # (the motion is a series in (t* - t)^(1/2) there), 4 at other k
    p = 2.0 if mode == 2 and law[1] < 2.0 else 4.0
    if mapped:
        sa = (max(sg * (ta - tr), 0.0) / tau) ** (1.0 / p)
        sb = (max(sg * (tb - tr), 0.0) / tau) ** (1.0 / p)
        ns = max(n_plain, int(math.ceil(sg * (sb - sa) * p * r * tau / h - 1e-9)))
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
            if mapped and p == 4.0:
                s2 = s * s
                t = tr + sg * tau * s2 * s2
                jac = sg * 4.0 * tau * s2 * s
            elif mapped:
                t = tr + sg * tau * s * s
                jac = sg * 2.0 * tau * s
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
    t_end = tr + sg * tau * (sa + ns * ds) ** p if mapped else tb
    _set_ghosts(U, V, t_end, gd, gl, gh, h)


@njit(cache=True)
def _wint(y, ta, tb, mp, cfg, wp, law, gd, gl, gh, sc):  # pragma: no cover - compiled
    """Integrate the window state ``y`` from ta to tb (times within the coarse step);
    ``mp = (ts, fc, te)``: ``ts`` the latest closing (relative time; -inf: none), within
    ``tau`` after which the variable s of ``t = ts + tau s^4`` is stepped uniformly;
    ``fc`` the window contact that closed at ts in this step, or -1; ``te`` the predicted
    opening at ``delta = 0`` (inf: none), within ``tau`` before which the variable s of
    ``t = te - tau s^4`` is (the two meet half-way between ts and te)."""
    ts, fc, te = mp
    tau = cfg[_TAU]
    if not (te < math.inf and te > ts and te > ta):
        _wseg(y, ta, tb, 1 if ta - ts < tau else 0, ts, fc, cfg, wp, law, gd, gl, gh, sc)
        return
    rs = te - cfg[_TAUO]
    if ts + tau > rs:
        rs = 0.5 * (ts + te)
    a = ta
    while a < tb:
        b = tb
        if a < rs < b:
            b = rs
        elif a < te < b:
            b = te
        if a >= rs and b <= te:
            _wseg(y, a, b, 2, te, fc, cfg, wp, law, gd, gl, gh, sc)
        else:
            _wseg(y, a, b, 1 if a - ts < tau else 0, ts, fc, cfg, wp, law, gd, gl, gh, sc)
        a = b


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
def _locate(y0, ta, tb, mp, c, r0, r1, cfg, wp, law, gd, gl, gh, sc, ytr):  # pragma: no cover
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
    _wint(ytr, ta, tb, mp, cfg, wp, law, gd, gl, gh, sc)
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
        _wint(ytr, ta, th, mp, cfg, wp, law, gd, gl, gh, sc)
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
def _next_opening(tstar, c0, c1, t0):  # pragma: no cover - compiled
    """Earliest predicted opening of the contacts c0..c1 relative to t0 (inf: none)."""
    te = math.inf
    for c in range(c0, c1 + 1):
        te = min(te, tstar[1, c] - t0)
    return te


@njit(cache=True)
def _window(u, v, u1, v1, en, work, par, law, cfg, reg, tstar, lo, hi, new):  # pragma: no cover
    """Integrate particles lo..hi again over the step (see the module docstring);
    returns the number of closings found (their contacts in ``new``)."""
    n = u.size - 1
    h, t0 = cfg[_H], cfg[_T]
    gl = lo > 0
    gh = hi < n
    g0 = lo - 1 if gl else lo
    g1 = hi + 1 if gh else hi
    L = g1 - g0 + 1
    a1 = work[2]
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
        if tstar[0, g0 + c] - t0 > ts and c_lo <= c <= c_hi:
            ts = tstar[0, g0 + c] - t0
        rw[c] = reg[g0 + c]
    te = _next_opening(tstar, g0 + c_lo, g0 + c_hi, t0)
    r = cfg[_REF]
    nnew = 0
    ta = 0.0
    guard = 0
    while ta < h and guard < 10000:
        guard += 1
        tb = min(h, (math.floor(ta / h * r + 1e-9) + 1.0) * h / r)
        yb[:] = y
        _wint(yb, ta, tb, (ts, fc, te), cfg, wp, law, gd, gl, gh, sc)
        tev = math.inf
        cev = -1
        for c in range(c_lo, c_hi + 1):
            rb, _, _, wb = _wstate(yb, c, wp, law, cfg)
            if rb != rw[c] and abs(wb) <= cfg[_WMIN]:
                rw[c] = rb  # too slow to matter: not located
            elif rb != rw[c]:
                mp = (ts, fc, te)
                tl = _locate(y, ta, tb, mp, c, rw[c], rb, cfg, wp, law, gd, gl, gh, sc, ytr)
                if tl < tev:
                    tev = tl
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
                tstar[0, g0 + cev] = t0 + tev
                new[nnew] = g0 + cev
                nnew += 1
        elif r_new == 0 and tstar[1, g0 + cev] < math.inf:
            tstar[1, g0 + cev] = math.inf  # the predicted opening (or a clip) is passed
            te = _next_opening(tstar, g0 + c_lo, g0 + c_hi, t0)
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


@njit(cache=True, inline="always")
def _flag_body(sv, par, law, reg, wmin, fl, lin):  # pragma: no cover - compiled
    """Regime test of every contact at the state ``U = u + cu v + cuu aU``, ``V = v + cv
    aV`` (``sv``; the arithmetic of the passes): ``fl[c]`` = 0 (no change), 1 (a change
    at ``|w| > wmin``), 2 (a slower one); returns the number of changes."""
    u, v, aU, aV, cu, cuu, cv = sv
    code = int(law[0])
    kind = int(law[1])
    k = law[2]
    mk = _qmasks(law[6])
    A, q1, q2 = par[0], par[3], par[4]
    n1 = u.size
    Uc = u[0] + cu * v[0] + cuu * aU[0]
    Vc = v[0] + cv * aV[0]
    cnt = 0
    for c in range(n1 - 1):
        Un = u[c + 1] + cu * v[c + 1] + cuu * aU[c + 1]
        Vn = v[c + 1] + cv * aV[c + 1]
        d = Uc - Un
        w = Vc - Vn
        F = _force(d, w, A[c], q1[c], q2[c], code, kind, k, lin, mk)
        m = _mismatch(F, w, reg[c], code, lin)
        fl[c] = m * (1 + (abs(w) <= wmin))
        cnt += m
        Uc = Un
        Vc = Vn
    c = n1 - 1
    F = _force(Uc, Vc, A[c], q1[c], q2[c], code, kind, k, lin, mk)
    m = _mismatch(F, Vc, reg[c], code, lin)
    fl[c] = m * (1 + (abs(Vc) <= wmin))
    return cnt + m


@njit(cache=True)
def _flags_f(sv, par, law, reg, wmin, fl):  # pragma: no cover - compiled
    return _flag_body(sv, par, law, reg, wmin, fl, True)


@njit(cache=True)
def _flags_t(sv, par, law, reg, wmin, fl):  # pragma: no cover - compiled
    return _flag_body(sv, par, law, reg, wmin, fl, 2)


@njit(cache=True)
def _flags_p(sv, par, law, reg, wmin, fl):  # pragma: no cover - compiled
    return _flag_body(sv, par, law, reg, wmin, fl, 3)


@njit(cache=True)
def _flags_g(sv, par, law, reg, wmin, fl):  # pragma: no cover - compiled
    return _flag_body(sv, par, law, reg, wmin, fl, False)


@njit(cache=True)
def _refine(
    u, v, u1, v1, en, work, par, law, cfg, reg, tstar, plist, ist, scan
):  # pragma: no cover - compiled
    """Refine the step just taken around its events and the pending closings."""
    n1 = u.size
    n = n1 - 1
    h, t0, tau = cfg[_H], cfg[_T], cfg[_TAU]
    a1, a2, a3 = work[2], work[3], work[4]
    mark = np.zeros(n1, dtype=np.bool_)
    fl = np.empty(n1, dtype=np.int8)
    wmin = cfg[_WMIN]
    fast = law[4]
    hh = 0.5 * h
    for st in range(4 if scan else 0):
        # the states of the passes: stages 2, 3, 4 and the end (u1, v1)
        if st == 0:
            sv = (u, v, a1, a1, hh, 0.0, hh)
        elif st == 1:
            sv = (u, v, a1, a2, hh, 0.25 * h * h, hh)
        elif st == 2:
            sv = (u, v, a2, a3, h, 0.5 * h * h, h)
        else:
            sv = (u1, v1, a1, a1, 0.0, 0.0, 0.0)
        if fast == 1.0:
            nf = _flags_f(sv, par, law, reg, wmin, fl)
        elif fast == 2.0:
            nf = _flags_t(sv, par, law, reg, wmin, fl)
        elif fast == 3.0:
            nf = _flags_p(sv, par, law, reg, wmin, fl)
        else:
            nf = _flags_g(sv, par, law, reg, wmin, fl)
        for c in range(n1 if nf > 0 else 0):
            if fl[c] == 0 or mark[c]:
                continue
            if fl[c] == 1:
                mark[c] = True
            elif st == 3:  # slower events: their force is too small to matter
                reg[c] = _regime_of(u1, v1, c, par, law)
    npend = ist[0]
    for i in range(npend):
        mark[plist[0, i]] = True
    for i in range(ist[4]):  # predicted openings
        mark[plist[1, i]] = True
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
        nnew += _window(u, v, u1, v1, en, work, par, law, cfg, reg, tstar, lo, hi, new[nnew:])
        ist[2] += 1
        c = c2
    ist[1] += 1
    # pending closings: still within tau after the step
    j = 0
    for i in range(npend):
        p = plist[0, i]
        if tstar[0, p] + tau > t0 + h:
            plist[0, j] = p
            j += 1
    for i in range(nnew):
        p = new[i]
        dup = False
        for q in range(j):
            if plist[0, q] == p:
                dup = True
                break
        if not dup and tstar[0, p] + tau > t0 + h:
            plist[0, j] = p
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
                tstar[0, c] = t
                dup = False
                for q in range(ist[0]):
                    if plist[0, q] == c:
                        dup = True
                if not dup:
                    plist[0, ist[0]] = c
                    ist[0] += 1
            reg[c] = r


@njit(cache=True, inline="always")
def _time_to_open(d, w, a):  # pragma: no cover - compiled
    """Time until ``d + w t + a t^2 / 2`` reaches zero (inf: it does not while w < 0)."""
    q = w * w - 2.0 * a * d
    return 2.0 * d / (-w + math.sqrt(max(q, 0.0))) if q >= 0.0 and w < 0.0 else math.inf


@njit(cache=True)
def _predicted(u, v, acc, reg, top, hor, wmin):  # pragma: no cover - compiled
    """Number of pushing contacts not yet predicted (``top = inf``) whose overlap's
    second-order extrapolation is not positive ``hor`` ahead, at a rate ``w < -wmin``
    (branch-free, no square root)."""
    n1 = u.size
    h2 = 0.5 * hor * hor
    cnt = 0
    for c in range(n1 - 1):
        d = u[c] - u[c + 1]
        w = v[c] - v[c + 1]
        near = d + hor * w + h2 * (acc[c] - acc[c + 1]) <= 0.0  # a zero in (0, hor]
        cnt += (reg[c] != 0) & (d > 0.0) & (w < -wmin) & near & (top[c] == math.inf)
    c = n1 - 1  # the wall contact: u_{n+1} = 0
    d = u[c]
    w = v[c]
    near = d + hor * w + h2 * acc[c] <= 0.0
    cnt += (reg[c] != 0) & (d > 0.0) & (w < -wmin) & near & (top[c] == math.inf)
    return cnt


@njit(cache=True)
def _openings(u, v, acc, par, cfg, reg, tstar, plist, ist, scan):  # pragma: no cover - compiled
    """Predicted openings at ``delta = 0`` (laws whose force before it is ``~ delta^k``):
    the estimates ``tstar[1, c]`` (the time at which the second-order extrapolation of
    the overlap from the state (u, v, accelerations acc) at t reaches zero) of the listed
    contacts renewed (dropped once a contact exerts no force or its overlap grows), and,
    with ``scan``, the contacts newly predicted within ``tau_o`` plus two steps listed."""
    t0, tau, wmin, h = cfg[_T], cfg[_TAUO], cfg[_WMIN], cfg[_H]
    n1 = u.size
    A = par[0]
    top = tstar[1]
    j = 0
    for i in range(ist[4]):
        c = plist[1, i]
        lo = c + 1 if c < n1 - 1 else c
        f = 1.0 if c < n1 - 1 else 0.0
        d = u[c] - f * u[lo]
        w = v[c] - f * v[lo]
        te = _time_to_open(d, w, acc[c] - f * acc[lo])
        if reg[c] != 0 and d > 0.0 and te < math.inf:
            top[c] = t0 + te
            plist[1, j] = c
            j += 1
        else:
            top[c] = math.inf
    ist[4] = j
    hor = tau + _PREDICT_EVERY * h
    if not scan or _predicted(u, v, acc, reg, top, hor, wmin) == 0:
        return
    for c in range(n1):
        lo = c + 1 if c < n1 - 1 else c
        f = 1.0 if c < n1 - 1 else 0.0
        d = u[c] - f * u[lo]
        w = v[c] - f * v[lo]
        te = _time_to_open(d, w, acc[c] - f * acc[lo])
        near = d + hor * w + 0.5 * hor * hor * (acc[c] - f * acc[lo]) <= 0.0
        if reg[c] != 0 and d > 0.0 and w < -wmin and near and top[c] == math.inf:
            if A[c] != 0.0:
                top[c] = t0 + te
                plist[1, ist[4]] = c
                ist[4] += 1
                ist[5] += 1


@njit(cache=True)
def advance_rk4(u, v, en, work, par, law, cfg, reg, tstar, plist, ist, nsteps):  # pragma: no cover
    """``nsteps`` RK4 steps of size cfg[0] with event refinement (``cfg[2] > 0``);
    cfg[5] is the time, advanced. The steps alternate between (u, v) and work[0:2] as
    start and end state (no copy per step)."""
    h = cfg[_H]
    detect = cfg[_REF] > 0
    op = detect and law[5] > 0.0
    for s in range(nsteps):
        if s % 2 == 0:
            x0, x1 = (u, v), (work[0], work[1])
        else:
            x0, x1 = (work[0], work[1]), (u, v)
        c1, cnt = _coarse(x0[0], x0[1], x1[0], x1[1], en, work, par, law, h, reg)
        if detect and c1 > 0:
            _late(x0[0], x0[1], par, law, cfg, reg, tstar, plist, ist, cfg[_T])
            cnt = 1
        if op and (ist[4] > 0 or ist[6] % _PREDICT_EVERY == 0):
            scan = ist[6] % _PREDICT_EVERY == 0
            _openings(x0[0], x0[1], work[2], par, cfg, reg, tstar, plist, ist, scan)
        ist[6] += 1
        if detect and (cnt > 0 or ist[0] > 0 or ist[4] > 0):
            _refine(x0[0], x0[1], x1[0], x1[1], en, work, par, law, cfg, reg, tstar, plist,
                    ist, cnt > 0)  # fmt: skip
        cfg[_T] += h
    if nsteps % 2 == 1:
        u[:] = work[0]
        v[:] = work[1]


@njit(cache=True)
def energies(u, v, m, par, law, en):  # pragma: no cover - compiled
    """(total, dissipated, kinetic + elastic) energy (J) of the state: kinetic + elastic -
    external work potential + dissipated, the dissipated energy being the contacts' work
    ``W_c`` (``en[0]``) less their elastic energy, plus the drag's (``en[1]``). With a
    piston (``1/m_0 = 0``) the sums run over the beads (particles 1..n) and the total
    is less the piston's work ``W_p = en[1, 0]`` (it stays at its initial value)."""
    A, fx = par[0], par[2]
    kind = int(law[1])
    k = law[2]
    n1 = u.size
    kin = 0.0
    ext = 0.0
    work = 0.0
    piston = par[1, 0] == 0.0
    for j in range(n1):
        if piston and j == 0:
            work += en[0, 0]
            continue
        kin += 0.5 * m[j] * v[j] * v[j]
        ext += fx[j] * u[j]
        work += en[0, j] + en[1, j]
    pot = 0.0
    for c in range(n1):
        lo = u[c + 1] if c < n1 - 1 else 0.0
        d = max(u[c] - lo, 0.0)
        if kind == 0:
            e = d * d * math.sqrt(d)
        elif kind == 1:
            e = d * d * d
        else:
            e = d ** (k + 1.0)
        pot += A[c] * e / (k + 1.0)
    diss = work - pot
    wp = en[1, 0] if piston else 0.0
    return kin + pot - ext + diss - wp, diss, kin + pot


@njit(cache=True)
def record_rk4(u, v, st, par, law, cfg, m, rec, every):  # pragma: no cover - compiled
    """Blocks of ``every`` steps (:func:`advance_rk4`, ``st`` its state arrays ``(en,
    work, reg, tstar, plist, ist)``), recording after each into ``rec = (out_u, out_v,
    out_E, out_D)`` rows 1, 2, ... (``out_v`` with no rows: not recorded) the state and
    :func:`energies`. Returns the largest piston work ``en[1, 0]`` (J) of the samples
    (0 without a piston)."""
    en, work, reg, tstar, plist, ist = st
    out_u, out_v, out_E, out_D = rec
    rv = out_v.shape[0] > 0
    wmax = 0.0
    for s in range(out_E.size - 1):
        advance_rk4(u, v, en, work, par, law, cfg, reg, tstar, plist, ist, every)
        out_u[s + 1] = u
        if rv:
            out_v[s + 1] = v
        E, D, _ = energies(u, v, m, par, law, en)
        out_E[s + 1] = E
        out_D[s + 1] = D
        if par[1, 0] == 0.0:
            wmax = max(wmax, en[1, 0])
    return wmax


def new_state(n1: int):
    """Scratch and bookkeeping arrays for :func:`advance_rk4` on n1 particles."""
    return {
        "en": np.zeros((2, n1)),
        "work": np.zeros((8, n1)),
        "reg": np.zeros(n1, dtype=np.int8),
        "tstar": np.stack([np.full(n1, -np.inf), np.full(n1, np.inf)]),
        "plist": np.zeros((2, n1), dtype=np.int64),
        "ist": np.zeros(8, dtype=np.int64),
    }


def make_stepper(code: int, k: float, drag: float, method: str = "rk4", alpha=None):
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
    alpha : float, optional
        The power law's exponent (code 4), the same at every contact: it must equal the
        ``p2`` row of ``par`` (:func:`run_dissipative` passes both from the same law).
        At k = 3/2 an exponent that is a multiple of 1/4 in [0, 4] (7/4 in the
        experiments) selects the branch-free passes, which take it from here (their
        masks are formed once per pass) while the windows and the general passes read
        ``par``; any other exponent runs the general passes.

    Returns
    -------
    callable
        ``step(u, v, state, par, cfg, nsteps)``: advances ``nsteps`` steps in place;
        ``state`` from :func:`new_state`, ``par`` the per-contact rows, ``cfg``
        ``[dt, tau, refine, delta_ref, F_ref, t, event_speed, tau_o]``; with
        ``.record(u, v, state, par, cfg, m, rec, every)`` (:func:`record_rk4`) and
        ``.energy(u, v, state, par, m)`` (:func:`energies`).
    """
    if method != "rk4":
        raise ValueError(f"method={method!r} is not allowed for a dissipative law; use 'rk4'")
    from .methods import law_kind

    a = math.nan if alpha is None else float(alpha)
    return _stepper(int(code), int(law_kind(k)), float(k), float(drag), a)


def _stepper(code: int, kind: int, k: float, drag: float, alpha: float = math.nan):
    # A Python closure over the law's constants around the compiled kernel: a numba
    # closure would be compiled again in every process (it cannot be cached on disk;
    # about 10 s per law on a loaded 2-core machine), the cached kernel once.
    # the branch-free passes at k = 3/2: 1 for laws 0-3, 2 for the Tsuji law, 3 for the
    # power law with a quarter-multiple exponent (``quarter``), else 0
    quarter = 0.0 <= alpha <= 4.0 and float(4.0 * alpha).is_integer()  # False for NaN
    fast = 0
    if kind == 0:
        fast = 1 if code in (0, 1, 2, 3) else 2 if code == 5 else 3 if code == 4 and quarter else 0
    opening = code in (0, 3)  # the force before an opening at delta = 0 is ~ delta^k
    # law[6]: the power law's exponent in its branch-free passes (masks formed once per
    # pass; 0 elsewhere, where no pass reads it)
    a6 = alpha if fast == 3 else 0.0
    law = np.array([float(code), float(kind), k, drag, float(fast), float(opening), a6])

    def run(u, v, state, par, cfg, nsteps):
        s = state
        advance_rk4(u, v, s["en"], s["work"], par, law, cfg, s["reg"], s["tstar"], s["plist"],
                    s["ist"], nsteps)  # fmt: skip

    def record(u, v, state, par, cfg, m, rec, every):
        s = state
        st = (s["en"], s["work"], s["reg"], s["tstar"], s["plist"], s["ist"])
        return record_rk4(u, v, st, par, law, cfg, m, rec, every)

    def energy(u, v, state, par, m):
        return energies(u, v, m, par, law, state["en"])

    run.law = (code, kind, k, drag)
    run.passes = ("general", "fast", "tsuji", "power")[fast]
    run.record = record
    run.energy = energy
    return run


#: Default steps per shortest contact period of the dissipative path (RK4), chosen so
#: that the default runs close their energy balance to 1e-8 (docs/dissipation.md).
DEFAULT_STEPS_PER_PERIOD = 200

#: Default sub-steps per step in a refined window, and the length of the mapped
#: integration after a closing in shortest contact periods.
DEFAULT_REFINE = 4
DEFAULT_TAU_PERIODS = 1.0

#: The length, in shortest contact periods, of the mapped integration before an opening
#: at ``delta = 0`` (:func:`_openings`).
DEFAULT_OPEN_PERIODS = 0.25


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
    An excitation with ``prescribed`` (a :class:`lwa.chain.Piston`) makes particle 0 a
    piston moving at its velocity (``1/m_0 = 0``, :mod:`lwa.chain.piston`), and
    ``energy`` subtracts its work (:func:`energies`).

    Returns a dict of the record: ``u``, ``v``, ``energy`` (kinetic + elastic - external
    work potential + dissipated, J; with a piston minus its work), ``dissipated`` (J, per
    sample), ``per_contact`` (J, dissipated in each contact by the end), ``drag_J``,
    ``piston_work`` (J, by the end; 0 without a piston), ``static``, ``p1``, ``p2``,
    ``scale`` (J: the initial kinetic + elastic energy; with a piston also the largest
    work it did at a sample), ``counters`` and ``wall_time``.
    """
    import time

    from .statics import static_state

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
    piston = bool(excitation.prescribed)
    if piston:  # infinite mass: never accelerated, u_0 = u_0(0) + V t
        par[1, 0] = 0.0
    alpha = float(p2[0]) if code == 4 and p2.size and np.all(p2 == p2[0]) else None
    stepper = make_stepper(code, k, float(drag), alpha=alpha)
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
    cfg = np.array([dt, tau_periods * period, float(refine), dref, fref, 0.0, event_speed,
                    DEFAULT_OPEN_PERIODS * period])  # fmt: skip
    if refine <= 0:
        cfg[_REF] = 0.0
    n_samples = int(math.ceil(n_steps / every))
    rows = n_samples + 1
    out_u = np.empty((rows, n1))
    out_v = np.empty((rows, n1)) if record_velocities else None
    out_E = np.empty(rows)
    out_D = np.empty(rows)

    # en[0, c] is the work of contact c's total force on its relative motion,
    # W_c = int F_c w_c dt (constant while the force is zero, so no singular integrand at
    # an opening); the energy dissipated in it is W_c - its elastic energy. en[1, j] is
    # the drag's dissipated energy of particle j (of a piston: its work, see energies).
    e0, _, scale = stepper.energy(u, v, state, par, m)
    out_u[0] = u
    if record_velocities:
        out_v[0] = v
    out_E[0] = e0
    out_D[0] = 0.0
    rec = (out_u, out_v if record_velocities else np.empty((0, n1)), out_E, out_D)
    t0 = time.perf_counter()
    wmax = stepper.record(u, v, state, par, cfg, m, rec, every)
    scale = max(scale, wmax) if piston else scale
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
            "openings_predicted": int(ist[5]),
        },
        "wall_time": wall,
    }
