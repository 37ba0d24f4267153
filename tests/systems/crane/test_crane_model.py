"""Crane (seed 001): parameters, kinematics, the MuJoCo model, the environment law, the hold margin."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from hydraulics import HydraulicActuator
from systems.crane.model import CranePlantConfig, build_crane
from systems.crane.params import CraneParams, EnvironmentParams, crane_valve
from systems.crane.plant import CranePlant
from systems.crane.scenarios import START_XY_M
from vdc import planar as pl
from systems.crane.controllers.vdc.chain import BODIES, BODY_FRAMES, Configuration, backward
from systems.crane.controllers.vdc.kinematics import CraneKinematics

P = CraneParams()
KIN = CraneKinematics(P.geometry)
#: Full reach: boom 10°, jib −10° relative (foot at ≈ 3.18 m).
FULL_REACH = (math.radians(10.0), math.radians(-10.0))


def _plant(q, plate_top=None):
    built = build_crane(CranePlantConfig(params=P, q_build_rad=q, plate_top_y_m=plate_top))
    plant = CranePlant(built, (HydraulicActuator(P.hydraulics), HydraulicActuator(P.hydraulics)))
    plant.reset_at(*q)
    return plant


def test_valve_passes_100_l_min_at_3_5_mpa_per_notch():
    v = crane_valve()
    q = v.c_p1 * 10.0 * math.sqrt(3.5e6)
    assert q * 60e3 == pytest.approx(100.0, rel=1e-12)


def test_cylinder_dimensions_are_the_papers():
    c = P.hydraulics.cylinder
    assert (c.bore_m, c.rod_m, c.stroke_m) == (0.080, 0.045, 0.545)
    assert P.bodies.payload.mass_kg == 475.0


def test_reach_is_about_3_2_m():
    x, _ = KIN.foot(*FULL_REACH)
    assert 3.1 < x < 3.3
    assert all(0.0 < s < P.hydraulics.cylinder.stroke_m for s in KIN.strokes(*FULL_REACH))


def test_triangle_inverse_and_levers_against_finite_differences():
    for q1d, q2d in ((5, -60), (20, -40), (50, -5)):
        q1, q2 = math.radians(q1d), math.radians(q2d)
        x1, x2 = KIN.strokes(q1, q2)
        assert KIN.joints(x1, x2) == pytest.approx((q1, q2), abs=1e-10)
        h = 1e-6
        fd = ((KIN.strokes(q1 + h, q2)[0] - KIN.strokes(q1 - h, q2)[0]) / (2 * h),
              (KIN.strokes(q1, q2 + h)[1] - KIN.strokes(q1, q2 - h)[1]) / (2 * h))
        assert KIN.levers(q1, q2) == pytest.approx(fd, rel=1e-6)
        jq = KIN.jacobian_q(q1, q2)
        for j in (0, 1):
            dq = [0.0, 0.0]
            dq[j] = h
            p1 = KIN.foot(q1 + dq[0], q2 + dq[1])
            p0 = KIN.foot(q1 - dq[0], q2 - dq[1])
            assert jq[0][j] == pytest.approx((p1[0] - p0[0]) / (2 * h), abs=1e-7)
            assert jq[1][j] == pytest.approx((p1[1] - p0[1]) / (2 * h), abs=1e-7)


def test_mujoco_points_match_the_kinematics():
    q = KIN.inverse(*START_XY_M)
    plant = _plant(q)
    d = plant.data
    j1 = d.site("joint1").xpos
    foot = d.site("foot_centre").xpos
    assert foot[0] - j1[0] == pytest.approx(START_XY_M[0], abs=1e-9)
    assert foot[2] - j1[2] == pytest.approx(START_XY_M[1], abs=1e-9)


def _recursion_hold(q):
    cfg = Configuration.at(KIN, *q)
    b = P.bodies
    from systems.crane.params import combine
    bodies = {"object2": combine(b.jib, b.payload), "barrel2": b.barrel2, "rod2": b.rod2, "object1": b.boom,
              "barrel1": b.barrel1, "rod1": b.rod1}
    z = (0.0, 0.0, 0.0)
    net = {n: pl.regressor_product(z, 0.0, z, pl.gravity_in_frame(cfg.frames[BODY_FRAMES[n]].phi),
                                   pl.theta_vector(bodies[n])) for n in BODIES}
    return backward(cfg, net, z, 0.0)["f_c"]


@pytest.mark.parametrize("q", [FULL_REACH, (math.radians(20.0), math.radians(-45.0)), (0.6, -1.0)])
def test_gravity_recursion_equals_virtual_work_on_mujoco(q):
    """Eq. 15's G(x_c) by the backward recursion vs MuJoCo's potential energy (finite differences)."""
    plant = _plant(q)
    vw = plant.static_forces(*q)
    rec = _recursion_hold(q)
    assert rec == pytest.approx(vw, rel=1e-5)


def test_both_cylinders_hold_the_payload_at_full_reach_with_margin():
    plant = _plant(FULL_REACH)
    f1, f2 = plant.static_forces(*FULL_REACH)
    cyl = P.hydraulics.cylinder
    ps = P.hydraulics.supply.supply_pressure_pa
    capacity = cyl.piston_area_a_m2 * ps  # both hold on the piston side (the load compresses them)
    assert f1 > 0 and f2 > 0
    # The lift cylinder's short lever (the friction reflection above) costs margin: measured 1.24 at 22 MPa.
    assert capacity / f1 > 1.2 and capacity / f2 > 2.5, (f1, f2, capacity)
    assert P.hydraulics.supply.relief_pressure_pa < P.sensors.pressure.range_max_pa  # inside the 25 MPa transmitters


def test_loop_gaps_below_0_1_mm_under_full_load():
    """Full reach, the static cylinder forces applied for 1 s: both triangles stay closed."""
    plant = _plant(FULL_REACH)
    f = plant.static_forces(*FULL_REACH)
    m, d = plant.model, plant.data
    gaps = []
    for _ in range(2000):
        d.ctrl[:] = f
        mujoco.mj_step(m, d)
        gaps.append(plant.truth()[-2:])
    assert np.max(gaps) < 1e-4
    assert abs(d.qpos[m.jnt_qposadr[m.joint("boom_joint").id]] - FULL_REACH[0]) < 1e-4


def test_environment_law_least_squares_stiffness_near_paper():
    env = EnvironmentParams()
    d = np.linspace(0.0, env.end_deflection_m, 200)
    f = np.array([env.spring_force_n(x) for x in d])
    k_fit = float(np.sum(d * f) / np.sum(d * d))
    assert f[-1] == pytest.approx(8000.0, rel=1e-9)
    assert f[-1] / d[-1] == pytest.approx(2.25e5, rel=0.02)  # the secant of Fig. 9's end point
    assert 1.9e5 < k_fit < 2.3e5
    assert np.all(np.diff(np.diff(f)) > 0)  # stiffening (Fig. 9: not linear)
    assert env.spring_force_n(-0.01) == 0.0


def test_plate_force_deflection_in_mujoco_follows_the_law():
    """Press the plate with the foot (cylinder forces ramped), then compare deflection and contact force."""
    q = KIN.inverse(*START_XY_M)
    top = START_XY_M[1] - P.geometry.foot_radius_m
    plant = _plant(q, plate_top=top)
    m, d = plant.model, plant.data
    f0 = plant.static_forces(*q)
    plant.start()
    rows = []
    for i in range(6000):
        extra = -min(i * m.opt.timestep, 2.0) * 10000.0
        d.ctrl[0], d.ctrl[1] = f0[0] + extra, f0[1] + 0.5 * extra
        d.qfrc_applied[plant._plate_v] = plant.plate_force(d.qpos[plant._plate_q], d.qvel[plant._plate_v])
        mujoco.mj_step2(m, d)
        plant._contact = plant.contact_force()
        mujoco.mj_step1(m, d)
        if i % 300 == 299:
            rows.append(plant.truth())
    names = plant.truth_names
    fc = np.array([r[names.index("f_contact_true")] for r in rows])
    defl = np.array([r[names.index("plate_deflection")] for r in rows])
    law = np.array([P.environment.spring_force_n(x) for x in defl])
    t = (np.arange(len(rows)) + 1) * 300 * m.opt.timestep
    # After the 2-s ramp only: during it, with the 0.1 N/N geometry, samples were up to 42 % off the law.
    settled = (fc < -500.0) & (t > 2.3)
    assert settled.sum() >= 4
    # quasi-static: the contact force is the spring force (plate mass and damper negligible)
    np.testing.assert_allclose(-fc[settled], law[settled], rtol=0.03, atol=30.0)


@pytest.mark.parametrize("x", [2.5, 2.75, 3.0])
def test_piston_friction_reflected_at_the_foot_is_about_a_tenth(x):
    """Seed 001 Sec. III: the geometry scales piston friction at the tool down "by an order of magnitude".

    The foot's Y force per N at piston k is (J_x^{-T})[Y, k] = ∂x_k/∂Y of the foot (virtual work), here by
    finite differences of the triangles' strokes along the working path (Y = −0.55 m), not by J_x."""
    h = 1e-6
    up = KIN.strokes(*KIN.inverse(x, START_XY_M[1] + h))
    dn = KIN.strokes(*KIN.inverse(x, START_XY_M[1] - h))
    per_1, per_2 = (abs(u - d) / (2 * h) for u, d in zip(up, dn))
    assert 0.08 < per_1 < 0.12, per_1  # lift cylinder: measured 0.100-0.103
    assert 0.06 < per_2 < 0.10, per_2  # jib cylinder: measured 0.071-0.084
    q = KIN.inverse(x, START_XY_M[1])
    (a, b), (c, d) = KIN.jacobian_x(*q)
    det = a * d - b * c
    assert (abs(b / det), abs(a / det)) == pytest.approx((per_1, per_2), rel=1e-5)  # the docs table's J_x^{-T}


def test_transmitter_noise_at_the_foot_is_about_19_n():
    """The docs' claim: 0.1 % FS of 25 MPa on p_a and p_b of both cylinders is ≈ 19 N RMS along Y at {G} (40 N with the first geometry's 0.26 N/N)."""
    sigma = P.sensors.pressure.noise_std_pa
    cyl = P.hydraulics.cylinder
    per_cylinder = sigma * math.hypot(cyl.piston_area_a_m2, cyl.piston_area_b_m2)
    q = KIN.inverse(*START_XY_M)
    (a, b), (c, d) = KIN.jacobian_x(*q)
    det = a * d - b * c
    y_noise = per_cylinder * math.hypot(b / det, a / det)
    assert y_noise == pytest.approx(19.0, abs=1.5)
