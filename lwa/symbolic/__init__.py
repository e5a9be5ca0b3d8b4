"""The long-wavelength theory, exact (SymPy): lattice -> consistency -> PDE -> arch.

Every name is imported on first use (as in :mod:`lwa`), so that the submodules that need
no SymPy (:mod:`lwa.symbolic.cell_cache`, which ``lwa coeffs`` reads its cache with, and
:mod:`lwa.symbolic.closures`, the choices of its ``--closure``) stay
cheap to import.
"""

import sys
import types

from .._lazy import lazy_exports

_EXPORTS = {
    "CellDerivation": "cell",
    "cell_closures": "pde",
    "cell_symbols": "consistency",
    "derive_cell": "cell",
    "CellPrediction": "cell_numeric",
    "cell_prediction": "cell_numeric",
    "ConsistencyResult": "consistency",
    "OrderResult": "consistency",
    "solve_consistency": "consistency",
    "SYMBOLS": "derive",
    "Derivation": "derive",
    "derive": "derive",
    "CLOSURES": "closures",
    "PDEResult": "pde",
    "reduce_pde": "pde",
    "normalise_k": "series",
    "NoSolitaryWave": "travelling",
    "TravellingWave": "travelling",
    "arch_ode_residual": "travelling",
    "reduce_travelling_wave": "travelling",
}


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)


class _Package(types.ModuleType):
    """The package, whose exported names win over submodules of the same name (the
    function ``derive`` over the module ``derive``, as when they were imported eagerly)."""

    def __setattr__(self, name, value):
        if name in _EXPORTS and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


__all__ = sorted(_EXPORTS)
