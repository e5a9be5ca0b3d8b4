r"""
Theory against the chain: a small sweep over omega
==================================================

:func:`lwa.compare.sweep` simulates the non-dimensional 1:1 dimer (masses 1 and omega,
contact force :math:`\delta^k`, 250 beads, bead 1 kicked at three velocities) at each
mass ratio, measures the pulse in a window far from the kick, and holds it against the
theory. Widths are in units of D, the distance between neighbouring beads.

This sweep has four ratios, so that it runs in a couple of seconds; ``lwa compare --k 3/2``
runs the full one (20 ratios). To run a sweep on a cluster, pass ``executor=`` (see
:doc:`/clusters`).
"""

import matplotlib.pyplot as plt
import numpy as np

import lwa
from lwa.compare import sweep
from lwa.symbolic import CLOSURES

k = 1.5
s = sweep([0.1, 0.27, 0.5, 1.0], k, workers=1, progress=False)

for c in s.comparisons:
    print(f"omega = {c.omega:4.2f}: strain FWHM {c.fwhm_strain:.3f} D, settled: {c.settled}")

# %%
# Near omega = 0.5 the chain has no settled pulse (it sheds amplitude as it travels), so
# there is no single width to compare with; it is drawn as an open circle. The measured
# strain FWHM against each closure's prediction (the heavy bead, mass 1, is called m1, as
# in the paper):
omega = np.linspace(0.02, 1.0, 200)
fig, ax = plt.subplots(figsize=(6.4, 4.4))
for closure in CLOSURES:
    ax.plot(omega, lwa.fwhm_strain(omega, k, 1.0, closure, on_missing="nan"), label=closure)
for c in s.comparisons:
    ax.plot(c.omega, c.fwhm_strain, "ko", mfc="k" if c.settled else "w")
ax.plot([], [], "ko", label="chain (settled)")
ax.plot([], [], "ko", mfc="w", label="chain (not settled)")
ax.set_xlabel(r"$\omega = m_2/m_1$")
ax.set_ylabel("strain FWHM  (D)")
ax.set_title(f"k = {k:g}")
ax.legend()
fig.tight_layout()

# %%
# Relative errors (theory - measured) / measured of the paper's closure:
for c in s.comparisons:
    theory = float(lwa.fwhm_strain(c.omega, k, 1.0, "m1"))
    print(f"omega = {c.omega:4.2f}: {100 * (theory - c.fwhm_strain) / c.fwhm_strain:+.1f} %")
