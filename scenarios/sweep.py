"""Parameter sweeps and Monte Carlo robustness runs on Dask distributed: ``python -m scenarios sweep``.

A :class:`SweepSpec` (a TOML file, a shipped spec name, or the same as a
Python object) names a scenario, its controller(s) and, for each parameter, a
list of values (a grid) or a distribution (Monte Carlo).  The variants are

    controllers × (grid points, cartesian product) × samples

(``samples`` only when the spec has a distribution; a pure grid has one
sample per point).  The plant variant ``k`` (grid point, sample) is shared by
every controller, so VDC and P meet the same perturbed plants.

Seeds.  Plant variant ``k`` draws its distributed parameters, and its run
seed (sensor noise and biases), from child ``k`` of
``numpy.random.SeedSequence(spec.seed).spawn(K)``: a variant's values do not
depend on how many workers run it, or in which order.

Parameter names (stable; an unknown name is a one-line error, listing the known ones, before anything
runs): every field of the system's plant options, of the scenario's options and of each controller's
settings, found in the system's declaration alone (:mod:`scenarios.parameters`):

=============================================  ===============================================================
``plant.<field>``                              a field of the system's plant options, e.g. ``plant.tip_mass_kg``
``options.<field>``                            the scenario's options, e.g. ``options.sensor_noise_scale``
``<controller>.<path>``                        a field of the controller's settings, nested dataclasses
                                               walked: ``systems.boom.controllers.vdc.gains.k_mb``, ``p.gains.kp_v_per_m``; the short
                                               ``vdc.k_mb`` where the leaf's name is unique in the settings
``run.duration_s``                             simulated time (s)
``run.adapt``                                  the controller's parameter adaptation (``--adapt``), bool
``debug.fail``                                 a truthy value makes the variant raise (tests)
=============================================  ===============================================================

and the aliases a system declares (``System.sweep.aliases``; the boom's ``hydraulics.*`` and
``geometry.*`` for its plant perturbations, ``plant.structural_damping_scale``).  A controller's parameters
apply to its own rows only.  Values are coerced to the field's type (an integral float to an integer
field; a distribution's draw for an integer field is rounded); the dataclasses check the ranges.

Spec file (TOML)::

    name = "example"
    scenario = "measurement1"
    controllers = ["vdc", "p"]
    samples = 8                 # Monte Carlo draws per grid point
    seed = 1
    duration_s = 13.0           # optional: the scenario's own by default
    gains = { vdc = "tuned" }   # optional: a gain set name or a gain-set file per controller

    [parameters]
    "plant.tip_mass_kg" = { dist = "uniform", low = 30.0, high = 90.0 }
    "hydraulics.bulk_modulus_pa" = { dist = "loguniform", low = 0.6e9, high = 1.8e9 }
    "options.sensor_noise_scale" = { dist = "normal", mean = 1.0, std = 0.3, low = 0.0, high = 2.0 }
    "plant.segments" = [6, 9]   # a grid
    "options.path_order" = 7    # a constant

    [goals]                     # optional; default: the system's (System.sweep.goals), else finite = true
    final_boom_angle_error_deg = { abs_max = 0.1 }

``controllers`` defaults to the system's default controller.  A normal
distribution with bounds is clipped to them.

Outputs in ``--out DIR``: ``results.csv`` (one row per variant, sorted by
variant: its index, controller, plant variant, seed, status, ``pass``, the
goals it missed, the error if it raised, its wall time, its parameters, its
metrics; one column per parameter, named as the spec names it: a metric that
only repeats a parameter's value in every row, the run's echo of its
configuration such as ``tip_mass_kg`` and ``plant_tip_mass_kg`` for
``plant.tip_mass_kg``, is left out; a cell without a value — a metric not
reported, null or NaN, no missed goal, no error — is ``nan``, never empty,
so that ``pandas.read_csv`` reads every such cell as NaN), ``results.jsonl`` (the rows in the order they finished, appended as
they finish; ``--resume`` reads it), ``spec.json``, ``summary.json`` (pass
rates per controller and goal, metric quantiles, the worst variants) and
``summary.png`` (needs the ``plot`` extra: each goal metric per controller and
against each numeric parameter, the goal's threshold drawn, every variant
green where it meets that goal and red where it misses it).
"""

from __future__ import annotations

import csv
import dataclasses
import hashlib
import itertools
import json
import math
import os
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

#: Directory of the shipped specs (``python -m scenarios sweep robustness``).
SPECS_DIR = Path(__file__).resolve().parent / "specs"

#: Goals of a spec that gives none, for a system that declares none (``System.sweep.goals``):
#: metric -> bounds.  ``abs_max``: |value| <= bound; ``max``/``min``: value <= / >= bound; ``equals``.
DEFAULT_GOALS: dict[str, dict[str, Any]] = {"finite": {"equals": True}}

#: Run metrics that depend on the wall clock or the run's identity, left out of the rows (only ``wall_s``,
#: the variant's own, is kept) so that the same spec gives the same table.
WALL_CLOCK_METRICS = frozenset({"run_id", "wall_s", "real_time_factor", "setup_s", "loop_real_time_factor"})

FIRST_COLUMNS = ("variant", "controller", "plant_variant", "sample", "seed", "status", "pass", "failed_goals",
                 "error", "wall_s")


def default_goals(scenario: str) -> dict[str, dict[str, Any]]:
    """The goals of a spec of ``scenario`` that gives none: its system's, else :data:`DEFAULT_GOALS`."""
    from scenarios.registry import system_of

    declared = system_of(scenario).sweep.goals
    return {k: dict(v) for k, v in (declared or DEFAULT_GOALS).items()}


class SpecError(ValueError):
    """A sweep specification that cannot be run (raised before anything runs; one line)."""


# -- the spec ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Grid:
    """A list of values: every one is run (cartesian product with the other grids)."""

    values: tuple

    def __post_init__(self) -> None:
        if not self.values:
            raise SpecError("a grid needs at least one value")


@dataclass(frozen=True)
class Distribution:
    """A Monte Carlo distribution: ``uniform`` / ``loguniform`` on [low, high], ``normal`` (mean, std) clipped
    to [low, high] if given."""

    dist: str
    low: float | None = None
    high: float | None = None
    mean: float | None = None
    std: float | None = None

    def __post_init__(self) -> None:
        def real(v):
            return v is not None and not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)

        if self.dist in ("uniform", "loguniform"):
            if not (real(self.low) and real(self.high) and self.low <= self.high):
                raise SpecError(f"{self.dist} needs finite low <= high, got low={self.low!r}, high={self.high!r}")
            if self.dist == "loguniform" and not self.low > 0:
                raise SpecError(f"loguniform needs low > 0, got {self.low!r}")
            if self.mean is not None or self.std is not None:
                raise SpecError(f"{self.dist} takes low and high, not mean/std")
        elif self.dist == "normal":
            if not (real(self.mean) and real(self.std) and self.std >= 0):
                raise SpecError(f"normal needs a finite mean and std >= 0, got mean={self.mean!r}, std={self.std!r}")
            for b in (self.low, self.high):
                if b is not None and not real(b):
                    raise SpecError(f"normal bounds must be finite, got {b!r}")
            if self.low is not None and self.high is not None and self.low > self.high:
                raise SpecError(f"normal bounds need low <= high, got {self.low!r} > {self.high!r}")
        else:
            raise SpecError(f"unknown distribution {self.dist!r}; known: uniform, normal, loguniform")

    def draw(self, rng: np.random.Generator) -> float:
        if self.dist == "uniform":
            return float(rng.uniform(self.low, self.high))
        if self.dist == "loguniform":
            return float(math.exp(rng.uniform(math.log(self.low), math.log(self.high))))
        value = float(rng.normal(self.mean, self.std))
        lo = -math.inf if self.low is None else self.low
        hi = math.inf if self.high is None else self.high
        return float(min(max(value, lo), hi))


@dataclass(frozen=True)
class SweepSpec:
    """A sweep: scenario, controllers, parameters (name → :class:`Grid` or :class:`Distribution`), samples, seed.

    ``controllers`` defaults to the system's default controller; ``gains``
    maps a controller to a gain-set name or gain-set file; ``goals`` maps a
    metric to its bounds (default: :func:`default_goals`, the system's).
    Validated on construction (names, distributions, every variant's values;
    :class:`SpecError`, one line).
    """

    scenario: str
    controllers: tuple[str, ...] | None = None
    parameters: tuple[tuple[str, Any], ...] = ()
    samples: int = 1
    seed: int = 0
    name: str = "sweep"
    duration_s: float | None = None
    gains: tuple[tuple[str, str], ...] = ()
    goals: tuple[tuple[str, tuple[tuple[str, Any], ...]], ...] | None = None

    def __post_init__(self) -> None:
        from scenarios.registry import SCENARIOS

        if self.scenario not in SCENARIOS:
            raise SpecError(f"unknown scenario {self.scenario!r}; known: {', '.join(SCENARIOS)}")
        from scenarios.registry import system_of

        system = system_of(self.scenario)
        if self.controllers is None:
            object.__setattr__(self, "controllers", (system.default_controller,))
        if isinstance(self.controllers, str):
            object.__setattr__(self, "controllers", (self.controllers,))
        object.__setattr__(self, "controllers", tuple(self.controllers))
        if isinstance(self.parameters, Mapping):
            object.__setattr__(self, "parameters", tuple(self.parameters.items()))
        params = []
        for key, value in self.parameters:
            params.append((str(key), _as_parameter(key, value)))
        object.__setattr__(self, "parameters", tuple(params))
        if isinstance(self.gains, Mapping):
            object.__setattr__(self, "gains", tuple(self.gains.items()))
        if isinstance(self.goals, Mapping):
            object.__setattr__(self, "goals", tuple((k, tuple(dict(v).items())) for k, v in self.goals.items()))
        if isinstance(self.samples, bool) or not isinstance(self.samples, int) or not 1 <= self.samples <= 1_000_000:
            raise SpecError(f"samples must be an integer in [1, 1000000], got {self.samples!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise SpecError(f"seed must be a non-negative integer, got {self.seed!r}")
        if self.duration_s is not None and not (
                isinstance(self.duration_s, (int, float)) and math.isfinite(self.duration_s) and self.duration_s > 0):
            raise SpecError(f"duration_s must be > 0 s, got {self.duration_s!r}")
        names = [k for k, _ in self.parameters]
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise SpecError(f"parameter(s) given twice: {', '.join(dupes)}")
        if not self.controllers:
            raise SpecError("controllers must name at least one controller")
        for c in self.controllers:
            if c not in system.controllers:
                raise SpecError(f"unknown controller {c!r} for {self.scenario}; known: {', '.join(system.controllers)}")
        for c, _ in self.gains:
            if c not in self.controllers:
                raise SpecError(f"gains given for {c!r}, which the sweep does not run")
        resolved = {name: _check_name(name, self.scenario) for name in names}
        by_canonical: dict[str, list[str]] = {}
        for name, par in resolved.items():
            by_canonical.setdefault(par.name, []).append(name)
        twice = [" and ".join(v) for v in by_canonical.values() if len(v) > 1]
        if twice:
            raise SpecError(f"parameter given twice under two names: {'; '.join(twice)}")
        for name, par in resolved.items():
            if par.controller is not None and par.controller not in self.controllers:
                raise SpecError(f"parameter {name} is the {par.controller} controller's, which the sweep does not "
                                f"run (controllers: {', '.join(self.controllers)})")
        for metric, bounds in self.goal_items():
            for kind, _ in bounds:
                if kind not in ("abs_max", "max", "min", "equals"):
                    raise SpecError(f"goal {metric}: unknown bound {kind!r}; known: abs_max, max, min, equals")

    # -- variants ---------------------------------------------------------------------------------------
    @property
    def monte_carlo(self) -> bool:
        return any(isinstance(v, Distribution) for _, v in self.parameters)

    @property
    def grid_points(self) -> list[dict]:
        grids = [(k, v.values) for k, v in self.parameters if isinstance(v, Grid)]
        return [dict(zip([k for k, _ in grids], combo)) for combo in itertools.product(*[vals for _, vals in grids])]

    @property
    def samples_per_point(self) -> int:
        return self.samples if self.monte_carlo else 1

    @property
    def n_plant_variants(self) -> int:
        return len(self.grid_points) * self.samples_per_point

    @property
    def n_variants(self) -> int:
        """Rows of ``results.csv``: controllers × grid points × samples (1 without a distribution)."""
        return len(self.controllers) * self.n_plant_variants

    def goal_items(self) -> tuple:
        if self.goals is not None:
            return self.goals
        return tuple((k, tuple(v.items())) for k, v in default_goals(self.scenario).items())

    def plant_variants(self) -> list[tuple[dict, int]]:
        """``(parameter values, run seed)`` of every plant variant, in order."""
        children = np.random.SeedSequence(self.seed).spawn(self.n_plant_variants)
        out = []
        points = self.grid_points
        for k, child in enumerate(children):
            point = points[k // self.samples_per_point]
            rng = np.random.default_rng(child)
            run_seed = int(child.generate_state(1, dtype=np.uint32)[0])
            values = {}
            for name, par in self.parameters:
                drawn = not isinstance(par, Grid)
                values[name] = _typed(name, point[name] if not drawn else par.draw(rng), self.scenario, drawn=drawn)
            out.append((values, run_seed))
        return out

    def tasks(self) -> list[dict]:
        """Every variant as a plain (picklable) task for :func:`run_variant`."""
        tasks = []
        gains = dict(self.gains)
        variants = self.plant_variants()
        for ci, controller in enumerate(self.controllers):
            for k, (values, run_seed) in enumerate(variants):
                tasks.append({
                    "variant": ci * len(variants) + k, "controller": controller, "plant_variant": k,
                    "sample": k % self.samples_per_point, "seed": run_seed, "scenario": self.scenario,
                    "duration_s": self.duration_s, "gains": gains.get(controller), "parameters": values,
                })
        return tasks

    def with_samples(self, samples: int) -> SweepSpec:
        return dataclasses.replace(self, samples=samples)

    def to_dict(self) -> dict:
        def par(v):
            return list(v.values) if isinstance(v, Grid) else {k: x for k, x in dataclasses.asdict(v).items()
                                                               if x is not None}
        return {"name": self.name, "scenario": self.scenario, "controllers": list(self.controllers),
                "samples": self.samples, "seed": self.seed, "duration_s": self.duration_s,
                "gains": dict(self.gains), "parameters": {k: par(v) for k, v in self.parameters},
                "goals": {k: dict(b) for k, b in self.goal_items()}}

    def digest(self) -> str:
        return hashlib.sha256(json.dumps(self.to_dict(), sort_keys=True).encode()).hexdigest()[:16]

    def validate_variants(self) -> None:
        """Build every variant's run configuration (no simulation): a bad value is a :class:`SpecError`."""
        seen: set = set()
        for task in self.tasks():
            key = (task["controller"], json.dumps(task["parameters"], sort_keys=True, default=str))
            if key in seen:
                continue
            seen.add(key)
            try:
                _run_config(task)
            except SpecError:
                raise
            except ValueError as exc:
                raise SpecError(f"variant {task['variant']} ({_describe(task['parameters'])}): "
                                f"{' '.join(str(exc).split())}") from None


def _as_parameter(key, value):
    if isinstance(value, (Grid, Distribution)):
        return value
    if isinstance(value, Mapping):
        kw = dict(value)
        if "dist" not in kw:
            raise SpecError(f"parameter {key}: a table needs dist = uniform | normal | loguniform")
        allowed = {"dist", "low", "high", "mean", "std"}
        extra = sorted(set(kw) - allowed)
        if extra:
            raise SpecError(f"parameter {key}: unknown key(s) {', '.join(extra)}; known: {', '.join(sorted(allowed))}")
        try:
            return Distribution(**kw)
        except SpecError as exc:
            raise SpecError(f"parameter {key}: {exc}") from None
    if isinstance(value, (list, tuple)):
        try:
            return Grid(tuple(value))
        except SpecError as exc:
            raise SpecError(f"parameter {key}: {exc}") from None
    return Grid((value,))


def known_names(scenario: str) -> list[str]:
    """Every parameter name a sweep of ``scenario`` may use (canonical names, then the accepted aliases)."""
    from scenarios.parameters import known_names as names

    return names(scenario)


def _check_name(name: str, scenario: str):
    """The :class:`scenarios.parameters.Parameter` called ``name``, or a one-line :class:`SpecError`."""
    from scenarios.parameters import UnknownParameter, resolve

    try:
        return resolve(name, scenario)
    except UnknownParameter as exc:
        raise SpecError(str(exc)) from None


def _typed(name: str, value, scenario: str, *, drawn: bool = False):
    """``value`` as a plain Python value; a distribution's draw for an integer parameter rounded."""
    if isinstance(value, np.generic):
        value = value.item()
    if drawn and isinstance(value, float) and _check_name(name, scenario).integer:
        return int(round(value))
    return value


def _describe(values: dict) -> str:
    return ", ".join(f"{k}={_fmt(v)}" for k, v in values.items())


def _fmt(v) -> str:
    return f"{v:.6g}" if isinstance(v, float) else str(v)


# -- loading ----------------------------------------------------------------------------------------------


def shipped_specs() -> list[str]:
    return sorted(p.stem for p in SPECS_DIR.glob("*.toml"))


def read_spec_file(source: str | os.PathLike, *, what: str = "spec") -> dict:
    """The mapping in a TOML/JSON spec file, or in the shipped spec of that name (``name`` defaults to the stem).

    Every failure is a one-line :class:`SpecError` (no such file or spec, unreadable, bad syntax).
    """
    import tomllib

    text = os.fspath(source)
    path = Path(text)
    if not path.is_file():
        shipped = SPECS_DIR / f"{text}.toml"
        if "/" not in text and shipped.is_file():
            path = shipped
        else:
            raise SpecError(f"no {what} file {text!r} and no shipped spec of that name; shipped: "
                            f"{', '.join(shipped_specs()) or 'none'}")
    try:
        raw = path.read_text()
        data = json.loads(raw) if path.suffix == ".json" else tomllib.loads(raw)
    except OSError as exc:
        raise SpecError(f"cannot read {what} {path}: {exc.strerror or exc}") from None
    except (ValueError, tomllib.TOMLDecodeError) as exc:
        raise SpecError(f"{what} {path}: {' '.join(str(exc).split())}") from None
    data.setdefault("name", path.stem)
    return data


def load_spec(source: str | os.PathLike | Mapping | SweepSpec) -> SweepSpec:
    """A :class:`SweepSpec` from a TOML/JSON file, a shipped spec name, a mapping or a spec."""
    if isinstance(source, SweepSpec):
        return source
    if isinstance(source, Mapping):
        return spec_from_dict(source)
    return spec_from_dict(read_spec_file(source))


def spec_from_dict(data: Mapping) -> SweepSpec:
    allowed = {f.name for f in dataclasses.fields(SweepSpec)} | {"controller"}
    extra = sorted(set(data) - allowed)
    if extra:
        raise SpecError(f"unknown spec key(s) {', '.join(extra)}; known: {', '.join(sorted(allowed - {'controller'}))}")
    kw = dict(data)
    if "controller" in kw:
        if "controllers" in kw:
            raise SpecError("give controller or controllers, not both")
        kw["controllers"] = kw.pop("controller")
    if "scenario" not in kw:
        raise SpecError("the spec needs a scenario")
    for key in ("parameters", "gains", "goals"):
        if key in kw and kw[key] is not None and not isinstance(kw[key], Mapping):
            raise SpecError(f"{key} must be a table")
    try:
        return SweepSpec(**kw)
    except TypeError as exc:
        raise SpecError(f"spec: {exc}") from None


# -- one variant (runs on a Dask worker) --------------------------------------------------------------------


def _run_config(task: dict):
    """The :class:`scenarios.runner.RunConfig` of a task (validates; ``ValueError`` on a bad value).

    Each parameter goes where :mod:`scenarios.parameters` says: a plant or scenario option (coerced to the
    field's type), the run's duration or adaptation, or a field of the controller's settings (only for
    that controller's rows).
    """
    from scenarios.parameters import OPTIONS, PLANT, RUN, SETTINGS, coerce, resolve
    from scenarios.registry import system_of
    from scenarios.runner import RunConfig

    system = system_of(task["scenario"])
    controller = task["controller"]
    plant: dict = {}
    options: dict = {}
    changes: dict = {}
    adapt = False
    duration = task["duration_s"]
    for name, value in task["parameters"].items():
        par = resolve(name, task["scenario"])
        if par.group == PLANT:
            plant[par.path[0]] = coerce(value, par.types, par.default, where=name)
        elif par.group == OPTIONS:
            options[par.path[0]] = coerce(value, par.types, par.default, where=name)
        elif par.group == RUN and par.path == ("duration_s",):
            duration = coerce(value, par.types, where=name)
        elif par.group == RUN and par.path == ("adapt",):
            if not isinstance(value, (bool, np.bool_)):
                raise ValueError(f"{name} must be true or false, got {value!r}")
            adapt = bool(value)
        elif par.group == SETTINGS and par.controller == controller:
            changes[".".join(par.path)] = value
    settings = None
    if adapt and controller not in system.adaptive_controllers:
        adapt = False  # the other controllers of the sweep have no adaptive variant: run them as they are
    if system.settings is not None and (task["gains"] is not None or changes or adapt):
        settings = system.controller_settings(controller, task["gains"], **({"adapt": True} if adapt else {}))
        if changes:
            settings = with_settings(settings, changes, controller)
    return RunConfig(task["scenario"], controller=controller, seed=task["seed"], write=False, record=False,
                     progress=False, duration_s=duration, plant=plant or None, options=options or None,
                     settings=settings)


def with_settings(settings, changes: Mapping[str, Any], controller: str = "settings", *, label: str = "+sweep"):
    """``settings`` with the fields at the dotted paths ``changes`` replaced
    (:func:`scenarios.parameters.replace_paths`); a ``name`` label field, unless set, gets ``label`` appended."""
    from scenarios.parameters import replace_paths

    new = replace_paths(settings, dict(changes), what=controller)
    names = {f.name for f in dataclasses.fields(new)}
    if label and "name" in names and "name" not in changes and isinstance(new.name, str):
        new = dataclasses.replace(new, name=f"{new.name}{label}")
    return new


def run_variant(task: dict) -> dict:
    """Run one variant; never raises: a failure is a row with ``status = "error"`` and its message."""
    from scenarios.runner import run

    start = time.perf_counter()
    row = {k: task[k] for k in ("variant", "controller", "plant_variant", "sample", "seed")}
    row.update({f"param:{k}": v for k, v in task["parameters"].items()})
    try:
        if task["parameters"].get("debug.fail"):
            raise RuntimeError("deliberate failure (debug.fail)")
        result = run(_run_config(task))
        metrics = {k: v for k, v in result.metrics.items()
                   if (isinstance(v, (int, float, str, bool)) or v is None) and k not in WALL_CLOCK_METRICS}
        row["status"] = "ok"
        row["error"] = ""
        row["metrics"] = metrics
    except Exception as exc:  # noqa: BLE001 - a variant's failure is its row
        row["status"] = "error"
        row["error"] = f"{type(exc).__name__}: {' '.join(str(exc).split())}"[:500]
        row["metrics"] = {}
    row["wall_s"] = time.perf_counter() - start
    return row


# -- goals ------------------------------------------------------------------------------------------------


def evaluate_goals(metrics: dict, goals) -> tuple[bool, list[str], float]:
    """``(pass, missed goals, worst violation ratio)``; a missing or non-finite metric misses its goal."""
    missed = []
    worst = 0.0
    for metric, bounds in goals:
        value = metrics.get(metric)
        for kind, bound in bounds:
            ok, ratio = _check(value, kind, bound)
            worst = max(worst, ratio)
            if not ok:
                missed.append(metric)
    return not missed, sorted(set(missed)), worst


def _check(value, kind: str, bound) -> tuple[bool, float]:
    if kind == "equals":
        return (value == bound), (0.0 if value == bound else math.inf)
    if value is None or isinstance(value, (str, bool)) or not math.isfinite(float(value)):
        return False, math.inf
    v = float(value)
    b = float(bound)
    if kind == "abs_max":
        return abs(v) <= b, abs(v) / b if b > 0 else (0.0 if v == 0 else math.inf)
    if kind == "max":
        return v <= b, (v / b if b > 0 else (0.0 if v <= b else 1.0 + v - b))
    # min
    return v >= b, (0.0 if v >= b else 1.0 + (b - v))


def finish_row(row: dict, spec: SweepSpec) -> dict:
    """The flat ``results.csv`` row of a worker's result."""
    out = {k: row[k] for k in ("variant", "controller", "plant_variant", "sample", "seed", "status")}
    if row["status"] == "ok":
        passed, missed, worst = evaluate_goals(row["metrics"], spec.goal_items())
    else:
        passed, missed, worst = False, ["error"], math.inf
    out["pass"] = passed
    out["failed_goals"] = ";".join(missed)
    out["error"] = row["error"]
    out["wall_s"] = round(float(row["wall_s"]), 3)
    out["worst_goal_ratio"] = worst
    for k, v in row.items():
        if k.startswith("param:"):
            out[k[6:]] = v
    for k, v in row["metrics"].items():
        out[k] = v
    return out


# -- the sweep --------------------------------------------------------------------------------------------


class _Bar:
    """The sweep's progress: variants done of all, failures and time left (:func:`scenarios.progress.bar`)."""

    def __init__(self, total: int, enabled: bool) -> None:
        from scenarios.progress import bar

        self.total, self.done, self.failed = total, 0, 0
        self._bar = bar(total, "sweep", unit="variant", enabled=enabled)

    def update(self, ok: bool) -> None:
        self.done += 1
        self.failed += 0 if ok else 1
        self._bar.update(1)
        if self.failed:
            self._bar.set_postfix_str(f"{self.failed} failed")

    def close(self) -> None:
        self._bar.close()


def _read_jsonl(path: Path) -> list[dict]:
    rows = []
    if not path.exists():
        return rows
    for line in path.read_text().splitlines():
        line = line.strip()
        if not line:
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue  # a line cut by an interruption
        # a row of this sweep is an object with an integer variant; anything else is not kept
        if isinstance(row, dict) and isinstance(row.get("variant"), int) and not isinstance(row["variant"], bool):
            if row.get("worst_goal_ratio", 0.0) is None:  # strict JSON's null for a non-finite ratio
                row["worst_goal_ratio"] = math.inf
            rows.append(row)
    return rows


def write_results_csv(path: Path, rows: list[dict], spec: SweepSpec) -> None:
    """``results.csv``: one row per variant, one column per quantity (a parameter's echoes left out), ``nan``
    where a cell has no value."""
    rows = sorted(rows, key=lambda r: r["variant"])
    params = [k for k, _ in spec.parameters]
    echoes = echo_columns(rows, spec)
    metric_keys = sorted({k for r in rows for k in r} - set(FIRST_COLUMNS) - set(params) - {"worst_goal_ratio"}
                         - echoes)
    columns = list(FIRST_COLUMNS) + ["worst_goal_ratio"] + params + metric_keys
    from scenarios.output import file_beside

    with file_beside(path, "sweep table") as tmp, tmp.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for r in rows:
            w.writerow([_cell(r.get(c)) for c in columns])


def echo_columns(rows: list[dict], spec: SweepSpec) -> set[str]:
    """The metric keys that only repeat a parameter's value: the run's echo of its configuration.

    A candidate for parameter ``P`` (canonical name ``group.path.leaf``) is
    the metric ``leaf`` or ``P``/the canonical name with ``_`` for ``.``
    (``tip_mass_kg``, ``plant_tip_mass_kg`` for ``plant.tip_mass_kg``); it is
    an echo if, in every row that has it, it equals the parameter's value.
    """
    out = set()
    params = {k for k, _ in spec.parameters}
    for name, _ in spec.parameters:
        canonical = _check_name(name, spec.scenario).name
        candidates = {canonical.rsplit(".", 1)[-1], canonical.replace(".", "_"), name.replace(".", "_")}
        for key in candidates - params - set(FIRST_COLUMNS) - {"worst_goal_ratio"}:
            seen = [r for r in rows if key in r]
            if seen and all(_same(r[key], r.get(name)) for r in seen):
                out.add(key)
    return out


def _same(a, b) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b or (isinstance(a, bool) and isinstance(b, bool) and a == b)
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return float(a) == float(b)
    return a == b


#: The text of a ``results.csv`` cell without a value (what pandas reads as NaN).
MISSING_CELL = "nan"


def _cell(v):
    """A CSV cell: missing, None, NaN and empty text are all :data:`MISSING_CELL`; floats in full precision."""
    if v is None or (isinstance(v, str) and not v):
        return MISSING_CELL
    if isinstance(v, (float, np.floating)):
        return MISSING_CELL if math.isnan(v) else repr(float(v))
    if isinstance(v, np.generic):
        return v.item()
    return v


@dataclass
class SweepResult:
    rows: list[dict]
    summary: dict
    out_dir: Path
    ran: int
    skipped: int
    wall_s: float
    figure: Path | None = None
    figure_note: str | None = None


def local_cluster(n_workers: int):
    """A ``LocalCluster`` of ``n_workers`` single-threaded worker processes (see :func:`_ignore_sigint`)."""
    import signal
    import threading

    from distributed import LocalCluster

    # SIGINT is blocked while the cluster starts: a half-started cluster cannot be closed (Dask's exit
    # handler then prints a traceback), and the workers, started meanwhile, inherit the block (a Ctrl-C to
    # the process group is for the client).  A SIGINT meanwhile is delivered once the cluster is up.
    main = threading.current_thread() is threading.main_thread()
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT}) if main else None
    try:
        cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=40)
    except BaseException:
        if mask is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        raise
    if mask is None:
        return cluster
    try:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        signal.getsignal(signal.SIGINT)  # a bytecode boundary: a pending SIGINT's handler runs here
    except KeyboardInterrupt:
        cluster.close()
        raise
    return cluster


def close_cluster(client, cluster) -> None:
    """Close an own client and cluster; cut short by an exception (an interrupt), without the tracebacks
    Dask's event loop logs about the work it drops ("Task exception was never retrieved": AllExit)."""
    import logging

    cut = sys.exc_info()[1] is not None
    loggers = [logging.getLogger(name) for name in ("asyncio", "distributed", "tornado")] if cut else []
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL + 1)
    try:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
        if cut:
            import gc

            gc.collect()  # the dropped tasks are reported when collected: now, while quiet
    finally:
        for lg, level in zip(loggers, levels):
            lg.setLevel(level)


def _ignore_sigint() -> bool:
    """Run on every worker of a local cluster: a Ctrl-C (sent to the whole process group) is for the client."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return False
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    return True


def run_sweep(spec: SweepSpec, out_dir: str | os.PathLike, *, workers: int | None = None,
              scheduler: str | None = None, client=None, resume: bool = False, progress: bool = True,
              figure: bool = True) -> SweepResult:
    """Run every variant of ``spec`` on Dask distributed and write ``out_dir``.

    ``client``: an existing ``distributed.Client`` (tests); else ``scheduler``
    (an address of a running scheduler) or a ``LocalCluster`` of ``workers``
    single-threaded worker processes (default: the CPU count).  Rows are
    appended to ``results.jsonl`` as they finish and ``results.csv`` is
    rewritten; with ``resume`` the rows already there are kept and their
    variants not run again (the spec must be the same).
    """
    spec.validate_variants()
    check_goal_metrics(spec)
    from scenarios.output import OutputError, OutputLock, check_output_directory, os_error_text, write_file

    out = check_output_directory(out_dir, SWEEP_MARKER, "sweep")
    made = []  # the directories this sweep creates (removed again if it ends without a row)
    p = out
    while not os.path.lexists(p) and p != p.parent:
        made.append(p)
        p = p.parent
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create {os_error_text(exc, out)}") from None
    try:
        with OutputLock(out, "sweep"):
            check_output_directory(out, SWEEP_MARKER, "sweep")  # again, under the lock
            write_file(out / SWEEP_MARKER, "written by python -m scenarios sweep\n", "sweep marker")
            return _run_sweep(spec, out, workers=workers, scheduler=scheduler, client=client, resume=resume,
                              progress=progress, figure=figure, write_file=write_file)
    except BaseException:
        if made and _remove_if_no_rows(out):
            for p in made[1:]:
                try:
                    p.rmdir()
                except OSError:
                    break
        raise


def _remove_if_no_rows(out: Path) -> bool:
    """A directory this sweep created, left without a row (a failure or an interrupt before the first
    variant finished): removed, with only the files a sweep writes in it; anything else keeps it."""
    names = set(os.listdir(out)) if out.is_dir() else set()
    if names - {SWEEP_MARKER, "spec.json", "results.jsonl", "results.csv"} or _read_jsonl(out / "results.jsonl"):
        return False
    for name in names:
        (out / name).unlink(missing_ok=True)
    try:
        out.rmdir()
    except OSError:
        return False
    return True


def check_goal_metrics(spec: SweepSpec) -> None:
    """A goal on a metric the scenario's runs do not have is a :class:`SpecError` before anything runs.

    Only where the spec names goals beyond the system's defaults: one control period of its first variant
    is run in this process (seconds) for the metric names."""
    goals = [k for k, _ in spec.goal_items()]
    if not set(goals) - set(default_goals(spec.scenario)):
        return
    import dataclasses as _dc

    from scenarios.runner import run

    task = spec.tasks()[0]
    config = _run_config(task)
    try:  # 10 ms: a few control periods of every system
        probe = run(_dc.replace(config, duration_s=0.01, write=False, record=False))
    except (ValueError, FloatingPointError):
        return  # the variant fails on its own: its row says so
    missing = [k for k in goals if k not in probe.metrics]
    if missing:
        known = ", ".join(sorted(k for k, v in probe.metrics.items() if isinstance(v, (int, float, bool))))
        raise SpecError(f"goal(s) {', '.join(missing)} name no metric of {spec.scenario}'s runs; known: {known}")


def check_scheduler(address: str | None) -> str | None:
    """``--scheduler``: None, or a Dask address ``PROTOCOL://HOST:PORT`` (raises :class:`SpecError`)."""
    import re

    if address is None:
        return None
    m = re.fullmatch(r"(tcp|tls|ws|wss|ucx)://([A-Za-z0-9_.\-]+|\[[0-9A-Fa-f:]+\]):(\d{1,5})", address.strip())
    if m is None or not 1 <= int(m.group(3)) <= 65535:
        raise SpecError(f"--scheduler must be a Dask scheduler address PROTOCOL://HOST:PORT (tcp, tls, ws, wss or "
                        f"ucx; port 1-65535), got {address!r}")
    return address.strip()


def connect(address: str):
    """A ``distributed.Client`` of the scheduler at ``address``; :class:`OSError` (one line) if it cannot."""
    from distributed import Client

    try:
        return Client(address, timeout="20s")
    except (OSError, TimeoutError, ValueError) as exc:
        why = " ".join(str(exc).split())[:200] or type(exc).__name__
        raise OSError(f"cannot reach the Dask scheduler at {address}: {why}") from None


#: The file that marks a directory as a sweep's output (a non-empty directory without it is refused).
SWEEP_MARKER = ".flexboom-sweep"


def _run_sweep(spec: SweepSpec, out: Path, *, workers, scheduler, client, resume: bool, progress: bool,
               figure: bool, write_file) -> SweepResult:
    spec_file = out / "spec.json"
    jsonl = out / "results.jsonl"
    digest = spec.digest()
    done: dict[int, dict] = {}
    if resume and spec_file.exists():
        old = json.loads(spec_file.read_text())
        if old.get("digest") != digest:
            raise SpecError(f"--resume: {out} holds a different sweep ({old.get('name')}, digest {old.get('digest')}); "
                            "give the same spec or another --out")
        for r in _read_jsonl(jsonl):
            if 0 <= r["variant"] < spec.n_variants:  # a row of another size of sweep is not this one's
                done[r["variant"]] = r
    elif not resume:
        for name in ("results.jsonl", "results.csv", "summary.json", "summary.png"):
            (out / name).unlink(missing_ok=True)
    write_file(spec_file, json.dumps({"digest": digest, **spec.to_dict()}, indent=2), "sweep spec")
    tasks = [t for t in spec.tasks() if t["variant"] not in done]
    rows = list(done.values())
    t0 = time.perf_counter()
    bar = _Bar(len(tasks), progress)
    own_cluster = None
    own_client = None
    try:
        if tasks:
            from distributed import Client, LocalCluster, as_completed

            if client is None:
                if scheduler:
                    own_client = client = connect(scheduler)
                else:
                    n = workers or os.cpu_count() or 1
                    own_cluster = local_cluster(n)
                    own_client = client = Client(own_cluster)
                    client.run(_ignore_sigint)
            futures = client.map(run_variant, tasks, pure=False)
            with jsonl.open("a") as fh:
                last_csv = 0.0
                for _fut, result in as_completed(futures, with_results=True):
                    row = finish_row(result, spec)
                    rows.append(row)
                    fh.write(json.dumps(_strict_row(row), default=_json_default, allow_nan=False) + "\n")
                    fh.flush()
                    bar.update(row["status"] == "ok")
                    if time.perf_counter() - last_csv > 1.0:
                        write_results_csv(out / "results.csv", rows, spec)
                        last_csv = time.perf_counter()
    finally:
        bar.close()
        if rows:
            write_results_csv(out / "results.csv", rows, spec)
        close_cluster(own_client, own_cluster)
    wall = time.perf_counter() - t0
    summary = summarize(rows, spec)
    summary["wall_s"] = wall
    summary["ran"], summary["skipped"] = len(tasks), len(done)
    ran_rows = [r for r in rows if r["variant"] not in done]
    sim = sum(float(r.get("duration_s") or 0.0) for r in ran_rows if r["status"] == "ok")
    summary["simulated_s"] = sim
    summary["simulated_s_per_wall_s"] = sim / wall if wall > 0 and ran_rows else None
    write_file(out / "summary.json", json.dumps(summary, indent=2, default=_json_default, allow_nan=False),
               "sweep summary")
    fig, note = (None, None)
    if figure:
        from scenarios.output import file_beside

        with file_beside(out / "summary.png", "sweep figure") as tmp:
            fig, note = write_figure(tmp, rows, spec)
            if fig is None:
                tmp.unlink()  # nothing drawn: nothing put in place
        if fig is not None:
            fig = out / "summary.png"
    return SweepResult(sorted(rows, key=lambda r: r["variant"]), summary, out, len(tasks), len(done), wall, fig, note)


def _strict_row(row: dict) -> dict:
    """``row`` with NaN/inf as None (``results.jsonl`` is strict JSON)."""
    from scenarios.output import json_safe

    return json_safe(row)


def _json_default(v):
    if isinstance(v, np.generic):
        return v.item()
    return str(v)


def _finite_or_none(x):
    return x if isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) else None


def summarize(rows: list[dict], spec: SweepSpec) -> dict:
    """Pass rates per controller and goal, metric quantiles, the worst variants."""
    out: dict = {"name": spec.name, "scenario": spec.scenario, "seed": spec.seed, "samples": spec.samples,
                 "n_variants": spec.n_variants, "n_rows": len(rows),
                 "goals": {k: dict(b) for k, b in spec.goal_items()}, "controllers": {}}
    params = [k for k, _ in spec.parameters]
    shown = [g for g, _ in spec.goal_items()]
    shown += [m for m, _ in _table_metrics(spec.scenario) if m not in shown]
    for c in spec.controllers:
        rs = sorted((r for r in rows if r["controller"] == c), key=lambda r: r["variant"])
        if not rs:
            continue
        ok = [r for r in rs if r["status"] == "ok"]
        entry: dict = {"rows": len(rs), "ok": len(ok), "errors": len(rs) - len(ok),
                       "passed": sum(bool(r["pass"]) for r in rs),
                       "pass_rate": sum(bool(r["pass"]) for r in rs) / len(rs)}
        entry["goal_pass_rate"] = {
            g: sum(1 for r in rs if r["status"] == "ok" and g not in r["failed_goals"].split(";")) / len(rs)
            for g, _ in spec.goal_items()}
        stats = {}
        for g, _ in spec.goal_items():
            vals = np.array([float(r[g]) for r in ok if isinstance(r.get(g), (int, float))
                             and not isinstance(r.get(g), bool) and math.isfinite(float(r[g]))])
            if vals.size:
                stats[g] = {"median": float(np.median(vals)), "p95": float(np.percentile(vals, 95)),
                            "max": float(np.max(vals)), "min": float(np.min(vals))}
        entry["metrics"] = stats
        worst = sorted(rs, key=lambda r: (-(r["worst_goal_ratio"] if math.isfinite(r["worst_goal_ratio"]) else 1e300),
                                          r["variant"]))[:5]
        entry["worst"] = [{"variant": r["variant"], "plant_variant": r["plant_variant"], "status": r["status"],
                           "failed_goals": r["failed_goals"], "error": r["error"],
                           "worst_goal_ratio": _finite_or_none(r["worst_goal_ratio"]),
                           "parameters": {p: r.get(p) for p in params},
                           "metrics": {g: _finite_or_none(r.get(g)) if not isinstance(r.get(g), bool) else r.get(g)
                                       for g in shown}} for r in worst]
        out["controllers"][c] = entry
    return out


def _table_metrics(scenario: str) -> tuple[tuple[str, str], ...]:
    from scenarios.registry import system_of

    return tuple(system_of(scenario).sweep.table_metrics)


#: The summary figure's largest grid: goal metrics (rows) and numeric parameters (columns besides the first).
FIGURE_MAX_METRICS, FIGURE_MAX_PARAMETERS = 4, 4
_PASS_COLOUR, _FAIL_COLOUR, _NO_GOAL_COLOUR = "tab:green", "tab:red", "tab:blue"


def _numeric(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_)) \
        and math.isfinite(float(v))


def goal_text(metric: str, bounds) -> str:
    """A goal in words: ``valve_saturation_fraction <= 0``, ``|final_boom_angle_error_deg| <= 0.1``, ``finite = True``."""
    parts = []
    for kind, b in dict(bounds).items():
        parts.append({"abs_max": f"|{metric}| <= {b:g}" if _numeric(b) else f"|{metric}| <= {b}",
                      "max": f"{metric} <= {b:g}" if _numeric(b) else f"{metric} <= {b}",
                      "min": f"{metric} >= {b:g}" if _numeric(b) else f"{metric} >= {b}"}.get(kind, f"{metric} = {b}"))
    return ", ".join(parts)


def _thresholds(bounds) -> list[float]:
    out = []
    for kind, b in dict(bounds).items():
        if kind in ("max", "min") and _numeric(b):
            out.append(float(b))
        elif kind == "abs_max" and _numeric(b):
            out += [float(b), -float(b)]
    return out


def write_figure(path: Path, rows: list[dict], spec: SweepSpec) -> tuple[Path | None, str | None]:
    """``summary.png``: each numeric goal metric (rows of panels) per controller (first column) and against each
    numeric swept parameter; the goal's threshold as a dashed line, each variant green where it meets that goal
    and red where it misses it (a cross where the run failed).  A panel without a finite value says so; a goal
    that is not numeric (``finite = true``) is named in the title with its pass count instead of drawn."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None, "summary.png skipped: matplotlib is missing (pip install -e '.[plot]')"
    goals = dict(spec.goal_items())
    candidates = [k for k in goals] + [m for m, _ in _table_metrics(spec.scenario) if m not in goals]
    metrics = [m for m in candidates if any(_numeric(r.get(m)) for r in rows)][:FIGURE_MAX_METRICS]
    if not metrics:
        return None, "summary.png skipped: no numeric metrics"
    params = [k for k, v in spec.parameters if not (isinstance(v, Grid) and len(v.values) == 1)
              and any(_numeric(r.get(k)) for r in rows)][:FIGURE_MAX_PARAMETERS]
    ncols = 1 + len(params)
    fig, axes = plt.subplots(len(metrics), ncols, figsize=(3.4 * ncols, 2.7 * len(metrics)), squeeze=False)
    controllers = list(spec.controllers)
    markers = "osD^v<>p*h"
    for i, m in enumerate(metrics):
        bounds = goals.get(m)

        def ok(r) -> bool:  # the row meets this metric's goal (every row, where it is no goal)
            return bounds is None or (r["status"] == "ok" and m not in str(r.get("failed_goals") or "").split(";"))

        for j in range(ncols):
            ax = axes[i, j]
            drawn = 0
            for ci, c in enumerate(controllers):
                rs = [r for r in rows if r["controller"] == c and _numeric(r.get(m))]
                if j == 0:
                    xs = [ci + 0.25 * ((k % 7) - 3) / 3 for k in range(len(rs))]  # a strip per controller
                else:
                    rs = [r for r in rs if _numeric(r.get(params[j - 1]))]
                    xs = [float(r[params[j - 1]]) for r in rs]
                colours = [_NO_GOAL_COLOUR if bounds is None else _PASS_COLOUR if ok(r) else _FAIL_COLOUR
                           for r in rs]
                ax.scatter(xs, [float(r[m]) for r in rs], c=colours, s=14, marker=markers[ci % len(markers)],
                           edgecolors="none")
                drawn += len(rs)
            if drawn == 0:
                ax.text(0.5, 0.5, "no finite value", ha="center", va="center", transform=ax.transAxes, fontsize=8)
                ax.set_xticks([])
                ax.set_yticks([])
            for y in _thresholds(bounds or {}):
                ax.axhline(y, color="k", ls="--", lw=0.8)
            if j == 0:
                ax.set_xticks(range(len(controllers)))
                ax.set_xticklabels(controllers, fontsize=7)
                ax.set_xlim(-0.6, len(controllers) - 0.4)
                label = goal_text(m, bounds) if bounds is not None else f"{m} (no goal)"
                ax.set_ylabel(label, fontsize=7)
            elif i == len(metrics) - 1:
                ax.set_xlabel(params[j - 1], fontsize=7)
            ax.tick_params(labelsize=6)
    other = [k for k in goals if k not in metrics]
    counts = []
    for k in other:
        passed = sum(1 for r in rows if r["status"] == "ok" and k not in str(r.get("failed_goals") or "").split(";"))
        counts.append(f"{goal_text(k, goals[k])}: {passed}/{len(rows)} pass")
    passed_all = sum(bool(r["pass"]) for r in rows)
    title = f"{spec.name} on {spec.scenario}: {passed_all}/{len(rows)} variants meet every goal " \
            f"(green: meets the row's goal, red: misses it, blue: no goal; dashed: threshold; " \
            f"markers: {', '.join(controllers)})"
    if counts:
        title += "\n" + "; ".join(counts)
    fig.suptitle(title, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path, None


def format_summary(summary: dict) -> str:
    lines = [f"{summary['name']} on {summary['scenario']}: {summary['n_rows']}/{summary['n_variants']} rows "
             f"({summary.get('ran', 0)} run, {summary.get('skipped', 0)} kept), {summary.get('wall_s', 0):.1f} s"]
    for c, e in summary["controllers"].items():
        lines.append(f"  {c}: pass {e['passed']}/{e['rows']} ({100 * e['pass_rate']:.0f} %), errors {e['errors']}")
        goals = dict(summary.get("goals") or {})
        for g, rate in e["goal_pass_rate"].items():
            lines.append(f"    pass rate {goal_text(g, goals.get(g, {})):<44} {100 * rate:5.1f} %")
    return "\n".join(lines)


def summary_markdown(summary: dict, *, worst: int = 3) -> str:
    """The docs' table of a sweep: pass rates per controller and goal, then the worst variants (with the
    metrics of the system's ``sweep.table_metrics``)."""
    table = _table_metrics(summary["scenario"])
    goals = None
    lines = []
    for c, e in summary["controllers"].items():
        if goals is None:
            goals = list(e["goal_pass_rate"])
            lines.append("| ctrl | pass all goals | " + " | ".join(goals) + " |")
            lines.append("|---|---|" + "---|" * len(goals))
        rates = " | ".join(f"{100 * e['goal_pass_rate'][g]:.0f} %" for g in goals)
        lines.append(f"| {c} | {e['passed']}/{e['rows']} ({100 * e['pass_rate']:.0f} %) | {rates} |")
    lines.append("")
    params = None
    for c, e in summary["controllers"].items():
        for w in e["worst"][:worst]:
            if not w["failed_goals"] and w["status"] == "ok":
                continue
            if params is None:
                params = list(w["parameters"])
                lines.append("| ctrl | plant variant | missed | " + "".join(f"{h} | " for _, h in table)
                             + " | ".join(f"`{p}`" for p in params) + " |")
                lines.append("|---|---|---|" + "---|" * len(table) + "---|" * len(params))
            m = w["metrics"]
            cells = [("–" if not isinstance(m.get(k), (int, float)) or isinstance(m.get(k), bool)
                      else f"{m[k]:.4g}") for k, _ in table]
            cells += [("–" if w["parameters"][p] is None else f"{w['parameters'][p]:.3g}") for p in params]
            missed = (w["failed_goals"].replace(";", ", ") or w["status"]).replace("_", " ")
            lines.append(f"| {c} | {w['plant_variant']} | {missed} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


# -- command line -----------------------------------------------------------------------------------------


def add_arguments(p) -> None:
    p.add_argument("spec", metavar="SPEC", help="a spec file (TOML/JSON) or a shipped spec name")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--workers", type=int, default=None, help="worker processes of the local cluster (default: CPUs)")
    p.add_argument("--scheduler", default=None, help="address of a running Dask scheduler (tcp://HOST:PORT)")
    p.add_argument("--samples", type=int, default=None, help="override the spec's sample count")
    p.add_argument("--resume", action="store_true", help="keep the rows already in --out and run the rest")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print summary.json instead of a table")
    p.add_argument("--markdown", action="store_true", help="print the README's pass-rate and worst-variant tables")


def command(args, parser) -> int:
    from scenarios.output import OutputBusy, OutputError

    try:
        if args.workers is not None and args.workers < 1:
            raise SpecError(f"--workers must be >= 1, got {args.workers}")
        if args.workers is not None and args.scheduler:
            raise SpecError("give --workers or --scheduler, not both")
        check_scheduler(args.scheduler)
        spec = load_spec(args.spec)
        if args.samples is not None:
            spec = spec.with_samples(args.samples)
        spec.validate_variants()
    except SpecError as exc:
        parser.error(" ".join(str(exc).split()))
        return 2
    try:
        result = run_sweep(spec, args.out, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                           progress=not args.no_progress)
    except SpecError as exc:
        parser.error(" ".join(str(exc).split()))
        return 2
    except OutputBusy as exc:
        print(f"python -m scenarios sweep: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 5
    except (OSError, OutputError) as exc:
        print(f"python -m scenarios sweep: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 3
    if args.json:
        print(json.dumps(result.summary, indent=2, default=_json_default))
    elif getattr(args, "markdown", False):
        print(summary_markdown(result.summary))
    else:
        print(format_summary(result.summary))
        if result.figure_note:
            print(result.figure_note)
        print(f"wrote {result.out_dir}/")
    return 0


# -- throughput (``python -m scenarios.sweep --throughput``) ------------------------------------------------


def throughput(workers: Sequence[int] = (1, 2), variants: int = 16, spec: str = "robustness",
               controller: str | None = None) -> dict:
    """Simulated seconds per wall second of a ``variants``-variant sweep of ``spec`` (one controller) on a
    LocalCluster of each worker count (cluster start-up excluded: the clock runs from submission to the
    last row).  The rows must be identical whatever the workers; that is checked too."""
    import tempfile

    from distributed import Client, LocalCluster

    base = load_spec(spec)
    controller = controller or base.controllers[0]
    s = dataclasses.replace(base, controllers=(controller,), samples=variants, name=f"{base.name}-throughput")
    out: dict = {"spec": s.name, "scenario": s.scenario, "controller": controller, "variants": s.n_variants,
                 "cpus": os.cpu_count(), "runs": []}
    tables = []
    for n in workers:
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=40)
        with Client(cluster) as client, tempfile.TemporaryDirectory() as tmp:
            client.run(lambda: __import__("scenarios.sweep"))  # imports warm in every worker
            res = run_sweep(s, tmp, client=client, progress=False, figure=False)
            with open(Path(tmp) / "results.csv", newline="") as fh:
                tables.append([{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(fh)])
        cluster.close()
        out["runs"].append({"workers": n, "wall_s": res.wall_s, "simulated_s": res.summary["simulated_s"],
                            "simulated_s_per_wall_s": res.summary["simulated_s_per_wall_s"]})
    out["identical_rows"] = all(t == tables[0] for t in tables)
    r = out["runs"]
    if len(r) >= 2:
        out["ratio"] = r[-1]["simulated_s_per_wall_s"] / r[0]["simulated_s_per_wall_s"]
    return out


def main(argv: list[str] | None = None) -> int:
    from scenarios.cli import Parser

    p = Parser(prog="python -m scenarios.sweep",
                                description="sweep throughput: simulated s per wall s at several worker counts")
    p.add_argument("--throughput", action="store_true", help="measure (the only action)")
    p.add_argument("--workers", default="1,2", help="comma-separated worker counts")
    p.add_argument("--variants", type=int, default=16)
    p.add_argument("--spec", default="robustness")
    p.add_argument("--controller", default=None, help="default: the spec's first controller")
    args = p.parse_args(argv)
    if not args.throughput:
        p.error("nothing to do (give --throughput); sweeps run with python -m scenarios sweep")
    res = throughput([int(w) for w in args.workers.split(",")], args.variants, args.spec, args.controller)
    print(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
