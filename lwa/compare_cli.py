"""The ``lwa compare`` sub-command: theory versus simulation over mass ratios.

Examples
--------
::

    lwa compare --k 3/2 --omega 0.05:1:20 --closure all -o compare/ --workers 2
    lwa compare --k 2 --omega 0.1,0.27,1,3.7,10 --format json

Writes ``table.csv``, ``table.md``, ``sweep.json`` and the figures (``fwhm.png``,
``fwhm_force.png``, ``amplitude_constant.png``, ``errors.png``, ``profile.png``) into the
output folder and prints the table. Bad input prints one line and exits with status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

__all__ = ["add_parser", "build_parser", "run", "main", "parse_omegas", "parse_velocities"]

_DESCRIPTION = """Simulate the non-dimensional 1:1 dimer (masses 1 and omega, contact force
delta^k, bead 1 kicked) for each omega, measure the settled pulse (speed, peak strain and
force, FWHMs, profile, arch fit, B/V_s^(2/(k-1)) and its exponent) and compare it with the
long-wavelength theory for each closure and both labellings (m1 = heavy bead, m1 = light
bead). omega > 1 is the same chain as 1/omega (a check of the discrete symmetry)."""


def parse_omegas(text: str):
    """``--omega``: a number, a list ``0.1,0.5,1`` or a range ``start:stop:count``.

    Examples
    --------
    >>> parse_omegas("0.5:1:3").tolist()
    [0.5, 0.75, 1.0]
    """
    import numpy as np

    from .compare import check_omega

    try:
        if ":" in text:
            a, b, n = text.split(":")
            a, b, n = float(a), float(b), int(n)
            if n < 1:
                raise ValueError
            vals = np.linspace(a, b, n)
        else:
            vals = np.array([float(t) for t in text.split(",") if t.strip()])
    except ValueError:
        raise ValueError(
            f"--omega={text!r} is not allowed; give a number, a list 0.1,0.5,1 "
            "or a range start:stop:count such as 0.05:1:20"
        ) from None
    try:
        return check_omega(vals)
    except ValueError as exc:
        raise ValueError(f"--omega={text!r}: {exc}") from None


def parse_velocities(text: str) -> tuple[float, ...]:
    """``--velocities``: comma-separated kick velocities > 0."""
    try:
        vs = tuple(float(t) for t in text.split(",") if t.strip())
    except ValueError:
        vs = ()
    if not vs or any(not (v > 0) or v != v or v == float("inf") for v in vs):
        raise ValueError(
            f"--velocities={text!r} is not allowed; give comma-separated numbers "
            "> 0 such as 0.5,1,2"
        )
    return vs


def _configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--k", default="3/2", help="contact exponent > 1 (3/2, 2, 2.5, ...)")
    p.add_argument(
        "--omega",
        default="0.05:1:20",
        help="mass ratios of the simulated chain: number, list a,b,c or range "
        "start:stop:count (default 0.05:1:20)",
    )
    p.add_argument("--closure", default="all", help="all (default), m1, m2 or sum")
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


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``compare`` on an argparse sub-parsers object (sets ``func=run``)."""
    p = subparsers.add_parser(
        "compare", help="theory versus simulation for any k and omega", description=_DESCRIPTION
    )
    _configure(p)
    return p


def build_parser() -> argparse.ArgumentParser:
    """Stand-alone parser (``python -m lwa.compare_cli``)."""
    p = argparse.ArgumentParser(prog="lwa compare", description=_DESCRIPTION)
    _configure(p)
    return p


def _summary(sw) -> str:
    lines = []
    lab = {"heavy": "m1=heavy", "light": "m1=light"}
    for q, name in (("fwhm_strain", "FWHM strain"), ("amplitude_constant", "B/V_s^p")):
        parts = []
        for la in ("heavy", "light"):
            for c in sw.closures:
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
    from . import compare

    try:
        k = compare.check_k(args.k)
    except ValueError as exc:
        raise ValueError(str(exc).replace("k=", "--k=", 1)) from None
    omegas = parse_omegas(args.omega)
    closures = compare.parse_closures(args.closure)
    velocities = parse_velocities(args.velocities)
    if args.workers is not None and args.workers < 1:
        raise ValueError(f"--workers={args.workers!r} is not allowed; use an integer >= 1")
    if args.beads < 140:
        raise ValueError(f"--beads={args.beads!r} is not allowed; use an integer >= 140")
    if args.event_refinement < 1:
        raise ValueError(
            f"--event-refinement={args.event_refinement!r} is not allowed; use an integer >= 1"
        )
    t0 = time.perf_counter()
    sw = compare.sweep(
        omegas,
        k,
        closures=closures,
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


def main(argv=None) -> int:
    """``python -m lwa.compare_cli``: bad input prints one line and exits 2."""
    p = build_parser()
    args = p.parse_args(argv)
    try:
        return run(args)
    except ValueError as exc:
        print(f"lwa compare: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
