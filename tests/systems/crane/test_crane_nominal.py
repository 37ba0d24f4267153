"""The controller's nominal model (--option model=nominal): off from the plant by the stated factors, and the
plant's every adapted value inside the bounds the nominal model gives it (adaptation can reach it)."""

from __future__ import annotations

import pytest

from systems.crane.controllers.vdc.wiring import CraneVDCGains, CraneWiring
from systems.crane.options import ContactOptions
from systems.crane.params import NOMINAL_MODEL_ERRORS, CraneParams, nominal_model


def _tables(params):
    w = CraneWiring(params, task=None, gains=CraneVDCGains(), sample_time_s=0.003)
    return {law.name: law.adapter for law in w.bodies} | w.adapters()


def test_nominal_model_applies_the_stated_factors():
    plant, nom = CraneParams(), nominal_model(CraneParams())
    e = {k: v[0] for k, v in NOMINAL_MODEL_ERRORS.items()}
    assert nom.bodies.payload.mass_kg == pytest.approx(e["payload_mass"] * plant.bodies.payload.mass_kg)
    assert nom.bodies.boom.mass_kg == pytest.approx(e["structure_mass"] * plant.bodies.boom.mass_kg)
    assert nom.bodies.payload.com_x_m == plant.bodies.payload.com_x_m
    assert nom.hydraulics.friction.k_cp_n == pytest.approx(e["friction"] * plant.hydraulics.friction.k_cp_n)
    assert nom.hydraulics.fluid.bulk_modulus_pa == pytest.approx(1.6e9)
    assert nom.hydraulics.valve.c_p1 == pytest.approx(e["valve_flow"] * plant.hydraulics.valve.c_p1)
    assert nom.geometry == plant.geometry


def test_the_plants_values_lie_inside_the_nominal_models_bounds():
    true, nominal = _tables(CraneParams()), _tables(nominal_model(CraneParams()))
    checked = 0
    for name, a in nominal.items():
        for p, truth in zip(a.parameters, (q.nominal for q in true[name].parameters)):
            assert p.lower <= truth <= p.upper, (p.name, truth, p.lower, p.upper)
            checked += 1
    assert checked == 65


def test_model_option_is_checked():
    with pytest.raises(ValueError, match="model must be 'exact' or 'nominal'"):
        ContactOptions(model="plant")
