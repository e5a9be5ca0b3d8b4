"""Compiled helper of the dimer travelling-wave solver (:mod:`lwa.exact.dimer`).

One pass over the ``n x n`` block assembles the Gauss-Newton matrix ``J^T J`` of the
Levenberg-Marquardt step from the fixed grid products (numpy needs about ten passes and
as many temporaries for the same sum). The pass writes the lower triangle only, row by
row (every operand read contiguously): that is the triangle the Cholesky factorization
of :func:`lwa.exact.dimer._damped_solve` reads.
"""

from __future__ import annotations

from numba import njit

__all__ = ["assemble_normal"]


@njit(cache=True)
def assemble_normal(Ps, Q, QT, Rs, u, edge, dG, c2, Mb, bb, H):  # pragma: no cover - compiled
    """Lower triangle of ``J^T J`` of the least-squares system of
    :func:`lwa.exact.dimer.dimer_wave`, written into ``H``.

    Parameters
    ----------
    Ps, Rs : ndarray, shape (n, n)
        ``(P + P^T) / 2`` and ``(R + R^T) / 2`` with ``P = D2^T D2``, ``R = A^T A``
        (symmetrised: the products are symmetric only to round-off).
    Q, QT : ndarray, shape (n, n)
        ``Q = D2^T A`` and its transpose (C-contiguous).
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
    H : ndarray, shape (n + 1, n + 1)
        Output: ``H[i, j]`` for ``j <= i`` is element ``(i, j)`` of ``c^4 P - c^2 (Q dG +
        dG Q^T) + dG R dG + u u^T + diag(edge)`` bordered by ``Mb`` and ``bb``; the
        strict upper triangle is not written. Element ``(i, j)`` is evaluated as the
        element ``(j, i)`` of the upper triangle, so that the mirror
        (:func:`mirror_lower`) is exactly symmetric.
    """
    n = Ps.shape[0]
    c4 = c2 * c2
    for i in range(n):
        gi = dG[i]
        ui = u[i]
        for j in range(i + 1):  # (i, j) = the upper element (j, i): a = j, b = i
            gj = dG[j]
            H[i, j] = (
                c4 * Ps[i, j] - c2 * (QT[i, j] * gi + gj * Q[i, j]) + gj * Rs[i, j] * gi + u[j] * ui
            )
        H[i, i] += edge[i]
        H[n, i] = Mb[i]
    H[n, n] = bb


@njit(cache=True)
def mirror_lower(H):  # pragma: no cover - compiled
    """Copy the lower triangle of the square ``H`` onto its upper one (in place)."""
    m = H.shape[0]
    for i in range(m):
        for j in range(i):
            H[j, i] = H[i, j]
