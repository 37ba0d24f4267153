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
    assert set(parts) == {"setup", "physics", "hydraulics", "controller", "sensors", "logging", "loop_overhead",
                          "csv", "recording"}
    assert all(v >= 0.0 for k, v in parts.items() if k != "loop_overhead")
    assert sum(parts.values()) == pytest.approx(r["wall_seconds_profiled"], rel=1e-9)
    assert r["ratios_to_bare_mj_step"]["total"] == pytest.approx(r["wall_seconds"] / r["bare_mj_step_s"])
    assert r["ratios_to_bare_mj_step"]["total_profiled"] == pytest.approx(r["wall_seconds_profiled"]
                                                                          / r["bare_mj_step_s"])
    # the boom's compiled paths ran (numba is a dependency): one kernel per control period for the sub-steps
    # (physics and hydraulics together) and one for the controller
    assert r["substeps_compiled"] and r["controller_compiled"] and parts["hydraulics"] == 0.0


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


def _case(label: str, segments=None) -> dict:
    parts = ("setup", "physics", "hydraulics", "controller", "sensors", "logging", "loop_overhead", "csv",
             "recording")
    ratios = {k: 0.1 for k in parts} | {"loop": 2.0, "total": 3.0}
    return {"label": label, "segments": segments, "ratios_to_bare_mj_step": ratios, "real_time_factor": 10.0}


def test_suite_tables_are_not_read_as_the_speed_table():
    """The suite's tables have more than four columns: the speed block's parser skips them."""
    report = {
        "repeat": 1,
        "cases": [_case("measurement2 vdc, recording", 9), _case("valve-step (open loop), recording")],
        "memory": [{"scenario": "measurement2", "controller": "vdc", "record": True, "durations_s": [20.0, 80.0],
                    "peak_rss_mb": [200.0, 226.0], "growth_mb_per_sim_s": 26.0 / 60.0}],
        "startup": {"repeat": 5, "import_scenarios_s": 0.02, "importtime_import_scenarios_s": 0.001,
                    "python_startup_s": 0.02, "scenarios_list_s": 0.3, "importtime_scenarios_list_s": 0.2},
        "hydraulics_compile": {key: {"compiled": True, "import_and_build_s": 0.2, "first_step_s": 1.2,
                                     "rss_added_mb": 130.0} for key in ("first_run", "cached")},
    }
    text = bench.suite_markdown(report)
    assert "| measurement2 vdc, recording | 9 | 3.00 |" in text and "| 0.433 | ≤ 0.5 |" in text
    assert "| first run on a machine | empty: compiles | 0.20 | 1.200 | 130 |" in text
    assert bench.parse_markdown_ratios(text) == {}
    assert [label for label, *_ in bench.SUITE][:2] == ["measurement2 vdc, recording",
                                                        "measurement2 vdc, no recording"]
    assert {segments for *_, segments in bench.SUITE} == {None, 5, 9, 15}


def test_suite_refuses_single_case_options(capsys):
    with pytest.raises(SystemExit) as info:
        bench.main(["--suite", "--scenario", "measurement1"])
    assert info.value.code == 2 and "--suite runs fixed cases" in capsys.readouterr().err
