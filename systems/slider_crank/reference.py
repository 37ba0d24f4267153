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


def _transverse_loads(params: SliderCrankParams, theta_rad: np.ndarray, omega2: np.ndarray,
                      alpha: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Normal accelerations (m/s²) of A and B on the chord's normal for crank speed² ω² and acceleration α."""
    r, l, ratio = params.crank_length_m, params.rod.length_m, params.mechanism.crank_ratio
    th = np.asarray(theta_rad, dtype=float)
    s, co = np.sin(th), np.cos(th)
    c = np.sqrt(1.0 - (ratio * s) ** 2)
    a_acc = r * np.stack([-omega2 * co - alpha * s, -omega2 * s + alpha * co], axis=1)
    x_d = -r * s - l * ratio**2 * s * co / c
    x_dd = -r * co - l * ratio**2 * (np.cos(2 * th) / c + ratio**2 * s**2 * co**2 / c**3)
    b_acc = np.stack([omega2 * x_dd + alpha * x_d, np.zeros_like(th)], axis=1)
    chord = np.stack([l * c, -r * s], axis=1)
    e = chord / np.linalg.norm(chord, axis=1, keepdims=True)
    normal = np.stack([-e[:, 1], e[:, 0]], axis=1)
    return np.sum(a_acc * normal, axis=1), np.sum(b_acc * normal, axis=1)


def quasi_static_midspan_varying(params: SliderCrankParams, theta_rad: np.ndarray, omega_rad_s: np.ndarray,
                                 alpha_rad_s2: np.ndarray) -> np.ndarray:
    """Quasi-static midspan deflection (m) of the rigid mechanism at crank speed ω(θ) and acceleration α(θ).

    The d'Alembert load on the pinned rod is linear in (ω², α): a crank that
    speeds up and slows down over a turn changes it, which is the only way a
    single crank torque can change the inertia-forced deflection.
    """
    th = np.asarray(theta_rad, dtype=float)
    w2 = np.broadcast_to(np.asarray(omega_rad_s, dtype=float) ** 2, th.shape)
    al = np.broadcast_to(np.asarray(alpha_rad_s2, dtype=float), th.shape)
    an_a, an_b = _transverse_loads(params, th, w2, al)
    beam, rho = params.rod.beam(), params.rod.mass_per_length_kg_m
    return np.array([midspan_deflection_linear_load_m(beam, -rho * qa, -rho * qb) for qa, qb in zip(an_a, an_b)])


def least_deflection_with_speed_ripple(params: SliderCrankParams, omega_rad_s: float, ripple: float, *,
                                       harmonics: int = 8, n_angles: int = 360) -> dict:
    """The smallest steady quasi-static peak |v_mid| any crank-speed profile within ±``ripple`` can give.

    The speed is ω(θ) = ω0 (1 + δ(θ)), δ a zero-mean Fourier series of
    ``harmonics`` harmonics of the crank angle, |δ| ≤ ``ripple`` on the grid;
    to first order in δ, v(θ) = ω0² [V1 (1 + 2δ) + V2 δ'] (V1 per unit ω²,
    V2 per unit α = ω dω/dθ), and min over δ of max|v| is a linear program
    (scipy's HiGHS).  The optimum is then re-evaluated with the exact
    ω², α of the found δ.

    Returns
    -------
    dict
        ``ratio`` (the exact peak over the constant-speed one), ``ratio_linear``
        (the LP's own), ``peak_constant_m``, ``peak_m``, ``delta`` (the
        profile on ``theta_rad``).
    """
    from scipy.optimize import linprog

    if not (0.0 <= ripple < 0.5):
        raise ValueError(f"ripple must be in [0, 0.5), got {ripple!r}")
    th = np.linspace(0.0, 2 * np.pi, n_angles, endpoint=False)
    one, zero = np.ones_like(th), np.zeros_like(th)
    v1 = quasi_static_midspan_varying(params, th, one, zero)  # per unit ω²
    v2 = quasi_static_midspan_varying(params, th, zero, one)  # per unit α
    k = np.arange(1, harmonics + 1)
    basis = np.concatenate([np.cos(np.outer(th, k)), np.sin(np.outer(th, k))], axis=1)
    dbasis = np.concatenate([-k * np.sin(np.outer(th, k)), k * np.cos(np.outer(th, k))], axis=1)
    lin = 2 * v1[:, None] * basis + v2[:, None] * dbasis  # v/ω0² = v1 + lin @ x
    nx = basis.shape[1]
    scale = float(np.max(np.abs(v1)))
    # variables [x, t]: minimise t subject to ±(v1 + lin x) ≤ t and ±basis x ≤ ripple
    col = -np.ones((n_angles, 1))
    a_ub = np.block([[lin / scale, col], [-lin / scale, col],
                     [basis, np.zeros((n_angles, 1))], [-basis, np.zeros((n_angles, 1))]])
    b_ub = np.concatenate([-v1 / scale, v1 / scale, np.full(n_angles, ripple), np.full(n_angles, ripple)])
    res = linprog(np.r_[np.zeros(nx), 1.0], A_ub=a_ub, b_ub=b_ub, bounds=[(None, None)] * nx + [(0, None)],
                  method="highs")
    if not res.success:
        raise RuntimeError(f"the linear program failed: {res.message}")
    x = res.x[:nx]
    delta, ddelta = basis @ x, dbasis @ x
    w = omega_rad_s * (1.0 + delta)
    v_exact = quasi_static_midspan_varying(params, th, w, omega_rad_s * w * ddelta)
    peak0 = omega_rad_s**2 * scale
    return {"ratio": float(np.max(np.abs(v_exact))) / peak0, "ratio_linear": float(res.x[-1]),
            "peak_constant_m": peak0, "peak_m": float(np.max(np.abs(v_exact))), "theta_rad": th, "delta": delta}
