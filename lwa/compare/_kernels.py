"""Compiled helper of the settled-pulse measurement (:mod:`lwa.compare.pulse`).

One pass over the recorded displacements gives the overlaps of the measured contacts and
the sample of each contact's largest overlap (numpy needs a copy for the slice
difference, one for the clip and one more for a column-wise argmax).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["overlaps_and_peaks", "profile_samples", "profile_bins", "bin_sums"]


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
