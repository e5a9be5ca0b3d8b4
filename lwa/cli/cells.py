"""Periodic cells on the command line: ``--masses/--stiffness`` or ``--materials/--cell``.

``lwa beta`` and ``lwa coeffs`` take a cell of any number of beads through these options
(:class:`lwa.cell.Cell`); the numbers come from the registered models (``lwa beta``) or
the N-bead engine :func:`lwa.symbolic.derive_cell` (``lwa coeffs``). Lengths are in units
of the mean bead spacing D (the bead diameter for ``--materials``).
"""

from __future__ import annotations

import json
import math

from .parsers import CLIError, finite_json, parse_k, parse_numbers

__all__ = ["add_cell_arguments", "cell_from_args", "beta_cell", "coeffs_cell"]

_UNITS = (
    "beta in 1/D, width = pi/beta and FWHMs in units of D, the mean bead spacing (cell length "
    "N D); amplitude_constant = B/V_s^(2/(k-1)), B the peak strain (overlap/D), V_s in the "
    "rescaled time tau = t sqrt(N k K D^(k+1)/M) (M the cell's mass, K the effective "
    "stiffness (N/sum_j A_j^(-1/k))^k)"
)


def add_cell_arguments(p) -> None:
    """``--masses``, ``--stiffness``, ``--materials``, ``--cell`` (a cell instead of omega)."""
    g = p.add_argument_group("periodic cell (instead of --omega / --m1 --m2)")
    g.add_argument("--masses", default=None, help="masses of the beads of one cell, e.g. 1,1,0.27")
    g.add_argument(
        "--stiffness",
        default=None,
        help="contact stiffness after each bead of the cell (default all 1), e.g. 1,0.6,0.6",
    )
    g.add_argument(
        "--materials", default=None, help="the paper's materials, e.g. steel:ptfe (SI, Hertz)"
    )
    g.add_argument("--cell", default=None, help="beads of each material per cell, e.g. 2:1")


#: Largest ratio of the masses (or stiffnesses) of a cell (as --omega <= 1e12).
MAX_RATIO = 1e12


def cell_from_args(args, k_text: str | None = None):
    """The :class:`~lwa.cell.Cell` of the options, or None when no cell option is given."""
    from ..cell import Cell

    if args.materials is None and args.masses is None:
        if args.stiffness is not None or args.cell is not None:
            raise CLIError("--stiffness/--cell need --masses or --materials")
        return None
    if args.materials is not None:
        if args.masses is not None or args.stiffness is not None:
            raise CLIError("--materials cannot be combined with --masses/--stiffness")
        if k_text is not None and parse_k(k_text) != 1.5:
            raise CLIError(f"--k={k_text!r}: --materials means Hertz contacts, k = 3/2")
        try:
            return Cell.from_materials(args.materials, args.cell)
        except ValueError as exc:
            raise CLIError(str(exc).replace("cell=", "--cell=", 1)) from None
    if args.cell is not None:
        raise CLIError("--cell goes with --materials; with --masses list every bead of the cell")
    masses = parse_numbers(args.masses, "--masses")
    stiff = None if args.stiffness is None else parse_numbers(args.stiffness, "--stiffness")
    k = 1.5 if k_text is None else parse_k(k_text)
    for opt, vals in (("--masses", masses), ("--stiffness", stiff or [1.0])):
        pos = [v for v in vals if v > 0 and math.isfinite(v)]
        if len(pos) == len(vals) and max(pos) / min(pos) > MAX_RATIO:
            raise CLIError(
                f"{opt}={','.join(f'{v:g}' for v in vals)} is not allowed; the largest over "
                f"the smallest must be <= {MAX_RATIO:g} (beyond it the closed forms overflow "
                "and the curves have reached their limit)"
            )
    try:
        return Cell(tuple(masses), k, stiff)
    except ValueError as exc:
        raise CLIError(
            str(exc).replace("masses=", "--masses=").replace("stiffness=", "--stiffness=")
        ) from None


def beta_cell(args, cell, model_name: str) -> int:
    """``lwa beta`` for a cell: the model's prediction (JSON keys as for omega)."""
    from ..models import get_model

    if args.D != 1.0:
        raise CLIError(
            f"--D={args.D!r} cannot be combined with --masses/--materials: a cell's lengths are "
            "in units of its mean bead spacing D (the bead diameter with --materials)"
        )
    p = get_model(model_name).predict(cell)
    if not p.exists:  # as for --omega: no result, one line, exit 2
        raise CLIError(
            f"model {model_name!r} has no pulse for k={cell.k:.15g}, cell masses "
            f"{', '.join(f'{m:g}' for m in cell.masses)}: {p.reason}"
        )
    row = p.to_dict()
    row.pop("model")
    out = {
        "masses": list(cell.masses),
        "stiffness": list(cell.stiffness),
        "k": cell.k,
        "D": cell.spacing,
        "model": model_name,
        **row,
        "units": _UNITS
        + ("; D in m, masses in kg, stiffness in N/m^(3/2)" if args.materials else ""),
    }
    if args.format == "json":
        print(json.dumps(finite_json(out), indent=2, allow_nan=False))
        return 0
    head = f"cell masses = {', '.join(f'{m:g}' for m in cell.masses)}"
    head += f"; stiffness = {', '.join(f'{a:g}' for a in cell.stiffness)}; k = {cell.k:.15g}"
    print(head + f"; model = {model_name}  (lengths in units of D = {cell.spacing:g})")
    for q in ("beta", "width", "fwhm_strain", "fwhm_force", "amplitude_constant"):
        v = row[q]
        print(f"{q:>20} = {'--' if v is None else format(v, '.6g')}")
    return 0


def coeffs_cell(args, cell) -> int:
    """``lwa coeffs`` for a cell: the N-bead derivation (exact in the given numbers)."""
    from ..symbolic import derive_cell

    closure = args.closure
    k = args.k if args.k != "k" else "k"
    d = derive_cell(list(cell.masses), list(cell.stiffness), k=k, order=args.order, closure=closure)
    rec = d.to_dict()
    verdict = None
    if k != "k":  # the models' existence verdict, the one lwa beta uses
        from ..models import get_model, model_names

        if args.closure in model_names():
            verdict = get_model(args.closure).existence(cell)
    if verdict is not None:
        rec["exists"], rec["why"] = verdict[0], verdict[1] or None
        if not verdict[0]:  # no arch: no travelling-wave numbers (beta would not be real)
            rec["beta"] = rec["B_over_Vs"] = None
    if args.format == "json":
        print(json.dumps(finite_json(rec), indent=2, allow_nan=False))
        return 0
    print(
        f"cell masses = {rec['masses']}, stiffness = {rec['stiffness']}, k = {rec['k']}, "
        f"order = {rec['order']}, closure = {rec['closure']}"
    )
    for key in ("tau", "G", "H", "I", "beta", "B_over_Vs"):
        if rec.get(key) is not None:
            print(f"{key:>10} = {rec[key]}")
    if verdict is not None and not verdict[0]:
        print(f"no arch (beta and B_over_Vs do not exist): {verdict[1]}")
    print(f"{'odd terms':>10} = {rec['odd_terms']}")
    return 0
