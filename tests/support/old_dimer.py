"""The dimer travelling-wave solver of lwa.exact as it was before the fast normal equations.

Kept (imports made absolute, the anti-resonance search left out) as the reference that
tests/exact/test_waves.py holds the current :func:`lwa.exact.dimer_wave` against: the same
Levenberg-Marquardt iteration with ``J^T J`` formed by a dense product of the full
Jacobian each step and the damped normal equations solved by LU.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from lwa.exact._threads import single_thread
from lwa.validate import check_count, check_k, check_positive

__all__ = ["dimer_wave"]


#: Grids (domain in D, points) of the Fourier search; the best one at the start is used
#: (eps_1 on 40 D: 0.3428458 with 256 and with 384 points).
SEARCH_GRIDS = ((40.0, 256), (32.0, 256))


def _check_eps(eps) -> float:
    e = check_positive(eps, "omega", "a mass ratio > 0")
    return min(e, 1.0 / e)


def _operators(eps, length, n):
    h = length / n
    x = (np.arange(n) - n // 2) * h
    q = 2 * np.pi * np.fft.fftfreq(n, d=h)
    eye = np.eye(n)

    def spec(mult):
        return np.fft.ifft(mult[:, None] * np.fft.fft(eye, axis=0), axis=0).real

    D2 = spec(-(q**2))
    j = np.arange(n)
    refl = (n - j) % n  # (R f)_j = f(-x_j)
    Tp = spec(np.exp(1j * q))
    Tm = spec(np.exp(-1j * q))
    mu = 1.0 / eps
    A = Tp[refl] - (1.0 + mu) * eye + mu * Tm[refl]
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
        d = {
            f: getattr(self, f)
            for f in (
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
        }
        if profile:
            d["xi"] = self.xi.tolist()
            d["strain"] = self.strain.tolist()
        return d


def _peak_and_fwhm(x, y):
    """Peak (value, position) and FWHM of grid values ``y``, by their trigonometric
    interpolant (maximum by bounded Brent, half-maximum crossings by brentq)."""
    from scipy.optimize import brentq, minimize_scalar

    from lwa.exact.monomer import trig_interpolant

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


@lru_cache(maxsize=64)
def _dimer_wave(k, eps, length, n, iterations):
    with single_thread():
        return _dimer_wave_inner(k, eps, length, n, iterations)


def _dimer_wave_inner(k, eps, length, n, iterations, guess=None):
    from lwa.exact.monomer import monomer_wave

    x, D2, A = _operators(eps, length, n)
    edge = (np.abs(x) > 0.5 * length - 3.0).astype(float)
    if guess is None:  # the monomer wave at the speed of the mean mass
        s0 = monomer_wave(k, convergence=False).profile(x) * ((1 + eps) / 2) ** (1 / (k - 1))
    else:
        s0 = np.array(guess, dtype=float)
    nrm = float(s0 @ s0)
    sq = math.sqrt(nrm)

    def fun(z):
        s, c2 = z[:-1], z[-1]
        G = np.maximum(s, 0.0) ** k
        return np.concatenate([c2 * (D2 @ s) - A @ G, edge * s, [(s0 @ s - nrm) / sq]])

    def jac(z):
        s, c2 = z[:-1], z[-1]
        dG = k * np.maximum(s, 0.0) ** (k - 1)
        J = np.zeros((2 * n + 1, n + 1))
        J[:n, :n] = c2 * D2 - A * dG[None, :]
        J[:n, n] = D2 @ s
        J[n + np.arange(n), np.arange(n)] = edge
        J[2 * n, :n] = s0 / sq
        return J

    z = np.append(s0, 1.0)
    E = fun(z)
    f0 = float(E @ E)
    lam = 1e-4
    it = 0
    for it in range(1, iterations + 1):  # noqa: B007
        J = jac(z)
        JTJ = J.T @ J
        g = J.T @ E
        fn = f0
        while lam < 1e10:
            d = np.linalg.solve(JTJ + lam * np.diag(np.diag(JTJ)), -g)
            En = fun(z + d)
            fn = float(En @ En)
            if fn < f0:
                z, E = z + d, En
                lam = max(lam / 5, 1e-14)
                break
            lam *= 5
        if f0 - fn <= 1e-12 * f0 or lam >= 1e10:
            break
        f0 = fn
    s, c2 = z[:-1], float(z[-1])
    lhs = c2 * (D2 @ s)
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
        Levenberg-Marquardt iterations at most.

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
