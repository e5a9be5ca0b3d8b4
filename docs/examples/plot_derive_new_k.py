r"""
The coefficients for a new contact exponent, as LaTeX
=====================================================

:func:`lwa.derive <lwa.symbolic.derive>` solves the consistency ansatz order by order
for any exponent :math:`k > 1` (a number, a fraction such as ``"7/4"``, or the symbol
``"k"``): the coefficients :math:`b_1 \dots b_N`, the PDE coefficients G, H, I of eq4 for
one closure, the travelling-wave reduction and :math:`\beta(\omega)`. Every expression is
exact (SymPy); nothing is looked up in a table.

Here k = 7/4, order 4, the paper's closure ``m1``.
"""

import sympy as sp

import lwa
import lwa.symbolic

d = lwa.derive("7/4", order=4, closure="m1")

for n, b in d.b.items():
    print(f"b_{n} = {sp.latex(b)}")
for name in ("G", "H", "I"):
    print(f"{name} = {sp.latex(getattr(d, name))}")
print(r"\beta(\omega) =", sp.latex(d.beta_omega))

# %%
# What the ansatz leaves over (zero only for the monomer, m1 = m2), by order of D:
for n, leftovers in d.residuals.items():
    for monomial, coefficient in leftovers.items():
        print(f"D^(k+{n}):  {sp.latex(monomial)}  :  {sp.latex(sp.factor(coefficient))}")

# %%
# The exact beta agrees with the vectorised numeric theory, which was generated once from
# the symbolic-k derivation:
omega, D = lwa.symbolic.SYMBOLS["omega"], lwa.symbolic.SYMBOLS["D"]
for w in (0.25, 0.5, 1.0):
    exact = float(d.beta_omega.subs({omega: w, D: 1}))
    print(w, exact, lwa.beta(w, k=1.75, D=1.0))

# %%
# Rendered (in a notebook, ``sympy.init_printing()`` does this for every expression):


class Equations:
    """LaTeX lines shown as display maths in HTML output (Jupyter, this gallery)."""

    def __init__(self, *lines):
        self.lines = lines

    def _repr_html_(self):
        return "".join(
            f'<div class="math notranslate nohighlight">\\[{x}\\]</div>' for x in self.lines
        )


Equations(
    *(rf"b_{n} = {sp.latex(b)}" for n, b in d.b.items()),
    rf"G = {sp.latex(d.G)},\quad H = {sp.latex(d.H)},\quad I = {sp.latex(d.I)}",
    rf"\beta(\omega) = {sp.latex(d.beta_omega)}",
)
