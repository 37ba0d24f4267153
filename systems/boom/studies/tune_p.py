"""Reproducible choice of the baseline P gain: ``python -m systems.boom.studies.tune_p``.

The P baseline is ``u = K_p (x_d - x)`` (:mod:`systems.boom.controllers.p`, thesis
Sec. 7, Fig. 7.4).  The thesis gives no K_p; this module is the procedure
that chooses it, and :data:`systems.boom.controllers.p.PGains` ``kp_v_per_m`` is what it
selects (rerun it after changing the plant and update the default).

Procedure
---------
Every candidate K_p of :data:`CANDIDATES_V_PER_M` is

1. **run in closed loop** (:func:`evaluate_run`) on every closed-loop
   scenario of the boom, :data:`SCENARIOS` (measurement 1-4 and payload),
   with seeds 0, 1 and 2, and checked at rest (:class:`Criterion`): over the
   last 5 s before the sine starts (measurement 1: the last 5 s of the run)
   the valve voltage RMS is ≤ 0.1 V and the piston speed RMS ≤ 5 mm/s; the
   run is finite and the piston stays inside [-1 mm, 300 mm] throughout;
2. **linearised while the piston slides** (:func:`linear_check`): the closed
   loop (plant, hydraulics, spool, one control period of the sampled P law,
   ideal encoder) by central differences
   (:func:`scenarios.linearize.transition_jacobian`) about the static
   equilibrium at every angle of :data:`LINEAR_ANGLES_DEG` (rest angle to
   50°, the configurations the paths pass through), with the 60 kg and the
   90 kg (payload) tip load; friction in the sliding regime: the viscous
   1800 N s/m of Table 6.3 acts, the Coulomb level only shifts the
   equilibrium and the presliding (stiction) spring is not engaged.  The
   loop must have no oscillatory pole with a damping ratio ≤ 0 and no real
   pole ≥ 0 (apart from the neutral ones |λ| < 0.1 s⁻¹: the pressure level
   of the zero-lapped valve at null).

A candidate is **admissible** if every run passes (1) and the linearisation
passes (2).  Among the admissible candidates the **objective** is the
RMS boom-angle error on the measurement-1 path (worst seed); the smallest
wins, ties to the smaller gain (:func:`systems.boom.controllers.p.select_kp`).

Why step 2 (the rest check alone admits gains that limit-cycle in the second
mode whenever the piston slides; measured):
docs/boom.md (studies/tune_p.py, "Why step 2").

The P controller reads only the encoder, which has no noise, so the seeds
(IMU and transducer noise, which the passive observer sees) do not change
its runs; they are run because the criterion says every seed.

Usage::

    python -m systems.boom.studies.tune_p                 # table + selected K_p (run time:
    docs/boom.md)
    python -m systems.boom.studies.tune_p --workers 2     # candidates' runs in 2 processes
    python -m systems.boom.studies.tune_p --json          # machine-readable (no NaN: null)
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass

import numpy as np

from systems.boom.controllers.p import PGains, select_kp

#: Every closed-loop scenario of the boom.
SCENARIOS = ("measurement1", "measurement2", "measurement3", "measurement4", "payload")
SEEDS = (0, 1, 2)
#: The objective's scenario: the measurement-1 path the VDC is compared on.
OBJECTIVE_SCENARIO = "measurement1"
CANDIDATES_V_PER_M = (50.0, 100.0, 150.0, 175.0, 200.0, 250.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0, 1000.0)
#: Start of the added sine of measurements 2-4 and payload when the run's
#: options do not say (s), :class:`systems.boom.scenarios.PathSpec`.
SINE_START_S = 30.0
#: Boom angles of the linearisation (deg): the rest angle (22.68°) to the 50° target.
LINEAR_ANGLES_DEG = (None, 30.0, 35.0, 40.0, 45.0, 50.0)
#: Plant tip loads of the linearisation (kg): the model's (None: 60 kg) and the payload scenario's.
LINEAR_TIP_MASSES_KG = (None, 90.0)
#: Eigenvalues below this magnitude are neutral (s⁻¹), see the module docstring.
NEUTRAL_POLE_1_S = 0.1
#: Filtered piston speed x̃ of eq. 5.127 set for the sliding linearisation (m/s):
#: the presliding weight 𝓛 = 1/(1 + (δ₁ x̃)³) is then 8e-6.
SLIDING_SPEED_M_S = 0.1


@dataclass(frozen=True)
class Criterion:
    """The rest check of every run (module docstring, step 1)."""

    window_s: float = 5.0
    valve_rms_limit_v: float = 0.1
    piston_speed_rms_limit_m_s: float = 5e-3
    x_min_m: float = -1e-3
    x_max_m: float = 0.3


CRITERION = Criterion()


def _rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(a)))) if len(a) else math.nan


def _sine_start_s(options) -> float:
    start = getattr(options, "sine_start_s", None)
    return SINE_START_S if start is None else float(start)


def quiet_window(scenario: str, t_end_s: float, sine_start_s: float = SINE_START_S,
                 criterion: Criterion = CRITERION) -> tuple[float, float]:
    """``[a, b)`` of the rest check: the last ``window_s`` before the sine starts, or of the run."""
    end = t_end_s if scenario == "measurement1" else min(t_end_s, sine_start_s)
    return end - criterion.window_s, end


def evaluate_run(kp: float, scenario: str, seed: int = 0, *, duration_s: float | None = None,
                 criterion: Criterion = CRITERION) -> dict:
    """One closed-loop run of the P baseline with gain ``kp`` (V/m) and its rest check.

    Returns a JSON-ready dict: ``valve_rms_v`` and ``piston_speed_rms_m_s``
    over :func:`quiet_window`, ``finite``, ``in_stroke``, ``at_rest`` (all
    of step 1) and the run's tracking metrics.  A diverged run
    (``FloatingPointError``) is returned as not finite.  ``duration_s``
    shortens the run (the window moves with it on measurement 1).
    """
    from scenarios.runner import RunConfig, run
    from systems.boom.controllers import PSettings

    row: dict = {"kp_v_per_m": float(kp), "scenario": scenario, "seed": int(seed)}
    config = RunConfig(scenario, controller="p", seed=seed, write=False, record=False, duration_s=duration_s,
                       settings=PSettings(PGains(kp_v_per_m=float(kp)), name=f"kp={float(kp):g}"))
    try:
        result = run(config)
    except FloatingPointError as exc:
        row.update(finite=False, in_stroke=False, at_rest=False, diverged=str(exc))
        return row
    m, s = result.metrics, result.series
    t = s["t"]
    a, b = quiet_window(scenario, float(t[-1]), _sine_start_s(config.options), criterion)
    w = (t >= a - 1e-9) & (t < b - 1e-9)
    valve, speed = _rms(s["u"][w]), _rms(s["xdot"][w])
    finite = bool(m["finite"])
    in_stroke = bool(m["x_min_m"] >= criterion.x_min_m and m["x_max_m"] <= criterion.x_max_m)
    row.update(
        finite=finite, in_stroke=in_stroke, window_s=[a, b], valve_rms_v=valve, piston_speed_rms_m_s=speed,
        at_rest=bool(finite and in_stroke and valve <= criterion.valve_rms_limit_v
                     and speed <= criterion.piston_speed_rms_limit_m_s),
        boom_angle_rms_error_deg=m["boom_angle_rms_error_deg"],
        boom_angle_max_error_deg=m["boom_angle_max_error_deg"],
        final_boom_angle_error_deg=m["final_boom_angle_error_deg"],
        residual_tip_vibration_p2p_mm=m["residual_tip_vibration_p2p_mm"],
        valve_saturation_fraction=m["valve_saturation_fraction"],
        x_min_m=m["x_min_m"], x_max_m=m["x_max_m"],
    )
    return row


# -- step 2: the sliding linearisation -----------------------------------------


def _built_plant(tip_mass_kg: float | None):
    import dataclasses

    from systems.boom.model import PlantConfig, build_plant

    pc = PlantConfig()
    if tip_mass_kg is not None:
        boom = pc.boom.with_tip_mass(tip_mass_kg)
        pc = dataclasses.replace(pc, boom=boom)
    return build_plant(pc)


def sliding_eigenvalues(kp: float, theta_deg: float | None = None, *, tip_mass_kg: float | None = None,
                        built=None) -> np.ndarray:
    """Continuous-time eigenvalues (1/s) of the P loop linearised at ``theta_deg`` while sliding.

    The plant is held statically at the boom angle (``None``: the rest
    angle) with the rod side at p_s/2; friction in the sliding regime (the
    viscous term only, module docstring); ideal encoder, no noise.  One
    control period of the sampled loop is differentiated
    (:func:`scenarios.linearize.transition_jacobian`), λ = ln μ / T.
    """
    import hydraulics
    from systems.boom.controllers.p import PController
    from hydraulics.params import FrictionParams
    from systems.boom.params import ClosedChainGeometry
    from systems.boom.params.constants import SAMPLE_TIME_S
    from scenarios.linearize import continuous_eigen, transition_jacobian
    from scenarios.loop import substeps
    from systems.boom.plant import BoomPlant
    from systems.boom.scenarios import held_state
    from systems.boom.sensors import EncoderParams, SensorParams, SensorSuite
    from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics
    from vdc.trajectory import CubicPath, Trajectory

    built = built if built is not None else _built_plant(tip_mass_kg)
    sliding = FrictionParams(k_cp_n=0.0, k_cn_n=0.0, k_fp_n=0.0, k_fn_n=0.0)
    hyd = hydraulics.HydraulicsParams(cylinder=built.config.cylinder, friction=sliding)
    geometry = ClosedChainGeometry()
    kin = ClosedChainKinematics(geometry, hyd.cylinder)
    theta = geometry.rest_angle_rad if theta_deg is None else math.radians(theta_deg)
    data, p_a, p_b = held_state(built, hyd, kin.state(theta).x)
    actuator = hydraulics.HydraulicActuator(hyd, p_a_pa=p_a, p_b_pa=p_b)
    actuator.reset(p_a_pa=p_a, p_b_pa=p_b, xdot_filtered_m_s=SLIDING_SPEED_M_S)
    plant = BoomPlant(built, actuator, data)
    plant.start()
    rng = np.random.default_rng(0)
    sensors = SensorSuite(plant, SensorParams(encoder=EncoderParams(resolution_deg=1e-9), noise_scale=0.0), rng,
                          hydraulics.PressureTransducers(hyd.transducer, rng=rng, noise_scale=0.0))
    th = float(data.joint("boom_pivot").qpos[0])
    controller = PController(geometry, float(kp), Trajectory(CubicPath(th, th, 0.0, 1.0)), cylinder=hyd.cylinder)
    n_sub = substeps(SAMPLE_TIME_S, built.model.opt.timestep)
    jac = transition_jacobian(plant, SAMPLE_TIME_S, n_sub, sensors=sensors, controller=controller)
    return continuous_eigen(jac, SAMPLE_TIME_S).eigenvalues


def _least_damped(lam: np.ndarray) -> tuple[float, float, float]:
    """(min ζ of the oscillatory poles, its frequency in Hz, max real pole) without the neutral poles."""
    lam = lam[np.abs(lam) > NEUTRAL_POLE_1_S]
    osc = lam[lam.imag > 1e-6]
    real = lam[np.abs(lam.imag) <= 1e-6].real
    zeta = -osc.real / np.abs(osc)
    i = int(np.argmin(zeta))
    return float(zeta[i]), float(osc[i].imag / (2 * math.pi)), float(real.max()) if len(real) else -math.inf


def linear_check(kp: float, *, angles_deg: Sequence = LINEAR_ANGLES_DEG,
                 tip_masses_kg: Sequence = LINEAR_TIP_MASSES_KG) -> dict:
    """Step 2 of the procedure for gain ``kp`` (V/m): the least-damped pole over the configurations.

    Returns ``stable``, ``min_damping_ratio`` with its ``mode_hz``, angle and
    tip load, ``max_real_pole_1_s``, and the least damping ratio of the
    first (< 5 Hz) and second (5-40 Hz) bending modes separately.
    """
    worst = {"min_damping_ratio": math.inf}
    first = second = math.inf
    max_real = -math.inf
    for mass in tip_masses_kg:
        built = _built_plant(mass)
        for angle in angles_deg:
            lam = sliding_eigenvalues(kp, angle, built=built)
            zeta, f, real = _least_damped(lam)
            max_real = max(max_real, real)
            osc = lam[(lam.imag > 1e-6) & (np.abs(lam) > NEUTRAL_POLE_1_S)]
            z_all = -osc.real / np.abs(osc)
            f_all = osc.imag / (2 * math.pi)
            first = min(first, float(np.min(z_all[f_all < 5.0], initial=math.inf)))
            second = min(second, float(np.min(z_all[(f_all >= 5.0) & (f_all < 40.0)], initial=math.inf)))
            if zeta < worst["min_damping_ratio"]:
                worst = {"min_damping_ratio": zeta, "mode_hz": f, "theta_deg": angle,
                         "tip_mass_kg": 60.0 if mass is None else mass}
    worst.update(first_mode_min_damping_ratio=first, second_mode_min_damping_ratio=second,
                 max_real_pole_1_s=max_real)
    worst["stable"] = bool(worst["min_damping_ratio"] > 0.0 and max_real < 0.0)
    return worst


# -- candidates ----------------------------------------------------------------


def _run_task(task: tuple) -> dict:
    kp, scenario, seed, duration_s = task
    return evaluate_run(kp, scenario, seed, duration_s=duration_s)


def _linear_task(kp: float) -> dict:
    return linear_check(kp)


def summarize(kp: float, runs: list[dict], linear: dict | None) -> dict:
    """One candidate's row from its runs: per scenario the worst seed, admissibility, objective."""
    per: dict = {}
    for r in runs:
        sc = per.setdefault(r["scenario"], {"valve_rms_v": -math.inf, "piston_speed_rms_m_s": -math.inf,
                                            "at_rest": True, "seeds": []})
        sc["seeds"].append(r["seed"])
        sc["at_rest"] = sc["at_rest"] and r["at_rest"]
        for key in ("valve_rms_v", "piston_speed_rms_m_s"):
            v = r.get(key, math.inf)
            sc[key] = max(sc[key], v if v == v else math.inf)
    at_rest = bool(runs) and all(r["at_rest"] for r in runs)
    obj = [r for r in runs if r["scenario"] == OBJECTIVE_SCENARIO and r.get("finite")]
    worst_obj = max(obj, key=lambda r: r["boom_angle_rms_error_deg"], default=None)
    linear_ok = True if linear is None else bool(linear["stable"])
    row = {
        "kp_v_per_m": float(kp),
        "at_rest": at_rest,
        "linear_stable": linear_ok if linear is not None else None,
        "admissible": bool(at_rest and linear_ok),
        "objective_deg": worst_obj["boom_angle_rms_error_deg"] if worst_obj else math.inf,
        "measurement1": ({k: worst_obj[k] for k in ("boom_angle_rms_error_deg", "boom_angle_max_error_deg",
                                                     "final_boom_angle_error_deg",
                                                     "residual_tip_vibration_p2p_mm", "valve_saturation_fraction")}
                         if worst_obj else None),
        "scenarios": per,
        "linear": linear,
        "runs": runs,
    }
    return row


def evaluate_candidates(candidates: Iterable[float], *, scenarios: Sequence[str] = SCENARIOS,
                        seeds: Sequence[int] = SEEDS, workers: int = 1, durations_s: dict | None = None,
                        linear: bool = True) -> list[dict]:
    """Steps 1 and 2 for every candidate: one :func:`summarize` row per candidate, in order.

    ``workers`` > 1 spreads the runs (candidate × scenario × seed) and the
    linearisations over that many processes
    (:class:`concurrent.futures.ProcessPoolExecutor`); 1 runs them here.
    ``durations_s`` maps a scenario to a shortened duration (s).  With
    ``linear=False`` step 2 is skipped (``linear_stable`` is ``None``).
    """
    cands = [float(k) for k in candidates]
    durations_s = durations_s or {}
    tasks = [(k, sc, int(sd), durations_s.get(sc)) for k in cands for sc in scenarios for sd in seeds]
    if workers <= 1:
        runs = [_run_task(task) for task in tasks]
        lins = [_linear_task(k) for k in cands] if linear else [None] * len(cands)
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            lin_futures = [pool.submit(_linear_task, k) for k in cands] if linear else []
            runs = list(pool.map(_run_task, tasks))
            lins = [f.result() for f in lin_futures] if linear else [None] * len(cands)
    return [summarize(k, [r for r in runs if r["kp_v_per_m"] == k], lin) for k, lin in zip(cands, lins)]


def select(rows: Sequence[dict], *, require_linear: bool = True) -> float | None:
    """The selected K_p (V/m) of a candidate table, ``None`` if no candidate is admissible.

    Admissible: ``at_rest`` (and ``linear_stable`` unless ``require_linear``
    is false); the smallest ``objective_deg`` wins, ties to the smaller gain
    (:func:`systems.boom.controllers.p.select_kp` on the table).
    """
    cost = {}
    for r in rows:
        ok = r["at_rest"] and (r["linear_stable"] is not False or not require_linear)
        if require_linear and r["linear_stable"] is None:
            ok = False
        cost[float(r["kp_v_per_m"])] = r["objective_deg"] if ok else math.inf
    try:
        return select_kp(cost.__getitem__, list(cost))
    except ValueError:
        return None


def _json_safe(obj):
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return _json_safe(obj.item())
    return obj


def report(rows: Sequence[dict]) -> dict:
    """The JSON document of ``--json`` (finite numbers or ``null``)."""
    return _json_safe({
        "criterion": asdict(CRITERION),
        "scenarios": list(SCENARIOS),
        "objective": f"max over seeds of boom_angle_rms_error_deg on {OBJECTIVE_SCENARIO}",
        "shipped_default_kp_v_per_m": PGains().kp_v_per_m,
        "selected_kp_v_per_m": select(rows),
        "selected_at_rest_only_kp_v_per_m": select(rows, require_linear=False),
        "candidates": list(rows),
    })


def _fmt(v: float, spec: str) -> str:
    return format(v, spec) if isinstance(v, (int, float)) and math.isfinite(v) else "-"


def table(rows: Sequence[dict]) -> str:
    """The printed table: per candidate, per scenario the worst seed's valve RMS (V) / piston speed RMS (mm/s)."""
    names = {"measurement1": "m1", "measurement2": "m2", "measurement3": "m3", "measurement4": "m4",
             "payload": "payload"}
    scs = [s for s in SCENARIOS if any(s in r["scenarios"] for r in rows)]
    head = f"{'K_p V/m':>8} " + " ".join(f"{names.get(s, s) + ' u/xdot':>15}" for s in scs)
    head += f" {'rest':>5} {'zeta1':>8} {'zeta2':>8} {'lin':>5} {'adm':>5} {'m1 RMS°':>8} {'tip mm':>7}"
    lines = [head]
    for r in rows:
        cells = []
        for s in scs:
            sc = r["scenarios"].get(s)
            cells.append(f"{_fmt(sc['valve_rms_v'], '.3f'):>7}/{_fmt(1e3 * sc['piston_speed_rms_m_s'], '.2f'):<7}"
                         if sc else f"{'':>15}")
        lin = r["linear"] or {}
        m1 = r["measurement1"] or {}
        lines.append(
            f"{r['kp_v_per_m']:>8g} " + " ".join(cells)
            + f" {str(r['at_rest'])[0]:>5} {_fmt(lin.get('first_mode_min_damping_ratio', math.nan), '+.4f'):>8}"
            + f" {_fmt(lin.get('second_mode_min_damping_ratio', math.nan), '+.4f'):>8}"
            + f" {'-' if r['linear_stable'] is None else str(r['linear_stable'])[0]:>5} {str(r['admissible'])[0]:>5}"
            + f" {_fmt(r['objective_deg'], '.4f'):>8} {_fmt(m1.get('residual_tip_vibration_p2p_mm', math.nan), '.2f'):>7}"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m systems.boom.studies.tune_p", description=__doc__.split("\n")[0])
    parser.add_argument("--candidates", type=float, nargs="+", default=list(CANDIDATES_V_PER_M),
                        help="K_p candidates (V/m)")
    parser.add_argument("--workers", type=int, default=1, help="processes for the runs (default 1)")
    parser.add_argument("--json", action="store_true", help="print the table as JSON (no NaN/Infinity: null)")
    args = parser.parse_args(argv)
    if args.workers < 1:
        parser.error("--workers must be >= 1")
    if any(not (math.isfinite(k) and k >= 0.0) for k in args.candidates):
        parser.error("candidates must be finite gains >= 0 V/m")
    start = time.perf_counter()
    rows = evaluate_candidates(args.candidates, workers=args.workers)
    doc = report(rows)
    doc["wall_s"] = time.perf_counter() - start
    if args.json:
        print(json.dumps(doc, indent=2, allow_nan=False))
        return 0
    print(table(rows))
    print("u/xdot: worst seed's valve voltage RMS (V) / piston speed RMS (mm/s) in the rest window; "
          "zeta1/zeta2: least damping ratio of the first/second mode, sliding linearisation")
    print(f"selected (rest check only): K_p = {doc['selected_at_rest_only_kp_v_per_m']} V/m")
    print(f"selected K_p = {doc['selected_kp_v_per_m']} V/m (shipped default {doc['shipped_default_kp_v_per_m']:g} V/m)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
