"""Regenerate the figures and numbers of docs/compare.md (about 4 minutes on 2 cores).

    .venv/bin/python docs/figures/make_figures.py [outdir-for-tables]

For k = 3/2, 2, 5/2: omega = 0.05, 0.10, ..., 1 (20 values), 0.27, and 1/0.05, 1/0.1,
1/0.27, 1/0.5, 1/0.75 (the omega <-> 1/omega check); 250 beads, kick velocities 0.5, 1, 2.
Writes docs/figures/compare_*_k*.png and the full tables (table.csv, table.md,
sweep.json) under outdir/k<k>/ (default compare-docs/, not checked in).
"""

import os
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lwa import compare  # noqa: E402
from lwa.plots import compare as pc  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
OMEGAS = sorted(
    set(np.round(np.linspace(0.05, 1, 20), 6))
    | {0.27}
    | {1 / 0.05, 1 / 0.1, 1 / 0.27, 1 / 0.5, 1 / 0.75}
)


def main(outdir="compare-docs"):
    for k in (1.5, 2.0, 2.5):
        t0 = time.perf_counter()
        sw = compare.sweep(OMEGAS, k, progress=False)
        compare.write_outputs(sw, os.path.join(outdir, f"k{k:g}"), figures=True)
        tag = f"k{k:g}"
        fig = pc.plot_fwhm(sw)
        fig.ax.figure.savefig(
            os.path.join(HERE, f"compare_fwhm_{tag}.png"), dpi=110, bbox_inches="tight"
        )
        plt.close(fig.ax.figure)
        f, axs = plt.subplots(1, 2, figsize=(12, 4.4))
        pc.plot_errors(sw, axs[0], "fwhm_strain")
        pc.plot_errors(sw, axs[1], "amplitude_constant")
        f.savefig(os.path.join(HERE, f"compare_errors_{tag}.png"), dpi=100, bbox_inches="tight")
        plt.close(f)
        if k == 1.5:
            fa = pc.plot_amplitude_constant(sw)
            fa.ax.figure.savefig(
                os.path.join(HERE, f"compare_amplitude_{tag}.png"), dpi=110, bbox_inches="tight"
            )
            plt.close(fa.ax.figure)
            i = int(np.argmin(np.abs(sw.omegas - 0.27)))
            fp = pc.plot_profile(sw.comparisons[i].runs[1])
            fp.ax.figure.savefig(
                os.path.join(HERE, f"compare_profile_{tag}.png"), dpi=110, bbox_inches="tight"
            )
            plt.close(fp.ax.figure)
        print(f"k = {k:g}: {time.perf_counter() - t0:.0f} s", flush=True)


if __name__ == "__main__":
    main(*sys.argv[1:])
