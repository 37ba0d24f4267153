"""The slider-crank plant: MuJoCo mechanism + FOC drive (or a prescribed crank), and the rod's measures.

Implements :class:`scenarios.protocols.Plant`.  The command is the q-axis
current reference ``i_q_ref`` (A).  Two drives:

* ``motor`` (closed loop): torque g_r K_t i_q on the crank
  (:class:`systems.slider_crank.motor.FocDrive`);
* ``prescribed`` (the paper's open-loop cases, Sec. 4.1): the crank follows
  a trajectory θ_d(t) through a stiff servo (2 kHz, velocity feed-forward,
  set every physics step); the command is ignored and ``torque`` is the
  servo's, ``i_q`` = torque/(g_r K_t), the current a drive would need.

Ground truth (:data:`TRUTH_NAMES`, SI; the paper's normalisation where
said).  The rod's measures are taken relative to its chord A-B (A = the crank
pin, B = the rod's end on the slider), with ξ = s/l:

* ``v_mid`` (m): transverse deflection of the midspan site relative to the chord;
* ``g1`` (-): ∫₀¹ (v/l) Y₁ dξ, Y₁ = √2 sin πξ (Appendix B's orthonormal
  Y_m; eq. 12 with ``Ṽ = Σ g_m Y_m``), exact on the chain's polyline;
* ``psi1`` (-): ∫₀¹ ψ Z₁ dξ, Z₁ = √2 cos πξ, ψ the segments' angles to the
  chord (the chain has no separate shear angle; it is 0.3 % of the slope);
* ``u_end`` (m) = h l and ``f1`` (-): the axial deformation, *recovered*
  (the MuJoCo rod is axially rigid): the tension N(s) at A, at every hinge
  and at B is the chain's internal force along the chord
  (``mj_rnePostConstraint``), averaged over the physics steps since the
  last sample, u(s) = ∫₀ˢ N/EA ds (quasi-static: the axial mode, 4.6 kHz
  with the piston, is far above the loads), h = u(l)/l,
  f1 = ∫₀¹ (U - ξ h) Y₁ dξ (eq. 7b, 12).  The average matters: the loop
  closure's stabilisation (solref 2Δt acting on a sub-µm gap) makes the
  instantaneous constraint force fluctuate by some 400 N about its mean from
  step to step;
* ``loop_gap`` (m): distance of ``rod_tip`` from ``slider_pin``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import mujoco
import numpy as np

from systems.slider_crank.model import ROD, SliderCrankModelConfig, build_model, rigid_pose
from systems.slider_crank.motor import FocDrive
from systems.slider_crank.params import SliderCrankParams

TRUTH_NAMES = (
    "tau", "theta", "theta_dot", "phi", "i_q", "torque", "slider_x", "v_mid", "u_end", "h",
    "f1", "g1", "g2", "g3", "psi1", "axial_force_b", "disturbance", "loop_gap",
)

#: Points of the axial integration (quadrature of u(s) and f1).
_AXIAL_GRID = 129


def _sin_projection_linear(xi: np.ndarray, y: np.ndarray, k: float) -> float:
    """∫ y(ξ) sin(kξ) dξ of a piecewise-linear y through (ξ_i, y_i), exactly."""
    x0, x1, y0, y1 = xi[:-1], xi[1:], y[:-1], y[1:]
    b = (y1 - y0) / (x1 - x0)
    a = y0 - b * x0

    def primitive(x):
        return -(a + b * x) * np.cos(k * x) / k + b * np.sin(k * x) / (k * k)

    return float(np.sum(primitive(x1) - primitive(x0)))


class SliderCrankPlant:
    """The mechanism of :mod:`systems.slider_crank.model` with its drive.

    Parameters
    ----------
    params : SliderCrankParams, optional
    segments : int, optional
    timestep_s : float, optional
    current_loop : bool, optional
        FOC current loop as a first-order lag (motor drive only).
    prescribed : callable, optional
        ``t_s -> (θ, θ̇, θ̈)``: the crank's prescribed motion (the servo drive);
        None: the motor drive.
    disturbance : callable, optional
        ``t_s -> F`` (N) on the slider along +X.
    """

    command_names = ("i_q_ref",)
    truth_names = TRUTH_NAMES

    def __init__(
        self,
        params: SliderCrankParams | None = None,
        *,
        segments: int = 8,
        timestep_s: float | None = None,
        current_loop: bool = False,
        prescribed: Callable[[float], tuple[float, float, float]] | None = None,
        disturbance: Callable[[float], float] | None = None,
    ) -> None:
        self.params = SliderCrankParams() if params is None else params
        config = SliderCrankModelConfig(params=self.params, segments=segments, servo=prescribed is not None,
                                        **({} if timestep_s is None else {"timestep_s": timestep_s}))
        self.model, self.tuning = build_model(config)
        self.data = mujoco.MjData(self.model)
        self.prescribed = prescribed
        self.disturbance = disturbance
        self.drive = FocDrive(self.params.motor, self.model.opt.timestep, current_loop=current_loop)
        m, d = self.model, self.data
        self._crank = m.joint("crank")
        self._servo_p, self._servo_v = d.actuator("servo_p"), d.actuator("servo_v")
        self._motor, self._dist = d.actuator("motor"), d.actuator("disturbance")
        self._servo_ids = [m.actuator("servo_p").id, m.actuator("servo_v").id]
        self._crank_q = int(m.jnt_qposadr[self._crank.id])
        self._crank_v = int(m.jnt_dofadr[self._crank.id])
        self._slider_q = int(m.jnt_qposadr[m.joint("slider").id])
        self._slider_x0 = self.params.crank_length_m + self.params.rod.length_m
        n = self.tuning.layout.segments
        self._pin_a = m.site("pin_a").id
        self._tip = m.site(ROD.tip_site_name).id
        self._slider_pin = m.site("slider_pin").id
        self._mid = m.site(self.tuning.midspan_site).id
        self._hinge_bodies = [m.body(ROD.segment(i)).id for i in range(1, n + 1)]
        # Cuts where the tension is read: A (the rod's root body, from the crank), every hinge, B (the tip body).
        self._cut_bodies = [m.body("rod_root").id] + self._hinge_bodies + [m.body(ROD.tip_body_name).id]
        length = self.params.rod.length_m
        self._xi_nodes = np.concatenate(([0.0], self.tuning.layout.hinge_positions_m, [length])) / length
        self._grid = np.linspace(0.0, 1.0, _AXIAL_GRID)
        self._y1_grid = math.sqrt(2.0) * np.sin(math.pi * self._grid)
        self._ea = self.params.rod.axial_stiffness_n
        self._torque = 0.0
        self._force = 0.0
        self._tension_sum = np.zeros(len(self._cut_bodies))
        self._tension_count = 0
        self.reset()

    # -- state ---------------------------------------------------------------
    def reset(self, theta_rad: float = 0.0, theta_dot_rad_s: float = 0.0) -> None:
        """The rigid mechanism at crank angle θ and speed θ̇, rod undeformed (eq. A3, 6a-b), t = 0."""
        mujoco.mj_resetData(self.model, self.data)
        pose = rigid_pose(self.params, theta_rad, theta_dot_rad_s)
        for name in ("crank", "rod_pin_a", "slider"):
            joint = self.data.joint(name)
            joint.qpos[0], joint.qvel[0] = pose[name]
        self.drive.reset()
        self._torque = self._force = 0.0
        self._tension_sum = np.zeros(len(self._cut_bodies))
        self._tension_count = 0
        self._set_inputs(0.0, 0.0)
        mujoco.mj_forward(self.model, self.data)

    def get_state(self) -> np.ndarray:
        """(qpos, qvel, i_q)."""
        return np.concatenate((self.data.qpos, self.data.qvel, [self.drive.current_a]))

    def set_state(self, x: Sequence[float], *, time_s: float | None = None) -> None:
        m, d = self.model, self.data
        x = np.asarray(x, dtype=float)
        d.qpos[:] = x[: m.nq]
        d.qvel[:] = x[m.nq: m.nq + m.nv]
        self.drive.reset(float(x[m.nq + m.nv]))
        if time_s is not None:
            d.time = float(time_s)
        mujoco.mj_forward(m, d)

    # -- the Plant protocol -----------------------------------------------------
    def _set_inputs(self, t_s: float, current_ref_a: float) -> None:
        if self.prescribed is not None:
            th, w, _ = self.prescribed(t_s)
            self._servo_p.ctrl[0], self._servo_v.ctrl[0] = th, w
            self._motor.ctrl[0] = 0.0
        else:
            self._torque = self.drive.step(current_ref_a)
            self._motor.ctrl[0] = self._torque
        self._force = 0.0 if self.disturbance is None else float(self.disturbance(t_s))
        self._dist.ctrl[0] = self._force

    def start(self) -> None:
        mujoco.mj_step1(self.model, self.data)

    def step(self, command: Sequence[float]) -> None:
        """One physics step with ``i_q_ref`` = ``command[0]`` (A) held."""
        self._set_inputs(self.data.time, float(command[0]))
        mujoco.mj_step2(self.model, self.data)
        # After mj_step2 the kinematics, qacc and the constraint forces are still those of the step's start.
        mujoco.mj_rnePostConstraint(self.model, self.data)
        self._tension_sum += self._tension()
        self._tension_count += 1
        if self.prescribed is not None:
            self._torque = float(sum(self.data.actuator_force[i] for i in self._servo_ids))
        mujoco.mj_step1(self.model, self.data)

    def advance(self, command: Sequence[float], n: int) -> None:
        for _ in range(n):
            self.step(command)

    def check(self, t_s: float) -> None:
        if not (np.all(np.isfinite(self.data.qpos)) and np.all(np.isfinite(self.data.qvel))):
            raise FloatingPointError(f"slider-crank simulation diverged at t={t_s:.6f} s")

    # -- measures ------------------------------------------------------------
    def _tension(self) -> np.ndarray:
        """Tension (N) at A, the hinges and B from ``cfrc_int`` (after ``mj_rnePostConstraint``)."""
        d = self.data
        chord = d.site_xpos[self._tip] - d.site_xpos[self._pin_a]
        e = chord / np.linalg.norm(chord)
        # cfrc_int: the force the parent exerts on the body; a tension pulls the outboard part back toward A
        return -(d.cfrc_int[self._cut_bodies, 3:6] @ e)

    def rod_measures(self) -> dict:
        """The rod's chord-relative shape, modal amplitudes and recovered axial deformation (module docstring)."""
        m, d = self.model, self.data
        mujoco.mj_forward(m, d)
        if self._tension_count:
            tension = self._tension_sum / self._tension_count
            self._tension_sum = np.zeros(len(self._cut_bodies))
            self._tension_count = 0
        else:  # the first sample: no step yet
            mujoco.mj_rnePostConstraint(m, d)
            tension = self._tension()
        length = self.params.rod.length_m
        a, b = d.site_xpos[self._pin_a], d.site_xpos[self._tip]
        chord = b - a
        e = chord / np.linalg.norm(chord)
        normal = np.array([-e[1], e[0], 0.0])  # z × e: the paper's e_j
        pts = np.vstack([a, d.xpos[self._hinge_bodies], b]) - a
        v = pts @ normal / length
        xi = self._xi_nodes
        g = [math.sqrt(2.0) * _sin_projection_linear(xi, v, n * math.pi) for n in (1, 2, 3)]
        slope = np.diff(v) / np.diff(xi)
        k = math.pi
        psi1 = math.sqrt(2.0) * float(np.sum(slope * (np.sin(k * xi[1:]) - np.sin(k * xi[:-1])) / k))
        v_mid = float((d.site_xpos[self._mid] - a) @ normal)
        n_grid = np.interp(self._grid, xi, tension)
        u = np.concatenate(([0.0], np.cumsum(0.5 * (n_grid[1:] + n_grid[:-1]) * np.diff(self._grid)))) * length / self._ea
        h = u[-1] / length
        u_tilde = u / length - self._grid * h
        f1 = float(np.trapezoid(u_tilde * self._y1_grid, self._grid))
        return {"v_mid": v_mid, "g1": g[0], "g2": g[1], "g3": g[2], "psi1": psi1, "h": h, "u_end": h * length,
                "f1": f1, "axial_force_b": float(tension[-1]),
                "loop_gap": float(np.linalg.norm(d.site_xpos[self._tip] - d.site_xpos[self._slider_pin]))}

    def truth(self) -> tuple[float, ...]:
        d = self.data
        rod = self.rod_measures()
        theta = d.qpos[self._crank_q]
        phi = math.asin(max(-1.0, min(1.0, self.params.mechanism.crank_ratio * math.sin(theta))))
        values = {
            "tau": d.time * self.params.omega_t_rad_s, "theta": float(theta), "theta_dot": float(d.qvel[self._crank_v]),
            "phi": phi, "i_q": self._torque / self.drive.torque_per_amp_n_m_a, "torque": self._torque,
            "slider_x": float(d.qpos[self._slider_q]) + self._slider_x0, "disturbance": self._force, **rod,
        }
        return tuple(values[name] for name in TRUTH_NAMES)
