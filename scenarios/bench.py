"""``python -m scenarios bench [--json | --markdown] [--repeat N]``: how fast the simulation loop runs.

Runs a fixed scenario (measurement 2, VDC, recording on: 41 s simulated)
once with per-component timers and reports ``sim_seconds``,
``wall_seconds`` (setup + loop + writing the CSV, metrics and recording),
``real_time_factor`` and a breakdown in seconds: the loop's ``physics``
(``mj_step1``/``mj_step2``), ``hydraulics``, ``controller``, ``sensors``
and ``logging`` (``loop_overhead`` is the rest of the loop); ``setup`` (tuning + compiling the plant, observer design;
timed on a second build, since the first one in a process also imports
and initialises the libraries, about 0.4 s more);
``csv`` (the CSV and metrics files) and ``recording`` (writing the Rerun
recording, every body animated at every control sample); and
``bare_mj_step``, the time plain ``mj_step`` takes for the same number of
physics steps on the same model (the floor any loop could reach).  The
parts add up to ``wall_seconds``.
Single-threaded; the seconds depend on the machine (and on whatever else
it is doing).

``ratios_to_bare_mj_step`` divides every part (and ``loop``, ``total`` =
``wall_seconds``) by ``bare_mj_step_s`` measured in the same process: the
ratios take out the machine's overall speed, which the seconds carry.  ``per_call_us`` gives the
costs per physics step or per control sample.

``--repeat N`` runs it N times and reports for every part the minimum over
the runs (the usual estimate of a cost while other processes interfere;
the parts then add up to about ``wall_seconds``, the minimum total).

``--markdown`` runs the scenario with each controller of its system
(``--repeat`` 3 unless given) and prints the README's speed table: the
breakdown of the selected (first) controller with the ratio to bare
``mj_step``, seconds and µs per call, and a total row for every other
controller.
"""

from __future__ import annotations

import gc
import tempfile
import time
from pathlib import Path

import mujoco

from scenarios.output import dumps_json, write_csv, write_json
from scenarios.loop import Simulation
from scenarios.registry import SCENARIOS
from scenarios.runner import RunConfig, run_metrics, write_run_recording

def _bench_once(scenario: str, controller: str, record: bool) -> dict:
    """One timed run: (seconds per part, loop, wall, bare mj_step, counts)."""
    config = RunConfig(scenario, controller=controller, write=False, record=record)
    table = config.system.signals
    SCENARIOS[scenario].setup(config)  # untimed: the first build in a process also imports the libraries
    gc.collect()  # the previous run's garbage is not this one's cost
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
    physics = profile.get("physics", profile["plant"])
    actuators = profile.get("hydraulics", 0.0)
    # Everything else in the loop (including the plant's glue between its two timers), so that
    # the parts add up to the wall time.
    loop_other = t_loop - (physics + actuators + profile["controller"] + profile["sensors"] + profile["logging"])
    breakdown = {
        "setup": t_setup,
        "physics": physics,
        "hydraulics": actuators,
        "controller": profile["controller"],
        "sensors": profile["sensors"],
        "logging": profile["logging"],
        "loop_overhead": loop_other,
        "csv": t_csv,
        "recording": t_rec,
    }
    return {
        "breakdown": breakdown,
        "loop": t_loop,
        "wall": t_setup + t_loop + t_csv + t_rec,
        "bare": t_bare,
        "sim_seconds": float(series["t"][-1] - series["t"][0]),
        "n_steps": n_steps,
        "n_samples": len(series["t"]),
    }


def bench(scenario: str = "measurement2", controller: str = "vdc", *, record: bool = True, repeat: int = 1) -> dict:
    """Time ``scenario`` with ``controller``; with ``repeat`` > 1 every time is the minimum over
    that many runs (the usual estimate of a cost under interference from other processes)."""
    if repeat < 1:
        raise ValueError(f"repeat must be >= 1, got {repeat!r}")
    runs = [_bench_once(scenario, controller, record) for _ in range(repeat)]
    first = runs[0]
    breakdown = {key: min(r["breakdown"][key] for r in runs) for key in first["breakdown"]}
    t_loop, wall, t_bare = (min(r[k] for r in runs) for k in ("loop", "wall", "bare"))
    n_steps, n_samples, sim_seconds = first["n_steps"], first["n_samples"], first["sim_seconds"]
    ratios = {key: value / t_bare for key, value in breakdown.items()}
    ratios["loop"] = t_loop / t_bare
    ratios["total"] = wall / t_bare
    return {
        "scenario": scenario,
        "controller": controller,
        "record": record,
        "repeat": repeat,
        "sim_seconds": sim_seconds,
        "wall_seconds": wall,
        "loop_seconds": t_loop,
        "real_time_factor": sim_seconds / wall,
        "loop_real_time_factor": sim_seconds / t_loop,
        "physics_steps": n_steps,
        "control_steps": n_samples,
        "breakdown_s": breakdown,
        "bare_mj_step_s": t_bare,
        "ratios_to_bare_mj_step": ratios,
        "per_call_us": {
            "mj_step_bare": 1e6 * t_bare / n_steps,
            "physics_step": 1e6 * breakdown["physics"] / n_steps,
            "hydraulics_step": 1e6 * breakdown["hydraulics"] / n_steps,
            "controller_step": 1e6 * breakdown["controller"] / n_samples,
            "sensor_sample": 1e6 * breakdown["sensors"] / n_samples,
            "recording_sample": 1e6 * breakdown["recording"] / n_samples,
        },
    }


#: Markdown rows: (breakdown key, label, per-call key, per-call unit).
_ROWS = (
    ("setup", "setup (tune + compile the plant, observer design)", None, ""),
    ("physics", "physics (`mj_step1`/`mj_step2`)", "physics_step", "step"),
    ("hydraulics", "hydraulics", "hydraulics_step", "step"),
    ("controller", "controller", "controller_step", "sample"),
    ("sensors", "sensors", "sensor_sample", "sample"),
    ("logging", "logging", None, ""),
    ("loop_overhead", "loop overhead", None, ""),
    ("csv", "CSV + metrics", None, ""),
    ("recording", "recording", "recording_sample", "sample"),
)


def markdown(results: list[dict]) -> str:
    """The README's speed table: the first result's breakdown, a total row per further result."""
    main = results[0]
    ratio = main["ratios_to_bare_mj_step"]
    per = main["per_call_us"]
    steps, samples = (f"{main[k]:,}".replace(",", " ") for k in ("physics_steps", "control_steps"))
    others = "".join(f"; `{r['controller']}` for its total row" for r in results[1:])
    runs = f"the minimum of {main['repeat']} runs" if main.get("repeat", 1) > 1 else "one run"
    lines = [
        f"`{main['scenario']}` with `{main['controller']}`{others}, recording {'on' if main['record'] else 'off'}: "
        f"{main['sim_seconds']:.0f} s simulated = {steps} physics steps and {samples} control samples, one process, "
        f"each time {runs}. Ratio: the part's time over bare `mj_step` for the same steps on the same model in the "
        "same process, which takes out the machine's speed; the seconds and µs are this machine's.",
        "",
        "| part | ratio to bare `mj_step` | seconds | µs per call |",
        "|---|---|---|---|",
    ]
    for key, label, call, unit in _ROWS:
        if key == "recording" and not main["record"]:
            continue
        cost = f"{per[call]:.1f} / {unit}" if call else "–"
        lines.append(f"| {label} | {ratio[key]:.2f} | {main['breakdown_s'][key]:.2f} | {cost} |")
    lines.append(f"| bare `mj_step` (same steps) | 1 | {main['bare_mj_step_s']:.2f} | "
                 f"{per['mj_step_bare']:.1f} / step |")
    lines.append(f"| **total, {main['controller']}** | **{ratio['total']:.2f}** | **{main['wall_seconds']:.2f}** | "
                 f"{main['real_time_factor']:.1f}× real time |")
    for other in results[1:]:
        lines.append(f"| **total, {other['controller']}** | **{other['ratios_to_bare_mj_step']['total']:.2f}** | "
                     f"**{other['wall_seconds']:.2f}** | {other['real_time_factor']:.1f}× real time |")
    return "\n".join(lines)


def parse_markdown_ratios(text: str) -> dict[str, float]:
    """The ratio column of a table printed by :func:`markdown`: row label → ratio."""
    out: dict[str, float] = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 4 or cells[0] in ("part", "---") or not cells[1]:
            continue
        try:
            out[cells[0].replace("**", "")] = float(cells[1].replace("**", ""))
        except ValueError:
            continue
    return out


#: Runs per controller behind the README's table (each time the minimum over them).
MARKDOWN_REPEAT = 3


def _positive_int(text: str) -> int:
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text}")
    return value


def main(argv: list[str] | None = None) -> int:
    from scenarios.cli import Parser
    from scenarios.registry import system_of

    parser = Parser(prog="python -m scenarios bench", description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default="measurement2", choices=sorted(SCENARIOS))
    parser.add_argument("--controller", default=None, help="a controller of the scenario's system (default: its first)")
    parser.add_argument("--no-record", action="store_true")
    parser.add_argument("--repeat", type=_positive_int, default=None,
                        help="runs per controller, each time the minimum over them (default 1; 3 with --markdown)")
    out_format = parser.add_mutually_exclusive_group()
    out_format.add_argument("--json", action="store_true")
    out_format.add_argument("--markdown", action="store_true",
                            help="the README's speed table (runs every controller of the system)")
    args = parser.parse_args(argv)
    controllers = system_of(args.scenario).controllers
    controller = args.controller if args.controller is not None else controllers[0]
    if controller not in controllers:
        parser.error(f"--controller must be one of {', '.join(controllers)} for {args.scenario}, got {controller!r}")
    record = not args.no_record
    if args.markdown:
        order = [controller] + [c for c in controllers if c != controller]
        if not SCENARIOS[args.scenario].closed_loop:
            order = [controller]
        repeat = MARKDOWN_REPEAT if args.repeat is None else args.repeat
        print(markdown([bench(args.scenario, c, record=record, repeat=repeat) for c in order]))
        return 0
    result = bench(args.scenario, controller, record=record, repeat=args.repeat or 1)
    if args.json:
        print(dumps_json(result))
    else:
        print(f"{result['scenario']} ({result['controller']}, recording {'on' if result['record'] else 'off'}): "
              f"{result['sim_seconds']:.1f} s simulated in {result['wall_seconds']:.2f} s "
              f"= {result['real_time_factor']:.1f}× real time")
        ratios = result["ratios_to_bare_mj_step"]
        for key, value in result["breakdown_s"].items():
            print(f"  {key:<14} {value:8.3f} s  {ratios[key]:6.2f} × bare mj_step")
        print(f"  {'bare mj_step':<14} {result['bare_mj_step_s']:8.3f} s  (same {result['physics_steps']} steps)")
        print(f"  {'total':<14} {result['wall_seconds']:8.3f} s  {ratios['total']:6.2f} × bare mj_step")
        for key, value in result["per_call_us"].items():
            print(f"  {key:<18} {value:8.2f} µs")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
