"""Steady shocks of a damped chain driven by a piston, and the critical damping.

A piston pushing bead 1 at constant velocity ``v_p`` drives a steady shock into the
chain at rest. Behind it every bead moves at ``v_p`` and every contact carries the
strain ``r_f``; mass and momentum balance across the front (Rankine-Hugoniot) give

    v_p = c r_f,    F(r_f) = M c^2 r_f,    so  r_f = (M v_p^2)^(1/(k+1)),
    c = sqrt(r_f^(k-1) / M),

with ``F(r) = r^k``, ``c`` in contacts per unit time and ``M`` the mean bead mass
(non-dimensional chain of :func:`lwa.chain.nondimensional_chain`: unit stiffness,
spacing 1; masses ``(1, omega)`` per cell, ``omega = 1`` the monomer).

Linearized about the state behind the front, a contact with damping force ``f``
carries ``kappa rho + gamma_eff rho_dot`` with ``kappa = k r_f^(k-1)`` and

* dashpot ``gamma rdot``: ``gamma_eff = gamma``;
* viscoelastic ``tau d(r^k)/dt``: ``gamma_eff = tau kappa``;
* Hunt-Crossley ``alpha r^k rdot``: ``gamma_eff = alpha r_f^k``;
* the power law ``gamma |rdot|^a``, a > 1: ``gamma_eff = 0`` (no linear damping: the
  approach to the state behind stays oscillatory at every gamma).

For ``rho ~ exp(lambda (n - c t))`` only ``g = gamma_eff c / kappa`` enters. The lattice
(the 1:1 dimer's two beads, the monomer at ``omega = 1``) gives

    (lambda^2 + 2 s)(omega lambda^2 + 2 s) = 4 s^2 cosh^2(lambda),  s = k M (1 - g lambda),

(for the monomer, whose steady front has one profile ``r_n = R(n - c t)``, the
factor ``lambda^2 = 4 k (1 - g lambda) sinh^2(lambda/2)``), and the long-wave equation
(the linear part of eq4 with the dispersion ``I`` of :func:`lwa.theory.pde_coefficients`,
D = 1)

    1/k = (1 - g lambda)(1 + I lambda^2)  ->  I lambda^2 - g lambda + (1 - 1/k) = 0

(to the order of eq4, dropping ``g I lambda^3``). The front behind the shock decays as
the root of smallest positive real part: oscillatory when it is complex, monotone when
it is real. The critical ``g_c`` separates the two: ``g_c = 2 sqrt(I (1 - 1/k))`` in
the long-wave equation (monomer: ``sqrt((k-1)/(3k))``), and from the lattice roots by
bisection.

Cells of N beads (equal unit contacts, masses ``m_1..m_N``, M their mean):
:func:`cell_matrix` writes the same linearisation as ``A(lambda) a = 0`` for the N
amplitudes of a cell (for N = 1, 2 its determinant is the closed form above),
:func:`cell_front_exponents` finds its roots and :func:`cell_critical_g` the lattice
g_c; the long-wave g_c of any cell takes I and the coefficient of the damping term from
the symbolic engines (:func:`lwa.exact.shock_profile.longwave_linear`). The steady
nonlinear front of the long-wave equation: :mod:`lwa.exact.shock_profile`.

How the lattice and long-wave values compare with each other and with a piston-driven
chain: docs/dissipation_theory.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..validate import check_k, check_positive

__all__ = [
    "ShockState",
    "shock_state",
    "front_exponents",
    "cell_matrix",
    "cell_front_exponents",
    "critical_g",
    "cell_critical_g",
    "critical_damping",
    "law_parameter",
]


@dataclass(frozen=True)
class ShockState:
    """The state behind a steady shock (non-dimensional, module conventions).

    Attributes
    ----------
    strain : float
        ``r_f``, the overlap of every contact behind the front.
    speed : float
        ``c``, the front's speed in contacts per unit time.
    kappa : float
        ``k r_f^(k-1)``, the linearized contact stiffness behind the front.
    mean_mass : float
        ``M``.
    """

    strain: float
    speed: float
    kappa: float
    mean_mass: float


def shock_state(v_piston: float, omega: float = 1.0, k: float = 1.5, *, masses=None) -> ShockState:
    """Rankine-Hugoniot state behind the shock of a piston at speed ``v_piston``.

    Parameters
    ----------
    v_piston : float
        Piston speed, > 0 (non-dimensional, module conventions).
    omega : float
        Mass ratio of the 1:1 dimer ``(1, omega)`` (1: the monomer), > 0.
    k : float
        Contact exponent, > 1.
    masses : sequence of float or None
        The cell of N beads (masses > 0, bead 1 first) in place of ``(1, omega)``; only
        its mean mass M enters (reduced first, :meth:`lwa.cell.Cell.reduced`). Giving
        it with ``omega != 1`` is refused.

    Returns
    -------
    ShockState

    Examples
    --------
    >>> s = shock_state(0.1, 1.0, 1.5)
    >>> round(s.speed * s.strain, 12)
    0.1
    """
    v = check_positive(v_piston, "v_piston", "a piston speed > 0")
    omega = check_positive(omega, "omega", "a mass ratio > 0")
    k = check_k(k)
    if masses is None:
        M = 0.5 * (1.0 + omega)
    else:
        if omega != 1.0:
            raise ValueError(f"omega={omega!r} with masses={masses!r} is not allowed; give one")
        m = _cell_masses(masses)
        M = sum(m) / len(m)
    r = (M * v * v) ** (1.0 / (k + 1.0))
    c = math.sqrt(r ** (k - 1.0) / M)
    return ShockState(strain=r, speed=c, kappa=k * r ** (k - 1.0), mean_mass=M)


def _det(lam, g, omega, k):
    """The lattice determinant and its derivative in ``lambda`` (vectorised)."""
    M = 0.5 * (1.0 + omega)
    s = k * M * (1.0 - g * lam)
    ds = -k * M * g
    if omega == 1.0:  # the monomer: r_n = R(n - c t), one profile (the first factor)
        sh = np.sinh(0.5 * lam)
        d = lam * lam - 4 * s * sh * sh
        dd = 2 * lam - 4 * ds * sh * sh - 4 * s * sh * np.cosh(0.5 * lam)
        return d, dd
    P, Q = lam * lam + 2 * s, omega * lam * lam + 2 * s
    ch, sh = np.cosh(lam), np.sinh(lam)
    d = P * Q - 4 * s * s * ch * ch
    dd = (2 * lam + 2 * ds) * Q + P * (2 * omega * lam + 2 * ds)
    dd = dd - 8 * s * ds * ch * ch - 8 * s * s * ch * sh
    return d, dd


def cell_matrix(lam, g, masses, k):
    """The N-bead cell's matrix ``A(lambda)`` and ``dA/dlambda`` (vectorised in lambda).

    For bead ``j`` of the cell (mass ``m_j``, contacts of unit stiffness on both sides)
    and ``u_n = a_j exp(lambda (n - c t))``, the linearised equations behind the front are
    ``A(lambda) a = 0`` with

        A_jj = m_j lambda^2 + 2 s,  A_j,j+1 -= s e^lambda,  A_j,j-1 -= s e^-lambda

    (indices modulo N, the entries added: for N = 2 the off-diagonal is
    ``-2 s cosh(lambda)``, for N = 1 the one entry ``lambda^2 - 4 s sinh^2(lambda/2)``),
    ``s = k M (1 - g lambda)`` and M the mean bead mass. Returns ``A``, ``dA/dlambda``
    and the sum of the moduli of the terms of each entry (the size against which a
    root's determinant is judged), each of shape ``lam.shape + (N, N)``.

    Parameters
    ----------
    lam : complex or array_like of complex
        Exponents per contact, ``u_n ~ exp(lambda (n - c t))``.
    g : float
        Linearised damping behind the front, ``gamma_eff c / kappa`` (module docstring).
    masses : sequence of float
        The cell's bead masses (equal unit contacts), used as given.
    k : float
        Contact exponent, > 1.

    Returns
    -------
    A, dA, size : numpy.ndarray
        ``A(lambda)`` and ``dA/dlambda`` (complex) and the terms' moduli (real), each of
        shape ``lam.shape + (N, N)``.
    """
    m = np.asarray(masses, dtype=float)
    N = m.size
    lam = np.asarray(lam, dtype=complex)
    M = float(np.mean(m))
    s = k * M * (1.0 - g * lam)
    ds = -k * M * g
    ep, em = np.exp(lam), np.exp(-lam)
    A = np.zeros(lam.shape + (N, N), dtype=complex)
    dA = np.zeros_like(A)
    size = np.zeros(A.shape)
    for j in range(N):
        A[..., j, j] += m[j] * lam * lam + 2 * s
        dA[..., j, j] += 2 * m[j] * lam + 2 * ds
        size[..., j, j] += np.abs(m[j] * lam * lam) + 2 * np.abs(s)
        for step, e, de in ((1, ep, ds + s), (-1, em, ds - s)):
            A[..., j, (j + step) % N] -= s * e
            dA[..., j, (j + step) % N] -= de * e
            size[..., j, (j + step) % N] += np.abs(s * e)
    return A, dA, size


def _cell_det(lam, g, masses, k):
    """``det A(lambda)`` of :func:`cell_matrix` and its derivative (each row replaced by
    its derivative in turn), and the product of the norms of the rows of the terms'
    moduli (Hadamard's bound on the determinant's terms)."""
    A, dA, size = cell_matrix(lam, g, masses, k)
    d = np.linalg.det(A)
    dd = np.zeros_like(d)
    for i in range(A.shape[-1]):
        B = A.copy()
        B[..., i, :] = dA[..., i, :]
        dd = dd + np.linalg.det(B)
    scale = np.prod(np.linalg.norm(size, axis=-1), axis=-1)
    return d, dd, scale


def _cell_masses(masses) -> tuple:
    """The masses of the shortest cell repeating to the chain (:meth:`lwa.cell.Cell.reduced`)."""
    from ..cell import Cell

    if isinstance(masses, (str, bytes)) or not hasattr(masses, "__len__"):
        raise ValueError(f"masses={masses!r} is not allowed; give a sequence of masses > 0")
    return Cell(tuple(masses)).reduced().masses


def _roots(det, re_max):
    """Roots of ``det`` (returns value, derivative, scale) with 0 < Re, listed once."""
    re, im = np.meshgrid(np.linspace(0.05, re_max, 24), np.linspace(0.0, 2 * np.pi, 24))
    z = (re + 1j * im).ravel()
    with np.errstate(all="ignore"):
        for _ in range(80):
            d, dd, _ = det(z)
            z = z - d / dd
        d, _, scale = det(z)
        ok = np.isfinite(z) & (np.abs(d) < 1e-10 * scale) & (z.real > 1e-6) & (np.abs(z) > 1e-4)
    roots = []
    for w in z[ok]:
        w = complex(w.real, abs(w.imag)) if abs(w.imag) > 1e-9 else complex(w.real, 0.0)
        if all(abs(w - v) > 1e-7 * max(1.0, abs(w)) for v in roots):
            roots.append(w)
    return sorted(roots, key=lambda w: (w.real, w.imag))


def front_exponents(g: float, omega: float = 1.0, k: float = 1.5, *, re_max: float = 4.0):
    """Roots ``lambda`` (Re > 0, ``lambda != 0``) of the lattice equation, smallest real
    part first.

    Newton's method from a grid of starts in ``0 < Re <= re_max``, ``0 <= Im <= 2 pi``
    (all starts at once); a root is kept when the determinant there is below 1e-10 of
    the size of its terms. Complex roots are listed once (with Im > 0).
    """

    g = _check_g(g)
    omega = check_positive(omega, "omega", "a finite mass ratio > 0")
    k = check_k(k)
    re_max = check_positive(re_max, "re_max", "a finite real part > 0")

    def det(z):
        d, dd = _det(z, g, omega, k)
        return d, dd, np.abs(z) ** 4 + np.abs(np.cosh(z)) ** 2 + 1.0

    return _roots(det, re_max)


def cell_front_exponents(g: float, masses, k: float = 1.5, *, re_max: float = 4.0):
    """Roots ``lambda`` of ``det A(lambda) = 0`` for a cell of N beads
    (:func:`cell_matrix`), Re > 0 and ``lambda != 0``, smallest real part first.

    Parameters
    ----------
    g : float
        Linearised damping behind the front, ``gamma_eff c / kappa`` (module docstring).
    masses : sequence of float
        The cell's bead masses (equal unit contacts); used as given (a repeated cell
        such as ``(1, 1)`` has the folded roots of its primitive cell too, see
        :meth:`lwa.cell.Cell.reduced`).
    k : float
        Contact exponent, > 1.
    re_max : float
        Largest real part of the grid of Newton starts (as :func:`front_exponents`); a
        root is kept when ``|det|`` is below 1e-10 of the product of the rows' norms.

    Returns
    -------
    list of complex
        Exponents per contact, ``r - r_f ~ exp(lambda (n - c t))``; a complex pair once
        (Im > 0).
    """
    g = _check_g(g)
    k = check_k(k)
    re_max = check_positive(re_max, "re_max", "a finite real part > 0")
    if isinstance(masses, (str, bytes)) or not hasattr(masses, "__len__"):
        raise ValueError(f"masses={masses!r} is not allowed; give a sequence of masses > 0")
    m = tuple(float(check_positive(x, "masses", "masses > 0")) for x in masses)
    if not m:
        raise ValueError("masses=() is not allowed; give at least one mass")
    return _roots(lambda z: _cell_det(z, g, m, k), re_max)


_LAWS = ("dashpot", "viscoelastic", "hunt-crossley")


def _check_g(g):
    """A damping g >= 0 (0: the elastic front)."""
    v = check_positive(g, "g", "a damping g >= 0") if g != 0 else 0.0
    return float(v)


def _check_law(law):
    if law not in _LAWS:
        raise ValueError(
            f"law={law!r} is not allowed; give 'dashpot', 'viscoelastic' or 'hunt-crossley' "
            "(the power law has no linear damping behind the front)"
        )
    return law


def _bisect_monotone(roots_at, what):
    """The g at which the root of smallest real part turns real (bisection to 1e-10)."""

    def monotone(g):
        roots = roots_at(g)
        return bool(roots) and roots[0].imag == 0.0

    lo, hi = 1e-3, 0.5
    while not monotone(hi):
        lo, hi = hi, 2 * hi
        if hi > 1e3:
            raise ValueError(f"no monotone front found for {what}")
    while hi - lo > 1e-10 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if monotone(mid) else (mid, hi)
    return 0.5 * (lo + hi)


def critical_g(omega: float = 1.0, k: float = 1.5, method: str = "lattice") -> float:
    """``g_c``: the damping at which the front behind the shock stops oscillating.

    Parameters
    ----------
    omega : float
        Mass ratio of the 1:1 dimer (1: the monomer).
    k : float
        Contact exponent, > 1.
    method : {"lattice", "longwave"}
        The lattice equation (bisection to 1e-10) or the long-wave closed form
        ``2 sqrt(I (1 - 1/k))``.

    Examples
    --------
    >>> round(critical_g(1.0, 1.5, "longwave"), 12) == round(math.sqrt(1 / 9), 12)
    True
    """
    k = check_k(k)
    omega = check_positive(omega, "omega", "a mass ratio > 0")
    if method == "longwave":
        I = (omega**2 - omega + 1.0) / (3.0 * (omega + 1.0) ** 2)
        return 2.0 * math.sqrt(I * (1.0 - 1.0 / k))
    if method != "lattice":
        raise ValueError(f"method={method!r} is not allowed; give 'lattice' or 'longwave'")
    return _bisect_monotone(lambda g: front_exponents(g, omega, k), f"omega={omega!r}, k={k!r}")


def cell_critical_g(masses, k: float = 1.5, method: str = "lattice", law: str = "dashpot"):
    """``g_c`` of a cell of N beads with equal contacts (the lattice or the long wave).

    Parameters
    ----------
    masses : sequence of float
        Bead masses of the cell (non-dimensional chain: unit stiffness, spacing 1).
        Reduced to their shortest period first (:meth:`lwa.cell.Cell.reduced`), so that
        ``(1, 1)`` is the monomer, as in :func:`critical_g`.
    k : float
        Contact exponent, > 1.
    method : {"lattice", "longwave"}
        ``"lattice"``: bisection (to 1e-10) on the roots of ``det A(lambda) = 0``
        (:func:`cell_front_exponents`), the root of smallest real part real above g_c.
        ``"longwave"``: ``2 sqrt(I (1 - 1/k)) / d`` with I the dispersion of the cell's
        elastic long-wave PDE and d the coefficient of the law's linearised dissipative
        term, both from the engines (:func:`lwa.exact.shock_profile.longwave_linear`;
        d = 1 for equal contacts).
    law : str
        Damping law of the long-wave coefficient (``dashpot``, ``viscoelastic``,
        ``hunt-crossley``); the lattice criterion depends on g alone.

    Returns
    -------
    float
        ``g_c`` (g: ``gamma_eff c / kappa``, module docstring).

    Examples
    --------
    >>> abs(cell_critical_g((1.0,), 1.5, "longwave") - critical_g(1.0, 1.5, "longwave")) < 1e-12
    True
    """
    k = check_k(k)
    m = _cell_masses(masses)
    law = _check_law(law)
    if method == "longwave":
        from .shock_profile import longwave_linear

        lin = longwave_linear(m, k, law)
        return 2.0 * math.sqrt(lin.dispersion * (1.0 - 1.0 / k)) / lin.damping
    if method != "lattice":
        raise ValueError(f"method={method!r} is not allowed; give 'lattice' or 'longwave'")
    return _bisect_monotone(lambda g: cell_front_exponents(g, m, k), f"masses={m!r}, k={k!r}")


def critical_damping(
    law: str, v_piston: float, omega: float = 1.0, k: float = 1.5, method: str = "lattice"
) -> float:
    """The critical parameter of a damping law for a piston at speed ``v_piston``.

    Returns ``gamma_c`` (dashpot), ``tau_c`` (viscoelastic) or ``alpha_c``
    (hunt-crossley), non-dimensional (module conventions).
    """
    return law_parameter(law, critical_g(omega, k, method), v_piston, omega, k)


def law_parameter(law: str, g: float, v_piston: float, omega: float = 1.0, k: float = 1.5,
                  *, masses=None):  # fmt: skip
    """The parameter of a damping law whose linearised damping behind the shock is ``g``.

    Parameters
    ----------
    law : {"dashpot", "viscoelastic", "hunt-crossley"}
        Damping law.
    g : float
        Linearised damping behind the front, ``gamma_eff c / kappa``, > 0.
    v_piston, omega, k, masses
        As for :func:`shock_state` (``masses``: the cell in place of ``(1, omega)``).

    Returns
    -------
    float
        ``gamma`` (dashpot), ``tau`` (viscoelastic) or ``alpha`` (hunt-crossley) with
        ``gamma_eff = g kappa / c`` (module docstring), non-dimensional.

    Examples
    --------
    >>> st = shock_state(0.1, 1.0, 1.5)
    >>> round(law_parameter("viscoelastic", 0.2, 0.1) * st.speed, 12)
    0.2
    """
    g = check_positive(g, "g", "a damping g > 0")
    st = shock_state(v_piston, omega, k, masses=masses)
    gamma_eff = g * st.kappa / st.speed
    if law == "dashpot":
        return gamma_eff
    if law == "viscoelastic":
        return gamma_eff / st.kappa
    if law == "hunt-crossley":
        return gamma_eff / st.strain**k
    raise ValueError(
        f"law={law!r} is not allowed; give 'dashpot', 'viscoelastic' or 'hunt-crossley' "
        "(the power law has no linear damping behind the front)"
    )
