"""The paper's long-wavelength theory as registered models, one per closure.

The single-field consistency ansatz (eq3) is inconsistent at ``D^(k+3)`` whenever
m1 != m2, so the PDE (eq4) depends on which equation of motion it is read from (see
:mod:`lwa.symbolic.pde`). Each closure of :data:`lwa.symbolic.CLOSURES` is one model:

* ``m1``: the equation of the cell's first bead (the paper's closure, beq5-beq7);
* ``m2``: the equation of the second bead;
* ``sum``: the momentum-conserving total force on a cell.

For two-bead cells with equal contact stiffnesses (and the monomer) the numbers come from
the generated closed forms through :mod:`lwa.theory` (no SymPy at run time). Any other
cell (N beads, per-contact stiffness) goes through the N-bead engine
:func:`lwa.symbolic.cell_numeric.cell_prediction` (SymPy, one derivation per set of
masses, cached on disk): ``m1`` is then the equation of the cell's first bead, ``m2``
that of the second, ``sum`` the momentum sum over the cell; lengths
are in units of the mean bead spacing D. For three or more beads the answer depends on
which bead is listed first (``derivations/paper_cells.md``).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .. import theory
from ..cell import Cell
from ..measure.arch import cos_arch
from .base import Model, register

__all__ = ["ClosureModel", "CLOSURE_STYLES", "cos_arch"]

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
        """``(omega, "")`` for the closed forms, ``(None, why)`` for the N-bead engine."""
        c = cell.reduced()
        if c.n > 2 or not c.uniform_stiffness:
            return None, "cell"
        return (1.0 if c.n == 1 else c.masses[1] / c.masses[0]), ""

    def _cell(self, cell: Cell):
        """The N-bead engine's prediction, or ``(None, reason)`` when it does not apply."""
        c = cell.reduced()
        if self.closure not in ("m1", "m2", "sum") or (self.closure == "m2" and c.n < 2):
            return None, f"closure {self.closure} has no equivalent for a {c.n}-bead cell"
        return _cell_prediction(c.masses, c.stiffness, c.k, self.closure), ""

    def existence(self, cell: Cell) -> tuple[bool, str]:
        omega, _ = self._omega(cell)
        if omega is None:
            p, why = self._cell(cell)
            if p is None:
                return False, why
            return bool(p.exists), p.reason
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
            p, _ = self._cell(cell)
            if p is None or not p.exists:
                return math.nan
            return float(getattr(p, fn.__name__))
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
        B = self.amplitude_constant(cell) * Vs ** (2.0 / (cell.k - 1.0))
        return cos_arch(xi, B, self.beta(cell), 2.0 / (cell.k - 1.0))

    _CURVES = {
        "beta": lambda o, k, c: theory.beta(o, k, 1.0, c, on_missing="nan"),
        "width": lambda o, k, c: theory.width(o, k, 1.0, c, on_missing="nan"),
        "fwhm_strain": lambda o, k, c: theory.fwhm_strain(o, k, 1.0, c, on_missing="nan"),
        "fwhm_force": lambda o, k, c: theory.fwhm_force(o, k, 1.0, c, on_missing="nan"),
        "amplitude_constant": lambda o, k, c: theory.amplitude_constant(o, k, c, on_missing="nan"),
    }

    def curve(self, quantity: str, omega, k: float) -> np.ndarray:
        """Vectorised over omega (the closed forms); NaN where no arch exists."""
        if quantity not in self._CURVES:
            raise ValueError(f"quantity={quantity!r} is not allowed; use {', '.join(self._CURVES)}")
        omega = np.asarray(omega, dtype=float)
        y = np.asarray(self._CURVES[quantity](omega, k, self.closure), dtype=float)
        return np.where(theory.exists(omega, k, self.closure), y, np.nan)


@lru_cache(maxsize=256)
def _cell_prediction(masses, stiffness, k, closure):
    from ..symbolic.cell_numeric import cell_prediction

    return cell_prediction(masses, stiffness, k, closure)


def _register_closures() -> None:
    from ..generated.closed_forms import EXPRESSIONS

    for closure in EXPRESSIONS:  # the closures the generated file holds
        register(ClosureModel(closure))


_register_closures()
