"""The constrained object (vdc.subsystems.contact) against hand-computed cases.

Every expected value below is written out by hand from the equations (seed 002
eq. 2-7, 24-27 and Sec. 4; seed 001 eq. 33-40), not computed by the module.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vdc.spatial import rot_z, u_matrix
from vdc.subsystems import contact as ct


def _rot_x(b):
    c, s = math.cos(b), math.sin(b)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


# seed 002 Sec. 4 (its printed T has 5 rows; the 6th, [0, 0, 0], is the ω_y row lost in print)
T_SEED = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 1]], dtype=float)
YF_SEED = np.array([[0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]], dtype=float)


def test_plane_contact_in_its_own_frame_is_seed_002_sec_4():
    t, y_f = ct.plane_contact(np.eye(6))
    np.testing.assert_array_equal(t, T_SEED)
    np.testing.assert_array_equal(y_f, YF_SEED)
    t, y_f, pinv, omega = ct.constraint_description(t, y_f, y_f.T)  # Y_f# = Y_fᵀ as in Sec. 4
    np.testing.assert_array_equal(t.T @ y_f, 0.0)
    np.testing.assert_allclose(omega, T_SEED, rtol=0, atol=1e-15)  # "Ω = T"


def test_tilted_plane_by_hand():
    b = 0.3
    c, s = math.cos(b), math.sin(b)
    t, y_f = ct.plane_contact(u_matrix(_rot_x(b), np.zeros(3)))
    t_hand = np.array([[1, 0, 0], [0, c, 0], [0, s, 0], [0, 0, 0], [0, 0, -s], [0, 0, c]])
    yf_hand = np.array([[0, 0, 0], [-s, 0, 0], [c, 0, 0], [0, 1, 0], [0, 0, c], [0, 0, s]])
    np.testing.assert_allclose(t, t_hand, rtol=0, atol=1e-15)
    np.testing.assert_allclose(y_f, yf_hand, rtol=0, atol=1e-15)
    _, _, pinv, omega = ct.constraint_description(t, y_f)
    assert np.abs(t.T @ y_f).max() < 1e-16
    # orthonormal columns: Y_f# = Y_fᵀ and Ω = T
    np.testing.assert_allclose(pinv, yf_hand.T, rtol=0, atol=1e-15)
    np.testing.assert_allclose(omega, t_hand, rtol=0, atol=1e-15)


def test_offset_plane_by_hand_and_the_inverse_of_eq_6():
    a = 0.25  # contact frame a metres along x of {O}
    t, y_f = ct.plane_contact(u_matrix(np.eye(3), np.array([a, 0.0, 0.0])))
    # rotation about the contact normal moves {O}'s origin with ω × (−p) = (0, −a ω, 0)
    t_hand = np.array([[1, 0, 0], [0, 1, -a], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 1]])
    # a normal force at the contact has the moment p × f_z = (0, −a f_z, 0) about {O}
    yf_hand = np.array([[0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 1, 0], [-a, 0, 1], [0, 0, 0]])
    np.testing.assert_allclose(t, t_hand, rtol=0, atol=1e-15)
    np.testing.assert_allclose(y_f, yf_hand, rtol=0, atol=1e-15)
    t, y_f, pinv, omega = ct.constraint_description(t, y_f)
    np.testing.assert_allclose(pinv @ y_f, np.eye(3), atol=1e-15)
    # eq. 6: [T Y_f#ᵀ]⁻¹ = [Ωᵀ; Y_fᵀ], i.e. [Ωᵀ; Y_fᵀ] [T Y_f#ᵀ] = I
    np.testing.assert_allclose(np.vstack([omega.T, y_f.T]) @ np.hstack([t, pinv.T]), np.eye(6), atol=1e-15)
    # eq. 7: a velocity of the free directions only has χ_f = 0 and χ back
    chi = np.array([0.1, -0.2, 0.3])
    got_chi, chi_f = ct.velocity_coordinates(omega, y_f, t @ chi)
    np.testing.assert_allclose(got_chi, chi, atol=1e-16)
    np.testing.assert_allclose(chi_f, 0.0, atol=1e-16)


@pytest.mark.parametrize(
    ("t", "y_f", "pinv", "word"),
    [
        (T_SEED, np.roll(YF_SEED, 1, axis=0), None, "not orthogonal"),
        (T_SEED[:, :2], YF_SEED, None, "6×"),
        (T_SEED, YF_SEED, 2.0 * YF_SEED.T, "left inverse"),
        (np.hstack([T_SEED[:, :2], T_SEED[:, :1]]), YF_SEED, None, "rank"),
    ],
)
def test_constraint_description_refuses_bad_input(t, y_f, pinv, word):
    with pytest.raises(ValueError, match=word):
        ct.constraint_description(t, y_f, pinv)


def test_dead_zone_eq_25():
    got = ct.dead_zone(np.array([3.0, -3.0, 0.5, -0.5, 1.0]), np.array([1.0, 1.0, 1.0, 1.0, 1.0]))
    np.testing.assert_array_equal(got, [2.0, -2.0, 0.0, 0.0, 0.0])


def test_filter_is_exact_for_a_held_input():
    c, dt, u0, eta0 = np.array([8.0, 10.0]), 0.0025, np.array([20.0, -5.0]), np.array([0.0, 1.0])
    eta = eta0
    for _ in range(40):
        eta = ct.filter_step(eta, u0, c, dt)
    t_end = 40 * dt
    np.testing.assert_allclose(eta, u0 + (eta0 - u0) * np.exp(-c * t_end), rtol=1e-13)


def test_hybrid_required_velocity_by_hand():
    pinv = YF_SEED.T
    chi_r, eta_m = np.array([0.03, -0.01, 0.2]), np.array([30.0, -2.0, 0.5])
    z, a_m = np.array([10.0, 10.0, 1.0]), np.array([1e-3, 1e-3, 1e-2])
    eta_mz = ct.dead_zone(eta_m, z)  # (20, 0, 0)
    chi_fr, eta_f, a_f = np.array([0.01, 0.0, 0.0]), np.array([18.0, 1.0, -2.0]), np.array([5e-4, 5e-3, 5e-3])
    x_r, chi_star = ct.hybrid_required_velocity(T_SEED, pinv, chi_r, eta_mz, a_m, chi_fr, eta_f, a_f)
    np.testing.assert_allclose(chi_star, [0.03 - 0.02, -0.01, 0.2], rtol=1e-15)
    np.testing.assert_allclose(x_r, [0.01, -0.01, 0.01 - 0.009, -0.005, 0.01, 0.2], rtol=1e-14)


def test_approach_speed_is_a_f_times_the_desired_force():
    """Seed 002 Sec. 4: before contact (η_f = 0) the end effector approaches at A_f · 20 N ≈ 10 mm/s."""
    t, y_f = ct.plane_contact(np.eye(6))
    pinv = y_f.T
    a_f, c_f = np.array([5e-4, 5e-3, 5e-3]), np.array([8.0, 10.0, 10.0])
    f_star_r = y_f @ np.array([20.0, 0.0, 0.0])  # Y_f φ_fr with φ_fr = 20 N along z (eq. 9)
    chi_fr = np.zeros(3)
    for _ in range(4000):  # 10 s at 400 Hz
        chi_fr = ct.force_design_step(chi_fr, pinv, f_star_r, a_f, c_f, 1.0 / 400.0)
    x_r, _ = ct.hybrid_required_velocity(t, pinv, np.zeros(3), np.zeros(3), np.zeros(3), chi_fr, np.zeros(3), a_f)
    np.testing.assert_allclose(x_r, [0, 0, 0.010, 0, 0, 0], atol=1e-15)


def test_force_coordinates_and_object_forces_by_hand():
    f_o = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    np.testing.assert_array_equal(ct.force_coordinates(T_SEED, YF_SEED.T, f_o), [1.0, 2.0, 6.0, 3.0, 4.0, 5.0])
    y_o, th_o = np.ones((6, 13)), np.full(13, 0.5)
    f_star, f_r = ct.object_required_net_force(y_o, th_o, T_SEED, np.array([1.0, 2.0, 3.0]), YF_SEED,
                                               np.array([10.0, 0.0, 0.0]), 100.0 * np.eye(6),
                                               np.full(6, 0.02), np.full(6, 0.01))
    np.testing.assert_allclose(f_star, [7.5, 8.5, 16.5, 6.5, 6.5, 9.5], rtol=1e-15)
    np.testing.assert_allclose(f_r, f_star + 1.0, rtol=1e-15)
    s = ct.object_adaptation_drive(np.eye(6)[:, :2], T_SEED, np.array([0.3, 0.2, 0.1]), np.array([0.1, 0.1, 0.1]))
    np.testing.assert_allclose(s, [0.2, 0.1], rtol=1e-15)


def test_seed_001_contact_velocity_force_and_psi_adaptation_by_hand():
    n_s = np.array([[1.0, 0, 0, 0, 0, 0]]).T
    n_f = np.array([[0, 1.0, 0, 0, 0, 0]]).T
    phi_ang = math.radians(30.0)
    r = rot_z(phi_ang)
    c, s = math.cos(phi_ang), math.sin(phi_ang)
    chi_dot_r = ct.constrained_required_velocity(np.array([0.05]), np.array([1.0]), np.array([0.98]), np.array([5.0]))
    np.testing.assert_allclose(chi_dot_r, [0.15], rtol=1e-14)  # eq. 33
    v = ct.contact_required_velocity(r, n_s, n_f, chi_dot_r, np.array([2.4e-4]), np.array([1000.0]),
                                     np.array([500.0]))
    vx, vy = 0.15, 2.4e-4 * 500.0  # along X and Y of {C}
    np.testing.assert_allclose(v, [c * vx - s * vy, s * vx + c * vy, 0, 0, 0, 0], rtol=1e-14)  # eq. 34
    f = ct.contact_required_force(r, n_s, n_f, np.array([-40.0]), np.array([1000.0]))
    np.testing.assert_allclose(f, [c * -40.0 - s * 1000.0, s * -40.0 + c * 1000.0, 0, 0, 0, 0], rtol=1e-14)
    psi, phi = ct.split_contact_force(n_s, n_f, np.array([-40.0, 1000.0, 0, 0, 0, 0]))
    assert (psi[0], phi[0]) == (-40.0, 1000.0)  # eq. 24-25
    # eq. 38-40: s_s = ψ (χ̇_r − χ̇) = −40 · 0.05 = −2; θ⁺ = 1 + T ρ s_s = 1 − 0.01·0.1·2
    th, psi_hat = ct.psi_adaptation_step(1.0, -40.0, 0.15, 0.10, 0.1, 0.5, 1.5, 0.01)
    assert th == pytest.approx(0.998, rel=1e-14) and psi_hat == pytest.approx(-40.0 * 0.998, rel=1e-14)
    # clipped at the lower bound, and frozen there while s_s pushes further down
    th, _ = ct.psi_adaptation_step(0.5, -40.0, 0.15, 0.10, 0.1, 0.5, 1.5, 0.01)
    assert th == 0.5
