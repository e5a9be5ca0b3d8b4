"""Registered models of the solitary pulse: one protocol, a registry by name.

See :mod:`lwa.models.base` for the protocol and its conventions. The built-in models are
registered on first use of the registry: the closures of the paper's long-wave theory
(:mod:`lwa.models.longwave`) and every model added to
:data:`~lwa.models.base.BUILTIN_MODULES`.

Examples
--------
>>> from lwa.cell import Cell
>>> from lwa.models import get_model, model_names
>>> model_names()[:3]
('m1', 'm2', 'sum')
>>> p = get_model("m1").predict(Cell.dimer(0.27))
>>> p.exists, round(p.fwhm_strain, 3)
(True, 2.772)
"""

from .base import (
    BUILTIN_MODULES,
    Model,
    Prediction,
    get_model,
    model_names,
    models,
    parse_models,
    register,
    unregister,
)

__all__ = [
    "BUILTIN_MODULES",
    "Model",
    "Prediction",
    "get_model",
    "model_names",
    "models",
    "parse_models",
    "register",
    "unregister",
]
