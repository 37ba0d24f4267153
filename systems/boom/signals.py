"""The boom's signal table: CSV columns, Rerun entities, CLI summary (one line each).

Ground truth comes from :meth:`systems.boom.plant.BoomPlant.truth`; the
controller signals from the VDC/P ``record``.  Plots follow thesis Figs.
7.1-7.3: angles in degrees, the tip arc (eq. 5.22) in m and its error in mm,
forces in kN, pressures in bar.
"""

from __future__ import annotations

import math

import numpy as np

from scenarios.signals import BLUE, GREEN, GREY, ORANGE, RED, Metric, Signal, SignalTable

_DEG = 180.0 / math.pi
_F71, _F72, _F73, _HYD = "Fig. 7.1 angle & tip", "Fig. 7.2 piston", "Fig. 7.3 force & valve", "Hydraulics"
_ADAPT, _MASS = "Adaptation", "Tip mass [kg]"
_ANGLE, _ANGLE_ERR = "Boom angle [deg]", "Boom angle error [deg]"
_TIP, _TIP_ERR = "Tip position [m]", "Tip position error [mm]"
_VEL, _POS, _FORCE, _VALVE, _P = (
    "Piston velocity [m/s]", "Piston position [m]", "Piston force [kN]", "Valve voltage [V]", "Pressures [bar]",
)


def _s(name, unit, description, source="truth", *, tab=None, view=None, entity=None, label=None, plot_unit=None,
       plot_scale=1.0, color=BLUE, **kw) -> Signal:
    return Signal(name, unit, description, source, tab=tab, view=view, entity=entity, label=label,
                  plot_unit=plot_unit, plot_scale=plot_scale, color=color, **kw)


SIGNALS = SignalTable(
    (
        _s("t", "s", "sample time", "time"),
        _s("theta_ref", "rad", "boom-angle reference θ_d (eq. 5.32)", "controller", tab=_F71, view=_ANGLE,
           entity="signals/boom_angle/ref", label="ref", plot_unit="deg", plot_scale=_DEG, color=GREY),
        _s("theta", "rad", "true boom angle θ", tab=_F71, view=_ANGLE, entity="signals/boom_angle/measured",
           label="measured", plot_unit="deg", plot_scale=_DEG),
        _s("theta_error", "rad", "θ_d − θ", "derived", csv=False, tab=_F71, view=_ANGLE_ERR,
           entity="signals/boom_angle/error", label="error", plot_unit="deg", plot_scale=_DEG, color=RED,
           formula=lambda s: s["theta_ref"] - s["theta"]),
        _s("tip_ref", "m", "tip-arc reference y_d = L θ_d + w_d (eq. 5.22)", "controller", tab=_F71, view=_TIP,
           entity="signals/tip/ref", label="ref", color=GREY),
        _s("tip_est", "m", "observer's tip-arc estimate", "controller", tab=_F71, view=_TIP,
           entity="signals/tip/estimate", label="estimate"),
        _s("tip_true", "m", "true tip arc L θ + w", tab=_F71, view=_TIP, entity="signals/tip/true", label="true",
           color=GREEN),
        _s("tip_error", "m", "y_d − tip estimate (the thesis' tip error)", "derived", csv=False, tab=_F71,
           view=_TIP_ERR, entity="signals/tip/error", label="error", plot_unit="mm", plot_scale=1e3, color=RED,
           formula=lambda s: s["tip_ref"] - s["tip_est"]),
        _s("tip_x_world", "m", "true tip, world x"),
        _s("tip_z_world", "m", "true tip, world z (up)"),
        _s("x_ref", "m", "piston-position reference", "controller", tab=_F72, view=_POS,
           entity="signals/piston_position/ref", label="ref", color=GREY),
        _s("x", "m", "true piston position (stroke from fully retracted)", tab=_F72, view=_POS,
           entity="signals/piston_position/measured", label="measured"),
        _s("xdot_ref", "m/s", "required piston velocity", "controller", tab=_F72, view=_VEL,
           entity="signals/piston_velocity/required", label="required", color=GREY),
        _s("xdot", "m/s", "true piston velocity", tab=_F72, view=_VEL, entity="signals/piston_velocity/measured",
           label="measured"),
        _s("f_ref", "N", "required piston force", "controller", tab=_F73, view=_FORCE,
           entity="signals/piston_force/required", label="required", plot_unit="kN", plot_scale=1e-3, color=GREY),
        _s("f", "N", "pressure force p_A A_A − p_B A_B", tab=_F73, view=_FORCE,
           entity="signals/piston_force/measured", label="measured", plot_unit="kN", plot_scale=1e-3),
        _s("u", "V", "valve voltage applied", "command", tab=_F73, view=_VALVE, entity="signals/valve/voltage",
           label="voltage"),
        _s("p_a", "Pa", "true piston-side pressure", tab=_HYD, view=_P, entity="hydraulics/p_a", label="p_A",
           plot_unit="bar", plot_scale=1e-5),
        _s("p_b", "Pa", "true rod-side pressure", tab=_HYD, view=_P, entity="hydraulics/p_b", label="p_B",
           plot_unit="bar", plot_scale=1e-5, color=ORANGE),
        _s("p_s", "Pa", "effective supply pressure", tab=_HYD, view=_P, entity="hydraulics/p_s", label="p_S",
           plot_unit="bar", plot_scale=1e-5, color=GREY),
        _s("theta_dot", "rad/s", "true boom angular rate"),
        _s("tip_deflection_true", "m", "true tip deflection w normal to the rigid boom"),
        _s("tip_slope_true", "rad", "true tip slope relative to the rigid boom"),
        _s("f_c", "N", "cylinder output force (pressure force minus friction)"),
        _s("f_friction", "N", "piston friction force"),
        _s("endstop_force", "N", "end-stop (joint-limit) force on the piston"),
        _s("loop_gap", "m", "closed-chain equality-constraint gap"),
        _s("theta_gov", "rad", "governed boom-angle reference (the sine scaled to the feasible amplitude; "
           "= theta_ref without a governor)", "controller", tab=_F71, view=_ANGLE, entity="signals/boom_angle/governed",
           label="governed", plot_unit="deg", plot_scale=_DEG, color=ORANGE, optional=True),
        _s("vpf_*", "W", "virtual power flows of the VDC subsystems (eq. 3.24 ff.)", "controller", tab="VPFs",
           view="VPFs [W]", entity="vpf"),
        _s("ctrl_f_cr", "N", "required cylinder force f_cr (eq. 5.120)", "controller", key="f_cr", optional=True),
        _s("ctrl_f_b", "N", "boom root force f_B (eq. 5.100)", "controller", key="f_b", optional=True),
        _s("ctrl_m_b", "N m", "boom root moment m_B (eq. 5.100)", "controller", key="m_b", optional=True),
        _s("ctrl_tip_slope_ref", "rad", "tip-slope reference", "controller", key="tip_slope_ref", optional=True),
        _s("ctrl_tip_slope_est", "rad", "observer's tip-slope estimate", "controller", key="tip_slope_est",
           optional=True),
        _s("ctrl_theta_dot_est", "rad/s", "controller's boom-rate estimate", "controller", key="theta_dot_est",
           optional=True),
        _s("ctrl_saturated", "-", "1 where the valve command saturated", "controller", key="saturated",
           optional=True),
        # --adapt (systems.boom.controllers.vdc.adaptive, systems.boom.controllers.vdc.observer.load): estimates beside their bounds and the truth
        _s("tip_mass_est", "kg", "VDC's adapted tip mass m̂_L (projection, seed 001 eq. 8)", "controller",
           key="adapt_tip_mass_kg", optional=True, tab=_ADAPT, view=_MASS, entity="adaptation/tip_mass/vdc",
           label="VDC m̂_L", color=BLUE),
        _s("tip_mass_observer", "kg", "observer's accelerometer tip-mass estimate", "controller",
           key="observer_tip_mass_kg", optional=True, tab=_ADAPT, view=_MASS,
           entity="adaptation/tip_mass/observer", label="observer", color=ORANGE),
        _s("tip_mass_lower", "kg", "lower bound of m̂_L", "controller", key="bound_lo_tip_mass_kg", optional=True,
           csv=False, tab=_ADAPT, view=_MASS, entity="adaptation/tip_mass/lower", label="lower bound", color=GREY),
        _s("tip_mass_upper", "kg", "upper bound of m̂_L", "controller", key="bound_hi_tip_mass_kg", optional=True,
           csv=False, tab=_ADAPT, view=_MASS, entity="adaptation/tip_mass/upper", label="upper bound", color=GREY),
        _s("plant_tip_mass", "kg", "the plant's tip mass (truth, constant)", csv=False),
        _s("tip_mass_true", "kg", "the plant's tip mass beside the estimates (only in an adaptive run)", "derived",
           csv=False, optional=True, tab=_ADAPT, view=_MASS, entity="adaptation/tip_mass/true", label="true",
           color=GREEN,
           formula=lambda s: s["plant_tip_mass"] if "tip_mass_est" in s else np.full(len(s["t"]), np.nan)),
        _s("adapt_*", "-", "every adapted parameter (SI unit of its row in systems.boom.controllers.vdc.adaptive.parameter_table)",
           "controller", tab=_ADAPT, view="Adapted parameters", entity="adaptation/estimates"),
        _s("bound_*", "-", "lower/upper bounds of every adapted parameter (constant)", "controller", csv=False,
           tab=_ADAPT, view="Adapted parameters", entity="adaptation/bounds"),
    ),
    layout=(
        (_F71, (_ANGLE, _ANGLE_ERR, _TIP, _TIP_ERR)),
        (_F72, (_VEL, _POS)),
        (_F73, (_FORCE, _VALVE)),
        (_HYD, (_P,)),
        (_ADAPT, (_MASS, "Adapted parameters")),
    ),
)

#: Ground-truth values :class:`systems.boom.plant.BoomPlant` returns, in order.
TRUTH_NAMES = SIGNALS.names("truth")

#: The CLI's run summary.
METRICS = (
    Metric("tip_rms_error_mm", "tip error on the path (RMS)", "mm"),
    Metric("boom_angle_rms_error_deg", "boom-angle RMS error on the path", "°"),
    Metric("hold_boom_angle_rms_error_deg", "boom-angle RMS error in the hold", "°"),
    Metric("final_boom_angle_error_deg", "final boom-angle error", "°"),
    Metric("residual_tip_vibration_p2p_mm", "residual tip vibration (p-p, 2-4 s after)", "mm"),
    Metric("tip_estimate_rms_error_mm", "tip estimate RMS error", "mm"),
    Metric("governed_amplitude_deg", "sine amplitude, governed", "°"),
    Metric("sine_amplitude_ratio_gov", "sine: amplitude ratio to governed", ""),
    Metric("sine_lag_gov_deg", "sine: lag behind governed", "°"),
    Metric("sine_amplitude_ratio", "sine: amplitude ratio to requested", ""),
    Metric("sine_saturation_fraction", "sine: valve saturated", "(fraction)"),
    Metric("peak_p_a_bar", "peak p_a", "bar"),
    Metric("peak_p_b_bar", "peak p_b", "bar"),
    Metric("valve_saturation_fraction", "valve saturated", "(fraction)"),
    Metric("extend_speed_m_s", "steady extension speed", "m/s"),
    Metric("hold_drift_m_s", "drift with the valve closed", "m/s"),
    Metric("retract_speed_m_s", "steady retraction speed", "m/s"),
    Metric("mode1_frequency_hz", "mode-1 frequency", "Hz"),
    Metric("mode1_damping_ratio", "mode-1 damping ratio", ""),
    Metric("real_time_factor", "real-time factor", "×"),
)

#: Rerun entity of each named MuJoCo body (others: ``world/<body name>``).
BODY_ENTITIES = {
    "base": "world/base",
    "boom_link": "world/boom/link",
    "tip_load": "world/tip_load",
    "cylinder": "world/cylinder",
    "piston": "world/piston",
}
#: Bodies matched by pattern: (regex, entity format with the first group as int).
BODY_PATTERNS = ((r"boom_seg_(\d+)$", "world/boom/segment_{}"),)
