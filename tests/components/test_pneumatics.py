"""Pneumatic components against hand-derived results: polytropic compression, mass conservation and
equalisation, the nozzle formula, the differential and levelling valves."""

import math

import numpy as np
import pytest
import sympy as sp

from acausal import Component, connect, time
from components.mechanics import Position
from components.pneumatics import (
    Atmosphere,
    Chamber,
    DifferentialValve,
    LevellingValve,
    Orifice,
    Pipe,
    Reservoir,
    Supply,
    orifice_mass_flow_numeric,
)

R, T0, KAPPA = 287.05, 293.15, 1.4


def nozzle(p_u, p_d, area, kappa=KAPPA):
    """Independent Saint-Venant / choked nozzle formula (REFERENCE section 2)."""
    r = p_d / p_u
    r_cr = (2 / (kappa + 1)) ** (kappa / (kappa - 1))
    if r <= r_cr:
        return area * p_u * math.sqrt(kappa / (R * T0)) * (2 / (kappa + 1)) ** ((kappa + 1) / (2 * (kappa - 1)))
    return area * p_u * math.sqrt(2 * kappa / ((kappa - 1) * R * T0)) * math.sqrt(
        r ** (2 / kappa) - r ** ((kappa + 1) / kappa))


class ClosedChamber(Component):
    ch = Chamber(V0=0.01, A=0.01, p=3e5, p_ref=3e5)
    drv = Position(signal=0.4 * sp.sin(2 * time))

    def equations(self):
        return [connect(self.drv.flange, self.ch.flange)]


@pytest.mark.parametrize("n", [1.4, 1.0])
def test_closed_chamber_follows_polytrope(n):
    cm = ClosedChamber(name="closed").compile()
    r = cm.simulate(3.0, params={"ch.n": n}, rtol=1e-11, atol=1e-6, n_out=200)
    V = r["ch.V"]
    assert V.min() < 0.008 and V.max() > 0.012           # really compressed and expanded
    pvn = r["ch.p"] * V ** n
    assert np.max(np.abs(pvn / pvn[0] - 1)) < 1e-8
    assert np.max(np.abs(r["ch.m"] / r["ch.m"][0] - 1)) < 1e-8
    # the piston force is the gauge pressure times the area
    assert np.allclose(-r["ch.flange.f"], (r["ch.p"] - 101325.0) * 0.01, rtol=1e-12)


class Network(Component):
    """Three chambers, two orifices, a pipe and a differential valve, plus a levelling valve whose
    supply and exhaust are shut (height error 0, inside the dead band)."""

    r1 = Reservoir(V0=0.02, p=5e5, p_ref=3e5)
    r2 = Reservoir(V0=0.05, p=2e5, p_ref=3e5)
    r3 = Reservoir(V0=0.01, p=3.5e5, p_ref=3e5)
    r4 = Reservoir(V0=0.03, p=3e5, p_ref=3e5)
    o1 = Orifice(d=0.004)
    o2 = Orifice(d=0.003)
    pipe = Pipe(d=0.004, L=2.0)
    dv = DifferentialValve(dp_set=0.05e6, band=0.01e6, d=0.005)
    lv = LevellingValve(lag=False)
    supply = Supply()
    atm = Atmosphere()

    def equations(self):
        return [connect(self.r1.port, self.o1.a, self.dv.a), connect(self.o1.b, self.r2.port, self.o2.a),
                connect(self.o2.b, self.r3.port, self.dv.b, self.pipe.a), connect(self.pipe.b, self.r4.port),
                connect(self.lv.spring, self.r2.port), connect(self.lv.supply, self.supply.port),
                connect(self.lv.exhaust, self.atm.port)]


def test_network_conserves_mass_and_equalises():
    cm = Network(name="net").compile()
    r = cm.simulate(150.0, inputs={"lv.e": 0.0}, rtol=1e-11, atol=1e-4, n_out=300)
    names = ["r1", "r2", "r3", "r4"]
    M = sum(r[f"{k}.m"] for k in names)
    assert np.max(np.abs(M / M[0] - 1)) < 1e-9
    assert np.all(r["lv.m_flow"] == 0.0)
    # analytic final pressure: m_i = V_i p^(1/n) p_ref^((n-1)/n) / (R T0), common p_ref, n = 1.4
    V = np.array([0.02, 0.05, 0.01, 0.03])
    p0 = np.array([5e5, 2e5, 3.5e5, 3e5])
    p_f = (np.sum(V * p0 ** (1 / 1.4)) / V.sum()) ** 1.4
    for k in names:
        assert r[f"{k}.p"][-1] == pytest.approx(p_f, rel=1e-6)
    # the differential valve opened at the start (|p1 - p3| = 0.15 MPa > 0.05 MPa) and is shut at the end
    assert abs(r["dv.m_flow"][1]) > 0 and r["dv.m_flow"][-1] == 0.0


class TwoBig(Component):
    a = Reservoir(V0=1e6, p=5e5, p_ref=5e5)
    b = Reservoir(V0=1e6, p=2e5, p_ref=5e5)
    o = Orifice(d=0.01, Cd=0.64)

    def equations(self):
        return [connect(self.a.port, self.o.a), connect(self.o.b, self.b.port)]


def _flow(cm, pa, pb):
    r = cm.simulate(1e-6, start={"a.p": pa, "b.p": pb}, n_out=1)
    return r["o.m_flow"][0]


@pytest.fixture(scope="module")
def two_big():
    return TwoBig(name="two_big").compile()


@pytest.mark.parametrize("pa,pb", [(5e5, 1.5e5), (5e5, 2.64e5), (5e5, 4e5), (5e5, 4.9e5), (3e5, 8e5)])
def test_orifice_matches_nozzle_formula(two_big, pa, pb):
    area = 0.64 * math.pi * 0.01 ** 2 / 4
    q = _flow(two_big, pa, pb)
    expect = nozzle(pa, pb, area) if pa > pb else -nozzle(pb, pa, area)
    assert q == pytest.approx(expect, rel=1e-9)
    assert orifice_mass_flow_numeric(pa, pb, area) == pytest.approx(expect, rel=1e-12)


def test_orifice_choked_flow_independent_of_downstream(two_big):
    q1, q2 = _flow(two_big, 5e5, 1.0e5), _flow(two_big, 5e5, 2.0e5)
    assert q1 == pytest.approx(q2, rel=1e-12)


def test_orifice_smooth_through_zero(two_big):
    area = 0.64 * math.pi * 0.01 ** 2 / 4
    p = 4e5
    # continuous with the nozzle at the band edge r = 0.999
    edge = _flow(two_big, p, 0.999 * p)
    assert edge == pytest.approx(nozzle(p, 0.999 * p, area), rel=1e-6)
    # linear (hence smooth, same slope) through zero, in both directions
    dps = np.array([-300.0, -100.0, -1.0, 1.0, 100.0, 300.0])
    q = np.array([_flow(two_big, p + dp / 2, p - dp / 2) for dp in dps])
    slope = q / dps
    assert np.allclose(slope, slope[3], rtol=1e-9)
    assert slope[3] > 0


class DVPair(Component):
    a = Reservoir(V0=0.05, p=6e5, p_ref=5e5)
    b = Reservoir(V0=0.05, p=5e5, p_ref=5e5)
    dv = DifferentialValve(dp_set=0.15e6, band=0.01e6, d=0.01)

    def equations(self):
        return [connect(self.a.port, self.dv.a), connect(self.dv.b, self.b.port)]


def test_differential_valve_shut_below_set_open_above():
    cm = DVPair(name="dv").compile()
    below = cm.simulate(5.0, start={"a.p": 6.4e5, "b.p": 5e5}, rtol=1e-9, atol=1e-3)
    assert np.all(below["dv.m_flow"] == 0.0)
    assert np.all(below["a.p"] == 6.4e5)
    above = cm.simulate(5.0, start={"a.p": 7.5e5, "b.p": 5e5}, rtol=1e-9, atol=1e-3)
    assert above["dv.m_flow"][1] > 0.01                      # opened: kg/s level flow
    dp_end = above["a.p"][-1] - above["b.p"][-1]
    assert 0.15e6 <= dp_end <= 0.16e6                           # closes again inside its band
    # reverse direction
    rev = cm.simulate(5.0, start={"a.p": 5e5, "b.p": 7.5e5}, rtol=1e-9, atol=1e-3)
    assert rev["dv.m_flow"][1] < -0.01


class ValveOnReservoir(Component):
    tank = Reservoir(V0=0.1, p=4e5, p_ref=4e5)
    lv = LevellingValve()
    supply = Supply(p=9e5)
    atm = Atmosphere()

    def equations(self):
        return [connect(self.lv.spring, self.tank.port), connect(self.lv.supply, self.supply.port),
                connect(self.lv.exhaust, self.atm.port)]


def test_levelling_valve_dead_band_charge_and_exhaust():
    cm = ValveOnReservoir(name="lv").compile()
    shut = cm.simulate(5.0, inputs={"lv.e": 0.004})          # inside the +-5 mm band
    assert np.all(shut["lv.m_flow"] == 0.0) and np.all(shut["tank.p"] == 4e5)
    low = cm.simulate(5.0, inputs={"lv.e": -0.02})            # too low: charges (after the 1 s lag)
    assert low["tank.p"][-1] > 4.5e5 and low["lv.y_ch"][-1] > 0.99 and low["lv.y_ex"][-1] == 0.0
    high = cm.simulate(5.0, inputs={"lv.e": 0.02})            # too high: exhausts
    assert high["tank.p"][-1] < 3.5e5 and high["lv.y_ex"][-1] > 0.99
    # fully open, first seconds: choked charging from 0.9 MPa into 0.4 MPa, scaled by the lagged opening
    area = 0.64 * math.pi * 0.006 ** 2 / 4
    i = np.argmin(np.abs(low.t - 0.5))
    y = low["lv.y_ch"][i]
    assert y == pytest.approx(1 - math.exp(-0.5), rel=1e-4)
    assert low["lv.m_flow"][i] == pytest.approx(y * nozzle(9e5, low["tank.p"][i], area), rel=1e-6)
