"""Parameter defaults (thesis values), validation, and the describe() dict."""

from __future__ import annotations

import dataclasses
import json

import pytest

import hydraulics
from hydraulics import (
    CylinderParams,
    FluidParams,
    HydraulicActuator,
    HydraulicsParams,
    SupplyParams,
    ValveParams,
    describe,
)
from systems.boom.params.geometry import ClosedChainGeometry

PAR = HydraulicsParams()


def test_cylinder_owns_its_dimensions():
    cyl = PAR.cylinder
    # Ø35/25-300 (thesis Ch. 2).
    assert (cyl.bore_m, cyl.rod_m, cyl.stroke_m) == (0.035, 0.025, 0.300)
    # By hand: A_a = π/4 · 35² mm² = 962.113 mm², A_b = π/4 · (35² − 25²) mm² = π/4 · 600 mm² = 471.239 mm².
    assert cyl.piston_area_a_m2 == pytest.approx(962.113e-6, rel=1e-6)
    assert cyl.piston_area_b_m2 == pytest.approx(471.239e-6, rel=1e-6)
    other = CylinderParams(bore_m=0.04, rod_m=0.02)
    # π/4 · 40² = 1256.637 mm², π/4 · (40² − 20²) = π/4 · 1200 = 942.478 mm².
    assert other.piston_area_a_m2 == pytest.approx(1256.637e-6, rel=1e-6)
    assert other.piston_area_b_m2 == pytest.approx(942.478e-6, rel=1e-6)
    # The chain keeps only its own geometry and takes the stroke from the cylinder.
    geo = ClosedChainGeometry()
    assert not any(hasattr(geo, name) for name in ("bore_m", "rod_m", "stroke_m", "piston_area_a_m2"))
    geo.check_stroke(cyl.stroke_m)
    with pytest.raises(ValueError, match="straighten"):
        geo.check_stroke(1.0)
    for bad in (dict(bore_m=0.0), dict(rod_m=-0.01), dict(stroke_m=0.0), dict(rod_m=0.035)):
        with pytest.raises(ValueError):
            CylinderParams(**bad)


def test_thesis_defaults():
    v = PAR.valve
    assert (v.c_p1, v.c_n1, v.c_p2, v.c_n2) == (2.1e-8,) * 4  # Table 6.2
    assert v.command_limit_v == 10.0 and v.spool_dynamics
    assert PAR.fluid.bulk_modulus_pa == 1.2e9  # Sec. 6.3 ("1200 GPa" is a typo)
    assert PAR.supply.pump_flow_limit_m3_per_s == pytest.approx(260e-3 / 60)  # Ch. 2


def test_supply_pressure_is_sufficient_with_margin():
    cyl, sup = PAR.cylinder, PAR.supply
    max_force = (cyl.piston_area_a_m2 * sup.supply_pressure_pa
                 - cyl.piston_area_b_m2 * sup.return_pressure_pa)
    hold_rest, break_away = 5.3e3, PAR.friction.k_fp_n
    assert max_force > 2.5 * (hold_rest + break_away)
    assert sup.relief_pressure_pa < 320e5 and sup.supply_pressure_pa < sup.relief_pressure_pa
    assert sup.relief_pressure_pa <= PAR.transducer.range_max_pa  # the controller sees it all


#: Dead volume per side, by hand (docs/boom.md's parameter table: 80.9 cm³): 1 m of 9.5 mm ID
#: hose, π/4 · 9.5² mm² · 1000 mm = 70 882.2 mm³, plus 10 cm³ of ports and end cap = 80 882.2 mm³.
DEAD_VOLUME_M3 = 80.8822e-6


def test_dead_volumes():
    cyl = PAR.cylinder
    assert cyl.dead_volume_a_m3 == pytest.approx(DEAD_VOLUME_M3, rel=1e-5)
    assert cyl.dead_volume_b_m3 == pytest.approx(DEAD_VOLUME_M3, rel=1e-5)
    # small against the swept volume (962.1 mm² · 300 mm = 288.6 cm³), but not zero: the ends are regular
    assert cyl.dead_volume_a_m3 / (cyl.piston_area_a_m2 * cyl.stroke_m) == pytest.approx(80.8822 / 288.634, rel=1e-5)


@pytest.mark.parametrize("x_m, side", [(0.0, "a"), (0.3, "b")])
def test_the_dead_volume_is_the_chamber_volume_at_the_stroke_end(x_m, side):
    """Measured from the simulated pressure: valve closed, the piston moved by dx at the end of the
    stroke where that chamber is empty; eq. 5.133 gives Δp = −β A dx / V, so V = −β A dx / Δp must
    be the dead volume (eq. 5.138-5.139 as printed, A_a x and A_b (l0 − x), would give V = 0 there)."""
    par = HydraulicsParams(valve=ValveParams(spool_dynamics=False))
    act = HydraulicActuator(par, p_a_pa=80e5, p_b_pa=60e5)
    dt = 1e-3
    dx = 1e-7 if side == "a" else -1e-7  # into the stroke
    p0 = act.p_a_pa if side == "a" else act.p_b_pa
    act.step(0.0, x_m, dx / dt, dt)
    if side == "a":
        volume = -1.2e9 * 962.113e-6 * dx / (act.p_a_pa - p0)
    else:
        volume = 1.2e9 * 471.239e-6 * dx / (act.p_b_pa - p0)
    # V is taken at the step midpoint (A dx / 2 = 5e-11 m³ from the end: 6e-7 of V).
    assert volume == pytest.approx(DEAD_VOLUME_M3, rel=2e-6)


def test_cavitation_floor_is_absolute_0_1_bar():
    # 0.1 bar absolute = 10 000 Pa − 101 325 Pa (standard atmosphere) = −91 325 Pa gauge.
    assert PAR.fluid.cavitation_pressure_pa == -91_325.0
    # ... and it is the floor the chamber really stops at: valve closed, the piston pulled out at
    # 0.5 m/s expands the piston side (which cavitates) and compresses the rod side (relief, 230 bar).
    act = HydraulicActuator(HydraulicsParams(valve=ValveParams(spool_dynamics=False)), p_a_pa=20e5, p_b_pa=20e5)
    for k in range(20):
        act.step(0.0, 0.1 + 0.5 * k * 1e-3, 0.5, 1e-3)
    assert act.p_a_pa == -91_325.0 and act.p_b_pa == 230e5


@pytest.mark.parametrize("cls, bad", [
    (SupplyParams, dict(relief_pressure_pa=150e5)),
    (SupplyParams, dict(return_pressure_pa=250e5)),
    (SupplyParams, dict(supply_pressure_pa=float("nan"))),
    (SupplyParams, dict(pump_flow_limit_m3_per_s=0.0)),
    (ValveParams, dict(c_p1=-2.1e-8)),
    (ValveParams, dict(c_n2=0.0)),
    (ValveParams, dict(spool_bandwidth_hz=0.0)),
    (ValveParams, dict(spool_damping_ratio=-0.7)),
    (ValveParams, dict(spool_dynamics=1)),
    (ValveParams, dict(valve_leakage_m3_per_s_pa=-1.0)),
    (FluidParams, dict(bulk_modulus_pa=0.0)),
    (FluidParams, dict(entrained_air_fraction=1.0)),
    (FluidParams, dict(cavitation_pressure_abs_pa=2e5)),
    (CylinderParams, dict(hose_inner_diameter_m=0.0)),
    (CylinderParams, dict(hose_length_a_m=-1.0)),
    (CylinderParams, dict(hose_length_b_m=0.0, port_volume_m3=0.0)),
    (CylinderParams, dict(bore_m=0.0)),
    (CylinderParams, dict(rod_m=0.04)),
    (CylinderParams, dict(stroke_m=float("nan"))),
])
def test_validation_names_the_bad_value(cls, bad):
    name = next(iter(bad))
    with pytest.raises(ValueError) as info:
        cls(**bad)
    msg = str(info.value)
    assert name.split("_")[0] in msg or "dead_volume" in msg


def test_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        PAR.supply.supply_pressure_pa = 1.0  # type: ignore[misc]


def test_hydraulics_params_validation():
    with pytest.raises(ValueError, match="valve"):
        HydraulicsParams(valve=SupplyParams())


def test_describe_dict():
    d = describe(PAR)
    for key in ("supply_pressure_pa", "relief_pressure_pa", "return_pressure_pa",
                "bulk_modulus_pa", "piston_area_a_m2", "piston_area_b_m2", "stroke_m",
                "flow_coefficients", "dead_volume_a_m3", "dead_volume_b_m3", "friction",
                "transducer"):
        assert key in d
    assert d["flow_coefficients"] == {"c_p1": 2.1e-8, "c_n1": 2.1e-8, "c_p2": 2.1e-8,
                                      "c_n2": 2.1e-8}
    assert d["supply_pressure_pa"] == 200e5 and d["stroke_m"] == 0.3
    assert d["friction"]["k_cp_n"] == 600.0 and d["transducer"]["adc_bits"] == 16
    assert json.loads(json.dumps(d)) == d
    assert describe() == d
    with pytest.raises(ValueError, match="params"):
        describe({"supply_pressure_pa": 1.0})


def test_public_api_exports():
    for name in hydraulics.__all__:
        assert hasattr(hydraulics, name), name
