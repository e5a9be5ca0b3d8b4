"""Shared argument parsers of the ``lwa`` command and its one error convention.

Every parser raises :class:`CLIError` (or ValueError) with a one-line message that names
the option, the value given and what is allowed; :func:`lwa.cli.command.main` prints it as
``lwa COMMAND: error: MESSAGE`` and exits with status 2.
"""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from ..validate import (
    check_count,
    check_velocities,
    parse_counts,
    parse_exponent,
    parse_fraction,
    parse_list,
    parse_positive,
    parse_range,
)

__all__ = [
    "CLIError",
    "parse_k",
    "parse_exact_k",
    "parse_exact",
    "parse_exact_list",
    "parse_cell",
    "parse_omega",
    "parse_numbers",
    "parse_velocities",
    "parse_int",
    "number_arg",
    "integer_arg",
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
    """A numeric contact exponent > 1 (``3/2``, ``2.5``), read by the grammar of
    :mod:`lwa.validate` (never evaluated).

    Examples
    --------
    >>> parse_k("3/2")
    1.5
    """
    try:
        return float(parse_exponent(text, option))
    except ValueError as exc:
        raise CLIError(str(exc)) from None


def parse_exact_k(text: str, option: str = "--k"):
    """An exact contact exponent: the string ``"k"`` (symbolic) or a Fraction > 1.

    Read by :func:`lwa.validate.parse_exponent` (a grammar; nothing is evaluated).

    Examples
    --------
    >>> parse_exact_k("1.5"), parse_exact_k("k")
    (Fraction(3, 2), 'k')
    """
    try:
        return parse_exponent(text, option, symbolic=True)
    except ValueError as exc:
        raise CLIError(str(exc)) from None


def parse_exact(text: str, option: str, what: str = "give a finite number > 0, like 0.27"):
    """An exact positive number of user text (a Fraction of its decimal digits).

    Examples
    --------
    >>> parse_exact("0.2787", "--m2")
    Fraction(2787, 10000)
    """
    try:
        return parse_positive(text, option, what)
    except ValueError as exc:
        raise CLIError(str(exc)) from None


def parse_omega(text: str, option: str = "--omega", positive: bool = False) -> np.ndarray:
    """A number, a comma list ``0.1,0.5,1`` or a range ``start:stop:count``.

    ``positive=True`` requires every value > 0 (simulated chains); otherwise >= 0 is
    allowed (the theory's m2/m1 -> 0 limit). At most 10^6 values. Read by the grammar of
    :mod:`lwa.validate`: ``nan``, ``inf`` and anything but numbers are refused.

    Examples
    --------
    >>> parse_omega("0:1:3").tolist()
    [0.0, 0.5, 1.0]
    >>> parse_omega("1,,2")
    Traceback (most recent call last):
    ...
    lwa.cli.parsers.CLIError: --omega='1,,2' is not allowed; an item of the list is empty \
(give comma-separated mass ratios m2/m1 >= 0)
    """
    import numpy as np  # here, so that building the parser does not load NumPy

    sign = "> 0" if positive else ">= 0"
    what = f"give mass ratios m2/m1 {sign}"
    try:
        if isinstance(text, str) and ":" in text:
            a, b, n = parse_range(text, option)
            exact = [a, b]
            values = np.linspace(float(a), float(b), n)
        else:
            exact = parse_list(text, option, parse_fraction, f"mass ratios m2/m1 {sign}")
            values = np.array([float(v) for v in exact])
    except ValueError as exc:
        raise CLIError(
            str(exc)
            + (
                ""
                if "empty" in str(exc) or ":" in text
                else " (a number, a comma-separated list 0.1,0.5 or a range start:stop:count "
                "0.05:1:20)"
            )
        ) from None
    bad = [v for v in exact if not (v > 0 if positive else v >= 0)]
    if bad:
        raise CLIError(f"{option}={text!r} is not allowed; {what} (got {float(bad[0])!r})")
    return values


def parse_numbers(text: str, option: str, kind=float, what: str = "numbers") -> list:
    """A comma-separated list of numbers (no empty items): ``--masses 1,1,0.27``.

    ``kind=float``: finite numbers of the grammar of :mod:`lwa.validate`, as floats;
    ``kind=int``: integers (ASCII digits).

    Examples
    --------
    >>> parse_numbers("1,1,0.27", "--masses")
    [1.0, 1.0, 0.27]
    """
    try:
        if kind is int:
            return [int(v) for v in parse_list(text, option, _integer, what)]
        return [float(v) for v in parse_list(text, option, parse_fraction, what)]
    except ValueError:
        raise CLIError(f"{option}={text!r} is not allowed; give comma-separated {what}") from None


def parse_exact_list(text: str, option: str, what: str = "finite numbers > 0") -> list:
    """A comma-separated list of exact numbers > 0 (Fractions of their decimal digits).

    Examples
    --------
    >>> parse_exact_list("1,0.27", "--masses")
    [Fraction(1, 1), Fraction(27, 100)]
    """
    try:
        return parse_list(text, option, parse_positive, what)
    except ValueError as exc:
        raise CLIError(str(exc)) from None


def _integer(text: str, name: str) -> int:
    t = text.strip()
    if not (t.isascii() and t.isdigit() and len(t) <= 12):
        raise ValueError(f"{name}={text!r} is not allowed; give an integer")
    return int(t)


def parse_velocities(text: str, option: str = "--velocities") -> tuple[float, ...]:
    """Comma-separated kick velocities > 0.

    Examples
    --------
    >>> parse_velocities("0.5,1,2")
    (0.5, 1.0, 2.0)
    """
    try:
        items = [float(v) for v in parse_list(text, option, parse_positive)]
        return check_velocities(items)
    except ValueError:
        raise CLIError(
            f"{option}={text!r} is not allowed; give comma-separated numbers > 0 such as 0.5,1,2"
        ) from None


def parse_cell(text: str, option: str = "--cell", n: int | None = None, maximum: int = 20):
    """Bead counts ``N1:N2...`` of a cell (:func:`lwa.validate.parse_counts`), as text.

    Returns the normalised text ``"2:1"`` (what the library functions take), or None.

    Examples
    --------
    >>> parse_cell(" 2 : 1 ", n=2)
    '2:1'
    """
    if text is None:
        return None
    try:
        return ":".join(map(str, parse_counts(text, option, n, maximum)))
    except ValueError as exc:
        raise CLIError(str(exc)) from None


def number_arg(text: str) -> float:
    """argparse ``type=`` of a numeric option: a finite number of the grammar of
    :mod:`lwa.validate` as a float (``nan``, ``inf``, ``1e999``, non-ASCII digits and
    expressions are refused; argparse names the option in its one-line error).

    Examples
    --------
    >>> number_arg("1e-3"), number_arg("3/2")
    (0.001, 1.5)
    """
    try:
        return float(parse_fraction(text, "value", "give a finite number like 0.5, 1e-3 or 3/2"))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc).split("=", 1)[1]) from None


def integer_arg(text: str) -> int:
    """argparse ``type=`` of an integer option: ASCII digits (an optional sign).

    Examples
    --------
    >>> integer_arg("250")
    250
    """
    t = text.strip() if isinstance(text, str) else ""
    body = t[1:] if t[:1] in "+-" else t
    if not (body.isascii() and body.isdigit() and len(body) <= 18):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; give an integer like 4")
    return int(t)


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
