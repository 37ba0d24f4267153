"""Metrics of the cart-arm maneuvers: settling as the paper reports it (seed 004, Figs. 4-5)."""

from __future__ import annotations

import math

import numpy as np

#: Settling bands (the issue's): cart 1 cm, angles 1°, tip vibration 1 mm.
CART_BAND_M = 0.01
ANGLE_BAND_RAD = math.radians(1.0)
TIP_BAND_M = 1e-3


#: A run counts as settled only if it stays inside the bands for at least this
#: long before it ends (s): a vibration that dips inside at the last sample
#: has not settled.
MIN_HOLD_S = 1.0


def settling_time(t: np.ndarray, inside: np.ndarray, *, min_hold_s: float = MIN_HOLD_S) -> float:
    """First time after which ``inside`` holds to the end of the run (s).

    NaN if it does not hold at the end, or holds for less than ``min_hold_s``.
    """
    inside = np.asarray(inside, dtype=bool)
    if not inside[-1]:
        return float("nan")
    outside = np.nonzero(~inside)[0]
    ts = float(t[0]) if len(outside) == 0 else float(t[outside[-1] + 1])
    return ts if float(t[-1]) - ts >= min_hold_s else float("nan")


def maneuver_metrics(series: dict, *, voltage_limits_v: tuple[float, ...]) -> dict:
    """Settling time and final errors of a regulation to the origin (SI series in, readable units out)."""
    t = series["t"]
    cart = series["cart_x"]
    angles = [series["theta1"]] + ([series["theta2"]] if "theta2" in series else [])
    tips = [series["tip_deflection1"]] + ([series["tip_deflection2"]] if "tip_deflection2" in series else [])
    inside = np.abs(cart) <= CART_BAND_M
    for a in angles:
        inside &= np.abs(a) <= ANGLE_BAND_RAD
    for w in tips:
        inside &= np.abs(w) <= TIP_BAND_M
    ts = settling_time(t, inside)
    rigid = np.abs(cart) <= CART_BAND_M
    for a in angles:
        rigid &= np.abs(a) <= ANGLE_BAND_RAD
    after = t >= (ts if ts == ts else t[-1])
    volts = [series[f"v{k}"] for k in range(len(voltage_limits_v))]
    currents = [series[f"i{k}"] for k in range(len(voltage_limits_v)) if f"i{k}" in series]
    sat = np.zeros(len(t), dtype=bool)
    for v, lim in zip(volts, voltage_limits_v):
        sat |= np.abs(v) >= lim * (1.0 - 1e-9)
    out = {
        "settling_time_s": ts,
        "rigid_settling_time_s": settling_time(t, rigid),
        "final_cart_error_mm": 1e3 * float(cart[-1]),
        "final_theta1_error_deg": math.degrees(float(angles[0][-1])),
        "final_tip_vibration_mm": 1e3 * max(float(np.max(np.abs(w[after]))) for w in tips),
        "peak_voltage_v": max(float(np.max(np.abs(v))) for v in volts),
        "peak_current_a": max(float(np.max(np.abs(i))) for i in currents) if currents else float("nan"),
        "saturation_fraction": float(np.mean(sat)),
        "max_tip_deflection_mm": 1e3 * max(float(np.max(np.abs(w))) for w in tips),
    }
    if len(angles) > 1:
        out["final_theta2_error_deg"] = math.degrees(float(angles[1][-1]))
    out["finite"] = bool(np.all(np.isfinite(cart)) and all(np.all(np.isfinite(a)) for a in angles))
    return out


# -- reinforcement learning (scenarios.gym: flexboom/CartArm-v0) ------------------------------

#: Tolerances of the env's cost: cart (m), arm angles (rad), tip deflections (m); effort weight.
GYM_CART_TOLERANCE_M = 0.1
GYM_ANGLE_TOLERANCE_RAD = 0.1
GYM_TIP_TOLERANCE_M = 0.01
GYM_EFFORT_WEIGHT = 0.01
#: Half length of the cart's rail (m): beyond it the episode terminates.
GYM_RAIL_M = 3.0


def gym_spec():
    """The cart-arm as a Gymnasium env (:class:`scenarios.system.GymSpec`).

    Observation: the sensors' :class:`systems.cart_arm.measurements.CartArmMeasurements`
    record and the reference, each entry over its scale (rounded to a power
    of two by the env):

    ==============================  ==========  ========  ==========================================
    entry                           unit        scale     what
    ==============================  ==========  ========  ==========================================
    ``t_s``                         (s)         duration  sample time
    ``cart_x_m``                    (m)         1         cart potentiometer (the paper's y)
    ``theta1_rad``, ``theta2_rad``  (rad)       1         hub / elbow potentiometers (θ2 = 0: one arm)
    ``cart_v_m_s``                  (m/s)       1         cart tachometer
    ``theta1_dot_rad_s``, ...2...   (rad/s)     1         hub / elbow tachometers
    ``strain1_k``, ``strain2_k``    (-)         1e-4      strain gauges of arm 1 / the forearm
    ``v_applied_k``                 (V)         10        motor voltages applied last
    ``cart_x_ref``                  (m)         1         cart reference (rest-to-rest to the origin)
    ``theta1_ref``, ``theta2_ref``  (rad)       1         arm-angle references (θ2: articulated only)
    ==============================  ==========  ========  ==========================================

    Action: the motor voltages ``v0`` (cart), ``v1`` (arm)[, ``v2``
    (forearm)] (V), ± each amplifier's ``voltage_limit_v`` (10 V).  Cost
    (the reference tracked on the **true** state, the arms' vibration, the
    effort)::

        cost = ((cart_x_ref - cart_x) / 0.1 m)^2 + Σ_i ((θi_ref - θi) / 0.1 rad)^2
               + Σ_i (tip_deflection_i / 10 mm)^2 + 0.01 Σ_k (v_k / 10 V)^2

    (with the option ``reference_s=0`` the reference is the origin: the
    paper's regulation).  Safe range: the cart within ±3 m.
    """
    from scenarios.system import GymSpec

    return GymSpec(
        scales={"cart_x_m": (1.0, "m"), "theta1_rad": (1.0, "rad"), "theta2_rad": (1.0, "rad"),
                "cart_v_m_s": (1.0, "m/s"), "theta1_dot_rad_s": (1.0, "rad/s"), "theta2_dot_rad_s": (1.0, "rad/s"),
                "strain1": (1e-4, "-"), "strain2": (1e-4, "-"), "v_applied": (10.0, "V"),
                "cart_x_ref": (1.0, "m"), "theta1_ref": (1.0, "rad"), "theta2_ref": (1.0, "rad")},
        reference=gym_reference, cost=gym_cost, safety=gym_safety, command_range=gym_command_range,
    )


def gym_reference(setup):
    """``t_s -> {cart_x_ref (m), theta1_ref [, theta2_ref] (rad)}``: the controllers' rigid reference.

    Rebuilt from the setup's ``info`` (the maneuver's start, the blend's
    ``reference_s`` and the ``reference`` kind) and the plant's params,
    as :mod:`systems.cart_arm.controllers` builds it.
    """
    from systems.cart_arm.controllers import _reference

    info = setup.info
    start = (float(info["cart_x0_m"]), math.radians(float(info["theta1_0_deg"])))
    if "theta2_0_deg" in info:
        start += (math.radians(float(info["theta2_0_deg"])),)
    names = ("cart_x_ref", "theta1_ref", "theta2_ref")[:len(start)]
    blend = info.get("reference_s") or 0.0
    ref = _reference(start, float(blend), str(info.get("reference", "blend")), setup.plant.built.params,
                     str(info.get("shaper", "zvd")))
    if isinstance(ref, tuple):
        constant = {name: float(v) for name, v in zip(names, ref)}
        return lambda t_s: dict(constant)

    def reference(t_s: float) -> dict[str, float]:
        return {name: float(v) for name, v in zip(names, ref(float(t_s))[0])}

    return reference


def gym_cost(row, action) -> float:
    """Reference tracking of the true cart and arm angles, the tip deflections and the effort (see :func:`gym_spec`)."""
    c = ((row["cart_x_ref"] - row["cart_x"]) / GYM_CART_TOLERANCE_M) ** 2
    for k in ("1", "2"):
        if "theta" + k + "_ref" in row:
            c += ((row["theta" + k + "_ref"] - row["theta" + k]) / GYM_ANGLE_TOLERANCE_RAD) ** 2
        if "tip_deflection" + k in row:
            c += (row["tip_deflection" + k] / GYM_TIP_TOLERANCE_M) ** 2
    return c + GYM_EFFORT_WEIGHT * float(np.dot(action, action))


def gym_safety(setup):
    """``row -> reason or None``: the cart beyond ±3 m."""
    return lambda row: "cart beyond its rail" if abs(row["cart_x"]) > GYM_RAIL_M else None


def gym_command_range(setup) -> dict[str, tuple[float, float]]:
    """Motor k's voltage ``v{k}``: ± its amplifier's ``voltage_limit_v`` (V)."""
    plant = setup.plant
    return {name: (-float(m.voltage_limit_v), float(m.voltage_limit_v))
            for name, m in zip(plant.command_names, plant.motors)}
