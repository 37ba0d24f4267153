"""The segmented arms against a converged whole-machine FE reference (issue 26: ≤ 0.5 % on every listed mode).

The reference (:mod:`systems.cart_arm.studies.converged`) is an Euler-Bernoulli FE model of cart,
hub, arm(s), elbow and wire drive written in the arms' absolute displacement, independent of
the MuJoCo chain and of its hinge tuning; the plant side is the compiled chain's exact
linearisation (:func:`systems.cart_arm.studies.fit.linear_pieces`, checked against finite
differences of the running plant in ``test_cart_arm_plant.py``).
"""

from __future__ import annotations

import numpy as np
import pytest

from systems.cart_arm.params import CART_ARM_DEFAULT_SEGMENTS, CartArmParams
from systems.cart_arm.studies.converged import convergence, reference_eigenvalues
from systems.cart_arm.studies.fit import TABLE1, TABLE2, match


@pytest.mark.slow
@pytest.mark.parametrize("articulated", [False, True], ids=["one_arm", "articulated"])
def test_fe_reference_is_converged_and_the_fine_chain_meets_it(articulated):
    """30 vs 60 elements agree to < 1e-5; the 40-segment chain meets the FE within 0.1 % (measured
    0.01 % one arm, 0.04 % articulated), two independent discretisations of the same machine."""
    from dataclasses import replace

    p = replace(CartArmParams(), articulated=articulated)
    table = TABLE2 if articulated else TABLE1
    a, b = (match(reference_eigenvalues(p, elements=e), table) for e in (30, 60))
    np.testing.assert_allclose(a.frequencies_rad_s, b.frequencies_rad_s, rtol=1e-5)
    np.testing.assert_allclose(a.real, b.real, rtol=1e-5)
    assert convergence(40, articulated=articulated).worst < 1e-3


@pytest.mark.parametrize("articulated", [False, True], ids=["one_arm", "articulated"])
def test_default_segments_within_half_a_percent(articulated):
    """Default 16 segments, measured: worst 0.03 % (one arm) and 0.25 % (articulated, mode 4) on
    Table 1/2's real poles and frequencies, damping within 0.015 points.  10 segments (before
    issue 26), at the same parameters: 0.60 % and 1.44 % off, the one-arm mode-2 ζ +0.24 points."""
    c = convergence(CART_ARM_DEFAULT_SEGMENTS, articulated=articulated)
    assert c.worst < 0.005
    assert np.max(np.abs(c.damping_error)) < 5e-4
    old = convergence(10, articulated=articulated)
    assert old.worst > (0.005 if not articulated else 0.012)
    if not articulated:
        assert old.damping_error[1] == pytest.approx(0.0024, abs=3e-4)
