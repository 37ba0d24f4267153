"""A short run of a scenario for the front-end tests (render, plot): a few dozen control samples."""

from __future__ import annotations

import pathlib

#: Simulated time of each system's test run (s).  Every system must run this short
#: (its metrics whose windows lie beyond the end are null, never an error).
DURATION_S = 0.2


def short_run(scenario: str, out: pathlib.Path, **config) -> pathlib.Path:
    """Run ``scenario`` for :data:`DURATION_S` into ``out`` (no recording); ``out``."""
    from scenarios.runner import RunConfig, run

    run(RunConfig(scenario, duration_s=DURATION_S, out_dir=out, record=False, **config))
    return out


def made_up_rows(spec, metrics) -> list:
    """Finished sweep rows of ``spec``'s tasks without running them: ``metrics(task)`` gives each row's
    metrics (status ok, 0.1 s wall time)."""
    from scenarios.sweep import finish_row

    rows = []
    for t in spec.tasks():
        raw = {k: t[k] for k in ("variant", "controller", "plant_variant", "sample", "seed")}
        raw.update({f"param:{k}": v for k, v in t["parameters"].items()})
        raw.update(status="ok", error="", wall_s=0.1, metrics=metrics(t))
        rows.append(finish_row(raw, spec))
    return rows


def one_line(text: str) -> str:
    """The one line of ``text`` (a command's error message); fails on more, or on a traceback."""
    lines = text.splitlines()
    assert len(lines) == 1, text
    assert "Traceback" not in text
    return lines[0]


def fine_step_slow(name: str):
    """System ``name`` as a test parameter, slow-marked where its physics step is under 10 µs (the generic
    front-end tests' 0.2 s runs are then 80 000 steps and more: the slider-crank's 2.5 µs)."""
    import pytest

    from scenarios.registry import SYSTEMS

    step = getattr(SYSTEMS[name].plant_options(), "timestep_s", 1.0)
    return pytest.param(name, marks=pytest.mark.slow) if step < 1e-5 else name
