"""mjcf.closed_chain: a loop closed by the helper holds a loaded pin to the µm (vs MuJoCo's default softness)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from mjcf.closed_chain import add_site_connect, loop_solref, solimp


def _pendulum_pair(timestep_s: float, *, stiff: bool) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """Two 1 m links hinged to the world 1 m apart, their free ends pinned together by a connect (a closed chain)."""
    spec = mujoco.MjSpec()
    spec.option.timestep = timestep_s
    for k, x in enumerate((0.0, 1.0)):
        body = spec.worldbody.add_body(name=f"link{k}", pos=[x, 0.0, 0.0])
        body.add_joint(name=f"hinge{k}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 1.0, 0.0])
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, 0.5 - x, 0, -0.8], size=[0.02, 0, 0],
                      mass=5.0)
        body.add_site(name=f"end{k}", pos=[0.5 - x, 0.0, -0.8])
    if stiff:
        add_site_connect(spec, "pin", "end0", "end1", timestep_s=timestep_s)
    else:
        eq = spec.add_equality(name="pin", type=mujoco.mjtEq.mjEQ_CONNECT)
        eq.objtype, eq.name1, eq.name2 = mujoco.mjtObj.mjOBJ_SITE, "end0", "end1"
    model = spec.compile()
    return model, mujoco.MjData(model)


def _gap_after(model, data, seconds: float) -> float:
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)
    return float(np.linalg.norm(data.site("end0").xpos - data.site("end1").xpos))


def test_stiff_loop_keeps_the_pin_closed_under_gravity():
    stiff = _gap_after(*_pendulum_pair(5e-4, stiff=True), 1.0)
    soft = _gap_after(*_pendulum_pair(5e-4, stiff=False), 1.0)
    assert stiff < 6e-5  # measured 2.0e-5 m while the chain swings
    assert soft > 300 * stiff  # measured 2.0e-2 m: MuJoCo's default 20 ms softness


def test_settings_and_bad_input():
    assert loop_solref(5e-4) == [1e-3, 1.0]
    assert loop_solref(5e-4, (0.02, 1.0)) == [0.02, 1.0]
    assert solimp() == [0.99, 0.999, 0.001, 0.5, 2.0]
    with pytest.raises(ValueError, match="timestep_s"):
        loop_solref(0.0)
    with pytest.raises(ValueError, match="solimp"):
        solimp((0.9, 0.95))
