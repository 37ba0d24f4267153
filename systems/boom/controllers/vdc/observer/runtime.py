"""Running the boom observer: :class:`BoomObserver` and its :class:`ObserverEstimate`.

The design (:func:`systems.boom.controllers.vdc.observer.design.design_observer`) is done once; here
every 2 ms sample is one precomputed matrix-vector product (plus, with the
accelerometers, the nonlinear remainder of their model evaluated at the
model's one-step prediction).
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

__all__ = ["BoomObserver", "ObserverEstimate"]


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


class BoomObserver:
    """Discrete observer of the boom's tip deflection, one :meth:`update` per sample.

    Build with :meth:`from_params` (or from a :class:`ObserverDesign`); call
    :meth:`reset` with the first sample, then :meth:`update` every sample.
    """

    __slots__ = (
        "design",
        "sample_time_s",
        "_m",
        "_v",
        "_out",
        "_nx",
        "_nw",
        "_nu",
        "_n_imu",
        "_g",
        "_sd",
        "_acc",
        "_aux",
        "_auxv",
        "_auxout",
        "_imu",
        "_last",
    )

    def __init__(self, design: ObserverDesign) -> None:
        self.design = design
        self.sample_time_s = design.sample_time_s
        cfg = design.config
        nx = design.n_states
        nu = design.b.shape[1]
        nw = nu + design.c.shape[0]
        self._nx, self._nu, self._nw = nx, nu, nw
        self._n_imu = len(cfg.imu_fractions)
        self._g = float(cfg.gravity_m_s2)
        self._sd = design.axial_design_accel_m_s2
        # [x̂_k; outputs_k] = M [x̂_{k-1}; ŵ_{k-1}; ŵ_k]
        s = np.hstack([design.phi, design.gamma_prev, design.gamma_now])
        self._m = np.ascontiguousarray(np.vstack([s, design.h @ s]))
        self._v = np.zeros(nx + 2 * nw)
        self._out = np.zeros(self._m.shape[0])
        self._acc = cfg.use_accelerometers
        if self._acc:
            # Accelerometer-model quantities at t_k from x̂_{k-1} and u_k: the
            # model's own one-step prediction (exact ZOH of A, B) folded in.
            a_d, b_d = zoh_transition(design.a, design.b, self.sample_time_s)
            ax, au = design.aux[:, :nx], design.aux[:, nx:]
            self._aux = np.ascontiguousarray(np.hstack([ax @ a_d, ax @ b_d + au]))
            self._auxv = np.zeros(nx + nu)
            self._auxout = np.zeros(self._aux.shape[0])
            ca = math.cos(cfg.axial_design_angle_rad) * self._g
            sa = math.sin(cfg.axial_design_angle_rad) * self._g
            self._imu = tuple((r, design.imu_offset_m, ca, sa) for r in design.imu_radius_m)
        else:
            self._aux = self._auxv = self._auxout = None
            self._imu = ()
        self._last: ObserverEstimate | None = None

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
        return self._v[: self._nx].copy()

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
    def _fill(self, w: np.ndarray, j: int, meas: Measurements, x_prev: np.ndarray) -> None:
        """Write ŵ_k = [u, θ_enc, gyros, accelerometer pseudo-measurements] at w[j:]."""
        n = self._n_imu
        gyro = meas.gyro_rad_s
        if len(gyro) != n:
            raise ValueError(f"expected {n} gyro rates, got {len(gyro)}")
        th = meas.theta_rad
        g = self._g
        ct = math.cos(th)
        u = g * ct
        w[j] = u
        if self._nu == 2:
            w[j + 1] = u * (g * math.sin(th) - self._sd)
        i = j + self._nu
        w[i] = th
        w[i + 1 : i + 1 + n] = gyro
        if not self._acc:
            return
        acc = meas.accel_m_s2
        if len(acc) != n:
            raise ValueError(f"expected {n} accelerometer readings, got {len(acc)}")
        av = self._auxv
        av[: self._nx] = x_prev
        av[self._nx :] = w[j : j + self._nu]
        q = np.matmul(self._aux, av, out=self._auxout).tolist()
        thd, thdd = q[6 * n], q[6 * n + 1]
        i += 1 + n
        for k, (radius, dz, ca, sa) in enumerate(self._imu):
            phi, phid, _, v, vd, vdd = q[6 * k : 6 * k + 6]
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
            s_along, s_trans = acc[k]
            w[i + 2 * k] = s_along - n_along
            w[i + 2 * k + 1] = s_trans - n_trans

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
        self._v[:nx] = x
        self._v[nx : nx + nw] = w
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
        """Advance one sample with ``meas`` and return the new estimate."""
        if self._last is None:
            return self.reset(meas)
        nx, nw = self._nx, self._nw
        v = self._v
        k = nx + nw
        self._fill(v, k, meas, v[:nx])
        out = np.matmul(self._m, v, out=self._out)
        v[:nx] = out[:nx]
        v[nx:k] = v[k:]
        self._last = est = self._make(meas.t_s, out[nx:].tolist())
        return est

