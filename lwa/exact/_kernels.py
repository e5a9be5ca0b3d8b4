"""Compiled helper of the dimer travelling-wave solver (:mod:`lwa.exact.dimer`).

One pass over the ``n x n`` block assembles the Gauss-Newton matrix ``J^T J`` of the
Levenberg-Marquardt step from the fixed grid products (numpy needs about ten passes and
as many temporaries for the same sum).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["assemble_normal"]


@njit(cache=True)
def assemble_normal(P, Q, R, u, edge, dG, c2, Mb, bb):  # pragma: no cover - compiled
    """``J^T J`` of the least-squares system of :func:`lwa.exact.dimer.dimer_wave`.

    Parameters
    ----------
    P, Q, R : ndarray, shape (n, n)
        ``D2^T D2``, ``D2^T A``, ``A^T A`` (grid operators of the advance-delay equation).
    u : ndarray, shape (n,)
        The unit normal of the amplitude condition (the guess over its norm).
    edge : ndarray, shape (n,)
        1 on the grid points held at zero (localization rows), 0 elsewhere.
    dG : ndarray, shape (n,)
        ``F'(s)`` at the grid values.
    c2 : float
        ``c^2`` (the speed unknown).
    Mb : ndarray, shape (n,)
        ``M^T D2 s``, the coupling of the grid values to ``c^2``.
    bb : float
        ``|D2 s|^2``.

    Returns
    -------
    H : ndarray, shape (n + 1, n + 1)
        ``c^4 P - c^2 (Q dG + dG Q^T) + dG R dG + u u^T + diag(edge)`` bordered by ``Mb``
        and ``bb``; exactly symmetric (``P`` and ``R`` are symmetrised, their products
        are symmetric only to round-off).
    """
    n = P.shape[0]
    H = np.empty((n + 1, n + 1))
    c4 = c2 * c2
    for i in range(n):
        gi = dG[i]
        ui = u[i]
        for j in range(i, n):  # the upper triangle, mirrored: symmetric by construction
            h = (
                c4 * 0.5 * (P[i, j] + P[j, i])
                - c2 * (Q[i, j] * dG[j] + gi * Q[j, i])
                + gi * 0.5 * (R[i, j] + R[j, i]) * dG[j]
                + ui * u[j]
            )
            H[i, j] = h
            H[j, i] = h
        H[i, i] += edge[i]
        H[i, n] = Mb[i]
        H[n, i] = Mb[i]
    H[n, n] = bb
    return H
