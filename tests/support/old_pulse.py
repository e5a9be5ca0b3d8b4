"""The settled-pulse measurement of lwa.compare as it was before the vectorised rewrite.

Kept verbatim (imports made absolute) as the reference that tests/compare/test_sweep.py holds
the current :func:`lwa.measure.measure_pulse` against: the same simulated record measured
by the per-contact loops, the per-snapshot spline FWHM (SciPy spline, bounded maximum,
Brent roots), the arch fit with a finite-difference Jacobian and the two half-windows
measured in full.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import asdict, dataclass

import numpy as np

from lwa import theory
from lwa.chain import BeadKick, Record, Refinement, StopAtBead
from lwa.measure.primitives import fwhm, level_walk, refine_peaks
from lwa.models.longwave import cos_arch
from lwa.validate import check_count, check_k, check_positive

__all__ = [
    "DEFAULT_BEADS",
    "DEFAULT_VELOCITIES",
    "Profile",
    "ArchFit",
    "PulseMeasurement",
    "fit_arch",
    "measure_pulse",
    "jsonable",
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
        Relative loss of ``B`` per 100 beads (fit over the window).
    settle : dict
        Relative change, second half of the window minus first, of ``fwhm_strain``,
        ``fwhm_force``, ``peak_strain``, ``speed``, ``amplitude_constant``.
    settled : bool
    fit : ArchFit
    profile : Profile
    energy_drift, wall_time, dt : float
    n_steps : int
    cell : (int, int)
        Bead counts N1:N2 of the cell (N1 of mass 1, N2 of mass ``omega``).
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

    def plot(self, ax=None, models=None):
        """The co-moving profile, the fitted arch and each model's profile
        (:func:`lwa.plots.compare.plot_profile`); returns what was drawn."""
        from lwa.plots.compare import plot_profile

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
    from scipy.optimize import least_squares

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

    def resid(p):
        return cos_arch(xi, p[0], p[1], power, p[2]) - y

    sol = least_squares(
        resid, np.asarray(guess, float), method="lm", x_scale="jac", xtol=1e-12, ftol=1e-12
    )
    B, b, x0 = float(sol.x[0]), abs(float(sol.x[1])), float(sol.x[2])
    rms = float(np.sqrt(np.mean(sol.fun**2)) / B) if B > 0 else math.nan
    return ArchFit(B, b, x0, rms, (float(xi.min()), float(xi.max())), int(xi.size))


def _double_hump(y, i, peak, depth=0.1):
    """Whether y, above half of ``peak`` around sample i, has a second hump: a dip of more
    than ``depth * peak`` below a later local maximum on either side of the peak."""
    lo, hi = level_walk(y, i, 0.5 * peak)
    for seg in (y[lo : i + 1][::-1], y[i : hi + 1]):
        if seg.size > 2 and np.any(seg - np.minimum.accumulate(seg) > depth * peak):
            return True
    return False


def _binned(xi, y):
    """Mean, spread and count of samples on the profile grid."""
    edges = np.arange(-_XI_RANGE, _XI_RANGE + _BIN / 2, _BIN)
    nb = edges.size - 1
    which = np.clip(np.digitize(xi, edges) - 1, 0, nb - 1)
    cnt = np.bincount(which, minlength=nb)[:nb].astype(float)
    s1 = np.bincount(which, y, minlength=nb)[:nb]
    s2 = np.bincount(which, y * y, minlength=nb)[:nb]
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = s1 / cnt
        spread = np.sqrt(np.maximum(s2 / cnt - mean**2, 0.0))
    return 0.5 * (edges[:-1] + edges[1:]), mean, spread, cnt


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


def _snapshot_fwhm(t, d, x, tpk, n_snap=80):
    """Mean spline FWHM of instantaneous profiles whose peak lies inside the window."""
    from lwa.measure.sensors import spatial_fwhm

    ts = np.linspace(tpk[3], tpk[-4], n_snap)
    idx = np.unique(np.searchsorted(t, ts))
    out = []
    for s in idx:
        prof = d[s]
        j = int(np.argmax(prof))
        lo, hi = max(j - 12, 0), min(j + 13, prof.size)
        if lo == 0 or hi == prof.size:
            continue
        w = spatial_fwhm(prof[lo:hi], x[lo:hi])
        if math.isfinite(w):
            out.append(w)
    return float(np.mean(out)) if out else math.nan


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


def _window_stats(t, d, x, k, omega, sel, contacts, cell=(1, 1)):
    """Speed, peak and FWHMs over the window contacts ``sel`` (boolean mask)."""
    cols = np.flatnonzero(sel)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return _window_stats_inner(t, d, x, k, omega, cols, contacts[cols], cell)


def _kind(contacts, n):
    """Position in the cell of the bead above each contact (contact c: beads c, c+1)."""
    return (np.asarray(contacts) - 1) % n


def _window_stats_inner(t, d, x, k, omega, cols, numbers, cell=(1, 1)):
    dT = np.ascontiguousarray(d[:, cols].T)  # one row per contact
    tpk, B_c, i_c = refine_peaks(t, dT.T)
    xs = x[cols]
    lin = np.polyfit(xs, tpk, 1)
    c = 1.0 / lin[0]
    # local speed at each contact: X(t) quadratic through (t_c, x_c) (the pulse decelerates
    # slowly as it decays)
    traj = np.polyfit(tpk, xs, 2)
    c_loc = np.polyval(np.polyder(traj), tpk)
    fw_s = np.array([fwhm(t, dT[n], i_c[n], B_c[n]) for n in range(cols.size)]) * c_loc
    fw_f = np.array([fwhm(t, dT[n] ** k, i_c[n], B_c[n] ** k) for n in range(cols.size)]) * c_loc
    masses = cell_masses(omega, cell)
    N, M = len(masses), sum(masses)
    if N == 2:
        Vs = float(theory.rescaled_speed(c, k, 1.0, 1.0, omega))
    else:  # tau = t sqrt(N k D^(k+1) / M) for the cell of mass M (unit stiffness, D = 1)
        Vs = float(c / math.sqrt(N * k / M))
    B = float(np.mean(B_c))
    humps = float(np.mean([_double_hump(dT[n], i_c[n], B_c[n]) for n in range(cols.size)]))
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
    xi, y = _profile(t, d, st)
    centres, mean, spread, cnt = _binned(xi, y)
    fw, a, b, ip, wake = _hump(centres, mean)
    _, mean_f, _, _ = _binned(xi, y**k)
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
    xi_all = xs[None, :] - XX[:, None]
    norm = stats["peak_strain"] / np.exp(np.polyval(lnA, XX))
    dd = d[np.ix_(rows, cols)] * norm[:, None]
    keep = np.abs(xi_all) <= _XI_RANGE
    return xi_all[keep], dd[keep]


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
    >>> m.settled, round(m.fit.rms_mean, 2)
    (True, 0.11)
    """
    from lwa.chain import nondimensional_chain, simulate

    k = check_k(k)
    omega = check_positive(omega, "omega", "a finite mass ratio > 0")
    beads = check_beads(beads)
    velocity = check_positive(velocity, "velocity", "a finite kick velocity > 0")
    if window is None:
        window = (max(40, int(round(0.2 * beads))), beads - 40)
    lo, hi = (int(w) for w in window)
    if not (40 <= lo and hi <= beads - 25 and hi - lo >= 60):
        raise ValueError(
            f"window={window!r} is not allowed; need 40 <= first, last <= "
            f"beads - 25 = {beads - 25} and last - first >= 60"
        )
    cell = check_cell(cell)
    ch = nondimensional_chain(cell_masses(omega, cell), beads, k=k)
    from lwa.chain.simulate import auto_timestep, default_t_end

    dt = auto_timestep(
        ch, BeadKick(float(velocity)), method=method, steps_per_period=steps_per_period
    )
    # an explicit duration: with stop_at_bead alone simulate() preallocates 50 x the
    # default duration, which does not fit in memory for long chains sampled every step
    t_end = 3.0 * default_t_end(ch, BeadKick(float(velocity)))
    for _ in range(4):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            res = simulate(
                ch,
                BeadKick(float(velocity)),
                dt=dt,
                method=method,
                t_end=t_end,
                progress=False,
                record=Record(interval=dt, velocities=False),
                refinement=Refinement(events=int(event_refinement)),
                observers=[StopAtBead(beads - 20)],
            )
        if res.stopped_early:
            break
        t_end *= 2.0
    else:  # pragma: no cover - the pulse always arrives
        raise RuntimeError(f"the pulse did not reach bead {beads - 20} (omega={omega}, k={k})")
    t = res.t
    # overlaps of contacts c0..c1 only (the window and a margin for the snapshots)
    c0, c1 = lo - 15, min(hi + 15, beads - 1)
    u = res.u
    d = np.maximum(u[:, c0 : c1 + 1] - u[:, c0 + 1 : c1 + 2], 0.0)
    del u
    contacts = np.arange(c0, c1 + 1)
    x = contacts + 0.5
    sel = (contacts >= lo) & (contacts <= hi)
    full = _window_stats(t, d, x, k, omega, sel, contacts, cell)
    mid = (lo + hi) // 2
    first = _window_stats(t, d, x, k, omega, sel & (contacts < mid), contacts, cell)
    second = _window_stats(t, d, x, k, omega, sel & (contacts >= mid), contacts, cell)
    settle = {}
    for q in ("fwhm_strain", "fwhm_force", "peak_strain", "speed", "amplitude_constant"):
        a, b = first[q], second[q]
        settle[q] = float((b - a) / (0.5 * (a + b)))
    kinds = np.asarray(full["fwhm_strain_kinds"])
    split = float(np.ptp(kinds) / np.mean(kinds))
    settled = bool(
        abs(settle["fwhm_strain"]) < 0.01
        and abs(settle["amplitude_constant"]) < 0.01
        and full["wake"] < 0.5
        and split < 0.2
    )
    B_c, xs = full["B_c"], full["x"]
    kind = _kind(contacts[sel], len(cell_masses(omega, cell)))
    B_kind = np.array([np.mean(B_c[kind == j]) for j in range(kind.max() + 1)])
    if B_kind.size == 2:
        alternation = float(B_kind[0] / B_kind[1] - 1.0)
    else:
        alternation = float(B_kind.max() / B_kind.min() - 1.0)
    decay = float(-np.polyfit(xs, np.log(B_c), 1)[0] * 100.0)

    # co-moving profile and the arch fit on its core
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
    snap = _snapshot_fwhm(t, d, x, full["tpk"])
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
        fwhm_strain_snapshot=snap,
        amplitude_constant=full["amplitude_constant"],
        wake=full["wake"],
        split=split,
        double_hump=full["double_hump"],
        alternation=alternation,
        decay_per_100=decay,
        settle=settle,
        settled=bool(settled),
        fit=fit,
        profile=prof,
        energy_drift=float(res.energy_drift),
        wall_time=float(res.wall_time),
        dt=float(res.dt),
        n_steps=int(res.n_steps),
        cell=cell,
    )
    if keep_result:
        meas.result = res
    return meas
