"""Section "Comparison between experiments, numerical simulations, and theory"
(Fig. compare): the force-speed scaling and the FWHM evolution with the three theory
lines and the quoted errors (22.8%, 9.2%, 2.5%).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from .claims import statement
from .context import drop_velocity, fit_exponent, formation_bead, peak_table
from .registry import Outcome, check, rounding_tolerance

__all__ = [
    "SECTION",
    "HEIGHTS",
    "scaling_sweep",
    "fwhm_profile",
    "theory_lines",
    "error_table",
    "common_average_spread",
]

SECTION = "Comparison between experiments, numerical simulations, and theory"

#: Drop heights (m) of the force-speed sweep: "between 0 m and 1.2 m" (0 excluded: no wave).
HEIGHTS = (0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2)
OMEGA_PTFE = 0.123 / 0.45
QUOTED = {"equal": 0.228, "heavy": 0.092, "true": 0.025}


def scaling_sweep(
    ctx,
    materials="steel:ptfe",
    cell="1:1",
    gravity=False,
    beads=38,
    sensors=(15, 34),
    heights=HEIGHTS,
):
    """F_m = (F_15 + F_34)/2 and the time-of-flight speed 15 -> 34 for each drop height.

    Returns
    -------
    dict
        ``heights, velocity, force, speed, gamma``.
    """
    F, V = [], []
    for h in heights:
        s = ctx.summary(
            materials,
            cell,
            beads,
            sensors,
            striker="steel",
            velocity=drop_velocity(h),
            gravity=gravity,
        )
        F.append(float(np.mean(s.peak_force_N)))
        V.append(s.speed_m_per_s)
    F, V = np.array(F), np.array(V)
    return {
        "heights": np.array(heights),
        "velocity": [drop_velocity(h) for h in heights],
        "force": F,
        "speed": V,
        "gamma": fit_exponent(F, V),
    }


def _gamma_row(ctx, materials, cell, gravity):
    d = scaling_sweep(ctx, materials, cell, gravity)
    ctx.figures[f"scaling_{materials}_{cell}_{'g' if gravity else 'nog'}"] = d
    hi = scaling_sweep(ctx, materials, cell, gravity, heights=HEIGHTS[4:])
    lo = scaling_sweep(ctx, materials, cell, gravity, heights=HEIGHTS[:6])
    alt = scaling_sweep(ctx, materials, cell, gravity, sensors=(13, 24))
    return d, {
        "heights 0.1-1.2 m": hi["gamma"],
        "heights 0.005-0.2 m": lo["gamma"],
        "sensors 13/24": alt["gamma"],
    }


@check(
    "comparison.gamma_no_gravity",
    section=SECTION,
    location="Fig. compare(a)",
    claim="numerics without gravity (38-bead 1:1 steel:PTFE, F_m = (F_15+F_34)/2, drops "
    "0-1.2 m): V_s ~ F_m^0.1666",
    paper=0.1666,
    tol="exponent",
    topics=("V_s ~ F_m^0.1666",),
)
def _g0(ctx):
    d, sens = _gamma_row(ctx, "steel:ptfe", "1:1", False)
    return Outcome(
        d["gamma"],
        convention="least-squares slope of ln V vs ln F_m over 11 drop "
        "heights 5 mm-1.2 m (v = sqrt(2gh)), steel striker, sensors 15/34",
        sensitivity=sens,
        extra={"force": d["force"], "speed": d["speed"]},
        evidence="without gravity or precompression the Hertz chain is scale-invariant "
        "(u -> lambda u, t -> lambda^(-1/4) t maps solutions to solutions), so "
        "V ~ F^(1/6) holds exactly for any chain length and any mass "
        "pattern: the "
        "agreement is a symmetry of eq. motion, not a test of the "
        "long-wavelength "
        "theory (the fit gives 1/6 to ~1e-12)",
    )


@statement(
    "comparison.gamma_gravity_lower",
    section=SECTION,
    location="Fig. compare(a)",
    claim="the inclusion of gravity decreases the exponent gamma",
    topics=("V_s ~ F_m^0.1666",),
)
def _gg(ctx):
    g = scaling_sweep(ctx, gravity=True)
    ctx.figures["scaling_steel:ptfe_1:1_g"] = g
    n = scaling_sweep(ctx, gravity=False)
    return Outcome(
        g["gamma"] < n["gamma"],
        convention="same sweep with and without gravity",
        sensitivity={"gamma with gravity": g["gamma"], "gamma without": n["gamma"]},
    )


@statement(
    "comparison.gravity_rubber",
    section=SECTION,
    location="Fig. compare(a)",
    claim="gravity has a larger effect on the exponent in dimers with very light particles "
    "(steel:rubber) than in steel:PTFE",
    topics=("V_s ~ F_m^0.1666",),
)
def _gr(ctx):
    dp = scaling_sweep(ctx, gravity=False)["gamma"] - scaling_sweep(ctx, gravity=True)["gamma"]
    r0 = scaling_sweep(ctx, "steel:rubber", gravity=False)
    r1 = scaling_sweep(ctx, "steel:rubber", gravity=True)
    dr = r0["gamma"] - r1["gamma"]
    return Outcome(
        dr > dp,
        convention="38-bead 1:1 chains, same sweep; effect = gamma(no g) - gamma(g)",
        sensitivity={
            "steel:PTFE drop": dp,
            "steel:rubber drop": dr,
            "steel:rubber gamma no g": r0["gamma"],
            "steel:rubber gamma g": r1["gamma"],
        },
    )


for _mat, _cell in (
    ("steel:ptfe", "2:1"),
    ("steel:ptfe", "5:1"),
    ("steel:bronze:ptfe", "1:1:1"),
    ("steel:glass:nylon", "1:1:1"),
    ("steel:ptfe:rubber", "1:1:1"),
):

    def _make(mat, cell):
        @check(
            f"comparison.gamma_{mat.replace(':', '_')}_{cell.replace(':', '')}",
            section=SECTION,
            location="Fig. compare(a), text",
            claim=f"the same force-velocity scaling V_s ~ "
            f"F_m^(1/6) "
            f"holds for {mat} {cell} (numerics)",
            paper=1 / 6,
            tol="exponent",
            topics=("V_s ~ F_m^0.1666",),
        )
        def f(ctx):
            d = scaling_sweep(ctx, mat, cell, gravity=False)
            g = scaling_sweep(ctx, mat, cell, gravity=True)
            return Outcome(
                d["gamma"],
                convention="38 beads, no gravity, sensors 15/34, same sweep",
                sensitivity={"with gravity": g["gamma"]},
            )

        return f

    _make(_mat, _cell)


# --- FWHM evolution -------------------------------------------------------------------
def fwhm_profile(ctx):
    """Per-bead FWHM (beads) of the 38-bead 1:1 steel:PTFE chain at 1.37 m/s (gravity).

    ``fwhm_beads``: temporal FWHM x local speed; ``spatial_fwhm``: FWHM of the profile
    j -> F_m(j) at the instant the pulse peaks on each bead.
    """
    from lwa.measure.sensors import spatial_fwhm_at

    r = ctx.run("steel:ptfe", "1:1", 38, striker="steel", velocity=1.37)
    tab = peak_table(r, range(1, 38))
    tab["spatial_fwhm"] = np.array(
        [spatial_fwhm_at(r, float(t)) if np.isfinite(t) else np.nan for t in tab["time"]]
    )
    ctx.figures["fwhm_profile"] = tab
    return tab


def theory_lines(kind="force"):
    """Theory FWHM (in beads = D) for m1 = m2, m1 >> m2 and the steel:PTFE ratio."""
    from lwa import theory

    f = {
        "sensor": theory.fwhm_sensor,
        "force": theory.fwhm_force,
        "strain": theory.fwhm_strain,
        "support": theory.width,
    }[kind]
    return {"equal": float(f(1.0)), "heavy": float(f(0.0)), "true": float(f(OMEGA_PTFE))}


def _averages(tab):
    b, w = tab["beads"], tab["fwhm_beads"]
    ok = np.isfinite(w)
    return {
        "beads 4-34": float(np.mean(w[ok & (b >= 4) & (b <= 34)])),
        "beads 1-37": float(np.mean(w[ok])),
        "beads 6-34": float(np.mean(w[ok & (b >= 6) & (b <= 34)])),
        "median 4-34": float(np.median(w[ok & (b >= 4) & (b <= 34)])),
        "steel beads 4-34": float(np.mean(w[ok & (b >= 4) & (b <= 34) & (b % 2 == 1)])),
        "PTFE beads 4-34": float(np.mean(w[ok & (b >= 4) & (b <= 34) & (b % 2 == 0)])),
        "spatial FWHM, beads 4-34": float(np.nanmean(tab["spatial_fwhm"][(b >= 4) & (b <= 34)])),
    }


def error_table(ctx) -> list:
    """All (theory definition, average, denominator) combinations and their three errors."""
    avgs = _averages(fwhm_profile(ctx))
    out = []
    for kind in ("sensor", "force", "strain", "support"):
        T = theory_lines(kind)
        for an, A in avgs.items():
            for den in ("average", "theory"):
                e = {k: abs(T[k] - A) / (A if den == "average" else T[k]) for k in T}
                dist = max(abs(e[k] - QUOTED[k]) for k in T)
                out.append(
                    {
                        "theory": kind,
                        "average": an,
                        "denominator": den,
                        "A": A,
                        **{f"err_{k}": e[k] for k in T},
                        "max_dev_from_quoted": dist,
                    }
                )
    return out


def main_row(tab, theory="sensor") -> dict:
    """The main combination of :func:`error_table`: mean over beads 4-34, error relative
    to the average, theory line ``theory`` (the sensor-force line by default)."""
    return next(
        r
        for r in tab
        if r["theory"] == theory and r["average"] == "beads 4-34" and r["denominator"] == "average"
    )


def common_average_spread(kind="force") -> float:
    """Smallest relative spread of the averages implied by the three quoted errors.

    For each theory line T_i and quoted error e_i, the average must be T_i/(1 +- e_i)
    (error relative to the average) or T_i (1 -+ e_i) (relative to the theory). If the
    smallest spread over all sign choices is large, no single average is consistent with
    the three quoted errors, whatever the averaging.
    """
    T = theory_lines(kind)
    best = math.inf
    for den in ("average", "theory"):
        for s in itertools.product((1, -1), repeat=3):
            A = [
                T[k] / (1 + si * QUOTED[k]) if den == "average" else T[k] * (1 - si * QUOTED[k])
                for k, si in zip(("equal", "heavy", "true"), s)
            ]
            best = min(best, (max(A) - min(A)) / np.mean(A))
    return float(best)


_LINES = {
    "equal": ("m1 = m2", "line (3)"),
    "heavy": ("m1 >> m2", "line (1)"),
    "true": ("the correct mass ratio", "line (2)"),
}
for _key, (_txt, _line) in _LINES.items():

    def _make_err(key, txt, line):
        @check(
            f"comparison.fwhm_error_{key}",
            section=SECTION,
            location=f"Fig. compare(b), {line}",
            claim=f"relative error of the theoretical FWHM vs the computational-average FWHM: "
            f"{100 * QUOTED[key]:.1f}% for {txt}",
            paper=QUOTED[key],
            comparator="abs",
            tol=0.0005 + 0.0025,
            reason="half a unit of the quoted 0.1% (0.05%) plus 0.25% for "
            "the unstated measurement details (the FWHM tolerance of 5% moves the error by "
            "~5 points, so this is deliberately the quoted precision, not the FWHM tolerance)",
            topics=("FWHM errors 22.8/9.2/2.5",),
        )
        def f(ctx):
            tab = error_table(ctx)
            main = main_row(tab, "sensor")
            best = min(tab, key=lambda r: abs(r[f"err_{key}"] - QUOTED[key]))
            allbest = min(tab, key=lambda r: r["max_dev_from_quoted"])
            return Outcome(
                main[f"err_{key}"],
                convention="theory line = FWHM of the sensor force F_m = (F(xi - D/2) + "
                "F(xi + D/2))/2 of the arch, F ~ (D v)^k (lwa.theory.fwhm_sensor: the "
                "numerics measure F_m, the mean of a bead's two contacts, which is wider "
                "than one contact force), m1-closure, omega = 0.123/0.45; average = "
                "mean "
                "per-bead temporal FWHM x local speed over beads 4-34 "
                "(steady "
                "from bead 4, before the wall); error relative to the "
                "average",
                sensitivity={
                    "closest single combination": f"{best['theory']}, "
                    f"{best['average']}, "
                    f"/{best['denominator']}: {best[f'err_{key}']:.4f}",
                    "best simultaneous fit of all three errors": f"{allbest['theory']}, "
                    f"{allbest['average']}, /{allbest['denominator']}: "
                    f"{allbest['err_equal']:.3f}/{allbest['err_heavy']:.3f}/"
                    f"{allbest['err_true']:.3f}",
                    "average (beads)": main["A"],
                    "theory line, sensor F_m (beads)": theory_lines("sensor")[key],
                    "theory line, contact force (beads)": theory_lines("force")[key],
                    "error with the contact-force line": main_row(tab, "force")[f"err_{key}"],
                },
                extra={"table": tab},
            )

        return f

    _make_err(_key, _txt, _line)


@statement(
    "comparison.fwhm_errors_consistent",
    section=SECTION,
    location="Fig. compare(b)",
    claim="the three errors 22.8%, 9.2%, 2.5% refer to one computational-average FWHM",
    kind="inconsistency",
    topics=("FWHM errors 22.8/9.2/2.5", "inconsistency"),
)
def _consistent(ctx):
    spreads = {k: common_average_spread(k) for k in ("sensor", "force", "strain", "support")}
    ok = min(spreads.values()) <= 0.01
    return Outcome(
        ok,
        convention="for every theory-line definition proportional to 1/beta "
        "(force or "
        "strain FWHM, support pi/beta) the m1 >> m2 line is exactly twice the m1 = m2 "
        "line "
        "(beta(0) = beta(1)/2, as the paper states); the average implied by each quoted "
        "error is T/(1 +- e) or T(1 -+ e)",
        sensitivity={f"smallest spread of implied averages ({k})": v for k, v in spreads.items()},
        evidence="with T_heavy = 2 T_equal the quoted errors need T_heavy/T_equal in "
        "{1.415, 0.889, 1.176, 0.739} (error / average) or {0.850, 0.707, "
        "1.352, "
        "1.125} (error / theory), never 2: no single average, whatever its "
        "definition, gives 22.8% and 9.2% at once. The sensor-F_m line (not "
        "proportional to 1/beta) has T_heavy/T_equal = 1.55, closer but still outside "
        "those sets (its smallest spread is in the sensitivity)",
    )


@statement(
    "comparison.fwhm_best_true_ratio",
    section=SECTION,
    location="Fig. compare(b)",
    claim="the average FWHM is best captured by the theory with the correct mass ratio",
    topics=("FWHM errors 22.8/9.2/2.5",),
)
def _best(ctx):
    tab = error_table(ctx)
    main = main_row(tab, "sensor")
    wins = sum(1 for r in tab if r["err_true"] < min(r["err_equal"], r["err_heavy"]))
    return Outcome(
        main["err_true"] < min(main["err_equal"], main["err_heavy"]),
        convention="main combination of comparison.fwhm_error_*",
        sensitivity={
            "combinations where the true ratio is best": f"{wins}/{len(tab)}",
            **{f"err {k}": main[f"err_{k}"] for k in ("equal", "heavy", "true")},
        },
    )


@check(
    "comparison.fwhm_steady_bead4",
    section=SECTION,
    location="Fig. compare(b)",
    claim="the numerical simulations achieve a nearly-steady FWHM value by about the 4th bead",
    paper=4,
    comparator="le",
    tol=rounding_tolerance(4, 0),
    unit="bead",
    reason="'about the 4th': half a bead",
    topics=("steady FWHM by 4th bead",),
)
def _steady(ctx):
    tab = fwhm_profile(ctx)
    out = {}
    for rel in (0.05, 0.10, 0.20):
        out[f"within {int(100 * rel)}%"] = formation_bead(
            tab["fwhm_beads"], tab["beads"], 2, rel=rel, steady_from=15, steady_to=34
        )
    main = out["within 10%"]
    return Outcome(
        main if main is not None else math.nan,
        convention="first bead from which the per-bead FWHM stays within 10% of its "
        "per-species mean over beads 15-34 ('nearly steady')",
        sensitivity=out,
        extra={"fwhm": tab["fwhm_beads"]},
    )


@statement(
    "comparison.forces_alternate",
    section=SECTION,
    location="Fig. compare(b)",
    claim="the maximum dynamic forces alternate from one bead to the next (different materials)",
    topics=("FWHM errors 22.8/9.2/2.5",),
)
def _alt(ctx):
    tab = fwhm_profile(ctx)
    f = tab["force"][(tab["beads"] >= 4) & (tab["beads"] <= 34)]
    d = np.sign(np.diff(f))
    ok = bool(np.all(d[1:] * d[:-1] < 0))
    return Outcome(ok, convention="signs of successive differences of the peak F_m, beads 4-34")


@check(
    "comparison.dashed_E06",
    section=SECTION,
    location="Fig. compare(a) caption",
    claim="dashed curve: numerics with E = 0.6 GPa for PTFE",
    paper="curve",
    comparator="none",
    topics=("V_s ~ F_m^0.1666",),
)
def _dashed(ctx):
    return Outcome(
        None,
        not_checkable="a figure curve without numbers; a custom Material with "
        "E = 0.6 GPa could be swept, but there is no value to compare with",
    )
