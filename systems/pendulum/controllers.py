"""PD position control of the pendulum, on the sensor record only.

The law, every control period::

    v = K_p (θ_ref − θ_enc) + K_d (θ̇_ref − θ̇_tach) + (m g L/2 / B) sin θ_ref,   clipped to ±V_max

with B = N K_t / R_a the motor torque per volt at standstill; the last term
holds the reference against gravity, so a step settles on it with no static
error.  The gains are placed from a closed-loop target (ω_n, ζ) on the
linearised plant hanging down (:func:`pd_gains`): J θ̈ + b θ̇ + k θ = B v,
J = rod + reflected rotor inertia, b = the motor's back-EMF and friction
damping, k = m g L/2.  A gain set is such a target (:data:`GAIN_SETS`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from motors import DCMotor
from systems.pendulum.params import CONTROL_PERIOD_S, GRAVITY_M_S2, PendulumParams
from systems.pendulum.sensors import Measurement

#: A reference: time (s) -> (θ_ref rad, θ̇_ref rad/s).
Reference = Callable[[float], tuple[float, float]]


@dataclass(frozen=True)
class PDSettings:
    """Closed-loop target of the PD design: natural frequency (rad/s), damping ratio (-), and a label."""

    omega_n_rad_s: float = 25.0
    zeta: float = 0.8
    name: str = "default"


#: ``--gains`` names.  ``fast`` saturates the 12 V amplifier on the 30° step.
GAIN_SETS = {"default": PDSettings(), "fast": PDSettings(40.0, 0.7, "fast")}


def settings(controller: str, gains: str | None = None) -> PDSettings:
    """The System's settings factory: the gain set ``gains`` (default ``default``) of ``pd``."""
    if controller != "pd":
        raise ValueError(f"the pendulum has one controller, 'pd'; got {controller!r}")
    if (gains or "default") not in GAIN_SETS:
        raise ValueError(f"unknown gain set {gains!r}; known: {', '.join(GAIN_SETS)}")
    return GAIN_SETS[gains or "default"]


def pd_gains(params: PendulumParams, target: PDSettings) -> tuple[float, float]:
    """(K_p V/rad, K_d V s/rad) that put the linearised closed loop at ``target``."""
    motor = DCMotor(params.motor)
    inertia = params.rod.pivot_inertia_kg_m2 + motor.reflected_inertia
    stiffness = params.rod.mass_kg * GRAVITY_M_S2 * params.rod.length_m / 2
    w, b = target.omega_n_rad_s, motor.force_per_volt
    kp = (inertia * w**2 - stiffness) / b
    kd = (2 * target.zeta * w * inertia - motor.damping) / b
    if kp <= 0 or kd < 0:
        raise ValueError(f"{target} is not reachable by PD: K_p = {kp:.3g} V/rad, K_d = {kd:.3g} V s/rad "
                         f"(the motor alone gives ζ = {motor.damping / (2 * w * inertia):.3g})")
    return kp, kd


class PDController:
    """The law of the module docstring (:class:`scenarios.protocols.Controller`).

    Parameters
    ----------
    params : PendulumParams
        For the gains, the gravity term and V_max.
    target : PDSettings
    reference : callable
        ``reference(t_s) -> (θ_ref, θ̇_ref)`` (rad, rad/s).
    """

    sample_time_s = CONTROL_PERIOD_S

    def __init__(self, params: PendulumParams, target: PDSettings, reference: Reference) -> None:
        self.kp, self.kd = pd_gains(params, target)
        rod = params.rod
        self.gravity_v = rod.mass_kg * GRAVITY_M_S2 * rod.length_m / 2 / DCMotor(params.motor).force_per_volt
        self.limit_v = params.motor.voltage_limit_v
        self.reference = reference
        self.record: dict[str, float] = {}

    def reset(self, meas: Measurement) -> None:
        """Nothing to reset: the law is static."""

    def step(self, t_s: float, meas: Measurement) -> tuple[float]:
        """The voltage (V) for ``meas``, within ±V_max."""
        ref, ref_dot = self.reference(t_s)
        v = (self.kp * (ref - meas.theta_rad) + self.kd * (ref_dot - meas.theta_dot_rad_s)
             + self.gravity_v * math.sin(ref))
        self.record = {"theta_ref": ref, "theta_dot_ref": ref_dot, "voltage_pd": v}
        return (min(max(v, -self.limit_v), self.limit_v),)
