"""Air-spring test rigs: quasi-static stiffness (vertical, lateral), dynamic stiffness sweep, levelling.

Every rig is a component model built from ``components`` and compiled once; test conditions (load,
amplitude, frequency, orifice diameter, leak, ...) are parameters, so a whole test sequence or sweep runs
on one compiled model without recompiling.

Test definitions follow docs/airspring_parameters.md section 3 (the reference rig):

1. preload and level: at h = h0, y = 0 both chambers at p = p_atm + W/A0 (so F_z = W), and the gas
   reference pressure (T = T0) is that levelled pressure;
2. sealed spring: no levelling / differential valve in the stiffness rig;
3. quasi-static sine cycle, 0.02 Hz, 3 cycles (vertical: compression c = a sin(wt); lateral
   y = a sin(wt));
4. stiffness = peak-to-peak secant of the last cycle, K = (F(x_max) - F(x_min)) / (x_max - x_min),
   F read at the displacement extremes (exact sample times).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

from acausal import Component, Eq, Parameter, connect, time
from components.airspring import AirSpring1D, airspring_modifiers
from components.interfaces import Flange
from components.mechanics import Damper, Fixed, Mass
from components.pneumatics import (
    Atmosphere,
    LevellingValve,
    Orifice,
    Supply,
    laminar_conductance,
)

from .metro_airspring_data import LOAD_AW0, LOAD_AW3, METRO_AIRSPRING, MetroAirSpringData, stiffness_targets

G_EARTH = 9.81


# ---------------------------------------------------------------------------------------------------
# rig components
# ---------------------------------------------------------------------------------------------------
class SineDisplacement(Component):
    """Shaker: flange.s = s0 + amp sin(2 pi freq time); amp and freq are parameters (no recompile)."""

    s0 = Parameter(0.0, unit="m", doc="mean position")
    amp = Parameter(0.0, unit="m", doc="amplitude")
    freq = Parameter(0.02, unit="Hz", doc="frequency")
    flange = Flange()

    def equations(self):
        return [Eq(self.flange.s, self.s0 + self.amp * sp.sin(2 * sp.pi * self.freq * time))]


class StepForce(Component):
    """Force along +s on the flange, stepping from 0 to F at t_step (an event)."""

    F = Parameter(0.0, unit="N", doc="force after the step (along +s)")
    t_step = Parameter(1.0, unit="s", doc="time of the step")
    flange = Flange()

    def equations(self):
        return [Eq(self.flange.f, -sp.Piecewise((0, time < self.t_step), (self.F, True)))]


class StiffnessRig(Component):
    """Displacement-controlled rig: base fixed, top plate driven vertically (zdrv) and laterally (ydrv).

    Vertical test: zdrv.amp = -a (compression c = a sin wt). Lateral test: ydrv.amp = a.
    Load cells: vertical force on the top plate ``spring.fz``; lateral rig reaction ``-spring.fy``.
    """

    spring = AirSpring1D()
    zdrv = SineDisplacement(s0=0.2)
    ydrv = SineDisplacement()
    base_z = Fixed()
    base_y = Fixed()

    def bindings(self):
        return {self.zdrv.s0: self.spring.h0}

    def equations(self):
        return [connect(self.zdrv.flange, self.spring.top_z), connect(self.base_z.flange, self.spring.base_z),
                connect(self.ydrv.flange, self.spring.top_y), connect(self.base_y.flange, self.spring.base_y)]


class LevellingRig(Component):
    """A body share (mass, gravity down) on one air spring with a levelling valve on the reservoir,
    fed from a supply and exhausting to atmosphere; a vertical damper; a load step; a leak orifice
    (d = 0: intact) from the bellows to atmosphere to fail the spring."""

    spring = AirSpring1D()
    body = Mass(m=56e3 / G_EARTH, g=-G_EARTH, s=0.2)
    damper = Damper(d=20e3)
    load = StepForce()
    valve = LevellingValve()
    supply = Supply()
    atm = Atmosphere()
    leak = Orifice(d=0.0)
    base_z = Fixed()
    base_y = Fixed()
    top_y = Fixed()

    def equations(self):
        sp_ = self.spring
        return [connect(self.base_z.flange, sp_.base_z, self.damper.a),
                connect(self.body.flange, sp_.top_z, self.damper.b, self.load.flange),
                connect(self.base_y.flange, sp_.base_y), connect(self.top_y.flange, sp_.top_y),
                connect(self.valve.spring, sp_.aux), connect(self.valve.supply, self.supply.port),
                connect(self.valve.exhaust, self.atm.port, self.leak.b), connect(self.leak.a, sp_.main),
                connect(self.valve.e, sp_.h_err)]


_COMPILED: dict[str, object] = {}


def compiled_rig(kind: str = "stiffness"):
    """The compiled rig model ('stiffness' or 'levelling'), compiled once per process."""
    if kind not in _COMPILED:
        rig = {"stiffness": StiffnessRig, "levelling": LevellingRig}[kind](name=f"{kind}_rig")
        _COMPILED[kind] = rig.compile()
    return _COMPILED[kind]


def spring_params(data: MetroAirSpringData, load: float, prefix: str = "spring.") -> tuple[dict, dict]:
    """Parameters and start values that preload and level the spring for ``load`` (section 3, step 1)."""
    p0 = data.p_abs(load)
    params = {prefix + k: v for k, v in airspring_modifiers(data).items()}
    params[prefix + "h0"] = data.h0
    params[prefix + "p_level"] = p0
    start = {prefix + "bellows.p": p0, prefix + "reservoir.p": p0}
    return params, start


# ---------------------------------------------------------------------------------------------------
# quasi-static stiffness
# ---------------------------------------------------------------------------------------------------
@dataclass
class StiffnessResult:
    direction: str
    load: float
    amplitude: float
    stiffness: float
    given: float | None
    t: np.ndarray
    x: np.ndarray          # compression (vertical) or lateral displacement (lateral), m
    F: np.ndarray          # vertical load-cell force / lateral rig reaction, N
    sim_time: float = 0.0
    sim_span: float = 0.0

    @property
    def error_pct(self):
        return None if self.given is None else 100.0 * (self.stiffness - self.given) / self.given

    def last_cycle(self, freq):
        T = 1.0 / freq
        m = self.t >= self.t[-1] - T - 1e-9
        return self.x[m], self.F[m]


def stiffness_test(direction: str, load: float, amplitude: float | None = None, data=METRO_AIRSPRING,
                   freq: float = 0.02, cycles: int = 3, d_orifice: float | None = None, n_per_cycle=200,
                   rtol=1e-8, model=None) -> StiffnessResult:
    """One quasi-static stiffness test on the reference rig; returns the secant stiffness and the loop."""
    import time as _time
    cm = model or compiled_rig("stiffness")
    if direction not in ("vertical", "lateral"):
        raise ValueError("direction must be 'vertical' or 'lateral'")
    a = amplitude if amplitude is not None else (data.amp_z if direction == "vertical" else data.amp_y)
    params, start = spring_params(data, load)
    if d_orifice is not None:
        params["spring.d_orifice"] = d_orifice
    params.update({"zdrv.freq": freq, "ydrv.freq": freq,
                   "zdrv.amp": -a if direction == "vertical" else 0.0,
                   "ydrv.amp": a if direction == "lateral" else 0.0})
    T = 1.0 / freq
    t_end = cycles * T
    t_ext = np.array([(cycles - 1) * T + T / 4, (cycles - 1) * T + 3 * T / 4])   # x = +a, x = -a
    grid = np.linspace(0.0, t_end, cycles * n_per_cycle + 1)
    t_eval = np.unique(np.concatenate([grid, t_ext]))
    w0 = _time.perf_counter()
    res = cm.simulate(t_end, params=params, start=start, t_eval=t_eval, rtol=rtol, atol=1e-6)
    wall = _time.perf_counter() - w0
    if direction == "vertical":
        x, F = -res["spring.dz"], res["spring.fz"]
    else:
        x, F = res["spring.dy"], -res["spring.fy"]
    i1, i2 = (int(np.argmin(np.abs(res.t - te))) for te in t_ext)
    K = (F[i1] - F[i2]) / (x[i1] - x[i2])
    given = stiffness_targets().get((direction, load), (None,))[0]
    return StiffnessResult(direction, load, a, float(K), given, res.t, np.asarray(x), np.asarray(F),
                           sim_time=wall, sim_span=t_end)


def stiffness_sequence(data=METRO_AIRSPRING, **kw) -> list[StiffnessResult]:
    """The paper's four tests (vertical/lateral x AW0/AW3) on the reference rig."""
    out = []
    for (direction, load), (_, amp) in stiffness_targets().items():
        out.append(stiffness_test(direction, load, amp, data=data, **kw))
    return out


# ---------------------------------------------------------------------------------------------------
# dynamic stiffness
# ---------------------------------------------------------------------------------------------------
def three_parameter_model(freqs, load: float, d_orifice: float, data=METRO_AIRSPRING):
    """Closed-form complex dynamic stiffness of the linearised bellows + orifice + reservoir.

    Linearising about the levelled state (p0, V10, V2) with the orifice's linear branch
    mdot = G (p1 - p2) gives, with k_i = n p0 / V_i, g = R T0 G / p0, b = (k_1 + k_2) g,
    K1 = n p0 A0^2/V10 and the area-gradient spring K_a = -p_g dA_dh:

        K*(w) = K_a + K1 (jw + k_2 g)/(jw + b) = (K_0 b + K_inf jw) / (b + jw),
        K_0 = K_a + n p0 A0^2/(V10 + V2),  K_inf = K_a + K1.

    Loss angle tan(phi) = w b (K_inf - K_0)/(K_0 b^2 + K_inf w^2), peak
    (K_inf - K_0)/(2 sqrt(K_0 K_inf)) at w = b sqrt(K_0/K_inf). Returns (K_complex, K_0, K_inf, b).
    """
    w = 2 * np.pi * np.asarray(freqs, dtype=float)
    p0 = data.p_abs(load)
    n = data.n_poly
    area = data.Cd_orifice * math.pi * d_orifice ** 2 / 4
    G = float(laminar_conductance(area, data.R_gas, data.T0, data.kappa, data.laminar_ratio))
    g = data.R_gas * data.T0 * G / p0
    k1, k2 = n * p0 / data.V10, n * p0 / data.V2
    b = (k1 + k2) * g
    Ka = -data.p_gauge(load) * data.dA_dh
    K1 = k1 * data.A0 ** 2
    K0 = Ka + n * p0 * data.A0 ** 2 / (data.V10 + data.V2)
    Kinf = Ka + K1
    return (K0 * b + Kinf * 1j * w) / (b + 1j * w), K0, Kinf, b


@dataclass
class DynamicPoint:
    freq: float
    d_orifice: float
    amplitude: float
    K_complex: complex

    @property
    def K_dyn(self):
        return abs(self.K_complex)

    @property
    def loss_angle_deg(self):
        return math.degrees(math.atan2(self.K_complex.imag, self.K_complex.real))


def dynamic_stiffness(freq: float, d_orifice: float, load: float = LOAD_AW0, amplitude: float = 0.0025,
                      data=METRO_AIRSPRING, cycles: int = 3, n_per_cycle: int = 64, rtol=1e-8,
                      model=None) -> DynamicPoint:
    """Vertical dynamic stiffness at one frequency: first harmonic of force over compression, last cycle."""
    cm = model or compiled_rig("stiffness")
    params, start = spring_params(data, load)
    params.update({"spring.d_orifice": d_orifice, "zdrv.freq": freq, "ydrv.freq": freq,
                   "zdrv.amp": -amplitude, "ydrv.amp": 0.0})
    T = 1.0 / freq
    t_end = cycles * T
    t_eval = np.linspace(0.0, t_end, cycles * n_per_cycle + 1)
    res = cm.simulate(t_end, params=params, start=start, t_eval=t_eval, rtol=rtol, atol=1e-7,
                      max_step=T / 16)
    t = res.t
    m = t >= t_end - T - 1e-12
    tt, x, F = t[m][:-1], -res["spring.dz"][m][:-1], res["spring.fz"][m][:-1]
    if len(tt) != n_per_cycle:   # event samples duplicated: fall back to interpolation on the grid
        grid = np.linspace(t_end - T, t_end, n_per_cycle, endpoint=False)
        x = np.interp(grid, t, -res["spring.dz"])
        F = np.interp(grid, t, res["spring.fz"])
        tt = grid
    e = np.exp(-2j * np.pi * freq * tt)
    K = complex(np.sum(F * e) / np.sum(x * e))
    return DynamicPoint(freq, d_orifice, amplitude, K)


def frequency_sweep(freqs=None, diameters=None, load: float = LOAD_AW0, amplitude: float = 0.0025,
                    data=METRO_AIRSPRING, **kw) -> dict[float, list[DynamicPoint]]:
    """Dynamic stiffness and loss angle vs frequency for several orifice diameters (one compiled model)."""
    freqs = np.geomspace(0.1, 20.0, 16) if freqs is None else freqs
    diameters = data.d_orifice_options if diameters is None else diameters
    cm = compiled_rig("stiffness")
    return {d: [dynamic_stiffness(float(f), d, load, amplitude, data, model=cm, **kw) for f in freqs]
            for d in diameters}


# ---------------------------------------------------------------------------------------------------
# levelling
# ---------------------------------------------------------------------------------------------------
def levelling_params(data=METRO_AIRSPRING, load: float = LOAD_AW0, dW: float = 5e3, t_step: float = 1.0,
                     leak_d: float = 0.0, valve_d: float | None = None, damper: float = 20e3):
    params, start = spring_params(data, load)
    params.update({"body.m": load / G_EARTH, "load.F": -dW, "load.t_step": t_step, "leak.d": leak_d,
                   "damper.d": damper, "valve.dead_band": data.lv_dead_band, "valve.ramp": data.lv_ramp,
                   "valve.tau": data.lv_delay, "valve.d": data.lv_d if valve_d is None else valve_d,
                   "valve.Cd": data.lv_Cd, "supply.p": data.p_atm + data.p_supply_gauge,
                   "atm.p": data.p_atm})
    start.update({"body.s": data.h0, "body.v": 0.0})
    return params, start


def levelling_test(t_end: float = 60.0, data=METRO_AIRSPRING, load: float = LOAD_AW0, dW: float = 5e3,
                   **kw):
    """Load step dW (extra downward force) at t_step on a levelled spring; returns the Result."""
    cm = compiled_rig("levelling")
    params, start = levelling_params(data, load, dW, **kw)
    return cm.simulate(t_end, params=params, start=start, rtol=1e-7, atol=1e-7, interval=0.05)


def deflation_test(t_end: float = 20.0, data=METRO_AIRSPRING, load: float = LOAD_AW0, leak_d: float = 0.03):
    """Failed spring: a leak to atmosphere, supply shut (valve d = 0); the body lands on the emergency
    spring at dz = -(gap + W/k_es_z)."""
    cm = compiled_rig("levelling")
    params, start = levelling_params(data, load, dW=0.0, leak_d=leak_d, valve_d=0.0, t_step=0.5)
    return cm.simulate(t_end, params=params, start=start, rtol=1e-7, atol=1e-7, interval=0.05)


__all__ = ["SineDisplacement", "StepForce", "StiffnessRig", "LevellingRig", "compiled_rig", "spring_params",
           "stiffness_test", "stiffness_sequence", "three_parameter_model", "dynamic_stiffness",
           "frequency_sweep", "levelling_test", "deflation_test", "StiffnessResult", "DynamicPoint",
           "LOAD_AW0", "LOAD_AW3"]


# ---------------------------------------------------------------------------------------------------
# figures (matplotlib, Agg; imported lazily)
# ---------------------------------------------------------------------------------------------------
def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_load_displacement(results: list[StiffnessResult], path, freq: float = 0.02):
    """Load-displacement loops (last cycle) of the stiffness tests, vertical and lateral side by side."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, direction in zip(axes, ("vertical", "lateral")):
        for r in (r for r in results if r.direction == direction):
            x, F = r.last_cycle(freq)
            ax.plot(1e3 * x, 1e-3 * F, label=f"{r.load / 1e3:.1f} kN: K = {r.stiffness / 1e3:.1f} kN/m")
        ax.set_xlabel("compression [mm]" if direction == "vertical" else "lateral displacement [mm]")
        ax.set_ylabel("vertical force [kN]" if direction == "vertical" else "lateral reaction [kN]")
        ax.set_title(f"{direction} load-displacement")
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def stiffness_vs_amplitude(direction: str, load: float, amplitudes, data=METRO_AIRSPRING, **kw):
    """Secant stiffness of the reference test for several amplitudes: [(amplitude, K)]."""
    return [(a, stiffness_test(direction, load, a, data=data, **kw).stiffness) for a in amplitudes]


def plot_stiffness_displacement(path, data=METRO_AIRSPRING, n_per_cycle: int = 100):
    """Secant stiffness vs test amplitude, vertical and lateral, AW0 and AW3, with the paper's values."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    targets = stiffness_targets()
    amps = {"vertical": np.linspace(0.002, 0.030, 8), "lateral": np.linspace(0.005, 0.060, 8)}
    for ax, direction in zip(axes, ("vertical", "lateral")):
        for load in (LOAD_AW0, LOAD_AW3):
            curve = stiffness_vs_amplitude(direction, load, amps[direction], data=data, n_per_cycle=n_per_cycle)
            a, K = np.array(curve).T
            line, = ax.plot(1e3 * a, 1e-3 * K, "o-", label=f"model {load / 1e3:.1f} kN")
            Kt, at = targets[(direction, load)]
            ax.plot([1e3 * at], [1e-3 * Kt], "s", ms=10, mfc="none", color=line.get_color(),
                    label=f"paper {Kt / 1e3:.0f} kN/m")
        ax.set_xlabel("amplitude [mm]")
        ax.set_ylabel("secant stiffness [kN/m]")
        ax.set_title(f"{direction} stiffness vs displacement amplitude")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_sweep(sweep: dict, path, load: float = LOAD_AW0, data=METRO_AIRSPRING, linear: bool = False):
    """Dynamic stiffness and loss angle vs frequency per orifice diameter (with the linear closed form
    dashed when ``linear``)."""
    plt = _plt()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for d, pts in sweep.items():
        f = np.array([p.freq for p in pts])
        amp = pts[0].amplitude
        l1, = a1.semilogx(f, [1e-3 * p.K_dyn for p in pts], "o-", label=f"d = {1e3 * d:.0f} mm")
        a2.semilogx(f, [p.loss_angle_deg for p in pts], "o-", color=l1.get_color(), label=f"d = {1e3 * d:.0f} mm")
        if linear:
            ff = np.geomspace(f.min(), f.max(), 200)
            K = three_parameter_model(ff, load, d, data)[0]
            a1.semilogx(ff, 1e-3 * np.abs(K), "--", color=l1.get_color(), lw=1)
            a2.semilogx(ff, np.degrees(np.angle(K)), "--", color=l1.get_color(), lw=1)
    a1.set_ylabel("dynamic stiffness [kN/m]")
    a2.set_ylabel("loss angle [deg]")
    for ax in (a1, a2):
        ax.set_xlabel("frequency [Hz]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    a1.set_title(f"vertical dynamic stiffness, {load / 1e3:.1f} kN, amplitude {1e3 * amp:g} mm")
    a2.set_title("loss angle" + (" (dashed: linear three-parameter model)" if linear else ""))
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_friction_loops(path, data=METRO_AIRSPRING, freq: float = 0.02):
    """Lateral hysteresis loops: total rig reaction with and without balloon friction, AW0 and AW3."""
    import dataclasses
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    nofric = dataclasses.replace(data, F_c=1e-6)
    for load in (LOAD_AW0, LOAD_AW3):
        r = stiffness_test("lateral", load, data=data, freq=freq)
        r0 = stiffness_test("lateral", load, data=nofric, freq=freq)
        x, F = r.last_cycle(freq)
        x0, F0 = r0.last_cycle(freq)
        line, = axes[0].plot(1e3 * x, 1e-3 * F, label=f"{load / 1e3:.1f} kN, with friction")
        axes[0].plot(1e3 * x0, 1e-3 * F0, "--", color=line.get_color(), label=f"{load / 1e3:.1f} kN, no friction")
        axes[1].plot(1e3 * x, 1e-3 * (F - np.interp(x, np.sort(x0), F0[np.argsort(x0)])),
                     color=line.get_color(), label=f"{load / 1e3:.1f} kN")
    axes[0].set_title("lateral load-displacement loops")
    axes[1].set_title(f"balloon friction force (F_c = {data.F_c / 1e3:g} kN, x_f = {1e3 * data.x_f:g} mm)")
    for ax in axes:
        ax.set_xlabel("lateral displacement [mm]")
        ax.set_ylabel("force [kN]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_levelling(res_level, res_deflate, path, data=METRO_AIRSPRING):
    """Levelling after a load step, and a deflated spring landing on the emergency spring."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    ax = axes[0]
    ax.plot(res_level.t, 1e3 * res_level["spring.dz"], label="h - h0")
    ax.axhspan(-1e3 * data.lv_dead_band, 1e3 * data.lv_dead_band, color="0.9", label="dead band")
    ax2 = ax.twinx()
    ax2.plot(res_level.t, res_level["valve.y_ch"], "g:", label="charge opening")
    ax2.plot(res_level.t, res_level["valve.y_ex"], "r:", label="exhaust opening")
    ax2.set_ylabel("valve opening [-]")
    ax.set_title("levelling after a load step")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("height error [mm]")
    ax.legend(loc="upper right", fontsize=8)
    ax2.legend(loc="lower right", fontsize=8)
    ax = axes[1]
    ax.plot(res_deflate.t, 1e3 * res_deflate["spring.dz"], label="h - h0")
    ax.axhline(-1e3 * data.gap_es, color="k", ls="--", lw=1, label="emergency-spring contact")
    ax.set_title("deflated spring lands on the emergency spring")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("height error [mm]")
    ax.legend(fontsize=8)
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
