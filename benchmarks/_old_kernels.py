"""Baseline for benchmarks/bench_chain.py: the chain kernels as they were before the fused
single-pass rewrite (whole-chain event refinement with copies every step), kept verbatim
so that the benchmark measures old and new in the same run. Not used by lwa.

Original docstring: Numba kernels: contact forces, energy and fixed-step symplectic integrators.

The equations of motion are eq. (motion) of the paper with a general
exponent k,

    m_j u_j'' = F_{j-1} - F_j + f_j,   F_c = A_c max(u_c - u_{c+1}, 0)^k,

(contact c below particle c, ``u_{n+1} = 0`` for the wall, ``f_j`` the
constant external force: weight and precompression). The Hamiltonian

    E = sum_j m_j v_j^2 / 2 + sum_c A_c delta_c^(k+1) / (k+1) - sum_j f_j u_j

is conserved exactly by the flow and to O(dt^p) (no secular drift) by the
symplectic schemes below.

Integrators are compositions of kicks ``v += c_i dt a(u)`` and drifts
``u += d_i dt v``:

* ``"verlet"``: velocity Verlet, order 2, 1 force evaluation per step.
* ``"yoshida4"``: Yoshida's triple jump of Verlet, order 4, 3 evaluations.
* ``"bm4"`` (default): Blanes & Moan (2002) optimised symmetric
  Runge-Kutta-Nystrom method SRKN_6^b, order 4, 6 evaluations per step
  (first-same-as-last), error constant ~1000x smaller than Yoshida's.

k = 3/2 is specialised to ``delta * sqrt(delta)`` and k = 2 to
``delta * delta``; other k use ``delta ** k``. No ``fastmath`` (it would
allow reassociation that changes the round-off of the energy sums).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "METHODS",
    "method_coefficients",
    "law_kind",
    "contact_forces_numpy",
    "potential_energy_numpy",
    "forces_kernel",
    "energy_kernel",
    "run_block",
    "accelerations",
]


# the integrator tables and the numpy reference forces are the same data today: taken from
# lwa (only the kernels below are the old code)
from lwa.chain.methods import METHODS, law_kind, method_coefficients  # noqa: E402
from lwa.chain.statics import contact_forces_numpy, potential_energy_numpy  # noqa: E402


@njit(cache=False, inline="always")
def forces_kernel(u, A, k, kind, F):  # pragma: no cover - compiled
    """Fill F[c] = A[c] max(u[c]-u[c+1], 0)^k (wall: u[n+1] = 0)."""
    n1 = u.size
    if kind == 0:
        for c in range(n1 - 1):
            d = max(u[c] - u[c + 1], 0.0)
            F[c] = A[c] * d * math.sqrt(d)
        d = max(u[n1 - 1], 0.0)
        F[n1 - 1] = A[n1 - 1] * d * math.sqrt(d)
    elif kind == 1:
        for c in range(n1 - 1):
            d = max(u[c] - u[c + 1], 0.0)
            F[c] = A[c] * d * d
        d = max(u[n1 - 1], 0.0)
        F[n1 - 1] = A[n1 - 1] * d * d
    else:
        for c in range(n1 - 1):
            d = max(u[c] - u[c + 1], 0.0)
            F[c] = A[c] * d**k
        d = max(u[n1 - 1], 0.0)
        F[n1 - 1] = A[n1 - 1] * d**k


@njit(cache=False, inline="always")
def _accel(u, A, k, kind, inv_m, fext, F, a):  # pragma: no cover - compiled
    forces_kernel(u, A, k, kind, F)
    a[0] = (fext[0] - F[0]) * inv_m[0]
    for j in range(1, u.size):
        a[j] = (F[j - 1] - F[j] + fext[j]) * inv_m[j]


@njit(cache=False)
def energy_kernel(u, v, m, A, k, fext):  # pragma: no cover - compiled
    """Total energy: kinetic + elastic - external work potential (J)."""
    n1 = u.size
    kin = 0.0
    ext = 0.0
    for j in range(n1):
        kin += 0.5 * m[j] * v[j] * v[j]
        ext += fext[j] * u[j]
    pot = 0.0
    for c in range(n1):
        lo = u[c + 1] if c < n1 - 1 else 0.0
        d = max(u[c] - lo, 0.0)
        if d > 0.0:
            pot += A[c] * d ** (k + 1.0) / (k + 1.0)
    return kin + pot - ext


@njit(cache=False, inline="always")
def _step(u, v, a, F, inv_m, A, k, kind, fext, h, kicks, drifts):  # pragma: no cover
    """One composition step of size h; ``a`` valid at ``u`` on entry and exit."""
    n1 = u.size
    ns = drifts.size
    for i in range(ns):
        ck = kicks[i] * h
        dk = drifts[i] * h
        if ck != 0.0:
            for j in range(n1):  # kick and drift fused in one pass
                vj = v[j] + ck * a[j]
                v[j] = vj
                u[j] += dk * vj
        else:
            for j in range(n1):
                u[j] += dk * v[j]
        if kicks[i + 1] != 0.0:
            _accel(u, A, k, kind, inv_m, fext, F, a)
    ck = kicks[ns] * h
    if ck != 0.0:
        for j in range(n1):
            v[j] += ck * a[j]
    if kicks[ns] == 0.0:
        _accel(u, A, k, kind, inv_m, fext, F, a)


#: Chains up to this many particles use the fused single-pass leapfrog for Verlet without
#: event refinement (measured crossover: faster below ~160 particles, where per-pass
#: overhead dominates; above it the separate, vectorisable passes of ``_step`` win).
FUSED_MAX = 160


@njit(cache=False)
def _leapfrog(u, v, a, A, k, kind, inv_m, fext, h, nsteps):  # pragma: no cover - compiled
    """``nsteps`` velocity-Verlet steps as a leapfrog fused into one pass per step.

    Mathematically identical to ``nsteps`` calls of ``_step`` with the Verlet
    coefficients (same operations, one pass): drift u[j+1], then the contact force
    below j, the acceleration of j and its kick. ``a`` is valid at ``u`` on entry/exit.
    """
    n1 = u.size
    hh = 0.5 * h
    for j in range(n1):
        v[j] += hh * a[j]
    for s in range(nsteps):
        kick = hh if s == nsteps - 1 else h
        u[0] += h * v[0]
        f_above = 0.0
        for j in range(n1):
            if j < n1 - 1:
                u[j + 1] += h * v[j + 1]
                d = u[j] - u[j + 1]
            else:
                d = u[j]
            f = 0.0
            if d > 0.0:
                if kind == 0:
                    f = A[j] * d * math.sqrt(d)
                elif kind == 1:
                    f = A[j] * d * d
                else:
                    f = A[j] * d**k
            aj = (f_above - f + fext[j]) * inv_m[j]
            a[j] = aj
            v[j] += kick * aj
            f_above = f


@njit(cache=False)
def _event(u0, u, v0, v, A, wmin):  # pragma: no cover - compiled
    """True if a contact opened or closed during the step with relative speed > wmin."""
    n1 = u.size
    for c in range(n1):
        if A[c] == 0.0:
            continue
        if c < n1 - 1:
            d0 = u0[c] - u0[c + 1]
            d1 = u[c] - u[c + 1]
            w = abs(v[c] - v[c + 1]) + abs(v0[c] - v0[c + 1])
        else:
            d0 = u0[c]
            d1 = u[c]
            w = abs(v[c]) + abs(v0[c])
        if (d0 > 0.0) != (d1 > 0.0) and w > wmin:
            return True
    return False


@njit(cache=False)
def _predict(u, v, A, wmin, horizon):  # pragma: no cover - compiled
    """True if a contact is predicted (linear extrapolation over ``horizon`` s) to open
    or close, with relative speed above wmin."""
    n1 = u.size
    for c in range(n1):
        if A[c] == 0.0:
            continue
        if c < n1 - 1:
            d = u[c] - u[c + 1]
            w = v[c] - v[c + 1]
        else:
            d = u[c]
            w = v[c]
        if abs(w) > wmin and (d > 0.0) != (d + horizon * w > 0.0):
            return True
    return False


@njit(cache=False)
def run_block(
    u,
    v,
    a,
    F,
    inv_m,
    m,
    A,
    k,
    kind,
    fext,
    dt,
    kicks,
    drifts,
    n_samples,
    every,
    out_u,
    out_v,
    out_E,
    i0,
    refine,
    wmin,
    look,
    tail,
):  # pragma: no cover - compiled
    """Advance ``n_samples * every`` steps of size dt, recording every ``every`` steps.

    ``a`` must hold the accelerations at ``u`` on entry; it holds them at the
    final ``u`` on exit. Recorded: ``out_u[i0+s]``, ``out_v[i0+s]`` (if
    ``out_v.shape[0] > 0``) and the energy ``out_E[i0+s]``.

    Event refinement (``refine > 1``): a step during which a contact opens or
    closes with relative speed above ``wmin`` is undone and redone as
    ``refine`` steps of ``dt / refine`` (contacts are not smooth at zero
    overlap; this keeps the energy error of collisions small); so are the
    ``look`` steps before an event predicted by linear extrapolation and the
    ``tail`` steps after one. Returns the number of refined coarse steps.
    """
    n1 = u.size
    rec_v = out_v.shape[0] > 0
    u0 = np.empty(n1)
    v0 = np.empty(n1)
    a0 = np.empty(n1)
    h = dt / refine
    n_ref = 0
    pending = 0
    fused = refine == 1 and drifts.size == 1 and n1 <= FUSED_MAX  # Verlet, small chain
    for s in range(n_samples):
        if fused:
            _leapfrog(u, v, a, A, k, kind, inv_m, fext, dt, every)
        for _ in range(0 if fused else every):
            if refine == 1:
                _step(u, v, a, F, inv_m, A, k, kind, fext, dt, kicks, drifts)
                continue
            for j in range(n1):
                u0[j] = u[j]
                v0[j] = v[j]
                a0[j] = a[j]
            if look > 0 and _predict(u, v, A, wmin, look * dt):
                pending = max(pending, look + tail)
            if pending == 0:
                _step(u, v, a, F, inv_m, A, k, kind, fext, dt, kicks, drifts)
                if not _event(u0, u, v0, v, A, wmin):
                    continue
                for j in range(n1):  # undo the coarse step, redo it refined
                    u[j] = u0[j]
                    v[j] = v0[j]
                    a[j] = a0[j]
            for _r in range(refine):
                _step(u, v, a, F, inv_m, A, k, kind, fext, h, kicks, drifts)
            n_ref += 1
            if pending > 0:
                pending -= 1
            if _event(u0, u, v0, v, A, wmin):
                pending = max(pending, tail)
        r = i0 + s
        for j in range(n1):
            out_u[r, j] = u[j]
        if rec_v:
            for j in range(n1):
                out_v[r, j] = v[j]
        out_E[r] = energy_kernel(u, v, m, A, k, fext)
    return n_ref


@njit(cache=False)
def accelerations(u, A, k, kind, inv_m, fext):  # pragma: no cover - compiled
    """Accelerations at u (allocating; for initialisation and tests)."""
    F = np.empty_like(u)
    a = np.empty_like(u)
    _accel(u, A, k, kind, inv_m, fext, F, a)
    return a
