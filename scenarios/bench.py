"""``python -m scenarios bench [--json]``: how fast the simulation loop runs.

Runs a fixed scenario (measurement 2, VDC, recording on: 41 s simulated)
once with per-component timers and reports ``sim_seconds``,
``wall_seconds`` (setup + loop + writing the CSV, metrics and recording),
``real_time_factor`` and a breakdown in seconds: the loop's ``physics``
(``mj_step1``/``mj_step2``), ``hydraulics``, ``controller``, ``sensors``
and ``logging``; ``setup`` (tuning + compiling the plant, observer design);
``csv`` and ``recording`` (writing the files); and ``bare_mj_step``, the
time plain ``mj_step`` takes for the same number of physics steps on the
same model (the floor any loop could reach).  Single-threaded; the numbers
depend on the machine (and on whatever else it is doing).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import mujoco

from scenarios.output import dumps_json, write_csv, write_json
from scenarios.loop import Simulation
from scenarios.registry import SCENARIOS
from scenarios.runner import RunConfig, run_metrics, write_run_recording


def bench(scenario: str = "measurement2", controller: str = "vdc", *, record: bool = True) -> dict:
    config = RunConfig(scenario, controller=controller, write=False, record=record)
    table = config.system.signals
    t_start = time.perf_counter()
    setup = SCENARIOS[scenario].setup(config)
    simulation = Simulation(setup.plant, setup.sensors, setup.controller)
    t_setup = time.perf_counter() - t_start
    enable = getattr(setup.plant, "enable_profiling", None)
    if callable(enable):
        enable()
    profile: dict = {}
    qpos0 = setup.plant.data.qpos.copy()
    t0 = time.perf_counter()
    log = simulation.run(setup.duration_s, log_poses=record, profile=profile)
    t_loop = time.perf_counter() - t0
    series = table.series_from_log(log)
    sim_seconds = float(series["t"][-1] - series["t"][0])
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        t0 = time.perf_counter()
        write_csv(out / "timeseries.csv", table.csv_columns(series), series)
        write_json(out / "metrics.json", run_metrics(config, setup, log, series))
        t_csv = time.perf_counter() - t0
        t_rec = 0.0
        if record:
            t0 = time.perf_counter()
            write_run_recording(out / "recording.rrd", config, setup, log, series)
            t_rec = time.perf_counter() - t0
    n_steps = (len(series["t"]) - 1) * simulation.n_substeps
    model = setup.plant.model
    data = mujoco.MjData(model)
    data.qpos[:] = qpos0
    data.ctrl[:] = 5400.0
    t0 = time.perf_counter()
    for _ in range(n_steps):
        mujoco.mj_step(model, data)
    t_bare = time.perf_counter() - t0
    wall = t_setup + t_loop + t_csv + t_rec
    loop_other = t_loop - sum(profile[k] for k in ("sensors", "controller", "plant", "logging"))
    physics = profile.get("physics", profile["plant"])
    actuators = profile.get("hydraulics", 0.0)
    return {
        "scenario": scenario,
        "controller": controller,
        "record": record,
        "sim_seconds": sim_seconds,
        "wall_seconds": wall,
        "real_time_factor": sim_seconds / wall,
        "loop_real_time_factor": sim_seconds / t_loop,
        "physics_steps": n_steps,
        "control_steps": len(series["t"]),
        "breakdown_s": {
            "setup": t_setup,
            "physics": physics,
            "hydraulics": actuators,
            "controller": profile["controller"],
            "sensors": profile["sensors"],
            "logging": profile["logging"],
            "loop_overhead": loop_other,
            "csv": t_csv,
            "recording": t_rec,
        },
        "bare_mj_step_s": t_bare,
        "per_call_us": {
            "mj_step_bare": 1e6 * t_bare / n_steps,
            "physics_step": 1e6 * physics / n_steps,
            "hydraulics_step": 1e6 * actuators / n_steps,
            "controller_step": 1e6 * profile["controller"] / len(series["t"]),
            "sensor_sample": 1e6 * profile["sensors"] / len(series["t"]),
        },
    }


def main(argv: list[str] | None = None) -> int:
    from scenarios.cli import Parser
    from scenarios.registry import system_of

    parser = Parser(prog="python -m scenarios bench", description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default="measurement2", choices=sorted(SCENARIOS))
    parser.add_argument("--controller", default=None, help="a controller of the scenario's system (default: its first)")
    parser.add_argument("--no-record", action="store_true")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    controllers = system_of(args.scenario).controllers
    controller = args.controller if args.controller is not None else controllers[0]
    if controller not in controllers:
        parser.error(f"--controller must be one of {', '.join(controllers)} for {args.scenario}, got {controller!r}")
    result = bench(args.scenario, controller, record=not args.no_record)
    if args.json:
        print(dumps_json(result))
    else:
        print(f"{result['scenario']} ({result['controller']}, recording {'on' if result['record'] else 'off'}): "
              f"{result['sim_seconds']:.1f} s simulated in {result['wall_seconds']:.2f} s "
              f"= {result['real_time_factor']:.1f}× real time")
        for key, value in result["breakdown_s"].items():
            print(f"  {key:<14} {value:8.3f} s")
        print(f"  {'bare mj_step':<14} {result['bare_mj_step_s']:8.3f} s  (same {result['physics_steps']} steps)")
        for key, value in result["per_call_us"].items():
            print(f"  {key:<18} {value:8.2f} µs")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
