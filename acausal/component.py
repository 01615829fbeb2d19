"""Component and Connector: hierarchy, naming, modifiers and connections.

Sub-components and connectors declared as class attributes are prototypes: every instance gets its own
deep copy, so ``class Car(Component): spring = Spring(c=1.0)`` gives each car its own spring. The dotted
path of an instance (``bogie1.airspring.chamber``) is set when it is attached to its parent; the root's
own name is only a label, so paths and result names start below it.
"""

from __future__ import annotations

import copy
import difflib

import sympy as sp

from .declare import Declaration, ModelError, Parameter, Variable


class _Node:
    """Common part of components and connectors: declarations, children, path."""

    _declarations: dict[str, Declaration] = {}
    _prototypes: dict[str, _Node] = {}

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        decls, protos = {}, {}
        for base in reversed(cls.__mro__):
            for key, val in vars(base).items():
                if isinstance(val, Declaration):
                    decls[key] = val
                    protos.pop(key, None)
                elif isinstance(val, _Node):
                    protos[key] = val
                    decls.pop(key, None)
        cls._declarations = decls
        cls._prototypes = protos

    def __init__(self, name: str | None = None, **modifiers):
        self._name = name
        self._parent: _Node | None = None
        self._values: dict[str, object] = {}   # parameter value / variable start overrides
        self._fixed: dict[str, bool] = {}
        self._children: dict[str, _Node] = {}
        for key, proto in type(self)._prototypes.items():
            self._attach(key, copy.deepcopy(proto))
        if modifiers:
            self.modify(**modifiers)

    # -- naming --------------------------------------------------------------------------------
    @property
    def name(self) -> str:
        return self._name or type(self).__name__

    @property
    def path(self) -> str:
        """Dotted path below the root ('' for the root)."""
        if self._parent is None:
            return ""
        parent = self._parent.path
        return f"{parent}.{self._name}" if parent else self._name

    @property
    def prefix(self) -> str:
        p = self.path
        return p + "." if p else ""

    def describe(self) -> str:
        """How error messages name this node: its path and class."""
        return f"'{self.path or self.name}' ({type(self).__name__})"

    def root(self) -> _Node:
        node = self
        while node._parent is not None:
            node = node._parent
        return node

    def _attach(self, key: str, child: _Node):
        if child._parent is not None and child._parent is not self:
            raise ModelError(f"{child.describe()} already belongs to {child._parent.describe()}; "
                             f"create a new instance for '{key}'")
        child._parent = self
        child._name = key
        self._children[key] = child
        object.__setattr__(self, key, child)

    def __deepcopy__(self, memo):
        new = object.__new__(type(self))
        memo[id(self)] = new
        for k, v in self.__dict__.items():
            if k == "_parent":
                new.__dict__[k] = None
            else:
                new.__dict__[k] = copy.deepcopy(v, memo)
        for key, child in new._children.items():
            child._parent = new
            new.__dict__[key] = child
        return new

    # -- symbols -------------------------------------------------------------------------------
    def _symbol_of(self, decl: Declaration):
        names = decl.scalar_names(self.prefix)
        syms = [sp.Symbol(n, real=True) for n in names]
        if decl.shape is None:
            return syms[0]
        return sp.Matrix(syms)

    # -- modifiers -----------------------------------------------------------------------------
    def modify(self, **modifiers):
        """Set parameter values and start values; ``child={...}`` or ``'child.x'`` reach below."""
        for key, value in modifiers.items():
            head, _, rest = key.partition(".")
            if rest:
                self._child_for_modifier(head).modify(**{rest: value})
                continue
            decls = type(self)._declarations
            if key in decls:
                decl = decls[key]
                if isinstance(decl, Parameter):
                    decl.value_of(value, f"{self.describe()}.{key}")
                    self._values[key] = value
                elif isinstance(value, dict):
                    unknown = set(value) - {"start", "fixed"}
                    if unknown:
                        raise ModelError(f"{self.describe()}: modifier for variable '{key}' accepts "
                                         f"'start' and 'fixed', not {sorted(unknown)}")
                    if "start" in value:
                        decl.value_of(value["start"], f"{self.describe()}.{key}")
                        self._values[key] = value["start"]
                    if "fixed" in value:
                        self._fixed[key] = bool(value["fixed"])
                else:
                    decl.value_of(value, f"{self.describe()}.{key}")
                    self._values[key] = value
            elif key in self._children and isinstance(value, dict):
                self._children[key].modify(**value)
            else:
                known = sorted(list(decls) + list(self._children))
                close = difflib.get_close_matches(key, known, n=3)
                hint = f" Did you mean {', '.join(repr(c) for c in close)}?" if close else ""
                raise ModelError(f"{self.describe()} has no parameter, variable or part '{key}'.{hint} "
                                 f"Known names: {', '.join(known) or '(none)'}")
        return self

    def _child_for_modifier(self, key):
        if key not in self._children:
            raise ModelError(f"{self.describe()} has no part '{key}' (parts: "
                             f"{', '.join(self._children) or 'none'})")
        return self._children[key]

    def value(self, key):
        """Current value (parameter) or start (variable) of a declaration of this node."""
        decl = type(self)._declarations[key]
        if key in self._values:
            return self._values[key]
        return decl.value if isinstance(decl, Parameter) else decl.start

    def is_fixed(self, key) -> bool:
        decl = type(self)._declarations[key]
        return self._fixed.get(key, getattr(decl, "fixed", False))

    def connectors(self):
        return [c for c in self._children.values() if isinstance(c, Connector)]

    def components(self):
        return [c for c in self._children.values() if isinstance(c, Component)]


class Connector(_Node):
    """A port: a bundle of potentials, flows and signals that ``connect`` joins."""

    def signature(self):
        return tuple((k, d.kind, d.shape) for k, d in sorted(type(self)._declarations.items()))

    def __repr__(self):
        return f"<{type(self).__name__} {self.path or self.name}>"


class Connection:
    """The statement ``connect(a, b, ...)``: potentials equal, flows summing to zero."""

    def __init__(self, elements):
        if len(elements) < 2:
            raise ModelError("connect() needs at least two ports or signals")
        self.elements = list(elements)
        kinds = {type(e).__name__ if isinstance(e, Connector) else "signal" for e in self.elements}
        connectors = [e for e in self.elements if isinstance(e, Connector)]
        if connectors and len(connectors) != len(self.elements):
            raise ModelError("connect() cannot join a port with a signal: "
                             + ", ".join(_element_name(e) for e in self.elements))
        if connectors:
            first = connectors[0]
            for other in connectors[1:]:
                if other.signature() != first.signature():
                    raise ModelError(
                        f"cannot connect {_element_name(first)} ({type(first).__name__}) to "
                        f"{_element_name(other)} ({type(other).__name__}): the ports are of different types "
                        f"({sorted(kinds)}); connect ports of the same type, or put a component between them")
        else:
            for e in self.elements:
                if not isinstance(e, (sp.Symbol, sp.MatrixBase)):
                    raise ModelError(f"connect() takes ports or signals (Input/Output), got {e!r}")

    def __repr__(self):
        return "connect(" + ", ".join(_element_name(e) for e in self.elements) + ")"


def _element_name(e):
    if isinstance(e, Connector):
        return e.path or e.name
    return str(e)


def connect(*elements) -> Connection:
    """Join ports (or causal signals); return the statement to list among a component's equations."""
    return Connection(elements)


class Component(_Node):
    """A model: declarations, parts (sub-components, connectors) and equations."""

    def __init__(self, name: str | None = None, **modifiers):
        self._runtime_connections: list[Connection] = []
        self._input_sources: dict[str, object] = {}
        super().__init__(name, **modifiers)

    def equations(self):
        """The component's equations: sympy Eq, expressions meaning == 0, vectors, connect(...)."""
        return []

    def bindings(self):
        """Parameters of parts defined by expressions of this component's parameters:
        ``{self.orifice.d: self.d_orifice}``. Bound parameters are no longer free parameters."""
        return {}

    def visuals(self):
        """Shapes to draw (acausal.viz.Visual), attached to this component's frames."""
        return []

    def all_visuals(self) -> list:
        """The visuals of this component and of every sub-component, in tree order."""
        out = list(self.visuals() or [])
        for child in self._children.values():
            if isinstance(child, Component):
                out += child.all_visuals()
        return out

    def add(self, name: str, part: _Node) -> _Node:
        """Add a sub-component or connector at run time; returns it."""
        if not isinstance(part, _Node):
            raise ModelError(f"{self.describe()}.add('{name}', ...): expected a Component or Connector, "
                             f"got {type(part).__name__}")
        if name in self._children or name in type(self)._declarations:
            raise ModelError(f"{self.describe()} already has a part or declaration named '{name}'")
        if not name.isidentifier():
            raise ModelError(f"{self.describe()}.add: '{name}' is not a valid name (use letters, digits, _)")
        self._attach(name, part)
        return part

    def connect(self, *elements) -> Connection:
        """Connect ports at run time, as if ``connect(...)`` were among this component's equations."""
        conn = Connection(elements)
        self._runtime_connections.append(conn)
        return conn

    def set_input(self, key: str, source):
        """Default source of an Input of this component: a sympy expression of time, a table or callable."""
        decl = type(self)._declarations.get(key)
        if decl is None or decl.kind != "input":
            raise ModelError(f"{self.describe()} has no Input '{key}'")
        self._input_sources[key] = source

    def compile(self, **options):
        from .model import compile_model
        return compile_model(self, **options)

    def __repr__(self):
        return f"<{type(self).__name__} {self.path or self.name}>"


__all__ = ["Component", "Connector", "Connection", "connect", "Parameter", "Variable"]
