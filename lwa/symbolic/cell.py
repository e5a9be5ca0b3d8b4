"""Long-wavelength theory of any periodic cell of N beads (generalising eq1-eq6).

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
* **D is the mean bead spacing**: the cell length is ``N D``. All lengths (beta in 1/D,
  widths, FWHMs) are in units of D, i.e. in beads. The lattice equations involve only
  displacements, so *unequal spacings enter the theory only through the cell length*:
  a cell with spacings ``D_1..D_N`` is described by ``D = (D_1 + ... + D_N) / N``; its
  individual spacings change neither the b's (which are fixed by the forces, not by the
  positions) nor G, H, I, beta. Widths "in beads" then mean "in mean spacings".
* **Acoustic ansatz** (eq3 with lambda = 1), one series per bead i = 2..N, every field
  evaluated at the cell coordinate x of bead 1::

      w_i = u + sum_{n>=1} b^(i)_n D^n d^n u / dx^n .

* **Effective stiffness**. At leading order every contact carries the same force (no
  bead is accelerated by a uniform strain), so contact i is compressed by
  ``c_i D u_x`` with ``c_i = N A_i^(-1/k) / sum_j A_j^(-1/k)`` (the *compression
  shares*, ``sum c_i = N``; ``c_i = 1`` for equal stiffness) and carries the force
  ``K (D u_x)^k`` with the effective stiffness ``K = (N / sum_j A_j^(-1/k))^k``: the
  stiffness of the uniform chain of the same static compliance (the compliance of a
  contact is ``A^(-1/k)``). Hence ``b^(i)_1 = c_1 + ... + c_(i-1)``.
* **Time**. The momentum sum over a cell gives, at leading order,
  ``M u_tt = N k K D^(k+1) u_x^(k-1) u_xx`` with ``M = m_1 + ... + m_N``; the rescaled time
  ``tau = t sqrt(N k K D^(k+1) / M)`` makes the leading coefficient 1 (for N = 2, K = 1 it
  is the paper's ``tau = t sqrt(2 k D^(k+1) / (m1 + m2))``), and
  ``V_s = dx/dtau`` (x in the unit of D).

The consistency solve
---------------------
With ``rho_i = R_i / (K D^k u_x^k)`` the force on bead i, ``w_i'' = S_i u''`` with
``S_i = sum_j b^(i)_j (D d/dx)^j`` (``b^(i)_0 = 1``), so the N equations of motion are one
PDE exactly when ``E_i = m_i S_i rho_1 - m_1 rho_i = 0`` for i = 2..N. At order ``D^n``
(relative to ``D^k``) the unknowns ``b^(2..N)_(n+1)`` enter only the monomial
``u_x^(k-1) d^(n+1) u`` of each E_i, through one constant (N-1)x(N-1) matrix (a weighted
graph Laplacian of the ring of contacts combined with the masses); solving it fixes the
b's, and every other monomial of that order is a *leftover*, returned and never dropped.

Closures (which equation the PDE is read from): ``"bead1"`` .. ``"beadN"`` (for N = 2
also the dimer names ``"m1"`` and ``"m2"``) and ``"sum"``, the momentum sum over the
cell. They agree where the consistency holds and differ by multiples of the leftovers.

What the theory does with the labelling of the cell
---------------------------------------------------
A cyclic relabelling (another bead first) describes the same chain but puts u on
another bead. Exact statements (tests/test_cells.py):

* ``tau`` and ``I`` (the linear dispersion, checked against the lattice's acoustic
  branch) do not depend on the labelling or the closure; G and H, hence beta and B, do.
* For N >= 3 the ansatz already leaves leftovers at ``D^(k+2)`` (the dimer's first are at
  ``D^(k+3)``) unless all beads are equal; the bead closures then carry a D^1 term
  ``u_x^(k-2) u_xx^2`` that eq4 lacks (for the trimer ``-(k-1)(m2 - m3)/(2M)``). It
  vanishes when bead 1 is a mirror centre of the chain and for the sum closure; it is
  reported in :attr:`CellDerivation.odd_terms` and dropped from the travelling wave.
* The bead-1 closure gives the same G, H, I for mirror-image labellings (u on a bead
  whose left and right neighbours are swapped); the sum closure does not (its cell is
  the N beads to the right of bead 1).
* The doubled cell ``(1, w, 1, w)`` gives exactly the dimer ``(1, w)`` (b's, G, H, I,
  tau, beta in units of the same D, amplitude law) for the corresponding closures.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import sympy as sp
from sympy.polys.matrices import DomainMatrix
from sympy.polys.rings import ring

from ..validate import parse_fraction
from . import serial
from .consistency import monomial
from .derive import check_order
from .series import normalise_k
from .travelling import TravellingWave, reduce_travelling_wave, wave_field

__all__ = [
    "CellConsistency",
    "CellDerivation",
    "ENGINE_VERSION",
    "cell_closures",
    "cell_symbols",
    "check_closure_cell",
    "compression_shares",
    "derive_cell",
    "effective_stiffness",
    "normalise_masses",
    "normalise_stiffness",
    "solve_cell_consistency",
]

#: Version of the cell engine; part of the key of the disk cache (bump on any change of
#: what the engine returns).
ENGINE_VERSION = "cell-1"

_D = sp.Symbol("D", positive=True)
_t = sp.Symbol("t", positive=True)


# -- inputs --------------------------------------------------------------------------------
def _exact(value, name: str):
    if isinstance(value, bool):
        raise ValueError(f"{name}={value!r}: must be a positive number or a SymPy expression")
    if isinstance(value, float):
        if not (value > 0 and value < float("inf")):
            raise ValueError(f"{name}={value!r}: must be finite and > 0")
        return sp.Rational(repr(value))
    try:
        if isinstance(value, str):  # user text: read by a grammar, never evaluated
            value = sp.Rational(*parse_fraction(value, name).as_integer_ratio())
        expr = sp.sympify(value)
    except (sp.SympifyError, TypeError, ValueError) as exc:
        raise ValueError(
            f"{name}={value!r}: must be a positive number or a SymPy expression"
        ) from exc
    if not isinstance(expr, sp.Expr):
        raise ValueError(f"{name}={value!r}: must be a positive number or a SymPy expression")
    if expr.is_number:
        if expr.is_Float:
            expr = sp.Rational(str(expr))
        if not (expr.is_real and expr.is_finite and expr > 0):
            raise ValueError(f"{name}={value!r}: must be finite and > 0")
    return expr


def normalise_masses(masses) -> tuple:
    """The bead masses of one cell as a tuple of exact SymPy numbers or expressions.

    Floats become the exact decimal they print as; strings are read by the grammar of
    lwa.validate (decimals, p/q); numbers must be finite and > 0. Only ratios matter to
    the theory (G, H, I, beta are homogeneous of degree 0 in the masses).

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
    return tuple(_exact(m, f"masses[{i}]") for i, m in enumerate(masses))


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
    vals = tuple(_exact(a, f"stiffness[{i}]") for i, a in enumerate(stiffness))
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


def cell_closures(n: int) -> tuple:
    """Closure names for a cell of n beads: ``bead1..beadN``, ``sum`` (and ``m1``, ``m2``
    for n = 2, the dimer names).

    Examples
    --------
    >>> cell_closures(2)
    ('bead1', 'bead2', 'sum', 'm1', 'm2')
    """
    names = tuple(f"bead{i}" for i in range(1, n + 1)) + ("sum",)
    return names + (("m1", "m2") if n == 2 else ())


def check_closure_cell(closure, n: int) -> str:
    """Canonical closure name (``m1 -> bead1``, ``m2 -> bead2`` for a dimer)."""
    allowed = cell_closures(n)
    if closure not in allowed:
        raise ValueError(
            f"closure={closure!r}: allowed closures for a cell of {n} bead(s) are "
            f"{', '.join(allowed)} (beadI: equation of motion of bead I; sum: momentum "
            "sum over the cell)"
        )
    return {"m1": "bead1", "m2": "bead2"}.get(closure, closure)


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
    a = [s ** (-1 / sp.sympify(k)) for s in st]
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
        return _exact(stiffness[0], "stiffness[0]")
    kk = sp.sympify(k)
    a = [s ** (-1 / kk) for s in vals]
    return sp.simplify((n / sp.Add(*a)) ** kk)


# -- algebra -------------------------------------------------------------------------------
class _Series:
    """Truncated series in D of polynomials in r_n = d^n u / u_x over a coefficient field."""

    def __init__(self, order: int, params: tuple):
        self.order = order
        names = ["D"] + [f"r{n}" for n in range(2, order + 2)]
        self.domain = sp.QQ.frac_field(*params) if params else sp.QQ
        self.R, *gens = ring(names, self.domain)
        self.D = gens[0]
        self.rg = {n: g for n, g in zip(range(2, order + 2), gens[1:])}

    def c(self, value):
        return self.R(self.domain.from_sympy(sp.sympify(value)))

    def r(self, n):
        return self.R.one if n == 1 else self.rg[n]

    def trunc(self, p, top):
        return self.R({m: c for m, c in p.items() if m[0] <= top})

    def coeff_D(self, p, j):
        return self.R({(0,) + m[1:]: c for m, c in p.items() if m[0] == j})

    def dx(self, f, weight):
        """x-derivative of ``u_x^weight f`` over ``u_x^weight``."""
        r2 = self.r(2)
        out = weight * r2 * f
        for n, rn in self.rg.items():
            df = f.diff(rn)
            if df:
                if n == self.order + 1:  # pragma: no cover - guarded by truncation
                    raise RuntimeError("derivative beyond the truncation order")
                out += (self.r(n + 1) - rn * r2) * df
        return out

    def D_dx(self, p, weight, top):
        return self.trunc(self.D * self.dx(self.trunc(p, top - 1), weight), top)

    def power(self, Y, kk, top):
        """``(1 + Y)**k`` for a series Y = O(D), truncated at D**top."""
        result = self.R.one
        term = self.R.one
        for m in range(1, top + 1):
            term = self.trunc(term * Y, top) * (kk - (m - 1)) * self.c(sp.Rational(1, m))
            if not term:
                break
            result += term
        return result


def _shift(A, ops, s, top):
    """Coefficients (domain elements) of ``L(x + s D)`` for ``L u = sum ops[n] D^n u^(n)``."""
    F = A.domain
    out = [F.zero] * (top + 2)
    for n, a in enumerate(ops):
        if not a:
            continue
        for m in range(0, top + 2 - n):
            out[n + m] += a * F.from_sympy(sp.Rational(s) ** m / sp.factorial(m))
    return out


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


def _params(masses, k, n_shares):
    syms = set()
    for m in masses:
        syms |= m.free_symbols
    if isinstance(k, sp.Symbol):
        syms.add(k)
    share_syms = tuple(sp.Symbol(f"c{i}", positive=True) for i in range(1, n_shares))
    syms |= set(share_syms)
    return tuple(sorted(syms, key=str)), share_syms


def _compression(A, right, left, top):
    """(w_right - w_left) / (D u_x) as a series truncated at D**top."""
    out = A.R.zero
    for n in range(1, top + 2):
        d = (right[n] if n < len(right) else A.domain.zero) - (
            left[n] if n < len(left) else A.domain.zero
        )
        if d:
            out += A.R(d) * A.D ** (n - 1) * A.r(n)
    return out


def _forces(A: _Series, ops, shares, kk, top):
    """rho_1..rho_N (force on each bead over ``K D^k u_x^k``), truncated at D**top.

    ``ops[i]`` are the ansatz coefficients of bead i+1 (domain elements); ``shares`` the
    compression shares c_i (domain elements)."""
    N = len(ops)
    w = list(ops) + [_shift(A, [A.domain.one], N, top)]  # w_{N+1} = u(x + N D)
    w_prev = _shift(A, ops[-1], -N, top)  # w_0 = w_N(x - N D)
    deltas = [_compression(A, w[i + 1], w[i], top) for i in range(N)]
    deltas.append(_compression(A, w[0], w_prev, top))
    phi = []
    for i, delta in enumerate(deltas):
        c = shares[i if i < N else N - 1]
        lead = A.coeff_D(delta, 0)
        if lead != A.R(c):  # pragma: no cover - fixed by b^(i)_1
            raise RuntimeError("leading compression differs from its share")
        phi.append(A.power((delta - lead) * A.R(A.domain.one / c), kk, top))
    return [A.trunc(phi[i] - (phi[N] if i == 0 else phi[i - 1]), top) for i in range(N)]


def _S(A: _Series, ops, p, kk, top):
    """``S p = sum_j ops[j] (D d/dx)^j p`` (ops[0] = 1)."""
    out = p
    term = p
    for j in range(1, top + 1):
        term = A.D_dx(term, kk, top)
        if not term:
            break
        if j < len(ops) and ops[j]:
            out += A.R(ops[j]) * term
    return A.trunc(out, top)


def _E(A, ops, rho, mass, kk, top):
    """E_i = m_i S_i rho_1 - m_1 rho_i for i = 2..N (``mass`` as domain elements)."""
    return [
        A.trunc(A.R(mass[i]) * _S(A, ops[i], rho[0], kk, top) - A.R(mass[0]) * rho[i], top)
        for i in range(1, len(mass))
    ]


def _target_coeff(A, p, n):
    """Coefficient of ``D^n r_(n+1)`` (the monomial ``u_x^(k-1) d^(n+1) u``)."""
    mon = [0] * (1 + A.order)
    mon[0] = n
    mon[n] = 1  # r_(n+1) is generator index n (r2 -> 1)
    return p.get(tuple(mon), A.domain.zero)


def _to_expr(A, c):
    return A.domain.to_sympy(c) if hasattr(A.domain, "to_sympy") else sp.sympify(c)


def _by_monomial(A, p, k):
    """``{monomial in u_x, u_xx, ...: coefficient}`` of a D-free ring element."""
    out = {}
    for mon, c in p.terms():
        powers = {n: e for n, e in zip(range(2, A.order + 2), mon[1:]) if e}
        out[monomial(powers, k)] = sp.factor(_to_expr(A, c))
    return out


def _poly_expr(A, p):
    """A D-free ring element as a SymPy polynomial in the symbols r2, r3, ..."""
    out = sp.Integer(0)
    for mon, c in p.terms():
        term = sp.factor(_to_expr(A, c))
        for n, e in zip(range(2, A.order + 2), mon[1:]):
            if e:
                term *= sp.Symbol(f"r{n}") ** e
        out += term
    return out


def _solve(masses, hetero, k, order):
    N = len(masses)
    params, share_syms = _params(masses, k, N if hetero else 0)
    A = _Series(order, params)
    F = A.domain
    kk = A.c(k)
    mass = [F.from_sympy(m) for m in masses]
    if hetero:
        share_exprs = tuple(share_syms) + (N - sp.Add(*share_syms),)
    else:
        share_exprs = (sp.Integer(1),) * N
    shares = [F.from_sympy(c) for c in share_exprs]
    # ansatz w_i = sum_n ops[n] D^n d^n u; b^(i)_1 = c_1 + ... + c_(i-1); unknowns 0
    ops = [[F.one] + [F.zero] * order]
    for i in range(2, N + 1):
        ops.append([F.one, sum(shares[: i - 1], F.zero)] + [F.zero] * (order - 1))
    leftovers = {}

    def record(E, n):
        per = {}
        for idx, e in enumerate(E):
            c = A.coeff_D(e, n)
            c = c - A.R(_target_coeff(A, e, n)) * A.r(n + 1) if n >= 1 else c
            if c:
                per[idx + 2] = _by_monomial(A, c, k)
        if per:
            leftovers[n] = per

    if N == 1 or order == 1:
        rho = _forces(A, ops, shares, kk, order - 1)
        if N > 1:
            record(_E(A, ops, rho, mass, kk, 0), 0)
        return A, ops, share_exprs, share_syms, leftovers, rho
    # The unknowns b^(j)_(n+1) enter rho_i at order D^n only as Lap[i][j] D^n r_(n+1)
    # (the same constants at every order: the linear term of each contact force).
    # Probe them at n = 1.
    base = [_target_coeff(A, r, 1) for r in _forces(A, ops, shares, kk, 1)]
    lap = [[None] * (N - 1) for _ in range(N)]
    for j in range(2, N + 1):
        probe = [list(o) for o in ops]
        probe[j - 1][2] = F.one
        got = [_target_coeff(A, r, 1) for r in _forces(A, probe, shares, kk, 1)]
        for i in range(N):
            lap[i][j - 2] = got[i] - base[i]
    # E_i = m_i S_i rho_1 - m_1 rho_i: S_i adds b's only at higher orders
    Mrows = [[mass[i] * lap[0][j] - mass[0] * lap[i][j] for j in range(N - 1)] for i in range(1, N)]
    try:
        Minv = DomainMatrix(Mrows, (N - 1, N - 1), F).inv()
    except Exception as exc:  # pragma: no cover - invertible for positive masses
        raise RuntimeError(f"the consistency matrix is singular: {Mrows}") from exc
    record(_E(A, ops, _forces(A, ops, shares, kk, 0), mass, kk, 0), 0)
    for n in range(1, order):
        rho = _forces(A, ops, shares, kk, n)
        E = _E(A, ops, rho, mass, kk, n)
        rhs = [_target_coeff(A, e, n) for e in E]
        x = Minv * DomainMatrix([[-v] for v in rhs], (N - 1, 1), F)
        sol = [x[idx, 0].element for idx in range(N - 1)]
        for idx in range(N - 1):
            ops[idx + 1][n + 1] = sol[idx]
        record(E, n)  # the non-target monomials do not involve b_(n+1)
    # rho at D^(order-1) still lacks the linear terms of b_order: add them
    top = order - 1
    rn = A.D**top * A.r(order)
    rho = [
        r + sum((A.R(lap[i][j] * sol[j]) * rn for j in range(N - 1)), A.R.zero)
        for i, r in enumerate(rho)
    ]
    return A, ops, share_exprs, share_syms, leftovers, rho


def _verify(masses, hetero, k, order):
    """Recompute E_i with every b substituted and return the coefficients of the target
    monomials (all zero when the solve is right; used by the tests)."""
    A, ops, share_exprs, share_syms, leftovers, rho = _consistency_cached(masses, hetero, k, order)
    F = A.domain
    shares = [F.from_sympy(c) for c in share_exprs]
    kk = A.c(k)
    rho2 = _forces(A, ops, shares, kk, order - 1)
    mass = [F.from_sympy(m) for m in masses]
    E = _E(A, ops, rho2, mass, kk, order - 1) if len(masses) > 1 else []
    targets = [_target_coeff(A, e, n) for e in E for n in range(1, order)]
    return targets, [r1 - r2 for r1, r2 in zip(rho, rho2)]


@lru_cache(maxsize=64)
def _consistency_cached(masses, hetero: bool, k, order):
    """The solve for given masses; unequal stiffnesses enter through the share symbols
    c_1..c_(N-1) (c_N = N - c_1 - ... - c_(N-1)), so one solve serves every stiffness."""
    return _solve(masses, hetero, k, order)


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
    A, rho, b, leftovers, rep = _b_and_leftovers(ms, st, kk, order)
    return CellConsistency(
        masses=ms,
        stiffness=st,
        k=kk,
        order=order,
        shares=compression_shares(st, kk, len(ms)),
        b=b,
        leftovers=leftovers,
        rho={
            i + 1: {n: _sub(_poly_expr(A, A.coeff_D(p, n)), rep) for n in range(order)}
            for i, p in enumerate(rho)
        },
    )


def _b_and_leftovers(ms, st, kk, order):
    A, ops, share_exprs, share_syms, leftovers, rho = _consistency_cached(
        ms, st is not None, kk, order
    )
    rep = _share_values(st, kk, len(ms), share_syms)
    b = {
        i: {n: _sub(sp.factor(_to_expr(A, ops[i - 1][n])), rep) for n in range(1, order + 1)}
        for i in range(2, len(ms) + 1)
    }
    left = {
        n: {i: {m: _sub(c, rep) for m, c in d.items()} for i, d in per.items()}
        for n, per in leftovers.items()
    }
    return A, rho, b, left, rep


def _share_values(st, k, n, share_syms):
    if st is None:
        return {}
    vals = compression_shares(st, k, n)
    return dict(zip(share_syms, vals[:-1]))


def _sub(expr, rep):
    return sp.factor(expr.subs(rep)) if rep else expr


# -- closures and the PDE ----------------------------------------------------------------
def _closure_Q(A, ops, rho, masses, kk, closure, top):
    """Coefficients Q_0..Q_top of ``u_tautau / u_x^k`` (ring elements without D)."""
    N = len(masses)
    M = sp.Add(*masses)
    # u_tt = K D^k u_x^k rho / m and u_tautau = u_tt M / (N k K D^(k+1)): scale M / (N k)
    scale = A.c(M / N) * A.R(A.domain.one / kk.LC)
    mass = [A.domain.from_sympy(m) for m in masses]
    if closure == "sum":
        lead = A.c(M)
        series = sum(rho, A.R.zero)
        coef = {
            j: A.R(sum((mass[i] * ops[i][j] for i in range(N)), A.domain.zero))
            for j in range(1, top + 1)
        }
    else:
        i = int(closure[4:]) - 1
        lead = A.c(masses[i])
        series = rho[i]
        coef = {j: A.R(mass[i] * ops[i][j]) for j in range(1, top + 1)}
    inv_lead = A.R(A.domain.one / lead.LC)
    Q = []
    for n in range(0, top + 1):
        acc = A.coeff_D(series, n + 1) * scale
        for j in range(1, n + 1):
            if not coef[j]:
                continue
            dq = Q[n - j]
            for _ in range(j):
                dq = A.dx(dq, kk)
            acc -= coef[j] * dq
        Q.append(acc * inv_lead)
    return Q


@lru_cache(maxsize=128)
def _pde(masses, hetero: bool, k, order, closure):
    """q, terms and (G, H, I), written in the share symbols when ``hetero``."""
    A, ops, share_exprs, share_syms, leftovers, rho = _consistency_cached(masses, hetero, k, order)
    top = order - 2
    kk = A.c(k)
    Q = _closure_Q(A, ops, rho, masses, kk, closure, top)
    if Q and Q[0] != A.r(2):  # pragma: no cover - the time scale is the momentum sum's
        raise RuntimeError(f"leading order of the PDE is not u_x^(k-1) u_xx: {Q[0]}")
    q = {n: _poly_expr(A, p) for n, p in enumerate(Q)}
    terms = {n: _by_monomial(A, p, k) for n, p in enumerate(Q)}
    GHI = None
    if top >= 2:
        mons = {mon: c for mon, c in Q[2].terms()}

        def pick(powers):
            key = [0] * (1 + A.order)
            for n, e in powers.items():
                key[n - 1] = e
            return sp.factor(_D**2 * _to_expr(A, mons.get(tuple(key), A.domain.zero)))

        GHI = (pick({2: 3}), pick({2: 1, 3: 1}), pick({4: 1}))
    return q, terms, GHI, share_syms


@dataclass(frozen=True)
class CellDerivation:
    """The long-wavelength theory of one periodic cell, closure and order.

    Every expression is exact (SymPy) in the masses (and stiffnesses) as given, ``k``
    when symbolic, and the mean bead spacing ``D``. Conventions: see
    :mod:`lwa.symbolic.cell` (lengths in units of D, the mean bead spacing; time
    ``tau = t sqrt(N k K D^(k+1) / M)``; ``V_s = dx/dtau``).

    Attributes
    ----------
    masses, stiffness, k, order, closure
        Normalised inputs (``stiffness`` None for equal contacts; closure canonical,
        ``bead1`` for the dimer's ``m1``).
    shares : tuple
        Compression shares c_1..c_N (``b^(i)_1 = c_1 + ... + c_(i-1)``).
    K : sympy.Expr
        Effective stiffness ``(N / sum A_j^(-1/k))^k`` (1 for equal contacts given as
        None; the common value for N equal stiffnesses).
    b : dict
        ``{i: {n: b^(i)_n}}`` for beads i = 2..N.
    leftovers : dict
        ``{n: {i: {monomial: coefficient}}}`` (see :class:`CellConsistency`).
    q : dict
        ``{n: polynomial in r2, r3, ...}``: coefficient of ``D^n`` in
        ``u_tautau / u_x^k`` (``q[0] = r2``).
    terms : dict
        The same, ``{n: {monomial: coefficient}}`` in u_x, u_xx, ...
    G, H, I : sympy.Expr or None
        Coefficients of eq4 (including ``D**2``); None for order < 4.
    odd_terms : dict
        ``terms[1]``: the D^1 correction, absent from eq4; empty for every cell tested
        (it vanishes by the symmetry of the acoustic dispersion).
    tau : sympy.Expr
        The rescaled time in t.
    beta, B_over_Vs : sympy.Expr or None
        Wavenumber of the arch (1/D) and ``B / V_s^(2/(k-1))`` (eq6), the fields of
        :func:`lwa.symbolic.travelling.reduce_travelling_wave` for these G, H, I.
    condition_beta, condition_B : sympy.Expr or None
        Must both be positive for the arch to exist (``G + H + I`` and
        ``2(G+H+I) - (k-1)(H + (4-k) I)``).
    ghi_shares, share_values
        G, H, I in the share symbols ``c1..c(N-1)`` and their values (unequal
        stiffness only), from which the fields above are computed.
    """

    masses: tuple
    stiffness: tuple | None
    k: sp.Expr
    order: int
    closure: str
    shares: tuple
    K: sp.Expr
    b: dict
    leftovers: dict
    q: dict = field(repr=False)
    terms: dict = field(repr=False)
    G: sp.Expr | None = None
    H: sp.Expr | None = None
    I: sp.Expr | None = None
    odd_terms: dict = field(default_factory=dict)
    tau: sp.Expr | None = None
    beta: sp.Expr | None = None
    B_over_Vs: sp.Expr | None = None
    condition_beta: sp.Expr | None = None
    condition_B: sp.Expr | None = None
    ghi_shares: tuple | None = field(default=None, repr=False, compare=False)
    share_values: tuple = field(default=(), repr=False, compare=False)

    @property
    def N(self) -> int:
        """Number of beads in the cell."""
        return len(self.masses)

    def to_dict(self) -> dict:
        """JSON-ready record (every expression as a string ``sympy.sympify`` reads back).

        Keys: ``conventions``, ``masses``, ``stiffness`` (null for equal contacts), ``k``,
        ``order``, ``closure``, ``shares``, ``K``, ``tau``, ``b`` (``{"i": {"n": ...}}``),
        ``leftovers`` (``{"n": {"i": {monomial: coefficient}}}``), ``odd_terms``, ``G``,
        ``H``, ``I``, ``beta``, ``B_over_Vs``, ``condition_beta``, ``condition_B``.

        Examples
        --------
        >>> derive_cell([1, 1, 1], k="3/2", cache=False).to_dict()["beta"]
        'sqrt(10)/(5*D)'
        """

        def s(e):
            return None if e is None else str(e)

        return {
            "conventions": (
                "Lattice m_i w_i'' = A_i (w_{i+1}-w_i)^k - A_{i-1} (w_i-w_{i-1})^k, u = w_1; "
                "D = mean bead spacing (cell length N*D), lengths in units of D; "
                "tau = t*sqrt(N*k*K*D**(k+1)/M), M = sum of masses, "
                "K = (N/sum_j A_j**(-1/k))**k; V_s = dx/dtau; "
                "u_tautau = u_x^(k-1) u_xx + G u_x^(k-3) u_xx^3 + H u_x^(k-2) u_xx u_xxx "
                "+ I u_x^(k-1) u_4x (G, H, I include D**2); v = u_x = B cos(beta xi)**(2/(k-1))"
            ),
            "masses": [s(m) for m in self.masses],
            "stiffness": None if self.stiffness is None else [s(a) for a in self.stiffness],
            "k": s(self.k),
            "order": self.order,
            "closure": self.closure,
            "shares": [s(c) for c in self.shares],
            "K": s(self.K),
            "tau": s(self.tau),
            "b": {str(i): {str(n): s(v) for n, v in bi.items()} for i, bi in self.b.items()},
            "leftovers": {
                str(n): {str(i): {s(m): s(c) for m, c in mons.items()} for i, mons in per.items()}
                for n, per in self.leftovers.items()
            },
            "odd_terms": {s(m): s(c) for m, c in self.odd_terms.items()},
            **{
                name: s(getattr(self, name))
                for name in ("G", "H", "I", "beta", "B_over_Vs", "condition_beta", "condition_B")
            },
        }

    @cached_property
    def wave(self) -> TravellingWave | None:
        """The full travelling-wave reduction (beq8-eq6) for G, H, I (computed on first
        use: p1, p2, a, mu, eta, sigma, s and the p-forms)."""
        if self.ghi_shares is None:
            return None
        wave = reduce_travelling_wave(*self.ghi_shares, self.k, tidy=False)
        rep = dict(self.share_values)
        if not rep:
            return wave
        return TravellingWave(
            **{
                name: (getattr(wave, name).subs(rep) if name != "k" else wave.k)
                for name in TravellingWave.__dataclass_fields__
            }
        )


def _derive_cell_uncached(masses, stiffness, k, order, closure) -> CellDerivation:
    _, _, b, leftovers, rep = _b_and_leftovers(masses, stiffness, k, order)
    N = len(masses)
    q, terms, GHI, share_syms = _pde(masses, stiffness is not None, k, order, closure)
    K = effective_stiffness(stiffness, k, N)
    M = sp.Add(*masses)
    tau = _t * sp.sqrt(N * k * K * _D ** (k + 1) / M)
    out = dict(
        masses=masses,
        stiffness=stiffness,
        k=k,
        order=order,
        closure=closure,
        shares=compression_shares(stiffness, k, N),
        K=K,
        b=b,
        leftovers=leftovers,
        q={n: _sub(e, rep) for n, e in q.items()},
        terms={n: {m: _sub(c, rep) for m, c in t.items()} for n, t in terms.items()},
        odd_terms={m: _sub(c, rep) for m, c in terms.get(1, {}).items()},
        tau=tau,
        share_values=tuple(rep.items()),
    )
    if GHI is not None:
        # the reduction is exact (rational) in the share symbols; values substituted after
        fields = {
            name: _sub_plain(wave_field(name, *GHI, k), rep)
            for name in ("beta", "B_over_Vs", "condition_beta", "condition_B")
        }
        G, H, I = (_sub(e, rep) for e in GHI)
        out.update(G=G, H=H, I=I, ghi_shares=GHI, **fields)
    return CellDerivation(**out)


serial.register(CellDerivation)  # its disk-cache entries are in the tree codec


def _sub_plain(expr, rep):
    return expr.subs(rep) if rep else expr


@lru_cache(maxsize=128)
def _derive_cell_memo(masses, stiffness, k, order, closure, use_disk):
    if use_disk:
        from . import cell_cache

        key = cell_cache.key(masses, stiffness, k, order, closure, ENGINE_VERSION)
        hit = cell_cache.load_json(key)
        if hit is not None:
            try:
                return serial.decode_shared(hit)["cell"]
            except Exception:  # written by another version of the codec: derive again
                pass
        res = _derive_cell_uncached(masses, stiffness, k, order, closure)
        # the tree codec rebuilds the very same trees: a document printed from a cached
        # derivation is byte-identical to a fresh one (a pickle is not: its rebuilt
        # expressions may take another printed form)
        cell_cache.store_json(key, serial.encode_shared({"cell": res}))
        return res
    return _derive_cell_uncached(masses, stiffness, k, order, closure)


def derive_cell(
    masses, stiffness=None, k="k", order: int = 4, closure: str = "bead1", cache=None
) -> CellDerivation:
    """Derive the long-wavelength theory of a periodic cell of N beads.

    Parameters
    ----------
    masses : sequence
        m_1..m_N: numbers (floats read as the decimal they print) or SymPy expressions.
    stiffness : sequence or None, default None
        A_1..A_N (A_i between bead i and bead i+1, A_N to bead 1 of the next cell); None
        for equal contacts. Only ratios enter G, H, I and beta; ``K`` scales the time.
    k : str, number or sympy.Symbol, default "k"
        Contact exponent (> 1), or ``"k"`` for a symbolic exponent.
    order : int, default 4
        Number of coefficients b^(i)_n per bead; G, H, I need ``order >= 4``.
    closure : str, default "bead1"
        ``"bead1"``..``"beadN"`` (the equation of that bead; ``"m1"``/``"m2"`` for a
        dimer) or ``"sum"`` (momentum sum over the cell).
    cache : bool or None
        Use the disk cache (:mod:`lwa.symbolic.cell_cache`); None reads the environment
        (off when ``LWA_NO_CACHE`` is set). Results are memoised in memory either way.

    Returns
    -------
    CellDerivation

    Examples
    --------
    >>> d = derive_cell([1, 1, 1], k="3/2", cache=False)   # monomer: Nesterenko
    >>> d.G, d.H, d.I
    (-D**2/96, D**2/12, D**2/12)
    >>> d.beta
    sqrt(10)/(5*D)
    >>> d.tau
    sqrt(6)*D**(5/4)*t/2
    """
    ms = normalise_masses(masses)
    st = normalise_stiffness(stiffness, len(ms))
    kk = normalise_k(k)
    order = check_order(order)
    closure = check_closure_cell(closure, len(ms))
    if cache is None:
        cache = not os.environ.get("LWA_NO_CACHE")
    return _derive_cell_memo(ms, st, kk, order, closure, bool(cache))
