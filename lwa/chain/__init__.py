"""Discrete granular chain: materials, lattices, statics, integrators, measurements.

See ``docs/chain.md`` for the conventions (indices, signs, units).
"""

from .lattice import STANDARD_GRAVITY, Chain, drop_velocity, hertz_chain, nondimensional_chain
from .materials import (
    MATERIALS,
    PAPER_DIAMETER,
    Material,
    get_material,
    hertz_coefficient,
    wall_coefficient,
)
from .simulate import SimulationResult, auto_timestep, default_t_end, estimate_peak_force, simulate
from .statics import StaticState, static_residual, static_state

__all__ = [
    "MATERIALS",
    "PAPER_DIAMETER",
    "STANDARD_GRAVITY",
    "Chain",
    "Material",
    "SimulationResult",
    "StaticState",
    "auto_timestep",
    "default_t_end",
    "drop_velocity",
    "estimate_peak_force",
    "get_material",
    "hertz_chain",
    "hertz_coefficient",
    "nondimensional_chain",
    "simulate",
    "static_residual",
    "static_state",
    "wall_coefficient",
]
