"""The boom's open-loop limit-finder (systems/boom/studies/limits.py) and the feasibility model against it (issue 26).

Default tests: the harmonic fit against an analytic signal, the admissibility verdict of one plant
run (a valve command over 10 V), bad input.  Slow: the trim under a small input, the limits at
0.5-10 Hz (mechanisms, purity), the settle-time convergence, the plant's first clamped mode, the
feasibility model within 3 % of the measured limits, the docs block.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from systems.boom.studies.limits import FREQUENCIES_HZ, LimitFinder


@pytest.fixture(scope="module")
def finder():
    return LimitFinder()


def test_fit_recovers_an_analytic_periodic_signal(finder):
    f = 3.0
    _, t_win, t_end = finder.schedule(f)
    t = np.arange(t_win, t_end, 0.002)
    tau = t - finder.schedule(f)[0]
    w = 2 * math.pi * f
    theta = finder.theta0_rad + 0.001 + 0.02 * np.sin(w * tau + 0.3) + 0.0005 * np.cos(3 * w * tau)
    c = finder._fit({"t": t, "theta": theta}, f, 5)
    assert c[0] == pytest.approx(0.001, abs=1e-12)
    assert math.hypot(c[2], c[3]) == pytest.approx(0.02, rel=1e-10)
    assert math.hypot(c[6], c[7]) == pytest.approx(0.0005, rel=1e-8)
    assert abs(c[4]) + abs(c[5]) < 1e-12


def test_command_over_the_limit_is_inadmissible(finder):
    """A 12 V fundamental at 10 Hz: one plant run, the verdict names the valve command."""
    z = np.zeros(1 + 2 * finder.harmonics(10.0))
    z[1] = 12.0
    s = finder.simulate(z, 10.0)
    sol = finder._solution(0.02, 10.0, z, s, True, 1)
    assert sol.max_command_v > 10.0
    assert "valve command" in sol.violations


@pytest.mark.slow
def test_small_input_holds_the_operating_point(finder):
    """A 0.2 V input at 3 Hz: admissible, the trim keeps the mean within 0.1° of 50°."""
    z = np.zeros(1 + 2 * finder.harmonics(3.0))
    z[1] = 0.2
    s = finder.simulate(z, 3.0)
    sol = finder._solution(0.001, 3.0, z, s, True, 1)
    assert sol.violations == ()
    assert abs(math.degrees(sol.mean_offset_rad)) < 0.1
    assert sol.min_p_a_pa > 0.0 and sol.max_p_b_pa < finder.hydraulics_params.supply.supply_pressure_pa


def test_bad_input_is_refused(finder):
    with pytest.raises(ValueError, match="amplitude_rad"):
        finder.solve(-0.01, 1.0)
    with pytest.raises(ValueError, match="frequency_hz"):
        finder.solve(0.01, 0.0)
    with pytest.raises(ValueError, match="theta0_deg"):
        LimitFinder(theta0_deg=80.0)


@pytest.mark.slow
@pytest.mark.parametrize("frequency_hz, mechanism", [(0.5, "stroke end"), (1.0, "cavitation refill A"),
                                                     (2.0, "cavitation refill A"), (3.0, "valve command"),
                                                     (5.0, "valve command"), (10.0, "valve command")])
def test_limit_and_mechanism(table, frequency_hz, mechanism):
    """The bisection's bracket ≤ 0.5 % wide; the limit's input is a pure sine (distortion < 2 %,
    mean within 0.1°), admissible; just above it the named mechanism breaks."""
    lim = next(r["limit"] for r in table["rows"] if r["frequency_hz"] == frequency_hz)
    assert lim.upper_rad - lim.amplitude_rad <= 0.005 * lim.amplitude_rad
    assert lim.at_limit.admissible
    assert lim.at_limit.distortion < 0.02
    assert abs(math.degrees(lim.at_limit.mean_offset_rad)) < 0.1
    assert mechanism in lim.mechanism


@pytest.mark.slow
def test_settle_time_is_long_enough(finder, monkeypatch):
    """The 1 Hz input near the limit, re-run with 30 s instead of 10 s to settle: the fundamental moves < 0.3 %."""
    import systems.boom.studies.limits as limits

    sol, z, _ = finder.solve(math.radians(1.0), 1.0)
    assert sol.converged
    c10 = finder._fit(finder.simulate(z, 1.0), 1.0, 5)
    monkeypatch.setattr(limits, "_SETTLE_S", 30.0)
    c30 = finder._fit(finder.simulate(z, 1.0), 1.0, 5)
    a10, a30 = math.hypot(c10[2], c10[3]), math.hypot(c30[2], c30[3])
    assert abs(a10 - a30) < 0.003 * a30


@pytest.mark.slow
def test_plant_first_mode_constant(finder):
    """PLANT_MODE1_FREQUENCY_HZ is what the plant's tip response at 1 Hz says (within 0.2 %)."""
    from systems.boom.studies.feasibility import PLANT_MODE1_FREQUENCY_HZ
    from systems.boom.studies.limits import plant_mode1_frequency_hz

    assert plant_mode1_frequency_hz(finder) == pytest.approx(PLANT_MODE1_FREQUENCY_HZ, rel=2e-3)


@pytest.fixture(scope="module")
def table():
    """The docs' limits rows (systems.boom.docs.limits_rows: the limit-finder at every frequency, ~440 runs)."""
    from systems.boom.docs import limits_rows

    return limits_rows()


@pytest.mark.slow
def test_feasibility_model_within_3_percent_of_the_plant(table):
    """The governor's model (systems.boom.scenarios.pure_sine_model) against the limit-finder at every
    frequency of the issue's table: within 3 %, the same mechanism (cavitation/pressure, valve command, stroke)."""
    kinds = {"pressure": ("cavitation", "relief"), "command": ("valve command",), "stroke": ("stroke end",)}
    assert [r["frequency_hz"] for r in table["rows"]] == list(FREQUENCIES_HZ)
    for r in table["rows"]:
        assert r["model_deg"] == pytest.approx(r["measured_deg"], rel=0.03), r
        assert any(k in r["mechanism"] for k in kinds[r["model_limiting"]]), r


@pytest.mark.slow
def test_docs_limits_block_is_current(table):
    from pathlib import Path

    from systems.boom.docs import limits_table

    page = (Path(__file__).resolve().parents[3] / "docs" / "boom.md").read_text(encoding="utf-8")
    start = page.index("<!-- generated:boom:limits")
    body = page[page.index("-->", start) + 3:page.index("<!-- /generated:boom:limits -->")]
    assert body.strip() == limits_table(table).strip()


def test_command_line_help(capsys):
    from systems.boom.studies.limits import main

    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    assert "--identify" in capsys.readouterr().out
