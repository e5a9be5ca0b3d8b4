"""The one set of input validators every layer of lwa uses.

Each validator returns the cleaned value or raises :class:`ValueError` with a one-line
message that names the parameter, the value given and what is allowed. The CLI turns
that message into one line on stderr and exit status 2. Nothing beyond the standard
library is imported at load (NumPy only inside the array checks), so any layer, the
command-line parser included, can use it without pulling in NumPy or SymPy.
"""

from __future__ import annotations

import math
import numbers
from fractions import Fraction
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np

__all__ = [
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


def _number(name: str, value, what: str) -> float:
    """``value`` as a float, accepting ``"p/q"`` strings; a ValueError naming ``name``."""
    if isinstance(value, str):
        try:
            return float(Fraction(value.strip()))
        except (ValueError, ZeroDivisionError):
            raise ValueError(f"{name}={value!r} is not allowed; {what}") from None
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
