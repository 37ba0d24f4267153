"""The KUKA 361's model: pinned counts and names, the published kinematics, parameter validation."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from systems.kuka.model import build_model, mjcf
from systems.kuka.params import (DriveParams, EndEffectorParams, KukaParams, LinkParams, PlateParams,
                                 check_inertia, spring_torque_nm)


def _ocl_flange(q):
    """OCL ``Kuka361Kinematics::JntToCart`` for the ZXXZXZ equivalent (q = q_eq): the flange position (m)."""
    l1, l2, l3, l6 = 1.020, 0.480, 0.645, 0.120
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    c23, s23 = math.cos(q[1] + q[2]), math.sin(q[1] + q[2])
    c4, s4, c5, s5 = math.cos(q[3]), math.sin(q[3]), math.cos(q[4]), math.sin(q[4])
    z = np.array((-s1 * c23 * c4 * s5 - c1 * s4 * s5 - s1 * s23 * c5,
                  c1 * c23 * c4 * s5 - s1 * s4 * s5 + c1 * s23 * c5, -s23 * c4 * s5 + c23 * c5))
    dwv = math.cos(q[1]) * l2 + c23 * l3
    dwh = math.sin(q[1]) * l2 + s23 * l3
    return z * l6 + np.array((-s1 * dwh, c1 * dwh, l1 + dwv)), z


def test_counts_and_names_are_pinned():
    m = build_model()
    assert (m.nbody, m.njnt, m.nq, m.nv, m.nu, m.nsensor, m.ngeom) == (9, 6, 6, 6, 6, 2, 16)
    for k in range(1, 7):
        assert m.joint(f"j{k}").type == mujoco.mjtJoint.mjJNT_HINGE
        m.body(f"link{k}")
        m.actuator(f"drive{k}")
    for name in ("ball1", "ball2", "ball3", "plate"):
        m.geom(name)
    m.site("wrist_c")
    assert m.sensor("wrist_force").type == mujoco.mjtSensor.mjSENS_FORCE
    assert m.sensor("wrist_torque").type == mujoco.mjtSensor.mjSENS_TORQUE
    assert m.body(int(m.site("wrist_c").bodyid[0])).name == "end_effector"
    assert m.body(int(m.body("end_effector").parentid[0])).name == "link6"


def test_armature_is_rotor_inertia_times_gear_squared_and_damping_the_viscous_friction():
    p = KukaParams()
    m = build_model(p)
    for k, d in enumerate(p.drives, start=1):
        dof = m.joint(f"j{k}").dofadr[0]
        assert m.dof_armature[dof] == pytest.approx(d.rotor_inertia_kg_m2 * d.gear_ratio**2, rel=1e-12)
        assert m.dof_damping[dof] == pytest.approx(d.viscous_nm_s_rad, rel=1e-12)


def test_flange_matches_the_published_kinematics():
    """C (the flange, L6 past the wrist centre) against OCL's closed-form JntToCart at random poses (1e-12 m)."""
    m = build_model()
    d = mujoco.MjData(m)
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(-1.5, 1.5, 6)
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        pos, z = _ocl_flange(q)
        assert np.max(np.abs(d.site("wrist_c").xpos - pos)) < 1e-12
        assert np.max(np.abs(d.body("end_effector").xmat.reshape(3, 3)[:, 2] - z)) < 1e-12


def test_contacts_only_between_balls_and_plate_frictionless_and_stiff():
    m = build_model(timestep_s=0.0005)
    balls = [m.geom(f"ball{i}").id for i in (1, 2, 3)]
    plate = m.geom("plate").id
    for g in range(m.ngeom):
        for h in range(g + 1, m.ngeom):
            collide = (m.geom_contype[g] & m.geom_conaffinity[h]) or (m.geom_contype[h] & m.geom_conaffinity[g])
            assert bool(collide) == ({g, h} in [{b, plate} for b in balls])
    for g in (*balls, plate):
        assert m.geom_condim[g] == 1
        assert m.geom_solref[g][0] == pytest.approx(0.001) and m.geom_solref[g][1] == 1.0
        assert m.geom_solimp[g][0] >= 0.99


def test_plate_tilt_is_about_x_through_its_top_centre():
    p = KukaParams()
    m = build_model(p, plate_tilt_deg=5.5)
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    R = d.body("plate_body").xmat.reshape(3, 3)
    assert R[:, 2] == pytest.approx((0.0, -math.sin(math.radians(5.5)), math.cos(math.radians(5.5))), abs=1e-12)
    assert d.body("plate_body").xpos == pytest.approx(p.plate.top_center_m, abs=1e-12)
    top = d.geom("plate").xpos + R[:, 2] * p.plate.thickness_m / 2
    assert top == pytest.approx(p.plate.top_center_m, abs=1e-12)


def test_fitted_links_are_physical():
    """Positive definite inertias with the triangle inequality; moving mass ≈ 300 kg robot less its base."""
    p = KukaParams()
    for link in p.links:
        check_inertia(link.name, link.mass_kg, link.inertia_kg_m2)
    assert 180.0 < p.total_arm_mass_kg < 260.0


def test_spring_torque_follows_the_published_geometry():
    """F l r sin q2 / d, d the distance of the two attachment points, checked by the points themselves."""
    p = KukaParams()
    s = p.spring
    for q2 in (-1.0, -0.2, 0.0, 0.5, 1.3):
        a = np.array((0.0, s.base_arm_m))  # base point on the arm's vertical axis
        b = s.link_arm_m * np.array((math.sin(q2), math.cos(q2)))  # link-2 point, turned by q2
        d = np.linalg.norm(b - a)
        u = (b - a) / d
        lever = abs(b[0] * u[1] - b[1] * u[0])  # moment arm of the line of force about joint 2
        assert abs(spring_torque_nm(p, q2)) == pytest.approx(s.force_n * lever, rel=1e-12, abs=1e-9)
        assert math.copysign(1.0, spring_torque_nm(p, q2)) == math.copysign(1.0, q2) or q2 == 0.0


@pytest.mark.parametrize("make, match", [
    (lambda: dataclasses.replace(KukaParams().links[0], mass_kg=-1.0), "mass_kg"),
    (lambda: LinkParams("link1", (0, 0, 0), (0, 0, 2), 1.0, (0, 0, 0), (1, 1, 1, 0, 0, 0)), "unit vector"),
    (lambda: LinkParams("link1", (0, 0, 0), (0, 0, 1), 1.0, (0, 0, 0), (1, 1, 3, 0, 0, 0)), "triangle"),
    (lambda: DriveParams(gear_ratio=0.5, torque_constant_nm_a=0.1, rotor_inertia_kg_m2=1e-4, coulomb_nm=1.0,
                         viscous_nm_s_rad=1.0), "gear_ratio"),
    (lambda: EndEffectorParams(ball_radius_m=float("nan")), "ball_radius_m"),
    (lambda: PlateParams(tilt_deg=45.0), "tilt_deg"),
    (lambda: mjcf(timestep_s=0.01), "timestep_s"),
])
def test_bad_parameters_are_one_line_errors(make, match):
    with pytest.raises(ValueError, match=match) as info:
        make()
    assert "\n" not in str(info.value)
