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
