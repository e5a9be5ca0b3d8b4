"""Integrator coefficients and contact-law kinds (pure Python: no numba needed).

The kernels of :mod:`lwa.chain.kernels` take these tables; see docs/integrators.md for
the methods and their orders.

Examples
--------
>>> from lwa.chain.methods import METHODS, method_coefficients
>>> kicks, drifts = method_coefficients("bm4")
>>> METHODS["bm4"], len(kicks), round(float(drifts.sum()), 12)
((4, 6), 7, 1.0)
"""

from __future__ import annotations

import numpy as np

__all__ = ["METHODS", "method_coefficients", "law_kind"]


def _verlet():
    return np.array([0.5, 0.5]), np.array([1.0])


def _yoshida4():
    w1 = 1.0 / (2.0 - 2.0 ** (1.0 / 3.0))
    w0 = -(2.0 ** (1.0 / 3.0)) * w1
    return (np.array([w1 / 2, (w1 + w0) / 2, (w0 + w1) / 2, w1 / 2]), np.array([w1, w0, w1]))


def _bm4():
    # Blanes & Moan, J. Comput. Appl. Math. 142 (2002) 313, SRKN_6^b (b: kicks, a: drifts)
    b1, b2, b3 = 0.0829844064174052, 0.396309801498368, -0.0390563049223486
    b4 = 1.0 - 2.0 * (b1 + b2 + b3)
    a1, a2 = 0.245298957184271, 0.604872665711080
    a3 = 0.5 - (a1 + a2)
    return (np.array([b1, b2, b3, b4, b3, b2, b1]), np.array([a1, a2, a3, a3, a2, a1]))


#: Available integrators: name -> (order, force evaluations per step).
METHODS = {"verlet": (2, 1), "yoshida4": (4, 3), "bm4": (4, 6)}


def method_coefficients(method: str) -> tuple[np.ndarray, np.ndarray]:
    """Kick and drift coefficients (kicks has one more entry than drifts)."""
    table = {"verlet": _verlet, "yoshida4": _yoshida4, "bm4": _bm4}
    if method not in table:
        raise ValueError(
            f"method={method!r} is not allowed; choose one of {', '.join(sorted(table))}"
        )
    return table[method]()


def law_kind(k: float) -> int:
    """0 for k = 3/2, 1 for k = 2, 2 for a general exponent."""
    if k == 1.5:
        return 0
    if k == 2.0:
        return 1
    return 2
