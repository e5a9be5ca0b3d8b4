"""lwa: long-wavelength theory of highly nonlinear solitary waves in granular dimer chains.

The package derives the quasi-continuum theory of Porter, Daraio, Szelengowicz, Herbold
and Kevrekidis ("Highly nonlinear solitary waves in heterogeneous periodic granular
media") from the lattice equations with SymPy, evaluates it numerically, simulates the
discrete chain, and holds the one against the other.

Examples
--------
>>> import lwa
>>> d = lwa.derive("3/2")          # exact: b1..b4, G, H, I, the arch
>>> d.b[2]
m1/(m1 + m2)
>>> round(float(lwa.beta(1.0, k=1.5, D=1.0)), 6)   # monomer: sqrt(10)/5
0.632456
"""

from importlib.metadata import PackageNotFoundError, version

from .symbolic import CLOSURES, Derivation, NoSolitaryWave, derive
from .theory import (
    amplitude,
    amplitude_constant,
    beta,
    exists,
    force_exponent,
    fwhm_force,
    fwhm_strain,
    physical_speed,
    profile,
    rescaled_speed,
    width,
)


def __getattr__(name):
    # theory-versus-simulation entry points, imported on first use (they pull in numba)
    if name in ("compare_sweep", "compare_point", "measure_pulse"):
        from . import compare

        return {
            "compare_sweep": compare.sweep,
            "compare_point": compare.compare_point,
            "measure_pulse": compare.measure_pulse,
        }[name]
    raise AttributeError(f"module 'lwa' has no attribute {name!r}")


try:
    __version__ = version("lwa")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0+unknown"

__all__ = [
    "CLOSURES",
    "Derivation",
    "NoSolitaryWave",
    "amplitude",
    "amplitude_constant",
    "beta",
    "compare_point",
    "compare_sweep",
    "derive",
    "exists",
    "force_exponent",
    "fwhm_force",
    "fwhm_strain",
    "measure_pulse",
    "physical_speed",
    "profile",
    "rescaled_speed",
    "width",
    "__version__",
]
