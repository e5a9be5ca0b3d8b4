"""Benchmark of the chain kernel: bead force-evaluations per second.

Compares, in the same run and for the same chain and dt, the numba kernels
(velocity Verlet and the default 4th-order Blanes-Moan ``bm4``) with a plain
vectorised-numpy velocity Verlet. One "bead force-evaluation" is the
evaluation of one contact force and one bead acceleration; a step of a method
with s force evaluations per step on n+1 particles counts s (n+1).

The pure kernel is timed with the contact-event refinement off (it is a
per-step cost independent of the physics); the "full simulate()" row times a
complete default run (event refinement, energy at every sample, recording).

Usage::

    python benchmarks/bench_chain.py [--json out.json] [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from lwa.chain import hertz_chain, simulate
from lwa.chain.kernels import accelerations, law_kind, method_coefficients, run_block
from lwa.chain.simulate import auto_timestep
from lwa.chain.statics import static_state

__all__ = ["bench_numba", "bench_numpy", "main"]


def _setup(n):
    ch = hertz_chain("steel:ptfe", cell="1:1", beads=n, gravity=False)
    dt = auto_timestep(ch, 1.37)
    u = static_state(ch).displacements.copy()
    v = np.zeros(n + 1)
    v[0] = 1.37
    return ch, dt, u, v


def bench_numba(n: int, method: str, n_steps: int, repeat: int = 3) -> float:
    """Bead force-evaluations per second of the numba kernel (best of ``repeat``)."""
    ch, dt, u0, v0 = _setup(n)
    kicks, drifts = method_coefficients(method)
    evals = int(np.count_nonzero(kicks[1:]))
    m = ch.masses
    A = ch.stiffness
    f = ch.external_forces
    inv = 1.0 / m
    kind = law_kind(ch.exponent)
    best = np.inf
    for r in range(repeat + 1):  # first round compiles / warms up
        u, v = u0.copy(), v0.copy()
        a = accelerations(u, A, ch.exponent, kind, inv, f)
        F = np.zeros(n + 1)
        ou = np.empty((1, n + 1))
        ov = np.empty((0, n + 1))
        oE = np.empty(1)
        steps = 10 if r == 0 else n_steps
        t0 = time.perf_counter()
        run_block(
            u,
            v,
            a,
            F,
            inv,
            m,
            A,
            ch.exponent,
            kind,
            f,
            dt,
            kicks,
            drifts,
            1,
            steps,
            ou,
            ov,
            oE,
            0,
            1,
            0.0,
            0,
            0,
        )
        el = time.perf_counter() - t0
        if r > 0:
            best = min(best, el)
    return n_steps * evals * (n + 1) / best


def bench_numpy(n: int, n_steps: int, repeat: int = 3) -> float:
    """Bead force-evaluations per second of a vectorised-numpy velocity Verlet."""
    ch, dt, u0, v0 = _setup(n)
    m = ch.masses
    A = ch.stiffness
    f = ch.external_forces
    inv = 1.0 / m

    def acc(u):
        d = np.maximum(u - np.append(u[1:], 0.0), 0.0)
        F = A * d * np.sqrt(d)
        a = f - F
        a[1:] += F[:-1]
        return a * inv

    best = np.inf
    for _ in range(repeat):
        u, v = u0.copy(), v0.copy()
        a = acc(u)
        t0 = time.perf_counter()
        for _s in range(n_steps):
            v += 0.5 * dt * a
            u += dt * v
            a = acc(u)
            v += 0.5 * dt * a
        best = min(best, time.perf_counter() - t0)
    return n_steps * (n + 1) / best


def bench_simulate(n: int, repeat: int = 3) -> tuple[float, float, int]:
    """A full simulate() run with default settings: (wall time s, bead force-evals/s, steps).

    38 beads: the default duration (pulse reflected from the wall); 1000 beads: 2 ms.
    The rate counts coarse steps only (refined steps make it look lower).
    """
    ch = hertz_chain("steel:ptfe", cell="1:1", beads=n, gravity=False)
    simulate(ch, 1.37, t_end=1e-5)  # warm-up
    t_end = None if n < 100 else 2e-3
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = simulate(ch, 1.37, t_end=t_end)
        best = min(best, time.perf_counter() - t0)
    return best, r.n_steps * 6 * (n + 1) / best, r.n_steps


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", default=None, help="write the figures to this JSON file")
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args(argv)
    rows = []
    for n, steps_nb, steps_np in ((38, 200_000, 20_000), (1000, 20_000, 2_000)):
        npy = bench_numpy(n, steps_np, args.repeat)
        for method in ("verlet", "bm4"):
            nb = bench_numba(n, method, steps_nb, args.repeat)
            rows.append(
                {
                    "beads": n,
                    "method": method,
                    "numba_evals_per_s": nb,
                    "numpy_verlet_evals_per_s": npy,
                    "ratio": nb / npy,
                }
            )
    sim = {}
    for n in (38, 1000):
        wall, rate, steps = bench_simulate(n, args.repeat)
        sim[n] = {"wall_s": wall, "evals_per_s": rate, "n_steps": steps}
    print(f"{'beads':>6} {'method':>7} {'numba evals/s':>15} {'numpy evals/s':>15} {'ratio':>8}")
    for r in rows:
        print(
            f"{r['beads']:>6} {r['method']:>7} {r['numba_evals_per_s']:>15.3e} "
            f"{r['numpy_verlet_evals_per_s']:>15.3e} {r['ratio']:>8.1f}"
        )
    for n, s in sim.items():
        print(
            f"full simulate() default run, {n} beads: {s['n_steps']} steps in "
            f"{s['wall_s'] * 1e3:.1f} ms ({s['evals_per_s']:.3e} bead force-evals/s)"
        )
    out = {
        "kernel": rows,
        "simulate": {str(k): v for k, v in sim.items()},
        "machine": platform.platform(),
        "python": platform.python_version(),
    }
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=2)
    return out


if __name__ == "__main__":
    main()
