"""`--adapt` on the plant: bounds, the projection identity (eq. 9), VPF identities, the load, determinism.

One measurement 1 with a 90 kg plant (the controller starts from 60 kg).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from scenarios.runner import RunConfig, run
from systems.boom.controllers import default_settings
from vdc.adaptation import projection_identity


def _run(seed: int = 0):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return run(RunConfig("measurement1", controller="vdc", settings=default_settings("vdc", adapt=True),
                             write=False, record=False, plant={"tip_mass_kg": 90.0}, seed=seed))


@pytest.fixture(scope="module")
def result():
    return _run()


def test_every_estimate_inside_its_bounds(result):
    s, m = result.series, result.metrics
    assert m["adapt"] is True and m["adaptation_outside_bounds"] == 0
    names = [k[len("adapt_"):] for k in s if k.startswith("adapt_")]
    assert len(names) == 28
    for n in names:
        v = s["adapt_" + n]
        assert np.all(v >= s["bound_lo_" + n]) and np.all(v <= s["bound_hi_" + n]), n


def test_projection_identity_eq9_with_the_true_load(result):
    """(m − m̂⁺)(s − Δm̂/(T ρ)) ≤ 0 every sample, m = the plant's 90 kg (the parameter-error term of ν)."""
    from systems.boom.params.constants import SAMPLE_TIME_S

    s = result.series
    m_hat = s["adapt_tip_mass_kg"]
    drive = s["ctrl_drive_tip_mass_kg"]
    # the update gain ρ of the run, recovered from its unclipped steps (Δm̂ = T ρ s there)
    steps = np.diff(m_hat)
    ok = np.abs(drive[1:]) > 1e-6
    gain = np.median(steps[ok] / (SAMPLE_TIME_S * drive[1:][ok]))
    assert gain > 0.0
    lhs = projection_identity(90.0, m_hat[:-1], m_hat[1:], drive[1:], gain, SAMPLE_TIME_S)
    scale = np.abs(90.0 - m_hat[1:]) * np.abs(drive[1:])  # the size of the identity's two products
    assert np.all(lhs <= 1e-8 * (1.0 + scale))  # ≤ 0 up to round-off
    nu = (90.0 - m_hat) ** 2 / (2.0 * gain)  # the load's parameter-error term of the accompanying function
    assert nu[-1] < 0.01 * nu[0]  # not vacuous: the estimate moved from 60 kg to the load


def test_vpf_identities_hold_with_adaptation(result):
    """5.170 and 5.194 (zero-mass objects) on every sample of the adaptive run."""
    s = result.series
    scale = 1.0 + np.abs(s["vpf_tcc"]) + np.abs(s["vpf_t1"])
    assert np.all(np.abs(s["vpf_t1"] + s["vpf_t2"] - s["vpf_tcc"]) <= 1e-9 * scale)
    assert np.all(np.abs(s["vpf_b1"] + s["vpf_b2"] - s["vpf_bcc"]) <= 1e-9)


def test_load_is_found_and_the_tip_estimate_sees_it(result):
    m = result.metrics
    assert m["tip_mass_error_10s_pct"] <= 10.0
    assert abs(m["observer_tip_mass_kg"] - 90.0) <= 9.0
    assert m["tip_estimate_rms_error_last5_mm"] <= 5.0
    assert abs(m["final_boom_angle_error_deg"]) <= 0.05
    assert m["valve_saturation_fraction"] == 0.0


def test_deterministic_for_a_seed(result):
    again = _run()
    for key in ("adapt_tip_mass_kg", "tip_est", "u"):
        assert np.array_equal(result.series[key], again.series[key]), key


def test_recording_shows_the_estimates_beside_bounds_and_truth(tmp_path):
    from rerun.chunk import RrdReader

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        run(RunConfig("measurement1", controller="vdc", settings=default_settings("vdc", adapt=True),
                      duration_s=0.4, out_dir=tmp_path, record=True))
    text = str(RrdReader(tmp_path / "recording.rrd").store().schema())
    for entity in ("/adaptation/tip_mass/vdc", "/adaptation/tip_mass/observer", "/adaptation/tip_mass/lower",
                   "/adaptation/tip_mass/upper", "/adaptation/tip_mass/true", "/adaptation/estimates"):
        assert entity in text, entity
    header = (tmp_path / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert "tip_mass_est" in header and "adapt_friction_k_cp" in header and "tip_mass_true" not in header


def test_fixed_controller_has_no_adaptation_columns(tmp_path):
    run(RunConfig("measurement1", controller="vdc", duration_s=0.2, out_dir=tmp_path, record=False))
    header = (tmp_path / "timeseries.csv").read_text().splitlines()[0]
    assert "adapt_" not in header and "tip_mass" not in header
