"""systems.boom.controllers.vdc.closed_chain: load distribution, internal force, constraints, f_cr (Sec. 5.3-5.5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from systems.boom.params.geometry import ClosedChainGeometry
from systems.boom.params.rigid import ClosedChainBodies
from vdc import planar as pl
from vdc import spatial as sp
from systems.boom.controllers.vdc.closed_chain import (
    SIN_GAMMA_MIN,
    ClosedChainModel,
    distribute_forces,
    load_distribution,
)

GEOM = ClosedChainGeometry()
BODIES = ClosedChainBodies()
MODEL = ClosedChainModel(GEOM, BODIES)
KIN = MODEL.kin
G = 9.81


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(20160531)


def _random_case(rng, *, static=False):
    th = float(rng.uniform(KIN.theta_min, KIN.theta_max))
    st = KIN.state(th)
    if static:
        thd = thd_r = thdd_r = 0.0
    else:
        thd, thd_r, thdd_r = (float(v) for v in rng.normal(0.0, [0.3, 0.3, 2.0]))
    f_tcc = tuple(float(v) for v in rng.normal(0.0, [800.0, 800.0, 2000.0]))
    return st, thd, thd_r, thdd_r, f_tcc


# ---------------------------------------------------------------------------
# Load distribution factors (5.66-5.74)
# ---------------------------------------------------------------------------
def test_load_distribution_sums_to_one(rng):
    for _ in range(2000):
        q2 = float(rng.uniform(-math.pi + 0.05, -0.05))
        f = tuple(float(v) for v in rng.normal(0.0, 1000.0, 3))
        a1, a2 = load_distribution(f, q2)
        assert a1 + a2 == pytest.approx(1.0, abs=1e-12)
        assert math.isfinite(a1) and math.isfinite(a2)


def test_load_distribution_degenerate_cases():
    q2 = -0.8
    # F(1) = 0: β = ±π/2, both limits give the same split (only the line matters).
    assert load_distribution((0.0, 5.0, 0.0), q2) == pytest.approx((0.0, 1.0), abs=1e-12)
    assert load_distribution((0.0, -5.0, 0.0), q2) == pytest.approx((0.0, 1.0), abs=1e-12)
    a_plus = load_distribution((1.0, 1e-9, 0.0), q2)
    a_minus = load_distribution((1.0, -1e-9, 0.0), q2)
    a_zero = load_distribution((1.0, 0.0, 0.0), q2)
    assert a_zero == pytest.approx((1.0, 0.0), abs=1e-12)  # β = 0: sign(0) taken as +1
    assert a_plus == pytest.approx(a_zero, abs=1e-8) and a_minus == pytest.approx(a_zero, abs=1e-8)
    assert load_distribution((0.0, 0.0, 7.0), q2) == pytest.approx((1.0, 0.0), abs=1e-12)
    # Straight / folded chain: sin γ -> 0 falls back to an even split.
    assert load_distribution((1.0, 2.0, 0.0), -0.1 * SIN_GAMMA_MIN) == (0.5, 0.5)
    assert load_distribution((1.0, -2.0, 0.0), -math.pi + 0.1 * SIN_GAMMA_MIN) == (0.5, 0.5)


def test_load_distribution_matches_printed_branches(rng):
    for _ in range(200):
        q2 = float(rng.uniform(-3.0, -0.1))
        fx, fy = (float(v) for v in rng.normal(0.0, 1.0, 2))
        beta = math.atan(fy / fx)
        if beta >= 0.0:
            gamma = abs(q2)
            th = gamma - beta
            e1 = math.cos(beta) * math.sin(th) / math.sin(math.pi - gamma)
            e2 = math.cos(th) * math.sin(beta) / math.sin(math.pi - gamma)
        else:
            gamma = -abs(q2)
            th = -math.pi - gamma - beta
            e1 = math.cos(beta) * math.sin(th) / math.sin(gamma)
            e2 = math.cos(th) * math.sin(beta) / math.sin(gamma)
        assert load_distribution((fx, fy, 0.0), q2) == pytest.approx((e1, e2), rel=1e-12, abs=1e-12)


# ---------------------------------------------------------------------------
# Force distribution, internal force and the constraints 5.116-5.118
# ---------------------------------------------------------------------------
def test_reconstruction_and_constraints(rng):
    for _ in range(300):
        st, thd, thd_r, thdd_r, f_tcc = _random_case(rng)
        cf, fs, v_r, v = MODEL.required(st, thd, thd_r, thdd_r, f_tcc)
        tr = KIN.transforms(st)
        scale = 1.0 + max(abs(c) for c in f_tcc)
        # ^T1 F + ^T2 F = ^Tcc F (5.53 / 5.108-5.109)
        for k in range(3):
            assert cf.t1[k] + cf.t2[k] == pytest.approx(f_tcc[k], abs=1e-12 * scale)
        assert cf.alpha1 + cf.alpha2 == pytest.approx(1.0, abs=1e-12)
        # 5.116-5.118: moment-free joints at T2 (rod eye), B11 (pivot), B21 (base pin)
        assert abs(cf.t2[2]) < 1e-10 * scale
        assert abs(cf.b11[2]) < 1e-10 * scale
        assert abs(cf.b21[2]) < 1e-10 * scale
        # 5.118 as printed: z ^B21U_B2 ^B2F_r = 0
        b21_from_b2 = pl.transform_force(pl.invert(tr.b2_b21), cf.b2)
        assert abs(b21_from_b2[2]) < 1e-10 * scale
        assert b21_from_b2 == pytest.approx(cf.b21, abs=1e-10 * scale)
        # 5.114 and 5.115
        assert cf.bcc == pytest.approx(tuple(a + b for a, b in zip(cf.b1, cf.b2)), abs=1e-12 * scale)
        assert cf.f_c == cf.b22[0]


def test_split_does_not_change_the_forces(rng):
    for _ in range(50):
        st, thd, thd_r, thdd_r, f_tcc = _random_case(rng)
        cf, fs, _, _ = MODEL.required(st, thd, thd_r, thdd_r, f_tcc)
        tr = KIN.transforms(st)
        a = float(rng.uniform(-3.0, 3.0))
        other = distribute_forces(tr, st.q2, f_tcc, fs, (a, 1.0 - a))
        scale = 1.0 + max(abs(c) for c in f_tcc)
        for name in ("t1", "t2", "b11", "b1", "b22", "b21", "b2", "bcc"):
            assert getattr(other, name) == pytest.approx(getattr(cf, name), abs=1e-10 * scale), name
        assert other.f_c == pytest.approx(cf.f_c, abs=1e-10 * scale)
        assert abs(other.t2[2]) < 1e-10 * scale and abs(other.b11[2]) < 1e-10 * scale


def test_internal_force_against_6d_linear_solve(rng):
    """η from eq. 5.75-5.80 equals the 6-D solution of the three constraints."""
    for _ in range(50):
        st, thd, thd_r, thdd_r, f_tcc = _random_case(rng)
        cf, fs, _, _ = MODEL.required(st, thd, thd_r, thdd_r, f_tcc)
        u = KIN.spatial_transforms(st)
        f6 = sp.embed_planar(f_tcc)
        s11, s21, s22 = (sp.embed_planar(v) for v in (fs.b11, fs.b21, fs.b22))
        a1, a2 = cf.alpha1, cf.alpha2
        z = sp.Z_TAU

        def constraints(eta6):
            t1 = a1 * f6 + eta6
            t2 = a2 * f6 - eta6
            b11 = s11 + u.b11_t1 @ t1
            b22 = s22 + u.b22_t2 @ t2
            b21 = s21 + u.b21_b22 @ b22
            return np.array([z @ t2, z @ b11, z @ b21])

        base = constraints(np.zeros(6))
        jac = np.column_stack([constraints(sp.embed_planar(e)) - base for e in np.eye(3)])
        eta = np.linalg.solve(jac, -base)
        assert cf.eta == pytest.approx(tuple(eta), rel=1e-9, abs=1e-9)


def test_net_forces_match_6d_reference(rng):
    """``Y_A Θ_A`` (5.104-5.107) equals M dV_r + C(ω) V_r + G of eq. 3.9-3.13."""
    for _ in range(30):
        st, thd, thd_r, thdd_r, _ = _random_case(rng)
        ang = KIN.frame_angles(st)
        v = KIN.frame_velocities(st, thd)
        v_r = KIN.frame_velocities(st, thd_r)
        dv_r = KIN.frame_accelerations(st, thd, thd_r, thdd_r)
        fs = MODEL.net_forces(ang, dv_r, v_r, v, v_r)
        for name, body in (("b1", BODIES.base), ("b11", BODIES.boom_link), ("b21", BODIES.cylinder),
                           ("b22", BODIES.piston)):
            phi = getattr(ang, name)
            ref = sp.regressor_feedforward(
                body.mass_kg, (body.com_x_m, body.com_y_m, 0.0), np.diag([0.0, 0.0, body.izz_kg_m2]),
                sp.rot_z(-phi), sp.embed_planar(getattr(dv_r, name)), sp.embed_planar(getattr(v, name)),
                sp.embed_planar(getattr(v_r, name)),
            )
            assert getattr(fs, name) == pytest.approx(tuple(sp.project_planar(ref)), rel=1e-12, abs=1e-9)


def test_k_a_gain_term(rng):
    k = (10.0, 20.0, 30.0)
    model = ClosedChainModel(GEOM, BODIES, k_b11=k, k_b22=k)
    st, thd, thd_r, thdd_r, f_tcc = _random_case(rng)
    cf0, fs0, v_r, v = MODEL.required(st, thd, thd_r, thdd_r, f_tcc)
    cf1, fs1, _, _ = model.required(st, thd, thd_r, thdd_r, f_tcc)
    for name in ("b11", "b22"):
        d = [getattr(fs1, name)[i] - getattr(fs0, name)[i] for i in range(3)]
        e = [k[i] * (getattr(v_r, name)[i] - getattr(v, name)[i]) for i in range(3)]
        assert d == pytest.approx(e, abs=1e-9)
    assert fs1.b1 == fs0.b1 and fs1.b21 == fs0.b21


# ---------------------------------------------------------------------------
# f_cr against independent mechanics
# ---------------------------------------------------------------------------
def _potential_energy(theta: float) -> float:
    """Gravity potential of the moving rigid bodies, built from systems.boom.params.geometry only."""
    bx, bz = GEOM.base_pin_xz()
    rx, rz = GEOM.rod_pin_xz(theta)
    phi_b11 = math.atan2(rz, rx)  # pivot -> rod-eye pin
    phi_cyl = math.atan2(rz - bz, rx - bx)  # base pin -> rod-eye pin
    total = 0.0
    for body, (ox, oz), phi in (
        (BODIES.boom_link, (0.0, 0.0), phi_b11),
        (BODIES.cylinder, (bx, bz), phi_cyl),
        (BODIES.piston, (rx, rz), phi_cyl),
    ):
        zc = oz + math.sin(phi) * body.com_x_m + math.cos(phi) * body.com_y_m
        total += body.mass_kg * G * zc
    return total


def test_f_cr_static_virtual_work(rng):
    """Static f_cr balances the rigid bodies' weight plus ^Tcc F_r (virtual work)."""
    for _ in range(40):
        st, _, _, _, f_tcc = _random_case(rng, static=True)
        cf, _, _, _ = MODEL.required(st, 0.0, 0.0, 0.0, f_tcc)
        th, h = st.theta, 1e-6
        dpe = (_potential_energy(th + h) - _potential_energy(th - h)) / (2.0 * h)
        dx = (GEOM.cylinder_length(th + h) - GEOM.cylinder_length(th - h)) / (2.0 * h)
        # ^Tcc V = (0, L2 θ̇, θ̇): power delivered to the flexible link per unit θ̇
        link_power = f_tcc[1] * GEOM.l2 + f_tcc[2]
        expected = (dpe + link_power) / dx
        assert cf.f_c == pytest.approx(expected, rel=1e-6, abs=1e-5)


def test_f_cr_gravity_only_at_rest():
    st = KIN.state(KIN.theta_min)
    cf, _, _, _ = MODEL.required(st, 0.0, 0.0, 0.0, (0.0, 0.0, 0.0))
    h = 1e-6
    th = st.theta
    dpe = (_potential_energy(th + h) - _potential_energy(th - h)) / (2.0 * h)
    assert cf.f_c == pytest.approx(dpe / st.dx_dq, rel=1e-6)
    assert cf.f_c > 0.0  # the cylinder pushes to hold the bodies up


def test_power_balance_in_motion(rng):
    """f_c ẋ = Σ ^A Vᵀ ^A F* + ^Tcc Vᵀ ^Tcc F for the actual construction (workless pins)."""
    for _ in range(50):
        st, thd, _, thdd, f_tcc = _random_case(rng)
        cf, fs = MODEL.actual(st, thd, thdd, f_tcc)
        v = KIN.frame_velocities(st, thd)
        body_power = sum(
            sum(a * b for a, b in zip(getattr(v, n), getattr(fs, n))) for n in ("b1", "b11", "b21", "b22")
        )
        link_power = sum(a * b for a, b in zip(v.tcc, f_tcc))
        xdot = st.dx_dq * thd
        assert cf.f_c * xdot == pytest.approx(body_power + link_power, rel=1e-9, abs=1e-7)
