"""The boom's ``eig`` case: held at mid-stroke, valve at null; closed loop with the P baseline.

The closed loop uses the P law of :mod:`systems.boom.controllers.p` (its command depends
on the encoder angle only) with an ideal encoder (resolution 1e-9°, no
noise): the quantiser is not differentiable.  The state is MuJoCo's qpos and
qvel plus the hydraulic state (pressures, spool, friction), see
:meth:`systems.boom.plant.BoomPlant.get_state`.
"""

from __future__ import annotations

import hydraulics
from systems.boom.params.constants import SAMPLE_TIME_S

MID_STROKE_M = 0.15


def build(closed_loop: bool) -> dict:
    from systems.boom.model import PlantConfig, build_plant
    from systems.boom.plant import BoomPlant
    from systems.boom.scenarios import held_state

    built = build_plant(PlantConfig())
    hyd_params = hydraulics.HydraulicsParams(cylinder=built.config.cylinder)
    data, p_a, p_b = held_state(built, hyd_params, MID_STROKE_M)
    actuator = hydraulics.HydraulicActuator(hyd_params, p_a_pa=p_a, p_b_pa=p_b)
    plant = BoomPlant(built, actuator, data)
    plant.start()
    out = {"plant": plant, "period_s": SAMPLE_TIME_S}
    if not closed_loop:
        out["command"] = (0.0,)
        return out
    import numpy as np

    from systems.boom.controllers.p import PController
    from systems.boom.params import ClosedChainGeometry
    from systems.boom.controllers import PSettings
    from systems.boom.sensors import EncoderParams, SensorParams, SensorSuite
    from vdc.trajectory import CubicPath, Trajectory

    rng = np.random.default_rng(0)
    sensors = SensorSuite(plant, SensorParams(encoder=EncoderParams(resolution_deg=1e-9), noise_scale=0.0), rng,
                          hydraulics.PressureTransducers(hyd_params.transducer, rng=rng, noise_scale=0.0))
    geometry = ClosedChainGeometry()
    theta = float(data.joint("boom_pivot").qpos[0])
    controller = PController(geometry, PSettings().gains, Trajectory(CubicPath(theta, theta, 0.0, 1.0)),
                             cylinder=hyd_params.cylinder)
    out.update(sensors=sensors, controller=controller)
    return out
