"""``python -m scenarios bench [--json | --markdown] [--repeat N]``: how fast the simulation loop runs.

Runs one scenario (default: the first case of the speed study of the first
system that declares one, :attr:`scenarios.system.System.bench`; ``--system
NAME`` picks another system, ``--scenario`` another scenario) twice: once
plain, for ``wall_seconds`` (setup + loop + writing the CSV, metrics and
recording) and ``loop_seconds``, and once with per-component timers (which
cost about 2.5 µs per control sample: that run's totals are
``wall_seconds_profiled``, ``loop_seconds_profiled``), and reports
``sim_seconds``, ``real_time_factor`` and a breakdown in seconds: the loop's
``physics`` (the plant's MuJoCo steps; where the plant runs its sub-steps as
one compiled kernel, its ``advance``, that kernel, actuators included, and
``actuators`` is 0: ``substeps_compiled``), ``actuators`` (the actuator
dynamics of every sub-step), ``controller``, ``sensors`` and ``logging``
(``loop_overhead`` is the rest of the loop); ``setup`` (building the plant,
sensors and controller; timed on a second build, since the first one in a
process also imports and initialises the libraries); ``csv`` (the CSV and
metrics files) and ``recording`` (writing the Rerun recording, every body
animated at every control sample); and ``bare_mj_step``, the time plain
``mj_step`` takes for the same number of physics steps on the same model
(from the initial pose, the plant's last actuation held: the floor any loop
could reach).  The parts add up to ``wall_seconds_profiled``.

The plant's parts come from its own timers: a plant with
``enable_profiling()`` and ``profile() -> dict`` reports ``physics`` and
``actuators`` per sub-step (or ``substeps``, its compiled sub-steps as one);
without them the loop's ``plant`` time is the physics.  (Renamed in issue 21:
the part, its ratio and its per-call key ``actuators_step`` were named after
the boom's hydraulics; the result's ``hydraulics`` core choice is now
``interpreted``.)

The loop is single-threaded; with a recording the CSV is written by a
second thread beside it (:func:`scenarios.runner._write_files`), and the
CSV's chunks are formatted by two.  The seconds depend on the machine
(and on whatever else it is doing).

``ratios_to_bare_mj_step`` divides every part (and ``loop``, ``total`` =
``wall_seconds``) by ``bare_mj_step_s`` measured in the same process: the
ratios take out the machine's overall speed, which the seconds carry.  ``per_call_us`` gives the
costs per physics step or per control sample.

``--repeat N`` runs it N times and reports for every part the minimum over
the runs (the usual estimate of a cost while other processes interfere;
the parts then add up to about ``wall_seconds_profiled``, the minimum total),
and for every ratio the minimum over the runs of that run's own ratio (its
part over the bare ``mj_step`` timed right after it, so that the machine's
speed, which drifts between runs, cancels within each).

``--markdown`` runs the scenario with each controller of its system
(``--repeat`` 3 unless given) and prints docs/speed.md's speed table: the
breakdown of the selected (first) controller with the ratio to bare
``mj_step``, seconds and µs per call, and a total row for every other
controller.

The suite (``--suite``; also what ``--json`` and ``--markdown`` run when
none of ``--scenario``, ``--controller``, ``--no-record``, ``--segments``,
``--plant`` is given) runs in one process: the table above, then every
case of the system's :class:`~scenarios.system.BenchSpec` (the boom's:
``systems.boom.studies.speed``; a system without one: its first closed-loop
scenario with and without the recording), its interpreted reference (the
cases of ``interpreted_cases`` again, built inside the spec's
``interpreted`` context: the plant's and the controller's compiled kernels
off), then, each in a fresh interpreter, the peak RSS of whole runs of 20 s
and 80 s simulated of the first case (:func:`memory_growth`: the growth per
simulated second is the difference over the 60 s between them), the
start-up (:func:`import_times`: ``import scenarios`` and ``python -m
scenarios list``), the system's own tables (``BenchSpec.tables``, e.g. a
kernel's first compilation) and a short whole run's compile cost
(:func:`compile_times`: every kernel compiled, then cached).
``--markdown`` prints docs/speed.md's speed table followed by the suite's
tables.
"""

from __future__ import annotations

import contextlib
import gc
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

# Nothing heavy at import (mujoco, the registry, the runner): ``python -m scenarios bench --help``
# and ``import scenarios.bench`` stay cheap; the benchmark imports them when it runs.


# ---------------------------------------------------------------- which system, which cases


def first_scenario(system) -> str:
    """The system's first closed-loop scenario, or its first scenario."""
    closed = [s.name for s in system.scenarios if s.closed_loop]
    return closed[0] if closed else system.scenarios[0].name


def bench_spec(system):
    """The system's :class:`~scenarios.system.BenchSpec`, or the default one: its first closed-loop
    scenario (:func:`first_scenario`) with its default controller, recording on and off."""
    from scenarios.system import BenchCase, BenchSpec

    if system.bench is not None:
        return system.bench()
    scenario = first_scenario(system)
    return BenchSpec(cases=(BenchCase(f"{scenario} {system.default_controller}, recording", scenario),
                            BenchCase(f"{scenario} {system.default_controller}, no recording", scenario,
                                      record=False)))


def default_system(name: str | None = None):
    """The system ``name``, or else the first (registry order) that declares a speed study, or else the first."""
    from scenarios.registry import SYSTEMS

    if name is not None:
        if name not in SYSTEMS:
            raise ValueError(f"unknown system {name!r}; known: {', '.join(SYSTEMS)}")
        return SYSTEMS[name]
    declared = [s for s in SYSTEMS.values() if s.bench is not None]
    return declared[0] if declared else next(iter(SYSTEMS.values()))


def _first_case(scenario: str | None, controller: str | None, plant: Mapping[str, Any] | None):
    """``scenario`` (default: the first case of the default system's study), its controller and plant options."""
    if scenario is None:
        case = bench_spec(default_system()).cases[0]
        scenario, controller = case.scenario, controller if controller is not None else case.controller
        plant = plant if plant is not None else case.plant
    if controller is None:
        from scenarios.registry import system_of

        controller = system_of(scenario).default_controller
    return scenario, controller, dict(plant or {})


# ---------------------------------------------------------------- one case


def _bench_once(scenario: str, controller: str, record: bool, plant: dict | None, duration_s: float | None,
                interpreted: Callable | None) -> dict:
    """One benchmark: an instrumented run for the breakdown, a plain one for the totals, bare mj_step.

    Each run as :func:`scenarios.runner.run` does it: the recording opened
    before the loop and the body poses streamed into it, then the CSV, the
    metrics and the recording's series.  The instrumented run's timers
    (about 2.5 µs per control sample) are not in ``wall``/``loop``: those
    come from the same run without them (``wall_profiled``, ``loop_profiled``
    are the instrumented run's, which its parts add up to).
    """
    import mujoco

    from scenarios.loop import Simulation
    from scenarios.registry import SCENARIOS
    from scenarios.runner import RunConfig

    config = RunConfig(scenario, controller=controller, write=False, record=record, plant=plant or None)
    # Untimed: the first build in a process also imports the libraries, and a few samples load the
    # compiled kernels from numba's cache.
    warm = SCENARIOS[scenario].setup(config)
    Simulation(warm.plant, warm.sensors, warm.controller).run(0.01)
    parts, t_setup, t_loop, t_csv, t_rec, log, setup, qpos0 = _timed_run(config, scenario, interpreted, duration_s,
                                                                         profile=True)
    n_steps = (len(log.t) - 1) * Simulation(setup.plant, setup.sensors, setup.controller).n_substeps
    model = setup.plant.model
    ctrl = setup.plant.data.ctrl.copy()  # the plant's last actuation, held

    def bare() -> float:
        data = mujoco.MjData(model)
        data.qpos[:] = qpos0
        data.ctrl[:] = ctrl
        t0 = time.perf_counter()
        for _ in range(n_steps):
            mujoco.mj_step(model, data)
        return time.perf_counter() - t0

    t_bare_before = bare()
    plain = _timed_run(config, scenario, interpreted, duration_s, profile=False)
    wall_plain = plain[1] + plain[2] + plain[3] + plain[4]
    profile = parts
    # bare mj_step between and after the two runs; the faster (the other may have been disturbed)
    t_bare = min(t_bare_before, bare())
    physics = profile.get("physics", profile["plant"])
    actuators = profile.get("actuators", 0.0)
    substeps = profile.get("substeps", 0.0)  # a plant's compiled sub-steps: actuators and physics in one kernel
    physics += substeps
    # Everything else in the loop (including the plant's glue between its two timers), so that
    # the parts add up to the wall time; the poses streamed into the recording during the loop
    # count as recording.
    t_stream = profile.get("pose_sink", 0.0)  # the poses sent into the recording during the loop
    t_rec += t_stream
    loop_other = t_loop - (physics + actuators + profile["controller"] + profile["sensors"] + profile["logging"]
                           + t_stream)
    breakdown = {
        "setup": t_setup,
        "physics": physics,
        "actuators": actuators,
        "controller": profile["controller"],
        "sensors": profile["sensors"],
        "logging": profile["logging"],
        "loop_overhead": loop_other,
        "csv": t_csv,
        "recording": t_rec,
    }
    return {
        "breakdown": breakdown,
        "loop": plain[2],
        "wall": wall_plain,
        "loop_profiled": t_loop,
        "wall_profiled": t_setup + t_loop - t_stream + t_csv + t_rec,
        "bare": t_bare,
        "sim_seconds": float(log.t[-1] - log.t[0]),
        "n_steps": n_steps,
        "n_samples": len(log.t),
        "segments": getattr(config.plant, "segments", None),
        "substeps_compiled": substeps > 0.0,
        "controller_compiled": bool(getattr(setup.controller, "compiled", False)),
    }


def _timed_run(config, scenario: str, interpreted: Callable | None, duration_s: float | None, *, profile: bool):
    """One whole run, timed: (profile parts, setup, loop, CSV + metrics, recording, log, setup, initial qpos)."""
    from scenarios.loop import Simulation
    from scenarios.output import write_csv, write_json
    from scenarios.registry import SCENARIOS
    from scenarios.runner import _output_files, _write_files, open_run_recording, run_metrics, write_run_recording

    table = config.system.signals
    record = config.record
    gc.collect()  # the previous run's garbage is not this one's cost
    t_start = time.perf_counter()
    with (interpreted() if interpreted is not None else contextlib.nullcontext()) as after_setup:
        setup = SCENARIOS[scenario].setup(config)
    if callable(after_setup):
        after_setup(setup)  # the interpreted reference: e.g. the controller's interpreted step
    simulation = Simulation(setup.plant, setup.sensors, setup.controller)
    t_setup = time.perf_counter() - t_start
    parts: dict | None = None
    if profile:
        parts = {}
        enable = getattr(setup.plant, "enable_profiling", None)
        if callable(enable):
            enable()
    qpos0 = setup.plant.data.qpos.copy()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        t_rec = 0.0
        writer = None
        if record:
            t0 = time.perf_counter()
            writer = open_run_recording(out / "recording.rrd", config, setup)
            t_rec += time.perf_counter() - t0
        t0 = time.perf_counter()
        log = simulation.run(duration_s if duration_s is not None else setup.duration_s, profile=parts,
                             pose_sink=writer.poses if writer is not None else None)
        t_loop = time.perf_counter() - t0
        if not profile:  # the files as a run writes them (the CSV beside the recording, columns.json)
            t0 = time.perf_counter()
            series = table.series_from_log(log)
            files = _output_files(config, setup, log, series, run_metrics(config, setup, log, series),
                                  writer=writer)
            _write_files(out, out, files)
            return parts, t_setup, t_loop, time.perf_counter() - t0, t_rec, log, setup, qpos0
        t0 = time.perf_counter()
        series = table.series_from_log(log)
        write_csv(out / "timeseries.csv", table.csv_columns(series), series)
        write_json(out / "metrics.json", run_metrics(config, setup, log, series))
        t_csv = time.perf_counter() - t0
        if record:
            t0 = time.perf_counter()
            write_run_recording(out / "recording.rrd", config, setup, log, series, writer=writer)
            t_rec += time.perf_counter() - t0
    return parts, t_setup, t_loop, t_csv, t_rec, log, setup, qpos0


def bench(scenario: str | None = None, controller: str | None = None, *, record: bool = True, repeat: int = 1,
          segments: int | None = None, duration_s: float | None = None, interpreted: bool = False,
          plant: Mapping[str, Any] | None = None) -> dict:
    """Time ``scenario`` with ``controller``; with ``repeat`` > 1 every time is the minimum over
    that many runs (the usual estimate of a cost under interference from other processes).

    ``scenario``: default the first case of :func:`default_system`'s speed study (with its
    controller and plant options).  ``controller``: default the system's.  ``plant``: plant
    options (``--plant KEY=VALUE``); ``segments`` is short for ``plant={"segments": N}``.
    ``duration_s``: simulated time; default the scenario's own.  ``interpreted``: build the run
    inside the system's ``BenchSpec.interpreted`` context (the interpreted reference: the
    plant's and the controller's compiled kernels off).
    """
    from scenarios.registry import system_of

    if repeat < 1:
        raise ValueError(f"repeat must be >= 1, got {repeat!r}")
    scenario, controller, plant = _first_case(scenario, controller, plant)
    system = system_of(scenario)
    if segments is not None:
        plant["segments"] = segments
    context = None
    if interpreted:
        context = bench_spec(system).interpreted
        if context is None:
            raise ValueError(f"system {system.name!r} declares no interpreted reference (BenchSpec.interpreted)")
    runs = [_bench_once(scenario, controller, record, plant, duration_s, context) for _ in range(repeat)]
    first = runs[0]
    breakdown = {key: min(r["breakdown"][key] for r in runs) for key in first["breakdown"]}
    t_loop, wall, t_bare, loop_prof, wall_prof = (min(r[k] for r in runs) for k in (
        "loop", "wall", "bare", "loop_profiled", "wall_profiled"))
    n_steps, n_samples, sim_seconds = first["n_steps"], first["n_samples"], first["sim_seconds"]
    # Each ratio within one run (its parts over the bare mj_step timed right after it: the machine's speed
    # of those seconds), then the minimum over the runs; the machine's speed drifts between runs.
    ratios = {key: min(r["breakdown"][key] / r["bare"] for r in runs) for key in first["breakdown"]}
    for key, part in (("loop", "loop"), ("total", "wall"), ("loop_profiled", "loop_profiled"),
                      ("total_profiled", "wall_profiled")):
        ratios[key] = min(r[part] / r["bare"] for r in runs)
    return {
        "system": system.name,
        "scenario": scenario,
        "controller": controller,
        "record": record,
        "segments": first["segments"],
        "plant": plant,
        "interpreted": interpreted,
        "substeps_compiled": first["substeps_compiled"],
        "controller_compiled": first["controller_compiled"],
        "repeat": repeat,
        "sim_seconds": sim_seconds,
        "wall_seconds": wall,
        "loop_seconds": t_loop,
        "wall_seconds_profiled": wall_prof,
        "loop_seconds_profiled": loop_prof,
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
            "actuators_step": 1e6 * breakdown["actuators"] / n_steps,
            "controller_step": 1e6 * breakdown["controller"] / n_samples,
            "sensor_sample": 1e6 * breakdown["sensors"] / n_samples,
            "logging_sample": 1e6 * breakdown["logging"] / n_samples,
            "recording_sample": 1e6 * breakdown["recording"] / n_samples,
        },
    }


# ---------------------------------------------------------------- memory, start-up

#: Run in a fresh interpreter by :func:`peak_rss`: one whole run (files written), then its peak RSS.
#: The peak is the process's own high-water mark, ``VmHWM`` (Linux): ``getrusage``'s ``ru_maxrss``
#: keeps, across ``exec``, the peak of the forked parent, which after a few benchmark runs is
#: larger than a whole run.
_RSS_PROBE = """
import json, resource, sys, tempfile
from pathlib import Path
from scenarios.runner import RunConfig, run
def peak_kb():
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
a = json.loads(sys.argv[1])
with tempfile.TemporaryDirectory() as tmp:
    config = RunConfig(a["scenario"], controller=a["controller"], duration_s=a["duration_s"], record=a["record"],
                       out_dir=Path(tmp) / "run", plant=a["plant"] or None)
    before = peak_kb()
    run(config)
    peak = peak_kb()
print(json.dumps({"peak_rss_kb": peak, "before_run_kb": before}))
"""


#: The checkout this module belongs to.
PROJECT_ROOT = Path(__file__).resolve().parents[1]


def _python_env(pythonpath: str | None) -> dict:
    """The environment of a probe: ``pythonpath`` (default: this checkout) first on the path.

    Probes run in a neutral directory (:func:`_probe`): with ``-c``, the
    current directory would come first on the path and shadow ``pythonpath``.
    """
    env = dict(os.environ)
    root = os.fspath(pythonpath if pythonpath is not None else PROJECT_ROOT)
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.setdefault("RUST_LOG", "off")
    return env


def _probe(argv: list[str], env: dict, *, text: bool = True) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory() as cwd:
        return subprocess.run(argv, capture_output=True, text=text, env=env, cwd=cwd, check=False)


def peak_rss(scenario: str | None = None, controller: str | None = None, duration_s: float = 20.0, *,
             record: bool = True, segments: int | None = None, plant: Mapping[str, Any] | None = None,
             pythonpath: str | None = None) -> dict:
    """Peak resident set size (MB) of a fresh interpreter that does one whole run (files written).

    Returns ``peak_rss_mb`` and ``before_run_mb`` (after the imports, before
    the run).  ``scenario``: default the first case of the default system's
    study.  ``pythonpath``: put another checkout first on the path (for a
    before/after comparison).
    """
    scenario, controller, plant = _first_case(scenario, controller, plant)
    if segments is not None:
        plant["segments"] = segments
    arg = json.dumps({"scenario": scenario, "controller": controller, "duration_s": duration_s,
                      "record": record, "plant": plant})
    out = _probe([sys.executable, "-c", _RSS_PROBE, arg], _python_env(pythonpath))
    if out.returncode != 0:
        raise RuntimeError(f"peak_rss probe failed: {out.stderr.strip().splitlines()[-1:]}")
    got = json.loads(out.stdout.strip().splitlines()[-1])
    return {"peak_rss_mb": got["peak_rss_kb"] / 1024.0, "before_run_mb": got["before_run_kb"] / 1024.0}


#: Simulated times (s) of the memory probe: the growth is the peak's slope between them.
RSS_DURATIONS_S = (20.0, 80.0)


def memory_growth(scenario: str | None = None, controller: str | None = None, *, record: bool = True,
                  durations_s: tuple[float, float] = RSS_DURATIONS_S, plant: Mapping[str, Any] | None = None,
                  pythonpath: str | None = None) -> dict:
    """Peak RSS of whole runs of two durations and the growth per simulated second between them (MB/s)."""
    scenario, controller, plant = _first_case(scenario, controller, plant)
    a, b = (peak_rss(scenario, controller, d, record=record, plant=plant, pythonpath=pythonpath)
            for d in durations_s)
    return {
        "scenario": scenario, "controller": controller, "record": record,
        "durations_s": list(durations_s),
        "peak_rss_mb": [a["peak_rss_mb"], b["peak_rss_mb"]],
        "growth_mb_per_sim_s": (b["peak_rss_mb"] - a["peak_rss_mb"]) / (durations_s[1] - durations_s[0]),
    }


def _wall(argv: list[str], env: dict) -> float:
    t0 = time.perf_counter()
    out = _probe(argv, env, text=False)
    wall = time.perf_counter() - t0
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(argv[1:])} failed: {out.stderr.decode(errors='replace').strip()[-300:]}")
    return wall


def _importtime_total_us(argv_tail: list[str], env: dict) -> int:
    """Sum of ``-X importtime``'s top-level cumulative times (µs), except what the interpreter
    imports on its own (``site`` and what it pulls in, measured with ``-c pass``)."""

    def top_level(tail):
        err = _probe([sys.executable, "-X", "importtime", *tail], env).stderr
        out = {}
        for line in err.splitlines():
            if not line.startswith("import time:") or "|" not in line:
                continue
            _, cumulative, name = line.split("|", 2)
            if name.startswith(" ") and not name.startswith("  ") and cumulative.strip().isdigit():
                out[name.strip()] = int(cumulative)
        return out

    own = top_level(["-c", "pass"])
    return sum(v for k, v in top_level(argv_tail).items() if k not in own)


def import_times(repeat: int = 5, *, pythonpath: str | None = None) -> dict:
    """Start-up: wall time (s, the minimum over ``repeat`` fresh interpreters) of ``import
    scenarios`` and of ``python -m scenarios list``, a bare interpreter's (``-c pass``) for
    scale, and ``-X importtime``'s total of what each imports (s)."""
    env = _python_env(pythonpath)
    cases = {"python_startup": ["-c", "pass"], "import_scenarios": ["-c", "import scenarios"],
             "scenarios_list": ["-m", "scenarios", "list"]}
    out: dict = {}
    for key, tail in cases.items():
        out[f"{key}_s"] = min(_wall([sys.executable, *tail], env) for _ in range(repeat))
    out["importtime_import_scenarios_s"] = 1e-6 * _importtime_total_us(cases["import_scenarios"], env)
    out["importtime_scenarios_list_s"] = 1e-6 * _importtime_total_us(cases["scenarios_list"], env)
    out["repeat"] = repeat
    return out


def cli_run(scenario: str | None = None, controller: str | None = None, *, plant: Mapping[str, Any] | None = None,
            record: bool = True, repeat: int = 3, pythonpath: str | None = None) -> dict:
    """What a user's ``python -m scenarios run`` costs, each in a fresh interpreter (numba's cache as it is).

    ``startup_s``: the minimum over ``repeat`` 0.02-s runs of the CLI's start-up (process
    start to the first simulated step, ``startup_s`` of its ``--json`` output; Linux); ``setup_s`` the
    same runs' set-up alone (from the run's start).  ``whole_run_s``: the wall time of one whole run of
    the scenario's own duration, from before the interpreter starts until it has exited (imports,
    set-up, loop, every file written), with its ``duration_s``, ``loop_real_time_factor`` and
    ``startup_s``.  Divided by a bare ``mj_step`` of the same steps (the suite's first case) it is the
    one-process ratio (:func:`suite`).
    """
    scenario, controller, plant = _first_case(scenario, controller, plant)
    env = _python_env(pythonpath)
    base = [sys.executable, "-m", "scenarios", "run", scenario, "--controller", controller, "--no-progress",
            "--json", *(["--no-record"] if not record else [])]
    for key, value in (plant or {}).items():
        base += ["--plant", f"{key}={value}"]

    def once(*extra: str) -> tuple[float, dict]:
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            got = _probe([*base, "--out", os.path.join(out, "run"), *extra], env)
            wall = time.perf_counter() - t0
        if got.returncode != 0:
            raise RuntimeError(f"{' '.join(base[1:])} failed: {got.stderr.strip()[-300:]}")
        return wall, json.loads(got.stdout)

    short = []
    for _ in range(repeat):
        _, m = once("--duration", "0.02")  # a few control periods: what the start-up costs, not the loop
        short.append(m)
    wall, m = once()
    return {"scenario": scenario, "controller": controller, "record": record, "repeat": repeat,
            "startup_s": min(x["startup_s"] for x in short) if all(x.get("startup_s") is not None
                                                                  for x in short) else None,
            "setup_s": min(x["setup_s"] for x in short),
            "whole_run_s": wall, "duration_s": m["duration_s"], "loop_real_time_factor": m["loop_real_time_factor"],
            "whole_run_startup_s": m.get("startup_s")}


def first_cli_run(scenario: str | None = None, controller: str | None = None, *,
                  plant: Mapping[str, Any] | None = None, record: bool = True, timeout_s: float = 900.0) -> dict:
    """A user's first ``python -m scenarios run`` on a machine against the runs after it (fresh interpreters).

    With an empty numba cache and no first-run marker (:mod:`scenarios.warmup`): the first whole run
    (``first_s``: the Python path while a background process compiles), then, once that process has left
    its marker (``background_compile_s`` after the first run's start), the same run again (``cached_s``,
    compiled) and ``ratio`` = ``first_s / cached_s``; and the first run as it was before the policy,
    compiling in the run (``compile_in_run_s``, ``FLEXBOOM_FIRST_RUN=compile``, another empty cache)."""
    from scenarios import warmup

    scenario, controller, plant = _first_case(scenario, controller, plant)
    argv = [sys.executable, "-m", "scenarios", "run", scenario, "--controller", controller, "--no-progress",
            "--json", *(["--no-record"] if not record else [])]
    for key, value in (plant or {}).items():
        argv += ["--plant", f"{key}={value}"]
    out: dict = {"scenario": scenario, "controller": controller, "record": record}
    with tempfile.TemporaryDirectory() as tmp:
        env = _python_env(None)
        env.pop("NUMBA_DISABLE_JIT", None)

        def timed(key: str, policy: str, cache: str) -> dict:
            env.update({warmup.ENV: policy, "NUMBA_CACHE_DIR": os.path.join(tmp, cache),
                        "FLEXBOOM_CACHE_DIR": os.path.join(tmp, cache + "-markers")})
            t0 = time.perf_counter()
            got = _probe([*argv, "--out", os.path.join(tmp, key)], env)
            out[f"{key}_s"] = time.perf_counter() - t0
            if got.returncode != 0:
                raise RuntimeError(f"{key} run failed: {got.stderr.strip()[-300:]}")
            return json.loads(got.stdout)

        t_first = time.perf_counter()
        out["first_controller_step"] = timed("first", "python", "numba").get("controller_step")
        markers = Path(tmp) / "numba-markers" / "first_run"
        deadline = time.perf_counter() + timeout_s
        # the background compile's marker: the name of its log without ".log" (its pid file goes when it is done)
        while not any(p.with_suffix("").exists() for p in markers.glob("*.log")):
            if time.perf_counter() > deadline:
                raise RuntimeError(f"the background compile left no marker in {timeout_s:g} s")
            time.sleep(0.5)
        out["background_compile_s"] = time.perf_counter() - t_first
        out["cached_controller_step"] = timed("cached", "python", "numba").get("controller_step")
        out["compile_in_run_controller_step"] = timed("compile_in_run", "compile", "numba-in-run").get(
            "controller_step")
    out["ratio"] = out["first_s"] / out["cached_s"]
    out["compile_in_run_ratio"] = out["compile_in_run_s"] / out["cached_s"]
    return out


#: Run by :func:`compile_times` in a fresh interpreter: a short whole run, then what it cost.
_RUN_PROBE = """
import json, sys, tempfile, time
t0 = time.perf_counter()
from pathlib import Path
from scenarios.runner import RunConfig, run
a = json.loads(sys.argv[1])
with tempfile.TemporaryDirectory() as tmp:
    result = run(RunConfig(a["scenario"], controller=a["controller"], duration_s=0.1, out_dir=Path(tmp) / "r",
                           record=False, progress=False, plant=a["plant"] or None))
wall = time.perf_counter() - t0
peak = 0.0
with open("/proc/self/status") as fh:
    for line in fh:
        if line.startswith("VmHWM:"):
            peak = int(line.split()[1]) / 1024.0
print(json.dumps({"wall_s": wall, "peak_rss_mb": peak,
                  "controller_step": result.metrics.get("controller_step")}))
"""


def compile_times(scenario: str | None = None, controller: str | None = None, *,
                  plant: Mapping[str, Any] | None = None) -> dict:
    """What the compiled kernels cost at start: a fresh interpreter's short run of ``scenario``
    (default: the first case of the default system's study; 0.1 s simulated, files written) with an
    empty numba cache (``first_run``: numba compiles every kernel the run uses and stores them), then
    with that cache (``cached``: every later run); ``wall_s`` from the interpreter's start of the
    script, ``peak_rss_mb`` the process's peak (Linux)."""
    scenario, controller, plant = _first_case(scenario, controller, plant)
    arg = json.dumps({"scenario": scenario, "controller": controller, "plant": plant})
    return {"scenario": scenario, "controller": controller,
            **fresh_then_cached(_RUN_PROBE, [arg])}


def fresh_then_cached(script: str, args: Sequence[str] = ()) -> dict:
    """``script`` (with ``args``) in a fresh interpreter twice with a numba cache of its own: empty
    (``first_run``, as on a fresh machine), then filled by that run (``cached``); each returns the
    JSON its last line prints."""
    out: dict = {}
    with tempfile.TemporaryDirectory() as cache:
        env = _python_env(None)
        env["NUMBA_CACHE_DIR"] = cache
        for key in ("first_run", "cached"):
            got = _probe([sys.executable, "-c", script, *args], env)
            if got.returncode != 0:
                raise RuntimeError(f"probe failed: {got.stderr.strip().splitlines()[-1:]}")
            out[key] = json.loads(got.stdout.strip().splitlines()[-1])
    return out


# ---------------------------------------------------------------- the suite


def suite(repeat: int = 1, *, memory: bool = True, startup: bool = True, system: str | None = None) -> dict:
    """Every case of the system's speed study (:func:`bench_spec`; one process) and its interpreted
    reference, then the memory growth of its first case, the start-up, the system's own tables and
    the first case's compile cost.  ``system``: default :func:`default_system`."""
    chosen = default_system(system)
    spec = bench_spec(chosen)
    first = spec.cases[0]
    controller = first.controller if first.controller is not None else chosen.default_controller
    # Untimed: a short run first, so that no case pays what a process does once (Rerun's
    # recording machinery, numba loading the compiled kernels, the libraries' imports).
    bench(first.scenario, controller, record=True, duration_s=0.05, plant=first.plant)
    runs = [(case, False) for case in spec.cases]
    runs += [(case, True) for case in spec.cases if case.label in spec.interpreted_cases]
    cases = []
    for case, interpreted in runs:
        result = bench(case.scenario, case.controller, record=case.record, repeat=repeat, plant=case.plant,
                       interpreted=interpreted)
        result["label"] = case.label + (spec.interpreted_label if interpreted else "")
        cases.append(result)
    out: dict = {"system": chosen.name, "repeat": repeat, "cases": cases}
    if memory:
        out["memory"] = [memory_growth(first.scenario, controller, record=True, plant=first.plant),
                         memory_growth(first.scenario, controller, record=False, plant=first.plant)]
    if startup:
        out["startup"] = import_times()
        run = cli_run(first.scenario, controller, plant=first.plant, record=first.record)
        run["ratio_to_bare_mj_step"] = run["whole_run_s"] / cases[0]["bare_mj_step_s"]
        run["warm_ratio_to_bare_mj_step"] = cases[0]["ratios_to_bare_mj_step"]["total"]
        out["cli_run"] = run
        out["first_cli_run"] = first_cli_run(first.scenario, controller, plant=first.plant, record=first.record)
        for table in spec.tables:
            out[table.key] = table.measure()
        out["compile"] = compile_times(first.scenario, controller, plant=first.plant)
    return out


def suite_markdown(report: dict, tables: Sequence | None = None) -> str:
    """The suite's tables (five or more columns each, so :func:`parse_markdown_ratios` skips them).

    ``tables``: the system's own :class:`~scenarios.system.BenchTable` (default: those of the
    report's ``system``), each printed where the report holds its key."""
    if tables is None:
        tables = ()
        if "system" in report:
            tables = bench_spec(default_system(report["system"])).tables
    lines = [
        "Each case in one process (each time "
        + (f"the minimum of {report['repeat']} runs" if report["repeat"] > 1 else "one run")
        + "): the whole run (setup, loop, CSV, metrics and, where on, the recording) and its parts over bare "
          "`mj_step` for the same steps on the same model. Totals from plain runs, parts from instrumented ones; "
          "\"in physics\": the plant's sub-steps ran as one compiled kernel (actuators, `mj_step2`, `mj_step1`).",
        "",
        "| case | N | total / bare | loop / bare | controller / bare | physics / bare | actuators / bare "
        "| sensors / bare | logging / bare | CSV + recording / bare | real time |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in report["cases"]:
        q = r["ratios_to_bare_mj_step"]
        lines.append(
            f"| {r['label']} | {r['segments'] if r['segments'] is not None else '–'} | {q['total']:.2f} "
            f"| {q['loop']:.2f} | {q['controller']:.2f} | {q['physics']:.2f} "
            f"| {'in physics' if r.get('substeps_compiled') else format(q['actuators'], '.2f')} "
            f"| {q['sensors']:.2f} | {q['logging']:.2f} | {q['csv'] + q['recording']:.2f} "
            f"| {r['real_time_factor']:.1f}× |")
    if "memory" in report:
        lines += ["", "| whole run (fresh interpreter) | peak RSS at {:.0f} s (MB) | peak RSS at {:.0f} s (MB) "
                      "| growth (MB per simulated s) | target |".format(*report["memory"][0]["durations_s"]),
                  "|---|---|---|---|---|"]
        for m in report["memory"]:
            lines.append(f"| {m['scenario']} {m['controller']}, recording {'on' if m['record'] else 'off'} "
                         f"| {m['peak_rss_mb'][0]:.0f} | {m['peak_rss_mb'][1]:.0f} "
                         f"| {m['growth_mb_per_sim_s']:.3f} | ≤ 0.5 |")
    if "startup" in report:
        st = report["startup"]
        lines += ["", "| start-up (fresh interpreter, minimum of {}) | wall (s) | of which imports (s) "
                      "| bare interpreter (s) | target |".format(st["repeat"]),
                  "|---|---|---|---|---|",
                  f"| `import scenarios` | {st['import_scenarios_s']:.2f} | {st['importtime_import_scenarios_s']:.2f} "
                  f"| {st['python_startup_s']:.2f} | ≤ 0.5 |",
                  f"| `python -m scenarios list` | {st['scenarios_list_s']:.2f} "
                  f"| {st['importtime_scenarios_list_s']:.2f} | {st['python_startup_s']:.2f} | ≤ 0.5 |"]
    if "cli_run" in report:
        cr = report["cli_run"]
        lines += ["", f"| `python -m scenarios run {cr['scenario']} --controller {cr['controller']}` "
                      "(fresh interpreter) | wall (s) | ratio to bare `mj_step` | target |",
                  "|---|---|---|---|",
                  f"| start-up: process start to the first step (minimum of {cr['repeat']}) "
                  f"| {'n/a' if cr['startup_s'] is None else format(cr['startup_s'], '.2f')} | | ≤ 1.0 |",
                  f"| the whole run, {cr['duration_s']:.0f} s simulated, one process (start to exit) "
                  f"| {cr['whole_run_s']:.2f} | {cr['ratio_to_bare_mj_step']:.2f}× | |",
                  f"| the same run warm, in the suite's process (`total` above) | | "
                  f"{cr['warm_ratio_to_bare_mj_step']:.2f}× | |"]
    if "first_cli_run" in report:
        fr = report["first_cli_run"]
        lines += ["", f"| the first `python -m scenarios run {fr['scenario']} --controller {fr['controller']}` "
                      "on a machine (fresh interpreters, empty numba cache) | wall (s) | ratio to the cached run |",
                  "|---|---|---|",
                  f"| first run: the controller's kernel as Python, compiled in the background "
                  f"| {fr['first_s']:.1f} | {fr['ratio']:.2f}× |",
                  f"| the background compile done (after the first run's start) | {fr['background_compile_s']:.1f} | |",
                  f"| every later run (compiled, cached) | {fr['cached_s']:.1f} | 1 |",
                  f"| first run compiling in the run (`FLEXBOOM_FIRST_RUN=compile`) | {fr['compile_in_run_s']:.1f} "
                  f"| {fr['compile_in_run_ratio']:.2f}× |"]
    for table in tables:
        if table.key in report:
            text = table.markdown(report[table.key])
            if text:
                lines += ["", text]
    if "compile" in report:
        cp = report["compile"]
        lines += ["", f"| a 0.1 s `{cp['scenario']}` {cp['controller'].upper()} run (fresh interpreter) "
                      "| numba cache | wall (s) | peak RSS (MB) |",
                  "|---|---|---|---|"]
        for key, label, cache in (("first_run", "first run on a machine", "empty: compiles every kernel"),
                                  ("cached", "every later run", "filled")):
            lines.append(f"| {label} | {cache} | {cp[key]['wall_s']:.1f} | {cp[key]['peak_rss_mb']:.0f} |")
    return "\n".join(lines)


# ---------------------------------------------------------------- docs/speed.md's table

#: Markdown rows: (breakdown key, label, per-call key, per-call unit).
_ROWS = (
    ("setup", "setup (tune + compile the plant, observer design)", None, ""),
    ("physics", "physics (`mj_step1`/`mj_step2`)", "physics_step", "step"),
    ("actuators", "actuators", "actuators_step", "step"),
    ("controller", "controller", "controller_step", "sample"),
    ("sensors", "sensors", "sensor_sample", "sample"),
    ("logging", "logging", None, ""),
    ("loop_overhead", "loop overhead", None, ""),
    ("csv", "CSV + metrics", None, ""),
    ("recording", "recording", "recording_sample", "sample"),
)


def markdown(results: list[dict]) -> str:
    """The speed table of docs/speed.md: the first result's breakdown, a total row per further result."""
    main = results[0]
    ratio = main["ratios_to_bare_mj_step"]
    per = main["per_call_us"]
    steps, samples = (f"{main[k]:,}".replace(",", " ") for k in ("physics_steps", "control_steps"))
    others = "".join(f"; `{r['controller']}` for its total row" for r in results[1:])
    runs = f"the minimum of {main['repeat']} runs" if main.get("repeat", 1) > 1 else "one run"
    fused = main.get("substeps_compiled", False)
    lines = [
        f"`{main['scenario']}` with `{main['controller']}`{others}, recording {'on' if main['record'] else 'off'}: "
        f"{main['sim_seconds']:.0f} s simulated = {steps} physics steps and {samples} control samples, one process, "
        f"each time {runs}. Ratio: the part's time over bare `mj_step` for the same steps on the same model in the "
        "same process, which takes out the machine's speed; the seconds and µs are this machine's. The totals are "
        "plain runs; the parts come from a second, instrumented run (its timers cost "
        f"{ratio.get('total_profiled', ratio['total']) - ratio['total']:+.2f} of the ratio)"
        + (", in which the plant's sub-steps (actuators, `mj_step2`, `mj_step1`) and the controller "
           "each run as one compiled kernel per control period" if fused else "") + ".",
        "",
        "| part | ratio to bare `mj_step` | seconds | µs per call |",
        "|---|---|---|---|",
    ]
    for key, label, call, unit in _ROWS:
        if key == "recording" and not main["record"]:
            continue
        if fused and key == "actuators":
            continue  # in the physics row: one kernel per control period
        if fused and key == "physics":
            label = "physics + actuators (one compiled kernel)"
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


#: Runs per controller behind docs/speed.md's table (each time the minimum over them).
MARKDOWN_REPEAT = 3


# ---------------------------------------------------------------- the command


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
    from scenarios.cli import Parser, _key_values
    from scenarios.output import dumps_json
    from scenarios.registry import SCENARIOS, SYSTEMS, system_of

    parser = Parser(prog="python -m scenarios bench", description=__doc__.split("\n")[0])
    parser.add_argument("--system", default=None, choices=list(SYSTEMS),
                        help="the system whose speed study runs (default: the first that declares one)")
    parser.add_argument("--scenario", default=None, choices=sorted(SCENARIOS),
                        help="one scenario (default: the study's first case; without it --json/--markdown run "
                             "the suite)")
    parser.add_argument("--controller", default=None, help="a controller of the scenario's system (default: its first)")
    parser.add_argument("--no-record", action="store_true")
    parser.add_argument("--segments", type=_positive_int, default=None,
                        help="rigid segments N of the plant's flexible link(s) (= --plant segments=N)")
    parser.add_argument("--plant", action="append", default=[], metavar="KEY=VALUE",
                        help="a plant option (repeatable)")
    parser.add_argument("--repeat", type=_positive_int, default=None,
                        help="runs per case, each time the minimum over them (default 1; 3 with --markdown)")
    parser.add_argument("--suite", action="store_true", help="every case of the suite, memory and start-up")
    out_format = parser.add_mutually_exclusive_group()
    out_format.add_argument("--json", action="store_true")
    out_format.add_argument("--markdown", action="store_true",
                            help="docs/speed.md's speed table (runs every controller of the system), then the suite's")
    args = parser.parse_args(argv)
    plant = _key_values(args.plant, "--plant", parser)
    if args.segments is not None:
        plant["segments"] = args.segments
    single = (args.scenario is not None or args.controller is not None or args.no_record or bool(plant))
    if args.suite and single:
        parser.error("--suite runs fixed cases: it takes no --scenario, --controller, --no-record, --segments "
                     "or --plant")
    run_suite = args.suite or (not single and (args.json or args.markdown))
    if args.scenario is not None:
        scenario = args.scenario
        if args.system is not None and system_of(scenario).name != args.system:
            parser.error(f"--scenario {scenario} belongs to system {system_of(scenario).name}, not {args.system}")
        system = system_of(scenario)
        default_controller = None
    else:
        system = default_system(args.system)
        case = bench_spec(system).cases[0]
        scenario, default_controller = case.scenario, case.controller
        plant = {**case.plant, **plant}
    controllers = system.controllers
    controller = args.controller or default_controller or controllers[0]
    if controller not in controllers:
        parser.error(f"--controller must be one of {', '.join(controllers)} for {scenario}, got {controller!r}")
    record = not args.no_record
    if args.markdown:
        order = [controller] + [c for c in controllers if c != controller]
        if not SCENARIOS[scenario].closed_loop:
            order = [controller]
        repeat = MARKDOWN_REPEAT if args.repeat is None else args.repeat
        text = markdown([bench(scenario, c, record=record, repeat=repeat, plant=plant) for c in order])
        if run_suite:
            text += "\n\n" + suite_markdown(suite(repeat=repeat, system=system.name))
        print(text)
        return 0
    if run_suite:
        report = suite(repeat=args.repeat or 1, system=system.name)
        if args.json:
            print(dumps_json(report))
        else:
            print(suite_markdown(report))
        return 0
    result = bench(scenario, controller, record=record, repeat=args.repeat or 1, plant=plant)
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
