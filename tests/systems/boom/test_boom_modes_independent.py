"""boom-modes measured independently of the tuning; the elastica; input ranges; the time step.

Measured values (MuJoCo 4.0, N = 9, 40 FE elements) and the tolerances used:

* step (``mjd_transitionFD``) frequency vs FE, Δt = 0.5 ms: thesis beam
  modes 1-3 -1.8e-5 / -1.5e-4 / -1.36e-3 (tol 6e-5 / 5e-4 / 4e-3); 3 m /
  20 kg -4.4e-5 / -5.4e-5 / -1.1e-4 (tol 1.5e-4 / 2e-4 / 4e-4).
* step eigenvalues vs the implicitfast map of each continuous mode
  (semi-implicit Euler, damping implicit) 2.4e-10 (tol 1e-8); free response
  (simulated, Prony) vs step 1.4e-9 (tol 1e-7).
* integrator shift, Δt = 0.5 → 0.03125 ms: dampers off, order 2.000-2.004
  for modes 2-3 (asserted 2 ± 0.05; mode 1 from 0.5 → 0.125 ms, 2.00-2.01);
  with damping (as run), order at the finest pair 0.95-0.997 (frequency) and
  1.003-1.044 (damping ratio), asserted 1 ± 0.1.
* elastica at 1e-3 of the load vs P L³/3EI + q L⁴/8EI: -2.1e-9 (tol 1e-8);
  the nonlinear difference scales with the load squared (full vs half load
  3.988, asserted 4 ± 0.03).
* MuJoCo static equilibrium vs elastica: thesis beam -3.4e-6 (tol 1.5e-5),
  3 m / 20 kg -1.0e-7 (tol 5e-7), 7 m (15 % deflection, warned) -5.2e-5
  (tol 2e-4).
"""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from mjcf.analysis import continuous_linearization, step_modes
from systems.boom.model import DEFAULT_TIMESTEP_S, PlantConfig, build_plant, to_xml
from fem.constants import GRAVITY_M_S2
from systems.boom.studies.modes import (
    ModelRangeError,
    TextbookCase,
    build_cantilever,
    case_elastica,
    compare,
    elastica_cantilever,
    integrator_shift,
    main,
    observed_order,
)

REPO = Path(__file__).resolve().parents[3]
THESIS = TextbookCase.default()
SHORT = TextbookCase.default(length_m=3.0, tip_mass_kg=20.0)


@pytest.fixture(scope="module")
def thesis_result():
    return compare(THESIS)


@pytest.fixture(scope="module")
def short_result():
    return compare(SHORT)


# -- frequencies ---------------------------------------------------------------


@pytest.mark.parametrize("which, tol", [("thesis", (6e-5, 5e-4, 4e-3)), ("short", (1.5e-4, 2e-4, 4e-4))])
def test_step_frequencies_against_fe(which, tol, thesis_result, short_result):
    result = thesis_result if which == "thesis" else short_result
    err = result["errors"]["frequency_rel"]
    for mode in range(3):
        assert abs(err[mode]) <= tol[mode], f"mode {mode + 1}: {err[mode]:+.2e} (tol {tol[mode]:.0e})"
    # The step frequencies are not the tuned ones: the integrator's shift is visible.
    shift = result["errors"]["integrator_frequency_shift"]
    assert abs(shift[2]) > 1e-5
    assert result["mujoco"]["frequencies_hz"][0] != result["mujoco"]["continuous_frequencies_hz"][0]


def test_free_response_confirms_the_step_map(thesis_result):
    assert np.max(np.abs(thesis_result["errors"]["free_response_vs_step"])) < 1e-7
    zeta_free = np.array(thesis_result["mujoco"]["free_response_damping_ratios"])
    zeta_step = np.array(thesis_result["mujoco"]["damping_ratios"])
    np.testing.assert_allclose(zeta_free, zeta_step, rtol=1e-6)


@pytest.mark.parametrize("case", [THESIS, SHORT], ids=["thesis", "short"])
def test_step_eigenvalues_are_the_implicitfast_map_of_the_continuous_modes(case):
    """Per proportionally damped mode: v' = v + h(-ω²q - cv)/(1 + hc), q' = q + h v'."""
    model, _ = build_cantilever(case)
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_GRAVITY)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    cont = continuous_linearization(model, data).modes()
    step = step_modes(model, data)
    h = model.opt.timestep
    w, z = cont.omega_rad_s, cont.damping_ratios
    a = 1.0 / (1.0 + 2.0 * h * z * w)
    lam = (0.5 * np.log(a) + 1j * np.arccos((1.0 + a - h * h * w * w * a) / (2.0 * np.sqrt(a)))) / h
    np.testing.assert_allclose(np.abs(lam), step.omega_rad_s, rtol=1e-8)
    np.testing.assert_allclose(-lam.real / np.abs(lam), step.damping_ratios, rtol=1e-8)


def test_integrator_shift_converges_at_the_integrators_order():
    dts = (5e-4, 2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5)
    shift = integrator_shift(THESIS, dts)
    undamped = observed_order(shift["frequency_shift_undamped"][:, :3])
    # Explicit springs (symplectic Euler): phase error (ωΔt)²/24, second order.
    assert np.all(np.abs(undamped[:, 1:3] - 2.0) < 0.05), undamped
    assert np.all(np.abs(undamped[:2, 0] - 2.0) < 0.05), undamped  # mode 1 until FD noise (~1e-9)
    # Implicit damping: first order, in frequency and damping ratio.
    for key in ("frequency_shift", "damping_shift"):
        e = np.abs(shift[key][:, :3])
        assert np.all(np.diff(e, axis=0) < 0.0), f"{key} does not shrink with the step"
        order = observed_order(e)
        assert np.all(np.abs(order[-1] - 1.0) < 0.1), (key, order)


# -- statics -------------------------------------------------------------------


def test_elastica_small_deflection_limit_is_the_textbook_formula():
    beam = THESIS.beam()
    ei, length = beam.bending_stiffness_n_m2, beam.length_m
    q, p = beam.mass_per_length_kg_m * GRAVITY_M_S2, beam.tip_mass_kg * GRAVITY_M_S2
    closed = p * length**3 / (3 * ei) + q * length**4 / (8 * ei)
    nonlinear = []
    for eps in (1e-3, 1.0, 0.5):
        e = elastica_cantilever(length, ei, eps * q, eps * p)
        nonlinear.append(-e.tip_deflection_m / (eps * closed) - 1.0)
    assert abs(nonlinear[0]) < 1e-8, nonlinear[0]
    # Large rotations stiffen the cantilever, by a term in load².
    assert -0.003 < nonlinear[1] < -0.001
    assert nonlinear[1] / nonlinear[2] == pytest.approx(4.0, abs=0.03)  # measured 3.988


@pytest.mark.parametrize("which, tol", [("thesis", 1.5e-5), ("short", 5e-7)])
def test_mujoco_static_equilibrium_matches_the_elastica(which, tol, thesis_result, short_result):
    result = thesis_result if which == "thesis" else short_result
    err = result["errors"]["static_tip_deflection_rel_elastica"]
    assert abs(err) <= tol, f"{err:+.2e}"
    # ... while against the linear FE it shows the geometric nonlinearity.
    assert result["errors"]["static_tip_deflection_rel"] == pytest.approx(result["errors"]["elastica_vs_linear_rel"],
                                                                          abs=2 * tol)


def test_outside_the_linear_range_warns_but_statics_still_match():
    case = TextbookCase.default(length_m=7.0)
    result = compare(case)
    assert result["range"]["linear_deflection_ratio"] > 0.1
    assert any("linear range" in w for w in result["warnings"])
    assert abs(result["errors"]["static_tip_deflection_rel_elastica"]) < 2e-4
    assert result["errors"]["elastica_vs_linear_rel"] < -0.01
    assert case_elastica(case).tip_x_m < case.length_m


# -- refused inputs ------------------------------------------------------------


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--length", "inf"], ["length", "finite", "inf"]),
        (["--length", "nan"], ["length", "nan"]),
        (["--length", "-2"], ["length", "> 0"]),
        (["--tip-mass", "-1"], ["tip mass", ">= 0"]),
        (["--tip-mass", "10000"], ["10000", "30 %"]),
        (["--length", "50"], ["50", "30 %"]),
        (["--timestep", "0.001"], ["0.001", "0.0005"]),
        (["--segments", "1"], ["segments", "[2, 48]"]),
    ],
)
def test_bad_inputs_are_refused_with_one_line(argv, words, capsys):
    assert main(argv) == 2
    out = capsys.readouterr()
    assert out.out == ""
    lines = out.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), out.err
    for word in words:
        assert word in lines[0]


def test_range_error_is_a_value_error():
    with pytest.raises(ModelRangeError, match="30 %"):
        compare(TextbookCase.default(length_m=20.0))
    with pytest.raises(ValueError, match="finite"):
        TextbookCase.default(tip_mass_kg=math.inf)


def _run(*args):
    env = dict(os.environ, PYTHONPATH=str(REPO))
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env, timeout=300, cwd=REPO)


def test_cli_refusal_exit_code_and_no_traceback():
    out = _run("-m", "systems.boom.studies.modes", "--length", "100")
    assert out.returncode == 2
    assert out.stdout == "" and "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


def test_json_reports_every_measurement():
    out = _run("-m", "systems.boom.studies.modes", "--json", "--segments", "6", "--elements", "16", "--timestep", "0.00025")
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r["case"]["timestep_s"] == 0.00025 and r["case"]["tuning_timestep_s"] == DEFAULT_TIMESTEP_S
    for key in ("frequencies_hz", "continuous_frequencies_hz", "free_response_frequencies_hz", "damping_ratios"):
        assert len(r["mujoco"][key]) == 5
    assert r["warnings"] == []


# -- the time step -------------------------------------------------------------


def _array_fields(model: mujoco.MjModel) -> dict[str, np.ndarray]:
    out = {}
    for name in dir(model):
        if not name.startswith("_"):
            value = getattr(model, name)
            if isinstance(value, np.ndarray):
                out[name] = value
    return out


def test_timestep_changes_only_the_integration_step():
    base = build_plant(PlantConfig()).model
    fine = build_plant(PlantConfig(timestep_s=0.000125)).model
    assert base.opt.timestep == DEFAULT_TIMESTEP_S and fine.opt.timestep == 0.000125
    a, b = _array_fields(base), _array_fields(fine)
    assert a.keys() == b.keys()
    different = [k for k in a if a[k].shape != b[k].shape or not np.array_equal(a[k], b[k])]
    assert different == []
    # The MJCF differs in the step alone.
    xa, xb = to_xml(PlantConfig()).splitlines(), to_xml(PlantConfig(timestep_s=0.00025)).splitlines()
    changed = [(p, q) for p, q in zip(xa, xb) if p != q]
    assert len(xa) == len(xb) and len(changed) == 1 and 'timestep="0.00025"' in changed[0][1]
    # The old behaviour, re-deriving the model for the step, stays available and is a different model.
    retuned = build_plant(PlantConfig(timestep_s=0.00025, tuning_timestep_s=None)).model
    assert retuned.opt.timestep == 0.00025
    assert not np.array_equal(retuned.eq_solref, base.eq_solref)
    assert retuned.ntendon != base.ntendon or not np.array_equal(retuned.tendon_armature, base.tendon_armature)
    with pytest.raises(ValueError, match="tuning_timestep_s"):
        PlantConfig(timestep_s=0.001)


def test_plant_option_reaches_the_scenario_plant():
    from scenarios.runner import RunConfig
    from systems.boom.scenarios import _plant

    default = _plant(RunConfig("free-vibration", write=False, record=False)).model
    fine = _plant(RunConfig("free-vibration", write=False, record=False, plant={"timestep_s": 0.00025})).model
    assert fine.opt.timestep == 0.00025
    a, b = _array_fields(default), _array_fields(fine)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    retuned = _plant(RunConfig("free-vibration", write=False, record=False,
                               plant={"timestep_s": 0.00025, "retune_for_timestep": True})).model
    assert not np.array_equal(retuned.eq_solref, default.eq_solref)


@pytest.mark.parametrize(
    "plant, message",
    [
        ({"timestep_s": 0.0003}, "whole steps"),
        ({"timestep_s": 0.001}, "tuned for"),
        ({"timestep_s": 0.003, "retune_for_timestep": True}, "0.002"),
        ({"timestep_s": float("nan")}, "timestep_s"),
    ],
)
def test_bad_plant_timestep_is_refused(plant, message):
    from scenarios.runner import RunConfig

    with pytest.raises(ValueError, match=message):
        RunConfig("valve-step", write=False, record=False, plant=plant)


def test_run_cli_refuses_a_step_that_does_not_divide_the_control_period(tmp_path):
    out = _run("-m", "scenarios", "run", "valve-step", "--plant", "timestep_s=0.0003", "--out", str(tmp_path / "x"))
    assert out.returncode == 2
    assert "whole steps" in out.stderr and "Traceback" not in out.stderr
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
def test_convergence_tables_of_the_open_loop_scenarios():
    from systems.boom.studies.modes import convergence_markdown, scenario_convergence

    text = convergence_markdown()
    for label in ("extend speed", "mode-1 frequency", "frequency, dampers off", "x(t)"):
        assert label in text
    runs = scenario_convergence()
    x = [series["x"] for _, series in runs["valve-step"]]
    e = [np.sqrt(np.mean((xi - x[-1]) ** 2)) for xi in x[:-1]]
    order = math.log2(e[0] / e[1] - 1.0)  # e(h) - e(h/4) over e(h/2) - e(h/4) = 2^p + 1
    assert 0.8 < order < 1.2, order  # explicit hydraulics, semi-implicit Euler: first order (measured 1.00)
    speeds = [m["extend_speed_m_s"] for m, _ in runs["valve-step"]]
    assert abs(speeds[0] / speeds[-1] - 1.0) < 2e-4  # measured 4.1e-5
