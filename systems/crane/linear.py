"""The crane's ``eig`` case: open loop at the start pose, valves closed (the hydraulic oil-column modes)."""

from __future__ import annotations


def open_loop(closed_loop: bool) -> dict:
    """The plant at rest at the contact scenarios' start pose, both valves at 0 V (no plate).

    Closed loop is not offered: the VDC's law has internal filter states
    (rate filter, force filters, adaptation) that a static linearisation
    would not capture.
    """
    if closed_loop:
        raise ValueError("the crane offers only the open-loop linearisation (valves at 0 V)")
    from hydraulics import HydraulicActuator
    from systems.crane.model import CranePlantConfig, build_crane
    from systems.crane.params import CRANE_SAMPLE_TIME_S, CraneParams
    from systems.crane.plant import CranePlant
    from systems.crane.scenarios import START_XY_M
    from systems.crane.controllers.vdc.kinematics import CraneKinematics

    params = CraneParams()
    q0 = CraneKinematics(params.geometry).inverse(*START_XY_M)
    plant = CranePlant(build_crane(CranePlantConfig(params=params, q_build_rad=q0)),
                       (HydraulicActuator(params.hydraulics), HydraulicActuator(params.hydraulics)))
    plant.reset_at(*q0)
    plant.start()
    return {"plant": plant, "period_s": CRANE_SAMPLE_TIME_S, "command": (0.0, 0.0)}
