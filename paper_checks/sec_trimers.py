"""Section "Chains of Trimers" (Figs. oneoneone, directtrimer, othertrimers).

Conventions: vertical chains with the stated strikers and impact velocities (from the
captions); bead 1 is the first-named material, which is what the captions' bead
materials require (bead 12 PTFE, 20 bronze, 28 steel; bead 7 steel, 17 PTFE). Speeds
"between the first and second sensor": the first two beads shown in each figure (12/20,
7/17); the steel:glass:nylon figure names no beads ("both depicted beads are made of
steel"), so 13 (Fig. directtrimer) and 25 are assumed.
"""

from __future__ import annotations

import numpy as np

from .claims import experiment_row, fwhm_outcome, speed_outcome, statement
from .context import drop_velocity, material_of, rise_fall_asymmetry
from .registry import TOLERANCES, Outcome, check, rounding_tolerance

__all__ = ["SECTION", "TRIMERS"]

SECTION = "Chains of Trimers"

#: name: (materials, cell, beads, striker, velocity, sensors)
TRIMERS = {
    "sbp": ("steel:bronze:ptfe", "1:1:1", 36, "steel", 0.54, [12, 20]),
    "sgn": ("steel:glass:nylon", "1:1:1", 33, "steel", 0.89, [13, 25]),
    "spr": ("steel:ptfe:rubber", "1:1:1", 27, "steel", 1.72, [7, 17]),
}
NAMES = {"sbp": "steel:bronze:PTFE", "sgn": "steel:glass:nylon", "spr": "steel:PTFE:rubber"}


def _tol(value, decimals):
    r = rounding_tolerance(value, decimals)
    t, why = TOLERANCES["speed"]
    return max(r, t), f"max of the quoted rounding ({r:.3g}) and the speed class ({t}): {why}"


def _tolw(value, decimals):
    r = rounding_tolerance(value, decimals)
    t, why = TOLERANCES["fwhm"]
    return max(r, t), f"max of the quoted rounding ({r:.3g}) and the FWHM class ({t}): {why}"


def _summ(ctx, key):
    m, c, n, st, v, s = TRIMERS[key]
    return ctx.summary(m, c, n, s, striker=st, velocity=v)


for _key, _paper, _dec in (("sbp", 160.0, -1), ("sgn", 286.0, 0), ("spr", 56.0, 1)):

    def _make(key, paper, dec):
        m, c, n, st, v, s = TRIMERS[key]
        tol, why = _tol(paper, dec)

        @check(
            f"trimer.{key}.speed",
            section=SECTION,
            location="Figs. oneoneone, othertrimers",
            claim=f"{NAMES[key]} ({n} beads, {st} striker {v} m/s): pulse speed about "
            f"{paper:g} m/s "
            "numerically",
            paper=paper,
            unit="m/s",
            tol=tol,
            reason=why,
            topics=("numerics: trimers",),
        )
        def f(ctx):
            j = s[0]
            eq = [(j, j + 3 * q) for q in (2, 3, 4) if j + 3 * q < n]  # same bead of the cell
            return speed_outcome(
                ctx,
                m,
                c,
                n,
                st,
                v,
                s,
                alt_pairs=eq,
                convention="first and second beads shown in the figure",
            )

        return f

    _make(_key, _paper, _dec)

for _key, _paper, _dec, _unit in (
    ("sbp", 4.3, 1, "particles"),
    ("sbp", 1.4, 1, "cells"),
    ("sgn", 1.6, 1, "cells"),
    ("spr", 1.4, 1, "cells"),
):

    def _makew(key, paper, dec, unit):
        m, c, n, st, v, s = TRIMERS[key]
        tol, why = _tolw(paper, dec)

        @check(
            f"trimer.{key}.fwhm_{unit}",
            section=SECTION,
            location="Sec. Chains of Trimers",
            claim=f"{NAMES[key]}: FWHM about {paper} {unit} numerically",
            paper=paper,
            unit=unit,
            tol=tol,
            reason=why,
            topics=("numerics: trimers",),
        )
        def f(ctx):
            o = fwhm_outcome(ctx, m, c, n, st, v, s)
            if unit == "cells":
                o.computed = o.computed / 3
                o.sensitivity = {
                    k: (x / 3 if isinstance(x, float) else x) for k, x in o.sensitivity.items()
                }
                o.convention += "; divided by 3 beads per cell"
            return o

        return f

    _makew(_key, _paper, _dec, _unit)

for _id, _key, _claim, _paper, _unit, _measure, _sim in (
    (
        "trimer.sbp.speed_exp",
        "sbp",
        "steel:bronze:PTFE: about 115 m/s experimentally",
        115.0,
        "m/s",
        "speed",
        160.0,
    ),
    (
        "trimer.sbp.fwhm_exp",
        "sbp",
        "steel:bronze:PTFE: FWHM about 4.2 particles experimentally",
        4.2,
        "particles",
        "fwhm",
        4.3,
    ),
    (
        "trimer.sgn.speed_exp",
        "sgn",
        "steel:glass:nylon: about 220 m/s experimentally",
        220.0,
        "m/s",
        "speed",
        286.0,
    ),
    (
        "trimer.spr.speed_exp",
        "spr",
        "steel:PTFE:rubber: about 33.9 m/s experimentally",
        33.9,
        "m/s",
        "speed",
        56.0,
    ),
):
    experiment_row(
        _id,
        location="Sec. Chains of Trimers",
        claim=_claim,
        paper=_paper,
        unit=_unit,
        chain=TRIMERS[_key],
        measure=_measure,
        paper_sim=_sim,
        section=SECTION,
        topics=("numerics: trimers",),
    )


for _key, _h, _v in (("sgn", 0.04, 0.89), ("spr", 0.15, 1.72)):

    def _maked(key, h, v):
        @check(
            f"trimer.{key}.drop_height",
            section=SECTION,
            location="Sec. Chains of Trimers vs Fig. othertrimers caption",
            claim=f"{NAMES[key]}: striker dropped from {100 * h:g} cm = impact at {v} m/s",
            paper=v,
            unit="m/s",
            tol=rounding_tolerance(v, 2) + 0.01,
            reason="the caption's rounding plus 1% for drag/friction",
            topics=("numerics: trimers",),
        )
        def f(ctx):
            return Outcome(drop_velocity(h), convention="free fall sqrt(2 g h)")

        return f

    _maked(_key, _h, _v)


@statement(
    "trimer.caption_materials",
    section=SECTION,
    location="Figs. oneoneone, othertrimers, directtrimer captions",
    claim="bead 12 PTFE, 20 bronze, 28 steel (steel:bronze:PTFE); "
    "7 steel, 17 PTFE (steel:PTFE:rubber); 13 steel (steel:glass:nylon)",
    topics=("numerics: trimers",),
)
def _mats(ctx):
    got = {
        "sbp 12": material_of("steel:bronze:ptfe", "1:1:1", 12),
        "sbp 20": material_of("steel:bronze:ptfe", "1:1:1", 20),
        "sbp 28": material_of("steel:bronze:ptfe", "1:1:1", 28),
        "spr 7": material_of("steel:ptfe:rubber", "1:1:1", 7),
        "spr 17": material_of("steel:ptfe:rubber", "1:1:1", 17),
        "sgn 13": material_of("steel:glass:nylon", "1:1:1", 13),
    }
    want = ["ptfe", "bronze", "steel", "steel", "ptfe", "steel"]
    return Outcome(
        list(got.values()) == want, convention="bead 1 = first-named material", sensitivity=got
    )


@statement(
    "trimer.name_typo",
    section=SECTION,
    location="Sec. Chains of Trimers, 2nd-last paragraph",
    claim="'clearly discerned both experimentally and numerically for the steel:bronze:PTFE and "
    "Steel:PTFE:nylon chains'",
    kind="inconsistency",
    topics=("inconsistency",),
)
def _typo(ctx):
    return Outcome(
        False,
        convention="the studied trimers are steel:bronze:PTFE, "
        "steel:glass:nylon, "
        "steel:PTFE:rubber (Sec. Experimental Setup, Table trimerprop)",
        evidence="no steel:PTFE:nylon trimer was studied; steel:glass:nylon is meant",
    )


@statement(
    "trimer.skewness",
    section=SECTION,
    location="Sec. Chains of Trimers",
    claim="pulses are not perfectly symmetric near the top of the chains; the skewness "
    "disappears as the pulse moves down",
    topics=("numerics: trimers",),
)
def _skew(ctx):
    out = {}
    ok = True
    for key in TRIMERS:
        m, c, n, st, v, s = TRIMERS[key]
        r = ctx.run(m, c, n, striker=st, velocity=v)
        early = np.mean([rise_fall_asymmetry(r, j) for j in (4, 5, 6)])
        late = np.mean([rise_fall_asymmetry(r, j) for j in (n - 10, n - 9, n - 8)])
        out[f"{key} rise/fall early (4-6)"] = float(early)
        out[f"{key} rise/fall late"] = float(late)
        ok &= abs(late - 1) < abs(early - 1)
    return Outcome(
        bool(ok),
        convention="rise/fall time ratio at half maximum of F_m(t) (1 = "
        "symmetric), mean over one cell near the top (beads 4-6) and one near the "
        "bottom "
        "(n-10..n-8); all three trimers",
        sensitivity=out,
    )
