"""Command line: ``lwa coeffs | beta | plot-beta | simulate | compare | check | ...``.

See :mod:`lwa.cli.main` for how sub-commands are registered and the error convention.
"""

from .main import build_parser, main
from .parsers import CLIError, parse_omega

__all__ = ["CLIError", "build_parser", "main", "parse_omega"]
