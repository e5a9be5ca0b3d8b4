"""Run every registered check, collect the rows, count the verdicts.

Section modules are imported in the paper's order; :func:`run_checks` evaluates each
claim (catching exceptions: a failing computation is "not reproduced", never a pass),
skipping long-chain claims in quick mode ("not run in quick mode").
"""

from __future__ import annotations

import importlib
import sys
import time
import traceback

from .registry import REGISTRY, VERDICTS, Row, decide

__all__ = ["SECTION_MODULES", "load_sections", "run_checks", "count_verdicts"]

#: One module per section of the paper, in the paper's order.
SECTION_MODULES = (
    "paper_checks.sec_setup",
    "paper_checks.sec_dimers11",
    "paper_checks.sec_dimersN",
    "paper_checks.sec_theory",
    "paper_checks.sec_comparison",
    "paper_checks.sec_trimers",
)

QUICK_SKIP = "not run in quick mode (long chain; run `lwa check` without --quick)"
#: The reason of an experimental row in quick mode (the dissipative fit is too slow).
EXPERIMENT_SKIP = (
    "full check only: the dissipative model is fitted on the steel:PTFE chain by a root "
    "search of damped integrations (run `lwa check` without --quick)"
)


def load_sections() -> dict:
    """Import the section modules (registering their claims); return the registry."""
    for m in SECTION_MODULES:
        importlib.import_module(m)
    return REGISTRY


def _progress(total: int, enabled: bool | None):
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="check", file=sys.stderr, leave=False)


def run_checks(ctx, *, only=None, progress: bool | None = None) -> list[Row]:
    """Evaluate the registered claims.

    Parameters
    ----------
    ctx : paper_checks.context.Context
    only : iterable of str, optional
        Restrict to these ids (or id prefixes).
    progress : bool, optional
        tqdm bar on stderr; default: only when stderr is a terminal.

    Returns
    -------
    list of Row
    """
    reg = load_sections()
    items = list(reg.items())
    if only:
        only = tuple(only)
        items = [(i, cf) for i, cf in items if i.startswith(only)]
    bar = _progress(len(items), progress)
    order = {cid: i for i, (cid, _) in enumerate(items)}
    # long checks last: their runs may be computing in a worker process meanwhile
    items = [it for it in items if not it[1][0].long] + [it for it in items if it[1][0].long]
    rows = []
    for cid, (claim, func) in items:
        if bar is not None:
            bar.set_description(cid[:40])
        t0 = time.perf_counter()
        if claim.long and ctx.quick:
            why = EXPERIMENT_SKIP if claim.kind == "experiment" else QUICK_SKIP
            rows.append(decide(claim, None, skipped=why))
        else:
            try:
                out = func(ctx)
                rows.append(decide(claim, out, seconds=time.perf_counter() - t0))
            except Exception as exc:  # noqa: BLE001 - a failing check must show, not crash
                tb = traceback.format_exception_only(type(exc), exc)[-1].strip()
                rows.append(decide(claim, None, error=tb, seconds=time.perf_counter() - t0))
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    rows.sort(key=lambda r: order[r.id])
    return rows


def count_verdicts(rows) -> dict:
    """``{verdict: count}`` over the three verdicts (plus ``skipped_quick``)."""
    out = {v: 0 for v in VERDICTS}
    for r in rows:
        out[r.verdict] += 1
    out["skipped_quick"] = sum(1 for r in rows if r.reason in (QUICK_SKIP, EXPERIMENT_SKIP))
    out["inconsistencies"] = sum(1 for r in rows if r.kind == "inconsistency")
    return out
