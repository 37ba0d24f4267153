"""The slider-crank's signal table (CSV columns, Rerun plots), the CLI summary and the body entities.

Truth rows come from :meth:`systems.slider_crank.plant.SliderCrankPlant.truth`,
the command from the controller, controller rows from its ``record``.
"""

from __future__ import annotations

from scenarios.signals import GREY, ORANGE, Metric, Signal, SignalTable

_CRANK, _ROD, _DRIVE = "Crank", "Rod", "Drive"
_ANGLE, _RATE = "Crank angle [rad]", "Crank speed [rad/s]"
_MID, _MODES, _AXIAL, _GAP = "Midspan deflection [mm]", "Modal amplitudes [-]", "Axial [µm]", "Loop gap [µm]"
_I, _TAU = "q-axis current [A]", "Torque [N m]"

SIGNALS = SignalTable(
    (
        Signal("t", "s", "sample time", "time"),
        Signal("tau", "-", "dimensionless time τ = ω_T t (ω_T = 3466 rad/s)"),
        Signal("theta", "rad", "crank angle θ (true)", tab=_CRANK, view=_ANGLE, label="true"),
        Signal("theta_ref", "rad", "crank angle reference θ_d", "controller", tab=_CRANK, view=_ANGLE, label="ref",
               color=GREY),
        Signal("theta_dot", "rad/s", "crank speed θ̇ (true)", tab=_CRANK, view=_RATE, label="true"),
        Signal("theta_dot_ref", "rad/s", "crank speed reference θ̇_d", "controller", tab=_CRANK, view=_RATE,
               label="ref", color=GREY),
        Signal("phi", "rad", "rod angle φ below X of the rigid mechanism, asin(R sin θ) (eq. A3)"),
        Signal("i_q_ref", "A", "q-axis current reference i_q* (the command)", "command", tab=_DRIVE, view=_I,
               label="ref", color=GREY),
        Signal("i_q", "A", "q-axis current i_q (prescribed drive: the servo torque / g_r K_t)", tab=_DRIVE, view=_I,
               label="i_q"),
        Signal("torque", "N m", "drive torque on the crank", tab=_DRIVE, view=_TAU, label="torque"),
        Signal("disturbance", "N", "external force F on the slider along +X"),
        Signal("slider_x", "m", "slider (pin B) position along X from O"),
        Signal("v_mid", "m", "rod's transverse deflection at midspan relative to the chord A-B", tab=_ROD, view=_MID,
               label="v_mid", plot_unit="mm", plot_scale=1e3),
        Signal("u_end", "m", "axial deformation at B, h l (recovered from the axial force)", tab=_ROD, view=_AXIAL,
               label="u_end", plot_unit="µm", plot_scale=1e6),
        Signal("h", "-", "paper's h = U(1) = u_end / l"),
        Signal("f1", "-", "first longitudinal modal amplitude, ∫(U - ξh) √2 sin πξ dξ (recovered)", tab=_ROD,
               view=_MODES, label="f1 × 100", plot_scale=100.0, color=ORANGE),
        Signal("g1", "-", "first transverse modal amplitude, ∫ (v/l) √2 sin πξ dξ", tab=_ROD, view=_MODES,
               label="g1"),
        Signal("g2", "-", "second transverse modal amplitude"),
        Signal("g3", "-", "third transverse modal amplitude"),
        Signal("psi1", "-", "first rotation modal amplitude, ∫ ψ √2 cos πξ dξ", tab=_ROD, view=_MODES,
               label="psi1 / π", plot_scale=1.0 / 3.141592653589793, color=GREY),
        Signal("axial_force_b", "N", "rod tension at pin B"),
        Signal("s", "-", "switching function S (eq. 22 speed, eq. 26 tracking)", "controller", optional=True),
        Signal("u_dimensionless", "-", "control input U = I_q* of eq. 30/31 (dimensionless)", "controller",
               optional=True),
        Signal("g1_est", "-", "g1 estimated from the two midspan strain gauges", "controller", tab=_ROD,
               view=_MODES, label="g1 (gauges)", color=GREY, optional=True),
        Signal("loop_gap", "m", "distance of the rod's end from the slider pin (loop closure)", tab=_ROD, view=_GAP,
               label="gap", plot_unit="µm", plot_scale=1e6),
    ),
    layout=((_CRANK, (_ANGLE, _RATE)), (_ROD, (_MID, _MODES, _AXIAL, _GAP)), (_DRIVE, (_I, _TAU))),
)

#: The CLI's run summary (a row shows only if the scenario's metrics have it).
METRICS = (
    Metric("peak_v_mid_over_l", "peak |v_mid|/l (steady)", "-"),
    Metric("quasi_static_v_mid_over_l", "quasi-static estimate of |v_mid|/l", "-"),
    Metric("g1_over_f1", "|g1|/|f1| peak ratio (steady)", "-"),
    Metric("theta_at_tau150_rad", "θ at τ = 150", "rad"),
    Metric("decay_zeta1", "free decay: ζ1 measured", "-"),
    Metric("decay_freq_hz", "free decay: frequency", "Hz"),
    Metric("speed_error_pct", "steady speed error (of 0.2)", "%"),
    Metric("max_tracking_error_rad", "max tracking error θ - θ_d", "rad"),
    Metric("rms_i_q_step_a", "chattering: RMS of i_q's sample-to-sample steps", "A"),
    Metric("max_loop_gap_um", "max loop gap", "µm"),
    Metric("peak_torque_n_m", "peak drive torque", "N m"),
    Metric("real_time_factor", "real-time factor", "×"),
)

BODY_ENTITIES = {"crank": "world/crank", "slider": "world/slider", "rod_root": "world/rod/root"}
BODY_PATTERNS = ((r"rod_seg_(\d+)$", "world/rod/segment_{}"),)
