"""The closure names of the dimer, importable without SymPy.

:mod:`lwa.symbolic.pde` defines what each closure means; the names live here so that
``lwa coeffs`` can offer them as the choices of ``--closure`` when it builds its parser,
without loading SymPy or NumPy in every ``lwa`` process.
"""

from __future__ import annotations

__all__ = ["CLOSURES"]

#: The closures of the dimer (and of any cell of one or two beads, ``m2`` needing two):
#: the PDE read from bead 1's equation (the paper's), from bead 2's, or from their sum.
CLOSURES = ("m1", "m2", "sum")
