"""The pendulum's scenarios: each builds a :class:`scenarios.system.Setup` from a run's config.

``pendulum-step``: at rest hanging down, the reference steps 0 → 30° at
0.5 s and is held 2.5 s.  ``pendulum-swing``: the reference is a 20°, 0.5 Hz sine
from t = 0 (6 s, three periods).  Both options are in :mod:`systems.pendulum.options`.
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np

from scenarios.system import Setup
from systems.pendulum.metrics import step_metrics, swing_metrics
from systems.pendulum.params import PendulumParams

#: Simulated time after the step (s).
STEP_HOLD_S = 2.5
SWING_PERIODS = 3


def _setup(config, reference, duration_s: float, metrics) -> Setup:
    """Plant at rest hanging down, seeded sensors, the PD controller following ``reference``."""
    from systems.pendulum.controllers import PDController
    from systems.pendulum.plant import PendulumPlant
    from systems.pendulum.sensors import PendulumSensors

    params = PendulumParams()
    plant = PendulumPlant(params, timestep_s=config.plant.timestep_s)
    sensors = PendulumSensors(plant, np.random.default_rng(config.seed))
    target = config.resolved_settings
    controller = PDController(params, target, reference)
    info = {"gains": target.name, "kp_v_rad": controller.kp, "kd_v_s_rad": controller.kd}
    return Setup(plant, sensors, controller, duration_s, config.controller, metrics, info=info)


def step(config) -> Setup:
    """``pendulum-step`` (:class:`systems.pendulum.options.StepOptions`)."""
    o = config.options
    amplitude = math.radians(o.amplitude_deg)

    def reference(t_s: float) -> tuple[float, float]:
        return (amplitude if t_s >= o.step_time_s else 0.0), 0.0

    metrics = partial(step_metrics, amplitude_rad=amplitude, step_time_s=o.step_time_s)
    return _setup(config, reference, o.step_time_s + STEP_HOLD_S, metrics)


def swing(config) -> Setup:
    """``pendulum-swing`` (:class:`systems.pendulum.options.SwingOptions`)."""
    o = config.options
    amplitude, w = math.radians(o.amplitude_deg), 2 * math.pi * o.frequency_hz

    def reference(t_s: float) -> tuple[float, float]:
        return amplitude * math.sin(w * t_s), amplitude * w * math.cos(w * t_s)

    metrics = partial(swing_metrics, period_s=1 / o.frequency_hz)
    return _setup(config, reference, SWING_PERIODS / o.frequency_hz, metrics)
