"""JSON form of derived results that rebuilds the very same SymPy expression trees.

A pickled (or re-parsed) SymPy expression is rebuilt through its evaluating constructors,
which may rewrite it into another, equal form: ``-(3*p - 2)/2`` comes back as
``1 - 3*p/2`` because ``Mul(-1/2, 3*p - 2)`` distributes the number. A document printed
from a cached derivation would then differ from a fresh one. This codec stores every
distinct subexpression once, in a table of nodes (an atom, or ``[func, i, j, ...]`` with
the table indices of its arguments in their stored order), and rebuilds each node with
``evaluate=False``: the rebuilt tree is identical to the stored one (``==``, ``srepr`` and
every printer agree).

An atom is stored as its ``srepr`` (``"Symbol('k', positive=True)"``, ``"Rational(3,
2)"``) and read back by a small parser of exactly that grammar (a call of one of
``_ATOMS`` with literal arguments, or one of its constants): the file is data, never
evaluated. Structures around the expressions: ``{"d": [[key, value], ...]}`` a dict (keys
of any type, insertion order kept), ``{"t": [...]}`` a tuple, ``{"c": class, "v": {field:
value}}`` one of the registered dataclasses, ``{"n": index}`` an expression; ints, strings
and None stand for themselves.

The trees a derivation produces depend on the SymPy version (``simplify`` and the
printers change), which is why the disk cache is keyed by it.
"""

from __future__ import annotations

import ast
import dataclasses

import sympy as sp

__all__ = ["encode_shared", "decode_shared", "register"]

#: The SymPy names an atom's srepr may use: classes (called with literal arguments) and
#: constants.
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
_CALLS = {"Symbol", "Dummy", "Integer", "Rational", "Float"}

#: The engine's dataclasses that can be encoded, by class name (registered by the
#: modules that store them, so that this module imports none of the engine).
_CLASSES: dict[str, type] = {}


def register(*classes: type) -> None:
    """Make the dataclasses ``classes`` encodable (by class name)."""
    for c in classes:
        _CLASSES[c.__name__] = c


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
    if dataclasses.is_dataclass(obj) and _CLASSES.get(name) is type(obj):
        values = {f.name: _encode(getattr(obj, f.name), expr) for f in dataclasses.fields(obj)}
        return {"c": name, "v": values}
    raise TypeError(f"cannot encode {type(obj).__name__}")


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

    out = {name: _encode(obj, lambda e: {"n": node(e)}) for name, obj in objs.items()}
    return {"nodes": nodes, "objects": out}


def _literal(node):
    if isinstance(node, ast.Constant) and isinstance(node.value, (str, int, bool)):
        return node.value
    if (  # a negative integer: -3
        isinstance(node, ast.UnaryOp)
        and isinstance(node.op, ast.USub)
        and isinstance(node.operand, ast.Constant)
        and type(node.operand.value) is int
    ):
        return -node.operand.value
    raise ValueError("not a literal")


def parse_atom(text: str):
    """The SymPy atom whose ``srepr`` is ``text`` (parsed, not evaluated).

    Examples
    --------
    >>> parse_atom("Symbol('k', positive=True)"), parse_atom("Rational(-3, 2)")
    (k, -3/2)
    >>> parse_atom("__import__('os')")
    Traceback (most recent call last):
    ...
    ValueError: "__import__('os')" is not the srepr of a SymPy atom
    """
    try:
        tree = ast.parse(text, mode="eval").body
        if isinstance(tree, ast.Name) and tree.id in _ATOMS and tree.id not in _CALLS:
            return _ATOMS[tree.id]
        if isinstance(tree, ast.Call) and isinstance(tree.func, ast.Name):
            if tree.func.id in _CALLS:
                args = [_literal(a) for a in tree.args]
                kwargs = {kw.arg: _literal(kw.value) for kw in tree.keywords if kw.arg}
                if len(kwargs) == len(tree.keywords):
                    return _ATOMS[tree.func.id](*args, **kwargs)
    except (SyntaxError, ValueError, TypeError):
        pass
    raise ValueError(f"{text!r} is not the srepr of a SymPy atom")


def _func(name: str):
    cls = getattr(sp, name, None)
    if not (isinstance(cls, type) and issubclass(cls, sp.Basic)):
        raise ValueError(f"{name!r} is not a SymPy class")
    return cls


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
                e = parse_atom(item)
            else:
                e = _func(item[0])(*(node(j) for j in item[1:]), evaluate=False)
            built[i] = e
        return e

    def rec(x):
        if x is None or isinstance(x, (bool, int, str)):
            return x
        if "n" in x:
            return node(x["n"])
        if "d" in x:
            return {rec(k): rec(v) for k, v in x["d"]}
        if "t" in x:
            return tuple(rec(v) for v in x["t"])
        cls = _CLASSES[x["c"]]
        return cls(**{k: rec(v) for k, v in x["v"].items()})

    objects = data["objects"]
    return {name: rec(objects[name]) for name in (objects if names is None else names)}
