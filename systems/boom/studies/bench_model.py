"""Bare-physics benchmark of the plant: ``python -m systems.boom.studies.bench_model [--json]``.

For N in {5, 10, 20} boom hinges: the explicit stability limit of the tuned
boom springs without modal armature (2/ω_max: the largest stable step if the
highest chain modes were left alone), the step actually used (the default
0.5 ms, made stable by the modal armature), µs per ``mj_step`` of the full
plant (rest pose, cylinder force holding the boom, 2 s simulated) and the
resulting real-time factor of bare physics.  Single-threaded; numbers depend
on the machine.
"""

from __future__ import annotations

import argparse
import json
import time

import mujoco
import numpy as np

from systems.boom.model import CYLINDER_ACTUATOR, PlantConfig, build_plant
from systems.boom.model_tuning import chain_modes, linearize_chain


def bench_segments(segments: int, *, sim_seconds: float = 2.0, repeats: int = 3) -> dict:
    config = PlantConfig(segments=segments)
    plant = build_plant(config)
    tuning = plant.tuning
    lin = linearize_chain(config.beam_fe(), config.boom.section, tuning.layout)
    w, _ = chain_modes(lin.mass, np.asarray(tuning.hinges.stiffness_n_m_rad))
    model = plant.model
    steps = int(round(sim_seconds / model.opt.timestep))
    best = np.inf
    for _ in range(repeats):
        data = plant.make_data()
        data.ctrl[model.actuator(CYLINDER_ACTUATOR).id] = 5400.0
        t0 = time.perf_counter()
        for _ in range(steps):
            mujoco.mj_step(model, data)
        best = min(best, time.perf_counter() - t0)
    us = best / steps * 1e6
    return {
        "segments": segments,
        "explicit_limit_s": float(2.0 / w[-1]),
        "timestep_s": float(model.opt.timestep),
        "slowed_modes": int(tuning.slowed_modes),
        "us_per_step": float(us),
        "real_time_factor": float(model.opt.timestep / (us * 1e-6)),
        "nv": int(model.nv),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m systems.boom.studies.bench_model", description=__doc__.split("\n")[0])
    parser.add_argument("--segments", type=int, nargs="+", default=[5, 10, 20])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    rows = [bench_segments(n) for n in args.segments]
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        print(f"{'N':>4} {'explicit limit (ms)':>20} {'dt (ms)':>8} {'slowed':>7} {'µs/mj_step':>11} {'RT factor':>10}")
        for r in rows:
            print(
                f"{r['segments']:>4} {r['explicit_limit_s'] * 1e3:>20.3f} {r['timestep_s'] * 1e3:>8.2f} "
                f"{r['slowed_modes']:>7} {r['us_per_step']:>11.2f} {r['real_time_factor']:>10.1f}"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
