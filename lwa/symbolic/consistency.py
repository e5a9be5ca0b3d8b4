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

import math
from dataclasses import dataclass, field

import sympy as sp
from sympy.core.mul import _keep_coeff
from sympy.polys.polyutils import _sort_gens
from sympy.polys.rings import ring

from .series import Algebra

__all__ = [
    "ConsistencyResult",
    "OrderResult",
    "RingData",
    "factored",
    "leading_order",
    "monomial",
    "solve_consistency",
    "solve_consistency_reference",
]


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
    #: the same series in polynomial arithmetic (``RingData``); None when the result
    #: was obtained otherwise (reference route, disk cache)
    ring_data: RingData | None = field(repr=False, compare=False, default=None)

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


def _lattice_series(A: Algebra):
    """``E = m2 S rho1 - m1 rho2``, rho1 and rho2 as truncated series (ring elements)."""
    order = A.order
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
    return A.truncate(m2 * S_rho1 - m1 * rho2), rho1, rho2


@dataclass(frozen=True)
class RingData:
    """A derivation's series in polynomial arithmetic over the field of the masses.

    Attributes
    ----------
    field : sympy.polys.domains.FractionField
        ``QQ(m1, m2)``, or ``QQ(m1, m2, k)`` for a symbolic exponent.
    ring : sympy.polys.rings.PolyRing
        Polynomials in the normalised derivatives r_2..r_{N+1} over ``field``.
    b : dict
        ``{n: b_n}`` as elements of ``field``.
    rho1, rho2 : dict
        ``{n: coefficient of D^(k+n) u_x^k in R1 (R2)}`` as elements of ``ring``.
    k, m1, m2
        The exponent and the masses as elements of ``field``.
    """

    field: object
    ring: object
    b: dict
    rho1: dict
    rho2: dict
    k: object
    m1: object
    m2: object


class _Evaluator:
    """Values in ``QQ(m1, m2[, k])`` of the coefficients of a series of ``Algebra``
    once the consistency coefficients b_j are known (the ring route of the solve).

    The field's generators are in SymPy's default order (k, m1, m2), so that the factors
    of :meth:`factored` are normalised exactly as ``sympy.factor`` normalises them."""

    def __init__(self, A: Algebra):
        N = A.order
        self.N = N
        rest = list(A.symbols[2 * N :])  # m1, m2 (and k) follow D, r_2..r_{N+1}, b_2..b_N
        gens = _sort_gens(rest)
        self.perm = [rest.index(g) for g in gens]
        self.field = sp.QQ.frac_field(*gens)
        F = self.field.field
        self.F, self.P = F, F.ring
        self.gens = dict(zip((str(s) for s in gens), F.gens))
        self.b = {}  # {n: value in F}, n >= 2 (b_1 = 1 is not a generator)
        self._pow: dict = {}
        self._den: dict = {}
        self._fid: dict = {}
        self._factors: list = []
        self._fpow: dict = {}

    def _den_factors(self, j: int):
        """Irreducible factors of the denominator of b_j as ``{factor id: exponent}`` and
        its constant (registered once, so that common denominators need no gcd)."""
        c, fl = self.b[j].denom.factor_list()
        out = {}
        for f, e in fl:
            key = tuple(sorted(f.items()))
            if key not in self._fid:
                self._fid[key] = len(self._factors)
                self._factors.append(f)
            out[self._fid[key]] = e
        return c, out

    def bpow(self, j: int, e: int):
        """``(numerator over the constant of the denominator, {factor id: exponent})`` of
        ``b_j**e``: ``b_j**e = numerator / prod factor**exponent``."""
        key = (j, e)
        if key not in self._pow:
            if j not in self._den:
                self._den[j] = self._den_factors(j)
            c, fac = self._den[j]
            num = self.b[j].numer ** e * self.P.domain.quo(self.P.domain.one, c**e)
            self._pow[key] = (num, {i: a * e for i, a in fac.items()})
        return self._pow[key]

    def _factor_pow(self, i: int, e: int):
        key = (i, e)
        if key not in self._fpow:
            self._fpow[key] = self._factors[i] ** e
        return self._fpow[key]

    def split(self, p) -> dict:
        """``{r-exponents: {b-exponents: {mass/k exponents: rational}}}`` of a ring element
        without D, in the order of first appearance of each r-monomial."""
        N, perm = self.N, self.perm
        out: dict = {}
        for mon, c in p.items():
            masses = mon[2 * N :]
            inner = out.setdefault(mon[1 : 1 + N], {}).setdefault(mon[1 + N : 2 * N], {})
            inner[tuple(masses[i] for i in perm)] = c
        return out

    def value(self, groups: dict, unknown: int | None = None):
        """``(alpha, beta)`` with ``groups = alpha + beta * b_unknown`` after substituting
        every known b (``beta`` is zero when ``unknown`` is None).

        The terms are brought to their least common denominator, a product of the
        registered irreducible factors of the b's denominators, summed as polynomials and
        cancelled once (instead of a gcd after every addition of fractions)."""
        F, P = self.F, self.P
        acc: list[list] = [[], []]
        for bexp, masses in groups.items():
            num, den, lin = P(masses), {}, 0
            for i, e in enumerate(bexp):
                if not e:
                    continue
                j = i + 2
                if j == unknown and e == 1:
                    lin = 1
                elif j in self.b:
                    nb, db = self.bpow(j, e)
                    num = num * nb
                    for f, a in db.items():
                        den[f] = den.get(f, 0) + a
                else:  # pragma: no cover - E at D^(k+n) is linear in b_(n+1), free of the rest
                    raise RuntimeError(f"b{j}**{e} is not known at this order")
            acc[lin].append((num, den))
        out = []
        for terms in acc:
            lcd: dict = {}
            for _, den in terms:
                for f, a in den.items():
                    lcd[f] = max(lcd.get(f, 0), a)
            total = P.zero
            for num, den in terms:
                for f, a in lcd.items():
                    if a > den.get(f, 0):
                        num = num * self._factor_pow(f, a - den.get(f, 0))
                total += num
            denom = P.one
            for f, a in lcd.items():
                denom = denom * self._factor_pow(f, a)
            out.append(F.new(total, denom) if total else F.zero)
        return out[0], out[1]

    def factored(self, v) -> sp.Expr:
        return factored(v)


def factored(v) -> sp.Expr:
    """``sympy.factor`` of an element of ``QQ(m1, m2[, k])``, computed on its numerator and
    denominator: the same expression tree as ``sympy.factor(v.as_expr())`` when the
    field's generators are in SymPy's default order (as in ``RingData``)."""
    if not v:
        return sp.Integer(0)
    cn, fn = v.numer.factor_list()
    cd, fd = v.denom.factor_list()
    dom = v.field.domain
    coeff = dom.to_sympy(dom.quo(cn, cd))
    factors = [f.as_expr() ** e for f, e in fn] + [f.as_expr() ** -e for f, e in fd]
    return _keep_coeff(coeff, sp.Mul(*factors))


def _primitive(f):
    """``(c, g)`` with ``f = c g``, g with coprime integer coefficients and a positive
    leading coefficient: the product of the factors of ``f.factor_list()``, c its
    coefficient (f over QQ, not zero)."""
    dom = f.ring.domain
    _, fz = f.clear_denoms()
    content = 0
    for c in fz.itercoeffs():
        content = math.gcd(content, int(dom.numer(c)))
    g = fz.quo_ground(dom(content))
    if dom.is_negative(g.LC):
        g = -g
    return dom.quo(f.LC, g.LC), g


def expanded_terms(v, extra: sp.Expr = sp.S.One) -> list:
    """The terms of ``sympy.expand(factored(v) * extra)`` (v in ``QQ(m1, m2[, k])``,
    ``extra`` a monomial in other symbols), built without factoring the numerator or
    expanding expressions: ``expand`` multiplies out the numerator's factors and puts
    every term over the expanded denominator (its factors times the denominator of the
    rational coefficient)."""
    if not v:
        return []
    cn, num = _primitive(v.numer)
    cd, den = _primitive(v.denom)
    dom = v.field.domain
    coeff = dom.quo(cn, cd)
    p, q = dom.numer(coeff), dom.denom(coeff)
    over = sp.Pow((den * q).as_expr(), -1) if (den * q) != 1 else sp.S.One
    gens = v.field.symbols
    out = []
    for mon, c in num.terms():
        factors = [dom.to_sympy(c * p), extra, over]
        factors += [g**e for g, e in zip(gens, mon) if e]
        out.append(sp.Mul(*factors))
    return out


def _r_key(rexp) -> tuple:
    return tuple((i + 2, e) for i, e in enumerate(rexp) if e)


def solve_consistency(k, order: int = 4) -> ConsistencyResult:
    """Solve the consistency condition E = 0 order by order for b_1..b_N.

    The series are polynomials with rational coefficients (``Algebra``); at each
    order the known b's are substituted in exact rational-function arithmetic over
    ``QQ(m1, m2[, k])`` and only the final coefficients are converted to SymPy
    expressions (factored). ``solve_consistency_reference`` is the same solve by
    expression rewriting; both return the same expressions.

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
    E, rho1, rho2 = _lattice_series(A)
    ev = _Evaluator(A)
    syms = {str(s): s for s in A.symbols}
    rsyms = [syms[f"r{n}"] for n in range(2, order + 2)]
    eq0, b1 = leading_order(A.k)
    bvals = {1: b1}
    orders = [OrderResult(0, "b1", eq0, b1, {})]
    target_of = {n: tuple(1 if i == n - 1 else 0 for i in range(order)) for n in range(1, order)}
    for n in range(1, order):
        groups = ev.split(A.coeff_D(E, n))
        unknown = n + 1
        bsym = syms[f"b{unknown}"]
        values = {rexp: ev.value(g, unknown) for rexp, g in groups.items()}
        alpha, beta = values.pop(target_of[n], (ev.F.zero, ev.F.zero))
        if not beta:  # pragma: no cover - the coefficient of b_{n+1} is 2k(m1+m2)
            raise RuntimeError(f"could not solve order D^(k+{n}) for b{unknown}")
        sol_f = -alpha / beta
        ev.b[unknown] = sol_f
        sol = ev.factored(sol_f)
        bvals[unknown] = sol
        left = {}
        for rexp, (a, c) in values.items():
            v = a + c * sol_f
            if v:
                left[monomial(dict(_r_key(rexp)), A.k)] = ev.factored(v)
        equation = sp.factor(alpha.as_expr() + beta.as_expr() * bsym)
        orders.append(OrderResult(n, f"b{unknown}", equation, sol, left))

    Rr = ring([str(s) for s in rsyms], ev.field)[0]

    def coeffs(series):
        exprs, elems = {}, {}
        for n in range(0, order):
            parts = []
            terms = {}
            for rexp, g in ev.split(A.coeff_D(series, n)).items():
                v = ev.value(g)[0]
                if not v:
                    continue
                terms[rexp] = v
                rmon = sp.Mul(*(rsyms[i - 2] ** e for i, e in _r_key(rexp)))
                parts += expanded_terms(v, rmon)
            exprs[n] = sp.Add(*parts)
            elems[n] = Rr(terms)
        return exprs, elems

    (rho1_e, rho1_r), (rho2_e, rho2_r) = coeffs(rho1), coeffs(rho2)
    g = ev.gens
    data = RingData(
        field=ev.field,
        ring=Rr,
        b={1: ev.F.one} | dict(ev.b),
        rho1=rho1_r,
        rho2=rho2_r,
        k=g["k"] if "k" in g else ev.F(A.k),
        m1=g["m1"],
        m2=g["m2"],
    )
    return ConsistencyResult(A.k, order, bvals, tuple(orders), rho1_e, rho2_e, A, data)


def solve_consistency_reference(k, order: int = 4) -> ConsistencyResult:
    """:func:`solve_consistency` by expression rewriting (the reference route).

    Each coefficient is turned into a SymPy expression, the known b's are substituted
    with ``subs`` and the result is cancelled and factored. Slower than the default
    route by a factor that grows with the order; kept so that the two implementations
    can be compared (``tests/test_symbolic.py``) and timed
    (``benchmarks/bench_symbolic.py``). Same parameters and result, minus the ring data
    that lets :func:`lwa.symbolic.pde.reduce_pde` stay in polynomial arithmetic.
    """
    A = Algebra(order, k)
    E, rho1, rho2 = _lattice_series(A)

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
