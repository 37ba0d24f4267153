"""Running a scenario: build, simulate, measure, write.

``run(config) -> RunResult`` is the importable entry point behind
``python -m scenarios run NAME``.  Nothing happens at import time.  The
runner knows systems only through :class:`scenarios.system.System`: the
signal table makes the series, the CSV and the recording.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from scenarios.loop import Simulation, SimulationLog
from scenarios.output import prepare_out_dir, write_csv, write_json
from scenarios.system import Setup, System, coerce_options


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
        Output directory; default ``runs/<scenario>-<controller>``.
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
    """What a run produced."""

    config: RunConfig
    metrics: dict
    series: dict
    log: SimulationLog
    out_dir: Path | None
    wall_s: float


def run(config: RunConfig, *, progress: Callable[[float], None] | None = None) -> RunResult:
    """Build the scenario, simulate it, compute its metrics and write its outputs."""
    from scenarios.registry import SCENARIOS

    system = config.system
    scenario = SCENARIOS[config.scenario]
    out_dir = prepare_out_dir(config.resolved_out_dir) if config.write else None
    start = time.perf_counter()
    setup: Setup = scenario.setup(config)
    simulation = Simulation(setup.plant, setup.sensors, setup.controller)
    duration = config.duration_s if config.duration_s is not None else setup.duration_s
    log = simulation.run(duration, log_poses=config.record and config.write, progress=progress)
    series = system.signals.series_from_log(log)
    metrics = run_metrics(config, setup, log, series)
    wall = time.perf_counter() - start
    metrics["wall_s"] = wall
    metrics["real_time_factor"] = metrics["duration_s"] / wall if wall > 0 else float("nan")
    if out_dir is not None:
        write_outputs(out_dir, config, setup, log, series, metrics)
    return RunResult(config=config, metrics=metrics, series=series, log=log, out_dir=out_dir, wall_s=wall)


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
    metrics.update(setup.metrics(series))
    return metrics


def write_outputs(out_dir: Path, config: RunConfig, setup: Setup, log: SimulationLog, series: dict,
                  metrics: dict) -> None:
    """``timeseries.csv``, its ``columns.json`` (unit and description of every column, from the
    signal table), ``metrics.json`` and (if ``config.record``) ``recording.rrd``."""
    table = config.system.signals
    columns = table.csv_columns(series)
    write_csv(out_dir / "timeseries.csv", columns, series)
    write_json(out_dir / "columns.json", table.column_docs(columns))
    write_json(out_dir / "metrics.json", metrics)
    if config.record:
        write_run_recording(out_dir / "recording.rrd", config, setup, log, series)


def write_run_recording(path: Path, config: RunConfig, setup: Setup, log: SimulationLog, series: dict) -> Path:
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
        body_entities=system.body_entities,
        body_patterns=system.body_patterns,
        camera=system.camera,
        scene_name=system.scene_name,
        **extra,
    )


def replace(config: RunConfig, **changes) -> RunConfig:
    """``dataclasses.replace`` for :class:`RunConfig` (validates again)."""
    return dataclasses.replace(config, **changes)

