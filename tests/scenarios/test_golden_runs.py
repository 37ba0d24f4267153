"""Every shipped scenario of every system, run whole: its ``timeseries.csv`` bytes are the references.

The cases come from the registry (every scenario with every controller of its
system, each named gain set other than the default and the adaptive variant
where the system has them), so a new system is covered without an edit here.  The references are
SHA-256 sums per numeric environment (:mod:`scenarios.numerics`): in an
environment that has none the test skips and names the command that records
them, ``python -m pytest -m slow tests/scenarios/test_golden_runs.py --record-references``.
A refactoring that changes no equation must leave every sum as it was.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from scenarios.registry import SYSTEMS

REFERENCES = Path(__file__).parent / "data" / "golden_runs.json"


def cases() -> list[tuple[str, list[str]]]:
    """(label, ``scenarios run`` arguments) of every case."""
    out = []
    for system in SYSTEMS.values():
        for scenario in system.scenarios:
            if not scenario.closed_loop:
                out.append((f"{scenario.name}-open-loop", [scenario.name]))
                continue
            for controller in system.controllers:
                base = [scenario.name, "--controller", controller]
                out.append((f"{scenario.name}-{controller}", base))
                if controller in system.adaptive_controllers:
                    out.append((f"{scenario.name}-{controller}-adapt", base + ["--adapt"]))
                if controller == system.default_controller:  # each named set other than the default
                    default = system.controller_settings(controller)
                    for gains in system.gain_sets:
                        try:
                            other = system.controller_settings(controller, gains)
                        except ValueError:  # a set of another controller
                            continue
                        if other != default:
                            out.append((f"{scenario.name}-{controller}-{gains}", base + ["--gains", gains]))
    return out


def _sha256_of_run(args: list[str], out: Path) -> str:
    from scenarios.cli import main

    assert main(["run", *args, "--no-record", "--no-progress", "--out", str(out)]) == 0
    return hashlib.sha256((out / "timeseries.csv").read_bytes()).hexdigest()


@pytest.mark.slow
@pytest.mark.parametrize("label, args", cases(), ids=[c[0] for c in cases()])
def test_timeseries_bytes_are_the_references(label, args, tmp_path, record_references):
    from scenarios.numerics import fingerprint, no_reference

    fp = fingerprint()
    refs = json.loads(REFERENCES.read_text()) if REFERENCES.is_file() else {}
    got = _sha256_of_run(args, tmp_path / "run")
    if record_references:
        from tests.conftest import update_json_references

        update_json_references(REFERENCES, lambda refs: refs.setdefault(fp, {}).__setitem__(label, got))
        return
    expected = refs.get(fp, {}).get(label)
    if expected is None:
        pytest.skip(no_reference(f"golden run {label}", refs, "python -m pytest -m slow "
                                 "tests/scenarios/test_golden_runs.py --record-references"))
    assert got == expected, f"{label}: timeseries.csv differs from the reference of environment {fp}"
