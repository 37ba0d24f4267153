"""Faithful 6-D reference of the thesis' spatial-vector algebra (Ch. 3, Sec. 5.5.2).

This module is the *reference* implementation: every function maps one-to-one
onto a printed equation and works on numpy arrays of the full 6-D size.  The
controller's hot path uses :mod:`vdc.planar`, whose results the tests check
against this module to 1e-12.

Conventions (thesis eq. 3.1-3.2, 3.12)
--------------------------------------
* Frames are right-handed; in the thesis' planar frames x and y lie in the
  plane of motion, y points up and z out of the plane.  Rotations are about z
  only (eq. 3.1).
* Linear/angular velocity and force/moment 6-vectors are ordered
  ``[linear; angular]`` (eq. 3.2): ``V = [v_x, v_y, v_z, ω_x, ω_y, ω_z]`` (m/s,
  rad/s) and ``F = [f_x, f_y, f_z, m_x, m_y, m_z]`` (N, N m).
* ``^A U_B`` (eq. 3.5) is built from ``^A R_B`` (orientation of {B} in {A}) and
  ``^A r_AB`` (origin of {A} to origin of {B}, expressed in {A}).  Forces go
  ``^A F = ^A U_B ^B F`` (eq. 3.4), velocities ``^B V = ^A U_B^T ^A V``
  (eq. 3.3).
* Gravity: ``g = [0, 9.81, 0]`` m/s² in the inertial frame {I} (eq. 3.12),
  i.e. *pointing up*.  ``G_A`` is therefore the force/moment that must be
  applied to the body to *support* its weight, and ``^A F*`` of eq. 3.8 is the
  net force applied to the body through its cutting points (gravity excluded).
* ``^A R_I`` rotates inertial components into {A}: ``^A g = ^A R_I g``.  For a
  frame {A} whose x axis makes the angle ``φ_A`` with the inertial x axis,
  ``^A R_I = rot_z(φ_A)^T = rot_z(-φ_A)``.

Nothing here imports mujoco; the module is pure numpy.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fem.constants import GRAVITY_M_S2

if TYPE_CHECKING:  # pragma: no cover - typing only
    # Annotation only: any object with mass_kg, com_x_m, com_y_m, izz_kg_m2
    # will do, so the frame algebra does not depend on the boom's parameters.
    from vdc.rigid import RigidBodyParams

__all__ = [
    "GRAVITY",
    "X_F",
    "Z_TAU",
    "coriolis_matrix",
    "embed_planar",
    "gravity_in_frame",
    "gravity_vector",
    "inertia_in_frame",
    "mass_matrix",
    "net_force",
    "project_planar",
    "regressor_2dof",
    "regressor_feedforward",
    "rigid_body_matrices",
    "rot_z",
    "skew",
    "theta_2dof",
    "theta_2dof_from_params",
    "transform_force",
    "transform_velocity",
    "u_matrix",
    "u_matrix_z",
    "virtual_power_flow",
]

#: Gravity vector of eq. 3.12 in the inertial frame (m/s²), y up.  A tuple so
#: that it cannot be mutated; convert with ``np.asarray`` where needed.
GRAVITY: tuple[float, float, float] = (0.0, GRAVITY_M_S2, 0.0)

#: Index of the planar components [v_x, v_y, ω_z] / [f_x, f_y, m_z] in a 6-vector.
_PLANAR_INDEX = (0, 1, 5)

#: eq. 5.47 ``x_f = [1,0,0,0,0,0]^T`` (read-only copy).
X_F: NDArray[np.float64] = np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
X_F.setflags(write=False)
#: eq. 5.48 ``z_τ = [0,0,0,0,0,1]^T`` (read-only copy).
Z_TAU: NDArray[np.float64] = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
Z_TAU.setflags(write=False)


def _vec(a: ArrayLike, n: int, name: str) -> NDArray[np.float64]:
    v = np.asarray(a, dtype=float)
    if v.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got {v.shape}")
    return v


def _mat3(a: ArrayLike, name: str) -> NDArray[np.float64]:
    m = np.asarray(a, dtype=float)
    if m.shape != (3, 3):
        raise ValueError(f"{name} must have shape (3, 3), got {m.shape}")
    return m


# --------------------------------------------------------------------------
# Frames and orientation (Sec. 3.1-3.3)
# --------------------------------------------------------------------------
def rot_z(angle_rad: float) -> NDArray[np.float64]:
    """Rotation about z, eq. 3.1.

    Parameters
    ----------
    angle_rad : float
        Orientation angle θ of frame {B} relative to frame {A} (rad).

    Returns
    -------
    ndarray, shape (3, 3)
        ``^A R_B``.
    """
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def skew(r: ArrayLike) -> NDArray[np.float64]:
    """Skew-symmetric cross-product matrix ``(r×)`` of eq. 3.6.

    Parameters
    ----------
    r : array_like, shape (3,)
        Vector (any unit).

    Returns
    -------
    ndarray, shape (3, 3)
        ``(r×)`` such that ``(r×) a = r × a``.
    """
    x, y, z = _vec(r, 3, "r")
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def u_matrix(rotation: ArrayLike, r: ArrayLike) -> NDArray[np.float64]:
    """Force/velocity transformation matrix ``^A U_B`` of eq. 3.5.

    Parameters
    ----------
    rotation : array_like, shape (3, 3)
        ``^A R_B``, orientation of {B} in {A}.
    r : array_like, shape (3,)
        ``^A r_AB``, from the origin of {A} to the origin of {B}, in {A} (m).

    Returns
    -------
    ndarray, shape (6, 6)
        ``[[R, 0], [(r×) R, R]]``.  Use it as ``^A F = U ^B F`` (eq. 3.4) and
        ``^B V = U^T ^A V`` (eq. 3.3).
    """
    rot = _mat3(rotation, "rotation")
    u = np.zeros((6, 6))
    u[:3, :3] = rot
    u[3:, 3:] = rot
    u[3:, :3] = skew(r) @ rot
    return u


def u_matrix_z(angle_rad: float, r: ArrayLike) -> NDArray[np.float64]:
    """``^A U_B`` (eq. 3.5) for a rotation about z (eq. 3.1) by ``angle_rad``.

    Parameters
    ----------
    angle_rad : float
        Orientation of {B} in {A} about z (rad).
    r : array_like, shape (3,) or (2,)
        ``^A r_AB`` (m); a 2-vector is taken as in-plane (z = 0).
    """
    rv = np.asarray(r, dtype=float)
    if rv.shape == (2,):
        rv = np.array([rv[0], rv[1], 0.0])
    return u_matrix(rot_z(angle_rad), rv)


def transform_velocity(u: ArrayLike, v_a: ArrayLike) -> NDArray[np.float64]:
    """``^B V = ^A U_B^T ^A V``, eq. 3.3 (also eq. 3.17 for required vectors).

    Parameters
    ----------
    u : array_like, shape (6, 6)
        ``^A U_B``.
    v_a : array_like, shape (6,)
        Velocity of {A} expressed in {A} ([m/s; rad/s]).

    Returns
    -------
    ndarray, shape (6,)
        Velocity of {B} expressed in {B}, both frames on one rigid body.
    """
    return np.asarray(u, dtype=float).T @ _vec(v_a, 6, "v_a")


def transform_force(u: ArrayLike, f_b: ArrayLike) -> NDArray[np.float64]:
    """``^A F = ^A U_B ^B F``, eq. 3.4 (also eq. 3.18 for required vectors).

    Parameters
    ----------
    u : array_like, shape (6, 6)
        ``^A U_B``.
    f_b : array_like, shape (6,)
        Force/moment measured and expressed in {B} ([N; N m]).

    Returns
    -------
    ndarray, shape (6,)
        The same force/moment measured (moment about the origin of {A}) and
        expressed in {A}.
    """
    return np.asarray(u, dtype=float) @ _vec(f_b, 6, "f_b")


# --------------------------------------------------------------------------
# Rigid-body dynamics in a body frame (Sec. 3.4)
# --------------------------------------------------------------------------
def inertia_in_frame(inertia_o: ArrayLike, a_r_i: ArrayLike) -> NDArray[np.float64]:
    """``I_A = ^A R_I I_o ^I R_A``, eq. 3.10.

    Parameters
    ----------
    inertia_o : array_like, shape (3, 3)
        Inertia tensor about the centre of mass, in inertial axes (kg m²).
    a_r_i : array_like, shape (3, 3)
        ``^A R_I``.

    Returns
    -------
    ndarray, shape (3, 3)
        Inertia tensor about the centre of mass, in the axes of {A} (kg m²).
        Note: *about the centre of mass*, not about the origin of {A}; the
        parallel-axis part is the ``-m (r×)²`` term of eq. 3.9.
    """
    rot = _mat3(a_r_i, "a_r_i")
    return rot @ _mat3(inertia_o, "inertia_o") @ rot.T


def gravity_in_frame(a_r_i: ArrayLike, *, g: ArrayLike = GRAVITY) -> NDArray[np.float64]:
    """``^A g = ^A R_I g`` (the ``^A g`` of eq. 5.92, 5.95), m/s².

    Parameters
    ----------
    a_r_i : array_like, shape (3, 3)
        ``^A R_I``.
    g : array_like, shape (3,), keyword-only
        Inertial gravity vector; default ``[0, 9.81, 0]`` (eq. 3.12, up).
    """
    return _mat3(a_r_i, "a_r_i") @ _vec(g, 3, "g")


def mass_matrix(mass_kg: float, com_m: ArrayLike, inertia_a: ArrayLike) -> NDArray[np.float64]:
    """Rigid-body mass matrix ``M_A`` of eq. 3.9.

    ``M_A = [[m I3, -m (r×)], [m (r×), I_A - m (r×)²]]`` (the printed first
    block "m I3 - m (r×)" is a typesetting merge of the two upper blocks).

    Parameters
    ----------
    mass_kg : float
        m_A (kg).
    com_m : array_like, shape (3,)
        ``^A r_AB``: origin of {A} to the centre of mass {B}, in {A} (m).
    inertia_a : array_like, shape (3, 3)
        ``I_A`` of eq. 3.10: inertia about the centre of mass, in {A} (kg m²).

    Returns
    -------
    ndarray, shape (6, 6)
    """
    rx = skew(com_m)
    i_a = _mat3(inertia_a, "inertia_a")
    m = float(mass_kg)
    out = np.empty((6, 6))
    out[:3, :3] = m * np.eye(3)
    out[:3, 3:] = -m * rx
    out[3:, :3] = m * rx
    out[3:, 3:] = i_a - m * rx @ rx
    return out


def coriolis_matrix(
    mass_kg: float, com_m: ArrayLike, inertia_a: ArrayLike, omega_rad_s: ArrayLike
) -> NDArray[np.float64]:
    """Centrifugal/Coriolis matrix ``C_A(^A ω)`` of eq. 3.11.

    Parameters
    ----------
    mass_kg, com_m, inertia_a
        As in :func:`mass_matrix`.
    omega_rad_s : array_like, shape (3,)
        ``^A ω``, the *actual* angular velocity of {A} in {A} (rad/s); also in
        eq. 3.13, where it multiplies the *required* velocity.

    Returns
    -------
    ndarray, shape (6, 6)
        ``[[m(ω×), -m(ω×)(r×)], [m(r×)(ω×), (ω×)I_A + I_A(ω×) - m(r×)(ω×)(r×)]]``.
    """
    rx = skew(com_m)
    wx = skew(omega_rad_s)
    i_a = _mat3(inertia_a, "inertia_a")
    m = float(mass_kg)
    out = np.empty((6, 6))
    out[:3, :3] = m * wx
    out[:3, 3:] = -m * wx @ rx
    out[3:, :3] = m * rx @ wx
    out[3:, 3:] = wx @ i_a + i_a @ wx - m * rx @ wx @ rx
    return out


def gravity_vector(
    mass_kg: float, com_m: ArrayLike, a_r_i: ArrayLike, *, g: ArrayLike = GRAVITY
) -> NDArray[np.float64]:
    """Gravity term ``G_A`` of eq. 3.12: ``[m ^A R_I g; m (r×) ^A R_I g]``.

    With the default ``g = [0, 9.81, 0]`` (up) this is the force/moment about
    the origin of {A} needed to *support* the body's weight.

    Parameters
    ----------
    mass_kg, com_m
        As in :func:`mass_matrix`.
    a_r_i : array_like, shape (3, 3)
        ``^A R_I``.
    g : array_like, shape (3,), keyword-only
        Inertial gravity vector (m/s²).

    Returns
    -------
    ndarray, shape (6,)
    """
    ga = gravity_in_frame(a_r_i, g=g)
    m = float(mass_kg)
    return np.concatenate([m * ga, m * (skew(com_m) @ ga)])


def rigid_body_matrices(
    mass_kg: float,
    com_m: ArrayLike,
    inertia_a: ArrayLike,
    omega_rad_s: ArrayLike,
    a_r_i: ArrayLike,
    *,
    g: ArrayLike = GRAVITY,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``(M_A, C_A(ω), G_A)`` of eq. 3.9, 3.11, 3.12 in one call."""
    return (
        mass_matrix(mass_kg, com_m, inertia_a),
        coriolis_matrix(mass_kg, com_m, inertia_a, omega_rad_s),
        gravity_vector(mass_kg, com_m, a_r_i, g=g),
    )


def net_force(
    m_a: ArrayLike, c_a: ArrayLike, g_a: ArrayLike, dv: ArrayLike, v: ArrayLike
) -> NDArray[np.float64]:
    """``M_A dV/dt + C_A V + G_A``: eq. 3.8 (net force) or eq. 3.13 (model term).

    Pass the actual ``d/dt(^A V)`` and ``^A V`` for eq. 3.8 (``^A F*``), or the
    required ``d/dt(^A V_r)`` and ``^A V_r`` — with ``C_A`` still evaluated at
    the *actual* ``^A ω`` — for the right-hand side of eq. 3.13 (``Y_A Θ_A``).

    Parameters
    ----------
    m_a, c_a : array_like, shape (6, 6)
    g_a : array_like, shape (6,)
    dv, v : array_like, shape (6,)
        Acceleration ([m/s²; rad/s²]) and velocity ([m/s; rad/s]) in {A}.

    Returns
    -------
    ndarray, shape (6,)
        Force/moment in {A} ([N; N m]).
    """
    return (
        np.asarray(m_a, dtype=float) @ _vec(dv, 6, "dv")
        + np.asarray(c_a, dtype=float) @ _vec(v, 6, "v")
        + _vec(g_a, 6, "g_a")
    )


def regressor_feedforward(
    mass_kg: float,
    com_m: ArrayLike,
    inertia_a: ArrayLike,
    a_r_i: ArrayLike,
    dv_r: ArrayLike,
    v: ArrayLike,
    v_r: ArrayLike,
    *,
    g: ArrayLike = GRAVITY,
) -> NDArray[np.float64]:
    """Right-hand side of eq. 3.13 from the full matrices of eq. 3.9-3.12.

    ``M_A d/dt(^A V_r) + C_A(^A ω) ^A V_r + G_A`` with ``^A ω = v[3:]``.

    Parameters
    ----------
    mass_kg, com_m, inertia_a
        As in :func:`mass_matrix`.
    a_r_i : array_like, shape (3, 3)
        ``^A R_I``.
    dv_r, v, v_r : array_like, shape (6,)
        Required acceleration, actual velocity, required velocity, all in {A}.

    Returns
    -------
    ndarray, shape (6,)
    """
    v6 = _vec(v, 6, "v")
    m_a, c_a, g_a = rigid_body_matrices(mass_kg, com_m, inertia_a, v6[3:], a_r_i, g=g)
    return net_force(m_a, c_a, g_a, dv_r, v_r)


# --------------------------------------------------------------------------
# 2-DOF regressor and parameter vector (Sec. 5.5.2)
# --------------------------------------------------------------------------
def regressor_2dof(
    dv_r: ArrayLike, v: ArrayLike, v_r: ArrayLike, g_a: ArrayLike
) -> NDArray[np.float64]:
    """2-DOF regressor matrix ``Y_A`` of eq. 5.91-5.102 (6×6, not 6×13).

    ``Y_A Θ_A`` (with Θ_A of :func:`theta_2dof`) equals the right-hand side of
    eq. 3.13 *exactly* (all six rows) when the motion is planar
    (``V(3) = V(4) = V(5) = 0`` for ``V``, ``V_r`` and ``dV_r``), the centre of
    mass lies in the plane (r_z = 0) and z is a principal axis of the
    inertia (I_xz = I_yz = 0).  See :func:`regressor_feedforward`.

    Correction to the printed text: eq. 5.95 reads
    ``y(2,1) = dV_r(2) - V(6) V_r(1) + g(2)``; eq. 3.11 (``C11 = m(ω×)``)
    gives ``+ V(6) V_r(1)``, since ``ω ẑ × [v1, v2, 0] = [-ω v2, ω v1, 0]``
    (eq. 5.92 carries the correct ``- V(6) V_r(2)``).  The ``+`` is used here
    and the tests confirm it against eq. 3.13.

    Parameters
    ----------
    dv_r : array_like, shape (6,)
        ``d/dt(^A V_r)`` ([m/s²; rad/s²]).
    v : array_like, shape (6,)
        ``^A V``; only ``V(6) = ω_z`` enters.
    v_r : array_like, shape (6,)
        ``^A V_r`` ([m/s; rad/s]).
    g_a : array_like, shape (3,)
        ``^A g = ^A R_I g`` (m/s²), see :func:`gravity_in_frame`.

    Returns
    -------
    ndarray, shape (6, 6)
        Rows ``[f_x, f_y, f_z, m_x, m_y, m_z]``; rows 3-5 are zero.
    """
    a = _vec(dv_r, 6, "dv_r")
    w = _vec(v, 6, "v")[5]
    vr = _vec(v_r, 6, "v_r")
    ga = _vec(g_a, 3, "g_a")
    y = np.zeros((6, 6))
    y[0, 0] = a[0] - w * vr[1] + ga[0]  # 5.92
    y[0, 1] = -w * vr[5]  # 5.93
    y[0, 2] = -a[5]  # 5.94
    y[1, 0] = a[1] + w * vr[0] + ga[1]  # 5.95 (sign corrected, see docstring)
    y[1, 1] = a[5]  # 5.96
    y[1, 2] = -w * vr[5]  # 5.97
    y[5, 1] = y[1, 0]  # 5.98
    y[5, 2] = -y[0, 0]  # 5.99
    y[5, 3] = y[1, 1]  # 5.100
    y[5, 4] = -y[0, 2]  # 5.101
    y[5, 5] = a[5]  # 5.102
    return y


def theta_2dof(mass_kg: float, com_x_m: float, com_y_m: float, izz_com_kg_m2: float) -> NDArray[np.float64]:
    """2-DOF parameter vector ``Θ_A`` of eq. 5.103.

    ``Θ_A = [m, m r_x, m r_y, m r_x², m r_y², I_zz]``.

    ``Θ_A(6)`` is the moment of inertia about the **centre of mass** (the z
    element of ``I_A`` of eq. 3.10, as Table 6.1 lists it): the parallel-axis
    part ``m (r_x² + r_y²)`` is carried by ``Θ_A(4) + Θ_A(5)`` through
    ``y(6,4) = y(6,5) = y(6,6) = dV_r(6)``.  Using the inertia about the frame
    origin would count ``m |r|²`` twice.

    Parameters
    ----------
    mass_kg : float
        m_A (kg), > 0.
    com_x_m, com_y_m : float
        ``^A r_m``: frame origin to centre of mass, in {A} (m).
    izz_com_kg_m2 : float
        I_zz about the centre of mass (kg m²), >= 0.

    Returns
    -------
    ndarray, shape (6,)
        Units [kg, kg m, kg m, kg m², kg m², kg m²].
    """
    if not mass_kg > 0.0:
        raise ValueError(f"mass_kg must be > 0, got {mass_kg!r}")
    if not izz_com_kg_m2 >= 0.0:
        raise ValueError(f"izz_com_kg_m2 must be >= 0, got {izz_com_kg_m2!r}")
    m, rx, ry = float(mass_kg), float(com_x_m), float(com_y_m)
    return np.array([m, m * rx, m * ry, m * rx * rx, m * ry * ry, float(izz_com_kg_m2)])


def theta_2dof_from_params(body: RigidBodyParams) -> NDArray[np.float64]:
    """``Θ_A`` (eq. 5.103) from a Table 6.1 row (:class:`params.RigidBodyParams`)."""
    return theta_2dof(body.mass_kg, body.com_x_m, body.com_y_m, body.izz_kg_m2)


# --------------------------------------------------------------------------
# Virtual power flow (Sec. 3.6.3)
# --------------------------------------------------------------------------
def virtual_power_flow(v_r: ArrayLike, v: ArrayLike, f_r: ArrayLike, f: ArrayLike) -> float:
    """Virtual power flow ``p_A = (^A V_r - ^A V)^T (^A F_r - ^A F)``, eq. 3.16.

    The printed "``)^T - (``" between the two factors is a typo for the inner
    product (Definition 3.6).  For frames on one rigid body, with vectors
    related by eq. 3.3-3.4 / 3.17-3.18, ``p_A = p_B`` (eq. 3.19).

    Parameters
    ----------
    v_r, v : array_like, shape (6,)
        Required and actual velocity in {A} ([m/s; rad/s]).
    f_r, f : array_like, shape (6,)
        Required and actual force/moment in {A} ([N; N m]).

    Returns
    -------
    float
        Power (W).
    """
    dv = _vec(v_r, 6, "v_r") - _vec(v, 6, "v")
    df = _vec(f_r, 6, "f_r") - _vec(f, 6, "f")
    return float(dv @ df)


# --------------------------------------------------------------------------
# Planar <-> spatial helpers
# --------------------------------------------------------------------------
def embed_planar(p: ArrayLike) -> NDArray[np.float64]:
    """6-vector ``[p0, p1, 0, 0, 0, p2]`` from a planar 3-vector ``[x, y, z-rot]``."""
    p3 = _vec(p, 3, "p")
    out = np.zeros(6)
    out[0], out[1], out[5] = p3
    return out


def project_planar(v: ArrayLike) -> NDArray[np.float64]:
    """Planar 3-vector ``[V(1), V(2), V(6)]`` of a 6-vector (no check of the rest)."""
    return _vec(v, 6, "v")[list(_PLANAR_INDEX)]
