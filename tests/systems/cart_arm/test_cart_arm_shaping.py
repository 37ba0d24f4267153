"""The shaped rest-to-rest reference (systems.cart_arm.controllers.shaping), checked against independent results."""

from __future__ import annotations

import cmath
import math
from dataclasses import replace

import numpy as np
import pytest

from systems.cart_arm.controllers.model import build_model
from systems.cart_arm.controllers.shaping import (
    ExactKinetic,
    LargeMotionTerms,
    convolve,
    shaped_reference,
    zero_dynamics,
    zero_vibration_impulses,
)
from systems.cart_arm.params import CartArmParams


@pytest.mark.parametrize("shaper", ["zv", "zvd"])
def test_shaper_leaves_a_damped_mode_at_rest(shaper):
    """Σ A_i e^{(ζω + iω_d) t_i} = 0: the impulses' residual of the mode (Singer & Seering), and
    ZVD's derivative in ω too; a 5 % frequency error leaves < 8 % (ZV) and < 1 % (ZVD)."""
    w, z = 4.28, 0.0143
    imp = zero_vibration_impulses(w, z, shaper)
    assert sum(a for a, _ in imp) == pytest.approx(1.0)

    def residual(omega):
        wd = omega * math.sqrt(1 - z * z)
        return abs(sum(a * cmath.exp((z * omega + 1j * wd) * t) for a, t in imp)) / sum(
            a * math.exp(z * omega * t) for a, t in imp)

    assert residual(w) < 1e-12
    assert residual(1.05 * w) < (0.08 if shaper == "zv" else 0.01)
    assert len(convolve(imp, zero_vibration_impulses(26.8, 0.002, "zv"))) == 2 * len(imp)
    with pytest.raises(ValueError, match="shaper"):
        zero_vibration_impulses(w, z, "zvdd")


def test_zero_dynamics_of_one_arm_are_the_clamped_arm():
    """Rigid coordinates held: the modes are the clamped-free beam's, 1.8751² and 4.6941² √(EI/ρL⁴)."""
    p = CartArmParams()
    w, z = zero_dynamics(build_model(p))
    np.testing.assert_allclose(w, p.arm.clamped_free_omega_rad_s, rtol=1e-9)
    np.testing.assert_allclose(z, p.arm.damping_ratios, rtol=1e-6)


def test_large_motion_terms_equal_the_kinetic_energy_by_quadrature():
    """The one-arm ΔM, Δf derived by hand equal those of the quadrature of ½∫ρ|ṙ|² (finite-differenced),
    two independent derivations (the centrifugal geometric stiffness, which only the first has, removed)."""
    m = build_model(CartArmParams())
    hand, quad = LargeMotionTerms(m), ExactKinetic(m)
    rng = np.random.default_rng(3)
    for _ in range(3):
        xi = np.concatenate([rng.normal(size=2), 0.05 * rng.normal(size=2)])
        xd = rng.normal(size=4)
        dm1, f1 = hand(xi, xd, 0.0)
        dm2, f2 = quad(xi, xd)
        f1 = f1.copy()
        f1[2:] += xd[1] ** 2 * hand.k_centrifugal @ xi[2:]
        np.testing.assert_allclose(dm1, dm2, atol=1e-12)
        np.testing.assert_allclose(f1, f2, rtol=1e-6, atol=1e-9)


def test_articulated_quadrature_mass_is_the_model_at_rest():
    """With q = 0 the quadrature's M(ξ) equals eq. 12's (less the cart and motors), so ΔM holds only q terms."""
    m = build_model(replace(CartArmParams(), articulated=True))
    quad = ExactKinetic(m)
    xi = np.array([0.2, 0.5, -0.8, 0.0, 0.0, 0.0, 0.0])
    diff = m.mass_matrix(xi, motors=False) - quad.mass(xi)
    diff[0, 0] -= CartArmParams(articulated=True).total_cart_mass_kg
    assert np.max(np.abs(diff)) < 1e-9


def test_one_arm_reference_is_rest_to_rest_within_the_motors():
    """Fig. 4's maneuver: the model's arm left with < 0.1 mm at the end (measured 0.02 mm), at the origin, at
    rest, every voltage inside ±10 V (measured peak 6.7 V on the cart motor)."""
    model = build_model(CartArmParams())
    ref = shaped_reference(model, (1.5, math.radians(60.0)), (0.0, 0.0), blend_s=2.5)
    assert ref.duration_s == pytest.approx(2.5 + 2 * math.pi / 4.28 + math.pi / 26.82, abs=2e-3)
    assert ref.residual_tip_m < 1e-4
    xi, xd, e = ref.at(ref.duration_s)
    np.testing.assert_allclose(xi[:2], 0.0, atol=1e-12)
    np.testing.assert_allclose(xd[:2], 0.0, atol=1e-12)
    assert np.max(np.abs(ref.voltage_v)) < 10.0
    # without the correction shapes the 60° rotation leaves the arm vibrating (measured 12 mm with ZVD)
    bare = shaped_reference(model, (1.5, math.radians(60.0)), (0.0, 0.0), blend_s=2.5, correct=False)
    assert bare.residual_tip_m > 5e-3
