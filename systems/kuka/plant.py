"""The KUKA 361 plant: MuJoCo plus six current-controlled drives, one physics step at a time.

Implements :class:`scenarios.protocols.Plant`.  The command is six motor
current references (A).  Every physics step, per joint k::

    i_k   = clip(i_ref_k, ±i_max_k)                       # current limit (the amplifier's)
    τ_k   = |N_k| K_t,k i_k                               # link torque of the drive
          − k_c,k tanh(q̇_k / v_s)                         # regularised Coulomb friction (link side)
          − d_k                                           # the identified constant torque (offset)
          + τ_spring(q2)   (k = 2)                        # the axis-2 spring (params.spring_torque_nm)
    data.ctrl[k] = τ_k;  mj_step                          # viscous friction and the rotor armature are
                                                          # the joint's damping/armature (implicitfast)

Ground truth (:data:`TRUTH_NAMES`, SI, never to the controller): the joint
angles and rates, the applied currents and drive torques, each ball's
normal force from ``mj_contactForce`` (≥ 0, along the plate's true normal),
their sum ``f_z_true``, the contact moments ``m_x_true``/``m_y_true`` (the
wrench the balls exert on the plate about the x/y axes of the nominal plate
frame through the ball circle's centre), the number of balls in contact,
and the ball circle's centre in the nominal plate frame (``x_true``,
``y_true``, ``z_true``; z of the balls' lowest points, so 0 on the nominal
plate).  Contact values are those of the last physics step (≤ 0.5 ms old),
as the wrist sensor's.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from systems.kuka.model import build_model
from systems.kuka.params import TIMESTEP_S, KukaParams, spring_torque_nm

JOINTS = tuple(f"j{k}" for k in range(1, 7))
TRUTH_NAMES = (
    *(f"q{k}" for k in range(1, 7)), *(f"qd{k}" for k in range(1, 7)),
    *(f"i{k}_applied" for k in range(1, 7)), *(f"tau{k}" for k in range(1, 7)),
    "fn_ball1", "fn_ball2", "fn_ball3", "f_z_true", "m_x_true", "m_y_true", "balls_in_contact",
    "x_true", "y_true", "z_true",
)


class KukaPlant:
    """The arm, its end-effector and the plate.

    Parameters
    ----------
    params : KukaParams, optional
    plate_tilt_deg : float, optional
        The plate's true tilt about its x axis (deg); default :attr:`PlateParams.tilt_deg`.
    timestep_s : float
        Physics step (s).
    friction : bool
        Coulomb friction and offsets on (the viscous part is the joints' damping either way).
    """

    command_names = tuple(f"i{k}_ref" for k in range(1, 7))
    truth_names = TRUTH_NAMES

    def __init__(self, params: KukaParams | None = None, *, plate_tilt_deg: float | None = None,
                 timestep_s: float = TIMESTEP_S, friction: bool = True) -> None:
        self.params = KukaParams() if params is None else params
        self.tilt_deg = self.params.plate.tilt_deg if plate_tilt_deg is None else float(plate_tilt_deg)
        self.model = build_model(self.params, plate_tilt_deg=self.tilt_deg, timestep_s=timestep_s)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._qadr = np.array([int(m.joint(j).qposadr[0]) for j in JOINTS])
        self._dadr = np.array([int(m.joint(j).dofadr[0]) for j in JOINTS])
        self._act = np.array([int(m.actuator(f"drive{k}").id) for k in range(1, 7)])
        self._balls = {int(m.geom(f"ball{i}").id): i - 1 for i in range(1, 4)}
        self._plate = int(m.geom("plate").id)
        self._ee = int(m.body("end_effector").id)
        drives = self.params.drives
        self._kt = np.array([d.torque_per_amp_nm_a for d in drives])
        self._imax = np.array([d.current_limit_a for d in drives])
        on = 1.0 if friction else 0.0
        self._kc = on * np.array([d.coulomb_nm for d in drives])
        self._vs = np.array([d.friction_velocity_rad_s for d in drives])
        self._offset = on * np.array([d.offset_nm for d in drives])
        self._current = np.zeros(6)
        self._torque = np.zeros(6)
        self._plate_origin = np.array(self.params.plate.top_center_m)
        ee = self.params.end_effector
        self._ball_circle_center_ee = np.array((0.0, 0.0, ee.ball_center_z_m + ee.ball_radius_m))
        self._wrench = np.zeros(6)
        self.reset()

    # -- set-up ---------------------------------------------------------------
    def reset(self, q_rad: Sequence[float] | None = None) -> None:
        """At rest at ``q_rad`` (rad, default zeros), t = 0."""
        q = np.zeros(6) if q_rad is None else np.asarray(q_rad, dtype=float)
        if q.shape != (6,) or not np.all(np.isfinite(q)):
            raise ValueError(f"q_rad must be 6 finite angles (rad), got {q_rad!r}")
        self.set_state(np.concatenate((q, np.zeros(6))), time_s=0.0)
        self._current[:] = 0.0
        self._torque[:] = 0.0

    def joint_torques(self, current_a: Sequence[float], q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The joint torques (N m) of the drive law for currents ``current_a`` (A, already clipped)."""
        tau = self._kt * np.asarray(current_a) - self._kc * np.tanh(qd / self._vs) - self._offset
        tau[1] += spring_torque_nm(self.params, float(q[1]))
        return tau

    # -- the Plant protocol ---------------------------------------------------------
    def start(self) -> None:
        """Everything of the initial state, sensors and contacts included (``mj_forward``)."""
        mujoco.mj_forward(self.model, self.data)

    def step(self, command: Sequence[float]) -> None:
        """One physics step with the current references ``command`` (A) held."""
        d = self.data
        i = np.clip(np.asarray(command, dtype=float), -self._imax, self._imax)
        q, qd = d.qpos[self._qadr], d.qvel[self._dadr]
        tau = self.joint_torques(i, q, qd)
        d.ctrl[self._act] = tau
        self._current, self._torque = i, tau
        mujoco.mj_step(self.model, self.data)

    def ball_normal_forces(self) -> np.ndarray:
        """Each ball's normal force (N, ≥ 0) from ``mj_contactForce`` over the current contacts."""
        m, d = self.model, self.data
        fn = np.zeros(3)
        f6 = np.zeros(6)
        for c in range(d.ncon):
            con = d.contact[c]
            g1, g2 = int(con.geom1), int(con.geom2)
            ball = self._balls.get(g1, self._balls.get(g2))
            if ball is None or self._plate not in (g1, g2):
                continue
            mujoco.mj_contactForce(m, d, c, f6)
            fn[ball] += f6[0]
        return fn

    def contact_wrench_on_plate(self) -> tuple[float, float, float]:
        """(f_z N, m_x N m, m_y N m): the balls' wrench on the plate in the nominal plate frame, about the
        ball circle's centre (f_z > 0 pressing)."""
        m, d = self.model, self.data
        f6 = np.zeros(6)
        force = np.zeros(3)
        moment = np.zeros(3)
        R = d.xmat[self._ee].reshape(3, 3)
        center = d.xpos[self._ee] + R @ self._ball_circle_center_ee
        for c in range(d.ncon):
            con = d.contact[c]
            g1, g2 = int(con.geom1), int(con.geom2)
            if self._plate not in (g1, g2) or (g1 not in self._balls and g2 not in self._balls):
                continue
            mujoco.mj_contactForce(m, d, c, f6)
            frame = con.frame.reshape(3, 3)  # rows: normal (geom1 → geom2), tangents
            f_on_geom2 = frame.T @ f6[:3]    # world: the force geom1 exerts on geom2
            f_on_plate = f_on_geom2 if g2 == self._plate else -f_on_geom2
            force += f_on_plate
            moment += np.cross(con.pos - center, f_on_plate)
        # nominal plate frame = world axes; f_z > 0 pressing = −(force along +z)
        return -force[2], moment[0], moment[1]

    def truth(self) -> tuple[float, ...]:
        """Ground truth now, in the order of :data:`TRUTH_NAMES`."""
        d = self.data
        fn = self.ball_normal_forces()
        fz, mx, my = self.contact_wrench_on_plate()
        R = d.xmat[self._ee].reshape(3, 3)
        center = d.xpos[self._ee] + R @ self._ball_circle_center_ee - self._plate_origin
        return (*d.qpos[self._qadr], *d.qvel[self._dadr], *self._current, *self._torque,
                *fn, float(fn.sum()), mx, my, float(np.count_nonzero(fn > 0.0)), *center)

    def check(self, t_s: float) -> None:
        """Raise ``FloatingPointError`` naming ``t_s`` if the state is not finite."""
        if not (np.all(np.isfinite(self.data.qpos)) and np.all(np.isfinite(self.data.qvel))):
            raise FloatingPointError(f"kuka simulation diverged at t={t_s:.4f} s")

    # -- state --------------------------------------------------------------------
    def get_state(self) -> np.ndarray:
        """(q (6) rad, q̇ (6) rad/s)."""
        d = self.data
        return np.concatenate((d.qpos[self._qadr], d.qvel[self._dadr]))

    def set_state(self, x: Sequence[float], *, time_s: float | None = None) -> None:
        """Set (q, q̇) and recompute everything that follows (``mj_forward``)."""
        x = np.asarray(x, dtype=float)
        d = self.data
        d.qpos[self._qadr], d.qvel[self._dadr] = x[:6], x[6:12]
        if time_s is not None:
            d.time = float(time_s)
        mujoco.mj_forward(self.model, d)

    def end_effector_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """(world position of C (m), ^W R_EE) now: for scenarios' set-up (not for controllers)."""
        d = self.data
        return d.site_xpos[self.model.site("wrist_c").id].copy(), d.xmat[self._ee].reshape(3, 3).copy()


def hold_torques(plant: KukaPlant, q_rad: Sequence[float]) -> np.ndarray:
    """The link torques (N m) that hold ``q_rad`` at rest: gravity minus the spring (no friction)."""
    plant.set_state(np.concatenate((np.asarray(q_rad, dtype=float), np.zeros(6))))
    tau = plant.data.qfrc_bias[plant._dadr].copy()
    tau[1] -= spring_torque_nm(plant.params, float(q_rad[1]))
    return tau + plant._offset

