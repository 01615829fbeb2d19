"""CompiledModel: the generated functions plus names, defaults and the numeric glue around them.

``compile_model`` flattens the component tree, looks the structure up in the disk cache by a hash of
the flat equations, and only when it is new runs the symbolic pipeline and code generation. Parameter
values and start values are read from the tree on every compile; they never enter the hash.
"""

from __future__ import annotations

import difflib
import time as _time

import numpy as np
import scipy.sparse as sps
import sympy as sp

from . import codegen
from .declare import ModelError
from .flatten import flatten

#: Number of symbolic compilations done in this process (tests use it to prove the cache works).
COMPILE_COUNT = 0


class SimulationError(ModelError):
    """The solver or a nonlinear solve failed; the message says when, and which variables."""


def compile_model(component, backend: str = "python", cache: bool = True, jit: str = "auto"):
    """Compile a component tree into a CompiledModel.

    ``backend``: "python" (exec'd source, builds at once) or "numba" (compiled on first use, kept in
    numba's disk cache). ``jit`` (numba only): "auto" compiles the per-step functions and the Jacobians
    up to a size (codegen.NUMBA_MAX_JACOBIAN_SOURCE; a large Jacobian can take minutes to compile),
    "all" compiles every function."""
    if backend not in ("python", "numba"):
        raise ModelError(f"unknown backend {backend!r}; choose 'python' or 'numba'")
    if jit not in ("auto", "all"):
        raise ModelError(f"jit={jit!r}: choose 'auto' (per-step functions and small Jacobians) or 'all'")
    global COMPILE_COUNT
    t0 = _time.perf_counter()
    flat = flatten(component)
    t_flat = _time.perf_counter() - t0
    key = codegen.flat_hash(flat, {"backend": "any"})
    hit = codegen.load_cached(key) if cache else None
    if hit is None:
        from .compiler import build_system
        sys_ = build_system(flat)
        t_sym = _time.perf_counter() - t0 - t_flat
        source, meta = codegen.generate(sys_)
        meta.update(_meta_of(sys_))
        meta["timing"] = dict(flatten=t_flat, symbolic=t_sym,
                              codegen=_time.perf_counter() - t0 - t_flat - t_sym)
        COMPILE_COUNT += 1
        if cache:
            codegen.store(key, source, meta)
        from_cache = False
    else:
        source, meta = hit
        from_cache = True
    fns = codegen.load_functions(key, source, backend, jit=jit)
    compiled = CompiledModel(flat, meta, fns, key=key, backend=backend, from_cache=from_cache, source=source)
    compiled.component = component
    return compiled


def _meta_of(sys_):
    return dict(
        name=sys_.name,
        state_names=[s.name for s in sys_.states],
        z_names=[s.name for s in sys_.z],
        parameter_names=[s.name for s in sys_.params],
        n_modes=len(sys_.modes),
        zero_crossing_origins=list(sys_.zero_crossing_origins),
        input_names=[s.name for s in sys_.inputs],
        input_base=list(sys_.input_base),
        when_directions=[w.direction for w in sys_.whens],
        when_origins=[w.origin for w in sys_.whens],
        stats=dict(sys_.stats),
        g_linear=sys_.stats.get("g_linear", True),
    )


class CompiledModel:
    """A compiled model: simulate it, linearize it, find its steady state."""

    def __init__(self, flat, meta, fns, key, backend, from_cache, source):
        self.flat = flat
        self.meta = meta
        self.fns = fns
        self.key = key
        self.backend = backend
        self.from_cache = from_cache
        self.source = source
        self.name = meta["name"]
        self.state_names = list(meta["state_names"])
        self.z_names = list(meta["z_names"])
        self.parameter_names = list(meta["parameter_names"])
        self.input_names = [n for n, (_, order) in zip(meta["input_names"], meta["input_base"]) if order == 0]
        self.observed_names = list(meta["observed_names"])
        self.n_states = len(self.state_names)
        self.nz = len(self.z_names)
        self.n_modes = meta["n_modes"]
        self._p_default = np.array([_param_value(flat, n) for n in self.parameter_names], dtype=float)
        fr, fc = meta["fx_pattern"]
        self._fx = (np.asarray(fr, dtype=np.int64), np.asarray(fc, dtype=np.int64))
        self._patterns = {k: (np.asarray(meta[k][0], dtype=np.int64), np.asarray(meta[k][1], dtype=np.int64))
                          for k in ("gz_pattern", "gx_pattern", "fz_pattern", "fu_pattern", "gu_pattern")}
        self._buf = {n: np.zeros(len(meta[p][0])) for n, p in
                     (("f_x", "fx_pattern"), ("g_z", "gz_pattern"), ("g_x", "gx_pattern"),
                      ("f_z", "fz_pattern"), ("f_u", "fu_pattern"), ("g_u", "gu_pattern"))}
        self._obs_index = {n: i for i, n in enumerate(self.observed_names)}

    def visuals(self) -> list:
        """The shapes every component of the model declares (acausal.viz.Visual), for viz.record/serve."""
        component = getattr(self, "component", None)
        return [] if component is None else component.all_visuals()

    # -- names and defaults ---------------------------------------------------------------------
    @property
    def stats(self):
        return dict(self.meta["stats"], timing=self.meta.get("timing"), from_cache=self.from_cache)

    def parameter_vector(self, params=None):
        p = self._p_default.copy()
        for name, value in (params or {}).items():
            if name not in self._param_pos:
                raise ModelError(_unknown_name("parameter", name, self.parameter_names, self.name,
                                               bound=name in self.flat.parameters))
            try:
                p[self._param_pos[name]] = float(value)
            except (TypeError, ValueError):
                raise ModelError(f"parameter '{name}': value {value!r} is not a number") from None
        return p

    @property
    def _param_pos(self):
        return {n: i for i, n in enumerate(self.parameter_names)}

    def start_vector(self, start=None):
        """States' start values (model defaults, overridden by ``start``), z guesses, and the targets:
        given start values of variables that are not states, which initialization must meet."""
        x = np.array([self._default_start(n) for n in self.state_names], dtype=float)
        z = np.array([self._default_start(n) for n in self.z_names], dtype=float)
        states, zs = set(self.state_names), set(self.z_names)
        given_states = {n for n in self.state_names if n in self.flat.variables and self.flat.variables[n].given}
        targets = {n: float(v.start) for n, v in self.flat.variables.items()
                   if v.given and n not in states and n in self._obs_index}
        for name, value in (start or {}).items():
            if name in states:
                x[self.state_names.index(name)] = float(value)
                given_states.add(name)
            elif name in self._obs_index or name in zs:
                targets[name] = float(value)
                if name in zs:
                    z[self.z_names.index(name)] = float(value)
            else:
                raise ModelError(_unknown_name("variable", name, self.state_names + self.observed_names,
                                               self.name))
        return x, z, targets, given_states

    def initial_values(self, t, p, u, start=None):
        """Consistent initial states and iteration variables.

        States start at their start values; if start values were given for variables the compiled
        model computes (e.g. a position that index reduction made dependent), the states without a
        given start are adjusted, by least squares, until those variables take the given values.
        """
        x, z, targets, given_states = self.start_vector(start)
        z = self.solve_z(t, x, p, u, z)
        names = [n for n in targets if abs(self._observed_value(n, t, x, z, p, u) - targets[n])
                 > 1e-12 * (1 + abs(targets[n]))]
        if not names:
            return x, z
        free = [i for i, n in enumerate(self.state_names) if n not in given_states]
        if not free:
            raise ModelError(f"start values of {', '.join(names)} conflict with the states' start values "
                             f"({', '.join(self.state_names)}), and no state is free to adjust")
        from scipy.optimize import least_squares
        zc = [z]

        def resid(xf):
            xx = x.copy()
            xx[free] = xf
            zc[0] = self.solve_z(t, xx, p, u, zc[0])
            return np.array([self._observed_value(n, t, xx, zc[0], p, u) - targets[n] for n in names])

        sol = least_squares(resid, x[free], xtol=1e-14, ftol=1e-14, gtol=1e-14)
        scale = 1e-8 * (1 + max(abs(targets[n]) for n in names))
        if np.max(np.abs(sol.fun)) > scale:
            bad = ", ".join(f"{n} (wanted {targets[n]:.6g}, got {targets[n] + r:.6g})"
                            for n, r in zip(names, sol.fun) if abs(r) > scale)
            raise ModelError(f"inconsistent start values: {bad}; the model's constraints do not allow them "
                             f"together with the other start values")
        x[free] = sol.x
        return x, self.solve_z(t, x, p, u, zc[0])

    def _observed_value(self, name, t, x, z, p, u):
        return float(self.observe(t, x, z, p, u)[self._obs_index[name]])

    def _default_start(self, name):
        info = self.flat.variables.get(name)
        return float(info.start) if info is not None else 0.0

    # -- evaluation -----------------------------------------------------------------------------
    def solve_z(self, t, x, p, u, z0, tol=1e-10, max_iter=60):
        """Newton on the tearing residuals g(t, x, z) = 0 (one step when they are linear)."""
        if self.nz == 0:
            return z0
        g, gz = self.fns["g"], self.fns["g_z"]
        r = np.empty(self.nz)
        z = np.array(z0, dtype=float)
        rows, cols = self._patterns["gz_pattern"]
        G = np.zeros((self.nz, self.nz))
        for it in range(max_iter):
            g(t, x, z, p, u, r)
            G[:] = 0.0
            np.add.at(G, (rows, cols), gz(t, x, z, p, u, self._buf["g_z"]))
            try:
                dz = np.linalg.solve(G, r)
            except np.linalg.LinAlgError:
                raise SimulationError(self._block_message("the Jacobian of the algebraic loop is singular",
                                                          t, z, r)) from None
            z -= dz
            if not np.all(np.isfinite(z)):
                raise SimulationError(self._block_message("Newton diverged", t, z, r))
            if np.all(np.abs(dz) <= tol * (1.0 + np.abs(z))):
                if self.meta["g_linear"] or it > 0 or np.all(np.abs(r) < 1e-12):
                    return z
        raise SimulationError(self._block_message(f"Newton did not converge in {max_iter} iterations", t, z, r))

    def _block_message(self, what, t, z, r):
        worst = np.argsort(-np.abs(r))[:5]
        origins = self.meta["stats"].get("g_origin", [])
        return (f"{what} at t={t:.6g} s while solving for {', '.join(self.z_names)}; largest residuals: "
                + "; ".join(f"{origins[i] if i < len(origins) else i} = {r[i]:.3g}" for i in worst))

    def jacobian(self, t, x, z, p, u, dense=False):
        n = self.n_states
        rows, cols = self._fx
        vals = self.fns["f_x"](t, x, z, p, u, self._buf["f_x"])
        J = sps.csc_matrix((vals.copy(), (rows, cols)), shape=(n, n))
        if self.nz:
            G = self._dense("g_z", t, x, z, p, u, (self.nz, self.nz))
            Gx = self._dense("g_x", t, x, z, p, u, (self.nz, n))
            Fz = self._dense("f_z", t, x, z, p, u, (n, self.nz))
            J = J - sps.csc_matrix(Fz @ np.linalg.solve(G, Gx))
        return J.toarray() if dense else J

    def _dense(self, fname, t, x, z, p, u, shape):
        key = {"g_z": "gz_pattern", "g_x": "gx_pattern", "f_z": "fz_pattern", "f_u": "fu_pattern",
               "g_u": "gu_pattern"}[fname]
        rows, cols = self._patterns[key]
        M = np.zeros(shape)
        np.add.at(M, (rows, cols), self.fns[fname](t, x, z, p, u, self._buf[fname]))
        return M

    def observe(self, t, x, z, p, u):
        out = np.empty(len(self.observed_names))
        return self.fns["observed"](t, x, z, p, u, out)

    # -- the public verbs -----------------------------------------------------------------------
    def simulate(self, t_end, **kw):
        """Simulate from t0 (default 0) to t_end; see acausal.simulate.simulate for the options."""
        from .simulate import simulate
        return simulate(self, t_end, **kw)

    def linearize(self, t=0.0, **kw):
        from .analysis import linearize
        return linearize(self, t=t, **kw)

    def eigenmodes(self, t=0.0, **kw):
        from .analysis import eigenmodes
        return eigenmodes(self, t=t, **kw)

    def steady_state(self, **kw):
        from .analysis import steady_state
        return steady_state(self, **kw)

    def __repr__(self):
        return (f"<CompiledModel {self.name}: {self.n_states} states, {self.nz} iteration variables, "
                f"{len(self.parameter_names)} parameters, {self.n_modes} event relations>")


def _param_value(flat, name):
    v = flat.parameters[name].value
    if isinstance(v, sp.Basic):
        vals = {sp.Symbol(n, real=True): _param_value(flat, n) for n in
                (s.name for s in v.free_symbols) if n in flat.parameters}
        return float(v.xreplace(vals))
    return float(v)


def _unknown_name(kind, name, known, model, bound=False):
    if bound:
        return (f"parameter '{name}' of model '{model}' is bound to an expression of other parameters "
                f"(bindings()); set those instead")
    close = difflib.get_close_matches(name, known, n=3)
    hint = f" Did you mean {', '.join(repr(c) for c in close)}?" if close else ""
    listing = ", ".join(known[:15]) + (" ..." if len(known) > 15 else "")
    return f"model '{model}' has no {kind} '{name}'.{hint} Known: {listing or '(none)'}"
