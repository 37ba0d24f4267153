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
    hand, quad = LargeMotionTerms(m), ExactKinetic(m, geometric_stiffness=False)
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


def _lagrange_force_by_differences(quad, xi, xd, h=1e-6):
    """Δf = ½ ξ̇ᵀ ∂ΔM/∂ξ ξ̇ − (∂ΔM/∂ξ · ξ̇) ξ̇ by central differences of the quadrature's ΔM (the reference)."""
    n = len(xi)
    force = np.zeros(n)
    mdot = np.zeros((n, n))
    for k in range(1, n):
        e = np.zeros(n)
        e[k] = h
        d = (quad.delta_mass(xi + e) - quad.delta_mass(xi - e)) / (2.0 * h)
        force[k] += 0.5 * float(xd @ d @ xd)
        mdot += d * xd[k]
    return force - mdot @ xd


@pytest.mark.parametrize("articulated", [False, True], ids=["one_arm", "articulated"])
def test_exact_kinetic_closed_form_equals_differences_of_the_quadrature(articulated):
    """ExactKinetic's Δf from the points' closed-form accelerations equals the Lagrange force of its ΔM by
    central differences (measured agreement ~1e-9 relative), the elbow mass included."""
    m = build_model(replace(CartArmParams(), articulated=articulated))
    quad = ExactKinetic(m, elbow_mass_kg=0.3, geometric_stiffness=False)
    rng = np.random.default_rng(5)
    nr = m.n_rigid
    for _ in range(3):
        xi = np.concatenate([rng.normal(size=nr), 0.05 * rng.normal(size=m.n - nr)])
        xd = rng.normal(size=m.n)
        dm, f = quad(xi, xd)
        np.testing.assert_allclose(dm, quad.delta_mass(xi), atol=1e-14)
        ref = _lagrange_force_by_differences(quad, xi, xd)
        np.testing.assert_allclose(f, ref, rtol=1e-6, atol=1e-8 * np.max(np.abs(ref)))


def test_articulated_geometric_stiffness_of_a_spinning_forearm():
    """The forearm spinning at β̇ about a fixed elbow (cart and arm 1 at rest) stiffens by β̇² K_c, whose
    mode-1 entry is the rotating cantilever's (zero hub radius) Southwell coefficient 1.193 (out of plane,
    ω² = ω0² + 1.193 Ω²; in the plane the kinetic θ̇² qᵀmq term takes 1 off): K_c[0, 0] = 1.193 ρ L with
    the modes normalised to ∫Ψ² = L."""
    m = build_model(replace(CartArmParams(), articulated=True))
    quad = ExactKinetic(m)
    arm = m.arms[1]
    assert quad.k_centrifugal[1][0, 0] / (arm.mass_per_length_kg_m * arm.length_m) == pytest.approx(1.193, abs=2e-3)
    xi = np.zeros(m.n)
    s2 = m.flex_slice(1)
    xi[s2] = (0.01, 0.0)
    xd = np.zeros(m.n)
    xd[2] = 2.0
    _, f = quad(xi, xd, np.zeros(3))
    _, f0 = ExactKinetic(m, geometric_stiffness=False)(xi, xd, np.zeros(3))
    np.testing.assert_allclose(f0[s2] - f[s2], 4.0 * quad.k_centrifugal[1] @ xi[s2], rtol=1e-12)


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
