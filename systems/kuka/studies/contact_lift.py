"""What a "lifted" sample is, and whose it is: the controller's or the contact model's (issue 23).

A sample counts as lifted (``metrics.lost_contact_samples``) when, after all three
balls have touched, some ball's ``mj_contactForce`` normal force is exactly 0 for
that 2.5 ms control sample.  For every such sample :func:`lifts` reports the
ball, the total force, the other two balls' forces and the *gap*: the signed
distance ball ↔ plate (``mujoco.mj_geomDistance``) at the logged true joint
angles, i.e. whether the ball really left the plate and by how much.

:func:`tipping_margin_n_m` is the moment that unloads a ball of the three on the
62.5 mm circle (the total force times the distance from the circle's centre to
the line through the other two balls, r/2), and :func:`count_torque_step_n_m` the
joint torque that one encoder count puts through the joint gain k_J (the drive's
velocity estimate differences the encoder over 2.5 ms and low-passes it at 50 Hz:
a count is a step of 2π/(4096 |N|)/2.5 ms times the filter's first-sample gain).

The study runs the cases that decide whose the lifts are (``python -m
systems.kuka.studies.contact_lift [--json PATH] [--only TEXT]``, 13 runs of 32-38 s,
about 3 min on 2 cores):

* ``before``: the gains and the Fig. 2 profile of the previous sessions
  (k_J = 300, 800, 200, 100, 100, 60; the Coulomb sign from the required rate
  alone; the ramp down to 15 N), at the default contact (solref 1 ms, the
  0.5 ms step), at half the step (solref 0.5 ms) and with a five times softer
  contact time constant (solref 5 ms, still critically damped): if the lifts
  were a soft-contact transient they would follow the contact's time constant;
* ``now``: the defaults.

Measured numbers: ``docs/kuka.md`` (section "Contact: lifted samples").
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

__all__ = ["lifts", "force_scatter", "tipping_margin_n_m", "count_torque_step_n_m", "BEFORE", "CASES", "run_case", "main"]

#: The settings and Fig. 2 profile of the previous sessions (the baseline of issue 23's measurement).
BEFORE = {"joint_gain": (300.0, 800.0, 200.0, 100.0, 100.0, 60.0), "coulomb_desired_velocity_rad_s": 0.0}
BEFORE_FIG2 = {"ramp_to_n": 15.0}

#: (label, scenario, settings changes, scenario options, plant options, contact solref or None)
CASES = (
    ("before", "kuka-force-regulation", BEFORE, BEFORE_FIG2, None, None),
    ("before", "kuka-hybrid", BEFORE, None, None, None),
    ("before, step 0.25 ms (solref 0.5 ms)", "kuka-force-regulation", BEFORE, BEFORE_FIG2,
     {"timestep_s": 0.00025}, None),
    ("before, step 0.25 ms (solref 0.5 ms)", "kuka-hybrid", BEFORE, None, {"timestep_s": 0.00025}, None),
    ("before, solref 5 ms", "kuka-force-regulation", BEFORE, BEFORE_FIG2, None, (0.005, 1.0)),
    ("before, solref 5 ms", "kuka-hybrid", BEFORE, None, None, (0.005, 1.0)),
    ("before, ramp to 20 N", "kuka-force-regulation", BEFORE, None, None, None),
    ("before, wrist k_J halved", "kuka-hybrid", {**BEFORE, "joint_gain": (300.0, 800.0, 200.0, 50.0, 50.0, 30.0)},
     None, None, None),
    ("Coulomb fix alone (k_J as before)", "kuka-hybrid", {"joint_gain": BEFORE["joint_gain"]}, None, None, None),
    ("now", "kuka-force-regulation", {}, None, None, None),
    ("now", "kuka-hybrid", {}, None, None, None),
    ("now", "kuka-inclined", {}, None, None, None),
    ("now, solref 5 ms", "kuka-hybrid", {}, None, None, (0.005, 1.0)),
)


def tipping_margin_n_m(total_force_n: float, ball_circle_radius_m: float) -> float:
    """The moment (N m) about the line through two balls that unloads the third: F · r / 2."""
    return float(total_force_n) * float(ball_circle_radius_m) / 2.0


def count_torque_step_n_m(joint_gain_n_m_s_rad: float, gear_ratio: float, *, counts_per_rev: int = 4096,
                          period_s: float = 0.0025, filter_hz: float = 50.0) -> float:
    """The joint torque (N m) one encoder count puts through ``k_J`` in the first sample after it.

    The count is 2π / (counts |N|) rad of the link; differenced over ``period_s`` and passed
    through the drive's first-order filter (its step gain in one sample ``1 − exp(−2π f T)``).
    """
    count_rad = 2.0 * math.pi / (counts_per_rev * abs(gear_ratio))
    return float(joint_gain_n_m_s_rad * count_rad / period_s * (1.0 - math.exp(-2.0 * math.pi * filter_hz * period_s)))


def lifts(series: dict, params) -> list[dict]:
    """Every lifted sample after the all-touch: time, ball, total and ball forces, gap (m, > 0: off the plate)."""
    import mujoco

    from systems.kuka.model import build_model

    model = build_model(params)
    data = mujoco.MjData(model)
    t = np.asarray(series["t"], dtype=float)
    fn = np.stack([np.asarray(series[f"fn_ball{k}"], dtype=float) for k in (1, 2, 3)], axis=1)
    on = np.nonzero(fn.min(axis=1) > 0.0)[0]
    if not len(on):
        return []
    plate = model.geom("plate").id
    balls = [model.geom(f"ball{k}").id for k in (1, 2, 3)]
    out = []
    for i in np.nonzero(fn[on[0]:].min(axis=1) <= 0.0)[0] + on[0]:
        data.qpos[:] = [series[f"q{k}"][i] for k in range(1, 7)]
        mujoco.mj_kinematics(model, data)
        for b in np.nonzero(fn[i] <= 0.0)[0]:
            gap = mujoco.mj_geomDistance(model, data, balls[b], plate, 0.01, None)
            out.append({"t_s": float(t[i]), "ball": int(b + 1), "gap_m": float(gap),
                        "total_n": float(series["f_z_true"][i]), "ref_n": float(series["f_z_ref"][i]),
                        "forces_before_n": fn[i - 1].tolist(), "forces_n": fn[i].tolist()})
    return out


def force_scatter(series: dict, window_s=(20.0, 27.0), *, block_s: float = 0.25) -> dict:
    """The force error F_true − F_ref over ``window_s`` split into its slow part and the sample scatter (N).

    ``block_min_n``/``block_max_n``: the extreme means over ``block_s`` blocks (the slow wander);
    ``scatter_std_n``/``scatter_max_n``: the error minus its 0.25 s running mean (the sample-to-sample part).
    """
    t = np.asarray(series["t"], dtype=float)
    e = np.asarray(series["f_z_true"], dtype=float) - np.asarray(series["f_z_ref"], dtype=float)
    lo, hi = window_s
    blocks = [e[(t >= a) & (t < a + block_s)].mean() for a in np.arange(lo, hi - 1e-9, block_s)]
    n = max(1, int(round(block_s / float(t[1] - t[0]))))
    resid = e - np.convolve(e, np.ones(n) / n, mode="same")
    w = (t >= lo) & (t <= hi)
    return {"block_min_n": float(min(blocks)), "block_max_n": float(max(blocks)),
            "scatter_std_n": float(resid[w].std()), "scatter_max_n": float(np.abs(resid[w]).max()),
            "max_abs_error_n": float(np.abs(e[w]).max())}


def run_case(scenario: str, changes: dict, options, plant, solref, *, seed: int = 0) -> dict:
    """One run: its metrics and :func:`lifts` (the contact's ``solref`` replaced on every geom if given)."""
    import systems.kuka.plant as kuka_plant
    from scenarios.runner import RunConfig, run
    from systems.kuka.controllers.vdc import GAIN_SETS

    gains = {"kuka-force-regulation": "fig2", "kuka-inclined": "fig5"}.get(scenario, "fig3")
    build = kuka_plant.build_model
    if solref is not None:
        def patched(*a, **k):
            m = build(*a, **k)
            m.geom_solref[:] = solref
            return m
        kuka_plant.build_model = patched
    try:
        r = run(RunConfig(scenario, write=False, record=False, settings=GAIN_SETS[gains].replace(**changes),
                          options=options, plant=plant, seed=seed))
    finally:
        kuka_plant.build_model = build
    from systems.kuka.params import KukaParams
    from systems.kuka.scenarios import _place_plate, working_pose

    o = r.config.options
    base = KukaParams()
    params = _place_plate(base, working_pose(base), o.gap_m, o.tilt_deg)
    found = lifts(r.series, params)
    m = r.metrics
    keys = ("lost_contact_samples", "max_force_error_during_move_pct", "steady_force_error_n", "approach_speed_mm_s",
            "all_balls_after_first_touch_s", "overshoot_n", "max_x_error_mm", "max_y_error_mm")
    scatter = force_scatter(r.series) if scenario != "kuka-force-regulation" else None
    return {"metrics": {k: m[k] for k in keys if k in m}, "lifts": found, "force_scatter": scatter,
            "max_gap_m": max((x["gap_m"] for x in found), default=math.nan),
            "min_total_at_lift_n": min((x["total_n"] for x in found), default=math.nan)}


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="write the results here")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", help="run only the cases whose label contains this")
    ap.add_argument("--seed", type=int, default=0, help="the sensor noise's seed (default 0, the tests')")
    a = ap.parse_args(argv)
    cases = [c for c in CASES if a.only is None or a.only in c[0]]
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(a.jobs) as ex:
        futures = [ex.submit(run_case, sc, ch, op, pl, sr, seed=a.seed) for _, sc, ch, op, pl, sr in cases]
        results = [f.result() for f in futures]
    out = []
    for (label, sc, *_), res in zip(cases, results):
        m = res["metrics"]
        print(f"{label:40s} {sc:24s} lifted {m['lost_contact_samples']:5.0f}  max gap "
              f"{1e9 * res['max_gap_m']:8.2f} nm  min total at a lift {res['min_total_at_lift_n']:6.2f} N  "
              f"F error in move {m.get('max_force_error_during_move_pct', math.nan):6.2f} %")
        if res["force_scatter"]:
            fs = res["force_scatter"]
            print(f"{'':40s} {'':24s} 0.25 s means {fs['block_min_n']:+.2f} .. {fs['block_max_n']:+.2f} N, "
                  f"scatter std {fs['scatter_std_n']:.2f} N, max {fs['scatter_max_n']:.2f} N")
        out.append({"case": label, "scenario": sc, **res})
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=1)
    return {"cases": out}


if __name__ == "__main__":
    main()
