"""The ``eig`` case ``pendulum``: hanging at rest, one 2 ms control period linearised.

Open loop: the motor at 0 V (its back-EMF still brakes).  Closed loop: the
default PD gains on ideal sensors, reference 0.  ``python -m scenarios eig
pendulum --closed-loop``; the analytic counterpart is in ``docs/pendulum.md``.
"""

from __future__ import annotations


def build(closed_loop: bool) -> dict:
    """What :func:`scenarios.linearize.eigen_of_case` needs (see :class:`scenarios.system.Linearization`)."""
    import numpy as np

    from systems.pendulum.controllers import PDController, settings
    from systems.pendulum.params import CONTROL_PERIOD_S
    from systems.pendulum.plant import PendulumPlant
    from systems.pendulum.sensors import PendulumSensors

    plant = PendulumPlant()
    plant.start()
    if not closed_loop:
        return {"plant": plant, "period_s": CONTROL_PERIOD_S, "command": (0.0,)}
    sensors = PendulumSensors(plant, np.random.default_rng(0), ideal=True)
    controller = PDController(plant.params, settings("pd"), lambda t_s: (0.0, 0.0))
    return {"plant": plant, "period_s": CONTROL_PERIOD_S, "sensors": sensors, "controller": controller}
