"""The cart-arm's ``eig`` cases: ``cart-arm`` and ``cart-arm-articulated`` at the origin.

Open loop: motors at 0 V (their back-EMF and gear drag still act, eq. 7).
Closed loop: the feedback-linearising controller with its output-feedback
gain (eq. 24, 26) on noise-free, unquantised sensors; at the origin its law
is static (it is reset at every perturbed state), so the linearised loop is
exactly what the paper's design assigns, sampled at 2 ms and with the
MuJoCo plant in place of the assumed-modes model.

The chain's highest modes (2.7e3 rad/s at 16 segments) lie above the 2 ms
period's Nyquist rate π/T = 1571 rad/s, so the cases ask
:func:`scenarios.linearize.eigen_of_case` to take each eigenvalue's branch
from the one-physics-step map (``resolve_aliasing``); ``segments`` (``eig
--segments N``) builds the arms with N hinges instead of the default.
"""

from __future__ import annotations

from dataclasses import replace

from systems.cart_arm.params import SAMPLE_TIME_S


def build(closed_loop: bool, *, articulated: bool, segments: int | None = None, params=None) -> dict:
    """The ``eig`` case dict (:class:`scenarios.system.Linearization`) at the origin.

    ``params``: the machine (default the shipped :class:`systems.cart_arm.params.CartArmParams`);
    ``segments``: hinges per arm (default the plant's).
    """
    import numpy as np

    from systems.cart_arm.model import CartArmPlantConfig, build_cart_arm
    from systems.cart_arm.options import CartArmPlantOptions
    from systems.cart_arm.params import CartArmParams
    from systems.cart_arm.plant import CartArmPlant

    popts = CartArmPlantOptions() if segments is None else CartArmPlantOptions(segments=segments)
    params = replace(CartArmParams() if params is None else params, articulated=articulated)
    plant = CartArmPlant(build_cart_arm(CartArmPlantConfig(params=params, segments=popts.segments,
                                                           timestep_s=popts.timestep_s)))
    plant.reset()
    plant.start()
    out: dict = {"plant": plant, "period_s": SAMPLE_TIME_S, "eps": 1e-6, "resolve_aliasing": True}
    if not closed_loop:
        out["command"] = tuple(0.0 for _ in plant.command_names)
        return out
    from systems.cart_arm.controllers import default_settings, make_controller
    from systems.cart_arm.sensors import CartArmSensors

    sensors = CartArmSensors(plant, np.random.default_rng(0), noise_scale=0.0, quantize=False)
    controller, _ = make_controller("fl", params, default_settings("fl"), sample_time_s=SAMPLE_TIME_S)
    out.update(sensors=sensors, controller=controller)
    return out


def one_arm(closed_loop: bool, *, segments: int | None = None) -> dict:
    """The ``cart-arm`` case."""
    return build(closed_loop, articulated=False, segments=segments)


def articulated(closed_loop: bool, *, segments: int | None = None) -> dict:
    """The ``cart-arm-articulated`` case."""
    return build(closed_loop, articulated=True, segments=segments)
