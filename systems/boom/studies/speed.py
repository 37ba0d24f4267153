"""The boom's speed study: the cases of ``python -m scenarios bench --suite`` (docs/speed.md).

:func:`bench_spec` is declared as ``SYSTEM.bench`` (:class:`scenarios.system.BenchSpec`):
measurement 2 with VDC with and without the recording, with P, the open-loop
scenarios, VDC at N = 5, 9, 15 segments; the measurement 2 VDC cases run a
second time as the pure-Python reference (:func:`python_hydraulics`: the
Python hydraulics, hence the plant's sub-steps one by one from Python, and
the controller's Python step); and the compiled hydraulics' cost at start
(:func:`hydraulics_compile_times`: numba's first compilation, then a cached
start) as the suite's own table.  The timing itself is :mod:`scenarios.bench`'s.
"""

from __future__ import annotations

import contextlib

from scenarios.system import BenchCase, BenchSpec, BenchTable

#: The suite's cases, in the order of its table.
SUITE = (
    BenchCase("measurement2 vdc, recording", "measurement2", "vdc", True),
    BenchCase("measurement2 vdc, no recording", "measurement2", "vdc", False),
    BenchCase("measurement2 p, recording", "measurement2", "p", True),
    BenchCase("measurement2 p, no recording", "measurement2", "p", False),
    BenchCase("valve-step (open loop), recording", "valve-step", None, True),
    BenchCase("free-vibration (open loop), recording", "free-vibration", None, True),
    BenchCase("measurement2 vdc, N = 5", "measurement2", "vdc", True, {"segments": 5}),
    BenchCase("measurement2 vdc, N = 9", "measurement2", "vdc", True, {"segments": 9}),
    BenchCase("measurement2 vdc, N = 15", "measurement2", "vdc", True, {"segments": 15}),
)

#: Labels of the :data:`SUITE` cases that are run a second time with the pure-Python hydraulics.
SUITE_PYTHON_HYDRAULICS = ("measurement2 vdc, recording", "measurement2 vdc, no recording")


def _python_controller_step(setup) -> None:
    """The built controller runs its Python step (a VDC controller reads ``compiled_request`` at reset)."""
    if hasattr(setup.controller, "compiled_request"):
        setup.controller.compiled_request = False


@contextlib.contextmanager
def python_hydraulics():
    """While building a plant: its :class:`hydraulics.HydraulicActuator` takes the Python core.

    The plant builds its actuator with the default core (compiled where numba
    is installed); inside this block only, the choice the actuator makes
    (``compiled=`` of :func:`hydraulics.actuator._select_core`) is False, so
    the plant's sub-steps run one by one from Python.  Yields
    :func:`_python_controller_step` for the built setup.
    """
    from unittest import mock

    import hydraulics.actuator as actuator

    select = actuator._select_core
    with mock.patch.object(actuator, "_select_core",
                           lambda p, v, n_max, n_min, compiled: select(p, v, n_max, n_min, False)):
        yield _python_controller_step


#: Run by :func:`hydraulics_compile_times` in a fresh interpreter: the first compiled step.
_COMPILE_PROBE = """
import json, time
def rss_mb():
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * 4096 / 2**20
import numpy
rss0 = rss_mb()
t0 = time.perf_counter()
import hydraulics
act = hydraulics.HydraulicActuator()
t1 = time.perf_counter()
act.step(1.0, 0.1, 0.0, 0.0005)
t2 = time.perf_counter()
print(json.dumps({"compiled": act.compiled, "import_and_build_s": t1 - t0, "first_step_s": t2 - t1,
                  "rss_added_mb": rss_mb() - rss0}))
"""


def hydraulics_compile_times() -> dict:
    """The compiled hydraulics' cost at start: a fresh interpreter's first actuator and step with
    an empty numba cache (``first_run``: numba compiles the kernel and stores it), then again with
    that cache (``cached``: every later run).  ``compiled`` is False where numba is missing;
    ``rss_added_mb``: the resident memory that importing :mod:`hydraulics`, building the actuator
    and its first step add (numba and LLVM, Linux only)."""
    from scenarios.bench import fresh_then_cached

    return fresh_then_cached(_COMPILE_PROBE)


def hydraulics_compile_markdown(hc: dict) -> str:
    """The suite's table of :func:`hydraulics_compile_times` ("" where numba is missing)."""
    if not hc["first_run"]["compiled"]:
        return ""
    lines = ["| compiled hydraulics (fresh interpreter) | numba cache | import + first actuator (s) "
             "| first step (s) | memory added (MB) |",
             "|---|---|---|---|---|"]
    for key, label, cache in (("first_run", "first run on a machine", "empty: compiles"),
                              ("cached", "every later run", "filled")):
        lines.append(f"| {label} | {cache} | {hc[key]['import_and_build_s']:.2f} "
                     f"| {hc[key]['first_step_s']:.3f} | {hc[key].get('rss_added_mb', float('nan')):.0f} |")
    return "\n".join(lines)


def bench_spec() -> BenchSpec:
    """The boom's speed study (``SYSTEM.bench``)."""
    return BenchSpec(
        cases=SUITE,
        interpreted_cases=SUITE_PYTHON_HYDRAULICS,
        interpreted=python_hydraulics,
        interpreted_label=", pure Python (hydraulics, sub-steps, controller)",
        tables=(BenchTable("hydraulics_compile", hydraulics_compile_times, hydraulics_compile_markdown),),
    )
