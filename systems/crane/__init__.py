"""Seed 001: the two-cylinder heavy-duty hydraulic crane with force-sensorless contact force/motion VDC.

The system's folder holds its wiring; its components live in the
project's component packages: the parameters in :mod:`systems.crane.params` (what
the paper gives and the documented reconstruction), the MuJoCo model in
:mod:`systems.crane.model` (two triangles closed by equalities, a sprung plate), the
hydraulics in :mod:`hydraulics` (one actuator per cylinder), the controller
in :mod:`systems.crane.controllers.vdc` (seed 001's VDC equation by equation).

========================  ============================================
module                    what
========================  ============================================
``signals``               the signal table, CLI summary, body entities
``plant``                 :class:`CranePlant` (MuJoCo + two hydraulic actuators + plate law)
``sensors``               encoders and 25 MPa pressure transmitters
``controllers``           run settings of ``vdc`` and a factory
``options``               the plant's and the scenarios' run options
``scenarios``             the experiments of Sec. VI (Figs. 8, 10-12) and free motion
``metrics``               Table II quantities, X error, estimate error, bounce, chatter
``linear``                the ``eig`` case ``crane`` (open loop)
``docs``                  its page's tables (Table II measured vs paper, force ramps)
========================  ============================================
"""

from __future__ import annotations

from scenarios.system import Linearization, Scenario, SweepDefaults, System, lazy
from systems.crane.options import ContactOptions, CranePlantOptions, FreeMotionOptions
from systems.crane.signals import BODY_ENTITIES, METRICS, SIGNALS

_SCENARIOS = "systems.crane.scenarios"
_DOCS = "systems.crane.docs"

SYSTEM = System(
    name="crane",
    summary="two-cylinder hydraulic crane in contact, force-sensorless force/motion VDC (seed 001)",
    signals=SIGNALS,
    metrics=METRICS,
    scenarios=(
        Scenario("crane-force-ramp", "stationary, contact force 0 → f_max (−8 kN) in ramp_s = 1/2/4 s (seed 001 Fig. 8)",
                 lazy(_SCENARIOS, "force_ramp"), ContactOptions),
        Scenario("crane-constrained-motion",
                 "f_max (option f_max_n) in 2 s, 0.5 m along X of {C} in 5 s holding it, back to 0 in 7-9 s "
                 "(Figs. 10-12, Table II)", lazy(_SCENARIOS, "constrained_motion"), ContactOptions),
        Scenario("crane-free-motion", "no contact: the foot travels 0.5 m along X in 5 s, Y held",
                 lazy(_SCENARIOS, "free_motion"), FreeMotionOptions),
    ),
    controllers=("vdc",),
    plant_options=CranePlantOptions,
    settings=lazy("systems.crane.controllers", "default_settings"),
    gain_sets=("paper", "fixed"),
    body_entities=BODY_ENTITIES,
    camera="+y",
    docs={"crane:table2": lazy(_DOCS, "table2"), "crane:force-ramps": lazy(_DOCS, "force_ramps"),
          "crane:friction": lazy(_DOCS, "friction_table"),
          "crane:models": lazy(_DOCS, "models_table"),
          "crane:reflection": lazy(_DOCS, "reflection_table"), "crane:noise": lazy(_DOCS, "noise_table"),
          "crane:section": lazy(_DOCS, "section"), "crane:seeds": lazy(_DOCS, "seeds_table"),
          "crane:margins": lazy(_DOCS, "margins_table")},
    scene_name="Crane and plate (x-z plane, side view)",
    slow_docs={"crane:models": "tests/layout/test_slow_docs.py (slow): six 9-s runs",
               "crane:seeds": "tests/layout/test_slow_docs.py (slow): 36 9-s and eight 7-s runs",
               "crane:margins": "tests/layout/test_slow_docs.py (slow): seven 9-s runs",
               "crane:friction": "tests/layout/test_slow_docs.py (slow): six 9-s and two 7-s runs"},
    linearizations=(
        Linearization("crane", "the crane at the contact start pose, valves at 0 V (open loop)",
                      lazy("systems.crane.linear", "open_loop")),
    ),
    gym=lazy("systems.crane.metrics", "gym_spec"),
    sweep=SweepDefaults(objective="rms_x_error_mm"),
)
