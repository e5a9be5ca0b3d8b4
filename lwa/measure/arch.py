"""The arch of the long-wave solitary pulse (eq6): the shape models predict and the
measurement fits."""

from __future__ import annotations

import numpy as np

__all__ = ["cos_arch"]


def cos_arch(xi, B, beta, power, xi0=0.0) -> np.ndarray:
    """One arch ``B cos^power(beta (xi - xi0))``, zero outside ``|beta (xi - xi0)| <= pi/2``.

    The shape of eq6 with ``power = 2/(k-1)`` (strain) or ``2k/(k-1)`` (force).

    Examples
    --------
    >>> cos_arch([0.0, 1.0, 3.0, 4.0], 2.0, 0.5, 4).round(6).tolist()   # 2 cos(0.5)^4, ...
    [2.0, 1.186266, 5e-05, 0.0]
    """
    ph = beta * (np.asarray(xi, dtype=float) - xi0)
    c = np.cos(np.clip(ph, -np.pi / 2, np.pi / 2))
    return np.where(np.abs(ph) <= np.pi / 2, B * np.clip(c, 0.0, None) ** power, 0.0)
