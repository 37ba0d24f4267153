"""The project's layering: what may import what, and the loop knows no system.

* Components (``params``, ``fem``, ``hydraulics``, ``motors``, ``vdc``,
  ``control``) never import ``scenarios`` or ``systems``; controllers and
  actuator models never import mujoco (they see the plant only through
  measurement records / the state they are handed).
* The generic part of ``scenarios`` (protocols, loop, signals, system,
  recording, runner, output, linearize, registry) names no system: no boom
  or cart-arm joint, body, signal or module.
"""

from __future__ import annotations

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]

COMPONENTS = ("params", "fem", "hydraulics", "motors", "vdc", "control")
NO_MUJOCO = ("hydraulics", "motors", "vdc", "control")
GENERIC = ("protocols", "loop", "signals", "system", "recording", "runner", "output", "linearize", "registry")
#: Words that belong to one system (its names, joints, signals, modules).
SYSTEM_WORDS = ("boom", "piston", "valve", "hydraulic", "cart", "arm", "theta", "tip_", "vdc")


def _imports(path: pathlib.Path) -> set[str]:
    text = path.read_text(encoding="utf-8")
    found = set(re.findall(r"^\s*import\s+([\w.]+)", text, flags=re.M))
    found |= set(re.findall(r"^\s*from\s+([\w.]+)\s+import", text, flags=re.M))
    return {name.split(".")[0] for name in found}


def _code_without_docs(path: pathlib.Path) -> str:
    """Source without docstrings and comments (prose may mention systems as examples)."""
    text = path.read_text(encoding="utf-8")
    text = re.sub(r'"""[\s\S]*?"""', "", text)
    return "\n".join(line.split("#", 1)[0] for line in text.splitlines())


@pytest.mark.parametrize("package", COMPONENTS)
def test_components_do_not_import_upward(package):
    for path in (ROOT / package).rglob("*.py"):
        bad = _imports(path) & {"scenarios", "systems"}
        assert not bad, f"{path.relative_to(ROOT)} imports {bad}"


@pytest.mark.parametrize("package", NO_MUJOCO)
def test_controllers_and_actuators_never_import_mujoco(package):
    for path in (ROOT / package).rglob("*.py"):
        assert "mujoco" not in _imports(path), f"{path.relative_to(ROOT)} imports mujoco"


@pytest.mark.parametrize("module", GENERIC)
def test_generic_scenarios_modules_name_no_system(module):
    path = ROOT / "scenarios" / f"{module}.py"
    code = _code_without_docs(path).lower()
    for word in SYSTEM_WORDS:
        # the registry lists the system packages by name: that is its job
        if module == "registry" and word in ("boom", "cart", "arm"):
            continue
        assert not re.search(rf"(?<![a-z]){word}", code), f"scenarios/{module}.py names {word!r}"


def test_every_system_follows_the_folder_pattern():
    from scenarios.registry import SYSTEM_PACKAGES, SYSTEMS

    for package in SYSTEM_PACKAGES:
        folder = ROOT / package.replace(".", "/")
        for module in ("__init__", "signals", "plant", "sensors", "options", "controllers", "scenarios", "linear"):
            assert (folder / f"{module}.py").is_file(), f"{package} lacks {module}.py"
    assert set(SYSTEMS) == {"boom", "cart-arm", "crane"}
