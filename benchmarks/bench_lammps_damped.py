"""LAMMPS as a peer of ``lwa``'s damped chain: every damping model of ``pair_style granular``.

LAMMPS's damping models (``damping velocity``, ``mass_velocity``, ``viscoelastic``,
``tsuji``, ``coeff_restitution``) are mapped to lwa's contact laws by
:mod:`lwa.chain.lammps_map` (the table is in docs/dissipation.md, "LAMMPS's damping
models"). For each model this benchmark measures, in one run:

* **forces**: on isolated pairs (the steel striker on steel bead 1, steel bead 1 on PTFE
  bead 2), at two overlaps and three approach rates (loading, unloading, and an unloading
  fast enough for the unclipped total force to be attractive), LAMMPS's normal force
  (``run 0``), with and without ``limit_damping``, against lwa's law
  (:meth:`lwa.chain.contacts.ContactLaw.forces`, clipped and not): the largest relative
  difference.
* **replica**: LAMMPS integrates with velocity Verlet (``fix nve``), and its damping force
  at step n+1 uses the positions at n+1 and the *half-step* velocities ``v(n+1/2)`` (the
  kick-drift part of the step comes before the force). :func:`replica` is that scheme in
  numpy with the force written from LAMMPS's source (``granular_model.cpp``,
  ``gran_sub_mod_damping.cpp``), not from lwa. Its trajectory agrees with LAMMPS's at
  equal dt to round-off: the largest position difference over the largest displacement,
  and in units in the last place of the coordinates (LAMMPS's absolute x, up to 0.5 m).
* **convergence**: lwa's damped integrator (classical RK4 with contact-event refinement)
  and LAMMPS at the same dt, for dt0, dt0/2, ..., dt0/2^J (dt0 lwa's elastic default
  step): the largest position difference and its log-log slope in dt, i.e. LAMMPS's
  order (lwa's error is far smaller: its self-difference between dt and dt/2 is given
  too).

The chain: :func:`lwa.chain.hertz_chain`, 100 beads, steel:PTFE 1:1 (bead 1 steel) or
all steel, a steel striker at 1.37 m/s, no gravity, no wall, ``limit_damping`` on in the
trajectories (lwa always clips). ``viscoelastic`` runs on the steel chain: on the dimer
LAMMPS's per-contact ``tau = eta_n0 m_eff / (2 E_eff)`` is no harmonic mean of
per-material values (lwa's mixing rule), so it has no lwa law there; its LAMMPS-vs-replica
check runs on the dimer as well.

LAMMPS set-up: as :mod:`bench_lammps` (``atom_style sphere``, ``pair_style granular``
``hertz/material E DAMP nu``, ``tangential linear_nohistory 0 0``, ``fix nve``, one MPI
rank), ``damping MODEL`` with one coefficient for every type (LAMMPS's geometric-mean
mixing of unlike types is then exact). LAMMPS runs in a subprocess of the Python that has
it (``--lammps-python`` or ``$LWA_LAMMPS_PYTHON``); the benchmark is skipped with a message
where there is none.

Usage::

    python benchmarks/bench_lammps_damped.py [--lammps-python PATH] [--beads 100]
        [--levels 6] [--ms 1] [--json out.json]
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

__all__ = ["main", "run", "replica", "MODELS"]

VELOCITY = 1.37  # m/s, striker

#: LAMMPS damping model -> (its coefficient in this benchmark, unit); moderate damping:
#: the dissipated fractions over the run are a few to tens of per cent.
MODELS = {
    "velocity": (0.5, "kg/s"),
    "mass_velocity": (4000.0, "1/s"),
    "viscoelastic": (1.0e8, "1/(m s)"),
    "tsuji": (0.9, "e"),
    "coeff_restitution": (0.9, "e"),
}

_ROOTTHREEBYTWO = 1.22474487139158894067
_TWOROOTFIVEBYSIX = 1.82574185835055380345


# --- the LAMMPS side (runs in the subprocess) --------------------------------------------


def _lmp_new(lammps, x, radii, types, density, ntypes, span_pad):
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    n = len(x)
    rmax = float(max(radii))
    for c in (
        "units si",
        "atom_style sphere",
        "atom_modify map array",
        "dimension 3",
        "boundary s f f",
        "comm_modify vel yes",
        f"region box block {x[0] - 4 * rmax} {x[-1] + span_pad + 4 * rmax} "
        f"{-4 * rmax} {4 * rmax} {-4 * rmax} {4 * rmax}",
        f"create_box {ntypes} box",
    ):
        lmp.command(c)
    pos = np.zeros((n, 3))
    pos[:, 0] = x
    lmp.create_atoms(n, list(range(1, n + 1)), [int(t) for t in types], pos.ravel().tolist())
    for i in range(n):
        lmp.command(f"set atom {i + 1} diameter {float(2 * radii[i])!r}")
        lmp.command(f"set atom {i + 1} density {float(density[i])!r}")
    lmp.command("pair_style granular")
    return lmp


def _lmp_coeffs(lmp, materials, model, coeff, limit):
    for t, (E, nu) in enumerate(materials, start=1):
        lmp.command(
            f"pair_coeff {t} {t} hertz/material {E!r} {coeff!r} {nu!r} "
            f"tangential linear_nohistory 0.0 0.0 damping {model}"
            + (" limit_damping" if limit else "")
        )


def _arrays(lmp, n):
    order = np.argsort(np.ctypeslib.as_array(lmp.extract_atom("id"), (n,)))
    x = np.ctypeslib.as_array(lmp.extract_atom("x")[0], (n * 3,)).reshape(n, 3)
    v = np.ctypeslib.as_array(lmp.extract_atom("v")[0], (n * 3,)).reshape(n, 3)
    f = np.ctypeslib.as_array(lmp.extract_atom("f")[0], (n * 3,)).reshape(n, 3)
    return order, x, v, f


def _job_pairs(lammps, job):
    """Normal force on atom 1 of a two-atom system for each (overlap, w, limit) case."""
    out = []
    for pair in job["pairs"]:
        x = [0.0, pair["radii"][0] + pair["radii"][1]]
        lmp = _lmp_new(lammps, x, pair["radii"], [1, 2], pair["density"], 2, 0.0)
        lmp.command(f"neighbor {0.2 * max(pair['radii'])!r} bin")
        lmp.command(f"timestep {job['dt']!r}")
        lmp.command("fix integrate all nve")
        res = []
        for overlap, w, limit in pair["cases"]:
            _lmp_coeffs(lmp, pair["materials"], job["model"], job["coeff"], limit)
            order, xs, vs, _ = _arrays(lmp, 2)
            xs[order[0], 0] = 0.0
            xs[order[1], 0] = x[1] - overlap
            vs[:, :] = 0.0
            vs[order[0], 0] = w
            lmp.command("run 0 post no")
            order, xs, _, f = _arrays(lmp, 2)
            delta = (pair["radii"][0] + pair["radii"][1]) - abs(xs[order[0], 0] - xs[order[1], 0])
            res.append([float(delta), float(-f[order[0], 0])])
        out.append(res)
        lmp.close()
    return out


def _job_chain(lammps, job):
    """Positions every ``every`` steps of the struck chain."""
    x0 = np.asarray(job["x"], float)
    n = x0.size
    lmp = _lmp_new(lammps, x0, job["radii"], job["types"], job["density"],
                   len(job["materials"]), 0.5 * float(x0[-1] - x0[0]))  # fmt: skip
    _lmp_coeffs(lmp, job["materials"], job["model"], job["coeff"], job["limit"])
    lmp.command(f"neighbor {0.2 * max(job['radii'])!r} bin")
    lmp.command("neigh_modify delay 0 every 1 check yes")
    lmp.command(f"timestep {job['dt']!r}")
    lmp.command("fix integrate all nve")
    mass = np.ctypeslib.as_array(lmp.extract_atom("rmass"), (n,)).copy()
    lmp.command("velocity all set 0.0 0.0 0.0 units box")
    lmp.command("group striker id 1")
    lmp.command(f"velocity striker set {job['velocity']!r} 0.0 0.0 units box")
    order, xs, _, _ = _arrays(lmp, n)
    rec = [xs[order, 0].copy()]
    t0 = time.perf_counter()
    for i in range(int(job["chunks"])):
        lmp.command(f"run {int(job['every'])} pre {'yes' if i == 0 else 'no'} post no")
        order, xs, _, _ = _arrays(lmp, n)
        rec.append(xs[order, 0].copy())
    wall = time.perf_counter() - t0
    lmp.close()
    return {"x": np.asarray(rec).tolist(), "mass": mass.tolist(), "wall_s": wall}


def _worker() -> None:
    """Read the jobs (JSON) on stdin, run LAMMPS, write the results (JSON) on stdout."""
    jobs = json.load(sys.stdin)
    from lammps import lammps

    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    out = {"version": lmp.version(), "results": []}
    lmp.close()
    for job in jobs:
        fn = _job_pairs if job["kind"] == "pairs" else _job_chain
        out["results"].append(fn(lammps, job))
    json.dump(out, sys.stdout)


def run_lammps(cmd, jobs) -> dict:
    python, env = cmd
    r = subprocess.run([python, os.path.abspath(__file__), "--worker"], input=json.dumps(jobs),
                       env=env, capture_output=True, text=True)  # fmt: skip
    if r.returncode != 0:
        raise RuntimeError("LAMMPS run failed:\n" + r.stderr[-3000:])
    return json.loads(r.stdout)


# --- the replica of LAMMPS's scheme (numpy) -----------------------------------------------


def _mix_e(E1, E2, nu1, nu2):
    """LAMMPS's mix_stiffnessE: 1 / ((1 - nu1^2) / E1 + (1 - nu2^2) / E2)."""
    return 1.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2)


def _replica_force(x, v, rad, m, kn, damp, model, limit, dt):
    """Contact forces of adjacent atoms as LAMMPS computes them (1D): per contact the
    normal force ``Fntot`` (> 0 pushes apart) and the per-atom forces."""
    dx = x[:-1] - x[1:]  # xi - xj, < 0
    rsq = dx * dx
    radsum = rad[:-1] + rad[1:]
    touch = rsq < radsum * radsum
    r = np.sqrt(rsq)
    delta = radsum - r
    reff = rad[:-1] * rad[1:] / radsum
    vr = v[:-1] - v[1:]
    nh = dx - 0.5 * dt * vr
    vnnr = vr * (nh * (1.0 / np.sqrt(nh * nh)))  # the half-step normal (norm3)
    dR = delta * reff
    a = np.sqrt(np.where(touch, dR, 0.0))
    fne = kn * a * delta
    meff = m[:-1] * m[1:] / (m[:-1] + m[1:])
    if model == "velocity":
        eta = damp
    elif model == "mass_velocity":
        eta = damp * meff
    elif model == "viscoelastic":
        eta = damp * meff * a
    else:
        with np.errstate(invalid="ignore", divide="ignore"):
            s1 = np.where(delta > 0, np.maximum(0.0, meff * fne / delta), 0.0)
        eta = damp * np.sqrt(s1)
    fnt = fne - eta * vnnr
    if limit:
        fnt = np.maximum(fnt, 0.0)
    fnt = np.where(touch, fnt, 0.0)
    fx = fnt * (dx * (1.0 / r))  # on i (nx = dx rinv); -fx on j
    f = np.zeros_like(x)
    f[:-1] += fx
    f[1:] -= fx
    return f


def replica(x0, v0, rad, m, types, materials, model, coeff, limit, dt, every, chunks):
    """LAMMPS's ``fix nve`` with ``pair granular`` forces, in numpy: positions every
    ``every`` steps (shape (chunks + 1, n)).

    The step is LAMMPS's: ``v += dt/2 f/m; x += dt v`` (initial_integrate), the forces at
    the new positions and the half-step velocities, ``v += dt/2 f/m`` (final_integrate);
    the first forces use the initial velocities (setup).
    """
    E = np.array([materials[t - 1][0] for t in types], float)
    nu = np.array([materials[t - 1][1] for t in types], float)
    kn = 4.0 / 3.0 * _mix_e(E[:-1], E[1:], nu[:-1], nu[1:])
    if model == "tsuji":
        from lwa.chain.lammps_map import tsuji_eta

        damp = tsuji_eta(coeff)
    elif model == "coeff_restitution":
        L = math.log(coeff)
        damp = -_ROOTTHREEBYTWO * _TWOROOTFIVEBYSIX * L / math.sqrt(math.pi * math.pi + L * L)
    else:
        damp = coeff
    x = np.array(x0, float)
    v = np.array(v0, float)
    dtf = 0.5 * dt
    f = _replica_force(x, v, rad, m, kn, damp, model, limit, dt)
    rec = [x.copy()]
    for _ in range(chunks):
        for _ in range(every):
            v += dtf * f / m
            x += dt * v
            f = _replica_force(x, v, rad, m, kn, damp, model, limit, dt)
            v += dtf * f / m
        rec.append(x.copy())
    return np.asarray(rec)


# --- the lwa side ---------------------------------------------------------------------------


def _simulate(ch, law, dt, t_end, every):
    """The one call of :func:`lwa.chain.simulate` (a striker at VELOCITY)."""
    from lwa.chain import Record, simulate

    return simulate(ch, VELOCITY, damping=law, dt=dt, t_end=t_end,
                    record=Record(interval=every * dt), progress=False)  # fmt: skip


def _chain(materials, beads):
    from lwa.chain import hertz_chain

    if ":" in materials:
        return hertz_chain(materials, cell="1:1", beads=beads, gravity=False, wall=False)
    return hertz_chain(materials, beads=beads, gravity=False, wall=False)


def _spec(ch):
    mats, types = [], []
    for mt in ch.materials:
        key = (mt.youngs_modulus, mt.poisson_ratio)
        if key not in mats:
            mats.append(key)
        types.append(mats.index(key) + 1)
    dens = [float(m / (4.0 / 3.0 * math.pi * r**3)) for m, r in zip(ch.masses, ch.radii)]
    return {"x": ch.centres.tolist(), "radii": ch.radii.tolist(), "types": types,
            "density": dens, "materials": mats}  # fmt: skip


def _pair_cases(ch, law, contacts, overlaps):
    """(overlap, w, limit) cases per contact: loading, unloading, and an unloading whose
    unclipped total force is -F_el (attractive), each with and without limit_damping."""
    A, k = ch.stiffness, ch.exponent
    p1, p2, _ = law.contact_parameters(ch, VELOCITY)
    out = []
    for c in contacts:
        cases = []
        for d in overlaps:
            F1, fe = law.forces(d, 1.0, A[c], k, p1[c], p2[c], clip=False)
            w_att = -2.0 * float(fe) / float(F1 - fe)
            for w in (0.5, -0.5, w_att):
                cases += [[d, w, False], [d, w, True]]
        out.append(cases)
    return out


def force_check(ch, law, spec, contacts, lmp_pairs, cases):
    """Largest relative difference of LAMMPS's pair forces from lwa's law, and the cases."""
    A, k = ch.stiffness, ch.exponent
    p1, p2, _ = law.contact_parameters(ch, VELOCITY)
    rows, worst = [], 0.0
    for c, res, cs in zip(contacts, lmp_pairs, cases):
        for (delta, F_l), (_, w, limit) in zip(res, cs):
            F_w = float(law.forces(delta, w, A[c], k, p1[c], p2[c], clip=limit)[0])
            fe = float(A[c] * delta**k)
            rel = abs(F_l - F_w) / fe  # relative to the elastic force (the scale)
            worst = max(worst, rel)
            rows.append({"contact": int(c), "overlap_m": delta, "w_m_per_s": w,
                         "limit_damping": limit, "lammps_N": F_l, "lwa_N": F_w,
                         "diff_over_elastic": rel})  # fmt: skip
    return worst, rows


def _slope(dts, errs):
    dts, errs = np.log(np.asarray(dts)), np.log(np.asarray(errs))
    return float(np.polyfit(dts, errs, 1)[0]), np.diff(errs) / np.diff(dts)


def run(cmd, beads: int = 100, levels: int = 6, t_run: float = 1e-3) -> dict:
    """Everything (see the docstring); returns the figures as a dict."""
    from lwa.chain.lammps_map import lwa_from_lammps
    from lwa.chain.simulate import auto_timestep

    chains = {m: _chain(m, beads) for m in ("steel:ptfe", "steel")}
    specs = {m: _spec(ch) for m, ch in chains.items()}
    dt0 = auto_timestep(chains["steel:ptfe"], VELOCITY)
    every0 = 50
    chunks = int(round(t_run / (every0 * dt0)))
    # (model, chain name, with lwa's law, limit_damping, dt levels)
    plan = [(m, "steel:ptfe", m != "viscoelastic", True, levels) for m in MODELS]
    plan[list(MODELS).index("viscoelastic")] = ("viscoelastic", "steel:ptfe", False, True, 2)
    plan.append(("viscoelastic", "steel", True, True, levels))
    # without limit_damping (attractive forces at the openings): LAMMPS and the replica
    plan += [(m, "steel:ptfe", False, False, 1) for m in ("velocity", "mass_velocity")]
    jobs, index = [], []
    laws = {}
    for model, cname, mapped, limit, nlev in plan:
        ch, sp = chains[cname], specs[cname]
        coeff = MODELS[model][0]
        if mapped:
            laws[(model, cname)] = law = lwa_from_lammps(ch, model, coeff)
            contacts = [0, 1]
            cases = _pair_cases(ch, law, contacts, [1e-7, 1e-6])
            pairs = [{"radii": [sp["radii"][c], sp["radii"][c + 1]],
                      "density": [sp["density"][c], sp["density"][c + 1]],
                      "materials": [sp["materials"][sp["types"][c] - 1],
                                    sp["materials"][sp["types"][c + 1] - 1]],
                      "cases": cs} for c, cs in zip(contacts, cases)]  # fmt: skip
            jobs.append({"kind": "pairs", "model": model, "coeff": coeff, "dt": dt0,
                         "pairs": pairs})  # fmt: skip
            index.append(("pairs", model, cname, True, contacts, cases))
        for j in range(nlev):
            dt = dt0 / 2**j
            jobs.append({"kind": "chain", "model": model, "coeff": coeff, "limit": limit,
                         "dt": dt, "every": every0 * 2**j, "chunks": chunks,
                         "velocity": VELOCITY, **sp})  # fmt: skip
            index.append(("chain", model, cname, limit, j, dt))
    t0 = time.perf_counter()
    out = run_lammps(cmd, jobs)
    lammps_wall = time.perf_counter() - t0
    return _analyse(out, index, chains, specs, laws, every0, chunks, lammps_wall, dt0)


def _analyse(out, index, chains, specs, laws, every0, chunks, lammps_wall, dt0):
    res = {"lammps_version": out["version"], "beads": chains["steel"].n_beads,
           "dt0_s": dt0, "t_run_s": every0 * chunks * dt0, "velocity_m_per_s": VELOCITY,
           "lammps_wall_s": lammps_wall, "models": {}}  # fmt: skip
    for (kind, model, cname, limit, *rest), r in zip(index, out["results"]):
        key = f"{model} ({cname})" + ("" if limit else " without limit_damping")
        entry = res["models"].setdefault(
            key, {"coefficient": MODELS[model][0], "coefficient_unit": MODELS[model][1]}
        )
        ch, sp = chains[cname], specs[cname]
        law = laws.get((model, cname)) if limit else None
        if law is not None:
            entry["lwa_law"] = law.to_dict()
        if kind == "pairs":
            contacts, cases = rest
            worst, rows = force_check(ch, law, sp, contacts, r, cases)
            entry["force_max_diff_over_elastic"] = worst
            entry["force_cases"] = rows
            continue
        j, dt = rest
        every = every0 * 2**j
        x_l = np.asarray(r["x"])
        m = np.asarray(r["mass"])
        x0 = np.asarray(sp["x"])
        v0 = np.zeros_like(x0)
        v0[0] = VELOCITY
        t1 = time.perf_counter()
        x_r = replica(x0, v0, np.asarray(sp["radii"]), m, sp["types"], sp["materials"],
                      model, MODELS[model][0], limit, dt, every, chunks)  # fmt: skip
        t_rep = time.perf_counter() - t1
        u_l = x_l - x0
        scale = float(np.max(np.abs(u_l)))
        # ulp of the coordinates (at least of a bead diameter: the striker starts at x = 0)
        ulp = np.spacing(np.maximum(np.abs(x_l), 2 * max(sp["radii"])))
        moved = np.flatnonzero(np.abs(u_l[-1]) > 1e-3 * scale)  # the pulse's reach
        lev = {"dt_s": dt, "lammps_wall_s": r["wall_s"], "replica_wall_s": t_rep,
               "replica_vs_lammps_max_dx_over_max_u": float(np.max(np.abs(x_r - x_l)) / scale),
               "replica_vs_lammps_max_ulps": float(np.max(np.abs(x_r - x_l) / ulp)),
               "mass_max_rel_diff": float(np.max(np.abs(m / ch.masses - 1))),
               "front_bead_at_end": int(moved[-1])}  # fmt: skip
        if law is not None:
            lw = _simulate(ch, law, dt, every * chunks * dt, every)
            n_s = min(lw.u.shape[0], u_l.shape[0])
            lev["samples"] = int(n_s)
            lev["lwa_vs_lammps_max_du_over_max_u"] = float(
                np.max(np.abs(lw.u[:n_s] - u_l[:n_s])) / scale
            )
            lev["lwa_dissipated_fraction"] = float(np.asarray(lw.dissipated_fraction))
            entry.setdefault("_lwa_u", []).append(lw.u[:n_s])
        entry.setdefault("levels", []).append(lev)
    for entry in res["models"].values():
        _convergence(entry)
    return res


def _convergence(entry):
    levels = entry.get("levels", [])
    us = entry.pop("_lwa_u", None)
    entry["replica_vs_lammps_max"] = max(lv["replica_vs_lammps_max_dx_over_max_u"]
                                         for lv in levels)  # fmt: skip
    entry["replica_vs_lammps_max_ulps"] = max(lv["replica_vs_lammps_max_ulps"] for lv in levels)
    if not us or len(levels) < 2:
        return
    dts = [lv["dt_s"] for lv in levels]
    errs = [lv["lwa_vs_lammps_max_du_over_max_u"] for lv in levels]
    fit, local = _slope(dts, errs)
    entry["lwa_vs_lammps_slope_fit"] = fit
    entry["lwa_vs_lammps_local_slopes"] = local.tolist()
    n = min(u.shape[0] for u in us)
    scale = float(np.max(np.abs(us[-1][:n])))
    entry["lwa_self_diff_dt_vs_dt_over_2"] = [
        float(np.max(np.abs(us[i][:n] - us[i + 1][:n])) / scale) for i in range(len(us) - 1)
    ]


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--lammps-python", default=None, help="a Python that imports lammps")
    p.add_argument("--lammps-ld-path", default=None, help="LD_LIBRARY_PATH for it")
    p.add_argument("--beads", type=int, default=100)
    p.add_argument("--levels", type=int, default=6, help="dt0, dt0/2, ... dt0/2^(levels-1)")
    p.add_argument("--ms", type=float, default=1.0, help="simulated ms")
    p.add_argument("--json", default=None)
    args = p.parse_args(argv)
    if args.worker:
        _worker()
        return {}
    sys.path.insert(0, ROOT)
    sys.path.insert(0, HERE)
    from bench_lammps import find_lammps

    cmd, why = find_lammps(args.lammps_python, args.lammps_ld_path)
    if cmd is None:
        print(f"bench_lammps_damped: skipped: {why}")
        return {"skipped": why}
    res = run(cmd, args.beads, args.levels, 1e-3 * args.ms)
    brief = {k: {kk: vv for kk, vv in v.items() if kk not in ("force_cases", "lwa_law")}
             for k, v in res["models"].items()}  # fmt: skip
    print(json.dumps({**{k: v for k, v in res.items() if k != "models"}, "models": brief},
                     indent=1))  # fmt: skip
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=1)
    return res


if __name__ == "__main__":
    main()
