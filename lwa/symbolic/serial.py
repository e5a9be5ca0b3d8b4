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

:func:`encode_shared` / :func:`decode_shared` write the same structure with every distinct
subexpression stored once, in a table of nodes (an atom's ``srepr``, or ``[func, i, j,
...]`` with the table indices of its arguments) that several objects share; an expression
is then ``{"n": index}``. Derived expressions repeat subtrees (``m1 + m2``, powers of D)
many times, so the table is several times smaller than the tree form and decodes faster
(each node is built once). The shipped derivations (``lwa/symbolic/generated/
derivations.json``) are written this way.

Neither form depends on the SymPy version beyond the names and argument conventions of
its classes; what does depend on it is the tree a derivation produces (``simplify`` and
the printers change between versions), which is why the shipped derivations and the disk
cache are only read under the SymPy version that wrote them.
"""

from __future__ import annotations

import dataclasses

import sympy as sp

__all__ = ["encode", "decode", "encode_shared", "decode_shared", "register"]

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


#: The engine's dataclasses that can be encoded, by class name. The modules that define
#: them do not import this one's users; :mod:`lwa.symbolic.derive` (which imports them
#: all) registers them, so that this module imports none of the engine.
_CLASSES: dict[str, type] = {}


def register(*classes: type) -> None:
    """Make the dataclasses ``classes`` encodable (by class name)."""
    for c in classes:
        _CLASSES[c.__name__] = c


def _classes() -> dict:
    return _CLASSES


def _encode(obj, expr):
    """Encode the structure of ``obj``; ``expr`` encodes each SymPy expression."""
    if obj is None or isinstance(obj, (bool, int, str)):
        return obj
    if isinstance(obj, sp.Basic):
        return expr(obj)
    if isinstance(obj, dict):
        return {"d": [[_encode(k, expr), _encode(v, expr)] for k, v in obj.items()]}
    if isinstance(obj, (tuple, list)):
        return {"t": [_encode(v, expr) for v in obj]}
    name = type(obj).__name__
    if name == "Algebra":  # rebuilt from its inputs (its ring is a cached property)
        return {"c": name, "v": {"order": obj.order, "k": _encode(obj.k, expr)}}
    if dataclasses.is_dataclass(obj) and name in _classes():
        values = {}
        for f in dataclasses.fields(obj):
            if f.name == "ring_data":  # arithmetic state, not a result: not stored
                continue
            values[f.name] = _encode(getattr(obj, f.name), expr)
        return {"c": name, "v": values}
    raise TypeError(f"cannot encode {type(obj).__name__}")


def encode(obj):
    """JSON-ready form of ``obj`` (expressions, dicts, tuples, the engine's dataclasses).

    Examples
    --------
    >>> p = sp.Symbol("p")
    >>> e = sp.Mul(sp.Rational(-1, 2), 3 * p - 2, evaluate=False)
    >>> decode(encode(e)) == e, str(decode(encode(e)))
    (True, '-(3*p - 2)/2')
    """

    def tree(e):
        if not e.args:
            return {"a": sp.srepr(e)}
        return {"f": type(e).__name__, "x": [tree(a) for a in e.args]}

    return _encode(obj, tree)


def encode_shared(objs: dict) -> dict:
    """``{"nodes": table, "objects": {name: encoded}}`` of the objects ``{name: obj}``,
    every distinct subexpression stored once in ``table`` (see the module docstring).

    The table lists each node after its arguments, in the order the objects are walked
    (insertion order of ``objs``, arguments in their stored order): the same objects give
    the same text.

    Examples
    --------
    >>> m1, m2 = sp.symbols("m1 m2", positive=True)
    >>> data = encode_shared({"x": (m1 / (m1 + m2), m2 / (m1 + m2))})
    >>> len(data["nodes"]), decode_shared(data)["x"] == (m1 / (m1 + m2), m2 / (m1 + m2))
    (7, True)
    """
    nodes: list = []
    index: dict = {}

    def shared(e):
        return {"n": node(e)}

    def node(e):
        if not e.args:
            item = sp.srepr(e)
            key = item
        else:
            item = [type(e).__name__, *(node(a) for a in e.args)]
            key = tuple(item)
        i = index.get(key)
        if i is None:
            i = index[key] = len(nodes)
            nodes.append(item)
        return i

    out = {name: _encode(obj, shared) for name, obj in objs.items()}
    return {"nodes": nodes, "objects": out}


def _func(name: str):
    cls = getattr(sp, name, None)
    if not (isinstance(cls, type) and issubclass(cls, sp.Basic)):
        raise ValueError(f"{name!r} is not a SymPy class")
    return cls


def _decode(data, expr):
    """Inverse of :func:`_encode`; ``expr`` decodes each encoded expression."""
    classes = _classes()

    def rec(x):
        if x is None or isinstance(x, (bool, int, str)):
            return x
        if "a" in x or "f" in x or "n" in x:
            return expr(x)
        if "d" in x:
            return {rec(k): rec(v) for k, v in x["d"]}
        if "t" in x:
            return tuple(rec(v) for v in x["t"])
        cls = classes[x["c"]]
        return cls(**{k: rec(v) for k, v in x["v"].items()})

    return rec(data)


def _atom(text: str):
    return eval(text, {"__builtins__": {}}, _ATOMS)  # srepr of an atom


def decode(data):
    """Inverse of :func:`encode`: the same objects, expression trees node for node."""

    def tree(x):
        if "a" in x:
            return _atom(x["a"])
        return _func(x["f"])(*(tree(a) for a in x["x"]), evaluate=False)

    return _decode(data, tree)


def decode_shared(data: dict, names=None) -> dict:
    """Inverse of :func:`encode_shared`: ``{name: object}`` for ``names`` (default all);
    only the nodes these objects use are built, each once."""
    nodes = data["nodes"]
    built: dict = {}

    def node(i):
        e = built.get(i)
        if e is None:
            item = nodes[i]
            if isinstance(item, str):
                e = _atom(item)
            else:
                e = _func(item[0])(*(node(j) for j in item[1:]), evaluate=False)
            built[i] = e
        return e

    objects = data["objects"]
    return {
        name: _decode(objects[name], lambda x: node(x["n"]))
        for name in (objects if names is None else names)
    }
