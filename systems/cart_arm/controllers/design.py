"""The seed-004 controller design as one frozen record (eq. 17-26, Table 1-3).

:func:`design_fl` runs the chain model → transformation / feedback
linearization → linear model of eq. 22 + 25 → robust state feedback
(KNV / Tits-Yang) → output feedback with the modal-velocity gains zeroed
(eq. 26), and returns an :class:`FLDesign` with the gain, the targets, the
achieved poles of the linear model and their sensitivity to 1 % parameter
errors.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from systems.cart_arm.controllers.model import CartArmModel, build_model, paper_coordinates_matrix
from systems.cart_arm.controllers.eigenstructure import (
    PAPER_TABLE3_ONE_ARM,
    PoleTargets,
    modal_table,
    output_feedback_gain,
    paper_targets,
    place_state_feedback,
    pole_errors,
    target_poles,
)
from systems.cart_arm.controllers.feedback_linearization import FeedbackLinearization, build_feedback_linearization
from systems.cart_arm.params import CartArmParams

__all__ = ["FLDesign", "PDDesign", "measured_coordinates_matrix", "measured_state_matrix", "spillover_cost", "truncated_modes_closed_loop", "pd_design", "design_fl", "parameter_perturbations", "pole_shifts", "state_weights"]


@dataclass(frozen=True)
class FLDesign:
    """A designed output feedback ``U = −G (ξ, ξ̇)`` (seed 004 eq. 26) and its checks.

    Attributes
    ----------
    params : CartArmParams
        What the design used.
    model : CartArmModel
    fl : FeedbackLinearization
    targets : PoleTargets
    target_poles : numpy.ndarray
        The assigned closed-loop poles (rad/s, conjugates included).
    open_loop_poles : numpy.ndarray
        Eigenvalues of the linear model (eq. 22 + 25) without feedback.
    full_state_gain : numpy.ndarray
        K of the robust full-state placement (m × 2n).
    gain : numpy.ndarray
        G (m × 2n) on (ξ, ξ̇), columns ``state_names``; zero on the
        modal velocities (the tachometers read ξ̇_r itself,
        :func:`measured_state_matrix`): exactly 0 columns.  Units V/m, V/rad, V s/m, V s/rad.
    achieved_poles : numpy.ndarray
        Eigenvalues of A − B G (rad/s).
    frequency_error, damping_error : float
        Worst relative |s| error and worst absolute ζ error of
        ``achieved_poles`` vs ``target_poles``.
    perturbation_errors : tuple of (str, float, float)
        For each 1 % parameter change (name), the worst frequency and
        damping errors of the closed loop with the same G.
    state_names : tuple of str
    """

    params: CartArmParams
    model: CartArmModel
    fl: FeedbackLinearization
    targets: PoleTargets
    target_poles: np.ndarray
    open_loop_poles: np.ndarray
    full_state_gain: np.ndarray
    gain: np.ndarray
    achieved_poles: np.ndarray
    frequency_error: float
    damping_error: float
    perturbation_errors: tuple[tuple[str, float, float], ...]
    state_names: tuple[str, ...]

    def gain_in_paper_coordinates(self) -> np.ndarray:
        """G in the paper's coordinates (q sign flipped; articulated φ = θ1 + θ2).

        Comparable in structure with seed 004 Table 3 (whose units, pulley
        and sign conventions are not recoverable).
        """
        s = paper_coordinates_matrix(self.model)
        return self.gain @ np.kron(np.eye(2), s)

    def summary(self) -> str:
        """Human-readable table of the poles, the gain and the robustness check."""
        lines = [f"seed-004 FL design, {'articulated' if self.model.articulated else 'one arm'}"]
        for label, poles in (("open loop", self.open_loop_poles), ("target", self.target_poles),
                             ("achieved", self.achieved_poles)):
            real, w, z = modal_table(poles)
            modes = ", ".join(f"{wi:.4f} rad/s ζ={zi * 100:.2f} %" for wi, zi in zip(w, z))
            lines.append(f"  {label:9s}: real {np.array2string(real, precision=4)}; modes {modes}")
        lines.append(f"  worst error: |s| {self.frequency_error:.2e}, ζ {self.damping_error:.2e}")
        lines.append("  G (rows: motors; columns: " + ", ".join(self.state_names) + "):")
        for row in self.gain:
            lines.append("    " + " ".join(f"{v:10.4f}" for v in row))
        if self.perturbation_errors:
            worst = max(self.perturbation_errors, key=lambda e: e[1])
            lines.append(f"  1 % parameter errors: worst |s| error {worst[1]:.3f} ({worst[0]}), "
                         f"worst ζ error {max(e[2] for e in self.perturbation_errors):.3f}")
        if not self.model.articulated:
            lines.append("  seed 004 Table 3 (1), paper coordinates:")
            for row in PAPER_TABLE3_ONE_ARM:
                lines.append("    " + " ".join(f"{v:10.4f}" for v in row))
        return "\n".join(lines)


def _scaled(obj: object, name: str, factor: float) -> object:
    return dataclasses.replace(obj, **{name: getattr(obj, name) * factor})


def parameter_perturbations(params: CartArmParams, *, relative: float = 0.01) -> tuple[tuple[str, CartArmParams], ...]:
    """The parameter sets of the robustness check: each physical parameter × (1 + relative)."""
    p = params
    out = [
        ("cart_mass_kg", _scaled(p, "cart_mass_kg", 1 + relative)),
        ("pulley_radius_m", _scaled(p, "pulley_radius_m", 1 + relative)),
        ("arm.EI", dataclasses.replace(p, arm=_scaled(p.arm, "bending_stiffness_n_m2", 1 + relative))),
        ("arm.rho", dataclasses.replace(p, arm=_scaled(p.arm, "mass_per_length_kg_m", 1 + relative))),
        ("cart_motor.K_t", dataclasses.replace(p, cart_motor=_scaled(p.cart_motor, "torque_constant_n_m_a", 1 + relative))),
        ("arm_motor.K_t", dataclasses.replace(p, arm_motor=_scaled(p.arm_motor, "torque_constant_n_m_a", 1 + relative))),
        ("arm_motor.I_m", dataclasses.replace(p, arm_motor=_scaled(p.arm_motor, "rotor_inertia_kg_m2", 1 + relative))),
    ]
    if p.articulated:
        out += [
            ("forearm.EI", dataclasses.replace(p, forearm=_scaled(p.forearm, "bending_stiffness_n_m2", 1 + relative))),
            ("forearm.rho", dataclasses.replace(p, forearm=_scaled(p.forearm, "mass_per_length_kg_m", 1 + relative))),
            ("forearm_motor.K_t",
             dataclasses.replace(p, forearm_motor=_scaled(p.forearm_motor, "torque_constant_n_m_a", 1 + relative))),
        ]
    return tuple(out)


def pole_shifts(design: FLDesign, *, relative: float = 0.01) -> tuple[tuple[str, float, float], ...]:
    """Worst (|s|, ζ) errors of the closed loop with ``design.gain`` under each perturbation."""
    out = []
    for name, p in parameter_perturbations(design.params, relative=relative):
        m = build_model(p, n_modes=design.model.arms[0].n_modes, elbow_drive=design.model.elbow_drive)
        ss = build_feedback_linearization(m).linear_state_space()
        ev = np.linalg.eigvals(ss.a - ss.b @ design.gain)
        out.append((name, *pole_errors(ev, design.target_poles)))
    return tuple(out)


@dataclass(frozen=True)
class PDDesign:
    """Decoupled PD gains per motor (the baseline, and the FL design's reference).

    Rule: in motor coordinates ψ = Dᵀ ξ_r (cart y/r·r = y, hub θ1, wire
    θ1 + θ2 or elbow θ2), each motor j with its rigid inertia J_j (the
    diagonal of the rigid-body inertia at ξ = 0, arms rigid, in motor
    coordinates), back-EMF damping c_j and gain b_j (N/V or N m/V) is
    closed as ``J s² + (c + b k_d) s + b k_p = J (s + p_j)(s + c/J)``: the
    slow pole p_j is the j-th rigid target (seed 004 Table 1/2 distinct
    values) and the fast pole stays at the motor's own c/J, i.e.
    ``k_p = p_j c_j / b_j``, ``k_d = J_j p_j / b_j``.

    Attributes
    ----------
    kp, kd : numpy.ndarray
        Per motor (V/m or V/rad; V s/m or V s/rad), on ψ.
    gain : numpy.ndarray
        The same as a gain on (ξ, ξ̇) (zeros on the modal coordinates).
    slow_poles_rad_s : numpy.ndarray
        p_j (rad/s).
    """

    kp: np.ndarray
    kd: np.ndarray
    gain: np.ndarray
    slow_poles_rad_s: np.ndarray


def pd_design(model: CartArmModel, targets: PoleTargets | None = None) -> PDDesign:
    """The decoupled PD rule of :class:`PDDesign` for ``model``."""
    if targets is None:
        targets = paper_targets(articulated=model.articulated)
    nr, n = model.n_rigid, model.n
    distinct = sorted(set(targets.rigid_poles_rad_s), key=targets.rigid_poles_rad_s.index)
    if len(distinct) < nr:
        raise ValueError(f"need {nr} distinct rigid poles, got {targets.rigid_poles_rad_s!r}")
    p = np.array(distinct[:nr], dtype=float)
    d = model.b[:nr] / np.linalg.norm(model.b[:nr], axis=0)  # drive directions (columns), ψ = dᵀ ξ_r
    bgain = np.linalg.norm(model.b[:nr], axis=0)
    d_inv_t = np.linalg.inv(d.T)  # ξ_r = d⁻ᵀ ψ
    m_r = model.mass_matrix(np.zeros(n))[:nr, :nr]
    c_r = model.c_bar[:nr, :nr]
    j = np.diag(d_inv_t.T @ m_r @ d_inv_t)
    c = np.diag(d_inv_t.T @ c_r @ d_inv_t)
    kp = p * c / bgain
    kd = j * p / bgain
    gain = np.zeros((model.n_inputs, 2 * n))
    gain[:, :nr] = np.diag(kp) @ d.T
    gain[:, n:n + nr] = np.diag(kd) @ d.T
    for a in (kp, kd, gain, p):
        a.setflags(write=False)
    return PDDesign(kp=kp, kd=kd, gain=gain, slow_poles_rad_s=p)


def measured_coordinates_matrix(model: CartArmModel) -> np.ndarray:
    """S with ξ_m = S ξ: the positions the sensors read (potentiometers, c_ε⁺ of the gauges).

    One arm: the identity.  Articulated: ξ_m = (y, θ1, θ2_hinge, q1, q2)
    with ``θ2_hinge = θ2 − ψ1'(L)ᵀ q1`` (the elbow potentiometer reads the
    hinge, :meth:`systems.cart_arm.controllers.model.CartArmModel.theta2_from_hinge`).
    """
    s = np.eye(model.n)
    if model.articulated:
        s[2, model.flex_slice(0)] = -model.arms[0].tip_slope_per_m
    return s


def measured_state_matrix(model: CartArmModel) -> np.ndarray:
    """T with x_m = T (ξ, ξ̇): positions by :func:`measured_coordinates_matrix`, rates as ξ̇ itself.

    The tachometers sit on the motors (articulated: θ̇2 is the forearm motor's
    tachometer less the arm motor's, :mod:`systems.cart_arm.sensors`), so they
    read the model's ξ̇_r and "modal velocities not fed back" is exactly
    ``G[:, modal rates] = 0`` in ξ.  (The elbow's own rate θ̇2_hinge =
    θ̇2 − ψ1'(L)ᵀ q̇1, read before, put a gain on q̇1 through the drive and
    destabilised two chain modes: docs/cart_arm.md (sensors.py, "The forearm
    tachometer").)
    """
    t = np.eye(2 * model.n)
    t[:model.n, :model.n] = measured_coordinates_matrix(model)
    return t


def state_weights(model: CartArmModel) -> np.ndarray:
    """Typical state magnitudes of the seed-004 manoeuvres, for the gain reduction.

    1.5 m (cart), π/3 rad (angles), 1 cm (modal coordinates), 1 m/s and
    2 rad/s (rates); modal rates 0 (their gains are zero anyway).
    """
    n, nr = model.n, model.n_rigid
    w = np.zeros(2 * n)
    w[0] = 1.5
    w[1:nr] = np.pi / 3.0
    w[nr:n] = 0.01
    w[n] = 1.0
    w[n + 1:n + nr] = 2.0
    return w


def truncated_modes_closed_loop(design_model: CartArmModel, params: CartArmParams, *, n_modes: int,
                                elbow_drive: str = "wire") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A_t, B_t, R) of a finer assumed-modes "truth" and the map of its state to the measured coordinates.

    The controller sees the truth through its sensors only: the pots and
    tachometers (y, θ1, θ2_hinge = θ2 − ψ1'(L)ᵀ q1 with *all* the truth's
    modes in the tip slope; the rates ẏ, θ̇1, θ̇2 from the motors) and the gauges (q̂ = c_ε⁺ c_ε,t q_t, the
    truncated modes aliased onto the design's).  With ``x_m = R x_t`` the
    closed loop at the origin is ``A_t − B_t G_m R`` (the linearised FL law
    is E_a = U there), which shows the spillover of the modes the design
    omits.
    """
    mt = build_model(params, n_modes=n_modes, elbow_drive=elbow_drive)
    a_t, b_t = mt.linearization()
    m = design_model
    p = np.zeros((m.n, mt.n))
    for i in range(m.n_rigid):
        p[i, i] = 1.0
    for k, (ad, at) in enumerate(zip(m.arms, mt.arms)):
        p[m.flex_slice(k), mt.flex_slice(k)] = np.linalg.pinv(ad.strain_matrix) @ at.strain_matrix
    rates = p.copy()  # the tachometers read the truth's θ̇2 (to the undeformed axis)
    if m.articulated:
        p[2, mt.flex_slice(0)] = -mt.arms[0].tip_slope_per_m
    r = np.zeros((2 * m.n, 2 * mt.n))
    r[:m.n, :mt.n], r[m.n:, mt.n:] = p, rates
    return a_t, b_t, r


def spillover_cost(design_model: CartArmModel, params: CartArmParams, poles: np.ndarray, *, n_modes: int,
                   elbow_drive: str = "wire", frequency_tol: float = 0.05, damping_tol: float = 0.02,
                   min_damping: float = 0.002):
    """``G_m ↦ cost`` of the closed loop on the ``n_modes``-per-arm truth (:func:`truncated_modes_closed_loop`).

    Sum over the design's target poles of ((|s| error)/frequency_tol)² +
    (ζ error/damping_tol)² of the matched truth poles, plus, for every other
    (truncated-mode) pole, (max(0, min_damping − ζ)/0.001)² (the truth's
    extra modes have no structural damping, so ζ ≥ min_damping there is a
    margin); ``inf`` if the truth's closed loop is unstable.
    """
    a_t, b_t, r = truncated_modes_closed_loop(design_model, params, n_modes=n_modes, elbow_drive=elbow_drive)
    tgt = np.asarray(poles, dtype=complex)

    def cost(gm: np.ndarray) -> float:
        lam = np.linalg.eigvals(a_t - b_t @ gm @ r)
        cst = np.abs(lam[:, None] - tgt[None, :]) / np.abs(tgt)[None, :]
        rows, cols = linear_sum_assignment(cst)
        lt, tt = lam[rows], tgt[cols]
        c = float(np.sum(((np.abs(lt) - np.abs(tt)) / np.abs(tt) / frequency_tol) ** 2))
        c += float(np.sum(((-lt.real / np.abs(lt) + tt.real / np.abs(tt)) / damping_tol) ** 2))
        rest = np.delete(lam, rows)
        rest = rest[np.abs(rest) > 1e-9]
        z = -rest.real / np.abs(rest)
        c += float(np.sum((np.maximum(0.0, min_damping - z) / 0.001) ** 2))
        return c

    return cost


def robustness_cost(design_model: CartArmModel, params: CartArmParams, poles: np.ndarray, *,
                    relative: float = 0.01, frequency_tol: float = 0.05):
    """``G_m ↦ cost``: Σ over :func:`parameter_perturbations` and the target poles of ((|s| error)/frequency_tol)².

    The check :func:`pole_shifts` makes, as a smooth term (``G_m`` in the
    measured coordinates, :func:`measured_state_matrix`).  The articulated
    design's close pairs (the motor poles 34.03/34.47 1/s, the rigid 2.06/2.13
    1/s) are what 1 % errors split; the leftover gain freedom otherwise lands
    where they split by 6-8 % (docs/cart_arm.md (sensors.py, "The forearm tachometer")).
    """
    t = measured_state_matrix(design_model)
    tgt = np.asarray(poles, dtype=complex)
    systems = []
    for _name, p in parameter_perturbations(params, relative=relative):
        m = build_model(p, n_modes=design_model.arms[0].n_modes, elbow_drive=design_model.elbow_drive)
        ss = build_feedback_linearization(m).linear_state_space()
        systems.append((ss.a, ss.b))

    def cost(gm: np.ndarray) -> float:
        g = gm @ t
        c = 0.0
        for a, b in systems:
            lam = np.linalg.eigvals(a - b @ g)
            cst = np.abs(lam[:, None] - tgt[None, :]) / np.abs(tgt)[None, :]
            rows, cols = linear_sum_assignment(cst)
            c += float(np.sum(((np.abs(lam[rows]) - np.abs(tgt[cols])) / np.abs(tgt[cols]) / frequency_tol) ** 2))
        return c

    return cost


def design_fl(
    params: CartArmParams,
    *,
    targets: PoleTargets | None = None,
    n_modes: int = 2,
    elbow_drive: str = "wire",
    method: str = "YT",
    check_robustness: bool = True,
    spillover_modes: int | str | None = "auto",
) -> FLDesign:
    """Design the output feedback of seed 004 eq. 26 on the linear model of eq. 22 + 25.

    Parameters
    ----------
    params : CartArmParams
    targets : PoleTargets or None, keyword-only
        None: :func:`systems.cart_arm.controllers.eigenstructure.paper_targets` (motor poles kept).
    n_modes, elbow_drive : keyword-only
        See :func:`systems.cart_arm.controllers.model.build_model`.
    method : {"YT", "KNV0"}, keyword-only
        The robust full-state placement (:func:`scipy.signal.place_poles`).
    check_robustness : bool, keyword-only
        Fill ``perturbation_errors`` (1 % parameter errors).
    spillover_modes : int, "auto" or None, keyword-only
        ``"auto"``: 8 for the articulated arm, None for one arm (whose
        MuJoCo loop meets the targets without it; it only reshuffles that
        loop's transient).  After the gain reduction, the freedom the poles leave minimises
        :func:`spillover_cost` on a model with this many modes per arm (the
        truncated modes seen through the pots and gauges; poles on the
        design model held exactly).  None: skipped.  On the articulated
        MuJoCo plant it keeps the truncated modes fed back through the elbow
        pot/tacho from going unstable (docs/cart_arm.md (controllers/design.py, "What the spillover
        step keeps stable")).

    Returns
    -------
    FLDesign
    """
    model = build_model(params, n_modes=n_modes, elbow_drive=elbow_drive)
    fl = build_feedback_linearization(model)
    ss = fl.linear_state_space()
    if targets is None:
        targets = paper_targets(articulated=model.articulated)
    if not isinstance(targets, PoleTargets):
        raise ValueError(f"targets must be a PoleTargets, got {type(targets).__name__}")
    ol = np.linalg.eigvals(ss.a)
    poles = target_poles(targets, ol, model.n_rigid)
    n, nr = model.n, model.n_rigid
    # Design in the measured coordinates x_m = T x (articulated: the elbow
    # potentiometer reads θ2_hinge = θ2 − ψ1'(L)ᵀ q1), where the unmeasured
    # modal rates are exactly the zero columns; G = G_m T.
    t = measured_state_matrix(model)
    t_inv = np.linalg.inv(t)
    am, bm = t @ ss.a @ t_inv, t @ ss.b
    km = place_state_feedback(am, bm, poles, method=method)
    k = km @ t
    free = np.ones(2 * n, dtype=bool)
    free[n + nr:] = False  # modal velocities: not measured (seed 004, Table 3 zeros)
    pd = pd_design(model, targets)  # acts on the pots and tachos: a gain on x_m
    cost = None
    if spillover_modes == "auto":
        spillover_modes = 8 if model.articulated else None
    if spillover_modes is not None and spillover_modes > n_modes:
        spill = spillover_cost(model, params, poles, n_modes=spillover_modes, elbow_drive=elbow_drive)
        robust = robustness_cost(model, params, poles)

        def cost(gm: np.ndarray) -> float:
            return spill(gm) + robust(gm)
    gm, _ = output_feedback_gain(am, bm, poles, free=free, k0=km, state_weights=state_weights(model),
                                 reference_gain=pd.gain, cost=cost)
    g = gm @ t
    g.setflags(write=False)
    ach = np.linalg.eigvals(ss.a - ss.b @ g)
    ferr, zerr = pole_errors(ach, poles)
    names = tuple(model.names) + tuple(f"{s}_dot" for s in model.names)
    d = FLDesign(
        params=params, model=model, fl=fl, targets=targets, target_poles=poles, open_loop_poles=ol,
        full_state_gain=k, gain=g, achieved_poles=ach, frequency_error=ferr, damping_error=zerr,
        perturbation_errors=(), state_names=names,
    )
    if check_robustness:
        d = dataclasses.replace(d, perturbation_errors=pole_shifts(d))
    return d
