"""The read-outs of the tail's overlap (docs/pulse_models.md, "The tail's overlap").

Usage::

    python docs/figures/overlap_readout.py [-o docs]

On the rows of the radiation table (``rows_of`` of docs/figures/radiation.py: the chain's
``decay_per_100`` at k = 3/2, 2, 5/2), the ``core`` model's decay
(:func:`lwa.exact.pulse_core.core_decay`) with the overlap read at other cut-offs of the
rear edge and at the crossover (going back from the peak, the first grid point where the
anchor's strain is at most ``|d w_c|``), counted against the radiation target (within
30 % where the chain loses 0.5-30 % per 100 beads, <= 0.2 % at the anchors); and, about
eps_1 at k = 2 and 5/2 (|d| <= 0.07), the core's decay with the whole excess of the
second order (A2, :func:`lwa.exact.radiation.second_order_tail`) over ``C_1 d^2`` added
to its exponent. Rewrites the block of docs/pulse_models.md between the ``overlap``
markers (the cached tangent chains and second orders make it a few seconds).
"""

from __future__ import annotations

import argparse
import importlib.util
import math
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
CUTS = (1e-2, 3e-3, 1e-3, 3e-4, 1e-4)
KS = (1.5, 2.0, 2.5)
BAND, TOLERANCE, AT_ANCHOR = (0.005, 0.30), 0.30, 0.002
#: |d| about eps_1 of the second-order rows.
NEAR = 0.07


def _radiation_script():
    spec = importlib.util.spec_from_file_location("radiation_doc", HERE / "radiation.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _anchor(k, eps):
    from lwa.exact.pulse_core import first_order_pulse

    p = first_order_pulse(k, eps)
    return p.anchor, p.d


def _exponent(k, eps_n, d, wa, wb):
    """``C_n d^2`` plus the overlap term with the rear values ``wa, wb``."""
    from dataclasses import replace

    from lwa.exact.pulse_core import core_coefficients, overlap_exponent, tail_coefficient

    c = replace(core_coefficients(k, eps_n), rear_w_a=wa, rear_w_b=wb)
    return tail_coefficient(k, eps_n) * d * d + overlap_exponent(c, d)


def _crossover(k, eps_n, d):
    """``(w_a, w_b)`` at the crossover of each kind of contact."""
    from lwa.exact import pulse_core as pc

    xi, kinds = pc._rear_profiles(k, eps_n)
    out = []
    for s, w in kinds:
        i = int(np.argmax(np.where(np.abs(xi) <= pc.CORE, s, -np.inf)))
        j = i
        while j > 0 and s[j] > abs(d * w[j]):
            j -= 1
        out.append(float(w[j]))
    return tuple(out)


def _verdict(pred, chain, anchor):
    if anchor:
        return pred <= AT_ANCHOR
    if not BAND[0] <= chain <= BAND[1]:
        return None
    return abs(pred / chain - 1) <= TOLERANCE


def counts(rows_of) -> str:
    """The table of target rows met per read-out."""
    from lwa.exact.pulse_core import _rear_values

    head = [f"{c:g}" + (" (registered)" if c == 1e-3 else "") for c in CUTS]
    lines = [
        "| k | target rows | " + " | ".join(f"rear edge {h}" for h in head) + " | crossover |",
        "|---|---|" + "---|" * (len(CUTS) + 1),
    ]
    for k in KS:
        met = [0] * (len(CUTS) + 1)
        n = 0
        for r in rows_of(k):
            w = r["omega"]
            eps = min(w, 1.0 / w)
            eps_n, d = _anchor(k, eps)
            at = abs(d) < 1e-5
            reads = [_rear_values(k, eps_n, c) for c in CUTS] + [_crossover(k, eps_n, d)]
            preds = [0.0 if at else -math.expm1(-_exponent(k, eps_n, d, *ab)) for ab in reads]
            ok = [_verdict(p, r["decay_per_100"], at) for p in preds]
            if ok[0] is None:
                continue
            n += 1
            met = [a + bool(b) for a, b in zip(met, ok)]
        lines.append(f"| {k:g} | {n} | " + " | ".join(str(v) for v in met) + " |")
    return "\n".join(lines)


def second_order_rows(rows_of) -> str:
    """About eps_1 of k = 2 and 5/2: the chain, the core, the core with A2's excess."""
    from lwa.exact.pulse_core import core_coefficients
    from lwa.exact.radiation import antiresonance_tails, second_order_tail

    lines = [
        "| k | omega | d | chain decay / 100 | core | error | core + A2's excess | error |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for k in (2.0, 2.5):
        t = antiresonance_tails(k)[0]
        s = second_order_tail(k, t.epsilon, t.n)
        c = core_coefficients(k, t.epsilon)
        for r in sorted(rows_of(k), key=lambda r: r["omega"]):
            eps = min(r["omega"], 1.0 / r["omega"])
            d = eps - t.epsilon
            if not 1e-5 < abs(d) <= NEAR:
                continue
            x_core = _exponent(k, t.epsilon, d, c.rear_w_a, c.rear_w_b)
            x_a2 = -math.log1p(-s.decay_per_100(eps)) - t.coefficient * d * d
            p1, p2 = -math.expm1(-x_core), -math.expm1(-(x_core + x_a2))
            ch = r["decay_per_100"]
            lines.append(
                f"| {k:g} | {r['omega']:.6g} | {d:+.4f} | {100 * ch:.3g} % | {100 * p1:.3g} % | "
                f"{100 * (p1 / ch - 1):+.0f} % | {100 * p2:.3g} % | {100 * (p2 / ch - 1):+.0f} % |"
            )
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-o", "--output", default=str(HERE.parent), help="docs folder")
    args = ap.parse_args(argv)
    rows_of = _radiation_script().rows_of
    text = (
        "Target rows met (the rows of the radiation table below, anchors included):\n\n"
        + counts(rows_of)
        + "\n\nAbout eps_1 (|d| ≤ 0.07; the chain's rows of the radiation table):\n\n"
        + second_order_rows(rows_of)
    )
    _radiation_script().rewrite_block(Path(args.output) / "pulse_models.md", "overlap", text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
