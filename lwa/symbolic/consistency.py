"""The lattice of a periodic cell, its consistency ansatz and the order-by-order solve.

The lattice
-----------
A cell holds beads 1..N of masses ``m_1..m_N``; contact ``i`` joins bead ``i`` to bead
``i + 1`` of the same cell with stiffness ``A_i`` (contact ``N`` joins bead N to bead 1 of
the next cell). With ``w_i`` the displacement of bead i (``w_1 = u``) and the contact law
``F = A delta**k``::

    m_i w_i'' = A_i (w_{i+1} - w_i)**k - A_{i-1} (w_i - w_{i-1})**k,

where ``w_{N+1}`` is bead 1 of the next cell and ``w_0`` bead N of the previous one. For
N = 2 and unit stiffness this is the paper's eq1-eq2 (``w_1 = u``, ``w_2 = w``).

Conventions (stated once, used everywhere)
------------------------------------------
* **D is the mean bead spacing**: the cell length is ``N D``; all lengths (beta in 1/D,
  widths) are in units of D, i.e. in beads. The lattice equations involve only
  displacements, so unequal spacings enter the theory only through the cell length.
* **Acoustic ansatz** (eq3 with lambda = 1), one series per bead i = 2..N, every field
  evaluated at the cell coordinate x of bead 1::

      w_i = u + sum_{n>=1} b^(i)_n D^n d^n u / dx^n .

  For the dimer ``b_n = b^(2)_n`` are the paper's b_1..b_4 (beq1-beq4).
* **Effective stiffness**. At leading order every contact carries the same force, so
  contact i is compressed by ``c_i D u_x`` with ``c_i = N A_i^(-1/k) / sum_j A_j^(-1/k)``
  (the *compression shares*, ``sum c_i = N``; ``c_i = 1`` for equal stiffness) and
  carries the force ``K (D u_x)^k`` with ``K = (N / sum_j A_j^(-1/k))^k``. Hence
  ``b^(i)_1 = c_1 + ... + c_(i-1)`` (the paper's ``b_1 = 1``, beq1).
* **Time**. The momentum sum over a cell gives, at leading order,
  ``M u_tt = N k K D^(k+1) u_x^(k-1) u_xx`` with ``M = m_1 + ... + m_N``; the rescaled time
  ``tau = t sqrt(N k K D^(k+1) / M)`` makes the leading coefficient 1 (the paper's
  ``tau = t sqrt(2 k D^(k+1) / (m1 + m2))`` of eq4), and ``V_s = dx/dtau``.

The solve
---------
With ``rho_i = R_i / (K D^k u_x^k)`` the force on bead i, ``w_i'' = S_i u''`` with
``S_i = sum_j b^(i)_j (D d/dx)^j`` (``b^(i)_0 = 1``), so the N equations of motion are one
PDE exactly when ``E_i = m_i S_i rho_1 - m_1 rho_i = 0`` for i = 2..N (for the dimer
``E = m2 S R1 - m1 R2``). At order ``D^n`` (relative to ``D^k``) the unknowns
``b^(2..N)_(n+1)`` enter only the monomial ``u_x^(k-1) d^(n+1) u`` of each E_i, through one
constant (N-1)x(N-1) matrix (for the dimer the number ``2 k (m1 + m2)``); solving it fixes
the b's, and every other monomial of that order is a *leftover*, returned and never
dropped. The dimer's first leftovers are at ``D^(k+3)``; a cell of N >= 3 unequal beads
has leftovers at ``D^(k+2)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import NamedTuple

import sympy as sp
from sympy.core.mul import _keep_coeff
from sympy.polys.matrices import DomainMatrix

from .series import Algebra, exact, normalise_k

__all__ = [
    "CellConsistency",
    "ConsistencyResult",
    "OrderResult",
    "cell_symbols",
    "check_order",
    "compression_shares",
    "effective_stiffness",
    "expanded_terms",
    "factored",
    "leading_order",
    "monomial",
    "normalise_masses",
    "normalise_stiffness",
    "solve_cell_consistency",
    "solve_consistency",
]

_m1, _m2 = sp.symbols("m1 m2", positive=True)


# -- inputs ----------------------------------------------------------------------------
def check_order(order) -> int:
    """The number of consistency coefficients per bead: an integer >= 1."""
    if isinstance(order, bool) or not isinstance(order, int) or order < 1:
        raise ValueError(
            f"order={order!r}: the number of consistency coefficients must be an "
            "integer >= 1 (4 is the paper's; G, H, I need order >= 4)"
        )
    return order


def _positive(value, name: str) -> sp.Expr:
    expr = exact(value, name)
    if expr.is_number and not (expr.is_real and expr.is_finite and expr > 0):
        raise ValueError(f"{name}={value!r}: must be finite and > 0")
    return expr


def normalise_masses(masses) -> tuple:
    """The bead masses of one cell as a tuple of exact SymPy numbers or expressions.

    Floats become the exact decimal they print as, ``"p/q"`` text a Rational
    (:func:`lwa.symbolic.series.exact`); numbers must be finite and > 0. Only ratios
    matter to the theory (G, H, I, beta are homogeneous of degree 0 in the masses).

    Examples
    --------
    >>> normalise_masses([1, 0.5, "1/3"])
    (1, 1/2, 1/3)
    """
    if isinstance(masses, (str, bytes)) or not hasattr(masses, "__len__"):
        raise ValueError(
            f"masses={masses!r}: give a sequence of N >= 1 bead masses (numbers or SymPy "
            "expressions), one per bead of the cell"
        )
    if len(masses) < 1:
        raise ValueError("masses=[]: a cell needs at least one bead")
    return tuple(_positive(m, f"masses[{i}]") for i, m in enumerate(masses))


def normalise_stiffness(stiffness, n: int):
    """Contact stiffnesses A_1..A_N as exact SymPy values, or None for equal contacts.

    ``None`` (or N equal values) means every contact has the same stiffness; the theory
    then does not depend on its value except through the time scale (``K = A``).

    Examples
    --------
    >>> normalise_stiffness(None, 3) is None
    True
    >>> normalise_stiffness([2, 2, 2], 3) is None
    True
    >>> normalise_stiffness([1, 0.6, 0.6], 3)
    (1, 3/5, 3/5)
    """
    if stiffness is None:
        return None
    if isinstance(stiffness, (str, bytes)) or not hasattr(stiffness, "__len__"):
        raise ValueError(
            f"stiffness={stiffness!r}: give one contact stiffness per bead (A_i between "
            "bead i and bead i+1, the last one to the next cell), or None for equal contacts"
        )
    if len(stiffness) != n:
        raise ValueError(
            f"stiffness={list(stiffness)!r}: the cell has {n} bead(s) and so {n} contact(s); "
            f"give {n} stiffness value(s)"
        )
    vals = tuple(_positive(a, f"stiffness[{i}]") for i, a in enumerate(stiffness))
    if all(sp.simplify(v - vals[0]) == 0 for v in vals[1:]):
        return None
    return vals


def cell_symbols(n: int):
    """Symbolic masses ``m1..mN`` and stiffnesses ``A1..AN`` (positive symbols).

    Examples
    --------
    >>> cell_symbols(3)
    ((m1, m2, m3), (A1, A2, A3))
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"n={n!r}: the number of beads in a cell must be an integer >= 1")
    ms = tuple(sp.Symbol(f"m{i}", positive=True) for i in range(1, n + 1))
    As = tuple(sp.Symbol(f"A{i}", positive=True) for i in range(1, n + 1))
    return ms, As


def compression_shares(stiffness, k, n: int) -> tuple:
    """Leading-order contact compressions ``c_i`` in units of ``D u_x`` (sum = N).

    ``c_i = N A_i^(-1/k) / sum_j A_j^(-1/k)``: equal force on every contact.

    Examples
    --------
    >>> compression_shares(None, sp.Rational(3, 2), 2)
    (1, 1)
    >>> compression_shares([1, 8], 3, 2)
    (4/3, 2/3)
    """
    st = normalise_stiffness(stiffness, n)
    if st is None:
        return (sp.Integer(1),) * n
    a = [s ** (-1 / normalise_k(k)) for s in st]
    total = sp.Add(*a)
    return tuple(sp.simplify(n * ai / total) for ai in a)


def effective_stiffness(stiffness, k, n: int):
    """``K = (N / sum_j A_j^(-1/k))^k``: the uniform stiffness of equal static compliance.

    ``None`` gives 1, the unit stiffness of the nondimensional lattice eq1-eq2; N equal
    values give that value.

    Examples
    --------
    >>> effective_stiffness([1, 8], 3, 2)   # (2 / (1 + 1/2))**3
    64/27
    >>> effective_stiffness([5, 5], "3/2", 2)
    5
    """
    if stiffness is None:
        return sp.Integer(1)
    vals = normalise_stiffness(stiffness, n)
    if vals is None:  # all equal
        return _positive(stiffness[0], "stiffness[0]")
    kk = normalise_k(k)
    a = [s ** (-1 / kk) for s in vals]
    return sp.simplify((n / sp.Add(*a)) ** kk)


# -- writing field elements as SymPy expressions ----------------------------------------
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


def factored(v) -> sp.Expr:
    """``sympy.factor`` of an element of a rational function field ``QQ(x, y, ...)``,
    computed on its numerator and denominator: the same expression tree as
    ``sympy.factor(v.as_expr())`` when the field's generators are in SymPy's default order
    (as in :class:`lwa.symbolic.series.Algebra`). Elements of ``QQ`` become Rationals."""
    if not hasattr(v, "numer"):  # QQ
        return sp.Rational(int(v.numerator), int(v.denominator))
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


def by_monomial(A: Algebra, p, k) -> dict:
    """``{monomial in u_x, u_xx, ...: coefficient}`` of a D-free ring element."""
    out = {}
    for mon, c in p.terms():
        powers = {n: e for n, e in zip(range(2, A.order + 2), mon[1:]) if e}
        out[monomial(powers, k)] = factored(c)
    return out


def poly_expr(A: Algebra, p) -> sp.Expr:
    """A D-free ring element as a SymPy polynomial in the symbols r2, r3, ..."""
    out = sp.Integer(0)
    for mon, c in p.terms():
        term = factored(c)
        for n, e in zip(range(2, A.order + 2), mon[1:]):
            if e:
                term *= sp.Symbol(f"r{n}") ** e
        out += term
    return out


# -- the lattice as series ----------------------------------------------------------------
def _shift(A: Algebra, ops, s, top):
    """Coefficients (field elements) of ``L(x + s D)`` for ``L u = sum ops[n] D^n u^(n)``."""
    F = A.domain
    out = [F.zero] * (top + 2)
    for n, a in enumerate(ops):
        if not a:
            continue
        for m in range(0, top + 2 - n):
            out[n + m] += a * F.from_sympy(sp.Rational(s) ** m / sp.factorial(m))
    return out


def _compression(A: Algebra, right, left, top):
    """(w_right - w_left) / (D u_x) as a series truncated at D**top."""
    out = A.ring.zero
    zero = A.domain.zero
    for n in range(1, top + 2):
        d = (right[n] if n < len(right) else zero) - (left[n] if n < len(left) else zero)
        if d:
            out += A.ring(d) * A.D ** (n - 1) * A.r(n)
    return out


def _forces(A: Algebra, ops, shares, top):
    """rho_1..rho_N (force on each bead over ``K D^k u_x^k``), truncated at D**top.

    ``ops[i]`` are the ansatz coefficients of bead i+1 (field elements); ``shares`` the
    compression shares c_i (field elements)."""
    N = len(ops)
    w = list(ops) + [_shift(A, [A.domain.one], N, top)]  # w_{N+1} = u(x + N D)
    w_prev = _shift(A, ops[-1], -N, top)  # w_0 = w_N(x - N D)
    deltas = [_compression(A, w[i + 1], w[i], top) for i in range(N)]
    deltas.append(_compression(A, w[0], w_prev, top))
    phi = []
    for i, delta in enumerate(deltas):
        c = shares[i if i < N else N - 1]
        lead = A.coeff_D(delta, 0)
        if lead != A.ring(c):  # pragma: no cover - fixed by b^(i)_1
            raise RuntimeError("leading compression differs from its share")
        X = (delta - lead) * A.ring(A.domain.one / c)
        phi.append(A.binomial_power(X, A.kk, top))
    return [A.truncate(phi[i] - (phi[N] if i == 0 else phi[i - 1]), top) for i in range(N)]


def apply_S(A: Algebra, ops, p, top):
    """``S p = sum_j ops[j] (D d/dx)^j p`` (ops[0] = 1), truncated at D**top."""
    out = p
    term = p
    for j in range(1, top + 1):
        term = A.D_dx(term, top)
        if not term:
            break
        if j < len(ops) and ops[j]:
            out += A.ring(ops[j]) * term
    return A.truncate(out, top)


def _E(A: Algebra, ops, rho, mass, top):
    """E_i = m_i S_i rho_1 - m_1 rho_i for i = 2..N (``mass`` as field elements)."""
    return [
        A.truncate(
            A.ring(mass[i]) * apply_S(A, ops[i], rho[0], top) - A.ring(mass[0]) * rho[i], top
        )
        for i in range(1, len(mass))
    ]


def _target_coeff(A: Algebra, p, n):
    """Coefficient of ``D^n r_(n+1)`` (the monomial ``u_x^(k-1) d^(n+1) u``)."""
    mon = [0] * (1 + A.order)
    mon[0] = n
    mon[n] = 1  # r_(n+1) is generator index n (r2 -> 1)
    return p.get(tuple(mon), A.domain.zero)


class Solve(NamedTuple):
    """The order-by-order solve of one cell in the arithmetic of its :class:`Algebra`.

    ``ops[i][n]`` is ``b^(i+1)_n`` (``ops[i][0] = 1``); ``rho[i]`` the force series of
    bead i+1 with every b substituted; ``leftovers[n][i]`` the non-target part of
    ``E_i`` at ``D^n``; ``targets[n]`` the target coefficients of the E_i at ``D^n`` with
    ``b_(n+1) = 0`` and ``matrix`` the coefficients of the ``b^(j)_(n+1)`` in them (all
    field elements or ring elements without D)."""

    algebra: Algebra
    masses: tuple
    ops: list
    share_exprs: tuple
    share_syms: tuple
    leftovers: dict
    rho: list
    targets: dict
    matrix: list


def _params(masses, k, n_shares):
    syms = set()
    for m in masses:
        syms |= m.free_symbols
    share_syms = tuple(sp.Symbol(f"c{i}", positive=True) for i in range(1, n_shares))
    return tuple(syms | set(share_syms)), share_syms


def _probe_matrix(A: Algebra, ops, shares, mass):
    """The constant matrix through which the unknowns b^(j)_(n+1) enter the targets.

    They enter rho_i at order D^n only as ``lap[i][j] D^n r_(n+1)`` (the linear term of
    each contact force), the same constants at every order: probed once at n = 1."""
    N = len(mass)
    F = A.domain
    base = [_target_coeff(A, r, 1) for r in _forces(A, ops, shares, 1)]
    lap = [[None] * (N - 1) for _ in range(N)]
    for j in range(2, N + 1):
        probe = [list(o) for o in ops]
        probe[j - 1][2] = F.one
        got = [_target_coeff(A, r, 1) for r in _forces(A, probe, shares, 1)]
        for i in range(N):
            lap[i][j - 2] = got[i] - base[i]
    # E_i = m_i S_i rho_1 - m_1 rho_i: S_i adds b's only at higher orders
    rows = [[mass[i] * lap[0][j] - mass[0] * lap[i][j] for j in range(N - 1)] for i in range(1, N)]
    return lap, rows


def _solve(masses, hetero, k, order) -> Solve:
    N = len(masses)
    params, share_syms = _params(masses, k, N if hetero else 0)
    A = Algebra(order, k, params)
    F = A.domain
    mass = [A.element(m) for m in masses]
    if hetero:
        share_exprs = tuple(share_syms) + (N - sp.Add(*share_syms),)
    else:
        share_exprs = (sp.Integer(1),) * N
    shares = [A.element(c) for c in share_exprs]
    # ansatz w_i = sum_n ops[n] D^n d^n u; b^(i)_1 = c_1 + ... + c_(i-1); unknowns 0
    ops = [[F.one] + [F.zero] * order]
    for i in range(2, N + 1):
        ops.append([F.one, sum(shares[: i - 1], F.zero)] + [F.zero] * (order - 1))
    leftovers: dict = {}
    targets: dict = {}

    def record(E, n):
        per = {}
        for idx, e in enumerate(E):
            c = A.coeff_D(e, n)
            if n >= 1:
                c = c - A.ring(_target_coeff(A, e, n)) * A.r(n + 1)
            if c:
                per[idx + 2] = c
        if per:
            leftovers[n] = per

    if N == 1 or order == 1:
        rho = _forces(A, ops, shares, order - 1)
        if N > 1:
            record(_E(A, ops, rho, mass, 0), 0)
        return Solve(A, masses, ops, share_exprs, share_syms, leftovers, rho, targets, [])
    lap, rows = _probe_matrix(A, ops, shares, mass)
    try:
        Minv = DomainMatrix(rows, (N - 1, N - 1), F).inv()
    except Exception as exc:  # pragma: no cover - invertible for positive masses
        raise RuntimeError(f"the consistency matrix is singular: {rows}") from exc
    record(_E(A, ops, _forces(A, ops, shares, 0), mass, 0), 0)
    for n in range(1, order):
        rho = _forces(A, ops, shares, n)
        E = _E(A, ops, rho, mass, n)
        rhs = [_target_coeff(A, e, n) for e in E]
        targets[n] = rhs
        x = Minv * DomainMatrix([[-v] for v in rhs], (N - 1, 1), F)
        sol = [x[idx, 0].element for idx in range(N - 1)]
        for idx in range(N - 1):
            ops[idx + 1][n + 1] = sol[idx]
        record(E, n)  # the non-target monomials do not involve b_(n+1)
    # rho at D^(order-1) still lacks the linear terms of b_order: add them
    rn = A.D ** (order - 1) * A.r(order)
    rho = [
        r + sum((A.ring(lap[i][j] * sol[j]) * rn for j in range(N - 1)), A.ring.zero)
        for i, r in enumerate(rho)
    ]
    return Solve(A, masses, ops, share_exprs, share_syms, leftovers, rho, targets, rows)


@lru_cache(maxsize=64)
def solved(masses, hetero: bool, k, order) -> Solve:
    """The solve for given masses (memoised); unequal stiffnesses enter through the share
    symbols c_1..c_(N-1) (c_N = N - c_1 - ... - c_(N-1)), so one solve serves every
    stiffness of a cell."""
    return _solve(masses, hetero, k, order)


def verify(masses, hetero, k, order):
    """Recompute E_i with every b substituted: the coefficients of the target monomials
    (all zero when the solve is right) and the differences of the forces (tests)."""
    s = solved(masses, hetero, k, order)
    A = s.algebra
    shares = [A.element(c) for c in s.share_exprs]
    rho2 = _forces(A, s.ops, shares, order - 1)
    mass = [A.element(m) for m in masses]
    E = _E(A, s.ops, rho2, mass, order - 1) if len(masses) > 1 else []
    targets = [_target_coeff(A, e, n) for e in E for n in range(1, order)]
    return targets, [r1 - r2 for r1, r2 in zip(s.rho, rho2)]


# -- the cell's consistency as SymPy expressions -----------------------------------------
@dataclass(frozen=True)
class CellConsistency:
    """The consistency coefficients of one cell and the expanded forces.

    Attributes
    ----------
    masses, stiffness, k, order
        The normalised inputs (``stiffness`` None for equal contacts).
    shares : tuple
        Compression shares c_1..c_N (sum N), as SymPy expressions.
    b : dict
        ``{i: {n: b^(i)_n}}`` for beads i = 2..N, n = 1..order (``b^(1) = 0``: ``w_1 = u``).
    leftovers : dict
        ``{n: {i: {monomial: coefficient}}}``: what ``E_i = m_i S_i rho_1 - m_1 rho_i``
        leaves at order ``D^(k+n)`` after the b's are fixed (forces in units of
        ``K D^k``). Orders and equations without leftovers are omitted.
    rho : dict
        ``{i: {n: expr}}``: coefficient of ``D^n`` in ``rho_i`` (force on bead i over
        ``K D^k u_x^k``), a polynomial in the symbols ``r2, r3, ...``.
    """

    masses: tuple
    stiffness: tuple | None
    k: sp.Expr
    order: int
    shares: tuple
    b: dict
    leftovers: dict
    rho: dict = field(repr=False)


def share_values(st, k, n, share_syms) -> dict:
    """``{c_i: value}`` of the share symbols for the stiffnesses ``st`` ({} if equal)."""
    if st is None:
        return {}
    vals = compression_shares(st, k, n)
    return dict(zip(share_syms, vals[:-1]))


def substituted(expr, rep):
    """``expr`` with the share values ``rep`` substituted and factored (``expr`` if none)."""
    return sp.factor(expr.subs(rep)) if rep else expr


def cell_b_and_leftovers(ms, st, kk, order):
    """``(solve, b, leftovers, rep)``: the b's and leftovers of a cell as expressions."""
    s = solved(ms, st is not None, kk, order)
    A = s.algebra
    rep = share_values(st, kk, len(ms), s.share_syms)
    b = {
        i: {n: substituted(factored(s.ops[i - 1][n]), rep) for n in range(1, order + 1)}
        for i in range(2, len(ms) + 1)
    }
    left = {
        n: {
            i: {m: substituted(c, rep) for m, c in by_monomial(A, p, kk).items()}
            for i, p in per.items()
        }
        for n, per in s.leftovers.items()
    }
    return s, b, left, rep


def solve_cell_consistency(masses, stiffness=None, k="k", order: int = 4) -> CellConsistency:
    """Solve the consistency conditions of a cell order by order (b's and leftovers).

    Parameters
    ----------
    masses : sequence
        m_1..m_N (numbers or SymPy expressions).
    stiffness : sequence or None
        A_1..A_N (A_i between bead i and i+1; A_N to bead 1 of the next cell), None for
        equal contacts.
    k : str, number or Symbol
        Contact exponent (see :func:`lwa.symbolic.series.normalise_k`).
    order : int
        Number of coefficients b^(i)_1..b^(i)_order per bead.

    Returns
    -------
    CellConsistency
        With ``b`` and ``leftovers`` written in the masses (and the stiffnesses through
        the compression shares c_i).

    Examples
    --------
    >>> m1, m2, m3 = sp.symbols("m1 m2 m3", positive=True)
    >>> res = solve_cell_consistency((m1, m2, m3), k="k", order=2)
    >>> res.b[2][2], res.b[3][2]
    ((3*m1 - m2 + m3)/(2*(m1 + m2 + m3)), (3*m1 + 2*m2 + m3)/(m1 + m2 + m3))
    """
    ms = normalise_masses(masses)
    st = normalise_stiffness(stiffness, len(ms))
    kk = normalise_k(k)
    order = check_order(order)
    s, b, leftovers, rep = cell_b_and_leftovers(ms, st, kk, order)
    A = s.algebra
    return CellConsistency(
        masses=ms,
        stiffness=st,
        k=kk,
        order=order,
        shares=compression_shares(st, kk, len(ms)),
        b=b,
        leftovers=leftovers,
        rho={
            i + 1: {n: substituted(poly_expr(A, A.coeff_D(p, n)), rep) for n in range(order)}
            for i, p in enumerate(s.rho)
        },
    )


# -- the dimer in the paper's notation ----------------------------------------------------
@dataclass(frozen=True)
class OrderResult:
    """What the consistency condition of the dimer says at one order ``D**(k + n)``.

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
    """The two-bead cell's consistency in the paper's notation: b_1..b_N (``b_n =
    b^(2)_n``), the conditions order by order, and the expanded forces.

    Attributes
    ----------
    k, order
        The inputs.
    b : dict
        ``{n: b_n}``, n = 1..N (beq1-beq4 and beyond).
    orders : tuple
        :class:`OrderResult` for n = 0..N-1.
    rho1, rho2 : dict
        ``{n: expr in r2, r3, ...}``: coefficient of ``D^(k+n) u_x^k`` in R1 (R2), the
        force on the m1 (m2) bead, with the b's substituted.
    """

    k: sp.Expr
    order: int
    b: dict
    orders: tuple
    rho1: dict
    rho2: dict

    @property
    def leftovers(self) -> dict:
        """``{n: {monomial: coefficient}}`` for every order with a nonzero leftover."""
        return {o.n: o.leftovers for o in self.orders if o.leftovers}


def leading_order(k) -> tuple[sp.Expr, sp.Expr]:
    """Order ``D**k`` of the dimer: the equation for b_1 and its solution.

    At leading order both contacts of a bead are compressed by ``D u_x`` times
    ``b1`` or ``2 - b1``, and eq1 reads ``b1**k - (2 - b1)**k = 0`` (eq2 gives its
    negative). For k > 0 the left side is strictly increasing in b1 on (0, 2), where
    both compressions are positive, so its only root there is ``b1 = 1`` (paper beq1;
    the compression share ``c_1`` of the cell).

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


def solve_consistency(k, order: int = 4) -> ConsistencyResult:
    """The consistency solve of the 1:1 dimer (the two-bead cell with masses m1, m2).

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
    k = normalise_k(k)
    s = solved((_m1, _m2), False, k, check_order(order))
    A = s.algebra
    eq0, b1 = leading_order(k)
    bvals = {1: b1} | {n: factored(s.ops[1][n]) for n in range(2, order + 1)}
    orders = [OrderResult(0, "b1", eq0, b1, {})]
    for n in range(1, order):
        alpha, beta = s.targets[n][0], s.matrix[0][0]
        bsym = sp.Symbol(f"b{n + 1}")
        equation = sp.factor(alpha.as_expr() + beta.as_expr() * bsym)
        left = by_monomial(A, s.leftovers[n][2], k) if n in s.leftovers else {}
        orders.append(OrderResult(n, f"b{n + 1}", equation, bvals[n + 1], left))

    def coeffs(series):
        out = {}
        for n in range(order):
            parts = []
            for mon, c in A.coeff_D(series, n).terms():
                rmon = sp.Mul(*(sp.Symbol(f"r{i + 2}") ** e for i, e in enumerate(mon[1:]) if e))
                parts += expanded_terms(c, rmon)
            out[n] = sp.Add(*parts)
        return out

    return ConsistencyResult(k, order, bvals, tuple(orders), *map(coeffs, s.rho))
