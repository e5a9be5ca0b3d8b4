"""Two-field long-wave models of the 1:1 dimer, symmetric under relabelling by construction.

Both models come from the exact strain form of the lattice (:mod:`lwa.symbolic.twofield`):
the optical component is eliminated order by order and the equation is written for the
contact strain ``y`` (overlap of a contact over D), at ``O(D^2)``,

    (1 - a d^2) lambda y = (1 + b d^2) y^k ,   a + b = l1 = (m1^2 - m1 m2 + m2^2)/(3 (m1 + m2)^2),

with ``lambda = M_bar c^2 = k V_s^2`` (``M_bar`` the mean mass, c in D per unit time,
V_s in the rescaled time tau of eq4). The masses enter only through
``nu = 4 m1 m2/(m1 + m2)^2``, so the predictions at omega and 1/omega agree exactly.

* ``twofield``: the split the elimination produces in the contact strain,
  ``a = kappa^2/8``, ``b = 1/12 + kappa^2/8`` (``kappa = (m1 - m2)/(m1 + m2)``). At the
  monomer it is Nesterenko's equation for the force (compact arch), for omega > 0 the
  wave has exponential tails.
* ``pade``: ``a = l2/l1``, ``b = l1 - a``, the [1/1] Pade regularization that matches the
  discrete acoustic branch to ``O(q^4)`` (derived, not fitted). It has a solitary wave only
  where ``l2 > 0``, i.e. outside ``0.1144 < omega < 0.6841`` (and the mirrored interval):
  there the branch's ``q^4`` coefficient changes sign and the regularized operator has a
  real pole (linear waves resonate with the pulse).

The travelling wave is the homoclinic orbit of the first integral
``(h_y y')^2/2 = Q(y)``, ``h = b y^k + a y`` (closed forms from
``lwa/generated/twofield.py``): the peak and ``B / V_s^(2/(k-1))`` are closed forms, the
FWHMs and the profile one-dimensional quadratures (Gauss-Legendre, cached).

Conventions as in :mod:`lwa.models.base`: lengths in D (bead-centre spacing), strain =
contact overlap / D, ``amplitude_constant = B / V_s^(2/(k-1))``.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..cell import Cell
from ..generated import twofield as gen
from . import longwave as _longwave  # noqa: F401  (the closures register first)
from .base import Model, register

__all__ = ["SplitModel", "split_wave_fwhm", "split_wave_profile"]

_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(48)


def _gauss(f, lo, hi):
    x = 0.5 * (hi - lo) * _NODES + 0.5 * (hi + lo)
    return 0.5 * (hi - lo) * float(np.sum(_WEIGHTS * f(x)))


def _peak(a, b, k):
    return float(gen.X_max(a, b, k)) ** (1.0 / (k - 1.0))


def _xi_core(rho1, a, b, k):
    """xi from the peak down to rho1 >= peak/4 (substitution rho = peak (1 - t^2))."""
    top = _peak(a, b, k)
    t1 = math.sqrt(1.0 - rho1 / top)

    def f(t):
        rho = top * (1.0 - t * t)
        return gen.h_y(rho, a, b, k) * 2.0 * top * t / np.sqrt(2.0 * gen.Q(rho, a, b, k))

    # split [0, t1] so the t -> 0 end (where Q vanishes) is resolved
    mid = 0.5 * t1
    return _gauss(f, 0.0, mid) + _gauss(f, mid, t1)


@lru_cache(maxsize=4096)
def split_wave_fwhm(a: float, b: float, k: float, power: float = 1.0) -> float:
    """FWHM (D) of ``y**power`` for the wave of ``(1 - a d^2) lambda y = (1 + b d^2) y^k``.

    Parameters
    ----------
    a, b : float
        The split (``a >= 0``, ``b > 0``).
    k : float
        Contact exponent (> 1).
    power : float
        1 for the strain, k for the contact force.

    Examples
    --------
    >>> round(split_wave_fwhm(1 / 30, 1 / 20, 1.5), 4)   # monomer, Pade split
    1.7637
    """
    if not (a >= 0 and b > 0):
        raise ValueError(f"a={a!r}, b={b!r}: the split needs a >= 0 and b > 0")
    top = _peak(a, b, k)
    return 2.0 * _xi_core(top * 2.0 ** (-1.0 / power), a, b, k)


@lru_cache(maxsize=256)
def _profile_table(a, b, k, n_tail=400):
    top = _peak(a, b, k)
    rho_core = np.linspace(top, top / 4, 200)
    xi_core = np.array([0.0] + [_xi_core(r, a, b, k) for r in rho_core[1:]])
    # tail in u = log(rho): d xi / du = h_y rho / sqrt(2 Q), smooth down to rho -> 0
    u = np.linspace(math.log(top / 4), math.log(top * 1e-12), n_tail)

    def g(uu):
        rho = np.exp(uu)
        return gen.h_y(rho, a, b, k) * rho / np.sqrt(2.0 * gen.Q(rho, a, b, k))

    xi_tail = [xi_core[-1]]
    for u0, u1 in zip(u[:-1], u[1:]):
        xi_tail.append(xi_tail[-1] + _gauss(g, u1, u0))
    xi = np.concatenate([xi_core, np.array(xi_tail[1:])])
    rho = np.concatenate([rho_core, np.exp(u[1:])])
    return xi, rho


def split_wave_profile(xi, a: float, b: float, k: float) -> np.ndarray:
    """The wave ``y(xi)`` at ``lambda = 1`` (peak at 0; 0 beyond a compact support).

    Examples
    --------
    >>> y = split_wave_profile([0.0, 0.8818], 1 / 30, 1 / 20, 1.5)
    >>> round(float(y[1] / y[0]), 3)                        # half maximum at FWHM/2
    0.5
    """
    xs, rho = _profile_table(float(a), float(b), float(k))
    x = np.abs(np.asarray(xi, dtype=float))
    out = np.interp(x, xs, np.log(rho), right=-np.inf)
    return np.exp(out)


class SplitModel(Model):
    """A two-field model ``(1 - a d^2) lambda y = (1 + b d^2) y^k`` with a(omega), b(omega).

    Parameters
    ----------
    name, description : str
    split : callable
        ``nu -> (a, b)``, ``nu = 4 m1 m2/(m1 + m2)^2``.
    condition : callable, optional
        ``nu -> value``; the model has a solitary wave where it is >= 0.
    why : str
        The reason given where ``condition`` fails.

    Examples
    --------
    >>> from lwa.models import get_model
    >>> p = get_model("pade").predict(Cell.dimer(0.1))
    >>> q = get_model("pade").predict(Cell.dimer(0.1).relabelled())      # omega = 10
    >>> round(p.fwhm_strain, 4), p == q or p.fwhm_strain == q.fwhm_strain
    (3.3921, True)
    """

    def __init__(self, name, description, split, condition=None, why="", style=None):
        self.name = name
        self.description = description
        self._split = split
        self._condition = condition
        self._why = why
        self.style = dict(style or {})

    def _nu(self, cell: Cell):
        """``nu = 4 m1 m2/(m1 + m2)^2``: commutative float operations, so both labellings
        of a cell give the same bits."""
        c = cell.reduced()
        if c.n > 2:
            return None, f"the {self.name} model is derived for two-bead cells (got {c.n} beads)"
        if not c.uniform_stiffness:
            return None, f"the {self.name} model is derived for equal contact stiffnesses"
        if c.n == 1:
            return 1.0, ""
        ma, mb = c.masses
        return 4.0 * (ma * mb) / ((ma + mb) * (ma + mb)), ""

    def split(self, cell: Cell) -> tuple[float, float]:
        """``(a, b)`` for the cell (NaN for a cell the model does not cover)."""
        nu, _ = self._nu(cell)
        if nu is None:
            return math.nan, math.nan
        a, b = self._split(nu)
        return float(a), float(b)

    def existence(self, cell: Cell) -> tuple[bool, str]:
        nu, why = self._nu(cell)
        if nu is None:
            return False, why
        if self._condition is not None:
            val = float(self._condition(nu))
            if not val >= 0:
                return False, f"{self._why} (nu={nu:.6g}: l2 = {val:.3g} < 0)"
        return True, ""

    def fwhm_strain(self, cell: Cell) -> float:
        if not self.exists(cell):
            return math.nan
        return split_wave_fwhm(*self.split(cell), cell.k, 1.0)

    def fwhm_force(self, cell: Cell) -> float:
        if not self.exists(cell):
            return math.nan
        return split_wave_fwhm(*self.split(cell), cell.k, cell.k)

    def width(self, cell: Cell) -> float:
        """Full support (D): infinite (exponential tails) for a > 0."""
        if not self.exists(cell):
            return math.nan
        a, b = self.split(cell)
        if a > 0:
            return math.inf
        xs, _ = _profile_table(a, b, cell.k)
        return 2.0 * float(xs[-1])

    def amplitude_constant(self, cell: Cell) -> float:
        if not self.exists(cell):
            return math.nan
        a, b = self.split(cell)
        return float(gen.B_over_Vs(a, b, cell.k))

    def profile(self, xi, cell: Cell, Vs: float = 1.0) -> np.ndarray:
        xi = np.asarray(xi, dtype=float)
        if not self.exists(cell):
            return np.full(xi.shape, np.nan)
        a, b = self.split(cell)
        lam = cell.k * Vs**2
        return lam ** (1.0 / (cell.k - 1.0)) * split_wave_profile(xi, a, b, cell.k)

    def extra(self, cell: Cell) -> dict:
        a, b = self.split(cell)
        nu, _ = self._nu(cell)
        return {"a": a, "b": b, "nu": math.nan if nu is None else nu}


register(
    SplitModel(
        "twofield",
        "two-field homogenization in contact strains, O(D^2), symmetric",
        lambda w: (gen.a_twofield(w), gen.b_twofield(w)),
        style={"color": "C4"},
    )
)
register(
    SplitModel(
        "pade",
        "two-field, [1/1] Pade of the acoustic branch (O(q^4)), symmetric",
        lambda w: (gen.a_pade(w), gen.b_pade(w)),
        condition=gen.condition_pade,
        why="the acoustic branch's q^4 coefficient l2 is negative: the Pade operator has a "
        "real pole and no solitary wave",
        style={"color": "C1"},
    )
)
