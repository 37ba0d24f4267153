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


def _nominal_run(scenario: str, estimate_model: str, **options):
    import dataclasses
    import warnings

    import numpy as np

    from scenarios.runner import RunConfig, run

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = run(RunConfig(scenario, write=False, record=False, settings=dataclasses.replace(
            CraneVDCGains(), estimate_model=estimate_model), options={"model": "nominal", **options}))
    t, f = np.asarray(r.series["t"]), np.asarray(r.series["f_est"])
    return r.metrics, float(f[t > t[-1] - 1.0].mean())


@pytest.mark.slow
def test_nominal_model_free_space_adaptation_fixes_eq15s_gravity_but_not_the_mass_and_contact_does_neither():
    """Issue 25, the nominal model (why adaptation does not close the gap in a contact run).

    Free space (crane-free-motion, 7 s): the adapted rigid-body parameters fit the gravity torques at the
    joints, so eq. 15 with the *adapted* G(x_c) (``estimate_model="adapted"``) reads ≈ 0 N at the end
    (measured −24 N; with the nominal G(x_c) 491 N), although object 2's mass itself only reaches
    556 kg of the plant's 585 (from 525: the two joint torques do not separate the bodies' masses).
    In contact (crane-constrained-motion, −8 kN) the payload's weight and the contact force act along
    the same Y at the foot and the plate holds Y still, so the weight error is not in any velocity error
    that drives eq. 31: object 2's mass drifts away from the plant's (measured 522 kg nominal G, 512 kg
    adapted G) and the true force ends at −697 N (nominal G) / −911 N (adapted G) at 9 s."""
    plant = CraneParams().bodies.object2().mass_kg
    start = nominal_model(CraneParams()).bodies.object2().mass_kg
    free_nom, end_nom = _nominal_run("crane-free-motion", "nominal")
    free_ad, end_ad = _nominal_run("crane-free-motion", "adapted")
    assert end_nom > 300.0 and abs(end_ad) < 100.0, (end_nom, end_ad)
    assert start < free_ad["object2_mass_final_kg"] < plant - 10.0, free_ad["object2_mass_final_kg"]
    contact, _ = _nominal_run("crane-constrained-motion", "nominal", f_max_n=-8000.0)
    assert contact["object2_mass_final_kg"] < start, contact["object2_mass_final_kg"]
    assert contact["final_force_true_n"] < -500.0, contact["final_force_true_n"]


def test_calibration_phase_task_and_option():
    """--option calibrate_s: free space (δ_f = 0) up 50 mm, out 0.5 m along X and back, down to the start, then
    the paper's task shifted by calibrate_s; a phase shorter than 4 s is refused."""
    from systems.crane.controllers.vdc.reference import CraneTask

    T = 10.0
    task = CraneTask(contact=True, f_max_n=-8000.0, ramp_down=(T, T + 2.0), free_until_s=T)
    d, phi, chi, _, y, _ = task.at(0.5 * T)
    assert (d, phi) == (0.0, 0.0) and chi == pytest.approx(0.5) and y == pytest.approx(0.05)
    d, phi, chi, chid, y, yd = task.at(T - 1e-9)
    assert d == 0.0 and abs(chi) < 1e-9 and abs(y) < 1e-9 and abs(yd) < 1e-6
    assert task.at(T + 1.0)[:2] == (1.0, pytest.approx(-4000.0))
    assert task.phases()[0] == ("calibration", 0.0, T)
    with pytest.raises(ValueError, match="calibrate_s must be 0 or at least 4 s, got 2"):
        ContactOptions(calibrate_s=2.0)
