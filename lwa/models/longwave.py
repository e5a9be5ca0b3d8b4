"""The paper's long-wavelength theory as registered models, one per closure.

The single-field consistency ansatz (eq3) is inconsistent at ``D^(k+3)`` whenever
m1 != m2, so the PDE (eq4) depends on which equation of motion it is read from (see
:mod:`lwa.symbolic.pde`). Each closure of :data:`lwa.symbolic.CLOSURES` is one model:

* ``m1``: the equation of the cell's first bead (the paper's closure, beq5-beq7);
* ``m2``: the equation of the second bead;
* ``sum``: the momentum-conserving total force on a cell.

The numbers come from the generated closed forms through :mod:`lwa.theory` (no SymPy at
run time). The models cover two-bead cells (and the monomer) with equal contact
stiffnesses; for any other cell they report that they do not apply.
"""

from __future__ import annotations

import math

import numpy as np

from .. import theory
from ..cell import Cell
from .base import Model, register

__all__ = ["ClosureModel", "CLOSURE_STYLES"]

#: Colour of each closure's lines (the closure names come from lwa.symbolic.CLOSURES).
CLOSURE_STYLES = {
    "m1": {"color": "C0"},
    "m2": {"color": "C3"},
    "sum": {"color": "C2"},
}

_DESCRIPTIONS = {
    "m1": "paper's LWA, PDE from the first bead's equation (beq5-beq7)",
    "m2": "paper's ansatz, PDE from the second bead's equation",
    "sum": "paper's ansatz, PDE from the momentum-conserving sum over the cell",
}


class ClosureModel(Model):
    """The arch ``v = B cos^(2/(k-1))(beta xi)`` (eq6) of one closure of eq3-eq4.

    Parameters
    ----------
    closure : str
        One of :data:`lwa.symbolic.CLOSURES`.

    Examples
    --------
    >>> from lwa.cell import Cell
    >>> from lwa.models import get_model
    >>> p = get_model("m1").predict(Cell.dimer(1.0))
    >>> round(p.beta, 6), round(p.fwhm_strain, 4)      # monomer: beta = sqrt(10)/5
    (0.632456, 1.8084)
    """

    def __init__(self, closure: str):
        self.closure = closure
        self.name = closure
        self.description = _DESCRIPTIONS.get(closure, f"closure {closure} of eq3-eq4")
        self.style = dict(CLOSURE_STYLES.get(closure, {}))

    def _omega(self, cell: Cell):
        c = cell.reduced()
        if c.n > 2:
            return None, f"the {self.name} closure is derived for two-bead cells (got {c.n} beads)"
        if not c.uniform_stiffness:
            return None, f"the {self.name} closure is derived for equal contact stiffnesses"
        return (1.0 if c.n == 1 else c.masses[1] / c.masses[0]), ""

    def existence(self, cell: Cell) -> tuple[bool, str]:
        omega, why = self._omega(cell)
        if omega is None:
            return False, why
        ok_beta, ok_B = (bool(v) for v in theory.existence(omega, cell.k, self.closure))
        if ok_beta and ok_B:
            return True, ""
        try:
            theory.beta(omega, cell.k, 1.0, self.closure)
        except theory.NoSolitaryWave as exc:
            return False, str(exc).split(" (pass on_missing")[0]
        return False, "no arch"  # pragma: no cover - beta raises where existence fails

    def _call(self, fn, cell, *args):
        omega, _ = self._omega(cell)
        if omega is None:
            return math.nan
        return float(fn(omega, cell.k, *args, closure=self.closure, on_missing="nan"))

    def beta(self, cell: Cell) -> float:
        return self._call(theory.beta, cell, 1.0)

    def width(self, cell: Cell) -> float:
        return self._call(theory.width, cell, 1.0)

    def fwhm_strain(self, cell: Cell) -> float:
        return self._call(theory.fwhm_strain, cell, 1.0)

    def fwhm_force(self, cell: Cell) -> float:
        return self._call(theory.fwhm_force, cell, 1.0)

    def amplitude_constant(self, cell: Cell) -> float:
        return self._call(theory.amplitude_constant, cell)

    def profile(self, xi, cell: Cell, Vs: float = 1.0) -> np.ndarray:
        xi = np.asarray(xi, dtype=float)
        if not self.exists(cell):
            return np.full(xi.shape, np.nan)
        b, B = self.beta(cell), self.amplitude_constant(cell) * Vs ** (2.0 / (cell.k - 1.0))
        inside = np.abs(b * xi) <= np.pi / 2
        c = np.clip(np.cos(b * xi), 0.0, None)
        return np.where(inside, B * c ** (2.0 / (cell.k - 1.0)), 0.0)


def _register_closures() -> None:
    from ..generated.closed_forms import EXPRESSIONS

    for closure in EXPRESSIONS:  # the closures the generated file holds
        register(ClosureModel(closure))


_register_closures()
