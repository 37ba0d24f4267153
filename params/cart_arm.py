"""Parameters of the flexible arm(s) on a cart (seed 004, Table 4).

Seed 004 ("Large planar maneuvers for articulated flexible manipulators")
gives the motors, the steel beam and the cart mass in Table 4.  Missing from
the text, and reconstructed here (each value says where it comes from):

* the pulley radius ``r`` of the cart drive (eq. 7-9),
* the total mass ``M``/``m`` of the cart with the arm driver(s) (eq. 4),
* the viscous drag coefficients ``C_v`` of the gear trains (eq. 7),
* the strain-gauge positions (Fig. 2a/2b are lost),
* the elbow (second motor's wire) ratio and the elbow mass (articulated case).

The values marked RECONSTRUCTED are refined by ``python -m params.cart_arm_fit``
(fit of the open-loop eigenvalues to Table 1/2); a test keeps them equal to
what that command prints.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class DCMotorParams:
    """Armature-controlled DC motor with gear train (seed 004 eq. 7, Table 4).

    Attributes
    ----------
    torque_constant_n_m_a : float
        K_t (N m/A).
    back_emf_v_s_rad : float
        K_b (V s/rad).
    resistance_ohm : float
        R_a (Ω).
    rotor_inertia_kg_m2 : float
        I_m (kg m²), at the motor shaft.
    gear_ratio : float
        N_g (-), motor turns per output turn.
    viscous_drag_n_m_s_rad : float
        C_v (N m s/rad) at the motor shaft.  RECONSTRUCTED (not in Table 4).
    voltage_limit_v : float
        Amplifier saturation (V).  RECONSTRUCTED (not in the paper).
    """

    torque_constant_n_m_a: float
    back_emf_v_s_rad: float
    resistance_ohm: float
    rotor_inertia_kg_m2: float
    gear_ratio: float = 210.0
    viscous_drag_n_m_s_rad: float = 0.0
    voltage_limit_v: float = 24.0


def cart_motor() -> DCMotorParams:
    """Table 4 (1), cart motor."""
    return DCMotorParams(0.0346, 0.0342, 4.0, 4.7e-6)


def arm_motor() -> DCMotorParams:
    """Table 4 (2), arm motor (also drives the forearm through the wire)."""
    return DCMotorParams(9.3e-3, 9.2e-3, 1.1, 2.3e-6)


@dataclass(frozen=True)
class FlexibleArmParams:
    """The steel beam of Table 4 (one arm; the forearm is "an equivalent arm").

    Attributes
    ----------
    length_m : float
        L (m).
    bending_stiffness_n_m2 : float
        EI (N m²).
    mass_per_length_kg_m : float
        ρ (kg/m).
    half_thickness_m : float
        h (m), Table 4 "0.041 × 10⁻² m" = 0.41 mm; strain ε = h ψ''(x) q.
    width_m : float
        Strip width (m), from ρ = ρ_steel b 2h with ρ_steel = 7850 kg/m³:
        b = 0.47916 / (7850 · 0.00082) = 74.4 mm (consistent with EI:
        E b (2h)³/12 = 0.72 N m² at E = 210 GPa).  Visual only.
    gauge_positions_m : tuple of float
        Strain gauges from the clamp (m).  RECONSTRUCTED (Fig. 2 lost).
    damping_ratios : tuple of float
        Structural modal damping of modes 1-2 (-).  RECONSTRUCTED.
    """

    length_m: float = 1.0
    bending_stiffness_n_m2: float = 0.71
    mass_per_length_kg_m: float = 0.47916
    half_thickness_m: float = 0.41e-3
    width_m: float = 0.0744
    gauge_positions_m: tuple[float, ...] = (0.05, 0.5)
    damping_ratios: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class CartArmParams:
    """The whole machine: cart, motors, one arm or two (articulated).

    Attributes
    ----------
    articulated : bool
        False: one arm (eq. 1-9); True: arm + forearm (eq. 10-16).
    cart_mass_kg : float
        m_c, the rigid cart alone (Table 4: 0.588 kg).
    hub_mass_kg : float
        m_1 of Table 4 (0.92 kg), read as the arm motor/driver on the cart.
    extra_cart_mass_kg : float
        Any further mass moving with the cart (second motor, pulley, ...).
        RECONSTRUCTED.
    pulley_radius_m : float
        r (m) of the cart's drive pulley.  RECONSTRUCTED.
    elbow_mass_kg : float
        Point mass at the elbow (forearm hinge) (kg).  RECONSTRUCTED.
    elbow_ratio : float
        Wire transmission ratio from the second motor's output to the elbow
        (-).  RECONSTRUCTED.
    cart_motor, arm_motor, forearm_motor : DCMotorParams
    arm, forearm : FlexibleArmParams
    """

    articulated: bool = False
    cart_mass_kg: float = 0.588
    hub_mass_kg: float = 0.92
    extra_cart_mass_kg: float = 0.0
    pulley_radius_m: float = 0.02
    elbow_mass_kg: float = 0.0
    elbow_ratio: float = 1.0
    cart_motor: DCMotorParams = field(default_factory=cart_motor)
    arm_motor: DCMotorParams = field(default_factory=arm_motor)
    forearm_motor: DCMotorParams = field(default_factory=arm_motor)
    arm: FlexibleArmParams = field(default_factory=FlexibleArmParams)
    forearm: FlexibleArmParams = field(default_factory=FlexibleArmParams)

    @property
    def total_cart_mass_kg(self) -> float:
        """M (eq. 4/12): everything that translates with the cart, arms excluded."""
        return self.cart_mass_kg + self.hub_mass_kg + self.extra_cart_mass_kg
