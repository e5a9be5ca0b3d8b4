"""Long-wavelength theory of any periodic cell of N beads (generalising eq1-eq6).

The lattice, the conventions (D the mean bead spacing, compression shares, effective
stiffness, the rescaled time) and the solve are those of :mod:`lwa.symbolic.consistency`;
the closures are those of :mod:`lwa.symbolic.pde`. The 1:1 dimer of the paper is the cell
of two beads (:func:`lwa.symbolic.derive` is its derivation in the paper's notation).

What the theory does with the labelling of the cell
---------------------------------------------------
A cyclic relabelling (another bead first) describes the same chain but puts u on
another bead. Exact statements (tests/symbolic/test_cells.py):

* ``tau`` and ``I`` (the linear dispersion, checked against the lattice's acoustic
  branch) do not depend on the labelling or the closure; G and H, hence beta and B, do.
* For N >= 3 the ansatz already leaves leftovers at ``D^(k+2)`` (the dimer's first are at
  ``D^(k+3)``) unless all beads are equal; the bead closures then carry a D^1 term
  ``u_x^(k-2) u_xx^2`` that eq4 lacks (for the trimer ``-(k-1)(m2 - m3)/(2M)``). It
  vanishes when bead 1 is a mirror centre of the chain and for the sum closure. It is
  reported in :attr:`CellDerivation.odd_terms`; the arch of eq6 solves eq4, which lacks
  it, so wherever it is not zero the closure has no arch
  (:func:`lwa.symbolic.cell_numeric.cell_prediction` says so, with the term).
* The bead-1 closure gives the same G, H, I for mirror-image labellings (u on a bead
  whose left and right neighbours are swapped); the sum closure does not (its cell is
  the N beads to the right of bead 1).
* The doubled cell ``(1, w, 1, w)`` gives exactly the dimer ``(1, w)`` (b's, G, H, I,
  tau, beta in units of the same D, amplitude law) for the corresponding closures.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import sympy as sp

from . import serial
from .consistency import (
    cell_b_and_leftovers,
    cell_symbols,
    check_order,
    compression_shares,
    effective_stiffness,
    normalise_masses,
    normalise_stiffness,
    solve_cell_consistency,
    substituted,
)
from .pde import cell_closures, check_closure, pde_series
from .series import normalise_k
from .travelling import TravellingWave, reduce_travelling_wave, wave_field

__all__ = [
    "CellDerivation",
    "ENGINE_VERSION",
    "cell_closures",
    "cell_symbols",
    "check_closure",
    "derive_cell",
    "solve_cell_consistency",
]

#: Version of the cell engine; part of the key of the disk cache (bump on any change of
#: what the engine returns).
ENGINE_VERSION = "cell-2"

_D = sp.Symbol("D", positive=True)
_t = sp.Symbol("t", positive=True)


@dataclass(frozen=True)
class CellDerivation:
    """The long-wavelength theory of one periodic cell, closure and order.

    Every expression is exact (SymPy) in the masses (and stiffnesses) as given, ``k``
    when symbolic, and the mean bead spacing ``D``. Conventions: see
    :mod:`lwa.symbolic.cell` (lengths in units of D, the mean bead spacing; time
    ``tau = t sqrt(N k K D^(k+1) / M)``; ``V_s = dx/dtau``).

    Attributes
    ----------
    masses, stiffness, k, order, closure
        Normalised inputs (``stiffness`` None for equal contacts; closure canonical:
        ``m1``, ``m2``, ``sum`` for one or two beads, ``bead1``.. ``beadN``, ``sum`` for
        more, see :func:`lwa.symbolic.pde.check_closure`).
    shares : tuple
        Compression shares c_1..c_N (``b^(i)_1 = c_1 + ... + c_(i-1)``).
    K : sympy.Expr
        Effective stiffness ``(N / sum A_j^(-1/k))^k`` (1 for equal contacts given as
        None; the common value for N equal stiffnesses).
    b : dict
        ``{i: {n: b^(i)_n}}`` for beads i = 2..N.
    leftovers : dict
        ``{n: {i: {monomial: coefficient}}}`` (see :class:`CellConsistency`).
    q : dict
        ``{n: polynomial in r2, r3, ...}``: coefficient of ``D^n`` in
        ``u_tautau / u_x^k`` (``q[0] = r2``).
    terms : dict
        The same, ``{n: {monomial: coefficient}}`` in u_x, u_xx, ...
    G, H, I : sympy.Expr or None
        Coefficients of eq4 (including ``D**2``); None for order < 4.
    odd_terms : dict
        ``terms[1]``: the D^1 term of this closure, absent from eq4. Empty for the sum
        closure, the dimer and cells whose first bead is a mirror centre; not empty for a
        bead closure whose bead's neighbours differ (for masses (1, 1, 27/100) at
        k = 3/2 the ``m1`` closure has ``-73/908 u_xx**2/sqrt(u_x)``). Where it is not
        zero the PDE is not eq4 and the closure has no arch: the fields below are those
        of eq4 without it, and must not be read as a prediction there.
    tau : sympy.Expr
        The rescaled time in t.
    beta, B_over_Vs : sympy.Expr or None
        Wavenumber of the arch (1/D) and ``B / V_s^(2/(k-1))`` (eq6), the fields of
        :func:`lwa.symbolic.travelling.reduce_travelling_wave` for these G, H, I.
    condition_beta, condition_B : sympy.Expr or None
        Must both be positive for the arch to exist (``G + H + I`` and
        ``2(G+H+I) - (k-1)(H + (4-k) I)``), and ``odd_terms`` must vanish.
    ghi_shares, share_values
        G, H, I in the share symbols ``c1..c(N-1)`` and their values (unequal
        stiffness only), from which the fields above are computed.
    """

    masses: tuple
    stiffness: tuple | None
    k: sp.Expr
    order: int
    closure: str
    shares: tuple
    K: sp.Expr
    b: dict
    leftovers: dict
    q: dict = field(repr=False)
    terms: dict = field(repr=False)
    G: sp.Expr | None = None
    H: sp.Expr | None = None
    I: sp.Expr | None = None
    odd_terms: dict = field(default_factory=dict)
    tau: sp.Expr | None = None
    beta: sp.Expr | None = None
    B_over_Vs: sp.Expr | None = None
    condition_beta: sp.Expr | None = None
    condition_B: sp.Expr | None = None
    ghi_shares: tuple | None = field(default=None, repr=False, compare=False)
    share_values: tuple = field(default=(), repr=False, compare=False)

    @property
    def N(self) -> int:
        """Number of beads in the cell."""
        return len(self.masses)

    def to_dict(self) -> dict:
        """JSON-ready record (every expression as a string ``sympy.sympify`` reads back).

        Keys: ``conventions``, ``masses``, ``stiffness`` (null for equal contacts), ``k``,
        ``order``, ``closure``, ``shares``, ``K``, ``tau``, ``b`` (``{"i": {"n": ...}}``),
        ``leftovers`` (``{"n": {"i": {monomial: coefficient}}}``), ``odd_terms``, ``G``,
        ``H``, ``I``, ``beta``, ``B_over_Vs``, ``condition_beta``, ``condition_B``.

        Examples
        --------
        >>> derive_cell([1, 1, 1], k="3/2", cache=False).to_dict()["beta"]
        'sqrt(10)/(5*D)'
        """

        def s(e):
            return None if e is None else str(e)

        return {
            "conventions": (
                "Lattice m_i w_i'' = A_i (w_{i+1}-w_i)^k - A_{i-1} (w_i-w_{i-1})^k, u = w_1; "
                "D = mean bead spacing (cell length N*D), lengths in units of D; "
                "tau = t*sqrt(N*k*K*D**(k+1)/M), M = sum of masses, "
                "K = (N/sum_j A_j**(-1/k))**k; V_s = dx/dtau; "
                "u_tautau = u_x^(k-1) u_xx + G u_x^(k-3) u_xx^3 + H u_x^(k-2) u_xx u_xxx "
                "+ I u_x^(k-1) u_4x (G, H, I include D**2); v = u_x = B cos(beta xi)**(2/(k-1))"
            ),
            "masses": [s(m) for m in self.masses],
            "stiffness": None if self.stiffness is None else [s(a) for a in self.stiffness],
            "k": s(self.k),
            "order": self.order,
            "closure": self.closure,
            "shares": [s(c) for c in self.shares],
            "K": s(self.K),
            "tau": s(self.tau),
            "b": {str(i): {str(n): s(v) for n, v in bi.items()} for i, bi in self.b.items()},
            "leftovers": {
                str(n): {str(i): {s(m): s(c) for m, c in mons.items()} for i, mons in per.items()}
                for n, per in self.leftovers.items()
            },
            "odd_terms": {s(m): s(c) for m, c in self.odd_terms.items()},
            **{
                name: s(getattr(self, name))
                for name in ("G", "H", "I", "beta", "B_over_Vs", "condition_beta", "condition_B")
            },
        }

    @cached_property
    def wave(self) -> TravellingWave | None:
        """The full travelling-wave reduction (beq8-eq6) for G, H, I (computed on first
        use: p1, p2, a, mu, eta, sigma, s and the p-forms)."""
        if self.ghi_shares is None:
            return None
        wave = reduce_travelling_wave(*self.ghi_shares, self.k, tidy=False)
        rep = dict(self.share_values)
        if not rep:
            return wave
        return TravellingWave(
            **{
                name: (getattr(wave, name).subs(rep) if name != "k" else wave.k)
                for name in TravellingWave.__dataclass_fields__
            }
        )


def _derive_cell_uncached(masses, stiffness, k, order, closure) -> CellDerivation:
    _, b, leftovers, rep = cell_b_and_leftovers(masses, stiffness, k, order)
    N = len(masses)
    q, terms, GHI, share_syms = pde_series(masses, stiffness is not None, k, order, closure)
    K = effective_stiffness(stiffness, k, N)
    M = sp.Add(*masses)
    tau = _t * sp.sqrt(N * k * K * _D ** (k + 1) / M)
    out = dict(
        masses=masses,
        stiffness=stiffness,
        k=k,
        order=order,
        closure=closure,
        shares=compression_shares(stiffness, k, N),
        K=K,
        b=b,
        leftovers=leftovers,
        q={n: substituted(e, rep) for n, e in q.items()},
        terms={n: {m: substituted(c, rep) for m, c in t.items()} for n, t in terms.items()},
        odd_terms={m: substituted(c, rep) for m, c in terms.get(1, {}).items()},
        tau=tau,
        share_values=tuple(rep.items()),
    )
    if GHI is not None:
        # the reduction is exact (rational) in the share symbols; values substituted after
        fields = {
            name: _sub_plain(wave_field(name, *GHI, k), rep)
            for name in ("beta", "B_over_Vs", "condition_beta", "condition_B")
        }
        G, H, I = (substituted(e, rep) for e in GHI)
        out.update(G=G, H=H, I=I, ghi_shares=GHI, **fields)
    return CellDerivation(**out)


serial.register(CellDerivation)  # its disk-cache entries are in the tree codec


def _sub_plain(expr, rep):
    return expr.subs(rep) if rep else expr


@lru_cache(maxsize=128)
def _derive_cell_memo(masses, stiffness, k, order, closure, use_disk):
    if not use_disk:
        return _derive_cell_uncached(masses, stiffness, k, order, closure)
    from . import cell_cache

    # the tree codec rebuilds the very same trees: a document printed from a cached
    # derivation is byte-identical to a fresh one (a pickle's may take another form)
    key = cell_cache.key(masses, stiffness, k, order, closure, ENGINE_VERSION)
    hit = cell_cache.load(key)
    if isinstance(hit, CellDerivation):
        return hit
    res = _derive_cell_uncached(masses, stiffness, k, order, closure)
    cell_cache.store(key, res)
    return res


def derive_cell(
    masses, stiffness=None, k="k", order: int = 4, closure: str = "m1", cache=None
) -> CellDerivation:
    """Derive the long-wavelength theory of a periodic cell of N beads.

    Parameters
    ----------
    masses : sequence
        m_1..m_N: numbers (floats read as the decimal they print) or SymPy expressions.
    stiffness : sequence or None, default None
        A_1..A_N (A_i between bead i and bead i+1, A_N to bead 1 of the next cell); None
        for equal contacts. Only ratios enter G, H, I and beta; ``K`` scales the time.
    k : str, number or sympy.Symbol, default "k"
        Contact exponent (> 1), or ``"k"`` for a symbolic exponent.
    order : int, default 4
        Number of coefficients b^(i)_n per bead; G, H, I need ``order >= 4``.
    closure : str, default "m1"
        ``"m1"`` (the equation of the first bead), ``"m2"`` (of the second), ``"beadI"``
        (of bead I, N >= 3) or ``"sum"`` (momentum sum over the cell); see
        :func:`lwa.symbolic.pde.check_closure`.
    cache : bool or None
        Use the disk cache (:mod:`lwa.symbolic.cell_cache`); None reads the environment
        (off when ``LWA_NO_CACHE`` is set). Results are memoised in memory either way.

    Returns
    -------
    CellDerivation

    Examples
    --------
    >>> d = derive_cell([1, 1, 1], k="3/2", cache=False)   # monomer: Nesterenko
    >>> d.G, d.H, d.I
    (-D**2/96, D**2/12, D**2/12)
    >>> d.beta
    sqrt(10)/(5*D)
    >>> d.tau
    sqrt(6)*D**(5/4)*t/2
    """
    ms = normalise_masses(masses)
    st = normalise_stiffness(stiffness, len(ms))
    kk = normalise_k(k)
    order = check_order(order)
    closure = check_closure(closure, len(ms))
    if cache is None:
        cache = not os.environ.get("LWA_NO_CACHE")
    return _derive_cell_memo(ms, st, kk, order, closure, bool(cache))
