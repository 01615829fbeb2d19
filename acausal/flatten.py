"""Flatten a component tree into one FlatModel: namespaced symbols, residual equations, connection sets.

Connection semantics follow Modelica: every port taking part in a ``connect`` is either an *inside*
element (a port of a part, seen from the component that connects it) or an *outside* element (the
component's own port, seen from within). Each connection set gives equal potentials and a flow balance
in which inside flows count positive and outside flows negative. An inside element that no connect
reaches has zero flow.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import sympy as sp

from .component import Component, Connection, Connector, _Node
from .declare import ModelError, Parameter


@dataclass
class VarInfo:
    name: str
    kind: str            # variable | potential | flow | input | output
    start: object
    fixed: bool
    nominal: float
    unit: str
    doc: str
    owner: str           # dotted path of the owning component ('' = root)
    given: bool = False  # start set by a modifier or fixed: initialization should honour it


@dataclass
class ParamInfo:
    name: str
    value: object
    unit: str
    doc: str
    owner: str
    min: float | None = None
    max: float | None = None


@dataclass
class FlatEquation:
    expr: sp.Expr        # residual: expr == 0
    origin: str          # where it came from, in the user's terms


@dataclass
class When:
    """A discrete event: when ``condition`` crosses zero in ``direction``, reinitialise states."""
    condition: sp.Expr
    reinit: list = field(default_factory=list)     # [(state symbol, new value expression)]
    direction: int = 0
    origin: str = ""


def when(condition, reinit=(), direction: int = 0) -> When:
    """Event clause for ``equations()``: at a zero crossing of ``condition`` (an expression) in the
    given direction (-1 falling, +1 rising, 0 both), set each state in ``reinit`` to its expression
    (evaluated with the values just before the event)."""
    if direction not in (-1, 0, 1):
        raise ModelError(f"when(): direction must be -1, 0 or +1, got {direction!r}")
    pairs = [(sp.sympify(a), sp.sympify(b)) for a, b in reinit]
    return When(sp.sympify(condition), pairs, direction)


@dataclass
class FlatModel:
    name: str
    variables: dict[str, VarInfo] = field(default_factory=dict)
    parameters: dict[str, ParamInfo] = field(default_factory=dict)
    equations: list[FlatEquation] = field(default_factory=list)
    inputs: list[str] = field(default_factory=list)             # external inputs (unconnected Inputs)
    input_sources: dict[str, object] = field(default_factory=dict)
    whens: list[When] = field(default_factory=list)
    bindings: dict[sp.Symbol, sp.Expr] = field(default_factory=dict)
    owners: dict[str, str] = field(default_factory=dict)        # component path -> class name

    def symbol(self, name: str) -> sp.Symbol:
        return sp.Symbol(name, real=True)


def _walk(node: _Node):
    yield node
    for child in node._children.values():
        yield from _walk(child)


def _owner_component(node: _Node) -> Component:
    while not isinstance(node, Component):
        node = node._parent
    return node


def _within(node: _Node, ancestor: _Node) -> bool:
    while node is not None:
        if node is ancestor:
            return True
        node = node._parent
    return False


def _residuals(item, origin, out):
    """Append residual expressions of one equations() item."""
    if isinstance(item, (list, tuple)):
        for sub in item:
            _residuals(sub, origin, out)
        return
    if isinstance(item, sp.Equality):
        lhs, rhs = item.lhs, item.rhs
        if isinstance(lhs, sp.MatrixBase) or isinstance(rhs, sp.MatrixBase):
            diff = sp.Matrix(lhs) - sp.Matrix(rhs)
            for k, e in enumerate(diff):
                out.append(FlatEquation(e, f"{origin} [{k}]"))
        else:
            out.append(FlatEquation(lhs - rhs, origin))
        return
    if isinstance(item, sp.MatrixBase):
        for k, e in enumerate(item):
            out.append(FlatEquation(sp.sympify(e), f"{origin} [{k}]"))
        return
    if item is sp.true or item is True:
        return  # Eq(a, a) that sympy already decided: nothing to solve
    if item is sp.false or item is False:
        raise ModelError(f"{origin}: the equation is always false (sympy evaluated it to False)")
    if isinstance(item, (sp.Expr, int, float)):
        out.append(FlatEquation(sp.sympify(item), origin))
        return
    raise ModelError(f"{origin}: cannot use {type(item).__name__} {item!r} as an equation; return sympy "
                     f"Eq objects, expressions meaning == 0, or connect(...)")


def _number(value, what):
    if isinstance(value, sp.Basic) and not value.is_number:
        return value
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ModelError(f"{what}: value {value!r} is not a number") from None
    if not math.isfinite(v):
        raise ModelError(f"{what}: value {value!r} is not finite")
    return v


def flatten(root: Component) -> FlatModel:
    if not isinstance(root, Component):
        raise ModelError(f"can only compile a Component, got {type(root).__name__}")
    flat = FlatModel(root.name)
    connections: list[tuple[Component, Connection]] = []
    connectors: list[Connector] = []
    input_owner_depth: dict[str, int] = {}

    for node in _walk(root):
        owner = _owner_component(node)
        if isinstance(node, Component):
            flat.owners[node.path] = type(node).__name__
        else:
            connectors.append(node)
        for key, decl in type(node)._declarations.items():
            what = f"{node.describe()}.{key}"
            names = decl.scalar_names(node.prefix)
            if isinstance(decl, Parameter):
                vals = decl.value_of(node.value(key), what)
                for n, v in zip(names, vals):
                    flat.parameters[n] = ParamInfo(n, _number(v, what), decl.unit, decl.doc, owner.path,
                                                   decl.min, decl.max)
            else:
                vals = decl.value_of(node.value(key), what)
                for n, v in zip(names, vals):
                    fixed = node.is_fixed(key)
                    flat.variables[n] = VarInfo(n, decl.kind, _number(v, what), fixed,
                                                decl.nominal, decl.unit, decl.doc, owner.path,
                                                given=fixed or key in node._values)
                    if decl.kind == "input":
                        input_owner_depth[n] = node.path.count(".") if node.path else -1
        if isinstance(node, Component):
            for key, src in node._input_sources.items():
                decl = type(node)._declarations[key]
                for k, n in enumerate(decl.scalar_names(node.prefix)):
                    flat.input_sources[n] = src if decl.shape is None else src[k]
            try:
                items = list(node.equations() or [])
            except ModelError:
                raise
            except Exception as exc:  # a bug in a user's equations(): say where
                raise ModelError(f"{node.describe()}.equations() raised {type(exc).__name__}: {exc}") from exc
            items += node._runtime_connections
            count = 0
            for item in _flat_items(items):
                if isinstance(item, Connection):
                    connections.append((node, item))
                elif isinstance(item, When):
                    item.origin = f"{node.describe()} when({item.condition})"
                    flat.whens.append(item)
                else:
                    count += 1
                    _residuals(item, f"{node.describe()} equation {count}: {_short(item)}", flat.equations)
            for sym, expr in (node.bindings() or {}).items():
                flat.bindings[sym] = sp.sympify(expr)

    _connection_equations(flat, connections, connectors, input_owner_depth)
    # an input whose source is an expression (of time and parameters) is part of the model's equations
    for n in list(flat.inputs):
        src = flat.input_sources.get(n)
        if isinstance(src, sp.Basic):
            flat.equations.append(FlatEquation(flat.symbol(n) - src, f"input '{n}' = {_short(src)}"))
            flat.inputs.remove(n)
            del flat.input_sources[n]
    return flat


def _flat_items(items):
    for item in items:
        if isinstance(item, (list, tuple)):
            yield from _flat_items(item)
        else:
            yield item


def _small(expr, limit=40):
    """True when the expression tree has at most ``limit`` nodes (cheap to print)."""
    try:
        for k, _ in enumerate(sp.preorder_traversal(expr)):
            if k >= limit:
                return False
    except TypeError:
        return False
    return True


def _short(item, n=70):
    """A short label of an equation for messages; big sides are elided unprinted (printing a large
    expression costs more than deriving it)."""
    if isinstance(item, sp.Equality):
        sides = [str(e) if _small(e) else "..." for e in (item.lhs, item.rhs)]
        s = f"{sides[0]} = {sides[1]}"
    elif isinstance(item, sp.Basic) and not _small(item):
        s = f"{type(item).__name__}(...)"
    else:
        s = str(item)
    return s if len(s) <= n else s[: n - 3] + "..."


class _UnionFind:
    def __init__(self):
        self.parent = {}

    def find(self, a):
        self.parent.setdefault(a, a)
        root = a
        while self.parent[root] != root:
            root = self.parent[root]
        while self.parent[a] != root:
            self.parent[a], a = root, self.parent[a]
        return root

    def union(self, a, b):
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[rb] = ra


def _connection_equations(flat, connections, connectors, input_owner_depth):
    uf = _UnionFind()
    port_of = {}
    signal_uf = _UnionFind()
    for comp, conn in connections:
        keys = []
        for e in conn.elements:
            if isinstance(e, Connector):
                if not _within(e, comp):
                    raise ModelError(f"{comp.describe()} connects {e.describe()}, which is neither its own "
                                     f"port nor a port of one of its parts")
                role = "outside" if e._parent is comp else "inside"
                key = (id(e), role)
                port_of[key] = e
                keys.append(key)
            else:
                elems = list(e) if isinstance(e, sp.MatrixBase) else [e]
                for sym in elems:
                    if sym.name not in flat.variables or flat.variables[sym.name].kind not in ("input", "output"):
                        raise ModelError(f"{comp.describe()}: connect() of signals needs Input/Output "
                                         f"declarations; '{sym}' is not one")
                keys.append(elems)
        if isinstance(keys[0], tuple):
            for k in keys[1:]:
                uf.union(keys[0], k)
        else:
            width = {len(k) for k in keys}
            if len(width) != 1:
                raise ModelError(f"{comp.describe()}: {conn} joins signals of different sizes")
            for k in keys[1:]:
                for a, b in zip(keys[0], k):
                    signal_uf.union(a.name, b.name)
    for c in connectors:
        uf.find((id(c), "inside"))
    sets: dict = {}
    for key in list(uf.parent):
        if key in port_of or key[1] == "inside":
            sets.setdefault(uf.find(key), []).append(key)
    by_id = {id(c): c for c in connectors}
    for members in sets.values():
        members.sort(key=lambda k: (by_id[k[0]].path, k[1]))
        ports = [(by_id[k[0]], 1 if k[1] == "inside" else -1) for k in members]
        label = "connect(" + ", ".join(p.path + ("" if s > 0 else " (outside)") for p, s in ports) + ")"
        first = ports[0][0]
        for key, decl in type(first)._declarations.items():
            for idx in range(len(decl.scalar_names(first.prefix))):
                syms = [flat.symbol(decl.scalar_names(p.prefix)[idx]) for p, _ in ports]
                if decl.kind == "flow":
                    total = sum(s * sym for sym, (_, s) in zip(syms, ports))
                    what = "flow balance" if len(ports) > 1 else "unconnected port: zero flow"
                    flat.equations.append(FlatEquation(total, f"{label} {what} {key}"))
                else:
                    for other in syms[1:]:
                        flat.equations.append(FlatEquation(syms[0] - other, f"{label} equal {key}"))
    # signals: connected groups are equal; a group without an Output is driven by its outermost Input
    groups: dict[str, list[str]] = {}
    for name in list(signal_uf.parent):
        groups.setdefault(signal_uf.find(name), []).append(name)
    driven = set()
    for names in groups.values():
        names.sort()
        for other in names[1:]:
            flat.equations.append(FlatEquation(flat.symbol(names[0]) - flat.symbol(other),
                                               f"connect({names[0]}, {other})"))
        inputs = [n for n in names if flat.variables[n].kind == "input"]
        outputs = [n for n in names if flat.variables[n].kind == "output"]
        if outputs:
            driven.update(inputs)
        elif inputs:
            source = min(inputs, key=lambda n: (input_owner_depth[n], n))
            driven.update(n for n in inputs if n != source)
    flat.inputs = [n for n, v in flat.variables.items() if v.kind == "input" and n not in driven]
