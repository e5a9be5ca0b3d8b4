"""``lwa coeffs --damping LAW``: the dissipative terms of the long-wave PDE next to the
elastic ones (:mod:`lwa.symbolic.damping`).

``LAW`` is a registered contact law with a damping term, bare (``dashpot``: its parameters
stay symbols) or with values in the grammar of ``lwa simulate --law``
(``viscoelastic:tau=1e-6``, ``power:gamma=2,alpha=1.75``), read by
:func:`lwa.chain.contacts.parse_contact_law` (numbers are decimals, never evaluated).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json

from .limits import finite_option, time_budget
from .parsers import CLIError, finite_json

__all__ = ["DAMPING_CONVENTIONS", "coeffs_damped", "parse_damping"]

#: What the dissipative coefficients mean (printed with them).
DAMPING_CONVENTIONS = (
    "dissipative terms in physical time t, to first order in the damping (weak damping, "
    "every contact compressed): u_tt = (N k K D^(k+1)/M) u_x^k sum_n D^n Q_n + prefactor * "
    "sum_n D^n sum_monomial coefficient * monomial, prefactor = N C D^(a+b+1)/M for the "
    "damping term C delta^a sign(w)|w|^b of a contact (w = d delta/dt; u_xt^[b] = "
    "sign(u_xt)|u_xt|^b); n to order-2 (order 4: D^2 relative, the order of G, H, I); "
    "Q_n the elastic terms of the rescaled time (G, H, I in Q_2); D the mean bead spacing, "
    "M the cell mass, K the effective stiffness (1 for the dimer's unit contacts); the law's "
    "parameters in SI units as lwa simulate --law takes them (tau_v: the viscoelastic tau, "
    "s; gamma: kg/s for the dashpot, N (s/m)^alpha for the power law; alpha: s/m for "
    "Hunt-Crossley, the exponent for the power law); the consistency coefficients b_n are "
    "the elastic ones, and what the damping adds to the consistency condition is listed as "
    "dissipative leftovers (units C D^(a+b) u_x^a u_xt^[b])"
)


def parse_damping(text):
    """``(law name, {parameter: float})`` of ``--damping`` (values empty for a bare name).

    Raises
    ------
    CLIError
        One line naming ``--damping``, its value and what is allowed.
    """
    from ..chain.contacts import CONTACT_LAWS, parse_contact_law
    from ..symbolic.damping import DAMPING_LAWS, REFUSED

    allowed = ", ".join(DAMPING_LAWS)
    aliases = {
        "kk": "viscoelastic",
        "hc": "hunt-crossley",
        "power-law": "power",
        "hertz": "elastic",
    }
    if not isinstance(text, str) or not text.strip():
        raise CLIError(f"--damping={text!r} is not allowed; give one of {allowed}")
    name, colon, _ = text.strip().partition(":")
    name = aliases.get(name.strip().lower(), name.strip().lower())
    if name in REFUSED:
        raise CLIError(f"--damping={text!r} is not allowed: {REFUSED[name]}")
    if name not in DAMPING_LAWS or name not in CONTACT_LAWS:
        raise CLIError(
            f"--damping={text!r} is not allowed; give a contact law with a damping term: "
            f"{allowed} (bare, or LAW:PARAM=VALUE as lwa simulate --law)"
        )
    if not colon:
        return name, {}
    try:
        law = parse_contact_law(text.strip())
    except ValueError as exc:
        raise CLIError(f"--damping={text!r} is not allowed: {exc}") from None
    if law.materials:
        raise CLIError(
            f"--damping={text!r} is not allowed: per-material values have no meaning in the "
            "long-wave PDE of a cell (one value per law); give PARAM=VALUE"
        )
    return name, dict(law.params)


def _damping_record(args, k, masses, stiffness) -> dict:
    import sympy as sp

    from ..symbolic.damping import derive_damping

    name, values = parse_damping(args.damping)
    kk = sp.Symbol("k", positive=True) if k == "k" else sp.Rational(k.numerator, k.denominator)
    try:
        d = derive_damping(
            masses, stiffness, k=kk, order=args.order, law=name, values=values,
            closures=(args.closure,),
        )  # fmt: skip
    except ValueError as exc:
        raise CLIError(f"--damping={args.damping!r}: {exc}") from None
    rec = d.to_dict()
    rec["terms"] = rec["terms"][args.closure]
    rec["conventions"] = DAMPING_CONVENTIONS
    rec["_latex"] = {
        "prefactor": sp.latex(d.prefactor),
        "terms": [
            [n, sp.latex(m), sp.latex(c)]
            for n, t in d.terms[args.closure].items()
            for m, c in t.items()
        ],
        "leftovers": [
            [n, i, sp.latex(m), sp.latex(c)]
            for n, per in d.leftovers.items()
            for i, mons in per.items()
            for m, c in mons.items()
        ],
    }
    return rec


def _write_damping(args, rec) -> None:
    """The dissipative block after the elastic one (text or LaTeX)."""
    if args.format == "latex":
        lat = rec["_latex"]
        print("\\begin{align*}")
        rows = [f"  \\text{{dissipative prefactor}} &= {lat['prefactor']} \\\\"]
        rows += [
            f"  \\text{{coefficient of }} D^{{{n}}}\\,{m} &= {c} \\\\" for n, m, c in lat["terms"]
        ]
        rows += [
            f"  \\text{{dissipative leftover }} D^{{{n}}}\\,E_{{{i}}}\\,{m} &= {c} \\\\"
            for n, i, m, c in lat["leftovers"]
        ]
        rows[-1] = rows[-1].rstrip(" \\")
        print("\n".join(rows))
        print("\\end{align*}")
        return
    params = ", ".join(f"{p} = {v}" for p, v in rec["parameters"].items())
    print(
        f"damping: {rec['law']} ({params}); term C delta^a sign(w)|w|^b with C = {rec['C']}, "
        f"a = {rec['a']}, b = {rec['b']}"
    )
    print(f"damping conventions: {DAMPING_CONVENTIONS}")
    print(f" prefactor = {rec['prefactor']}")
    for n, t in rec["terms"].items():
        for m, c in t.items():
            print(f"  D^{n}  {m}:  {c}")
    if rec["leftovers"]:
        print("dissipative leftovers (what the damping adds to the consistency condition):")
        for n, per in rec["leftovers"].items():
            for i, mons in per.items():
                for m, c in mons.items():
                    print(f"  D^{n}  E_{i}  {m}:  {c}")
    else:
        print("dissipative leftovers: none")


def coeffs_damped(args, k, elastic) -> int:
    """``lwa coeffs --damping``: the elastic output of ``elastic(args)`` (a callable that
    prints it) followed by the dissipative terms; one JSON object with ``--format json``
    (the elastic record with a ``damping`` key).

    ``k``: ``"k"`` or an exact Fraction (:func:`lwa.cli.parsers.parse_exact_k`).
    """
    import sympy as sp

    from .cells import exact_cell

    for n in ("m1", "m2", "D"):
        if getattr(args, n, None) is not None:
            raise CLIError(
                f"--{n} cannot be combined with --damping: the dissipative coefficients are "
                "printed exact in the symbols; give the cell's numbers with --masses"
            )
    parse_damping(args.damping)  # refuse bad text before any derivation
    if isinstance(args.order, int) and args.order < 2:
        raise CLIError(
            f"--order={args.order} is not allowed with --damping; give an integer >= 2 (the "
            "dissipative terms start at the order after the leading one)"
        )
    args.time_budget = finite_option(
        args.time_budget, "--time-budget", "give seconds, a finite number > 0", minimum=0,
        strict=True,
    )  # fmt: skip
    if args.masses is not None:
        masses, stiffness = exact_cell(args)
        masses = [sp.Rational(m.numerator, m.denominator) for m in masses]
        if stiffness is not None:
            stiffness = [sp.Rational(a.numerator, a.denominator) for a in stiffness]
    elif args.materials is not None:
        from .cells import cell_from_args

        cell = cell_from_args(args, None if k == "k" else args.k)
        masses, stiffness = list(cell.masses), list(cell.stiffness)
    else:
        masses, stiffness = sp.symbols("m1 m2", positive=True), None
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = elastic(argparse.Namespace(**{**vars(args), "damping": None}))
    if rc:
        print(buf.getvalue(), end="")
        return rc
    hint = f"give a lower --order or raise --time-budget (seconds, now {args.time_budget:g})"
    with time_budget(args.time_budget, "the dissipative terms", hint):
        rec = _damping_record(args, k, masses, stiffness)
    if args.format == "json":
        payload = json.loads(buf.getvalue())
        rec.pop("_latex")
        payload["damping"] = rec
        print(json.dumps(finite_json(payload), indent=2, allow_nan=False))
        return 0
    print(buf.getvalue(), end="")
    _write_damping(args, rec)
    return 0
