"""One BLAS thread for the small dense solves of lwa.exact.

The Newton and least-squares steps of the solvers are dense matrices of a few hundred
rows; on a loaded machine multi-threaded BLAS makes them 10-20x slower (measured:
0.74 s single-threaded against 16 s with the default threads for one dimer solve at
load 7 on 2 cores). :func:`single_thread` limits BLAS to one thread when threadpoolctl
is installed and does nothing otherwise.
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
    return threadpool_limits(limits=1, user_api="blas")
