"""The damped pulse along the chain: its FWHM growth and the secondary pulse behind it.

Usage::

    python docs/figures/damped_pulse.py [-o docs/figures] [--cache damped_pulse.json]

Non-dimensional monomer (k = 3/2, unit masses and stiffness, bead 1 kicked at velocity 1,
no wall), 300 beads, integrated by :func:`lwa.chain.simulate` with the dashpot law
``F = max(0, delta^k + gamma w)`` at gamma = 0.02, 0.05, 0.1 and 0.2 (0: elastic). Per bead
(:func:`lwa.measure.sensors.peak_table`): the peak dynamic sensor force and the temporal
FWHM in beads. The bead velocities at the peak time of bead 250 show the
primary pulse and what follows it: a broad, shock-like secondary pulse (the picture of
Rosas, Romero, Nesterenko and Lindenberg, PRL 98, 164301, 2007), which takes over the
sensors' first peak where the primary has decayed below half of it.

Writes ``damped_pulse.png`` and prints the Markdown table (FWHM at beads 20, 100, 200,
the peak force's fall between beads 20 and 200, the bead where the secondary pulse
takes over, the energy closure).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

K = 1.5
BEADS = 300
GAMMAS = (0.0, 0.005, 0.02, 0.05, 0.2)
SNAP = 250
AT = (20, 100, 200)


def run(gamma: float) -> dict:
    """Peak table of beads 10..BEADS-10 and the velocity profile at the end of the run."""
    from lwa.chain import BeadKick, Record, nondimensional_chain, simulate
    from lwa.chain.simulate import default_t_end
    from lwa.measure.sensors import peak_table

    chain = nondimensional_chain(1.0, BEADS, k=K)
    kick = BeadKick(1.0)
    law = f"dashpot:gamma={gamma!r}" if gamma > 0 else None
    t_end = 1.1 * default_t_end(chain, kick) if gamma == 0 else 2.0 * default_t_end(chain, kick)
    res = simulate(chain, kick, damping=law, t_end=t_end, record=Record(interval=0.05),
                   progress=False)  # fmt: skip
    tab = peak_table(res, range(10, BEADS - 9))
    # the velocity profile at the peak time of bead SNAP's sensor force
    t_snap = float(dict(zip(tab["beads"], tab["time"]))[SNAP])
    i = min(int(np.searchsorted(res.t, t_snap)), res.v.shape[0] - 1)
    return {
        "beads": [int(b) for b in tab["beads"]],
        "force": [float(f) for f in tab["force"]],
        "fwhm": [float(w) for w in tab["fwhm_beads"]],
        "profile_t": float(res.t[i]),
        "profile_v": [float(x) for x in res.v[i, 1:]],
        "energy_drift": float(res.energy_drift),
    }


def crossover(beads, fwhm) -> float:
    """The first bead at which the FWHM jumps by more than half between neighbours: the
    sensor's first peak above half maximum is then no longer the decaying primary pulse
    but the broad, shock-like pulse behind it (nan if none)."""
    w = np.asarray(fwhm)
    j = np.nonzero(w[1:] > 1.5 * w[:-1])[0]
    j = j[np.asarray(beads)[j + 1] < BEADS - 20]  # not the free end's reflection
    return float(beads[j[0] + 1]) if j.size else float("nan")


def rows(cache: Path | None) -> dict:
    stored = json.loads(cache.read_text()) if cache is not None and cache.exists() else {}
    for g in GAMMAS:
        if str(g) not in stored:
            stored[str(g)] = run(g)
    if cache is not None:
        cache.write_text(json.dumps(stored))
    return stored


def table(data) -> str:
    out = [
        "| gamma | FWHM at beads " + ", ".join(map(str, AT)) + " | peak force fall 20 -> 200 "
        "| bead where the secondary pulse takes over | energy drift |",
        "|---|---|---|---|---|",
    ]
    for g in GAMMAS:
        d = data[str(g)]
        by = dict(zip(d["beads"], zip(d["force"], d["fwhm"])))
        fw = ", ".join(f"{by[b][1]:.2f}" for b in AT)
        fall = 1 - by[200][0] / by[20][0]
        c = crossover(d["beads"], d["fwhm"])
        sec = "none" if c != c else f"{c:.0f}"
        out.append(f"| {g:g} | {fw} | {fall:.0%} | {sec} | {d['energy_drift']:.1e} |")
    return "\n".join(out)


def figure(data, outdir: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b, c) = plt.subplots(1, 3, figsize=(13, 3.6))
    for g in GAMMAS:
        d = data[str(g)]
        lab = f"gamma = {g:g}"
        a.plot(d["beads"], d["force"], "-", lw=1, label=lab)
        b.plot(d["beads"], d["fwhm"], "-", lw=1, label=lab)
        v = np.asarray(d["profile_v"])
        c.plot(np.arange(1, BEADS + 1), v / np.max(v), "-", lw=0.8, label=lab)
    a.set(xlabel="bead", ylabel="peak dynamic sensor force", yscale="log")
    b.set(xlabel="bead", ylabel="temporal FWHM (beads)")
    c.set(xlabel="bead", ylabel="bead velocity / its largest", xlim=(1, 270), ylim=(-0.2, 1.1))
    c.set_title(f"at the peak time of bead {SNAP}'s sensor force", fontsize=9)
    a.legend(fontsize=7)
    fig.suptitle(
        "dashpot-damped monomer, k = 3/2, bead 1 kicked at velocity 1 (non-dimensional)",
        fontsize=10,
    )
    fig.tight_layout()
    path = outdir / "damped_pulse.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("-o", "--outdir", default=str(Path(__file__).parent))
    p.add_argument("--cache", default=None, help="JSON file keeping the runs")
    a = p.parse_args(argv)
    data = rows(None if a.cache is None else Path(a.cache))
    print(table(data))
    print(figure(data, Path(a.outdir)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
