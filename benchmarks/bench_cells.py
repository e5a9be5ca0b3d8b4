"""Speed of the cell engine (lwa.symbolic.cell.derive_cell), cold and from the disk cache.

Usage::

    python benchmarks/bench_cells.py [--json out.json]

Every case runs in a fresh interpreter (SymPy imported before the clock starts) and
reports wall and CPU seconds; the baseline, measured in the same run, is the dimer
engine ``derive("k", 4, "m1")``. "disk" rows run a second interpreter on a warm disk
cache (a temporary LWA_CACHE_DIR). Order 4, closure bead1 (then sum from memory).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile

CASES = {
    "baseline derive(k) dimer": "from lwa.symbolic import derive; derive('k', 4, 'm1')",
    "N=2 symbolic masses, symbolic k": "C.derive_cell(C.cell_symbols(2)[0], k='k')",
    "N=2 symbolic masses, k=3/2": "C.derive_cell(C.cell_symbols(2)[0], k='3/2')",
    "N=3 symbolic masses, symbolic k": "C.derive_cell(C.cell_symbols(3)[0], k='k')",
    "N=3 symbolic masses, k=3/2": "C.derive_cell(C.cell_symbols(3)[0], k='3/2')",
    "N=3 numeric masses, symbolic k": "C.derive_cell([1, 0.5, 0.2], k='k')",
    "N=3 numeric masses, k=3/2": "C.derive_cell([1, 0.5, 0.2], k='3/2')",
}

RUNNER = """
import sys, time, sympy
from lwa.symbolic import cell as C
w0, c0 = time.perf_counter(), time.process_time()
{stmt}
print(time.perf_counter() - w0, time.process_time() - c0)
"""


def run(stmt: str, env) -> tuple[float, float]:
    out = subprocess.run(
        [sys.executable, "-c", RUNNER.format(stmt=stmt)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    wall, cpu = (float(x) for x in out.stdout.split()[-2:])
    return wall, cpu


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        cold = dict(os.environ, LWA_NO_CACHE="1")
        warm = dict(os.environ, LWA_CACHE_DIR=cache)
        warm.pop("LWA_NO_CACHE", None)
        base = None
        for name, stmt in CASES.items():
            wall, cpu = run(stmt, cold)
            base = cpu if base is None else base
            row = {"case": name, "wall_s": wall, "cpu_s": cpu, "cpu_ratio": cpu / base}
            if name.startswith("N="):
                run(stmt, warm)  # fill the cache
                row["disk_wall_s"], row["disk_cpu_s"] = run(stmt, warm)
            rows.append(row)
            print(
                f"{name:36s} wall {wall:6.2f} s  cpu {cpu:6.2f} s  x{cpu / base:5.2f}"
                + (f"   disk cache: cpu {row['disk_cpu_s']:.3f} s" if "disk_cpu_s" in row else "")
            )
    info = {"machine": platform.platform(), "load": os.getloadavg(), "rows": rows}
    print(f"load average {os.getloadavg()}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(info, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
