"""The crane's signal table (seed 001): CSV columns, Rerun entities, CLI summary.

Ground truth from :meth:`systems.crane.plant.CranePlant.truth`; references,
estimates and the VDC's internals from :class:`systems.crane.controllers.vdc.wiring.CraneWiring`'s
``record``.  Positions are the end effector {G} in the crane's planar frame
(X outward, Y up, origin joint 1; {C} has the same axes).  Plots follow
seed 001 Figs. 8, 11-15: forces in kN, position error in mm, pressures in MPa.
"""

from __future__ import annotations

from scenarios.signals import BLUE, GREEN, GREY, ORANGE, RED, Metric, Signal, SignalTable

_FORCE_TAB, _MOTION_TAB, _ACT_TAB, _ADAPT_TAB = "Contact force (Figs. 8, 11)", "Motion (Fig. 12)", \
    "Actuators (Figs. 13-15)", "Adaptation"
_F, _FERR, _X, _XERR, _Y = "Contact force Y of {C} [kN]", "Force error [N]", "X of {C} [m]", "X error [mm]", \
    "Y of {C} [m]"
_U, _P, _XD, _FC = "Valve voltage [V]", "Pressures [MPa]", "Piston velocity [m/s]", "Piston force [kN]"
_M = "Object-2 mass estimate [kg]"


def _s(name, unit, description, source="truth", **kw) -> Signal:
    return Signal(name, unit, description, source, **kw)


SIGNALS = SignalTable(
    (
        _s("t", "s", "sample time", "time"),
        _s("f_ref", "N", "desired contact force φ_d along Y of {C} (< 0: pushing down; eq. 34)", "controller",
           tab=_FORCE_TAB, view=_F, label="ref", plot_unit="kN", plot_scale=1e-3, color=GREY),
        _s("f_est", "N", "pressure-based contact force estimate φ (eq. 15), what the controller uses", "controller",
           tab=_FORCE_TAB, view=_F, label="estimate", plot_unit="kN", plot_scale=1e-3, color=ORANGE),
        _s("f_contact_true", "N", "true contact force along Y of {C} (MuJoCo contact; never to the controller)",
           tab=_FORCE_TAB, view=_F, label="true", plot_unit="kN", plot_scale=1e-3, color=GREEN),
        _s("f_error_true", "N", "f_ref − f_contact_true", "derived", csv=False, tab=_FORCE_TAB, view=_FERR,
           label="ref − true", color=RED, formula=lambda s: s["f_ref"] - s["f_contact_true"]),
        _s("f_error_est", "N", "f_est − f_contact_true (the estimate's error)", "derived", csv=False,
           tab=_FORCE_TAB, view=_FERR, label="est − true", color=ORANGE,
           formula=lambda s: s["f_est"] - s["f_contact_true"]),
        _s("x_ref", "m", "desired end-effector X (start + χ_d)", "controller", tab=_MOTION_TAB, view=_X,
           label="ref", color=GREY),
        _s("x", "m", "true end-effector X (the foot sphere's centre)", tab=_MOTION_TAB, view=_X, label="true"),
        _s("x_error", "m", "x_ref − x (true)", "derived", csv=False, tab=_MOTION_TAB, view=_XERR, label="error",
           plot_unit="mm", plot_scale=1e3, color=RED, formula=lambda s: s["x_ref"] - s["x"]),
        _s("y_ref", "m", "desired end-effector Y (start, or start + y_d in free space)", "controller",
           tab=_MOTION_TAB, view=_Y, label="ref", color=GREY),
        _s("y", "m", "true end-effector Y", tab=_MOTION_TAB, view=_Y, label="true"),
        _s("u1", "V", "valve voltage, lift cylinder", "command", tab=_ACT_TAB, view=_U, label="u1"),
        _s("u2", "V", "valve voltage, jib cylinder", "command", tab=_ACT_TAB, view=_U, label="u2", color=ORANGE),
        _s("p_a1", "Pa", "lift cylinder, piston-side pressure", tab=_ACT_TAB, view=_P, label="p_a1",
           plot_unit="MPa", plot_scale=1e-6),
        _s("p_b1", "Pa", "lift cylinder, rod-side pressure", tab=_ACT_TAB, view=_P, label="p_b1", plot_unit="MPa",
           plot_scale=1e-6, color=GREEN),
        _s("p_a2", "Pa", "jib cylinder, piston-side pressure", tab=_ACT_TAB, view=_P, label="p_a2",
           plot_unit="MPa", plot_scale=1e-6, color=ORANGE),
        _s("p_b2", "Pa", "jib cylinder, rod-side pressure", tab=_ACT_TAB, view=_P, label="p_b2", plot_unit="MPa",
           plot_scale=1e-6, color=RED),
        _s("f_est_x", "N", "estimated contact force along X of {C} (ψ, eq. 24)", "controller"),
        _s("f_contact_x_true", "N", "true contact force along X of {C} (the sliding friction)"),
        _s("xdot_r1", "m/s", "required piston velocity, cylinder 1 (eq. 87)", "controller", tab=_ACT_TAB,
           view=_XD, label="req 1", color=GREY),
        _s("x1_dot", "m/s", "true piston velocity, cylinder 1", tab=_ACT_TAB, view=_XD, label="1"),
        _s("xdot_r2", "m/s", "required piston velocity, cylinder 2", "controller", tab=_ACT_TAB, view=_XD,
           label="req 2", color=GREY),
        _s("x2_dot", "m/s", "true piston velocity, cylinder 2", tab=_ACT_TAB, view=_XD, label="2", color=ORANGE),
        _s("f_cr1", "N", "required piston force, cylinder 1 (eq. 112)", "controller", tab=_ACT_TAB, view=_FC,
           label="req 1", plot_unit="kN", plot_scale=1e-3, color=GREY),
        _s("f_c1", "N", "true piston force, cylinder 1", tab=_ACT_TAB, view=_FC, label="1", plot_unit="kN",
           plot_scale=1e-3),
        _s("f_cr2", "N", "required piston force, cylinder 2", "controller", tab=_ACT_TAB, view=_FC, label="req 2",
           plot_unit="kN", plot_scale=1e-3, color=GREY),
        _s("f_c2", "N", "true piston force, cylinder 2", tab=_ACT_TAB, view=_FC, label="2", plot_unit="kN",
           plot_scale=1e-3, color=ORANGE),
        _s("q1", "rad", "true boom angle"),
        _s("q2", "rad", "true jib angle relative to the boom"),
        _s("x1", "m", "true stroke, cylinder 1"),
        _s("x2", "m", "true stroke, cylinder 2"),
        _s("f_p1", "N", "true pressure force A_a p_a − A_b p_b, cylinder 1"),
        _s("f_p2", "N", "true pressure force, cylinder 2"),
        _s("f_fric1", "N", "true piston friction, cylinder 1"),
        _s("f_fric2", "N", "true piston friction, cylinder 2"),
        _s("f_pr1", "N", "required pressure force, cylinder 1 (eq. 113)", "controller"),
        _s("f_pr2", "N", "required pressure force, cylinder 2 (eq. 113)", "controller"),
        _s("plate_deflection", "m", "environment plate deflection (≥ 0 down)"),
        _s("plate_spring_force", "N", "environment spring force F(d) (systems.crane.params.EnvironmentParams)"),
        _s("loop_gap1", "m", "closure gap of the lift-cylinder triangle"),
        _s("loop_gap2", "m", "closure gap of the jib-cylinder triangle"),
        _s("payload_mass_est", "kg", "adapted mass of object 2 (jib + payload; eq. 31)", "controller",
           tab=_ADAPT_TAB, view=_M, label="estimate"),
        _s("theta_s", "-", "adapted θ_s of ψ̂ = ψ θ_s (eq. 40)", "controller"),
        _s("chi_dot_ref", "m/s", "desired velocity χ̇_d along X of {C} (eq. 33)", "controller"),
        _s("f_ref_filtered", "N", "filtered desired contact force φ̃_d (eq. 35)", "controller", tab=_FORCE_TAB,
           view=_F, label="ref filtered", plot_unit="kN", plot_scale=1e-3, color=BLUE),
        _s("f_est_filtered", "N", "filtered contact force estimate φ̃ (eq. 36)", "controller"),
        _s("xdot1", "m/s", "the controller's piston velocity estimate, cylinder 1 (α-β rate × lever)", "controller"),
        _s("xdot2", "m/s", "the controller's piston velocity estimate, cylinder 2", "controller"),
        _s("vpf_*", "W", "virtual power flows at the cutting points (Definition 4)", "controller", csv=False),
    ),
    layout=((_FORCE_TAB, (_F, _FERR)), (_MOTION_TAB, (_X, _XERR, _Y)), (_ACT_TAB, (_U, _P, _XD, _FC))),
)

METRICS = (
    Metric("max_force_error_true_down_ramp_n", "max |f_ref − f| down-ramp (true)", "N"),
    Metric("max_force_error_true_constrained_motion_n", "max |f_ref − f| constrained motion (true)", "N"),
    Metric("max_force_error_true_up_ramp_n", "max |f_ref − f| up-ramp (true)", "N"),
    Metric("max_force_error_est_down_ramp_n", "max |f_ref − f_est| down-ramp", "N"),
    Metric("max_force_error_est_constrained_motion_n", "max |f_ref − f_est| constrained motion", "N"),
    Metric("max_force_error_est_up_ramp_n", "max |f_ref − f_est| up-ramp", "N"),
    Metric("max_x_error_mm", "max |x_ref − x| (true)", "mm"),
    Metric("max_estimate_error_n", "max |f_est − f_true|", "N"),
    Metric("bounced", "force back to 0 after first touch", ""),
    Metric("valve_rms_above_30hz_v", "valve RMS above 30 Hz (worst valve)", "V"),
    Metric("valve_worst_window_rms_above_30hz_v", "worst 0.1-s window, valve RMS above 30 Hz", "V"),
    Metric("final_force_true_n", "true contact force at the end", "N"),
    Metric("free_estimate_rms_n", "force estimate RMS in free space", "N"),
    Metric("adapted_outside_bounds", "adapted parameters outside their bounds", ""),
    Metric("real_time_factor", "real-time factor", "×"),
)

BODY_ENTITIES = {"base": "world/base", "boom": "world/boom", "jib": "world/jib", "payload": "world/payload",
                 "barrel1": "world/cylinder1/barrel", "rod1": "world/cylinder1/rod",
                 "barrel2": "world/cylinder2/barrel", "rod2": "world/cylinder2/rod", "plate": "world/plate"}
