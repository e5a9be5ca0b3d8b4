"""How fast the 1:1 dimer's pulse radiates between the anti-resonances.

Theory (perturbation about the exact wave of an anti-resonance)
---------------------------------------------------------------
At an anti-resonance ``eps_n`` (light/heavy) the chain carries the exact localized wave
``u^0`` of :mod:`lwa.exact.dimer` (lattice speed ``c = 1``; bead ``j`` even heavy, odd
light; contact ``j`` between beads ``j`` and ``j + 1``, ``delta_j(t) = s(j - t)``). At
light mass ``eps = eps_n + d`` write ``u = u^0 + d w + O(d^2)``; ``w`` solves the chain
linearized about the wave (the *tangent chain*), forced by the light beads' change of mass:

    m_j w_j'' = K_{j-1} (w_{j-1} - w_j) - K_j (w_j - w_{j+1}) - [j light] u^0_j'',
    K_j(t) = k delta_j(t)^(k-1),   m_j = 1 or eps_n.

Ahead of the pulse ``w = 0``. Behind it the contacts of the wave are open (``K = 0``: the
chain without precompression has no linear waves, a sonic vacuum), and every bead keeps a
constant velocity, the same in every cell because the response is locked to the wave:
``d v_H`` (heavy), ``d v_L`` (light), with ``v_H + eps_n v_L = 0`` (the forcing carries no
net impulse). This is the tail of the nanopteron: the light beads rattle between heavy
beads at rest on average. The tail does not move (group velocity 0), so the energy flux
out of the pulse is ``c`` times the tail's energy per length: the pulse leaves behind, per
cell (2 beads),

    e = d^2 e_2,   e_2 = (v_H^2 + eps_n v_L^2) / 2.

Along the family of waves ``E ~ B^(k+1)`` (``E`` the wave's energy, ``B`` its peak strain;
``e/E`` is scale free), so ``B`` falls by ``e / ((k+1) E)`` per cell and

    decay_per_100 = 1 - exp(-C_n d^2),   C_n = 50 e_2 / ((k+1) E),

the fraction of the peak strain lost per 100 beads, the quantity
:func:`lwa.measure.measure_pulse` measures. It vanishes at ``eps_n`` (quadratically) by
construction; it is second order in ``d`` and uses nothing measured from the chain.

The *tail amplitude* is the overlap that holds the tail's energy per cell in one contact,
``((k+1) e)^(1/(k+1))``, over the wave's peak strain ``B`` (both at ``c = 1``): the strain
scale of the rattling behind the pulse.

Beyond the first order
----------------------
The first order is the limit ``d -> 0`` only: at k = 2 and 5/2 ``C_1`` is small (the
first-order tail nearly cancels) and the chain's ``decay / d^2`` exceeds it by 2-12x
already at ``|d| = 0.03-0.07``. Two continuations are built and measured
(docs/pulse_models.md, "Radiation rate"):

* :func:`second_order_tail`: ``u = u^0 + d w_1 + d^2 w_2``, ``w_2`` forced by the light
  beads' change of mass acting on ``w_1`` and by the contacts' curvature
  ``(1/2) k (k-1) delta^(k-2) (w_1 differences)^2``, cut off where ``delta < TAU B`` (at
  k < 2 it is singular where a contact opens). ``w_1`` and ``w_2`` grow secularly inside
  the pulse, read as the wave's neutral modes (its shift and the change of its speed
  along the family), which leave the beads behind it at rest, so that the tail
  velocities do not contain them (not verified beyond the tail's spread). Measured, not
  registered: it misses (the chain's correction to ``C_1 d^2`` at
  k = 2 is even in ``d``, the second order's is odd, and the curvature term depends on
  the cut-off).
* :func:`seeded_radiation`: the chain itself at the actual mass, started on the exact
  wave of the nearest anti-resonance, over ~90 beads; the energy it leaves behind gives
  the rate (not a model's entry: it is the chain itself). A simulation seeded by the
  theory: it reduces to ``C_1 d^2`` at small ``d`` and carries every order, including
  the non-analytic ones of contacts that open.

Numerics (:func:`tail_response`): the wave's profile is refined spectrally (16x) and
interpolated linearly; the tangent chain of :data:`CHAIN_BEADS` beads is integrated from
rest (DOP853, ``rtol`` :data:`RTOL`) while the wave's peak crosses it from bead
:data:`START` to ``CHAIN_BEADS - 15``; ``v_H, v_L`` are the mean velocities of the heavy
and light beads 40..79 at the end, 25 beads or more behind the peak (their spread over
those beads is reported as ``spread``). Converged: ``C_1`` of k = 3/2 is 10.2215 with
these settings, 10.2215 with 160 beads and rtol 1e-10, 10.2192 with the exact wave on 512
instead of 256 points. Each response takes ~5-40 s (loaded 2-core machine) and is kept
in the disk cache of :mod:`lwa.symbolic.cell_cache`; the first :data:`COUNT`
anti-resonances of :data:`TABLE_KS` and their responses are a generated table.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..validate import check_count, check_k, check_positive

__all__ = [
    "TailResponse",
    "RadiationRate",
    "SecondOrderTail",
    "SeededRadiation",
    "tail_response",
    "second_order_tail",
    "seeded_radiation",
    "antiresonance_tails",
    "antiresonance_epsilons",
    "anchor_tail",
    "NotLocated",
    "radiation_rate",
    "wave_energy",
    "write_table",
    "RESPONSE_VERSION",
    "SEEDED_VERSION",
    "TABLE_FILE",
    "WAVE_TOLERANCE",
]

#: Version of the tail-response computation and of its cache entries.
RESPONSE_VERSION = "tangent-chain-3"
#: Beads of the tangent chain, bead where the wave's peak starts, relative tolerance.
CHAIN_BEADS = 120
START = 12.0
RTOL = 1e-8
#: Beads whose final velocities give the tail (behind the pulse, away from the start).
TAIL_BEADS = (40, 80)
#: Anti-resonances located per k (the largest first).
COUNT = 4
#: Version of the seeded-chain computation (:func:`seeded_radiation`) and of its cache.
SEEDED_VERSION = "seeded-chain-2"
#: Time step of the seeded chain's velocity Verlet (lattice time units: a bead passes in 1).
SEEDED_DT = 0.005
#: Cut-off of the second order's contact curvature: strains below ``TAU`` times the peak.
TAU = 1e-3
#: Largest residual of the exact wave accepted as an anti-resonance by
#: :func:`second_order_tail` (the scale of :data:`lwa.models.exact.DIMER_TOLERANCE`).
WAVE_TOLERANCE = 1e-6


@dataclass(frozen=True)
class TailResponse:
    """The tangent chain's response about the exact wave of one anti-resonance.

    Attributes
    ----------
    k, epsilon : float
        Contact exponent and the anti-resonance ``eps_n`` (light/heavy).
    n : int
        Index of the anti-resonance (1 = the largest).
    energy : float
        Energy ``E`` of the exact wave at lattice speed 1 (unit stiffness, heavy mass 1).
    tail_energy : float
        ``e_2``: energy left per cell per ``d^2`` (same units).
    v_heavy, v_light : float
        ``v_H, v_L``: velocities the heavy and light beads keep behind the pulse, per unit
        ``d`` (lattice speed 1).
    coefficient : float
        ``C_n = 50 e_2 / ((k+1) E)``: ``decay_per_100 = 1 - exp(-C_n d^2)``.
    peak_strain : float
        Peak strain ``B`` of the wave at lattice speed 1.
    spread : float
        Largest relative deviation of the tail beads' velocities from ``v_H, v_L``.
    residual : float
        Residual of the exact wave (:class:`lwa.exact.dimer.DimerWave`).
    """

    k: float
    epsilon: float
    n: int
    energy: float
    tail_energy: float
    v_heavy: float
    v_light: float
    coefficient: float
    peak_strain: float
    spread: float
    residual: float

    def decay_per_100(self, eps: float) -> float:
        """``1 - exp(-C_n (eps - eps_n)^2)`` (fraction of the amplitude per 100 beads)."""
        return float(-math.expm1(-self.coefficient * (eps - self.epsilon) ** 2))

    def tail_amplitude(self, eps: float) -> float:
        """``((k+1) e)^(1/(k+1)) / B`` with ``e = (eps - eps_n)^2 e_2`` (scale free)."""
        e = (eps - self.epsilon) ** 2 * self.tail_energy
        return float(((self.k + 1) * e) ** (1 / (self.k + 1)) / self.peak_strain)


def _fine(x, s, up=16):
    """The periodic grid profile ``s`` on ``x``, refined ``up`` times spectrally."""
    n = s.size
    c = np.fft.rfft(s)
    cf = np.zeros(n * up // 2 + 1, complex)
    cf[: c.size] = c
    if n % 2 == 0:
        cf[n // 2] *= 0.5
    h = (x[1] - x[0]) / up
    return x[0] + np.arange(n * up) * h, np.fft.irfft(cf, n * up) * up


def wave_energy(k: float, eps: float, x, s, t: float = 0.0) -> float:
    """Energy of the dimer's travelling wave of profile ``s_a = s`` on ``x`` (``c = 1``).

    Contacts ``i`` (``delta_i(t) = s_a(i - t)``, even ``i``; ``s_a(t - i)``, odd ``i``),
    bead ``j`` of mass 1 (even) or ``eps`` (odd) moving at ``sum_{i >= j} d delta_i/dt``
    (the beads ahead are at rest): ``sum m v^2 / 2 + sum delta^(k+1)/(k+1)`` at time ``t``.
    """
    xf, sf = _fine(np.asarray(x, float), np.asarray(s, float))
    dsf = np.gradient(sf, xf[1] - xf[0])
    m = int(0.5 * (xf[-1] - xf[0])) + 2
    i = np.arange(-m, m)
    odd = i % 2 == 1
    xi = np.where(odd, t - i, i - t)
    d = np.interp(xi, xf, sf, 0.0, 0.0)
    ddt = -np.interp(xi, xf, dsf, 0.0, 0.0) * np.where(odd, -1.0, 1.0)
    v = np.cumsum(ddt[::-1])[::-1]
    mass = np.where(odd, eps, 1.0)
    return float(np.sum(0.5 * mass * v**2) + np.sum(np.maximum(d, 0.0) ** (k + 1)) / (k + 1))


def _tangent_grid(eps, x, s):
    """The tangent chains' shared set-up: the wave's refined profile ``(xf, sf)``, the
    number of beads N, the contact indices, which contacts are odd, which beads are
    light, and the masses."""
    xf, sf = _fine(np.asarray(x, float), np.asarray(s, float))
    N = CHAIN_BEADS
    i = np.arange(N - 1)
    light = np.arange(N) % 2 == 1
    return xf, sf, N, i, i % 2 == 1, light, np.where(light, eps, 1.0)


def _tangent_chain(k, eps, x, s, heavy="free"):
    """Final velocities of the tangent chain forced by the light beads' change of mass.

    ``heavy="prescribed"`` holds the heavy beads on the exact wave (``w = 0`` there): the
    light bead alone is driven through the pulse (the one-bead passage estimate).
    """
    from scipy.integrate import solve_ivp

    xf, sf, N, i, odd_c, light, mass = _tangent_grid(eps, x, s)

    def rhs(t, y):
        w, v = y[:N], y[N:]
        d = np.maximum(np.interp(np.where(odd_c, t - i, i - t), xf, sf, 0.0, 0.0), 0.0)
        kw = k * d ** (k - 1) * (w[:-1] - w[1:])
        F = d**k
        f = np.zeros(N)
        f[:-1] -= kw
        f[1:] += kw
        acc0 = np.zeros(N)  # u0'' of every bead
        acc0[:-1] -= F
        acc0[1:] += F
        f -= np.where(light, acc0 / mass, 0.0)
        a = f / mass
        if heavy == "prescribed":
            a[~light] = 0.0
        return np.concatenate([v, a])

    sol = solve_ivp(rhs, (START, N - 15.0), np.zeros(2 * N), method="DOP853", rtol=RTOL, atol=1e-12)
    if not sol.success:
        raise RuntimeError(f"the tangent chain did not integrate: {sol.message}")
    return sol.y[N:, -1], light


def _tail_response(k: float, eps: float, n: int, heavy: str = "free") -> TailResponse:
    from .dimer import dimer_wave

    w = dimer_wave(k, eps)
    x, s = w.xi, np.asarray(w.strain)
    v, light = _tangent_chain(k, eps, x, s, heavy)
    lo, hi = TAIL_BEADS
    seg = np.arange(lo, hi)
    vh, vl = v[seg[~light[seg]]], v[seg[light[seg]]]
    v_h, v_l = float(np.mean(vh)), float(np.mean(vl))
    spread = np.ptp(vl) / abs(v_l)
    if heavy == "free":
        spread = max(spread, np.ptp(vh) / abs(v_h))
    e2 = 0.5 * (v_h**2 + eps * v_l**2)
    E = wave_energy(k, eps, x, s)
    return TailResponse(
        k=k,
        epsilon=eps,
        n=n,
        energy=E,
        tail_energy=e2,
        v_heavy=v_h,
        v_light=v_l,
        coefficient=50.0 * e2 / ((k + 1) * E),
        peak_strain=float(w.peak_strain),
        spread=float(spread),
        residual=float(w.residual),
    )


def _cached(key_text: str, compute, build):
    """``build(entry)`` of the disk-cache entry of ``key_text``, else ``compute()`` stored."""
    import hashlib

    from .. import __version__
    from ..symbolic import cell_cache

    digest = hashlib.sha256(repr((key_text, RESPONSE_VERSION, __version__)).encode()).hexdigest()
    if cell_cache.enabled():
        entry = cell_cache.load_json(digest)
        if entry is not None:
            try:
                return build(entry)
            except (KeyError, TypeError, ValueError):
                pass
    out = compute()
    if cell_cache.enabled():
        cell_cache.store_json(digest, out if isinstance(out, list) else asdict(out))
    return out


def tail_response(k: float, epsilon: float, n: int = 0, heavy: str = "free") -> TailResponse:
    """The tangent chain's tail about the exact wave at the anti-resonance ``epsilon``.

    ``epsilon`` must be an anti-resonance (the exact wave's residual below
    :data:`lwa.models.exact.DIMER_TOLERANCE` is not checked here; see
    :func:`antiresonance_tails`). ``n``: its index, recorded only. ``heavy``: ``"free"``
    (the theory) or ``"prescribed"`` (the heavy beads held on the wave: the light bead's
    passage alone, a comparison). Disk-cached.
    """
    k = check_k(k)
    eps = check_positive(epsilon, "epsilon", "an anti-resonant mass ratio 0 < eps < 1")
    n = check_count(n, "n", minimum=0)
    if heavy not in ("free", "prescribed"):
        raise ValueError(f"heavy={heavy!r} is not allowed; use 'free' or 'prescribed'")
    return _tail_response_memo(k, eps, n, heavy)


@lru_cache(maxsize=32)
def _tail_response_memo(k, eps, n, heavy):  # the arguments checked by tail_response
    key = f"tail response k={k!r} eps={eps!r} n={int(n)} heavy={heavy}"
    return _cached(key, lambda: _tail_response(k, eps, int(n), heavy), lambda e: TailResponse(**e))


#: The generated table of :func:`antiresonance_tails` for :data:`TABLE_KS` (written by
#: ``python -m lwa.exact.radiation``; read when its versions are the current ones).
TABLE_FILE = Path(__file__).with_name("radiation_table.json")
TABLE_KS = (1.5, 2.0, 2.5)


def _versions() -> dict:
    from .dimer import SOLVER_VERSION

    return {"response": RESPONSE_VERSION, "dimer": SOLVER_VERSION, "count": COUNT}


def read_table(path, versions: dict, build) -> dict:
    """``build(data)`` of the generated JSON table at ``path`` where it exists, parses
    and carries ``versions``; else (or where ``build`` finds it malformed) ``{}``: the
    callers then compute what they need."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
        if not isinstance(data, dict) or data.get("versions") != versions:
            return {}
        return build(data)
    except (OSError, ValueError, KeyError, TypeError):
        return {}


@lru_cache(maxsize=1)
def _table() -> dict:
    """``{k: (TailResponse, ...)}`` of :data:`TABLE_FILE` ({} if absent or out of date)."""

    def build(data):
        return {float(k): tuple(TailResponse(**e) for e in r) for k, r in data["tails"].items()}

    return read_table(TABLE_FILE, _versions(), build)


def write_table(path=None, ks=TABLE_KS) -> Path:
    """Compute :func:`antiresonance_tails` for ``ks`` (without the table) and write the
    table (default :data:`TABLE_FILE`); minutes per k."""
    path = TABLE_FILE if path is None else Path(path)
    tails = {repr(float(k)): [asdict(t) for t in _compute_tails(float(k))] for k in ks}
    text = json.dumps({"versions": _versions(), "tails": tails}, indent=1)
    path.write_text(text + "\n", encoding="utf-8")
    _table.cache_clear()
    return path


def antiresonance_tails(k: float) -> tuple[TailResponse, ...]:
    """:func:`tail_response` at the :data:`COUNT` largest anti-resonances of ``k``.

    From the generated table (:data:`TABLE_FILE`) for ``k`` in :data:`TABLE_KS`; else
    computed: the anti-resonances of :func:`lwa.exact.dimer.antiresonances` (Fourier
    method; ~35 s at k = 3/2 on a loaded 2-core machine) and a response each (~5-40 s),
    disk-cached.
    """
    return _tails_memo(check_k(k))


@lru_cache(maxsize=8)
def _tails_memo(k):  # checked by antiresonance_tails
    table = _table()
    if k in table:
        return table[k]
    return _compute_tails(k)


class NotLocated(ValueError):
    """The anti-resonances of a k could not be located (:func:`antiresonance_epsilons`)."""


def antiresonance_epsilons(k: float) -> tuple[float, ...]:
    """The :data:`COUNT` largest anti-resonant light/heavy ratios of ``k``, largest first,
    without their tangent chains: from the generated table for ``k`` in
    :data:`TABLE_KS`, else located (:func:`lwa.exact.dimer.antiresonances`, ~35 s at
    k = 3/2 on a loaded 2-core machine) and disk-cached."""
    return _epsilons_memo(check_k(k))


@lru_cache(maxsize=8)
def _epsilons_memo(k):  # checked by antiresonance_epsilons
    table = _table()
    if k in table:
        return tuple(t.epsilon for t in table[k])
    return tuple(_located(k))


def anchor_tail(k: float, epsilon: float) -> TailResponse:
    """The tangent chain's tail about one of :func:`antiresonance_epsilons` (the
    generated table's entry, else :func:`tail_response`, disk-cached): the other
    anti-resonances' chains are not integrated."""
    k = check_k(k)
    eps = antiresonance_epsilons(k)
    if epsilon not in eps:
        raise ValueError(
            f"epsilon={epsilon!r} is not one of the located anti-resonances of k={k:g} "
            f"({', '.join(f'{e:.7g}' for e in eps)})"
        )
    table = _table()
    if k in table:
        return table[k][eps.index(epsilon)]
    return tail_response(k, epsilon, eps.index(epsilon) + 1)


#: ``{k: message}`` of the k at which the anti-resonances could not be located (the
#: search costs minutes; it is not repeated in a process).
_NOT_LOCATED: dict = {}


def _located(k: float) -> list:
    def compute():
        from .dimer import antiresonances

        return [a.epsilon for a in antiresonances(k, COUNT)]

    if k in _NOT_LOCATED:
        raise NotLocated(_NOT_LOCATED[k])
    try:
        eps = _cached(f"antiresonances k={k!r} count={COUNT}", compute, list)
    except ValueError as exc:
        _NOT_LOCATED[k] = (
            f"the {COUNT} largest anti-resonances of the 1:1 dimer could not be located at "
            f"k={k:g} (lwa.exact.antiresonances: {exc})"
        )
        raise NotLocated(_NOT_LOCATED[k]) from None
    return [float(e) for e in eps]


def _compute_tails(k: float) -> tuple[TailResponse, ...]:
    return tuple(tail_response(k, e, i + 1) for i, e in enumerate(_located(k)))


# -- the second order in d ------------------------------------------------------------------
@dataclass(frozen=True)
class SecondOrderTail:
    """The tangent chain's tail to second order in ``d = eps - eps_n``.

    ``u = u^0 + d w_1 + d^2 w_2``; ``w_1`` is :class:`TailResponse`'s response and ``w_2``
    solves the same tangent chain forced by the light beads' change of mass acting on
    ``w_1`` and by the contacts' curvature,

        m_j w2_j'' = [K w2 + (1/2) K' (w1 differences)^2]_{j-1} - [...]_j - [j light] w1_j'',
        K' = k (k-1) delta^(k-2)   (only where delta > TAU B: at k < 2 it is singular
                                    where a contact opens),

    integrated from rest with ``w_1``. Behind the pulse every bead keeps
    ``d v1 + d^2 v2``.

    Attributes
    ----------
    k, epsilon, n, energy, tau : float, float, int, float, float
        Contact exponent, anti-resonance ``eps_n``, its index, the wave's energy ``E``
        (``c = 1``), the cut-off (fraction of the peak strain).
    v1_heavy, v1_light, v2_heavy, v2_light : float
        Tail velocities of the heavy and light beads per ``d`` and per ``d^2``.
    spread1, spread2 : float
        Largest relative spread of the first- and second-order tail velocities over the
        tail beads (the second order is not the same in every cell: see the docs).
    """

    k: float
    epsilon: float
    n: int
    energy: float
    tau: float
    v1_heavy: float
    v1_light: float
    v2_heavy: float
    v2_light: float
    spread1: float
    spread2: float

    def tail_energy(self, eps: float) -> float:
        """Energy per cell of the tail, ``((d v1 + d^2 v2)_H^2 + eps (...)_L^2) / 2``."""
        d = eps - self.epsilon
        vh = d * self.v1_heavy + d * d * self.v2_heavy
        vl = d * self.v1_light + d * d * self.v2_light
        return 0.5 * (vh**2 + eps * vl**2)

    def decay_per_100(self, eps: float) -> float:
        """``1 - exp(-50 e / ((k+1) E))`` with the second-order tail energy ``e``."""
        e = self.tail_energy(eps)
        return float(-math.expm1(-50.0 * e / ((self.k + 1) * self.energy)))


def _second_order_chain(k, eps, x, s, tau):
    """Final velocities ``(v1, v2)`` of the first- and second-order tangent chains."""
    from scipy.integrate import solve_ivp

    xf, sf, N, i, odd_c, light, mass = _tangent_grid(eps, x, s)
    B = float(np.max(sf))

    def div(fc):
        f = np.zeros(N)
        f[:-1] -= fc
        f[1:] += fc
        return f

    def rhs(t, y):
        w1, v1, w2, v2 = np.split(y, 4)
        d = np.maximum(np.interp(np.where(odd_c, t - i, i - t), xf, sf, 0.0, 0.0), 0.0)
        K = k * d ** (k - 1)
        on = d > tau * B
        Kp = np.where(on, k * (k - 1) * np.where(on, d, 1.0) ** (k - 2), 0.0)
        D1 = w1[:-1] - w1[1:]
        acc0 = div(d**k) / mass  # u0''
        a1 = (div(K * D1) - np.where(light, acc0, 0.0)) / mass
        a2 = (div(K * (w2[:-1] - w2[1:]) + 0.5 * Kp * D1**2) - np.where(light, a1, 0.0)) / mass
        return np.concatenate([v1, a1, v2, a2])

    sol = solve_ivp(rhs, (START, N - 15.0), np.zeros(4 * N), method="DOP853", rtol=RTOL, atol=1e-12)
    if not sol.success:
        raise RuntimeError(f"the second-order tangent chain did not integrate: {sol.message}")
    y = sol.y[:, -1]
    return y[N : 2 * N], y[3 * N :], light


def _tail_of(v, light):
    """Mean heavy and light velocities of the tail beads and their relative spread."""
    lo, hi = TAIL_BEADS
    seg = np.arange(lo, hi)
    vh, vl = v[seg[~light[seg]]], v[seg[light[seg]]]
    spread = max(np.ptp(vh) / abs(np.mean(vh)), np.ptp(vl) / abs(np.mean(vl)))
    return float(np.mean(vh)), float(np.mean(vl)), float(spread)


def second_order_tail(k: float, epsilon: float, n: int = 0, tau: float = TAU) -> SecondOrderTail:
    """The tangent chain's tail to second order in ``d`` about the anti-resonance ``epsilon``.

    See :class:`SecondOrderTail`. ``epsilon`` must be an anti-resonance, 0 < eps < 1: the
    exact wave's residual is checked against :data:`WAVE_TOLERANCE` before the
    integration (ValueError otherwise); ``n`` its index (recorded only); ``tau`` the
    cut-off of the contact curvature (fraction of the peak strain, 0 < tau < 1). ~20-95 s
    (loaded 2-core machine), disk-cached. Measured and not registered
    (docs/pulse_models.md, "Radiation rate").

    Parameters
    ----------
    k : float
        Contact exponent (> 1).
    epsilon : float
        The anti-resonance ``eps_n`` (light/heavy, heavy mass 1, 0 < eps_n < 1).
    n : int
        Its index (1 = the largest), recorded only.
    tau : float
        Cut-off of the contact curvature ``K'``: kept where the wave's strain exceeds
        ``tau`` times its peak.

    Returns
    -------
    SecondOrderTail
        The tail velocities per ``d`` and ``d^2`` (lattice speed 1) and the wave's energy.
    """
    k = check_k(k)
    eps = check_positive(epsilon, "epsilon", "an anti-resonant mass ratio 0 < eps < 1")
    tau = check_positive(tau, "tau", "a fraction of the peak strain, 0 < tau < 1")
    if eps >= 1:
        raise ValueError(
            f"epsilon={eps!r} is not allowed; give an anti-resonant mass ratio 0 < eps < 1"
        )
    if tau >= 1:
        raise ValueError(f"tau={tau!r} is not allowed; give a fraction 0 < tau < 1")
    return _second_order_memo(k, eps, check_count(n, "n", minimum=0), tau)


@lru_cache(maxsize=16)
def _second_order_memo(k, eps, n, tau):  # the arguments checked by second_order_tail
    from .dimer import dimer_wave

    def compute():
        w = dimer_wave(k, eps)
        if not w.residual < WAVE_TOLERANCE:
            raise ValueError(
                f"epsilon={eps!r} is not an anti-resonance at k = {k:g}: its best localized "
                f"wave leaves a residual {w.residual:.3g}, above {WAVE_TOLERANCE:g} "
                "(the anti-resonances: antiresonance_tails, lwa.exact.antiresonances)"
            )
        x, s = w.xi, np.asarray(w.strain)
        v1, v2, light = _second_order_chain(k, eps, x, s, tau)
        h1, l1, s1 = _tail_of(v1, light)
        h2, l2, s2 = _tail_of(v2, light)
        E = wave_energy(k, eps, x, s)
        return SecondOrderTail(k, eps, int(n), E, tau, h1, l1, h2, l2, s1, s2)

    key = f"second-order tail k={k!r} eps={eps!r} n={int(n)} tau={tau!r}"
    return _cached(key, compute, lambda e: SecondOrderTail(**e))


# -- the chain seeded with the exact wave -------------------------------------------------
@dataclass(frozen=True)
class SeededRadiation:
    """The chain at light mass ``eps`` started on the exact wave of ``eps_n``.

    Not a perturbation theory: the chain's own equations (:data:`CHAIN_BEADS` beads, force
    ``max(delta, 0)^k``) at the actual mass, started on the exact wave ``u^0`` of the seed
    ``eps_n``, and the energy the pulse leaves behind over a short distance measured.

    Attributes
    ----------
    k, epsilon, seed : float
        Contact exponent, light/heavy ``eps`` of the chain, the anti-resonance ``eps_n``
        whose wave starts it.
    n : int
        Index of the seed (1 = the largest anti-resonance).
    tail_energy : float
        ``e``: energy per cell (kinetic + contact) of the beads :data:`TAIL_BEADS`
        at the end, 25 beads or more behind the peak (``c = 1`` of the seed's wave).
    pulse_energy : float
        ``E``: the energy of the seeded chain less what lies behind the middle of the
        tail window at the end (the pulse's energy when it passed there).
    halves : tuple of float
        ``e`` of the first and of the second half of the tail window (equal when the
        pulse has settled before it).
    decay_per_100 : float
        ``1 - exp(-50 e / ((k+1) E))``: the fraction of the peak strain lost per 100 beads.
    peak_strain : float
        Peak strain ``B`` of the seed's wave (``c = 1``).
    """

    k: float
    epsilon: float
    seed: float
    n: int
    tail_energy: float
    pulse_energy: float
    halves: tuple
    decay_per_100: float
    peak_strain: float

    @property
    def tail_amplitude(self) -> float:
        """``((k+1) e)^(1/(k+1)) / B`` (scale free): see :meth:`TailResponse.tail_amplitude`."""
        return float(((self.k + 1) * self.tail_energy) ** (1 / (self.k + 1)) / self.peak_strain)


def _seeded_chain(k, eps_n, eps, x, s, dt=SEEDED_DT, chunk=1024, cells=False):
    """Velocity Verlet (leapfrog form) of ``W = u - u^0`` in the chain of light mass
    ``eps`` (``W = 0`` at :data:`START`):

        m W'' = [F(delta0 + dW) - F(delta0)] differences - (m - m0) u0'',
        m0 u0'' = F(delta0) differences,

    with ``delta0`` the seed's wave (its strains and the forcing are tabulated ``chunk``
    steps at a time). Returns the tail energy per cell, the pulse energy and the two
    halves' tail energies; with ``cells``, also the final state: a dict of the energy of
    every cell (``cell_energy``: beads ``2i, 2i + 1`` and contacts ``2i, 2i + 1``), the
    beads' kinetic and the contacts' energies of ``W`` (``kinetic``, ``contact``) and the
    beads' velocities ``V``.
    """
    xf, sf = _fine(np.asarray(x, float), np.asarray(s, float))
    N = CHAIN_BEADS
    i = np.arange(N - 1)
    sign = np.where(i % 2 == 1, -1.0, 1.0)
    light = np.arange(N) % 2 == 1
    m0 = np.where(light, eps_n, 1.0)
    m = np.where(light, eps, 1.0)
    extra = (m - m0) / m0

    def strain(t):
        t = np.atleast_1d(t)[:, None]
        return np.maximum(np.interp(sign * (i - t), xf, sf, 0.0, 0.0), 0.0)

    def div(F):  # bead j feels F_{j-1} - F_j (along the last axis)
        pad = np.zeros(F.shape[:-1] + (1,))
        return -np.diff(np.concatenate([pad, F, pad], axis=-1), axis=-1)

    t_end = N - 15.0
    steps = int(math.ceil((t_end - START) / dt))
    h = (t_end - START) / steps
    times = START + h * np.arange(steps + 1)
    W, V = np.zeros(N), np.zeros(N)
    a = np.zeros(N)
    for c0 in range(0, steps + 1, chunk):
        D0 = strain(times[c0 : c0 + chunk])
        F0 = D0**k
        G = -extra * div(F0) / m  # the light beads' change of mass, per unit mass
        for r in range(D0.shape[0]):
            if c0 + r > 0:
                W += h * V
            dF = np.maximum(D0[r] + W[:-1] - W[1:], 0.0) ** k - F0[r]
            a = div(dF) / m + G[r]
            V += (0.5 if c0 + r in (0, steps) else 1.0) * h * a
    pe = np.maximum(strain(t_end)[0] + W[:-1] - W[1:], 0.0) ** (k + 1) / (k + 1)
    ke = 0.5 * m * V**2  # u^0 is at rest 25 beads or more behind the peak

    def per_cell(lo, hi):
        return float((ke[lo:hi].sum() + pe[lo : hi - 1].sum()) / ((hi - lo) / 2))

    lo, hi = TAIL_BEADS
    mid = (lo + hi) // 2
    E = wave_energy(k, eps, x, s) - float(ke[:mid].sum() + pe[:mid].sum())
    out = per_cell(lo, hi), E, (per_cell(lo, mid), per_cell(mid, hi))
    if cells:
        c = ke.copy()
        c[:-1] += pe
        cell = c[: N - N % 2].reshape(-1, 2).sum(axis=1)
        out += (dict(cell_energy=cell, kinetic=ke, contact=pe, V=V.copy()),)
    return out


def seeded_radiation(k: float, eps: float, seed: float, n: int = 0) -> SeededRadiation:
    """The chain at light/heavy ``eps`` started on the exact wave of ``seed``: the energy
    left behind, and the ``decay_per_100`` it implies.

    ``seed``: an anti-resonance (its wave from :func:`lwa.exact.dimer.dimer_wave`) or 1,
    the monomer (:func:`lwa.exact.monomer.monomer_wave`). The chain (:data:`CHAIN_BEADS`
    beads, heavy mass 1, light ``eps``, force ``max(delta, 0)^k``) is integrated for
    ``W = u - u^0`` (velocity Verlet, step :data:`SEEDED_DT`) from ``W = 0`` while the
    seed's wave crosses it from bead :data:`START` to ``CHAIN_BEADS - 15`` (its equations
    hold ``u^0`` exact, so at ``eps = seed`` ``W`` stays 0); the energy left per cell
    behind the pulse ``e`` over the pulse's energy ``E`` gives
    ``1 - exp(-50 e / ((k+1) E))`` as in :func:`tail_response`. This is a simulation of
    the chain over ~90 beads, seeded by the exact wave: it computes the rate, it does
    not explain it. ~0.4-1 s (loaded 2-core machine), disk-cached.

    Parameters
    ----------
    k : float
        Contact exponent (> 1).
    eps : float
        Light/heavy mass ratio of the chain, 0 < eps <= 1 (heavy mass 1).
    seed : float
        Light/heavy ratio of the exact wave that starts the chain: an anti-resonance
        (0 < seed < 1) or 1 (the monomer).
    n : int
        The seed's index (1 = the largest anti-resonance), recorded only.

    Returns
    -------
    SeededRadiation
        Tail and pulse energies (unit stiffness, heavy mass 1, lattice speed 1 of the
        seed's wave) and ``decay_per_100`` (fraction of the peak strain per 100 beads).
    """
    from .dimer import dimer_wave
    from .monomer import monomer_wave

    k = check_k(k)
    eps = check_positive(eps, "eps", "a light/heavy mass ratio 0 < eps <= 1")
    seed = check_positive(seed, "seed", "an anti-resonant mass ratio 0 < seed <= 1")
    if eps > 1 or seed > 1:
        raise ValueError(f"eps={eps!r}, seed={seed!r}: give light/heavy ratios <= 1")

    res = dimer_wave(k, seed).residual if seed != 1.0 else 0.0
    if not res < WAVE_TOLERANCE:
        raise ValueError(
            f"seed={seed!r} is not an anti-resonance of k={k:g}: the exact solver's "
            f"residual is {res:.3g} (> {WAVE_TOLERANCE:g}), and the seeded chain needs an "
            "exact wave; use lwa.exact.radiation.antiresonance_epsilons"
        )

    def compute():
        w = monomer_wave(k, convergence=False) if seed == 1.0 else dimer_wave(k, seed)
        x, s = np.asarray(w.xi, float), np.asarray(w.strain, float)
        e, E, halves = _seeded_chain(k, seed, eps, x, s)
        decay = float(-math.expm1(-50.0 * e / ((k + 1) * E)))
        return SeededRadiation(k, eps, seed, int(n), e, E, halves, decay, float(w.peak_strain))

    def build(entry):
        return SeededRadiation(**dict(entry, halves=tuple(entry["halves"])))

    key = f"seeded chain k={k!r} eps={eps!r} seed={seed!r} n={int(n)} {SEEDED_VERSION}"
    return _cached(key, compute, build)


@dataclass(frozen=True)
class RadiationRate:
    """The predicted radiation of the pulse at one mass ratio.

    Attributes
    ----------
    k, epsilon : float
        Contact exponent and light/heavy mass ratio.
    decay_per_100 : float
        Predicted fraction of the peak strain lost per 100 beads (NaN: no prediction).
    anchor : TailResponse or None
        The anti-resonance the pulse is expanded about (or seeded from).
    tail_amplitude : float
        See :meth:`TailResponse.tail_amplitude` (NaN without a prediction).
    reason : str
        Why there is no prediction ("" otherwise).
    seed : float
        The light/heavy ratio of the exact wave the prediction starts from (the anchor's,
        or 1 for the monomer; NaN without a prediction).
    """

    k: float
    epsilon: float
    decay_per_100: float
    anchor: TailResponse | None
    tail_amplitude: float
    reason: str = ""
    seed: float = math.nan


def radiation_rate(k: float, eps: float, method: str = "tangent") -> RadiationRate:
    """``decay_per_100`` of the pulse at light/heavy ``eps`` about an anti-resonance.

    ``method``:

    * ``"tangent"``: the tangent-chain theory (first order in ``d``,
      :func:`tail_response`). The rule (stated, not fitted): the pulse is expanded about
      the anti-resonances that bracket ``eps`` (the nearest known one below and above;
      above ``eps_1`` only ``eps_1``), and the expansion that predicts the smaller
      radiation is taken (the one whose correction is the smaller).
    * ``"second"``: the same rule with the second-order tail
      (:func:`second_order_tail`; measured, not registered).
    * ``"seeded"``: the chain at ``eps`` started on the exact wave nearest in
      ``|eps - eps_n|`` among the located anti-resonances and the monomer (``eps_n = 1``)
      (:func:`seeded_radiation`: a short run of the chain itself, a computation and not
      a theory, so no model's entry). ``anchor`` is None when the seed is the monomer.

    Below the smallest located anti-resonance a nearer one may lie below, so there is no
    prediction (NaN, with the reason). The caller decides where each applies
    (:mod:`lwa.models.branch`).

    Parameters
    ----------
    k : float
        Contact exponent (> 1).
    eps : float
        Mass ratio (``min(eps, 1/eps)`` is used: both labellings are the same chain).
    method : str
        ``"tangent"``, ``"second"`` or ``"seeded"``.

    Returns
    -------
    RadiationRate
        ``decay_per_100`` (fraction of the peak strain lost per 100 beads), the anchor and
        the seed.
    """
    k = check_k(k)
    eps = check_positive(eps, "eps", "a mass ratio > 0")
    if method not in ("tangent", "second", "seeded"):
        raise ValueError(f"method={method!r} is not allowed; use 'tangent', 'second' or 'seeded'")
    eps = min(eps, 1.0 / eps)
    try:
        tails = antiresonance_tails(k)
    except NotLocated as exc:
        return RadiationRate(k, eps, math.nan, None, math.nan, str(exc))
    if eps < tails[-1].epsilon:
        return RadiationRate(
            k,
            eps,
            math.nan,
            None,
            math.nan,
            f"light/heavy = {eps:.6g} lies below the smallest located anti-resonance "
            f"({tails[-1].epsilon:.6g}, n = {tails[-1].n}); a nearer one may lie below",
        )
    if method == "seeded":
        seeds = [(t.epsilon, t.n, t) for t in tails] + [(1.0, 0, None)]
        seed, n, t = min(seeds, key=lambda p: abs(eps - p[0]))
        r = seeded_radiation(k, eps, seed, n)
        return RadiationRate(k, eps, r.decay_per_100, t, r.tail_amplitude, seed=seed)
    below = max((t for t in tails if t.epsilon <= eps), key=lambda t: t.epsilon)
    above = [t for t in tails if t.epsilon > eps]
    cands = [below] + ([min(above, key=lambda t: t.epsilon)] if above else [])
    if method == "second":
        pairs = [(second_order_tail(k, t.epsilon, t.n), t) for t in cands]
        s, t = min(pairs, key=lambda p: p[0].decay_per_100(eps))
        e = s.tail_energy(eps)
        amp = ((k + 1) * e) ** (1 / (k + 1)) / t.peak_strain
        return RadiationRate(k, eps, s.decay_per_100(eps), t, float(amp), seed=t.epsilon)
    best = min(cands, key=lambda t: t.decay_per_100(eps))
    return RadiationRate(
        k, eps, best.decay_per_100(eps), best, best.tail_amplitude(eps), seed=best.epsilon
    )


if __name__ == "__main__":  # python -m lwa.exact.radiation: regenerate the table
    print(write_table())
