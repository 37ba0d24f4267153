"""Micro-benchmark of the per-physics-step hydraulics update: ``python -m hydraulics.bench``.

Prints one JSON object: µs per step of :meth:`HydraulicActuator.step` (class
with ``__slots__``) and of the pure tuple function of
:func:`make_step_function`, for a few input profiles at dt = 1 ms:

* ``control``: smooth command (2 V sine + 0.05 V jitter, as a controller
  produces), piston moving with a consistent sine; spool dynamics on;
* ``bang_bang``: ±10 V switching every 0.5 s, piston sweeping 5-295 mm;
  spool dynamics on (steps with a command jump use sub-steps);
* ``spool_off``: the ``control`` profile with spool = command;
* ``hold``: u = 0, piston at rest.

Each figure is the mean over the profile, including the Python loop
overhead (``loop_overhead_us`` is that overhead alone); ``worst_case_step``
is one step with a full -10 V -> +10 V command reversal at dt = 2 ms (the
most sub-steps a step uses).  ``--accuracy``
also runs the Radau comparison (slow, ~1 min) and prints the maximum
pressure error relative to p_s.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import time

from hydraulics.actuator import HydraulicActuator, make_step_function
from hydraulics.params import HydraulicsParams, ValveParams

#: The control period the actuator is stepped at (s): 500 Hz, the thesis' dSPACE rate.
SAMPLE_TIME_S = 0.002


def _profile(kind: str, n: int, dt: float) -> tuple[list[float], list[float], list[float]]:
    us, xs, vs = [], [], []
    for k in range(n):
        t = k * dt
        if kind in ("control", "spool_off"):
            w = math.pi
            u = 2.0 * math.sin(w * t) + 0.05 * math.sin(2 * math.pi * 37.0 * t + 1.0)
            x = 0.15 - 0.04 * math.cos(w * t)
            v = 0.04 * w * math.sin(w * t)
        elif kind == "bang_bang":
            w = 2.0 * math.pi
            u = 10.0 if math.sin(w * t + 0.2) >= 0.0 else -10.0
            x = 0.15 - 0.145 * math.cos(w * t)
            v = 0.145 * w * math.sin(w * t)
        else:  # hold
            u, x, v = 0.0, 0.1, 0.0
        us.append(u)
        xs.append(x)
        vs.append(v)
    return us, xs, vs


def _time_class(params: HydraulicsParams, prof, dt: float, repeats: int) -> tuple[float, float]:
    us, xs, vs = prof
    best = math.inf
    subs = 0
    for _ in range(repeats):
        act = HydraulicActuator(params, p_a_pa=60e5, p_b_pa=60e5)
        step = act.step
        subs = 0
        t0 = time.perf_counter()
        for u, x, v in zip(us, xs, vs):
            step(u, x, v, dt)
        t1 = time.perf_counter()
        best = min(best, (t1 - t0) / len(us))
    act = HydraulicActuator(params, p_a_pa=60e5, p_b_pa=60e5)
    for u, x, v in zip(us, xs, vs):
        act.step(u, x, v, dt)
        subs += act.substeps
    return best * 1e6, subs / len(us)


def _time_pure(params: HydraulicsParams, prof, dt: float, repeats: int) -> float:
    us, xs, vs = prof
    best = math.inf
    for _ in range(repeats):
        step = make_step_function(params)
        state = (60e5, 60e5, 0.0, 0.0, 0.0, 0.0, 0.0)
        t0 = time.perf_counter()
        for u, x, v in zip(us, xs, vs):
            state, f = step(state, u, x, v, dt)
        t1 = time.perf_counter()
        best = min(best, (t1 - t0) / len(us))
    return best * 1e6


def _loop_overhead(prof, dt: float, repeats: int) -> float:
    us, xs, vs = prof

    def nothing(u, x, v, dt):
        return 0.0

    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for u, x, v in zip(us, xs, vs):
            nothing(u, x, v, dt)
        best = min(best, (time.perf_counter() - t0) / len(us))
    return best * 1e6


def _worst_case_step(repeats: int) -> dict:
    """µs of one step with a full command reversal (spool -10 V -> +10 V) at dt = 2 ms."""
    par = HydraulicsParams()
    step = make_step_function(par)
    state = (60e5, 60e5, -10.0, 0.0, 0.0, 0.0, 0.0)
    new_state, _ = step(state, 10.0, 0.15, 0.3, SAMPLE_TIME_S)
    act = HydraulicActuator(par, p_a_pa=60e5, p_b_pa=60e5)
    act.reset(p_a_pa=60e5, p_b_pa=60e5, spool_position_v=-10.0)
    act.step(10.0, 0.15, 0.3, SAMPLE_TIME_S)
    n = 2000
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(n):
            step(state, 10.0, 0.15, 0.3, SAMPLE_TIME_S)
        best = min(best, (time.perf_counter() - t0) / n)
    return {"us": round(best * 1e6, 3), "substeps": act.substeps}


def accuracy(dt_values=(0.5e-3, 1e-3, 2e-3)) -> dict:
    """Max |Δp| / p_s (%) of the step integrator against solve_ivp Radau (rtol 1e-9)."""
    import numpy as np

    from hydraulics.reference import simulate_reference

    out = {}
    for spool in (True, False):
        par = HydraulicsParams(valve=ValveParams(spool_dynamics=spool))
        for kind, duration in (("bang_bang", 1.1), ("control", 1.0)):
            for dt in dt_values:
                n = int(round(duration / dt))
                us, xs, vs = _profile(kind, n, dt)
                act = HydraulicActuator(par, p_a_pa=60e5, p_b_pa=60e5)
                p = np.empty((n, 2))
                for k in range(n):
                    act.step(us[k], xs[k], vs[k], dt)
                    p[k] = act.p_a_pa, act.p_b_pa
                ref = simulate_reference(par, us, xs, vs, dt, [60e5, 60e5, 0, 0, 0, 0])
                err = float(np.max(np.abs(p - ref[:, :2]))) / par.supply.supply_pressure_pa
                out[f"{kind}{'' if spool else '_spool_off'}_dt{dt * 1e3:g}ms_pct"] = err * 100.0
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20000, help="steps per profile")
    ap.add_argument("--repeats", type=int, default=3, help="best of N runs")
    ap.add_argument("--accuracy", action="store_true", help="also run the Radau comparison")
    args = ap.parse_args(argv)
    if args.steps < 1 or args.repeats < 1:
        raise SystemExit("--steps and --repeats must be >= 1")
    dt = 1e-3
    result: dict = {"dt_s": dt, "steps": args.steps, "python": platform.python_version(),
                    "machine": platform.machine(), "us_per_step": {}}
    for kind in ("control", "bang_bang", "spool_off", "hold"):
        par = HydraulicsParams(valve=ValveParams(spool_dynamics=(kind != "spool_off")))
        prof = _profile(kind, args.steps, dt)
        cls_us, subs = _time_class(par, prof, dt, args.repeats)
        result["us_per_step"][kind] = {
            "class_step": round(cls_us, 3),
            "pure_function": round(_time_pure(par, prof, dt, args.repeats), 3),
            "mean_substeps": round(subs, 4),
        }
    result["worst_case_step"] = _worst_case_step(args.repeats)
    result["loop_overhead_us"] = round(_loop_overhead(_profile("hold", args.steps, dt), dt,
                                                      args.repeats), 3)
    if args.accuracy:
        result["max_pressure_error_vs_radau_pct_of_ps"] = {
            k: float(f"{v:.3g}") for k, v in accuracy().items()
        }
    json.dump(result, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
