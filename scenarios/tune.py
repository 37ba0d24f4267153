"""Gain tuning with CMA-ES on Dask distributed: ``python -m scenarios tune SPEC --out FILE``.

Each generation's candidates are evaluated as **one Dask batch**: every
candidate × every scenario × every plant (the nominal plant and
``plants`` perturbed ones, drawn once from the spec's ``[perturbations]``
with the sweep's seed rule, so every generation meets the same plants).

Objective and constraints
-------------------------
For a candidate, each run gives the ``objective`` metric (default: the
system's ``sweep.objective``; the boom's is ``tip_rms_error_mm``, the tip
error on the path) and the goals of the spec (default: the system's, see
:func:`scenarios.sweep.default_goals`; the boom's are the measurement-1
goals — final angle error, residual vibration, no saturation, finite, in the
stroke, pressures within [0, 230] bar).  The fitness (minimised) is

    f = max over runs of the objective  +  PENALTY × (number of runs that miss a goal or fail)

(``reduce = "mean"`` takes the mean instead of the max).  A failed run (it
raised, or the objective is not finite) counts as a miss and contributes
:data:`FAILED_OBJECTIVE` as its objective.  So any candidate that meets
every goal on every run beats any candidate that misses one (PENALTY is far
above any objective value of a working controller), and among candidates
that miss, fewer misses win: an additive static penalty.

Variables: any numeric field of the controller's settings, by its sweep
name (:mod:`scenarios.parameters`: ``<controller>.<path>`` or the short
``<controller>.<leaf>``, e.g. ``vdc.k_mb``, ``p.kp_v_per_m``,
``vdc.cylinder.k_x_m``, ``fl.rigid_pole_scale``), of any system: the
system is the scenarios' (all of one system), ``controller`` defaults to its
default controller, ``scenarios`` to the first closed-loop scenario of the
first system (in the registry's order) that has ``controller``, ``base`` (the
gain set the search starts from) to the controller's default settings.

Search space: each ``[variables]`` entry ``{ low, high }`` is searched on
[0, 1] (log scale when low > 0, linear otherwise) with CMA's box bounds;
the start is the base gain set's value, σ0 = ``sigma0`` of that unit box.

Result: the best candidate seen (lowest f over all generations; the base
set is evaluated in generation 0) as a settings file
(:func:`scenarios.parameters.write_settings_file`: the controller, the base,
the fields that differ from the base, ``[tuning]``) that the system's
``settings(controller, FILE)`` reads, so ``scenarios run --gains FILE`` and
sweep specs (``gains = { vdc = "FILE" }``) accept it; its ``name`` label
field, where the settings have one, is the spec's name.

Spec (TOML)::

    name = "tune_vdc_robust"
    controller = "vdc"
    base = "tuned"
    scenarios = ["measurement1"]
    generations = 6
    population = 8
    plants = 3              # perturbed plants besides the nominal one
    seed = 1
    sigma0 = 0.25
    objective = "tip_rms_error_mm"
    reduce = "max"
    [variables]
    "vdc.k_mb" = { low = 1500.0, high = 8000.0 }
    [perturbations]
    "plant.tip_mass_kg" = { dist = "uniform", low = 45.0, high = 75.0 }
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import sys
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from scenarios.sweep import (
    SpecError,
    SweepSpec,
    _check_name,
    _ignore_sigint,
    _run_config,
    evaluate_goals,
    local_cluster,
    read_spec_file,
    run_variant,
    with_settings,
)

#: Added to the fitness for every run that misses a goal or fails.
PENALTY = 1.0e4
#: Objective value of a failed run.
FAILED_OBJECTIVE = 1.0e4


def _default_scenario(controller: str | None) -> str:
    """The first closed-loop scenario of the first system (registry order) that has ``controller``."""
    from scenarios.registry import SYSTEMS

    for system in SYSTEMS.values():
        if controller is None or controller in system.controllers:
            for sc in system.scenarios:
                if sc.closed_loop:
                    return sc.name
    known = sorted({c for s in SYSTEMS.values() for c in s.controllers})
    raise SpecError(f"no system has a controller {controller!r} and a closed-loop scenario; known: {', '.join(known)}")


@dataclass(frozen=True)
class TuneSpec:
    """What ``scenarios tune`` optimises (validated on construction, :class:`SpecError`).

    ``controller``, ``scenarios``, ``base`` and ``objective`` default as the module docstring says.
    """

    variables: tuple[tuple[str, float, float], ...]
    controller: str | None = None
    base: str | None = None
    scenarios: tuple[str, ...] | None = None
    generations: int = 6
    population: int = 8
    plants: int = 3
    seed: int = 1
    sigma0: float = 0.25
    objective: str | None = None
    reduce: str = "max"
    duration_s: float | None = None
    perturbations: tuple = ()
    goals: Any = None
    name: str = "tune"

    def __post_init__(self) -> None:
        from scenarios.registry import SCENARIOS, system_of

        if isinstance(self.variables, Mapping):
            vs = []
            for k, v in self.variables.items():
                if not isinstance(v, Mapping) or set(v) != {"low", "high"}:
                    raise SpecError(f"variable {k}: give {{ low = ..., high = ... }}")
                try:
                    vs.append((k, float(v["low"]), float(v["high"])))
                except (TypeError, ValueError):
                    raise SpecError(f"variable {k}: low and high must be numbers, got {v['low']!r}, {v['high']!r}") \
                        from None
            object.__setattr__(self, "variables", tuple(vs))
        if not self.variables:
            raise SpecError("tune needs at least one variable")
        scenarios = self.scenarios
        if scenarios is None:
            scenarios = (_default_scenario(self.controller),)
        object.__setattr__(self, "scenarios", tuple([scenarios] if isinstance(scenarios, str) else scenarios))
        if not self.scenarios:
            raise SpecError("scenarios must name at least one scenario")
        for s in self.scenarios:
            if s not in SCENARIOS:
                raise SpecError(f"unknown scenario {s!r}; known: {', '.join(SCENARIOS)}")
        system = system_of(self.scenarios[0])
        others = sorted({system_of(s).name for s in self.scenarios} - {system.name})
        if others:
            raise SpecError(f"the scenarios of a tune must be of one system, got {system.name} and {', '.join(others)}")
        if self.controller is None:
            object.__setattr__(self, "controller", system.default_controller)
        if self.controller not in system.controllers:
            raise SpecError(f"controller must be one of {', '.join(system.controllers)} for {system.name}, "
                            f"got {self.controller!r}")
        for s in self.scenarios:
            if not SCENARIOS[s].closed_loop:
                raise SpecError(f"scenario {s} is open loop: no controller to tune")
        if self.objective is None:
            if system.sweep.objective is None:
                raise SpecError(f"give an objective (a metric to minimise): the {system.name} system declares none")
            object.__setattr__(self, "objective", system.sweep.objective)
        prefix = f"{self.controller}."
        for name, low, high in self.variables:
            if not name.startswith(prefix):
                raise SpecError(f"variable {name!r}: the {self.controller} controller's variables are {prefix}*")
            par = _check_name(name, self.scenarios[0])
            if par.controller != self.controller or not par.numeric:
                raise SpecError(f"variable {name!r}: not a numeric field of the {self.controller} controller's "
                                f"settings (it is {par.type_name()})")
            if not (math.isfinite(low) and math.isfinite(high) and low < high):
                raise SpecError(f"variable {name}: needs finite low < high, got {low!r}, {high!r}")
        canon = [_check_name(n, self.scenarios[0]).name for n, _, _ in self.variables]
        if len(set(canon)) != len(canon):
            raise SpecError(f"a variable is given twice: {', '.join(n for n, _, _ in self.variables)}")
        for label, value, lo in (("generations", self.generations, 1), ("population", self.population, 2),
                                 ("plants", self.plants, 0)):
            if isinstance(value, bool) or not isinstance(value, int) or value < lo:
                raise SpecError(f"{label} must be an integer >= {lo}, got {value!r}")
        if isinstance(self.sigma0, bool) or not isinstance(self.sigma0, (int, float)) or not 0.0 < self.sigma0 <= 1.0:
            raise SpecError(f"sigma0 must be a number in (0, 1] (the step as a fraction of each variable's range), "
                            f"got {self.sigma0!r}")
        if not isinstance(self.objective, str):
            raise SpecError(f"objective must be a metric's name, got {self.objective!r}")
        if self.reduce not in ("max", "mean"):
            raise SpecError(f"reduce must be max or mean, got {self.reduce!r}")
        # The perturbed plants and goals are a sweep spec's; it validates names and distributions.
        self.plant_spec()

    def plant_spec(self) -> SweepSpec:
        pert = dict(self.perturbations) if not isinstance(self.perturbations, Mapping) else self.perturbations
        return SweepSpec(self.scenarios[0], controllers=(self.controller,), parameters=pert,
                         samples=max(self.plants, 1), seed=self.seed, goals=self.goals, name=self.name)

    def plants_list(self) -> list[tuple[dict, int]]:
        """The nominal plant (seed 0) and the ``plants`` perturbed ones."""
        out: list[tuple[dict, int]] = [({}, 0)]
        if self.plants and self.perturbations:
            out += self.plant_spec().plant_variants()[: self.plants]
        return out

    # -- encoding ----------------------------------------------------------------------------------------
    def decode(self, x) -> dict:
        out = {}
        for (name, low, high), u in zip(self.variables, np.clip(np.asarray(x, float), 0.0, 1.0)):
            value = math.exp(math.log(low) + u * (math.log(high) - math.log(low))) if low > 0 else low + u * (high - low)
            if _check_name(name, self.scenarios[0]).integer:
                value = round(value)
            out[name] = float(value) if not isinstance(value, int) else value
        return out

    def encode(self, values: dict) -> list[float]:
        xs = []
        for name, low, high in self.variables:
            v = min(max(float(values[name]), low), high)
            xs.append((math.log(v) - math.log(low)) / (math.log(high) - math.log(low)) if low > 0
                      else (v - low) / (high - low))
        return xs

    # -- the controller's settings -------------------------------------------------------------------------
    def base_settings(self):
        """The settings the search starts from: the system's ``settings(controller, base)``."""
        from scenarios.registry import system_of

        return system_of(self.scenarios[0]).controller_settings(self.controller, self.base)

    def paths(self) -> dict[str, str]:
        """Variable name → dotted field path in the settings."""
        return {name: ".".join(_check_name(name, self.scenarios[0]).path) for name, _, _ in self.variables}

    def base_values(self) -> dict:
        from scenarios.parameters import get_path

        settings = self.base_settings()
        return {name: float(get_path(settings, path)) for name, path in self.paths().items()}

    def settings_of(self, values: dict):
        """The base settings with the variables ``values``; its ``name`` label (if any) the spec's name."""
        paths = self.paths()
        changes = {paths[k]: v for k, v in values.items()}
        if "name" in {f.name for f in dataclasses.fields(self.base_settings())}:
            changes["name"] = self.name
        return with_settings(self.base_settings(), changes, self.controller, label="")


def load_tune_spec(source) -> TuneSpec:
    if isinstance(source, TuneSpec):
        return source
    if isinstance(source, Mapping):
        data = dict(source)
    else:
        data = read_spec_file(source, what="tune spec")
    from dataclasses import fields

    known = {f.name for f in fields(TuneSpec)}
    extra = sorted(set(data) - known)
    if extra:
        raise SpecError(f"unknown tune spec key(s) {', '.join(extra)}; known: {', '.join(sorted(known))}")
    if "variables" not in data:
        raise SpecError("the tune spec needs [variables]")
    try:
        return TuneSpec(**data)
    except TypeError as exc:
        raise SpecError(f"tune spec: {exc}") from None


@dataclass
class TuneResult:
    best_values: dict
    best_fitness: float
    base_fitness: float
    history: list = field(default_factory=list)
    path: Path | None = None
    evaluations: int = 0
    wall_s: float = 0.0


def _tasks(spec: TuneSpec, candidates: list[dict], start: int) -> list[dict]:
    tasks = []
    plants = spec.plants_list()
    i = start
    for ci, cand in enumerate(candidates):
        for s in spec.scenarios:
            for k, (pvals, seed) in enumerate(plants):
                tasks.append({"variant": i, "candidate": ci, "controller": spec.controller, "plant_variant": k,
                              "sample": 0, "seed": seed, "scenario": s, "duration_s": spec.duration_s,
                              "gains": spec.base, "parameters": {**pvals, **cand}})
                i += 1
    return tasks


def fitness(spec: TuneSpec, rows: list[dict]) -> tuple[float, int, float]:
    """``(f, misses, objective)`` of one candidate's rows (see the module docstring)."""
    goals = spec.plant_spec().goal_items()
    objs, misses = [], 0
    for r in rows:
        if r["status"] != "ok":
            misses += 1
            objs.append(FAILED_OBJECTIVE)
            continue
        ok, _, _ = evaluate_goals(r["metrics"], goals)
        v = r["metrics"].get(spec.objective)
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
            ok, v = False, FAILED_OBJECTIVE
        misses += 0 if ok else 1
        objs.append(float(v))
    obj = max(objs) if spec.reduce == "max" else float(np.mean(objs))
    return obj + PENALTY * misses, misses, obj


def run_tune(spec: TuneSpec, out_file: str | os.PathLike, *, workers: int | None = None,
             scheduler: str | None = None, client=None, generations: int | None = None,
             progress: bool = True) -> TuneResult:
    # Validate every run configuration before anything runs.
    try:
        base = spec.base_values()
        for name, low, _high in spec.variables:
            if base[name] > 0.0 and low < 0.0:  # a positive gain does not change sign
                raise SpecError(f"variable {name}: low must be >= 0 (a gain, {base[name]:g} in the base set), "
                                f"got {low!r}")
        tasks = _tasks(spec, [base], 0)
        for t in tasks:
            _run_config(t)
        _check_objective(spec, tasks[0])
    except SpecError:
        raise
    except ValueError as exc:
        raise SpecError(" ".join(str(exc).split())) from None
    gens = generations or spec.generations
    from scenarios.output import OutputLock, check_output_file

    out = Path(out_file)
    _make_parent(out)
    check_output_file(out, "gain-set file")  # before hours of tuning: refused at once
    with OutputLock(out, "tune"):
        return _run_tune(spec, out, workers=workers, scheduler=scheduler, client=client, gens=gens,
                         progress=progress, base=base)


def _check_objective(spec: TuneSpec, task: dict) -> None:
    """The objective is a metric of the scenarios' runs (one control period of the first task, in this process,
    for the names): else a :class:`SpecError` before anything is tuned."""
    import dataclasses as _dc

    from scenarios.runner import run

    config = _run_config(task)
    try:
        probe = run(_dc.replace(config, duration_s=0.01, write=False, record=False))
    except (ValueError, FloatingPointError):
        return  # the base run fails on its own: the tune says so
    if spec.objective not in probe.metrics:
        known = ", ".join(sorted(k for k, v in probe.metrics.items()
                                 if isinstance(v, (int, float)) and not isinstance(v, bool)))
        raise SpecError(f"objective {spec.objective!r} is no metric of {task['scenario']}'s runs; known: {known}")


def _make_parent(out: Path) -> None:
    from scenarios.output import OutputError, os_error_text

    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create the directory of {os_error_text(exc, out)}") from None


def _run_tune(spec: TuneSpec, out: Path, *, workers, scheduler, client, gens: int, progress: bool,
              base: dict) -> TuneResult:
    import cma
    from distributed import Client

    from scenarios.parameters import write_settings_file

    own_cluster = own_client = None
    t0 = time.perf_counter()
    history = []
    try:
        if client is None:
            if scheduler:
                from scenarios.sweep import connect

                own_client = client = connect(scheduler)
            else:
                own_cluster = local_cluster(workers or os.cpu_count() or 1)
                own_client = client = Client(own_cluster)
                client.run(_ignore_sigint)
        x0 = spec.encode(base)
        es = cma.CMAEvolutionStrategy(x0, spec.sigma0, {
            "bounds": [0.0, 1.0], "popsize": spec.population, "seed": spec.seed + 1, "verbose": -9,
            "maxiter": gens})
        best = (math.inf, base, None)
        base_f = None
        n_eval = 0
        from scenarios.progress import bar as progress_bar

        bar = progress_bar(gens, "tune", unit="generation", enabled=progress)
        for g in range(gens):
            xs = es.ask()
            cands = [spec.decode(x) for x in xs]
            if g == 0:
                cands = [base] + cands
            tasks = _tasks(spec, cands, n_eval)
            results = client.gather(client.map(run_variant, tasks, pure=False))
            n_eval += len(tasks)
            by: dict[int, list] = {}
            for t, r in zip(tasks, results):
                by.setdefault(t["candidate"], []).append(r)
            fs = []
            for ci, cand in enumerate(cands):
                f, misses, obj = fitness(spec, by[ci])
                fs.append(f)
                if f < best[0]:
                    best = (f, cand, (misses, obj))
            if g == 0:
                base_f = fs[0]
                fs = fs[1:]
            es.tell(xs, fs)
            history.append({"generation": g, "best_f": float(min(fs)), "median_f": float(np.median(fs)),
                            "best_so_far": float(best[0])})
            bar.update(1)
            bar.set_postfix_str(f"best {best[0]:.4g} (base {base_f:.4g})")
        bar.close()
    finally:
        from scenarios.sweep import close_cluster

        close_cluster(own_client, own_cluster)
    tuned = spec.settings_of(best[1])
    wall = time.perf_counter() - t0
    meta = {"spec": spec.name, "objective": spec.objective, "reduce": spec.reduce, "penalty": PENALTY,
            "best_fitness": float(best[0]), "base_fitness": float(base_f), "generations": gens,
            "population": spec.population, "evaluations": n_eval, "scenarios": list(spec.scenarios),
            "plants": len(spec.plants_list()), "seed": spec.seed}
    write_settings_file(out, tuned, spec.base_settings(), controller=spec.controller, base=spec.base, tuning=meta)
    return TuneResult(best[1], float(best[0]), float(base_f), history, out, n_eval, wall)


def add_arguments(p) -> None:
    p.add_argument("spec", metavar="SPEC", help="a tune spec file (TOML) or a shipped spec name")
    p.add_argument("--out", required=True, help="gain-set file to write (TOML)")
    p.add_argument("--workers", type=int, default=None, help="worker processes of the local cluster")
    p.add_argument("--scheduler", default=None, help="address of a running Dask scheduler")
    p.add_argument("--generations", type=int, default=None, help="override the spec's generations")
    p.add_argument("--no-progress", action="store_true", help="no progress line")


def command(args, parser) -> int:
    from scenarios.output import OutputBusy, OutputError

    try:
        if args.generations is not None and args.generations < 1:
            raise SpecError(f"--generations must be >= 1, got {args.generations}")
        if args.workers is not None and args.workers < 1:
            raise SpecError(f"--workers must be >= 1, got {args.workers}")
        from scenarios.sweep import check_scheduler

        check_scheduler(args.scheduler)
        spec = load_tune_spec(args.spec)
        result = run_tune(spec, args.out, workers=args.workers, scheduler=args.scheduler,
                          generations=args.generations, progress=not args.no_progress)
    except SpecError as exc:
        parser.error(" ".join(str(exc).split()))
        return 2
    except OutputBusy as exc:
        print(f"python -m scenarios tune: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 5
    except (OSError, OutputError) as exc:
        print(f"python -m scenarios tune: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 3
    print(json.dumps({"best": result.best_values, "best_fitness": result.best_fitness,
                      "base_fitness": result.base_fitness, "evaluations": result.evaluations,
                      "wall_s": round(result.wall_s, 1), "history": result.history}, indent=2))
    print(f"wrote {result.path}")
    return 0
