"""Shared argument parsers of the ``lwa`` command and its one error convention.

Every parser raises :class:`CLIError` (or ValueError) with a one-line message that names
the option, the value given and what is allowed; :func:`lwa.cli.command.main` prints it as
``lwa COMMAND: error: MESSAGE`` and exits with status 2.
"""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from ..validate import check_count, check_k, check_omega, check_velocities

__all__ = [
    "CLIError",
    "parse_k",
    "parse_exact_k",
    "parse_omega",
    "parse_numbers",
    "parse_velocities",
    "parse_int",
    "LazyHelp",
    "add_model_argument",
    "selected_models",
    "finite_json",
]

if TYPE_CHECKING:
    import numpy as np


class CLIError(ValueError):
    """A user-facing error: printed as one line, exit status 2."""


def _reword(exc: ValueError, name: str, option: str) -> CLIError:
    return CLIError(str(exc).replace(f"{name}=", f"{option}=", 1))


def parse_k(text: str, option: str = "--k") -> float:
    """A numeric contact exponent > 1 (``3/2``, ``2.5``).

    Examples
    --------
    >>> parse_k("3/2")
    1.5
    """
    if isinstance(text, str) and text.strip() == "k":
        raise CLIError(f"{option}={text!r}: this command needs a number (e.g. 3/2), not a symbol")
    try:
        return check_k(text)
    except ValueError as exc:
        raise _reword(exc, "k", option) from None


def parse_exact_k(text: str, option: str = "--k"):
    """An exact contact exponent for the symbolic engine: ``"k"`` (symbolic) or a number.

    Returns a SymPy Rational or the Symbol ``k`` (imports SymPy).
    """
    from ..symbolic.series import normalise_k

    try:
        return normalise_k(text)
    except ValueError as exc:
        raise _reword(exc, "k", option) from None


def parse_omega(text: str, option: str = "--omega", positive: bool = False) -> np.ndarray:
    """A number, a comma list ``0.1,0.5,1`` or a range ``start:stop:count``.

    ``positive=True`` requires every value > 0 (simulated chains); otherwise >= 0 is
    allowed (the theory's m2/m1 -> 0 limit). At most 10^6 values.

    Examples
    --------
    >>> parse_omega("0:1:3").tolist()
    [0.0, 0.5, 1.0]
    >>> parse_omega("1,,2")
    Traceback (most recent call last):
    ...
    lwa.cli.parsers.CLIError: --omega='1,,2' is not allowed; an item of the list is empty
    """
    import numpy as np  # here, so that building the parser does not load NumPy

    allowed = (
        "give a number, a comma-separated list (0.1,0.5) or a range start:stop:count (0.05:1:20)"
    )
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            a, b = float(parts[0]), float(parts[1])
            n = int(parts[2])
            if not 1 <= n <= 1_000_000:
                raise CLIError(f"{option}={text!r} is not allowed; the count must be in 1..1000000")
            values = np.linspace(a, b, n)
        else:
            items = text.split(",")
            if any(not t.strip() for t in items):
                raise CLIError(f"{option}={text!r} is not allowed; an item of the list is empty")
            values = np.array([float(t) for t in items])
    except CLIError:
        raise
    except ValueError:
        raise CLIError(f"{option}={text!r} is not allowed; {allowed}") from None
    if positive:
        try:
            return check_omega(values)
        except ValueError as exc:
            raise CLIError(f"{option}={text!r}: {exc}") from None
    bad = values[~(np.isfinite(values) & (values >= 0))]
    if bad.size:
        raise CLIError(
            f"{option}={text!r} is not allowed; the mass ratio m2/m1 must be finite and >= 0 "
            f"(got {float(bad[0])!r})"
        )
    return values


def parse_numbers(text: str, option: str, kind=float, what: str = "numbers") -> list:
    """A comma-separated list of numbers (no empty items): ``--masses 1,1,0.27``.

    Examples
    --------
    >>> parse_numbers("1,1,0.27", "--masses")
    [1.0, 1.0, 0.27]
    """
    items = text.split(",")
    try:
        if any(not t.strip() for t in items):
            raise ValueError
        return [kind(t) for t in items]
    except ValueError:
        raise CLIError(f"{option}={text!r} is not allowed; give comma-separated {what}") from None


def parse_velocities(text: str, option: str = "--velocities") -> tuple[float, ...]:
    """Comma-separated kick velocities > 0.

    Examples
    --------
    >>> parse_velocities("0.5,1,2")
    (0.5, 1.0, 2.0)
    """
    try:
        items = [float(t) for t in text.split(",")]
    except ValueError:
        raise CLIError(
            f"{option}={text!r} is not allowed; give comma-separated numbers > 0 such as 0.5,1,2"
        ) from None
    try:
        return check_velocities(items)
    except ValueError:
        raise CLIError(
            f"{option}={text!r} is not allowed; give comma-separated numbers > 0 such as 0.5,1,2"
        ) from None


def parse_int(value, option: str, minimum: int = 1, maximum: int | None = None) -> int:
    """An integer option in ``[minimum, maximum]``."""
    try:
        return check_count(value, option, minimum, maximum)
    except ValueError as exc:
        raise CLIError(str(exc)) from None


class LazyHelp:
    """A help text made only when help is printed, so that building the parser loads nothing.

    argparse expands a help text with ``help % params``; this object does the same on the
    text ``make()`` returns.

    Examples
    --------
    >>> h = LazyHelp(lambda: "models: %(default)s")
    >>> h % {"default": "m1"}
    'models: m1'
    """

    def __init__(self, make):
        self._make = make

    def __str__(self) -> str:
        return self._make()

    def __mod__(self, params) -> str:
        return str(self) % params

    def strip(self) -> str:
        return str(self).strip()

    def __bool__(self) -> bool:
        return True


def add_model_argument(
    p: argparse.ArgumentParser, default: str = "all", multiple: bool = True
) -> None:
    """``--model NAME...|all`` (alias ``--closure``) with the registered models as help.

    The registry (and with it NumPy) is loaded only when the help is printed.
    """

    def text() -> str:
        from ..models import models

        names = ", ".join(f"{m.name} ({m.description})" for m in models())
        lead = f"registered models, or all (default {default}): " if multiple else "model: "
        return lead + names

    p.add_argument(
        "--model",
        "--closure",
        dest="model",
        nargs="+" if multiple else None,
        default=[default] if multiple else default,
        metavar="NAME",
        help=LazyHelp(text),
    )


def selected_models(values, multiple: bool = True) -> tuple[str, ...]:
    """The model names of ``--model`` (validated against the registry)."""
    from ..models import parse_models

    spec = values if multiple else [values]
    flat = [s for v in spec for s in str(v).split(",")]
    try:
        return parse_models(flat if "all" not in flat else "all", name="--model")
    except ValueError as exc:
        raise CLIError(str(exc)) from None


def finite_json(obj):
    """``obj`` with every non-finite float replaced by None (JSON null = "no value").

    Every JSON output of the ``lwa`` command goes through it, so no NaN or Infinity is
    ever printed as if it were a number.

    Examples
    --------
    >>> finite_json({"a": [1.0, float("nan")], "b": float("inf")})
    {'a': [1.0, None], 'b': None}
    """
    if isinstance(obj, dict):
        return {k: finite_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite_json(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
