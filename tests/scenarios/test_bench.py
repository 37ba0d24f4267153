"""The benchmark's plumbing (issue 12): cases, the memory probe, the start-up probe, the tables.

No timing is asserted: the numbers are reports (``python -m scenarios bench --json``).
"""

from __future__ import annotations

import pytest

from scenarios import bench


def test_a_short_case_reports_every_part_and_the_ratio_to_bare_mj_step():
    r = bench.bench("measurement1", "vdc", record=True, duration_s=0.1, segments=5)
    assert r["segments"] == 5 and r["control_steps"] == 51 and r["physics_steps"] == 200
    parts = r["breakdown_s"]
    assert set(parts) == {"setup", "physics", "actuators", "controller", "sensors", "logging", "loop_overhead",
                          "csv", "recording"}
    assert all(v >= 0.0 for k, v in parts.items() if k != "loop_overhead")
    assert sum(parts.values()) == pytest.approx(r["wall_seconds_profiled"], rel=1e-9)
    assert r["ratios_to_bare_mj_step"]["total"] == pytest.approx(r["wall_seconds"] / r["bare_mj_step_s"])
    assert r["ratios_to_bare_mj_step"]["total_profiled"] == pytest.approx(r["wall_seconds_profiled"]
                                                                          / r["bare_mj_step_s"])
    # the boom's compiled paths ran (numba is a dependency): one kernel per control period for the sub-steps
    # (physics and hydraulics together) and one for the controller
    assert r["substeps_compiled"] and r["controller_compiled"] and parts["actuators"] == 0.0
    assert r["system"] == "boom" and r["plant"] == {"segments": 5} and r["interpreted"] is False


def test_open_loop_case_without_recording():
    r = bench.bench("valve-step", "vdc", record=False, duration_s=0.05)
    assert r["breakdown_s"]["recording"] == 0.0 and r["control_steps"] == 26


def test_peak_rss_probe_runs_a_whole_run_in_a_fresh_interpreter():
    m = bench.peak_rss("valve-step", None, 0.05, record=True)
    assert m["peak_rss_mb"] >= m["before_run_mb"] > 10.0


def test_import_times_probe():
    st = bench.import_times(repeat=1)
    assert {"python_startup_s", "import_scenarios_s", "scenarios_list_s", "importtime_import_scenarios_s",
            "importtime_scenarios_list_s"} <= set(st)
    assert st["importtime_scenarios_list_s"] > st["importtime_import_scenarios_s"] >= 0.0


def test_cli_run_probe_reports_the_start_up_from_the_process_start():
    """The CLI's start-up (process start to the first step) covers its set-up and is inside the probe's wall."""
    m = bench.cli_run("pendulum-step", "pd", record=False, repeat=1)
    assert m["startup_s"] > m["setup_s"] > 0.0
    assert m["duration_s"] > 0.0
    assert m["whole_run_s"] > m["whole_run_startup_s"] > 0.0
    assert m["loop_real_time_factor"] > 0.0


def _case(label: str, segments=None) -> dict:
    parts = ("setup", "physics", "actuators", "controller", "sensors", "logging", "loop_overhead", "csv",
             "recording")
    ratios = {k: 0.1 for k in parts} | {"loop": 2.0, "total": 3.0}
    return {"label": label, "segments": segments, "ratios_to_bare_mj_step": ratios, "real_time_factor": 10.0}


def test_suite_tables_are_not_read_as_the_speed_table():
    """The suite's tables have more than four columns: the speed block's parser skips them."""
    report = {
        "system": "boom",
        "repeat": 1,
        "cases": [_case("measurement2 vdc, recording", 9), _case("valve-step (open loop), recording")],
        "memory": [{"scenario": "measurement2", "controller": "vdc", "record": True, "durations_s": [20.0, 80.0],
                    "peak_rss_mb": [200.0, 226.0], "growth_mb_per_sim_s": 26.0 / 60.0}],
        "startup": {"repeat": 5, "import_scenarios_s": 0.02, "importtime_import_scenarios_s": 0.001,
                    "python_startup_s": 0.02, "scenarios_list_s": 0.3, "importtime_scenarios_list_s": 0.2},
        "hydraulics_compile": {key: {"compiled": True, "import_and_build_s": 0.2, "first_step_s": 1.2,
                                     "rss_added_mb": 130.0} for key in ("first_run", "cached")},
        "compile": {"scenario": "measurement2", "controller": "vdc",
                    **{key: {"wall_s": 1.4, "peak_rss_mb": 236.0} for key in ("first_run", "cached")}},
    }
    text = bench.suite_markdown(report)
    assert "| measurement2 vdc, recording | 9 | 3.00 |" in text and "| 0.433 | ≤ 0.5 |" in text
    assert "| case | N | total / bare | loop / bare | controller / bare | physics / bare | actuators / bare |" in text
    # the boom's own table (its BenchSpec.tables), between the start-up and the compile tables
    assert "| first run on a machine | empty: compiles | 0.20 | 1.200 | 130 |" in text
    assert text.index("`python -m scenarios list`") < text.index("compiled hydraulics") < text.index(
        "| a 0.1 s `measurement2` VDC run (fresh interpreter) |")
    assert bench.parse_markdown_ratios(text) == {}


def test_the_boom_declares_its_speed_study():
    """systems.boom.studies.speed: today's suite, the pure-Python reference, the hydraulics' compile table."""
    from scenarios.registry import SYSTEMS

    # declared with scenarios.system.lazy: the registry does not import the study
    assert SYSTEMS["boom"].bench.__qualname__ == "lazy(systems.boom.studies.speed.bench_spec)"
    spec = bench.bench_spec(SYSTEMS["boom"])
    assert bench.default_system().name == "boom"
    labels = [case.label for case in spec.cases]
    assert labels[:2] == ["measurement2 vdc, recording", "measurement2 vdc, no recording"]
    assert {case.plant.get("segments") for case in spec.cases} == {None, 5, 9, 15}
    assert spec.interpreted_cases == ("measurement2 vdc, recording", "measurement2 vdc, no recording")
    assert spec.interpreted_label == ", pure Python (hydraulics, sub-steps, controller)"
    assert [t.key for t in spec.tables] == ["hydraulics_compile"]
    first = spec.cases[0]
    assert (first.scenario, first.controller, first.record) == ("measurement2", "vdc", True)


def test_a_system_without_a_study_gets_its_first_closed_loop_scenario():
    from scenarios.registry import SYSTEMS

    for system in SYSTEMS.values():
        if system.bench is None:
            spec = bench.bench_spec(system)
            assert [c.record for c in spec.cases] == [True, False]
            assert spec.cases[0].scenario == bench.first_scenario(system) and not spec.interpreted_cases


def test_the_interpreted_reference_runs_the_python_hydraulics_and_controller_step():
    r = bench.bench("measurement1", "vdc", record=False, duration_s=0.05, interpreted=True)
    assert r["interpreted"] is True
    assert not r["substeps_compiled"] and not r["controller_compiled"] and r["breakdown_s"]["actuators"] > 0.0


def test_suite_refuses_single_case_options(capsys):
    with pytest.raises(SystemExit) as info:
        bench.main(["--suite", "--scenario", "measurement1"])
    assert info.value.code == 2 and "--suite runs fixed cases" in capsys.readouterr().err


def test_scenario_of_another_system_is_refused(capsys):
    with pytest.raises(SystemExit) as info:
        bench.main(["--system", "pendulum", "--scenario", "measurement1"])
    assert info.value.code == 2 and "belongs to system boom" in capsys.readouterr().err


def _first_closed_loop(system) -> tuple[str, str]:
    return bench.first_scenario(system), system.default_controller


def _systems():
    from scenarios.registry import SYSTEMS

    return list(SYSTEMS.values())


@pytest.mark.parametrize("system", _systems(), ids=lambda s: s.name)
def test_every_system_benches_with_finite_ratios(system):
    """The generic timing on every registered system's first closed-loop scenario (0.2 s simulated)."""
    import math

    scenario, controller = _first_closed_loop(system)
    r = bench.bench(scenario, controller, duration_s=0.2, record=False)
    assert r["system"] == system.name and r["control_steps"] > 1 and r["physics_steps"] >= r["control_steps"] - 1
    assert all(math.isfinite(v) for v in r["ratios_to_bare_mj_step"].values()), r["ratios_to_bare_mj_step"]
    assert r["ratios_to_bare_mj_step"]["total"] > 0.0 and r["bare_mj_step_s"] > 0.0


def test_suite_of_a_system_without_a_study():
    """The default study (the pendulum declares none): its first closed-loop scenario, recording on and off."""
    report = bench.suite(system="pendulum", memory=False, startup=False)
    assert report["system"] == "pendulum"
    assert [r["label"] for r in report["cases"]] == ["pendulum-step pd, recording", "pendulum-step pd, no recording"]
    text = bench.suite_markdown(report)
    assert "| pendulum-step pd, no recording | – |" in text and bench.parse_markdown_ratios(text) == {}
