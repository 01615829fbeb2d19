"""From a FlatModel to an index-1 system: x' = f(t, x, z, p, u) with 0 = g(t, x, z, p, u).

Steps: derivatives and events made explicit, aliases eliminated, balance and singularity checked,
Pantelides index reduction with dummy derivatives, BLT ordering, explicit solution of every scalar block
that is linear in its unknown, tearing of the rest. What is left to iterate on at run time is the small
vector z of tearing variables; every other variable is an explicit expression ("observed").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from .declare import Der, ModelError, time
from .diagnose import balance_error, singular_error
from .flatten import FlatModel, When
from .structure.alias import eliminate_aliases
from .structure.index import dummy_derivatives, pantelides
from .structure.matching import blt, maximum_matching
from .structure.tearing import tear

_EVENT_FUNCS = (sp.Abs, sp.sign, sp.Max, sp.Min, sp.Heaviside)


@dataclass
class SymbolicSystem:
    name: str
    states: list
    z: list
    params: list
    param_values: list
    modes: list
    zero_crossings: list
    zero_crossing_origins: list
    inputs: list                 # external input symbols, then input-derivative symbols
    input_base: list             # for each input symbol: (base input name, derivative order)
    f: list
    g: list
    observed: dict               # variable name -> expression of (t, x, z, p, m, u)
    start: dict                  # symbol -> start value (states, z)
    whens: list = field(default_factory=list)
    nominal: dict = field(default_factory=dict)
    input_sources: dict = field(default_factory=dict)
    param_info: dict = field(default_factory=dict)
    units: dict = field(default_factory=dict)
    docs: dict = field(default_factory=dict)
    stats: dict = field(default_factory=dict)


class _Derivatives:
    """Registry of derivative symbols: der(x), der(der(x)), ..."""

    def __init__(self):
        self.of: dict = {}
        self.base: dict = {}     # derivative symbol -> (base symbol, order)

    def get(self, sym):
        d = self.of.get(sym)
        if d is None:
            d = sp.Symbol(f"der({sym.name})", real=True)
            self.of[sym] = d
            base, order = self.base.get(sym, (sym, 0))
            self.base[d] = (base, order + 1)
        return d

    def order(self, sym):
        return self.base.get(sym, (sym, 0))[1]


class _Builder:
    def __init__(self, flat: FlatModel):
        self.flat = flat
        self.ders = _Derivatives()
        self.var_syms = {n: flat.symbol(n) for n, v in flat.variables.items() if n not in set(flat.inputs)}
        self.input_syms = {n: flat.symbol(n) for n in flat.inputs}
        self.param_syms = {n: flat.symbol(n) for n in flat.parameters}
        self.var_set = set(self.var_syms.values())
        self.input_set = set(self.input_syms.values())
        self.modes: list = []
        self.zc: list = []
        self.zc_origin: list = []
        self._zc_index: dict = {}

    # -- preprocessing ---------------------------------------------------------------------------
    def bound_params(self):
        binds = {}
        for sym, expr in self.flat.bindings.items():
            if sym.name not in self.flat.parameters:
                raise ModelError(f"bindings(): '{sym}' is not a parameter of the model")
            binds[sym] = expr
        for _ in range(len(binds) + 1):
            changed = False
            for sym, expr in binds.items():
                new = expr.xreplace(binds)
                if new != expr:
                    binds[sym], changed = new, True
            if not changed:
                break
        else:
            raise ModelError("bindings(): circular parameter bindings among "
                             + ", ".join(str(s) for s in binds))
        return binds

    def total_derivative(self, expr):
        out = sp.diff(expr, time) if expr.has(time) else sp.S.Zero
        for s in expr.free_symbols:
            if s in self.var_set or s in self.ders.base or s in self.input_set:
                out += sp.diff(expr, s) * self.ders.get(s)
        return out

    def _expand_der(self, d):
        arg = d.args[0]
        if isinstance(arg, sp.Symbol):
            if arg in self.var_set or arg in self.ders.base or arg in self.input_set:
                return self.ders.get(arg)
            if arg == time:
                return sp.S.One
            return sp.S.Zero       # parameters and modes are constant in time
        return self.total_derivative(arg)

    def _mode_for(self, rel, origin):
        if isinstance(rel, (sp.Eq, sp.Ne)):
            raise ModelError(f"{origin}: equality tests ({rel}) cannot trigger events; use an inequality")
        zc = rel.lhs - rel.rhs
        k = self._zc_index.get(zc)
        if k is None:
            k = len(self.zc)
            self._zc_index[zc] = k
            self.zc.append(zc)
            self.zc_origin.append(f"{origin}: {rel}")
            self.modes.append(sp.Symbol(f"mode[{k}]", real=True))
        m = self.modes[k]
        return sp.Gt(m, sp.Rational(1, 2)) if isinstance(rel, (sp.Gt, sp.Ge)) else sp.Lt(m, sp.Rational(1, 2))

    def prepare(self, expr, origin, binds):
        expr = sp.sympify(expr)
        if binds:
            expr = expr.xreplace(binds)
        if expr.has(*_EVENT_FUNCS):
            expr = expr.replace(lambda e: isinstance(e, _EVENT_FUNCS), lambda e: e.rewrite(sp.Piecewise))
        if expr.has(sp.Piecewise):
            def conv(pw):
                pairs = []
                for e, c in pw.args:
                    if c is not sp.true:
                        rels = c.atoms(sp.core.relational.Relational)
                        c = c.xreplace({r: self._mode_for(r, origin) for r in rels})
                    pairs.append((e, c))
                return sp.Piecewise(*pairs, evaluate=False)
            expr = expr.replace(lambda e: isinstance(e, sp.Piecewise), conv)
        if expr.has(Der):
            expr = expr.replace(lambda e: isinstance(e, Der), self._expand_der)
        bad = [s for s in expr.free_symbols
               if s not in self.var_set and s not in self.input_set and s.name not in self.flat.parameters
               and s != time and s not in self.ders.base and not s.name.startswith("mode[")]
        if bad:
            raise ModelError(f"{origin}: unknown symbol(s) {', '.join(sorted(map(str, bad)))}; use the "
                             f"component's declarations (self.x) rather than new sympy symbols")
        return expr


def build_system(flat: FlatModel) -> SymbolicSystem:
    b = _Builder(flat)
    binds = b.bound_params()
    eqs = [(b.prepare(e.expr, e.origin, binds), e.origin) for e in flat.equations]
    whens = []
    for w in flat.whens:
        cond = b.prepare(w.condition, w.origin, binds)
        reinit = []
        for s, v in w.reinit:
            if s not in b.var_set:
                raise ModelError(f"{w.origin}: reinit target '{s}' is not a variable")
            reinit.append((s, b.prepare(v, w.origin, binds)))
        whens.append(When(cond, reinit, w.direction, w.origin))
    params = [s for n, s in b.param_syms.items() if s not in binds]
    known_syms = set(params) | b.input_set | {time}

    # -- aliases ------------------------------------------------------------------------------
    differentiated = set(b.ders.of)
    kind_rank = {"potential": 0, "variable": 1, "output": 2, "input": 3, "flow": 4}

    def priority(sym):
        info = flat.variables[sym.name]
        return (0 if sym in differentiated else 1, 0 if info.fixed else 1, kind_rank.get(info.kind, 5),
                sym.name.count("."), sym.name)

    def is_known_expr(expr):
        return all(s in known_syms or s.name.startswith("mode[") for s in expr.free_symbols)

    alias_subs, kept, _ = eliminate_aliases(eqs, b.var_set, priority, is_known_expr)
    for d in sorted(list(b.ders.base), key=b.ders.order):
        base = next(k for k, v in b.ders.of.items() if v == d)
        if base in alias_subs:
            alias_subs[d] = b.total_derivative(alias_subs[base]).xreplace(alias_subs)
    eqs = [(e.xreplace(alias_subs), o) for e, o in kept]
    whens = [When(w.condition.xreplace(alias_subs), [(alias_subs.get(s, s), v.xreplace(alias_subs))
                                                     for s, v in w.reinit], w.direction, w.origin)
             for w in whens]
    for w in whens:
        for s, _ in w.reinit:
            if not isinstance(s, sp.Symbol):
                raise ModelError(f"{w.origin}: reinit target is fixed by an alias to {s}")
    zc = [z.xreplace(alias_subs) for z in b.zc]

    # -- the structural system ------------------------------------------------------------------
    sysm = _StructSystem(b, eqs, alias_subs)
    n_unknown = sum(1 for v in range(len(sysm.variables)) if v not in sysm.der_var)
    if len(sysm.equations) != n_unknown:
        raise balance_error(flat, sysm, n_unknown)
    sysm.check_singular()
    pantelides(sysm)
    values = _start_values(flat, b, params, alias_subs)
    dummies = dummy_derivatives(sysm, lambda rows, cols: sysm.numeric_jacobian(rows, cols, values))
    states = [v for v, d in sorted(sysm.der_var.items()) if d not in dummies]
    unknowns = [v for v in range(len(sysm.variables)) if v not in set(states)]
    return _solve_blocks(flat, b, sysm, states, unknowns, params, alias_subs, zc, whens, values, binds)


class _StructSystem:
    """Equations and unknowns with derivative links, for Pantelides and state selection."""

    def __init__(self, b: _Builder, eqs, alias_subs):
        self.b = b
        base_vars = [s for s in b.var_syms.values() if s not in alias_subs]
        ders = [d for d in b.ders.base if d not in alias_subs]
        self.variables = base_vars + sorted(ders, key=lambda d: (b.ders.order(d), d.name))
        self.index = {s: i for i, s in enumerate(self.variables)}
        self.der_var = {}
        for base, d in b.ders.of.items():
            if base in self.index and d in self.index:
                self.der_var[self.index[base]] = self.index[d]
        self.equations = [e for e, _ in eqs]
        self.origins = [o for _, o in eqs]
        self.incidence = [self._inc(e) for e in self.equations]
        self.der_eq: dict[int, int] = {}

    def _inc(self, expr):
        return {self.index[s] for s in expr.free_symbols if s in self.index}

    def origin(self, e):
        return self.origins[e]

    def order(self, v):
        return self.b.ders.order(self.variables[v])

    def differentiate_var(self, v):
        d = self.b.ders.get(self.variables[v])
        if d not in self.index:
            self.index[d] = len(self.variables)
            self.variables.append(d)
        self.der_var[v] = self.index[d]
        return self.index[d]

    def differentiate_eq(self, e):
        new = self.b.total_derivative(self.equations[e])
        for s in new.free_symbols:
            if s in self.b.ders.base and s not in self.index:
                self.index[s] = len(self.variables)
                self.variables.append(s)
                base = next(k for k, v in self.b.ders.of.items() if v == s)
                self.der_var[self.index[base]] = self.index[s]
        self.equations.append(new)
        self.origins.append(f"d/dt of ({self.origins[e]})")
        self.incidence.append(self._inc(new))
        self.der_eq[e] = len(self.equations) - 1
        return self.der_eq[e]

    def keeps_state(self, v):
        """True when v is the derivative of a variable whose start value the user gave."""
        base, order = self.b.ders.base.get(self.variables[v], (None, 0))
        if base is None or order != 1:
            return False
        info = self.b.flat.variables.get(base.name)
        return bool(info is not None and info.given)

    def class_of(self, v):
        base, _ = self.b.ders.base.get(self.variables[v], (self.variables[v], 0))
        return self.index.get(base, v)

    def check_singular(self):
        classes = sorted({self.class_of(v) for v in range(len(self.variables))})
        cid = {c: i for i, c in enumerate(classes)}
        inc = [{cid[self.class_of(v)] for v in vs} for vs in self.incidence]
        var_of_eq, eq_of_var = maximum_matching(inc, len(classes))
        if min(var_of_eq, default=0) < 0 or min(eq_of_var, default=0) < 0:
            raise singular_error(self, inc, [self.variables[c] for c in classes], var_of_eq, eq_of_var)

    def numeric_jacobian(self, rows, cols, values):
        import numpy as np
        jac = np.zeros((len(rows), len(cols)))
        col = {self.variables[v]: j for j, v in enumerate(cols)}
        for i, e in enumerate(rows):
            expr = self.equations[e]
            for s in expr.free_symbols & set(col):
                dv = sp.diff(expr, s)
                if dv != 0:
                    jac[i, col[s]] = float(dv.xreplace(values).evalf())
        return jac


def _start_values(flat, b, params, alias_subs):
    values = {}
    for n, s in b.param_syms.items():
        v = flat.parameters[n].value
        values[s] = v if not isinstance(v, sp.Basic) else float(v.xreplace(values))
    for n, s in b.var_syms.items():
        values[s] = float(flat.variables[n].start)
    for n, s in b.input_syms.items():
        values[s] = _input_value_at(flat.input_sources.get(n), 0.0)
    for d in b.ders.base:
        values.setdefault(d, 0.0)
    values[time] = 0.0
    for s, e in alias_subs.items():
        if s in b.var_set and not (flat.variables[s.name].fixed):
            try:
                values[s] = float(e.xreplace(values))
            except (TypeError, ValueError):
                pass
    for k, z in enumerate(b.zc):
        try:
            values[b.modes[k]] = 1.0 if float(z.xreplace(values)) > 0 else 0.0
        except (TypeError, ValueError):
            values[b.modes[k]] = 0.0
    return values


def _input_value_at(src, t):
    if src is None:
        return 0.0
    try:
        if isinstance(src, sp.Basic):
            return float(src.xreplace({time: t}))
        if callable(src):
            return float(src(t))
        import numpy as np
        arr = np.asarray(src, dtype=float)
        return float(np.interp(t, arr[:, 0], arr[:, 1]))
    except Exception:  # noqa: BLE001 - only a guess for state selection
        return 0.0


def _linear_solution(expr, v):
    """v from expr == 0 when expr is linear in v (with a coefficient free of v), else None."""
    terms = expr.args if expr.is_Add else (expr,)
    coef, rest, simple = [], [], True
    for term in terms:          # fast path: every term is v times factors free of v, or free of v
        if term == v:
            coef.append(sp.S.One)
        elif term.is_Mul and v in term.args:
            others = [a for a in term.args if a != v]
            if any(a.has(v) for a in others):
                simple = False
                break
            coef.append(sp.Mul(*others))
        elif term.has(v):
            simple = False
            break
        else:
            rest.append(term)
    if simple and coef:
        # -rest/coef built without distributing the sign over the sum (sympy's evaluated negation rebuilds
        # every term: a third of the block solution's time on large models)
        parts = [sp.S.NegativeOne, sp.Add(*rest)]
        den = sp.Add(*coef)
        if den != 1:
            parts.append(sp.Pow(den, -1))
        return sp.Mul(*parts, evaluate=False) if rest else sp.S.Zero
    coef = sp.diff(expr, v)
    if coef == 0 or coef.has(v):
        return None
    rest = expr.xreplace({v: 0})
    return -rest / coef


def _solve_blocks(flat, b, sysm, states, unknowns, params, alias_subs, zc, whens, values, binds):
    inc = sysm.incidence
    uidx = {v: k for k, v in enumerate(unknowns)}
    inc_u = [{uidx[v] for v in vs if v in uidx} for vs in inc]
    var_of_eq, eq_of_var = maximum_matching(inc_u, len(unknowns))
    if min(var_of_eq, default=0) < 0:
        raise singular_error(sysm, inc_u, [sysm.variables[v] for v in unknowns], var_of_eq, eq_of_var)
    blocks = blt(inc_u, var_of_eq)
    sub: dict = {}
    z_syms, g_exprs, g_origin = [], [], []
    n_linear_blocks = n_torn = 0
    for blk in blocks:
        bvars = [var_of_eq[e] for e in blk]
        if len(blk) == 1:
            e, u = blk[0], bvars[0]
            sym = sysm.variables[unknowns[u]]
            expr = sysm.equations[e].xreplace(sub)
            sol = _linear_solution(expr, sym)
            if sol is not None:
                sub[sym] = sol
                continue
            z_syms.append(sym)
            g_exprs.append(expr)
            g_origin.append(sysm.origins[e])
            continue
        n_torn += 1

        def solvable(e, u):
            sym = sysm.variables[unknowns[u]]
            return _linear_solution(sysm.equations[e], sym) is not None

        assigns, tears, residuals = tear(blk, bvars, inc_u, solvable)
        local = dict(sub)
        for u in tears:
            sym = sysm.variables[unknowns[u]]
            z_syms.append(sym)
        for e, u in assigns:
            sym = sysm.variables[unknowns[u]]
            local[sym] = _linear_solution(sysm.equations[e].xreplace(local), sym)
        for e in residuals:
            g_exprs.append(sysm.equations[e].xreplace(local))
            g_origin.append(sysm.origins[e])
        for _, u in assigns:
            sym = sysm.variables[unknowns[u]]
            sub[sym] = local[sym]
    g_z_free = all(not sp.diff(gx, zz).has(*z_syms) for gx in g_exprs for zz in z_syms) if z_syms else True
    if g_z_free and z_syms:
        n_linear_blocks = n_torn
    state_syms = [sysm.variables[v] for v in states]
    f = [sub.get(sysm.variables[sysm.der_var[v]], sysm.variables[sysm.der_var[v]]) for v in states]
    observed = {}
    for n in list(flat.variables):
        if n in b.input_syms:
            continue
        s = b.var_syms[n]
        if s in alias_subs:
            observed[n] = alias_subs[s].xreplace(sub)
        else:
            observed[n] = sub.get(s, s)
    for d in sysm.variables:
        if d in b.ders.base and d.name not in observed:
            observed[d.name] = sub.get(d, d)
    for d, e in alias_subs.items():
        if d in b.ders.base:
            observed[d.name] = e.xreplace(sub)
    zc_final = [z.xreplace(sub) for z in zc]
    whens_final = [When(w.condition.xreplace(sub), [(s, v.xreplace(sub)) for s, v in w.reinit],
                        w.direction, w.origin) for w in whens]
    for w in whens_final:
        for s, _ in w.reinit:
            if s not in state_syms:
                raise ModelError(f"{w.origin}: reinit of '{s}', which is not a state of the compiled model "
                                 f"(states: {', '.join(x.name for x in state_syms)})")
    input_syms = [b.input_syms[n] for n in flat.inputs]
    input_base = [(n, 0) for n in flat.inputs]
    for d, (base, order) in b.ders.base.items():
        if base in b.input_set:
            input_syms.append(d)
            input_base.append((base.name, order))
    start = {s: values.get(s, 0.0) for s in state_syms + z_syms}
    for s in z_syms:
        if s in b.ders.base:
            start[s] = 0.0
    p_vals = [values[s] for s in params]
    info = {n: flat.parameters[n] for n in (s.name for s in params)}
    return SymbolicSystem(
        name=flat.name, states=state_syms, z=z_syms, params=params, param_values=p_vals, modes=b.modes,
        zero_crossings=zc_final, zero_crossing_origins=b.zc_origin, inputs=input_syms,
        input_base=input_base, f=f, g=g_exprs, observed=observed, start=start, whens=whens_final,
        nominal={s: flat.variables[s.name].nominal if s.name in flat.variables else 1.0 for s in state_syms},
        input_sources=dict(flat.input_sources), param_info=info,
        units={n: v.unit for n, v in flat.variables.items()},
        docs={n: v.doc for n, v in flat.variables.items()},
        stats=dict(equations=len(flat.equations), aliases=len(alias_subs), blocks=len(blocks),
                   torn_blocks=n_torn, linear_loops=n_linear_blocks, iteration_vars=len(z_syms),
                   differentiated=len(sysm.der_eq), g_origin=g_origin,
                   g_linear=bool(g_z_free)))
