"""Base-fixed open chain of rigid links with revolute electric joints (seed 002 eq. 15-21).

Joint ``k = 1..n`` connects link ``k−1`` to link ``k`` (link 0 is the fixed
base); frame {B_k} is fixed to link ``k`` with its z axis along joint ``k``
through its origin (seed 002 Sec. 2).  The transform from {B_{k−1}} to {B_k} is

    ^{B_{k−1}}U_{B_k}(q_k) = u_matrix(R0_k R_z(q_k), r_k)          (thesis eq. 3.5)

with the fixed rotation ``R0_k`` (orientation at ``q_k = 0``) and offset
``r_k`` (origin of {B_{k−1}} to origin of {B_k}, in {B_{k−1}}).  Array index
``k−1`` holds joint/link ``k``.

Forward pass (seed 002 text after eq. 16: "^{B_k}X and ^{B_k}X_r can be
obtained recursively"; seed 001 eq. 3):

    V_k  = U_kᵀ V_{k−1} + z q̇_k,                z = [0, 0, 0, 0, 0, 1]ᵀ
    dV_k = U_kᵀ dV_{k−1} + (d/dt U_kᵀ) V_{k−1} + z q̈_k,
    d/dt U_kᵀ = −q̇_k diag(e_z×, e_z×) U_kᵀ

The same code gives the required ``V_r``, ``dV_r`` from ``q̇_r``, ``q̈_r``;
``d/dt U_kᵀ`` always uses the *actual* ``q̇_k`` (``U`` depends on the actual
``q``), so ``dV_r`` is the exact time derivative of ``V_r``.

Backward pass (seed 002 eq. 17 and the first six rows of Zhu 1997 eq. 34
quoted there):

    F_n = F*_n + F_tip,   F_k = F*_k + ^{B_k}U_{B_{k+1}} F_{k+1}

where ``F_k`` is the force/moment exerted by link ``k−1`` on link ``k`` in
{B_k}, ``F*_k`` the link's (required) net force (:mod:`vdc.subsystems.rigid_body`)
and ``F_tip`` the force the last link exerts on the next subsystem (the
object's ``^C F_r`` of eq. 17) expressed in {B_n}.

Joints (seed 002 eq. 15-21): ``I*_k q̈_k + k_c sign(q̇_k) + k_v q̇_k + d_k = τ_k − z ᵀ F_k``
(eq. 15-16), control ``τ_k = Y_kᴶ θ̂_kᴶ + k_kᴶ (q̇_kr − q̇_k) + zᵀ F_rk`` (eq. 18),
``Y_kᴶ = [q̈_kr, sign(q̇_k), q̇_k, 1]`` (eq. 19), ``θ_kᴶ = [I*_k, k_ck, k_vk, d_k]``
(eq. 20), adapted with ``s = Y_kᴶ (q̇_kr − q̇_k)`` (eq. 21).

As a node of a :class:`vdc.graph.Graph`, each link with the joint at its
base is a :class:`RevoluteLink`: its base cut is the joint's frame on the
upstream link (coincident with {B_k}), so the graph's forward pass is the one
above (velocities only; the accelerations for the net forces come from
:func:`forward_velocities`), its backward pass the one above, and its joint
moment ``zᵀ F_k`` is reported in the pass's extras.

Units: rad, rad/s, rad/s², N m for joints; [m/s; rad/s] and [N; N m] for
6-vectors.  Plain numpy, loops over the links, no validation in the
per-sample functions, no mujoco import.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from vdc.spatial import u_matrix
from vdc.subsystems.rigid_body import required_net_force
from vdc.subsystems.rigid_object import RigidObject

__all__ = [
    "ElectricJointParams",
    "RevoluteLink",
    "OpenChainGeometry",
    "backward_forces",
    "chain_required_torques",
    "forward_velocities",
    "joint_adaptation_drive",
    "joint_regressor",
    "joint_theta",
    "joint_torques",
    "link_gravity",
    "link_transforms",
    "tip_jacobian",
]


@dataclass(frozen=True)
class ElectricJointParams:
    """One electric joint of seed 002 eq. 15-16, 20.

    Attributes
    ----------
    rotor_inertia_kg_m2 : float
        ``I*_k``, equivalent rotational inertia reflected to the joint (kg m²), ≥ 0.
    coulomb_n_m : float
        ``k_ck``, Coulomb friction (N m), ≥ 0.
    viscous_n_m_s_rad : float
        ``k_vk``, viscous friction (N m s/rad), ≥ 0.
    bias_n_m : float
        ``d_k``, constant uncertainty (N m).
    """

    rotor_inertia_kg_m2: float
    coulomb_n_m: float
    viscous_n_m_s_rad: float
    bias_n_m: float = 0.0

    def __post_init__(self) -> None:
        for name in ("rotor_inertia_kg_m2", "coulomb_n_m", "viscous_n_m_s_rad", "bias_n_m"):
            x = getattr(self, name)
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
                raise ValueError(f"{name} must be a finite number, got {x!r}")
            if name != "bias_n_m" and x < 0.0:
                raise ValueError(f"{name} must be >= 0, got {x!r}")


def joint_theta(joint: ElectricJointParams) -> NDArray[np.float64]:
    """``θ_kᴶ = [I*_k, k_ck, k_vk, d_k]`` (seed 002 eq. 20), [kg m², N m, N m s/rad, N m]."""
    return np.array([joint.rotor_inertia_kg_m2, joint.coulomb_n_m, joint.viscous_n_m_s_rad, joint.bias_n_m])


@dataclass(frozen=True)
class OpenChainGeometry:
    """Fixed geometry of an n-joint base-fixed chain (module docstring).

    Attributes
    ----------
    offsets_m : tuple of n (x, y, z)
        ``r_k``: origin of {B_{k−1}} to origin of {B_k}, in {B_{k−1}} (m); {B_0} is the base.
    rotations : tuple of n 3×3 nested tuples
        ``R0_k``: orientation of {B_k} in {B_{k−1}} at ``q_k = 0`` (proper rotations).
    """

    offsets_m: tuple
    rotations: tuple

    def __post_init__(self) -> None:
        off = np.asarray(self.offsets_m, dtype=float)
        rot = np.asarray(self.rotations, dtype=float)
        if off.ndim != 2 or off.shape[1] != 3 or off.shape[0] < 1:
            raise ValueError(f"offsets_m must have shape (n, 3) with n >= 1, got {off.shape}")
        if rot.shape != (off.shape[0], 3, 3):
            raise ValueError(f"rotations must have shape ({off.shape[0]}, 3, 3), got {rot.shape}")
        for k in range(rot.shape[0]):
            err = np.abs(rot[k].T @ rot[k] - np.eye(3)).max()
            if err > 1e-9 or np.linalg.det(rot[k]) < 0.0:
                raise ValueError(f"rotations[{k}] is not a proper rotation (|RᵀR − I| = {err:.3g})")
        object.__setattr__(self, "offsets_m", tuple(tuple(r) for r in off.tolist()))
        object.__setattr__(self, "rotations", tuple(tuple(tuple(row) for row in r) for r in rot.tolist()))

    @property
    def n_joints(self) -> int:
        """Number of joints n."""
        return len(self.offsets_m)

    def transforms(self, q_rad: ArrayLike) -> NDArray[np.float64]:
        """``^{B_{k−1}}U_{B_k}(q_k)`` for all joints, shape (n, 6, 6); see :func:`link_transforms`."""
        q = np.asarray(q_rad, dtype=float)
        if q.shape != (self.n_joints,):
            raise ValueError(f"q_rad must have shape ({self.n_joints},), got {q.shape}")
        return link_transforms(np.asarray(self.offsets_m), np.asarray(self.rotations), q)


def link_transforms(offsets_m: NDArray[np.float64], rotations: NDArray[np.float64],
                    q_rad: NDArray[np.float64]) -> NDArray[np.float64]:
    """``U_k = u_matrix(R0_k R_z(q_k), r_k)`` (thesis eq. 3.5), shape (n, 6, 6).

    Parameters
    ----------
    offsets_m : ndarray, shape (n, 3)
        ``r_k`` (m).
    rotations : ndarray, shape (n, 3, 3)
        ``R0_k``.
    q_rad : ndarray, shape (n,)
        Joint angles (rad).
    """
    n = q_rad.shape[0]
    out = np.empty((n, 6, 6))
    for k in range(n):
        c, s = math.cos(q_rad[k]), math.sin(q_rad[k])
        rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        out[k] = u_matrix(rotations[k] @ rz, offsets_m[k])
    return out


def forward_velocities(u: NDArray[np.float64], qd: NDArray[np.float64], qdd: NDArray[np.float64],
                       qd_actual: NDArray[np.float64], v0: NDArray[np.float64],
                       dv0: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Link velocities and their time derivatives, measured or required (module docstring).

    Parameters
    ----------
    u : ndarray, shape (n, 6, 6)
        ``^{B_{k−1}}U_{B_k}`` at the actual joint angles.
    qd, qdd : ndarray, shape (n,)
        ``q̇`` and ``q̈`` (actual pass) or ``q̇_r`` and ``q̈_r`` (required pass), rad/s, rad/s².
    qd_actual : ndarray, shape (n,)
        Actual ``q̇`` (rad/s), for ``d/dt U_kᵀ``.
    v0, dv0 : ndarray, shape (6,)
        Velocity of the base frame {B_0} in {B_0} and its time derivative (zero for a fixed base).

    Returns
    -------
    v, dv : ndarray, shape (n, 6)
        ``^{B_k}V`` ([m/s; rad/s]) and ``d/dt ^{B_k}V`` ([m/s²; rad/s²]), row ``k−1`` for link ``k``.
    """
    n = u.shape[0]
    v = np.empty((n, 6))
    dv = np.empty((n, 6))
    vp, dvp = v0, dv0
    for k in range(n):
        ut = u[k].T
        w = ut @ vp
        a = ut @ dvp
        s = qd_actual[k]
        # (d/dt U_kᵀ) V_{k−1} = −q̇_k [e_z × w_lin; e_z × w_ang], e_z × (x, y, z) = (−y, x, 0)
        a[0] += s * w[1]
        a[1] -= s * w[0]
        a[3] += s * w[4]
        a[4] -= s * w[3]
        w[5] += qd[k]
        a[5] += qdd[k]
        v[k] = w
        dv[k] = a
        vp, dvp = w, a
    return v, dv


def link_gravity(u: NDArray[np.float64], g0: NDArray[np.float64]) -> NDArray[np.float64]:
    """``^{B_k}g = R_kᵀ ^{B_{k−1}}g`` for every link, shape (n, 3) (m/s²).

    ``g0`` is the vector opposite to the gravitational acceleration in the base
    frame {B_0} (e.g. ``[0, 0, 9.81]`` for a z-up base), shape (3,).
    """
    n = u.shape[0]
    out = np.empty((n, 3))
    g = g0
    for k in range(n):
        g = u[k, :3, :3].T @ g
        out[k] = g
    return out


def backward_forces(u: NDArray[np.float64], f_net: NDArray[np.float64],
                    f_tip: NDArray[np.float64]) -> NDArray[np.float64]:
    """``F_k = F*_k + ^{B_k}U_{B_{k+1}} F_{k+1}``, ``F_n = F*_n + F_tip`` (seed 002 eq. 17).

    Parameters
    ----------
    u : ndarray, shape (n, 6, 6)
        ``^{B_{k−1}}U_{B_k}``; ``u[k]`` for k ≥ 1 is ``^{B_k}U_{B_{k+1}}`` in 1-based link numbers.
    f_net : ndarray, shape (n, 6)
        (Required) net force of each link in its frame ([N; N m]).
    f_tip : ndarray, shape (6,)
        Force the last link exerts on the next subsystem, in {B_n} ([N; N m]).

    Returns
    -------
    ndarray, shape (n, 6)
        ``F_k``: force exerted by link ``k−1`` on link ``k``, in {B_k}.
    """
    n = u.shape[0]
    f = np.empty((n, 6))
    nxt = f_tip
    for k in range(n - 1, -1, -1):
        f[k] = f_net[k] + nxt
        nxt = u[k] @ f[k]
    return f


def joint_regressor(qdd_r: float, qd: float) -> NDArray[np.float64]:
    """``Y_kᴶ = [q̈_kr, sign(q̇_k), q̇_k, 1]`` (seed 002 eq. 19), shape (4,)."""
    return np.array([qdd_r, math.copysign(1.0, qd) if qd != 0.0 else 0.0, qd, 1.0])


def joint_torques(f_r_z: NDArray[np.float64], joint_thetas: NDArray[np.float64], qdd_r: NDArray[np.float64],
                  qd_r: NDArray[np.float64], qd: NDArray[np.float64],
                  joint_gains: NDArray[np.float64]) -> NDArray[np.float64]:
    """``τ_k = Y_kᴶ θ̂_kᴶ + k_kᴶ (q̇_kr − q̇_k) + zᵀ F_rk`` (seed 002 eq. 18), N m.

    Parameters
    ----------
    f_r_z : ndarray, shape (n,)
        ``zᵀ ^{B_k}F_r`` (N m), the required joint-axis moments of the backward pass.
    joint_thetas : ndarray, shape (n, 4)
        ``θ̂_kᴶ`` (eq. 20).
    qdd_r, qd_r, qd : ndarray, shape (n,)
        Required acceleration, required and actual velocity of the joints.
    joint_gains : ndarray, shape (n,)
        ``k_kᴶ > 0`` (N m s/rad).
    """
    n = f_r_z.shape[0]
    tau = np.empty(n)
    for k in range(n):
        tau[k] = joint_regressor(qdd_r[k], qd[k]) @ joint_thetas[k] + joint_gains[k] * (qd_r[k] - qd[k]) + f_r_z[k]
    return tau


def joint_adaptation_drive(qdd_r: float, qd: float, qd_r: float) -> NDArray[np.float64]:
    """``s = Y_kᴶ (q̇_kr − q̇_k)``, shape (4,): the drive of each θ̂_kᴶ (seed 002 eq. 21)."""
    return joint_regressor(qdd_r, qd) * (qd_r - qd)


def tip_jacobian(u: NDArray[np.float64], u_tip: NDArray[np.float64]) -> NDArray[np.float64]:
    """``J`` with ``^C V = J q̇`` for the fixed base (seed 002 text after eq. 16), shape (6, n).

    Column ``k`` is ``(^{B_k}U_C)ᵀ z``, with ``^{B_k}U_C = U_{k+1} ⋯ U_n ^{B_n}U_C``;
    ``u_tip`` is ``^{B_n}U_C`` (6, 6) of the tip frame {C} fixed to the last link.
    """
    n = u.shape[0]
    jac = np.empty((6, n))
    acc = u_tip
    for k in range(n - 1, -1, -1):
        jac[:, k] = acc[5, :]  # (accᵀ z) = row 6 of acc
        acc = u[k] @ acc
    return jac


def chain_required_torques(u: NDArray[np.float64], qd: NDArray[np.float64], qd_r: NDArray[np.float64],
                           qdd_r: NDArray[np.float64], g0: NDArray[np.float64],
                           link_thetas: NDArray[np.float64], link_gains: NDArray[np.float64],
                           joint_thetas: NDArray[np.float64], joint_gains: NDArray[np.float64],
                           f_tip_r: NDArray[np.float64]):
    """One control sample of the open chain: forward pass, link net forces, backward pass, joint laws.

    Parameters
    ----------
    u : ndarray, shape (n, 6, 6)
        ``^{B_{k−1}}U_{B_k}`` at the actual angles (:func:`link_transforms`).
    qd, qd_r, qdd_r : ndarray, shape (n,)
        Actual and required joint velocities (rad/s), required accelerations (rad/s²).
    g0 : ndarray, shape (3,)
        Opposite of gravity in the base frame (m/s²).
    link_thetas : ndarray, shape (n, 13)
        θ̂ of each link (seed 002 eq. 12, :mod:`vdc.subsystems.rigid_body`).
    link_gains : ndarray, shape (n, 6, 6)
        ``K_{B_k}`` (seed 002 eq. 8).
    joint_thetas : ndarray, shape (n, 4)
        θ̂ᴶ of each joint (eq. 20).
    joint_gains : ndarray, shape (n,)
        ``k_kᴶ`` (eq. 18), N m s/rad.
    f_tip_r : ndarray, shape (6,)
        Required force the last link exerts on the next subsystem, in {B_n}.

    Returns
    -------
    tau : ndarray, shape (n,)
        Joint control torques (N m), eq. 18.
    f_r : ndarray, shape (n, 6)
        Required forces ``^{B_k}F_r`` of the backward pass.
    v, v_r, dv_r : ndarray, shape (n, 6)
        Actual and required link velocities, required accelerations.
    """
    n = u.shape[0]
    zero6 = np.zeros(6)
    zero_n = np.zeros(n)
    v, _ = forward_velocities(u, qd, zero_n, qd, zero6, zero6)
    v_r, dv_r = forward_velocities(u, qd_r, qdd_r, qd, zero6, zero6)
    g = link_gravity(u, g0)
    f_star_r = np.empty((n, 6))
    for k in range(n):
        f_star_r[k] = required_net_force(dv_r[k], v[k], v_r[k], g[k], link_thetas[k], link_gains[k])
    f_r = backward_forces(u, f_star_r, f_tip_r)
    tau = joint_torques(f_r[:, 5], joint_thetas, qdd_r, qd_r, qd, joint_gains)
    return tau, f_r, v, v_r, dv_r


@dataclass(frozen=True)
class RevoluteLink(RigidObject):
    """A link with the revolute joint at its base cut, as a node of a :class:`vdc.graph.Graph`.

    The base cut's frame is fixed to the upstream part and shares the joint's
    axis (its z) with the link's frame ``frame`` ({B_k}); ``sample.joint_rate(name)``
    is ``q̇_k`` (or ``q̇_kr`` in a required pass), ``sample.net(name)`` the
    link's (required) net force in ``frame``.

    * forward: ``V_k = ^J U_{B_k}ᵀ V_J + z q̇_k``, tips ``^T V = ^{B_k}U_Tᵀ V_k``;
    * backward: ``F_k = F*_k + Σ_T δ_T ^{B_k}U_T ^T F``, base cut ``^J F = ^J U_{B_k} F_k``;
      extras ``{"net": F*_k, "link": F_k, "joint": zᵀ F_k}`` (the joint-axis moment of eq. 17-18, N m);
    * net power: ``(V_rk − V_k)ᵀ(F*_rk − F*_k) − (q̇_kr − q̇_k)(zᵀF_rk − zᵀF_k)``, so that
      ``p_J − Σ p_T`` minus it is zero (the joint's term of the chain's power balance).

    Works with the spatial and the planar algebra (``z`` is the last component of both).

    Attributes
    ----------
    name : str
        The subsystem.
    frame : str
        Its frame {B_k}.
    """

    def _twist(self, graph, rate):
        if graph.algebra.name == "planar":
            return (0.0, 0.0, rate)
        out = np.zeros(6)
        out[5] = rate
        return out

    def forward(self, graph, sample, v_base):
        a = graph.algebra
        v_k = a.add(a.transform_velocity(sample.transform(graph.base_cut(self.name).name, self.frame), v_base),
                    self._twist(graph, sample.joint_rate(self.name)))
        out = {self.frame: v_k, self.name + ".rate": sample.joint_rate(self.name)}
        for c in graph.tip_cuts(self.name):
            out[c.name] = a.transform_velocity(sample.transform(self.frame, c.name), v_k)
        return out

    def backward(self, graph, sample, tip_forces):
        a = graph.algebra
        net, f = self.frame_force(graph, sample, tip_forces)
        base = a.transform_force(sample.transform(graph.base_cut(self.name).name, self.frame), f)
        return base, {"net": net, "link": f, "joint": float(f[-1])}

    def net_power(self, graph, v_r, v, f_r, f):
        er, ea = f_r.extras[self.name], f.extras[self.name]
        body = graph.algebra.vpf(v_r[self.frame], v[self.frame], er["net"], ea["net"])
        return body - (v_r[self.name + ".rate"] - v[self.name + ".rate"]) * (er["joint"] - ea["joint"])
