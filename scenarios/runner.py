"""Running a scenario: build, simulate, measure, write.

``run(config) -> RunResult`` is the importable entry point behind
``python -m scenarios run NAME``.  Nothing happens at import time.  The
runner knows systems only through :class:`scenarios.system.System`: the
signal table makes the series, the CSV and the recording.

A run with ``write=True`` writes its directory as a whole
(:class:`scenarios.output.RunDirectory`): into a fresh directory beside the
target, swapped in only when every file is complete, under a lock that
refuses a second run into the same target.  Every file of a run carries
the run's id (a UUID; ``run_id`` and ``seed`` in ``metrics.json``, the
recording's Rerun recording id).

Size of a run: the log is kept in memory (about 6 kB per control sample
with the recording's body poses), so a run has at most
:data:`MAX_SAMPLES` control samples (600 s at 500 Hz, about 2 GB) and
:data:`MAX_PHYSICS_STEPS` physics steps; at least one control period.
Both are checked after the scenario is built and before anything is
simulated or written (:class:`RunConfigError`).
"""

from __future__ import annotations

import dataclasses
import errno
import math
import os
import shutil
import time
import uuid
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from scenarios.loop import Simulation, SimulationLog
from scenarios.output import (
    OutputError,
    RunDirectory,
    low_space_note,
    os_error_text,
    prepare_out_dir,  # noqa: F401  (kept importable from here)
    write_csv,
    write_json,
)
from scenarios.system import Setup, System, coerce_options

#: Most control samples a run may have (the log is kept in memory): 600 s at 500 Hz.
MAX_SAMPLES = 300_001
#: Most physics steps a run may have (bounds its wall time: about 5 min today).
MAX_PHYSICS_STEPS = 3_000_000


class RunConfigError(ValueError):
    """A run that cannot be done as configured; raised before anything is simulated or written.

    ``option`` names the :class:`RunConfig` field the message starts with
    (``"duration"``), if any, so that a front end can use its own name.
    """

    def __init__(self, message: str, *, option: str | None = None) -> None:
        super().__init__(message)
        self.option = option


class RunInterrupted(KeyboardInterrupt):
    """A run stopped by SIGINT (``KeyboardInterrupt``) or SIGTERM.

    Attributes
    ----------
    signum : int
        The signal (``signal.SIGINT`` for a plain ``KeyboardInterrupt``).
    run_id : str
    simulated_s : float
        Simulated time logged when it stopped (s).
    out_dir : Path or None
        The target: untouched unless ``committed``.
    committed : bool
        The run was complete and already in place when the signal came.
    partial_dir : Path or None
        Where ``keep_partial`` left what was simulated.
    partial_error : str or None
        Why ``keep_partial`` could not keep it.
    """

    def __init__(self, signum: int, *, run_id: str, simulated_s: float, out_dir: Path | None,
                 committed: bool = False, partial_dir: Path | None = None, partial_error: str | None = None) -> None:
        super().__init__(signum)
        self.signum, self.run_id, self.simulated_s = signum, run_id, simulated_s
        self.out_dir, self.committed, self.partial_dir = out_dir, committed, partial_dir
        self.partial_error = partial_error


@dataclass(frozen=True)
class RunConfig:
    """What to run and where the results go (validated on construction).

    Attributes
    ----------
    scenario : str
        Registered scenario name (``python -m scenarios list``).
    controller : str or None
        One of the system's controllers (default: its first, e.g. ``vdc``);
        ignored by open-loop scenarios, which say so in their metrics.
    out_dir : Path or None
        Output directory; default ``runs/<scenario>-<controller>``.  It is
        replaced as a whole (:class:`scenarios.output.RunDirectory`).
    duration_s : float or None
        Simulated time (s); default: the scenario's own.
    seed : int
        Seed of every random generator of the run (sensor noise and biases).
    record : bool
        Write ``recording.rrd``.
    progress : bool
        Show a progress bar (only on a terminal).
    write : bool
        Write any files at all (tests and tuning loops turn this off).
    plant : frozen dataclass, mapping or None
        The system's plant options (e.g. :class:`systems.boom.options.BoomPlantOptions`);
        a mapping is checked field by field; ``None``: the defaults.
    options : frozen dataclass, mapping or None
        The scenario's options (its ``Scenario.options`` class), likewise.
    settings : object or None
        The controller's settings as a value (gains etc., e.g.
        :class:`systems.boom.controllers.VDCSettings`); ``None``: the
        system's default for ``controller``.
    keep_partial : bool
        If the run is interrupted, keep what was simulated (CSV, columns,
        metrics marked ``"partial": true``) in ``<out_dir>.partial-<id>``.
    """

    scenario: str
    controller: str | None = None
    out_dir: Path | None = None
    duration_s: float | None = None
    seed: int = 0
    record: bool = True
    progress: bool = False
    write: bool = True
    plant: Any = None
    options: Any = None
    settings: Any = None
    keep_partial: bool = False

    def __post_init__(self) -> None:
        from scenarios.registry import SCENARIOS, system_of

        system = system_of(self.scenario)
        scenario = SCENARIOS[self.scenario]
        controller = self.controller if self.controller is not None else system.default_controller
        if controller not in system.controllers:
            raise ValueError(
                f"controller must be one of {system.controllers} for {self.scenario!r}, got {controller!r}"
            )
        object.__setattr__(self, "controller", controller)
        if self.duration_s is not None and not (math.isfinite(self.duration_s) and self.duration_s > 0.0):
            raise ValueError(f"duration must be > 0 s, got {self.duration_s!r}")
        if not isinstance(self.seed, int) or isinstance(self.seed, bool) or self.seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {self.seed!r}")
        if self.out_dir is not None and not str(self.out_dir).strip():
            raise ValueError("out_dir must not be empty")
        object.__setattr__(self, "plant", coerce_options(system.plant_options, self.plant, what="plant option"))
        object.__setattr__(
            self, "options", coerce_options(scenario.options, self.options, what=f"option of {self.scenario}")
        )

    @property
    def system(self) -> System:
        from scenarios.registry import system_of

        return system_of(self.scenario)

    @property
    def resolved_settings(self) -> Any:
        """``settings``, or the system's default for the controller."""
        if self.settings is not None:
            return self.settings
        return self.system.settings(self.controller) if self.system.settings is not None else None

    @property
    def resolved_out_dir(self) -> Path:
        return Path(self.out_dir) if self.out_dir is not None else Path("runs") / f"{self.scenario}-{self.controller}"


@dataclass(frozen=True, eq=False)
class RunResult:
    """What a run produced (``notes``: one-line remarks, e.g. metrics a short run leaves null)."""

    config: RunConfig
    metrics: dict
    series: dict
    log: SimulationLog
    out_dir: Path | None
    wall_s: float
    run_id: str = ""
    notes: tuple[str, ...] = ()


def check_size(config: RunConfig, duration_s: float, control_period_s: float, n_substeps: int) -> int:
    """The run's number of control samples; :class:`RunConfigError` outside [one period, the limits]."""
    period = control_period_s
    longest = min((MAX_SAMPLES - 1) * period, (MAX_PHYSICS_STEPS // n_substeps) * period)
    allowed = f"allowed: [{period:g}, {longest:g}] s for {config.scenario}"
    limits = (f"at most {MAX_SAMPLES:,} control samples and {MAX_PHYSICS_STEPS:,} physics steps: "
              f"the log is kept in memory")
    given = config.duration_s is not None
    what = f"duration {duration_s:g} s" if given else f"{config.scenario}'s own duration {duration_s:g} s"
    option = "duration" if given else None
    if not (math.isfinite(duration_s) and duration_s >= period):
        raise RunConfigError(f"{what} is shorter than one control period ({period:g} s); {allowed}", option=option)
    n = round(duration_s / period) + 1
    if n > MAX_SAMPLES or (n - 1) * n_substeps > MAX_PHYSICS_STEPS:
        count = f"{n:,}" if n < 10**12 else f"{float(n):.3g}"
        hint = "" if given else "; give a shorter duration"
        raise RunConfigError(
            f"{what} is {count} control samples at {1.0 / period:g} Hz; {allowed} ({limits}){hint}", option=option
        )
    return n


def run(config: RunConfig, *, progress: Callable[[float], None] | None = None) -> RunResult:
    """Build the scenario, simulate it, compute its metrics and write its outputs.

    Raises :class:`RunConfigError` (a bad configuration, before simulating),
    :class:`scenarios.output.OutputError` (the output directory; its
    subclass ``OutputBusy`` when another run holds it), ``ValueError`` /
    ``FloatingPointError`` (the simulation failed) and
    :class:`RunInterrupted` (SIGINT/SIGTERM; the previous results are left
    as they were).
    """
    from scenarios.registry import SCENARIOS

    system = config.system
    scenario = SCENARIOS[config.scenario]
    run_id = uuid.uuid4().hex
    directory = RunDirectory(config.resolved_out_dir, run_id) if config.write else None
    if directory is not None:
        directory.check()  # a bad target costs nothing
    start = time.perf_counter()
    try:
        setup: Setup = scenario.setup(config)
        simulation = Simulation(setup.plant, setup.sensors, setup.controller)
    except RunConfigError:
        raise
    except ValueError as exc:
        raise RunConfigError(str(exc)) from exc
    duration = config.duration_s if config.duration_s is not None else setup.duration_s
    check_size(config, duration, simulation.control_period_s, simulation.n_substeps)
    log_poses = config.record and config.write
    if directory is None:
        log = simulation.run(duration, log_poses=log_poses, progress=progress)
        series, metrics, wall = _measure(config, setup, log, run_id, start)
        return RunResult(config=config, metrics=metrics, series=series, log=log, out_dir=None, wall_s=wall,
                         run_id=run_id, notes=_notes(config, setup, metrics))
    log = None
    with directory as tmp:
        try:
            log = simulation.run(duration, log_poses=log_poses, progress=progress)
            series, metrics, wall = _measure(config, setup, log, run_id, start)
            _write_files(tmp, directory.target, _output_files(config, setup, log, series, metrics, run_id=run_id))
            directory.commit()
        except KeyboardInterrupt as exc:
            signum = getattr(exc, "signum", 2)
            done = log if log is not None else _log_so_far(exc.__traceback__, simulation)
            simulated = float(done.t[-1] - done.t[0]) if done is not None and len(done.t) else 0.0
            partial = error = None
            if config.keep_partial and not directory.committed:
                try:
                    partial = _keep_partial(directory, tmp, config, setup, done, run_id, signum)
                except OutputError as out_exc:
                    error = str(out_exc)
            raise RunInterrupted(signum, run_id=run_id, simulated_s=simulated, out_dir=directory.target,
                                 committed=directory.committed, partial_dir=partial, partial_error=error) from None
    return RunResult(config=config, metrics=metrics, series=series, log=log, out_dir=directory.target, wall_s=wall,
                     run_id=run_id, notes=_notes(config, setup, metrics))


def _measure(config: RunConfig, setup: Setup, log: SimulationLog, run_id: str, start: float):
    series = config.system.signals.series_from_log(log)
    metrics = _identified(run_metrics(config, setup, log, series), run_id, partial=False)
    wall = time.perf_counter() - start
    metrics["wall_s"] = wall
    metrics["real_time_factor"] = metrics["duration_s"] / wall if wall > 0 else float("nan")
    return series, metrics, wall


def _identified(metrics: dict, run_id: str, *, partial: bool) -> dict:
    """``metrics`` with ``run_id`` and ``partial`` after the seed."""
    out: dict = {}
    for key, value in metrics.items():
        out[key] = value
        if key == "seed":
            out["run_id"] = run_id
            out["partial"] = partial
    out.setdefault("run_id", run_id)
    out.setdefault("partial", partial)
    return out


def _notes(config: RunConfig, setup: Setup, metrics: dict) -> tuple[str, ...]:
    """A short run's null metrics, named (the windows they need lie beyond its end)."""
    if config.duration_s is None or config.duration_s >= setup.duration_s:
        return ()
    null = [k for k, v in metrics.items() if isinstance(v, float) and not math.isfinite(v)]
    if not null:
        return ()
    shown = ", ".join(null[:6]) + (f" and {len(null) - 6} more" if len(null) > 6 else "")
    return (f"{len(null)} metrics are null ({shown}): duration {config.duration_s:g} s is shorter than "
            f"{config.scenario}'s {setup.duration_s:g} s, which their windows need",)


def _log_so_far(tb, simulation: Simulation) -> SimulationLog | None:
    """The samples :meth:`Simulation.run` had logged when an interrupt unwound it.

    Read from the interrupted frame's locals (the loop keeps its arrays
    local): samples ``0 .. k-1`` are complete.  ``None`` if the loop had not
    started or its locals are not the expected ones.
    """
    code = Simulation.run.__code__
    while tb is not None and tb.tb_frame.f_code is not code:
        tb = tb.tb_next
    if tb is None:
        return None
    f = dict(tb.tb_frame.f_locals)
    try:
        n = int(f["k"])
        t_log, truth, commands, poses = f["t_log"], f["truth"], f["commands"], f["poses"]
        rec_rows, rec_keys = f["rec_rows"][:n], tuple(f["rec_keys"])
        table = np.asarray(rec_rows, dtype=float).reshape(len(rec_rows), len(rec_keys))
        return SimulationLog(
            t=t_log[:n].copy(), truth=truth[:n].copy(), truth_names=tuple(f["truth_names"]),
            commands=commands[:n].copy(), command_names=tuple(f["command_names"]),
            measurements=list(f["meas_log"][:n]),
            controller={name: table[:, j].copy() for j, name in enumerate(rec_keys)},
            poses=None if poses is None else poses[:n].copy(),
            control_period_s=simulation.control_period_s,
            timestep_s=float(simulation.plant.model.opt.timestep),
        )
    except (KeyError, TypeError, ValueError):
        return None


def _keep_partial(directory: RunDirectory, tmp: Path, config: RunConfig, setup: Setup, log: SimulationLog | None,
                  run_id: str, signum: int) -> Path | None:
    """Write what was simulated into ``tmp`` and keep it as ``<target>.partial-<id>``."""
    import signal

    for entry in tmp.iterdir():  # whatever an interrupted write had finished
        entry.unlink()
    n = 0 if log is None else len(log.t)
    metrics: dict = {"scenario": config.scenario, "system": config.system.name, "controller": config.controller,
                     "seed": config.seed}
    files = []
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        if n >= 1:
            series = config.system.signals.series_from_log(log)
            try:
                metrics = run_metrics(config, setup, log, series)
            except Exception:  # a window the short log does not reach; the identity is enough
                pass
            table = config.system.signals
            columns = table.csv_columns(series)
            files = [("timeseries.csv", lambda p: write_csv(p, columns, series)),
                     ("columns.json", lambda p: write_json(p, table.column_docs(columns)))]
        metrics = _identified(metrics, run_id, partial=True)
        try:
            by = signal.Signals(signum).name
        except ValueError:
            by = str(signum)
        metrics.update({"interrupted_by": by, "samples": n, "simulated_s": float(log.t[-1] - log.t[0]) if n else 0.0})
        files.append(("metrics.json", lambda p: write_json(p, metrics)))
        _write_files(tmp, directory.partial_path, files)
    return directory.keep_partial()


def run_metrics(config: RunConfig, setup: Setup, log: SimulationLog, series: dict) -> dict:
    """``metrics.json`` without the wall-clock entries: the run's identity, then the scenario's metrics."""
    metrics: dict = {
        "scenario": config.scenario,
        "system": config.system.name,
        "controller": setup.controller_name,
        "gains": setup.info.get("gains"),
        "seed": config.seed,
    }
    metrics.update(dataclasses.asdict(config.plant))
    metrics.update({
        "duration_s": float(series["t"][-1] - series["t"][0]),
        "timestep_s": log.timestep_s,
        "control_period_s": log.control_period_s,
    })
    metrics.update({k: v for k, v in setup.info.items() if k != "gains"})
    # A window the run does not reach gives NaN (reported as a note), not a warning per window.
    with warnings.catch_warnings(), np.errstate(invalid="ignore", divide="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        metrics.update(setup.metrics(series))
    return metrics


def _output_files(config: RunConfig, setup: Setup, log: SimulationLog, series: dict, metrics: dict, *,
                  run_id: str | None = None) -> list[tuple[str, Callable[[Path], Any]]]:
    """(file name, writer) of every file of a run, in writing order."""
    table = config.system.signals
    columns = table.csv_columns(series)
    files: list[tuple[str, Callable[[Path], Any]]] = [
        ("timeseries.csv", lambda p: write_csv(p, columns, series)),
        ("columns.json", lambda p: write_json(p, table.column_docs(columns))),
        ("metrics.json", lambda p: write_json(p, metrics)),
    ]
    if config.record:
        files.append(("recording.rrd",
                      lambda p: write_run_recording(p, config, setup, log, series, recording_id=run_id)))
    return files


#: A recording is not started with less free space than this: Rerun's file
#: sink can hang (rerun-sdk 0.41) when the disk is full as the file opens.
MIN_FREE_FOR_RECORDING = 1 << 20


def _write_files(directory: Path, shown: Path, files) -> None:
    """Write ``files`` into ``directory``; an I/O failure is an :class:`OutputError` naming ``shown/<file>``."""
    for name, write in files:
        try:
            if name.endswith(".rrd") and shutil.disk_usage(directory).free < MIN_FREE_FOR_RECORDING:
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            write(directory / name)
        except OSError as exc:
            raise OutputError(f"cannot write {os_error_text(exc, shown / name)}{low_space_note(directory)}") from None
        except RuntimeError as exc:  # Rerun's file writer (e.g. "File-writer thread shut down prematurely")
            first = " ".join(str(exc).split("\n", 1)[0].split()) or type(exc).__name__
            raise OutputError(f"cannot write {shown / name}: the Rerun file writer failed ({first})"
                              f"{low_space_note(directory)}") from None


def write_outputs(out_dir: Path, config: RunConfig, setup: Setup, log: SimulationLog, series: dict,
                  metrics: dict) -> None:
    """``timeseries.csv``, its ``columns.json`` (unit and description of every column, from the
    signal table), ``metrics.json`` and (if ``config.record``) ``recording.rrd``, straight into
    ``out_dir`` (each file atomically; :func:`run` writes the directory as a whole)."""
    for name, write in _output_files(config, setup, log, series, metrics, run_id=metrics.get("run_id")):
        write(Path(out_dir) / name)


def write_run_recording(path: Path, config: RunConfig, setup: Setup, log: SimulationLog, series: dict, *,
                        recording_id: str | None = None) -> Path:
    """The run's Rerun recording (scene, the table's plots, the system's points)."""
    from scenarios.recording import plot_series, write_recording

    system = config.system
    extra = setup.scene(series) if setup.scene is not None else {}
    return write_recording(
        path,
        model=setup.plant.model,
        log=log,
        table=system.signals,
        series=plot_series(system.signals, series),
        recording_name=f"{config.scenario}-{setup.controller_name}",
        recording_id=recording_id,
        body_entities=system.body_entities,
        body_patterns=system.body_patterns,
        camera=system.camera,
        scene_name=system.scene_name,
        **extra,
    )


def replace(config: RunConfig, **changes) -> RunConfig:
    """``dataclasses.replace`` for :class:`RunConfig` (validates again)."""
    return dataclasses.replace(config, **changes)
