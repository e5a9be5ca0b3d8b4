"""Measurements: primitives (peaks, crossings, time of flight) and the chain's sensors."""

from .primitives import (
    crossings,
    fwhm,
    hermite_coefficients,
    hermite_value,
    level_bracket,
    level_walk,
    refine_peak,
    refine_peaks,
    time_of_flight,
)

__all__ = [
    "crossings",
    "fwhm",
    "hermite_coefficients",
    "hermite_value",
    "level_bracket",
    "level_walk",
    "refine_peak",
    "refine_peaks",
    "time_of_flight",
]
