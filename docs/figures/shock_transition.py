"""Table and figure of docs/dissipation_theory.md: the critical damping of a steady shock,
derived (lattice and long-wave, :func:`lwa.exact.shock.critical_g`) against the transition
measured in piston-driven discrete chains.

Usage::

    python docs/figures/shock_transition.py [-o docs/figures] [--cache shock.json]

Non-dimensional chains (unit stiffness, masses 1 or (1, omega), 120 beads, free end)
driven by a piston at V = 0.1 (:class:`lwa.chain.Piston`, the RK4
integrator of :mod:`lwa.chain.dissipative` at its default 200 steps per period), front
measured at contact 40 (:func:`lwa.measure.shock.measure_front`, threshold 1e-3 of the
overlap behind the shock, samples every 1/50 of a contact of front travel). The measured
critical g is the midpoint of the bisection bracket on "the oscillation count is not zero"
(:func:`lwa.compare.shock.measured_critical_g`, bracket width 1e-3). The last rows
repeat the monomer's dashpot measurement at contacts 80 (170 beads) and 160 (250 beads)
and with threshold 1e-4. A second table fits the tail's exponents by a matrix pencil
(:func:`lwa.measure.shock.tail_exponents`) against the lattice roots. ``--cache`` keeps
the scans and bisections in a JSON file.

Writes ``shock_transition.png`` and prints the Markdown table.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

LAWS = ("dashpot", "viscoelastic", "hunt-crossley")
KS = (1.5, 2.0)
SCAN = tuple(np.round(np.linspace(0.2, 2.0, 31), 4))  # g / g_c(lattice)
#: (k, omega, law, beads, contact, threshold) of every bisection
CASES = [(k, 1.0, law, 120, 40, 1e-3) for k in KS for law in LAWS] + [
    (1.5, 0.5, "dashpot", 120, 40, 1e-3),
    (1.5, 1.0, "dashpot", 170, 80, 1e-3),
    (1.5, 1.0, "dashpot", 250, 160, 1e-3),
    (1.5, 1.0, "dashpot", 170, 80, 1e-4),
    (2.0, 1.0, "dashpot", 250, 160, 1e-3),
    (2.0, 1.0, "dashpot", 120, 40, 1e-4),
]


def _load(cache):
    return json.loads(cache.read_text()) if cache is not None and cache.exists() else {}


def scans(stored: dict) -> dict:
    """Front measurements against g / g_c for each k and law (monomer, contact 40)."""
    from lwa.compare.shock import piston_front
    from lwa.exact.shock import critical_g

    for k in KS:
        gc = critical_g(1.0, k)
        for law in LAWS:
            key = f"scan:{k}:{law}"
            if key in stored:
                continue
            rows = []
            for f in SCAN:
                m, r = piston_front(k, f * gc, law=law)
                rows.append({
                    "g_over_gc": float(f), "oscillations": m.oscillations,
                    "overshoot": m.overshoot, "width": m.width, "settling": m.settling,
                    "far_state": m.far_state, "energy_drift": r.energy_drift,
                })  # fmt: skip
            stored[key] = rows
    return stored


def transitions(stored: dict) -> dict:
    from lwa.compare.shock import measured_critical_g

    for k, omega, law, beads, contact, th in CASES:
        key = f"bisect:{k}:{omega}:{law}:{beads}:{contact}:{th}"
        if key in stored:
            continue
        t = measured_critical_g(k, omega=omega, law=law, beads=beads, contact=contact,
                                threshold=th, resolution=1e-3)  # fmt: skip
        stored[key] = {"measured": t.measured, "resolution": t.resolution,
                       "lattice": t.lattice, "longwave": t.longwave}  # fmt: skip
    return stored


TAIL = (0.6, 0.9, 0.95, 1.2)  # g / g_c(lattice) of the tail fits (dashpot, contact 40 of 160)


def tail_table() -> str:
    """Matrix-pencil exponents of the tail (:func:`lwa.measure.shock.tail_exponents`)
    against the two lattice roots of smallest real part."""
    from lwa.compare.shock import piston_front
    from lwa.exact.shock import critical_g, front_exponents
    from lwa.measure.shock import tail_exponents

    def fmt(zs):
        return ", ".join(f"{z.real:.3f}" + (f"+{z.imag:.3f}i" if z.imag else "") for z in zs)

    out = [
        "| k | g / g_c | oscillations | fitted (pencil, order 4) | lattice roots |",
        "|---|---|---|---|---|",
    ]
    for k in KS:
        gc = critical_g(1.0, k)
        for f in TAIL:
            m, r = piston_front(k, f * gc, beads=160)
            fit = tail_exponents(r, 40)
            out.append(f"| {k:g} | {f:g} | {m.oscillations} | {fmt(fit)} | "
                       f"{fmt(front_exponents(f * gc, 1.0, k)[:2])} |")  # fmt: skip
    return "\n".join(out)


def table(stored: dict) -> str:
    out = [
        "| k | omega | law | contact (beads) | threshold | g_c measured | lattice | "
        "long-wave | lattice / measured - 1 | long-wave / measured - 1 |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for k, omega, law, beads, contact, th in CASES:
        t = stored[f"bisect:{k}:{omega}:{law}:{beads}:{contact}:{th}"]
        m = t["measured"]
        out.append(
            f"| {k:g} | {omega:g} | {law} | {contact} ({beads}) | {th:g} | "
            f"{m:.4f} +- {t['resolution']:.4f} | {t['lattice']:.4f} | {t['longwave']:.4f} | "
            f"{t['lattice'] / m - 1:+.1%} | {t['longwave'] / m - 1:+.1%} |"
        )
    return "\n".join(out)


def figure(stored: dict, outdir: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lwa.exact.shock import critical_g

    colors = dict(zip(LAWS, ("C0", "C1", "C2")))
    fig, axes = plt.subplots(len(KS), 2, figsize=(10, 3.6 * len(KS)), sharex=True)
    for row, k in zip(axes, KS):
        gc = critical_g(1.0, k)
        for law in LAWS:
            d = stored[f"scan:{k}:{law}"]
            f = np.array([r["g_over_gc"] for r in d])
            row[0].plot(f, [r["oscillations"] for r in d], "o-", ms=3, color=colors[law],
                        label=law)  # fmt: skip
            row[1].plot(f, [r["settling"] for r in d], "o-", ms=3, color=colors[law],
                        label=f"{law}: settling")  # fmt: skip
            if law == "dashpot":
                row[1].plot(f, [r["width"] for r in d], "s--", ms=3, color=colors[law],
                            label="dashpot: 10-90 % rise")  # fmt: skip
            t = stored[f"bisect:{k}:1.0:{law}:120:40:0.001"]
            for ax in row:
                ax.axvline(t["measured"] / gc, color=colors[law], ls=":", lw=1.2)
        for ax in row:
            ax.axvline(1.0, color="k", lw=1.2)
            ax.axvline(critical_g(1.0, k, "longwave") / gc, color="k", ls="--", lw=1.2)
        row[0].set_ylabel(f"k = {k:g}: half-oscillations > 1e-3")
        row[1].set_ylabel("front width (contacts)")
        row[0].legend(fontsize=8, title="dotted: measured g_c", title_fontsize=8)
        row[1].legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("g / g_c (lattice)")
    fig.suptitle(
        "piston-driven monomer, front at contact 40; solid black: lattice g_c, "
        "dashed: long-wave g_c, dotted: measured (per law)",
        fontsize=10,
    )
    fig.tight_layout()
    path = outdir / "shock_transition.png"
    fig.savefig(path, dpi=120)
    return path


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--outdir", type=Path, default=Path(__file__).parent)
    ap.add_argument("--cache", type=Path, default=None)
    args = ap.parse_args(argv)
    stored = _load(args.cache)
    stored = transitions(scans(stored))
    if args.cache is not None:
        args.cache.write_text(json.dumps(stored))
    print(table(stored))
    print()
    print(tail_table())
    print(figure(stored, args.outdir))


if __name__ == "__main__":
    main()
