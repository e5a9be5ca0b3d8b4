"""lwa.distributed: a sweep on a dask cluster gives the same numbers as on this machine.

A run is deterministic (fixed-step integrator, no random input), so the results must be
identical, not merely close: every float of every measurement is compared with ``==``
(NaN equal to NaN). Only the sweep's bookkeeping (``settings["workers"]``, wall times)
may differ.
"""

from __future__ import annotations

import dataclasses
import json
import math
import sys
from concurrent.futures import Executor

import numpy as np
import pytest

from lwa import compare
from lwa.distributed import DaskExecutor, executor

# a small sweep: three ratios (one unsettled, near 0.5), one velocity, the shortest chain
# the measurement accepts
OMEGAS = [0.27, 0.5, 1.0]
KW = dict(velocities=(1.0,), beads=140, progress=False)
# bookkeeping that records where and how long a run went, not what it measured
_WHERE = {"wall_time", "wall_time_s", "workers"}


def _differences(a, b, path="sweep") -> list[str]:
    """Every place where two results differ (exact comparison, NaN == NaN)."""
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        if type(a) is not type(b):
            return [f"{path}: {type(a).__name__} != {type(b).__name__}"]
        out = []
        for f in dataclasses.fields(a):
            if f.name not in _WHERE:
                out += _differences(getattr(a, f.name), getattr(b, f.name), f"{path}.{f.name}")
        return out
    if isinstance(a, dict):
        if set(a) != set(b):
            return [f"{path}: keys {sorted(map(str, a))} != {sorted(map(str, b))}"]
        out = []
        for key in a:
            if key not in _WHERE:
                out += _differences(a[key], b[key], f"{path}[{key!r}]")
        return out
    if isinstance(a, (list, tuple)):
        if len(a) != len(b):
            return [f"{path}: length {len(a)} != {len(b)}"]
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += _differences(x, y, f"{path}[{i}]")
        return out
    if isinstance(a, np.ndarray):
        same = (
            isinstance(b, np.ndarray)
            and a.shape == b.shape
            and a.dtype == b.dtype
            and np.array_equal(a, b, equal_nan=a.dtype.kind in "fc")
        )
        return [] if same else [f"{path}: arrays differ"]
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return []
    return [] if (type(a) is type(b) and a == b) else [f"{path}: {a!r} != {b!r}"]


def test_differences_sees_a_changed_number():
    # the comparison used below must be able to fail
    a = {"x": [1.0, np.array([1.0, np.nan])], "wall_time": 1.0}
    assert _differences(a, {"x": [1.0, np.array([1.0, np.nan])], "wall_time": 2.0}) == []
    assert _differences(a, {"x": [1.0, np.array([1.0, 2.0])], "wall_time": 1.0})
    assert _differences(a, {"x": [1.0 + 1e-16 * 2, np.array([1.0, np.nan])], "wall_time": 1.0})


@pytest.mark.parametrize("scheduler", ["localhost:8786", "tcp://", "", "cluster", 3, None])
def test_bad_scheduler_is_a_value_error(scheduler):
    with pytest.raises(ValueError, match=r"scheduler=.* is not allowed"):
        executor(scheduler)


@pytest.mark.parametrize("n", [0, -1, 1.5, True, "2"])
def test_bad_n_workers(n):
    with pytest.raises(ValueError, match=r"n_workers=.* is not allowed"):
        executor("local", n_workers=n)


def test_local_cluster_options_with_an_address():
    with pytest.raises(ValueError, match="n_workers only apply to scheduler='local'"):
        executor("tcp://127.0.0.1:1", n_workers=2)


def test_missing_dask_names_the_parameter_and_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    with pytest.raises(ImportError, match=r"executor\(scheduler='local'\) needs dask.distributed"):
        executor("local", n_workers=1)
    with pytest.raises(ImportError, match=r"lwa\[distributed\]"):
        executor("tcp://127.0.0.1:8786")


@pytest.mark.slow
def test_sweep_on_a_local_cluster_is_identical_to_the_local_executor():
    """Two worker processes (about 20 s on 2 cores, mostly the workers' start-up)."""
    pytest.importorskip("distributed", reason="dask.distributed (the distributed extra) is missing")
    serial = compare.sweep(OMEGAS, 1.5, workers=1, **KW)
    pool = compare.sweep(OMEGAS, 1.5, workers=2, **KW)  # the default ProcessPoolExecutor
    assert _differences(serial, pool) == []
    with executor("local", n_workers=2, processes=True) as ex:
        assert isinstance(ex, Executor) and isinstance(ex, DaskExecutor)
        assert ex.cluster is not None and ex.n_workers == 2
        on_dask = compare.sweep(OMEGAS, 1.5, executor=ex, **KW)
        # the Client itself works too (dask futures, collected in order)
        on_client = compare.sweep(OMEGAS, 1.5, executor=ex.client, **KW)
        # an executor on the same, still running cluster, reached by its address
        with executor(ex.scheduler) as remote:
            assert remote.cluster is None
            on_address = compare.sweep(OMEGAS, 1.5, executor=remote, **KW)
        assert ex.client.status == "running"  # closing the address executor left it alone
    assert ex.client.status == "closed" and ex.cluster.status.name == "closed"
    assert on_dask.settings["workers"] == "DaskExecutor"
    for other in (on_dask, on_client, on_address):
        assert _differences(serial, other) == []
    # and the runs did measure something
    assert [c.omega for c in serial.comparisons] == OMEGAS
    assert all(np.isfinite(c.fwhm_strain) for c in serial.comparisons)


def test_sweep_on_an_in_process_cluster_is_identical():
    """The fast variant: a LocalCluster of one worker thread in this process."""
    pytest.importorskip("distributed", reason="dask.distributed (the distributed extra) is missing")
    serial = compare.sweep(OMEGAS[:2], 1.5, workers=1, **KW)
    with executor("local", n_workers=1, processes=False) as ex:
        on_dask = compare.sweep(OMEGAS[:2], 1.5, executor=ex, **KW)
    assert ex.client.status == "closed"
    assert _differences(serial, on_dask) == []


def test_no_scheduler_at_the_address_names_it():
    pytest.importorskip("distributed", reason="dask.distributed (the distributed extra) is missing")
    import socket

    with socket.socket() as s:  # a port nobody listens on: bind, read it, close
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    with pytest.raises(OSError, match=rf"scheduler='{address}': Timed out"):
        executor(address, timeout=1)


@pytest.mark.slow
def test_cli_scheduler_local_equals_the_local_run(tmp_path, capsys):
    """``lwa compare --scheduler local`` (a two-process LocalCluster) gives the rows of the
    serial run, every number equal (wall times aside)."""
    pytest.importorskip("distributed")
    from lwa.cli import main

    base = ["compare", "--omega", "0.5,1", "--velocities", "1", "--beads", "160"]
    base += ["--model", "m1", "--no-figures", "--no-progress", "--format", "json"]
    assert main([*base, "--scheduler", "local", "--workers", "2", "-o", str(tmp_path / "a")]) == 0
    dask_rows = json.loads(capsys.readouterr().out)["rows"]
    assert main([*base, "--workers", "1", "-o", str(tmp_path / "b")]) == 0
    local_rows = json.loads(capsys.readouterr().out)["rows"]
    for a, b in zip(dask_rows, local_rows, strict=True):
        a.pop("wall_time"), b.pop("wall_time")
        assert a == b
