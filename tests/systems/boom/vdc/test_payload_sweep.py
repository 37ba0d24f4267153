"""The payload sweep (docs/boom.md table `boom:payload`) against the adaptation issue's targets.

Slow: 16 closed-loop runs (~1 min).  Cases the project does not meet are
strict xfails carrying the measured value, so a fix shows up as an XPASS.
"""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.slow

LOADS = (30.0, 60.0, 90.0, 120.0)


@pytest.fixture(scope="module")
def rows():
    from systems.boom.docs import payload_rows

    return {(r["scenario"], r["load_kg"], r["variant"]): r for r in payload_rows()}


def _case(scenario, load, *, fails=()):
    marks = [pytest.mark.xfail(strict=True, reason="not reached (closing note)")] if load in fails else []
    return pytest.param(scenario, load, marks=marks, id=f"{scenario}-{load:g}kg")


@pytest.mark.parametrize("scenario,load", [_case("measurement1", m) for m in LOADS]
                         + [_case("measurement2", m) for m in LOADS])
def test_tip_estimate_within_5_mm(rows, scenario, load):
    assert rows[(scenario, load, "adaptive")]["tip_estimate_rms_error_last5_mm"] <= 5.0


@pytest.mark.parametrize("scenario", ["measurement1", "measurement2"])
@pytest.mark.parametrize("load", LOADS)
def test_adapted_mass_within_10_percent_and_bounds(rows, scenario, load):
    r = rows[(scenario, load, "adaptive")]
    assert r["tip_mass_error_10s_pct"] <= 10.0
    assert r["adaptation_outside_bounds"] == 0


@pytest.mark.parametrize("load", LOADS)
def test_measurement1_final_error_and_no_saturation(rows, load):
    r = rows[("measurement1", load, "adaptive")]
    assert abs(r["final_boom_angle_error_deg"]) <= 0.05
    assert r["valve_saturation_fraction"] == 0.0


@pytest.mark.parametrize("scenario,load", [_case("measurement1", m, fails=(120.0,)) for m in LOADS])
def test_measurement1_residual_vibration(rows, scenario, load):
    assert rows[(scenario, load, "adaptive")]["residual_tip_vibration_p2p_mm"] <= 0.5


def test_nominal_measurement1_no_worse_than_fixed(rows):
    """60 kg: the adaptive VDC within 10 % of the fixed one (tip on the path, residual, final error)."""
    a, f = rows[("measurement1", 60.0, "adaptive")], rows[("measurement1", 60.0, "fixed")]
    assert a["tip_rms_error_mm"] <= 1.1 * f["tip_rms_error_mm"]
    assert a["residual_tip_vibration_p2p_mm"] <= 1.1 * f["residual_tip_vibration_p2p_mm"]
    assert abs(a["final_boom_angle_error_deg"]) <= 0.01
    assert a["tip_estimate_rms_error_last5_mm"] <= 2.0


def _readme_block(key: str) -> str:
    """The generated block ``key``, wherever it is (docs/boom.md)."""
    from scenarios import docs

    return docs.block(key).strip()


def test_readme_payload_table_is_current(rows):
    from systems.boom.docs import payload_table

    assert _readme_block("boom:payload") == payload_table(list(rows.values())).strip()


def test_readme_adaptation_groups_table_is_current():
    from systems.boom.docs import adaptation_groups_table

    assert _readme_block("boom:adaptation-groups") == adaptation_groups_table().strip()
