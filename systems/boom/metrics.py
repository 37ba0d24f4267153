"""Metrics of the boom's closed-loop paths, computed from the CSV series (SI inputs).

Angles are reported in degrees and lengths in millimetres where a person
reads them (the key says so).
"""

from __future__ import annotations

import math

import numpy as np

from scenarios.metrics import max_abs, mean, peak_to_peak_detrended, rms
from scenarios.metrics import window as _window


def tracking_metrics(series: dict[str, np.ndarray], *, path_start_s: float, path_end_s: float,
                     valve_limit_v: float, sine_start_s: float | None = None) -> dict:
    """Metrics of a closed-loop boom path (issue: VDC controller).

    Parameters
    ----------
    series : dict
        CSV series (``t``, ``theta_ref``, ``theta``, ``tip_est``, ``tip_true``,
        ``tip_z_world``, ``u``, ``p_a``, ``p_b``, ...).
    path_start_s, path_end_s : float
        The cubic path's start and end (s).
    valve_limit_v : float
        Saturation level of the valve command (V).
    sine_start_s : float, optional
        Start of an added sine reference (s).
    """
    t = series["t"]
    err = series["theta_ref"] - series["theta"]
    on_path = _window(t, path_start_s, path_end_s)
    # "Final" error: the last 0.5 s of the run, or for a run with an added
    # sine the 0.5 s before the sine starts (the settled error of the path).
    end = t[-1] if sine_start_s is None else min(t[-1], sine_start_s)
    last = _window(t, end - 0.5, end)
    after = _window(t, path_end_s + 2.0, path_end_s + 4.0)
    settled = t >= path_start_s
    tip_err = series["tip_est"] - series["tip_true"]
    out = {
        "path_start_s": path_start_s,
        "path_end_s": path_end_s,
        "boom_angle_rms_error_deg": math.degrees(rms(err[on_path])),
        "boom_angle_max_error_deg": math.degrees(max_abs(err[on_path])),
        "final_boom_angle_error_deg": math.degrees(mean(err[last])),
        "residual_tip_vibration_p2p_mm": 1e3 * peak_to_peak_detrended(t[after], series["tip_z_world"][after]),
        "tip_estimate_rms_error_mm": 1e3 * rms(tip_err[settled]),
        "tip_estimate_max_error_mm": 1e3 * max_abs(tip_err[settled]),
        "tip_rms_error_mm": 1e3 * rms((series["tip_ref"] - series["tip_true"])[on_path]),
        "peak_p_a_bar": float(np.max(series["p_a"])) / 1e5,
        "peak_p_b_bar": float(np.max(series["p_b"])) / 1e5,
        "min_p_a_bar": float(np.min(series["p_a"])) / 1e5,
        "min_p_b_bar": float(np.min(series["p_b"])) / 1e5,
        "valve_saturation_fraction": float(np.mean(np.abs(series["u"]) >= valve_limit_v * (1.0 - 1e-9))),
        "x_min_m": float(np.min(series["x"])),
        "x_max_m": float(np.max(series["x"])),
    }
    if sine_start_s is not None:
        sine = t >= sine_start_s + 1.0
        out["sine_boom_angle_rms_error_deg"] = math.degrees(rms(err[sine]))
        out["sine_tip_rms_error_mm"] = 1e3 * rms((series["tip_ref"] - series["tip_true"])[sine])
    out["finite"] = bool(all(np.all(np.isfinite(series[k])) for k in ("theta", "x", "p_a", "p_b", "u")))
    return out
