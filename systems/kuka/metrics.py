"""Metrics of the KUKA 361 runs (``metrics.json``), from the logged series (SI in; mm, mrad, % as the keys say).

Contact quantities use the plant's truth (each ball's ``mj_contactForce``
normal force, their sum ``f_z_true``) unless a key says ``measured``: the
paper's claims are about the physical contact ("bouncing-free"), which only
the truth shows.  Position errors are the controller's (``x_ref − x`` from
the encoders' kinematics, as the paper's Figs. 3-4 plot them).
"""

from __future__ import annotations

import math

import numpy as np

#: Seconds before the first touch over which the approach speed is fitted.
APPROACH_FIT_S = 2.0
#: Seconds after the last ball's touch-down in which the overshoot is sought.
OVERSHOOT_WINDOW_S = 5.0


def _window(t: np.ndarray, window) -> np.ndarray:
    lo, hi = window
    return (t >= lo) & (t <= hi)


def _nan_dict(*keys) -> dict:
    return {k: math.nan for k in keys}


def _peak_current(series: dict) -> float:
    return float(max(np.max(np.abs(series[f"i{k}_applied"])) for k in range(1, 7)))


def _max_finite(x) -> float:
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return float(x.max()) if len(x) else math.nan


def contact_metrics(series: dict, *, steady_window_s, final_window_s, move_window_s=None, controller=None,
                    tilt_deg: float = 0.0, v_y_m_s: float = 0.0) -> dict:
    """Touch-down, bounce, overshoot, steady and moving force errors, position errors, the incline's numbers.

    Keys: ``first_touch_s`` (first sample with any ball's normal force > 0),
    ``all_touch_s`` (first with all three), ``all_balls_after_first_touch_s``,
    ``approach_speed_mm_s`` (−dz/dt of the balls' lowest point, a line
    fitted over the :data:`APPROACH_FIT_S` before the first touch),
    ``min_normal_force_after_touch_n`` (min over balls and samples from the
    all-touch on: > 0 means no ball ever lifted), ``lost_contact_samples``,
    ``overshoot_n`` (max f_z_true − f_z_ref within :data:`OVERSHOOT_WINDOW_S`
    after the all-touch), ``steady_force_error_n`` (mean |f_z_true − f_z_ref|
    over ``steady_window_s``), ``final_force_error_n`` (over
    ``final_window_s``), during ``move_window_s``:
    ``max_force_error_during_move_pct`` (of the reference), ``max_x_error_mm``,
    ``max_y_error_mm``, ``mean_force_deficit_during_move_n`` (f_ref − f_true,
    second half of the move) and, on a tilted plate, its prediction
    ``predicted_force_deficit_n`` = v_y sin(tilt) / A_f,z (eq. 31 with the
    normal velocity the incline forces: ``docs/kuka.md``); the moments
    ``moment_x_at_first_touch_n_m`` (measured m_x, median from 0.5 s after the
    first touch to the all-touch) and its true counterpart.
    """
    t = np.asarray(series["t"], dtype=float)
    fn = np.stack([np.asarray(series[f"fn_ball{k}"], dtype=float) for k in (1, 2, 3)], axis=1)
    f_true = np.asarray(series["f_z_true"], dtype=float)
    f_ref = np.asarray(series["f_z_ref"], dtype=float)
    out = {"peak_current_a": _peak_current(series),
           "params_outside_bounds": _max_finite(series.get("params_outside_bounds", [math.nan]))}
    any_on = np.nonzero(fn.max(axis=1) > 0.0)[0]
    all_on = np.nonzero(fn.min(axis=1) > 0.0)[0]
    keys = ("first_touch_s", "all_touch_s", "all_balls_after_first_touch_s", "approach_speed_mm_s",
            "min_normal_force_after_touch_n", "lost_contact_samples", "overshoot_n", "moment_x_at_first_touch_n_m",
            "moment_x_true_at_first_touch_n_m")
    out.update(_nan_dict(*keys))
    if len(any_on):
        i0 = int(any_on[0])
        out["first_touch_s"] = float(t[i0])
        before = (t >= t[i0] - APPROACH_FIT_S) & (t < t[i0])
        if np.count_nonzero(before) > 2:
            slope = np.polyfit(t[before], np.asarray(series["z_true"], dtype=float)[before], 1)[0]
            out["approach_speed_mm_s"] = float(-1e3 * slope)
        if len(all_on):
            i1 = int(all_on[0])
            out["all_touch_s"] = float(t[i1])
            out["all_balls_after_first_touch_s"] = float(t[i1] - t[i0])
            after = slice(i1, None)
            out["min_normal_force_after_touch_n"] = float(fn[after].min())
            out["lost_contact_samples"] = float(np.count_nonzero(fn[after].min(axis=1) <= 0.0))
            w = (t >= t[i1]) & (t <= t[i1] + OVERSHOOT_WINDOW_S)
            out["overshoot_n"] = float(np.max(f_true[w] - f_ref[w]))
            one = (t >= t[i0] + 0.5) & (t < t[i1])
            if np.any(one):
                out["moment_x_at_first_touch_n_m"] = float(np.nanmedian(np.asarray(series["m_x"])[one]))
                out["moment_x_true_at_first_touch_n_m"] = float(np.median(np.asarray(series["m_x_true"])[one]))
    for name, window in (("steady_force_error_n", steady_window_s), ("final_force_error_n", final_window_s)):
        w = _window(t, window)
        out[name] = float(np.mean(np.abs(f_true[w] - f_ref[w]))) if np.any(w) else math.nan
    if move_window_s is not None:
        w = _window(t, move_window_s)
        if np.any(w):
            ref = np.maximum(np.abs(f_ref[w]), 1e-9)
            out["max_force_error_during_move_pct"] = float(100 * np.max(np.abs(f_true[w] - f_ref[w]) / ref))
            out["max_x_error_mm"] = float(1e3 * np.nanmax(np.abs(np.asarray(series["x_ref"])[w] - np.asarray(series["x"])[w])))
            out["max_y_error_mm"] = float(1e3 * np.nanmax(np.abs(np.asarray(series["y_ref"])[w] - np.asarray(series["y"])[w])))
            lo, hi = move_window_s
            late = _window(t, (0.5 * (lo + hi), hi))
            out["mean_force_deficit_during_move_n"] = float(np.mean(f_ref[late] - f_true[late]))
            out["max_moment_error_during_move_n_m"] = float(np.nanmax(np.abs(np.concatenate(
                (np.asarray(series["m_x"])[w] - np.asarray(series["m_x_ref"])[w],
                 np.asarray(series["m_y"])[w] - np.asarray(series["m_y_ref"])[w])))))
        else:
            out.update(_nan_dict("max_force_error_during_move_pct", "max_x_error_mm", "max_y_error_mm",
                                 "mean_force_deficit_during_move_n", "max_moment_error_during_move_n_m"))
        a_f = getattr(getattr(controller, "settings", None), "a_f", None)
        if tilt_deg and a_f is not None:
            out["predicted_force_deficit_n"] = float(abs(v_y_m_s) * math.sin(math.radians(abs(tilt_deg))) / a_f[0])
    w = _window(t, final_window_s)
    if np.any(w) and "m_x" in series:
        out["final_moment_error_n_m"] = float(np.nanmax(np.abs(np.concatenate(
            (np.asarray(series["m_x"])[w] - np.asarray(series["m_x_ref"])[w],
             np.asarray(series["m_y"])[w] - np.asarray(series["m_y_ref"])[w])))))
    return out


def free_motion_metrics(series: dict, *, move_window_s) -> dict:
    """Joint tracking of the PD's reference: max error from the move's start on, the final error (mrad)."""
    t = np.asarray(series["t"], dtype=float)
    err = np.stack([np.asarray(series[f"q{k}"]) - np.asarray(series[f"ctrl_q{k}_ref"]) for k in range(1, 7)], axis=1)
    moving = t >= move_window_s[0]
    out = {"peak_current_a": _peak_current(series),
           "max_joint_error_mrad": float(1e3 * np.max(np.abs(err[moving]))) if np.any(moving) else math.nan,
           "final_joint_error_mrad": float(1e3 * np.max(np.abs(err[-1]))),
           "contact_samples": float(np.count_nonzero(np.asarray(series["balls_in_contact"]) > 0))}
    per_axis = np.max(np.abs(err[moving]), axis=0) if np.any(moving) else np.full(6, math.nan)
    out.update({f"max_joint_error_q{k + 1}_mrad": float(1e3 * per_axis[k]) for k in range(6)})
    return out


def gym_spec():
    """The KUKA 361 as a Gymnasium env (:class:`scenarios.system.GymSpec`): the drives' physical range, scales.

    Observation: the sensor record, ``q_rad`` over π, ``qd_rad_s`` over 2 rad/s, ``wrench_c`` over 64 (N, N m).
    Action: the six motor currents, ± each drive's current limit (5.1 A).  No cost is declared (reward 0).
    """
    from scenarios.system import GymSpec

    return GymSpec(scales={"q_rad": (math.pi, "rad"), "qd_rad_s": (2.0, "rad/s"), "wrench_c": (64.0, "N, N m")},
                   command_range=gym_command_range)


def gym_command_range(setup) -> dict:
    """Each motor current reference within ± its limit (A)."""
    return {f"i{k + 1}_ref": (-d.current_limit_a, d.current_limit_a) for k, d in enumerate(setup.plant.params.drives)}
