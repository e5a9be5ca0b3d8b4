"""The steady shock of the dissipative long-wave PDE: its travelling-wave ODE and front.

The long-wave equation
----------------------
For a cell of N beads with equal contacts (non-dimensional chain: unit stiffness, mean
bead spacing D = 1, masses as given, M the mean bead mass) the long-wave PDE of a
closure is, in physical time t (:mod:`lwa.symbolic.damping`),

    u_tt = (k / M) (T_0 + T_2) + (C / M) u_x^a u_xt P_0,

with ``T_0 + T_2`` the elastic terms of the closure of :func:`lwa.symbolic.derive_cell`
at order 4 (the terms of eq4: ``u_x^(k-1) u_xx`` and G, H, I; the prefactor read from
the cell's rescaled time), ``C`` the law's coefficient (``gamma``, ``k tau``,
``alpha``) and ``P_0`` the leading dissipative term of
:func:`lwa.symbolic.derive_damping` (first order in the damping). ``P_2``, the
dissipative term of relative order D^2, is left out: near the transition g is of order
D (``g_c = 2 sqrt(I (1 - 1/k))``, I of order D^2), so ``P_2`` is of order D^3 beside
the D^2 kept (for the dashpot it is ``I u_4xt``, the ``g I lambda^3`` dropped by
:mod:`lwa.exact.shock`). The closure is the momentum sum over the cell (``sum``; for
the monomer the same as ``m1``): its right-hand side is an x-derivative (checked), so
the front can be integrated once and its far state is the Rankine-Hugoniot one.

The reduction
-------------
``u = U(xi)``, ``xi = x - c t``, ``v = U'``: ``u_x^(n) -> v^(n-1)``,
``d_x^n u_t -> -c v^(n)`` and ``u_tt -> c^2 v'``. Every term is then an exact
xi-derivative (checked: :func:`front_ode` finds the antiderivative by matching
coefficients and refuses a closure for which there is none); integrating once with the
state ahead (v = 0) gives

    M c^2 v = v^k + k Phi_2(v, v', v'') + M Phi_d(v, v'),

whose constant solution behind the front is ``M c^2 = r_f^(k-1)``: the Rankine-Hugoniot
state of :func:`lwa.exact.shock.shock_state`. In ``y = v / r_f``, with the law's
parameter set from g (``g = gamma_eff c / kappa``, ``gamma_eff = C r_f^a`` the law's
linearised damping, ``kappa = k r_f^(k-1)``), the front is scale-free:

    y - y^k = k Phi_2(y, y', y'') - k g d y^a' y'

(dashpot a' = 0, viscoelastic a' = k - 1, Hunt-Crossley a' = k; d = 1 for equal
contacts; the monomer's ``Phi_2 = (k-1) y^(k-2) y'^2 / 24 + y^(k-1) y'' / 12``; the
nonlinear term depends on which bead is the cell's first, the linear part does not:
docs/dissipation_theory.md).

Linearised about y = 1 (``y - 1 ~ exp(lambda xi)``) it is
``I lambda^2 - d g lambda + (1 - 1/k) = 0`` (:func:`longwave_linear`; I the cell's
dispersion, d = 1 for equal contacts), the long-wave criterion of
:mod:`lwa.exact.shock`.

The front
---------
The ODE is solved in ``s = xi_0 - xi`` (contacts behind the leading edge; s grows as a
contact's time signal does, ``s = c t + const``) from the leading edge to 1. At the
edge y -> 0 and the elastic terms vanish faster than the linear ones:

* when the law's damping is linear in the strain rate alone (dashpot, a' = 0) the
  balance ``y = k g d y_s`` gives an exponential precursor ``y ~ exp(s / (k g d))``;
* otherwise (a' > (k-1)/2: viscoelastic, Hunt-Crossley) the damping is weaker than the
  elastic terms there and the edge is the compact one of the arch,
  ``y ~ A s^(2/(k-1))``.

The integration starts on that behaviour at ``y = y_edge`` and runs with Radau to
``length`` contacts behind the arrival (y = 1/2). The front is measured with the
lattice front's definitions (:func:`lwa.measure.shock.measure_series`): the
half-oscillations of ``y - 1`` above a threshold, the 10-90 % width in contacts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..validate import check_count, check_k, check_positive

__all__ = [
    "FrontODE",
    "LongwaveLinear",
    "FrontProfile",
    "front_ode",
    "longwave_linear",
    "front_profile",
    "longwave_transition",
]

LAWS = ("dashpot", "viscoelastic", "hunt-crossley")


@dataclass(frozen=True)
class LongwaveLinear:
    """The long-wave front linearised behind the shock:
    ``dispersion lambda^2 - damping g lambda + (1 - 1/k) = 0``.

    Attributes
    ----------
    dispersion : float
        I, the coefficient of ``lambda^2`` (contacts^2; the cell's I of eq4).
    damping : float
        d, the coefficient of ``g lambda`` (1 for equal contacts).
    constant : float
        ``1 - 1/k``, as found in the linearisation (a check of the reduction).
    """

    dispersion: float
    damping: float
    constant: float

    def critical_g(self) -> float:
        """``2 sqrt(dispersion constant) / damping``: the node-focus boundary."""
        return 2.0 * math.sqrt(self.dispersion * self.constant) / self.damping

    def roots(self, g: float):
        """The two exponents at g (Re > 0), smallest real part first."""
        lam = np.roots([self.dispersion, -self.damping * g, self.constant]).astype(complex)
        return sorted(lam, key=lambda z: (z.real, z.imag))


@dataclass(frozen=True)
class FrontODE:
    """The travelling-wave ODE of the dissipative long-wave PDE (module docstring).

    Attributes
    ----------
    masses, k, law, closure
        The cell, exponent, damping law and closure.
    residual : sympy.Expr
        ``y - y^k - k Phi_2 + ...``: the integrated ODE in ``y``, ``y1 = dy/dxi``,
        ``y2``, the symbol ``g``; zero on a front.
    ypp : sympy.Expr
        The same solved for ``y2``.
    damping_power : sympy.Expr
        a', the power of y in the damping term ``y^a' y1``.
    linear : LongwaveLinear
        Its linearisation about y = 1.
    """

    masses: tuple
    k: float
    law: str
    closure: str
    residual: object
    ypp: object
    damping_power: object
    linear: LongwaveLinear

    @property
    def function(self):
        """``(f, df/dy, df/dy_s)`` of ``y_ss = f(y, y_s, g)`` in s = -xi (floats)."""
        return _lambdified(self.masses, self.k, self.law, self.closure)


def _exact_k(k):
    """``k`` as an exact rational ``p/q`` with ``q <= MAX_K_DENOMINATOR``: its decimal
    where that is such a ratio (1.25 = 5/4), else the nearest such ratio if it is the
    same double (4/3 from 1.3333333333333333); ValueError otherwise (the symbolic
    expansion's cost grows with q: 1.3333333333333333 as a 16-digit decimal did not
    finish in 5 minutes, 1.23456789 not in 2)."""
    import sympy as sp

    r = sp.Rational(repr(float(k)))
    if r.q > MAX_K_DENOMINATOR:
        r = r.limit_denominator(MAX_K_DENOMINATOR)
        if float(r) != float(k):
            raise ValueError(
                f"k={k!r} is not allowed for the long-wave front: give k as a ratio of "
                f"integers with a denominator up to {MAX_K_DENOMINATOR} (e.g. 4/3, 1.25)"
            )
    return r


#: Largest denominator of the exact rational k of the symbolic front equations.
MAX_K_DENOMINATOR = 1000
#: Largest ``length * samples`` of :func:`front_profile` (8 bytes a point, a few arrays).
MAX_PROFILE_POINTS = 1e7
#: Contacts from the leading edge within which :func:`front_profile` seeks y = 1/2.
EDGE_RANGE = 1e4


def _antiderivative(expr, v, ds):
    """Phi with ``d Phi / d xi = expr`` (``ds`` the symbols of v', v'', ...), by
    matching coefficients over the monomials of one derivative less; None if none."""
    import sympy as sp

    expr = sp.expand(expr)
    if expr == 0:
        return sp.Integer(0)
    groups = {}
    for term in sp.Add.make_args(expr):
        pw = term.as_powers_dict()
        weight = sum((i + 1) * pw.get(d, 0) for i, d in enumerate(ds))
        degree = sp.nsimplify(pw.get(v, 0) + sum(pw.get(d, 0) for d in ds))
        groups.setdefault((weight, degree), []).append(term)
    out = sp.Integer(0)
    for (weight, degree), terms in groups.items():
        if weight < 1:
            return None
        cands = []
        for parts in _partitions(int(weight) - 1, len(ds) - 1):
            mon = v ** (degree - sum(parts))
            for i, e in enumerate(parts):
                mon *= ds[i] ** e
            cands.append(mon)
        coef = sp.symbols(f"a0:{len(cands)}")
        phi = sum(c * m for c, m in zip(coef, cands))
        dphi = sp.diff(phi, v) * ds[0] + sum(
            sp.diff(phi, ds[i]) * ds[i + 1] for i in range(len(ds) - 1)
        )
        diff = sp.expand((dphi - sp.Add(*terms)) / v ** (degree - int(weight)))
        eqs = sp.Poly(diff, *ds).coeffs()
        sol = sp.solve(eqs, coef, dict=True)
        if not sol:
            return None
        out += phi.subs(sol[0]).subs({c: 0 for c in coef})
    return out


def _partitions(n, kinds):
    """Exponents (e_1..e_kinds) with sum_i i e_i = n."""
    if kinds == 0:
        return [()] if n == 0 else []
    out = []
    for e in range(n // kinds + 1):
        for rest in _partitions(n - kinds * e, kinds - 1):
            out.append(rest + (e,))
    return out


@lru_cache(maxsize=32)
def _front_ode(masses, k, law, closure):
    import sympy as sp

    from ..symbolic import derive_cell
    from ..symbolic.damping import derive_damping

    kk = _exact_k(k)
    cell = derive_cell(list(masses), k=kk, closure=closure)
    damp = derive_damping(list(masses), k=kk, law=law, closures=[closure])
    D, t = sp.Symbol("D", positive=True), sp.Symbol("t", positive=True)
    c, r = sp.symbols("c r", positive=True)
    v, y, g = sp.symbols("v y g", positive=True)
    ds = sp.symbols("v1:6")
    ys = sp.symbols("y1:3")

    def travelling(e):
        rep = {}
        for s in e.free_symbols:
            name = s.name
            if name == "u_x":
                rep[s] = v
            elif name.endswith("t"):  # d_x^n u_t -> -c v^(n)
                n = {"u_xt": 1, "u_xxt": 2, "u_xxxt": 3}.get(name) or int(name[2:-2])
                rep[s] = -c * ds[n - 1]
            elif name != "D":
                n = {"u_xx": 1, "u_xxx": 2}.get(name) or int(name[2:-1]) - 1
                rep[s] = ds[n - 1]
        return e.xreplace(rep)

    elastic_pref = sp.simplify((cell.tau / t) ** 2).subs(D, 1)
    rhs = sum(
        elastic_pref * coef * travelling(mon)
        for n in (0, 1, 2)
        for mon, coef in cell.terms.get(n, {}).items()
    )
    rhs += sum(damp.prefactor.subs(D, 1) * coef * travelling(mon)
               for mon, coef in damp.terms[closure][0].items())  # fmt: skip
    phi = _antiderivative(rhs, v, ds[:4])
    if phi is None:
        raise ValueError(
            f"closure={closure!r} of masses={list(masses)!r} is not allowed: its travelling "
            "wave is not an exact derivative (no first integral); give closure='sum'"
        )
    # c from the far state: c^2 v = phi(v, 0, 0) at every constant v = r
    speed2 = sp.simplify(phi.subs({d: 0 for d in ds}) / v).subs(v, r)
    # the law's parameter from g: gamma_eff = C r^a, g = gamma_eff c / (k r^(k-1))
    (par,) = [p for p in damp.law.parameters.values() if isinstance(p, sp.Symbol)]
    gamma_eff = damp.C * r**damp.law.a
    cval = sp.sqrt(speed2)
    pval = sp.solve(sp.Eq(gamma_eff * cval / (kk * r ** (kk - 1)), g), par)[0]
    eq = (speed2 * v - phi).subs({par: pval, c: cval})
    eq = eq.subs({v: r * y, ds[0]: r * ys[0], ds[1]: r * ys[1]})
    residual = sp.expand(sp.simplify(eq / (r * speed2)))
    if residual.has(r):
        raise ValueError(f"the front of law={law!r} is not scale-free (depends on r_f)")
    ypp = sp.solve(residual, ys[1])[0]
    # linearisation about y = 1: residual ~ -k (I lambda^2 - d g lambda + (1 - 1/k)) eta
    eps, lam = sp.symbols("epsilon lambda")
    lin = sp.diff(residual.subs({y: 1 + eps, ys[0]: eps * lam, ys[1]: eps * lam**2}), eps)
    lin = sp.Poly(sp.expand(lin.subs(eps, 0)), lam)
    a2, a1, a0 = (lin.coeff_monomial(lam**i) for i in (2, 1, 0))
    # in units of the stiffness term: d(-y^k)/dy = -k at y = 1
    linear = LongwaveLinear(
        dispersion=float(-a2 / kk), damping=float(a1 / (kk * g)), constant=float(-a0 / kk)
    )
    damp_terms = [tm for tm in sp.Add.make_args(residual) if tm.has(g)]
    power = sp.Add(*damp_terms).subs(ys[0], 1) / g
    power = sp.nsimplify(sp.powsimp(power).as_powers_dict().get(y, 0))
    return FrontODE(masses, float(k), law, closure, residual, ypp, power, linear)


def _check_inputs(masses, k, law):
    from ..cell import Cell

    k = check_k(k)
    m = Cell(tuple(masses)).reduced().masses
    if law not in LAWS:
        raise ValueError(
            f"law={law!r} is not allowed; give one of {', '.join(LAWS)} (the power law has "
            "no linear damping behind the front)"
        )
    return m, float(k)


def front_ode(masses=(1.0,), k: float = 1.5, law: str = "dashpot", closure: str = "sum"):
    """The travelling-wave ODE of the cell's dissipative long-wave PDE (module docstring).

    Parameters
    ----------
    masses : sequence of float
        Bead masses of the cell (equal unit contacts); reduced to the shortest period.
    k : float
        Contact exponent, > 1 (read as the decimal it prints).
    law : {"dashpot", "viscoelastic", "hunt-crossley"}
        Damping law (:mod:`lwa.symbolic.damping`).
    closure : str
        Closure of the PDE; only closures whose travelling wave integrates once (the
        momentum sum ``sum``; any closure of the monomer) are accepted.

    Returns
    -------
    FrontODE

    Examples
    --------
    >>> ode = front_ode((1.0,), 1.5, "dashpot")
    >>> ode.residual
    3*g*y1/2 - y**(3/2) - sqrt(y)*y2/8 + y - y1**2/(32*sqrt(y))
    """
    m, k = _check_inputs(masses, k, law)
    return _front_ode(m, k, law, closure)


def longwave_linear(masses=(1.0,), k: float = 1.5, law: str = "dashpot") -> LongwaveLinear:
    """The linearised long-wave front of a cell (its I and d, from the engines).

    Behind the shock, ``y = 1 + eps exp(-lambda s)`` in the front's ODE
    (:func:`front_ode`) gives ``I lambda^2 - d g lambda + (1 - 1/k) = 0``.

    Parameters
    ----------
    masses : sequence of float
        Bead masses of the cell (non-dimensional chain: unit stiffness, spacing 1),
        reduced to their shortest period (:meth:`lwa.cell.Cell.reduced`).
    k : float
        Contact exponent, > 1.
    law : {"dashpot", "viscoelastic", "hunt-crossley"}
        Damping law (:mod:`lwa.symbolic.damping`).

    Returns
    -------
    LongwaveLinear
        ``dispersion`` I (contacts^2), ``damping`` d (1 for equal contacts),
        ``constant`` ``1 - 1/k``.

    Examples
    --------
    >>> lin = longwave_linear((1.0,), 1.5)
    >>> round(lin.dispersion, 15), lin.damping, round(lin.constant, 15)
    (0.083333333333333, 1.0, 0.333333333333333)
    """
    return front_ode(masses, k, law).linear


@lru_cache(maxsize=32)
def _lambdified(masses, k, law, closure):
    import sympy as sp

    ode = _front_ode(masses, k, law, closure)
    y, g = sp.symbols("y g", positive=True)
    ys = sp.Symbol("ys")
    expr = ode.ypp.subs(sp.Symbol("y1"), -ys)  # s = -xi: y1 = -y_s, y2 = y_ss
    f = sp.lambdify((y, ys, g), expr, "math")
    fy = sp.lambdify((y, ys, g), sp.diff(expr, y), "math")
    fs = sp.lambdify((y, ys, g), sp.diff(expr, ys), "math")
    return f, fy, fs


@dataclass(frozen=True)
class FrontProfile:
    """A steady long-wave front ``y(s)`` (module docstring) and its measures.

    Attributes
    ----------
    s : numpy.ndarray
        Contacts behind the start at the leading edge, ``samples`` per contact.
    y : numpy.ndarray
        ``v / r_f`` there.
    measure : lwa.measure.shock.FrontMeasure
        Oscillations above ``threshold``, width (10-90 %), settling, overshoot, far
        state (``contact`` 0, ``arrival`` in contacts).
    g : float
        The damping ``gamma_eff c / kappa`` of the profile (:mod:`lwa.exact.shock`).
    threshold : float
        Threshold of the oscillation count (relative to the state behind, y = 1).
    """

    s: np.ndarray
    y: np.ndarray
    measure: object
    g: float
    threshold: float


@lru_cache(maxsize=32)
def _edge_amplitude(masses, k, law, closure):
    """A of ``y ~ A s^(2/(k-1))`` at a compact edge (the elastic balance, g-free)."""
    import sympy as sp

    ode = _front_ode(masses, k, law, closure)
    y, A, s = sp.symbols("y A s", positive=True)
    q = sp.Rational(2) / (_exact_k(k) - 1)
    res = ode.residual.subs(sp.Symbol("g", positive=True), 0)
    trial = res.subs({sp.Symbol("y2"): A * q * (q - 1) * s ** (q - 2)})
    trial = trial.subs({sp.Symbol("y1"): -A * q * s ** (q - 1)}).subs(y, A * s**q)
    lead = sp.limit(sp.powsimp(sp.expand(trial / s**q), force=True), s, 0)
    roots = [float(x) for x in sp.solve(lead, A) if x.is_positive]
    if not roots:
        raise ValueError(
            f"no compact leading edge for masses={tuple(masses)!r}, k={k!r}, law={law!r} "
            f"(closure {closure!r}): the elastic balance y ~ A s^(2/(k-1)) has no A > 0 "
            "(the front equation depends on which bead is the cell's first: try another "
            "labelling, or a law whose damping power gives the exponential edge)"
        )
    return max(roots)


def _edge_start(ode, g, y_edge):
    """``(s_0, y_0, y_s0)`` on the leading edge's behaviour (module docstring)."""
    k = ode.k
    a = float(ode.damping_power)
    if a == 0.0:
        return 0.0, y_edge, y_edge / (k * g * ode.linear.damping)
    if a <= 0.5 * (k - 1.0):
        raise ValueError(f"no leading-edge balance for damping power {a!r} at k={k!r}")
    A = _edge_amplitude(ode.masses, ode.k, ode.law, ode.closure)
    q = 2.0 / (k - 1.0)
    s0 = (y_edge / A) ** (1.0 / q)
    return s0, y_edge, A * q * s0 ** (q - 1.0)


def _check_open(value, name, upper, what):
    """A number in ``(0, upper)``."""
    v = check_positive(value, name, f"a number in (0, {upper!r}), {what}")
    if not v < upper:
        raise ValueError(
            f"{name}={value!r} is not allowed; give a number in (0, {upper!r}), {what}"
        )
    return v


def front_profile(g: float, masses=(1.0,), k: float = 1.5, law: str = "dashpot", *,
                  length: float = 75.0, threshold: float = 1e-3, samples: int = 50,
                  y_edge: float = 1e-7, rtol: float = 1e-10):  # fmt: skip
    """Solve the steady long-wave front at damping g and measure it (module docstring).

    Parameters
    ----------
    g : float
        ``gamma_eff c / kappa`` (:mod:`lwa.exact.shock`), > 0.
    masses, k, law
        As for :func:`front_ode`.
    length : float
        Contacts of the profile behind the arrival (y = 1/2), > 0; 75 is the record
        behind the front of the lattice measurement (contact 40 of 120).
    threshold : float
        Of the oscillation count (relative to the state behind), in (0, 1).
    samples : int
        Samples per contact, an integer >= 1 (the lattice measurement's 50).
    y_edge : float
        The strain (relative) at which the integration starts on the edge behaviour,
        ``0 < y_edge < 0.5`` (below the arrival y = 1/2).
    rtol : float
        Relative tolerance of the Radau integration, ``0 < rtol < 1`` (absolute:
        ``rtol * 1e-3``).

    Returns
    -------
    FrontProfile
    """
    from scipy.integrate import solve_ivp

    from ..measure.shock import measure_series

    g = check_positive(g, "g", "a damping g > 0")
    length = check_positive(length, "length", "a number of contacts > 0")
    samples = check_count(samples, "samples", minimum=1)
    if length * samples > MAX_PROFILE_POINTS:
        raise ValueError(
            f"length={length!r} with samples={samples!r} asks for {length * samples:.3g} "
            f"points; give length * samples <= {MAX_PROFILE_POINTS:g}"
        )
    y_edge = _check_open(y_edge, "y_edge", 0.5, "below the arrival y = 1/2")
    rtol = _check_open(rtol, "rtol", 1.0, "a relative tolerance")
    ode = front_ode(masses, k, law)
    f, fy, fs = ode.function
    s0, y0, p0 = _edge_start(ode, g, y_edge)

    def rhs(s, u):
        return [u[1], f(u[0], u[1], g)]

    def jac(s, u):
        return [[0.0, 1.0], [fy(u[0], u[1], g), fs(u[0], u[1], g)]]

    def half(s, u):
        return u[0] - 0.5

    half.terminal = True
    opts = dict(method="Radau", jac=jac, rtol=rtol, atol=rtol * 1e-3)
    edge = solve_ivp(rhs, (s0, s0 + EDGE_RANGE), [y0, p0], events=half, dense_output=True, **opts)
    if not edge.t_events[0].size:
        raise ValueError(
            f"the front at g={g!r} does not reach y = 1/2 within {EDGE_RANGE:g} contacts of "
            "its leading edge (a strongly damped front rises over more; give a smaller g)"
        )
    sa = float(edge.t_events[0][0])
    grid = s0 + np.arange(int(math.floor((sa - s0 + length) * samples)) + 1) / samples
    before = grid[grid <= sa]
    behind = solve_ivp(rhs, (sa, grid[-1]), edge.y_events[0][0], t_eval=grid[grid > sa], **opts)
    if not behind.success:
        raise ValueError(f"the front at g={g!r} could not be integrated: {behind.message}")
    y = np.concatenate([edge.sol(before)[0], behind.y[0]])
    m = measure_series(
        grid, y, threshold, what=f"the long-wave front at g={g!r} (length={length!r})"
    )
    return FrontProfile(s=grid, y=y, measure=m, g=float(g), threshold=float(threshold))


def longwave_transition(masses=(1.0,), k: float = 1.5, law: str = "dashpot", *,
                        threshold: float = 1e-3, resolution: float = 1e-4, lo=None,
                        hi=None, length: float = 75.0):  # fmt: skip
    """The g at which the long-wave front's oscillation count (above ``threshold``)
    drops to zero, by :func:`lwa.measure.shock.bisect_transition`.

    Parameters
    ----------
    masses, k, law
        As for :func:`front_ode`.
    threshold : float
        Threshold of the oscillation count (relative to the state behind), in (0, 1).
    resolution : float
        Width in g of the final bracket, > 0.
    lo, hi : float or None
        The bracket, ``0 < lo < hi`` (the front oscillates at ``lo`` and not at ``hi``,
        checked); default 0.3 and 1.5 times the linear ``g_c``
        (:meth:`LongwaveLinear.critical_g`).
    length : float
        Contacts of each profile behind the arrival, > 0 (:func:`front_profile`).

    Returns
    -------
    tuple of float
        ``(lo, hi)``, the final bracket in g (``gamma_eff c / kappa``).
    """
    from ..measure.shock import bisect_transition

    gc = longwave_linear(masses, k, law).critical_g()
    lo = 0.3 * gc if lo is None else check_positive(lo, "lo", "a damping g > 0")
    hi = 1.5 * gc if hi is None else check_positive(hi, "hi", "a damping g > 0")
    if not lo < hi:
        raise ValueError(f"lo={lo!r}, hi={hi!r} is not allowed; give a bracket 0 < lo < hi")
    length = check_positive(length, "length", "a number of contacts > 0")

    def oscillates(g):
        p = front_profile(g, masses, k, law, threshold=threshold, length=length)
        return p.measure.oscillations > 0

    return bisect_transition(oscillates, lo, hi, resolution)
