"""Reconstruct the missing cart-arm values by fitting seed 004's open-loop eigenvalues.

``python -m systems.cart_arm.studies.fit [--json]``

Seed 004 gives the motors, the beam and the cart mass (Table 4) but not the
pulley radius r, the gear viscous drag C_v, the structural damping or any
elbow mass; its Tables 1 and 2 give the open-loop eigenvalues of the one-arm
and the articulated machine.  This module fits the unknowns so that the
*MuJoCo model's* open-loop eigenvalues (linearised at rest, θ = 0, with the
motor law of eq. 7 and zero voltage) match the tables, by
:func:`scipy.optimize.least_squares`.

Units of the tables.  Both tables are in rad/s, although Table 2's caption
says Hz (why: the beam's clamped-free frequencies and the arm motor's real
pole K_t K_b/(R_a I_m), in full: docs/cart_arm.md (studies/fit.py, "Units of the tables")).

Unknowns (bounds) and what fixes them:

* r, the cart pulley radius (m), and the extra cart mass (kg): the cart's
  real pole (9.0656) together with the arm's first mode, which the cart's
  mobility lowers in damping and raises in frequency;
* C_v of the arm gear train (N m s/rad at the motor shaft, ≥ 0): the arm's
  real pole (the motor alone gives K_t K_b/(R_a I_m) = 33.82 1/s less the
  beam's share of the inertia);
* the Rayleigh α (1/s) of the arms (≥ 0): what the motors cannot explain
  of the flexible modes' damping; reported as ζ1, ζ2 of the bare clamped
  arm;
* the elbow mass (kg, ≥ 0) and the forearm motor's mass on the cart (kg,
  ≥ 0) from Table 2's real poles and frequencies alone (damping compared,
  not fitted), with everything else kept from Table 1 (same cart, same
  arm motor, same beam).

Held fixed because the tables do not determine them: the cart's C_v = 0
(it only enters with r as (K_t K_b/R_a + C_v)/r², a direction the fit cannot
see; seed 004 itself says the passive damping "results from the second term
in eq. 7", the back-EMF), and the stiffness-proportional β = 0 (a free fit
drives it onto its bound 0).  The numbers: docs/cart_arm.md (studies/fit.py, "Held fixed").

Stage 1 fits Table 1 (6 numbers, 4 unknowns); stage 2 fits the elbow and
forearm-motor masses to Table 2's 7 real poles and frequencies.  The wire
ratio is held at n_w = 1: eq. 16 gives the forearm motor the arm motor's B
and M̄ entries N_g K_t/R_a and I_m N_g² unchanged.

The forearm's wire drive (Table 2).  The forearm motor sits on the cart
and drives the elbow "through a wire"; :func:`drive_hypotheses` builds the
readings tested: relative θ2 (eq. 16 literally), absolute θ1 + θ2 (arm 1
rigid) and absolute φ2 = θ1 + ψ1'(L) q1 + θ2 (the parallelogram wire).
Only the drive of the forearm's true absolute angle φ2 reaches Table 2;
n_w = 1 (eq. 16) is kept.  The errors of each reading against Table 2 and
the remaining frequency and damping differences (measured): docs/cart_arm.md (studies/fit.py, "The
forearm's wire drive (Table 2)").

The linearisation is exact for the model: M (``mj_fullM``, armatures
included), the hinge stiffness and the structural damping are read from the
compiled model at rest; the motor damping (eq. 7/9, C̄ = (K_t K_b/R_a + C_v)
N_g² n²) and the reconstructed masses and inertias enter as the terms they
add, so one build serves the whole fit.  The tests check the result against
finite differences of the running plant (:mod:`systems.cart_arm.plant`).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict, dataclass, replace

import numpy as np
import scipy.linalg
import scipy.optimize

from systems.cart_arm.params import CART_ARM_DEFAULT_SEGMENTS, CartArmParams, DCMotorParams

#: The published open-loop eigenvalues (rad/s; see the module docstring).
#: Real: -λ of the rigid-body velocity poles; flexible: (ω, ζ).
TABLE1 = {
    "real": (9.0656, 33.7940),
    "flexible": ((4.4287, 0.132867), (27.8106, 0.019230)),
    "zeros": 2,
}
TABLE2 = {
    "real": (6.8068, 33.7053, 34.1371),
    "flexible": ((1.8509, 0.240858), (6.3521, 0.052401), (21.3261, 0.022987), (35.3678, 0.004767)),
    "zeros": 3,
}

#: Segments per arm used by the fit: the plant default, converged to within 0.25 % of the FE
#: reference on every listed eigenvalue (:mod:`systems.cart_arm.studies.converged`).
FIT_SEGMENTS = CART_ARM_DEFAULT_SEGMENTS


@dataclass(frozen=True)
class FitParameters:
    """The reconstructed values (SI).

    Attributes
    ----------
    pulley_radius_m : float
    extra_cart_mass_kg : float
    cart_viscous_drag_n_m_s_rad, arm_viscous_drag_n_m_s_rad : float
        C_v at the motor shaft.
    rayleigh_alpha_1_s, rayleigh_beta_s : float
        Structural damping C = αM + βK of each arm.
    elbow_mass_kg : float
        Point mass on arm 1's tip (articulated).
    forearm_motor_mass_kg : float
        The forearm motor on the cart (articulated): translates with it.
    """

    pulley_radius_m: float
    extra_cart_mass_kg: float
    cart_viscous_drag_n_m_s_rad: float
    arm_viscous_drag_n_m_s_rad: float
    rayleigh_alpha_1_s: float
    rayleigh_beta_s: float
    elbow_mass_kg: float = 0.0
    forearm_motor_mass_kg: float = 0.92

    def damping_ratios(self, arm) -> tuple[float, float]:
        """ζ1, ζ2 of the bare clamped arm for (α, β): α/(2ω) + βω/2 at the analytic ω1, ω2."""
        a, b = self.rayleigh_alpha_1_s, self.rayleigh_beta_s
        return tuple(float(a / (2.0 * w) + b * w / 2.0) for w in arm.clamped_free_omega_rad_s)  # type: ignore[return-value]

    def apply(self, params: CartArmParams) -> CartArmParams:
        """``params`` with these values in (the arms' damping as ζ1, ζ2)."""
        zeta = self.damping_ratios(params.arm)
        return replace(
            params,
            pulley_radius_m=self.pulley_radius_m,
            extra_cart_mass_kg=self.extra_cart_mass_kg,
            elbow_mass_kg=self.elbow_mass_kg,
            forearm_motor_mass_kg=self.forearm_motor_mass_kg,
            cart_motor=replace(params.cart_motor, viscous_drag_n_m_s_rad=self.cart_viscous_drag_n_m_s_rad),
            arm_motor=replace(params.arm_motor, viscous_drag_n_m_s_rad=self.arm_viscous_drag_n_m_s_rad),
            forearm_motor=replace(params.forearm_motor, viscous_drag_n_m_s_rad=self.arm_viscous_drag_n_m_s_rad),
            arm=replace(params.arm, damping_ratios=zeta),
            forearm=replace(params.forearm, damping_ratios=zeta),
        )

    @classmethod
    def from_params(cls, params: CartArmParams) -> "FitParameters":
        """The values currently in ``params`` (α, β from the arm's ζ1, ζ2)."""
        alpha, beta = params.arm.rayleigh
        return cls(
            pulley_radius_m=params.pulley_radius_m,
            extra_cart_mass_kg=params.extra_cart_mass_kg,
            cart_viscous_drag_n_m_s_rad=params.cart_motor.viscous_drag_n_m_s_rad,
            arm_viscous_drag_n_m_s_rad=params.arm_motor.viscous_drag_n_m_s_rad,
            rayleigh_alpha_1_s=float(alpha),
            rayleigh_beta_s=float(beta),
            elbow_mass_kg=params.elbow_mass_kg,
            forearm_motor_mass_kg=params.forearm_motor_mass_kg,
        )


def _motor_damping(motor: DCMotorParams, transmission: float, drag: float) -> float:
    """(K_t K_b/R_a + C_v) N_g² n² (eq. 7/9) in joint units."""
    return (motor.torque_constant_n_m_a * motor.back_emf_v_s_rad / motor.resistance_ohm + drag) * (
        motor.gear_ratio * transmission
    ) ** 2


@dataclass(frozen=True, eq=False)
class LinearPieces:
    """Linear data of the compiled model at rest that the fit recombines.

    Built once at the reference values (no extra cart mass, no elbow mass,
    no forearm-motor mass, pulley radius ``r_ref``, ζ = ``zeta_ref``); every
    matrix is (nv, nv).  The forearm motor's armature n_w² I_m N_g² is in
    ``mass`` already (tendon armature, ``mj_fullM``).
    """

    params: CartArmParams
    mass: np.ndarray
    stiffness: np.ndarray
    chain_mass: np.ndarray  # Σ over arms of the clamped-chain hinge mass (embedded)
    hinge_stiffness: np.ndarray  # the same for the hinge stiffness
    tip_jacobian: np.ndarray  # (3, nv) translational Jacobian of arm 1's tip body
    drive: np.ndarray | None  # (nv,) forearm_drive tendon's coefficients (articulated), dφ2/dq
    rigid_dofs: tuple[int, ...]
    r_ref: float

    def matrices(self, x: FitParameters) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """M, C, K of M q̈ + C q̇ + K q = 0 (motors at zero voltage)."""
        p = self.params
        cart, hub = self.rigid_dofs[0], self.rigid_dofs[1]
        m = self.mass.copy()
        j0 = p.cart_motor.rotor_inertia_kg_m2 * p.cart_motor.gear_ratio**2
        m[cart, cart] += x.extra_cart_mass_kg + j0 / x.pulley_radius_m**2 - j0 / self.r_ref**2
        if p.articulated:
            m += x.elbow_mass_kg * self.tip_jacobian.T @ self.tip_jacobian
            m[cart, cart] += x.forearm_motor_mass_kg
        c = x.rayleigh_alpha_1_s * self.chain_mass + x.rayleigh_beta_s * self.hinge_stiffness
        c[cart, cart] += _motor_damping(p.cart_motor, 1.0 / x.pulley_radius_m, x.cart_viscous_drag_n_m_s_rad)
        c[hub, hub] += _motor_damping(p.arm_motor, 1.0, x.arm_viscous_drag_n_m_s_rad)
        if p.articulated:
            # The wire drives φ2 (the tendon): damping c n_w² on φ̇2, i.e. c n_w² w wᵀ.
            w = self.drive
            c += _motor_damping(p.forearm_motor, p.elbow_ratio, x.arm_viscous_drag_n_m_s_rad) * np.outer(w, w)
        return m, c, self.stiffness

    def with_drive(self, w: np.ndarray) -> "LinearPieces":
        """These pieces with the forearm motor on the coordinate ``w``·q instead (articulated).

        Moves the motor's armature n_w² I_m N_g² from the tendon to ``w`` (the
        damping follows ``drive`` in :meth:`matrices`); for the hypotheses in
        the module docstring.
        """
        p = self.params
        j = p.elbow_ratio**2 * p.forearm_motor.rotor_inertia_kg_m2 * p.forearm_motor.gear_ratio**2
        w = np.asarray(w, dtype=float)
        mass = self.mass - j * np.outer(self.drive, self.drive) + j * np.outer(w, w)
        return replace(self, mass=mass, drive=w)

    def eigenvalues(self, x: FitParameters) -> np.ndarray:
        """Continuous open-loop eigenvalues λ (1/s) of the model at rest."""
        m, c, k = self.matrices(x)
        n = m.shape[0]
        minv_k = np.linalg.solve(m, k)
        minv_c = np.linalg.solve(m, c)
        a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv_k, -minv_c]])
        return np.linalg.eigvals(a)


def linear_pieces(articulated: bool, *, segments: int = FIT_SEGMENTS, base: CartArmParams | None = None) -> LinearPieces:
    """Build the model once at reference values and extract :class:`LinearPieces`."""
    import mujoco

    from systems.cart_arm.model import ARM1, CartArmPlantConfig, build_cart_arm

    base = CartArmParams() if base is None else base
    zeta_ref = (0.01, 0.01)
    ref = replace(
        base,
        articulated=articulated,
        extra_cart_mass_kg=0.0,
        elbow_mass_kg=0.0,
        forearm_motor_mass_kg=0.0,
        arm=replace(base.arm, damping_ratios=zeta_ref),
        forearm=replace(base.forearm, damping_ratios=zeta_ref),
    )
    built = build_cart_arm(CartArmPlantConfig(params=ref, segments=segments))
    model = built.model
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    nv = model.nv
    mass = np.zeros((nv, nv))
    mujoco.mj_fullM(model, data, mass)

    def passive(qpos_delta: np.ndarray | None, qvel: np.ndarray | None) -> np.ndarray:
        data.qpos[:] = model.qpos0
        data.qvel[:] = 0.0
        if qpos_delta is not None:
            data.qpos[:] += qpos_delta  # every joint is 1-DOF: nq == nv
        if qvel is not None:
            data.qvel[:] = qvel
        mujoco.mj_forward(model, data)
        return data.qfrc_passive.copy()

    eye = np.eye(nv)
    stiffness = -np.column_stack([passive(eye[j], None) for j in range(nv)])
    damping_ref = -np.column_stack([passive(None, eye[j]) for j in range(nv)])
    # Split the reference Rayleigh damping αM_c + βK_h into its two parts
    # (α, β of the tuning's own FE frequencies; both arms are the same beam).
    alpha, beta = built.tunings[0].targets.rayleigh
    chain_mass = (damping_ref - beta * stiffness) / alpha
    data.qpos[:] = model.qpos0
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    jac = np.zeros((3, nv))
    mujoco.mj_jacBodyCom(model, data, jac, None, model.body(ARM1.tip_body_name).id)
    dofs = tuple(int(model.jnt_dofadr[model.joint(j).id]) for j in built.rigid_joint_names)
    drive = None
    if articulated:
        from systems.cart_arm.model import FOREARM_DRIVE

        tid = model.tendon(FOREARM_DRIVE).id
        adr, num = int(model.tendon_adr[tid]), int(model.tendon_num[tid])
        drive = np.zeros(nv)
        for k in range(adr, adr + num):  # a fixed tendon: joint wraps
            drive[model.jnt_dofadr[model.wrap_objid[k]]] += model.wrap_prm[k]
    return LinearPieces(
        params=ref,
        mass=mass,
        stiffness=0.5 * (stiffness + stiffness.T),
        chain_mass=0.5 * (chain_mass + chain_mass.T),
        hinge_stiffness=0.5 * (stiffness + stiffness.T),
        tip_jacobian=jac,
        drive=drive,
        rigid_dofs=dofs,
        r_ref=ref.pulley_radius_m,
    )


def drive_hypotheses(pieces: LinearPieces) -> dict[str, LinearPieces]:
    """The articulated pieces for each reading of the forearm's wire drive.

    ``"absolute"``: φ2 = θ1 + ψ1'(L) q1 + θ2, the tendon of the model (the
    parallelogram wire); ``"absolute_rigid"``: θ1 + θ2 (arm 1's bending
    ignored); ``"relative"``: θ2 (eq. 16 literally, a motor at the elbow).
    """
    _, hub, el = pieces.rigid_dofs
    e = np.eye(pieces.mass.shape[0])
    return {
        "absolute": pieces,
        "absolute_rigid": pieces.with_drive(e[hub] + e[el]),
        "relative": pieces.with_drive(e[el]),
    }


@dataclass(frozen=True)
class Matched:
    """Model eigenvalues matched to a table.

    Attributes
    ----------
    zeros : int
        Number of |λ| < 1e-6 1/s (rigid positions).
    real : ndarray
        -λ of the model's real poles matched to the table's, in table order (1/s).
    frequencies_rad_s, damping_ratios : ndarray
        The lowest flexible pairs, |λ| and -Re λ/|λ|, in table order.
    """

    zeros: int
    real: np.ndarray
    frequencies_rad_s: np.ndarray
    damping_ratios: np.ndarray


def match(lam: np.ndarray, table: dict) -> Matched:
    """Match continuous eigenvalues to a table's real poles and flexible modes.

    Real poles: assignment by least |log| distance among all the model's
    non-zero real eigenvalues; flexible: the lowest complex pairs in order.
    """
    lam = np.asarray(lam, dtype=complex)
    mag = np.abs(lam)
    zero = mag < 1e-6
    is_real = (np.abs(lam.imag) <= 1e-7 * np.maximum(mag, 1.0)) & ~zero
    reals = np.sort(-lam[is_real].real)
    pairs = lam[(lam.imag > 1e-7 * np.maximum(mag, 1.0)) & ~zero]
    pairs = pairs[np.argsort(np.abs(pairs))]
    targets = np.asarray(table["real"])
    if len(reals) < len(targets):
        raise ValueError(f"the model has {len(reals)} real poles, the table {len(targets)}")
    cost = np.abs(np.log(np.maximum(reals[None, :], 1e-12) / targets[:, None]))
    _, cols = scipy.optimize.linear_sum_assignment(cost)
    n_flex = len(table["flexible"])
    if len(pairs) < n_flex:
        raise ValueError(f"the model has {len(pairs)} flexible modes, the table {n_flex}")
    flex = pairs[:n_flex]
    return Matched(
        zeros=int(zero.sum()),
        real=reals[cols],
        frequencies_rad_s=np.abs(flex),
        damping_ratios=-flex.real / np.abs(flex),
    )


def residuals(m: Matched, table: dict) -> np.ndarray:
    """log-ratios of the real poles and frequencies, and (ζ - ζ_t)/(ζ_t + 0.01)."""
    t_real = np.asarray(table["real"])
    t_flex = np.asarray(table["flexible"])
    return np.concatenate(
        (
            np.log(m.real / t_real),
            np.log(m.frequencies_rad_s / t_flex[:, 0]),
            (m.damping_ratios - t_flex[:, 1]) / (t_flex[:, 1] + 0.01),
        )
    )


_STAGE1 = (
    # name, lower, upper
    ("pulley_radius_m", 0.005, 3.0),
    ("extra_cart_mass_kg", 0.0, 20.0),
    ("arm_viscous_drag_n_m_s_rad", 0.0, 1e-2),
    ("rayleigh_alpha_1_s", 0.0, 10.0),
)
#: Stage 2 (Table 2), everything else from stage 1.
_STAGE2 = (
    ("elbow_mass_kg", 0.0, 2.0),
    ("forearm_motor_mass_kg", 0.0, 5.0),
)
#: Stage 2 fits Table 2's 3 real poles and 4 frequencies; its damping is compared, not fitted.
_N_TABLE2_FITTED = 7
#: Not identifiable from the tables (see the module docstring); held at these.
_FIXED = {"cart_viscous_drag_n_m_s_rad": 0.0, "rayleigh_beta_s": 0.0}


@dataclass(frozen=True)
class FitResult:
    """The fit and how well it matches.

    Attributes
    ----------
    values : FitParameters
    params_one_arm, params_articulated : CartArmParams
        The defaults with the fitted values in.
    table1, table2 : Matched
    residual1, residual2 : ndarray
        :func:`residuals` at the fit.
    """

    values: FitParameters
    params_one_arm: CartArmParams
    params_articulated: CartArmParams
    table1: Matched
    table2: Matched
    residual1: np.ndarray
    residual2: np.ndarray

    def summary(self) -> dict:
        v = self.values
        zeta = v.damping_ratios(self.params_one_arm.arm)

        def table(m: Matched, t: dict) -> dict:
            tf = np.asarray(t["flexible"])
            return {
                "zeros": m.zeros,
                "real_model_1_s": [float(x) for x in m.real],
                "real_table_1_s": list(t["real"]),
                "real_error_pct": [float(100 * (a / b - 1)) for a, b in zip(m.real, t["real"])],
                "freq_model_rad_s": [float(x) for x in m.frequencies_rad_s],
                "freq_table_rad_s": [float(x) for x in tf[:, 0]],
                "freq_error_pct": [float(100 * (a / b - 1)) for a, b in zip(m.frequencies_rad_s, tf[:, 0])],
                "zeta_model_pct": [float(100 * x) for x in m.damping_ratios],
                "zeta_table_pct": [float(100 * x) for x in tf[:, 1]],
            }

        return {
            "values": asdict(v),
            "arm_damping_ratios": list(zeta),
            "table1": table(self.table1, TABLE1),
            "table2": table(self.table2, TABLE2),
            "residual_norm1": float(np.linalg.norm(self.residual1)),
            "residual_norm2": float(np.linalg.norm(self.residual2)),
        }


def evaluate(
    values: FitParameters,
    pieces1: LinearPieces,
    pieces2: LinearPieces,
) -> tuple[Matched, Matched]:
    """Match the model's eigenvalues at ``values`` to Table 1 and Table 2."""
    return match(pieces1.eigenvalues(values), TABLE1), match(pieces2.eigenvalues(values), TABLE2)


#: Significant digits of the published values.
DIGITS = 6


def _finalize(values: FitParameters, bounds) -> FitParameters:
    """Snap values within 1e-7 of a bound's range onto the bound, round to :data:`DIGITS`."""
    out = {}
    for name, lo, hi in bounds:
        v = getattr(values, name)
        tol = 1e-7 * (hi - lo)
        v = lo if v - lo < tol else (hi if hi - v < tol else v)
        out[name] = float(f"{v:.{DIGITS}g}")
    return replace(values, **out)


def fit(*, segments: int = FIT_SEGMENTS, start: FitParameters | None = None) -> FitResult:
    """Stage 1 (Table 1: r, extra mass, C_v1, α) then stage 2 (Table 2: elbow and forearm-motor masses)."""
    base = CartArmParams()
    p1 = linear_pieces(False, segments=segments, base=base)
    p2 = linear_pieces(True, segments=segments, base=base)
    x0 = replace(start or FitParameters(0.5, 0.5, 0.0, 1e-6, 0.1, 0.0, 0.0), **_FIXED)
    names = [n for n, _, _ in _STAGE1]
    lo = np.array([b for _, b, _ in _STAGE1])
    hi = np.array([b for _, _, b in _STAGE1])

    def make(z: np.ndarray) -> FitParameters:
        return replace(x0, **{n: float(v) for n, v in zip(names, z)})

    def res1(z: np.ndarray) -> np.ndarray:
        return residuals(match(p1.eigenvalues(make(z)), TABLE1), TABLE1)

    z0 = np.clip([getattr(x0, n) for n in names], lo, hi)
    sol = scipy.optimize.least_squares(res1, z0, bounds=(lo, hi), x_scale=np.maximum(hi * 1e-2, 1e-6),
                                       xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=4000)
    x1 = make(sol.x)

    names2 = [n for n, _, _ in _STAGE2]
    lo2 = np.array([b for _, b, _ in _STAGE2])
    hi2 = np.array([b for _, _, b in _STAGE2])

    def res2(z: np.ndarray) -> np.ndarray:
        y = replace(x1, **{n: float(v) for n, v in zip(names2, z)})
        return residuals(match(p2.eigenvalues(y), TABLE2), TABLE2)[:_N_TABLE2_FITTED]

    sol2 = scipy.optimize.least_squares(res2, [0.05, 0.92], bounds=(lo2, hi2), xtol=1e-14, ftol=1e-14, gtol=1e-14)
    x2 = replace(x1, **{n: float(v) for n, v in zip(names2, sol2.x)})
    values = _finalize(x2, _STAGE1 + _STAGE2)
    m1, m2 = evaluate(values, p1, p2)
    return FitResult(
        values=values,
        params_one_arm=values.apply(replace(base, articulated=False)),
        params_articulated=values.apply(replace(base, articulated=True)),
        table1=m1,
        table2=m2,
        residual1=residuals(m1, TABLE1),
        residual2=residuals(m2, TABLE2),
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m systems.cart_arm.studies.fit", description=__doc__.split("\n")[0])
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--segments", type=int, default=FIT_SEGMENTS)
    args = parser.parse_args(argv)
    result = fit(segments=args.segments)
    s = result.summary()
    from scenarios.numerics import stamp

    s["numerics"] = stamp()  # where the last digits come from (params.FITTED_IN)
    if args.json:
        json.dump(s, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    print("Reconstructed values (fit of the open-loop eigenvalues, seed 004 Tables 1-2):")
    for k, v in s["values"].items():
        print(f"  {k:32s} {v!r}")
    print(f"  arm damping ratios (bare clamped arm, modes 1-2): {s['arm_damping_ratios']!r}")
    print(f"  numeric environment: {s['numerics']['fingerprint']} ({s['numerics']['environment']})")
    for name in ("table1", "table2"):
        t = s[name]
        print(f"{name}: zeros {t['zeros']}, residual norm {s['residual_norm' + name[-1]]:.4g}")
        for a, b, e in zip(t["real_model_1_s"], t["real_table_1_s"], t["real_error_pct"]):
            print(f"  real   model {a:9.4f}  table {b:9.4f}  error {e:+7.2f} %")
        for a, b, e, za, zb in zip(
            t["freq_model_rad_s"], t["freq_table_rad_s"], t["freq_error_pct"], t["zeta_model_pct"], t["zeta_table_pct"]
        ):
            print(f"  flex   model {a:9.4f}  table {b:9.4f}  error {e:+7.2f} %   ζ model {za:7.3f} %  table {zb:7.3f} %")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
