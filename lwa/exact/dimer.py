"""Travelling waves of the 1:1 dimer and its anti-resonances.

The chain: beads ``n`` even of mass 1 (heavy), ``n`` odd of mass ``eps <= 1`` (light),
contact force ``F(r) = max(r, 0)**k`` (a gap carries no force). A travelling wave has
two strain profiles, ``s_a`` for the contacts (n, n+1) with n even and ``s_b`` for n
odd, ``delta_n(t) = s(n - c t)``:

    c^2 s_a''(xi) = F(s_b(xi-1)) - (1 + 1/eps) F(s_a(xi)) + (1/eps) F(s_b(xi+1)),
    c^2 s_b''(xi) = (1/eps) F(s_a(xi-1)) - (1 + 1/eps) F(s_b(xi)) + F(s_a(xi+1)).

Time reversal maps a solution to ``s_b(xi) = s_a(-xi)``; the solver looks for waves with
that symmetry (which also fixes the translation), one profile ``s = s_a`` and

    c^2 s''(xi) = F(s(1 - xi)) - (1 + 1/eps) F(s(xi)) + (1/eps) F(s(-1 - xi)),

with spectral shifts and derivative on a periodic grid (the reflection is exact on the
grid). The wave is scale-free (``s -> c^(2/(k-1)) s``): the solver fixes the projection
of ``s`` on the initial guess and lets ``c^2`` be an unknown, then rescales to ``c = 1``.

A localized solution exists only at the anti-resonances ``eps_1 > eps_2 > ... -> 0``
(Jayaprakash, Starosvetsky, Vakakis, Peeters, Kerschen, PRE 83, 036606, 2011). The
solver therefore solves the equation *in the least-squares sense* together with the
localization condition ``s = 0`` on the outer 3 D of each side of the domain
(Levenberg-Marquardt on the grid values and ``c^2``). Its outputs:

* ``residual``: max norm of the advance-delay residual of the best localized profile
  over the max of ``c^2 s''``. Zero (round-off) exactly where a localized wave exists;
  it grows linearly with the distance from an anti-resonance. **Unsigned**.
* ``tail_amplitude``: max of ``|s|`` over the outer half of the domain (``|xi| >= L/4``)
  over the peak strain: the plateau the best localized profile keeps in its tails
  (~1e-3 near eps_1; round-off for an exact wave).

The solve stops at the first of: ``iterations`` steps (80 by default); a step that gains
at most 1e-12 of the sum of squares of the residuals (or a damping that reached 1e10);
**stagnation**, the sum of squares fell by at most :data:`STALL_TOLERANCE` (1e-6) of
itself over the last :data:`STALL_ITERATIONS` (5) steps (``_stalled``). Where a
localized wave exists the sum of squares falls to the round-off floor (~1e-17) and the
stop moves the wave by <= 1e-12 relative; where none exists the best localized profile
is the iterate at the stop, and ``residual``, ``tail_amplitude`` are those of that
iterate. Against the 80-step cap the stagnation stop moved them by <= 2e-3 relative on
each grid (the 19 ratios of ``lwa compare --omega 0.05:1:20``, k = 3/2 and 2) and the
best of the two grids by <= 1.5e-3 (132 ratios, k = 3/2 and 2); no "wave / no wave"
verdict changed (``SOLVER_VERSION`` "dimer-lm-3" on; docs/exact.md).

Each Levenberg-Marquardt step assembles ``J^T J`` (its lower triangle) from fixed grid
products in one compiled O(n^2) pass and solves the damped normal equations by Cholesky
(:func:`_normal_operators`, :func:`lwa.exact._kernels.assemble_normal`); the solved
waves of a cold start are kept in a disk cache (:func:`cache_key`; the directory of
:mod:`lwa.symbolic.cell_cache`, ``LWA_CACHE_DIR``, off with ``LWA_NO_CACHE=1``).

Anti-resonances (:func:`antiresonances`): each eps_n is bracketed by a minimum of the
simulated decay (``decay_per_100`` of :func:`lwa.measure.measure_pulse`, the fraction of
amplitude lost per 100 beads; unsigned, ~ (eps - eps_n)^2, so the minima are located by
parabolas through samples around each one, not by a sign change), then located by
minimizing the residual of the best localized profile (bounded Brent, each solve
warm-started from the best so far; the residual is unsigned too). The minima are exact
localized waves: residuals 1.8e-10, 7.9e-10 and 1.1e-9 at eps_1, eps_2, eps_3 for k = 3/2
(docs/exact.md).

Existence at a given ratio: the residual grows linearly with the distance from the
nearest anti-resonance, ``residual ~ R_n |eps - eps_n| / eps_n`` (measured R_n = 0.011,
0.034, 0.048 for n = 1, 2, 3 at k = 3/2 and 0.0019, 0.0035, 0.0040 at k = 2), so a ratio
given to finitely many digits never reaches the round-off residual of the exact
minimum. :data:`lwa.models.exact.DIMER_TOLERANCE` (1e-6) states the scale: it accepts
ratios within 2e-5 relative of an anti-resonance (at least four times the rounding of a
ratio given to 6 significant digits, 5e-6), where the best localized profile keeps a
tail below 1e-4 of its peak.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..validate import check_count, check_k, check_positive
from ._threads import single_thread

__all__ = [
    "DimerWave",
    "dimer_wave",
    "antiresonances",
    "decay_rate",
    "Antiresonance",
    "cache_key",
    "SOLVER_VERSION",
    "STALL_ITERATIONS",
    "STALL_TOLERANCE",
]


#: Grids (domain in D, points) of the Fourier search; the best one at the start is used
#: (eps_1 on 40 D: 0.3428458 with 256 and with 384 points).
SEARCH_GRIDS = ((40.0, 256), (32.0, 256))


def _check_eps(eps) -> float:
    e = check_positive(eps, "omega", "a mass ratio > 0")
    return min(e, 1.0 / e)


@lru_cache(maxsize=4)
def _grid_operators(length, n):
    """The ratio-independent operators of a grid, read-only: ``x``, the spectral second
    derivative ``D2``, the reflected shifts ``Tp R``, ``Tm R`` (``(R f)_j = f(-x_j)``) and
    ``P = D2^T D2``."""
    h = length / n
    x = (np.arange(n) - n // 2) * h
    q = 2 * np.pi * np.fft.fftfreq(n, d=h)
    eye = np.eye(n)

    def spec(mult):
        return np.fft.ifft(mult[:, None] * np.fft.fft(eye, axis=0), axis=0).real

    D2 = spec(-(q**2))
    j = np.arange(n)
    refl = (n - j) % n  # (R f)_j = f(-x_j)
    TpR = spec(np.exp(1j * q))[refl]
    TmR = spec(np.exp(-1j * q))[refl]
    out = (x, D2, TpR, TmR, D2.T @ D2)
    for a in out:
        a.setflags(write=False)
    return out


def _operators(eps, length, n):
    """``x``, ``D2`` and the advance-delay operator ``A = Tp R - (1 + 1/eps) + Tm R / eps``
    of the grid (``x`` and ``D2`` read-only, shared by every ratio)."""
    x, D2, TpR, TmR, _ = _grid_operators(length, n)
    mu = 1.0 / eps
    A = TpR - (1.0 + mu) * np.eye(n) + mu * TmR
    return x, D2, A


@dataclass(frozen=True)
class DimerWave:
    """Best localized travelling wave of the 1:1 dimer (light/heavy = ``epsilon``).

    Attributes
    ----------
    k, epsilon : float
    residual : float
        Max-norm residual of the advance-delay equation over the max of ``c^2 s''``
        (round-off only for an exact localized wave).
    tail_amplitude : float
        ``max |s|`` over ``|xi| >= L/4`` over the peak strain.
    peak_strain : float
        ``B`` at lattice speed ``c = 1`` (maximum of the trigonometric interpolant).
    fwhm_strain, fwhm_force : float
        FWHM (D) of ``s`` and of ``s**k`` around the peak (trigonometric interpolant;
        both kinds of contact have the same profile up to reflection).
    amplitude_constant : float
        ``B / V_s^(2/(k-1))`` with ``V_s = c / sqrt(2k/(1 + eps))`` (tau of eq4).
    length, n, iterations : float, int, int
        Domain (D), grid points, Levenberg-Marquardt iterations done (at most the cap;
        fewer at convergence or stagnation, see :mod:`lwa.exact.dimer`).
    xi, strain : ndarray
        The profile ``s_a`` at ``c = 1`` (``s_b(xi) = s_a(-xi)``).
    """

    k: float
    epsilon: float
    residual: float
    tail_amplitude: float
    peak_strain: float
    fwhm_strain: float
    fwhm_force: float
    amplitude_constant: float
    length: float
    n: int
    iterations: int
    xi: np.ndarray = field(default=None, repr=False)
    strain: np.ndarray = field(default=None, repr=False)

    def profile_at(self, xi, Vs: float = 1.0) -> np.ndarray:
        """``s_a`` at ``xi`` (D, relative to its peak) for rescaled speed ``Vs``."""
        c = float(Vs) * math.sqrt(2 * self.k / (1 + self.epsilon))
        i = int(np.argmax(self.strain))
        base = np.interp(np.asarray(xi, float) + self.xi[i], self.xi, self.strain, 0, 0)
        return base * c ** (2 / (self.k - 1))

    def to_dict(self, profile: bool = False) -> dict:
        """JSON-ready dict."""
        d = {f: getattr(self, f) for f in _FIELDS}
        if profile:
            d["xi"] = self.xi.tolist()
            d["strain"] = self.strain.tolist()
        return d


def _peak_and_fwhm(x, y):
    """Peak (value, position) and FWHM of grid values ``y``, by their trigonometric
    interpolant (maximum by bounded Brent, half-maximum crossings by brentq)."""
    from scipy.optimize import brentq, minimize_scalar

    from .monomer import trig_interpolant

    h = x[1] - x[0]
    f = trig_interpolant(y, h)
    i = int(np.argmax(y))
    r = minimize_scalar(
        lambda t: -f(t)[0], bounds=(x[i] - h, x[i] + h), method="bounded", options={"xatol": 1e-12}
    )
    xp, B = float(r.x), float(-r.fun)
    half = 0.5 * B
    lo = i
    while lo > 0 and y[lo] >= half:
        lo -= 1
    hi = i
    while hi < y.size - 1 and y[hi] >= half:
        hi += 1
    g = lambda t: f(t)[0] - half  # noqa: E731
    xl = brentq(g, x[lo], x[lo + 1] if x[lo + 1] < xp else xp, xtol=1e-13)
    xr = brentq(g, x[hi - 1] if x[hi - 1] > xp else xp, x[hi], xtol=1e-13)
    return B, xp, float(xr - xl)


#: Version of the dimer solver and of its disk-cache entries (part of :func:`cache_key`;
#: bump on any change of what a solve returns).
SOLVER_VERSION = "dimer-lm-3"

#: The scalar fields of a DimerWave (its JSON form and its disk-cache entries).
_FIELDS = (
    "k",
    "epsilon",
    "residual",
    "tail_amplitude",
    "peak_strain",
    "fwhm_strain",
    "fwhm_force",
    "amplitude_constant",
    "length",
    "n",
    "iterations",
)


def cache_key(k: float, eps: float, length: float, n: int, iterations: int) -> str:
    """Hex digest of one cold-start solve (the key of its disk-cache entry).

    The exact inputs (``repr`` of the floats, so two ratios that differ in the last bit
    have different entries), :data:`SOLVER_VERSION` and the package version.

    Examples
    --------
    >>> cache_key(1.5, 0.5, 40.0, 256, 80) == cache_key(1.5, 0.5, 32.0, 256, 80)
    False
    """
    import hashlib

    from .. import __version__

    text = repr(
        ("dimer wave", float(k), float(eps), float(length), int(n), int(iterations))
        + (SOLVER_VERSION, __version__)
    )
    return hashlib.sha256(text.encode()).hexdigest()


def _from_entry(entry, key_fields) -> DimerWave | None:
    """The wave of a disk-cache entry, or None when it is not one of ``key_fields``."""
    try:
        d = {f: entry[f] for f in _FIELDS}
        if (d["k"], d["epsilon"], d["length"], d["n"]) != key_fields:
            return None
        x = np.asarray(entry["xi"], dtype=float)
        s = np.asarray(entry["strain"], dtype=float)
        if x.shape != (d["n"],) or s.shape != (d["n"],):
            return None
    except (KeyError, TypeError, ValueError):
        return None
    x.setflags(write=False)
    s.setflags(write=False)
    return DimerWave(**d, xi=x, strain=s)


@lru_cache(maxsize=64)
def _dimer_wave(k, eps, length, n, iterations):
    """One cold-start solve, through the disk cache of :mod:`lwa.symbolic.cell_cache`'s
    directory (``LWA_CACHE_DIR``; ``LWA_NO_CACHE=1`` turns it off)."""
    from ..symbolic import cell_cache

    use_cache = cell_cache.enabled()
    if use_cache:
        digest = cache_key(k, eps, length, n, iterations)
        entry = cell_cache.load_json(digest)
        if entry is not None:
            w = _from_entry(entry, (float(k), float(eps), float(length), int(n)))
            if w is not None:
                return w
    with single_thread():
        w = _dimer_wave_inner(k, eps, length, n, iterations)
    if use_cache:
        cell_cache.store_json(digest, w.to_dict(profile=True))
    return w


@lru_cache(maxsize=8)
def _normal_operators(eps, length, n):
    """:func:`_operators` and the products the normal equations need, read-only.

    With ``M = c^2 D2 - A diag(F'(s))`` (the Jacobian's block in the grid values),
    ``M^T M = c^4 P - c^2 (Q diag(F') + diag(F') Q^T) + diag(F') R diag(F')`` with
    ``P = D2^T D2``, ``Q = D2^T A``, ``R = A^T A`` fixed on the grid: each
    Levenberg-Marquardt step assembles ``J^T J`` in O(n^2) instead of O(n^3). Returned:
    ``x, D2, A, D2^T, A^T`` and, for :func:`lwa.exact._kernels.assemble_normal`,
    ``(P + P^T)/2, Q, Q^T, (R + R^T)/2`` (C-contiguous).
    """
    x, D2, A = _operators(eps, length, n)
    P = _grid_operators(length, n)[4]
    Q, R = D2.T @ A, A.T @ A
    Ps, Rs = 0.5 * (P + P.T), 0.5 * (R + R.T)
    out = (x, D2, A, D2.T.copy(), A.T.copy(), Ps, Q, Q.T.copy(), Rs)
    for a in out:
        a.setflags(write=False)
    return out


def _damped_solve(H, lam, g, work):
    """``(H + lam diag(H)) d = -g`` for symmetric positive semi-definite ``H`` given by
    its lower triangle (:func:`lwa.exact._kernels.assemble_normal`): Cholesky (LAPACK
    ``potrf``/``potrs`` on the transposed, Fortran-ordered view, no copy), LU where the
    damped matrix is not numerically positive definite. ``work``: scratch of H's shape.
    """
    from scipy.linalg import lapack

    from ._kernels import mirror_lower

    np.copyto(work, H)
    i = np.arange(H.shape[0])
    work[i, i] *= 1.0 + lam
    # work.T is Fortran-ordered; its upper triangle is the lower one of work
    c, info = lapack.dpotrf(work.T, lower=0, overwrite_a=1, clean=0)
    if info == 0:
        d, info = lapack.dpotrs(c, -g, lower=0)
        if info == 0:
            return d
    np.copyto(work, H)
    mirror_lower(work)
    work[i, i] *= 1.0 + lam
    return np.linalg.solve(work, -g)


#: Stagnation stop of the Levenberg-Marquardt solve: it stops once the sum of squares
#: fell by at most ``STALL_TOLERANCE`` of itself over the last ``STALL_ITERATIONS``
#: iterations (``_stalled``).
STALL_ITERATIONS = 5
STALL_TOLERANCE = 1e-6


def _stalled(f_hist) -> bool:
    """True when the sum of squares stagnates: ``f[-1 - m] - f[-1] <= tol * f[-1]`` with
    ``m = STALL_ITERATIONS``, ``tol = STALL_TOLERANCE`` (``f_hist``: the sum of squares at
    the start and after each iteration; False while there are fewer than ``m`` steps).

    Examples
    --------
    >>> _stalled([1.0, 0.5, 0.4, 0.3, 0.2, 0.1])
    False
    >>> _stalled([1.0, 0.3, 0.3 - 1e-8, 0.3 - 2e-8, 0.3 - 3e-8, 0.3 - 4e-8, 0.3 - 5e-8])
    True
    """
    m = STALL_ITERATIONS
    return len(f_hist) > m and f_hist[-1 - m] - f_hist[-1] <= STALL_TOLERANCE * f_hist[-1]


def _dimer_wave_inner(k, eps, length, n, iterations, guess=None, trace=None):
    """One Levenberg-Marquardt solve from ``guess`` (default: the scaled monomer wave).

    ``trace``: a list, if given, receives the sum of squares at the start and after each
    iteration (the sequence :func:`_stalled` tests).
    """
    from ._kernels import assemble_normal
    from .monomer import monomer_wave

    x, D2, A, D2T, AT, Ps, Q, QT, Rs = _normal_operators(eps, length, n)
    edge = (np.abs(x) > 0.5 * length - 3.0).astype(float)
    if guess is None:  # the monomer wave at the speed of the mean mass
        s0 = monomer_wave(k, convergence=False).profile(x) * ((1 + eps) / 2) ** (1 / (k - 1))
    else:
        s0 = np.array(guess, dtype=float)
    nrm = float(s0 @ s0)
    sq = math.sqrt(nrm)
    u = s0 / sq

    def fun(z):
        # the residuals (rows: equation, edge, norm) and D2 s (reused by normal)
        s, c2 = z[:-1], z[-1]
        G = np.maximum(s, 0.0) ** k
        b = D2 @ s
        E = np.empty(2 * n + 1)
        E[:n] = c2 * b - A @ G
        E[n : 2 * n] = edge * s
        E[2 * n] = (s0 @ s - nrm) / sq
        return E, b

    H = np.empty((n + 1, n + 1))
    work = np.empty((n + 1, n + 1))

    def normal(z, E, b):
        # J^T J (lower triangle, into H) and J^T E of the least-squares system fun
        s, c2 = z[:-1], z[-1]
        dG = k * np.maximum(s, 0.0) ** (k - 1)
        Mb = c2 * (D2T @ b) - dG * (AT @ b)
        assemble_normal(Ps, Q, QT, Rs, u, edge, dG, float(c2), Mb, float(b @ b), H)
        E1 = E[:n]
        g = np.empty(n + 1)
        g[:n] = c2 * (D2T @ E1) - dG * (AT @ E1) + edge * E[n : 2 * n] + u * E[2 * n]
        g[n] = b @ E1
        return g

    z = np.append(s0, 1.0)
    E, b = fun(z)
    f0 = float(E @ E)
    f_hist = [] if trace is None else trace  # the sum of squares: start, each iteration
    f_hist.append(f0)
    lam = 1e-4
    it = 0
    for it in range(1, iterations + 1):  # noqa: B007
        g = normal(z, E, b)
        fn = f0
        while lam < 1e10:
            d = _damped_solve(H, lam, g, work)
            En, bn = fun(z + d)
            fn = float(En @ En)
            if fn < f0:
                z, E, b = z + d, En, bn
                lam = max(lam / 5, 1e-14)
                break
            lam *= 5
        if f0 - fn <= 1e-12 * f0 or lam >= 1e10:
            break
        f_hist.append(fn)
        if _stalled(f_hist):
            break
        f0 = fn
    s, c2 = z[:-1], float(z[-1])
    lhs = c2 * b
    res = float(np.max(np.abs(E[:n])) / np.max(np.abs(lhs)))
    s1 = s / c2 ** (1 / (k - 1))
    B, _, fw_s = _peak_and_fwhm(x, s1)
    _, _, fw_f = _peak_and_fwhm(x, np.maximum(s1, 0) ** k)
    tail = float(np.max(np.abs(s1[np.abs(x) >= 0.25 * length])) / B)
    Vs = 1.0 / math.sqrt(2 * k / (1 + eps))
    s1.setflags(write=False)
    x.setflags(write=False)
    return DimerWave(
        k=k,
        epsilon=eps,
        residual=res,
        tail_amplitude=tail,
        peak_strain=B,
        fwhm_strain=fw_s,
        fwhm_force=fw_f,
        amplitude_constant=B / Vs ** (2 / (k - 1)),
        length=float(length),
        n=int(n),
        iterations=it,
        xi=x,
        strain=s1,
    )


def dimer_wave(
    k: float = 1.5,
    omega: float = 0.3428458,
    *,
    length: float | None = None,
    n: int | None = None,
    iterations: int = 80,
) -> DimerWave:
    """Best localized travelling wave of the 1:1 dimer (see the module docstring).

    Parameters
    ----------
    k : float
        Contact exponent (> 1).
    omega : float
        Mass ratio; ``min(omega, 1/omega)`` is used (the chain is the same).
    length, n : float, int, optional
        Domain (D) and grid points. Default: the best (smallest residual) of
        :data:`SEARCH_GRIDS` (the cold start falls into a wrong basin on some grids).
    iterations : int
        Levenberg-Marquardt iterations at most (the solve stops earlier at convergence or
        stagnation; see the module docstring).

    Examples
    --------
    >>> w = dimer_wave(1.5, 0.3428458)        # eps_1 of Hertz contacts
    >>> w.residual < 1e-8, round(w.fwhm_strain, 5), round(w.amplitude_constant, 5)
    (True, 3.24051, 3.26656)
    """
    k = check_k(k)
    eps = _check_eps(omega)
    if eps == 1.0:
        raise ValueError("omega=1 is the monomer; use lwa.exact.monomer_wave")
    iterations = check_count(iterations, "iterations", minimum=1)
    if length is None and n is None:
        # the cold start can fall into a wrong basin on one grid (residual ~1e-2, like a
        # ratio far from any anti-resonance: measured for eps_2 on 40 D / 256 points),
        # so the best of all grids is returned
        return min(
            (_dimer_wave(k, eps, L, m, iterations) for L, m in SEARCH_GRIDS),
            key=lambda w: w.residual,
        )
    length = check_positive(40.0 if length is None else length, "length")
    n = check_count(256 if n is None else n, "n", minimum=64)
    return _dimer_wave(k, eps, length, n, iterations)


# -- anti-resonances by direct simulation ---------------------------------------------------
@lru_cache(maxsize=1024)
def decay_rate(k: float, eps: float, beads: int = 250) -> float:
    """``decay_per_100`` of the simulated dimer pulse (:func:`lwa.measure.measure_pulse`).

    The relative loss of peak strain per 100 beads of the pulse launched by a kick of a
    heavy bead (mass 1) into the chain (1, eps); ~1e-8 (the measurement floor) at an
    anti-resonance, ~ 12 (eps - eps_1)^2 near eps_1 for k = 3/2.
    """
    from ..measure.pulse import measure_pulse

    return float(measure_pulse(float(eps), k=float(k), beads=int(beads)).decay_per_100)


@dataclass(frozen=True)
class Antiresonance:
    """One anti-resonance ``eps_n`` (light/heavy) and how it was found.

    Attributes
    ----------
    n : int
        Index (1 = the largest).
    epsilon : float
        The anti-resonance: the minimizer of the Fourier least-squares residual
        (``method="fourier"``) or the simulated-decay vertex (``method="simulation"``).
    residual : float
        Residual of the best localized profile at ``epsilon`` (:func:`dimer_wave` on the
        search grid); NaN for ``method="simulation"``.
    epsilon_simulation : float
        Vertex of the parabola through ``decay_per_100`` around the minimum.
    decay_per_100 : float
        The simulated decay at ``epsilon_simulation`` (measurement floor ~1e-7).
    width : float
        Half-width of the final simulated stencil.
    method : str
    """

    n: int
    epsilon: float
    residual: float
    epsilon_simulation: float
    decay_per_100: float
    width: float
    method: str

    def to_dict(self) -> dict:
        return {
            "n": self.n,
            "epsilon": self.epsilon,
            "measure": "residual" if self.method == "fourier" else "decay_per_100",
            "residual": None if math.isnan(self.residual) else self.residual,
            "epsilon_simulation": self.epsilon_simulation,
            "decay_per_100": self.decay_per_100,
            "width": self.width,
            "method": self.method,
        }


#: decay_per_100 below which a refined minimum counts as an anti-resonance (the
#: measurement floor is ~2e-7; the non-resonant local minima sit at ~0.1).
DECAY_THRESHOLD = 1e-4


def _parabola(k, e0, width, points, beads):
    es = e0 + width * np.linspace(-1, 1, points)
    d = np.array([decay_rate(k, float(e), beads) for e in es])
    a, b, _ = np.polyfit(es, d, 2)
    if a > 0 and abs(-b / (2 * a) - e0) <= width:
        return float(-b / (2 * a)), float(a)
    return float(es[int(np.argmin(d))]), float(a)


def _refine(k, e0, width, beads=250):
    # two 5-point rounds (stencil half-width: the grid spacing, then a quarter of it),
    # then a 9-point parabola of half-width 0.4 % of eps (decay ~ 1e-5 at its ends for
    # k = 3/2, far above the ~2e-7 floor)
    e0, _ = _parabola(k, e0, width, 5, beads)
    e0, _ = _parabola(k, e0, width / 4, 5, beads)
    w = min(width / 8, 0.004 * e0)
    e0, a = _parabola(k, e0, w, 9, beads)
    return e0, w, a


#: Residual below which the Fourier minimum counts as an exact localized wave.
FOURIER_TOLERANCE = 1e-7


def _fourier_min(k, e0, lo, hi):
    """Bounded Brent on the residual, each solve warm-started from the best one so far.

    The cold start (the monomer wave as guess) falls into a wrong basin on some grids
    (measured: eps_2 on 40 D / 256 points, eps_3 on 32 D / 256 points), so the start
    is the best of the grids of :data:`SEARCH_GRIDS` at the simulated vertex ``e0``.
    """
    from scipy.optimize import minimize_scalar

    with single_thread():
        starts = [(_dimer_wave(k, e0, L, n, 80), L, n) for L, n in SEARCH_GRIDS]
        w0, L, n = min(starts, key=lambda t: t[0].residual)
        best = {"res": w0.residual, "s": np.array(w0.strain)}

        def f(e):
            w = _dimer_wave_inner(k, float(e), L, n, 80, guess=best["s"])
            if w.residual < best["res"]:
                best["res"], best["s"] = w.residual, np.array(w.strain)
            return w.residual

        r = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 2e-8})
    return float(r.x), float(r.fun), (L, n)


def antiresonances(
    k: float = 1.5, count: int = 3, *, method: str = "fourier", beads: int = 250
) -> list[Antiresonance]:
    """The ``count`` largest anti-resonant mass ratios ``eps_n < 1`` of the 1:1 dimer.

    Method: ``decay_per_100`` of the simulated pulse (:func:`decay_rate`) on a
    logarithmic grid of 32 ratios in ``[0.03, 0.7]``; each interior local minimum is
    refined by parabolas through the decay (:func:`_refine`) and kept if the decay at
    the vertex is below :data:`DECAY_THRESHOLD` (``method="simulation"`` stops here).
    ``method="fourier"`` then minimizes the residual of the best localized profile
    (:func:`dimer_wave` on the best of :data:`SEARCH_GRIDS`) over ``eps`` within +-1/4 of the grid
    spacing of the simulated vertex (bounded Brent, ``xatol`` 2e-8); the minimum is
    accepted if the residual is below :data:`FOURIER_TOLERANCE` (else ValueError).
    Both measures are unsigned (the decay vanishes quadratically, the residual
    linearly), so these are minimum searches, not sign-change roots.

    Examples
    --------
    >>> [round(a.epsilon, 6) for a in antiresonances(1.5, 1)]  # doctest: +SKIP
    [0.342846]
    """
    k = check_k(k)
    count = check_count(count, "count", minimum=1, maximum=6)
    if method not in ("fourier", "simulation"):
        raise ValueError(f"method={method!r} is not allowed; use 'fourier' or 'simulation'")
    grid = np.geomspace(0.03, 0.7, 32)
    d = np.array([decay_rate(k, float(e), beads) for e in grid])
    mins = [i for i in range(1, grid.size - 1) if d[i] < d[i - 1] and d[i] <= d[i + 1]]
    out = []
    for i in sorted(mins, key=lambda i: -grid[i]):
        width = 0.5 * (grid[i + 1] - grid[i - 1])
        e, w, _ = _refine(k, float(grid[i]), float(width), beads=beads)
        dec = decay_rate(k, e, beads)
        if not dec < DECAY_THRESHOLD:
            continue
        eps, res = e, math.nan
        if method == "fourier":
            eps, res, _ = _fourier_min(k, e, e - width / 4, e + width / 4)
            if not res < FOURIER_TOLERANCE:
                raise ValueError(
                    f"k={k:g}: the Fourier search near eps = {e:.6f} reached residual "
                    f"{res:.2g} only (> {FOURIER_TOLERANCE:g}); use method='simulation'"
                )
        out.append(Antiresonance(len(out) + 1, eps, res, e, dec, w, method))
        if len(out) == count:
            break
    if len(out) < count:
        raise ValueError(
            f"count={count} is not allowed for k={k:g}: only {len(out)} anti-resonances "
            "found for light/heavy in [0.03, 0.7]"
        )
    return out
