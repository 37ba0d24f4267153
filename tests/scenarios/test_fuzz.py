"""Property-based fuzzing of the command line and the Gymnasium envs (issue 27).

For generated inputs: no traceback (every failure is a one-line error with one of the CLI's exit
codes), no hang (each example is bounded by the runs' own limits: tiny durations), no write outside
the target (the temporary tree holds nothing but the target afterwards), and a value the system does
not accept is refused with a message that names the option and the value.

In process (``scenarios.cli.main``), so that an example costs milliseconds to a fraction of a second;
the subprocess fault trials are in ``test_fault_trials.py``.  Needs ``hypothesis`` (the ``dev``
extra); skipped with the reason where it is missing.
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis", reason="hypothesis is not installed (pip install -e '.[dev]')")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from scenarios.cli import EXIT_BUSY, EXIT_OUTPUT, EXIT_SIMULATION, EXIT_USAGE, main  # noqa: E402

#: The exit codes a user's input may give (1 is a bug: a traceback).
USER_CODES = {0, EXIT_USAGE, EXIT_OUTPUT, EXIT_SIMULATION, EXIT_BUSY}

FUZZ = settings(max_examples=25, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])

#: Text a hostile user types for a number.
NUMBER_TEXT = st.one_of(
    st.sampled_from(["1e308", "-1e308", "1e-300", "-1e12", "1e12", "nan", "inf", "-inf", "0", "-0", "-1", "abc",
                     "", " ", "1,5", "0x10", "1_000", "true", "none", "NaN", "2.5", "3", "\u00b2", "٣"]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-10**30, 10**30).map(str),
    st.text(max_size=6),
)


def _tree(root: Path) -> dict[str, tuple]:
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            p = Path(dirpath) / name
            st_ = p.lstat()  # a directory by its entries (listed too), a file by its size and time
            out[str(p.relative_to(root))] = ((st_.st_mode,) if p.is_dir() and not p.is_symlink()
                                             else (st_.st_mode, st_.st_size, st_.st_mtime_ns))
    return out


def _call(argv: list[str], capsys) -> tuple[int, str, str]:
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else EXIT_USAGE
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _only_under(before: dict, after: dict, allowed: str) -> None:
    """Nothing changed in the tree but what lies under ``allowed`` (a name relative to the root)."""
    changed = {k for k in set(before) | set(after) if before.get(k) != after.get(k)}
    outside = sorted(k for k in changed if k != allowed and not k.startswith(allowed + os.sep))
    assert not outside, f"written outside the target {allowed}: {outside}"


def _assert_user_error(code: int, err: str) -> None:
    assert code in USER_CODES, (code, err)
    assert "Traceback" not in err, err
    if code != 0:
        lines = [ln for ln in err.splitlines() if not ln.startswith("warning: ")]
        assert len(lines) == 1, err


# ---- run: options, plant options and flags ----------------------------------------------------------------

SCENARIO_FIELDS = {}


def _fields():
    if not SCENARIO_FIELDS:
        from scenarios.registry import SCENARIOS, system_of

        for name, scenario in SCENARIOS.items():
            SCENARIO_FIELDS[name] = ([f.name for f in dataclasses.fields(scenario.options)],
                                     [f.name for f in dataclasses.fields(system_of(name).plant_options)])
    return SCENARIO_FIELDS


@st.composite
def option_sets(draw):
    from scenarios.registry import SCENARIOS

    name = draw(st.sampled_from(sorted(SCENARIOS)))
    options, plant = _fields()[name]
    keys = draw(st.lists(st.one_of(st.sampled_from(options or ["nosuch"]), st.sampled_from(plant),
                                   st.text(max_size=5)), min_size=1, max_size=3))
    items = []
    for key in keys:
        group = "--plant" if key in plant and key not in options else "--option"
        items += [group, f"{key}={draw(NUMBER_TEXT)}"]
    return name, items


@FUZZ
@given(case=option_sets())
def test_run_options_are_validated_before_anything_runs(case, tmp_path_factory):
    """Every option of every scenario with hostile text: RunConfig builds or refuses in one line naming the key;
    no simulation is needed for that (``--duration`` below one control period stops the run before it)."""
    from scenarios.runner import RunConfig

    name, items = case
    options, plant = {}, {}
    from scenarios.cli import _key_values

    class _P:
        def error(self, message):
            raise ValueError(message)

    try:
        for flag, item in zip(items[::2], items[1::2]):
            (plant if flag == "--plant" else options).update(_key_values([item], flag, _P()))
        RunConfig(name, options=options, plant=plant, write=False, record=False)
    except ValueError as exc:
        text = str(exc)
        assert "\n" not in text.strip() and text.strip(), text
        keys = [i.partition("=")[0].strip() for i in items[1::2]]
        # the message names the key as it is or as repr() shows it (a control character escaped)
        assert any(k and (k in text or repr(k)[1:-1] in text) for k in keys) or "KEY=VALUE" in text, text


@FUZZ
@given(duration=NUMBER_TEXT, segments=st.one_of(st.none(), NUMBER_TEXT), seed=NUMBER_TEXT,
       transition=st.one_of(st.none(), NUMBER_TEXT), scenario=st.sampled_from(["pendulum-step", "valve-step"]))
def test_run_flags_are_one_line(duration, segments, seed, transition, scenario, tmp_path_factory, capsys):
    """``run`` with hostile numbers for its numeric flags: exit 2 in one line, or a run of at most 0.02 s;
    nothing outside the target is written."""
    root = tmp_path_factory.mktemp("fuzz-run")
    try:
        d = float(duration)
    except ValueError:
        d = None
    if d is not None and math.isfinite(d) and 0.02 < d:  # a valid long duration: not this test's subject
        duration = "0.004"
    argv = ["run", scenario, "--out", str(root / "out"), "--no-record", "--no-progress",
            f"--duration={duration}", f"--seed={seed}"]
    argv += [f"--transition={transition}"] if transition is not None else []
    argv += [f"--segments={segments}"] if segments is not None else []
    before = _tree(root)
    code, _, err = _call(argv, capsys)
    _assert_user_error(code, err)
    _only_under(before, _tree(root), "out")


PATH_PARTS = st.sampled_from(["out", "a/b", ".", "..", "", " ", "~", "/", "link", "file", "dev", "x.png", "a\nb",
                              "out/..", "\u00e9", "-", "--help"])


@FUZZ
@given(part=PATH_PARTS, command=st.sampled_from(["run", "plot", "export", "render"]))
def test_no_command_writes_outside_its_target(part, command, tmp_path_factory, capsys):
    """Hostile output paths (links to a file outside, a device, ``/``, ``~``, ``..``, the current directory):
    a one-line refusal or a write of the target alone; the link's target is never changed."""
    root = tmp_path_factory.mktemp("fuzz-out")
    victim = root / "victim"
    victim.write_text("keep")
    (root / "work").mkdir()
    (root / "work" / "link").symlink_to(victim)
    (root / "work" / "file").write_text("a file")
    if part == "dev":
        out = "/dev/null"
    elif part in ("/", "~"):
        out = os.path.expanduser(part)
    else:
        out = str(root / "work" / part) if part.strip() else part
    before = _tree(root)
    cwd = os.getcwd()
    os.chdir(root / "work")
    try:
        if command == "run":
            code, _, err = _call(["run", "pendulum-step", "--duration", "0.004", "--no-record", "--no-progress",
                                  "--out", out], capsys)
        elif command == "export":
            from systems.boom.export import main as export_main

            try:
                code = export_main(["--segments", "2", "--out", out])
            except SystemExit as exc:
                code = exc.code
            cap = capsys.readouterr()
            err = cap.err
        elif command == "plot":
            pytest.importorskip("matplotlib")
            from scenarios.plot import main as plot_main

            try:
                code = plot_main([str(root / "nosuch-run"), "--out", out])
            except SystemExit as exc:
                code = exc.code
            err = capsys.readouterr().err
        else:
            code, _, err = _call(["render", str(root / "nosuch-run"), "--out", out], capsys)
    finally:
        os.chdir(cwd)
    _assert_user_error(code, err)
    assert victim.read_text() == "keep" and (root / "work" / "link").is_symlink()
    after = _tree(root)
    rel = os.path.relpath(os.path.abspath(os.path.join(root / "work", out)), root) if out.strip() else ""
    _only_under(before, after, rel if not rel.startswith("..") else "work/out")


# ---- sweep and tune specs ---------------------------------------------------------------------------------

SPEC_VALUES = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6), st.text(max_size=4),
                        st.booleans(), st.lists(st.one_of(st.floats(), st.text(max_size=3)), max_size=3),
                        st.dictionaries(st.sampled_from(["dist", "low", "high", "mean", "std"]),
                                        st.one_of(st.floats(), st.text(max_size=4)), max_size=4))


@FUZZ
@given(key=st.sampled_from(["plant.tip_mass_kg", "plant.segments", "options.sensor_noise_scale", "run.duration_s",
                            "hydraulics.supply_pressure_pa", "nosuch.key", "vdc.kp"]),
       value=SPEC_VALUES, samples=st.one_of(st.integers(-3, 4), st.text(max_size=2), st.floats()))
def test_sweep_specs_are_refused_in_one_line(key, value, samples):
    """A sweep spec with hostile parameter values: it loads and validates, or a one-line SpecError."""
    from scenarios.sweep import SpecError, load_spec

    data = {"name": "fuzz", "scenario": "measurement1", "controllers": ["p"], "samples": samples, "seed": 1,
            "duration_s": 0.01, "parameters": {key: value}}
    try:
        spec = load_spec(data)
        spec.validate_variants()
    except SpecError as exc:
        assert "\n" not in str(exc).strip() and str(exc).strip()


@FUZZ
@given(field=st.sampled_from(["sigma0", "generations", "population", "plants", "objective", "reduce", "scenarios",
                              "base", "controller"]), value=SPEC_VALUES)
def test_tune_specs_are_refused_in_one_line(field, value):
    from scenarios.sweep import SpecError
    from scenarios.tune import load_tune_spec

    data = {"name": "fuzz", "controller": "p", "scenarios": ["measurement1"], "generations": 1, "population": 2,
            "plants": 0, "seed": 1, "objective": "tip_rms_error_mm", "variables": {"p.kp_v_per_m": {"low": 50.0,
                                                                                               "high": 100.0}}}
    data[field] = value
    try:
        load_tune_spec(data)
    except SpecError as exc:
        assert "\n" not in str(exc).strip() and str(exc).strip()


# ---- the Gymnasium envs -----------------------------------------------------------------------------------

ACTIONS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4),
    st.lists(st.lists(st.floats(-2, 2), min_size=1, max_size=3), min_size=1, max_size=3),
    st.sampled_from([[], (), "a", None, True, [True], [1j], {"a": 1}, b"x", [[]], np.zeros((1, 1)),
                     np.array([0.5], dtype=np.float16), np.array([1], dtype=np.int8), np.array([0.1], dtype=object)]),
)


@pytest.fixture(scope="module")
def pendulum_env():
    gym = pytest.importorskip("gymnasium")
    import scenarios.gym  # noqa: F401

    env = gym.make("flexboom/Pendulum-v0", duration_s=0.2)
    env.reset(seed=0)
    yield env
    env.close()


@FUZZ
@given(action=ACTIONS)
def test_gym_actions_are_checked(action, pendulum_env):
    """A step with any action: a valid step (finite observation) or one ValueError line naming the action."""
    env = pendulum_env.unwrapped
    if env._k is None or env._k >= env.max_steps - 1:
        env.reset(seed=0)
    try:
        obs, reward, terminated, truncated, info = env.step(action)
    except ValueError as exc:
        assert "\n" not in str(exc) and "action" in str(exc)
        return
    assert obs.shape == env.observation_space.shape and np.all(np.isfinite(obs)) and math.isfinite(reward)
    if terminated or truncated:
        env.reset(seed=0)


@FUZZ
@given(kw=st.dictionaries(st.sampled_from(["render_width", "render_height", "duration_s", "magnify"]),
                          st.one_of(st.integers(-10, 10**5), st.floats(allow_nan=True, allow_infinity=True),
                                    st.text(max_size=3), st.none(), st.booleans()), min_size=1, max_size=2))
def test_gym_arguments_are_checked(kw):
    gym = pytest.importorskip("gymnasium")
    import scenarios.gym  # noqa: F401

    kw = {k: (min(v, 0.1) if k == "duration_s" and isinstance(v, float) and v > 0 else v) for k, v in kw.items()}
    try:
        env = gym.make("flexboom/Pendulum-v0", **kw)
    except ValueError as exc:
        assert "\n" not in str(exc).strip()
        return
    env.reset(seed=0)
    env.close()
