"""The Gymnasium env (scenarios.gym): same plant as `scenarios run`, API checks, vector envs, frames."""

from __future__ import annotations

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium", reason="gymnasium is not installed (pip install -e '.[gym]')")

import scenarios.gym as fgym  # noqa: E402  (registers flexboom/Boom-v0)
from scenarios.runner import RunConfig, run  # noqa: E402

ENV_ID = "scenarios.gym:flexboom/Boom-v0"
DURATION = 0.4


def _drive(env, seed: int):
    """The env with the setup's own controller as the policy; truth rows and commands per sample."""
    obs, info = env.reset(seed=seed)
    base = env.unwrapped
    controller = base.setup.controller
    meas = base.measurements(obs)
    assert meas == base.measurements()  # the flattened record round-trips exactly
    controller.reset(meas)
    names = base.plant.truth_names
    truth, commands = [[info[n] for n in names]], []
    while True:
        u = controller.step(meas.t_s, meas)
        commands.append(u[0])
        obs, reward, terminated, truncated, info = env.step(np.array(u, dtype=np.float32))
        assert np.isfinite(reward) and not terminated
        meas = base.measurements(obs)
        truth.append([info[n] for n in names])
        if truncated:
            break
    commands.append(controller.step(meas.t_s, meas)[0])
    return np.asarray(truth), np.asarray(commands)


@pytest.mark.parametrize("controller", ["vdc", "p"])
def test_env_driven_by_the_project_controller_matches_scenarios_run(controller):
    seed = 3
    result = run(RunConfig("measurement1", controller=controller, duration_s=DURATION, seed=seed, write=False,
                           record=False))
    env = gym.make(ENV_ID, scenario="measurement1", controller=controller, duration_s=DURATION)
    truth, commands = _drive(env, seed)
    log = result.log
    assert truth.shape == log.truth.shape
    # The env's action is float32 (gymnasium's Box); the plant then sees the command rounded to it.
    np.testing.assert_allclose(truth, log.truth, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(commands, log.commands[:, 0], rtol=1e-4, atol=1e-4)
    env.close()


def test_env_reproduces_the_run_bit_for_bit_with_float64_actions():
    """Bypassing the float32 action cast (unwrapped env, float64 action): the truth is the run's exactly."""
    seed = 1
    result = run(RunConfig("measurement1", duration_s=0.1, seed=seed, write=False, record=False))
    env = fgym.BoomEnv("measurement1", duration_s=0.1)
    obs, info = env.reset(seed=seed)
    controller = env.setup.controller
    meas = env.measurements(obs)
    controller.reset(meas)
    rows, seen = [[info[n] for n in env.plant.truth_names]], [obs]
    done = False
    while not done:
        obs, _, term, trunc, info = env.step(np.array(controller.step(meas.t_s, meas), dtype=float))
        meas = env.measurements(obs)
        rows.append([info[n] for n in env.plant.truth_names])
        seen.append(obs)
        done = term or trunc
    np.testing.assert_array_equal(np.asarray(rows), result.log.truth)
    np.testing.assert_array_equal(np.asarray(seen), [fgym.flatten(m, 3) for m in result.log.measurements])


def test_reset_seed_reproduces_the_sensor_noise():
    env = gym.make(ENV_ID, duration_s=0.05)
    a, _ = env.reset(seed=5)
    b, _ = env.reset(seed=5)
    c, _ = env.reset(seed=6)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    first = RunConfig("measurement1", duration_s=0.05, seed=5, write=False, record=False)
    meas0 = run(first).log.measurements[0]
    np.testing.assert_array_equal(a, fgym.flatten(meas0, 3))


def test_spaces_reward_and_info():
    env = gym.make(ENV_ID, scenario="measurement2", duration_s=0.02)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    assert env.action_space.shape == (1,) and env.action_space.low[0] == -10 and env.action_space.high[0] == 10
    assert len(fgym.OBS_NAMES) == obs.shape[0]
    for key in ("tip_true", "tip_ref", "theta", "p_a", "endstop_force"):
        assert key in info
    steps = 0
    while True:
        obs, r, term, trunc, info = env.step(np.zeros(1, dtype=np.float32))
        steps += 1
        e = info["tip_ref"] - info["tip_true"]
        assert r == pytest.approx(-(e / fgym.TIP_SCALE_M) ** 2)
        if term or trunc:
            break
    assert trunc and not term and steps == 10


def test_terminated_when_the_plant_leaves_its_safe_range():
    env = gym.make(ENV_ID, duration_s=5.0)
    env.reset(seed=0)
    for _ in range(2500):
        _, _, term, trunc, info = env.step(np.array([10.0], dtype=np.float32))  # full opening into the top stop
        if term or trunc:
            break
    assert term and not trunc and info["termination"] in ("end stop hit hard", "chamber pressure out of range")


def test_unknown_scenario_is_refused():
    with pytest.raises(ValueError, match="closed-loop boom scenario"):
        fgym.BoomEnv("valve-step")


def test_check_env():
    from gymnasium.utils.env_checker import check_env

    env = gym.make(ENV_ID, duration_s=0.05).unwrapped
    check_env(env, skip_render_check=True)


@pytest.mark.parametrize("mode", ["sync", "async"])
def test_vector_envs(mode):
    envs = gym.make_vec(ENV_ID, num_envs=2, vectorization_mode=mode, duration_s=0.02)
    try:
        obs, infos = envs.reset(seed=[0, 1])
        assert obs.shape == (2, len(fgym.OBS_NAMES))
        assert not np.array_equal(obs[0], obs[1])
        for _ in range(3):
            obs, rewards, term, trunc, infos = envs.step(np.zeros((2, 1), dtype=np.float32))
        assert rewards.shape == (2,) and np.all(np.isfinite(rewards))
        assert "tip_true" in infos
    finally:
        envs.close()


def test_rgb_array_frame():
    from scenarios.render import gl_available

    ok, why = gl_available()
    if not ok:
        pytest.skip(why)
    env = gym.make(ENV_ID, duration_s=0.02, render_mode="rgb_array", render_width=160, render_height=120)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8 and frame.std() > 1.0
    env.close()
