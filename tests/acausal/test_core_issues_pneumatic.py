"""Core issues met while writing the pneumatic components (minimal reproductions, xfail until fixed)."""

import numpy as np
import sympy as sp

from acausal import Component, Parameter, Variable, der


class SqrtInInactiveBranch(Component):
    """dx/dt = k sqrt(1 - x) + sqrt(1 - x)^3 only while x < 1, else 0; starts in the inactive region x = 2."""

    k = Parameter(1.0)
    x = Variable(2.0)

    def equations(self):
        active = self.k * sp.sqrt(1 - self.x) + sp.sqrt(1 - self.x) ** 3
        return [sp.Eq(der(self.x), sp.Piecewise((active, self.x < 1), (0, True)))]


# fixed: restricted-domain functions print as numpy's (nan in an inactive branch, never an exception)
def test_piecewise_inactive_branch_is_not_evaluated():
    cm = SqrtInInactiveBranch(name="sqrt_branch").compile()
    res = cm.simulate(1.0)
    assert np.allclose(res["x"], 2.0)
