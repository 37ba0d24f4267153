"""The KUKA 361's MuJoCo model: an MJCF string filled from :class:`systems.kuka.params.KukaParams`.

Bodies ``link1`` .. ``link6`` hang from the world in a chain, each with
identity orientation at q = 0 and its hinge ``j1`` .. ``j6`` at its origin
(axes as :attr:`LinkParams.axis`); each joint's armature is the rotor
inertia × gear² and its damping the drive's viscous friction (integrated
implicitly by ``implicitfast``).  ``end_effector`` is welded to link6 at
:attr:`EndEffectorParams.pos_m`; its site ``wrist_c`` (the cutting point C)
carries the sensors ``wrist_force`` / ``wrist_torque``, and its sphere geoms
``ball1`` .. ``ball3`` are the ball bearings.  The box ``plate`` (10 mm, its
top face through :attr:`PlateParams.top_center_m`, tilted about its x axis)
sits on a steel base.

Contacts: only ball ↔ plate (``contype``/``conaffinity`` bits), frictionless
(``condim`` 1: rolling bearings), stiff and critically damped: ``solref`` =
(2 Δt, 1) with Δt the physics step, ``solimp`` near rigid (0.99, 0.999,
1 mm), so that any bounce is the controller's.  The link geoms are for the
picture only.  The actuators ``drive1`` .. ``drive6`` are plain joint
torques (N m) that :class:`systems.kuka.plant.KukaPlant` sets every step.
"""

from __future__ import annotations

import math

from systems.kuka.params import TIMESTEP_S, KukaParams

_LINK_RADII_M = (0.16, 0.10, 0.07, 0.055, 0.05, 0.045)
_COLORS = ("0.95 0.55 0.1 1", "0.95 0.55 0.1 1", "0.95 0.55 0.1 1", "0.3 0.3 0.3 1", "0.3 0.3 0.3 1",
           "0.5 0.5 0.5 1")


def _f(x) -> str:
    return " ".join(repr(float(v)) for v in x)


def _inertial(mass: float, com, inertia) -> str:
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    return (f'<inertial pos="{_f(com)}" mass="{mass!r}" '
            f'fullinertia="{_f((ixx, iyy, izz, ixy, ixz, iyz))}"/>')


def _link_geom(k: int, child_pos) -> str:
    """A capsule from the joint to the next joint (the picture), or a small sphere where they coincide."""
    r = _LINK_RADII_M[k]
    if math.dist((0.0, 0.0, 0.0), child_pos) < 1e-6:
        return f'<geom type="sphere" size="{r!r}" rgba="{_COLORS[k]}"/>'
    return f'<geom type="capsule" fromto="0 0 0 {_f(child_pos)}" size="{r!r}" rgba="{_COLORS[k]}"/>'


def mjcf(params: KukaParams | None = None, *, plate_tilt_deg: float | None = None,
         timestep_s: float = TIMESTEP_S) -> str:
    """The MJCF of ``params`` (plate tilt ``plate_tilt_deg`` overriding :attr:`PlateParams.tilt_deg`).

    Parameters
    ----------
    params : KukaParams, optional
    plate_tilt_deg : float, optional
        Rotation of the plate about its x axis (deg).
    timestep_s : float
        Physics step (s); the contacts' ``solref`` time constant is twice it.
    """
    p = KukaParams() if params is None else params
    if not (isinstance(timestep_s, (int, float)) and math.isfinite(timestep_s) and 1e-6 <= timestep_s <= 0.0025):
        raise ValueError(f"timestep_s must be in [1e-6, 0.0025] s, got {timestep_s!r}")
    tilt = p.plate.tilt_deg if plate_tilt_deg is None else plate_tilt_deg
    if not (isinstance(tilt, (int, float)) and math.isfinite(tilt) and -30.0 <= tilt <= 30.0):
        raise ValueError(f"plate_tilt_deg must be in [-30, 30] deg, got {tilt!r}")
    ee = p.end_effector
    solref = f"{2 * timestep_s!r} 1"
    links = p.links
    # nested bodies, innermost first
    balls = "\n".join(
        f'<geom name="ball{i + 1}" type="sphere" pos="{_f(c)}" size="{ee.ball_radius_m!r}" contype="1" '
        f'conaffinity="0" condim="1" solref="{solref}" solimp="0.99 0.999 0.001" rgba="0.8 0.8 0.85 1"/>'
        for i, c in enumerate(ee.ball_centers_m()))
    disc_z = ee.ball_center_z_m - ee.ball_radius_m - 0.006
    inner = f"""
<body name="end_effector" pos="{_f(ee.pos_m)}">
  {_inertial(ee.mass_kg, ee.com_m, ee.inertia_kg_m2)}
  <site name="wrist_c" pos="0 0 0" size="0.012" rgba="0.2 0.6 1 1"/>
  <geom type="cylinder" fromto="0 0 0 0 0 {disc_z!r}" size="0.035" rgba="0.25 0.45 0.8 1"/>
  <geom type="cylinder" fromto="0 0 {disc_z!r} 0 0 {disc_z + 0.006!r}"
        size="{ee.ball_circle_radius_m + 0.015!r}" rgba="0.7 0.7 0.75 1"/>
  {balls}
</body>"""
    for k in range(5, -1, -1):
        link, drive = links[k], p.drives[k]
        child = ee.pos_m if k == 5 else links[k + 1].pos_m
        lo, hi = p.joint_ranges_rad[k]
        inner = f"""
<body name="{link.name}" pos="{_f(link.pos_m)}">
  <joint name="j{k + 1}" type="hinge" axis="{_f(link.axis)}" range="{lo!r} {hi!r}" limited="true"
         armature="{drive.armature_kg_m2!r}" damping="{drive.viscous_nm_s_rad!r}"/>
  {_inertial(link.mass_kg, link.com_m, link.inertia_kg_m2)}
  {_link_geom(k, child)}
  {inner}
</body>"""
    plate = p.plate
    hx, hy = plate.half_size_m
    th = plate.thickness_m
    base_h = 0.05
    c = plate.top_center_m
    stand_top = c[2] - th - base_h - abs(math.sin(math.radians(tilt))) * hy
    stand = (f'<geom name="plate_stand" type="box" pos="{c[0]!r} {c[1]!r} {stand_top / 2!r}" '
             f'size="{0.6 * hx!r} {0.6 * hy!r} {stand_top / 2!r}" rgba="0.35 0.37 0.4 1"/>') if stand_top > 0.01 else ""
    actuators = "\n".join(f'<motor name="drive{k}" joint="j{k}"/>' for k in range(1, 7))
    return f"""<mujoco model="kuka361">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{timestep_s!r}" gravity="0 0 {-p.gravity_m_s2!r}" integrator="implicitfast"/>
  <default><geom contype="0" conaffinity="0"/></default>
  <visual><global offwidth="1280" offheight="960"/></visual>
  <worldbody>
    <light pos="1 -1 3" dir="-0.3 0.3 -1"/>
    <geom name="floor" type="plane" size="2 2 0.01" rgba="0.85 0.85 0.85 1"/>
    <geom name="base" type="cylinder" fromto="0 0 0 0 0 0.35" size="0.25" rgba="0.3 0.3 0.3 1"/>
    {stand}
    <body name="plate_body" pos="{_f(c)}" euler="{math.radians(tilt)!r} 0 0">
      <geom name="plate" type="box" pos="0 0 {-th / 2!r}" size="{hx!r} {hy!r} {th / 2!r}" contype="0"
            conaffinity="1" condim="1" solref="{solref}" solimp="0.99 0.999 0.001" rgba="0.55 0.57 0.6 1"/>
      <geom name="plate_base" type="box" pos="0 0 {-th - base_h / 2!r}" size="{hx + 0.05!r} {hy + 0.05!r} {base_h / 2!r}"
            rgba="0.35 0.37 0.4 1"/>
    </body>
    {inner}
  </worldbody>
  <actuator>
    {actuators}
  </actuator>
  <sensor>
    <force name="wrist_force" site="wrist_c"/>
    <torque name="wrist_torque" site="wrist_c"/>
  </sensor>
</mujoco>"""


def build_model(params: KukaParams | None = None, *, plate_tilt_deg: float | None = None,
                timestep_s: float = TIMESTEP_S):
    """The compiled ``mujoco.MjModel`` of :func:`mjcf`."""
    import mujoco

    return mujoco.MjModel.from_xml_string(mjcf(params, plate_tilt_deg=plate_tilt_deg, timestep_s=timestep_s))
