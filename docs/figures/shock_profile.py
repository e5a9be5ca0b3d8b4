"""Tables and figure of docs/dissipation_theory.md: the steady front of the dissipative
long-wave PDE (:mod:`lwa.exact.shock_profile`) beside the piston-driven lattice front,
and the critical damping of N-bead cells (:func:`lwa.exact.shock.cell_critical_g`)
against piston-driven trimers.

Usage::

    python docs/figures/shock_profile.py [-o docs/figures] [--cache shock_profile.json]

Lattice runs: :func:`lwa.compare.shock.piston_front` (non-dimensional chains, 120 beads,
V = 0.1, contact 40, threshold 1e-3; docs/figures/shock_transition.py), bisections by
:func:`lwa.compare.shock.measured_critical_g` (bracket width 1e-3). Long-wave fronts:
:func:`lwa.exact.shock_profile.front_profile` (75 contacts behind the arrival, 50 samples
per contact, the same measures). ``--cache`` keeps every number in a JSON file.

Writes ``shock_profile.png`` and prints the Markdown tables.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

LAWS = ("dashpot", "viscoelastic", "hunt-crossley")
KS = (1.5, 2.0)
SCAN = tuple(np.round(np.linspace(0.2, 2.0, 31), 4))  # g / g_c(lattice), as shock_transition
WIDTH_AT = (0.5, 1.0, 1.5)  # g / g_c(lattice) of the width table
TRIMERS = ((1.0, 1.0, 0.5), (1.0, 0.5, 0.25))
TRIMER_CASES = [(m, k, law, c) for m in TRIMERS for k in KS for law in ("dashpot",)
                for c in (40, 41, 42)] + [
    (m, 1.5, law, 40) for m in TRIMERS for law in ("viscoelastic", "hunt-crossley")
]  # fmt: skip


def _load(cache):
    return json.loads(cache.read_text()) if cache is not None and cache.exists() else {}


def _measure(m):
    return {"oscillations": m.oscillations, "overshoot": m.overshoot, "width": m.width,
            "settling": m.settling, "far_state": m.far_state}  # fmt: skip


def scans(stored: dict) -> dict:
    """Lattice and long-wave fronts against g / g_c(lattice), monomer."""
    from lwa.compare.shock import piston_front
    from lwa.exact.shock import critical_g
    from lwa.exact.shock_profile import front_profile

    for k in KS:
        gc = critical_g(1.0, k)
        for law in LAWS:
            for kind in ("lattice", "longwave"):
                key = f"scan:{kind}:{k}:{law}"
                if key in stored:
                    continue
                rows = []
                for f in SCAN:
                    if kind == "lattice":
                        m = piston_front(k, f * gc, law=law)[0]
                    else:
                        m = front_profile(f * gc, (1.0,), k, law).measure
                    rows.append({"g_over_gc": float(f), **_measure(m)})
                stored[key] = rows
    return stored


def transitions(stored: dict) -> dict:
    """The long-wave front's count transition (thresholds 1e-3, 1e-6) and the lattice's."""
    from lwa.compare.shock import measured_critical_g
    from lwa.exact.shock_profile import longwave_transition

    for k in KS:
        for law in LAWS:
            for th in (1e-3, 1e-6):
                key = f"lw-transition:{k}:{law}:{th}"
                if key not in stored:
                    a, b = longwave_transition((1.0,), k, law, threshold=th, resolution=2e-4)
                    stored[key] = [a, b]
            key = f"lattice-transition:{k}:{law}"
            if key not in stored:
                t = measured_critical_g(k, law=law, resolution=1e-3)
                stored[key] = {"measured": t.measured, "resolution": t.resolution}
    return stored


def trimers(stored: dict) -> dict:
    from lwa.compare.shock import measured_critical_g
    from lwa.exact.shock import cell_critical_g
    from lwa.exact.shock_profile import longwave_linear, longwave_transition

    for m, k, law, c in TRIMER_CASES:
        key = f"trimer:{m}:{k}:{law}:{c}"
        if key in stored:
            continue
        t = measured_critical_g(k, law=law, masses=m, contact=c, resolution=1e-3, lo=0.3,
                                hi=1.0)  # fmt: skip
        lin = longwave_linear(m, k, law)
        a, b = longwave_transition(m, k, law, resolution=2e-4)
        stored[key] = {
            "measured": t.measured, "resolution": t.resolution,
            "lattice": cell_critical_g(m, k, "lattice"), "longwave": t.longwave,
            "I": lin.dispersion, "d": lin.damping, "front": 0.5 * (a + b),
        }  # fmt: skip
    return stored


#: (masses, beads, contact) further from the piston (k = 3/2, dashpot; whole cells, so that
#: the chain's mean mass, which sets the Rankine-Hugoniot reference of the measure, is the
#: cell's; contacts of the same place in the cell as contact 40)
TRIMER_FAR = [(m, b, c) for m in TRIMERS for b, c in ((120, 40), (171, 82), (252, 160))]
TRIMER_WIDTH_AT = (0.3, 0.5, 0.8)


def trimer_far(stored: dict) -> dict:
    from lwa.compare.shock import measured_critical_g

    for m, beads, c in TRIMER_FAR:
        key = f"trimer-far:{m}:{beads}:{c}"
        if key not in stored:
            t = measured_critical_g(1.5, masses=m, beads=beads, contact=c, resolution=1e-3,
                                    lo=0.3, hi=1.0)  # fmt: skip
            stored[key] = {"measured": t.measured, "resolution": t.resolution,
                           "longwave": t.longwave}  # fmt: skip
    return stored


def trimer_far_table(stored: dict) -> str:
    out = ["| masses | contact (beads) | g_c measured | long-wave / measured - 1 |",
           "|---|---|---|---|"]  # fmt: skip
    for m, beads, c in TRIMER_FAR:
        t = stored[f"trimer-far:{m}:{beads}:{c}"]
        out.append(
            f"| {', '.join(f'{x:g}' for x in m)} | {c} ({beads}) | {t['measured']:.4f} +- "
            f"{t['resolution']:.4f} | {t['longwave'] / t['measured'] - 1:+.1%} |"
        )
    return "\n".join(out)  # g of the trimers' width table (dashpot, k = 3/2)


def trimer_widths(stored: dict) -> dict:
    """Lattice fronts at contacts 40-42 against the cell's long-wave front."""
    from lwa.compare.shock import piston_front
    from lwa.exact.shock_profile import front_profile

    for m in TRIMERS:
        for g in TRIMER_WIDTH_AT:
            key = f"trimer-width:{m}:{g}"
            if key in stored:
                continue
            lat = [_measure(piston_front(1.5, g, masses=m, contact=c)[0]) for c in (40, 41, 42)]
            lw = _measure(front_profile(g, m, 1.5, "dashpot").measure)
            stored[key] = {"lattice": lat, "longwave": lw}
    return stored


def trimer_width_table(stored: dict) -> str:
    out = [
        "| masses | g | lattice width at contacts 40, 41, 42 (count) | long-wave width (count) "
        "| long-wave / lattice mean - 1 |",
        "|---|---|---|---|---|",
    ]
    for m in TRIMERS:
        for g in TRIMER_WIDTH_AT:
            t = stored[f"trimer-width:{m}:{g}"]
            w = [x["width"] for x in t["lattice"]]
            lat = ", ".join(f"{x['width']:.3f} ({x['oscillations']})" for x in t["lattice"])
            lw = t["longwave"]
            out.append(
                f"| {', '.join(f'{x:g}' for x in m)} | {g:g} | {lat} | {lw['width']:.3f} "
                f"({lw['oscillations']}) | {lw['width'] / np.mean(w) - 1:+.1%} |"
            )
    return "\n".join(out)


def trimer_table(stored: dict) -> str:
    out = [
        "| masses | k | law | contact | I | g_c long-wave | g_c lattice | g_c measured | "
        "long-wave / measured - 1 | lattice / measured - 1 | long-wave front (count, 1e-3) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for m, k, law, c in TRIMER_CASES:
        t = stored[f"trimer:{m}:{k}:{law}:{c}"]
        g = t["measured"]
        out.append(
            f"| {', '.join(f'{x:g}' for x in m)} | {k:g} | {law} | {c} | {t['I']:.4f} | "
            f"{t['longwave']:.4f} | {t['lattice']:.4f} | {g:.4f} +- {t['resolution']:.4f} | "
            f"{t['longwave'] / g - 1:+.1%} | {t['lattice'] / g - 1:+.1%} | {t['front']:.4f} |"
        )
    return "\n".join(out)


def transition_table(stored: dict) -> str:
    from lwa.exact.shock import critical_g
    from lwa.exact.shock_profile import longwave_linear

    out = [
        "| k | law | g_c long-wave (linear) | long-wave front, count 1e-3 | count 1e-6 | "
        "lattice measured | lattice g_c | front (1e-3) / measured - 1 |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for k in KS:
        for law in LAWS:
            gc = longwave_linear((1.0,), k, law).critical_g()
            a3, b3 = stored[f"lw-transition:{k}:{law}:0.001"]
            a6, b6 = stored[f"lw-transition:{k}:{law}:1e-06"]
            lat = stored[f"lattice-transition:{k}:{law}"]["measured"]
            f3 = 0.5 * (a3 + b3)
            out.append(
                f"| {k:g} | {law} | {gc:.4f} | {f3:.4f} ({f3 / gc:.3f} g_c) | "
                f"{0.5 * (a6 + b6):.4f} ({0.5 * (a6 + b6) / gc:.3f} g_c) | {lat:.4f} | "
                f"{critical_g(1.0, k):.4f} | {f3 / lat - 1:+.1%} |"
            )
    return "\n".join(out)


def width_table(stored: dict) -> str:
    out = [
        "| k | law | g / g_c(lattice) | lattice: width, count | long-wave: width, count | "
        "width long-wave / lattice - 1 |",
        "|---|---|---|---|---|---|",
    ]
    for k in KS:
        for law in LAWS:
            lat = {r["g_over_gc"]: r for r in stored[f"scan:lattice:{k}:{law}"]}
            lw = {r["g_over_gc"]: r for r in stored[f"scan:longwave:{k}:{law}"]}
            for f in WIDTH_AT:
                key = min(lat, key=lambda x: abs(x - f))
                a, b = lat[key], lw[key]
                out.append(
                    f"| {k:g} | {law} | {key:.2f} | {a['width']:.3f}, {a['oscillations']} | "
                    f"{b['width']:.3f}, {b['oscillations']} | {b['width'] / a['width'] - 1:+.1%} |"
                )
    return "\n".join(out)


def figure(stored: dict, outdir: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lwa.compare.shock import piston_front
    from lwa.exact.shock import critical_g, shock_state
    from lwa.exact.shock_profile import front_profile, longwave_linear

    colors = dict(zip(LAWS, ("C0", "C1", "C2")))
    fig, axes = plt.subplots(len(KS), 3, figsize=(14, 3.8 * len(KS)))
    for row, k in zip(axes, KS):
        gc = critical_g(1.0, k)
        for law in LAWS:
            for kind, style in (("lattice", "o-"), ("longwave", "s--")):
                d = stored[f"scan:{kind}:{k}:{law}"]
                f = [r["g_over_gc"] for r in d]
                lab = f"{law}, {'lattice' if kind == 'lattice' else 'long-wave'}"
                row[0].plot(f, [r["oscillations"] for r in d], style, ms=3, color=colors[law],
                            label=lab)  # fmt: skip
                row[1].plot(f, [r["width"] for r in d], style, ms=3, color=colors[law],
                            label=lab)  # fmt: skip
            row[0].axvline(longwave_linear((1.0,), k, law).critical_g() / gc, color="k",
                           ls="--", lw=1)  # fmt: skip
        row[0].axvline(1.0, color="k", lw=1)
        row[0].set_ylabel(f"k = {k:g}: half-oscillations > 1e-3")
        row[1].set_ylabel("10-90 % width (contacts)")
        for ax in row[:2]:
            ax.set_xlabel("g / g_c (lattice)")
        row[0].legend(fontsize=7)
        # profiles at 0.5 and 1.0 g_c (dashpot): lattice at contact 40 against s = c t
        for f, col in ((0.5, "C3"), (1.0, "C4")):
            m, r = piston_front(k, f * gc, law="dashpot")
            st = shock_state(0.1, 1.0, k)
            x = (r.u[:, r._col(40)] - r.u[:, r._col(41)]) / st.strain
            s = st.speed * (r.t - m.arrival)
            row[2].plot(s, x, color=col, label=f"lattice, g = {f:g} g_c")
            p = front_profile(f * gc, (1.0,), k, "dashpot")
            row[2].plot(p.s - p.measure.arrival, p.y, "--", color=col, label="long-wave")
        row[2].set_xlim(-8, 20)
        row[2].set_xlabel("contacts behind the arrival (dashpot)")
        row[2].set_ylabel("overlap / r_f")
        row[2].legend(fontsize=7)
    fig.suptitle("monomer fronts: lattice (piston, contact 40) against the long-wave front; "
                 "solid black: lattice g_c, dashed: long-wave g_c", fontsize=10)  # fmt: skip
    fig.tight_layout()
    path = outdir / "shock_profile.png"
    fig.savefig(path, dpi=110)
    return path


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--outdir", type=Path, default=Path(__file__).parent)
    ap.add_argument("--cache", type=Path, default=None)
    ap.add_argument("--only", choices=("trimers", "all"), default="all")
    args = ap.parse_args(argv)
    stored = _load(args.cache)

    def save():
        if args.cache is not None:
            args.cache.write_text(json.dumps(stored))

    stored = trimer_far(trimer_widths(trimers(stored)))
    save()
    print(trimer_table(stored))
    print()
    print(trimer_far_table(stored))
    print()
    print(trimer_width_table(stored))
    if args.only == "trimers":
        return
    stored = scans(stored)
    save()
    stored = transitions(stored)
    save()
    print()
    print(transition_table(stored))
    print()
    print(width_table(stored))
    print(figure(stored, args.outdir))


if __name__ == "__main__":
    main()
