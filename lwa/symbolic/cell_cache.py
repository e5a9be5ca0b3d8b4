"""The one disk cache of derivations: content-addressed, safe to delete at any time.

Files live in ``$LWA_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/lwa/derivations``, else
``~/.cache/lwa/derivations``. An entry (``<digest>.json``, :func:`store` and :func:`load`)
is one derivation in the tree codec of :mod:`lwa.symbolic.serial`, which rebuilds the very
same expression trees (a pickle did not: ``-73*(k - 1)/454`` came back as
``73/454 - 73*k/454``), so a document printed from a cached derivation is byte-identical
to a fresh one. The key of a cell's derivation (:func:`key`) is the SHA-256 of the exact
inputs (``srepr`` of the masses, stiffnesses and k; order; closure), the engine version
(:data:`lwa.symbolic.cell.ENGINE_VERSION`) and the SymPy version; that of a dimer's
derivation (:func:`derive_key`, computed without SymPy) of k as printed (``"k"``,
``"3/2"``), the order, the closure, :data:`DIMER_ENGINE_VERSION`, the package version and
the SymPy version. A dimer's entry also holds the strings ``lwa coeffs`` prints, which it
prints without importing SymPy. An unreadable or corrupt entry is ignored (and derived
again); a failed write is silent: the cache only saves time. ``LWA_NO_CACHE=1`` turns it
off (``cache=False`` does the same per call). This module does not import SymPy until
:func:`key`, :func:`load` or :func:`store` is called.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from functools import lru_cache
from pathlib import Path

__all__ = [
    "DIMER_ENGINE_VERSION",
    "cache_dir",
    "clear",
    "derive_key",
    "enabled",
    "key",
    "load",
    "load_json",
    "store",
    "store_json",
]

#: Version of the dimer engine (:func:`lwa.symbolic.derive`) and of its cache entries;
#: part of :func:`derive_key` (bump on any change of what a derivation holds or prints).
DIMER_ENGINE_VERSION = "dimer-2"


def enabled() -> bool:
    """False when the environment variable ``LWA_NO_CACHE`` is set (to anything non-empty)."""
    return not os.environ.get("LWA_NO_CACHE")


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
    >>> import sympy as sp
    >>> a = key((sp.Integer(1),), None, sp.Rational(3, 2), 4, "bead1", "v")
    >>> a == key((sp.Integer(1),), None, sp.Rational(3, 2), 4, "sum", "v")
    False
    """
    import sympy as sp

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


@lru_cache(maxsize=1)
def _versions() -> tuple[str, str]:
    """(package version, SymPy version), read from the installed metadata (no import)."""
    from importlib.metadata import PackageNotFoundError, version

    from .. import __version__

    try:
        sympy_version = version("sympy")
    except PackageNotFoundError:  # pragma: no cover - SymPy is a dependency
        sympy_version = "unknown"
    return __version__, sympy_version


def derive_key(k_text: str, order: int, closure: str) -> str:
    """Hex digest of one dimer derivation ``derive(k, order, closure)``.

    Parameters
    ----------
    k_text : str
        The exponent as SymPy prints the normalised value: ``"k"`` (symbolic), ``"3/2"``,
        ``"2"`` (``str(lwa.symbolic.normalise_k(k))``).
    order : int
    closure : str

    Examples
    --------
    >>> derive_key("3/2", 4, "m1") == derive_key("3/2", 4, "sum")
    False
    """
    text = repr(("dimer 1:1", k_text, order, closure, DIMER_ENGINE_VERSION, *_versions()))
    return hashlib.sha256(text.encode()).hexdigest()


def _path(digest: str, suffix: str = "json") -> Path:
    return cache_dir() / f"{digest}.{suffix}"


def load_json(digest: str):
    """The stored JSON object, or None when absent or unreadable."""
    try:
        with open(_path(digest, "json"), encoding="utf-8") as fh:
            return json.load(fh)
    except Exception:  # absent, truncated, not JSON: derive again
        return None


def store_json(digest: str, obj) -> None:
    """Write ``obj`` as JSON atomically (temporary file, then rename); errors are ignored."""
    tmp = None
    try:
        d = cache_dir()
        d.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=d, suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(obj, fh, separators=(",", ":"))
        os.replace(tmp, _path(digest, "json"))
    except Exception:  # read-only home, full disk: the cache is optional
        if tmp is not None:
            try:
                os.unlink(tmp)
            except Exception:
                pass


def load(digest: str):
    """The derivation stored under ``digest`` (:func:`store`), or None when absent,
    unreadable or written in another form (then the caller derives it again)."""
    from . import serial

    entry = load_json(digest)
    if not isinstance(entry, dict):
        return None
    try:
        return serial.decode_shared(entry, ["value"])["value"]
    except Exception:  # another codec's entry, a corrupt file: derive again
        return None


def store(digest: str, obj, **extra) -> None:
    """Store the derivation ``obj`` under ``digest`` in the tree codec of
    :mod:`lwa.symbolic.serial` (``{"nodes", "objects": {"value"}}``), with the JSON-ready
    ``extra`` entries beside it (the ``printed`` strings ``lwa coeffs`` reads)."""
    from . import serial

    store_json(digest, {**serial.encode_shared({"value": obj}), **extra})


def clear() -> int:
    """Delete every cached entry; returns how many files were removed."""
    n = 0
    d = cache_dir()
    if d.is_dir():
        for p in (*d.glob("*.pickle"), *d.glob("*.json")):
            try:
                p.unlink()
                n += 1
            except OSError:
                pass
    return n
