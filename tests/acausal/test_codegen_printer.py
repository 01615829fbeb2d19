"""The direct symengine printer of code generation (acausal/sebridge.py) against sympy's own evaluation."""

import math

import numpy as np
import pytest
import sympy as sp

from acausal.codegen import HELPER_SOURCE, _Printer, _to_sympy
from acausal.sebridge import SymengineCodePrinter, SympyToSymengine

a, b, c = sp.symbols("a b c", real=True)

CASES = [
    a + 2 * b - c / 3,
    a * b / (c ** 2 + 1),
    -a ** 3 + b ** -2 - (a + b) ** -1,
    sp.sqrt(a ** 2 + 1) - 1 / sp.sqrt(b ** 2 + 2) + (a ** 2 + 3) ** sp.Rational(1, 3) + (b ** 2 + 1) ** 7,
    sp.exp(-a) * sp.log(b ** 2 + 1) + sp.pi * sp.E,
    sp.sin(a) * sp.cos(b) + sp.tan(c / 10) + sp.tanh(a) + sp.atan(b) + sp.atan2(a, b + 5),
    sp.Abs(a - b) + sp.sign(c) + sp.Max(a, b, c) - sp.Min(a, 0.5),
    sp.Piecewise((a, a < b), (b ** 2, sp.And(b <= c, a > 0)), (c, sp.Or(c > 1, sp.Not(a < 0))), (0, True)),
    sp.Piecewise((1.5, sp.Eq(sp.floor(a), 1)), (-2, sp.Ne(b, 0.25)), (3, True)),
    sp.Float(-2.5) * a + sp.Integer(-3) + sp.Rational(-7, 4) * b,
    sp.erf(a) + sp.asinh(b),          # not known to the direct printer: the general path
]


_MODULE = {"math": math, "np": np}
exec(HELPER_SOURCE, _MODULE)     # noqa: S102 - the generated module's own helpers


def _evaluate(source, values):
    return eval(source, dict(_MODULE), dict(values))   # noqa: S307 - our own generated code


@pytest.mark.parametrize("k", range(len(CASES)))
def test_printed_source_evaluates_like_sympy(k):
    expr = CASES[k]
    safe = {s: __import__("symengine").Symbol(f"_a{i}") for i, s in enumerate((a, b, c))}
    names = {f"_a{i}": f"v{i}" for i in range(3)}
    to_se = SympyToSymengine(safe)
    general = _Printer(names)
    printer = SymengineCodePrinter(names, fallback=lambda e: general.doprint(_to_sympy(e)))
    source = printer.doprint(to_se(expr))
    rng = np.random.default_rng(k)
    points = list(rng.uniform(-2, 2, size=(40, 3))) + [np.array([1.2, 0.25, 0.0]), np.array([-1.0, 1.5, 1.0])]
    for va, vb, vc in points:
        want = float(expr.subs({a: va, b: vb, c: vc}).evalf())
        got = _evaluate(source, {"v0": va, "v1": vb, "v2": vc})
        assert got == pytest.approx(want, rel=1e-12, abs=1e-12), (source, va, vb, vc)


def test_infinities_and_nan_print_as_python():
    import symengine as se
    printer = SymengineCodePrinter({"_a0": "v0"}, fallback=str)
    v = se.Symbol("_a0")
    for expr, want in ((se.Max(v, -se.oo), 2.0), (se.Min(v, se.oo), 2.0), (se.RealDouble(float("inf")) + v, math.inf)):
        assert _evaluate(printer.doprint(expr), {"v0": 2.0}) == want
    assert math.isnan(_evaluate(printer.doprint(se.nan + v), {"v0": 2.0}))


def test_conversion_shares_repeated_subtrees():
    big = sp.sin(a * b + c) ** 2 + sp.cos(a * b + c)
    to_se = SympyToSymengine({})
    first = to_se(big)
    n = len(to_se.memo)
    assert __import__("symengine").expand(to_se(big * 2) - 2 * first) == 0
    assert len(to_se.memo) <= n + 3       # only the new product and its constant were converted


def test_helpers_give_nan_outside_their_domain_like_numpy():
    with np.errstate(all="ignore"):
        for v in (-2.0, -0.0, 0.0, 3.5, math.inf, math.nan):
            for name, ref in (("_sqrt", np.sqrt), ("_log", np.log), ("_sign", np.sign),
                              ("_pow", lambda x: np.power(x, 0.3))):
                got = _MODULE[name](v, 0.3) if name == "_pow" else _MODULE[name](v)
                np.testing.assert_equal(got, float(ref(v)), err_msg=f"{name}({v})")


def test_unknown_symbol_is_named():
    printer = SymengineCodePrinter({}, fallback=str)
    with pytest.raises(KeyError, match="no argument for symbol q"):
        printer.doprint(SympyToSymengine({})(sp.Symbol("q") + 1))
