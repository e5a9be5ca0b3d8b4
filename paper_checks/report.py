"""Rendering: the terminal table, report.md and results.json."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .registry import TOLERANCES
from .runner import count_verdicts

__all__ = ["RESULTS_KEYS", "ROW_KEYS", "fmt_value", "text_table", "write_report"]

#: Top-level keys of results.json.
RESULTS_KEYS = ("package", "quick", "elapsed_s", "counts", "tolerances", "figures", "rows")
#: Keys of each row in results.json.
ROW_KEYS = (
    "id",
    "section",
    "location",
    "kind",
    "claim",
    "paper",
    "computed",
    "unit",
    "rel_diff",
    "comparator",
    "tolerance",
    "tolerance_reason",
    "verdict",
    "reason",
    "convention",
    "sensitivity",
    "evidence",
    "topics",
    "seconds",
    "extra",
)

_SHORT = {"reproduced": "OK", "not reproduced": "NOT", "not checkable": "n/c"}


def fmt_value(x) -> str:
    """Compact string of a paper/computed value."""
    if x is None:
        return "-"
    if isinstance(x, (bool, np.bool_)):
        return "true" if x else "false"
    if isinstance(x, float):
        if not math.isfinite(x):
            return "nan"
        if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e5):
            return f"{x:.3g}"
        return f"{x:.4g}"
    if isinstance(x, int):
        return str(x)
    s = str(x)
    return s if len(s) <= 40 else s[:37] + "..."


def _rel(r):
    return "-" if r.rel_diff is None else f"{100 * r.rel_diff:+.2f}%"


def _tol(r):
    if r.comparator in ("rel", "le", "ge"):
        return f"{100 * r.tolerance:.3g}%"
    if r.comparator == "abs":
        return f"{r.tolerance:.3g}"
    return r.comparator


def text_table(rows) -> str:
    """Fixed-width table for the terminal."""
    head = (
        f"{'id':44s} {'paper':>12s} {'computed':>12s} {'unit':8s} {'rel.diff':>9s} "
        f"{'tol':>7s}  verdict"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r.id:44s} {fmt_value(r.paper)[:12]:>12s} {fmt_value(r.computed)[:12]:>12s} "
            f"{(r.unit or '')[:8]:8s} {_rel(r):>9s} {_tol(r):>7s}  {r.verdict}"
        )
    c = count_verdicts(rows)
    lines.append("-" * len(head))
    lines.append(
        f"{c['reproduced']} reproduced, {c['not reproduced']} not reproduced, "
        f"{c['not checkable']} not checkable ({c['skipped_quick']} of them not run in "
        f"quick mode); {c['inconsistencies']} rows are inconsistencies of the paper"
    )
    return "\n".join(lines)


def _md_escape(s) -> str:
    return str(s).replace("|", "\\|").replace("\n", " ")


def _md_table(rows) -> str:
    out = [
        "| id | location | claim | paper | computed | rel. diff. | tol. | verdict |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        out.append(
            "| "
            + " | ".join(
                _md_escape(x)
                for x in (
                    f"`{r.id}`",
                    r.location,
                    r.claim,
                    fmt_value(r.paper) + (f" {r.unit}" if r.unit else ""),
                    fmt_value(r.computed) + (f" {r.unit}" if r.unit else ""),
                    _rel(r),
                    _tol(r),
                    f"**{r.verdict}**",
                )
            )
            + " |"
        )
    return "\n".join(out)


def _details(r) -> str:
    lines = [
        f"### `{r.id}` — {r.verdict}",
        "",
        f"*{r.section}, {r.location}* ({r.kind}). {r.claim}",
        "",
        f"- paper: {fmt_value(r.paper)} {r.unit}; computed: {fmt_value(r.computed)}; {r.reason}",
    ]
    if r.tolerance_reason:
        lines.append(f"- tolerance {_tol(r)}: {r.tolerance_reason}")
    if r.convention:
        lines.append(f"- convention: {r.convention}")
    if r.sensitivity:
        sens = "; ".join(
            f"{k}: {fmt_value(v) if not isinstance(v, str) else v}"
            for k, v in r.sensitivity.items()
        )
        lines.append(f"- sensitivity: {sens}")
    if r.evidence:
        lines.append(f"- evidence: {r.evidence}")
    return "\n".join(lines)


def _discussion(rows) -> str:
    inc = [r for r in rows if r.kind == "inconsistency"]
    nr = [r for r in rows if r.verdict == "not reproduced" and r.kind != "inconsistency"]
    out = [
        "## Discussion",
        "",
        "Conventions, tolerances and the reasoning behind each verdict are in "
        "`docs/paper_checks.md`; every row's convention and its sensitivity to the "
        "alternatives are listed under *Details*. Tolerances were fixed per class before "
        "comparing (below); no convention was changed to make a number match.",
        "",
        "### Tolerance classes",
        "",
    ]
    out += [f"- **{k}** ({v[0]:g}): {v[1]}" for k, v in TOLERANCES.items()]
    out += ["", "### Inconsistencies and typos found in the paper", ""]
    for r in inc:
        out.append(f"- `{r.id}` ({r.location}): {r.claim} — {r.evidence or r.reason}")
    out += ["", "### Claims not reproduced", ""]
    for r in nr:
        out.append(
            f"- `{r.id}`: paper {fmt_value(r.paper)}, computed {fmt_value(r.computed)} "
            f"({r.reason}). {r.evidence}"
        )
    return "\n".join(out)


def write_report(rows, outdir, *, quick: bool, elapsed: float, figures: list) -> dict:
    """Write ``report.md`` and ``results.json`` into ``outdir``; return the JSON payload."""
    from lwa.chain.simulate import package_version

    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    c = count_verdicts(rows)
    payload = {
        "package": {"name": "lwa", "version": package_version()},
        "quick": quick,
        "elapsed_s": round(elapsed, 2),
        "counts": c,
        "tolerances": {k: {"value": v[0], "reason": v[1]} for k, v in TOLERANCES.items()},
        "figures": figures,
        "rows": [r.to_dict() for r in rows],
    }
    (out / "results.json").write_text(json.dumps(payload, indent=1))
    md = [
        "# lwa check: the paper's claims recomputed",
        "",
        "Porter, Daraio, Szelengowicz, Herbold, Kevrekidis, *Highly Nonlinear Solitary Waves in "
        "Heterogeneous Periodic Granular Media*.",
        "",
        f"**{c['reproduced']} reproduced, {c['not reproduced']} not reproduced, "
        f"{c['not checkable']} not checkable** ({c['skipped_quick']} not run in quick mode; "
        f"{c['inconsistencies']} rows are inconsistencies of the paper). "
        f"Mode: {'quick' if quick else 'full'}; run time {elapsed:.1f} s.",
        "",
        "## Table",
        "",
        _md_table(rows),
        "",
        _discussion(rows),
        "",
        "## Figures",
        "",
    ]
    md += [f"![{f}]({f})" for f in figures]
    md += ["", "## Details", ""]
    md += [_details(r) + "\n" for r in rows]
    (out / "report.md").write_text("\n".join(md))
    return payload
