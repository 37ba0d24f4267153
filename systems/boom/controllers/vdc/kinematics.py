"""Closed-chain kinematics (thesis Sec. 5.3.1, 5.5.1, and eq. 5.30-5.31).

Frames (see the docstring of :mod:`systems.boom.params.geometry`; planar, x and y in the
plane of motion, y up, z out of the plane; the inertial frame {I} (the thesis'
{B}) sits at the boom pivot with x horizontal, toward the boom tip at θ = 0):

=========  =================  ================================================
frame      origin             x axis
=========  =================  ================================================
{Bcc}      boom pivot         from the cylinder base pin to the pivot (fixed)
{B1}/{B2}  = {Bcc}            = {Bcc}
{B11}      boom pivot         toward the rod-eye pin, ``^B1 R_B11 = rot_z(q)``
{T1}       rod-eye pin        = {B11}, ``^B11 r = (L2, 0)``
{B21}      cylinder base pin  along the cylinder, ``^B2 R_B21 = rot_z(q1)``,
                              ``^B2 r = (-L1, 0)``
{B22}      rod-eye pin        = {B21} axes (on the piston),
                              ``^B21 r = (x + x0, 0)``
{T2}       rod-eye pin        ``^B22 R_T2 = rot_z(q2)``, coincides with {T1}
{Tcc}      = {T1} = {T2}
{B3}       beam root          along the beam: ``^Tcc R_B3 = rot_z(a2)``,
                              ``^Tcc r`` from :meth:`ClosedChainGeometry.rod_pin_boom`
=========  =================  ================================================

Angles are signed, counter-clockwise positive: ``q = Φ_q + θ`` (eq. 5.32)
with ``Φ_q = -147.98°``, and q, q1, q2 are all negative (clockwise) with
``q = q1 + q2``.  With these frames eq. 5.34-5.39 hold as printed.

Velocities.  All frame velocities are ``[v_x, v_y, ω_z]`` of the frame
expressed in that same frame (planar 3-tuples, or 6-D arrays from the
``spatial_*`` methods).  They are linear in θ̇, so the *required* velocities
of eq. 5.84-5.90 are the same functions evaluated at the *measured*
configuration with θ̇_r in place of θ̇ (the U matrices depend on the measured
configuration only).  Two misprints of the thesis are corrected:

* eq. 5.88 prints ``^B22 V_r = ^B21 U_B22 ^B21 V_r + x_f ẋ``: the U needs a
  transpose (as in eq. 5.44 / 3.17) and ``ẋ`` must be the required ``ẋ_r`` of
  eq. 5.81;
* eq. 5.89 prints ``^T2 V_r = ^B22 U_T2 ^B22 V_r + z_τ q̇2r``: the U needs a
  transpose (as in eq. 5.45).

The time derivatives ``d/dt(^A V_r)`` needed by the regressor (eq. 5.92-5.102)
are given analytically by :meth:`ClosedChainKinematics.frame_accelerations`.

The per-sample functions (:func:`chain_state`, :func:`chain_frame_velocities`,
:func:`chain_frame_accelerations`, :func:`chain_transforms`,
:func:`chain_frame_angles`) are plain functions over floats and tuples
(numba-compilable, :mod:`vdc.jit`); the methods of
:class:`ClosedChainKinematics` call them with its constants.

Nothing here imports mujoco.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from hydraulics.params import CylinderParams
from systems.boom.params.geometry import ClosedChainGeometry
from vdc import spatial
from vdc.planar import PlanarTransform, Vec3, transform_velocity
from vdc.subsystems.closed_chain import (  # the per-sample functions live in the VDC library
    ChainFrames,
    ChainState,
    ChainTransforms,
    chain_frame_accelerations,
    chain_frame_angles,
    chain_frame_velocities,
    chain_state,
    chain_transforms,
)

__all__ = [
    "ChainFrames",
    "ChainState",
    "ChainTransforms",
    "ClosedChainKinematics",
    "chain_frame_accelerations",
    "chain_frame_angles",
    "chain_frame_velocities",
    "chain_state",
    "chain_transforms",
]

_TWO_PI = 2.0 * math.pi


def _wrap(angle: float) -> float:
    return (angle + math.pi) % _TWO_PI - math.pi


@dataclass(frozen=True)
class ClosedChainKinematics:
    """Kinematics of the base / boom link / cylinder / piston closed chain.

    Build once (``ClosedChainKinematics()``, ``ClosedChainKinematics(geom)`` or
    ``ClosedChainKinematics(geom, cylinder)``) and call :meth:`state` once per control step; the other methods take the
    returned :class:`ChainState`.  All methods are pure.

    Parameters
    ----------
    geometry : params.ClosedChainGeometry
        Arm lengths, angles and x0 (defaults: Table 2.1 with the equal-arm
        reconstruction of :mod:`systems.boom.params.geometry`).
    cylinder : hydraulics.params.CylinderParams
        The cylinder in the chain; only its stroke is used (the piston range
        ``0 <= x <= stroke`` and with it ``theta_min``/``theta_max``).
        Default: the thesis cylinder Ø35/25-300.

    Raises
    ------
    ValueError
        If the geometry's angles do not close (the {B11} angle ``φ_B1 + q``
        must equal the direction of the rod-eye pin, i.e.
        ``a1 + a2 + q_horizontal = 90°`` for the Table 2.1 layout), or if
        the cylinder's full stroke would straighten the chain.
    """

    geometry: ClosedChainGeometry = field(default_factory=ClosedChainGeometry)
    cylinder: CylinderParams = field(default_factory=CylinderParams)
    l1: float = field(init=False, repr=False)
    l2: float = field(init=False, repr=False)
    x0: float = field(init=False, repr=False)
    stroke: float = field(init=False, repr=False)
    phi_q: float = field(init=False, repr=False)
    b1_angle: float = field(init=False, repr=False)
    b3_angle_in_tcc: float = field(init=False, repr=False)
    tcc_b3: PlanarTransform = field(init=False, repr=False)
    b11_t1: PlanarTransform = field(init=False, repr=False)
    theta_min: float = field(init=False, repr=False)
    theta_max: float = field(init=False, repr=False)
    _b3_unit: tuple[float, float] = field(init=False, repr=False)
    _l1l2: float = field(init=False, repr=False)
    _lsq: float = field(init=False, repr=False)
    _dsq: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        g = self.geometry
        stroke = self.cylinder.stroke_m
        g.check_stroke(stroke)
        put = object.__setattr__
        l1, l2 = g.l1, g.l2
        put(self, "l1", l1)
        put(self, "l2", l2)
        put(self, "x0", g.x0)
        put(self, "stroke", stroke)
        put(self, "phi_q", g.phi_q_rad)
        bx, by = g.base_pin_xz()
        b1_angle = math.atan2(-by, -bx)  # x of {B1}: base pin -> pivot
        put(self, "b1_angle", b1_angle)
        u, w = g.rod_pin_boom()
        beta = math.atan2(w, u)  # direction of the rod-eye pin from the boom axis (= -a2)
        mismatch = _wrap(b1_angle + g.phi_q_rad - beta)
        if abs(mismatch) > 1e-9:
            raise ValueError(
                f"geometry angles do not close: phi_B1 + Phi_q - angle(rod pin) = "
                f"{math.degrees(mismatch)!r} deg (need a1_deg + a2_deg + q_horizontal_deg = 90)"
            )
        # {B3}: on the boom axis below/above the rod-eye pin, x along the beam.
        # Offset rod pin -> B3 is (0, -w) in boom axes, rotated into {Tcc} by -beta.
        cb, sb = math.cos(-beta), math.sin(-beta)
        tcc_b3 = PlanarTransform(cb, sb, -sb * (-w), cb * (-w))
        put(self, "b3_angle_in_tcc", -beta)
        put(self, "tcc_b3", tcc_b3)
        put(self, "b11_t1", PlanarTransform(1.0, 0.0, l2, 0.0))
        ux, uy, _ = transform_velocity(tcc_b3, (0.0, l2, 1.0))
        put(self, "_b3_unit", (ux, uy))
        put(self, "_l1l2", l1 * l2)
        put(self, "_lsq", l1 * l1 + l2 * l2)
        put(self, "_dsq", l1 * l1 - l2 * l2)
        put(self, "theta_min", self.theta_from_stroke(0.0, 0.0)[0])
        put(self, "theta_max", self.theta_from_stroke(stroke, 0.0)[0])

    # ------------------------------------------------------------------
    # Configuration
    # ------------------------------------------------------------------
    def state(self, theta: float) -> ChainState:
        """Closed-chain configuration for the boom angle θ (eq. 5.32-5.39).

        Parameters
        ----------
        theta : float
            Measured boom angle θ (rad).

        Returns
        -------
        ChainState
            q (5.32), x (5.34), q1 (5.35), q2 (5.36) and the velocity factors
            of eq. 5.37-5.39 (and their derivatives).

        Raises
        ------
        ValueError
            If ``q = Φ_q + θ`` is not in (-π, 0) (chain folded or straight:
            eq. 5.37-5.39 singular).  Angles outside the stroke but inside
            that range are accepted (use :meth:`in_stroke` to check).
        """
        try:
            return chain_state(theta, self.phi_q, self.l1, self.l2, self.x0, self._lsq, self._l1l2, self._dsq)
        except ValueError:
            raise ValueError(
                f"theta={theta!r} rad gives q={self.phi_q + theta!r} rad outside (-pi, 0): singular closed chain"
            ) from None

    def state_from_stroke(self, x: float) -> ChainState:
        """:meth:`state` for the piston position x (m) (eq. 5.34 inverted)."""
        return self.state(self.theta_from_stroke(x, 0.0)[0])

    def theta_from_stroke(self, x: float, x_dot: float) -> tuple[float, float]:
        """Inverse kinematics: (θ, θ̇) from the piston position and velocity.

        Parameters
        ----------
        x : float
            Stroke (m), 0 at the rest angle.
        x_dot : float
            Piston velocity (m/s).

        Returns
        -------
        (float, float)
            θ (rad) and θ̇ = ẋ / (∂x/∂q) (rad/s), eq. 5.34 and 5.37 inverted.

        Raises
        ------
        ValueError
            If x is not reachable or the chain is straight/folded there.
        """
        c = x + self.x0
        cos_q = (c * c - self._lsq) / (2.0 * self._l1l2)
        if not (c > 0.0 and -1.0 < cos_q < 1.0):
            raise ValueError(f"x={x!r} m is not reachable by this closed chain (cos q = {cos_q!r})")
        q = -math.acos(cos_q)
        kx = -self._l1l2 * math.sin(q) / c
        return q - self.phi_q, x_dot / kx

    def in_stroke(self, state: ChainState, *, tol_m: float = 0.0) -> bool:
        """True when ``-tol <= x <= stroke + tol``."""
        return -tol_m <= state.x <= self.stroke + tol_m

    # ------------------------------------------------------------------
    # Joint rates
    # ------------------------------------------------------------------
    @staticmethod
    def joint_rates(state: ChainState, theta_dot: float) -> tuple[float, float, float]:
        """``(ẋ, q̇1, q̇2)`` from ``q̇ = θ̇`` (eq. 5.33, 5.37-5.39), (m/s, rad/s, rad/s)."""
        return (state.dx_dq * theta_dot, state.dq1_dq * theta_dot, state.dq2_dq * theta_dot)

    @staticmethod
    def required_joint_rates(state: ChainState, theta_dot_r: float) -> tuple[float, float, float]:
        """``(ẋ_r, q̇1r, q̇2r)`` from ``q̇_r = θ̇_r`` (eq. 5.81-5.83).

        Same factors as :meth:`joint_rates`, at the *measured* configuration.
        """
        return (state.dx_dq * theta_dot_r, state.dq1_dq * theta_dot_r, state.dq2_dq * theta_dot_r)

    # ------------------------------------------------------------------
    # Frame velocities (planar fast path)
    # ------------------------------------------------------------------
    def frame_velocities(self, state: ChainState, theta_dot: float) -> ChainFrames[Vec3]:
        """Planar velocities of every frame, eq. 5.40-5.46 (and 5.30-5.31 for {B3}).

        Closed form of the chain of U-transforms (verified against the literal
        6-D chain, :meth:`spatial_frame_velocities`, in the tests):

        * {Bcc}, {B1}, {B2}: 0 (fixed);
        * {B11}: ``(0, 0, q̇)``;  {T1} = {T2} = {Tcc}: ``(0, L2 q̇, q̇)``;
        * {B21}: ``(0, 0, q̇1)``;  {B22}: ``(ẋ, (x + x0) q̇1, q̇1)``;
        * {B3}: ``^Tcc U_B3^T ^Tcc V``.

        Parameters
        ----------
        state : ChainState
            From :meth:`state`.
        theta_dot : float
            θ̇ (rad/s).  Pass θ̇_r for the required velocities (eq. 5.84-5.90).

        Returns
        -------
        ChainFrames of (v_x, v_y, ω_z)
            Each frame's velocity in its own axes (m/s, m/s, rad/s).
        """
        return chain_frame_velocities(state, theta_dot, self.l2, self._b3_unit)

    def required_frame_velocities(self, state: ChainState, theta_dot_r: float) -> ChainFrames[Vec3]:
        """Required velocities ``^A V_r`` of eq. 5.84-5.90 for the required θ̇_r.

        Identical to :meth:`frame_velocities` with θ̇_r (see the module
        docstring for the transpose / ``ẋ_r`` corrections of eq. 5.88-5.89).
        """
        return self.frame_velocities(state, theta_dot_r)

    def frame_accelerations(
        self, state: ChainState, theta_dot: float, theta_dot_r: float, theta_ddot_r: float
    ) -> ChainFrames[Vec3]:
        """Time derivatives ``d/dt(^A V_r)`` of the required frame velocities.

        ``^A V_r = J_A(θ) θ̇_r`` with θ the *measured* angle, so
        ``d/dt(^A V_r) = J_A(θ) θ̈_r + (∂J_A/∂θ) θ̇ θ̇_r``.  With
        ``theta_dot_r = theta_dot`` and ``theta_ddot_r = θ̈`` this is the actual
        acceleration ``d/dt(^A V)`` of eq. 3.8.

        Parameters
        ----------
        state : ChainState
        theta_dot : float
            Measured θ̇ (rad/s), rate of the configuration.
        theta_dot_r, theta_ddot_r : float
            θ̇_r (rad/s) and its time derivative (rad/s²).

        Returns
        -------
        ChainFrames of (a_x, a_y, α_z)
            In each frame's own axes (m/s², m/s², rad/s²) — derivatives of the
            body-frame components, as used by eq. 3.8, 3.13 and 5.92-5.102.
        """
        return chain_frame_accelerations(state, theta_dot, theta_dot_r, theta_ddot_r, self.l2, self._b3_unit)

    # ------------------------------------------------------------------
    # Transforms
    # ------------------------------------------------------------------
    def transforms(self, state: ChainState) -> ChainTransforms[PlanarTransform]:
        """Planar ``^A U_B`` between the chain frames at this configuration.

        See :class:`ChainTransforms` for the list; use with
        :func:`vdc.planar.transform_force` / :func:`vdc.planar.transform_velocity`.
        """
        return chain_transforms(state, self.l1, self.b11_t1, self.tcc_b3)

    def spatial_transforms(self, state: ChainState) -> ChainTransforms[NDArray[np.float64]]:
        """6×6 ``^A U_B`` (eq. 3.5) between the chain frames (fresh arrays)."""
        u = spatial.u_matrix_z
        b2_b21 = u(state.q1, (-self.l1, 0.0))
        b21_b22 = u(0.0, (state.c, 0.0))
        b22_t2 = u(state.q2, (0.0, 0.0))
        return ChainTransforms(
            u(state.q, (0.0, 0.0)),
            u(0.0, (self.l2, 0.0)),
            b2_b21,
            b21_b22,
            b22_t2,
            self.tcc_u_b3_spatial(),
            b2_b21 @ b21_b22,
            b21_b22 @ b22_t2,
        )

    def tcc_u_b3_spatial(self) -> NDArray[np.float64]:
        """Constant 6×6 ``^Tcc U_B3`` of eq. 5.30-5.31 (fresh array).

        {B3} lies on the boom axis at ``L2 cos a2`` from the pivot, i.e. at
        ``L2 sin a2`` from the rod-eye pin perpendicular to the boom, rotated
        by ``+a2`` from {Tcc} so that its x runs along the beam.
        """
        t = self.tcc_b3
        return spatial.u_matrix_z(self.b3_angle_in_tcc, (t.rx, t.ry))

    def spatial_frame_velocities(
        self, state: ChainState, theta_dot: float
    ) -> ChainFrames[NDArray[np.float64]]:
        """6-D frame velocities by the literal chain of eq. 5.40-5.46 (reference).

        ``{T1}`` is computed from open chain 1 (eq. 5.42) and ``{T2}`` from open
        chain 2 (eq. 5.43-5.45); ``{Tcc}`` is taken as ``{T1}`` (eq. 5.46).  The
        closure ``^T1 V = ^T2 V`` is a test.  Pass θ̇_r for eq. 5.84-5.90.
        """
        u = self.spatial_transforms(state)
        xd, q1d, q2d = self.joint_rates(state, theta_dot)
        z_tau, x_f = spatial.Z_TAU, spatial.X_F
        v_bcc = np.zeros(6)  # fixed frame
        v_b1 = v_bcc.copy()  # eq. 5.40
        v_b2 = v_bcc.copy()
        v_b11 = u.b1_b11.T @ v_b1 + z_tau * theta_dot  # eq. 5.41 (q̇ = θ̇, 5.33)
        v_t1 = u.b11_t1.T @ v_b11  # eq. 5.42
        v_b21 = u.b2_b21.T @ v_b2 + z_tau * q1d  # eq. 5.43
        v_b22 = u.b21_b22.T @ v_b21 + x_f * xd  # eq. 5.44
        v_t2 = u.b22_t2.T @ v_b22 + z_tau * q2d  # eq. 5.45
        v_tcc = v_t1.copy()  # eq. 5.46
        v_b3 = u.tcc_b3.T @ v_tcc  # eq. 3.3 with ^Tcc U_B3
        return ChainFrames(v_bcc, v_b1, v_b11, v_t1, v_b2, v_b21, v_b22, v_t2, v_tcc, v_b3)

    # ------------------------------------------------------------------
    # Poses in the inertial frame
    # ------------------------------------------------------------------
    def frame_angles(self, state: ChainState) -> ChainFrames[float]:
        """Orientation φ_A of every frame's x axis in the inertial frame (rad).

        Use with :func:`vdc.planar.gravity_in_frame` for ``^A g`` (eq. 5.92).
        φ_B1 = 90° + a1, φ_B11 = φ_B1 + q = θ - a2, φ_B21 = φ_B1 + q1,
        φ_T2 = φ_B21 + q2 = φ_B11, φ_B3 = φ_B11 + a2 = θ.
        """
        return chain_frame_angles(state, self.b1_angle, self.b3_angle_in_tcc)

    def frame_origins(self, state: ChainState) -> ChainFrames[tuple[float, float]]:
        """Origin of every frame in the inertial plane, pivot at (0, 0) (m).

        Built along the chain ({B11} -> {T1}, {B2} -> {B21} -> {B22} -> {T2},
        {Tcc} -> {B3}); the tests compare it with :mod:`systems.boom.params.geometry`.
        """
        ang = self.frame_angles(state)
        o = (0.0, 0.0)
        cb, sb = math.cos(ang.b1), math.sin(ang.b1)
        base = (-self.l1 * cb, -self.l1 * sb)
        c11, s11 = math.cos(ang.b11), math.sin(ang.b11)
        t1 = (self.l2 * c11, self.l2 * s11)
        c21, s21 = math.cos(ang.b21), math.sin(ang.b21)
        b22 = (base[0] + state.c * c21, base[1] + state.c * s21)
        rx, ry = self.tcc_b3.rx, self.tcc_b3.ry
        b3 = (t1[0] + c11 * rx - s11 * ry, t1[1] + s11 * rx + c11 * ry)
        return ChainFrames(o, o, o, t1, o, base, b22, b22, t1, b3)

    def singularity_margins(self, state: ChainState) -> tuple[float, float, float]:
        """``(|sin q|, |sin q1|, |sin q2|)``: distances from the singularities of
        eq. 5.37-5.39 (ẋ/θ̇ vanishes at sin q = 0; 5.38-5.39 divide by sin q1, sin q2)."""
        return (abs(state.sin_q), abs(state.sin_q1), abs(state.sin_q2))
