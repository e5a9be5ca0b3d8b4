"""A readable derivation (Markdown with LaTeX) of the long-wave theory of one cell."""

from __future__ import annotations

import sympy as sp

from .cell import derive_cell
from .codegen import HEADER
from .consistency import cell_symbols, normalise_masses
from .series import normalise_k

__all__ = ["cell_derivation_markdown"]


def _m(expr) -> str:
    return f"${sp.latex(expr)}$"


def cell_derivation_markdown(
    masses=None, stiffness=None, k="3/2", order: int = 4, closures=("bead1", "sum"), n=3
) -> str:
    """The derivation of the long-wave theory of a cell as a Markdown document.

    Parameters
    ----------
    masses : sequence, optional
        The cell's masses; default the symbols ``m1..mN`` (``n`` beads).
    stiffness, k, order
        As for :func:`lwa.symbolic.cell.derive_cell` (equal contacts by default).
    closures : sequence of str
        Closures whose PDE and travelling wave are written out.

    Returns
    -------
    str
        Markdown: lattice, conventions, ansatz, each order's solution and leftovers, the
        PDE of every closure (including the D^1 term eq4 lacks), beta, B and existence.
    """
    if masses is None:
        masses = cell_symbols(n)[0]
    ms = normalise_masses(masses)
    N = len(ms)
    kk = normalise_k(k)
    derivs = [derive_cell(ms, stiffness, kk, order, c, cache=False) for c in closures]
    d0 = derivs[0]
    D = sp.Symbol("D", positive=True)
    L = [
        f"<!-- {HEADER} (python derivations/generate.py --cell-derivation) -->",
        "",
        f"# Long-wavelength theory of a {N}-bead cell, k = {kk}, order {order}",
        "",
        "*Generated from `lwa.symbolic.cell`; every expression below was derived by SymPy, "
        "none typed in.*",
        "",
        "## Lattice and conventions",
        "",
        "Bead $i$ of a cell has mass $m_i$ and displacement $w_i$ ($w_1 = u$); contact $i$ "
        "joins bead $i$ to bead $i+1$ (contact $N$ to bead 1 of the next cell) with "
        "stiffness $A_i$:",
        "$$m_i \\ddot w_i = A_i (w_{i+1}-w_i)^k - A_{i-1}(w_i - w_{i-1})^k .$$",
        f"Masses: {_m(tuple(ms))}; stiffness: "
        + ("equal contacts" if d0.stiffness is None else _m(d0.stiffness))
        + ".",
        "",
        "- $D$ is the **mean bead spacing** (cell length $N D$); all lengths are in units of "
        "$D$, i.e. in beads. Only the cell length enters the lattice equations, so unequal "
        "spacings change nothing but the mean $D$.",
        "- At leading order every contact carries the same force, so contact $i$ is "
        "compressed by $c_i D u_x$ with $c_i = N A_i^{-1/k}/\\sum_j A_j^{-1/k}$ "
        f"(here $c = {sp.latex(d0.shares)}$) and the effective stiffness is "
        f"$K = (N/\\sum_j A_j^{{-1/k}})^k = {sp.latex(d0.K)}$.",
        f"- Rescaled time $\\tau = t\\sqrt{{N k K D^{{k+1}}/M}}$, $M = \\sum m_i$: "
        f"$\\tau = {sp.latex(d0.tau)}$; $V_s = dx/d\\tau$.",
        "",
        "## Ansatz and consistency",
        "",
        "$$w_i = u + \\sum_{n\\ge1} b^{(i)}_n D^n\\partial_x^n u,\\qquad i = 2..N$$",
        "(acoustic branch). With $\\rho_i$ the force on bead $i$ over $K D^k u_x^k$ and "
        "$S_i = \\sum_j b^{(i)}_j (D\\partial_x)^j$, the $N$ equations of motion are one PDE "
        "exactly when $E_i = m_i S_i \\rho_1 - m_1 \\rho_i = 0$ for $i = 2..N$. At order "
        "$D^{k+n}$ the unknowns $b^{(i)}_{n+1}$ enter only the monomial "
        "$u_x^{k-1}\\partial_x^{n+1}u$ of each $E_i$, through one constant matrix.",
        "",
        "## Order by order",
        "",
    ]
    for n in range(1, order + 1):
        L.append(f"### $b^{{(i)}}_{{{n}}}$" + (" (leading order)" if n == 1 else ""))
        L.append("")
        for i in range(2, N + 1):
            L.append(f"- $b^{{({i})}}_{{{n}}} = {sp.latex(d0.b[i][n])}$")
        L.append("")
        left = d0.leftovers.get(n - 1, {})
        if n >= 2:
            if left:
                L.append(
                    f"**Leftovers at order $D^{{k+{n - 1}}}$** (monomials of $E_i$ the "
                    "ansatz cannot cancel):"
                )
                L.append("")
                for i, mons in left.items():
                    for mon, c in mons.items():
                        L.append(f"- $E_{{{i}}}$, {_m(mon)}: {_m(c)}")
            else:
                L.append(f"No leftover at order $D^{{k+{n - 1}}}$.")
            L.append("")
    for d in derivs:
        rhs = sp.Integer(0)
        for n, terms in d.terms.items():
            for mon, c in terms.items():
                rhs += D**n * c * mon
        L += [
            f"## Closure `{d.closure}`",
            "",
            f"$$u_{{\\tau\\tau}} = {sp.latex(rhs)}$$",
            "",
        ]
        if d.odd_terms:
            L.append(
                "This closure has a $D^1$ term that eq4 lacks ("
                + ", ".join(f"{_m(c)} {_m(m)}" for m, c in d.odd_terms.items())
                + "); it is a multiple of the $D^{k+2}$ leftovers. The arch below solves "
                "eq4, which lacks it: this closure has an arch only where the term "
                "vanishes."
            )
            L.append("")
        L += [
            f"$G = {sp.latex(d.G)}$, $H = {sp.latex(d.H)}$, $I = {sp.latex(d.I)}$.",
            "",
            f"$$\\beta = {sp.latex(d.beta)}$$",
            f"$$B = {sp.latex(d.B_over_Vs)}\\,V_s^{{2/(k-1)}}$$",
            "",
            f"The arch exists where $G+H+I = {sp.latex(d.condition_beta)} > 0$ and "
            f"${sp.latex(d.condition_B)} > 0$.",
            "",
        ]
        if any(m.free_symbols for m in ms):
            mono = {s: ms[0] for m in ms for s in m.free_symbols}
            L.append(
                f"Identical beads: $\\beta = {sp.latex(sp.simplify(d.beta.subs(mono)))}$ "
                "(Nesterenko's monomer)."
            )
            L.append("")
    return "\n".join(L) + "\n"
