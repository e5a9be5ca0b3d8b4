"""Closures: the reduced PDE for u taken from eq1, eq2 or their momentum-conserving sum.

With the consistency coefficients substituted, each equation of motion gives u_tt as a
series. In the paper's rescaled time ``tau = t sqrt(2 k D^(k+1) / (m1 + m2))`` (eq4)

    u_tautau = u_x^k [ r2 + D q1 + D^2 q2 + ... ]

and the paper's PDE (eq4) reads ``q2 = G' r2^3 + H' r2 r3 + I' r4`` with
``G = D^2 G'`` etc. The three closures are

* ``m1``: ``m1 u_tt = R1`` (the equation of the m1 bead; the paper's choice, see tests),
* ``m2``: ``m2 S u_tt = R2`` with ``S = sum_j b_j D^j d^j/dx^j`` (``w_tt = S u_tt``),
* ``sum``: ``(m1 + m2 S) u_tt = R1 + R2``, the total force on a cell, which conserves
  momentum.

They agree wherever the consistency condition holds; they differ by multiples of its
leftovers (first nonzero at ``D^(k+3)``, so in G and H but never in I or in q1).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from .consistency import ConsistencyResult, _weight_monomials, factored, monomial

__all__ = ["CLOSURES", "PDEResult", "reduce_pde", "reduce_pde_reference"]

CLOSURES = ("m1", "m2", "sum")


def _dx(expr: sp.Expr, k, rsyms) -> sp.Expr:
    """x-derivative of ``u_x^k * expr`` divided by ``u_x^k`` (expr polynomial in r's)."""
    r2 = rsyms[0]
    out = k * r2 * expr
    for i, rn in enumerate(rsyms[:-1]):
        out += (rsyms[i + 1] - rn * r2) * sp.diff(expr, rn)
    if sp.diff(expr, rsyms[-1]) != 0:  # pragma: no cover
        raise RuntimeError("derivative beyond the truncation order")
    return sp.expand(out)


@dataclass(frozen=True)
class PDEResult:
    """The reduced PDE of one closure.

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


def reduce_pde(cons: ConsistencyResult, closure: str = "m1") -> PDEResult:
    """The PDE in the paper's rescaled time for a given closure.

    Runs in polynomial arithmetic over ``QQ(m1, m2[, k])`` on the ring data of ``cons``
    (``lwa.symbolic.consistency.RingData``); only the final coefficients become SymPy
    expressions. Without ring data (a result of the reference route) it falls back to
    ``reduce_pde_reference``, which gives the same expressions.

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
    if closure not in CLOSURES:
        raise ValueError(f"closure={closure!r}: allowed closures are {', '.join(CLOSURES)}")
    rd = cons.ring_data
    if rd is None:
        return reduce_pde_reference(cons, closure)
    k, N = cons.k, cons.order
    D = sp.Symbol("D", positive=True)
    R = rd.ring
    gens = R.gens  # r_2 .. r_{N+1}
    rsyms = list(R.symbols)
    top = N - 2
    m1, m2, kk = rd.m1, rd.m2, rd.k
    scale = (m1 + m2) / (2 * kk)

    def dx(f):  # x-derivative of u_x^k f divided by u_x^k
        r2 = gens[0]
        out = f * r2 * kk
        for i, rn in enumerate(gens[:-1]):
            df = f.diff(rn)
            if df:
                out += (gens[i + 1] - rn * r2) * df
        if f.diff(gens[-1]):  # pragma: no cover
            raise RuntimeError("derivative beyond the truncation order")
        return out

    if closure == "m1":
        Q = {n: rd.rho1[n + 1] * (scale / m1) for n in range(0, top + 1)}
    else:
        if closure == "m2":
            Y = {n: rd.rho2[n + 1] * (scale / m2) for n in range(0, top + 1)}
            inv_lead, coeff = rd.field.field.one, rd.field.field.one
        else:
            Y = {n: (rd.rho1[n + 1] + rd.rho2[n + 1]) * scale for n in range(0, top + 1)}
            inv_lead, coeff = 1 / (m1 + m2), m2
        Q = {}
        for n in range(0, top + 1):
            acc = Y[n]
            for j in range(1, n + 1):
                dq = Q[n - j]
                for _ in range(j):
                    dq = dx(dq)
                acc -= dq * (coeff * rd.b[j])
            Q[n] = acc * inv_lead
    q, terms, coeffs2 = {}, {}, {}
    for n, Qn in Q.items():
        clean = {}
        poly_expr = sp.Integer(0)
        for exps, c in Qn.terms():  # lex order, as sympy.Poly(..., r2, r3, ...).terms()
            mon = tuple((i + 2, e) for i, e in enumerate(exps) if e)
            cf = factored(c)
            clean[monomial(dict(mon), k)] = cf
            term = cf
            for i, a in mon:
                term *= rsyms[i - 2] ** a
            poly_expr += term
            if n == 2:
                coeffs2[mon] = c
        q[n] = poly_expr
        terms[n] = clean
    res = dict(closure=closure, q=q, terms=terms)
    if top >= 2:
        zero = rd.field.field.zero
        res["G"] = sp.factor(D**2 * factored(coeffs2.get(((2, 3),), zero)))
        res["H"] = sp.factor(D**2 * factored(coeffs2.get(((2, 1), (3, 1)), zero)))
        res["I"] = sp.factor(D**2 * factored(coeffs2.get(((4, 1),), zero)))
    return PDEResult(**res)


def reduce_pde_reference(cons: ConsistencyResult, closure: str = "m1") -> PDEResult:
    """:func:`reduce_pde` by expression rewriting (``expand`` / ``cancel`` on the
    expressions ``cons.rho1``, ``cons.rho2``): the reference route, kept so that the two
    implementations can be compared and timed. Same parameters and result."""
    if closure not in CLOSURES:
        raise ValueError(f"closure={closure!r}: allowed closures are {', '.join(CLOSURES)}")
    k, N = cons.k, cons.order
    m1, m2, D = sp.symbols("m1 m2 D", positive=True)
    rsyms = [sp.Symbol(f"r{n}") for n in range(2, N + 2)]
    top = N - 2  # highest D-order of q known from orders up to D^(k+N-1)
    scale = (m1 + m2) / (2 * k)  # u_tt = D^(k+1) u_x^k * (2k/(m1+m2)) * Q
    b = cons.b

    def shifted(series):  # rho / D, as {n: expr}
        return {n: series[n + 1] for n in range(0, top + 1)}

    if closure == "m1":
        Y = shifted(cons.rho1)
        Q = {n: sp.expand(Y[n] * scale / m1) for n in Y}
    else:
        if closure == "m2":
            Y = {n: c * scale / m2 for n, c in shifted(cons.rho2).items()}
            lead, coeff = sp.Integer(1), sp.Integer(1)  # S Q = Y
        else:
            Y = {n: (cons.rho1[n + 1] + cons.rho2[n + 1]) * scale for n in range(0, top + 1)}
            lead, coeff = m1 + m2, m2  # (m1 + m2 S) Q = Y
        Q = {}
        for n in range(0, top + 1):
            acc = Y[n]
            for j in range(1, n + 1):
                dq = Q[n - j]
                for _ in range(j):
                    dq = _dx(dq, k, rsyms)
                acc -= coeff * b[j] * dq
            Q[n] = sp.expand(sp.cancel(sp.expand(acc) / lead))
    q = {}
    terms = {}
    for n, expr in Q.items():
        mons = _weight_monomials(expr, rsyms)
        clean = {}
        poly_expr = sp.Integer(0)
        for mon, c in mons.items():
            c = sp.factor(sp.cancel(c))
            if c != 0:
                clean[monomial(dict(mon), k)] = c
                term = c
                for i, a in mon:
                    term *= rsyms[i - 2] ** a
                poly_expr += term
        q[n] = poly_expr
        terms[n] = clean
    res = dict(closure=closure, q=q, terms=terms)
    if top >= 2:
        mons = _weight_monomials(q[2], rsyms)
        res["G"] = sp.factor(D**2 * mons.get(((2, 3),), 0))
        res["H"] = sp.factor(D**2 * mons.get(((2, 1), (3, 1)), 0))
        res["I"] = sp.factor(D**2 * mons.get(((4, 1),), 0))
    return PDEResult(**res)
