"""MuJoCo model of seed 001's two-cylinder crane and its contact environment (MjSpec).

Kinematic tree (every element named; the crane moves in the world x-z plane,
hinges about world −y so that positive angles lift, as in :mod:`systems.crane.params`)::

    world
    ├── base                       fixed, joint 1 at (0, 0, pivot height)
    │   ├── boom                   hinge ``boom_joint`` (q1, absolute, rad)
    │   │   ├── jib                hinge ``jib_joint`` (q2, relative to the boom, rad)
    │   │   │   └── payload        M = 475 kg, sphere geom ``foot`` (the end effector {G})
    │   │   └── barrel2            hinge ``barrel2_joint`` (relative to the boom)
    │   │       └── rod2           slide ``piston2`` (x2, stroke, m)
    │   └── barrel1                hinge ``barrel1_joint`` (absolute)
    │       └── rod1               slide ``piston1`` (x1, stroke, m)
    └── plate                      slide ``plate_slide`` (vertical, ≤ 0), geom ``plate``

    equalities ``rod1_eye`` (site ``rod1_eye`` on ``boom_cyl1_pin``) and
    ``rod2_eye`` (``rod2_eye`` on ``jib_cyl2_pin``) close the two triangles.

Joint references are the build pose (``CranePlantConfig.q_build_rad``), so
``qpos`` holds the absolute boom angle, the relative jib angle, the
barrels' angles and the strokes directly.  Actuators ``cylinder1`` /
``cylinder2`` take the cylinder forces f_c (N, + extends) from the plant's
hydraulics every physics step.  The plate's sprung law
(:class:`systems.crane.params.EnvironmentParams`) is applied by the plant as a joint
force; only the foot and the plate collide (contype/conaffinity), with a
near-rigid frictionless contact (condim 1) so that the plate's spring is the
environment's compliance; the plant adds the sliding friction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from mjcf.closed_chain import NEAR_RIGID_SOLIMP, add_site_connect, loop_solref, solimp
from fem.constants import GRAVITY_M_S2
from systems.crane.params import CraneParams, RigidBodyParams
from systems.crane.controllers.vdc.kinematics import CraneKinematics

BOOM_JOINT, JIB_JOINT = "boom_joint", "jib_joint"
BARREL_JOINTS = ("barrel1_joint", "barrel2_joint")
PISTONS = ("piston1", "piston2")
ACTUATORS = ("cylinder1", "cylinder2")
EQUALITIES = ("rod1_eye", "rod2_eye")
PLATE_SLIDE = "plate_slide"
FOOT_GEOM, PLATE_GEOM = "foot", "plate"
ENCODER_SENSORS = ("boom_encoder", "jib_encoder")

#: Physics time step (s): 0.5 ms, six per 3 ms control period.
from systems.crane.params import CRANE_DEFAULT_TIMESTEP_S as DEFAULT_TIMESTEP_S  # noqa: E402

_AXIS = [0.0, -1.0, 0.0]  # hinge axis: world −y, so +angle turns x toward +z


def _quat(angle_rad: float) -> list[float]:
    return [math.cos(0.5 * angle_rad), 0.0, -math.sin(0.5 * angle_rad), 0.0]


def _xz(p) -> list[float]:
    return [float(p[0]), 0.0, float(p[1])]


@dataclass(frozen=True)
class CranePlantConfig:
    """What the MuJoCo model is built from.

    Attributes
    ----------
    params : systems.crane.params.CraneParams
    q_build_rad : (float, float)
        Pose (q1, q2) the bodies are placed in (the joints' references).
    plate_x_m, plate_top_y_m : float
        Plate centre (X) and top surface height (Y) in the crane's planar frame (m,
        origin joint 1).  ``plate_top_y_m=None``: no plate (free-space runs).
    timestep_s : float
    loop_solref : tuple or None
        solref of the two loop closures (default: two physics steps, critically damped).
    contact_solref : (float, float) or None
        solref of the foot-plate contact; None: (``EnvironmentParams.contact_time_constant_s``, 1),
        the steel foot on the top board's local compliance (a one-step impact spike otherwise).
    """

    params: CraneParams = field(default_factory=CraneParams)
    q_build_rad: tuple[float, float] = (math.radians(20.0), math.radians(-45.0))
    plate_x_m: float = 2.75
    plate_top_y_m: float | None = None
    timestep_s: float = DEFAULT_TIMESTEP_S
    loop_solref: tuple[float, float] | None = None
    contact_solref: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.timestep_s) and 0.0 < self.timestep_s <= 0.003):
            raise ValueError(f"timestep_s must be in (0, 0.003] s, got {self.timestep_s!r}")


@dataclass(frozen=True, eq=False)
class CraneModel:
    """A compiled crane model and the names/addresses the plant needs."""

    config: CranePlantConfig
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    kinematics: CraneKinematics

    def qpos_for(self, q1: float, q2: float, plate_q: float = 0.0) -> np.ndarray:
        """qpos with the joints at (q1, q2) and every loop closed (barrels and strokes from the triangles)."""
        m = self.model
        k = self.kinematics
        qpos = m.qpos0.copy()
        x1, x2 = k.strokes(q1, q2)
        phi1 = k.barrel_angle(q1, q2, 1)
        phi2 = k.barrel_angle(q1, q2, 2) - q1  # relative to the boom
        for name, v in ((BOOM_JOINT, q1), (JIB_JOINT, q2), (BARREL_JOINTS[0], phi1), (BARREL_JOINTS[1], phi2),
                        (PISTONS[0], x1), (PISTONS[1], x2)):
            qpos[m.jnt_qposadr[m.joint(name).id]] = v
        if self.config.plate_top_y_m is not None:
            qpos[m.jnt_qposadr[m.joint(PLATE_SLIDE).id]] = plate_q
        return qpos


def _inertial(body: mujoco.MjsBody, p: RigidBodyParams) -> None:
    body.mass = p.mass_kg
    body.ipos = [p.com_x_m, 0.0, p.com_y_m]
    # I_zz of the plane is about world y; the out-of-plane ones only need to be positive and consistent.
    body.inertia = [0.5 * p.izz_kg_m2, p.izz_kg_m2, 0.5 * p.izz_kg_m2]
    body.explicitinertial = True


def _capsule(body, name, a, b, radius, rgba):
    g = body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=_xz(a) + _xz(b), size=[radius, 0, 0],
                      rgba=rgba)
    g.contype = 0
    g.conaffinity = 0
    g.mass = 0.0
    g.density = 0.0
    return g


def build_spec(config: CranePlantConfig) -> tuple[mujoco.MjSpec, CraneKinematics]:
    """MjSpec of the crane (+ plate) for ``config``."""
    p = config.params
    geo, bodies = p.geometry, p.bodies
    kin = CraneKinematics(geo)
    q1, q2 = config.q_build_rad
    pts = kin.points(q1, q2)
    dt = config.timestep_s

    spec = mujoco.MjSpec()
    spec.modelname = "seed001_crane"
    spec.compiler.degree = False
    spec.option.timestep = dt
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.gravity = [0.0, 0.0, -GRAVITY_M_S2]

    floor = spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[5.0, 2.0, 0.05],
                                    pos=[1.5, 0.0, 0.0], rgba=[0.85, 0.85, 0.85, 1.0])
    floor.contype = 0
    floor.conaffinity = 0

    h = p.pivot_height_m
    base = spec.worldbody.add_body(name="base", pos=[0.0, 0.0, h])
    _capsule(base, "column", (-0.1, -h), (0.0, 0.0), 0.12, [0.3, 0.3, 0.35, 1.0])
    _capsule(base, "cyl1_lug", (0.0, 0.0), geo.cyl1_base_pin_m, 0.04, [0.3, 0.3, 0.35, 1.0])
    base.add_site(name="joint1", pos=[0.0, 0.0, 0.0])
    base.add_site(name="base_cyl1_pin", pos=_xz(geo.cyl1_base_pin_m))

    # Boom: frame at joint 1, x toward joint 2.
    boom = base.add_body(name="boom", pos=[0.0, 0.0, 0.0], quat=_quat(q1))
    j = boom.add_joint(name=BOOM_JOINT, type=mujoco.mjtJoint.mjJNT_HINGE, axis=_AXIS)
    j.ref = q1
    _inertial(boom, bodies.boom)
    _capsule(boom, "boom_beam", (-0.1, 0.0), (geo.boom_length_m + 0.05, 0.0), 0.09, [0.85, 0.55, 0.1, 1.0])
    _capsule(boom, "boom_cyl1_bracket", (0.5, 0.0), geo.cyl1_boom_pin_m, 0.03, [0.6, 0.4, 0.1, 1.0])
    _capsule(boom, "boom_cyl2_bracket", (0.6, 0.0), geo.cyl2_boom_pin_m, 0.03, [0.6, 0.4, 0.1, 1.0])
    boom.add_site(name="boom_cyl1_pin", pos=_xz(geo.cyl1_boom_pin_m))
    boom.add_site(name="boom_cyl2_pin", pos=_xz(geo.cyl2_boom_pin_m))
    boom.add_site(name="joint2", pos=[geo.boom_length_m, 0.0, 0.0])

    # Jib: frame at joint 2, x toward the tip.
    jib = boom.add_body(name="jib", pos=[geo.boom_length_m, 0.0, 0.0], quat=_quat(q2))
    j = jib.add_joint(name=JIB_JOINT, type=mujoco.mjtJoint.mjJNT_HINGE, axis=_AXIS)
    j.ref = q2
    _inertial(jib, bodies.jib)
    _capsule(jib, "jib_beam", (-0.05, 0.0), (geo.jib_length_m, 0.0), 0.075, [0.85, 0.55, 0.1, 1.0])
    _capsule(jib, "jib_cyl2_bracket", (0.2, 0.0), geo.cyl2_jib_pin_m, 0.03, [0.6, 0.4, 0.1, 1.0])
    jib.add_site(name="jib_cyl2_pin", pos=_xz(geo.cyl2_jib_pin_m))
    jib.add_site(name="jib_tip", pos=[geo.jib_length_m, 0.0, 0.0])

    payload = jib.add_body(name="payload", pos=[0.0, 0.0, 0.0])
    _inertial(payload, bodies.payload)
    pc = (bodies.payload.com_x_m, bodies.payload.com_y_m)
    box = payload.add_geom(name="payload_block", type=mujoco.mjtGeom.mjGEOM_BOX, pos=_xz(pc), size=[0.2, 0.2, 0.2],
                           rgba=[0.35, 0.35, 0.4, 1.0])
    box.contype = box.conaffinity = 0
    box.mass = 0.0
    _capsule(payload, "foot_leg", pc, geo.foot_m, 0.03, [0.3, 0.3, 0.3, 1.0])
    foot = payload.add_geom(name=FOOT_GEOM, type=mujoco.mjtGeom.mjGEOM_SPHERE, pos=_xz(geo.foot_m),
                            size=[geo.foot_radius_m, 0, 0], rgba=[0.1, 0.1, 0.1, 1.0])
    foot.mass = 0.0
    foot.contype = 1
    foot.conaffinity = 0
    # Normal contact only: MuJoCo's stick-slip of a stiff frictional contact chatters at the physics
    # step under the crane's load (measured: the normal force alternated 0 / 2× per step); the sliding
    # friction is applied by the plant as a regularised Coulomb law (systems.crane.plant).
    foot.condim = 1
    foot.solref = loop_solref(dt, config.contact_solref if config.contact_solref is not None
                              else (p.environment.contact_time_constant_s, 1.0))
    foot.solimp = solimp(NEAR_RIGID_SOLIMP)
    payload.add_site(name="foot_centre", pos=_xz(geo.foot_m))

    # Cylinders: barrel frame at the barrel pin, x toward the rod eye; the rod frame at the eye.
    for k, (parent, pin_local, up_pt, dn_pt, x30, barrel_p, rod_p) in enumerate((
        (base, geo.cyl1_base_pin_m, pts["cyl1_base"], pts["cyl1_boom"], geo.cyl1_closed_length_m,
         bodies.barrel1, bodies.rod1),
        (boom, geo.cyl2_boom_pin_m, pts["cyl2_boom"], pts["cyl2_jib"], geo.cyl2_closed_length_m,
         bodies.barrel2, bodies.rod2),
    ), start=1):
        phi_world = math.atan2(dn_pt[1] - up_pt[1], dn_pt[0] - up_pt[0])
        phi = phi_world - (q1 if k == 2 else 0.0)
        stroke = math.hypot(dn_pt[0] - up_pt[0], dn_pt[1] - up_pt[1]) - x30
        barrel = parent.add_body(name=f"barrel{k}", pos=_xz(pin_local), quat=_quat(phi))
        j = barrel.add_joint(name=BARREL_JOINTS[k - 1], type=mujoco.mjtJoint.mjJNT_HINGE, axis=_AXIS)
        j.ref = phi
        _inertial(barrel, barrel_p)
        cyl = p.hydraulics.cylinder
        barrel_len = cyl.stroke_m + 0.12
        _capsule(barrel, f"barrel{k}_tube", (0.0, 0.0), (barrel_len, 0.0), 0.5 * cyl.bore_m + 0.008,
                 [0.2, 0.35, 0.7, 1.0])
        rod = barrel.add_body(name=f"rod{k}", pos=[x30 + stroke, 0.0, 0.0])
        j = rod.add_joint(name=PISTONS[k - 1], type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1.0, 0.0, 0.0])
        j.ref = stroke
        j.range = [0.0, cyl.stroke_m]
        j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        j.solref_limit = loop_solref(dt, None)
        j.solimp_limit = solimp(NEAR_RIGID_SOLIMP)
        _inertial(rod, rod_p)
        _capsule(rod, f"rod{k}_bar", (-(x30 - 0.05), 0.0), (0.0, 0.0), 0.5 * cyl.rod_m, [0.8, 0.8, 0.82, 1.0])
        rod.add_site(name=f"rod{k}_eye", pos=[0.0, 0.0, 0.0])
        act = spec.add_actuator(name=ACTUATORS[k - 1], target=PISTONS[k - 1], trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        act.gainprm = [1.0] + [0.0] * 9
        act.biastype = mujoco.mjtBias.mjBIAS_NONE
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    add_site_connect(spec, EQUALITIES[0], "rod1_eye", "boom_cyl1_pin", timestep_s=dt, solref=config.loop_solref)
    add_site_connect(spec, EQUALITIES[1], "rod2_eye", "jib_cyl2_pin", timestep_s=dt, solref=config.loop_solref)

    if config.plate_top_y_m is not None:
        env = p.environment
        plate = spec.worldbody.add_body(name="plate", pos=[config.plate_x_m, 0.0, h + config.plate_top_y_m])
        plate.gravcomp = 1.0  # the stack's weight rests on the mat already: only the crane's push compresses it
        j = plate.add_joint(name=PLATE_SLIDE, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, 0.0, 1.0])
        j.range = [-env.travel_m, 0.0]
        j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        j.solref_limit = loop_solref(dt, None)
        j.solimp_limit = solimp(NEAR_RIGID_SOLIMP)
        plate.mass = env.plate_mass_kg
        plate.ipos = [0.0, 0.0, -0.05]
        plate.inertia = [1.0, 1.0, 1.0]
        plate.explicitinertial = True
        g = plate.add_geom(name=PLATE_GEOM, type=mujoco.mjtGeom.mjGEOM_BOX, pos=[0.0, 0.0, -0.05],
                           size=[0.8, 0.5, 0.05], rgba=[0.7, 0.55, 0.35, 1.0])
        g.mass = 0.0
        g.contype = 0
        g.conaffinity = 1
        g.condim = 1
        g.solref = loop_solref(dt, config.contact_solref)
        g.solimp = solimp(NEAR_RIGID_SOLIMP)
        spec.add_sensor(name="plate_pos", type=mujoco.mjtSensor.mjSENS_JOINTPOS, objtype=mujoco.mjtObj.mjOBJ_JOINT,
                        objname=PLATE_SLIDE)

    S, O = mujoco.mjtSensor, mujoco.mjtObj
    spec.add_sensor(name=ENCODER_SENSORS[0], type=S.mjSENS_JOINTPOS, objtype=O.mjOBJ_JOINT, objname=BOOM_JOINT)
    spec.add_sensor(name=ENCODER_SENSORS[1], type=S.mjSENS_JOINTPOS, objtype=O.mjOBJ_JOINT, objname=JIB_JOINT)
    spec.add_sensor(name="foot_pos", type=S.mjSENS_FRAMEPOS, objtype=O.mjOBJ_SITE, objname="foot_centre")
    return spec, kin


def build_crane(config: CranePlantConfig | None = None) -> CraneModel:
    """Compile the crane for ``config``."""
    config = CranePlantConfig() if config is None else config
    spec, kin = build_spec(config)
    model = spec.compile()
    return CraneModel(config, spec, model, kin)


def to_xml(config: CranePlantConfig | None = None) -> str:
    """The crane as MJCF text."""
    config = CranePlantConfig() if config is None else config
    spec, _ = build_spec(config)
    spec.compile()
    return spec.to_xml()
