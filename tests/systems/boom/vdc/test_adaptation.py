"""The projection function (seed 001 eq. 8-9) and the boom's adapted-parameter table."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vdc.adaptation import AdaptedParameter, ProjectionAdapter, projection_identity, projection_step


def test_constant_drive_is_a_ramp_that_stops_at_the_bound():
    """Ṗ = k s until P reaches b: analytic P(t) = P0 + k s t, then P = b exactly."""
    p, k, s, dt = 1.0, 0.5, 2.0, 1e-3
    for i in range(1, 4001):
        p = projection_step(p, s, k, 0.0, 3.0, dt)
        t = i * dt
        expected = min(1.0 + k * s * t, 3.0)
        assert p == pytest.approx(expected, abs=1e-9)
    # at the bound a drive outward is ignored, inward acts at once
    assert projection_step(3.0, 5.0, k, 0.0, 3.0, dt) == 3.0
    assert projection_step(3.0, -5.0, k, 0.0, 3.0, dt) == pytest.approx(3.0 - k * 5.0 * dt)


def test_discrete_identity_eq9_for_random_drives():
    rng = np.random.default_rng(9)
    lo, hi, k, dt = -1.0, 2.0, 3.0, 0.01
    p = 0.5
    for _ in range(5000):
        s = float(rng.normal(0.0, 20.0))
        q = projection_step(p, s, k, lo, hi, dt)
        assert lo <= q <= hi
        for pc in (lo, hi, 0.0, float(rng.uniform(lo, hi))):
            assert projection_identity(pc, p, q, s, k, dt) <= 1e-12
        p = q


def test_adapter_checks_and_disabled_mode():
    with pytest.raises(ValueError, match="lower <= nominal <= upper"):
        AdaptedParameter("m", "kg", 5.0, 6.0, 7.0, 1.0)
    with pytest.raises(ValueError, match="gain must be > 0"):
        AdaptedParameter("m", "kg", 5.0, 4.0, 7.0, 0.0)
    rows = [AdaptedParameter("a", "-", 1.0, 0.0, 2.0, 1.0), AdaptedParameter("b", "-", 0.0, -1.0, 1.0, 10.0)]
    with pytest.raises(ValueError, match="duplicate"):
        ProjectionAdapter(rows + rows[:1], sample_time_s=0.002)
    ad = ProjectionAdapter(rows, sample_time_s=0.1)
    assert ad.update([1.0, -100.0]) == pytest.approx((1.1, -1.0))
    assert ad.update([float("nan"), 0.0])[0] == pytest.approx(1.1)  # a NaN drive holds
    off = ProjectionAdapter(rows, sample_time_s=0.1, enabled=False)
    assert off.update([5.0, 5.0]) == (1.0, 0.0)
    assert off.accompanying([2.0, 1.0]) == pytest.approx(0.5 + 1.0 / 20.0)


def test_boom_table_bounds_gains_and_reasons():
    from hydraulics.params import HydraulicsParams
    from systems.boom.params import BoomParams, ClosedChainBodies
    from systems.boom.controllers.vdc.adaptive import parameter_table

    table = parameter_table(BoomParams(), ClosedChainBodies(), HydraulicsParams(), lambda_f=180.0,
                            static_sag_per_kg_m=2.5e-3)
    assert len(table) == 28
    assert len({q.group for q in table}) == 8  # three bodies, tip mass, tip inertia, friction, cylinder, valve
    for q in table:
        assert q.lower <= q.nominal <= q.upper and q.gain > 0.0 and q.reason
    tip = next(q for q in table if q.name == "tip_mass_kg")
    # the gain rule: the hold dynamics of m̂_L has the time constant τ_load at 50°
    from fem.constants import GRAVITY_M_S2
    from systems.boom.controllers.vdc.adaptive import AdaptationGains

    tau = 1.0 / (tip.gain * GRAVITY_M_S2 * math.cos(math.radians(50.0)) * 180.0 * 2.5e-3)
    assert tau == pytest.approx(AdaptationGains().tau_load_s, rel=1e-12)
    with pytest.raises(ValueError, match="unknown adaptation groups"):
        AdaptationGains(groups=("tip load",))
