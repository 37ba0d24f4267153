"""Running the boom observer: :class:`BoomObserver` and its :class:`ObserverEstimate`.

The design (:func:`systems.boom.controllers.vdc.observer.design.design_observer`) is done once; here
every 2 ms sample is one precomputed matrix-vector product (plus, with the
accelerometers, the nonlinear remainder of their model evaluated at the
model's one-step prediction).

One sample is :func:`observer_update`, a plain function (numba-compilable,
:mod:`vdc.jit`) over the observer's constants and
state as float vectors (:attr:`BoomObserver.p`, :attr:`BoomObserver.s`,
layouts in :func:`pack_design`); the matrix-vector products are ``np.dot``
into preallocated parts of ``s`` (BLAS dgemv in both paths).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

import fem
from systems.boom.params.constants import SAMPLE_TIME_S
from vdc.estimation import zoh_transition
from systems.boom.measurements import Measurements
from systems.boom.controllers.vdc.observer.config import ObserverConfig
from systems.boom.controllers.vdc.observer.design import ObserverDesign, design_observer

if TYPE_CHECKING:  # pragma: no cover - typing only
    from systems.boom.params import BoomParams, ClosedChainGeometry

__all__ = ["BoomObserver", "ObserverEstimate", "observer_fill", "observer_update", "pack_design"]


@dataclass(frozen=True, slots=True)
class ObserverEstimate:
    """One observer output (SI units, thesis sign conventions).

    Attributes
    ----------
    t_s : float
        Time stamp of the measurement used (s).
    tip_deflection_m : float
        y_t of eq. 5.22: transverse tip deflection relative to the undeformed
        line through the clamp at angle θ, positive in the lifting direction.
    tip_slope_rad : float
        Tip slope relative to that line, φ_t (rad).
    tip_deflection_rate_m_s, tip_slope_rate_rad_s : float
        ẏ_t, φ̇_t (rotating frame).
    theta_rad, theta_rate_rad_s, theta_accel_rad_s2 : float
        Filtered rigid boom angle, rate and acceleration (θ̈ is 0 for
        ``base_model="accel"``).
    gyro_rad_s : tuple of float
        Predicted bias-free absolute gyro rates θ̇ + φ̇_k.
    gyro_bias_rad_s : tuple of float
        Estimated gyro biases (0 if not estimated).
    tip_force_n : float
        Estimated tip-force disturbance, positive lifting (0 if not estimated).
    """

    t_s: float
    tip_deflection_m: float
    tip_slope_rad: float
    tip_deflection_rate_m_s: float
    tip_slope_rate_rad_s: float
    theta_rad: float
    theta_rate_rad_s: float
    theta_accel_rad_s2: float
    gyro_rad_s: tuple[float, ...]
    gyro_bias_rad_s: tuple[float, ...]
    tip_force_n: float


# Header of the constants vector p (pack_design): states, gravity inputs (1 or 2), ŵ entries (inputs and
# measurements), IMUs, accelerometers used (0/1), g (m/s²), g sin θ_d (m/s²), rows, columns and offset
# of M, of the accelerometer model (0 × 0 without), offset of the IMU constants (radius, height, g cos θ_d,
# g sin θ_d per IMU), offsets in s of the scratch: the accelerometer model's input and output, M v; len(s).
(P_NX, P_NU, P_NW, P_NIMU, P_ACC, P_G, P_SD, P_M_ROWS, P_M_COLS, P_M_OFF, P_AUX_ROWS, P_AUX_COLS, P_AUX_OFF,
 P_IMU_OFF, P_S_AV, P_S_AUXOUT, P_S_MOUT, P_S_LEN) = range(18)
P_HDR = 18


def pack_design(design: ObserverDesign, sample_time_s: float) -> tuple[np.ndarray, int]:
    """The observer's constants as one float vector, and the length of its state vector.

    ``p`` = header (:data:`P_HDR` entries: dimensions, g, the axial design
    acceleration, offsets), ``M`` (row-major: ``[x̂_k; outputs_k] = M
    [x̂_{k-1}; ŵ_{k-1}; ŵ_k]``), the accelerometer model folded with the
    model's one-step prediction (row-major, empty without accelerometers)
    and ``(radius, height, g cos θ_d, g sin θ_d)`` per IMU.  ``s`` =
    ``[x̂_{k-1}; ŵ_{k-1}; ŵ_k]`` then scratch (the accelerometer model's
    input and output, ``M v``).
    """
    cfg = design.config
    nx = design.n_states
    nu = design.b.shape[1]
    nw = nu + design.c.shape[0]
    n_imu = len(cfg.imu_fractions)
    g = float(cfg.gravity_m_s2)
    s_mat = np.hstack([design.phi, design.gamma_prev, design.gamma_now])
    m = np.ascontiguousarray(np.vstack([s_mat, design.h @ s_mat]))
    if cfg.use_accelerometers:
        # Accelerometer-model quantities at t_k from x̂_{k-1} and u_k: the model's own one-step
        # prediction (exact ZOH of A, B) folded in.
        a_d, b_d = zoh_transition(design.a, design.b, sample_time_s)
        ax, au = design.aux[:, :nx], design.aux[:, nx:]
        aux = np.ascontiguousarray(np.hstack([ax @ a_d, ax @ b_d + au]))
        ca = math.cos(cfg.axial_design_angle_rad) * g
        sa = math.sin(cfg.axial_design_angle_rad) * g
        imu = np.array([(r, design.imu_offset_m, ca, sa) for r in design.imu_radius_m], dtype=float).ravel()
    else:
        aux = np.zeros((0, 0))
        imu = np.zeros(0)
    nv = nx + 2 * nw
    hdr = np.zeros(P_HDR)
    hdr[P_NX], hdr[P_NU], hdr[P_NW], hdr[P_NIMU] = nx, nu, nw, n_imu
    hdr[P_ACC] = 1.0 if cfg.use_accelerometers else 0.0
    hdr[P_G] = g
    hdr[P_SD] = design.axial_design_accel_m_s2
    hdr[P_M_ROWS], hdr[P_M_COLS] = m.shape
    hdr[P_M_OFF] = P_HDR
    hdr[P_AUX_ROWS], hdr[P_AUX_COLS] = aux.shape
    hdr[P_AUX_OFF] = P_HDR + m.size
    hdr[P_IMU_OFF] = P_HDR + m.size + aux.size
    hdr[P_S_AV] = nv
    hdr[P_S_AUXOUT] = nv + nx + nu
    hdr[P_S_MOUT] = nv + nx + nu + aux.shape[0]
    hdr[P_S_LEN] = nv + nx + nu + aux.shape[0] + m.shape[0]
    return np.concatenate([hdr, m.ravel(), aux.ravel(), imu]), int(hdr[P_S_LEN])


def observer_fill(p, s, w, j, x_prev, theta, gyro, accel):
    """Write ŵ_k = [u, θ_enc, gyros, accelerometer pseudo-measurements] at ``w[j:]``.

    ``gyro``: the IMUs' rates (rad/s); ``accel``: their (along, transverse)
    specific forces, flattened (m/s²), read only with the accelerometers;
    ``x_prev``: x̂_{k-1} (the model's one-step prediction is taken from it);
    ``s``: the state vector, whose scratch holds the accelerometer model.
    """
    nx = int(p[P_NX])
    nu = int(p[P_NU])
    n = int(p[P_NIMU])
    g = p[P_G]
    th = theta
    ct = math.cos(th)
    u = g * ct
    w[j] = u
    if nu == 2:
        w[j + 1] = u * (g * math.sin(th) - p[P_SD])
    i = j + nu
    w[i] = th
    for k in range(n):
        w[i + 1 + k] = gyro[k]
    if p[P_ACC] == 0.0:
        return
    r = int(p[P_AUX_ROWS])
    c = int(p[P_AUX_COLS])
    o = int(p[P_AUX_OFF])
    j_av = int(p[P_S_AV])
    j_q = int(p[P_S_AUXOUT])
    av = s[j_av:j_av + nx + nu]
    for m in range(nx):
        av[m] = x_prev[m]
    for m in range(nu):
        av[nx + m] = w[j + m]
    q = s[j_q:j_q + r]
    np.dot(p[o:o + r * c].reshape((r, c)), av, q)
    thd = q[6 * n]
    thdd = q[6 * n + 1]
    i += 1 + n
    imu = int(p[P_IMU_OFF])
    for k in range(n):
        radius = p[imu + 4 * k]
        dz = p[imu + 4 * k + 1]
        ca = p[imu + 4 * k + 2]
        sa = p[imu + 4 * k + 3]
        phi = q[6 * k]
        phid = q[6 * k + 1]
        v = q[6 * k + 3]
        vd = q[6 * k + 4]
        vdd = q[6 * k + 5]
        psi = th + phi
        sp = math.sin(phi)
        acc_t = radius * thdd + vdd
        cen = radius * thd * thd
        # remainder = full model − linear part (see model.measurement_model)
        n_along = g * math.sin(psi) - ca * phi + acc_t * sp - cen - 2.0 * vd * thd - v * thdd
        psid = thd + phid
        n_trans = (
            g * (math.cos(psi) - ct)
            + sa * phi
            + acc_t * (math.cos(phi) - 1.0)
            + cen * sp
            - dz * psid * psid
            - v * thd * thd
        )
        w[i + 2 * k] = accel[2 * k] - n_along
        w[i + 2 * k + 1] = accel[2 * k + 1] - n_trans


def observer_update(p, s, theta, gyro, accel, out):
    """Advance one sample (``s`` in place) and write the estimate's floats (``ObserverEstimate`` after
    ``t_s``, the tuples flattened) to ``out``; see :func:`observer_fill` for the measurement."""
    nx = int(p[P_NX])
    nw = int(p[P_NW])
    k = nx + nw
    observer_fill(p, s, s, k, s[:nx], theta, gyro, accel)
    r = int(p[P_M_ROWS])
    c = int(p[P_M_COLS])
    o = int(p[P_M_OFF])
    j_o = int(p[P_S_MOUT])
    mo = s[j_o:j_o + r]
    np.dot(p[o:o + r * c].reshape((r, c)), s[:c], mo)
    for m in range(nx):
        s[m] = mo[m]
    for m in range(nx, k):
        s[m] = s[m + nw]
    for m in range(r - nx):
        out[m] = mo[nx + m]


class BoomObserver:
    """Discrete observer of the boom's tip deflection, one :meth:`update` per sample.

    Build with :meth:`from_params` (or from a :class:`ObserverDesign`); call
    :meth:`reset` with the first sample, then :meth:`update` every sample
    (:func:`observer_update` on :attr:`p`, :attr:`s`; the controller
    keeps them inside its own, :meth:`bind`).
    """

    __slots__ = ("design", "sample_time_s", "p", "s", "_out", "_nx", "_nw", "_nu", "_n_imu", "_last")

    def __init__(self, design: ObserverDesign) -> None:
        self.design = design
        self.sample_time_s = design.sample_time_s
        cfg = design.config
        nx = design.n_states
        nu = design.b.shape[1]
        nw = nu + design.c.shape[0]
        self._nx, self._nu, self._nw = nx, nu, nw
        self._n_imu = len(cfg.imu_fractions)
        #: The constants and the state of :func:`observer_update` (:func:`pack_design`).
        self.p, n_s = pack_design(design, self.sample_time_s)
        self.s = np.zeros(n_s)
        self._out = np.zeros(int(self.p[P_M_ROWS]) - nx)
        self._last: ObserverEstimate | None = None

    @property
    def _m(self) -> np.ndarray:
        """``M`` of ``[x̂_k; outputs_k] = M [x̂_{k-1}; ŵ_{k-1}; ŵ_k]`` (a view of :attr:`p`)."""
        r, c, o = (int(self.p[i]) for i in (P_M_ROWS, P_M_COLS, P_M_OFF))
        return self.p[o:o + r * c].reshape((r, c))

    def bind(self, p: np.ndarray, s: np.ndarray) -> None:
        """Keep the constants and the state in ``p``, ``s`` (views into a controller's vectors, same lengths)."""
        p[:] = self.p
        s[:] = self.s
        self.p, self.s = p, s

    def load_design(self, design: ObserverDesign) -> None:
        """Run another design of the same layout (e.g. for another tip load) in the same vectors."""
        p, n_s = pack_design(design, self.sample_time_s)
        if p.size != self.p.size or n_s != self.s.size or design.config.imu_fractions != self.design.config.imu_fractions:
            raise ValueError("the new design's layout differs from the present one's")
        self.design = design
        self.p[:] = p
        self._last = None

    @classmethod
    def from_params(
        cls,
        boom: "BoomParams",
        geometry: "ClosedChainGeometry",
        *,
        sample_time_s: float = SAMPLE_TIME_S,
        config: ObserverConfig | None = None,
    ) -> "BoomObserver":
        """Observer for the controller's model of the boom.

        ``boom`` and ``geometry`` are the controller's assumptions (e.g. its
        nominal tip load), not the plant's.  ``config.imu_offset_m=None``
        puts the accelerometers on the section's top face.
        """
        cfg = ObserverConfig() if config is None else config
        if cfg.imu_offset_m is None:
            cfg = dataclasses.replace(cfg, imu_offset_m=0.5 * boom.section.outer_m)
        design = design_observer(
            fem.BeamFE.from_boom(boom, geometry),
            sample_time_s=sample_time_s,
            config=cfg,
            damping_ratios=tuple(boom.damping_ratios),
            boom_length_m=boom.total_length_m,
        )
        return cls(design)

    # -- state -----------------------------------------------------------------------
    @property
    def state(self) -> np.ndarray:
        """Copy of x̂ (order: ``design.state_names``)."""
        return self.s[: self._nx].copy()

    @property
    def estimate(self) -> ObserverEstimate | None:
        """The last estimate (None before :meth:`reset`)."""
        return self._last

    def tip_arc_m(self, est: ObserverEstimate | None = None) -> float:
        """Arc approximation of the tip position, p = L θ + y_t (eq. 5.22) (m)."""
        e = self._last if est is None else est
        if e is None:
            raise RuntimeError("the observer has not been reset")
        return self.design.boom_length_m * e.theta_rad + e.tip_deflection_m

    # -- sample handling ---------------------------------------------------------------
    def _inputs(self, meas: Measurements) -> tuple[np.ndarray, np.ndarray]:
        """The gyro rates and the flattened accelerometer readings of ``meas`` (checked)."""
        n = self._n_imu
        gyro = meas.gyro_rad_s
        if len(gyro) != n:
            raise ValueError(f"expected {n} gyro rates, got {len(gyro)}")
        if self.p[P_ACC] == 0.0:
            return np.asarray(gyro, dtype=float), _NO_ACCEL
        acc = meas.accel_m_s2
        if len(acc) != n:
            raise ValueError(f"expected {n} accelerometer readings, got {len(acc)}")
        return np.asarray(gyro, dtype=float), np.asarray(acc, dtype=float).ravel()

    def _fill(self, w: np.ndarray, j: int, meas: Measurements, x_prev: np.ndarray) -> None:
        """Write ŵ_k = [u, θ_enc, gyros, accelerometer pseudo-measurements] at w[j:] (:func:`observer_fill`)."""
        gyro, acc = self._inputs(meas)
        observer_fill(self.p, self.s, w, j, x_prev, meas.theta_rad, gyro, acc)

    def _make(self, t: float, o: list[float]) -> ObserverEstimate:
        n = self._n_imu
        return ObserverEstimate(
            t, o[0], o[1], o[2], o[3], o[4], o[5], o[6],
            tuple(o[7 : 7 + n]), tuple(o[7 + n : 7 + 2 * n]), o[7 + 2 * n],
        )

    def reset(
        self,
        meas: Measurements,
        *,
        at_rest: bool = True,
        state: np.ndarray | None = None,
        gyro_bias_rad_s=None,
    ) -> ObserverEstimate:
        """Initialise from the first sample and return its estimate.

        ``at_rest`` (default): θ̂ = θ_enc, zero rates, the model's static
        deflection under the known gravity inputs and, if estimated, the
        biases set to the gyro readings (at rest a gyro reads its bias plus
        noise).  ``at_rest=False``: undeformed beam, zero biases.  ``state``:
        x̂ given explicitly (order ``design.state_names``).  ``gyro_bias_rad_s``
        (with ``at_rest``): start the biases there instead (e.g. a previous
        observer's estimates, :class:`systems.boom.controllers.vdc.observer.load.LoadAwareObserver`).
        """
        d = self.design
        nx, nw = self._nx, self._nw
        w = np.zeros(nw)
        x = np.zeros(nx)
        x[0] = meas.theta_rad
        self._fill(w, 0, meas, x)  # inputs (the accelerometer part is redone below)
        if state is not None:
            x = np.array(state, dtype=float)
            if x.shape != (nx,) or not np.all(np.isfinite(x)):
                raise ValueError(f"state must be a finite array of shape ({nx},)")
        elif at_rest:
            x += d.static_state_per_input @ w[: self._nu]
            if d.config.gyro_bias:
                i_b = d.state_names.index("gyro_bias_1")
                x[i_b : i_b + self._n_imu] = meas.gyro_rad_s if gyro_bias_rad_s is None else gyro_bias_rad_s
        self._fill(w, 0, meas, x)
        self.s[:] = 0.0
        self.s[:nx] = x
        self.s[nx : nx + nw] = w
        self._last = self._make(meas.t_s, (d.h @ x).tolist())
        return self._last

    def static_state(self, meas: Measurements) -> np.ndarray:
        """x̂ of the boom at rest at ``meas``'s encoder angle: θ, zero rates, the static modes, zero biases."""
        d = self.design
        w = np.zeros(self._nw)
        x = np.zeros(self._nx)
        x[0] = meas.theta_rad
        self._fill(w, 0, meas, x)
        return x + d.static_state_per_input @ w[: self._nu]

    def update(self, meas: Measurements) -> ObserverEstimate:
        """Advance one sample with ``meas`` and return the new estimate (:func:`observer_update`)."""
        if self._last is None:
            return self.reset(meas)
        gyro, acc = self._inputs(meas)
        observer_update(self.p, self.s, meas.theta_rad, gyro, acc, self._out)
        self._last = est = self._make(meas.t_s, self._out.tolist())
        return est


_NO_ACCEL = np.zeros(0)
