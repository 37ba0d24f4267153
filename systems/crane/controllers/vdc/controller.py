"""Force-sensorless contact force/motion VDC of the two-cylinder crane (seed 001), one sample at a time.

Per control period (3 ms, seed 001 Sec. VI-A), from the encoders and the
pressure transmitters only (:class:`systems.crane.measurements.CraneMeasurements`):

1. Joint rates: an α-β tracking filter on each encoder (bandwidth
   ``velocity_filter_hz``); strokes and piston rates from the triangles
   (eq. 45, 48).
2. Contact-force estimate, eq. 15: ``f_ee = J_x^{-T} (f_c − G(x_c))`` with
   f_c the pressure force A_a p_a − A_b p_b of each cylinder (eq. 78; the
   friction is not removed unless ``estimate_friction=True``, as the paper
   says) and G(x_c) by the backward gravity recursion: every rigid body's
   net force is its gravity term only (A F* = G_A), propagated from {G} to the
   base through eq. 32 (δ_f = 0), 104-112 (:func:`systems.crane.controllers.vdc.chain.backward`).
   ψ, φ = its X and Y components in {C} (eq. 24-25).
3. Hybrid required velocity at {G}, eq. 33-36: χ̇_r = χ̇_d + λ_χ (χ_d − χ)
   along X; along Y the force error of the filtered forces, a_f (φ̃_d − φ̃)
   (constrained motion, δ_f = 1), or ẏ_d + λ_χ (y_d − y) (free space, δ_f = 0).
4. Required piston and joint rates, eq. 87-90: q̇_r = J_q^{-1} v_r (planar
   2-DOF: the angular part of ^G V_r is the one the joints give), then every
   frame's required velocity (eq. 91-97) by the same kinematics as the
   measured ones (:meth:`systems.crane.controllers.vdc.chain.Configuration.velocities`).
5. Required net force of every rigid body, eq. 29 / 101:
   ``F*_r = Y_A θ̂_A + K_A (V_r − V)`` with the planar regressor
   (:func:`vdc.planar.regressor`) and d/dt V_r by a filtered difference.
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

import math
from dataclasses import dataclass, field, replace

from systems.crane.params import CraneParams, combine
from vdc.rigid import RigidBodyParams
from vdc import planar as pl
from vdc.adaptation import AdaptedParameter, ProjectionAdapter
from systems.crane.controllers.vdc.chain import BODIES, BODY_FRAMES, Configuration, backward, vpfs
from vdc.subsystems.cylinder import CylinderGains, CylinderLaw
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
        oscillate at the sample rate; measured: docs/crane.md (controllers/vdc/controller.py,
        "Force-filter gain c_f")).
    velocity_filter_hz : float
        Bandwidth of the encoders' α-β rate filter (Hz), 20.
    accel_filter_s : float
        Time constant of the filtered d/dt V_r (s), 0.01.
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
        (measured: docs/crane.md (controllers/vdc/controller.py, "psi_mode")).  With a real force
        sensor ψ would carry no actuator
        force and the raw form would be fine.
    """

    k_a: float = 500.0
    lambda_chi: float = 5.0
    a_f: float = 2.4e-4
    c_f_per_s: float = 10.0
    cylinder: CylinderGains = field(default_factory=CylinderGains)
    velocity_filter_hz: float = 20.0
    accel_filter_s: float = 0.01
    rho_mass: float = 20.0
    rho_moment: float = 20.0
    rho_inertia: float = 20.0
    rho_psi: float = 1e-4
    mass_bounds: tuple[float, float] = (0.7, 1.3)
    adapt_rigid: bool = True
    adapt_cylinders: bool = True
    estimate_friction: bool = False
    estimate_model: str = "nominal"
    compute_vpf: bool = True
    psi_mode: str = "filtered"

    def __post_init__(self) -> None:
        for name in ("k_a", "lambda_chi", "a_f", "c_f_per_s", "velocity_filter_hz", "accel_filter_s"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if self.psi_mode not in ("filtered", "raw", "off"):
            raise ValueError(f"psi_mode must be 'filtered', 'raw' or 'off', got {self.psi_mode!r}")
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


class _AlphaBeta:
    """α-β tracking filter: position and rate from a quantised encoder."""

    def __init__(self, bandwidth_hz: float, dt: float) -> None:
        w = 2.0 * math.pi * bandwidth_hz * dt
        self.alpha = min(1.0, 2.0 * w)
        self.beta = w * w
        self.dt = dt
        self.x = 0.0
        self.v = 0.0

    def reset(self, x: float) -> None:
        self.x, self.v = x, 0.0

    def step(self, z: float) -> tuple[float, float]:
        xp = self.x + self.dt * self.v
        r = z - xp
        self.x = xp + self.alpha * r
        self.v = self.v + self.beta / self.dt * r
        return self.x, self.v


RECORD_KEYS = (
    "f_ref", "f_est", "f_est_x", "f_ref_filtered", "f_est_filtered", "x_ref", "y_ref", "x_meas", "y_meas",
    "chi_ref", "chi", "xdot_r1", "xdot_r2", "xdot1", "xdot2", "f_cr1", "f_cr2", "f_pr1", "f_pr2", "f_p1", "f_p2",
    "f_g1", "f_g2", "psi_hat", "theta_s", "delta_f", "payload_mass_est", "constraint_residual",
)


class CraneVDCController:
    """:class:`scenarios.protocols.Controller` of the crane (seed 001's VDC).

    Parameters
    ----------
    params : systems.crane.params.CraneParams
        The controller's nominal model (geometry, bodies, hydraulics).
    task : systems.crane.controllers.vdc.reference.CraneTask
    gains : CraneVDCGains, optional
    sample_time_s : float
    """

    def __init__(self, params: CraneParams, task: CraneTask, gains: CraneVDCGains | None = None, *,
                 sample_time_s: float) -> None:
        self.params = params
        self.task = task
        self.gains = CraneVDCGains() if gains is None else gains
        self.sample_time_s = float(sample_time_s)
        dt = self.sample_time_s
        g = self.gains
        self.kin = CraneKinematics(params.geometry)
        b = params.bodies
        geo = params.geometry
        self.nominal_bodies = {
            "object2": combine(b.jib, b.payload), "barrel2": b.barrel2, "rod2": b.rod2,
            "object1": b.boom, "barrel1": b.barrel1, "rod1": b.rod1,
        }
        lengths = {"object2": geo.jib_length_m, "barrel2": 0.7, "rod2": 0.7, "object1": geo.boom_length_m,
                   "barrel1": 0.7, "rod1": 0.7}
        self.rigid = {name: ProjectionAdapter(rigid_parameters(name, body, g, lengths[name]), sample_time_s=dt,
                                              enabled=g.adapt_rigid)
                      for name, body in self.nominal_bodies.items()}
        self.nominal_theta = {name: pl.theta_vector(body) for name, body in self.nominal_bodies.items()}
        self.psi = ProjectionAdapter((AdaptedParameter("theta_s", "-", 1.0, 0.0, 2.0, g.rho_psi,
                                                       "ψ = Y_s θ_s with θ_s = 1 (eq. 27)", "object 2"),),
                                     sample_time_s=dt, enabled=g.adapt_rigid)
        self.cylinders = tuple(CylinderLaw(params.hydraulics, g.cylinder, sample_time_s=dt, name=str(k),
                                           adapt=g.adapt_cylinders) for k in (1, 2))
        self.filters = (_AlphaBeta(g.velocity_filter_hz, dt), _AlphaBeta(g.velocity_filter_hz, dt))
        self._record: dict[str, float] = {}
        self._start = (0.0, 0.0)
        self._vr_prev: dict | None = None
        self._v_prev: dict | None = None
        self._dvr: dict = {}
        self._dv: dict = {}
        self._phi_d_f = 0.0
        self._phi_f = 0.0
        self._psi_f = 0.0
        self.last_passes: tuple | None = None

    # ------------------------------------------------------------------ protocol
    @property
    def record(self) -> dict[str, float]:
        return self._record

    def reset(self, meas: CraneMeasurements) -> None:
        for f, q in zip(self.filters, (meas.q1_rad, meas.q2_rad)):
            f.reset(q)
        self._start = self.kin.foot(meas.q1_rad, meas.q2_rad)
        for a in self.rigid.values():
            a.reset()
        self.psi.reset()
        for c in self.cylinders:
            c.reset()
        self._vr_prev = self._v_prev = None
        self._dvr, self._dv = {}, {}
        cfg = Configuration.at(self.kin, meas.q1_rad, meas.q2_rad)
        fee = self._estimate(cfg, meas, (meas.q1_rad, meas.q2_rad))
        self._phi_f = fee[1]
        self._psi_f = fee[0]
        self._phi_d_f = self.task.at(0.0)[1]

    # ------------------------------------------------------------------ pieces
    def _gravity_forces(self, cfg: Configuration, thetas: dict) -> tuple[float, float]:
        """G(x_c) of eq. 15: the piston forces that hold the crane still, by the backward gravity recursion."""
        net = {}
        zero = (0.0, 0.0, 0.0)
        for name in BODIES:
            fr = cfg.frames[BODY_FRAMES[name]]
            ga = pl.gravity_in_frame(fr.phi)
            net[name] = pl.regressor_product(zero, 0.0, zero, ga, thetas[name])  # A F* = G_A
        return backward(cfg, net, zero, 0.0)["f_c"]

    def _pressure_forces(self, meas: CraneMeasurements) -> tuple[float, float]:
        cyl = self.params.hydraulics.cylinder
        return tuple(cyl.piston_area_a_m2 * pa - cyl.piston_area_b_m2 * pb
                     for pa, pb in zip(meas.p_a_pa, meas.p_b_pa))

    def _estimate(self, cfg: Configuration, meas: CraneMeasurements, q: tuple[float, float]) -> tuple[float, float]:
        """Eq. 15: (ψ, φ) = J_x^{-T} (f_c − G(x_c)) in {C} (N)."""
        thetas = self.nominal_theta if self.gains.estimate_model == "nominal" else \
            {n: a.values for n, a in self.rigid.items()}
        g1, g2 = self._gravity_forces(cfg, thetas)
        f1, f2 = self._pressure_forces(meas)
        if self.gains.estimate_friction:
            f1 -= self.cylinders[0].last.get("f_fric_sliding", 0.0)
            f2 -= self.cylinders[1].last.get("f_fric_sliding", 0.0)
        self._g = (g1, g2)
        (a, b), (c, d) = self.kin.jacobian_x(q[0], q[1])
        # J_x^T fee = f − G  →  fee = J_x^{-T} (f − G); J_x^T = [[a, c], [b, d]].
        r1, r2 = f1 - g1, f2 - g2
        det = a * d - b * c
        return ((d * r1 - c * r2) / det, (-b * r1 + a * r2) / det)

    def _derivative(self, store: dict, prev: dict | None, now: dict, key: str) -> tuple:
        """Filtered backward difference of a planar vector (d/dt ^A V_r, eq. 29/101)."""
        if prev is None:
            store[key] = (0.0, 0.0, 0.0)
            return store[key]
        dt = self.sample_time_s
        a = dt / (self.gains.accel_filter_s + dt)
        old = store.get(key, (0.0, 0.0, 0.0))
        raw = tuple((n - p) / dt for n, p in zip(now[key], prev[key]))
        store[key] = tuple(o + a * (r - o) for o, r in zip(old, raw))
        return store[key]

    # ------------------------------------------------------------------ the step
    def step(self, t_s: float, meas: CraneMeasurements) -> tuple[float, float]:
        g = self.gains
        dt = self.sample_time_s
        q1, qd1 = self.filters[0].step(meas.q1_rad)
        q2, qd2 = self.filters[1].step(meas.q2_rad)
        q1, q2 = meas.q1_rad, meas.q2_rad  # positions: the encoder itself (sub-µrad); rates: the filter
        cfg = Configuration.at(self.kin, q1, q2)
        v = cfg.velocities(qd1, qd2)
        # -- eq. 15: the contact force estimate ------------------------------------------
        psi_m, phi_m = self._estimate(cfg, meas, (q1, q2))
        # -- eq. 33-36: hybrid required velocity at {G} --------------------------------
        delta_f, phi_d, chi_d, chid_d, y_d, yd_d = self.task.at(t_s)
        c = math.exp(-g.c_f_per_s * dt)
        self._phi_d_f = c * self._phi_d_f + (1.0 - c) * phi_d  # eq. 35
        self._phi_f = c * self._phi_f + (1.0 - c) * phi_m  # eq. 36
        px, py = self.kin.foot(q1, q2)
        chi = px - self._start[0]
        yy = py - self._start[1]
        (j11, j12), (j21, j22) = self.kin.jacobian_q(q1, q2)
        vx = j11 * qd1 + j12 * qd2
        chi_r_dot = chid_d + g.lambda_chi * (chi_d - chi)  # eq. 33
        if delta_f > 0.5:
            vy_r = g.a_f * (self._phi_d_f - self._phi_f)  # eq. 34
        else:
            vy_r = yd_d + g.lambda_chi * (y_d - yy)
        # -- eq. 87-90: required joint and piston rates ---------------------------------
        det = j11 * j22 - j12 * j21
        qd1_r = (j22 * chi_r_dot - j12 * vy_r) / det
        qd2_r = (-j21 * chi_r_dot + j11 * vy_r) / det
        vr = cfg.velocities(qd1_r, qd2_r)
        # -- eq. 29 / 101: required net forces ------------------------------------------------
        prev_r, prev = self._vr_prev, self._v_prev
        net_r, net_a, s_rigid = {}, {}, {}
        for name in BODIES:
            key = BODY_FRAMES[name]
            fr = cfg.frames[key]
            ga = pl.gravity_in_frame(fr.phi)
            dvr = self._derivative(self._dvr, prev_r, vr, key)
            th = self.rigid[name].values
            y = pl.regressor(dvr, v[key][2], vr[key], ga)
            err = (vr[key][0] - v[key][0], vr[key][1] - v[key][1], vr[key][2] - v[key][2])
            yth = tuple(sum(a * b for a, b in zip(row, th)) for row in y)
            net_r[name] = tuple(yth[i] + g.k_a * err[i] for i in range(3))
            s_rigid[name] = tuple(sum(y[i][j] * err[i] for i in range(3)) for j in range(6))  # eq. 30/102
            if g.compute_vpf:
                dva = self._derivative(self._dv, prev, v, key)
                net_a[name] = pl.regressor_product(dva, v[key][2], v[key], ga, th)
        self._vr_prev, self._v_prev = vr, v
        # -- eq. 37-38: required contact force; eq. 32, 104-112: backward recursion ---------
        self._psi_f = c * self._psi_f + (1.0 - c) * psi_m  # eq. 36 applied to ψ (see psi_mode)
        y_s = {"raw": psi_m, "filtered": self._psi_f, "off": 0.0}[g.psi_mode]
        psi_hat = y_s * self.psi.values[0]  # eq. 27, 38: Y_s = ψ
        contact_r = (psi_hat, phi_d, 0.0) if delta_f > 0.5 else (0.0, 0.0, 0.0)
        rec_r = backward(cfg, net_r, contact_r, delta_f)
        f_cr = rec_r["f_c"]
        # -- eq. 113-117: the cylinders -----------------------------------------------------
        xdot_r = (cfg.levers[0] * qd1_r, cfg.levers[1] * qd2_r)
        xdot = (cfg.levers[0] * qd1, cfg.levers[1] * qd2)
        u = tuple(cyl.step(f_cr=f_cr[k], x=cfg.strokes[k], xdot=xdot[k], xdot_r=xdot_r[k],
                           p_a=meas.p_a_pa[k], p_b=meas.p_b_pa[k], p_s=meas.p_s_pa[k])
                  for k, cyl in enumerate(self.cylinders))
        # -- eq. 31/103, 40: adaptation ---------------------------------------------------------
        for name in BODIES:
            self.rigid[name].update(s_rigid[name])
        self.psi.update((psi_m * (chi_r_dot - vx),))  # eq. 39
        # -- record -------------------------------------------------------------------------------
        rec = {
            "f_ref": phi_d, "f_est": phi_m, "f_est_x": psi_m, "f_ref_filtered": self._phi_d_f,
            "f_est_filtered": self._phi_f, "x_ref": self._start[0] + chi_d,
            "y_ref": self._start[1] + (y_d if delta_f < 0.5 else 0.0), "x_meas": px, "y_meas": py,
            "chi_ref": chi_d, "chi": chi, "xdot_r1": xdot_r[0], "xdot_r2": xdot_r[1], "xdot1": xdot[0],
            "xdot2": xdot[1], "f_cr1": f_cr[0], "f_cr2": f_cr[1],
            "f_pr1": self.cylinders[0].last["f_pr"], "f_pr2": self.cylinders[1].last["f_pr"],
            "f_p1": self.cylinders[0].last["f_p"], "f_p2": self.cylinders[1].last["f_p"],
            "f_g1": self._g[0], "f_g2": self._g[1], "psi_hat": psi_hat, "theta_s": self.psi.values[0],
            "delta_f": delta_f, "payload_mass_est": self.rigid["object2"].values[0],
            "constraint_residual": max(abs(r) for ch in ("chain1", "chain2") for r in rec_r[ch]["residual"]),
        }
        if g.compute_vpf:
            contact_a = (psi_m, phi_m, 0.0) if delta_f > 0.5 else (0.0, 0.0, 0.0)
            rec_a = backward(cfg, net_a, contact_a, delta_f)
            #: The sample's velocities and both passes (for :meth:`vdc.graph.Graph.power_balance`).
            self.last_passes = (vr, v, rec_r["pass"], rec_a["pass"])
            rec.update(vpfs(vr, v, rec_r, rec_a))
            # Lemma 2 / Theorem 1 bookkeeping: (V_r − V)ᵀ (F*_r − F*) per body.
            for name in BODIES:
                key = BODY_FRAMES[name]
                rec[f"vpf_net_{name}"] = pl.virtual_power_flow(vr[key], v[key], net_r[name], net_a[name])
        self._record = rec
        return u

    # ------------------------------------------------------------------ introspection
    def adapters(self) -> dict[str, ProjectionAdapter]:
        """Every adapted table by name (for the bounds checks)."""
        out = {f"rigid_{n}": a for n, a in self.rigid.items()}
        out["psi"] = self.psi
        for k, c in enumerate(self.cylinders, start=1):
            out[f"cylinder{k}"] = c.adapter
        return out
