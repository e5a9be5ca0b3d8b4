"""Taylor expansion of the dimer lattice and the order-by-order consistency solve.

The lattice (paper eq1-eq2)::

    m1 u_j'' = (w_j - u_j)**k - (u_j - w_{j-1})**k
    m2 w_j'' = (u_{j+1} - w_j)**k - (w_j - u_j)**k

with u_j at x, w_j at x + D and u_{j+1} at x + 2D. The two fields are tied by the
consistency ansatz (paper eq3, acoustic branch lambda = 1)::

    w = u + b1 D u_x + b2 D^2 u_xx + b3 D^3 u_xxx + ...

so that ``w_{j-1} = w(x - 2D)`` and ``u_{j+1} = u(x + 2D)``. Writing each contact
compression as ``D u_x (1 + X)`` and expanding ``(1 + X)**k`` binomially gives the forces

    R1 = D^k u_x^k rho1(D),    R2 = D^k u_x^k rho2(D)

as series in D whose coefficients are polynomials in r_n = d^n u / u_x (see
:mod:`lwa.symbolic.series`). Since ``w_tt = S u_tt`` with ``S = sum_j b_j D^j d^j/dx^j``
(``b_0 = 1``), the two equations of motion are *the same PDE* exactly when

    E = m2 S R1 - m1 R2 = 0 ,

an identity that involves no time derivative at all. Its coefficient of ``D^(k+n)`` is a
polynomial of weight n in the r's; ``b_(n+1)`` enters only its monomial
``u_x^(k-1) d^(n+1)u`` (with coefficient ``2 k (m1 + m2)``), which fixes ``b_(n+1)``. The
remaining monomials of the same order are *leftovers*: conditions the ansatz cannot meet.
They are returned, never dropped.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from .series import Algebra

__all__ = ["ConsistencyResult", "OrderResult", "solve_consistency", "leading_order", "monomial"]


def monomial(powers: dict[int, int], k) -> sp.Expr:
    """The differential monomial ``u_x^k * prod r_n^a_n`` written in u_x, u_xx, ...

    Parameters
    ----------
    powers : dict
        ``{n: a_n}`` for the normalised derivatives r_n = d^n u / u_x, n >= 2.
    k : sympy.Expr
        Contact exponent.

    Examples
    --------
    >>> import sympy as sp
    >>> monomial({2: 3}, sp.Rational(3, 2))
    u_xx**3/u_x**(3/2)
    """
    names = {1: "u_x", 2: "u_xx", 3: "u_xxx"}
    total = sum(powers.values())
    expr = sp.Symbol("u_x", positive=True) ** (k - total)
    for n, a in sorted(powers.items()):
        expr *= sp.Symbol(names.get(n, f"u_{n}x")) ** a
    return expr


@dataclass(frozen=True)
class OrderResult:
    """What the consistency condition says at one order ``D**(k + n)``.

    Attributes
    ----------
    n : int
        Order relative to the leading ``D**k``.
    unknown : str
        The coefficient fixed at this order (``"b{n+1}"``).
    equation : sympy.Expr
        The coefficient of the monomial ``u_x^(k-1) d^(n+1)u`` in E, set to zero.
    solution : sympy.Expr
        The value of the unknown, factored.
    leftovers : dict
        ``{monomial: coefficient}`` for every other monomial of E at this order, after
        substituting the solution (coefficients of ``D**(k+n)``, masses symbolic).
        Empty when the ansatz is consistent at this order.
    """

    n: int
    unknown: str
    equation: sp.Expr
    solution: sp.Expr
    leftovers: dict = field(default_factory=dict)


@dataclass(frozen=True)
class ConsistencyResult:
    """Consistency coefficients b_1..b_N and the expanded lattice forces."""

    k: sp.Expr
    order: int
    b: dict  # {n: expr}, n = 1..N
    orders: tuple  # OrderResult for n = 0..N-1
    rho1: dict  # {n: expr in r's}: coefficient of D^(k+n) u_x^k in R1 (b's substituted)
    rho2: dict  # same for R2
    algebra: Algebra = field(repr=False, compare=False, default=None)

    @property
    def leftovers(self) -> dict:
        """``{n: {monomial: coefficient}}`` for every order with a nonzero leftover."""
        return {o.n: o.leftovers for o in self.orders if o.leftovers}


def leading_order(k) -> tuple[sp.Expr, sp.Expr]:
    """Order ``D**k``: the equation for b_1 and its solution.

    At leading order both contacts of a bead are compressed by ``D u_x`` times
    ``b1`` or ``2 - b1``, and eq1 reads ``b1**k - (2 - b1)**k = 0`` (eq2 gives its
    negative). For k > 0 the left side is strictly increasing in b1 on (0, 2), where
    both compressions are positive, so its only root there is ``b1 = 1`` (paper beq1).

    Returns
    -------
    equation, solution : sympy.Expr
    """
    b1 = sp.Symbol("b1", positive=True)
    eq = b1**k - (2 - b1) ** k
    sol = sp.Integer(1)
    if sp.simplify(eq.subs(b1, sol)) != 0:  # pragma: no cover - guards the argument above
        raise RuntimeError("b1 = 1 does not solve the leading order")
    return eq, sol


def _compressions(A: Algebra):
    """The four contact compressions divided by ``D u_x``, as series (b_1 = 1)."""
    N = A.order
    D, r, b = A.D, A.r, A.b
    R = A.ring
    fact = sp.factorial
    e_plus = R.zero  # w - u
    for n in range(1, N + 1):
        e_plus += b(n) * D ** (n - 1) * r(n)
    # u - w(x - 2D) = u(x) - u(x - 2D) - sum_n b_n D^n u^{(n)}(x - 2D)
    e_minus = R.zero
    for m in range(1, N + 1):
        e_minus -= R(sp.Integer(-2) ** m / fact(m)) * D ** (m - 1) * r(m)
    for n in range(1, N + 1):
        for m in range(0, N + 1 - n):
            e_minus -= b(n) * R(sp.Integer(-2) ** m / fact(m)) * D ** (n + m - 1) * r(n + m)
    # u(x + 2D) - w
    f_plus = -e_plus
    for m in range(1, N + 1):
        f_plus += R(sp.Integer(2) ** m / fact(m)) * D ** (m - 1) * r(m)
    return [A.truncate(s) for s in (e_plus, e_minus, f_plus)]


def _power_k(A: Algebra, s):
    """``s**k`` for a series with constant term 1."""
    one = A.ring.one
    if A.coeff_D(s, 0) != one:
        raise RuntimeError("compression series must start at 1 once b1 = 1")
    return A.binomial_power(s - one, A.kk)


def _weight_monomials(expr: sp.Expr, rsyms) -> dict:
    poly = sp.Poly(sp.expand(expr), *rsyms)
    out = {}
    for exps, c in poly.terms():
        powers = {i + 2: e for i, e in enumerate(exps) if e}
        out[tuple(sorted(powers.items()))] = c
    return out


def _by_r_monomial(A: Algebra, p) -> dict:
    """Split a ring element (no D) into ``{((n, a_n), ...): coefficient expr}`` by its
    monomial in the r's; each coefficient is a small polynomial in b's, masses and k, so
    substituting the b's never has to expand one large expression."""
    nr = A.order  # generators r_2 .. r_{N+1} follow D
    rest = A.symbols[1 + nr :]
    groups: dict = {}
    for mon, c in p.items():
        key = tuple((i + 2, e) for i, e in enumerate(mon[1 : 1 + nr]) if e)
        term = sp.Rational(c.numerator, c.denominator) if hasattr(c, "numerator") else c
        term = sp.sympify(term)
        for sym, e in zip(rest, mon[1 + nr :]):
            if e:
                term *= sym**e
        groups.setdefault(key, []).append(term)
    return {key: sp.Add(*terms) for key, terms in groups.items()}


def solve_consistency(k, order: int = 4) -> ConsistencyResult:
    """Solve the consistency condition E = 0 order by order for b_1..b_N.

    Parameters
    ----------
    k : sympy.Expr
        Exact exponent or the symbol ``k`` (see :func:`lwa.symbolic.series.normalise_k`).
    order : int
        N, the number of coefficients; orders ``D**k`` .. ``D**(k+N-1)`` are used.

    Returns
    -------
    ConsistencyResult

    Examples
    --------
    >>> import sympy as sp
    >>> res = solve_consistency(sp.Symbol("k", positive=True), 3)
    >>> res.b[2], sp.factor(res.b[3])
    (m1/(m1 + m2), (2*m1 - m2)/(3*(m1 + m2)))
    """
    A = Algebra(order, k)
    e_plus, e_minus, f_plus = _compressions(A)
    Pp, Pm, Fp = _power_k(A, e_plus), _power_k(A, e_minus), _power_k(A, f_plus)
    rho1 = Pp - Pm  # R1 / (D^k u_x^k)
    rho2 = Fp - Pp  # R2 / (D^k u_x^k)
    m1, m2 = A.gens["m1"], A.gens["m2"]
    # S rho1 = sum_j b_j (D d/dx)^j rho1, with b_0 = 1
    S_rho1 = rho1
    term = rho1
    for j in range(1, order):
        term = A.D_dx(term)
        S_rho1 += A.b(j) * term
    E = A.truncate(m2 * S_rho1 - m1 * rho2)

    syms = {str(s): s for s in A.symbols}
    rsyms = [syms[f"r{n}"] for n in range(2, order + 2)]
    eq0, b1 = leading_order(A.k)
    bvals = {1: b1}
    subs = {}
    orders = [OrderResult(0, "b1", eq0, b1, {})]
    for n in range(1, order):
        mons = {
            key: sp.cancel(c.subs(subs)) for key, c in _by_r_monomial(A, A.coeff_D(E, n)).items()
        }
        target = ((n + 1, 1),)
        bsym = syms[f"b{n + 1}"]
        eq = mons.pop(target, sp.Integer(0))
        sol = sp.solve(eq, bsym)
        if len(sol) != 1:  # pragma: no cover - the coefficient of b_{n+1} is 2k(m1+m2)
            raise RuntimeError(f"could not solve order D^(k+{n}) for b{n + 1}: {eq}")
        sol = sp.factor(sol[0])
        bvals[n + 1] = sol
        subs[bsym] = sol
        left = {}
        for mon, c in mons.items():
            c = sp.factor(sp.cancel(c.subs(bsym, sol)))
            if c != 0:
                left[monomial(dict(mon), A.k)] = c
        orders.append(OrderResult(n, f"b{n + 1}", sp.factor(eq), sol, left))

    def coeffs(series):
        out = {}
        for n in range(0, order):
            expr = sp.Integer(0)
            for key, c in _by_r_monomial(A, A.coeff_D(series, n)).items():
                c = sp.factor(sp.cancel(c.subs(subs)))
                for i, e in key:
                    c *= rsyms[i - 2] ** e
                expr += c
            out[n] = sp.expand(expr)
        return out

    return ConsistencyResult(A.k, order, bvals, tuple(orders), coeffs(rho1), coeffs(rho2), A)
