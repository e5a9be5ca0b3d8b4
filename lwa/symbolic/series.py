"""The algebra kernel: truncated power series in D of normalised differential polynomials.

Every quantity that appears when the lattice equations (eq1)-(eq2) are Taylor-expanded
is of the form ``D**j * u_x**k * f(r_2, r_3, ...)`` with the *normalised derivatives*

.. math:: r_n = \\partial_x^n u / u_x ,\\qquad r_1 = 1 .

A differential monomial of the paper maps as ``u_x^{k-1} u_xx = u_x^k r_2``,
``u_x^{k-3} u_xx^3 = u_x^k r_2^3``, ``u_x^{k-2} u_xx u_xxx = u_x^k r_2 r_3`` and
``u_x^{k-1} u_4x = u_x^k r_4``. Working with ``f`` alone turns every operation into
polynomial arithmetic (SymPy's sparse ``ring``), which keeps the derivation fast even for a
symbolic exponent k. The total x-derivative acts on ``u_x^k f`` through the derivation

.. math:: \\partial_x (u_x^k f) = u_x^k \\Big[k r_2 f + \\sum_n (r_{n+1} - r_n r_2)
          \\frac{\\partial f}{\\partial r_n}\\Big] .

A truncated series is stored as a ring element with ``D`` as one of its generators; terms of
degree in ``D`` above the truncation order are dropped after every product.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp
from sympy.polys.rings import PolyElement, ring

from ..validate import parse_fraction

__all__ = ["Algebra", "normalise_k"]


def normalise_k(k) -> sp.Expr:
    """Return the contact exponent as an exact SymPy number or symbol.

    Parameters
    ----------
    k : sympy.Symbol, int, float, str or sympy.Rational
        Contact exponent of the power law ``F = delta**k``. Floats are converted to the
        exact decimal they print as (``1.7 -> 17/10``); strings are read by the grammar
        of lwa.validate (``"3/2"``). Numeric values must satisfy ``k > 1``.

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
    if isinstance(k, sp.Symbol):
        return sp.Symbol("k", positive=True)
    if isinstance(k, (bool, np.bool_)):
        raise ValueError(f"k={k!r}: the contact exponent must be a number > 1 or a Symbol")
    if isinstance(k, (np.floating, np.integer)):  # numpy scalars: their Python value
        k = k.item()
    try:
        if isinstance(k, float):
            value = sp.Rational(repr(k))
        elif isinstance(k, str):
            if k.strip() == "k":
                return sp.Symbol("k", positive=True)
            value = sp.Rational(*parse_fraction(k, "k").as_integer_ratio())  # a grammar
        else:
            value = sp.Rational(k)
    except (TypeError, ValueError, sp.SympifyError) as exc:
        raise ValueError(
            f"k={k!r}: the contact exponent must be a number > 1 (int, float, "
            f"'p/q') or the symbol 'k'"
        ) from exc
    if not value > 1:
        raise ValueError(
            f"k={k!r}: the contact exponent must be > 1 (k = 1 is the linear chain, "
            f"which has no highly nonlinear solitary wave)"
        )
    return value


@dataclass(frozen=True)
class Algebra:
    """Polynomial ring holding the series of one derivation.

    Parameters
    ----------
    order : int
        Number N of consistency coefficients b_1..b_N; series in D are truncated at
        ``D**(order - 1)`` relative to the leading ``D**k``.
    k : sympy.Expr
        Exact contact exponent or the symbol ``k`` (see :func:`normalise_k`).
    """

    order: int
    k: sp.Expr

    def __reduce__(self):
        # pickled by its inputs; the ring (a cached property) is rebuilt on first use
        return (Algebra, (self.order, self.k))

    @cached_property
    def symbols(self):
        """Generators: D, r_2..r_{N+1}, b_2..b_N, m1, m2 (and k when symbolic)."""
        D = sp.Symbol("D", positive=True)
        rs = [sp.Symbol(f"r{n}") for n in range(2, self.order + 2)]
        bs = [sp.Symbol(f"b{n}") for n in range(2, self.order + 1)]
        m1, m2 = sp.symbols("m1 m2", positive=True)
        gens = [D, *rs, *bs, m1, m2]
        if self.k.is_Symbol:
            gens.append(self.k)
        return gens

    @cached_property
    def ring(self):
        R, *_ = ring(self.symbols, sp.QQ)
        return R

    @cached_property
    def gens(self) -> dict[str, PolyElement]:
        return {str(s): g for s, g in zip(self.symbols, self.ring.gens)}

    @property
    def D(self) -> PolyElement:
        return self.gens["D"]

    def r(self, n: int) -> PolyElement:
        """Normalised derivative r_n = (d^n u/dx^n)/u_x as a ring element (r_1 = 1)."""
        if n == 1:
            return self.ring.one
        return self.gens[f"r{n}"]

    def b(self, n: int) -> PolyElement:
        """Consistency coefficient b_n; b_1 = 1 is fixed by the leading order."""
        if n == 1:
            return self.ring.one
        return self.gens[f"b{n}"]

    @property
    def kk(self) -> PolyElement:
        """The exponent k as a ring element."""
        if self.k.is_Symbol:
            return self.gens["k"]
        return self.ring(self.k)

    # -- series operations --------------------------------------------------------------
    def truncate(self, p: PolyElement, top: int | None = None) -> PolyElement:
        """Drop every term of degree in D above ``top`` (default ``order - 1``)."""
        top = self.order - 1 if top is None else top
        return self.ring({m: c for m, c in p.items() if m[0] <= top})

    def mul(self, a: PolyElement, b: PolyElement) -> PolyElement:
        return self.truncate(a * b)

    def coeff_D(self, p: PolyElement, j: int) -> PolyElement:
        """Coefficient of D**j (a polynomial in the r's, b's, masses and k)."""
        return self.ring({(0,) + m[1:]: c for m, c in p.items() if m[0] == j})

    def binomial_power(self, X: PolyElement, exponent) -> PolyElement:
        """(1 + X)**exponent as a truncated binomial series, X = O(D)."""
        result = self.ring.one
        term = self.ring.one
        top = self.order - 1
        for m in range(1, top + 1):
            # term <- term * X * (exponent - m + 1) / m   (binomial coefficient times X**m)
            term = self.truncate(term * X) * (exponent - (m - 1)) * self.ring(sp.Rational(1, m))
            if not term:
                break
            result += term
        return result

    def dx(self, f: PolyElement, weight: PolyElement | None = None) -> PolyElement:
        """Total x-derivative of ``u_x**weight * f`` divided by ``u_x**weight``.

        Parameters
        ----------
        f : PolyElement
            Polynomial in the normalised derivatives r_n.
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
                if n == self.order + 1:
                    raise RuntimeError("derivative beyond the truncation order")
                out += (self.r(n + 1) - rn * r2) * df
        return out

    def D_dx(self, p: PolyElement) -> PolyElement:
        """The operator ``D d/dx`` on a series, truncated (weight and D-degree rise together)."""
        return self.truncate(self.D * self.dx(self.truncate(p, self.order - 2)))

    def to_expr(self, p: PolyElement) -> sp.Expr:
        return p.as_expr()
