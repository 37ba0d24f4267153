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

:meth:`BoomPlant.advance` runs the sub-steps of a control period as one
numba kernel (:mod:`systems.boom._substeps`) where it can: the same
functions (:func:`hydraulics.actuator.actuator_update` on the actuator's
state vector, :func:`boom_truth`), MuJoCo's steps through its C library.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import mujoco
import numpy as np

from hydraulics import HydraulicActuator
from hydraulics.actuator import H_F_C, H_F_F, H_F_P, H_P_A, H_P_B, H_P_S_EFF, STATE_FIELDS
from hydraulics.compiled import jitable
from systems.boom.model import BOOM_PIVOT, CYLINDER_ACTUATOR, PISTON_STROKE, Plant
from systems.boom.signals import TRUTH_NAMES

#: Indices of :func:`boom_truth`'s integer inputs ``ia``: qpos/qvel addresses of θ, x; qvel of ẋ, θ̇; the sites
#: tip, pivot, rod eye, boom-rod pin; the tip body; the end-stop sensor's address.
(I_THETA, I_X, I_XDOT, I_THETA_DOT, I_TIP, I_PIVOT, I_EYE, I_PIN, I_TIP_BODY, I_STOP) = range(10)


@jitable
def boom_truth(hs, qpos, qvel, site_xpos, xmat, sensordata, ia, boom_length_m, tip_mass_kg, out):
    """The ground truth (:data:`systems.boom.signals.TRUTH_NAMES`, 18 values) of the present state, into ``out``.

    ``hs``: the actuator's state vector (:data:`hydraulics.actuator.HS_FIELDS`);
    ``qpos`` ... ``sensordata``: mjData's arrays; ``ia``: the addresses
    (``I_*``).  The tip deflection w is the tip in the rigid boom frame
    (pivot origin, x along the undeformed boom); the tip slope is the tip
    body's in-plane angle (world z and x of its x axis: R[2,0], R[0,0])
    minus θ; the pin gap the distance of the rod eye from the boom-rod pin
    (products, not ``** 2``).
    """
    theta = qpos[ia[I_THETA]]
    tip = ia[I_TIP]
    pivot = ia[I_PIVOT]
    dx = site_xpos[tip, 0] - site_xpos[pivot, 0]
    dz = site_xpos[tip, 2] - site_xpos[pivot, 2]
    c = math.cos(theta)
    s = math.sin(theta)
    w = -s * dx + c * dz
    body = ia[I_TIP_BODY]
    slope = math.atan2(xmat[body, 6], xmat[body, 0]) - theta
    eye = ia[I_EYE]
    pin = ia[I_PIN]
    gx = site_xpos[eye, 0] - site_xpos[pin, 0]
    gy = site_xpos[eye, 1] - site_xpos[pin, 1]
    gz = site_xpos[eye, 2] - site_xpos[pin, 2]
    gap = math.sqrt(gx * gx + gy * gy + gz * gz)
    out[0] = theta
    out[1] = boom_length_m * theta + w
    out[2] = site_xpos[tip, 0]
    out[3] = site_xpos[tip, 2]
    out[4] = qpos[ia[I_X]]
    out[5] = qvel[ia[I_XDOT]]
    out[6] = hs[H_F_P]
    out[7] = hs[H_P_A]
    out[8] = hs[H_P_B]
    out[9] = hs[H_P_S_EFF]
    out[10] = qvel[ia[I_THETA_DOT]]
    out[11] = w
    out[12] = slope
    out[13] = hs[H_F_C]
    out[14] = hs[H_F_F]
    out[15] = sensordata[ia[I_STOP]]
    out[16] = gap
    out[17] = tip_mass_kg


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
        ia = [0] * 10  # boom_truth's addresses
        ia[I_THETA], ia[I_X], ia[I_XDOT] = self._theta_adr, self._x_adr, self._v_adr
        ia[I_THETA_DOT] = self._theta_dot_adr
        ia[I_TIP], ia[I_PIVOT], ia[I_EYE], ia[I_PIN] = self._tip, self._pivot, self._eye, self._pin
        ia[I_TIP_BODY], ia[I_STOP] = self._tip_body, self._stop_adr
        self._truth_ia_py = tuple(ia)
        self._truth_ia = np.array(ia, dtype=np.int64)
        self._truth_buf = np.zeros(len(TRUTH_NAMES))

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

        The kernel (:func:`systems.boom._substeps.boom_substeps`) is the loop
        of :meth:`step` around the same functions (the actuator's
        :func:`~hydraulics.actuator.actuator_update` compiled, on the
        actuator's own state vector; MuJoCo's ``mj_step2``, ``mj_step1``
        through the C library) followed by :func:`boom_truth`, so the state
        is the same, bit for bit.  It runs when the actuator steps compiled
        and numba can reach the MuJoCo library (:mod:`scenarios.mjc`);
        otherwise, and for a sub-step the kernel hands back (a non-finite
        input), :meth:`step` runs.
        """
        fast = self._fast_substeps()
        if fast is not False and fast[-1] is not self.data:  # a new MjData: new views, new addresses
            self._fast = None
            fast = self._fast_substeps()
        if fast is False:
            for _ in range(n):
                self.step(command)
            return
        kernel, core, hs, table, (qpos, qvel, ctrl, site_xpos, xmat, sensordata), _ = fast
        self.last_command = command
        prof = self._profile
        if prof is not None:
            c0 = time.perf_counter()
        self._truth_valid = False
        done = kernel(self._model_address, self._data_address, n, float(command[0]), core.prm, core.fv, table, hs,
                      qpos, qvel, ctrl, self._x_adr, self._v_adr, self._act, self._dt, site_xpos, xmat, sensordata,
                      self._truth_ia, self._boom_length, self._tip_mass, self._truth_buf)
        if prof is not None:
            prof["substeps"] = prof.get("substeps", 0.0) + time.perf_counter() - c0
        for _ in range(n - done):
            self.step(command)
        self._truth_valid = done == n

    def _fast_substeps(self):
        """``(kernel, core, hs, table, data views, data)`` for :meth:`advance`, or False (decided once per MjData)."""
        fast = self._fast
        if fast is None:
            fast = False
            core = self.actuator._core
            if core.compiled:
                try:
                    from systems.boom._substeps import boom_substeps
                except ImportError:
                    boom_substeps = None
                if boom_substeps is not None:
                    data = self.data
                    # Views of mjData's arrays, which stay where they are for the life of ``data``
                    # (each attribute access builds a new view: ~0.07 µs).
                    views = (data.qpos, data.qvel, data.ctrl, data.site_xpos, data.xmat, data.sensordata)
                    fast = (boom_substeps, core, self.actuator._hs, core.table(self._dt), views, data)
                    self._model_address = self.model._address
                    self._data_address = data._address
            self._fast = fast
        return fast

    def check(self, t_s: float) -> None:
        if not (math.isfinite(self.data.qpos[self._x_adr]) and math.isfinite(self.actuator.p_a_pa)):
            raise FloatingPointError(f"simulation diverged at t={t_s:.4f} s")

    def truth(self) -> tuple[float, ...] | np.ndarray:
        if self._truth_valid:  # computed by the compiled sub-steps of advance() for this state
            return self._truth_buf.copy()
        data = self.data
        out = np.empty(len(TRUTH_NAMES))
        boom_truth(self.actuator._hs, data.qpos, data.qvel, data.site_xpos, data.xmat, data.sensordata,
                   self._truth_ia_py, self._boom_length, self._tip_mass, out)
        return out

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
        self._profile = {"actuators": 0.0, "physics": 0.0}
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
        self._profile["actuators"] += c1 - c0
        self._profile["physics"] += clock() - c1

    def profile(self) -> dict[str, float]:
        return dict(self._profile or {})

