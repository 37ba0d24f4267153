"""Reproducible tuning of the VDC's tracking parameters: ``python -m systems.boom.studies.tune_tracking``.

The tip-loop gains (k_mB, λ_f, the root-force corner) are chosen by the grid
of :mod:`systems.boom.studies.tune_vdc`; this command tunes what the tracking issue
added on top of them, with a library optimiser
(:func:`scipy.optimize.differential_evolution`, candidates evaluated in
parallel worker processes, a fixed seed):

=====================  ==============================  ===================
parameter              field of :class:`systems.boom.controllers.vdc.gains.VDCGains`  search range
=====================  ==============================  ===================
force-error gain       ``k_fp`` (log10)                1e-9 .. 5e-8 m² s⁻¹ N⁻¹
reference damping      ``tip_reference_zeta``          0.005 .. 0.3
integral gain          ``k_ix``                        0 .. 60 1/s²
position gain          ``lambda_x``                    4 .. 20 1/s
=====================  ==============================  ===================

The scenario set (every run with the shipped scenario options: the septic
path with the first-mode feed-forward, the governor on; the sines start at
6 s after a 3 s path instead of at 30 s after a 10 s one, which changes
nothing in the sine window but costs a third of the time):

* ``m1``: measurement 1 (seed 0);
* ``m1_90kg``: measurement 1 with a 90 kg plant tip load (the controller
  keeps its 60 kg model);
* ``m2``, ``m3``, ``m4``: measurements 2-4 (1, 3, 10 Hz; 2° requested,
  governed);
* ``payload``: measurement 2 with the 90 kg load.

Objective (minimised): the sum of hinge penalties, each the measured value
over its target minus one where it exceeds it, squared, plus a small
tie-breaker on the tracking errors themselves:

* m1: tip error on the path (RMS) ≤ 5 mm, residual tip vibration (p-p 2-4 s
  after the path) ≤ 0.3 mm, angle RMS error in the hold ≤ 0.01°, no valve
  saturation;
* m2, m3: amplitude ratio against the governed amplitude within ±10 % (1 Hz)
  / ±20 % (3 Hz), lag ≤ 10° / 30°, saturation ≤ 5 % of the sine window; m4:
  ratio ±20 %, saturation ≤ 10 %;
* the 90 kg cases (m1_90kg, payload) are robustness checks: the controller's
  60 kg model cannot follow the heavier tip (its static sag, and on the 1 Hz
  sine its first mode moved onto the sine frequency, are for parameter
  adaptation), so they count only by residual vibration ≤ 0.6 mm, hold
  ≤ 0.01° and no saturation (m1_90kg), and saturation ≤ 20 % of the sine
  window (payload);
* every run: finite, in the stroke, no chatter (u above 8 Hz ≤ 0.05 V RMS in
  the hold window).

``--quick`` evaluates only the shipped :data:`systems.boom.controllers.vdc.gains.TUNED_GAINS`
(the table of its metrics; run time: docs/boom.md (studies/tune_tracking.py, "Run time of
--quick")).  The result printed by the full run is
what :data:`systems.boom.controllers.vdc.gains.TUNED_GAINS` ships (rounded to two significant
digits); ``tests/systems/boom/vdc/test_vdc_tracking.py`` checks the shipped set against
the targets.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
import warnings

import numpy as np

from systems.boom.controllers.vdc import gains as vg

#: label -> (scenario, options, plant options)
SCENARIOS: dict[str, tuple[str, dict, dict]] = {
    "m1": ("measurement1", {}, {}),
    "m1_90kg": ("measurement1", {}, {"tip_mass_kg": 90.0}),
    "m2": ("measurement2", {"transition_s": 3.0, "sine_start_s": 6.0}, {}),
    "m3": ("measurement3", {"transition_s": 3.0, "sine_start_s": 6.0}, {}),
    "m4": ("measurement4", {"transition_s": 3.0, "sine_start_s": 6.0}, {}),
    "payload": ("payload", {"transition_s": 3.0, "sine_start_s": 6.0}, {}),
}
#: label -> (ratio tolerance, lag limit deg, saturation limit)
SINE_TARGETS = {"m2": (0.10, 10.0, 0.05), "m3": (0.20, 30.0, 0.05), "m4": (0.20, None, 0.10)}
TIP_RMS_LIMIT_MM = 5.0
RESIDUAL_LIMIT_MM = 0.3
HOLD_LIMIT_DEG = 0.01
HF_LIMIT_V = 0.05

#: (field, low, high, log10?)
PARAMETERS = (("k_fp", 1e-9, 5e-8, True), ("tip_reference_zeta", 0.005, 0.3, False),
              ("k_ix", 0.0, 60.0, False), ("lambda_x", 4.0, 20.0, False))


def gains_of(x) -> vg.VDCGains:
    """The candidate gain set of the parameter vector ``x`` (see :data:`PARAMETERS`)."""
    changes = {}
    for (name, _, _, log), v in zip(PARAMETERS, x):
        changes[name] = float(10.0 ** v if log else v)
    return vg.TUNED_GAINS.with_(**changes)


def vector_of(g: vg.VDCGains) -> list[float]:
    return [math.log10(getattr(g, n)) if log else float(getattr(g, n)) for n, _, _, log in PARAMETERS]


def evaluate(g: vg.VDCGains, label: str, *, seed: int = 0) -> dict:
    """The tracking metrics (:func:`systems.boom.metrics.tracking_quality`) of one run."""
    from scenarios.runner import RunConfig, run
    from systems.boom.controllers import VDCSettings

    scenario, options, plant = SCENARIOS[label]
    settings = VDCSettings(g, vg.CONDITIONING_SETS["regularised"], "candidate")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            result = run(RunConfig(scenario, controller="vdc", settings=settings, seed=seed, write=False,
                                   record=False, options=dict(options), plant=dict(plant)))
    except (FloatingPointError, ValueError) as exc:
        return {"finite": False, "error": repr(exc)}
    return dict(result.metrics)


def _hinge(value: float, limit: float) -> float:
    if not math.isfinite(value):
        return 100.0
    return max(0.0, value / limit - 1.0) ** 2


def penalty(label: str, m: dict) -> float:
    """The objective's share of scenario ``label`` (module docstring)."""
    if not m.get("finite", False) or not (m["x_min_m"] >= -1e-3 and m["x_max_m"] <= 0.3):
        return 1e3
    p = _hinge(m.get("hold_hf_rms_v", 0.0), HF_LIMIT_V)
    if label == "m1_90kg":
        return p + _hinge(m["residual_tip_vibration_p2p_mm"], 2 * RESIDUAL_LIMIT_MM) + _hinge(
            m["hold_boom_angle_rms_error_deg"], HOLD_LIMIT_DEG) + 10.0 * m["valve_saturation_fraction"]
    if label == "payload":
        return p + _hinge(m["sine_saturation_fraction"], 0.2)
    if label.startswith("m1"):
        p += _hinge(m["tip_rms_error_mm"], TIP_RMS_LIMIT_MM) + _hinge(m["residual_tip_vibration_p2p_mm"],
                                                                      RESIDUAL_LIMIT_MM)
        p += _hinge(m["hold_boom_angle_rms_error_deg"], HOLD_LIMIT_DEG) + 10.0 * m["valve_saturation_fraction"]
        p += 0.01 * (m["tip_rms_error_mm"] / TIP_RMS_LIMIT_MM + m["hold_boom_angle_rms_error_deg"] / HOLD_LIMIT_DEG)
        return p
    tol, lag, sat = SINE_TARGETS[label]
    ratio = m["sine_amplitude_ratio_gov"]
    p += _hinge(abs(ratio - 1.0), tol) + _hinge(m["sine_saturation_fraction"], sat)
    if lag is not None:
        p += _hinge(abs(m["sine_lag_gov_deg"]), lag)
    p += 0.01 * abs(ratio - 1.0) / tol
    return p


def objective(x, labels=tuple(SCENARIOS)) -> float:
    g = gains_of(x)
    return float(sum(penalty(lab, evaluate(g, lab)) for lab in labels))


def table(g: vg.VDCGains, jobs: int = 1) -> dict[str, dict]:
    labels = list(SCENARIOS)
    if jobs > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(jobs) as ex:
            results = list(ex.map(evaluate, [g] * len(labels), labels))
    else:
        results = [evaluate(g, lab) for lab in labels]
    return dict(zip(labels, results))


def _print_table(res: dict[str, dict]) -> None:
    for lab, m in res.items():
        if not m.get("finite", False):
            print(f"{lab:8s} failed: {m.get('error')}")
            continue
        if lab.startswith("m1"):
            print(f"{lab:8s} tip RMS {m['tip_rms_error_mm']:6.2f} mm  residual {m['residual_tip_vibration_p2p_mm']:5.3f}"
                  f" mm  hold {m['hold_boom_angle_rms_error_deg']:7.4f}°  sat {m['valve_saturation_fraction']:.3f}"
                  f"  penalty {penalty(lab, m):.3g}")
        else:
            print(f"{lab:8s} gov {m['sine_amplitude_gov_deg']:5.2f}° ratio(gov) {m['sine_amplitude_ratio_gov']:5.3f}"
                  f" lag(gov) {m['sine_lag_gov_deg']:6.1f}°  ratio(req) {m['sine_amplitude_ratio']:5.3f}"
                  f"  sat {m['sine_saturation_fraction']:.3f}  penalty {penalty(lab, m):.3g}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m systems.boom.studies.tune_tracking", description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="evaluate the shipped TUNED_GAINS only")
    parser.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--maxiter", type=int, default=4)
    parser.add_argument("--popsize", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    if args.quick:
        res = table(vg.TUNED_GAINS, args.workers)
        if args.json:
            print(json.dumps(res, indent=1, default=float))
        else:
            _print_table(res)
        print(f"({time.perf_counter() - start:.0f} s)", file=sys.stderr)
        return 0
    from scipy.optimize import differential_evolution

    bounds = [(math.log10(lo), math.log10(hi)) if log else (lo, hi) for _, lo, hi, log in PARAMETERS]
    x0 = np.clip(vector_of(vg.TUNED_GAINS), [b[0] for b in bounds], [b[1] for b in bounds])
    if args.workers > 1:
        from multiprocessing import get_context

        pool = get_context("fork").Pool(args.workers)
        workers = pool.map
    else:
        pool, workers = None, 1
    try:
        res = differential_evolution(objective, bounds, x0=x0, seed=args.seed, maxiter=args.maxiter,
                                     popsize=args.popsize, polish=False, tol=1e-3, workers=workers,
                                     updating="deferred", disp=not args.json)
    finally:
        if pool is not None:
            pool.close()
    best = gains_of(res.x)
    rounded = {n: float(f"{getattr(best, n):.2g}") for n, *_ in PARAMETERS}
    out = {"objective": float(res.fun), "evaluations": int(res.nfev), "selected": rounded,
           "shipped": {n: getattr(vg.TUNED_GAINS, n) for n, *_ in PARAMETERS}}
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        print(f"objective {res.fun:.4g} after {res.nfev} evaluations")
        print("selected (2 significant digits): " + ", ".join(f"{k}={v:g}" for k, v in rounded.items()))
        print("shipped  systems.boom.controllers.vdc.gains.TUNED_GAINS:  " + ", ".join(f"{k}={v:g}" for k, v in out["shipped"].items()))
        _print_table(table(vg.TUNED_GAINS.with_(**rounded), args.workers))
    print(f"({time.perf_counter() - start:.0f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
