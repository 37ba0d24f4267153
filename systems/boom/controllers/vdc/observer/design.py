"""Gain design of the boom observer: noise model, Riccati gain, discretisation.

:func:`design_observer` runs the named steps once (~30 ms): the modal model
and state space of :mod:`systems.boom.controllers.vdc.observer.model`, the process and measurement
noise (:func:`process_noise`, :func:`measurement_noise`, App. B eq. 7-8), the
Riccati gain in scaled units (:func:`state_scale`,
:func:`vdc.estimation.continuous_kalman_gain`, App. B eq. 9-11) and the exact
discretisation (:func:`vdc.estimation.discretise_observer`).  The result is
an :class:`ObserverDesign`; :class:`systems.boom.controllers.vdc.observer.BoomObserver` runs it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import fem
from systems.boom.params.constants import SAMPLE_TIME_S
from vdc.estimation import (
    check_positive,
    continuous_kalman_gain,
    discretise_observer,
    measurement_noise_intensity,
    process_noise_intensity,
    readonly,
    white_noise_sigma,
)
from systems.boom.controllers.vdc.observer.config import ObserverConfig
from systems.boom.controllers.vdc.observer.model import (
    BoomModalModel,
    StateLayout,
    continuous_model,
    imu_kinematics,
    input_names,
    measurement_model,
    modal_model,
    output_map,
    output_names,
    state_layout,
)

__all__ = ["ObserverDesign", "design_observer", "measurement_noise", "process_noise", "state_scale"]


@dataclass(frozen=True, eq=False)
class ObserverDesign:
    """Matrices of one observer design (arrays read-only); see the package docstring of :mod:`systems.boom.controllers.vdc.observer`.

    Continuous model ``ẋ = A x + B u + G w``, measurements
    ``y = C x + D u + v`` with ``u`` the known inputs, ``Q = G W Gᵀ`` and
    ``R`` the noise intensities, ``L`` the Riccati gain.  Discrete observer
    ``x̂_k = Φ x̂_{k-1} + Γ_prev ŵ_{k-1} + Γ_now ŵ_k`` with ``ŵ = [u, y]``
    (``Γ_now = 0`` for ZOH); outputs ``H x̂``.  ``aux`` maps ``[x̂, u]`` to
    the per-IMU quantities of the accelerometer model
    ``[φ, φ̇, φ̈, v, v̇, v̈]`` (IMU-major) followed by ``[θ̇, θ̈]``.
    """

    config: ObserverConfig
    sample_time_s: float
    boom_length_m: float
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    measurement_names: tuple[str, ...]
    output_names: tuple[str, ...]
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    q: np.ndarray
    r: np.ndarray
    gain: np.ndarray
    phi: np.ndarray
    gamma_prev: np.ndarray
    gamma_now: np.ndarray
    h: np.ndarray
    aux: np.ndarray
    static_state_per_input: np.ndarray
    frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    rayleigh: tuple[float, float]
    axial_design_accel_m_s2: float
    imu_radius_m: tuple[float, ...]
    imu_offset_m: float

    @property
    def n_states(self) -> int:
        return self.a.shape[0]

    @property
    def continuous_poles(self) -> np.ndarray:
        """Eigenvalues of ``A − L C`` (1/s)."""
        return np.linalg.eigvals(self.a - self.gain @ self.c)

    @property
    def discrete_poles(self) -> np.ndarray:
        """Eigenvalues of the discrete observer matrix ``Φ``."""
        return np.linalg.eigvals(self.phi)



def state_scale(names: tuple[str, ...] | list[str], omega: np.ndarray, slope: np.ndarray) -> np.ndarray:
    """Typical magnitude of every state, used only to condition the Riccati problem.

    1 mrad of IMU slope per mode (and ω times that for the modal rate), 1 mrad
    and 10 mrad/s for θ and θ̇, 0.1 rad/s² for θ̈, 0.01 rad/s for a bias, 10 N
    for the tip force.
    """
    typical = {"theta": 1e-3, "theta_rate": 1e-2, "theta_accel": 0.1, "tip_force": 10.0}
    out = []
    for name in names:
        if name.startswith("eta_rate_"):
            i = int(name.rsplit("_", 1)[1]) - 1
            out.append(omega[i] * 1e-3 / max(np.abs(slope[:, i]).max(), 1e-12))
        elif name.startswith("eta_"):
            i = int(name.rsplit("_", 1)[1]) - 1
            out.append(1e-3 / max(np.abs(slope[:, i]).max(), 1e-12))
        elif name.startswith("gyro_bias_"):
            out.append(1e-2)
        else:
            out.append(typical[name])
    return np.array(out)


def process_noise(modal: BoomModalModel, layout: StateLayout, config: ObserverConfig) -> np.ndarray:
    """``Q = G diag(densities²) Gᵀ`` (App. B eq. 7).

    White jerk on θ̈ (or, for ``base_model="accel"``, white θ̈ that also loads
    the modes), a white transverse acceleration on beam and tip (model error,
    loads the modes like gravity), a floor per mode, the bias random walks and
    the tip-force random walk.
    """
    cfg = config
    nx = layout.nx
    etad = layout.etad
    cols, dens = [], []
    col = np.zeros(nx)
    if layout.jerk:
        col[2] = 1.0
        dens.append(cfg.base_jerk_density)
    else:
        col[1] = 1.0
        col[etad] = modal.gam_theta
        dens.append(cfg.base_accel_density)
    cols.append(col)
    if cfg.load_accel_density_m_s2_rthz > 0.0:
        col = np.zeros(nx)
        col[etad] = modal.gam_load
        cols.append(col)
        dens.append(cfg.load_accel_density_m_s2_rthz)
    if cfg.modal_accel_density > 0.0:
        for i in range(layout.n_modes):
            col = np.zeros(nx)
            col[layout.i_etad + i] = 1.0
            cols.append(col)
            dens.append(cfg.modal_accel_density)
    for k in range(layout.n_bias):
        col = np.zeros(nx)
        col[layout.i_bias + k] = 1.0
        cols.append(col)
        dens.append(cfg.gyro_bias_walk_rad_s_rts)
    if layout.has_tip_force:
        col = np.zeros(nx)
        col[layout.i_force] = 1.0
        cols.append(col)
        dens.append(cfg.tip_force_walk_n_rts)
    return process_noise_intensity(cols, dens)


def measurement_noise(measurement_names: tuple[str, ...], config: ObserverConfig, sample_time_s: float) -> np.ndarray:
    """``R = diag(σ² T)`` from the sensor specs (App. B eq. 8).

    Encoder σ = q/√12 (white quantisation), gyro and accelerometer σ from
    their one-sided densities (:func:`vdc.estimation.white_noise_sigma`).
    """
    cfg = config
    T = sample_time_s
    sigma = {
        "theta_enc": cfg.encoder_resolution_rad / math.sqrt(12.0),
        "gyro": white_noise_sigma(cfg.gyro_noise_density_rad_s_rthz, T),
        "accel": white_noise_sigma(cfg.accel_noise_density_m_s2_rthz, T),
    }
    sig = [sigma[name if name == "theta_enc" else name.split("_", 1)[0]] for name in measurement_names]
    return measurement_noise_intensity(sig, T)


def design_observer(
    beam: fem.BeamFE,
    *,
    sample_time_s: float = SAMPLE_TIME_S,
    config: ObserverConfig | None = None,
    damping_ratios: tuple[float, float] = (0.01, 0.01),
    boom_length_m: float | None = None,
) -> ObserverDesign:
    """Build the model, solve the Riccati equation and discretise (done once).

    Parameters
    ----------
    beam : fem.BeamFE
        The controller's model of the flexible span and tip load.
    sample_time_s : float
        Control sample time T (s).
    config : ObserverConfig, optional
    damping_ratios : (float, float)
        Modal damping ratios of modes 1 and 2 (Rayleigh pair, eq. 4.35).
    boom_length_m : float, optional
        L of eq. 5.22, pivot to tip (m); default ``beam.outer_radius_m``.

    Returns
    -------
    ObserverDesign
    """
    cfg = ObserverConfig() if config is None else config
    T = check_positive("sample_time_s", sample_time_s)
    offset = 0.0 if cfg.imu_offset_m is None else float(cfg.imu_offset_m)

    # Model: modes, states, A and B, IMU kinematics, C and D, outputs H.
    modal = modal_model(beam, cfg, damping_ratios)
    layout = state_layout(cfg)
    a, b = continuous_model(modal, layout, cfg)
    aux = imu_kinematics(modal, layout, a, b)
    meas_names, c, d = measurement_model(modal, layout, cfg, aux, offset)
    h = output_map(modal, layout, c)

    # Gain: noise intensities and the filter ARE in scaled units.
    q = process_noise(modal, layout, cfg)
    r = measurement_noise(meas_names, cfg, T)
    gain = continuous_kalman_gain(a, c, q, r, state_scale(layout.names, modal.omega, modal.slope))

    # Discrete observer x̂_k = Φ x̂_{k-1} + Γ_prev ŵ_{k-1} + Γ_now ŵ_k.
    phi, gamma_prev, gamma_now = discretise_observer(a, b, c, d, gain, T, cfg.discretisation)

    # Static modal deflection per unit known input (reset at rest): ω² η = B_η u.
    static = np.zeros((layout.nx, b.shape[1]))
    static[layout.eta] = b[layout.etad] / (modal.omega**2)[:, None]
    omega, zeta = modal.omega, modal.zeta
    readonly(a, b, c, d, q, r, gain, phi, gamma_prev, gamma_now, h, aux, static, omega, zeta)
    return ObserverDesign(
        config=cfg,
        sample_time_s=T,
        boom_length_m=float(beam.outer_radius_m if boom_length_m is None else boom_length_m),
        state_names=layout.names,
        input_names=input_names(cfg),
        measurement_names=meas_names,
        output_names=output_names(modal.n_imu),
        a=a,
        b=b,
        c=c,
        d=d,
        q=q,
        r=r,
        gain=gain,
        phi=phi,
        gamma_prev=gamma_prev,
        gamma_now=gamma_now,
        h=h,
        aux=aux,
        static_state_per_input=static,
        frequencies_hz=omega / (2.0 * math.pi),
        damping_ratios=zeta,
        rayleigh=modal.rayleigh,
        axial_design_accel_m_s2=modal.axial_design_accel_m_s2,
        imu_radius_m=modal.imu_radius_m,
        imu_offset_m=offset,
    )
