"""Theory versus simulation: the settled pulse of the discrete dimer against the LWA.

The harness integrates the non-dimensional 1:1 dimer of eq1-eq2 (contact force
``delta**k``, unit stiffness, masses ``1`` and ``omega`` alternating, bead 1 of mass 1
kicked, no striker, no wall, no gravity) with :func:`lwa.chain.simulate`, measures the
settled solitary pulse far from the kick, and holds every measurement against
:mod:`lwa.theory` for each closure and for both labellings of the chain.

Measurement of the settled pulse (:func:`measure_pulse`)
--------------------------------------------------------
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
  by up to ~7 %), and ``fwhm_strain_snapshot``, the mean spline FWHM of ~200
  instantaneous profiles (the lattice-biased estimate).
* **Shape**: least-squares fit of ``B cos^(2/(k-1))(beta (xi - xi0))`` (zero outside one
  arch; free ``B, beta, xi0``) to the raw samples of the core of the pulse (from the
  maximum of the mean profile outwards while it stays above 1 % of it and has not passed
  a minimum below 1/4 of it, so the radiation behind a dimer pulse is left out);
  ``fit.rms`` is the rms residual of the samples over ``B`` (including the scatter of the
  discrete pulse about its mean profile), ``fit.rms_mean`` that of the mean profile (the
  shape error alone).
* **Settling**: the window is cut in two halves and every quantity re-measured in each;
  ``settle`` holds the relative changes (second half minus first, over the mean).
  ``settled`` requires |change| < 1 % for the strain FWHM and for
  ``B / V_s^(2/(k-1))``, a wake (largest mean-profile value outside the main hump)
  below half the peak, and a ``split`` (relative difference of the FWHMs of the two
  kinds of contact) below 20 % (above it one kind sees a second hump above half maximum:
  the pulse is not a single arch). The peak itself is not required to be stable: a dimer pulse
  sheds radiation and decays (``decay_per_100`` is the relative loss of ``B`` per 100
  beads: < 0.1 % near the special ratios of exact solitary waves, tens of % for
  intermediate ratios), while its scale-free shape stays put (the chain is scale
  invariant).
* **Alternation**: contacts of the two kinds (heavy bead above or below the light one)
  peak differently; ``alternation = B_odd / B_even - 1`` (odd ``c``: bead ``c`` has mass 1).

``event_refinement=1`` (no contact-event sub-stepping) is the default: it is ~15x faster
for chains with rattling light beads, and its relative energy drift (~1e-7) changes the
measured widths and amplitude constant by < 1e-5 relative (checked in the tests), far
below the effects measured here.

Labellings and the omega <-> 1/omega symmetry
---------------------------------------------
The infinite chain with masses ``(1, omega)`` is the chain ``(omega, 1)`` shifted by one
bead, i.e. ``(1, 1/omega)`` with time rescaled by ``sqrt(omega)``. Widths (units of D),
the peak strain and ``V_s`` (tau uses ``m1 + m2``) are invariant, so the measured
FWHM and ``B / V_s^(2/(k-1))`` must agree at ``omega`` and ``1/omega``
(:func:`symmetry_table`). The theory is not invariant: it depends on which bead is
called ``m1``. Every comparison therefore carries the theory under both labellings:
``"heavy"`` (m1 = the heavy bead, theory at ``min(omega, 1/omega)``) and ``"light"``
(m1 = the light bead, theory at ``max(omega, 1/omega)``), for each closure.

Examples
--------
>>> from lwa.compare import measure_pulse
>>> m = measure_pulse(1.0, k=1.5, beads=160)
>>> round(m.fwhm_strain, 2), round(m.amplitude_constant, 2)     # monomer
(1.73, 3.35)
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import sys
import time
import warnings
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import asdict, dataclass, field

import numpy as np

from . import theory

__all__ = [
    "CLOSURES",
    "LABELLINGS",
    "DEFAULT_VELOCITIES",
    "DEFAULT_BEADS",
    "Profile",
    "ArchFit",
    "PulseMeasurement",
    "TheoryPoint",
    "Comparison",
    "Sweep",
    "measure_pulse",
    "fit_arch",
    "theory_point",
    "theory_predictions",
    "compare_point",
    "sweep",
    "symmetry_table",
    "parse_closures",
    "check_omega",
    "check_k",
    "write_csv",
    "write_markdown",
    "write_json",
    "write_outputs",
    "markdown_table",
]

#: The closures of :mod:`lwa.theory`, in table order.
CLOSURES = ("m1", "m2", "sum")
#: The two labellings of a chain: which of its beads the theory calls m1.
LABELLINGS = ("heavy", "light")
#: Default chain length (window contacts 50..210).
DEFAULT_BEADS = 250
#: Default kick velocities of bead 1 (the exponent of B ~ V_s^(2/(k-1)) is fitted over them).
DEFAULT_VELOCITIES = (0.5, 1.0, 2.0)

_BIN = 0.05  # profile bin width (D)
_XI_RANGE = 12.0  # profile half-range collected around the peak (D)
_MAX_FIT = 20000  # samples used by the arch fit (uniform subsample)


# -- input checks -----------------------------------------------------------------------
def check_k(k) -> float:
    """Validate a contact exponent: a finite number > 1 (``"3/2"`` strings accepted).

    Examples
    --------
    >>> check_k("3/2")
    1.5
    """
    if isinstance(k, str):
        from fractions import Fraction

        try:
            k = float(Fraction(k.strip()))
        except (ValueError, ZeroDivisionError):
            raise ValueError(
                f"k={k!r} is not allowed; give a number > 1 such as 3/2 or 2.5"
            ) from None
    if (
        isinstance(k, bool)
        or not isinstance(k, (int, float, np.integer, np.floating))
        or not math.isfinite(k)
        or not k > 1
    ):
        raise ValueError(f"k={k!r} is not allowed; the contact exponent must be a number > 1")
    return float(k)


def check_omega(omega) -> np.ndarray:
    """Validate mass ratios: a non-empty 1-D array of finite values > 0.

    Examples
    --------
    >>> check_omega([0.5, 1]).tolist()
    [0.5, 1.0]
    """
    try:
        arr = np.atleast_1d(np.asarray(omega, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"omega={omega!r} is not allowed; give numbers > 0") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"omega={omega!r} is not allowed; give one or more numbers > 0")
    bad = arr[~(np.isfinite(arr) & (arr > 0))]
    if bad.size:
        raise ValueError(
            f"omega={float(bad[0])!r} is not allowed; the mass ratio m2/m1 of the simulated "
            "chain must be finite and > 0"
        )
    return arr


def parse_closures(closure) -> tuple[str, ...]:
    """``"all"`` or one of ``m1, m2, sum`` (or a sequence of them) -> tuple of closures.

    Examples
    --------
    >>> parse_closures("all")
    ('m1', 'm2', 'sum')
    """
    if isinstance(closure, str):
        items = list(CLOSURES) if closure == "all" else [c.strip() for c in closure.split(",")]
    else:
        items = list(closure)
    for c in items:
        if c not in CLOSURES:
            raise ValueError(
                f"closure={c!r} is not allowed; use 'all' or one of {', '.join(CLOSURES)}"
            )
    if not items:
        raise ValueError("closure='' is not allowed; use 'all' or one of m1, m2, sum")
    return tuple(dict.fromkeys(items))


def _check_beads(beads) -> int:
    if isinstance(beads, bool) or not isinstance(beads, (int, np.integer)) or beads < 140:
        raise ValueError(
            f"beads={beads!r} is not allowed; use an integer >= 140 (the pulse "
            "needs ~40 beads to form and a window of >= 60 beads to be measured)"
        )
    return int(beads)


def _check_velocities(velocities) -> tuple[float, ...]:
    vs = np.atleast_1d(np.asarray(velocities, dtype=float))
    if vs.size == 0 or not np.all(np.isfinite(vs)) or np.any(vs <= 0):
        raise ValueError(
            f"velocities={velocities!r} is not allowed; give one or more kick velocities > 0"
        )
    return tuple(float(v) for v in vs)


# -- data objects -----------------------------------------------------------------------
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

    def to_dict(self, profile: bool = False) -> dict:
        """All fields as JSON-ready values (the profile only if ``profile=True``)."""
        d = {k: v for k, v in self.__dict__.items() if k not in ("fit", "profile", "result")}
        d["window"] = list(self.window)
        d["fit"] = asdict(self.fit)
        d["fit"]["xi_range"] = list(self.fit.xi_range)
        if profile:
            d["profile"] = self.profile.to_dict()
        return _jsonable(d)


@dataclass
class TheoryPoint:
    """The theory for one closure and labelling of a chain.

    ``omega`` is the ratio the theory is evaluated at (``min(w, 1/w)`` for labelling
    ``"heavy"``, ``max(w, 1/w)`` for ``"light"``). ``exists`` is False where the arch has
    no solution (beta not real, or B not finite and positive): then every value is NaN and
    ``reason`` says why.
    """

    closure: str
    labelling: str
    omega: float
    exists: bool
    beta: float
    width: float
    fwhm_strain: float
    fwhm_force: float
    amplitude_constant: float
    reason: str = ""


@dataclass
class Comparison:
    """Measurements at one mass ratio (one run per velocity) against the theory.

    Attributes
    ----------
    omega, k : float
    runs : list of PulseMeasurement
        One per kick velocity.
    theory : dict
        ``{(labelling, closure): TheoryPoint}``.
    """

    omega: float
    k: float
    runs: list
    theory: dict

    # measured quantities: means over the velocities (the chain is scale invariant)
    def _mean(self, name):
        return float(np.mean([getattr(r, name) for r in self.runs]))

    @property
    def fwhm_strain(self) -> float:
        """Measured FWHM of the strain (D), mean over the runs."""
        return self._mean("fwhm_strain")

    @property
    def fwhm_force(self) -> float:
        """Measured FWHM of the force (D), mean over the runs."""
        return self._mean("fwhm_force")

    @property
    def fwhm_strain_snapshot(self) -> float:
        """Snapshot (lattice-biased) strain FWHM (D), mean over the runs."""
        return self._mean("fwhm_strain_snapshot")

    @property
    def amplitude_constant(self) -> float:
        """Measured ``B / V_s^(2/(k-1))``, mean over the runs."""
        return self._mean("amplitude_constant")

    @property
    def beta_fit(self) -> float:
        """Wavenumber of the least-squares arch, mean over the runs."""
        return float(np.mean([r.fit.beta for r in self.runs]))

    @property
    def fit_rms(self) -> float:
        """rms residual of the arch fit over the samples, relative to B."""
        return float(np.mean([r.fit.rms for r in self.runs]))

    @property
    def fit_rms_mean(self) -> float:
        """rms residual of the arch fit over the mean profile, relative to B."""
        return float(np.mean([r.fit.rms_mean for r in self.runs]))

    @property
    def settled(self) -> bool:
        """Whether the pulse settled in every run."""
        return all(r.settled for r in self.runs)

    @property
    def exponent(self) -> float:
        """Fitted exponent p of ``B = C V_s^p`` over the runs (NaN with one velocity)."""
        if len(self.runs) < 2:
            return math.nan
        x = np.log([r.Vs for r in self.runs])
        y = np.log([r.peak_strain for r in self.runs])
        if np.ptp(x) == 0:
            return math.nan
        return float(np.polyfit(x, y, 1)[0])

    @property
    def heavy_omega(self) -> float:
        """The theory's omega when m1 is the heavy bead: ``min(omega, 1/omega)``."""
        return min(self.omega, 1.0 / self.omega)

    def error(self, quantity: str, labelling: str, closure: str) -> float:
        """Relative error ``(theory - measured) / measured`` of ``quantity``.

        ``quantity`` is ``"fwhm_strain"``, ``"fwhm_force"``, ``"amplitude_constant"`` or
        ``"beta"`` (theory beta against the fitted one). NaN where the theory has no
        solution.
        """
        tp = self.theory[(labelling, closure)]
        if quantity == "beta":
            return (tp.beta - self.beta_fit) / self.beta_fit
        if quantity not in ("fwhm_strain", "fwhm_force", "amplitude_constant"):
            raise ValueError(
                f"quantity={quantity!r} is not allowed; use fwhm_strain, "
                "fwhm_force, amplitude_constant or beta"
            )
        meas = getattr(self, quantity)
        return (getattr(tp, quantity) - meas) / meas

    def row(self, closures=CLOSURES) -> dict:
        """One flat table row (see :func:`write_csv` for the columns)."""
        r0 = self.runs[0]
        row = {
            "k": self.k,
            "omega": self.omega,
            "omega_heavy": self.heavy_omega,
            "speed": r0.speed / r0.velocity ** ((self.k - 1) / (self.k + 1)),
            "Vs_over_v0": r0.Vs / r0.velocity ** ((self.k - 1) / (self.k + 1)),
            "peak_strain_over_v0": r0.peak_strain / r0.velocity ** (2 / (self.k + 1)),
            "fwhm_strain": self.fwhm_strain,
            "fwhm_strain_odd": float(np.mean([r.fwhm_strain_kinds[0] for r in self.runs])),
            "fwhm_strain_even": float(np.mean([r.fwhm_strain_kinds[1] for r in self.runs])),
            "fwhm_strain_profile": self._mean("fwhm_strain_profile"),
            "fwhm_strain_snapshot": self.fwhm_strain_snapshot,
            "fwhm_force": self.fwhm_force,
            "amplitude_constant": self.amplitude_constant,
            "exponent": self.exponent,
            "exponent_theory": float(theory.amplitude_exponent(self.k)),
            "beta_fit": self.beta_fit,
            "fit_rms": self.fit_rms,
            "fit_rms_mean": self.fit_rms_mean,
            "wake": float(np.max([r.wake for r in self.runs])),
            "split": float(np.max([r.split for r in self.runs])),
            "double_hump": float(np.max([r.double_hump for r in self.runs])),
            "alternation": float(np.mean([r.alternation for r in self.runs])),
            "decay_per_100": float(np.mean([r.decay_per_100 for r in self.runs])),
            "settle_fwhm": float(np.max([abs(r.settle["fwhm_strain"]) for r in self.runs])),
            "settle_peak": float(np.max([abs(r.settle["peak_strain"]) for r in self.runs])),
            "settle_constant": float(
                np.max([abs(r.settle["amplitude_constant"]) for r in self.runs])
            ),
            "settled": self.settled,
            "energy_drift": float(np.max([r.energy_drift for r in self.runs])),
            "wall_time": float(np.sum([r.wall_time for r in self.runs])),
        }
        for lab in LABELLINGS:
            for c in closures:
                tp = self.theory[(lab, c)]
                p = f"{lab}_{c}_"
                row[p + "omega"] = tp.omega
                row[p + "exists"] = tp.exists
                row[p + "beta"] = tp.beta
                row[p + "width"] = tp.width
                row[p + "fwhm_strain"] = tp.fwhm_strain
                row[p + "fwhm_force"] = tp.fwhm_force
                row[p + "amplitude_constant"] = tp.amplitude_constant
                row[p + "err_fwhm_strain"] = self.error("fwhm_strain", lab, c)
                row[p + "err_fwhm_force"] = self.error("fwhm_force", lab, c)
                row[p + "err_amplitude_constant"] = self.error("amplitude_constant", lab, c)
                row[p + "err_beta"] = self.error("beta", lab, c)
                row[p + "reason"] = tp.reason
        return row


@dataclass
class Sweep:
    """A sweep over mass ratios at one k: one :class:`Comparison` per omega.

    Attributes
    ----------
    k : float
    closures : tuple of str
    comparisons : list of Comparison
        Sorted by omega.
    settings : dict
        beads, velocities, window, event_refinement, workers, wall time.
    """

    k: float
    closures: tuple
    comparisons: list
    settings: dict = field(default_factory=dict)

    @property
    def omegas(self) -> np.ndarray:
        """The mass ratios of the sweep, sorted."""
        return np.array([c.omega for c in self.comparisons])

    def rows(self) -> list[dict]:
        """One flat dict per omega (the CSV rows)."""
        return [c.row(self.closures) for c in self.comparisons]

    def errors(self, quantity: str, labelling: str, closure: str) -> np.ndarray:
        """Relative error of one closure/labelling at every omega (NaN: no solution)."""
        return np.array([c.error(quantity, labelling, closure) for c in self.comparisons])

    @property
    def settled(self) -> np.ndarray:
        """Whether the pulse settled, at every omega."""
        return np.array([c.settled for c in self.comparisons])

    def worst(
        self, quantity: str, labelling: str, closure: str, settled_only: bool = True
    ) -> tuple[float, float]:
        """``(omega, error)`` of the largest |relative error| over the sweep.

        Only omegas whose pulse settled count unless ``settled_only=False``; NaN, NaN if
        the theory exists at none of them.
        """
        e = self.errors(quantity, labelling, closure)
        if settled_only:
            e = np.where(self.settled, e, np.nan)
        if not np.any(np.isfinite(e)):
            return math.nan, math.nan
        i = int(np.nanargmax(np.abs(e)))
        return float(self.omegas[i]), float(e[i])

    def to_dict(self, profiles: bool = False) -> dict:
        """Rows, every run and the symmetry table as JSON-ready values."""
        return _jsonable(
            {
                "k": self.k,
                "closures": list(self.closures),
                "settings": self.settings,
                "rows": self.rows(),
                "runs": [[r.to_dict(profile=profiles) for r in c.runs] for c in self.comparisons],
                "symmetry": symmetry_table(self),
            }
        )


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        f = float(obj)
        return f if math.isfinite(f) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    return obj


# -- measurement --------------------------------------------------------------------------
def _arch(xi, B, beta, xi0, power):
    ph = beta * (xi - xi0)
    c = np.cos(np.clip(ph, -np.pi / 2, np.pi / 2))
    return np.where(np.abs(ph) <= np.pi / 2, B * np.clip(c, 0.0, None) ** power, 0.0)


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
        return _arch(xi, p[0], p[1], p[2], power) - y

    sol = least_squares(
        resid, np.asarray(guess, float), method="lm", x_scale="jac", xtol=1e-12, ftol=1e-12
    )
    B, b, x0 = float(sol.x[0]), abs(float(sol.x[1])), float(sol.x[2])
    rms = float(np.sqrt(np.mean(sol.fun**2)) / B) if B > 0 else math.nan
    return ArchFit(B, b, x0, rms, (float(xi.min()), float(xi.max())), int(xi.size))


def _peaks(t, d):
    """Refined peak time and value of each column of d (samples x contacts)."""
    i = np.argmax(d, axis=0)
    cols = np.arange(d.shape[1])
    i = np.clip(i, 1, d.shape[0] - 2)
    y0, y1, y2 = d[i - 1, cols], d[i, cols], d[i + 1, cols]
    h = t[1] - t[0]
    den = y0 - 2 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(den < 0, 0.5 * (y0 - y2) / den, 0.0)
    s = np.clip(s, -1, 1)
    tp = t[i] + s * h
    yp = y1 - 0.25 * (y0 - y2) * s
    return tp, yp, i


def _temporal_fwhm(t, y, i, peak):
    """Half-maximum crossings nearest to sample i (linear interpolation); NaN at the ends."""
    half = 0.5 * peak
    lo = i
    while lo > 0 and y[lo] >= half:
        lo -= 1
    hi = i
    n = y.size
    while hi < n - 1 and y[hi] >= half:
        hi += 1
    if y[lo] >= half or y[hi] >= half:
        return math.nan
    tl = t[lo] + (half - y[lo]) * (t[lo + 1] - t[lo]) / (y[lo + 1] - y[lo])
    tr = t[hi - 1] + (half - y[hi - 1]) * (t[hi] - t[hi - 1]) / (y[hi] - y[hi - 1])
    return tr - tl


def _double_hump(y, i, peak, depth=0.1):
    """Whether y, above half of ``peak`` around sample i, has a second hump: a dip of more
    than ``depth * peak`` below a later local maximum on either side of the peak."""
    half = 0.5 * peak
    lo = i
    while lo > 0 and y[lo] >= half:
        lo -= 1
    hi = i
    while hi < y.size - 1 and y[hi] >= half:
        hi += 1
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
    fw = _temporal_fwhm(centres, m, ip, top)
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
    from .chain.measure import spatial_fwhm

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


def _window_stats(t, d, x, k, omega, sel, contacts):
    """Speed, peak and FWHMs over the window contacts ``sel`` (boolean mask)."""
    cols = np.flatnonzero(sel)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return _window_stats_inner(t, d, x, k, omega, cols, contacts[cols])


def _window_stats_inner(t, d, x, k, omega, cols, numbers):
    dT = np.ascontiguousarray(d[:, cols].T)  # one row per contact
    tpk, B_c, i_c = _peaks(t, dT.T)
    xs = x[cols]
    lin = np.polyfit(xs, tpk, 1)
    c = 1.0 / lin[0]
    # local speed at each contact: X(t) quadratic through (t_c, x_c) (the pulse decelerates
    # slowly as it decays)
    traj = np.polyfit(tpk, xs, 2)
    c_loc = np.polyval(np.polyder(traj), tpk)
    fw_s = np.array([_temporal_fwhm(t, dT[n], i_c[n], B_c[n]) for n in range(cols.size)]) * c_loc
    fw_f = (
        np.array([_temporal_fwhm(t, dT[n] ** k, i_c[n], B_c[n] ** k) for n in range(cols.size)])
        * c_loc
    )
    Vs = float(theory.rescaled_speed(c, k, 1.0, 1.0, omega))
    B = float(np.mean(B_c))
    humps = float(np.mean([_double_hump(dT[n], i_c[n], B_c[n]) for n in range(cols.size)]))
    odd = (numbers % 2) == 1  # odd contact c: bead c (above it) has mass 1
    kinds_s = (float(np.nanmedian(fw_s[odd])), float(np.nanmedian(fw_s[~odd])))
    kinds_f = (float(np.nanmedian(fw_f[odd])), float(np.nanmedian(fw_f[~odd])))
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
) -> PulseMeasurement:
    """Simulate the 1:1 dimer (masses 1, omega; bead 1 kicked) and measure its settled pulse.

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
        First and last contact measured; default ``(round(0.35 beads), beads - 40)``.
    event_refinement : int
        Passed to :func:`lwa.chain.simulate` (1: no contact-event sub-stepping; see the
        module docstring).
    steps_per_period : float, optional
        Time-step control of :func:`lwa.chain.simulate` (default: the method's).
    method : str
        Integrator.
    keep_result : bool
        Attach the :class:`lwa.chain.SimulationResult` as ``.result`` (not picklable-light).

    Returns
    -------
    PulseMeasurement

    Examples
    --------
    >>> m = measure_pulse(0.25, k=2.0, beads=160)
    >>> m.settled, round(m.fit.rms_mean, 2)
    (True, 0.11)
    """
    from .chain import nondimensional_chain, simulate

    k = check_k(k)
    omega = float(check_omega(omega)[0])
    beads = _check_beads(beads)
    if not (isinstance(velocity, (int, float)) and math.isfinite(velocity) and velocity > 0):
        raise ValueError(f"velocity={velocity!r} is not allowed; the kick velocity must be > 0")
    if window is None:
        window = (max(40, int(round(0.2 * beads))), beads - 40)
    lo, hi = (int(w) for w in window)
    if not (40 <= lo and hi <= beads - 25 and hi - lo >= 60):
        raise ValueError(
            f"window={window!r} is not allowed; need 40 <= first, last <= "
            f"beads - 25 = {beads - 25} and last - first >= 60"
        )
    ch = nondimensional_chain([1.0, omega], beads, k=k)
    from .chain.simulate import auto_timestep, default_t_end

    dt = auto_timestep(
        ch, float(velocity), method=method, steps_per_period=steps_per_period, kick="bead1"
    )
    # an explicit duration: with stop_at_bead alone simulate() preallocates 50 x the
    # default duration, which does not fit in memory for long chains sampled every step
    t_end = 3.0 * default_t_end(ch, float(velocity), "bead1")
    for _ in range(4):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            res = simulate(
                ch,
                float(velocity),
                kick="bead1",
                dt=dt,
                method=method,
                t_end=t_end,
                sample_interval=dt,
                stop_at_bead=beads - 20,
                record_velocities=False,
                event_refinement=int(event_refinement),
                progress=False,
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
    full = _window_stats(t, d, x, k, omega, sel, contacts)
    mid = (lo + hi) // 2
    first = _window_stats(t, d, x, k, omega, sel & (contacts < mid), contacts)
    second = _window_stats(t, d, x, k, omega, sel & (contacts >= mid), contacts)
    settle = {}
    for q in ("fwhm_strain", "fwhm_force", "peak_strain", "speed", "amplitude_constant"):
        a, b = first[q], second[q]
        settle[q] = float((b - a) / (0.5 * (a + b)))
    ko, ke = full["fwhm_strain_kinds"]
    split = float(abs(ko - ke) / (0.5 * (ko + ke)))
    settled = bool(
        abs(settle["fwhm_strain"]) < 0.01
        and abs(settle["amplitude_constant"]) < 0.01
        and full["wake"] < 0.5
        and split < 0.2
    )
    B_c, xs = full["B_c"], full["x"]
    odd = (contacts[sel] % 2) == 1
    alternation = float(np.mean(B_c[odd]) / np.mean(B_c[~odd]) - 1.0)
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
        res_m = _arch(centres[inb], fit.B, fit.beta, fit.xi0, 2.0 / (k - 1.0)) - mean[inb]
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
    )
    if keep_result:
        meas.result = res
    return meas


# -- theory -------------------------------------------------------------------------------
def theory_point(
    omega_theory: float, k: float, closure: str, labelling: str = "heavy"
) -> TheoryPoint:
    """The theory's beta, widths and amplitude constant at one ratio (NaN where none).

    Examples
    --------
    >>> tp = theory_point(1.0, 1.5, "m1")
    >>> round(tp.width, 4), tp.exists
    (4.9673, True)
    """
    ok_beta, ok_B = (bool(v) for v in theory.existence(omega_theory, k, closure))
    reason = ""
    if not ok_beta:
        reason = "G+H+I <= 0: no real beta"
    elif not ok_B:
        reason = "B not finite and positive"
    if not (ok_beta and ok_B):  # no arch: nothing to compare with
        nan = math.nan
        return TheoryPoint(
            closure, labelling, float(omega_theory), False, nan, nan, nan, nan, nan, reason
        )
    b = float(theory.beta(omega_theory, k, 1.0, closure))
    w = float(theory.width(omega_theory, k, 1.0, closure))
    fs = float(theory.fwhm_strain(omega_theory, k, 1.0, closure))
    ff = float(theory.fwhm_force(omega_theory, k, 1.0, closure))
    ac = float(theory.amplitude_constant(omega_theory, k, closure))
    return TheoryPoint(closure, labelling, float(omega_theory), True, b, w, fs, ff, ac, reason)


def theory_predictions(omega: float, k: float, closures=CLOSURES) -> dict:
    """``{(labelling, closure): TheoryPoint}`` for the chain with masses (1, omega).

    Labelling ``"heavy"`` evaluates the theory at ``min(omega, 1/omega)`` (m1 = the heavy
    bead), ``"light"`` at ``max(omega, 1/omega)``.

    Examples
    --------
    >>> p = theory_predictions(2.0, 1.5, ["m1"])
    >>> round(p[("heavy", "m1")].width, 2), round(p[("light", "m1")].width, 2)
    (6.4, 4.1)
    """
    k = check_k(k)
    closures = parse_closures(closures)
    out = {}
    for lab in LABELLINGS:
        ot = min(omega, 1.0 / omega) if lab == "heavy" else max(omega, 1.0 / omega)
        for c in closures:
            out[(lab, c)] = theory_point(ot, k, c, lab)
    return out


# -- comparison and sweeps -----------------------------------------------------------------
def _run_task(omega, k, velocity, beads, event_refinement, steps_per_period):
    return measure_pulse(
        omega,
        k,
        velocity,
        beads=beads,
        event_refinement=event_refinement,
        steps_per_period=steps_per_period,
    )


def compare_point(
    omega: float,
    k: float = 1.5,
    *,
    velocities=DEFAULT_VELOCITIES,
    beads: int = DEFAULT_BEADS,
    closures="all",
    event_refinement: int = 1,
    steps_per_period: float | None = None,
) -> Comparison:
    """Measure the pulse at one mass ratio (one run per velocity) and add the theory.

    Examples
    --------
    >>> c = compare_point(1.0, 1.5, velocities=(1.0,), beads=160, closures="m1")
    >>> round(c.error("fwhm_strain", "heavy", "m1"), 3)   # Nesterenko's limit is 4.8 % wide
    0.048
    """
    k = check_k(k)
    omega = float(check_omega(omega)[0])
    vs = _check_velocities(velocities)
    closures = parse_closures(closures)
    runs = [_run_task(omega, k, v, beads, event_refinement, steps_per_period) for v in vs]
    return Comparison(omega, k, runs, theory_predictions(omega, k, closures))


def _default_workers() -> int:
    try:
        n = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        n = os.cpu_count() or 1
    return max(1, n)


def _progress(total, progress, desc):
    if progress is None:
        progress = sys.stderr.isatty()
    if not progress:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover
        return None
    return tqdm(total=total, desc=desc, unit="run", file=sys.stderr, leave=False)


def sweep(
    omegas,
    k: float = 1.5,
    *,
    closures="all",
    velocities=DEFAULT_VELOCITIES,
    beads: int = DEFAULT_BEADS,
    executor: Executor | None = None,
    workers: int | None = None,
    event_refinement: int = 1,
    steps_per_period: float | None = None,
    progress: bool | None = None,
) -> Sweep:
    """Compare theory and simulation over mass ratios, runs in parallel.

    Parameters
    ----------
    omegas : array_like
        Mass ratios of the simulated chains (> 0; values > 1 test the omega <-> 1/omega
        symmetry).
    k : float
        Contact exponent (> 1).
    closures : "all" or str or sequence
        Closures of the theory to compare.
    velocities : sequence of float
        Kick velocities; one run each per omega (the exponent is fitted over them).
    beads : int
        Chain length.
    executor : concurrent.futures.Executor, optional
        Where the runs go. Anything with ``submit(fn, *args) -> future`` whose futures
        have ``result()`` works: a ``ThreadPoolExecutor``, a ``ProcessPoolExecutor``, a
        dask ``distributed.Client`` (its futures are used directly). Default: a local
        ``ProcessPoolExecutor`` with ``workers`` processes (runs serially in-process for
        ``workers=1``).
    workers : int, optional
        Processes of the default executor (default: the CPUs available; more only
        oversubscribes, the kernels are single-threaded).
    event_refinement, steps_per_period
        Passed to :func:`measure_pulse`.
    progress : bool, optional
        tqdm bar over the runs (default: on if stderr is a terminal).

    Returns
    -------
    Sweep

    Examples
    --------
    >>> s = sweep([0.1, 1.0], 1.5, velocities=(1.0,), beads=160, workers=1)
    >>> [round(c.fwhm_strain, 2) for c in s.comparisons]
    [3.24, 1.73]
    """
    k = check_k(k)
    om = np.sort(check_omega(omegas))
    vs = _check_velocities(velocities)
    closures = parse_closures(closures)
    beads = _check_beads(beads)
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1
    ):
        raise ValueError(f"workers={workers!r} is not allowed; use an integer >= 1")
    tasks = [
        (float(o), k, v, beads, int(event_refinement), steps_per_period) for o in om for v in vs
    ]
    n_workers = _default_workers() if workers is None else int(workers)
    n_workers = min(n_workers, len(tasks))
    bar = _progress(len(tasks), progress, f"lwa compare k={k:g}")
    t0 = time.perf_counter()
    results = [None] * len(tasks)
    own = None
    try:
        if executor is None and n_workers == 1:
            for i, a in enumerate(tasks):
                results[i] = _run_task(*a)
                if bar is not None:
                    bar.update(1)
        else:
            if executor is None:
                own = ProcessPoolExecutor(max_workers=n_workers)
                ex = own
            else:
                ex = executor
            futs = [ex.submit(_run_task, *a) for a in tasks]
            index = {id(f): i for i, f in enumerate(futs)}
            from concurrent.futures import Future, as_completed

            if all(isinstance(f, Future) for f in futs):
                it = as_completed(futs)
            else:  # e.g. dask futures: collect in order
                it = iter(futs)
            for f in it:
                results[index[id(f)]] = f.result()
                if bar is not None:
                    bar.update(1)
    finally:
        if bar is not None:
            bar.close()
        if own is not None:
            own.shutdown()
    comps = []
    nv = len(vs)
    for n, o in enumerate(om):
        runs = results[n * nv : (n + 1) * nv]
        comps.append(Comparison(float(o), k, runs, theory_predictions(float(o), k, closures)))
    settings = {
        "beads": beads,
        "velocities": list(vs),
        "window": list(comps[0].runs[0].window),
        "event_refinement": int(event_refinement),
        "steps_per_period": steps_per_period,
        "workers": n_workers if executor is None else type(executor).__name__,
        "wall_time_s": time.perf_counter() - t0,
    }
    return Sweep(k, closures, comps, settings)


def symmetry_table(sw: Sweep, rtol: float = 1e-6) -> list[dict]:
    """Pairs ``omega, 1/omega`` present in a sweep and the relative difference of the
    measured FWHMs, amplitude constant and fitted beta (the discrete chain is symmetric).

    Examples
    --------
    >>> s = sweep([0.5, 2.0], 1.5, velocities=(1.0,), beads=160, workers=1)
    >>> row = symmetry_table(s)[0]
    >>> row["omega"], row["omega_inverse"], abs(row["fwhm_strain"]) < 0.01
    (0.5, 2.0, True)
    """
    out = []
    comps = sw.comparisons
    for a in comps:
        if a.omega >= 1:
            continue
        for b in comps:
            if abs(b.omega * a.omega - 1.0) <= rtol * 10:
                row = {"omega": a.omega, "omega_inverse": b.omega}
                for q in ("fwhm_strain", "fwhm_force", "amplitude_constant", "beta_fit"):
                    va, vb = getattr(a, q), getattr(b, q)
                    row[q] = (vb - va) / va
                out.append(row)
                break
    return out


# -- writers ------------------------------------------------------------------------------
def write_csv(sw: Sweep, path=None) -> str:
    """Write the sweep's table as CSV (one row per omega); returns the text.

    Columns: ``k, omega, omega_heavy``, measured ``speed`` and ``Vs_over_v0`` and
    ``peak_strain_over_v0`` (per unit kick velocity, scaled by the chain's invariance),
    ``fwhm_strain[_std|_snapshot], fwhm_force, amplitude_constant, exponent[_theory],
    beta_fit, fit_rms, alternation, decay_per_100, settle_*, settled, energy_drift,
    wall_time``; then for each labelling (heavy, light) and closure the theory's
    ``omega, exists, beta, width, fwhm_strain, fwhm_force, amplitude_constant``, the
    relative errors ``err_fwhm_strain, err_fwhm_force, err_amplitude_constant, err_beta``
    (``(theory - measured)/measured``; empty where no solution) and ``reason``.
    """
    rows = sw.rows()
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0].keys()), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow(
            {
                k: (
                    ""
                    if isinstance(v, float) and not math.isfinite(v)
                    else (f"{v:.8g}" if isinstance(v, float) else v)
                )
                for k, v in r.items()
            }
        )
    text = buf.getvalue()
    if path is not None:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    return text


def _pct(e) -> str:
    return "no solution" if not math.isfinite(e) else f"{100 * e:+.1f}%"


def markdown_table(sw: Sweep) -> str:
    """The Markdown summary: measured values and the error of every closure/labelling."""
    lab_name = {"heavy": "m1 = heavy", "light": "m1 = light"}
    cols = [(lab, c) for lab in LABELLINGS for c in sw.closures]
    lines = [
        f"## Theory versus simulation, k = {sw.k:g}",
        "",
        f"Chain: {sw.settings.get('beads')} beads, kick velocities "
        f"{sw.settings.get('velocities')}, window contacts "
        f"{sw.settings.get('window')}. Errors are (theory - measured)/measured; "
        "'m1 = heavy' evaluates the theory at min(omega, 1/omega), 'm1 = light' at "
        "max(omega, 1/omega).",
        "",
    ]
    for title, q, mq in (
        ("FWHM of the strain (D)", "fwhm_strain", "fwhm_strain"),
        ("FWHM of the force (D)", "fwhm_force", "fwhm_force"),
        ("B / V_s^(2/(k-1))", "amplitude_constant", "amplitude_constant"),
    ):
        lines += [f"### {title}", ""]
        head = ["omega", "measured"] + [f"{c} ({lab_name[lab]})" for lab, c in cols]
        lines.append("| " + " | ".join(head) + " |")
        lines.append("|" + "---|" * len(head))
        for cmp in sw.comparisons:
            flag = "" if cmp.settled else " (not settled)"
            if max(r.double_hump for r in cmp.runs) > 0.5:
                flag += " (2 humps)"
            cells = [f"{cmp.omega:.4g}", f"{getattr(cmp, mq):.4g}{flag}"]
            for lab, c in cols:
                tp = cmp.theory[(lab, c)]
                v = getattr(tp, q)
                e = cmp.error(q, lab, c)
                cells.append("no solution" if not math.isfinite(v) else f"{v:.4g} ({_pct(e)})")
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    lines += [
        "### Shape, exponent, settling",
        "",
        "| omega | beta fit | fit rms / B (samples; mean profile) | exponent (theory "
        f"{float(theory.amplitude_exponent(sw.k)):.4g}) | alternation | decay / 100 beads"
        " | settle FWHM | settle B | wake | split | 2 humps | FWHM (profile; snapshots) |"
        " settled |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for cmp in sw.comparisons:
        r = cmp.row(sw.closures)
        lines.append(
            f"| {cmp.omega:.4g} | {r['beta_fit']:.4f} | {r['fit_rms']:.1%}; "
            f"{r['fit_rms_mean']:.1%} | "
            f"{r['exponent']:.5f} | {r['alternation']:+.2%} | {r['decay_per_100']:.2%} | "
            f"{r['settle_fwhm']:.2%} | {r['settle_peak']:.2%} | {r['wake']:.2f} | "
            f"{r['split']:.1%} | {r['double_hump']:.0%} | {r['fwhm_strain_profile']:.3f}; "
            f"{r['fwhm_strain_snapshot']:.3f} | {'yes' if r['settled'] else 'NO'} |"
        )
    sym = symmetry_table(sw)
    if sym:
        lines += [
            "",
            "### Discrete omega <-> 1/omega symmetry (relative difference of the measurements)",
            "",
            "| omega | 1/omega | FWHM strain | FWHM force | B/V_s^p | beta fit |",
            "|---|---|---|---|---|---|",
        ]
        for s in sym:
            lines.append(
                f"| {s['omega']:.4g} | {s['omega_inverse']:.4g} | "
                f"{s['fwhm_strain']:+.2e} | {s['fwhm_force']:+.2e} | "
                f"{s['amplitude_constant']:+.2e} | {s['beta_fit']:+.2e} |"
            )
    return "\n".join(lines) + "\n"


def write_markdown(sw: Sweep, path=None) -> str:
    """Write :func:`markdown_table` to ``path`` (if given); returns the text."""
    text = markdown_table(sw)
    if path is not None:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    return text


def write_json(sw: Sweep, path=None, profiles: bool = False) -> str:
    """The sweep as JSON (rows, every run, the symmetry table); returns the text."""
    text = json.dumps(sw.to_dict(profiles=profiles), indent=1)
    if path is not None:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    return text


def write_outputs(sw: Sweep, outdir, figures: bool = True) -> dict:
    """Write ``table.csv``, ``table.md``, ``sweep.json`` and the figures into ``outdir``.

    Returns ``{name: path}``.
    """
    os.makedirs(outdir, exist_ok=True)
    paths = {
        "csv": os.path.join(outdir, "table.csv"),
        "md": os.path.join(outdir, "table.md"),
        "json": os.path.join(outdir, "sweep.json"),
    }
    write_csv(sw, paths["csv"])
    write_markdown(sw, paths["md"])
    write_json(sw, paths["json"], profiles=True)
    if figures:
        from .plots import compare as pc

        paths.update(pc.save_all(sw, outdir))
    return paths
