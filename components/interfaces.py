"""Connector types shared by the component domains."""

from __future__ import annotations

from acausal import Connector, Flow, Potential


class Flange(Connector):
    """1-D translational flange."""

    s = Potential(unit="m", doc="absolute position of the flange")
    f = Flow(unit="N", doc="force into the component through the flange")


class PneumaticPort(Connector):
    """Gas port: pressure as potential, mass flow as flow."""

    p = Potential(101325.0, unit="Pa", doc="absolute pressure at the port")
    m_flow = Flow(unit="kg/s", doc="mass flow into the component through the port")


from .frames import Frame  # noqa: E402 - the 3-D connector lives beside the 3-D mechanics

__all__ = ["Flange", "PneumaticPort", "Frame"]
