"""Sweeps on a dask cluster: an executor for ``lwa.compare.sweep(..., executor=...)``.

:func:`lwa.compare.sweep` sends one task per (omega, velocity) to any object with
``submit(fn, *args) -> future``. :func:`executor` gives such an object backed by
dask.distributed, either on a ``LocalCluster`` it starts on this machine or on an
existing cluster reached by its scheduler address::

    from lwa.compare import sweep
    from lwa.distributed import executor

    with executor("tcp://head-node:8786") as ex:      # an existing dask scheduler
        s = sweep([0.1, 0.27, 0.5, 1.0], 1.5, executor=ex)

    with executor("local", n_workers=2) as ex:       # a LocalCluster on this machine
        s = sweep([0.1, 0.27, 0.5, 1.0], 1.5, executor=ex)

The executor is dask's own ``distributed.cfexecutor.ClientExecutor``
(``Client.get_executor()``), so its futures are ``concurrent.futures.Future`` objects and
``sweep`` collects them as they complete. Leaving the ``with`` block (or calling
:meth:`DaskExecutor.shutdown`) closes the client and the cluster if this module opened
them, and nothing else: a cluster reached by address keeps running.

Every worker must be able to import the same version of ``lwa`` (for a remote cluster:
install it there, ``pip install "lwa[distributed]"``). A run is deterministic, so a sweep
gives the same numbers on a cluster as on this machine (``tests/test_distributed.py``
checks that they are identical).

Needs the ``distributed`` extra: ``pip install -e ".[distributed]"``.
"""

from __future__ import annotations

import concurrent.futures as cf
import numbers
import os

__all__ = ["DaskExecutor", "executor"]

_INSTALL = 'pip install "lwa[distributed]"  (or: pip install "dask[distributed]")'


def _import_distributed(scheduler):
    try:
        import distributed
    except ImportError as exc:
        raise ImportError(
            f"executor(scheduler={scheduler!r}) needs dask.distributed, which is not "
            f"installed; {_INSTALL}"
        ) from exc
    return distributed


def _check_scheduler(scheduler) -> str:
    if not isinstance(scheduler, str) or not (
        scheduler == "local" or ("://" in scheduler and scheduler.split("://", 1)[1])
    ):
        raise ValueError(
            f"scheduler={scheduler!r} is not allowed; use 'local' (a LocalCluster on this "
            "machine), a scheduler address such as 'tcp://host:8786', or a "
            "distributed.Client"
        )
    return scheduler


def _as_client(scheduler):
    try:
        import distributed
    except ImportError:
        distributed = None  # then it cannot be a Client
    if distributed is None or not isinstance(scheduler, distributed.Client):
        _check_scheduler(scheduler)  # raises the ValueError naming the parameter
    return scheduler


#: Seconds to wait for a scheduler at an address to answer (dask's own default is 30 s).
CONNECT_TIMEOUT = 3.0


def _timeout(timeout) -> dict:
    # Client(timeout=None) is refused by dask: leave it out to get dask's default
    return {} if timeout is None else {"timeout": timeout}


def _check_n_workers(n_workers) -> int:
    if n_workers is None:
        try:
            return max(1, len(os.sched_getaffinity(0)))
        except AttributeError:  # pragma: no cover - not Linux
            return os.cpu_count() or 1
    if isinstance(n_workers, bool) or not isinstance(n_workers, numbers.Integral) or n_workers < 1:
        raise ValueError(f"n_workers={n_workers!r} is not allowed; use an integer >= 1")
    return int(n_workers)


class DaskExecutor(cf.Executor):
    """A ``concurrent.futures.Executor`` on a dask cluster (made by :func:`executor`).

    Attributes
    ----------
    client : distributed.Client
        The client the tasks go through.
    cluster : distributed.LocalCluster or None
        The cluster this executor started (``scheduler="local"``), else None.
    scheduler : str
        The scheduler address.
    owns_client : bool
        Whether :meth:`shutdown` closes ``client`` (False for a client passed in).
    """

    def __init__(self, client, cluster=None, owns_client=True):
        self.client = client
        self.cluster = cluster
        self.owns_client = owns_client
        self.scheduler = client.scheduler.address
        # pure=False: every run is computed, none is taken from another sweep's cache
        self._executor = client.get_executor(pure=False)
        self._closed = False

    def submit(self, fn, /, *args, **kwargs):
        """Run ``fn(*args, **kwargs)`` on a worker; returns a ``concurrent.futures.Future``."""
        return self._executor.submit(fn, *args, **kwargs)

    def map(self, fn, *iterables, timeout=None, chunksize=1):
        """``map(fn, *iterables)`` on the workers, results in order."""
        return self._executor.map(fn, *iterables, timeout=timeout)

    @property
    def n_workers(self) -> int:
        """Workers currently connected to the scheduler."""
        return len(self.client.scheduler_info(n_workers=-1)["workers"])

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        """Wait for (or cancel) the submitted tasks, then close what :func:`executor` opened.

        Safe to call more than once.
        """
        if self._closed:
            return
        self._closed = True
        try:
            self._executor.shutdown(wait=wait and not cancel_futures)
        finally:
            if self.owns_client:
                self.client.close()
            if self.cluster is not None:
                self.cluster.close()

    close = shutdown

    def __repr__(self) -> str:
        where = "LocalCluster" if self.cluster is not None else "cluster"
        state = "closed" if self._closed else "open"
        return f"<DaskExecutor {where} at {self.scheduler} ({state})>"


def executor(
    scheduler="local",
    *,
    n_workers: int | None = None,
    processes: bool = True,
    threads_per_worker: int = 1,
    timeout=None,
    **cluster_kwargs,
) -> DaskExecutor:
    """An executor for :func:`lwa.compare.sweep` on a dask cluster.

    Parameters
    ----------
    scheduler : str or distributed.Client, default "local"
        ``"local"``: start a ``distributed.LocalCluster`` on this machine (closed again by
        :meth:`DaskExecutor.shutdown`). An address such as ``"tcp://host:8786"`` (any
        scheme dask knows: ``tcp://``, ``tls://``, ``inproc://``, ...): connect to a
        running scheduler; only the connection is closed afterwards. A
        ``distributed.Client``: use it as it is and leave it open.
    n_workers : int, optional
        Workers of the LocalCluster (default: the CPUs available to this process). Only
        for ``scheduler="local"``.
    processes : bool, default True
        LocalCluster workers as separate processes, or (False) as threads of this process;
        the numba kernels of the chain hold the GIL (no ``nogil``), so threads run one
        simulation at a time.
    threads_per_worker : int, default 1
        Threads per LocalCluster worker (each run is single-threaded).
    timeout : float or str, optional
        How long to wait for the scheduler to answer (seconds, or a dask duration such as
        ``"10s"``; default: ``CONNECT_TIMEOUT``, 3 s, for an address; dask's
        ``distributed.comm.timeouts.connect`` for the LocalCluster).
    **cluster_kwargs
        Passed to ``distributed.LocalCluster`` (e.g. ``memory_limit="4GiB"``,
        ``dashboard_address=":8787"``; the dashboard is off unless asked for).

    Returns
    -------
    DaskExecutor
        A ``concurrent.futures.Executor`` and a context manager.

    Raises
    ------
    ValueError
        For a scheduler that is neither ``"local"``, an address nor a Client, for
        ``n_workers`` < 1, or for LocalCluster options with a remote scheduler.
    ImportError
        If dask.distributed is not installed (the ``distributed`` extra).
    OSError
        If no scheduler answers at the address within ``timeout``.

    Examples
    --------
    >>> from lwa.distributed import executor
    >>> executor("local", n_workers=0)
    Traceback (most recent call last):
    ...
    ValueError: n_workers=0 is not allowed; use an integer >= 1

    A sweep on two local worker processes (see :doc:`/clusters`)::

        with executor("local", n_workers=2) as ex:
            s = lwa.compare.sweep([0.3, 1.0], 1.5, executor=ex)
    """
    if not isinstance(scheduler, str):
        client = _as_client(scheduler)
        if n_workers is not None or cluster_kwargs:
            raise ValueError(
                "n_workers and LocalCluster options only apply to scheduler='local'; "
                "a Client brings its own cluster"
            )
        return DaskExecutor(client, owns_client=False)
    scheduler = _check_scheduler(scheduler)
    if scheduler != "local":
        if n_workers is not None or cluster_kwargs:
            given = sorted(
                ({"n_workers"} if n_workers is not None else set()) | set(cluster_kwargs)
            )
            raise ValueError(
                f"{', '.join(given)} only apply to scheduler='local'; a cluster at "
                f"{scheduler!r} has its own workers"
            )
        distributed = _import_distributed(scheduler)
        wait = CONNECT_TIMEOUT if timeout is None else timeout
        try:
            client = distributed.Client(scheduler, timeout=wait)
        except OSError as exc:
            raise OSError(
                f"scheduler={scheduler!r}: {exc}; is a scheduler running at that address?"
            ) from exc
        return DaskExecutor(client)
    n = _check_n_workers(n_workers)
    if (
        isinstance(threads_per_worker, bool)
        or not isinstance(threads_per_worker, numbers.Integral)
        or threads_per_worker < 1
    ):
        raise ValueError(
            f"threads_per_worker={threads_per_worker!r} is not allowed; use an integer >= 1"
        )
    distributed = _import_distributed(scheduler)
    cluster_kwargs.setdefault("dashboard_address", None)
    cluster = distributed.LocalCluster(
        n_workers=n,
        processes=bool(processes),
        threads_per_worker=threads_per_worker,
        **cluster_kwargs,
    )
    try:
        client = distributed.Client(cluster, **_timeout(timeout))
    except BaseException:
        cluster.close()
        raise
    return DaskExecutor(client, cluster=cluster)
