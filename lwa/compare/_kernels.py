"""Compiled helper of the settled-pulse measurement (:mod:`lwa.compare.pulse`).

* :func:`overlaps_and_peaks`: one pass over the recorded displacements gives the overlaps
  of the measured contacts and the sample of each contact's largest overlap (numpy needs
  a copy for the slice difference, one for the clip and one more for a column-wise
  argmax).
* :func:`arch_normal_equations`: the cost and the normal equations of the arch fit in one
  pass over its samples (numpy needs ~15 temporary arrays per step).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["overlaps_and_peaks", "arch_normal_equations"]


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
def arch_normal_equations(xi, y, B, beta, xi0, power, jacobian):  # pragma: no cover
    """Cost and normal equations of the arch fit at ``(B, beta, xi0)`` in one pass.

    The model is ``f = B c**power`` with ``c = cos(beta (xi - xi0))`` inside
    ``|beta (xi - xi0)| <= pi/2`` and ``f = 0`` outside (:func:`lwa.models.longwave.cos_arch`).

    Returns
    -------
    cost : float
        ``sum((f - y)**2)``.
    A : ndarray, shape (3, 3)
        ``J^T J`` (zeros unless ``jacobian``), ``J`` the derivatives of ``f`` by
        ``(B, beta, xi0)``.
    g : ndarray, shape (3,)
        ``J^T (f - y)`` (zeros unless ``jacobian``).
    """
    A = np.zeros((3, 3))
    g = np.zeros(3)
    cost = 0.0
    half_pi = 0.5 * np.pi
    for n in range(xi.size):
        dx = xi[n] - xi0
        ph = beta * dx
        c = 0.0
        if abs(ph) <= half_pi:
            c = math.cos(ph)
        cp1 = 0.0
        if c > 0.0:
            cp1 = c ** (power - 1.0)
        cp = c * cp1
        r = B * cp - y[n]
        cost += r * r
        if jacobian:
            dph = -B * power * cp1 * math.sin(ph)
            j0, j1, j2 = cp, dph * dx, -dph * beta
            A[0, 0] += j0 * j0
            A[0, 1] += j0 * j1
            A[0, 2] += j0 * j2
            A[1, 1] += j1 * j1
            A[1, 2] += j1 * j2
            A[2, 2] += j2 * j2
            g[0] += j0 * r
            g[1] += j1 * r
            g[2] += j2 * r
    A[1, 0] = A[0, 1]
    A[2, 0] = A[0, 2]
    A[2, 1] = A[1, 2]
    return cost, A, g
