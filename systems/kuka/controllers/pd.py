"""A joint-space PD with model compensation: the KUKA 361's sanity controller (no MuJoCo).

Per axis k, every 2.5 ms::

    τ_k = K_p,k (q_ref − q) + K_d,k (q̇_ref − q̂̇) + G_k(q) + d_k + k_c,k tanh(q̇_ref / v_s) + k_v,k q̇_ref
    i_k = τ_k / (|N_k| K_t,k),  clipped to ±i_max

G is the published identified static torque (gravity and the axis-2 spring,
:func:`systems.kuka.identified.static_torque`), d, k_c and k_v the published
offsets and friction (the drives' data), so the compensation is the robot's
identified model, not the plant's: the residual (wrist gravity, fit error)
is left to the feedback.  The gains put each axis at a critically damped
``bandwidth_hz`` on its published inertia at q = 0, K_p = M_kk ω², K_d = 2 M_kk ω.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from systems.kuka import identified


@dataclass(frozen=True)
class PDSettings:
    """Closed-loop bandwidth per axis (Hz) and a label."""

    bandwidth_hz: float = 3.0
    name: str = "default"

    def __post_init__(self) -> None:
        b = self.bandwidth_hz
        if isinstance(b, bool) or not isinstance(b, (int, float)) or not (math.isfinite(b) and 0.1 <= b <= 20.0):
            raise ValueError(f"bandwidth_hz must be in [0.1, 20] Hz, got {b!r}")


GAIN_SETS = {"default": PDSettings()}


class JointPD:
    """The law of the module docstring (:class:`scenarios.protocols.Controller`).

    Parameters
    ----------
    params : systems.kuka.params.KukaParams
        For the drives (torque per amp, limits, friction, offsets).
    settings : PDSettings
    reference : callable
        ``reference(t_s) -> (q_ref (6,), q̇_ref (6,))`` (rad, rad/s).
    """

    def __init__(self, params, settings: PDSettings, reference: Callable) -> None:
        self.sample_time_s = params.control_period_s
        w = 2 * math.pi * settings.bandwidth_hz
        inertia = np.diag(identified.mass_matrix(np.zeros(6)))
        self.kp, self.kd = inertia * w * w, 2.0 * inertia * w
        d = params.drives
        self.kt = np.array([x.torque_per_amp_nm_a for x in d])
        self.imax = np.array([x.current_limit_a for x in d])
        self.kc = np.array([x.coulomb_nm for x in d])
        self.kv = np.array([x.viscous_nm_s_rad for x in d])
        self.vs = np.array([x.friction_velocity_rad_s for x in d])
        self.offset = np.array([x.offset_nm for x in d])
        self.reference = reference
        self.record: dict[str, float] = {}

    def reset(self, meas) -> None:
        """Nothing to reset: the law is static."""

    def step(self, t_s: float, meas) -> tuple[float, ...]:
        """Six motor currents (A) for ``meas``."""
        q_ref, qd_ref = self.reference(t_s)
        q, qd = meas.q_rad, meas.qd_rad_s
        tau = (self.kp * (q_ref - q) + self.kd * (qd_ref - qd) + identified.static_torque(q) + self.offset
               + self.kc * np.tanh(qd_ref / self.vs) + self.kv * qd_ref)
        i = np.clip(tau / self.kt, -self.imax, self.imax)
        self.record = {**{f"q{k + 1}_ref": float(q_ref[k]) for k in range(6)},
                       **{f"tau{k + 1}_pd": float(tau[k]) for k in range(6)}}
        return tuple(float(v) for v in i)
