"""Table and figure of docs/dissipation_experiments.md: the paper's experimental numbers
against the dissipative chain fitted once on steel:PTFE.

Usage::

    python docs/figures/dissipation_experiments.py [-o docs/figures] [--report DIR]

Without ``--report`` the experimental rows of ``lwa check`` are run here (a full-check
context: the viscoelastic and restitution fits on steel:PTFE, then every chain); with
``--report DIR`` they are read from the ``results.json`` of a full ``lwa check -o DIR``
(the same rows, not recomputed). Every number printed comes from those rows.

Writes ``dissipation_experiments.png`` (speed against chain: the paper's simulation,
``lwa`` elastic, ``lwa`` dissipative, the experiment) and prints the Markdown table.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

CHAINS = (  # (row id prefix, label)
    ("dimer11.steel_ptfe", "steel:PTFE"),
    ("dimer11.steel_bronze", "steel:bronze"),
    ("dimer11.ptfe_glass", "PTFE:glass"),
    ("trimer.sbp", "steel:bronze:PTFE"),
    ("trimer.sgn", "steel:glass:nylon"),
    ("trimer.spr", "steel:PTFE:rubber"),
)


def experiment_rows(report: str | None) -> dict:
    """``{id: row dict}`` of every experimental row (``kind == "experiment"``)."""
    if report is not None:
        payload = json.loads((Path(report) / "results.json").read_text())
        if payload.get("quick"):
            raise SystemExit(f"--report={report!r}: a quick report has no experimental rows")
        return {r["id"]: r for r in payload["rows"] if r["kind"] == "experiment"}
    from paper_checks.context import Context
    from paper_checks.registry import REGISTRY
    from paper_checks.runner import load_sections, run_checks

    load_sections()
    ids = [i for i, (c, _) in REGISTRY.items() if c.kind == "experiment"]
    return {r.id: r.to_dict() for r in run_checks(Context(quick=False), only=ids)}


def _pick(sens: dict, prefix: str):
    for k, v in sens.items():
        if k.startswith(prefix):
            return k, v
    return None, None


def table(rows: dict) -> str:
    """The Markdown table: one line per experimental row."""
    head = (
        "| row | experiment | paper simulation | lwa elastic | lwa dissipative | error | "
        "verdict | restitution (alt.) | tau band (target +-2 %) |\n"
        "|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    for rid, r in rows.items():
        s = r["sensitivity"]
        band = [v for k, v in s.items() if k.startswith("tau = ")]
        _, alt = _pick(s, "restitution")
        err = (r["computed"] - r["paper"]) / r["paper"]
        verdict = r["verdict"] + (" (the fit's target)" if "fit's target" in r["reason"] else "")
        alt_text = f"{alt:.4g}" if isinstance(alt, float) else str(alt)
        lines.append(
            f"| {rid} | {r['paper']:g} {r['unit']} | {s['paper simulation']:g} | "
            f"{s['lwa elastic']:.4g} | {r['computed']:.4g} | {err:+.1%} | {verdict} | "
            f"{alt_text} | {min(band):.4g} - {max(band):.4g} |"
        )
    return head + "\n".join(lines) + "\n"


def figure(rows: dict, path: Path) -> None:
    """Speed against chain, log scale: paper simulation, lwa elastic, dissipative, experiment."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.2))
    x = range(len(CHAINS))
    get = [rows[f"{p}.speed_exp"] for p, _ in CHAINS]
    series = (
        ("paper simulation", [r["sensitivity"]["paper simulation"] for r in get], "s", "C0"),
        ("lwa elastic", [r["sensitivity"]["lwa elastic"] for r in get], "o", "C1"),
        ("lwa viscoelastic, tau fitted on steel:PTFE", [r["computed"] for r in get], "D", "C3"),
        ("experiment", [r["paper"] for r in get], "*", "k"),
    )
    for label, ys, m, c in series:
        ax.plot(
            x, ys, m, color=c, label=label, ms=9 if m == "*" else 6, mfc="none" if m != "*" else c
        )
    for i, r in enumerate(get):
        band = [v for k, v in r["sensitivity"].items() if k.startswith("tau = ")]
        ax.vlines(i, min(band), max(band), color="C3", lw=1)
    ax.set_yscale("log")
    ax.set_xticks(list(x), [lab for _, lab in CHAINS], rotation=20)
    ax.set_ylabel("speed at the sensors (m/s)")
    ax.set_title("fit chain: steel:PTFE (left); the bar spans tau for 127.8 m/s +-2 %", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def ptfe_modulus_sensitivity() -> str:
    """The elastic fit chain with PTFE at 0.6 GPa (the dashed curve of Fig. compare(a)), a
    sensitivity of the remainder, not a fit: speed and FWHM at sensors 13/24."""
    import warnings
    from dataclasses import replace

    from lwa.chain import MATERIALS, hertz_chain, simulate
    from lwa.measure.sensors import summarize

    out = []
    for e in (MATERIALS["ptfe"].youngs_modulus, 0.6e9):
        ptfe = replace(MATERIALS["ptfe"], youngs_modulus=e)
        chain = hertz_chain([MATERIALS["steel"], ptfe], "1:1", 38, striker="steel")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            s = summarize(simulate(chain, 1.37, progress=False), [13, 24])
        out.append(
            f"| {e / 1e9:g} GPa | {s.speed_m_per_s:.4g} m/s | {s.fwhm_beads_mean:.3g} beads |"
        )
    head = "| PTFE modulus (elastic steel:PTFE 1:1) | speed 13/24 | FWHM |\n|---|---|---|\n"
    return head + "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", default=str(Path(__file__).parent))
    ap.add_argument("--report", default=None, help="folder of a full `lwa check -o DIR`")
    args = ap.parse_args(argv)
    rows = experiment_rows(args.report)
    fit = next(iter(rows.values()))["evidence"]
    print(fit.split("; elastic")[0].removeprefix("the fit's target; "))
    print()
    print(table(rows))
    print(ptfe_modulus_sensitivity())
    figure(rows, Path(args.output) / "dissipation_experiments.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
