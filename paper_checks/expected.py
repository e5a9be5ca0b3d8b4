"""The checked-in verdicts and values of the quick paper checks (a regression baseline).

``expected_quick.json`` holds, for every claim, the verdict and the computed value of
``lwa check --quick``. ``tests/paper_checks/test_claims.py`` fails when a verdict changes or a
computed number moves by more than :data:`RTOL`; after a deliberate change, rewrite the
baseline with ``python -m paper_checks.expected REPORT_DIR`` (from ``lwa check --quick -o
REPORT_DIR``) and say why in the commit.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

__all__ = ["BASELINE", "BASELINE_LONG", "RTOL", "snapshot", "differences"]

BASELINE = Path(__file__).with_name("expected_quick.json")
#: The rows that only the full run computes (long chains), from ``lwa check --only ...``.
BASELINE_LONG = Path(__file__).with_name("expected_long.json")
#: Relative tolerance on computed numbers: far below the 3-4 digits a report prints, far
#: above round-off and the solver's time-step error at its default settings.
RTOL = 1e-6


def snapshot(rows) -> dict:
    """``{id: {"verdict": ..., "computed": ...}}`` of report rows (``results.json`` rows)."""
    return {r["id"]: {"verdict": r["verdict"], "computed": r["computed"]} for r in rows}


def _same(a, b) -> bool:
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None:
        return a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if math.isnan(a) or math.isnan(b):
            return math.isnan(a) and math.isnan(b)
        return abs(a - b) <= RTOL * max(abs(a), abs(b)) + 1e-300
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    return a == b


def differences(expected: dict, got: dict) -> list[str]:
    """One line per claim whose verdict or computed value differs from the baseline."""
    out = []
    for cid in sorted(set(expected) | set(got)):
        e, g = expected.get(cid), got.get(cid)
        if e is None or g is None:
            out.append(f"{cid}: {'new claim' if e is None else 'claim removed'}")
        elif e["verdict"] != g["verdict"]:
            out.append(f"{cid}: verdict {e['verdict']!r} -> {g['verdict']!r}")
        elif not _same(e["computed"], g["computed"]):
            out.append(f"{cid}: computed {e['computed']!r} -> {g['computed']!r}")
    return out


def main(argv=None) -> int:
    """``python -m paper_checks.expected REPORT_DIR [--long [--merge]]``: rewrite a baseline.

    Without ``--long`` from a ``lwa check --quick`` report (every row); with ``--long``
    the long-chain rows of a full report (``lwa check --only`` those ids). ``--merge``
    (with ``--long``) replaces only the rows the report holds and keeps the baseline's
    other rows (a report of ``lwa check --only`` some of the long rows).
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    long = "--long" in argv
    merge = "--merge" in argv
    argv = [a for a in argv if a not in ("--long", "--merge")]
    if len(argv) != 1 or (merge and not long):
        print(
            "usage: python -m paper_checks.expected REPORT_DIR [--long [--merge]]",
            file=sys.stderr,
        )
        return 2
    payload = json.loads((Path(argv[0]) / "results.json").read_text())
    if bool(payload.get("quick")) == long:
        need = "a full run (no --quick)" if long else "lwa check --quick -o DIR"
        print(f"this baseline needs {need}", file=sys.stderr)
        return 2
    from .runner import load_sections

    reg = load_sections()
    rows = [r for r in payload["rows"] if not long or reg[r["id"]][0].long]
    path = BASELINE_LONG if long else BASELINE
    new = snapshot(rows)
    if merge:
        new = {**json.loads(path.read_text()), **new}
    path.write_text(json.dumps(new, indent=1, sort_keys=True) + "\n")
    print(f"wrote {path} ({len(new)} rows)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
