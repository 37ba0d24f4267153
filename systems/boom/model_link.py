"""The segmented flexible boom: the boom's names and plane on the generic link.

The rigid-finite-element chain, its layout and hinge parameters are generic
(:mod:`mjcf.flexible_link`, where the discretisation is described); this
module fixes the boom's conventions - names with prefix ``boom``
(``boom_seg_i``, ``boom_hinge_i``, tendons ``boom_damping_*`` /
``boom_armature_*``), the tip body ``tip_load`` with site ``tip``, IMU sites
``imu_k`` - and its bending plane: the world x-z plane, every hinge about -y
so that positive angles raise the boom.  The public names below are kept for
the rest of the project.
"""

from __future__ import annotations

import math

import mujoco

from mjcf.flexible_link import (
    _VISUAL,
    INTEGRATORS,
    XZ_PLANE,
    BoxTubeSection,
    HingeParams,
    LinkNames,
    SegmentLayout,
    add_link_chain,
    configure_options,
)
from mjcf.flexible_link import add_hinge_tendons as _add_hinge_tendons
from mjcf.flexible_link import cantilever_spec as _link_cantilever_spec
from systems.boom.params import BeamSection
from fem.constants import GRAVITY_M_S2

__all__ = [
    "BOOM_NAMES",
    "INTEGRATORS",
    "PLANE_AXIS",
    "HingeParams",
    "SegmentLayout",
    "_VISUAL",
    "add_boom_chain",
    "add_hinge_tendons",
    "cantilever_spec",
    "configure_options",
    "hinge_joint_name",
    "imu_name",
    "plane_quat",
    "segment_body_name",
]

#: Rotation axis of every in-plane joint.  The model moves in the world x-z
#: plane; rotating about -y turns +x toward +z, so positive angles raise the boom.
PLANE_AXIS = XZ_PLANE.axis

#: The boom's names on the generic link.
BOOM_NAMES = LinkNames("boom", tip_body="tip_load", tip_site="tip", sensor_prefix="imu")


def plane_quat(angle_rad: float) -> list[float]:
    """Quaternion (w, x, y, z) of an in-plane rotation by ``angle_rad`` about -y."""
    return [math.cos(0.5 * angle_rad), 0.0, -math.sin(0.5 * angle_rad), 0.0]


def segment_body_name(index: int) -> str:
    return BOOM_NAMES.segment(index)


def hinge_joint_name(index: int) -> str:
    return BOOM_NAMES.hinge(index)


def imu_name(index: int) -> str:
    return BOOM_NAMES.sensor_site(index)


def add_hinge_tendons(spec: mujoco.MjSpec, hinges: HingeParams) -> None:
    """Fixed tendons that realise the coupled damping and the modal armature."""
    _add_hinge_tendons(spec, hinges, BOOM_NAMES)


def add_boom_chain(
    spec: mujoco.MjSpec,
    clamp: mujoco.MjsBody,
    *,
    layout: SegmentLayout,
    section: BeamSection,
    mass_per_length_kg_m: float,
    tip_mass_kg: float,
    tip_inertia_kg_m2: float,
    tip_side_m: float,
    hinges: HingeParams,
    imu_arc_positions_m: tuple[float, ...] = (),
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> None:
    """Add segment 0..N, the hinges, the tip load and the boom sites to ``clamp``.

    ``clamp`` is the body that holds the clamped section; ``origin`` is the
    section's position in its frame, whose x runs along the beam axis and z in
    the plane, transverse ("up" for a horizontal boom).  Adds bodies ``boom_seg_0..N``, hinges
    ``boom_hinge_1..N``, body ``tip_load``, sites ``tip`` (free end, on the
    axis), ``imu_1..`` and ``boom_seg_i_mid`` (segment centres).
    """
    add_link_chain(
        spec,
        clamp,
        names=BOOM_NAMES,
        plane=XZ_PLANE,
        layout=layout,
        section=BoxTubeSection.from_beam_section(section),
        mass_per_length_kg_m=mass_per_length_kg_m,
        tip_mass_kg=tip_mass_kg,
        tip_inertia_kg_m2=tip_inertia_kg_m2,
        tip_side_m=tip_side_m,
        hinges=hinges,
        sensor_arc_positions_m=imu_arc_positions_m,
        origin=origin,
    )


def cantilever_spec(
    *,
    layout: SegmentLayout,
    section: BeamSection,
    mass_per_length_kg_m: float,
    tip_mass_kg: float,
    tip_inertia_kg_m2: float,
    hinges: HingeParams,
    timestep_s: float = 0.001,
    integrator: str = "implicitfast",
    gravity_m_s2: float = GRAVITY_M_S2,
    tip_side_m: float = 0.1,
) -> mujoco.MjSpec:
    """The textbook case: a horizontal clamped-free segmented beam.

    The clamp is a fixed body ``clamp`` at the world origin; the beam points
    along +x, gravity along -z.
    """
    return _link_cantilever_spec(
        names=BOOM_NAMES,
        plane=XZ_PLANE,
        layout=layout,
        section=BoxTubeSection.from_beam_section(section),
        mass_per_length_kg_m=mass_per_length_kg_m,
        tip_mass_kg=tip_mass_kg,
        tip_inertia_kg_m2=tip_inertia_kg_m2,
        hinges=hinges,
        timestep_s=timestep_s,
        integrator=integrator,
        gravity_m_s2=gravity_m_s2,
        tip_side_m=tip_side_m,
    )
