"""Replaying a run from its directory: the model posed again at every control sample.

A run directory stores the run's series (``timeseries.csv``), metrics and
its Rerun recording, but not the joint positions needed to pose the MuJoCo
model again.  The run is deterministic, so :func:`replay` builds it once
more through its scenario's setup from what ``metrics.json`` records
(scenario, controller, seed, the gain set, derivative scheme and
adaptation where the system declares them, the plant options and the
scenario options it names), simulates it and logs ``qpos`` per control
sample.  The replay is checked against every column of the run's own
``timeseries.csv`` and refused when they differ: the refusal names the
library versions that differ from the run's (``metrics.json`` records
them, :func:`scenarios.numerics.library_versions`), else the options that
``metrics.json`` does not record.  Nothing
here knows a system: everything comes from the
:class:`scenarios.system.System` the run's scenario belongs to.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


class ReplayError(RuntimeError):
    """A run that cannot be replayed (unreadable, unknown, or its replay differs from its CSV)."""


@dataclass(frozen=True)
class Replay:
    """A run simulated again.

    Attributes
    ----------
    model : mujoco.MjModel
    t : ndarray, shape (n,)
        Sample times (s).
    qpos : ndarray, shape (n, nq)
        Joint positions at the samples.
    metrics : dict
        The run's ``metrics.json``.
    camera : str
        The system's camera axis.
    max_error : float or None
        Largest difference from the run's ``timeseries.csv`` over its
        columns (:func:`csv_difference`); None when not checked.
    worst_column : str or None
        The column it was found in.
    """

    model: object
    t: np.ndarray
    qpos: np.ndarray
    metrics: dict
    camera: str = "+y"
    max_error: float | None = None
    worst_column: str | None = None


#: metrics.json keys that record a scenario option under another name.
OPTION_ALIASES = {"sensor_noise_scale": "noise_scale"}


def _settings_from_metrics(system, controller: str, metrics: dict) -> tuple[object, str]:
    """The controller settings ``metrics.json`` describes, and a note when its gain label is not a set's name.

    The gain set is passed by name when it is one the system's ``--gains``
    takes (or a name its ``settings`` accepts, e.g. a gain-set file); a
    label the system records for its one set (a description, not a name)
    gives the system's default.  The derivative scheme and the adaptation
    are passed where the system declares them.
    """
    extra: dict = {}
    if system.derivative_schemes and metrics.get("derivatives") in system.derivative_schemes:
        extra["derivatives"] = metrics["derivatives"]
    if controller in system.adaptive_controllers and metrics.get("adapt") is True:
        extra["adapt"] = True
    gains = metrics.get("gains")
    if system.settings is None or (gains is None and not extra):
        return None, ""
    if gains is None or gains in system.gain_sets:
        return system.settings(controller, gains, **extra), ""
    # Not a named set: only a gain file (a regular .toml file) is read; any other text is not a path to open.
    if not (isinstance(gains, str) and gains.endswith(".toml") and Path(gains).is_file()
            and not Path(gains).is_symlink()):
        return system.settings(controller, None, **extra), f"gains {str(gains)[:60]!r} replayed as the system's default set"
    try:
        return system.controller_settings(controller, gains, **extra), ""
    except (ValueError, TypeError, OSError):
        note = f"gains {gains!r} replayed as the system's default set"
        return system.settings(controller, None, **extra), note


def config_from_metrics(metrics: dict):
    """The :class:`scenarios.runner.RunConfig` that ``metrics.json`` describes (no files written).

    Returns
    -------
    config : RunConfig
    note : str
        Empty, or what the replay had to assume: the options ``metrics.json``
        does not record (replayed at their defaults) and a gain label that
        is not a set's name.
    """
    import dataclasses

    from scenarios.registry import SCENARIOS, system_of
    from scenarios.runner import RunConfig

    name = metrics.get("scenario")
    if name not in SCENARIOS:
        raise ReplayError(f"metrics.json names no known scenario ({name!r})")
    system = system_of(name)
    scenario = SCENARIOS[name]
    plant = {f.name: metrics[f.name] for f in dataclasses.fields(system.plant_options) if f.name in metrics}
    assumed = [f.name for f in dataclasses.fields(system.plant_options) if f.name not in metrics]
    options = {}
    for f in dataclasses.fields(scenario.options):
        key = f.name if f.name in metrics else OPTION_ALIASES.get(f.name)
        if key in metrics and metrics[key] is not None:
            options[f.name] = metrics[key]
        else:
            assumed.append(f.name)
    controller = metrics.get("controller")
    if not scenario.closed_loop or controller not in system.controllers:
        controller = None
    try:
        settings, gains_note = (None, "") if controller is None else _settings_from_metrics(system, controller,
                                                                                              metrics)
        if not isinstance(metrics.get("duration_s"), (int, float)) or isinstance(metrics.get("duration_s"), bool):
            raise ValueError(f"duration_s must be a number, got {metrics.get('duration_s')!r}")
        config = RunConfig(name, controller=controller, duration_s=float(metrics["duration_s"]),
                           seed=int(metrics.get("seed", 0)), record=False, write=False, plant=plant, options=options,
                           settings=settings)
    except (KeyError, TypeError, ValueError) as exc:
        raise ReplayError(f"cannot rebuild the run from metrics.json: {' '.join(str(exc).split())}") from exc
    notes = ([f"options not recorded, replayed at their defaults: {', '.join(assumed)}"] if assumed else [])
    notes += [gains_note] if gains_note else []
    return config, "; ".join(notes)


def replay(run_dir: Path, *, check: bool = True, tolerance: float = 1e-6) -> Replay:
    """Simulate the run of ``run_dir`` again and log ``qpos`` per control sample.

    Parameters
    ----------
    run_dir : Path
        A run directory (``metrics.json``, ``timeseries.csv``).
    check : bool
        Compare the replay with ``timeseries.csv`` (:func:`csv_difference`)
        and raise :class:`ReplayError` when it differs by more than
        ``tolerance``.
    tolerance : float
        Largest difference allowed, relative to each column's magnitude
        (at least 1); the CSV prints 12 significant digits.

    Returns
    -------
    Replay
    """
    from scenarios.loop import Simulation
    from scenarios.registry import SCENARIOS

    run_dir = Path(run_dir)
    path = run_dir / "metrics.json"
    try:
        metrics = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ReplayError(f"cannot read {path}: {exc}") from exc
    if not isinstance(metrics, dict):
        raise ReplayError(f"{path} is not a JSON object")
    config, note = config_from_metrics(metrics)
    system = config.system
    try:
        setup = SCENARIOS[config.scenario].setup(config)
    except ValueError as exc:
        raise ReplayError(f"cannot rebuild the run from metrics.json: {' '.join(str(exc).split())}") from exc
    sim = Simulation(setup.plant, setup.sensors, setup.controller)
    from scenarios.runner import RunConfigError, check_size

    try:
        check_size(config, config.duration_s, sim.control_period_s, sim.n_substeps)
    except RunConfigError as exc:
        raise ReplayError(f"cannot rebuild the run from metrics.json: {' '.join(str(exc).split())}") from None
    qpos_log: list[np.ndarray] = []
    data = setup.plant.data
    original = setup.plant.truth

    def truth():  # log qpos with each sample's ground truth (the loop's one hook per sample)
        qpos_log.append(data.qpos.copy())
        return original()

    setup.plant.truth = truth
    log = sim.run(config.duration_s)
    qpos = np.asarray(qpos_log)
    err, worst = None, None
    csv = run_dir / "timeseries.csv"
    if check and csv.exists():
        err, worst = csv_difference(csv, system.signals.series_from_log(log))
        if err > tolerance:
            raise ReplayError(f"the replay of {run_dir} differs from its timeseries.csv ({worst!r} by {err:.3g}):"
                              f" {_cause(metrics, note)}")
    return Replay(setup.plant.model, log.t, qpos, metrics, system.camera, err, worst)


def _cause(metrics: dict, note: str | None) -> str:
    """Why a replay differs from its run: the library versions that changed, else unrecorded options."""
    from scenarios.numerics import version_differences

    changed = version_differences(metrics.get("versions"))
    if changed:
        return ("the run was made with other library versions: " + ", ".join(changed)
                + "; install the run's versions (pip install -c constraints.txt -e .) or run it again here")
    cause = "the run used options that metrics.json does not record"
    if "versions" not in metrics:
        cause += " or other library versions (its metrics.json records none)"
    return cause + (f" ({note})" if note else "")


def csv_difference(csv: Path, series: dict) -> tuple[float, str | None]:
    """Largest difference between ``series`` and the columns of ``csv`` they share.

    Each column's largest absolute difference is divided by
    ``max(1, max |column|)``; a sample count that differs, or NaN against a
    number, is ``inf``.

    Returns
    -------
    difference : float
    column : str or None
        Where it is largest.
    """
    table = np.genfromtxt(csv, delimiter=",", names=True, ndmin=1)
    names = table.dtype.names or ()
    worst, where = 0.0, None
    for name in names:
        if name not in series:
            continue
        a, b = np.asarray(table[name], dtype=float), np.asarray(series[name], dtype=float)
        if a.shape != b.shape:
            return math.inf, name
        nan_a, nan_b = np.isnan(a), np.isnan(b)
        if np.any(nan_a != nan_b):
            return math.inf, name
        if np.all(nan_a):
            continue
        scale = max(1.0, float(np.nanmax(np.abs(a))))
        diff = float(np.nanmax(np.abs(a - b))) / scale
        if not diff <= worst:
            worst, where = diff, name
    return worst, where
