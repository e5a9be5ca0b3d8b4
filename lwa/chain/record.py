"""Recording a subset of the particles: the compiled loop and the particles a sensor needs.

:func:`lwa.chain.simulate` with ``record_beads`` records, at every sample, the
positions and velocities of only the particles that the sensor forces of those beads,
their rates and their curvatures depend on (:func:`sensor_particles`), and the total
energy; memory O(N + what is recorded) instead of O(N x samples). The integration
is :func:`lwa.chain.kernels.advance`, the same as for the full record, so the recorded
columns are those a full record would hold.

The sensor force of bead j is the mean of contacts j-1 and j; contact c needs
particles c and c+1 (force), their velocities (rate) and their accelerations
(curvature), which need the contacts c-1 and c+1: particles j-2 .. j+2 in all. The
wall contact (particles n-1 and n) is always recorded, for the reflection cut-off.

Examples
--------
>>> from lwa.chain.record import sensor_particles
>>> sensor_particles([13, 24], n_beads=38).tolist()
[11, 12, 13, 14, 15, 22, 23, 24, 25, 26, 37, 38]
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .kernels import advance

__all__ = ["sensor_particles", "run_block_columns"]


def sensor_particles(beads, n_beads: int) -> np.ndarray:
    """Sorted particle indices (0 = striker, ..., n) recorded for sensor ``beads``.

    Raises
    ------
    ValueError
        If a bead is outside 1..n or no bead is given.
    """
    beads = [beads] if np.isscalar(beads) else list(beads)
    if not beads:
        raise ValueError("record_beads=[] is not allowed; give at least one bead 1..n")
    out = {n_beads - 1, n_beads}
    for j in beads:
        if isinstance(j, bool) or not isinstance(j, (int, np.integer)) or not 1 <= j <= n_beads:
            raise ValueError(
                f"record_beads: bead {j!r} is outside the chain; allowed: 1..{n_beads}"
            )
        out.update(range(max(0, j - 2), min(n_beads, j + 2) + 1))
    return np.array(sorted(p for p in out if p >= 0), dtype=np.int64)


@njit(cache=True)
def run_block_columns(
    u,
    v,
    a,
    m,
    A,
    inv_m,
    fext,
    k,
    kind,
    dt,
    kicks,
    drifts,
    n_samples,
    every,
    cols,
    out_u,
    out_v,
    out_E,
    i0,
    sgn,
    pending,
    plist,
    state,
    refine,
    wmin,
    look,
    tail,
    margin,
):  # pragma: no cover - compiled
    """``n_samples`` blocks of ``every`` steps (:func:`lwa.chain.kernels.advance`),
    recording after each the particles ``cols`` that lie in the integrated arrays.

    Recorded: ``out_u[i0+s, q] = u[cols[q]]`` (and ``out_v`` if ``out_v.shape[0] > 0``)
    for ``cols[q] < u.size`` (the others are left to the caller: the particles outside a
    local start-up window), and the energy ``out_E[i0+s]``.
    """
    n1 = u.size
    rec_v = out_v.shape[0] > 0
    for s in range(n_samples):
        e = advance(
            u,
            v,
            a,
            m,
            A,
            inv_m,
            fext,
            k,
            kind,
            dt,
            kicks,
            drifts,
            every,
            sgn,
            pending,
            plist,
            state,
            refine,
            wmin,
            look,
            tail,
            margin,
        )
        r = i0 + s
        for q in range(cols.size):
            p = cols[q]
            if p < n1:
                out_u[r, q] = u[p]
                if rec_v:
                    out_v[r, q] = v[p]
        out_E[r] = e
