"""One test per documented command that had none (README "Scenarios and command line").

Each runs the command on small inputs and checks what it writes or prints
against something that can fail: counts by hand, a second way to get the
same answer, or the physics.  Other commands are tested where their code
is: ``run`` / ``list`` / ``describe`` / ``boom-modes`` in
``test_scenarios_run.py`` and ``tests/mjcf``, ``eig`` in
``test_linearize.py``, ``signals`` and ``scenarios.docs`` in
``tests/layout``, ``systems.boom.studies.tune_p`` in ``tests/systems/boom/test_boom_p_baseline.py``
(slow), ``systems.cart_arm.studies.fit`` in ``tests/cart_arm``.  The full
``systems.boom.studies.report`` and the ``--quick`` tuning scripts (about a minute
each) are slow-marked.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


def _python(*args: str, cwd: Path | None = None, timeout: float = 600) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=cwd or REPO, env=env,
                          timeout=timeout)


# -- python -m systems.boom.export -----------------------------------------------------------------------


@pytest.mark.parametrize("segments", [6, 9])
def test_mjcf_export_writes_a_model_mujoco_loads(segments, tmp_path):
    """By hand for N segments: bodies world, base, boom link, N + 1 boom segments (a half segment at
    the clamp, N − 1 full, a half at the tip), tip load, cylinder, piston = N + 7; joints: the boom
    pivot, N boom hinges, the cylinder pivot (all hinges) and the piston slide = N + 3; one
    loop-closing connect, one actuator (the cylinder force), the rest keyframe at 22.68° (Ch. 2)."""
    out = tmp_path / "plant.xml"
    done = _python("-m", "systems.boom.export", "--segments", str(segments), "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert done.stdout == ""
    model = mujoco.MjModel.from_xml_path(str(out))
    assert model.nbody == segments + 7 and model.njnt == segments + 3
    types = [int(t) for t in model.jnt_type]
    assert types.count(int(mujoco.mjtJoint.mjJNT_HINGE)) == segments + 2
    assert types.count(int(mujoco.mjtJoint.mjJNT_SLIDE)) == 1
    assert model.neq == 1 and int(model.eq_type[0]) == int(mujoco.mjtEq.mjEQ_CONNECT)
    assert model.nu == 1 and model.actuator(0).name == "cylinder_force"
    assert model.nkey == 1 and model.key(0).name == "rest"
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    pivot = model.joint("boom_pivot").qposadr[0]
    assert math.degrees(data.qpos[pivot]) == pytest.approx(22.68, abs=1e-3)
    # The rest keyframe closes the loop: the connect's violation is sub-micrometre.
    mujoco.mj_forward(model, data)
    assert np.max(np.abs(data.efc_pos[:3])) < 1e-6
    # The file is the tuned plant: the same hinge stiffnesses as the model built in code.
    from systems.boom.model import PlantConfig, build_plant

    built = build_plant(PlantConfig(segments=segments)).model
    # (The XML carries 6 significant digits: measured up to 4.5e-6 relative, the rounding's 5e-6.)
    np.testing.assert_allclose(model.jnt_stiffness, built.jnt_stiffness, rtol=5e-6)


def test_mjcf_export_to_stdout_is_the_same_model(tmp_path):
    done = _python("-m", "systems.boom.export", "--segments", "6")
    assert done.returncode == 0, done.stderr
    model = mujoco.MjModel.from_xml_string(done.stdout)
    assert model.nbody == 13 and model.njnt == 9


# -- python -m scenarios.plot --------------------------------------------------------------------


def _png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR"
    return struct.unpack(">II", head[16:24])


def test_plot_writes_a_png_of_the_documented_size(tmp_path):
    pytest.importorskip("matplotlib")
    from scenarios.runner import RunConfig, run

    for controller in ("vdc", "p"):  # whole runs (13 s): the titles quote their metrics
        run(RunConfig("measurement1", controller=controller, out_dir=tmp_path / controller, record=False))
    png = tmp_path / "fig" / "both.png"
    done = _python("-m", "scenarios.plot", str(tmp_path / "vdc"), str(tmp_path / "p"), "--out", str(png))
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == str(png)
    # One 6.2 in column per run at 90 dpi (2 × 558 px wide), as high as the panels of the boom's tabs.
    from scenarios.plot import DPI, figure_size, load_run

    height = figure_size([load_run(tmp_path / "vdc"), load_run(tmp_path / "p")])[1]
    assert _png_size(png) == (1116, round(height * DPI))
    assert png.stat().st_size > 20_000  # panels of curves, not an empty canvas


def test_plot_of_a_shortened_run_is_not_a_traceback(tmp_path):
    pytest.importorskip("matplotlib")
    from scenarios.runner import RunConfig, run

    run(RunConfig("measurement1", duration_s=1.0, out_dir=tmp_path / "short", record=False))
    done = _python("-m", "scenarios.plot", str(tmp_path / "short"), "--out", str(tmp_path / "short.png"))
    assert "Traceback" not in done.stderr
    from scenarios.plot import DPI, figure_size, load_run

    height = figure_size([load_run(tmp_path / "short")])[1]
    assert done.returncode == 0 and _png_size(tmp_path / "short.png") == (558, round(height * DPI))


# -- python -m scenarios bench -------------------------------------------------------------------


#: The fields ``scenarios.bench`` documents, in seconds (per part) and µs (per call).
BENCH_PARTS = ("setup", "physics", "actuators", "controller", "sensors", "logging", "csv")


def test_bench_json_reports_its_documented_fields(capsys):
    from scenarios.bench import main

    assert main(["--scenario", "valve-step", "--no-record", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["scenario"] == "valve-step" and r["record"] is False
    for key in ("sim_seconds", "wall_seconds", "loop_seconds", "real_time_factor", "bare_mj_step_s"):
        assert math.isfinite(r[key]) and r[key] > 0.0, key
    for key in BENCH_PARTS:
        if key == "actuators" and r["substeps_compiled"]:  # inside the physics kernel
            assert r["breakdown_s"][key] == 0.0
            continue
        assert math.isfinite(r["breakdown_s"][key]) and r["breakdown_s"][key] > 0.0, key
    assert r["breakdown_s"]["recording"] == 0.0  # --no-record
    for key, value in r["per_call_us"].items():
        assert math.isfinite(value) and (value > 0.0 or key == "recording_sample"
                                         or (key == "actuators_step" and r["substeps_compiled"])), key
    # valve-step: 5.5 s at 2 ms = 2751 samples, 4 physics steps of 0.5 ms per sample.
    assert r["sim_seconds"] == pytest.approx(5.5) and r["control_steps"] == 2751
    assert r["physics_steps"] == 2750 * 4
    # The parts and the ratios are consistent with the totals they claim.
    assert r["real_time_factor"] == pytest.approx(r["sim_seconds"] / r["wall_seconds"])
    parts = r["breakdown_s"]
    assert sum(parts.values()) == pytest.approx(r["wall_seconds_profiled"], rel=1e-9)
    assert r["ratios_to_bare_mj_step"]["total"] == pytest.approx(r["wall_seconds"] / r["bare_mj_step_s"])
    assert r["per_call_us"]["mj_step_bare"] == pytest.approx(1e6 * r["bare_mj_step_s"] / r["physics_steps"])
    # The loop's own MuJoCo steps cannot be much cheaper than bare mj_step on the same model.
    assert r["ratios_to_bare_mj_step"]["physics"] > 0.5


def test_bench_markdown_prints_the_readme_table(capsys):
    from scenarios.bench import main, parse_markdown_ratios

    assert main(["--scenario", "valve-step", "--no-record", "--markdown", "--repeat", "1"]) == 0
    text = capsys.readouterr().out
    ratios = parse_markdown_ratios(text)
    assert ratios["bare `mj_step` (same steps)"] == 1.0
    assert "total, vdc" in ratios and "recording" not in ratios  # open loop: one controller; --no-record
    assert "11 000 physics steps" in text and "one run" in text


# -- python -m systems.boom.studies.report ------------------------------------------------------------------


def test_report_json_has_a_row_per_case_and_controller(capsys, monkeypatch):
    """The command on one case (measurement 1; the full set is the slow test below)."""
    from systems.boom.studies import report

    monkeypatch.setattr(report, "CASES", (("measurement1", {}, {}),))
    assert report.main(["--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [(r["case"], r["controller"], r["status"]) for r in rows] == [("measurement1", "vdc", "ok"),
                                                                        ("measurement1", "p", "ok")]
    for row in rows:  # every column but the sine's (measurement 1 has none)
        for key, _, _ in report.COLUMNS:
            assert key in row or key.startswith("sine_"), key
    vdc, p = rows
    # The README's claim: the VDC damps the first mode (residual tip vibration), P rings on.
    assert vdc["residual_tip_vibration_p2p_mm"] < 0.5 * p["residual_tip_vibration_p2p_mm"]
    # The Markdown form: a header, a separator and one line per row.
    table = report.markdown(rows).splitlines()
    assert len(table) == 2 + len(rows) and table[2].startswith("| measurement1 | vdc |")


@pytest.mark.slow
def test_report_command_covers_every_case():
    """``python -m systems.boom.studies.report --json``: 7 cases × 2 controllers (about 1 min)."""
    from systems.boom.studies import report

    done = _python("-m", "systems.boom.studies.report", "--json")
    assert done.returncode == 0, done.stderr
    rows = json.loads(done.stdout)
    assert len(rows) == 2 * len(report.CASES) == 14
    assert all(r["status"] == "ok" for r in rows)
    labels = {r["case"] for r in rows}
    assert labels >= {"measurement1", "measurement1 (plant_tip_mass_kg=72)", "measurement1 (sensor_noise_scale=2)",
                      "measurement2", "measurement3", "measurement4", "payload"}


# -- the flexboom console script -----------------------------------------------------------------


def test_flexboom_console_script_is_python_m_scenarios():
    script = Path(sys.executable).with_name("flexboom")
    if not script.exists():
        script = shutil.which("flexboom")
        if script is None:
            pytest.skip("flexboom is not installed (pip install -e .)")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    installed = subprocess.run([str(script), "list"], capture_output=True, text=True, env=env, cwd=REPO, timeout=120)
    module = _python("-m", "scenarios", "list")
    assert installed.returncode == module.returncode == 0, installed.stderr
    assert installed.stdout == module.stdout and "measurement1" in installed.stdout
    # ... and the errors too (exit 2, one line).
    bad = subprocess.run([str(script), "run", "no-such-scenario"], capture_output=True, text=True, env=env, cwd=REPO,
                         timeout=120)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1


# -- the --quick tuning scripts (slow) -----------------------------------------------------------


@pytest.mark.slow
def test_tune_tracking_quick_meets_the_stated_targets_on_measurement1():
    """``python -m systems.boom.studies.tune_tracking --quick --json``: the shipped gains on the tuning's scenario set.
    docs/boom.md's targets for measurement 1: tip error on the path ≤ 5 mm RMS, residual vibration ≤ 0.3 mm."""
    from systems.boom.studies import tune_tracking

    done = _python("-m", "systems.boom.studies.tune_tracking", "--quick", "--json", "--workers", "1")
    assert done.returncode == 0, done.stderr
    res = json.loads(done.stdout)
    assert set(res) == set(tune_tracking.SCENARIOS)
    assert all(m["finite"] for m in res.values())
    assert res["m1"]["tip_rms_error_mm"] <= 5.0
    assert res["m1"]["residual_tip_vibration_p2p_mm"] <= 0.3


@pytest.fixture(scope="module")
def tune_vdc_quick():
    """``python -m systems.boom.studies.tune_vdc --quick --json`` (about 1 min), once for the tests below."""
    done = _python("-m", "systems.boom.studies.tune_vdc", "--quick", "--json", "--jobs", "1")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["selected"] is None  # --quick selects nothing
    return out


@pytest.mark.slow
def test_tune_vdc_quick_passes_measurement1_and_fails_the_printed_derivatives(tune_vdc_quick):
    tuned = next(c for c in tune_vdc_quick["candidates"] if c["role"] == "tuned")
    for label in ("m1", "m1_72kg", "m1_noise2"):
        assert tuned["results"][label]["failed"] == [], (label, tuned["results"][label]["failed"])
    # The README: the thesis' printed derivative scheme fails on this plant.
    printed = next(c for c in tune_vdc_quick["candidates"] if c["name"] == "Table 6.4, thesis cond.")
    assert any(r["failed"] for r in printed["results"].values())


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="the shipped tuned set fails tune_vdc's own m2 chatter check by a hair "
                                        "(u above 8 Hz 0.0500 V RMS against 0.05 V at the governed 0.73 deg, "
                                        "1 Hz): harmonics of the sine, measured 0.046-0.054 V from 0.68 to 0.9 deg")
def test_tune_vdc_quick_tuned_set_passes_measurement2(tune_vdc_quick):
    tuned = next(c for c in tune_vdc_quick["candidates"] if c["role"] == "tuned")
    assert tuned["results"]["m2"]["failed"] == []
