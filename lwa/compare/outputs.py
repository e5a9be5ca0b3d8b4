"""Writers of a sweep: CSV, Markdown, JSON and the figures."""

from __future__ import annotations

import csv
import io
import json
import math
import os

from .. import theory
from .predictions import LABELLINGS
from .results import Sweep, symmetry_table

__all__ = [
    "write_csv",
    "flat_row",
    "markdown_table",
    "write_markdown",
    "write_json",
    "write_outputs",
]


def write_csv(sw: Sweep, path=None) -> str:
    """Write the sweep's table as CSV (one row per omega); returns the text.

    Columns: ``k, omega, omega_heavy``; measured ``speed``, ``Vs_over_v0`` and
    ``peak_strain_over_v0`` (of the first run, divided by the power of its kick velocity
    that the chain's scale invariance predicts); ``fwhm_strain``,
    ``fwhm_strain_odd``, ``fwhm_strain_even``, ``fwhm_strain_profile``,
    ``fwhm_strain_snapshot``, ``fwhm_force``, ``amplitude_constant``, ``exponent``,
    ``exponent_theory``, ``beta_fit``, ``fit_rms``, ``fit_rms_mean``, ``wake``, ``split``,
    ``double_hump``, ``alternation``, ``decay_per_100``, ``settle_fwhm``, ``settle_peak``,
    ``settle_constant``, ``settled``, ``unsettled`` (the failed settling criteria, joined
    by ``+``), ``energy_drift``, ``wall_time`` (see
    :class:`~lwa.measure.pulse.PulseMeasurement`); then for each labelling (heavy, light) and
    model the model's
    ``omega, exists, beta, width, fwhm_strain, fwhm_force, amplitude_constant``, the
    relative errors ``err_fwhm_strain, err_fwhm_force, err_amplitude_constant, err_beta``
    (``(theory - measured)/measured``; empty where no solution) and ``reason``.
    """
    rows = [flat_row(r) for r in sw.rows()]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0].keys()), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow(
            {
                k: (
                    ""
                    if isinstance(v, float) and not math.isfinite(v)
                    else (f"{v:.8g}" if isinstance(v, float) else v)
                )
                for k, v in r.items()
            }
        )
    text = buf.getvalue()
    if path is not None:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    return text


#: The columns of each prediction in the flat CSV row (after the measured ones).
PREDICTION_COLUMNS = (
    "omega",
    "exists",
    "beta",
    "width",
    "fwhm_strain",
    "fwhm_force",
    "amplitude_constant",
    "err_fwhm_strain",
    "err_fwhm_force",
    "err_amplitude_constant",
    "err_beta",
    "reason",
)


def flat_row(record: dict) -> dict:
    """A JSON row (:meth:`Comparison.record`) as one flat CSV row: the measured quantities
    (``unsettled`` joined by ``+``), then ``{labelling}_{model}_{column}`` for every prediction and
    ``PREDICTION_COLUMNS`` (None as NaN).

    Examples
    --------
    >>> rec = {"omega": 0.5, "predictions": [{"model": "m1", "labelling": "heavy",
    ...        "fwhm_strain": 2.0, "err_beta": None}]}
    >>> r = flat_row(rec)
    >>> r["omega"], r["heavy_m1_fwhm_strain"], r["heavy_m1_err_beta"]
    (0.5, 2.0, nan)
    """
    out = {k: v for k, v in record.items() if k != "predictions"}
    if isinstance(out.get("unsettled"), list):
        out["unsettled"] = "+".join(out["unsettled"])
    for p in record.get("predictions", ()):
        pre = f"{p['labelling']}_{p['model']}_"
        for q in PREDICTION_COLUMNS:
            v = p.get(q)
            out[pre + q] = math.nan if v is None else v
    return out


def _pct(e) -> str:
    return "no solution" if not math.isfinite(e) else f"{100 * e:+.1f}%"


def markdown_table(sw: Sweep) -> str:
    """The Markdown summary: measured values and the error of every model/labelling."""
    lab_name = {"heavy": "m1 = heavy", "light": "m1 = light"}
    cols = [(lab, c) for lab in LABELLINGS for c in sw.models]
    lines = [
        f"## Theory versus simulation, k = {sw.k:g}",
        "",
        f"Chain: {sw.settings.get('cell', '1:1')} cell (beads of mass 1, then of mass "
        f"omega), {sw.settings.get('beads')} beads, kick velocities "
        f"{sw.settings.get('velocities')}, window contacts "
        f"{sw.settings.get('window')}. Errors are (theory - measured)/measured; "
        "'m1 = heavy' evaluates the theory at min(omega, 1/omega), 'm1 = light' at "
        "max(omega, 1/omega).",
        "",
    ]
    for title, q, mq in (
        ("FWHM of the strain (D)", "fwhm_strain", "fwhm_strain"),
        ("FWHM of the force (D)", "fwhm_force", "fwhm_force"),
        ("B / V_s^(2/(k-1))", "amplitude_constant", "amplitude_constant"),
    ):
        lines += [f"### {title}", ""]
        head = ["omega", "measured"] + [f"{c} ({lab_name[lab]})" for lab, c in cols]
        lines.append("| " + " | ".join(head) + " |")
        lines.append("|" + "---|" * len(head))
        for cmp in sw.comparisons:
            flag = "" if cmp.settled else f" (not settled: {', '.join(cmp.unsettled)})"
            if max(r.double_hump for r in cmp.runs) > 0.5:
                flag += " (2 humps)"
            cells = [f"{cmp.omega:.4g}", f"{getattr(cmp, mq):.4g}{flag}"]
            for lab, c in cols:
                tp = cmp.theory[(lab, c)]
                v = getattr(tp, q)
                e = cmp.error(q, lab, c)
                cells.append("no solution" if not math.isfinite(v) else f"{v:.4g} ({_pct(e)})")
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    lines += [
        "### Shape, exponent, settling",
        "",
        "| omega | beta fit | fit rms / B (samples; mean profile) | exponent (theory "
        f"{float(theory.amplitude_exponent(sw.k)):.4g}) | alternation | decay / 100 beads"
        " | settle FWHM | settle B | wake | split | 2 humps | FWHM (profile; snapshots) |"
        " settled |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for cmp in sw.comparisons:
        r = cmp.row()
        lines.append(
            f"| {cmp.omega:.4g} | {r['beta_fit']:.4f} | {r['fit_rms']:.1%}; "
            f"{r['fit_rms_mean']:.1%} | "
            f"{r['exponent']:.5f} | {r['alternation']:+.2%} | {r['decay_per_100']:.2%} | "
            f"{r['settle_fwhm']:.2%} | {r['settle_peak']:.2%} | {r['wake']:.2f} | "
            f"{r['split']:.1%} | {r['double_hump']:.0%} | {r['fwhm_strain_profile']:.3f}; "
            f"{r['fwhm_strain_snapshot']:.3f} | {'yes' if r['settled'] else 'NO'} |"
        )
    sym = symmetry_table(sw)
    if sym:
        lines += [
            "",
            "### Discrete omega <-> 1/omega symmetry (relative difference of the measurements)",
            "",
            "| omega | 1/omega | FWHM strain | FWHM force | B/V_s^p | beta fit |",
            "|---|---|---|---|---|---|",
        ]
        for s in sym:
            lines.append(
                f"| {s['omega']:.4g} | {s['omega_inverse']:.4g} | "
                f"{s['fwhm_strain']:+.2e} | {s['fwhm_force']:+.2e} | "
                f"{s['amplitude_constant']:+.2e} | {s['beta_fit']:+.2e} |"
            )
    return "\n".join(lines) + "\n"


def write_markdown(sw: Sweep, path=None) -> str:
    """Write :func:`markdown_table` to ``path`` (if given); returns the text."""
    text = markdown_table(sw)
    if path is not None:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    return text


def write_json(sw: Sweep, path=None, profiles: bool = False) -> str:
    """The sweep as JSON (rows with their ``predictions``, every run, the symmetry table).

    Returns the text.
    """
    text = json.dumps(sw.to_dict(profiles=profiles), indent=1)
    if path is not None:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    return text


def write_outputs(sw: Sweep, outdir, figures: bool = True) -> dict:
    """Write ``table.csv``, ``table.md``, ``sweep.json`` and (with ``figures``) the figures
    of :func:`lwa.plots.compare.save_all` into ``outdir``.

    The figures draw the theory curves :func:`lwa.plots.compare.prepare` computed while
    the sweep ran, where it was given as ``while_running`` (as ``lwa compare`` does).

    Returns ``{name: path}``.
    """
    os.makedirs(outdir, exist_ok=True)
    paths = {
        "csv": os.path.join(outdir, "table.csv"),
        "md": os.path.join(outdir, "table.md"),
        "json": os.path.join(outdir, "sweep.json"),
    }
    write_csv(sw, paths["csv"])
    write_markdown(sw, paths["md"])
    write_json(sw, paths["json"], profiles=True)
    if figures:
        paths.update(sw.plot_files(outdir))
    return paths
