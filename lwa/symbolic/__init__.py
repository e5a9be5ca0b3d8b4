"""The long-wavelength theory, exact (SymPy): lattice -> consistency -> PDE -> arch."""

from .consistency import ConsistencyResult, OrderResult, solve_consistency
from .derive import SYMBOLS, Derivation, derive
from .pde import CLOSURES, PDEResult, reduce_pde
from .series import normalise_k
from .travelling import NoSolitaryWave, TravellingWave, arch_ode_residual, reduce_travelling_wave

__all__ = [
    "CLOSURES",
    "ConsistencyResult",
    "Derivation",
    "NoSolitaryWave",
    "OrderResult",
    "PDEResult",
    "SYMBOLS",
    "TravellingWave",
    "arch_ode_residual",
    "derive",
    "normalise_k",
    "reduce_pde",
    "reduce_travelling_wave",
    "solve_consistency",
]
