"""Metrics of the crane runs: seed 001 Table II and the issue's checks (SI series in, readable units out).

* ``max_force_error_{true,est}_{phase}_n``: max |f_ref − f| over each phase
  of Table II (down-ramp, constrained motion, up-ramp), with the true contact
  force and with the pressure-based estimate (what the paper measured).
* ``max_x_error_mm``: max |x_ref − x| (true) over the whole run.
* ``piston_force_error_{phase}_rms_n_{k}``: RMS of f_cr − f_c of cylinder k per phase (Figs. 13-15).
* ``estimate_error_{phase}_{max,rms}_n``: f_est − f_true per phase (eq. 15's
  error, which the paper could not measure).
* ``bounced``: after the first touch (true force below −50 N), the force came
  back above −10 N before the up-ramp (a bounce); ``min_force_after_touch_n``.
* ``valve_rms_above_30hz_v``: RMS of each valve voltage above 30 Hz (FFT
  high-pass of the 3 ms samples; "no control jitter", Sec. VI-C), the worse valve;
  ``valve_worst_window_rms_above_30hz_v``: the same over every 0.1-s window (the
  whole-run figure dilutes a short burst of stick-slip), and when it happens.
* ``final_force_true_n``: the true contact force at the end of the run (the
  reference is back at 0: does the force unload?); ``free_estimate_rms_n``:
  the estimate's RMS where the reference is free space (δ_f = 0) or there is no contact.
"""

from __future__ import annotations

import math

import numpy as np

TOUCH_N = -50.0
BOUNCE_N = -10.0
CHATTER_HZ = 30.0
#: Window of the worst-window jitter measure (s).
JITTER_WINDOW_S = 0.1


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


def worst_window_rms(u: np.ndarray, dt_s: float, *, window_s: float = JITTER_WINDOW_S,
                     cutoff_hz: float = CHATTER_HZ) -> tuple[float, float]:
    """(RMS above ``cutoff_hz`` of the worst ``window_s`` window (V), its start time offset (s)).

    The signal is high-passed once over the whole run (FFT mask, as
    :func:`high_frequency_rms`), then the RMS is taken over sliding windows
    (half-window steps).
    """
    u = np.asarray(u, dtype=float)
    n = max(int(round(window_s / dt_s)), 1)
    if len(u) < max(8, n):
        return float("nan"), float("nan")
    spec = np.fft.rfft(u - np.mean(u))
    spec[np.fft.rfftfreq(len(u), dt_s) < cutoff_hz] = 0.0
    hp2 = np.fft.irfft(spec, len(u)) ** 2
    c = np.concatenate(([0.0], np.cumsum(hp2)))
    starts = np.arange(0, len(u) - n + 1, max(n // 2, 1))
    rms = np.sqrt((c[starts + n] - c[starts]) / n)
    k = int(np.argmax(rms))
    return float(rms[k]), float(starts[k] * dt_s)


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
        for k in (1, 2):  # Figs. 13-15: required piston force (eq. 112) against the true one
            if f"f_cr{k}" in series and f"f_c{k}" in series:
                ek = series[f"f_cr{k}"][m] - series[f"f_c{k}"][m]
                out[f"piston_force_error_{slug}_rms_n_{k}"] = float(np.sqrt(np.mean(ek**2)))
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
    worst = [worst_window_rms(series[k], dt) for k in ("u1", "u2")]
    k = int(np.argmax([w[0] for w in worst]))
    out["valve_worst_window_rms_above_30hz_v"] = worst[k][0]
    out["valve_worst_window_start_s"] = float(t[0] + worst[k][1])
    out["valve_worst_window_valve"] = k + 1
    out["final_force_true_n"] = float(f_true[-1])
    free = np.abs(series["f_ref"]) < 1e-9 if not contact else np.zeros(len(t), bool)
    if np.any(free):
        out["free_estimate_rms_n"] = float(np.sqrt(np.mean(f_est[free] ** 2)))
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
        for k in (1, 2):  # where the cylinders' adaptation ended (against the plant's, in the docs)
            a = adapters.get(f"cylinder{k}")
            if a is not None:
                out[f"coulomb_final_n_{k}"] = a.value(f"k_cp_{k}")
                out[f"bulk_modulus_final_pa_{k}"] = 1.0 / a.value(f"inv_beta_{k}")
    out["finite"] = bool(np.all(np.isfinite(series["x"])) and np.all(np.isfinite(f_true)))
    if not math.isfinite(out["max_x_error_mm"]):
        out["finite"] = False
    return out


# -- reinforcement learning (scenarios.gym: flexboom/Crane-v0) --------------------------------

#: Tolerances of the env's cost: contact force (N), end-effector position (m); effort weight.
GYM_FORCE_TOLERANCE_N = 1000.0
GYM_POSITION_TOLERANCE_M = 0.01
GYM_EFFORT_WEIGHT = 0.01
#: A closed-chain gap above this (m) means the chain came apart: the episode terminates.
GYM_LOOP_GAP_M = 0.005


def gym_spec():
    """The crane as a Gymnasium env (:class:`scenarios.system.GymSpec`).

    Observation: the sensors' :class:`systems.crane.measurements.CraneMeasurements`
    record and the reference, each entry over its scale (rounded to a power
    of two by the env):

    ==========================  ==========  ========  =================================================
    entry                       unit        scale     what
    ==========================  ==========  ========  =================================================
    ``t_s``                     (s)         duration  sample time
    ``q1_rad``, ``q2_rad``      (rad)       1         encoders: boom angle, jib angle relative to the boom
    ``p_a_pa_k``, ``p_b_pa_k``  (Pa)        1e7       chamber pressure transmitters of cylinder k
    ``p_s_pa_k``                (Pa)        1e7       supply pressure at valve k
    ``u_applied_v_k``           (V)         10        valve voltages applied last
    ``f_ref``                   (N)         1e4       desired contact force φ_d along Y of {C} (< 0: down)
    ``x_ref``, ``y_ref``        (m)         1         desired end-effector X, Y (planar frame)
    ``contact``                 (-)         1         δ_f: 1 force/motion task, 0 free space
    ==========================  ==========  ========  =================================================

    Action: the valve voltages ``u1`` (lift), ``u2`` (jib) (V), ± each
    plant valve's ``command_limit_v`` (10 V).  Cost (the task on the
    **true** contact force and end effector, the effort)::

        cost = δ_f ((f_ref - f_contact_true) / 1 kN)^2 + ((x_ref - x) / 10 mm)^2
               + (1 - δ_f) ((y_ref - y) / 10 mm)^2 + 0.01 Σ_k (u_k / 10 V)^2

    Safe range: every chamber pressure within [-1 bar, 1.5 × relief] and
    both closed chains shut (gap below 5 mm).
    """
    from scenarios.system import GymSpec

    return GymSpec(
        scales={"q1_rad": (1.0, "rad"), "q2_rad": (1.0, "rad"), "p_a_pa": (1e7, "Pa"), "p_b_pa": (1e7, "Pa"),
                "p_s_pa": (1e7, "Pa"), "u_applied_v": (10.0, "V"), "f_ref": (1e4, "N"), "x_ref": (1.0, "m"),
                "y_ref": (1.0, "m"), "contact": (1.0, "-")},
        reference=gym_reference, cost=gym_cost, safety=gym_safety, command_range=gym_command_range,
    )


def gym_reference(setup):
    """``t_s -> {f_ref (N), x_ref (m), y_ref (m), contact (-)}``: the task (:class:`systems.crane.controllers.vdc.reference.CraneTask`).

    X and Y from the scenario's nominal start (``info["start_xy_m"]``;
    the controller's own start is the encoders' reading of it, within µm).
    """
    task = setup.controller.wiring.task
    x0, y0 = (float(v) for v in setup.info["start_xy_m"])

    def reference(t_s: float) -> dict[str, float]:
        delta_f, phi, chi, _, y_d, _ = task.at(float(t_s))
        return {"f_ref": float(phi), "x_ref": x0 + chi, "y_ref": y0 + (y_d if delta_f < 0.5 else 0.0),
                "contact": float(delta_f)}

    return reference


def gym_cost(row, action) -> float:
    """Force (in contact) or Y (free space) and X tracking of the true end effector, and the effort."""
    contact = row["contact"]
    c = ((row["x_ref"] - row["x"]) / GYM_POSITION_TOLERANCE_M) ** 2
    c += contact * ((row["f_ref"] - row["f_contact_true"]) / GYM_FORCE_TOLERANCE_N) ** 2
    c += (1.0 - contact) * ((row["y_ref"] - row["y"]) / GYM_POSITION_TOLERANCE_M) ** 2
    return c + GYM_EFFORT_WEIGHT * float(np.dot(action, action))


def gym_safety(setup):
    """``row -> reason or None``: a chamber pressure outside [-1 bar, 1.5 × relief], or a closed chain open."""
    relief = min(float(a.params.supply.relief_pressure_pa) for a in setup.plant.actuators)
    p_low, p_high = -1e5, 1.5 * relief
    pressures = ("p_a1", "p_b1", "p_a2", "p_b2")

    def safety(row) -> str | None:
        if not all(p_low <= row[k] <= p_high for k in pressures):
            return "chamber pressure out of range"
        if max(row["loop_gap1"], row["loop_gap2"]) > GYM_LOOP_GAP_M:
            return "closed chain opened"
        return None

    return safety


def gym_command_range(setup) -> dict[str, tuple[float, float]]:
    """Valve k's voltage ``u{k}``: ± the plant valve's ``command_limit_v`` (V)."""
    plant = setup.plant
    return {name: (-float(a.params.valve.command_limit_v), float(a.params.valve.command_limit_v))
            for name, a in zip(plant.command_names, plant.actuators)}
