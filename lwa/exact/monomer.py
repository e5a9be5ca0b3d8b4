"""The exact solitary wave of the uniform chain, for any contact exponent k > 1.

The strain ``r_n(t) = r(n - c t)`` (overlap/D of contact n, ``xi`` in units of D) of a
travelling wave of the uniform chain (unit masses, contact force ``F(r) = r**k``)
solves the advance-delay equation

    c^2 r''(xi) = F(r(xi+1)) - 2 F(r(xi)) + F(r(xi-1)).

In Fourier space (``r^`` at wavenumber q) the second difference is ``-4 sin^2(q/2)`` and
``d^2/dxi^2`` is ``-q^2``, so the equation is the fixed point

    r = c^-2 Lambda * r^k,    Lambda^(q) = (sin(q/2) / (q/2))^2,

with ``Lambda(x) = max(0, 1 - |x|)`` the tent (a convolution, exact for every q, no
q = 0 exception). It is solved on a periodic grid of ``n`` points over a domain of
length ``length`` (D) by the Petviashvili iteration (Ahnert & Pikovsky, PRE 79, 026209,
2009) and then polished by Newton's method on the even grid values (the translation
mode is odd, so the even problem is regular) to round-off. The wave is unique up to
the scaling ``r -> c^(2/(k-1)) r`` (English & Pego, Proc. AMS 133, 1763, 2005): it is
computed at ``c = 1`` and scaled.

Conventions
-----------
* ``xi`` in D, peak at ``xi = 0``; the profile is even.
* The residual is the max norm of ``c^2 r'' - (F(r(xi+1)) - 2F(r) + F(r(xi-1)))``
  (spectral derivative and shifts) over the max of the two terms.
* ``amplitude_constant`` is ``B / V_s^(2/(k-1))`` with ``B`` the peak strain and
  ``V_s = c / sqrt(2k/(m1 + m2)) = c / sqrt(k)`` (masses 1, 1; the rescaled time tau of
  eq4, :func:`lwa.theory.rescaled_speed`), exactly as :mod:`lwa.compare` measures it;
  with the scaling it is ``B(c=1) k^(1/(k-1))``.
* ``energy`` is the energy of the wave of lattice speed ``c = 1`` (unit masses, unit
  stiffness, D = 1): ``integral of v^2/2 + r^(k+1)/(k+1) dxi`` with the bead velocity
  ``v(xi) = (1/c) integral_{xi-1}^{xi} F(r) ds``; it scales as ``c^(2(k+1)/(k-1))``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..validate import check_count, check_k, check_positive
from ._threads import single_thread

__all__ = ["MonomerWave", "monomer_wave", "solve_monomer", "default_grid"]


def default_grid(k: float) -> tuple[float, int]:
    """Domain length (D) and grid points that resolve the wave to round-off.

    The tail decays like ``exp(-a k^|xi|)``. Measured (k = 3/2): the FWHM error of the
    domain of length L is 1.6e-3, 5.4e-6, 2.6e-9, 1.2e-13 for L = 4, 5, 6, 7 D and
    round-off from L = 8 D (k = 2: from L = 6 D). The half-length used,
    ``max(4, 1 + 4.5 log(3/2)/log k)`` D, has a margin of >= 1.5 D over that (6 D
    half-length for k = 3/2); the spacing is 1/16 D (k <= 2.5; k/40 D above: the force
    profile r**k narrows) or finer (n a power of two), the
    spectrum decays exponentially (see the convergence tests).
    """
    k = check_k(k)
    half = max(4.0, 1.0 + 4.5 * math.log(1.5) / math.log(k))
    half = min(half, 64.0)
    length = 2.0 * math.ceil(half)
    n = int(2 ** math.ceil(math.log2(16 * max(1.0, k / 2.5) * length)))
    return float(length), n


def _grid(length, n):
    h = length / n
    x = (np.arange(n) - n // 2) * h
    q = 2 * np.pi * np.fft.fftfreq(n, d=h)
    return x, q


def _kernel(q):
    return np.sinc(q / (2 * np.pi)) ** 2  # (sin(q/2)/(q/2))^2


def _F(r, k):
    return np.maximum(r, 0.0) ** k


def solve_monomer(
    k: float,
    length: float | None = None,
    n: int | None = None,
    *,
    tol: float = 1e-13,
    max_petviashvili: int = 400,
    max_newton: int = 12,
) -> tuple[np.ndarray, np.ndarray, dict]:
    """Strain profile of the wave of lattice speed ``c = 1`` on a periodic grid.

    Parameters
    ----------
    k : float
        Contact exponent (> 1).
    length, n : float, int, optional
        Domain length (D) and number of grid points (even); default :func:`default_grid`.
    tol : float
        Newton stops when the update's max norm is below ``tol`` times the peak.

    Returns
    -------
    x, r : ndarray
        Grid (D, peak at x = 0, index ``n // 2``) and strain.
    info : dict
        ``petviashvili_iterations``, ``newton_iterations``, ``stabilizer`` (the
        Petviashvili factor, 1 at convergence).

    Examples
    --------
    >>> x, r, info = solve_monomer(1.5)
    >>> round(float(r.max()), 10)
    1.4873593743
    """
    k = check_k(k)
    L0, n0 = default_grid(k)
    length = L0 if length is None else check_positive(length, "length")
    n = n0 if n is None else check_count(n, "n", minimum=16)
    if n % 2:
        raise ValueError(f"n={n!r} is not allowed; give an even number of grid points")
    x, q = _grid(length, n)
    K = _kernel(q)
    gamma = k / (k - 1.0)
    r = 1.5 * np.exp(-(x**2) / 1.5)
    M = math.nan
    it = 0
    for it in range(1, max_petviashvili + 1):  # noqa: B007
        T = np.fft.ifft(K * np.fft.fft(_F(r, k))).real
        M = float(np.dot(r, r) / np.dot(r, T))
        new = M**gamma * T
        done = np.max(np.abs(new - r)) < 1e-6 * np.max(new)
        r = new
        if done:
            break
    # Newton on the even values r_j = r_{n-j} (translation mode odd: regular problem)
    j0 = n // 2
    m = n // 2 + 1  # unknowns: x = 0, h, ..., L/2
    idx = (j0 + np.arange(m)) % n
    # expansion P: even vector from the half (x_m and -x_m share a value)
    cols = np.arange(n)
    half_index = np.abs(cols - j0)
    half_index = np.where(half_index > n // 2, n - half_index, half_index)
    kern = np.fft.ifft(K).real  # circulant first column: C[i, j] = kern[(i - j) % n]
    C = kern[(idx[:, None] - cols[None, :]) % n]  # the rows of the unknowns only
    Cfold = C[:, idx].copy()  # column of x_m, plus that of -x_m for 0 < m < n/2
    Cfold[:, 1 : m - 1] += C[:, (j0 - np.arange(1, m - 1)) % n]
    newton = 0
    for newton in range(1, max_newton + 1):  # noqa: B007
        T = np.fft.ifft(K * np.fft.fft(_F(r, k))).real
        G = r - T
        dF = k * np.maximum(r, 0.0) ** (k - 1.0)
        J = -Cfold * dF[idx][None, :]  # d T_i / d y_m = (folded C)[i, m] F'(y_m)
        J[np.arange(m), np.arange(m)] += 1.0
        dy = np.linalg.solve(J, -G[idx])
        r = r + dy[half_index]
        if np.max(np.abs(dy)) < tol * np.max(r):
            break
    return x, r, {"petviashvili_iterations": it, "newton_iterations": newton, "stabilizer": M}


def _spectral(r, q, mult):
    return np.fft.ifft(mult * np.fft.fft(r)).real


def residual(x, r, k, c=1.0) -> float:
    """Max-norm residual of the advance-delay equation over the max of its terms."""
    q = 2 * np.pi * np.fft.fftfreq(x.size, d=x[1] - x[0])
    lhs = c**2 * _spectral(r, q, -(q**2))
    Fh = np.fft.fft(_F(r, k))
    rhs = np.fft.ifft(Fh * (2 * np.cos(q) - 2)).real
    scale = max(np.max(np.abs(lhs)), np.max(np.abs(rhs)))
    return float(np.max(np.abs(lhs - rhs)) / scale)


def trig_interpolant(values, h):
    """Value and derivative of the trigonometric interpolant of periodic grid data (grid
    ``(j - n/2) h``), as a function of x (scalar or array): ``f(x) -> (value, dvalue/dx)``.
    The Nyquist mode of an even grid is taken as a cosine (a real interpolant)."""
    values = np.asarray(values, dtype=float)
    n = values.size
    coef = np.fft.fft(values) / n
    q = 2 * np.pi * np.fft.fftfreq(n, d=h)
    if n % 2 == 0:  # the Nyquist mode as a cosine
        coef = coef.copy()
        coef[n // 2] *= 0.5
        coef = np.append(coef, coef[n // 2])
        q = np.append(q, -q[n // 2])
    x0 = -(n // 2) * h

    def f(x):
        ph = np.exp(1j * np.outer(np.ravel(x) - x0, q))
        val = (ph @ coef).real.reshape(np.shape(x))
        der = (ph @ (1j * q * coef)).real.reshape(np.shape(x))
        return val, der

    return f


def _half_width(f, peak, right):
    """The half-maximum crossing of an even, decreasing-from-0 profile ``f`` (value and
    derivative, :func:`trig_interpolant`): a bracket by steps of 1.5, then Newton steps
    kept inside the bracket (bisection otherwise) to 4e-16 relative."""
    lo, hi = 0.0, 0.5
    while f(hi)[0] > 0.5 * peak:
        lo, hi = hi, hi * 1.5
        if hi > right:
            return math.nan
    x = 0.5 * (lo + hi)
    for _ in range(200):
        v, d = f(x)
        g = float(v) - 0.5 * peak
        if g == 0:
            break
        lo, hi = (x, hi) if g > 0 else (lo, x)
        xn = x - g / float(d) if d != 0 else 0.5 * (lo + hi)
        if not lo < xn < hi:
            xn = 0.5 * (lo + hi)
        done = abs(xn - x) <= 4e-16 * max(1.0, abs(x))
        x = xn
        if done:
            break
    return float(x)


@dataclass(frozen=True)
class MonomerWave:
    """The exact solitary wave of the uniform chain at lattice speed ``c = 1``.

    Attributes
    ----------
    k : float
        Contact exponent.
    peak_strain : float
        ``B`` at ``c = 1`` (overlap/D).
    fwhm_strain, fwhm_force : float
        FWHM (D) of the strain ``r`` and of the contact force ``r**k`` (scale-free).
    amplitude_constant : float
        ``B / V_s^(2/(k-1))`` in the rescaled time tau of eq4 (masses 1, 1).
    energy : float
        Energy of the wave at ``c = 1`` (see the module conventions).
    residual : float
        Max-norm residual of the advance-delay equation over the max of its terms.
    length, n : float, int
        Domain length (D) and grid points used.
    convergence : dict
        Relative change of ``fwhm_strain``, ``fwhm_force``, ``peak_strain`` on doubling
        the resolution (``"resolution"``) and on a 1.5x longer domain (``"length"``),
        and the strain at the domain edge over the peak (``"edge"``).
    xi, strain : ndarray
        The profile on the grid (D, overlap/D at c = 1).
    """

    k: float
    peak_strain: float
    fwhm_strain: float
    fwhm_force: float
    amplitude_constant: float
    energy: float
    residual: float
    length: float
    n: int
    convergence: dict = field(default_factory=dict)
    xi: np.ndarray = field(default=None, repr=False)
    strain: np.ndarray = field(default=None, repr=False)

    def profile(self, xi, c: float = 1.0) -> np.ndarray:
        """Strain of the wave of lattice speed ``c`` at ``xi`` (D), spectrally interpolated."""
        xi = np.asarray(xi, dtype=float)
        h = self.xi[1] - self.xi[0]
        f = trig_interpolant(self.strain, h)
        inside = np.abs(xi) <= 0.5 * self.length
        out = np.zeros(xi.shape)
        if np.any(inside):
            out[inside] = f(xi[inside])[0]
        return np.maximum(out, 0.0) * c ** (2.0 / (self.k - 1.0))

    def profile_at(self, xi, Vs: float = 1.0) -> np.ndarray:
        """Strain at ``xi`` (D) of the wave of rescaled speed ``Vs`` (eq4's tau, masses 1, 1).

        ``V_s = c / sqrt(k)``, so this is :meth:`profile` at ``c = Vs sqrt(k)``.
        """
        return self.profile(xi, float(Vs) * math.sqrt(self.k))

    def to_dict(self, profile: bool = False) -> dict:
        """JSON-ready dict (the profile arrays only if ``profile=True``)."""
        d = {
            "k": self.k,
            "peak_strain": self.peak_strain,
            "fwhm_strain": self.fwhm_strain,
            "fwhm_force": self.fwhm_force,
            "amplitude_constant": self.amplitude_constant,
            "energy": self.energy,
            "residual": self.residual,
            "length": self.length,
            "n": self.n,
            "convergence": dict(self.convergence),
        }
        if profile:
            d["xi"] = self.xi.tolist()
            d["strain"] = self.strain.tolist()
        return d


def _quantities(x, r, k):
    h = x[1] - x[0]
    j0 = x.size // 2
    B = float(r[j0])
    f = trig_interpolant(r, h)
    right = 0.5 * x.size * h
    fs = 2 * _half_width(f, B, right)
    fk = trig_interpolant(_F(r, k), h)
    ff = 2 * _half_width(fk, B**k, right)
    return B, fs, ff


def _energy(x, r, k):
    h = x[1] - x[0]
    q = 2 * np.pi * np.fft.fftfreq(x.size, d=h)
    # v^ = F^ (1 - e^{-iq}) / (iq), limit 1 at q = 0 (c = 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        mult = np.where(q == 0, 1.0, (1 - np.exp(-1j * q)) / (1j * np.where(q == 0, 1, q)))
    v = np.fft.ifft(np.fft.fft(_F(r, k)) * mult).real
    return float(h * np.sum(0.5 * v**2 + np.maximum(r, 0) ** (k + 1) / (k + 1)))


@lru_cache(maxsize=128)
def _monomer_wave(k: float, length, n, convergence: bool) -> MonomerWave:
    with single_thread():
        return _monomer_wave_inner(k, length, n, convergence)


def _monomer_wave_inner(k: float, length, n, convergence: bool) -> MonomerWave:
    L0, n0 = default_grid(k)
    length = L0 if length is None else length
    n = n0 if n is None else n
    x, r, _ = solve_monomer(k, length, n)
    B, fs, ff = _quantities(x, r, k)
    conv = {}
    if convergence:
        xr, rr, _ = solve_monomer(k, length, 2 * n)
        xl, rl, _ = solve_monomer(k, 1.5 * length, int(2 * round(0.75 * n)))
        Br, fsr, ffr = _quantities(xr, rr, k)
        Bl, fsl, ffl = _quantities(xl, rl, k)
        conv = {
            "resolution": {
                "n": 2 * n,
                "fwhm_strain": (fsr - fs) / fs,
                "fwhm_force": (ffr - ff) / ff,
                "peak_strain": (Br - B) / B,
            },
            "length": {
                "length": 1.5 * length,
                "fwhm_strain": (fsl - fs) / fs,
                "fwhm_force": (ffl - ff) / ff,
                "peak_strain": (Bl - B) / B,
            },
            "edge": float(np.max(np.abs(r[[0, -1]])) / B),
        }
    x.setflags(write=False)
    r.setflags(write=False)
    return MonomerWave(
        k=k,
        peak_strain=B,
        fwhm_strain=fs,
        fwhm_force=ff,
        amplitude_constant=B * k ** (1.0 / (k - 1.0)),
        energy=_energy(x, r, k),
        residual=residual(x, r, k),
        length=float(length),
        n=int(n),
        convergence=conv,
        xi=x,
        strain=r,
    )


def monomer_wave(
    k: float = 1.5, *, length: float | None = None, n: int | None = None, convergence=True
) -> MonomerWave:
    """The exact solitary wave of the uniform chain (cached on its arguments).

    Parameters
    ----------
    k : float
        Contact exponent (> 1; ``"3/2"`` accepted).
    length, n : optional
        Domain length (D) and grid points; default :func:`default_grid`.
    convergence : bool
        Also solve at twice the resolution and on a 1.5x longer domain and report the
        changes in :attr:`MonomerWave.convergence`.

    Examples
    --------
    >>> w = monomer_wave(1.5)
    >>> round(w.fwhm_strain, 6), round(w.amplitude_constant, 6), w.residual < 1e-12
    (1.725713, 3.346559, True)
    """
    k = check_k(k)
    if length is not None:
        length = check_positive(length, "length")
    if n is not None:
        n = check_count(n, "n", minimum=16)
        if n % 2:
            raise ValueError(f"n={n!r} is not allowed; give an even number of grid points")
    return _monomer_wave(k, length, n, bool(convergence))
