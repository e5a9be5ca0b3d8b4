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

from ..validate import check_k, check_positive

__all__ = [
    "TailResponse",
    "RadiationRate",
    "tail_response",
    "antiresonance_tails",
    "radiation_rate",
    "wave_energy",
    "write_table",
    "RESPONSE_VERSION",
    "TABLE_FILE",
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
COUNT = 3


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


def _tangent_chain(k, eps, x, s, heavy="free"):
    """Final velocities of the tangent chain forced by the light beads' change of mass.

    ``heavy="prescribed"`` holds the heavy beads on the exact wave (``w = 0`` there): the
    light bead alone is driven through the pulse (the one-bead passage estimate).
    """
    from scipy.integrate import solve_ivp

    xf, sf = _fine(np.asarray(x, float), np.asarray(s, float))
    N = CHAIN_BEADS
    i = np.arange(N - 1)
    odd_c = i % 2 == 1
    light = np.arange(N) % 2 == 1
    mass = np.where(light, eps, 1.0)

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


@lru_cache(maxsize=32)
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
    if heavy not in ("free", "prescribed"):
        raise ValueError(f"heavy={heavy!r} is not allowed; use 'free' or 'prescribed'")
    key = f"tail response k={k!r} eps={eps!r} n={int(n)} heavy={heavy}"
    return _cached(key, lambda: _tail_response(k, eps, int(n), heavy), lambda e: TailResponse(**e))


#: The generated table of :func:`antiresonance_tails` for :data:`TABLE_KS` (written by
#: ``python -m lwa.exact.radiation``; read when its versions are the current ones).
TABLE_FILE = Path(__file__).with_name("radiation_table.json")
TABLE_KS = (1.5, 2.0, 2.5)


def _versions() -> dict:
    from .dimer import SOLVER_VERSION

    return {"response": RESPONSE_VERSION, "dimer": SOLVER_VERSION, "count": COUNT}


@lru_cache(maxsize=1)
def _table() -> dict:
    """``{k: (TailResponse, ...)}`` of :data:`TABLE_FILE` ({} if absent or out of date)."""
    try:
        data = json.loads(TABLE_FILE.read_text(encoding="utf-8"))
        if data.get("versions") != _versions():
            return {}
        return {
            float(k): tuple(TailResponse(**e) for e in rows) for k, rows in data["tails"].items()
        }
    except (OSError, ValueError, KeyError, TypeError):
        return {}


def write_table(path=None, ks=TABLE_KS) -> Path:
    """Compute :func:`antiresonance_tails` for ``ks`` (without the table) and write the
    table (default :data:`TABLE_FILE`); minutes per k."""
    path = TABLE_FILE if path is None else Path(path)
    tails = {repr(float(k)): [asdict(t) for t in _compute_tails(float(k))] for k in ks}
    text = json.dumps({"versions": _versions(), "tails": tails}, indent=1)
    path.write_text(text + "\n", encoding="utf-8")
    _table.cache_clear()
    return path


@lru_cache(maxsize=8)
def antiresonance_tails(k: float) -> tuple[TailResponse, ...]:
    """:func:`tail_response` at the :data:`COUNT` largest anti-resonances of ``k``.

    From the generated table (:data:`TABLE_FILE`) for ``k`` in :data:`TABLE_KS`; else
    computed: the anti-resonances of :func:`lwa.exact.dimer.antiresonances` (Fourier
    method; ~35 s at k = 3/2 on a loaded 2-core machine) and a response each (~5-40 s),
    disk-cached.
    """
    k = check_k(k)
    table = _table()
    if k in table:
        return table[k]
    return _compute_tails(k)


def _compute_tails(k: float) -> tuple[TailResponse, ...]:

    def compute():
        from .dimer import antiresonances

        return [a.epsilon for a in antiresonances(k, COUNT)]

    eps = _cached(f"antiresonances k={k!r} count={COUNT}", compute, lambda e: list(e))
    return tuple(tail_response(k, float(e), i + 1) for i, e in enumerate(eps))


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
        The anti-resonance the pulse is expanded about.
    tail_amplitude : float
        See :meth:`TailResponse.tail_amplitude` (NaN without an anchor).
    reason : str
        Why there is no prediction ("" otherwise).
    """

    k: float
    epsilon: float
    decay_per_100: float
    anchor: TailResponse | None
    tail_amplitude: float
    reason: str = ""


def radiation_rate(k: float, eps: float) -> RadiationRate:
    """``decay_per_100`` of the pulse at light/heavy ``eps`` by the tangent-chain theory.

    The rule (stated, not fitted): the pulse is expanded about the anti-resonances that
    bracket ``eps`` (the nearest known one below and above; above ``eps_1`` only
    ``eps_1``), and the expansion that predicts the smaller radiation is taken (the one
    whose correction is the smaller). Below the smallest located anti-resonance a nearer
    one may lie below, so there is no prediction (NaN, with the reason). The caller
    decides where the slaved light bead of the expansion applies at all
    (:mod:`lwa.models.branch`).
    """
    k = check_k(k)
    eps = check_positive(eps, "omega", "a mass ratio > 0")
    eps = min(eps, 1.0 / eps)
    tails = antiresonance_tails(k)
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
    below = max((t for t in tails if t.epsilon <= eps), key=lambda t: t.epsilon)
    above = [t for t in tails if t.epsilon > eps]
    cands = [below] + ([min(above, key=lambda t: t.epsilon)] if above else [])
    best = min(cands, key=lambda t: t.decay_per_100(eps))
    return RadiationRate(k, eps, best.decay_per_100(eps), best, best.tail_amplitude(eps))


if __name__ == "__main__":  # python -m lwa.exact.radiation: regenerate the table
    print(write_table())
