"""Recording a subset of the particles: the particles a sensor needs (the compiled loop is
:func:`lwa.chain.kernels.run_block_columns`, re-exported here).

:func:`lwa.chain.simulate` with ``record=Record(beads=...)`` records, at every sample, the
positions and velocities of only the particles that the sensor forces of those beads,
their rates and their curvatures depend on (:func:`sensor_particles`), and the total
energy; memory O(N + what is recorded) instead of O(N x samples). The integration
is :func:`lwa.chain.kernels.run_block_columns`, the loop of the full record too, so the
recorded columns are those a full record would hold.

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

from .kernels import run_block_columns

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
        raise ValueError("Record(beads=[]) is not allowed; give at least one bead 1..n")
    out = {n_beads - 1, n_beads}
    for j in beads:
        if isinstance(j, bool) or not isinstance(j, (int, np.integer)) or not 1 <= j <= n_beads:
            raise ValueError(
                f"Record(beads=...): bead {j!r} is outside the chain; allowed: 1..{n_beads}"
            )
        out.update(range(max(0, j - 2), min(n_beads, j + 2) + 1))
    return np.array(sorted(p for p in out if p >= 0), dtype=np.int64)
