"""The simulation driver: scipy's ODE solvers stepped one step at a time, with events and restarts.

Stepping scipy's OdeSolver classes (the same ones solve_ivp uses) directly lets the driver locate zero
crossings on the dense output, restart with the new discrete state, report the step size when a solver
fails, and show progress. Inputs are evaluated per right-hand-side call.
"""

from __future__ import annotations

import sys
import warnings

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, Radau

from .inputs import InputSet
from .model import SimulationError
from .result import Result

METHODS = {"BDF": BDF, "Radau": Radau, "LSODA": LSODA, "RK45": RK45, "RK23": RK23, "DOP853": DOP853}
IMPLICIT = {"BDF", "Radau", "LSODA"}


class _Progress:
    def __init__(self, enabled, t0, t1):
        self.enabled, self.t0, self.t1 = bool(enabled), t0, t1
        self.last = -1

    def update(self, t):
        if not self.enabled:
            return
        pct = int(100 * (t - self.t0) / max(self.t1 - self.t0, 1e-300))
        if pct != self.last:
            self.last = pct
            bar = "#" * (pct // 4)
            sys.stderr.write(f"\rsimulating [{bar:<25}] {pct:3d}%  t = {t:.4g} s")
            sys.stderr.flush()

    def close(self):
        if self.enabled:
            sys.stderr.write("\n")


def simulate(model, t_end, *, t0=0.0, params=None, start=None, inputs=None, method="BDF", rtol=1e-6,
             atol=1e-8, max_step=np.inf, first_step=None, interval=None, n_out=500, t_eval=None,
             progress=False, max_events=100000, chatter_window=None):
    """Simulate ``model`` from t0 to t_end.

    params, start: {dotted name: value}; inputs: {input name: sympy expression of time | (n, 2) table
    | callable(t)}; method: BDF, Radau, LSODA (implicit, with the analytic Jacobian), RK45, RK23, DOP853;
    interval (s) or n_out (count) or t_eval (array) choose the output times (event times are added).
    """
    if method not in METHODS and method != "CVODE":
        raise SimulationError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}, CVODE")
    if not t_end > t0:
        raise SimulationError(f"t_end ({t_end}) must be greater than t0 ({t0})")
    p = np.concatenate([model.parameter_vector(params), np.zeros(model.n_modes)])
    ins = InputSet(model, inputs)
    if t_eval is None:
        if interval is not None:
            t_eval = np.arange(t0, t_end + 0.5 * interval, interval)
            t_eval[-1] = min(t_eval[-1], t_end)
        else:
            t_eval = np.linspace(t0, t_end, n_out + 1)
    t_eval = np.asarray(t_eval, dtype=float)
    if np.any(np.diff(t_eval) < 0) or t_eval[0] < t0 - 1e-12 or t_eval[-1] > t_end + 1e-12:
        raise SimulationError("t_eval must be increasing and inside [t0, t_end]")
    n_params = len(p) - model.n_modes
    u0 = ins(t0)
    x, z = initial_state(model, t0, p, u0, start)
    state = _Runtime(model, p, ins, z)
    out_t, out_x, out_p = [], [], []
    k_eval = 0
    while k_eval < len(t_eval) and t_eval[k_eval] <= t0:
        out_t.append(t0)
        out_x.append(x.copy())
        out_p.append(p.copy())
        k_eval += 1
    if method == "CVODE":
        return _simulate_cvode(model, state, ins, t0, t_end, x, t_eval, rtol, atol, max_step, p, n_params)
    bar = _Progress(progress, t0, t_end)
    t = t0
    events = []
    window = chatter_window if chatter_window is not None else 1e-9 * max(abs(t_end - t0), 1.0)
    solver_cls = METHODS[method]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=RuntimeWarning)
        while t < t_end:
            kw = dict(rtol=rtol, atol=atol, max_step=max_step)
            if first_step is not None:
                kw["first_step"] = first_step
            if method in IMPLICIT:
                kw["jac"] = state.jac_dense if method == "LSODA" else state.jac
            solver = solver_cls(state.rhs, t, x, t_end, **kw)
            zc_old = state.crossings(t, x)
            wc_old = state.when_values(t, x)
            restarted = False
            while solver.status == "running":
                x_prev, t_prev = solver.y.copy(), solver.t
                msg = solver.step()
                if solver.status == "failed":
                    raise SimulationError(_failure(model, solver, msg, x_prev))
                t_new, x_new = solver.t, solver.y
                dense = None
                zc_new = state.crossings(t_new, x_new)
                wc_new = state.when_values(t_new, x_new)
                hit = _first_event(model, state, zc_old, zc_new, wc_old, wc_new, p, n_params)
                if hit is not None:
                    dense = solver.dense_output()
                    t_ev, x_ev, kind, k = _locate(state, dense, t_prev, t_new, hit, zc_old, wc_old, p, n_params)
                else:
                    t_ev = None
                t_stop = t_new if t_ev is None else t_ev
                while k_eval < len(t_eval) and t_eval[k_eval] <= t_stop:
                    if dense is None:
                        dense = solver.dense_output()
                    out_t.append(t_eval[k_eval])
                    out_x.append(dense(t_eval[k_eval]))
                    out_p.append(p.copy())
                    k_eval += 1
                bar.update(t_stop)
                if t_ev is None:
                    zc_old, wc_old = zc_new, wc_new
                    t, x = t_new, x_new.copy()
                    continue
                # event: record the left limit, switch, record the right limit, restart
                out_t.append(t_ev)
                out_x.append(x_ev.copy())
                out_p.append(p.copy())
                x = x_ev.copy()
                origin = _apply_event(model, state, ins, p, n_params, kind, k, t_ev, x)
                events.append((t_ev, origin))
                if kind == "mode":     # the other relations of this step already past their crossing at t_ev
                    zc_ev = state.crossings(t_ev, x)
                    for kind2, k2 in hit:
                        if kind2 == "mode" and k2 != k and (zc_ev[k2] > 0) != (p[n_params + k2] > 0.5):
                            events.append((t_ev, _apply_event(model, state, ins, p, n_params, "mode", k2, t_ev, x)))
                out_t.append(t_ev)
                out_x.append(x.copy())
                out_p.append(p.copy())
                _check_chattering(events, window, max_events)
                t = t_ev
                restarted = True
                break
            if not restarted and solver.status == "finished":
                t = solver.t
                x = solver.y.copy()
                break
    bar.close()
    while k_eval < len(t_eval):
        out_t.append(t_eval[k_eval])
        out_x.append(x.copy())
        out_p.append(p.copy())
        k_eval += 1
    return Result.from_run(model, np.array(out_t), np.array(out_x), np.array(out_p), ins, events,
                           z_guess=state.z)


def _simulate_cvode(model, state, ins, t0, t_end, x, t_eval, rtol, atol, max_step, p, n_params):
    from .sundials import integrate
    events = []
    p_log = []

    def on_event(t_ev, x_ev, k):
        kind, k = ("mode", k) if k < model.n_modes else ("when", k - model.n_modes)
        origin = _apply_event(model, state, ins, p, n_params, kind, k, t_ev, x_ev)
        events.append((t_ev, origin))
        p_log.append((t_ev, p.copy()))
        _check_chattering(events, 1e-9 * max(abs(t_end - t0), 1.0), 100000)
        return x_ev

    p_start = p.copy()
    times, xs = integrate(state, model, t0, t_end, x, t_eval, rtol, atol, max_step, p, n_params, on_event)
    ps = np.empty((len(times), len(p)))
    for k, tk in enumerate(times):   # the discrete state in force at each output time
        cur = p_start
        for t_ev, pv in p_log:
            if t_ev < tk or (t_ev == tk and k > 0 and times[k - 1] == tk):
                cur = pv
        ps[k] = cur
    return Result.from_run(model, times, xs, ps, ins, events, z_guess=state.z)


def _apply_event(model, state, ins, p, n_params, kind, k, t_ev, x):
    """Switch mode k, or apply the reinit of when-clause k to x in place; returns the event's origin."""
    u = ins(t_ev)
    if kind == "mode":
        p[n_params + k] = 1.0 - p[n_params + k]
        origin = model.meta["zero_crossing_origins"][k]
    else:
        n_targets = sum(len(ts) for ts in model.meta["reinit_targets"])
        vals = model.fns["reinit_values"](t_ev, x, state.z, p, u, np.empty(n_targets))
        pos = sum(len(ts) for ts in model.meta["reinit_targets"][:k])
        for j, s in enumerate(model.meta["reinit_targets"][k]):
            x[s] = vals[pos + j]
        origin = model.meta["when_origins"][k]
    state.z = model.solve_z(t_ev, x, p, u, state.z)
    return origin


class _Runtime:
    """Right-hand side and Jacobian closures over the current parameters, modes and inputs."""

    def __init__(self, model, p, ins, z):
        self.m, self.p, self.ins, self.z = model, p, ins, z
        self.out = np.empty(model.n_states)
        self.zc_buf = np.empty(model.n_modes)
        self.wc_buf = np.empty(len(model.meta["when_directions"]))

    def rhs(self, t, x):
        u = self.ins(t)
        if self.m.nz:
            self.z = self.m.solve_z(t, x, self.p, u, self.z)
        dx = self.m.fns["rhs"](t, x, self.z, self.p, u, np.empty(self.m.n_states))
        if not np.all(np.isfinite(dx)):
            bad = [self.m.state_names[i] for i in np.flatnonzero(~np.isfinite(dx))[:6]]
            raise SimulationError(f"the derivatives of {', '.join(bad)} are not finite at t={t:.6g} s "
                                  f"(states: {_worst(self.m, x)}); check parameters and start values")
        return dx

    def jac(self, t, x):
        u = self.ins(t)
        if self.m.nz:
            self.z = self.m.solve_z(t, x, self.p, u, self.z)
        return self.m.jacobian(t, x, self.z, self.p, u)

    def jac_dense(self, t, x):
        return self.jac(t, x).toarray()

    def crossings(self, t, x):
        if not self.m.n_modes:
            return self.zc_buf
        u = self.ins(t)
        z = self.m.solve_z(t, x, self.p, u, self.z)
        return self.m.fns["zero_crossings"](t, x, z, self.p, u, np.empty(self.m.n_modes))

    def when_values(self, t, x):
        if not len(self.wc_buf):
            return self.wc_buf
        u = self.ins(t)
        z = self.m.solve_z(t, x, self.p, u, self.z)
        return self.m.fns["when_conditions"](t, x, z, self.p, u, np.empty(len(self.wc_buf)))


def initial_state(model, t, p, u, start):
    """Consistent initial states, iteration variables and event modes (modes set in p in place)."""
    n_params = len(p) - model.n_modes
    x, z = model.initial_values(t, p, u, start)
    for _ in range(3):
        before = p[n_params:].copy()
        _init_modes(model, p, n_params, t, x, z, u)
        if np.array_equal(before, p[n_params:]):
            break
        x, z = model.initial_values(t, p, u, start)
    return x, z


def _init_modes(model, p, n_params, t, x, z, u):
    for _ in range(max(model.n_modes, 1) + 1):
        if not model.n_modes:
            return
        zc = model.fns["zero_crossings"](t, x, z, p, u, np.empty(model.n_modes))
        new = (zc > 0).astype(float)
        if np.array_equal(new, p[n_params:]):
            return
        p[n_params:] = new
        z = model.solve_z(t, x, p, u, z)


def _first_event(model, state, zc_old, zc_new, wc_old, wc_new, p, n_params):
    hits = []
    for k in range(model.n_modes):
        mode = p[n_params + k] > 0.5
        if (zc_new[k] > 0) != mode:
            hits.append(("mode", k))
    for k, direction in enumerate(model.meta["when_directions"]):
        a, b = wc_old[k], wc_new[k]
        if (a > 0) != (b > 0) or (a == 0 and b != 0):
            rising = b > a
            if direction == 0 or (direction > 0) == rising:
                hits.append(("when", k))
    return hits or None


def _locate(state, dense, ta, tb, hits, zc_old, wc_old, p, n_params):
    """Earliest crossing among hits, found by bisection; returns the time just past the crossing."""
    best = None
    for kind, k in hits:
        def value(tt, kind=kind, k=k):
            xx = dense(tt)
            return (state.crossings(tt, xx) if kind == "mode" else state.when_values(tt, xx))[k]
        lo, hi = ta, tb
        if kind == "mode":
            # the side the mode stands for; a relation already past it at ta crossed at ta
            sa = p[n_params + k] > 0.5
            if (zc_old[k] > 0) != sa:
                lo = hi = ta
        else:
            sa = wc_old[k] > 0
        for _ in range(100 if hi > lo else 0):
            mid = 0.5 * (lo + hi)
            if (value(mid) > 0) == sa:
                lo = mid
            else:
                hi = mid
            if hi - lo <= 4e-16 * max(abs(hi), 1.0) + 1e-14:
                break
        if best is None or hi < best[0]:
            best = (hi, kind, k)
    t_ev, kind, k = best
    return t_ev, dense(t_ev), kind, k


def _check_chattering(events, window, max_events):
    if len(events) > max_events:
        raise SimulationError(f"more than {max_events} events; the last at t={events[-1][0]:.6g} s from "
                              f"{events[-1][1]}")
    # chattering: the SAME relation switching n times within the window (many different relations may
    # switch at one instant: the symmetric parts of a vehicle cross together)
    n = 20
    t_last, origin = events[-1]
    count, k = 0, len(events) - 1
    while k >= 0 and t_last - events[k][0] <= window:
        count += events[k][1] == origin
        k -= 1
    if count >= n:
        first = next(t for t, o in events[k + 1:] if o == origin)
        raise SimulationError(
            f"chattering: {count} events within {t_last - first:.3g} s around t={t_last:.6g} s, from: {origin}. "
            f"The relation switches back and forth at the same point; regularise it (acausal.regularize) or add "
            f"hysteresis or a dead band")


def _worst(model, x):
    order = np.argsort(-np.abs(x))[:4]
    return ", ".join(f"{model.state_names[i]}={x[i]:.3g}" for i in order)


def _failure(model, solver, msg, x_prev):
    h = getattr(solver, "h_abs", None) or getattr(solver, "step_size", None)
    x = solver.y
    growth = np.abs(x - x_prev) / (np.abs(x_prev) + 1e-12)
    order = np.argsort(-growth)[:5]
    grew = ", ".join(f"{model.state_names[i]} ({x_prev[i]:.4g} -> {x[i]:.4g})" for i in order)
    return (f"the solver ({type(solver).__name__}) failed at t={solver.t:.8g} s with step size "
            f"{h if h is not None else float('nan'):.3g} s: {msg}. Variables changing fastest: {grew}. "
            f"Try a smaller max_step, another method, or check the model near this time")
