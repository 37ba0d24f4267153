"""Can the boom's actuator track a sine?  Feasibility of θ(t) = θ0 + A sin(2π f t).

The closed-loop scenarios measurement2/3/4 (thesis Ch. 7, App. C, D) ask the
boom angle to follow a 2° sine at 1, 3 and 10 Hz around 50°.  This module
answers, from the project's parameter objects only, whether the valve, the
supply and the cylinder can deliver such a motion at all, and the largest
amplitude they can deliver at a given θ0 and f (:meth:`SineFeasibility.max_amplitude_rad`,
for a reference governor that scales a requested sine to
``min(requested, feasible)``).  Pure numpy; nothing here imports the physics
engine (``vdc/`` never does).

The model, per sample of one period (``samples_per_cycle`` equal steps):

1. the sine's motion; piston position x(θ) and lever arm k = ∂x/∂θ of the
   closed chain (eq. 5.34, 5.37);
2. the rigid chain of Table 6.1 (boom link, barrel, piston-and-rod; the base
   fixed) through its kinetic energy ½ J_c(θ) θ̇² and gravity potential;
3. the flexible beam (the FE model of :mod:`fem`, clamped at the rod-eye
   section, 60 kg tip load) in modal coordinates: its steady harmonic
   response and the root moment τ_b (eq. 4.15 with the flexible rows
   substituted);
4. the first bending mode at the closed-loop damping ratio ζ1
   (``mode1_damping_ratio``), supplied by the joint's motion with
   ``active_mode1_damping=True`` (no root stress) or, with False, as
   material damping (the pessimistic bound);
5. the cylinder force f_c = (τ_c + τ_b)/k and the pressure force
   f_p = f_c + f_f (eq. 5.128) with the plant's friction (eq. 5.121-5.127);
6. the valve command of the feed-forward inverse, eq. 5.148-5.149 without
   feedback, with the chamber pressure level integrated over the cycle
   (``compressibility=False`` is the pessimistic incompressible ablation,
   not a recommended setting);
7. feasible iff ``max |u| ≤ margin · command_limit_v``, both chamber
   pressures stay in [p_r, p_s] over the cycle and θ0 ± A stays inside the
   stroke; the utilisation is ≤ 1 exactly when feasible.

Derivation, measurements and what is not modelled:
docs/boom.md (studies/feasibility.py, "The model").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

import fem
from hydraulics.params import HydraulicsParams
from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry, RigidBodyParams
from fem.constants import GRAVITY_M_S2
from vdc.subsystems.valve_cylinder import ValveModel
from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics

__all__ = [
    "ActuatorLimits",
    "AmplitudeLimit",
    "SineCycle",
    "SineFeasibility",
    "SineRequirement",
    "actuator_limits",
    "DEFAULT_MODE1_DAMPING_RATIO",
    "PLANT_MODE1_FREQUENCY_HZ",
    "RATED_PRESSURE_DROP_PA",
]

#: The first clamped mode of the plant's closed chain with the boom angle held (Hz): fitted to the
#: plant's tip response under a pure 0.3° sine at 1 Hz (systems.boom.studies.limits.plant_mode1_frequency_hz,
#: re-measured by tests/systems/boom/test_limits.py); the FE (40 elements) says 1.181 Hz.
PLANT_MODE1_FREQUENCY_HZ = 1.157
#: Default closed-loop damping ratio of the first bending mode (-), see the module docstring.
DEFAULT_MODE1_DAMPING_RATIO = 0.2
#: Pressure drop per edge at which a valve's nominal flow is quoted (Pa): 35 bar.
RATED_PRESSURE_DROP_PA = 35e5
#: Sub-steps of the chamber-level integration per sample.
_SUBSTEPS = 2
#: Whole periods the level equation runs before the kept one (plus a quarter).
_LEVEL_PERIODS = 1

FloatArray = NDArray[np.float64]


def _real(name: str, value: object, *, positive: bool = False, nonnegative: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if positive and not v > 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    if nonnegative and not v >= 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return v


# ----------------------------------------------------------------------------
# Static limits
# ----------------------------------------------------------------------------


@dataclass(frozen=True)
class ActuatorLimits:
    """Static limits of the valve-controlled cylinder in the closed chain (SI units).

    Attributes
    ----------
    command_limit_v : float
        Valve command limit (V).
    supply_pressure_pa, return_pressure_pa : float
        p_s, p_r (Pa gauge).
    piston_area_a_m2, piston_area_b_m2 : float
        A_a (piston side), A_b (annulus) (m²).
    c_p1, c_n1, c_p2, c_n2 : float
        Valve flow coefficients (m³ s⁻¹ Pa⁻½ V⁻¹), eq. 5.136-5.137.
    stall_force_extend_n : float
        Largest pushing pressure force, ``A_a p_s - A_b p_r`` (N), at zero speed.
    stall_force_retract_n : float
        Largest pulling pressure force (magnitude), ``A_b p_s - A_a p_r`` (N).
    no_load_speed_extend_m_s, no_load_speed_retract_m_s : float
        Steady piston speeds at full opening and zero pressure force (m/s,
        both > 0).
    rated_edge_flow_m3_per_s : float
        Flow of the P→A edge at full opening and 35 bar (m³/s).
    lever_arm_min_m_per_rad, lever_arm_max_m_per_rad : float
        Range of ∂x/∂θ over the stroke (m/rad).
    lever_arm_min_theta_rad, lever_arm_max_theta_rad : float
        Boom angles where they occur (rad).
    theta_min_rad, theta_max_rad : float
        Boom angles at x = 0 and x = stroke (rad).
    stroke_m : float
        Cylinder stroke (m).
    """

    command_limit_v: float
    supply_pressure_pa: float
    return_pressure_pa: float
    piston_area_a_m2: float
    piston_area_b_m2: float
    c_p1: float
    c_n1: float
    c_p2: float
    c_n2: float
    stall_force_extend_n: float
    stall_force_retract_n: float
    no_load_speed_extend_m_s: float
    no_load_speed_retract_m_s: float
    rated_edge_flow_m3_per_s: float
    lever_arm_min_m_per_rad: float
    lever_arm_max_m_per_rad: float
    lever_arm_min_theta_rad: float
    lever_arm_max_theta_rad: float
    theta_min_rad: float
    theta_max_rad: float
    stroke_m: float

    def _command(self, command_v: float | None) -> float:
        if command_v is None:
            return self.command_limit_v
        u = _real("command_v", command_v, nonnegative=True)
        return min(u, self.command_limit_v)

    def extend_speed_m_s(self, force_n: float | FloatArray, command_v: float | None = None) -> FloatArray | float:
        """Steady extension speed (m/s, >= 0) against the pressure force ``force_n``.

        Steady (incompressible) flow through P→A and B→T at the opening
        ``command_v`` (default and at most the command limit):
        ``v = u sqrt((A_a p_s - A_b p_r - f) / (A_a³/c_p1² + A_b³/c_n2²))``,
        0 for f at or above the stall force.  ``force_n`` is the pressure
        force A_a p_a - A_b p_b (N; load plus friction), scalar or array.
        Below ``A_a p_r - A_b p_s/k`` (a pulling load) the piston-side
        pressure of that steady flow would fall under p_r (cavitation).
        """
        u = self._command(command_v)
        a, b = self.piston_area_a_m2, self.piston_area_b_m2
        den = a**3 / self.c_p1**2 + b**3 / self.c_n2**2
        f = np.asarray(force_n, dtype=float)
        v = u * np.sqrt(np.maximum(self.stall_force_extend_n - f, 0.0) / den)
        return float(v) if v.ndim == 0 else v

    def retract_speed_m_s(self, force_n: float | FloatArray, command_v: float | None = None) -> FloatArray | float:
        """Steady retraction speed (m/s, >= 0, a magnitude) with the pressure force ``force_n``.

        Steady flow through P→B and A→T:
        ``v = u sqrt((A_b p_s - A_a p_r + f) / (A_b³/c_p2² + A_a³/c_n1²))``,
        0 for f at or below minus the retract stall force.  A positive
        (pushing, e.g. holding the boom up) force speeds the retraction.
        """
        u = self._command(command_v)
        a, b = self.piston_area_a_m2, self.piston_area_b_m2
        den = b**3 / self.c_p2**2 + a**3 / self.c_n1**2
        f = np.asarray(force_n, dtype=float)
        v = u * np.sqrt(np.maximum(self.stall_force_retract_n + f, 0.0) / den)
        return float(v) if v.ndim == 0 else v

    def as_dict(self) -> dict:
        """JSON-ready dict of the fields (floats)."""
        return {name: float(getattr(self, name)) for name in self.__dataclass_fields__}


def actuator_limits(hydraulics_params: HydraulicsParams, kinematics: ClosedChainKinematics,
                    *, grid_points: int = 601) -> ActuatorLimits:
    """Static limits of the actuator: stall forces, full-opening speeds, lever arm range.

    Parameters
    ----------
    hydraulics_params : hydraulics.params.HydraulicsParams
        Valve coefficients and command limit, supply/return pressure, cylinder areas.
    kinematics : systems.boom.controllers.vdc.kinematics.ClosedChainKinematics
        The closed chain (stroke limits, lever arm ∂x/∂θ).
    grid_points : int, optional
        Samples of θ over the stroke for the lever arm range.

    Returns
    -------
    ActuatorLimits
    """
    if not isinstance(hydraulics_params, HydraulicsParams):
        raise ValueError(f"hydraulics_params must be a HydraulicsParams, got {hydraulics_params!r}")
    if not isinstance(kinematics, ClosedChainKinematics):
        raise ValueError(f"kinematics must be a ClosedChainKinematics, got {kinematics!r}")
    if isinstance(grid_points, bool) or not isinstance(grid_points, int) or grid_points < 3:
        raise ValueError(f"grid_points must be an integer >= 3, got {grid_points!r}")
    v, cyl, sup = hydraulics_params.valve, hydraulics_params.cylinder, hydraulics_params.supply
    a, b = cyl.piston_area_a_m2, cyl.piston_area_b_m2
    p_s, p_r = sup.supply_pressure_pa, sup.return_pressure_pa
    u = v.command_limit_v
    f_ext = a * p_s - b * p_r
    f_ret = b * p_s - a * p_r
    thetas = np.linspace(kinematics.theta_min, kinematics.theta_max, grid_points)
    arms = np.array([kinematics.state(float(t)).dx_dq for t in thetas])
    i_min, i_max = int(np.argmin(arms)), int(np.argmax(arms))
    return ActuatorLimits(
        command_limit_v=u,
        supply_pressure_pa=p_s,
        return_pressure_pa=p_r,
        piston_area_a_m2=a,
        piston_area_b_m2=b,
        c_p1=v.c_p1, c_n1=v.c_n1, c_p2=v.c_p2, c_n2=v.c_n2,
        stall_force_extend_n=f_ext,
        stall_force_retract_n=f_ret,
        no_load_speed_extend_m_s=u * math.sqrt(f_ext / (a**3 / v.c_p1**2 + b**3 / v.c_n2**2)),
        no_load_speed_retract_m_s=u * math.sqrt(f_ret / (b**3 / v.c_p2**2 + a**3 / v.c_n1**2)),
        rated_edge_flow_m3_per_s=v.c_p1 * u * math.sqrt(RATED_PRESSURE_DROP_PA),
        lever_arm_min_m_per_rad=float(arms[i_min]),
        lever_arm_max_m_per_rad=float(arms[i_max]),
        lever_arm_min_theta_rad=float(thetas[i_min]),
        lever_arm_max_theta_rad=float(thetas[i_max]),
        theta_min_rad=kinematics.theta_min,
        theta_max_rad=kinematics.theta_max,
        stroke_m=kinematics.stroke,
    )


# ----------------------------------------------------------------------------
# Results
# ----------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SineCycle:
    """One period of the required motion, force, pressures and command.

    Every array has shape (n,), n = ``samples_per_cycle``, at the times
    ``t_s = k / (n f)``, k = 0..n-1 (θ = θ0 at t = 0, rising).

    Attributes
    ----------
    t_s : time (s)
    theta_rad, theta_dot_rad_s, theta_ddot_rad_s2 : boom angle and its derivatives
    x_m, xdot_m_s : piston position (m) and velocity (m/s)
    lever_arm_m_per_rad : ∂x/∂θ (m/rad)
    chain_torque_n_m : rigid closed chain (inertia, velocity product, gravity) (N m)
    beam_torque_n_m : the flexible beam and tip load (dynamic + gravity) (N m)
    cylinder_force_n : f_c = (chain + beam torque) / lever arm (N)
    friction_force_n : f_f (N)
    piston_force_n : f_p = f_c + f_f = A_a p_a - A_b p_b (N)
    piston_force_rate_n_s : ḟ_p (N/s)
    p_a_pa, p_b_pa : chamber pressures (Pa gauge), the periodic level (item 6 of the model,
        docs/boom.md (studies/feasibility.py, "The model"))
    command_v : valve command u (V), not saturated
    """

    t_s: FloatArray
    theta_rad: FloatArray
    theta_dot_rad_s: FloatArray
    theta_ddot_rad_s2: FloatArray
    x_m: FloatArray
    xdot_m_s: FloatArray
    lever_arm_m_per_rad: FloatArray
    chain_torque_n_m: FloatArray
    beam_torque_n_m: FloatArray
    cylinder_force_n: FloatArray
    friction_force_n: FloatArray
    piston_force_n: FloatArray
    piston_force_rate_n_s: FloatArray
    p_a_pa: FloatArray
    p_b_pa: FloatArray
    command_v: FloatArray


@dataclass(frozen=True)
class SineRequirement:
    """What one sine asks of the actuator (summary of a :class:`SineCycle`).

    Attributes
    ----------
    theta0_rad, amplitude_rad, frequency_hz : float
        The sine.
    max_abs_command_v : float
        Peak |u| over the cycle (V).
    min_command_v, max_command_v : float
        Most negative / most positive u (V).
    min_p_a_pa, max_p_a_pa, min_p_b_pa, max_p_b_pa : float
        Chamber pressure range (Pa gauge).
    min_piston_force_n, max_piston_force_n : float
        Range of f_p (N).
    min_x_m, max_x_m : float
        Piston range (m).
    max_speed_m_s : float
        Peak |ẋ| (m/s).
    command_utilisation, pressure_utilisation, stroke_utilisation : float
        max|u|/(margin u_lim); the largest |2(p - p_r)/(p_s - p_r) - 1|;
        A / (room to the nearer stroke end).  Each ≤ 1 when satisfied.
    utilisation : float
        The largest of the three.
    feasible : bool
        ``utilisation <= 1``.
    limiting : str
        "command", "pressure" or "stroke": the largest utilisation.
    mode1_tip_amplitude_m : float
        Amplitude of the first mode's tip deflection relative to the rigid boom (m).
    active_damping_deviation_rad : float
        Amplitude of the joint deviation from the reference that the active
        share of ζ1 implies (rad); 0 with ``active_mode1_damping=False``.
    """

    theta0_rad: float
    amplitude_rad: float
    frequency_hz: float
    max_abs_command_v: float
    min_command_v: float
    max_command_v: float
    min_p_a_pa: float
    max_p_a_pa: float
    min_p_b_pa: float
    max_p_b_pa: float
    min_piston_force_n: float
    max_piston_force_n: float
    min_x_m: float
    max_x_m: float
    max_speed_m_s: float
    command_utilisation: float
    pressure_utilisation: float
    stroke_utilisation: float
    utilisation: float
    feasible: bool
    limiting: str
    mode1_tip_amplitude_m: float
    active_damping_deviation_rad: float


@dataclass(frozen=True)
class AmplitudeLimit:
    """The largest feasible amplitude of a sine and what limits it.

    Attributes
    ----------
    amplitude_rad : float
        Largest feasible amplitude (rad).
    limiting : str
        The constraint violated just above it: "command", "pressure" or
        "stroke" (also "stroke" when θ0 is outside the stroke or the sine
        reaching a stroke end is feasible).
    requirement : SineRequirement or None
        What the sine at ``amplitude_rad`` asks (None when θ0 is outside the stroke).
    """

    amplitude_rad: float
    limiting: str
    requirement: SineRequirement | None


# ----------------------------------------------------------------------------
# Rigid closed chain, vectorised
# ----------------------------------------------------------------------------


@dataclass(frozen=True)
class _Body:
    mass: float
    rx: float
    ry: float
    izz: float

    @classmethod
    def of(cls, p: RigidBodyParams) -> "_Body":
        return cls(p.mass_kg, p.com_x_m, p.com_y_m, p.izz_kg_m2)


@dataclass(frozen=True)
class _Chain:
    """x(θ), ∂x/∂θ, J_c(θ) and the gravity torque of the rigid chain, for arrays of θ.

    Pivot at the origin, plane (X forward, Z up).  Rod-eye pin at
    R(θ)(u, w) (boom axes), base pin b fixed; the cylinder axis runs from b
    to the rod-eye pin at angle φ; the piston's CoM is at
    ``b + R(φ)(c + r_x, r_y)`` (c the pin-to-pin length, (r_x, r_y) its
    offset in {B22}), the barrel's at ``b + R(φ) r``, the boom link's at
    ``R(θ - a2) r`` ({B11}).
    """

    u: float
    w: float
    bx: float
    bz: float
    x0: float
    a2: float
    link: _Body
    barrel: _Body
    piston: _Body
    g: float

    def lever(self, theta: FloatArray) -> tuple[FloatArray, ...]:
        """(x, k = ∂x/∂θ, c, φ, ∂φ/∂θ) for θ (rad)."""
        ct, st = np.cos(theta), np.sin(theta)
        px = ct * self.u - st * self.w
        pz = st * self.u + ct * self.w
        dpx = -st * self.u - ct * self.w
        dpz = ct * self.u - st * self.w
        dx, dz = px - self.bx, pz - self.bz
        c = np.hypot(dx, dz)
        k = (dx * dpx + dz * dpz) / c
        dphi = (dx * dpz - dz * dpx) / (c * c)
        return c - self.x0, k, c, np.arctan2(dz, dx), dphi

    def inertia_gravity(self, theta: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(J_c, ∂V_c/∂θ): generalised inertia (kg m²) and gravity torque (N m)."""
        _, k, c, phi, dphi = self.lever(theta)
        cp, sp = np.cos(phi), np.sin(phi)
        # boom link: rotates with θ about the pivot
        lk = self.link
        pl = theta - self.a2
        j = lk.izz + lk.mass * (lk.rx**2 + lk.ry**2) + 0.0 * theta
        grav = lk.mass * self.g * (lk.rx * np.cos(pl) - lk.ry * np.sin(pl))
        # barrel: rotates with φ about the base pin
        br = self.barrel
        j = j + (br.izz + br.mass * (br.rx**2 + br.ry**2)) * dphi**2
        grav = grav + br.mass * self.g * dphi * (br.rx * cp - br.ry * sp)
        # piston and rod: slides along and rotates with the barrel
        ps = self.piston
        along = k - dphi * ps.ry
        across = dphi * (c + ps.rx)
        j = j + ps.mass * (along**2 + across**2) + ps.izz * dphi**2
        grav = grav + ps.mass * self.g * (sp * along + cp * across)
        return j, grav

    def torque(self, theta: FloatArray, theta_dot: FloatArray, theta_ddot: FloatArray) -> FloatArray:
        """``J_c θ̈ + ½ J_c' θ̇² + ∂V_c/∂θ`` (N m)."""
        h = 1e-5
        j, grav = self.inertia_gravity(theta)
        jp, _ = self.inertia_gravity(theta + h)
        jm, _ = self.inertia_gravity(theta - h)
        return j * theta_ddot + 0.25 * (jp - jm) / h * theta_dot**2 + grav


# ----------------------------------------------------------------------------
# The feasibility model
# ----------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SineFeasibility:
    """Feasibility of sine references θ0 + A sin(2π f t) for the boom's actuator.

    Build with :meth:`from_params`.  All methods are pure and deterministic;
    the model is described in the module docstring.

    Attributes
    ----------
    hydraulics_params : hydraulics.params.HydraulicsParams
    kinematics : systems.boom.controllers.vdc.kinematics.ClosedChainKinematics
    mode1_damping_ratio : float
        Closed-loop damping ratio ζ1 of the first bending mode (-).
    active_mode1_damping : bool
        True: ζ1 beyond the structural value is supplied through the joint
        (no root stress); False: all of ζ1 is material damping.
    margin : float
        Fraction of the command limit the sine may use, in (0, 1].
    compressibility : bool
        Include the ḟ_p/β term of eq. 5.149.
    friction : bool
        Include the piston friction.
    samples_per_cycle : int
        Samples of one period.
    gravity_m_s2 : float
    mode_frequencies_hz : numpy.ndarray, shape (2N,)
        Clamped-beam natural frequencies (Hz).
    structural_damping_ratios : numpy.ndarray, shape (2N,)
        Rayleigh modal damping ratios of the beam (-).
    beam_rigid_inertia_kg_m2 : float
        M_θθ: beam and tip load about the pivot (kg m²).
    """

    hydraulics_params: HydraulicsParams
    kinematics: ClosedChainKinematics
    mode1_damping_ratio: float
    active_mode1_damping: bool
    margin: float
    compressibility: bool
    friction: bool
    samples_per_cycle: int
    gravity_m_s2: float
    mode_frequencies_hz: FloatArray
    structural_damping_ratios: FloatArray
    beam_rigid_inertia_kg_m2: float
    _chain: _Chain = field(repr=False)
    _omega: FloatArray = field(repr=False)
    _gamma: FloatArray = field(repr=False)
    _rho: FloatArray = field(repr=False)
    _tip_shape: FloatArray = field(repr=False)
    _zeta_response: FloatArray = field(repr=False)
    _zeta_stress: FloatArray = field(repr=False)
    _first_moment: float = field(repr=False)
    _r_kinv_r: float = field(repr=False)
    _valve: ValveModel = field(repr=False)
    _limits: ActuatorLimits = field(repr=False)
    pressure_limits: str = "valve"

    # -- construction ------------------------------------------------------
    @classmethod
    def from_params(
        cls,
        hydraulics_params: HydraulicsParams,
        geometry: ClosedChainGeometry,
        boom: BoomParams,
        bodies: ClosedChainBodies,
        *,
        mode1_damping_ratio: float = DEFAULT_MODE1_DAMPING_RATIO,
        active_mode1_damping: bool = True,
        margin: float = 1.0,
        compressibility: bool = True,
        friction: bool = True,
        fe_elements: int = 40,
        samples_per_cycle: int = 128,
        gravity_m_s2: float = GRAVITY_M_S2,
        mode1_frequency_hz: float | None = None,
        pressure_limits: str = "valve",
    ) -> "SineFeasibility":
        """The model for the project's parameter objects.

        Parameters
        ----------
        hydraulics_params : hydraulics.params.HydraulicsParams
            Valve, supply, fluid, cylinder and friction.
        geometry : params.ClosedChainGeometry
            The closed chain (with ``hydraulics_params.cylinder``'s stroke).
        boom : params.BoomParams
            Flexible beam, tip load, structural damping ratios.
        bodies : params.ClosedChainBodies
            Table 6.1 rigid bodies (the base is fixed and not used).
        mode1_damping_ratio : float, optional
            Closed-loop ζ1 of the first bending mode, in [0, 1).  Default 0.2
            (slightly below what the tuned VDC measures on the plant; docs/boom.md
            (studies/feasibility.py, "The model", item 4)).
        active_mode1_damping : bool, optional
            See the class attributes.  Default True.
        margin : float, optional
            Usable fraction of the command limit, in (0, 1].  Default 1.
        compressibility, friction : bool, optional
            Model switches (default on).
        fe_elements : int, optional
            Elements of the FE beam (default 40, the mesh the plant is tuned to).
        samples_per_cycle : int, optional
            Samples of one period, a multiple of 4, >= 16 (default 128).
        gravity_m_s2 : float, optional
        mode1_frequency_hz : float or None, optional
            The first clamped mode's frequency (Hz) in place of the FE's
            (shape, coupling and static compliance kept): the plant's closed
            chain puts it at :data:`PLANT_MODE1_FREQUENCY_HZ` with the boom
            angle held, 2 % below the FE's 1.18 Hz, which moves the 1 Hz
            response by 16 % (docs/boom.md, "The plant's first mode").
            ``None``: the FE's.
        pressure_limits : {"valve", "plant"}, optional
            The admissible chamber pressures: "valve" [p_r, p_s] (the
            default: what the valve can hold without the relief valve or
            cavitation, the governor's criterion) or "plant" [cavitation
            floor, relief] (what the plant's limit-finder,
            :mod:`systems.boom.studies.limits`, admits: no refill, no spill).

        Raises
        ------
        ValueError
            On a wrong type or a value out of range.
        """
        if not isinstance(hydraulics_params, HydraulicsParams):
            raise ValueError(f"hydraulics_params must be a HydraulicsParams, got {hydraulics_params!r}")
        if not isinstance(geometry, ClosedChainGeometry):
            raise ValueError(f"geometry must be a ClosedChainGeometry, got {geometry!r}")
        if not isinstance(boom, BoomParams):
            raise ValueError(f"boom must be a BoomParams, got {boom!r}")
        if not isinstance(bodies, ClosedChainBodies):
            raise ValueError(f"bodies must be a ClosedChainBodies, got {bodies!r}")
        zeta1 = _real("mode1_damping_ratio", mode1_damping_ratio, nonnegative=True)
        if not zeta1 < 1.0:
            raise ValueError(f"mode1_damping_ratio must be < 1, got {mode1_damping_ratio!r}")
        m = _real("margin", margin, positive=True)
        if not m <= 1.0:
            raise ValueError(f"margin must be in (0, 1], got {margin!r}")
        for name, flag in (("active_mode1_damping", active_mode1_damping),
                           ("compressibility", compressibility), ("friction", friction)):
            if not isinstance(flag, bool):
                raise ValueError(f"{name} must be a bool, got {flag!r}")
        if isinstance(samples_per_cycle, bool) or not isinstance(samples_per_cycle, int) \
                or samples_per_cycle < 16 or samples_per_cycle % 4:
            raise ValueError(f"samples_per_cycle must be a multiple of 4, >= 16, got {samples_per_cycle!r}")
        g = _real("gravity_m_s2", gravity_m_s2, nonnegative=True)
        if pressure_limits not in ("valve", "plant"):
            raise ValueError(f"pressure_limits must be 'valve' or 'plant', got {pressure_limits!r}")
        f1 = None if mode1_frequency_hz is None else _real("mode1_frequency_hz", mode1_frequency_hz, positive=True)

        kin = ClosedChainKinematics(geometry, hydraulics_params.cylinder)
        u_pin, w_pin = geometry.rod_pin_boom()
        bx, bz = geometry.base_pin_xz()
        chain = _Chain(u_pin, w_pin, bx, bz, geometry.x0, math.radians(geometry.a2_deg),
                       _Body.of(bodies.boom_link), _Body.of(bodies.cylinder), _Body.of(bodies.piston), g)

        model = fem.assemble(fem.BeamFE.from_boom(boom, geometry), fe_elements)
        modes = fem.modal_analysis(model)
        omega = np.array(modes.omega_rad_s)
        alpha, beta = fem.rayleigh_coefficients(omega[0], omega[1], *boom.damping_ratios)
        zeta_s = np.array(fem.modal_damping_ratios(omega, alpha, beta))
        if f1 is not None:
            if not 2.0 * math.pi * f1 < omega[1]:
                raise ValueError(f"mode1_frequency_hz must be below the second mode "
                                 f"({omega[1] / (2.0 * math.pi):.3f} Hz), got {mode1_frequency_hz!r}")
            omega[0] = 2.0 * math.pi * f1
        zeta_resp = zeta_s.copy()
        zeta_resp[0] = zeta1
        zeta_stress = zeta_s.copy()
        zeta_stress[0] = min(zeta_s[0], zeta1) if active_mode1_damping else zeta1
        shapes = np.array(modes.shapes)
        gamma = shapes.T @ np.array(model.m_qtheta)
        rho = shapes.T @ np.array(model.unit_load_kg)
        r_kinv_r = float(np.sum(rho**2 / omega**2))
        tip = shapes[model.tip_deflection_index].copy()
        for a in (omega, zeta_s, zeta_resp, zeta_stress, gamma, rho, tip):
            a.flags.writeable = False
        freqs = omega / (2.0 * math.pi)
        freqs.flags.writeable = False
        return cls(
            hydraulics_params=hydraulics_params,
            kinematics=kin,
            mode1_damping_ratio=zeta1,
            active_mode1_damping=active_mode1_damping,
            margin=m,
            compressibility=compressibility,
            friction=friction,
            samples_per_cycle=samples_per_cycle,
            gravity_m_s2=g,
            mode_frequencies_hz=freqs,
            structural_damping_ratios=zeta_s,
            beam_rigid_inertia_kg_m2=model.m_thetatheta,
            _chain=chain,
            _omega=omega,
            _gamma=gamma,
            _rho=rho,
            _tip_shape=tip,
            _zeta_response=zeta_resp,
            _zeta_stress=zeta_stress,
            _first_moment=model.first_moment_kg_m,
            _r_kinv_r=r_kinv_r,
            _valve=ValveModel.from_params(hydraulics_params),
            _limits=actuator_limits(hydraulics_params, kin),
            pressure_limits=pressure_limits,
        )

    # -- static limits -----------------------------------------------------
    def limits(self) -> ActuatorLimits:
        """The static :class:`ActuatorLimits` of this actuator and chain."""
        return self._limits

    # -- the beam's frequency response --------------------------------------
    def beam_root_inertia_kg_m2(self, frequency_hz: float) -> complex:
        """Root moment of the beam per unit base angular acceleration, J(ω) (kg m², complex).

        ``τ_b = J(ω) θ̈`` for θ = Re(Θ e^{jωt}) without gravity:
        ``J = (M_θθ - ΣΓ²) + Σ Γ_i² (ω_i² + 2jζ_m,i ω_i ω) / (ω_i² - ω² + 2jζ_i ω_i ω)``.
        ``J(0) = M_θθ`` (the rigid beam and tip about the pivot); |J| peaks
        at the first clamped-free frequency.
        """
        f = _real("frequency_hz", frequency_hz, nonnegative=True)
        w = 2.0 * math.pi * f
        om, g2 = self._omega, self._gamma**2
        d = om**2 - w * w + 2j * self._zeta_response * om * w
        resid = self.beam_rigid_inertia_kg_m2 - float(np.sum(g2))
        return complex(resid + np.sum(g2 * (om**2 + 2j * self._zeta_stress * om * w) / d))

    def tip_response(self, theta0_rad: float, frequency_hz: float) -> complex:
        """Tip deflection w per unit boom angle under θ = θ0 + A sin ωt (m/rad, complex, all modes).

        The steady base-rotation response of the clamped beam (gravity's part included):
        ``W/Θ = Σ φ_tip,i (Γ_i ω² + g sin θ0 ρ_i) / (ω_i² - ω² + 2jζ_i ω_i ω)``, with the phasor
        convention Re(W e^{jωt}); the quantity the plant's first mode is identified from
        (:func:`systems.boom.studies.limits.plant_mode1_frequency_hz`).
        """
        th0, f = self._check(theta0_rad, frequency_hz)
        w = 2.0 * math.pi * f
        om = self._omega
        gs = self.gravity_m_s2 * math.sin(th0)
        d = om**2 - w * w + 2j * self._zeta_response * om * w
        return complex(np.sum(self._tip_shape * (self._gamma * w * w + gs * self._rho) / d))

    def _beam_phasors(self, theta0: float, w: float) -> tuple[complex, complex, complex]:
        """Per unit amplitude A of δθ = A sin ωt: (root-moment phasor, mode-1 η phasor,
        active-damping deviation phasor), all to be multiplied by A e^{jωt}."""
        om, gam, rho = self._omega, self._gamma, self._rho
        gs = self.gravity_m_s2 * math.sin(theta0)
        theta_ph = -1j  # A sin ωt = Re(-jA e^{jωt})
        d = om**2 - w * w + 2j * self._zeta_response * om * w
        eta = (gam * w * w + gs * rho) * theta_ph / d
        resid = self.beam_rigid_inertia_kg_m2 - float(np.sum(gam**2))
        torque = ((-w * w * resid + gs * float(np.sum(gam * rho))) * theta_ph
                  - np.sum((gam * (om**2 + 2j * self._zeta_stress * om * w) + gs * rho) * eta))
        z_act = self._zeta_response[0] - self._zeta_stress[0]
        dev = -2j * z_act * om[0] * eta[0] / (gam[0] * w) if w > 0.0 else 0.0j
        return complex(torque), complex(eta[0]), complex(dev)

    # -- one cycle ---------------------------------------------------------
    def _check(self, theta0_rad: float, frequency_hz: float) -> tuple[float, float]:
        th0 = _real("theta0_rad", theta0_rad)
        f = _real("frequency_hz", frequency_hz, positive=True)
        return th0, f

    def _check_amplitude(self, theta0: float, amplitude_rad: float) -> float:
        amp = _real("amplitude_rad", amplitude_rad, nonnegative=True)
        for theta in (theta0 - amp, theta0 + amp):
            self.kinematics.state(theta)  # raises where eq. 5.34-5.39 are singular
        return amp

    def _stroke_room(self, theta0: float) -> float:
        kin = self.kinematics
        return min(theta0 - kin.theta_min, kin.theta_max - theta0)

    def _forces(self, theta0: float, amp: float, w: float, phase: FloatArray, torque_ph: complex,
                x_lo: float, x_hi: float, mean_speed: float):
        """Everything but the valve at the phases ``phase`` (= ωt)."""
        sn, cs = np.sin(phase), np.cos(phase)
        th = theta0 + amp * sn
        thd = amp * w * cs
        thdd = -amp * w * w * sn
        x, k, _, _, _ = self._chain.lever(th)
        tau_c = self._chain.torque(th, thd, thdd)
        g = self.gravity_m_s2
        tau_b = (g * self._first_moment * np.cos(th)
                 + g * g * np.sin(th) * math.cos(theta0) * self._r_kinv_r
                 + (amp * torque_ph * np.exp(1j * phase)).real)
        f_c = (tau_c + tau_b) / k
        xd = k * thd
        if self.friction:
            f_f = self._friction(x, xd, cs, x_lo, x_hi, mean_speed)
        else:
            f_f = np.zeros_like(x)
        return th, thd, thdd, x, xd, k, tau_c, tau_b, f_c, f_f

    def _friction(self, x: FloatArray, xd: FloatArray, cs: FloatArray, x_lo: float, x_hi: float,
                  mean_speed: float) -> FloatArray:
        """Plant friction (hydraulics.friction.plant_friction_force) along a sine, periodic state."""
        fr = self.hydraulics_params.friction
        z_ss = fr.z_ss_m
        rising = cs >= 0.0
        s = np.where(rising, 1.0, -1.0)
        dx = np.where(rising, x - x_lo, x_hi - x)
        half = max(x_hi - x_lo, 0.0)
        # bristle z (eq. 5.122) relaxes from -sZ over z_ss; periodic start Z = z_ss tanh(X/2z_ss)
        zz = z_ss * math.tanh(half / (2.0 * z_ss)) if half > 0.0 else 0.0
        z = s * (z_ss - (zz + z_ss) * np.exp(-dx / z_ss))
        coul = np.where(z > 0.0, fr.k_cp_n, fr.k_cn_n) * z / z_ss
        kv = np.where(xd > 0.0, fr.k_vp_n_s_per_m, np.where(xd < 0.0, fr.k_vn_n_s_per_m, 0.0))
        f_cf = coul + fr.k0_n + kv * fr.phi * xd
        # presliding contact (elastic-plastic, |y| <= z_ss) and its share 𝓛 (eq. 5.126)
        y0 = min(z_ss, 0.5 * half)
        y = s * np.clip(dx - y0, -z_ss, z_ss)
        f_sf = np.where(y > 0.0, fr.k_fp_n, fr.k_fn_n) * y / z_ss
        a = fr.delta1_s_per_m * mean_speed
        lam = 1.0 / (1.0 + a * a * a)
        return (1.0 - lam) * f_cf + lam * f_sf

    def _command_fd(self, f_dot: FloatArray, x: FloatArray, xd: FloatArray):
        """u_fd of eq. 5.149 without feedback (m²/s) and the effective chamber lengths x_a, x_b (m)."""
        vm = self._valve
        xs = np.clip(x, 0.0, vm.stroke)
        xa, xb = vm.len_a0 + xs, vm.len_b0 + vm.stroke - xs
        u_fd = (vm.area_a / xa + vm.area_b / xb) * xd
        if self.compressibility:
            u_fd = u_fd + f_dot / vm.beta
        return u_fd, xa, xb

    def _steady_level(self, f_p: FloatArray, extend: FloatArray) -> FloatArray:
        """p_a of the steady (incompressible) orifice balance Q_a/Q_b = -A_a/A_b of the open edges."""
        vm = self._valve
        p_s, p_r = self.hydraulics_params.supply.supply_pressure_pa, vm.p_r
        a_a, a_b = vm.area_a, vm.area_b
        k_e = (a_a * vm.c_n2 / (a_b * vm.c_p1)) ** 2
        k_r = (a_a * vm.c_p2 / (a_b * vm.c_n1)) ** 2
        pb_e = (a_a * p_s + a_a * k_e * p_r - f_p) / (a_a * k_e + a_b)
        pb_r = (a_a * p_r + a_a * k_r * p_s - f_p) / (a_a * k_r + a_b)
        return np.where(extend, p_s - k_e * (pb_e - p_r), p_r + k_r * (p_s - pb_r))

    def _gains(self, p_a: FloatArray, p_b: FloatArray, xa: FloatArray, xb: FloatArray, u_fd: FloatArray):
        """D± of eq. 5.145-5.146 as :func:`systems.boom.controllers.vdc.actuator.valve_gains` (clipped pressures, D >= d_min)."""
        vm = self._valve
        p_s, p_r = self.hydraulics_params.supply.supply_pressure_pa, vm.p_r
        pa = np.clip(p_a, p_r, p_s)
        pb = np.clip(p_b, p_r, p_s)
        d_pos = vm.c_p1 * np.sqrt(p_s - pa) / xa + vm.c_n2 * np.sqrt(pb - p_r) / xb
        d_neg = vm.c_n1 * np.sqrt(pa - p_r) / xa + vm.c_p2 * np.sqrt(p_s - pb) / xb
        return np.maximum(np.where(u_fd > 0.0, d_pos, d_neg), vm.d_min)

    def _level(self, p_a0: float, h: float, f_p: list, u_fd: list, xd: list, xa: list, xb: list,
               n_keep: int) -> list:
        """Chamber-A pressure along the cycle from the level equation.

        ``ṗ_a = (Q_a(u, p_a, p_b) - A_a ẋ) / C_a`` with p_b = (A_a p_a - f_p)/A_b
        (the force is the one required), the command u = u_fd / D±(p_a, p_b)
        of the feed-forward inverse, Q_a the orifice law 5.136
        (sign-preserving) and C_a = V_a/β.  The inputs are given at the
        midpoints of steps of ``h`` seconds; each step is an exponential
        Euler step (exact for the linearised equation, stable however stiff).
        Returns p_a at the start of each of the last ``n_keep`` steps.
        """
        vm = self._valve
        p_s, p_r = self.hydraulics_params.supply.supply_pressure_pa, vm.p_r
        a_a, a_b, beta = vm.area_a, vm.area_b, vm.beta
        cp1, cn1, cp2, cn2, d_min = vm.c_p1, vm.c_n1, vm.c_p2, vm.c_n2, vm.d_min
        sqrt, exp = math.sqrt, math.exp
        ratio = a_a / a_b
        eps = 1e3  # Pa, finite-difference step of the Jacobian where the analytic one does not apply
        lo = self.hydraulics_params.fluid.cavitation_pressure_pa
        hi = self.hydraulics_params.supply.relief_pressure_pa
        n = len(f_p)
        p = p_a0
        out = [0.0] * n
        for k in range(n):
            out[k] = p
            ufd, la, lb = u_fd[k], xa[k], xb[k]
            pb = (a_a * p - f_p[k]) / a_b
            scale = beta / (a_a * la)
            if ufd > 0.0:
                ca, cb, dpa, dpb = cp1, cn2, p_s - p, pb - p_r
            else:
                ca, cb, dpa, dpb = cn1, cp2, p - p_r, p_s - pb
            if dpa > 0.0 and dpb > 0.0 and p < p_s and p > p_r and pb < p_s and pb > p_r:
                # inside [p_r, p_s]: no guard is active
                sa, sb = sqrt(dpa), sqrt(dpb)
                d = ca * sa / la + cb * sb / lb
                if d > d_min:
                    q = ca * ufd * sa / d
                    dq = -abs(ufd) * ca * cb * (dpb + ratio * dpa) / (2.0 * d * d * lb * sa * sb)
                    z = dq * scale * h
                    phi = (exp(z) - 1.0) / z if z < -1e-8 else 1.0
                    p = p + h * phi * (q - a_a * xd[k]) * scale
                    continue
            rates = [0.0, 0.0]
            for j in (0, 1):
                pa = p + eps * j
                pbj = pb + ratio * eps * j
                qa = p_r if pa < p_r else (p_s if pa > p_s else pa)
                qb = p_r if pbj < p_r else (p_s if pbj > p_s else pbj)
                if ufd > 0.0:
                    d = cp1 * sqrt(p_s - qa) / la + cn2 * sqrt(qb - p_r) / lb
                    dp = p_s - pa
                else:
                    d = cn1 * sqrt(qa - p_r) / la + cp2 * sqrt(p_s - qb) / lb
                    dp = pa - p_r
                u = ufd / (d if d > d_min else d_min)
                rates[j] = ca * u * (sqrt(dp) if dp >= 0.0 else -sqrt(-dp))
            z = (rates[1] - rates[0]) / eps * scale * h
            z = z if z < 30.0 else 30.0  # a locally unstable (infeasible) level: bounded by the clamp
            phi = (exp(z) - 1.0) / z if abs(z) > 1e-8 else 1.0 + 0.5 * z
            p = p + h * phi * (rates[0] - a_a * xd[k]) * scale
            # the plant's limits (cavitation floor, relief) keep an infeasible level bounded
            p = lo if p < lo else (hi if p > hi else p)
        return out[n - n_keep:]

    def _cycle(self, theta0: float, amp: float, f: float, torque_ph: complex) -> SineCycle:
        n = self.samples_per_cycle
        w = 2.0 * math.pi * f
        vm = self._valve
        x_lo = float(self._chain.lever(np.array([theta0 - amp]))[0][0])
        x_hi = float(self._chain.lever(np.array([theta0 + amp]))[0][0])
        # mean |ẋ| over the cycle: x sweeps x_lo..x_hi twice per period
        mean_speed = 2.0 * (x_hi - x_lo) * f
        # The samples k/n of the period and, for the level equation, the midpoints of
        # _SUBSTEPS sub-steps per sample: a grid of 2 _SUBSTEPS n phases, the samples at
        # multiples of 2 _SUBSTEPS, the midpoints at the odd entries.  Each phase is
        # evaluated at ωt - δ, ωt, ωt + δ for ḟ_p.
        sub = _SUBSTEPS
        m = 2 * sub * n
        phase = 2.0 * np.pi * np.arange(m) / m
        dphi = 1e-6 * 2.0 * math.pi
        ph3 = np.concatenate([phase - dphi, phase, phase + dphi])
        th, thd, thdd, x, xd, k, tau_c, tau_b, f_c, f_f = self._forces(
            theta0, amp, w, ph3, torque_ph, x_lo, x_hi, mean_speed)
        f_p3 = f_c + f_f
        f_dot = (f_p3[2 * m:] - f_p3[:m]) * (w / (2.0 * dphi))
        c = slice(m, 2 * m)
        th, thd, thdd, x, xd, k, tau_c, tau_b, f_c, f_f = (a[c] for a in (
            th, thd, thdd, x, xd, k, tau_c, tau_b, f_c, f_f))
        f_p = f_p3[c]
        u_fd, xa, xb = self._command_fd(f_dot, x, xd)
        s = slice(0, m, 2 * sub)  # the samples
        if self.compressibility:
            # Start at θ = θ0 (top speed, where the level sits on the steady balance
            # after a half stroke of travel), run 1¼ periods, keep the last one.
            mid = np.r_[np.tile(np.arange(1, m, 2), _LEVEL_PERIODS), 1:m // 4:2]
            p_a0 = float(self._steady_level(f_p[0:1], u_fd[0:1] >= 0.0)[0])
            levels = self._level(p_a0, 1.0 / (sub * n * f), f_p[mid].tolist(), u_fd[mid].tolist(),
                                 xd[mid].tolist(), xa[mid].tolist(), xb[mid].tolist(), n_keep=sub * n)
            keep = np.roll(np.array(levels), n * sub // 4)  # re-index to start at phase 0
            p_a = keep[::sub]
        else:
            p_a = self._steady_level(f_p[s], u_fd[s] >= 0.0)
        p_b = (vm.area_a * p_a - f_p[s]) / vm.area_b
        u = u_fd[s] / self._gains(p_a, p_b, xa[s], xb[s], u_fd[s])
        arrays = (phase[s] / w, th[s], thd[s], thdd[s], x[s], xd[s], k[s], tau_c[s],
                  tau_b[s], f_c[s], f_f[s], f_p[s], f_dot[s], p_a, p_b, u)
        out = []
        for a in arrays:
            a = np.array(a, dtype=float)
            a.flags.writeable = False
            out.append(a)
        return SineCycle(*out)

    def cycle(self, theta0_rad: float, amplitude_rad: float, frequency_hz: float) -> SineCycle:
        """One period of the required motion, forces, pressures and command.

        Parameters
        ----------
        theta0_rad : float
            Centre angle θ0 (rad).
        amplitude_rad : float
            Amplitude A (rad), >= 0.
        frequency_hz : float
            f (Hz), > 0.

        Returns
        -------
        SineCycle
            Arrays of shape (``samples_per_cycle``,).

        Raises
        ------
        ValueError
            If an argument is not finite, A < 0, f <= 0, or θ0 ± A leaves the
            range where the closed chain is defined.
        """
        th0, f = self._check(theta0_rad, frequency_hz)
        amp = self._check_amplitude(th0, amplitude_rad)
        torque_ph, _, _ = self._beam_phasors(th0, 2.0 * math.pi * f)
        return self._cycle(th0, amp, f, torque_ph)

    def _utilisation(self, cyc: SineCycle, theta0: float, amp: float) -> tuple[float, float, float, float]:
        hp = self.hydraulics_params
        if self.pressure_limits == "plant":
            p_s, p_r = hp.supply.relief_pressure_pa, hp.fluid.cavitation_pressure_pa
        else:
            p_s, p_r = hp.supply.supply_pressure_pa, hp.supply.return_pressure_pa
        r_u = float(np.max(np.abs(cyc.command_v))) / (self.margin * hp.valve.command_limit_v)
        scale = 2.0 / (p_s - p_r)
        r_p = float(max(np.max(np.abs((cyc.p_a_pa - p_r) * scale - 1.0)),
                        np.max(np.abs((cyc.p_b_pa - p_r) * scale - 1.0))))
        if self.pressure_limits == "plant" and r_p >= 1.0:
            # the level equation holds a chamber at the floor or the relief (where the plant refills or
            # spills): touching the limit is already a violation
            r_p = 1.0 + 1e-9
        room = self._stroke_room(theta0)
        if room < 0.0:
            r_x = math.inf
        elif room == 0.0:
            r_x = 0.0 if amp == 0.0 else math.inf
        else:
            r_x = amp / room
        return max(r_u, r_p, r_x), r_u, r_p, r_x

    def required_command(self, theta0_rad: float, amplitude_rad: float, frequency_hz: float) -> SineRequirement:
        """What the sine θ0 + A sin(2π f t) asks of the actuator.

        Parameters
        ----------
        theta0_rad : float
            Centre angle θ0 (rad).
        amplitude_rad : float
            Amplitude A (rad), >= 0.
        frequency_hz : float
            f (Hz), > 0.

        Returns
        -------
        SineRequirement
            Peak command (V), pressure, force and stroke ranges, the
            utilisations and the verdict.

        Raises
        ------
        ValueError
            As :meth:`cycle`.
        """
        th0, f = self._check(theta0_rad, frequency_hz)
        amp = self._check_amplitude(th0, amplitude_rad)
        w = 2.0 * math.pi * f
        torque_ph, eta1, dev = self._beam_phasors(th0, w)
        cyc = self._cycle(th0, amp, f, torque_ph)
        util, r_u, r_p, r_x = self._utilisation(cyc, th0, amp)
        limiting = ("command", "pressure", "stroke")[int(np.argmax([r_u, r_p, r_x]))]
        u = cyc.command_v
        return SineRequirement(
            theta0_rad=th0,
            amplitude_rad=amp,
            frequency_hz=f,
            max_abs_command_v=float(np.max(np.abs(u))),
            min_command_v=float(np.min(u)),
            max_command_v=float(np.max(u)),
            min_p_a_pa=float(np.min(cyc.p_a_pa)),
            max_p_a_pa=float(np.max(cyc.p_a_pa)),
            min_p_b_pa=float(np.min(cyc.p_b_pa)),
            max_p_b_pa=float(np.max(cyc.p_b_pa)),
            min_piston_force_n=float(np.min(cyc.piston_force_n)),
            max_piston_force_n=float(np.max(cyc.piston_force_n)),
            min_x_m=float(np.min(cyc.x_m)),
            max_x_m=float(np.max(cyc.x_m)),
            max_speed_m_s=float(np.max(np.abs(cyc.xdot_m_s))),
            command_utilisation=r_u,
            pressure_utilisation=r_p,
            stroke_utilisation=r_x,
            utilisation=util,
            feasible=bool(util <= 1.0),
            limiting=limiting,
            mode1_tip_amplitude_m=abs(eta1 * self._tip_shape[0]) * amp,
            active_damping_deviation_rad=abs(dev) * amp,
        )

    def is_feasible(self, theta0_rad: float, amplitude_rad: float, frequency_hz: float) -> bool:
        """``required_command(...).feasible``."""
        return self.required_command(theta0_rad, amplitude_rad, frequency_hz).feasible

    def max_amplitude_rad(self, theta0_rad: float, frequency_hz: float, *, atol_rad: float = 1e-5) -> float:
        """Largest feasible amplitude A (rad) of θ0 + A sin(2π f t).

        Bisection of the utilisation U(A) (≤ 1 iff feasible) between A = 0
        and the room to the nearer stroke end, until the bracket is narrower
        than ``atol_rad``: 2 + ceil(log2(room/atol)) evaluations of one cycle
        (timing: docs/boom.md (studies/feasibility.py, "Cost of max_amplitude_rad")).

        Parameters
        ----------
        theta0_rad : float
            Centre angle θ0 (rad).
        frequency_hz : float
            f (Hz), > 0.
        atol_rad : float, optional
            Bracket width at which the search stops (rad), > 0; default 1e-5
            rad (0.0006°).

        Returns
        -------
        float
            The feasible end of the final bracket (so ``required_command``
            at the returned amplitude is feasible, and at the other end of
            the bracket, less than ``atol_rad`` above, it is not); 0.0 if θ0
            is outside the stroke or holding still at θ0 is not feasible; the
            room to the nearer stroke end if the sine that reaches it is
            feasible.  Deterministic: a fixed sequence of evaluations for
            given arguments.  The command, the speed and the force swing grow
            with A (tested), so every clearly smaller amplitude is feasible
            as well; within a few hundredths of a degree of the limit, where
            a chamber nears p_s or p_r, the verdict can flip back and forth
            (docs/boom.md (studies/feasibility.py, "The model", item 7)).

        Raises
        ------
        ValueError
            If an argument is not finite, f <= 0 or atol_rad <= 0.
        """
        return self.max_amplitude(theta0_rad, frequency_hz, atol_rad=atol_rad).amplitude_rad

    def max_amplitude(self, theta0_rad: float, frequency_hz: float, *, atol_rad: float = 1e-5) -> "AmplitudeLimit":
        """:meth:`max_amplitude_rad` with the constraint that binds there.

        Returns
        -------
        AmplitudeLimit
            The amplitude, the constraint that is violated just above it and
            the :class:`SineRequirement` at it.

        Raises
        ------
        ValueError
            As :meth:`max_amplitude_rad`.
        """
        th0, f = self._check(theta0_rad, frequency_hz)
        tol = _real("atol_rad", atol_rad, positive=True)
        room = self._stroke_room(th0)
        if not room >= 0.0:
            return AmplitudeLimit(0.0, "stroke", None)
        torque_ph, _, _ = self._beam_phasors(th0, 2.0 * math.pi * f)

        def utilisation(amp: float) -> tuple[float, float, float, float]:
            return self._utilisation(self._cycle(th0, amp, f, torque_ph), th0, amp)

        def binding(u: tuple[float, float, float, float]) -> str:
            return ("command", "pressure", "stroke")[int(np.argmax(u[1:]))]

        u0 = utilisation(0.0)
        if u0[0] > 1.0:
            return AmplitudeLimit(0.0, binding(u0), self.required_command(th0, 0.0, f))
        if utilisation(room)[0] <= 1.0:
            return AmplitudeLimit(room, "stroke", self.required_command(th0, room, f))
        lo, hi = 0.0, room
        u_hi = None
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            u_mid = utilisation(mid)
            if u_mid[0] <= 1.0:
                lo = mid
            else:
                hi, u_hi = mid, u_mid
        limiting = binding(u_hi) if u_hi is not None else binding(utilisation(hi))
        return AmplitudeLimit(lo, limiting, self.required_command(th0, lo, f))
