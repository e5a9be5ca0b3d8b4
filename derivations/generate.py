"""Regenerate the checked-in files in lwa/symbolic/generated/ and lwa/generated/ (and derivations).

Usage::

    python derivations/generate.py              # JSON, LaTeX, numpy module
    python derivations/generate.py --check      # exit 1 if a checked-in copy is stale
    python derivations/generate.py --derivation --k 3/2 -o derivations/k3_2.md
    python derivations/generate.py --tables --k 7/4 --order 6 -o tables/   # any k
    python derivations/generate.py --cell-derivation   # derivations/cell_trimer_k3_2.md
    python derivations/generate.py --paper-cells       # derivations/paper_cells.md
    python derivations/generate.py --damping-derivation   # derivations/damping_dimer.md

The module is a thin user of :mod:`lwa.symbolic`; nothing here derives anything itself.
Every file is derived afresh (the disk cache of derivations is switched off:
``LWA_NO_CACHE=1``), so that ``--check`` tests the engine, not a cache.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from lwa.symbolic import CLOSURES, codegen, damping_document
from lwa.symbolic.document import derivation_markdown

ROOT = Path(__file__).resolve().parents[1] / "lwa"
GENERATED = ROOT / "symbolic" / "generated"
HERE = Path(__file__).resolve().parent
#: every generated file, by path relative to lwa/ (the numpy module lives outside
#: lwa/symbolic so that the numeric layer never imports SymPy)
FILES = {
    "symbolic/generated/coefficients.json": codegen.render_json,
    "symbolic/generated/coefficients.tex": codegen.render_tex,
    "generated/closed_forms.py": codegen.render_module,
    "symbolic/generated/damping.json": damping_document.render_json,
}

#: The paper's periodic chains beyond the 1:1 dimer: (materials, cell counts).
PAPER_CELLS = (
    ("steel:ptfe", "2:1"),
    ("steel:ptfe", "3:1"),
    ("steel:ptfe", "4:1"),
    ("steel:ptfe", "5:1"),
    ("steel:ptfe", "1:2"),
    ("steel:ptfe", "1:5"),
    ("steel:bronze:ptfe", "1:1:1"),
    ("steel:glass:nylon", "1:1:1"),
    ("steel:ptfe:rubber", "1:1:1"),
)


def render_cell_derivation() -> str:
    """The trimer (m1, m2, m3) at k = 3/2, closures bead1 and sum."""
    from lwa.symbolic.cell_document import cell_derivation_markdown

    return cell_derivation_markdown(k="3/2", order=4, closures=("bead1", "sum"), n=3)


def paper_cell(materials: str, cell: str):
    """Bead names, masses (kg) and Hertz stiffnesses (N/m^(3/2)) of one cell, bead 1
    first, contact i between bead i and bead i+1 (the last to the next cell), from
    :meth:`lwa.cell.Cell.from_materials` (as ``lwa simulate`` builds chains)."""
    from lwa.cell import Cell

    names = materials.split(":")
    counts = [int(c) for c in cell.split(":")]
    seq = [n for n, c in zip(names, counts, strict=True) for _ in range(c)]
    c = Cell.from_materials(materials, cell)
    return seq, list(c.masses), list(c.stiffness)


def render_paper_cells() -> str:
    """Markdown table of the theory's pulse for the paper's cells, every labelling."""
    from lwa.chain.materials import PAPER_DIAMETER
    from lwa.symbolic.cell_numeric import cell_prediction

    D = PAPER_DIAMETER
    L = [
        f"<!-- {codegen.HEADER} (python derivations/generate.py --paper-cells) -->",
        "",
        "# Long-wave theory of the paper's periodic chains (k = 3/2, order 4)",
        "",
        "Masses and Hertz stiffness of every contact from `lwa.chain.materials` (beads of "
        f"diameter {D * 1e3:g} mm, so the mean bead spacing is D = {D * 1e3:g} mm). "
        "Widths are the full arch support pi/beta and the FWHMs of the strain and of "
        "the contact force, all in units of D (beads). `labelling` lists the cell from "
        "the bead that carries u (bead 1); every cyclic relabelling describes the same "
        "chain, and the theory's answer depends on it. `odd` is the size of the D^1 term "
        "that the bead-1 closure adds to eq4 (0 when bead 1 is a mirror centre); where it "
        "is not 0 the arch of eq6 does not solve that closure's PDE, and it has no arch. "
        "`c [m/s]` is sqrt(N k K D^(k+1)/M), the physical speed per unit V_s. "
        "'-' marks no arch (the failed condition is given by `lwa.symbolic.cell_numeric`).",
        "",
        "| chain | labelling | width bead1 | width sum | FWHM strain bead1 | FWHM strain sum "
        "| FWHM force bead1 | FWHM force sum | B/V_s^4 sum | odd | c [m/s] |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]

    def f(x, nd=3):
        return "-" if x is None else f"{x:.{nd}f}"

    for materials, cell in PAPER_CELLS:
        seq, masses, stiff = paper_cell(materials, cell)
        N = len(seq)
        for r in range(N):

            def rot(x, r=r):
                return list(x[r:]) + list(x[:r])

            p1 = cell_prediction(rot(masses), rot(stiff), k="3/2", closure="m1")
            ps = cell_prediction(rot(masses), rot(stiff), k="3/2", closure="sum")
            speed = ps.speed_factor_per_D * D ** ((ps.k + 1) / 2)
            L.append(
                f"| {materials} {cell} | {':'.join(rot(seq))} | {f(p1.width)} | "
                f"{f(ps.width)} | {f(p1.fwhm_strain)} | {f(ps.fwhm_strain)} | "
                f"{f(p1.fwhm_force)} | {f(ps.fwhm_force)} | {f(ps.amplitude_constant)} | "
                f"{p1.odd_term:.3f} | {speed:.1f} |"
            )
    return "\n".join(L) + "\n"


#: Generated documents in derivations/ (checked by --check and tests).
DOCS = {
    "cell_trimer_k3_2.md": render_cell_derivation,
    "paper_cells.md": render_paper_cells,
    "damping_dimer.md": damping_document.damping_markdown,
}


def _write_or_check(renders: dict, check: bool) -> int:
    """Write each ``{path: render}`` (or, with ``check``, compare); 1 if any copy is stale."""
    stale = []
    for path, render in renders.items():
        text = render()
        if check:
            if not path.exists() or path.read_text() != text:
                stale.append(path.name)
        else:
            path.write_text(text)
            print(f"wrote {path}")
    if stale:
        print("stale: " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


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
    ap.add_argument(
        "--cell-derivation",
        action="store_true",
        help="write derivations/cell_trimer_k3_2.md (the trimer at k = 3/2)",
    )
    ap.add_argument(
        "--paper-cells",
        action="store_true",
        help="write derivations/paper_cells.md (the paper's N1:N2 dimers and trimers)",
    )
    ap.add_argument(
        "--damping-derivation",
        action="store_true",
        help="write derivations/damping_dimer.md (the dissipative terms, symbolic k)",
    )
    ap.add_argument("-o", "--output", help="output file for --derivation (default stdout)")
    args = ap.parse_args(argv)
    # derive afresh: write and check what the engine gives, not a cache
    os.environ["LWA_NO_CACHE"] = "1"
    docs = [
        n
        for n, flag in (
            ("cell_trimer_k3_2.md", args.cell_derivation),
            ("paper_cells.md", args.paper_cells),
            ("damping_dimer.md", args.damping_derivation),
        )
        if flag
    ]
    if docs:
        return _write_or_check({HERE / name: DOCS[name] for name in docs}, args.check)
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
    return _write_or_check({ROOT / name: render for name, render in FILES.items()}, args.check)


if __name__ == "__main__":
    raise SystemExit(main())
