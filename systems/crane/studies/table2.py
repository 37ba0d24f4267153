"""Seed 001 Table II over seeds and estimates, and the gain margins of a_f and c_f (issue 25).

``python -m systems.crane.studies.table2 [--seeds 0 1 2 3] [--estimate eq15 sliding stick_hold]`` prints, per
seed, estimate (eq. 15; eq. 15 minus the sliding friction model, ``estimate_friction``; the stick-hold
estimate) and f_max, the max |f_ref − f| per phase against the estimate and against the true
force beside the paper, the X error, the worst 0.1-s valve window above 30 Hz, the true force at
9 s and the piston-force tracking RMS per phase.  ``--margins`` prints the a_f and c_f multipliers
instead (seed 0, f_max −8 kN); ``--set NAME=VALUE ...`` changes controller settings (the filter and
stick-hold comparisons quoted in the docstrings: e.g. ``--set accel_filter_s=0.01 cylinder.f_dot_filter_s=0.01``).
A margins run limit-cycles when its worst 0.1-s valve window above 30 Hz
exceeds 0.05 V or its valve RMS above 10 Hz exceeds 0.1 V.  Runs go two at a time.
"""

from __future__ import annotations

import argparse
import dataclasses
import warnings
from concurrent.futures import ProcessPoolExecutor

PAPER_TABLE2 = {-2000.0: (400.0, 178.0, 237.0), -4000.0: (454.0, 214.0, 352.0), -8000.0: (585.0, 331.0, 697.0)}
PHASES = ("down_ramp", "constrained_motion", "up_ramp")
#: Limit-cycle thresholds of the margins study (V).
WINDOW_LIMIT_V, RMS10_LIMIT_V = 0.05, 0.1


def with_overrides(settings, overrides: dict):
    """``settings`` with dotted-name overrides, e.g. ``{"cylinder.f_dot_filter_s": 0.02}`` (floats)."""
    for name, value in overrides.items():
        head, _, rest = name.partition(".")
        if not hasattr(settings, head):
            raise ValueError(f"no setting {head!r} in {type(settings).__name__} (from {name!r})")
        value = with_overrides(getattr(settings, head), {rest: value}) if rest else value
        settings = dataclasses.replace(settings, **{head: value})
    return settings


def run_case(case: tuple) -> dict:
    """One crane-constrained-motion run: (seed, estimate, f_max, a_f multiplier, c_f multiplier[, overrides])
    → metrics."""
    from scenarios.runner import RunConfig, run
    from systems.crane.controllers import default_settings

    seed, estimate, f_max, ka, kc = case[:5]
    settings = with_overrides(default_settings("vdc"), case[5] if len(case) > 5 else {})
    settings = dataclasses.replace(settings, a_f=settings.a_f * ka, c_f_per_s=settings.c_f_per_s * kc)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = run(RunConfig("crane-constrained-motion", write=False, record=False, seed=seed, settings=settings,
                          options={"f_max_n": f_max, "estimate": "eq15" if estimate == "sliding" else estimate,
                                   "estimate_friction": estimate == "sliding"})).metrics
    return {"seed": seed, "estimate": estimate, "f_max_n": f_max, "a_f_x": ka, "c_f_x": kc, **m}


def run_free_case(case: tuple) -> dict:
    """One crane-free-motion run: (seed, estimate[, overrides]) → metrics (the estimate's RMS with no contact)."""
    from scenarios.runner import RunConfig, run
    from systems.crane.controllers import default_settings

    seed, estimate = case[:2]
    settings = with_overrides(default_settings("vdc"), case[2] if len(case) > 2 else {})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = run(RunConfig("crane-free-motion", write=False, record=False, seed=seed, settings=settings,
                          options={"estimate": "eq15" if estimate == "sliding" else estimate})).metrics
    return {"seed": seed, "estimate": estimate, **m}


def run_cases(cases: list, workers: int = 2, fn=None) -> list[dict]:
    with ProcessPoolExecutor(max_workers=workers) as ex:
        return list(ex.map(run_case if fn is None else fn, cases))


def limit_cycles(r: dict) -> bool:
    return r["valve_worst_window_rms_above_30hz_v"] > WINDOW_LIMIT_V or r["valve_rms_above_10hz_v"] > RMS10_LIMIT_V


def table2_markdown(seeds=(0, 1, 2, 3), estimates=("eq15", "sliding", "stick_hold"), overrides=None) -> str:
    cases = [(s, e, f, 1.0, 1.0, dict(overrides or {})) for e in estimates for s in seeds for f in PAPER_TABLE2]
    rows = run_cases(cases)
    lines = ["| estimate | seed | f_max | est.: down / CM / up (N) | true: down / CM / up (N) | paper (N) | cells ≤ paper "
             "est. / true CM | X err (mm) | worst 0.1-s window > 30 Hz (V) | f_true at 9 s (N) | "
             "f_cr − f_c RMS 1 / 2, down / CM / up (kN) |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        paper = PAPER_TABLE2[r["f_max_n"]]
        est = [r[f"max_force_error_est_{p}_n"] for p in PHASES]
        tru = [r[f"max_force_error_true_{p}_n"] for p in PHASES]
        n_est = sum(e <= p for e, p in zip(est, paper))
        trk = " / ".join(f"{r[f'piston_force_error_{p}_rms_n_1'] / 1e3:.2f}, {r[f'piston_force_error_{p}_rms_n_2'] / 1e3:.2f}"
                         for p in PHASES)
        lines.append(f"| {r['estimate']} | {r['seed']} | {r['f_max_n']:.0f} | {' / '.join(f'{v:.0f}' for v in est)} | "
                     f"{' / '.join(f'{v:.0f}' for v in tru)} | {' / '.join(f'{v:.0f}' for v in paper)} | "
                     f"{n_est} of 3 / {'yes' if tru[1] <= paper[1] else 'no'} | {r['max_x_error_mm']:.2f} | "
                     f"{r['valve_worst_window_rms_above_30hz_v']:.3f} | {r['final_force_true_n']:.0f} | {trk} |")
    lines.append("")
    free = run_cases([(s, e, dict(overrides or {})) for e in estimates if e != "sliding" for s in seeds],
                     fn=run_free_case)
    lines += summary_lines(rows, free)
    return "\n".join(lines)


def summary_lines(rows: list[dict], free: list[dict] = ()) -> list[str]:
    """Per estimate: how many of the 9 cells per seed are at or below the paper, the ranges over the seeds
    (and the free-motion estimate RMS over the seeds of ``free``, crane-free-motion runs)."""
    out = []
    for est in dict.fromkeys(r["estimate"] for r in rows):
        rs = [r for r in rows if r["estimate"] == est]
        per_seed = {}
        for r in rs:
            paper = PAPER_TABLE2[r["f_max_n"]]
            per_seed[r["seed"]] = per_seed.get(r["seed"], 0) + sum(
                r[f"max_force_error_est_{p}_n"] <= v for p, v in zip(PHASES, paper))
        cm = "; ".join(
            f"{f:.0f} N: est. {min(r['max_force_error_est_constrained_motion_n'] for r in rs if r['f_max_n'] == f):.0f}-"
            f"{max(r['max_force_error_est_constrained_motion_n'] for r in rs if r['f_max_n'] == f):.0f}, true "
            f"{min(r['max_force_error_true_constrained_motion_n'] for r in rs if r['f_max_n'] == f):.0f}-"
            f"{max(r['max_force_error_true_constrained_motion_n'] for r in rs if r['f_max_n'] == f):.0f} "
            f"(paper {PAPER_TABLE2[f][1]:.0f})" for f in PAPER_TABLE2)
        f9 = [abs(r["final_force_true_n"]) for r in rs]
        out.append(f"* `{est}`: cells at or below the paper against the estimate, per seed: "
                   f"{', '.join(f'{n} of 9' for n in per_seed.values())}; constrained motion (N) {cm}; "
                   f"max X error {max(r['max_x_error_mm'] for r in rs):.2f} mm; worst valve window "
                   f"{max(r['valve_worst_window_rms_above_30hz_v'] for r in rs):.3f} V; |f_true| at 9 s "
                   f"{min(f9):.1f}-{max(f9):.1f} N ({sum(v < 50.0 for v in f9)} of {len(f9)} runs below 50 N)"
                   + ("" if not (fr := [r["free_estimate_rms_n"] for r in free if r["estimate"] == est]) else
                      f"; free motion (crane-free-motion, no contact): estimate {min(fr):.0f}-{max(fr):.0f} N RMS")
                   + ".")
    return out


def margins_markdown(multipliers=(1.0, 1.5, 2.0, 3.0), estimate: str = "stick_hold") -> str:
    """a_f and c_f multipliers at seed 0, f_max −8 kN, with ``estimate`` (default: the scenarios' default)."""
    cases = [(0, estimate, -8000.0, k, 1.0) for k in multipliers] + [(0, estimate, -8000.0, 1.0, k)
                                                                       for k in multipliers[1:]]
    rows = run_cases(cases)
    lines = ["| a_f × | c_f × | worst 0.1-s window > 30 Hz (V) | valve RMS > 10 Hz (V) | limit cycle | "
             "est. CM max error (N) |", "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['a_f_x']:g} | {r['c_f_x']:g} | {r['valve_worst_window_rms_above_30hz_v']:.3f} | "
                     f"{r['valve_rms_above_10hz_v']:.3f} | {'yes' if limit_cycles(r) else 'no'} | "
                     f"{r['max_force_error_est_constrained_motion_n']:.0f} |")
    free_a = [r["a_f_x"] for r in rows if r["c_f_x"] == 1.0 and not limit_cycles(r)]
    free_c = [r["c_f_x"] for r in rows if r["a_f_x"] == 1.0 and not limit_cycles(r)]
    lines.append("")
    lines.append(f"Largest multiplier free of limit cycles (of those run; criterion: worst window > "
                 f"{WINDOW_LIMIT_V} V or RMS > 10 Hz > {RMS10_LIMIT_V} V): a_f × {max(free_a) if free_a else 'none'}, "
                 f"c_f × {max(free_c) if free_c else 'none'}.")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    ap.add_argument("--estimate", nargs="+", default=["eq15", "sliding", "stick_hold"],
                    choices=["eq15", "sliding", "stick_hold"])
    ap.add_argument("--margins", action="store_true")
    ap.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE",
                    help="controller settings to change (floats or names), e.g. accel_filter_s=0.01 "
                         "cylinder.f_dot_filter_s=0.01 stick_hold.time_constant_s=0.03")
    a = ap.parse_args(argv)
    overrides = {}
    for item in a.set:
        name, eq, value = item.partition("=")
        if not eq:
            ap.error(f"--set takes NAME=VALUE, got {item!r}")
        try:
            overrides[name] = float(value)
        except ValueError:
            overrides[name] = value  # a named choice, e.g. stick_direction=force
    print(margins_markdown() if a.margins else table2_markdown(tuple(a.seeds), tuple(a.estimate), overrides))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
