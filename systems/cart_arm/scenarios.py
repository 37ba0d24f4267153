"""The cart-arm's maneuvers (seed 004, Figs. 4-5): regulation from an offset start to the origin.

``cart-arm-maneuver``: one arm, cart 1.5 m → 0 while the arm turns 60° → 0
(Fig. 4, "about 4 s").  ``cart-arm-articulated-pm`` / ``-mp``: cart 1.5 m with
the arms at (+60°, −60°) / (−60°, +60°) → 0 (Figs. 5a/5b, "within 8 s").
The runs last 15 s / 25 s so that the settling (which the metrics require
to hold for 1 s before the end) can be seen.  The plant starts at rest with
the arms straight.  The paper's controller regulates the state to zero from
there (eq. 26, a step); by default the controllers follow a rest-to-rest
reference to the origin instead (options ``reference`` and ``reference_s``;
``reference_s=0`` is the paper's step): a blend shaped for the arms' modes and
inverted through the model (:mod:`systems.cart_arm.controllers.shaping`), 2.5 s
one arm (4.09 s in all) and 3 s pm (7.23 s) with a ZVD on the first
zero-dynamics mode and a ZV on each other, 4 s mp with a ZV on each (6.48 s;
a 3 s blend with the ZVD asks the model's inverse for more than ±10 V there).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from systems.cart_arm.params import CartArmParams
from systems.cart_arm.params import SAMPLE_TIME_S
from scenarios.system import Setup
from systems.cart_arm.metrics import maneuver_metrics
from systems.cart_arm.options import CartArmPlantOptions, ManeuverOptions


@dataclass(frozen=True)
class Start:
    """A maneuver's start and length: cart (m), hub and elbow angles (deg), duration (s), default reference."""

    cart_x_m: float
    theta1_deg: float
    theta2_deg: float
    duration_s: float
    reference: str = "shaped"
    reference_s: float = 2.5
    shaper: str = "zvd"


def _build(config, *, articulated: bool, start: Start) -> Setup:
    from systems.cart_arm.model import CartArmPlantConfig, build_cart_arm
    from systems.cart_arm.controllers import make_controller
    from systems.cart_arm.plant import CartArmPlant
    from systems.cart_arm.sensors import CartArmSensors

    opts: ManeuverOptions = config.options
    popts: CartArmPlantOptions = config.plant
    params = replace(CartArmParams(), articulated=articulated)
    built = build_cart_arm(CartArmPlantConfig(params=params, segments=popts.segments, timestep_s=popts.timestep_s))
    plant = CartArmPlant(built)
    x0 = start.cart_x_m if opts.cart_x0_m is None else opts.cart_x0_m
    th1 = start.theta1_deg if opts.theta1_0_deg is None else opts.theta1_0_deg
    th2 = start.theta2_deg if opts.theta2_0_deg is None else opts.theta2_0_deg
    if not articulated and th2 != 0.0:
        raise ValueError(f"theta2_0_deg={th2!r} needs the articulated arm")
    plant.reset(x0, math.radians(th1), math.radians(th2))
    sensors = CartArmSensors(plant, rng=np.random.default_rng(config.seed), noise_scale=opts.sensor_noise_scale)
    start_rad = (x0, math.radians(th1)) + ((math.radians(th2),) if articulated else ())
    controller, info = make_controller(config.controller, params, config.resolved_settings,
                                       sample_time_s=SAMPLE_TIME_S, start=start_rad,
                                       reference_s=start.reference_s if opts.reference_s is None else opts.reference_s,
                                       reference=start.reference if opts.reference is None else opts.reference,
                                       shaper=start.shaper if opts.shaper is None else opts.shaper)
    limits = tuple(m.voltage_limit_v for m in plant.motors)
    info = {**info, "cart_x0_m": x0, "theta1_0_deg": th1, **({"theta2_0_deg": th2} if articulated else {})}

    def metrics(series: dict) -> dict:
        return maneuver_metrics(series, voltage_limits_v=limits)

    def scene(series: dict) -> dict:
        points = {}
        for k in (1, 2):
            if f"tip{k}_x" in series:
                xyz = np.zeros((len(series["t"]), 3))
                xyz[:, 0], xyz[:, 1] = series[f"tip{k}_x"], series[f"tip{k}_y"]
                points[f"world/tip{k}/true"] = xyz
        return {"points": points}

    return Setup(plant, sensors, controller, start.duration_s, config.controller, metrics, info=info, scene=scene)


def maneuver(config) -> Setup:
    return _build(config, articulated=False, start=Start(1.5, 60.0, 0.0, 15.0))


def articulated_pm(config) -> Setup:
    return _build(config, articulated=True, start=Start(1.5, 60.0, -60.0, 25.0, "shaped", 3.0))


def articulated_mp(config) -> Setup:
    return _build(config, articulated=True, start=Start(1.5, -60.0, 60.0, 25.0, "shaped", 4.0, "zv"))
