"""Periodic cells on the command line: ``--masses/--stiffness`` or ``--materials/--cell``.

``lwa beta`` and ``lwa coeffs`` take a cell of any number of beads through these options
(:class:`lwa.cell.Cell`); the numbers come from the registered models (``lwa beta``) or
the N-bead engine :func:`lwa.symbolic.derive_cell` (``lwa coeffs``). Lengths are in units
of the mean bead spacing D (the bead diameter for ``--materials``).
"""

from __future__ import annotations

import json

from .parsers import CLIError, finite_json, parse_cell, parse_exact_list, parse_k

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
    g.add_argument(
        "--masses",
        default=None,
        help=f"masses of the beads of one cell (at most {MAX_BEADS} beads), e.g. 1,1,0.27",
    )
    g.add_argument(
        "--stiffness",
        default=None,
        help="contact stiffness after each bead of the cell (default all 1), e.g. 1,0.6,0.6",
    )
    g.add_argument(
        "--materials", default=None, help="the paper's materials, e.g. steel:ptfe (SI, Hertz)"
    )
    g.add_argument(
        "--cell", default=None, help="beads of each material per cell, each 1..20, e.g. 2:1"
    )


#: Largest ratio of the masses (or stiffnesses) of a cell (as --omega <= 1e12).
MAX_RATIO = 1e12
#: Most beads of a cell given with --masses (as the bead counts of --cell, 1..20 each).
MAX_BEADS = 40


def _check_materials(text: str, option: str = "--materials") -> str:
    """A non-empty ``a:b`` list of material names (no empty name)."""
    names = [n.strip() for n in text.split(":")]
    if not text.strip() or any(not n for n in names):
        raise CLIError(
            f"{option}={text!r} is not allowed; give material names separated by ':', like "
            "steel:ptfe"
        )
    return text


def cell_from_args(args, k_text: str | None = None):
    """The :class:`~lwa.cell.Cell` of the options, or None when no cell option is given."""
    from ..cell import Cell

    if args.materials is None and args.masses is None:
        if args.stiffness is not None or args.cell is not None:
            raise CLIError("--stiffness/--cell need --masses or --materials")
        return None
    if args.materials is not None:
        for other in ("masses", "stiffness"):
            if getattr(args, other) is not None:
                raise CLIError(
                    f"--materials cannot be combined with --{other}: the materials give the "
                    "masses and the contact stiffnesses"
                )
        _check_materials(args.materials)
        cell = parse_cell(args.cell, "--cell", n=len(args.materials.split(":")))
        if k_text is not None and parse_k(k_text) != 1.5:
            raise CLIError(f"--k={k_text!r}: --materials means Hertz contacts, k = 3/2")
        try:
            return Cell.from_materials(args.materials, cell)
        except ValueError as exc:
            raise CLIError(str(exc).replace("cell=", "--cell=", 1)) from None
    if args.cell is not None:
        raise CLIError("--cell goes with --materials; with --masses list every bead of the cell")
    masses, stiff = exact_cell(args)
    k = 1.5 if k_text is None else parse_k(k_text)
    for opt, vals in (("--masses", masses), ("--stiffness", stiff or [1])):
        if max(vals) / min(vals) > MAX_RATIO:
            raise CLIError(
                f"{opt}={','.join(f'{float(v):g}' for v in vals)} is not allowed; the largest "
                f"over the smallest must be <= {MAX_RATIO:g} (beyond it the closed forms "
                "overflow and the curves have reached their limit)"
            )
    try:
        return Cell(
            tuple(float(m) for m in masses), k, None if stiff is None else [float(a) for a in stiff]
        )
    except ValueError as exc:
        raise CLIError(
            str(exc).replace("masses=", "--masses=").replace("stiffness=", "--stiffness=")
        ) from None


def exact_cell(args):
    """The exact masses and stiffnesses of ``--masses`` / ``--stiffness`` (Fractions of
    their decimal digits; stiffness None when not given)."""
    if len(args.masses.split(",")) > MAX_BEADS:
        raise CLIError(
            f"--masses={args.masses!r} is not allowed; give at most {MAX_BEADS} beads per cell"
        )
    masses = parse_exact_list(args.masses, "--masses", "finite masses > 0")
    stiff = None
    if args.stiffness is not None:
        stiff = parse_exact_list(args.stiffness, "--stiffness", "finite stiffnesses > 0")
    return masses, stiff


def beta_cell(args, cell, model_names) -> int:
    """``lwa beta`` for a cell: each model's prediction (JSON keys as for omega).

    One model: its record (exit 2 where it has no pulse). Several (``--model all``): one
    record per model under ``models``, those without a pulse with their reason; exit 2
    only when none has a pulse.
    """
    from ..models import get_model

    if isinstance(model_names, str):
        model_names = (model_names,)
    if args.D != 1.0:
        raise CLIError(
            f"--D={args.D!r} cannot be combined with --masses/--materials: a cell's lengths are "
            "in units of its mean bead spacing D (the bead diameter with --materials)"
        )
    preds = {name: get_model(name).predict(cell) for name in model_names}
    if not any(p.exists for p in preds.values()):  # as for --omega: one line, exit 2
        name, p = next(iter(preds.items()))
        which = f"model {name!r} has" if len(preds) == 1 else "no model has a pulse;"
        raise CLIError(
            f"{which} no pulse for k={cell.k:.15g}, cell masses "
            f"{', '.join(f'{m:g}' for m in cell.masses)}: {p.reason}"
            if len(preds) == 1
            else f"no model ({', '.join(preds)}) has a pulse for k={cell.k:.15g}, cell masses "
            f"{', '.join(f'{m:g}' for m in cell.masses)}; {name}: {p.reason}"
        )
    rows = {}
    for name, p in preds.items():
        row = p.to_dict()
        row.pop("model")
        rows[name] = row
    head = {
        "masses": list(cell.masses),
        "stiffness": list(cell.stiffness),
        "k": cell.k,
        "D": cell.spacing,
    }
    units = _UNITS + ("; D in m, masses in kg, stiffness in N/m^(3/2)" if args.materials else "")
    if args.format == "json":
        if len(rows) == 1:
            name, row = next(iter(rows.items()))
            out = {**head, "model": name, **row, "units": units}
        else:
            out = {**head, "models": [{"model": n, **r} for n, r in rows.items()], "units": units}
        print(json.dumps(finite_json(out), indent=2, allow_nan=False))
        return 0
    for j, (name, row) in enumerate(rows.items()):
        if j:
            print()
        line = f"cell masses = {', '.join(f'{m:g}' for m in cell.masses)}"
        line += f"; stiffness = {', '.join(f'{a:g}' for a in cell.stiffness)}; k = {cell.k:.15g}"
        print(line + f"; model = {name}  (lengths in units of D = {cell.spacing:g})")
        if not row["exists"]:
            print(f"{'no pulse':>20}: {row['reason']}")
            continue
        for q in ("beta", "width", "fwhm_strain", "fwhm_force", "amplitude_constant"):
            v = row[q]
            print(f"{q:>20} = {'--' if v is None else format(v, '.6g')}")
    return 0


def coeffs_cell(args, cell, k) -> int:
    """``lwa coeffs`` for a cell: the N-bead derivation, exact in the given numbers.

    ``k``: the string ``"k"`` or an exact Fraction (:func:`lwa.cli.parsers.parse_exact_k`);
    with ``--masses`` the masses and stiffnesses are the Fractions of their decimal digits.
    """
    import sympy as sp

    from ..symbolic import derive_cell

    closure = args.closure
    if args.masses is not None:
        masses, stiff = exact_cell(args)
    else:
        masses, stiff = list(cell.masses), list(cell.stiffness)
    kk = sp.Symbol("k", positive=True) if k == "k" else sp.Rational(k.numerator, k.denominator)
    d = derive_cell(masses, stiff, k=kk, order=args.order, closure=closure)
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
