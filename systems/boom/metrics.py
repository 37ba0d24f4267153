"""Metrics of the boom's closed-loop paths, computed from the CSV series (SI inputs).

Angles are reported in degrees and lengths in millimetres where a person
reads them (the key says so).
"""

from __future__ import annotations

import math

import numpy as np

from scenarios.metrics import max_abs, mean, peak_to_peak_detrended, rms
from scenarios.metrics import window as _window


#: Length of the sine-fit window at the end of a run (s) and of the hold window before the sine (s).
SINE_FIT_S = 8.0
HOLD_S = 5.0
HF_CUTOFF_HZ = 8.0


def sine_fit(t: np.ndarray, y: np.ndarray, frequency_hz: float) -> tuple[float, float]:
    """Amplitude and phase (rad) of the ``frequency_hz`` component of ``y(t)``.

    Least squares on ``a sin ωt + b cos ωt + c + d t`` (offset and drift
    removed); ``y ≈ A sin(ωt + φ)`` with ``A = hypot(a, b)``, ``φ = atan2(b, a)``.
    """
    w = 2.0 * math.pi * frequency_hz
    if len(t) < 4:
        return float("nan"), float("nan")
    basis = np.c_[np.sin(w * t), np.cos(w * t), np.ones_like(t), t - t.mean()]
    c, *_ = np.linalg.lstsq(basis, y, rcond=None)
    return float(math.hypot(c[0], c[1])), float(math.atan2(c[1], c[0]))


def high_frequency_rms(t: np.ndarray, u: np.ndarray, cutoff_hz: float = HF_CUTOFF_HZ) -> float:
    """RMS of the part of ``u(t)`` above ``cutoff_hz`` (FFT mask; NaN for < 4 samples)."""
    if len(u) < 4:
        return float("nan")
    y = u - np.mean(u)
    spec = np.fft.rfft(y)
    spec[np.fft.rfftfreq(len(y), t[1] - t[0]) < cutoff_hz] = 0.0
    return float(np.sqrt(np.mean(np.fft.irfft(spec, len(y)) ** 2)))


def _lag_deg(phase_ref: float, phase: float) -> float:
    return math.degrees((phase_ref - phase + math.pi) % (2.0 * math.pi) - math.pi)


def tracking_metrics(series: dict[str, np.ndarray], *, path_start_s: float, path_end_s: float,
                     valve_limit_v: float, sine_start_s: float | None = None,
                     sine_frequency_hz: float | None = None) -> dict:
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
    sine_frequency_hz : float, optional
        Its frequency (Hz), for the sine fit.

    The hold window is the last :data:`HOLD_S` before the sine starts (or
    before the end of a run without a sine): the boom-angle RMS error, the
    valve voltage and piston speed RMS and the valve's content above 8 Hz
    there say whether the controller holds still (no limit cycle).  The
    sine metrics fit a sinusoid at the known frequency over the last
    :data:`SINE_FIT_S` of the run (:func:`sine_fit`) to the true angle, the
    requested reference ``theta_ref`` and the governed one ``theta_gov`` (if
    the series has it; else the request): amplitude ratio and lag (deg,
    positive = the boom lags) against each.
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
        "tip_estimate_rms_error_last5_mm": 1e3 * rms(tip_err[t >= t[-1] - 5.0]),
        "tip_rms_error_mm": 1e3 * rms((series["tip_ref"] - series["tip_true"])[on_path]),
        "peak_p_a_bar": float(np.max(series["p_a"])) / 1e5,
        "peak_p_b_bar": float(np.max(series["p_b"])) / 1e5,
        "min_p_a_bar": float(np.min(series["p_a"])) / 1e5,
        "min_p_b_bar": float(np.min(series["p_b"])) / 1e5,
        "valve_saturation_fraction": float(np.mean(np.abs(series["u"]) >= valve_limit_v * (1.0 - 1e-9))),
        "x_min_m": float(np.min(series["x"])),
        "x_max_m": float(np.max(series["x"])),
    }
    hold = _window(t, end - HOLD_S, end) & (t < end)
    u, xdot = series["u"], series["xdot"]
    out["hold_boom_angle_rms_error_deg"] = math.degrees(rms(err[hold]))
    out["hold_valve_rms_v"] = rms(u[hold])
    out["hold_piston_speed_rms_mm_s"] = 1e3 * rms(xdot[hold])
    out["hold_hf_rms_v"] = high_frequency_rms(t[hold], u[hold])
    if sine_start_s is not None:
        sine = t >= sine_start_s + 1.0
        out["sine_boom_angle_rms_error_deg"] = math.degrees(rms(err[sine]))
        out["sine_tip_rms_error_mm"] = 1e3 * rms((series["tip_ref"] - series["tip_true"])[sine])
        out["sine_saturation_fraction"] = float(np.mean(np.abs(u[t >= sine_start_s]) >= valve_limit_v * (1 - 1e-9)))
        if sine_frequency_hz is not None:
            fit = t >= t[-1] - SINE_FIT_S
            gov = series.get("theta_gov")
            if gov is None or not np.isfinite(gov[fit]).all():
                gov = series["theta_ref"]
            a_req, ph_req = sine_fit(t[fit], series["theta_ref"][fit], sine_frequency_hz)
            a_gov, ph_gov = sine_fit(t[fit], gov[fit], sine_frequency_hz)
            a, ph = sine_fit(t[fit], series["theta"][fit], sine_frequency_hz)
            out["sine_frequency_hz"] = sine_frequency_hz
            out["sine_amplitude_requested_deg"] = math.degrees(a_req)
            out["sine_amplitude_gov_deg"] = math.degrees(a_gov)
            out["sine_amplitude_deg"] = math.degrees(a)
            out["sine_amplitude_ratio"] = a / a_req if a_req > 0 else float("nan")
            out["sine_lag_deg"] = _lag_deg(ph_req, ph)
            out["sine_amplitude_ratio_gov"] = a / a_gov if a_gov > 0 else float("nan")
            out["sine_lag_gov_deg"] = _lag_deg(ph_gov, ph)
    out["finite"] = bool(all(np.all(np.isfinite(series[k])) for k in ("theta", "x", "p_a", "p_b", "u")))
    return out


#: Time after the path's end at which the adapted tip mass is judged (s).
MASS_SETTLE_S = 10.0


def adaptation_metrics(series: dict[str, np.ndarray], parameters, *, path_end_s: float,
                       true_tip_mass_kg: float) -> dict:
    """Metrics of a ``--adapt`` run (:mod:`systems.boom.controllers.vdc.adaptive`, :mod:`systems.boom.controllers.vdc.observer.load`).

    ``tip_mass_estimate_kg`` is the VDC's adapted m̂_L at the end of the run,
    ``observer_tip_mass_kg`` the observer's accelerometer estimate;
    ``tip_mass_error_10s_pct`` the error of m̂_L :data:`MASS_SETTLE_S` after
    the path ends (or at the end of a shorter run, then also reported as
    ``tip_mass_error_at_s``); ``adaptation_outside_bounds`` counts samples
    where any estimate left its bounds (must be 0); ``adapted_final`` holds
    every final estimate (SI unit of its table row).
    """
    t = series["t"]
    m_hat = series["tip_mass_est"]
    at = min(path_end_s + MASS_SETTLE_S, float(t[-1]))
    i = int(np.searchsorted(t, at - 1e-9))
    i = min(i, len(t) - 1)
    outside = 0
    final = {}
    for q in parameters:
        v = series["adapt_" + q.name]
        outside += int(np.count_nonzero((v < q.lower) | (v > q.upper)))
        final[q.name] = float(v[-1])
    obs = series.get("tip_mass_observer")
    return {
        "tip_mass_estimate_kg": float(m_hat[-1]),
        "observer_tip_mass_kg": float(obs[-1]) if obs is not None and np.isfinite(obs[-1]) else None,
        "tip_mass_at_10s_kg": float(m_hat[i]),
        "tip_mass_error_10s_pct": 100.0 * abs(float(m_hat[i]) - true_tip_mass_kg) / true_tip_mass_kg,
        "tip_mass_error_at_s": float(t[i]),
        "adaptation_outside_bounds": outside,
        "adapted_final": final,
    }


# -- reinforcement learning (scenarios.gym: flexboom/Boom-v0) ---------------------------------

#: Tolerances of the env's cost: the true tip's tracking error (m) and the effort weight.
GYM_TIP_TOLERANCE_M = 0.01
GYM_EFFORT_WEIGHT = 0.01


def gym_spec():
    """The boom as a Gymnasium env (:class:`scenarios.system.GymSpec`).

    Observation: the sensors' :class:`systems.boom.measurements.Measurements`
    record and the reference, each entry over its scale (rounded to a power
    of two by the env):

    =====================  ==========  ===========  ==============================================
    entry                  unit        scale        what
    =====================  ==========  ===========  ==============================================
    ``t_s``                (s)         duration     sample time
    ``theta_rad``          (rad)       1            quantised encoder boom angle
    ``gyro_rad_s_k``       (rad/s)     1            in-plane rate of IMU k
    ``accel_m_s2_k_j``     (m/s²)      10           IMU k specific force, j = 1 axial, 2 transverse
    ``p_a_pa``, ``p_b_pa`` (Pa)        1e7          chamber pressure transducers
    ``p_s_pa``             (Pa)        1e7          supply pressure transducer
    ``u_applied_v``        (V)         10           valve voltage applied last
    ``theta_ref``          (rad)       1            requested boom angle θ_d (ungoverned path)
    ``tip_ref``            (m)         1            requested tip arc L θ_d + w_static(θ_d)
    =====================  ==========  ===========  ==============================================

    Action: the valve voltage ``u`` (V), ±``command_limit_v`` of the plant's
    valve (10 V).  Cost (true tip, valve effort)::

        cost = ((tip_ref - tip_true) / 10 mm)^2 + 0.01 (u / 10 V)^2

    Safe range: the end stops not hit hard (end-stop force at most twice
    the cylinder's stall force at the relief pressure) and both chamber
    pressures within [-1 bar, 1.5 × relief].
    """
    from scenarios.system import GymSpec

    return GymSpec(
        scales={"theta_rad": (1.0, "rad"), "gyro_rad_s": (1.0, "rad/s"), "accel_m_s2": (10.0, "m/s²"),
                "p_a_pa": (1e7, "Pa"), "p_b_pa": (1e7, "Pa"), "p_s_pa": (1e7, "Pa"), "u_applied_v": (10.0, "V"),
                "theta_ref": (1.0, "rad"), "tip_ref": (1.0, "m")},
        reference=gym_reference, cost=gym_cost, safety=gym_safety, command_range=gym_command_range,
    )


def gym_reference(setup):
    """``t_s -> {theta_ref (rad), tip_ref (m)}``: the requested boom angle θ_d and tip arc y_d (ungoverned path)."""
    ctrl = setup.controller
    traj = ctrl.trajectory
    position = getattr(traj, "requested_position", None) or traj.position
    if hasattr(ctrl, "flex"):
        flex = ctrl.flex

        def tip_of(theta: float) -> float:
            return float(flex.desired_tip(theta)[0])
    else:
        length = float(ctrl.boom_length_m) if hasattr(ctrl, "boom_length_m") else float(
            setup.plant.built.config.boom.total_length_m)
        static = getattr(ctrl, "static_tip", None)

        def tip_of(theta: float) -> float:
            return length * theta + (0.0 if static is None else float(static(theta)))

    def reference(t_s: float) -> dict[str, float]:
        theta = float(position(t_s))
        return {"theta_ref": theta, "tip_ref": tip_of(theta)}

    return reference


def gym_cost(row, action) -> float:
    """``((tip_ref - tip_true) / 10 mm)^2 + 0.01 Σ a^2`` (a: the normalised valve command)."""
    e = (row["tip_ref"] - row["tip_true"]) / GYM_TIP_TOLERANCE_M
    return e * e + GYM_EFFORT_WEIGHT * float(np.dot(action, action))


def gym_safety(setup):
    """``row -> reason or None``: the end stops hit hard, or a chamber pressure outside [-1 bar, 1.5 × relief]."""
    hyd = setup.plant.actuator.params
    relief = float(hyd.supply.relief_pressure_pa)
    endstop_limit_n = 2.0 * relief * float(hyd.cylinder.piston_area_a_m2)
    p_low, p_high = -1e5, 1.5 * relief

    def safety(row) -> str | None:
        if abs(row["endstop_force"]) > endstop_limit_n:
            return "end stop hit hard"
        if not (p_low <= row["p_a"] <= p_high and p_low <= row["p_b"] <= p_high):
            return "chamber pressure out of range"
        return None

    return safety


def gym_command_range(setup) -> dict[str, tuple[float, float]]:
    """The valve voltage ``u``: ± the plant valve's ``command_limit_v`` (V)."""
    limit = float(setup.plant.actuator.params.valve.command_limit_v)
    return {"u": (-limit, limit)}
