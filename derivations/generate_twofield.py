"""Regenerate lwa/generated/twofield.py from lwa.symbolic.twofield (or check it is fresh).

Usage::

    python derivations/generate_twofield.py            # write
    python derivations/generate_twofield.py --check    # exit 1 if the checked-in copy is stale

A thin user of :mod:`lwa.symbolic.twofield`; nothing here derives anything itself.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from lwa.symbolic.twofield import render_module

PATH = Path(__file__).resolve().parents[1] / "lwa" / "generated" / "twofield.py"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    args = ap.parse_args(argv)
    text = render_module()
    if args.check:
        if not PATH.exists() or PATH.read_text() != text:
            print(f"stale: {PATH}", file=sys.stderr)
            return 1
        return 0
    PATH.write_text(text)
    print(f"wrote {PATH}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
