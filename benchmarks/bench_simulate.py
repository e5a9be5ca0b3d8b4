"""Benchmark of the ``lwa simulate`` user path: fixed cost, marginal cost at equal accuracy,
and LAMMPS as a peer.

Every figure is a ratio against a baseline measured in the same run.

* **fixed cost**: wall time of ``lwa simulate --beads 10 --velocity 1 --no-progress`` (the
  paper's steel chain, striker, wall, gravity; a fresh process, the numba cache warm)
  minus that of ``python -c "import numpy"``, median of ``--repeat`` runs each; and the
  largest imports of the run (``python -X importtime``). The same command with numba
  imported first, as it loads by itself (its SciPy probes run), interleaved with them:
  what ``lwa.cli.simulate._load_numba_without_scipy`` saves (``--fixed-only`` runs this
  section alone and writes no results page).
* **marginal cost at equal accuracy**, 1000 beads (steel:PTFE 1:1 dimer of the paper's
  beads, steel striker at 1.37 m/s, no gravity, no wall). The measurement is that of
  ``lwa simulate`` (:func:`lwa.measure.sensors.first_peak` on the dynamic sensor force):
  the time-of-flight speed between sensor beads 50 and 100 and the peak force at both.
  Its error is the largest relative error of the three against a converged reference
  (lwa ``bm4`` at dt/4, every step recorded; its own difference from dt/2 is reported).
  lwa runs with its defaults (``bm4``, automatic dt, start and contact-event refinement,
  every step recorded up to the record cap); the baseline is a plain vectorised-numpy
  velocity Verlet that records the two sensor forces at every step. The numpy dt that
  reaches lwa's error is found on dt_lwa / 2^m (interpolated in log-log between the
  two bracketing m); the cost ratio is taken there and at equal dt.
  Cost of lwa: wall time of the measured run minus that of a 20-step run (the fixed part
  of :func:`lwa.chain.simulate`), per simulated ms; also its marginal cost between 2 and
  6 ms (it grows with time: the contact-event refinement follows the rattling wake);
  best of ``--repeat``, interleaved. The numpy Verlet costs the same at every step.
* **LAMMPS**: :mod:`bench_lammps` (skipped with a message where there is none). The
  damped chain against LAMMPS's damping models is :mod:`bench_lammps_damped`, run alone
  (accuracy only, no timing).

Usage::

    python benchmarks/bench_simulate.py [--repeat 3] [--lammps-python PATH] [--json out.json]
        [--markdown benchmarks/RESULTS_simulate.md] [--fixed-only]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, ROOT)

import bench_lammps  # noqa: E402
from _common import machine, write_results  # noqa: E402

__all__ = ["main"]

VELOCITY = 1.37
SENSORS = (50, 100)


# --- fixed cost -----------------------------------------------------------------------------


#: ``lwa simulate`` with numba imported first, as it loads by itself (SciPy with it): the
#: general import, against which :func:`lwa.cli.simulate._load_numba_without_scipy` is
#: measured (it does nothing once numba is loaded).
NUMBA_FIRST = (
    "import numba, numba.np.arraymath, runpy, sys\n"
    "sys.argv = ['lwa', *sys.argv[1:]]\n"
    "runpy.run_module('lwa.cli', run_name='__main__')"
)


def _loaded_heavy(env, argv, first: str = "") -> list[str]:
    """The heavy modules in ``sys.modules`` after ``lwa`` ``argv`` in a fresh process
    (after the code ``first``)."""
    probe = (
        f"{first}import contextlib, io, sys\nfrom lwa.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    main({argv!r})\n"
        "print(' '.join(m for m in ('numba', 'scipy', 'sympy', 'matplotlib') if m in sys.modules))"
    )
    return subprocess.run(
        [sys.executable, "-c", probe], env=env, capture_output=True, text=True, check=True
    ).stdout.split()


def fixed_cost(repeat: int) -> dict:
    """Median wall times (s) of a fresh numpy import and of a 10-bead lwa simulate, with
    numba loaded without its SciPy probes (what the command does) and as it loads by
    itself (:data:`NUMBA_FIRST`), the three interleaved."""
    env = dict(os.environ, PYTHONPATH=ROOT)
    numpy_cmd = [sys.executable, "-c", "import numpy"]
    argv = ["simulate", "--beads", "10", "--velocity", "1", "--no-progress"]
    sim_cmd = [sys.executable, "-m", "lwa.cli", *argv]
    general_cmd = [sys.executable, "-c", NUMBA_FIRST, *argv]

    def wall(cmd):
        t0 = time.perf_counter()
        subprocess.run(cmd, env=env, check=True, capture_output=True)
        return time.perf_counter() - t0

    wall(sim_cmd)  # the numba cache is warm from here on
    wall(general_cmd)
    t_np, t_sim, t_gen = [], [], []
    for _ in range(repeat):  # interleaved: the load moves all alike
        t_np.append(wall(numpy_cmd))
        t_sim.append(wall(sim_cmd))
        t_gen.append(wall(general_cmd))
    r = subprocess.run(
        [sys.executable, "-X", "importtime", *sim_cmd[1:]], env=env, capture_output=True, text=True
    )
    tops = []
    for line in r.stderr.splitlines():
        if not line.startswith("import time:") or "|" not in line:
            continue
        _, cum, name = line[len("import time:") :].split("|")
        if not cum.strip().isdigit() or not name.startswith(" ") or name.startswith("  "):
            continue  # top-level imports only (one space of indentation)
        tops.append((int(cum) / 1e6, name.strip()))
    tops.sort(reverse=True)
    return {
        "modules_loaded": _loaded_heavy(env, argv),
        "numpy_s": statistics.median(t_np),
        "simulate_s": statistics.median(t_sim),
        "above_numpy_s": statistics.median(t_sim) - statistics.median(t_np),
        "all_numpy_s": t_np,
        "all_simulate_s": t_sim,
        "largest_imports_s": tops[:10],
        "numba_general": {
            "simulate_s": statistics.median(t_gen),
            "above_numpy_s": statistics.median(t_gen) - statistics.median(t_np),
            "all_simulate_s": t_gen,
            "ratio_to_probes_skipped": statistics.median(
                [g / s for g, s in zip(t_gen, t_sim, strict=True)]
            ),
            "modules_loaded": _loaded_heavy(env, argv, "import numba, numba.np.arraymath\n"),
        },
    }


# --- accuracy and marginal cost ---------------------------------------------------------------


def _chain():
    from lwa.chain import hertz_chain

    return hertz_chain("steel:ptfe", cell="1:1", beads=1000, gravity=False, wall=False)


def _measure(t, f1, f2, distance):
    """Speed (m/s) and the two peak forces (N) as lwa simulate measures them."""
    from lwa.measure.sensors import first_peak

    p1, p2 = first_peak(t, f1), first_peak(t, f2)
    return np.array([distance / (p2.time - p1.time), p1.value, p2.value])


def lwa_measure(ch, t_end, dt=None, sample_interval=None, **kw):
    """lwa simulate's measurement of a run (defaults unless dt / sample_interval / kw)."""
    from lwa.chain import Record, simulate

    r = simulate(
        ch,
        VELOCITY,
        t_end=t_end,
        dt=dt,
        record=Record(interval=sample_interval, velocities=False),
        progress=False,
        **kw,
    )
    f = [r.sensor_force(j) for j in SENSORS]
    return _measure(r.t, f[0], f[1], ch.distance(*SENSORS)), r


def numpy_verlet(ch, dt, n_steps, record=True):
    """Plain vectorised-numpy velocity Verlet of the chain (k = 3/2, no external force);
    returns the times and the two dynamic sensor forces at every step."""
    m, A = ch.masses, ch.stiffness
    inv = 1.0 / m
    n1 = m.size
    u = np.zeros(n1)
    v = np.zeros(n1)
    v[0] = VELOCITY
    j1, j2 = SENSORS

    def forces(u):
        d = np.maximum(u[:-1] - u[1:], 0.0)
        F = np.empty(n1)
        F[:-1] = A[:-1] * d * np.sqrt(d)
        F[-1] = 0.0  # no wall
        return F

    def acc(F):
        a = -F.copy()
        a[1:] += F[:-1]
        return a * inv

    F = forces(u)
    a = acc(F)
    rec = np.empty((n_steps + 1, 2)) if record else None
    if record:
        rec[0] = 0.5 * (F[j1 - 1] + F[j1]), 0.5 * (F[j2 - 1] + F[j2])
    for s in range(1, n_steps + 1):
        v += 0.5 * dt * a
        u += dt * v
        F = forces(u)
        a = acc(F)
        v += 0.5 * dt * a
        if record:
            rec[s] = 0.5 * (F[j1 - 1] + F[j1]), 0.5 * (F[j2 - 1] + F[j2])
    return np.arange(n_steps + 1) * dt, rec


def numpy_measure(ch, dt, t_end):
    n = int(math.ceil(t_end / dt))
    t, rec = numpy_verlet(ch, dt, n)
    return _measure(t, rec[:, 0], rec[:, 1], ch.distance(*SENSORS))


def _best(fn, repeat):
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def accuracy_and_cost(repeat: int, max_m: int = 5) -> dict:
    from lwa.chain import Record, Refinement, simulate
    from lwa.chain.simulate import auto_timestep
    from lwa.measure.sensors import first_peak

    ch = _chain()
    dt = auto_timestep(ch, VELOCITY)
    # duration: the peak passes sensor 100 (from a coarse run), plus 30 %
    r = simulate(ch, VELOCITY, t_end=6e-3, record=Record(interval=4 * dt), progress=False)
    t_end = 1.3 * first_peak(r.t, r.sensor_force(SENSORS[-1])).time
    ref, _ = lwa_measure(ch, t_end, dt=dt / 4, sample_interval=dt / 4)
    ref2, _ = lwa_measure(ch, t_end, dt=dt / 2, sample_interval=dt / 2)

    def err(x):
        return float(np.max(np.abs(x / ref - 1)))

    lwa_def, r_def = lwa_measure(ch, t_end)
    lwa_every, _ = lwa_measure(ch, t_end, sample_interval=dt)
    lwa_noref, _ = lwa_measure(ch, t_end, refinement=Refinement(events=1))
    scan = []
    for m in range(max_m + 1):
        h = dt / 2**m
        e = err(numpy_measure(ch, h, t_end))
        scan.append({"m": m, "dt_s": h, "error": e})
        if e <= err(lwa_def):
            break
    # the numpy dt of lwa's error: log-log between the two bracketing points
    target = err(lwa_def)
    eq = None
    for a, b in zip(scan, scan[1:]):
        if a["error"] > target >= b["error"]:
            la, lb = math.log(a["error"]), math.log(b["error"])
            f = (math.log(target) - la) / (lb - la) if lb != la else 1.0
            eq = math.exp(math.log(a["dt_s"]) + f * (math.log(b["dt_s"]) - math.log(a["dt_s"])))
    if scan[0]["error"] <= target:
        eq = dt
    # costs (s per simulated ms), interleaved, best of `repeat` each (the load moves all
    # alike): lwa's run of the accuracy measurement (t_end) minus a 20-step run (the fixed
    # part of simulate()), per simulated ms; lwa's marginal cost between 2 and 6 ms (the
    # contact-event refinement grows as the wake behind the pulse rattles); numpy's cost
    # per step (the same at every step)
    simulate(ch, VELOCITY, t_end=20 * dt, progress=False)  # kernels loaded
    t_a, t_b, steps = 2e-3, 6e-3, 3000
    runs = {
        "0": lambda: simulate(ch, VELOCITY, t_end=20 * dt, progress=False),
        "run": lambda: simulate(ch, VELOCITY, t_end=t_end, progress=False),
        "noref": lambda: simulate(
            ch, VELOCITY, t_end=t_end, refinement=Refinement(events=1), progress=False
        ),
        "a": lambda: simulate(ch, VELOCITY, t_end=t_a, progress=False),
        "b": lambda: simulate(ch, VELOCITY, t_end=t_b, progress=False),
        "np": lambda: numpy_verlet(ch, dt, steps, record=True),
    }
    best = dict.fromkeys(runs, math.inf)
    for _ in range(repeat):
        for key, fn in runs.items():
            best[key] = min(best[key], _best(fn, 1))
    lwa_ms = (best["run"] - best["0"]) / (t_end * 1e3)
    noref_ms = (best["noref"] - best["0"]) / (t_end * 1e3)
    lwa_marginal_ms = (best["b"] - best["a"]) / ((t_b - t_a) * 1e3)
    np_step = best["np"] / steps
    np_ms_equal_dt = np_step * 1e-3 / dt
    # the rest of the lwa simulate path on the measured run: summarize() and the reach test
    # (the largest sensor force, cached on the result: cleared before each timing), on the
    # measured run (no velocities) and on the run lwa simulate makes (velocities recorded:
    # the Hermite interpolants)
    from lwa.cli.simulate import _max_sensor_force
    from lwa.measure.sensors import summarize

    r_cli = simulate(ch, VELOCITY, t_end=t_end, progress=False)

    def fresh(res, fn):
        def run():
            res.__dict__.pop("largest_sensor_force", None)
            fn()

        return run

    post = {"summarize": math.inf, "reach": math.inf, "cli_summarize": math.inf}
    post["cli_both"] = math.inf
    for _ in range(repeat):
        post["summarize"] = min(
            post["summarize"], _best(fresh(r_def, lambda: summarize(r_def, SENSORS)), 1)
        )
        post["reach"] = min(post["reach"], _best(fresh(r_def, lambda: _max_sensor_force(r_def)), 1))
        post["cli_summarize"] = min(
            post["cli_summarize"], _best(fresh(r_cli, lambda: summarize(r_cli, SENSORS)), 1)
        )
        post["cli_both"] = min(
            post["cli_both"],
            _best(fresh(r_cli, lambda: (summarize(r_cli, SENSORS), _max_sensor_force(r_cli))), 1),
        )
    out = {
        "cli_measurement_s": post,
        "dt_lwa_s": dt,
        "t_end_s": t_end,
        "reference": ref.tolist(),
        "reference_dt2_error": err(ref2),
        "lwa_default": {
            "values": lwa_def.tolist(),
            "error": err(lwa_def),
            "sample_interval_steps": round(r_def.parameters["sample_interval_s"] / dt),
            "refined_steps": r_def.parameters["refined_steps"],
        },
        "lwa_every_step_error": err(lwa_every),
        "lwa_no_event_refinement": {"error": err(lwa_noref), "ms_per_simulated_ms": 1e3 * noref_ms},
        "numpy_scan": scan,
        "numpy_dt_equal_error_s": eq,
        "lwa_ms_per_simulated_ms": 1e3 * lwa_ms,
        "lwa_marginal_2_6_ms_per_simulated_ms": 1e3 * lwa_marginal_ms,
        "numpy_ms_per_simulated_ms_equal_dt": 1e3 * np_ms_equal_dt,
        "ratio_equal_dt": np_ms_equal_dt / lwa_ms,
    }
    if eq is not None:
        np_ms_eq = np_step * 1e-3 / eq
        out["numpy_ms_per_simulated_ms_equal_error"] = 1e3 * np_ms_eq
        out["ratio_equal_error"] = np_ms_eq / lwa_ms
    else:
        out["ratio_equal_error"] = None
        out["note"] = f"numpy Verlet does not reach lwa's error down to dt/2^{max_m}"
        last = scan[-1]
        out["ratio_equal_error_lower_bound"] = (np_step * 1e-3 / last["dt_s"]) / lwa_ms
    return out


# --- report ---------------------------------------------------------------------------------


def _md(res) -> str:
    m0, m1 = res["machine_start"], res["machine_end"]
    L = ["# `lwa simulate` benchmark (generated by benchmarks/bench_simulate.py)", ""]
    L.append(
        f"Machine: {m0['nproc']} cores, {m0['cpu']}. Load average (1/5/15 min) at start "
        f"{m0['load_1_5_15']}, at end {m1['load_1_5_15']}. Ratios are taken within this run."
    )
    fc = res["fixed"]
    L += ["", "## Fixed cost (fresh process, numba cache warm)", ""]
    L.append(
        f"`lwa simulate --beads 10 --velocity 1`: {fc['simulate_s']:.2f} s, "
        f"`python -c 'import numpy'`: {fc['numpy_s']:.2f} s (medians of "
        f"{len(fc['all_numpy_s'])}, interleaved): **{fc['above_numpy_s']:.2f} s above numpy** "
        "(target <= 0.6 s). All runs (s): lwa simulate "
        + ", ".join(f"{x:.2f}" for x in fc["all_simulate_s"])
        + "; numpy "
        + ", ".join(f"{x:.2f}" for x in fc["all_numpy_s"])
        + "."
    )
    L.append("")
    L.append(
        "Heavy modules loaded by that run: "
        + (", ".join(fc["modules_loaded"]) or "none")
        + " (neither SciPy nor SymPy: numba is loaded without its SciPy probes)."
    )
    gen = fc["numba_general"]
    L.append("")
    L.append(
        "The same command with numba loaded as it loads by itself (imported first, its "
        "SciPy probes run: `lwa.cli.simulate._load_numba_without_scipy` then does nothing; "
        f"loads {', '.join(gen['modules_loaded']) or 'none'}): {gen['simulate_s']:.2f} s, "
        f"**{gen['above_numpy_s']:.2f} s above numpy**; median of the runs' ratios to the "
        f"command as it runs {gen['ratio_to_probes_skipped']:.2f}x. All runs (s): "
        + ", ".join(f"{x:.2f}" for x in gen["all_simulate_s"])
        + "."
    )
    L.append("")
    L.append("Largest top-level imports of that run (cumulative, s): ")
    L.append(", ".join(f"{name} {t:.3f}" for t, name in fc["largest_imports_s"]) + ".")
    a = res["accuracy"]
    L += ["", "## Marginal cost at equal accuracy, 1000 beads", ""]
    L.append(
        f"Steel:PTFE 1:1, striker 1.37 m/s, lwa's dt = {a['dt_lwa_s']:.3g} s, run of "
        f"{1e3 * a['t_end_s']:.2f} ms; sensors {SENSORS[0]}, {SENSORS[1]}. Error = largest "
        "relative error of the speed and the two peak forces against lwa bm4 at dt/4 "
        f"(every step recorded; its difference from dt/2: {a['reference_dt2_error']:.1e})."
    )
    L.append("")
    L.append("| run | dt (s) | error | cost (ms per simulated ms) |")
    L.append("|---|---|---|---|")
    d = a["lwa_default"]
    L.append(
        f"| lwa defaults (bm4, refinements, every {d['sample_interval_steps']} steps "
        f"recorded) | {a['dt_lwa_s']:.3g} | {d['error']:.2e} | "
        f"{a['lwa_ms_per_simulated_ms']:.1f} |"
    )
    e1 = a["lwa_every_step_error"]
    L.append(f"| lwa, every step recorded | {a['dt_lwa_s']:.3g} | {e1:.2e} | |")
    nr = a["lwa_no_event_refinement"]
    L.append(
        f"| lwa, contact-event refinement off | {a['dt_lwa_s']:.3g} | {nr['error']:.2e} | "
        f"{nr['ms_per_simulated_ms']:.1f} |"
    )
    for s in a["numpy_scan"]:
        c = a["numpy_ms_per_simulated_ms_equal_dt"] * 2 ** s["m"]
        L.append(
            f"| numpy Verlet dt/{2 ** s['m']} | {s['dt_s']:.3g} | {s['error']:.2e} | {c:.1f} |"
        )
    L.append("")
    L.append(
        f"lwa's cost is that of the measured run (its fixed part removed); its marginal cost "
        f"between 2 and 6 ms is {a['lwa_marginal_2_6_ms_per_simulated_ms']:.1f} ms per "
        f"simulated ms ({d['refined_steps']} refined steps in the measured run: the "
        "contact-event refinement grows with the rattling wake)."
    )
    L.append("")
    cm = a["cli_measurement_s"]
    integ = a["lwa_ms_per_simulated_ms"] * a["t_end_s"] * 1e3  # ms of wall time
    L.append(
        "Not in these costs: the rest of `lwa simulate` on the measured run, "
        f"`lwa.measure.sensors.summarize` {1e3 * cm['summarize']:.0f} ms and the reach test "
        f"{1e3 * cm['reach']:.0f} ms (the largest sensor force over every bead and sample), "
        f"against {integ:.0f} ms of integration; with the velocities recorded (as `lwa "
        f"simulate` runs: Hermite interpolants) summarize {1e3 * cm['cli_summarize']:.0f} ms, "
        f"summarize and the reach test together {1e3 * cm['cli_both']:.0f} ms "
        f"(**{cm['cli_both'] / (integ / 1e3):.2f}x** the integration; target < 1)."
    )
    L.append("")
    L.append(f"Ratio numpy / lwa at equal dt: {a['ratio_equal_dt']:.1f}x.")
    if a.get("ratio_equal_error") is not None:
        L.append(
            f"numpy Verlet reaches lwa's error at dt = {a['numpy_dt_equal_error_s']:.3g} s "
            f"(log-log interpolation): it then costs "
            f"{a['numpy_ms_per_simulated_ms_equal_error']:.0f} ms per simulated ms, "
            f"**{a['ratio_equal_error']:.0f}x** lwa's (target >= 5x)."
        )
        e_nr = a["lwa_no_event_refinement"]["error"]
        if e_nr <= 1.01 * a["lwa_default"]["error"]:
            r_nr = a["numpy_ms_per_simulated_ms_equal_error"] / nr["ms_per_simulated_ms"]
            L.append(
                f"With the contact-event refinement off (error {e_nr:.2e}, not larger) the "
                f"same numpy Verlet costs {r_nr:.0f}x lwa's."
            )
    else:
        L.append(
            f"{a['note']}; at the smallest dt tried the ratio is already "
            f"{a['ratio_equal_error_lower_bound']:.0f}x (a lower bound; target >= 5x)."
        )
    L += ["", "## LAMMPS (same chain, same dt)", ""]
    lm = res["lammps"]
    if "skipped" in lm:
        L.append(f"Skipped: {lm['skipped']}.")
    else:
        c = lm["convention"]
        L.append(
            f"LAMMPS {lm['lammps_version']}, pair granular hertz/material (no damping, no "
            "tangential force), fix nve, one rank. Convention check (two overlapping pairs "
            f"at {c['overlap_m']:g} m): LAMMPS's force / lwa's A delta^(3/2) - 1 = "
            + ", ".join(f"{x:.1e}" for x in c["rel_diff"])
            + f"; masses equal to {lm['mass_max_rel_diff']:.1e}; off-axis motion "
            f"{lm['off_axis_max_m']:g} m."
        )
        L.append("")
        L.append("| lwa run vs LAMMPS (same dt) | max abs du (m) | max du / max u | sensor force "
                 "max diff / peak | sensor peak lwa, LAMMPS (N) |")  # fmt: skip
        L.append("|---|---|---|---|---|")
        for name, g in lm["agreement"].items():
            L.append(
                f"| {name} ({1e3 * g['t_end_s']:.2f} ms, contact {g['sensor_contact']}) | "
                f"{g['max_abs_du_m']:.2e} | {g['max_du_over_max_u']:.1e} | "
                f"{g['sensor_force_max_abs_diff_over_peak']:.1e} | "
                + ", ".join(f"{x:.6g}" for x in g["sensor_peak_force_N"])
                + " |"
            )
        L.append("")
        r = lm["ratio_lammps_over_lwa"]
        ms = lm["lwa_s_per_simulated_ms"]
        L.append(
            f"Speed at dt = {lm['dt_s']:.3g} s: LAMMPS {1e3 * lm['lammps_s_per_simulated_ms']:.0f} "
            f"ms per simulated ms ({lm['lammps_atom_steps_per_s']:.2e} atom-steps/s); lwa "
            f"defaults {1e3 * lm['lwa_s_per_simulated_ms']['defaults']:.1f} ms "
            f"(**{r['defaults']:.1f}x** faster), lwa recording every 100 steps "
            f"{1e3 * lm['lwa_s_per_simulated_ms']['sparse_record']:.1f} ms "
            f"({r['sparse_record']:.1f}x), and without the contact-event refinement "
            f"{1e3 * lm['lwa_s_per_simulated_ms']['sparse_record_no_event_refinement']:.1f} ms "
            f"({r['sparse_record_no_event_refinement']:.1f}x). "
            + (
                "With LAMMPS's own method (velocity Verlet, one force evaluation per step, "
                "where bm4 takes six; lwa's Verlet has no contact-event refinement by "
                "default, see `DEFAULT_EVENT_REFINEMENT`) lwa's defaults cost "
                f"{1e3 * ms['verlet_defaults']:.1f} ms (**{r['verlet_defaults']:.1f}x** "
                "faster), recording every 100 steps "
                f"{1e3 * ms['verlet_sparse_record']:.1f} ms ({r['verlet_sparse_record']:.1f}x), "
                "with the event refinement turned on "
                f"{1e3 * ms['verlet_sparse_record_event_refinement']:.1f} ms "
                f"({r['verlet_sparse_record_event_refinement']:.1f}x). Target (equal dt) "
                ">= 20x: "
                + ("met" if r["verlet_defaults"] >= 20 else "not met")
                + " by LAMMPS's own method; bm4 at equal dt does six times the force "
                "evaluations (its accuracy is compared below). "
                if "verlet_defaults" in r
                else ""
            )
            + "lwa's runs start "
            "at the impact (marginal cost between 2 and 4 ms), LAMMPS's from the state after "
            "the trajectory check (its cost per step does not depend on the state)."
        )
        if a.get("ratio_equal_error") is not None:
            # LAMMPS integrates velocity Verlet (its trajectory is lwa's Verlet's to 2e-15 m,
            # above), so it reaches lwa's error at numpy Verlet's dt; its cost per step does
            # not depend on dt or on the state
            lam_eq = lm["lammps_s_per_simulated_ms"] * lm["dt_s"] / a["numpy_dt_equal_error_s"]
            L.append("")
            L.append(
                "At equal accuracy: LAMMPS's method reaches lwa's default error "
                f"({a['lwa_default']['error']:.2e}) at dt = {a['numpy_dt_equal_error_s']:.3g} s "
                "(numpy Verlet's, above), where LAMMPS would cost "
                f"{1e3 * lam_eq:.0f} ms per simulated ms (its cost per step scaled by the "
                f"number of steps), **{lam_eq / lm['lwa_s_per_simulated_ms']['defaults']:.0f}x** "
                "lwa's defaults (bm4)."
            )
    L.append("")
    return "\n".join(L)


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--lammps-python", default=None, help="a Python that imports lammps")
    p.add_argument("--lammps-ld-path", default=None, help="LD_LIBRARY_PATH for it")
    p.add_argument("--json", default=None)
    p.add_argument("--markdown", default=os.path.join(HERE, "RESULTS_simulate.md"))
    p.add_argument(
        "--fixed-only",
        action="store_true",
        help="only the fixed cost (with and without numba's SciPy probes); no results page",
    )
    args = p.parse_args(argv)
    res = {"machine_start": machine()}
    res["fixed"] = fixed_cost(args.repeat if args.fixed_only else max(7, args.repeat))
    print(json.dumps(res["fixed"], indent=1), flush=True)
    if args.fixed_only:
        return res
    res["accuracy"] = accuracy_and_cost(args.repeat)
    print(json.dumps(res["accuracy"], indent=1), flush=True)
    cmd, why = bench_lammps.find_lammps(args.lammps_python, args.lammps_ld_path)
    if cmd is None:
        print(f"bench_simulate: LAMMPS skipped: {why}")
        res["lammps"] = {"skipped": why}
    else:
        res["lammps"] = bench_lammps.run(cmd, ms=2.0, repeat=args.repeat)
    res["machine_end"] = machine()
    write_results(res, _md(res), args.json, args.markdown)
    return res


if __name__ == "__main__":
    main()
