"""The cart-arm's ``eig`` cases: ``cart-arm`` and ``cart-arm-articulated`` at the origin.

Open loop: motors at 0 V (their back-EMF and gear drag still act, eq. 7).
Closed loop: the feedback-linearising controller with its output-feedback
gain (eq. 24, 26) on noise-free, unquantised sensors; at the origin its law
is static (it is reset at every perturbed state), so the linearised loop is
exactly what the paper's design assigns, sampled at 2 ms and with the
MuJoCo plant in place of the assumed-modes model.
"""

from __future__ import annotations

from dataclasses import replace

from systems.cart_arm.params import SAMPLE_TIME_S


def build(closed_loop: bool, *, articulated: bool) -> dict:
    import numpy as np

    from systems.cart_arm.model import CartArmPlantConfig, build_cart_arm
    from systems.cart_arm.params import CartArmParams
    from systems.cart_arm.plant import CartArmPlant

    params = replace(CartArmParams(), articulated=articulated)
    plant = CartArmPlant(build_cart_arm(CartArmPlantConfig(params=params)))
    plant.reset()
    plant.start()
    out: dict = {"plant": plant, "period_s": SAMPLE_TIME_S, "eps": 1e-6}
    if not closed_loop:
        out["command"] = tuple(0.0 for _ in plant.command_names)
        return out
    from systems.cart_arm.controllers import default_settings, make_controller
    from systems.cart_arm.sensors import CartArmSensors

    sensors = CartArmSensors(plant, np.random.default_rng(0), noise_scale=0.0, quantize=False)
    controller, _ = make_controller("fl", params, default_settings("fl"), sample_time_s=SAMPLE_TIME_S)
    out.update(sensors=sensors, controller=controller)
    return out


def one_arm(closed_loop: bool) -> dict:
    """The ``cart-arm`` case."""
    return build(closed_loop, articulated=False)


def articulated(closed_loop: bool) -> dict:
    """The ``cart-arm-articulated`` case."""
    return build(closed_loop, articulated=True)
