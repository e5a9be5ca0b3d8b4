"""Closures: the reduced PDE for u read from one bead's equation or from the cell's sum.

With the consistency coefficients substituted, each equation of motion gives u_tt as a
series. In the rescaled time ``tau = t sqrt(N k K D^(k+1) / M)`` (eq4 for the dimer)

    u_tautau = u_x^k [ r2 + D q1 + D^2 q2 + ... ]

and the paper's PDE (eq4) reads ``q2 = G' r2^3 + H' r2 r3 + I' r4`` with
``G = D^2 G'`` etc. A closure is the equation the PDE is read from:

* ``m1``: bead 1's equation ``m_1 u_tt = R_1`` (the paper's choice for the dimer);
* ``m2``: bead 2's, ``m_2 S_2 u_tt = R_2`` with ``S_i = sum_j b^(i)_j D^j d^j/dx^j``;
* for cells of N >= 3 beads, ``bead1`` .. ``beadN`` (``m1`` and ``m2`` name bead 1 and
  bead 2 there too);
* ``sum``: ``(sum_i m_i S_i) u_tt = sum_i R_i``, the total force on a cell, which conserves
  momentum.

Closure names
-------------
The paper's names ``m1``, ``m2`` and ``sum`` are the names of a cell of one or two beads
(:data:`CLOSURES`); a cell of three or more beads names its beads' equations ``bead1`` ..
``beadN``, and accepts ``m1`` and ``m2`` for its first two. :func:`check_closure` is the
one place that maps a name to its bead.

They agree wherever the consistency condition holds and differ by multiples of its
leftovers (for the dimer first nonzero at ``D^(k+3)``, so in G and H but never in I or in
q1). For N >= 3 a bead closure may carry a D^1 term (``q1``) that eq4 lacks.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import sympy as sp

from .closures import CLOSURES
from .consistency import ConsistencyResult, by_monomial, factored, poly_expr, solved

__all__ = ["CLOSURES", "PDEResult", "cell_closures", "check_closure", "reduce_pde"]

_D = sp.Symbol("D", positive=True)
_m1, _m2 = sp.symbols("m1 m2", positive=True)


def cell_closures(n: int) -> tuple:
    """The canonical closure names of a cell of n beads.

    Examples
    --------
    >>> cell_closures(2), cell_closures(3)
    (('m1', 'm2', 'sum'), ('bead1', 'bead2', 'bead3', 'sum'))
    """
    if n <= 2:
        return CLOSURES[:n] + ("sum",)
    return tuple(f"bead{i}" for i in range(1, n + 1)) + ("sum",)


def check_closure(closure, n: int = 2) -> str:
    """The canonical name of ``closure`` for a cell of n beads (``m1 -> bead1``,
    ``m2 -> bead2`` for n >= 3).

    Raises
    ------
    ValueError
        When the cell has no such closure.

    Examples
    --------
    >>> check_closure("m1", 3), check_closure("m2")
    ('bead1', 'm2')
    """
    allowed = cell_closures(n)
    aliases = {"m1": "bead1", "m2": "bead2"} if n >= 3 else {}
    name = aliases.get(closure, closure) if isinstance(closure, str) else closure
    if name not in allowed:
        names = ", ".join(allowed + tuple(aliases))
        raise ValueError(
            f"closure={closure!r}: allowed closures for a cell of {n} bead(s) are {names} "
            "(m1: the equation of the first bead, the paper's; m2: of the second; beadI: "
            "of bead I; sum: the momentum-conserving sum over the cell)"
        )
    return name


def closure_bead(name: str):
    """The bead index (0-based) of a canonical closure name, None for ``sum``."""
    if name == "sum":
        return None
    return int(name[4:] if name.startswith("bead") else name[1:]) - 1


@dataclass(frozen=True)
class PDEResult:
    """The reduced PDE of one closure of the dimer.

    Attributes
    ----------
    closure : str
        ``"m1"``, ``"m2"`` or ``"sum"``.
    q : dict
        ``{n: expr}``: coefficient of ``D**n`` in ``u_tautau / u_x**k`` as a polynomial in
        the normalised derivatives r_n (``q[0] = r2``).
    terms : dict
        ``{n: {monomial: coefficient}}`` the same, written in u_x, u_xx, ... (coefficients
        multiply ``D**n``).
    G, H, I : sympy.Expr
        Coefficients of the paper's eq4 (they include the factor ``D**2``).
    """

    closure: str
    q: dict
    terms: dict = field(default_factory=dict)
    G: sp.Expr = None
    H: sp.Expr = None
    I: sp.Expr = None


def _closure_Q(s, bead, top):
    """Coefficients Q_0..Q_top of ``u_tautau / u_x^k`` (ring elements without D) for the
    equation of bead ``bead`` (0-based) or, for None, the sum over the cell."""
    A = s.algebra
    M = sp.Add(*s.masses)
    # u_tt = K D^k u_x^k rho / m and u_tautau = u_tt M / (N k K D^(k+1)): scale M / (N k)
    scale = A.c(M / len(s.masses)) * A.ring(A.domain.one / A.kk.LC)
    return closure_series(A, s.masses, s.ops, s.rho, bead, top, scale)


def closure_series(A, masses, ops, rho, bead, top, scale):
    """Coefficients Q_0..Q_top of one closure for the bead forces ``rho`` (series in D of
    the ring of ``A``): ``lead Q_n = scale [D^(n+1)] series - sum_j coef_j dx^j Q_(n-j)``
    with ``lead``, ``series`` and ``coef_j`` of bead ``bead`` (0-based) or, for None, of the
    sum over the cell (``m_i S_i u_tt = R_i``, the S_i moved to the right). ``A.dx`` is the
    x-derivative of the weight the forces carry (u_x^k for the elastic forces; see
    :mod:`lwa.symbolic.damping` for the dissipative ones); ``ops`` are field elements of
    ``A``'s domain."""
    F = A.domain
    N = len(masses)
    M = sp.Add(*masses)
    mass = [A.element(m) for m in masses]
    if bead is None:
        lead = A.c(M)
        series = sum(rho, A.ring.zero)
        coef = {
            j: A.ring(sum((mass[i] * ops[i][j] for i in range(N)), F.zero))
            for j in range(1, top + 1)
        }
    else:
        lead = A.c(masses[bead])
        series = rho[bead]
        coef = {j: A.ring(mass[bead] * ops[bead][j]) for j in range(1, top + 1)}
    inv_lead = A.ring(F.one / lead.LC)
    Q = []
    for n in range(0, top + 1):
        acc = A.coeff_D(series, n + 1) * scale
        for j in range(1, n + 1):
            if not coef[j]:
                continue
            dq = Q[n - j]
            for _ in range(j):
                dq = A.dx(dq)
            acc -= coef[j] * dq
        Q.append(acc * inv_lead)
    return Q


@lru_cache(maxsize=128)
def pde_series(masses, hetero: bool, k, order, closure):
    """``(q, terms, (G, H, I) or None, share symbols)`` of one closure (canonical name),
    written in the share symbols when ``hetero``."""
    s = solved(masses, hetero, k, order)
    A = s.algebra
    top = order - 2
    Q = _closure_Q(s, closure_bead(closure), top)
    if Q and Q[0] != A.r(2):  # pragma: no cover - the time scale is the momentum sum's
        raise RuntimeError(f"leading order of the PDE is not u_x^(k-1) u_xx: {Q[0]}")
    q = {n: poly_expr(A, p) for n, p in enumerate(Q)}
    terms = {n: by_monomial(A, p, k) for n, p in enumerate(Q)}
    GHI = None
    if top >= 2:
        mons = dict(Q[2].terms())

        def pick(powers):
            key = [0] * (1 + A.order)
            for n, e in powers.items():
                key[n - 1] = e
            return sp.factor(_D**2 * factored(mons.get(tuple(key), A.domain.zero)))

        GHI = (pick({2: 3}), pick({2: 1, 3: 1}), pick({4: 1}))
    return q, terms, GHI, s.share_syms


def reduce_pde(cons: ConsistencyResult, closure: str = "m1") -> PDEResult:
    """The PDE of the dimer in the paper's rescaled time for a given closure.

    Parameters
    ----------
    cons : ConsistencyResult
        From :func:`lwa.symbolic.consistency.solve_consistency`.
    closure : {"m1", "m2", "sum"}
        Which equation of motion (or combination) the PDE is read from.

    Returns
    -------
    PDEResult
    """
    closure = check_closure(closure, 2)
    q, terms, GHI, _ = pde_series((_m1, _m2), False, cons.k, cons.order, closure)
    res = dict(closure=closure, q=dict(q), terms=dict(terms))
    if GHI is not None:
        res.update(G=GHI[0], H=GHI[1], I=GHI[2])
    return PDEResult(**res)
