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
:mod:`vdc.jit`); the chain's constants travel as
one :class:`ChainParams` (a float vector in the controller:
:func:`pack_chain`, :func:`chain_params`).  :class:`ClosedChainModel` calls
them with its own.
"""

from __future__ import annotations

import numpy as np

from systems.boom.params.geometry import ClosedChainGeometry
from systems.boom.params.rigid import ClosedChainBodies
from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics
from vdc.planar import G_MAGNITUDE, PlanarTransform, Vec3, theta_vector
from vdc.subsystems.closed_chain import (  # the per-sample functions live in the VDC library
    CHAIN_SLOTS,
    CHAIN_THETA,
    SIN_GAMMA_MIN,
    ChainForces,
    ChainFrames,
    ChainParams,
    ChainState,
    ChainTransforms,
    ChainVPF,
    NetForces,
    chain_actual,
    chain_params,
    chain_required,
    chain_vpfs,
    distribute_forces,
    internal_force,
    load_distribution,
    net_forces,
    pack_chain,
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


