"""acausal: Modelica-style acausal component models in Python, compiled to index-1 DAEs.

Components declare ports and sympy equations; ``compile`` flattens, eliminates aliases, reduces the
index, sorts and tears the system, generates code and returns a CompiledModel to simulate or linearize.
"""

from .component import Component, Connection, Connector, connect
from .declare import Eq, Flow, Input, ModelError, Output, Parameter, Potential, Variable, der, time
from .flatten import when
from .model import CompiledModel, SimulationError, compile_model
from .result import Result

compile = compile_model  # noqa: A001 - acausal.compile(model) mirrors model.compile()

__all__ = ["Eq", "Component", "Connector", "Connection", "connect", "Parameter", "Variable", "Potential", "Flow",
           "Input", "Output", "der", "time", "when", "ModelError", "SimulationError", "CompiledModel",
           "compile", "compile_model", "Result"]
