"""Measurements: primitives (peaks, crossings, time of flight), the chain's sensors and
the settled pulse (:func:`measure_pulse`; the definition of settled: :func:`settled_failures`)."""

from .._lazy import lazy_exports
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

# the settled-pulse measurement loads on first use (lwa simulate never needs it)
_EXPORTS = {
    name: "pulse"
    for name in (
        "SETTLED_DECAY",
        "ArchFit",
        "Profile",
        "PulseMeasurement",
        "decay_fraction",
        "fit_arch",
        "measure_pulse",
        "settled_failures",
    )
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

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
    "SETTLED_DECAY",
    "decay_fraction",
    "settled_failures",
]
