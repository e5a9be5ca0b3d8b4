"""The ``lwa simulate`` sub-command: the discrete chain and the paper's measurements.

Examples
--------
Paper's 1:1 steel:PTFE dimer (Fig. oneone)::

    lwa simulate --materials steel:ptfe --cell 1:1 --beads 38 --striker steel \\
        --velocity 1.37 --sensors 13,24 --format json --plot forces.png --spacetime st.png

The theory's non-dimensional 1:1 dimer, k = 2, m2/m1 = 1/2, bead 1 kicked::

    lwa simulate --k 2 --masses 1,0.5 --beads 400 --velocity 1 --no-wall --stop-at-bead 300
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings

from .parsers import parse_k

__all__ = ["add_parsers", "run"]

_DESCRIPTION = """Integrate the discrete chain (eq. (motion)) and measure the pulse: time-of-flight
speed between the sensor beads, peak dynamic force and FWHM at each sensor.
SI mode (Hertz contacts, paper's materials) or non-dimensional mode (--k/--masses:
F = kappa delta^k, masses per cell, no gravity). Bad input exits with status 2."""


def _float_list(text: str, name: str) -> list[float]:
    items = text.split(",")
    try:
        if any(not x.strip() for x in items):
            raise ValueError
        return [float(x) for x in items]
    except ValueError:
        raise ValueError(f"{name}={text!r} is not allowed; give comma-separated numbers") from None


def _int_list(text: str, name: str) -> list[int]:
    items = text.split(",")
    try:
        if any(not x.strip() for x in items):
            raise ValueError
        return [int(x) for x in items]
    except ValueError:
        raise ValueError(
            f"{name}={text!r} is not allowed; give comma-separated bead numbers like 13,24"
        ) from None


def _configure(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("chain (SI mode)")
    g.add_argument(
        "--materials",
        default=None,
        help="materials separated by ':' (steel, ptfe, rubber, bronze, glass, nylon); "
        "bead 1 is the first one (default steel)",
    )
    g.add_argument("--cell", default=None, help="beads of each material per cell, e.g. 2:1")
    g.add_argument(
        "--sequence",
        default=None,
        help="explicit comma-separated bead materials, bead 1 first (instead of "
        "--materials/--cell)",
    )
    g.add_argument("--beads", type=int, default=None, help="number of beads n (default 38)")
    g.add_argument("--striker", default="steel", help="striker material, or 'none' (default steel)")
    g.add_argument("--no-gravity", action="store_true", help="horizontal chain (g = 0)")
    g.add_argument(
        "--gravity",
        type=float,
        default=None,
        metavar="G",
        help="gravitational acceleration in m/s^2 (default 9.80665)",
    )
    g.add_argument("--no-wall", action="store_true", help="free end instead of a wall")
    g.add_argument("--wall-material", default="steel", help="wall material (default steel)")
    g.add_argument(
        "--precompression",
        type=float,
        default=0.0,
        metavar="F0",
        help="constant force on bead 1 towards the wall, N (default 0)",
    )
    n = p.add_argument_group("non-dimensional mode")
    n.add_argument("--k", default=None, help="contact exponent k > 1 (F = kappa d^k), e.g. 3/2")
    n.add_argument("--masses", default=None, help="masses of the cell, e.g. 1,0.5")
    n.add_argument("--kappa", type=float, default=1.0, help="contact stiffness (default 1)")
    n.add_argument(
        "--striker-mass",
        type=float,
        default=None,
        help="striker mass (default: no striker, bead 1 gets the velocity)",
    )
    r = p.add_argument_group("run")
    v = r.add_mutually_exclusive_group(required=True)
    v.add_argument(
        "--velocity",
        type=float,
        help="impact velocity of the striker (or of bead 1), m/s, towards the wall",
    )
    v.add_argument(
        "--height",
        type=float,
        help="drop height of the striker (m); impact velocity sqrt(2 g h), g = 9.80665",
    )
    r.add_argument(
        "--kick",
        choices=("striker", "bead1"),
        default=None,
        help="which particle gets the velocity (default: the striker if any)",
    )
    r.add_argument(
        "--t-end",
        type=float,
        default=None,
        help="duration in s (default: until the pulse has reflected from the wall)",
    )
    r.add_argument("--dt", type=float, default=None, help="time step in s (default automatic)")
    r.add_argument(
        "--method",
        choices=("bm4", "yoshida4", "verlet"),
        default="bm4",
        help="integrator (default bm4, 4th-order Blanes-Moan)",
    )
    r.add_argument(
        "--steps-per-period",
        type=float,
        default=None,
        help="steps per shortest contact period for the automatic dt",
    )
    r.add_argument(
        "--sample-interval",
        type=float,
        default=None,
        help="time between recorded samples, s (default: every step, capped)",
    )
    r.add_argument(
        "--stop-at-bead", type=int, default=None, help="stop when the pulse peak reaches this bead"
    )
    r.add_argument(
        "--energy-tolerance",
        type=float,
        default=1e-6,
        help="warn if the relative energy drift exceeds this (default 1e-6)",
    )
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    o = p.add_argument_group("output")
    o.add_argument(
        "--sensors",
        default=None,
        help="sensor beads for speed and FWHM, e.g. 13,24 (default n/3, 2n/3)",
    )
    o.add_argument(
        "-o",
        "--output",
        default=None,
        metavar="RUN.npz",
        help="save the run (.npz with JSON metadata)",
    )
    o.add_argument(
        "--plot",
        default=None,
        metavar="FORCES.png",
        help="force-time figure at the sensors and the wall",
    )
    o.add_argument("--plot-beads", default=None, help="beads for --plot (default: the sensors)")
    o.add_argument("--spacetime", default=None, metavar="ST.png", help="space-time diagram")
    o.add_argument("--format", choices=("text", "json"), default="text", help="summary format")
    p.set_defaults(func=run)


def add_parsers(subparsers) -> None:
    """Register ``simulate`` on the ``lwa`` sub-parsers (sets ``func=run``)."""
    p = subparsers.add_parser(
        "simulate",
        help="simulate the discrete chain and measure the pulse",
        description=_DESCRIPTION,
    )
    _configure(p)


def _build_chain(args):
    from ..chain.lattice import hertz_chain, nondimensional_chain

    nondim = args.k is not None or args.masses is not None
    if nondim:
        if args.materials is not None or args.sequence is not None:
            raise ValueError(
                "--materials/--sequence cannot be combined with --k/--masses (non-dimensional mode)"
            )
        masses = _float_list(args.masses, "--masses") if args.masses is not None else [1.0]
        return nondimensional_chain(
            masses,
            beads=38 if args.beads is None else args.beads,
            k=1.5 if args.k is None else parse_k(args.k),
            kappa=args.kappa,
            cell=args.cell,
            striker_mass=args.striker_mass,
            wall=not args.no_wall,
        )
    gravity = False if args.no_gravity else (True if args.gravity is None else args.gravity)
    striker = None if args.striker.strip().lower() == "none" else args.striker
    seq = [s.strip() for s in args.sequence.split(",")] if args.sequence else None
    beads = args.beads if (args.beads is not None or seq is not None) else 38
    return hertz_chain(
        args.materials or "steel",
        cell=args.cell,
        beads=beads,
        sequence=seq,
        striker=striker,
        wall=not args.no_wall,
        wall_material=args.wall_material,
        gravity=gravity,
        precompression=args.precompression,
    )


def _fmt(x, spec=".4g"):
    return "nan" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def _text_summary(chain, s, res) -> str:
    si = chain.units == "SI"
    lines = [
        f"chain       : {chain.n_beads} beads, {' : '.join(dict.fromkeys(chain.names[1:]))}, "
        f"striker {chain.names[0]}, wall {'yes' if chain.wall else 'no'}, "
        f"g = {chain.gravity:g}{' m/s^2' if si else ''}, k = {chain.exponent:g}",
        f"integration : {s.method}, dt = {_fmt(s.dt)}{' s' if si else ''}, "
        f"{s.n_steps} steps, energy drift = {s.energy_drift:.2e}",
        f"speed       : {_fmt(s.speed_m_per_s)} {'m/s' if si else 'D per time unit'} "
        f"(time of flight, beads {s.sensors[0]} -> {s.sensors[-1]})",
    ]
    for j, f, w in zip(s.sensors, s.peak_force_N, s.fwhm_beads, strict=True):
        lines.append(
            f"bead {j:<7d}: peak force {_fmt(f)}{' N' if si else ''}, "
            f"FWHM {_fmt(w, '.3f')} beads ({chain.names[j]})"
        )
    lines.append(f"spatial FWHM: {_fmt(s.spatial_fwhm_beads, '.3f')} beads")
    return "\n".join(lines)


def run(args) -> int:
    """Execute ``simulate`` for parsed arguments; returns the exit status.

    Bad input raises ValueError (one line; :func:`lwa.cli.command.main` exits with 2).
    """
    from ..chain.simulate import simulate
    from ..measure.sensors import summarize

    chain = _build_chain(args)
    if args.height is not None:
        from ..chain.lattice import drop_velocity

        args.velocity = drop_velocity(args.height)
    kick = args.kick or ("striker" if chain.has_striker else "bead1")
    sensors = _int_list(args.sensors, "--sensors") if args.sensors else None
    if sensors is not None:
        n = chain.n_beads
        bad = [j for j in sensors if not 1 <= j <= n]
        if bad or len(sensors) < 2:
            raise ValueError(
                f"--sensors={args.sensors!r} is not allowed; give at least two "
                f"increasing beads in 1..{n}"
            )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        res = simulate(
            chain,
            args.velocity,
            t_end=args.t_end,
            dt=args.dt,
            method=args.method,
            steps_per_period=args.steps_per_period,
            sample_interval=args.sample_interval,
            kick=kick,
            stop_at_bead=args.stop_at_bead,
            energy_tolerance=args.energy_tolerance,
            progress=False if args.no_progress else None,
        )
    for w in caught:
        print(f"lwa simulate: warning: {w.message}", file=sys.stderr)
    s = summarize(res, sensors)
    if args.output:
        res.save(args.output)
    if args.plot or args.spacetime:
        import matplotlib

        matplotlib.use("Agg")
        from ..plots.chain import plot_forces, plot_spacetime, save_figure

        if args.plot:
            beads = _int_list(args.plot_beads, "--plot-beads") if args.plot_beads else s.sensors
            ax, _ = plot_forces(res, beads)
            save_figure(ax, args.plot)
        if args.spacetime:
            ax, _ = plot_spacetime(res)
            save_figure(ax, args.spacetime)
    if args.format == "json":
        d = s.to_dict()
        d["chain"] = {
            "n_beads": chain.n_beads,
            "names": list(chain.names),
            "gravity_m_per_s2": chain.gravity,
            "wall": chain.wall,
            "exponent": chain.exponent,
            "units": chain.units,
        }
        d["velocity_m_per_s"] = res.velocity
        d["output"] = args.output
        print(json.dumps(d, indent=2, allow_nan=True))
    else:
        print(_text_summary(chain, s, res))
    return 0
