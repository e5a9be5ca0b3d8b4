"""Measurement of the settled solitary pulse of a simulated dimer (or N1:N2) chain.

The chain: the non-dimensional dimer of eq1-eq2 (contact force ``delta**k``, unit
stiffness, masses ``1`` and ``omega`` alternating, bead 1 of mass 1 kicked, no striker,
no wall, no gravity), integrated by :func:`lwa.chain.simulate`. The primitives (refined
peaks, half-maximum crossings) are those of :mod:`lwa.measure.primitives`.

Definitions
-----------
Positions are in units of D (bead-centre spacing; bead ``j`` sits at ``x = j``, contact
``c`` between beads ``c`` and ``c+1`` at ``x = c + 1/2``). Only the contacts of a
*window* far from the kick are used (default: contacts ``0.2 n .. n - 40`` of an
``n``-bead chain; the run stops when the pulse peak reaches bead ``n - 20``, so every
window contact has seen the whole pulse go by). The state is sampled at every time step
(~20 per bead passage).

* **Peak** of contact ``c``: the maximum of its overlap history ``delta_c(t)``, refined by
  the parabola through the three samples around it (time ``t_c``, value ``B_c``). The
  peak strain ``B`` is the mean of ``B_c`` over the window (overlap/D; the theory's
  ``v = u_x``); the peak force is the mean of ``B_c**k``.
* **Speed** ``c``: least-squares line through ``(x_c, t_c)``, ``c = 1/slope`` (D per time
  unit), i.e. a time of flight over the ~160 contacts of the window; ``V_s`` is ``c`` in
  the rescaled time tau of eq4, ``V_s = c / sqrt(2k/(1 + omega))``
  (:func:`lwa.theory.rescaled_speed`). The peak trajectory ``X(t)`` is the quadratic
  through ``(t_c, x_c)`` (a decaying pulse slows down).
* **Profile**: every sample ``(xi, delta_c(t))`` of every window contact, with
  ``xi = x_c - X(t)`` (co-moving coordinate, ``xi > 0`` ahead of the peak), divided by
  the slowly decaying amplitude ``A(X(t))`` (log-linear fit of ``B_c``) and multiplied
  by ``B``; binned on a 0.05 D grid (:class:`Profile`: mean, spread, count). The samples
  cover every phase of the pulse relative to the lattice (~10^5 samples), so the
  lattice-sampling bias of a single snapshot of a 2-3 bead pulse averages out.
* **FWHM** (strain and force, units of D): each window contact's temporal FWHM
  (half-maximum crossings nearest to its peak, linear between time steps) times the local
  speed ``dX/dt``; the median over each kind of contact (odd/even), then the mean of the
  two kinds (the median ignores the few contacts whose history has a wake above half the
  peak). This is the paper's time-history method and has no lattice-sampling bias.
  Cross-checks: ``fwhm_strain_profile``, the FWHM of the co-moving mean profile (which
  averages over lattice phases; for small omega the two contacts around a light bead
  carry the same overlap 1 D apart, and the phase average smears that pair, widening it
  by up to ~7 %), and ``fwhm_strain_snapshot``, the mean spline FWHM of ~80
  instantaneous profiles (the lattice-biased estimate).
* **Shape**: least-squares fit of ``B cos^(2/(k-1))(beta (xi - xi0))`` (zero outside one
  arch; free ``B, beta, xi0``) to the raw samples of the core of the pulse (from the
  maximum of the mean profile outwards while it stays above 1 % of it and has not passed
  a minimum below 1/4 of it, so the radiation behind a dimer pulse is left out);
  ``fit.rms`` is the rms residual of the samples over ``B`` (including the scatter of the
  discrete pulse about its mean profile), ``fit.rms_mean`` that of the mean profile (the
  shape error alone).
* **Decay** (``decay_per_100``): the fraction of the pulse's amplitude (the peak strain
  ``B_c``) lost per 100 beads, ``1 - exp(100 s)`` with ``s`` the least-squares slope of
  ``ln B_c`` against the contact position ``x_c`` over the window, fitted separately for
  each kind of contact (the sublattices of a dimer), ``s`` the mean of the kinds' slopes
  (:func:`~lwa.measure.decay_fraction`). Below ~1e-6 at the anti-resonances and at
  the monomer; tens of % between them. The peak force ``B_c**k`` loses
  ``1 - (1 - decay_per_100)**k``.
* **Settling**: the window is cut in two halves and every quantity re-measured in each;
  ``settle`` holds the relative changes (second half minus first, over the mean). A pulse
  is **settled** (:func:`~lwa.measure.settled_failures`, the one definition of the
  package) only if

  - it loses at most 5 % of its amplitude per 100 beads
    (``SETTLED_DECAY``);
  - its width has converged over the window: the strain FWHM, and ``B / V_s^(2/(k-1))``,
    change by less than 1 % between the halves
    (``SETTLED_CHANGE``);
  - it is one hump: the wake (largest mean-profile value outside the main hump) is below
    half the peak (``SETTLED_WAKE``), and the ``split`` (relative
    difference of the FWHMs of the kinds of contact) below 20 %
    (``SETTLED_SPLIT``; above it one kind sees a second hump
    above half maximum).

  ``unsettled`` names the criteria a pulse fails. The amplitude constant of a radiating
  pulse depends on how far it has run, so such a pulse is not the steady wave a model
  describes, however steady its shape (docs/compare.md).
* **Alternation**: contacts of the two kinds (heavy bead above or below the light one)
  peak differently; ``alternation = B_odd / B_even - 1`` (odd ``c``: bead ``c`` has mass 1).

``event_refinement=1`` (no contact-event sub-stepping) is the default: it is ~15x faster
for chains with rattling light beads, and its relative energy drift (~1e-7) changes the
measured widths and amplitude constant by < 1e-5 relative (checked in the tests), far
below the effects measured here.

Examples
--------
>>> from lwa.measure import measure_pulse
>>> m = measure_pulse(1.0, k=1.5, beads=160)
>>> round(m.fwhm_strain, 2), round(m.amplitude_constant, 2)     # monomer
(1.73, 3.35)
"""

from __future__ import annotations

import math
import warnings
from dataclasses import asdict, dataclass

import numpy as np

from .. import theory
from ..validate import check_count, check_k, check_positive
from .arch import cos_arch
from .primitives import cubic_max as _cubic_max
from .primitives import cubic_root as _cubic_root
from .primitives import fwhm, level_walk, refine_peaks

__all__ = [
    "DEFAULT_BEADS",
    "DEFAULT_VELOCITIES",
    "Profile",
    "ArchFit",
    "PulseMeasurement",
    "fit_arch",
    "measure_pulse",
    "jsonable",
    "SETTLED_DECAY",
    "SETTLED_CHANGE",
    "SETTLED_WAKE",
    "SETTLED_SPLIT",
    "decay_fraction",
    "settled_failures",
    "check_beads",
    "check_cell",
    "cell_masses",
]

#: Default chain length (window contacts 50..210).
DEFAULT_BEADS = 250
#: Default kick velocities of bead 1 (the exponent of B ~ V_s^(2/(k-1)) is fitted over them).
DEFAULT_VELOCITIES = (0.5, 1.0, 2.0)

_BIN = 0.05  # profile bin width (D)
_XI_RANGE = 12.0  # profile half-range collected around the peak (D)
_MAX_FIT = 20000  # samples used by the arch fit (uniform subsample)


def check_beads(beads) -> int:
    """Chain length of a comparison run: an integer >= 140.

    The pulse needs ~40 beads to form and a window of >= 60 beads to be measured.
    """
    return check_count(beads, "beads", minimum=140)


@dataclass
class Profile:
    """Binned strain profile in the co-moving frame.

    Attributes
    ----------
    xi : ndarray
        Bin centres (D), ``xi > 0`` ahead of the peak.
    strain : ndarray
        Mean overlap/D of the samples in each bin (NaN for empty bins).
    spread : ndarray
        Standard deviation of the samples in each bin (the breathing of the discrete
        pulse and the difference between the two contact kinds).
    count : ndarray
        Samples per bin.
    """

    xi: np.ndarray
    strain: np.ndarray
    spread: np.ndarray
    count: np.ndarray

    def to_dict(self) -> dict:
        """The arrays as lists."""
        return {k: np.asarray(v).tolist() for k, v in asdict(self).items()}


@dataclass
class ArchFit:
    """Least-squares fit of ``B cos^(2/(k-1))(beta (xi - xi0))`` to the measured profile.

    ``rms`` is the rms residual over the fitted samples divided by ``B`` (it includes the
    lattice scatter of the discrete pulse about its mean profile); ``rms_mean`` the same
    for the binned mean profile over the fitted range (the shape error alone; NaN when
    not computed); ``xi_range`` the fitted core (D); ``n`` the number of samples.
    """

    B: float
    beta: float
    xi0: float
    rms: float
    xi_range: tuple
    n: int
    rms_mean: float = math.nan


@dataclass
class PulseMeasurement:
    """The settled pulse of one run (see the module docstring for every definition).

    Attributes
    ----------
    omega, k, velocity, beads : float, float, float, int
        Mass ratio of the simulated chain (bead 1 has mass 1, bead 2 ``omega``), contact
        exponent, kick velocity of bead 1, chain length.
    window : tuple of int
        First and last contact measured.
    speed : float
        Lattice speed ``c`` (D per time unit).
    Vs : float
        Speed in the rescaled time tau of eq4.
    peak_strain, peak_force : float
        ``B`` (overlap/D) and ``B**k`` (unit stiffness, D = 1), means over the window.
    fwhm_strain, fwhm_force : float
        FWHM (D) of the strain and of the force: each window contact's temporal FWHM
        times the local speed; the median over each kind of contact, then the mean of
        the two kinds.
    fwhm_strain_kinds : tuple
        The two medians (odd contacts, even contacts).
    fwhm_strain_profile, fwhm_force_profile : float
        Cross-check: FWHM of the co-moving mean profile (it averages the pulse over its
        lattice phases, which smears the pairing of contacts around a light bead).
    fwhm_strain_snapshot : float
        Cross-check: mean spline FWHM of ~80 instantaneous profiles.
    amplitude_constant : float
        ``B / V_s^(2/(k-1))``.
    wake : float
        Largest value of the mean profile outside the main hump, relative to its peak.
    split : float
        ``|FWHM_odd - FWHM_even|`` over their mean.
    double_hump : float
        Fraction of window contacts whose strain history, above half maximum, has a second
        hump (a dip deeper than 10 % of the peak before a rise): the discrete pulse then
        has internal structure, the strain FWHM spans both humps and the force FWHM
        (k-th power) may resolve only the main one.
    alternation : float
        ``B_odd / B_even - 1``.
    decay_per_100 : float
        Fraction of ``B`` lost per 100 beads (:func:`~lwa.measure.decay_fraction`).
    settle : dict
        Relative change, second half of the window minus first, of ``fwhm_strain``,
        ``fwhm_force``, ``peak_strain``, ``speed``, ``amplitude_constant``.
    settled : bool
        Whether the pulse is settled (:func:`~lwa.measure.settled_failures` is empty).
    fit : ArchFit
    profile : Profile
    energy_drift, wall_time, dt : float
    n_steps : int
    cell : (int, int)
        Bead counts N1:N2 of the cell (N1 of mass 1, N2 of mass ``omega``).
    unsettled : tuple of str
        The settling criteria the pulse fails
        (:func:`~lwa.measure.settled_failures`; empty: settled).
    """

    omega: float
    k: float
    velocity: float
    beads: int
    window: tuple
    speed: float
    Vs: float
    peak_strain: float
    peak_force: float
    fwhm_strain: float
    fwhm_force: float
    fwhm_strain_kinds: tuple
    fwhm_strain_profile: float
    fwhm_force_profile: float
    fwhm_strain_snapshot: float
    amplitude_constant: float
    wake: float
    split: float
    double_hump: float
    alternation: float
    decay_per_100: float
    settle: dict
    settled: bool
    fit: ArchFit
    profile: Profile
    energy_drift: float
    wall_time: float
    dt: float
    n_steps: int
    cell: tuple = (1, 1)
    unsettled: tuple = ()

    def plot(self, ax=None, models=None):
        """The co-moving profile, the fitted arch and each model's profile
        (:func:`lwa.plots.compare.plot_profile`); returns what was drawn."""
        from ..plots.compare import plot_profile

        return plot_profile(self, ax=ax, models=models)

    def to_dict(self, profile: bool = False) -> dict:
        """All fields as JSON-ready values (the profile only if ``profile=True``)."""
        d = {k: v for k, v in self.__dict__.items() if k not in ("fit", "profile", "result")}
        d["window"] = list(self.window)
        d["fit"] = asdict(self.fit)
        d["fit"]["xi_range"] = list(self.fit.xi_range)
        if profile:
            d["profile"] = self.profile.to_dict()
        return jsonable(d)


def jsonable(obj):
    """``obj`` with numpy scalars/arrays as Python values and non-finite floats as None."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        f = float(obj)
        return f if math.isfinite(f) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    return obj


def fit_arch(xi, strain, k, *, guess=None) -> ArchFit:
    """Least-squares fit of ``B cos^(2/(k-1))(beta (xi - xi0))`` (free B, beta, xi0).

    Parameters
    ----------
    xi, strain : array_like
        Samples of the profile (co-moving coordinate in D, overlap/D).
    k : float
        Contact exponent (sets the power 2/(k-1)).
    guess : tuple, optional
        Starting ``(B, beta, xi0)``; default from the maximum and the half-width.

    Returns
    -------
    ArchFit

    Examples
    --------
    >>> import numpy as np
    >>> xi = np.linspace(-3, 3, 301)
    >>> f = fit_arch(xi, 2.0 * np.clip(np.cos(0.6 * (xi - 0.1)), 0, None) ** 4, 1.5)
    >>> round(f.B, 6), round(f.beta, 6), round(f.xi0, 6), f.rms < 1e-8
    (2.0, 0.6, 0.1, True)
    """

    xi = np.asarray(xi, float)
    y = np.asarray(strain, float)
    power = 2.0 / (k - 1.0)
    if guess is None:
        i = int(np.argmax(y))
        above = xi[y >= 0.5 * y[i]]
        fw = max(float(np.ptp(above)), 1e-3)
        b0 = 2.0 * math.acos(2.0 ** (-1.0 / power)) / fw
        guess = (float(y[i]), b0, float(xi[i]))

    if xi.size > _MAX_FIT:  # a uniform subsample: the fit needs no more
        pick = np.linspace(0, xi.size - 1, _MAX_FIT).astype(int)
        xi, y = xi[pick], y[pick]

    p, fun = _levenberg_marquardt(xi, y, power, np.asarray(guess, float))
    B, b, x0 = float(p[0]), abs(float(p[1])), float(p[2])
    rms = float(np.sqrt(np.mean(fun**2)) / B) if B > 0 else math.nan
    return ArchFit(B, b, x0, rms, (float(xi.min()), float(xi.max())), int(xi.size))


def _levenberg_marquardt(xi, y, power, p, xtol=1e-12, ftol=1e-12, max_iter=300):
    """Least squares of ``B c**power - y`` over ``p = (B, beta, xi0)`` (see :func:`fit_arch`).

    Levenberg-Marquardt with the analytic Jacobian and Marquardt's scaling (the damping
    times the diagonal of ``J^T J``); stops when a step changes every parameter by less
    than ``xtol`` relative, or when the actual and the predicted relative reductions of
    the cost are both below ``ftol`` (MINPACK's tests). The same minimum as MINPACK's
    ``lmder`` with these tolerances (agreement ~1e-8 relative, the conditioning of the
    fit), without its per-call overhead on 2e4 samples. Compiled
    (:func:`lwa.measure._kernels.levenberg_marquardt_arch`: one pass over the samples per
    Jacobian and per trial step; the numpy version it replaced, kept in
    ``tests/support/lm_numpy.py``, gives the same parameters to 3e-9 relative on 2e4 noisy
    samples, the order of the sums; 1.7-3.8x faster at k = 3/2, 2, 5/2).

    Returns the parameters and the residuals.
    """
    from ._kernels import levenberg_marquardt_arch

    return levenberg_marquardt_arch(
        np.ascontiguousarray(xi, dtype=float),
        np.ascontiguousarray(y, dtype=float),
        float(power),
        np.asarray(p, dtype=float).copy(),
        float(xtol),
        float(ftol),
        int(max_iter),
    )


def _double_hump(y, i, peak, depth=0.1):
    """Whether y, above half of ``peak`` around sample i, has a second hump: a dip of more
    than ``depth * peak`` below a later local maximum on either side of the peak."""
    lo, hi = level_walk(y, i, 0.5 * peak)
    for seg in (y[lo : i + 1][::-1], y[i : hi + 1]):
        if seg.size > 2 and np.any(seg - np.minimum.accumulate(seg) > depth * peak):
            return True
    return False


def _bins(xi):
    """Bin centres of the profile grid and the bin of each sample (that of ``digitize``;
    :func:`lwa.measure._kernels.profile_bins`)."""
    from ._kernels import profile_bins

    edges = np.arange(-_XI_RANGE, _XI_RANGE + _BIN / 2, _BIN)
    which = profile_bins(np.ascontiguousarray(xi, dtype=float), edges, _BIN)
    return 0.5 * (edges[:-1] + edges[1:]), which


def _hump(centres, mean):
    """FWHM of the mean profile around its maximum, the core bins and the wake level.

    The core extends from the maximum while the profile stays above 1 % of it and has not
    passed a minimum below 1/4 of it; ``wake`` is the largest value outside the core
    relative to the maximum (radiation, or a second pulse).
    """
    m = np.where(np.isfinite(mean), mean, 0.0)
    ip = int(np.argmax(m))
    top = m[ip]
    fw = fwhm(centres, m, ip, top)
    nb = m.size
    a = ip
    while a > 0 and m[a - 1] >= 0.01 * top and not (m[a - 1] > m[a] and m[a] < 0.25 * top):
        a -= 1
    b = ip
    while b < nb - 1 and m[b + 1] >= 0.01 * top and not (m[b + 1] > m[b] and m[b] < 0.25 * top):
        b += 1
    outside = np.concatenate([m[:a], m[b + 1 :]])
    wake = float(outside.max() / top) if outside.size else 0.0
    return fw, a, b, ip, wake


_SNAP_HALF = 12  # snapshot profiles: 12 contacts either side of the largest overlap


def _snapshot_fwhm(t, d, x, tpk, n_snap=80):
    """Mean spline FWHM of instantaneous profiles whose peak lies inside the window.

    The samples nearest to ``n_snap`` times between the 4th and the 4th-last window
    peak; each profile is the 25 contacts around its largest overlap (profiles that
    touch the end of the recorded contacts are left out), interpolated by a not-a-knot
    cubic spline (that of :func:`lwa.measure.sensors.spatial_fwhm`); the FWHM is
    between the spline's half-maximum crossings nearest to its maximum. All profiles in
    one pass: the spline's maximum from the roots of its derivative, the crossings by
    bisection to round-off (the per-profile SciPy search agrees to ~1e-10 D).
    """
    from scipy.interpolate import CubicSpline

    h = _SNAP_HALF
    ts = np.linspace(tpk[3], tpk[-4], n_snap)
    idx = np.unique(np.searchsorted(t, ts))
    P = d[idx]
    j = np.argmax(P, axis=1)
    ok = (j - h > 0) & (j + h + 1 < P.shape[1])
    if not np.any(ok):
        return math.nan
    Y = np.take_along_axis(P[ok], j[ok, None] + np.arange(-h, h + 1)[None, :], axis=1)
    m = Y.shape[0]
    cols = np.arange(m)
    cs = CubicSpline(np.arange(2 * h + 1, dtype=float), Y, axis=1)
    C = cs.c  # (4, 2h pieces, m), local coordinate s = z - piece
    # maximum on [h - 1, h + 1] (pieces h - 1 and h)
    xa, va = _cubic_max(C[:, h - 1, :], h - 1.0, 0.0, 1.0)
    xb, vb = _cubic_max(C[:, h, :], float(h), 0.0, 1.0)
    first = va >= vb
    xm, ymax = np.where(first, xa, xb), np.where(first, va, vb)
    half = 0.5 * ymax
    below = Y < half[:, None]
    left = below[:, h::-1]  # z = h, h - 1, ..., 0
    right = below[:, h:]
    good = left.any(axis=1) & right.any(axis=1)
    lo = h - np.argmax(left, axis=1)
    hi = h + np.argmax(right, axis=1)
    # left crossing in piece lo, s in [0, min(1, xm - lo)]; right in piece hi - 1
    pl = np.clip(lo, 0, 2 * h - 1)
    pr = np.clip(hi - 1, 0, 2 * h - 1)
    sl = _cubic_root(C[:, pl, cols], half, 0.0, np.minimum(1.0, xm - pl), last=True)
    sr = _cubic_root(C[:, pr, cols], half, np.maximum(0.0, xm - pr), 1.0)
    w = (pr + sr) - (pl + sl)
    w = w[good & np.isfinite(w)]
    return float(np.mean(w)) if w.size else math.nan


def check_cell(cell) -> tuple[int, int]:
    """Bead counts ``(N1, N2)`` of an N1:N2 cell (``"2:1"`` or a pair; None: 1:1).

    Examples
    --------
    >>> check_cell("2:1"), check_cell(None)
    ((2, 1), (1, 1))
    """
    if cell is None:
        return (1, 1)
    try:
        counts = [int(c) for c in (cell.split(":") if isinstance(cell, str) else cell)]
    except (TypeError, ValueError):
        counts = []
    if len(counts) != 2 or any(c < 1 or c > 20 for c in counts):
        raise ValueError(
            f"cell={cell!r} is not allowed; give two bead counts N1:N2 in 1..20, like 2:1 "
            "(N1 beads of mass 1, then N2 of mass omega)"
        )
    return counts[0], counts[1]


def cell_masses(omega: float, cell) -> list[float]:
    """Masses of one N1:N2 cell: N1 beads of mass 1, then N2 of mass ``omega``."""
    n1, n2 = check_cell(cell)
    return [1.0] * n1 + [float(omega)] * n2


_BAND = 128  # samples either side of a contact's peak searched for its half-maximum walk


def _walk(vals, valid, i, level):
    """``level_walk`` of every row from its peak, on the band ``vals`` (row ``n``: samples
    ``i[n] - _BAND .. i[n] + _BAND``; ``valid`` marks those inside the record).

    Returns ``lo, hi, found``: the stops (sample indices) and whether both were found
    inside the band (rows where not are left to the scalar primitives).
    """
    below = (vals < level[:, None]) & valid
    left, right = below[:, _BAND::-1], below[:, _BAND:]
    found = left.any(axis=1) & right.any(axis=1)
    return i - np.argmax(left, axis=1), i + np.argmax(right, axis=1), found


def _band_widths(t, vals, i, lo, hi, level):
    """Distance between the linear crossings of ``level`` (that of :func:`crossings`)
    between samples ``lo, lo + 1`` and ``hi - 1, hi`` (band values ``vals``)."""
    rows = np.arange(vals.shape[0])
    bl, bh = lo - i + _BAND, hi - i + _BAND
    y_lo, y_lo1 = vals[rows, bl], vals[rows, bl + 1]
    y_hi1, y_hi = vals[rows, bh - 1], vals[rows, bh]
    xl = t[lo] + (level - y_lo) * (t[lo + 1] - t[lo]) / (y_lo1 - y_lo)
    xr = t[hi - 1] + (level - y_hi1) * (t[hi] - t[hi - 1]) / (y_hi - y_hi1)
    return xr - xl


def _humps(band, lo, hi, i, peak, depth=0.1):
    """:func:`_double_hump` of every row from its band (vectorised)."""
    thr = depth * peak[:, None]
    out = np.zeros(band.shape[0], dtype=bool)
    for seg, length in ((band[:, _BAND::-1], i - lo + 1), (band[:, _BAND:], hi - i + 1)):
        run = np.minimum.accumulate(seg, axis=1)
        inside = np.arange(seg.shape[1])[None, :] < length[:, None]
        out |= (length > 2) & np.any(((seg - run) > thr) & inside, axis=1)
    return out


def _contact_stats(t, d, cols, k, imax=None):
    """Per-contact measurements of the overlap histories ``d[:, cols]`` (samples x contacts).

    The same algorithms as the scalar primitives (:func:`refine_peaks`, :func:`fwhm`,
    :func:`_double_hump`), evaluated for all contacts at once on a band of
    ``2 _BAND + 1`` samples around each peak; a contact whose half-maximum walk leaves
    the band (a long wake above half maximum) is measured by the scalar functions.
    ``imax`` (optional): the index of each column's largest sample, already known.

    Returns
    -------
    dict of ndarray
        One value per contact of ``cols``: ``tpk, B_c, i_c`` (refined peak time and value,
        index of the largest sample), ``tw_s, tw_f`` (temporal FWHM of the strain and of
        the force ``delta**k``, time units; NaN if unresolved), ``hump`` (second hump
        above half maximum).
    """
    ns = d.shape[0]
    if imax is None:
        tpk, B_c, i_c = refine_peaks(t, d[:, cols])
    else:  # the parabola of refine_peaks through the three samples around each maximum
        i_c = np.clip(imax[cols], 1, ns - 2)
        z = d[i_c[None, :] + np.arange(-1, 2)[:, None], cols[None, :]]
        tp3, B_c, _ = refine_peaks(t[:3], z)
        tpk = t[i_c] + (tp3 - t[1])
    J = i_c[:, None] + np.arange(-_BAND, _BAND + 1)[None, :]
    valid = (J >= 0) & (J < ns)
    band = d[np.clip(J, 0, ns - 1), cols[:, None]]
    out = {"tpk": tpk, "B_c": B_c, "i_c": i_c}
    Bk = B_c**k
    for name, vals, peak in (("tw_s", band, B_c), ("tw_f", band**k, Bk)):
        level = 0.5 * peak
        lo, hi, found = _walk(vals, valid, i_c, level)
        lo, hi = np.where(found, lo, i_c), np.where(found, hi, i_c + 1)
        out[name] = np.where(found, _band_widths(t, vals, i_c, lo, hi, level), np.nan)
        if name == "tw_s":
            out["hump"] = _humps(band, lo, hi, i_c, B_c)
        for r in np.flatnonzero(~found):
            y = d[:, cols[r]]
            if name == "tw_s":
                out["tw_s"][r] = fwhm(t, y, i_c[r], B_c[r])
                out["hump"][r] = _double_hump(y, i_c[r], B_c[r])
            else:
                out["tw_f"][r] = fwhm(t, y**k, i_c[r], Bk[r])
    return out


def _contact_stats_masked(t, d, sel, k, imax=None):
    """:func:`_contact_stats` of the contacts ``sel`` (boolean mask over the columns of
    ``d``), as arrays over all columns (zero outside ``sel``)."""
    cols = np.flatnonzero(sel)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        st = _contact_stats(t, d, cols, k, imax)
    out = {}
    for key, v in st.items():
        full = np.zeros(sel.size, dtype=v.dtype)
        full[cols] = v
        out[key] = full
    return out


def _window_stats(t, d, x, k, omega, sel, contacts, cell, per, profile=True):
    """Speed, peak and FWHMs over the window contacts ``sel`` (boolean mask over the
    recorded contacts); ``per``: :func:`_contact_stats` of the recorded contacts.
    ``profile=False`` skips the co-moving profile (the half-window settling test)."""
    cols = np.flatnonzero(sel)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return _window_stats_inner(t, d, x, k, omega, cols, contacts[cols], cell, per, profile)


def _kind(contacts, n):
    """Position in the cell of the bead above each contact (contact c: beads c, c+1)."""
    return (np.asarray(contacts) - 1) % n


def _window_stats_inner(t, d, x, k, omega, cols, numbers, cell, per, profile):
    tpk, B_c = per["tpk"][cols], per["B_c"][cols]
    xs = x[cols]
    lin = np.polyfit(xs, tpk, 1)
    c = 1.0 / lin[0]
    # local speed at each contact: X(t) quadratic through (t_c, x_c) (the pulse decelerates
    # slowly as it decays)
    traj = np.polyfit(tpk, xs, 2)
    c_loc = np.polyval(np.polyder(traj), tpk)
    fw_s = per["tw_s"][cols] * c_loc
    fw_f = per["tw_f"][cols] * c_loc
    masses = cell_masses(omega, cell)
    N, M = len(masses), sum(masses)
    if N == 2:
        Vs = float(theory.rescaled_speed(c, k, 1.0, 1.0, omega))
    else:  # tau = t sqrt(N k D^(k+1) / M) for the cell of mass M (unit stiffness, D = 1)
        Vs = float(c / math.sqrt(N * k / M))
    B = float(np.mean(B_c))
    humps = float(np.mean(per["hump"][cols]))
    kind = _kind(numbers, N)  # for the 1:1 dimer: kind 0 = odd contacts (bead c has mass 1)
    kinds_s = tuple(float(np.nanmedian(fw_s[kind == j])) for j in range(N))
    kinds_f = tuple(float(np.nanmedian(fw_f[kind == j])) for j in range(N))
    st = {
        "speed": float(c),
        "Vs": Vs,
        "peak_strain": B,
        "peak_force": float(np.mean(B_c**k)),
        "fwhm_strain": float(np.mean(kinds_s)),
        "fwhm_force": float(np.mean(kinds_f)),
        "fwhm_strain_kinds": kinds_s,
        "double_hump": humps,
        "amplitude_constant": B / Vs ** (2.0 / (k - 1.0)),
        "tpk": tpk,
        "B_c": B_c,
        "x": xs,
        "traj": traj,
        "cols": cols,
    }
    if not profile:
        return st
    xi, y = _profile(t, d, st)
    from ._kernels import bin_sums

    centres, which = _bins(xi)
    cnt, s1, s2, sk = bin_sums(which, y, y**k, centres.size)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = s1 / cnt
        spread = np.sqrt(np.maximum(s2 / cnt - mean**2, 0.0))
        mean_f = sk / cnt
    fw, a, b, ip, wake = _hump(centres, mean)
    st.update(
        fwhm_strain_profile=fw,
        fwhm_force_profile=_hump(centres, mean_f)[0],
        wake=wake,
        xi=xi,
        y=y,
        centres=centres,
        mean=mean,
        spread=spread,
        cnt=cnt,
        core=(a, b, ip),
    )
    return st


def _profile(t, d, stats):
    """Co-moving strain samples, normalised by the slowly decaying amplitude.

    ``xi = x_c - X(t)`` with ``X(t)`` the quadratic peak trajectory; each sample is divided
    by the amplitude ``A(X(t))`` (log-linear fit of B_c over the window) and multiplied by
    the window-mean ``B``, so a pulse that attenuates keeps one profile.
    """
    cols, xs, traj, B_c = stats["cols"], stats["x"], stats["traj"], stats["B_c"]
    lnA = np.polyfit(xs, np.log(B_c), 1)
    X = np.polyval(traj, t)
    rows = np.flatnonzero((X >= xs[0]) & (X <= xs[-1]))
    XX = X[rows]
    norm = stats["peak_strain"] / np.exp(np.polyval(lnA, XX))
    # the samples with |xi| <= _XI_RANGE in row-major (time, contact) order: each row's
    # candidate contacts (sorted xs, one contact of margin each side), then the exact test
    a = np.clip(np.searchsorted(xs, XX - _XI_RANGE, "left") - 1, 0, xs.size)
    b = np.clip(np.searchsorted(xs, XX + _XI_RANGE, "right") + 1, 0, xs.size)
    from ._kernels import profile_samples

    return profile_samples(
        d,
        rows.astype(np.int64),
        np.asarray(cols, np.int64),
        np.ascontiguousarray(xs, dtype=float),
        np.ascontiguousarray(XX, dtype=float),
        np.ascontiguousarray(norm, dtype=float),
        a.astype(np.int64),
        b.astype(np.int64),
        _XI_RANGE,
    )


#: Largest fraction of its amplitude a settled pulse loses per 100 beads.
SETTLED_DECAY = 0.05
#: Largest relative change of the strain FWHM and of ``B / V_s^(2/(k-1))`` between the
#: two halves of the window for a settled pulse.
SETTLED_CHANGE = 0.01
#: Largest wake (relative to the peak) of a settled pulse.
SETTLED_WAKE = 0.5
#: Largest split of the FWHMs of the kinds of contact of a settled pulse.
SETTLED_SPLIT = 0.2


def decay_fraction(x, peaks, kind) -> float:
    """Fraction of the amplitude lost per 100 beads (mean log rate of the kinds of contact).

    Parameters
    ----------
    x : array_like
        Positions (D) of the window contacts.
    peaks : array_like
        Their peak strains ``B_c`` (any positive amplitude: ``B_c**k`` gives the force's).
    kind : array_like of int
        The kind of each contact (its position in the cell).

    Returns
    -------
    float
        ``1 - exp(100 s)``, ``s`` the mean over the kinds of the least-squares slope of
        ``ln peaks`` against ``x`` over the contacts of one kind (negative: the pulse grows).

    Examples
    --------
    >>> import numpy as np
    >>> x = np.arange(50, 210) + 0.5
    >>> B = 0.9 ** (x / 100) * np.where(np.arange(160) % 2, 1.0, 1.1)  # two sublattices
    >>> round(decay_fraction(x, B, np.arange(160) % 2), 12)
    0.1
    """
    x, lnB, kind = np.asarray(x, float), np.log(np.asarray(peaks, float)), np.asarray(kind)
    slopes = [np.polyfit(x[kind == j], lnB[kind == j], 1)[0] for j in np.unique(kind)]
    return float(-np.expm1(100.0 * np.mean(slopes)))


def settled_failures(decay_per_100, settle, wake, split) -> tuple[str, ...]:
    """The settling criteria a pulse fails (empty: the pulse is settled).

    The one definition of a settled pulse (see :mod:`lwa.measure.pulse`):

    - ``"decay"``: it loses more than ``SETTLED_DECAY`` of its
      amplitude per 100 beads;
    - ``"width"``: its strain FWHM changes by ``SETTLED_CHANGE``
      or more between the halves of the window;
    - ``"amplitude_constant"``: so does ``B / V_s^(2/(k-1))``;
    - ``"wake"``: a wake of ``SETTLED_WAKE`` of the peak or more;
    - ``"split"``: the kinds of contact differ in FWHM by
      ``SETTLED_SPLIT`` or more.

    NaN fails.

    Examples
    --------
    >>> settled_failures(0.002, {"fwhm_strain": 0.001, "amplitude_constant": 0.002}, 0.1, 0.01)
    ()
    >>> settled_failures(0.38, {"fwhm_strain": 0.0, "amplitude_constant": 0.0007}, 0.1, 0.01)
    ('decay',)
    """
    ok = {
        "decay": decay_per_100 <= SETTLED_DECAY,
        "width": abs(settle["fwhm_strain"]) < SETTLED_CHANGE,
        "amplitude_constant": abs(settle["amplitude_constant"]) < SETTLED_CHANGE,
        "wake": wake < SETTLED_WAKE,
        "split": split < SETTLED_SPLIT,
    }
    return tuple(name for name, good in ok.items() if not good)


def _check_window(window, beads):
    """First and last measured contact; default ``(max(40, round(0.2 beads)), beads - 40)``."""
    if window is None:
        window = (max(40, int(round(0.2 * beads))), beads - 40)
    lo, hi = (int(w) for w in window)
    if not (40 <= lo and hi <= beads - 25 and hi - lo >= 60):
        raise ValueError(
            f"window={window!r} is not allowed; need 40 <= first, last <= "
            f"beads - 25 = {beads - 25} and last - first >= 60"
        )
    return lo, hi


def _run_chain(ch, velocity, beads, *, method, steps_per_period, event_refinement, where=""):
    """Integrate the kicked chain, sampled every step, until the pulse peak reaches bead
    ``beads - 20`` (the duration doubled up to three times if it has not)."""
    from ..chain import BeadKick, Record, Refinement, StopAtBead, simulate
    from ..chain.simulate import auto_timestep, default_t_end

    kick = BeadKick(float(velocity))
    dt = auto_timestep(ch, kick, method=method, steps_per_period=steps_per_period)
    # an explicit duration: with StopAtBead alone simulate() preallocates 50 x the
    # default duration, which does not fit in memory for long chains sampled every step
    t_end = 3.0 * default_t_end(ch, kick)
    for _ in range(4):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            res = simulate(
                ch,
                kick,
                dt=dt,
                method=method,
                t_end=t_end,
                record=Record(interval=dt, velocities=False),
                refinement=Refinement(events=int(event_refinement)),
                observers=[StopAtBead(beads - 20)],
                progress=False,
            )
        if res.stopped_early:
            return res
        t_end *= 2.0
    raise RuntimeError(  # pragma: no cover - the pulse always arrives
        f"the pulse did not reach bead {beads - 20} ({where})"
    )


def _settle(t, d, x, k, omega, sel, contacts, cell, per, lo, hi):
    """Relative change, second half of the window minus first, over their mean, of the
    strain and force FWHMs, the peak strain, the speed and the amplitude constant."""
    mid = (lo + hi) // 2
    first, second = (
        _window_stats(t, d, x, k, omega, sel & part, contacts, cell, per, profile=False)
        for part in (contacts < mid, contacts >= mid)
    )
    settle = {}
    for q in ("fwhm_strain", "fwhm_force", "peak_strain", "speed", "amplitude_constant"):
        a, b = first[q], second[q]
        settle[q] = float((b - a) / (0.5 * (a + b)))
    return settle


def _alternation(B_c, kind) -> float:
    """``B_odd / B_even - 1`` for two kinds of contact, else the largest over the smallest
    mean peak strain of a kind minus 1."""
    B_kind = np.array([np.mean(B_c[kind == j]) for j in range(kind.max() + 1)])
    if B_kind.size == 2:
        return float(B_kind[0] / B_kind[1] - 1.0)
    return float(B_kind.max() / B_kind.min() - 1.0)


def _shape(full, k):
    """The binned co-moving :class:`Profile` and the :class:`ArchFit` on its core."""
    xi_s, y_s = full["xi"], full["y"]
    centres, mean, spread, cnt = full["centres"], full["mean"], full["spread"], full["cnt"]
    prof = Profile(centres, mean, spread, cnt.astype(int))
    a, b, ip = full["core"]
    lo_e, hi_e = centres[a] - _BIN / 2, centres[b] + _BIN / 2
    core = (xi_s >= lo_e) & (xi_s <= hi_e)
    fw = full["fwhm_strain"]
    g_beta = 2.0 * math.acos(2.0 ** (-(k - 1.0) / 2.0)) / fw if fw > 0 else math.nan
    guess = (full["peak_strain"], g_beta, float(centres[ip])) if math.isfinite(g_beta) else None
    fit = fit_arch(xi_s[core], y_s[core], k, guess=guess)
    inb = (centres >= fit.xi_range[0]) & (centres <= fit.xi_range[1]) & (cnt > 0)
    if np.any(inb):
        res_m = cos_arch(centres[inb], fit.B, fit.beta, 2.0 / (k - 1.0), fit.xi0) - mean[inb]
        fit.rms_mean = float(np.sqrt(np.mean(res_m**2)) / fit.B)
    return prof, fit


def measure_pulse(
    omega: float,
    k: float = 1.5,
    velocity: float = 1.0,
    *,
    beads: int = DEFAULT_BEADS,
    window: tuple | None = None,
    event_refinement: int = 1,
    steps_per_period: float | None = None,
    method: str = "bm4",
    keep_result: bool = False,
    cell=None,
) -> PulseMeasurement:
    """Simulate the 1:1 (or N1:N2) dimer, bead 1 kicked, and measure its settled pulse.

    Parameters
    ----------
    omega : float
        Mass of the even beads (bead 1 has mass 1), > 0; ``omega > 1`` makes the kicked
        bead the light one.
    k : float
        Contact exponent, > 1.
    velocity : float
        Initial velocity of bead 1 (> 0); the discrete chain is scale invariant, so this
        only sets the amplitude.
    beads : int
        Chain length (>= 140).
    window : (int, int), optional
        First and last contact measured; default ``(max(40, round(0.2 beads)), beads - 40)``.
    event_refinement : int
        Passed to :func:`lwa.chain.simulate` (1: no contact-event sub-stepping; see the
        module docstring).
    steps_per_period : float, optional
        Time-step control of :func:`lwa.chain.simulate` (default: the method's).
    method : str
        Integrator.
    keep_result : bool
        Attach the :class:`lwa.chain.SimulationResult` as ``.result`` (not picklable-light).
    cell : str or (int, int), optional
        ``"N1:N2"``: N1 beads of mass 1 then N2 of mass ``omega`` per cell (default 1:1).
        The contacts are then of N = N1 + N2 kinds (the position of the bead above each in
        its cell); the FWHMs are the mean over the kinds of each kind's median,
        ``split`` the spread of the kinds over their mean, ``alternation`` the largest
        over the smallest mean peak strain of a kind minus 1 (for N = 2: odd over even
        contacts minus 1), ``V_s`` in ``tau = t sqrt(N k D^(k+1)/M)``, M the cell's mass.

    Returns
    -------
    PulseMeasurement

    Examples
    --------
    >>> m = measure_pulse(0.25, k=2.0, beads=160)
    >>> m.settled, m.unsettled, round(m.decay_per_100, 3), round(m.fit.rms_mean, 2)
    (False, ('decay',), 0.067, 0.11)
    """
    from ..chain import nondimensional_chain

    k = check_k(k)
    omega = check_positive(omega, "omega", "a finite mass ratio > 0")
    beads = check_beads(beads)
    velocity = check_positive(velocity, "velocity", "a finite kick velocity > 0")
    lo, hi = _check_window(window, beads)
    cell = check_cell(cell)
    ch = nondimensional_chain(cell_masses(omega, cell), beads, k=k)
    res = _run_chain(
        ch,
        velocity,
        beads,
        method=method,
        steps_per_period=steps_per_period,
        event_refinement=event_refinement,
        where=f"omega={omega}, k={k}",
    )
    t = res.t
    # overlaps of contacts c0..c1 only (the window and a margin for the snapshots)
    c0, c1 = lo - 15, min(hi + 15, beads - 1)
    from ._kernels import overlaps_and_peaks

    d, imax = overlaps_and_peaks(res.u, c0, c1 - c0 + 1)
    contacts = np.arange(c0, c1 + 1)
    x = contacts + 0.5
    sel = (contacts >= lo) & (contacts <= hi)
    per = _contact_stats_masked(t, d, sel, k, imax)
    full = _window_stats(t, d, x, k, omega, sel, contacts, cell, per)
    settle = _settle(t, d, x, k, omega, sel, contacts, cell, per, lo, hi)
    kinds = np.asarray(full["fwhm_strain_kinds"])
    split = float(np.ptp(kinds) / np.mean(kinds))
    B_c, xs = full["B_c"], full["x"]
    kind = _kind(contacts[sel], len(cell_masses(omega, cell)))
    alternation = _alternation(B_c, kind)
    decay = decay_fraction(xs, B_c, kind)
    failures = settled_failures(decay, settle, full["wake"], split)
    prof, fit = _shape(full, k)
    meas = PulseMeasurement(
        omega=omega,
        k=k,
        velocity=float(velocity),
        beads=beads,
        window=(lo, hi),
        speed=full["speed"],
        Vs=full["Vs"],
        peak_strain=full["peak_strain"],
        peak_force=full["peak_force"],
        fwhm_strain=full["fwhm_strain"],
        fwhm_force=full["fwhm_force"],
        fwhm_strain_kinds=full["fwhm_strain_kinds"],
        fwhm_strain_profile=full["fwhm_strain_profile"],
        fwhm_force_profile=full["fwhm_force_profile"],
        fwhm_strain_snapshot=_snapshot_fwhm(t, d, x, full["tpk"]),
        amplitude_constant=full["amplitude_constant"],
        wake=full["wake"],
        split=split,
        double_hump=full["double_hump"],
        alternation=alternation,
        decay_per_100=decay,
        settle=settle,
        settled=not failures,
        fit=fit,
        profile=prof,
        energy_drift=float(res.energy_drift),
        wall_time=float(res.wall_time),
        dt=float(res.dt),
        n_steps=int(res.n_steps),
        cell=cell,
        unsettled=failures,
    )
    if keep_result:
        meas.result = res
    return meas
