"""Numbers from the cell theory: beta, widths, FWHMs and the amplitude law of any cell.

Same conventions as :mod:`lwa.theory` (the 1:1 dimer), generalised as in
:mod:`lwa.symbolic.cell`:

* lengths in units of **D, the mean bead spacing** (cell length / N), so widths are in
  beads; ``beta`` in 1/D;
* ``V_s = dx/dtau`` with ``tau = t sqrt(N k K D^(k+1) / M)``, ``M`` the cell mass and
  ``K = (N / sum_j A_j^(-1/k))^k`` the effective stiffness; a physical speed is
  ``c = V_s * speed_factor`` with ``speed_factor = sqrt(N k K D^(k+1) / M)`` (SI when the
  masses are in kg, the stiffnesses in N/m^k and D in m);
* the arch is ``v = u_x = B cos^(2/(k-1))(beta xi)`` (eq6), full support ``pi / beta``;
  the contact force is ``K (D v)^k`` on every contact at leading order, so its FWHM uses
  the exponent ``2k/(k-1)``; ``amplitude_constant = B / V_s^(2/(k-1))`` (D-independent).

The exact engine runs with the masses exact (floats read as their printed decimal) and
unequal stiffnesses as the symbols of the compression shares, which are then given their
values at 30 digits: one symbolic solve serves every stiffness of a cell.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import mpmath
import sympy as sp

from .consistency import check_order, normalise_masses, normalise_stiffness
from .pde import check_closure, closure_bead, pde_series
from .series import normalise_k
from .travelling import _G, _H, _I, _reduce_generic

__all__ = ["CellPrediction", "cell_prediction"]

_DPS = 30


@dataclass(frozen=True)
class CellPrediction:
    """What the long-wave theory predicts for one cell (numbers, units in the fields).

    Attributes
    ----------
    N, k, closure, order
        Cell size, contact exponent (float), canonical closure and order.
    exists : bool
        Whether the arch of eq6 exists: the closure has no D^1 term (``odd_term`` zero),
        ``G + H + I > 0`` and B finite and positive.
    reason : str
        Empty when it exists, else the condition that failed.
    beta : float or None
        Wavenumber in 1/D (D the mean bead spacing).
    width : float or None
        ``pi / beta``, in D (beads).
    fwhm_strain, fwhm_force : float or None
        FWHM of the strain arch and of the contact force ``(D v)^k``, in D.
    amplitude_constant : float or None
        ``B / V_s^(2/(k-1))`` (B a strain, V_s in the rescaled time).
    G, H, I : float
        Coefficients of eq4 in units of D^2.
    odd_term : float
        Largest absolute coefficient (units of D) of the D^1 term this closure adds to
        eq4; 0 for the sum closure, the dimer and cells mirror-symmetric about bead 1.
        Where it is not 0 there is no arch (``exists`` False).
    shares : tuple of float
        Compression shares c_i (sum N).
    K : float
        Effective stiffness (units of the stiffnesses; 1 for equal contacts as None).
    speed_factor_per_D : float
        ``sqrt(N k K / M)``; multiply by ``D^((k+1)/2)`` for ``dx/dt`` per unit ``V_s``.
    """

    N: int
    k: float
    closure: str
    order: int
    exists: bool
    reason: str
    beta: float | None
    width: float | None
    fwhm_strain: float | None
    fwhm_force: float | None
    amplitude_constant: float | None
    G: float
    H: float
    I: float
    odd_term: float
    shares: tuple
    K: float
    speed_factor_per_D: float

    def as_dict(self) -> dict:
        """JSON-ready dict (the keys of the fields)."""
        return {name: getattr(self, name) for name in self.__dataclass_fields__}


def _fwhm_factor(power: float) -> float:
    # the same half-maximum of cos^power as lwa.theory._fwhm_factor (tests tie the two)
    return 2.0 * float(mpmath.acos(mpmath.mpf(2) ** (-1 / mpmath.mpf(power))))


#: An odd coefficient below this (in units of D, at the 30 digits of the evaluation) is
#: zero: the cell's exact odd terms are rational in the masses and stiffness shares.
ODD_ZERO = mpmath.mpf(10) ** (5 - _DPS)


def _no_arch(closure, odd_terms, cb, cB) -> str:
    """Why the arch of eq6 does not exist ('' when it does).

    The arch solves eq4, whose D-expansion has no D^1 term: where a closure carries one
    (``odd_terms``, a cell whose first bead's neighbours differ) the PDE is not eq4 and
    the arch does not solve it, so there is no arch. Otherwise the arch exists where
    ``G + H + I > 0`` (beta real) and ``2(G+H+I) - (k-1)(H + (4-k) I) > 0`` (B finite and
    positive)."""
    big = {m: c for m, c in odd_terms.items() if abs(c) > ODD_ZERO}
    if big:
        terms = " + ".join(f"({float(c):.6g} D) {m}" for m, c in big.items())
        bead = closure_bead(closure) + 1
        return (
            f"the PDE of bead {bead}'s equation has the D^1 term {terms} that eq4 lacks "
            f"(bead {bead}'s neighbours differ), so the arch of eq6 does not solve it"
        )
    if not cb > 0:
        return f"G + H + I = {float(cb):.6g} D^2 <= 0, so beta is not real"
    if not cB > 0:
        return (
            f"2(G+H+I) - (k-1)(H + (4-k) I) = {float(cB):.6g} D^2 <= 0, so B is not "
            "finite and positive"
        )
    return ""


@lru_cache(maxsize=64)
def _wave_functions(k):
    w = _reduce_generic(k)
    args = (_G, _H, _I)
    return {
        name: sp.lambdify(args, getattr(w, name), "mpmath")
        for name in ("B_over_Vs", "condition_beta", "condition_B")
    }


def cell_prediction(
    masses, stiffness=None, k=1.5, closure: str = "m1", order: int = 4
) -> CellPrediction:
    """Predicted pulse of the long-wave theory for one periodic cell.

    Parameters
    ----------
    masses : sequence of float
        Bead masses m_1..m_N of the cell (any unit; only ratios enter beta).
    stiffness : sequence of float or None
        Contact stiffnesses A_1..A_N (A_i between bead i and bead i+1, A_N to bead 1 of
        the next cell); None for equal contacts.
    k : float or str, default 1.5
        Contact exponent (> 1), read exactly (1.5 -> 3/2).
    closure : str, default "m1"
        ``m1``, ``m2``, ``beadI`` (N >= 3) or ``sum``, see
        :func:`lwa.symbolic.pde.check_closure`.
    order : int, default 4
        Order of the consistency solve (>= 4).

    Returns
    -------
    CellPrediction

    Examples
    --------
    >>> p = cell_prediction([1, 1, 1])            # monomer, Hertz
    >>> round(p.beta, 12), round(p.width, 6)      # sqrt(10)/5 per D; 5 pi/sqrt(10) beads
    (0.632455532034, 4.967294)
    >>> p = cell_prediction([1, 1, 0.5], closure="sum")
    >>> round(p.width, 4), round(p.fwhm_force, 4)
    (5.707, 1.713)
    """
    ms = normalise_masses(masses)
    N = len(ms)
    st = normalise_stiffness(stiffness, N)
    kk = normalise_k(k)
    if not kk.is_number:
        raise ValueError(f"k={k!r}: cell_prediction needs a numeric exponent")
    order = check_order(order)
    if order < 4:
        raise ValueError(f"order={order!r}: G, H, I need order >= 4")
    canon = check_closure(closure, N)
    q, terms, GHI, share_syms = pde_series(ms, st is not None, kk, order, canon)
    with mpmath.workdps(_DPS):
        kf = mpmath.mpf(kk.p) / kk.q
        if st is None:
            shares = [mpmath.mpf(1)] * N
            K = mpmath.mpf(1) if stiffness is None else mpmath.mpf(sp.N(stiffness[0], _DPS))
        else:
            a = [mpmath.mpf(sp.N(x, _DPS)) ** (-1 / kf) for x in st]
            shares = [N * ai / sum(a) for ai in a]
            K = (N / sum(a)) ** kf
        rep = {s: sp.Float(str(v), _DPS) for s, v in zip(share_syms, shares)}
        rep[sp.Symbol("D", positive=True)] = 1

        def num(e):
            return mpmath.mpf(sp.N(sp.sympify(e, strict=True).subs(rep), _DPS))

        G, H, I = (num(e) for e in GHI)
        odd_terms = {m: num(c) for m, c in terms.get(1, {}).items()}
        odd = max((abs(c) for c in odd_terms.values()), default=mpmath.mpf(0))
        f = _wave_functions(kk)
        cb = G + H + I
        cB = f["condition_B"](G, H, I)
        reason = _no_arch(canon, odd_terms, cb, cB)
        exists = not reason
        beta = width = fs = ff = amp = None
        if exists:
            b = (kf - 1) / (2 * mpmath.sqrt(cb))
            beta = float(b)
            width = float(mpmath.pi / b)
            fs = _fwhm_factor(2 / (kf - 1)) / beta
            ff = _fwhm_factor(2 * kf / (kf - 1)) / beta
            amp = float(mpmath.re(f["B_over_Vs"](G, H, I)))
        M = sum(mpmath.mpf(sp.N(m, _DPS)) for m in ms)
        speed = mpmath.sqrt(N * kf * K / M)
        return CellPrediction(
            N=N,
            k=float(kf),
            closure=canon,
            order=order,
            exists=exists,
            reason=reason,
            beta=beta,
            width=width,
            fwhm_strain=fs,
            fwhm_force=ff,
            amplitude_constant=amp,
            G=float(G),
            H=float(H),
            I=float(I),
            odd_term=float(odd),
            shares=tuple(float(c) for c in shares),
            K=float(K),
            speed_factor_per_D=float(speed),
        )
