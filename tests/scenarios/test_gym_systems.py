"""Each system's env declaration (``System.gym``): the documented costs and safe ranges.

The generic behaviour (spaces, seeding, check_env, the same plant as
``scenarios run``) is tested for every system in ``test_gym.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium", reason="gymnasium is not installed (pip install -e '.[gym]')")

import scenarios.gym as fgym  # noqa: E402
from scenarios.registry import SYSTEMS  # noqa: E402


def _needs(name: str) -> None:
    if name not in SYSTEMS:
        pytest.skip(f"no system {name!r}")


def test_boom_reward_is_the_tip_tracking_cost_and_the_valve_effort():
    _needs("boom")
    env = gym.make("scenarios.gym:flexboom/Boom-v0", scenario="measurement1", duration_s=0.02)
    base = env.unwrapped
    assert base.command_names == ("u",) and base.command_ranges == ((-10.0, 10.0),)
    assert base.reference_names == ("theta_ref", "tip_ref")
    env.reset(seed=0)
    steps = 0
    for a in (0.0, 0.5, -0.3) + (0.0,) * 7:
        obs, r, term, trunc, info = env.step(np.array([a], dtype=np.float32))
        steps += 1
        e = (info["tip_ref"] - info["tip_true"]) / 0.01
        u = float(np.float32(a)) * 10.0
        assert info["cost"] == pytest.approx(e * e + 0.01 * (u / 10.0) ** 2, rel=1e-12)
        assert r == pytest.approx(-math.log1p(info["cost"]), rel=1e-12)
        if term or trunc:
            break
    assert trunc and not term and steps == 10 == env.spec.max_episode_steps


def test_boom_terminates_when_it_leaves_its_safe_range():
    _needs("boom")
    env = gym.make("scenarios.gym:flexboom/Boom-v0", duration_s=5.0)
    env.reset(seed=0)
    for _ in range(2500):
        _, r, term, trunc, info = env.step(np.array([1.0], dtype=np.float32))  # full opening into the top stop
        if term or trunc:
            break
    assert term and not trunc and info["termination"] in ("end stop hit hard", "chamber pressure out of range")
    assert -30.0 < r <= 0.0


def test_cart_arm_cost_tracks_the_reference():
    """With ``reference_s=0`` (the paper's step regulation) the reference is the origin, 1.5 m and 60° away."""
    _needs("cart-arm")
    env = fgym.ScenarioEnv("cart-arm", "cart-arm-maneuver", duration_s=0.05, options={"reference_s": 0.0})
    assert env.command_ranges == ((-10.0, 10.0), (-10.0, 10.0))
    env.reset(seed=0)
    obs, reward, *_, info = env.step(np.array([0.5, -0.2]))
    assert info["cart_x_ref"] == info["theta1_ref"] == 0.0
    expected = (((info["cart_x_ref"] - info["cart_x"]) / 0.1) ** 2 + ((info["theta1_ref"] - info["theta1"]) / 0.1) ** 2
                + (info["tip_deflection1"] / 0.01) ** 2 + 0.01 * (0.5**2 + 0.2**2))
    assert info["cost"] == pytest.approx(expected, rel=1e-12)
    assert info["cost"] == pytest.approx((1.5 / 0.1) ** 2 + (math.radians(60.0) / 0.1) ** 2, rel=1e-2)
    assert -7.0 < reward < -5.0  # O(1): -log(1 + 335)


def test_crane_cost_is_the_contact_force_and_x_in_contact_and_y_in_free_space():
    _needs("crane")
    for scenario, contact in (("crane-force-ramp", 1.0), ("crane-free-motion", 0.0)):
        env = fgym.ScenarioEnv("crane", scenario, duration_s=0.03)
        assert env.command_names == ("u1", "u2") and env.command_ranges == ((-10.0, 10.0),) * 2
        env.reset(seed=0)
        for _ in range(5):
            obs, reward, term, trunc, info = env.step(np.array([0.2, -0.1]))
        assert info["contact"] == contact and not term
        expected = ((info["x_ref"] - info["x"]) / 0.01) ** 2 + 0.01 * (0.2**2 + 0.1**2)
        expected += contact * ((info["f_ref"] - info["f_contact_true"]) / 1000.0) ** 2
        expected += (1.0 - contact) * ((info["y_ref"] - info["y"]) / 0.01) ** 2
        assert info["cost"] == pytest.approx(expected, rel=1e-9)
