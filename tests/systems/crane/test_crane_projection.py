"""The crane's adaptation is held inside its bounds by the projection of seed 001 eq. 8, not by luck: in the
same run with the projection replaced by its unbounded Euler step, parameters leave their bounds."""

from __future__ import annotations

import pytest

import vdc.adaptation as adaptation
from scenarios.runner import RunConfig, run
from vdc.assembly import GraphVDC

#: The whole 2-s force ramp (ramp + 2 s) with the controller's nominal model (``--option model=nominal``):
#: with the exact model and the stick_direction="plateau" cylinder law nothing reaches a bound in these 4 s
#: any more (measured 0 at a bound; with stick_direction="force" 3 at a bound and 3 outside without the
#: projection); with the nominal model measured 1 at a bound and 6 outside without the projection.
DURATION_S = 4.0
OPTIONS = {"model": "nominal"}


def _bounds_of_a_run(monkeypatch):
    """(parameters outside their bounds, parameters at a bound, all) at the end of the 2-s force ramp (4 s),
    nominal model."""
    adapters = {}
    reset = GraphVDC.reset

    def keep(self, meas):
        reset(self, meas)
        adapters.update(self.adapters())

    monkeypatch.setattr(GraphVDC, "reset", keep)
    r = run(RunConfig("crane-force-ramp", write=False, record=False, duration_s=DURATION_S, options=OPTIONS))
    outside = at = n = 0
    for a in adapters.values():
        for p, v in zip(a.parameters, a.values):
            n += 1
            outside += not (p.lower <= v <= p.upper)
            at += v in (p.lower, p.upper)
    assert r.metrics["adapted_outside_bounds"] == outside
    return outside, at, n


def test_projection_holds_parameters_that_the_plain_update_drives_out(monkeypatch):
    outside, at, n = _bounds_of_a_run(monkeypatch)
    assert n == 65 and outside == 0
    assert at >= 1, at  # the projection was active: measured 1 parameter held at a bound
    with monkeypatch.context() as m:
        m.setattr(adaptation, "projection_step", lambda p, s, k, lo, hi, dt: p + dt * k * s)
        outside_free, _, _ = _bounds_of_a_run(m)
    assert outside_free >= 2, outside_free  # measured 6 outside without the projection
