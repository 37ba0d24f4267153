"""The env as a learner meets it (issue 28): the reference's rate in the observation, ``normalize``, an O(1)
reward, ``max_episode_steps``; and (slow) a small PPO agent that beats the zero action on the tip error."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import scenarios.gym as sg  # noqa: E402
from scenarios.registry import SYSTEMS  # noqa: E402

NAMES = [n for n in ("boom", "cart-arm", "crane", "pendulum") if n in SYSTEMS]


@pytest.mark.parametrize("name", NAMES)
def test_every_reference_has_its_rate_in_the_observation(name):
    env = sg.ScenarioEnv(name, duration_s=0.4)
    assert env.reference_rate_names == tuple(f"{n}_rate" for n in env.reference_names)
    assert env.obs_names[-len(env.reference_rate_names) or len(env.obs_names):] == env.reference_rate_names
    obs, info = env.reset(seed=0)
    refs = [env.reference(obs)]
    rates = [env.reference_rate(obs)]
    for _ in range(20):
        obs, *_ = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
        refs.append(env.reference(obs))
        rates.append(env.reference_rate(obs))
    h = env.control_period_s
    for n in env.reference_names:
        r = np.array([x[n] for x in refs])
        v = np.array([x[f"{n}_rate"] for x in rates])
        central = (r[2:] - r[:-2]) / (2 * h)
        scale = max(1e-9, float(np.max(np.abs(central))))
        np.testing.assert_allclose(v[1:-1], central, atol=1e-6 * scale + 1e-9, err_msg=n)
        assert env.obs_units[env.obs_names.index(f"{n}_rate")].endswith("/s")


def test_normalize_false_gives_physical_actions_and_observations():
    scaled = sg.ScenarioEnv("boom", duration_s=0.1)
    raw = sg.ScenarioEnv("boom", duration_s=0.1, normalize=False)
    assert scaled.action_space.low.tolist() == [-1.0] and raw.action_space.low.tolist() == [-10.0]
    assert np.all(raw.obs_scales == 1.0) and np.isinf(raw.observation_space.high).all()
    o1, _ = scaled.reset(seed=3)
    o2, _ = raw.reset(seed=3)
    np.testing.assert_array_equal(o1 * scaled.obs_scales, o2)  # powers of two: exact
    a1, *_, i1 = scaled.step(np.array([0.5], dtype=np.float32))
    a2, *_, i2 = raw.step(np.array([5.0], dtype=np.float32))
    np.testing.assert_array_equal(a1 * scaled.obs_scales, a2)
    assert i1["cost"] == i2["cost"]
    assert raw.spec.kwargs["normalize"] is False and raw.spec.max_episode_steps == raw.max_steps


def test_boom_reward_is_order_one_and_episodes_are_bounded():
    env = gym.make("scenarios.gym:flexboom/Boom-v0", duration_s=1.0)
    assert env.spec.max_episode_steps == 500
    env.reset(seed=0)
    rewards = []
    for _ in range(500):
        _, r, term, trunc, info = env.step(np.zeros(1, dtype=np.float32))
        rewards.append(r)
        if term or trunc:
            break
    assert trunc and not term and len(rewards) == 500
    assert -20.0 < min(rewards) <= max(rewards) <= 0.0


def steps_per_second(name: str = "boom", steps: int = 2000) -> float:
    """Env steps per wall second, zero action, after a reset (what a learner's rollouts cost)."""
    env = sg.ScenarioEnv(name, duration_s=steps * 0.002 + 1.0)
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape, dtype=np.float32)
    env.step(zero)
    start = time.perf_counter()
    for _ in range(steps):
        env.step(zero)
    return steps / (time.perf_counter() - start)


def test_steps_per_second_is_measured():
    rate = steps_per_second(steps=500)
    print(f"flexboom/Boom-v0: {rate:.0f} steps/s")
    assert rate > 50.0


# -- a small agent ---------------------------------------------------------------------------------------------

#: The training episode (s) and budget (env steps) of the slow test.
TRAIN_DURATION_S, TRAIN_STEPS = 4.0, 60_000


def _tip_rms_mm(env, policy) -> float:
    obs, info = env.reset(seed=0)
    errors = []
    while True:
        obs, _, term, trunc, info = env.step(policy(obs))
        errors.append(info["tip_ref"] - info["tip_true"])
        if term or trunc:
            return 1e3 * math.sqrt(float(np.mean(np.square(errors)))) * (1.0 if not term else math.inf)


def _vdc_tip_rms_mm(duration_s: float) -> float:
    env = sg.ScenarioEnv("boom", "measurement1", duration_s=duration_s)
    obs, info = env.reset(seed=0)
    controller = env.setup.controller
    meas = env.measurements(obs)
    controller.reset(meas)
    t, errors = info["t_s"], []
    while True:
        obs, _, term, trunc, info = env.step_command(controller.step(t, meas))
        meas, t = env.measurements(obs), info["t_s"]
        errors.append(info["tip_ref"] - info["tip_true"])
        if term or trunc:
            return 1e3 * math.sqrt(float(np.mean(np.square(errors))))


@pytest.mark.slow
def test_a_small_ppo_agent_beats_the_zero_action_on_the_tip_error():
    """stable-baselines3 PPO (the ``rl`` extra), 60k steps of measurement 1's first 4 s (~1 min on two
    cores): its deterministic policy's RMS tip error below the zero action's; the VDC's for scale."""
    sb3 = pytest.importorskip("stable_baselines3", reason="the rl extra: pip install -e '.[rl]'")
    import torch

    torch.set_num_threads(1)
    env = gym.make("scenarios.gym:flexboom/Boom-v0", scenario="measurement1", duration_s=TRAIN_DURATION_S)
    model = sb3.PPO("MlpPolicy", env, seed=0, n_steps=2000, batch_size=250, learning_rate=1e-3, gamma=0.99,
                    verbose=0, device="cpu")
    start = time.perf_counter()
    model.learn(total_timesteps=TRAIN_STEPS)
    wall = time.perf_counter() - start
    agent = _tip_rms_mm(env, lambda o: model.predict(o, deterministic=True)[0])
    zero = _tip_rms_mm(env, lambda o: np.zeros(1, dtype=np.float32))
    vdc = _vdc_tip_rms_mm(TRAIN_DURATION_S)
    print(f"PPO {TRAIN_STEPS} steps in {wall:.0f} s: RMS tip error {agent:.1f} mm; zero action {zero:.1f} mm; "
          f"VDC {vdc:.2f} mm")
    assert agent < zero
