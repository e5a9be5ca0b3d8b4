"""The ``lwa exact`` sub-command: numerically exact travelling waves (:mod:`lwa.exact`)."""

from __future__ import annotations

__all__ = ["add_parsers"]

_DESCRIPTION = """The travelling wave of the discrete chain, computed to round-off: the
monomer's solitary wave for any k, the 1:1 dimer's localized wave where it exists (the
anti-resonant mass ratios) and otherwise how far it is from existing; --antiresonances N
locates the first N anti-resonances. Lengths in units of D (bead spacing)."""


def add_parsers(subparsers) -> None:
    """Register ``exact`` on the ``lwa`` sub-parsers (sets ``func``)."""
    from ..exact.cli import add_arguments, run

    p = subparsers.add_parser(
        "exact", help="exact travelling waves of the discrete chain", description=_DESCRIPTION
    )
    add_arguments(p)
    p.set_defaults(func=run)
