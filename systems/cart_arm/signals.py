"""The cart-arm's signal table (one arm and articulated; elbow/forearm rows are optional).

Ground truth comes from :meth:`systems.cart_arm.plant.CartArmPlant.truth`,
references and estimates from the FL/PD controllers' ``record``.  Plots as
the paper's Figs. 4-5: cart displacement, root angles, tip deflection,
motor inputs.
"""

from __future__ import annotations

import math

from scenarios.signals import BLUE, GREEN, GREY, ORANGE, RED, Metric, Signal, SignalTable

_DEG = 180.0 / math.pi
_MOTION, _MOTORS = "Motion (Figs. 4-5)", "Motors"
_CART, _HUB, _ELBOW, _TIP = "Cart position [m]", "Hub angle [deg]", "Elbow angle [deg]", "Tip deflection [mm]"
_V, _I, _TAU = "Voltage [V]", "Current [A]", "Shaft torque [N m]"


def _s(name, unit, description, source="truth", *, tab=None, view=None, label=None, plot_unit=None, plot_scale=1.0,
       color=BLUE, **kw) -> Signal:
    return Signal(name, unit, description, source, tab=tab, view=view, label=label, plot_unit=plot_unit,
                  plot_scale=plot_scale, color=color, **kw)


SIGNALS = SignalTable(
    (
        _s("t", "s", "sample time", "time"),
        _s("cart_x", "m", "true cart position y (seed 004 eq. 1)", tab=_MOTION, view=_CART, label="true"),
        _s("cart_x_ref", "m", "cart position reference", "controller", tab=_MOTION, view=_CART, label="ref",
           color=GREY),
        _s("theta1", "rad", "true hub angle θ1 (arm 1 root, from the cart's x axis)", tab=_MOTION, view=_HUB,
           label="true", plot_unit="deg", plot_scale=_DEG),
        _s("theta1_ref", "rad", "hub-angle reference", "controller", tab=_MOTION, view=_HUB, label="ref",
           plot_unit="deg", plot_scale=_DEG, color=GREY),
        _s("theta2", "rad", "true elbow angle θ2 relative to arm 1 (articulated only)", tab=_MOTION, view=_ELBOW,
           label="true", plot_unit="deg", plot_scale=_DEG, optional=True),
        _s("theta2_ref", "rad", "elbow-angle reference (articulated only)", "controller", tab=_MOTION, view=_ELBOW,
           label="ref", plot_unit="deg", plot_scale=_DEG, color=GREY, optional=True),
        _s("tip_deflection1", "m", "arm-1 tip offset normal to the rigid arm line", tab=_MOTION, view=_TIP,
           label="arm 1", plot_unit="mm", plot_scale=1e3),
        _s("tip_deflection2", "m", "forearm tip offset normal to its root line (articulated only)", tab=_MOTION,
           view=_TIP, label="forearm", plot_unit="mm", plot_scale=1e3, color=ORANGE, optional=True),
        _s("v0", "V", "cart motor voltage applied", tab=_MOTORS, view=_V, label="cart"),
        _s("v1", "V", "arm motor voltage applied", tab=_MOTORS, view=_V, label="arm", color=ORANGE),
        _s("v2", "V", "forearm motor voltage applied (articulated only)", tab=_MOTORS, view=_V, label="forearm",
           color=GREEN, optional=True),
        _s("cart_v", "m/s", "true cart velocity"),
        _s("theta1_dot", "rad/s", "true hub rate"),
        _s("theta2_dot", "rad/s", "true elbow rate (articulated only)", optional=True),
        _s("tip1_x", "m", "arm-1 tip, world x"),
        _s("tip1_y", "m", "arm-1 tip, world y"),
        _s("tip2_x", "m", "forearm tip, world x (articulated only)", optional=True),
        _s("tip2_y", "m", "forearm tip, world y (articulated only)", optional=True),
        _s("i0", "A", "cart motor armature current (eq. 7)", tab=_MOTORS, view=_I, label="cart"),
        _s("i1", "A", "arm motor armature current", tab=_MOTORS, view=_I, label="arm", color=ORANGE),
        _s("i2", "A", "forearm motor armature current (articulated only)", tab=_MOTORS, view=_I, label="forearm",
           color=GREEN, optional=True),
        _s("tau0", "N m", "cart motor output-shaft torque (eq. 7)", tab=_MOTORS, view=_TAU, label="cart"),
        _s("tau1", "N m", "arm motor output-shaft torque", tab=_MOTORS, view=_TAU, label="arm", color=ORANGE),
        _s("tau2", "N m", "forearm motor output-shaft torque (articulated only)", tab=_MOTORS, view=_TAU,
           label="forearm", color=GREEN, optional=True),
        _s("cart_force", "N", "drive force on the cart, τ0 / r"),
        _s("q1_est_1", "m", "controller's modal coordinate q11 of arm 1 (from the strain gauges)", "controller",
           optional=True),
        _s("q1_est_2", "m", "controller's modal coordinate q12 of arm 1", "controller", optional=True),
        _s("saturated", "-", "1 where a motor voltage saturated", "controller", optional=True, color=RED),
    ),
    layout=((_MOTION, (_CART, _HUB, _ELBOW, _TIP)), (_MOTORS, (_V, _I, _TAU))),
)

#: The CLI's run summary.
METRICS = (
    Metric("settling_time_s", "settling time (cart 1 cm, angles 1°, tips 1 mm)", "s"),
    Metric("rigid_settling_time_s", "settling time of cart and angles only", "s"),
    Metric("final_cart_error_mm", "final cart error", "mm"),
    Metric("final_theta1_error_deg", "final hub-angle error", "°"),
    Metric("final_theta2_error_deg", "final elbow-angle error", "°"),
    Metric("final_tip_vibration_mm", "tip vibration after settling (max |w|)", "mm"),
    Metric("peak_voltage_v", "peak motor voltage", "V"),
    Metric("peak_current_a", "peak motor current", "A"),
    Metric("saturation_fraction", "voltage saturated", "(fraction)"),
    Metric("real_time_factor", "real-time factor", "×"),
)

#: Rerun entities of the named bodies (segments by pattern).
BODY_ENTITIES = {"cart": "world/cart", "hub": "world/hub", "elbow": "world/elbow"}
BODY_PATTERNS = ((r"arm1_seg_(\d+)$", "world/arm1/segment_{}"), (r"arm2_seg_(\d+)$", "world/arm2/segment_{}"))
