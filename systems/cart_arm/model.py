"""MuJoCo model of the flexible arm(s) on a cart (seed 004, Fig. 1 and 3).

Kinematic tree (every element named)::

    world
    └── cart                  slide ``cart_slide`` (y of seed 004, m) along world +y
        └── hub               hinge ``hub`` (θ1, rad) about +z, armature I_m1 N_g1²
            └── arm1_seg_0 … arm1_seg_N      arm 1, hinges arm1_hinge_1..N (about +z)
                └── arm1_tip_load            elbow mass (articulated), site ``arm1_tip``
                    └── elbow                hinge ``elbow`` (θ2, rad) about +z, free
                        │                    (articulated only)
                        └── arm2_seg_0 … arm2_seg_N   forearm, site ``arm2_tip``

    fixed tendon ``forearm_drive`` = hub + arm1_hinge_1..N + elbow: the
    forearm's absolute root angle φ2 (rad), armature n_w² I_m2 N_g2²
    (articulated only)

Axes follow seed 004 Fig. 1: the x-y plane is horizontal, the cart runs along
the track in world +y (the paper's ``y``; the project calls the value
``cart_x``), and at θ1 = 0 the arm points along world +x, perpendicular to the
track, so the cart-arm coupling of eq. 4 is ``ρ L² cos θ1 / 2``.  Positive
angles are counter-clockwise seen from above (about +z).  Gravity is world
-z, out of the bending plane: no joint feels it.

Each arm is the segmented, FE-tuned link of :mod:`mjcf.flexible_link` (a thin
steel strip standing on edge: its 0.82 mm thickness lies in the horizontal
bending plane, its width vertical), clamped at its root: arm 1 in the hub,
the forearm in the elbow body.  θ2 is measured from arm 1's *tip* frame (the
elbow bearing sits on the deformed tip), whereas seed 004 measures it from
the rigid x1 axis; the two differ by arm 1's tip slope ψ1'(L) q1, a coupling
the paper's eq. 12 leaves out.

Actuators.  ``cart_motor`` (on ``cart_slide``, N), ``arm_motor`` (on
``hub``, N m) and ``forearm_motor`` (on the tendon ``forearm_drive``, N m)
take the generalised force directly (gear 1, no ctrl clamp): the DC-motor
law of eq. 7 (:mod:`motors`) is evaluated in Python every physics step from
the voltage and the joint (tendon) speed.  The rotor inertia term of eq. 7 is
a constant inertia and is here, as armature: ``I_m N_g²`` on the hub,
``I_m N_g²/r²`` on the slide (M̄ of eq. 9/16), ``n_w² I_m N_g²`` on the
tendon.

The forearm drive.  The forearm's motor sits on the cart, "concatenated
axially" with the arm motor, and "transmits the torque to the elbow joint
through a wire" (seed 004, Introduction and section b); modelled as a
parallelogram wire drive (why: docs/cart_arm.md (model.py, "The parallelogram forearm drive")), it
turns the forearm's *absolute*
root angle φ2 = θ1 + ψ1'(L) q1 + θ2 (θ2 measured from arm 1's tip frame),
in the chain the sum hub + arm-1 hinges + elbow:
the fixed tendon ``forearm_drive``.  Its torque, reflected inertia and
back-EMF act on φ2 with the wire ratio n_w
(:attr:`systems.cart_arm.params.CartArmParams.elbow_ratio`, motor-output rad per rad
of φ2; torque n_w τ, armature n_w² I_m N_g², back-EMF at n_w φ̇2); the elbow
hinge itself is free.  Seed 004 eq. 16 writes the motor's entries on the
θ2 diagonal (a relative drive); why the absolute drive is used here (the
fit against Table 2, :mod:`systems.cart_arm.studies.fit`): docs/cart_arm.md (model.py, "Absolute
against relative forearm drive").

Structural damping is the tuning's Rayleigh damping (hinge damping βk and
αM tendons, :func:`mjcf.flexible_link.tune_link_hinges`) with the arm's
modal damping ratios.

Time step.  The hinge springs and the motors' back-EMF damping (applied in
Python, :mod:`systems.cart_arm.plant`) are explicit; at the default 0.5 ms a
±10 V bang-bang of all motors runs without divergence (tested), at 1 ms it
does not always.  Stability numbers and the rigid-pole shift: docs/cart_arm.md (model.py, "Time
step").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

import fem
from mjcf.flexible_link import (
    _VISUAL,
    DEFAULT_FE_ELEMENTS,
    DEFAULT_STABILITY_NUMBER,
    XY_PLANE,
    HingeTuning,
    LinkNames,
    SegmentLayout,
    StripSection,
    add_link_chain,
    configure_options,
    tune_link_hinges,
)
from systems.cart_arm.params import CartArmParams, FlexibleArmParams

from systems.cart_arm.params import CART_ARM_DEFAULT_SEGMENTS as DEFAULT_SEGMENTS  # noqa: E402
from systems.cart_arm.params import CART_ARM_DEFAULT_TIMESTEP_S as DEFAULT_TIMESTEP_S  # noqa: E402
from systems.cart_arm.params import CART_ARM_MAX_SEGMENTS as MAX_SEGMENTS  # noqa: E402
from systems.cart_arm.params import CART_ARM_MIN_SEGMENTS as MIN_SEGMENTS  # noqa: E402

# Names the rest of the project relies on.
CART_SLIDE = "cart_slide"
HUB = "hub"
ELBOW = "elbow"
CART_MOTOR = "cart_motor"
ARM_MOTOR = "arm_motor"
FOREARM_MOTOR = "forearm_motor"
FOREARM_DRIVE = "forearm_drive"
ARM1 = LinkNames("arm1", sensor_prefix="arm1_gauge")
ARM2 = LinkNames("arm2", sensor_prefix="arm2_gauge")

#: Ideal MuJoCo sensors (noise is added in Python, systems.cart_arm.sensors).
CART_POS_SENSOR = "cart_pos"
CART_VEL_SENSOR = "cart_vel"
HUB_POS_SENSOR = "hub_pos"
HUB_VEL_SENSOR = "hub_vel"
ELBOW_POS_SENSOR = "elbow_pos"
ELBOW_VEL_SENSOR = "elbow_vel"
#: The forearm motor's tachometer: the wire drive's rate φ̇2 relative to the cart (rad/s).
FOREARM_DRIVE_VEL_SENSOR = "forearm_drive_vel"

#: Half sizes of the cart's box (m); its inertia does not matter (the cart only translates).
_CART_SIZE = (0.12, 0.10, 0.04)


@dataclass(frozen=True)
class CartArmPlantConfig:
    """Everything that defines the cart-arm model.

    Attributes
    ----------
    params : systems.cart_arm.params.CartArmParams
        Physical parameters (seed 004 Table 4 and the reconstructions);
        ``params.articulated`` selects one arm or arm + forearm.
    segments : int
        Hinges N per arm (each arm is tuned to its FE beam, modes 1-3 and the
        static deflection exact).
    timestep_s : float
        Physics time step (s); see the module docstring.
    integrator : str
        MuJoCo integrator name.
    stability_number : float
        Largest ω·Δt allowed for the explicit hinge springs.
    fe_elements : int
        Mesh of the FE reference the hinges are tuned to.
    """

    params: CartArmParams = field(default_factory=CartArmParams)
    segments: int = DEFAULT_SEGMENTS
    timestep_s: float = DEFAULT_TIMESTEP_S
    integrator: str = "implicitfast"
    stability_number: float = DEFAULT_STABILITY_NUMBER
    fe_elements: int = DEFAULT_FE_ELEMENTS

    def __post_init__(self) -> None:
        if not (isinstance(self.segments, (int, np.integer)) and MIN_SEGMENTS <= self.segments <= MAX_SEGMENTS):
            raise ValueError(
                f"segments must be an integer in [{MIN_SEGMENTS}, {MAX_SEGMENTS}], got {self.segments!r}"
            )
        if not self.timestep_s > 0.0:
            raise ValueError(f"timestep_s must be > 0, got {self.timestep_s!r}")

    @property
    def articulated(self) -> bool:
        return bool(self.params.articulated)


def arm_beam_fe(arm: FlexibleArmParams, *, tip_mass_kg: float = 0.0) -> fem.BeamFE:
    """One arm as a clamped-free FE beam (Table 4 steel beam), with a point tip mass."""
    return fem.BeamFE(
        length_m=arm.length_m,
        bending_stiffness_n_m2=arm.bending_stiffness_n_m2,
        mass_per_length_kg_m=arm.mass_per_length_kg_m,
        tip_mass_kg=tip_mass_kg,
    )


def arm_section(arm: FlexibleArmParams) -> StripSection:
    """The strip: width b across the bending plane, thickness 2h in it."""
    return StripSection(width_m=arm.width_m, thickness_m=2.0 * arm.half_thickness_m)


def tune_arm(config: CartArmPlantConfig, arm: FlexibleArmParams, names: LinkNames) -> HingeTuning:
    """Hinge tuning of one arm to its bare clamped-free beam.

    The stiffness profile and the Rayleigh pair are properties of the beam,
    so each arm is tuned bare; whatever sits at its tip (the elbow mass, the
    forearm) is a physical body of the model, and the rigid-FE chain with
    physical masses carries it correctly (the tests compare arm 1 with the
    elbow mass against the FE beam with that tip mass).  The modal damping
    ratios ``arm.damping_ratios`` are those of the bare clamped arm.  The static target is the cantilever under a uniform in-plane load ρ g
    with g = 9.81 m/s² (virtual: the real gravity is out of plane; any
    uniform load fixes the same stiffness profile).
    """
    return tune_link_hinges(
        arm_beam_fe(arm),
        arm_section(arm),
        segments=config.segments,
        names=names,
        plane=XY_PLANE,
        timestep_s=config.timestep_s,
        fe_elements=config.fe_elements,
        damping_ratios=tuple(arm.damping_ratios),
        stability_number=config.stability_number,
        rayleigh=arm.rayleigh,
    )


@dataclass(frozen=True, eq=False)
class CartArmModel:
    """A compiled cart-arm model and what it was built from.

    Attributes
    ----------
    model : mujoco.MjModel
    config : CartArmPlantConfig
    tunings : tuple of HingeTuning
        One per arm (arm 1, then the forearm when articulated).
    """

    model: mujoco.MjModel
    config: CartArmPlantConfig
    tunings: tuple[HingeTuning, ...]

    @property
    def articulated(self) -> bool:
        return self.config.articulated

    @property
    def params(self) -> CartArmParams:
        return self.config.params

    @property
    def layouts(self) -> tuple[SegmentLayout, ...]:
        return tuple(t.layout for t in self.tunings)

    @property
    def link_names(self) -> tuple[LinkNames, ...]:
        return (ARM1, ARM2) if self.articulated else (ARM1,)

    @property
    def rigid_joint_names(self) -> tuple[str, ...]:
        """The paper's rigid coordinates: (cart_slide, hub[, elbow])."""
        return (CART_SLIDE, HUB, ELBOW) if self.articulated else (CART_SLIDE, HUB)

    @property
    def actuator_names(self) -> tuple[str, ...]:
        """One per motor, in command order (v0, v1[, v2])."""
        return (CART_MOTOR, ARM_MOTOR, FOREARM_MOTOR) if self.articulated else (CART_MOTOR, ARM_MOTOR)

    @property
    def actuator_targets(self) -> tuple[tuple[str, str], ...]:
        """(``"joint"`` or ``"tendon"``, name) each motor drives, in command order."""
        t = (("joint", CART_SLIDE), ("joint", HUB))
        return (*t, ("tendon", FOREARM_DRIVE)) if self.articulated else t

    @property
    def hinge_names(self) -> tuple[tuple[str, ...], ...]:
        """Hinge names per arm, clamp to tip."""
        return tuple(tuple(n.hinges(self.config.segments)) for n in self.link_names)

    @property
    def tip_sites(self) -> tuple[str, ...]:
        return tuple(n.tip_site_name for n in self.link_names)

    @property
    def gauge_sites(self) -> tuple[tuple[str, ...], ...]:
        """Strain-gauge sites per arm (on the +y surface of the strip)."""
        arms = (self.params.arm, self.params.forearm)
        return tuple(
            tuple(n.sensor_site(k) for k in range(1, len(arm.gauge_positions_m) + 1))
            for n, arm in zip(self.link_names, arms)
        )

    def make_data(self) -> mujoco.MjData:
        """Fresh MjData at qpos0 (cart at 0, arms straight along +x), forward-computed."""
        data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, data)
        return data


def _rigid_body(body: mujoco.MjsBody, mass: float, size: tuple[float, float, float]) -> None:
    """Mass at the body origin with the inertia of a box of half sizes ``size``."""
    a, b, c = (2.0 * s for s in size)
    body.mass = float(mass)
    body.ipos = [0.0, 0.0, 0.0]
    body.iquat = [1.0, 0.0, 0.0, 0.0]
    body.inertia = [mass * (b * b + c * c) / 12.0, mass * (a * a + c * c) / 12.0, mass * (a * a + b * b) / 12.0]
    body.explicitinertial = True


def _motor_actuator(spec: mujoco.MjSpec, name: str, target: str, *, tendon: bool = False) -> None:
    trn = mujoco.mjtTrn.mjTRN_TENDON if tendon else mujoco.mjtTrn.mjTRN_JOINT
    act = spec.add_actuator(name=name, target=target, trntype=trn)
    act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    act.gainprm = [1.0] + [0.0] * 9
    act.biastype = mujoco.mjtBias.mjBIAS_NONE
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE


def build_spec(config: CartArmPlantConfig, tunings: tuple[HingeTuning, ...]) -> mujoco.MjSpec:
    """MjSpec of the cart arm for ``config`` with tuned hinges."""
    p = config.params
    spec = mujoco.MjSpec()
    spec.modelname = "cart_articulated_arm" if p.articulated else "cart_arm"
    configure_options(spec, timestep_s=config.timestep_s, integrator=config.integrator, gravity_m_s2=9.81)
    spec.compiler.degree = False

    floor = spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3.0, 3.0, 0.05], rgba=[0.85, 0.85, 0.85, 1.0]
    )
    floor.contype = 0
    floor.conaffinity = 0
    floor.pos = [0.0, 0.0, -0.1]
    spec.worldbody.add_geom(
        name="track",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.02, 2.0, 0.01],
        pos=[0.0, 0.0, -0.05],
        rgba=[0.3, 0.3, 0.35, 1.0],
        **_VISUAL,
    )

    cart = spec.worldbody.add_body(name="cart", pos=[0.0, 0.0, 0.0])
    cart.add_joint(name=CART_SLIDE, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, 1.0, 0.0])
    _rigid_body(cart, p.total_cart_mass_kg, _CART_SIZE)
    cart.add_geom(
        name="cart_geom",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=list(_CART_SIZE),
        pos=[0.0, 0.0, -0.03],
        rgba=[0.2, 0.35, 0.7, 1.0],
        **_VISUAL,
    )
    slide = spec.joint(CART_SLIDE)
    slide.armature = p.cart_motor.rotor_inertia_kg_m2 * p.cart_motor.gear_ratio**2 / p.pulley_radius_m**2

    hub = cart.add_body(name="hub", pos=[0.0, 0.0, 0.0])
    # The rotor's inertia is the joint armature; the hub body itself carries
    # only a nominal 1 g (MuJoCo needs a positive mass on a moving body).
    _rigid_body(hub, 1e-3, (0.005, 0.005, 0.005))
    joint = hub.add_joint(name=HUB, type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, 1.0])
    joint.armature = p.arm_motor.rotor_inertia_kg_m2 * p.arm_motor.gear_ratio**2
    hub.add_geom(
        name="hub_geom",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[0.02, 0.03, 0.0],
        rgba=[0.25, 0.25, 0.25, 1.0],
        **_VISUAL,
    )

    arm1 = tunings[0]
    add_link_chain(
        spec,
        hub,
        names=ARM1,
        plane=XY_PLANE,
        layout=arm1.layout,
        section=arm_section(p.arm),
        mass_per_length_kg_m=p.arm.mass_per_length_kg_m,
        tip_mass_kg=p.elbow_mass_kg if p.articulated else 0.0,
        tip_inertia_kg_m2=0.0,
        tip_side_m=0.02,
        hinges=arm1.hinges,
        sensor_arc_positions_m=tuple(p.arm.gauge_positions_m),
    )
    if p.articulated:
        tip = spec.body(ARM1.tip_body_name)
        elbow = tip.add_body(name="elbow", pos=[0.0, 0.0, 0.0])
        _rigid_body(elbow, 1e-3, (0.005, 0.005, 0.005))
        joint = elbow.add_joint(name=ELBOW, type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, 1.0])
        joint.armature = 0.0  # free: the forearm motor's inertia is on forearm_drive
        arm2 = tunings[1]
        add_link_chain(
            spec,
            elbow,
            names=ARM2,
            plane=XY_PLANE,
            layout=arm2.layout,
            section=arm_section(p.forearm),
            mass_per_length_kg_m=p.forearm.mass_per_length_kg_m,
            tip_mass_kg=0.0,
            tip_inertia_kg_m2=0.0,
            tip_side_m=0.02,
            hinges=arm2.hinges,
            sensor_arc_positions_m=tuple(p.forearm.gauge_positions_m),
            rgba=(0.6, 0.55, 0.68, 1.0),
        )

    _motor_actuator(spec, CART_MOTOR, CART_SLIDE)
    _motor_actuator(spec, ARM_MOTOR, HUB)
    if p.articulated:
        # φ2 = θ1 + Σ arm-1 hinges (the tip slope) + θ2: the wire's absolute drive.
        drive = spec.add_tendon(name=FOREARM_DRIVE)
        for jname in (HUB, *ARM1.hinges(config.segments), ELBOW):
            drive.wrap_joint(jname, 1.0)
        drive.armature = p.elbow_ratio**2 * p.forearm_motor.rotor_inertia_kg_m2 * p.forearm_motor.gear_ratio**2
        _motor_actuator(spec, FOREARM_MOTOR, FOREARM_DRIVE, tendon=True)

    S, O = mujoco.mjtSensor, mujoco.mjtObj
    joints = [(CART_POS_SENSOR, CART_VEL_SENSOR, CART_SLIDE), (HUB_POS_SENSOR, HUB_VEL_SENSOR, HUB)]
    if p.articulated:
        joints.append((ELBOW_POS_SENSOR, ELBOW_VEL_SENSOR, ELBOW))
    for pos_name, vel_name, jname in joints:
        spec.add_sensor(name=pos_name, type=S.mjSENS_JOINTPOS, objtype=O.mjOBJ_JOINT, objname=jname)
        spec.add_sensor(name=vel_name, type=S.mjSENS_JOINTVEL, objtype=O.mjOBJ_JOINT, objname=jname)
    if p.articulated:
        spec.add_sensor(name=FOREARM_DRIVE_VEL_SENSOR, type=S.mjSENS_TENDONVEL, objtype=O.mjOBJ_TENDON,
                        objname=FOREARM_DRIVE)
    for names in (ARM1, ARM2) if p.articulated else (ARM1,):
        spec.add_sensor(
            name=f"{names.tip_site_name}_pos", type=S.mjSENS_FRAMEPOS, objtype=O.mjOBJ_SITE, objname=names.tip_site_name
        )
    return spec


def tune_for(config: CartArmPlantConfig) -> tuple[HingeTuning, ...]:
    """Hinge tunings of arm 1 and, when articulated, the forearm (each bare, :func:`tune_arm`)."""
    p = config.params
    arm1 = tune_arm(config, p.arm, ARM1)
    if not p.articulated:
        return (arm1,)
    return (arm1, tune_arm(config, p.forearm, ARM2))


def build_cart_arm(config: CartArmPlantConfig | None = None) -> CartArmModel:
    """Tune, build and compile the cart-arm model."""
    config = CartArmPlantConfig() if config is None else config
    tunings = tune_for(config)
    model = build_spec(config, tunings).compile()
    return CartArmModel(model=model, config=config, tunings=tunings)


def to_xml(config: CartArmPlantConfig | None = None) -> str:
    """MJCF text of the model (for inspection or other MuJoCo tools)."""
    config = CartArmPlantConfig() if config is None else config
    spec = build_spec(config, tune_for(config))
    spec.compile()
    return spec.to_xml()
