"""Metrics of the crane runs: seed 001 Table II and the issue's checks (SI series in, readable units out).

* ``max_force_error_{true,est}_{phase}_n``: max |f_ref − f| over each phase
  of Table II (down-ramp, constrained motion, up-ramp), with the true contact
  force and with the pressure-based estimate (what the paper measured).
* ``max_x_error_mm``: max |x_ref − x| (true) over the whole run.
* ``estimate_error_{phase}_{max,rms}_n``: f_est − f_true per phase (eq. 15's
  error, which the paper could not measure).
* ``bounced``: after the first touch (true force below −50 N), the force came
  back above −10 N before the up-ramp (a bounce); ``min_force_after_touch_n``.
* ``valve_rms_above_30hz_v``: RMS of each valve voltage above 30 Hz (FFT
  high-pass of the 3 ms samples; "no control jitter", Sec. VI-C), the worse valve.
"""

from __future__ import annotations

import math

import numpy as np

TOUCH_N = -50.0
BOUNCE_N = -10.0
CHATTER_HZ = 30.0


def phase_slug(name: str) -> str:
    return name.replace(" ", "_").replace("-", "_")


def high_frequency_rms(u: np.ndarray, dt_s: float, cutoff_hz: float = CHATTER_HZ) -> float:
    """RMS of the part of ``u`` above ``cutoff_hz`` (mean removed, FFT mask)."""
    u = np.asarray(u, dtype=float)
    if len(u) < 8:
        return float("nan")
    spec = np.fft.rfft(u - np.mean(u))
    freq = np.fft.rfftfreq(len(u), dt_s)
    spec[freq < cutoff_hz] = 0.0
    return float(np.sqrt(np.mean(np.fft.irfft(spec, len(u)) ** 2)))


def crane_metrics(series: dict, *, phases: tuple, contact: bool, adapters=None) -> dict:
    """All metrics of one run; ``phases``: (name, t0, t1) of Table II; ``adapters``: the controller's tables."""
    t = series["t"]
    out: dict = {}
    f_ref, f_true, f_est = series["f_ref"], series["f_contact_true"], series["f_est"]
    for name, t0, t1 in phases:
        m = (t >= t0) & (t <= t1)
        if not np.any(m):
            continue
        slug = phase_slug(name)
        out[f"max_force_error_true_{slug}_n"] = float(np.max(np.abs(f_ref[m] - f_true[m])))
        out[f"max_force_error_est_{slug}_n"] = float(np.max(np.abs(f_ref[m] - f_est[m])))
        e = f_est[m] - f_true[m]
        out[f"estimate_error_{slug}_max_n"] = float(np.max(np.abs(e)))
        out[f"estimate_error_{slug}_rms_n"] = float(np.sqrt(np.mean(e**2)))
        out[f"estimate_error_{slug}_mean_n"] = float(np.mean(e))
    ex = series["x_ref"] - series["x"]
    out["max_x_error_mm"] = 1e3 * float(np.max(np.abs(ex)))
    out["rms_x_error_mm"] = 1e3 * float(np.sqrt(np.mean(ex**2)))
    out["max_estimate_error_n"] = float(np.max(np.abs(f_est - f_true)))
    if contact:
        touched = np.nonzero(f_true < TOUCH_N)[0]
        if len(touched):
            i0 = touched[0]
            end_t = phases[-1][1] if len(phases) > 1 and phases[-1][0] == "up-ramp" else t[-1]
            up0 = [p for p in phases if p[0] == "up-ramp"]
            end_t = up0[0][1] if up0 else t[-1]
            m = (np.arange(len(t)) >= i0) & (t <= (up0[0][1] - 0.25 if up0 else t[-1]))
            out["first_touch_s"] = float(t[i0])
            out["min_force_after_touch_n"] = float(np.max(f_true[m]))  # the least push (closest to 0)
            out["bounced"] = bool(np.any(f_true[m] > BOUNCE_N))
        else:
            out["first_touch_s"] = float("nan")
            out["bounced"] = True
    dt = float(np.median(np.diff(t))) if len(t) > 1 else float("nan")
    rms = [high_frequency_rms(series[k], dt) for k in ("u1", "u2")]
    out["valve_rms_above_30hz_v"] = max(rms)
    out["valve_rms_above_30hz_u1_v"], out["valve_rms_above_30hz_u2_v"] = rms
    # The 30 Hz measure misses a limit cycle just below it (measured: 17 Hz at f_max = −2 kN); 10 Hz shows it.
    out["valve_rms_above_10hz_v"] = max(high_frequency_rms(series[k], dt, 10.0) for k in ("u1", "u2"))
    out["valve_peak_v"] = float(max(np.max(np.abs(series["u1"])), np.max(np.abs(series["u2"]))))
    out["max_loop_gap_mm"] = 1e3 * float(max(np.max(series["loop_gap1"]), np.max(series["loop_gap2"])))
    if "payload_mass_est" in series:
        out["object2_mass_final_kg"] = float(series["payload_mass_est"][-1])
    if adapters is not None:
        outside = 0
        for a in adapters.values():
            for p, v in zip(a.parameters, a.values):
                if not p.lower <= v <= p.upper:
                    outside += 1
        out["adapted_outside_bounds"] = outside
        out["adapted_parameters"] = sum(len(a) for a in adapters.values())
    out["finite"] = bool(np.all(np.isfinite(series["x"])) and np.all(np.isfinite(f_true)))
    if not math.isfinite(out["max_x_error_mm"]):
        out["finite"] = False
    return out
