"""The project's layering: what may import what, and the framework knows no system.

* The components (``fem``, ``hydraulics``, ``motors``, ``vdc``, ``mjcf``) and
  the framework (``scenarios``) import no system; only the registry names the
  system packages (that is its job).  Controllers and actuator models
  (``hydraulics``, ``motors``, ``vdc``, every system's ``controllers``) never
  import mujoco: they see the plant only through measurement records.
* No system imports another; the import graph between project modules has no
  cycle at module level.
* The generic ``scenarios`` modules name no system: no boom, cart-arm or crane
  joint, body, signal or module in their code.
* No module is over :data:`MAX_LINES` lines unless :data:`LONG_MODULES` says why.

Systems are discovered (every ``systems/<name>/__init__.py``), not listed.
"""

from __future__ import annotations

import ast
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]

COMPONENTS = ("fem", "hydraulics", "motors", "vdc", "mjcf", "scenarios")
NO_MUJOCO = ("hydraulics", "motors", "vdc")
SYSTEMS = sorted(p.parent.name for p in (ROOT / "systems").glob("*/__init__.py"))
#: Words that belong to one system (its names, joints, signals, modules).
SYSTEM_WORDS = ("boom", "piston", "valve", "hydraulic", "cart", "arm", "theta", "tip_", "vdc", "crane", "jib")
#: The generic framework modules checked for system words (front ends a helper is making generic join as they are).
GENERIC = ("protocols", "loop", "signals", "system", "recording", "runner", "output", "linearize", "registry", "cli",
           "docs", "metrics", "mjc", "_csvformat", "gym", "sweep", "tune", "parameters", "render", "plot",
           "framing", "replay", "bench", "numerics")

MAX_LINES = 500
#: Modules allowed over MAX_LINES, with the reason.
LONG_MODULES = {
    "mjcf/flexible_link.py": "the generic FE-tuned link: layout, hinge tuning and its five steps belong together",
    "scenarios/sweep.py": "spec parsing, Dask execution and the summary of one command",
    "scenarios/bench.py": "the generic timing: instrumented and plain runs, memory and start-up probes, the tables",
    "scenarios/recording.py": "the Rerun recording: entity tree, bulk series and the scene",
    "scenarios/output.py": "atomic run directories, locks and their error texts",
    "scenarios/runner.py": "one run from options to the committed directory",
    "scenarios/cli.py": "the argument parser and its one-line errors",
    "scenarios/gym.py": "the Gymnasium env",
    "scenarios/parameters.py": "the names, types and replacement of every system's options and gains",
    "systems/boom/controllers/vdc/flexible_link.py": "thesis Sec. 5.5's link law (tip law, recursion, root terms, observer and load interfaces) with its packed constants",
    "systems/boom/controllers/vdc/controller.py": "the boom's controller: options, the packing of every subsystem's constants and state, the two paths",
    "vdc/subsystems/closed_chain.py": "thesis Sec. 5.3-5.5's closed chain: configuration, frames, load distribution, internal force and every force vector, one subsystem type",
    "systems/boom/controllers/vdc/observer/load.py": "the tip-load observer of the adaptive controller",
    "systems/boom/studies/feasibility.py": "the boom's open-loop feasibility study",
    "systems/boom/studies/modes.py": "FEM vs MuJoCo study with its tables",
    "systems/boom/model.py": "the boom's MJCF builder",
    "systems/cart_arm/controllers/fl.py": "seed 004's feedback linearisation",
    "systems/cart_arm/controllers/model.py": "seed 004's model equations",
    "systems/cart_arm/controllers/eigenstructure.py": "eigenstructure assignment",
    "systems/cart_arm/studies/fit.py": "the model fit to seed 004's tables",
    "vdc/spatial.py": "the spatial-vector algebra reference",
    "vdc/trajectory.py": "the trajectories as classes and as packed functions the compiled step evaluates",
    "systems/boom/controllers/vdc/adaptive.py": "thesis Sec. 5.7's adaptation: parameter table, drives, projection",
    "hydraulics/actuator.py": "the hydraulic actuator and its sub-step",
}


def _py_files(package: str):
    return sorted((ROOT / package).rglob("*.py"))


def _imports(path: pathlib.Path) -> set[str]:
    """Every module ``path`` imports (dotted, absolute), at any depth of the file."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found.update(f"{node.module}.{a.name}" for a in node.names)
    return found


def _code_without_docs(path: pathlib.Path) -> str:
    """Source without docstrings and comments (prose may mention systems as examples)."""
    text = path.read_text(encoding="utf-8")
    text = re.sub(r'"""[\s\S]*?"""', "", text)
    return "\n".join(line.split("#", 1)[0] for line in text.splitlines())


def test_systems_are_discovered():
    from scenarios.registry import SYSTEM_PACKAGES

    assert len(SYSTEMS) >= 3
    assert {p.split(".")[1] for p in SYSTEM_PACKAGES} == set(SYSTEMS)


@pytest.mark.parametrize("package", COMPONENTS)
def test_components_import_no_system(package):
    for path in _py_files(package):
        if path == ROOT / "scenarios" / "registry.py":
            continue
        bad = {m for m in _imports(path) if m.split(".")[0] == "systems"}
        assert not bad, f"{path.relative_to(ROOT)} imports {sorted(bad)}"


@pytest.mark.parametrize("package", NO_MUJOCO + tuple(f"systems/{s}/controllers" for s in SYSTEMS))
def test_controllers_and_actuators_never_import_mujoco(package):
    for path in _py_files(package):
        assert not {m for m in _imports(path) if m.split(".")[0] == "mujoco"}, f"{path.relative_to(ROOT)} imports mujoco"


@pytest.mark.parametrize("name", SYSTEMS)
def test_no_system_imports_another(name):
    for path in _py_files(f"systems/{name}"):
        others = {m.split(".")[1] for m in _imports(path) if m.startswith("systems.") and m.count(".") >= 1}
        assert others <= {name}, f"{path.relative_to(ROOT)} imports systems {sorted(others - {name})}"


def _module_name(path: pathlib.Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def test_no_import_cycle_at_module_level():
    """Module-level imports between project modules form a DAG (lazy imports inside functions may close loops)."""
    files = [p for pkg in COMPONENTS + ("systems",) for p in _py_files(pkg)]
    names = {_module_name(p): p for p in files}
    graph: dict[str, set[str]] = {}
    for mod, path in names.items():
        deps = set()
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            for t in targets:
                if t in names and t != mod and not mod.startswith(t + "."):
                    deps.add(t)
        graph[mod] = deps
    state: dict[str, int] = {}

    def visit(m, stack):
        state[m] = 1
        for d in graph[m]:
            if state.get(d) == 1:
                raise AssertionError("import cycle: " + " -> ".join(stack[stack.index(d):] + [d]))
            if d not in state:
                visit(d, stack + [d])
        state[m] = 2

    for m in graph:
        if m not in state:
            visit(m, [m])


@pytest.mark.parametrize("module", GENERIC)
def test_generic_scenarios_modules_name_no_system(module):
    code = _code_without_docs(ROOT / "scenarios" / f"{module}.py")
    # the registry's one line per system is its job
    code = re.sub(r"SYSTEM_PACKAGES = \([^)]*\)", "", code).lower()
    for word in SYSTEM_WORDS:
        assert not re.search(rf"(?<![a-z]){word}", code), f"scenarios/{module}.py names {word!r}"


def test_modules_stay_short_or_say_why():
    long = {}
    for pkg in COMPONENTS + ("systems",):
        for path in _py_files(pkg):
            n = len(path.read_text(encoding="utf-8").splitlines())
            rel = str(path.relative_to(ROOT))
            if n > MAX_LINES and rel not in LONG_MODULES:
                long[rel] = n
    assert not long, f"modules over {MAX_LINES} lines without a stated reason: {long}"


@pytest.mark.parametrize("name", SYSTEMS)
def test_every_system_follows_the_folder_pattern(name):
    folder = ROOT / "systems" / name
    for module in ("__init__", "signals", "plant", "sensors", "options", "scenarios", "metrics", "params", "model"):
        assert (folder / f"{module}.py").is_file() or (folder / module / "__init__.py").is_file(), \
            f"systems/{name} lacks {module}"
    assert (folder / "controllers.py").is_file() or (folder / "controllers" / "__init__.py").is_file()
