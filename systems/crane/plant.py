"""The crane plant: the MuJoCo model of :mod:`systems.crane.model` plus one hydraulic actuator per cylinder.

One physics sub-step (:meth:`CranePlant.step`), as the boom's
(:mod:`systems.boom.plant`): for each cylinder k, read the stroke x_k and
rate ẋ_k of slide ``piston{k}``, advance its own
:class:`hydraulics.HydraulicActuator` over [t, t + Δt] with the held valve
voltage u_k (it returns f_c,k), apply f_c,k to actuator ``cylinder{k}``;
apply the environment's sprung law (:class:`systems.crane.params.EnvironmentParams`)
to the plate's slide joint; then ``mj_step2`` and ``mj_step1``.

Ground truth (:data:`TRUTH_NAMES`, SI, planar frame of :mod:`systems.crane.params`:
X outward, Y up, origin joint 1):

* ``q1``, ``q2`` (rad), ``q1_dot``, ``q2_dot`` (rad/s); ``x1``, ``x2`` (m),
  ``x1_dot``, ``x2_dot`` (m/s) strokes;
* ``x``, ``y`` (m): the end effector {G} (the foot sphere's centre);
* ``p_a1, p_b1, p_a2, p_b2`` (Pa gauge), ``f_p1, f_p2`` (N, A_a p_a − A_b p_b),
  ``f_c1, f_c2`` (N, piston forces), ``f_fric1, f_fric2`` (N);
* ``f_contact_true`` (N): Y component in {C} of the force the end effector
  exerts on the plate (negative: pushing down), from MuJoCo's contact
  forces; ``f_contact_x_true`` (N) its X component; never given to the controller;
  its X component ``f_contact_x_true`` is the sliding friction the plant
  applies (regularised Coulomb, μ of :class:`systems.crane.params.EnvironmentParams`);
* ``plate_deflection`` (m, ≥ 0 down), ``plate_spring_force`` (N, upward);
* ``loop_gap1``, ``loop_gap2`` (m): the two triangles' closure gaps.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np

from hydraulics import HydraulicActuator
from hydraulics.actuator import STATE_FIELDS
from systems.crane.model import ACTUATORS, BOOM_JOINT, FOOT_GEOM, JIB_JOINT, PISTONS, PLATE_GEOM, PLATE_SLIDE, CraneModel

#: Speed of the regularised Coulomb friction foot-on-plate (m/s): 95 % of μN at 9 mm/s.
FRICTION_SPEED_M_S = 0.005

TRUTH_NAMES = (
    "q1", "q2", "q1_dot", "q2_dot", "x1", "x2", "x1_dot", "x2_dot", "x", "y",
    "p_a1", "p_b1", "p_a2", "p_b2", "f_p1", "f_p2", "f_c1", "f_c2", "f_fric1", "f_fric2",
    "f_contact_true", "f_contact_x_true", "plate_deflection", "plate_spring_force", "loop_gap1", "loop_gap2",
)


class CranePlant:
    """:class:`scenarios.protocols.Plant` of seed 001's crane.

    Parameters
    ----------
    built : systems.crane.model.CraneModel
    actuators : (HydraulicActuator, HydraulicActuator)
        One per cylinder, state already set.
    """

    command_names = ("u1", "u2")
    truth_names = TRUTH_NAMES

    def __init__(self, built: CraneModel, actuators: tuple[HydraulicActuator, HydraulicActuator]) -> None:
        if len(actuators) != 2:
            raise ValueError(f"the crane has two cylinders, got {len(actuators)} actuators")
        self.built = built
        self.model = m = built.model
        self.data = mujoco.MjData(m)
        self.actuators = tuple(actuators)
        self.env = built.config.params.environment
        self.last_command: tuple[float, ...] = (0.0, 0.0)
        self._x_adr = tuple(int(m.jnt_qposadr[m.joint(p).id]) for p in PISTONS)
        self._v_adr = tuple(int(m.jnt_dofadr[m.joint(p).id]) for p in PISTONS)
        self._act = tuple(int(m.actuator(a).id) for a in ACTUATORS)
        self._q_adr = tuple(int(m.jnt_qposadr[m.joint(j).id]) for j in (BOOM_JOINT, JIB_JOINT))
        self._qd_adr = tuple(int(m.jnt_dofadr[m.joint(j).id]) for j in (BOOM_JOINT, JIB_JOINT))
        self._foot_site = int(m.site("foot_centre").id)
        self._j1 = int(m.site("joint1").id)
        self._eyes = tuple((int(m.site(f"rod{k}_eye").id), int(m.site(p).id))
                           for k, p in ((1, "boom_cyl1_pin"), (2, "jib_cyl2_pin")))
        self._dt = float(m.opt.timestep)
        self.has_plate = built.config.plate_top_y_m is not None
        if self.has_plate:
            self._plate_q = int(m.jnt_qposadr[m.joint(PLATE_SLIDE).id])
            self._plate_v = int(m.jnt_dofadr[m.joint(PLATE_SLIDE).id])
            self._foot_geom = int(m.geom(FOOT_GEOM).id)
            self._plate_geom = int(m.geom(PLATE_GEOM).id)
        self._force6 = np.zeros(6)
        self._contact = (0.0, 0.0)
        self._friction = 0.0
        self._vel6 = np.zeros(6)
        self._payload_body = int(m.body("payload").id)
        mujoco.mj_forward(m, self.data)

    # -- the protocol -------------------------------------------------------
    def start(self) -> None:
        mujoco.mj_step1(self.model, self.data)

    def step(self, command: Sequence[float]) -> None:
        d = self.data
        self.last_command = command
        qpos, qvel, ctrl = d.qpos, d.qvel, d.ctrl
        for k in (0, 1):
            ctrl[self._act[k]] = self.actuators[k].step(command[k], qpos.item(self._x_adr[k]),
                                                        qvel.item(self._v_adr[k]), self._dt)
        if self.has_plate:
            d.qfrc_applied[self._plate_v] = self.plate_force(qpos.item(self._plate_q), qvel.item(self._plate_v))
            self._apply_friction()
        mujoco.mj_step2(self.model, d)
        if self.has_plate:
            # Contacts and their forces are consistent only here (mj_step1 recomputes the contact list).
            self._contact = self.contact_force()
        mujoco.mj_step1(self.model, d)

    def _apply_friction(self) -> None:
        """Sliding friction on the foot, F_t = −μ N tanh(v / v_s), at the contact point (N from the last step).

        A regularised Coulomb law (v_s = :data:`FRICTION_SPEED_M_S`): the foot's contact point slides
        along X of {C}; N is the last physics step's normal force.  Applied to the payload body as a
        force and moment about its centre of mass (``xfrc_applied``).
        """
        d = self.data
        normal = -self._contact[1]  # the foot pushes down: f_y < 0
        b = self._payload_body
        if normal <= 0.0:
            d.xfrc_applied[b] = 0.0
            self._friction = 0.0
            return
        foot = d.site_xpos[self._foot_site]
        r = self.built.config.params.geometry.foot_radius_m
        cx, cz = foot[0], foot[2] - r
        # Velocity of the contact point on the payload body.
        mujoco.mj_objectVelocity(self.model, d, mujoco.mjtObj.mjOBJ_SITE, self._foot_site, self._vel6, 0)
        wy = self._vel6[1]
        vx = self._vel6[3] + wy * (-r)  # v_c = v_foot + ω × (c − foot), ω along y: (ω×r)_x = ω_y r_z
        f = -self.env.friction_coefficient * normal * math.tanh(vx / FRICTION_SPEED_M_S)
        com = d.xipos[b]
        frc = d.xfrc_applied[b]
        frc[:] = 0.0
        frc[0] = f
        frc[4] = (cz - com[2]) * f  # torque about y: (r × F)_y = r_z F_x − r_x F_z
        self._friction = f

    def plate_force(self, q_m: float, qd_m_s: float) -> float:
        """Upward force on the plate (N) at slide position q (≤ 0) and rate q̇: spring F(−q) and damper."""
        deflection = -q_m
        if deflection <= 0.0:
            return 0.0
        return self.env.spring_force_n(deflection) - self.env.damping_n_s_per_m * qd_m_s

    def check(self, t_s: float) -> None:
        d = self.data
        bad = d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number
        if bad > 0 or not (np.all(np.isfinite(d.qpos)) and all(math.isfinite(a.p_a_pa) for a in self.actuators)):
            raise FloatingPointError(f"crane simulation diverged at t={t_s:.4f} s")

    def contact_force(self) -> tuple[float, float]:
        """(X, Y) force (N) the foot exerts on the plate, in the crane's planar frame.

        Valid after ``mj_step2`` or ``mj_forward`` (contact list and forces of the same solve); the
        plant keeps the value of the last physics step for :meth:`truth`."""
        if not self.has_plate:
            return 0.0, 0.0
        d = self.data
        fx = fz = 0.0
        for i in range(d.ncon):
            con = d.contact[i]
            pair = (con.geom1, con.geom2)
            if pair == (self._foot_geom, self._plate_geom):
                sign = 1.0  # contact force acts on geom2 along +normal (frame row 0) from geom1
            elif pair == (self._plate_geom, self._foot_geom):
                sign = -1.0
            else:
                continue
            mujoco.mj_contactForce(self.model, d, i, self._force6)
            frame = con.frame.reshape(3, 3)
            f_world = frame.T @ self._force6[:3]
            # mj_contactForce gives the force of geom1 on geom2 in the contact frame (normal from geom1 to geom2).
            fx += sign * f_world[0]
            fz += sign * f_world[2]
        return float(fx), float(fz)

    def truth(self) -> tuple[float, ...]:
        d = self.data
        a1, a2 = self.actuators
        foot = d.site_xpos[self._foot_site]
        j1 = d.site_xpos[self._j1]
        fy = self._contact[1]
        fx = -self._friction  # what the foot exerts on the plate along X
        gaps = tuple(float(np.linalg.norm(d.site_xpos[a] - d.site_xpos[b])) for a, b in self._eyes)
        if self.has_plate:
            qp, vp = float(d.qpos[self._plate_q]), float(d.qvel[self._plate_v])
            defl, spring = -qp, self.env.spring_force_n(-qp)
        else:
            defl = spring = 0.0
        return (
            float(d.qpos[self._q_adr[0]]), float(d.qpos[self._q_adr[1]]),
            float(d.qvel[self._qd_adr[0]]), float(d.qvel[self._qd_adr[1]]),
            float(d.qpos[self._x_adr[0]]), float(d.qpos[self._x_adr[1]]),
            float(d.qvel[self._v_adr[0]]), float(d.qvel[self._v_adr[1]]),
            float(foot[0] - j1[0]), float(foot[2] - j1[2]),
            a1.p_a_pa, a1.p_b_pa, a2.p_a_pa, a2.p_b_pa, a1.force_pressure_n, a2.force_pressure_n,
            a1.force_output_n, a2.force_output_n, a1.force_friction_n, a2.force_friction_n,
            fy, fx, defl, spring, gaps[0], gaps[1],
        )  # fmt: skip

    # -- state ----------------------------------------------------------------
    def get_state(self) -> np.ndarray:
        """(qpos, qvel, both actuators' hydraulic states)."""
        return np.concatenate([self.data.qpos, self.data.qvel] +
                              [np.asarray(a.state, dtype=float) for a in self.actuators])

    def set_state(self, x: np.ndarray) -> None:
        nq, nv = self.model.nq, self.model.nv
        x = np.asarray(x, dtype=float)
        n = len(STATE_FIELDS)
        if x.shape != (nq + nv + 2 * n,):
            raise ValueError(f"state must have shape ({nq + nv + 2 * n},), got {x.shape}")
        self.data.qpos[:] = x[:nq]
        self.data.qvel[:] = x[nq:nq + nv]
        for k, act in enumerate(self.actuators):
            for name, value in zip(STATE_FIELDS, x[nq + nv + k * n: nq + nv + (k + 1) * n]):
                setattr(act, name, float(value))
        mujoco.mj_forward(self.model, self.data)

    def static_forces(self, q1: float, q2: float) -> tuple[float, float]:
        """Piston forces (N) that hold the crane still at (q1, q2) without contact: virtual work on MuJoCo's
        potential energy (finite differences), an independent second method to the controller's eq. 15 recursion."""
        m = self.model
        d = mujoco.MjData(m)
        kin = self.built.kinematics

        def pot(a: float, b: float) -> float:
            d.qpos[:] = self.built.qpos_for(a, b)
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            return float(sum(m.body_mass[i] * d.xipos[i][2] for i in range(m.nbody) if m.body_gravcomp[i] == 0.0)
                         * -m.opt.gravity[2])

        e = 1e-6
        tau1 = (pot(q1 + e, q2) - pot(q1 - e, q2)) / (2 * e)
        tau2 = (pot(q1, q2 + e) - pot(q1, q2 - e)) / (2 * e)
        l1, l2 = kin.levers(q1, q2)
        return tau1 / l1, tau2 / l2

    def reset_at(self, q1: float, q2: float, *, p_b_pa: float = 3.0e6) -> None:
        """At rest at (q1, q2), loops closed, chamber pressures balancing the static load (rod side ``p_b_pa``)."""
        d = self.data
        d.qpos[:] = self.built.qpos_for(q1, q2)
        d.qvel[:] = 0.0
        d.time = 0.0
        d.ctrl[:] = 0.0
        d.qfrc_applied[:] = 0.0
        for w in d.warning:
            w.number = 0
        self._contact = (0.0, 0.0)
        forces = self.static_forces(q1, q2)
        for act, f in zip(self.actuators, forces):
            cyl = act.params.cylinder
            p_a = (f + cyl.piston_area_b_m2 * p_b_pa) / cyl.piston_area_a_m2
            act.reset(p_a_pa=p_a, p_b_pa=p_b_pa)
        for k in (0, 1):
            d.ctrl[self._act[k]] = forces[k]
        mujoco.mj_forward(self.model, d)
