"""Metrics of the slider-crank runs, from the logged series (SI in; keys name their units)."""

from __future__ import annotations

import math

import numpy as np

from systems.slider_crank.params import SliderCrankParams


def _common(series: dict) -> dict:
    gap = series["loop_gap"]
    return {"max_loop_gap_um": float(np.max(gap)) * 1e6, "peak_torque_n_m": float(np.max(np.abs(series["torque"]))),
            "peak_i_q_a": float(np.max(np.abs(series["i_q"]))),
            "finite": bool(np.all(np.isfinite(series["theta"])) and np.all(np.isfinite(series["v_mid"])))}


def peak_decay(t_s: np.ndarray, y: np.ndarray) -> tuple[float, float, int]:
    """(decay rate σ 1/s, damped frequency Hz, peaks used) of a free oscillation, from its |peaks|.

    Local maxima of |y| (half periods) are fitted by ln|y_k| = c - σ t_k; the
    frequency is half the inverse of the mean peak spacing.  Peaks below
    1e-6 of the first are left out (numerical floor).
    """
    a = np.abs(y)
    idx = np.nonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:]))[0] + 1
    if len(idx) < 3:
        return math.nan, math.nan, len(idx)
    idx = idx[a[idx] > 1e-6 * a[idx[0]]]
    if len(idx) < 3:
        return math.nan, math.nan, len(idx)
    # parabolic refinement of each peak's time and height (the sampling is ~36 samples per period)
    tk, yk = [], []
    dt = float(t_s[1] - t_s[0])
    for i in idx:
        y0, y1, y2 = np.log(a[i - 1]), np.log(a[i]), np.log(a[i + 1])
        den = y0 - 2 * y1 + y2
        off = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        tk.append(t_s[i] + off * dt)
        yk.append(y1 - 0.25 * (y0 - y2) * off)
    slope = np.polyfit(tk, yk, 1)[0]
    return float(-slope), float(0.5 / np.mean(np.diff(tk))), len(idx)


def constant_speed_metrics(series: dict, *, params: SliderCrankParams, speed: float) -> dict:
    """Steady deflection against the quasi-static estimate, g1/f1, the start transient's decay."""
    from systems.slider_crank.reference import quasi_static_axial, quasi_static_midspan

    tau, l = series["tau"], params.rod.length_m
    period_tau = 2 * math.pi / speed
    steady = tau >= tau[-1] - 2 * period_tau
    out = _common(series)
    _, v_qs = quasi_static_midspan(params, speed * params.omega_t_rad_s)
    out["peak_v_mid_over_l"] = float(np.max(np.abs(series["v_mid"][steady]))) / l
    out["quasi_static_v_mid_over_l"] = float(np.max(np.abs(v_qs))) / l
    out["peak_g1"] = float(np.max(np.abs(series["g1"][steady])))
    out["peak_f1"] = float(np.max(np.abs(series["f1"][steady])))
    out["g1_over_f1"] = out["peak_g1"] / out["peak_f1"] if out["peak_f1"] > 0 else math.nan
    out["peak_h"] = float(np.max(np.abs(series["h"][steady])))
    _, tension_qs, h_qs = quasi_static_axial(params, speed * params.omega_t_rad_s)
    out["max_tension_b_n"] = float(np.max(series["axial_force_b"][steady]))
    out["min_tension_b_n"] = float(np.min(series["axial_force_b"][steady]))
    out["quasi_static_max_tension_b_n"] = float(np.max(tension_qs))
    out["quasi_static_min_tension_b_n"] = float(np.min(tension_qs))
    out["quasi_static_peak_h"] = float(np.max(np.abs(h_qs)))
    out["peak_g2_over_g1"] = float(np.max(np.abs(series["g2"][steady]))) / out["peak_g1"]
    out["peak_g3_over_g1"] = float(np.max(np.abs(series["g3"][steady]))) / out["peak_g1"]
    # The start transient: g1(t) - g1(t + one crank period) removes the periodic steady response.
    t = series["t"]
    shift = int(round(period_tau / params.omega_t_rad_s / (t[1] - t[0])))
    window = tau[: len(tau) - shift] <= period_tau
    if shift < len(t) and window.sum() > 20:
        trans = series["g1"][: len(t) - shift][window] - series["g1"][shift:][window]
        sigma, freq, peaks = peak_decay(t[: len(t) - shift][window], trans)
        out["transient_decay_1_s"], out["transient_freq_hz"], out["transient_peaks"] = sigma, freq, peaks
    return out


def trapezoid_metrics(series: dict, *, params: SliderCrankParams, taus: tuple[float, float, float]) -> dict:
    """θ at τ = 150, the ramps' and the residual vibration's amplitudes, the free decay after τ3."""
    tau, g1, t = series["tau"], series["g1"], series["t"]
    t1, t2, t3 = taus
    out = _common(series)
    out["theta_at_tau150_rad"] = float(np.interp(150.0, tau, series["theta"]))
    out["theta_ref_at_tau150_rad"] = float(np.interp(150.0, tau, series["theta_ref"]))

    def peak(a, b):
        sel = (tau >= a) & (tau <= b)
        return float(np.max(np.abs(g1[sel]))) if sel.any() else math.nan

    # Windows fixed in τ (case 1's ramps), so that both cases are compared over the same interval.
    out["peak_g1_tau_0_40"] = peak(0.0, 40.0)
    out["peak_g1_tau_110_150"] = peak(110.0, 150.0)
    out["peak_g1_residual"] = peak(t3, t3 + 20.0)
    free = tau >= t3 + 2.0
    if free.sum() > 20:
        sigma, freq, peaks = peak_decay(t[free], g1[free])
        out["decay_rate_1_s"], out["decay_freq_hz"], out["decay_peaks"] = sigma, freq, peaks
        w_d = 2 * math.pi * freq
        out["decay_zeta1"] = sigma / math.hypot(sigma, w_d) if math.isfinite(sigma) else math.nan
    return out


def _vsc_common(series: dict) -> dict:
    out = _common(series)
    i_q, s = series["i_q"], series["s"]
    out["rms_i_q_a"] = float(np.sqrt(np.mean(i_q**2)))
    # chattering: the sample-to-sample part of i_q, and how often S leaves the boundary layer (sat = sgn there)
    out["rms_i_q_step_a"] = float(np.sqrt(np.mean(np.diff(i_q) ** 2)))
    out["max_abs_s"] = float(np.max(np.abs(s)))
    return out


def vsc_speed_metrics(series: dict, *, params: SliderCrankParams, speed: float, boundary: float) -> dict:
    """Steady speed error (of the 0.2), deflection, chattering of the speed VSC."""
    tau, l = series["tau"], params.rod.length_m
    w_d = speed * params.omega_t_rad_s
    out = _vsc_common(series)
    steady = tau >= 100.0
    err = (series["theta_dot"] - w_d) / w_d
    # a run that diverged (MuJoCo's instability check stops it) may end before these windows: NaN, not a crash
    out["speed_error_pct"] = 100.0 * float(abs(np.mean(err[steady]))) if steady.any() else math.nan
    late = tau >= 20.0
    out["max_speed_error_pct"] = 100.0 * float(np.max(np.abs(err[late]))) if late.any() else math.nan
    period_tau = 2 * math.pi / speed
    last = tau >= tau[-1] - 2 * period_tau
    out["peak_v_mid_over_l"] = float(np.max(np.abs(series["v_mid"][last]))) / l
    out["peak_g1"] = float(np.max(np.abs(series["g1"][last])))
    out["s_outside_boundary_fraction"] = float(np.mean(np.abs(series["s"]) > boundary))
    return out


def vsc_track_metrics(series: dict, *, params: SliderCrankParams, taus: tuple[float, float, float],
                      boundary: float) -> dict:
    """Tracking error of the trapezoid, deflection, residual vibration, chattering."""
    tau = series["tau"]
    out = _vsc_common(series)
    err = series["theta"] - series["theta_ref"]
    out["max_tracking_error_rad"] = float(np.max(np.abs(err)))
    out["rms_tracking_error_rad"] = float(np.sqrt(np.mean(err**2)))
    out["final_tracking_error_rad"] = float(err[-1])
    out["theta_at_tau150_rad"] = float(np.interp(150.0, tau, series["theta"]))
    g1 = series["g1"]

    def peak(a, b):
        sel = (tau >= a) & (tau <= b)
        return float(np.max(np.abs(g1[sel]))) if sel.any() else math.nan

    out["peak_g1_tau_0_40"] = peak(0.0, 40.0)
    out["peak_g1_tau_110_150"] = peak(110.0, 150.0)
    out["peak_g1_residual"] = peak(taus[2], taus[2] + 20.0)
    out["peak_g1"] = float(np.max(np.abs(g1)))
    out["s_outside_boundary_fraction"] = float(np.mean(np.abs(series["s"]) > boundary))
    return out


def gym_spec():
    """The slider-crank as a Gymnasium env (:class:`scenarios.system.GymSpec`).

    Observation: the sensor record (``theta_rad`` over 64 rad, ``theta_dot_rad_s``
    over 1024 rad/s, the gauges' strain over 2⁻⁸, ``g1`` over 2⁻⁵) and the
    reference ``theta_dot_ref`` (rad/s).  Action: ``i_q_ref`` within ±100 A.
    Cost, on the true state: ((θ̇ - θ̇_d) / 1 % of 693 rad/s)² + (v_mid / (l/1000))².
    """
    from scenarios.system import GymSpec

    return GymSpec(
        scales={"theta_rad": (64.0, "rad"), "theta_dot_rad_s": (1024.0, "rad/s"), "strain_1": (2.0**-8, "-"),
                "strain_2": (2.0**-8, "-"), "g1": (2.0**-5, "-"), "theta_dot_ref": (1024.0, "rad/s")},
        reference=gym_reference, cost=gym_cost, command_range=gym_command_range,
    )


def gym_reference(setup):
    """``t_s -> {theta_dot_ref (rad/s)}`` from the scenario's trajectory."""
    trajectory = setup.controller.trajectory
    return lambda t_s: {"theta_dot_ref": float(trajectory(t_s)[1])}


def gym_cost(row, action) -> float:
    """The cost of :func:`gym_spec` (1 at a 1 % speed error or a 0.15 mm midspan deflection)."""
    w = 0.2 * SliderCrankParams().omega_t_rad_s
    return ((row["theta_dot"] - row["theta_dot_ref"]) / (0.01 * w)) ** 2 + (row["v_mid"] / 1.524e-4) ** 2


def gym_command_range(setup) -> dict:
    """``i_q_ref`` within ±100 A (the paper's runs need up to 70 A at constant speed)."""
    return {"i_q_ref": (-100.0, 100.0)}
