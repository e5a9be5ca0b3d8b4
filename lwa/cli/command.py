"""The ``lwa`` command: one parser, sub-commands registered by modules and plug-ins.

Built-in sub-commands live in the modules of :data:`COMMAND_MODULES` (each has
``add_parsers(subparsers)``); other packages register theirs through the entry-point group
``lwa.commands`` (a function ``add_parser(subparsers)``), as ``paper_checks`` does for
``lwa check``. Every sub-command sets ``func(args) -> int``. Bad input ends with one line
``lwa COMMAND: error: MESSAGE`` on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from .parsers import CLIError

__all__ = ["COMMAND_MODULES", "build_parser", "main"]

#: Modules whose ``add_parsers(subparsers)`` registers the built-in sub-commands.
COMMAND_MODULES = (
    "lwa.cli.theory",
    "lwa.cli.simulate",
    "lwa.cli.compare",
    "lwa.cli.exact",
    "lwa.cli.attenuation",
)


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line too (``lwa CMD: error: ...``)."""

    def error(self, message):
        words = self.prog.split()
        cmd = " ".join(["lwa"] + words[1:]) if words else "lwa"
        self.exit(2, f"{cmd}: error: {message} (see {cmd} --help)\n")


class _Version(argparse.Action):
    """``lwa --version``: the version of ``lwa.__version__`` (read only when asked)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, **kw):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, **kw)

    def __call__(self, parser, namespace, values, option_string=None):
        import lwa

        print(f"lwa {lwa.__version__}")
        parser.exit(0)


def _builtin_parser():
    """The parser with the built-in sub-commands only, and its sub-parsers action."""
    ap = _Parser(
        prog="lwa",
        description="Long-wavelength theory of solitary waves in granular chains, "
        "and the discrete chain it is checked against.",
        epilog="-o/--output is a file for simulate (.npz), exact (.csv) and plot-beta (.png, "
        ".pdf, .svg), and a folder for compare and check. Bad input: one line on stderr, "
        "exit status 2.",
    )
    ap.add_argument("--version", action=_Version, help="print the version of lwa and exit")
    sub = ap.add_subparsers(dest="command", required=True)
    for name in COMMAND_MODULES:
        try:
            mod = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name != name:
                raise
            continue
        mod.add_parsers(sub)
    return ap, sub


def _add_plugins(sub) -> None:
    """Add the sub-commands of the ``lwa.commands`` entry points (not shadowing built-ins)."""
    from importlib.metadata import entry_points  # about 50 ms: only when a plug-in may run

    for ep in entry_points(group="lwa.commands"):
        if ep.name not in sub.choices:
            ep.load()(sub)


def build_parser() -> argparse.ArgumentParser:
    """The full ``lwa`` parser (built-in sub-commands, then the ``lwa.commands`` plug-ins)."""
    ap, sub = _builtin_parser()
    _add_plugins(sub)
    return ap


def main(argv=None) -> int:
    """Entry point of the ``lwa`` console script."""
    argv = sys.argv[1:] if argv is None else list(argv)
    ap, sub = _builtin_parser()
    if not argv or argv[0] not in sub.choices and argv[0] != "--version":  # help, plug-in, typo
        _add_plugins(sub)
    args, extra = ap.parse_known_args(argv)
    if extra:  # named by the sub-command they were given to
        sub.choices[args.command].error(f"unrecognized arguments: {' '.join(extra)}")
    try:
        return int(args.func(args) or 0)
    except (CLIError, ValueError) as exc:  # bad input, detected by the CLI or the library
        print(f"lwa {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader closed the pipe (lwa ... | head): not an error
        return 0
    except OSError as exc:  # an output path that cannot be written
        where = f" {exc.filename!r}" if getattr(exc, "filename", None) else ""
        print(f"lwa {args.command}: error: cannot write{where}: {exc.strerror}", file=sys.stderr)
        return 2
