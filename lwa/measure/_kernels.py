"""Compiled helper of the settled-pulse measurement (:mod:`lwa.measure.pulse`).

One pass over the recorded displacements gives the overlaps of the measured contacts and
the sample of each contact's largest overlap (numpy needs a copy for the slice
difference, one for the clip and one more for a column-wise argmax).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "overlaps_and_peaks",
    "profile_samples",
    "profile_bins",
    "bin_sums",
    "levenberg_marquardt_arch",
]


@njit(cache=True)
def overlaps_and_peaks(u, c0, m):  # pragma: no cover - compiled
    """Overlaps ``max(u[:, c] - u[:, c + 1], 0)`` of contacts ``c0 .. c0 + m - 1``.

    Parameters
    ----------
    u : ndarray, shape (samples, particles)
        Recorded displacements (D).
    c0, m : int
        First contact (between particles ``c0`` and ``c0 + 1``) and number of contacts.

    Returns
    -------
    d : ndarray, shape (samples, m)
        Overlaps (D), NaN where ``u`` is NaN.
    imax : ndarray of int, shape (m,)
        Index of the first largest overlap of each contact (``numpy.argmax`` of the
        column).
    """
    ns = u.shape[0]
    d = np.empty((ns, m))
    imax = np.zeros(m, np.int64)
    vmax = np.full(m, -np.inf)
    for r in range(ns):
        for j in range(m):
            v = u[r, c0 + j] - u[r, c0 + j + 1]
            if v < 0.0:
                v = 0.0
            d[r, j] = v
            if v > vmax[j]:
                vmax[j] = v
                imax[j] = r
    return d, imax


@njit(cache=True)
def profile_samples(d, rows, cols, xs, XX, norm, a, b, half_range):  # pragma: no cover
    """Co-moving samples of the measured contacts, in row-major (time, contact) order.

    For each row ``r`` (sample ``rows[r]``, peak position ``XX[r]``) and each candidate
    contact ``c`` in ``a[r] .. b[r] - 1``: ``xi = xs[c] - XX[r]``, kept if
    ``|xi| <= half_range``, with the sample ``d[rows[r], cols[c]] * norm[r]``.

    Returns
    -------
    xi, y : ndarray
        The kept samples (D, overlap/D).
    """
    total = 0
    for r in range(rows.size):
        total += b[r] - a[r]
    xi = np.empty(total)
    y = np.empty(total)
    n = 0
    for r in range(rows.size):
        row = rows[r]
        X = XX[r]
        f = norm[r]
        for c in range(a[r], b[r]):
            q = xs[c] - X
            if abs(q) <= half_range:
                xi[n] = q
                y[n] = d[row, cols[c]] * f
                n += 1
    return xi[:n], y[:n]


@njit(cache=True)
def bin_sums(which, y, yk, nb):  # pragma: no cover
    """Count, sum and sum of squares of ``y``, and sum of ``yk``, per bin (``which``), in
    the order of the samples (that of ``numpy.bincount``)."""
    cnt = np.zeros(nb)
    s1 = np.zeros(nb)
    s2 = np.zeros(nb)
    sk = np.zeros(nb)
    for n in range(which.size):
        j = which[n]
        cnt[j] += 1.0
        s1[j] += y[n]
        s2[j] += y[n] * y[n]
        sk[j] += yk[n]
    return cnt, s1, s2, sk


@njit(cache=True)
def profile_bins(xi, edges, width):  # pragma: no cover
    """Bin of each sample on the grid ``edges`` (uniform, spacing ``width``): that of
    ``numpy.digitize(xi, edges) - 1``, clipped to the ``edges.size - 1`` bins.

    The index is ``floor((xi - edges[0]) / width)``, then corrected against the edges
    themselves (so a sample on or one ulp beside an edge falls where digitize puts it).
    """
    nb = edges.size - 1
    out = np.empty(xi.size, np.int64)
    for n in range(xi.size):
        x = xi[n]
        q = np.floor((x - edges[0]) / width)
        if q < -1.0:
            q = -1.0
        if q > nb:
            q = float(nb)
        j = int(q)
        jc = min(max(j, 0), nb)
        if x < edges[jc]:
            j -= 1
        jc = min(max(j + 1, 0), nb)
        if j + 1 <= nb and x >= edges[jc]:
            j += 1
        out[n] = min(max(j, 0), nb - 1)
    return out


@njit(cache=True)
def _arch_eval(xi, y, q, power, c, cp1, r):  # pragma: no cover - compiled
    """``c = cos(beta (xi - xi0))`` on the arch (0 outside), ``cp1 = c**(power - 1)``, the
    residuals ``r = B c**power - y`` at ``q = (B, beta, xi0)``, written into ``c, cp1, r``;
    returns the cost ``sum(r**2)``."""
    e = power - 1.0
    whole = e == int(e) and 0 <= e <= 8
    ne = int(e)
    half = 0.5 * np.pi
    cost = 0.0
    for i in range(xi.size):
        ph = q[1] * (xi[i] - q[2])
        cc = math.cos(ph) if abs(ph) <= half else 0.0
        if cc < 0.0:
            cc = 0.0
        if whole:
            cq = 1.0
            for _ in range(ne):
                cq *= cc
        else:
            cq = cc**e if cc > 0.0 else 0.0
        c[i] = cc
        cp1[i] = cq
        ri = q[0] * (cc * cq) - y[i]
        r[i] = ri
        cost += ri * ri
    return cost


@njit(cache=True)
def _solve3(M, b):  # pragma: no cover - compiled
    """``M x = b`` for a 3x3 system by Gaussian elimination with partial pivoting; NaN
    where M is singular."""
    a = M.copy()
    x = b.copy()
    for col in range(3):
        piv = col
        for row in range(col + 1, 3):
            if abs(a[row, col]) > abs(a[piv, col]):
                piv = row
        if a[piv, col] == 0.0 or not np.isfinite(a[piv, col]):
            return np.full(3, np.nan)
        if piv != col:
            for j in range(3):
                a[col, j], a[piv, j] = a[piv, j], a[col, j]
            x[col], x[piv] = x[piv], x[col]
        for row in range(col + 1, 3):
            f = a[row, col] / a[col, col]
            for j in range(col, 3):
                a[row, j] -= f * a[col, j]
            x[row] -= f * x[col]
    for row in range(2, -1, -1):
        s = x[row]
        for j in range(row + 1, 3):
            s -= a[row, j] * x[j]
        x[row] = s / a[row, row]
    return x


@njit(cache=True)
def levenberg_marquardt_arch(xi, y, power, p0, xtol, ftol, max_iter):  # pragma: no cover
    """Least squares of ``B c**power - y``, ``c = cos(beta (xi - xi0))`` on the arch, over
    ``p = (B, beta, xi0)``: Levenberg-Marquardt with the analytic Jacobian and Marquardt's
    scaling, MINPACK's stopping tests (see :func:`lwa.measure.pulse._levenberg_marquardt`).
    One pass over the samples per Jacobian and one per trial step, no temporaries.

    Returns the parameters and the residuals.
    """
    n = xi.size
    c = np.empty(n)
    cp1 = np.empty(n)
    r = np.empty(n)
    tc = np.empty(n)
    tcp1 = np.empty(n)
    tr = np.empty(n)
    p = p0.copy()
    cost = _arch_eval(xi, y, p, power, c, cp1, r)
    lam = 1e-3
    A = np.empty((3, 3))
    g = np.empty(3)
    for _ in range(max_iter):
        s00 = s01 = s02 = s11 = s12 = s22 = 0.0
        g0 = g1 = g2 = 0.0
        for i in range(n):
            dx = xi[i] - p[2]
            ph = p[1] * dx
            cc = c[i]
            sin = math.copysign(math.sqrt(max(1.0 - cc * cc, 0.0)), ph)
            dph = -p[0] * power * cp1[i] * sin
            a0 = cc * cp1[i]
            a1 = dph * dx
            a2 = -dph * p[1]
            s00 += a0 * a0
            s01 += a0 * a1
            s02 += a0 * a2
            s11 += a1 * a1
            s12 += a1 * a2
            s22 += a2 * a2
            g0 += a0 * r[i]
            g1 += a1 * r[i]
            g2 += a2 * r[i]
        A[0, 0], A[0, 1], A[0, 2] = s00, s01, s02
        A[1, 0], A[1, 1], A[1, 2] = s01, s11, s12
        A[2, 0], A[2, 1], A[2, 2] = s02, s12, s22
        g[0], g[1], g[2] = g0, g1, g2
        diag = np.empty(3)
        for i in range(3):
            diag[i] = max(A[i, i], 1e-300)
        done = False
        while True:
            M = A.copy()
            for i in range(3):
                M[i, i] += lam * diag[i]
            step = _solve3(M, -g)
            q = p + step
            finite = np.all(np.isfinite(step))
            cost_new = _arch_eval(xi, y, q, power, tc, tcp1, tr) if finite else np.inf
            if cost_new <= cost:
                small = True
                for i in range(3):
                    if abs(step[i]) > xtol * (abs(p[i]) + xtol):
                        small = False
                sAs = 0.0
                sDs = 0.0
                for i in range(3):
                    sDs += step[i] * diag[i] * step[i]
                    for j in range(3):
                        sAs += step[i] * A[i, j] * step[j]
                pred = (sAs + 2.0 * lam * sDs) / cost
                act = 1.0 - cost_new / cost if cost > 0 else 0.0
                done = small or (act <= ftol and pred <= ftol) or cost_new == 0.0
                p, cost = q, cost_new
                c, tc = tc, c
                cp1, tcp1 = tcp1, cp1
                r, tr = tr, r
                lam = max(lam / 10.0, 1e-12)
                break
            lam *= 10.0
            if lam > 1e16:
                return p, r
        if done:
            return p, r
    return p, r
