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
