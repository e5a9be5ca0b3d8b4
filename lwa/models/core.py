"""The dimer pulse to first order about the nearest exact wave, as a registered model.

The model ``core`` is :func:`lwa.exact.pulse_core.first_order_pulse`: at light/heavy
ratio ``eps`` of the 1:1 dimer it takes the anchor, the exact travelling wave nearest in
``eps`` among the located anti-resonances (:func:`lwa.exact.radiation.antiresonance_epsilons`)
and the monomer (``eps = 1``), and corrects its strain FWHM and amplitude constant to
first order in ``d = eps - eps_n``, from the travelling-wave equations linearized about
the anchor with the radiation condition (nothing ahead of the pulse, the tangent
chain's free ramp behind it; :mod:`lwa.exact.pulse_core`):

    FWHM(eps) = FWHM_n + d dFWHM/deps,    B/V_s^p (eps) = (B/V_s^p)_n + d d(B/V_s^p)/deps.

At an anti-resonance and at the monomer ``d = 0`` and the model is the exact wave. Both
labellings give the same numbers (it is evaluated at
:func:`lwa.models.exact.light_over_heavy`). The rule (the nearest anchor) is stated, not
fitted; no number of the chain enters.

**Radiation** (``decay_per_100``, the fraction of the peak strain lost per 100 beads):
:func:`lwa.exact.pulse_core.core_decay` about the same anchor. The tail the first order
leaves behind carries the energy of its velocities (the tangent chain's,
:func:`lwa.exact.radiation.tail_response`, about the monomer
:func:`lwa.exact.radiation_monomer.monomer_tail_response`; the ramp's slope is its
``-(v_H - v_L)``: ``C_n d^2`` in the exponent) and the contact energy of the overlap it
keeps at the pulse's rear edge (``|d|^(k+1)``, :func:`lwa.exact.pulse_core.overlap_exponent`):

    decay_per_100 = 1 - exp(-C_n d^2 - 50 P_sigma |d|^(k+1) / ((k+1) E)),

0 at ``d = 0``. (About the monomer at k = 3/2 the first term nearly vanishes and the
second is the whole prediction; docs/pulse_models.md has the table against the chain.)

**Profile**: the anchor's exact profile (as the ``exact`` model gives it) stretched in
``xi`` by ``FWHM / FWHM_n`` and scaled to the predicted peak ``(B/V_s^p) V_s^p``: a shape
with the model's FWHM and amplitude, not the first-order profile itself (whose ramp
behind grows without bound). ``fwhm_force`` is not predicted (NaN).

Cost: the anchors of k = 3/2, 2, 5/2 and their coefficients are a generated table
(:data:`lwa.exact.pulse_core.TABLE_FILE`), so a ratio is a formula. Other k: the
anti-resonances are located on first use (minutes, disk-cached), each anchor is one
least-squares solve (~0.5-4 s), and the anchor's tangent chain (5-40 s) is integrated
only at ``d != 0``; all disk-cached. The model covers the exact solver's k range
(:data:`lwa.models.exact.K_RANGE`).

``extra`` keys: ``anchor`` (the anchor's light/heavy ratio), ``d``, ``other_anchor``
(the nearest anchor on the other side, or None), ``below_located`` (True where ``eps``
lies below the smallest located anti-resonance: a nearer, unlocated one may lie below),
``decay_per_100``, ``decay_first_order`` and ``decay_overlap`` (its two terms alone),
``dfwhm`` and ``damplitude`` (the derivatives per unit ``eps``).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..cell import Cell
from .base import CachedModel, _load_builtins, register

# the built-in models before this one register first (registry order = table order)
_load_builtins()

__all__ = ["CoreModel"]


@lru_cache(maxsize=256)
def _predict(k: float, eps: float) -> dict:
    from ..exact.pulse_core import _anchors, _decay, core_coefficients, first_order_pulse
    from ..exact.radiation import NotLocated
    from .exact import K_RANGE

    if not K_RANGE[0] <= k <= K_RANGE[1]:
        return {
            "exists": False,
            "reason": f"the core model covers {K_RANGE[0]:g} <= k <= {K_RANGE[1]:g} (the "
            f"exact solver's range; got k = {k:g})",
        }
    try:
        p = first_order_pulse(k, eps)
    except NotLocated as exc:
        return {"exists": False, "reason": f"the core model has no anchor: {exc}"}
    c = core_coefficients(k, p.anchor)
    located = [] if eps == 1.0 else [a for a in _anchors(k) if a < 1.0]
    r = _decay(p)
    return {
        "exists": True,
        "reason": "",
        "fwhm_strain": p.fwhm_strain,
        "amplitude_constant": p.amplitude_constant,
        "anchor": p.anchor,
        "fwhm_anchor": c.fwhm_strain,
        "extra": {
            "anchor": p.anchor,
            "d": p.d,
            "other_anchor": p.other,
            "below_located": bool(located) and eps < min(located),
            "decay_per_100": r.decay_per_100,
            "decay_first_order": r.first_order,
            "decay_overlap": r.overlap,
            "dfwhm": c.dfwhm,
            "damplitude": c.damplitude,
        },
    }


@register
class CoreModel(CachedModel):
    """First order in the mass ratio about the nearest exact wave (module docstring).

    Examples
    --------
    >>> from lwa.cell import Cell
    >>> from lwa.models import get_model
    >>> p = get_model("core").predict(Cell((1.0, 0.4), 1.5))
    >>> round(p.extra["anchor"], 6), round(p.fwhm_strain, 2)
    (0.342846, 3.39)
    >>> p.fwhm_strain == get_model("core").predict(Cell((1.0, 2.5), 1.5)).fwhm_strain
    True
    """

    name = "core"
    description = "first order in the mass ratio about the nearest exact wave"
    style = {"color": "tab:cyan", "linestyle": "-."}

    def _get(self, cell: Cell):
        from .exact import dimer_scope, light_over_heavy

        c, why = dimer_scope(cell, "the core model")
        if c is None:
            return None, why
        masses = tuple(float(m) for m in c.masses)
        eps = 1.0 if len(masses) == 1 else light_over_heavy(masses)
        p = _predict(float(c.k), eps)
        return (p, "") if p["exists"] else (None, p["reason"])

    def profile(self, xi, cell: Cell, Vs: float = 1.0) -> np.ndarray:
        """Strain ``v(xi)`` at rescaled speed ``Vs`` (peak at 0, D units): the anchor's
        exact profile stretched to the predicted FWHM and scaled to the predicted peak."""
        from .base import get_model

        xi = np.asarray(xi, dtype=float)
        p, _ = self._get(cell)
        if p is None:
            return np.full(xi.shape, np.nan)
        k = float(cell.k)
        a = p["anchor"]
        anchor = Cell.monomer(k) if a == 1.0 else Cell((1.0, a), k)
        stretch = p["fwhm_strain"] / p["fwhm_anchor"]
        shape = get_model("exact").profile(xi / stretch, anchor, 1.0)
        peak = float(np.max(get_model("exact").profile(np.array([0.0]), anchor, 1.0)))
        return shape / peak * p["amplitude_constant"] * float(Vs) ** (2.0 / (k - 1.0))

    def extra(self, cell: Cell) -> dict:
        p, _ = self._get(cell)
        return {} if p is None else dict(p["extra"])
