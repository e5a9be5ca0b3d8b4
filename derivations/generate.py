"""Regenerate the checked-in files in lwa/symbolic/generated/ and lwa/generated/ (and derivations).

Usage::

    python derivations/generate.py              # JSON, LaTeX and numpy module
    python derivations/generate.py --check      # exit 1 if a checked-in copy is stale
    python derivations/generate.py --derivation --k 3/2 -o derivations/k3_2.md
    python derivations/generate.py --tables --k 7/4 --order 6 -o tables/   # any k

The module is a thin user of :mod:`lwa.symbolic`; nothing here derives anything itself.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from lwa.symbolic import CLOSURES, codegen
from lwa.symbolic.document import derivation_markdown

ROOT = Path(__file__).resolve().parents[1] / "lwa"
GENERATED = ROOT / "symbolic" / "generated"
#: every generated file, by path relative to lwa/ (the numpy module lives outside
#: lwa/symbolic so that the numeric layer never imports SymPy)
FILES = {
    "symbolic/generated/coefficients.json": codegen.render_json,
    "symbolic/generated/coefficients.tex": codegen.render_tex,
    "generated/closed_forms.py": codegen.render_module,
}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    ap.add_argument(
        "--derivation",
        action="store_true",
        help="write the readable derivation for --k instead of the tables",
    )
    ap.add_argument(
        "--tables",
        action="store_true",
        help="write JSON and LaTeX tables for --k (any exponent) into -o DIR",
    )
    ap.add_argument("--k", default="k", help="contact exponent for --derivation / --tables")
    ap.add_argument("--order", type=int, default=4)
    ap.add_argument("--closure", default="m1", choices=list(CLOSURES))
    ap.add_argument("-o", "--output", help="output file for --derivation (default stdout)")
    args = ap.parse_args(argv)
    if args.derivation:
        text = derivation_markdown(args.k, args.order, args.closure)
        if args.output:
            Path(args.output).write_text(text)
        else:
            sys.stdout.write(text)
        return 0
    if args.tables:
        out = Path(args.output or ".")
        out.mkdir(parents=True, exist_ok=True)
        tag = str(args.k).replace("/", "_").replace(".", "p")
        for suffix, render in (("json", codegen.render_json), ("tex", codegen.render_tex)):
            path = out / f"coefficients_k{tag}.{suffix}"
            path.write_text(render(ks=(args.k,), order=args.order))
            print(f"wrote {path}")
        return 0
    stale = []
    for name, render in FILES.items():
        text = render()
        path = ROOT / name
        if args.check:
            if not path.exists() or path.read_text() != text:
                stale.append(name)
        else:
            path.write_text(text)
            print(f"wrote {path}")
    if stale:
        print("stale: " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
