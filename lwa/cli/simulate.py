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

from . import limits
from .parsers import (
    CLIError,
    finite_json,
    integer_arg,
    number_arg,
    parse_cell,
    parse_exact_list,
    parse_int,
    parse_k,
    parse_numbers,
)

__all__ = ["add_parsers", "run"]

_DESCRIPTION = """Integrate the discrete chain (eq. (motion)) and measure the pulse: time-of-flight
speed between the sensor beads, peak dynamic force and FWHM at each sensor.
SI mode (Hertz contacts, paper's materials) or non-dimensional mode (--k/--masses:
F = kappa delta^k, masses per cell, no gravity). Bad input exits with status 2."""


def _float_list(text: str, name: str) -> list[float]:
    return parse_numbers(text, name)


def _int_list(text: str, name: str) -> list[int]:
    return parse_numbers(text, name, int, "bead numbers like 13,24")


def _configure(p: argparse.ArgumentParser) -> None:
    _chain_options(p)
    _nondimensional_options(p)
    r = p.add_argument_group("run")
    _run_options(r)
    _record_options(r)
    _dissipation_options(p)
    _output_options(p)
    _limit_options(p)
    p.set_defaults(func=run)


def _chain_options(p: argparse.ArgumentParser) -> None:
    """The chain in SI mode: materials, cell, beads, striker, gravity, wall."""
    g = p.add_argument_group("chain (SI mode)")
    g.add_argument(
        "--materials",
        default=None,
        help="materials separated by ':' (steel, ptfe, rubber, bronze, glass, nylon); "
        "bead 1 is the first one (default steel)",
    )
    g.add_argument(
        "--cell",
        default=None,
        help="beads of each material (or of each --masses value) per cell, each 1..20, e.g. 2:1",
    )
    g.add_argument(
        "--sequence",
        default=None,
        help="explicit comma-separated bead materials, bead 1 first (instead of "
        "--materials/--cell)",
    )
    g.add_argument("--beads", default=None, help="number of beads n (default 38)")
    g.add_argument("--striker", default="steel", help="striker material, or 'none' (default steel)")
    g.add_argument("--no-gravity", action="store_true", help="horizontal chain (g = 0)")
    g.add_argument(
        "--gravity",
        type=number_arg,
        default=None,
        metavar="G",
        help="gravitational acceleration in m/s^2 (default 9.80665)",
    )
    g.add_argument("--no-wall", action="store_true", help="free end instead of a wall")
    g.add_argument("--wall-material", default="steel", help="wall material (default steel)")
    g.add_argument(
        "--precompression",
        type=number_arg,
        default=0.0,
        metavar="F0",
        help="constant force on bead 1 towards the wall, N (default 0)",
    )


def _nondimensional_options(p: argparse.ArgumentParser) -> None:
    """The non-dimensional chain: exponent, masses, stiffness, striker mass."""
    n = p.add_argument_group("non-dimensional mode")
    n.add_argument(
        "--k", default=None, help="contact exponent, 1 < k <= 100 (F = kappa d^k), e.g. 3/2"
    )
    n.add_argument("--masses", default=None, help="masses of the cell, e.g. 1,0.5")
    n.add_argument("--kappa", type=number_arg, default=1.0, help="contact stiffness (default 1)")
    n.add_argument(
        "--striker-mass",
        type=number_arg,
        default=None,
        help="striker mass (default: no striker, bead 1 gets the velocity)",
    )


def _run_options(r) -> None:
    """The excitation and the integrator (the "run" group)."""
    v = r.add_mutually_exclusive_group(required=True)
    v.add_argument(
        "--velocity",
        type=number_arg,
        help="impact velocity of the striker (or of bead 1) towards the wall: m/s in SI mode, "
        "D per time unit in non-dimensional mode (--k/--masses)",
    )
    v.add_argument(
        "--height",
        type=number_arg,
        help="drop height of the striker (m); impact velocity sqrt(2 g h) with the chain's g "
        "(--gravity, default 9.80665 m/s^2; 9.80665 also with --no-gravity)",
    )
    r.add_argument(
        "--kick",
        choices=("striker", "bead1"),
        default=None,
        help="which particle gets the velocity (default: the striker if any)",
    )
    r.add_argument(
        "--t-end",
        type=number_arg,
        default=None,
        help="duration in s (default: until the pulse has reflected from the wall)",
    )
    r.add_argument("--dt", type=number_arg, default=None, help="time step in s (default automatic)")
    r.add_argument(
        "--method",
        choices=("bm4", "yoshida4", "verlet"),
        default="bm4",
        help="integrator (default bm4, 4th-order Blanes-Moan)",
    )
    r.add_argument(
        "--steps-per-period",
        type=number_arg,
        default=None,
        help="steps per shortest contact period for the automatic dt",
    )


def _record_options(r) -> None:
    """The record, the observers and the energy check (the "run" group)."""
    r.add_argument(
        "--sample-interval",
        type=number_arg,
        default=None,
        help="time between recorded samples, s (default: every step, capped)",
    )
    r.add_argument(
        "--stop-at-bead",
        type=integer_arg,
        default=None,
        help="stop when the pulse peak reaches this bead",
    )
    r.add_argument(
        "--energy-tolerance",
        type=number_arg,
        default=1e-6,
        help="warn if the relative energy drift exceeds this (default 1e-6)",
    )
    r.add_argument(
        "--record-beads",
        default=None,
        metavar="BEADS",
        help="record only what the sensor forces of these beads need (comma-separated, "
        "e.g. 13,24, or 'sensors' for the --sensors beads): memory O(n + samples x beads) "
        "instead of O(n x samples), so long chains can be recorded every step; needs "
        "--t-end, not with --stop-at-bead or --spacetime; the spatial FWHM is not measured",
    )
    r.add_argument(
        "--stream-peaks",
        action="store_true",
        help="measure the peak time and force of every bead during the run (O(1) numbers "
        "per bead, lwa.chain.stream): JSON 'streamed_peaks', also with --record-beads; "
        "needs --t-end or --sample-interval, not with --stop-at-bead",
    )
    r.add_argument("--no-progress", action="store_true", help="no progress bar")


def _dissipation_options(p: argparse.ArgumentParser) -> None:
    """Damping law and drag."""
    d = p.add_argument_group("dissipation (docs/dissipation.md)")
    d.add_argument(
        "--damping",
        default=None,
        metavar="LAW:PARAM=VALUE[,...]",
        help="dissipative contact law: viscoelastic:tau=T (s), dashpot:gamma=G (kg/s), "
        "hunt-crossley:alpha=A (s/m), power:gamma=G,alpha=X, restitution:e=E, "
        "tsuji:eta=H (1; LAMMPS's tsuji and coeff_restitution); "
        "PARAM.MATERIAL=VALUE for one material (harmonic mean for unlike pairs); the "
        "total force is clipped at zero; integrated by RK4 with located contact events",
    )
    d.add_argument(
        "--drag", type=float, default=0.0, metavar="C", help="on-site drag -C v, kg/s (default 0)"
    )
    d.add_argument(
        "--dissipated-per-contact",
        action="store_true",
        help="JSON: the energy dissipated in every contact (J)",
    )


def _output_options(p: argparse.ArgumentParser) -> None:
    """Sensors, files, figures and the summary format."""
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
        help="save the run to exactly this path, which must end in .npz "
        "(NumPy archive with JSON metadata)",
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


def _limit_options(p: argparse.ArgumentParser) -> None:
    """Limits checked before the run."""
    lim = p.add_argument_group("limits (checked before the run)")
    lim.add_argument(
        "--max-bead-steps",
        type=number_arg,
        default=limits.MAX_BEAD_STEPS,
        help="refuse runs estimated above this many time steps x particles "
        f"(default {limits.MAX_BEAD_STEPS:g}, about "
        f"{limits.format_seconds(limits.MAX_BEAD_STEPS / limits.BEAD_STEPS_PER_S)})",
    )
    lim.add_argument(
        "--max-memory",
        type=number_arg,
        default=limits.MAX_MEMORY_GB,
        metavar="GB",
        help=f"refuse runs estimated above this memory, GB (default {limits.MAX_MEMORY_GB:g})",
    )


def add_parsers(subparsers) -> None:
    """Register ``simulate`` on the ``lwa`` sub-parsers (sets ``func=run``)."""
    p = subparsers.add_parser(
        "simulate",
        help="simulate the discrete chain and measure the pulse",
        description=_DESCRIPTION,
    )
    _configure(p)


#: Largest contact exponent the chain integrator is run with (the tests cover k <= 100;
#: beyond it the contact is a near-hard-sphere collision shorter than any useful step).
MAX_K_CHAIN = 100.0


def _count(text, option: str, minimum: int, why: str = "") -> int:
    """An integer option given as ``38`` or ``1e8`` (an integer value; the grammar of
    :mod:`lwa.validate`)."""
    from ..validate import parse_fraction

    what = f"give an integer >= {minimum}{why}"
    try:
        x = parse_fraction(text, option, what)
    except ValueError:
        raise CLIError(f"{option}={text!r} is not allowed; {what}") from None
    if x.denominator != 1:
        raise CLIError(f"{option}={text!r} is not allowed; {what}")
    if x < minimum:
        raise CLIError(f"{option}={int(x)} is not allowed; {what}")
    return int(x)


def _check_floats(args) -> None:
    f = limits.finite_option
    f(
        args.velocity,
        "--velocity",
        "give the impact velocity, a finite number > 0",
        minimum=0,
        strict=True,
    )
    f(
        args.height,
        "--height",
        "give the drop height in m, a finite number > 0",
        minimum=0,
        strict=True,
    )
    f(
        args.gravity,
        "--gravity",
        "give the gravitational acceleration in m/s^2, a finite number >= 0 (or --no-gravity)",
        minimum=0,
    )
    f(
        args.precompression,
        "--precompression",
        "give the static force in N, a finite number >= 0",
        minimum=0,
    )
    f(
        args.kappa,
        "--kappa",
        "give the contact stiffness, a finite number > 0",
        minimum=0,
        strict=True,
    )
    f(args.striker_mass, "--striker-mass", "give a finite mass > 0", minimum=0, strict=True)
    for opt in (
        "t_end",
        "dt",
        "steps_per_period",
        "sample_interval",
        "energy_tolerance",
        "max_bead_steps",
        "max_memory",
    ):
        name = "--" + opt.replace("_", "-")
        f(getattr(args, opt), name, "give a finite number > 0", minimum=0, strict=True)


def _check_conflicts(args) -> None:
    """Refuse options that contradict each other or that the run would ignore (both named)."""
    if args.no_gravity and args.gravity is not None:
        raise CLIError(
            f"--no-gravity cannot be combined with --gravity={args.gravity!r}: give one "
            "(--no-gravity is g = 0)"
        )
    if args.sequence is not None:
        for other in ("materials", "cell"):
            if getattr(args, other) is not None:
                raise CLIError(
                    f"--sequence cannot be combined with --{other}: --sequence lists every "
                    "bead's material, --materials/--cell describe a periodic cell"
                )
    nondim = args.k is not None or args.masses is not None
    if nondim:
        for other in ("materials", "sequence"):
            if getattr(args, other) is not None:
                raise CLIError(
                    f"--{other} cannot be combined with --k/--masses (non-dimensional mode)"
                )
        si_only = [
            ("--gravity", args.gravity is not None),
            ("--precompression", args.precompression != 0),
        ]
        for opt, given in si_only:
            if given:
                raise CLIError(
                    f"{opt} cannot be combined with --k/--masses: the non-dimensional chain "
                    "has no gravity and no precompression"
                )
    else:
        for opt, given in (("--kappa", args.kappa != 1.0), ("--striker-mass", args.striker_mass)):
            if given is not None and given is not False:
                raise CLIError(
                    f"{opt} goes with --k/--masses (non-dimensional mode); in SI mode the "
                    "materials give the stiffness and --striker the striker"
                )
    for opt in ("materials", "sequence"):
        text = getattr(args, opt)
        sep = ":" if opt == "materials" else ","
        if text is not None and (not text.strip() or any(not t.strip() for t in text.split(sep))):
            raise CLIError(
                f"--{opt}={text!r} is not allowed; give material names separated by "
                f"'{sep}', like {'steel:ptfe' if sep == ':' else 'steel,ptfe,steel'}"
            )


def _build_chain(args):
    from ..chain.lattice import hertz_chain, nondimensional_chain

    _check_conflicts(args)
    nondim = args.k is not None or args.masses is not None
    seq = [s.strip() for s in args.sequence.split(",")] if args.sequence else None
    if args.beads is not None:
        beads = _count(args.beads, "--beads", 2, " (the speed is timed between two beads)")
    else:
        beads = None if seq is not None else 38
    n_est = beads if beads is not None else len(seq)
    mem = float(n_est) * limits.BYTES_PER_BEAD
    if mem > args.max_memory * 1e9:
        raise CLIError(
            f"--beads={args.beads!r}: the chain alone needs about {limits.format_bytes(mem)} "
            f"of memory; the limit is --max-memory={args.max_memory:g} (GB; raise it to run "
            "anyway)"
        )
    if nondim:
        masses = [1.0]
        if args.masses is not None:
            masses = [float(m) for m in parse_exact_list(args.masses, "--masses", "masses > 0")]
        k = 1.5 if args.k is None else parse_k(args.k)
        if k > MAX_K_CHAIN:
            raise CLIError(
                f"--k={args.k!r} is not allowed for the chain; give 1 < k <= {MAX_K_CHAIN:g} "
                "(beyond it the contact is a near-hard-sphere collision the time step does "
                "not resolve)"
            )
        return nondimensional_chain(
            masses,
            beads=beads,
            k=k,
            kappa=args.kappa,
            cell=parse_cell(args.cell, "--cell", n=len(masses)),
            striker_mass=args.striker_mass,
            wall=not args.no_wall,
        )
    gravity = False if args.no_gravity else (True if args.gravity is None else args.gravity)
    striker = None if args.striker.strip().lower() == "none" else args.striker
    materials = args.materials or "steel"
    return hertz_chain(
        materials,
        cell=parse_cell(args.cell, "--cell", n=len(materials.split(":"))),
        beads=beads,
        sequence=seq,
        striker=striker,
        wall=not args.no_wall,
        wall_material=args.wall_material,
        gravity=gravity,
        precompression=args.precompression,
    )


def _fmt(x, spec=".4g", unit=""):
    return "not measured" if x is None or not math.isfinite(x) else format(x, spec) + unit


def _text_summary(chain, s, res) -> str:
    si = chain.units == "SI"
    force = " N" if si else " (non-dimensional force)"
    lines = [
        f"chain       : {chain.n_beads} beads, {' : '.join(dict.fromkeys(chain.names[1:]))}, "
        f"striker {chain.names[0]}, wall {'yes' if chain.wall else 'no'}, "
        f"g = {chain.gravity:g}{' m/s^2' if si else ''}, k = {chain.exponent:.15g}",
        f"integration : {s.method}, dt = {_fmt(s.dt, unit=' s' if si else ' time units')}, "
        f"{s.n_steps} steps, relative energy drift = {s.energy_drift:.2e}"
        + (
            f"\ndissipation : {res.contact_law}, drag {res.drag:g}"
            f"{' kg/s' if si else ''}, dissipated fraction {res.dissipated_fraction:.4g}"
            if res.damped
            else ""
        ),
        f"speed       : {_fmt(s.speed_m_per_s, unit=' m/s' if si else ' D per time unit')} "
        f"(time of flight, beads {s.sensors[0]} -> {s.sensors[-1]})",
    ]
    for j, f, w in zip(s.sensors, s.peak_force_N, s.fwhm_beads, strict=True):
        lines.append(
            f"bead {j:<7d}: peak dynamic force {_fmt(f, unit=force)}, "
            f"temporal FWHM {_fmt(w, '.3f', ' beads')} ({chain.names[j]})"
        )
    sp = res.streamed
    if sp is not None:
        tr = "none" if math.isinf(sp.reflection_time) else _fmt(sp.reflection_time, unit=" s")
        lines.append(
            f"streamed    : peaks of beads 1..{sp.beads.size}, largest dynamic sensor force "
            f"{_fmt(sp.largest_sensor_force, unit=force)}, reflection time {tr} (--format json)"
        )
    where = f"at the peak time of bead {s.sensors[-1]}"
    if res.particles is not None:
        where = "--record-beads: no profile recorded"
    lines.append(f"spatial FWHM: {_fmt(s.spatial_fwhm_beads, '.3f', ' beads')} ({where})")
    return "\n".join(lines)


def _sensors(args, chain) -> list[int] | None:
    if args.sensors is None:
        n = chain.n_beads
        default = [max(1, n // 3), max(2, (2 * n) // 3)]  # as lwa.measure.sensors.summarize
        if args.stop_at_bead is not None and default[-1] > args.stop_at_bead:
            raise CLIError(
                f"--stop-at-bead={args.stop_at_bead} is not allowed with the default sensors "
                f"{default[0]},{default[1]} (n/3, 2n/3): the run would stop before the pulse "
                "reaches them; give --sensors up to that bead or a later --stop-at-bead"
            )
        return None
    sensors = _int_list(args.sensors, "--sensors")
    n = chain.n_beads
    if any(not 1 <= j <= n for j in sensors) or len(sensors) < 2 or sensors != sorted(set(sensors)):
        raise CLIError(
            f"--sensors={args.sensors!r} is not allowed; give at least two increasing beads "
            f"in 1..{n}"
        )
    if args.stop_at_bead is not None and sensors[-1] > args.stop_at_bead:
        raise CLIError(
            f"--sensors={args.sensors!r} is not allowed with --stop-at-bead={args.stop_at_bead}: "
            "the run stops when the pulse peak reaches that bead, so every sensor must be "
            f"<= {args.stop_at_bead}"
        )
    return sensors


def _record_beads(args, chain, sensors, plot_beads) -> list[int] | None:
    """The beads of ``--record-beads`` (checked against the other options), or None."""
    if args.record_beads is None:
        return None
    n = chain.n_beads
    opt = f"--record-beads={args.record_beads!r}"
    sens = sensors if sensors is not None else [max(1, n // 3), max(2, (2 * n) // 3)]
    if args.record_beads.strip().lower() == "sensors":
        beads = list(sens)
    else:
        beads = _int_list(args.record_beads, "--record-beads")
        if any(not 1 <= j <= n for j in beads):
            raise CLIError(f"{opt} is not allowed; give beads in 1..{n} (or 'sensors')")
    if args.t_end is None:
        raise CLIError(
            f"{opt} needs --t-end: the default duration looks at every bead (give the "
            "duration in s, e.g. that of a run without --record-beads)"
        )
    if args.stop_at_bead is not None:
        raise CLIError(f"{opt} is not allowed with --stop-at-bead (its test looks at every bead)")
    if args.spacetime:
        raise CLIError(f"{opt} is not allowed with --spacetime (it draws every bead)")
    missing = sorted(set(sens) - set(beads))
    if missing:
        what = "--sensors" if sensors is not None else "the default sensors (n/3, 2n/3)"
        raise CLIError(
            f"{opt} is not allowed: it does not record {what} "
            f"{','.join(map(str, missing))}; add them (or use --record-beads sensors)"
        )
    missing = sorted(set(plot_beads or []) - set(beads))
    if missing:
        raise CLIError(
            f"{opt} is not allowed: it does not record the --plot-beads "
            f"{','.join(map(str, missing))}; add them"
        )
    return sorted(set(beads))


def _default_record(args, chain, sensors, plot_beads, excitation) -> list[int] | None:
    """The sensors (and plotted beads), recorded every step, where the default record of
    every particle would sample coarser than T/2 (T the shortest contact period: what the
    peaks and widths need, as for --sample-interval); else None (every particle).

    The record of every particle holds at most ~4e6 numbers per array, so on long chains
    its interval grows with the chain; the sensors alone are recorded densely instead.
    Only with a fixed duration (--t-end) and where nothing needs every bead (no
    --stop-at-bead, --spacetime or damping, whose path records every particle).
    """
    if (
        args.t_end is None
        or args.stop_at_bead is not None
        or args.spacetime
        or args.sample_interval is not None
        or args.damping is not None
        or args.drag
    ):
        return None
    from ..chain.simulate import _MAX_RECORD, DEFAULT_STEPS_PER_PERIOD, shortest_period

    period = shortest_period(chain, excitation)
    spp = args.steps_per_period or DEFAULT_STEPS_PER_PERIOD[args.method]
    dt = period / spp if args.dt is None else args.dt
    n_steps = max(1.0, args.t_end / dt)
    if not math.isfinite(n_steps):  # refused by _estimate (too many steps)
        return None
    every = max(1.0, math.ceil(n_steps / max(1, _MAX_RECORD // (chain.n_beads + 1))))
    if every * dt <= period / 2:
        return None
    n = chain.n_beads
    sens = sensors if sensors is not None else [max(1, n // 3), max(2, (2 * n) // 3)]
    args.record_note = (
        f"recorded the sensors only (every particle would be sampled every {every * dt:.3g}"
        f"{' s' if chain.units == 'SI' else ''}, coarser than T/2 = {period / 2:.3g}; "
        "give --sample-interval to record every particle)"
    )
    return sorted(set(sens) | set(plot_beads or []))


def _estimate(args, chain, excitation, recorded=None):
    """dt, estimated steps, bead-steps and memory of the run; refuses what cannot work."""
    from ..chain.simulate import (
        _MAX_RECORD,
        DEFAULT_STEPS_PER_PERIOD,
        default_t_end,
        shortest_period,
    )

    period = shortest_period(chain, excitation)
    spp = args.steps_per_period or DEFAULT_STEPS_PER_PERIOD[args.method]
    dt = period / spp if args.dt is None else args.dt
    if dt > period / 10:
        raise CLIError(
            f"--dt={args.dt!r} is not allowed; it must resolve the shortest contact period "
            f"T = {period:.3g}{' s' if chain.units == 'SI' else ''}: give dt <= T/10 = "
            f"{period / 10:.3g} (the automatic dt is T/{spp:g} = {period / spp:.3g})"
        )
    if args.sample_interval is not None and args.sample_interval > period / 2:
        raise CLIError(
            f"--sample-interval={args.sample_interval!r} is not allowed; the peaks and widths "
            f"need samples at least every T/2 = {period / 2:.3g}"
            f"{' s' if chain.units == 'SI' else ''} (T the shortest contact period)"
        )
    t_ref = default_t_end(chain, excitation)
    if args.t_end is not None:
        t_end = args.t_end
    elif args.stop_at_bead is not None:  # stops when the peak reaches the bead
        t_end = t_ref * max(args.stop_at_bead / chain.n_beads, 0.1)
    else:
        t_end = t_ref
    n_steps = max(1.0, t_end / dt)
    particles = chain.n_beads + 1
    rec = particles if recorded is None else recorded  # the columns of the record
    if not math.isfinite(n_steps * particles):
        n_steps = math.inf
        every = 1.0
    elif args.sample_interval is None:
        every = max(1.0, math.ceil(n_steps / max(1, _MAX_RECORD // rec)))
    else:
        every = max(1.0, round(args.sample_interval / dt))
    samples = n_steps / every + 1
    record = 2 * samples * rec * 8  # displacements and velocities
    memory = chain.n_beads * limits.BYTES_PER_BEAD + record * (1 + limits.POSTPROCESS_COPIES)
    limits.check_resources(
        n_steps * particles,
        memory,
        max_bead_steps=args.max_bead_steps,
        max_memory_gb=args.max_memory,
        what=f"the run ({n_steps:.3g} steps of dt = {dt:.3g}{' s' if chain.units == 'SI' else ''}"
        f" x {particles} particles)",
    )
    return t_ref, dt


def _hertz_range(chain, excitation) -> None:
    if chain.units != "SI":
        return
    delta, ratio, c = limits.hertz_overlap(chain, excitation)
    n = chain.n_beads
    where = (
        f"the contact of bead {n} with the wall"
        if c == n
        else ("the striker contact" if c == 0 else f"the contact of beads {c} and {c + 1}")
    )
    text = (
        f"estimated largest overlap {delta:.3g} m = {ratio:.3g} x the bead radius at {where} "
        "(an upper bound: static overlap plus all of the impact energy in that contact)"
    )
    if ratio > 1:
        raise CLIError(
            text + "; the Hertz contact law is meaningless beyond overlaps of the radius: lower "
            "--velocity/--height/--precompression/--gravity"
        )
    if ratio > limits.WARN_OVERLAP:
        print(
            f"lwa simulate: warning: {text}; above {limits.WARN_OVERLAP:.0%} of the radius "
            "the contact radius is no longer small against the bead (Hertz's assumption)",
            file=sys.stderr,
        )


def _max_sensor_force(res) -> float:
    """Largest dynamic sensor force of any bead over the record (N): the maximum of
    ``res.sensor_forces()`` (:attr:`lwa.chain.SimulationResult.largest_sensor_force`,
    shared with the reflection cut-off of :func:`lwa.measure.sensors.summarize`)."""
    return res.largest_sensor_force


def _not_reached(res, s) -> str | None:
    """Why the speed cannot be measured (a sensor the pulse did not reach), or None."""
    ref = _max_sensor_force(res) if res.t.size > 1 else 0.0
    t_last = float(res.t[-1])
    for j, f, tp in zip(s.sensors, s.peak_force_N, s.peak_time_s, strict=True):
        if not (ref > 0 and f >= 0.01 * ref and tp < t_last):
            return (
                f"the pulse did not reach sensor bead {j} within the run (t = 0..{t_last:.3g}"
                f"{' s' if res.chain.units == 'SI' else ''}, {res.n_steps} steps)"
            )
    if not (math.isfinite(s.speed_m_per_s) and s.speed_m_per_s > 0):
        return "the peaks at the sensors are not in order of arrival"
    return None


def _summary_dict(s, chain, res, args) -> dict:
    d = s.to_dict()
    not_measured = []
    for key, val in list(d.items()):
        if isinstance(val, float) and not math.isfinite(val):
            d[key] = None
            not_measured.append(key)
        elif isinstance(val, list):
            if any(isinstance(x, float) and not math.isfinite(x) for x in val):
                not_measured.append(key)
            d[key] = [None if isinstance(x, float) and not math.isfinite(x) else x for x in val]
    d["not_measured"] = not_measured
    si = chain.units == "SI"
    d["conventions"] = {
        "system": chain.units,
        "speed": "m/s" if si else "D per time unit",
        "force": "N" if si else "non-dimensional (F = kappa delta^k)",
        "time": "s" if si else "non-dimensional time unit",
        "fwhm_beads": "beads (temporal FWHM x speed / local bead spacing)",
        "spatial_fwhm_beads": "beads, at the peak time of the last sensor",
        "energy_drift": "max |E(t) - E(0)| / (initial kinetic + elastic energy)",
        "null": "not measured (the pulse is not resolved at that sensor)",
        "keys": "the *_m_per_s, *_N, *_s keys hold non-dimensional values when units is "
        "'nondimensional'",
    }
    d["chain"] = {
        "n_beads": chain.n_beads,
        "striker": chain.names[0] if chain.has_striker else None,
        "bead_names": list(chain.names[1:]),
        "gravity_m_per_s2": chain.gravity,
        "wall": chain.wall,
        "exponent": chain.exponent,
        "units": chain.units,
    }
    d["record_beads"] = res.parameters.get("record_beads")
    if getattr(args, "record_note", None):
        d["conventions"]["record_beads"] = args.record_note
    sp = res.streamed
    if sp is not None:
        d["streamed_peaks"] = {
            "beads": sp.beads.tolist(),
            "peak_time_s": sp.times.tolist(),
            "peak_force_N": sp.forces.tolist(),
            "reflection_time_s": None if math.isinf(sp.reflection_time) else sp.reflection_time,
            "largest_sensor_force_N": sp.largest_sensor_force,
            "not_measured": sp.overflowed.tolist(),
        }
        d["conventions"]["streamed_peaks"] = (
            "first peak (>= half the maximum, t <= reflection time) of every bead's dynamic "
            "sensor force, measured during the run; null: not measured"
        )
    d["contact_law"] = None if res.contact_law is None else res.contact_law.to_dict()
    d["drag_kg_per_s"] = res.drag
    d["dissipated_fraction"] = res.dissipated_fraction
    d["dissipated_J"] = res.dissipated_J
    if getattr(args, "dissipated_per_contact", False) and res.dissipated_contacts is not None:
        d["dissipated_per_contact_J"] = res.dissipated_contacts.tolist()
    d["conventions"]["dissipated_fraction"] = (
        "energy dissipated by the end of the run over the initial kinetic + elastic energy"
    )
    if res.damped:
        d["conventions"]["energy_drift"] = (
            "max |E(t) - E(0)| / (initial kinetic + elastic energy), E = kinetic + elastic "
            "- external work potential + dissipated energy: the closure of the balance"
        )
    d["conventions"]["sensor_force"] = (
        "mean of the bead's two total contact forces (elastic + damping, clipped at zero)"
    )
    d["velocity_m_per_s"] = res.velocity  # key names say SI; units["system"] tells
    d["output"] = args.output
    return d


#: SciPy modules numba imports only to probe for it (see _load_numba_without_scipy).
_SCIPY_PROBES = ("scipy", "scipy.linalg.cython_blas")


# Kept for the fixed-cost target of lwa simulate: benchmarks/bench_simulate.py ("fixed
# cost", --fixed-only) times the command with and without it (RESULTS_simulate.md);
# tests/test_imports.py checks that both print the same.
def _load_numba_without_scipy() -> None:
    """Import numba and its CPU target's array functions without SciPy.

    ``import numba`` imports ``scipy`` only to check its version, and
    ``numba.np.arraymath`` (loaded with the CPU target, before any compiled function,
    cached or not, can run) imports ``scipy.linalg.cython_blas`` only to set a flag that
    makes ``np.convolve`` / ``np.correlate`` in compiled code use BLAS (its
    ``_HAVE_BLAS``): none of lwa's kernels calls them. Both imports see SciPy as
    absent while numba loads; afterwards SciPy imports normally (``np.dot`` and
    ``np.linalg`` in compiled code import their BLAS when compiled). Only in the
    ``lwa simulate`` process, which runs lwa's kernels alone; nothing to do if numba or
    SciPy is already loaded.
    """
    if "numba" in sys.modules or any(name in sys.modules for name in _SCIPY_PROBES):
        return
    for name in _SCIPY_PROBES:
        sys.modules[name] = None  # an import of it raises ImportError
    try:
        import numba  # noqa: F401
        import numba.np.arraymath  # noqa: F401
    finally:
        for name in _SCIPY_PROBES:
            if sys.modules.get(name, 0) is None:
                del sys.modules[name]


def _check_reach(args, chain, sensors, excitation) -> None:
    """Refuse, before the run, a sensor the pulse cannot reach within ``--t-end``.

    :func:`lwa.chain.simulate.arrival_estimate` is a lower bound of the arrival (the true
    arrival is 1.1-1.9 times it on the paper's and the theory's chains), so a sensor
    beyond it is refused only where the pulse surely does not arrive; one between the
    bound and the true arrival is reported after the run.
    """
    if args.t_end is None:
        return
    from ..chain.simulate import arrival_estimate

    n = chain.n_beads
    far = max(sensors) if sensors else max(2, (2 * n) // 3)  # the default sensors' last
    est = arrival_estimate(chain, excitation, far)
    if est > args.t_end:
        unit = "s" if chain.units == "SI" else "time units"
        raise CLIError(
            f"--t-end={args.t_end:g} is too short for sensor bead {far}: the pulse needs at "
            f"least {est:.3g} {unit} to reach it (a lower bound); give a larger --t-end "
            "or nearer --sensors"
        )


def _observers(args) -> list:
    """The run's observers from the options: --stop-at-bead, --stream-peaks."""
    from ..chain.observers import StopAtBead, StreamPeaks

    out = []
    if args.stop_at_bead is not None:
        out.append(StopAtBead(args.stop_at_bead))
    if args.stream_peaks:
        out.append(StreamPeaks())
    return out


def run(args) -> int:
    """Execute ``simulate`` for parsed arguments; returns the exit status.

    Everything that can be checked before the run is (values, output paths, estimated
    steps and memory, the Hertz range); bad input raises CLIError/ValueError (one line;
    :func:`lwa.cli.command.main` exits with 2). A run whose sensors the pulse did not reach
    is an error too (the run is still saved with ``-o``); a width that cannot be resolved
    is printed as "not measured" (JSON null, listed in ``not_measured``).
    """
    from ..chain.excitations import BeadKick, Striker
    from ..chain.options import Record
    from ..chain.simulate import simulate
    from ..measure.sensors import summarize

    _check_floats(args)
    if args.damping is not None:  # parsed before the run (a grammar, never evaluated)
        from ..chain.contacts import parse_contact_law

        parse_contact_law(args.damping)
    limits.check_output_file(args.output, "-o", (".npz",))
    limits.check_output_file(args.plot, "--plot", (".png", ".pdf", ".svg"))
    limits.check_output_file(args.spacetime, "--spacetime", (".png", ".pdf", ".svg"))
    chain = _build_chain(args)
    if args.height is not None:
        from ..chain.lattice import STANDARD_GRAVITY, drop_velocity

        # the chain's g (9.80665 m/s^2 unless --gravity; standard g with --no-gravity)
        args.velocity = drop_velocity(args.height, chain.gravity or STANDARD_GRAVITY)
    kick = args.kick or ("striker" if chain.has_striker else "bead1")
    if args.stop_at_bead is not None:
        parse_int(args.stop_at_bead, "--stop-at-bead", minimum=1, maximum=chain.n_beads)
    sensors = _sensors(args, chain)
    plot_beads = None
    if args.plot_beads is not None:
        plot_beads = _int_list(args.plot_beads, "--plot-beads")
    if plot_beads is not None and any(not 1 <= j <= chain.n_beads for j in plot_beads):
        raise CLIError(
            f"--plot-beads={args.plot_beads!r} is not allowed; give beads in 1..{chain.n_beads}"
        )
    if kick == "striker" and not chain.has_striker:
        raise CLIError("--kick=striker is not allowed: the chain has no striker; use --kick bead1")
    excitation = (Striker if kick == "striker" else BeadKick)(args.velocity)
    _check_reach(args, chain, sensors, excitation)
    record_beads = _record_beads(args, chain, sensors, plot_beads)
    if record_beads is None:
        record_beads = _default_record(args, chain, sensors, plot_beads, excitation)
    if args.stream_peaks and (
        args.stop_at_bead is not None or (args.t_end is None and args.sample_interval is None)
    ):
        raise CLIError(
            "--stream-peaks is not allowed "
            + (
                f"with --stop-at-bead={args.stop_at_bead}"
                if args.stop_at_bead is not None
                else "without --t-end or --sample-interval"
            )
            + ": it needs a fixed sample grid"
        )
    recorded = None
    if record_beads is not None:
        from ..chain.record import sensor_particles

        recorded = int(sensor_particles(record_beads, chain.n_beads).size)
    _hertz_range(chain, excitation)
    _estimate(args, chain, excitation, recorded)
    _load_numba_without_scipy()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        res = simulate(
            chain,
            excitation,
            t_end=args.t_end,
            dt=args.dt,
            method=args.method,
            steps_per_period=args.steps_per_period,
            record=Record(interval=args.sample_interval, beads=record_beads),
            observers=_observers(args),
            energy_tolerance=args.energy_tolerance,
            progress=False if args.no_progress else None,
            damping=args.damping,
            drag=args.drag,
        )
    for w in caught:
        print(f"lwa simulate: warning: {w.message}", file=sys.stderr)
    if args.output:
        res.save(args.output)
    saved = f"; the run is saved in {args.output}" if args.output else ""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # unresolved widths are NaN
        try:
            s = summarize(res, sensors)
        except IndexError:  # pragma: no cover - a record too short for the measurement
            raise CLIError(
                "the pulse cannot be measured: the record is too short (--t-end)" + saved
            ) from None
    why = _not_reached(res, s)
    if why:
        raise CLIError(
            why + "; give a longer --t-end (the default runs until the reflection from the "
            "wall) or sensors nearer bead 1" + saved
        )
    if args.plot or args.spacetime:
        import matplotlib

        matplotlib.use("Agg")
        from ..plots.chain import plot_forces, plot_spacetime, save_figure

        if args.plot:
            ax, _ = plot_forces(res, plot_beads or s.sensors)
            save_figure(ax, args.plot)
        if args.spacetime:
            ax, _ = plot_spacetime(res)
            save_figure(ax, args.spacetime)
    if args.format == "json":
        print(
            json.dumps(finite_json(_summary_dict(s, chain, res, args)), indent=2, allow_nan=False)
        )
    else:
        print(_text_summary(chain, s, res))
    return 0
