"""lwa: long-wavelength theory of highly nonlinear solitary waves in granular chains.

The package derives the quasi-continuum theory of Porter, Daraio, Szelengowicz, Herbold
and Kevrekidis ("Highly nonlinear solitary waves in heterogeneous periodic granular
media") from the lattice equations with SymPy, evaluates it numerically, simulates the
discrete chain, and holds the one against the other.

Every name is imported on first use, so ``import lwa`` is cheap and a command loads only
what it needs (the chain solver never loads SymPy).

Examples
--------
>>> import lwa
>>> d = lwa.derive("3/2")          # exact: b1..b4, G, H, I, the arch
>>> d.b[2]
m1/(m1 + m2)
>>> round(float(lwa.beta(1.0, k=1.5, D=1.0)), 6)   # monomer: sqrt(10)/5
0.632456
>>> lwa.get_model("m1").predict(lwa.Cell.dimer(1.0)).exists
True
"""

from importlib import import_module

_EXPORTS = {
    # exact theory (SymPy)
    "CLOSURES": ("lwa.symbolic", "CLOSURES"),
    "Derivation": ("lwa.symbolic", "Derivation"),
    "derive": ("lwa.symbolic", "derive"),
    # shared objects
    "Cell": ("lwa.cell", "Cell"),
    "NoSolitaryWave": ("lwa.errors", "NoSolitaryWave"),
    # models of the pulse
    "Model": ("lwa.models", "Model"),
    "Prediction": ("lwa.models", "Prediction"),
    "get_model": ("lwa.models", "get_model"),
    "model_names": ("lwa.models", "model_names"),
    # numeric theory
    "amplitude": ("lwa.theory", "amplitude"),
    "amplitude_constant": ("lwa.theory", "amplitude_constant"),
    "beta": ("lwa.theory", "beta"),
    "exists": ("lwa.theory", "exists"),
    "force_exponent": ("lwa.theory", "force_exponent"),
    "fwhm_force": ("lwa.theory", "fwhm_force"),
    "fwhm_strain": ("lwa.theory", "fwhm_strain"),
    "physical_speed": ("lwa.theory", "physical_speed"),
    "profile": ("lwa.theory", "profile"),
    "rescaled_speed": ("lwa.theory", "rescaled_speed"),
    "width": ("lwa.theory", "width"),
    # theory versus simulation
    "compare_point": ("lwa.compare", "compare_point"),
    "measure_pulse": ("lwa.measure", "measure_pulse"),
}


def _version() -> str:
    """The installed distribution's version (importlib.metadata costs ~50 ms: on first use)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("lwa")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        return "0.0.0+unknown"


def __getattr__(name):
    if name == "__version__":
        value = _version()
        globals()[name] = value
        return value
    if name in _EXPORTS:
        module, attr = _EXPORTS[name]
        value = getattr(import_module(module), attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'lwa' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS) | {"__version__"})


__all__ = sorted(_EXPORTS) + ["__version__"]
