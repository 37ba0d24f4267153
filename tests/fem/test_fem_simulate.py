"""Time simulation (eq. 4.33): Newmark average acceleration vs modal theory and solve_ivp.

Tolerances: free-vibration frequency within 0.5 % (observed < 1e-4 at 100
steps per period); energy conserved to 1e-9 relative for the linear clamped
beam (Newmark average acceleration conserves it exactly) and to 1e-5 of the
kinetic-energy swing for the nonlinear-gravity rotating beam; static release
stays put to 1e-10 relative; Newmark vs solve_ivp within 1e-4 of the signal
range; rotating vs clamped-with-prescribed-θ within 1e-9.
"""

import math

import numpy as np
import pytest

from systems.boom import params
import fem


@pytest.fixture(scope="module")
def beam():
    return fem.BeamFE.from_boom(params.BoomParams(), params.ClosedChainGeometry())


@pytest.fixture(scope="module")
def model(beam):
    return fem.assemble(beam, 8)


@pytest.fixture(scope="module")
def modes(model):
    return fem.modal_analysis(model)


def _crossing_frequency_hz(t, y):
    i = np.where((y[:-1] > 0) & (y[1:] <= 0))[0]
    tc = t[i] + y[i] / (y[i] - y[i + 1]) * (t[i + 1] - t[i])
    return (len(tc) - 1) / (tc[-1] - tc[0])


@pytest.mark.parametrize("lumped", [False, True])
@pytest.mark.parametrize("mode", [0, 1, 2])
def test_mode_shape_oscillates_at_its_frequency(beam, mode, lumped):
    model = fem.assemble(beam, 8, lumped=lumped)
    modes = fem.modal_analysis(model)
    f = modes.frequencies_hz[mode]
    res = fem.simulate_clamped(model, t_end_s=20 / f, dt_s=1 / (100 * f), q0=0.01 * modes.shapes[:, mode], gravity_m_s2=0.0)
    assert _crossing_frequency_hz(res.t_s, res.tip_deflection_m) == pytest.approx(f, rel=5e-3)
    # the other modes stay unexcited
    others = np.delete(np.arange(model.n_flexible), mode)
    eta = res.q @ model.m_qq @ modes.shapes[:, others]
    assert np.abs(eta).max() < 1e-10


@pytest.mark.parametrize("theta", [0.0, 0.6])
def test_energy_conserved_undamped(model, modes, theta):
    # release from an arbitrary (non-modal) shape, gravity at a fixed angle
    q0 = 0.05 * modes.shapes[:, 0] - 0.003 * modes.shapes[:, 1] + 1e-4 * modes.shapes[:, 4]
    res = fem.simulate_clamped(model, t_end_s=3.0, dt_s=2e-3, q0=q0, theta_rad=theta)
    e = fem.mechanical_energy_j(model, res)
    swing = 0.5 * np.einsum("ti,ij,tj->t", res.qd, model.m_qq, res.qd).max()
    assert np.ptp(e) < 1e-9 * swing


def test_release_from_static_shape_stays(model):
    theta = 0.4
    static = fem.static_deflection(model, theta)
    res = fem.simulate_clamped(model, t_end_s=2.0, dt_s=1e-3, q0=static.q, theta_rad=theta, rayleigh=(0.1, 1e-4))
    scale = np.abs(static.q).max()
    assert np.abs(res.q - static.q).max() < 1e-10 * scale
    assert np.abs(res.qd).max() < 1e-10 * scale
    assert res.tip_deflection_m[-1] == pytest.approx(static.tip_deflection_m, rel=1e-10)


def test_rotating_release_with_holding_torque_stays(model):
    theta = 0.4
    static = fem.static_deflection(model, theta)
    res = fem.simulate_rotating(
        model, t_end_s=1.0, dt_s=1e-3, theta0_rad=theta, q0=static.q, hub_torque_n_m=static.hub_torque_n_m
    )
    # the held boom is (weakly) unstable, so round-off grows as e^{t sqrt(g S sinθ / J)} ~ e^1
    assert np.abs(res.theta_rad - theta).max() < 1e-10
    assert np.abs(res.q - static.q).max() < 1e-10 * np.abs(static.q).max()


def _base_motion(t):
    w = math.pi
    return (0.3 + 0.1 * math.sin(w * t), 0.1 * w * math.cos(w * t), -0.1 * w * w * math.sin(w * t))


def test_clamped_newmark_matches_solve_ivp(model, modes):
    w = modes.omega_rad_s
    ab = fem.rayleigh_coefficients(w[0], w[1], 0.02, 0.02)
    kw = dict(
        t_end_s=2.0,
        q0=fem.static_deflection(model, 0.3).q,
        theta_rad=_base_motion,
        tip_force_n=lambda t: 50.0 * math.sin(4 * math.pi * t),
        rayleigh=ab,
    )
    nm = fem.simulate_clamped(model, dt_s=5e-4, **kw)
    ivp = fem.simulate_clamped(model, dt_s=5e-4, method="solve_ivp", **kw)
    assert ivp.method == "solve_ivp" and nm.method == "newmark"
    np.testing.assert_allclose(nm.t_s, ivp.t_s)
    rng = np.ptp(nm.tip_deflection_m)
    assert np.abs(nm.tip_deflection_m - ivp.tip_deflection_m).max() < 1e-4 * rng
    assert np.abs(nm.tip_slope_rad - ivp.tip_slope_rad).max() < 1e-4 * np.ptp(nm.tip_slope_rad)
    np.testing.assert_allclose(nm.theta_rad, [_base_motion(t)[0] for t in nm.t_s])


def test_rotating_newmark_matches_solve_ivp(model, modes):
    w = modes.omega_rad_s
    ab = fem.rayleigh_coefficients(w[0], w[1], 0.02, 0.02)
    static = fem.static_deflection(model, 0.3)
    kw = dict(
        t_end_s=1.5,
        theta0_rad=0.3,
        q0=static.q,
        hub_torque_n_m=lambda t: static.hub_torque_n_m + 300.0 * math.sin(2 * math.pi * t),
        tip_force_n=lambda t: -20.0 * math.sin(3 * t) ** 2,
        rayleigh=ab,
    )
    nm = fem.simulate_rotating(model, dt_s=5e-4, **kw)
    ivp = fem.simulate_rotating(model, dt_s=5e-4, method="solve_ivp", **kw)
    assert np.abs(nm.theta_rad - ivp.theta_rad).max() < 1e-4 * np.ptp(nm.theta_rad)
    assert np.abs(nm.tip_deflection_m - ivp.tip_deflection_m).max() < 1e-4 * np.ptp(nm.tip_deflection_m)


def test_rotating_energy_conserved_falling_boom(model):
    # no torque, no damping: the boom falls from 0.5 rad under gravity and swings
    res = fem.simulate_rotating(model, t_end_s=1.5, dt_s=1e-3, theta0_rad=0.5)
    assert res.theta_rad[-1] < 0.0
    e = fem.mechanical_energy_j(model, res)
    xd = np.column_stack([res.theta_rate_rad_s, res.qd])
    swing = 0.5 * np.einsum("ti,ij,tj->t", xd, model.mass, xd).max()
    assert np.ptp(e) < 1e-5 * swing


def test_rotating_angular_momentum_balance(model):
    # g = 0: the θ row of K and C vanish, so H = M[0] · ẋ grows by ∫u dt
    # exactly (Newmark integrates it with the trapezoidal rule).
    u = lambda t: 200.0 * math.sin(2.0 * t)
    res = fem.simulate_rotating(model, t_end_s=1.0, dt_s=1e-3, hub_torque_n_m=u, gravity_m_s2=0.0, rayleigh=(0.1, 1e-4))
    h = np.column_stack([res.theta_rate_rad_s, res.qd]) @ model.mass[0]
    impulse = 100.0 * (1.0 - np.cos(2.0 * res.t_s))
    assert np.abs(h - impulse).max() < 1e-4 * impulse.max()  # trapezoidal rule error O(dt²)


def test_rotating_and_prescribed_base_motion_agree(model, modes):
    # feeding the rotating run's θ(t), θ̈(t) into the clamped model reproduces
    # its flexible response: the flexible rows are the same equations.
    w = modes.omega_rad_s
    ab = fem.rayleigh_coefficients(w[0], w[1], 0.01, 0.01)
    static = fem.static_deflection(model, 0.3)
    dt = 1e-3
    rot = fem.simulate_rotating(
        model,
        t_end_s=1.0,
        dt_s=dt,
        theta0_rad=0.3,
        q0=static.q,
        hub_torque_n_m=lambda t: static.hub_torque_n_m + 400.0 * (t < 0.2),
        rayleigh=ab,
    )

    def motion(t):
        i = int(round(t / dt))
        return rot.theta_rad[i], rot.theta_rate_rad_s[i], rot.theta_accel_rad_s2[i]

    clamped = fem.simulate_clamped(model, t_end_s=1.0, dt_s=dt, q0=static.q, theta_rad=motion, rayleigh=ab)
    assert np.abs(clamped.q - rot.q).max() < 1e-9 * np.abs(rot.q).max()


def test_base_excitation_sign(model):
    # a positive base acceleration from rest bends the beam backwards (v < 0)
    res = fem.simulate_clamped(model, t_end_s=0.05, dt_s=1e-4, theta_rad=lambda t: (0.0, 0.0, 1.0), gravity_m_s2=0.0)
    assert res.tip_deflection_m[-1] < 0.0
    np.testing.assert_allclose(res.qdd[0], -np.linalg.solve(model.m_qq, model.m_qtheta), rtol=1e-10)


def test_response_record(model):
    res = fem.simulate_clamped(model, t_end_s=0.1, dt_s=0.03, tip_force_n=10.0)
    n = len(res.t_s)
    assert n == 5 and res.t_s[-1] >= 0.1 - 1e-12  # runs to the first step >= t_end
    assert res.q.shape == res.qd.shape == res.qdd.shape == (n, model.n_flexible)
    np.testing.assert_array_equal(res.tip_deflection_m, res.q[:, model.tip_deflection_index])
    np.testing.assert_array_equal(res.tip_slope_rad, res.q[:, model.tip_slope_index])
    with pytest.raises(ValueError):
        res.q[0, 0] = 1.0
    again = fem.simulate_clamped(model, t_end_s=0.1, dt_s=0.03, tip_force_n=10.0)
    np.testing.assert_array_equal(again.q, res.q)  # deterministic
