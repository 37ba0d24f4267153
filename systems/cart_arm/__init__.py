"""Seed 004: a flexible arm (or arm + forearm) on a cart, driven by DC motors.

The system's folder holds its wiring; its components live in the project's
component packages: the parameters in :mod:`systems.cart_arm.params` (Table 4 and
the reconstructions, fitted by ``python -m systems.cart_arm.studies.fit``), the MuJoCo
model in :mod:`systems.cart_arm.model` (the FE-tuned flexible link of
:mod:`mjcf.flexible_link`), the motors in :mod:`motors`, the controllers in
:mod:`systems.cart_arm.controllers.fl` (feedback linearisation, eigenstructure
assignment, PD).

========================  ============================================
module                    what
========================  ============================================
``signals``               the signal table, CLI summary, body entities
``plant``                 :class:`CartArmPlant` (MuJoCo + DC motors)
``sensors``               potentiometers, tachometers, strain gauges
``controllers``           run settings of ``fl`` and ``pd`` and a factory
``options``               the plant's and the maneuvers' run options
``scenarios``             the maneuvers of Figs. 4-5 and their metrics (``metrics``)
``linear``                the ``eig`` cases ``cart-arm`` and ``cart-arm-articulated``
``docs``                  its page's tables (paper tables, closed loop vs targets)
========================  ============================================
"""

from __future__ import annotations

from scenarios.system import Linearization, Scenario, SweepDefaults, System, lazy
from systems.cart_arm.options import CartArmPlantOptions, ManeuverOptions
from systems.cart_arm.signals import BODY_ENTITIES, BODY_PATTERNS, METRICS, SIGNALS


_SCENARIOS = "systems.cart_arm.scenarios"
_LINEAR = "systems.cart_arm.linear"
_DOCS = "systems.cart_arm.docs"

SYSTEM = System(
    name="cart-arm",
    summary="flexible arm(s) on a cart driven by DC motors, feedback linearisation (seed 004)",
    signals=SIGNALS,
    metrics=METRICS,
    scenarios=(
        Scenario("cart-arm-maneuver", "one arm: cart 1.5 m → 0 while the arm turns 60° → 0 (seed 004 Fig. 4)",
                 lazy(_SCENARIOS, "maneuver"), ManeuverOptions),
        Scenario("cart-arm-articulated-pm", "arm + forearm: cart 1.5 m, arms (+60°, −60°) → 0 (Fig. 5a)",
                 lazy(_SCENARIOS, "articulated_pm"), ManeuverOptions),
        Scenario("cart-arm-articulated-mp", "arm + forearm: cart 1.5 m, arms (−60°, +60°) → 0 (Fig. 5b)",
                 lazy(_SCENARIOS, "articulated_mp"), ManeuverOptions),
    ),
    controllers=("fl", "pd"),
    plant_options=CartArmPlantOptions,
    settings=lazy("systems.cart_arm.controllers", "default_settings"),
    gain_sets=("paper",),
    body_entities=BODY_ENTITIES,
    body_patterns=BODY_PATTERNS,
    camera="-z",
    docs={"cart-arm:paper-tables": lazy(_DOCS, "paper_tables"), "cart-arm:closed-loop": lazy(_DOCS, "closed_loop_table"),
          "cart-arm:maneuvers": lazy(_DOCS, "maneuver_table")},
    scene_name="Cart and arms (x-y plane, from above)",
    slow_docs={"cart-arm:maneuvers": "tests/layout/test_slow_docs.py (slow): its maneuver runs"},
    linearizations=(
        Linearization("cart-arm", "one arm at the origin, motors at 0 V (closed loop: fl)",
                      lazy(_LINEAR, "one_arm")),
        Linearization("cart-arm-articulated", "arm + forearm at the origin (closed loop: fl)",
                      lazy(_LINEAR, "articulated")),
    ),
    gym=lazy("systems.cart_arm.metrics", "gym_spec"),
    sweep=SweepDefaults(objective="settling_time_s"),
)
