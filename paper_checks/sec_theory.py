"""Section "Theoretical Analysis": eq3-eq6, beq1-beq9a, the k = 3/2 closed form of beta,
its limits, and the statements about Fig. beta_fig1.

Two independent routes are used where possible: the paper's formula is compared with
:func:`lwa.symbolic.derive` (the package's engine), and the reduction steps beq8-eq6 are
re-done here from eq4 by direct substitution (so a shared error in the engine and this
module is unlikely).
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from .claims import statement
from .registry import Outcome, check, rounding_tolerance

__all__ = ["paper_beta_k32", "SECTION"]

SECTION = "Theoretical Analysis"
THEORY = "theory"

k, m1, m2, D, Vs, p, om = sp.symbols("k m1 m2 D V_s p omega", positive=True)
z, z1, z2, z3 = sp.symbols("z z1 z2 z3", positive=True)


def _engine(kk="k"):
    from lwa.symbolic import SYMBOLS, derive

    d = derive(kk)
    S = SYMBOLS
    rep = {S["k"]: k, S["m1"]: m1, S["m2"]: m2, S["D"]: D, S["V_s"]: Vs, S["p"]: p, S["omega"]: om}
    return d, (lambda e: sp.sympify(e).xreplace(rep))


def _zero(expr) -> bool:
    return sp.simplify(sp.expand(expr)) == 0


# --- paper's expressions -------------------------------------------------------------
PAPER_B = {
    1: sp.Integer(1),
    2: m1 / (m1 + m2),
    3: (2 * m1 - m2) / (3 * (m1 + m2)),
    4: m1 * (m1**2 - m1 * m2 + m2**2) / (3 * (m1 + m2) ** 3),
}
PAPER_G = D**2 * (2 - 3 * k + k**2) * m1**2 / (6 * (m1 + m2) ** 2)
PAPER_H = D**2 * 2 * (k - 1) * (2 * m1**2 + m1 * m2 - m2**2) / (6 * (m1 + m2) ** 2)
PAPER_I = D**2 * 2 * (m1**2 - m1 * m2 + m2**2) / (6 * (m1 + m2) ** 2)
t_sym = sp.Symbol("t", positive=True)
PAPER_TAU = t_sym * sp.sqrt(2 * k * D ** (k + 1) / (m1 + m2))


def paper_p(G, H, I, sign=+1):
    """beq8."""
    return ((H + 3 * I) + sign * sp.sqrt((H + 3 * I) ** 2 - 8 * I * (G + H + I))) / (
        2 * (G + H + I)
    )


def paper_chain(G, H, I, pp):
    """beq9a, eq5, eq6 in the paper's order: a, mu, eta, sigma, s, beta, B."""
    a = 1 - k * pp + 3 * (pp - 1) + pp * H / I
    mu = Vs**2 / (I * (pp + a))
    eta = 1 + pp - k * pp
    sigma = 1 / (I * (k * pp + a))
    beta = sp.sqrt(sigma) * (1 - eta) / 2
    s = 2 / (1 - eta)
    B = (mu / (beta**2 * s * (s - 1))) ** (1 / (k - 1))
    return dict(a=a, mu=mu, eta=eta, sigma=sigma, s=s, beta=beta, B=B)


def paper_beta_k32(omega, Dv=1.0):
    """The paper's printed closed form of beta for k = 3/2 (section Theoretical Analysis)."""
    w = np.asarray(omega, float)
    r = np.sqrt(4 - 4 * w + 13 * w**2 - 18 * w**3 + 9 * w**4)
    num = np.sqrt(3) * (8 - 5 * w + 5 * w**2 - r)
    inner = ((1 + w) ** 2 * (15 - 4 * w + 4 * w**2)) / (
        Dv**2 * (34 - 42 * w + 59 * w**2 - 34 * w**3 + 17 * w**4 + (-8 + 5 * w - 5 * w**2) * r)
    )
    return (30 - 8 * w + 8 * w**2) ** -1 * num * np.sqrt(inner)


_SAMPLES = [
    dict(k=sp.Rational(3, 2), m1=1, m2=sp.Rational(1, 3)),
    dict(k=sp.Rational(3, 2), m1=1, m2=sp.Rational(7, 4)),
    dict(k=sp.Rational(5, 2), m1=2, m2=1),
    dict(k=2, m1=1, m2=sp.Rational(1, 2)),
    dict(k=sp.Rational(7, 5), m1=1, m2=sp.Rational(123, 450)),
]


def _numeric_equal(e1, e2, extra=None, tol=1e-11):
    """Max relative difference of two expressions over sample points (p at root p1)."""
    worst = 0.0
    for smp in _SAMPLES:
        rep = {k: smp["k"], m1: smp["m1"], m2: smp["m2"], D: 1, Vs: sp.Rational(3, 2)}
        Gs, Hs, Is = (PAPER_G.subs(rep), PAPER_H.subs(rep), PAPER_I.subs(rep))
        rep[p] = paper_p(Gs, Hs, Is, +1)
        a, b = complex(sp.N(e1.subs(rep), 30)), complex(sp.N(e2.subs(rep), 30))
        worst = max(worst, abs(a - b) / max(abs(b), 1e-300))
    return worst


# --- consistency coefficients --------------------------------------------------------
for _n in (1, 2, 3, 4):

    def _make(n):
        @check(
            f"theory.b{n}",
            section=SECTION,
            location=f"eq. beq{n}",
            claim=f"b{n} = {sp.sstr(PAPER_B[n])}",
            paper=sp.sstr(PAPER_B[n]),
            comparator="exact",
            tol="exact",
            kind=THEORY,
            topics=("b1-b4",),
        )
        def f(ctx, n=n):
            d, conv = _engine()
            diff = sp.simplify(conv(d.b[n]) - PAPER_B[n])
            return Outcome(
                diff == 0 or diff,
                convention="engine lwa.symbolic.derive(k, order=4, "
                "closure='m1'); b_n are k-independent",
                evidence=f"engine b{n} = {sp.sstr(conv(d.b[n]))}",
            )

        return f

    _make(_n)


@statement(
    "theory.consistency_order",
    section=SECTION,
    location="eq. eq3, beq1-beq4",
    claim="Comparing the PDEs of the two species at orders D^k..D^(k+3) gives b1-b4 "
    "(i.e. the two equations are made identical at each order)",
    kind="inconsistency",
    topics=("b1-b4", "inconsistency"),
)
def _consistency(ctx):
    d, conv = _engine()
    left = d.residuals.get(3, {})
    txt = "; ".join(f"{sp.sstr(m)}: {sp.sstr(sp.factor(conv(c)))}" for m, c in left.items())
    return Outcome(
        len(left) == 0,
        convention="engine residuals: m2*(eq1) - m1*(eq2) after inserting eq3",
        evidence="with b4 fixed by the u_4x monomial, the D^(k+3) order still "
        f"leaves {txt} (zero only if m1 = m2 or k in {{1, 2}} for the first): "
        "the ansatz eq3 cannot make the two equations identical at D^(k+3) "
        "for a true dimer; the paper's b4 (and hence G, H, I) is one closure "
        "choice (the m1 equation)",
    )


# --- tau, G, H, I --------------------------------------------------------------------
for _name, _paper, _loc in (
    ("tau", PAPER_TAU, "eq. eq4"),
    ("G", PAPER_G, "eq. beq5"),
    ("H", PAPER_H, "eq. beq6"),
    ("I", PAPER_I, "eq. beq7"),
):

    def _make2(name, paper, loc):
        @check(
            f"theory.{name}",
            section=SECTION,
            location=loc,
            claim=f"{name} = {sp.sstr(paper)}",
            paper=sp.sstr(paper),
            comparator="exact",
            tol="exact",
            kind=THEORY,
            topics=("tau, G, H, I",),
        )
        def f(ctx):
            d, conv = _engine()
            e = conv(getattr(d, name))
            if name == "tau":
                e = e.xreplace({sp.Symbol("t", positive=True): t_sym})
            diff = sp.simplify(e - paper)
            return Outcome(
                diff == 0 or diff,
                convention="engine, closure 'm1' (the paper's)",
                evidence=f"engine {name} = {sp.sstr(e)}",
            )

        return f

    _make2(_name, _paper, _loc)


# --- independent reduction beq8, beq9, beq9a, eq5, eq6 -------------------------------
def _travelling_substitution():
    """Insert v = z^p into the travelling-wave ODE of eq4; return LHS-RHS (divided by z')."""
    v = z**p
    dv = [v, sp.diff(v, z) * z1]

    # derivatives by the chain rule in (z, z1, z2)
    def ddx(e):
        return sp.diff(e, z) * z1 + sp.diff(e, z1) * z2 + sp.diff(e, z2) * z3

    dv.append(ddx(dv[1]))
    dv.append(ddx(dv[2]))
    G, H, I = sp.symbols("G H I")
    lhs = Vs**2 * dv[1]
    rhs = (
        v ** (k - 1) * dv[1]
        + G * v ** (k - 3) * dv[1] ** 3
        + H * v ** (k - 2) * dv[1] * dv[2]
        + I * v ** (k - 1) * dv[3]
    )
    return sp.expand(sp.powsimp(sp.expand(lhs - rhs), force=True)), (G, H, I)


@check(
    "theory.p",
    section=SECTION,
    location="eq. beq8",
    claim="v = z^p removes the z^(p-3) z_xi^3 terms for p = [(H+3I) +- sqrt((H+3I)^2 - "
    "8I(G+H+I))] / (2(G+H+I))",
    paper="beq8",
    comparator="exact",
    tol="exact",
    kind=THEORY,
    topics=("p",),
)
def _p(ctx):
    expr, (G, H, I) = _travelling_substitution()
    coeff = sp.simplify(expr.coeff(z1, 3) / z ** (k * p - 3))
    quad = sp.expand(-coeff / p)  # (G+H+I) p^2 - (H+3I) p + 2I
    roots = sp.solve(sp.Eq(quad, 0), p)
    ok = all(any(_zero(r - paper_p(G, H, I, s)) for r in roots) for s in (1, -1))
    d, conv = _engine()
    eng = conv(d.wave.p1)
    eng_ok = _numeric_equal(eng, paper_p(PAPER_G, PAPER_H, PAPER_I, +1)) < 1e-11
    return Outcome(
        ok and eng_ok,
        convention="direct substitution of v = z^p into V_s^2 v' = v^(k-1) v' + "
        "G v^(k-3) v'^3 + H v^(k-2) v' v'' + I v^(k-1) v''' (eq4 with u(xi))",
        evidence=f"z'^3 coefficient = -p z^(kp-3) [{sp.sstr(sp.collect(quad, p))}]; "
        f"its roots are beq8; engine p1 agrees: {eng_ok}",
    )


@check(
    "theory.beq9",
    section=SECTION,
    location="eq. beq9",
    claim="The remaining ODE is V_s^2 p z^(p-1) z' = p z^(kp-1) z' + p I z^(kp-1) z''' + "
    "[3p(p-1)I + p^2 H] z^(kp-2) z' z''",
    paper="beq9",
    comparator="exact",
    tol="exact",
    kind=THEORY,
    topics=("p",),
)
def _beq9(ctx):
    expr, (G, H, I) = _travelling_substitution()
    rest = sp.expand(expr - expr.coeff(z1, 3) * z1**3)
    paper = Vs**2 * p * z ** (p - 1) * z1 - (
        p * z ** (k * p - 1) * z1
        + p * I * z ** (k * p - 1) * z3
        + (3 * p * (p - 1) * I + p**2 * H) * z ** (k * p - 2) * z1 * z2
    )
    diff = sp.simplify(sp.powsimp(sp.expand(rest - paper), force=True))
    return Outcome(
        diff == 0 or diff, convention="same substitution as theory.p, z'^3 terms removed"
    )


@check(
    "theory.a",
    section=SECTION,
    location="eq. beq9a",
    claim="z^a with a = 1 - kp + 3(p-1) + pH/I is an integrating factor of beq9",
    paper="beq9a",
    comparator="exact",
    tol="exact",
    kind=THEORY,
    topics=("a",),
)
def _a(ctx):
    G, H, I = sp.symbols("G H I")
    a = 1 - k * p + 3 * (p - 1) + p * H / I
    ode = z**a * (
        z ** (k * p - 1) * z1
        + I * z ** (k * p - 1) * z3
        + (3 * (p - 1) * I + p * H) * z ** (k * p - 2) * z1 * z2
        - Vs**2 * z ** (p - 1) * z1
    )
    prim = (
        I * z ** (k * p - 1 + a) * z2
        + z ** (k * p + a) / (k * p + a)
        - Vs**2 * z ** (p + a) / (p + a)
    )
    dprim = sp.diff(prim, z) * z1 + sp.diff(prim, z1) * z2 + sp.diff(prim, z2) * z3
    diff = sp.simplify(sp.powsimp(sp.expand(dprim - ode), force=True))
    d, conv = _engine()
    PG, PH, PI = PAPER_G, PAPER_H, PAPER_I
    eng = _numeric_equal(conv(d.wave.a), paper_chain(PG, PH, PI, p)["a"])
    return Outcome(
        diff == 0 and eng < 1e-11,
        convention="z^a (beq9 / p) is the xi-derivative of I z^(kp-1+a) z'' + "
        "z^(kp+a)/(kp+a) - V_s^2 z^(p+a)/(p+a)",
        evidence=f"symbolic difference {sp.sstr(diff)}; engine a vs paper a: max rel. "
        f"diff {eng:.2g} on sample points",
    )


for _name in ("mu", "eta", "sigma"):

    def _make3(name):
        formula = {"mu": "V_s^2/[I(p+a)]", "eta": "1 + p - kp", "sigma": "1/[I(kp+a)]"}[name]

        @check(
            f"theory.{name}",
            section=SECTION,
            location="eq. eq5",
            claim=f"z'' = mu z^eta - sigma z with {name} = {formula}",
            paper=formula,
            comparator="exact",
            tol="exact",
            kind=THEORY,
            topics=("mu, eta, sigma",),
        )
        def f(ctx):
            d, conv = _engine()
            paper = paper_chain(PAPER_G, PAPER_H, PAPER_I, p)[name]
            e = _numeric_equal(conv(getattr(d.wave, name)), paper)
            return Outcome(
                e < 1e-11 or e,
                convention="integrating the exact form of theory.a once with zero "
                "constants (decay far from the wave) gives eq5 with these "
                "mu, eta, sigma; compared with the engine at 5 (k, m1, m2) "
                "points, p = p1",
                evidence=f"max rel. diff engine vs paper {e:.2g}",
            )

        return f

    _make3(_name)


@check(
    "theory.eq6_solution",
    section=SECTION,
    location="eq. eq6",
    claim="v = z^p = B cos^(2/(k-1))(beta xi), beta = sqrt(sigma)(1-eta)/2, s = 2/(1-eta), "
    "B = (mu/[beta^2 s(s-1)])^(1/(k-1)) solves eq5 (and eq4)",
    paper=0.0,
    comparator="abs",
    tol="float",
    kind=THEORY,
    topics=("beta, B, s", "width pi/beta"),
)
def _eq6(ctx):
    from lwa.symbolic.travelling import arch_ode_residual

    worst = 0.0
    for smp in _SAMPLES:
        rep = {k: smp["k"], m1: smp["m1"], m2: smp["m2"], D: 1, Vs: sp.Rational(3, 2)}
        Gs, Hs, Is = (PAPER_G.subs(rep), PAPER_H.subs(rep), PAPER_I.subs(rep))
        for sgn in (1, -1):
            pp = paper_p(Gs, Hs, Is, sgn)
            if not pp.is_real:
                continue
            ch = {
                n: sp.N(e.subs(rep).subs(p, pp), 40) for n, e in paper_chain(Gs, Hs, Is, pp).items()
            }
            xi = sp.Symbol("xi")
            C = (ch["mu"] / (ch["beta"] ** 2 * ch["s"] * (ch["s"] - 1))) ** (1 / (1 - ch["eta"]))
            zz = C * sp.cos(ch["beta"] * xi) ** ch["s"]
            res = sp.diff(zz, xi, 2) - ch["mu"] * zz ** ch["eta"] + ch["sigma"] * zz
            for x0 in (0.1, 0.4, 0.9):
                xv = x0 * math.pi / 2 / float(ch["beta"])
                scale = abs(float(ch["sigma"] * zz.subs(xi, xv)))
                worst = max(worst, abs(float(res.subs(xi, xv))) / scale)
            # and the arch in the eq4 travelling ODE through the engine's residual function
            scale4 = abs(complex(sp.N(rep[Vs] ** 2 * ch["B"] * ch["beta"])))
            for x0 in (0.2, 0.7):
                xv = sp.Float(x0 * math.pi / 2 / float(ch["beta"]), 30)
                r4 = arch_ode_residual(Gs, Hs, Is, rep[k], ch["beta"], ch["B"], rep[Vs], xv)
                worst = max(worst, abs(complex(sp.N(r4, 30))) / scale4)
    return Outcome(
        worst,
        convention="paper's beta, s, B evaluated at both real roots p1, p2 for "
        "5 (k, m1, m2) points; residual of eq5 relative to sigma z, and of eq4's "
        "travelling ODE (lwa.symbolic.travelling.arch_ode_residual)",
        evidence="cos^s(beta xi) >= 0 on |beta xi| <= pi/2 and vanishes at its ends, "
        "so one arch has support pi/beta",
    )


@statement(
    "theory.beta_short_form",
    section=SECTION,
    location="eq. eq6",
    claim="beta = sqrt(sigma)(1 - eta)/2 is the same for both roots p1, p2 ('this does not "
    "change the essence of the results')",
    kind=THEORY,
    topics=("beta, B, s",),
)
def _beta_roots(ctx):
    d, conv = _engine()
    worst = 0.0
    for smp in _SAMPLES:
        rep = {k: smp["k"], m1: smp["m1"], m2: smp["m2"], D: 1, Vs: 1}
        Gs, Hs, Is = (PAPER_G.subs(rep), PAPER_H.subs(rep), PAPER_I.subs(rep))
        vals = []
        for sgn in (1, -1):
            pp = paper_p(Gs, Hs, Is, sgn)
            ch = paper_chain(Gs, Hs, Is, pp)
            vals.append((complex(sp.N(ch["beta"].subs(rep))), complex(sp.N(ch["B"].subs(rep)))))
        ref = complex(sp.N(conv(d.wave.beta).subs(rep)))
        worst = max(
            worst, abs(vals[0][0] - vals[1][0]) / abs(ref), abs(vals[0][0] - ref) / abs(ref)
        )
        worst = max(worst, abs(vals[0][1] - vals[1][1]) / abs(vals[0][1]))
    return Outcome(
        worst < 1e-10,
        convention="beta and B at both roots (paper's formulas) and "
        "the engine's reduced beta = (k-1)/(2 sqrt(G+H+I))",
        evidence=f"max rel. spread {worst:.2g}",
    )


@check(
    "theory.beta_closed_form_k32",
    section=SECTION,
    location="Sec. Theoretical Analysis, closed form of beta for k = 3/2",
    claim="beta(omega) = (30-8w+8w^2)^(-1) sqrt(3) (...) "
    "[the printed long expression], omega = m2/m1",
    paper=0.0,
    comparator="abs",
    tol="float",
    kind=THEORY,
    topics=("k=3/2 closed form",),
)
def _closed(ctx):
    from lwa import theory

    w = np.concatenate([np.linspace(0, 1, 201), np.linspace(1, 20, 191)])
    ours = theory.beta(w, 1.5, 1.0)
    paper = paper_beta_k32(w)
    rel = np.abs(paper - ours) / ours
    short = np.sqrt(6) * (1 + w) / (2 * np.sqrt(4 * w**2 - 4 * w + 15))
    return Outcome(
        float(np.max(rel)),
        convention="omega on [0, 20], D = 1; vs lwa.theory.beta (closure m1)",
        sensitivity={
            "max rel. diff vs sqrt(6)(1+w)/(2 sqrt(4w^2-4w+15))": float(
                np.max(np.abs(short - ours) / ours)
            )
        },
        evidence="the printed form equals the engine's short form "
        "beta = sqrt(6)(1+omega)/(2D sqrt(4omega^2 - 4omega + 15))",
    )


@check(
    "theory.monomer_beta",
    section=SECTION,
    location="Sec. Theoretical Analysis (limits)",
    claim="monomer (m1 = m2): beta = sqrt(10)/(5D)",
    paper=math.sqrt(10) / 5,
    unit="1/D",
    comparator="rel",
    tol="float",
    kind=THEORY,
    topics=("monomer and m1>>m2 limits",),
)
def _mono(ctx):
    from lwa import theory

    return Outcome(float(theory.beta(1.0, 1.5, 1.0)), convention="omega = 1, D = 1")


@check(
    "theory.monomer_width",
    section=SECTION,
    location="Sec. Theoretical Analysis (limits)",
    claim="monomer pulses extend to 5 pi/sqrt(10) ~ 5 sites",
    paper=5.0,
    unit="sites (D)",
    comparator="rel",
    tol=rounding_tolerance(5, 0),
    reason="'approximately 5': half a site",
    kind=THEORY,
    topics=("monomer and m1>>m2 limits", "width pi/beta"),
)
def _monow(ctx):
    from lwa import theory

    w = float(theory.width(1.0, 1.5, 1.0))
    return Outcome(
        w,
        convention="full support pi/beta, D = 1 site",
        sensitivity={
            "FWHM strain (D)": float(theory.fwhm_strain(1.0)),
            "FWHM force (D)": float(theory.fwhm_force(1.0)),
        },
        evidence=f"5 pi/sqrt(10) = {5 * math.pi / math.sqrt(10):.4f}",
    )


@check(
    "theory.heavy_beta",
    section=SECTION,
    location="Sec. Theoretical Analysis (limits)",
    claim="m1 >> m2: beta = 1/sqrt(10) (units 1/D)",
    paper=1 / math.sqrt(10),
    unit="1/D",
    comparator="rel",
    tol="float",
    kind=THEORY,
    topics=("monomer and m1>>m2 limits",),
)
def _heavy(ctx):
    from lwa import theory

    return Outcome(
        float(theory.beta(0.0, 1.5, 1.0)),
        convention="omega = m2/m1 = 0, D = 1",
        sensitivity={"omega = 1e-6": float(theory.beta(1e-6))},
    )


@check(
    "theory.heavy_width",
    section=SECTION,
    location="Sec. Theoretical Analysis (limits)",
    claim="m1 >> m2: pulses of sqrt(10) pi ~ 10 sites (5 cells of 2 sites)",
    paper=10.0,
    unit="sites (D)",
    comparator="rel",
    tol=rounding_tolerance(10, 0),
    reason="'approximately 10': half a site",
    kind=THEORY,
    topics=("monomer and m1>>m2 limits", "width pi/beta"),
)
def _heavyw(ctx):
    from lwa import theory

    return Outcome(
        float(theory.width(0.0)),
        convention="pi/beta at omega = 0, D = 1",
        evidence=f"sqrt(10) pi = {math.sqrt(10) * math.pi:.4f}; in cells of 2D: "
        f"{math.sqrt(10) * math.pi / 2:.3f}",
    )


@check(
    "theory.B_scaling",
    section=SECTION,
    location="eq. eq6 (first bullet)",
    claim="amplitude-velocity scaling B ~ V_s^(2/(k-1))",
    paper="2/(k-1)",
    comparator="exact",
    tol="exact",
    kind=THEORY,
    topics=("B ~ V_s^(2/(k-1))",),
)
def _Bscal(ctx):
    d, conv = _engine()
    B = conv(d.wave.B)
    expo = sp.simplify(Vs * sp.diff(B, Vs) / B)
    return Outcome(
        sp.simplify(expo - 2 / (k - 1)) == 0 or expo,
        convention="logarithmic derivative V_s dB/dV_s / B of the engine's B",
        evidence=f"d ln B / d ln V_s = {sp.sstr(expo)}",
    )


@check(
    "theory.F_scaling",
    section="Comparison between experiments, numerical simulations, and theory",
    location="Fig. compare(a), first paragraph",
    claim="F_m ~ B^k ~ V_s^(2k/(k-1)); for k = 3/2, V_s ~ F_m^(1/6)",
    paper=1 / 6,
    comparator="rel",
    tol="float",
    kind=THEORY,
    topics=("F_m ~ V_s^(2k/(k-1))",),
)
def _Fscal(ctx):
    from lwa import theory

    return Outcome(
        float(theory.force_exponent(1.5)),
        convention="contact force (D v)^k with v = B cos^(2/(k-1)): peak force "
        "~ B^k ~ V_s^(2k/(k-1)); gamma = (k-1)/(2k)",
    )


# --- Fig. beta_fig1 -------------------------------------------------------------------
def _fig_beta(x):
    from lwa import theory

    return theory.beta(np.asarray(x, float) ** 3, 1.5, 1.0 + np.asarray(x, float))


FIG = "Fig. beta_fig1 and the paragraph after it"


@check(
    "theory.fig_beta_omega0",
    section=SECTION,
    location=FIG,
    claim="beta = 1/sqrt(10) at omega = 0 (R1 = 1, D = R1 + R2)",
    paper=1 / math.sqrt(10),
    unit="1/R1",
    comparator="rel",
    tol="float",
    kind=THEORY,
    topics=("figure statements",),
)
def _f0(ctx):
    return Outcome(
        float(_fig_beta(0.0)),
        convention="figure convention: R1 = 1, R2 = omega^(1/3), equal densities, D = 1 + R2",
    )


@check(
    "theory.fig_beta_omega1",
    section=SECTION,
    location=FIG,
    claim="beta = 1/sqrt(10) again at omega = 1 (D = 2 R1)",
    paper=1 / math.sqrt(10),
    unit="1/R1",
    comparator="rel",
    tol="float",
    kind=THEORY,
    topics=("figure statements",),
)
def _f1(ctx):
    return Outcome(float(_fig_beta(1.0)), convention="figure convention, D = 2")


@check(
    "theory.fig_wavelengths",
    section=SECTION,
    location=FIG,
    claim="derived wavelengths 10D ~ 10R1 at omega = 0 and 5D = 10R1 at omega = 1",
    paper=10.0,
    unit="R1",
    comparator="rel",
    tol=rounding_tolerance(10, 0),
    reason="'approximately 10': half a unit",
    kind=THEORY,
    topics=("figure statements",),
)
def _fw(ctx):
    w0, w1 = math.pi / float(_fig_beta(0.0)), math.pi / float(_fig_beta(1.0))
    return Outcome(
        max(w0, w1, key=lambda v: abs(v - 10)),
        convention="'wavelength' read as the arch support pi/beta (2 pi/beta would be 20 R1)",
        sensitivity={"pi/beta at omega=0": w0, "pi/beta at omega=1": w1},
    )


@check(
    "theory.fig_local_symmetry",
    section=SECTION,
    location=FIG,
    claim="approximate local symmetry (inset) about omega^(1/3) ~ 0.5",
    paper=0.5,
    unit="omega^(1/3)",
    comparator="rel",
    tol=rounding_tolerance(0.5, 1),
    reason="'~0.5': one decimal quoted",
    kind=THEORY,
    topics=("figure statements",),
)
def _fsym(ctx):
    from scipy.optimize import minimize_scalar

    r = minimize_scalar(
        lambda x: float(_fig_beta(x)), bounds=(0.0, 1.0), method="bounded", options={"xatol": 1e-10}
    )
    x0 = float(r.x)
    d = 0.25
    asym = float(abs(_fig_beta(x0 - d) - _fig_beta(x0 + d)) / _fig_beta(x0))
    xs = np.linspace(0, 1, 100001)
    b = _fig_beta(xs)
    # the mirror point of omega^(1/3)=0 on the curve (beta = 1/sqrt(10) again)
    return Outcome(
        x0,
        convention="centre of the local symmetry = the minimum of beta on "
        "omega^(1/3) in [0, 1] (beta equals 1/sqrt(10) at both ends)",
        sensitivity={
            "beta_min (1/R1)": float(r.fun),
            f"|beta(x0-{d}) - beta(x0+{d})| / beta(x0)": asym,
            "midpoint of the two 1/sqrt(10) points": 0.5,
            "grid min location": float(xs[np.argmin(b)]),
        },
    )


@statement(
    "theory.omega_symmetry",
    section=SECTION,
    location=FIG,
    claim="'there is an inherent asymmetry in the quantity beta ... one should not expect "
    "beta to be symmetric about omega = 1' (width in units of D)",
    kind=THEORY,
    topics=("figure statements", "inconsistency"),
)
def _osym(ctx):
    from lwa import theory
    from lwa.chain import StopAtBead
    from lwa.symbolic import CLOSURES

    from .context import peak_table

    res = {}
    for om_, masses in ((0.5, (1.0, 0.5)), (2.0, (1.0, 2.0))):
        r = ctx.run_nondim(masses, 240, velocity=1.0, observers=(StopAtBead(200),))
        tab = peak_table(r, range(140, 181))
        res[om_] = float(np.nanmean(tab["fwhm_beads"]))
    ratio = res[0.5] / res[2.0]
    th = {
        c: float(
            theory.fwhm_force(0.5, closure=c, on_missing="nan")
            / theory.fwhm_force(2.0, closure=c, on_missing="nan")
        )
        for c in CLOSURES
    }
    asym = abs(ratio - 1) > 0.05
    return Outcome(
        asym,
        convention="discrete chain eq1-eq2 (k = 3/2, masses (1, omega), bead 1 kicked, "
        "no gravity/wall), temporal force FWHM x local speed, in beads (= "
        "D), "
        "averaged over beads 140-180 (both species); asymmetric if the "
        "omega = 0.5 and 2 widths differ by more than 5% (FWHM tolerance)",
        sensitivity={
            "chain FWHM omega=0.5 (D)": res[0.5],
            "chain FWHM omega=2 (D)": res[2.0],
            "chain ratio": ratio,
            "theory pi/beta omega=0.5 (m1)": float(theory.width(0.5)),
            "theory pi/beta omega=2 (m1)": float(theory.width(2.0)),
            **{f"theory force-FWHM ratio 0.5/2 ({c})": v for c, v in th.items()},
        },
        evidence="(1, omega) and (omega, 1) are the same infinite chain shifted by one "
        "bead, and (omega, 1) is (1, 1/omega) with time scaled by sqrt(omega): "
        "widths in D must be equal at omega and 1/omega. The simulated chain "
        f"gives ratio {ratio:.3f}; the m1-closure theory gives "
        f"{th['m1']:.3f}: the asymmetry is an artefact of reading the PDE from "
        "the m1 equation (the m2 closure gives the mirror image), not a "
        "property of the chain (in R1 units the figure's asymmetry is partly "
        "just D = R1 + R2 changing)",
    )
