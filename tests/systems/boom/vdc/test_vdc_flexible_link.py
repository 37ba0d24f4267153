"""systems.boom.controllers.vdc.flexible_link: backward recursion (5.13-5.21), boundary forces, tip objective."""

from __future__ import annotations

import math

import numpy as np
import pytest

import fem
from systems.boom.params import BoomParams, ClosedChainGeometry
from systems.boom.controllers.vdc.flexible_link import (
    BeamRecursion,
    FlexibleLinkController,
    StaticDeflectionTable,
    shape_loads,
)
from systems.boom.controllers.vdc.gains import SignalConditioning, VDCGains, VDCOptions

BOOM = BoomParams()
GEOM = ClosedChainGeometry()
L_FLEX = BOOM.flexible_length_m(GEOM)
L0 = BOOM.clamp_offset_m(GEOM)
EI = BOOM.bending_stiffness_n_m2
RHO = BOOM.mass_per_length_kg_m
DT = 0.002
G = 9.81


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(4515)


@pytest.mark.parametrize("n", [1, 2, 5, 13])
@pytest.mark.parametrize("mode", ["backward", "derivative"])
def test_static_cantilever_exact(rng, n, mode):
    """No motion, k_v = 0: y''' constant, y'' linear, so f_Br = f_Tr, m_Br = m_Tr + f_Tr l (any N)."""
    rec = BeamRecursion(L_FLEX, EI, RHO, n, DT, section_rates=mode)
    for _ in range(5):
        f_t, m_t = (float(v) for v in rng.normal(0.0, [600.0, 300.0]))
        y_l, dy_l = (float(v) for v in rng.normal(0.0, 1.0, 2))
        rec.reset()
        for _ in range(8):  # same tip values every sample: no motion anywhere
            r = rec.solve(y_l, dy_l, -m_t / EI, f_t / EI, 0.0, 0.0)
        assert r.f_br == pytest.approx(f_t, rel=1e-12, abs=1e-9)
        assert r.m_br == pytest.approx(m_t + f_t * L_FLEX, rel=1e-12, abs=1e-9)
        assert r.ydot0 == pytest.approx(0.0, abs=1e-9) and r.dydot0 == pytest.approx(0.0, abs=1e-9)
        assert r.yddot0 == pytest.approx(0.0, abs=1e-6)
        # Shape: the explicit-Euler polygon of the cantilever (exact slope of the shear)
        assert rec.d3y == pytest.approx([f_t / EI] * (n + 1), rel=1e-12)


@pytest.mark.parametrize("n", [1, 5, 40])
def test_uniform_load_discretisation(n):
    """Beam weight (5.15 with w = g cos θ): f_B exact, m_B = f_T l + q l² (N-1)/(2N) (explicit Euler)."""
    rec = BeamRecursion(L_FLEX, EI, RHO, n, DT)
    w = G * math.cos(0.6)
    q = RHO * w
    f_t, m_t = 500.0, 20.0
    for _ in range(4):
        r = rec.solve(0.0, 0.0, -m_t / EI, f_t / EI, 0.0, 0.0, load_accel=w)
    assert r.f_br == pytest.approx(f_t + q * L_FLEX, rel=1e-12)
    assert r.m_br == pytest.approx(m_t + f_t * L_FLEX + q * L_FLEX**2 * (n - 1) / (2 * n), rel=1e-12)


def test_rigid_rotation_root_rates():
    """Massless beam, rigid required motion y_r(l) = Lθ_r, y'_r(l) = θ_r: ẏ_r(0) = l0 θ̇_r, ẏ'_r(0) = θ̇_r."""
    big_l = L0 + L_FLEX
    rec = BeamRecursion(L_FLEX, EI, 0.0, 5, DT)
    w = 0.37
    for k in range(20):
        th = 0.2 + w * k * DT  # ramp: backward differences are exact
        r = rec.solve(big_l * th, th, 0.0, 0.0, big_l * w, 0.0)
    assert r.y0 == pytest.approx(L0 * th, rel=1e-12)
    assert r.dy0 == pytest.approx(th, rel=1e-12)
    assert r.ydot0 == pytest.approx(L0 * w, rel=1e-9)
    assert r.dydot0 == pytest.approx(w, rel=1e-9)
    assert r.f_br == pytest.approx(0.0, abs=1e-9) and r.m_br == pytest.approx(0.0, abs=1e-9)


def test_rigid_acceleration_inertia_converges():
    """Constant θ̈_r: steps 1-3 (5.15-5.21) give f_Br → ρ θ̈ ∫(l0 + x) dx as N grows."""
    big_l = L0 + L_FLEX
    acc = 1.5
    exact = RHO * acc * (L0 * L_FLEX + 0.5 * L_FLEX**2)
    errors = []
    for n in (5, 20, 80):
        rec = BeamRecursion(L_FLEX, EI, RHO, n, DT)
        for k in range(60):  # the recursion settles after ~N samples
            t = k * DT
            th = 0.5 * acc * t * t
            r = rec.solve(big_l * th, th, 0.0, 0.0, big_l * acc * t, big_l * acc)
        assert r.yddot0 == pytest.approx(L0 * acc, rel=0.05)
        errors.append(abs(r.f_br - exact) / exact)
    # explicit Euler in x (5.16-5.19): first order in Δx = l/N
    assert errors[0] < 0.2 and errors[2] < 0.012
    assert errors[1] / errors[0] == pytest.approx(0.25, abs=0.02)
    assert errors[2] / errors[1] == pytest.approx(0.25, abs=0.02)


def test_recursion_kv_needs_velocities():
    rec = BeamRecursion(L_FLEX, EI, RHO, 5, DT, k_v=1.0)
    with pytest.raises(ValueError):
        rec.solve(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    r = rec.solve(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ydot_actual=[0.0] * 6)
    assert r.f_br == 0.0
    with pytest.raises(ValueError):
        BeamRecursion(L_FLEX, EI, RHO, 0, DT)
    with pytest.raises(ValueError):
        BeamRecursion(L_FLEX, EI, RHO, 5, DT, section_rates="central")


def test_shape_loads_cantilever():
    """Cubic-shape estimate is exact for a tip force and a tip moment."""
    for f, m in ((700.0, 0.0), (0.0, 150.0), (-300.0, 80.0)):
        # f_T, m_T are exerted by the beam on the load, so the load loads the beam tip with -f, -m.
        y_t = -f * L_FLEX**3 / (3 * EI) - m * L_FLEX**2 / (2 * EI)
        phi_t = -f * L_FLEX**2 / (2 * EI) - m * L_FLEX / EI
        f_b, m_b, f_t, m_t = shape_loads(y_t, phi_t, L_FLEX, EI)
        assert f_t == pytest.approx(f, abs=1e-9) and f_b == pytest.approx(f, abs=1e-9)
        assert m_t == pytest.approx(m, abs=1e-9)
        assert m_b == pytest.approx(m + f * L_FLEX, abs=1e-9)


def test_static_table_matches_fem():
    table = StaticDeflectionTable(BOOM, GEOM, theta_min_rad=0.2, theta_max_rad=1.2, n_elements=20)
    model = fem.assemble(fem.BeamFE.from_boom(BOOM, GEOM), 20)
    for th in (0.2, 0.4037, 0.777, 1.2):
        s = fem.static_deflection(model, th)
        y, p, dy, dp = table.lookup(th)
        assert y == pytest.approx(s.tip_deflection_m, abs=2e-5)
        assert p == pytest.approx(s.tip_slope_rad, abs=1e-5)
        if th < 1.2:
            # forward difference over one 0.5° cell of a function ∝ cos θ
            assert dy == pytest.approx(-s.tip_deflection_m * math.tan(th), rel=0.05)
    assert table.lookup(-1.0)[:2] == table.lookup(0.2)[:2]
    assert table.theta0 + (table.n - 1) * table.step >= 1.2  # the grid covers the range
    assert table.lookup(5.0)[:2] == (table.y[-1], table.phi[-1])  # clamped beyond it
    # gravity bends the boom down at moderate angles
    assert table.lookup(0.5)[0] < -0.1


def _link(cond: SignalConditioning | None = None, opts: VDCOptions | None = None, gains: VDCGains | None = None):
    return FlexibleLinkController(BOOM, GEOM, gains or VDCGains(), sample_time_s=DT, conditioning=cond,
                                  options=opts, theta_range_rad=(0.0, 1.6))


@pytest.mark.parametrize("cond", ["thesis", "regularised"])
def test_static_hold_gives_static_root_loads(cond):
    """At rest on target (tip at its static deflection), f_B, m_B are the static root loads."""
    from systems.boom.controllers.vdc.gains import get_conditioning

    link = _link(get_conditioning(cond), VDCOptions(beam_gravity=False))
    th = 0.7
    ys, ps = link.table.lookup(th)[:2]
    link.reset(th, ys, ps)
    for _ in range(30):
        out = link.step(th, 0.0, th, 0.0, ys, ps, 0.0, 0.0)
    w = BOOM.tip.mass_kg * G * math.cos(th + ps)
    assert out.tip_ref == pytest.approx(out.tip_est, abs=1e-12)
    assert out.tip_rate_req == pytest.approx(0.0, abs=1e-12)
    assert out.f_tr == pytest.approx(w, rel=1e-12)
    assert out.f_br == pytest.approx(w, rel=1e-12) and out.f_b == pytest.approx(w, rel=1e-12)
    assert out.m_br == pytest.approx(w * L_FLEX, rel=1e-12) and out.m_b == pytest.approx(w * L_FLEX, rel=1e-12)
    # with the beam weight: f_B adds ρ l g cos θ exactly
    link = _link(get_conditioning(cond), VDCOptions(beam_gravity=True))
    link.reset(th, ys, ps)
    for _ in range(30):
        out = link.step(th, 0.0, th, 0.0, ys, ps, 0.0, 0.0)
    assert out.f_b == pytest.approx(w + RHO * L_FLEX * G * math.cos(th), rel=1e-12)


def test_tip_errors_drive_required_rates_and_forces():
    """5.23-5.28: a tip below its target asks for upward velocity and force; signs of f_B, m_B."""
    gains = VDCGains()
    link = _link(SignalConditioning(tip_rates="observer", desired_tip_rates="analytic", tip_accel="analytic"),
                 VDCOptions(tip_load_feedforward=False, beam_gravity=False), gains)
    th = 0.7
    ys, ps = link.table.lookup(th)[:2]
    link.reset(th, ys, ps)
    dy = -0.01
    out = link.step(th, 0.0, th, 0.0, ys + dy, ps, 0.0, 0.0)
    assert out.tip_rate_req == pytest.approx(-gains.lambda_f * dy, rel=1e-12)  # 5.23
    assert out.slope_rate_req == pytest.approx(0.0, abs=1e-12)
    e_v = out.tip_rate_req
    assert out.f_tr == pytest.approx(gains.k_fv * e_v + gains.k_fi * e_v * DT, rel=1e-12)  # 5.25
    assert out.f_tr > 0.0
    assert out.f_b > 0.0 and out.m_b > 0.0  # push up and turn the root counter-clockwise
    # 5.27-5.28 exactly
    assert out.f_b == pytest.approx(out.f_br + gains.k_fb * (out.root_rate_req - out.root_rate), rel=1e-12)
    assert out.m_b == pytest.approx(out.m_br + gains.k_mb * (out.root_slope_rate_req - out.root_slope_rate),
                                    rel=1e-12)


def test_tip_feedforward_terms():
    link = _link(SignalConditioning(tip_rates="observer", desired_tip_rates="analytic", tip_accel="analytic"),
                 VDCOptions(beam_gravity=False), VDCGains(lambda_f=0.0, lambda_m=0.0, k_fv=0.0, k_fi=0.0,
                                                          k_mv=0.0, k_mi=0.0))
    th, acc = 0.6, 0.8
    ys, ps, dys, dps = link.table.lookup(th)
    link.reset(th, ys, ps)
    out = link.step(th, 0.0, th, 0.0, ys, ps, 0.0, 0.0, acc)
    assert out.tip_accel_req == pytest.approx((BOOM.total_length_m + dys) * acc, rel=1e-12)
    assert out.f_tff == pytest.approx(BOOM.tip.mass_kg * (out.tip_accel_req + G * math.cos(th + ps)), rel=1e-12)
    assert out.m_tff == pytest.approx(BOOM.tip.rotary_inertia_kg_m2 * (1.0 + dps) * acc, rel=1e-12)
    assert out.f_tr == out.f_tff and out.m_tr == out.m_tff


def test_backward_tip_acceleration_is_5_13():
    link = _link(SignalConditioning(tip_rates="observer", desired_tip_rates="analytic"),
                 VDCOptions(tip_load_feedforward=False, beam_gravity=False))
    th = 0.6
    link.reset(th, 0.0, 0.0)
    o1 = link.step(th, 0.1, th, 0.0, 0.0, 0.0, 0.0, 0.0)
    o2 = link.step(th, 0.3, th, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert o1.tip_accel_req == 0.0
    assert o2.tip_accel_req == pytest.approx((o2.tip_rate_req - o1.tip_rate_req) / DT, rel=1e-12)
