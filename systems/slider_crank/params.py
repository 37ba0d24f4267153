"""Physical parameters of the flexible slider-crank (seed 003, Sec. 4), SI, units in the names.

Plain Python, no MuJoCo.  Every default is the paper's value (Sec. 4, first
paragraph, unless noted); what the paper leaves out or misprints is stated
at the field and in ``docs/slider_crank.md``:

* **Density.** Printed ``ρ = 0.007834 N s²/m⁴``.  A steel density in those
  units is 7834 kg/m³; 0.007834 is its value in kg/cm³ (× 1e-6).  With 7834
  the rod's mass ρAl = 0.03781 kg equals the piston mass M4 = 0.03781 kg,
  which is what the paper's S4 = M4/(ρAl) = 1 implies (Sec. 4.1 uses
  ``S4 + 1`` etc. with no other value of S4 given), so 7834 kg/m³ is used.
* **Damping.** ε1 = C_x/(ρA ω_T), ε2 = C_y/(ρA ω_T), ε3 = C_ψ/(ρA ω_T)
  (Sec. 2.2) are dimensionless.  ε2 = 0.2 is a viscous force per length
  C_y v_t proportional to the rod's mass: mass-proportional damping with
  α = ε2 ω_T = 693 1/s, i.e. modal damping α/(2 ω_n) ≈ 0.1/n²; ε3 adds
  ε3 π²/2 = 0.0049 to every mode: ζ1 = 0.105, ζ2 = 0.030, ζ3 = 0.016
  (:meth:`DampingParams.modal_damping_ratio`).  ε1 (axial) acts on the
  axial motion, which the model recovers quasi-statically (no axial DOF).
* **Crank.** The paper's crank is a uniform bar of mass M2 rotating about O:
  T2 = M2 r² θ_t²/6 (eq. A20).
* **Gravity.** None: the paper's equations have no gravity term (a
  horizontal mechanism).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

#: Physics time step (s): 80 steps per period of the rod's third mode (4874 Hz), the tuned chain explicit-stable
#: (max ω Δt = 0.5) and the loop closure (solref 2 Δt) stiff enough for a gap below 1 µm under the ~800 N
#: inertia force at B (measured 0.3 µm; 5 µs gives 1.2 µm, 4 µs 0.75 µm).
TIMESTEP_S = 2.5e-6
#: Control period of the drive's speed/position loop (s): 20 kHz, typical of a
#: servo drive's current loop rate, 5.8 samples per period of the rod's first mode.
CONTROL_PERIOD_S = 5e-5


def _check_positive(params) -> None:
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        if isinstance(value, (int, float)) and not (math.isfinite(value) and value > 0):
            raise ValueError(f"{type(params).__name__}.{f.name} must be finite and > 0, got {value!r}")


@dataclass(frozen=True)
class RodParams:
    """The flexible connecting rod AB: a solid steel cylinder (Sec. 4).

    Attributes
    ----------
    length_m : float
        l = 0.1524 m (6 in).
    diameter_m : float
        d = 6.35 mm (1/4 in).
    youngs_modulus_pa : float
        E = 2.068e11 Pa.
    shear_modulus_pa : float
        G = 80e9 Pa.
    shear_coefficient : float
        K = 0.886 (Timoshenko's coefficient of a solid circle, 6(1+ν)/(7+6ν) for ν ≈ 0.29).
    second_moment_m4 : float
        I = 7.981e-11 m⁴ as printed (π d⁴/64 = 7.9811e-11).
    density_kg_m3 : float
        ρ = 7834 kg/m³ (printed 0.007834 "N s²/m⁴": the kg/cm³ value, see the module docstring).
    """

    length_m: float = 0.1524
    diameter_m: float = 0.00635
    youngs_modulus_pa: float = 2.068e11
    shear_modulus_pa: float = 80e9
    shear_coefficient: float = 0.886
    second_moment_m4: float = 7.981e-11
    density_kg_m3: float = 7834.0

    def __post_init__(self) -> None:
        _check_positive(self)

    @property
    def area_m2(self) -> float:
        """A = π d²/4 (m²)."""
        return math.pi * self.diameter_m**2 / 4.0

    @property
    def mass_per_length_kg_m(self) -> float:
        """ρA (kg/m)."""
        return self.density_kg_m3 * self.area_m2

    @property
    def mass_kg(self) -> float:
        """ρAl (kg): 0.03781 kg, = M4."""
        return self.mass_per_length_kg_m * self.length_m

    @property
    def bending_stiffness_n_m2(self) -> float:
        """EI (N m²)."""
        return self.youngs_modulus_pa * self.second_moment_m4

    @property
    def axial_stiffness_n(self) -> float:
        """EA (N)."""
        return self.youngs_modulus_pa * self.area_m2

    @property
    def shear_stiffness_n(self) -> float:
        """K G A (N)."""
        return self.shear_coefficient * self.shear_modulus_pa * self.area_m2

    @property
    def rotary_inertia_kg_m(self) -> float:
        """ρI (kg m)."""
        return self.density_kg_m3 * self.second_moment_m4

    @property
    def omega_t_rad_s(self) -> float:
        """ω_T = π² sqrt(EI/(ρA l⁴)) (Sec. 2.2), 3466 rad/s: the Euler-Bernoulli first pinned-pinned mode."""
        return math.pi**2 * math.sqrt(self.bending_stiffness_n_m2 / (self.mass_per_length_kg_m * self.length_m**4))

    def beam(self):
        """The rod as a :class:`fem.timoshenko.TimoshenkoBeam` (shear and rotary inertia included)."""
        from fem.timoshenko import TimoshenkoBeam

        return TimoshenkoBeam(self.length_m, self.bending_stiffness_n_m2, self.shear_stiffness_n,
                              self.mass_per_length_kg_m, self.rotary_inertia_kg_m)


@dataclass(frozen=True)
class MechanismParams:
    """Crank and piston (Sec. 4).

    Attributes
    ----------
    crank_ratio : float
        R = r/l = 0.3.
    crank_mass_kg : float
        M2 = 0.2 kg, a uniform bar about O (eq. A20: T2 = M2 r² θ_t²/6).
    piston_mass_kg : float
        M4 = 0.03781 kg.
    friction_coefficient : float
        μ of the slider; the paper's runs set none, 0 (the term μN of eq. A22 vanishes).
    """

    crank_ratio: float = 0.3
    crank_mass_kg: float = 0.2
    piston_mass_kg: float = 0.03781
    friction_coefficient: float = 0.0

    def __post_init__(self) -> None:
        for name in ("crank_ratio", "crank_mass_kg", "piston_mass_kg"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"MechanismParams.{name} must be finite and > 0, got {value!r}")
        if not 0.0 < self.crank_ratio < 1.0:
            raise ValueError(f"MechanismParams.crank_ratio must be in (0, 1) for a full-turn crank, got {self.crank_ratio!r}")
        if not (math.isfinite(self.friction_coefficient) and self.friction_coefficient >= 0.0):
            raise ValueError(f"MechanismParams.friction_coefficient must be >= 0, got {self.friction_coefficient!r}")


@dataclass(frozen=True)
class MotorParams:
    """The PM synchronous servo motor under field-oriented control (Sec. 4, Fig. 3).

    Attributes
    ----------
    torque_constant_n_m_a : float
        K_t = 0.6732 N m/A.
    rotor_inertia_kg_m2 : float
        J_m = 1.32e-3 kg m² (printed N m s²).
    viscous_damping_n_m_s_rad : float
        B_m = 5.78e-3 N m s/rad.
    gear_ratio : float
        g_r = 1.
    current_bandwidth_rad_s : float
        Closed current loop of the FOC drive as a first-order lag (rad/s); the paper's
        loop is ideal (i_q = i_q*).  Used only when the plant option ``current_loop`` is on;
        2π·2 kHz is a typical servo drive's current-loop bandwidth (not the paper's).
    """

    torque_constant_n_m_a: float = 0.6732
    rotor_inertia_kg_m2: float = 1.32e-3
    viscous_damping_n_m_s_rad: float = 5.78e-3
    gear_ratio: float = 1.0
    current_bandwidth_rad_s: float = 2.0 * math.pi * 2000.0

    def __post_init__(self) -> None:
        _check_positive(self)


@dataclass(frozen=True)
class DampingParams:
    """The paper's dimensionless damping (Sec. 4): ε_k = C_k/(ρA ω_T), C_k per unit length.

    Attributes
    ----------
    epsilon_axial : float
        ε1 = 0.2 (C_x on u_t).
    epsilon_transverse : float
        ε2 = 0.2 (C_y on v_t).
    epsilon_rotation : float
        ε3 = 0.001 (C_ψ on ψ_t).
    """

    epsilon_axial: float = 0.2
    epsilon_transverse: float = 0.2
    epsilon_rotation: float = 0.001

    def __post_init__(self) -> None:
        _check_positive(self)

    def rayleigh_alpha_1_s(self, rod: RodParams) -> float:
        """α = C_y/(ρA) = ε2 ω_T (1/s): the transverse damping as mass-proportional damping."""
        return self.epsilon_transverse * rod.omega_t_rad_s

    def modal_damping_ratio(self, rod: RodParams, omega_rad_s: float) -> float:
        """ζ of a bending mode at ``omega_rad_s``: ε2 ω_T/(2ω) + ε3 π²/2 (-).

        The transverse term C_y v_t is mass-proportional (α = ε2 ω_T).  The
        rotation term: in eq. 13e, ζ²Ψ̈ + ε3 Ψ̇ + ... (eq. 3e times ζ²), with
        Ψ_m slaved to its bending mode (Ψ_m ≈ mπ g_m) dissipates ε3 (mπ)² ġ_m²,
        a damping ε3 (mπ)² ω_T on a mode of frequency ≈ m² ω_T: ζ = ε3 π²/2 for
        every mode (0.0049).  ζ1 = 0.105, ζ2 = 0.030, ζ3 = 0.016.
        """
        return self.rayleigh_alpha_1_s(rod) / (2.0 * float(omega_rad_s)) + self.epsilon_rotation * math.pi**2 / 2.0


@dataclass(frozen=True)
class DisturbanceParams:
    """The external force on the slider (Sec. 4.2.1): F = 49 N for 50 ≤ τ ≤ 200.

    Attributes
    ----------
    force_n : float
        F (N), along +X (the paper's F i of eq. A22).
    start_tau, end_tau : float
        Window in dimensionless time τ = ω_T t.
    """

    force_n: float = 49.0
    start_tau: float = 50.0
    end_tau: float = 200.0


@dataclass(frozen=True)
class SliderCrankParams:
    """Everything physical about the flexible slider-crank."""

    rod: RodParams = field(default_factory=RodParams)
    mechanism: MechanismParams = field(default_factory=MechanismParams)
    motor: MotorParams = field(default_factory=MotorParams)
    damping: DampingParams = field(default_factory=DampingParams)
    disturbance: DisturbanceParams = field(default_factory=DisturbanceParams)

    @property
    def crank_length_m(self) -> float:
        """r = R l (m)."""
        return self.mechanism.crank_ratio * self.rod.length_m

    @property
    def omega_t_rad_s(self) -> float:
        return self.rod.omega_t_rad_s

    @property
    def mass_ratio_piston(self) -> float:
        """S4 = M4/(ρAl) (-): 1.000 with ρ = 7834 kg/m³."""
        return self.mechanism.piston_mass_kg / self.rod.mass_kg
