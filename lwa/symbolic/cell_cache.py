"""A content-addressed disk cache for cell derivations (safe to delete at any time).

Files live in ``$LWA_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/lwa/derivations``, else
``~/.cache/lwa/derivations``. The key is the SHA-256 of the exact inputs (``srepr`` of the
masses, stiffnesses and k; order; closure), the engine version
(:data:`lwa.symbolic.cell.ENGINE_VERSION`) and the SymPy version, so a changed engine or
SymPy never reads an old entry. An unreadable or corrupt entry is ignored (and derived
again); a failed write is silent: the cache only saves time. ``LWA_NO_CACHE=1`` turns it
off for :func:`lwa.symbolic.cell.derive_cell` (``cache=False`` does the same per call).
"""

from __future__ import annotations

import hashlib
import os
import pickle
import tempfile
from pathlib import Path

import sympy as sp

__all__ = ["cache_dir", "key", "load", "store", "clear"]


def cache_dir() -> Path:
    """The directory of the cache (not created until something is stored)."""
    env = os.environ.get("LWA_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "lwa" / "derivations"


def key(masses, stiffness, k, order, closure, engine_version) -> str:
    """Hex digest identifying one derivation.

    Examples
    --------
    >>> a = key((sp.Integer(1),), None, sp.Rational(3, 2), 4, "bead1", "v")
    >>> a == key((sp.Integer(1),), None, sp.Rational(3, 2), 4, "sum", "v")
    False
    """
    text = repr(
        (
            tuple(sp.srepr(m) for m in masses),
            None if stiffness is None else tuple(sp.srepr(a) for a in stiffness),
            sp.srepr(k),
            order,
            closure,
            engine_version,
            sp.__version__,
        )
    )
    return hashlib.sha256(text.encode()).hexdigest()


def _path(digest: str) -> Path:
    return cache_dir() / f"{digest}.pickle"


def load(digest: str):
    """The stored object, or None when absent or unreadable."""
    try:
        with open(_path(digest), "rb") as fh:
            return pickle.load(fh)
    except Exception:  # absent, truncated, or from an incompatible version: derive again
        return None


def store(digest: str, obj) -> None:
    """Write atomically (temporary file, then rename); errors are ignored."""
    try:
        d = cache_dir()
        d.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=d, suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            pickle.dump(obj, fh, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, _path(digest))
    except Exception:  # read-only home, full disk, unpicklable: the cache is optional
        try:
            os.unlink(tmp)  # noqa: F821 - only bound when mkstemp succeeded
        except Exception:
            pass


def clear() -> int:
    """Delete every cached entry; returns how many files were removed."""
    n = 0
    d = cache_dir()
    if d.is_dir():
        for p in d.glob("*.pickle"):
            try:
                p.unlink()
                n += 1
            except OSError:
                pass
    return n
