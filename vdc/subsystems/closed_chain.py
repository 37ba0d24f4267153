"""A four-link closed chain driven by a cylinder, decomposed as in thesis Sec. 5.1-5.5 (eq. 5.30-5.115).

A body (the driven link) hinged to a base at a pivot and driven by a
cylinder between a base pin and a rod-eye pin on the link (thesis Fig.
5.2-5.3)::

    {Bcc} --zero-mass object 1--+-- {B1} -- open chain 1: base B1, driven link B11 -- {T1} --+
                                |                                                       |
                                +-- {B2} -- open chain 2: cylinder B21, piston B22 -- {T2} --+-- zero-mass
                                                                               object 2 -- {Tcc} --> next subsystem

Geometry: the arms L1 (pivot to base pin) and L2 (pivot to rod-eye pin),
the pin-to-pin length x0 at zero stroke and the offset Φ_q of the interior
angle, ``q = Φ_q + θ`` (eq. 5.32); the configuration (stroke, q1, q2 and
their derivatives, eq. 5.32-5.39), the frame velocities and accelerations
(eq. 5.40-5.48, 5.84-5.102; misprints of eq. 5.88-5.89 corrected), the
transforms (eq. 5.41-5.45), the load distribution (eq. 5.66-5.74), the
internal force from the three moment-free joints (eq. 5.75-5.80) and every
force vector with the cylinder force (eq. 5.53-5.62 actual, 5.108-5.115
required), and the virtual power flows at every frame (eq. 3.16).

A force vector ``^A F`` at a cutting point is the force/moment exerted *by*
the subsystem for which the cutting point is driving *on* the subsystem for
which it is driven (Definition 3.1): ``^Tcc F`` closed chain -> next
subsystem, ``^Bcc F`` the ground -> zero-mass object 1; ``f_c = x_fᵀ ^B22 F``
(5.62) is the force the barrel exerts on the piston along the cylinder axis
(positive = extending).  Gravity follows eq. 3.12 (``g = [0, +g]`` up).

Every function is plain Python over floats, tuples and namedtuples
(numba-compilable by :mod:`vdc.jit`); the chain's constants travel as one
:class:`ChainParams` (a float vector in a compiled controller:
:func:`pack_chain`, :func:`chain_params`).  :class:`ClosedChain` is the
chain as a node of a :class:`vdc.graph.Graph`.  A system binds its
geometry and bodies to these (the boom:
:class:`systems.boom.controllers.vdc.kinematics.ClosedChainKinematics`,
:class:`systems.boom.controllers.vdc.closed_chain.ClosedChainModel`).

No MuJoCo import.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Generic, NamedTuple, TypeVar

import numpy as np

from vdc.planar import (
    PlanarTransform,
    Vec3,
    gravity_in_frame,
    regressor_product,
    transform_force,
    virtual_power_flow,
)

__all__ = [
    "CHAIN_SLOTS",
    "CHAIN_THETA",
    "ChainForces",
    "ChainFrames",
    "ChainParams",
    "ChainState",
    "ChainTransforms",
    "ChainVPF",
    "ClosedChain",
    "NetForces",
    "SIN_GAMMA_MIN",
    "chain_actual",
    "chain_frame_accelerations",
    "chain_frame_angles",
    "chain_frame_velocities",
    "chain_params",
    "chain_required",
    "chain_state",
    "chain_transforms",
    "chain_vpfs",
    "distribute_forces",
    "internal_force",
    "load_distribution",
    "net_forces",
    "pack_chain",
]

T = TypeVar("T")
_ZERO3: Vec3 = (0.0, 0.0, 0.0)
_TWO_PI = 2.0 * math.pi
_PI = math.pi


class ChainState(NamedTuple):
    """Configuration of the closed chain for one boom angle (eq. 5.32-5.39).

    Attributes
    ----------
    theta : float
        Boom angle θ from the horizontal (rad).
    q : float
        ``Φ_q + θ`` (rad), eq. 5.32; in (-π, 0).
    x : float
        Piston stroke (m), eq. 5.34; 0 at the rest angle.
    c : float
        Pin-to-pin cylinder length ``x + x0`` (m).
    q1, q2 : float
        Closed-chain angles (rad), eq. 5.35-5.36; in (-π, 0), ``q1 + q2 = q``.
    cos_q, sin_q, cos_q1, sin_q1, cos_q2, sin_q2 : float
        Their cosines and sines.
    dx_dq : float
        ``∂x/∂q = -L1 L2 sin q / (x + x0)`` (m/rad), the factor of eq. 5.37.
    dq1_dq, dq2_dq : float
        ``∂q1/∂q``, ``∂q2/∂q`` (-), eq. 5.38-5.39 times eq. 5.37; they sum to 1.
    d2x_dq2, d2q1_dq2, d2q2_dq2 : float
        Second derivatives (m/rad², 1/rad, 1/rad), for ``d/dt V_r``.
    """

    theta: float
    q: float
    x: float
    c: float
    q1: float
    q2: float
    cos_q: float
    sin_q: float
    cos_q1: float
    sin_q1: float
    cos_q2: float
    sin_q2: float
    dx_dq: float
    dq1_dq: float
    dq2_dq: float
    d2x_dq2: float
    d2q1_dq2: float
    d2q2_dq2: float


class ChainFrames(NamedTuple, Generic[T]):
    """One value (velocity, acceleration, angle, origin, ...) per closed-chain frame."""

    bcc: T
    b1: T
    b11: T
    t1: T
    b2: T
    b21: T
    b22: T
    t2: T
    tcc: T
    b3: T


class ChainTransforms(NamedTuple, Generic[T]):
    """The ``^A U_B`` between adjacent frames (eq. 3.5), planar or 6×6.

    Attributes
    ----------
    b1_b11 : ``^B1 U_B11`` (rotation q, no offset), eq. 5.41, 5.57
    b11_t1 : ``^B11 U_T1`` (offset (L2, 0), constant), eq. 5.42, 5.56
    b2_b21 : ``^B2 U_B21`` (rotation q1, offset (-L1, 0)), eq. 5.43, 5.60
    b21_b22 : ``^B21 U_B22`` (offset (x + x0, 0)), eq. 5.44, 5.59
    b22_t2 : ``^B22 U_T2`` (rotation q2, no offset), eq. 5.45, 5.58
    tcc_b3 : ``^Tcc U_B3`` (constant), eq. 5.30-5.31
    b2_b22 : ``^B2 U_B22 = ^B2 U_B21 ^B21 U_B22``, eq. 5.113
    b21_t2 : ``^B21 U_B22 ^B22 U_T2``, eq. 5.78-5.79
    """

    b1_b11: T
    b11_t1: T
    b2_b21: T
    b21_b22: T
    b22_t2: T
    tcc_b3: T
    b2_b22: T
    b21_t2: T


def chain_state(theta, phi_q, l1, l2, x0, lsq, l1l2, dsq):
    """:class:`ChainState` for the boom angle θ (eq. 5.32-5.39) from the chain's constants.

    ``lsq = L1² + L2²``, ``l1l2 = L1 L2``, ``dsq = L1² - L2²`` (m²).  Raises
    ValueError if ``q = Φ_q + θ`` is not in (-π, 0).
    """
    q = phi_q + theta
    if not -_PI < q < 0.0:
        raise ValueError("theta gives q outside (-pi, 0): singular closed chain")
    cq = math.cos(q)
    sq = math.sin(q)
    c2 = lsq + 2.0 * l1l2 * cq
    c = math.sqrt(c2)  # eq. 5.34: x + x0
    # eq. 5.35-5.36 (law of cosines; the printed -2(x+x0)L divides through).
    cq1 = (c2 + dsq) / (2.0 * c * l1)
    cq2 = (c2 - dsq) / (2.0 * c * l2)
    q1 = -math.acos(cq1)
    q2 = -math.acos(cq2)
    sq1 = math.sin(q1)
    sq2 = math.sin(q2)
    kx = -l1l2 * sq / c  # eq. 5.37
    k1 = -(c - l1 * cq1) / (c * l1 * sq1) * kx  # eq. 5.38
    k2 = -(c - l2 * cq2) / (c * l2 * sq2) * kx  # eq. 5.39
    d2q1 = kx * (k2 - k1) / c
    return ChainState(theta, q, c - x0, c, q1, q2, cq, sq, cq1, sq1, cq2, sq2,
                      kx, k1, k2, -c * k1 * k2, d2q1, -d2q1)


def chain_frame_velocities(state, theta_dot, l2, b3_unit):
    """:meth:`ClosedChainKinematics.frame_velocities` (``b3_unit`` = ``^B3`` velocity per unit θ̇, 2-tuple)."""
    w = theta_dot
    q1d = state.dq1_dq * w
    t = (0.0, l2 * w, w)
    u0, u1 = b3_unit
    return ChainFrames(_ZERO3, _ZERO3, (0.0, 0.0, w), t, _ZERO3, (0.0, 0.0, q1d),
                       (state.dx_dq * w, state.c * q1d, q1d), t, t, (u0 * w, u1 * w, w))


def chain_frame_accelerations(state, theta_dot, theta_dot_r, theta_ddot_r, l2, b3_unit):
    """:meth:`ClosedChainKinematics.frame_accelerations`."""
    a = theta_ddot_r
    ww = theta_dot * theta_dot_r
    k1, kx = state.dq1_dq, state.dx_dq
    q1dd = k1 * a + state.d2q1_dq2 * ww
    t = (0.0, l2 * a, a)
    u0, u1 = b3_unit
    b22 = (kx * a + state.d2x_dq2 * ww, state.c * q1dd + kx * k1 * ww, q1dd)
    return ChainFrames(_ZERO3, _ZERO3, (0.0, 0.0, a), t, _ZERO3, (0.0, 0.0, q1dd), b22, t, t, (u0 * a, u1 * a, a))


def chain_transforms(state, l1, b11_t1, tcc_b3):
    """:meth:`ClosedChainKinematics.transforms` (the constant ``^B11 U_T1``, ``^Tcc U_B3`` passed in)."""
    cq1, sq1, c = state.cos_q1, state.sin_q1, state.c
    cq2, sq2 = state.cos_q2, state.sin_q2
    return ChainTransforms(
        PlanarTransform(state.cos_q, state.sin_q, 0.0, 0.0),
        b11_t1,
        PlanarTransform(cq1, sq1, -l1, 0.0),
        PlanarTransform(1.0, 0.0, c, 0.0),
        PlanarTransform(cq2, sq2, 0.0, 0.0),
        tcc_b3,
        PlanarTransform(cq1, sq1, cq1 * c - l1, sq1 * c),
        PlanarTransform(cq2, sq2, c, 0.0),
    )


def chain_frame_angles(state, b1_angle, b3_angle_in_tcc):
    """:meth:`ClosedChainKinematics.frame_angles`."""
    b1 = b1_angle
    b11 = b1 + state.q
    b21 = b1 + state.q1
    t2 = b21 + state.q2
    return ChainFrames(b1, b1, b11, b11, b1, b21, b21, t2, b11, b11 + b3_angle_in_tcc)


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

    ``phi_q`` .. ``dsq``: the system's kinematics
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


def _add_k(f: Vec3, k: tuple[float, ...], v_r: Vec3, v: Vec3) -> Vec3:
    return (f[0] + k[0] * (v_r[0] - v[0]), f[1] + k[1] * (v_r[1] - v[1]), f[2] + k[2] * (v_r[2] - v[2]))


#: The chain's frames of :class:`ChainFrames` with a body (and a net force in :class:`NetForces`).
_BODY_FRAMES = ("b1", "b11", "b21", "b22")


@dataclass(frozen=True)
class ClosedChain:
    """The closed chain as a node of a :class:`vdc.graph.Graph` (base cut ``{Bcc}``, one tip cut ``{Tcc}``).

    The sample provides, for the chain called ``name``: ``sample.chain_transforms(name)``
    (:class:`ChainTransforms`), ``sample.chain_q2(name)`` (q2, rad), ``sample.net(name)``
    (:class:`NetForces`) and, for the forward pass, ``sample.chain_velocities(name)``
    (:class:`ChainFrames` of velocities: eq. 5.40-5.48 / 5.84-5.90 are linear in the joint rate, so they are
    given, not propagated) and ``sample.stroke_rate(name)`` (ẋ, m/s).

    Virtual power (thesis eq. 5.169-5.194): ``p_Bcc − p_Tcc = Σ (V_r − V)ᵀ (F*_r − F*)`` over the four
    links ``− (ẋ_r − ẋ)(f_cr − f_c)`` (the zero-mass objects and the moment-free joints add nothing).
    """

    name: str

    def forward(self, graph, sample, v_base):
        v = sample.chain_velocities(self.name)
        (tip,) = graph.tip_cuts(self.name)
        out = {f"{self.name}.{k}": getattr(v, k) for k in _BODY_FRAMES}
        out[tip.name] = v.tcc
        out[f"{self.name}.xdot"] = (sample.stroke_rate(self.name), 0.0, 0.0)
        return out

    def backward(self, graph, sample, tip_forces):
        (tip,) = graph.tip_cuts(self.name)
        fs = sample.net(self.name)
        cf = distribute_forces(sample.chain_transforms(self.name), sample.chain_q2(self.name), tip_forces[tip.name],
                               fs)
        return cf.bcc, {"forces": cf, "net": fs, "f_c": cf.f_c}

    def net_power(self, graph, v_r, v, f_r, f):
        er, ea = f_r.extras[self.name], f.extras[self.name]
        p = 0.0
        for k in _BODY_FRAMES:
            key = f"{self.name}.{k}"
            p += virtual_power_flow(v_r[key], v[key], getattr(er["net"], k), getattr(ea["net"], k))
        key = f"{self.name}.xdot"
        return p - (v_r[key][0] - v[key][0]) * (er["f_c"] - ea["f_c"])
