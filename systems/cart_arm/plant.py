"""The cart-arm plant at run time: MuJoCo model and data plus the DC motors.

Implements :class:`scenarios.protocols.Plant`.  Every physics step::

    for each motor k:  f_k = motor_k.step(v_k, q̇_k)     # seed 004 eq. 7, q̇ at t
    data.ctrl = f                                         # joint force / torque
    mj_step2; mj_step1                                    # integrate to t + Δt

(the shape of :mod:`scenarios.loop`: actuator dynamics on the state after
``mj_step1``, then ``mj_step2`` integrates, then ``mj_step1`` computes
positions and velocities at t + Δt).  The motors' back-EMF and gear drag
(the C̄ of eq. 9/16) are thus applied explicitly, with the velocity at the
start of the step (see :mod:`systems.cart_arm.model` on the time step).  The
forearm motor drives the forearm's absolute angle through the wire: it reads
the speed of the tendon ``forearm_drive`` (φ̇2 = θ̇1 + tip-slope rate + θ̇2)
and its force acts along that tendon (:mod:`systems.cart_arm.model`).  The rotor inertias are joint armature in the model
(:mod:`systems.cart_arm.model`).

Ground truth (:attr:`CartArmPlant.truth_names`, SI):

* ``cart_x`` (m, the paper's y along the track), ``theta1``, ``theta2``
  (rad; θ2 articulated only), ``cart_v`` (m/s), ``theta1_dot``,
  ``theta2_dot`` (rad/s);
* ``tip_deflection1`` (m): arm-1 tip offset normal to the rigid arm line (the
  hub frame's x axis at θ1), positive toward +θ; ``tip_deflection2`` (m,
  articulated): forearm tip offset normal to the forearm's clamped root line
  (the elbow frame's x axis);
* ``tip1_x``, ``tip1_y`` [, ``tip2_x``, ``tip2_y``] (m): tip positions in the
  world frame;
* ``v0``, ``v1`` [, ``v2``] (V): applied (saturated) motor voltages;
  ``i0``, ``i1`` [, ``i2``] (A): armature currents; ``tau0``, ``tau1``
  [, ``tau2``] (N m): output-shaft torques of eq. 7 (without the rotor
  inertia term); ``cart_force`` (N): τ0/r on the cart.

Motor k's values are those of the last physics step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np

from systems.cart_arm.model import (
    ARM_MOTOR,
    CART_MOTOR,
    CART_SLIDE,
    ELBOW,
    FOREARM_MOTOR,
    HUB,
    CartArmModel,
    CartArmPlantConfig,
    build_cart_arm,
)
from motors import DCMotor

ONE_ARM_TRUTH = (
    "cart_x",
    "theta1",
    "cart_v",
    "theta1_dot",
    "tip_deflection1",
    "tip1_x",
    "tip1_y",
    "v0",
    "v1",
    "i0",
    "i1",
    "tau0",
    "tau1",
    "cart_force",
)
ARTICULATED_TRUTH = (
    "cart_x",
    "theta1",
    "theta2",
    "cart_v",
    "theta1_dot",
    "theta2_dot",
    "tip_deflection1",
    "tip_deflection2",
    "tip1_x",
    "tip1_y",
    "tip2_x",
    "tip2_y",
    "v0",
    "v1",
    "v2",
    "i0",
    "i1",
    "i2",
    "tau0",
    "tau1",
    "tau2",
    "cart_force",
)


def make_motors(built: CartArmModel) -> tuple[DCMotor, ...]:
    """The plant's motors in command order: cart (pulley 1/r), arm (1), forearm (wire n_w on φ2)."""
    p = built.params
    motors = [
        DCMotor.pulley(p.cart_motor, p.pulley_radius_m, name=CART_MOTOR),
        DCMotor(p.arm_motor, transmission=1.0, name=ARM_MOTOR),
    ]
    if built.articulated:
        motors.append(DCMotor(p.forearm_motor, transmission=p.elbow_ratio, name=FOREARM_MOTOR))
    return tuple(motors)


class CartArmPlant:
    """Cart + flexible arm(s) + DC motors (seed 004), one physics step at a time.

    Parameters
    ----------
    built : systems.cart_arm.model.CartArmModel, optional
        A compiled model; default ``build_cart_arm(config)``.
    config : systems.cart_arm.model.CartArmPlantConfig, optional
        Used when ``built`` is not given.

    Attributes
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
    built : CartArmModel
    motors : tuple of motors.DCMotor
        Cart, arm[, forearm] motors, in command order.
    command_names : tuple of str
        ``("v0", "v1"[, "v2"])``: armature voltages (V).
    truth_names : tuple of str
        See the module docstring.
    """

    def __init__(self, built: CartArmModel | None = None, *, config: CartArmPlantConfig | None = None) -> None:
        if built is None:
            built = build_cart_arm(config)
        elif config is not None and config != built.config:
            raise ValueError("give either built or config, not both with different configs")
        self.built = built
        self.model = built.model
        self.data = mujoco.MjData(self.model)
        self.motors = make_motors(built)
        self.articulated = built.articulated
        model = self.model
        joints = built.rigid_joint_names
        self._dof = tuple(int(model.jnt_dofadr[model.joint(j).id]) for j in joints)
        self._qadr = tuple(int(model.jnt_qposadr[model.joint(j).id]) for j in joints)
        self._act = tuple(int(model.actuator(a).id) for a in built.actuator_names)
        # Where each motor reads its speed: a joint's qvel, or (forearm wire) a tendon's velocity.
        self._speed = tuple(
            (False, int(model.jnt_dofadr[model.joint(name).id])) if kind == "joint"
            else (True, int(model.tendon(name).id))
            for kind, name in built.actuator_targets
        )
        if len(self._act) != len(self.motors):
            raise ValueError("one actuator per motor expected")
        self._hub_body = int(model.body("hub").id)
        self._elbow_body = int(model.body("elbow").id) if self.articulated else -1
        self._tip_sites = tuple(int(model.site(s).id) for s in built.tip_sites)
        self.command_names = tuple(f"v{k}" for k in range(len(self.motors)))
        self.truth_names = ARTICULATED_TRUTH if self.articulated else ONE_ARM_TRUTH
        self._n = len(self.motors)
        mujoco.mj_forward(model, self.data)

    # -- protocol -----------------------------------------------------------
    def start(self) -> None:
        """Compute the position/velocity stage of the current state (``mj_step1``)."""
        mujoco.mj_step1(self.model, self.data)

    def step(self, command: Sequence[float]) -> None:
        """One physics step with the voltages ``command`` (V) held; motor law then MuJoCo."""
        if len(command) != self._n:
            raise ValueError(f"command must have {self._n} voltages {self.command_names}, got {len(command)}")
        data = self.data
        qvel, ten, ctrl = data.qvel, data.ten_velocity, data.ctrl
        for motor, v, (is_tendon, k), act in zip(self.motors, command, self._speed, self._act):
            ctrl[act] = motor.step(float(v), ten.item(k) if is_tendon else qvel.item(k))
        mujoco.mj_step2(self.model, data)
        mujoco.mj_step1(self.model, data)

    def check(self, t_s: float) -> None:
        """Raise ``FloatingPointError`` naming ``t_s`` if the state is not finite."""
        d = self.data
        # MuJoCo resets the data itself on a bad acceleration; its warning counter tells.
        bad = d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number
        if bad > 0 or not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))):
            raise FloatingPointError(f"cart-arm simulation diverged at t={t_s:.4f} s")

    def truth(self) -> tuple[float, ...]:
        """Ground truth at the current state (after ``mj_step1``), per :attr:`truth_names`."""
        d = self.data
        qpos, qvel = d.qpos, d.qvel
        q = [qpos.item(a) for a in self._qadr]
        v = [qvel.item(a) for a in self._dof]
        tips = [d.site_xpos[s] for s in self._tip_sites]
        hub_R = d.xmat[self._hub_body]
        hub_p = d.xpos[self._hub_body]
        # Normal of the rigid arm line = the hub frame's y axis (column 1 of R).
        defl1 = (tips[0][0] - hub_p[0]) * hub_R[1] + (tips[0][1] - hub_p[1]) * hub_R[4]
        m = self.motors
        volts = tuple(mo.voltage_v for mo in m)
        amps = tuple(mo.current_a for mo in m)
        torques = tuple(mo.torque_n_m for mo in m)
        cart_force = m[0].joint_force
        if not self.articulated:
            return (
                q[0], q[1], v[0], v[1], float(defl1),
                float(tips[0][0]), float(tips[0][1]),
                *volts, *amps, *torques, cart_force,
            )  # fmt: skip
        el_R = d.xmat[self._elbow_body]
        el_p = d.xpos[self._elbow_body]
        defl2 = (tips[1][0] - el_p[0]) * el_R[1] + (tips[1][1] - el_p[1]) * el_R[4]
        return (
            q[0], q[1], q[2], v[0], v[1], v[2], float(defl1), float(defl2),
            float(tips[0][0]), float(tips[0][1]), float(tips[1][0]), float(tips[1][1]),
            *volts, *amps, *torques, cart_force,
        )  # fmt: skip

    # -- state ----------------------------------------------------------------
    @property
    def state_size(self) -> int:
        return self.model.nq + self.model.nv

    def get_state(self) -> np.ndarray:
        """(qpos, qvel) concatenated, shape (nq + nv,); the motors have no state."""
        return np.concatenate((self.data.qpos, self.data.qvel))

    def set_state(self, x: Sequence[float] | np.ndarray, *, time_s: float | None = None) -> None:
        """Set (qpos, qvel) and recompute the position/velocity stage (``mj_forward``)."""
        x = np.asarray(x, dtype=float)
        nq, nv = self.model.nq, self.model.nv
        if x.shape != (nq + nv,):
            raise ValueError(f"state must have shape ({nq + nv},), got {x.shape}")
        if not np.all(np.isfinite(x)):
            raise ValueError("state must be finite")
        self.data.qpos[:] = x[:nq]
        self.data.qvel[:] = x[nq:]
        if time_s is not None:
            self.data.time = float(time_s)
        mujoco.mj_forward(self.model, self.data)

    def initial_state(self, cart_x_m: float, theta1_rad: float, theta2_rad: float = 0.0) -> np.ndarray:
        """State at rest with the arms undeformed (no in-plane gravity: that is static).

        Parameters
        ----------
        cart_x_m : float
            Cart position along the track (m).
        theta1_rad, theta2_rad : float
            Hub and elbow angles (rad); ``theta2_rad`` must be 0 for one arm.
        """
        for name, value in (("cart_x_m", cart_x_m), ("theta1_rad", theta1_rad), ("theta2_rad", theta2_rad)):
            if not math.isfinite(float(value)):
                raise ValueError(f"{name} must be finite, got {value!r}")
        if not self.articulated and theta2_rad != 0.0:
            raise ValueError(f"theta2_rad={theta2_rad!r} needs the articulated arm")
        qpos = self.model.qpos0.copy()
        qpos[self._qadr[0]] = float(cart_x_m)
        qpos[self._qadr[1]] = float(theta1_rad)
        if self.articulated:
            qpos[self._qadr[2]] = float(theta2_rad)
        return np.concatenate((qpos, np.zeros(self.model.nv)))

    def reset(self, cart_x_m: float = 0.0, theta1_rad: float = 0.0, theta2_rad: float = 0.0) -> None:
        """Go to :meth:`initial_state` at t = 0 with the motors' records cleared."""
        self.set_state(self.initial_state(cart_x_m, theta1_rad, theta2_rad), time_s=0.0)
        self.data.ctrl[:] = 0.0
        for w in self.data.warning:
            w.number = 0
        for m in self.motors:
            m.step(0.0, 0.0)

    # -- helpers ----------------------------------------------------------------
    @property
    def rigid_dofs(self) -> tuple[int, ...]:
        """DOF addresses of cart_slide, hub[, elbow]."""
        return self._dof

    def joint_names(self) -> tuple[str, ...]:
        return (CART_SLIDE, HUB, ELBOW) if self.articulated else (CART_SLIDE, HUB)

    @property
    def last_voltages(self) -> tuple[float, ...]:
        """Voltages (V) applied in the last step (what the sensors report as v_applied)."""
        return tuple(m.voltage_v for m in self.motors)
