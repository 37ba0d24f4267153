"""Scenarios end to end: every scenario runs, outputs, CLI errors, determinism."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from scenarios.registry import SCENARIOS, SYSTEMS
from scenarios.runner import RunConfig, run
from systems.boom.signals import SIGNALS

REPO = Path(__file__).resolve().parents[2]

#: The boom's scenarios (the checks below are the boom's signals).
BOOM_SCENARIOS = sorted(s.name for s in SYSTEMS["boom"].scenarios)

#: The fixed CSV columns every boom run starts with: the table's CSV signals up to ``p_s``.
_CSV = [s.name for s in SIGNALS if s.csv]
CSV_COLUMNS = tuple(_CSV[: _CSV.index("p_s") + 1])


def _cli(*args, cwd=None):
    env = dict(os.environ, PYTHONPATH=str(REPO))
    return subprocess.run([sys.executable, "-m", "scenarios", *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=600)


def _read_csv(path: Path) -> dict[str, np.ndarray]:
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


#: Past the path start (1 s after the rest on the end stop) far enough for every path to move the boom:
#: at 3 s the septic path of measurement 1 has covered 22.6° of 27.3°, that of measurements 2-4 0.91°.
SHORT_HORIZON_S = 3.0


@pytest.mark.parametrize("name", BOOM_SCENARIOS)
@pytest.mark.parametrize("controller", ["vdc", "p"])
def test_every_scenario_runs_a_short_horizon(name, controller, tmp_path):
    """Every scenario, 3 s: the outputs are written, and the boom does what the scenario asks.

    Closed loop (measured at 3 s, seed 0): the boom angle moved by 0.88-1.03 of the reference's
    change since the path start and ends within 0.12 of it behind the reference; open loop: +0.5 V
    extends the piston (39 mm/s), 0 V holds it; the released boom swings at its first mode."""
    if not SCENARIOS[name].closed_loop and controller == "p":
        pytest.skip("open-loop scenario")
    result = run(RunConfig(name, controller=controller, duration_s=SHORT_HORIZON_S, out_dir=tmp_path, record=False))
    s = result.series
    t = s["t"]
    assert len(t) == 1501 and t[-1] == pytest.approx(SHORT_HORIZON_S)
    for key in ("theta", "x", "p_a", "p_b", "u", "tip_true"):
        assert np.all(np.isfinite(s[key])), key
    assert (tmp_path / "timeseries.csv").is_file() and (tmp_path / "metrics.json").is_file()
    assert not (tmp_path / "recording.rrd").exists()
    # In the stroke (the end stop at x = 0 gives by < 0.1 mm under the load), pressures physical.
    assert s["x"].min() > -1e-4 and s["x"].max() < 0.3
    for p in (s["p_a"], s["p_b"]):
        assert p.min() >= -91_325.0 and p.max() <= 230e5  # 0.1 bar absolute .. relief
    if SCENARIOS[name].closed_loop:
        start = np.searchsorted(t, 1.0)  # the path starts after 1 s at rest
        moved_ref = s["theta_ref"][-1] - s["theta_ref"][start]
        moved = s["theta"][-1] - s["theta"][0]
        assert moved_ref > np.radians(0.5), "the horizon ends before the path has moved"
        assert moved > 0.8 * moved_ref, (np.degrees(moved), np.degrees(moved_ref))
        assert abs(s["theta_ref"][-1] - s["theta"][-1]) < 0.2 * moved_ref
    elif name == "valve-step":
        x_at = lambda time_s: s["x"][np.searchsorted(t, time_s)]  # noqa: E731
        assert x_at(2.0) - x_at(0.5) > 0.04  # +0.5 V for 1.5 s
        assert abs(x_at(3.0) - x_at(2.5)) < 1e-3  # 0 V: held
    else:  # free-vibration: released from the plucked shape, the valve closed
        z = s["tip_z_world"] - s["tip_z_world"].mean()
        peaks = np.where((z[1:-1] > z[:-2]) & (z[1:-1] > z[2:]) & (z[1:-1] > 0))[0] + 1
        assert len(peaks) >= 2
        # the boom's first mode: near the clamped beam's 1.18 Hz (the oil column and chain lower it)
        assert 1.05 < 1.0 / np.mean(np.diff(t[peaks])) < 1.2
        assert np.ptp(s["x"]) < 1e-3


def test_csv_schema_and_units(tmp_path):
    run(RunConfig("measurement1", duration_s=0.2, out_dir=tmp_path, record=False))
    header = (tmp_path / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert CSV_COLUMNS == (
        "t", "theta_ref", "theta", "tip_ref", "tip_est", "tip_true", "tip_x_world", "tip_z_world",
        "x_ref", "x", "xdot_ref", "xdot", "f_ref", "f", "u", "p_a", "p_b", "p_s",
    )  # fmt: skip
    assert tuple(header[: len(CSV_COLUMNS)]) == CSV_COLUMNS
    data = _read_csv(tmp_path / "timeseries.csv")
    assert data["t"][1] - data["t"][0] == pytest.approx(0.002)
    # SI: angles in rad (22.68° at rest), pressures in Pa.
    assert data["theta"][0] == pytest.approx(np.radians(22.68), abs=1e-4)
    assert 1e6 < data["p_s"][0] < 3e7
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["scenario"] == "measurement1" and metrics["controller"] == "vdc"
    columns = json.loads((tmp_path / "columns.json").read_text())
    assert list(columns) == header
    assert columns["theta"]["unit"] == "rad" and columns["p_a"]["unit"] == "Pa" and columns["u"]["unit"] == "V"
    assert columns["vpf_b11"]["unit"] == "W" and all(c["description"] for c in columns.values())


def test_same_seed_gives_byte_identical_csv(tmp_path):
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    for out, seed in ((a, 3), (b, 3), (c, 4)):
        run(RunConfig("measurement1", duration_s=0.5, seed=seed, out_dir=out, record=False))
    assert (a / "timeseries.csv").read_bytes() == (b / "timeseries.csv").read_bytes()
    assert (a / "timeseries.csv").read_bytes() != (c / "timeseries.csv").read_bytes()


def test_recording_contains_the_scene_and_the_signals(tmp_path):
    from rerun.chunk import RrdReader

    run(RunConfig("measurement1", duration_s=0.4, out_dir=tmp_path, record=True))
    path = tmp_path / "recording.rrd"
    schema = RrdReader(path).store().schema()
    text = str(schema)
    for entity in ("/world/boom/segment_3", "/world/cylinder/barrel", "/world/piston/rod", "/world/tip_load",
                   "/signals/boom_angle/ref", "/signals/boom_angle/measured", "/signals/tip/estimate",
                   "/signals/piston_force/required", "/signals/valve/voltage", "/hydraulics/p_a",
                   "/world/tip/ref", "/world/tip/estimate", "/vpf/tcc"):
        assert entity in text, entity
    assert "Transform3D" in text and "Scalars" in text


def test_valve_step_extends_holds_and_retracts(tmp_path):
    result = run(RunConfig("valve-step", out_dir=tmp_path, record=False))
    m = result.metrics
    assert m["extend_speed_m_s"] > 0.01
    assert abs(m["hold_drift_m_s"]) < 1e-3
    assert m["retract_speed_m_s"] < -0.01
    assert m["finite"]
    # Pressures stay physical (gauge: above the cavitation floor, below relief).
    assert m["min_p_a_bar"] > -1.0 and m["min_p_b_bar"] > -1.0
    assert m["peak_p_a_bar"] <= 230.0 + 1e-6 and m["peak_p_b_bar"] <= 230.0 + 1e-6
    header = (tmp_path / "timeseries.csv").read_text().splitlines()[0].split(",")
    for col in ("t", "u", "x", "xdot", "p_a", "p_b", "p_s", "f"):
        assert col in header


def test_control_period_must_be_whole_physics_steps():
    from scenarios.loop import Simulation

    setup = SCENARIOS["valve-step"].setup(RunConfig("valve-step", write=False, record=False))
    setup.controller.sample_time_s = 0.0021  # the control period is the controller's sample time
    with pytest.raises(ValueError, match="whole number of physics steps"):
        Simulation(setup.plant, setup.sensors, setup.controller)


def test_list_names_every_scenario():
    out = _cli("list")
    assert out.returncode == 0
    for name in SCENARIOS:
        assert name in out.stdout


def test_list_groups_the_scenarios_by_system():
    lines = _cli("list").stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("boom: "))
    for k, scenario in enumerate(SYSTEMS["boom"].scenarios, start + 1):
        assert lines[k].startswith("  ") and lines[k].split()[0] == scenario.name
    assert lines[-1].startswith("eig: ")


@pytest.mark.parametrize(
    "args, message",
    [
        (("run", "no-such-scenario"), "unknown scenario"),
        (("run", "measurement1", "--duration", "-1"), "must be > 0"),
        (("run", "measurement1", "--segments", "1"), "must be an integer in [2, 48]"),
        (("run", "measurement1", "--segments", "999"), "must be an integer in [2, 48]"),
        (("run", "measurement1", "--controller", "pid"), "must be one of"),
        (("run", "measurement1", "--controller", "p", "--gains", "thesis"), "no gain set"),
        (("run", "measurement1", "--option", "transiton_s=3"), "unknown option of measurement1 'transiton_s'"),
        (("run", "measurement1", "--plant", "segmnts=3"), "unknown plant option 'segmnts'"),
    ],
)
def test_bad_input_is_refused_with_a_clear_error(args, message, tmp_path):
    out = _cli(*args, "--out", str(tmp_path / "out"), "--no-progress")
    assert out.returncode != 0
    assert message in out.stderr
    assert not (tmp_path / "out").exists()


def test_unwritable_out_dir_leaves_nothing(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    out = _cli("run", "valve-step", "--out", str(blocker / "sub"), "--no-progress", "--no-record")
    assert out.returncode != 0
    assert "cannot write" in out.stderr or "not a directory" in out.stderr
    assert blocker.read_text() == "not a directory"


def test_describe_json_has_every_section():
    out = _cli("describe", "--json")
    assert out.returncode == 0
    desc = json.loads(out.stdout)
    for section in ("geometry", "physics", "sensors", "masses", "hydraulics"):
        assert section in desc
    assert desc["geometry"]["rest_angle_deg"] == pytest.approx(22.68)
    assert desc["geometry"]["full_stroke_angle_deg"] > 55.0
    assert desc["physics"]["timestep_s"] >= 0.0005
    for key in ("supply_pressure_pa", "relief_pressure_pa", "return_pressure_pa", "bulk_modulus_pa",
                "piston_area_a_m2", "piston_area_b_m2", "stroke_m", "flow_coefficients"):
        assert key in desc["hydraulics"]
    assert "boom_angle" in desc["sensors"] and "imu_3_gyro" in desc["sensors"]


def test_boom_modes_json_interface():
    out = _cli("boom-modes", "--json", "--segments", "6", "--elements", "16")
    assert out.returncode == 0
    result = json.loads(out.stdout)
    assert len(result["fem"]["frequencies_hz"]) >= 3
    assert result["mujoco"]["static_tip_deflection_m"] < 0
    # N = 6, 16 elements: measured mode 1-3 -1.8e-5 / -1.5e-4 / -1.36e-3, static vs elastica -1.0e-5
    err = result["errors"]["frequency_rel"]
    assert abs(err[0]) < 6e-5 and abs(err[1]) < 5e-4 and abs(err[2]) < 4e-3
    assert abs(result["errors"]["static_tip_deflection_rel_elastica"]) < 3e-5


def test_full_voltage_into_both_end_stops_stays_physical():
    """±10 V bang-bang drives the piston into x = stroke and back to x = 0 (coupled plant)."""
    r = run(RunConfig("valve-step", write=False, record=False, options={"u_v": 10.0}))
    s = r.series
    assert r.metrics["finite"]
    assert s["x"].max() > 0.299 and s["x"].min() < 0.001  # both stops reached
    assert -1e-3 < s["x"].min() and s["x"].max() < 0.301  # end stops hold
    for p in (s["p_a"], s["p_b"]):
        assert p.min() >= -101_325.0 + 1e4 - 1.0  # cavitation floor, 0.1 bar abs
        assert p.max() <= 230e5 + 1.0  # relief
    assert s["loop_gap"].max() < 1e-4


def test_metrics_name_the_system_plant_options_and_gains(tmp_path):
    run(RunConfig("measurement1", duration_s=0.1, out_dir=tmp_path, record=False, plant={"segments": 6}))
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert m["system"] == "boom" and m["gains"] == "tuned"
    assert m["segments"] == 6 and m["tip_mass_kg"] is None
    p = run(RunConfig("measurement1", controller="p", duration_s=0.1, write=False, record=False,
                      plant={"tip_mass_kg": 72.0})).metrics
    assert p["gains"] is None and p["tip_mass_kg"] == 72.0 and p["plant_tip_mass_kg"] == 72.0
