"""A DC-motor-driven rigid pendulum under PD position control: the template system.

The smallest complete system, the folder to copy for a new one
(``docs/pendulum.md``).  Importing this package builds nothing: the modules
that need MuJoCo are imported by the scenarios when a run starts.

==================  =====================================================
module              what
==================  =====================================================
``params``          physical parameters (SI), time step, control period
``model``           the MuJoCo model (MJCF string)
``plant``           :class:`PendulumPlant`: MuJoCo + :class:`motors.DCMotor`
``sensors``         encoder (quantised) and tachometer (noisy)
``controllers``     PD with gravity feed-forward, gain sets, ``settings``
``options``         plant and scenario options (frozen, validated)
``signals``         the signal table and the CLI summary
``scenarios``       ``pendulum-step`` and ``pendulum-swing``
``metrics``         step response and tracking error
``linear``          the ``eig`` case ``pendulum``
==================  =====================================================
"""

from __future__ import annotations

from scenarios.system import Linearization, Scenario, SweepDefaults, System, lazy
from systems.pendulum.controllers import GAIN_SETS
from systems.pendulum.options import PendulumPlantOptions, StepOptions, SwingOptions
from systems.pendulum.signals import METRICS, SIGNALS

_SCENARIOS = "systems.pendulum.scenarios"

SYSTEM = System(
    name="pendulum",
    summary="DC-motor-driven rigid pendulum, PD position control (the template system)",
    signals=SIGNALS,
    metrics=METRICS,
    scenarios=(
        Scenario("pendulum-step", "at rest hanging down, reference 0 → 30° at 0.5 s",
                 lazy(_SCENARIOS, "step"), StepOptions),
        Scenario("pendulum-swing", "reference 20° sin(2π 0.5 Hz t), three periods",
                 lazy(_SCENARIOS, "swing"), SwingOptions),
    ),
    controllers=("pd",),
    plant_options=PendulumPlantOptions,
    settings=lazy("systems.pendulum.controllers", "settings"),
    gain_sets=tuple(GAIN_SETS),
    gym=lazy("systems.pendulum.metrics", "gym_spec"),
    sweep=SweepDefaults(objective="settling_time_s"),
    camera="+y",
    scene_name="Pendulum (x-z plane, side view)",
    linearizations=(
        Linearization("pendulum", "hanging at rest, motor at 0 V (closed loop: pd, default gains)",
                      lazy("systems.pendulum.linear", "build")),
    ),
)
