"""metrics.json records the library versions; a replay that differs names a version change as its cause."""

from __future__ import annotations

import json
import shutil

import pytest

from scenarios.numerics import LIBRARIES, library_versions, version_differences

from short_runs import short_run


def test_library_versions_names_every_library_the_numbers_depend_on():
    versions = library_versions()
    assert tuple(versions) == LIBRARIES == ("mujoco", "numpy", "scipy", "numba", "rerun-sdk")
    import numpy

    assert versions["numpy"] == numpy.__version__


def test_version_differences_names_the_changed_ones_only():
    here = dict(library_versions())
    assert version_differences(here) == []
    assert version_differences(None) == []
    other = {**here, "mujoco": "0.0.1"}
    (line,) = version_differences(other)
    assert line.startswith("mujoco 0.0.1") and here["mujoco"] in line


@pytest.fixture(scope="module")
def pendulum_run(tmp_path_factory):
    return short_run("pendulum-step", tmp_path_factory.mktemp("versions") / "run")


def test_a_run_records_versions_setup_and_loop_speed(pendulum_run):
    metrics = json.loads((pendulum_run / "metrics.json").read_text())
    assert metrics["versions"] == library_versions()
    assert 0.0 <= metrics["setup_s"] < metrics["wall_s"]
    assert metrics["loop_real_time_factor"] > metrics["real_time_factor"] > 0.0


def test_the_summary_shows_the_loop_and_the_setup_apart():
    from scenarios.registry import SYSTEMS
    from scenarios.signals import format_summary

    metrics = {"real_time_factor": 0.5, "loop_real_time_factor": 6.0, "setup_s": 1.5}
    text = format_summary(metrics, SYSTEMS["boom"].metrics, title="t")
    assert "(whole run)" in text and "(simulation loop)" in text and "set-up before the first step" in text


def test_a_replay_that_differs_names_the_version_change(pendulum_run, tmp_path):
    from scenarios.replay import ReplayError, replay

    other = tmp_path / "edited"
    shutil.copytree(pendulum_run, other)
    metrics = json.loads((other / "metrics.json").read_text())
    metrics["seed"] = 7  # the CSV differs (as another library version would make it) ...
    metrics["versions"]["mujoco"] = "0.0.1"  # ... and metrics.json says the run had another mujoco
    (other / "metrics.json").write_text(json.dumps(metrics))
    with pytest.raises(ReplayError, match=r"other library versions: mujoco 0\.0\.1 \(this environment: "):
        replay(other)


def test_a_replay_without_recorded_versions_says_it_cannot_tell(pendulum_run, tmp_path):
    from scenarios.replay import ReplayError, replay

    other = tmp_path / "old"
    shutil.copytree(pendulum_run, other)
    metrics = json.loads((other / "metrics.json").read_text())
    metrics["seed"] = 7
    del metrics["versions"]
    (other / "metrics.json").write_text(json.dumps(metrics))
    with pytest.raises(ReplayError, match="records none"):
        replay(other)
