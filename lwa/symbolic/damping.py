"""Dissipative terms of the long-wave PDE: the contact laws' damping through the same engine.

The lattice with damping
------------------------
Every registered contact law with a damping term (:mod:`lwa.chain.contacts`) adds to the
elastic force ``A delta^k`` of a contact a term of the one family

.. math:: F_d = C\\, \\delta^a\\, \\operatorname{sign}(\\dot\\delta)\\, |\\dot\\delta|^b

=================  ===================================  ===========  =======
law                damping term                         C            a, b
=================  ===================================  ===========  =======
``viscoelastic``   ``A tau d(delta^k)/dt``              ``k A tau``  k-1, 1
``dashpot``        ``gamma w``                          ``gamma``    0, 1
``hunt-crossley``  ``A alpha delta^k w``                ``A alpha``  k, 1
``power``          ``gamma sign(w) |w|^alpha``          ``gamma``    0, alpha
=================  ===================================  ===========  =======

(``w = d delta / dt``; the registry's ``restitution`` is Hunt-Crossley with an ``alpha``
calibrated to the impact velocity, which the long-wave PDE does not know: give
``hunt-crossley`` with that alpha.) The symbols of the parameters are ``tau_v`` (the
viscoelastic ``tau``, s; named so as not to be read as the rescaled time), ``gamma``,
``alpha``.

The expansion
-------------
**Weak damping**: everything is first order in the damping parameter (C); the clip
``max(0, ...)`` of the chain is not active (every contact is compressed and the total
force positive). The overlap of contact i is the engine's series
``delta_i = c_i D u_x (1 + X_i)`` (:mod:`lwa.symbolic.consistency`), linear in u; its rate
is the same linear operator on u_t,

.. math:: \\dot\\delta_i = c_i D u_{xt} (1 + Y_i),\\qquad
          Y_i = X_i\\big|_{r_n \\to s_n},\\qquad s_n = \\partial_x^{n-1} u_{xt} / u_{xt},

so the damping force of contact i is ``C D^(a+b) u_x^a u_xt^[b] (1+X_i)^a (1+Y_i)^b``
(``u_xt^[b] = sign(u_xt) |u_xt|^b``) times ``c_i^(a+b)``, which is 1 for equal contacts
and, for the viscoelastic law, ``C_i c_i^k = k K tau`` for any stiffnesses. The series are
polynomials in ``r_2, r_3, ...`` and ``s_2, s_3, ...`` (:class:`RateAlgebra`); the total
x-derivative of ``u_x^a u_xt^[b] f`` is

.. math:: u_x^a u_{xt}^{[b]} \\Big[(a r_2 + b s_2) f
          + \\sum_n (r_{n+1} - r_n r_2) \\partial_{r_n} f
          + \\sum_n (s_{n+1} - s_n s_2) \\partial_{s_n} f\\Big] .

The slaving
-----------
The consistency coefficients are the elastic ones: the ansatz ``w_i = S_i u`` (constant
b's, eq3) gains no unknowns at first order in the damping, and ``w_i'' = S_i u''`` holds
for the damped equations as well. What the damping adds to ``E_i = m_i S_i rho_1 - m_1
rho_i`` is returned as dissipative leftovers, order by order, never dropped, as the elastic
ones are. They vanish identically

* for the viscoelastic law wherever the elastic leftovers do: its forces are
  ``(1 + tau d_t)`` of the elastic ones and S_i commutes with d_t, so
  ``E^d = tau d_t E^el`` (checked by :func:`viscoelastic_identity`);
* for the dashpot with equal contacts: its E^d is the part of E^el linear in the r_n
  (with r_n -> s_n, divided by k), which the b's set to zero at every order.

The nonlinear laws (Hunt-Crossley, power) leave leftovers where the elastic ansatz does:
for the dimer at ``D^3`` of E (as the elastic ones at ``D^(k+3)``), for cells of N >= 3
unequal beads from ``D^2``. Their monomials are nonlinear (``u_xx^3``, ``u_xx u_xxxt``,
...), which no constant b can produce, so no correction inside the ansatz eq3 removes them
(a correction would need b's that depend on the strain and its rate, outside eq3). They
enter the orders kept only through the choice of closure: for the dimer the closures'
``P_2`` differ in their nonlinear terms by multiples of the ``D^3`` leftovers, exactly as
G and H differ for the elastic ones, and agree in the linear ones (``u_4xt`` and, for
the viscoelastic law, ``u_4x u_xt``). With unequal stiffnesses the damping forces of a law
other than the viscoelastic differ between the contacts of a bead already at leading
order (the strain rates share the compliance, the damping does not): the slaving then
needs a rate-dependent compression share at first order in the damping, which is not
derived here; :func:`derive_damping` refuses that case.

The PDE
-------
In physical time t, closure by closure (:func:`lwa.symbolic.pde.closure_series`),

.. math:: u_{tt} = \\frac{N k K D^{k+1}}{M} u_x^k \\sum_n D^n Q_n
          + \\frac{N C D^{a+b+1}}{M}\\, u_x^a u_{xt}^{[b]} \\sum_n D^n P_n ,

``Q_n`` the elastic terms (:attr:`lwa.symbolic.cell.CellDerivation.q`; ``Q_2`` holds
G, H, I) and ``P_n`` the dissipative ones, both to ``n = order - 2`` (order 4: the relative
order ``D^2`` of G, H, I). D is the mean bead spacing, K the effective stiffness (1 for
equal contacts given as None, the units of eq1-eq2), M the cell's mass. For the
viscoelastic law ``N C D^(k+1)/M = tau (N k K D^(k+1)/M)`` and ``P_n = tau``-free
``d_t`` of ``u_x^k Q_n`` over ``u_x^(k-1) u_xt``:
``P_n = k Q_n + sum_m (s_m - r_m) dQ_n/dr_m``. For the monomer with a dashpot
``u_tt = (gamma D^2/m)(u_xxt + D^2 u_xxxxt/12 + ...)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import sympy as sp

from .consistency import (
    _E,
    _compression,
    _shift,
    check_order,
    effective_stiffness,
    factored,
    normalise_masses,
    normalise_stiffness,
    share_values,
    solved,
    substituted,
)
from .pde import cell_closures, closure_bead, closure_series
from .series import Algebra, exact, normalise_k

__all__ = [
    "DAMPING_LAWS",
    "DampingDerivation",
    "DampingLaw",
    "RateAlgebra",
    "damping_law",
    "derive_damping",
    "viscoelastic_identity",
]

_D = sp.Symbol("D", positive=True)
_K = sp.Symbol("K", positive=True)

#: The damping term of each registered contact law: name -> (parameters (name, symbol,
#: unit), the term as the registry writes it). C, a, b: :func:`damping_law`.
DAMPING_LAWS = {
    "viscoelastic": ((("tau", "tau_v", "s"),), "A tau d(delta^k)/dt = A tau k delta^(k-1) w"),
    "dashpot": ((("gamma", "gamma", "kg/s"),), "gamma w"),
    "hunt-crossley": ((("alpha", "alpha", "s/m"),), "A alpha delta^k w"),
    "power": (
        (("gamma", "gamma", "N (s/m)^alpha"), ("alpha", "alpha", "1")),
        "gamma sign(w) |w|^alpha",
    ),
}

#: Laws of the registry without a damping term of their own, and why.
REFUSED = {
    "elastic": "the elastic law has no damping term",
    "restitution": (
        "its Hunt-Crossley alpha = beta(e, k)/v0 depends on the impact velocity v0, which "
        "the long-wave PDE does not know; give hunt-crossley:alpha=VALUE (the same law with "
        "alpha fixed)"
    ),
    "tsuji": (
        "its coefficient eta sqrt(m_eff A) delta^((k-1)/2) holds each contact's reduced mass "
        "m_eff = m_i m_j/(m_i + m_j), which the engine's constant-coefficient damping terms "
        "do not carry; not derived"
    ),
}


@dataclass(frozen=True)
class DampingLaw:
    """A damping term ``F_d = C delta^a sign(w) |w|^b`` (module docstring).

    Attributes
    ----------
    name : str
        Registry name (``viscoelastic``, ``dashpot``, ``hunt-crossley``, ``power``).
    C, a, b : sympy.Expr
        Coefficient (in the law's parameters, ``k`` and the contact stiffness ``K``),
        power of the overlap, power of its rate.
    parameters : dict
        ``{registry parameter: value or symbol}``.
    """

    name: str
    C: sp.Expr
    a: sp.Expr
    b: sp.Expr
    parameters: dict = field(default_factory=dict)


def damping_law(name: str, values=None, k="k") -> DampingLaw:
    """The damping term of a registered contact law.

    Parameters
    ----------
    name : str
        ``viscoelastic``, ``dashpot``, ``hunt-crossley`` or ``power`` (the registry's
        aliases ``kk``, ``hc``, ``power-law`` too).
    values : dict, optional
        ``{parameter: number}`` (exact: floats as the decimal they print); a parameter not
        given stays a symbol (``tau_v``, ``gamma``, ``alpha``).
    k : str, number or Symbol
        The contact exponent.

    Examples
    --------
    >>> law = damping_law("viscoelastic")
    >>> law.C, law.a, law.b
    (K*k*tau_v, k - 1, 1)
    >>> damping_law("power", {"alpha": 1.75}).b
    7/4
    """
    aliases = {"kk": "viscoelastic", "hc": "hunt-crossley", "power-law": "power"}
    key = aliases.get(name, name) if isinstance(name, str) else name
    if key in REFUSED:
        raise ValueError(f"damping law {name!r} is not allowed: {REFUSED[key]}")
    if key not in DAMPING_LAWS:
        raise ValueError(
            f"damping law {name!r} is not allowed; choose one of {', '.join(DAMPING_LAWS)}"
        )
    values = dict(values or {})
    spec = DAMPING_LAWS[key][0]
    allowed = {p for p, _, _ in spec}
    for p in values:
        if p not in allowed:
            raise ValueError(
                f"{key}: parameter {p!r} is not allowed; allowed: {', '.join(sorted(allowed))}"
            )
    par = {}
    for p, sym, unit in spec:
        if p in values:
            v = exact(values[p], f"{key}: {p}")
            if v.is_number and not v >= 0:
                raise ValueError(
                    f"{key}: {p}={values[p]!r} is not allowed; it must be >= 0 ({unit})"
                )
            par[p] = v
        else:
            par[p] = sp.Symbol(sym, positive=True)
    kk = normalise_k(k)
    if key == "power" and par["alpha"].is_number and not par["alpha"] > 0:
        raise ValueError(f"power: alpha={values['alpha']!r} is not allowed; it must be > 0")
    one, zero = sp.Integer(1), sp.Integer(0)
    if key == "viscoelastic":
        C, a, b = kk * _K * par["tau"], kk - 1, one
    elif key == "dashpot":
        C, a, b = par["gamma"], zero, one
    elif key == "hunt-crossley":
        C, a, b = _K * par["alpha"], kk, one
    else:
        C, a, b = par["gamma"], zero, par["alpha"]
    return DampingLaw(key, C, a, b, par)


# -- the algebra of the rates --------------------------------------------------------------
@dataclass(frozen=True)
class RateAlgebra(Algebra):
    """Series in D of polynomials in ``r_2..r_(order+1)`` and ``s_2..s_(order+1)``
    (``s_n = d_x^(n-1) u_xt / u_xt``), carried by the weight ``u_x^a u_xt^[b]``.

    Parameters
    ----------
    order, k, params
        As for :class:`lwa.symbolic.series.Algebra` (``params`` must hold the free
        symbols of ``a`` and ``b``).
    a, b : sympy.Expr
        Powers of ``u_x`` and of ``u_xt`` in the weight (``dx`` differentiates it).
    """

    a: sp.Expr = sp.Integer(0)
    b: sp.Expr = sp.Integer(1)

    def __reduce__(self):
        return (RateAlgebra, (self.order, self.k, self.params, self.a, self.b))

    @cached_property
    def field_symbols(self) -> tuple:
        from sympy.polys.polyutils import _sort_gens

        syms = set(self.params) | ({self.k} if self.k.is_Symbol else set())
        syms |= self.a.free_symbols | self.b.free_symbols
        return tuple(_sort_gens(syms)) if syms else ()

    @cached_property
    def _ring(self):
        from sympy.polys.rings import ring

        names = ["D"] + [f"r{n}" for n in range(2, self.order + 2)]
        names += [f"s{n}" for n in range(2, self.order + 2)]
        R, *gens = ring(names, self.domain)
        return R, gens

    def s(self, n: int):
        """``s_n = d_x^(n-1) u_xt / u_xt`` as a ring element (s_1 = 1)."""
        return self.ring.one if n == 1 else self._ring[1][self.order + n - 1]

    @cached_property
    def weights(self) -> tuple:
        """``(a, b)`` as constants of the ring."""
        return self.c(self.a), self.c(self.b)

    def dx(self, f, weight=None):
        """Total x-derivative of ``u_x^a u_xt^[b] f`` over the weight (module docstring);
        ``weight`` an ``(a, b)`` pair of ring constants (default :attr:`weights`)."""
        wa, wb = self.weights if weight is None else weight
        r2, s2 = self.r(2), self.s(2)
        out = (wa * r2 + wb * s2) * f
        for gen, nxt, lead in ((self.r, self.r, r2), (self.s, self.s, s2)):
            for n in range(2, self.order + 2):
                g = gen(n)
                df = f.diff(g)
                if df:
                    if n == self.order + 1:  # pragma: no cover - guarded by truncation
                        raise RuntimeError("derivative beyond the truncation order")
                    out += (nxt(n + 1) - g * lead) * df
        return out

    def embed(self, p, A: Algebra):
        """An element of ``A``'s ring (D, r's; same order) as an element of this ring."""
        dom = self.domain
        pad = (0,) * self.order
        return self.ring({m + pad: dom.convert_from(c, A.domain) for m, c in p.items()})

    def rate(self, p):
        """``p`` (a polynomial in D and the r's) with every r_n replaced by s_n."""
        o = self.order
        out = {}
        for m, c in p.items():
            if any(m[1 + o :]):  # pragma: no cover - the overlaps hold no s
                raise ValueError("rate() takes a polynomial in the r's")
            out[(m[0],) + (0,) * o + m[1 : 1 + o]] = c
        return self.ring(out)

    def dt(self, f):
        """``d_t (u_x^k f) / (u_x^(k-1) u_xt)`` for f a polynomial in D and the r's:
        ``k f + sum_n (s_n - r_n) df/dr_n``."""
        out = self.kk * f
        for n in range(2, self.order + 2):
            df = f.diff(self.r(n))
            if df:
                out += (self.s(n) - self.r(n)) * df
        return out


def _rate_forces(R: RateAlgebra, ops, shares, top):
    """Damping force on each bead over ``C D^(a+b) u_x^a u_xt^[b]``, truncated at D**top
    (``ops``, ``shares`` field elements of ``R``'s domain; weights ``c_i^(a+b) = 1``)."""
    N = len(ops)
    w = list(ops) + [_shift(R, [R.domain.one], N, top)]
    w_prev = _shift(R, ops[-1], -N, top)
    deltas = [_compression(R, w[i + 1], w[i], top) for i in range(N)]
    deltas.append(_compression(R, w[0], w_prev, top))
    a, b = R.weights
    phi = []
    for i, delta in enumerate(deltas):
        c = shares[i if i < N else N - 1]
        X = (delta - R.ring(c)) * R.ring(R.domain.one / c)
        Y = R.rate(X)
        phi.append(R.truncate(R.binomial_power(X, a, top) * R.binomial_power(Y, b, top), top))
    return [R.truncate(phi[i] - (phi[N] if i == 0 else phi[i - 1]), top) for i in range(N)]


class _Damped:
    """The damped series of one cell: the rate algebra, the converted solve, forces, E."""

    def __init__(self, masses, hetero, k, order, a, b):
        s = solved(masses, hetero, k, order)
        A = s.algebra
        R = RateAlgebra(order, k, A.params, a, b)
        conv = R.domain.convert_from
        self.solve, self.R = s, R
        self.ops = [[conv(x, A.domain) for x in row] for row in s.ops]
        self.shares = [R.element(c) for c in s.share_exprs]
        self.mass = [R.element(m) for m in masses]
        top = order - 1
        self.rho = _rate_forces(R, self.ops, self.shares, top)
        self.E = _E(R, self.ops, self.rho, self.mass, top) if len(masses) > 1 else []

    def closure(self, bead, top):
        M = sp.Add(*self.solve.masses)
        scale = self.R.c(M / len(self.solve.masses))
        return closure_series(self.R, self.solve.masses, self.ops, self.rho, bead, top, scale)


@lru_cache(maxsize=64)
def _damped(masses, hetero, k, order, a, b) -> _Damped:
    return _Damped(masses, hetero, k, order, a, b)


# -- writing the results -------------------------------------------------------------------
_UX = sp.Symbol("u_x", positive=True)
_UXT = sp.Symbol("u_xt")


def _xname(n: int) -> str:
    return {1: "u_x", 2: "u_xx", 3: "u_xxx"}.get(n, f"u_{n}x")


def _tname(n: int) -> str:
    """The symbol of ``d_x^n u_t`` (s_n carries it over u_xt)."""
    return {1: "u_xt", 2: "u_xxt", 3: "u_xxxt"}.get(n, f"u_{n}xt")


def rate_monomial(rpow: dict, spow: dict, a, b) -> sp.Expr:
    """``u_x^a u_xt^[b] prod r_n^e prod s_n^f`` written in u_x, u_xx, ..., u_xt, u_xxt, ...

    Examples
    --------
    >>> rate_monomial({}, {2: 1}, 0, 1)
    u_xxt
    >>> rate_monomial({2: 1}, {}, sp.Rational(1, 2), 1)
    u_xt*u_xx/sqrt(u_x)
    """
    expr = _UX ** (a - sum(rpow.values()))
    for n, e in sorted(rpow.items()):
        expr *= sp.Symbol(_xname(n)) ** e
    j = sum(spow.values())
    if b == 1:
        expr *= _UXT ** (1 - j)
    else:
        expr *= sp.sign(_UXT) * sp.Abs(_UXT) ** b * _UXT ** (-j)
    for n, e in sorted(spow.items()):
        expr *= sp.Symbol(_tname(n)) ** e
    return expr


def _by_monomial(R: RateAlgebra, p, rep) -> dict:
    o = R.order
    out = {}
    for mon, c in p.terms():
        rp = {n: e for n, e in zip(range(2, o + 2), mon[1 : 1 + o]) if e}
        sq = {n: e for n, e in zip(range(2, o + 2), mon[1 + o :]) if e}
        out[rate_monomial(rp, sq, R.a, R.b)] = substituted(factored(c), rep)
    return out


def _poly(R: RateAlgebra, p, rep) -> sp.Expr:
    """A D-free element as a SymPy polynomial in r2, r3, ..., s2, s3, ..."""
    o = R.order
    names = [f"r{n}" for n in range(2, o + 2)] + [f"s{n}" for n in range(2, o + 2)]
    out = sp.Integer(0)
    for mon, c in p.terms():
        term = factored(c)
        for name, e in zip(names, mon[1:]):
            if e:
                term *= sp.Symbol(name) ** e
        out += term
    return substituted(out, rep) if rep else out


@dataclass(frozen=True)
class DampingDerivation:
    """The dissipative terms of the long-wave PDE of one cell, contact law and order.

    Conventions: :mod:`lwa.symbolic.damping` (physical time t; first order in the
    damping; D the mean bead spacing; K the effective stiffness).

    Attributes
    ----------
    masses, stiffness, k, order
        Normalised inputs (``stiffness`` None for equal contacts).
    law : DampingLaw
        The damping term ``C delta^a sign(w)|w|^b``.
    prefactor : sympy.Expr
        ``N C D^(a+b+1) / M`` (K substituted).
    K : sympy.Expr
        The effective stiffness (1 for equal contacts given as None).
    p : dict
        ``{closure: {n: polynomial in r2.., s2..}}``: P_n, the coefficient of ``D^n``.
    terms : dict
        ``{closure: {n: {monomial: coefficient}}}``: the same in u_x, u_xx, ..., u_xt, ...
        (the full term is ``prefactor * D^n * coefficient * monomial``).
    leftovers : dict
        ``{n: {i: {monomial: coefficient}}}``: what the damping adds to ``E_i`` at
        ``D^n`` relative to ``C D^(a+b) u_x^a u_xt^[b]`` (forces over that weight).
    """

    masses: tuple
    stiffness: tuple | None
    k: sp.Expr
    order: int
    law: DampingLaw
    prefactor: sp.Expr
    p: dict = field(repr=False)
    terms: dict = field(repr=False)
    leftovers: dict = field(default_factory=dict)
    K: sp.Expr = sp.Integer(1)

    @property
    def C(self) -> sp.Expr:
        """The law's coefficient with the effective stiffness substituted."""
        return self.law.C.subs(_K, self.K)

    def to_dict(self) -> dict:
        """JSON-ready record: every expression a string ``sympy.sympify`` reads back."""

        def s(e):
            return str(e)

        return {
            "law": self.law.name,
            "parameters": {n: s(v) for n, v in self.law.parameters.items()},
            "C": s(self.C),
            "a": s(self.law.a),
            "b": s(self.law.b),
            "prefactor": s(self.prefactor),
            "terms": {
                c: {str(n): {s(m): s(v) for m, v in t.items()} for n, t in per.items()}
                for c, per in self.terms.items()
            },
            "leftovers": {
                str(n): {str(i): {s(m): s(v) for m, v in mons.items()} for i, mons in per.items()}
                for n, per in self.leftovers.items()
            },
        }


CONVENTIONS = (
    "u_tt = (N k K D^(k+1)/M) u_x^k sum_n D^n Q_n + prefactor u_x^a u_xt^[b] sum_n D^n P_n "
    "in physical time t, prefactor = N C D^(a+b+1)/M, u_xt^[b] = sign(u_xt)|u_xt|^b; "
    "damping term of a contact C delta^a sign(w)|w|^b, to first order in C (weak damping); "
    "P_n to n = order-2 (order 4: D^2 relative, the order of G, H, I); "
    "D = mean bead spacing, M = cell mass, K = effective stiffness (1 for equal contacts "
    "given without a value); the consistency coefficients are the elastic ones"
)


def derive_damping(
    masses, stiffness=None, k="k", order: int = 4, law="dashpot", values=None, closures=None
) -> DampingDerivation:
    """Derive the dissipative terms of the long-wave PDE of a periodic cell.

    Parameters
    ----------
    masses, stiffness, k, order
        As for :func:`lwa.symbolic.derive_cell` (``(m1, m2)`` symbolic: the dimer).
    law : str or DampingLaw
        A registered law with damping (:data:`DAMPING_LAWS`).
    values : dict, optional
        Its parameters' values (:func:`damping_law`); those not given stay symbols.
    closures : sequence of str, optional
        Canonical closure names (default: every closure of the cell).

    Returns
    -------
    DampingDerivation

    Raises
    ------
    ValueError
        For unequal stiffnesses with a law other than ``viscoelastic`` (the slaving needs
        a rate-dependent share at leading order; module docstring), and bad inputs.

    Examples
    --------
    >>> d = derive_damping([1], k="3/2", law="dashpot")
    >>> d.prefactor, d.terms["m1"]
    (D**2*gamma, {0: {u_xxt: 1}, 1: {}, 2: {u_4xt: 1/12}})
    """
    ms = normalise_masses(masses)
    st = normalise_stiffness(stiffness, len(ms))
    kk = normalise_k(k)
    order = check_order(order)
    spec = law if isinstance(law, DampingLaw) else damping_law(law, values, kk)
    if st is not None and spec.name != "viscoelastic":
        raise ValueError(
            f"stiffness={list(st)!r} with law {spec.name!r} is not allowed: with unequal "
            "contacts its damping forces differ between the contacts of a bead at leading "
            "order, and the slaving would need a rate-dependent compression share (not "
            "derived); give equal contacts, or the viscoelastic law"
        )
    if order < 2:
        raise ValueError(f"order={order!r}: the dissipative terms need order >= 2")
    dm = _damped(ms, st is not None, kk, order, spec.a, spec.b)
    R = dm.R
    rep = share_values(st, kk, len(ms), dm.solve.share_syms)
    names = cell_closures(len(ms)) if closures is None else tuple(closures)
    p, terms = {}, {}
    for c in names:
        P = dm.closure(closure_bead(c), order - 2)
        p[c] = {n: _poly(R, x, rep) for n, x in enumerate(P)}
        terms[c] = {n: _by_monomial(R, x, rep) for n, x in enumerate(P)}
    left = {}
    for n in range(order):
        per = {}
        for i, e in enumerate(dm.E):
            part = R.coeff_D(e, n)
            if part:
                per[i + 2] = _by_monomial(R, part, rep)
        if per:
            left[n] = per
    K = effective_stiffness(st, kk, len(ms))
    pref = len(ms) * spec.C.subs(_K, K) * _D ** (spec.a + spec.b + 1) / sp.Add(*ms)
    return DampingDerivation(ms, st, kk, order, spec, sp.factor(pref), p, terms, left, K)


def viscoelastic_identity(masses, stiffness=None, k="k", order: int = 4) -> dict:
    """The differences ``viscoelastic - tau d_t(elastic)`` at every order (all zero).

    The viscoelastic series are computed as any damping law's (the overlaps' powers
    ``(1+X)^(k-1) (1+Y)``); the elastic ones by the elastic engine, then ``d_t`` applied
    (:meth:`RateAlgebra.dt`).

    Returns
    -------
    dict
        ``{"forces": [...], "E": [...], "closures": {closure: [...]}}``: ring elements,
        one per bead / equation / order of the closure series; the identity holds when
        every one is zero.
    """
    from .consistency import _forces

    ms = normalise_masses(masses)
    st = normalise_stiffness(stiffness, len(ms))
    kk = normalise_k(k)
    order = check_order(order)
    dm = _damped(ms, st is not None, kk, order, kk - 1, sp.Integer(1))
    s, R = dm.solve, dm.R
    A = s.algebra
    top = order - 1
    shares = [A.element(c) for c in s.share_exprs]
    rho_el = _forces(A, s.ops, shares, top)
    # forces in units of C D^k u_x^(k-1) u_xt, C = k K tau: tau d_t of K D^k u_x^k rho
    # is C D^k u_x^(k-1) u_xt dt(rho) / k
    inv_k = R.ring(R.domain.one / R.kk.LC)
    forces = [dm.rho[i] - R.dt(R.embed(r, A)) * inv_k for i, r in enumerate(rho_el)]
    mass = [A.element(m) for m in ms]
    E_el = _E(A, s.ops, rho_el, mass, top) if len(ms) > 1 else []
    E = [e - R.dt(R.embed(x, A)) * inv_k for e, x in zip(dm.E, E_el)]
    M = sp.Add(*ms)
    closures = {}
    for c in cell_closures(len(ms)):
        bead = closure_bead(c)
        scale = A.c(M / len(ms)) * A.ring(A.domain.one / A.kk.LC)
        Q = closure_series(A, ms, s.ops, rho_el, bead, order - 2, scale)
        P = dm.closure(bead, order - 2)
        # viscoelastic C = k K tau: prefactor N k K tau D^(k+1)/M = tau times the elastic
        closures[c] = [x - R.dt(R.embed(q, A)) for x, q in zip(P, Q)]
    return {"forces": forces, "E": E, "closures": closures}
