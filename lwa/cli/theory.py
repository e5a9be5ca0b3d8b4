"""Sub-commands of the theory: ``lwa coeffs``, ``lwa beta``, ``lwa plot-beta``.

``coeffs`` prints the exact derivation (SymPy); ``beta`` and ``plot-beta`` evaluate any
registered model of the pulse (:mod:`lwa.models`), lengths in units of D.
"""

from __future__ import annotations

import json
import math
import sys
from fractions import Fraction

from ..symbolic.closures import CLOSURES
from . import limits
from .cells import add_cell_arguments
from .limits import format_seconds, time_budget
from .parsers import (
    CLIError,
    add_model_argument,
    finite_json,
    integer_arg,
    number_arg,
    parse_exact,
    parse_exact_k,
    parse_int,
    parse_k,
    parse_omega,
    selected_models,
)

__all__ = ["add_parsers"]


# -- coeffs -----------------------------------------------------------------------------
#: Largest --order of coeffs.
MAX_ORDER = 12
#: Seconds of a cold ``derive("k", N)`` (symbolic k, the slowest exponent), the estimate
#: coeffs warns from (how they were measured: docs/measured_constants.md).
ORDER_SECONDS = {5: 2.2, 6: 3.3, 7: 4.9, 8: 4.7, 9: 10.1, 10: 14.5, 11: 21.7, 12: 49.3}
#: Growth per order beyond the measured orders: 1.84 per order from 10 to 12, 2.27 from
#: 11 to 12 in the table; rounded to the slower side.
ORDER_GROWTH = 1.9
#: Estimated seconds above which ``coeffs`` warns before deriving.
WARN_SECONDS = 30.0


def _order_seconds(order: int) -> float:
    """Estimated seconds of a cold ``coeffs --order N`` (:data:`ORDER_SECONDS`, then
    x :data:`ORDER_GROWTH` per order; about 2 s below order 5)."""
    if order in ORDER_SECONDS:
        return ORDER_SECONDS[order]
    if order < min(ORDER_SECONDS):
        return ORDER_SECONDS[min(ORDER_SECONDS)]
    top = max(ORDER_SECONDS)
    return ORDER_SECONDS[top] * ORDER_GROWTH ** (order - top)


#: What the symbols of ``lwa coeffs`` mean (printed with the text and JSON output).
_CONVENTIONS = (
    "b_n dimensionless coefficients of the ansatz (eq4); G, H, I carry D^2 (D the bead "
    "spacing, in the length unit of the overlaps); t physical time, tau the rescaled time "
    "of eq4; V_s the speed in tau; beta in 1/D, B the peak strain (overlap/D); omega = m2/m1; "
    "numeric values keep any symbol not given (D, t, V_s, p)"
)

#: The quantities of the travelling-wave reduction (exist only where the arch does).
_WAVE = ("p1", "p2", "a", "mu", "eta", "sigma", "s", "beta", "B")


def _existence(args, k, given):
    """(exists, why) of the arch for numeric k, m1, m2 (the models' verdict), else None."""
    if not (k.is_number and "m1" in given and "m2" in given):
        return None
    from ..cell import Cell
    from ..models import get_model

    omega = float(given["m2"] / given["m1"])
    return get_model(args.closure).existence(Cell((1.0, omega), float(k)))


def _plain(expr) -> str:
    """A SymPy expression as text, the imaginary unit written sqrt(-1) (I is a coefficient)."""
    import sympy as sp

    text = str(expr)
    return text.replace("I", "sqrt(-1)") if expr.has(sp.I) else text


#: Largest 1/(k-1) of the exact results (the powers they carry; k >= 1.005).
MAX_INV_K = 200


def _exact_k(args):
    """``--k`` of coeffs: the string ``"k"`` or an exact Fraction (checked against
    :data:`MAX_INV_K`)."""
    k = parse_exact_k(args.k)
    if k != "k" and 1 / (k - 1) > MAX_INV_K:
        raise CLIError(
            f"--k={args.k!r}: the exact results carry powers 1/(k-1) = {float(1 / (k - 1)):.6g}, "
            f"too large to print exactly (allowed: 1/(k-1) <= {MAX_INV_K}, i.e. k >= 1.005); "
            "lwa beta gives the numbers for any k > 1"
        )
    return k


def _coeffs_fast(args, k) -> int | None:
    """Print ``lwa coeffs`` from the disk cache (the strings a first derivation stored
    with it), without importing SymPy; None when the cache does not hold the answer (then
    the engine derives it, and stores it)."""
    options = ("materials", "masses", "stiffness", "cell", "m1", "m2", "D")
    if any(getattr(args, n, None) is not None for n in options):
        return None
    order = args.order
    if isinstance(order, bool) or not isinstance(order, int) or not 1 <= order <= MAX_ORDER:
        return None
    k_text = str(k)
    from ..symbolic import cell_cache

    if not cell_cache.enabled():
        return None
    entry = cell_cache.load_json(cell_cache.derive_key(k_text, order, args.closure))
    printed = entry.get("printed") if isinstance(entry, dict) else None
    if printed is None:
        return None
    return _coeffs_write(args, k_text, printed)


def _budget(args, what: str):
    """The time budget of a derivation of ``args`` (``--time-budget``)."""
    return time_budget(
        args.time_budget,
        what,
        "give a lower --order, a k with a smaller denominator or numbers with fewer digits, "
        f"or raise --time-budget (seconds, now {args.time_budget:g})",
    )


def _coeffs_inputs(args) -> dict:
    """The exact --m1, --m2, --D (Fractions), refused with a cell (they would be ignored)."""
    given = {}
    for n in ("m1", "m2", "D"):
        v = getattr(args, n)
        if v is None:
            continue
        for cell_opt in ("masses", "materials"):
            if getattr(args, cell_opt) is not None:
                raise CLIError(
                    f"--{n} cannot be combined with --{cell_opt}: give the masses of the "
                    f"cell in --{cell_opt} alone (--m1/--m2/--D are the dimer's symbols)"
                )
        given[n] = parse_exact(v, f"--{n}", "it must be a finite number > 0, like 0.27 or 1/3")
    if "m1" in given and "m2" in given:
        from .cells import MAX_RATIO

        ratio = max(given["m1"], given["m2"]) / min(given["m1"], given["m2"])
        if ratio > MAX_RATIO:
            raise CLIError(
                f"--m1={args.m1!r}, --m2={args.m2!r} are not allowed; the larger over the "
                f"smaller must be <= {MAX_RATIO:g} (as lwa beta's omega: beyond it the closed "
                "forms overflow and the curves have reached their limit)"
            )
    return given


def _coeffs(args) -> int:
    from .cells import cell_from_args, coeffs_cell

    k = _exact_k(args)  # the first input read: refused text stops here
    if getattr(args, "damping", None) is not None:
        from .damping import coeffs_damped

        return coeffs_damped(args, k, _coeffs)
    given = _coeffs_inputs(args)
    args.time_budget = limits.finite_option(
        args.time_budget,
        "--time-budget",
        "give seconds, a finite number > 0",
        minimum=0,
        strict=True,
    )
    fast = _coeffs_fast(args, k)
    if fast is not None:
        return fast
    cell = cell_from_args(args, None if k == "k" else args.k)
    if cell is not None:
        parse_int(args.order, "--order", minimum=1, maximum=MAX_ORDER)
        with _budget(args, "the cell derivation"):
            return coeffs_cell(args, cell, k)
    if isinstance(args.order, int) and args.order > MAX_ORDER:
        raise CLIError(
            f"--order={args.order} is not allowed; give an integer in [1, {MAX_ORDER}] (the "
            f"time grows about {ORDER_GROWTH:g}x per order: estimated "
            f"{format_seconds(_order_seconds(args.order))} for order {args.order})"
        )
    parse_int(args.order, "--order", minimum=1, maximum=MAX_ORDER)
    if _order_seconds(args.order) > WARN_SECONDS:
        print(
            f"lwa coeffs: warning: order {args.order} takes about "
            f"{format_seconds(_order_seconds(args.order))} to derive (order 8: about "
            f"{format_seconds(_order_seconds(8))})",
            file=sys.stderr,
        )
    import sympy as sp

    from ..symbolic import derive

    kk = sp.Symbol("k", positive=True) if k == "k" else sp.Rational(k.numerator, k.denominator)
    with _budget(args, f"the derivation of order {args.order}"):
        try:
            d = derive(kk, args.order, args.closure)
        except ValueError as exc:
            if "integer string conversion" not in str(exc):
                raise
            raise CLIError(
                f"--k={args.k!r}: the exact results carry powers 1/(k-1) = "
                f"{float(1 / (k - 1)):.6g} too large to print exactly; use a k further from 1"
            ) from None
        return _coeffs_print(args, kk, d, given)


def _numeric_value(expr):
    """A float for a real finite number, else the exact text (symbols left, complex)."""
    import sympy as sp

    if expr.is_number:
        try:
            val = complex(expr)
        except (TypeError, ValueError, OverflowError):
            val = None
        if val is not None and val.imag == 0 and math.isfinite(val.real):
            return val.real
        if expr.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
            return None
        return _plain(expr)
    return _plain(sp.cancel(expr))  # a rational function of the symbols left: no radicals


def _coeffs_print(args, k, d, given) -> int:
    import sympy as sp

    from ..symbolic import SYMBOLS

    out = d.quantities()
    numeric = None
    verdict = None
    if given:
        rep = {SYMBOLS[n]: sp.Rational(v.numerator, v.denominator) for n, v in given.items()}
        verdict = _existence(args, k, given)
        numeric = {}
        for name, e in out.items():
            if verdict is not None and not verdict[0] and name in _WAVE:
                numeric[name] = None  # no arch: the travelling-wave quantities do not exist
                continue
            numeric[name] = _numeric_value(e.subs(rep))
    shown = {n: float(v) for n, v in given.items()}
    return _coeffs_write(args, str(k), d.printed, numeric, shown, verdict)


def _coeffs_write(args, k_text, printed, numeric=None, given=None, verdict=None) -> int:
    """Write the printed strings of a derivation (:attr:`Derivation.printed`) in the
    format of ``args``: one writer for the derived and the cached routes."""
    strs = printed["str"]
    residuals: dict = {}
    for n, m, c, _, _ in printed["residuals"]:
        residuals.setdefault(str(n), {})[m] = c
    if args.format == "json":
        payload: dict = dict(strs)
        payload["residuals"] = residuals
        payload["k"] = k_text
        payload["order"] = args.order
        payload["closure"] = args.closure
        payload["conventions"] = _CONVENTIONS
        if numeric is not None:
            payload["numeric"] = numeric
            payload["numeric_inputs"] = given
            if verdict is not None:
                payload["numeric_exists"] = verdict[0]
                if not verdict[0]:
                    payload["numeric_why"] = verdict[1]
        print(json.dumps(finite_json(payload), indent=2, allow_nan=False))
    elif args.format == "latex":
        print("\\begin{align*}")
        rows = [f"  {name} &= {e} \\\\" for name, e in printed["latex"].values()]
        for n, _, _, m, c in printed["residuals"]:
            rows.append(f"  \\text{{leftover }} D^{{k+{n}}}\\,{m} &= {c} \\\\")
        rows[-1] = rows[-1].rstrip(" \\")
        print("\n".join(rows))
        print("\\end{align*}")
    else:
        print(f"k = {k_text}, order = {args.order}, closure = {args.closure}")
        print(f"conventions: {_CONVENTIONS}")
        for name, e in strs.items():
            print(f"{name:>10} = {e}")
        if residuals:
            print("residuals (leftovers of the consistency condition):")
            for n, r in residuals.items():
                for m, c in r.items():
                    print(f"  D^(k+{n})  {m}:  {c}")
        else:
            print("residuals: none")
        if numeric is not None:
            print("numeric (" + ", ".join(f"{n}={v:g}" for n, v in given.items()) + "):")
            for name, v in numeric.items():
                if v is not None:
                    print(f"{name:>10} = {v}")
            if verdict is not None and not verdict[0]:
                print(
                    f"no arch (travelling-wave quantities {', '.join(_WAVE)} do not exist): "
                    f"{verdict[1]}"
                )
    return 0


# -- beta -------------------------------------------------------------------------------
#: Largest mass ratio of ``lwa beta`` (the closed forms overflow near 1e154).
MAX_OMEGA = 1e12
#: Allowed bead spacings D (beta ~ 1/D and the widths ~ D stay in floating-point range).
D_RANGE = (1e-100, 1e100)
_QUANTITIES = ("beta", "width", "fwhm_strain", "fwhm_force", "amplitude_constant")


def _why(model, omega: float, k: float) -> str:
    """The model's reason for having no pulse at the dimer (1, omega)."""
    from ..cell import Cell

    if omega <= 0:
        return "no pulse in the limit m2/m1 -> 0 for this model"
    return model.existence(Cell((1.0, float(omega)), k))[1]


def _beta_rows(model, omega, k: float, args) -> list[dict]:
    """The rows of ``lwa beta`` for one model: one per omega (beta, width, FWHMs, ...)."""
    import numpy as np

    with np.errstate(all="ignore"):
        vals = {q: model.curve(q, omega, k) for q in _QUANTITIES}
    rows = []
    for i, o in enumerate(omega):
        ok = bool(np.isfinite(vals["beta"][i]) or np.isfinite(vals["fwhm_strain"][i]))
        row = {"omega": float(o), "exists": ok}
        for q in _QUANTITIES:
            v = float(vals[q][i])
            if q == "beta":
                v = v / args.D
            elif q != "amplitude_constant":
                v = v * args.D
            row[q] = v if ok and np.isfinite(v) else None
            if not (ok and np.isinf(v)):  # NaN: the model does not give it
                continue
            if q == "width" and not np.isfinite(vals["beta"][i]):
                # a profile without an arch (no beta) whose tails are exponential: its
                # support is infinite, which is the model's answer, not an overflow
                row["width_note"] = "infinite support: the profile has exponential tails"
            elif q == "amplitude_constant":
                row["amplitude_constant_note"] = (
                    f"B/V_s^(2/(k-1)) overflows double precision for k = {k:.15g}"
                )
            else:
                raise CLIError(
                    f"--k={args.k!r}, --omega={float(o):g}: {q} = {v} is outside the "
                    "floating-point range; give k further from 1"
                )
        if not ok:
            row["why"] = _why(model, float(o), k)
        rows.append(row)
    if len(rows) <= 10 and hasattr(model, "closure"):
        exact = _exact_beta(
            args.omega, k, args.D, model.closure, len(rows), [r["beta"] for r in rows]
        )
        for r, e in zip(rows, exact):
            if r["exists"] and e is not None:
                r["beta_exact"] = e
    return rows


def _beta_omega(args):
    """(omega, k) of ``lwa beta --omega`` (checked)."""
    omega = parse_omega(args.omega)
    k = parse_k(args.k)
    big = omega[omega > MAX_OMEGA]
    if big.size:
        raise CLIError(
            f"--omega={args.omega!r} is not allowed; give mass ratios 0 <= omega <= "
            f"{MAX_OMEGA:g} (got {float(big[0]):g}; beyond it the closed forms overflow, and the "
            f"curves have reached their omega -> inf limit to 1/omega = {1 / MAX_OMEGA:g})"
        )
    if not (D_RANGE[0] <= args.D <= D_RANGE[1]):
        raise CLIError(
            f"--D={args.D!r} is not allowed; give a bead spacing {D_RANGE[0]:g} <= D <= "
            f"{D_RANGE[1]:g} (lengths scale with D, so D = 1 gives every value in units of D)"
        )
    return omega, k


def _beta(args) -> int:
    from ..models import get_model
    from .cells import beta_cell, cell_from_args

    d_range = f"give a bead spacing {D_RANGE[0]:g} <= D <= {D_RANGE[1]:g}"
    args.D = float(parse_exact(args.D, "--D", d_range))
    limits.finite_option(
        args.time_budget,
        "--time-budget",
        "give seconds, a finite number > 0",
        minimum=0,
        strict=True,
    )
    names = selected_models(args.model, multiple=False)
    budget = time_budget(
        args.time_budget,
        "lwa beta",
        "give fewer --omega values or models (the exact model solves the chain for each "
        f"omega), or raise --time-budget (seconds, now {args.time_budget:g})",
    )
    cell = cell_from_args(args, args.k)
    if cell is not None:
        if args.omega is not None:
            raise CLIError("--omega cannot be combined with --masses/--materials")
        with budget:
            return beta_cell(args, cell, names)
    if args.omega is None:
        raise CLIError("give --omega (the mass ratio m2/m1) or a cell (--masses / --materials)")
    omega, k = _beta_omega(args)
    with budget:
        tables = {name: _beta_rows(get_model(name), omega, k, args) for name in names}
    if not any(r["exists"] for rows in tables.values() for r in rows):
        name, rows = next(iter(tables.items()))
        which = f"model {name!r}" if len(names) == 1 else f"no model ({', '.join(names)})"
        verb = "has" if len(names) == 1 else "has a"
        raise CLIError(
            f"{which} {verb} no pulse for k={k:.15g}, omega={rows[0]['omega']:g}: " + rows[0]["why"]
        )
    _beta_write(args, k, tables)
    return 0


def _beta_write(args, k: float, tables: dict) -> None:
    """Print the tables of ``lwa beta`` (one per model) as text, LaTeX or JSON."""
    units = (
        "beta in 1/[D]; width = pi/beta and FWHMs in units of [D]; amplitude_constant "
        "= B/V_s^(2/(k-1)) with B the peak strain and V_s in the rescaled time of eq4"
    )
    meta = {"k": k, "D": args.D}
    if args.format == "json":
        blocks = []
        for name, rows in tables.items():
            body = {"rows": rows} if len(rows) > 1 else rows[0]
            blocks.append({"model": name, **body})
        if len(blocks) == 1:
            payload = {**meta, **blocks[0], "units": units}
        else:
            payload = {**meta, "models": blocks, "units": units}
        print(json.dumps(finite_json(payload), indent=2, allow_nan=False))
        return
    for j, (name, rows) in enumerate(tables.items()):
        if j:
            print()
        if args.format == "latex":
            _beta_latex(name, rows, len(tables) > 1)
        else:
            _beta_text(args, k, name, rows)


def _beta_latex(name: str, rows: list[dict], label: bool) -> None:
    if label:
        print(f"% model {name}")
    print("\\begin{tabular}{rrrrr}")
    print("$\\omega$ & $\\beta$ & $\\pi/\\beta$ & FWHM$_v$ & FWHM$_F$ \\\\ \\hline")
    for r in rows:
        vals_r = [r["beta"], r["width"], r["fwhm_strain"], r["fwhm_force"]]
        if r.get("width_note"):
            vals_r[1] = math.inf
        print(
            f"{r['omega']:.6g} & "
            + " & ".join(
                "$\\infty$" if v == math.inf else ("--" if v is None else f"{v:.6g}")
                for v in vals_r
            )
            + " \\\\"
        )
    print("\\end{tabular}")


def _beta_text(args, k: float, name: str, rows: list[dict]) -> None:
    print(
        f"k = {k:.15g}, D = {args.D:g}, model = {name}  (omega = m2/m1; beta in units of 1/D, "
        "pi/beta and the FWHMs in units of D)"
    )
    print(f"{'omega':>10} {'beta':>12} {'pi/beta':>12} {'FWHM strain':>12} {'FWHM force':>12}")
    notes = set()
    for r in rows:
        if not r["exists"]:
            print(f"{r['omega']:>10.6g}   no pulse ({r['why']})")
            continue
        cells = []
        for q in ("beta", "width", "fwhm_strain", "fwhm_force"):
            if q == "width" and r.get("width_note"):
                cells.append(f"{'inf':>12}")
                notes.add(r["width_note"])
            else:
                cells.append(f"{r[q]:>12.6g}" if r[q] is not None else f"{'--':>12}")
        exact = f"   beta = {r['beta_exact']}" if r.get("beta_exact") else ""
        print(f"{r['omega']:>10.6g} " + " ".join(cells) + exact)
    for note in sorted(notes):
        print(f"pi/beta = inf: {note}")


def _exact_beta(text, k, D, closure, n, numeric):
    """beta as an exact SymPy string for omega given as plain numbers (decimal strings are
    read exactly, by the grammar of :mod:`lwa.validate`). None where the exact form is
    longer than 80 characters, does not agree with the numeric value to 1e-9 (a check of
    the closed form against its evaluation) or takes longer than :data:`EXACT_BETA_S`."""
    if ":" in text:
        return [None] * n
    try:
        with time_budget(EXACT_BETA_S, "the exact beta", "(not shown)"):
            return _exact_beta_values(text, k, D, closure, numeric)
    except CLIError:
        return [None] * n


#: Time budget of the exact forms of ``lwa beta`` (an extra: left out when exceeded), s.
EXACT_BETA_S = 5.0


def _exact_beta_values(text, k, D, closure, numeric):
    import sympy as sp

    from ..generated.closed_forms import EXPRESSIONS
    from ..symbolic import SYMBOLS
    from ..validate import parse_list

    # the generated closed form (library text, not user text)
    expr = sp.sympify(EXPRESSIONS[closure]["beta"], locals=SYMBOLS)
    kk = sp.Rational(*Fraction(repr(k)).as_integer_ratio())
    dd = sp.Rational(*Fraction(repr(D)).as_integer_ratio())
    out = []
    for t, num in zip(parse_list(text, "--omega"), numeric, strict=True):
        val = expr.subs(
            {
                SYMBOLS["omega"]: sp.Rational(*t.as_integer_ratio()),
                SYMBOLS["k"]: kk,
                SYMBOLS["D"]: dd,
            }
        )
        val = sp.radsimp(sp.simplify(val))
        txt = str(val)
        try:
            close = num is not None and abs(float(val) - num) <= 1e-9 * abs(num)
        except TypeError:
            close = False
        out.append(txt if close and len(txt) <= 80 else None)
    return out


# -- plot-beta --------------------------------------------------------------------------
def _models_with_beta(values) -> tuple[str, ...]:
    """The models of ``--model`` that have a beta (an arch): ``all`` means all of those;
    a model named explicitly without one is refused (its pulse has no wavenumber)."""
    from ..models import get_model
    from ..models.base import Model

    names = selected_models(values)
    has = [n for n in names if type(get_model(n)).beta is not Model.beta]
    asked_all = any("all" in str(v).split(",") for v in values)
    if not asked_all and len(has) < len(names):
        without = [n for n in names if n not in has]
        raise CLIError(
            f"--model {' '.join(without)}: no beta to plot (the model's pulse has no arch "
            f"wavenumber; lwa beta --model {without[0]} gives its FWHMs); models with a beta: "
            + ", ".join(
                n for n in selected_models(["all"]) if type(get_model(n)).beta is not Model.beta
            )
        )
    return tuple(has)


def _plot_beta(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plots.theory import plot_beta

    ks = [parse_k(k) for k in args.k]
    names = _models_with_beta(args.model)
    from .limits import check_output_file

    check_output_file(args.output, "-o", (".png", ".pdf", ".svg"))
    data = plot_beta(ks, names)
    try:
        data.ax.figure.savefig(args.output, dpi=150, bbox_inches="tight")
    except OSError as exc:
        raise CLIError(f"-o {args.output!r}: cannot write the figure ({exc.strerror})") from None
    plt.close(data.ax.figure)
    if args.format == "json":
        print(
            json.dumps({"output": args.output, "curves": [f"k={k}, {c}" for k, c in data.curves]})
        )
    else:
        print(f"wrote {args.output}")
    return 0


def add_parsers(sub) -> None:
    """Register ``coeffs``, ``beta`` and ``plot-beta`` on the ``lwa`` sub-parsers."""
    fmt = {"choices": ["text", "latex", "json"], "default": "text"}

    p = sub.add_parser("coeffs", help="b1..bN, G, H, I and the travelling-wave reduction")
    p.add_argument(
        "--k",
        default="k",
        help="contact exponent: a number with 1/(k-1) <= 200 (3/2, 2.5, ...) or the symbol k "
        "(the default: results for any k; lwa beta's default is 3/2)",
    )
    p.add_argument(
        "--order", type=integer_arg, default=4, help="number N of coefficients b1..bN (<= 12)"
    )
    p.add_argument(
        "--closure",
        default="m1",
        choices=CLOSURES,
        help="which equation of motion the PDE is read from (m1: the paper's)",
    )
    p.add_argument(
        "--m1", default=None, help="mass of the bead at x (numeric values; exact decimals)"
    )
    p.add_argument("--m2", default=None, help="mass of the bead at x + D")
    p.add_argument("--D", default=None, help="bead spacing")
    p.add_argument(
        "--time-budget",
        type=number_arg,
        default=limits.TIME_BUDGET_S,
        metavar="S",
        help=f"stop the derivation after this many seconds (default {limits.TIME_BUDGET_S:g})",
    )
    add_cell_arguments(p)
    p.add_argument(
        "--damping",
        default=None,
        metavar="LAW",
        help="also print the dissipative terms of the PDE for a contact law with damping: "
        "viscoelastic, dashpot, hunt-crossley, power, bare (symbolic parameters) or "
        "LAW:PARAM=VALUE as lwa simulate --law (first order in the damping, physical time)",
    )
    p.add_argument("--format", **fmt)
    p.set_defaults(func=_coeffs)

    p = sub.add_parser("beta", help="beta, pi/beta, FWHMs and B/V_s^p of a model for omega")
    p.add_argument(
        "--k",
        default="3/2",
        help="contact exponent > 1: a number (3/2, 2.5; default 3/2, Hertz; numbers only, "
        "where coeffs also takes the symbol k)",
    )
    p.add_argument(
        "--omega", default=None, help="m2/m1: number, list a,b,c or range start:stop:count"
    )
    p.add_argument(
        "--D",
        default="1",
        help=f"bead spacing, {D_RANGE[0]:g} <= D <= {D_RANGE[1]:g} (default 1: lengths in "
        "units of D)",
    )
    add_model_argument(p, default="m1", multiple=False)
    add_cell_arguments(p)
    p.add_argument(
        "--time-budget",
        type=number_arg,
        default=limits.TIME_BUDGET_S,
        metavar="S",
        help=f"stop after this many seconds (default {limits.TIME_BUDGET_S:g})",
    )
    p.add_argument(
        "--format",
        **fmt,
        help="text (a table per model), latex (a tabular per model) or json",
    )
    p.set_defaults(func=_beta)

    p = sub.add_parser("plot-beta", help="figure of beta versus omega^(1/3) (paper Fig. beta_fig1)")
    p.add_argument("--k", nargs="+", default=["3/2"], help="one or more exponents to overlay")
    add_model_argument(p, default="m1")
    p.add_argument("-o", "--output", default="beta.png", help="PNG, PDF or SVG by suffix")
    p.add_argument("--format", choices=["text", "json"], default="text")
    p.set_defaults(func=_plot_beta)
