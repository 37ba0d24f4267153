"""The crane's cylinder law (seed 001 eq. 113-126) against the project's valve and chamber model."""

from __future__ import annotations

import numpy as np
import pytest

from hydraulics import chamber_volumes_m3, orifice_flows
from systems.crane.params import crane_hydraulics
from scenarios.runner import RunConfig, run
from vdc.subsystems.cylinder import CylinderGains, CylinderLaw

HYD = crane_hydraulics()


@pytest.mark.parametrize("f_cr", [-20000.0, 5000.0, 40000.0])
def test_valve_voltage_inverts_the_orifice_law(f_cr):
    """Eq. 117: the voltage u makes Q_a/x̄ − Q_b/(s̄ − x̄) (eq. 80, with the true volumes) equal u_fd."""
    law = CylinderLaw(HYD, CylinderGains(), sample_time_s=0.003, name="1", adapt=False)
    x, p_a, p_b, p_s = 0.2, 8e6, 4e6, 20e6
    u = law.step(f_cr=f_cr, x=x, xdot=0.01, xdot_r=0.012, p_a=p_a, p_b=p_b, p_s=p_s)
    assert abs(u) < HYD.valve.command_limit_v
    q_a, q_b = orifice_flows(u, p_a, p_b, p_s, HYD.supply.return_pressure_pa, HYD.valve)
    v_a, v_b = chamber_volumes_m3(HYD, x)
    cyl = HYD.cylinder
    u_f = q_a / (v_a / cyl.piston_area_a_m2) - q_b / (v_b / cyl.piston_area_b_m2)
    assert u_f == pytest.approx(law.last["u_fd"], rel=1e-9)


def test_required_pressure_force_adds_the_friction_regressor():
    """Eq. 113: f_pr − f_cr is the friction model Y_f θ_f (here sliding at +5 cm/s: Coulomb + viscous)."""
    law = CylinderLaw(HYD, CylinderGains(), sample_time_s=0.003, name="1", adapt=False)
    for _ in range(200):  # let the bristle state and the speed filter settle at 5 cm/s
        law.step(f_cr=10000.0, x=0.2, xdot=0.05, xdot_r=0.05, p_a=8e6, p_b=4e6, p_s=20e6)
    fr = HYD.friction
    # At 5 cm/s the presliding weight 𝓛 = 1/(1 + (δ₁ x̃)³) ≈ 1e-5 and z = z_ss: Coulomb k_cp plus Φ k_v ẋ.
    assert law.last["f_pr"] - 10000.0 == pytest.approx(fr.k_cp_n + fr.phi * fr.k_vp_n_s_per_m * 0.05, rel=0.01)


def test_run_records_satisfy_the_vpf_identities():
    """On a contact run: p_T3 + p_T4 = p_TO (eq. 144), p_B3 + p_B4 = p_BO (eq. 143), p_B4 = p_T4 (eq. 168)."""
    r = run(RunConfig("crane-force-ramp", write=False, record=False, options={"ramp_s": 1.0}))
    rec = r.log.controller
    for k, t, bo in ((2, "to2", "bo1"), (1, "to1", "bo0")):
        scale = 1.0 + np.max(np.abs(rec[f"vpf_{t}"]))
        np.testing.assert_allclose(rec[f"vpf_t3_{k}"] + rec[f"vpf_t4_{k}"], rec[f"vpf_{t}"], atol=1e-9 * scale)
        np.testing.assert_allclose(rec[f"vpf_b3_{k}"] + rec[f"vpf_b4_{k}"], rec[f"vpf_{bo}"], atol=1e-9 * scale)
        np.testing.assert_allclose(rec[f"vpf_b4_{k}"], rec[f"vpf_t4_{k}"], atol=1e-8 * scale)
    # eq. 155 (Theorem 1's bookkeeping): (V_r − V)ᵀ(F*_r − F*) of object 2 = p_TO2 − p_G
    np.testing.assert_allclose(rec["vpf_net_object2"], rec["vpf_to2"] - rec["vpf_g"],
                               atol=1e-8 * (1.0 + np.max(np.abs(rec["vpf_to2"]))))


def test_stick_term_takes_its_sign_from_f_d():
    """Eq. 113 at rest (𝓛 = 1): the friction term is k_f φ(F_d) with φ(F) = F/(1 + δ|F|) (δ = 1/N), F_d = f_cr
    by default (the paper) or the ``f_d`` the caller passes (the crane's stick_direction); written out here."""
    fr = HYD.friction
    for f_d, k in ((None, fr.k_fp_n), (-2.0, fr.k_fn_n), (0.5, fr.k_fp_n)):
        law = CylinderLaw(HYD, CylinderGains(), sample_time_s=0.003, name="1", adapt=False)
        law.step(f_cr=20000.0, x=0.2, xdot=0.0, xdot_r=-0.001, p_a=8e6, p_b=4e6, p_s=20e6, f_d=f_d)
        f = 20000.0 if f_d is None else f_d
        expected = k * f / (1.0 + fr.delta_per_n * abs(f))
        assert law.last["f_fric_model"] == pytest.approx(expected, rel=1e-9), (f_d, law.last["f_fric_model"])
    assert expected > 0.0 and law.last["f_pr"] - 20000.0 == pytest.approx(expected)
