"""Declarations a component or connector makes: parameters, variables, connector members, signals.

A declaration is a class attribute. Read on an instance it gives the sympy symbol (or a 3-vector
``sympy.Matrix`` of symbols when ``shape=3``) named by the instance's dotted path, so equations are
written with plain attribute access: ``sp.Eq(self.m * der(self.v), self.flange.f)``.
"""

from __future__ import annotations

import sympy as sp

#: The independent variable (time, s).
time = sp.Symbol("time", real=True)


class ModelError(Exception):
    """A model that cannot be compiled or simulated; the message names the parts at fault."""


class Der(sp.Function):
    """Unevaluated time derivative; the compiler expands it by the chain rule."""

    nargs = 1

    @classmethod
    def eval(cls, arg):
        if arg.is_number:
            return sp.S.Zero
        return None


def Eq(lhs, rhs):  # noqa: N802 - mirrors sympy.Eq
    """An equation lhs == rhs, built without sympy's attempt to decide it (much faster than sp.Eq)."""
    return sp.Eq(lhs, rhs, evaluate=False)


def der(arg):
    """Time derivative of a variable, an expression of variables, or a vector of them."""
    if isinstance(arg, sp.MatrixBase):
        return arg.applyfunc(Der)
    if isinstance(arg, (list, tuple)):
        return sp.Matrix(arg).applyfunc(Der)
    return Der(sp.sympify(arg))


class Declaration:
    """Base of all declarations: a unit, a one-line doc and an optional shape (scalar or 3-vector)."""

    kind = "variable"

    def __init__(self, *, unit: str = "1", doc: str = "", shape: int | None = None):
        if shape not in (None, 1) and (not isinstance(shape, int) or shape < 1):
            raise ModelError(f"shape must be a positive int or None, got {shape!r}")
        self.unit = unit
        self.doc = doc
        self.shape = None if shape in (None, 1) else shape
        self.name = None  # set by __set_name__

    def __set_name__(self, owner, name):
        self.name = name

    def scalar_names(self, prefix: str) -> list[str]:
        base = f"{prefix}{self.name}"
        if self.shape is None:
            return [base]
        return [f"{base}[{i}]" for i in range(self.shape)]

    def value_of(self, value, what: str):
        """Normalise a start value or parameter value to a list matching the shape."""
        if self.shape is None:
            return [value]
        if isinstance(value, (int, float)) or isinstance(value, sp.Expr):
            return [value] * self.shape
        vals = list(value)
        if len(vals) != self.shape:
            raise ModelError(f"{what}: expected {self.shape} values, got {len(vals)}")
        return vals

    def __get__(self, instance, owner=None):
        if instance is None:
            return self
        return instance._symbol_of(self)

    def __set__(self, instance, value):
        raise ModelError(
            f"'{self.name}' is a declaration; set its value with a keyword modifier, "
            f"e.g. {type(instance).__name__}({self.name}=...)")


class Parameter(Declaration):
    """A constant of the model; stays symbolic through compilation (changing it never recompiles)."""

    kind = "parameter"

    def __init__(self, value=0.0, *, unit: str = "1", doc: str = "", shape: int | None = None,
                 min: float | None = None, max: float | None = None):  # noqa: A002
        super().__init__(unit=unit, doc=doc, shape=shape)
        self.value = value
        self.min = min
        self.max = max


class Variable(Declaration):
    """A time-varying unknown. ``start`` is the initial value (a guess unless ``fixed``)."""

    kind = "variable"

    def __init__(self, start=0.0, *, fixed: bool = False, nominal: float = 1.0, unit: str = "1",
                 doc: str = "", shape: int | None = None):
        super().__init__(unit=unit, doc=doc, shape=shape)
        self.start = start
        self.fixed = fixed
        self.nominal = nominal


class Potential(Variable):
    """Connector member that connections set equal (position, pressure, voltage)."""

    kind = "potential"


class Flow(Variable):
    """Connector member that connections sum to zero; positive into the component."""

    kind = "flow"


class Input(Variable):
    """Causal input signal. Connected: set by the connection; unconnected at top level: a model input."""

    kind = "input"


class Output(Variable):
    """Causal output signal, computed by the component's equations."""

    kind = "output"


__all__ = ["Declaration", "Parameter", "Variable", "Potential", "Flow", "Input", "Output", "der", "Der", "Eq",
           "time", "ModelError"]
