"""Discrete granular chain: materials, lattices, statics, integrators, measurements.

:func:`simulate` is the driver: a chain, an excitation (:class:`Striker`,
:class:`BeadKick`, :class:`Piston`), a record (:class:`Record`), refinements
(:class:`Refinement`) and observers (:class:`StopAtBead`, :class:`StreamPeaks`,
:class:`UntilReflection`, :class:`ProgressBar`).

See ``docs/chain.md`` for the conventions (indices, signs, units).
"""

from .excitations import BeadKick, Excitation, Piston, Striker
from .lattice import STANDARD_GRAVITY, Chain, drop_velocity, hertz_chain, nondimensional_chain
from .materials import (
    MATERIALS,
    PAPER_DIAMETER,
    Material,
    get_material,
    hertz_coefficient,
    wall_coefficient,
)
from .observers import Observer, ProgressBar, StopAtBead, StreamPeaks, UntilReflection
from .options import Record, Refinement
from .simulate import SimulationResult, auto_timestep, default_t_end, estimate_peak_force, simulate
from .statics import StaticState, static_residual, static_state

__all__ = [
    "BeadKick",
    "Piston",
    "Excitation",
    "MATERIALS",
    "PAPER_DIAMETER",
    "STANDARD_GRAVITY",
    "Chain",
    "Material",
    "Observer",
    "ProgressBar",
    "Record",
    "Refinement",
    "SimulationResult",
    "StaticState",
    "StopAtBead",
    "StreamPeaks",
    "Striker",
    "UntilReflection",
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
