"""Seed 002: the KUKA 361 six-joint arm in hybrid motion/force contact, VDC with a wrist force sensor.

The parameters in :mod:`systems.kuka.params` (the paper's, KU Leuven's published
data of the same robot, and the documented reconstruction fitted by
:mod:`systems.kuka.studies.fit_inertia` to the identified model of
:mod:`systems.kuka.identified`), the MuJoCo model in :mod:`systems.kuka.model`,
the drives in :mod:`systems.kuka.plant`, the controllers in
:mod:`systems.kuka.controllers` (``vdc``: seed 002's; ``pd``: joint PD).

==================  ==========================================================
module              what
==================  ==========================================================
``params``          links, drives, end-effector, plate, spring, sensors
``identified``      the published identified joint-space model (the reference)
``model``           the MJCF: six links, the end-effector with three balls, the plate
``plant``           :class:`KukaPlant`: MuJoCo + current-controlled drives, contact truth
``sensors``         encoders, velocity estimate, the wrist F/T sensor
``task``            :class:`KukaTask`: force and motion references (the controller's view)
``controllers``     ``vdc`` and ``pd`` settings and factory
``options``         plant and scenario options
``signals``         the signal table, CLI summary, body entities
``scenarios``       Figs. 2-6 and a free motion
``metrics``         touch-down, bounce, force and position errors, incline timing
==================  ==========================================================
"""

from __future__ import annotations

from scenarios.system import Scenario, SweepDefaults, System, lazy
from systems.kuka.options import (ForceRegulationOptions, FreeMotionOptions, HybridOptions, InclinedOptions,
                                  KukaPlantOptions)
from systems.kuka.signals import BODY_ENTITIES, METRICS, SIGNALS

_SCENARIOS = "systems.kuka.scenarios"

SYSTEM = System(
    name="kuka",
    summary="KUKA 361 six-joint arm, hybrid motion/force VDC against a steel plate (seed 002)",
    signals=SIGNALS,
    metrics=METRICS,
    scenarios=(
        Scenario("kuka-force-regulation", "approach at A_f·F_d, 20 N, a step to 30 N and a ramp to 20 N (Fig. 2)",
                 lazy(_SCENARIOS, "force_regulation"), ForceRegulationOptions),
        Scenario("kuka-hybrid", "40 N, then 30 mm/s along Y over 20-27 s holding force and moments (Figs. 3-4)",
                 lazy(_SCENARIOS, "hybrid"), HybridOptions),
        Scenario("kuka-inclined", "as kuka-hybrid on a plate tilted 5.5° about X, unknown to the controller "
                 "(Figs. 5-6)", lazy(_SCENARIOS, "hybrid"), InclinedOptions),
        Scenario("kuka-free-motion", "a quintic point-to-point joint move without contact (joint PD, sanity)",
                 lazy(_SCENARIOS, "free_motion"), FreeMotionOptions),
    ),
    controllers=("vdc", "pd"),
    plant_options=KukaPlantOptions,
    settings=lazy("systems.kuka.controllers", "settings"),
    gain_sets=("default", "fig2", "fig3", "fig5"),
    body_entities=BODY_ENTITIES,
    camera="+y",
    scene_name="KUKA 361 and plate (x-z plane, side view)",
    gym=lazy("systems.kuka.metrics", "gym_spec"),
    sweep=SweepDefaults(objective="steady_force_error_n"),
    docs={"kuka:links": lazy("systems.kuka.docs", "links_table"),
          "kuka:dynamics": lazy("systems.kuka.docs", "dynamics_table")},
)
