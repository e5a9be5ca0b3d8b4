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

from .claims import Quote, chain_numbers, chain_summary, statement
from .context import drop_velocity, formation_bead, peak_table, trailing_ratio
from .registry import Outcome, check, rounding_tolerance

__all__ = ["SECTION"]

SECTION = "Chains of Dimers: 1:1 Dimers"


def _speed(ctx, *chain):
    return chain_summary(ctx, chain)


SP = ("steel:ptfe", "1:1", 38, "steel", 1.37, [13, 24])
ST = ("steel", "1", 38, "steel", 1.37, [13, 24])
SB = ("steel:bronze", "1:1", 38, "steel", 1.21, [13, 24])
PG = ("ptfe:glass", "1:1", 34, "glass", 1.17, [12, 23])
PN = ("ptfe:nylon", "1:1", 33, "ptfe", drop_velocity(0.025), [11, 22])
SR = ("steel:rubber", "1:1", 19, "steel", 1.37, [6, 12])


chain_numbers(
    "dimer11.steel_ptfe",
    SP,
    section=SECTION,
    topics=("numerics: 1:1 dimers",),
    speed=Quote(
        168.1,
        "1:1 steel:PTFE, steel striker 1.37 m/s: 168.1 m/s numerically (sensors 13, 24)",
        "Sec. 1:1 Dimers, last paragraphs",
    ),
    speed_exp=Quote(127.8, "1:1 steel:PTFE: 127.8 m/s experimentally", "Sec. 1:1 Dimers"),
)


@statement(
    "dimer11.steel_ptfe.material_order",
    section=SECTION,
    location="Fig. oneone caption",
    claim="'particle 24 represents a PTFE bead and the other curves represent steel beads' "
    "(fixes bead 1 = steel)",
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


chain_numbers(
    "dimer11.uniform",
    ST,
    section=SECTION,
    topics=("numerics: uniform chain",),
    speed=Quote(
        700.0,
        "uniform steel chain, steel striker 1.37 m/s: 'almost 700 m/s' numerically",
        "Sec. 1:1 Dimers",
        reason="'almost 700' read as 700",
        convention="38 beads and sensors 13/24 assumed (not stated)",
    ),
    fwhm=Quote(
        2.06,
        "uniform chain: FWHM of about 2.06 cells (2.06 beads) numerically",
        "Sec. 1:1 Dimers",
        convention="38-bead steel chain at 1.37 m/s assumed",
    ),
)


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


@statement(
    "dimer11.steel_rubber.wider_slower",
    section=SECTION,
    location="Fig. oneone(c,d)",
    claim="steel:rubber (19 beads): the pulse becomes much wider and slower than in steel:PTFE",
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


chain_numbers(
    "dimer11.steel_bronze",
    SB,
    section=SECTION,
    topics=("numerics: 1:1 dimers",),
    speed=Quote(
        544.0,
        "steel:bronze, steel striker 1.21 m/s (caption): 544.0 m/s numerically",
        "Fig. oneone2(a,b), Sec. 1:1 Dimers",
        alt_velocity={"9.5 cm drop, 1.365 m/s": drop_velocity(0.095)},
        convention="38 beads (2nd paragraph), impact velocity 1.21 m/s from the "
        "caption (a velocity is what the model needs; the 9.5 cm "
        "height contradicts it), sensors 13/24 assumed",
    ),
    fwhm=Quote(2.06, "steel:bronze FWHM 2.06 beads numerically", "Sec. 1:1 Dimers"),
    speed_exp=Quote(499.2, "steel:bronze 499.2 m/s experimentally", "Sec. 1:1 Dimers"),
    fwhm_exp=Quote(2.03, "steel:bronze FWHM 2.03 beads experimentally", "Sec. 1:1 Dimers"),
)


@statement(
    "dimer11.steel_bronze.bead_count",
    section=SECTION,
    location="Sec. 1:1 Dimers, two consecutive paragraphs",
    claim="steel:bronze chain: '33 total particles' and 'included 38 total particles'",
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


chain_numbers(
    "dimer11.ptfe_glass",
    PG,
    section=SECTION,
    topics=("numerics: 1:1 dimers",),
    speed=Quote(
        221.4,
        "PTFE:glass (34 beads), glass striker 1.17 m/s: 221.4 m/s numerically",
        "Fig. oneone2(c,d), Sec. 1:1 Dimers",
        convention="bead 1 PTFE (first named); sensors 12/23 "
        "assumed (Fig. direct shows particle 12)",
    ),
    fwhm=Quote(2.10, "PTFE:glass FWHM 2.10 beads numerically", "Sec. 1:1 Dimers"),
    speed_exp=Quote(151.7, "PTFE:glass 151.7 m/s experimentally", "Sec. 1:1 Dimers"),
    fwhm_exp=Quote(1.99, "PTFE:glass FWHM 1.99 beads experimentally", "Sec. 1:1 Dimers"),
)


@statement(
    "dimer11.ptfe_nylon.difficulty",
    section=SECTION,
    location="Sec. 1:1 Dimers",
    claim="PTFE:nylon (33 beads, PTFE striker dropped from 2.5 cm) has greater difficulty in "
    "forming and supporting solitary waves",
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


@statement(
    "dimer11.similar_mass_width",
    section=SECTION,
    location="Sec. 1:1 Dimers",
    claim="steel:bronze and PTFE:glass (similar masses): width similar to the uniform chain",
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


@statement(
    "dimer11.dimer_width",
    section=SECTION,
    location="Secs. 1:1 Dimers, Comparison",
    claim="dimer (steel:PTFE) FWHM is larger in particles but smaller in cells than the monomer's",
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
