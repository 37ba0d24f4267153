"""The KUKA 361's scenarios (seed 002 Sec. 4): each builds a :class:`scenarios.system.Setup`.

The working pose (:func:`working_pose`): q1 = −90° turns the arm into the
x-z plane (the recording's side view), the wrist centre at x = 0.72 m,
z = 0.95 m (q2 ≈ 0.60, q3 ≈ 1.77 rad, away from the
upright singularity and from the stretched one), q4 = q6 = 0 and
q5 = π − q2 − q3, so that the end-effector's z axis points straight down (its
x axis along world −y).  The plate is centred under the ball circle, its
top ``gap_m`` below the balls' lowest points; its nominal frame {P} has world
axes, so the start position in {P} is (0, 0).

* ``kuka-force-regulation`` (Fig. 2): 20 N from t = 0 (the approach at A_f·F_d),
  a step to 30 N at 20 s, a ramp to 20 N over 26-32 s (amplitudes CHOSEN; the
  paper shows "step and ramp inputs" without numbers).
* ``kuka-hybrid`` (Figs. 3-4): 40 N; from 20 s to 27 s the ball circle moves
  along Y of {P} at 30 mm/s.
* ``kuka-inclined`` (Figs. 5-6): as ``kuka-hybrid`` with the plate tilted 5.5°
  about X, unknown to the controller.
* ``kuka-free-motion``: a quintic point-to-point move in joint space without
  contact (the plate 0.4 m below), tracked by the joint PD.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from scenarios.system import Setup
from systems.kuka.params import KukaParams

#: Wrist-centre position of the working pose (m): reach from the axis-1 line and height.
WORKING_WRIST_YZ_M = (0.72, 0.95)


def working_pose(params: KukaParams | None = None, wrist_yz_m=WORKING_WRIST_YZ_M) -> tuple:
    """Joint angles (rad) putting the wrist centre at (reach, height) ``wrist_yz_m``, q1 = −90° (reach along
    world +x), the end-effector pointing down.

    Closed-form two-link inverse kinematics of L2, L3 (elbow up, q3 > 0).
    """
    p = KukaParams() if params is None else params
    l1 = p.links[1].pos_m[2]
    l2, l3 = p.links[2].pos_m[2], p.links[3].pos_m[2]
    y, z = wrist_yz_m[0], wrist_yz_m[1] - l1
    c3 = (y * y + z * z - l2 * l2 - l3 * l3) / (2 * l2 * l3)
    if not -1.0 < c3 < 1.0:
        raise ValueError(f"wrist position {wrist_yz_m!r} m is out of reach")
    q3 = math.acos(c3)
    q2 = math.atan2(y, z) - math.atan2(l3 * math.sin(q3), l2 + l3 * math.cos(q3))
    return (-math.pi / 2, q2, q3, 0.0, math.pi - q2 - q3, 0.0)


def _place_plate(params: KukaParams, q0, gap_m: float, tilt_deg: float) -> KukaParams:
    """``params`` with the plate centred under the ball circle at ``q0``, its top ``gap_m`` below the balls."""
    import mujoco

    from systems.kuka.model import build_model

    model = build_model(params)
    data = mujoco.MjData(model)
    data.qpos[:] = q0
    mujoco.mj_kinematics(model, data)
    ee = params.end_effector
    r = ee.ball_radius_m
    balls = np.array([data.geom(f"ball{i}").xpos for i in (1, 2, 3)])
    center = balls.mean(axis=0)
    low = float(balls[:, 2].min()) - r
    plate = dataclasses.replace(params.plate, top_center_m=(float(center[0]), float(center[1]), low - gap_m),
                                tilt_deg=tilt_deg)
    return dataclasses.replace(params, plate=plate)


def _task(params: KukaParams, q0, *, f_points, moves=()):
    from systems.kuka.task import KukaTask, PlateFrame

    return KukaTask(start_q_rad=tuple(q0), start_xy_m=(0.0, 0.0),
                    plate_frame=PlateFrame(origin_m=params.plate.top_center_m), f_z_points=tuple(f_points),
                    moves=tuple(moves))


def _build(config, params: KukaParams, task, duration_s: float, metrics, *, reference=None, adapt=True,
           extra_info=None, controller_name: str | None = None, default_gains: str | None = None) -> Setup:
    from systems.kuka.controllers import make_controller
    from systems.kuka.plant import KukaPlant
    from systems.kuka.sensors import KukaSensors

    plant = KukaPlant(params, timestep_s=config.plant.timestep_s, friction=config.plant.friction)
    plant.reset(task.start_q_rad)
    sensors = KukaSensors(plant, np.random.default_rng(config.seed))
    from systems.kuka.controllers import settings as default_settings

    name = config.controller if controller_name is None else controller_name
    if name == config.controller and config.settings is not None:
        chosen = config.settings  # --gains or a settings file
    else:  # the scenario's own default set (Fig. 2's for the force regulation)
        chosen = default_settings(name, default_gains if name == "vdc" else None)
    controller, info = make_controller(name, params, task, chosen, reference=reference, adapt=adapt)
    info = {**info, "start_q_rad": list(task.start_q_rad), "plate_top_center_m": list(params.plate.top_center_m),
            "plate_tilt_deg": params.plate.tilt_deg, **(extra_info or {})}

    def scene(series: dict) -> dict:
        return {"points": contact_arrows(params, series)}

    return Setup(plant, sensors, controller, duration_s, name, lambda s: metrics(s, controller),
                 info=info, scene=scene)


def contact_arrows(params: KukaParams, series: dict, *, scale_m_per_n: float = 0.004, dots: int = 6) -> dict:
    """The balls' normal forces as dotted arrows for the recording (entity → (n, 3) world points).

    Each ball's arrow starts at its contact point (the ball's lowest point)
    and points up along the plate's nominal normal, ``scale_m_per_n`` m per N,
    drawn as ``dots`` points (the recording draws points, not arrows); NaN
    (nothing drawn) while the ball is off the plate.
    """
    import mujoco

    from systems.kuka.model import build_model

    model = build_model(params)
    data = mujoco.MjData(model)
    n = len(series["t"])
    q = np.stack([series[f"q{k}"] for k in range(1, 7)], axis=1)
    stride = max(1, n // 4000)
    centres = np.full((n, 3, 3), np.nan)
    ids = [model.geom(f"ball{i}").id for i in (1, 2, 3)]
    last = None
    for j in range(n):
        if j % stride == 0 or last is None:
            data.qpos[:] = q[j]
            mujoco.mj_kinematics(model, data)
            last = np.array([data.geom_xpos[g] for g in ids])
        centres[j] = last
    r = params.end_effector.ball_radius_m
    out = {}
    for b in range(3):
        fn = np.asarray(series[f"fn_ball{b + 1}"], dtype=float)
        base = centres[:, b, :] - np.array((0.0, 0.0, r))
        on = fn > 0.0
        for k in range(dots):
            pts = base + np.outer(fn * scale_m_per_n * (k / max(1, dots - 1)), (0.0, 0.0, 1.0))
            pts[~on] = np.nan
            out[f"world/contact/ball{b + 1}/f{k}"] = pts
    return out


def force_regulation(config) -> Setup:
    """``kuka-force-regulation`` (:class:`systems.kuka.options.ForceRegulationOptions`)."""
    from systems.kuka.metrics import contact_metrics

    o = config.options
    base = KukaParams()
    q0 = working_pose(base)
    params = _place_plate(base, q0, o.gap_m, o.tilt_deg)
    f_points = ((0.0, o.f_n), (o.step_time_s, o.f_n), (o.step_time_s, o.step_to_n), (o.ramp_start_s, o.step_to_n),
                (o.ramp_end_s, o.ramp_to_n))
    task = _task(params, q0, f_points=f_points)

    def metrics(series, controller):
        return contact_metrics(series, steady_window_s=(o.step_time_s - 3.0, o.step_time_s),
                               final_window_s=(o.duration_s - 3.0, o.duration_s), move_window_s=None,
                               controller=controller)

    return _build(config, params, task, o.duration_s, metrics, adapt=o.adapt, default_gains="fig2",
                  extra_info={"gap_m": o.gap_m, "force_points_n": [list(p) for p in f_points]})


def hybrid(config) -> Setup:
    """``kuka-hybrid`` and ``kuka-inclined`` (:class:`systems.kuka.options.HybridOptions`)."""
    from systems.kuka.metrics import contact_metrics
    from systems.kuka.task import Move

    o = config.options
    base = KukaParams()
    q0 = working_pose(base)
    params = _place_plate(base, q0, o.gap_m, o.tilt_deg)
    task = _task(params, q0, f_points=((0.0, o.f_n),),
                 moves=(Move(o.move_start_s, o.move_end_s, v_y_m_s=o.v_y_m_s),))

    def metrics(series, controller):
        return contact_metrics(series, steady_window_s=(o.move_start_s - 3.0, o.move_start_s),
                               final_window_s=(o.duration_s - 2.0, o.duration_s),
                               move_window_s=(o.move_start_s, o.move_end_s), controller=controller,
                               tilt_deg=o.tilt_deg, v_y_m_s=o.v_y_m_s)

    return _build(config, params, task, o.duration_s, metrics, adapt=o.adapt,
                  default_gains="fig5" if o.tilt_deg else "fig3",
                  extra_info={"gap_m": o.gap_m, "f_n": o.f_n, "v_y_m_s": o.v_y_m_s,
                              "move_window_s": [o.move_start_s, o.move_end_s]})


def free_motion(config) -> Setup:
    """``kuka-free-motion`` (:class:`systems.kuka.options.FreeMotionOptions`): a quintic joint-space move."""
    from systems.kuka.metrics import free_motion_metrics

    o = config.options
    base = KukaParams()
    q0 = np.array(working_pose(base))
    params = _place_plate(base, q0, 0.4, 0.0)
    dq = np.radians([o.dq1_deg, o.dq2_deg, o.dq3_deg, o.dq_wrist_deg, o.dq_wrist_deg, o.dq_wrist_deg])
    t0, T = o.hold_s, o.move_s

    def reference(t_s: float):
        s = min(max((t_s - t0) / T, 0.0), 1.0)
        shape = s**3 * (10 - 15 * s + 6 * s * s)
        rate = 30 * s * s * (1 - s) ** 2 / T
        return q0 + dq * shape, dq * rate

    task = _task(params, q0, f_points=((0.0, 0.0),))

    def metrics(series, controller):
        return free_motion_metrics(series, move_window_s=(t0, t0 + T))

    # the joint PD whatever --controller says: the VDC has no joint-space reference to follow
    return _build(config, params, task, 2 * o.hold_s + o.move_s, metrics, reference=reference,
                  extra_info={"dq_rad": dq.tolist()}, controller_name="pd")
