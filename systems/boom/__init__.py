"""The thesis boom (Mäkinen 2016): hydraulic cylinder, closed chain, flexible boom, VDC.

The system's folder holds its wiring; its components live in the project's
component packages: the MuJoCo model in :mod:`mjcf.model`, the hydraulics in
:mod:`hydraulics`, the controller in :mod:`vdc`, the P baseline in
:mod:`control.boom_p`, the parameters in :mod:`params`.

========================  ============================================
module                    what
========================  ============================================
``signals``               the signal table, CLI summary, body entities
``plant``                 :class:`BoomPlant` (MuJoCo + hydraulics)
``sensors``               encoder, IMUs, pressure transducers
``controllers``           the run settings of the VDC and the P baseline
``options``               the plant's and the scenarios' run options
``scenarios``             scenario setups and their metrics (``metrics``)
``linear``                the ``eig`` cases
========================  ============================================
"""

from __future__ import annotations

from scenarios.signals import Signal
from scenarios.system import Linearization, Scenario, System, lazy
from systems.boom.signals import BODY_ENTITIES, BODY_PATTERNS, METRICS, SIGNALS


_SCENARIOS = "systems.boom.scenarios"


def _scenarios() -> tuple[Scenario, ...]:
    from systems.boom.options import BoomPlantOptions, FreeVibrationOptions, PathOptions, ValveStepOptions

    return (
        Scenario("measurement1",
                 "fast path 22.68° → 50° in 3 s (thesis Fig. 6.1; options transition_s, path_order), hold 9 s",
                 lazy(_SCENARIOS, "measurement1"), PathOptions),
        Scenario("measurement2", "path 22.68° → 50° in 10 s, then a 2° / 1 Hz sine from t = 30 s (41 s), governed",
                 lazy(_SCENARIOS, "measurement2"), PathOptions),
        Scenario("measurement3", "as measurement2 with a 3 Hz sine (thesis Appendix C)", lazy(_SCENARIOS, "measurement3"),
                 PathOptions),
        Scenario("measurement4", "as measurement2 with a 10 Hz sine (thesis Appendix D)", lazy(_SCENARIOS, "measurement4"),
                 PathOptions),
        Scenario("payload", "measurement2 with a 50 % heavier tip load than the controller's model",
                 lazy(_SCENARIOS, "payload"), PathOptions),
        Scenario("valve-step", "open loop from mid-stroke: +u until steady speed, 0 (hold), -u",
                 lazy(_SCENARIOS, "valve_step"), ValveStepOptions, closed_loop=False),
        Scenario("free-vibration",
                 "boom held at mid-stroke, valve closed, released from a static shape under an extra tip force",
                 lazy(_SCENARIOS, "free_vibration"), FreeVibrationOptions, closed_loop=False),
    ), BoomPlantOptions


_SCENARIOS, _PLANT_OPTIONS = _scenarios()


def _tip_height_about_final(series):
    """True tip height about its mean over the run's last second (m); NaN beyond ±25 mm (the path's travel)."""
    import numpy as np

    t, z = series["t"], series["tip_z_world"]
    residual = z - np.mean(z[t >= t[-1] - 1.0])
    return np.where(np.abs(residual) <= 0.025, residual, np.nan)


# The figure's bottom row (python -m scenarios.plot): the residual vibration about the final tip height.
_PLOT_SIGNALS = (Signal("tip_z_about_final", "m", "true tip height about its final value", "derived", csv=False,
                        tab="Residual vibration", view="Tip height − final [mm]", label="true", plot_unit="mm",
                        plot_scale=1e3, formula=_tip_height_about_final),)

SYSTEM = System(
    name="boom",
    summary="hydraulic flexible boom with a closed-chain cylinder drive (thesis, Mäkinen 2016)",
    signals=SIGNALS,
    metrics=METRICS,
    scenarios=_SCENARIOS,
    controllers=("vdc", "p"),
    plant_options=_PLANT_OPTIONS,
    settings=lazy("systems.boom.controllers", "default_settings"),
    gain_sets=("thesis", "tuned"),
    derivative_schemes=("printed", "regularised"),
    adaptive_controllers=("vdc",),
    docs={"boom:results": lazy("systems.boom.docs", "results_table"),
          "boom:derivatives": lazy("systems.boom.docs", "derivatives_table"),
          "boom:feasibility": lazy("systems.boom.docs", "feasibility_table"),
          "boom:payload": lazy("systems.boom.docs", "payload_table"),
          "boom:adaptation-groups": lazy("systems.boom.docs", "adaptation_groups_table"),
          "boom:modes": lazy("systems.boom.docs", "modes_table"),
          "boom:convergence": lazy("systems.boom.docs", "convergence_table")},
    body_entities=BODY_ENTITIES,
    body_patterns=BODY_PATTERNS,
    camera="+y",
    scene_name="Boom (x-z plane)",
    plot_signals=_PLOT_SIGNALS,
    linearizations=(Linearization("boom", "the boom held at mid-stroke, valve at null (P baseline closed loop)",
                                  lazy("systems.boom.linear", "build")),),
)
