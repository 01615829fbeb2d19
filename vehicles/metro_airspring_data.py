"""Parameter set of one metro secondary air spring (bellows + orifice + auxiliary reservoir +
emergency spring + balloon friction + levelling / differential valves), SI units.

The set is *one* geometry for all load cases: the change of stiffness between AW0 and AW3 comes only
from the levelled pressure ``p_g = W / A0``.  It is calibrated so that the reference stiffness tests
defined in ``docs/airspring_parameters.md`` reproduce the four values published in

    J. Low Freq. Noise, Vib. Active Control, DOI 10.1177/14613484241281829  ("the paper")

(vertical 233 / 450 kN/m at 56 / 122.5 kN and 10 mm, lateral 128 / 168 kN/m at 56 / 122.5 kN and
30 mm).  Laws the components must implement (h = working height, compression c = h0 - h, y = lateral
offset of the top plate relative to the bottom seat):

    A_e(h)     = A0 + dA_dh * (h - h0)
    V1(h, y)   = V10 + A0*(h - h0) + dA_dh*(h - h0)**2/2 - c_vy*y**2       ( = V10 - int A_e dc - c_vy y^2 )
    F_z        = (p1 - p_atm) * A_e(h)                     (= p_g dV1/dh, energy consistent)
    F_y        = -(p1 - p_atm) * L_y * y - k_y0 * y - F_fric,   L_y = 2*c_vy  (= -p_g dV1/dy - ...)
    dF_fric/dt = (F_c/x_f) * (v_y - |v_y| * F_fric/F_c)     (Dahl: rate-independent Coulomb regularisation)
    chambers   : dp_i/dt = n/V_i * (R*T_i*mdot_i - p_i*dV_i/dt)

This module deliberately imports nothing from the project (plain data + a few derived helpers).
Values marked "typical, unverified" are engineering choices, not taken from the paper.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields


def _p(default, unit, doc):
    """A documented parameter: dataclass field carrying its unit and a one-line doc."""
    return field(default=default, metadata={"unit": unit, "doc": doc})


@dataclass(frozen=True)
class MetroAirSpringData:
    """One metro air spring; all values SI.  ``describe()`` lists value, unit and doc."""

    # --- gas ------------------------------------------------------------------------------------
    p_atm: float = _p(101325.0, "Pa", "atmospheric pressure (absolute)")
    R_gas: float = _p(287.05, "J/(kg K)", "specific gas constant of air")
    T0: float = _p(293.15, "K", "reference gas temperature at levelling")
    kappa: float = _p(1.4, "1", "ratio of specific heats of air (orifice / valve flow formula)")
    n_poly: float = _p(1.4, "1", "polytropic exponent of the chambers (adiabatic, as in the paper)")

    # --- bellows geometry (calibrated to the paper's vertical stiffness, see docs) --------------------
    h0: float = _p(0.200, "m", "nominal (levelled) working height of the bellows; reference only")
    A0: float = _p(0.1825, "m^2", "effective area at h0 (effective diameter 0.482 m)")
    dA_dh: float = _p(-0.0995, "m^2/m", "dA_e/dh; negative = area grows under compression")
    V10: float = _p(0.0400, "m^3", "main (bellows) chamber volume at h0, y = 0")
    V2: float = _p(0.0541, "m^3", "auxiliary reservoir volume (constant)")
    h_min: float = _p(0.160, "m", "height at which the top plate lands on the emergency spring (h0 - gap)")

    # --- lateral (rolling-lobe geometry + rubber + balloon friction) ---------------------------------
    L_y: float = _p(0.1098, "m", "lateral geometric length: pressure part of lateral stiffness = p_g*L_y")
    c_vy: float = _p(0.0549, "m", "lateral volume coefficient, V1 -= c_vy*y^2 (c_vy = L_y/2)")
    k_y0: float = _p(54.3e3, "N/m", "lateral shear stiffness of the rubber balloon at zero gauge pressure")
    F_c: float = _p(1.2e3, "N", "Coulomb friction force balloon / top plate (lateral)")
    x_f: float = _p(1.0e-3, "m", "friction regularisation length (Dahl: x_f = F_c / pre-sliding stiffness)")

    # --- orifice between main chamber and reservoir -----------------------------------------------
    d_orifice: float = _p(0.012, "m", "orifice diameter, recommended by the paper")
    d_orifice_options: tuple = _p((0.008, 0.012, 0.016), "m",
                                  "orifice diameters for the comparison study (8/16 mm chosen here)")
    Cd_orifice: float = _p(0.64, "1", "discharge coefficient of the orifice (generic sharp-edged)")
    laminar_ratio: float = _p(0.999, "1", "pressure ratio above which the orifice flow is linearised")

    # --- emergency rubber spring (typical, unverified) ------------------------------------------------
    k_es_z: float = _p(2.0e6, "N/m", "emergency spring vertical stiffness (typical 1-3 MN/m, unverified)")
    k_es_y: float = _p(0.45e6, "N/m", "emergency spring lateral stiffness (typical 0.3-0.6 MN/m, unverified)")
    gap_es: float = _p(0.040, "m", "vertical gap top plate -> emergency spring at h0 (deflated drop)")
    mu_es: float = _p(0.25, "1", "friction coefficient of the emergency-spring slide plate when deflated (typical)")

    # --- levelling valve (one per spring, four-point levelling) ---------------------------------------
    lv_dead_band: float = _p(0.005, "m", "levelling-valve dead band half-width about h0")
    lv_ramp: float = _p(0.005, "m", "height error beyond the dead band over which the valve opens fully")
    lv_delay: float = _p(1.0, "s", "levelling-valve time lag (first-order, typical, unverified)")
    lv_d: float = _p(0.006, "m", "levelling-valve effective orifice diameter (charge and exhaust)")
    lv_Cd: float = _p(0.64, "1", "levelling-valve discharge coefficient")
    p_supply_gauge: float = _p(0.80e6, "Pa", "main-reservoir supply gauge pressure (typical 0.7-0.9 MPa)")

    # --- differential pressure valve (one per bogie, left <-> right) ------------------------------
    dv_set: float = _p(0.15e6, "Pa", "differential-valve set pressure difference (paper: 0.1-0.2 MPa)")
    dv_band: float = _p(0.01e6, "Pa", "pressure band over which the differential valve opens fully")
    dv_d: float = _p(0.010, "m", "differential-valve effective orifice diameter (typical, unverified)")
    dv_Cd: float = _p(0.64, "1", "differential-valve discharge coefficient")

    # --- stiffness-test definitions (reference rig) -----------------------------------------------
    amp_z: float = _p(0.010, "m", "vertical test amplitude (paper)")
    amp_y: float = _p(0.030, "m", "lateral test amplitude (paper)")

    # ---------------------------------------------------------------------------------------------
    def p_gauge(self, load: float) -> float:
        """Levelled gauge pressure [Pa] carrying ``load`` [N] at h0: (p - p_atm) A0 = load."""
        return load / self.A0

    def p_abs(self, load: float) -> float:
        """Levelled absolute pressure [Pa] for ``load`` [N]."""
        return self.p_atm + load / self.A0

    def A_e(self, h: float) -> float:
        """Effective area [m^2] at working height h [m]."""
        return self.A0 + self.dA_dh * (h - self.h0)

    def V1(self, h: float, y: float = 0.0) -> float:
        """Main-chamber volume [m^3] at height h [m] and lateral offset y [m]; dV1/dh = A_e."""
        dh = h - self.h0
        return self.V10 + self.A0 * dh + 0.5 * self.dA_dh * dh ** 2 - self.c_vy * y ** 2

    @property
    def V_total(self) -> float:
        """Main + reservoir volume at h0 [m^3] (orifice-open, quasi-static test)."""
        return self.V10 + self.V2

    def orifice_area(self, d: float | None = None) -> float:
        """Geometric orifice area [m^2] for diameter d (default ``d_orifice``)."""
        d = self.d_orifice if d is None else d
        return math.pi * d ** 2 / 4

    def K_z_linear(self, load: float, open_orifice: bool = True) -> float:
        """Small-amplitude vertical stiffness [N/m]: n p_abs A0^2/V - p_g dA_dh."""
        V = self.V_total if open_orifice else self.V10
        return self.n_poly * self.p_abs(load) * self.A0 ** 2 / V - self.p_gauge(load) * self.dA_dh

    def K_y_secant(self, load: float) -> float:
        """Lateral secant stiffness [N/m] of the reference test, leading order: k_y0 + p_g L_y + F_c/a."""
        return self.k_y0 + self.p_gauge(load) * self.L_y + self.F_c / self.amp_y

    def describe(self) -> str:
        """Table of all parameters: name, value, unit, doc."""
        rows = []
        for f in fields(self):
            rows.append(f"{f.name:18s} {getattr(self, f.name)!s:>22s}  {f.metadata['unit']:10s} {f.metadata['doc']}")
        return "\n".join(rows)

    def as_dict(self) -> dict:
        """Plain dict of the values."""
        return asdict(self)


#: the default parameter set (use ``dataclasses.replace`` for variants)
METRO_AIRSPRING = MetroAirSpringData()

#: vertical loads per air spring [N] (paper: AW0 and AW3)
LOAD_AW0 = 56.0e3
LOAD_AW3 = 122.5e3


def stiffness_targets() -> dict:
    """The paper's measured stiffness values per air spring (DOI 10.1177/14613484241281829).

    Returns {(direction, load_N): (stiffness_N_per_m, amplitude_m)}.
    """
    return {
        ("vertical", LOAD_AW0): (233.0e3, 0.010),
        ("vertical", LOAD_AW3): (450.0e3, 0.010),
        ("lateral", LOAD_AW0): (128.0e3, 0.030),
        ("lateral", LOAD_AW3): (168.0e3, 0.030),
    }


if __name__ == "__main__":
    print(METRO_AIRSPRING.describe())
