"""vdc.vector_adaptation: the blocked projection law against the scalar one of vdc.adaptation."""

from __future__ import annotations

import numpy as np
import pytest

from vdc.adaptation import projection_step
from vdc.vector_adaptation import BlockAdapter, ParameterBlock, inertial_bounds, joint_bounds, projection_step_array


def test_array_step_equals_the_scalar_projection_step():
    rng = np.random.default_rng(0)
    n = 2000
    lo, hi = -rng.uniform(0.1, 2.0, n), rng.uniform(0.1, 2.0, n)
    # start inside, on and (for the clip) near the bounds
    p = np.where(rng.uniform(size=n) < 0.2, lo, np.where(rng.uniform(size=n) < 0.2, hi, rng.uniform(lo, hi)))
    s, k = rng.normal(size=n) * 50.0, rng.uniform(0.1, 10.0, n)
    got = projection_step_array(p, s, k, lo, hi, 0.01)
    want = np.array([projection_step(p[i], s[i], k[i], lo[i], hi[i], 0.01) for i in range(n)])
    assert np.array_equal(got, want)
    assert np.all((got >= lo) & (got <= hi))


def test_nan_drive_holds_its_element():
    p = projection_step_array(np.array([0.5, 0.5]), np.array([np.nan, 1.0]), np.ones(2), np.zeros(2), np.ones(2), 0.1)
    assert p[0] == 0.5 and p[1] == pytest.approx(0.6)


def test_block_adapter_steps_each_block_and_counts_bounds():
    a = ParameterBlock("a", ("x", "y"), (0.0, 1.0), (-1.0, 0.0), (1.0, 2.0), (1.0, 1.0))
    b = ParameterBlock("b", ("z",), (0.0,), (-0.05, ), (0.05,), (10.0,))
    ad = BlockAdapter((a, b), sample_time_s=0.1)
    assert ad.names == ("a.x", "a.y", "b.z") and len(ad) == 3
    ad.set_drive("a", (2.0, -3.0))
    ad.set_drive("b", (1.0,))
    ad.update()
    assert np.allclose(ad.values, [0.2, 0.7, 0.05])  # b.z clipped at its upper bound
    assert ad.at_bounds() == 1 and ad.outside_bounds() == 0
    ad.update()  # drives are cleared by an update: nothing moves
    assert np.allclose(ad.values, [0.2, 0.7, 0.05])
    off = BlockAdapter((a,), sample_time_s=0.1, enabled=False)
    off.set_drive("a", (5.0, 5.0))
    off.update()
    assert np.array_equal(off.values, [0.0, 1.0])


def test_bounds_helpers_and_bad_input():
    lo, hi = inertial_bounds([2.0, -1.0, 0.0], 0.5, 0.1)
    assert np.allclose(lo, [0.9, -1.6, -0.1]) and np.allclose(hi, [3.1, -0.4, 0.1])
    lo, hi = joint_bounds([1.0, 10.0, 4.0, -2.0], 0.5, 3.0)
    assert np.allclose(lo, [0.5, 5.0, 2.0, -5.0]) and np.allclose(hi, [1.5, 15.0, 6.0, 1.0])
    with pytest.raises(ValueError, match="lower <= nominal <= upper"):
        ParameterBlock("a", ("x",), (2.0,), (0.0,), (1.0,), (1.0,))
    with pytest.raises(ValueError, match="gain must be > 0"):
        ParameterBlock("a", ("x",), (0.5,), (0.0,), (1.0,), (0.0,))
    with pytest.raises(ValueError, match="duplicate block names"):
        a = ParameterBlock("a", ("x",), (0.5,), (0.0,), (1.0,), (1.0,))
        BlockAdapter((a, a), sample_time_s=0.1)
