"""Closed chain of the VDC: net forces, load distribution, internal force,
force transformations and the required cylinder force (thesis Sec. 5.3-5.5).

Decomposition (thesis Fig. 5.2-5.3, Sec. 5.1)::

    {Bcc} --zero-mass object 1--+-- {B1} -- open chain 1: base B1, boom link B11 -- {T1} --+
                                |                                                      |
                                +-- {B2} -- open chain 2: cylinder B21, piston B22 -- {T2} -+-- zero-mass
                                                                              object 2 -- {Tcc} --> flexible link

All vectors are planar 3-tuples of :mod:`vdc.planar`: velocities
``(v_x, v_y, ω_z)`` and forces ``(f_x, f_y, m_z)`` of a frame, in that frame
(the (1, 2, 6) rows of the thesis' 6-vectors).  Frames and transforms are
those of :mod:`systems.boom.controllers.vdc.kinematics`.

Reference directions (Definition 3.1, Fig. 5.3).  A force vector ``^A F`` at
a cutting point is the force/moment exerted *by* the subsystem for which the
cutting point is driving *on* the subsystem for which it is driven:

* ``^Tcc F``: closed chain (zero-mass object 2) -> flexible link;
* ``^T1 F``, ``^T2 F``: open chains 1, 2 -> zero-mass object 2 (eq. 5.53);
* ``^B1 F``, ``^B2 F``: zero-mass object 1 -> open chains 1, 2;
* ``^Bcc F``: the ground -> zero-mass object 1 (eq. 5.61);
* ``^B11 F``, ``^B21 F``, ``^B22 F``: the force on that body at its frame
  from the preceding one (eq. 5.56-5.59); ``f_c = x_fᵀ ^B22 F`` (5.62) is
  the force the cylinder barrel exerts on the piston along the cylinder axis
  (positive = extending).

Gravity follows eq. 3.12 (``g = [0, +9.81]`` up): ``Y_A Θ_A`` contains the
force that *supports* the weight, so a net force ``^A F*`` is the force
applied to the body through its cutting points.

Required quantities (eq. 5.104-5.115) and actual ones (eq. 5.49-5.62) are
built by the *same* function :func:`distribute_forces`, so the identities of
the virtual stability analysis (5.169-5.170, 5.176-5.177, 5.185-5.187,
5.193-5.194) hold to round-off; the tests check them.

Every per-sample function here (:func:`net_forces`, :func:`chain_required`,
:func:`chain_actual`, :func:`distribute_forces`, ...) is a plain function
over floats, tuples and namedtuples (numba-compilable,
:mod:`systems.boom.controllers.vdc.jit`); the chain's constants travel as
one :class:`ChainParams` (a float vector in the controller:
:func:`pack_chain`, :func:`chain_params`).  :class:`ClosedChainModel` calls
them with its own.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from systems.boom.params.geometry import ClosedChainGeometry
from systems.boom.params.rigid import ClosedChainBodies
from systems.boom.controllers.vdc.kinematics import (
    ChainFrames,
    ChainState,
    ChainTransforms,
    ClosedChainKinematics,
    chain_frame_accelerations,
    chain_frame_velocities,
)
from vdc.planar import (
    G_MAGNITUDE,
    PlanarTransform,
    Vec3,
    gravity_in_frame,
    regressor_product,
    theta_vector,
    transform_force,
    virtual_power_flow,
)

__all__ = [
    "CHAIN_SLOTS",
    "ChainForces",
    "ChainParams",
    "ChainVPF",
    "ClosedChainModel",
    "NetForces",
    "chain_actual",
    "chain_params",
    "chain_required",
    "chain_vpfs",
    "distribute_forces",
    "internal_force",
    "load_distribution",
    "net_forces",
    "pack_chain",
]

_HALF_PI = 0.5 * math.pi
#: Below this |sin γ_ld| the load distribution of eq. 5.70-5.74 is degenerate
#: (q2 at 0 or -π: the chain is straight/folded) and α1 = α2 = 1/2 is used.
SIN_GAMMA_MIN = 1e-6


class NetForces(NamedTuple):
    """Net force/moment vectors ``^A F*`` (or ``^A F*_r``) of the four links (N, N, N m)."""

    b1: Vec3
    b11: Vec3
    b21: Vec3
    b22: Vec3


class ChainForces(NamedTuple):
    """Force/moment vectors at every frame of the closed chain (eq. 5.53-5.62 or 5.108-5.115).

    Attributes
    ----------
    tcc, t1, t2, b11, b1, b22, b21, b2, bcc : Vec3
        ``^A F`` (or ``^A F_r``) in frame {A}, see the module docstring for
        the reference directions.
    eta : Vec3
        Internal force/moment ``^Tcc η`` (eq. 5.80), from the cylinder to the
        boom link, in {Tcc}.
    alpha1, alpha2 : float
        Load distribution factors (eq. 5.66-5.74), ``α1 + α2 = 1``.
    f_c : float
        ``x_fᵀ ^B22 F`` (eq. 5.62 / 5.115), N.
    """

    tcc: Vec3
    t1: Vec3
    t2: Vec3
    b11: Vec3
    b1: Vec3
    b22: Vec3
    b21: Vec3
    b2: Vec3
    bcc: Vec3
    eta: Vec3
    alpha1: float
    alpha2: float
    f_c: float


class ChainVPF(NamedTuple):
    """Virtual power flows ``p_A`` (eq. 3.16) at the frames of the closed chain (W)."""

    bcc: float
    b1: float
    b11: float
    t1: float
    b2: float
    b21: float
    b22: float
    t2: float
    tcc: float


class ChainParams(NamedTuple):
    """The closed chain's constants as the per-sample functions take them.

    ``phi_q`` .. ``dsq``: :class:`~systems.boom.controllers.vdc.kinematics.ClosedChainKinematics`
    (Φ_q, L1, L2, x0 and L1² + L2², L1 L2, L1² - L2²); ``b1_angle``,
    ``b3_angle`` (φ_B1, the angle of {B3} in {Tcc}, rad); ``tcc_b3``,
    ``b11_t1`` (the constant transforms); ``b3_unit`` (``^B3`` velocity per
    unit θ̇); ``theta_b1`` .. ``theta_b22`` (Θ_A of eq. 5.103, 6-tuples);
    ``k_b1`` .. ``k_b22`` (diagonals of K_A, 3-tuples); ``k_any`` (any K_A
    entry non-zero); ``g`` (|g|, m/s²).
    """

    phi_q: float
    l1: float
    l2: float
    x0: float
    lsq: float
    l1l2: float
    dsq: float
    b1_angle: float
    b3_angle: float
    tcc_b3: PlanarTransform
    b11_t1: PlanarTransform
    b3_unit: tuple[float, float]
    theta_b1: tuple[float, float, float, float, float, float]
    theta_b11: tuple[float, float, float, float, float, float]
    theta_b21: tuple[float, float, float, float, float, float]
    theta_b22: tuple[float, float, float, float, float, float]
    k_b1: Vec3
    k_b11: Vec3
    k_b21: Vec3
    k_b22: Vec3
    k_any: bool
    g: float


#: Length of :func:`pack_chain`'s vector: Φ_q, L1, L2, x0, L1² + L2², L1 L2, L1² - L2², φ_B1, φ_B3 in {Tcc}
#: (0-8), ``^Tcc U_B3`` (9-12), ``^B11 U_T1`` (13-16), ``b3_unit`` (17-18), Θ_B1, Θ_B11, Θ_B21, Θ_B22
#: (19-42, six each), K_B1 .. K_B22 (43-54, three each), k_any (55), |g| (56).
CHAIN_SLOTS = 57
#: Offsets of Θ_B1, Θ_B11, Θ_B21, Θ_B22 in :func:`pack_chain`'s vector (the adaptation writes them).
CHAIN_THETA = (19, 25, 31, 37)


def pack_chain(cp: ChainParams) -> np.ndarray:
    """The float vector (:data:`CHAIN_SLOTS`) of ``cp``, read back by :func:`chain_params`."""
    p = np.zeros(CHAIN_SLOTS)
    p[0:9] = (cp.phi_q, cp.l1, cp.l2, cp.x0, cp.lsq, cp.l1l2, cp.dsq, cp.b1_angle, cp.b3_angle)
    p[9:13] = cp.tcc_b3
    p[13:17] = cp.b11_t1
    p[17:19] = cp.b3_unit
    for i, th in zip(CHAIN_THETA, (cp.theta_b1, cp.theta_b11, cp.theta_b21, cp.theta_b22)):
        p[i:i + 6] = th
    for i, k in zip((43, 46, 49, 52), (cp.k_b1, cp.k_b11, cp.k_b21, cp.k_b22)):
        p[i:i + 3] = k
    p[55] = 1.0 if cp.k_any else 0.0
    p[56] = cp.g
    return p


def _six(p, i):
    return (p[i], p[i + 1], p[i + 2], p[i + 3], p[i + 4], p[i + 5])


def _three(p, i):
    return (p[i], p[i + 1], p[i + 2])


def chain_params(p) -> ChainParams:
    """The :class:`ChainParams` of a :func:`pack_chain` vector."""
    return ChainParams(
        p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8],
        PlanarTransform(p[9], p[10], p[11], p[12]), PlanarTransform(p[13], p[14], p[15], p[16]), (p[17], p[18]),
        _six(p, 19), _six(p, 25), _six(p, 31), _six(p, 37),
        _three(p, 43), _three(p, 46), _three(p, 49), _three(p, 52), p[55] != 0.0, p[56],
    )


def load_distribution(f_tcc: Vec3, q2: float) -> tuple[float, float]:
    """Load distribution factors α1, α2 of eq. 5.66-5.74.

    Parameters
    ----------
    f_tcc : Vec3
        ``^Tcc F`` (or ``^Tcc F_r``); only its force part sets the direction.
    q2 : float
        Closed-chain angle q2 (rad), eq. 5.36, in (-π, 0).

    Returns
    -------
    (float, float)
        ``(α1, α2)`` with ``α1 + α2 = 1`` (exactly in exact arithmetic:
        ``cos β sin θ + cos θ sin β = sin(θ + β)``, and ``θ + β`` is ``γ``
        or ``-π - γ``).

    Notes
    -----
    * β_ld = tan⁻¹(F(2)/F(1)) (5.66) folds the direction onto (-π/2, π/2]:
      only the line of action matters.  F(1) = 0 gives β = ±π/2 (the sign of
      F(2)); a zero force gives β = 0.
    * γ_ld = sign(β)|q2| (5.67).  With sign(0) = 0 (eq. 5.134) eq. 5.70 would
      be 0/0 at β = 0; the branch β >= 0 is used with sign(0) = +1, which is
      the (continuous) limit β → 0 of both branches: α1 = 1, α2 = 0.
    * ``sin Δ = sin(π - γ) = sin γ``; if ``|sin γ| < SIN_GAMMA_MIN`` (chain
      straight or folded, excluded by the trajectory planning of Sec. 5.3.1)
      α1 = α2 = 1/2 is returned.  Any α1 + α2 = 1 is admissible: the internal
      force of eq. 5.75-5.80 then restores the joint constraints.
    """
    fx, fy = f_tcc[0], f_tcc[1]
    if fx != 0.0:
        beta = math.atan(fy / fx)  # 5.66
    elif fy != 0.0:
        beta = _HALF_PI if fy > 0.0 else -_HALF_PI
    else:
        beta = 0.0
    aq2 = abs(q2)
    if beta >= 0.0:
        gamma = aq2  # 5.67
        sin_gamma = math.sin(gamma)  # = sin Δ (5.68)
        if abs(sin_gamma) < SIN_GAMMA_MIN:
            return 0.5, 0.5
        th = gamma - beta  # 5.69
        a1 = math.cos(beta) * math.sin(th) / sin_gamma  # 5.70
        a2 = math.cos(th) * math.sin(beta) / sin_gamma  # 5.71
    else:
        gamma = -aq2
        sin_gamma = math.sin(gamma)
        if abs(sin_gamma) < SIN_GAMMA_MIN:
            return 0.5, 0.5
        th = -math.pi - gamma - beta  # 5.72
        a1 = math.cos(beta) * math.sin(th) / sin_gamma  # 5.73
        a2 = math.cos(th) * math.sin(beta) / sin_gamma  # 5.74
    return a1, a2


def internal_force(
    alpha1: float,
    alpha2: float,
    f_tcc: Vec3,
    fs: NetForces,
    tr: ChainTransforms[PlanarTransform],
) -> Vec3:
    """Internal force/moment ``^Tcc η`` of eq. 5.75-5.80 (planar ``(η_x, η_y, η_z)``).

    From the three joint constraints (moment-free pins, eq. 5.63-5.65, or
    5.116-5.118 for required quantities):

    * η_z = α2 z_τᵀ ^Tcc F (5.75), so that z_τᵀ ^T2 F = 0;
    * η_y = (F_ηy(6) - η_z) / ^B11U_T1(6,2) (5.76-5.77), so that
      z_τᵀ ^B11 F = 0, with ``F_ηy = -^B11 F* - α1 ^B11U_T1 ^Tcc F``;
      ``^B11U_T1(6,1) = 0`` ({T1} is {B11} shifted along x by L2), which is
      why 5.77 has no η_x term;
    * η_x = (F_ηx(6) - η_z - U(6,2) η_y) / U(6,1) with
      ``U = ^B21U_B22 ^B22U_T2`` (5.78-5.79), so that z_τᵀ ^B21 F = 0, with
      ``F_ηx = ^B21F* + ^B21U_B22 ^B22F* + α2 U ^Tcc F``.

    ``U(6,1) = (x + x0) sin q2`` is bounded away from 0 inside the stroke.
    """
    c1, s1, rx1, ry1 = tr.b11_t1
    c2, s2, rx2, ry2 = tr.b21_t2
    eta_z = alpha2 * f_tcc[2]  # 5.75
    f_eta_y6 = -fs.b11[2] - alpha1 * transform_force(tr.b11_t1, f_tcc)[2]  # 5.76
    eta_y = (f_eta_y6 - eta_z) / (rx1 * c1 + ry1 * s1)  # 5.77, U(6,2) = rx c + ry s
    f_eta_x6 = (
        fs.b21[2]
        + transform_force(tr.b21_b22, fs.b22)[2]
        + alpha2 * transform_force(tr.b21_t2, f_tcc)[2]
    )  # 5.78
    u62 = rx2 * c2 + ry2 * s2
    u61 = rx2 * s2 - ry2 * c2
    eta_x = (f_eta_x6 - eta_z - u62 * eta_y) / u61  # 5.79
    return (eta_x, eta_y, eta_z)  # 5.80


def distribute_forces(
    tr: ChainTransforms[PlanarTransform],
    q2: float,
    f_tcc: Vec3,
    fs: NetForces,
    alphas: tuple[float, float] | None = None,
) -> ChainForces:
    """Every force vector of the closed chain from ``^Tcc F`` and the net forces.

    Required form (eq. 5.108-5.115): pass ``^Tcc F_r`` and ``^A F*_r``;
    actual form (eq. 5.53-5.62): pass ``^Tcc F`` and ``^A F*``.

    Steps: α1, α2 (5.66-5.74, :func:`load_distribution`), η
    (5.75-5.80, :func:`internal_force`), then

    * ``^T1 F = α1 ^Tcc F + η``, ``^T2 F = α2 ^Tcc F - η`` (5.54-5.55 / 5.108-5.109);
    * ``^B11 F = ^B11 F* + ^B11U_T1 ^T1 F`` (5.56 / 5.110),
      ``^B1 F = ^B1 F* + ^B1U_B11 ^B11 F`` (5.57 / 5.111);
    * ``^B22 F = ^B22 F* + ^B22U_T2 ^T2 F`` (5.58 / 5.112),
      ``^B21 F = ^B21 F* + ^B21U_B22 ^B22 F`` (5.59),
      ``^B2 F = ^B2U_B21 ^B21 F`` (5.60 / 5.113; the printed "+" in 5.60 is a
      typo for the product);
    * ``^Bcc F = ^B1 F + ^B2 F`` (5.61 / 5.114), ``f_c = x_fᵀ ^B22 F`` (5.62 / 5.115).

    ``alphas`` overrides (α1, α2) (they must sum to 1).  The three joint
    constraints fix ``^T1 F`` uniquely for a given ``^Tcc F`` (three
    unknowns once ``^T2 F = ^Tcc F - ^T1 F``): the chain is statically
    determinate, so every force vector and f_c are independent of the split;
    only η is not (a test).
    """
    a1, a2 = load_distribution(f_tcc, q2) if alphas is None else alphas
    ex, ey, ez = internal_force(a1, a2, f_tcc, fs, tr)
    fx, fy, mz = f_tcc
    t1 = (a1 * fx + ex, a1 * fy + ey, a1 * mz + ez)
    t2 = (a2 * fx - ex, a2 * fy - ey, a2 * mz - ez)
    g = transform_force(tr.b11_t1, t1)
    s = fs.b11
    b11 = (s[0] + g[0], s[1] + g[1], s[2] + g[2])
    g = transform_force(tr.b1_b11, b11)
    s = fs.b1
    b1 = (s[0] + g[0], s[1] + g[1], s[2] + g[2])
    g = transform_force(tr.b22_t2, t2)
    s = fs.b22
    b22 = (s[0] + g[0], s[1] + g[1], s[2] + g[2])
    g = transform_force(tr.b21_b22, b22)
    s = fs.b21
    b21 = (s[0] + g[0], s[1] + g[1], s[2] + g[2])
    b2 = transform_force(tr.b2_b21, b21)
    bcc = (b1[0] + b2[0], b1[1] + b2[1], b1[2] + b2[2])
    return ChainForces(f_tcc, t1, t2, b11, b1, b22, b21, b2, bcc, (ex, ey, ez), a1, a2, b22[0])


def chain_vpfs(
    v_r: ChainFrames[Vec3], v: ChainFrames[Vec3], f_r: ChainForces, f: ChainForces
) -> ChainVPF:
    """``p_A = (^A V_r - ^A V)ᵀ (^A F_r - ^A F)`` (eq. 3.16) at every chain frame."""
    return ChainVPF(
        virtual_power_flow(v_r.bcc, v.bcc, f_r.bcc, f.bcc),
        virtual_power_flow(v_r.b1, v.b1, f_r.b1, f.b1),
        virtual_power_flow(v_r.b11, v.b11, f_r.b11, f.b11),
        virtual_power_flow(v_r.t1, v.t1, f_r.t1, f.t1),
        virtual_power_flow(v_r.b2, v.b2, f_r.b2, f.b2),
        virtual_power_flow(v_r.b21, v.b21, f_r.b21, f.b21),
        virtual_power_flow(v_r.b22, v.b22, f_r.b22, f.b22),
        virtual_power_flow(v_r.t2, v.t2, f_r.t2, f.t2),
        virtual_power_flow(v_r.tcc, v.tcc, f_r.tcc, f.tcc),
    )


def net_forces(cp, angles, dv, v_model, v, v_r=None):
    """``^A F*_r = Y_A Θ_A + K_A(^A V_r - ^A V)`` (eq. 5.104-5.107, 3.13); see :meth:`ClosedChainModel.net_forces`."""
    g = cp.g
    f1 = regressor_product(dv.b1, v.b1[2], v_model.b1, gravity_in_frame(angles.b1, g=g), cp.theta_b1)
    f11 = regressor_product(dv.b11, v.b11[2], v_model.b11, gravity_in_frame(angles.b11, g=g), cp.theta_b11)
    f21 = regressor_product(dv.b21, v.b21[2], v_model.b21, gravity_in_frame(angles.b21, g=g), cp.theta_b21)
    f22 = regressor_product(dv.b22, v.b22[2], v_model.b22, gravity_in_frame(angles.b22, g=g), cp.theta_b22)
    if v_r is not None and cp.k_any:
        f1 = _add_k(f1, cp.k_b1, v_r.b1, v.b1)
        f11 = _add_k(f11, cp.k_b11, v_r.b11, v.b11)
        f21 = _add_k(f21, cp.k_b21, v_r.b21, v.b21)
        f22 = _add_k(f22, cp.k_b22, v_r.b22, v.b22)
    return NetForces(f1, f11, f21, f22)


def chain_required(cp, state, theta_dot, theta_dot_r, theta_ddot_r, f_tcc_r, tr, ang):
    """Required forces of the chain for one sample: :meth:`ClosedChainModel.required` (eq. 5.84-5.115).

    ``tr``, ``ang``: the transforms and frame angles at ``state``.  Returns
    ``(ChainForces, NetForces, V_r frames, V frames)``.
    """
    v = chain_frame_velocities(state, theta_dot, cp.l2, cp.b3_unit)
    v_r = chain_frame_velocities(state, theta_dot_r, cp.l2, cp.b3_unit)  # 5.84-5.90
    dv_r = chain_frame_accelerations(state, theta_dot, theta_dot_r, theta_ddot_r, cp.l2, cp.b3_unit)
    fs = net_forces(cp, ang, dv_r, v_r, v, v_r)
    return distribute_forces(tr, state.q2, f_tcc_r, fs), fs, v_r, v


def chain_actual(cp, state, theta_dot, theta_ddot, f_tcc, tr, ang):
    """Model ("actual") forces of eq. 5.49-5.62: :meth:`ClosedChainModel.actual`; ``(ChainForces, NetForces)``."""
    v = chain_frame_velocities(state, theta_dot, cp.l2, cp.b3_unit)
    dv = chain_frame_accelerations(state, theta_dot, theta_dot, theta_ddot, cp.l2, cp.b3_unit)
    fs = net_forces(cp, ang, dv, v, v)
    return distribute_forces(tr, state.q2, f_tcc, fs), fs


class ClosedChainModel:
    """The closed chain's model-based part: Θ_A (Table 6.1), K_A (Table 6.4), kinematics.

    Parameters
    ----------
    geometry : params.ClosedChainGeometry
        Arm lengths and angles (the controller's model of the chain).
    bodies : params.ClosedChainBodies
        Table 6.1 rows: ``base`` -> {B1}, ``boom_link`` -> {B11},
        ``cylinder`` -> {B21}, ``piston`` -> {B22}.
    k_b1, k_b11, k_b21, k_b22 : (float, float, float)
        Diagonals of the planar K_A of eq. 5.104-5.107 (Table 6.4: 0).

    The constants live in the vector :attr:`p` (:func:`pack_chain`; the
    controller keeps it inside its own, :meth:`bind`);
    ``theta_b1`` .. ``theta_b22`` (Θ_A, eq. 5.103) may be reassigned (the
    adaptation does).
    """

    __slots__ = ("kin", "bodies", "k_b1", "k_b11", "k_b21", "k_b22", "p")

    def __init__(
        self,
        geometry: ClosedChainGeometry | ClosedChainKinematics,
        bodies: ClosedChainBodies,
        *,
        k_b1: tuple[float, float, float] = (0.0, 0.0, 0.0),
        k_b11: tuple[float, float, float] = (0.0, 0.0, 0.0),
        k_b21: tuple[float, float, float] = (0.0, 0.0, 0.0),
        k_b22: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> None:
        self.kin = geometry if isinstance(geometry, ClosedChainKinematics) else ClosedChainKinematics(geometry)
        if not isinstance(bodies, ClosedChainBodies):
            raise ValueError(f"bodies must be a ClosedChainBodies, got {bodies!r}")
        self.bodies = bodies
        self.k_b1 = tuple(float(v) for v in k_b1)
        self.k_b11 = tuple(float(v) for v in k_b11)
        self.k_b21 = tuple(float(v) for v in k_b21)
        self.k_b22 = tuple(float(v) for v in k_b22)
        kin = self.kin
        self.p = pack_chain(ChainParams(
            kin.phi_q, kin.l1, kin.l2, kin.x0, kin._lsq, kin._l1l2, kin._dsq, kin.b1_angle, kin.b3_angle_in_tcc,
            kin.tcc_b3, kin.b11_t1, kin._b3_unit, theta_vector(bodies.base), theta_vector(bodies.boom_link),
            theta_vector(bodies.cylinder), theta_vector(bodies.piston),  # 5.103
            self.k_b1, self.k_b11, self.k_b21, self.k_b22,
            any(any(k) for k in (self.k_b1, self.k_b11, self.k_b21, self.k_b22)), G_MAGNITUDE,
        ))

    def _theta(k):  # noqa: N805 - property factory
        o = CHAIN_THETA[k]

        def get(self):
            return tuple(self.p[o:o + 6].tolist())

        def put(self, value):
            self.p[o:o + 6] = tuple(value)

        return property(get, put, doc=f"Θ_{('B1', 'B11', 'B21', 'B22')[k]} of eq. 5.103 (6-tuple).")

    theta_b1 = _theta(0)
    theta_b11 = _theta(1)
    theta_b21 = _theta(2)
    theta_b22 = _theta(3)
    del _theta

    @property
    def params(self) -> ChainParams:
        """The constants of the per-sample functions (:class:`ChainParams`, from :attr:`p`)."""
        return chain_params(self.p)

    def bind(self, p: np.ndarray) -> None:
        """Keep the constants in ``p`` (a view into a controller's vector)."""
        p[:] = self.p
        self.p = p

    def net_forces(
        self,
        angles: ChainFrames[float],
        dv: ChainFrames[Vec3],
        v_model: ChainFrames[Vec3],
        v: ChainFrames[Vec3],
        v_r: ChainFrames[Vec3] | None = None,
    ) -> NetForces:
        """``^A F*_r = Y_A Θ_A + K_A(^A V_r - ^A V)`` (eq. 5.104-5.107, 3.13) (:func:`net_forces`).

        Parameters
        ----------
        angles : ChainFrames[float]
            Frame orientations φ_A (:meth:`ClosedChainKinematics.frame_angles`)
            for ``^A g`` (eq. 5.92, 5.95).
        dv : ChainFrames[Vec3]
            ``d/dt(^A V_r)`` (or the actual ``d/dt(^A V)``).
        v_model : ChainFrames[Vec3]
            The velocity multiplied by ``C_A``: ``^A V_r`` (or ``^A V``).
        v : ChainFrames[Vec3]
            Actual velocities; ``^A V(6) = ω`` enters C_A (eq. 5.92-5.97).
        v_r : ChainFrames[Vec3] or None
            Required velocities for the K_A term; None: no K_A term (the
            actual net force of eq. 5.49-5.52, or K_A = 0 as in Table 6.4).
        """
        return net_forces(self.params, angles, dv, v_model, v, v_r)

    def required(
        self,
        state: ChainState,
        theta_dot: float,
        theta_dot_r: float,
        theta_ddot_r: float,
        f_tcc_r: Vec3,
        *,
        transforms: ChainTransforms[PlanarTransform] | None = None,
        angles: ChainFrames[float] | None = None,
    ) -> tuple[ChainForces, NetForces, ChainFrames[Vec3], ChainFrames[Vec3]]:
        """Required forces of the whole closed chain for one sample (:func:`chain_required`).

        Parameters
        ----------
        state : ChainState
            Measured configuration (:meth:`ClosedChainKinematics.state`).
        theta_dot : float
            Measured θ̇ = q̇ (rad/s).
        theta_dot_r, theta_ddot_r : float
            Required q̇_r (inverse of eq. 5.81) and its time derivative.
        f_tcc_r : Vec3
            ``^Tcc F_r`` (eq. 5.31), the force the chain must exert on the
            flexible link.

        Returns
        -------
        (ChainForces, NetForces, V_r frames, V frames)
            ``f_cr`` is ``ChainForces.f_c`` (eq. 5.115).
        """
        kin = self.kin
        tr = kin.transforms(state) if transforms is None else transforms
        ang = kin.frame_angles(state) if angles is None else angles
        return chain_required(self.params, state, theta_dot, theta_dot_r, theta_ddot_r, f_tcc_r, tr, ang)

    def actual(
        self,
        state: ChainState,
        theta_dot: float,
        theta_ddot: float,
        f_tcc: Vec3,
        *,
        transforms: ChainTransforms[PlanarTransform] | None = None,
        angles: ChainFrames[float] | None = None,
    ) -> tuple[ChainForces, NetForces]:
        """Model ("actual") forces of eq. 5.49-5.62 for measured θ̇, θ̈ and a given ``^Tcc F`` (:func:`chain_actual`)."""
        kin = self.kin
        tr = kin.transforms(state) if transforms is None else transforms
        ang = kin.frame_angles(state) if angles is None else angles
        return chain_actual(self.params, state, theta_dot, theta_ddot, f_tcc, tr, ang)


def _add_k(f: Vec3, k: tuple[float, ...], v_r: Vec3, v: Vec3) -> Vec3:
    return (f[0] + k[0] * (v_r[0] - v[0]), f[1] + k[1] * (v_r[1] - v[1]), f[2] + k[2] * (v_r[2] - v[2]))
