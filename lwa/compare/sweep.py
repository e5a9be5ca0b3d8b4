"""Orchestration: one mass ratio (:func:`compare_point`) or a sweep (:func:`sweep`).

The runs go to any ``concurrent.futures.Executor`` (or anything with ``submit``, such as
a dask ``distributed.Client``); the default is a local process pool.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import Executor, ProcessPoolExecutor

import numpy as np

from ..measure.pulse import (
    DEFAULT_BEADS,
    DEFAULT_VELOCITIES,
    check_beads,
    check_cell,
    measure_pulse,
)
from ..models import parse_models
from ..progress import progress_bar
from ..validate import check_count, check_k, check_omega, check_positive, check_velocities
from .predictions import theory_predictions
from .results import Comparison, Sweep, SweepPlan

__all__ = ["compare_point", "sweep"]


def _run_task(omega, k, velocity, beads, event_refinement, steps_per_period, cell=(1, 1)):
    return measure_pulse(
        omega,
        k,
        velocity,
        beads=beads,
        event_refinement=event_refinement,
        steps_per_period=steps_per_period,
        cell=cell,
    )


def _predict_task(omega, k, names, cell=(1, 1)):
    return theory_predictions(omega, k, names, cell)


def compare_point(
    omega: float,
    k: float = 1.5,
    *,
    velocities=DEFAULT_VELOCITIES,
    beads: int = DEFAULT_BEADS,
    models="all",
    event_refinement: int = 1,
    steps_per_period: float | None = None,
    cell=None,
) -> Comparison:
    """Measure the pulse at one mass ratio (one run per velocity) and add every model.

    ``models`` selects registered models (``"all"``, names, or a comma-separated
    string). ``cell="N1:N2"`` simulates N1 beads of mass 1 and N2 of mass ``omega`` per
    cell (default 1:1).

    Examples
    --------
    >>> c = compare_point(1.0, 1.5, velocities=(1.0,), beads=160, models="m1")
    >>> round(c.error("fwhm_strain", "heavy", "m1"), 3)   # Nesterenko's limit is 4.8 % wide
    0.048
    """
    k = check_k(k)
    omega = check_positive(omega, "omega", "a finite mass ratio > 0")
    vs = check_velocities(velocities)
    names = parse_models(models)
    cell = check_cell(cell)
    runs = [_run_task(omega, k, v, beads, event_refinement, steps_per_period, cell) for v in vs]
    return Comparison(omega, k, runs, theory_predictions(omega, k, names, cell))


def _default_workers() -> int:
    try:
        n = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        n = os.cpu_count() or 1
    return max(1, n)


def sweep(
    omegas,
    k: float = 1.5,
    *,
    models="all",
    velocities=DEFAULT_VELOCITIES,
    beads: int = DEFAULT_BEADS,
    executor: Executor | None = None,
    workers: int | None = None,
    event_refinement: int = 1,
    steps_per_period: float | None = None,
    progress: bool | None = None,
    cell=None,
    while_running=None,
) -> Sweep:
    """Compare theory and simulation over mass ratios, runs in parallel.

    Parameters
    ----------
    omegas : array_like
        Mass ratios of the simulated chains (> 0; values > 1 test the omega <-> 1/omega
        symmetry).
    k : float
        Contact exponent (> 1).
    models : "all" or str or sequence
        Registered models (:func:`lwa.models.model_names`) held against the chain.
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
        Passed to :func:`lwa.measure.measure_pulse`.
    progress : bool, optional
        tqdm bar over the runs (default: on if stderr is a terminal).
    cell : str or (int, int), optional
        ``"N1:N2"``: N1 beads of mass 1 and N2 of mass omega per cell (default 1:1).
    while_running : callable, optional
        Called once, with the :class:`lwa.compare.SweepPlan` of the sweep, in this
        process after every task is submitted, while the workers run them (e.g. what the
        figures will need: :func:`lwa.plots.compare.prepare`); with ``workers=1``, before
        the runs.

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
    vs = check_velocities(velocities)
    names = parse_models(models)
    beads = check_beads(beads)
    if workers is not None:
        check_count(workers, "workers", minimum=1)
    cell = check_cell(cell)
    tasks = [
        (float(o), k, v, beads, int(event_refinement), steps_per_period, cell)
        for o in om
        for v in vs
    ]
    n_workers = _default_workers() if workers is None else int(workers)
    n_workers = min(n_workers, len(tasks) + len(om))
    bar = progress_bar(len(tasks), progress, desc=f"lwa compare k={k:g}", unit="run")
    t0 = time.perf_counter()
    # the models' predictions, one task per mass ratio, go to the same workers as the
    # runs, and first: the exact dimer solver takes ~1 s per ratio (a thread of this
    # process would be one core's worth of them), the runs ~0.1 s each
    pred_tasks = [(float(o), k, names, cell) for o in om]
    plan = SweepPlan(np.array([float(o) for o in om]), k, names)
    results = [None] * len(tasks)
    predictions = [None] * len(om)
    own = None
    try:
        if executor is None and n_workers == 1:
            if while_running is not None:
                while_running(plan)
            predictions = [_predict_task(*a) for a in pred_tasks]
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
            pred_futs = [ex.submit(_predict_task, *a) for a in pred_tasks]
            futs = [ex.submit(_run_task, *a) for a in tasks]
            if while_running is not None:
                # the workers exist (a fork-context pool starts them all at its first
                # submit), so nothing this does is inherited half-done by a child
                while_running(plan)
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
            predictions = [f.result() for f in pred_futs]
    finally:
        if bar is not None:
            bar.close()
        if own is not None:
            own.shutdown()
    comps = []
    nv = len(vs)
    for n, o in enumerate(om):
        runs = results[n * nv : (n + 1) * nv]
        comps.append(Comparison(float(o), k, runs, predictions[n]))
    settings = {
        "cell": f"{cell[0]}:{cell[1]}",
        "beads": beads,
        "velocities": list(vs),
        "window": list(comps[0].runs[0].window),
        "event_refinement": int(event_refinement),
        "steps_per_period": steps_per_period,
        "workers": n_workers if executor is None else type(executor).__name__,
        "wall_time_s": time.perf_counter() - t0,
    }
    return Sweep(k, names, comps, settings)
