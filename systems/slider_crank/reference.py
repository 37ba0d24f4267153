"""Independent references for the runs: the rigid mechanism's kinematics and the rod's quasi-static deflection.

Nothing here reads MuJoCo.  The rigid slider-crank at constant crank speed ω
(eq. A3, 6a-c): A = r(cos θ, sin θ), B = (r cos θ + l cos φ, 0) with
sin φ = R sin θ.  Their accelerations, resolved on the normal of the chord
A-B, load the rod (pinned at A and B) with d'Alembert's linear transverse
load q(x) = -ρA (a⊥_A + (a⊥_B - a⊥_A) x/l); its midspan deflection is
:func:`fem.timoshenko.midspan_deflection_linear_load_m` (bending + shear).
The maximum over a crank turn is the quasi-static estimate of the steady
|v_mid| (the dynamic response adds the amplification of the forcing
harmonics kω, 1/(1 - (kω/ω1)²): +4 % for k = 1, +19 % for k = 2 at ω = 0.2 ω_T).
"""

from __future__ import annotations

import numpy as np

from fem.timoshenko import midspan_deflection_linear_load_m
from systems.slider_crank.params import SliderCrankParams


def pin_accelerations(params: SliderCrankParams, theta_rad: np.ndarray, omega_rad_s: float) -> tuple:
    """Positions and accelerations of A and B of the rigid mechanism at constant ω, shapes (n, 2) each."""
    r, l, ratio = params.crank_length_m, params.rod.length_m, params.mechanism.crank_ratio
    th = np.asarray(theta_rad, dtype=float)
    a_pos = r * np.stack([np.cos(th), np.sin(th)], axis=1)
    a_acc = -omega_rad_s**2 * a_pos
    s = ratio * np.sin(th)
    c = np.sqrt(1.0 - s * s)
    # x_B = r cos θ + l cos φ; d/dθ and d²/dθ² of l cos φ with sin φ = R sin θ, exactly:
    # l cos φ = l sqrt(1 - R² sin² θ); (l cos φ)'' = -l R² [cos 2θ / c + R² sin² θ cos² θ / c³]
    x_dd = -r * np.cos(th) - l * ratio**2 * (np.cos(2 * th) / c + ratio**2 * np.sin(th) ** 2 * np.cos(th) ** 2 / c**3)
    b_pos = np.stack([r * np.cos(th) + l * c, np.zeros_like(th)], axis=1)
    b_acc = np.stack([omega_rad_s**2 * x_dd, np.zeros_like(th)], axis=1)
    return a_pos, a_acc, b_pos, b_acc


def quasi_static_midspan(params: SliderCrankParams, omega_rad_s: float, n_angles: int = 721) -> tuple[np.ndarray, np.ndarray]:
    """(θ grid over one turn, quasi-static midspan deflection v_mid(θ) in m, + along z × (B - A))."""
    th = np.linspace(0.0, 2 * np.pi, n_angles)
    a_pos, a_acc, b_pos, b_acc = pin_accelerations(params, th, omega_rad_s)
    chord = b_pos - a_pos
    e = chord / np.linalg.norm(chord, axis=1, keepdims=True)
    normal = np.stack([-e[:, 1], e[:, 0]], axis=1)
    an_a = np.sum(a_acc * normal, axis=1)
    an_b = np.sum(b_acc * normal, axis=1)
    beam = params.rod.beam()
    rho = params.rod.mass_per_length_kg_m
    v = np.array([midspan_deflection_linear_load_m(beam, -rho * qa, -rho * qb) for qa, qb in zip(an_a, an_b)])
    return th, v


def quasi_static_axial(params: SliderCrankParams, omega_rad_s: float, n_angles: int = 721) -> tuple:
    """(θ grid, tension at B in N, h = u(l)/l) of the rigid mechanism at constant ω, the rod's own inertia included.

    Forces on the rod at B from the piston: T e + V n (e from A to B, n = z × e).
    No moment at the pins: l V = ∫₀ˡ x ρA a⊥(x) dx = ρA l² (a⊥_A/6 + a⊥_B/3).
    The piston (no friction, no F): M4 ẍ_B = -(T e_x + V n_x).  Along the rod,
    N(x) = T - ρA ∫ₓˡ a∥ ds (a∥ linear between A and B), u(l) = ∫₀ˡ N/EA dx.
    """
    th = np.linspace(0.0, 2 * np.pi, n_angles)
    a_pos, a_acc, b_pos, b_acc = pin_accelerations(params, th, omega_rad_s)
    chord = b_pos - a_pos
    l = params.rod.length_m
    e = chord / np.linalg.norm(chord, axis=1, keepdims=True)
    n = np.stack([-e[:, 1], e[:, 0]], axis=1)
    rho = params.rod.mass_per_length_kg_m
    an_a, an_b = np.sum(a_acc * n, axis=1), np.sum(b_acc * n, axis=1)
    at_a, at_b = np.sum(a_acc * e, axis=1), np.sum(b_acc * e, axis=1)
    shear = rho * l * (an_a / 6.0 + an_b / 3.0)
    tension = (-params.mechanism.piston_mass_kg * b_acc[:, 0] - shear * n[:, 0]) / e[:, 0]
    # ∫₀ˡ N dx = T l - ρA ∫₀ˡ ∫ₓˡ a∥ ds dx = T l - ρA ∫₀ˡ s a∥(s) ds = T l - ρA l² (a∥_A/6 + a∥_B/3)
    u_end = (tension * l - rho * l * l * (at_a / 6.0 + at_b / 3.0)) / params.rod.axial_stiffness_n
    return th, tension, u_end / l
