"""The observer's model of the boom: FE beam reduced to modes, and its state space.

The flexible span is the clamped Euler-Bernoulli beam of :mod:`fem` in the
frame rotating with the boom link; :func:`modal_model` reduces it (with the
P-δ softening of the axial gravity load, :func:`geometric_stiffness`) to its
first clamped-free modes, and the functions below lay out the observer's
state vector (:func:`state_layout`) and build the continuous model
``ẋ = A x + B u`` (:func:`continuous_model`), the per-IMU kinematics
(:func:`imu_kinematics`), the measurement model ``y = C x + D u``
(:func:`measurement_model`) and the output map ``H`` (:func:`output_map`).
The noise model and the gain are in :mod:`systems.boom.controllers.vdc.observer.design`; the reasoning
behind every choice is in the package docstring of :mod:`systems.boom.controllers.vdc.observer`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import fem
from vdc.estimation import modal_truncation
from systems.boom.controllers.vdc.observer.config import ObserverConfig

__all__ = [
    "BoomModalModel",
    "StateLayout",
    "continuous_model",
    "geometric_stiffness",
    "imu_kinematics",
    "input_names",
    "measurement_model",
    "modal_model",
    "output_map",
    "output_names",
    "state_layout",
]


def geometric_stiffness(model: fem.FEModel) -> np.ndarray:
    """Geometric stiffness of the axial gravity load per unit axial acceleration.

    An axial acceleration ``a`` toward the clamp (``g sin θ`` for the lifted
    boom) compresses the span with ``N(x) = a (m_tip + ρ (l − x))``; the
    potential ``−½ ∫ N w'² dx`` gives ``K_eff = K − a K_G`` with
    ``K_G = ∫ (m_tip + ρ (l − x)) Φ'ᵀ Φ' dx``, integrated exactly per element
    (3-point Gauss).  Over the flexible partition ``[v1, φ1, ..., vN, φN]``
    (kg/m, kg, kg m).
    """
    beam = model.beam
    n = model.n_elements
    h = model.element_length_m
    rho, span, m_tip = beam.mass_per_length_kg_m, beam.length_m, beam.tip_mass_kg
    xg, wg = np.polynomial.legendre.leggauss(3)
    kg = np.zeros((2 * n + 2, 2 * n + 2))
    for i in range(n):
        ke = np.zeros((4, 4))
        for sj, wj in zip(0.5 * (xg + 1.0), 0.5 * wg):
            dphi = np.array(
                [
                    (6.0 * sj * sj - 6.0 * sj) / h,
                    1.0 - 4.0 * sj + 3.0 * sj * sj,
                    (6.0 * sj - 6.0 * sj * sj) / h,
                    3.0 * sj * sj - 2.0 * sj,
                ]
            )
            ke += (wj * h * (m_tip + rho * (span - (i + sj) * h))) * np.outer(dphi, dphi)
        kg[2 * i : 2 * i + 4, 2 * i : 2 * i + 4] += ke
    return kg[2:, 2:]




@dataclass(frozen=True, eq=False)
class BoomModalModel:
    """The observer's beam reduced to its first modes (arrays in modal coordinates η).

    Modal equations ``η̈ + 2ζω η̇ + ω² η = Γ_θ θ̈ + Γ_grav u₁ + Γ_pd u₂ (+ Γ_tip F)``
    with ``u₁ = g cos θ`` and ``u₂ = g cos θ · (g sin θ − s_d)``.

    Attributes
    ----------
    fe : fem.FEModel
        The assembled FE beam.
    omega : ndarray, shape (n_modes,)
        Natural frequencies of the P-δ-softened beam at the design angle (rad/s).
    shapes : ndarray, shape (n_flexible, n_modes)
        Mass-normalised mode shapes, tip deflection positive.
    zeta : ndarray, shape (n_modes,)
        Modal damping ratios of the Rayleigh pair ``rayleigh``.
    rayleigh : (float, float)
        Rayleigh coefficients (α, β) fitted at the linear beam's modes 1-2.
    axial_design_accel_m_s2 : float
        ``s_d = g sin θ_d`` (0 without axial gravity).
    gam_theta, gam_grav, gam_pd, gam_load, gam_tip : ndarray, shape (n_modes,)
        Modal loads per unit θ̈, per unit ``g cos θ``, per unit
        ``g cos θ (g sin θ − s_d)``, per unit transverse acceleration and per
        N at the tip.
    slope, defl : ndarray, shape (n_imu, n_modes)
        Slope and deflection of every mode at every IMU node.
    imu_radius_m : tuple of float
        Distance of every IMU node from the pivot (m).
    """

    fe: fem.FEModel
    omega: np.ndarray
    shapes: np.ndarray
    zeta: np.ndarray
    rayleigh: tuple[float, float]
    axial_design_accel_m_s2: float
    gam_theta: np.ndarray
    gam_grav: np.ndarray
    gam_pd: np.ndarray
    gam_load: np.ndarray
    gam_tip: np.ndarray
    slope: np.ndarray
    defl: np.ndarray
    imu_radius_m: tuple[float, ...]

    @property
    def n_modes(self) -> int:
        return len(self.omega)

    @property
    def n_imu(self) -> int:
        return len(self.imu_radius_m)


def modal_model(
    beam: fem.BeamFE,
    config: ObserverConfig,
    damping_ratios: tuple[float, float],
) -> BoomModalModel:
    """Assemble the FE beam, soften it by the axial gravity at θ_d and keep the first modes.

    Parameters
    ----------
    beam : fem.BeamFE
        The controller's model of the flexible span and tip load.
    config : ObserverConfig
        Mesh, modes, IMU nodes, axial gravity.
    damping_ratios : (float, float)
        Modal damping ratios of modes 1 and 2 (Rayleigh pair, eq. 4.35).

    Raises
    ------
    ValueError
        If the axial gravity load buckles the beam (no positive stiffness left).
    """
    cfg = config
    g = float(cfg.gravity_m_s2)
    model = fem.assemble(beam, cfg.n_elements)
    m_qq, k_qq = np.array(model.m_qq), np.array(model.k_qq)
    r_unit = np.array(model.unit_load_kg)
    e_tip = np.zeros(model.n_flexible)
    e_tip[model.tip_deflection_index] = 1.0

    # Rayleigh pair from the linear beam's modes 1-2 (as the plant's tuning),
    # so that observer and plant damp the same way whatever the P-δ softening.
    lin = fem.modal_analysis(model, n_modes=2)
    alpha, beta = fem.rayleigh_coefficients(float(lin.omega_rad_s[0]), float(lin.omega_rad_s[1]), *damping_ratios)
    if cfg.axial_gravity:
        k_geo = geometric_stiffness(model)
        s_d = g * math.sin(cfg.axial_design_angle_rad)
        k_d = k_qq - s_d * k_geo
    else:
        k_geo, s_d, k_d = np.zeros_like(k_qq), 0.0, k_qq
    try:
        _, omega, shapes = modal_truncation(k_d, m_qq, cfg.n_modes, sign_dof=model.tip_deflection_index)
    except ValueError:
        raise ValueError("the axial gravity load buckles the observer's beam model") from None
    zeta = fem.modal_damping_ratios(omega, alpha, beta)

    nodes = cfg.imu_nodes
    return BoomModalModel(
        fe=model,
        omega=omega,
        shapes=shapes,
        zeta=zeta,
        rayleigh=(float(alpha), float(beta)),
        axial_design_accel_m_s2=s_d,
        gam_theta=shapes.T @ (-np.array(model.m_qtheta)),
        gam_grav=shapes.T @ (-r_unit),
        gam_pd=shapes.T @ (-(k_geo @ np.linalg.solve(k_d, r_unit))),
        gam_load=shapes.T @ r_unit,
        gam_tip=shapes.T @ e_tip,
        slope=np.array([shapes[model.dof_index(k, "slope")] for k in nodes]),
        defl=np.array([shapes[model.dof_index(k, "deflection")] for k in nodes]),
        imu_radius_m=tuple(float(model.node_radius_m[k]) for k in nodes),
    )


# -- state space ---------------------------------------------------------------------


@dataclass(frozen=True)
class StateLayout:
    """Order of the observer's states ``[θ, θ̇, (θ̈), η, η̇, biases, (tip force)]``.

    Attributes
    ----------
    names : tuple of str
        State names (``"theta"``, ``"theta_rate"``, ``"theta_accel"``,
        ``"eta_i"``, ``"eta_rate_i"``, ``"gyro_bias_k"``, ``"tip_force"``).
    jerk : bool
        θ̈ is a state (``base_model="jerk"``).
    i_eta, i_etad, i_bias, i_force : int
        Index of the first η, η̇, bias and of the tip-force state (the latter
        two point past the end when absent).
    n_modes, n_bias : int
    has_tip_force : bool
    """

    names: tuple[str, ...]
    jerk: bool
    i_eta: int
    i_etad: int
    i_bias: int
    i_force: int
    n_modes: int
    n_bias: int
    has_tip_force: bool

    @property
    def nx(self) -> int:
        return len(self.names)

    @property
    def eta(self) -> slice:
        return slice(self.i_eta, self.i_eta + self.n_modes)

    @property
    def etad(self) -> slice:
        return slice(self.i_etad, self.i_etad + self.n_modes)


def state_layout(config: ObserverConfig) -> StateLayout:
    """State order for ``config`` (formulation (a) of the package docstring)."""
    cfg = config
    nm = cfg.n_modes
    n_imu = len(cfg.imu_nodes)
    jerk = cfg.base_model == "jerk"
    names = ["theta", "theta_rate"] + (["theta_accel"] if jerk else [])
    i_eta = len(names)
    names += [f"eta_{i + 1}" for i in range(nm)]
    i_etad = len(names)
    names += [f"eta_rate_{i + 1}" for i in range(nm)]
    i_bias = len(names)
    n_bias = n_imu if cfg.gyro_bias else 0
    names += [f"gyro_bias_{k + 1}" for k in range(n_bias)]
    i_force = len(names)
    names += ["tip_force"] if cfg.has_tip_force else []
    return StateLayout(
        names=tuple(names),
        jerk=jerk,
        i_eta=i_eta,
        i_etad=i_etad,
        i_bias=i_bias,
        i_force=i_force,
        n_modes=nm,
        n_bias=n_bias,
        has_tip_force=cfg.has_tip_force,
    )


def input_names(config: ObserverConfig) -> tuple[str, ...]:
    """Known inputs: ``g cos θ`` and, with axial gravity, the P-δ term ``g cos θ (g sin θ − s_d)``."""
    return ("g_cos_theta",) + (("pdelta",) if config.axial_gravity else ())


def continuous_model(
    modal: BoomModalModel, layout: StateLayout, config: ObserverConfig
) -> tuple[np.ndarray, np.ndarray]:
    """``A`` and ``B`` of ``ẋ = A x + B u`` (rigid-angle chain and modal oscillators)."""
    nx, nm = layout.nx, layout.n_modes
    eta, etad = layout.eta, layout.etad
    nu = len(input_names(config))
    omega, zeta = modal.omega, modal.zeta
    a = np.zeros((nx, nx))
    b = np.zeros((nx, nu))
    a[0, 1] = 1.0
    if layout.jerk:
        a[1, 2] = 1.0
        a[etad, 2] = modal.gam_theta
    a[eta, etad] = np.eye(nm)
    a[etad, eta] = -np.diag(omega**2)
    a[etad, etad] = -np.diag(2.0 * zeta * omega)
    if layout.has_tip_force:
        a[etad, layout.i_force] = modal.gam_tip
    b[etad, 0] = modal.gam_grav
    if config.axial_gravity:
        b[etad, 1] = modal.gam_pd
    return a, b


def imu_kinematics(modal: BoomModalModel, layout: StateLayout, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Map of ``[x, u]`` to ``[φ, φ̇, φ̈, v, v̇, v̈]`` per IMU (IMU-major), then ``[θ̇, θ̈]``.

    The accelerometer model (linear part here, remainder in
    :class:`systems.boom.controllers.vdc.observer.BoomObserver`) is written in these quantities.
    """
    nx, nu = b.shape
    etad, eta = layout.etad, layout.eta
    slope, defl = modal.slope, modal.defl
    n_imu = modal.n_imu
    acc_rows = np.hstack([a[etad], b[etad]])  # η̈ = acc_rows @ [x, u]
    aux = np.zeros((6 * n_imu + 2, nx + nu))
    for k in range(n_imu):
        aux[6 * k, eta] = slope[k]
        aux[6 * k + 1, etad] = slope[k]
        aux[6 * k + 2] = slope[k] @ acc_rows
        aux[6 * k + 3, eta] = defl[k]
        aux[6 * k + 4, etad] = defl[k]
        aux[6 * k + 5] = defl[k] @ acc_rows
    aux[6 * n_imu, 1] = 1.0
    if layout.jerk:
        aux[6 * n_imu + 1, 2] = 1.0
    return aux


def measurement_model(
    modal: BoomModalModel,
    layout: StateLayout,
    config: ObserverConfig,
    aux: np.ndarray,
    imu_offset_m: float,
) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
    """Names, ``C`` and ``D`` of ``y = C x + D u``.

    ``θ_enc = θ``; ``gyro_k = θ̇ + φ̇_k (+ b_k)``; with the accelerometers,
    their (along, transverse) specific force linearised at θ_d, φ = 0 (the
    rest is the remainder the observer subtracts every step, see
    :meth:`systems.boom.controllers.vdc.observer.BoomObserver.update`).
    """
    cfg = config
    nx = layout.nx
    nu = aux.shape[1] - nx
    etad = layout.etad
    n_imu = modal.n_imu
    g = float(cfg.gravity_m_s2)
    meas_names = ["theta_enc"] + [f"gyro_{k + 1}" for k in range(n_imu)]
    rows_c = [np.eye(1, nx, 0)[0]]
    rows_d = [np.zeros(nu)]
    for k in range(n_imu):
        row = np.zeros(nx)
        row[1] = 1.0
        row[etad] = modal.slope[k]
        if layout.n_bias:
            row[layout.i_bias + k] = 1.0
        rows_c.append(row)
        rows_d.append(np.zeros(nu))
    if cfg.use_accelerometers:
        sa, ca = math.sin(cfg.axial_design_angle_rad), math.cos(cfg.axial_design_angle_rad)
        offset = imu_offset_m
        for k in range(n_imu):
            phi_row = aux[6 * k, :]
            phidd_row = aux[6 * k + 2, :]
            vdd_row = aux[6 * k + 5, :]
            thdd_row = aux[6 * n_imu + 1, :]
            along = g * ca * phi_row - offset * (thdd_row + phidd_row)
            trans = -g * sa * phi_row + modal.imu_radius_m[k] * thdd_row + vdd_row
            trans = trans.copy()
            trans[nx + 0] += 1.0  # + g cos θ (input 0)
            for row, nm_ in ((along, "along"), (trans, "trans")):
                rows_c.append(row[:nx])
                rows_d.append(row[nx:])
                meas_names.append(f"accel_{k + 1}_{nm_}")
    return tuple(meas_names), np.array(rows_c), np.array(rows_d)


def output_names(n_imu: int) -> tuple[str, ...]:
    """Rows of the output map, in the field order of :class:`systems.boom.controllers.vdc.observer.ObserverEstimate`."""
    names = [
        "tip_deflection_m",
        "tip_slope_rad",
        "tip_deflection_rate_m_s",
        "tip_slope_rate_rad_s",
        "theta_rad",
        "theta_rate_rad_s",
        "theta_accel_rad_s2",
    ]
    names += [f"gyro_{k + 1}_rad_s" for k in range(n_imu)]
    names += [f"gyro_bias_{k + 1}_rad_s" for k in range(n_imu)]
    names += ["tip_force_n"]
    return tuple(names)


def output_map(modal: BoomModalModel, layout: StateLayout, c: np.ndarray) -> np.ndarray:
    """``H`` of the outputs ``H x̂`` (rows :func:`output_names`).

    The gyro rows are the gyro measurement rows of ``c`` without the bias:
    the bias-free prediction θ̇ + φ̇_k the thesis compares with the gyros.
    """
    n_imu = modal.n_imu
    fe = modal.fe
    eta, etad = layout.eta, layout.etad
    shapes = modal.shapes
    h = np.zeros((len(output_names(n_imu)), layout.nx))
    h[0, eta] = shapes[fe.tip_deflection_index]
    h[1, eta] = shapes[fe.tip_slope_index]
    h[2, etad] = shapes[fe.tip_deflection_index]
    h[3, etad] = shapes[fe.tip_slope_index]
    h[4, 0] = 1.0
    h[5, 1] = 1.0
    if layout.jerk:
        h[6, 2] = 1.0
    for k in range(n_imu):
        h[7 + k] = c[1 + k]
        if layout.n_bias:
            h[7 + k, layout.i_bias + k] = 0.0
            h[7 + n_imu + k, layout.i_bias + k] = 1.0
    if layout.has_tip_force:
        h[7 + 2 * n_imu, layout.i_force] = 1.0
    return h
