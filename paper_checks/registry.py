"""Claim registry and the verdict logic shared by every check.

A *claim* is one statement of the paper that can be set beside a computed value. Each
section module declares its claims with :func:`check`, a decorator that registers a
:class:`Claim` (static: id, paper location, claim text, paper value, tolerance and the
reason for it) and the function computing an :class:`Outcome` (dynamic: computed value,
convention used, sensitivity to the alternative conventions, evidence). The runner
turns both into a :class:`Row` through :func:`decide`, the only place a verdict is made.

Verdicts
--------
``reproduced``
    The comparison passes (see :func:`decide` for each comparator).
``not reproduced``
    The comparison fails, *or* the computation returned no usable value (NaN, None,
    an exception): a check can never pass silently.
``not checkable``
    The claim is outside what the model can compute (experimental data, a figure with
    no numbers, an internal contradiction with no way to tell which side is right),
    with the reason; or a long-chain check skipped in quick mode ("not run in quick
    mode").
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

__all__ = [
    "ISSUE_TOPICS",
    "VERDICTS",
    "TOLERANCES",
    "Claim",
    "Outcome",
    "Row",
    "REGISTRY",
    "check",
    "decide",
    "rounding_tolerance",
    "relative_difference",
]

VERDICTS = ("reproduced", "not reproduced", "not checkable")

#: The topics of the paper's claims that the rows must cover (each by at least one row).
ISSUE_TOPICS = (
    "b1-b4",
    "tau, G, H, I",
    "p",
    "a",
    "mu, eta, sigma",
    "beta, B, s",
    "k=3/2 closed form",
    "monomer and m1>>m2 limits",
    "B ~ V_s^(2/(k-1))",
    "F_m ~ V_s^(2k/(k-1))",
    "width pi/beta",
    "figure statements",
    "numerics: uniform chain",
    "numerics: 1:1 dimers",
    "numerics: N1:1 and 1:N2",
    "pulse formation N1:1",
    "stabilization lengths",
    "trains of pulses 1:5",
    "numerics: trimers",
    "formation within 10 particles",
    "V_s ~ F_m^0.1666",
    "long chains",
    "FWHM errors 22.8/9.2/2.5",
    "steady FWHM by 4th bead",
    "inconsistency",
)

#: Tolerance classes, fixed before any number was computed; ``(tolerance, reason)``.
TOLERANCES: dict[str, tuple[float, str]] = {
    "exact": (0.0, "symbolic identity: the difference must simplify to exactly 0"),
    "float": (1e-10, "same closed form evaluated in floating point (round-off only)"),
    "speed": (
        0.02,
        "same model and parameters; the paper's integrator, output interval and "
        "peak-time detection are unstated: a ~1 us peak-time resolution on an "
        "11-bead flight of 50-300 us gives ~1%, doubled for the unknown "
        "peak refinement",
    ),
    "fwhm": (
        0.05,
        "the paper does not define its numerical FWHM (temporal x speed or "
        "spatial, which bead, interpolation); on a ~2-bead pulse the bead grid "
        "alone moves a spatial FWHM by ~0.1 bead (5%)",
    ),
    "exponent": (
        0.01,
        "least-squares exponent: the drop heights, their number and the fit range are unstated",
    ),
    "roughly": (0.25, "'roughly N' with an unstated criterion for 'stable'"),
    "experiment": (
        0.10,
        "a prediction of a laboratory number by a dissipative chain fitted once on another "
        "chain: the experiments' own spread is unstated (no error bars), and the moduli, "
        "striker speeds, sensor beads and alignment of the set-ups carry errors of several "
        "per cent each (e.g. the PTFE modulus: 1.46 GPa in the table, 0.6 GPa in a figure) "
        "that the model does not fit; 10 % is the target set for these predictions",
    ),
}


def rounding_tolerance(value: float, decimals: int) -> float:
    """Relative half-unit of the last quoted digit (``about 160`` -> 5/160).

    Parameters
    ----------
    value : float
        The quoted value.
    decimals : int
        Number of decimals quoted (negative for tens: ``-1`` for 160).

    Returns
    -------
    float
    """
    return 0.5 * 10.0 ** (-decimals) / abs(value)


@dataclass(frozen=True)
class Claim:
    """A statement of the paper (static part of a check).

    Attributes
    ----------
    id : str
        Stable identifier, ``section.topic``.
    section : str
        Paper section title.
    location : str
        Equation label, figure label or paragraph (``eq. beq2``, ``Fig. oneone``).
    claim : str
        The claim, quoted or closely paraphrased.
    paper : Any
        The paper's value (number, expression string or bool for a qualitative claim).
    comparator : str
        ``"rel"`` (|c-p|/|p| <= tol), ``"abs"`` (|c-p| <= tol), ``"exact"`` (symbolic
        difference is 0), ``"bool"`` (c == p), ``"le"`` (c <= p), ``"ge"`` (c >= p),
        ``"none"`` (not checkable by construction).
    tolerance : float
        For ``rel``/``abs``.
    tolerance_reason : str
    unit : str
    long : bool
        Needs a long chain (skipped in quick mode).
    kind : str
        ``"theory"``, ``"numerics"``, ``"experiment"`` or ``"inconsistency"``.
    topics : tuple of str
        Topics of :data:`ISSUE_TOPICS` this row covers.
    """

    id: str
    section: str
    location: str
    claim: str
    paper: Any
    comparator: str = "rel"
    tolerance: float = 0.0
    tolerance_reason: str = ""
    unit: str = ""
    long: bool = False
    kind: str = "numerics"
    topics: tuple = ()


@dataclass
class Outcome:
    """What a check function computed.

    Attributes
    ----------
    computed : Any
        The value compared with the paper (None/NaN: the check fails).
    convention : str
        The convention chosen and why.
    sensitivity : dict
        ``{alternative convention: value}``.
    evidence : str
        Free text (how the value was obtained, what contradicts what).
    not_checkable : str or None
        Set to a reason to force "not checkable".
    extra : dict
        Anything else for results.json (arrays as lists).
    """

    computed: Any
    convention: str = ""
    sensitivity: dict = field(default_factory=dict)
    evidence: str = ""
    not_checkable: str | None = None
    extra: dict = field(default_factory=dict)


@dataclass
class Row:
    """One line of the report: a claim, what was computed and the verdict."""

    id: str
    section: str
    location: str
    kind: str
    claim: str
    paper: Any
    computed: Any
    unit: str
    rel_diff: float | None
    comparator: str
    tolerance: float
    tolerance_reason: str
    verdict: str
    reason: str
    convention: str
    sensitivity: dict
    evidence: str
    topics: tuple
    seconds: float = 0.0
    extra: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-ready dictionary (non-finite floats become None)."""
        return _jsonable(asdict(self))


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, bool) or x is None or isinstance(x, str):
        return x
    try:
        import numpy as np

        if isinstance(x, np.ndarray):
            return _jsonable(x.tolist())
        if isinstance(x, np.bool_):
            return bool(x)
        if isinstance(x, (np.integer,)):
            return int(x)
    except ImportError:  # pragma: no cover
        pass
    if isinstance(x, (int,)):
        return x
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    try:
        f = float(x)
        return f if math.isfinite(f) else None
    except (TypeError, ValueError):
        return str(x)


#: ``{id: (Claim, function)}`` in registration order.
REGISTRY: dict[str, tuple[Claim, Callable]] = {}


def check(
    id: str,
    *,
    section: str,
    location: str,
    claim: str,
    paper: Any,
    comparator: str = "rel",
    tol: str | float | None = None,
    reason: str = "",
    unit: str = "",
    long: bool = False,
    kind: str = "numerics",
    topics: tuple = (),
) -> Callable:
    """Register a check function ``f(ctx) -> Outcome`` for one claim.

    Parameters
    ----------
    id, section, location, claim, paper, comparator, unit, long, kind, topics
        See :class:`Claim`.
    tol : str or float, optional
        A key of :data:`TOLERANCES` or a number (then ``reason`` is required).
    reason : str
        Reason for the tolerance (appended to the class reason when ``tol`` is a key).

    Returns
    -------
    callable
        The decorator.
    """
    if id in REGISTRY:
        raise ValueError(f"duplicate check id {id!r}")
    unknown = [t for t in topics if t not in ISSUE_TOPICS and t != "numerics setup"]
    if unknown:
        raise ValueError(f"check {id!r}: unknown topics {unknown}")
    if isinstance(tol, str):
        value, why = TOLERANCES[tol]
        why = why + (f"; {reason}" if reason else "")
    elif tol is None:
        value, why = 0.0, reason
    else:
        value, why = float(tol), reason
    if comparator in ("rel", "abs") and not why:
        raise ValueError(f"check {id!r}: a numeric tolerance needs a reason")
    c = Claim(
        id, section, location, claim, paper, comparator, value, why, unit, long, kind, tuple(topics)
    )

    def deco(f):
        REGISTRY[id] = (c, f)
        return f

    return deco


def relative_difference(computed, paper) -> float | None:
    """``(computed - paper) / |paper|`` for numbers, else None."""
    try:
        c, p = float(computed), float(paper)
    except (TypeError, ValueError):
        return None
    if not (math.isfinite(c) and math.isfinite(p)) or p == 0:
        return None if p == 0 and c != 0 else (0.0 if p == 0 == c else None)
    return (c - p) / abs(p)


def _is_missing(x) -> bool:
    if x is None:
        return True
    if isinstance(x, float) and not math.isfinite(x):
        return True
    return False


def decide(
    claim: Claim,
    outcome: Outcome | None,
    *,
    error: str | None = None,
    skipped: str | None = None,
    seconds: float = 0.0,
) -> Row:
    """Turn a claim and its outcome into a report row with a verdict.

    Parameters
    ----------
    claim : Claim
    outcome : Outcome or None
        None when the check raised (``error``) or was skipped (``skipped``).
    error : str, optional
        Exception text: the verdict is "not reproduced" (never a silent pass).
    skipped : str, optional
        Reason for not running (quick mode): "not checkable" with that reason.
    seconds : float
        Wall time of the check.

    Returns
    -------
    Row
    """
    c = claim
    base = dict(
        id=c.id,
        section=c.section,
        location=c.location,
        kind=c.kind,
        claim=c.claim,
        paper=c.paper,
        unit=c.unit,
        comparator=c.comparator,
        tolerance=c.tolerance,
        tolerance_reason=c.tolerance_reason,
        topics=c.topics,
        seconds=seconds,
    )
    if skipped is not None:
        return Row(
            **base,
            computed=None,
            rel_diff=None,
            verdict="not checkable",
            reason=skipped,
            convention="",
            sensitivity={},
            evidence="",
        )
    if outcome is None:
        return Row(
            **base,
            computed=None,
            rel_diff=None,
            verdict="not reproduced",
            reason=f"computation failed: {error}",
            convention="",
            sensitivity={},
            evidence="",
        )
    o = outcome
    if type(o.computed).__name__ == "bool_":
        o.computed = bool(o.computed)
    rel = (
        relative_difference(o.computed, c.paper)
        if c.comparator in ("rel", "abs", "le", "ge")
        else None
    )
    common = dict(
        computed=o.computed,
        rel_diff=rel,
        convention=o.convention,
        sensitivity=o.sensitivity,
        evidence=o.evidence,
        extra=o.extra,
    )
    if o.not_checkable is not None or c.comparator == "none":
        return Row(
            **base,
            **common,
            verdict="not checkable",
            reason=o.not_checkable or "not checkable by construction",
        )
    if _is_missing(o.computed):
        return Row(
            **base,
            **common,
            verdict="not reproduced",
            reason="no computed value (None/NaN): cannot pass",
        )
    comp = c.comparator
    try:
        if comp == "rel":
            if rel is None:
                ok, why = False, "relative difference undefined"
            else:
                ok = abs(rel) <= c.tolerance
                why = f"|rel. diff.| = {abs(rel):.3g} {'<=' if ok else '>'} {c.tolerance:.3g}"
        elif comp == "abs":
            d = abs(float(o.computed) - float(c.paper))
            ok = d <= c.tolerance
            why = f"|diff.| = {d:.3g} {'<=' if ok else '>'} {c.tolerance:.3g}"
        elif comp == "exact":
            ok = bool(o.computed is True or o.computed == 0)
            why = "difference simplifies to 0" if ok else f"difference = {o.computed}"
        elif comp == "bool":
            ok = bool(o.computed) == bool(c.paper)
            why = f"computed {bool(o.computed)}, paper {bool(c.paper)}"
        elif comp == "le":
            ok = float(o.computed) <= float(c.paper) * (1 + c.tolerance)
            why = f"{o.computed:.4g} {'<=' if ok else '>'} {c.paper} (tol {c.tolerance:.3g})"
        elif comp == "ge":
            ok = float(o.computed) >= float(c.paper) * (1 - c.tolerance)
            why = f"{o.computed:.4g} {'>=' if ok else '<'} {c.paper} (tol {c.tolerance:.3g})"
        else:
            raise ValueError(f"unknown comparator {comp!r}")
    except (TypeError, ValueError) as exc:
        ok, why = False, f"comparison failed: {exc}"
    return Row(**base, **common, verdict="reproduced" if ok else "not reproduced", reason=why)
