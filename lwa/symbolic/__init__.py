"""The long-wavelength theory, exact (SymPy): lattice -> consistency -> PDE -> arch."""

from .cell import CellDerivation, cell_closures, cell_symbols, derive_cell
from .cell_numeric import CellPrediction, cell_prediction
from .consistency import ConsistencyResult, OrderResult, solve_consistency
from .derive import SYMBOLS, Derivation, derive
from .pde import CLOSURES, PDEResult, reduce_pde
from .series import normalise_k
from .travelling import NoSolitaryWave, TravellingWave, arch_ode_residual, reduce_travelling_wave

__all__ = [
    "CLOSURES",
    "CellDerivation",
    "CellPrediction",
    "ConsistencyResult",
    "Derivation",
    "NoSolitaryWave",
    "OrderResult",
    "PDEResult",
    "SYMBOLS",
    "TravellingWave",
    "arch_ode_residual",
    "cell_closures",
    "cell_prediction",
    "cell_symbols",
    "derive",
    "derive_cell",
    "normalise_k",
    "reduce_pde",
    "reduce_travelling_wave",
    "solve_consistency",
]
