"""Every claim of the reference paper recomputed and set beside the paper's value.

Porter, Daraio, Szelengowicz, Herbold and Kevrekidis, *Highly Nonlinear Solitary Waves in
Heterogeneous Periodic Granular Media*. One module per section of the paper registers its
claims (:mod:`paper_checks.registry`); :func:`paper_checks.runner.run_checks` evaluates
them; ``lwa check`` (:mod:`paper_checks.cli`) prints the table and writes the report.
See ``docs/paper_checks.md``.
"""

from .context import Context
from .registry import REGISTRY, TOLERANCES, VERDICTS, Claim, Outcome, Row, check, decide
from .runner import count_verdicts, load_sections, run_checks

__all__ = [
    "Claim",
    "Context",
    "Outcome",
    "REGISTRY",
    "Row",
    "TOLERANCES",
    "VERDICTS",
    "check",
    "count_verdicts",
    "decide",
    "load_sections",
    "run_checks",
]
