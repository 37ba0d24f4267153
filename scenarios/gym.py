"""Gymnasium environments of the project's systems (``pip install -e '.[gym]'``).

Importing this module registers, under the namespace ``flexboom``:

``flexboom/Boom-v0``
    The thesis boom (:mod:`systems.boom`) on any of its closed-loop
    scenarios (``scenario="measurement1"`` — the default —, ``measurement2``
    ... ``payload``): the reference trajectory, the plant, its initial state
    and its sensors are the ones ``python -m scenarios run SCENARIO`` builds
    (the env is made from the same :class:`scenarios.system.Setup`).

``flexboom/CartArm-v0``
    Seed 004's cart-arm (:mod:`systems.cart_arm`) on its scenarios
    (``cart-arm-maneuver`` — the default —, ``cart-arm-articulated-pm``,
    ``-mp``): :class:`CartArmEnv` (motor voltages in, the potentiometer /
    tachometer / strain-gauge record out, a regulation cost to the origin).

``gymnasium.make("scenarios.gym:flexboom/Boom-v0", scenario="measurement2")``
imports the module and makes the env.  The rest of this docstring is the
boom's; the cart-arm's is on :class:`CartArmEnv`.

Spaces and signals (SI units)
-----------------------------
*Observation* — what the boom's controllers read, the sensors'
:class:`systems.boom.measurements.Measurements` record flattened, ``float64``
(:data:`OBS_NAMES` names the entries, :meth:`BoomEnv.measurements`
turns a vector back into the record):

=====================  =================  ====================================
entry                  Box range          what
=====================  =================  ====================================
``t_s``                [0, duration + 1]  sample time (s)
``theta_rad``          [-π, π]            quantised encoder boom angle (rad)
``gyro_k_rad_s``       [-35, 35]          in-plane rate of IMU k (rad/s, ±2000°/s)
``accel_k_axial``      [-160, 160]        IMU k specific force along the beam (m/s², ±16 g)
``accel_k_transverse`` [-160, 160]        IMU k specific force across the beam (m/s², ±16 g)
``p_a_pa``, ``p_b_pa`` [-1e7, 6e7]        chamber pressure transducers (Pa; range ± noise)
``p_s_pa``             [-1e7, 6e7]        supply pressure transducer (Pa)
``u_applied_v``        [-10, 10]          the valve voltage applied last (V)
=====================  =================  ====================================

*Action* — the valve voltage, ``Box(-10, 10, (1,))`` V (clipped to it).

*Step* — one control period (2 ms): the action is held over the plant's
physics sub-steps (hydraulics, then MuJoCo), exactly like the loop of
:mod:`scenarios.loop`; the observation is then sampled.

*Reward* — a tracking cost on the **true** tip and the valve effort, at the
state the step reaches::

    r = -[ ((tip_ref - tip_true) / 10 mm)^2 + 0.01 (u / 10 V)^2 ]

``tip_ref = L θ_ref + w_static(θ_ref)`` is the requested tip (the run's
``tip_ref`` series: the reference of the requested, ungoverned path), and
``tip_true = L θ + w`` the true tip arc (``tip_true`` series).

*terminated* — the plant left its safe range: the end stops hit hard
(end-stop force above :attr:`BoomEnv.endstop_limit_n`, twice the cylinder's
stall force at the relief pressure), a chamber pressure below -1 bar or
above 1.5 × relief, or a state that is not finite.  *truncated* — the
scenario's duration (or ``duration_s``) is reached: an episode has the
``round(duration / 2 ms)`` steps of ``scenarios run``'s
``round(duration / 2 ms) + 1`` samples.

*info* — the ground truth (every :class:`systems.boom.plant.BoomPlant`
truth value by name, plus ``tip_ref`` and ``theta_ref``) and ``t_s``; it
never enters the observation.

Seeding — ``reset(seed=K)`` builds the run with seed ``K``: the sensor
noise and biases are those of ``python -m scenarios run SCENARIO --seed K``.
``reset()`` without a seed draws the next run's seed from the env's
``np_random``.

Rendering — ``render_mode="rgb_array"``: an RGB frame of the MuJoCo scene
(:mod:`scenarios.render`, headless; ``MUJOCO_GL=egl`` is set if unset).
"""

from __future__ import annotations

import math
import os
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

NAMESPACE = "flexboom"
BOOM_ID = f"{NAMESPACE}/Boom-v0"

#: Reward scales (see the module docstring).
TIP_SCALE_M = 0.01
EFFORT_WEIGHT = 0.01
VALVE_LIMIT_V = 10.0

_GYRO_RANGE = 35.0
_ACCEL_RANGE = 160.0
_P_RANGE = (-1e7, 6e7)


def _obs_names(n_imu: int) -> tuple[str, ...]:
    names = ["t_s", "theta_rad"]
    names += [f"gyro_{k + 1}_rad_s" for k in range(n_imu)]
    for k in range(n_imu):
        names += [f"accel_{k + 1}_axial_m_s2", f"accel_{k + 1}_transverse_m_s2"]
    return tuple(names + ["p_a_pa", "p_b_pa", "p_s_pa", "u_applied_v"])


#: Names of the observation entries (the boom's three IMUs).
OBS_NAMES = _obs_names(3)


def flatten(meas, n_imu: int) -> np.ndarray:
    """A :class:`systems.boom.measurements.Measurements` as the env's observation vector."""
    out = np.empty(2 + 3 * n_imu + 4)
    out[0], out[1] = meas.t_s, meas.theta_rad
    out[2:2 + n_imu] = meas.gyro_rad_s
    out[2 + n_imu:2 + 3 * n_imu] = np.asarray(meas.accel_m_s2, dtype=float).reshape(-1)
    out[2 + 3 * n_imu:] = (meas.p_a_pa, meas.p_b_pa, meas.p_s_pa, meas.u_applied_v)
    return out


def unflatten(obs, n_imu: int):
    """The observation vector back as the :class:`systems.boom.measurements.Measurements` record."""
    from systems.boom.measurements import Measurements

    v = [float(x) for x in obs]
    acc = v[2 + n_imu:2 + 3 * n_imu]
    return Measurements(
        v[0], v[1], tuple(v[2:2 + n_imu]), tuple((acc[2 * k], acc[2 * k + 1]) for k in range(n_imu)),
        v[2 + 3 * n_imu], v[3 + 3 * n_imu], v[4 + 3 * n_imu], v[5 + 3 * n_imu],
    )


class _ScenarioEnv(gym.Env):
    """What the project's envs share: the run configuration of a scenario (no files)."""

    def config(self, seed: int):
        """The :class:`scenarios.runner.RunConfig` the env's run is built from (no files)."""
        from scenarios.runner import RunConfig

        return RunConfig(self.scenario, controller=self.controller_name, duration_s=self._duration, seed=int(seed),
                         record=False, write=False, plant=self._plant_opts, options=self._options,
                         settings=self._settings)


class BoomEnv(_ScenarioEnv):
    """The thesis boom as a Gymnasium env (see the module docstring).

    Parameters
    ----------
    scenario : str
        A closed-loop boom scenario (``python -m scenarios list``).
    controller : str
        Which of the system's controllers the underlying :class:`Setup` builds
        (``vdc`` or ``p``).  The env never runs it; it is there as a reference
        policy (``env.unwrapped.setup.controller``) and it carries the
        scenario's reference trajectory.
    duration_s : float, optional
        Episode length (s); default the scenario's own.
    options, plant : mapping or frozen dataclass, optional
        The scenario's options and the plant options, as for
        :class:`scenarios.runner.RunConfig` (``--option`` / ``--plant``).
    settings : optional
        Controller settings (as ``RunConfig.settings``).
    render_mode : ``"rgb_array"`` or None
    render_width, render_height : int
    magnify : float
        Deflection magnification of the rendered frames (1: true shape).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, scenario: str = "measurement1", controller: str = "vdc", *, duration_s: float | None = None,
                 options: Any = None, plant: Any = None, settings: Any = None, render_mode: str | None = None,
                 render_width: int = 480, render_height: int = 320, magnify: float = 1.0) -> None:
        from scenarios.registry import SCENARIOS, system_of

        if scenario not in SCENARIOS or system_of(scenario).name != "boom" or not SCENARIOS[scenario].closed_loop:
            boom = [s.name for s in SCENARIOS.values() if s.closed_loop and system_of(s.name).name == "boom"]
            raise ValueError(f"scenario must be a closed-loop boom scenario ({', '.join(boom)}), got {scenario!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.scenario = scenario
        self.controller_name = controller
        self._duration = duration_s
        self._options, self._plant_opts, self._settings = options, plant, settings
        self.render_mode = render_mode
        self._render_size = (int(render_height), int(render_width))
        self._magnify = float(magnify)
        self._renderer = None
        self._seed: int = 0
        self._build(0)
        n = self.n_imu
        duration = self.duration_s
        low = [0.0, -math.pi] + [-_GYRO_RANGE] * n + [-_ACCEL_RANGE] * (2 * n) + [_P_RANGE[0]] * 3 + [-VALVE_LIMIT_V]
        high = [duration + 1.0, math.pi] + [_GYRO_RANGE] * n + [_ACCEL_RANGE] * (2 * n) + [_P_RANGE[1]] * 3 + [
            VALVE_LIMIT_V]
        self.observation_space = spaces.Box(np.array(low), np.array(high), dtype=np.float64)
        self.action_space = spaces.Box(-VALVE_LIMIT_V, VALVE_LIMIT_V, shape=(1,), dtype=np.float32)
        self.obs_names = _obs_names(n)

    # -- building --------------------------------------------------------


    def _build(self, seed: int) -> None:
        from scenarios.loop import substeps
        from scenarios.registry import SCENARIOS

        cfg = self.config(seed)
        setup = SCENARIOS[self.scenario].setup(cfg)
        self.run_config = cfg
        self.setup = setup
        self.plant, self.sensors = setup.plant, setup.sensors
        self.n_imu = int(self.sensors.n_imu)
        self.control_period_s = float(setup.controller.sample_time_s)
        self.n_substeps = substeps(self.control_period_s, float(self.plant.model.opt.timestep))
        self.duration_s = float(cfg.duration_s if cfg.duration_s is not None else setup.duration_s)
        self.max_steps = int(round(self.duration_s / self.control_period_s))
        ctrl = setup.controller
        traj = ctrl.trajectory
        self._theta_req = getattr(traj, "requested_position", None) or traj.position
        if hasattr(ctrl, "flex"):
            self._tip_of = lambda th: ctrl.flex.desired_tip(th)[0]
        else:
            L = float(ctrl.boom_length_m) if hasattr(ctrl, "boom_length_m") else float(
                self.plant.built.config.boom.total_length_m)
            static = getattr(ctrl, "static_tip", None)
            self._tip_of = lambda th: L * th + (0.0 if static is None else static(th))
        hyd = self.plant.actuator.params
        self._relief = float(hyd.supply.relief_pressure_pa)
        self.endstop_limit_n = 2.0 * self._relief * float(hyd.cylinder.piston_area_a_m2)
        self._truth_names = tuple(self.plant.truth_names)
        self._i_tip = self._truth_names.index("tip_true")
        self._i_pa, self._i_pb = self._truth_names.index("p_a"), self._truth_names.index("p_b")
        self._i_stop = self._truth_names.index("endstop_force")
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # -- the API ---------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        run_seed = int(seed) if seed is not None else int(self.np_random.integers(0, 2**31 - 1))
        self._seed = run_seed
        self._build(run_seed)
        self.plant.start()
        self._t0 = float(self.plant.data.time)
        self._k = 0
        self._t = self._t0
        meas = self.sensors.sample(self._t, self.plant.data)
        self._meas = meas
        info = self._info(self.plant.truth())
        info["seed"] = run_seed
        return flatten(meas, self.n_imu), info

    def step(self, action):
        if not hasattr(self, "_k"):
            raise RuntimeError("call reset() before step()")
        u = float(np.clip(np.asarray(action, dtype=float).reshape(-1)[0], -VALVE_LIMIT_V, VALVE_LIMIT_V))
        if not math.isfinite(u):
            raise ValueError(f"action must be finite, got {action!r}")
        command = (u,)
        plant = self.plant
        for _ in range(self.n_substeps):
            plant.step(command)
        self._k += 1
        self._t = self._t0 + self._k * self.control_period_s
        truth = plant.truth()
        finite = all(math.isfinite(v) for v in truth)
        terminated = not finite
        if finite:
            meas = self.sensors.sample(self._t, plant.data)
            obs = flatten(meas, self.n_imu)
            if not np.all(np.isfinite(obs)):
                terminated, obs = True, flatten(self._meas, self.n_imu)
            else:
                self._meas = meas
        else:
            obs = flatten(self._meas, self.n_imu)
        info = self._info(truth)
        reason = None
        if terminated:
            reason = "non-finite state"
        elif abs(truth[self._i_stop]) > self.endstop_limit_n:
            reason = "end stop hit hard"
        elif not all(-1e5 <= truth[i] <= 1.5 * self._relief for i in (self._i_pa, self._i_pb)):
            reason = "chamber pressure out of range"
        terminated = reason is not None
        if reason is not None:
            info["termination"] = reason
        e = info["tip_ref"] - truth[self._i_tip] if finite else math.inf
        reward = -((e / TIP_SCALE_M) ** 2 + EFFORT_WEIGHT * (u / VALVE_LIMIT_V) ** 2) if finite else -1e6
        truncated = (not terminated) and self._k >= self.max_steps
        obs = np.clip(obs, self.observation_space.low, self.observation_space.high)
        return obs, float(reward), bool(terminated), bool(truncated), info

    def _info(self, truth) -> dict:
        info = {name: float(v) for name, v in zip(self._truth_names, truth)}
        th = float(self._theta_req(self._t))
        info["theta_ref"] = th
        info["tip_ref"] = float(self._tip_of(th))
        info["t_s"] = self._t
        return info

    def measurements(self, obs=None):
        """The observation (default: the last one) as the controllers' :class:`Measurements` record."""
        return self._meas if obs is None else unflatten(obs, self.n_imu)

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


class CartArmEnv(_ScenarioEnv):
    """Seed 004's cart-arm (:mod:`systems.cart_arm`) as a Gymnasium env.

    Same construction as :class:`BoomEnv`: the plant, initial state and
    sensors of ``python -m scenarios run SCENARIO`` (``cart-arm-maneuver``,
    the default, or ``cart-arm-articulated-pm`` / ``-mp``), built from the
    same :class:`scenarios.system.Setup`.

    *Observation* — the sensors' :class:`systems.cart_arm.measurements.CartArmMeasurements`
    flattened, ``float64``: ``t_s``; the potentiometers (cart y in m, θ1,
    θ2 in rad; θ2 = 0 for one arm); the tachometers (m/s, rad/s); the strain
    gauges of arm 1 and of the forearm (-); the motor voltages applied last
    (V).  :attr:`obs_names` names them; :meth:`measurements` rebuilds the
    record.  Box: ±3 m, ±π rad, ±10 m/s and rad/s, ±0.01 strain, ± the
    voltage limit.

    *Action* — the motor voltages (V), ``Box(-V, V, (n_motors,))`` with V
    the amplifier limit (10 V, :class:`systems.cart_arm.params.CartArmParams`).

    *Reward* — the regulation to the origin (the maneuvers' goal) on the
    **true** state, and the effort::

        r = -[ (cart_x / 0.1 m)^2 + Σ (θ_i / 0.1 rad)^2 + Σ (tip_deflection_i / 10 mm)^2
               + 0.01 Σ (v_k / V)^2 ]

    *terminated* — a non-finite state or the cart beyond ±3 m;
    *truncated* — the scenario's duration.  *info* — the ground truth.
    ``reset(seed=K)`` gives the sensor noise of ``scenarios run --seed K``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}
    CART_LIMIT_M = 3.0

    def __init__(self, scenario: str = "cart-arm-maneuver", controller: str = "fl", *,
                 duration_s: float | None = None, options: Any = None, plant: Any = None, settings: Any = None,
                 render_mode: str | None = None, render_width: int = 480, render_height: int = 320) -> None:
        from scenarios.registry import SCENARIOS, system_of

        if scenario not in SCENARIOS or system_of(scenario).name != "cart-arm":
            arms = [s.name for s in SCENARIOS.values() if system_of(s.name).name == "cart-arm"]
            raise ValueError(f"scenario must be a cart-arm scenario ({', '.join(arms)}), got {scenario!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.scenario, self.controller_name = scenario, controller
        self._duration, self._options, self._plant_opts, self._settings = duration_s, options, plant, settings
        self.render_mode = render_mode
        self._render_size = (int(render_height), int(render_width))
        self._renderer = None
        self._build(0)
        meas = self.sensors.sample(0.0, self.plant.data)
        self._shape = (len(meas.strain1), len(meas.strain2))
        self.obs_names = ("t_s", "cart_x_m", "theta1_rad", "theta2_rad", "cart_v_m_s", "theta1_dot_rad_s",
                          "theta2_dot_rad_s", *(f"strain1_{k + 1}" for k in range(self._shape[0])),
                          *(f"strain2_{k + 1}" for k in range(self._shape[1])),
                          *(f"v{k}_applied_v" for k in range(self.n_motors)))
        vmax = self.voltage_limit_v
        low = [0.0, -self.CART_LIMIT_M, -math.pi, -math.pi, -10.0, -10.0, -10.0] + [-0.01] * sum(self._shape) + [
            -vmax] * self.n_motors
        high = [self.duration_s + 1.0, self.CART_LIMIT_M, math.pi, math.pi, 10.0, 10.0, 10.0] + [0.01] * sum(
            self._shape) + [vmax] * self.n_motors
        self.observation_space = spaces.Box(np.array(low), np.array(high), dtype=np.float64)
        self.action_space = spaces.Box(-vmax, vmax, shape=(self.n_motors,), dtype=np.float32)


    def _build(self, seed: int) -> None:
        from scenarios.loop import substeps
        from scenarios.registry import SCENARIOS

        cfg = self.config(seed)
        setup = SCENARIOS[self.scenario].setup(cfg)
        self.run_config, self.setup = cfg, setup
        self.plant, self.sensors = setup.plant, setup.sensors
        self.n_motors = len(self.plant.command_names)
        self.voltage_limit_v = float(min(m.voltage_limit_v for m in self.plant.motors))
        self.control_period_s = float(setup.controller.sample_time_s)
        self.n_substeps = substeps(self.control_period_s, float(self.plant.model.opt.timestep))
        self.duration_s = float(cfg.duration_s if cfg.duration_s is not None else setup.duration_s)
        self.max_steps = int(round(self.duration_s / self.control_period_s))
        self._truth_names = tuple(self.plant.truth_names)
        names = self._truth_names
        self._i_cost = [(names.index("cart_x"), 0.1)]
        self._i_cost += [(names.index(n), 0.1) for n in ("theta1", "theta2") if n in names]
        self._i_cost += [(names.index(n), 0.01) for n in ("tip_deflection1", "tip_deflection2") if n in names]
        self._i_cart = names.index("cart_x")
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def _flatten(self, meas) -> np.ndarray:
        return np.array([meas.t_s, meas.cart_x_m, meas.theta1_rad, meas.theta2_rad, meas.cart_v_m_s,
                         meas.theta1_dot_rad_s, meas.theta2_dot_rad_s, *meas.strain1, *meas.strain2,
                         *meas.v_applied], dtype=float)

    def measurements(self, obs=None):
        """The observation (default: the last one) as the controllers' measurement record."""
        if obs is None:
            return self._meas
        from systems.cart_arm.measurements import CartArmMeasurements

        v = [float(x) for x in obs]
        n1, n2 = self._shape
        return CartArmMeasurements(v[0], v[1], v[2], v[3], v[4], v[5], v[6], tuple(v[7:7 + n1]),
                                   tuple(v[7 + n1:7 + n1 + n2]), tuple(v[7 + n1 + n2:]))

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        run_seed = int(seed) if seed is not None else int(self.np_random.integers(0, 2**31 - 1))
        self._build(run_seed)
        self.plant.start()
        self._t0 = self._t = float(self.plant.data.time)
        self._k = 0
        self._meas = self.sensors.sample(self._t, self.plant.data)
        info = self._info(self.plant.truth())
        info["seed"] = run_seed
        return self._flatten(self._meas), info

    def _info(self, truth) -> dict:
        info = {name: float(v) for name, v in zip(self._truth_names, truth)}
        info["t_s"] = self._t
        return info

    def step(self, action):
        if not hasattr(self, "_k"):
            raise RuntimeError("call reset() before step()")
        vmax = self.voltage_limit_v
        v = np.clip(np.asarray(action, dtype=float).reshape(-1), -vmax, vmax)
        if v.shape != (self.n_motors,) or not np.all(np.isfinite(v)):
            raise ValueError(f"action must be {self.n_motors} finite voltages, got {action!r}")
        command = tuple(float(x) for x in v)
        for _ in range(self.n_substeps):
            self.plant.step(command)
        self._k += 1
        self._t = self._t0 + self._k * self.control_period_s
        truth = self.plant.truth()
        finite = all(math.isfinite(x) for x in truth)
        if finite:
            self._meas = self.sensors.sample(self._t, self.plant.data)
        info = self._info(truth)
        reason = None
        if not finite:
            reason = "non-finite state"
        elif abs(truth[self._i_cart]) > self.CART_LIMIT_M:
            reason = "cart beyond its rail"
        if reason is not None:
            info["termination"] = reason
        if finite:
            cost = sum((truth[i] / s) ** 2 for i, s in self._i_cost) + EFFORT_WEIGHT * float(np.sum((v / vmax) ** 2))
            reward = -cost
        else:
            reward = -1e6
        terminated = reason is not None
        truncated = (not terminated) and self._k >= self.max_steps
        obs = np.clip(self._flatten(self._meas), self.observation_space.low, self.observation_space.high)
        return obs, float(reward), bool(terminated), bool(truncated), info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        from scenarios.render import SceneRenderer

        if self._renderer is None:
            self._renderer = SceneRenderer(self.plant.model, height=self._render_size[0], width=self._render_size[1])
        return self._renderer.render(self.plant.data)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


CART_ARM_ID = f"{NAMESPACE}/CartArm-v0"


def register() -> None:
    """Register the project's envs under :data:`NAMESPACE` (done on import; idempotent)."""
    if BOOM_ID not in gym.registry:
        gym.register(id=BOOM_ID, entry_point="scenarios.gym:BoomEnv", disable_env_checker=False)
    if CART_ARM_ID not in gym.registry:
        gym.register(id=CART_ARM_ID, entry_point="scenarios.gym:CartArmEnv", disable_env_checker=False)


os.environ.setdefault("MUJOCO_GL", "egl")
register()
