"""Two-field homogenization of the 1:1 dimer in contact strains, symmetric by construction.

The paper ties the displacement ``w`` of the m2 beads to ``u`` by one series (eq3); that
ansatz is inconsistent at ``D^(k+3)`` and its PDE depends on which bead is called m1. This
module keeps *both* contact strains instead. Bead spacing D = 1 (every length below is in
units of D); contact ``n`` joins beads ``n`` and ``n+1``; even contacts have the m1 bead
on their left, odd contacts the m2 bead. For a travelling wave ``r_n(t) = r_e(xi)`` (n
even) or ``r_o(xi)`` (n odd), ``xi = n - c t``, with forces ``F = r**k`` (unit stiffness),
the lattice (eq1-eq2 written for strains) is *exactly*

.. math:: c^2 \\partial^2 R = M(\\partial) F ,\\qquad
          M = \\begin{pmatrix} -2\\bar\\mu & \\mu_o T + \\mu_e T^{-1} \\\\
                              \\mu_e T + \\mu_o T^{-1} & -2\\bar\\mu \\end{pmatrix},

``T = exp(d/dxi)``, ``mu_e = 1/m1``, ``mu_o = 1/m2``. With ``Phi = (F_e + F_o)/2``,
``Psi = (F_e - F_o)/2``, ``s = (r_e + r_o)/2``, ``d = (r_e - r_o)/2`` and the exact
identities ``sinh^2/(1 + cosh) = cosh - 1`` it splits into (no approximation yet)

.. math:: \\lambda s = \\Big(\\frac{\\sinh(\\partial/2)}{\\partial/2}\\Big)^2 \\Phi
          + \\kappa \\lambda \\tanh(\\partial/2)\\, d ,\\qquad
          \\Psi = \\kappa \\tanh(\\partial/2)\\, \\Phi
          - \\frac{\\nu\\lambda}{2}\\frac{\\partial^2}{1 + \\cosh\\partial}\\, d ,

with ``lambda = M_bar c^2`` (``M_bar = (m1 + m2)/2``; ``lambda = k V_s^2``, V_s in the
tau of eq4), ``kappa = (m1 - m2)/(m1 + m2)`` and ``nu = 4 m1 m2/(m1 + m2)^2 = 1 - kappa^2``.
Relabelling the beads (m1 <-> m2, e <-> o) maps ``kappa -> -kappa``, ``d -> -d`` and
leaves the system invariant: every quantity derived from it depends on the masses only
through ``kappa^2`` (or ``nu``) and is symmetric under ``omega <-> 1/omega`` exactly.

Eliminating the slaved (optical) component ``Psi, d`` order by order in the long-wave
bookkeeping ``d/dxi -> epsilon d/dxi`` and writing the result for the contact strain
``y`` (``r_e`` shifted back by ``kappa/2``, see :func:`reduce_two_field`) gives, at
``O(epsilon^2)``,

.. math:: (1 - a_2 \\partial^2)\\, \\lambda y = (1 + b_2 \\partial^2)\\, y^k ,\\qquad
          a_2 = \\kappa^2/8 ,\\quad b_2 = 1/12 + \\kappa^2/8 ,

whose dispersion ``a_2 + b_2 = l1`` is the first coefficient of the discrete acoustic
branch (:func:`acoustic_branch`) and equals the paper's I (beq7). The split between
``a`` and ``b`` is not fixed at this order (``lambda y'' = (y^k)'' + O(epsilon^2)``):
the Pade choice ``a = l2/l1`` (:func:`pade_split`) matches the branch to ``O(q^4)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

__all__ = [
    "SYMBOLS",
    "AcousticBranch",
    "TwoFieldReduction",
    "SplitWave",
    "acoustic_branch",
    "reduce_two_field",
    "pade_split",
    "split_travelling_wave",
    "nu_of",
    "kappa_of",
    "generated_expressions",
    "render_module",
    "HEADER",
]

m1, m2 = sp.symbols("m1 m2", positive=True)
_q = sp.Symbol("q", real=True)
_X = sp.Symbol("X")  # c^2 q^2 / ... eigenvalue
_eps = sp.Symbol("epsilon", positive=True)
_lam = sp.Symbol("lambda", positive=True)
_kap = sp.Symbol("kappa", real=True)
_nu = sp.Symbol("nu", positive=True)
_k = sp.Symbol("k", positive=True)
_omega = sp.Symbol("omega", positive=True)
_rho = sp.Symbol("rho", positive=True)
_a = sp.Symbol("a", nonnegative=True)
_b = sp.Symbol("b", positive=True)

#: The symbols of this module's expressions.
SYMBOLS = {
    "m1": m1,
    "m2": m2,
    "q": _q,
    "epsilon": _eps,
    "lambda": _lam,
    "kappa": _kap,
    "nu": _nu,
    "k": _k,
    "omega": _omega,
    "rho": _rho,
    "a": _a,
    "b": _b,
}


def nu_of(ma, mb) -> sp.Expr:
    """``nu = 4 m1 m2 / (m1 + m2)^2`` (1 for the monomer, -> 0 for a large mass ratio)."""
    return sp.factor(4 * ma * mb / (ma + mb) ** 2)


def kappa_of(ma, mb) -> sp.Expr:
    """``kappa = (m1 - m2)/(m1 + m2)``; only ``kappa**2 = 1 - nu`` enters the results."""
    return sp.factor((ma - mb) / (ma + mb))


def _lattice_matrix(q):
    """M(i q) of the module docstring (Fourier symbol, T = exp(i q))."""
    mue, muo = 1 / m1, 1 / m2
    mub = (mue + muo) / 2
    T = sp.exp(sp.I * q)
    return sp.Matrix([[-2 * mub, muo * T + mue / T], [mue * T + muo / T, -2 * mub]])


@dataclass(frozen=True)
class AcousticBranch:
    """Long-wave expansion of the discrete acoustic branch of the 1:1 dimer.

    ``lambda(q) = M_bar c_phase^2 = L(q) = 1 - l1 q^2 + l2 q^4 - ...`` (lengths in D),
    derived from ``det(c^2 q^2 + M(i q)) = 0``.

    Attributes
    ----------
    characteristic : sympy.Expr
        The characteristic polynomial in ``X = c^2 q^2`` (real, derived from M).
    l : dict
        ``{n: l_n}`` in m1, m2 (``L = sum_n (-1)^n l_n q^(2n)``, ``l_0 = 1``).
    l_nu : dict
        The same in ``nu`` (symmetric under m1 <-> m2 by construction).
    """

    characteristic: sp.Expr
    l: dict
    l_nu: dict


@lru_cache(maxsize=8)
def acoustic_branch(order: int = 2) -> AcousticBranch:
    """Coefficients ``l_1 .. l_order`` of the acoustic branch (series solve, no radicals).

    Examples
    --------
    >>> br = acoustic_branch(2)
    >>> br.l_nu[1], br.l_nu[2]
    (1/3 - nu/4, nu**2/8 - nu/6 + 2/45)
    """
    M = _lattice_matrix(_q)
    P = sp.expand(sp.simplify((_X * sp.eye(2) + M).det().rewrite(sp.cos)))
    P = sp.expand(sp.simplify(P))
    if sp.simplify(sp.im(P.subs({_X: 1}))) != 0:  # pragma: no cover
        raise RuntimeError("characteristic polynomial is not real")
    # X = q^2 * M_bar^-1 * sum_n (-1)^n l_n q^(2n); solve order by order
    Mbar = (m1 + m2) / 2
    ls = sp.symbols(f"l1:{order + 1}")
    Xser = (
        _q**2 / Mbar * (1 + sum((-1) ** n * ls[n - 1] * _q ** (2 * n) for n in range(1, order + 1)))
    )
    ser = sp.expand(sp.series(P.subs(_X, Xser), _q, 0, 2 * order + 5).removeO())
    if sp.simplify(ser.coeff(_q, 2)) != 0:  # pragma: no cover - X = q^2/M_bar at leading order
        raise RuntimeError("leading order of the acoustic branch is not q^2 / M_bar")
    sol = {}
    for n in range(1, order + 1):
        eq = sp.expand(ser.coeff(_q, 2 * n + 2).subs(sol))
        val = sp.solve(eq, ls[n - 1])
        if len(val) != 1:  # pragma: no cover
            raise RuntimeError(f"could not solve for l{n}")
        sol[ls[n - 1]] = sp.factor(val[0])
    l = {n: sol[ls[n - 1]] for n in range(1, order + 1)}
    l_nu = {}
    for n, e in l.items():
        # write in nu: substitute m2 = t m1 and match a polynomial in nu = 4t/(1+t)^2
        t = sp.Symbol("t", positive=True)
        et = sp.factor(e.subs(m2, t * m1))
        cs = sp.symbols(f"c0:{n + 1}")
        trial = sum(c * _nu**j for j, c in enumerate(cs))
        diff = sp.numer(sp.together(et - trial.subs(_nu, 4 * t / (1 + t) ** 2)))
        coeffs = sp.Poly(sp.expand(diff), t).coeffs()
        csol = sp.solve(coeffs, cs, dict=True)
        if len(csol) != 1:  # pragma: no cover - symmetric functions are polynomials in nu
            raise RuntimeError(f"l{n} is not a polynomial in nu of degree {n}")
        l_nu[n] = sp.expand(trial.subs(csol[0]))
        if sp.simplify(e - e.subs({m1: m2, m2: m1}, simultaneous=True)) != 0:  # pragma: no cover
            raise RuntimeError(f"l{n} is not symmetric under m1 <-> m2")
    return AcousticBranch(sp.factor(P), l, l_nu)


# -- the order-by-order elimination (jet variables) ---------------------------------------
def _jets(n):
    return sp.symbols(f"y0:{n + 1}", positive=True)


def _dx(e, ys):
    """Total xi-derivative of an expression in the jets y0, y1, ... (y_n = d^n y)."""
    out = 0
    for i in range(len(ys) - 1):
        de = sp.diff(e, ys[i])
        if de != 0:
            out += de * ys[i + 1]
    if sp.diff(e, ys[-1]) != 0:  # pragma: no cover
        raise RuntimeError("derivative beyond the jet order")
    return out


def _trunc(e, top):
    e = sp.expand(e)
    return sp.Add(*[e.coeff(_eps, j) * _eps**j for j in range(top + 1)])


def _series_poly(f, top):
    """Taylor coefficients of f(X) up to X**top."""
    s = sp.series(f, _X, 0, top + 1).removeO()
    return [sp.nsimplify(s.coeff(_X, j)) for j in range(top + 1)]


def _op(coeffs, f, ys, top):
    """sum_j c_j (epsilon d/dxi)^j f, truncated at epsilon**top."""
    out = 0
    g = f
    for j, c in enumerate(coeffs):
        if j > top:
            break
        if c != 0:
            out += c * _eps**j * g
        if j < len(coeffs) - 1:
            g = _dx(g, ys)
    return _trunc(out, top)


def _binom(w, p, top):
    """(1 + w)**p for w = O(epsilon), truncated."""
    out, term = 1, 1
    for j in range(1, top + 1):
        term = _trunc(term * w * (p - (j - 1)) / j, top)
        if term == 0:
            break
        out += term
    return _trunc(out, top)


@dataclass(frozen=True)
class TwoFieldReduction:
    """The contact-strain equation of the two-field system to ``O(epsilon^order)``.

    Attributes
    ----------
    order : int
        Highest power of epsilon kept (even).
    residual : dict
        ``{j: R_j}``: the equation is ``sum_j epsilon^j R_j = 0`` in the jets ``y0, y1, ...``
        of the contact strain y, with ``R_0 = lambda y - y^k`` and ``R_1 = 0``. Odd orders
        from ``R_3`` on (if nonzero) are odd in xi: they make each kind's profile
        asymmetric, which changes neither its FWHM nor its peak at first order.
    a2, b2 : sympy.Expr
        ``R_2 = -(b2 (y^k)'' + a2 lambda y'')`` (in kappa; checked to hold identically).
    dispersion : sympy.Expr
        ``a2 + b2``, which must equal ``l1`` of the acoustic branch.
    splits : dict
        ``{j: (a_j, b_j)}`` for even j: ``R_j = -(b_j d^j(y^k) + a_j lambda d^j y) + L_j``.
    leftovers : dict
        ``{j: L_j}`` where nonzero: terms of the even order j that are not linear in the
        force and in ``lambda y``. Order 4 (4-10 min of SymPy): none, i.e. through
        ``O(D^4)`` the even part of the equation is ``lambda A(d) y = B(d) y^k`` with
        ``a_4 = kappa^2 (27 kappa^2 - 32)/384``, ``b_4 = (135 kappa^4 - 60 kappa^2 + 16)/5760``
        (``R_4 = -(b_4 (y^k) + a_4 lambda y)``; at the monomer ``b_4 = 1/360``).
    """

    order: int
    residual: dict
    a2: sp.Expr
    b2: sp.Expr
    dispersion: sp.Expr
    splits: dict = None
    leftovers: dict = None


@lru_cache(maxsize=4)
def reduce_two_field(order: int = 2) -> TwoFieldReduction:
    """Eliminate the optical component and write the equation for the contact strain.

    The unknown is the even-kind strain shifted back by ``kappa/2``,
    ``y = T^(-kappa/2) r_e`` (the odd kind is the same profile shifted by ``-kappa/2`` to
    this order; a pure shift changes neither FWHM nor peak). ``r = Phi^(1/k)`` is solved
    for in terms of y by fixed-point iteration, ``Psi`` and ``d`` from the second equation
    of the exact system, and the first equation gives the residual.

    Examples
    --------
    >>> red = reduce_two_field(2)
    >>> red.a2, red.b2
    (kappa**2/8, (3*kappa**2 + 2)/24)
    """
    if order < 2 or order % 2:
        raise ValueError(f"order={order!r}: give an even order >= 2")
    top = order
    ys = _jets(2 * top + 2)
    y0 = ys[0]
    k, lam, kap = _k, _lam, _kap
    nu = 1 - kap**2
    tau = _series_poly(sp.tanh(_X / 2), top + 1)
    E = _series_poly(_X**2 / (1 + sp.cosh(_X)), top + 1)
    L1 = _series_poly((sp.sinh(_X / 2) / (_X / 2)) ** 2, top + 1)
    shift = _series_poly(sp.exp(-kap * _X / 2), top + 1)

    def build(r):
        Phi = _trunc(y0**k * _binom(_trunc((r - y0) / y0, top), k, top), top)
        Phi_inv = _trunc(y0 ** (-k) * _binom(_trunc((Phi - y0**k) / y0**k, top), -1, top), top)
        Psi = 0
        d = 0
        for _ in range(top):
            w = _trunc(Psi * Phi_inv, top)
            plus, minus = _binom(w, 1 / k, top), _binom(-w, 1 / k, top)
            d = _trunc(r * (plus - minus) / 2, top)
            Psi = _trunc(_op(tau, kap * Phi, ys, top) - nu * lam / 2 * _op(E, d, ys, top), top)
        w = _trunc(Psi * Phi_inv, top)
        plus, minus = _binom(w, 1 / k, top), _binom(-w, 1 / k, top)
        s = _trunc(r * (plus + minus) / 2, top)
        d = _trunc(r * (plus - minus) / 2, top)
        R = _trunc(lam * s - _op(L1, Phi, ys, top) - kap * lam * _op(tau, d, ys, top), top)
        ye = _op(shift, _trunc(s + d, top), ys, top)
        return R, ye

    r = y0
    for _ in range(top // 2 + 1):
        R, ye = build(r)
        r = _trunc(r - (ye - y0), top)
    R, ye = build(r)
    if _trunc(sp.expand(ye - y0), top) != 0:  # pragma: no cover
        raise RuntimeError("the contact strain was not inverted to the requested order")
    res = {j: sp.expand(sp.powsimp(R.coeff(_eps, j), force=True)) for j in range(top + 1)}
    if sp.simplify(res[0] - (lam * y0 - y0**k)) != 0:  # pragma: no cover
        raise RuntimeError("leading order is not lambda y = y^k")
    if sp.simplify(res[1]) != 0:  # pragma: no cover
        raise RuntimeError("O(epsilon) does not vanish")
    # R_j = -(b_j d^j(y^k) + a_j lambda d^j y) for even j, plus a leftover (if any)
    splits, leftovers = {}, {}
    for j in range(2, top + 1, 2):
        aj = sp.factor(-sp.expand(res[j]).coeff(lam).coeff(ys[j]))
        Fk = y0**k
        for _ in range(j):
            Fk = _dx(Fk, ys)
        rest = sp.expand(res[j] + aj * lam * ys[j])
        bj = sp.factor(sp.cancel(-rest.coeff(ys[j]) / (k * y0 ** (k - 1))))
        left = sp.simplify(rest + bj * Fk)
        splits[j] = (aj, bj)
        if left != 0:
            leftovers[j] = sp.factor(left)
    a2, b2 = splits[2]
    if 2 in leftovers:  # pragma: no cover
        raise RuntimeError("O(epsilon^2) is not of the split form")
    return TwoFieldReduction(order, res, a2, b2, sp.factor(a2 + b2), splits, leftovers)


# -- the travelling wave of (1 - a d^2) lambda y = (1 + b d^2) y^k -------------------------
def pade_split() -> tuple[sp.Expr, sp.Expr]:
    """``(a, b)`` of the [1/1] Pade form matching the acoustic branch to ``O(q^4)``.

    ``L(q) = (1 - b q^2)/(1 + a q^2) + O(q^6)``: ``a = l2/l1``, ``b = l1 - a`` (in nu).

    Examples
    --------
    >>> a, b = pade_split()
    >>> a.subs(SYMBOLS["nu"], 1), b.subs(SYMBOLS["nu"], 1)     # the monomer
    (1/30, 1/20)
    """
    br = acoustic_branch(2)
    l1, l2 = br.l_nu[1], br.l_nu[2]
    a = sp.factor(l2 / l1)
    return a, sp.factor(l1 - a)


@dataclass(frozen=True)
class SplitWave:
    """Travelling wave of ``(1 - a d^2) lambda y = (1 + b d^2) y^k`` (``lambda = 1``).

    With ``h(y) = b y^k + a y`` the equation is ``h'' = y - y^k``; multiplying by ``h'``
    gives the first integral ``(h_y y')^2 / 2 = Q(y)``. The solitary wave is the homoclinic
    orbit from 0 to the peak ``y_max`` (first positive zero of Q) and back; it exists for
    ``a >= 0``, ``b > 0`` (``a > 0``: exponential tails ``exp(-|xi|/sqrt(a))``; ``a = 0``:
    Nesterenko's compact arch). For speed ``lambda`` the wave is
    ``lambda^(1/(k-1)) y(xi)`` (scale invariance).

    Attributes
    ----------
    Q : sympy.Expr
        ``Q(rho)`` in closed form.
    h_y : sympy.Expr
        ``dh/dy`` at ``y = rho``.
    X_max : sympy.Expr
        ``y_max^(k-1)``, the positive root of a quadratic (closed form in a, b, k).
    B_over_Vs : sympy.Expr
        ``y_max / V_s^(2/(k-1))`` with ``lambda = k V_s^2``: ``(k X_max)^(1/(k-1))``.
    """

    Q: sp.Expr
    h_y: sp.Expr
    X_max: sp.Expr
    B_over_Vs: sp.Expr


@lru_cache(maxsize=2)
def split_travelling_wave() -> SplitWave:
    """First integral, peak and amplitude constant of the split form (symbolic a, b, k).

    Examples
    --------
    >>> w = split_travelling_wave()
    >>> sp.simplify(w.X_max.subs(SYMBOLS["a"], 0))     # Nesterenko's arch
    2*k/(k + 1)
    """
    a, b, k, y = _a, _b, _k, _rho
    h = b * y**k + a * y
    h_y = sp.diff(h, y)
    s = sp.Symbol("s", positive=True)
    Q = sp.integrate(sp.expand((s - s**k) * h_y.subs(y, s)), (s, 0, y))
    Q = sp.expand(sp.simplify(Q))
    # Q / y^2 as a polynomial in X = y^(k-1)
    Xs = sp.Symbol("X_", positive=True)
    qx = sp.Integer(0)
    for term in sp.Add.make_args(sp.expand(Q)):
        coeff, expo = sp.Integer(1), sp.Integer(0)
        for base, e in sp.powsimp(term, force=True).as_powers_dict().items():
            if base == y:
                expo += e
            else:
                coeff *= base**e
        rel = sp.simplify((expo - 2) / (k - 1))
        if coeff.has(y) or rel not in (0, 1, 2):  # pragma: no cover
            raise RuntimeError(f"Q/y^2 is not a polynomial in y^(k-1): {term}")
        qx += coeff * Xs**rel
    poly = sp.Poly(qx, Xs)
    # the positive root for a >= 0, b > 0, k > 1: the one with + sqrt
    A2, A1, A0 = (poly.coeff_monomial(Xs**j) for j in (2, 1, 0))
    X_max = sp.simplify((-A1 - sp.sqrt(A1**2 - 4 * A2 * A0)) / (2 * A2))
    if sp.simplify(sp.expand(poly.as_expr().subs(Xs, X_max))) != 0:  # pragma: no cover
        raise RuntimeError("X_max is not a root of Q")
    B_over = sp.powsimp((k * X_max) ** (1 / (k - 1)))
    return SplitWave(Q, h_y, X_max, B_over)


# -- code generation -----------------------------------------------------------------------
#: Header of the generated numeric module.
HEADER = "Do not edit: generated by derivations/generate_twofield.py from lwa.symbolic.twofield"


def _in_nu(expr_nu_kappa: sp.Expr) -> sp.Expr:
    """Write an expression of nu and kappa**2 in nu alone (kappa**2 = 1 - nu)."""
    out = sp.expand(expr_nu_kappa).subs(_kap**2, 1 - _nu)
    if out.has(_kap):  # pragma: no cover - only kappa**2 enters (relabelling symmetry)
        raise RuntimeError(f"odd power of kappa in {expr_nu_kappa}")
    return sp.factor(sp.cancel(out))


def generated_expressions() -> dict:
    """The closed forms the numeric models need, as SymPy expressions.

    * ``a_<model>(nu)``, ``b_<model>(nu)``: the split of each model, in
      ``nu = 4 m1 m2/(m1 + m2)^2`` (computed from the masses, it is the same float for
      both labellings, so the models are invariant under relabelling to the last bit);
    * ``condition_pade(nu)``: ``l2`` of the acoustic branch (the Pade split has a
      homoclinic orbit where it is >= 0); ``l1(nu)`` (= the paper's I, beq7);
    * ``X_max, B_over_Vs, Q, h_y`` in ``(rho, a, b, k)`` (:class:`SplitWave`).
    """
    red = reduce_two_field(2)
    a_p, b_p = pade_split()
    br = acoustic_branch(2)
    wave = split_travelling_wave()
    return {
        "a_twofield": _in_nu(red.a2),
        "b_twofield": _in_nu(red.b2),
        "a_pade": _in_nu(a_p),
        "b_pade": _in_nu(b_p),
        "condition_pade": _in_nu(br.l_nu[2]),
        "l1": _in_nu(br.l_nu[1]),
        "X_max": wave.X_max,
        "B_over_Vs": wave.B_over_Vs,
        "Q": wave.Q,
        "h_y": wave.h_y,
    }


_ARGS = {
    "a_twofield": ("nu",),
    "b_twofield": ("nu",),
    "a_pade": ("nu",),
    "b_pade": ("nu",),
    "condition_pade": ("nu",),
    "l1": ("nu",),
    "X_max": ("a", "b", "k"),
    "B_over_Vs": ("a", "b", "k"),
    "Q": ("rho", "a", "b", "k"),
    "h_y": ("rho", "a", "b", "k"),
}


def render_module() -> str:
    """Python source of the numpy functions of :func:`generated_expressions`."""
    from sympy.printing.numpy import NumPyPrinter

    printer = NumPyPrinter({"fully_qualified_modules": True, "inline": True})
    exprs = generated_expressions()
    out = [
        f'"""{HEADER}.',
        "",
        "Numpy functions for the two-field models of the 1:1 dimer (lwa.models.twofield);",
        "nu = 4 m1 m2/(m1 + m2)^2, lengths in units of D (bead-centre spacing), the wave of",
        "(1 - a d^2) lambda y = (1 + b d^2) y^k at lambda = 1. Regenerate with",
        'derivations/generate_twofield.py."""',
        "",
        "import numpy",
        "",
        "EXPRESSIONS = {",
    ]
    for name, e in exprs.items():
        out.append(f"    {name!r}: {str(e)!r},")
    out.append("}")
    for name, e in exprs.items():
        args = ", ".join(_ARGS[name])
        out += [
            "",
            "",
            f"def {name}({args}):",
            f'    """{name}({args}) (see lwa.symbolic.twofield.generated_expressions)."""',
            f"    return {printer.doprint(e)}",
        ]
    out += ["", "", "FUNCTIONS = {" + ", ".join(f"{n!r}: {n}" for n in exprs) + "}", ""]
    return "\n".join(out)
