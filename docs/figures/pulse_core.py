"""The first-order core theory (lwa.exact.pulse_core) against the chain's settled rows.

Prints the markdown table of docs/pulse_models.md's section "First order about the
nearest exact wave" from the chain's numbers in pulse_models_chain.json (the sweep of
docs/figures/pulse_models.py). Run: ``python docs/figures/pulse_core.py`` (~1 min).
"""

import json
import time
from pathlib import Path

from lwa.exact.pulse_core import core_response, first_order_pulse

CHAIN = Path(__file__).with_name("pulse_models_chain.json")


def _pct(x):
    return f"{100 * x:+.1f} %"


def main():
    data = json.loads(CHAIN.read_text(encoding="utf-8"))
    lines = [
        "| k | omega | chain FWHM (D) | chain B/V_s^p | target | anchor (d) | exact wave of "
        "the anchor | first order | first order, profile | other anchor: exact / first "
        "order |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    met = {}
    costs = []
    for key, rows in data.items():
        k = float(key)
        n = [0, 0, 0, 0]
        for r in rows:
            if not r["settled"]:
                continue
            t0 = time.time()
            p = first_order_pulse(k, r["omega"])
            costs.append(time.time() - t0)
            cf, ca = r["fwhm_strain"], r["amplitude_constant"]
            exact_row = abs(p.d) < 2e-5 * p.anchor
            tol = (0.01, 0.01) if exact_row else (0.05, 0.03)

            def mark(e, tol=tol):
                return "✓" if abs(e[0]) <= tol[0] and abs(e[1]) <= tol[1] else "✗"

            def pair(f, a, cf=cf, ca=ca):
                return (f / cf - 1, a / ca - 1)

            a = core_response(k, p.anchor)
            ex = pair(a.fwhm_strain, a.amplitude_constant)
            fo = pair(p.fwhm_strain, p.amplitude_constant)
            prof = pair(*profile_measures(k, a, p.d))
            n[0] += 1
            n[1] += mark(ex) == "✓"
            n[2] += mark(fo) == "✓"
            n[3] += mark(prof) == "✓"
            other = "–"
            if p.other is not None:
                o = core_response(k, p.other)
                d = p.epsilon - p.other
                oe = pair(o.fwhm_strain, o.amplitude_constant)
                of = pair(o.fwhm_strain + d * o.dfwhm, o.amplitude_constant + d * o.damplitude)
                other = (
                    f"{p.other:.6g}: {_pct(oe[0])} / {_pct(oe[1])}; {_pct(of[0])} / {_pct(of[1])}"
                )
            lines.append(
                f"| {k:g} | {r['omega']:g} | {cf:.4f} | {ca:.4f} | "
                f"{'1% / 1%' if exact_row else '5% / 3%'} | {p.anchor:.6g} ({p.d:+.4f}) | "
                f"{_pct(ex[0])} / {_pct(ex[1])} {mark(ex)} | {_pct(fo[0])} / {_pct(fo[1])} "
                f"{mark(fo)} | {_pct(prof[0])} / {_pct(prof[1])} {mark(prof)} | {other} |"
            )
        met[k] = n
    print("\n".join(lines))
    print()
    for k, n in met.items():
        print(
            f"k = {k:g}: {n[0]} target rows; exact wave of the anchor {n[1]}, first order {n[2]}, "
            f"first-order profile {n[3]}"
        )
    print(f"cost per omega (first call per anchor included): max {max(costs):.2f} s")
    for k in (1.5, 2.0, 2.5):
        for e in sorted({first_order_pulse(k, r["omega"]).anchor for r in data[str(k)]}):
            c = core_response(k, e)
            print(
                f"k={k:g} anchor {e:.7f}: FWHM {c.fwhm_strain:.4f} dFWHM/deps {c.dfwhm:+.3f} "
                f"(kinds {c.dfwhm_kinds[0]:+.3f}, {c.dfwhm_kinds[1]:+.3f}) B/V_s^p "
                f"{c.amplitude_constant:.4f} d/deps {c.damplitude:+.3f} tail slope "
                f"{c.tail_slope:+.4f}"
            )


def profile_measures(k, a, d):
    """FWHM (kind mean) and B/V_s^p of the profile ``s + d w`` itself."""
    import numpy as np

    from lwa.exact import pulse_core as pc

    ext, m, pad, n = pc._grid()
    eps = a.epsilon + d
    F, B = [], []
    for s, w in (
        (pc._anchor_profiles(k, a.epsilon, ext), a.w_a),
        (pc._anchor_profiles(k, a.epsilon, -ext), a.w_b),
    ):
        b, f = pc._measures(k, eps, a.xi, s[pad : pad + n] + d * w)
        F.append(f)
        B.append(b)
    return float(np.mean(F)), float(np.mean(B)) * (2 * k / (1 + eps)) ** (1 / (k - 1))


if __name__ == "__main__":
    main()
