"""Measurements: primitives (peaks, crossings, time of flight), the chain's sensors and
the settled pulse (:func:`measure_pulse`, :func:`is_settled`)."""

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
from .pulse import ArchFit, Profile, PulseMeasurement, fit_arch, measure_pulse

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
    "ArchFit",
    "Profile",
    "PulseMeasurement",
    "fit_arch",
    "measure_pulse",
]
