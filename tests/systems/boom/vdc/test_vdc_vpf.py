"""Virtual power flows (eq. 3.16): invariance 3.19, zero-mass objects 5.170 / 5.194,
open chains 5.176-5.177 and 5.185-5.187, flexible link 5.160-5.166."""

from __future__ import annotations

import math

import numpy as np
import pytest

from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry
from vdc import planar as pl
from vdc import spatial as sp
from systems.boom.controllers.vdc.closed_chain import ClosedChainModel, chain_vpfs
from systems.boom.controllers.vdc.flexible_link import FlexibleLinkController
from systems.boom.controllers.vdc.gains import SignalConditioning, VDCGains

GEOM = ClosedChainGeometry()
MODEL = ClosedChainModel(GEOM, ClosedChainBodies())
KIN = MODEL.kin


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(3160)


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def _case(rng):
    th = float(rng.uniform(KIN.theta_min, KIN.theta_max))
    st = KIN.state(th)
    thd, thd_r, thdd, thdd_r = (float(v) for v in rng.normal(0.0, [0.3, 0.3, 2.0, 2.0]))
    f_r = tuple(float(v) for v in rng.normal(0.0, [800.0, 800.0, 2000.0]))
    f = tuple(float(v) for v in rng.normal(0.0, [800.0, 800.0, 2000.0]))
    cf_r, fs_r, v_r, v = MODEL.required(st, thd, thd_r, thdd_r, f_r)
    cf, fs = MODEL.actual(st, thd, thdd, f)
    return st, thd, thd_r, cf_r, fs_r, cf, fs, v_r, v


def test_invariance_3_19(rng):
    """p_A = p_B for frames on one body, planar and 6-D."""
    for _ in range(200):
        t = pl.planar_transform(float(rng.uniform(-math.pi, math.pi)), *(float(v) for v in rng.normal(0, 1, 2)))
        va_r, va = (tuple(float(x) for x in rng.normal(0, 1, 3)) for _ in range(2))
        fb_r, fb = (tuple(float(x) for x in rng.normal(0, 100, 3)) for _ in range(2))
        vb_r, vb = pl.transform_velocity(t, va_r), pl.transform_velocity(t, va)  # 3.17
        fa_r, fa = pl.transform_force(t, fb_r), pl.transform_force(t, fb)  # 3.18
        p_a = pl.virtual_power_flow(va_r, va, fa_r, fa)
        p_b = pl.virtual_power_flow(vb_r, vb, fb_r, fb)
        assert p_a == pytest.approx(p_b, rel=1e-12, abs=1e-10)
        u = sp.u_matrix_z(math.atan2(t.sin, t.cos), (t.rx, t.ry))
        e = sp.embed_planar
        p6 = sp.virtual_power_flow(u.T @ e(va_r), u.T @ e(va), e(fb_r), e(fb))
        assert p6 == pytest.approx(p_b, rel=1e-12, abs=1e-10)


def test_invariance_at_the_cut_tcc_b3(rng):
    """The closed chain's VPF at {Tcc} equals the one at {B3} (constant ^Tcc U_B3, 5.30-5.31)."""
    for _ in range(50):
        st, thd, thd_r, cf_r, _, cf, _, v_r, v = _case(rng)
        u = KIN.tcc_b3
        b3_r = tuple(float(x) for x in rng.normal(0, 500, 3))
        b3 = tuple(float(x) for x in rng.normal(0, 500, 3))
        p_tcc = pl.virtual_power_flow(v_r.tcc, v.tcc, pl.transform_force(u, b3_r), pl.transform_force(u, b3))
        p_b3 = pl.virtual_power_flow(v_r.b3, v.b3, b3_r, b3)
        assert p_tcc == pytest.approx(p_b3, rel=1e-10, abs=1e-8)


def test_zero_mass_objects_5_170_5_194(rng):
    for _ in range(300):
        st, thd, thd_r, cf_r, _, cf, _, v_r, v = _case(rng)
        p = chain_vpfs(v_r, v, cf_r, cf)
        scale = 1.0 + abs(p.tcc) + abs(p.t1) + abs(p.bcc) + abs(p.b1)
        assert p.t1 + p.t2 - p.tcc == pytest.approx(0.0, abs=1e-11 * scale)  # 5.170
        assert p.b1 + p.b2 - p.bcc == pytest.approx(0.0, abs=1e-11 * scale)  # 5.194
        assert p.bcc == 0.0 and p.b1 == 0.0 and p.b2 == 0.0  # fixed frames: V = V_r = 0


def test_open_chain_identities(rng):
    """5.176-5.177 (open chain 1) and 5.185-5.187 (open chain 2) for the rigid-body identities."""
    for _ in range(300):
        st, thd, thd_r, cf_r, fs_r, cf, fs, v_r, v = _case(rng)
        p = chain_vpfs(v_r, v, cf_r, cf)
        scale = 1.0 + sum(abs(x) for x in p)

        def lhs(name):
            return _dot(_sub(getattr(v_r, name), getattr(v, name)), _sub(getattr(fs_r, name), getattr(fs, name)))

        assert lhs("b1") == pytest.approx(p.b1 - p.b11, abs=1e-10 * scale)  # 5.176
        assert lhs("b11") == pytest.approx(p.b11 - p.t1, abs=1e-10 * scale)  # 5.177
        xdot_r, xdot = st.dx_dq * thd_r, st.dx_dq * thd
        coupling = (xdot_r - xdot) * (cf_r.f_c - cf.f_c)
        assert lhs("b21") == pytest.approx(p.b2 - p.b22 + coupling, abs=1e-10 * scale)  # 5.185
        assert lhs("b22") == pytest.approx(p.b22 - p.t2, abs=1e-10 * scale)  # 5.187
        # chain 1 + chain 2 + zero-mass object 2, summed: what enters at Bcc leaves at Tcc
        total = lhs("b1") + lhs("b11") + lhs("b21") + lhs("b22") - coupling
        assert total == pytest.approx(p.bcc - p.tcc, abs=1e-10 * scale)


def test_flexible_link_vpf_5_160_5_166():
    """p_B with the designed f_B, m_B (5.27-5.28) is -k_fB e0² - k_mB e0'² (the 5.166 terms)."""
    gains = VDCGains()
    link = FlexibleLinkController(BoomParams(), GEOM, gains, conditioning=SignalConditioning(
        tip_rates="observer", desired_tip_rates="analytic", tip_accel="analytic"), theta_range_rad=(0.0, 1.6))
    link.reset(0.6, -0.15, -0.05)
    rng = np.random.default_rng(7)
    for k in range(40):
        th = 0.6 + 0.01 * math.sin(0.2 * k)
        out = link.step(0.6, 0.0, th, 0.02 * math.cos(0.2 * k), -0.15 + 1e-3 * rng.normal(), -0.05, 0.0, 0.0)
        e0 = out.root_rate_req - out.root_rate
        e0w = out.root_slope_rate_req - out.root_slope_rate
        p_design = e0 * (out.f_br - out.f_b) + e0w * (out.m_br - out.m_b)  # 5.160 with f_B of 5.27
        assert p_design == pytest.approx(-gains.k_fb * e0**2 - gains.k_mb * e0w**2, rel=1e-9, abs=1e-12)
        # the logged p_B uses the observer-based estimates of the actual root loads
        assert out.p_b == pytest.approx(e0 * (out.f_br - out.f_b_est) + e0w * (out.m_br - out.m_b_est), rel=1e-12)
        e_v = out.tip_rate_req - out.tip_rate_est
        e_w = out.slope_rate_req - out.slope_rate_est
        assert out.p_t == pytest.approx(e_v * (out.f_tr - out.f_t_est) + e_w * (out.m_tr - out.m_t_est), rel=1e-12)
