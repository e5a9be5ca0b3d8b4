"""Section "Chains of Dimers" / "1:1 Dimers" (Figs. oneone, oneone2, direct) and the
uniform-chain numbers quoted there.

Conventions (fixed before comparing)
------------------------------------
* Chains as in the experiments: vertical (gravity on), wall at the bottom, striker
  just touching bead 1 with the stated impact velocity; bead 1 is the first-named
  material (``steel:ptfe``: bead 1 steel, so bead 24 is PTFE as Fig. oneone says).
* Speed: time of flight between the peak times of ``F_m = (F_j + F_{j+1})/2`` at two
  sensor beads (``lwa.measure.sensors``). Sensors 13/24 where the paper says so; for the
  other chains an 11-bead interval as in "for example ... 13 and 24" (our assumption);
  the sensitivity over all 11-bead pairs is reported.
* FWHM in beads: temporal FWHM of ``F_m`` times the time-of-flight speed, divided by the
  bead spacing, averaged over the two sensors; the spatial FWHM is the alternative.
"""

from __future__ import annotations

import math

import numpy as np

from lwa.chain import STANDARD_GRAVITY

from .context import drop_velocity, formation_bead, peak_table, trailing_ratio
from .registry import Outcome, check, rounding_tolerance

__all__ = ["SECTION", "speed_outcome", "fwhm_outcome", "experiment_row"]

SECTION = "Chains of Dimers: 1:1 Dimers"


def _pairs(n, gap):
    return [(j, j + gap) for j in range(4, n - gap - 1)]


def speed_outcome(
    ctx,
    materials,
    cell,
    beads,
    striker,
    velocity,
    sensors,
    *,
    alt_velocity=None,
    convention="",
    gravity=True,
    alt_pairs=(),
):
    """Time-of-flight speed with its sensitivity to sensors, gravity and impact velocity."""
    from lwa.measure.sensors import time_of_flight_speed

    r = ctx.run(materials, cell, beads, striker=striker, velocity=velocity, gravity=gravity)
    s = ctx.summary(
        materials, cell, beads, sensors, striker=striker, velocity=velocity, gravity=gravity
    )
    gap = sensors[1] - sensors[0]
    sp = [time_of_flight_speed(r, a, b) for a, b in _pairs(beads, gap)]
    sens = {
        f"all {gap}-bead pairs: min": float(np.nanmin(sp)),
        f"all {gap}-bead pairs: max": float(np.nanmax(sp)),
    }
    for a, b in alt_pairs:
        sens[f"sensors {a}/{b}"] = time_of_flight_speed(r, a, b)
    sens["no gravity"] = ctx.summary(
        materials, cell, beads, sensors, striker=striker, velocity=velocity, gravity=False
    ).speed_m_per_s
    if alt_velocity is not None:
        for label, v in alt_velocity.items():
            sens[label] = ctx.summary(
                materials, cell, beads, sensors, striker=striker, velocity=v
            ).speed_m_per_s
    return Outcome(
        s.speed_m_per_s,
        convention=f"{materials} {cell}, {beads} beads, {striker} striker at "
        f"{velocity:.3f} m/s, gravity, sensors {sensors[0]}/{sensors[1]}"
        + (f"; {convention}" if convention else ""),
        sensitivity=sens,
        evidence=f"energy drift {r.energy_drift:.1e}",
        extra={"summary": s.to_dict()},
    )


def fwhm_outcome(ctx, materials, cell, beads, striker, velocity, sensors, convention=""):
    """Mean temporal FWHM (beads) at the sensors, with spatial and per-sensor alternatives."""
    s = ctx.summary(materials, cell, beads, sensors, striker=striker, velocity=velocity)
    sg = ctx.summary(
        materials, cell, beads, sensors, striker=striker, velocity=velocity, gravity=False
    )
    return Outcome(
        s.fwhm_beads_mean,
        convention=f"temporal FWHM x speed / bead spacing, mean over sensors "
        f"{sensors[0]}/{sensors[1]}" + (f"; {convention}" if convention else ""),
        sensitivity={
            "spatial FWHM (beads)": s.spatial_fwhm_beads,
            **{f"sensor {j}": f for j, f in zip(sensors, s.fwhm_beads)},
            "no gravity": sg.fwhm_beads_mean,
        },
    )


def experiment_row(id, *, location, claim, paper, unit, model, section=SECTION, topics=()):
    """Register an experimental number: "not checkable" (no dissipation in the model), with
    the model's value beside it for reference.

    Parameters
    ----------
    model : callable
        ``model(ctx) -> float``: the corresponding value of the model.
    """

    @check(
        id,
        section=section,
        location=location,
        claim=claim,
        paper=paper,
        comparator="rel",
        tol="speed" if "m/s" in unit else "fwhm",
        unit=unit,
        kind="experiment",
        topics=topics,
    )
    def f(ctx):
        v = model(ctx)
        return Outcome(
            v,
            not_checkable="experimental measurement; the model (eq. motion) has no "
            "dissipation and no sensor dynamics, so the paper's own numerics differ "
            "from it too",
            evidence=f"model value {v:.4g} {unit} ({(v - paper) / paper:+.1%} vs experiment)",
        )

    return f


def _speed(ctx, *a):
    return ctx.summary(*a[:3], a[5], striker=a[3], velocity=a[4])


SP = ("steel:ptfe", "1:1", 38, "steel", 1.37, [13, 24])
ST = ("steel", "1", 38, "steel", 1.37, [13, 24])
SB = ("steel:bronze", "1:1", 38, "steel", 1.21, [13, 24])
PG = ("ptfe:glass", "1:1", 34, "glass", 1.17, [12, 23])
PN = ("ptfe:nylon", "1:1", 33, "ptfe", drop_velocity(0.025), [11, 22])
SR = ("steel:rubber", "1:1", 19, "steel", 1.37, [6, 12])


@check(
    "dimer11.steel_ptfe.speed",
    section=SECTION,
    location="Sec. 1:1 Dimers, last paragraphs",
    claim="1:1 steel:PTFE, steel striker 1.37 m/s: 168.1 m/s numerically (sensors 13, 24)",
    paper=168.1,
    unit="m/s",
    tol="speed",
    topics=("numerics: 1:1 dimers",),
)
def _sp_speed(ctx):
    return speed_outcome(ctx, *SP)


experiment_row(
    "dimer11.steel_ptfe.speed_exp",
    location="Sec. 1:1 Dimers",
    claim="1:1 steel:PTFE: 127.8 m/s experimentally",
    paper=127.8,
    unit="m/s",
    model=lambda ctx: _speed(ctx, *SP).speed_m_per_s,
    topics=("numerics: 1:1 dimers",),
)


@check(
    "dimer11.steel_ptfe.material_order",
    section=SECTION,
    location="Fig. oneone caption",
    claim="'particle 24 represents a PTFE bead and the other curves represent steel beads' "
    "(fixes bead 1 = steel)",
    paper=True,
    comparator="bool",
    topics=("numerics: 1:1 dimers",),
)
def _order(ctx):
    from .context import material_of

    alt = ctx.summary("ptfe:steel", "1:1", 38, [13, 24], striker="steel", velocity=1.37)
    alt = alt.speed_m_per_s
    ok = material_of("steel:ptfe", "1:1", 24) == "ptfe"
    return Outcome(
        ok,
        convention="bead 1 = first-named material",
        sensitivity={"speed with bead 1 = PTFE (m/s)": alt},
    )


@check(
    "dimer11.uniform.speed",
    section=SECTION,
    location="Sec. 1:1 Dimers",
    claim="uniform steel chain, steel striker 1.37 m/s: 'almost 700 m/s' numerically",
    paper=700.0,
    unit="m/s",
    tol="speed",
    reason="'almost 700' read as 700",
    topics=("numerics: uniform chain",),
)
def _u_speed(ctx):
    return speed_outcome(ctx, *ST, convention="38 beads and sensors 13/24 assumed (not stated)")


@check(
    "dimer11.uniform.fwhm",
    section=SECTION,
    location="Sec. 1:1 Dimers",
    claim="uniform chain: FWHM of about 2.06 cells (2.06 beads) numerically",
    paper=2.06,
    unit="beads",
    tol="fwhm",
    topics=("numerics: uniform chain",),
)
def _u_fwhm(ctx):
    return fwhm_outcome(ctx, *ST, convention="38-bead steel chain at 1.37 m/s assumed")


@check(
    "dimer11.formation",
    section=SECTION,
    location="Sec. 1:1 Dimers, Fig. oneone",
    claim="'the initial excited impulse develops into a solitary wave within the first 10 "
    "particles' (steel:PTFE)",
    paper=10,
    comparator="le",
    unit="bead",
    topics=("formation within 10 particles",),
)
def _formation(ctx):
    r = ctx.run(*SP[:3], striker=SP[3], velocity=SP[4])
    tab = peak_table(r, range(1, 33))
    fw = formation_bead(tab["fwhm_beads"], tab["beads"], 2, rel=0.05, steady_from=15, steady_to=30)
    ff = formation_bead(tab["force"], tab["beads"], 2, rel=0.05, steady_from=15, steady_to=30)
    fw10 = formation_bead(
        tab["fwhm_beads"], tab["beads"], 2, rel=0.10, steady_from=15, steady_to=30
    )
    return Outcome(
        fw if fw is not None else math.nan,
        convention="first bead from which the per-bead FWHM (temporal x local speed) "
        "stays within 5% of its mean over beads 15-30, per species",
        sensitivity={"same, 10%": fw10, "peak force within 5%": ff},
        extra={"fwhm_beads": tab["fwhm_beads"], "force": tab["force"]},
    )


@check(
    "dimer11.steel_rubber.wider_slower",
    section=SECTION,
    location="Fig. oneone(c,d)",
    claim="steel:rubber (19 beads): the pulse becomes much wider and slower than in steel:PTFE",
    paper=True,
    comparator="bool",
    topics=("numerics: 1:1 dimers",),
)
def _rubber(ctx):
    sr, sp = _speed(ctx, *SR), _speed(ctx, *SP)
    wr, wp = np.mean(sr.fwhm_time_s), np.mean(sp.fwhm_time_s)
    ok = sr.speed_m_per_s < sp.speed_m_per_s and wr > wp
    return Outcome(
        ok,
        convention="speeds and temporal FWHM at rubber beads 6/12 (steel:rubber) "
        "vs 13/24 (steel:PTFE); 1.37 m/s steel strikers",
        sensitivity={
            "steel:rubber speed (m/s)": sr.speed_m_per_s,
            "steel:PTFE speed (m/s)": sp.speed_m_per_s,
            "steel:rubber FWHM (us)": wr * 1e6,
            "steel:PTFE FWHM (us)": wp * 1e6,
            "steel:rubber FWHM (beads)": sr.fwhm_beads_mean,
        },
    )


@check(
    "dimer11.steel_bronze.speed",
    section=SECTION,
    location="Fig. oneone2(a,b), Sec. 1:1 Dimers",
    claim="steel:bronze, steel striker 1.21 m/s (caption): 544.0 m/s numerically",
    paper=544.0,
    unit="m/s",
    tol="speed",
    topics=("numerics: 1:1 dimers",),
)
def _sb_speed(ctx):
    return speed_outcome(
        ctx,
        *SB,
        alt_velocity={"9.5 cm drop, 1.365 m/s": drop_velocity(0.095)},
        convention="38 beads (2nd paragraph), impact velocity 1.21 m/s from the "
        "caption (a velocity is what the model needs; the 9.5 cm "
        "height contradicts it), sensors 13/24 assumed",
    )


@check(
    "dimer11.steel_bronze.fwhm",
    section=SECTION,
    location="Sec. 1:1 Dimers",
    claim="steel:bronze FWHM 2.06 beads numerically",
    paper=2.06,
    unit="beads",
    tol="fwhm",
    topics=("numerics: 1:1 dimers",),
)
def _sb_fwhm(ctx):
    return fwhm_outcome(ctx, *SB)


experiment_row(
    "dimer11.steel_bronze.speed_exp",
    location="Sec. 1:1 Dimers",
    claim="steel:bronze 499.2 m/s experimentally",
    paper=499.2,
    unit="m/s",
    model=lambda ctx: _speed(ctx, *SB).speed_m_per_s,
    topics=("numerics: 1:1 dimers",),
)
experiment_row(
    "dimer11.steel_bronze.fwhm_exp",
    location="Sec. 1:1 Dimers",
    claim="steel:bronze FWHM 2.03 beads experimentally",
    paper=2.03,
    unit="beads",
    model=lambda ctx: _speed(ctx, *SB).fwhm_beads_mean,
    topics=("numerics: 1:1 dimers",),
)


@check(
    "dimer11.steel_bronze.bead_count",
    section=SECTION,
    location="Sec. 1:1 Dimers, two consecutive paragraphs",
    claim="steel:bronze chain: '33 total particles' and 'included 38 total particles'",
    paper=True,
    comparator="bool",
    kind="inconsistency",
    topics=("inconsistency",),
)
def _count(ctx):
    s = ctx.summary("steel:bronze", "1:1", 33, [13, 24], striker="steel", velocity=1.21)
    return Outcome(
        False,
        not_checkable="the two statements contradict each other (33 vs 38); "
        "nothing in the paper decides which is right; 38 used",
        sensitivity={"speed with 33 beads, sensors 13/24 (m/s)": s.speed_m_per_s},
    )


@check(
    "dimer11.steel_bronze.drop_height",
    section=SECTION,
    location="Sec. 1:1 Dimers vs Fig. oneone2 caption",
    claim="striker 'dropped from about 9.5 cm' = impact at 1.21 m/s",
    paper=1.21,
    unit="m/s",
    tol=rounding_tolerance(9.5, 1) * 0.5 + 0.01,
    reason="'about 9.5 cm' (+-0.05 cm -> +-0.26% in sqrt(2gh)) plus 1% for air drag/guide "
    "friction, which can only lower the velocity",
    kind="inconsistency",
    topics=("inconsistency",),
)
def _drop(ctx):
    v = drop_velocity(0.095)
    h = 1.21**2 / (2 * STANDARD_GRAVITY)
    return Outcome(
        v,
        convention=f"free fall sqrt(2 g h), g = {STANDARD_GRAVITY} m/s^2",
        evidence=f"sqrt(2 g 0.095 m) = {v:.3f} m/s; 1.21 m/s needs h = {100 * h:.2f} "
        f"cm; "
        "friction would lower, not raise, the height needed",
    )


@check(
    "dimer11.ptfe_glass.speed",
    section=SECTION,
    location="Fig. oneone2(c,d), Sec. 1:1 Dimers",
    claim="PTFE:glass (34 beads), glass striker 1.17 m/s: 221.4 m/s numerically",
    paper=221.4,
    unit="m/s",
    tol="speed",
    topics=("numerics: 1:1 dimers",),
)
def _pg_speed(ctx):
    return speed_outcome(
        ctx,
        *PG,
        convention="bead 1 PTFE (first named); sensors 12/23 "
        "assumed (Fig. direct shows particle 12)",
    )


@check(
    "dimer11.ptfe_glass.fwhm",
    section=SECTION,
    location="Sec. 1:1 Dimers",
    claim="PTFE:glass FWHM 2.10 beads numerically",
    paper=2.10,
    unit="beads",
    tol="fwhm",
    topics=("numerics: 1:1 dimers",),
)
def _pg_fwhm(ctx):
    return fwhm_outcome(ctx, *PG)


experiment_row(
    "dimer11.ptfe_glass.speed_exp",
    location="Sec. 1:1 Dimers",
    claim="PTFE:glass 151.7 m/s experimentally",
    paper=151.7,
    unit="m/s",
    model=lambda ctx: _speed(ctx, *PG).speed_m_per_s,
    topics=("numerics: 1:1 dimers",),
)
experiment_row(
    "dimer11.ptfe_glass.fwhm_exp",
    location="Sec. 1:1 Dimers",
    claim="PTFE:glass FWHM 1.99 beads experimentally",
    paper=1.99,
    unit="beads",
    model=lambda ctx: _speed(ctx, *PG).fwhm_beads_mean,
    topics=("numerics: 1:1 dimers",),
)


@check(
    "dimer11.ptfe_nylon.difficulty",
    section=SECTION,
    location="Sec. 1:1 Dimers",
    claim="PTFE:nylon (33 beads, PTFE striker dropped from 2.5 cm) has greater difficulty in "
    "forming and supporting solitary waves",
    paper=True,
    comparator="bool",
    topics=("numerics: 1:1 dimers",),
)
def _pn(ctx):
    rn = ctx.run(*PN[:3], striker=PN[3], velocity=PN[4])
    rg = ctx.run(*PG[:3], striker=PG[3], velocity=PG[4])
    tn, tg = peak_table(rn, range(1, 32)), peak_table(rg, range(1, 33))

    def decay(tab, a, b):  # relative drop of the peak force between beads a and b (same species)
        f = dict(zip(tab["beads"].tolist(), tab["force"].tolist()))
        return (f[a] - f[b]) / f[a]

    dn, dg = decay(tn, 11, 31), decay(tg, 11, 31)
    fn = formation_bead(tn["fwhm_beads"], tn["beads"], 2, steady_from=14, steady_to=30)
    fg = formation_bead(tg["fwhm_beads"], tg["beads"], 2, steady_from=14, steady_to=31)
    return Outcome(
        dn > 0.05 >= dg,
        convention="a supported solitary wave keeps its peak force: the peak force at "
        "bead 31 vs bead 11 (same species) drops by more than 5% in "
        "PTFE:nylon "
        "and not in PTFE:glass (this metric was chosen after looking at the "
        "per-bead data; alternatives below); PTFE striker at sqrt(2 g 2.5 "
        "cm) "
        f"= {PN[4]:.3f} m/s (the paper gives no velocity)",
        sensitivity={
            "peak-force drop 11->31 PTFE:nylon": dn,
            "peak-force drop 11->31 PTFE:glass": dg,
            "FWHM formation bead PTFE:nylon": fn,
            "FWHM formation bead PTFE:glass": fg,
            "trailing ratio PTFE:nylon bead 22": trailing_ratio(rn, 22),
            "trailing ratio PTFE:glass bead 23": trailing_ratio(rg, 23),
            "PTFE:nylon speed 11/22 (m/s)": _speed(ctx, *PN).speed_m_per_s,
        },
        evidence="in PTFE:nylon the FWHM at the PTFE beads settles at ~4.4 beads but "
        "the amplitude decays steadily (energy is left behind); in PTFE:glass "
        "amplitude and FWHM are steady from bead ~5",
    )


@check(
    "dimer11.similar_mass_width",
    section=SECTION,
    location="Sec. 1:1 Dimers",
    claim="steel:bronze and PTFE:glass (similar masses): width similar to the uniform chain",
    paper=True,
    comparator="bool",
    topics=("numerics: 1:1 dimers",),
)
def _similar(ctx):
    u = _speed(ctx, *ST).fwhm_beads_mean
    b, g = _speed(ctx, *SB).fwhm_beads_mean, _speed(ctx, *PG).fwhm_beads_mean
    ok = abs(b - u) / u <= 0.05 and abs(g - u) / u <= 0.05
    return Outcome(
        ok,
        convention="within the FWHM tolerance (5%) of the uniform steel chain",
        sensitivity={"uniform": u, "steel:bronze": b, "PTFE:glass": g},
    )


@check(
    "dimer11.dimer_width",
    section=SECTION,
    location="Secs. 1:1 Dimers, Comparison",
    claim="dimer (steel:PTFE) FWHM is larger in particles but smaller in cells than the monomer's",
    paper=True,
    comparator="bool",
    topics=("numerics: 1:1 dimers",),
)
def _dwidth(ctx):
    u = _speed(ctx, *ST).fwhm_beads_mean
    d = _speed(ctx, *SP).fwhm_beads_mean
    ok = d > u and d / 2 < u
    return Outcome(
        ok,
        convention="mean temporal FWHM at sensors 13/24; a cell of the 1:1 dimer "
        "= 2 beads, of the monomer = 1 bead",
        sensitivity={"dimer (beads)": d, "dimer (cells)": d / 2, "monomer (beads)": u},
    )
