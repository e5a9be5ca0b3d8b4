"""LAMMPS as a peer of ``lwa``'s chain solver: the same 1000-bead Hertzian chain in both.

The chain: the steel:PTFE 1:1 dimer of :func:`lwa.chain.hertz_chain` (1000 beads, bead 1
steel, a steel striker at 1.37 m/s, no gravity, no wall: the far end is free), beads of
the paper's 2.38 mm diameter.

LAMMPS set-up (``pair_style granular``, one MPI rank): the particles are atoms of
``atom_style sphere`` on the x axis, touching, with the lwa masses (density
``m / (4/3 pi R^3)``) and radii; ``pair_coeff i i hertz/material E 0 nu`` per material
(no damping), ``tangential linear_nohistory 0 0`` (no tangential force), no rolling or
twisting model, ``fix nve`` (velocity Verlet on the translations; the atoms never
rotate, no torque acts on them), the striker's velocity along +x, the same dt.

**LAMMPS's Hertz convention** (``hertz/material``): the normal force is
``F = 4/3 E_eff a delta`` with the contact radius ``a = sqrt(R_eff delta)``,
``R_eff = R_i R_j / (R_i + R_j)`` and, for two types mixed from their ``pair_coeff i i``
values, ``E_eff = 1 / ((1 - nu_i^2) / E_i + (1 - nu_j^2) / E_j)``: i.e.
``F = 4/3 E_eff sqrt(R_eff) delta^(3/2)``, which is lwa's ``A delta^(3/2)`` with
``A = 4/3 E* sqrt(R*)`` (:func:`lwa.chain.materials.hertz_coefficient`). The benchmark
checks this on two isolated overlapping pairs (steel-steel, steel-PTFE) before the run.

Figures (all in one run):

* **agreement**: LAMMPS's trajectory against lwa's at the same dt: lwa's ``verlet`` with
  the start and contact-event refinements off (the same velocity Verlet: an independent
  check of the solver, expected to agree to round-off) and lwa's defaults (``bm4``,
  refinements on: they agree to the integration error of the coarser Verlet), compared
  through the positions of all beads and the contact force at a sensor contact.
* **speed**: marginal cost per simulated ms (wall time of a 2-unit run minus a 1-unit
  run, best of ``--repeat`` each) of LAMMPS (``run N``, continuing from the state after
  the trajectory check) and of :func:`lwa.chain.simulate` (defaults; and recording every
  100 steps).

LAMMPS is not a dependency of lwa: it runs in a subprocess of the Python that has it,
named by ``--lammps-python`` or ``$LWA_LAMMPS_PYTHON``; the benchmark is skipped with a
message where there is none (``LD_LIBRARY_PATH`` for its MPI library:
``--lammps-ld-path`` or ``$LWA_LAMMPS_LD_LIBRARY_PATH``). This file is also the
subprocess's script (``--worker``; it then imports only numpy and lammps).

Usage::

    python benchmarks/bench_lammps.py [--lammps-python /path/to/python] [--beads 1000]
        [--ms 1] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

__all__ = ["main", "find_lammps", "run_lammps"]

VELOCITY = 1.37  # m/s, striker


# --- the LAMMPS side (runs in the subprocess) --------------------------------------------


def _worker() -> None:
    """Read the spec (JSON) on stdin, run LAMMPS, write the result (JSON) on stdout."""
    spec = json.load(sys.stdin)
    from lammps import lammps

    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    out = {"version": lmp.version()}
    x0 = np.asarray(spec["x"], float)
    radii = np.asarray(spec["radii"], float)
    types = np.asarray(spec["types"], int)
    n = x0.size
    rmax = float(radii.max())
    span = float(x0[-1] - x0[0])
    cmds = [
        "units si",
        "atom_style sphere",
        "atom_modify map array",
        "dimension 3",
        "boundary s f f",
        "comm_modify vel yes",
        f"region box block {x0[0] - 4 * rmax} {x0[-1] + 0.5 * span + 4 * rmax} "
        f"{-4 * rmax} {4 * rmax} {-4 * rmax} {4 * rmax}",
        f"create_box {len(spec['materials'])} box",
    ]
    for c in cmds:
        lmp.command(c)
    ids = list(range(1, n + 1))
    pos = np.zeros((n, 3))
    pos[:, 0] = x0
    lmp.create_atoms(n, ids, types.tolist(), pos.ravel().tolist())
    for i in range(n):  # per-atom diameter and density (-> mass)
        lmp.command(f"set atom {i + 1} diameter {float(2 * radii[i])!r}")
        lmp.command(f"set atom {i + 1} density {float(spec['density'][i])!r}")
    lmp.command("pair_style granular")
    for t, (E, nu) in enumerate(spec["materials"], start=1):
        lmp.command(
            f"pair_coeff {t} {t} hertz/material {E!r} 0.0 {nu!r} "
            "tangential linear_nohistory 0.0 0.0 damping viscoelastic"
        )
    lmp.command(f"neighbor {0.2 * rmax!r} bin")
    lmp.command("neigh_modify delay 0 every 1 check yes")
    lmp.command(f"timestep {spec['dt']!r}")
    lmp.command("fix integrate all nve")
    lmp.command("compute f all property/atom fx")
    out["mass"] = [float(m) for m in np.ctypeslib.as_array(lmp.extract_atom("rmass"), (n,))]

    def state():
        x = np.ctypeslib.as_array(lmp.extract_atom("x")[0], (n * 3,)).reshape(n, 3)
        v = np.ctypeslib.as_array(lmp.extract_atom("v")[0], (n * 3,)).reshape(n, 3)
        order = np.argsort(np.ctypeslib.as_array(lmp.extract_atom("id"), (n,)))
        return x[order, 0].copy(), v[order, 0].copy(), x[order, 1:].copy()

    # the convention check: forces of the first pair at a small overlap, atoms at rest
    if spec.get("force_check"):
        fc = []
        for i, overlap in spec["force_check"]:
            p = x0.copy()
            p[i + 1] -= overlap
            xs = np.ctypeslib.as_array(lmp.extract_atom("x")[0], (n * 3,)).reshape(n, 3)
            order = np.argsort(np.ctypeslib.as_array(lmp.extract_atom("id"), (n,)))
            xs[order, 0] = p
            lmp.command("run 0 post no")
            f = np.ctypeslib.as_array(lmp.extract_atom("f")[0], (n * 3,)).reshape(n, 3)
            fc.append(float(-f[order[i], 0]))
            xs[order, 0] = x0
        out["force_check"] = fc
        lmp.command("run 0 post no")
    lmp.command("velocity all set 0.0 0.0 0.0 units box")
    lmp.command("group striker id 1")
    lmp.command(f"velocity striker set {spec['velocity']!r} 0.0 0.0 units box")
    # the trajectory: positions every `every` steps
    every, chunks = int(spec["every"]), int(spec["chunks"])
    x, v, yz = state()
    xs, vx, off = [x], [v], []
    t0 = time.perf_counter()
    for i in range(chunks):
        lmp.command(f"run {every} pre {'yes' if i == 0 else 'no'} post no")
        x, v, yz = state()
        xs.append(x)
        vx.append(v)
        off.append(float(np.max(np.abs(yz))))
    out["trajectory_wall_s"] = time.perf_counter() - t0
    out["x"] = np.asarray(xs).tolist()
    out["v"] = np.asarray(vx).tolist()
    out["off_axis_max_m"] = max(off) if off else 0.0
    # the speed: runs of N and 2N steps from the state reached (contacts open and closed)
    timing = {str(s): float("inf") for s in spec["timing_steps"]}
    for _ in range(int(spec.get("timing_repeat", 1))):
        for steps in spec["timing_steps"]:
            lmp.command("run 0 post no")
            t0 = time.perf_counter()
            lmp.command(f"run {int(steps)} pre no post no")
            timing[str(steps)] = min(timing[str(steps)], time.perf_counter() - t0)
    out["timing_s"] = timing
    lmp.close()
    json.dump(out, sys.stdout)


# --- the lwa side ---------------------------------------------------------------------------


def find_lammps(python=None, ld_path=None):
    """The command (python, env) that imports lammps, or (None, reason)."""
    python = python or os.environ.get("LWA_LAMMPS_PYTHON")
    if not python:
        return None, "no Python with LAMMPS named (--lammps-python or $LWA_LAMMPS_PYTHON)"
    env = dict(os.environ)
    ld = ld_path or os.environ.get("LWA_LAMMPS_LD_LIBRARY_PATH")
    if ld is None:
        guess = os.path.join(os.path.dirname(os.path.dirname(python)), "lib")
        ld = guess if os.path.isdir(guess) else None
    if ld:
        env["LD_LIBRARY_PATH"] = ld + (
            ":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else ""
        )
    try:
        r = subprocess.run(
            [python, "-c", "from lammps import lammps; lammps(cmdargs=['-log','none',"
             "'-screen','none']).close()"],
            env=env, capture_output=True, text=True, timeout=120,
        )  # fmt: skip
    except (OSError, subprocess.TimeoutExpired) as exc:
        return None, f"{python} cannot be run: {exc}"
    if r.returncode != 0:
        last = (r.stderr.strip().splitlines() or ["?"])[-1]
        return None, f"{python} cannot import lammps: {last}"
    return (python, env), ""


def chain_and_spec(beads: int):
    """The lwa chain and the LAMMPS spec of the same chain."""
    from lwa.chain import hertz_chain
    from lwa.chain.simulate import auto_timestep

    ch = hertz_chain("steel:ptfe", cell="1:1", beads=beads, gravity=False, wall=False)
    mats = []
    types = []
    for m in ch.materials:
        key = (m.youngs_modulus, m.poisson_ratio)
        if key not in mats:
            mats.append(key)
        types.append(mats.index(key) + 1)
    dens = [float(m / (4.0 / 3.0 * math.pi * r**3)) for m, r in zip(ch.masses, ch.radii)]
    dt = auto_timestep(ch, VELOCITY)
    spec = {
        "x": ch.centres.tolist(),
        "radii": ch.radii.tolist(),
        "types": types,
        "density": dens,
        "materials": mats,
        "velocity": VELOCITY,
        "dt": dt,
    }
    return ch, spec


def run_lammps(cmd, spec) -> dict:
    python, env = cmd
    r = subprocess.run(
        [python, os.path.abspath(__file__), "--worker"],
        input=json.dumps(spec),
        env=env,
        capture_output=True,
        text=True,
    )
    if r.returncode != 0:
        raise RuntimeError("LAMMPS run failed:\n" + r.stderr[-3000:])
    return json.loads(r.stdout)


def _lwa_run(ch, dt, t_end, every, method, refine):
    from lwa.chain import Record, Refinement, simulate

    ref = Refinement() if refine else Refinement(startup=1, events=1)
    return simulate(
        ch, VELOCITY, dt=dt, t_end=t_end, method=method, record=Record(interval=every * dt),
        refinement=ref, progress=False,
    )  # fmt: skip


def agreement(ch, spec, lmp_out, every, chunks, sensor):
    """Largest differences of lwa's runs from LAMMPS's trajectory (same dt)."""
    dt = spec["dt"]
    x_l = np.asarray(lmp_out["x"])  # (samples, particles)
    u_l = x_l - np.asarray(spec["x"])[None, :]
    t_end = every * chunks * dt
    A, k = ch.stiffness, ch.exponent
    out = {}
    for name, method, refine in (("verlet, no refinement", "verlet", False),
                                 ("bm4 defaults", "bm4", True)):  # fmt: skip
        r = _lwa_run(ch, dt, t_end, every, method, refine)
        m = min(r.u.shape[0], u_l.shape[0])
        du = np.abs(r.u[:m] - u_l[:m])
        scale = float(np.max(np.abs(u_l[:m])))
        dl = np.maximum(u_l[:m, sensor] - u_l[:m, sensor + 1], 0.0)
        dw = np.maximum(r.u[:m, sensor] - r.u[:m, sensor + 1], 0.0)
        F_l, F_w = A[sensor] * dl**k, A[sensor] * dw**k
        out[name] = {
            "samples": int(m),
            "t_end_s": float(r.t[m - 1]),
            "max_abs_du_m": float(du.max()),
            "max_du_over_max_u": float(du.max() / scale),
            "sensor_contact": int(sensor),
            "sensor_peak_force_N": [float(F_w.max()), float(F_l.max())],
            "sensor_force_max_abs_diff_over_peak": float(np.max(np.abs(F_w - F_l)) / F_l.max()),
            "final_u_max_rel": float(np.max(np.abs(r.u[m - 1] - u_l[m - 1])) / scale),
        }
    return out


def lwa_marginal(ch, dt, steps, repeat=3):
    """lwa's cost (s) of runs of the given step counts: defaults, recording every 100 steps,
    and that without the contact-event refinement, for bm4 (the default: 6 force evaluations
    per step); for velocity Verlet (LAMMPS's method: 1 per step) defaults (no event
    refinement), recording every 100 steps, and that with the event refinement turned on;
    best of ``repeat``, the runs interleaved (the load moves all alike)."""
    from lwa.chain import Record, Refinement, simulate

    _lwa_run(ch, dt, 20 * dt, 1, "bm4", True)  # warm-up (kernels loaded)
    sparse = Record(interval=100 * dt)
    no_events = Refinement(events=1)
    kinds = (
        ("defaults", {}),
        ("sparse_record", {"record": sparse}),
        ("sparse_record_no_event_refinement", {"record": sparse, "refinement": no_events}),
        # LAMMPS's own method (velocity Verlet, one force evaluation per step) at the same dt;
        # lwa's Verlet has no contact-event refinement by default (DEFAULT_EVENT_REFINEMENT)
        ("verlet_defaults", {"method": "verlet"}),
        ("verlet_sparse_record", {"record": sparse, "method": "verlet"}),
        (
            "verlet_sparse_record_event_refinement",
            {"record": sparse, "method": "verlet", "refinement": Refinement(events=16)},
        ),
    )
    out = {key: {str(s): math.inf for s in steps} for key, _ in kinds}
    for _ in range(repeat):
        for s in steps:
            for key, kw in kinds:
                t0 = time.perf_counter()
                simulate(ch, VELOCITY, dt=dt, t_end=s * dt, progress=False, **kw)
                out[key][str(s)] = min(out[key][str(s)], time.perf_counter() - t0)
    return out


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--lammps-python", default=None, help="a Python that imports lammps")
    p.add_argument("--lammps-ld-path", default=None, help="LD_LIBRARY_PATH for it")
    p.add_argument("--beads", type=int, default=1000)
    p.add_argument("--ms", type=float, default=1.0, help="simulated ms of the timed unit")
    p.add_argument("--repeat", type=int, default=3, help="timed runs of lwa (best kept)")
    p.add_argument("--json", default=None)
    args = p.parse_args(argv)
    if args.worker:
        _worker()
        return {}
    sys.path.insert(0, ROOT)
    cmd, why = find_lammps(args.lammps_python, args.lammps_ld_path)
    if cmd is None:
        print(f"bench_lammps: skipped: {why}")
        return {"skipped": why}
    res = run(cmd, args.beads, args.ms, args.repeat)
    print(json.dumps(res, indent=1))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=1)
    return res


def run(cmd, beads: int = 1000, ms: float = 1.0, repeat: int = 3) -> dict:
    """Everything: the convention check, the agreement and the speed (see the docstring)."""
    ch, spec = chain_and_spec(beads)
    dt = spec["dt"]
    unit = max(1, int(round(ms * 1e-3 / dt)))
    every = 20
    # the pulse forms within ~20 beads: ~0.8 ms of flight for the trajectory check
    chunks = int(round(0.8e-3 / (every * dt)))
    delta = 1e-6
    spec.update(
        every=every,
        chunks=chunks,
        timing_steps=[unit, 2 * unit],
        timing_repeat=repeat,
        force_check=[[0, delta], [1, delta]],
    )
    out = run_lammps(cmd, spec)
    A, k = ch.stiffness, ch.exponent
    conv = {
        "pairs": ["striker(steel)-bead 1(steel)", "bead 1(steel)-bead 2(PTFE)"],
        "overlap_m": delta,
        "lammps_N": out["force_check"],
        "lwa_A_delta_k_N": [float(A[0] * delta**k), float(A[1] * delta**k)],
    }
    conv["rel_diff"] = [abs(a / b - 1) for a, b in zip(conv["lammps_N"], conv["lwa_A_delta_k_N"])]
    mass_rel = float(np.max(np.abs(np.asarray(out["mass"]) / ch.masses - 1)))
    sensor = beads // 2 if chunks * every * dt > 0 else 1
    sensor = min(sensor, 30)  # a contact the pulse passes within the compared run
    agr = agreement(ch, spec, out, every, chunks, sensor)
    lwa_t = lwa_marginal(ch, dt, [unit, 2 * unit], repeat=repeat)
    t_l = out["timing_s"]
    sim_ms = unit * dt * 1e3
    lam = (t_l[str(2 * unit)] - t_l[str(unit)]) / sim_ms
    mine = {key: (v[str(2 * unit)] - v[str(unit)]) / sim_ms for key, v in lwa_t.items()}
    return {
        "lammps_version": out["version"],
        "beads": beads,
        "dt_s": dt,
        "steps_per_unit": unit,
        "simulated_ms_per_unit": sim_ms,
        "convention": conv,
        "mass_max_rel_diff": mass_rel,
        "off_axis_max_m": out["off_axis_max_m"],
        "agreement": agr,
        "lammps_s_per_simulated_ms": lam,
        "lammps_atom_steps_per_s": (beads + 1) * unit / (t_l[str(2 * unit)] - t_l[str(unit)]),
        "lwa_s_per_simulated_ms": mine,
        "ratio_lammps_over_lwa": {key: lam / v for key, v in mine.items()},
    }


if __name__ == "__main__":
    main()
