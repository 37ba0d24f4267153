"""The KUKA 361 as the VDC sees it: frames {B_k}, {C}, {O}, the parameter vectors, forward kinematics.

Frames (seed 002 Sec. 2).  ``systems.kuka.params`` gives each link frame
{L_k} (identity orientation at q = 0, joint k through its origin along
``axis``).  VDC wants {B_k} with its z along joint k (seed 002: "Frame B_k is
fixed to the kth link with its Z axis along the kth joint"), so
{B_k} = {L_k} turned by a fixed ``R_k`` with ``R_k e_z = axis_k``; since
``Rot(axis_k, q) R_k = R_k R_z(q)``, joint k is a z rotation of {B_k} and

    ^{B_{k−1}}R_{B_k}(q_k) = R_{k−1}ᵀ R_k R_z(q_k),   ^{B_{k−1}}r = R_{k−1}ᵀ pos_k

(:class:`vdc.subsystems.open_chain.OpenChainGeometry`; {B_0} = the base, R_0 = I).
The link's 13-vector θ (seed 002 eq. 12, corrected: 13 entries, the printed
second ``m r_z`` dropped; :func:`vdc.subsystems.rigid_body.theta_from_inertia`)
is written in {B_k}: ``r_B = R_kᵀ r_L``, ``I_B = R_kᵀ I_L R_k``.

{C} is the wrist sensor's frame (the end-effector frame of the model: at
``EndEffectorParams.pos_m`` in link 6, link 6's axes).  {O} is fixed to the
end-effector (seed 002: "a frame O is fixed to the end-effector") with its
origin at the centre of the ball circle in the plane of the balls' lowest
points (so that the contact moments about it are those of the balls'
normal forces alone) and axes that coincide with the plate's nominal
axes at the task's start pose up to a tilt: z_O = −z_C when the tool points
at the plate (the plate's outward normal), x_O the projection of the plate's
x.  Then the paper's constant T and Y_f (Sec. 4) are those of {O} whenever
{O} is aligned with the plate.

No MuJoCo import.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from vdc.spatial import u_matrix
from vdc.subsystems import open_chain as oc
from vdc.subsystems import rigid_body as rb

__all__ = ["KukaKinematics", "axis_frame"]


def axis_frame(axis) -> NDArray[np.float64]:
    """A rotation ``R`` with ``R e_z = axis`` (unit), its x the projection of e_x (or e_y) orthogonal to it."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    e = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = e - (e @ a) * a
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(a, x), a])


def _rotate_inertia(rot, inertia6):
    xx, yy, zz, xy, xz, yz = inertia6
    ten = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    t = rot.T @ ten @ rot
    return (t[0, 0], t[1, 1], t[2, 2], t[0, 1], t[0, 2], t[1, 2])


@dataclass(frozen=True)
class KukaKinematics:
    """Geometry and exact parameter vectors of the arm and its end-effector in VDC frames.

    Build it with :meth:`from_params`.

    Attributes
    ----------
    geometry : OpenChainGeometry
        ``^{B_{k−1}}U_{B_k}(q)`` of the six joints.
    link_rotations : ndarray, shape (6, 3, 3)
        ``R_k`` ({B_k} in {L_k}).
    link_thetas : ndarray, shape (6, 13)
        θ of each link in {B_k} (seed 002 eq. 12).
    object_theta : ndarray, shape (13,)
        θ_O of the end-effector in {O} (eq. 12).
    u_b6_c, u_c_o : ndarray, shape (6, 6)
        ``^{B_6}U_C`` and ``^C U_O`` (eq. 3.5).
    r_c_o : ndarray, shape (3, 3)
        ``^C R_O``.
    gravity_m_s2 : float
    """

    geometry: oc.OpenChainGeometry
    link_rotations: np.ndarray
    link_thetas: np.ndarray
    object_theta: np.ndarray
    u_b6_c: np.ndarray
    u_c_o: np.ndarray
    r_c_o: np.ndarray
    p_c_o: np.ndarray
    gravity_m_s2: float

    @classmethod
    def from_params(cls, params, start_q_rad, plate_rotation) -> "KukaKinematics":
        """From ``systems.kuka.params.KukaParams``, the start pose and the plate's believed ``^W R_P``."""
        rots = np.array([axis_frame(link.axis) for link in params.links])
        prev = np.eye(3)
        offsets, r0s, thetas = [], [], []
        for link, rk in zip(params.links, rots):
            offsets.append(prev.T @ np.asarray(link.pos_m))
            r0s.append(prev.T @ rk)
            com_b = rk.T @ np.asarray(link.com_m)
            thetas.append(rb.theta_from_inertia(link.mass_kg, com_b, _rotate_inertia(rk, link.inertia_kg_m2)))
            prev = rk
        geo = oc.OpenChainGeometry(tuple(map(tuple, offsets)), tuple(r.tolist() for r in r0s))
        ee = params.end_effector
        r6 = rots[5]
        u_b6_c = u_matrix(r6.T, r6.T @ np.asarray(ee.pos_m))
        # {O}: from the start pose's {C} in the believed plate frame
        kin0 = cls(geo, rots, np.array(thetas), np.zeros(13), u_b6_c, np.eye(6), np.eye(3), np.zeros(3),
                   float(params.gravity_m_s2))
        r_wc, _ = kin0.pose_c(np.asarray(start_q_rad, dtype=float))
        r_pc = np.asarray(plate_rotation, dtype=float).T @ r_wc
        down = r_pc[2, 2] < 0.0  # the tool's z points into the plate
        r_co0 = np.diag([1.0, -1.0, -1.0]) if down else np.eye(3)
        r_po = r_pc @ r_co0
        yaw = math.atan2(r_po[1, 0], r_po[0, 0])
        c, s = math.cos(yaw), math.sin(yaw)
        r_co = r_co0 @ np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        z_low = ee.ball_center_z_m + (ee.ball_radius_m if down else -ee.ball_radius_m)
        p_c_o = np.array([0.0, 0.0, z_low])
        com_o = r_co.T @ (np.asarray(ee.com_m) - p_c_o)
        theta_o = rb.theta_from_inertia(ee.mass_kg, com_o, _rotate_inertia(r_co, ee.inertia_kg_m2))
        return cls(geo, rots, np.array(thetas), theta_o, u_b6_c, u_matrix(r_co, p_c_o), r_co, p_c_o,
                   float(params.gravity_m_s2))

    @property
    def u_b6_o(self) -> NDArray[np.float64]:
        """``^{B_6}U_O = ^{B_6}U_C ^C U_O``."""
        return self.u_b6_c @ self.u_c_o

    def transforms(self, q_rad) -> NDArray[np.float64]:
        """``^{B_{k−1}}U_{B_k}(q_k)``, shape (6, 6, 6)."""
        return oc.link_transforms(np.asarray(self.geometry.offsets_m), np.asarray(self.geometry.rotations),
                                  np.asarray(q_rad, dtype=float))

    def link_poses(self, q_rad) -> list[tuple[NDArray, NDArray]]:
        """``(^W R_{B_k}, ^W p_{B_k})`` of the six link frames."""
        out = []
        r, p = np.eye(3), np.zeros(3)
        offs, r0 = np.asarray(self.geometry.offsets_m), np.asarray(self.geometry.rotations)
        for k, q in enumerate(np.asarray(q_rad, dtype=float)):
            p = p + r @ offs[k]
            c, s = math.cos(q), math.sin(q)
            r = r @ r0[k] @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            out.append((r, p))
        return out

    def pose_c(self, q_rad) -> tuple[NDArray, NDArray]:
        """``(^W R_C, ^W p_C)``: the sensor frame in the world."""
        r6, p6 = self.link_poses(q_rad)[-1]
        u = self.u_b6_c
        r_6c = u[:3, :3]
        # u_matrix(R, r): lower-left block (r×) R; recover r from it
        s = u[3:, :3] @ r_6c.T
        p_6c = np.array([s[2, 1], s[0, 2], s[1, 0]])
        return r6 @ r_6c, p6 + r6 @ p_6c

    def pose_o(self, q_rad) -> tuple[NDArray, NDArray]:
        """``(^W R_O, ^W p_O)``: the object frame in the world."""
        r_c, p_c = self.pose_c(q_rad)
        return r_c @ self.r_c_o, p_c + r_c @ self.p_c_o

    def gravity_base(self) -> NDArray[np.float64]:
        """Opposite of gravity in {B_0} (m/s²)."""
        return np.array([0.0, 0.0, self.gravity_m_s2])
