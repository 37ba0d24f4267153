"""The thesis boom (Mäkinen 2016): hydraulic cylinder, closed chain, flexible boom, VDC.

The system's folder holds its wiring; its components live in the project's
component packages: the MuJoCo model in :mod:`systems.boom.model`, the hydraulics in
:mod:`hydraulics`, the controller in :mod:`vdc`, the P baseline in
:mod:`systems.boom.controllers.p`, the parameters in :mod:`params`.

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
from scenarios.system import Command, Linearization, Scenario, SweepDefaults, System, lazy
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

#: Measurement goals of a sweep or tune spec that gives none (thesis measurement 1, as
#: ``systems.boom.studies.tune_vdc`` checks them): metric -> bounds.
SWEEP_GOALS = {
    "final_boom_angle_error_deg": {"abs_max": 0.1},
    "residual_tip_vibration_p2p_mm": {"max": 3.5},
    "valve_saturation_fraction": {"max": 0.0},
    "finite": {"equals": True},
    "x_min_m": {"min": -0.001},
    "x_max_m": {"max": 0.301},
    "min_p_a_bar": {"min": 0.0},
    "min_p_b_bar": {"min": 0.0},
    "peak_p_a_bar": {"max": 230.0},
    "peak_p_b_bar": {"max": 230.0},
}

#: The sweep's names of the plant perturbations (BoomPlantOptions fields) by what they perturb.
SWEEP_ALIASES = {
    "plant.structural_damping_scale": "plant.damping_scale",
    "hydraulics.supply_pressure_pa": "plant.supply_pressure_pa",
    "hydraulics.bulk_modulus_pa": "plant.bulk_modulus_pa",
    "hydraulics.friction_scale": "plant.friction_scale",
    "hydraulics.dead_volume_scale": "plant.dead_volume_scale",
    "geometry.l1_m": "plant.l1_m",
    "geometry.l2_m": "plant.l2_m",
}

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
          "boom:limits": lazy("systems.boom.docs", "limits_table"),
          "boom:payload": lazy("systems.boom.docs", "payload_table"),
          "boom:adaptation-groups": lazy("systems.boom.docs", "adaptation_groups_table"),
          "boom:modes": lazy("systems.boom.docs", "modes_table"),
          "boom:convergence": lazy("systems.boom.docs", "convergence_table")},
    body_entities=BODY_ENTITIES,
    body_patterns=BODY_PATTERNS,
    camera="+y",
    scene_name="Boom (x-z plane)",
    reads_settings_files=True,
    plot_signals=_PLOT_SIGNALS,
    slow_docs={"boom:payload": "tests/systems/boom/vdc/test_payload_sweep.py (slow)",
               "boom:adaptation-groups": "tests/systems/boom/vdc/test_payload_sweep.py (slow)",
               "boom:limits": "tests/systems/boom/test_limits.py (slow)"},
    commands=(Command("boom-modes", "FEM vs MuJoCo on the textbook clamped-free beam",
                      lazy("systems.boom.commands", "modes_arguments"), lazy("systems.boom.commands", "modes")),
              Command("describe", "describe the default model as built",
                      lazy("systems.boom.commands", "describe_arguments"), lazy("systems.boom.commands", "describe"))),
    linearizations=(Linearization("boom", "the boom held at mid-stroke, valve at null (P baseline closed loop)",
                                  lazy("systems.boom.linear", "build")),),
    gym=lazy("systems.boom.metrics", "gym_spec"),
    bench=lazy("systems.boom.studies.speed", "bench_spec"),
    sweep=SweepDefaults(aliases=SWEEP_ALIASES, goals=SWEEP_GOALS, objective="tip_rms_error_mm",
                        table_metrics=(("final_boom_angle_error_deg", "final err (°)"),
                                       ("residual_tip_vibration_p2p_mm", "residual vib. (mm)"))),
)
