"""Gymnasium environments of the project's systems (``pip install -e '.[gym]'``).

Importing this module registers one env per system of
:data:`scenarios.registry.SYSTEMS`, under the namespace ``flexboom``, with
the id made from the system's name in CamelCase (:func:`env_id`):
``flexboom/Boom-v0``, ``flexboom/CartArm-v0``, ``flexboom/Crane-v0``, and
any system added to the registry.  Each is the one class :class:`ScenarioEnv`
built from the system's declaration alone (its scenarios and its
:class:`scenarios.system.GymSpec`, ``System.gym``)::

    gymnasium.make("scenarios.gym:flexboom/Boom-v0", scenario="measurement2")

imports the module and makes the env on that scenario (default: the
system's first closed-loop scenario).  The plant, its initial state and its
sensors are the ones ``python -m scenarios run SCENARIO --seed K`` builds:
the env is made from the same :class:`scenarios.system.Setup`.

Spaces and signals
------------------
*Observation* — ``Box(-100, 100, (n,), float64)``: what the system's
controllers read, the sensors' measurement record (a NamedTuple or frozen
dataclass of floats and tuples of floats) flattened field by field, then
the scenario's reference at the sample time (``GymSpec.reference``), then
each reference's rate ``NAME_rate`` (its central difference over one
control period each side, in the reference's unit per second, on the
reference's scale), so that a policy sees where the path goes without
learning it as a function of time.
:attr:`ScenarioEnv.obs_names` names the entries (a field ``f`` holding a
tuple gives ``f_1``, ``f_2``, ...; a nested one ``f_1_1``, ...),
:attr:`ScenarioEnv.obs_units` their units and :attr:`ScenarioEnv.obs_scales`
the scales: entry = value / scale, clipped to ±100.  A scale is the one the
system declares (``GymSpec.scales``, by record field or entry name; 1 if
undeclared) rounded to the nearest power of two, so that
:meth:`ScenarioEnv.measurements` gives the controllers' record back bit for
bit; the sample time's scale is the episode's duration (rounded likewise).
How an entry reads:

=================  =========  =======  =============================================
entry              unit       scale    observation entry
=================  =========  =======  =============================================
``t_s``            (s)        16       sample time / 16 s (a 13 s episode)
``gyro_rad_s_1``   (rad/s)    1        first entry of the record's field ``gyro_rad_s``
``p_a_pa``         (Pa)       2^23     pressure / 8.39 MPa (declared 1e7 Pa)
``tip_ref``        (m)        1        a reference entry
``tip_ref_rate``   (m/s)      1        its rate
=================  =========  =======  =============================================

Other systems' entries have their own units, e.g. a joint torque in
(N m), a force in (N), a voltage in (V).  ``python -m scenarios.gym
SYSTEM`` prints a system's whole table (:func:`describe`).

*Action* — ``Box(-1, 1, (n_commands,), float32)``, one entry per command of
the plant (``Plant.command_names``), mapped linearly onto the command's
physical range ``GymSpec.command_range`` (``low + (a + 1)/2 (high - low)``:
``a = 0`` is the middle of the range, ``a = ±1`` its ends; ±1 in the
command's unit where undeclared); :attr:`ScenarioEnv.command_ranges` lists
them, :meth:`ScenarioEnv.command_of` / :meth:`ScenarioEnv.action_of`
convert, :meth:`ScenarioEnv.step_command` steps with a physical command.

``normalize=False`` gives the physical values instead: the observation
unscaled (SI, unbounded) and the action in the commands' physical ranges
(``Box(low, high)``, e.g. ±10 V; ``step(a)`` is then :meth:`ScenarioEnv.step_command`).
The default, ``normalize=True``, is what a learning algorithm wants.

*Step* — one control period of the scenario's controller
(``controller.sample_time_s``): the command is held over the plant's
physics sub-steps (its compiled ``advance(command, n)`` where it has one,
else ``n`` calls of ``step``), exactly like :mod:`scenarios.loop`; then the
sensors are sampled.

*Reward* — ``r = -log(1 + cost)`` of the system's ``GymSpec.cost(row,
action)`` at the state the step reaches (the boom's: ``cost = ((tip_ref -
tip_true) / 10 mm)^2 + 0.01 a^2``), ``row`` the ground truth and the
reference by name, ``action`` the normalised command.  A cost is a sum of
squared errors over their tolerances (1 at the tolerance), so ``r`` is 0 on
target, -0.69 at the tolerance, -4.6 at ten times it and -9.2 at a hundred:
O(1) per step whatever the error, in the order of the quadratic cost
(``info["cost"]`` holds that cost).  A non-finite state gives
``-log(1 + 1e12) = -27.6``.  Without a declared cost the reward is 0.

*terminated* — the plant left its safe range (``GymSpec.safety``, the
reason in ``info["termination"]``) or its state is not finite.
*truncated* — the scenario's duration (or ``duration_s``) is reached: an
episode has ``round(duration / period)`` steps (``spec.max_episode_steps``),
the ``round(duration / period) + 1`` samples of ``scenarios run``.  Note
that the reward is negative, so an agent may learn to end a bad episode
early; wrap the env with a termination penalty where that matters.

*info* — the ground truth (every ``Plant.truth_names`` value), the
reference, ``t_s`` and ``cost`` (``seed`` at reset); it never enters the
observation.

Seeding — ``reset(seed=K)`` builds the run with seed ``K``: the sensor
noise and biases are those of ``python -m scenarios run SCENARIO --seed K``.
``reset()`` without a seed draws the next run's seed from the env's
``np_random``.  Each reset builds the scenario anew (its setup's cost).

Speed — ``flexboom/Boom-v0`` steps at about 6 000 steps/s on one core of
the development machine (zero action, 2 ms steps, 4 physics sub-steps each:
12× real time; ``tests/scenarios/test_gym_rl.py`` measures it), the plant's
compiled ``advance`` and the sensors taking most of it.  A small
stable-baselines3 PPO agent (the ``rl`` extra) trained for 60 000 steps on
measurement 1's first 4 s beats the zero action on the tip error (the slow
test there; the README states what it reached).

Rendering — ``render_mode="rgb_array"``: an RGB frame of the MuJoCo scene
(:mod:`scenarios.render`, headless; ``MUJOCO_GL=egl`` is set if unset).

Registered systems
------------------
The tables as :func:`describe` gives them today (units SI; *scale* as used).

``flexboom/Boom-v0`` (default ``measurement1``, 2 ms steps, 6500 steps):

=======================  =======  =====  ===============================================
observation              unit     scale  what
=======================  =======  =====  ===============================================
``t_s``                  (s)      16     sample time
``theta_rad``            (rad)    1      encoder boom angle
``gyro_rad_s_k``         (rad/s)  1      rate of IMU k = 1, 2, 3
``accel_m_s2_k_j``       (m/s²)   8      IMU k specific force, j = 1 axial, 2 transverse
``p_a_pa``, ``p_b_pa``   (Pa)     2^23   chamber pressure transducers
``p_s_pa``               (Pa)     2^23   supply pressure transducer
``u_applied_v``          (V)      8      valve voltage applied last
``theta_ref``            (rad)    1      requested boom angle
``tip_ref``              (m)      1      requested tip arc
``theta_ref_rate``       (rad/s)  1      its rate
``tip_ref_rate``         (m/s)    1      its rate
=======================  =======  =====  ===============================================

Action ``u`` (V) in [-10, 10].  Cost ``((tip_ref - tip_true)/10 mm)^2 +
0.01 a^2``; safe: end stops not hit hard, chamber pressures in [-1 bar,
1.5 × relief].

``flexboom/CartArm-v0`` (default ``cart-arm-maneuver``, 2 ms steps, 7500 steps):

=================================  =======  =====  ==========================================
observation                        unit     scale  what
=================================  =======  =====  ==========================================
``t_s``                            (s)      16     sample time
``cart_x_m``                       (m)      1      cart potentiometer
``theta1_rad``, ``theta2_rad``     (rad)    1      hub / elbow potentiometers (θ2 = 0: one arm)
``cart_v_m_s``                     (m/s)    1      cart tachometer
``theta1_dot_rad_s``, ``..2..``    (rad/s)  1      hub / elbow tachometers
``strain1_k``, ``strain2_k``       (-)      2^-13  strain gauges of arm 1 / the forearm
``v_applied_k``                    (V)      8      motor voltages applied last
``cart_x_ref``                     (m)      1      cart reference
``theta1_ref`` [, ``theta2_ref``]  (rad)    1      arm-angle references
``..._ref_rate``                   (../s)   1      each reference's rate
=================================  =======  =====  ==========================================

Actions ``v0`` (cart), ``v1`` (arm) [, ``v2`` (forearm)] (V) in [-10, 10].
Cost: reference tracking of the true cart (0.1 m) and angles (0.1 rad),
the tip deflections (10 mm), 0.01 × effort; safe: the cart within ±3 m.

``flexboom/Crane-v0`` (default ``crane-force-ramp``, 3 ms steps, 1333 steps):

=================================  =======  =====  ==========================================
observation                        unit     scale  what
=================================  =======  =====  ==========================================
``t_s``                            (s)      4      sample time
``q1_rad``, ``q2_rad``             (rad)    1      encoders: boom, jib relative to the boom
``p_a_pa_k``, ``p_b_pa_k``         (Pa)     2^23   chamber pressures of cylinder k = 1, 2
``p_s_pa_k``                       (Pa)     2^23   supply pressure at valve k
``u_applied_v_k``                  (V)      8      valve voltages applied last
``f_ref``                          (N)      2^13   desired contact force (< 0: down)
``x_ref``, ``y_ref``               (m)      1      desired end effector (planar frame)
``contact``                        (-)      1      δ_f: 1 force/motion task, 0 free space
``..._rate``                       (../s)   ..     each reference's rate
=================================  =======  =====  ==========================================

Actions ``u1`` (lift), ``u2`` (jib) (V) in [-10, 10].  Cost: the true
contact force (1 kN, in contact), X and free-space Y of the end effector
(10 mm), 0.01 × effort; safe: chamber pressures in [-1 bar, 1.5 × relief],
both closed chains shut.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

NAMESPACE = "flexboom"
#: Bound of the observation Box (scaled entries are clipped to it).
OBS_BOUND = 100.0
#: The suffix of a reference's rate entry (``theta_ref`` → ``theta_ref_rate``).
RATE_SUFFIX = "_rate"
#: The cost of a step that reaches a non-finite state (reward -log(1 + 1e12) = -27.6).
NONFINITE_COST = 1e12
#: System name -> env id, filled by :func:`register`.
ENV_IDS: dict[str, str] = {}


def env_id(system_name: str) -> str:
    """The env id of a system: ``flexboom/<name in CamelCase>-v0`` (``cart-arm`` → ``flexboom/CartArm-v0``)."""
    parts = [p for p in re.split(r"[^0-9A-Za-z]+", system_name) if p]
    if not parts:
        raise ValueError(f"system name {system_name!r} gives no env id")
    return f"{NAMESPACE}/{''.join(p[:1].upper() + p[1:] for p in parts)}-v0"


def power_of_two(scale: float) -> float:
    """``scale`` rounded to the nearest power of two (in log2): division by it is exact."""
    if not (math.isfinite(scale) and scale > 0.0):
        raise ValueError(f"a scale must be finite and > 0, got {scale!r}")
    return math.ldexp(1.0, round(math.log2(scale)))


# -- the measurement record as a vector --------------------------------------------------------


def _shape(value: Any, where: str):
    """None for a number, a tuple of the children's shapes for a sequence."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (tuple, list)):
        return tuple(_shape(v, f"{where}[{i}]") for i, v in enumerate(value))
    if isinstance(value, (bool, int, float, np.floating, np.integer)):
        return None
    raise TypeError(f"measurement entry {where} is a {type(value).__name__}, not a number or a tuple of them")


def _names(name: str, shape) -> list[str]:
    if shape is None:
        return [name]
    return [n for i, s in enumerate(shape) for n in _names(f"{name}_{i + 1}", s)]


def _leaves(value, shape, out: list) -> None:
    if shape is None:
        out.append(value)
        return
    if len(value) != len(shape):
        raise ValueError("a measurement record of another shape")
    for v, s in zip(value, shape):
        _leaves(v, s, out)


def _rebuild(shape, values, i: int):
    if shape is None:
        return values[i], i + 1
    items = []
    for s in shape:
        item, i = _rebuild(s, values, i)
        items.append(item)
    return tuple(items), i



def checked_vector(value: Any, names: Sequence[str], what: str) -> np.ndarray:
    """``value`` as a float vector of one entry per name: shape ``(n,)`` (a scalar too where ``n == 1``),
    real numbers (no bool, complex, text or object), all finite; else one ``ValueError`` line."""
    n = len(names)
    shown = " ".join(repr(value).split())[:80]
    try:
        arr = np.asarray(value) if not isinstance(value, np.ndarray) else value
    except (ValueError, TypeError):  # a ragged nesting
        raise ValueError(f"{what} must have shape ({n},) {tuple(names)}, got a ragged sequence: {shown}") from None
    if arr.dtype.kind not in "iuf":
        kind = {"b": "bool", "c": "complex", "U": "text", "S": "bytes", "O": "objects"}.get(arr.dtype.kind, str(arr.dtype))
        raise ValueError(f"{what} must be {n} real number{'s' if n != 1 else ''} {tuple(names)}, got {kind}: {shown}")
    if arr.shape != (n,) and not (n == 1 and arr.shape == ()):
        raise ValueError(f"{what} must have shape ({n},) {tuple(names)}, got shape {arr.shape}: {shown}")
    out = arr.astype(float).reshape(n)
    if not np.all(np.isfinite(out)):
        raise ValueError(f"{what} must be finite, got {shown}")
    return out


def _check_arguments(*, render_width: Any, render_height: Any, magnify: Any, duration_s: Any) -> None:
    """The env's own keyword arguments (the run's options are checked by the run configuration)."""
    for name, v in (("render_width", render_width), ("render_height", render_height)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 16 <= v <= 4096:
            raise ValueError(f"{name} must be an integer number of pixels in [16, 4096], got {v!r}")
    if isinstance(magnify, bool) or not isinstance(magnify, (int, float)) or not (math.isfinite(magnify)
                                                                                  and 0.0 < magnify <= 1000.0):
        raise ValueError(f"magnify must be a number in (0, 1000], got {magnify!r}")
    if duration_s is not None and (isinstance(duration_s, bool) or not isinstance(duration_s, (int, float))
                                   or not (math.isfinite(duration_s) and duration_s > 0.0)):
        raise ValueError(f"duration_s must be a time > 0 s (at most the run's limit), got {duration_s!r}")

class RecordLayout:
    """Entry names, flattening and rebuilding of one sensor-record type.

    Parameters
    ----------
    sample
        One record: a NamedTuple or a dataclass whose fields are numbers
        and (nested) tuples of numbers (entries named after the fields), or
        a bare number, tuple or 1-D array (entries ``meas``, ``meas_k``).
    """

    #: The field name of a bare record.
    BARE = "meas"

    def __init__(self, sample: Any) -> None:
        self.type = type(sample)
        self.bare = False
        if hasattr(sample, "_fields"):
            fields = tuple(sample._fields)
        elif dataclasses.is_dataclass(sample) and not isinstance(sample, type):
            fields = tuple(f.name for f in dataclasses.fields(sample))
        else:
            self.bare = True
            fields = (self.BARE,)
        self.fields = fields
        self.shapes = tuple(_shape(self._get(sample, f), f) for f in fields)
        names: list[str] = []
        owner: list[str] = []
        for f, s in zip(fields, self.shapes):
            entries = _names(f, s)
            names += entries
            owner += [f] * len(entries)
        self.names = tuple(names)
        #: The record field of each entry.
        self.field_of = tuple(owner)

    def __len__(self) -> int:
        return len(self.names)

    def _get(self, record: Any, field: str):
        if self.bare:
            return record.tolist() if isinstance(record, np.ndarray) else record
        return getattr(record, field)

    def flatten(self, record: Any) -> list[float]:
        """The record's entries in :attr:`names` order."""
        out: list = []
        for f, s in zip(self.fields, self.shapes):
            _leaves(self._get(record, f), s, out)
        if len(out) != len(self.names):
            raise ValueError("a measurement record of another shape")
        return out

    def rebuild(self, values: Sequence[float]) -> Any:
        """The record of ``values`` (in :attr:`names` order; floats)."""
        values = [float(v) for v in values]
        if len(values) != len(self.names):
            raise ValueError(f"expected {len(self.names)} values, got {len(values)}")
        kwargs = {}
        i = 0
        for f, s in zip(self.fields, self.shapes):
            kwargs[f], i = _rebuild(s, values, i)
        if self.bare:
            value = kwargs[self.BARE]
            return np.array(value) if issubclass(self.type, np.ndarray) else value
        return self.type(**kwargs)


# -- the env ----------------------------------------------------------------------------------


class ScenarioEnv(gym.Env):
    """One scenario of one system as a Gymnasium env (see the module docstring).

    Parameters
    ----------
    system : str, optional
        The system's name (``python -m scenarios list``); default: the
        scenario's system.
    scenario : str, optional
        One of the system's closed-loop scenarios (any of its scenarios if
        it has none closed-loop); default ``GymSpec.default_scenario``,
        else the first.
    controller : str, optional
        Which of the system's controllers the underlying :class:`Setup`
        builds (default: the system's first).  The env never runs it: it
        holds the scenario's reference and is there as a reference policy
        (``env.unwrapped.setup.controller``, fed :meth:`measurements`).
    duration_s : float, optional
        Episode length (s); default the scenario's own.
    options, plant : mapping or frozen dataclass, optional
        The scenario's options and the plant options, as for
        :class:`scenarios.runner.RunConfig` (``--option`` / ``--plant``).
    settings : optional
        Controller settings (as ``RunConfig.settings``).
    render_mode : ``"rgb_array"`` or None
    render_width, render_height : int
        Frame size (pixels).
    magnify : float
        Deflection magnification of the rendered frames (1: true shape).
    normalize : bool
        True (default): actions in [-1, 1] and observations over their
        scales (clipped to ±100); False: physical actions and observations.

    Attributes
    ----------
    system : scenarios.system.System
    gym_spec : scenarios.system.GymSpec
    scenario : str
    setup : scenarios.system.Setup
        The current episode's (rebuilt at each reset).
    obs_names, obs_units : tuple of str
        Observation entries and their units (SI, e.g. ``rad/s``, ``N m``).
    obs_scales : ndarray
        Observation entry = value / scale (powers of two; 1 with ``normalize=False``).
    reference_names, reference_rate_names : tuple of str
        The reference entries and their rates (``NAME_rate``), after the sensors' in the observation.
    command_names : tuple of str
    command_ranges : tuple of (float, float)
        Physical range of each command (its unit: the signal table's).
    control_period_s : float
        One step (s).
    n_substeps : int
        Physics steps per env step.
    duration_s : float
        Episode length (s).
    max_steps : int
        Steps per episode (``spec.max_episode_steps``).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, system: str | None = None, scenario: str | None = None, controller: str | None = None, *,
                 duration_s: float | None = None, options: Any = None, plant: Any = None, settings: Any = None,
                 render_mode: str | None = None, render_width: int = 480, render_height: int = 320,
                 magnify: float = 1.0, normalize: bool = True) -> None:
        from scenarios.registry import SCENARIOS, SYSTEMS, system_of
        from scenarios.system import GymSpec

        if system is None and scenario is None:
            raise ValueError(f"give a system ({', '.join(SYSTEMS)}) or a scenario")
        if system is not None and system not in SYSTEMS:
            raise ValueError(f"unknown system {system!r}; known: {', '.join(SYSTEMS)}")
        sys_ = SYSTEMS[system] if system is not None else system_of(scenario)
        spec = sys_.gym() if sys_.gym is not None else GymSpec()
        if not isinstance(spec, GymSpec):
            raise TypeError(f"system {sys_.name!r}: gym() must return a GymSpec, got {type(spec).__name__}")
        allowed = [s.name for s in sys_.scenarios if s.closed_loop] or [s.name for s in sys_.scenarios]
        if scenario is None:
            scenario = spec.default_scenario if spec.default_scenario is not None else allowed[0]
        if scenario not in allowed:
            kind = "closed-loop " if any(s.closed_loop for s in sys_.scenarios) else ""
            raise ValueError(f"scenario must be a {kind}{sys_.name} scenario ({', '.join(allowed)}), got {scenario!r}")
        assert SCENARIOS[scenario].system == sys_.name
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        _check_arguments(render_width=render_width, render_height=render_height, magnify=magnify,
                         duration_s=duration_s)
        self.system = sys_
        self.gym_spec = spec
        self.scenario = scenario
        self.controller_name = controller
        self._duration, self._options, self._plant_opts, self._settings = duration_s, options, plant, settings
        self.render_mode = render_mode
        self.normalize = bool(normalize)
        self._render_size = (int(render_height), int(render_width))
        self._magnify = float(magnify)
        self._renderer = None
        self._spec = None
        self._k: int | None = None

        self._build(0)
        self.plant.start()
        t0 = float(self.plant.data.time)
        self.layout = RecordLayout(self.sensors.sample(t0, self.plant.data))
        ref = self._reference_at(t0)
        self.reference_names = tuple(ref)
        self.reference_rate_names = tuple(f"{n}{RATE_SUFFIX}" for n in self.reference_names)
        self.obs_names = self.layout.names + self.reference_names + self.reference_rate_names
        dup = sorted({n for n in self.obs_names if self.obs_names.count(n) > 1})
        if dup:
            raise ValueError(f"system {sys_.name!r}: observation entries named twice: {dup}")
        clash = sorted(set(self.reference_names) & set(self.plant.truth_names))
        if clash:
            raise ValueError(f"system {sys_.name!r}: reference names that are truth names too: {clash}")
        scales, units = [], []
        owners = self.layout.field_of + self.reference_names + self.reference_names
        for i, (name, owner) in enumerate(zip(self.obs_names, owners)):
            if owner == spec.time_field:
                scale, unit = self.duration_s, "s"
            else:
                scale, unit = spec.scales.get(name) or spec.scales.get(owner) or (1.0, "")
                if i >= len(self.layout) + len(self.reference_names):  # a rate: the reference's scale per second
                    unit = f"{unit}/s" if unit else "1/s"
            scales.append(power_of_two(float(scale)))
            units.append(unit)
        if not self.normalize:
            scales = [1.0] * len(scales)
        self.obs_scales = np.array(scales)
        self._inv_scales = 1.0 / self.obs_scales
        self.obs_units = tuple(units)
        self._n_record = len(self.layout)
        self._n_reference = len(self.reference_names)
        bound = OBS_BOUND if self.normalize else np.inf
        self.observation_space = spaces.Box(-bound, bound, shape=(len(self.obs_names),), dtype=np.float64)
        if self.normalize:
            self.action_space = spaces.Box(-1.0, 1.0, shape=(len(self.command_names),), dtype=np.float32)
        else:
            self.action_space = spaces.Box(self._low.astype(np.float32), self._high.astype(np.float32),
                                           dtype=np.float32)
        self._spec = self._env_spec()

    # -- building --------------------------------------------------------

    def config(self, seed: int):
        """The :class:`scenarios.runner.RunConfig` the env's run is built from (no files)."""
        from scenarios.runner import RunConfig

        return RunConfig(self.scenario, controller=self.controller_name, duration_s=self._duration, seed=int(seed),
                         record=False, write=False, plant=self._plant_opts, options=self._options,
                         settings=self._settings)

    def _build(self, seed: int) -> None:
        from scenarios.loop import substeps
        from scenarios.registry import SCENARIOS

        cfg = self.config(seed)
        setup = SCENARIOS[self.scenario].setup(cfg)
        spec = self.gym_spec
        self.run_config, self.setup = cfg, setup
        self.plant, self.sensors = setup.plant, setup.sensors
        self.control_period_s = float(setup.controller.sample_time_s)
        self.n_substeps = substeps(self.control_period_s, float(self.plant.model.opt.timestep))
        self.duration_s = float(cfg.duration_s if cfg.duration_s is not None else setup.duration_s)
        from scenarios.runner import check_size

        check_size(cfg, self.duration_s, self.control_period_s, self.n_substeps)  # one line past the run's limits
        self.max_steps = max(1, int(round(self.duration_s / self.control_period_s)))
        self._advance_fn = getattr(self.plant, "advance", None)
        self._truth_names = tuple(self.plant.truth_names)
        self.command_names = tuple(self.plant.command_names)
        declared = dict(spec.command_range(setup)) if spec.command_range is not None else {}
        unknown = sorted(set(declared) - set(self.command_names))
        if unknown:
            raise ValueError(f"system {self.system.name!r}: command ranges of unknown commands {unknown}; "
                             f"the plant's: {self.command_names}")
        ranges = tuple((float(lo), float(hi)) for lo, hi in (declared.get(n, (-1.0, 1.0)) for n in self.command_names))
        for name, (lo, hi) in zip(self.command_names, ranges):
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise ValueError(f"system {self.system.name!r}: command {name!r} range must be finite low < high, "
                                 f"got {(lo, hi)}")
        self.command_ranges = ranges
        low, high = np.array([r[0] for r in ranges]), np.array([r[1] for r in ranges])
        self._low, self._high = low, high
        self._mid, self._half = 0.5 * (low + high), 0.5 * (high - low)
        self._reference = spec.reference(setup) if spec.reference is not None else None
        self._safety = spec.safety(setup) if spec.safety is not None else None
        self._cost = spec.cost
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def _env_spec(self):
        from gymnasium.envs.registration import EnvSpec

        kwargs = {"system": self.system.name, "scenario": self.scenario}
        if not self.normalize:
            kwargs["normalize"] = False
        for key, value in (("controller", self.controller_name), ("duration_s", self._duration),
                           ("options", self._options), ("plant", self._plant_opts), ("settings", self._settings)):
            if value is not None:
                kwargs[key] = value
        return EnvSpec(id=env_id(self.system.name), entry_point="scenarios.gym:ScenarioEnv", kwargs=kwargs,
                       max_episode_steps=self.max_steps)

    @property
    def spec(self):
        """The env's :class:`gymnasium.envs.registration.EnvSpec`; ``max_episode_steps`` is the episode's steps."""
        return self._spec

    @spec.setter
    def spec(self, value) -> None:
        # gymnasium.make sets a spec without max_episode_steps: the episode's length is the env's to say.
        if value is not None and getattr(self, "max_steps", None) is not None:
            if value.max_episode_steps != self.max_steps:
                value = dataclasses.replace(value, max_episode_steps=self.max_steps)
        self._spec = value

    # -- conversions -------------------------------------------------------

    def command_of(self, action) -> tuple[float, ...]:
        """The physical command of a normalised action (clipped to [-1, 1])."""
        a = np.clip(np.asarray(action, dtype=float).reshape(-1), -1.0, 1.0)
        return tuple(float(v) for v in self._mid + self._half * a)

    def action_of(self, command) -> np.ndarray:
        """The normalised action (float32, clipped to [-1, 1]) of a physical command."""
        c = np.asarray(command, dtype=float).reshape(-1)
        return np.clip((c - self._mid) / self._half, -1.0, 1.0).astype(np.float32)

    def measurements(self, obs=None):
        """The observation (default: the last one) as the controllers' measurement record.

        Exact (the scales are powers of two) unless an entry was clipped.
        """
        if obs is None:
            return self._meas
        values = np.asarray(obs, dtype=float)[:self._n_record] * self.obs_scales[:self._n_record]
        return self.layout.rebuild(values.tolist())

    def reference(self, obs=None) -> dict[str, float]:
        """The reference entries of the observation (default: the last one), in SI units."""
        if obs is None:
            obs = self._obs
        end = self._n_record + self._n_reference
        values = np.asarray(obs, dtype=float)[self._n_record:end] * self.obs_scales[self._n_record:end]
        return dict(zip(self.reference_names, values.tolist()))

    def reference_rate(self, obs=None) -> dict[str, float]:
        """The reference rates of the observation (default: the last one), in SI units per second."""
        if obs is None:
            obs = self._obs
        start = self._n_record + self._n_reference
        values = np.asarray(obs, dtype=float)[start:] * self.obs_scales[start:]
        return dict(zip(self.reference_rate_names, values.tolist()))

    # -- the API ---------------------------------------------------------

    def _reference_at(self, t_s: float) -> dict[str, float]:
        return {} if self._reference is None else {k: float(v) for k, v in self._reference(t_s).items()}

    def _rates_at(self, t_s: float) -> list[float]:
        """Central differences of the reference over one control period each side (0 without a reference)."""
        if self._reference is None or not self.reference_names:
            return []
        h = self.control_period_s
        after, before = self._reference_at(t_s + h), self._reference_at(t_s - h)
        return [(after[n] - before[n]) / (2.0 * h) for n in self.reference_names]

    def _observe(self, meas, ref: Mapping[str, float]) -> np.ndarray:
        values = self.layout.flatten(meas)
        values += [ref[name] for name in self.reference_names]
        values += self._rates_at(self._t)
        obs = np.array(values, dtype=np.float64) * self._inv_scales
        if not self.normalize:
            return obs
        return np.clip(obs, -OBS_BOUND, OBS_BOUND, out=obs)

    def _row(self, truth, ref: Mapping[str, float]) -> dict[str, float]:
        row = dict(zip(self._truth_names, (float(v) for v in truth)))
        row.update(ref)
        return row

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        run_seed = int(seed) if seed is not None else int(self.np_random.integers(0, 2**31 - 1))
        self._build(run_seed)
        plant = self.plant
        plant.start()
        self._t0 = self._t = float(plant.data.time)
        self._k = 0
        ref = self._reference_at(self._t)
        self._meas = self.sensors.sample(self._t, plant.data)
        self._obs = self._observe(self._meas, ref)
        info = self._row(plant.truth(), ref)
        info["t_s"] = self._t
        info["seed"] = run_seed
        return self._obs.copy(), info

    def step(self, action):
        if not self.normalize:
            return self.step_command(action)
        a = checked_vector(action, self.command_names, "action")
        a = np.clip(a, -1.0, 1.0)  # a finite action beyond [-1, 1] is clipped (the Box's bounds), as is usual
        return self._advance(tuple(float(v) for v in self._mid + self._half * a), a)

    def step_command(self, command: Sequence[float]):
        """:meth:`step` with the physical command (clipped to :attr:`command_ranges`), e.g. a controller's."""
        c = checked_vector(command, self.command_names, "command")
        c = np.clip(c, self._low, self._high)
        return self._advance(tuple(float(v) for v in c), (c - self._mid) / self._half)

    def _advance(self, command: tuple[float, ...], action: np.ndarray):
        if self._k is None:
            raise RuntimeError("call reset() before step()")
        plant = self.plant
        if self._advance_fn is not None:
            self._advance_fn(command, self.n_substeps)
        else:
            for _ in range(self.n_substeps):
                plant.step(command)
        self._k += 1
        t = self._t = self._t0 + self._k * self.control_period_s
        reason = None
        try:
            plant.check(t)
        except FloatingPointError:
            reason = "non-finite state"
        truth = plant.truth()
        ref = self._reference_at(t)
        row = self._row(truth, ref)
        if reason is None and not all(math.isfinite(v) for v in row.values()):
            reason = "non-finite state"
        obs = None
        if reason is None:
            meas = self.sensors.sample(t, plant.data)
            obs = self._observe(meas, ref)
            if np.all(np.isfinite(obs)):
                self._meas, self._obs = meas, obs
            else:
                reason = "non-finite state"
        if reason is None:
            cost = float(self._cost(row, action)) if self._cost is not None else 0.0
            if not (cost >= 0.0 and math.isfinite(cost)):
                raise ValueError(f"system {self.system.name!r}: cost must be finite and >= 0, got {cost!r}")
            reason = self._safety(row) if self._safety is not None else None
        else:
            cost = NONFINITE_COST
        reward = -math.log1p(cost)
        terminated = reason is not None
        truncated = (not terminated) and self._k >= self.max_steps
        info = row
        info["t_s"] = t
        info["cost"] = cost
        if reason is not None:
            info["termination"] = reason
        return self._obs.copy(), float(reward), bool(terminated), bool(truncated), info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        from scenarios.render import SceneRenderer

        if self._renderer is None:
            self._renderer = SceneRenderer(self.plant.model, height=self._render_size[0], width=self._render_size[1],
                                           magnify=self._magnify)
        return self._renderer.render(self.plant.data)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


# -- registration and documentation ------------------------------------------------------------


def register() -> None:
    """Register one env per system of the registry under :data:`NAMESPACE` (done on import; idempotent)."""
    from scenarios.registry import SYSTEMS

    for name in SYSTEMS:
        eid = env_id(name)
        other = next((s for s, i in ENV_IDS.items() if i == eid and s != name), None)
        if other is not None:
            raise RuntimeError(f"systems {other!r} and {name!r} give the same env id {eid!r}")
        ENV_IDS[name] = eid
        if eid not in gym.registry:
            gym.register(id=eid, entry_point="scenarios.gym:ScenarioEnv", kwargs={"system": name},
                         disable_env_checker=False)


def _first_line(fn) -> str:
    """The first paragraph of ``fn``'s docstring on one line, without a leading ````signature``: ````."""
    doc = (getattr(fn, "__doc__", None) or "").strip()
    line = " ".join(doc.split("\n\n", 1)[0].split()) if doc else ""
    return re.sub(r"^``[^`]*``:\s*", "", line)


def describe(system: str | ScenarioEnv, scenario: str | None = None) -> str:
    """Markdown tables of a system's env: observation (unit, scale), action (physical range), reward, safety.

    ``system``: a system's name (the env is built on ``scenario``, so the
    entries are the ones a run has) or an env.
    """
    env = system if isinstance(system, ScenarioEnv) else ScenarioEnv(system, scenario)
    lines = [f"`{env_id(env.system.name)}` on `{env.scenario}`: {env.max_steps} steps of "
             f"{env.control_period_s * 1e3:g} ms ({env.duration_s:g} s), {env.n_substeps} physics sub-steps each.",
             "", "| observation | unit | scale | from |", "|---|---|---|---|"]
    for i, name in enumerate(env.obs_names):
        src = ("sensors" if i < env._n_record else "reference" if i < env._n_record + env._n_reference
               else "reference rate")
        lines.append(f"| `{name}` | {env.obs_units[i] or '?'} | {env.obs_scales[i]:.6g} | {src} |")
    lines += ["", "| action | unit | physical range (a = -1 .. 1) |", "|---|---|---|"]
    table = env.system.signals
    for name, (lo, hi) in zip(env.command_names, env.command_ranges):
        unit = table.unit(name) if name in table else ""
        lines.append(f"| `{name}` | {unit or '?'} | [{lo:g}, {hi:g}] |")
    spec = env.gym_spec
    lines += ["", f"reward = -log(1 + cost); cost: {_first_line(spec.cost) or 'none (reward 0)'}",
              f"terminated: non-finite state; {_first_line(spec.safety) or 'no safety check'}"]
    if env is not system:
        env.close()
    return "\n".join(lines)


os.environ.setdefault("MUJOCO_GL", "egl")
register()

if __name__ == "__main__":
    import sys

    from scenarios.registry import SYSTEMS

    _unknown = [a for a in sys.argv[1:] if a not in SYSTEMS]
    if _unknown:  # one line, as every entry point's
        print(f"python -m scenarios.gym: error: unknown system {_unknown[0]!r}; known: {', '.join(SYSTEMS)}",
              file=sys.stderr)
        sys.exit(2)
    for _name in sys.argv[1:] or list(SYSTEMS):
        print(describe(_name))
        print()
