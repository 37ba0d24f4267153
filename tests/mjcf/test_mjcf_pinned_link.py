"""The pinned-pinned segmented link (mjcf.pinned_link) tuned to the Timoshenko FE beam."""

import math

import numpy as np
import pytest

from fem import timoshenko as T
from mjcf.flexible_link import XY_PLANE, LinkNames, SegmentLayout
from mjcf.pinned_link import RodSection, linearize_pinned_chain, pinned_targets, tune_pinned_hinges

_D, _L = 0.00635, 0.1524
_A = math.pi * _D**2 / 4
ROD = T.TimoshenkoBeam(_L, 2.068e11 * 7.981e-11, 0.886 * 80e9 * _A, 7834.0 * _A, 7834.0 * 7.981e-11)
NAMES = LinkNames("rod")


def _zeta(w):
    return 693.19 / (2 * w) + 0.001 * math.pi**2 / 2


@pytest.fixture(scope="module")
def tuned():
    return tune_pinned_hinges(ROD, RodSection(_D), segments=8, names=NAMES, plane=XY_PLANE, timestep_s=2.5e-6,
                              damping_ratio=_zeta)


def test_targets_are_the_exact_timoshenko_frequencies():
    t = pinned_targets(ROD)
    np.testing.assert_allclose(t.frequencies_hz, T.simply_supported_frequencies_rad_s(ROD, 3) / (2 * math.pi), rtol=1e-4)
    # uniform unit load ρA·1 m/s²: 5 q l⁴/(384 EI) + q l²/(8 KGA)
    assert t.static_midspan_m == pytest.approx(T.midspan_deflection_linear_load_m(ROD, ROD.mass_per_length_kg_m,
                                                                                   ROD.mass_per_length_kg_m), rel=1e-9)


def test_tuned_chain_matches_fe_within_half_a_percent(tuned):
    # measured -0.23 %, +0.02 %, -0.008 % and static -0.11 % (8 hinges)
    assert np.max(np.abs(tuned.frequency_errors)) < 5e-3
    assert abs(tuned.static_error) < 5e-3
    assert tuned.stability_number < 1.0  # 0.50 at 2.5 µs
    np.testing.assert_allclose(tuned.damping_ratios, [_zeta(2 * math.pi * f) for f in tuned.frequencies_hz], rtol=1e-9)


def test_untuned_rigid_fe_chain_is_close_but_misses_shear():
    # k = EI/h, no tuning: the Euler-Bernoulli rigid-FE chain lies within 0.3 % of the EB frequencies but
    # above the Timoshenko ones by the shear/rotary correction (0.2-1.8 %), which the tuning removes.
    layout = SegmentLayout(_L, 8)
    lin = linearize_pinned_chain(names=NAMES, plane=XY_PLANE, layout=layout, section=RodSection(_D),
                                 mass_per_length_kg_m=ROD.mass_per_length_kg_m)
    w, _ = lin.modes(np.full(8, ROD.bending_stiffness_n_m2 / layout.h))
    eb = T.simply_supported_frequencies_rad_s(ROD.euler_bernoulli(), 3)
    assert np.max(np.abs(w[:3] / eb - 1)) < 1e-2
    assert w[2] / T.simply_supported_frequencies_rad_s(ROD, 3)[2] - 1 > 5e-3


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="segments must be even"):
        linearize_pinned_chain(names=NAMES, plane=XY_PLANE, layout=SegmentLayout(_L, 7), section=RodSection(_D),
                               mass_per_length_kg_m=1.0)
    with pytest.raises(ValueError, match="timestep_s=1e-05"):
        tune_pinned_hinges(ROD, RodSection(_D), segments=8, names=NAMES, plane=XY_PLANE, timestep_s=1e-5,
                           damping_ratio=_zeta)
    with pytest.raises(ValueError, match="diameter_m"):
        RodSection(-1.0)
