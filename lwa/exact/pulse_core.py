"""The dimer pulse's core to first order in the distance from an exact wave.

Theory
------
At an anti-resonance ``eps_n`` (light/heavy) the 1:1 dimer carries the exact travelling
wave of :mod:`lwa.exact.dimer` (lattice speed ``c = 1``, strain ``s_a`` on the contacts
(n, n+1) with n even, the heavy bead first, ``s_b(xi) = s_a(-xi)`` on the others, ``xi``
in D, ``xi > 0`` ahead of the peak). At light mass ``eps = eps_n + d`` the steady
(co-moving) profiles are ``s_a + d w_a``, ``s_b + d w_b`` to first order, with ``w``
the solution of the travelling-wave equations of :mod:`lwa.exact.dimer` linearized
about the exact wave at the same speed, forced by the change of ``mu = 1/eps``:

    w_a'' - [F'(s_b(xi-1)) w_b(xi-1) - (1+mu) F'(s_a) w_a + mu F'(s_b(xi+1)) w_b(xi+1)]
        = -(1/eps_n^2) (F(s_b(xi+1)) - F(s_a)),
    w_b'' - [mu F'(s_a(xi-1)) w_a(xi-1) - (1+mu) F'(s_b) w_b + F'(s_a(xi+1)) w_a(xi+1)]
        = -(1/eps_n^2) (F(s_a(xi-1)) - F(s_b)),

``F(s) = max(s, 0)^k``. A localized solution does not exist (the localized family
exists only at ``eps_n``): outside the core ``F' = 0`` and ``w'' = 0``, so ``w`` is
linear there. The **radiation condition** chooses the solution: nothing ahead of the
pulse (``w = 0`` for ``xi >= XI_AHEAD``), a free linear ramp behind it (the strain of
beads that keep constant velocities: the nanopteron's tail). The slope of ``w_a``
behind is then ``-(v_H - v_L)`` of the time-domain tangent chain of
:mod:`lwa.exact.radiation` (the tail velocities per unit ``d``; checked: within 0.2 %
at eps_1..eps_4 of k = 2 and 5/2, and 1.5 % at eps_1 of k = 3/2). The remaining
freedom is the wave's shift (its translation mode, which changes neither the FWHM nor
the peak) and the values of ``w`` at the back edge of the domain, where no equation
holds; the minimum-norm solution is taken.

The chain's measured FWHM is the mean of the two kinds of contact, and its amplitude the
mean peak strain over both (:mod:`lwa.measure.pulse`), so the prediction is

    FWHM(eps) = FWHM_n + d (FWHM_a' + FWHM_b') / 2,
    B/V_s^p (eps) = [B_n + d (B_a' + B_b') / 2] (2k / (1 + eps))^(1/(k-1)),

``'`` the derivative along ``w``, ``V_s = c / sqrt(2k/(1 + eps))`` at ``c = 1`` (tau of
eq4). The monomer (``eps = 1``) is an anchor as well: there the kind-mean derivative
vanishes (the chain at ``omega`` and ``1/omega`` is the same), so its first order is
its exact wave.

Radiation
---------
Behind the pulse the first-order profile is the tail the pulse leaves (:func:`core_decay`).
Its beads keep constant velocities (the ramp: the tangent chain's ``d v_H``, ``d v_L``,
energy ``d^2 e_2`` per cell, ``C_n d^2`` in the decay exponent, as in
:mod:`lwa.exact.radiation`), and its contacts keep the overlap ``d w_c`` they have where
the wave's strain ends. The linear equations give such a contact no force (``F'(0) = 0``
for k > 1), so at first order the overlap costs nothing; in the chain a contact with
``d w_c > 0`` holds ``(d w_c)^(k+1)/(k+1)``, which stays in the tail (the light bead
rattles between its neighbours with it). Per cell, ``sigma = sign(d)``,

    e = d^2 e_2 + |d|^(k+1) P_sigma,  P_sigma = sum_{c=a,b} max(sigma w_c(xi_r), 0)^(k+1)/(k+1),

    decay_per_100 = 1 - exp(-C_n d^2 - 50 P_sigma |d|^(k+1) / ((k+1) E)),

``E`` the anchor's energy (the fraction of the amplitude lost per cell is
``e / ((k+1) E)``, as for ``C_n``). The overlap term is of order ``|d|^(k+1)`` and not
analytic in ``d``: which contact overlaps depends on the sign of ``d``. ``xi_r``, the rear
edge, is where the anchor's strain of that kind falls to :data:`REAR` = 1e-3 of its peak
(the second order's cut-off in :mod:`lwa.exact.radiation`, not adjusted). This read-out
was chosen after another had been compared with the chain: the crossover, where the
wave's strain equals ``|d w_c|``, misses near the monomer at k = 3/2 by -67 ... -88 %
(docs/pulse_models.md, "The tail's overlap", has both and the cut-off's effect). What it
leaves out: where the tail's ramp is steep (near the smaller
anti-resonances), the overlap changes along the ramp within a D, so the edge's position
matters, and the contact's force acting on the tail in the crossover (where the wave's
strain is comparable to ``d w``) is not followed (docs/pulse_models.md measures both).

**Rule** (:func:`first_order_pulse`; stated before any comparison with the chain): the
anchor is the exact wave nearest in light/heavy ratio among the located anti-resonances
(:func:`lwa.exact.radiation.antiresonance_epsilons`) and the monomer.

Numerics: fourth-order finite differences with step :data:`STEP` = 1/16 D (the shifts by
1 D are 16 points) on ``[XI_BEHIND, XI_AHEAD]``, the exact wave from its trigonometric
interpolant, least squares of minimum norm (singular values below 1e-10 of the largest
dropped). ~1-5 s per anchor on a loaded 2-core machine, cached per (k, anchor).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field, fields
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..validate import check_k, check_positive

__all__ = [
    "CoreCoefficients",
    "CoreDecay",
    "CoreResponse",
    "FirstOrderPulse",
    "core_coefficients",
    "core_decay",
    "overlap_exponent",
    "core_response",
    "tail_coefficient",
    "first_order_pulse",
    "nearest_anchor",
    "residual_equations",
    "STEP",
]

#: Grid step (D) of the first-order problem, and its ends behind and ahead of the peak.
STEP = 1.0 / 16.0
XI_BEHIND = -19.0
XI_AHEAD = 7.0
#: Largest residual of the exact wave accepted as an anchor (the scale of
#: :data:`lwa.models.exact.DIMER_TOLERANCE`).
WAVE_TOLERANCE = 1e-6
#: Half-width (D) of the window where the core's peak is sought (the exact waves' peaks
#: lie within 1 D of the origin).
CORE = 3.0
#: Step of the central differences of FWHM and peak along the first-order profile, and
#: the relative cut-off of the least-squares solve's singular values.
DH = 1e-4
RCOND = 1e-10
#: The pulse's rear edge, where the tail's overlap is read: the anchor's strain of one
#: kind of contact at ``REAR`` times its peak, behind the peak (the cut-off ``TAU`` of
#: the second order in :mod:`lwa.exact.radiation`, where the wave's contact force ends).
REAR = 1e-3
_D2 = ((-2, -1.0 / 12), (-1, 4.0 / 3), (0, -5.0 / 2), (1, 4.0 / 3), (2, -1.0 / 12))


@dataclass(frozen=True)
class CoreResponse:
    """First-order response of the pulse's core about one exact wave.

    Attributes
    ----------
    k, epsilon : float
        Contact exponent and the anchor's light/heavy ratio (an anti-resonance, or 1).
    fwhm_strain, amplitude_constant : float
        The anchor's strain FWHM (D, mean of the two kinds of contact) and ``B/V_s^p``.
    dfwhm, damplitude : float
        Their derivatives with respect to the light/heavy ratio along the first-order
        profile (per unit ``eps``).
    dfwhm_kinds : tuple of float
        ``dFWHM/deps`` of the contacts ``a`` (heavy bead first) and ``b``.
    tail_slope : float
        Slope (per D, per unit ``d``) of ``w_a`` behind the pulse: ``-(v_H - v_L)`` of
        the tangent chain.
    residual : float
        Max norm of the linear equations' residual at the solution.
    rear_w_a, rear_w_b : float
        ``w_a`` and ``w_b`` (per unit ``d``) at the pulse's rear edge: going back from
        the peak, where the anchor's strain of that kind falls to :data:`REAR` times its
        peak (linear interpolation); the overlap the tail keeps (:func:`overlap_exponent`).
    energy : float
        Energy ``E`` of the anchor's wave at lattice speed 1 (unit stiffness, heavy mass
        1; :func:`lwa.exact.radiation.wave_energy`).
    xi, w_a, w_b : ndarray
        The grid (D) and the first-order profiles (per unit ``d``).
    """

    k: float
    epsilon: float
    fwhm_strain: float
    amplitude_constant: float
    dfwhm: float
    damplitude: float
    dfwhm_kinds: tuple
    tail_slope: float
    residual: float
    rear_w_a: float
    rear_w_b: float
    energy: float
    xi: np.ndarray = field(repr=False)
    w_a: np.ndarray = field(repr=False)
    w_b: np.ndarray = field(repr=False)


def _anchor_wave(k, eps):
    """The anchor's exact wave (c = 1): the monomer's at ``eps = 1``, else the dimer's,
    which must be an anti-resonance (its residual below :data:`WAVE_TOLERANCE`)."""
    if eps == 1.0:
        from .monomer import monomer_wave

        return monomer_wave(k, convergence=False)
    from .dimer import dimer_wave

    w = dimer_wave(k, eps)
    if not w.residual < WAVE_TOLERANCE:
        raise ValueError(
            f"epsilon={eps!r} is not an anti-resonance of k={k:g}: the exact solver's "
            f"residual is {w.residual:.3g} (> {WAVE_TOLERANCE:g}); use "
            "lwa.exact.radiation.antiresonance_tails"
        )
    return w


def _anchor_profiles(k, eps, ext):
    """``s_a`` on ``ext`` of the exact wave at ``eps`` (c = 1; ``eps = 1`` the monomer)."""
    from .monomer import trig_interpolant

    w = _anchor_wave(k, eps)
    if eps == 1.0:
        return np.maximum(w.profile(ext), 0.0)
    f = trig_interpolant(np.asarray(w.strain), float(w.xi[1] - w.xi[0]))
    return np.maximum(f(ext)[0], 0.0)


def _grid(h=STEP):
    m = int(round(1.0 / h))
    lo, hi = int(round(XI_BEHIND / h)), int(round(XI_AHEAD / h))
    pad = m + 2
    # ahead, one more D: the equations whose second difference reaches the last unknowns
    # (they tie w smoothly to 0 ahead) have their advanced terms inside the grid
    ext = np.arange(lo - pad, hi + pad + m + 1) * h
    return ext, m, pad, hi - lo + 1


def residual_equations(k, eps, sa, sb, h=STEP):
    """The travelling-wave equations of the two kinds of contact (``c = 1``) on a grid.

    ``sa, sb``: the strains on the extended grid of :func:`_grid` (spacing ``h``, 1 D =
    ``1/h`` points). Returns the residuals ``(R_a, R_b)`` on the points whose stencils lie
    inside that grid: ``R_a = s_a'' - [F(s_b(xi-1)) - (1+mu) F(s_a) + mu F(s_b(xi+1))]``
    (fourth-order differences), ``R_b`` likewise (module docstring).
    """
    m = int(round(1.0 / h))
    mu = 1.0 / eps
    Fa, Fb = np.maximum(sa, 0.0) ** k, np.maximum(sb, 0.0) ** k
    r = np.arange(m + 2, sa.size - m - 2)

    def d2(s):
        return sum(c * s[r + o] for o, c in _D2) / h**2

    Ra = d2(sa) - (Fb[r - m] - (1 + mu) * Fa[r] + mu * Fb[r + m])
    Rb = d2(sb) - (mu * Fa[r - m] - (1 + mu) * Fb[r] + Fa[r + m])
    return Ra, Rb


def _linear_system(k, eps, sa, sb, h, m, pad, n):
    """Jacobian (rows: equations of both kinds on the extended grid; columns: ``w_a, w_b``
    on the unknowns' grid, ``w = 0`` ahead) and right-hand side ``-dR/deps``."""
    mu = 1.0 / eps
    size = sa.size
    Fa, Fb = sa**k, sb**k
    Pa, Pb = k * sa ** (k - 1), k * sb ** (k - 1)
    rows = np.arange(m + 2, size - m - 2)
    # the back edge: no equation whose stencil reaches behind the unknowns (free ramp)
    rows = rows[rows - m - 2 >= pad]
    col = np.full(size, -1)
    col[pad : pad + n] = np.arange(n)
    J = np.zeros((2 * rows.size, 2 * n))
    for i, r in enumerate(rows):
        for o, c in _D2:
            j = col[r + o]
            if j >= 0:
                J[2 * i, j] += c / h**2
                J[2 * i + 1, n + j] += c / h**2
        for rr, kind, coef, row in (
            (r - m, 1, Pb[r - m], 2 * i),
            (r, 0, -(1 + mu) * Pa[r], 2 * i),
            (r + m, 1, mu * Pb[r + m], 2 * i),
            (r - m, 0, mu * Pa[r - m], 2 * i + 1),
            (r, 1, -(1 + mu) * Pb[r], 2 * i + 1),
            (r + m, 0, Pa[r + m], 2 * i + 1),
        ):
            j = col[rr]
            if j >= 0:
                J[row, kind * n + j] -= coef
    dRa = (Fb[rows + m] - Fa[rows]) / eps**2
    dRb = (Fa[rows - m] - Fb[rows]) / eps**2
    rhs = -np.ravel(np.column_stack([dRa, dRb]))
    return J, rhs


def _measures(k, eps, x, y):
    """Peak strain and strain FWHM of the core (cubic spline; the maximum within
    :data:`CORE` D of the origin, the half-maximum crossings nearest to it by brentq:
    the ramp behind the pulse is not the pulse)."""
    from scipy.interpolate import CubicSpline
    from scipy.optimize import brentq, minimize_scalar

    cs = CubicSpline(x, y)
    i = int(np.argmax(np.where(np.abs(x) <= CORE, y, -np.inf)))
    h = x[1] - x[0]
    r = minimize_scalar(
        lambda t: -cs(t), bounds=(x[i] - h, x[i] + h), method="bounded", options={"xatol": 1e-12}
    )
    B = float(-r.fun)
    lo, hi = i, i
    while y[lo] >= B / 2:
        lo -= 1
    while y[hi] >= B / 2:
        hi += 1
    xl = brentq(lambda t: cs(t) - B / 2, x[lo], x[lo + 1], xtol=1e-13)
    xr = brentq(lambda t: cs(t) - B / 2, x[hi - 1], x[hi], xtol=1e-13)
    return B, float(xr - xl)


def _rear_value(x, s, w, rear=REAR):
    """``w`` where ``s`` falls to ``rear`` (:data:`REAR`) of its peak (the maximum within
    :data:`CORE` D of 0), going back from the peak; linear interpolation on the grid."""
    i = int(np.argmax(np.where(np.abs(x) <= CORE, s, -np.inf)))
    lim = rear * s[i]
    j = i
    while j > 0 and s[j] > lim:
        j -= 1
    if s[j] > lim:  # no tabulated anchor comes near: their edges lie 1.9-4.9 D behind
        raise ValueError(
            f"the anchor's strain stays above rear={rear!r} of its peak down to "
            f"xi = {x[0]:g} D, the grid's back end (XI_BEHIND); give a larger rear"
        )
    t = (lim - s[j]) / (s[j + 1] - s[j])
    return float(w[j] + t * (w[j + 1] - w[j]))


def _rear_profiles(k: float, eps: float) -> tuple:
    """The first-order problem's grid ``xi`` and, for the contacts ``a`` and ``b``, the
    anchor's strain on it and the first-order profile: ``(xi, ((s_a, w_a), (s_b, w_b)))``."""
    ext, m, pad, n = _grid()
    r = core_response(k, eps)
    sa = _anchor_profiles(k, eps, ext)[pad : pad + n]
    sb = _anchor_profiles(k, eps, -ext)[pad : pad + n]
    return r.xi, ((sa, r.w_a), (sb, r.w_b))


def _rear_values(k: float, eps: float, rear: float) -> tuple:
    """``(w_a, w_b)`` at the rear edge of cut-off ``rear`` (the docs' sensitivity table)."""
    xi, kinds = _rear_profiles(k, eps)
    return tuple(_rear_value(xi, s, w, rear) for s, w in kinds)


def _anchor_energy(k, eps):
    """Energy of the anchor's exact wave at lattice speed 1 (as the tangent chains')."""
    from .radiation import wave_energy

    w = _anchor_wave(k, eps)
    return wave_energy(k, eps, np.asarray(w.xi, float), np.asarray(w.strain, float))


@lru_cache(maxsize=32)
def _core_response(k: float, eps: float) -> CoreResponse:
    h = STEP
    ext, m, pad, n = _grid(h)
    sa = _anchor_profiles(k, eps, ext)
    sb = _anchor_profiles(k, eps, -ext)
    J, rhs = _linear_system(k, eps, sa, sb, h, m, pad, n)
    w, *_ = np.linalg.lstsq(J, rhs, rcond=RCOND)
    res = float(np.max(np.abs(J @ w - rhs)))
    xi = ext[pad : pad + n]
    wa, wb = w[:n], w[n:]
    dh = DH
    B0, F0, dB, dF = [], [], [], []
    for s, ww in ((sa, wa), (sb, wb)):
        s = s[pad : pad + n]
        b0, f0 = _measures(k, eps, xi, s)
        bp, fp = _measures(k, eps, xi, s + dh * ww)
        bm, fm = _measures(k, eps, xi, s - dh * ww)
        (
            B0.append(b0),
            F0.append(f0),
            dB.append((bp - bm) / (2 * dh)),
            dF.append((fp - fm) / (2 * dh)),
        )
    g = 2 * k / (1 + eps)
    p = 1 / (k - 1)
    B, dBm = float(np.mean(B0)), float(np.mean(dB))
    back = (xi > XI_BEHIND + 5) & (xi < XI_BEHIND + 11)
    slope = float(np.polyfit(xi[back], wa[back], 1)[0])
    return CoreResponse(
        k=k,
        epsilon=eps,
        fwhm_strain=float(np.mean(F0)),
        amplitude_constant=B * g**p,
        dfwhm=float(np.mean(dF)),
        damplitude=dBm * g**p - B * p * g**p / (1 + eps),
        dfwhm_kinds=(float(dF[0]), float(dF[1])),
        tail_slope=slope,
        residual=res,
        rear_w_a=_rear_value(xi, sa[pad : pad + n], wa),
        rear_w_b=_rear_value(xi, sb[pad : pad + n], wb),
        energy=_anchor_energy(k, eps),
        xi=xi,
        w_a=wa,
        w_b=wb,
    )


def core_response(k: float, epsilon: float) -> CoreResponse:
    """The first-order response of the pulse's core about the exact wave at ``epsilon``.

    Parameters
    ----------
    k : float
        Contact exponent (> 1).
    epsilon : float
        Light/heavy ratio of the anchor: an anti-resonance (the exact dimer solver's
        residual below :data:`WAVE_TOLERANCE`, else ValueError) or 1 (the monomer).

    Returns
    -------
    CoreResponse
        The anchor's strain FWHM (D) and ``B/V_s^p``, their derivatives with respect to
        the light/heavy ratio, the tail's slope and the first-order profiles (module
        docstring; radiation condition: nothing ahead, a free ramp behind).

    Examples
    --------
    >>> from lwa.exact.radiation import antiresonance_tails
    >>> r = core_response(2.0, antiresonance_tails(2.0)[0].epsilon)  # eps_1 of k = 2
    >>> round(r.dfwhm, 2), round(r.tail_slope, 3)
    (2.7, -0.507)
    """
    k = check_k(k)
    eps = check_positive(epsilon, "epsilon", "an anti-resonant light/heavy ratio, or 1")
    if eps > 1.0:
        raise ValueError(f"epsilon={epsilon!r} is not allowed: give light/heavy <= 1")
    return _core_response(k, eps)


#: Version of the first-order problem (its numerics); part of the disk-cache key.
CORE_VERSION = 3


@dataclass(frozen=True)
class CoreCoefficients:
    """The numbers of :class:`CoreResponse` that :func:`first_order_pulse` uses (no
    arrays), disk-cached by :func:`core_coefficients`.

    Attributes
    ----------
    k, epsilon, fwhm_strain, amplitude_constant, dfwhm, damplitude, tail_slope, residual
        As in :class:`CoreResponse` (FWHM in D, ``B/V_s^p`` in the rescaled time of eq4,
        derivatives per unit light/heavy ratio).
    rear_w_a, rear_w_b, energy : float
        As in :class:`CoreResponse`: the first-order profiles at the rear edge (per unit
        ``d``) and the anchor's energy (lattice units), for :func:`overlap_exponent`.
    tail_coefficient : float
        ``C_n`` of the anchor's tangent chain (:mod:`lwa.exact.radiation`; about the
        monomer :mod:`lwa.exact.radiation_monomer`): the tail's velocities' term of the
        decay, ``exp(-C_n d^2)`` of :func:`core_decay`'s. The same tail as this first
        order's ramp (its slope is the chain's ``-(v_H - v_L)``). In the generated
        table; NaN in a solved entry (the tangent chain costs 5-40 s and is not needed
        at ``d = 0``): :func:`tail_coefficient`.
    """

    k: float
    epsilon: float
    fwhm_strain: float
    amplitude_constant: float
    dfwhm: float
    damplitude: float
    tail_slope: float
    residual: float
    rear_w_a: float
    rear_w_b: float
    energy: float
    tail_coefficient: float


#: The generated table of :func:`core_coefficients` at the anchors of :data:`TABLE_KS`
#: (written by ``python -m lwa.exact.pulse_core``; do not edit; read when its versions
#: are the current ones, tests/exact/test_pulse_core.py recomputes one entry).
TABLE_FILE = Path(__file__).with_name("pulse_core_table.json")
TABLE_KS = (1.5, 2.0, 2.5)


def _versions() -> dict:
    from .dimer import SOLVER_VERSION
    from .radiation import COUNT, RESPONSE_VERSION

    return {
        "core": CORE_VERSION,
        "dimer": SOLVER_VERSION,
        "count": COUNT,
        "response": RESPONSE_VERSION,
        "grid": [STEP, XI_BEHIND, XI_AHEAD, CORE, WAVE_TOLERANCE, DH, RCOND, REAR],
    }


@lru_cache(maxsize=1)
def _table() -> dict:
    """``{(k, eps): CoreCoefficients}`` of :data:`TABLE_FILE` ({} if absent or stale)."""
    from .radiation import read_table

    def build(data):
        return {(e["k"], e["epsilon"]): CoreCoefficients(**e) for e in data["anchors"]}

    return read_table(TABLE_FILE, _versions(), build)


def _anchors(k: float) -> list:
    """The located anti-resonances of ``k`` and the monomer, increasing (NotLocated where
    the search fails)."""
    from .radiation import antiresonance_epsilons

    return sorted(set(antiresonance_epsilons(k)) | {1.0})


def write_table(path=None, ks=TABLE_KS) -> Path:
    """Solve every anchor of ``ks`` (the located anti-resonances and the monomer) and
    write the table (default :data:`TABLE_FILE`); ~5-20 s per k."""
    path = TABLE_FILE if path is None else Path(path)
    rows = [asdict(_solve_coefficients(float(k), e)) for k in ks for e in _anchors(float(k))]
    data = {
        "generated_by": "python -m lwa.exact.pulse_core (do not edit)",
        "versions": _versions(),
        "anchors": rows,
    }
    path.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    _table.cache_clear()
    _coefficients_memo.cache_clear()
    return path


def _tail_coefficient(k: float, eps: float) -> float:
    if eps == 1.0:
        from .radiation_monomer import monomer_tail_response

        return float(monomer_tail_response(k).coefficient)
    from .radiation import anchor_tail

    return float(anchor_tail(k, eps).coefficient)


def _solve_coefficients(k: float, eps: float, tail: bool = True) -> CoreCoefficients:
    """:func:`core_response`'s fields of :class:`CoreCoefficients`, and the tail's C_n."""
    r = core_response(k, eps)
    shared = {f.name: getattr(r, f.name) for f in fields(CoreCoefficients) if hasattr(r, f.name)}
    return CoreCoefficients(
        **shared, tail_coefficient=_tail_coefficient(k, eps) if tail else math.nan
    )


def _check_anchor(k, epsilon):
    k = check_k(k)
    eps = check_positive(epsilon, "epsilon", "an anti-resonant light/heavy ratio, or 1")
    if eps > 1.0:
        raise ValueError(f"epsilon={epsilon!r} is not allowed: give light/heavy <= 1")
    return k, eps


def core_coefficients(k: float, epsilon: float) -> CoreCoefficients:
    """:func:`core_response`'s scalars at the anchor ``epsilon``: from the generated
    table (:data:`TABLE_FILE`, the anchors of k = 3/2, 2, 5/2), else solved (~0.5-4 s
    per anchor on a loaded 2-core machine; ``tail_coefficient`` NaN there, see
    :func:`tail_coefficient`) and disk-cached.

    Examples
    --------
    >>> c = core_coefficients(2.0, 1.0)  # the monomer: the kinds' derivatives cancel
    >>> abs(c.dfwhm) < 1e-4, round(c.fwhm_strain, 3)
    (True, 1.442)
    """
    return _coefficients_memo(*_check_anchor(k, epsilon))


@lru_cache(maxsize=64)
def _coefficients_memo(k, eps):  # checked by core_coefficients
    from .radiation import _cached

    hit = _table().get((k, eps))
    if hit is not None:
        return hit
    key = f"pulse core k={k!r} eps={eps!r} versions={_versions()!r}"
    return _cached(
        key, lambda: _solve_coefficients(k, eps, tail=False), lambda e: CoreCoefficients(**e)
    )


def tail_coefficient(k: float, epsilon: float) -> float:
    """``C_n`` of the tangent chain about the anchor ``epsilon`` (an anti-resonance, or 1:
    the monomer): the generated table's, else :func:`lwa.exact.radiation.anchor_tail`'s
    or :func:`lwa.exact.radiation_monomer.monomer_tail_response`'s (5-40 s cold,
    disk-cached)."""
    k, eps = _check_anchor(k, epsilon)
    c = core_coefficients(k, eps)
    return c.tail_coefficient if math.isfinite(c.tail_coefficient) else _tail_coefficient(k, eps)


@dataclass(frozen=True)
class FirstOrderPulse:
    """The first-order prediction of the pulse at one mass ratio.

    Attributes
    ----------
    k, epsilon : float
        Contact exponent and the light/heavy ratio asked about.
    anchor : float
        The exact wave expanded about (nearest located anti-resonance, or 1).
    other : float or None
        The nearest anchor on the other side of ``epsilon`` (None where there is none:
        at the monomer, or below the smallest located anti-resonance).
    d : float
        ``epsilon - anchor``.
    fwhm_strain, amplitude_constant : float
        ``FWHM_n + d dFWHM/deps`` (D) and ``(B/V_s^p)_n + d d(B/V_s^p)/deps``.
    """

    k: float
    epsilon: float
    anchor: float
    other: float | None
    d: float
    fwhm_strain: float
    amplitude_constant: float


def nearest_anchor(k: float, omega: float) -> tuple[float, float | None]:
    """The anchor of the first order at a mass ratio, and the nearest on its other side.

    The rule of the module docstring: the exact wave nearest in light/heavy ratio among
    the located anti-resonances (:func:`lwa.exact.radiation.antiresonance_epsilons`:
    tabulated for k = 3/2, 2, 5/2, else located first, minutes) and the monomer. Nothing
    about the anchor is solved here (:func:`first_order_pulse` does).

    Parameters
    ----------
    k : float
        Contact exponent (> 1).
    omega : float
        Mass ratio of the 1:1 dimer; ``min(omega, 1/omega)`` is used.

    Returns
    -------
    (float, float or None)
        The anchor's light/heavy ratio (1 for the monomer) and the nearest located anchor
        on the other side of ``min(omega, 1/omega)`` (None if there is none).

    Examples
    --------
    >>> a, other = nearest_anchor(1.5, 0.9)  # the monomer, then eps_1 below
    >>> a, round(other, 6)
    (1.0, 0.342846)
    >>> nearest_anchor(1.5, 1.0)
    (1.0, None)
    """
    k = check_k(k)
    w = check_positive(omega, "omega", "a mass ratio > 0")
    eps = 1.0 / max(w, 1.0 / w)
    from .radiation import NotLocated

    try:
        anchors = [1.0] if eps == 1.0 else _anchors(k)  # the monomer is its own anchor
    except NotLocated as exc:
        raise NotLocated(
            f"{exc}; without them the first order exists only at the monomer (omega = 1)"
        ) from None
    near = min(anchors, key=lambda a: abs(a - eps))
    side = [a for a in anchors if (a - eps) * (near - eps) < 0]
    other = min(side, key=lambda a: abs(a - eps)) if side else None
    return near, other


def first_order_pulse(k: float, omega: float) -> FirstOrderPulse:
    """Strain FWHM and amplitude constant of the dimer's pulse to first order, about the
    anchor of :func:`nearest_anchor` (its coefficients: :func:`core_coefficients`).

    Parameters
    ----------
    k : float
        Contact exponent (> 1).
    omega : float
        Mass ratio of the 1:1 dimer; ``min(omega, 1/omega)`` is used.

    Returns
    -------
    FirstOrderPulse
    """

    k = check_k(k)
    w = check_positive(omega, "omega", "a mass ratio > 0")
    eps = 1.0 / max(w, 1.0 / w)
    near, other = nearest_anchor(k, eps)
    r = core_coefficients(k, near)
    d = eps - near
    return FirstOrderPulse(
        k=k,
        epsilon=eps,
        anchor=near,
        other=other,
        d=d,
        fwhm_strain=r.fwhm_strain + d * r.dfwhm,
        amplitude_constant=r.amplitude_constant + d * r.damplitude,
    )


def overlap_exponent(c: CoreCoefficients, d: float) -> float:
    """The tail's overlap term of the decay exponent, ``50 P |d|^(k+1) / ((k+1) E)``.

    ``P = sum_c max(sign(d) w_c(xi_r), 0)^(k+1) / (k+1)`` over the two contacts of a
    cell (``rear_w_a``, ``rear_w_b`` of ``c``): the contact energy of the overlap
    ``d w_c`` the first order leaves at the rear edge (module docstring, "Radiation").

    Parameters
    ----------
    c : CoreCoefficients
        The anchor's coefficients.
    d : float
        ``eps - eps_n``.

    Returns
    -------
    float
        The exponent (0 at ``d = 0``).
    """
    k = c.k
    e = sum(max(d * w, 0.0) ** (k + 1) for w in (c.rear_w_a, c.rear_w_b)) / (k + 1)
    return 50.0 * e / ((k + 1) * c.energy)  # e = |d|^(k+1) P_sigma per cell


@dataclass(frozen=True)
class CoreDecay:
    """The predicted radiation of the pulse at one mass ratio (fractions of the peak
    strain lost per 100 beads).

    Attributes
    ----------
    k, epsilon, anchor, d : float
        As in :class:`FirstOrderPulse`.
    first_order : float
        ``1 - exp(-C_n d^2)``: the tail's velocities alone.
    overlap : float
        ``1 - exp(-overlap_exponent)``: the tail's overlap alone.
    decay_per_100 : float
        ``1 - exp(-C_n d^2 - overlap_exponent)``: both (the model ``core``'s).
    """

    k: float
    epsilon: float
    anchor: float
    d: float
    first_order: float
    overlap: float
    decay_per_100: float


def core_decay(k: float, omega: float) -> CoreDecay:
    """``decay_per_100`` of the dimer's pulse about the nearest exact wave.

    The anchor of :func:`first_order_pulse`; the tail's energy per cell is that of its
    velocities, ``C_n d^2``, plus the contact energy of the overlap it keeps
    (:func:`overlap_exponent`; module docstring, "Radiation").

    Parameters
    ----------
    k : float
        Contact exponent (> 1).
    omega : float
        Mass ratio of the 1:1 dimer; ``min(omega, 1/omega)`` is used.

    Returns
    -------
    CoreDecay

    Examples
    --------
    >>> r = core_decay(1.5, 0.9)  # about the monomer: its first-order tail nearly vanishes
    >>> r.first_order < 1e-4 < 0.01 < r.overlap
    True
    """
    return _decay(first_order_pulse(k, omega))


def _decay(p: FirstOrderPulse) -> CoreDecay:
    """:func:`core_decay` of the first-order pulse ``p`` (its anchor and ``d``)."""
    if p.d == 0.0:
        return CoreDecay(p.k, p.epsilon, p.anchor, 0.0, 0.0, 0.0, 0.0)
    c = core_coefficients(p.k, p.anchor)
    x1 = tail_coefficient(p.k, p.anchor) * p.d**2
    x2 = overlap_exponent(c, p.d)
    return CoreDecay(
        k=p.k,
        epsilon=p.epsilon,
        anchor=p.anchor,
        d=p.d,
        first_order=-math.expm1(-x1),
        overlap=-math.expm1(-x2),
        decay_per_100=-math.expm1(-(x1 + x2)),
    )


def _tail_check(k: float) -> list:
    """``(eps_n, tail_slope, -(v_H - v_L))`` at the located anti-resonances (a check of
    the radiation condition against the tangent chain's table)."""
    from .radiation import antiresonance_tails

    return [
        (t.epsilon, core_response(k, t.epsilon).tail_slope, -(t.v_heavy - t.v_light))
        for t in antiresonance_tails(k)
    ]


if __name__ == "__main__":  # pragma: no cover
    print(write_table())
    for kk in TABLE_KS:
        for e, a, b in _tail_check(kk):
            print(f"k={kk:g} eps_n={e:.7f} tail slope {a:+.4f} tangent chain {b:+.4f}")
