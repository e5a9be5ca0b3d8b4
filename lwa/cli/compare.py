"""The ``lwa compare`` sub-command: every registered model against the simulated chain.

Examples
--------
::

    lwa compare --k 3/2 --omega 0.05:1:20 --model all -o compare/ --workers 2
    lwa compare --k 2 --omega 0.1,0.27,1,3.7,10 --format json
"""

from __future__ import annotations

import argparse
import json
import time

from .parsers import (
    CLIError,
    add_model_argument,
    parse_int,
    parse_k,
    parse_omega,
    parse_velocities,
    selected_models,
)

__all__ = ["add_parsers", "run"]

_DESCRIPTION = """Simulate the non-dimensional 1:1 dimer (masses 1 and omega, contact force
delta^k, bead 1 kicked) for each omega, measure the settled pulse (speed, peak strain and
force, FWHMs, profile, arch fit, B/V_s^(2/(k-1)) and its exponent) and compare it with the
registered model of the pulse under both labellings (m1 = heavy bead, m1 = light bead).
omega > 1 is the same chain as 1/omega (a check of the discrete symmetry)."""


def _configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--k", default="3/2", help="contact exponent > 1 (3/2, 2, 2.5, ...)")
    p.add_argument(
        "--omega",
        default="0.05:1:20",
        help="mass ratios of the simulated chain: number, list a,b,c or range "
        "start:stop:count (default 0.05:1:20)",
    )
    add_model_argument(p, default="all")
    p.add_argument(
        "--cell",
        default="1:1",
        help="N1:N2 cell of the simulated chain: N1 beads of mass 1, then N2 of mass omega "
        "(default 1:1)",
    )
    p.add_argument("-o", "--output", default="compare", help="output folder (default compare/)")
    p.add_argument(
        "--workers", type=int, default=None, help="parallel processes (default: the CPUs available)"
    )
    p.add_argument("--beads", type=int, default=250, help="chain length (default 250)")
    p.add_argument(
        "--velocities",
        default="0.5,1,2",
        help="kick velocities of bead 1, one run each (default 0.5,1,2)",
    )
    p.add_argument(
        "--event-refinement",
        type=int,
        default=1,
        help="contact-event sub-steps of the integrator (default 1; see docs)",
    )
    p.add_argument("--no-figures", action="store_true", help="write only the tables")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--format",
        choices=("text", "json"),
        default="text",
        help="what to print: the Markdown table (text) or JSON",
    )
    p.set_defaults(func=run)


def add_parsers(subparsers) -> None:
    """Register ``compare`` on the ``lwa`` sub-parsers (sets ``func=run``)."""
    p = subparsers.add_parser(
        "compare", help="theory versus simulation for any k and omega", description=_DESCRIPTION
    )
    _configure(p)


def _summary(sw) -> str:
    lines = []
    lab = {"heavy": "m1=heavy", "light": "m1=light"}
    for q, name in (("fwhm_strain", "FWHM strain"), ("amplitude_constant", "B/V_s^p")):
        parts = []
        for la in ("heavy", "light"):
            for c in sw.models:
                o, e = sw.worst(q, la, c)
                parts.append(
                    f"{c} ({lab[la]}): "
                    + ("no solution" if e != e else f"{100 * e:+.1f}% at omega={o:.3g}")
                )
        lines.append(f"worst {name} error over settled omegas: " + "; ".join(parts))
    n_uns = int((~sw.settled).sum())
    if n_uns:
        lines.append(
            "not settled at omega = " + ", ".join(f"{o:.3g}" for o in sw.omegas[~sw.settled])
        )
    return "\n".join(lines)


def run(args) -> int:
    """Run ``lwa compare`` from parsed arguments; returns the exit status."""
    from .. import compare

    k = parse_k(args.k)
    omegas = parse_omega(args.omega, positive=True)
    models = selected_models(args.model)
    velocities = parse_velocities(args.velocities)
    if args.workers is not None:
        parse_int(args.workers, "--workers", minimum=1)
    parse_int(args.beads, "--beads", minimum=140, maximum=100_000)
    parse_int(args.event_refinement, "--event-refinement", minimum=1, maximum=1024)
    if omegas.size > 1000:
        raise CLIError(f"--omega={args.omega!r}: at most 1000 mass ratios per sweep")
    t0 = time.perf_counter()
    sw = compare.sweep(
        omegas,
        k,
        models=models,
        cell=args.cell,
        velocities=velocities,
        beads=args.beads,
        workers=args.workers,
        event_refinement=args.event_refinement,
        progress=False if args.no_progress else None,
    )
    paths = compare.write_outputs(sw, args.output, figures=not args.no_figures)
    elapsed = time.perf_counter() - t0
    if args.format == "json":
        d = sw.to_dict(profiles=False)
        d["outputs"] = paths
        d["elapsed_s"] = elapsed
        print(json.dumps(d, indent=1))
    else:
        print(compare.markdown_table(sw))
        print(_summary(sw))
        print(f"wrote {', '.join(sorted(paths.values()))} in {elapsed:.1f} s")
    return 0
