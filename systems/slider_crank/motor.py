"""The PM synchronous servo under field-oriented control, as its torque law (no MuJoCo).

Field-oriented control with the d-axis current held at zero makes the PMSM a
torque source, τ_m = K_t i_q (seed 003, Fig. 3 and eq. A22: the torque on the
crank is g_r K_t i_q*).  The paper's current loop is ideal, i_q = i_q*; with
``current_loop`` the closed current loop is a first-order lag of bandwidth
ω_c, di_q/dt = ω_c (i_q* - i_q), integrated exactly over each physics step.
The rotor's inertia g_r² J_m and viscous damping g_r² B_m are the crank joint's
armature and damping in the MuJoCo model.
"""

from __future__ import annotations

import math

from systems.slider_crank.params import MotorParams


class FocDrive:
    """i_q* (A) → crank torque (N m), ideal or with a first-order current loop.

    Parameters
    ----------
    params : MotorParams
    timestep_s : float
        Physics step (s) the lag is discretised with.
    current_loop : bool
        Model the current loop's lag (else i_q = i_q*).
    """

    def __init__(self, params: MotorParams, timestep_s: float, *, current_loop: bool = False) -> None:
        if not (math.isfinite(timestep_s) and timestep_s > 0):
            raise ValueError(f"timestep_s must be > 0, got {timestep_s!r}")
        self.params = params
        self.current_loop = bool(current_loop)
        self._decay = math.exp(-params.current_bandwidth_rad_s * timestep_s)
        self.current_a = 0.0

    @property
    def torque_per_amp_n_m_a(self) -> float:
        """g_r K_t (N m/A)."""
        return self.params.gear_ratio * self.params.torque_constant_n_m_a

    def reset(self, current_a: float = 0.0) -> None:
        self.current_a = float(current_a)

    def step(self, current_ref_a: float) -> float:
        """Advance one physics step with the reference held; the torque on the crank (N m)."""
        if self.current_loop:
            self.current_a = current_ref_a + (self.current_a - current_ref_a) * self._decay
        else:
            self.current_a = float(current_ref_a)
        return self.torque_per_amp_n_m_a * self.current_a
