"""The segmented flexible link pinned at both ends: a connecting rod between two moving pins.

:mod:`mjcf.flexible_link` builds and tunes a clamped-free chain.  A coupler
(a slider-crank's connecting rod) is instead pinned at both ends: its root
segment hangs on a hinge at pin A (the rod's rigid rotation) and its far
end is held on pin B by a ``connect`` equality (:mod:`mjcf.closed_chain`).
The chain itself is :func:`mjcf.flexible_link.add_link_chain`'s (hinges at
the element midpoints, half segments at both ends); what is new here is the
tuning reference and the boundary conditions:

* the reference is :mod:`fem.timoshenko` (pinned-pinned Timoshenko beam,
  shear and rotary inertia): its first ``n_modes`` frequencies and its
  quasi-static midspan deflection under a uniform transverse acceleration;
* the chain's linear model is constrained: coordinates ``[pin, hinges]``
  with the far end's transverse displacement held at zero (``J q = 0``);
  its modes are those of ``(Zᵀ K Z, Zᵀ M Z)`` on the constraint's null
  space, written in the hinge angles (``Z = [cᵀ; I]``, the pin angle
  ``c · θ_h`` follows from the hinges);
* the damping is modal, ``D = M_c Φ diag(2 ζ_j ω_j) Φᵀ M_c`` in hinge
  coordinates, for any per-mode ζ_j (a Rayleigh pair is one special case),
  realised by the fixed tendons of :func:`mjcf.flexible_link.add_hinge_tendons`.
  It acts on the hinge angles only, so the rod's rigid motion is undamped.

The stiffness profile is :func:`mjcf.flexible_link.tune_link_hinges`'s
smooth Chebyshev profile (log of the rigid-FE EI/h), here with even terms
only (symmetric about midspan), solved to match the frequencies and the
static deflection.  No modal armature: the time step
must keep every chain mode below ω Δt = ``stability_number`` (checked).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np
import scipy.linalg

from fem import timoshenko
from mjcf.analysis import dof_indices, mass_matrix
from mjcf.flexible_link import (
    DEFAULT_STABILITY_NUMBER,
    HingeParams,
    LinkNames,
    LinkPlane,
    SegmentLayout,
    add_link_chain,
    configure_options,
)

__all__ = [
    "PinnedLinearization",
    "PinnedTargets",
    "PinnedTuning",
    "RodSection",
    "linearize_pinned_chain",
    "pin_joint_name",
    "pinned_spec",
    "pinned_targets",
    "tune_pinned_hinges",
]


@dataclass(frozen=True)
class RodSection:
    """Solid circular section of diameter ``diameter_m`` (a connecting rod).

    Segment inertia about both transverse axes: ``m ℓ²/12`` plus the
    cross-section's own rotary inertia ``m d²/16`` (= ρI ℓ, Timoshenko's
    rotary inertia); about the axis ``m d²/8``.
    """

    diameter_m: float

    def __post_init__(self) -> None:
        if not (isinstance(self.diameter_m, (int, float)) and math.isfinite(self.diameter_m) and self.diameter_m > 0):
            raise ValueError(f"diameter_m must be > 0, got {self.diameter_m!r}")

    def half_extent_m(self, plane: LinkPlane) -> tuple[float, float]:
        half = 0.5 * self.diameter_m
        return half, half

    def segment_inertia(self, mass_kg: float, length_m: float, plane: LinkPlane) -> list[float]:
        d2 = self.diameter_m**2
        bend = mass_kg * length_m**2 / 12.0 + mass_kg * d2 / 16.0
        return [mass_kg * d2 / 8.0, bend, bend]


def pin_joint_name(names: LinkNames) -> str:
    """The hinge at pin A of a pinned link: ``{prefix}_pin_a``."""
    return f"{names.prefix}_pin_a"


def pinned_spec(
    *,
    names: LinkNames,
    plane: LinkPlane,
    layout: SegmentLayout,
    section,
    mass_per_length_kg_m: float,
    hinges: HingeParams,
    timestep_s: float,
    uniform_accel_m_s2: float = 0.0,
) -> mujoco.MjSpec:
    """A pinned-pinned link alone: pin A a world hinge at the origin, pin B on the x axis (not closed here).

    ``uniform_accel_m_s2`` is a uniform load along -transverse (as gravity),
    for the static target.  The far end's constraint is applied by
    :func:`linearize_pinned_chain` through the tip site's Jacobian.
    """
    spec = mujoco.MjSpec()
    spec.modelname = "pinned_link"
    configure_options(spec, timestep_s=timestep_s, integrator="implicitfast", gravity_m_s2=uniform_accel_m_s2,
                      gravity_direction=plane.gravity_direction())
    root = spec.worldbody.add_body(name=f"{names.prefix}_root", pos=[0.0, 0.0, 0.0])
    root.add_joint(name=pin_joint_name(names), type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(plane.axis))
    # A massless root: the pin carries no body of its own, the chain's half segment starts at it.
    root.mass, root.inertia, root.explicitinertial = 1e-12, [1e-15, 1e-15, 1e-15], True
    add_link_chain(spec, root, names=names, plane=plane, layout=layout, section=section,
                   mass_per_length_kg_m=mass_per_length_kg_m, tip_mass_kg=0.0, tip_inertia_kg_m2=0.0,
                   tip_side_m=0.0, hinges=hinges)
    return spec


@dataclass(frozen=True, eq=False)
class PinnedLinearization:
    """The constrained chain at its straight pose, in hinge coordinates.

    Attributes
    ----------
    mass : ndarray (N, N)
        ``Zᵀ M Z`` (kg m²), M over ``[pin, hinges]``.
    uniform_load : ndarray (N,)
        ``Zᵀ f`` of the uniform transverse load per unit acceleration (N m per m/s²).
    midspan_jacobian : ndarray (N,)
        d(midspan transverse displacement)/d(hinge angles) on the constraint (m/rad).
    pin_coefficients : ndarray (N,)
        ``c``: the pin angle that keeps pin B on the chord, ``θ_pin = c · θ_h``.
    midspan_site : str
        The site at midspan (segment N/2's centre; N even).
    """

    mass: np.ndarray
    uniform_load: np.ndarray
    midspan_jacobian: np.ndarray
    pin_coefficients: np.ndarray
    midspan_site: str

    def modes(self, stiffness: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """ω (rad/s, ascending) and ``mass``-normalised shapes for hinge stiffness k."""
        lam, phi = scipy.linalg.eigh(np.diag(stiffness), self.mass)
        return np.sqrt(np.maximum(lam, 0.0)), phi

    def static_midspan(self, stiffness: np.ndarray, accel_m_s2: float = 1.0) -> float:
        """Midspan deflection under the uniform acceleration ``accel_m_s2`` along +transverse (m)."""
        return float(self.midspan_jacobian @ (accel_m_s2 * self.uniform_load / stiffness))


def linearize_pinned_chain(*, names: LinkNames, plane: LinkPlane, layout: SegmentLayout, section,
                           mass_per_length_kg_m: float) -> PinnedLinearization:
    """Joint-space inertia, load and Jacobians of the chain, reduced to the constraint's null space."""
    if layout.segments % 2:
        raise ValueError(f"segments must be even (a segment centre at midspan), got {layout.segments!r}")
    hinges = HingeParams(tuple([1.0] * layout.segments), tuple([0.0] * layout.segments))
    spec = pinned_spec(names=names, plane=plane, layout=layout, section=section,
                       mass_per_length_kg_m=mass_per_length_kg_m, hinges=hinges, timestep_s=1e-5,
                       uniform_accel_m_s2=1.0)
    model = spec.compile()
    data = mujoco.MjData(model)
    dofs = dof_indices(model, [pin_joint_name(names)] + names.hinges(layout.segments))
    mass = mass_matrix(model, data)[np.ix_(dofs, dofs)]
    # qfrc_bias at rest is the load's generalised force with a minus sign; the load points along -transverse,
    # so +transverse load per unit acceleration is +qfrc_bias.
    load = data.qfrc_bias[dofs].copy()
    sign = plane.transverse_sign
    jac = np.zeros((3, model.nv))

    def transverse_jacobian(site: str) -> np.ndarray:
        mujoco.mj_jacSite(model, data, jac, None, model.site(site).id)
        return sign * jac[plane.transverse_index, dofs].copy()

    tip = transverse_jacobian(names.tip_site_name)
    mid_site = f"{names.segment(layout.segments // 2)}_mid"
    mid = transverse_jacobian(mid_site)
    c = -tip[1:] / tip[0]
    z = np.vstack([c, np.eye(layout.segments)])
    m_c = z.T @ mass @ z
    return PinnedLinearization(0.5 * (m_c + m_c.T), z.T @ load, mid @ z, c, mid_site)


@dataclass(frozen=True)
class PinnedTargets:
    """The FE reference of the tuning.

    Attributes
    ----------
    frequencies_hz : ndarray (n,)
        Pinned-pinned Timoshenko bending frequencies (Hz).
    static_midspan_m : float
        Midspan deflection under a uniform unit transverse acceleration (m per m/s²).
    elements : int
    """

    frequencies_hz: np.ndarray
    static_midspan_m: float
    elements: int


def pinned_targets(beam: timoshenko.TimoshenkoBeam, *, n_modes: int = 3, elements: int = 40) -> PinnedTargets:
    """Frequencies and the static midspan deflection of the FE beam (:mod:`fem.timoshenko`)."""
    system = timoshenko.assemble_pinned(beam, elements if elements % 2 == 0 else elements + 1)
    modes = timoshenko.pinned_modes(system, n_modes)
    w = timoshenko.pinned_static(system, -1.0, -1.0)  # support accelerations -1: a load of +ρA per m/s²
    return PinnedTargets(np.asarray(modes.frequencies_hz), float(w[system.elements]), system.elements)


@dataclass(frozen=True)
class PinnedTuning:
    """Result of :func:`tune_pinned_hinges`.

    Attributes
    ----------
    hinges : HingeParams
        Stiffness, the modal damping as coupled damping, no armature.
    layout : SegmentLayout
    targets : PinnedTargets
    frequencies_hz : ndarray (N,)
        All modes of the tuned, constrained chain (Hz).
    static_midspan_m : float
    damping_ratios : ndarray (N,)
        Of the tuned chain (-), as realised by ``hinges``.
    stability_number : float
        max ω Δt of the chain.
    timestep_s : float
    midspan_site : str
    """

    hinges: HingeParams
    layout: SegmentLayout
    targets: PinnedTargets
    frequencies_hz: np.ndarray
    static_midspan_m: float
    damping_ratios: np.ndarray
    stability_number: float
    timestep_s: float
    midspan_site: str

    @property
    def frequency_errors(self) -> np.ndarray:
        n = len(self.targets.frequencies_hz)
        return self.frequencies_hz[:n] / self.targets.frequencies_hz - 1.0

    @property
    def static_error(self) -> float:
        return self.static_midspan_m / self.targets.static_midspan_m - 1.0


def tune_pinned_hinges(
    beam: timoshenko.TimoshenkoBeam,
    section,
    *,
    segments: int,
    names: LinkNames,
    plane: LinkPlane,
    timestep_s: float,
    damping_ratio: Callable[[float], float],
    n_modes: int = 3,
    fe_elements: int = 40,
    stability_number: float = DEFAULT_STABILITY_NUMBER,
) -> PinnedTuning:
    """Tune N hinges of a pinned-pinned chain to the Timoshenko FE beam.

    Parameters
    ----------
    beam : fem.timoshenko.TimoshenkoBeam
    section : LinkSection
        E.g. :class:`RodSection`.
    segments : int
        N, even.
    names, plane : LinkNames, LinkPlane
    timestep_s : float
        Physics step the stability check refers to (s).
    damping_ratio : callable
        ``ω (rad/s) -> ζ`` of a mode, applied to every chain mode (a Rayleigh
        pair is ``lambda w: α/(2w) + β w/2``).
    n_modes : int
        FE modes matched (plus the static midspan deflection).
    fe_elements : int
    stability_number : float
        Largest allowed ω Δt in (0, 2).

    Raises
    ------
    ValueError
        Bad arguments, or a chain mode above the stability limit (a smaller
        ``timestep_s`` or fewer segments is needed).
    """
    if not 0.0 < stability_number < 2.0:
        raise ValueError(f"stability_number must be in (0, 2), got {stability_number!r}")
    if not timestep_s > 0.0:
        raise ValueError(f"timestep_s must be > 0, got {timestep_s!r}")
    layout = SegmentLayout(beam.length_m, segments)
    n = layout.segments
    if n_modes > n:
        raise ValueError(f"n_modes={n_modes!r} needs at least as many segments, got {segments!r}")
    targets = pinned_targets(beam, n_modes=n_modes, elements=fe_elements)
    lin = linearize_pinned_chain(names=names, plane=plane, layout=layout, section=section,
                                 mass_per_length_kg_m=beam.mass_per_length_kg_m)
    xi = layout.hinge_positions_m / layout.flexible_length_m
    k_rfe = beam.bending_stiffness_n_m2 / layout.h
    n_coef = min(n_modes + 1, n // 2)
    # Even Chebyshev terms only: the pinned-pinned beam is symmetric about midspan, and so is the profile
    # (odd terms leave the targets nearly unchanged and let the solver run to the bounds).
    basis = np.polynomial.chebyshev.chebvander(2.0 * xi - 1.0, 2 * n_coef - 2)[:, ::2]
    omega_target = 2.0 * np.pi * targets.frequencies_hz

    def stiffness(c: np.ndarray) -> np.ndarray:
        return k_rfe * np.exp(basis @ c)

    def residual(c: np.ndarray) -> np.ndarray:
        k = stiffness(c)
        w, _ = lin.modes(k)
        r = np.log(w[:n_modes] / omega_target)
        return np.append(r, np.log(lin.static_midspan(k) / targets.static_midspan_m))

    import scipy.optimize

    sol = scipy.optimize.least_squares(residual, np.zeros(n_coef), bounds=(-3.0, 3.0),
                                       xtol=1e-15, ftol=1e-15, gtol=1e-15)
    k = stiffness(sol.x)
    w, phi = lin.modes(k)
    if w[-1] * timestep_s > stability_number:
        raise ValueError(f"the chain's highest mode ({w[-1] / (2 * np.pi):.0f} Hz) needs a time step below "
                         f"{stability_number / w[-1]:.3g} s, got timestep_s={timestep_s!r}")
    zeta = np.array([float(damping_ratio(float(wj))) for wj in w])
    if not np.all((zeta >= 0.0) & (zeta < 1.0)):
        raise ValueError(f"damping_ratio must give values in [0, 1), got {zeta!r}")
    mphi = lin.mass @ phi
    damping = mphi @ np.diag(2.0 * zeta * w) @ mphi.T
    damping = 0.5 * (damping + damping.T)
    hinges = HingeParams(
        stiffness_n_m_rad=tuple(float(v) for v in k),
        damping_n_m_s_rad=tuple([0.0] * n),
        coupled_damping_n_m_s_rad=tuple(tuple(float(v) for v in row) for row in damping),
    )
    realised = np.einsum("ij,ik,kj->j", phi, hinges.damping_matrix(), phi) / (2.0 * w)
    return PinnedTuning(hinges, layout, targets, w / (2.0 * np.pi), lin.static_midspan(k), realised,
                        float(w[-1] * timestep_s), float(timestep_s), lin.midspan_site)
