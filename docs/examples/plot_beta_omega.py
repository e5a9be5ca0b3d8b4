r"""
beta versus omega^(1/3) for several k and closures
==================================================

The wavenumber :math:`\beta` of the arch :math:`v = B\cos^{2/(k-1)}(\beta\xi)` (paper eq6)
of the 1:1 dimer, as in the paper's figure ``beta_fig1``: beads of radii
:math:`R_1 = 1` and :math:`R_2 = \omega^{1/3}` of equal density, so
:math:`\omega = m_2/m_1 = R_2^3` and the bead spacing is :math:`D = R_1 + R_2`.
beta is in units of :math:`1/R_1`.

:func:`lwa.theory.beta` evaluates the closed forms that :mod:`lwa.symbolic` derived, for
any k and every closure in ``lwa.symbolic.CLOSURES``. With ``on_missing="nan"`` it
returns NaN where the closure has no arch (the curve stops there): for ``m1`` at k = 3
beyond omega = 3 (where G + H + I changes sign and beta diverges), at k = 2 and 5/2
beyond omega = 2 where B stops being finite and positive, and for ``m2`` below
omega = 0.655 at k = 3/2.
"""

import matplotlib.pyplot as plt
import numpy as np

import lwa
from lwa import theory
from lwa.symbolic import CLOSURES

r2 = np.linspace(0.0, 3.0, 601)  # omega^(1/3) = R2/R1
omega = r2**3
D = 1.0 + r2

fig, axes = plt.subplots(1, len(CLOSURES), figsize=(11, 3.8), sharey=True)
for ax, closure in zip(axes, CLOSURES):
    for k in (1.5, 2.0, 2.5, 3.0):
        b = theory.beta(omega, k, D, closure, on_missing="nan")
        ax.plot(r2, b, label=f"k = {k:g}")
    ax.set_title(f"closure {closure}")
    ax.set_xlabel(r"$\omega^{1/3} = R_2/R_1$")
axes[0].set_ylabel(r"$\beta$  ($1/R_1$)")
axes[0].set_ylim(0.0, 1.6)  # m1 at k = 3 diverges as G + H + I -> 0 at omega -> 3
axes[0].legend()
fig.tight_layout()

# %%
# At the monomer (omega = 1, D = 2) all closures agree; for Hertz contacts
# beta = sqrt(10)/5 per unit of D:
for closure in CLOSURES:
    print(closure, float(theory.beta(1.0, 1.5, 1.0, closure)), np.sqrt(10) / 5)

# %%
# Where a closure has no arch, ``on_missing="raise"`` (the default) says why:
try:
    theory.beta(4.0, 3.0, 1.0, "m1")
except lwa.NoSolitaryWave as err:
    print(err)
