"""One protocol for every prediction of the solitary pulse, and the registry of models.

A *model* turns a :class:`~lwa.cell.Cell` into a prediction of the settled pulse of the
infinite chain: whether a pulse exists (and why not), its wavenumber ``beta`` where the
model has one, its width and FWHMs, its amplitude constant and its profile. Every model
is registered by name; the CLI choices, plot styles, generated files and
``lwa compare`` iterate the registry, so adding a model is one module plus one
:func:`register` call.

Conventions (every model)
-------------------------
* Lengths (``width``, ``fwhm_strain``, ``fwhm_force``, ``xi``) are in units of D, the
  distance between neighbouring bead centres; ``beta`` is in 1/D.
* The strain is ``v = u_x`` (contact overlap over D); ``fwhm_force`` is that of the
  contact-force profile ``v**k``.
* ``amplitude_constant`` is ``B / V_s^(2/(k-1))`` with ``B`` the peak strain and ``V_s``
  the speed in the rescaled time of eq4, ``tau = t sqrt(k A D^(k+1) / m_mean)`` (for
  the 1:1 dimer with unit stiffness ``tau = t sqrt(2k D^(k+1)/(m1 + m2))``; m_mean is
  the cell's mean mass).
* The cell's first bead is the model's m1: a model that is not invariant under
  relabelling gives different predictions for ``cell`` and ``cell.relabelled()``.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from ..cell import Cell

__all__ = [
    "Model",
    "CachedModel",
    "Prediction",
    "register",
    "unregister",
    "get_model",
    "model_names",
    "models",
    "parse_models",
    "BUILTIN_MODULES",
]

#: Modules whose import registers the built-in models (in table order).
BUILTIN_MODULES = (
    "lwa.models.longwave",
    "lwa.models.twofield",
    "lwa.models.exact",
    "lwa.models.branch",
    "lwa.models.core",
)

_NAN = math.nan


@dataclass(frozen=True)
class Prediction:
    """What one model predicts for one cell (NaN where the model has no value).

    Attributes
    ----------
    model : str
        Registered name of the model.
    cell : Cell
        The cell, in the labelling the model was given.
    exists : bool
        Whether the model has a localized pulse for this cell.
    reason : str
        Why not, when ``exists`` is False ("" otherwise).
    beta, width, fwhm_strain, fwhm_force, amplitude_constant : float
        See the module conventions; NaN where the model has no such value.
    extra : dict
        Model-specific numbers (each documented by the model), JSON-ready.
    """

    model: str
    cell: Cell
    exists: bool
    reason: str = ""
    beta: float = _NAN
    width: float = _NAN
    fwhm_strain: float = _NAN
    fwhm_force: float = _NAN
    amplitude_constant: float = _NAN
    extra: Mapping = field(default_factory=dict)

    QUANTITIES = ("beta", "width", "fwhm_strain", "fwhm_force", "amplitude_constant")

    def to_dict(self) -> dict:
        """JSON-ready dict; NaN becomes None."""
        out = {"model": self.model, "exists": self.exists, "reason": self.reason}
        for q in self.QUANTITIES:
            v = getattr(self, q)
            out[q] = None if not np.isfinite(v) else float(v)
        out.update(dict(self.extra))
        return out


class Model:
    """Base class of a registered model of the pulse.

    Subclasses set :attr:`name`, :attr:`description` and :attr:`style` and implement
    :meth:`existence`, :meth:`profile` and the quantities they have (the defaults return
    NaN: a model without ``beta`` need not define it).
    """

    #: Registered name (CLI choice, JSON ``model`` key).
    name: str = ""
    #: One line shown by ``--help`` and in tables.
    description: str = ""
    #: Matplotlib keyword arguments for the model's lines.
    style: Mapping = {}

    def existence(self, cell: Cell) -> tuple[bool, str]:
        """``(True, "")`` where the model has a pulse for ``cell``, else ``(False, reason)``."""
        raise NotImplementedError

    def exists(self, cell: Cell) -> bool:
        """Whether the model has a localized pulse for ``cell``."""
        return self.existence(cell)[0]

    def beta(self, cell: Cell) -> float:
        """Wavenumber of the arch (1/D); NaN for a model without one."""
        return _NAN

    def width(self, cell: Cell) -> float:
        """Full support of the pulse (D); ``pi/beta`` by default."""
        b = self.beta(cell)
        return math.pi / b if b > 0 else _NAN

    def fwhm_strain(self, cell: Cell) -> float:
        """FWHM of the strain profile (D)."""
        return _NAN

    def fwhm_force(self, cell: Cell) -> float:
        """FWHM of the contact-force profile ``v**k`` (D)."""
        return _NAN

    def amplitude_constant(self, cell: Cell) -> float:
        """``B / V_s^(2/(k-1))`` in the rescaled time of eq4."""
        return _NAN

    def profile(self, xi, cell: Cell, Vs: float = 1.0) -> np.ndarray:
        """Strain profile ``v(xi)`` of the pulse of rescaled speed ``Vs`` (peak at 0)."""
        raise NotImplementedError

    def curve(self, quantity: str, omega, k: float) -> np.ndarray:
        """``quantity`` for the dimer cells ``(1, omega)`` on an array of ratios (for plots).

        NaN where the model has no pulse. The default loops over :meth:`predict`; models
        with closed forms override it with a vectorised evaluation, expensive models may
        return NaN away from the points they have computed.
        """
        omega = np.asarray(omega, dtype=float)
        out = np.full(omega.shape, np.nan)
        for idx in np.ndindex(omega.shape):
            p = self.predict(Cell((1.0, float(omega[idx])), k))
            out[idx] = getattr(p, quantity)
        return out

    def extra(self, cell: Cell) -> dict:
        """Model-specific numbers for :attr:`Prediction.extra` (JSON-ready)."""
        return {}

    def predict(self, cell: Cell) -> Prediction:
        """Everything the model says for ``cell`` in one :class:`Prediction`."""
        ok, reason = self.existence(cell)
        if not ok:
            return Prediction(self.name, cell, False, reason, extra=self.extra(cell))
        return Prediction(
            self.name,
            cell,
            True,
            "",
            beta=float(self.beta(cell)),
            width=float(self.width(cell)),
            fwhm_strain=float(self.fwhm_strain(cell)),
            fwhm_force=float(self.fwhm_force(cell)),
            amplitude_constant=float(self.amplitude_constant(cell)),
            extra=self.extra(cell),
        )

    def __repr__(self) -> str:
        return f"<model {self.name!r}: {self.description}>"


class CachedModel(Model):
    """A model whose numbers for a cell come in one dict from :meth:`_get`.

    Subclasses implement ``_get(cell) -> (dict, "")`` where the model has a pulse, else
    ``(None, reason)`` (cached by the subclass); the dict's ``fwhm_strain``,
    ``fwhm_force`` and ``amplitude_constant`` are the quantities (NaN where a key is
    absent).
    """

    def _get(self, cell: Cell):
        raise NotImplementedError

    def existence(self, cell: Cell) -> tuple[bool, str]:
        p, why = self._get(cell)
        return (False, why) if p is None else (True, "")

    def _value(self, cell: Cell, name: str) -> float:
        p, _ = self._get(cell)
        return _NAN if p is None or name not in p else float(p[name])

    def fwhm_strain(self, cell: Cell) -> float:
        return self._value(cell, "fwhm_strain")

    def fwhm_force(self, cell: Cell) -> float:
        return self._value(cell, "fwhm_force")

    def amplitude_constant(self, cell: Cell) -> float:
        return self._value(cell, "amplitude_constant")


_REGISTRY: dict[str, Model] = {}
_LOADED = False


def _load_builtins() -> None:
    global _LOADED
    if not _LOADED:
        _LOADED = True
        for mod in BUILTIN_MODULES:
            importlib.import_module(mod)


def register(model, *, replace: bool = False):
    """Register a model (an instance, or a class that is instantiated); returns it.

    Usable as a class decorator. Names must be unique unless ``replace=True``.

    Examples
    --------
    >>> from lwa.models import Model, register, unregister, model_names
    >>> @register
    ... class Flat(Model):
    ...     name, description = "flat", "a toy model"
    ...     def existence(self, cell):
    ...         return True, ""
    >>> "flat" in model_names()
    True
    >>> unregister("flat")
    """
    inst = model() if isinstance(model, type) else model
    if not isinstance(inst, Model):
        raise TypeError(f"model={model!r}: a model must be an instance of lwa.models.Model")
    if not inst.name or not isinstance(inst.name, str) or "," in inst.name or " " in inst.name:
        raise ValueError(f"model name {inst.name!r}: give a non-empty name without commas/spaces")
    if inst.name == "all":
        raise ValueError("model name 'all' is reserved (it selects every model)")
    if inst.name in _REGISTRY and not replace:
        raise ValueError(f"model {inst.name!r} is already registered (pass replace=True)")
    _REGISTRY[inst.name] = inst
    return model


def unregister(name: str) -> None:
    """Remove a registered model (tests use this for toy models)."""
    _REGISTRY.pop(name, None)


def _ordered() -> list[Model]:
    """The registered models: the built-ins in the order of :data:`BUILTIN_MODULES`
    (whichever of their modules was imported first), then the others in registration
    order."""
    _load_builtins()
    rank = {mod: i for i, mod in enumerate(BUILTIN_MODULES)}
    return sorted(
        _REGISTRY.values(), key=lambda m: rank.get(type(m).__module__, len(BUILTIN_MODULES))
    )


def model_names() -> tuple[str, ...]:
    """Names of all registered models: the built-ins in table order, then the others in
    registration order."""
    return tuple(m.name for m in _ordered())


def models() -> tuple[Model, ...]:
    """All registered models, in the order of :func:`model_names`."""
    return tuple(_ordered())


def get_model(name) -> Model:
    """The registered model called ``name`` (a Model passes through).

    Examples
    --------
    >>> get_model("m1").name
    'm1'
    """
    if isinstance(name, Model):
        return name
    _load_builtins()
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        raise ValueError(
            f"model={name!r} is not allowed; registered models are {', '.join(model_names())}"
        ) from None


def parse_models(spec="all", name: str = "model") -> tuple[str, ...]:
    """``"all"``, a comma-separated string or a sequence of names -> tuple of names.

    Examples
    --------
    >>> parse_models("m1, sum")
    ('m1', 'sum')
    """
    _load_builtins()
    if isinstance(spec, str):
        if spec.strip() == "all":
            items = list(model_names())
        else:
            items = [s.strip() for s in spec.split(",")]
    elif isinstance(spec, Iterable):
        items = [s.name if isinstance(s, Model) else s for s in spec]
        if "all" in items:
            items = list(model_names())
    else:
        items = [spec]
    if not items or any(i == "" for i in items):
        raise ValueError(
            f"{name}={spec!r} is not allowed; use 'all' or names from {', '.join(model_names())}"
        )
    for i in items:
        if i not in _REGISTRY:
            raise ValueError(
                f"{name}={i!r} is not allowed; use 'all' or names from {', '.join(model_names())}"
            )
    return tuple(dict.fromkeys(items))
