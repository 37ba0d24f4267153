"""Seed 003: the flexible slider-crank driven by a PM synchronous servo (Timoshenko connecting rod).

The crank OA is rigid, the connecting rod AB is :mod:`mjcf.pinned_link`'s
segmented link pinned at both moving ends and tuned to the pinned-pinned
Timoshenko FE beam of :mod:`fem.timoshenko`; pin B closes the loop on the
piston by a ``connect`` equality.

==================  =====================================================
module              what
==================  =====================================================
``params``          the paper's parameters with provenance (Sec. 4)
``model``           the MJCF mechanism, the rod's tuning, rigid kinematics
``motor``           the FOC drive as a torque law (ideal or lagged current loop)
``plant``           :class:`SliderCrankPlant`: MuJoCo + drive + the rod's measures
``sensors``         crank encoder and its differenced speed
``trajectories``    constant and trapezoidal crank speed (Sec. 4.1)
``reference``       rigid kinematics and the rod's quasi-static deflection
``controllers``     the open-loop drive (records the reference), the one-mode
                    model and the reaching-law VSC laws (eqs. 28, 30-32)
``options``         plant and scenario options
``signals``         the signal table, CLI summary, body entities
``scenarios``       constant speed, trapezoid (Figs. 6, 7), VSC speed/track (Figs. 8-11)
``metrics``         steady deflection, g1/f1, decay, θ(τ = 150)
``linear``          the ``eig`` case ``slider-crank-rod``
==================  =====================================================
"""

from __future__ import annotations

from scenarios.system import Linearization, Scenario, SweepDefaults, System, lazy
from systems.slider_crank.options import ConstantSpeedOptions, SliderCrankPlantOptions, TrapezoidOptions, VscOptions
from systems.slider_crank.signals import BODY_ENTITIES, BODY_PATTERNS, METRICS, SIGNALS

_SCENARIOS = "systems.slider_crank.scenarios"

SYSTEM = System(
    name="slider-crank",
    summary="flexible slider-crank (Timoshenko rod between moving pins) on a PMSM servo (seed 003)",
    signals=SIGNALS,
    metrics=METRICS,
    # The VSC scenarios first: the front ends' checks run a system's first scenario, whose seed must matter.
    scenarios=(
        Scenario("slider-crank-vsc-speed", "integral VSC (eq. 30) holds dθ/dτ = 0.2, option disturbance (Figs. 8-9)",
                 lazy(_SCENARIOS, "vsc_speed"), VscOptions),
        Scenario("slider-crank-vsc-track", "VSC tracking (eq. 31) of case 1's trapezoid, option disturbance (Figs. 10-11)",
                 lazy(_SCENARIOS, "vsc_track"), VscOptions),
        Scenario("slider-crank-constant-speed", "crank at dθ/dτ = 0.2 (693 rad/s) from θ = 0, τ ≤ 300 (Fig. 6)",
                 lazy(_SCENARIOS, "constant_speed"), ConstantSpeedOptions, closed_loop=False),
        Scenario("slider-crank-trapezoid", "crank speed 0 → 0.2 → 0 (dθ/dτ), case 1 or 2, τ ≤ 300 (Fig. 7)",
                 lazy(_SCENARIOS, "trapezoid"), TrapezoidOptions, closed_loop=False),
    ),
    controllers=("vsc",),
    plant_options=SliderCrankPlantOptions,
    settings=lazy("systems.slider_crank.controllers", "settings"),
    gain_sets=("paper",),
    gym=lazy("systems.slider_crank.metrics", "gym_spec"),
    # Tuning minimises the rod's first modal amplitude: the paper's aim (steady for the speed law, whole run for tracking).
    sweep=SweepDefaults(objective="peak_g1"),
    body_entities=BODY_ENTITIES,
    body_patterns=BODY_PATTERNS,
    camera="-z",
    scene_name="Slider-crank (x-y plane, top view)",
    linearizations=(
        Linearization("slider-crank-rod", "at rest at θ = 0, i_q* = 0 (open loop): the rod's bending modes",
                      lazy("systems.slider_crank.linear", "build")),
    ),
)
