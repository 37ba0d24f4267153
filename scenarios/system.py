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
        return cls(**value)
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
        ``setup(config: RunConfig, options, plant_options) -> Setup``.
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
    whose law is static at the equilibrium); optionally ``eps``.
    """

    name: str
    summary: str
    build: Callable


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
        README block key → generator of its Markdown (``python -m scenarios.docs``).
    plot_signals : tuple of Signal
        Figure only: derived signals (``source="derived"``, with ``tab`` and
        ``view``) that ``python -m scenarios.plot`` draws after the table's
        tabs, computed from the CSV; not in the CSV or the recording.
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
    # The static figure's own derived series (scenarios.plot), beside the signal table's tabs.
    plot_signals: tuple[Signal, ...] = ()

    def __post_init__(self) -> None:
        tagged = tuple(dataclasses.replace(s, system=self.name) for s in self.scenarios)
        object.__setattr__(self, "scenarios", tagged)
        if not self.controllers:
            raise ValueError(f"system {self.name!r} declares no controller")

    @property
    def default_controller(self) -> str:
        return self.controllers[0]
