"""Travelling-wave reduction of the PDE eq4 and its arch solution (paper beq8-eq6).

The steps of the paper, each carried out by SymPy rather than transcribed:

1. ``u = u(xi)``, ``xi = x - V_s tau``, ``v = u_xi``: eq4 becomes the third-order ODE
   ``V_s^2 v' = v^(k-1) v' + G v^(k-3) v'^3 + H v^(k-2) v' v'' + I v^(k-1) v'''``.
2. ``v = z^p`` with p chosen so that the ``z'^3`` terms cancel: a quadratic in p with two
   roots p1, p2 (beq8), which may be complex.
3. An integrating factor ``z^a`` makes the ODE exact (beq9a); integrating once with zero
   constants (homogeneous Dirichlet conditions far from the wave) gives
   ``z'' = mu z^eta - sigma z`` (eq5).
4. ``z = C cos^s(beta xi)`` solves eq5; ``v = z^p = B cos^(2/(k-1))(beta xi)`` (eq6).

Quantities that depend on the root (a, mu, sigma, s, ...) are returned as expressions in
the symbol ``p``; beta and ``B / V_s^(2/(k-1))`` are reduced modulo the quadratic of
step 2, which proves they are the same for both roots and yields their short forms

    beta = (k - 1) / (2 sqrt(G + H + I)),
    B**(k-1) = 2 (G + H + I) V_s^2 / (2 (G + H + I) - (k - 1) (H + (4 - k) I)).

The steps run in polynomial arithmetic (the chain rule on ``z^(p-n) P_n`` over
``QQ[p, G, H, I, V_s(, k)]``, the reductions modulo the quadratic by pseudo-remainders),
and the results are written by targeted rewrites (content, sign and collection in H and
I) in the forms ``simplify`` gives them; the substituted fields are tidied by
``factor(cancel(...))`` computed over ``QQ(symbols)``.
:func:`reduce_travelling_wave_reference` is the same reduction by expression rewriting
(``simplify`` at every step); tests/symbolic/test_engine.py checks that both give the same
expression trees.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp
from sympy import QQ
from sympy.polys.polyutils import _sort_gens
from sympy.polys.rings import ring

from ..errors import NoSolitaryWave
from .consistency import factored

__all__ = [
    "TravellingWave",
    "reduce_travelling_wave",
    "reduce_travelling_wave_reference",
    "wave_field",
    "arch_ode_residual",
    "NoSolitaryWave",
]


_p = sp.Symbol("p")
_xi = sp.Symbol("xi", real=True)
_Vs = sp.Symbol("V_s", positive=True)


@dataclass(frozen=True)
class TravellingWave:
    """Closed forms of the travelling-wave reduction (paper beq8-eq6).

    Attributes
    ----------
    p1, p2 : sympy.Expr
        The roots of ``(G+H+I) p^2 - (H+3I) p + 2I = 0`` (beq8), '+' root first.
    a, mu, eta, sigma, s : sympy.Expr
        As functions of the symbol ``p`` (beq9a, eq5, eq6).
    beta : sympy.Expr
        Wavenumber of the arch, the same for both roots (eq6); width ``pi / beta``.
    B : sympy.Expr
        Amplitude of ``v = u_x`` in terms of ``V_s`` (eq6), the same for both roots.
    B_over_Vs : sympy.Expr
        ``B / V_s^(2/(k-1))``.
    beta_of_p, B_of_p : sympy.Expr
        The unreduced forms in terms of ``p``, as the paper writes them.
    condition_beta, condition_B : sympy.Expr
        Expressions that must be positive for a real arch: ``G + H + I`` and
        ``2(G+H+I) - (k-1)(H + (4-k) I)``.
    """

    k: sp.Expr
    G: sp.Expr
    H: sp.Expr
    I: sp.Expr
    p1: sp.Expr
    p2: sp.Expr
    a: sp.Expr
    mu: sp.Expr
    eta: sp.Expr
    sigma: sp.Expr
    s: sp.Expr
    beta: sp.Expr
    B: sp.Expr
    B_over_Vs: sp.Expr
    beta_of_p: sp.Expr
    B_of_p: sp.Expr
    condition_beta: sp.Expr
    condition_B: sp.Expr

    def at_root(self, which: int = 1) -> dict:
        """a, mu, eta, sigma, s evaluated on root p1 (``which=1``) or p2 (``which=2``)."""
        root = self.p1 if which == 1 else self.p2
        return {
            name: sp.simplify(getattr(self, name).subs(_p, root))
            for name in ("a", "mu", "eta", "sigma", "s")
        } | {"p": root}

    def profile(self) -> sp.Expr:
        """``v(xi) = B cos^(2/(k-1))(beta xi)`` (eq6)."""
        return self.B * sp.cos(self.beta * _xi) ** (2 / (self.k - 1))


def _reduce_mod(expr: sp.Expr, quad: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """Reduce a rational function of p modulo ``quad(p) = 0``.

    Returns the root-independent value and the obstruction ``n0 d1 - n1 d0`` (zero when
    the value is the same on both roots).
    """
    num, den = sp.fraction(sp.together(expr))
    n = sp.Poly(sp.rem(sp.expand(num), quad, _p), _p)
    d = sp.Poly(sp.rem(sp.expand(den), quad, _p), _p)
    n1, n0 = n.coeff_monomial(_p), n.coeff_monomial(1)
    d1, d0 = d.coeff_monomial(_p), d.coeff_monomial(1)
    obstruction = sp.simplify(n0 * d1 - n1 * d0)
    value = n1 / d1 if d1 != 0 else n0 / d0
    return sp.factor(sp.cancel(value)), obstruction


def _split_power(term: sp.Expr, z: sp.Symbol) -> tuple[sp.Expr, sp.Expr]:
    """Write a product as ``coeff * z**exponent`` (exponent symbolic)."""
    expo = sp.Integer(0)
    coeff = sp.Integer(1)
    term = sp.powsimp(sp.powdenest(sp.expand_power_base(term, force=True), force=True), force=True)
    for base, e in term.as_powers_dict().items():
        if base == z:
            expo += e
        else:
            coeff *= base**e
    return coeff, sp.expand(expo)


def reduce_travelling_wave(G, H, I, k, *, tidy: bool = True) -> TravellingWave:
    """Carry out the travelling-wave reduction of eq4 for given G, H, I and k.

    The reduction is derived once per k with G, H, I as free symbols (memoised) and the
    given coefficients are substituted into its results.

    Parameters
    ----------
    G, H, I : sympy.Expr
        Coefficients of eq4 (any expressions, e.g. from :func:`lwa.symbolic.pde.reduce_pde`
        or plain symbols).
    k : sympy.Expr
        Contact exponent.
    tidy : bool, default True
        Factor the bases of the unreduced p-forms ``beta_of_p`` and ``B_of_p``; with
        False they are plain substitutions (same values, faster for large G, H, I).

    Returns
    -------
    TravellingWave

    Examples
    --------
    >>> import sympy as sp
    >>> G, H, I, k = sp.symbols("G H I k", positive=True)
    >>> tw = reduce_travelling_wave(G, H, I, k)
    >>> sp.simplify(tw.beta - (k - 1) / (2 * sp.sqrt(G + H + I)))
    0
    """
    return _reduce_memo(*_exprs(G=G, H=H, I=I, k=k), bool(tidy), False)


def reduce_travelling_wave_reference(G, H, I, k, *, tidy: bool = True) -> TravellingWave:
    """:func:`reduce_travelling_wave` by expression rewriting (the reference route).

    The derivation with ``simplify`` at every step and the substituted fields tidied with
    ``factor(cancel(...))`` on expressions. Slower (about 5x at the paper's G, H, I);
    kept so that the two implementations can be compared (``tests/symbolic/test_engine.py``)
    and timed (``benchmarks/bench_symbolic.py``). Same parameters and result.
    """
    return _reduce_memo(*_exprs(G=G, H=H, I=I, k=k), bool(tidy), True)


def _exprs(**values) -> list:
    """The values as SymPy expressions; text is refused (it is never sympified)."""
    out = []
    for name, v in values.items():
        if isinstance(v, (str, bytes)):
            raise TypeError(f"{name}={v!r}: give a number or a SymPy expression, not text")
        out.append(sp.sympify(v, strict=True))
    return out


@lru_cache(maxsize=64)
def _reduce_memo(G, H, I, k, tidy: bool, reference: bool) -> TravellingWave:
    # memoised: derivations of every order >= 4 share G, H, I (and so the wave)
    generic = (_reduce_generic_reference if reference else _reduce_generic)(k)
    rep = {_G: G, _H: H, _I: I}
    if all(a == b for a, b in rep.items()):
        return generic
    values = {}
    roots = None
    for name in TravellingWave.__dataclass_fields__:
        if name in ("p1", "p2"):
            if roots is None:
                roots = (_roots_reference if reference else _roots)(G, H, I)
            values[name] = roots[0 if name == "p1" else 1]
        else:
            values[name] = _wave_field(name, G, H, I, k, tidy, reference)
    return TravellingWave(**values)


_G, _H, _I = sp.symbols("G H I", positive=True)


def wave_field(name: str, G, H, I, k, *, tidy: bool = True) -> sp.Expr:
    """One field of :func:`reduce_travelling_wave` (the same expression), alone.

    Examples
    --------
    >>> import sympy as sp
    >>> G, H, I = sp.Rational(-1, 96), sp.Rational(1, 12), sp.Rational(1, 12)  # monomer
    >>> wave_field("beta", G, H, I, sp.Rational(3, 2))
    sqrt(10)/5
    """
    if name not in TravellingWave.__dataclass_fields__:
        raise ValueError(f"name={name!r}: not a field of TravellingWave")
    return _wave_field(name, G, H, I, k, tidy, False)


def _wave_field(name: str, G, H, I, k, tidy: bool, reference: bool) -> sp.Expr:
    generic = (_reduce_generic_reference if reference else _reduce_generic)(k)
    tidied = _factor_cancel_reference if reference else _factor_cancel
    rep = {_G: G, _H: H, _I: I}
    val = getattr(generic, name)
    if name == "k":
        return val
    if name in ("G", "H", "I"):
        return rep[val]
    if name in ("p1", "p2"):
        return (_roots_reference if reference else _roots)(G, H, I)[0 if name == "p1" else 1]
    if name in ("beta_of_p", "B_of_p") and not tidy:
        return val.subs(rep)
    if name in ("B", "B_over_Vs", "beta_of_p", "B_of_p"):
        # (ratio)**(exponent): tidy the ratio, keep the power
        return val.subs(rep).replace(
            lambda e: e.is_Pow and not e.exp.is_Integer,
            lambda e: sp.Pow(tidied(e.base), e.exp),
        )
    return tidied(val.subs(rep))


def _factor_cancel_reference(expr: sp.Expr) -> sp.Expr:
    return sp.factor(sp.cancel(expr))


def _is_rational_function(expr: sp.Expr) -> bool:
    """Built of symbols and rational numbers by +, * and integer powers only."""
    if expr.is_Symbol or expr.is_Rational:
        return True
    if expr.is_Pow:
        return expr.exp.is_Integer and _is_rational_function(expr.base)
    if expr.is_Add or expr.is_Mul:
        return all(_is_rational_function(a) for a in expr.args)
    return False


def _factor_cancel(expr: sp.Expr) -> sp.Expr:
    """``sympy.factor(sympy.cancel(expr))``, the same tree; for a rational function of
    its symbols computed in polynomial arithmetic over QQ(symbols) (the generators in
    SymPy's default order, :func:`lwa.symbolic.consistency.factored`)."""
    if expr.is_number or not _is_rational_function(expr):
        return _factor_cancel_reference(expr)
    field = QQ.frac_field(*_sort_gens(expr.free_symbols))
    return factored(field.field.from_expr(expr))


def _roots(G, H, I, reference: bool = False):
    """Roots of the quadratic of beq8 for given G, H, I, written over a common
    denominator (which cancels) so that the radicand is a polynomial. ``reference``:
    the rational parts tidied by ``factor(cancel(...))`` on expressions (the same
    trees)."""
    tidied = _factor_cancel_reference if reference else _factor_cancel
    a2, a1, a0 = (sp.together(sp.cancel(e)) for e in (G + H + I, H + 3 * I, 2 * I))
    common = sp.lcm(*(sp.fraction(e)[1] for e in (a2, a1, a0)))
    n2, n1, n0 = (tidied(e * common) for e in (a2, a1, a0))
    radicand = n1**2 - 4 * n2 * n0
    radicand = sp.factor(sp.expand(radicand)) if reference else tidied(radicand)
    root = sp.sqrt(radicand)
    return tuple(sp.factor(n1 + sign * root) / (2 * n2) for sign in (1, -1))


def _roots_reference(G, H, I):
    return _roots(G, H, I, reference=True)


def _linear_HI(den: sp.Expr, flip: str) -> sp.Expr:
    """A polynomial ``den`` linear in H and I (no other term) as ``H*cH + I*cI``.

    The rational content of ``cI`` stands in front of ``I``. With ``flip="sign"`` the
    I-term is written ``-I*(-cI)`` when ``cI`` has a leading minus sign; with
    ``flip="ops"`` the form is the first with the fewest operations
    (:func:`sympy.count_ops`) of: that, ``den`` expanded, and the flipped form. These are
    the forms ``simplify`` chooses in :func:`_reduce_generic_reference`
    (tests/symbolic/test_engine.py compares the two routes).
    """
    poly = sp.Poly(den, _H, _I)
    if set(poly.monoms()) - {(1, 0), (0, 1)}:  # pragma: no cover
        raise RuntimeError(f"expected a form linear in H and I, got {den}")
    cH, cI = poly.coeff_monomial(_H), poly.coeff_monomial(_I)

    def term(sign, c):  # sign * I * c with the rational content of c in front
        con, prim = c.as_content_primitive()
        return sp.Mul(sign * con, _I, prim)

    natural = _H * cH + term(1, cI)
    if flip == "sign":
        return _H * cH + term(-1, -cI) if cI.could_extract_minus_sign() else natural
    # the first of the fewest operations among: natural, expanded, flipped
    candidates = [natural, sp.expand(natural)]
    if cI.could_extract_minus_sign():
        candidates.append(_H * cH + term(-1, -cI))
    return min(candidates, key=sp.count_ops)


def _ratio_HI(value: sp.Expr, flip: str) -> tuple[sp.Expr, sp.Expr]:
    """``value = num / den`` (cancelled) with ``den`` linear in H and I: ``(num, den)``,
    the denominator written by :func:`_linear_HI`."""
    num, den = sp.fraction(sp.cancel(value))
    if sp.Poly(den, _H).LC().could_extract_minus_sign():
        num, den = -num, sp.expand(-den)
    return num, _linear_HI(den, flip)


def _root_value(num, den, quad, p) -> sp.Expr:
    """The value of ``num / den`` (polynomials of a ring with generator ``p``) on a root
    of ``quad``, shown to be the same on both roots (ring form of :func:`_reduce_mod`).

    With ``L`` the leading coefficient of ``quad`` in p, ``prem(f) = L^e_f (f mod quad)``
    (``e_f = deg_p f - 1``); for ``f mod quad = f1 p + f0`` the value on a root is
    ``n1 / d1`` (``n0 / d0`` when ``d1 = 0``) and it is root-independent iff
    ``n0 d1 - n1 d0 = 0``.
    """
    i = p.ring.gens.index(p)
    lead = quad.coeff_wrt(p, 2)

    def reduce(f):
        e = max(f.degree(i) - 1, 0)
        r = f.prem(quad, p) if f.degree(i) >= 2 else f
        return r.coeff_wrt(p, 1), r.coeff_wrt(p, 0), e

    n1, n0, en = reduce(num)
    d1, d0, ed = reduce(den)
    if n0 * d1 - n1 * d0:  # pragma: no cover
        raise RuntimeError("beta or B depends on the root p")
    top, bottom = (n1, d1) if d1 else (n0, d0)
    if ed >= en:
        top *= lead ** (ed - en)
    else:
        bottom *= lead ** (en - ed)
    return _factor_cancel(top.as_expr() / bottom.as_expr())


@lru_cache(maxsize=32)
def _reduce_generic(k) -> TravellingWave:
    """The reduction with G, H, I free symbols (the derivation proper).

    Polynomial arithmetic over ``QQ[p, G, H, I, V_s(, k)]`` with targeted rewrites of
    the results; the same expressions as :func:`_reduce_generic_reference` (expression
    rewriting with ``simplify``), which tests/symbolic/test_engine.py compares it with.
    """
    G, H, I = _G, _H, _I
    gens = [_p, G, H, I, _Vs] + ([k] if not k.is_number else [])
    R = ring(gens + list(sp.symbols("z0 z1 z2 z3", positive=True)), QQ)[0]
    pr, Gr, Hr, Ir, Vr = R.gens[:5]
    kr = R.gens[5] if len(gens) == 6 else R(sp.Rational(k))
    z0, z1, z2, z3 = R.gens[-4:]
    zs = (z0, z1, z2, z3)
    # Steps 1-2: v = z^p. The n-th derivative of v is z^(p-n) P_n(z, z', z'', z''') with
    # P_0 = 1 and, by the chain rule, d/dxi [z^(p-n) P] = z^(p-n-1) [(p - n) z' P + z P']
    # where P' = sum_j dP/dz_j z_(j+1).
    P = [R.one]
    for n in range(3):
        dP = sum((P[n].diff(zs[j]) * zs[j + 1] for j in range(3)), R.zero)
        P.append((pr - n) * z1 * P[n] + z0 * dP)
    # v^(k-1) v' + G v^(k-3) v'^3 + H v^(k-2) v' v'' + I v^(k-1) v''' = z^(kp-3) Q
    Q = z0**2 * P[1] + Gr * P[1] ** 3 + Hr * P[1] * P[2] + Ir * P[3]
    # z1**3 sits at z^(kp-3); z1*z2 at z^(kp-2); z3 and z1 at z^(kp-1)
    slots = {(0, 3, 0, 0): 0, (1, 1, 1, 0): 1, (2, 0, 0, 1): 2, (2, 1, 0, 0): 3}
    nz = len(gens)
    c = [R.zero] * 4
    for monom, coeff in Q.terms():
        slot = slots.get(monom[nz:])
        if slot is None:  # pragma: no cover
            raise RuntimeError(f"unexpected term of the ODE: {monom}")
        c[slot] += R({monom[:nz] + (0, 0, 0, 0): coeff})
    c_cube, c_12, c_3, c_1 = c
    quad_r, rest = c_cube.div(pr)
    if rest:  # pragma: no cover
        raise RuntimeError("the z'^3 coefficient is not p times a quadratic in p")
    quad = quad_r.as_expr()
    p1, p2 = _p_roots(quad)
    # Step 3: the integrating factor z^a makes z^a (c_3 z^(kp-1) z''' + c_12 z^(kp-2) z' z'')
    # the derivative of c_3 z^(kp-1+a) z'' iff c_3 (kp - 1 + a) = c_12. Integrating once
    # (constants zero),  V^2 p z^(p+a)/(p+a) = c_1 z^(kp+a)/(kp+a) + c_3 z^(kp-1+a) z'',
    # and dividing by c_3 z^(kp-1+a): z'' = mu z^eta - sigma z with eta = p - kp + 1,
    #   mu = V^2 p / ((p + a) c_3) = V^2 p / (c_12 + (p - kp + 1) c_3),
    #   sigma = c_1 / ((kp + a) c_3) = c_1 / (c_12 + c_3).
    c12e, c3e = c_12.as_expr(), c_3.as_expr()
    a = sp.expand(c12e / c3e - k * _p + 1)
    eta = sp.expand(_p + a - (k * _p - 1 + a))
    mu_num_r = Vr**2 * pr
    mu_den_r = c_12 + (pr - kr * pr + 1) * c_3
    sigma_den_r = c_12 + c_3
    mu_num, mu_den = _ratio_HI(mu_num_r.as_expr() / mu_den_r.as_expr(), "ops")
    mu = mu_num / mu_den
    sigma_num, X = _ratio_HI(c_1.as_expr() / sigma_den_r.as_expr(), "ops")
    sigma = sigma_num / X
    # Step 4: z = C cos^s(beta xi): z'' = C s (s - 1) beta^2 c^(s-2) - C s^2 beta^2 c^s
    # (c = cos(beta xi), _cos_power_second_derivative); matching z'' = mu z^eta - sigma z:
    # c^s: beta^2 = sigma / s^2; c^(s-2): s eta = s - 2 and C^(1-eta) = mu / (s (s-1) beta^2).
    d2 = _cos_power_second_derivative()
    s_, b_ = sp.symbols("s beta")
    if d2 != {0: -(s_**2) * b_**2, -2: s_ * (s_ - 1) * b_**2}:  # pragma: no cover
        raise RuntimeError(f"unexpected second derivative of cos^s: {d2}")
    s = 2 / sp.factor(1 - eta)
    beta_p = sp.sqrt(sigma / s**2)
    # mu / (s (s - 1) beta^2) = mu s / ((s - 1) sigma), s / (s - 1) = 2 / (2 - 2/s)
    if mu_den.could_extract_minus_sign():
        Y, X_sign = -mu_den, X
    else:
        Y, X_sign = _linear_HI(sp.expand(mu_den), "sign"), -X
    Bk1 = _content(2 * mu_num * X_sign / (Y * (2 / s - 2)))
    C_val = Bk1 ** (1 / (1 - eta))
    B_p = sp.powsimp(C_val**_p, force=True)
    # root-independent reductions modulo quad
    one_minus_eta_r = kr * pr - pr
    beta_sq = _root_value(c_1 * one_minus_eta_r**2, 4 * sigma_den_r, quad_r, pr)
    Bk1_val = _root_value(
        2 * mu_num_r * sigma_den_r, mu_den_r * (2 - one_minus_eta_r) * c_1, quad_r, pr
    )
    B_over = _factor_cancel(Bk1_val / _Vs**2) ** (1 / (k - 1))
    return _wave(
        k, (G, H, I), (p1, p2, a, mu, eta, sigma, s), beta_sq, Bk1_val, B_over, beta_p, B_p
    )


def _p_roots(quad):
    """The two roots ``(mid +- sqrt(disc)) / (2 lead)`` of the quadratic ``quad`` in p
    (both routes print them in this form)."""
    disc = sp.discriminant(quad, _p)
    if sp.degree(quad, _p) != 2 or disc == 0:  # pragma: no cover
        raise RuntimeError(f"expected two distinct roots for p of {quad}")
    lead = sp.Poly(quad, _p).LC()
    mid = -sp.Poly(quad, _p).coeff_monomial(_p)
    return (mid + sp.sqrt(disc)) / (2 * lead), (mid - sp.sqrt(disc)) / (2 * lead)


def _wave(k, GHI, params, beta_sq, Bk1_val, B_over, beta_p, B_p) -> TravellingWave:
    """The :class:`TravellingWave` of both routes from their reduced values: beta from
    beta^2, B from B^(k-1), the conditions (G + H + I and the denominator of
    B^(k-1) / V_s^2, with the sign of its numerator when that is a number)."""
    G, H, I = GHI
    p1, p2, a, mu, eta, sigma, s = params
    beta = sp.sqrt(beta_sq).subs(sp.Abs(k - 1), k - 1)  # k > 1
    B = sp.powsimp(Bk1_val ** (1 / (k - 1)), force=True)
    cond_beta = sp.factor(G + H + I)
    num, den = sp.fraction(sp.together(Bk1_val / _Vs**2))
    cond_B = sp.factor(sp.expand(den * sp.sign(num) if num.is_number else den))
    return TravellingWave(
        k=k,
        G=G,
        H=H,
        I=I,
        p1=p1,
        p2=p2,
        a=a,
        mu=mu,
        eta=eta,
        sigma=sigma,
        s=s,
        beta=sp.factor(beta),
        B=B,
        B_over_Vs=B_over,
        beta_of_p=beta_p,
        B_of_p=B_p,
        condition_beta=cond_beta,
        condition_B=cond_B,
    )


@lru_cache(maxsize=1)
def _cos_power_second_derivative() -> dict:
    """``d^2/dxi^2 cos^s(beta xi) = sum_j coeff_j cos^(s+j)(beta xi)`` as ``{j: coeff_j}``.

    With ``c = cos(beta xi)`` and ``sn = sin(beta xi)``: ``d/dxi c^(s+j) sn^q =
    -(s+j) beta c^(s+j-1) sn^(q+1) + q beta c^(s+j+1) sn^(q-1)``, then ``sn^2 = 1 - c^2``.
    """
    s, beta = sp.symbols("s beta")
    R = ring([s, beta], QQ)[0]
    sr, br = R.gens

    def d(terms):  # {(j, q): coefficient}: coefficient c^(s+j) sn^q
        out: dict = {}
        for (j, q), c in terms.items():
            for key, f in (((j - 1, q + 1), -(sr + j) * br), ((j + 1, q - 1), q * br)):
                if key[1] >= 0 and f:
                    out[key] = out.get(key, R.zero) + c * f
        return out

    second = d(d({(0, 0): R.one}))
    reduced: dict = {}
    for (j, q), c in second.items():
        if q == 2:  # sn^2 = 1 - c^2
            reduced[j] = reduced.get(j, R.zero) + c
            reduced[j + 2] = reduced.get(j + 2, R.zero) - c
        elif q == 0:
            reduced[j] = reduced.get(j, R.zero) + c
        else:  # pragma: no cover
            raise RuntimeError(f"odd power of sin in the second derivative: {q}")
    return {j: sp.factor(c.as_expr()) for j, c in reduced.items() if c}


def _content(expr: sp.Expr) -> sp.Expr:
    """``expr`` with the rational contents of its sums pulled out."""
    return sp.Mul(*expr.as_content_primitive())


@lru_cache(maxsize=32)
def _reduce_generic_reference(k) -> TravellingWave:
    """:func:`_reduce_generic` by expression rewriting (``simplify``; the reference
    route): the same expressions, 10-20 times slower."""
    G, H, I = _G, _H, _I
    # Step 1-2: v = z^p in the ODE; z and its derivatives as plain symbols
    z0, z1, z2, z3 = sp.symbols("z0 z1 z2 z3", positive=True)
    v = z0**_p
    v1 = _p * z0 ** (_p - 1) * z1
    v2 = _p * z0 ** (_p - 1) * z2 + _p * (_p - 1) * z0 ** (_p - 2) * z1**2
    v3 = (
        _p * z0 ** (_p - 1) * z3
        + 3 * _p * (_p - 1) * z0 ** (_p - 2) * z1 * z2
        + _p * (_p - 1) * (_p - 2) * z0 ** (_p - 3) * z1**3
    )
    # the chain rule above is checked against SymPy's own differentiation:
    zf = sp.Function("z")(_xi)
    vf = zf**_p
    derivs = {zf.diff(_xi, 3): z3, zf.diff(_xi, 2): z2, zf.diff(_xi): z1}

    def _sub(e):
        for d, s in derivs.items():
            e = e.subs(d, s)
        return e.subs(zf, z0)

    for mine, ref in ((v1, vf.diff(_xi)), (v2, vf.diff(_xi, 2)), (v3, vf.diff(_xi, 3))):
        if sp.expand(sp.powsimp(sp.expand(mine - _sub(ref)), force=True)) != 0:  # pragma: no cover
            raise RuntimeError("chain rule mismatch")
    rhs = v ** (k - 1) * v1 + G * v ** (k - 3) * v1**3 + H * v ** (k - 2) * v1 * v2
    rhs += I * v ** (k - 1) * v3
    # every term of rhs is z0^(kp - 3 + j) times a monomial in z1, z2, z3: split it
    by_exponent: dict = {}
    for term in sp.Add.make_args(sp.expand(rhs)):
        coeff, expo = _split_power(term, z0)
        rel = sp.simplify(expo - (k * _p - 3))
        by_exponent[rel] = by_exponent.get(rel, 0) + coeff
    # z1**3 sits at z^(kp-3); z1*z2 at z^(kp-2); z3 and z1 at z^(kp-1)
    if set(by_exponent) - {0, 1, 2}:  # pragma: no cover
        raise RuntimeError(f"unexpected powers of z: {set(by_exponent)}")
    poly3 = sp.Poly(by_exponent.get(0, 0), z1, z2, z3)
    poly2 = sp.Poly(by_exponent.get(1, 0), z1, z2, z3)
    poly1 = sp.Poly(by_exponent.get(2, 0), z1, z2, z3)
    c_cube = sp.factor(poly3.coeff_monomial(z1**3))  # = p * quad(p)
    c_12 = sp.factor(poly2.coeff_monomial(z1 * z2))
    c_3 = sp.factor(poly1.coeff_monomial(z3))
    c_1 = sp.factor(poly1.coeff_monomial(z1))
    quad = sp.expand(sp.cancel(c_cube / _p))
    p1, p2 = _p_roots(quad)
    # Step 3: integrating factor z^a: z^a (c_3 z^(kp-1) z''' + c_12 z^(kp-2) z' z'') is
    # d/dxi [c_3 z^(kp-1+a) z''] iff c_3 (kp - 1 + a) = c_12
    a_sym = sp.Symbol("a")
    a = sp.simplify(sp.solve(sp.Eq(c_3 * (k * _p - 1 + a_sym), c_12), a_sym)[0])
    # lhs V^2 p z^(p-1) z' ; integrate everything times z^a once, constants zero:
    #   V^2 p z^(p+a)/(p+a) = c_1 z^(kp+a)/(kp+a) + c_3 z^(kp-1+a) z''
    integrated_lhs = _Vs**2 * _p * z0 ** (_p + a) / (_p + a)
    integrated_rhs = c_1 * z0 ** (k * _p + a) / (k * _p + a) + c_3 * z0 ** (k * _p - 1 + a) * z2
    # check exactness: d/dxi of the integrated equation equals z^a times the ODE
    zfun = sp.Function("z")(_xi)

    def as_fun(e):
        return e.subs({z2: zfun.diff(_xi, 2)}).subs(z0, zfun)

    ode_times_za = _Vs**2 * _p * zfun ** (_p - 1 + a) * zfun.diff(_xi) - zfun**a * (
        c_1 * zfun ** (k * _p - 1) * zfun.diff(_xi)
        + c_12 * zfun ** (k * _p - 2) * zfun.diff(_xi) * zfun.diff(_xi, 2)
        + c_3 * zfun ** (k * _p - 1) * zfun.diff(_xi, 3)
    )
    exact = sp.diff(as_fun(integrated_lhs - integrated_rhs), _xi) - ode_times_za
    if sp.simplify(sp.powsimp(sp.expand(exact), force=True)) != 0:  # pragma: no cover
        raise RuntimeError("integrating factor does not make the ODE exact")
    # solve the integrated equation (linear in z'') for z'' = mu z^eta - sigma z
    denom = c_3 * z0 ** (k * _p - 1 + a)
    mu, eta = _split_power(integrated_lhs / denom, z0)
    minus_sigma, one = _split_power(
        -(integrated_rhs - c_3 * z0 ** (k * _p - 1 + a) * z2) / denom, z0
    )
    if sp.simplify(one - 1) != 0:  # pragma: no cover
        raise RuntimeError("the linear term of eq5 is not proportional to z")
    mu, eta, sigma = sp.simplify(mu), sp.simplify(eta), sp.simplify(-minus_sigma)
    # Step 4: z = C cos^s(beta xi) in z'' = mu z^eta - sigma z
    C, s_sym, bet = sp.symbols("C s beta", positive=True)
    c = sp.Symbol("c", positive=True)  # stands for cos(beta xi)
    ztrial = C * sp.cos(bet * _xi) ** s_sym
    lhs = sp.diff(ztrial, _xi, 2)
    lhs = sp.expand(lhs.subs(sp.sin(bet * _xi) ** 2, 1 - sp.cos(bet * _xi) ** 2))
    lhs = sp.expand(lhs.subs(sp.cos(bet * _xi), c))
    # lhs = C s (s-1) beta^2 c^(s-2) - C s^2 beta^2 c^s; match c^s and c^(s-2)
    coef_s = sp.simplify(sp.expand(sp.powsimp(lhs / c**s_sym, force=True)).coeff(c, 0))
    s = sp.simplify(2 / (1 - eta))  # from s*eta = s - 2
    beta_p = sp.sqrt(sp.simplify(sigma / s**2))  # from coef_s = -sigma C
    if sp.simplify(coef_s.subs({bet: beta_p, s_sym: s}) + sigma * C) != 0:  # pragma: no cover
        raise RuntimeError("cos^s coefficient mismatch")
    lhs_sm2 = sp.expand(lhs - coef_s * c**s_sym)
    coef_sm2 = sp.simplify(lhs_sm2 / c ** (s_sym - 2))
    C_val = (sp.simplify(mu / (coef_sm2 / C).subs({bet: beta_p, s_sym: s}))) ** (1 / (1 - eta))
    B_p = sp.powsimp(C_val**_p, force=True)
    # root-independent reductions
    beta_sq, obstruction_beta = _reduce_mod(beta_p**2, quad)
    Bk1 = sp.simplify(mu / ((coef_sm2 / C).subs({bet: beta_p, s_sym: s})))
    Bk1_val, obstruction_B = _reduce_mod(Bk1, quad)
    if obstruction_beta != 0 or obstruction_B != 0:  # pragma: no cover
        raise RuntimeError("beta or B depends on the root p")
    B_over = sp.simplify(Bk1_val / _Vs**2) ** (1 / (k - 1))
    return _wave(
        k, (G, H, I), (p1, p2, a, mu, eta, sigma, s), beta_sq, Bk1_val, B_over, beta_p, B_p
    )


def arch_ode_residual(G, H, I, k, beta, B, Vs, xi) -> sp.Expr:
    """Residual of the travelling-wave ODE of eq4 for ``v = B cos^(2/(k-1))(beta xi)``.

    ``V_s^2 v' - [v^(k-1) v' + G v^(k-3) v'^3 + H v^(k-2) v' v'' + I v^(k-1) v''']``.
    For a symbolic ``xi`` the result is a polynomial in the symbols ``c = cos(beta xi)``
    and ``sn = sin(beta xi)`` (to be reduced with ``sn^2 = 1 - c^2``); for a number ``xi`` the
    derivatives of ``cos^m`` are written out in closed form and evaluated with mpmath.
    """
    m = 2 / (k - 1)
    if isinstance(xi, sp.Basic) and not xi.is_number:
        # xi symbolic: write c = cos(beta xi), sn = sin(beta xi) as symbols, so that
        # d/dxi c = -beta sn, d/dxi sn = beta c, and reduce with sn^2 = 1 - c^2.
        c = sp.Symbol("c", positive=True)
        sn = sp.Symbol("sn", positive=True)

        def d(e):
            return sp.expand(beta * (-sn * sp.diff(e, c) + c * sp.diff(e, sn)))

        v = B * c**m
        v1 = d(v)
        v2 = d(v1)
        v3 = d(v2)
        res = Vs**2 * v1 - (
            v ** (k - 1) * v1
            + G * v ** (k - 3) * v1**3
            + H * v ** (k - 2) * v1 * v2
            + I * v ** (k - 1) * v3
        )
        return sp.expand(sp.powsimp(sp.powdenest(sp.expand(res), force=True), force=True))
    import mpmath

    cc, ss = mpmath.cos(beta * xi), mpmath.sin(beta * xi)
    # d/dxi of c^j = -j beta c^(j-1) sn ; d/dxi sn = beta c
    v = B * cc**m
    v1 = -B * m * beta * cc ** (m - 1) * ss
    v2 = B * m * beta**2 * ((m - 1) * cc ** (m - 2) * ss**2 - cc**m)
    v3 = (
        B
        * m
        * beta**3
        * (
            -(m - 1) * (m - 2) * cc ** (m - 3) * ss**3
            + 2 * (m - 1) * cc ** (m - 1) * ss
            + m * cc ** (m - 1) * ss
        )
    )
    return Vs**2 * v1 - (
        v ** (k - 1) * v1
        + G * v ** (k - 3) * v1**3
        + H * v ** (k - 2) * v1 * v2
        + I * v ** (k - 1) * v3
    )
