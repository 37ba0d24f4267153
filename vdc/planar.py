"""Planar specialisation of :mod:`vdc.spatial` for the controller's hot path.

All motion of the boom is in the xy-plane with rotations about z, so every
6-vector of the thesis has zeros at indices 3, 4, 5 (1-based; Sec. 5.5.2) and
reduces to a planar 3-tuple

* velocity ``V = (v_x, v_y, ω_z)``  ↔ 6-D ``[v_x, v_y, 0, 0, 0, ω_z]`` (m/s, rad/s),
* force    ``F = (f_x, f_y, m_z)``  ↔ 6-D ``[f_x, f_y, 0, 0, 0, m_z]`` (N, N m).

The transformation ``^A U_B`` (eq. 3.5) with a rotation about z (eq. 3.1) and an
in-plane offset is a :class:`PlanarTransform` ``(cos, sin, rx, ry)``.  Its
planar 3×3 matrix (:func:`as_matrix`) is the (1, 2, 6)×(1, 2, 6) sub-block of
the 6×6 ``U``; the other rows/columns only couple out-of-plane components.

Everything works on plain Python floats and tuples (no numpy; the cost of a
call: docs/components.md (vdc/planar.py, "Cost per call")).  The functions do not validate their
inputs (hot path); the
tests check every function against :mod:`vdc.spatial` to 1e-12.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

from fem.constants import GRAVITY_M_S2

if TYPE_CHECKING:  # pragma: no cover - typing only
    # Annotation only: any object with mass_kg, com_x_m, com_y_m, izz_kg_m2
    # will do, so the frame algebra does not depend on the boom's parameters.
    from vdc.rigid import RigidBodyParams

__all__ = [
    "G_MAGNITUDE",
    "IDENTITY",
    "PlanarFrame",
    "PlanarTransform",
    "Vec3",
    "add",
    "as_matrix",
    "compose",
    "frame_transform",
    "gravity_in_frame",
    "invert",
    "planar_transform",
    "regressor",
    "regressor_product",
    "scale",
    "solve2",
    "solve2_transposed",
    "sub",
    "theta_vector",
    "transform_force",
    "transform_velocity",
    "virtual_power_flow",
]

#: Planar 3-vector ``(x, y, z-rotation)``.
Vec3 = tuple[float, float, float]

#: |g| of eq. 3.12 (m/s²); the inertial gravity vector is (0, +g) (up).
G_MAGNITUDE: float = GRAVITY_M_S2


class PlanarTransform(NamedTuple):
    """Planar ``^A U_B`` (eq. 3.5): rotation about z by φ and offset ``^A r_AB``.

    Attributes
    ----------
    cos, sin : float
        cos φ, sin φ, where φ is the orientation of {B} in {A} (eq. 3.1).
    rx, ry : float
        ``^A r_AB``: origin of {A} to origin of {B}, in {A} (m).
    """

    cos: float
    sin: float
    rx: float
    ry: float


_new = tuple.__new__  # builds NamedTuples without the Python-level __new__ (2x faster)

#: ``^A U_A``: the identity transform.
IDENTITY = PlanarTransform(1.0, 0.0, 0.0, 0.0)


def planar_transform(angle_rad: float, rx: float = 0.0, ry: float = 0.0) -> PlanarTransform:
    """Build ``^A U_B`` from the angle of {B} in {A} (rad) and ``^A r_AB`` (m)."""
    return _new(PlanarTransform, (math.cos(angle_rad), math.sin(angle_rad), float(rx), float(ry)))


def transform_force(t: PlanarTransform, f_b: Vec3) -> Vec3:
    """``^A F = ^A U_B ^B F`` (eq. 3.4 / 3.18), planar.

    ``f_A = R f_B`` and ``m_A = m_B + r_x f_Ay - r_y f_Ax``.

    Parameters
    ----------
    t : PlanarTransform
        ``^A U_B``.
    f_b : (float, float, float)
        ``(f_x, f_y, m_z)`` measured and expressed in {B} (N, N, N m).

    Returns
    -------
    (float, float, float)
        The same force/moment in {A}, moment about the origin of {A}.
    """
    c, s, rx, ry = t
    fx, fy, mz = f_b
    ax = c * fx - s * fy
    ay = s * fx + c * fy
    return (ax, ay, mz + rx * ay - ry * ax)


def transform_velocity(t: PlanarTransform, v_a: Vec3) -> Vec3:
    """``^B V = ^A U_B^T ^A V`` (eq. 3.3 / 3.17), planar.

    ``v_B = R^T (v_A + ω × r_AB)``, ``ω_B = ω_A`` (frames on one rigid body).

    Parameters
    ----------
    t : PlanarTransform
        ``^A U_B``.
    v_a : (float, float, float)
        ``(v_x, v_y, ω_z)`` of {A} in {A} (m/s, m/s, rad/s).

    Returns
    -------
    (float, float, float)
        Velocity of {B} in {B}.
    """
    c, s, rx, ry = t
    vx, vy, w = v_a
    px = vx - w * ry
    py = vy + w * rx
    return (c * px + s * py, c * py - s * px, w)


def add(a: Vec3, b: Vec3) -> Vec3:
    """``a + b``."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a: Vec3, b: Vec3) -> Vec3:
    """``a − b``."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(k: float, a: Vec3) -> Vec3:
    """``k a``."""
    return (k * a[0], k * a[1], k * a[2])


def compose(t_ab: PlanarTransform, t_bc: PlanarTransform) -> PlanarTransform:
    """``^A U_C = ^A U_B ^B U_C`` (angles add, ``r_AC = r_AB + R_AB r_BC``)."""
    c1, s1, x1, y1 = t_ab
    c2, s2, x2, y2 = t_bc
    return _new(
        PlanarTransform,
        (c1 * c2 - s1 * s2, s1 * c2 + c1 * s2, x1 + c1 * x2 - s1 * y2, y1 + s1 * x2 + c1 * y2),
    )


def invert(t_ab: PlanarTransform) -> PlanarTransform:
    """``^B U_A = (^A U_B)^{-1}`` (``R^T``, ``r_BA = -R^T r_AB``)."""
    c, s, rx, ry = t_ab
    return _new(PlanarTransform, (c, -s, -(c * rx + s * ry), s * rx - c * ry))


def as_matrix(t: PlanarTransform) -> tuple[Vec3, Vec3, Vec3]:
    """Planar 3×3 ``U`` (rows f_x, f_y, m_z) = rows/cols (1, 2, 6) of eq. 3.5.

    Element ``[2][1]`` is ``U(6,2)`` and ``[2][0]`` is ``U(6,1)`` in the
    thesis' 1-based 6×6 indexing (used in eq. 5.77 and 5.79).
    """
    c, s, rx, ry = t
    return ((c, -s, 0.0), (s, c, 0.0), (rx * s - ry * c, rx * c + ry * s, 1.0))


class PlanarFrame(NamedTuple):
    """A frame in the plane: origin ``(px, py)`` (m, in the base's axes) and angle ``phi`` (rad from X)."""

    px: float
    py: float
    phi: float


def frame_transform(a: PlanarFrame, b: PlanarFrame) -> PlanarTransform:
    """``^A U_B`` (eq. 3.4-3.5) between two frames given in the base's axes."""
    c, s = math.cos(a.phi), math.sin(a.phi)
    dx, dy = b.px - a.px, b.py - a.py
    return planar_transform(b.phi - a.phi, c * dx + s * dy, -s * dx + c * dy)


def gravity_in_frame(angle_rad: float, *, g: float = G_MAGNITUDE) -> tuple[float, float]:
    """``^A g = ^A R_I [0, g]`` (eq. 3.12, 5.92) for a frame at angle φ_A.

    Parameters
    ----------
    angle_rad : float
        φ_A: angle of the x axis of {A} from the inertial x axis (rad, CCW).
    g : float, keyword-only
        Gravity magnitude (m/s²); the inertial vector is ``(0, +g)`` (up).

    Returns
    -------
    (float, float)
        ``(g sin φ_A, g cos φ_A)`` (m/s²).
    """
    return (g * math.sin(angle_rad), g * math.cos(angle_rad))


def theta_vector(body: RigidBodyParams) -> tuple[float, float, float, float, float, float]:
    """``Θ_A`` of eq. 5.103 from a Table 6.1 row.

    ``(m, m r_x, m r_y, m r_x², m r_y², I_zz)`` with ``I_zz`` about the centre
    of mass (see :func:`vdc.spatial.theta_2dof` for why).
    """
    m, rx, ry = body.mass_kg, body.com_x_m, body.com_y_m
    return (m, m * rx, m * ry, m * rx * rx, m * ry * ry, body.izz_kg_m2)


def regressor_product(
    dv_r: Vec3,
    omega: float,
    v_r: Vec3,
    g_a: tuple[float, float],
    theta: tuple[float, float, float, float, float, float],
) -> Vec3:
    """``Y_A Θ_A`` of eq. 5.91-5.103 as a planar force ``(f_x, f_y, m_z)``.

    Equals the (1, 2, 6) rows of eq. 3.13; rows 3-5 of the 6-D product are 0.
    Uses ``y(2,1) = dV_r(2) + V(6) V_r(1) + g(2)`` (eq. 5.95 is printed with
    a wrong sign, see :func:`vdc.spatial.regressor_2dof`).

    Parameters
    ----------
    dv_r : (float, float, float)
        ``d/dt(^A V_r)`` planar (m/s², m/s², rad/s²).
    omega : float
        ``^A V(6)``: the *actual* angular velocity ω_z (rad/s).
    v_r : (float, float, float)
        ``^A V_r`` planar (m/s, m/s, rad/s).
    g_a : (float, float)
        ``^A g`` in-plane (m/s²), see :func:`gravity_in_frame`.
    theta : 6-tuple
        ``Θ_A`` (eq. 5.103), see :func:`theta_vector`.

    Returns
    -------
    (float, float, float)
        ``(f_x, f_y, m_z)`` (N, N, N m) in {A}.
    """
    ax, ay, al = dv_r
    vx, vy, wr = v_r
    m, mrx, mry, mrx2, mry2, izz = theta
    y11 = ax - omega * vy + g_a[0]
    y21 = ay + omega * vx + g_a[1]
    wwr = omega * wr
    return (
        y11 * m - wwr * mrx - al * mry,
        y21 * m + al * mrx - wwr * mry,
        y21 * mrx - y11 * mry + al * (mrx2 + mry2 + izz),
    )


def regressor(
    dv_r: Vec3, omega: float, v_r: Vec3, g_a: tuple[float, float]
) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    """Non-zero rows (1, 2, 6) of ``Y_A`` (eq. 5.91-5.102) as three 6-tuples.

    For parameter adaptation (``Y_A^T`` times a planar error).  Arguments as
    in :func:`regressor_product`.
    """
    ax, ay, al = dv_r
    vx, vy, wr = v_r
    y11 = ax - omega * vy + g_a[0]
    y21 = ay + omega * vx + g_a[1]
    wwr = -omega * wr
    return (
        (y11, wwr, -al, 0.0, 0.0, 0.0),
        (y21, al, wwr, 0.0, 0.0, 0.0),
        (0.0, y21, -y11, al, al, al),
    )


def virtual_power_flow(v_r: Vec3, v: Vec3, f_r: Vec3, f: Vec3) -> float:
    """``p_A = (V_r - V)^T (F_r - F)``, eq. 3.16, planar (W)."""
    return (
        (v_r[0] - v[0]) * (f_r[0] - f[0])
        + (v_r[1] - v[1]) * (f_r[1] - f[1])
        + (v_r[2] - v[2]) * (f_r[2] - f[2])
    )


def solve2(a: tuple[tuple[float, float], tuple[float, float]], b: tuple[float, float]) -> tuple[float, float]:
    """``x`` with ``A x = b`` for a 2×2 ``A = ((a11, a12), (a21, a22))`` (Cramer's rule; ``A`` regular)."""
    (a11, a12), (a21, a22) = a
    det = a11 * a22 - a12 * a21
    return ((a22 * b[0] - a12 * b[1]) / det, (-a21 * b[0] + a11 * b[1]) / det)


def solve2_transposed(a: tuple[tuple[float, float], tuple[float, float]],
                      b: tuple[float, float]) -> tuple[float, float]:
    """``x`` with ``Aᵀ x = b`` (e.g. a force from actuator forces through a Jacobian, seed 001 eq. 15)."""
    (a11, a12), (a21, a22) = a
    return solve2(((a11, a21), (a12, a22)), b)
