"""Armature-controlled DC motor with gear train and transmission (seed 004 eq. 7).

The armature inductance is neglected (seed 004 [11]), so the current follows
the voltage at once::

    i   = (e_a - K_b N_g ω) / R_a                      armature current (A)
    τ   = N_g K_t i - C_v N_g² ω                       output-shaft torque (N m)
        = (N_g K_t/R_a) e_a - (K_t K_b/R_a + C_v) N_g² ω          (eq. 7)

with ω the output-shaft speed (rad/s) and e_a the applied voltage, clipped to
± ``voltage_limit_v`` (amplifier saturation).  The third term of eq. 7, the
rotor inertia reflected to the output shaft ``-I_m N_g² θ̈``, is *not*
computed here: it is a constant inertia and goes into the MuJoCo model as
joint armature (:attr:`DCMotor.reflected_inertia`), so MuJoCo integrates it
implicitly with the rest of the mass matrix.

A transmission of ratio ``n`` (output-shaft rad per unit of the joint
coordinate) connects the shaft to the joint it drives: shaft speed
``ω = n q̇``, generalised force on the joint ``Q = n τ``, reflected inertia
``n² I_m N_g²``.  The cart drive is a pulley of radius r: n = 1/r (rad/m), so
the force on the cart is τ/r and the shaft speed ẏ/r (seed 004 after eq. 7).
A hinge driven directly has n = 1.

Each :class:`DCMotor` keeps the values of its last :meth:`DCMotor.step`
(voltage, current, torque) for logging; it has no dynamic state.  The scalar
methods avoid numpy: they run every physics sub-step.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Protocol


class DCMotorConstants(Protocol):
    """What :class:`DCMotor` reads (e.g. :class:`systems.cart_arm.params.DCMotorParams`)."""

    torque_constant_n_m_a: float
    back_emf_v_s_rad: float
    resistance_ohm: float
    rotor_inertia_kg_m2: float
    gear_ratio: float
    viscous_drag_n_m_s_rad: float
    voltage_limit_v: float


class MotorSample(NamedTuple):
    """One motor's values during the last step (frozen record).

    Attributes
    ----------
    voltage_v : float
        Applied armature voltage e_a after saturation (V).
    current_a : float
        Armature current i (A).
    torque_n_m : float
        Output-shaft torque τ of eq. 7 without the inertia term (N m).
    joint_force : float
        Generalised force on the driven joint, n τ (N for a slide, N m for a hinge).
    shaft_speed_rad_s : float
        Output-shaft speed ω = n q̇ (rad/s).
    saturated : bool
        True if the commanded voltage was clipped.
    """

    voltage_v: float
    current_a: float
    torque_n_m: float
    joint_force: float
    shaft_speed_rad_s: float
    saturated: bool


def _positive(name: str, value: float) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")
    return v


class DCMotor:
    """A DC motor with gear train driving one joint through a transmission.

    Parameters
    ----------
    params : DCMotorConstants
        K_t, K_b, R_a, I_m, N_g, C_v and the voltage limit (seed 004 Table 4).
    transmission : float, optional
        n, output-shaft rad per unit of the joint coordinate (1 for a hinge
        on the shaft, 1/r for a pulley of radius r driving a slide).
    name : str, optional
        For messages.

    Raises
    ------
    ValueError
        If a constant is not finite or not positive (C_v may be 0), naming it.
    """

    __slots__ = (
        "name",
        "params",
        "transmission",
        "_gain_a_v",
        "_emf",
        "_r",
        "_kt_ng",
        "_drag",
        "_limit",
        "voltage_v",
        "current_a",
        "torque_n_m",
        "joint_force",
        "shaft_speed_rad_s",
        "saturated",
    )

    def __init__(self, params: DCMotorConstants, *, transmission: float = 1.0, name: str = "motor") -> None:
        kt = _positive("torque_constant_n_m_a", params.torque_constant_n_m_a)
        kb = _positive("back_emf_v_s_rad", params.back_emf_v_s_rad)
        ra = _positive("resistance_ohm", params.resistance_ohm)
        _positive("rotor_inertia_kg_m2", params.rotor_inertia_kg_m2)
        ng = _positive("gear_ratio", params.gear_ratio)
        cv = float(params.viscous_drag_n_m_s_rad)
        if not (math.isfinite(cv) and cv >= 0.0):
            raise ValueError(f"viscous_drag_n_m_s_rad must be finite and >= 0, got {params.viscous_drag_n_m_s_rad!r}")
        self.name = str(name)
        self.params = params
        self.transmission = _positive("transmission", transmission)
        self._limit = _positive("voltage_limit_v", params.voltage_limit_v)
        self._r = ra
        self._emf = kb * ng  # V per output rad/s
        self._kt_ng = kt * ng  # N m per A at the output
        self._drag = cv * ng * ng  # N m s/rad at the output
        self._gain_a_v = 1.0 / ra
        self.voltage_v = 0.0
        self.current_a = 0.0
        self.torque_n_m = 0.0
        self.joint_force = 0.0
        self.shaft_speed_rad_s = 0.0
        self.saturated = False

    @classmethod
    def pulley(cls, params: DCMotorConstants, radius_m: float, *, name: str = "cart_motor") -> "DCMotor":
        """A motor driving a slide through a pulley of radius ``radius_m`` (m): n = 1/r."""
        return cls(params, transmission=1.0 / _positive("radius_m", radius_m), name=name)

    # -- constants ---------------------------------------------------------
    @property
    def voltage_limit_v(self) -> float:
        return self._limit

    @property
    def reflected_inertia(self) -> float:
        """n² I_m N_g²: rotor inertia seen by the joint (kg m² or kg); the joint armature."""
        p = self.params
        return self.transmission**2 * float(p.rotor_inertia_kg_m2) * float(p.gear_ratio) ** 2

    @property
    def damping(self) -> float:
        """n² (K_t K_b/R_a + C_v) N_g²: the joint-space viscous coefficient of eq. 7/9 (N s/m or N m s/rad)."""
        return self.transmission**2 * (self._kt_ng * self._emf / self._r + self._drag)

    @property
    def force_per_volt(self) -> float:
        """n N_g K_t / R_a: the joint force per applied volt (B of eq. 9)."""
        return self.transmission * self._kt_ng / self._r

    # -- the law -----------------------------------------------------------
    def saturate(self, voltage_v: float) -> float:
        """Clip to ± voltage_limit_v (V)."""
        lim = self._limit
        return lim if voltage_v > lim else (-lim if voltage_v < -lim else voltage_v)

    def current(self, voltage_v: float, shaft_speed_rad_s: float) -> float:
        """Armature current (A) for an (unsaturated) voltage and output-shaft speed."""
        return (voltage_v - self._emf * shaft_speed_rad_s) * self._gain_a_v

    def shaft_torque(self, voltage_v: float, shaft_speed_rad_s: float) -> float:
        """Output-shaft torque of eq. 7 without the inertia term (N m), no saturation."""
        return self._kt_ng * self.current(voltage_v, shaft_speed_rad_s) - self._drag * shaft_speed_rad_s

    def step(self, voltage_v: float, joint_speed: float) -> float:
        """Apply ``voltage_v`` (saturated) at joint speed q̇; return the joint force n τ.

        Stores voltage, current, torque, joint force and shaft speed on the
        instance (see :attr:`sample`).
        """
        e = self.saturate(voltage_v)
        w = self.transmission * joint_speed
        i = (e - self._emf * w) * self._gain_a_v
        tau = self._kt_ng * i - self._drag * w
        f = self.transmission * tau
        self.saturated = e != voltage_v
        self.voltage_v = e
        self.current_a = i
        self.torque_n_m = tau
        self.joint_force = f
        self.shaft_speed_rad_s = w
        return f

    @property
    def sample(self) -> MotorSample:
        """The values of the last :meth:`step`."""
        return MotorSample(
            self.voltage_v, self.current_a, self.torque_n_m, self.joint_force, self.shaft_speed_rad_s, self.saturated
        )

    def __repr__(self) -> str:
        return f"DCMotor(name={self.name!r}, transmission={self.transmission!r})"

