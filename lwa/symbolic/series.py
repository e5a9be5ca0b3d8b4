"""The algebra kernel: truncated power series in D of normalised differential polynomials.

Every quantity that appears when the lattice equations of a cell are Taylor-expanded is of
the form ``D**j * u_x**k * f(r_2, r_3, ...)`` with the *normalised derivatives*

.. math:: r_n = \\partial_x^n u / u_x ,\\qquad r_1 = 1 .

A differential monomial of the paper maps as ``u_x^{k-1} u_xx = u_x^k r_2``,
``u_x^{k-3} u_xx^3 = u_x^k r_2^3``, ``u_x^{k-2} u_xx u_xxx = u_x^k r_2 r_3`` and
``u_x^{k-1} u_4x = u_x^k r_4``. Working with ``f`` alone turns every operation into
polynomial arithmetic (SymPy's sparse ``ring``) over the field of the cell's parameters
(symbolic masses, the exponent k when symbolic, compression shares), which keeps the
derivation fast. The total x-derivative acts on ``u_x^w f`` through the derivation

.. math:: \\partial_x (u_x^w f) = u_x^w \\Big[w r_2 f + \\sum_n (r_{n+1} - r_n r_2)
          \\frac{\\partial f}{\\partial r_n}\\Big] .

A truncated series is a ring element with ``D`` as its first generator; terms of degree in
``D`` above the truncation order are dropped.

Exact inputs
------------
``exact`` is the one conversion of the engine's inputs (masses, stiffnesses, k) to
exact SymPy values. Text is never given to SymPy: a string is read only as the symbol
``"k"`` (for the exponent) or as a number literal by :class:`fractions.Fraction`
(``"3/2"``, ``"2.5"``), the reading :mod:`lwa.validate` gives ``"p/q"`` text.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property

import sympy as sp
from sympy.polys.polyutils import _sort_gens
from sympy.polys.rings import PolyElement, ring

from ..validate import parse_fraction

__all__ = ["Algebra", "exact", "normalise_k"]

#: The symbol of a symbolic contact exponent.
K_SYMBOL = sp.Symbol("k", positive=True)


def exact(value, name: str) -> sp.Expr:
    """``value`` as an exact SymPy number or expression (no text is evaluated).

    Parameters
    ----------
    value : int, float, fractions.Fraction, numpy scalar, str or sympy.Expr
        Floats become the exact decimal they print as (``0.27 -> 27/100``); a string must
        be a number literal (``"3/2"``, ``"2.5"``, read by :class:`fractions.Fraction`).
    name : str
        The parameter's name, for the error message.

    Raises
    ------
    ValueError
        For booleans, unreadable text and objects that are not numbers or expressions.

    Examples
    --------
    >>> exact(0.27, "m"), exact("3/2", "k"), exact(sp.Symbol("w"), "m")
    (27/100, 3/2, w)
    """
    what = "a number (int, float, 'p/q'), a SymPy Rational or a SymPy expression"
    if isinstance(value, bool) or type(value).__name__ == "bool_":
        raise ValueError(f"{name}={value!r}: must be {what}")
    if isinstance(value, str):
        try:
            return sp.Rational(*parse_fraction(value, name).as_integer_ratio())  # a grammar
        except ValueError:
            raise ValueError(f"{name}={value!r}: must be {what}") from None
    if type(value).__module__ == "numpy" and hasattr(value, "item"):  # a numpy scalar
        value = value.item()
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{name}={value!r}: must be finite")
        return sp.Rational(repr(value))
    if isinstance(value, Fraction):
        return sp.Rational(value.numerator, value.denominator)
    try:
        expr = sp.sympify(value, strict=True)
    except (sp.SympifyError, TypeError, ValueError):
        raise ValueError(f"{name}={value!r}: must be {what}") from None
    if not isinstance(expr, sp.Expr):
        raise ValueError(f"{name}={value!r}: must be {what}")
    if expr.is_Float:
        expr = sp.Rational(str(expr))
    return expr


def normalise_k(k) -> sp.Expr:
    """Return the contact exponent as an exact SymPy number or symbol.

    Parameters
    ----------
    k : sympy.Symbol, int, float, str or sympy.Rational
        Contact exponent of the power law ``F = delta**k``. Floats are converted to the
        exact decimal they print as (``1.7 -> 17/10``); a string is ``"k"`` (symbolic) or
        a number literal (``"3/2"``, see ``exact``). Numeric values must be > 1.

    Returns
    -------
    sympy.Expr
        ``sympy.Symbol('k', positive=True)`` for symbolic input, else a ``Rational``.

    Examples
    --------
    >>> normalise_k(1.5)
    3/2
    >>> normalise_k("5/2")
    5/2
    >>> import numpy as np
    >>> normalise_k(np.float64(2.5)), normalise_k(np.int64(2))
    (5/2, 2)
    """
    if isinstance(k, sp.Symbol) or (isinstance(k, str) and k.strip() == "k"):
        return K_SYMBOL
    try:
        value = exact(k, "k")
        if not value.is_Rational:
            raise ValueError
    except ValueError:
        raise ValueError(
            f"k={k!r}: the contact exponent must be a number > 1 (int, float, "
            f"'p/q') or the symbol 'k'"
        ) from None
    if not value > 1:
        raise ValueError(
            f"k={k!r}: the contact exponent must be > 1 (k = 1 is the linear chain, "
            f"which has no highly nonlinear solitary wave)"
        )
    return value


@dataclass(frozen=True)
class Algebra:
    """Truncated series in D of polynomials in the normalised derivatives r_n.

    Parameters
    ----------
    order : int
        Number of consistency coefficients per bead; the series hold ``r_2..r_(order+1)``
        and are truncated at ``D**(order - 1)`` relative to the leading ``D**k``.
    k : sympy.Expr
        Exact contact exponent or the symbol ``k`` (see :func:`normalise_k`).
    params : tuple, default ()
        Further symbols of the coefficient field (symbolic masses, compression shares);
        the field is ``QQ(params, k)`` in SymPy's default order of generators, so that
        :func:`lwa.symbolic.consistency.factored` writes its elements as
        ``sympy.factor`` does.
    """

    order: int
    k: sp.Expr
    params: tuple = ()

    def __reduce__(self):
        # pickled by its inputs; the ring (a cached property) is rebuilt on first use
        return (Algebra, (self.order, self.k, self.params))

    @cached_property
    def field_symbols(self) -> tuple:
        """Generators of the coefficient field, in SymPy's default order."""
        syms = set(self.params) | ({self.k} if self.k.is_Symbol else set())
        return tuple(_sort_gens(syms)) if syms else ()

    @cached_property
    def domain(self):
        """The coefficient field: ``QQ`` or ``QQ(field_symbols)``."""
        return sp.QQ.frac_field(*self.field_symbols) if self.field_symbols else sp.QQ

    @cached_property
    def _ring(self):
        names = ["D"] + [f"r{n}" for n in range(2, self.order + 2)]
        R, *gens = ring(names, self.domain)
        return R, gens

    @property
    def ring(self):
        """The polynomial ring ``domain[D, r_2, ..., r_(order+1)]``."""
        return self._ring[0]

    @property
    def D(self) -> PolyElement:
        return self._ring[1][0]

    def r(self, n: int) -> PolyElement:
        """Normalised derivative r_n = (d^n u/dx^n)/u_x as a ring element (r_1 = 1)."""
        return self.ring.one if n == 1 else self._ring[1][n - 1]

    def c(self, value) -> PolyElement:
        """A constant of the ring from a SymPy expression of the field's symbols."""
        return self.ring(self.domain.from_sympy(sp.sympify(value, strict=True)))

    def element(self, value):
        """A SymPy expression of the field's symbols as an element of the field."""
        return self.domain.from_sympy(sp.sympify(value, strict=True))

    @cached_property
    def kk(self) -> PolyElement:
        """The exponent k as a constant of the ring."""
        return self.c(self.k)

    # -- series operations --------------------------------------------------------------
    def truncate(self, p: PolyElement, top: int | None = None) -> PolyElement:
        """Drop every term of degree in D above ``top`` (default ``order - 1``)."""
        top = self.order - 1 if top is None else top
        return self.ring({m: c for m, c in p.items() if m[0] <= top})

    def coeff_D(self, p: PolyElement, j: int) -> PolyElement:
        """Coefficient of D**j (a polynomial in the r's over the field)."""
        return self.ring({(0,) + m[1:]: c for m, c in p.items() if m[0] == j})

    def binomial_power(self, X: PolyElement, exponent: PolyElement, top: int) -> PolyElement:
        """``(1 + X)**exponent`` as a truncated series (X = O(D)), to D**top.

        By J. C. P. Miller's recurrence for a power of a series ``f = 1 + X``:
        ``n g_n = sum_{j=1..n} ((exponent + 1) j - n) f_j g_(n-j)``, ``g_0 = 1``, one
        product of D-free coefficients per term instead of powers of the whole series.
        """
        f = [self.coeff_D(X, j) for j in range(top + 1)]
        if f[0]:  # pragma: no cover - the compressions' series start at their share
            raise ValueError("binomial_power needs X = O(D)")
        g = [self.ring.one]
        for n in range(1, top + 1):
            acc = self.ring.zero
            for j in range(1, n + 1):
                if f[j] and g[n - j]:
                    acc += ((exponent + 1) * j - n) * f[j] * g[n - j]
            g.append(acc * self.c(sp.Rational(1, n)))
        return sum((g[n] * self.D**n for n in range(top + 1) if g[n]), self.ring.zero)

    def dx(self, f: PolyElement, weight: PolyElement | None = None) -> PolyElement:
        """Total x-derivative of ``u_x**weight * f`` divided by ``u_x**weight``.

        Parameters
        ----------
        f : PolyElement
            Polynomial in the normalised derivatives r_n (no D).
        weight : PolyElement, optional
            Power of u_x carried in front of f; defaults to k (every lattice force is
            ``u_x**k`` times a polynomial).
        """
        weight = self.kk if weight is None else weight
        r2 = self.r(2)
        out = weight * r2 * f
        for n in range(2, self.order + 2):
            rn = self.r(n)
            df = f.diff(rn)
            if df:
                if n == self.order + 1:  # pragma: no cover - guarded by truncation
                    raise RuntimeError("derivative beyond the truncation order")
                out += (self.r(n + 1) - rn * r2) * df
        return out

    def D_dx(self, p: PolyElement, top: int) -> PolyElement:
        """The operator ``D d/dx`` on a series truncated at D**top (weight k)."""
        return self.truncate(self.D * self.dx(self.truncate(p, top - 1)), top)
