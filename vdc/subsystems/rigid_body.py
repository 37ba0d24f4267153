"""Spatial rigid body of VDC: 13-parameter regressor, required net force, cutting points.

A rigid body with frame {A} fixed to it (seed 001 eq. 5-7; seed 002 eq. 1, 8-13):

    M_A d/dt(^A V) + C_A(^A ω) ^A V + G_A = ^A F*                    (seed 001 eq. 5)
    Y_A θ_A = M_A d/dt(^A V_r) + C_A(^A ω) ^A V_r + G_A               (seed 001 eq. 6, seed 002 eq. 10)
    ^A F*_r = Y_A θ̂_A + K_A (^A V_r − ^A V)                          (seed 001 eq. 7, seed 002 eq. 8-9)

with ``M_A``, ``C_A``, ``G_A`` exactly those of :mod:`vdc.spatial`
(:func:`~vdc.spatial.mass_matrix`, :func:`~vdc.spatial.coriolis_matrix`,
:func:`~vdc.spatial.gravity_vector`; thesis eq. 3.9-3.12) — in particular
``C_A`` is the skew-symmetric form evaluated at the *actual* ``^A ω`` and
multiplying the *required* ``^A V_r``.  Vectors are ``[linear; angular]``,
velocities in [m/s; rad/s], forces in [N; N m] about the origin of {A}, all
expressed in {A}.  ``^A g`` is the vector *opposite* to the gravitational
acceleration, in {A} (m/s²; ``G_A`` supports the weight, eq. 3.12).

The parameter vector (seed 002 eq. 12, corrected)
-------------------------------------------------
Printed with 14 entries, ``m r_z`` twice; the 13 entries of
``θ_A ∈ R^13`` (as the text states) are

    θ = [m, m r_x, m r_y, m r_z, m r_x², m r_y², m r_z²,
         m r_x r_y − I_xy, m r_x r_z − I_xz, m r_y r_z − I_yz, I_xx, I_yy, I_zz]

(units kg, kg m ×3, kg m² ×9), where ``r`` is the centre of mass in {A} and
``I_..`` are the elements of the inertia *tensor* about the centre of mass in
the axes of {A} (``I_xy = −∫ x y dm``, MuJoCo's ``fullinertia`` convention).
``I_xy`` and ``m r_x r_y`` enter ``M_A`` and ``C_A`` only as this difference
(the columns of the two are opposite), the diagonal ones separately (the
``m (ω·r)(r×)`` part of ``C_A``), hence 13 and not 10 entries.

Planar reduction
----------------
For motion in the xy-plane (``v_z = ω_x = ω_y = 0`` in ``V``, ``V_r``,
``dV_r``, ``g_z = 0``) rows (1, 2, 6) of ``Y_A`` restricted to the columns
:data:`PLANAR_COLUMNS` are the planar regressor of :func:`vdc.planar.regressor`
(thesis eq. 5.91-5.102) and the other columns of those rows are zero;
:func:`planar_theta` maps θ to the planar 6 of :func:`vdc.planar.theta_vector`.

Cutting points
--------------
A body's net force is the resultant of the forces at its cutting points:
``^A F* = Σ_i s_i ^A U_{C_i} ^{C_i} F`` with ``s_i = +1`` at a *driven* cut
(the force is exerted toward the body) and ``−1`` at a *driving* cut (the body
exerts it on the next subsystem); likewise for the required forces (the load
distribution).  Then (seed 001 Def. 4-5, thesis eq. 3.16-3.19)

    (^A V_r − ^A V)^T (^A F*_r − ^A F*) = Σ_i s_i p_{C_i},   p_C = (^C V_r − ^C V)^T (^C F_r − ^C F),

which :func:`cut_power_flows` and :func:`net_force_at_cuts` evaluate.

As a node of a :class:`vdc.graph.Graph` a rigid body is a
:class:`vdc.subsystems.rigid_object.RigidObject`; this module gives its net force.

No mujoco import; numpy only, no validation in the per-sample functions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from vdc.spatial import virtual_power_flow

__all__ = [
    "N_THETA",
    "PLANAR_COLUMNS",
    "PLANAR_ROWS",
    "SpatialBodyLaw",
    "SpatialBodyParams",
    "adaptation_drive",
    "cut_power_flows",
    "cut_velocities",
    "inertia_tensor",
    "model_force",
    "net_force_at_cuts",
    "planar_theta",
    "regressor",
    "required_net_force",
    "theta_from_inertia",
    "theta_vector",
]

#: Length of θ_A (seed 002 eq. 12 without its repeated ``m r_z``).
N_THETA = 13
#: Rows (f_x, f_y, m_z) of ``Y_A`` that the planar regressor keeps (0-based).
PLANAR_ROWS = (0, 1, 5)
#: Columns of θ_A that form the planar θ (m, m r_x, m r_y, m r_x², m r_y², I_zz).
PLANAR_COLUMNS = (0, 1, 2, 4, 5, 12)


@dataclass(frozen=True)
class SpatialBodyParams:
    """Mass properties of one rigid body in its frame {A}.

    Attributes
    ----------
    mass_kg : float
        m (kg), > 0.
    com_m : tuple of 3 float
        ``^A r``: origin of {A} to the centre of mass, in {A} (m).
    inertia_com_kg_m2 : tuple of 6 float
        ``(I_xx, I_yy, I_zz, I_xy, I_xz, I_yz)``: inertia tensor about the
        centre of mass in the axes of {A} (kg m²), tensor elements
        (``I_xy = −∫ x y dm``); must be positive definite and satisfy the
        triangle inequalities of its principal moments.
    """

    mass_kg: float
    com_m: tuple[float, float, float]
    inertia_com_kg_m2: tuple[float, float, float, float, float, float]

    def __post_init__(self) -> None:
        if isinstance(self.mass_kg, bool) or not (isinstance(self.mass_kg, (int, float))
                                                  and math.isfinite(self.mass_kg) and self.mass_kg > 0.0):
            raise ValueError(f"mass_kg must be a finite number > 0, got {self.mass_kg!r}")
        com = tuple(float(c) for c in self.com_m)
        if len(com) != 3 or not all(math.isfinite(c) for c in com):
            raise ValueError(f"com_m must be 3 finite numbers (m), got {self.com_m!r}")
        ine = tuple(float(c) for c in self.inertia_com_kg_m2)
        if len(ine) != 6 or not all(math.isfinite(c) for c in ine):
            raise ValueError(f"inertia_com_kg_m2 must be 6 finite numbers (kg m²), got {self.inertia_com_kg_m2!r}")
        object.__setattr__(self, "com_m", com)
        object.__setattr__(self, "inertia_com_kg_m2", ine)
        eig = np.linalg.eigvalsh(inertia_tensor(ine))
        tol = 1e-12 * max(abs(eig[-1]), 1e-300)
        if not (eig[0] > 0.0 and eig[0] + eig[1] >= eig[2] - tol):
            raise ValueError(
                f"inertia_com_kg_m2 {self.inertia_com_kg_m2!r} is not a physical inertia "
                f"(principal moments {tuple(eig)} kg m² must be > 0 and satisfy the triangle inequality)"
            )


def inertia_tensor(inertia_com_kg_m2: ArrayLike) -> NDArray[np.float64]:
    """3×3 symmetric tensor (kg m²) from ``(I_xx, I_yy, I_zz, I_xy, I_xz, I_yz)``."""
    xx, yy, zz, xy, xz, yz = (float(c) for c in inertia_com_kg_m2)
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def theta_from_inertia(mass_kg: float, com_m: ArrayLike, inertia_com_kg_m2: ArrayLike) -> NDArray[np.float64]:
    """θ_A of seed 002 eq. 12 (13 entries, the printed repeat of ``m r_z`` dropped).

    Parameters
    ----------
    mass_kg : float
        m (kg).
    com_m : array_like, shape (3,)
        Centre of mass in {A} (m).
    inertia_com_kg_m2 : array_like, shape (6,)
        ``(I_xx, I_yy, I_zz, I_xy, I_xz, I_yz)`` about the centre of mass, axes of {A} (kg m²).

    Returns
    -------
    ndarray, shape (13,)
        ``[m, m r_x, m r_y, m r_z, m r_x², m r_y², m r_z², m r_x r_y − I_xy,
        m r_x r_z − I_xz, m r_y r_z − I_yz, I_xx, I_yy, I_zz]``
        (kg, kg m ×3, kg m² ×9).
    """
    m = float(mass_kg)
    rx, ry, rz = (float(c) for c in com_m)
    xx, yy, zz, xy, xz, yz = (float(c) for c in inertia_com_kg_m2)
    return np.array([
        m, m * rx, m * ry, m * rz,
        m * rx * rx, m * ry * ry, m * rz * rz,
        m * rx * ry - xy, m * rx * rz - xz, m * ry * rz - yz,
        xx, yy, zz,
    ])


def theta_vector(body: SpatialBodyParams) -> NDArray[np.float64]:
    """θ_A (seed 002 eq. 12, 13 entries) of a :class:`SpatialBodyParams`."""
    return theta_from_inertia(body.mass_kg, body.com_m, body.inertia_com_kg_m2)


def planar_theta(theta: ArrayLike) -> tuple[float, float, float, float, float, float]:
    """The planar θ of :func:`vdc.planar.theta_vector` from the spatial 13.

    ``(m, m r_x, m r_y, m r_x², m r_y², I_zz)`` = entries :data:`PLANAR_COLUMNS`
    of θ_A; with it, ``vdc.planar.regressor`` is rows :data:`PLANAR_ROWS` of
    :func:`regressor` on planar inputs (module docstring).
    """
    t = np.asarray(theta, dtype=float)
    if t.shape != (N_THETA,):
        raise ValueError(f"theta must have shape ({N_THETA},), got {t.shape}")
    return tuple(float(t[i]) for i in PLANAR_COLUMNS)  # type: ignore[return-value]


def regressor(dv_r: NDArray[np.float64], v: NDArray[np.float64], v_r: NDArray[np.float64],
              g_a: NDArray[np.float64]) -> NDArray[np.float64]:
    """``Y_A`` (6×13) with ``Y_A θ_A = M_A dV_r/dt + C_A(ω) V_r + G_A`` (seed 002 eq. 10, 12).

    Written out from thesis eq. 3.9-3.12 with ``h = m r``, ``P = m r rᵀ``:
    force rows ``m (a + ω×v_r + g) + α×h + ω×(ω_r×h)``; moment rows
    ``h×(a + ω×v_r + g) + (tr P I − P) α + m(ω·r)(r×ω_r) + I(α + ω×ω_r) + ω×(I ω_r)``,
    where ``a, α`` are the linear/angular parts of ``dV_r``, ``v_r, ω_r`` those
    of ``V_r`` and ``ω`` the actual angular velocity.

    Parameters
    ----------
    dv_r : ndarray, shape (6,)
        ``d/dt(^A V_r)`` ([m/s²; rad/s²]).
    v : ndarray, shape (6,)
        ``^A V``; only ``ω = v[3:]`` enters (rad/s).
    v_r : ndarray, shape (6,)
        ``^A V_r`` ([m/s; rad/s]).
    g_a : ndarray, shape (3,)
        ``^A g``: opposite of the gravitational acceleration, in {A} (m/s²).

    Returns
    -------
    ndarray, shape (6, 13)
        Columns in the order of :func:`theta_from_inertia`.
    """
    ax, ay, az, alx, aly, alz = dv_r[0], dv_r[1], dv_r[2], dv_r[3], dv_r[4], dv_r[5]
    wx, wy, wz = v[3], v[4], v[5]
    ux, uy, uz, qx, qy, qz = v_r[0], v_r[1], v_r[2], v_r[3], v_r[4], v_r[5]  # q = ω_r
    # b = a + ω × v_r + g
    bx = ax + wy * uz - wz * uy + g_a[0]
    by = ay + wz * ux - wx * uz + g_a[1]
    bz = az + wx * uy - wy * ux + g_a[2]
    # β = α + ω × ω_r
    btx = alx + wy * qz - wz * qy
    bty = aly + wz * qx - wx * qz
    btz = alz + wx * qy - wy * qx
    wd = wx * qx + wy * qy + wz * qz
    y = np.zeros((6, N_THETA))
    # column m (force rows)
    y[0, 0], y[1, 0], y[2, 0] = bx, by, bz
    # columns h = m r, force rows: S = (α×) + (ω×)(ω_r×), (ω×)(ω_r×) = ω_r ωᵀ − (ω·ω_r) I
    y[0, 1], y[0, 2], y[0, 3] = qx * wx - wd, -alz + qx * wy, aly + qx * wz
    y[1, 1], y[1, 2], y[1, 3] = alz + qy * wx, qy * wy - wd, -alx + qy * wz
    y[2, 1], y[2, 2], y[2, 3] = -aly + qz * wx, alx + qz * wy, qz * wz - wd
    # columns h, moment rows: −(b×)
    y[3, 2], y[3, 3] = bz, -by
    y[4, 1], y[4, 3] = -bz, bx
    y[5, 1], y[5, 2] = by, -bx
    # columns m r_k², moment rows: α − α_k e_k + ω_k (e_k × ω_r)
    # (e_x×ω_r = (0, −q_z, q_y); e_y×ω_r = (q_z, 0, −q_x); e_z×ω_r = (−q_y, q_x, 0))
    y[4, 4], y[5, 4] = aly - wx * qz, alz + wx * qy
    y[3, 5], y[5, 5] = alx + wy * qz, alz - wy * qx
    y[3, 6], y[4, 6] = alx - wz * qy, aly + wz * qx
    # columns m r_i r_j − I_ij, moment rows: −(e_i α_j + e_j α_i) + ω_i (e_j×ω_r) + ω_j (e_i×ω_r)
    y[3, 7], y[4, 7], y[5, 7] = -aly + wx * qz, -alx - wy * qz, -wx * qx + wy * qy
    y[3, 8], y[4, 8], y[5, 8] = -alz - wx * qy, wx * qx - wz * qz, -alx + wz * qy
    y[3, 9], y[4, 9], y[5, 9] = -wy * qy + wz * qz, -alz + wy * qx, -aly - wz * qx
    # columns I_kk, moment rows: β_k e_k + ω_r,k (ω × e_k)
    # (ω×e_x = (0, ω_z, −ω_y); ω×e_y = (−ω_z, 0, ω_x); ω×e_z = (ω_y, −ω_x, 0))
    y[3, 10], y[4, 10], y[5, 10] = btx, qx * wz, -qx * wy
    y[3, 11], y[4, 11], y[5, 11] = -qy * wz, bty, qy * wx
    y[3, 12], y[4, 12], y[5, 12] = qz * wy, -qz * wx, btz
    return y


def model_force(dv_r: NDArray[np.float64], v: NDArray[np.float64], v_r: NDArray[np.float64],
                g_a: NDArray[np.float64], theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """``Y_A θ`` (seed 002 eq. 10), shape (6,), [N; N m] in {A}; arguments as :func:`regressor`."""
    return regressor(dv_r, v, v_r, g_a) @ theta


def required_net_force(dv_r: NDArray[np.float64], v: NDArray[np.float64], v_r: NDArray[np.float64],
                       g_a: NDArray[np.float64], theta_hat: NDArray[np.float64],
                       gain: NDArray[np.float64]) -> NDArray[np.float64]:
    """``^A F*_r = Y_A θ̂_A + K_A (^A V_r − ^A V)``, seed 001 eq. 7 (seed 002 eq. 8-9 for a link).

    Parameters
    ----------
    dv_r, v, v_r, g_a
        As in :func:`regressor`.
    theta_hat : ndarray, shape (13,)
        Estimate θ̂_A (units of :func:`theta_from_inertia`).
    gain : ndarray, shape (6, 6)
        ``K_A``, positive definite ([N s/m, ...; N m s/rad]).

    Returns
    -------
    ndarray, shape (6,)
        ``^A F*_r`` ([N; N m]) in {A}.
    """
    return regressor(dv_r, v, v_r, g_a) @ theta_hat + gain @ (v_r - v)


def adaptation_drive(y: NDArray[np.float64], v_r: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
    """``s_A = Y_Aᵀ (^A V_r − ^A V)``, shape (13,): what drives each θ̂ (seed 001 after eq. 29; seed 002 eq. 13).

    Feed it to :func:`vdc.adaptation.projection_step` element by element.
    """
    return y.T @ (v_r - v)


def net_force_at_cuts(u_cuts: NDArray[np.float64], f_cuts: NDArray[np.float64],
                      signs: NDArray[np.float64]) -> NDArray[np.float64]:
    """``^A F = Σ_i s_i ^A U_{C_i} ^{C_i} F`` (the force resultant, thesis eq. 3.4).

    Parameters
    ----------
    u_cuts : ndarray, shape (k, 6, 6)
        ``^A U_{C_i}`` of each cutting-point frame (eq. 3.5).
    f_cuts : ndarray, shape (k, 6)
        ``^{C_i} F`` in the cut frames ([N; N m]), in the cut's direction.
    signs : ndarray, shape (k,)
        +1 at a driven cut (force exerted toward the body), −1 at a driving cut.

    Returns
    -------
    ndarray, shape (6,)
        Net force on the body in {A} ([N; N m]).
    """
    out = np.zeros(6)
    for i in range(u_cuts.shape[0]):
        out += signs[i] * (u_cuts[i] @ f_cuts[i])
    return out


def cut_velocities(u_cuts: NDArray[np.float64], v_a: NDArray[np.float64]) -> NDArray[np.float64]:
    """``^{C_i} V = ^A U_{C_i}ᵀ ^A V`` for each cut (thesis eq. 3.3), shape (k, 6)."""
    out = np.empty((u_cuts.shape[0], 6))
    for i in range(u_cuts.shape[0]):
        out[i] = u_cuts[i].T @ v_a
    return out


def cut_power_flows(u_cuts: NDArray[np.float64], v_r: NDArray[np.float64], v: NDArray[np.float64],
                    f_r_cuts: NDArray[np.float64], f_cuts: NDArray[np.float64]) -> NDArray[np.float64]:
    """Virtual power flow ``p_{C_i}`` at each cutting point (seed 001 Def. 4, thesis eq. 3.16), W.

    Parameters
    ----------
    u_cuts : ndarray, shape (k, 6, 6)
        ``^A U_{C_i}``.
    v_r, v : ndarray, shape (6,)
        Required and actual velocity of the body in {A} ([m/s; rad/s]).
    f_r_cuts, f_cuts : ndarray, shape (k, 6)
        Required and actual forces at the cuts, in the cut frames ([N; N m]).

    Returns
    -------
    ndarray, shape (k,)
        ``(^C V_r − ^C V)ᵀ (^C F_r − ^C F)`` per cut; ``Σ s_i p_i`` equals
        ``(^A V_r − ^A V)ᵀ (^A F*_r − ^A F*)`` of the resultants (module docstring).
    """
    vr_c = cut_velocities(u_cuts, v_r)
    v_c = cut_velocities(u_cuts, v)
    return np.array([virtual_power_flow(vr_c[i], v_c[i], f_r_cuts[i], f_cuts[i]) for i in range(u_cuts.shape[0])])


class SpatialBodyLaw:
    """One spatial rigid body's law in :class:`vdc.assembly.GraphVDC` (the :class:`vdc.assembly.BodyLaw`
    protocol): ``^A F*_r = Y_A θ̂_A + K_A (^A V_r − ^A V)`` (seed 001 eq. 7, seed 002 eq. 8-13), its drive
    ``s_A = Y_Aᵀ (^A V_r − ^A V)`` and the "actual" ``^A F* = Y_A(dV, V, V) θ̂_A`` on the measured motion.

    ``d/dt ^A V_r`` (and ``d/dt ^A V``) by a first-order-filtered backward difference of the samples (zero
    at the first), as :class:`vdc.subsystems.rigid_object.PlanarBodyLaw`; ``^A g`` from the frame's
    rotation ``^I R_A`` and the inertial up vector.

    Parameters
    ----------
    name : str
        The body (the key of its net force in the graph's sample).
    frame : str
        Its frame {A}; the wiring's state gives ``v_r[frame]``, ``v[frame]`` (6-vectors, [m/s; rad/s] in
        {A}) and ``rotations[frame]`` (``^I R_A``, 3×3).
    adapter : vdc.adaptation.ProjectionAdapter
        Its 13 parameters θ_A in the order of :func:`theta_from_inertia` (nominal values, bounds, gains).
    gain : float or array_like (6, 6)
        ``K_A`` ([N s/m; N m s/rad]); a float is ``k I``.
    accel_filter_s : float
        Time constant of the filtered derivatives (s), ≥ 0 (0: the plain backward difference).
    sample_time_s : float
    up_m_s2 : array_like (3,)
        The inertial vector opposite to the gravitational acceleration (m/s²), default ``(0, 0, 9.81)``.
    """

    def __init__(self, name: str, frame: str, adapter, *, gain, accel_filter_s: float, sample_time_s: float,
                 up_m_s2=(0.0, 0.0, 9.81)) -> None:
        if len(adapter.values) != N_THETA:
            raise ValueError(f"adapter must hold the {N_THETA} parameters of seed 002 eq. 12, got "
                             f"{len(adapter.values)}")
        k = np.asarray(gain, dtype=float)
        k = k * np.eye(6) if k.ndim == 0 else k
        if k.shape != (6, 6) or not np.all(np.isfinite(k)):
            raise ValueError(f"gain must be a finite float or a 6×6 matrix, got {gain!r}")
        dt, tau = float(sample_time_s), float(accel_filter_s)
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError(f"sample_time_s must be a finite number > 0, got {sample_time_s!r}")
        if not (math.isfinite(tau) and tau >= 0.0):
            raise ValueError(f"accel_filter_s must be a finite number >= 0, got {accel_filter_s!r}")
        self.name, self.frame, self.adapter = name, frame, adapter
        self.gain, self.dt, self.accel_filter_s = k, dt, tau
        self.up = np.asarray(up_m_s2, dtype=float)
        self.reset()

    def reset(self) -> None:
        """Nominal parameters, no previous sample."""
        self.adapter.reset()
        self._vr_prev = self._v_prev = None
        self._dvr = np.zeros(6)
        self._dv = np.zeros(6)

    def _derivative(self, old, prev, now):
        if prev is None:
            return np.zeros(6)
        a = self.dt / (self.accel_filter_s + self.dt)
        return old + a * ((now - prev) / self.dt - old)

    def net_forces(self, rotation, v_r, v, *, actual: bool = True):
        """``(^A F*_r, s_A, ^A F*)`` at this sample (the last None unless ``actual``); ``rotation`` is
        ``^I R_A``, ``v_r``, ``v`` the required and measured ``^A V``."""
        v_r, v = np.asarray(v_r, dtype=float), np.asarray(v, dtype=float)
        g_a = np.asarray(rotation, dtype=float).T @ self.up
        self._dvr = dvr = self._derivative(self._dvr, self._vr_prev, v_r)
        th = np.asarray(self.adapter.values, dtype=float)
        y = regressor(dvr, v, v_r, g_a)
        err = v_r - v
        net_r = y @ th + self.gain @ err
        drive = tuple(float(x) for x in adaptation_drive(y, v_r, v))
        net_a = None
        if actual:
            self._dv = dva = self._derivative(self._dv, self._v_prev, v)
            net_a = model_force(dva, v, v, g_a, th)
        self._vr_prev, self._v_prev = v_r.copy(), v.copy()
        return net_r, drive, net_a

    def sample(self, state, *, actual: bool = True):
        """:meth:`net_forces` at a :class:`vdc.assembly.GraphVDC` state (``rotations``, ``v_r``, ``v``)."""
        f = self.frame
        return self.net_forces(state.rotations[f], state.v_r[f], state.v[f], actual=actual)

    def update(self, drive) -> None:
        """One projection step of θ̂_A driven by ``s_A`` (seed 002 eq. 13 / seed 001 eq. 8)."""
        self.adapter.update(drive)
