"""The cart-arm Gymnasium env (flexboom/CartArm-v0): same plant as `scenarios run`, API checks."""

from __future__ import annotations

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium", reason="gymnasium is not installed (pip install -e '.[gym]')")

import scenarios.gym as fgym  # noqa: E402  (registers the envs)
from scenarios.runner import RunConfig, run  # noqa: E402

ENV_ID = "scenarios.gym:flexboom/CartArm-v0"
DURATION = 0.3


@pytest.mark.parametrize("scenario", ["cart-arm-maneuver", "cart-arm-articulated-pm"])
def test_env_driven_by_the_feedback_linearisation_matches_scenarios_run(scenario):
    """The unwrapped env with the setup's own controller (float64 actions) gives the run's truth exactly."""
    seed = 2
    result = run(RunConfig(scenario, duration_s=DURATION, seed=seed, write=False, record=False))
    env = fgym.CartArmEnv(scenario, duration_s=DURATION)
    obs, info = env.reset(seed=seed)
    controller = env.setup.controller
    meas = env.measurements(obs)
    assert meas == env.measurements()  # the flattened record round-trips
    controller.reset(meas)
    names = env.plant.truth_names
    truth = [[info[n] for n in names]]
    while True:
        v = controller.step(meas.t_s, meas)
        obs, reward, terminated, truncated, info = env.step(np.asarray(v, dtype=float))
        assert np.isfinite(reward) and not terminated
        meas = env.measurements(obs)
        truth.append([info[n] for n in names])
        if truncated:
            break
    np.testing.assert_array_equal(np.asarray(truth), result.log.truth)
    env.close()


def test_reward_is_the_documented_regulation_cost():
    env = fgym.CartArmEnv("cart-arm-maneuver", duration_s=0.05)
    obs, info = env.reset(seed=0)
    obs, reward, *_ , info = env.step(np.zeros(env.n_motors))
    expected = -((info["cart_x"] / 0.1) ** 2 + (info["theta1"] / 0.1) ** 2 + (info["tip_deflection1"] / 0.01) ** 2)
    assert reward == pytest.approx(expected, rel=1e-12)
    assert reward < -100.0  # the maneuver starts 1.5 m and 60° from the origin


def test_check_env_and_vector_envs():
    from gymnasium.utils.env_checker import check_env

    env = gym.make(ENV_ID, duration_s=0.05)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()
    vec = gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="sync", duration_s=0.02)
    obs, _ = vec.reset(seed=[0, 1])
    assert obs.shape == (2,) + vec.single_observation_space.shape
    obs, rew, term, trunc, _ = vec.step(np.zeros((2, vec.single_action_space.shape[0]), dtype=np.float32))
    assert np.all(np.isfinite(rew))
    vec.close()


def test_a_boom_scenario_is_refused():
    with pytest.raises(ValueError, match="cart-arm scenario"):
        fgym.CartArmEnv("measurement1")
