"""The pendulum's signal table (CSV columns, Rerun plots) and the CLI's run summary.

Truth rows come from :meth:`systems.pendulum.plant.PendulumPlant.truth`, the
command row from the controller's return value, controller rows from
:attr:`systems.pendulum.controllers.PDController.record`.
"""

from __future__ import annotations

import math

from scenarios.signals import GREY, ORANGE, Metric, Signal, SignalTable

_DEG = 180.0 / math.pi
_MOTION, _MOTOR = "Motion", "Motor"
_ANGLE, _RATE, _V, _I, _TAU = "Angle [deg]", "Rate [deg/s]", "Voltage [V]", "Current [A]", "Torque [N m]"

SIGNALS = SignalTable(
    (
        Signal("t", "s", "sample time", "time"),
        Signal("theta", "rad", "true pendulum angle from hanging down", tab=_MOTION, view=_ANGLE, label="true",
               plot_unit="deg", plot_scale=_DEG),
        Signal("theta_ref", "rad", "angle reference", "controller", tab=_MOTION, view=_ANGLE, label="ref",
               plot_unit="deg", plot_scale=_DEG, color=GREY),
        Signal("theta_dot", "rad/s", "true angular rate", tab=_MOTION, view=_RATE, label="true", plot_unit="deg/s",
               plot_scale=_DEG),
        Signal("theta_dot_ref", "rad/s", "rate reference", "controller", tab=_MOTION, view=_RATE, label="ref",
               plot_unit="deg/s", plot_scale=_DEG, color=GREY),
        Signal("tip_x", "m", "tip position, world x"),
        Signal("tip_z", "m", "tip position, world z (height)"),
        Signal("voltage", "V", "motor voltage commanded and applied (within ±V_max)", "command", tab=_MOTOR, view=_V,
               label="applied"),
        Signal("voltage_pd", "V", "PD law before the ±V_max clip", "controller", tab=_MOTOR, view=_V, label="PD law",
               color=ORANGE),
        Signal("current", "A", "armature current (last physics step before the sample)", tab=_MOTOR, view=_I,
               label="current"),
        Signal("torque", "N m", "motor torque on the hinge, after the gear (last physics step)", tab=_MOTOR, view=_TAU,
               label="torque"),
    ),
    layout=((_MOTION, (_ANGLE, _RATE)), (_MOTOR, (_V, _I, _TAU))),
)

#: The CLI's run summary (a row shows only if the scenario's metrics have it).
METRICS = (
    Metric("rise_time_s", "rise time (10-90 %)", "s"),
    Metric("overshoot_pct", "overshoot", "%"),
    Metric("settling_time_s", "settling time after the step (±0.5°)", "s"),
    Metric("final_error_deg", "final angle error", "°"),
    Metric("rms_error_deg", "RMS tracking error (after the first period)", "°"),
    Metric("max_error_deg", "max tracking error (after the first period)", "°"),
    Metric("peak_voltage_v", "peak motor voltage", "V"),
    Metric("peak_current_a", "peak motor current", "A"),
    Metric("saturation_fraction", "voltage saturated", "(fraction)"),
    Metric("real_time_factor", "real-time factor", "×"),
)
