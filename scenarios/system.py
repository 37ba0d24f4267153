"""What a system folder (``systems/<name>/``) declares, and typed run options.

Each system's ``__init__.py`` defines ``SYSTEM = System(...)``: its signal
table, the CLI summary rows, its scenarios (each with a frozen options
dataclass), its controllers and the frozen dataclass of its plant options.
The registry (:mod:`scenarios.registry`) collects them; the runner and the
CLI know systems only through this record.

Options are frozen dataclasses.  :func:`coerce_options` turns a mapping
(the CLI's, a sweep's) into one and refuses an unknown field with a one-line
error naming it and the known ones.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from contextlib import AbstractContextManager
from dataclasses import dataclass, field
from typing import Any

from scenarios.signals import Metric, Signal, SignalTable


def lazy(module: str, name: str) -> Callable:
    """``module.name`` as a callable that imports ``module`` only when called.

    Systems declare their setups, settings and documentation generators
    with it, so that listing the scenarios imports no plant, controller or
    MuJoCo model.
    """

    def call(*args, **kwargs):
        import importlib

        return getattr(importlib.import_module(module), name)(*args, **kwargs)

    call.__name__ = name
    call.__qualname__ = f"lazy({module}.{name})"
    return call


@dataclass(frozen=True)
class NoOptions:
    """A scenario or plant without options."""


def coerce_options(cls: type, value: Any, *, what: str) -> Any:
    """``value`` as an instance of the frozen dataclass ``cls``.

    ``None`` gives the defaults, an instance passes through, a mapping is
    checked field by field (unknown keys are refused).  The dataclass's own
    ``__post_init__`` validates the values.
    """
    if value is None:
        return cls()
    if isinstance(value, cls):
        return value
    if isinstance(value, Mapping):
        known = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(value) - set(known))
        if unknown:
            raise ValueError(
                f"unknown {what} {', '.join(map(repr, unknown))}; known: {', '.join(known) if known else 'none'}"
            )
        from scenarios.validate import check_option_type

        types = {f.name: f.type for f in dataclasses.fields(cls)}
        for key, item in value.items():
            check_option_type(key, item, types[key], what=what)
        try:
            return cls(**value)
        except TypeError as exc:  # a comparison of a value of a type the annotation did not say
            raise ValueError(f"{what}: {' '.join(str(exc).split())}") from None
    raise ValueError(f"{what} must be a {cls.__name__} or a mapping, got {type(value).__name__}")


@dataclass(frozen=True, eq=False)
class Setup:
    """Everything :func:`scenarios.runner.run` needs for one run.

    Attributes
    ----------
    plant, sensors, controller
        The three protocols of :mod:`scenarios.protocols`.
    duration_s : float
        The scenario's simulated time (s).
    controller_name : str
        ``vdc``, ``p``, ``fl``, ... or ``open-loop``.
    metrics : callable
        ``metrics(series) -> dict`` from the run's series.
    info : dict
        Constant entries for ``metrics.json`` (e.g. the gain set's name).
    scene : callable, optional
        ``scene(series) -> dict`` of extra keyword arguments for
        :func:`scenarios.recording.write_recording` (reference/estimate points).
    """

    plant: Any
    sensors: Any
    controller: Any
    duration_s: float
    controller_name: str
    metrics: Callable[[dict], dict]
    info: dict = field(default_factory=dict)
    scene: Callable[[dict], dict] | None = None


@dataclass(frozen=True)
class Scenario:
    """A runnable scenario of one system.

    Attributes
    ----------
    name : str
        Unique over all systems (``python -m scenarios list``).
    summary : str
        One line.
    setup : callable
        ``setup(config: RunConfig) -> Setup`` (the options are ``config.options`` and ``config.plant``).
    options : type
        Frozen dataclass of the scenario's options.
    closed_loop : bool
        Whether ``--controller`` applies.
    system : str
        The system's name (filled in by :class:`System`).
    """

    name: str
    summary: str
    setup: Callable
    options: type = NoOptions
    closed_loop: bool = True
    system: str = ""


@dataclass(frozen=True)
class Linearization:
    """A case for ``python -m scenarios eig NAME`` (see :mod:`scenarios.linearize`).

    ``build(closed_loop: bool) -> dict`` with ``plant`` (at its equilibrium,
    with ``get_state``/``set_state``), ``period_s`` (the control period) and
    either ``command`` (open loop: the held command vector) or ``sensors``
    and ``controller`` (closed loop: noise-free sensors and a controller
    whose law is static at the equilibrium); optionally ``eps`` and
    ``resolve_aliasing`` (True: the eigenvalues are put on the branches of
    the one-physics-step map's, :func:`scenarios.linearize.unalias`).  A
    build that also takes ``segments=N`` serves ``eig --segments N``.
    """

    name: str
    summary: str
    build: Callable


# -- sweeps and tuning (scenarios.sweep, scenarios.tune, scenarios.parameters) ---------------------------


@dataclass(frozen=True)
class SweepDefaults:
    """A system's defaults for :mod:`scenarios.sweep` and :mod:`scenarios.tune` (all optional).

    The parameters themselves need no declaration: :mod:`scenarios.parameters`
    finds them in the plant options, the scenario options and the controllers'
    settings.

    Attributes
    ----------
    aliases : dict
        Alias → parameter name (:mod:`scenarios.parameters`), e.g. a system's
        older or grouped names for some plant options.
    goals : dict
        Metric → bounds (``abs_max``, ``max``, ``min``, ``equals``) of a sweep
        or tune spec that gives no goals; empty: ``finite`` equals true.
    objective : str or None
        The metric a tune spec minimises when it names none.
    table_metrics : tuple of (metric, header)
        The metrics the worst-variant table of ``sweep --markdown`` shows
        (with their column headers), and the summary figure plots first.
    """

    aliases: Mapping[str, str] = field(default_factory=dict)
    goals: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    objective: str | None = None
    table_metrics: tuple[tuple[str, str], ...] = ()


# -- the speed study (scenarios.bench) ------------------------------------------------------------------


@dataclass(frozen=True)
class BenchCase:
    """One case of a system's speed suite (``python -m scenarios bench --suite``).

    Attributes
    ----------
    label : str
        The row's name in the suite's table.
    scenario : str
    controller : str or None
        None: the system's default controller (an open-loop scenario ignores it).
    record : bool
        With the Rerun recording.
    plant : mapping
        Plant options of the case (``--plant KEY=VALUE``), e.g. ``{"segments": 5}``.
    """

    label: str
    scenario: str
    controller: str | None = None
    record: bool = True
    plant: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class BenchTable:
    """A system's own table in the speed suite (e.g. what one of its compiled kernels costs at start).

    Attributes
    ----------
    key : str
        The suite report's key for what :attr:`measure` returns (``--json``).
    measure : callable
        ``measure() -> dict`` (JSON-able); run with the suite's start-up probes.
    markdown : callable
        ``markdown(measured) -> str``: its table (five or more columns, so that
        :func:`scenarios.bench.parse_markdown_ratios` skips it), or "" for none.
    """

    key: str
    measure: Callable[[], dict]
    markdown: Callable[[dict], str]


@dataclass(frozen=True)
class BenchSpec:
    """A system's speed study for :mod:`scenarios.bench` (declare it with :func:`lazy`).

    The first case is what ``python -m scenarios bench`` times by default (its
    speed table, the memory probe, the compile probe of a whole short run).

    Attributes
    ----------
    cases : tuple of BenchCase
        The suite, in the order of its table (labels unique).
    interpreted_cases : tuple of str
        Labels of the cases that run a second time as the interpreted
        reference (needs :attr:`interpreted`).
    interpreted : callable, optional
        ``interpreted() -> context manager``, entered around building a run's
        :class:`Setup`: inside it the plant is built to run interpreted (its
        compiled kernels off).  What it yields, if callable, is then called
        with the built :class:`Setup` (e.g. to switch the controller to its
        interpreted step).
    interpreted_label : str
        Appended to an interpreted case's label.
    tables : tuple of BenchTable
        The system's own tables after the suite's start-up table.
    """

    cases: tuple[BenchCase, ...]
    interpreted_cases: tuple[str, ...] = ()
    interpreted: Callable[[], AbstractContextManager] | None = None
    interpreted_label: str = ", interpreted"
    tables: tuple[BenchTable, ...] = ()

    def __post_init__(self) -> None:
        if not self.cases:
            raise ValueError("a bench spec needs at least one case")
        labels = [c.label for c in self.cases]
        if len(set(labels)) != len(labels):
            raise ValueError(f"bench case labels must be unique, got {labels}")
        unknown = [label for label in self.interpreted_cases if label not in labels]
        if unknown:
            raise ValueError(f"interpreted_cases names no case: {unknown}")
        if self.interpreted_cases and self.interpreted is None:
            raise ValueError("interpreted_cases need an interpreted context (BenchSpec.interpreted)")


@dataclass(frozen=True)
class Command:
    """A command of one system's own: ``python -m scenarios NAME ...``.

    Attributes
    ----------
    name : str
        The sub-command (unique over all systems and the framework's own).
    help : str
        One line for ``--help``.
    add_arguments : callable
        ``add_arguments(parser)`` declares its options (keep it light: it
        runs whenever the CLI builds its parser).
    run : callable
        ``run(args) -> int``: the exit status.
    """

    name: str
    help: str
    add_arguments: Callable[[Any], None]
    run: Callable[[Any], int]


@dataclass(frozen=True)
class System:
    """One system of the project.

    Attributes
    ----------
    name : str
    summary : str
    signals : SignalTable
    metrics : tuple of Metric
        The CLI's run summary rows.
    scenarios : tuple of Scenario
    controllers : tuple of str
        Controller names; the first is the default.
    controller_help : str
        One line per controller for the CLI.
    plant_options : type
        Frozen dataclass of the plant's run options.
    settings : callable
        ``settings(controller, gains_name) -> value``: the controller's
        default settings object (gains etc.) for a run.
    body_entities : dict
        MuJoCo body name → Rerun entity path (others: ``world/<name>``).
    body_patterns : tuple of (regex, format)
        Bodies matched by pattern (first group as int).
    linearizations : tuple of Linearization
    gain_sets : tuple of str
        Names ``--gains`` accepts (empty: the option does not apply).
    derivative_schemes : tuple of str
        Names ``--derivatives`` accepts (how a controller forms its
        derivatives; empty: the option does not apply).  ``settings`` then
        takes ``derivatives=NAME``.
    adaptive_controllers : tuple of str
        Controllers that have a parameter-adaptive variant (``--adapt``);
        ``settings`` then takes ``adapt=True``.
    camera : str
        Recording: the 3-D view's axis (``+y`` side view of the x-z plane,
        ``-z`` top view of the x-y plane).
    scene_name : str
        Recording: title of the 3-D view.
    docs : dict
        Generated block key → generator of its Markdown (``python -m scenarios.docs``; the blocks
        live on ``docs/<package>.md`` unless moved to another page).
    reads_settings_files : bool
        ``settings`` reads gain files itself (otherwise the framework's
        format applies, see :meth:`controller_settings`).
    slow_docs : dict
        Keys of ``docs`` whose generator is too slow for the default docs
        test → the slow test that checks the block instead.
    commands : tuple of Command
        The system's own CLI commands (studies, model descriptions).
    gym : callable, optional
        ``gym() -> GymSpec`` (declare it with :func:`lazy`): the system as a
        reinforcement-learning environment (:mod:`scenarios.gym`); without
        it the env still works (no reference, zero reward, ±1 commands).
    sweep : SweepDefaults
        What sweeps and tunes of this system assume when a spec does not say
        (:class:`SweepDefaults`).
    plot_signals : tuple of Signal
        Figure only: derived signals (``source="derived"``, with ``tab`` and
        ``view``) that ``python -m scenarios.plot`` draws after the table's
        tabs, computed from the CSV; not in the CSV or the recording.
    bench : callable, optional
        ``bench() -> BenchSpec`` (declare it with :func:`lazy`): the system's
        speed study (:mod:`scenarios.bench`); without it ``python -m scenarios
        bench --system NAME`` times its first closed-loop scenario.
    """

    name: str
    summary: str
    signals: SignalTable
    metrics: tuple[Metric, ...]
    scenarios: tuple[Scenario, ...]
    controllers: tuple[str, ...]
    plant_options: type = NoOptions
    settings: Callable[..., Any] | None = None
    body_entities: Mapping[str, str] = field(default_factory=dict)
    body_patterns: tuple[tuple[str, str], ...] = ()
    linearizations: tuple[Linearization, ...] = ()
    gain_sets: tuple[str, ...] = ()
    derivative_schemes: tuple[str, ...] = ()
    adaptive_controllers: tuple[str, ...] = ()
    camera: str = "+y"
    scene_name: str = "Scene"
    docs: Mapping[str, Callable[[], str]] = field(default_factory=dict)
    slow_docs: Mapping[str, str] = field(default_factory=dict)
    reads_settings_files: bool = False
    commands: tuple[Command, ...] = ()
    # -- reinforcement learning (scenarios.gym) --
    gym: Callable[[], GymSpec] | None = None
    sweep: SweepDefaults = field(default_factory=SweepDefaults)
    # The static figure's own derived series (scenarios.plot), beside the signal table's tabs.
    plot_signals: tuple[Signal, ...] = ()
    # The speed study (scenarios.bench).
    bench: Callable[[], BenchSpec] | None = None

    def __post_init__(self) -> None:
        tagged = tuple(dataclasses.replace(s, system=self.name) for s in self.scenarios)
        object.__setattr__(self, "scenarios", tagged)
        if not self.controllers:
            raise ValueError(f"system {self.name!r} declares no controller")

    @property
    def default_controller(self) -> str:
        return self.controllers[0]

    def controller_settings(self, controller: str, gains: str | None = None, **extra) -> Any:
        """The settings of a run: ``settings(controller, gains, **extra)``, or a settings file.

        ``gains`` that is not one of :attr:`gain_sets` but reads as a path
        (``.toml``/``.json``, as ``scenarios tune`` writes) is loaded by
        :func:`scenarios.parameters.load_settings_file` on top of its ``base``
        set, unless the system reads its own files
        (:attr:`reads_settings_files`).
        """
        if self.settings is None:
            return None
        if gains is not None and gains not in self.gain_sets and not self.reads_settings_files:
            from scenarios.parameters import is_settings_file, load_settings_file

            if is_settings_file(gains):
                return load_settings_file(gains, controller, lambda c, b: self.settings(c, b, **extra))
        return self.settings(controller, gains, **extra)


# -- reinforcement learning (scenarios.gym) ---------------------------------------


@dataclass(frozen=True)
class GymSpec:
    """What :mod:`scenarios.gym` needs of a system beyond its scenarios (every entry optional).

    The env's observation is the sensor record plus :attr:`reference`, each
    entry divided by its scale; its action is every command scaled from
    [-1, 1] to :attr:`command_range`; its reward is ``-log(1 + cost)``.

    Attributes
    ----------
    scales : mapping of str to (float, str)
        Observation entry → (scale, unit): a field of the sensor record
        (all its entries) or a reference name; the observation holds
        ``value / scale`` (the scale rounded to a power of two).  Unlisted
        entries: scale 1, unit unknown.
    reference : callable, optional
        ``reference(setup) -> f`` with ``f(t_s) -> dict[str, float]``: the
        scenario's reference signals at sample time ``t_s`` (SI; the signal
        table's names where it has them), read from the :class:`Setup` (its
        controller's trajectory, its ``info``); bound once per episode.
    cost : callable, optional
        ``cost(row, action) -> float >= 0`` of the state a step reaches:
        ``row`` maps the plant's truth names and the reference names to
        their values, ``action`` is the normalised command (ndarray in
        [-1, 1]).  A sum of squared errors over their tolerances (1 at the
        tolerance) keeps the reward O(1).  None: reward 0.
    safety : callable, optional
        ``safety(setup) -> f`` with ``f(row) -> str or None``: why the plant
        left its safe range (the episode terminates), or None; bound once
        per episode.  A non-finite state always terminates.
    command_range : callable, optional
        ``command_range(setup) -> dict[str, (low, high)]``: the physical
        range of each command (its unit: the signal table's).  Unlisted
        commands: (-1, 1).
    time_field : str
        The record's sample-time field: scaled by the episode's duration.
    default_scenario : str, optional
        The env's scenario when none is given (default: the system's first
        closed-loop scenario).
    """

    scales: Mapping[str, tuple[float, str]] = field(default_factory=dict)
    reference: Callable[[Any], Callable[[float], Mapping[str, float]]] | None = None
    cost: Callable[[Mapping[str, float], Any], float] | None = None
    safety: Callable[[Any], Callable[[Mapping[str, float]], str | None]] | None = None
    command_range: Callable[[Any], Mapping[str, tuple[float, float]]] | None = None
    time_field: str = "t_s"
    default_scenario: str | None = None

    def __post_init__(self) -> None:
        for name, value in self.scales.items():
            scale, unit = value
            if not (isinstance(scale, (int, float)) and scale > 0.0 and scale < float("inf")):
                raise ValueError(f"scale of {name!r} must be a finite number > 0, got {scale!r}")
            if not isinstance(unit, str):
                raise ValueError(f"unit of {name!r} must be a string, got {unit!r}")
