"""MuJoCo closed loop of the seed-004 FL controller vs the design's targets (not its achieved poles)."""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np
import pytest

from systems.cart_arm.controllers.eigenstructure import pole_errors


@pytest.mark.parametrize("articulated", [False, True], ids=["one_arm", "articulated"])
def test_mujoco_closed_loop_reaches_targets(articulated):
    from systems.cart_arm.docs import closed_loop

    lam, design = closed_loop(articulated)
    modes = [(-z.real / abs(z)) for z in lam if z.imag > 1e-6]
    lam = lam[np.abs(lam) > 1e-6]
    ferr, zerr = pole_errors(lam, design.target_poles)
    # Measured (16 segments, refit): 2.1 %/0.13 pts (one arm), 6.2 %/1.0 pts (articulated: its cart pole
    # -6.81 → -6.39 1/s); at 10 segments 1.9 %/0.3 pts and 3.4 %/1.1 pts.
    assert ferr < 0.08 and zerr < 0.02
    assert min(modes) > 0.0  # no unstable (spillover) mode
    assert max(z.real for z in lam if abs(z.imag) <= 1e-6) < 0.0


#: The design's slowest flexible mode, ζω (1/s), from its targets (docs/cart_arm.md "Controllers of the cart-arm"):
#: one arm ζ 15 % at 4.3440 rad/s, articulated ζ 17 % at 1.8251 rad/s.
DESIGN_DECAY_1_S = {False: 0.15 * 4.3440, True: 0.17 * 1.8251}
REFERENCE_S = 6.0  # the default rest-to-rest reference


@pytest.mark.slow
def test_fl_maneuvers_settle():
    """All three maneuvers settle with the FL controller (6 s reference, seed 0), within the envelope of
    the design: the reference's 6 s, then the slowest designed mode decaying from the largest tip
    deflection to the 1 mm band, t ≤ 6 s + ln(w_max / 1 mm) / ζω (+0.5 s for the 1 s hold and the
    other bands).  Measured 10.90 / 19.04 / 12.50 s against 14.3 / 23.1 / 17.7 s."""
    from systems.cart_arm.docs import maneuver_results

    for r in maneuver_results():
        if r["controller"] != "fl":
            continue
        assert r["settling_time_s"] == r["settling_time_s"], r["scenario"]  # settled (not NaN)
        decay = DESIGN_DECAY_1_S["articulated" in r["scenario"]]
        envelope = REFERENCE_S + np.log(r["max_tip_deflection_mm"] / 1.0) / decay + 0.5
        assert REFERENCE_S - 1.0 < r["settling_time_s"] < envelope, (r["scenario"], r["settling_time_s"], envelope)
        assert r["saturation_fraction"] == 0.0


def test_mujoco_articulated_off_origin_no_divergent_pole():
    """Held at (0°, −30°): eq. 23 ("paper") gave real poles +3.7, +20.8 1/s and ζ −13 %/−21 % modes.

    With the collocated FL (default) only the design's 0.5 %-damped ~21 rad/s
    arm mode is left marginal there (measured 20.94 rad/s ζ −0.64 %); the
    bound guards against the return of the eq. 23 instability.
    """
    import math

    from systems.cart_arm.model import CartArmPlantConfig, build_cart_arm
    from systems.cart_arm.params import CartArmParams
    from systems.cart_arm.params import SAMPLE_TIME_S
    from scenarios.linearize import continuous_eigen, transition_jacobian
    from scenarios.loop import substeps
    from systems.cart_arm.controllers.fl import CartArmFLController
    from systems.cart_arm.plant import CartArmPlant
    from systems.cart_arm.sensors import CartArmSensors

    th2 = math.radians(-30.0)
    params = replace(CartArmParams(), articulated=True)
    plant = CartArmPlant(build_cart_arm(CartArmPlantConfig(params=params)))
    plant.reset(0.0, 0.0, th2)
    plant.start()
    sensors = CartArmSensors(plant, np.random.default_rng(0), noise_scale=0.0, quantize=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ctrl = CartArmFLController.from_params(params, sample_time_s=SAMPLE_TIME_S, reference=(0.0, 0.0, th2))
    jac = transition_jacobian(plant, SAMPLE_TIME_S, substeps(SAMPLE_TIME_S, plant.model.opt.timestep),
                              sensors=sensors, controller=ctrl)
    eig = continuous_eigen(jac, SAMPLE_TIME_S)
    assert max(eig.real_poles_1_s, default=-1.0) < 0.0
    assert min(m.zeta for m in eig.modes) > -0.015
