"""Compiled helper of the settled-pulse measurement (:mod:`lwa.compare.pulse`).

One pass over the recorded displacements gives the overlaps of the measured contacts and
the sample of each contact's largest overlap (numpy needs a copy for the slice
difference, one for the clip and one more for a column-wise argmax).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["overlaps_and_peaks"]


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
