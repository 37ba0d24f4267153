"""Parameters of the valve-controlled cylinder, one frozen dataclass per concept.

Each default is the thesis value (Mäkinen 2016) with its table or equation,
or a documented choice where the thesis gives no number.  The cylinder's own
dimensions (bore, rod, stroke, hence the areas) live in :class:`CylinderParams`;
the closed chain it sits in (:class:`systems.boom.params.geometry.ClosedChainGeometry`)
only holds the pin positions and takes the stroke from here where it needs it.

Pressures are **gauge** (relative to the atmosphere, ``p_atm`` = 101 325 Pa)
everywhere in this package: that is what the transducers read, and it is what
eq. 5.140 needs (with absolute pressures the atmosphere pushing on the rod
section, (A_a - A_b) p_atm ≈ 49 N, would have to be subtracted).

Choices made here (see each field for the justification)
---------------------------------------------------------
* supply pressure p_s = 200 bar: the static holding force is 5.3 kN at x = 0
  (p_a ≈ 57 bar with p_b = p_r) and 4.1 kN at full stroke; with the 800 N
  break-away friction and ~4 kN of dynamic force for accelerating the boom
  (about 4000 kg effective mass at the piston, 1 m/s² of piston acceleration)
  the worst case is ≈ 10 kN, i.e. p_a ≈ 105 bar, so 200 bar leaves ~95 bar for
  the valve pressure drops (the valve is sized for 35 bar per edge) and a 3.6×
  force margin on holding.  It stays well below the 320 bar of the machinery
  and the 315 bar of the 4WRPEH, and 200 bar plus the relief margin stays
  inside the 0-250 bar transducer range, so the controller sees every
  pressure the plant can reach.
* relief pressure 230 bar: a relief (and port shock) valve is normally set
  10-15 % above the pump's compensator setting; 230 bar < 250 bar keeps even
  a relief-limited chamber pressure inside the transducer range.
* return pressure p_r = 3 bar: back-pressure of the return line (return
  filter, oil cooler and a few metres of hose) at a few tens of L/min is
  typically 2-5 bar; p_r > 0 as eq. 5.136-5.137 require, and it keeps the
  suction side of the cylinder above atmospheric pressure.
* dead volumes: 1.0 m of 3/8" (9.5 mm ID) hose between the valve and each
  cylinder port, the usual size for the 24-40 L/min NG6 valve class, plus
  10 cm³ of valve-port / subplate / cylinder-port and end-cap clearance:
  V_0 ≈ 81 cm³ per side (the full-stroke swept volume is 289 cm³ on the piston
  side), so x = 0 and x = stroke are not singular (thesis eq. 5.138-5.139 with
  V = A x are).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

__all__ = [
    "ATMOSPHERIC_PRESSURE_PA",
    "CylinderParams",
    "FluidParams",
    "FrictionParams",
    "HydraulicsParams",
    "SupplyParams",
    "TransducerParams",
    "ValveParams",
]

#: Standard atmosphere (Pa); converts the gauge pressures used here to absolute.
ATMOSPHERIC_PRESSURE_PA: float = 101_325.0


def _finite(obj: object, name: str) -> float:
    value = getattr(obj, name)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return float(value)


def _positive(obj: object, *names: str) -> None:
    for name in names:
        if not _finite(obj, name) > 0.0:
            raise ValueError(f"{name} must be > 0, got {getattr(obj, name)!r}")


def _nonnegative(obj: object, *names: str) -> None:
    for name in names:
        if not _finite(obj, name) >= 0.0:
            raise ValueError(f"{name} must be >= 0, got {getattr(obj, name)!r}")


@dataclass(frozen=True)
class ValveParams:
    """4/3 servo valve, Bosch Rexroth 4WRPEH class (thesis Ch. 2, Sec. 5.6.2).

    Attributes
    ----------
    c_p1, c_n1, c_p2, c_n2 : float
        Flow coefficients of eq. 5.136-5.137 (m³ s⁻¹ Pa⁻½ V⁻¹), Table 6.2:
        all 2.1e-8.  ``c_p1``: P→A, ``c_n1``: A→T, ``c_p2``: P→B,
        ``c_n2``: B→T.  At 10 V and 35 bar per edge this is 23.6 L/min, the
        24 L/min size of the 2-40 L/min (at Δp = 70 bar) range of Ch. 2.
    command_limit_v : float
        The valve voltage is saturated at ±command_limit_v (V); the spool
        position (expressed in volts of command) is limited to the same range
        (the spool stroke).
    spool_dynamics : bool
        True: second-order spool, x_v'' = ω²(u - x_v) - 2ζω x_v'.  False: the
        spool position equals the (saturated) command, the thesis' assumption
        of Sec. 5.6.2 ("proportional to its control voltage within a frequency
        range of interest").
    spool_bandwidth_hz : float
        Natural frequency ω/2π of the spool (Hz), 100: the order of the
        small-signal bandwidth of high-response valves of the 4WRPEH 6 class.
    spool_damping_ratio : float
        ζ of the spool (-), ≈ 0.7.
    valve_leakage_m3_per_s_pa : float
        Laminar leakage of each control edge of the (zero-lapped) spool,
        Q = C (p_high - p_low), always present: P→A, A→T, P→B, B→T
        (m³ s⁻¹ Pa⁻¹).  Default 0 (the thesis has none).  A realistic value
        for the NG6 size is ~1e-13 (≈ 0.3 L/min total at 100 bar).
    """

    c_p1: float = 2.1e-8
    c_n1: float = 2.1e-8
    c_p2: float = 2.1e-8
    c_n2: float = 2.1e-8
    command_limit_v: float = 10.0
    spool_dynamics: bool = True
    spool_bandwidth_hz: float = 100.0
    spool_damping_ratio: float = 0.7
    valve_leakage_m3_per_s_pa: float = 0.0

    def __post_init__(self) -> None:
        _positive(self, "c_p1", "c_n1", "c_p2", "c_n2", "command_limit_v",
                  "spool_bandwidth_hz", "spool_damping_ratio")
        _nonnegative(self, "valve_leakage_m3_per_s_pa")
        if not isinstance(self.spool_dynamics, bool):
            raise ValueError(f"spool_dynamics must be a bool, got {self.spool_dynamics!r}")

    @property
    def spool_omega_rad_s(self) -> float:
        """Spool natural angular frequency ω (rad/s)."""
        return 2.0 * math.pi * self.spool_bandwidth_hz


@dataclass(frozen=True)
class SupplyParams:
    """Constant-pressure supply, relief valve and return line (Ch. 2).

    Attributes
    ----------
    supply_pressure_pa : float
        p_s (Pa gauge), 200 bar; see the module docstring for the sizing.
    relief_pressure_pa : float
        Relief setting (Pa gauge), 230 bar.  Modelled as ideal pressure
        limiting at each chamber (the machinery's relief valve seen through
        the open valve, and the port shock valves when it is closed): no
        chamber pressure ever exceeds it; the volume it spills is booked.
    return_pressure_pa : float
        p_r (Pa gauge), 3 bar.
    pump_flow_limit_m3_per_s : float
        Maximum pump flow, 260 L/min (Ch. 2).  When the open P-edge would
        pass more, the supply pressure at the valve sags to the value at
        which it passes exactly this flow (a pressure-compensated pump at its
        maximum displacement).  With the Table 6.2 coefficients one P-edge
        passes at most 2.1e-7·sqrt(p_s + 1 bar) ≈ 56 L/min, so the limit binds
        only for much larger valves.
    """

    supply_pressure_pa: float = 200e5
    relief_pressure_pa: float = 230e5
    return_pressure_pa: float = 3e5
    pump_flow_limit_m3_per_s: float = 260e-3 / 60.0

    def __post_init__(self) -> None:
        _positive(self, "supply_pressure_pa", "relief_pressure_pa", "pump_flow_limit_m3_per_s")
        _nonnegative(self, "return_pressure_pa")
        if not self.return_pressure_pa < self.supply_pressure_pa:
            raise ValueError(
                f"return_pressure_pa ({self.return_pressure_pa!r}) must be below "
                f"supply_pressure_pa ({self.supply_pressure_pa!r})"
            )
        if not self.relief_pressure_pa > self.supply_pressure_pa:
            raise ValueError(
                f"relief_pressure_pa ({self.relief_pressure_pa!r}) must be above "
                f"supply_pressure_pa ({self.supply_pressure_pa!r})"
            )


@dataclass(frozen=True)
class FluidParams:
    """Hydraulic oil (Sec. 5.6.2, Sec. 6.3).

    Attributes
    ----------
    bulk_modulus_pa : float
        Effective bulk modulus β of eq. 5.133/5.138-5.139 (Pa), 1.2 GPa.
        Sec. 6.3 prints "bulk modulus of 1200 GPa", a typo for 1200 MPa: mineral
        oil is 1.4-1.8 GPa, and hoses and entrained air bring the effective
        value to ~1 GPa; 1200 GPa would be six times stiffer than steel.
    entrained_air_fraction : float
        Free-air volume fraction α₀ at atmospheric pressure (-).  0 (default)
        gives a constant β.  > 0 switches on the entrained-air model
        β_e(p) = [(1-α₀) + α₀ (p₀/p)^(1/n)] / [(1-α₀)/β + α₀ (p₀/p)^(1/n)/(n p)]
        with absolute p and p₀ = 1 atm (isentropic/polytropic air pocket of
        index n in oil of modulus β); α₀ ≈ 0.001-0.01 is typical.
    polytropic_index : float
        n of the air model (-), 1.4 (adiabatic; 1 = isothermal).
    cavitation_pressure_abs_pa : float
        Absolute pressure floor (Pa abs), 0.1 bar: below roughly this, air
        comes out of solution and the oil's vapour cavities open (vapour
        pressure of mineral oil is far lower, but gaseous cavitation starts at
        ~0.1-0.3 bar abs).  Chamber pressures are never below it; the cavity
        volume is not tracked (the chamber refills as soon as flow returns).
    """

    bulk_modulus_pa: float = 1.2e9
    entrained_air_fraction: float = 0.0
    polytropic_index: float = 1.4
    cavitation_pressure_abs_pa: float = 1e4

    def __post_init__(self) -> None:
        _positive(self, "bulk_modulus_pa", "polytropic_index", "cavitation_pressure_abs_pa")
        _nonnegative(self, "entrained_air_fraction")
        if not self.entrained_air_fraction < 1.0:
            raise ValueError(
                f"entrained_air_fraction must be < 1, got {self.entrained_air_fraction!r}"
            )
        if not self.cavitation_pressure_abs_pa < ATMOSPHERIC_PRESSURE_PA:
            raise ValueError(
                f"cavitation_pressure_abs_pa must be below the atmosphere "
                f"({ATMOSPHERIC_PRESSURE_PA} Pa), got {self.cavitation_pressure_abs_pa!r}"
            )

    @property
    def cavitation_pressure_pa(self) -> float:
        """The cavitation floor as a gauge pressure (Pa, negative)."""
        return self.cavitation_pressure_abs_pa - ATMOSPHERIC_PRESSURE_PA


@dataclass(frozen=True)
class CylinderParams:
    """Cylinder Ø35/25-300 with its hoses (Ch. 2, eq. 5.138-5.140).

    The single source of the cylinder's dimensions: the plant (``mjcf``),
    the hydraulics and the controller's kinematics
    (:class:`systems.boom.controllers.vdc.kinematics.ClosedChainKinematics`) all read bore, rod and
    stroke from here.

    Attributes
    ----------
    bore_m, rod_m : float
        Piston and rod diameters (m), 35 mm and 25 mm (Ø35/25-300, Ch. 2).
    stroke_m : float
        Stroke l_0 of eq. 5.139 (m), 300 mm (Ch. 2).
    hose_inner_diameter_m : float
        Valve-to-cylinder hose bore (m), 3/8" = 9.5 mm.
    hose_length_a_m, hose_length_b_m : float
        Hose lengths to the piston-side (A) and rod-side (B) ports (m), 1.0.
    port_volume_m3 : float
        Oil volume per side in the valve ports, subplate, cylinder port and
        end-cap clearance at the end of stroke (m³), 10 cm³.
    piston_leakage_m3_per_s_pa : float
        Laminar leakage across the piston seal, Q = C (p_a - p_b)
        (m³ s⁻¹ Pa⁻¹).  Default 0 (sealed piston, as in the thesis).
    """

    bore_m: float = 0.035
    rod_m: float = 0.025
    stroke_m: float = 0.300
    hose_inner_diameter_m: float = 0.0095
    hose_length_a_m: float = 1.0
    hose_length_b_m: float = 1.0
    port_volume_m3: float = 10e-6
    piston_leakage_m3_per_s_pa: float = 0.0

    def __post_init__(self) -> None:
        _positive(self, "bore_m", "rod_m", "stroke_m", "hose_inner_diameter_m")
        if not self.rod_m < self.bore_m:
            raise ValueError(f"rod_m ({self.rod_m}) must be smaller than bore_m ({self.bore_m})")
        _nonnegative(self, "hose_length_a_m", "hose_length_b_m", "port_volume_m3",
                     "piston_leakage_m3_per_s_pa")
        for name in ("dead_volume_a_m3", "dead_volume_b_m3"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be > 0 (give a hose or a port volume), got 0")

    @property
    def piston_area_a_m2(self) -> float:
        """A_a, piston side (m²)."""
        return 0.25 * math.pi * self.bore_m**2

    @property
    def piston_area_b_m2(self) -> float:
        """A_b, rod side (annulus) (m²)."""
        return 0.25 * math.pi * (self.bore_m**2 - self.rod_m**2)

    @property
    def hose_area_m2(self) -> float:
        return 0.25 * math.pi * self.hose_inner_diameter_m**2

    @property
    def dead_volume_a_m3(self) -> float:
        """Piston-side volume at x = 0 (m³): hose + ports."""
        return self.hose_area_m2 * self.hose_length_a_m + self.port_volume_m3

    @property
    def dead_volume_b_m3(self) -> float:
        """Rod-side volume at x = stroke (m³): hose + ports."""
        return self.hose_area_m2 * self.hose_length_b_m + self.port_volume_m3


@dataclass(frozen=True)
class FrictionParams:
    """Piston friction, eq. 5.119-5.127, Table 6.3.

    Attributes
    ----------
    k_cp_n, k_cn_n : float
        Coulomb levels for positive / negative bristle deflection (N), 600.
    k_vp_n_s_per_m, k_vn_n_s_per_m : float
        Stribeck/viscous coefficients (N s/m), -1800; with Φ = -1 the viscous
        term of eq. 5.121 is +1800 ẋ N.
    phi : float
        Φ(ẋ) of eq. 5.121, chosen constant -1 in Sec. 5.6.1.
    k_fp_n, k_fn_n : float
        Presliding (break-away) levels of eq. 5.123 (N), 800.
    z_ss_m : float
        Bristle deflection limit z_ss of eq. 5.120/5.122 (m), 1e-4.
    delta_per_n : float
        δ of eq. 5.124 (1/N), 1.
    delta1_s_per_m : float
        δ₁ of eq. 5.126 (s/m), 500: 𝓛 = 1/2 at a filtered speed of 2 mm/s.
    k0_n : float
        dc offset k_0 of eq. 5.121 (N).  Not in Table 6.3, so 0.
    speed_filter_rate_per_s : float
        The 10 of eq. 5.127 (1/s): d x̃/dt = 10 (|ẋ| - x̃).
    """

    k_cp_n: float = 600.0
    k_cn_n: float = 600.0
    k_vp_n_s_per_m: float = -1800.0
    k_vn_n_s_per_m: float = -1800.0
    phi: float = -1.0
    k_fp_n: float = 800.0
    k_fn_n: float = 800.0
    z_ss_m: float = 1e-4
    delta_per_n: float = 1.0
    delta1_s_per_m: float = 500.0
    k0_n: float = 0.0
    speed_filter_rate_per_s: float = 10.0

    def __post_init__(self) -> None:
        _nonnegative(self, "k_cp_n", "k_cn_n", "k_fp_n", "k_fn_n")
        _finite(self, "k_vp_n_s_per_m")
        _finite(self, "k_vn_n_s_per_m")
        _finite(self, "phi")
        _finite(self, "k0_n")
        _positive(self, "z_ss_m", "delta_per_n", "delta1_s_per_m", "speed_filter_rate_per_s")

    @property
    def theta(self) -> tuple[float, ...]:
        """θ_f of eq. 5.131: (k_cp, k_cn, k_0, k_vp, k_vn, k_fp, k_fn)."""
        return (self.k_cp_n, self.k_cn_n, self.k0_n, self.k_vp_n_s_per_m,
                self.k_vn_n_s_per_m, self.k_fp_n, self.k_fn_n)


@dataclass(frozen=True)
class TransducerParams:
    """Pressure transducers for p_a, p_b, p_s (Unik 5000 / Trafag 8891 class).

    Attributes
    ----------
    range_min_pa, range_max_pa : float
        Measuring range (Pa gauge), 0-250 bar; readings saturate at the ends.
    noise_std_fraction_fs : float
        White noise, one standard deviation, as a fraction of the full-scale
        span (-): 0.1 % FS = 0.25 bar.  The transducers' own accuracy class
        is 0.04-0.1 % FS (non-linearity, hysteresis, repeatability); 0.1 % FS
        of random noise covers them plus the analogue chain and EMI of a
        hydraulic test bench.
    adc_bits : int
        Resolution of the ADC over the range, 16 bit: one step is
        250 bar / (2**16 - 1) = 381 Pa.
    """

    range_min_pa: float = 0.0
    range_max_pa: float = 250e5
    noise_std_fraction_fs: float = 1e-3
    adc_bits: int = 16

    def __post_init__(self) -> None:
        _finite(self, "range_min_pa")
        _finite(self, "range_max_pa")
        _nonnegative(self, "noise_std_fraction_fs")
        if not self.range_max_pa > self.range_min_pa:
            raise ValueError(
                f"range_max_pa ({self.range_max_pa!r}) must be above range_min_pa "
                f"({self.range_min_pa!r})"
            )
        if isinstance(self.adc_bits, bool) or not isinstance(self.adc_bits, int) \
                or not 1 <= self.adc_bits <= 32:
            raise ValueError(f"adc_bits must be an integer in 1..32, got {self.adc_bits!r}")

    @property
    def span_pa(self) -> float:
        return self.range_max_pa - self.range_min_pa

    @property
    def noise_std_pa(self) -> float:
        """Noise standard deviation (Pa)."""
        return self.noise_std_fraction_fs * self.span_pa

    @property
    def quantisation_step_pa(self) -> float:
        """One ADC step (Pa)."""
        return self.span_pa / (2**self.adc_bits - 1)


@dataclass(frozen=True)
class HydraulicsParams:
    """Everything the hydraulic actuator model needs."""

    valve: ValveParams = field(default_factory=ValveParams)
    supply: SupplyParams = field(default_factory=SupplyParams)
    fluid: FluidParams = field(default_factory=FluidParams)
    cylinder: CylinderParams = field(default_factory=CylinderParams)
    friction: FrictionParams = field(default_factory=FrictionParams)
    transducer: TransducerParams = field(default_factory=TransducerParams)

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            expected = {"valve": ValveParams, "supply": SupplyParams, "fluid": FluidParams,
                        "cylinder": CylinderParams, "friction": FrictionParams,
                        "transducer": TransducerParams}[f.name]
            if not isinstance(value, expected):
                raise ValueError(f"{f.name} must be a {expected.__name__}, got {value!r}")
        if not self.fluid.cavitation_pressure_pa < self.supply.return_pressure_pa:
            raise ValueError(
                f"the cavitation floor ({self.fluid.cavitation_pressure_pa!r} Pa gauge) must be "
                f"below return_pressure_pa ({self.supply.return_pressure_pa!r})"
            )
