"""MuJoCo model of the flexible slider-crank (seed 003, Fig. 1).

Kinematic tree (every element named; the mechanism lies in the horizontal
x-y plane, all hinges about +z, gravity off as in the paper)::

    world
    ├── crank            hinge ``crank`` (θ, rad) at O, armature g_r² J_m, damping g_r² B_m
    │   └── rod_root     hinge ``rod_pin_a`` at the crank pin A (r along the crank)
    │       └── rod_seg_0 … rod_seg_N   the segmented rod, hinges rod_hinge_1..N,
    │                                   site ``rod_tip`` at pin B
    └── slider           slide ``slider`` along world +x (the piston, M4), site ``slider_pin``

    equality ``loop_b``: connect ``rod_tip`` on ``slider_pin`` (pin B closes the loop)

At θ = 0 the crank points along +x and the rod runs from A = (r, 0) to
B = (r + l, 0) (the paper's initial pose, θ = φ = 0).  The paper's φ
(r sin θ = l sin φ, eq. A3) is the rod's angle below the X axis: the rod's
absolute angle is -φ.

The rod is :mod:`mjcf.pinned_link`'s chain: N rigid segments with hinges at
the element midpoints, tuned to the pinned-pinned Timoshenko FE beam of
:mod:`fem.timoshenko` (modes 1-3 and the midspan deflection under a uniform
load), with modal damping from the paper's ε2 (transverse, mass-
proportional) and ε3 (cross-section rotation): ζ_n = ε2 ω_T/(2 ω_n) + ε3 π²/2
(:meth:`systems.slider_crank.params.DampingParams.modal_damping_ratio`).
The rod is axially rigid in MuJoCo; its axial deformation (the paper's h
and f) is recovered from the axial force along it (:mod:`systems.slider_crank.plant`).

Actuators.  ``motor`` (on ``crank``, N m, gear 1): the drive's torque
g_r K_t i_q.  ``servo_p``/``servo_v`` (on ``crank``): the stiff position and
velocity servo of the prescribed-motion drive (the paper's "the crank rotates
with a constant angular velocity"), zero gain unless the plant drives the crank
kinematically.  ``disturbance`` (on ``slider``, N): the external force F.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import mujoco

from mjcf.closed_chain import add_site_connect
from mjcf.flexible_link import XY_PLANE, LinkNames, add_link_chain, configure_options
from mjcf.pinned_link import PinnedTuning, RodSection, tune_pinned_hinges
from systems.slider_crank.params import TIMESTEP_S, SliderCrankParams

#: Names of the rod's MuJoCo elements.
ROD = LinkNames("rod")
#: Hinges of the segmented rod (even: a segment centre at midspan).
DEFAULT_SEGMENTS = 8
#: Mesh of the FE reference.
FE_ELEMENTS = 40
#: Bandwidth of the prescribed-motion servo (rad/s): 2 kHz, well above the
#: crank's 0.2 ω_T = 693 rad/s and below the physics step's limit.
SERVO_BANDWIDTH_RAD_S = 2.0 * math.pi * 2000.0
#: Effective inertia the servo gains are placed for (kg m²): J_m + crank + rod/piston reflected at θ = 90°.
_SERVO_INERTIA_KG_M2 = 1.6e-3


@dataclass(frozen=True)
class SliderCrankModelConfig:
    """What the model is built from.

    Attributes
    ----------
    params : SliderCrankParams
    segments : int
        Rod hinges N (even).
    timestep_s : float
        Physics step (s).
    servo : bool
        Give the prescribed-motion servo its gains (else zero: the motor alone drives).
    """

    params: SliderCrankParams = field(default_factory=SliderCrankParams)
    segments: int = DEFAULT_SEGMENTS
    timestep_s: float = TIMESTEP_S
    servo: bool = False


@lru_cache(maxsize=8)
def tune_rod(params: SliderCrankParams, segments: int, timestep_s: float) -> PinnedTuning:
    """The rod's hinges tuned to the pinned-pinned Timoshenko FE beam (0.1-0.3 s; cached per frozen input)."""
    rod, damping = params.rod, params.damping
    return tune_pinned_hinges(
        rod.beam(), RodSection(rod.diameter_m), segments=segments, names=ROD, plane=XY_PLANE,
        timestep_s=timestep_s, damping_ratio=lambda w: damping.modal_damping_ratio(rod, w),
        n_modes=3, fe_elements=FE_ELEMENTS,
    )


def build_spec(config: SliderCrankModelConfig) -> tuple[mujoco.MjSpec, PinnedTuning]:
    """The MjSpec of the mechanism and the rod's tuning."""
    p = config.params
    tuning = tune_rod(p, config.segments, config.timestep_s)
    r, l = p.crank_length_m, p.rod.length_m
    motor = p.motor
    spec = mujoco.MjSpec()
    spec.modelname = "slider_crank"
    configure_options(spec, timestep_s=config.timestep_s, integrator="implicitfast", gravity_m_s2=0.0)
    visual = dict(contype=0, conaffinity=0, group=1, mass=0.0)

    crank = spec.worldbody.add_body(name="crank", pos=[0.0, 0.0, 0.0])
    joint = crank.add_joint(name="crank", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, 1.0])
    joint.armature = motor.gear_ratio**2 * motor.rotor_inertia_kg_m2
    joint.damping = [motor.gear_ratio**2 * motor.viscous_damping_n_m_s_rad, 0.0, 0.0]
    m2 = p.mechanism.crank_mass_kg
    crank.mass = m2
    crank.ipos = [0.5 * r, 0.0, 0.0]
    # A uniform bar about its centre: M2 r²/12, so M2 r²/3 about O (eq. A20).
    crank.inertia = [1e-9, m2 * r * r / 12.0, m2 * r * r / 12.0]
    crank.explicitinertial = True
    crank.add_geom(name="crank_geom", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5 * r, 0.004, 0.003],
                   pos=[0.5 * r, 0.0, 0.0], rgba=[0.3, 0.35, 0.45, 1.0], **visual)
    crank.add_site(name="crank_pin", pos=[r, 0.0, 0.0])

    root = crank.add_body(name="rod_root", pos=[r, 0.0, 0.0])
    root.add_joint(name="rod_pin_a", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, 1.0])
    root.mass, root.inertia, root.explicitinertial = 1e-12, [1e-15, 1e-15, 1e-15], True
    root.add_site(name="pin_a", pos=[0.0, 0.0, 0.0])
    add_link_chain(spec, root, names=ROD, plane=XY_PLANE, layout=tuning.layout, section=RodSection(p.rod.diameter_m),
                   mass_per_length_kg_m=p.rod.mass_per_length_kg_m, tip_mass_kg=0.0, tip_inertia_kg_m2=0.0,
                   tip_side_m=0.0, hinges=tuning.hinges, rgba=(0.7, 0.72, 0.78, 1.0))

    slider = spec.worldbody.add_body(name="slider", pos=[r + l, 0.0, 0.0])
    slider.add_joint(name="slider", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1.0, 0.0, 0.0])
    slider.mass = p.mechanism.piston_mass_kg
    slider.inertia = [1e-7, 1e-7, 1e-7]
    slider.explicitinertial = True
    slider.add_geom(name="slider_geom", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.012, 0.008, 0.006],
                    rgba=[0.85, 0.45, 0.1, 1.0], **visual)
    slider.add_site(name="slider_pin", pos=[0.0, 0.0, 0.0])
    add_site_connect(spec, "loop_b", ROD.tip_site_name, "slider_pin", timestep_s=config.timestep_s)

    kp = _SERVO_INERTIA_KG_M2 * SERVO_BANDWIDTH_RAD_S**2 if config.servo else 0.0
    kv = 2.0 * _SERVO_INERTIA_KG_M2 * SERVO_BANDWIDTH_RAD_S if config.servo else 0.0
    spec.add_actuator(name="motor", target="crank", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    servo_p = spec.add_actuator(name="servo_p", target="crank", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    servo_p.set_to_position(kp=kp)
    servo_v = spec.add_actuator(name="servo_v", target="crank", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    servo_v.set_to_velocity(kv=kv)
    spec.add_actuator(name="disturbance", target="slider", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    spec.add_sensor(name="encoder", type=mujoco.mjtSensor.mjSENS_JOINTPOS, objtype=mujoco.mjtObj.mjOBJ_JOINT,
                    objname="crank")
    spec.add_sensor(name="crank_rate", type=mujoco.mjtSensor.mjSENS_JOINTVEL, objtype=mujoco.mjtObj.mjOBJ_JOINT,
                    objname="crank")
    # The strain gauges beside midspan read the hinge angles there (the element's integrated curvature).
    for k in gauge_hinges(config.segments):
        spec.add_sensor(name=f"gauge_{k}", type=mujoco.mjtSensor.mjSENS_JOINTPOS, objtype=mujoco.mjtObj.mjOBJ_JOINT,
                        objname=ROD.hinge(k))
    return spec, tuning


def gauge_hinges(segments: int) -> tuple[int, int]:
    """The two hinges beside midspan that carry strain gauges (N/2 and N/2 + 1)."""
    return segments // 2, segments // 2 + 1


def build_model(config: SliderCrankModelConfig) -> tuple[mujoco.MjModel, PinnedTuning]:
    """The compiled model and the rod's tuning."""
    spec, tuning = build_spec(config)
    return spec.compile(), tuning


def rigid_pose(params: SliderCrankParams, theta_rad: float, theta_dot_rad_s: float) -> dict:
    """The rigid mechanism's joint positions and speeds at crank angle θ and speed θ̇ (eq. A3, 6a-b).

    φ = asin(R sin θ), φ̇ = R θ̇ cos θ / cos φ; the rod's root hinge
    ``rod_pin_a`` = -φ - θ (relative to the crank); the slider's travel from
    its θ = 0 position ``slider`` = r cos θ + l cos φ - (r + l).
    """
    r, l, ratio = params.crank_length_m, params.rod.length_m, params.mechanism.crank_ratio
    phi = math.asin(ratio * math.sin(theta_rad))
    phi_dot = ratio * theta_dot_rad_s * math.cos(theta_rad) / math.cos(phi)
    x_dot = -r * theta_dot_rad_s * math.sin(theta_rad) - l * math.sin(phi) * phi_dot
    return {
        "crank": (theta_rad, theta_dot_rad_s),
        "rod_pin_a": (-phi - theta_rad, -phi_dot - theta_dot_rad_s),
        "slider": (r * math.cos(theta_rad) + l * math.cos(phi) - (r + l), x_dot),
        "phi": (phi, phi_dot),
    }
