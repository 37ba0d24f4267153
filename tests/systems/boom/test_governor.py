"""The boom's reference governor (systems/boom/scenarios.py, issue 26): right for every controller.

Right means, over the whole run of measurements 2-4 at the governed amplitude: no cavitation refill and
no relief spill (the actuator's own volume counters), both chambers above the cavitation floor and at
most the supply pressure.  P's 1 Hz case (the one that failed with the VDC-calibrated margin: −0.91 bar,
211.7 bar) runs by default; the others are slow.
"""

from __future__ import annotations

import math
import warnings

import pytest

from systems.boom.options import PathOptions
from systems.boom.scenarios import GOVERNOR_MARGINS, governor_margin


def _run(scenario: str, controller: str, **options):
    from scenarios.runner import RunConfig, run

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return run(RunConfig(scenario, controller=controller, write=False, record=False, options=options)).metrics


def _assert_clean(m: dict) -> None:
    import hydraulics

    hyd = hydraulics.HydraulicsParams()
    floor_bar = hyd.fluid.cavitation_pressure_pa / 1e5
    supply_bar = hyd.supply.supply_pressure_pa / 1e5
    assert m["cavitation_refill_m3"] == 0.0
    assert m["relief_spill_m3"] == 0.0
    # a bar of room above the floor, the supply as the ceiling
    assert min(m["min_p_a_bar"], m["min_p_b_bar"]) > floor_bar + 1.0
    assert max(m["peak_p_a_bar"], m["peak_p_b_bar"]) <= supply_bar


def test_margins_per_controller_and_option():
    assert governor_margin(PathOptions(), "vdc") == GOVERNOR_MARGINS["vdc"]["pressure"]
    assert governor_margin(PathOptions(), "vdc", "command") == GOVERNOR_MARGINS["vdc"]["command"]
    # a mechanism without its own margin gets the smaller one
    assert governor_margin(PathOptions(), "vdc", "stroke") == min(GOVERNOR_MARGINS["vdc"].values())
    assert governor_margin(PathOptions(), "p") == GOVERNOR_MARGINS["p"]["pressure"]
    assert governor_margin(PathOptions(governor_margin=0.8), "p") == 0.8
    with pytest.raises(ValueError, match="no governor margin for controller 'lqr'"):
        governor_margin(PathOptions(), "lqr")
    for bad in (0.0, 1.5, float("nan"), True):
        with pytest.raises(ValueError, match="governor_margin"):
            PathOptions(governor_margin=bad)


def test_pure_sine_model_binds_where_the_plant_does():
    """The governor's model (pure numpy, fast): cavitation/pressure at 1 Hz, the valve command at 10 Hz,
    and the 1 Hz limit below the former FE model's 1.13° (the plant's first mode sits 2 % lower)."""
    import hydraulics
    from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry
    from systems.boom.scenarios import pure_sine_model

    model = pure_sine_model(hydraulics.HydraulicsParams(), ClosedChainGeometry(), BoomParams(), ClosedChainBodies())
    th = math.radians(50.0)
    one, ten = model.max_amplitude(th, 1.0), model.max_amplitude(th, 10.0)
    assert one.limiting == "pressure" and ten.limiting == "command"
    assert 1.0 < math.degrees(one.amplitude_rad) < 1.13


def test_p_at_1hz_is_clean():
    m = _run("measurement2", "p")
    assert m["governor_margin"] == GOVERNOR_MARGINS["p"]["pressure"]
    assert m["governed_amplitude_deg"] == pytest.approx(GOVERNOR_MARGINS["p"]["pressure"] * m["feasible_amplitude_deg"])
    _assert_clean(m)


@pytest.mark.slow
@pytest.mark.parametrize("scenario, controller", [("measurement3", "p"), ("measurement4", "p"),
                                                  ("measurement2", "vdc"), ("measurement3", "vdc"),
                                                  ("measurement4", "vdc")])
def test_governed_sines_are_clean(scenario, controller):
    _assert_clean(_run(scenario, controller))


@pytest.mark.slow
def test_p_margin_is_needed():
    """At the VDC's margin P cavitates at 1 Hz: the per-controller margin is not a formality."""
    m = _run("measurement2", "p", governor_margin=GOVERNOR_MARGINS["vdc"]["pressure"])
    assert m["cavitation_refill_m3"] > 0.0 or m["min_p_a_bar"] < -0.9
