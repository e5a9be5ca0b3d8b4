"""The kinds of claim that recur across the sections, registered in one place.

* :func:`statement`: a qualitative yes/no claim of the paper (``paper=True``, compared
  as a bool).
* :func:`chain_numbers`: the numbers the paper quotes for one simulated chain (pulse
  speed, FWHM in beads) and the experimental numbers beside them, as the rows
  ``PREFIX.speed``, ``PREFIX.fwhm``, ``PREFIX.speed_exp`` and ``PREFIX.fwhm_exp``, with
  their tolerance classes and the measurements :func:`speed_outcome` and
  :func:`fwhm_outcome`.
* :func:`experiment_row`: one experimental number, predicted by the dissipative chain
  fitted once on steel:PTFE (:mod:`paper_checks.experiments`).

A chain is the tuple ``(materials, cell, beads, striker, velocity, sensors)``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .registry import Outcome, check

__all__ = [
    "Quote",
    "statement",
    "chain_numbers",
    "chain_summary",
    "experiment_row",
    "speed_outcome",
    "fwhm_outcome",
]


def statement(
    id: str,
    *,
    section: str,
    location: str,
    claim: str,
    kind: str = "numerics",
    long: bool = False,
    topics: tuple = (),
) -> Callable:
    """Register a qualitative claim: the check function returns an :class:`Outcome` whose
    ``computed`` is True where the paper's statement holds (see
    :func:`paper_checks.registry.check` for the parameters)."""
    return check(
        id,
        section=section,
        location=location,
        claim=claim,
        paper=True,
        comparator="bool",
        long=long,
        kind=kind,
        topics=topics,
    )


def chain_summary(ctx, chain):
    """:meth:`Context.summary` of a chain tuple at its sensors."""
    materials, cell, beads, striker, velocity, sensors = chain
    return ctx.summary(materials, cell, beads, sensors, striker=striker, velocity=velocity)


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


def experiment_row(
    id, *, location, claim, paper, unit, chain, measure, paper_sim, section, topics=()
):
    """Register an experimental number, predicted by the dissipative chain fitted once
    (:mod:`paper_checks.experiments`): the primary model's value at the chain's sensors
    against the experiment, tolerance class "experiment"; the fit chain's own speed is
    "not checkable" (the fit's target). Run in the full check only (``long``).

    Parameters
    ----------
    chain : tuple
        (materials, cell, beads, striker, velocity, sensors).
    measure : {"speed", "fwhm"}
        Time-of-flight speed at the sensors (m/s) or mean temporal FWHM (beads).
    paper_sim : float or None
        The paper's own simulation value of the same number (for the sensitivity).
    """
    from . import experiments as ex

    if measure not in ("speed", "fwhm"):
        raise ValueError(f"measure={measure!r} is not allowed; use 'speed' or 'fwhm'")
    attr = "speed_m_per_s" if measure == "speed" else "fwhm_beads_mean"
    key = tuple(chain[:5]) + (tuple(chain[5]),)
    is_target = measure == "speed" and key == ex.FIT_CHAIN

    @check(
        id,
        section=section,
        location=location,
        claim=claim,
        paper=paper,
        comparator="rel",
        tol="experiment",
        unit=unit,
        long=True,
        kind="experiment",
        topics=topics,
    )
    def f(ctx):
        fit = ex.fitted(ctx, ex.PRIMARY)
        value = getattr(ex.predict(ctx, chain, ex.PRIMARY, fit.value), attr)
        elastic = getattr(ex.predict(ctx, chain, ex.PRIMARY, None), attr)
        sens = {"paper simulation": paper_sim, "lwa elastic": elastic}
        for label, tau in zip(("-", "+"), fit.band):
            sens[f"tau = {tau:.3g} s (target {label}{ex.TARGET_BAND:.0%})"] = getattr(
                ex.predict(ctx, chain, ex.PRIMARY, tau), attr
            )
        try:
            alt = ex.fitted(ctx, ex.ALTERNATIVE)
        except ValueError as exc:
            sens["restitution"] = f"no fit: {exc}"
        else:
            sens[f"restitution e = {alt.value:.4g} (same fit chain)"] = getattr(
                ex.predict(ctx, chain, ex.ALTERNATIVE, alt.value), attr
            )
        materials, cell, beads, striker, velocity, sensors = chain
        return Outcome(
            value,
            convention=f"{ex.law_text(ex.PRIMARY, fit.value)} (one tau for every material) "
            f"fitted once on steel:PTFE 1:1; {materials} {cell}, {beads} beads, {striker} "
            f"striker at {velocity:.3f} m/s, gravity, sensors {sensors[0]}/{sensors[1]}",
            sensitivity=sens,
            evidence=("the fit's target; " if is_target else "")
            + fit.describe()
            + f"; elastic {elastic:.4g} {unit} ({(elastic - paper) / paper:+.1%} vs experiment)",
            not_checkable="the fit's target (a check that cannot fail is not a verdict)"
            if is_target
            else None,
            extra={"fit": {"model": fit.model, "value": fit.value, "band": list(fit.band)}},
        )

    return f


@dataclass(frozen=True)
class Quote:
    """A number the paper quotes for a chain.

    Attributes
    ----------
    paper : float
        The quoted value.
    claim : str
        The claim, quoted or closely paraphrased.
    location : str
        Where the paper says it.
    reason : str
        Appended to the reason of the tolerance class.
    convention : str
        Appended to the convention of the measurement.
    alt_velocity : dict or None
        ``{label: impact velocity (m/s)}``, alternative velocities (speeds only).
    """

    paper: float
    claim: str
    location: str
    reason: str = ""
    convention: str = ""
    alt_velocity: dict | None = None


def chain_numbers(
    prefix: str,
    chain: tuple,
    *,
    section: str,
    topics: tuple,
    speed: Quote | None = None,
    fwhm: Quote | None = None,
    speed_exp: Quote | None = None,
    fwhm_exp: Quote | None = None,
) -> None:
    """Register the quoted numbers of one chain, in the order speed, FWHM, experimental
    speed, experimental FWHM (those given).

    ``PREFIX.speed``: :func:`speed_outcome` (m/s, tolerance class "speed");
    ``PREFIX.fwhm``: :func:`fwhm_outcome` (beads, class "fwhm"); ``PREFIX.speed_exp``
    and ``PREFIX.fwhm_exp``: :func:`experiment_row` with the model's speed and FWHM at
    the chain's sensors.
    """
    if speed is not None:

        @check(
            f"{prefix}.speed",
            section=section,
            location=speed.location,
            claim=speed.claim,
            paper=speed.paper,
            unit="m/s",
            tol="speed",
            reason=speed.reason,
            topics=topics,
        )
        def _speed(ctx):
            return speed_outcome(
                ctx, *chain, alt_velocity=speed.alt_velocity, convention=speed.convention
            )

    if fwhm is not None:

        @check(
            f"{prefix}.fwhm",
            section=section,
            location=fwhm.location,
            claim=fwhm.claim,
            paper=fwhm.paper,
            unit="beads",
            tol="fwhm",
            reason=fwhm.reason,
            topics=topics,
        )
        def _fwhm(ctx):
            return fwhm_outcome(ctx, *chain, convention=fwhm.convention)

    for q, sim, suffix, unit, measure in (
        (speed_exp, speed, "speed_exp", "m/s", "speed"),
        (fwhm_exp, fwhm, "fwhm_exp", "beads", "fwhm"),
    ):
        if q is not None:
            experiment_row(
                f"{prefix}.{suffix}",
                location=q.location,
                claim=q.claim,
                paper=q.paper,
                unit=unit,
                chain=chain,
                measure=measure,
                paper_sim=None if sim is None else sim.paper,
                section=section,
                topics=topics,
            )
