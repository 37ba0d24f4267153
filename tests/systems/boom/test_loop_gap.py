"""The closed chain's loop gap (the ``connect`` equality's violation, CSV column ``loop_gap``).

Measured, full runs, seed 0, the shipped model (N = 9, Δt = 0.5 ms), max |loop_gap|:

=================  =========  =========
scenario           VDC (µm)   P (µm)
=================  =========  =========
measurement1       13.0       13.6
measurement2       43.5       42.1
measurement3       25.2       19.1
measurement4       20.4       12.0
payload            40.9       43.0
valve-step         16.7       (open loop)
free-vibration     15.7       (open loop)
=================  =========  =========

The largest gaps are in the 1 Hz sines (measurement 2 and payload, at
32-35 s), where the boom swings hardest; the bound is 50 µm on every run.
The default run checks measurement 1, the open-loop scenarios and the worst
case (measurement 2, VDC); the other runs are slow-marked.
"""

from __future__ import annotations

import numpy as np
import pytest

from scenarios.registry import SCENARIOS, SYSTEMS
from scenarios.runner import RunConfig, run

LOOP_GAP_BOUND_M = 50e-6

#: Cases that run by default (about 7 s together); the rest are slow.
_FAST = {("measurement1", "vdc"), ("measurement1", "p"), ("valve-step", "vdc"), ("free-vibration", "vdc"),
         ("measurement2", "vdc")}


def _cases():
    for scenario in SYSTEMS["boom"].scenarios:
        for controller in ("vdc", "p") if SCENARIOS[scenario.name].closed_loop else ("vdc",):
            marks = () if (scenario.name, controller) in _FAST else (pytest.mark.slow,)
            yield pytest.param(scenario.name, controller, marks=marks, id=f"{scenario.name}-{controller}")


@pytest.mark.parametrize("scenario, controller", list(_cases()))
def test_loop_gap_stays_below_the_bound(scenario, controller):
    series = run(RunConfig(scenario, controller=controller, seed=0, write=False, record=False)).series
    gap = np.abs(series["loop_gap"])
    assert np.all(np.isfinite(gap))
    assert gap.max() < LOOP_GAP_BOUND_M, f"{scenario}/{controller}: {1e6 * gap.max():.1f} µm at t = " \
                                         f"{series['t'][np.argmax(gap)]:.3f} s"
    # ... and it is a real measurement: the chain is loaded, the gap is not identically zero.
    assert gap.max() > 1e-6
