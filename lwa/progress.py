"""The one tqdm progress bar of lwa (on stderr; default: only when stderr is a terminal)."""

from __future__ import annotations

import sys

__all__ = ["progress_bar"]


def progress_bar(total: int, progress: bool | None, **kwargs):
    """A tqdm bar of ``total`` items, or None when off or tqdm is missing.

    ``progress=None`` shows it only when stderr is a terminal; ``kwargs`` go to tqdm
    (``desc``, ``unit``, ``unit_scale``).
    """
    if progress is None:
        progress = sys.stderr.isatty()
    if not progress:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover
        return None
    return tqdm(total=total, file=sys.stderr, leave=False, **kwargs)
