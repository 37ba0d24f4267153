"""The adaptation issue's grid: tip estimate and adapted mass at 30-120 kg, measurements 1 and 2, seeds 0-4.

``python -m systems.boom.studies.adaptation_grid [--loads 30,60,90,120] [--scenarios measurement1,measurement2]
[--seeds 0,1,2,3,4] [--jobs 2]`` runs the adaptive VDC (controller always starting from 60 kg) on every
combination and prints one row per run with the issue's two measures beside their targets:

* ``tip estimate`` = RMS of observer − true tip arc over the last 5 s (target ≤ 5 mm);
* ``mass`` = the adapted m̂_L at the end of the run against the plant's load (target within 3 %).

The runs are independent, so ``--jobs`` spreads them over processes; each run is
deterministic for its seed, so the grid does not depend on ``--jobs``.
"""

from __future__ import annotations

import argparse
import warnings

__all__ = ["TIP_TARGET_MM", "MASS_TARGET_PCT", "grid_case", "run_grid", "grid_table"]

TIP_TARGET_MM = 5.0
"""The issue's tip-estimate target (mm RMS over the last 5 s)."""
MASS_TARGET_PCT = 3.0
"""The issue's adapted-mass target (% of the plant's load)."""


def grid_case(case: tuple[str, float, int]) -> dict:
    """One adaptive run: ``(scenario, plant load kg, seed)`` → the grid's row."""
    from scenarios.runner import RunConfig, run
    from systems.boom.controllers import default_settings

    scenario, load_kg, seed = case
    if load_kg <= 0.0:
        raise ValueError(f"tip load must be positive, got {load_kg!r} kg")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = run(RunConfig(scenario, controller="vdc", settings=default_settings("vdc", adapt=True), write=False,
                          record=False, plant={"tip_mass_kg": float(load_kg)}, seed=int(seed))).metrics
    mass = m["tip_mass_estimate_kg"]
    return {"scenario": scenario, "load_kg": float(load_kg), "seed": int(seed),
            "tip_est_mm": m["tip_estimate_rms_error_last5_mm"],
            "mass_kg": mass, "mass_err_pct": 100.0 * (mass - load_kg) / load_kg,
            "observer_mass_kg": m.get("observer_tip_mass_kg"),
            "residual_mm": m["residual_tip_vibration_p2p_mm"],
            "valve_sat": m["valve_saturation_fraction"]}


def run_grid(scenarios=("measurement1", "measurement2"), loads_kg=(30.0, 60.0, 90.0, 120.0),
             seeds=(0, 1, 2, 3, 4), *, jobs: int = 1) -> list[dict]:
    """Every ``scenario × load × seed`` of :func:`grid_case`, in that order."""
    cases = [(s, float(m), int(k)) for s in scenarios for m in loads_kg for k in seeds]
    if jobs <= 1:
        return [grid_case(c) for c in cases]
    import multiprocessing

    with multiprocessing.get_context("spawn").Pool(jobs) as pool:
        return pool.map(grid_case, cases, chunksize=1)


def _ok(r: dict) -> bool:
    return r["tip_est_mm"] <= TIP_TARGET_MM and abs(r["mass_err_pct"]) <= MASS_TARGET_PCT


def grid_table(rows: list[dict]) -> str:
    """Markdown of :func:`run_grid` with a pass column and a summary line."""
    out = ["| path | load (kg) | seed | tip estimate RMS, last 5 s (mm) | m̂_L end (kg) | mass err (%) "
           "| observer mass (kg) | residual tip vib. p-p (mm) | valve sat. | meets both |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        obs = "–" if r["observer_mass_kg"] is None else f"{r['observer_mass_kg']:.1f}"
        out.append(f"| {r['scenario']} | {r['load_kg']:g} | {r['seed']} | {r['tip_est_mm']:.2f} | {r['mass_kg']:.2f} "
                   f"| {r['mass_err_pct']:+.2f} | {obs} | {r['residual_mm']:.2f} | {r['valve_sat']:.3f} "
                   f"| {'yes' if _ok(r) else 'NO'} |")
    n_ok = sum(_ok(r) for r in rows)
    worst_tip = max(r["tip_est_mm"] for r in rows)
    worst_mass = max(abs(r["mass_err_pct"]) for r in rows)
    out.append("")
    out.append(f"{n_ok}/{len(rows)} runs meet both targets; worst tip estimate {worst_tip:.2f} mm, "
               f"worst mass error {worst_mass:.2f} %")
    return "\n".join(out)


def _floats(text: str) -> list[float]:
    return [float(v) for v in text.split(",") if v]


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenarios", default="measurement1,measurement2")
    p.add_argument("--loads", default="30,60,90,120", help="plant tip loads (kg)")
    p.add_argument("--seeds", default="0,1,2,3,4")
    p.add_argument("--jobs", type=int, default=1)
    a = p.parse_args(argv)
    rows = run_grid(tuple(s for s in a.scenarios.split(",") if s), tuple(_floats(a.loads)),
                    tuple(int(v) for v in _floats(a.seeds)), jobs=a.jobs)
    print(grid_table(rows))


if __name__ == "__main__":
    main()
