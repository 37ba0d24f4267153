"""The boom plant: the MuJoCo closed chain plus the hydraulics of every sub-step.

One physics sub-step (:meth:`BoomPlant.step`), in this order:

1. read the piston position x and velocity ẋ of the slide joint
   ``piston_stroke`` (state at time t);
2. advance the hydraulics over [t, t + Δt] with the held valve voltage,
   treating x as moving with the constant ẋ
   (:meth:`hydraulics.HydraulicActuator.step`), which returns the cylinder
   force f_c at t + Δt;
3. apply f_c to the actuator ``cylinder_force`` and integrate MuJoCo over
   [t, t + Δt] (``mj_step2``), then compute positions and velocities at
   t + Δt (``mj_step1``).

The pressure is thus updated before the mechanics (symplectic-Euler order)
and the coupling lags by one step: the pressures over [t, t + Δt] see the
velocity at t, not the one MuJoCo computes for the step.  With Δt = 0.5 ms
that lag is far below the hydraulic time constants (the oil column's
natural frequency is ~8 Hz at the boom's inertia).

Sensors are sampled at the control rate from the state after ``mj_step1``:
encoder and gyros at the current time; the accelerometers read the last
acceleration stage, i.e. one physics step (0.5 ms) earlier.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import mujoco
import numpy as np

from hydraulics import HydraulicActuator
from hydraulics.actuator import STATE_FIELDS
from systems.boom.model import BOOM_PIVOT, CYLINDER_ACTUATOR, PISTON_STROKE, Plant
from systems.boom.signals import TRUTH_NAMES


class BoomPlant:
    """:class:`scenarios.protocols.Plant` of the thesis boom.

    Parameters
    ----------
    built : systems.boom.model.Plant
        The compiled MuJoCo model and its configuration.
    actuator : hydraulics.HydraulicActuator
        The cylinder's hydraulics, state already set.
    data : mujoco.MjData, optional
        Initial state (default: the model's rest equilibrium).
    """

    command_names = ("u",)
    truth_names = TRUTH_NAMES

    def __init__(self, built: Plant, actuator: HydraulicActuator, data: mujoco.MjData | None = None) -> None:
        self.built = built
        self.model = built.model
        self.data = built.make_data() if data is None else data
        self.actuator = actuator
        self._tip_mass = float(built.config.boom.tip.mass_kg)
        #: The command held over the last sub-step (the sensors report it back).
        self.last_command: tuple[float, ...] = (0.0,)
        model = self.model
        self._x_adr = int(model.jnt_qposadr[model.joint(PISTON_STROKE).id])
        self._v_adr = int(model.jnt_dofadr[model.joint(PISTON_STROKE).id])
        self._theta_adr = int(model.jnt_qposadr[model.joint(BOOM_PIVOT).id])
        self._theta_dot_adr = int(model.jnt_dofadr[model.joint(BOOM_PIVOT).id])
        self._act = int(model.actuator(CYLINDER_ACTUATOR).id)
        self._tip = int(model.site("tip").id)
        self._pivot = int(model.site("pivot").id)
        self._eye = int(model.site("rod_eye").id)
        self._pin = int(model.site("boom_rod_pin").id)
        self._stop_adr = int(model.sensor_adr[model.sensor("piston_endstop_force").id])
        self._tip_body = int(model.body("tip_load").id)
        self._boom_length = built.config.boom.total_length_m
        self._dt = float(model.opt.timestep)
        self._hyd_step = actuator.step
        self._profile: dict[str, float] | None = None
        self._fast = None  # advance()'s kernel and buffers, decided at its first call
        self._truth_valid = False  # whether _truth_buf (from advance's kernel) is the present state's truth

    # -- the protocol -------------------------------------------------------

    def start(self) -> None:
        self._truth_valid = False
        mujoco.mj_step1(self.model, self.data)

    def step(self, command: Sequence[float]) -> None:
        self._truth_valid = False
        data = self.data
        self.last_command = command
        data.ctrl[self._act] = self._hyd_step(
            command[0], data.qpos.item(self._x_adr), data.qvel.item(self._v_adr), self._dt
        )
        mujoco.mj_step2(self.model, data)
        mujoco.mj_step1(self.model, data)

    def advance(self, command: Sequence[float], n: int) -> None:
        """``n`` calls of :meth:`step` with ``command``, as one compiled kernel where it can run.

        The kernel (:func:`systems.boom._substeps.boom_substeps`) is
        :meth:`step` line by line (the compiled hydraulic step, then
        MuJoCo's ``mj_step2``, ``mj_step1`` through the C library), so the
        state is the same, bit for bit.  It runs when the actuator's core
        is the compiled one and numba can reach the MuJoCo library
        (:mod:`scenarios.mjc`) and this file's Python step is the one the
        kernel was checked against (:data:`systems.boom._substeps.REFERENCE_DIGEST`:
        an edit here runs in Python at once); otherwise, and for a sub-step
        the kernel hands back (a non-finite input, the pump limit),
        :meth:`step` runs.
        """
        fast = self._fast_substeps()
        if fast is not False and fast[6] is not self.data:  # a new MjData: new views, new addresses
            self._fast = None
            fast = self._fast_substeps()
        if fast is False:
            for _ in range(n):
                self.step(command)
            return
        kernel, hs, prm, table, dt, (qpos, qvel, ctrl, site_xpos, xmat, sensordata), _ = fast
        act = self.actuator
        hs[:] = (act.p_a_pa, act.p_b_pa, act.spool_position_v, act.spool_velocity_v_per_s, act.bristle_z_m,
                 act.xdot_filtered_m_s, act.presliding_deflection_m, act.force_output_n, act.force_pressure_n,
                 act.force_friction_n, act.volume_orifice_a_m3, act.volume_orifice_b_m3, act.volume_leakage_a_m3,
                 act.volume_leakage_b_m3, act.volume_limit_a_m3, act.volume_limit_b_m3,
                 act.supply_pressure_effective_pa, act.substeps)
        self.last_command = command
        prof = self._profile
        if prof is not None:
            c0 = time.perf_counter()
        self._truth_valid = False
        done = kernel(self._model_address, self._data_address, n, float(command[0]), prm, table, hs, qpos, qvel,
                      ctrl, self._x_adr, self._v_adr, self._act, dt, site_xpos, xmat, sensordata, self._truth_ia,
                      self._boom_length, self._tip_mass, self._truth_buf)
        if done:
            (act.p_a_pa, act.p_b_pa, act.spool_position_v, act.spool_velocity_v_per_s, act.bristle_z_m,
             act.xdot_filtered_m_s, act.presliding_deflection_m, act.force_output_n, act.force_pressure_n,
             act.force_friction_n, act.volume_orifice_a_m3, act.volume_orifice_b_m3, act.volume_leakage_a_m3,
             act.volume_leakage_b_m3, act.volume_limit_a_m3, act.volume_limit_b_m3,
             act.supply_pressure_effective_pa) = hs[:17].tolist()
            act.substeps = int(hs[17])
        if prof is not None:
            prof["substeps"] = prof.get("substeps", 0.0) + time.perf_counter() - c0
        for _ in range(n - done):
            self.step(command)
        self._truth_valid = done == n

    def _fast_substeps(self):
        """``(kernel, hs, prm, table, dt, data views, data)`` for :meth:`advance`, or False (decided once)."""
        fast = self._fast
        if fast is None:
            fast = False
            inputs = getattr(self.actuator._core, "kernel_inputs", None)
            if inputs is not None:
                try:
                    from systems.boom._substeps import HS_SLOTS, boom_substeps, reference_current
                except ImportError:
                    reference_current = None
                if reference_current is not None and reference_current():
                    prm, table = inputs(self._dt)
                    data = self.data
                    # Views of mjData's arrays, which stay where they are for the life of ``data``
                    # (each attribute access builds a new view: ~0.07 µs).
                    views = (data.qpos, data.qvel, data.ctrl, data.site_xpos, data.xmat, data.sensordata)
                    fast = (boom_substeps, np.zeros(HS_SLOTS), prm, table, self._dt, views, data)
                    self._model_address = self.model._address
                    self._data_address = self.data._address
                    self._truth_ia = np.array([self._theta_adr, self._x_adr, self._v_adr, self._theta_dot_adr,
                                               self._tip, self._pivot, self._eye, self._pin, self._tip_body,
                                               self._stop_adr], dtype=np.int64)
                    self._truth_buf = np.zeros(len(TRUTH_NAMES))
            self._fast = fast
        return fast

    def check(self, t_s: float) -> None:
        if not (math.isfinite(self.data.qpos[self._x_adr]) and math.isfinite(self.actuator.p_a_pa)):
            raise FloatingPointError(f"simulation diverged at t={t_s:.4f} s")

    def truth(self) -> tuple[float, ...] | np.ndarray:
        if self._truth_valid:  # computed by the compiled sub-steps of advance() for this state
            return self._truth_buf.copy()
        data = self.data
        hyd = self.actuator
        theta = float(data.qpos[self._theta_adr])
        tip = data.site_xpos[self._tip]
        pivot = data.site_xpos[self._pivot]
        dx, dz = tip[0] - pivot[0], tip[2] - pivot[2]
        c, s = math.cos(theta), math.sin(theta)
        # Tip in the rigid boom frame (pivot origin, x along the undeformed boom).
        w = -s * dx + c * dz
        slope = _tip_slope(data, self._tip_body) - theta
        eye, pin = data.site_xpos[self._eye], data.site_xpos[self._pin]
        gx, gy, gz = eye[0] - pin[0], eye[1] - pin[1], eye[2] - pin[2]
        gap = math.sqrt(gx * gx + gy * gy + gz * gz)  # products, not ** 2 (libm's pow), as the compiled truth
        return (
            theta, self._boom_length * theta + w, tip[0], tip[2], data.qpos[self._x_adr], data.qvel[self._v_adr],
            hyd.force_pressure_n, hyd.p_a_pa, hyd.p_b_pa, hyd.supply_pressure_effective_pa,
            data.qvel[self._theta_dot_adr], w, slope, hyd.force_output_n, hyd.force_friction_n,
            data.sensordata[self._stop_adr], gap, self._tip_mass,
        )  # fmt: skip

    # -- extras -------------------------------------------------------------

    def get_state(self) -> np.ndarray:
        """(qpos, qvel, hydraulic state) as one vector (for linearisation)."""
        return np.concatenate([self.data.qpos, self.data.qvel, np.asarray(self.actuator.state, dtype=float)])

    def set_state(self, x: np.ndarray) -> None:
        nq, nv = self.model.nq, self.model.nv
        x = np.asarray(x, dtype=float)
        self._truth_valid = False
        self.data.qpos[:] = x[:nq]
        self.data.qvel[:] = x[nq:nq + nv]
        for name, value in zip(STATE_FIELDS, x[nq + nv:]):
            setattr(self.actuator, name, float(value))
        mujoco.mj_forward(self.model, self.data)

    def enable_profiling(self) -> None:
        """Time the hydraulics and the physics of every sub-step separately; the compiled
        sub-steps of :meth:`advance` as one (``substeps``: hydraulics and physics together)."""
        self._profile = {"hydraulics": 0.0, "physics": 0.0}
        self.step = self._step_profiled

    def _step_profiled(self, command: Sequence[float]) -> None:
        self._truth_valid = False
        clock = time.perf_counter
        data = self.data
        self.last_command = command
        c0 = clock()
        f = self._hyd_step(command[0], data.qpos.item(self._x_adr), data.qvel.item(self._v_adr), self._dt)
        c1 = clock()
        data.ctrl[self._act] = f
        mujoco.mj_step2(self.model, data)
        mujoco.mj_step1(self.model, data)
        self._profile["hydraulics"] += c1 - c0
        self._profile["physics"] += clock() - c1

    def profile(self) -> dict[str, float]:
        return dict(self._profile or {})


def _tip_slope(data: mujoco.MjData, body: int) -> float:
    """In-plane angle of the tip body's x axis from the horizontal (rad)."""
    r = data.xmat[body]
    return math.atan2(r[6], r[0])  # (R[2,0], R[0,0]): world z and x of the body x axis
