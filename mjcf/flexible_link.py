"""A segmented, FE-tuned flexible link any system can put in its MjSpec.

The flexible span is modelled with the rigid finite element method: it is cut
into ``N`` equal primary elements of length ``h = l / N`` and a rotational
spring-damper hinge sits at the *midpoint* of every element.  The rigid bodies
between hinges are therefore a half segment at the clamp (rigidly attached to
the clamp), ``N - 1`` full segments and a half segment at the free end, which
carries the tip load::

    clamp |--h/2--o----h----o----h----o-- ... --o--h/2--| tip
          seg 0   1         2         3         N

Hinges sit at the element midpoints, not the segment roots, for a
second-order static deflection error (why:
docs/components.md (mjcf/flexible_link.py, "Hinges at the element midpoints")).

What is generic here (and used by the boom, :mod:`systems.boom.model_link`, and the cart
arm, :mod:`systems.cart_arm.model`):

* :class:`SegmentLayout`, :class:`HingeParams` - geometry and hinge data;
* :class:`LinkNames` - every MuJoCo name of a link from a ``prefix``;
* :class:`LinkPlane` - the bending plane: hinge axis and in-plane transverse
  direction in the link frame (the boom bends in x-z about -y, the cart arm
  in the horizontal x-y plane about +z);
* :class:`BoxTubeSection` / :class:`StripSection` - visual size and segment
  inertia of the cross-section;
* :func:`add_link_chain` - the bodies, hinges, tip load, sites and tendons;
* :func:`tune_link_hinges` - the hinge tuning to the FE beam (:mod:`fem`).

Tuning (:func:`tune_link_hinges`, any length, section, tip load and segment
count): (1) targets from the FE beam of :mod:`fem` (frequencies, static tip
deflection under a uniform in-plane load, Rayleigh pair); (2) physical
segment masses, the chain's inertia read with ``mj_fullM``; (3) a smooth
Chebyshev stiffness profile solved to match the targets; (4) a modal armature
on each chain mode above the explicit-spring stability limit ω_j·Δt ≤
``stability_number``; (5) the Rayleigh damping reproduced in hinge
coordinates.  The procedure in full:
docs/components.md (mjcf/flexible_link.py, "Tuning procedure").
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import mujoco
import numpy as np

from fem.constants import GRAVITY_M_S2
import scipy.linalg

import fem
from mjcf.analysis import dof_indices, mass_matrix
from mjcf.solve_cache import least_squares_cached

DEFAULT_FE_ELEMENTS = 40
DEFAULT_STABILITY_NUMBER = 1.5

# Geoms are visual only: the models have no contacts.
_VISUAL = dict(contype=0, conaffinity=0, group=1, mass=0.0)

INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
    "discrete": mujoco.mjtIntegrator.mjINT_DISCRETE,
}


def configure_options(
    spec: mujoco.MjSpec,
    *,
    timestep_s: float,
    integrator: str,
    gravity_m_s2: float,
    gravity_direction: tuple[float, float, float] = (0.0, 0.0, -1.0),
) -> None:
    """Time step, integrator and gravity (``gravity_m_s2`` along the unit
    ``gravity_direction``, default world -z); contacts off (no model here has any)."""
    if not timestep_s > 0.0:
        raise ValueError(f"timestep_s must be > 0, got {timestep_s!r}")
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator must be one of {sorted(INTEGRATORS)}, got {integrator!r}")
    spec.option.timestep = float(timestep_s)
    spec.option.integrator = INTEGRATORS[integrator]
    spec.option.gravity = [float(gravity_m_s2) * float(d) if d else 0.0 for d in gravity_direction]
    spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)


# --------------------------------------------------------------------------
# Plane, names, sections


@dataclass(frozen=True)
class LinkPlane:
    """The bending plane of a link, in the link (clamp) frame.

    The link frame's x runs along the undeformed beam.  Every hinge turns
    about ``axis``; a positive hinge angle turns x toward the in-plane
    ``transverse`` direction, which must be a unit vector along a link-frame
    axis (y or z, either sign) orthogonal to ``axis``.

    Attributes
    ----------
    axis : (float, float, float)
        Hinge axis in the link frame (unit vector).
    transverse : (float, float, float)
        In-plane transverse direction, ``axis × x`` (unit vector).
    """

    axis: tuple[float, float, float]
    transverse: tuple[float, float, float]

    def __post_init__(self) -> None:
        a = np.asarray(self.axis, dtype=float)
        t = np.asarray(self.transverse, dtype=float)
        if a.shape != (3,) or t.shape != (3,) or not np.isclose(np.linalg.norm(a), 1.0):
            raise ValueError(f"axis must be a unit 3-vector, got {self.axis!r}")
        if np.count_nonzero(t) != 1 or abs(t.sum()) != 1.0 or t[0] != 0.0:
            raise ValueError(f"transverse must be ±y or ±z, got {self.transverse!r}")
        if not np.allclose(np.cross(a, [1.0, 0.0, 0.0]), t):
            raise ValueError(f"transverse {self.transverse!r} must equal axis × x for axis {self.axis!r}")

    @property
    def transverse_index(self) -> int:
        """Index (1 = y, 2 = z) of the link-frame axis along ``transverse``."""
        return int(np.flatnonzero(self.transverse)[0])

    @property
    def transverse_sign(self) -> float:
        return float(self.transverse[self.transverse_index])

    def quat(self, angle_rad: float) -> list[float]:
        """Quaternion (w, x, y, z) of a rotation by ``angle_rad`` about ``axis``."""
        s = math.sin(0.5 * angle_rad)
        return [math.cos(0.5 * angle_rad)] + [s * float(v) if v else 0.0 for v in self.axis]

    def gravity_direction(self) -> tuple[float, float, float]:
        """Unit vector -transverse: a uniform load that bends the link to negative angles."""
        return tuple(-float(v) if v else 0.0 for v in self.transverse)  # type: ignore[return-value]


#: The boom: world x-z plane, hinges about -y (positive angles lift).
XZ_PLANE = LinkPlane((0.0, -1.0, 0.0), (0.0, 0.0, 1.0))
#: A horizontal arm: x-y plane, hinges about +z (counter-clockwise seen from above).
XY_PLANE = LinkPlane((0.0, 0.0, 1.0), (0.0, 1.0, 0.0))


@dataclass(frozen=True)
class LinkNames:
    """Every MuJoCo name of one flexible link, from a ``prefix``.

    Bodies ``{prefix}_seg_0..N``, hinges ``{prefix}_hinge_1..N``, segment-centre
    sites ``{prefix}_seg_i_mid``, tendons ``{prefix}_damping_t`` and
    ``{prefix}_armature_t``, the tip body and tip site, and the surface sites
    ``{sensor_prefix}_1..`` (IMUs, strain gauges).

    Attributes
    ----------
    prefix : str
    tip_body, tip_site, sensor_prefix : str or None
        Overrides; defaults ``{prefix}_tip_load``, ``{prefix}_tip``,
        ``{prefix}_sensor``.
    """

    prefix: str
    tip_body: str | None = None
    tip_site: str | None = None
    sensor_prefix: str | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.prefix, str) and self.prefix and self.prefix.isidentifier()):
            raise ValueError(f"prefix must be a non-empty identifier, got {self.prefix!r}")

    def segment(self, index: int) -> str:
        return f"{self.prefix}_seg_{index}"

    def hinge(self, index: int) -> str:
        return f"{self.prefix}_hinge_{index}"

    def hinges(self, segments: int) -> list[str]:
        """Hinge names 1..N, clamp to tip."""
        return [self.hinge(i) for i in range(1, segments + 1)]

    def sensor_site(self, index: int) -> str:
        return f"{self.sensor_prefix or self.prefix + '_sensor'}_{index}"

    @property
    def tip_body_name(self) -> str:
        return self.tip_body or f"{self.prefix}_tip_load"

    @property
    def tip_site_name(self) -> str:
        return self.tip_site or f"{self.prefix}_tip"

    def damping_tendon(self, index: int) -> str:
        return f"{self.prefix}_damping_{index}"

    def armature_tendon(self, index: int) -> str:
        return f"{self.prefix}_armature_{index}"


class LinkSection(Protocol):
    """What the chain needs of a cross-section."""

    def half_extent_m(self, plane: LinkPlane) -> tuple[float, float]:
        """Half sizes of the visual box along link-frame y and z (m)."""

    def segment_inertia(self, mass_kg: float, length_m: float, plane: LinkPlane) -> list[float]:
        """Principal inertia (x along the beam, then y, z) of a segment (kg m²)."""


@dataclass(frozen=True)
class BoxTubeSection:
    """Square hollow section of side ``outer_m`` (the boom; params.BeamSection).

    Segment inertia: the slender-rod m ℓ²/12 on both transverse axes plus half
    the torsional term ``2 m I/A`` (kept as the boom has always had it).
    """

    outer_m: float
    second_moment_m4: float
    area_m2: float

    @classmethod
    def from_beam_section(cls, section) -> "BoxTubeSection":
        """From a :class:`params.BeamSection` (or anything with the same attributes)."""
        return cls(float(section.outer_m), float(section.second_moment_m4), float(section.area_m2))

    def half_extent_m(self, plane: LinkPlane) -> tuple[float, float]:
        half = 0.5 * self.outer_m
        return half, half

    def segment_inertia(self, mass_kg: float, length_m: float, plane: LinkPlane) -> list[float]:
        radius_of_gyration_sq = self.second_moment_m4 / self.area_m2
        bend = mass_kg * length_m * length_m / 12.0
        torsion = 2.0 * mass_kg * radius_of_gyration_sq
        return [torsion, bend + 0.5 * torsion, bend + 0.5 * torsion]


@dataclass(frozen=True)
class StripSection:
    """Thin rectangular strip bending about its weak axis (the cart arm).

    The strip's thickness lies in the bending plane (along the plane's
    transverse direction), its width across it.  Segment inertia: about the
    bending axis the Euler-Bernoulli m ℓ²/12 (the cross-section's own rotary
    inertia m t²/12 left out, as in :mod:`fem`); the other two axes are
    physical (they carry no joint).

    Attributes
    ----------
    width_m : float
        b (m), across the bending plane.
    thickness_m : float
        t = 2h (m), in the bending plane.
    """

    width_m: float
    thickness_m: float

    def __post_init__(self) -> None:
        if not self.width_m > 0.0:
            raise ValueError(f"width_m must be > 0, got {self.width_m!r}")
        if not self.thickness_m > 0.0:
            raise ValueError(f"thickness_m must be > 0, got {self.thickness_m!r}")

    def half_extent_m(self, plane: LinkPlane) -> tuple[float, float]:
        thin, wide = 0.5 * self.thickness_m, 0.5 * self.width_m
        return (thin, wide) if plane.transverse_index == 1 else (wide, thin)

    def segment_inertia(self, mass_kg: float, length_m: float, plane: LinkPlane) -> list[float]:
        b2, t2, l2 = self.width_m**2, self.thickness_m**2, length_m**2
        torsion = mass_kg * (b2 + t2) / 12.0
        bend = mass_kg * l2 / 12.0
        across = mass_kg * (l2 + b2) / 12.0
        # Axis order x, y, z: the bending axis gets the Euler-Bernoulli m l^2/12.
        return [torsion, across, bend] if plane.transverse_index == 1 else [torsion, bend, across]


# --------------------------------------------------------------------------
# Layout and hinge parameters


@dataclass(frozen=True)
class SegmentLayout:
    """Where the hinges and rigid segments of an N-hinge link sit.

    Attributes
    ----------
    flexible_length_m : float
        Length l of the flexible span, clamp to free end (m).
    segments : int
        Number of hinges N (= number of moving rigid segments).
    """

    flexible_length_m: float
    segments: int

    def __post_init__(self) -> None:
        if not self.flexible_length_m > 0.0:
            raise ValueError(f"flexible_length_m must be > 0, got {self.flexible_length_m!r}")
        if not (isinstance(self.segments, (int, np.integer)) and 1 <= self.segments <= 200):
            raise ValueError(f"segments must be an integer in [1, 200], got {self.segments!r}")

    @property
    def h(self) -> float:
        """Primary element length l/N (m)."""
        return self.flexible_length_m / self.segments

    @property
    def hinge_positions_m(self) -> np.ndarray:
        """Hinge locations from the clamp, shape (N,) (m): (i - 1/2) h."""
        return (np.arange(self.segments) + 0.5) * self.h

    @property
    def segment_lengths_m(self) -> np.ndarray:
        """Rigid-segment lengths, shape (N+1,), segment 0 at the clamp (m)."""
        lengths = np.full(self.segments + 1, self.h)
        lengths[0] = lengths[-1] = 0.5 * self.h
        return lengths

    @property
    def segment_starts_m(self) -> np.ndarray:
        """Start of every rigid segment from the clamp, shape (N+1,) (m)."""
        return np.concatenate(([0.0], self.hinge_positions_m))

    def locate(self, s_m: float) -> tuple[int, float]:
        """Segment index holding the point at arc length ``s_m`` and the offset in it."""
        if not -1e-12 <= s_m <= self.flexible_length_m + 1e-12:
            raise ValueError(f"s_m={s_m!r} is outside the flexible span [0, {self.flexible_length_m}]")
        starts = self.segment_starts_m
        index = int(np.searchsorted(starts, s_m, side="right") - 1)
        index = min(max(index, 0), self.segments)
        return index, float(s_m - starts[index])

    def curvature_weights(self, s_m: float) -> np.ndarray:
        """Weights w (N,) with κ(s) ≈ Σ w_i θ_i / h for hinge angles θ_i (1/m per rad).

        The curvature of a rigid-FE chain is concentrated at its hinges: hinge
        i stands for the element [(i-1)h, ih] and its angle θ_i is the
        element's integrated curvature, κ ≈ θ_i/h at the hinge position
        (i - 1/2)h.  Between hinges κ is interpolated linearly; between the
        clamp and the first hinge it is extrapolated linearly from hinges 1
        and 2; beyond the last hinge it falls linearly to zero at the free
        end (a free end carries no moment).  Returns weights with
        ``κ(s) = w @ θ`` (1/m).
        """
        if not -1e-12 <= s_m <= self.flexible_length_m + 1e-12:
            raise ValueError(f"s_m={s_m!r} is outside the flexible span [0, {self.flexible_length_m}]")
        n, h = self.segments, self.h
        w = np.zeros(n)
        x = self.hinge_positions_m
        if n == 1:
            w[0] = 1.0 / h
            return w
        if s_m <= x[0]:  # extrapolate the first two hinges to the clamp
            a = (s_m - x[0]) / h
            w[0], w[1] = (1.0 - a) / h, a / h
        elif s_m >= x[-1]:  # linear decay to zero moment at the free end
            a = (self.flexible_length_m - s_m) / (self.flexible_length_m - x[-1])
            w[-1] = a / h
        else:
            i = int(np.searchsorted(x, s_m, side="right") - 1)
            i = min(i, n - 2)
            a = (s_m - x[i]) / h
            w[i], w[i + 1] = (1.0 - a) / h, a / h
        return w


@dataclass(frozen=True)
class HingeParams:
    """Spring, damper and inertia parameters of the N link hinges.

    All matrices are in hinge coordinates (the N hinge angles, clamp to tip).

    Attributes
    ----------
    stiffness_n_m_rad : tuple of float
        Hinge stiffness k_i, length N (N m/rad).
    damping_n_m_s_rad : tuple of float
        Diagonal hinge damping d_i, length N (N m s/rad): the stiffness-
        proportional part β k_i of Rayleigh damping.
    coupled_damping_n_m_s_rad : tuple of tuple of float
        Symmetric positive semi-definite N×N damping that couples hinges (the
        mass-proportional part α M of Rayleigh damping) (N m s/rad).  Built
        from fixed tendons, one per eigenvector.  Empty = none.
    modal_armature : tuple of (tuple of float, float)
        Inertia added along fixed hinge combinations, ``(c, a)`` adds
        ``a c cᵀ`` to the joint-space inertia (kg m²).  With ``c = M φ_j`` for
        a mass-normalised mode φ_j this slows mode j by 1/sqrt(1 + a) and
        leaves every other mode untouched (they are M-orthogonal to φ_j): it
        brings the highest chain modes under the explicit-spring stability
        limit without changing the modes the tuning matched.
    """

    stiffness_n_m_rad: tuple[float, ...]
    damping_n_m_s_rad: tuple[float, ...]
    coupled_damping_n_m_s_rad: tuple[tuple[float, ...], ...] = ()
    modal_armature: tuple[tuple[tuple[float, ...], float], ...] = ()

    def __post_init__(self) -> None:
        n = len(self.stiffness_n_m_rad)
        if len(self.damping_n_m_s_rad) != n:
            raise ValueError("stiffness and damping must have one entry per hinge")
        if not all(k > 0.0 for k in self.stiffness_n_m_rad):
            raise ValueError(f"hinge stiffness must be > 0, got {self.stiffness_n_m_rad!r}")
        if not all(d >= 0.0 for d in self.damping_n_m_s_rad):
            raise ValueError(f"hinge damping must be >= 0, got {self.damping_n_m_s_rad!r}")
        if self.coupled_damping_n_m_s_rad:
            c = np.asarray(self.coupled_damping_n_m_s_rad, dtype=float)
            if c.shape != (n, n) or not np.allclose(c, c.T, rtol=1e-9, atol=1e-12):
                raise ValueError(f"coupled damping must be a symmetric {n}x{n} matrix")
        for coef, a in self.modal_armature:
            if len(coef) != n or not a >= 0.0:
                raise ValueError(f"modal armature needs {n} coefficients and a >= 0, got a={a!r}")

    @property
    def segments(self) -> int:
        return len(self.stiffness_n_m_rad)

    @classmethod
    def rigid_fe(cls, layout: SegmentLayout, bending_stiffness_n_m2: float) -> "HingeParams":
        """Untuned rigid-finite-element hinges k = EI/h, no damping."""
        k = bending_stiffness_n_m2 / layout.h
        return cls(tuple([k] * layout.segments), tuple([0.0] * layout.segments))

    def damping_matrix(self) -> np.ndarray:
        """Total hinge damping matrix, diagonal + coupled, (N, N) (N m s/rad)."""
        d = np.diag(self.damping_n_m_s_rad)
        if self.coupled_damping_n_m_s_rad:
            d = d + np.asarray(self.coupled_damping_n_m_s_rad)
        return d

    def armature_matrix(self) -> np.ndarray:
        """Added joint-space inertia Σ a c cᵀ, (N, N) (kg m²)."""
        out = np.zeros((self.segments, self.segments))
        for coef, a in self.modal_armature:
            c = np.asarray(coef)
            out += a * np.outer(c, c)
        return out


# --------------------------------------------------------------------------
# The MjSpec chain


def add_hinge_tendons(spec: mujoco.MjSpec, hinges: HingeParams, names: LinkNames) -> None:
    """Fixed tendons that realise the coupled damping and the modal armature."""
    joints = names.hinges(hinges.segments)
    if hinges.coupled_damping_n_m_s_rad:
        lam, vec = np.linalg.eigh(np.asarray(hinges.coupled_damping_n_m_s_rad))
        for t in range(len(lam)):
            if lam[t] <= 1e-12 * max(lam.max(), 1e-300):
                continue
            tendon = spec.add_tendon(name=names.damping_tendon(t + 1))
            tendon.damping = [float(lam[t]), 0.0, 0.0]
            for name, coef in zip(joints, vec[:, t]):
                tendon.wrap_joint(name, float(coef))
    for t, (coef, a) in enumerate(hinges.modal_armature):
        tendon = spec.add_tendon(name=names.armature_tendon(t + 1))
        tendon.armature = float(a)
        for name, c in zip(joints, coef):
            tendon.wrap_joint(name, float(c))


def add_link_chain(
    spec: mujoco.MjSpec,
    clamp: mujoco.MjsBody,
    *,
    names: LinkNames,
    plane: LinkPlane,
    layout: SegmentLayout,
    section: LinkSection,
    mass_per_length_kg_m: float,
    tip_mass_kg: float,
    tip_inertia_kg_m2: float,
    tip_side_m: float,
    hinges: HingeParams,
    sensor_arc_positions_m: tuple[float, ...] = (),
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0),
    rgba: tuple[float, float, float, float] = (0.55, 0.6, 0.68, 1.0),
) -> list[mujoco.MjsBody]:
    """Add segment 0..N, the hinges, the tip load, the sites and tendons to ``clamp``.

    ``clamp`` is the body that holds the clamped section; ``origin`` is the
    section's position in its frame, whose x runs along the beam axis and the
    ``plane``'s transverse direction in the bending plane.  Adds bodies
    ``names.segment(0..N)``, hinges ``names.hinge(1..N)`` (about
    ``plane.axis``), body ``names.tip_body_name`` (the tip load, at the free
    end; children such as a further link may be attached to it), sites
    ``names.tip_site_name`` (free end, on the axis), ``names.sensor_site(k)``
    (on the surface at +transverse, at the given arc positions) and
    ``{segment}_mid`` (segment centres).  Returns the segment bodies.
    """
    if len(hinges.stiffness_n_m_rad) != layout.segments:
        raise ValueError(
            f"{len(hinges.stiffness_n_m_rad)} hinge stiffness values for {layout.segments} segments"
        )
    rho_lin = float(mass_per_length_kg_m)
    half_y, half_z = section.half_extent_m(plane)
    surface = half_y if plane.transverse_index == 1 else half_z
    lengths = layout.segment_lengths_m
    parent = clamp
    bodies = []
    for i, length in enumerate(lengths):
        pos = [float(v) for v in origin] if i == 0 else [float(lengths[i - 1]), 0.0, 0.0]
        body = parent.add_body(name=names.segment(i), pos=pos)
        mass = rho_lin * float(length)
        body.mass = mass
        body.ipos = [0.5 * float(length), 0.0, 0.0]
        body.iquat = [1.0, 0.0, 0.0, 0.0]
        body.inertia = section.segment_inertia(mass, float(length), plane)
        body.explicitinertial = True
        if i > 0:
            joint = body.add_joint(
                name=names.hinge(i),
                type=mujoco.mjtJoint.mjJNT_HINGE,
                axis=list(plane.axis),
            )
            joint.stiffness = [float(hinges.stiffness_n_m_rad[i - 1]), 0.0, 0.0]
            joint.damping = [float(hinges.damping_n_m_s_rad[i - 1]), 0.0, 0.0]
        body.add_geom(
            name=f"{names.segment(i)}_geom",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.5 * float(length), half_y, half_z],
            pos=[0.5 * float(length), 0.0, 0.0],
            rgba=list(rgba),
            **_VISUAL,
        )
        body.add_site(name=f"{names.segment(i)}_mid", pos=[0.5 * float(length), 0.0, 0.0])
        bodies.append(body)
        parent = body

    last = bodies[-1]
    load = last.add_body(name=names.tip_body_name, pos=[float(lengths[-1]), 0.0, 0.0])
    # MuJoCo needs a positive mass; 1 µg stands in for "no tip load".
    load.mass = max(float(tip_mass_kg), 1e-9)
    load.ipos = [0.0, 0.0, 0.0]
    load.iquat = [1.0, 0.0, 0.0, 0.0]
    i_t = max(float(tip_inertia_kg_m2), 1e-12)
    load.inertia = [i_t, i_t, i_t]
    load.explicitinertial = True
    side = 0.5 * max(float(tip_side_m), 0.02)
    load.add_geom(
        name=f"{names.tip_body_name}_geom",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[side, side, side],
        rgba=[0.85, 0.45, 0.1, 1.0],
        **_VISUAL,
    )
    load.add_site(name=names.tip_site_name, pos=[0.0, 0.0, 0.0])

    for k, s in enumerate(sensor_arc_positions_m, start=1):
        index, offset = layout.locate(float(s))
        pos = [offset, 0.0, 0.0]
        pos[plane.transverse_index] = surface if plane.transverse_sign > 0 else -surface
        bodies[index].add_site(name=names.sensor_site(k), pos=pos)
    add_hinge_tendons(spec, hinges, names)
    return bodies


def cantilever_spec(
    *,
    names: LinkNames,
    plane: LinkPlane,
    layout: SegmentLayout,
    section: LinkSection,
    mass_per_length_kg_m: float,
    tip_mass_kg: float,
    tip_inertia_kg_m2: float,
    hinges: HingeParams,
    timestep_s: float = 0.001,
    integrator: str = "implicitfast",
    gravity_m_s2: float = GRAVITY_M_S2,
    tip_side_m: float = 0.1,
) -> mujoco.MjSpec:
    """The textbook case: a clamped-free segmented beam loaded in its plane.

    The clamp is a fixed body ``clamp`` at the world origin (link frame =
    world frame); the beam points along +x and "gravity" ``gravity_m_s2``
    acts along -transverse of ``plane`` (real gravity for the boom, a virtual
    uniform load for a link whose gravity is out of plane).
    """
    spec = mujoco.MjSpec()
    spec.modelname = "cantilever"
    configure_options(
        spec,
        timestep_s=timestep_s,
        integrator=integrator,
        gravity_m_s2=gravity_m_s2,
        gravity_direction=plane.gravity_direction(),
    )
    clamp = spec.worldbody.add_body(name="clamp", pos=[0.0, 0.0, 0.0])
    add_link_chain(
        spec,
        clamp,
        names=names,
        plane=plane,
        layout=layout,
        section=section,
        mass_per_length_kg_m=mass_per_length_kg_m,
        tip_mass_kg=tip_mass_kg,
        tip_inertia_kg_m2=tip_inertia_kg_m2,
        tip_side_m=tip_side_m,
        hinges=hinges,
    )
    return spec


# --------------------------------------------------------------------------
# Tuning to the FE beam


@dataclass(frozen=True)
class FETargets:
    """What the chain must reproduce, from the FE beam.

    Attributes
    ----------
    frequencies_hz : ndarray, shape (n,)
        Clamped-free natural frequencies (Hz).
    static_tip_deflection_m : float
        Linear static tip deflection under the uniform transverse load ρ g
        (plus the tip weight) (m), negative = along the load.
    damping_ratios : ndarray, shape (n,)
        Modal damping ratios of the Rayleigh-damped FE beam (-).
    rayleigh : tuple of float
        (α (1/s), β (s)).
    elements : int
        FE mesh size used.
    """

    frequencies_hz: np.ndarray
    static_tip_deflection_m: float
    damping_ratios: np.ndarray
    rayleigh: tuple[float, float]
    elements: int


def fe_targets(
    beam: fem.BeamFE,
    *,
    n_modes: int = 3,
    elements: int = DEFAULT_FE_ELEMENTS,
    damping_ratios: tuple[float, float] = (0.01, 0.01),
    gravity_m_s2: float = GRAVITY_M_S2,
    rayleigh: tuple[float, float] | None = None,
) -> FETargets:
    """FE reference values for the tuning (step 1 of the tuning procedure).

    ``rayleigh`` = (α, β), when given, replaces the pair fitted to
    ``damping_ratios``.  The procedure: docs/components.md
    (mjcf/flexible_link.py, "Tuning procedure").
    """
    model = fem.assemble(beam, elements)
    modes = fem.modal_analysis(model, n_modes=max(n_modes, 2))
    if rayleigh is None:
        alpha, beta = fem.rayleigh_coefficients(
            modes.omega_rad_s[0], modes.omega_rad_s[1], damping_ratios[0], damping_ratios[1]
        )
    else:
        alpha, beta = (float(v) for v in rayleigh)
        if not (alpha >= 0.0 and beta >= 0.0):
            raise ValueError(f"rayleigh (alpha, beta) must both be >= 0, got {rayleigh!r}")
    zeta = fem.modal_damping_ratios(modes.omega_rad_s[:n_modes], alpha, beta)
    static = fem.static_deflection(model, 0.0, gravity_m_s2=gravity_m_s2)
    return FETargets(
        frequencies_hz=np.asarray(modes.frequencies_hz[:n_modes]),
        static_tip_deflection_m=float(static.tip_deflection_m),
        damping_ratios=np.asarray(zeta),
        rayleigh=(float(alpha), float(beta)),
        elements=int(elements),
    )


@dataclass(frozen=True)
class HingeTuning:
    """Result of :func:`tune_link_hinges`.

    Attributes
    ----------
    hinges : HingeParams
        Tuned stiffness, damping and modal armature.
    layout : SegmentLayout
    targets : FETargets
    frequencies_hz : ndarray, shape (N,)
        Linear frequencies of the tuned chain, all modes (Hz).
    static_tip_deflection_m : float
        Linear static tip deflection of the tuned chain (m).
    damping_ratios : ndarray, shape (N,)
        Modal damping ratios of the tuned chain (-).
    timestep_s : float
        Time step the stability limit refers to (s).
    stability_number : float
        max_j ω_j·Δt of the tuned chain.
    slowed_modes : int
        Number of modes that received a modal armature.
    """

    hinges: HingeParams
    layout: SegmentLayout
    targets: FETargets
    frequencies_hz: np.ndarray
    static_tip_deflection_m: float
    damping_ratios: np.ndarray
    timestep_s: float
    stability_number: float
    slowed_modes: int

    @property
    def frequency_errors(self) -> np.ndarray:
        """Relative chain-vs-FE errors of the matched modes (-)."""
        n = len(self.targets.frequencies_hz)
        return self.frequencies_hz[:n] / self.targets.frequencies_hz - 1.0

    @property
    def static_error(self) -> float:
        """Relative chain-vs-FE static tip deflection error (-)."""
        return self.static_tip_deflection_m / self.targets.static_tip_deflection_m - 1.0


@dataclass(frozen=True)
class ChainLinearization:
    """Linear data of the clamped chain that does not depend on the hinges.

    Attributes
    ----------
    mass : ndarray, shape (N, N)
        Joint-space inertia at the straight pose (kg m²).
    gravity : ndarray, shape (N,)
        Generalised force of the uniform load at the straight pose (N m).
    tip_jacobian_z : ndarray, shape (N,)
        d(tip transverse displacement)/d(hinge angles) at the straight pose
        (m/rad); the name is the boom's (its transverse is z).
    """

    mass: np.ndarray
    gravity: np.ndarray
    tip_jacobian_z: np.ndarray

    def static_tip_deflection(self, stiffness: np.ndarray) -> float:
        """Linear static tip deflection for hinge stiffness k (m)."""
        return float(self.tip_jacobian_z @ (-self.gravity / stiffness))


def linearize_link_chain(
    beam: fem.BeamFE,
    section: LinkSection,
    layout: SegmentLayout,
    *,
    names: LinkNames,
    plane: LinkPlane,
    gravity_m_s2: float = GRAVITY_M_S2,
) -> ChainLinearization:
    """Joint-space inertia, load and tip Jacobian of the clamped chain."""
    spec = cantilever_spec(
        names=names,
        plane=plane,
        layout=layout,
        section=section,
        mass_per_length_kg_m=beam.mass_per_length_kg_m,
        tip_mass_kg=beam.tip_mass_kg,
        tip_inertia_kg_m2=beam.tip_inertia_kg_m2,
        hinges=HingeParams.rigid_fe(layout, beam.bending_stiffness_n_m2),
        gravity_m_s2=gravity_m_s2,
    )
    model = spec.compile()
    data = mujoco.MjData(model)
    dofs = dof_indices(model, names.hinges(layout.segments))
    mass = mass_matrix(model, data)[np.ix_(dofs, dofs)]
    grav = data.qfrc_bias[dofs].copy()  # zero velocity: the uniform load only
    jacp = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, None, model.site(names.tip_site_name).id)
    row = jacp[plane.transverse_index, dofs].copy()
    jac = row if plane.transverse_sign > 0 else -row
    return ChainLinearization(mass, grav, jac)


def chain_modes(mass: np.ndarray, stiffness: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ω (rad/s, ascending) and mass-normalised shapes of K φ = ω² M φ."""
    lam, phi = scipy.linalg.eigh(np.diag(stiffness), mass)
    return np.sqrt(np.maximum(lam, 0.0)), phi


def tune_link_hinges(
    beam: fem.BeamFE,
    section: LinkSection,
    *,
    segments: int,
    names: LinkNames,
    plane: LinkPlane,
    timestep_s: float = 0.001,
    n_modes: int = 3,
    fe_elements: int = DEFAULT_FE_ELEMENTS,
    damping_ratios: tuple[float, float] = (0.01, 0.01),
    stability_number: float = DEFAULT_STABILITY_NUMBER,
    gravity_m_s2: float = GRAVITY_M_S2,
    rayleigh: tuple[float, float] | None = None,
) -> HingeTuning:
    """Tune N hinges to the FE beam (the procedure: docs/components.md, "Tuning procedure").

    Parameters
    ----------
    beam : fem.BeamFE
        The flexible span (length, EI, ρ, tip mass and tip inertia are used).
    section : LinkSection
        Cross-section (segment geometry and inertia).
    segments : int
        Number of hinges N.
    names, plane : LinkNames, LinkPlane
        Naming and bending plane of the chain the tuning builds internally.
    timestep_s : float
        Physics time step the stability limit refers to (s).
    n_modes : int
        Number of FE modes matched (plus the static deflection).
    fe_elements : int
        FE mesh of the reference.
    damping_ratios : (float, float)
        ζ_1, ζ_2 of the Rayleigh-damped FE beam.
    stability_number : float
        Largest allowed ω_j·Δt of the chain, in (0, 2).
    gravity_m_s2 : float
        Magnitude of the uniform in-plane load of the static target (m/s²);
        any value > 0 gives the same stiffness (the targets are linear).
    rayleigh : (float, float), optional
        (α (1/s), β (s)), both >= 0, used instead of the pair fitted to
        ``damping_ratios``.

    Raises
    ------
    ValueError
        For bad arguments, or if a matched mode itself lies above the
        stability limit (then no armature can help without spoiling it).
    """
    if not 0.0 < stability_number < 2.0:
        raise ValueError(f"stability_number must be in (0, 2), got {stability_number!r}")
    if not timestep_s > 0.0:
        raise ValueError(f"timestep_s must be > 0, got {timestep_s!r}")
    if not (isinstance(n_modes, int) and n_modes >= 1):
        raise ValueError(f"n_modes must be a positive integer, got {n_modes!r}")
    if not gravity_m_s2 > 0.0:
        raise ValueError(f"gravity_m_s2 (the static target's load) must be > 0, got {gravity_m_s2!r}")
    if len(damping_ratios) != 2 or not all(0.0 <= z < 1.0 for z in damping_ratios):
        raise ValueError(f"damping_ratios must be two values in [0, 1), got {damping_ratios!r}")
    layout = SegmentLayout(beam.length_m, segments)
    n = layout.segments
    targets = fe_targets(
        beam,
        n_modes=n_modes,
        elements=fe_elements,
        damping_ratios=damping_ratios,
        gravity_m_s2=gravity_m_s2,
        rayleigh=rayleigh,
    )
    lin = linearize_link_chain(beam, section, layout, names=names, plane=plane, gravity_m_s2=gravity_m_s2)
    xi = layout.hinge_positions_m / layout.flexible_length_m
    k_rfe = beam.bending_stiffness_n_m2 / layout.h
    matched = min(n_modes, n)
    n_coef = min(matched + 1, n)
    basis = np.polynomial.chebyshev.chebvander(2.0 * xi - 1.0, n_coef - 1)
    omega_target = 2.0 * np.pi * targets.frequencies_hz[:matched]

    def stiffness(c: np.ndarray) -> np.ndarray:
        return k_rfe * np.exp(basis @ c)

    def residual(c: np.ndarray) -> np.ndarray:
        k = stiffness(c)
        w, _ = chain_modes(lin.mass, k)
        r = np.log(w[:matched] / omega_target)
        return np.append(r, np.log(lin.static_tip_deflection(k) / targets.static_tip_deflection_m))

    # Bounded trust region: the profile stays within e^±3 of EI/h, which keeps
    # every eigenproblem of the search well posed.
    # Remembered on disk (mjcf.solve_cache): scipy.optimize's import is a quarter of a run's start-up.
    coef = least_squares_cached(
        residual, np.zeros(n_coef), bounds=(-3.0, 3.0), xtol=1e-15, ftol=1e-15, gtol=1e-15,
        key=(k_rfe, basis, lin.mass, lin.gravity, lin.tip_jacobian_z, omega_target,
             float(targets.static_tip_deflection_m), matched),
    )
    k = stiffness(coef)
    w, phi = chain_modes(lin.mass, k)

    omega_limit = stability_number / timestep_s
    if w[matched - 1] > omega_limit:
        raise ValueError(
            f"matched mode {matched} ({w[matched - 1] / (2 * np.pi):.1f} Hz) lies above the stability "
            f"limit of timestep_s={timestep_s}; use a smaller time step"
        )
    armature = []
    for j in range(matched, n):
        if w[j] > omega_limit:
            coef = lin.mass @ phi[:, j]
            armature.append((tuple(float(v) for v in coef), float((w[j] / omega_limit) ** 2 - 1.0)))
    hinges_mass = lin.mass + sum((a * np.outer(c, c) for c, a in armature), np.zeros((n, n)))
    w_final, phi_final = chain_modes(hinges_mass, k)

    alpha, beta = targets.rayleigh
    coupled = alpha * hinges_mass
    coupled = 0.5 * (coupled + coupled.T)
    hinges = HingeParams(
        stiffness_n_m_rad=tuple(float(v) for v in k),
        damping_n_m_s_rad=tuple(float(beta * v) for v in k),
        coupled_damping_n_m_s_rad=tuple(tuple(float(v) for v in row) for row in coupled),
        modal_armature=tuple(armature),
    )
    damping = hinges.damping_matrix()
    zeta = np.einsum("ij,ik,kj->j", phi_final, damping, phi_final) / (2.0 * w_final)
    return HingeTuning(
        hinges=hinges,
        layout=layout,
        targets=targets,
        frequencies_hz=w_final / (2.0 * np.pi),
        static_tip_deflection_m=lin.static_tip_deflection(k),
        damping_ratios=zeta,
        timestep_s=float(timestep_s),
        stability_number=float(w_final[-1] * timestep_s),
        slowed_modes=len(armature),
    )
