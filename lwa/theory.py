"""Numeric face of the long-wavelength theory: beta(omega, k, D), widths, FWHMs, amplitude.

Every function is vectorised over numpy arrays (broadcasting omega, k and D) and backed
by the closed forms that :mod:`lwa.symbolic` derives for a symbolic exponent k
(checked-in as ``lwa/generated/closed_forms.py``; a test fails when they are
stale). ``precision=`` evaluates the same expressions with mpmath at that many digits.

Conventions
-----------
* ``omega = m2/m1`` (m1 is the bead at x, whose equation of motion the default
  closure ``"m1"`` uses; the paper's choice).
* Lengths are in units of D, the distance between neighbouring bead centres (for beads of
  radii R1, R2 in contact, D = R1 + R2). The arch ``v = u_x = B cos^(2/(k-1))(beta xi)``
  (paper eq6) has wavenumber ``beta`` in 1/length and full support ``pi/beta``.
* ``V_s = dx/dtau`` is the speed in the rescaled time ``tau = t sqrt(2k D^(k+1)/(m1+m2))``
  (eq4) of the lattice eq1-eq2 (contact force ``delta**k``); :func:`physical_speed`
  converts it.
* ``v`` is the strain u_x; the contact compression between neighbours is ``D v`` and the
  contact force (unit stiffness) ``(D v)**k``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .errors import NoSolitaryWave
from .generated import closed_forms
from .measure.primitives import fwhm

__all__ = [
    "beta",
    "width",
    "fwhm_strain",
    "fwhm_force",
    "fwhm_sensor",
    "amplitude_constant",
    "amplitude",
    "force_exponent",
    "amplitude_exponent",
    "exists",
    "existence",
    "profile",
    "physical_speed",
    "rescaled_speed",
    "pde_coefficients",
    "NoSolitaryWave",
]


def _first_bad(x, ok):
    return float(np.asarray(x, dtype=float)[~ok].ravel()[0]) if np.ndim(x) else float(x)


def _check_args(omega, k, D):
    omega = np.asarray(omega, dtype=float)
    k = np.asarray(k, dtype=float)
    D = np.asarray(D, dtype=float)
    # min/max propagate NaN, so one pair of reductions per argument checks everything
    if omega.size and not (omega.min() >= 0 and omega.max() < np.inf):
        bad = _first_bad(omega, np.isfinite(omega) & (omega >= 0))
        raise ValueError(f"omega={bad!r}: the mass ratio m2/m1 must be finite and >= 0")
    if k.size and not (k.min() > 1 and k.max() < np.inf):
        bad = _first_bad(k, np.isfinite(k) & (k > 1))
        raise ValueError(f"k={bad!r}: the contact exponent must be > 1")
    if D.size and not (D.min() > 0 and D.max() < np.inf):
        bad = _first_bad(D, np.isfinite(D) & (D > 0))
        raise ValueError(f"D={bad!r}: the bead spacing must be finite and > 0")
    return omega, k, D


def check_closure(closure) -> str:
    """A closure name of the generated closed forms (the closures of lwa.symbolic)."""
    if not isinstance(closure, str) or closure not in closed_forms.EXPRESSIONS:
        raise ValueError(
            f"closure={closure!r}: allowed closures are {', '.join(closed_forms.EXPRESSIONS)} "
            "(m1: equation of the m1 bead, the paper's; m2: of the m2 bead; "
            "sum: their momentum-conserving sum)"
        )
    return closure


@lru_cache(maxsize=64)
def _mp_function(closure: str, name: str):
    import sympy as sp  # only the mpmath precision path needs SymPy

    # the symbols the generated expressions are written in (lwa.symbolic.SYMBOLS)
    S = {n: sp.Symbol(n, positive=True) for n in ("omega", "k", "D")}
    expr = sp.sympify(closed_forms.EXPRESSIONS[closure][name], locals=S)
    return sp.lambdify((S["omega"], S["k"], S["D"]), expr, modules="mpmath")


def _evaluate(name, omega, k, D, closure, precision):
    closure = check_closure(closure)
    o, kk, d = _check_args(omega, k, D)
    if precision is None:
        with np.errstate(invalid="ignore", divide="ignore"):
            out = closed_forms.FUNCTIONS[closure][name](o, kk, d)
        shape = np.broadcast_shapes(o.shape, kk.shape, d.shape)
        out = np.asarray(out, dtype=float)
        return out if out.shape == shape else np.broadcast_to(out, shape).copy()
    import mpmath

    o, kk, d = np.broadcast_arrays(o, kk, d)
    f = _mp_function(closure, name)
    with mpmath.workdps(int(precision)):
        vals = [
            f(
                mpmath.mpf(str(a)) if not isinstance(a, mpmath.mpf) else a,
                mpmath.mpf(str(b)),
                mpmath.mpf(str(c)),
            )
            for a, b, c in zip(np.ravel(o), np.ravel(kk), np.ravel(d))
        ]
    return vals[0] if o.ndim == 0 else np.array(vals, dtype=object).reshape(o.shape)


def existence(omega, k=1.5, closure: str = "m1"):
    """Both existence conditions of the arch: ``(G+H+I > 0, B finite and > 0)``.

    Returns
    -------
    tuple of bool arrays
    """
    cb = _evaluate("condition_beta", omega, k, 1.0, closure, None)
    cB = _evaluate("condition_B", omega, k, 1.0, closure, None)
    return np.asarray(cb > 0), np.asarray(cB > 0)


def exists(omega, k=1.5, closure: str = "m1"):
    """Whether the arch solution of eq5-eq6 exists (vectorised)."""
    a, b = existence(omega, k, closure)
    return a & b


def _check_on_missing(on_missing):
    if on_missing not in ("raise", "nan"):
        raise ValueError(f"on_missing={on_missing!r}: allowed values are 'raise' and 'nan'")


def _mp_masked(vals, ok):
    """mpmath results with mpmath.nan where no arch exists."""
    import mpmath

    if isinstance(vals, np.ndarray):
        out = vals.copy()
        out[~np.broadcast_to(ok, out.shape)] = mpmath.nan
        return out
    return vals if bool(np.all(ok)) else mpmath.nan


def _require(omega, k, closure, on_missing, need_B=False):
    _check_on_missing(on_missing)
    ok_beta, ok_B = existence(omega, k, closure)
    ok = ok_beta & ok_B if need_B else ok_beta
    if on_missing == "nan":
        return ok
    if not np.all(ok):
        o, kk = np.broadcast_arrays(np.asarray(omega, float), np.asarray(k, float))
        idx = np.flatnonzero(~np.broadcast_to(ok, o.shape))[0]
        ov, kv = o.ravel()[idx], kk.ravel()[idx]
        gh = _evaluate("condition_beta", ov, kv, 1.0, closure, None)
        cB = _evaluate("condition_B", ov, kv, 1.0, closure, None)
        if not np.broadcast_to(ok_beta, o.shape).ravel()[idx]:
            why = f"G + H + I = {float(gh):.6g} D^2 <= 0, so beta is not real"
        else:
            why = (
                f"2(G+H+I) - (k-1)(H + (4-k) I) = {float(cB):.6g} D^2 <= 0, so B is not "
                "finite and positive"
            )
        raise NoSolitaryWave(
            f"no arch solution for k={kv:g}, omega={ov:g}, closure={closure!r}: {why} "
            "(pass on_missing='nan' to get NaN instead)"
        )
    return ok


def _masked(values, ok):
    """NaN where no arch exists; a float for scalar input."""
    out = np.asarray(values) if np.all(ok) else np.where(ok, values, np.nan)
    return float(out) if out.ndim == 0 else out


def beta(omega, k=1.5, D=1.0, closure: str = "m1", on_missing="raise", precision=None):
    """Wavenumber beta of the arch ``v = B cos^(2/(k-1))(beta xi)`` (paper eq6).

    Parameters
    ----------
    omega : array_like
        Mass ratio m2/m1 (>= 0).
    k : array_like, default 1.5
        Contact exponent (> 1); 3/2 is Hertz.
    D : array_like, default 1
        Bead spacing (R1 + R2); beta is in units of 1/D's unit.
    closure : {"m1", "m2", "sum"}
        Which equation of motion the PDE is read from (``"m1"`` is the paper's).
    on_missing : {"raise", "nan"}
        What to do where no arch exists: where ``G + H + I <= 0`` (beta not real) or
        where ``B`` is not finite and positive (``2(G+H+I) - (k-1)(H + (4-k) I) <= 0``),
        the same test as :func:`exists`.
    precision : int, optional
        Evaluate with mpmath at this many decimal digits (returns mpf objects).

    Returns
    -------
    ndarray or float or mpmath.mpf

    Examples
    --------
    >>> round(float(beta(1.0, 1.5, 1.0)), 12)  # monomer: sqrt(10)/5
    0.632455532034
    >>> round(float(beta(0.0, 1.5, 1.0)), 12)  # m2/m1 -> 0: 1/sqrt(10)
    0.316227766017
    """
    _check_on_missing(on_missing)
    if precision is not None:
        ok = _require(omega, k, closure, on_missing, need_B=True)
        return _mp_masked(_evaluate("beta", omega, k, D, closure, precision), ok)
    val = _evaluate("beta", omega, k, D, closure, None)
    # NaN (sqrt of G + H + I <= 0) compares False; B must be finite and positive too
    ok = (val > 0) & (_evaluate("condition_B", omega, k, 1.0, closure, None) > 0)
    if on_missing != "nan" and not ok.all():
        _require(omega, k, closure, on_missing, need_B=True)
    return _masked(val, ok)


def width(omega, k=1.5, D=1.0, closure: str = "m1", on_missing="raise"):
    """Full support of one arch, ``pi / beta`` (units of D's unit)."""
    return np.pi / beta(omega, k, D, closure, on_missing)


def _scalar(x):
    x = np.asarray(x)
    return float(x) if x.ndim == 0 else x


def _fwhm_factor(power):
    # cos^power(beta xi) = 1/2  <=>  beta xi = arccos(2^(-1/power)); FWHM = 2 arccos(...)/beta
    return 2.0 * np.arccos(2.0 ** (-1.0 / power))


def fwhm_strain(omega, k=1.5, D=1.0, closure: str = "m1", on_missing="raise"):
    """Full width at half maximum of the strain arch v (exponent 2/(k-1)), in D's unit."""
    k_arr = np.asarray(k, dtype=float)
    return _scalar(_fwhm_factor(2.0 / (k_arr - 1.0)) / beta(omega, k, D, closure, on_missing))


def fwhm_force(omega, k=1.5, D=1.0, closure: str = "m1", on_missing="raise"):
    """FWHM of the contact-force profile ``(D v)^k`` (exponent 2k/(k-1)), in D's unit."""
    k_arr = np.asarray(k, dtype=float)
    return _scalar(
        _fwhm_factor(2.0 * k_arr / (k_arr - 1.0)) / beta(omega, k, D, closure, on_missing)
    )


def fwhm_sensor(omega, k=1.5, D=1.0, closure: str = "m1", on_missing="raise", n=20001):
    """FWHM of the theory's *sensor* force, the paper's ``F_m = (F_j + F_{j+1})/2``.

    The paper's numerics (and its experiments) measure the force inside a bead, the mean
    of the bead's two contact forces, which sit D/2 before and after its centre. Applied
    to the arch this is ``F_m(xi) = [F(xi - D/2) + F(xi + D/2)] / 2`` with
    ``F ~ cos^(2k/(k-1))(beta xi)`` on one arch; its FWHM (in D's unit) is the theory
    line that is like-for-like with a measured F_m FWHM. It is wider than
    :func:`fwhm_force` (k = 3/2, omega = 1: 2.07 D against 1.49 D).

    Parameters
    ----------
    omega, k, D, closure, on_missing
        As for :func:`beta`.
    n : int
        Grid points over the support used to locate the half maximum (then refined by
        linear interpolation; error well below 1e-4 D).

    Examples
    --------
    >>> round(float(fwhm_sensor(1.0)), 3)
    2.07
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 101:
        raise ValueError(f"n={n!r}: the grid needs an integer number of points >= 101")
    b = np.asarray(beta(omega, k, D, closure, on_missing), dtype=float)
    k_arr, D_arr = np.broadcast_arrays(np.asarray(k, float), np.asarray(D, float))
    b, k_arr, D_arr = np.broadcast_arrays(b, k_arr, D_arr)
    out = np.full(b.shape, np.nan)
    for idx in np.ndindex(b.shape):
        bb, kk, dd = b[idx], k_arr[idx], D_arr[idx]
        if not np.isfinite(bb):
            continue
        half = np.pi / (2 * bb) + dd / 2
        xi = np.linspace(-half, half, n)

        m = 2 * kk / (kk - 1)
        g = 0.5 * (
            np.cos(np.clip(bb * (xi - dd / 2), -np.pi / 2, np.pi / 2)) ** m
            + np.cos(np.clip(bb * (xi + dd / 2), -np.pi / 2, np.pi / 2)) ** m
        )
        i_max = int(np.argmax(g))
        out[idx] = fwhm(xi, g, i_max, g[i_max])
    return float(out) if out.ndim == 0 else out


def amplitude_constant(omega, k=1.5, closure: str = "m1", on_missing="raise", precision=None):
    """``B / V_s^(2/(k-1))``: the arch amplitude per power of the rescaled speed (eq6).

    Independent of D. ``B`` is the peak strain u_x; ``V_s`` is in the units of eq4.
    """
    ok = _require(omega, k, closure, on_missing, need_B=True)
    val = _evaluate("B_over_Vs", omega, k, 1.0, closure, precision)
    return _mp_masked(val, ok) if precision is not None else _masked(val, ok)


def amplitude(Vs, omega, k=1.5, closure: str = "m1", on_missing="raise"):
    """Peak strain ``B = const * V_s^(2/(k-1))`` for rescaled speed ``V_s`` (eq6)."""
    Vs = np.asarray(Vs, dtype=float)
    if np.any(~(Vs > 0)) or np.any(~np.isfinite(Vs)):
        raise ValueError(f"Vs={Vs.tolist()!r}: the speed must be finite and > 0")
    k_arr = np.asarray(k, dtype=float)
    return amplitude_constant(omega, k, closure, on_missing) * Vs ** (2.0 / (k_arr - 1.0))


def amplitude_exponent(k=1.5):
    """Exponent of ``B ~ V_s^(2/(k-1))``."""
    return 2.0 / (np.asarray(k, dtype=float) - 1.0)


def force_exponent(k=1.5):
    """Exponent gamma of ``V_s ~ F_m^gamma``: F ~ B^k ~ V_s^(2k/(k-1)), so (k-1)/(2k)."""
    k = np.asarray(k, dtype=float)
    return (k - 1.0) / (2.0 * k)


def profile(xi, Vs, omega, k=1.5, D=1.0, closure: str = "m1", single_arch=True):
    """Strain profile ``v(xi) = B cos^(2/(k-1))(beta xi)``, zero outside one arch."""
    b = beta(omega, k, D, closure)
    B = amplitude(Vs, omega, k, closure)
    xi = np.asarray(xi, dtype=float)
    k = np.asarray(k, dtype=float)
    c = np.cos(b * xi)
    inside = np.abs(b * xi) <= np.pi / 2 if single_arch else np.ones_like(xi, bool)
    return np.where(inside, B * np.clip(c, 0, None) ** (2.0 / (k - 1.0)), 0.0)


def _time_scale(k, D, m1, m2, A=1.0):
    k, D, m1, m2, A = (np.asarray(x, dtype=float) for x in (k, D, m1, m2, A))
    for name, val in (("m1", m1), ("m2", m2), ("D", D), ("A", A)):
        if np.any(~((val > 0) & np.isfinite(val))):
            raise ValueError(f"{name}={val.tolist()!r}: must be finite and > 0")
    if np.any(~((k > 1) & np.isfinite(k))):
        raise ValueError(f"k={k.tolist()!r}: the contact exponent must be a finite number > 1")
    return np.sqrt(2.0 * k * A * D ** (k + 1.0) / (m1 + m2))


def physical_speed(Vs, k, D, m1, m2, A=1.0):
    """``dx/dt`` from the rescaled ``V_s = dx/dtau``.

    ``tau = t sqrt(2 k A D^(k+1) / (m1 + m2))`` is eq4's rescaled time for the contact
    force ``A delta**k`` (the paper's lattice eq1-eq2 has ``A = 1``).

    Examples
    --------
    >>> float(physical_speed(1.0, 1.5, 1.0, 1.0, 1.0))   # sqrt(2k/(m1+m2)) = sqrt(1.5)
    1.224744871391589
    """
    return np.asarray(Vs) * _time_scale(k, D, m1, m2, A)


def rescaled_speed(c, k, D, m1, m2, A=1.0):
    """``V_s = dx/dtau`` from the lattice speed ``c = dx/dt`` (see :func:`physical_speed`)."""
    return np.asarray(c) / _time_scale(k, D, m1, m2, A)


def pde_coefficients(omega, k=1.5, D=1.0, closure: str = "m1"):
    """``(G, H, I)`` of eq4 as numbers."""
    check_closure(closure)
    o, kk, d = _check_args(omega, k, D)
    f = closed_forms.FUNCTIONS[closure]
    shape = np.broadcast_shapes(o.shape, kk.shape, d.shape)
    return tuple(np.broadcast_to(f[n](o, kk, d), shape)[()] for n in ("G", "H", "I"))
