"""The ``lwa attenuation`` sub-command: the adiabatic attenuation law of a weakly damped
pulse (:mod:`lwa.exact.attenuation`). No chain is simulated."""

from __future__ import annotations

import argparse
import json

from .parsers import CLIError, finite_json, number_arg, parse_k, parse_numbers

__all__ = ["add_parsers"]

_DESCRIPTION = """Peak sensor force and speed of a weakly damped solitary pulse, bead by
bead, from the energy balance of the elastic travelling wave (by default the exact wave of
lwa exact where it exists, else the branch model's extended-zone wave near the monomer,
else the long-wave arch; --wave chooses one), with the elastic pulse's radiation (the
fraction of its amplitude lost per 100 beads: by default the tangent chain's prediction
where it has one, else 0; --radiation R gives it) added to the dissipation. SI mode
(--materials): Hertzian beads of the paper's equal diameter, --force in N, speeds in m/s,
--damping parameters in SI units.
Non-dimensional mode (--k, --omega): unit stiffness and spacing, masses (1, omega),
--force and --speed in the chain's units (lattice speed in contacts per time unit)."""


def _damping(args, k, chain=None):
    from ..exact.attenuation import Damping

    try:
        return Damping.from_contact_law(
            args.damping or "elastic", args.drag, k=k, velocity=args.velocity, chain=chain
        )
    except ValueError as exc:
        raise CLIError(f"--damping={args.damping!r}: {exc}") from None


def _beads(text):
    b = parse_numbers(text, "--beads", kind=int, what="increasing bead indices >= 1")
    if any(x < 1 for x in b) or any(y <= x for x, y in zip(b, b[1:])):
        raise CLIError(f"--beads={text!r} is not allowed; give increasing bead indices >= 1")
    return b


def _radiation_arg(text: str):
    """``--radiation``: ``theory`` or a fraction of the amplitude per 100 beads in [0, 1)."""
    if text.strip().lower() == "theory":
        return "theory"
    try:
        r = number_arg(text)
    except argparse.ArgumentTypeError:
        r = None
    if r is None or not 0.0 <= r < 1.0:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not allowed; give theory or a fraction per 100 beads in [0, 1)"
        )
    return r


def _wave_and_radiation(args, omega: float, k: float):
    """The wave and the radiation of the law (``auto`` and ``theory`` resolved) and the
    radiation's source."""
    from ..compare.damped import default_wave, theory_radiation

    wave = default_wave(omega, k) if args.wave == "auto" else args.wave
    if args.radiation == "theory":
        radiation, source = theory_radiation(omega, k)
    else:
        radiation, source = float(args.radiation), "given"
    return wave, radiation, source


def run(args) -> int:
    """Check the inputs, evaluate the law, print text or JSON."""
    from ..exact.attenuation import attenuation, attenuation_si

    beads = _beads(args.beads)
    if args.drag < 0:
        raise CLIError(f"--drag={args.drag!r} is not allowed; give C >= 0")
    if args.materials is not None:
        for opt in ("k", "omega", "speed"):
            if getattr(args, opt) is not None:
                raise CLIError(f"--{opt} is not allowed with --materials (SI mode)")
        if args.force is None:
            raise CLIError("--force (N, the peak sensor force at the first listed bead) is needed")
        from ..chain import hertz_chain

        mats = [m.strip() for m in args.materials.split(":") if m.strip()]
        if not mats or len(mats) > 2:
            raise CLIError(
                f"--materials={args.materials!r} is not allowed; give one material (a "
                "monomer) or two (a 1:1 dimer), e.g. steel or steel:ptfe"
            )
        if args.cell not in (None, "1", "1:1"):
            raise CLIError(f"--cell={args.cell!r} is not allowed; give 1 or 1:1 (monomer, 1:1)")
        try:
            chain = hertz_chain(":".join(mats), None, 4, striker=None, wall=False, gravity=False)
        except ValueError as exc:
            raise CLIError(f"--materials={args.materials!r}: {exc}") from None
        from ..exact.attenuation import _si_scales

        omega = _si_scales(mats, 1.5)[4]  # the mass ratio attenuation_si uses
        wave, radiation, source = _wave_and_radiation(args, omega, 1.5)
        res = attenuation_si(
            mats,
            damping=_damping(args, 1.5, chain),
            beads=beads,
            force=args.force,
            wave=wave,
            radiation=radiation,
        )
    else:
        if args.cell is not None:
            raise CLIError("--cell is not allowed without --materials")
        k = parse_k(args.k or "1.5")
        omega = 1.0 if args.omega is None else args.omega
        if not omega > 0:
            raise CLIError(f"--omega={omega!r} is not allowed; give a mass ratio > 0")
        wave, radiation, source = _wave_and_radiation(args, omega, k)
        res = attenuation(
            omega,
            k,
            damping=_damping(args, k),
            beads=beads,
            force=args.force,
            speed=args.speed,
            wave=wave,
            radiation=radiation,
        )
    d = res.to_dict()
    d["radiation_per_100"] = radiation
    d["radiation_source"] = source
    if args.format == "json":
        print(json.dumps(finite_json(d), indent=2))
    else:
        f, v = ("peak_force_N", "speed_m_per_s") if res.units == "SI" else ("peak_force", "speed")
        print(f"wave: {res.wave}; units: {res.units}")
        print(f"radiation: {radiation:.4g} of the amplitude per 100 beads ({source})")
        print(f"{'bead':>6} {f:>16} {v:>16}")
        for b, x, y in zip(d["beads"], d[f], d[v]):
            print(f"{b:>6} {x:>16.6g} {y:>16.6g}")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        ax = res.plot()
        ax.figure.savefig(args.plot, dpi=120)
    return 0


def add_parsers(subparsers) -> None:
    """Register ``attenuation`` on the ``lwa`` sub-parsers (sets ``func``)."""
    p = subparsers.add_parser(
        "attenuation",
        help="peak force and speed of a weakly damped pulse, bead by bead",
        description=_DESCRIPTION,
    )
    p.add_argument("--materials", help="SI mode: one material or two (1:1), e.g. steel:ptfe")
    p.add_argument("--cell", help="1 (monomer) or 1:1 (SI mode)")
    p.add_argument("--k", help="contact exponent (non-dimensional mode; default 3/2)")
    p.add_argument(
        "--omega", type=number_arg, help="mass ratio m2/m1 (non-dimensional; 1 = monomer)"
    )
    p.add_argument(
        "--damping",
        help="LAW:PARAM=VALUE[,...]: viscoelastic:tau=, dashpot:gamma=, hunt-crossley:alpha=, "
        "power:gamma=,alpha=, restitution:e= (needs --velocity); see docs/dissipation.md",
    )
    p.add_argument("--drag", type=number_arg, default=0.0, help="on-site drag C (kg/s in SI)")
    p.add_argument("--velocity", type=number_arg, help="impact velocity (restitution only)")
    p.add_argument(
        "--force",
        type=number_arg,
        help="peak sensor force at the first listed bead (N in SI mode)",
    )
    p.add_argument(
        "--speed", type=number_arg, help="lattice speed at the first bead (non-dimensional)"
    )
    p.add_argument("--beads", required=True, help="increasing bead indices, e.g. 10,50,100")
    p.add_argument(
        "--wave",
        choices=["auto", "exact", "branch", "longwave"],
        default="auto",
        help="the exact travelling wave (monomer; 1:1 dimer at an anti-resonance), the "
        "branch model's extended-zone wave (1:1 dimers near the monomer) or the long-wave "
        "arch of eq6; auto (default): exact where it exists, else branch where the light "
        "bead is not slaved, else longwave",
    )
    p.add_argument(
        "--radiation",
        type=_radiation_arg,
        default="theory",
        help="the elastic pulse's radiation: fraction of its amplitude (peak strain) lost "
        "per 100 beads, in [0, 1), or theory (default: the tangent chain's prediction "
        "where the light bead is slaved, 0 at exact waves and where there is none)",
    )
    p.add_argument("--format", choices=["text", "json"], default="text", help="output format")
    p.add_argument("--plot", help="write the figure of peak force against bead (.png, .pdf)")
    p.set_defaults(func=run)
