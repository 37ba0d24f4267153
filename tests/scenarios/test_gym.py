"""The generic Gymnasium env (scenarios.gym), checked on every registered system.

Parametrized over :data:`scenarios.registry.SYSTEMS`: a new system is covered
as soon as it is registered.  Each system runs on its env's default scenario
with a few control periods only.
"""

from __future__ import annotations

import dataclasses
import pathlib
import re
import warnings

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium", reason="gymnasium is not installed (pip install -e '.[gym]')")

import scenarios.gym as fgym  # noqa: E402  (registers flexboom/<Name>-v0)
from scenarios.registry import SYSTEMS  # noqa: E402
from scenarios.runner import RunConfig, run  # noqa: E402

NAMES = tuple(SYSTEMS)
ROOT = pathlib.Path(__file__).resolve().parents[2]


def _make(name: str, **kwargs):
    return gym.make(f"scenarios.gym:{fgym.env_id(name)}", **kwargs)


#: Episode length of the shared envs (s): a few control periods.
DURATION = 0.02
_ENVS: dict = {}


def _env(name: str):
    """The system's env made once per module (``gym.make``, ``DURATION``); each test resets it itself."""
    if name not in _ENVS:
        _ENVS[name] = _make(name, duration_s=DURATION)
    return _ENVS[name]


def test_every_system_is_registered_under_its_camel_case_name():
    assert fgym.env_id("boom") == "flexboom/Boom-v0"
    assert fgym.env_id("cart-arm") == "flexboom/CartArm-v0"
    assert fgym.env_id("crane") == "flexboom/Crane-v0"
    assert fgym.env_id("two_link-arm") == "flexboom/TwoLinkArm-v0"
    for name in NAMES:
        spec = gym.spec(fgym.env_id(name))
        assert spec.kwargs == {"system": name} and fgym.ENV_IDS[name] == spec.id


@pytest.mark.parametrize("name", NAMES)
def test_check_env(name):
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(_env(name).unwrapped, skip_render_check=True)
    gym_warnings = [str(w.message) for w in caught if "gymnasium" in (w.filename or "")]
    assert not gym_warnings, gym_warnings


@pytest.mark.parametrize("name", NAMES)
def test_a_hold_episode_and_seeded_resets(name):
    """The zero action (the middle of every command's range) to the scenario's end: spaces, reward, truncation;
    ``reset(seed)`` gives the same episode again (that seed K is ``scenarios run --seed K``'s noise: the next test)."""
    env = _env(name)
    base = env.unwrapped
    assert env.spec.max_episode_steps == base.max_steps == round(DURATION / base.control_period_s)
    obs, info = env.reset(seed=0)
    assert obs.dtype == np.float64 and env.observation_space.contains(obs)
    assert len(base.obs_names) == obs.shape[0] == len(base.obs_units) == len(base.obs_scales)
    assert env.action_space.shape == (len(base.command_names),) and env.action_space.dtype == np.float32
    assert np.all(env.action_space.low == -1.0) and np.all(env.action_space.high == 1.0)
    for key in base.plant.truth_names + base.reference_names + ("t_s", "seed"):
        assert key in info
    hold = np.zeros(env.action_space.shape, dtype=np.float32)
    seen, rewards, infos, steps = [obs], [], [info], 0
    while True:
        obs, reward, terminated, truncated, info = env.step(hold)
        steps += 1
        seen.append(obs)
        rewards.append(reward)
        infos.append(info)
        assert not terminated, info.get("termination")
        assert reward == pytest.approx(-np.log1p(info["cost"]), abs=1e-12)
        if truncated:
            break
    assert steps == base.max_steps
    seen = np.asarray(seen)
    assert np.all(np.isfinite(seen))
    assert np.mean(np.abs(seen) <= 10.0) >= 0.9, dict(zip(base.obs_names, np.abs(seen).max(axis=0)))
    assert np.all(np.isfinite(rewards)) and all(-10.0 < r <= 0.0 for r in rewards)
    # the same seed, the same episode; another seed, other noise
    again, info_again = env.reset(seed=0)
    np.testing.assert_array_equal(again, seen[0])
    assert info_again == infos[0]
    for k in range(1, 3):
        obs, reward, *_, info = env.step(hold)
        np.testing.assert_array_equal(obs, seen[k])
        assert reward == rewards[k - 1] and info == infos[k]


@pytest.mark.parametrize("name", NAMES)
def test_driven_by_the_setups_controller_the_env_is_scenarios_run(name):
    """Physical commands of the setup's own controller (``step_command``): the run's truth and records bit for
    bit, and the reference entries the controller also records (series of the run) with the run's values."""
    seed = 2
    env = _env(name).unwrapped
    result = run(RunConfig(env.scenario, duration_s=DURATION, seed=seed, write=False, record=False))
    obs, info = env.reset(seed=seed)
    controller = env.setup.controller
    meas = env.measurements(obs)
    assert meas == env.measurements()  # the scaled observation gives the record back exactly
    controller.reset(meas)
    names = env.plant.truth_names
    shared = [n for n in env.reference_names if n in result.series]
    truth, records, refs = [[info[n] for n in names]], [meas], [[info[n] for n in shared]]
    t = info["t_s"]
    while True:
        command = controller.step(t, meas)
        obs, reward, terminated, truncated, info = env.step_command(command)
        assert np.isfinite(reward) and not terminated
        meas, t = env.measurements(obs), info["t_s"]
        truth.append([info[n] for n in names])
        records.append(meas)
        refs.append([info[n] for n in shared])
        if truncated:
            break
    log = result.log
    np.testing.assert_array_equal(np.asarray(truth), log.truth)
    assert records == list(log.measurements)
    refs = np.asarray(refs)
    for j, n in enumerate(shared):
        scale = env.obs_scales[env.obs_names.index(n)]
        np.testing.assert_allclose(refs[:, j], result.series[n], rtol=0, atol=1e-4 * scale, err_msg=n)
    ref = env.reference(obs)
    assert list(ref) == list(env.reference_names)
    for n, v in ref.items():
        assert v == pytest.approx(info[n], rel=1e-12, abs=1e-300)


@pytest.mark.parametrize("name", NAMES)
def test_actions_map_onto_the_command_ranges(name):
    env = _env(name).unwrapped
    lows = np.array([r[0] for r in env.command_ranges])
    highs = np.array([r[1] for r in env.command_ranges])
    n = len(env.command_names)
    np.testing.assert_allclose(env.command_of(-np.ones(n)), lows)
    np.testing.assert_allclose(env.command_of(np.ones(n)), highs)
    np.testing.assert_allclose(env.command_of(np.zeros(n)), 0.5 * (lows + highs))
    np.testing.assert_allclose(env.command_of(3 * np.ones(n)), highs)  # clipped
    mid = 0.25 * lows + 0.75 * highs
    np.testing.assert_allclose(env.action_of(mid), 0.5 * np.ones(n), rtol=1e-6)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.full(n, np.nan))
    with pytest.raises(ValueError, match=r"must have shape"):
        env.step(np.zeros(n + 1))


@pytest.mark.parametrize("name", NAMES)
def test_spaces_are_documented(name):
    """Power-of-two scales; with a ``gym`` declaration every entry has a declared unit and the module docstring
    registers the system's env; ``describe`` lists every entry."""
    env = _env(name).unwrapped
    assert np.all(np.log2(env.obs_scales) == np.round(np.log2(env.obs_scales)))
    text = fgym.describe(env)
    for entry in env.obs_names + env.command_names:
        assert f"`{entry}`" in text
    if SYSTEMS[name].gym is None:
        pytest.skip(f"{name} declares no gym spec (the defaults apply: scales 1, ranges ±1, reward 0)")
    undeclared = [n for n, u in zip(env.obs_names, env.obs_units) if not u]
    assert not undeclared, f"{name}: observation entries without a declared scale/unit: {undeclared}"
    import gymnasium

    assert fgym.env_id(name) in gymnasium.registry  # registered from the declaration, no docstring to edit


def test_other_systems_scenarios_and_open_loop_scenarios_are_refused():
    for name, system in SYSTEMS.items():
        other = next(s.name for n, sys_ in SYSTEMS.items() if n != name for s in sys_.scenarios)
        with pytest.raises(ValueError, match=f"{name} scenario"):
            fgym.ScenarioEnv(name, other)
        open_loop = [s.name for s in system.scenarios if not s.closed_loop]
        if open_loop and any(s.closed_loop for s in system.scenarios):
            with pytest.raises(ValueError, match=f"closed-loop {name} scenario"):
                fgym.ScenarioEnv(name, open_loop[0])
    with pytest.raises(ValueError, match="unknown system"):
        fgym.ScenarioEnv("no-such-system")


def test_a_system_without_a_gym_declaration_still_makes_an_env(monkeypatch):
    """A new system without ``gym``: no reference, reward 0, commands in [-1, 1], scales 1."""
    name = min(NAMES, key=lambda n: n != "crane")  # the cheapest to build where there
    monkeypatch.setitem(SYSTEMS, name, dataclasses.replace(SYSTEMS[name], gym=None))
    env = fgym.ScenarioEnv(name, duration_s=0.01)
    assert env.reference_names == () and all(r == (-1.0, 1.0) for r in env.command_ranges)
    obs, _ = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert reward == 0.0 and info["cost"] == 0.0 and not terminated


def test_vector_envs():
    name = NAMES[0]
    for mode in ("sync", "async"):
        envs = gym.make_vec(f"scenarios.gym:{fgym.env_id(name)}", num_envs=2, vectorization_mode=mode,
                            duration_s=0.01)
        try:
            obs, infos = envs.reset(seed=[0, 1])
            assert obs.shape == (2,) + envs.single_observation_space.shape
            assert not np.array_equal(obs[0], obs[1])
            for _ in range(3):
                obs, rewards, term, trunc, infos = envs.step(np.zeros((2,) + envs.single_action_space.shape,
                                                                      dtype=np.float32))
            assert rewards.shape == (2,) and np.all(np.isfinite(rewards))
            assert "cost" in infos
        finally:
            envs.close()


def test_the_env_module_names_no_system():
    """scenarios/gym.py is generic: its code (docstrings and comments aside) names no system."""
    from tests.layout.test_layering import SYSTEM_WORDS, _code_without_docs

    code = _code_without_docs(ROOT / "scenarios" / "gym.py").lower()
    for word in SYSTEM_WORDS:
        assert not re.search(rf"(?<![a-z]){word}", code), f"scenarios/gym.py names {word!r}"


def test_rgb_array_frame():
    from scenarios.render import gl_available

    ok, why = gl_available()
    if not ok:
        pytest.skip(why)
    env = _make(NAMES[0], duration_s=0.02, render_mode="rgb_array", render_width=160, render_height=120)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8 and frame.std() > 1.0
    env.close()


@pytest.mark.parametrize("record", [1.5, (1.0, (2.0, 3.0)), np.array([1.0, 2.0])])
def test_record_layouts_of_bare_records(record):
    """A system whose sensors return a bare number, tuple or array: entries ``meas``, ``meas_k``, ..."""
    layout = fgym.RecordLayout(record)
    values = layout.flatten(record)
    assert len(values) == len(layout.names) and all(n.startswith("meas") for n in layout.names)
    back = layout.rebuild(values)
    if isinstance(record, np.ndarray):
        assert isinstance(back, np.ndarray) and np.array_equal(back, record)
    else:
        assert back == record


def test_record_layout_names_nested_fields():
    from typing import NamedTuple

    class Rec(NamedTuple):
        t_s: float
        pair: tuple
        nested: tuple

    rec = Rec(0.5, (1.0, 2.0), ((3.0, 4.0), (5.0, 6.0)))
    layout = fgym.RecordLayout(rec)
    assert layout.names == ("t_s", "pair_1", "pair_2", "nested_1_1", "nested_1_2", "nested_2_1", "nested_2_2")
    assert layout.field_of[-1] == "nested"
    assert layout.rebuild(layout.flatten(rec)) == rec
    with pytest.raises(ValueError, match="another shape"):
        layout.flatten(Rec(0.5, (1.0,), ((3.0, 4.0), (5.0, 6.0))))
