"""Nonlocal one-branch models of the 1:1 dimer pulse, and the regime rule that joins them.

A travelling wave of strain ``y(xi)`` (``xi`` in D, lattice speed c) is sought as the
solution of the nonlocal equation

    lambda y^(q) = L(q) F^(q),   F = max(y, 0)^k,   lambda = M_bar c^2 = k V_s^2,

``^`` the Fourier transform in ``xi``, ``M_bar`` the mean mass and ``L(q) = M_bar
w(q)^2 / q^2`` (``L(0) = 1``) the squared phase speed of one branch of the *linear*
dimer of unit stiffness,

    w^2 = S -+ sqrt(S^2 - 4 sin^2(q) / (m1 m2)),   S = 1/m1 + 1/m2

(q per D; ``-`` acoustic, ``+`` optical). A one-field model has to say which branch
carries each wavenumber:

* ``folded``: the acoustic branch at every q. The light bead is slaved to its heavy
  neighbours (no antiphase motion of its own); as omega -> 0 this is the monomer of
  spacing 2 D (twice the monomer's width).
* ``extended``: the acoustic branch where ``cos q > 0`` and the optical branch where
  ``cos q < 0`` (the extended zone): at the monomer this is the exact tent kernel
  ``(sin(q/2)/(q/2))^2``, so the model is exact there for every k.

Both are solved by the Petviashvili iteration at ``lambda = 1`` on a periodic grid
(64 D, 1024 points) and scaled by ``y ~ lambda^(1/(k-1))``; the symbols depend on the
masses through ``1/m1 + 1/m2`` and ``m1 m2`` only, so both labellings give the same
numbers (the model is evaluated at ``eps = light/heavy``,
:func:`lwa.models.exact.light_over_heavy`).

**Regime rule** (registered model ``branch``; stated, not fitted):

1. Where the chain has a localized travelling wave (the exact solver of
   :mod:`lwa.models.exact` converges, residual below
   :data:`lwa.models.exact.DIMER_TOLERANCE`: the monomer and the anti-resonances), the
   pulse is that wave.
2. Elsewhere the folded branch applies where its own assumption holds: the light bead,
   loaded at the folded wave's peak strain ``B`` by its two contacts, has a linear period
   ``2 pi / sqrt(2 k B^(k-1) / m_light)`` shorter than the wave's duration (strain FWHM
   over c), i.e. :func:`slaving_ratio` ``< 1``. The light bead then follows the heavy
   beads adiabatically. Otherwise (``>= 1``) the light bead has its own dynamics on the
   pulse's time scale and the extended zone applies. The ratio is scale free (it
   depends on omega and k only); it crosses 1 at omega ~ 0.50 (k = 3/2), ~ 0.62 (k = 2),
   ~ 0.82 (k = 5/2), in the band where the chain's pulse radiates.

**Radiation** (``decay_per_100``, the fraction of the peak strain lost per 100 beads):
0 in the exact regime (a travelling wave does not radiate); in the folded regime the
tangent-chain theory of :mod:`lwa.exact.radiation` (the pulse as the exact wave of a
bracketing anti-resonance, all of which lie in the folded regime, perturbed by the light
bead's change of mass; second order in that change); None in the extended regime, where
the light bead is not slaved and no anti-resonance anchors an expansion, and where
:func:`lwa.exact.radiation.radiation_rate` has no prediction.

``extra`` keys: ``regime`` (``"exact"``, ``"folded"``, ``"extended"``),
``slaving_ratio``, ``decay_per_100`` (fraction per 100 beads, or None),
``radiation_anchor`` (the anti-resonance light/heavy ratio expanded about, or None) and
``radiation_tail`` (the tail amplitude of
:meth:`lwa.exact.radiation.TailResponse.tail_amplitude`, or None).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..cell import Cell
from .base import CachedModel, _load_builtins, register

# the built-in models before this one register first (registry order = table order)
_load_builtins()

__all__ = ["branch_symbol", "branch_wave", "slaving_ratio", "BranchModel", "KINDS"]

#: The one-branch reductions (see the module docstring).
KINDS = ("folded", "extended")

_LENGTH, _N = 64.0, 1024


def branch_symbol(q, eps: float, kind: str) -> np.ndarray:
    """``L(q) = M_bar w(q)^2 / q^2`` of the dimer (masses 1 and ``eps``), ``L(0) = 1``.

    Parameters
    ----------
    q : array_like
        Wavenumbers (1/D).
    eps : float
        The other mass (0 < eps <= 1; the first is 1).
    kind : {"folded", "extended"}
        Which branch carries each q (module docstring).

    Examples
    --------
    >>> import numpy as np
    >>> q = np.array([0.5, 2.0, 3.0])
    >>> np.allclose(branch_symbol(q, 1.0, "extended"), (np.sin(q / 2) / (q / 2)) ** 2)
    True
    """
    if kind not in KINDS:
        raise ValueError(f"kind={kind!r} is not allowed; use one of {', '.join(KINDS)}")
    q = np.asarray(q, dtype=float)
    s = 1.0 + 1.0 / eps
    disc = np.sqrt(np.maximum(s * s - 4.0 * np.sin(q) ** 2 / eps, 0.0))
    # s - disc in the rationalized form (no cancellation at small q)
    acoustic = 4.0 * np.sin(q) ** 2 / eps / (s + disc)
    w2 = acoustic if kind == "folded" else np.where(np.cos(q) >= 0, acoustic, s + disc)
    qq = np.where(q == 0, 1.0, q)
    return np.where(q == 0, 1.0, 0.5 * (1.0 + eps) * w2 / qq**2)


def _fwhm(x, y):
    """FWHM of the trigonometric interpolant (16x spectral upsampling, linear between)."""
    n, up = x.size, 16
    Y = np.fft.fft(np.fft.ifftshift(y))
    Z = np.zeros(n * up, complex)
    Z[: n // 2], Z[-n // 2 :] = Y[: n // 2], Y[-n // 2 :]
    yy = np.fft.fftshift(np.fft.ifft(Z).real) * up
    xx = (np.arange(n * up) - n * up // 2) * (x[1] - x[0]) / up
    i = int(np.argmax(yy))
    peak = float(yy[i])

    def side(step):
        j = i
        while yy[j] > peak / 2:
            j += step
        a, b = yy[j - step], yy[j]
        return xx[j - step] + (a - peak / 2) / (a - b) * (xx[j] - xx[j - step])

    return float(side(1) - side(-1)), peak


@lru_cache(maxsize=4096)
def branch_wave(k: float, eps: float, kind: str) -> dict:
    """The wave of one branch model at ``lambda = 1`` (``k V_s^2 = 1``).

    Returns
    -------
    dict
        ``x``, ``y`` (grid in D, strain, peak near x = 0), ``peak``, ``fwhm_strain``,
        ``fwhm_force``, ``amplitude_constant`` (``B k^(1/(k-1))``), ``iterations``,
        ``change`` (last relative update of the iteration).

    Examples
    --------
    >>> w = branch_wave(1.5, 1.0, "extended")     # the monomer's exact wave
    >>> round(w["fwhm_strain"], 4), round(w["amplitude_constant"], 4)
    (1.7257, 3.3466)
    """
    h = _LENGTH / _N
    x = (np.arange(_N) - _N // 2) * h
    q = 2 * np.pi * np.fft.fftfreq(_N, d=h)
    K = branch_symbol(q, eps, kind)
    gamma = k / (k - 1.0)
    y = 1.5 * np.exp(-(x**2) / 4.0)
    change, it = math.inf, 0
    for it in range(1, 3001):  # noqa: B007
        T = np.fft.ifft(K * np.fft.fft(np.maximum(y, 0.0) ** k)).real
        new = (np.dot(y, y) / np.dot(y, T)) ** gamma * T
        change = float(np.max(np.abs(new - y)) / np.max(new))
        y = new
        if change < 1e-11:
            break
    fs, peak = _fwhm(x, y)
    ff, _ = _fwhm(x, np.maximum(y, 0.0) ** k)
    return {
        "x": x,
        "y": y,
        "peak": peak,
        "fwhm_strain": fs,
        "fwhm_force": ff,
        "amplitude_constant": peak * k ** (1.0 / (k - 1.0)),
        "iterations": it,
        "change": change,
    }


def slaving_ratio(k: float, eps: float) -> float:
    """Light bead's linear period at the folded wave's peak load over the wave's duration.

    ``(2 pi / sqrt(2 k B^(k-1) / eps)) / (FWHM / c)`` for the folded wave at
    ``lambda = 1`` (``c^2 = 2/(1 + eps)``); scale free. Below 1 the light bead follows
    its heavy neighbours adiabatically (the folded branch's assumption).

    Examples
    --------
    >>> slaving_ratio(1.5, 0.4) < 1 < slaving_ratio(1.5, 0.9)
    True
    """
    w = branch_wave(float(k), float(eps), "folded")
    c = math.sqrt(2.0 / (1.0 + eps))
    period = 2 * math.pi / math.sqrt(2 * k * w["peak"] ** (k - 1) / eps)
    return float(period / (w["fwhm_strain"] / c))


#: Every how many ratios (in order of eps) :meth:`BranchModel.curve` solves the wave.
CURVE_STRIDE = 4


def _regime_wave(k: float, eps: float) -> tuple[str, dict]:
    kind = "folded" if slaving_ratio(k, eps) < 1.0 else "extended"
    return kind, branch_wave(k, eps, kind)


def _curve_values(k: float, eps: tuple, quantity: str) -> dict:
    """``{eps: quantity}`` on increasing ``eps``: solved at every CURVE_STRIDE-th point,
    the last one, and every point between two solved ones of different regimes;
    interpolated linearly in eps between solved points of one regime."""
    n = len(eps)
    nodes = sorted(set(range(0, n, CURVE_STRIDE)) | {n - 1})
    solved = {i: _regime_wave(k, eps[i]) for i in nodes}
    vals = {}
    for a, b in zip(nodes, nodes[1:]):
        (ra, wa), (rb, wb) = solved[a], solved[b]
        for i in range(a + 1, b):
            if ra == rb:
                t = (eps[i] - eps[a]) / (eps[b] - eps[a])
                vals[eps[i]] = (1 - t) * wa[quantity] + t * wb[quantity]
            else:
                vals[eps[i]] = _regime_wave(k, eps[i])[1][quantity]
    for i, (_, w) in solved.items():
        vals[eps[i]] = w[quantity]
    return vals


@register
class BranchModel(CachedModel):
    """The exact wave where one exists, else the folded or extended branch by the slaving rule.

    See the module docstring for the equation, the branches and the rule.

    Examples
    --------
    >>> from lwa.cell import Cell
    >>> from lwa.models import get_model
    >>> p = get_model("branch").predict(Cell((1.0, 0.1), 1.5))
    >>> p.extra["regime"], round(p.fwhm_strain, 3)
    ('folded', 3.237)
    >>> p.fwhm_strain == get_model("branch").predict(Cell((1.0, 10.0), 1.5)).fwhm_strain
    True
    """

    name = "branch"
    description = "exact wave where it exists, else the folded/extended acoustic branch"
    style = {"color": "tab:olive", "linestyle": "-"}

    def _get(self, cell: Cell):
        from .exact import _predict, dimer_scope, light_over_heavy

        c, why = dimer_scope(cell, "the branch model")
        if c is None:
            return None, why
        k = float(c.k)
        masses = tuple(float(m) for m in c.masses)
        ex = _predict(k, masses)
        if ex["exists"]:
            rho = math.nan if len(masses) == 1 else slaving_ratio(k, light_over_heavy(masses))
            return {"regime": "exact", "slaving_ratio": rho, **ex}, ""
        eps = light_over_heavy(masses)
        rho = slaving_ratio(k, eps)
        regime = "folded" if rho < 1.0 else "extended"
        return {"regime": regime, "slaving_ratio": rho, **branch_wave(k, eps, regime)}, ""

    def profile(self, xi, cell: Cell, Vs: float = 1.0) -> np.ndarray:
        """Strain ``v(xi)`` of the pulse of rescaled speed ``Vs`` (peak at 0, D units)."""
        xi = np.asarray(xi, dtype=float)
        p, _ = self._get(cell)
        if p is None:
            return np.full(xi.shape, np.nan)
        if p["regime"] == "exact":
            return p["wave"].profile_at(xi, Vs)
        k = float(cell.k)
        i = int(np.argmax(p["y"]))
        base = np.interp(xi + p["x"][i], p["x"], p["y"], 0.0, 0.0)
        return base * (k * float(Vs) ** 2) ** (1.0 / (k - 1.0))

    def curve(self, quantity: str, omega, k: float) -> np.ndarray:
        """The branch regimes on a grid of omega (the exact regime at omega = 1 only).

        The exact dimer waves sit at isolated ratios that a plot grid does not hit;
        solving the dimer problem at every grid point to find that out would cost ~1 s
        each, so the curve shows the folded/extended regimes and the monomer. A plot grid
        is solved at every :data:`CURVE_STRIDE`-th ratio (in order of eps) and wherever
        the regime changes between two of those; in between, within one regime, the
        quantity is interpolated linearly in eps (measured on the 400-point grid of
        ``lwa compare``'s figures at k = 3/2: within 9.2e-5 relative of the solved values).
        """
        omega = np.asarray(omega, dtype=float)
        flat = omega.ravel()
        out = np.full(flat.shape, np.nan)
        if quantity not in ("fwhm_strain", "fwhm_force", "amplitude_constant"):
            return out.reshape(omega.shape)
        k = float(k)
        mono = flat == 1.0
        if mono.any():
            out[mono] = getattr(self.predict(Cell.monomer(k)), quantity)
        eps_of = np.round(np.minimum(flat, 1.0 / flat), 12)  # omega and 1/omega: one solve
        eps = np.unique(eps_of[~mono])
        if eps.size:
            vals = _curve_values(k, tuple(eps), quantity)
            for i in np.nonzero(~mono)[0]:
                out[i] = vals[float(eps_of[i])]
        return out.reshape(omega.shape)

    def extra(self, cell: Cell) -> dict:
        p, _ = self._get(cell)
        if p is None:
            return {}
        rho = p["slaving_ratio"]
        out = {
            "regime": p["regime"],
            "slaving_ratio": None if not math.isfinite(rho) else float(rho),
            "decay_per_100": None,
            "radiation_anchor": None,
            "radiation_tail": None,
        }
        if p["regime"] == "exact":
            out["decay_per_100"] = 0.0
        elif p["regime"] == "folded":
            from ..exact.radiation import radiation_rate
            from .exact import light_over_heavy

            r = radiation_rate(float(cell.k), light_over_heavy(cell.reduced().masses))
            if r.anchor is not None:
                out["decay_per_100"] = r.decay_per_100
                out["radiation_anchor"] = r.anchor.epsilon
                out["radiation_tail"] = r.tail_amplitude
        return out
