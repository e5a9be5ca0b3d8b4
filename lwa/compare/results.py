"""Result objects of a comparison: one mass ratio (:class:`Comparison`), a sweep (:class:`Sweep`).

Data first: every figure (:meth:`Sweep.plot`) is a thin layer over these objects.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import theory
from ..measure.pulse import jsonable
from .predictions import LABELLINGS

__all__ = ["Comparison", "Sweep", "SweepPlan", "symmetry_table"]


@dataclass
class Comparison:
    """Measurements at one mass ratio (one run per velocity) against the theory.

    Attributes
    ----------
    omega, k : float
    runs : list of PulseMeasurement
        One per kick velocity.
    theory : dict
        ``{(labelling, model): TheoryPoint}``.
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
    def unsettled(self) -> tuple[str, ...]:
        """The settling criteria failed by any run (:func:`lwa.measure.settled_failures`)."""
        return tuple(dict.fromkeys(f for r in self.runs for f in r.unsettled))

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

    def error(self, quantity: str, labelling: str, model: str) -> float:
        """Relative error ``(theory - measured) / measured`` of ``quantity``.

        ``quantity`` is ``"fwhm_strain"``, ``"fwhm_force"``, ``"amplitude_constant"`` or
        ``"beta"`` (theory beta against the fitted one). NaN where the theory has no
        solution.
        """
        tp = self.theory[(labelling, model)]
        if quantity == "beta":
            return (tp.beta - self.beta_fit) / self.beta_fit
        if quantity not in ("fwhm_strain", "fwhm_force", "amplitude_constant"):
            raise ValueError(
                f"quantity={quantity!r} is not allowed; use fwhm_strain, "
                "fwhm_force, amplitude_constant or beta"
            )
        meas = getattr(self, quantity)
        return (getattr(tp, quantity) - meas) / meas

    def models(self) -> tuple[str, ...]:
        """The models held against the measurement, in table order."""
        return tuple(dict.fromkeys(m for _, m in self.theory))

    def measured(self) -> dict:
        """The measured quantities of the settled pulse (means over the runs)."""
        return {
            "fwhm_strain": self.fwhm_strain,
            "fwhm_force": self.fwhm_force,
            "amplitude_constant": self.amplitude_constant,
            "settled": self.settled,
            "unsettled": list(self.unsettled),
            "decay_per_100": float(np.mean([r.decay_per_100 for r in self.runs])),
        }

    def prediction(self, labelling: str, model: str) -> dict:
        """One model's entry of :meth:`record`'s ``predictions``: the
        :class:`~lwa.compare.predictions.TheoryPoint` (``model, labelling, omega, exists,
        beta, width, fwhm_strain, fwhm_force, amplitude_constant, reason`` and the model's
        extra keys; null where the model has no pulse) and the relative errors
        ``err_fwhm_strain, err_fwhm_force, err_amplitude_constant, err_beta``
        (:meth:`error`)."""
        out = self.theory[(labelling, model)].to_dict()
        for q in ("fwhm_strain", "fwhm_force", "amplitude_constant", "beta"):
            e = self.error(q, labelling, model)
            out["err_" + q] = float(e) if math.isfinite(e) else None
        return out

    def record(self, models=None) -> dict:
        """JSON row: the measured quantities of :meth:`row` and ``predictions``, one
        object per labelling and model (:meth:`prediction`), in table order."""
        models = self.models() if models is None else tuple(models)
        out = self.row()
        out["predictions"] = [self.prediction(lab, c) for lab in LABELLINGS for c in models]
        return out

    def row(self) -> dict:
        """The measured quantities, one flat dict (the first columns of
        :func:`lwa.compare.write_csv`; the predictions are in :meth:`record`)."""
        r0 = self.runs[0]
        return {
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
            "unsettled": list(self.unsettled),
            "energy_drift": float(np.max([r.energy_drift for r in self.runs])),
            "wall_time": float(np.sum([r.wall_time for r in self.runs])),
        }


@dataclass(frozen=True)
class SweepPlan:
    """What a sweep will hold, known before its runs: the mass ratios (sorted), k, the
    models and the labellings (the attributes of :class:`Sweep` that do not depend on the
    measurements); given to ``sweep(while_running=...)``."""

    omegas: np.ndarray
    k: float
    models: tuple
    labellings: tuple = LABELLINGS


@dataclass
class Sweep:
    """A sweep over mass ratios at one k: one :class:`Comparison` per omega.

    Attributes
    ----------
    k : float
    models : tuple of str
        Names of the registered models held against the measurements.
    comparisons : list of Comparison
        Sorted by omega.
    settings : dict
        beads, velocities, window, event_refinement, workers, wall time.
    """

    k: float
    models: tuple
    comparisons: list
    settings: dict = field(default_factory=dict)

    @property
    def labellings(self) -> tuple:
        """The labellings every model is evaluated under (see :mod:`lwa.compare.predictions`)."""
        return LABELLINGS

    @property
    def omegas(self) -> np.ndarray:
        """The mass ratios of the sweep, sorted."""
        return np.array([c.omega for c in self.comparisons])

    def rows(self) -> list[dict]:
        """One JSON row per omega: the measured quantities and ``predictions``
        (:meth:`Comparison.record`)."""
        return [c.record(self.models) for c in self.comparisons]

    def errors(self, quantity: str, labelling: str, model: str) -> np.ndarray:
        """Relative error of one model/labelling at every omega (NaN: no solution)."""
        return np.array([c.error(quantity, labelling, model) for c in self.comparisons])

    @property
    def settled(self) -> np.ndarray:
        """Whether the pulse settled, at every omega."""
        return np.array([c.settled for c in self.comparisons])

    def worst(
        self, quantity: str, labelling: str, model: str, settled_only: bool = True
    ) -> tuple[float, float]:
        """``(omega, error)`` of the largest absolute relative error over the sweep.

        Only omegas whose pulse settled count unless ``settled_only=False``; NaN, NaN if
        the theory exists at none of them.
        """
        e = self.errors(quantity, labelling, model)
        if settled_only:
            e = np.where(self.settled, e, np.nan)
        if not np.any(np.isfinite(e)):
            return math.nan, math.nan
        i = int(np.nanargmax(np.abs(e)))
        return float(self.omegas[i]), float(e[i])

    def plot(self, quantity: str = "fwhm_strain", ax=None):
        """Measured points and every model's line against omega (:mod:`lwa.plots.compare`).

        ``quantity`` is ``"fwhm_strain"``, ``"fwhm_force"`` or ``"amplitude_constant"``;
        returns the :class:`~lwa.plots.compare.CompareFigureData` that was drawn.
        """
        from ..plots import compare as pc

        if quantity == "amplitude_constant":
            return pc.plot_amplitude_constant(self, ax=ax)
        return pc.plot_fwhm(self, ax=ax, quantity=quantity)

    def plot_errors(self, quantity: str = "fwhm_strain", ax=None):
        """Relative error of every model and labelling against omega; returns what was drawn."""
        from ..plots import compare as pc

        return pc.plot_errors(self, ax=ax, quantity=quantity)

    def plot_files(self, outdir) -> dict:
        """Draw and write the figures of :func:`lwa.plots.compare.save_all` into
        ``outdir``; returns ``{name: path}``."""
        from ..plots import compare as pc

        return pc.save_all(self, outdir)

    def to_dict(self, profiles: bool = False) -> dict:
        """Rows (each with its ``predictions``), every run and the symmetry table, JSON-ready."""
        return jsonable(
            {
                "k": self.k,
                "models": list(self.models),
                "settings": self.settings,
                "rows": self.rows(),
                "runs": [[r.to_dict(profile=profiles) for r in c.runs] for c in self.comparisons],
                "symmetry": symmetry_table(self),
            }
        )


def symmetry_table(sw: Sweep, rtol: float = 1e-6) -> list[dict]:
    """Pairs ``omega, 1/omega`` present in a sweep and the relative difference of the
    measured FWHMs, amplitude constant and fitted beta (the discrete chain is symmetric).
    Empty for N1:N2 cells other than 1:1, which have no such symmetry.

    Examples
    --------
    >>> from lwa.compare import sweep
    >>> s = sweep([0.5, 2.0], 1.5, velocities=(1.0,), beads=160, workers=1)
    >>> row = symmetry_table(s)[0]
    >>> row["omega"], row["omega_inverse"], abs(row["fwhm_strain"]) < 0.01
    (0.5, 2.0, True)
    """
    out = []
    if sw.settings.get("cell", "1:1") != "1:1":  # (1,1,w) and (1,1,1/w) are different chains
        return out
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
