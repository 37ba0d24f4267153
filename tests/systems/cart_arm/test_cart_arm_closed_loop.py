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
    # Measured (16 segments): 2.1 %/0.13 pts (one arm), 3.3 %/0.39 pts (articulated; 6.2 %/1.0 pts, its cart
    # pole -6.81 → -6.39 1/s, with the elbow tachometer).
    assert ferr < 0.08 and zerr < 0.02
    assert max(z.real for z in lam if abs(z.imag) <= 1e-6) < 0.0
    # No unstable (spillover) mode, the chain's included.  Articulated, the elbow tachometer (θ̇2 of the
    # hinge, non-collocated with the wire drive on φ2) left the 481 and 838 rad/s chain modes at ζ -1.2e-4
    # and -1.0e-4; with the forearm's tachometer on its motor they are at +1.8e-4 and +0.8e-4, the
    # least damped mode 2962 rad/s at +2.1e-5 (the arms' Rayleigh α/2ω alone: 2.1e-5).
    assert min(modes) > 0.0


@pytest.mark.slow
@pytest.mark.parametrize("segments", [10, 24])
def test_mujoco_articulated_closed_loop_stable_at_other_segment_counts(segments):
    """The sampled articulated loop has no unstable mode at 10 and 24 segments either (measured: least
    damped ζ 6.0e-5 at 1024 rad/s and 1.8e-5 at 3393 rad/s; every real pole below -1.8 1/s)."""
    from scenarios.linearize import eigen_of_built
    from systems.cart_arm.linear import build

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lam = eigen_of_built(build(True, articulated=True, segments=segments)).eigenvalues
    assert max(z.real for z in lam) < 0.0


@pytest.mark.slow
def test_elbow_hinge_rate_in_place_of_the_motor_tachometer_destabilises_the_chain():
    """The cause of the unstable chain modes: θ̇2 read across the elbow hinge (non-collocated with the wire
    drive on φ2) instead of from the motors.  Fed to the same controller it leaves the sampled loop with
    unstable modes (measured 7, from 34.8 to 1051 rad/s, worst ζ -1.5e-3 at 132 rad/s)."""
    from scenarios.linearize import eigen_of_built
    from systems.cart_arm.linear import build

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        built = build(True, articulated=True)
    sensors = built["sensors"]
    true_sample = sensors.sample
    sensors.sample = lambda t, d: true_sample(t, d)._replace(theta2_dot_rad_s=float(d.joint("elbow").qvel[0]))
    lam = eigen_of_built(built).eigenvalues
    assert sum(1 for z in lam if z.real > 0.0 and z.imag > 0.0) >= 3


@pytest.mark.slow
def test_fl_maneuvers_settle():
    """All three maneuvers settle with the FL controller (seed 0) and never saturate: within the issue's
    5 s (one arm) and 9 s (articulated), not before their references end (measured: docs/cart_arm.md's
    maneuver table)."""
    from systems.cart_arm.docs import maneuver_results

    for r in maneuver_results():
        if r["controller"] != "fl":
            continue
        assert r["settling_time_s"] == r["settling_time_s"], r["scenario"]  # settled (not NaN)
        assert r["saturation_fraction"] == 0.0
        bound = 9.0 if "articulated" in r["scenario"] else 5.0
        assert r["reference_duration_s"] - 1.0 < r["settling_time_s"] < bound, (r["scenario"], r["settling_time_s"])


@pytest.mark.slow
@pytest.mark.parametrize("scenario", ["cart-arm-articulated-pm", "cart-arm-articulated-mp"])
def test_articulated_maneuvers_settle_within_nine_seconds(scenario):
    """Issue 26: Fig. 5's maneuvers settle (cart 1 cm, angles 1°, tips 1 mm, held ≥ 1 s) within 9 s on
    seeds 0-4 on the shaped reference (pm: 3 s blend, ZVD on the 1.80 rad/s zero-dynamics mode and a ZV
    on each of 6.27, 20.6, 35.1 rad/s, 7.23 s; mp: 4 s blend, a ZV on each, 6.48 s), the motors
    unsaturated (measured: docs/cart_arm.md, "The shaped reference (articulated)"; before: 18.71 and
    12.46 s on the 6 s blend)."""
    import warnings

    from scenarios.runner import RunConfig, run

    for seed in range(5):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            m = run(RunConfig(scenario, seed=seed, write=False, record=False)).metrics
        assert m["reference"] == "shaped"
        # blend + half damped periods of the modes (ω_d ≈ ω_n here): two of mode 1 with the ZVD
        blend, first = (3.0, 2) if scenario.endswith("pm") else (4.0, 1)
        shaper_s = np.pi * (first / 1.804 + 1 / 6.268 + 1 / 20.61 + 1 / 35.14)
        assert m["reference_duration_s"] == pytest.approx(blend + shaper_s, abs=3e-3)
        assert m["settling_time_s"] < 9.0, (seed, m["settling_time_s"])
        assert m["saturation_fraction"] == 0.0 and m["peak_voltage_v"] < 10.0


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_one_arm_maneuver_settles_within_five_seconds(seed):
    """Issue 26: Fig. 4's maneuver settles (cart 1 cm, angle 1°, tip 1 mm, held ≥ 1 s) within 5 s on
    seeds 0-4 with the ±10 V motors unsaturated (measured 3.84, 3.81, 4.21, 3.86, 4.11 s, peak 7.1 V;
    before: 10.9 s)."""
    import warnings

    from scenarios.runner import RunConfig, run

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = run(RunConfig("cart-arm-maneuver", seed=seed, write=False, record=False)).metrics
    assert m["settling_time_s"] < 5.0
    assert m["saturation_fraction"] == 0.0 and m["peak_voltage_v"] < 10.0


def test_mujoco_articulated_off_origin_no_divergent_pole():
    """Held at (0°, −30°): eq. 23 ("paper") gave real poles +3.7, +20.8 1/s and ζ −13 %/−21 % modes.

    With the collocated FL (default) and the forearm's tachometer on its motor every mode is
    damped there (measured: the design's 0.5 %-damped arm mode at 20.61 rad/s ζ +0.70 %, was
    −0.64 % with the elbow tachometer; least damped the chain at 1556 rad/s, ζ +4.0e-5).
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
    assert min(m.zeta for m in eig.modes) > 0.0
    assert min(m.zeta for m in eig.modes if 15.0 < m.omega_rad_s < 25.0) > 0.0035
