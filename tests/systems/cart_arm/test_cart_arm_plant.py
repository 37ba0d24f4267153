"""The cart-arm plant (seed 004) as it runs: model, motor law, eigenvalues, sensors.

Open-loop eigenvalues are taken from finite differences of ``plant.step``
at rest with zero voltage (the back-EMF damping lives in the Python motor
law, so this is the honest linearisation of what runs), discrete μ mapped
to λ = ln μ / Δt, and compared with seed 004 Table 1 and Table 2 (rad/s,
see :mod:`systems.cart_arm.studies.fit`).
"""

import math

import mujoco
import numpy as np
import pytest

from mjcf.analysis import solve_static_hinges
from systems.cart_arm.model import (
    ARM1,
    ARM_MOTOR,
    CART_MOTOR,
    CART_SLIDE,
    ELBOW,
    FOREARM_DRIVE,
    FOREARM_MOTOR,
    HUB,
    CartArmPlantConfig,
)
from systems.cart_arm.params import CartArmParams
from systems.cart_arm.studies.fit import TABLE1, TABLE2, FitParameters, linear_pieces, match
from systems.cart_arm.plant import CartArmPlant
from systems.cart_arm.sensors import CartArmSensorParams, CartArmSensors


@pytest.fixture(scope="module")
def one_arm():
    return CartArmPlant(config=CartArmPlantConfig(params=CartArmParams(articulated=False)))


@pytest.fixture(scope="module")
def articulated():
    return CartArmPlant(config=CartArmPlantConfig(params=CartArmParams(articulated=True)))


def fd_eigenvalues(plant, eps=1e-6):
    """λ = ln μ / Δt of the central-difference Jacobian of one plant step at rest."""
    x0 = plant.initial_state(0.0, 0.0, 0.0)
    u = (0.0,) * len(plant.motors)
    a = np.zeros((len(x0), len(x0)))
    for j in range(len(x0)):
        cols = []
        for sign in (1.0, -1.0):
            x = x0.copy()
            x[j] += sign * eps
            plant.set_state(x)
            plant.step(u)
            cols.append(plant.get_state())
        a[:, j] = (cols[0] - cols[1]) / (2.0 * eps)
    mu = np.linalg.eigvals(a)
    assert np.max(np.abs(mu)) <= 1.0 + 1e-9  # stable (the rigid positions sit at μ = 1)
    return np.log(mu.astype(complex)) / plant.model.opt.timestep


# -- model -----------------------------------------------------------------------


def test_model_counts(one_arm, articulated):
    m = one_arm.model
    assert (m.nq, m.nv, m.nu, m.nbody) == (18, 18, 2, 21)  # slide + hub + 16 hinges
    m = articulated.model
    assert (m.nq, m.nv, m.nu, m.nbody) == (35, 35, 3, 40)  # + elbow + 16 forearm hinges
    assert one_arm.command_names == ("v0", "v1") and articulated.command_names == ("v0", "v1", "v2")


def test_names_and_armatures(articulated):
    m, p = articulated.model, articulated.built.params
    for name in (CART_SLIDE, HUB, ELBOW, "arm1_hinge_1", "arm2_hinge_10"):
        m.joint(name)
    for name in ("arm1_tip", "arm2_tip", "arm1_gauge_1", "arm1_gauge_2", "arm2_gauge_1", "arm2_gauge_2"):
        m.site(name)
    for name in (CART_MOTOR, ARM_MOTOR, FOREARM_MOTOR):
        assert m.actuator(name).gear[0] == 1.0
    jm = p.arm_motor.rotor_inertia_kg_m2 * p.arm_motor.gear_ratio**2
    assert m.joint(HUB).armature[0] == pytest.approx(jm)
    # The wire drives the forearm's absolute angle: the motor's inertia is on the tendon, the elbow is free.
    assert m.joint(ELBOW).armature[0] == 0.0
    assert m.tendon_armature[m.tendon(FOREARM_DRIVE).id] == pytest.approx(jm * p.elbow_ratio**2)
    assert m.actuator(FOREARM_MOTOR).trntype[0] == mujoco.mjtTrn.mjTRN_TENDON
    assert m.actuator(FOREARM_MOTOR).trnid[0] == m.tendon(FOREARM_DRIVE).id
    j0 = p.cart_motor.rotor_inertia_kg_m2 * p.cart_motor.gear_ratio**2 / p.pulley_radius_m**2
    assert m.joint(CART_SLIDE).armature[0] == pytest.approx(j0)
    # Total translating mass: cart + motors + extra + arms (+ the nominal 1 g hub/elbow bodies).
    mass = sum(m.body_mass[1:])
    expected = p.total_cart_mass_kg + 2 * p.arm.mass_per_length_kg_m * p.arm.length_m + p.elbow_mass_kg
    assert mass == pytest.approx(expected, abs=3e-3)


def test_gravity_is_out_of_plane(one_arm):
    """At rest with no voltage nothing moves: gravity (-z) acts across the hinges' axis."""
    one_arm.reset(0.2, 0.7)
    x0 = one_arm.get_state()
    one_arm.start()
    for _ in range(200):
        one_arm.step((0.0, 0.0))
    np.testing.assert_allclose(one_arm.get_state(), x0, atol=1e-12)


# -- motor law inside the plant ------------------------------------------------------


def test_step_applies_eq_7_at_the_current_joint_speed(one_arm):
    p = one_arm.built.params
    x = one_arm.initial_state(0.0, 0.0)
    nq = one_arm.model.nq
    x[nq + one_arm.rigid_dofs[0]] = 0.2  # cart 0.2 m/s
    x[nq + one_arm.rigid_dofs[1]] = -0.5  # hub -0.5 rad/s
    one_arm.set_state(x)
    one_arm.step((3.0, -2.0))
    r, m0, m1 = p.pulley_radius_m, p.cart_motor, p.arm_motor
    i0 = (3.0 - m0.back_emf_v_s_rad * m0.gear_ratio * 0.2 / r) / m0.resistance_ohm
    tau0 = m0.gear_ratio * m0.torque_constant_n_m_a * i0 - m0.viscous_drag_n_m_s_rad * m0.gear_ratio**2 * 0.2 / r
    i1 = (-2.0 - m1.back_emf_v_s_rad * m1.gear_ratio * -0.5) / m1.resistance_ohm
    tau1 = m1.gear_ratio * m1.torque_constant_n_m_a * i1 - m1.viscous_drag_n_m_s_rad * m1.gear_ratio**2 * -0.5
    d = one_arm.data
    assert d.ctrl[one_arm.model.actuator(CART_MOTOR).id] == pytest.approx(tau0 / r, rel=1e-12)
    assert d.ctrl[one_arm.model.actuator(ARM_MOTOR).id] == pytest.approx(tau1, rel=1e-12)
    t = dict(zip(one_arm.truth_names, one_arm.truth()))
    assert (t["v0"], t["v1"]) == (3.0, -2.0)
    assert t["i0"] == pytest.approx(i0) and t["tau1"] == pytest.approx(tau1) and t["cart_force"] == pytest.approx(tau0 / r)
    with pytest.raises(ValueError, match="voltages"):
        one_arm.step((1.0,))


def test_truth_names_and_state_round_trip(one_arm, articulated):
    assert "theta2" not in one_arm.truth_names and "tip_deflection2" not in one_arm.truth_names
    for name in ("theta2", "theta2_dot", "tip_deflection2", "tip2_x", "tip2_y", "v2", "i2", "tau2"):
        assert name in articulated.truth_names
    for plant in (one_arm, articulated):
        plant.reset(0.4, 0.3, -0.2 if plant.articulated else 0.0)
        t = dict(zip(plant.truth_names, plant.truth()))
        assert len(plant.truth()) == len(plant.truth_names)
        assert t["cart_x"] == pytest.approx(0.4) and t["theta1"] == pytest.approx(0.3)
        assert t["tip_deflection1"] == pytest.approx(0.0, abs=1e-12)
        # Straight arms: tip 1 at the hub + L (cos θ1, sin θ1); the track runs along world y.
        assert (t["tip1_x"], t["tip1_y"]) == pytest.approx((math.cos(0.3), 0.4 + math.sin(0.3)))
        if plant.articulated:
            assert t["theta2"] == pytest.approx(-0.2)
            assert (t["tip2_x"], t["tip2_y"]) == pytest.approx((math.cos(0.3) + math.cos(0.1), 0.4 + math.sin(0.3) + math.sin(0.1)))
        x = plant.get_state()
        plant.set_state(x)
        np.testing.assert_array_equal(plant.get_state(), x)
    with pytest.raises(ValueError, match="theta2_rad"):
        one_arm.initial_state(0.0, 0.0, 0.1)
    with pytest.raises(ValueError, match="shape"):
        one_arm.set_state(np.zeros(3))


def test_check_raises_on_divergence(one_arm):
    one_arm.reset()
    one_arm.check(0.0)
    one_arm.data.qvel[0] = math.nan
    with pytest.raises(FloatingPointError, match="t=1.5000"):
        one_arm.check(1.5)
    one_arm.reset()


@pytest.mark.parametrize("variant", ["one_arm", "articulated"])
def test_bang_bang_at_the_voltage_limit_stays_finite(variant, request):
    """±10 V on every motor, reversing every 0.7 s, for 3 s (the strips fold: an abuse test)."""
    plant = request.getfixturevalue(variant)
    plant.reset(0.0, 0.5)
    plant.start()
    lim = plant.motors[0].voltage_limit_v
    dt = plant.model.opt.timestep
    n = len(plant.motors)
    for k in range(int(round(3.0 / dt))):
        v = lim if int(k * dt / 0.7) % 2 == 0 else -lim
        plant.step((1.5 * v,) * n)  # commanded beyond the limit: the motors saturate
    plant.check(3.0)
    t = dict(zip(plant.truth_names, plant.truth()))
    assert abs(t["v0"]) == lim
    plant.reset()


# -- open-loop eigenvalues vs seed 004 -------------------------------------------------


def test_one_arm_eigenvalues_match_table_1(one_arm):
    m = match(fd_eigenvalues(one_arm), TABLE1)
    assert m.zeros == TABLE1["zeros"]
    # At 0.5 ms, 16 segments, measured: real poles +0.82 % and +1.77 % (the explicit back-EMF's
    # +0.85 % on the fast pole included); flexible -0.98 %, -0.87 %.
    np.testing.assert_allclose(m.real, TABLE1["real"], rtol=0.05)
    tf = np.asarray(TABLE1["flexible"])
    np.testing.assert_allclose(m.frequencies_rad_s, tf[:, 0], rtol=0.05)
    # Damping: measured 13.54 % vs 13.29 % and 1.86 % vs 1.92 %.  Both come
    # from the motors' back-EMF (hub and cart) plus the fitted structural
    # α = 0.122 1/s.
    np.testing.assert_allclose(m.damping_ratios, tf[:, 1], atol=0.005)


def test_articulated_eigenvalues_match_table_2(articulated):
    """Table 2 with the wire on the forearm's absolute angle (systems.cart_arm.model).

    16 segments (converged, systems.cart_arm.studies.converged).  Real poles
    +0.0/+1.0/+1.1 % continuous (+0.2/+1.9/+2.0 % at the 0.5 ms step),
    frequencies -0.9, -0.5, -2.7, -2.2 % (measured).  Damping, compared (not
    fitted): model 22.5/7.2/2.3/0.89 % vs 24.1/5.2/2.3/0.48 %: modes 2-4 carry
    the arms' structural Rayleigh α fitted to Table 1 (α/2ω), which seed 004's
    eq. 16 model has not (without it: 22.0/5.1/2.0/0.46 %).
    """
    m = match(fd_eigenvalues(articulated), TABLE2)
    assert m.zeros == TABLE2["zeros"]
    np.testing.assert_allclose(m.real, TABLE2["real"], rtol=0.05)
    tf = np.asarray(TABLE2["flexible"])
    np.testing.assert_allclose(m.frequencies_rad_s, tf[:, 0], rtol=0.05)
    np.testing.assert_allclose(m.frequencies_rad_s / tf[:, 0] - 1.0, [-0.0095, -0.0049, -0.0268, -0.0225], atol=0.003)
    np.testing.assert_allclose(m.damping_ratios, [0.2252, 0.0722, 0.0231, 0.0089], atol=0.003)


def test_forearm_motor_reads_the_tendon_speed(articulated):
    """The forearm motor's shaft speed is n_w φ̇2 (φ2 = θ1 + arm-1 hinges + θ2), its force acts along φ2."""
    p = articulated
    x = p.initial_state(0.0, 0.0, 0.0)
    m = p.model
    hub, el = p.rigid_dofs[1], p.rigid_dofs[2]
    h1 = int(m.jnt_dofadr[m.joint("arm1_hinge_3").id])
    x[m.nq + hub], x[m.nq + h1], x[m.nq + el] = 0.3, 0.05, -0.1
    p.set_state(x)
    p.step((0.0, 0.0, 2.0))
    motor = p.motors[2]
    assert motor.shaft_speed_rad_s == pytest.approx(p.built.params.elbow_ratio * (0.3 + 0.05 - 0.1), rel=1e-12)
    p.reset()


@pytest.mark.parametrize("articulated_", [False, True])
def test_fit_linearisation_equals_the_running_plant(articulated_, one_arm, articulated):
    """The fit's continuous model vs finite differences of plant.step (independent paths).

    Frequencies agree to 4e-4; the real poles differ by the explicit back-EMF
    of the 0.5 ms step, ln(1 - cΔt/J)/Δt ≈ -(c/J)(1 + (c/J)Δt/2): +0.85 % at 34 1/s.
    """
    plant = articulated if articulated_ else one_arm
    table = TABLE2 if articulated_ else TABLE1
    fd = match(fd_eigenvalues(plant), table)
    lin = match(linear_pieces(articulated_).eigenvalues(FitParameters.from_params(plant.built.params)), table)
    np.testing.assert_allclose(fd.frequencies_rad_s, lin.frequencies_rad_s, rtol=1e-3)
    np.testing.assert_allclose(fd.damping_ratios, lin.damping_ratios, atol=5e-4)
    dt = plant.model.opt.timestep
    # Sorted: the two forearm/arm motor poles lie within 1.3 % of each other and the shift can swap
    # their matching to Table 2's.
    np.testing.assert_allclose(np.sort(fd.real), np.sort(lin.real * (1.0 + lin.real * dt / 2.0)), rtol=2e-3)


# -- sensors ---------------------------------------------------------------------------


def test_strain_gauges_read_a_statically_loaded_cantilever(articulated):
    """Hub held, tip force F normal to arm 1: ε(s) = h F (L - s)/EI (measured error 2e-5)."""
    plant = articulated
    plant.reset(0.0, 0.3)
    m, d = plant.model, plant.data
    f = 0.01  # N: 4.7 mm tip deflection, linear
    d.xfrc_applied[m.body(ARM1.tip_body_name).id, :3] = f * np.array([-math.sin(0.3), math.cos(0.3), 0.0])
    solve_static_hinges(m, d, list(plant.built.hinge_names[0]))
    sensors = CartArmSensors(plant, np.random.default_rng(1), noise_scale=0.0)
    meas = sensors.sample(0.0, d)
    arm = plant.built.params.arm
    expected = [arm.half_thickness_m * f * (arm.length_m - s) / arm.bending_stiffness_n_m2 for s in arm.gauge_positions_m]
    np.testing.assert_allclose(meas.strain1, expected, rtol=1e-3)
    np.testing.assert_allclose(meas.strain2, 0.0, atol=1e-15)
    # Tip deflection vs F L³/(3EI): measured +3.1 % (the hinges are tuned to
    # the modes and a uniform load, not to a point load).
    t = dict(zip(plant.truth_names, plant.truth()))
    assert t["tip_deflection1"] == pytest.approx(f * arm.length_m**3 / (3 * arm.bending_stiffness_n_m2), rel=0.05)
    d.xfrc_applied[:] = 0.0
    plant.reset()


def test_sensor_noise_quantisation_and_seed(one_arm):
    one_arm.reset(0.3, 0.2)
    sp = CartArmSensorParams()
    a = CartArmSensors(one_arm, np.random.default_rng(7))
    b = CartArmSensors(one_arm, np.random.default_rng(7))
    ma, mb = a.sample(0.0, one_arm.data), b.sample(0.0, one_arm.data)
    assert ma == mb  # same seed, same reading
    assert ma.theta2_rad == 0.0 and ma.strain2 == () and ma.v_applied == (0.0, 0.0)
    q = sp.pot_quantum_rad
    assert ma.theta1_rad / q == pytest.approx(round(ma.theta1_rad / q), abs=1e-6)  # on the converter grid
    r = one_arm.built.params.pulley_radius_m
    samples = np.array([a.sample(0.0, one_arm.data)[1:7] for _ in range(4000)])
    # Noise σ: pots 0.5 mrad (quantum 0.96 mrad adds q²/12), tachos 5 mrad/s; cart through r.
    sigma_pot = math.sqrt(sp.pot_noise_rad**2 + q**2 / 12.0)
    np.testing.assert_allclose(samples[:, 1].std(), sigma_pot, rtol=0.1)
    np.testing.assert_allclose(samples[:, 0].std(), r * sigma_pot, rtol=0.1)
    np.testing.assert_allclose(samples[:, 4].std(), sp.tacho_noise_rad_s, rtol=0.1)
    np.testing.assert_allclose(samples[:, 3].std(), r * sp.tacho_noise_rad_s, rtol=0.1)
    np.testing.assert_allclose(samples[:, 1].mean(), 0.2, atol=1e-4)
    with pytest.raises(ValueError, match="rng"):
        CartArmSensors(one_arm, 3)
    with pytest.raises(ValueError, match="noise_scale"):
        CartArmSensors(one_arm, np.random.default_rng(0), noise_scale=-1.0)
