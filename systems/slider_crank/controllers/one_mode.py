"""The one-mode model of the coupled motor-mechanism the VSC laws need (no MuJoCo).

Derived from the paper's energies rather than transcribed from Appendix C
(whose typos are listed in ``docs/slider_crank.md``): coordinates
q = [θ, g] (crank angle, rad; first transverse modal amplitude, -), the rod's
rigid angle from the constraint r sin θ = l sin φ (eq. A3), the rod axially
rigid (h = f = 0: the reduced model of the controller) and Ψ slaved to its
mode.  With ξ = x/l, Y1 = √2 sin πξ, e = (cos φ, -sin φ) along the rod and
n = (sin φ, cos φ) across it, a rod point is P = A(θ) + x e + l g Y1 n, so

* T3 = ½ ∫ ρA |Ṗ|² dx (eq. A13-A14; the section's rotary inertia ρI is
  O((r_g/l)²) and left out), quadrature over 16 Gauss points;
* T2 = M2 r² θ̇²/6 (eq. A20), T4 = ½ M4 |Ṗ(l)|² (eq. A21, B on the chord), the
  rotor ½ g_r² J_m θ̇² (eq. A22);
* U3 = ½ k_g g² with k_g = m_g ω1², m_g = ρA l³ (eq. A19: Euler-Bernoulli gives
  ω1 = ω_T; the Timoshenko FE's ω1 carries shear and rotary inertia);
* damping g_r² B_m on θ, 2 ζ1 ω1 m_g on g (ε2, ε3 of Sec. 4).

M(q) q̈ + h(q, q̇) + D q̇ + K q = [g_r K_t, 0]ᵀ i_q, with h from the
Christoffel symbols of M (central differences).  Eq. 19 is then
q̈ = a(q, q̇) + b(q) i_q.
"""

from __future__ import annotations

import math

import numpy as np

from systems.slider_crank.params import SliderCrankParams

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(16)


class OneModeModel:
    """q̈ = a(q, q̇) + b(q) i_q for q = [θ, g] (SI; the paper's eq. 19).

    Parameters
    ----------
    params : SliderCrankParams
    omega1_rad_s : float
        The rod's first bending frequency (rad/s), e.g. the Timoshenko FE's.
    zeta1 : float
        Its damping ratio (-).
    """

    def __init__(self, params: SliderCrankParams, omega1_rad_s: float, zeta1: float) -> None:
        self.params = params
        rod, mech, motor = params.rod, params.mechanism, params.motor
        self.r, self.l, self.ratio = params.crank_length_m, rod.length_m, mech.crank_ratio
        self.rho_a = rod.mass_per_length_kg_m
        self.m_g = self.rho_a * self.l**3
        self.k_g = self.m_g * omega1_rad_s**2
        self.c_g = 2.0 * zeta1 * omega1_rad_s * self.m_g
        self.j_crank = mech.crank_mass_kg * self.r**2 / 3.0 + motor.gear_ratio**2 * motor.rotor_inertia_kg_m2
        self.b_crank = motor.gear_ratio**2 * motor.viscous_damping_n_m_s_rad
        self.m4 = mech.piston_mass_kg
        self.torque_per_amp = motor.gear_ratio * motor.torque_constant_n_m_a
        xi = 0.5 * (_GAUSS_X + 1.0)
        self._xi, self._w = xi, 0.5 * _GAUSS_W
        self._y1 = math.sqrt(2.0) * np.sin(math.pi * xi)

    def mass(self, theta: float, g: float) -> np.ndarray:
        """M(q), 2 × 2 (kg m² on θ, kg m² on g: g is dimensionless, its inertia carries l²)."""
        r, l, ratio = self.r, self.l, self.ratio
        s, c = math.sin(theta), math.cos(theta)
        phi = math.asin(ratio * s)
        phi_d = ratio * c / math.cos(phi)  # dφ/dθ
        e = np.array([math.cos(phi), -math.sin(phi)])
        n = np.array([math.sin(phi), math.cos(phi)])
        a_d = r * np.array([-s, c])  # dA/dθ
        # The rod's angle is -φ: de/dθ = -φ' (de/dφ)... with e(φ): de/dφ = -n, dn/dφ = e.
        x = self._xi * l
        v = l * g * self._y1
        j_theta = a_d[None, :] + phi_d * (-x[:, None] * n[None, :] + v[:, None] * e[None, :])
        j_g = (l * self._y1)[:, None] * n[None, :]
        w = self.rho_a * l * self._w
        m = np.empty((2, 2))
        m[0, 0] = np.sum(w * np.sum(j_theta * j_theta, axis=1))
        m[0, 1] = m[1, 0] = np.sum(w * np.sum(j_theta * j_g, axis=1))
        m[1, 1] = np.sum(w * np.sum(j_g * j_g, axis=1))
        # Piston: x_B = r cos θ + l cos φ.
        xb_d = -r * s - l * math.sin(phi) * phi_d
        m[0, 0] += self.j_crank + self.m4 * xb_d * xb_d
        return m

    def slider_lever_m(self, theta: float) -> float:
        """dx_B/dθ (m/rad): the generalised force of a slider force F on θ is F dx_B/dθ."""
        s, c = math.sin(theta), math.cos(theta)
        phi = math.asin(self.ratio * s)
        return -self.r * s - self.l * math.sin(phi) * self.ratio * c / math.cos(phi)

    def bias(self, q: np.ndarray, qd: np.ndarray, *, slider_force_n: float = 0.0) -> np.ndarray:
        """h + D q̇ + K q - Q_F: everything but the drive torque, 2-vector (N m)."""
        eps = (1e-6, 1e-7)
        dm = []
        for k in range(2):
            dq = np.zeros(2)
            dq[k] = eps[k]
            dm.append((self.mass(*(q + dq)) - self.mass(*(q - dq))) / (2 * eps[k]))
        # h_i = Σ_jk (∂M_ij/∂q_k - ½ ∂M_jk/∂q_i) q̇_j q̇_k
        h = np.array([sum((dm[k][i, j] - 0.5 * dm[i][j, k]) * qd[j] * qd[k] for j in range(2) for k in range(2))
                      for i in range(2)])
        h += np.array([self.b_crank * qd[0], self.c_g * qd[1] + self.k_g * q[1]])
        h[0] -= slider_force_n * self.slider_lever_m(q[0])
        return h

    def ab(self, q: np.ndarray, qd: np.ndarray, *, slider_force_n: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(a, b) of eq. 19, q̈ = a + b i_q (SI: rad/s², 1/s²; b per ampere)."""
        m = self.mass(*q)
        a = -np.linalg.solve(m, self.bias(q, qd, slider_force_n=slider_force_n))
        b = np.linalg.solve(m, np.array([self.torque_per_amp, 0.0]))
        return a, b
