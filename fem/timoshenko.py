"""Timoshenko beam pinned at both ends, on supports that move: the reference of a flexible coupler.

A connecting rod (slider-crank, four-bar coupler) is a beam pinned at both
ends whose pins move with the mechanism.  Relative to the chord through its
two pins the rod is a pinned-pinned beam; the supports' motion loads it with
the rigid-body inertia field of the rod, whose transverse part is affine in
the arc length (``a⊥(x) = a⊥_A + (a⊥_B - a⊥_A) x / l``: the acceleration of
a rigid body is affine along a line in it).  This module gives

* the two-node Timoshenko element with shear deformation and rotary inertia
  (Friedman & Kosmatka 1993, "An improved two-node Timoshenko beam finite
  element", Comput. Struct. 47(3); the interdependent interpolation, exact
  static stiffness, consistent translational and rotary mass), with the
  Euler-Bernoulli element as its limit ``KGA → ∞, ρI → 0``;
* :func:`assemble_pinned`, :func:`pinned_modes`: the pinned-pinned beam
  (deflection fixed at both end nodes, end rotations free) and its modes;
* :func:`support_motion_load`, :func:`pinned_static`: the consistent load of
  the supports' acceleration and the quasi-static deflection it causes;
* closed-form references independent of the element:
  :func:`simply_supported_frequencies_rad_s` (the exact Timoshenko
  dispersion relation of a simply supported beam, mode ``n`` ↔ wavenumber
  ``nπ/l``) and :func:`midspan_deflection_linear_load_m`.

DOF order per node ``[w, ψ]``: transverse deflection (m) and bending slope
ψ (rad, the cross-section's rotation; ``w' - ψ`` is the shear strain).
SI units.  Pure numpy/scipy: this module never imports mujoco.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from fem._validate import check_count, check_finite, check_real

__all__ = [
    "TimoshenkoBeam",
    "PinnedModes",
    "assemble_pinned",
    "element_matrices",
    "midspan_deflection_linear_load_m",
    "pinned_modes",
    "pinned_static",
    "simply_supported_frequencies_rad_s",
    "support_motion_load",
]


@dataclass(frozen=True)
class TimoshenkoBeam:
    """A uniform Timoshenko beam.

    Attributes
    ----------
    length_m : float
        l (m).
    bending_stiffness_n_m2 : float
        EI (N m²).
    shear_stiffness_n : float
        K G A (N), the shear coefficient K included; ``math.inf`` for an
        Euler-Bernoulli beam (no shear deformation).
    mass_per_length_kg_m : float
        ρA (kg/m).
    rotary_inertia_kg_m : float
        ρI (kg m), the cross-section's rotary inertia per length; 0 for an
        Euler-Bernoulli beam.
    """

    length_m: float
    bending_stiffness_n_m2: float
    shear_stiffness_n: float
    mass_per_length_kg_m: float
    rotary_inertia_kg_m: float = 0.0

    def __post_init__(self) -> None:
        check_real("length_m", self.length_m, positive=True)
        check_real("bending_stiffness_n_m2", self.bending_stiffness_n_m2, positive=True)
        if not (isinstance(self.shear_stiffness_n, (int, float)) and self.shear_stiffness_n > 0.0):
            raise ValueError(f"shear_stiffness_n must be > 0 (math.inf: no shear), got {self.shear_stiffness_n!r}")
        check_real("mass_per_length_kg_m", self.mass_per_length_kg_m, positive=True)
        check_real("rotary_inertia_kg_m", self.rotary_inertia_kg_m, positive=False)

    def euler_bernoulli(self) -> "TimoshenkoBeam":
        """The same beam without shear deformation and rotary inertia."""
        return TimoshenkoBeam(self.length_m, self.bending_stiffness_n_m2, math.inf, self.mass_per_length_kg_m, 0.0)

    def shear_parameter(self, element_length_m: float) -> float:
        """Φ = 12 EI / (K G A h²) of an element of length h (-); 0 without shear."""
        return 12.0 * self.bending_stiffness_n_m2 / (self.shear_stiffness_n * element_length_m**2)


def element_matrices(beam: TimoshenkoBeam, element_length_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass (translational + rotary) of one element over ``[w1, ψ1, w2, ψ2]``.

    Friedman & Kosmatka (1993), eq. 21 (stiffness) and eq. 25-26 (mass), with
    Φ = 12EI/(KGA h²); Φ = 0, ρI = 0 gives the Hermite Euler-Bernoulli element.

    Returns
    -------
    (K, M) : numpy.ndarray, shape (4, 4) each
        N/m, N, N m and kg, kg m, kg m² by DOF pair.
    """
    h = check_real("element_length_m", element_length_m, positive=True)
    ei, ra, ri = beam.bending_stiffness_n_m2, beam.mass_per_length_kg_m, beam.rotary_inertia_kg_m
    p = beam.shear_parameter(h)
    k = (ei / ((1.0 + p) * h**3)) * np.array(
        [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, (4.0 + p) * h * h, -6.0 * h, (2.0 - p) * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, (2.0 - p) * h * h, -6.0 * h, (4.0 + p) * h * h],
        ]
    )
    a1 = 13.0 / 35.0 + 7.0 * p / 10.0 + p * p / 3.0
    a2 = (11.0 / 210.0 + 11.0 * p / 120.0 + p * p / 24.0) * h
    a3 = 9.0 / 70.0 + 3.0 * p / 10.0 + p * p / 6.0
    a4 = (13.0 / 420.0 + 3.0 * p / 40.0 + p * p / 24.0) * h
    a5 = (1.0 / 105.0 + p / 60.0 + p * p / 120.0) * h * h
    a6 = (1.0 / 140.0 + p / 60.0 + p * p / 120.0) * h * h
    m_t = (ra * h / (1.0 + p) ** 2) * np.array(
        [[a1, a2, a3, -a4], [a2, a5, a4, -a6], [a3, a4, a1, -a2], [-a4, -a6, -a2, a5]]
    )
    b1 = 6.0 / 5.0
    b2 = (1.0 / 10.0 - p / 2.0) * h
    b3 = (2.0 / 15.0 + p / 6.0 + p * p / 3.0) * h * h
    b4 = (1.0 / 30.0 + p / 6.0 - p * p / 6.0) * h * h
    m_r = (ri / ((1.0 + p) ** 2 * h)) * np.array(
        [[b1, b2, -b1, b2], [b2, b3, -b2, -b4], [-b1, -b2, b1, -b2], [b2, -b4, -b2, b3]]
    )
    return k, m_t + m_r


@dataclass(frozen=True, eq=False)
class PinnedSystem:
    """The assembled pinned-pinned beam (end deflections removed).

    Attributes
    ----------
    stiffness, mass : numpy.ndarray, shape (n, n)
        Over the free DOFs ``free`` of the full ``[w0, ψ0, ..., wN, ψN]``.
    free : numpy.ndarray of int
        Indices of the free DOFs in the full vector.
    elements : int
    beam : TimoshenkoBeam
    """

    stiffness: np.ndarray
    mass: np.ndarray
    free: np.ndarray
    elements: int
    beam: TimoshenkoBeam

    @property
    def node_positions_m(self) -> np.ndarray:
        """Node arc positions from pin A, shape (N + 1,) (m)."""
        return np.linspace(0.0, self.beam.length_m, self.elements + 1)

    def full(self, q: np.ndarray) -> np.ndarray:
        """The full DOF vector (end deflections 0) of a free-DOF vector ``q``."""
        out = np.zeros(2 * (self.elements + 1))
        out[self.free] = q
        return out


def assemble_pinned(beam: TimoshenkoBeam, elements: int) -> PinnedSystem:
    """Assemble ``elements`` equal elements and pin both ends (w = 0, ψ free: zero moment, eq. 2c-d)."""
    n = check_count("elements", elements, minimum=2)
    h = beam.length_m / n
    ke, me = element_matrices(beam, h)
    size = 2 * (n + 1)
    k = np.zeros((size, size))
    m = np.zeros((size, size))
    for e in range(n):
        s = slice(2 * e, 2 * e + 4)
        k[s, s] += ke
        m[s, s] += me
    free = np.array([i for i in range(size) if i not in (0, size - 2)])
    return PinnedSystem(k[np.ix_(free, free)], m[np.ix_(free, free)], free, n, beam)


@dataclass(frozen=True, eq=False)
class PinnedModes:
    """Modes of the pinned-pinned beam.

    Attributes
    ----------
    omega_rad_s : numpy.ndarray, shape (n,)
        Ascending (rad/s).
    shapes : numpy.ndarray, shape (n_dof, n)
        Mass-normalised, over the system's free DOFs, signed so that the
        deflection at the node nearest the first quarter point is >= 0.
    """

    omega_rad_s: np.ndarray
    shapes: np.ndarray

    @property
    def frequencies_hz(self) -> np.ndarray:
        return self.omega_rad_s / (2.0 * np.pi)


def pinned_modes(system: PinnedSystem, n_modes: int = 3) -> PinnedModes:
    """The lowest ``n_modes`` bending modes ``K φ = ω² M φ`` of :func:`assemble_pinned`'s system."""
    n = check_count("n_modes", n_modes, minimum=1)
    if n > system.stiffness.shape[0]:
        raise ValueError(f"n_modes={n_modes!r} exceeds the {system.stiffness.shape[0]} DOFs of the mesh")
    lam, vec = scipy.linalg.eigh(system.stiffness, system.mass, subset_by_index=[0, n - 1])
    quarter = system.full(np.zeros(system.stiffness.shape[0]))
    node = max(1, round(system.elements / 4))
    for j in range(n):
        quarter = system.full(vec[:, j])
        if quarter[2 * node] < 0.0:
            vec[:, j] = -vec[:, j]
    return PinnedModes(np.sqrt(np.maximum(lam, 0.0)), vec)


def support_motion_load(system: PinnedSystem, accel_a_m_s2: float, accel_b_m_s2: float) -> np.ndarray:
    """Consistent load (free DOFs, N and N m) of the supports' transverse accelerations.

    In the frame of the chord, the rod's rigid-body transverse acceleration
    is ``a(x) = a_A + (a_B - a_A) x/l``; d'Alembert's inertia load
    ``q(x) = -ρA a(x)`` is linear in x, and its consistent nodal load
    (Hermite shape functions, exact for a linear load on each element) is
    ``h/60 [21 q1 + 9 q2, h(3 q1 + 2 q2), 9 q1 + 21 q2, -h(2 q1 + 3 q2)]``
    with ``q1, q2`` the load at the element's ends.  The rotary-inertia load
    of the chord's angular acceleration (``ρI φ̈``, O((r_g/l)²) of the
    transverse one) is left out.
    """
    a_a = check_finite("accel_a_m_s2", accel_a_m_s2)
    a_b = check_finite("accel_b_m_s2", accel_b_m_s2)
    n, l, rho = system.elements, system.beam.length_m, system.beam.mass_per_length_kg_m
    h = l / n
    x = system.node_positions_m
    q = -rho * (a_a + (a_b - a_a) * x / l)
    f = np.zeros(2 * (n + 1))
    for e in range(n):
        q1, q2 = q[e], q[e + 1]
        f[2 * e: 2 * e + 4] += (h / 60.0) * np.array(
            [21.0 * q1 + 9.0 * q2, h * (3.0 * q1 + 2.0 * q2), 9.0 * q1 + 21.0 * q2, -h * (2.0 * q1 + 3.0 * q2)]
        )
    return f[system.free]


def pinned_static(system: PinnedSystem, accel_a_m_s2: float, accel_b_m_s2: float) -> np.ndarray:
    """Quasi-static deflection (full DOF vector ``[w0, ψ0, ...]``) under :func:`support_motion_load`."""
    q = np.linalg.solve(system.stiffness, support_motion_load(system, accel_a_m_s2, accel_b_m_s2))
    return system.full(q)


def simply_supported_frequencies_rad_s(beam: TimoshenkoBeam, n_modes: int = 3) -> np.ndarray:
    """Exact bending frequencies of the simply supported Timoshenko beam (rad/s).

    With ``w = W sin(kx)``, ``ψ = Ψ cos(kx)``, ``k = nπ/l`` (which satisfy
    w = 0 and ψ' = 0 at both ends exactly) the equations
    ``KGA(w'' - ψ') = ρA ẅ`` and ``EIψ'' + KGA(w' - ψ) = ρI ψ̈`` give

        (KGA k² - ρA ω²)(EI k² + KGA - ρI ω²) - (KGA k)² = 0,

    a quadratic in ω² whose lower root is the n-th bending mode (the upper
    one the shear mode).  Without shear and rotary inertia it is the
    Euler-Bernoulli ``ω_n = (nπ/l)² sqrt(EI/ρA)``.
    """
    n = check_count("n_modes", n_modes, minimum=1)
    ei, s, ra, ri = beam.bending_stiffness_n_m2, beam.shear_stiffness_n, beam.mass_per_length_kg_m, beam.rotary_inertia_kg_m
    out = []
    for mode in range(1, n + 1):
        k = mode * math.pi / beam.length_m
        if math.isinf(s):  # Rayleigh beam (or Euler-Bernoulli for ρI = 0): ω² (ρA + ρI k²) = EI k⁴
            out.append(math.sqrt(ei * k**4 / (ra + ri * k * k)))
            continue
        # a ω⁴ - b ω² + c = 0
        a = ra * ri
        b = ra * (ei * k * k + s) + ri * s * k * k
        c = s * k * k * (ei * k * k + s) - (s * k) ** 2
        if a == 0.0:
            out.append(math.sqrt(c / b))
        else:
            disc = math.sqrt(b * b - 4.0 * a * c)
            out.append(math.sqrt(2.0 * c / (b + disc)))  # the lower root, written without cancellation
    return np.array(out)


def midspan_deflection_linear_load_m(beam: TimoshenkoBeam, load_a_n_m: float, load_b_n_m: float) -> float:
    """Midspan deflection of the simply supported beam under a load linear from ``q_A`` to ``q_B`` (N/m).

    The antisymmetric part of the load gives zero deflection at midspan; the
    uniform part ``q̄ = (q_A + q_B)/2`` gives ``5 q̄ l⁴/(384 EI)`` in bending
    plus ``q̄ l²/(8 KGA)`` in shear (the shear force of a uniform load
    integrates to the midspan moment divided by KGA).
    """
    qa = check_finite("load_a_n_m", load_a_n_m)
    qb = check_finite("load_b_n_m", load_b_n_m)
    q, l = 0.5 * (qa + qb), beam.length_m
    bending = 5.0 * q * l**4 / (384.0 * beam.bending_stiffness_n_m2)
    shear = 0.0 if math.isinf(beam.shear_stiffness_n) else q * l * l / (8.0 * beam.shear_stiffness_n)
    return bending + shear
