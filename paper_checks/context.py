"""Shared state of one ``lwa check`` run: cached simulations and measurement helpers.

Every simulated chain is built with :func:`lwa.chain.hertz_chain` and integrated with
:func:`lwa.chain.simulate` at the library's default accuracy. Identical requests share
one integration (:meth:`Context.run`) while the result is held: results are kept, most
recently used first, up to :data:`CACHE_BYTES` of recorded arrays; a result dropped
and requested again is integrated again (bitwise the same numbers: the integration is
deterministic). The measurements of :func:`lwa.measure.sensors.summarize` are kept for
the whole run (:meth:`Context.summary`), so a sweep summarised twice integrates once
and its histories need not be held.

The per-bead table of peaks and FWHMs is :func:`lwa.measure.sensors.peak_table`
(re-exported here). The criteria of qualitative claims live here (see
:func:`formation_bead`, :func:`trailing_ratio`, :func:`leading_dominance`,
:func:`fit_exponent`, :func:`rise_fall_asymmetry`).
"""

from __future__ import annotations

import math
import warnings
from collections import OrderedDict

import numpy as np

from lwa.chain import STANDARD_GRAVITY, drop_velocity
from lwa.measure import crossings
from lwa.measure.sensors import peak_table

__all__ = [
    "G",
    "CACHE_BYTES",
    "Context",
    "result_bytes",
    "drop_velocity",
    "peak_table",
    "formation_bead",
    "trailing_ratio",
    "leading_dominance",
    "fit_exponent",
    "rise_fall_asymmetry",
    "material_of",
]

#: Standard gravity used for drop heights (m/s^2), the chain module's value.
G = STANDARD_GRAVITY

#: Largest memory (bytes) of the arrays of the results a :class:`Context` keeps for reuse.
CACHE_BYTES = 100e6


def result_bytes(result) -> int:
    """Bytes of the arrays a result holds (its records and any cached derived arrays)."""
    return sum(v.nbytes for v in vars(result).values() if isinstance(v, np.ndarray))


def material_of(materials: str, cell: str, j: int) -> str:
    """Material of bead ``j`` (1-based) in a chain built like ``hertz_chain(materials, cell)``."""
    names = materials.split(":")
    counts = [int(c) for c in cell.split(":")] if cell else [1] * len(names)
    seq = [n for n, c in zip(names, counts) for _ in range(c)]
    return seq[(j - 1) % len(seq)]


def _run_key(materials, cell, beads, striker, velocity, gravity, sim_kwargs) -> tuple:
    return (
        materials,
        cell,
        beads,
        striker,
        round(float(velocity), 12),
        gravity,
        tuple(sorted(sim_kwargs.items())),
    )


def _run_job(materials, cell, beads, striker, velocity, gravity, sim_kwargs):
    """Build and integrate one Hertzian chain (module level: usable in a process pool)."""
    from lwa.chain import hertz_chain, simulate

    chain = hertz_chain(materials, cell, beads, striker=striker, gravity=gravity)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return simulate(chain, velocity, progress=False, **sim_kwargs)


class Context:
    """One run: quick flag, simulation cache, figure data.

    Parameters
    ----------
    quick : bool
        Skip the long chains.
    cache_bytes : float
        Memory (bytes) of the results kept for reuse (default :data:`CACHE_BYTES`); the
        most recently used result is always kept.

    Attributes
    ----------
    integrations : int
        Chains integrated so far; ``reintegrations`` of them had been dropped from the
        cache and were requested again.
    """

    def __init__(self, quick: bool = False, cache_bytes: float = CACHE_BYTES):
        if not (cache_bytes >= 0):
            raise ValueError(f"cache_bytes={cache_bytes!r} is not allowed; it must be >= 0")
        self.quick = quick
        self.cache_bytes = float(cache_bytes)
        self._cache: OrderedDict = OrderedDict()
        self._seen: set = set()
        self._summaries: dict = {}
        self._futures: dict = {}
        self.figures: dict = {}
        self.integrations = 0
        self.reintegrations = 0

    def _fetch(self, key, compute):
        """The cached result of ``key`` (now the most recent), or ``compute()`` kept."""
        if key in self._cache:
            self._cache.move_to_end(key)
            return self._cache[key]
        res = compute()
        self.integrations += 1
        self.reintegrations += key in self._seen
        self._seen.add(key)
        self._cache[key] = res
        total = sum(result_bytes(r) for r in self._cache.values())
        while total > self.cache_bytes and len(self._cache) > 1:
            _, old = self._cache.popitem(last=False)
            total -= result_bytes(old)
        return res

    def run(
        self,
        materials="steel:ptfe",
        cell="1:1",
        beads=38,
        *,
        striker="steel",
        velocity=1.37,
        gravity=True,
        **sim_kwargs,
    ):
        """Build and integrate a Hertzian chain (memoised on all arguments).

        Returns
        -------
        lwa.chain.SimulationResult
        """
        key = _run_key(materials, cell, beads, striker, velocity, gravity, sim_kwargs)

        def compute():
            if key in self._futures:
                return self._futures.pop(key).result()
            return _run_job(materials, cell, beads, striker, velocity, gravity, sim_kwargs)

        return self._fetch(key, compute)

    def summary(
        self,
        materials="steel:ptfe",
        cell="1:1",
        beads=38,
        sensors=(13, 24),
        *,
        striker="steel",
        velocity=1.37,
        gravity=True,
        **sim_kwargs,
    ):
        """:func:`lwa.measure.sensors.summarize` of :meth:`run` at ``sensors`` (memoised
        for the whole run, whether or not the result is still cached).

        Returns
        -------
        lwa.measure.sensors.PulseSummary
        """
        from lwa.measure.sensors import summarize

        key = (
            _run_key(materials, cell, beads, striker, velocity, gravity, sim_kwargs),
            tuple(int(j) for j in sensors),
        )
        if key not in self._summaries:
            r = self.run(
                materials,
                cell,
                beads,
                striker=striker,
                velocity=velocity,
                gravity=gravity,
                **sim_kwargs,
            )
            self._summaries[key] = summarize(r, list(key[1]))
        return self._summaries[key]

    def prefetch(self, pool, jobs) -> None:
        """Start runs in a process pool; :meth:`run` with the same arguments waits for them.

        Parameters
        ----------
        pool : concurrent.futures.Executor
        jobs : iterable of dict
            Keyword arguments of :meth:`run` (``materials, cell, beads, striker, velocity,
            gravity`` and simulation keywords).
        """
        for job in jobs:
            job = dict(job)
            args = [
                job.pop(n) for n in ("materials", "cell", "beads", "striker", "velocity", "gravity")
            ]
            key = _run_key(*args, job)
            if key not in self._cache and key not in self._futures:
                self._futures[key] = pool.submit(_run_job, *args, job)

    def run_nondim(self, masses, beads, *, velocity=1.0, k=1.5, **kw):
        """Integrate a non-dimensional chain (theory units; bead 1 kicked, no wall); ``kw``
        go to :func:`lwa.chain.simulate` (observers as a tuple: the cache key hashes them)."""
        from lwa.chain import BeadKick, nondimensional_chain, simulate

        key = ("nd", tuple(masses), beads, velocity, k, tuple(sorted(kw.items())))

        def compute():
            chain = nondimensional_chain(list(masses), beads, k=k)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                return simulate(chain, BeadKick(velocity), progress=False, **kw)

        return self._fetch(key, compute)


def formation_bead(
    values: np.ndarray,
    beads: np.ndarray,
    period: int,
    *,
    rel: float = 0.05,
    steady_from: int | None = None,
    steady_to: int | None = None,
) -> int | None:
    """First bead from which a per-bead quantity stays within ``rel`` of its steady value.

    The steady value is taken per position in the cell (``period`` beads) as the mean over
    beads ``steady_from..steady_to`` (default: the second half of the record).

    Returns
    -------
    int or None
        The first bead j such that every bead from j to ``steady_to`` is within ``rel``.
    """
    beads = np.asarray(beads)
    values = np.asarray(values, float)
    lo = steady_from if steady_from is not None else int(beads[len(beads) // 2])
    hi = steady_to if steady_to is not None else int(beads[-1])
    ok = np.zeros(len(beads), bool)
    for r in range(period):
        sel = beads % period == r
        ref = values[sel & (beads >= lo) & (beads <= hi)]
        if len(ref) == 0 or not np.all(np.isfinite(ref)):
            return None
        m = ref.mean()
        ok[sel] = np.abs(values[sel] - m) <= rel * abs(m)
    inside = beads <= hi
    bad = np.flatnonzero(~ok & inside)
    if len(bad) == 0:
        return int(beads[0])
    nxt = bad[-1] + 1
    return int(beads[nxt]) if nxt < len(beads) and beads[nxt] <= hi else None


def trailing_ratio(result, j: int) -> float:
    """Largest dynamic force after bead j's main pulse, relative to its peak (t <= t_R).

    "After the main pulse" starts at the first minimum after the force has dropped below
    half the peak.
    0 for a clean solitary pulse; near 1 for a train of similar pulses.
    """
    from lwa.measure.sensors import bead_peaks

    p = bead_peaks(result, [j])
    tp, fp = float(p.times[0]), float(p.forces[0])
    tR = p.reflection_time
    f = result.sensor_force(j)
    t = result.t
    after = np.flatnonzero((t > tp) & (f < 0.5 * fp))
    if len(after) == 0:
        return math.nan
    i = after[0]
    while i + 1 < len(f) and f[i + 1] <= f[i]:  # down to the first minimum after the pulse
        i += 1
    sel = (t >= t[i]) & (t <= (tR if math.isfinite(tR) else t[-1]))
    return float(np.max(f[sel]) / fp) if np.any(sel) else math.nan


def leading_dominance(profile: np.ndarray, exclude: int) -> float:
    """Ratio of the largest value of a spatial force profile to the largest value more
    than ``exclude`` beads away from it (inf if nothing else is loaded)."""
    profile = np.asarray(profile, float)
    i = int(np.argmax(profile))
    mask = np.ones(len(profile), bool)
    mask[max(0, i - exclude) : i + exclude + 1] = False
    other = profile[mask].max() if mask.any() else 0.0
    return float(profile[i] / other) if other > 0 else math.inf


def fit_exponent(force: np.ndarray, speed: np.ndarray) -> float:
    """Least-squares slope of log V against log F (``V ~ F^gamma``)."""
    f, v = np.log(np.asarray(force, float)), np.log(np.asarray(speed, float))
    return float(np.polyfit(f, v, 1)[0])


def rise_fall_asymmetry(result, j: int) -> float:
    """``(t_peak - t_up) / (t_down - t_peak)`` of bead j's pulse at half maximum (1 = symmetric).

    Peak and crossings from the interpolant of :mod:`lwa.measure.sensors`."""
    from lwa.measure.sensors import bead_peaks, sensor_signal

    p = bead_peaks(result, [j])
    tp, fp = float(p.times[0]), float(p.forces[0])
    t = result.t
    f, df, d2f = sensor_signal(result, j)
    i = int(np.argmin(np.abs(t - tp)))
    tu, td = crossings(t, f, i, 0.5 * fp, dy=df, d2y=d2f)
    return float((tp - tu) / (td - tp))
