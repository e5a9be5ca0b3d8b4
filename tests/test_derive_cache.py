"""derive() on disk: a second process reads what the first derived, and nothing else."""

import os
import pickle
import subprocess
import sys


def _run(code, cache_dir):
    env = dict(os.environ, LWA_CACHE_DIR=str(cache_dir))
    env.pop("LWA_NO_CACHE", None)
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300
    )
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_derive_round_trips_through_the_disk_cache(tmp_path):
    code = (
        "from lwa import derive\nd = derive('5/2', 5, 'sum')\n"
        "print(repr((d.b, d.G, d.H, d.I, d.beta_omega, d.residuals)))"
    )
    first = _run(code, tmp_path)
    files = list(tmp_path.glob("*.pickle"))
    assert len(files) == 1
    second = _run(code, tmp_path)
    assert first == second
    # the entry is what derive returned, and its ring is rebuilt on use
    d = pickle.loads(files[0].read_bytes())
    assert str(d.consistency.algebra.r(2)) == "r2" and d.closure == "sum" and d.order == 5
    # a corrupt entry is ignored and derived again
    files[0].write_bytes(b"not a pickle")
    assert _run(code, tmp_path) == first
