"""The pendulum plant: MuJoCo plus the DC motor law, one physics step at a time.

Implements :class:`scenarios.protocols.Plant`.  Every physics step::

    data.ctrl[0] = motor.step(voltage, θ̇)    # motors.DCMotor: τ from e_a and the speed at t
    mj_step2; mj_step1                        # integrate to t + Δt, then positions/velocities

Ground truth (:data:`TRUTH_NAMES`, SI): ``theta`` (rad, from hanging down),
``theta_dot`` (rad/s), ``tip_x``, ``tip_z`` (m, world), and the motor's
``current`` (A) and ``torque`` (N m, on the hinge) of the last physics step
before the sample.  The applied voltage is the command (``voltage``).
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from motors import DCMotor
from systems.pendulum.model import build_model
from systems.pendulum.params import TIMESTEP_S, PendulumParams

TRUTH_NAMES = ("theta", "theta_dot", "tip_x", "tip_z", "current", "torque")


class PendulumPlant:
    """The rod on its hinge, driven by a DC gear motor.

    Parameters
    ----------
    params : PendulumParams, optional
    timestep_s : float, optional
        Physics time step (s).
    """

    command_names = ("voltage",)
    truth_names = TRUTH_NAMES

    def __init__(self, params: PendulumParams | None = None, *, timestep_s: float = TIMESTEP_S) -> None:
        self.params = PendulumParams() if params is None else params
        self.motor = DCMotor(self.params.motor, name="motor")
        self.model = build_model(self.params, timestep_s=timestep_s)
        self.data = mujoco.MjData(self.model)
        self._tip = int(self.model.site("tip").id)
        self.reset()

    def reset(self, theta_rad: float = 0.0) -> None:
        """At rest at ``theta_rad`` (rad), t = 0, the motor's record cleared."""
        self.set_state((theta_rad, 0.0), time_s=0.0)
        self.motor.step(0.0, 0.0)

    # -- the Plant protocol ------------------------------------------------
    def start(self) -> None:
        """Positions and velocities of the current state (``mj_step1``), before the first step."""
        mujoco.mj_step1(self.model, self.data)

    def step(self, command: Sequence[float]) -> None:
        """One physics step with the voltage ``command[0]`` (V) held."""
        self.data.ctrl[0] = self.motor.step(float(command[0]), self.data.qvel.item(0))
        mujoco.mj_step2(self.model, self.data)
        mujoco.mj_step1(self.model, self.data)

    def truth(self) -> tuple[float, ...]:
        """Ground truth now, in the order of :data:`TRUTH_NAMES` (never shown to the controller)."""
        d, m = self.data, self.motor
        tip = d.site_xpos[self._tip]
        return d.qpos.item(0), d.qvel.item(0), float(tip[0]), float(tip[2]), m.current_a, m.torque_n_m

    def check(self, t_s: float) -> None:
        """Raise ``FloatingPointError`` naming ``t_s`` if the state is not finite."""
        if not (np.all(np.isfinite(self.data.qpos)) and np.all(np.isfinite(self.data.qvel))):
            raise FloatingPointError(f"pendulum simulation diverged at t={t_s:.4f} s")

    # -- state, for scenarios.linearize ------------------------------------
    def get_state(self) -> np.ndarray:
        """(θ, θ̇); the motor has no state of its own."""
        return np.concatenate((self.data.qpos, self.data.qvel))

    def set_state(self, x: Sequence[float], *, time_s: float | None = None) -> None:
        """Set (θ rad, θ̇ rad/s) and recompute everything that follows from it (``mj_forward``)."""
        self.data.qpos[0], self.data.qvel[0] = x
        if time_s is not None:
            self.data.time = float(time_s)
        mujoco.mj_forward(self.model, self.data)
