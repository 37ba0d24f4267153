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

Size of a run: the log is kept in memory, in arrays (about 8 bytes per
logged value per control sample: ~0.9 kB for the boom at N = 9, ~0.45 MB
per simulated second); the recording's body poses are not kept but streamed
into the recording as the run goes (:class:`scenarios.recording.RecordingWriter`),
and the CSV is written in chunks.  A run has at most
:data:`MAX_SAMPLES` control samples (600 s at 500 Hz, about 300 MB) and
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
import threading
import time
import uuid
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from scenarios.loop import CHUNK_SAMPLES, Simulation, SimulationLog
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
    periods = duration_s / period  # a float: 1e308 s is a number of samples too large for float(int)
    if not math.isfinite(periods) or periods + 1 > MAX_SAMPLES or periods * n_substeps > MAX_PHYSICS_STEPS:
        count = f"{round(periods) + 1:,}" if periods < 1e12 else f"{periods:.3g}"
        hint = "" if given else "; give a shorter duration"
        raise RunConfigError(
            f"{what} is {count} control samples at {1.0 / period:g} Hz; {allowed} ({limits}){hint}", option=option
        )
    return round(periods) + 1


def run(config: RunConfig, *, progress: Callable[[float], None] | None = None,
        chunk_samples: int = CHUNK_SAMPLES) -> RunResult:
    """Build the scenario, simulate it, compute its metrics and write its outputs.

    ``chunk_samples``: control samples per chunk of the streamed outputs (the
    recording's poses, the CSV's rows); the files do not depend on it.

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
    if directory is None:
        loop_start = time.perf_counter()
        log = simulation.run(duration, progress=progress, chunk_samples=chunk_samples)
        loop = (loop_start, time.perf_counter())
        series, metrics, wall = _measure(config, setup, log, run_id, start, loop)
        return RunResult(config=config, metrics=metrics, series=series, log=log, out_dir=None, wall_s=wall,
                         run_id=run_id, notes=_notes(config, setup, metrics))
    log = None
    writer = None
    try:
        return _run_into(directory, config, setup, simulation, duration, run_id, start, progress, chunk_samples)
    except RunInterrupted:
        raise
    except KeyboardInterrupt as exc:  # outside the simulation and the writing: the lock, after the swap
        signum = getattr(exc, "signum", 2)
        if not directory.entered:
            raise  # nothing was opened: "nothing written" is true
        raise RunInterrupted(signum, run_id=run_id, simulated_s=duration if directory.committed else 0.0,
                             out_dir=directory.target, committed=directory.committed) from None


def _run_into(directory: RunDirectory, config: RunConfig, setup: Setup, simulation: Simulation, duration: float,
              run_id: str, start: float, progress, chunk_samples: int) -> RunResult:
    """The part of :func:`run` inside the run directory's lock."""
    log = None
    writer = None
    with directory as tmp:
        try:
            if config.record:
                # Opened before the loop: the body poses go into it chunk by chunk instead of memory.
                writer = open_run_recording(tmp / "recording.rrd", config, setup, recording_id=run_id,
                                            shown=directory.target / "recording.rrd", chunk_rows=chunk_samples)
            loop_start = time.perf_counter()
            log = simulation.run(duration, progress=progress, chunk_samples=chunk_samples,
                                 pose_sink=writer.poses if writer is not None else None)
            loop = (loop_start, time.perf_counter())
            series, metrics, wall = _measure(config, setup, log, run_id, start, loop)
            _write_files(tmp, directory.target, _output_files(config, setup, log, series, metrics, run_id=run_id,
                                                              writer=writer, chunk_samples=chunk_samples))
            directory.commit()
        except BaseException as exc:
            if writer is not None:
                writer.abort()  # the stream closed and its file gone before anything else touches tmp
            if not isinstance(exc, KeyboardInterrupt):
                raise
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
        return RunResult(config=config, metrics=metrics, series=series, log=log, out_dir=directory.target,
                         wall_s=wall, run_id=run_id, notes=_notes(config, setup, metrics))


def _measure(config: RunConfig, setup: Setup, log: SimulationLog, run_id: str, start: float,
             loop: tuple[float, float]):
    """The series and the metrics with how the run went: ``wall_s`` (set-up, loop and metrics, from
    :func:`run`'s start), ``real_time_factor`` (simulated time over ``wall_s``), ``setup_s`` (building the
    scenario and opening the recording, before the first step), ``loop_real_time_factor`` (simulated
    time over the loop's wall time alone) and ``versions`` (:func:`scenarios.numerics.library_versions`)."""
    from scenarios.numerics import library_versions

    series = config.system.signals.series_from_log(log)
    metrics = _identified(run_metrics(config, setup, log, series), run_id, partial=False)
    wall = time.perf_counter() - start
    loop_s = loop[1] - loop[0]
    metrics["wall_s"] = wall
    metrics["real_time_factor"] = metrics["duration_s"] / wall if wall > 0 else float("nan")
    metrics["setup_s"] = loop[0] - start
    metrics["loop_real_time_factor"] = metrics["duration_s"] / loop_s if loop_s > 0 else float("nan")
    metrics["versions"] = dict(library_versions())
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

    Read from the interrupted frame's locals (the loop keeps its log builder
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
        return f["builder"].log(n, copy=True)
    except (KeyError, TypeError, ValueError, AttributeError):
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
    # A sweep's default goal: every logged series finite (a system may define its own, narrower check).
    metrics.setdefault("finite", bool(all(np.all(np.isfinite(v)) for v in series.values()
                                          if isinstance(v, np.ndarray) and v.dtype.kind == "f")))
    return metrics


def _output_files(config: RunConfig, setup: Setup, log: SimulationLog, series: dict, metrics: dict, *,
                  run_id: str | None = None, writer=None,
                  chunk_samples: int = CHUNK_SAMPLES) -> list[tuple[str, Callable[[Path], Any]]]:
    """(file name, writer) of every file of a run, in writing order.

    ``writer``: the run's :class:`scenarios.recording.RecordingWriter` if the
    recording was opened before the loop (its poses streamed), finished here.
    """
    table = config.system.signals
    columns = table.csv_columns(series)
    files: list[tuple[str, Callable[[Path], Any]]] = [
        ("timeseries.csv", lambda p: write_csv(p, columns, series, chunk_rows=chunk_samples)),
        ("columns.json", lambda p: write_json(p, table.column_docs(columns))),
        ("metrics.json", lambda p: write_json(p, metrics)),
    ]
    if config.record:
        files.append(("recording.rrd",
                      lambda p: write_run_recording(p, config, setup, log, series, recording_id=run_id,
                                                    writer=writer)))
    return files


#: A recording is not started with less free space than this: Rerun's file
#: sink can hang (rerun-sdk 0.41) when the disk is full as the file opens.
MIN_FREE_FOR_RECORDING = 1 << 20


def _output_error(exc: BaseException, directory: Path, shown: Path) -> OutputError | None:
    """The :class:`OutputError` naming ``shown`` for an I/O failure writing into ``directory``, or None."""
    if isinstance(exc, OSError):
        return OutputError(f"cannot write {os_error_text(exc, shown)}{low_space_note(directory)}")
    reason = getattr(exc, "reason", None)  # scenarios.recording.RecordingFailed: the free space already named
    if isinstance(exc, RuntimeError) and reason is not None:
        return OutputError(f"cannot write {shown}: {reason}")
    if isinstance(exc, RuntimeError):  # Rerun's file writer (e.g. "File-writer thread shut down prematurely")
        first = " ".join(str(exc).split("\n", 1)[0].split()) or type(exc).__name__
        return OutputError(f"cannot write {shown}: the Rerun file writer failed ({first})"
                           f"{low_space_note(directory)}")
    return None


def _write_files(directory: Path, shown: Path, files) -> None:
    """Write ``files`` into ``directory``; an I/O failure is an :class:`OutputError` naming ``shown/<file>``.

    With a recording among them, the CSV is written by a second thread
    meanwhile: its formatting (:mod:`scenarios._csvformat`) and Rerun's
    writer both run without the GIL, so the two overlap on two cores (the
    bytes of each file are the same either way).  Every file is written
    (or has failed) before this returns; the first failure is raised.
    """

    def write_one(name, write):
        try:
            if name.endswith(".rrd") and shutil.disk_usage(directory).free < MIN_FREE_FOR_RECORDING:
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            write(directory / name)
        except (OSError, RuntimeError) as exc:
            raise _output_error(exc, directory, shown / name) from None

    files = list(files)
    names = [name for name, _ in files]
    if "timeseries.csv" not in names or not any(n.endswith(".rrd") for n in names):
        for name, write in files:
            write_one(name, write)
        return
    csv = files.pop(names.index("timeseries.csv"))
    failed: list[BaseException] = []

    def background() -> None:
        try:
            write_one(*csv)
        except BaseException as exc:  # re-raised by the caller's thread below
            failed.append(exc)

    thread = threading.Thread(target=background, name="write-csv")
    thread.start()
    try:
        for name, write in files:
            write_one(name, write)
    finally:
        thread.join()
    if failed:
        raise failed[0]


def write_outputs(out_dir: Path, config: RunConfig, setup: Setup, log: SimulationLog, series: dict,
                  metrics: dict) -> None:
    """``timeseries.csv``, its ``columns.json`` (unit and description of every column, from the
    signal table), ``metrics.json`` and (if ``config.record``) ``recording.rrd``, straight into
    ``out_dir`` (each file atomically; :func:`run` writes the directory as a whole)."""
    for name, write in _output_files(config, setup, log, series, metrics, run_id=metrics.get("run_id")):
        write(Path(out_dir) / name)


def _recording_keywords(config: RunConfig, setup: Setup) -> dict:
    system = config.system
    return dict(model=setup.plant.model, table=system.signals,
                recording_name=f"{config.scenario}-{setup.controller_name}",
                body_entities=system.body_entities, body_patterns=system.body_patterns,
                camera=system.camera, scene_name=system.scene_name)


def open_run_recording(path: Path, config: RunConfig, setup: Setup, *, recording_id: str | None = None,
                       shown: Path | None = None, chunk_rows: int = CHUNK_SAMPLES):
    """The run's recording opened before its loop (a :class:`scenarios.recording.RecordingWriter`:
    pass its ``poses`` as the loop's ``pose_sink``, then :func:`write_run_recording` with it).

    An I/O failure is an :class:`OutputError` naming ``shown`` (default ``path``).
    """
    from scenarios.recording import RecordingWriter

    path = Path(path)
    try:
        if shutil.disk_usage(path.parent).free < MIN_FREE_FOR_RECORDING:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return RecordingWriter(path, recording_id=recording_id, chunk_rows=chunk_rows,
                               **_recording_keywords(config, setup))
    except (OSError, RuntimeError) as exc:
        raise _output_error(exc, path.parent, shown if shown is not None else path) from None


def write_run_recording(path: Path, config: RunConfig, setup: Setup, log: SimulationLog, series: dict, *,
                        recording_id: str | None = None, writer=None) -> Path:
    """The run's Rerun recording (scene, the table's plots, the system's points).

    With ``writer`` (from :func:`open_run_recording`, the poses already
    streamed into it), the recording is finished; else written whole from
    ``log`` (its poses, if it kept them).
    """
    from scenarios.recording import plot_series, write_recording

    system = config.system
    extra = setup.scene(series) if setup.scene is not None else {}
    if writer is not None:
        if Path(path) != writer.path:
            raise ValueError(f"the recording was opened as {writer.path}, not {path}")
        # The series are given, so the writer need not derive them from the log again (same content:
        # the log's plotted series are these).
        return writer.finish(t=log.t, series=plot_series(system.signals, series), **extra)
    return write_recording(path, log=log, series=plot_series(system.signals, series), recording_id=recording_id,
                           **_recording_keywords(config, setup), **extra)


def replace(config: RunConfig, **changes) -> RunConfig:
    """``dataclasses.replace`` for :class:`RunConfig` (validates again)."""
    return dataclasses.replace(config, **changes)
