"""Sections "Experimental Setup" and "Numerical simulations": Table parameters, eq. motion,
eq. staticsetup, eq. equilib.
"""

from __future__ import annotations

import math

import numpy as np

from lwa.chain import STANDARD_GRAVITY

from .claims import statement
from .registry import Outcome, check

__all__ = ["SECTION", "PAPER_TABLE"]

SECTION = "Numerical simulations"

#: Table parameters: mass (kg), E (Pa), nu.
PAPER_TABLE = {
    "steel": (0.45e-3, 193e9, 0.3),
    "ptfe": (0.123e-3, 1.46e9, 0.46),
    "rubber": (0.08e-3, 30e6, 0.49),
    "bronze": (0.48e-3, 76e9, 0.414),
    "glass": (0.137e-3, 62e9, 0.2),
    "nylon": (0.0612e-3, 3.55e9, 0.4),
}


@statement(
    "setup.table_parameters",
    section="Experimental Setup",
    location="Table parameters",
    claim="mass, E, nu of the six materials; all spheres 4.76 mm in diameter",
    topics=("numerics setup",),
)
def _table(ctx):
    from lwa.chain import MATERIALS

    bad = []
    dens = {}
    for name, (m, E, nu) in PAPER_TABLE.items():
        mat = MATERIALS[name]
        if not (
            math.isclose(mat.mass, m, rel_tol=1e-12)
            and math.isclose(mat.youngs_modulus, E)
            and math.isclose(mat.poisson_ratio, nu)
            and math.isclose(mat.diameter, 4.76e-3)
        ):
            bad.append(name)
        dens[name] = m / (4 / 3 * math.pi * (2.38e-3) ** 3)
    return Outcome(
        not bad,
        convention="lwa.chain.MATERIALS against the table",
        sensitivity={f"implied density {n} (kg/m^3)": round(v) for n, v in dens.items()},
        evidence="implied densities are those of the named materials (steel ~8000, "
        "PTFE ~2200, bronze ~8500, glass ~2400, nylon ~1100, neoprene ~1400): "
        "the masses are consistent with 4.76 mm spheres" + (f"; mismatches: {bad}" if bad else ""),
    )


@statement(
    "setup.staticsetup_units",
    section=SECTION,
    location="eq. staticsetup",
    claim="F_2 = m_n A_{n,n+1} (u_n - u_{n+1})^{3/2} is the wall force balancing F_1 = sum m_j g",
    kind="inconsistency",
    topics=("inconsistency",),
)
def _units(ctx):
    from lwa.chain import hertz_chain, static_state

    ch = hertz_chain("steel:ptfe", "1:1", 38)
    st = static_state(ch)
    n = ch.n_beads
    W = float(ch.masses[1:].sum() * STANDARD_GRAVITY)
    hertz = float(ch.stiffness[n] * st.overlaps[n] ** 1.5)
    with_m = hertz * float(ch.masses[n])
    return Outcome(
        False,
        convention="units: A in N/m^(3/2), so A delta^(3/2) is N and m_n A delta^(3/2) is kg N",
        sensitivity={
            "sum m g (N)": W,
            "A delta^1.5 at the solved overlap (N)": hertz,
            "m_n A delta^1.5 (kg N)": with_m,
        },
        evidence="the factor m_n makes F_2 dimensionally a mass times a force; eq. "
        "equilib (the paper's own solution) drops it, i.e. uses F_2 = A "
        "delta^(3/2); "
        "with that F_2 the static balance closes exactly (next row)",
    )


@check(
    "setup.equilib",
    section=SECTION,
    location="eq. equilib",
    claim="u_n = (sum_j m_j g / A_{n,n+1})^(2/3) + u_{n+1}, then bead by bead upwards",
    paper=0.0,
    comparator="abs",
    tol="float",
    topics=("numerics setup",),
)
def _equilib(ctx):
    from lwa.chain import hertz_chain, static_residual, static_state

    ch = hertz_chain("steel:ptfe", "1:1", 38)
    st = static_state(ch)
    n = ch.n_beads
    u_n = (ch.masses[1:].sum() * STANDARD_GRAVITY / ch.stiffness[n]) ** (2 / 3)
    rel = abs(u_n - st.displacements[n]) / u_n
    res = np.abs(static_residual(ch, st.displacements)[1:]).max() / (
        ch.masses[1] * STANDARD_GRAVITY
    )
    return Outcome(
        float(max(rel, res)),
        convention="lwa.chain.static_state (sum over beads 1..n, "
        "striker excluded: it starts just touching bead 1)",
        sensitivity={
            "u_n (m)": float(st.displacements[n]),
            "max net static force / bead weight": float(res),
        },
    )


@statement(
    "setup.delta1_striker",
    section=SECTION,
    location="eq. motion",
    claim="delta_1 = 0, while 'the particle j = 0 represents the steel striker'",
    kind="inconsistency",
    topics=("inconsistency",),
)
def _delta1(ctx):
    r = ctx.run("steel:ptfe", "1:1", 38)
    f01 = float(r.contact_force(0).max())
    return Outcome(
        False,
        convention="lwa.chain uses delta_1 = max(y_0 - y_1, 0) (striker-bead 1 contact)",
        sensitivity={"peak striker-bead1 force (N)": f01},
        evidence="with delta_1 = 0 the striker never touches bead 1 and no wave is "
        f"launched; the striker contact carries {f01:.1f} N in the 1:1 "
        "steel:PTFE run. delta_1 must be max(y_0 - y_1, 0) for j = 1 "
        "(the index range j in {2..n} should read {1..n})",
    )


@statement(
    "setup.sensor_beads",
    section="Chains of Dimers",
    location="Secs. 1:1 Dimers, Comparison",
    claim="sensor beads used for speeds and F_m",
    kind="inconsistency",
    topics=("inconsistency",),
)
def _sensors(ctx):
    return Outcome(
        False,
        not_checkable="the paper states sensors 13 and 24 for the 1:1 "
        "steel:PTFE speed and 15 and 34 for the force-speed scaling, and none for the "
        "other chains: the conventions are ours (see each row) and their sensitivity "
        "is reported",
        evidence="13/24 (Sec. 1:1 Dimers), 15/34 (Sec. Comparison); Fig. captions show "
        "yet other beads (12, 20, 28 for the trimer; 14, 27 and 14, 26 for "
        "1:N2)",
    )
