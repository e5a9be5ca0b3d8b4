"""One BLAS thread for the small dense solves of lwa.exact.

The Newton and least-squares steps of the solvers are dense matrices of a few hundred
rows; on a loaded machine multi-threaded BLAS makes them 10-20x slower (measured:
0.74 s single-threaded against 16 s with the default threads for one dimer solve at
load 7 on 2 cores). :func:`single_thread` limits BLAS to one thread when threadpoolctl
is installed and does nothing otherwise.

threadpoolctl limits the libraries loaded when the limit is entered, and SciPy brings
its own BLAS: a ``scipy.linalg`` first imported inside the block would run with every
thread (measured: the first dimer solve of a fresh process 9.2 s instead of 0.23 s, its
Cholesky factorizations on two threads of a loaded machine). So SciPy's linear algebra
is imported before the limit is set.
"""

from __future__ import annotations

import contextlib

__all__ = ["single_thread"]


def single_thread():
    """Context manager: one BLAS thread inside (a no-op without threadpoolctl)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - optional dependency
        return contextlib.nullcontext()
    import scipy.linalg  # noqa: F401 - loads SciPy's BLAS, so that the limit covers it

    return threadpool_limits(limits=1, user_api="blas")
