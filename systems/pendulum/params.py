"""Physical parameters of the pendulum (SI, units in the names); plain Python, no MuJoCo.

Where the numbers come from: ``docs/pendulum.md`` (a small lab pendulum, no
particular data sheet).  The model-size constants (time step, control
period) live here too, so that listing the scenarios imports no model.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

#: Gravity (m/s²).
GRAVITY_M_S2 = 9.81
#: Control period of the PD loop (s): 500 Hz.
CONTROL_PERIOD_S = 0.002
#: Default physics time step (s): four steps per control period.
TIMESTEP_S = 0.0005


def _check_positive(params) -> None:
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{type(params).__name__}.{f.name} must be finite and > 0, got {value!r}")


@dataclass(frozen=True)
class RodParams:
    """The swinging link: a uniform solid aluminium cylinder hung from one end.

    Attributes
    ----------
    mass_kg : float
    length_m : float
        Pivot to tip (m); the centre of mass is at half of it.
    radius_m : float
    """

    mass_kg: float = 0.1
    length_m: float = 0.3
    radius_m: float = 0.006

    def __post_init__(self) -> None:
        _check_positive(self)

    @property
    def pivot_inertia_kg_m2(self) -> float:
        """Inertia about the hinge (kg m²): m (3r² + L²)/12 + m (L/2)²."""
        m, L, r = self.mass_kg, self.length_m, self.radius_m
        return m * (3 * r**2 + L**2) / 12 + m * (L / 2) ** 2


@dataclass(frozen=True)
class MotorParams:
    """The DC gear motor on the hinge (fields as :class:`motors.DCMotorConstants`).

    Attributes
    ----------
    resistance_ohm : float
        Armature resistance R_a (Ω); the inductance is neglected.
    torque_constant_n_m_a : float
        K_t (N m/A).
    back_emf_v_s_rad : float
        K_b (V s/rad), equal to K_t in SI units.
    rotor_inertia_kg_m2 : float
        Rotor inertia at the motor shaft (kg m²).
    gear_ratio : float
        Motor turns per pendulum turn (-).
    viscous_drag_n_m_s_rad : float
        Gear and bearing viscous friction at the motor shaft (N m s/rad).
    voltage_limit_v : float
        Amplifier limit ±V_max (V).
    """

    resistance_ohm: float = 2.3
    torque_constant_n_m_a: float = 0.0235
    back_emf_v_s_rad: float = 0.0235
    rotor_inertia_kg_m2: float = 1.1e-6
    gear_ratio: float = 20.0
    viscous_drag_n_m_s_rad: float = 1.0e-6
    voltage_limit_v: float = 12.0


@dataclass(frozen=True)
class SensorParams:
    """Encoder and tachometer on the hinge.

    Attributes
    ----------
    encoder_counts_per_rev : int
        Quadrature counts per pendulum turn (1024 lines × 4 edges).
    tacho_noise_rad_s : float
        Tachometer white noise σ (rad/s).
    """

    encoder_counts_per_rev: int = 4096
    tacho_noise_rad_s: float = 0.01

    def __post_init__(self) -> None:
        _check_positive(self)


@dataclass(frozen=True)
class PendulumParams:
    """Everything physical about the pendulum."""

    rod: RodParams = field(default_factory=RodParams)
    motor: MotorParams = field(default_factory=MotorParams)
    sensors: SensorParams = field(default_factory=SensorParams)
