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

from . import limits
from .parsers import (
    CLIError,
    add_model_argument,
    finite_json,
    integer_arg,
    number_arg,
    parse_cell,
    parse_int,
    parse_k,
    parse_numbers,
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
    p.add_argument(
        "--k", default="3/2", help="contact exponent, 1.01 <= k <= 100 (3/2, 2, 2.5, ...)"
    )
    p.add_argument(
        "--omega",
        default="0.05:1:20",
        help="mass ratios of the simulated chain: number, list a,b,c or range "
        "start:stop:count (default 0.05:1:20)",
    )
    add_model_argument(p, default="all")
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run on a dask cluster: 'local' (a LocalCluster of --workers processes) or a "
        "scheduler address tcp://host:port (needs the distributed extra)",
    )
    p.add_argument(
        "--scheduler-timeout",
        type=number_arg,
        default=None,
        metavar="S",
        help="seconds to wait for the scheduler at --scheduler ADDRESS to answer (default "
        "lwa.distributed.CONNECT_TIMEOUT, 3 s)",
    )
    p.add_argument(
        "--cell",
        default="1:1",
        help="N1:N2 cell of the simulated chain: N1 beads of mass 1, then N2 of mass omega, "
        "each 1..20 (default 1:1)",
    )
    p.add_argument("-o", "--output", default="compare", help="output folder (default compare/)")
    p.add_argument(
        "--workers",
        type=integer_arg,
        default=None,
        help="parallel processes (default: the CPUs available)",
    )
    p.add_argument(
        "--beads", type=integer_arg, default=250, help="chain length, 140..100000 (default 250)"
    )
    p.add_argument(
        "--velocities",
        default=None,
        help="kick velocities of bead 1, one run each (default 0.5,1,2; with --damping 1)",
    )
    p.add_argument(
        "--event-refinement",
        type=integer_arg,
        default=1,
        help="contact-event sub-steps of the integrator, 1..1024 (default 1; see docs)",
    )
    p.add_argument(
        "--damping",
        default=None,
        metavar="LAW:PARAM=VALUE",
        help="a dissipative contact law with non-dimensional parameters (e.g. "
        "viscoelastic:tau=0.005, dashpot:gamma=0.01; see lwa simulate --help): instead of "
        "the elastic models, hold the adiabatic attenuation law (lwa attenuation) against "
        "the damped chain's peak sensor force after --after beads (1:1 cell only)",
    )
    p.add_argument(
        "--after",
        default="50,130",
        help=f"with --damping: beads after bead {DEFAULT_START_BEAD} (where the law starts "
        "from the simulated peak force) at which the law is compared (default 50,130)",
    )
    p.add_argument("--no-figures", action="store_true", help="write only the tables")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--format",
        choices=("text", "json"),
        default="text",
        help="what to print: the Markdown table (text) or JSON",
    )
    p.add_argument(
        "--max-bead-steps",
        type=number_arg,
        default=limits.MAX_BEAD_STEPS,
        help=f"refuse sweeps estimated above this many time steps x particles in all "
        f"(default {limits.MAX_BEAD_STEPS:g})",
    )
    p.add_argument(
        "--max-memory",
        type=number_arg,
        default=limits.MAX_MEMORY_GB,
        metavar="GB",
        help="refuse sweeps whose runs in parallel are estimated above this memory, GB "
        f"(default {limits.MAX_MEMORY_GB:g})",
    )
    p.set_defaults(func=run)


def add_parsers(subparsers) -> None:
    """Register ``compare`` on the ``lwa`` sub-parsers (sets ``func=run``)."""
    p = subparsers.add_parser(
        "compare", help="theory versus simulation for any k and omega", description=_DESCRIPTION
    )
    _configure(p)


#: Units and conventions of the numbers in ``lwa compare --format json`` (key ``units``).
UNITS = {
    "system": "non-dimensional 1:1 dimer: masses 1 (bead 1, kicked) and omega, contact force "
    "delta^k (unit stiffness), lengths in D (bead spacing), time unit sqrt(1/1) of that chain",
    "omega": "m2/m1 of the simulated chain; omega_heavy = min(omega, 1/omega)",
    "speed": "lattice speed c, D per time unit",
    "Vs, Vs_over_v0": "speed in the rescaled time tau of eq4; divided by the kick velocity",
    "peak_strain_over_v0": "peak strain B (overlap / D) divided by the kick velocity",
    "fwhm_*": "full widths at half maximum, in D (temporal FWHM x local speed)",
    "amplitude_constant": "B / V_s^(2/(k-1)), dimensionless",
    "exponent": "fitted p of B ~ V_s^p over the kick velocities (theory 2/(k-1))",
    "beta, beta_fit": "1/D",
    "err_*": "in each of predictions: relative error (theory - measured) / measured, a "
    "fraction (0.1 = +10 %)",
    "decay_per_100": "fraction of the amplitude (peak strain) lost per 100 beads: 1 - exp(100 s), "
    "s the slope of ln B_c against x_c over the window, per kind of contact, averaged",
    "settle_*, split, wake, alternation, double_hump, fit_rms*": "fractions",
    "settled": "the pulse loses at most 5 % of its amplitude per 100 beads (decay_per_100) "
    "and its fwhm_strain and amplitude_constant change by < 1 % between the two halves of "
    "the window, wake < 0.5, split < 0.2 (lwa.measure.settled_failures; unsettled names "
    "the failed criteria); errors are summarised over settled omegas only",
    "energy_drift": "max |E(t) - E(0)| / E(0)",
    "wall_time, elapsed_s": "s (wall clock)",
    "null": "no value: the model has no pulse there (see its reason) or not measured",
}


#: First bead of ``lwa compare --damping`` (lwa.compare.damped.DEFAULT_START).
DEFAULT_START_BEAD = 20

#: Largest chain of ``lwa compare --damping`` (its integrator records every particle).
MAX_DAMPED_BEADS = 2000

#: Units and conventions of ``lwa compare --damping --format json``.
DAMPED_UNITS = {
    "system": UNITS["system"],
    "damping": "the contact law, non-dimensional parameters (tau in time units, gamma in "
    "mass / time units)",
    "beads": "the start bead, then the compared beads",
    "simulated, predicted": "peak dynamic sensor force at beads (mean of the bead's two total "
    "contact forces, elastic + damping, clipped at zero; unit stiffness): the chain's and "
    "the adiabatic attenuation law's from the start bead",
    "errors": "(predicted - simulated) / simulated at the compared beads, a fraction",
    "fall": "1 - simulated[-1] / simulated[0]",
    "wave": "the travelling wave of the law: exact (monomer, anti-resonances), the branch "
    "model's extended-zone wave (near the monomer, the light bead not slaved) or longwave "
    "(the m1 arch)",
    "radiation": "where the elastic pulse's radiation in the law comes from (theory: the "
    "tangent chain about an exact wave; none where no theory predicts it)",
    "radiation_per_100": "that radiation: fraction of the elastic pulse's peak strain lost per "
    "100 beads",
    "dissipated_fraction": "energy dissipated by the end of the run / initial energy",
    "energy_drift": "max |kinetic + elastic + dissipated - initial| / initial",
}

#: Smallest contact exponent of ``lwa compare`` (the exact model's range starts there too;
#: at k = 1 + 1e-7 the measured amplitude constant divides by V_s^(2e7) = 0).
MIN_K = 1.01

#: Decay of the amplitude per 100 beads above which a settled omega is flagged.
DECAY_WARN = 0.05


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
    decaying = [  # the measured rows only (the JSON of every run is not needed here)
        (r["omega"], r["decay_per_100"])
        for r in (c.row() for c in sw.comparisons)
        if r.get("settled") and (r.get("decay_per_100") or 0) > DECAY_WARN
    ]
    if decaying:
        lines.append(
            f"warning: marked settled but the amplitude decays by more than {DECAY_WARN:.0%} "
            "per 100 beads at "
            + ", ".join(f"omega = {o:.3g} ({100 * dcy:.0f} %)" for o, dcy in decaying)
            + "; their errors compare the theory with a pulse that is still changing"
        )
    n_uns = int((~sw.settled).sum())
    if n_uns:
        lines.append(
            "not settled at omega = " + ", ".join(f"{o:.3g}" for o in sw.omegas[~sw.settled])
        )
    return "\n".join(lines)


def _estimate(args, omegas, k, velocities) -> None:
    """Refuse a sweep whose estimated bead-steps or memory exceed the limits.

    Each run (:func:`lwa.measure.pulse.measure_pulse`) samples every step of the automatic
    dt until the pulse reaches bead ``beads - 20``, about ``0.6 x default_t_end`` (the
    default duration reaches the wall with a margin of 1.6); the record of displacements
    (``samples x (beads + 1) x 8`` bytes) grows by doubling, so up to twice that is held.
    """
    import os

    from ..chain import BeadKick, nondimensional_chain
    from ..chain.simulate import auto_timestep, default_t_end
    from ..measure.pulse import cell_masses

    steps = []
    for o in omegas:
        masses = cell_masses(float(o), args.cell) if args.cell else [1.0, float(o)]
        ch = nondimensional_chain(masses, args.beads, k=k)
        kick = BeadKick(min(velocities))
        steps.append(0.6 * default_t_end(ch, kick) / auto_timestep(ch, kick))
    particles = args.beads + 1
    total = sum(steps) * len(velocities) * particles
    workers = args.workers or os.cpu_count() or 1
    worst = max(steps)
    memory = (
        min(workers, len(omegas) * len(velocities))
        * 2
        * worst
        * particles
        * 8
        * (1 + limits.POSTPROCESS_COPIES)
    )
    i = int(max(range(len(steps)), key=steps.__getitem__))
    limits.check_resources(
        total,
        memory,
        max_bead_steps=args.max_bead_steps,
        max_memory_gb=args.max_memory,
        what=f"the sweep ({len(omegas)} omega x {len(velocities)} velocities; the longest run, "
        f"omega = {float(omegas[i]):g}, about {worst:.3g} steps of {particles} particles)",
    )


def _refuse_with_damping(args) -> None:
    """Options of the elastic comparison that ``--damping`` does not use are refused."""
    given = {
        "--model": args.model != ["all"],
        "--cell": args.cell not in (None, "1:1"),
        "--scheduler": args.scheduler is not None,
        "--event-refinement": args.event_refinement != 1,
    }
    for opt, yes in given.items():
        if yes:
            raise CLIError(
                f"{opt} does not go with --damping (the damped comparison runs the 1:1 "
                "chain in this process, with the dissipative integrator, against the "
                "attenuation law); drop one of them"
            )
    parse_int(args.beads, "--beads", minimum=140, maximum=MAX_DAMPED_BEADS)


def _run_damped(args, omegas, k, velocities) -> int:
    """``lwa compare --damping``: the attenuation law against the damped chain."""
    from ..chain.contacts import parse_contact_law
    from ..compare.damped import compare_damped

    try:
        law = parse_contact_law(args.damping)  # a grammar, never evaluated
    except ValueError as exc:
        raise CLIError(f"--damping={args.damping!r}: {exc}") from None
    if law.elastic:
        raise CLIError(f"--damping={args.damping!r} is elastic; give a dissipative law")
    if law.materials:
        raise CLIError(
            f"--damping={args.damping!r} has per-material values; the non-dimensional chain "
            "has no materials: give one value"
        )
    after = [int(x) for x in parse_numbers(args.after, "--after", int, "beads like 50,130")]
    if not after or any(a <= 0 for a in after) or sorted(set(after)) != after:
        raise CLIError(f"--after={args.after!r}: give increasing bead counts > 0, e.g. 50,130")
    last = DEFAULT_START_BEAD + after[-1]
    if args.beads < last + 10:
        raise CLIError(
            f"--beads={args.beads} is too short for --after={args.after}: the chain must reach "
            f"bead {last + 10} (10 beads past the last compared bead {last})"
        )
    limits.check_output_dir(args.output, "-o")
    t0 = time.perf_counter()
    rows = [
        compare_damped(float(o), k, law, velocity=float(v), beads=args.beads, after=after)
        for o in omegas
        for v in velocities
    ]
    paths = {}
    if not args.no_figures:
        paths["damped"] = _damped_figure(rows, args.output)
    elapsed = time.perf_counter() - t0
    if args.format == "json":
        d = {"k": k, "damping": str(law), "rows": [r.to_dict() for r in rows]}
        d.update(outputs=paths, elapsed_s=elapsed, units=DAMPED_UNITS)
        print(json.dumps(finite_json(d), indent=1, allow_nan=False))
        return 0
    head = " | ".join(f"F({b}) sim / law (err)" for b in rows[0].beads[1:])
    print(
        f"| omega | v0 | wave | radiation per 100 | F({rows[0].beads[0]}) | {head} | fall "
        "| dissipated |"
    )
    print("|" + "---|" * (7 + len(rows[0].beads) - 1))
    for r in rows:
        cells = " | ".join(
            f"{s:.4g} / {p:.4g} ({e:+.1%})"
            for s, p, e in zip(r.simulated[1:], r.predicted[1:], r.errors)
        )
        print(
            f"| {r.omega:g} | {r.velocity:g} | {r.wave} | {r.radiation_per_100:.2%} | "
            f"{r.simulated[0]:.4g} | {cells} | "
            f"{r.fall:.0%} | {r.dissipated_fraction:.0%} |"
        )
    print(f"k = {k:g}, {law}; wrote {', '.join(sorted(paths.values())) or 'no files'} in "
          f"{elapsed:.1f} s")  # fmt: skip
    return 0


def _damped_figure(rows, outdir) -> str:
    import os

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(outdir, exist_ok=True)
    fig, axes = plt.subplots(1, len(rows), figsize=(4.2 * len(rows), 3.6), squeeze=False)
    for ax, r in zip(axes[0], rows):
        r.plot(ax=ax)
    fig.tight_layout()
    path = os.path.join(outdir, "damped.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def run(args) -> int:
    """Run ``lwa compare`` from parsed arguments; returns the exit status."""
    from .. import compare

    k = parse_k(args.k)
    omegas = parse_omega(args.omega, positive=True)
    args.cell = parse_cell(args.cell, "--cell", n=2)
    limits.finite_option(
        args.scheduler_timeout, "--scheduler-timeout", "give seconds > 0", minimum=0, strict=True
    )
    if args.scheduler_timeout is not None and args.scheduler is None:
        raise CLIError("--scheduler-timeout goes with --scheduler (a dask cluster); give both")
    models = selected_models(args.model)
    default_v = "1" if args.damping is not None else "0.5,1,2"
    velocities = parse_velocities(default_v if args.velocities is None else args.velocities)
    if args.workers is not None:
        parse_int(args.workers, "--workers", minimum=1)
    if args.damping is not None:
        _refuse_with_damping(args)
    else:
        parse_int(args.beads, "--beads", minimum=140, maximum=100_000)
    parse_int(args.event_refinement, "--event-refinement", minimum=1, maximum=1024)
    if omegas.size > 1000:
        raise CLIError(f"--omega={args.omega!r}: at most 1000 mass ratios per sweep")
    from .simulate import MAX_K_CHAIN

    if k < MIN_K:
        raise CLIError(
            f"--k={args.k!r} is not allowed for lwa compare; give k >= {MIN_K:g}: the pulse "
            "width grows as 1/(k-1) (about 5 D x 0.5/(k-1)), beyond any chain of --beads <= "
            "100000 near k = 1, and the measured B/V_s^(2/(k-1)) leaves the range of a double "
            "(lwa beta gives the theory for any k > 1)"
        )
    if k > MAX_K_CHAIN:
        raise CLIError(
            f"--k={args.k!r} is not allowed for the chain; give 1 < k <= {MAX_K_CHAIN:g} "
            "(beyond it the contact is a near-hard-sphere collision the time step does not "
            "resolve)"
        )
    for opt in ("max_bead_steps", "max_memory"):
        limits.finite_option(
            getattr(args, opt),
            "--" + opt.replace("_", "-"),
            "give a finite number > 0",
            minimum=0,
            strict=True,
        )
    if args.damping is not None:
        return _run_damped(args, omegas, k, velocities)
    limits.check_output_dir(args.output, "-o")
    _estimate(args, omegas, k, velocities)
    t0 = time.perf_counter()
    kwargs = dict(
        models=models,
        cell=args.cell,
        velocities=velocities,
        beads=args.beads,
        event_refinement=args.event_refinement,
        progress=False if args.no_progress else None,
    )
    if not args.no_figures:  # matplotlib and the theory curves while the workers run
        from ..plots.compare import prepare

        kwargs["while_running"] = prepare
    if args.scheduler is None:
        sw = compare.sweep(omegas, k, workers=args.workers, **kwargs)
    else:  # a dask cluster (imports lwa.distributed only here)
        from ..distributed import executor

        try:
            ex = executor(
                args.scheduler,
                n_workers=args.workers,
                **({} if args.scheduler_timeout is None else {"timeout": args.scheduler_timeout}),
            )
        except (ValueError, ImportError, OSError) as exc:
            msg = str(exc).replace("scheduler=", "--scheduler=", 1)
            raise CLIError(msg.replace("n_workers", "--workers", 1)) from None
        with ex:
            sw = compare.sweep(omegas, k, executor=ex, **kwargs)
    paths = compare.write_outputs(sw, args.output, figures=not args.no_figures)
    elapsed = time.perf_counter() - t0
    if args.format == "json":
        d = sw.to_dict(profiles=False)
        d["outputs"] = paths
        d["elapsed_s"] = elapsed
        d["units"] = UNITS
        print(json.dumps(finite_json(d), indent=1, allow_nan=False))
    else:
        print(compare.markdown_table(sw))
        print(_summary(sw))
        print(f"wrote {', '.join(sorted(paths.values()))} in {elapsed:.1f} s")
    return 0
