"""The stick-hold contact-force estimate (systems.crane.controllers.vdc.estimate) against hand-computed cases."""

from __future__ import annotations

import pytest

from systems.crane.controllers.vdc.estimate import StickHoldEstimate, StickHoldGains

DT = 0.003


def _est(**kw):
    e = StickHoldEstimate(StickHoldGains(**kw), sample_time_s=DT)
    e.reset(-2000.0, -0.56)
    return e


def test_stuck_pistons_hold_the_estimate_whatever_the_pressures_say():
    e = _est()
    for f_meas in (-400.0, -3600.0, -2000.0 + 1600.0):  # a stuck piston's friction anywhere in ±1.6 kN
        assert e.step(f_meas, -0.56, (0.0, 0.0), contact=True) == -2000.0
    assert e.weight == 0.0


def test_stuck_pistons_follow_the_foot_by_the_environment_stiffness():
    e = _est()
    assert e.step(0.0, -0.561, (0.0, 0.0), contact=True) == pytest.approx(-2000.0 - 2.25e5 * 1e-3, rel=1e-12)
    assert e.step(0.0, -0.5595, (0.0, 0.0), contact=True) == pytest.approx(-2225.0 + 2.25e5 * 1.5e-3, rel=1e-12)
    e.step(0.0, -0.50, (0.0, 0.0), contact=True)  # lifted 59.5 mm: no pull on the plate
    assert e.value == 0.0


def test_the_stiffening_law_s_tangent_against_a_finite_difference():
    k1, k3 = 1.6e5, (8000.0 - 1.6e5 * 0.035) / 0.035**3
    g = StickHoldGains(env_stiffness_n_per_m=k1, env_k3_n_per_m3=k3)
    d, h = 0.02, 1e-7
    f = k1 * d + k3 * d**3
    fd = ((k1 * (d + h) + k3 * (d + h) ** 3) - (k1 * (d - h) + k3 * (d - h) ** 3)) / (2 * h)
    assert g.tangent_n_per_m(-f) == pytest.approx(fd, rel=1e-8)
    assert StickHoldGains().tangent_n_per_m(-f) == 2.25e5


def test_free_space_ignores_the_foot_displacement():
    e = _est()
    assert e.step(0.0, -0.50, (0.0, 0.0), contact=False) == -2000.0


def test_sliding_pistons_pull_toward_the_measurement_at_the_time_constant():
    e = _est(time_constant_s=0.03)
    n = 20
    for _ in range(n):
        e.step(-1000.0, -0.56, (0.01, -0.01), contact=True)
    assert e.weight == 1.0
    assert e.value == pytest.approx(-1000.0 - 1000.0 * (1.0 - DT / 0.03) ** n, rel=1e-12)


def test_half_speed_pistons_weigh_a_quarter_each():
    e = _est(time_constant_s=DT, slide_speed_m_s=2e-3)
    e.step(-1000.0, -0.56, (1e-3, 2e-3), contact=True)
    assert e.weight == pytest.approx(0.25)
    assert e.value == pytest.approx(-2000.0 + 0.25 * 1000.0)


@pytest.mark.parametrize("name", ["env_stiffness_n_per_m", "slide_speed_m_s", "time_constant_s"])
def test_bad_gains_are_refused(name):
    with pytest.raises(ValueError, match=name):
        StickHoldGains(**{name: -1.0})


def test_piston_friction_tracks_the_presliding_deflection_from_the_stroke():
    """PistonFriction at standstill (𝓛 = 1): k_f y / z_ss with y the stroke's displacement clipped at ±z_ss,
    by hand for the crane's friction (k_f = 1.6 kN, z_ss = 0.1 mm); slipped once |y| reached z_ss."""
    from systems.crane.controllers.vdc.estimate import PistonFriction
    from systems.crane.params import crane_friction

    p = crane_friction()
    assert (p.k_fp_n, p.k_fn_n, p.z_ss_m) == (1600.0, 1600.0, 1e-4)
    pf = PistonFriction(p)
    pf.reset(0.20)
    got = []
    for x in (0.20005, 0.20010, 0.20020, 0.20017, 0.20000):
        got.append(pf.step(x, 0.0, 0.0, 0.0))
        if x == 0.20005:
            assert not pf.slipped  # 50 µm of 100: the stuck piston's offset is still unknown
    assert pf.slipped
    # +50 µm: 800 N; +100 µm: 1600 N (slips); +200 µm: still 1600 N; back 30 µm: y = 70 µm; back 200 µm: −100 µm
    assert got == pytest.approx([800.0, 1600.0, 1600.0, 1120.0, -1600.0], rel=1e-9)


def test_an_external_weight_replaces_the_speed_weight():
    e = _est(time_constant_s=DT)
    assert e.step(-1000.0, -0.56, (0.0, 0.0), contact=True, weight=1.0) == pytest.approx(-1000.0)
    assert e.weight == 1.0
    assert e.step(-5000.0, -0.56, (0.05, 0.05), contact=True, weight=0.0) == pytest.approx(-1000.0)
