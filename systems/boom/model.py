"""The full plant: rigid base, four-link closed chain and the segmented boom.

Kinematic tree (thesis Fig. 5.1-5.2; every element is named)::

    world
    └── base                      {B1}: fixed base structure (Table 6.1)
        ├── boom_link             {B11}: hinge ``boom_pivot`` (θ; q = Φ_q + θ)
        │   └── boom_seg_0 … boom_seg_N   flexible span, hinges boom_hinge_1..N
        │       └── tip_load      60 kg load, site ``tip``
        └── cylinder              {B21}: hinge ``cylinder_pivot`` at the base pin
            └── piston            {B22}: slide ``piston_stroke`` (x, 0..stroke)

    equality connect ``rod_pin``: site ``rod_eye`` (piston) ≡ site
    ``boom_rod_pin`` (boom link) closes the loop; it is the rod-to-boom joint
    (q2 of eq. 5.36).

The model moves in the world x-z plane; every hinge turns about -y so that
positive angles lift.  The bodies are laid out in the rest configuration
(θ = 22.68°, x = 0) and the joints' ``ref`` makes ``qpos`` read physical
values: ``boom_pivot`` reads θ (rad) from the horizontal, ``cylinder_pivot``
the cylinder's elevation (rad), ``piston_stroke`` x (m).

The hydraulic force drives the actuator ``cylinder_force`` (N, positive
extends) on the slide joint ``piston_stroke``, whose range is the pair of
end stops (a joint-limit constraint).  There are no contacts.

Time step.  The oil column is a stiff spring on the 2.3 kg piston and the
hydraulic force is applied explicitly, so the default step is 0.5 ms (an
explicit spring is stable for k < 4 m_piston / Δt²; the measured limits:
docs/boom.md (model.py, "Time step")).  A shorter ``PlantConfig.timestep_s`` changes only the
integration
step: the boom's modal armature and the constraints' softness stay the ones
derived for ``tuning_timestep_s`` (0.5 ms) unless that is set to ``None``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

import fem
from mjcf.analysis import qpos_indices, solve_static_hinges
from systems.boom.model_link import (
    PLANE_AXIS,
    _VISUAL,
    SegmentLayout,
    add_boom_chain,
    configure_options,
    hinge_joint_name,
    imu_name,
    plane_quat,
    segment_body_name,
)
from hydraulics.params import CylinderParams
from mjcf.closed_chain import NEAR_RIGID_SOLIMP, add_site_connect, loop_solref, solimp
from systems.boom.model_tuning import DEFAULT_FE_ELEMENTS, DEFAULT_STABILITY_NUMBER, HingeTuning, tune_hinges
from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry, RigidBodyParams
from fem.constants import GRAVITY_M_S2

#: Default number of boom hinges.  With hinges at the element midpoints the
#: three IMUs (at 1/3, 2/3 and the end of the span) sit at segment centres
#: whenever N is a multiple of 3; 9 keeps modes 4-5 within 0.5 % of the FE
#: beam (modes 1-3 and the static deflection are matched exactly) at a cost
#: of ~10 µs per mj_step (see docs/boom.md, "Boom discretisation").
from systems.boom.params.constants import BOOM_DEFAULT_SEGMENTS as DEFAULT_SEGMENTS  # noqa: E402
from systems.boom.params.constants import BOOM_DEFAULT_TIMESTEP_S as DEFAULT_TIMESTEP_S  # noqa: E402
from systems.boom.params.constants import BOOM_MAX_SEGMENTS as MAX_SEGMENTS  # noqa: E402
from systems.boom.params.constants import BOOM_MIN_SEGMENTS as MIN_SEGMENTS  # noqa: E402

# Names the rest of the project relies on.
BOOM_PIVOT = "boom_pivot"
CYLINDER_PIVOT = "cylinder_pivot"
PISTON_STROKE = "piston_stroke"
CYLINDER_ACTUATOR = "cylinder_force"
ROD_PIN_EQUALITY = "rod_pin"
ENCODER_SENSOR = "boom_angle"


def imu_gyro_sensor(index: int) -> str:
    return f"{imu_name(index)}_gyro"


def imu_accel_sensor(index: int) -> str:
    return f"{imu_name(index)}_accel"


@dataclass(frozen=True)
class PlantConfig:
    """Everything that defines the plant model.

    Attributes
    ----------
    geometry, boom, bodies
        Physical parameters (:mod:`params`).
    cylinder : hydraulics.params.CylinderParams
        The cylinder: its stroke is the range of ``piston_stroke`` (the end
        stops), bore and rod size the visual geoms.  Build the hydraulics
        from the same object (``HydraulicsParams(cylinder=config.cylinder)``)
        so that plant and oil columns agree.
    segments : int
        Number of boom hinges N.
    timestep_s : float
        Physics time step (s), ``model.opt.timestep``.  The 2 ms control
        period must be a whole number of steps.
    tuning_timestep_s : float or None
        The step the model's Δt-dependent parameters are derived for: the
        boom's modal armature (ω_j·Δt ≤ ``stability_number``), the Rayleigh
        damping tendons that include it, and the default constraint softness
        of the loop and the end stops (time constant 2 Δt).  The default, the
        plant's 0.5 ms, holds the tuned model fixed so that ``timestep_s``
        changes only the integration step (it may then not exceed
        ``tuning_timestep_s``: MuJoCo would silently soften a constraint
        whose time constant is below 2 steps, and the armature would no
        longer keep the springs stable).  ``None`` re-derives all of them for
        ``timestep_s`` (a different model for every step).
    integrator : str
        MuJoCo integrator name.
    stability_number : float
        Largest ω·Δt allowed for the boom's explicitly integrated springs.
    fe_elements : int
        Mesh of the FE reference the hinges are tuned to.
    imu_arc_fractions : tuple of float
        IMU positions along the flexible span, as fractions of its length.
        They are FE node locations of a 3k-element mesh (thesis Sec. 6.1).
    pivot_height_m : float
        Height of the boom pivot above the floor (m); visual only.
    loop_solref, loop_solimp
        Constraint softness of the loop-closing ``connect``.  ``None`` (the
        default) uses a time constant of two steps of ``model_timestep_s``, the
        smallest MuJoCo's ``refsafe`` allows, with critical damping (the loop gap
        it keeps, against MuJoCo's default: docs/boom.md (model.py, "Loop softness")).
    limit_solref, limit_solimp
        Softness of the cylinder end stops (``None``: as the loop).
    gravity_m_s2 : float
    """

    geometry: ClosedChainGeometry = field(default_factory=ClosedChainGeometry)
    boom: BoomParams = field(default_factory=BoomParams)
    bodies: ClosedChainBodies = field(default_factory=ClosedChainBodies)
    cylinder: CylinderParams = field(default_factory=CylinderParams)
    segments: int = DEFAULT_SEGMENTS
    timestep_s: float = DEFAULT_TIMESTEP_S
    tuning_timestep_s: float | None = DEFAULT_TIMESTEP_S
    integrator: str = "implicitfast"
    stability_number: float = DEFAULT_STABILITY_NUMBER
    fe_elements: int = DEFAULT_FE_ELEMENTS
    imu_arc_fractions: tuple[float, ...] = (1.0 / 3.0, 2.0 / 3.0, 1.0)
    pivot_height_m: float = 1.6
    loop_solref: tuple[float, float] | None = None
    loop_solimp: tuple[float, float, float] = NEAR_RIGID_SOLIMP
    limit_solref: tuple[float, float] | None = None
    limit_solimp: tuple[float, float, float] = NEAR_RIGID_SOLIMP
    gravity_m_s2: float = GRAVITY_M_S2

    def __post_init__(self) -> None:
        if not (isinstance(self.segments, (int, np.integer)) and MIN_SEGMENTS <= self.segments <= MAX_SEGMENTS):
            raise ValueError(
                f"segments must be an integer in [{MIN_SEGMENTS}, {MAX_SEGMENTS}], got {self.segments!r}"
            )
        if not (math.isfinite(self.timestep_s) and self.timestep_s > 0.0):
            raise ValueError(f"timestep_s must be finite and > 0, got {self.timestep_s!r}")
        if self.tuning_timestep_s is not None:
            if not (math.isfinite(self.tuning_timestep_s) and self.tuning_timestep_s > 0.0):
                raise ValueError(f"tuning_timestep_s must be finite and > 0 or None, got {self.tuning_timestep_s!r}")
            if self.timestep_s > self.tuning_timestep_s * (1.0 + 1e-12):
                raise ValueError(
                    f"timestep_s={self.timestep_s!r} is longer than tuning_timestep_s={self.tuning_timestep_s!r}, "
                    "the step the model is tuned for; set tuning_timestep_s=None to re-derive the model for it"
                )
        if not all(0.0 < f <= 1.0 for f in self.imu_arc_fractions):
            raise ValueError(f"imu_arc_fractions must lie in (0, 1], got {self.imu_arc_fractions!r}")
        self.geometry.check_stroke(self.cylinder.stroke_m)

    @property
    def model_timestep_s(self) -> float:
        """The step the Δt-dependent model parameters are derived for (s): ``tuning_timestep_s`` or ``timestep_s``."""
        return self.timestep_s if self.tuning_timestep_s is None else self.tuning_timestep_s

    def solref(self, value: tuple[float, float] | None) -> list[float]:
        return loop_solref(self.model_timestep_s, value)

    def beam_fe(self, *, point_tip: bool = False) -> fem.BeamFE:
        """The flexible span as an FE beam (clamped at the cylinder attachment)."""
        return fem.BeamFE.from_boom(self.boom, self.geometry, point_tip=point_tip)


@dataclass(frozen=True, eq=False)
class Plant:
    """A compiled plant and what it was built from.

    Attributes
    ----------
    model : mujoco.MjModel
    config : PlantConfig
    tuning : HingeTuning
        How the boom hinges were tuned to the FE beam.
    rest_qpos : ndarray, shape (nq,)
        Static equilibrium at rest (x = 0, boom on the end stop, deflected
        under gravity); also stored as keyframe ``rest``.
    """

    model: mujoco.MjModel
    config: PlantConfig
    tuning: HingeTuning
    rest_qpos: np.ndarray

    @property
    def layout(self) -> SegmentLayout:
        return self.tuning.layout

    @property
    def hinge_names(self) -> list[str]:
        return [hinge_joint_name(i) for i in range(1, self.config.segments + 1)]

    @property
    def segment_names(self) -> list[str]:
        return [segment_body_name(i) for i in range(self.config.segments + 1)]

    @property
    def imu_names(self) -> list[str]:
        return [imu_name(i) for i in range(1, len(self.config.imu_arc_fractions) + 1)]

    @property
    def sensor_names(self) -> list[str]:
        return [self.model.sensor(i).name for i in range(self.model.nsensor)]

    def make_data(self) -> mujoco.MjData:
        """Fresh MjData at the rest equilibrium, forward-computed."""
        data = mujoco.MjData(self.model)
        data.qpos[:] = self.rest_qpos
        mujoco.mj_forward(self.model, data)
        return data


def _in_plane(angle_rad: float, u: float, w: float) -> tuple[float, float]:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return (c * u - s * w, s * u + c * w)


def _set_inertial(body: mujoco.MjsBody, params: RigidBodyParams, frame_angle_rad: float, origin: tuple[float, float]) -> None:
    """Table 6.1 inertial properties given in a planar frame rotated by ``frame_angle_rad``.

    The body's own frame has x along its length and z in-plane.  Only the
    in-plane axis (-y) carries physics; the two out-of-plane principal
    moments are set equal to it (no joint uses them).
    """
    cx, cz = _in_plane(frame_angle_rad, params.com_x_m, params.com_y_m)
    body.mass = params.mass_kg
    body.ipos = [origin[0] + cx, 0.0, origin[1] + cz]
    body.iquat = [1.0, 0.0, 0.0, 0.0]
    body.inertia = [params.izz_kg_m2] * 3
    body.explicitinertial = True


def _capsule(body: mujoco.MjsBody, name: str, start: tuple[float, float], end: tuple[float, float], radius: float, rgba: list[float]) -> None:
    body.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[start[0], 0.0, start[1], end[0], 0.0, end[1]],
        size=[radius, 0.0, 0.0],
        rgba=rgba,
        **_VISUAL,
    )


def build_spec(config: PlantConfig, tuning: HingeTuning) -> mujoco.MjSpec:
    """MjSpec of the plant for ``config`` with tuned hinges (no keyframe)."""
    geo = config.geometry
    boom = config.boom
    theta0 = geo.rest_angle_rad
    a1 = math.radians(geo.a1_deg)
    a2 = math.radians(geo.a2_deg)
    x0 = geo.x0
    layout = tuning.layout

    spec = mujoco.MjSpec()
    spec.modelname = "flexible_hydraulic_boom"
    configure_options(spec, timestep_s=config.timestep_s, integrator=config.integrator, gravity_m_s2=config.gravity_m_s2)
    spec.option.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    spec.compiler.degree = False

    floor = spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[4.0, 2.0, 0.05], rgba=[0.85, 0.85, 0.85, 1.0]
    )
    floor.contype = 0
    floor.conaffinity = 0

    # {B1}: the base, fixed; its frame sits at the pivot with x from the base
    # pin toward the pivot (world angle 90° + a1).
    base = spec.worldbody.add_body(name="base", pos=[0.0, 0.0, config.pivot_height_m])
    _set_inertial(base, config.bodies.base, math.pi / 2.0 + a1, (0.0, 0.0))
    bx, bz = geo.base_pin_xz()
    _capsule(base, "base_column", (-0.15, -config.pivot_height_m), (-0.15, 0.05), 0.06, [0.3, 0.3, 0.35, 1.0])
    _capsule(base, "base_lug", (-0.15, 0.0), (bx, bz), 0.03, [0.3, 0.3, 0.35, 1.0])
    base.add_site(name="pivot", pos=[0.0, 0.0, 0.0])
    base.add_site(name="base_pin", pos=[bx, 0.0, bz])

    # {B11}: boom link; body frame x along the boom axis.  Table 6.1 gives its
    # CoM in {B11}, whose x points to the rod-eye pin, i.e. at -a2.
    link = base.add_body(name="boom_link", pos=[0.0, 0.0, 0.0], quat=plane_quat(theta0))
    joint = link.add_joint(name=BOOM_PIVOT, type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(PLANE_AXIS))
    joint.ref = theta0
    _set_inertial(link, config.bodies.boom_link, -a2, (0.0, 0.0))
    ru, rw = geo.rod_pin_boom()
    l0 = boom.clamp_offset_m(geo)
    half = 0.5 * boom.section.outer_m
    link.add_geom(
        name="boom_root_geom",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.5 * l0, half, half],
        pos=[0.5 * l0, 0.0, 0.0],
        rgba=[0.45, 0.5, 0.58, 1.0],
        **_VISUAL,
    )
    _capsule(link, "boom_bracket_front", (l0, 0.0), (ru, rw), 0.02, [0.4, 0.4, 0.45, 1.0])
    _capsule(link, "boom_bracket_rear", (0.0, 0.0), (ru, rw), 0.02, [0.4, 0.4, 0.45, 1.0])
    link.add_site(name="boom_rod_pin", pos=[ru, 0.0, rw])
    link.add_site(name="clamp", pos=[l0, 0.0, 0.0])
    add_boom_chain(
        spec,
        link,
        layout=layout,
        section=boom.section,
        mass_per_length_kg_m=boom.mass_per_length_kg_m,
        tip_mass_kg=boom.tip.mass_kg,
        tip_inertia_kg_m2=boom.tip.rotary_inertia_kg_m2,
        tip_side_m=boom.tip.side,
        hinges=tuning.hinges,
        imu_arc_positions_m=tuple(f * layout.flexible_length_m for f in config.imu_arc_fractions),
        origin=(l0, 0.0, 0.0),
    )

    # {B21}: cylinder barrel at the base pin, x along the cylinder.
    px, pz = geo.rod_pin_xz(theta0)
    phi_cyl = math.atan2(pz - bz, px - bx)
    cylinder = base.add_body(name="cylinder", pos=[bx, 0.0, bz], quat=plane_quat(phi_cyl))
    joint = cylinder.add_joint(name=CYLINDER_PIVOT, type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(PLANE_AXIS))
    joint.ref = phi_cyl
    _set_inertial(cylinder, config.bodies.cylinder, 0.0, (0.0, 0.0))
    cyl = config.cylinder
    barrel_length = cyl.stroke_m + 0.12
    _capsule(cylinder, "cylinder_barrel", (0.0, 0.0), (barrel_length, 0.0), 0.5 * cyl.bore_m + 0.006, [0.2, 0.35, 0.7, 1.0])

    # {B22}: piston and rod; frame at the rod-eye pin (x0 from the base pin at x = 0).
    piston = cylinder.add_body(name="piston", pos=[0.0, 0.0, 0.0])
    joint = piston.add_joint(name=PISTON_STROKE, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1.0, 0.0, 0.0])
    joint.range = [0.0, cyl.stroke_m]
    joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    joint.solref_limit = config.solref(config.limit_solref)
    joint.solimp_limit = solimp(config.limit_solimp)
    _set_inertial(piston, config.bodies.piston, 0.0, (x0, 0.0))
    _capsule(piston, "piston_rod", (x0 - barrel_length + 0.02, 0.0), (x0, 0.0), 0.5 * cyl.rod_m, [0.8, 0.8, 0.82, 1.0])
    piston.add_site(name="rod_eye", pos=[x0, 0.0, 0.0])

    add_site_connect(spec, ROD_PIN_EQUALITY, "rod_eye", "boom_rod_pin", timestep_s=config.model_timestep_s,
                     solref=config.loop_solref, impedance=config.loop_solimp)

    act = spec.add_actuator(name=CYLINDER_ACTUATOR, target=PISTON_STROKE, trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    act.gainprm = [1.0] + [0.0] * 9
    act.biastype = mujoco.mjtBias.mjBIAS_NONE
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE

    _add_sensors(spec, len(config.imu_arc_fractions))
    return spec


def _add_sensors(spec: mujoco.MjSpec, n_imu: int) -> None:
    """Named sensors.  Noise and quantisation are applied in Python (the
    MJCF ``noise`` attribute adds none); only the ideal readings live here."""
    S = mujoco.mjtSensor
    O = mujoco.mjtObj

    def add(name: str, kind: mujoco.mjtSensor, objtype: mujoco.mjtObj, objname: str) -> None:
        spec.add_sensor(name=name, type=kind, objtype=objtype, objname=objname)

    add(ENCODER_SENSOR, S.mjSENS_JOINTPOS, O.mjOBJ_JOINT, BOOM_PIVOT)
    for i in range(1, n_imu + 1):
        add(imu_gyro_sensor(i), S.mjSENS_GYRO, O.mjOBJ_SITE, imu_name(i))
        add(imu_accel_sensor(i), S.mjSENS_ACCELEROMETER, O.mjOBJ_SITE, imu_name(i))
    # Ground truth for logging and tests (never a controller input).
    add("boom_rate", S.mjSENS_JOINTVEL, O.mjOBJ_JOINT, BOOM_PIVOT)
    add("piston_pos", S.mjSENS_JOINTPOS, O.mjOBJ_JOINT, PISTON_STROKE)
    add("piston_vel", S.mjSENS_JOINTVEL, O.mjOBJ_JOINT, PISTON_STROKE)
    add("tip_pos", S.mjSENS_FRAMEPOS, O.mjOBJ_SITE, "tip")
    add("tip_linvel", S.mjSENS_FRAMELINVEL, O.mjOBJ_SITE, "tip")
    add("piston_endstop_force", S.mjSENS_JOINTLIMITFRC, O.mjOBJ_JOINT, PISTON_STROKE)



def tune_for(config: PlantConfig) -> HingeTuning:
    """Boom hinge tuning for ``config`` (its flexible span and tip load; armature for ``model_timestep_s``)."""
    return tune_hinges(
        config.beam_fe(),
        config.boom.section,
        segments=config.segments,
        timestep_s=config.model_timestep_s,
        fe_elements=config.fe_elements,
        damping_ratios=config.boom.damping_ratios,
        stability_number=config.stability_number,
        gravity_m_s2=config.gravity_m_s2,
    )


def rest_equilibrium(model: mujoco.MjModel, hinge_names: list[str]) -> np.ndarray:
    """qpos at rest: closed chain at x = 0, boom hinges at static equilibrium.

    The closed chain's rest pose is the model's reference configuration, which
    satisfies the loop closure exactly; the boom link is held there by the end
    stop, so only the hinges need solving (:func:`mjcf.analysis.solve_static_hinges`).
    """
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    solve_static_hinges(model, data, hinge_names)
    return data.qpos.copy()


def build_plant(config: PlantConfig | None = None) -> Plant:
    """Tune, build and compile the plant; add the ``rest`` keyframe."""
    config = PlantConfig() if config is None else config
    tuning = tune_for(config)
    spec = build_spec(config, tuning)
    model = spec.compile()
    hinge_names = [hinge_joint_name(i) for i in range(1, config.segments + 1)]
    rest = rest_equilibrium(model, hinge_names)
    spec.add_key(name="rest", qpos=rest.tolist())
    model = spec.compile()
    return Plant(model=model, config=config, tuning=tuning, rest_qpos=rest)


def to_xml(config: PlantConfig | None = None) -> str:
    """MJCF text of the plant (for inspection or use outside this project)."""
    config = PlantConfig() if config is None else config
    tuning = tune_for(config)
    spec = build_spec(config, tuning)
    model = spec.compile()
    rest = rest_equilibrium(model, [hinge_joint_name(i) for i in range(1, config.segments + 1)])
    spec.add_key(name="rest", qpos=rest.tolist())
    spec.compile()
    return spec.to_xml()


def joint_qpos(plant: Plant, data: mujoco.MjData, name: str) -> float:
    """Scalar qpos of a named 1-DOF joint."""
    return float(data.qpos[qpos_indices(plant.model, [name])[0]])


def chain_qpos(plant: Plant, x_m: float, *, hinge_qpos: np.ndarray | None = None) -> np.ndarray:
    """qpos with the rigid closed chain at stroke ``x_m`` (thesis eq. 5.34-5.36).

    The boom hinges keep ``hinge_qpos`` (default: straight).  The loop closes
    exactly: the rod eye sits on the boom's rod pin.
    """
    geo = plant.config.geometry
    stroke = plant.config.cylinder.stroke_m
    if not -1e-9 <= x_m <= stroke + 1e-9:
        raise ValueError(f"x_m={x_m!r} is outside the stroke [0, {stroke}]")
    model = plant.model
    theta = geo.theta_at_stroke(x_m)
    bx, bz = geo.base_pin_xz()
    px, pz = geo.rod_pin_xz(theta)
    qpos = model.qpos0.copy()
    qpos[qpos_indices(model, [BOOM_PIVOT])[0]] = theta
    qpos[qpos_indices(model, [CYLINDER_PIVOT])[0]] = math.atan2(pz - bz, px - bx)
    qpos[qpos_indices(model, [PISTON_STROKE])[0]] = x_m
    if hinge_qpos is not None:
        qpos[qpos_indices(model, plant.hinge_names)] = hinge_qpos
    return qpos


def static_state(plant: Plant, x_m: float) -> tuple[np.ndarray, float]:
    """Static equilibrium held by the cylinder at stroke ``x_m``.

    Returns the qpos (closed chain at x, boom hinges at their static
    deflection under gravity) and the cylinder force f_c (N) that holds it.
    The force follows from virtual work: with the hinges frozen at their
    equilibrium (envelope theorem), f_c = dU/dθ / (dx/dθ), U the potential
    energy of gravity and springs (``mj_energyPos``), by central differences
    along the closed chain.
    """
    model = plant.model
    data = mujoco.MjData(model)
    data.qpos[:] = chain_qpos(plant, x_m)
    solve_static_hinges(model, data, plant.hinge_names)
    hinges = data.qpos[qpos_indices(model, plant.hinge_names)].copy()
    qpos = data.qpos.copy()
    h = 1e-5
    lo, hi = max(x_m - h, 0.0), min(x_m + h, plant.config.cylinder.stroke_m)
    energies = []
    for xs in (lo, hi):
        data.qpos[:] = chain_qpos(plant, xs, hinge_qpos=hinges)
        mujoco.mj_kinematics(model, data)
        mujoco.mj_energyPos(model, data)
        energies.append(float(data.energy[0]))
    force = (energies[1] - energies[0]) / (hi - lo)
    return qpos, force
