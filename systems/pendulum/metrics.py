"""Metrics of the pendulum runs, from the logged series (SI in; degrees and percent out, as the keys say)."""

from __future__ import annotations

import math

import numpy as np

from scenarios.metrics import max_abs, rms

#: Settling band about the reference (rad): ±0.5°, about six encoder counts.
SETTLING_BAND_RAD = math.radians(0.5)


def _motor(series: dict) -> dict:
    """Peak voltage and current, and the fraction of samples where the ±V_max clip changed the PD law."""
    v = series["voltage"]
    return {"peak_voltage_v": max_abs(v), "peak_current_a": max_abs(series["current"]),
            "saturation_fraction": float(np.mean(v != series["voltage_pd"]))}


def step_metrics(series: dict, *, amplitude_rad: float, step_time_s: float) -> dict:
    """Rise (10-90 %), overshoot, settling into :data:`SETTLING_BAND_RAD` (NaN if it leaves it again), final error."""
    t, theta = series["t"], series["theta"]
    after = t >= step_time_s
    y = theta[after] / amplitude_rad  # normalised step response
    ta = t[after]

    def first(level: float) -> float:
        hit = np.nonzero(y >= level)[0]
        return float(ta[hit[0]]) if len(hit) else math.nan

    outside = np.nonzero(np.abs(theta[after] - amplitude_rad) > SETTLING_BAND_RAD)[0]
    if len(outside) == 0:
        settled = 0.0
    elif outside[-1] == len(ta) - 1:
        settled = math.nan
    else:
        settled = float(ta[outside[-1] + 1]) - step_time_s
    return {"rise_time_s": first(0.9) - first(0.1), "overshoot_pct": 100 * (float(np.max(y)) - 1),
            "settling_time_s": settled, "final_error_deg": math.degrees(float(theta[-1]) - amplitude_rad),
            **_motor(series)}


def swing_metrics(series: dict, *, period_s: float) -> dict:
    """Tracking error θ − θ_ref after the first period (the start transient)."""
    later = series["t"] >= period_s
    error = np.degrees(series["theta"][later] - series["theta_ref"][later])
    return {"rms_error_deg": rms(error), "max_error_deg": max_abs(error), **_motor(series)}
