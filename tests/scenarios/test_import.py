"""Start-up (issue 12): importing the package and the CLI loads none of what only a run needs.

Module-set checks in a fresh interpreter, not timings (the times are
reported by ``python -m scenarios bench --json``, ``import_time``).
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

#: What a run needs and a start-up must not pay for.
HEAVY = ("mujoco", "scipy.signal", "scipy.optimize", "rerun", "dask", "distributed", "matplotlib", "cma")


def _modules_after(code: str) -> set[str]:
    """``sys.modules`` of a fresh interpreter after running ``code``."""
    probe = f"{code}\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    return set(json.loads(out.stdout.splitlines()[-1]))


def _heavy(modules: set[str]) -> list[str]:
    return sorted(m for m in modules if any(m == h or m.startswith(h + ".") for h in HEAVY))


def test_import_scenarios_loads_nothing_heavy():
    assert _heavy(_modules_after("import scenarios")) == []


def test_import_the_cli_and_build_its_parser_loads_nothing_heavy():
    """The CLI module and its whole parser (every sub-command's arguments)."""
    assert _heavy(_modules_after("import scenarios.cli as c\nc.build_parser()")) == []


def test_import_the_bench_module_loads_nothing_heavy():
    assert _heavy(_modules_after("import scenarios.bench")) == []


def test_list_command_loads_nothing_heavy():
    code = ("import contextlib, io\nfrom scenarios.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n    main(['list'])")
    assert _heavy(_modules_after(code)) == []


#: What no run needs (issue 28): the batch filters' scipy.signal, the FE reference's ODE solver; nor,
#: without a recording, Rerun.
NOT_ON_THE_RUN_PATH = ("scipy.signal", "scipy.integrate", "fem.simulate", "fem.analytic", "rerun", "dask",
                       "distributed", "matplotlib", "tqdm")


def test_a_run_loads_neither_scipy_signal_nor_the_fe_solvers():
    """``scenarios run measurement1 --no-record`` (the headline scenario, 0.05 s, nothing written)."""
    code = ("import contextlib, io, tempfile\nfrom scenarios.cli import main\n"
            "with tempfile.TemporaryDirectory() as d, contextlib.redirect_stdout(io.StringIO()):\n"
            "    assert main(['run', 'measurement1', '--duration', '0.05', '--no-record', '--no-progress',"
            " '--out', d + '/r']) == 0")
    loaded = _modules_after(code)
    assert "systems.boom.controllers.vdc" in loaded  # the run did build the VDC
    assert sorted(m for m in loaded if any(m == h or m.startswith(h + ".") for h in NOT_ON_THE_RUN_PATH)) == []


def test_fem_imports_its_parts_when_used():
    code = "import fem\nassert 'fem.simulate' not in __import__('sys').modules\nfem.simulate_rotating\nfem.analytic"
    loaded = _modules_after(code)
    assert {"fem.simulate", "fem.analytic"} <= loaded
    import fem

    assert all(hasattr(fem, name) for name in fem.__all__)
    assert callable(fem.state_space)  # the function, not its submodule
