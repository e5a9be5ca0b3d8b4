"""The numerically exact travelling wave of the discrete chain as a registered model.

* **Monomer** (any k): the solitary wave of :func:`lwa.exact.monomer_wave`, computed to
  round-off (residual of the advance-delay equation ~1e-13); FWHMs and the amplitude
  constant in the conventions of :mod:`lwa.models.base` (the same as
  :mod:`lwa.compare`'s measurement).
* **1:1 dimer**: a localized travelling wave exists only at the anti-resonant mass
  ratios (:mod:`lwa.exact.dimer`). The model reports ``exists=False`` with the reason
  and the non-existence measure in ``extra`` (``tail_amplitude``, ``residual``)
  everywhere the dimer solver does not reach a localized solution within
  :data:`DIMER_TOLERANCE` (a stated scale: ratios within 2e-5 relative of an
  anti-resonance pass, so does any anti-resonance given to 6 significant digits).

``extra`` keys (JSON-ready): ``residual`` (max-norm residual of the advance-delay
equation over the max of its terms), ``tail_amplitude`` (0 for the exact monomer wave;
see :mod:`lwa.exact.dimer` for the dimer), ``length`` and ``n`` (domain in D, grid
points), ``energy`` (monomer: energy of the wave of lattice speed 1, unit masses),
``decay_per_100`` (0 where the wave exists: a travelling wave does not radiate; None
elsewhere, where this model has no pulse; the radiation between the anti-resonances is
predicted by the ``branch`` model, :mod:`lwa.exact.radiation`).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..cell import Cell
from .base import CachedModel, register

#: Contact exponents the exact solver covers (tested: k = 1.01 in 2 s, k = 50 in 12 s;
#: k = 1 + 1e-7 overflows, k = 100 takes more than a minute, k = 1e6 runs out of memory).
K_RANGE = (1.01, 50.0)

__all__ = ["ExactModel", "DIMER_TOLERANCE", "light_over_heavy"]

#: Residual below which the dimer solver's best localized profile counts as a travelling
#: wave: the residual grows linearly with the relative distance from the nearest
#: anti-resonance (``R_n |eps - eps_n| / eps_n``, R_n <= 0.05 measured for the first three
#: at k = 3/2 and 2; :mod:`lwa.exact.dimer`), so 1e-6 accepts ratios within 2e-5 relative
#: of an anti-resonance: every ratio given to 6 significant digits (rounding <= 5e-6)
#: with a margin of 4 (away from the anti-resonances the residual is 1e-3 .. 1e-2).
DIMER_TOLERANCE = 1e-6


def light_over_heavy(masses) -> float:
    """The light/heavy mass ratio ``eps <= 1`` of a 1:1 dimer cell ``(m1, m2)``.

    Computed as ``1 / max(m2/m1, m1/m2)``: the same float for both labellings of a
    chain, ``(1, w)`` and ``(1, max(w, 1/w))`` (:func:`lwa.compare.labelled_cell`), so the
    dimer is solved once per chain. ``min(w, 1/w)`` is not: ``1/(1/w)`` differs from
    ``w`` in the last bit for some ``w`` (0.4 - 2**-54, for one), and the solver returns
    round-off-different numbers for the two.

    Examples
    --------
    >>> w = 0.39999999999999997
    >>> light_over_heavy((1.0, w)) == light_over_heavy((1.0, 1 / w)) == 0.4
    True
    """
    a, b = float(masses[0]), float(masses[1])
    return 1.0 / max(b / a, a / b)


@lru_cache(maxsize=256)
def dimer_scope(cell: Cell, who: str):
    """``(reduced cell, "")`` for a monomer or 1:1 dimer of equal stiffnesses, else
    ``(None, why)`` (``who`` names the model in the reason)."""
    c = cell.reduced()
    if not c.uniform_stiffness:
        return None, f"{who} covers equal contact stiffnesses only"
    if c.n > 2:
        return None, f"{who} covers monomers and 1:1 dimers (got {c.n} beads)"
    return c, ""


@lru_cache(maxsize=256)
def _predict(k: float, masses: tuple) -> dict:
    """Everything the model says for one (k, masses), cached."""
    from ..exact import monomer_wave

    if len(masses) == 1:
        w = monomer_wave(k, convergence=False)
        return {
            "exists": True,
            "reason": "",
            "fwhm_strain": w.fwhm_strain,
            "fwhm_force": w.fwhm_force,
            "amplitude_constant": w.amplitude_constant,
            "wave": w,
            "extra": {
                "residual": w.residual,
                "tail_amplitude": 0.0,
                "length": w.length,
                "n": w.n,
                "energy": w.energy,
                "decay_per_100": 0.0,
            },
        }
    from ..exact.dimer import dimer_wave

    eps = light_over_heavy(masses)
    d = dimer_wave(k, eps)
    extra = {
        "residual": d.residual,
        "tail_amplitude": d.tail_amplitude,
        "length": d.length,
        "n": d.n,
        "epsilon": eps,
        "decay_per_100": None,
    }
    if not d.residual < DIMER_TOLERANCE:
        return {
            "exists": False,
            "reason": (
                f"no localized travelling wave of the 1:1 dimer at light/heavy = {eps:.6g}, "
                f"k = {k:g}: the best localized profile leaves a residual {d.residual:.3g} "
                f"(tail amplitude {d.tail_amplitude:.3g} of the peak), above the "
                f"{DIMER_TOLERANCE:g} of a ratio within 2e-5 relative of an anti-resonance; "
                "exact solitary waves exist only at the anti-resonances "
                "(lwa.exact.antiresonances)"
            ),
            "extra": extra,
        }
    extra["decay_per_100"] = 0.0
    return {
        "exists": True,
        "reason": "",
        "fwhm_strain": d.fwhm_strain,
        "fwhm_force": d.fwhm_force,
        "amplitude_constant": d.amplitude_constant,
        "wave": d,
        "extra": extra,
    }


@register
class ExactModel(CachedModel):
    """Numerically exact travelling wave of the discrete chain (see the module docstring).

    Examples
    --------
    >>> from lwa.cell import Cell
    >>> from lwa.models import get_model
    >>> p = get_model("exact").predict(Cell.monomer(1.5))
    >>> p.exists, round(p.fwhm_strain, 6), round(p.amplitude_constant, 6)
    (True, 1.725713, 3.346559)
    >>> p.extra["residual"] < 1e-12
    True
    """

    name = "exact"
    description = "numerically exact travelling wave of the discrete chain (lwa.exact)"
    style = {"color": "k", "linestyle": "--"}

    def _get(self, cell: Cell):
        c, why = dimer_scope(cell, "the exact solver")
        if c is None:
            return None, why
        if not K_RANGE[0] <= c.k <= K_RANGE[1]:
            return None, f"the exact solver covers {K_RANGE[0]:g} <= k <= {K_RANGE[1]:g}"
        return _predict(float(c.k), tuple(float(m) for m in c.masses)), ""

    def existence(self, cell: Cell) -> tuple[bool, str]:
        # _get gives the dict where no wave exists too (its extra: the residual); that
        # dict has no quantities, so CachedModel's values are NaN there
        p, why = self._get(cell)
        if p is None:
            return False, why
        return bool(p["exists"]), p["reason"]

    def profile(self, xi, cell: Cell, Vs: float = 1.0) -> np.ndarray:
        """Strain ``v(xi)`` of the wave of rescaled speed ``Vs`` (peak at 0, D units)."""
        xi = np.asarray(xi, dtype=float)
        p, _ = self._get(cell)
        if p is None or not p["exists"]:
            return np.full(xi.shape, np.nan)
        return p["wave"].profile_at(xi, Vs)

    def curve(self, quantity: str, omega, k: float) -> np.ndarray:
        """Values at the monomer (omega = 1) only, NaN elsewhere.

        A localized dimer wave exists only at the isolated anti-resonant ratios, so a
        curve over a dense grid of omega has no other finite points; solving the dimer
        problem at every grid point (~1 s each) to find that out would only cost time.
        """
        omega = np.asarray(omega, dtype=float)
        out = np.full(omega.shape, np.nan)
        at_one = omega == 1.0
        if np.any(at_one):
            out[at_one] = getattr(self.predict(Cell.monomer(k)), quantity)
        return out

    def extra(self, cell: Cell) -> dict:
        p, why = self._get(cell)
        return {} if p is None else dict(p["extra"])
