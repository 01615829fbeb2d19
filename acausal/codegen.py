"""Code generation: the symbolic system becomes one Python module of scalar, allocation-free functions.

Every function has the signature ``fn(t, x, z, p, u, out)`` and writes into ``out``. The same source runs
as plain Python (the fast-to-build default) or compiled by numba (``backend="numba"``, cached on disk).
Arguments: x states, z tearing (iteration) variables, p parameters followed by event modes, u inputs
followed by input derivatives.

Jacobians are sparse: ``f_x`` is generated as the values of its structural non-zeros, whose (row, col)
pattern is stored beside the code; with tearing variables the total Jacobian is assembled at run time
as ``f_x - f_z g_z^-1 g_x``.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import pickle
import sys
import tempfile
from pathlib import Path

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from .declare import time

GENERATOR_VERSION = "1"


class _Printer(PythonCodePrinter):
    def __init__(self, names):
        super().__init__({"fully_qualified_modules": True, "inline": True, "allow_unknown_functions": False})
        self._names = names

    def _print_Symbol(self, expr):
        name = self._names.get(expr)
        if name is None:
            raise KeyError(f"code generation: no argument for symbol {expr}")
        return name

    def _print_Rational(self, expr):
        return f"({float(expr.p) / float(expr.q)!r})"

    def _print_Integer(self, expr):
        return f"{float(expr)!r}" if abs(int(expr)) < 2**53 else super()._print_Integer(expr)

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.args
        if exp == sp.S.Half:
            return f"math.sqrt({self._print(base)})"
        if exp == -sp.S.Half:
            return f"(1.0/math.sqrt({self._print(base)}))"
        if exp.is_Integer and 1 < abs(int(exp)) <= 4:
            b = self.parenthesize(base, 100)
            prod = "*".join([b] * abs(int(exp)))
            return f"({prod})" if exp > 0 else f"(1.0/({prod}))"
        return f"({self.parenthesize(base, 100)}**{self.parenthesize(exp, 100)})"


def _arg_names(sys_):
    names = {time: "t"}
    for i, s in enumerate(sys_.states):
        names[s] = f"x[{i}]"
    for i, s in enumerate(sys_.z):
        names[s] = f"z[{i}]"
    for i, s in enumerate(list(sys_.params) + list(sys_.modes)):
        names[s] = f"p[{i}]"
    for i, s in enumerate(sys_.inputs):
        names[s] = f"u[{i}]"
    return names


def _function(name, exprs, printer, indices=None):
    """Source of one function writing exprs into out (at indices, or 0..n-1), with CSE."""
    lines = [f"def {name}(t, x, z, p, u, out):"]
    exprs = [sp.sympify(e) for e in exprs]
    if exprs:
        repl, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("_c"), optimizations=None)
        for sym, val in repl:
            printer._names[sym] = str(sym)
            lines.append(f"    {sym} = {printer.doprint(val)}")
        for k, e in enumerate(reduced):
            idx = k if indices is None else indices[k]
            lines.append(f"    out[{idx}] = {printer.doprint(e)}")
    lines.append("    return out")
    return "\n".join(lines)


def _sparse_partials(exprs, wrt):
    """Structural non-zeros of d exprs / d wrt: rows, cols, values."""
    pos = {s: j for j, s in enumerate(wrt)}
    rows, cols, vals = [], [], []
    for i, e in enumerate(exprs):
        for s in sorted(e.free_symbols & set(pos), key=lambda s: pos[s]):
            d = sp.diff(e, s)
            if d != 0:
                rows.append(i)
                cols.append(pos[s])
                vals.append(d)
    return rows, cols, vals


def generate(sys_):
    """Return (source, metadata) for a SymbolicSystem."""
    printer = _Printer(_arg_names(sys_))
    x, z, u = sys_.states, sys_.z, sys_.inputs
    parts = ["import math", "import numpy as np", ""]
    meta = {}
    parts.append(_function("rhs", sys_.f, printer))
    fr, fc, fv = _sparse_partials(sys_.f, x)
    meta["fx_pattern"] = (fr, fc)
    parts.append(_function("f_x", fv, printer))
    gz_r, gz_c, gz_v = _sparse_partials(sys_.g, z)
    gx_r, gx_c, gx_v = _sparse_partials(sys_.g, x)
    fz_r, fz_c, fz_v = _sparse_partials(sys_.f, z)
    meta.update(gz_pattern=(gz_r, gz_c), gx_pattern=(gx_r, gx_c), fz_pattern=(fz_r, fz_c))
    parts.append(_function("g", sys_.g, printer))
    parts.append(_function("g_z", gz_v, printer))
    parts.append(_function("g_x", gx_v, printer))
    parts.append(_function("f_z", fz_v, printer))
    fu_r, fu_c, fu_v = _sparse_partials(sys_.f, u)
    gu_r, gu_c, gu_v = _sparse_partials(sys_.g, u)
    meta.update(fu_pattern=(fu_r, fu_c), gu_pattern=(gu_r, gu_c))
    parts.append(_function("f_u", fu_v, printer))
    parts.append(_function("g_u", gu_v, printer))
    obs_names = list(sys_.observed)
    parts.append(_function("observed", [sys_.observed[n] for n in obs_names], printer))
    meta["observed_names"] = obs_names
    parts.append(_function("zero_crossings", sys_.zero_crossings, printer))
    parts.append(_function("when_conditions", [w.condition for w in sys_.whens], printer))
    flat_reinit = [v for w in sys_.whens for _, v in w.reinit]
    parts.append(_function("reinit_values", flat_reinit, printer))
    meta["reinit_targets"] = [[sys_.states.index(s) for s, _ in w.reinit] for w in sys_.whens]
    return "\n\n".join(parts) + "\n", meta


FUNCTIONS = ("rhs", "f_x", "g", "g_z", "g_x", "f_z", "f_u", "g_u", "observed", "zero_crossings",
             "when_conditions", "reinit_values")


def cache_dir() -> Path:
    root = os.environ.get("ACAUSAL_CACHE_DIR")
    path = Path(root) if root else Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "acausal"
    path.mkdir(parents=True, exist_ok=True)
    return path


def flat_hash(flat, options) -> str:
    h = hashlib.sha256()
    h.update(f"acausal-codegen-{GENERATOR_VERSION}\n".encode())
    h.update(repr(sorted(options.items())).encode())
    for n, v in flat.variables.items():
        h.update(f"v {n} {v.kind} {v.fixed} {v.given}\n".encode())
    for n in flat.parameters:
        h.update(f"p {n}\n".encode())
    for n in flat.inputs:
        h.update(f"u {n}\n".encode())
    for e in flat.equations:
        h.update(f"e {sp.srepr(e.expr)}\n".encode())
    for w in flat.whens:
        h.update(f"w {sp.srepr(w.condition)} {w.direction} {[(sp.srepr(a), sp.srepr(b)) for a, b in w.reinit]}\n"
                 .encode())
    for s, e in flat.bindings.items():
        h.update(f"b {s} {sp.srepr(e)}\n".encode())
    return h.hexdigest()[:32]


def atomic_write(path: Path, data: bytes):
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def store(key: str, source: str, meta: dict):
    d = cache_dir()
    atomic_write(d / f"m_{key}.py", source.encode())
    atomic_write(d / f"m_{key}.pkl", pickle.dumps(meta))


def load_cached(key: str):
    d = cache_dir()
    src, pkl = d / f"m_{key}.py", d / f"m_{key}.pkl"
    if not (src.exists() and pkl.exists()):
        return None
    try:
        return src.read_text(), pickle.loads(pkl.read_bytes())
    except Exception:  # noqa: BLE001 - a damaged cache entry is rebuilt
        return None


def load_functions(key: str, source: str, backend: str):
    """Make the callables from the source: exec for 'python', a file-backed module for 'numba'."""
    if backend == "python":
        ns: dict = {}
        exec(compile(source, f"<acausal model {key}>", "exec"), ns)
        return {n: ns[n] for n in FUNCTIONS}
    if backend == "numba":
        try:
            import numba
        except ImportError as exc:
            raise ImportError("backend='numba' needs numba: pip install 'acausal[fast]'") from exc
        path = cache_dir() / f"m_{key}.py"
        if not path.exists() or path.read_text() != source:
            atomic_write(path, source.encode())
        modname = f"acausal_model_{key}"
        spec = importlib.util.spec_from_file_location(modname, path)
        mod = importlib.util.module_from_spec(spec)
        sys.modules[modname] = mod
        spec.loader.exec_module(mod)
        return {n: numba.njit(cache=True, fastmath=False)(getattr(mod, n)) for n in FUNCTIONS}
    raise ValueError(f"unknown backend {backend!r}; choose 'python' or 'numba'")
