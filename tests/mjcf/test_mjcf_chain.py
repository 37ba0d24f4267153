"""The MuJoCo closed chain against the thesis kinematics (eq. 5.32-5.39)."""

import functools
import math
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from systems.boom.model import (
    BOOM_PIVOT,
    CYLINDER_ACTUATOR,
    CYLINDER_PIVOT,
    PISTON_STROKE,
    PlantConfig,
    build_plant,
)
from hydraulics.params import CylinderParams
from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics


@pytest.fixture(scope="module")
def plant():
    return build_plant()


def _set_chain(plant, data, x_m, theta_dot=0.0):
    """Put the rigid closed chain at stroke x via the thesis kinematics (eq. 5.34-5.39)."""
    kin = ClosedChainKinematics(plant.config.geometry)
    st = kin.state_from_stroke(x_m)
    data.qpos[:] = plant.model.qpos0
    data.qvel[:] = 0.0
    data.joint(BOOM_PIVOT).qpos[0] = st.theta
    data.joint(PISTON_STROKE).qpos[0] = st.x
    # {B2} is fixed, so the barrel's elevation moves with q1: φ = φ_rest + (q1 - q1_rest).
    rest = kin.state(plant.config.geometry.rest_angle_rad)
    data.joint(CYLINDER_PIVOT).qpos[0] = plant.model.joint(CYLINDER_PIVOT).qpos0[0] + (st.q1 - rest.q1)
    x_dot, q1_dot, _ = kin.joint_rates(st, theta_dot)
    data.joint(BOOM_PIVOT).qvel[0] = theta_dot
    data.joint(PISTON_STROKE).qvel[0] = x_dot
    data.joint(CYLINDER_PIVOT).qvel[0] = q1_dot
    mujoco.mj_forward(plant.model, data)
    return st


def test_model_counts(plant):
    m = plant.model
    n = plant.config.segments
    assert (m.nq, m.nv, m.nu) == (n + 3, n + 3, 1)
    # world, base, boom_link, cylinder, piston, tip_load, boom_seg_0..N
    assert m.nbody == 6 + n + 1
    assert m.neq == 1 and m.eq(0).name == "rod_pin"
    assert m.nsensor == 13
    assert m.njnt == n + 3


def test_every_element_is_named(plant):
    m = plant.model
    for kind, count in (("body", m.nbody), ("joint", m.njnt), ("geom", m.ngeom), ("site", m.nsite),
                        ("actuator", m.nu), ("sensor", m.nsensor), ("tendon", m.ntendon), ("eq", m.neq)):
        getter = getattr(m, kind)
        names = [getter(i).name for i in range(count)]
        unnamed = [i for i, name in enumerate(names) if not name and not (kind == "body" and i == 0)]
        assert not unnamed, f"unnamed {kind}(s): {unnamed}"
        assert len(set(names)) == len(names), f"duplicate {kind} names"


def test_rest_is_22_68_deg_at_zero_stroke(plant):
    data = plant.make_data()
    assert math.degrees(data.joint(BOOM_PIVOT).qpos[0]) == pytest.approx(22.68, abs=1e-9)
    assert data.joint(PISTON_STROKE).qpos[0] == pytest.approx(0.0, abs=1e-12)
    assert np.linalg.norm(data.site("rod_eye").xpos - data.site("boom_rod_pin").xpos) < 1e-9
    # The rest keyframe is the static equilibrium: the boom hangs below its rigid line.
    assert data.site("tip").xpos[2] < data.site("clamp").xpos[2] + 4.0 * math.sin(math.radians(22.68))


@pytest.mark.parametrize("x", np.linspace(0.0, 0.3, 7))
def test_pin_to_pin_length_matches_eq_5_34(plant, x):
    data = mujoco.MjData(plant.model)
    st = _set_chain(plant, data, float(x))
    geo = plant.config.geometry
    pin_to_pin = np.linalg.norm(data.site("boom_rod_pin").xpos - data.site("base_pin").xpos)
    assert pin_to_pin == pytest.approx(geo.cylinder_length(st.theta), abs=1e-6)
    assert pin_to_pin - geo.x0 == pytest.approx(x, abs=1e-6)
    # The piston side closes the loop too: rod eye on the boom pin.
    assert np.linalg.norm(data.site("rod_eye").xpos - data.site("boom_rod_pin").xpos) < 1e-6


@pytest.mark.parametrize("x", [0.0, 0.1, 0.2, 0.3])
def test_velocity_relations_close_the_loop(plant, x):
    """With ẋ, q̇1 from eq. 5.37-5.38 the rod eye and the boom pin move together."""
    data = mujoco.MjData(plant.model)
    _set_chain(plant, data, float(x), theta_dot=0.7)
    vel = np.zeros(6)
    mujoco.mj_objectVelocity(plant.model, data, mujoco.mjtObj.mjOBJ_SITE, plant.model.site("rod_eye").id, vel, 0)
    v_eye = vel[3:].copy()
    mujoco.mj_objectVelocity(plant.model, data, mujoco.mjtObj.mjOBJ_SITE, plant.model.site("boom_rod_pin").id, vel, 0)
    np.testing.assert_allclose(v_eye, vel[3:], atol=1e-9)


def test_velocity_relations_against_finite_differences(plant):
    kin = ClosedChainKinematics(plant.config.geometry)
    for theta in np.radians([23.0, 35.0, 50.0, 56.0]):
        st = kin.state(theta)
        x_dot, q1_dot, q2_dot = kin.joint_rates(st, 1.0)
        h = 1e-6
        lo, hi = kin.state(theta - h), kin.state(theta + h)
        assert x_dot == pytest.approx((hi.x - lo.x) / (2 * h), rel=1e-6)
        assert q1_dot == pytest.approx((hi.q1 - lo.q1) / (2 * h), rel=1e-6)
        assert q2_dot == pytest.approx((hi.q2 - lo.q2) / (2 * h), rel=1e-6)


def test_stroke_covers_the_scenarios_without_singularity(plant):
    geo, cyl = plant.config.geometry, plant.config.cylinder
    assert math.degrees(geo.angle_range_rad(cyl.stroke_m)[1]) > 55.0
    kin = ClosedChainKinematics(geo, cyl)
    for x in np.linspace(0.0, cyl.stroke_m, 61):
        st = kin.state_from_stroke(float(x))
        assert min(abs(st.sin_q), abs(st.sin_q1), abs(st.sin_q2)) > 0.5


def test_loop_gap_stays_below_0_1_mm_while_the_boom_swings(plant):
    """A cylinder force program swings the boom through most of the stroke, twice."""
    m = plant.model
    data = plant.make_data()
    act = m.actuator(CYLINDER_ACTUATOR).id
    dt = m.opt.timestep
    max_gap = 0.0
    max_x = 0.0
    for k in range(int(8.5 / dt)):
        t = k * dt
        x = data.joint(PISTON_STROKE).qpos[0]
        v = data.joint(PISTON_STROKE).qvel[0]
        # Two smooth cycles 0 -> 0.26 m -> 0, starting and ending at rest on the stop.
        x_ref = 0.0 if t < 0.5 else 0.13 - 0.13 * math.cos(2 * math.pi * 0.25 * (t - 0.5))
        # A stiff PD on the piston force (not the hydraulics): swings the boom through most of the stroke.
        data.ctrl[act] = 5300.0 + 2e5 * (x_ref - x) - 2e4 * v
        mujoco.mj_step(m, data)
        max_gap = max(max_gap, float(np.linalg.norm(data.site("rod_eye").xpos - data.site("boom_rod_pin").xpos)))
        max_x = max(max_x, x)
    assert max_x > 0.2
    assert max_gap < 1e-4, f"loop gap {max_gap * 1e3:.3f} mm"


def test_end_stop_holds_the_boom_at_rest(plant):
    m = plant.model
    data = plant.make_data()
    for _ in range(int(1.0 / m.opt.timestep)):
        mujoco.mj_step(m, data)
    assert data.joint(PISTON_STROKE).qpos[0] == pytest.approx(0.0, abs=2e-4)
    assert data.sensor("piston_endstop_force").data[0] > 1000.0


def test_bad_config_is_rejected():
    with pytest.raises(ValueError, match="segments"):
        PlantConfig(segments=1)
    with pytest.raises(ValueError, match="timestep_s"):
        PlantConfig(timestep_s=-1.0)
    with pytest.raises(ValueError, match="straighten"):
        PlantConfig(cylinder=CylinderParams(stroke_m=1.0))


COMMITTED_MJCF = Path(__file__).resolve().parents[2] / "systems" / "boom" / "plant_default.xml"
REGENERATE = "python -m systems.boom.export --out systems/boom/plant_default.xml"
_NUMBER = re.compile(r"-?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?")


@functools.cache
def _builder_xml() -> str:
    from systems.boom.model import to_xml

    return to_xml()


def test_committed_mjcf_matches_the_builder():
    """systems/boom/plant_default.xml is generated (``REGENERATE``); keep it current.

    It is the builder's output in the numeric environment its first line names (scenarios.numerics):
    compared byte for byte there; elsewhere the test skips saying so (the next test still holds).
    """
    from scenarios.numerics import fingerprint, no_reference
    from systems.boom.export import split_header

    made_in, committed = split_header(COMMITTED_MJCF.read_text())
    model = mujoco.MjModel.from_xml_string(committed)
    assert model.nkey == 1 and model.key("rest").id == 0
    if made_in != fingerprint():
        pytest.skip(no_reference("committed MJCF", [made_in] if made_in else [], REGENERATE))
    assert committed == _builder_xml(), f"regenerate with: {REGENERATE}"


def test_committed_mjcf_matches_the_builder_in_any_numeric_environment():
    """Everything but the numbers byte for byte, the numbers within the cross-environment spread.

    Not a physics tolerance, a reproducibility statement: the FE-tuned hinges come from a
    least-squares fit and an eigenproblem whose last digits are the BLAS kernel's.  Measured
    between 48737fc32badf9e4 (OpenBLAS SkylakeX kernel) and 0f5b69ce55b7acd2 (Haswell) on the
    same machine: 4.4e-5 relative on the numbers >= 1 (hinge stiffness 166897 vs 166890),
    4.3e-5 absolute on those < 1 (modal armature coefficients, rest angles); the bound
    below is 1e-4 relative + 1e-4 absolute (the largest measured difference uses 0.42 of it).
    """
    from systems.boom.export import split_header

    _, committed = split_header(COMMITTED_MJCF.read_text())
    built = _builder_xml()
    assert _NUMBER.split(committed) == _NUMBER.split(built), f"the MJCF's structure changed: {REGENERATE}"
    have = np.array([float(v) for v in _NUMBER.findall(committed)])
    want = np.array([float(v) for v in _NUMBER.findall(built)])
    np.testing.assert_allclose(have, want, rtol=1e-4, atol=1e-4, err_msg=f"regenerate with: {REGENERATE}")
