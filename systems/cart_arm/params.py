"""Parameters of the flexible arm(s) on a cart (seed 004, Table 4).

Seed 004 ("Large planar maneuvers for articulated flexible manipulators")
gives the motors, the steel beam and the cart mass in Table 4.  Missing from
the text, and reconstructed here (each value says where it comes from):

* the pulley radius ``r`` of the cart drive (eq. 7-9),
* the total mass ``M``/``m`` of the cart with the arm driver(s) (eq. 4),
* the viscous drag coefficients ``C_v`` of the gear trains (eq. 7),
* the structural damping of the arms,
* the strain-gauge positions (Fig. 2a/2b are lost),
* the elbow (second motor's wire) ratio, the elbow mass and the forearm
  motor's mass (articulated case).

The values marked FITTED are what ``python -m systems.cart_arm.studies.fit`` prints:
a least-squares fit of the MuJoCo model's open-loop eigenvalues (at rest,
zero voltage) to Table 1 (one arm: r, extra cart mass, C_v1 and the arms'
Rayleigh damping) and then Table 2 (articulated: the elbow mass and the
forearm motor's mass), with the forearm's wire drive acting on the forearm's
absolute angle (:mod:`systems.cart_arm.model`); a test keeps them equal.
Both tables are in rad/s (Table 2's caption says Hz; see
:mod:`systems.cart_arm.studies.fit` for why it cannot be).  The pulley
radius is an effective value: seed 004 writes r to the first power in
eq. 9 (M̄, C̄ and B: a dimensional slip), so its r is not recoverable.
Fit residuals, the relative-drive reading of Table 2 and the pulley radius
in full: docs/cart_arm.md (params.py, "Fit residuals and the pulley radius").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

#: Control sample time (s): the 500 Hz period all of the project's
#: controllers ran at before the systems had constants of their own.
SAMPLE_TIME_S: float = 0.002

#: The numeric environment (:func:`scenarios.numerics.fingerprint`) of the fit that gave the FITTED
#: values: they are its result there to the last printed digit; with another BLAS kernel the fit
#: lands within its reproducibility spread of them (its weak direction, docs/numerics.md).
FITTED_IN = "0f5b69ce55b7acd2"

#: Model-size limits of :mod:`systems.cart_arm.model` (importable without MuJoCo).
CART_ARM_DEFAULT_SEGMENTS = 16
CART_ARM_DEFAULT_TIMESTEP_S = 0.0005
CART_ARM_MIN_SEGMENTS = 4
CART_ARM_MAX_SEGMENTS = 40

#: β_n L of the first two clamped-free modes (roots of cos β cosh β = -1).
_CLAMPED_FREE_BETA = (1.8751040687119611, 4.6940911329741745)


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
        C_v (N m s/rad) at the motor shaft, not in Table 4.  Arm motor:
        FITTED to Table 1's arm pole (:mod:`systems.cart_arm.studies.fit`); cart
        motor: 0, not identifiable (it trades with r), the back-EMF alone.
    voltage_limit_v : float
        Amplifier saturation (V).  RECONSTRUCTED (not in the paper): ±10 V,
        the usual range of a laboratory DAC driving a voltage amplifier;
        Table 3's gains ask for ~11 V on the cart motor at the start of the
        Fig. 4 manoeuvre (1.5 m, 60°) and ~2.4 V on the arm motor.  (At
        10 V the arm motor already gives 17.8 N m at stall, ~100 times what
        the 1 m strip needs for the manoeuvres.)
    """

    torque_constant_n_m_a: float
    back_emf_v_s_rad: float
    resistance_ohm: float
    rotor_inertia_kg_m2: float
    gear_ratio: float = 210.0
    viscous_drag_n_m_s_rad: float = 0.0
    voltage_limit_v: float = 10.0


#: Gear viscous drag C_v (N m s/rad at the motor shaft): arm FITTED, cart held
#: at 0 (not identifiable from Table 1, see systems.cart_arm.studies.fit).
CART_VISCOUS_DRAG_N_M_S_RAD = 0.0
ARM_VISCOUS_DRAG_N_M_S_RAD = 3.56353e-06


def cart_motor() -> DCMotorParams:
    """Table 4 (1), cart motor; C_v FITTED."""
    return DCMotorParams(0.0346, 0.0342, 4.0, 4.7e-6, viscous_drag_n_m_s_rad=CART_VISCOUS_DRAG_N_M_S_RAD)


def arm_motor() -> DCMotorParams:
    """Table 4 (2), arm motor (also drives the forearm through the wire); C_v FITTED."""
    return DCMotorParams(9.3e-3, 9.2e-3, 1.1, 2.3e-6, viscous_drag_n_m_s_rad=ARM_VISCOUS_DRAG_N_M_S_RAD)


# Module-level aliases: inside CartArmParams the field names shadow the functions.
_cart_motor = cart_motor
_arm_motor = arm_motor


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
        Strain gauges from the clamp (m).  RECONSTRUCTED (Fig. 2 lost): one
        near the root (Fig. 4 plots "the root strain"), one at mid-span,
        where mode 2's curvature is large; they do not enter the
        eigenvalues, only the output matrix (eq. 8).
    damping_ratios : tuple of float
        Structural modal damping ratios ζ1, ζ2 of the bare clamped-free arm
        (-).  FITTED (systems.cart_arm.studies.fit): the fit puts all of it in the
        mass-proportional Rayleigh term (α = 0.122419 1/s, β = 0), i.e.
        ζ = α/(2ω): 1.43 % and 0.23 % (16 segments; the 10-segment fit
        had 0.215 1/s, part of it making up the chain's discretisation).
    """

    length_m: float = 1.0
    bending_stiffness_n_m2: float = 0.71
    mass_per_length_kg_m: float = 0.47916
    half_thickness_m: float = 0.41e-3
    width_m: float = 0.0744
    gauge_positions_m: tuple[float, ...] = (0.05, 0.5)
    damping_ratios: tuple[float, float] = (0.014301420732491398, 0.0022820591756842214)

    def __post_init__(self) -> None:
        for name in ("length_m", "bending_stiffness_n_m2", "mass_per_length_kg_m", "half_thickness_m", "width_m"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        if not all(0.0 <= s <= self.length_m for s in self.gauge_positions_m):
            raise ValueError(f"gauge_positions_m must lie in [0, {self.length_m}], got {self.gauge_positions_m!r}")
        if len(self.damping_ratios) != 2 or not all(0.0 <= z < 1.0 for z in self.damping_ratios):
            raise ValueError(f"damping_ratios must be two values in [0, 1), got {self.damping_ratios!r}")
        self.rayleigh  # validates the pair

    @property
    def clamped_free_omega_rad_s(self) -> tuple[float, float]:
        """ω1, ω2 of the bare clamped-free arm, β_n² sqrt(EI/ρL⁴) (rad/s)."""
        c = math.sqrt(self.bending_stiffness_n_m2 / (self.mass_per_length_kg_m * self.length_m**4))
        return (_CLAMPED_FREE_BETA[0] ** 2 * c, _CLAMPED_FREE_BETA[1] ** 2 * c)

    @property
    def rayleigh(self) -> tuple[float, float]:
        """(α (1/s), β (s)) of C = αM + βK giving ``damping_ratios`` at ω1, ω2.

        ζ = α/(2ω) + βω/2.  Round-off negatives (|·| below 1e-9 of the
        pair's scale) are returned as 0.

        Raises
        ------
        ValueError
            If ζ2/ζ1 lies outside [ω1/ω2, ω2/ω1] (a negative α or β).
        """
        w1, w2 = self.clamped_free_omega_rad_s
        z1, z2 = self.damping_ratios
        d = w2 * w2 - w1 * w1
        alpha = 2.0 * w1 * w2 * (z1 * w2 - z2 * w1) / d
        beta = 2.0 * (z2 * w2 - z1 * w1) / d
        scale = z1 + z2
        if -1e-9 * scale * w1 <= alpha < 0.0:
            alpha = 0.0
        if -1e-9 * scale / w2 <= beta < 0.0:
            beta = 0.0
        if alpha < 0.0 or beta < 0.0:
            raise ValueError(
                f"damping_ratios={self.damping_ratios!r} need a negative Rayleigh coefficient "
                f"(alpha={alpha!r}, beta={beta!r}); zeta2/zeta1 must lie in [w1/w2, w2/w1]"
            )
        return alpha, beta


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
    forearm_motor_mass_kg : float
        The forearm's motor, concatenated on the cart (articulated only):
        seed 004 "the mass M includes the mass of the new motor".  FITTED to
        Table 2's cart pole (6.8068 1/s) with everything else from Table 1
        (Table 4 gives only the arm motor's m_1; what m_1 would give instead:
        docs/cart_arm.md (params.py, "The forearm motor's mass")).  Motor and wire pulley together;
        it only translates with the cart.
    extra_cart_mass_kg : float
        Any further mass moving with the cart (carriage, pulley, ...) (kg).
        FITTED (Table 1: the cart pole and the first mode).
    pulley_radius_m : float
        r (m) of the cart's drive pulley.  FITTED, an effective value (see
        the module docstring).
    elbow_mass_kg : float
        Point mass at the elbow (forearm hinge) (kg).  FITTED to Table 2: 0
        (at its bound: any mass lowers every articulated mode; the numbers:
        docs/cart_arm.md (params.py, "The elbow mass")), as seed 004's eq. 12 has none.
    elbow_ratio : float
        Wire ratio n_w, forearm-motor output rad per rad of the forearm's
        absolute angle φ2 = θ1 + ψ1'(L) q1 + θ2 (-): 1, from seed 004 eq. 16
        (B and M̄ carry the arm motor's entries N_g K_t/R_a and I_m N_g²
        unchanged, i.e. equal pulleys).  Not fitted: a free fit of the
        frequencies alone moves the forearm motor's real pole off the one
        Table 2 shows twice (docs/cart_arm.md (params.py, "The wire ratio")).
    cart_motor, arm_motor, forearm_motor : DCMotorParams
    arm, forearm : FlexibleArmParams
    """

    articulated: bool = False
    cart_mass_kg: float = 0.588
    hub_mass_kg: float = 0.92
    forearm_motor_mass_kg: float = 0.655013
    extra_cart_mass_kg: float = 0.0
    pulley_radius_m: float = 0.836378
    elbow_mass_kg: float = 0.0
    elbow_ratio: float = 1.0
    cart_motor: DCMotorParams = field(default_factory=_cart_motor)
    arm_motor: DCMotorParams = field(default_factory=_arm_motor)
    forearm_motor: DCMotorParams = field(default_factory=_arm_motor)
    arm: FlexibleArmParams = field(default_factory=FlexibleArmParams)
    forearm: FlexibleArmParams = field(default_factory=FlexibleArmParams)

    @property
    def total_cart_mass_kg(self) -> float:
        """M (eq. 4/12): everything that translates with the cart, arms excluded (kg)."""
        motors = self.hub_mass_kg + (self.forearm_motor_mass_kg if self.articulated else 0.0)
        return self.cart_mass_kg + motors + self.extra_cart_mass_kg
