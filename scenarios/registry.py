"""The registry: every system and every scenario by name.  Importing builds nothing.

Systems are the packages listed in :data:`SYSTEM_PACKAGES`; each defines
``SYSTEM`` (:class:`scenarios.system.System`) in its ``__init__``.  Adding a
system is one line here plus its folder.
"""

from __future__ import annotations

import importlib

from scenarios.system import Scenario, System

#: One package per system (``systems/<name>/``), in the order ``list`` shows them.
SYSTEM_PACKAGES = ("systems.boom", "systems.cart_arm", "systems.crane", "systems.kuka", "systems.pendulum",
                   "systems.slider_crank")


def _load() -> tuple[dict[str, System], dict[str, Scenario]]:
    systems: dict[str, System] = {}
    scenarios: dict[str, Scenario] = {}
    for package in SYSTEM_PACKAGES:
        system = importlib.import_module(package).SYSTEM
        if system.name in systems:
            raise RuntimeError(f"two systems named {system.name!r}")
        systems[system.name] = system
        for scenario in system.scenarios:
            if scenario.name in scenarios:
                raise RuntimeError(f"scenario {scenario.name!r} is declared by two systems")
            scenarios[scenario.name] = scenario
    return systems, scenarios


SYSTEMS, SCENARIOS = _load()


def system_of(scenario: str) -> System:
    """The system a scenario belongs to (``ValueError`` naming the known ones if unknown)."""
    if scenario not in SCENARIOS:
        raise ValueError(f"unknown scenario {scenario!r}; known: {', '.join(SCENARIOS)}")
    return SYSTEMS[SCENARIOS[scenario].system]


def linearizations() -> dict:
    """``eig`` case name → :class:`scenarios.system.Linearization`, over all systems."""
    return {lin.name: lin for system in SYSTEMS.values() for lin in system.linearizations}
