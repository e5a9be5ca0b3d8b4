"""The seeded chain's excess over the first order, and how it scales with d.

Usage::

    python docs/figures/radiation_excess.py [--recompute]

For the 1:1 dimer (light/heavy ``eps``) at ``eps = eps_n + d`` the tangent chain (A,
:func:`lwa.exact.radiation.tail_response`; about the monomer
:func:`lwa.exact.radiation_monomer.monomer_tail_response`) gives
``-ln(1 - decay_per_100) = C_n d^2``. S, the chain seeded with the exact wave
(:func:`lwa.exact.radiation.radiation_rate` with ``method="seeded"``), gives the chain's
own ``L(d) = -ln(1 - S)``. The excess is ``X(d) = L(d) - C_n d^2``.

Hypothesis (stated before the measurement): ``X`` scales as ``|d|^(k+1)``, the energy of
one contact at an overlap proportional to ``d`` (slope 2.5, 3, 3.5 at k = 3/2, 2, 5/2).

Measured at ``|d|`` = 0.0005 ... 0.05 (geometric, 13 points; about the monomer on to
0.108) about (a) eps_1 (both signs of d) and (b) the monomer (``eps = 1 - |d|``, the only
sign) at k = 3/2, 2, 5/2. Every point is run at the registered step
:data:`lwa.exact.radiation.SEEDED_DT` = 0.005 and at half of it and ``L`` extrapolated
(Richardson: S is second order in the step); its error is the residual step error (a
third of the two steps' difference) plus half the relative difference of the tail
window's two halves times ``L``; a point whose ``|X|`` is at most 3 errors is dropped.
S's own first order: ``L / d^2`` at ``|d| = 1e-6, 1e-5`` against ``C_n``. The seed of
every point is checked to be the anchor (the rule of ``radiation_rate``). ``plateaus``
reads S's final state at tiny d (the energy per cell between the rattling light beads'
collisions against the tangent chain's ``e_2 d^2``).

Local slopes are those of ``ln |X|`` against ``ln |d|`` between neighbouring kept
points, from the largest ``|d|`` down to the first kept point where X changes sign; the
fitted slope is the least-squares line through them, its spread their range. About eps_1
also the even and odd parts ``(X(d) +- X(-d)) / 2``. The values of S are cached in
``radiation_excess.json`` next to this script (``--recompute`` recomputes them,
``--extend`` adds the missing ones: ~4 min on a loaded 2-core machine). Prints the
Markdown tables of docs/pulse_models.md, "The excess over the first order: its scaling
with d" (the slope table is checked against the docs by tests/exact/test_radiation.py).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

KS = (1.5, 2.0, 2.5)
#: |d| on the geometric grid 0.0005 ... 0.05 (13 points, 6 per decade).
D = tuple(float(f"{0.0005 * 10 ** (i / 6):.3g}") for i in range(13))
#: About the monomer the grid goes on to 0.1 (omega = 0.9).
D_MONOMER = D + tuple(float(f"{0.0005 * 10 ** (i / 6):.3g}") for i in (13, 14))
#: |d| of S's own first-order check.
D_TINY = (1e-6, 1e-5)
#: A point is kept where |X| exceeds this many times the step error of L.
KEEP = 3.0
HERE = Path(__file__).resolve().parent
CACHE = HERE / "radiation_excess.json"


def _seed_wave(k, seed):
    from lwa.exact.dimer import dimer_wave
    from lwa.exact.monomer import monomer_wave

    w = monomer_wave(k, convergence=False) if seed == 1.0 else dimer_wave(k, seed)
    return np.asarray(w.xi, float), np.asarray(w.strain, float)


def _point(k, seed, eps):
    """S at ``eps`` seeded from ``seed``: ``L`` at the registered step and at half of it,
    the tail window's two halves' ratio, and the seed the rule picks."""
    from lwa.exact import radiation as rad

    r = rad.radiation_rate(k, eps, method="seeded")
    x, s = _seed_wave(k, seed)
    e, E, _ = rad._seeded_chain(k, seed, eps, x, s, dt=rad.SEEDED_DT / 2)
    s_full = rad.seeded_radiation(k, eps, seed, 0 if seed == 1.0 else 1)
    return dict(
        eps=eps,
        rule_seed=r.seed,
        L=-math.log1p(-s_full.decay_per_100),
        L_half_step=50.0 * e / ((k + 1) * E),
        halves=s_full.halves[1] / s_full.halves[0],
    )


def compute(old=None) -> dict:
    """``{k: {"eps_1", "C_1", "C_0", "eps1": {d: point}, "monomer": {d: point}}}``; the
    points already in ``old`` are kept."""
    from lwa.exact import radiation as rad
    from lwa.exact.radiation_monomer import monomer_tail_response

    out = {}
    for k in KS:
        t = rad.antiresonance_tails(k)[0]
        c0 = monomer_tail_response(k).coefficient
        prev = (old or {}).get(repr(k), {})
        row = dict(eps_1=t.epsilon, C_1=t.coefficient, C_0=c0, eps1={}, monomer={})
        for d in tuple(s * d for d in D_TINY + D for s in (-1, 1)):
            got = prev.get("eps1", {}).get(repr(d))
            row["eps1"][repr(d)] = got or _point(k, t.epsilon, t.epsilon + d)
        for d in D_TINY + D_MONOMER:
            got = prev.get("monomer", {}).get(repr(-d))
            row["monomer"][repr(-d)] = got or _point(k, 1.0, 1.0 - d)
        out[repr(k)] = row
        print(f"k = {k}: done", flush=True)
    return out


def load(recompute=False, extend=False) -> dict:
    """The cached points (computed, and cached, if absent or ``recompute``; the missing
    ones added if ``extend``)."""
    old = json.loads(CACHE.read_text()) if CACHE.exists() else None
    if recompute or extend or old is None:
        data = compute(None if recompute else old)
        CACHE.write_text(json.dumps(data, indent=1) + "\n")
        return data
    return old


def _fit(ad, x):
    """Least-squares slope of ln|x| on ln|d|, and the range of the local slopes (between
    neighbouring kept points)."""
    la, lx = np.log(ad), np.log(np.abs(x))
    local = np.diff(lx) / np.diff(la)
    return float(np.polyfit(la, lx, 1)[0]), (float(local.min()), float(local.max()))


def _L(p):
    """``L`` extrapolated in the step (Richardson, second order) and its error: the
    residual step error (a third of the two steps' difference) plus the tail window's
    non-uniformity (half the relative difference of its two halves, times ``L``)."""
    L = (4.0 * p["L_half_step"] - p["L"]) / 3.0
    return L, abs(p["L"] - p["L_half_step"]) / 3.0 + 0.5 * abs(p["halves"] - 1.0) * abs(L)


def first_order(row, anchor):
    """S's own ``L / d^2`` at the tiny ``|d|`` (mean over them, half their range), and the
    values themselves ``{d: L/d^2}``."""
    v = {
        float(d): _L(p)[0] / float(d) ** 2
        for d, p in row[anchor].items()
        if abs(float(d)) < 2 * D_TINY[-1]
    }
    a = np.array(list(v.values()))
    return float(a.mean()), float(np.ptp(a) / 2), v


def series(row, anchor, sign, c):
    """``|d|``, ``L``, ``X = L - c d^2`` and the error of L on the grid, one sign of d
    (small |d| first)."""
    pts = sorted(
        (
            (float(d), p)
            for d, p in row[anchor].items()
            if np.sign(float(d)) == sign and abs(float(d)) > 2 * D_TINY[-1]
        ),
        key=lambda q: abs(q[0]),
    )
    ad = np.array([abs(d) for d, _ in pts])
    L, err = np.array([_L(p) for _, p in pts]).T
    return ad, L, L - c * ad**2, err


def _run(X, keep):
    """Indices of the kept points from the largest |d| down to the first kept point where
    X changes sign (dropped points are skipped, not a break)."""
    idx = []
    for i in range(X.size - 1, -1, -1):
        if not keep[i]:
            continue
        if idx and np.sign(X[i]) != np.sign(X[idx[-1]]):
            break
        idx.append(i)
    return np.array(idx[::-1], int)


def parts(row, anchor, c, c_err):
    """``(name, |d|, L, X, error of X)`` per sign of d, and about eps_1 the even and odd
    parts ``(X(d) +- X(-d)) / 2`` (the first order's uncertainty ``c_err d^2`` counted
    in X's error, not in the odd part's)."""
    out = []
    signs = (1, -1) if anchor == "eps1" else (-1,)
    for sgn in signs:
        ad, L, X, err = series(row, anchor, sgn, c)
        out.append(("d > 0" if sgn > 0 else "d < 0", ad, L, X, err + c_err * ad**2))
    if anchor == "eps1":
        (_, ad, Lp, Xp, ep), (_, _, Lm, Xm, em) = out
        e2 = np.maximum(ep, em)
        out.append(("even", ad, 0.5 * (Lp + Lm), 0.5 * (Xp + Xm), e2))
        out.append(("odd", ad, 0.5 * (Lp - Lm), 0.5 * (Xp - Xm), e2 - c_err * ad**2))
    return out


def verdict(k, fit, local):
    """The stated rule: ``k+1`` if the fit is within 0.2 of k+1 and every local slope
    within 0.5 of it; "no power law" if the local slopes span more than 1; else the
    nearest of k+1, 3 and 2k (each within 0.2) or a miss."""
    if abs(fit - (k + 1)) <= 0.2 and max(abs(local[0] - k - 1), abs(local[1] - k - 1)) <= 0.5:
        return "k+1 ✓"
    if local[1] - local[0] > 1.0:
        return "✗ (no power law)"
    for name, p in (("3", 3.0), ("2k", 2 * k)):
        if abs(fit - p) <= 0.2 and max(abs(local[0] - p), abs(local[1] - p)) <= 0.5:
            return f"✗ ({name})"
    return "✗"


def slope_rows(data, own=False):
    """Rows (k, anchor, part, kept |d| range, points, X's sign, fit, local range, slope
    of L, verdict); ``own``: X relative to S's own first order instead of C_n."""
    rows = []
    for k in KS:
        row = data[repr(k)]
        for anchor in ("eps1", "monomer"):
            c = row["C_1"] if anchor == "eps1" else row["C_0"]
            c_err = 0.0
            if own:
                if anchor == "monomer":
                    continue
                c, c_err, _ = first_order(row, anchor)
            for name, ad, L, X, err in parts(row, anchor, c, c_err):
                idx = _run(X, np.abs(X) > KEEP * err)
                if idx.size < 3:
                    rows.append((k, anchor, name, None, idx.size, 0, math.nan, None, math.nan, "–"))
                    continue
                fx, loc = _fit(ad[idx], X[idx])
                fl, _ = _fit(ad[idx], L[idx])
                rng = (ad[idx[0]], ad[idx[-1]])
                sign = int(np.sign(X[idx[0]]))
                rows.append(
                    (k, anchor, name, rng, idx.size, sign, fx, loc, fl, verdict(k, fx, loc))
                )
    return rows


def _frac(k):
    return {1.5: "3/2", 2.0: "2", 2.5: "5/2"}[k]


def _anchor(a):
    return "eps_1" if a == "eps1" else "monomer"


def slope_table(rows) -> list[str]:
    """The Markdown lines of the slope table (docs/pulse_models.md) of ``slope_rows``."""
    out = [
        "| k | anchor | part | \\|d\\| kept (points) | sign of X | slope of X | local slopes |"
        " slope of L | k+1 | verdict |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for k, anchor, name, rng, n, sign, fx, loc, fl, v in rows:
        head = f"| {_frac(k)} | {_anchor(anchor)} | {name} |"
        if rng is None:
            out.append(f"{head} – ({n}: X below S's error) | | | | | {k + 1:g} | – |")
            continue
        out.append(
            f"{head} {rng[0]:.3g}–{rng[1]:.3g} ({n}) | {'+' if sign > 0 else '−'} | {fx:.2f} |"
            f" {loc[0]:.2f} … {loc[1]:.2f} | {fl:.2f} | {k + 1:g} | {v} |"
        )
    return out


def _slope_table(rows):
    print("\n".join(slope_table(rows)))


def print_tables(data):
    print("S's own first order: L/d^2 (L = -ln(1 - S), extrapolated in the step) at tiny d\n")
    print("| k | anchor | C_n (A) | S: L/d² at d = −1e-6, +1e-6, −1e-5, +1e-5 | mean/C_n − 1 |")
    print("|---|---|---|---|---|")
    for k in KS:
        row = data[repr(k)]
        for anchor, c in (("eps1", row["C_1"]), ("monomer", row["C_0"])):
            m, _, v = first_order(row, anchor)
            vals = ", ".join(f"{v[d]:.5g}" if d in v else "–" for d in (-1e-6, 1e-6, -1e-5, 1e-5))
            print(f"| {_frac(k)} | {_anchor(anchor)} | {c:.5g} | {vals} | {m / c - 1:+.3f} |")
    print("\nX = L - C_n d^2 per point (* : |X| <= 3 x its error, dropped)\n")
    for k in KS:
        row = data[repr(k)]
        for anchor in ("eps1", "monomer"):
            c = row["C_1"] if anchor == "eps1" else row["C_0"]
            for name, ad, _lv, X, err in parts(row, anchor, c, 0.0):
                cells = [
                    f"{a:.3g}: {x:.3g}{'*' if abs(x) <= KEEP * e else ''}"
                    for a, x, e in zip(ad, X, err, strict=True)
                ]
                print(f"k = {_frac(k)}, {_anchor(anchor)}, {name}: " + ", ".join(cells))
    print("\nSlopes of ln|X| against ln|d|, X = L - C_n d^2 (C_n: A's, the tangent chain's)\n")
    _slope_table(slope_rows(data))
    print(
        "\nThe same with X = L - C_S d^2 (C_S: S's own L/d^2 at tiny d; its half range"
        " counted in X's error)\n"
    )
    _slope_table(slope_rows(data, own=True))


def plateaus(k=1.5, ds=(1e-6, -1e-6, 1e-5, -1e-5, 1e-4, -1e-4)):
    """The tail S leaves per cell at tiny d about eps_1 (the median of cells 10..44, the
    energy between the rattling light beads' collisions) over the tangent chain's
    ``e_2 d^2``, and the range of the light beads' velocities over ``d`` (~3 s; at the
    registered step, not extrapolated: 0.4 % and 1 % low at k = 2 and 5/2)."""
    from lwa.exact import radiation as rad

    t = rad.antiresonance_tails(k)[0]
    x, s = _seed_wave(k, t.epsilon)
    print(
        f"\nk = {_frac(k)} about eps_1: S's tail against the tangent chain's "
        f"(e_2 = {t.tail_energy:.5g}, v_L = {t.v_light:.4g})\n"
    )
    print("| d | window e / (e_2 d²) | median cell / (e_2 d²) | light beads' V / d |")
    print("|---|---|---|---|")
    for d in ds:
        e, _, _, st = rad._seeded_chain(k, t.epsilon, t.epsilon + d, x, s, cells=True)
        med = np.median(st["cell_energy"][10:45]) / d**2
        v = st["V"][21:90:2] / d
        print(
            f"| {d:+.0e} | {e / d**2 / t.tail_energy:.4f} | {med / t.tail_energy:.4f} |"
            f" {v.min():.3f} … {v.max():.3f} |"
        )


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--recompute", action="store_true", help="recompute S (~3-4 min)")
    p.add_argument("--extend", action="store_true", help="compute the points not cached")
    args = p.parse_args(argv)
    print_tables(load(args.recompute, args.extend))
    for k in KS:
        plateaus(k)


if __name__ == "__main__":
    main()
