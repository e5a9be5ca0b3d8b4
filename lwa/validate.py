"""The one set of input validators and parsers of user text every layer of lwa uses.

Each validator returns the cleaned value or raises :class:`ValueError` with a one-line
message that names the parameter, the value given and what is allowed. The CLI turns
that message into one line on stderr and exit status 2. Nothing beyond the standard
library is imported at load (NumPy only inside the array checks), so any layer, the
command-line parser included, can use it without pulling in NumPy or SymPy.

User text is parsed by a small grammar, never evaluated (no ``eval``, ``exec``,
``sympify`` or ``parse_expr`` anywhere on its path)::

    number   := sign? digits ("." digits?)? exponent? | sign? "." digits exponent?
    exponent := ("e" | "E") sign? digit{1,3}
    fraction := number ("/" number)?          (spaces around "/" allowed)
    list     := fraction ("," fraction)*
    range    := fraction ":" fraction ":" digits   (start:stop:count)
    cell     := digits (":" digits)*

Digits are the ASCII digits 0-9 (no other scripts, no ``_`` separators). A number
becomes the exact ``fractions.Fraction`` of its decimal digits (``0.2787`` is
2787/10000: no float round trip, no guessing of radicals), and it must lie in the range
of a double (``1e999``, ``nan``, ``inf`` are refused), so every value the grammar lets
through is also a finite float. Texts longer than :data:`MAX_TEXT` characters are
refused before matching, and numbers of more than :data:`MAX_DIGITS` significant
digits are refused (every digit enlarges the exact results).
"""

from __future__ import annotations

import math
import numbers
import re
import sys
from fractions import Fraction
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "MAX_TEXT",
    "MAX_DIGITS",
    "parse_fraction",
    "parse_positive",
    "parse_exponent",
    "parse_list",
    "parse_range",
    "parse_counts",
    "check_k",
    "check_omega",
    "check_masses",
    "check_stiffness",
    "check_positive",
    "check_count",
    "check_velocities",
]

# numbers.Real and numbers.Integral include NumPy's scalars (NumPy registers them), so
# this module needs NumPy only for the array checks and imports it there.
_REAL = numbers.Real

#: Longest user text any parser here reads (longer texts are refused before matching).
MAX_TEXT = 200
#: Most significant digits of one number (a size budget of the exact results).
MAX_DIGITS = 30

_NUM = r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]{1,3})?"
_NUMBER = re.compile(r"([+-]?)([0-9]*)(?:\.([0-9]*))?(?:[eE]([+-]?[0-9]{1,3}))?", re.ASCII)
_FRACTION = re.compile(rf"\s*({_NUM})\s*(?:/\s*({_NUM})\s*)?", re.ASCII)
_COUNTS = re.compile(r"\s*[0-9]{1,6}(?:\s*:\s*[0-9]{1,6})*\s*", re.ASCII)

#: The magnitudes a parsed number may have: those of a normal double.
_TINY = Fraction(sys.float_info.min)
_HUGE = Fraction(sys.float_info.max)


def _show_text(text) -> str:
    """``repr(text)``, shortened to 60 characters (a refused text may be long)."""
    r = repr(text)
    return r if len(r) <= 60 else r[:57] + "..."


def _decimal(text: str) -> Fraction:
    """The exact value of one matched decimal (a string of the ``number`` rule)."""
    m = _NUMBER.fullmatch(text)
    sign, whole, frac, exp = m.groups()
    frac = frac or ""
    value = Fraction(int((whole or "0") + frac), 10 ** len(frac))
    if exp:
        e = int(exp)
        value = value * 10**e if e >= 0 else value / 10**-e
    return -value if sign == "-" else value


def _digits(text: str) -> int:
    """Significant digits of one matched decimal (leading and trailing zeros aside)."""
    mantissa = re.split("[eE]", text)[0].lstrip("+-").replace(".", "")
    return len(mantissa.strip("0"))


def _in_range(value: Fraction) -> bool:
    return value == 0 or _TINY <= abs(value) <= _HUGE


def parse_fraction(text, name: str, what: str = "give a number like 0.27, 1e-3 or 3/2"):
    """An exact number from user text: a decimal or a fraction ``p/q`` of decimals.

    The grammar is in the module docstring; nothing is evaluated. The value is the exact
    ``fractions.Fraction`` of the digits and lies within the range of a double.

    Parameters
    ----------
    text : str
        The user's text.
    name : str
        The parameter or option named in the error message.
    what : str
        What is allowed, for the error message.

    Returns
    -------
    fractions.Fraction

    Raises
    ------
    ValueError
        ``"{name}={text!r} is not allowed; {what}"`` for anything else (``nan``, ``inf``,
        ``1e999``, ``1/0``, expressions, non-ASCII digits, an empty text).

    Examples
    --------
    >>> parse_fraction("0.2787", "m2")
    Fraction(2787, 10000)
    >>> parse_fraction(" 3 / 2 ", "k")
    Fraction(3, 2)
    >>> parse_fraction("__import__('os')", "k")
    Traceback (most recent call last):
    ...
    ValueError: k="__import__('os')" is not allowed; give a number like 0.27, 1e-3 or 3/2
    """
    bad = ValueError(f"{name}={_show_text(text)} is not allowed; {what}")
    if not isinstance(text, str) or len(text) > MAX_TEXT:
        raise bad
    m = _FRACTION.fullmatch(text)
    if m is None:
        raise bad
    for part in (m.group(1), m.group(2)):
        if part is not None and _digits(part) > MAX_DIGITS:
            raise ValueError(
                f"{name}={_show_text(text)} is not allowed; {what} (at most {MAX_DIGITS} "
                "significant digits: exact results grow with every digit)"
            )
    value = _decimal(m.group(1))
    if m.group(2) is not None:
        den = _decimal(m.group(2))
        if den == 0:
            raise bad
        value = value / den
    if not _in_range(value):
        raise ValueError(
            f"{name}={_show_text(text)} is not allowed; {what} (the value is outside the "
            "range of a double, 2.2e-308 to 1.8e308 in magnitude)"
        )
    return value


def parse_positive(text, name: str, what: str = "give a finite number > 0, like 0.27 or 1/3"):
    """An exact number > 0 from user text (:func:`parse_fraction`).

    Examples
    --------
    >>> parse_positive("1e-100", "m1") == Fraction(1, 10**100)
    True
    """
    value = parse_fraction(text, name, what)
    if not value > 0:
        raise ValueError(f"{name}={_show_text(text)} is not allowed; {what}")
    return value


def parse_exponent(text, name: str = "k", symbolic: bool = False):
    """A contact exponent from user text: a number > 1, or the symbol ``k`` if allowed.

    Returns a ``fractions.Fraction``, or the string ``"k"`` (``symbolic=True``).

    Examples
    --------
    >>> parse_exponent("3/2"), parse_exponent("k", symbolic=True)
    (Fraction(3, 2), 'k')
    >>> parse_exponent("1")
    Traceback (most recent call last):
    ...
    ValueError: k='1' is not allowed; the contact exponent must be a finite number > 1 \
(k = 1 is the linear chain), like 3/2 or 2.5
    """
    what = "the contact exponent must be a finite number > 1 (k = 1 is the linear chain)"
    what += ", like 3/2 or 2.5" + (", or the symbol k" if symbolic else "")
    if isinstance(text, str) and text.strip() == "k":
        if symbolic:
            return "k"
        raise ValueError(
            f"{name}={text!r} is not allowed; this command needs a number (e.g. 3/2), "
            "not the symbol k"
        )
    value = parse_fraction(text, name, what)
    if not value > 1:
        raise ValueError(f"{name}={_show_text(text)} is not allowed; {what}")
    return value


def parse_list(text, name: str, item=parse_fraction, what: str = "numbers", **kwargs) -> list:
    """A comma-separated list of items of user text, each read by ``item(t, name, ...)``.

    No empty item; the error names the whole text and the item refused.

    Examples
    --------
    >>> parse_list("1, 1, 0.27", "masses", parse_positive)
    [Fraction(1, 1), Fraction(1, 1), Fraction(27, 100)]
    """
    if not isinstance(text, str) or len(text) > MAX_TEXT * 50:
        raise ValueError(f"{name}={_show_text(text)} is not allowed; give comma-separated {what}")
    items = text.split(",")
    if any(not t.strip() for t in items):
        raise ValueError(
            f"{name}={_show_text(text)} is not allowed; an item of the list is empty "
            f"(give comma-separated {what})"
        )
    out = []
    for t in items:
        try:
            out.append(item(t, name, **kwargs))
        except ValueError as exc:
            detail = str(exc).split("; ", 1)[-1]
            raise ValueError(
                f"{name}={_show_text(text)} is not allowed; the item {_show_text(t.strip())}: "
                f"{detail}"
            ) from None
    return out


def parse_range(text, name: str, max_count: int = 1_000_000):
    """A range ``start:stop:count`` of user text: two exact numbers and a count.

    Examples
    --------
    >>> parse_range("0.05:1:20", "omega")
    (Fraction(1, 20), Fraction(1, 1), 20)
    """
    what = "give a range start:stop:count such as 0.05:1:20"
    if not isinstance(text, str) or len(text) > MAX_TEXT or text.count(":") != 2:
        raise ValueError(f"{name}={_show_text(text)} is not allowed; {what}")
    ends = []
    for label, part in zip(("start", "stop"), text.split(":")[:2]):
        try:
            ends.append(parse_fraction(part, name))
        except ValueError as exc:
            detail = str(exc).split("; ", 1)[-1]
            raise ValueError(
                f"{name}={_show_text(text)} is not allowed; the {label} "
                f"{_show_text(part.strip())}: {detail}"
            ) from None
    a, b = ends
    count = text.split(":")[2].strip()
    if not (count.isascii() and count.isdigit() and len(count) <= 12):
        raise ValueError(
            f"{name}={_show_text(text)} is not allowed; the count {_show_text(count)} must be "
            f"an integer in 1..{max_count}"
        )
    n = int(count)
    if not 1 <= n <= max_count:
        raise ValueError(
            f"{name}={_show_text(text)} is not allowed; the count must be in 1..{max_count}"
        )
    return a, b, n


def parse_counts(text, name: str = "cell", n: int | None = None, maximum: int = 20):
    """Bead counts per material of a cell, ``"N1:N2..."`` (each in 1..``maximum``).

    ``n``: the number of counts required (one per material), or None for any.

    Examples
    --------
    >>> parse_counts("2:1", n=2)
    (2, 1)
    >>> parse_counts("2:1:1", n=2)
    Traceback (most recent call last):
    ...
    ValueError: cell='2:1:1' is not allowed; give 2 bead counts in 1..20 separated by ':', like 2:1
    """
    like = "like 2:1" if n in (None, 2) else "like " + ":".join(["1"] * n)
    how = "bead counts" if n is None else f"{n} bead count{'s' if n != 1 else ''}"
    what = f"give {how} in 1..{maximum} separated by ':', {like}"
    if isinstance(text, (tuple, list)) and all(
        isinstance(c, numbers.Integral) and not isinstance(c, bool) for c in text
    ):
        counts = tuple(int(c) for c in text)
    elif isinstance(text, str) and len(text) <= MAX_TEXT and _COUNTS.fullmatch(text):
        counts = tuple(int(c) for c in text.split(":"))
    else:
        raise ValueError(f"{name}={_show_text(text)} is not allowed; {what}")
    if (n is not None and len(counts) != n) or any(not 1 <= c <= maximum for c in counts):
        raise ValueError(f"{name}={_show_text(text)} is not allowed; {what}")
    return counts


def _number(name: str, value, what: str) -> float:
    """``value`` as a float, accepting ``"p/q"`` strings; a ValueError naming ``name``."""
    if isinstance(value, str):
        return float(parse_fraction(value, name, what))
    if isinstance(value, bool) or not isinstance(value, _REAL):
        raise ValueError(f"{name}={value!r} is not allowed; {what}")
    return float(value)


def check_k(k, name: str = "k") -> float:
    """A contact exponent: a finite number > 1 (``"3/2"`` strings accepted).

    Examples
    --------
    >>> import numpy as np
    >>> check_k("3/2"), check_k(np.float64(2.5))
    (1.5, 2.5)
    >>> check_k(1)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: k=1 is not allowed; the contact exponent must be a finite number > 1 ...
    """
    what = "the contact exponent must be a finite number > 1 (k = 1 is the linear chain)"
    value = _number(name, k, what)
    if not (math.isfinite(value) and value > 1):
        raise ValueError(f"{name}={_show(k)} is not allowed; {what}")
    return value


def _show(x) -> str:
    if type(x).__module__ == "numpy" and hasattr(x, "item"):  # a NumPy scalar
        return repr(x.item())
    return repr(x)


def check_positive(value, name: str, what: str = "a finite number > 0") -> float:
    """A finite number > 0 (``"p/q"`` strings accepted).

    Examples
    --------
    >>> check_positive("1/4", "omega")
    0.25
    """
    v = _number(name, value, f"it must be {what}")
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name}={_show(value)} is not allowed; it must be {what}")
    return v


def check_omega(omega, name: str = "omega") -> np.ndarray:
    """Mass ratios m2/m1: a non-empty 1-D array of finite values > 0.

    Examples
    --------
    >>> check_omega([0.5, 1]).tolist()
    [0.5, 1.0]
    """
    import numpy as np

    try:
        arr = np.atleast_1d(np.asarray(omega, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"{name}={omega!r} is not allowed; give numbers > 0") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name}={omega!r} is not allowed; give one or more numbers > 0")
    bad = arr[~(np.isfinite(arr) & (arr > 0))]
    if bad.size:
        raise ValueError(
            f"{name}={float(bad[0])!r} is not allowed; the mass ratio m2/m1 must be finite and > 0"
        )
    return arr


def _vector(values, name: str, what: str) -> tuple[float, ...]:
    import numpy as np

    try:
        arr = np.atleast_1d(np.asarray(values, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"{name}={values!r} is not allowed; {what}") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name}={values!r} is not allowed; {what}")
    bad = arr[~(np.isfinite(arr) & (arr > 0))]
    if bad.size:
        raise ValueError(f"{name}={values!r} is not allowed; {what} (got {float(bad[0])!r})")
    return tuple(float(x) for x in arr)


def check_masses(masses, name: str = "masses") -> tuple[float, ...]:
    """Bead masses: one or more finite numbers > 0.

    Examples
    --------
    >>> check_masses([1, 0.27])
    (1.0, 0.27)
    """
    return _vector(masses, name, "give one or more finite masses > 0")


def check_stiffness(stiffness, n: int, name: str = "stiffness") -> tuple[float, ...]:
    """Contact stiffnesses of a cell of ``n`` beads: ``n`` finite numbers > 0 (None: all 1).

    Examples
    --------
    >>> check_stiffness(None, 2)
    (1.0, 1.0)
    """
    if stiffness is None:
        return (1.0,) * n
    vals = _vector(stiffness, name, f"give {n} finite contact stiffnesses > 0")
    if len(vals) == 1:
        return vals * n
    if len(vals) != n:
        raise ValueError(
            f"{name}={stiffness!r} is not allowed; give one value or {n} (one per contact "
            "of the cell: bead i to bead i+1, the last one to the next cell)"
        )
    return vals


def check_count(value, name: str, minimum: int = 1, maximum: int | None = None) -> int:
    """An integer in ``[minimum, maximum]``.

    Examples
    --------
    >>> check_count(250, "beads", minimum=140)
    250
    """
    ok = not isinstance(value, bool) and isinstance(value, numbers.Integral)
    if ok:
        ok = value >= minimum and (maximum is None or value <= maximum)
    if not ok:
        rng = f">= {minimum}" if maximum is None else f"in [{minimum}, {maximum}]"
        raise ValueError(f"{name}={_show(value)} is not allowed; give an integer {rng}")
    return int(value)


def check_velocities(velocities, name: str = "velocities") -> tuple[float, ...]:
    """Kick velocities: one or more finite numbers > 0.

    Examples
    --------
    >>> check_velocities(1.0)
    (1.0,)
    """
    return _vector(velocities, name, "give one or more finite kick velocities > 0")
