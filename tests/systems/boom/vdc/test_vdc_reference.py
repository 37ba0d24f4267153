"""The reference generator (first-mode feed-forward, model-consistent tip target) and the smooth paths.

Expected values come from outside the code under test: the textbook
cantilever (Euler-Bernoulli, tip mass) for the compliance and the first
frequency, finite differences for the path derivatives, and the closed-form
forced response of a damped oscillator for the tip target on a sine.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from systems.boom.params import BoomParams, ClosedChainGeometry
from systems.boom.controllers.vdc.reference import FirstModeModel, GovernedTrajectory, ReferenceGenerator
from vdc.trajectory import CubicPath, Sine, SmoothPath, Trajectory

H = 0.002


@pytest.fixture(scope="module")
def mode():
    return FirstModeModel.from_boom(BoomParams(), ClosedChainGeometry(), damping_ratio=0.02)


@pytest.mark.parametrize("order", [3, 5, 7])
def test_smooth_path_derivatives_match_finite_differences(order):
    p = SmoothPath(0.4, 0.9, 1.0, 4.0, order=order)
    n = min(order, 5)
    for t in np.linspace(1.05, 3.95, 13):
        d = p.derivatives(t, n)
        for k in range(n):
            e = 1e-5
            fd = (p.derivatives(t + e, n)[k] - p.derivatives(t - e, n)[k]) / (2 * e)
            assert fd == pytest.approx(d[k + 1], rel=1e-5, abs=1e-6)
    # rest-to-rest: the first (order-1)/2 derivatives vanish at both ends, the next one does not
    m = (order - 1) // 2
    for t in (1.0 + 1e-9, 4.0 - 1e-9):
        d = p.derivatives(t, m + 1)
        assert max(abs(x) for x in d[1:m + 1]) < 1e-6
        assert abs(d[m + 1]) > 1e-3
    assert p.evaluate(0.0)[0] == 0.4 and p.evaluate(5.0)[0] == 0.9


def test_order_3_smooth_path_is_the_thesis_cubic():
    c, s = CubicPath(0.4, 0.9, 1.0, 4.0), SmoothPath(0.4, 0.9, 1.0, 4.0, order=3)
    for t in (0.5, 1.3, 2.0, 2.7, 3.9, 4.5):  # away from t0, tf, where the cubic's acceleration steps
        assert s.evaluate(t) == pytest.approx(c.evaluate(t), abs=1e-12)


def test_first_mode_against_the_textbook_cantilever(mode):
    """ω₁ and the quasi-static tip compliance of a clamped beam with a tip mass, by hand.

    Compliance: a base angular acceleration θ̈ loads the span x ∈ [0, l] (radius
    r = l0 + x) with q(x) = -ρ r θ̈ and the tip with -m (l0 + l) θ̈; the
    cantilever's tip deflection under a linearly varying load follows from
    the unit-load method, w_tip = ∫ M(x) (l - x) dx / EI.
    """
    b, g = BoomParams(), ClosedChainGeometry()
    ei, rho, m = b.bending_stiffness_n_m2, b.mass_per_length_kg_m, b.tip.mass_kg
    l0, l = b.clamp_offset_m(g), b.flexible_length_m(g)
    x = np.linspace(0.0, l, 2001)
    # bending moment at x of the loads beyond x (per unit θ̈), times the unit-load moment (l - x)
    xi = x[:, None]
    s = x[None, :]
    dist = np.trapezoid(np.where(s > xi, rho * (l0 + s) * (s - xi), 0.0), x, axis=1)
    moment = dist + m * (l0 + l) * (l - x)
    c_tip = np.trapezoid(moment * (l - x), x) / ei
    # the tip load's rotary inertia adds a moment ~ I θ̈ (small); the FE includes it
    assert mode.tip_compliance_m == pytest.approx(c_tip, rel=2e-3)  # measured 4.9e-4
    # Rayleigh quotient with the static tip-load shape: an upper bound close to ω₁
    w = x**2 * (3 * l - x) / (6 * ei)
    energy = w[-1]  # ∫ EI w''² = w(l) for the unit tip force
    kinetic = np.trapezoid(rho * w**2, x) + m * w[-1] ** 2 + b.tip.rotary_inertia_kg_m2 * (l**2 / (2 * ei)) ** 2
    omega_rayleigh = math.sqrt(energy / kinetic)
    assert omega_rayleigh >= mode.omega_rad_s * (1 - 1e-6)
    assert mode.omega_rad_s == pytest.approx(omega_rayleigh, rel=5e-4)  # measured 8e-5


def test_tip_target_on_a_sine_is_the_forced_response_of_the_mode(mode):
    """Steady state of z̈ + 2ζωż + ω²z = -ω²C θ̈ for θ = A sin Ωt: |z| = ω²CΩ²A/|ω² - Ω² + 2iζωΩ|."""
    amp, f = math.radians(1.0), 1.0
    path = CubicPath(0.5, 0.5, 0.0, 1.0)
    traj = Trajectory(path, Sine(amp, f, 0.0, ramp_periods=0.0))
    gen = ReferenceGenerator(traj, mode, sample_time_s=H)
    t = np.arange(0.0, 60.0, H)
    z = np.array([gen.step(tt).y_dyn for tt in t])
    last = t > 50.0
    w, om, zeta, c = mode.omega_rad_s, 2 * math.pi * f, mode.damping_ratio, mode.tip_compliance_m
    expected = w * w * c * om * om * amp / abs(complex(w * w - om * om, 2 * zeta * w * om))
    basis = np.c_[np.sin(om * t[last]), np.cos(om * t[last])]
    coef, *_ = np.linalg.lstsq(basis, z[last], rcond=None)
    assert math.hypot(*coef) == pytest.approx(expected, rel=5e-4)


def test_path_inversion_keeps_the_predicted_tip_on_the_path(mode):
    """With the lead, L θ_c + y_dyn follows L θ_d to far less than the lag without it."""
    L = mode.boom_length_m
    traj = Trajectory(SmoothPath(0.4, 0.87, 1.0, 4.0, order=7))
    t = np.arange(0.0, 6.0, H)
    err = {}
    for invert in (False, True):
        gen = ReferenceGenerator(traj, mode, sample_time_s=H, invert_path=invert)
        rows = [gen.step(tt) for tt in t]
        tip = np.array([L * r.theta + r.y_dyn for r in rows])
        path = np.array([r.theta_path for r in rows])
        err[invert] = np.sqrt(np.mean((tip - L * path) ** 2))
    assert err[False] > 5e-3  # the bare path: the beam lags by millimetres (first mode, ~10 mm peak)
    assert err[True] < 0.05 * err[False]


def test_governed_trajectory_keeps_the_request():
    traj = Trajectory(CubicPath(0.5, 0.5, 0.0, 1.0), Sine(0.03, 1.0, 2.0))
    gov = GovernedTrajectory(traj, traj.with_sine_amplitude(0.015))
    assert gov.amplitude_scale == pytest.approx(0.5)
    t = 2.0 + 1.25  # peak of the sine after the one-period fade-in
    assert gov.requested_position(t) - 0.5 == pytest.approx(0.03, rel=1e-9)
    assert gov.evaluate(t)[0] - 0.5 == pytest.approx(0.015, rel=1e-9)


def test_model_rejects_bad_values():
    with pytest.raises(ValueError, match="damping_ratio"):
        FirstModeModel(7.0, -0.1, 0.08, 0.03, 4.5)
    with pytest.raises(ValueError, match="omega_rad_s"):
        FirstModeModel(float("nan"), 0.1, 0.08, 0.03, 4.5)
