"""Packages whose public names load on first use (PEP 562 module ``__getattr__``)."""

from __future__ import annotations

import sys
from importlib import import_module

__all__ = ["lazy_exports"]


def lazy_exports(package: str, exports: dict[str, str]):
    """``(__getattr__, __dir__)`` for ``package``, whose ``exports`` map each public name to
    the submodule defining it (relative to ``package``); a name is imported on first use
    and then kept in the package's namespace.

    Examples
    --------
    >>> import lwa.exact
    >>> "monomer_wave" in dir(lwa.exact)
    True
    """

    def __getattr__(name):
        if name in exports:
            value = getattr(import_module(f"{package}.{exports[name]}"), name)
            vars(sys.modules[package])[name] = value
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__():
        return sorted(set(vars(sys.modules[package])) | set(exports))

    return __getattr__, __dir__
