"""Reproducible choice of the baseline P gain: ``python -m scenarios.tune_p``.

The procedure (issue: VDC controller, "Baseline"): run measurement 1 with
the P controller for each candidate K_p and keep the gain with the smallest
RMS boom-angle error on the path among the *stable* candidates.  A candidate
counts as unstable if the run diverges, leaves the stroke, ends with a
boom-angle error above 0.1°, or ends in a limit cycle: over the last 2 s
the piston velocity's RMS is above 10 mm/s.  (Below that level the piston
carries the boom's own ringing and the ~18 Hz second-mode response that the
encoder's 0.009° quantisation steps excite through K_p — about 0.13 mm/s
RMS at 100 V/m, 3 mm/s at 800 V/m, a stationary noise response rather than
an instability; above the stability limit a ~0.2 m/s limit cycle appears.)

The selected value is :data:`control.boom_p.P_GAIN_SETS` ``["default"]``; rerun
this script after changing the plant and update it.
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from scenarios.runner import RunConfig, run
from systems.boom.controllers import PSettings
from control.boom_p import PGains

CANDIDATES_V_PER_M = (25.0, 50.0, 100.0, 200.0, 300.0, 400.0, 600.0, 800.0, 1000.0, 1200.0, 1500.0, 2000.0, 3000.0)


def evaluate(kp: float, *, seed: int = 0) -> dict:
    """Measurement-1 metrics of the P controller with gain ``kp`` (V/m)."""
    try:
        settings = PSettings(PGains(kp_v_per_m=kp), name=f"kp={kp:g}")
        result = run(RunConfig("measurement1", controller="p", seed=seed, write=False, record=False,
                               settings=settings))
    except FloatingPointError:
        return {"kp_v_per_m": kp, "stable": False, "cost_deg": math.inf}
    m = result.metrics
    t, xdot = result.series["t"], result.series["xdot"]
    tail = t >= t[-1] - 2.0
    moving = float(np.sqrt(np.mean(xdot[tail] ** 2)))
    settling = moving < 1e-2
    stable = bool(m["finite"] and settling and abs(m["final_boom_angle_error_deg"]) < 0.1
                  and m["x_max_m"] < 0.3 and m["x_min_m"] > -1e-3)
    return {
        "kp_v_per_m": kp,
        "stable": stable,
        "cost_deg": m["boom_angle_rms_error_deg"] if stable else math.inf,
        "boom_angle_rms_error_deg": m["boom_angle_rms_error_deg"],
        "residual_tip_vibration_p2p_mm": m["residual_tip_vibration_p2p_mm"],
        "tail_piston_speed_rms_m_s": moving,
        "valve_saturation_fraction": m["valve_saturation_fraction"],
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m scenarios.tune_p", description=__doc__.split("\n")[0])
    parser.add_argument("--candidates", type=float, nargs="+", default=list(CANDIDATES_V_PER_M))
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    rows = [evaluate(kp) for kp in args.candidates]
    best = min((r for r in rows if r["stable"]), key=lambda r: (r["cost_deg"], r["kp_v_per_m"]), default=None)
    if args.json:
        print(json.dumps({"candidates": rows, "selected_kp_v_per_m": best and best["kp_v_per_m"]}, indent=2))
    else:
        print(f"{'K_p (V/m)':>10} {'stable':>7} {'RMS err (°)':>12} {'tip p-p (mm)':>13} {'sat':>6}")
        for r in rows:
            print(f"{r['kp_v_per_m']:>10g} {str(r['stable']):>7} {r['boom_angle_rms_error_deg']:>12.4f} "
                  f"{r['residual_tip_vibration_p2p_mm']:>13.2f} {r['valve_saturation_fraction']:>6.3f}")
        print(f"selected K_p = {best['kp_v_per_m'] if best else None} V/m")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
