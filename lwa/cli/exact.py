"""The ``lwa exact`` sub-command: numerically exact travelling waves (:mod:`lwa.exact`)."""

from __future__ import annotations

from .parsers import number_arg

__all__ = ["add_parsers"]

_DESCRIPTION = """The travelling wave of the discrete chain, computed to round-off: the
monomer's solitary wave for any k, the 1:1 dimer's localized wave where it exists (the
anti-resonant mass ratios) and otherwise how far it is from existing and the radiating pulse
(the exact wave of a bracketing anti-resonance as its core: core FWHM and amplitude
constant, the tail left behind over the peak strain, and the predicted decay per 100
beads; see lwa.exact.radiation); --antiresonances N locates the first N anti-resonances.
Lengths in units of D (bead spacing)."""


#: Default time budget of ``lwa exact``, s (--antiresonances 6 took 54 s on a loaded
#: 2-core machine).
TIME_BUDGET_S = 300.0
#: Mass ratios of ``lwa exact`` (as ``lwa beta``; 1e100 overflows).
OMEGA_RANGE = (1e-12, 1e12)


def run(args) -> int:
    """Check the inputs and the outputs before any work, then run :func:`lwa.exact.cli.run`."""
    from ..exact.cli import run as run_exact
    from ..models.exact import K_RANGE  # the exact solver's range (one home)
    from . import limits
    from .parsers import CLIError, parse_k

    k = parse_k(args.k)
    if not K_RANGE[0] <= k <= K_RANGE[1]:
        raise CLIError(
            f"--k={args.k!r} is not allowed for lwa exact; give {K_RANGE[0]:g} <= k <= "
            f"{K_RANGE[1]:g} (closer to 1 the profile overflows, beyond {K_RANGE[1]:g} it "
            "needs more than a minute and then more memory)"
        )
    from ..validate import check_positive

    om = check_positive(args.omega, "--omega", "a finite mass ratio > 0")
    if not OMEGA_RANGE[0] <= om <= OMEGA_RANGE[1]:
        raise CLIError(
            f"--omega={om!r} is not allowed for lwa exact; give {OMEGA_RANGE[0]:g} <= omega <= "
            f"{OMEGA_RANGE[1]:g}"
        )
    limits.check_output_file(args.output, "-o", (".csv", ".txt"))
    limits.check_output_file(args.plot, "--plot", (".png", ".pdf", ".svg"))
    limits.finite_option(
        args.time_budget,
        "--time-budget",
        "give seconds, a finite number > 0",
        minimum=0,
        strict=True,
    )
    with limits.time_budget(
        args.time_budget,
        "lwa exact",
        "give fewer --antiresonances or a k nearer 3/2, or raise --time-budget (seconds, now "
        f"{args.time_budget:g})",
    ):
        return run_exact(args)


def add_parsers(subparsers) -> None:
    """Register ``exact`` on the ``lwa`` sub-parsers (sets ``func``)."""
    from ..exact.cli import add_arguments

    p = subparsers.add_parser(
        "exact", help="exact travelling waves of the discrete chain", description=_DESCRIPTION
    )
    add_arguments(p)
    _help_limits(p)
    p.add_argument(
        "--time-budget",
        type=number_arg,
        default=TIME_BUDGET_S,
        metavar="S",
        help=f"stop after this many seconds (default {TIME_BUDGET_S:g})",
    )
    p.set_defaults(func=run)


def _k_range() -> str:
    from ..models.exact import K_RANGE  # loaded only when the help is printed

    return f"{K_RANGE[0]:g} <= k <= {K_RANGE[1]:g}"


#: The limits checked by :func:`run` (and by :func:`lwa.exact.cli.run` for N), shown in help.
_LIMITS = {
    "--k": _k_range,
    "--omega": lambda: f"{OMEGA_RANGE[0]:g} <= omega <= {OMEGA_RANGE[1]:g}",
    "--antiresonances": lambda: "1 <= N <= 6",
}


def _help_limits(p) -> None:
    """Append the allowed range to the help of the options of :data:`_LIMITS`."""
    from .parsers import LazyHelp

    for action in p._actions:  # argparse keeps the options' actions there
        for opt in action.option_strings:
            if opt in _LIMITS and action.help:
                text, limit = action.help, _LIMITS[opt]
                action.help = LazyHelp(lambda text=text, limit=limit: f"{text}; {limit()}")
