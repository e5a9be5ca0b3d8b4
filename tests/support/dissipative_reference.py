"""Independent reference for dissipative chains: SciPy's DOP853 on the same ODE, written
here in numpy from the contact laws' formulas, restarted at every contact event (so each
segment is integrated on one smooth branch of the force). Not used by lwa itself."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp


def _forces(law, d, w, A, k, p1, p2):
    closed = d > 0
    dp = np.where(closed, d, 0.0)
    fe = A * dp**k
    name = law.code
    with np.errstate(invalid="ignore", divide="ignore"):
        if name == 1:
            g = fe + A * p1 * k * dp ** (k - 1.0) * w
        elif name == 2:
            g = fe + p1 * w
        elif name == 3:
            g = fe * (1.0 + p1 * w)
        elif name == 4:
            g = fe + p1 * np.sign(w) * np.abs(w) ** p2
        elif name == 5:  # Tsuji, p1 = eta sqrt(m_eff A)
            g = fe + p1 * np.sqrt(dp ** (k - 1.0)) * w
        else:
            g = fe
    return np.where(closed & (A > 0), np.maximum(g, 0.0), 0.0), g


def reference(
    chain, law, velocity, t_eval, *, drag=0.0, i_kick=0, rtol=1e-12, atol=None, restart=True
):
    """u, v (n_s, n+1) and the work W of the contact forces (n_s,) at ``t_eval``; the
    dissipated energy is W - elastic energy + drag energy (the last row of ``y``)."""
    from lwa.chain.statics import static_state

    n1 = chain.n_beads + 1
    m = chain.masses
    A = chain.stiffness
    k = chain.exponent
    f = chain.external_forces
    p1, p2, _ = law.contact_parameters(chain, velocity)
    st = static_state(chain)
    y0 = np.concatenate([st.displacements, np.zeros(n1), [0.0, 0.0]])
    y0[n1 + i_kick] = velocity

    def split(y):
        u = y[:n1]
        v = y[n1 : 2 * n1]
        d = u - np.append(u[1:], 0.0)
        w = v - np.append(v[1:], 0.0)
        return u, v, d, w

    def rhs(t, y):
        u, v, d, w = split(y)
        F, _ = _forces(law, d, w, A, k, p1, p2)
        a = (np.concatenate([[0.0], F[:-1]]) - F + f - drag * v) / m
        return np.concatenate([v, a, [np.sum(F * w), drag * np.sum(v * v)]])

    def regimes(y):
        u, v, d, w = split(y)
        F, g = _forces(law, d, w, A, k, p1, p2)
        r = (F > 0).astype(int)
        if law.code == 4:
            r = np.where((F > 0) & (w < 0), 3, r)
        return r

    fref = 1.0
    events = []
    if not restart:
        A = A.copy()
        A[:] = A
        r = solve_ivp(rhs, (0.0, float(np.max(t_eval))), y0, method="DOP853", rtol=rtol,
                      atol=atol if atol is not None else 1e-20, dense_output=True)  # fmt: skip
        out = r.sol(np.asarray(t_eval, float)).T
        reference.sol = r.sol
        return out[:, :n1], out[:, n1 : 2 * n1], out[:, 2 * n1], out[:, 2 * n1 + 1], regimes
    for c in range(n1):
        if A[c] == 0:
            continue

        def ev(t, y, c=c):
            u, v, d, w = split(y)
            F, g = _forces(law, d[c : c + 1], w[c : c + 1], A[c], k, p1[c], p2[c])
            s = d[c] * 1e6 if d[c] <= 0 else min(d[c] * 1e6, g[0] / fref)
            return s

        ev.terminal = True
        events.append(ev)
        if law.code == 4:

            def evw(t, y, c=c):
                u, v, d, w = split(y)
                return w[c] if d[c] > 0 else 1.0

            evw.terminal = True
            events.append(evw)
    atol = atol if atol is not None else 1e-14 * max(1.0, velocity) * 1e-6
    t0 = 0.0
    y = y0
    out = np.empty((len(t_eval), y0.size))
    te = np.asarray(t_eval, float)
    done = 0
    while done < te.size:
        r = solve_ivp(rhs, (t0, te[-1]), y, method="DOP853", rtol=rtol, atol=atol,
                      events=events, dense_output=True)  # fmt: skip
        t1 = r.t[-1]
        sel = (te >= t0) & (te <= t1)
        idx = np.nonzero(sel)[0]
        idx = idx[idx >= done]
        if idx.size:
            out[idx] = r.sol(te[idx]).T
            done = idx[-1] + 1
        if r.status != 1:
            break
        t0 = t1
        y = r.y[:, -1]
        # step just past the event on the new branch (the event function is zero here)
        r2 = solve_ivp(rhs, (t0, t0 + 1e-15 * max(te[-1], 1e-300)), y, method="DOP853",
                       rtol=rtol, atol=atol)  # fmt: skip
        if te[done] <= r2.t[-1]:
            continue
        t0 = r2.t[-1]
        y = r2.y[:, -1]
    return out[:, :n1], out[:, n1 : 2 * n1], out[:, 2 * n1], out[:, 2 * n1 + 1], regimes
