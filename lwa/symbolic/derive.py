"""One call from the lattice to the arch: :func:`derive` and its result :class:`Derivation`."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import sympy as sp

from . import serial
from .consistency import ConsistencyResult, OrderResult, check_order, solve_consistency
from .pde import PDEResult, check_closure, reduce_pde
from .series import exact, normalise_k
from .travelling import TravellingWave, reduce_travelling_wave

__all__ = ["Derivation", "derive", "SYMBOLS"]

#: The symbols every derived expression is written in.
SYMBOLS = {
    "k": sp.Symbol("k", positive=True),
    "m1": sp.Symbol("m1", positive=True),
    "m2": sp.Symbol("m2", positive=True),
    "D": sp.Symbol("D", positive=True),
    "V_s": sp.Symbol("V_s", positive=True),
    "omega": sp.Symbol("omega", positive=True),
    "p": sp.Symbol("p"),
}


@dataclass(frozen=True)
class Derivation:
    """Everything the long-wavelength theory says for one (k, order, closure).

    All expressions are exact SymPy expressions in the symbols of :data:`SYMBOLS`
    (``k`` only when the exponent is symbolic). Lengths are in the units of D, the
    distance between neighbouring beads (u_j to w_j); time is the paper's rescaled
    ``tau = t sqrt(2 k D^(k+1) / (m1 + m2))`` (eq4) and ``V_s = dx/dtau``.

    Attributes
    ----------
    k, order, closure
        The inputs.
    b : dict
        ``{n: b_n}``, n = 1..order (beq1-beq4 and beyond).
    residuals : dict
        ``{n: {monomial: coefficient}}``: what the consistency ansatz leaves over at
        order ``D^(k+n)`` (coefficients of ``D^(k+n)`` in ``m2 S R1 - m1 R2``). Empty
        orders are omitted. Nonzero at ``n = 3`` whenever ``m1 != m2``.
    pde : PDEResult or None
        The reduced PDE (needs order >= 4 for G, H, I).
    G, H, I : sympy.Expr
        Coefficients of eq4 (beq5-beq7 for the ``m1`` closure).
    tau : sympy.Expr
        The rescaled time ``tau = t sqrt(2 k D^(k+1) / (m1 + m2))`` of eq4, in t.
    wave : TravellingWave or None
        The travelling-wave reduction (beq8-eq6).
    beta_omega : sympy.Expr
        beta in terms of ``omega = m2/m1``, k and D.
    """

    k: sp.Expr
    order: int
    closure: str
    b: dict
    residuals: dict
    consistency: ConsistencyResult = field(repr=False)
    pde: PDEResult | None = field(repr=False)
    G: sp.Expr | None = None
    H: sp.Expr | None = None
    I: sp.Expr | None = None
    tau: sp.Expr | None = None
    wave: TravellingWave | None = field(default=None, repr=False)
    beta_omega: sp.Expr | None = None

    def quantities(self) -> dict:
        """``{name: expression}`` of what ``lwa coeffs`` prints, in its order: b1..bN and
        tau, then (order >= 4) G, H, I, p1, p2, a, mu, eta, sigma, s, beta, B, beta_omega."""
        out: dict = {f"b{n}": e for n, e in self.b.items()}
        out["tau"] = self.tau
        if self.wave is not None:
            w = self.wave
            out.update(G=self.G, H=self.H, I=self.I)
            for name in ("p1", "p2", "a", "mu", "eta", "sigma", "s", "beta", "B"):
                out[name] = getattr(w, name)
            out["beta_omega"] = self.beta_omega
        return out

    @cached_property
    def printed(self) -> dict:
        """The printed forms of :meth:`quantities` and of the leftovers (JSON-ready).

        ``{"k": str(k), "order": N, "closure": c, "str": {name: str(e)},
        "latex": {name: [latex of the name, latex of e]}, "residuals": [[n, str(monomial),
        str(coefficient), latex(monomial), latex(coefficient)], ...]}``: what ``lwa coeffs``
        prints, stored with the derivation in the disk cache so that a later
        ``lwa coeffs`` prints it without SymPy.
        """
        q = self.quantities()
        return {
            "k": str(self.k),
            "order": self.order,
            "closure": self.closure,
            "str": {n: str(e) for n, e in q.items()},
            "latex": {n: [sp.latex(sp.Symbol(n)), sp.latex(e)] for n, e in q.items()},
            "residuals": [
                [n, str(m), str(c), sp.latex(m), sp.latex(c)]
                for n, left in self.residuals.items()
                for m, c in left.items()
            ],
        }

    def beta_curve(self, r2_max: float = 10.0, n: int = 2001):
        """beta of this derivation on the paper's Fig. beta_fig1 axes (R1 = 1, R2 =
        omega^(1/3), equal densities, D = R1 + R2): ``(omega^(1/3), beta)`` as arrays
        (numeric k only; NaN where no arch)."""
        import numpy as np

        if self.beta_omega is None or not self.k.is_number:
            raise ValueError(
                f"k={self.k}: beta(omega) needs a numeric k and order >= 4 (got order {self.order})"
            )
        f = sp.lambdify((SYMBOLS["omega"], SYMBOLS["D"]), self.beta_omega, "numpy")
        x = np.linspace(0.0, r2_max, n)
        with np.errstate(invalid="ignore", divide="ignore"):
            y = np.asarray(f(x**3 + 0j, 1.0 + x), dtype=complex)
        beta = np.where(np.abs(y.imag) <= 1e-12 * np.abs(y.real), y.real, np.nan)
        return x, beta

    def plot(self, ax=None, inset: bool = True, r2_max: float = 10.0):
        """Fig. beta_fig1 for this derivation (:func:`lwa.plots.theory.draw_beta`).

        Returns the :class:`~lwa.plots.theory.BetaFigureData` drawn.
        """
        from ..plots.theory import BetaFigureData, draw_beta

        x, beta = self.beta_curve(r2_max)
        data = BetaFigureData(x, {(str(self.k), self.closure): beta})
        return draw_beta(data, ax=ax, inset=inset, r2_max=r2_max)

    def subs(self, **values) -> dict:
        """The main quantities with numbers (or expressions) substituted.

        Parameters
        ----------
        **values
            Any of ``m1``, ``m2``, ``D``, ``V_s`` (and ``k`` if symbolic).

        Returns
        -------
        dict
            ``{name: expression}`` for b1..bN, G, H, I, p1, p2, beta, B.
        """
        for n, v in values.items():
            if n not in SYMBOLS or n in ("omega", "p"):
                raise ValueError(f"{n}={v!r}: can substitute m1, m2, D, V_s (and k)")
            if isinstance(v, (int, float)) and not v > 0:
                raise ValueError(f"{n}={v!r}: must be > 0")
        rep = {SYMBOLS[n]: exact(v, n) for n, v in values.items()}
        out = {f"b{n}": sp.simplify(e.subs(rep)) for n, e in self.b.items()}
        if self.wave is not None:
            for name in ("G", "H", "I"):
                out[name] = sp.simplify(getattr(self, name).subs(rep))
            for name in ("p1", "p2", "beta", "B"):
                out[name] = sp.simplify(getattr(self.wave, name).subs(rep))
        return out


# the disk cache stores these (lwa.symbolic.serial encodes them by name)
serial.register(Derivation, ConsistencyResult, OrderResult, PDEResult, TravellingWave)


@lru_cache(maxsize=128)
def _derive_cached(k: sp.Expr, order: int, closure: str, use_disk: bool) -> Derivation:
    # the disk cache stores expression trees node by node (lwa.symbolic.serial), not
    # pickles: an unpickled expression can print in another, equal form (1 - 3*p/2 for
    # -(3*p - 2)/2), which would make the printed documents depend on the cache's state
    if not use_disk:
        return _derive_fresh(k, order, closure)
    from . import cell_cache

    digest = cell_cache.derive_key(str(k), order, closure)
    d = cell_cache.load(digest)
    if isinstance(d, Derivation) and (d.k, d.order, d.closure) == (k, order, closure):
        return d
    d = _derive_fresh(k, order, closure)
    cell_cache.store(digest, d, printed=d.printed)
    return d


def _derive_fresh(k: sp.Expr, order: int, closure: str) -> Derivation:
    """Derive (k, order, closure): the two-bead cell (m1, m2) in the paper's notation."""
    cons = solve_consistency(k, order)
    residuals = cons.leftovers
    S = SYMBOLS
    tau = sp.Symbol("t", positive=True) * sp.sqrt(2 * k * S["D"] ** (k + 1) / (S["m1"] + S["m2"]))
    if order < 4:
        return Derivation(k, order, closure, dict(cons.b), residuals, cons, None, tau=tau)
    pde = reduce_pde(cons, closure)
    wave = reduce_travelling_wave(pde.G, pde.H, pde.I, k)
    return Derivation(
        k,
        order,
        closure,
        dict(cons.b),
        residuals,
        cons,
        pde,
        G=pde.G,
        H=pde.H,
        I=pde.I,
        tau=tau,
        wave=wave,
        beta_omega=_beta_omega(wave.beta, (pde.G, pde.H, pde.I)),
    )


def _degree_zero(expr: sp.Expr) -> bool:
    """Whether ``expr`` (a rational function of m1, m2 and other symbols) is homogeneous
    of degree 0 in (m1, m2) (zero is)."""
    from sympy.polys.polyutils import _sort_gens

    gens = _sort_gens(expr.free_symbols | {SYMBOLS["m1"], SYMBOLS["m2"]})
    v = sp.QQ.frac_field(*gens).field.from_expr(expr)
    if not v:  # zero (G at k = 2) is homogeneous of every degree
        return True
    at = [gens.index(SYMBOLS["m1"]), gens.index(SYMBOLS["m2"])]
    degrees = [{sum(m[i] for i in at) for m in f.monoms()} for f in (v.numer, v.denom)]
    return len(degrees[0]) == len(degrees[1]) == 1 and degrees[0] == degrees[1]


def _beta_omega(beta: sp.Expr, ghi) -> sp.Expr:
    """beta in terms of ``omega = m2/m1``: with G, H, I homogeneous of degree 0 in the
    masses (so is beta) it is beta at ``m1 = 1, m2 = omega``, factored."""
    S = SYMBOLS
    if not all(_degree_zero(e) for e in ghi):  # pragma: no cover - b_n are of degree 0
        raise RuntimeError("G, H, I are not homogeneous of degree 0 in the masses")
    return sp.factor(beta.subs(S["m2"], S["omega"] * S["m1"]).subs(S["m1"], 1))


def derive(k="k", order: int = 4, closure: str = "m1", cache=None) -> Derivation:
    """Derive the long-wavelength theory of the 1:1 dimer for contact exponent k.

    The dimer is the cell of two beads of masses m1, m2 (:func:`lwa.symbolic.derive_cell`
    solves the same lattice); this is its derivation written in the paper's notation
    (eq1-eq6, beq1-beq9a).

    Parameters
    ----------
    k : str, number or sympy.Symbol, default "k"
        Contact exponent (> 1) or ``"k"`` for a symbolic exponent; floats are read as
        the decimal they print as, strings as a number literal (``"3/2"``).
    order : int, default 4
        Number of consistency coefficients b_1..b_N; G, H, I need ``order >= 4``.
    closure : {"m1", "m2", "sum"}, default "m1"
        Equation of motion the PDE is read from; ``"m1"`` reproduces the paper.
    cache : bool or None
        Read and write the disk cache (:mod:`lwa.symbolic.cell_cache`, keyed by k, order,
        closure and the versions of the engine, the package and SymPy); None reads the
        environment (off when ``LWA_NO_CACHE`` is set). A cached derivation is the same
        expression trees as a fresh one (:mod:`lwa.symbolic.serial`).

    Returns
    -------
    Derivation
        Memoised per ``(k, order, closure, cache)`` in the process.

    Examples
    --------
    >>> d = derive("3/2")
    >>> d.b[4]
    m1*(m1**2 - m1*m2 + m2**2)/(3*(m1 + m2)**3)
    >>> d.beta_omega
    sqrt(6)*(omega + 1)/(2*D*sqrt(4*omega**2 - 4*omega + 15))
    """
    if cache is None:
        cache = not os.environ.get("LWA_NO_CACHE")
    return _derive_cached(
        normalise_k(k), check_order(order), check_closure(closure, 2), bool(cache)
    )
