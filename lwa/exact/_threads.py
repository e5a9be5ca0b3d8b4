"""One BLAS thread for the small dense solves of lwa.exact.

The Newton and least-squares steps of the solvers are dense matrices of a few hundred
rows, for which multi-threaded BLAS is slower on a loaded machine (docs/measured_constants.md).
:func:`single_thread` limits BLAS to one thread when threadpoolctl is installed and does
nothing otherwise.

threadpoolctl limits the libraries loaded when the limit is entered, and SciPy brings
its own BLAS: a ``scipy.linalg`` first imported inside the block would run with every
thread. So SciPy's linear algebra is imported before the limit is set.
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
