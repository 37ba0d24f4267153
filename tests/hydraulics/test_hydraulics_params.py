"""Parameter defaults (thesis values), validation, and the describe() dict."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

import hydraulics
from hydraulics import (
    CylinderParams,
    FluidParams,
    HydraulicsParams,
    SupplyParams,
    ValveParams,
    describe,
)
from params.geometry import ClosedChainGeometry

PAR = HydraulicsParams()


def test_cylinder_owns_its_dimensions():
    cyl = PAR.cylinder
    # Ø35/25-300 (thesis Ch. 2).
    assert (cyl.bore_m, cyl.rod_m, cyl.stroke_m) == (0.035, 0.025, 0.300)
    assert cyl.piston_area_a_m2 == 0.25 * math.pi * 0.035**2
    assert cyl.piston_area_b_m2 == 0.25 * math.pi * (0.035**2 - 0.025**2)
    other = CylinderParams(bore_m=0.04, rod_m=0.02)
    assert other.piston_area_a_m2 == pytest.approx(math.pi * 0.02**2)
    assert other.piston_area_b_m2 == pytest.approx(0.25 * math.pi * (0.04**2 - 0.02**2))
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


def test_dead_volumes():
    cyl = PAR.cylinder
    hose = math.pi / 4 * 0.0095**2 * 1.0
    assert cyl.dead_volume_a_m3 == pytest.approx(hose + 10e-6)
    assert cyl.dead_volume_b_m3 == pytest.approx(hose + 10e-6)
    # small against the swept volume, but not zero: x = 0 and x = stroke are regular
    assert 0.1 < cyl.dead_volume_a_m3 / (cyl.piston_area_a_m2 * cyl.stroke_m) < 0.5


def test_cavitation_floor_is_absolute_0_1_bar():
    assert PAR.fluid.cavitation_pressure_pa == pytest.approx(1e4 - 101325.0)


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
