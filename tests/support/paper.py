"""The paper's closed forms (Porter et al., Theoretical Analysis: beq1-beq7, eq4 and the
beta of k = 3/2 printed in the text), typed from the paper: the reference the engine's
derivations are compared against, never used by the package."""

import sympy as sp

k, m1, m2, D, om = sp.symbols("k m1 m2 D omega", positive=True)

#: beq1-beq4
B = {
    1: sp.Integer(1),
    2: m1 / (m1 + m2),
    3: (2 * m1 - m2) / (3 * (m1 + m2)),
    4: m1 * (m1**2 - m1 * m2 + m2**2) / (3 * (m1 + m2) ** 3),
}
#: beq5-beq7 (the m1 closure)
G = D**2 * (2 - 3 * k + k**2) * m1**2 / (6 * (m1 + m2) ** 2)
H = D**2 * 2 * (k - 1) * (2 * m1**2 + m1 * m2 - m2**2) / (6 * (m1 + m2) ** 2)
I = D**2 * 2 * (m1**2 - m1 * m2 + m2**2) / (6 * (m1 + m2) ** 2)
#: the rescaled time of eq4, tau / t
TAU = sp.sqrt(2 * k * D ** (k + 1) / (m1 + m2))


def beta_k32():
    """beta at k = 3/2 in omega = m2/m1, as the text prints it."""
    r = sp.sqrt(4 - 4 * om + 13 * om**2 - 18 * om**3 + 9 * om**4)
    inner = ((1 + om) ** 2 * (15 - 4 * om + 4 * om**2)) / (
        D**2 * (34 - 42 * om + 59 * om**2 - 34 * om**3 + 17 * om**4 + (-8 + 5 * om - 5 * om**2) * r)
    )
    return (30 - 8 * om + 8 * om**2) ** -1 * (
        sp.sqrt(3) * (8 - 5 * om + 5 * om**2 - r) * sp.sqrt(inner)
    )
