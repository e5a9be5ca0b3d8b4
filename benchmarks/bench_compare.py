"""Benchmark of ``lwa compare``: wall time of the sweep and where the worker time goes.

Every figure is measured in one run, against baselines measured in the same run:

* **command**: wall time of ``lwa compare --k 3/2 --omega 0.05:1:20`` (figures written,
  2 workers = the CPUs of the benchmark machine) in a fresh process, the runs of every
  configuration interleaved, for this tree and for a baseline tree (``--baseline-tree``:
  any checkout of lwa, e.g. a ``git worktree`` of an earlier commit; none by default),
  with every model and without the exact model
  (``--model m1,m2,sum,twofield,pade``);
* **worker split**: the 60 measurement runs of that sweep (20 omegas x kick velocities
  0.5, 1, 2; 250 beads) on a pool of 2 processes, each run timed in the worker: time in
  :func:`lwa.chain.simulate` (the integration, with its recording and stop test) against
  the whole task; for the current :func:`lwa.measure.measure_pulse` and for the
  measurement before the vectorised rewrite (``tests/support/old_pulse.py``), which also checks
  that the two give the same numbers;
* **stages**: the parts of the sweep outside the workers: the models' predictions per
  mass ratio (the exact dimer solver dominates) and the figures;
* **profile**: cProfile of the current measurement in one process (top functions).

Usage::

    python benchmarks/bench_compare.py [--repeat 2] [--json out.json]
        [--markdown benchmarks/RESULTS_compare.md] [--baseline-tree PATH]
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import math
import os
import pstats
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# the repository root last (for tests.support; lwa still resolves as before)
sys.path.append(ROOT)
sys.path.insert(0, HERE)

from _common import machine, write_results  # noqa: E402

__all__ = ["main"]

OMEGAS = [float(o) for o in np.linspace(0.05, 1.0, 20)]
VELOCITIES = (0.5, 1.0, 2.0)
K = 1.5
CHEAP_MODELS = "m1,m2,sum,twofield,pade"


# --- the CLI in a fresh process ----------------------------------------------------------


def _command_run(tree: str, models: str, cache_dir: str, timeout: float):
    """One run of the compare command from ``tree`` with disk cache ``cache_dir``: its
    wall and CPU time (s), ``(None, None)`` if it was killed after ``timeout`` s (its
    whole process group: the command and its workers)."""
    import resource

    with tempfile.TemporaryDirectory() as out:
        env = dict(os.environ, PYTHONPATH=tree, LWA_CACHE_DIR=cache_dir)
        env.pop("LWA_NO_CACHE", None)
        cmd = [sys.executable, "-m", "lwa.cli", "compare", "--k", "3/2", "--omega"]
        cmd += ["0.05:1:20", "--model", models, "-o", out, "--no-progress"]
        t0 = time.perf_counter()
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        p = subprocess.Popen(
            cmd,
            env=env,
            cwd=out,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            start_new_session=True,
        )
        try:
            _, err = p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.communicate()
            return None, None
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed: {err.decode()[-2000:]}")
        wall = time.perf_counter() - t0
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        return wall, r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime


def command_walls(configs, repeat: int, timeout: float = 240.0) -> list[dict]:
    """Best and all wall times (s) of the compare command for each ``(tree, models,
    cache)`` of ``configs``, the runs interleaved (run i of every configuration, then run
    i + 1), so that a change of the machine's load falls on all of them alike.

    ``cache="cold"``: every run gets an empty disk cache (``LWA_CACHE_DIR``, a fresh
    temporary directory); ``"warm"``: one unmeasured run first fills a cache directory
    that the measured runs then read (the solved dimer waves of ``lwa.exact``). A run
    still going after ``timeout`` s is killed and counted as hung (``None`` in ``all_s``).
    """
    shared = {}
    for c in configs:
        if c[2] == "warm":
            shared[c] = tempfile.TemporaryDirectory()
            _command_run(c[0], c[1], shared[c].name, timeout)
    runs = {c: [] for c in configs}
    try:
        for _ in range(repeat):
            for c in configs:
                if c in shared:
                    runs[c].append(_command_run(c[0], c[1], shared[c].name, timeout))
                else:
                    with tempfile.TemporaryDirectory() as own:
                        runs[c].append(_command_run(c[0], c[1], own, timeout))
    finally:
        for d in shared.values():
            d.cleanup()
    out = []
    for c in configs:
        times = [w for w, _ in runs[c]]
        cpu = [u for _, u in runs[c] if u is not None]
        done = [t for t in times if t is not None]
        out.append(
            {
                "best_s": min(done) if done else None,
                "all_s": times,
                "hung": times.count(None),
                "cpu_s": min(cpu) if cpu else None,
            }
        )
    return out


def command_wall(
    tree: str, models: str, repeat: int, timeout: float = 240.0, cache: str = "cold"
) -> dict:
    """:func:`command_walls` of the one configuration ``(tree, models, cache)``."""
    return command_walls([(tree, models, cache)], repeat, timeout)[0]


def _has_dimer_cache(tree: str) -> bool:
    """Whether the checkout ``tree`` keeps solved dimer waves in a disk cache (then its
    command is timed warm too)."""
    path = os.path.join(tree, "lwa", "exact", "dimer.py")
    try:
        with open(path) as fh:
            return "def cache_key(" in fh.read()
    except OSError:
        return False


# --- the worker split --------------------------------------------------------------------


def _timed_run(which: str, omega: float, velocity: float):
    """One measurement run in a worker: task and simulate() wall time, task and simulate()
    CPU time (s), and the measurement as a dict."""
    import lwa.chain

    if which == "old":
        from tests.support import old_pulse as mod
    else:
        from lwa.measure import pulse as mod
    real = lwa.chain.simulate
    spent = [0.0, 0.0]

    def timed(*a, **kw):
        t, c = time.perf_counter(), time.process_time()
        try:
            return real(*a, **kw)
        finally:
            spent[0] += time.perf_counter() - t
            spent[1] += time.process_time() - c

    lwa.chain.simulate = timed
    try:
        c0, t0 = time.process_time(), time.perf_counter()
        m = mod.measure_pulse(omega, K, velocity)
        total = time.perf_counter() - t0
        cpu = time.process_time() - c0
    finally:
        lwa.chain.simulate = real
    d = m.to_dict()
    d.pop("wall_time", None)
    return total, spent[0], cpu, spent[1], d


def _warm(_):
    from lwa.measure import measure_pulse

    measure_pulse(0.5, K, 1.0, beads=160)
    return os.getpid()


def worker_split(which: str, workers: int = 2) -> dict:
    """The sweep's measurement runs on a pool; integration share of the worker time."""
    tasks = [(which, o, v) for o in OMEGAS for v in VELOCITIES]
    with ProcessPoolExecutor(max_workers=workers) as ex:
        list(ex.map(_warm, range(workers)))  # imports and kernel loading excluded
        t0 = time.perf_counter()
        out = list(ex.map(_timed_run, *zip(*tasks)))
        wall = time.perf_counter() - t0
    total = sum(o[0] for o in out)
    sim = sum(o[1] for o in out)
    return {
        "runs": len(tasks),
        "pool_wall_s": wall,
        "worker_s": total,
        "simulate_s": sim,
        "integration_share": sim / total,
        "worker_cpu_s": sum(o[2] for o in out),
        "simulate_cpu_s": sum(o[3] for o in out),
        "integration_share_cpu": sum(o[3] for o in out) / sum(o[2] for o in out),
        "per_run_ms": 1e3 * total / len(tasks),
        "per_run_simulate_ms": 1e3 * sim / len(tasks),
        "per_run_cpu_ms": 1e3 * sum(o[2] for o in out) / len(tasks),
        "per_run_simulate_cpu_ms": 1e3 * sum(o[3] for o in out) / len(tasks),
        "measurements": [o[4] for o in out],
    }


def _flat(d, pre=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, pre + k + "."))
        elif isinstance(v, (list, tuple)):
            for i, x in enumerate(v):
                out[f"{pre}{k}[{i}]"] = x
        else:
            out[pre + k] = v
    return out


def agreement(a: list, b: list) -> dict:
    """Largest relative difference of every numeric field (old against new)."""
    worst = {}
    for da, db in zip(a, b):
        fa, fb = _flat(da), _flat(db)
        for key, x in fa.items():
            y = fb.get(key)
            if isinstance(x, bool) or not isinstance(x, (int, float)) or y is None:
                if x != y:
                    worst[key] = math.inf
                continue
            r = 0.0 if x == y else abs(x - y) / max(abs(x), abs(y), 1e-300)
            worst[key] = max(worst.get(key, 0.0), r)
    return dict(sorted(worst.items(), key=lambda kv: -kv[1]))


# --- the stages outside the workers --------------------------------------------------------


def _module_from(path: str, name: str):
    """Import the module file ``path`` under ``name`` (a baseline tree's version)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


def stages(baseline_tree: str = "", repeat: int = 2) -> dict:
    """Predictions per model for the 20 ratios (serial; the exact model cold, warm from
    the disk cache, and by the previous solver), and the figures (this tree's
    ``save_all`` against the baseline tree's, same sweep, same process, best of
    ``repeat``)."""
    from lwa import compare
    from lwa.compare.predictions import theory_predictions
    from lwa.exact import dimer
    from lwa.exact._threads import single_thread
    from lwa.models import exact as exact_model
    from lwa.models import parse_models
    from tests.support import old_dimer as _old_dimer

    with single_thread():  # imports, the compiled kernel, the monomer guess: not timed
        dimer._dimer_wave_inner(K, 0.5, 40.0, 64, 2)
        _old_dimer._dimer_wave_inner(K, 0.5, 40.0, 64, 2)
    pred = {}
    with tempfile.TemporaryDirectory() as cache:
        os.environ["LWA_CACHE_DIR"] = cache
        os.environ.pop("LWA_NO_CACHE", None)
        for name in parse_models("all"):
            t0 = time.perf_counter()
            for o in OMEGAS:
                theory_predictions(o, K, (name,))
            pred[name + (" (cold: empty disk cache)" if name == "exact" else "")] = (
                time.perf_counter() - t0
            )
        exact_model._predict.cache_clear()
        dimer._dimer_wave.cache_clear()
        t0 = time.perf_counter()
        for o in OMEGAS:
            theory_predictions(o, K, ("exact",))
        pred["exact (warm: from the disk cache)"] = time.perf_counter() - t0
        del os.environ["LWA_CACHE_DIR"]
    solves = _exact_solves()
    t0 = time.perf_counter()
    for o in OMEGAS[:-1]:
        _old_dimer.dimer_wave(K, o)
    pred["exact (previous solver, tests/support/old_dimer.py)"] = time.perf_counter() - t0
    sw = compare.sweep(OMEGAS, K, models=CHEAP_MODELS, progress=False, workers=2)
    import matplotlib

    matplotlib.use("Agg")
    from lwa.plots import compare as pc

    old_pc = None
    if baseline_tree:
        old_pc = _module_from(
            os.path.join(baseline_tree, "lwa", "plots", "compare.py"), "lwa.plots._baseline_compare"
        )
    figs = {"this tree": math.inf, "baseline": math.inf}
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        compare.write_outputs(sw, out, figures=False)
        tables = time.perf_counter() - t0
        for _ in range(repeat):
            for name, mod in (("baseline", old_pc), ("this tree", pc)):
                if mod is None:
                    continue
                for cache in ("_predicted", "_own_curve"):  # as in a fresh process
                    if hasattr(mod, cache):
                        getattr(mod, cache).cache_clear()
                t0 = time.perf_counter()
                mod.save_all(sw, out)
                figs[name] = min(figs[name], time.perf_counter() - t0)
    return {
        "predictions_s": pred,
        "exact_solves": solves,
        "tables_s": tables,
        "figures_s": figs["this tree"],
        "figures_baseline_s": None if old_pc is None else figs["baseline"],
    }


def _exact_solves() -> dict | None:
    """The dimer solves behind the exact model's predictions for the sweep (read back from
    the in-process cache the predictions filled): how many, and their Levenberg-Marquardt
    iterations (``None`` where this tree's solver keeps no such record)."""
    from lwa.exact import dimer
    from lwa.models import exact as exact_model

    if not hasattr(exact_model, "light_over_heavy"):
        return None
    eps = {exact_model.light_over_heavy((1.0, o)) for o in OMEGAS if o != 1.0}
    waves = [dimer._dimer_wave(K, e, L, n, 80) for e in sorted(eps) for L, n in dimer.SEARCH_GRIDS]
    its = [w.iterations for w in waves]
    return {
        "solver_version": dimer.SOLVER_VERSION,
        "solves": len(waves),
        "iterations": int(sum(its)),
        "at_cap": int(sum(i == 80 for i in its)),
    }


def profile_top(n: int = 18) -> str:
    """cProfile of 12 measurement runs in this process (after a warm-up), top by tottime."""
    from lwa.measure import measure_pulse

    measure_pulse(0.5, K, 1.0)
    pr = cProfile.Profile()
    pr.enable()
    for o in OMEGAS[::5]:
        for v in VELOCITIES:
            measure_pulse(o, K, v)
    pr.disable()
    s = io.StringIO()
    pstats.Stats(pr, stream=s).sort_stats("tottime").print_stats(n)
    root = os.path.dirname(HERE) + os.sep  # paths relative to the checkout
    lines = [ln.replace(root, "") for ln in s.getvalue().splitlines() if ln.strip()]
    start = next(i for i, ln in enumerate(lines) if ln.lstrip().startswith("ncalls"))
    return "\n".join(lines[start:])


# --- report ----------------------------------------------------------------------------------


def _md(res: dict) -> str:
    m0, m1 = res["machine_start"], res["machine_end"]
    L = ["# `lwa compare` benchmark (generated by benchmarks/bench_compare.py)", ""]
    L.append(
        f"Machine: {m0['nproc']} cores, {m0['cpu']}; Python {m0['python']}. Load average "
        f"(1/5/15 min) at start {m0['load_1_5_15']}, at end {m1['load_1_5_15']}. "
        "Ratios are taken within this run."
    )
    L += ["", "## The command (fresh process, figures written, 2 workers)", ""]
    L.append("| tree | models | disk cache | best wall (s) | all (s) | CPU, least (s) |")
    L.append("|---|---|---|---|---|---|")
    for row in res["command"]:
        best = "hung" if row["best_s"] is None else f"{row['best_s']:.2f}"
        L.append(
            f"| {row['tree']} | {row['models']} | {row.get('cache', 'cold')} | {best} | "
            + ", ".join("hung (killed)" if t is None else f"{t:.2f}" for t in row["all_s"])
            + " | "
            + ("-" if row.get("cpu_s") is None else f"{row['cpu_s']:.2f}")
            + " |"
        )
    L.append("")
    L.append(
        "Target (issue 12): <= 6 s on 2 cores. The runs of the rows are interleaved (run "
        "1 of every row, then run 2, ...). A run marked hung was killed after "
        f"{res['timeout_s']:.0f} s. Disk cache cold: every run starts from an empty "
        "``LWA_CACHE_DIR``; warm: the solved "
        "dimer waves of ``lwa.exact`` are read from the cache an earlier run filled (a "
        "baseline that keeps no such cache is timed cold only). CPU: user "
        "+ system time of the command and its workers (less sensitive to the load than the "
        "wall time)."
    )
    L += ["", "## Worker time of the 60 measurement runs (pool of 2)", ""]
    L.append(
        "| measurement | pool wall (s) | worker time (s) | in simulate() (s) | integration "
        "share | per run (ms) | of which simulate() (ms) |"
    )
    L.append("|---|---|---|---|---|---|---|")
    for name in ("old", "new"):
        w = res["split"][name]
        L.append(
            f"| {name} | {w['pool_wall_s']:.2f} | {w['worker_s']:.2f} | {w['simulate_s']:.2f} "
            f"| {w['integration_share']:.0%} | {w['per_run_ms']:.1f} | "
            f"{w['per_run_simulate_ms']:.1f} |"
        )
    L.append("")
    L.append(
        "Worker time is wall time inside the task (imports and kernel loading excluded by "
        "a warm-up); on a machine shared with other processes it includes waiting for a "
        "core, so the CPU-time split is given too: integration "
        + ", ".join(
            f"{name} {res['split'][name]['integration_share_cpu']:.0%}" for name in ("old", "new")
        )
        + " of worker CPU time. The models' predictions (one task per ratio, on the same "
        "workers) are not in these runs; see below."
    )
    L.append("")
    L.append(
        "Target: integration >= 60 % of worker time. Worker time per run, old / new: "
        f"{res['split']['old']['per_run_ms'] / res['split']['new']['per_run_ms']:.2f}x."
    )
    agr = res["agreement"]
    top = [(k, v) for k, v in agr.items() if v > 0][:6]
    L.append("")
    L.append(
        "Old and new measurements of the same 60 runs, largest relative difference per "
        "field: "
        + (", ".join(f"{k} {v:.1e}" for k, v in top) if top else "all identical")
        + f"; the other {len(agr) - len(top)} fields by at most "
        + f"{max([v for k, v in agr.items() if k not in dict(top)] or [0.0]):.1e}. "
        "The fit converges to the same minimum from another Jacobian (xi0 is ~1e-6 "
        "absolute); ``fwhm_strain_snapshot`` differs where a snapshot's spline crosses half "
        "maximum three times between two samples: the current code takes the crossing "
        "nearest to the maximum, the old Brent search whichever it met (omega = 0.15)."
    )
    st = res["stages"]
    L += ["", "## Outside the measurement runs", ""]
    L.append("| part | time (s) |")
    L.append("|---|---|")
    for name, t in st["predictions_s"].items():
        L.append(f"| predictions of model {name}, 20 ratios, serial | {t:.2f} |")
    L.append(f"| tables (CSV, Markdown, JSON) | {st['tables_s']:.2f} |")
    ex = st.get("exact_solves")
    if st.get("figures_baseline_s") is not None:
        L.append(
            "| figures (5 PNG, serial in the main process), baseline tree | "
            f"{st['figures_baseline_s']:.2f} |"
        )
    L.append(f"| figures (5 PNG, serial in the main process), this tree | {st['figures_s']:.2f} |")
    if ex is not None:
        L.append("")
        L.append(
            f"The exact model's cold predictions are {ex['solves']} dimer solves (19 mass "
            "ratios below 1, both grids of ``lwa.exact.dimer.SEARCH_GRIDS``; the two "
            f"labellings of a chain share them) with {ex['iterations']} Levenberg-Marquardt "
            f"iterations in all; {ex['at_cap']} of the solves ran to the 80-step cap. Solver "
            f"``{ex['solver_version']}``, which stops where the sum of squares stagnates "
            "(see ``lwa.exact.dimer``)."
        )
    L += ["", "## Profile of the current measurement (12 runs, one process, by own time)", ""]
    L += ["```", res["profile"], "```", ""]
    return "\n".join(L)


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=2, help="runs of each command (best kept)")
    p.add_argument("--json", default=None, help="write the figures to this JSON file")
    p.add_argument("--timeout", type=float, default=240.0, help="kill a command after (s)")
    p.add_argument(
        "--markdown",
        default=os.path.join(HERE, "RESULTS_compare.md"),
        help="write the results here (default benchmarks/RESULTS_compare.md; '' for none)",
    )
    p.add_argument(
        "--baseline-tree",
        default="",
        help="a checkout of lwa to time the command against ('' for none)",
    )
    p.add_argument("--render", default=None, help="only re-render the markdown from a JSON")
    args = p.parse_args(argv)
    if args.render:
        with open(args.render) as fh:
            res = json.load(fh)
        write_results(res, _md(res), None, args.markdown)
        return res
    res = {"machine_start": machine()}
    trees = [("this tree", ROOT)]
    if args.baseline_tree:
        rev = subprocess.run(
            ["git", "-C", args.baseline_tree, "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
        ).stdout.strip()
        trees.insert(0, (f"baseline @ {rev}", args.baseline_tree))
    res["command"] = []
    res["timeout_s"] = args.timeout
    configs = []
    for models in ("all", CHEAP_MODELS):
        for name, tree in trees:
            warm = models == "all" and (tree == ROOT or _has_dimer_cache(tree))
            for cache in ("cold", "warm") if warm else ("cold",):
                configs.append((name, tree, models, cache))
    walls = command_walls([c[1:] for c in configs], args.repeat, args.timeout)
    for (name, _, models, cache), r in zip(configs, walls):
        res["command"].append({"tree": name, "models": models, "cache": cache, **r})
        print(name, models, cache, r, flush=True)
    res["split"] = {w: worker_split(w) for w in ("old", "new")}
    res["agreement"] = agreement(
        res["split"]["old"]["measurements"], res["split"]["new"]["measurements"]
    )
    for w in res["split"].values():
        w.pop("measurements")
    print({k: {q: v for q, v in w.items()} for k, w in res["split"].items()}, flush=True)
    res["stages"] = stages(args.baseline_tree)
    res["profile"] = profile_top()
    res["machine_end"] = machine()
    write_results(res, _md(res), args.json, args.markdown)
    return res


if __name__ == "__main__":
    main()
