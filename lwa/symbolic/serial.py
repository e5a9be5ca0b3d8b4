"""Text form of derived results that rebuilds the very same SymPy expression trees.

A pickled (or re-parsed) SymPy expression is rebuilt through its evaluating constructors,
which may rewrite it into another, equal form: ``-(3*p - 2)/2`` comes back as
``1 - 3*p/2`` because ``Mul(-1/2, 3*p - 2)`` distributes the number. Printed documents
(``derivations/*.md``, the tables of ``lwa/symbolic/generated/``) would then depend on
whether a result was derived or read back. This codec stores every expression as its
tree, node by node (``func`` and ``args`` in their stored order, atoms by ``srepr``), and
rebuilds it with ``evaluate=False``, so the rebuilt tree is identical to the stored one
(``==``, ``srepr`` and every printer agree).

The encoded form is plain JSON: ``{"a": srepr}`` an atom, ``{"f": name, "x": [...]}`` a
compound expression, ``{"d": [[key, value], ...]}`` a dict (keys of any type, insertion
order kept), ``{"t": [...]}`` a tuple, ``{"c": class, "v": {field: value}}`` one of the
dataclasses of :mod:`lwa.symbolic`; ints, strings and None stand for themselves.
"""

from __future__ import annotations

import dataclasses

import sympy as sp

__all__ = ["encode", "decode"]

#: Names an atom's srepr may use (numbers, symbols and constants of SymPy).
_ATOMS = {
    name: getattr(sp, name)
    for name in (
        "Symbol",
        "Dummy",
        "Integer",
        "Rational",
        "Float",
        "I",
        "pi",
        "E",
        "oo",
        "zoo",
        "nan",
        "EulerGamma",
        "GoldenRatio",
        "Catalan",
    )
}


def _classes() -> dict:
    from .consistency import ConsistencyResult, OrderResult
    from .derive import Derivation
    from .pde import PDEResult
    from .series import Algebra
    from .travelling import TravellingWave

    return {
        c.__name__: c
        for c in (Derivation, ConsistencyResult, OrderResult, PDEResult, TravellingWave, Algebra)
    }


def encode(obj):
    """JSON-ready form of ``obj`` (expressions, dicts, tuples, the engine's dataclasses).

    Examples
    --------
    >>> p = sp.Symbol("p")
    >>> e = sp.Mul(sp.Rational(-1, 2), 3 * p - 2, evaluate=False)
    >>> decode(encode(e)) == e, str(decode(encode(e)))
    (True, '-(3*p - 2)/2')
    """
    if obj is None or isinstance(obj, (bool, int, str)):
        return obj
    if isinstance(obj, sp.Basic):
        if not obj.args:
            return {"a": sp.srepr(obj)}
        return {"f": type(obj).__name__, "x": [encode(a) for a in obj.args]}
    if isinstance(obj, dict):
        return {"d": [[encode(k), encode(v)] for k, v in obj.items()]}
    if isinstance(obj, (tuple, list)):
        return {"t": [encode(v) for v in obj]}
    name = type(obj).__name__
    if name == "Algebra":  # rebuilt from its inputs (its ring is a cached property)
        return {"c": name, "v": {"order": obj.order, "k": encode(obj.k)}}
    if dataclasses.is_dataclass(obj) and name in _classes():
        values = {}
        for f in dataclasses.fields(obj):
            if f.name == "ring_data":  # arithmetic state, not a result: not stored
                continue
            values[f.name] = encode(getattr(obj, f.name))
        return {"c": name, "v": values}
    raise TypeError(f"cannot encode {type(obj).__name__}")


def _func(name: str):
    cls = getattr(sp, name, None)
    if not (isinstance(cls, type) and issubclass(cls, sp.Basic)):
        raise ValueError(f"{name!r} is not a SymPy class")
    return cls


def decode(data):
    """Inverse of :func:`encode`: the same objects, expression trees node for node."""
    classes = _classes()

    def rec(x):
        if x is None or isinstance(x, (bool, int, str)):
            return x
        if "a" in x:
            return eval(x["a"], {"__builtins__": {}}, _ATOMS)  # srepr of an atom
        if "f" in x:
            return _func(x["f"])(*(rec(a) for a in x["x"]), evaluate=False)
        if "d" in x:
            return {rec(k): rec(v) for k, v in x["d"]}
        if "t" in x:
            return tuple(rec(v) for v in x["t"])
        cls = classes[x["c"]]
        return cls(**{k: rec(v) for k, v in x["v"].items()})

    return rec(data)
