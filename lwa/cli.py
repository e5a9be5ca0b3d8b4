"""Command line: ``lwa coeffs | beta | plot-beta | simulate | compare | check``.

Every sub-command takes ``--format text|latex|json`` where it prints results. Errors in
the input end with a one-line message on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

__all__ = ["main", "build_parser", "parse_omega"]


class CLIError(Exception):
    """A user-facing error: printed as one line, exit status 2."""


def parse_omega(text: str) -> np.ndarray:
    """Parse ``--omega``: a number, a comma list ``0.1,0.5,1`` or a range ``start:stop:count``.

    Examples
    --------
    >>> parse_omega("0:1:3")
    array([0. , 0.5, 1. ])
    """
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            a, b, n = float(parts[0]), float(parts[1]), int(parts[2])
            if n < 1:
                raise ValueError
            return np.linspace(a, b, n)
        values = np.array([float(t) for t in text.split(",") if t.strip()])
        if values.size == 0:
            raise ValueError
        return values
    except ValueError:
        raise CLIError(
            f"--omega={text!r}: give a number, a comma-separated list (0.1,0.5) or a range "
            "start:stop:count (0.05:1:20)"
        ) from None


def _k_arg(text: str):
    from .symbolic.series import normalise_k

    try:
        return normalise_k(text)
    except ValueError as exc:
        raise CLIError(str(exc).replace("k=", "--k=", 1)) from None


def _numeric_k(text: str) -> float:
    k = _k_arg(text)
    if not k.is_number:
        raise CLIError(f"--k={text!r}: this command needs a number (e.g. 3/2), not a symbol")
    return float(k)


def _sym_str(expr) -> str:
    return str(expr)


# -- coeffs -----------------------------------------------------------------------------
def _coeffs(args) -> int:
    from .symbolic import derive

    k = _k_arg(args.k)
    if k.is_number and 1 / (k - 1) > 200:
        raise CLIError(
            f"--k={args.k!r}: the exact results carry powers 1/(k-1) = {float(1 / (k - 1)):.6g}, "
            "too large to print exactly (allowed: 1/(k-1) <= 200, i.e. k >= 1.005); "
            "lwa beta gives the numbers for any k > 1"
        )
    try:
        return _coeffs_print(args, k, derive(k, args.order, args.closure))
    except ValueError as exc:
        if "integer string conversion" not in str(exc):
            raise
        raise CLIError(
            f"--k={args.k!r}: the exact results carry powers 1/(k-1) = {float(1 / (k - 1)):.6g} "
            "too large to print exactly; use a k further from 1"
        ) from None


def _coeffs_print(args, k, d) -> int:
    import sympy as sp

    from .symbolic import SYMBOLS

    out: dict = {f"b{n}": e for n, e in d.b.items()}
    out["tau"] = d.tau
    if d.wave is not None:
        w = d.wave
        out.update(
            G=d.G,
            H=d.H,
            I=d.I,
            p1=w.p1,
            p2=w.p2,
            a=w.a,
            mu=w.mu,
            eta=w.eta,
            sigma=w.sigma,
            s=w.s,
            beta=w.beta,
            B=w.B,
            beta_omega=d.beta_omega,
        )
    residuals = {str(n): {str(m): c for m, c in left.items()} for n, left in d.residuals.items()}
    numeric = None
    given = {n: getattr(args, n) for n in ("m1", "m2", "D") if getattr(args, n) is not None}
    for n, v in given.items():
        if not v > 0:
            raise CLIError(f"--{n}={v!r}: must be > 0")
    if given:
        rep = {SYMBOLS[n]: sp.nsimplify(v) for n, v in given.items()}
        numeric = {}
        for name, e in out.items():
            val = sp.simplify(sp.sympify(e).subs(rep))
            numeric[name] = float(val) if val.is_number and val.is_real else str(val)
    if args.format == "json":
        payload = {name: _sym_str(e) for name, e in out.items()}
        payload["residuals"] = {
            n: {m: _sym_str(c) for m, c in r.items()} for n, r in residuals.items()
        }
        payload["k"] = str(k)
        payload["order"] = args.order
        payload["closure"] = args.closure
        if numeric is not None:
            payload["numeric"] = numeric
            payload["numeric_inputs"] = given
        print(json.dumps(payload, indent=2))
    elif args.format == "latex":
        print("\\begin{align*}")
        rows = [f"  {sp.latex(sp.Symbol(n))} &= {sp.latex(e)} \\\\" for n, e in out.items()]
        for n, r in d.residuals.items():
            for m, c in r.items():
                rows.append(
                    f"  \\text{{leftover }} D^{{k+{n}}}\\,{sp.latex(m)} &= {sp.latex(c)} \\\\"
                )
        rows[-1] = rows[-1].rstrip(" \\")
        print("\n".join(rows))
        print("\\end{align*}")
    else:
        print(f"k = {k}, order = {args.order}, closure = {args.closure}")
        for name, e in out.items():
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
                print(f"{name:>10} = {v}")
    return 0


# -- beta -------------------------------------------------------------------------------
def _beta(args) -> int:
    from . import theory

    omega = parse_omega(args.omega)
    k = _numeric_k(args.k)
    if not args.D > 0:
        raise CLIError(f"--D={args.D!r}: the bead spacing must be > 0")
    b = theory.beta(omega, k, args.D, args.closure, on_missing="nan")
    rows = []
    for o, bb in zip(omega, b):
        ok = bool(np.isfinite(bb))
        rows.append(
            {
                "omega": float(o),
                "beta": float(bb) if ok else None,
                "width": float(np.pi / bb) if ok else None,
                "fwhm_strain": float(theory.fwhm_strain(o, k, args.D, args.closure))
                if ok
                else None,
                "fwhm_force": float(theory.fwhm_force(o, k, args.D, args.closure)) if ok else None,
                "exists": ok,
            }
        )
        if not ok:
            has_beta, _ = theory.existence(o, k, args.closure)
            rows[-1]["why"] = (
                "G + H + I <= 0" if not bool(has_beta) else "B not finite and positive"
            )
    if len(rows) <= 10:
        exact = _exact_beta(args.omega, k, args.D, args.closure, len(rows))
        for r, e in zip(rows, exact):
            if r["exists"]:
                r["beta_exact"] = e
    if not any(r["exists"] for r in rows):
        try:
            theory.beta(omega[0], k, args.D, args.closure)
        except theory.NoSolitaryWave as exc:
            raise CLIError(
                str(exc).replace(" (pass on_missing='nan' to get NaN instead)", "")
            ) from None
    meta = {
        "k": k,
        "D": args.D,
        "closure": args.closure,
        "units": "beta in 1/[D]; width = pi/beta and FWHMs in units of [D]",
    }
    if args.format == "json":
        print(
            json.dumps({**meta, "rows": rows} if len(rows) > 1 else {**meta, **rows[0]}, indent=2)
        )
    elif args.format == "latex":
        print("\\begin{tabular}{rrrrr}")
        print("$\\omega$ & $\\beta$ & $\\pi/\\beta$ & FWHM$_v$ & FWHM$_F$ \\\\ \\hline")
        for r in rows:
            vals = [r["beta"], r["width"], r["fwhm_strain"], r["fwhm_force"]]
            print(
                f"{r['omega']:.6g} & "
                + " & ".join("--" if v is None else f"{v:.6g}" for v in vals)
                + " \\\\"
            )
        print("\\end{tabular}")
    else:
        print(
            f"k = {k:g}, D = {args.D:g}, closure = {args.closure}  "
            "(beta in 1/D units; widths in units of D)"
        )
        print(f"{'omega':>10} {'beta':>12} {'pi/beta':>12} {'FWHM strain':>12} {'FWHM force':>12}")
        for r in rows:
            if r["exists"]:
                print(
                    f"{r['omega']:>10.6g} {r['beta']:>12.6g} {r['width']:>12.6g} "
                    f"{r['fwhm_strain']:>12.6g} {r['fwhm_force']:>12.6g}"
                    + (f"   beta = {r['beta_exact']}" if r.get("beta_exact") else "")
                )
            else:
                print(f"{r['omega']:>10.6g}   no arch solution ({r['why']})")
    return 0


def _exact_beta(text, k, D, closure, n):
    """beta as an exact SymPy string for omega given as plain numbers."""
    import sympy as sp

    from .generated.closed_forms import EXPRESSIONS
    from .symbolic import SYMBOLS

    if ":" in text:
        return [None] * n
    expr = sp.sympify(EXPRESSIONS[closure]["beta"], locals=SYMBOLS)
    kk = sp.nsimplify(k)
    out = []
    for t in text.split(","):
        if t.strip():
            val = expr.subs(
                {
                    SYMBOLS["omega"]: sp.nsimplify(t.strip()),
                    SYMBOLS["k"]: kk,
                    SYMBOLS["D"]: sp.nsimplify(D),
                }
            )
            out.append(str(sp.nsimplify(sp.radsimp(sp.simplify(val)))))
    return out


# -- plot-beta --------------------------------------------------------------------------
def _plot_beta(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plots.theory import plot_beta

    ks = [_numeric_k(k) for k in args.k]
    for c in args.closure:
        if c not in ("m1", "m2", "sum"):
            raise CLIError(f"--closure={c!r}: allowed closures are m1, m2, sum")
    suffix = args.output.rsplit(".", 1)[-1].lower() if "." in args.output else ""
    if suffix not in ("png", "pdf", "svg"):
        raise CLIError(f"-o {args.output!r}: the file must end in .png, .pdf or .svg")
    data = plot_beta(ks, args.closure)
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


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="lwa",
        description="Long-wavelength theory of solitary waves in granular dimer chains, "
        "and the discrete chain it is checked against.",
    )
    sub = ap.add_subparsers(dest="command", required=True)
    fmt = {"choices": ["text", "latex", "json"], "default": "text"}

    p = sub.add_parser("coeffs", help="b1..bN, G, H, I and the travelling-wave reduction")
    p.add_argument("--k", default="k", help="contact exponent (3/2, 2.5, ...) or 'k' (symbolic)")
    p.add_argument("--order", type=int, default=4, help="number N of coefficients b1..bN")
    p.add_argument("--closure", default="m1", choices=["m1", "m2", "sum"])
    p.add_argument("--m1", type=float, help="mass of the bead at x (numeric values)")
    p.add_argument("--m2", type=float, help="mass of the bead at x + D")
    p.add_argument("--D", type=float, help="bead spacing")
    p.add_argument("--format", **fmt)
    p.set_defaults(func=_coeffs)

    p = sub.add_parser("beta", help="beta, pi/beta and the FWHMs for mass ratios omega")
    p.add_argument("--k", default="3/2")
    p.add_argument(
        "--omega", required=True, help="m2/m1: number, list a,b,c or range start:stop:count"
    )
    p.add_argument("--D", type=float, default=1.0)
    p.add_argument("--closure", default="m1", choices=["m1", "m2", "sum"])
    p.add_argument("--format", **fmt)
    p.set_defaults(func=_beta)

    p = sub.add_parser("plot-beta", help="figure of beta versus omega^(1/3) (paper Fig. beta_fig1)")
    p.add_argument("--k", nargs="+", default=["3/2"], help="one or more exponents to overlay")
    p.add_argument("--closure", nargs="+", default=["m1"], help="one or more closures")
    p.add_argument("-o", "--output", default="beta.png", help="PNG, PDF or SVG by suffix")
    p.add_argument("--format", choices=["text", "json"], default="text")
    p.set_defaults(func=_plot_beta)

    import importlib
    import importlib.util

    for name in ("lwa.chain.cli", "lwa.compare_cli", "paper_checks.cli"):
        if importlib.util.find_spec(name) is not None:
            importlib.import_module(name).add_parser(sub)
    return ap


def main(argv=None) -> int:
    """Entry point of the ``lwa`` console script."""
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except CLIError as exc:
        print(f"lwa {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except ValueError as exc:  # bad input detected by the library
        print(f"lwa {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
