"""Command line: ``lwa coeffs | beta | plot-beta | simulate | compare | check | ...``.

See :mod:`lwa.cli.command` for how sub-commands are registered and the error convention.
"""

from .command import build_parser, main
from .parsers import CLIError, parse_omega

__all__ = ["CLIError", "build_parser", "main", "parse_omega"]
