"""Force-sensorless contact force/motion VDC of the two-cylinder crane (seed 001): the library's wiring.

The controller is :class:`vdc.assembly.GraphVDC` running :class:`CraneWiring`:
the graph of :mod:`systems.crane.controllers.vdc.chain` (two triangle closed
chains and two rigid objects), six :class:`vdc.subsystems.rigid_object.PlanarBodyLaw`
s with their parameter bounds (:func:`rigid_parameters`), two
:class:`vdc.subsystems.cylinder.CylinderLaw` s at the leaves, the gains
(:class:`CraneVDCGains`), and the hooks that name the crane's sensors.

Per control period (3 ms, seed 001 Sec. VI-A), from the encoders and the
pressure transmitters only (:class:`systems.crane.measurements.CraneMeasurements`):

1. Joint rates: an α-β tracking filter on each encoder (bandwidth
   ``velocity_filter_hz``, :class:`vdc.filters.AlphaBetaFilter`); strokes and
   piston rates from the triangles (eq. 45, 48).
2. Contact-force estimate, eq. 15: ``f_ee = J_x^{-T} (f_c − G(x_c))`` with
   f_c the pressure force A_a p_a − A_b p_b of each cylinder (eq. 78; the
   friction is not removed unless ``estimate_friction=True``, as the paper
   says) and G(x_c) by the backward gravity recursion: every rigid body's
   net force is its gravity term only (A F* = G_A), propagated from {G} to the
   base through eq. 32 (δ_f = 0), 104-112 (:func:`systems.crane.controllers.vdc.chain.backward`).
   ψ, φ = its X and Y components in {C} (eq. 24-25).
3. Hybrid required velocity at {G}, eq. 33-36: χ̇_r = χ̇_d + λ_χ (χ_d − χ)
   along X; along Y the force error of the filtered forces, a_f (φ̃_d − φ̃)
   (constrained motion, δ_f = 1), or ẏ_d + λ_χ (y_d − y) (free space, δ_f = 0)
   (:func:`vdc.subsystems.contact.planar_hybrid_velocity`).
4. Required piston and joint rates, eq. 87-90: q̇_r = J_q^{-1} v_r (planar
   2-DOF: the angular part of ^G V_r is the one the joints give), then every
   frame's required velocity (eq. 91-97) by the same kinematics as the
   measured ones (:meth:`systems.crane.controllers.vdc.chain.Configuration.velocities`).
5. Required net force of every rigid body, eq. 29 / 101:
   ``F*_r = Y_A θ̂_A + K_A (V_r − V)`` with the planar regressor
   (:func:`vdc.planar.regressor`) and d/dt V_r by a filtered difference
   (:class:`~vdc.subsystems.rigid_object.PlanarBodyLaw`).
6. Backward recursion, eq. 32 (with ^G F_r = ψ̂ N_s + φ_d N_f, eq. 37-38),
   104-112 for chain 2, object 1, then chain 1: the required piston forces
   f_cr1, f_cr2 (eq. 112).
7. Cylinder laws, eq. 113-117 (:class:`vdc.subsystems.cylinder.CylinderLaw`).
8. Adaptation: eq. 30-31 / 102-103 (rigid bodies), 39-40 (ψ), 121-126
   (cylinders), all by the projection function (:mod:`vdc.adaptation`).
9. Virtual power flows (Definition 4) at every cutting point, with the
   "actual" forces of the same recursion run on the measured motion, the
   model's net forces and the estimated contact force (``compute_vpf``).

No MuJoCo import.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from systems.crane.params import CraneParams, combine
from vdc.rigid import RigidBodyParams
from vdc import planar as pl
from vdc.adaptation import AdaptedParameter, ProjectionAdapter
from systems.crane.controllers.vdc.chain import BODIES, BODY_FRAMES, GRAPH, Configuration, CraneSample, backward, vpfs
from vdc.assembly import GraphVDC
from vdc.filters import AlphaBetaFilter, FirstOrderLag
from vdc.subsystems.contact import planar_hybrid_velocity
from vdc.subsystems.cylinder import CylinderGains, CylinderLaw
from vdc.subsystems.rigid_object import PlanarBodyLaw
from systems.crane.controllers.vdc.estimate import PistonFriction, StickHoldEstimate, StickHoldGains
from systems.crane.controllers.vdc.kinematics import CraneKinematics
from systems.crane.measurements import CraneMeasurements
from systems.crane.controllers.vdc.reference import CraneTask


@dataclass(frozen=True)
class CraneVDCGains:
    """Gains of the crane's VDC.

    Table I (seed 001): ``K_A`` = 500 I (s N/m, here all three planar rows),
    ``lambda_chi`` = 5 1/s, ``a_f`` = 2.4e-4 m/(s N), and the cylinders' k_x,
    k_f (:class:`vdc.subsystems.cylinder.CylinderGains`).  CHOSEN (not in the paper):

    Attributes
    ----------
    c_f_per_s : float
        Force-filter gain c_f of eq. 35-36 (1/s), 10 (CHOSEN: larger values make
        the loop estimate → required velocity → f_pr → pressure → estimate
        oscillate at the sample rate; measured: docs/crane.md (controllers/vdc/wiring.py,
        "Force-filter gain c_f")).
    velocity_filter_hz : float
        Bandwidth of the encoders' α-β rate filter (Hz), 20.
    accel_filter_s : float
        Time constant of the filtered d/dt V_r (s), 0.04 (CHOSEN with the cylinders'
        ``f_dot_filter_s`` = 0.04 s, both 0.01 s before: with the 0.21 m lift lever of the
        friction-faithful geometry a N·m of required boom torque is 2.5× the piston force it was,
        and the worst 0.1-s valve window above 30 Hz at f_max −8 kN was 0.113 V (seed 0); measured
        with both at 0.02 s 0.054 V, at 0.03 s 0.046 V (0.051 V for seed 3), at 0.04 s 0.020 V
        (0.040 V for seed 3); docs/crane.md "crane:seeds").
    cylinder : CylinderGains
        Table I's k_x, k_f and the chosen update gains, ``f_dot_filter_s`` 0.04 s (above).
    rho_mass, rho_moment, rho_inertia : float
        Update gains of the rigid bodies' (m, m r, m r² + I) (eq. 31, 103), 20:
        with gravity in the regressor (≈ 10 m/s²) and a 5 mm/s velocity error,
        s ≈ 0.05 and the payload's mass moves by ≈ 1 kg/s (0.2 %/s of 585 kg),
        slow next to λ_χ = 5 1/s (CHOSEN).
    rho_psi : float
        ρ_s of eq. 40, 1e-4: s_s = ψ (χ̇_r − χ̇) ≈ 2 kN × 5 mm/s = 10 W moves θ_s
        by 0.1 %/s (CHOSEN); bounds [0, 2] around θ_s = 1 (eq. 27).
    mass_bounds : (float, float)
        θ bounds as multiples of the nominal mass (and its moments), (0.7, 1.3):
        the payload is known to ±30 %; first moments get a CoM shift of ±5 %
        of the body's length on top (:func:`rigid_parameters`).
    adapt_rigid, adapt_cylinders : bool
        Run eq. 31/103 and 124-126.
    estimate_friction : bool
        Subtract the sliding part of the cylinders' friction model (Coulomb and
        viscous, weighted by 1 − 𝓛 of the previous sample) from f_c in eq. 15
        (the paper does not: "the piston friction ... comes into play").
    estimate_mode : {"stick_hold", "eq15"}
        The contact-force estimate φ (the scenarios set it from ``--option estimate``, default
        stick-hold, issue 25): eq. 15 as printed (``estimate_friction`` aside), or
        :class:`systems.crane.controllers.vdc.estimate.StickHoldEstimate` on eq. 15 minus the
        sliding friction (issue 25: held while the pistons stick, moved by the foot's
        displacement times the environment's stiffness).  ψ stays eq. 15's.
    stick_hold : StickHoldGains
        Its gains.
    estimate_model : {"nominal", "adapted"}
        Rigid-body parameters of G(x_c) in eq. 15.
    compute_vpf : bool
        Log the virtual power flows.
    psi_mode : {"filtered", "raw", "off"}
        What Y_s = ψ of eq. 27/38 is: the estimate's X component through the
        same filter as φ (eq. 36 applied to ψ, default), the raw estimate (the
        paper's letter), or 0.  With the raw estimate ψ̂ in ^G F_r (eq. 37) feeds
        the pressure force straight back into the required piston force (an
        algebraic loop of gain θ_s ≈ 1) and the crane limit-cycles in contact
        (measured: docs/crane.md (controllers/vdc/wiring.py, "psi_mode")).  With a real force
        sensor ψ would carry no actuator
        force and the raw form would be fine.
    stick_direction : {"plateau", "force", "motion"}
        Which force's sign picks the presliding (stick) column of the friction regressor Y_f in eq. 113
        (the k_fp / k_fn terms, weighted by 𝓛, ≈ 1 for a stuck piston): "force": F_d = f_cr (eq. 112),
        the paper's and its ref. [16]'s choice; "motion": F_d = K ẋ_r (the direction the piston is
        required to move); "plateau" (default, issue 25): K ẋ_r while in contact at a constant φ_d
        (the constrained-motion travel), f_cr otherwise.  Why: both pistons hold the crane's weight, so
        f_cr > 0 always and with "force" a stuck piston is always compensated toward lifting.  When the
        travel stops (t ≈ 7 s) the force loop asks the jib to retract (ẋ_r < 0) while that +k_f term
        drives it out: the foot rises and the true force fell ~190 N short of φ_d.  In the force ramps
        the lifting bias is what unloads the foot by the end of the up ramp: "motion" everywhere left
        −65 N at 9 s (seed 0, −2 kN; ``test_stick_direction_plateau_is_what_brings_the_true_force_under_the_paper``).
        CHOSEN, a departure from eq. 113 as printed.
    stick_gain_n_s_per_m : float
        K (N s/m), 2e3 (CHOSEN): φ(K ẋ_r) = K ẋ_r / (1 + δ K |ẋ_r|) with δ = 1/N is 0.67 at 1 mm/s, so
        the term turns smoothly through ẋ_r = 0.  Measured with ``python -m systems.crane.studies.table2
        --seeds 0 --estimate stick_hold --set stick_gain_n_s_per_m=K`` (true / estimate constrained-motion
        maximum at f_max −2 kN, true at −8 kN): K = 1e6 (a sign) 167 / 181 N (the estimate above the
        paper's 178) and 245 N, worst valve window 0.042 V; 1e4: 167 / 174 and 228 N; 2e3: 167 / 174 and
        203 N, 0.023 V.
    adapt_rigid_in_contact : bool
        True (default): eq. 31/103 run in contact as in free space; False: the rigid-body estimates are
        held while δ_f = 1 (``--option calibrate_s``: in contact the payload's weight and the contact force
        act along the same Y and no velocity error tells them apart; ψ, eq. 40, keeps adapting).
    """

    k_a: float = 500.0
    lambda_chi: float = 5.0
    a_f: float = 2.4e-4
    c_f_per_s: float = 10.0
    cylinder: CylinderGains = field(default_factory=lambda: CylinderGains(f_dot_filter_s=0.04))
    velocity_filter_hz: float = 20.0
    accel_filter_s: float = 0.04
    rho_mass: float = 20.0
    rho_moment: float = 20.0
    rho_inertia: float = 20.0
    rho_psi: float = 1e-4
    mass_bounds: tuple[float, float] = (0.7, 1.3)
    adapt_rigid: bool = True
    adapt_cylinders: bool = True
    estimate_friction: bool = False
    estimate_mode: str = "stick_hold"
    stick_hold: StickHoldGains = field(default_factory=StickHoldGains)
    estimate_model: str = "nominal"
    compute_vpf: bool = True
    psi_mode: str = "filtered"
    stick_direction: str = "plateau"
    stick_gain_n_s_per_m: float = 2e3
    adapt_rigid_in_contact: bool = True

    def __post_init__(self) -> None:
        for name in ("k_a", "lambda_chi", "a_f", "c_f_per_s", "velocity_filter_hz", "accel_filter_s"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if self.psi_mode not in ("filtered", "raw", "off"):
            raise ValueError(f"psi_mode must be 'filtered', 'raw' or 'off', got {self.psi_mode!r}")
        if self.stick_direction not in ("plateau", "force", "motion"):
            raise ValueError(f"stick_direction must be 'plateau', 'force' or 'motion', got {self.stick_direction!r}")
        v = self.stick_gain_n_s_per_m
        if isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
            raise ValueError(f"stick_gain_n_s_per_m must be a finite number > 0, got {v!r}")
        if self.estimate_mode not in ("eq15", "stick_hold"):
            raise ValueError(f"estimate_mode must be 'eq15' or 'stick_hold', got {self.estimate_mode!r}")
        if self.estimate_model not in ("nominal", "adapted"):
            raise ValueError(f"estimate_model must be 'nominal' or 'adapted', got {self.estimate_model!r}")
        lo, hi = self.mass_bounds
        if not 0.0 < lo <= 1.0 <= hi:
            raise ValueError(f"mass_bounds must satisfy 0 < lo <= 1 <= hi, got {self.mass_bounds!r}")


def rigid_parameters(name: str, body: RigidBodyParams, gains: CraneVDCGains, length_m: float) -> tuple:
    """The planar θ_A (6) of one body with bounds (eq. 31, 103): mass ×[lo, hi], moments scaled alike."""
    th = pl.theta_vector(body)
    lo, hi = gains.mass_bounds
    labels = (("m", "kg", gains.rho_mass), ("m_rx", "kg m", gains.rho_moment), ("m_ry", "kg m", gains.rho_moment),
              ("m_rx2", "kg m2", gains.rho_inertia), ("m_ry2", "kg m2", gains.rho_inertia),
              ("izz", "kg m2", gains.rho_inertia))
    out = []
    m = body.mass_kg
    for (lab, unit, rho), v in zip(labels, th):
        if lab == "m":
            a, b = lo * v, hi * v
        elif lab in ("m_rx", "m_ry"):
            slack = 0.05 * m * length_m  # a CoM shift of 5 % of the body's length either way
            a, b = min(lo * v, hi * v) - slack, max(lo * v, hi * v) + slack
        else:
            a, b = lo * v, hi * v + 0.01 * m * length_m**2
        out.append(AdaptedParameter(f"{name}_{lab}", unit, v, a, b, rho,
                                    f"mass ×[{lo}, {hi}], CoM ±5 % of {length_m} m", name))
    return tuple(out)


RECORD_KEYS = (
    "chi_dot_ref", "f_ref", "f_est", "f_est_x", "f_ref_filtered", "f_est_filtered", "x_ref", "y_ref", "x_meas", "y_meas",
    "chi_ref", "chi", "xdot_r1", "xdot_r2", "xdot1", "xdot2", "f_cr1", "f_cr2", "f_pr1", "f_pr2", "f_p1", "f_p2",
    "f_g1", "f_g2", "psi_hat", "theta_s", "delta_f", "payload_mass_est", "constraint_residual",
)


@dataclass
class _State:
    """One sample's motion and forces (the per-sample state of :class:`vdc.assembly.Wiring`)."""

    cfg: Configuration
    meas: CraneMeasurements
    q: tuple[float, float]
    qd: tuple[float, float]
    v: dict
    angles: dict
    psi_m: float = 0.0
    phi_m: float = 0.0
    v_r: dict | None = None
    qd_r: tuple[float, float] = (0.0, 0.0)
    contact_r: dict | None = None
    contact_a: dict | None = None
    delta_f: float = 0.0
    task: tuple = ()
    chi: float = 0.0
    foot: tuple[float, float] = (0.0, 0.0)
    vx: float = 0.0
    chi_r_dot: float = 0.0
    psi_hat: float = 0.0
    xdot_r: tuple[float, float] = (0.0, 0.0)
    xdot: tuple[float, float] = (0.0, 0.0)


class CraneWiring:
    """The crane's decomposition (:data:`systems.crane.controllers.vdc.chain.GRAPH`) wired to its sensors and
    cylinders (:class:`vdc.assembly.Wiring`; the steps are the module docstring's).

    Parameters
    ----------
    params : systems.crane.params.CraneParams
        The controller's nominal model (geometry, bodies, hydraulics).
    task : systems.crane.controllers.vdc.reference.CraneTask
    gains : CraneVDCGains
    sample_time_s : float
    """

    graph = GRAPH

    def __init__(self, params: CraneParams, task: CraneTask, gains: CraneVDCGains, *, sample_time_s: float) -> None:
        self.params, self.task, self.gains = params, task, gains
        self.compute_vpf = gains.compute_vpf
        dt = self.sample_time_s = float(sample_time_s)
        g = gains
        self.kin = CraneKinematics(params.geometry)
        b, geo = params.bodies, params.geometry
        nominal = {"object2": combine(b.jib, b.payload), "barrel2": b.barrel2, "rod2": b.rod2,
                   "object1": b.boom, "barrel1": b.barrel1, "rod1": b.rod1}
        lengths = {"object2": geo.jib_length_m, "barrel2": 0.7, "rod2": 0.7, "object1": geo.boom_length_m,
                   "barrel1": 0.7, "rod1": 0.7}
        self.bodies = tuple(
            PlanarBodyLaw(name, BODY_FRAMES[name],
                          ProjectionAdapter(rigid_parameters(name, nominal[name], g, lengths[name]), sample_time_s=dt,
                                            enabled=g.adapt_rigid),
                          k_gain=g.k_a, accel_filter_s=g.accel_filter_s, sample_time_s=dt)
            for name in BODIES)
        self.rigid = {law.name: law.adapter for law in self.bodies}
        self.nominal_theta = {name: pl.theta_vector(body) for name, body in nominal.items()}
        self.psi = ProjectionAdapter((AdaptedParameter("theta_s", "-", 1.0, 0.0, 2.0, g.rho_psi,
                                                       "ψ = Y_s θ_s with θ_s = 1 (eq. 27)", "object 2"),),
                                     sample_time_s=dt, enabled=g.adapt_rigid)
        self.cylinders = tuple(CylinderLaw(params.hydraulics, g.cylinder, sample_time_s=dt, name=str(k),
                                           adapt=g.adapt_cylinders) for k in (1, 2))
        self.encoders = (AlphaBetaFilter(g.velocity_filter_hz, dt), AlphaBetaFilter(g.velocity_filter_hz, dt))
        self.phi_d_f, self.phi_f, self.psi_f = (FirstOrderLag(g.c_f_per_s, dt) for _ in range(3))  # eq. 35-36
        self._start = (0.0, 0.0)
        self._g = (0.0, 0.0)
        sh = g.stick_hold
        if sh.use_model_law:  # the controller's model of the environment: Fig. 9's curve
            env = params.environment
            sh = dataclasses.replace(sh, env_stiffness_n_per_m=env.k1_n_per_m, env_k3_n_per_m3=env.k3_n_per_m3)
        self.stick = StickHoldEstimate(sh, sample_time_s=dt) if g.estimate_mode == "stick_hold" else None
        self.piston_friction = tuple(PistonFriction(params.hydraulics.friction) for _ in range(2))

    # ------------------------------------------------------------------ eq. 15
    def _estimate(self, cfg: Configuration, meas: CraneMeasurements, *,
                  friction: bool | tuple[float, float] | None = None) -> tuple[float, float]:
        """Eq. 15: (ψ, φ) = J_x^{-T} (f_c − G(x_c)) in {C} (N); G(x_c) by the backward pass with every body's
        net force its gravity term only (A F* = G_A).  ``friction``: subtract the sliding friction model
        (True), nothing (False), the given piston frictions (N, a pair), or as the gains say (None)."""
        nominal = self.gains.estimate_model == "nominal"
        zero = (0.0, 0.0, 0.0)
        net = {name: pl.regressor_product(zero, 0.0, zero, pl.gravity_in_frame(cfg.frames[BODY_FRAMES[name]].phi),
                                          self.nominal_theta[name] if nominal else self.rigid[name].values)
               for name in BODIES}
        g1, g2 = self._g = backward(cfg, net, zero, 0.0)["f_c"]
        cyl = self.params.hydraulics.cylinder
        f1, f2 = (cyl.piston_area_a_m2 * pa - cyl.piston_area_b_m2 * pb for pa, pb in zip(meas.p_a_pa, meas.p_b_pa))
        if isinstance(friction, tuple):
            f1 -= friction[0]
            f2 -= friction[1]
        elif self.gains.estimate_friction if friction is None else friction:
            f1 -= self.cylinders[0].last.get("f_fric_sliding", 0.0)
            f2 -= self.cylinders[1].last.get("f_fric_sliding", 0.0)
        return pl.solve2_transposed(self.kin.jacobian_x(meas.q1_rad, meas.q2_rad), (f1 - g1, f2 - g2))

    # ------------------------------------------------------------------ the wiring
    def reset(self, meas: CraneMeasurements) -> None:
        for f, q in zip(self.encoders, (meas.q1_rad, meas.q2_rad)):
            f.reset(q)
        self._start = self.kin.foot(meas.q1_rad, meas.q2_rad)
        self.psi.reset()
        for c in self.cylinders:
            c.reset()
        psi, phi = self._estimate(Configuration.at(self.kin, meas.q1_rad, meas.q2_rad), meas)
        if self.stick is not None:
            self.stick.reset(phi, self._start[1])
        for pf, x in zip(self.piston_friction, self.kin.strokes(meas.q1_rad, meas.q2_rad)):
            pf.reset(x)
        self.phi_f.reset(phi)
        self.psi_f.reset(psi)
        self.phi_d_f.reset(self.task.at(0.0)[1])
        self._phi_prev = float("nan")

    def measure(self, t_s: float, meas: CraneMeasurements) -> _State:
        """Joint rates from the α-β filters (positions: the encoder itself, sub-µrad), the frames and
        velocities, and the contact-force estimate (eq. 15)."""
        (_, qd1), (_, qd2) = self.encoders[0].step(meas.q1_rad), self.encoders[1].step(meas.q2_rad)
        q = (meas.q1_rad, meas.q2_rad)
        cfg = Configuration.at(self.kin, *q)
        state = _State(cfg, meas, q, (qd1, qd2), cfg.velocities(qd1, qd2),
                       {f: fr.phi for f, fr in cfg.frames.items()})
        state.psi_m, state.phi_m = self._estimate(cfg, meas)
        if self.stick is not None:
            lv = cfg.levers
            xdot = (lv[0] * qd1, lv[1] * qd2)
            weight = None
            if self.gains.stick_hold.trust == "presliding":
                # z, x̃ of the cylinder laws are one sample old (they advance in actuate)
                fr = tuple(pf.step(cfg.strokes[k], self.cylinders[k].z, xdot[k], self.cylinders[k].xf)
                           for k, pf in enumerate(self.piston_friction))
                _, phi_slide = self._estimate(cfg, meas, friction=fr)
                weight = float(all(pf.slipped for pf in self.piston_friction))
            else:
                _, phi_slide = self._estimate(cfg, meas, friction=True)
            state.phi_m = self.stick.step(phi_slide, self.kin.foot(*q)[1], xdot,
                                          contact=self.task.at(t_s)[0] > 0.5, weight=weight)
        return state

    def require(self, t_s: float, s: _State) -> None:
        """Eq. 33-36 (hybrid required velocity at {G}), 87-97 (required joint, piston and frame rates),
        37-38 (required contact force)."""
        g = self.gains
        s.task = delta_f, phi_d, chi_d, chid_d, y_d, yd_d = self.task.at(t_s)
        s.delta_f = delta_f
        if not g.adapt_rigid_in_contact:
            for a in self.rigid.values():  # ψ (eq. 40) is a contact estimate: it keeps adapting
                a.enabled = g.adapt_rigid and delta_f < 0.5
        self.phi_d_f.update(phi_d)
        self.phi_f.update(s.phi_m)
        s.foot = px, py = self.kin.foot(*s.q)
        s.chi = px - self._start[0]
        jq = self.kin.jacobian_q(*s.q)
        s.vx = jq[0][0] * s.qd[0] + jq[0][1] * s.qd[1]
        s.chi_r_dot, vy_r = planar_hybrid_velocity(delta_f, chi_d, chid_d, s.chi, self.phi_d_f.value,
                                                   self.phi_f.value, y_d, yd_d, py - self._start[1],
                                                   lambda_chi=g.lambda_chi, a_f=g.a_f)
        s.qd_r = pl.solve2(jq, (s.chi_r_dot, vy_r))
        s.v_r = s.cfg.velocities(*s.qd_r)
        self.psi_f.update(s.psi_m)  # eq. 36 applied to ψ (see psi_mode)
        y_s = {"raw": s.psi_m, "filtered": self.psi_f.value, "off": 0.0}[g.psi_mode]
        s.psi_hat = y_s * self.psi.values[0]  # eq. 27, 38: Y_s = ψ
        on = delta_f > 0.5
        s.contact_r = {"G": (s.psi_hat, phi_d, 0.0) if on else (0.0, 0.0, 0.0)}
        s.contact_a = {"G": (s.psi_m, s.phi_m, 0.0) if on else (0.0, 0.0, 0.0)}

    def sample(self, s: _State, net: dict) -> CraneSample:
        return CraneSample(s.cfg, net, s.delta_f)

    def actuate(self, s: _State, forces) -> tuple[float, float]:
        """Eq. 113-117: the cylinder laws on the required piston forces f_cr (eq. 112)."""
        lv, meas = s.cfg.levers, s.meas
        s.xdot_r = (lv[0] * s.qd_r[0], lv[1] * s.qd_r[1])
        s.xdot = (lv[0] * s.qd[0], lv[1] * s.qd[1])
        f_cr = (forces.extras["chain1"]["f_c"], forces.extras["chain2"]["f_c"])
        g = self.gains
        # Constant φ_d in contact: the travel (eq. 113's stick term, see CraneVDCGains.stick_direction).
        plateau = s.task[0] > 0.5 and s.task[1] == self._phi_prev
        self._phi_prev = s.task[1]
        if g.stick_direction == "motion" or (g.stick_direction == "plateau" and plateau):
            f_d = tuple(g.stick_gain_n_s_per_m * v for v in s.xdot_r)
        else:
            f_d = f_cr
        return tuple(cyl.step(f_cr=f_cr[k], x=s.cfg.strokes[k], xdot=s.xdot[k], xdot_r=s.xdot_r[k],
                              p_a=meas.p_a_pa[k], p_b=meas.p_b_pa[k], p_s=meas.p_s_pa[k], f_d=f_d[k])
                     for k, cyl in enumerate(self.cylinders))

    def adapt(self, s: _State) -> None:
        self.psi.update((s.psi_m * (s.chi_r_dot - s.vx),))  # eq. 39-40

    def record(self, s: _State, forces) -> dict[str, float]:
        delta_f, phi_d, chi_d = s.task[:3]
        ch1, ch2 = forces.extras["chain1"], forces.extras["chain2"]
        c1, c2 = self.cylinders[0].last, self.cylinders[1].last
        return {
            "f_ref": phi_d, "f_est": s.phi_m, "f_est_x": s.psi_m, "f_ref_filtered": self.phi_d_f.value,
            "f_est_filtered": self.phi_f.value, "x_ref": self._start[0] + chi_d,
            "y_ref": self._start[1] + (s.task[4] if delta_f < 0.5 else 0.0), "x_meas": s.foot[0],
            "y_meas": s.foot[1], "chi_ref": chi_d, "chi": s.chi, "xdot_r1": s.xdot_r[0], "xdot_r2": s.xdot_r[1],
            "xdot1": s.xdot[0], "xdot2": s.xdot[1], "f_cr1": ch1["f_c"], "f_cr2": ch2["f_c"],
            "f_pr1": c1["f_pr"], "f_pr2": c2["f_pr"], "f_p1": c1["f_p"], "f_p2": c2["f_p"],
            "f_g1": self._g[0], "f_g2": self._g[1], "psi_hat": s.psi_hat, "theta_s": self.psi.values[0],
            "delta_f": delta_f, "payload_mass_est": self.rigid["object2"].values[0],
            "constraint_residual": max(abs(r) for ch in (ch1, ch2) for r in ch["residual"]),
        }

    def vpfs(self, s: _State, required, actual) -> dict[str, float]:
        """Definition 4 at every cut and inside the closed chains (:func:`systems.crane.controllers.vdc.chain.vpfs`)."""
        return vpfs(s.v_r, s.v, required, actual)

    def adapters(self) -> dict[str, ProjectionAdapter]:
        out = {"psi": self.psi}
        for k, c in enumerate(self.cylinders, start=1):
            out[f"cylinder{k}"] = c.adapter
        return out


def crane_vdc(params: CraneParams, task: CraneTask, gains: CraneVDCGains | None = None, *,
              sample_time_s: float) -> GraphVDC:
    """The crane's VDC: :class:`vdc.assembly.GraphVDC` of :class:`CraneWiring`."""
    return GraphVDC(CraneWiring(params, task, CraneVDCGains() if gains is None else gains,
                                sample_time_s=sample_time_s), sample_time_s=sample_time_s)
