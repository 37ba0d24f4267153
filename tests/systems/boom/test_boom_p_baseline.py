"""The P baseline's shipped gain (issue 11): it holds still, and it is what ``systems.boom.studies.tune_p`` selects.

Fast tests: the default passes the rest check on measurement 2 (where
800 V/m sat in a 17 Hz limit cycle, which the same check must catch) and on
a shortened representative set; the sliding linearisation (step 2 of the
procedure) admits exactly the default among the grid candidates; the
selection rule and the JSON report on synthetic tables.  Slow test: the
whole procedure (``python -m systems.boom.studies.tune_p --json``) selects the
shipped default.
"""

from __future__ import annotations

import json
import math

import pytest

from systems.boom.controllers.p import PGains
from systems.boom.studies import tune_p

KP = PGains().kp_v_per_m


def test_default_holds_still_on_measurement2():
    """The limit cycle is gone: the rest window before the sine (25-30 s) of the full run."""
    r = tune_p.evaluate_run(KP, "measurement2", 0)
    assert r["window_s"] == [25.0, 30.0]
    assert r["finite"] and r["in_stroke"]
    assert r["valve_rms_v"] <= 0.1
    assert r["piston_speed_rms_m_s"] <= 5e-3
    assert r["at_rest"]


def test_rest_check_catches_the_old_limit_cycle():
    """800 V/m (the old default) on measurement 2: ~1.4 V and ~0.2 m/s RMS at 17 Hz while holding."""
    r = tune_p.evaluate_run(800.0, "measurement2", 0, duration_s=30.0)
    assert r["finite"]
    assert r["valve_rms_v"] > 1.0 and r["piston_speed_rms_m_s"] > 0.1
    assert not r["at_rest"]


@pytest.mark.parametrize("scenario, duration_s", [("measurement1", None), ("payload", 30.0)])
def test_default_holds_still_on_representative_runs(scenario, duration_s):
    r = tune_p.evaluate_run(KP, scenario, 0, duration_s=duration_s)
    assert r["at_rest"], r


def test_linearisation_admits_exactly_the_default_on_the_grid():
    """Step 2 on every grid candidate: the default is damped everywhere, its neighbours are not."""
    assert KP in tune_p.CANDIDATES_V_PER_M
    checks = {k: tune_p.linear_check(k) for k in tune_p.CANDIDATES_V_PER_M}
    stable = [k for k, c in checks.items() if c["stable"]]
    assert stable == [KP]
    i = tune_p.CANDIDATES_V_PER_M.index(KP)
    below, above = checks[tune_p.CANDIDATES_V_PER_M[i - 1]], checks[tune_p.CANDIDATES_V_PER_M[i + 1]]
    assert below["first_mode_min_damping_ratio"] < 0.0 < checks[KP]["first_mode_min_damping_ratio"]
    assert above["second_mode_min_damping_ratio"] < 0.0 < checks[KP]["second_mode_min_damping_ratio"]
    # The old default: the second mode (~17 Hz) grows, as in the simulated limit cycle.
    old = checks[800.0]
    assert old["second_mode_min_damping_ratio"] < -0.01 and 15.0 < old["mode_hz"] < 20.0


def _row(kp, at_rest, linear_stable, objective):
    return {"kp_v_per_m": kp, "at_rest": at_rest, "linear_stable": linear_stable,
            "admissible": at_rest and linear_stable is not False, "objective_deg": objective,
            "measurement1": None, "scenarios": {}, "linear": None, "runs": []}


def test_selection_rule_on_a_candidate_table():
    rows = [
        _row(100.0, True, False, 1.5),
        _row(200.0, True, True, 0.76),
        _row(210.0, True, True, 0.76),   # tie: the smaller gain wins
        _row(300.0, True, False, 0.5),   # at rest, but the sliding loop is unstable
        _row(800.0, False, False, 0.19),  # limit cycle
        _row(900.0, False, None, math.inf),  # diverged
    ]
    assert tune_p.select(rows) == 200.0
    assert tune_p.select(rows, require_linear=False) == 300.0
    assert tune_p.select([_row(150.0, True, True, 1.0), _row(120.0, True, True, 0.9)]) == 120.0
    assert tune_p.select([_row(800.0, False, True, 0.2)]) is None
    assert tune_p.select([]) is None
    # A table evaluated without step 2 selects nothing under the full criterion.
    assert tune_p.select([_row(200.0, True, None, 0.7)]) is None


def test_report_is_strict_json():
    rows = [_row(200.0, True, True, 0.76), _row(900.0, False, None, math.inf)]
    rows[1]["scenarios"] = {"measurement2": {"valve_rms_v": math.nan, "piston_speed_rms_m_s": math.inf,
                                              "at_rest": False, "seeds": [0]}}
    text = json.dumps(tune_p.report(rows), allow_nan=False)
    doc = json.loads(text)
    assert doc["selected_kp_v_per_m"] == 200.0
    assert doc["candidates"][1]["objective_deg"] is None
    assert doc["candidates"][1]["scenarios"]["measurement2"]["valve_rms_v"] is None


@pytest.mark.slow
def test_full_procedure_selects_the_shipped_default(capsys):
    """``python -m systems.boom.studies.tune_p --json``: every scenario and seed (~8 min on one core)."""
    assert tune_p.main(["--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["selected_kp_v_per_m"] == KP
    rows = {r["kp_v_per_m"]: r for r in doc["candidates"]}
    assert rows[KP]["admissible"] and not rows[800.0]["at_rest"]
    for sc in tune_p.SCENARIOS:
        assert sorted(rows[KP]["scenarios"][sc]["seeds"]) == list(tune_p.SEEDS)
