"""Every claim of the reference paper recomputed and set beside the paper's value.

Porter, Daraio, Szelengowicz, Herbold and Kevrekidis, *Highly Nonlinear Solitary Waves in
Heterogeneous Periodic Granular Media*. One module per section of the paper registers its
claims (:mod:`paper_checks.registry`); :func:`paper_checks.runner.run_checks` evaluates
them; ``lwa check`` (:mod:`paper_checks.cli`) prints the table and writes the report.
See ``docs/paper_checks.md``.
"""

from importlib import import_module

_EXPORTS = {
    "Context": ".context",
    "Claim": ".registry",
    "Outcome": ".registry",
    "REGISTRY": ".registry",
    "Row": ".registry",
    "TOLERANCES": ".registry",
    "VERDICTS": ".registry",
    "check": ".registry",
    "decide": ".registry",
    "count_verdicts": ".runner",
    "load_sections": ".runner",
    "run_checks": ".runner",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    # imported on first use: registering `lwa check` on the CLI must not load the solver
    if name in _EXPORTS:
        value = getattr(import_module(_EXPORTS[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
