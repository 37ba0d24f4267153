"""The KUKA 361's signal table (seed 002): CSV columns, Rerun plots, the CLI summary, body entities.

Truth rows from :meth:`systems.kuka.plant.KukaPlant.truth`; the command rows
are the six motor current references; controller rows from the controller's
``record`` (the VDC's :mod:`systems.kuka.controllers.vdc`; NaN where a
controller does not record them, e.g. the joint PD).  Forces N, moments N m,
positions in the plate's nominal frame (m), as in the paper's Figs. 2-6.
"""

from __future__ import annotations

from scenarios.signals import GREEN, GREY, ORANGE, RED, Metric, Signal, SignalTable

_FORCE, _MOMENT, _MOTION, _BALLS, _JOINTS, _DRIVES = ("Force (Figs. 2, 3, 5)", "Moments (Figs. 4, 6)",
                                                       "Motion (Figs. 3-6)", "Balls", "Joints", "Drives")
_FZ, _M, _XY, _XYERR, _Z, _FN, _NB = ("F_z [N]", "Moments [N m]", "Position in plate frame [m]",
                                      "Position error [mm]", "z above plate [mm]", "Ball normal force [N]",
                                      "Balls in contact")
_Q, _I, _TILT = "Joint angle [rad]", "Motor current [A]", "End-effector tilt [deg]"


def _s(name, unit, description, source="truth", **kw) -> Signal:
    return Signal(name, unit, description, source, **kw)


SIGNALS = SignalTable(
    (
        _s("t", "s", "sample time", "time"),
        _s("f_z_ref", "N", "desired contact force along z of the plate (> 0 pressing)", "controller", tab=_FORCE,
           view=_FZ, label="ref", color=GREY),
        _s("f_z", "N", "contact force along z as the controller sees it (wrist sensor, plate frame)", "controller",
           tab=_FORCE, view=_FZ, label="measured"),
        _s("f_z_true", "N", "true total normal force of the three balls (mj_contactForce)", tab=_FORCE, view=_FZ,
           label="true", color=GREEN),
        _s("m_x_ref", "N m", "desired contact moment about x of the plate", "controller"),
        _s("m_y_ref", "N m", "desired contact moment about y of the plate", "controller"),
        _s("m_x", "N m", "contact moment about x as the controller sees it", "controller", tab=_MOMENT, view=_M,
           label="m_x"),
        _s("m_y", "N m", "contact moment about y as the controller sees it", "controller", tab=_MOMENT, view=_M,
           label="m_y", color=ORANGE),
        _s("m_x_true", "N m", "true contact moment about x (nominal plate frame, ball-circle centre)", tab=_MOMENT,
           view=_M, label="m_x true", color=GREEN),
        _s("m_y_true", "N m", "true contact moment about y", tab=_MOMENT, view=_M, label="m_y true", color=RED),
        _s("x", "m", "end-effector x in the plate frame (encoders' kinematics)", "controller", tab=_MOTION, view=_XY,
           label="x"),
        _s("y", "m", "end-effector y in the plate frame (encoders' kinematics)", "controller", tab=_MOTION, view=_XY,
           label="y", color=ORANGE),
        _s("z", "m", "end-effector z in the plate frame (encoders' kinematics)", "controller"),
        _s("x_ref", "m", "desired x in the plate frame", "controller", tab=_MOTION, view=_XY, label="x ref",
           color=GREY),
        _s("y_ref", "m", "desired y in the plate frame", "controller", tab=_MOTION, view=_XY, label="y ref",
           color=GREY),
        _s("x_error", "m", "x_ref − x", "derived", csv=False, tab=_MOTION, view=_XYERR, label="x", plot_unit="mm",
           plot_scale=1e3, formula=lambda s: s["x_ref"] - s["x"]),
        _s("y_error", "m", "y_ref − y", "derived", csv=False, tab=_MOTION, view=_XYERR, label="y", plot_unit="mm",
           plot_scale=1e3, color=ORANGE, formula=lambda s: s["y_ref"] - s["y"]),
        _s("yaw", "rad", "end-effector rotation about z of the plate from the start (encoders' kinematics)",
           "controller"),
        _s("yaw_ref", "rad", "desired rotation about z of the plate", "controller"),
        _s("x_true", "m", "true ball-circle centre x in the nominal plate frame"),
        _s("y_true", "m", "true ball-circle centre y in the nominal plate frame"),
        _s("z_true", "m", "true height of the balls' lowest points above the nominal plate", tab=_MOTION, view=_Z,
           label="true", plot_unit="mm", plot_scale=1e3),
        _s("balls_in_contact", "-", "number of balls with a normal force > 0", tab=_BALLS, view=_NB, label="n"),
        _s("fn_ball1", "N", "true normal force of ball 1 (mj_contactForce)", tab=_BALLS, view=_FN, label="ball 1"),
        _s("fn_ball2", "N", "true normal force of ball 2", tab=_BALLS, view=_FN, label="ball 2", color=ORANGE),
        _s("fn_ball3", "N", "true normal force of ball 3", tab=_BALLS, view=_FN, label="ball 3", color=GREEN),
        *(_s(f"q{k}", "rad", f"true joint {k} angle", tab=_JOINTS, view=_Q, label=f"q{k}") for k in range(1, 7)),
        *(_s(f"qd{k}", "rad/s", f"true joint {k} rate") for k in range(1, 7)),
        *(_s(f"i{k}_ref", "A", f"motor {k} current reference (the command)", "command", tab=_DRIVES, view=_I,
             label=f"i{k}") for k in range(1, 7)),
        *(_s(f"i{k}_applied", "A", f"motor {k} current after the ±5.1 A limit") for k in range(1, 7)),
        *(_s(f"tau{k}", "N m", f"joint {k} torque of the drive law (motor, Coulomb, offset, spring)")
          for k in range(1, 7)),
        _s("vpf_sum", "W", "sum of the virtual power flows (VDC)", "controller"),
        _s("vpf_c", "W", "virtual power flow at the cutting point C (VDC)", "controller", optional=True),
        _s("vpf_residual", "W", "largest subsystem power-balance residual (VDC)", "controller", optional=True),
        _s("params_outside_bounds", "-", "adapted parameters outside their bounds (VDC)", "controller"),
        _s("params_at_bounds", "-", "adapted parameters at a bound (VDC)", "controller", optional=True),
        _s("f_z_filt", "N", "filtered contact force η̃_f along z (eq. 24, VDC)", "controller", optional=True,
           tab=_FORCE, view=_FZ, label="filtered (eq. 24)", color=ORANGE),
        _s("tilt_x", "rad", "end-effector tilt about x of the nominal plate (encoders' kinematics, VDC)",
           "controller", optional=True, tab=_MOMENT, view=_TILT, label="about x", plot_unit="deg",
           plot_scale=57.29577951308232),
        _s("tilt_y", "rad", "end-effector tilt about y of the nominal plate (VDC)", "controller", optional=True,
           tab=_MOMENT, view=_TILT, label="about y", plot_unit="deg", plot_scale=57.29577951308232, color=ORANGE),
        _s("v_z", "m/s", "end-effector velocity along the constraint normal (VDC)", "controller", optional=True),
        _s("v_z_r", "m/s", "its required value (eq. 26, VDC)", "controller", optional=True),
        _s("tau_max_n_m", "N m", "largest joint torque commanded (VDC)", "controller", optional=True),
    ),
    layout=((_FORCE, (_FZ,)), (_MOMENT, (_M, _TILT)), (_MOTION, (_XY, _XYERR, _Z)), (_BALLS, (_FN, _NB)),
            (_JOINTS, (_Q,)), (_DRIVES, (_I,))),
)

#: The CLI's run summary (a row shows only if the scenario's metrics have it).
METRICS = (
    Metric("approach_speed_mm_s", "approach speed before the first touch", "mm/s"),
    Metric("first_touch_s", "first ball touches", "s"),
    Metric("min_normal_force_after_touch_n", "min ball normal force after all touched", "N"),
    Metric("lost_contact_samples", "samples with a ball lifted after all three touched", ""),
    Metric("overshoot_n", "force overshoot after touch-down", "N"),
    Metric("steady_force_error_n", "steady |F − F_ref| (true)", "N"),
    Metric("max_force_error_during_move_pct", "max |F − F_ref| during the Y motion", "%"),
    Metric("max_x_error_mm", "max |x error| during the Y motion", "mm"),
    Metric("max_y_error_mm", "max |y error| during the Y motion", "mm"),
    Metric("all_balls_after_first_touch_s", "first touch → all three balls in contact", "s"),
    Metric("moment_x_at_first_touch_n_m", "m_x at first touch (measured)", "N m"),
    Metric("max_joint_error_mrad", "max joint tracking error (free motion)", "mrad"),
    Metric("final_joint_error_mrad", "final joint error (free motion)", "mrad"),
    Metric("peak_current_a", "peak motor current", "A"),
    Metric("params_outside_bounds", "adapted parameters outside their bounds (max)", ""),
    Metric("real_time_factor", "real-time factor", "×"),
)

BODY_ENTITIES = {**{f"link{k}": f"world/robot/link{k}" for k in range(1, 7)},
                 "end_effector": "world/robot/end_effector", "plate_body": "world/plate"}
