"""The crane's scenarios: seed 001's experiments (Sec. VI-B, VI-C) and a free-space sanity run.

* ``crane-force-ramp``: stationary in X, φ_d 0 → f_max (−8 kN) in ``ramp_s``
  (1, 2 or 4 s, Fig. 8), then held 2 s.
* ``crane-constrained-motion``: φ_d 0 → f_max in 2 s, then 0.5 m along X of
  {C} in 5 s (2-7 s, quintic) holding f_max, then φ_d back to 0 in 7-9 s
  (Figs. 10-12; Table II's phases).
* ``crane-free-motion``: no plate; the foot travels 0.5 m along X in 5 s
  with Y held (δ_f = 0, eq. 22).

The start pose: the foot (frame {G}) at X = 2.5 m, Y = −0.55 m from joint 1,
``gap_m`` above the plate ("just above the wooden palettes", Sec. VI-B);
the crane starts at rest, the chamber pressures balancing the static load.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from systems.crane.params import CRANE_SAMPLE_TIME_S, CraneParams, EnvironmentParams, nominal_model
from scenarios.system import Setup
from systems.crane.metrics import crane_metrics
from systems.crane.controllers.vdc.reference import CraneTask

#: Start of the foot {G} in the planar frame (m) and the plate's centre X (m).
START_XY_M = (2.5, -0.55)
PLATE_X_M = 2.75


def _build(config, task: CraneTask, duration_s: float, *, plate: bool, gap_m: float = 0.001,
           friction: float | None = None, noise: float = 1.0, adapt: bool = True,
           estimate_friction: bool = False, estimate: str = "stick_hold", model: str = "exact",
           calibrate: bool = False) -> Setup:
    from hydraulics import HydraulicActuator
    from systems.crane.model import CranePlantConfig, build_crane
    from systems.crane.controllers import make_controller
    from systems.crane.plant import CranePlant
    from systems.crane.sensors import CraneSensors
    from systems.crane.controllers.vdc.kinematics import CraneKinematics

    params = CraneParams()
    if friction is not None:
        params = dataclasses.replace(params, environment=dataclasses.replace(EnvironmentParams(),
                                                                              friction_coefficient=friction))
    kin = CraneKinematics(params.geometry)
    q0 = kin.inverse(*START_XY_M)
    top = START_XY_M[1] - params.geometry.foot_radius_m - gap_m if plate else None
    built = build_crane(CranePlantConfig(params=params, q_build_rad=q0, plate_x_m=PLATE_X_M, plate_top_y_m=top,
                                         timestep_s=config.plant.timestep_s))
    plant = CranePlant(built, (HydraulicActuator(params.hydraulics), HydraulicActuator(params.hydraulics)))
    plant.reset_at(*q0)
    sensors = CraneSensors(plant, np.random.default_rng(config.seed), noise_scale=noise)
    settings = config.resolved_settings
    settings = dataclasses.replace(settings, adapt_rigid=settings.adapt_rigid and adapt,
                                   adapt_cylinders=settings.adapt_cylinders and adapt,
                                   estimate_friction=settings.estimate_friction or estimate_friction,
                                   estimate_mode=estimate)  # the run option decides: eq15 or stick_hold
    if calibrate:  # ContactOptions.calibrate_s: adapted G(x_c) in eq. 15, rigid estimates held in contact
        settings = dataclasses.replace(settings, estimate_model="adapted", adapt_rigid_in_contact=False)
    believed = params if model == "exact" else nominal_model(params)
    controller, info = make_controller(config.controller, believed, task, settings, sample_time_s=CRANE_SAMPLE_TIME_S)
    info = {**info, "controller_model": model, "ramp_s": task.ramp_down[1] - task.ramp_down[0] if task.contact else None, "f_max_n": task.f_max_n if task.contact else 0.0, "start_xy_m": list(START_XY_M),
            "gap_m": gap_m if plate else None, "friction": params.environment.friction_coefficient if plate else None}
    phases = task.phases() if task.contact else (("free motion", 0.0, duration_s),)

    def metrics(series: dict) -> dict:
        return crane_metrics(series, phases=phases, contact=task.contact, adapters=controller.adapters())

    def scene(series: dict) -> dict:
        n = len(series["t"])
        z0 = params.pivot_height_m
        ref = np.zeros((n, 3))
        ref[:, 0], ref[:, 2] = series["x_ref"], z0 + series["y_ref"]
        true = np.zeros((n, 3))
        true[:, 0], true[:, 2] = series["x"], z0 + series["y"]
        return {"points": {"world/foot/ref": ref, "world/foot/true": true}}

    return Setup(plant, sensors, controller, duration_s, config.controller, metrics, info=info, scene=scene)


def force_ramp(config) -> Setup:
    o = config.options
    task = CraneTask(contact=True, f_max_n=o.f_max_n, ramp_down=(0.0, o.ramp_s))
    return _build(config, task, o.ramp_s + 2.0, plate=True, gap_m=o.gap_m, friction=o.friction,
                  noise=o.sensor_noise_scale, adapt=o.adapt, estimate_friction=o.estimate_friction,
                  estimate=o.estimate, model=o.model)


def constrained_motion(config) -> Setup:
    o = config.options
    T = o.calibrate_s
    task = CraneTask(contact=True, f_max_n=o.f_max_n, ramp_down=(T, T + o.ramp_s),
                     ramp_up=(T + o.ramp_s + 5.0, T + o.ramp_s + 7.0), travel_m=0.5,
                     travel_window=(T + o.ramp_s, T + o.ramp_s + 5.0), free_until_s=T)
    return _build(config, task, T + o.ramp_s + 7.0, plate=True, gap_m=o.gap_m, friction=o.friction,
                  noise=o.sensor_noise_scale, adapt=o.adapt, estimate_friction=o.estimate_friction,
                  estimate=o.estimate, model=o.model, calibrate=T > 0.0)


def free_motion(config) -> Setup:
    o = config.options
    task = CraneTask(contact=False, f_max_n=0.0, travel_m=o.travel_m, travel_window=(1.0, 1.0 + o.travel_s))
    return _build(config, task, o.travel_s + 2.0, plate=False, noise=o.sensor_noise_scale, adapt=o.adapt,
                  estimate=o.estimate, model=o.model)
