"""Seed-004 assumed-modes model: inertia vs an independent kinetic-energy integral, eq. 4/6/12, Table 1/2."""

from __future__ import annotations

import numpy as np
import pytest

from systems.cart_arm.controllers.model import (
    arm_modes,
    build_model,
    clamped_free_roots,
    mode_shapes,
    paper_coordinates_matrix,
)
from systems.cart_arm.controllers.eigenstructure import modal_table
from systems.cart_arm.params import CartArmParams

RNG = np.random.default_rng(4)


def _kinetic_energy_by_quadrature(model, params, xi, xd, n_points=4001):
    """½∫ρ|v|² over each beam + ½ m ẏ², v from the point kinematics of A1/A6 (trapezoid rule)."""
    arm1 = model.arms[0]
    L1 = arm1.length_m
    x = np.linspace(0.0, L1, n_points)
    psi = mode_shapes(x, L1, arm1.roots)
    th1 = xi[1]
    t1 = np.array([np.cos(th1), np.sin(th1)])
    n1 = np.array([-np.sin(th1), np.cos(th1)])
    e = np.array([0.0, 1.0])  # the track: along n1 at θ1 = 0
    s1 = model.flex_slice(0)
    w1d = psi @ xd[s1]
    v1 = xd[0] * e[None, :] + (xd[1] * x + w1d)[:, None] * n1[None, :]
    t_kin = 0.5 * params.total_cart_mass_kg * xd[0] ** 2
    t_kin += 0.5 * arm1.mass_per_length_kg_m * np.trapezoid(np.sum(v1**2, axis=1), x)
    if model.articulated:
        arm2 = model.arms[1]
        L2 = arm2.length_m
        x2 = np.linspace(0.0, L2, n_points)
        psi2 = mode_shapes(x2, L2, arm2.roots)
        phi = xi[1] + xi[2]
        n2 = np.array([-np.sin(phi), np.cos(phi)])
        s2 = model.flex_slice(1)
        elbow = xd[0] * e + (xd[1] * L1 + arm1.tip @ xd[s1]) * n1
        v2 = elbow[None, :] + ((xd[1] + xd[2]) * x2 + psi2 @ xd[s2])[:, None] * n2[None, :]
        t_kin += 0.5 * arm2.mass_per_length_kg_m * np.trapezoid(np.sum(v2**2, axis=1), x2)
        t_kin += 0.5 * params.elbow_mass_kg * float(elbow @ elbow)
    return t_kin


@pytest.mark.parametrize("articulated", [False, True])
def test_inertia_equals_kinetic_energy_integral(articulated):
    params = CartArmParams(articulated=articulated)
    model = build_model(params)
    for _ in range(4):
        xi = RNG.normal(size=model.n) * np.r_[1.0, 1.5, 1.5, np.full(model.n - 3, 0.05)][: model.n]
        xd = RNG.normal(size=model.n)
        t_model = model.kinetic_energy(xi, xd)
        t_quad = _kinetic_energy_by_quadrature(model, params, xi, xd)
        assert t_model == pytest.approx(t_quad, rel=1e-6)


def test_mode_integrals_closed_forms():
    a = arm_modes(CartArmParams().arm, 3)
    x = np.linspace(0.0, a.length_m, 20001)
    psi = a.shapes(x)
    rho = a.mass_per_length_kg_m
    np.testing.assert_allclose(a.h_kg, rho * np.trapezoid(psi, x, axis=0), rtol=1e-7)
    np.testing.assert_allclose(a.p_kg_m, rho * np.trapezoid(psi * x[:, None], x, axis=0), rtol=1e-6)
    np.testing.assert_allclose(a.m_kg, rho * a.length_m * np.eye(3), atol=1e-9)
    np.testing.assert_allclose(a.kappa_n_m, a.mass_kg * np.diag(a.omega_rad_s**2), rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(np.abs(a.tip), 2.0, rtol=1e-10)
    # seed 004: 26.8212 rad/s = 4.694² √(EI/ρL⁴)
    assert a.omega_rad_s[1] == pytest.approx(26.8212, rel=1e-4)
    np.testing.assert_allclose(clamped_free_roots(2), [1.8751041, 4.6940911], rtol=1e-7)


def test_one_arm_matches_paper_eq4_and_eq6():
    model = build_model(CartArmParams())
    a = model.arms[0]
    rho, L = a.mass_per_length_kg_m, a.length_m
    th = 0.7
    xi = np.array([0.3, th, 0.01, -0.02])
    s = paper_coordinates_matrix(model)
    mp = s.T @ model.mass_matrix(xi, motors=False) @ s
    m_tot = CartArmParams().total_cart_mass_kg
    np.testing.assert_allclose(mp[0, 0], m_tot + rho * L)
    np.testing.assert_allclose(mp[1, 0], rho * L**2 * np.cos(th) / 2)
    np.testing.assert_allclose(mp[1, 1], rho * L**3 / 3)
    np.testing.assert_allclose(mp[2:, 0], -a.h_kg * np.cos(th))
    np.testing.assert_allclose(mp[2:, 1], -a.p_kg_m)
    np.testing.assert_allclose(mp[2:, 2:], rho * L * np.eye(2), atol=1e-12)
    xd = np.array([0.4, -1.2, 0.3, 0.2])
    f = s.T @ model.nonlinear_force(xi, s @ xd)  # paper coordinates, xd given in them
    hq = a.h_kg @ xd[2:]
    np.testing.assert_allclose(f[0], np.sin(th) * (rho * L**2 * xd[1] ** 2 / 2 - hq * xd[1]))
    np.testing.assert_allclose(f[1], np.sin(th) * hq * xd[0])
    np.testing.assert_allclose(f[2:], -np.sin(th) * a.h_kg * xd[1] * xd[0])


def test_articulated_matches_corrected_eq12_in_paper_coordinates():
    params = CartArmParams(articulated=True)
    model = build_model(params)
    a1, a2 = model.arms
    rho, L = a1.mass_per_length_kg_m, a1.length_m
    i1 = rho * L**3 / 3
    th1, th2 = 0.5, -0.9
    xi = np.zeros(model.n)
    xi[1], xi[2] = th1, th2
    s = paper_coordinates_matrix(model)
    mp = s.T @ model.mass_matrix(xi, motors=False) @ s
    c1, c2, c12 = np.cos(th1), np.cos(th2), np.cos(th1 + th2)
    psi = a1.tip
    expected = {
        (0, 0): params.total_cart_mass_kg + 2 * rho * L,
        (1, 0): 3 * rho * L**2 * c1 / 2,
        (1, 1): 4 * i1,
        (2, 0): rho * L**2 * c12 / 2,
        (2, 1): rho * L**3 * c2 / 2,
        (2, 2): i1,
    }
    for (r, c), v in expected.items():
        assert mp[r, c] == pytest.approx(v, rel=1e-12)
    np.testing.assert_allclose(mp[3:5, 0], -(a1.h_kg + rho * L * psi) * c1)
    np.testing.assert_allclose(mp[3:5, 1], -(a1.p_kg_m + rho * L**2 * psi))
    np.testing.assert_allclose(mp[3:5, 2], -rho * L**2 * psi * c2 / 2)
    np.testing.assert_allclose(mp[3:5, 3:5], rho * L * (np.eye(2) + np.outer(psi, psi)), atol=1e-12)
    np.testing.assert_allclose(mp[5:7, 0], -a2.h_kg * c12)
    np.testing.assert_allclose(mp[5:7, 1], -L * a2.h_kg * c2)
    np.testing.assert_allclose(mp[5:7, 2], -a2.p_kg_m)
    np.testing.assert_allclose(mp[5:7, 3:5], c2 * np.outer(a2.h_kg, psi))
    np.testing.assert_allclose(mp[5:7, 5:7], rho * L * np.eye(2), atol=1e-12)


@pytest.mark.parametrize("articulated", [False, True])
def test_nonlinear_force_is_lagrangian(articulated):
    """f = −Ṁ ξ̇ + ∂T/∂ξ by finite differences of M along the motion."""
    model = build_model(CartArmParams(articulated=articulated))
    xi = RNG.normal(size=model.n)
    xd = RNG.normal(size=model.n)
    h = 1e-6
    mdot = (model.mass_matrix(xi + h * xd) - model.mass_matrix(xi - h * xd)) / (2 * h)
    dtdxi = np.array([
        (model.kinetic_energy(xi + h * e, xd, motors=True) - model.kinetic_energy(xi - h * e, xd, motors=True)) / (2 * h)
        for e in np.eye(model.n)])
    np.testing.assert_allclose(model.nonlinear_force(xi, xd), -mdot @ xd + dtdxi, atol=1e-6)


def test_open_loop_eigenvalues_vs_tables():
    """Table 1 / Table 2 open loop (rad/s) with the fitted parameters of systems.cart_arm.params."""
    one = build_model(CartArmParams())
    real, w, z = modal_table(np.linalg.eigvals(one.linearization()[0]))
    np.testing.assert_allclose(np.sort(-real)[-2:], [9.0656, 33.7940], rtol=0.01)
    np.testing.assert_allclose(w, [4.4287, 27.8106], rtol=0.03)
    art = build_model(CartArmParams(articulated=True))
    real, w, z = modal_table(np.linalg.eigvals(art.linearization()[0]))
    np.testing.assert_allclose(np.sort(-real)[-3:], [6.8068, 33.7053, 34.1371], rtol=0.01)
    np.testing.assert_allclose(w, [1.8509, 6.3521, 21.3261, 35.3678], rtol=0.03)


def test_bad_input_raises():
    with pytest.raises(ValueError, match="n_modes"):
        clamped_free_roots(0)
    with pytest.raises(ValueError, match="elbow_drive"):
        build_model(CartArmParams(), elbow_drive="belt")
    model = build_model(CartArmParams())
    with pytest.raises(ValueError, match="xi"):
        model.mass_matrix(np.zeros(3))
