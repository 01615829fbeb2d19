"""Secondary-suspension rig: a car body on four air springs standing on two bogie frames.

The bogie frames are driven (``RigBogie``, a PrescribedMotion): they stand still, bounce, or roll,
so the rig exercises the secondary suspension alone. Per air spring a levelling valve (height error of
that spring, charging from one supply, exhausting to atmosphere: four-point levelling), and per bogie
one differential valve between the left and the right spring. Every test condition (load, roll angle,
bounce, valve settings, start pressures) is a parameter, so one compiled model runs them all.

Layout (world axes: x forward, y left, z up; bogie 1 in front)::

    spring_1l  (+x1, +b)      spring_2l  (-x1, +b)
    spring_1r  (+x1, -b)      spring_2r  (-x1, -b)

Geometry and masses (docs/secondary_rig.md): air-spring data from vehicles/metro_airspring_data.py; car
body mass = 4 x 56 kN / g (AW0, the paper's load per spring); inertias of the crush-loaded car body of
REFERENCE.md section 6 scaled to that mass; bogie centres 12.6 m and lateral spring semi-spacing 1.0 m
(typical B-type metro, unverified); centre of gravity 0.85 m above the top plates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

from acausal import Component, ModelError, Parameter, time
from components.airspring import AirSpring3D, airspring_modifiers
from components.mechanics3d import PrescribedMotion, RigidBody
from components.pneumatics import Atmosphere, DifferentialValve, LevellingValve, Supply

from .metro_airspring_data import LOAD_AW0, METRO_AIRSPRING, MetroAirSpringData

G_EARTH = 9.81
SIDES = {"l": 1.0, "r": -1.0}
BOGIES = {"1": 1.0, "2": -1.0}
SPRINGS = tuple(f"spring_{b}{s}" for b in BOGIES for s in SIDES)


@dataclass(frozen=True)
class SecondaryRigData:
    """Geometry and masses of the rig (SI). Values marked unverified are typical choices."""

    load_per_spring: float = LOAD_AW0      # N, vertical load on each air spring (the paper's AW0)
    x_bogie: float = 6.3                   # m, half the bogie-centre distance 12.6 m (unverified)
    b_spring: float = 1.0                  # m, lateral semi-spacing of the air springs (unverified)
    z_seat: float = 0.75                   # m, height of the spring seats on the bogie frame (unverified)
    h_cg: float = 0.85                     # m, car-body centre of gravity above the top plates (unverified)
    roll_inertia: float = 33.956e3         # kg m^2, crush-load car body (REFERENCE.md 6) ...
    pitch_inertia: float = 1391.8e3        # ... scaled by mass in ``inertia``
    yaw_inertia: float = 1380.3e3
    inertia_mass: float = 41.44e3          # kg, the mass those inertias belong to

    @property
    def body_mass(self) -> float:
        return 4 * self.load_per_spring / G_EARTH

    @property
    def inertia(self) -> tuple:
        s = self.body_mass / self.inertia_mass
        return (s * self.roll_inertia, s * self.pitch_inertia, s * self.yaw_inertia)


RIG_DATA = SecondaryRigData()


def _spring_geometry(rig: SecondaryRigData, name: str):
    """(bogie, side, x of the bogie, y of the spring) of 'spring_1l' etc."""
    b, s = name[-2], name[-1]
    return b, s, BOGIES[b] * rig.x_bogie, SIDES[s] * rig.b_spring


class RigBogie(PrescribedMotion):
    """A bogie frame of the rig at (x0, 0, z0), moved by parameters: a vertical sine ``amp_z``,
    ``freq_z`` and a roll ramp to ``roll`` between ``t_roll`` and ``t_roll + T_roll`` (half-cosine, so
    roll rate and acceleration stay finite)."""

    x0 = Parameter(0.0, unit="m", doc="longitudinal position of the bogie centre")
    z0 = Parameter(0.75, unit="m", doc="height of the spring seats")
    amp_z = Parameter(0.0, unit="m", doc="amplitude of the vertical sine")
    freq_z = Parameter(1.0, unit="Hz", doc="frequency of the vertical sine")
    roll = Parameter(0.0, unit="rad", doc="final roll angle about +x (positive lifts the left, +y, side)")
    t_roll = Parameter(1.0e9, unit="s", doc="start of the roll ramp")
    T_roll = Parameter(2.0, unit="s", doc="duration of the roll ramp")

    def motion(self):
        s = (time - self.t_roll) / self.T_roll
        ramp = sp.Piecewise((0, s < 0), (1, s > 1), ((1 - sp.cos(sp.pi * s)) / 2, True))
        z = self.z0 + self.amp_z * sp.sin(2 * sp.pi * self.freq_z * time)
        return (self.x0, 0, z), (self.roll * ramp, 0, 0)


class SecondaryRig(Component):
    """Car body on four AirSpring3D on two RigBogie frames, four levelling valves, two differential
    valves, one supply and the atmosphere (see the module doc for the layout)."""

    supply = Supply()
    atm = Atmosphere()

    def __init__(self, name=None, rig: SecondaryRigData = RIG_DATA, pressure_range=(2.0e5, 6.0e5), **modifiers):
        super().__init__(name, **modifiers)
        markers = {}
        for n in SPRINGS:
            _, _, x, y = _spring_geometry(rig, n)
            markers[n] = (x, y, -rig.h_cg)
        self.add("body", RigidBody(m=rig.body_mass, I=list(rig.inertia), markers=markers,
                                   r=[0.0, 0.0, rig.z_seat + METRO_AIRSPRING.h0 + rig.h_cg]))
        self._rig = rig
        for b, sign in BOGIES.items():
            seats = {s: (0.0, y * rig.b_spring, 0.0) for s, y in SIDES.items()}
            bogie = self.add(f"bogie{b}", RigBogie(
                x0=sign * rig.x_bogie, z0=rig.z_seat, markers=seats,
                shape=("box", (2.6, 2.3, 0.25), (0.20, 0.22, 0.25), (0.0, 0.0, -0.125))))
            dv = self.add(f"dv_{b}", DifferentialValve())
            for s in SIDES:
                n = f"spring_{b}{s}"
                spring = self.add(n, AirSpring3D(pressure_range=pressure_range))
                lv = self.add(f"lv_{b}{s}", LevellingValve())
                self.connect(spring.base, getattr(bogie, s))
                self.connect(spring.top, getattr(self.body, n))
                self.connect(lv.e, spring.h_err)
                self.connect(lv.supply, self.supply.port)
                self.connect(lv.exhaust, self.atm.port)
                self.connect(lv.spring, spring.aux, dv.a if s == "l" else dv.b)

    def visuals(self):
        from acausal.viz import Visual
        # the car body (19 m x 2.8 m x 2.9 m, floor 0.15 m above the top plates) drawn translucent over a
        # solid underframe, so the air springs below stay visible
        floor = 0.15 - self._rig.h_cg
        body = self.body.path
        return [Visual(kind="box", frame=body, size=(19.0, 2.8, 2.9), offset=(0.0, 0.0, floor + 1.45),
                       color=(0.72, 0.76, 0.82), opacity=0.3, name=f"{body}.shell"),
                Visual(kind="box", frame=body, size=(19.0, 2.6, 0.12), offset=(0.0, 0.0, floor + 0.06),
                       color=(0.45, 0.47, 0.52), name=f"{body}.underframe")]


#: initial view of the recordings: bogie 1 and its two air springs, from the front left
CAMERA = ((9.8, 3.6, 1.25), (6.3, 0.0, 0.8))


# ---------------------------------------------------------------------------------------------------
# parameters and runs
# ---------------------------------------------------------------------------------------------------
_COMPILED = {}


def compiled_secondary_rig(backend: str = "python", jit: str = "auto"):
    """The compiled SecondaryRig (compiled once per process, backend and jit choice; cached on disk)."""
    if (backend, jit) not in _COMPILED:
        _COMPILED[backend, jit] = SecondaryRig(name="secondary_rig").compile(backend=backend, jit=jit)
    return _COMPILED[backend, jit]


def rig_params(data: MetroAirSpringData = METRO_AIRSPRING, rig: SecondaryRigData = RIG_DATA,
               fill: float = 1.0, roll: float = 0.0, t_roll: float = 1.0e9, T_roll: float = 2.0,
               bogie_roll=(1.0, 0.0), amp_z: float = 0.0, freq_z: float = 1.0, y_cg: float = 0.0,
               lv_lag: float | None = None):
    """(params, start) of a run.

    ``fill``: start gauge pressure as a fraction of the levelled one (< 1: the car starts low and the
    levelling valves charge). ``roll`` (rad) ramps in from ``t_roll`` over ``T_roll`` on bogie 1 times
    ``bogie_roll[0]`` and on bogie 2 times ``bogie_roll[1]`` (default: bogie 1 only, a track twist).
    ``amp_z``/``freq_z``: vertical sine of both bogies. ``y_cg``: lateral offset of the car body's centre
    of gravity (m, + left), moving the load to one side."""
    if not T_roll > 0.0:
        raise ModelError(f"secondary rig: T_roll={T_roll!r} is the duration of the roll ramp; give a time > 0 s")
    if not fill >= 0.0:
        raise ModelError(f"secondary rig: fill={fill!r} is the start gauge pressure as a fraction of the levelled "
                         f"one; give a number >= 0 (0: springs at atmospheric pressure, 1: levelled)")
    params, start = {}, {}
    p_level = data.p_abs(rig.load_per_spring)
    p_start = data.p_atm + fill * data.p_gauge(rig.load_per_spring)
    for n in SPRINGS:
        b, s, x, y = _spring_geometry(rig, n)
        params.update({f"{n}.{k}": v for k, v in airspring_modifiers(data).items()})
        params[f"{n}.h0"] = data.h0
        params[f"{n}.p_level"] = p_level
        params.update({f"body.{n}_offset[0]": x, f"body.{n}_offset[1]": y - y_cg, f"body.{n}_offset[2]": -rig.h_cg})
        lv = f"lv_{b}{s}"
        params.update({f"{lv}.dead_band": data.lv_dead_band, f"{lv}.ramp": data.lv_ramp,
                       f"{lv}.tau": data.lv_delay if lv_lag is None else lv_lag, f"{lv}.d": data.lv_d,
                       f"{lv}.Cd": data.lv_Cd})
        start.update({f"{n}.bellows.p": p_start, f"{n}.reservoir.p": p_start})
    for k, (b, sign) in enumerate(BOGIES.items()):
        for s, side in SIDES.items():         # the spring seats, from the same geometry as the body's markers
            params.update({f"bogie{b}.{s}_offset[0]": 0.0, f"bogie{b}.{s}_offset[1]": side * rig.b_spring,
                           f"bogie{b}.{s}_offset[2]": 0.0})
        params.update({f"bogie{b}.x0": sign * rig.x_bogie, f"bogie{b}.z0": rig.z_seat,
                       f"bogie{b}.roll": roll * bogie_roll[k], f"bogie{b}.t_roll": t_roll,
                       f"bogie{b}.T_roll": T_roll, f"bogie{b}.amp_z": amp_z, f"bogie{b}.freq_z": freq_z})
        params.update({f"dv_{b}.dp_set": data.dv_set, f"dv_{b}.band": data.dv_band, f"dv_{b}.d": data.dv_d,
                       f"dv_{b}.Cd": data.dv_Cd})
    params.update({"supply.p": data.p_atm + data.p_supply_gauge, "atm.p": data.p_atm,
                   "body.m": rig.body_mass, "body.I[0]": rig.inertia[0], "body.I[1]": rig.inertia[1],
                   "body.I[2]": rig.inertia[2]})
    z_body = rig.z_seat + data.h0 + rig.h_cg
    start.update({"body.r[0]": 0.0, "body.r[1]": y_cg, "body.r[2]": z_body})
    return params, start


def run_secondary(t_end: float = 20.0, interval: float = 0.02, backend: str = "python", method: str = "BDF",
                  rtol: float = 1e-6, atol: float = 1e-8, params: dict | None = None, jit: str = "auto", **kw):
    """Simulate the rig (``rig_params`` keywords; ``params`` overrides any parameter by its dotted name,
    e.g. ``{"dv_1.dp_set": 0.2e6}``) and return the Result."""
    cm = compiled_secondary_rig(backend, jit)
    base, start = rig_params(**kw)
    params = dict(base, **(params or {}))
    return cm.simulate(t_end, params=params, start=start, interval=interval, method=method, rtol=rtol,
                       atol=atol)


DEMO = dict(t_end=20.0, fill=0.9, roll=math.radians(2.0), t_roll=8.0, T_roll=3.0)


def demo_run(**overrides):
    """The README demo: the car starts 10 % under-filled (low) and is levelled; at 8 s bogie 1 rolls
    by 2 deg (a track twist): the four-point levelling pumps air diagonally until the front
    differential valve opens."""
    return run_secondary(**dict(DEMO, **overrides))


#: the signals written to secondary.csv by ``metro rig secondary``
SUMMARY_SIGNALS = (["body.r[2]", "body.w[0]", "body.w[1]"]
                   + [f"{n}.{k}" for n in SPRINGS for k in ("dz", "fz", "bellows.p")]
                   + [f"dv_{b}.{k}" for b in BOGIES for k in ("y", "m_flow")])


def summary(res) -> str:
    """A short text account of a run: heights, pressures and differential-valve activity."""
    lines = [f"{'spring':<10} {'dz end [mm]':>12} {'p_g end [kPa]':>14} {'p_g max [kPa]':>14}"]
    p_atm = METRO_AIRSPRING.p_atm
    for n in SPRINGS:
        pg = res[f"{n}.bellows.p"] - p_atm
        lines.append(f"{n:<10} {1e3 * res[f'{n}.dz'][-1]:>+12.2f} {pg[-1] / 1e3:>14.1f} {pg.max() / 1e3:>14.1f}")
    for b in BOGIES:
        dp = res[f"spring_{b}l.aux.p"] - res[f"spring_{b}r.aux.p"]
        y = res[f"dv_{b}.y"]
        k = np.flatnonzero(y > 1e-6)
        opened = f"opens at {res.t[k[0]]:.2f} s" if k.size else "stays shut"
        lines.append(f"differential valve {b}: max |dp| {np.abs(dp).max() / 1e3:.1f} kPa "
                     f"(set {METRO_AIRSPRING.dv_set / 1e3:.0f} kPa), {opened}, max opening {y.max():.3f}")
    return "\n".join(lines)


def write_recordings(res, compiled, viser_path=None, html_path=None, fps: float = 30.0):
    """Write the 3-D recording of a run (.viser and/or self-contained .html), atomically."""
    from acausal import viz
    return viz.record(res, compiled, viser_path=viser_path, html_path=html_path, fps=fps, camera=CAMERA)


__all__ = ["SecondaryRig", "SecondaryRigData", "RigBogie", "RIG_DATA", "SPRINGS", "compiled_secondary_rig",
           "rig_params", "run_secondary", "demo_run", "summary", "write_recordings", "SUMMARY_SIGNALS"]
