"""``lwa exact``: the numerically exact travelling wave of the discrete chain.

``add_arguments(parser)`` adds the options to an argparse parser, ``run(args)`` executes
them and returns the exit status. Bad input raises ValueError with a one-line message
naming the parameter (the CLI layer turns it into one line on stderr and exit 2).

Examples
--------
>>> import argparse
>>> p = argparse.ArgumentParser()
>>> add_arguments(p)
>>> run(p.parse_args(["--k", "2", "--format", "json"]))  # doctest: +ELLIPSIS
{...
0
"""

from __future__ import annotations

import argparse
import json
import math

__all__ = ["add_arguments", "run", "CONVENTIONS"]

#: Units and conventions of every number ``lwa exact`` prints.
CONVENTIONS = {
    "xi": "co-moving coordinate in D (bead-centre spacing), peak at 0",
    "strain": "contact overlap / D",
    "fwhm_strain": "FWHM of the strain profile, in D",
    "fwhm_force": "FWHM of the contact-force profile strain**k, in D",
    "amplitude_constant": (
        "B / V_s^(2/(k-1)): B the peak strain, V_s the speed in the rescaled time "
        "tau = t sqrt(2k D^(k+1)/(m1+m2)) of eq4 (the convention of lwa compare)"
    ),
    "residual": (
        "max norm of the residual of the advance-delay equation over the max of its terms"
    ),
    "tail_amplitude": (
        "0 for the exact monomer wave; dimer: max |strain| over |xi| >= L/4 of the best "
        "localized profile over its peak"
    ),
    "energy": "energy of the wave of lattice speed 1 (unit masses and stiffness, D = 1)",
    "radiating": (
        "where no localized wave exists (1:1 dimer): the radiating pulse by the tangent-chain "
        "theory of lwa.exact.radiation, the exact wave of the bracketing anti-resonance "
        "(anchor, light/heavy) whose expansion radiates least, perturbed by the light "
        "bead's change of mass; null with a reason where the light bead is not slaved "
        "(lwa.models.branch.slaving_ratio >= 1) or below the smallest located "
        "anti-resonance"
    ),
    "first_order": (
        "where no localized wave exists (1:1 dimer): the model 'core' (lwa.models.core), the "
        "exact wave nearest in light/heavy ratio (anchor: a located anti-resonance or the "
        "monomer) corrected to first order in d = light/heavy - anchor: fwhm_strain (D) "
        "and amplitude_constant (as amplitude_constant); decay_per_100 from the tail it "
        "leaves, the energy of its velocities (the anchor's tangent chain, about the "
        "monomer lwa.exact.radiation_monomer: decay_first_order alone) and of the overlap "
        "its contacts keep at the pulse's rear edge (decay_overlap alone; "
        "lwa.exact.pulse_core.core_decay)"
    ),
    "core_fwhm_strain": "FWHM of the core's strain profile (the anchor's exact wave), in D",
    "core_fwhm_force": "FWHM of the core's contact-force profile, in D",
    "core_amplitude_constant": "B / V_s^(2/(k-1)) of the core (as amplitude_constant)",
    "tail_amplitude_radiated": (
        "the tail left behind the radiating pulse: the overlap ((k+1) e)^(1/(k+1)) that "
        "holds its energy per cell e in one contact, over the core's peak strain B "
        "(both at the same speed; scale free)"
    ),
    "decay_per_100": (
        "predicted fraction of the peak strain lost per 100 beads (as lwa compare "
        "measures it): in radiating 1 - exp(-C_n (eps - eps_n)^2), the tangent "
        "chain's tail velocities about an anti-resonance; in first_order (model core) "
        "1 - exp(-C_n d^2 - 50 P |d|^(k+1) / ((k+1) E)), velocities and overlap"
    ),
    "decay_first_order": (
        "first_order's decay_per_100 from the tail's velocities alone, 1 - exp(-C_n d^2)"
    ),
    "decay_overlap": (
        "first_order's decay_per_100 from the overlap alone, "
        "1 - exp(-50 P |d|^(k+1) / ((k+1) E)) (lwa.exact.pulse_core.overlap_exponent)"
    ),
    "omega": "mass ratio m2/m1 of the 1:1 dimer (1: monomer); light/heavy = min(omega, 1/omega)",
    "antiresonances": (
        "light/heavy mass ratios < 1 of exact dimer solitary waves, largest first; "
        "epsilon minimizes the residual of the best localized Fourier profile (measure "
        "'residual', unsigned: bounded Brent), bracketed by the minima of decay_per_100 "
        "of the simulated pulse (lwa.measure.measure_pulse; epsilon_simulation)"
    ),
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``lwa exact`` to ``parser``."""
    parser.add_argument("--k", default="3/2", help="contact exponent > 1 (default 3/2)")
    parser.add_argument(
        "--omega", default="1", help="mass ratio m2/m1 of a 1:1 dimer (default 1: monomer)"
    )
    parser.add_argument("--format", choices=("text", "json"), default="text")
    parser.add_argument("-o", "--output", help="write the profile (xi, strain) as CSV")
    parser.add_argument("--plot", help="write a figure of the profile (PNG)")
    parser.add_argument(
        "--antiresonances",
        type=int,
        metavar="N",
        help="locate the N largest anti-resonant mass ratios of the 1:1 dimer",
    )


def _json(obj):
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json(v) for v in obj]
    return obj


def _result(k, omega):
    from ..cell import Cell
    from ..models import get_model

    cell = Cell.monomer(k) if omega == 1.0 else Cell.dimer(omega, k)
    p = get_model("exact").predict(cell)
    out = {
        "k": k,
        "omega": omega,
        "exists": p.exists,
        "reason": p.reason,
        "fwhm_strain": p.fwhm_strain,
        "fwhm_force": p.fwhm_force,
        "amplitude_constant": p.amplitude_constant,
        "residual": p.extra.get("residual", math.nan),
        "tail_amplitude": p.extra.get("tail_amplitude", math.nan),
    }
    for key in ("energy", "length", "n"):
        if key in p.extra:
            out[key] = p.extra[key]
    if omega != 1.0 and not p.exists and p.extra:
        out["first_order"] = _first_order(cell)
        out["radiating"] = _radiating(k, omega)
    wave = None
    if omega == 1.0:
        from .monomer import monomer_wave

        wave = monomer_wave(k)
        out["convergence"] = wave.convergence
    elif p.exists:
        from .dimer import dimer_wave

        wave = dimer_wave(k, omega)
    return out, wave


def _first_order(cell) -> dict:
    """The model ``core`` at a non-anti-resonant dimer ratio (see CONVENTIONS)."""
    from ..models import get_model

    p = get_model("core").predict(cell)
    if not p.exists:
        return {"anchor": None, "reason": p.reason}
    e = p.extra
    return {
        "anchor": e["anchor"],
        "d": e["d"],
        "fwhm_strain": p.fwhm_strain,
        "amplitude_constant": p.amplitude_constant,
        "decay_per_100": e["decay_per_100"],
        "decay_first_order": e["decay_first_order"],
        "decay_overlap": e["decay_overlap"],
        "below_located": e["below_located"],
    }


def _print_first_order(fo) -> None:
    print("  first order about the nearest exact wave (model core):")
    if fo["anchor"] is None:
        print(f"    no prediction: {fo['reason']}")
        return
    a = "the monomer" if fo["anchor"] == 1.0 else f"light/heavy {fo['anchor']:.7g}"
    print(
        f"    anchor {a}, d = {fo['d']:+.6g}"
        + (" (below the located)" if fo["below_located"] else "")
    )
    print(f"    {'fwhm_strain':24s} {fo['fwhm_strain']:.6g} D")
    print(f"    {'amplitude_constant':24s} {fo['amplitude_constant']:.6g}")
    print(
        f"    {'decay_per_100':24s} {fo['decay_per_100']:.3%} of the peak per 100 beads "
        f"(tail velocities alone {fo['decay_first_order']:.3%}, overlap alone "
        f"{fo['decay_overlap']:.3%})"
    )


def _radiating(k, omega) -> dict:
    """The radiating pulse at a non-anti-resonant dimer ratio (see CONVENTIONS)."""
    from ..models.branch import slaving_ratio
    from ..models.exact import light_over_heavy
    from .dimer import dimer_wave
    from .radiation import radiation_rate

    eps = light_over_heavy((1.0, omega))
    rho = slaving_ratio(k, eps)
    out = {"slaving_ratio": rho, "anchor": None, "n": None, "reason": ""}
    if not rho < 1.0:
        out["reason"] = (
            f"the light bead is not slaved (slaving ratio {rho:.3g} >= 1): no anti-resonance "
            "anchors the expansion"
        )
        return out
    r = radiation_rate(k, eps)
    if r.anchor is None:
        out["reason"] = r.reason
        return out
    core = dimer_wave(k, r.anchor.epsilon)
    out.update(
        anchor=r.anchor.epsilon,
        n=r.anchor.n,
        core_fwhm_strain=core.fwhm_strain,
        core_fwhm_force=core.fwhm_force,
        core_amplitude_constant=core.amplitude_constant,
        tail_amplitude_radiated=r.tail_amplitude,
        decay_per_100=r.decay_per_100,
    )
    return out


def _print_radiating(rad) -> None:
    print("  radiating pulse (tangent chain about an anti-resonance):")
    if rad["anchor"] is None:
        print(f"    no prediction: {rad['reason']}")
        return
    print(f"    anchor eps_{rad['n']} = {rad['anchor']:.7g} (light/heavy)")
    for key in ("core_fwhm_strain", "core_fwhm_force"):
        print(f"    {key:24s} {rad[key]:.6g} D")
    print(f"    {'core_amplitude_constant':24s} {rad['core_amplitude_constant']:.6g}")
    print(f"    {'tail_amplitude_radiated':24s} {rad['tail_amplitude_radiated']:.3g} of the peak")
    print(f"    {'decay_per_100':24s} {rad['decay_per_100']:.3%} of the peak per 100 beads")


def run(args) -> int:
    """Execute ``lwa exact`` for parsed ``args``; returns the exit status."""
    from ..validate import check_count, check_k, check_positive

    k = check_k(args.k)
    if args.antiresonances is not None:
        from .dimer import antiresonances

        n = check_count(args.antiresonances, "antiresonances", minimum=1, maximum=6)
        found = antiresonances(k, n)
        out = {
            "k": k,
            "antiresonances": [a.to_dict() for a in found],
            "conventions": {"antiresonances": CONVENTIONS["antiresonances"]},
        }
        if args.format == "json":
            print(json.dumps(_json(out), indent=2))
        else:
            print(f"anti-resonances of the 1:1 dimer, k = {k:g} (light/heavy):")
            for a in found:
                print(
                    f"  eps_{a.n} = {a.epsilon:.7f}   residual {a.residual:.1e}   "
                    f"(simulated decay minimum {a.epsilon_simulation:.6f}, "
                    f"decay per 100 beads {a.decay_per_100:.1e})"
                )
        return 0
    omega = check_positive(args.omega, "omega", "a finite mass ratio > 0")
    out, wave = _result(k, omega)
    out["conventions"] = CONVENTIONS
    if args.output:
        if wave is None:
            raise ValueError(f"output={args.output!r}: there is no localized wave to write")
        try:
            with open(args.output, "w") as fh:
                fh.write("xi,strain\n")
                for a, b in zip(wave.xi, wave.strain):
                    fh.write(f"{a!r},{b!r}\n")
        except OSError as exc:
            raise ValueError(f"output={args.output!r} cannot be written: {exc.strerror}") from None
    if args.plot:
        if wave is None:
            raise ValueError(f"plot={args.plot!r}: there is no localized wave to plot")
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 3.5))
        ax.plot(wave.xi, wave.strain, "k-")
        ax.set_xlabel("xi (D)")
        ax.set_ylabel("strain at lattice speed c = 1")
        ax.set_title(f"exact travelling wave, k = {k:g}, omega = {omega:g}")
        try:
            fig.savefig(args.plot, dpi=120, bbox_inches="tight")
        except OSError as exc:
            raise ValueError(f"plot={args.plot!r} cannot be written: {exc.strerror}") from None
        finally:
            plt.close(fig)
    if args.format == "json":
        print(json.dumps(_json(out), indent=2))
    else:
        print(f"exact travelling wave, k = {k:g}, omega = {omega:g}: exists = {out['exists']}")
        if not out["exists"]:  # no wave: no width or amplitude to print
            print(f"  {out['reason']}")
        else:
            for key in ("fwhm_strain", "fwhm_force"):
                print(f"  {key:20s} {out[key]:.10g} D")
            amp = out["amplitude_constant"]
            print(f"  {'amplitude_constant':20s} {amp:.10g}  (B / V_s^(2/(k-1)))")
        print(f"  {'residual':20s} {out['residual']:.3g}")
        print(f"  {'tail_amplitude':20s} {out['tail_amplitude']:.3g}")
        if "first_order" in out:
            _print_first_order(out["first_order"])
        if "radiating" in out:
            _print_radiating(out["radiating"])
        if "energy" in out:
            print(f"  {'energy':20s} {out['energy']:.10g}  (lattice speed 1)")
            print(f"  domain {out['length']:g} D, {out['n']} points")
    return 0
