"""Parameters of seed 001's two-cylinder heavy-duty hydraulic crane (Koivumäki & Mattila, T-RO 2015).

What the paper gives (Sec. VI-A) and what is reconstructed here
-----------------------------------------------------------------
GIVEN (seed 001, Sec. VI-A, Table I):

* cylinders 80/45×545 (bore 80 mm, rod 45 mm, stroke 545 mm), both;
* payload M = 475 kg (Fig. 1), reach "about 3.2 meters" (Sec. VI-C);
* valve Bosch 4WRPEH10: 100 dm³/min at Δp = 3.5 MPa per notch, 100 Hz bandwidth;
* controller sample time 3 ms;
* encoders Heidenhain ROD 456 (5000 inc/rev) with IVB interpolation on joints 1 and 2,
  "theoretical piston position resolution < 1.2·10⁻³ mm";
* pressure transmitters Druck PTX1400, 25 MPa range;
* piston friction "about 1~2 kN" (Sec. III);
* environment: wooden pallets on a rubber mat, best-fit stiffness ≈ 2.25·10⁵ N/m,
  non-linear (Fig. 9: about −8 kN at −0.035 m).

RECONSTRUCTED (not in the paper; every value below says why it was chosen):
link lengths, pin positions, masses and inertias, supply pressure, hoses,
friction split, spool damping, encoder interpolation factor, environment law,
contact friction.  The reconstruction is a consistent crane of this size: the
two links of 1.6 m give the 3.2 m reach, the lift cylinder's short lever
passes about 0.1 N of its friction to the foot per N (seed 001 Sec. III), and
at full reach (boom 10°, jib −10° relative) both cylinders hold M with margin
(tests/systems/crane/test_crane_model.py checks ≥ 1.2× on the piston side at
the chosen 22 MPa).

Coordinates
-----------
Planar, in the vertical plane: X horizontal (outward, the paper's X of {C}),
Y up (the paper's Y of {C}).  The origin is joint 1 (boom pivot).  The boom
angle q1 is measured from X (CCW positive, up); the jib angle q2 relative to
the boom (CCW positive).  Body-frame points are given in the body's frame:
base frame = world at joint 1; boom frame at joint 1 with x toward joint 2;
jib frame at joint 2 with x toward the jib tip.  In MuJoCo the plane is x-z
(:mod:`systems.crane.model`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from hydraulics.params import (
    CylinderParams,
    FluidParams,
    FrictionParams,
    HydraulicsParams,
    SupplyParams,
    TransducerParams,
    ValveParams,
)
from vdc.rigid import RigidBodyParams

#: Controller sample time (s): seed 001 Sec. VI-A ("set to 3 ms since the turnaround time was 2.8 ms").
CRANE_SAMPLE_TIME_S: float = 0.003

#: Physics step (s) of :mod:`systems.crane.model` (importable without MuJoCo).
CRANE_DEFAULT_TIMESTEP_S = 0.0005

#: Payload M (kg), seed 001 Sec. VI-A.
PAYLOAD_KG: float = 475.0


def _check_positive(obj: object, *names: str) -> None:
    for name in names:
        v = getattr(obj, name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not v > 0.0:
            raise ValueError(f"{type(obj).__name__}.{name} must be a finite number > 0, got {v!r}")


@dataclass(frozen=True)
class CraneGeometry:
    """Link lengths and pin positions (m), RECONSTRUCTED (see the module docstring for frames).

    Attributes
    ----------
    boom_length_m : float
        Joint 1 → joint 2, 1.6 m: half of the 3.2 m reach (seed 001 Sec. VI-C).
    jib_length_m : float
        Joint 2 → jib tip, 1.6 m: the other half.
    cyl1_base_pin_m : (float, float)
        Lift-cylinder pin on the base, in the base frame: (0.10, −0.95), low on
        the column, nearly under joint 1.  Chosen with the boom pin for seed
        001's friction reflection (Sec. III: the geometry scales piston friction
        at the tool down "by an order of magnitude (10 times, for example)"):
        the foot's Y force per N of lift-cylinder force, a column of J_x^{-T}
        (eq. 15), is about lever / (foot's distance from joint 1), so 0.1 N/N at
        the 2.5-3.0 m working reach needs a lever of ≈ 0.21 m (measured
        0.100-0.103 N/N, docs/crane.md "crane:reflection").  The first
        reconstruction (base (0.25, −0.75), boom (0.65, −0.15), lever
        0.52-0.59 m) passed 0.26-0.28 N/N.  Stroke 0.20-0.26 m on the working
        path, 0.19 m at full reach.
    cyl1_boom_pin_m : (float, float)
        Lift-cylinder pin on the boom, in the boom frame: (0.20, −0.08) (a short
        bracket under the boom root, as on loader cranes whose lift cylinder
        sits close to the column); lever 0.21-0.215 m.  The price of the short
        lever is the holding force: 76.9-86.2 kN on the working path and
        89.3 kN at full reach (≈ 0.8 of the 110.6 kN piston-side capacity at
        the 22 MPa supply, :func:`crane_supply`).
    cyl2_boom_pin_m : (float, float)
        Jib-cylinder pin on the boom, boom frame: (0.75, −0.20) (under the boom).
    cyl2_jib_pin_m : (float, float)
        Jib-cylinder pin on the jib, jib frame: (0.276, −0.207) (a bracket
        under the jib, 0.345 m from joint 2): stroke range at relative jib
        angles ≈ −70°…+3°, lever 0.24-0.34 m; the payload's weight
        compresses both cylinders (they hold on the piston side).
    cyl1_closed_length_m, cyl2_closed_length_m : float
        x₃₀ of eq. 45: pin-to-pin length at zero stroke (m), 0.72 and 0.70
        (stroke 0.545 m + ~0.16-0.18 m of end caps, piston and eyes, the usual
        build length of an 80 mm mill-type cylinder).
    foot_m : (float, float)
        Centre of the end-effector's contact sphere in the jib frame:
        (1.6, −0.55), under the jib tip below the payload; frame {G} of Fig. 2/4.
    foot_radius_m : float
        Radius of that sphere (m), 0.05.
    """

    boom_length_m: float = 1.6
    jib_length_m: float = 1.6
    cyl1_base_pin_m: tuple[float, float] = (0.10, -0.95)
    cyl1_boom_pin_m: tuple[float, float] = (0.20, -0.08)
    cyl2_boom_pin_m: tuple[float, float] = (0.75, -0.20)
    cyl2_jib_pin_m: tuple[float, float] = (0.276, -0.207)
    cyl1_closed_length_m: float = 0.72
    cyl2_closed_length_m: float = 0.70
    foot_m: tuple[float, float] = (1.6, -0.55)
    foot_radius_m: float = 0.05

    def __post_init__(self) -> None:
        _check_positive(self, "boom_length_m", "jib_length_m", "cyl1_closed_length_m", "cyl2_closed_length_m",
                        "foot_radius_m")
        for name in ("cyl1_base_pin_m", "cyl1_boom_pin_m", "cyl2_boom_pin_m", "cyl2_jib_pin_m", "foot_m"):
            v = getattr(self, name)
            if len(v) != 2 or not all(math.isfinite(float(c)) for c in v):
                raise ValueError(f"CraneGeometry.{name} must be two finite numbers (m), got {v!r}")


@dataclass(frozen=True)
class CraneBodies:
    """Rigid bodies (kg, m, kg m²), RECONSTRUCTED; CoM in the body frame, I_zz about the CoM.

    Attributes
    ----------
    boom : RigidBodyParams
        Boom, frame at joint 1: 160 kg (a 200×150×8 mm steel box of 1.7 m with
        brackets, ≈ 75 kg/m), CoM at 0.8 m, I_zz = m·1.7²/12 ≈ 38.5 kg m².
    jib : RigidBodyParams
        Jib without payload, frame at joint 2: 110 kg (160×120×6 mm box, 1.7 m,
        plus the tip bracket), CoM at 0.75 m, I_zz ≈ 26.5 kg m².
    payload : RigidBodyParams
        M = 475 kg (seed 001), a 0.4 m steel-filled block fixed under the jib
        tip, given in the jib frame: CoM (1.6, −0.30), I_zz = m (0.4² + 0.4²)/12
        = 12.7 kg m².
    barrel1, barrel2 : RigidBodyParams
        Cylinder barrels (frame at the barrel pin, x along the cylinder):
        38 kg (Ø95×7.5 mm tube of 0.62 m with end caps and the oil inside),
        CoM 0.33 m from the pin, I_zz = m·0.66²/12 ≈ 1.4 kg m².
    rod1, rod2 : RigidBodyParams
        Piston and rod (frame at the rod-eye pin, x along the cylinder, i.e.
        the rod extends toward −x): Ø45 mm × 0.72 m rod (8.9 kg) + piston and
        eye ≈ 13 kg, CoM 0.36 m behind the eye, I_zz ≈ 0.6 kg m².
    """

    boom: RigidBodyParams = field(default_factory=lambda: RigidBodyParams(160.0, 0.80, 0.0, 38.5))
    jib: RigidBodyParams = field(default_factory=lambda: RigidBodyParams(110.0, 0.75, 0.0, 26.5))
    payload: RigidBodyParams = field(default_factory=lambda: RigidBodyParams(PAYLOAD_KG, 1.6, -0.30, 12.7))
    barrel1: RigidBodyParams = field(default_factory=lambda: RigidBodyParams(38.0, 0.33, 0.0, 1.4))
    rod1: RigidBodyParams = field(default_factory=lambda: RigidBodyParams(13.0, -0.36, 0.0, 0.6))
    barrel2: RigidBodyParams = field(default_factory=lambda: RigidBodyParams(38.0, 0.33, 0.0, 1.4))
    rod2: RigidBodyParams = field(default_factory=lambda: RigidBodyParams(13.0, -0.36, 0.0, 0.6))

    def object2(self) -> RigidBodyParams:
        """Jib + payload as one rigid body in the jib frame (object 2 of Fig. 2)."""
        return combine(self.jib, self.payload)


def combine(a: RigidBodyParams, b: RigidBodyParams) -> RigidBodyParams:
    """Two rigid bodies given in the same frame as one (mass, CoM, I_zz about the joint CoM)."""
    m = a.mass_kg + b.mass_kg
    cx = (a.mass_kg * a.com_x_m + b.mass_kg * b.com_x_m) / m
    cy = (a.mass_kg * a.com_y_m + b.mass_kg * b.com_y_m) / m
    izz = a.izz_kg_m2 + b.izz_kg_m2
    for body in (a, b):
        izz += body.mass_kg * ((body.com_x_m - cx) ** 2 + (body.com_y_m - cy) ** 2)
    return RigidBodyParams(m, cx, cy, izz)


def crane_valve() -> ValveParams:
    """Bosch 4WRPEH10 as the project's valve model (seed 001 Sec. VI-A).

    The nominal flow 100 L/min at Δp = 3.5 MPa per notch at the full 10 V
    gives, with Q = c u √Δp (eq. 72-73 of seed 001 and :mod:`hydraulics.valve`),
    c = (100e-3/60) / (10 · √3.5e6) = 8.91e-8 m³ s⁻¹ Pa⁻½ V⁻¹ for all four
    edges (a symmetric spool: the paper gives no edge-by-edge data).  Bandwidth
    100 Hz (given, "@ ±5 % signals"), damping 0.7 (RECONSTRUCTED, the
    project's default for the 4WRPEH class).
    """
    c = (100e-3 / 60.0) / (10.0 * math.sqrt(3.5e6))
    return ValveParams(c_p1=c, c_n1=c, c_p2=c, c_n2=c, command_limit_v=10.0, spool_dynamics=True,
                       spool_bandwidth_hz=100.0, spool_damping_ratio=0.7)


def crane_cylinder() -> CylinderParams:
    """80/45×545 (given) with 1.5 m of 1/2" (12.7 mm ID) hose per port (RECONSTRUCTED).

    Hoses: the 4WRPEH10 (NG10) is typically piped with 1/2" hose; 1.5 m from a
    valve block on the column to each cylinder port.  Port/end-cap volume 30 cm³.
    The dead volume is then 2.2e-4 m³ per side (≈ 8 % of the 2.74e-3 m³
    piston-side swept volume), so x = 0 and x = stroke are not singular.
    """
    return CylinderParams(bore_m=0.080, rod_m=0.045, stroke_m=0.545, hose_inner_diameter_m=0.0127,
                          hose_length_a_m=1.5, hose_length_b_m=1.5, port_volume_m3=30e-6)


def crane_friction() -> FrictionParams:
    """Piston friction "about 1~2 kN" (seed 001 Sec. III) in the project's friction model.

    RECONSTRUCTED split: Coulomb 1.2 kN, break-away (presliding) 1.6 kN, viscous
    6 kN/(m/s) (k_v = −6000 with Φ = −1): 1.2-1.5 kN at the 0-0.05 m/s piston
    speeds of Figs. 13-15, 1.6 kN to break loose: inside the paper's 1-2 kN.
    Bristle limit z_ss = 1e-4 m and the speed filter as the project's default.
    """
    return FrictionParams(k_cp_n=1200.0, k_cn_n=1200.0, k_vp_n_s_per_m=-6000.0, k_vn_n_s_per_m=-6000.0,
                          phi=-1.0, k_fp_n=1600.0, k_fn_n=1600.0)


def crane_supply() -> SupplyParams:
    """Supply 22 MPa, relief 24 MPa, return 0.3 MPa (RECONSTRUCTED).

    22 MPa: the short lift-cylinder lever that seed 001's friction reflection
    asks for (:class:`CraneGeometry`) makes the lift cylinder hold 77-86 kN on
    the working path and 89.3 kN at full reach; 22 MPa gives 110.6 kN on the
    piston side (margin 1.24 at full reach, 1.28-1.44 on the path) and leaves
    ≥ 4.7 MPa for the valve's drop while the boom rises.  The jib cylinder
    holds at most 34.6 kN (margin 3.2).  Relief 24 MPa stays inside the
    25 MPa transmitters (seed 001), so the controller sees every pressure the
    plant can reach.  (The first reconstruction ran 20 MPa with a 0.52-0.59 m
    lever, holding ≤ 32 kN.)
    """
    return SupplyParams(supply_pressure_pa=22e6, relief_pressure_pa=24e6, return_pressure_pa=0.3e6,
                        pump_flow_limit_m3_per_s=200e-3 / 60.0)


def crane_hydraulics() -> HydraulicsParams:
    """One cylinder's complete hydraulics (both cylinders are the same 80/45×545 build).

    Each cylinder of the plant gets its own :class:`hydraulics.HydraulicActuator`
    with these parameters (its own state); the transducers are the Druck
    PTX1400 25 MPa class (0-25 MPa, 0.1 % FS noise, 16-bit).
    """
    return HydraulicsParams(valve=crane_valve(), supply=crane_supply(), fluid=FluidParams(),
                            cylinder=crane_cylinder(), friction=crane_friction(),
                            transducer=TransducerParams(range_min_pa=0.0, range_max_pa=25e6))


@dataclass(frozen=True)
class EnvironmentParams:
    """The contact environment: wooden pallets on a rubber mat (seed 001 Sec. VI-B, Fig. 9).

    Modelled as a plate on a vertical sprung slide joint (:mod:`systems.crane.model`):
    the plate's deflection d ≥ 0 (down) gives the upward spring force

        F(d) = k₁ d + k₃ d³   (d > 0),   0 (d ≤ 0, the plate rests on its stop),

    plus a damper c ḋ while compressed.  RECONSTRUCTED from Fig. 9 (the paper
    prints only its best linear fit, 2.25e5 N/m, and that the law is not
    linear): k₁ = 1.6e5 N/m (the softer first millimetres: the rubber mat and
    the gaps between the boards) and k₃ chosen so that F(0.035 m) = 8 kN, the
    end point of Fig. 9: k₃ = (8000 − k₁·0.035)/0.035³ (against the paper's
    linear fit, checked in tests/crane: docs/crane.md (params.py, "The environment law against the
    paper's fit")).

    Attributes
    ----------
    k1_n_per_m : float
    force_at_end_n, end_deflection_m : float
        The Fig. 9 end point (8000 N at 0.035 m) that fixes k₃.
    damping_n_s_per_m : float
        c, 3000 N s/m (RECONSTRUCTED: rubber mat, ζ ≈ 0.17 with the plate).
    plate_mass_kg : float
        Moving mass of the pallet stack top, 30 kg (RECONSTRUCTED).
    travel_m : float
        Slide range below the rest stop, 0.1 m.
    friction_coefficient : float
        Sliding friction foot-on-plate, 0.3 (RECONSTRUCTED, dry steel on
        wood 0.2-0.6; the paper does not say; option ``friction`` of the
        contact scenarios changes it).
    contact_time_constant_s : float
        Time constant of MuJoCo's foot-plate contact (solref, critically
        damped), 0.01 s (RECONSTRUCTED): the steel foot (R 50 mm) on a pine
        board is a Hertz contact, F = 4/3 E* √R δ^1.5 with E* ≈ 0.5 GPa across
        the grain, whose impact with the 30 kg plate at the measured 0.046 m/s
        approach peaks at (5/4 m v²)^0.6 K^0.4 ≈ 0.4 kN; the default
        near-rigid contact (2 physics steps) gave a one-sample 3.3 kN spike at
        touch-down (f_max −2 kN), 0.01 s gives 0.34 kN.  Its static
        compliance stays in the µm (the solimp is near-rigid), so Fig. 9's law
        is unchanged.
    """

    k1_n_per_m: float = 1.6e5
    force_at_end_n: float = 8000.0
    end_deflection_m: float = 0.035
    damping_n_s_per_m: float = 3000.0
    plate_mass_kg: float = 30.0
    travel_m: float = 0.1
    friction_coefficient: float = 0.3
    contact_time_constant_s: float = 0.01

    def __post_init__(self) -> None:
        _check_positive(self, "k1_n_per_m", "force_at_end_n", "end_deflection_m", "plate_mass_kg", "travel_m",
                        "contact_time_constant_s")
        if not (math.isfinite(self.damping_n_s_per_m) and self.damping_n_s_per_m >= 0.0):
            raise ValueError(f"damping_n_s_per_m must be >= 0, got {self.damping_n_s_per_m!r}")
        if not (math.isfinite(self.friction_coefficient) and 0.0 <= self.friction_coefficient <= 2.0):
            raise ValueError(f"friction_coefficient must be in [0, 2], got {self.friction_coefficient!r}")
        if not self.k3_n_per_m3 >= 0.0:
            raise ValueError(f"k1_n_per_m={self.k1_n_per_m!r} alone exceeds the end force; k3 would be < 0")

    @property
    def k3_n_per_m3(self) -> float:
        """k₃ (N/m³) from the Fig. 9 end point."""
        d = self.end_deflection_m
        return (self.force_at_end_n - self.k1_n_per_m * d) / d**3

    def spring_force_n(self, deflection_m: float) -> float:
        """Upward spring force F(d) (N) for the deflection d (m, > 0 down); 0 for d ≤ 0."""
        d = float(deflection_m)
        if d <= 0.0:
            return 0.0
        return self.k1_n_per_m * d + self.k3_n_per_m3 * d**3


@dataclass(frozen=True)
class CraneSensorParams:
    """Encoders and pressure transmitters (seed 001 Sec. VI-A).

    Attributes
    ----------
    encoder_lines : int
        5000 inc/rev (Heidenhain ROD 456, given).
    interpolation : int
        IVB interpolation factor, 512 (RECONSTRUCTED for the first geometry's
        0.49-0.6 m lift lever, where 2π/(5000·512) · 0.49 m = 1.2e-6 m is the
        paper's "< 1.2e-3 mm" piston resolution; kept with the 0.21 m lever of
        the second, where one count is 0.52 µm of piston travel).
    encoder_noise_counts : float
        Encoder noise σ in counts (0: an interpolated encoder's error is
        sub-count and deterministic); quantisation is always applied.
    pressure : TransducerParams
        Druck PTX1400, 0-25 MPa (given), 0.1 % FS noise, 16-bit (the project's
        transducer model).
    """

    encoder_lines: int = 5000
    interpolation: int = 512
    encoder_noise_counts: float = 0.0
    pressure: TransducerParams = field(default_factory=lambda: TransducerParams(range_min_pa=0.0,
                                                                                 range_max_pa=25e6))

    @property
    def encoder_quantum_rad(self) -> float:
        """One count (rad)."""
        return 2.0 * math.pi / (self.encoder_lines * self.interpolation)


@dataclass(frozen=True)
class CraneParams:
    """Everything about the crane, in one value."""

    geometry: CraneGeometry = field(default_factory=CraneGeometry)
    bodies: CraneBodies = field(default_factory=CraneBodies)
    hydraulics: HydraulicsParams = field(default_factory=crane_hydraulics)
    environment: EnvironmentParams = field(default_factory=EnvironmentParams)
    sensors: CraneSensorParams = field(default_factory=CraneSensorParams)
    #: Height of joint 1 above the floor (m), 1.9 (RECONSTRUCTED: column of a loader crane).
    pivot_height_m: float = 1.9


#: How the controller's nominal model differs from the plant (``model="nominal"``), RECONSTRUCTED as a
#: realistic state of knowledge: (multiplier on the plant's value, why).  Each stays inside its adapted
#: parameter's bounds, so adaptation can close the gap (rigid bodies ×[0.7, 1.3], friction ×[0.25, 2.5],
#: β ∈ [0.6, 2] GPa, flow coefficients ×[0.6, 1.4]).
NOMINAL_MODEL_ERRORS: dict[str, tuple[float, str]] = {
    "payload_mass": (0.85, "the load is weighed to ±15 %: believed 404 kg of the 475 kg"),
    "structure_mass": (1.10, "boom, jib and cylinders from CAD: +10 % (welds, paint, oil not subtracted)"),
    "friction": (0.70, "piston friction from the seal maker's catalogue: 30 % low (the paper: 'about 1~2 kN')"),
    "bulk_modulus": (1.6e9 / 1.2e9, "the oil's datasheet 1.6 GPa, not the 1.2 GPa effective with hoses and air"),
    "valve_flow": (1.10, "the valve's catalogue flow; the real spool passes 10 % less"),
}


def nominal_model(params: CraneParams) -> CraneParams:
    """The controller's model of ``params`` with :data:`NOMINAL_MODEL_ERRORS` applied (geometry exact: drawings).

    Masses scale with their first moments and inertias (the CoM stays put); the friction levels
    (Coulomb, break-away, viscous) and the four flow coefficients by one factor each.
    """
    import dataclasses as dc

    def body(b: RigidBodyParams, k: float) -> RigidBodyParams:
        return RigidBodyParams(k * b.mass_kg, b.com_x_m, b.com_y_m, k * b.izz_kg_m2)

    e = {k: v[0] for k, v in NOMINAL_MODEL_ERRORS.items()}
    b, ks = params.bodies, e["structure_mass"]
    bodies = CraneBodies(boom=body(b.boom, ks), jib=body(b.jib, ks), payload=body(b.payload, e["payload_mass"]),
                         barrel1=body(b.barrel1, ks), rod1=body(b.rod1, ks), barrel2=body(b.barrel2, ks),
                         rod2=body(b.rod2, ks))
    h = params.hydraulics
    fr, kf = h.friction, e["friction"]
    friction = dc.replace(fr, k_cp_n=kf * fr.k_cp_n, k_cn_n=kf * fr.k_cn_n, k_fp_n=kf * fr.k_fp_n,
                          k_fn_n=kf * fr.k_fn_n, k_vp_n_s_per_m=kf * fr.k_vp_n_s_per_m,
                          k_vn_n_s_per_m=kf * fr.k_vn_n_s_per_m)
    v, kv = h.valve, e["valve_flow"]
    valve = dc.replace(v, c_p1=kv * v.c_p1, c_n1=kv * v.c_n1, c_p2=kv * v.c_p2, c_n2=kv * v.c_n2)
    fluid = dc.replace(h.fluid, bulk_modulus_pa=e["bulk_modulus"] * h.fluid.bulk_modulus_pa)
    return dc.replace(params, bodies=bodies, hydraulics=dc.replace(h, friction=friction, valve=valve, fluid=fluid))
