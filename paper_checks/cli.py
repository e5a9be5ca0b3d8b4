"""The ``lwa check`` sub-command: every claim of the paper recomputed, side by side.

Examples
--------
::

    lwa check                 # full run, report in ./report/
    lwa check --quick -o ci/  # CI: skips the long chains
    lwa check --only theory.  # a subset (id prefixes)
"""

from __future__ import annotations

import argparse
import sys
import time

__all__ = ["add_parser", "run"]


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``check`` on the ``lwa`` sub-parsers (entry point ``lwa.commands``)."""
    p = subparsers.add_parser(
        "check",
        help="recompute every claim of the paper and write a report",
        description="Recompute every claim of the reference paper that the package can compute "
        "(theory and discrete chain), set it beside the paper's value with a "
        "tolerance and a verdict, and write report.md, results.json and figures.",
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="skip the long chains (rows marked 'not run in quick mode')",
    )
    p.add_argument("-o", "--output", default="report", help="report folder (default: report/)")
    p.add_argument(
        "--only",
        nargs="+",
        default=None,
        metavar="PREFIX",
        help="run only the checks whose id starts with one of these",
    )
    p.add_argument("--no-figures", action="store_true", help="do not draw the figures")
    p.add_argument(
        "--workers",
        dest="jobs",
        type=int,
        default=2,
        help="processes (full mode: the long chains run in a worker; default 2)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--format",
        choices=["text", "json"],
        default="text",
        help="what to print: the table (text) or results.json (json)",
    )
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    """Run the checks, print the table, write the report. Returns the exit status (0).

    A claim that is not reproduced is a result, not an error: the status is 0 whenever the
    report was written.
    """
    import json

    from lwa.cli.limits import check_output_dir
    from lwa.cli.parsers import finite_json

    from .context import Context
    from .figures import make_figures
    from .report import text_table, write_report
    from .runner import run_checks

    if isinstance(args.jobs, bool) or args.jobs < 1:
        raise ValueError(f"--workers={args.jobs!r} is not allowed; give an integer >= 1")
    check_output_dir(args.output, "-o")
    t0 = time.perf_counter()
    ctx = Context(quick=args.quick)
    progress = False if args.no_progress else None
    pool = None
    if not args.quick and not args.only and args.jobs > 1:
        from concurrent.futures import ProcessPoolExecutor

        from .sec_dimersN import long_jobs

        pool = ProcessPoolExecutor(max_workers=args.jobs - 1)
        ctx.prefetch(pool, long_jobs())
    try:
        rows = run_checks(ctx, only=args.only, progress=progress)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    if not rows:
        raise ValueError(
            f"--only={' '.join(args.only)!r} is not allowed; no check id starts with it "
            "(ids look like theory.b1, chain.uniform.fwhm; lwa check --format json lists them)"
        )
    figures = [] if args.no_figures else make_figures(ctx, args.output)
    elapsed = time.perf_counter() - t0
    payload = write_report(rows, args.output, quick=args.quick, elapsed=elapsed, figures=figures)
    if args.format == "json":
        print(json.dumps(finite_json(payload), indent=1, allow_nan=False))
    else:
        print(text_table(rows))
        print(
            f"report: {args.output}/report.md, results.json, {len(figures)} figures; "
            f"{elapsed:.1f} s"
        )
    sys.stdout.flush()
    return 0
