"""The tip load seen by the accelerometers: inclinometer estimate of the static deflection.

Why.  The rate sensors cannot see a constant deflection offset (package
docstring, "Limitations"): with 90 kg on the plant and 60 kg in the model the
gyro observer is off by ~75 mm.  At low acceleration an accelerometer is an
inclinometer of the beam's local slope, and the static slope is what the
load changes.  This module estimates the tip mass from the along-beam
accelerometer axes and hands the observer the static deflection that goes
with it; the gyro observer keeps the dynamics.

Model (quasi-static, along axis of IMU k at radius X_k from the pivot)
---------------------------------------------------------------------
``a_k = g sin(θ + φ_k(θ, m) + c_k(θ, m) θ̈) − X_k θ̇² + b_k``, with ``φ_k(θ, m)`` the static
slope of the controller's FE beam (12 Hermite elements, with the P-δ
softening of the axial weight, :func:`systems.boom.controllers.vdc.observer.geometric_stiffness`)
carrying a tip mass m and ``c_k`` its quasi-static slope per unit base
acceleration (``K_eff⁻¹(−M_qθ)``; 0.01 rad/s² is ~0.3 mrad at the tip),
tabulated over θ and m (:class:`StaticShapeTable`); θ̈ is the change of the
block means of θ̇.
Only the along axis is used: a transverse vibration acceleration enters the
transverse axis at first order but the along axis only at second order, so
the along axis is the clean inclinometer.

Accelerometer bias.  The plant's accelerometers carry a bias of σ = 10 mg per
axis, fixed per run and random per seed (:mod:`systems.boom.sensors`); 1 mg
is ≈ 1 mrad of slope, ≈ 3 mm at the tip, so a bias is as large as 10 kg of
load.  The estimator therefore estimates one bias per IMU (``b_k``) together
with the mass.  At one pose they cannot be told apart (``a_k`` sees
``b_k + g cos ψ_k ∂φ_k/∂m Δm``); what separates them is that the load's effect
scales with ``cos θ cos ψ`` (0.85 at the 22.68° start, 0.41 at 50°) while a
bias does not.  The estimate is a regularised nonlinear least-squares fit
over every quasi-static pose the boom has visited, with the sensor
datasheet's bias spread as the prior of every ``b_k`` (the spec, not the
value: a Gaussian prior N(0, (10 mg)²)) and a wide prior on the mass.  Before
the boom has moved, the mass estimate is therefore only as good as
10 mg / sensitivity (≈ ±10 kg); after the path it is ~1 kg.

Data.  Every ``block_samples`` samples (20 ms) the block means of θ, θ̇² and
the along readings are taken if the block was quasi-static (|θ̇| and every
IMU's vibration slope rate below the gates, from the gyro observer's
estimate).  Blocks are pooled in bins of θ (0.25°); the variance of a bin
mean is ``σ_a²/n + σ_floor²``, the floor standing for what the static model
misses at one pose (so waiting longer at one pose does not out-vote the
other poses).  Every ``update_every_blocks`` blocks the fit takes two
Gauss-Newton steps from its last estimate (4 unknowns, a few hundred
residuals at most).

Per sample the estimator only accumulates (:func:`estimator_accumulate`) and the
observer's tip estimate is corrected (:func:`load_correction`): plain functions
over float vectors (numba-compilable, :mod:`vdc.jit`),
which the controller runs in its step.  Closing a block (the gates, the
bins, the fit, a re-design of the gyro observer; every ``block_samples``
samples) runs in Python: :meth:`TipLoadEstimator.close_block`,
:meth:`LoadAwareObserver.after_block`.

No MuJoCo import: numpy and the project's FE model only.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

import fem
from fem.constants import GRAVITY_M_S2
from systems.boom.measurements import Measurements

if TYPE_CHECKING:  # pragma: no cover
    from systems.boom.params import BoomParams, ClosedChainGeometry
    from systems.boom.controllers.vdc.observer.runtime import BoomObserver, ObserverEstimate

__all__ = ["LoadAwareObserver", "LoadEstimatorConfig", "StaticShapeTable", "TipLoadEstimator", "bilinear",
           "estimator_accumulate", "load_correction", "shape_cell", "shape_tip"]


@dataclass(frozen=True)
class LoadEstimatorConfig:
    """Settings of :class:`TipLoadEstimator` (defaults and their reasons in the module docstring).

    Attributes
    ----------
    block_samples : int
        Samples averaged per block (10 = 20 ms).
    bin_width_rad : float
        Width of the θ bins the blocks are pooled in (0.25°).
    gate_rate_rad_s : float
        Largest |θ̇| of a quasi-static block (0.02 rad/s: centripetal
        ``X θ̇²`` < 2 mm/s², and the sine tests are excluded).
    gate_accel_rad_s2 : float
        Largest |θ̈| of a quasi-static block, from the change of the block
        means of θ̇ (0.02 rad/s²).  Its quasi-static bending is in the model
        (``c_k θ̈``); the gate keeps out what that model misses (the modes'
        dynamic response): measured on the payload sweep, 0.01 loses the
        measurement-1 holds' data, 0.05 lets the path's ends bias the mass by
        ~0.5 kg.
    gate_slope_rate_rad_s : float
        Largest vibration slope rate |φ̇_k| at any IMU (0.003 rad/s: a 1.2 Hz
        vibration of < 0.4 mrad slope amplitude).
    accel_noise_std_m_s2 : float
        Per-sample along-axis noise (0.047 m/s²: 300 µg/√Hz over 250 Hz, the
        sensor model's datasheet value).
    model_floor_m_s2 : float
        Per-bin model-error floor (0.002 m/s² ≈ 0.2 mrad of slope).
    bias_prior_std_m_s2 : float
        Prior spread of every along-axis bias (0.098 m/s² = 10 mg, the
        datasheet bias spec).
    mass_prior_std_kg : float
        Prior spread of the tip mass about the controller's nominal (100 kg:
        uninformative over the bounds).
    mass_bounds_kg : (float, float)
        Range the estimate is kept in (0-300 kg; the table's range).
    update_every_blocks : int
        Blocks between fits (1 = 0.2 s).
    min_pose_span_rad : float
        The estimate is reported (``mass_kg``; before that the nominal mass)
        once the quasi-static data span this much of θ (10°): at one pose
        the mass and the biases cannot be told apart (module docstring) and
        the fit would hand the controller a bias-sized load error (±7 kg,
        ~17 mm at the tip).  Unless the load is that far off the nominal that
        even one pose tells it (``early_sigmas``).
    early_sigmas : float
        When the boom has come to a new pose (``min_pose_span_rad`` from every
        pose with data, the mean θ̇ of its last ``early_wait_blocks`` blocks
        within ``gate_rate_rad_s``) without one quasi-static block there, the
        one-pose estimate is reported if it departs from the nominal mass by
        this many of its own posterior standard deviations (4; 0 switches it
        off).  Where the second pose gives quasi-static blocks (every run but
        the one below) nothing changes: reported at rest before the path, the
        bias-sized error of the one-pose estimate (−8 kg at 120 kg, +3 kg at 30 kg)
        was inverted into measurement 1's path and left 5-21 mm of residual
        vibration (measured with the grid study).  The posterior
        σ of the mass (``inv(JᵀWJ)``, the bias prior included) is what a
        bias-sized error costs at one pose (~6 kg at the 22.68° rest); a load
        60 kg off is then handed over as ~±6 kg instead of as 60 kg.  Why:
        with 120 kg on measurement 2 (seeds 1 and 4) the hold at 50° falls
        into a 17 Hz limit cycle (θ̇ RMS 0.6 rad/s) before its first
        quasi-static block, so the 10° span was never reached and the tip
        estimate stayed 125 mm off; the rest before the path already gave
        117.9 kg.  Once the span is reached the fit over every pose takes over.
    early_wait_blocks : int
        Blocks at the new pose without a quasi-static one before the early
        report (10 = 2 s; the holds that settle give their first block well
        within it).
    warmup_samples : int
        Samples ignored after :meth:`TipLoadEstimator.reset` (50 = 0.1 s): the
        first accelerometer readings of a run are the start transient, not
        the rest state (on the plant the first two read 15 m/s² instead of
        3.3 m/s², which biased the first block by 20 mrad and the load by
        up to 15 kg depending on the seed).
    smoothing_s : float
        Time constant (s) with which the reported mass follows the fit (0.5 s):
        a step of the tip estimate by the whole load error (up to 150 mm)
        would kick the boom's first mode.
    """

    block_samples: int = 100
    bin_width_rad: float = math.radians(0.25)
    gate_rate_rad_s: float = 0.02
    gate_slope_rate_rad_s: float = 0.003
    gate_accel_rad_s2: float = 0.02
    accel_noise_std_m_s2: float = 0.047
    model_floor_m_s2: tuple[float, ...] = (0.002, 0.002, 0.002)
    bias_prior_std_m_s2: float = 0.098
    mass_prior_std_kg: float = 100.0
    mass_bounds_kg: tuple[float, float] = (0.0, 300.0)
    update_every_blocks: int = 1
    min_pose_span_rad: float = math.radians(10.0)
    warmup_samples: int = 50
    smoothing_s: float = 0.3
    early_sigmas: float = 4.0
    early_wait_blocks: int = 10

    def __post_init__(self) -> None:
        for name in ("block_samples", "update_every_blocks", "warmup_samples", "early_wait_blocks"):
            v = getattr(self, name)
            if not (isinstance(v, int) and v >= (0 if name == "warmup_samples" else 1)):
                raise ValueError(f"{name} must be an integer >= {0 if name == 'warmup_samples' else 1}, got {v!r}")
        for name in ("bin_width_rad", "gate_rate_rad_s", "gate_slope_rate_rad_s", "accel_noise_std_m_s2",
                     "bias_prior_std_m_s2", "mass_prior_std_kg"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if not (isinstance(self.early_sigmas, (int, float)) and math.isfinite(self.early_sigmas)
                and self.early_sigmas >= 0.0):
            raise ValueError(f"early_sigmas must be a finite number >= 0, got {self.early_sigmas!r}")
        lo, hi = self.mass_bounds_kg
        if not (0.0 <= lo < hi):
            raise ValueError(f"mass_bounds_kg must satisfy 0 <= lower < upper, got {self.mass_bounds_kg!r}")


class StaticShapeTable:
    """Static slope at every IMU and tip deflection/slope vs (θ, tip mass), bilinear interpolation.

    ``(K_qq − g sin θ K_G(m)) q = −G_q(θ, m)`` solved on a grid (the same P-δ
    model as :class:`systems.boom.controllers.vdc.flexible_link.StaticDeflectionTable`), with the tip
    load's rotary inertia irrelevant (static).  Values are relative to the
    rigid line (rad, m).

    Parameters
    ----------
    boom, geometry
        The controller's boom (its tip mass is replaced by each grid mass).
    imu_fractions : tuple of float
        IMU positions as fractions of the flexible span (nodes of the mesh).
    theta_min_rad, theta_max_rad, step_rad : float
        Angle grid.
    masses_kg : sequence of float
        Mass grid (increasing).
    n_elements : int
        Hermite elements (12).
    """

    __slots__ = ("theta0", "inv_step", "n_theta", "masses", "phi_imu", "phi_acc", "y_tip", "phi_tip", "radius_m", "block")

    def __init__(self, boom: "BoomParams", geometry: "ClosedChainGeometry", imu_fractions: tuple[float, ...], *,
                 theta_min_rad: float, theta_max_rad: float, step_rad: float = math.radians(0.5),
                 masses_kg=tuple(np.arange(0.0, 320.0, 20.0)), n_elements: int = 12) -> None:
        import scipy.linalg

        from fem.loads import DEFAULT_GRAVITY_M_S2, gravity_load
        from systems.boom.controllers.vdc.observer.model import geometric_stiffness

        masses = np.asarray(masses_kg, dtype=float)
        if masses.ndim != 1 or masses.size < 2 or np.any(np.diff(masses) <= 0.0):
            raise ValueError(f"masses_kg must be an increasing sequence of >= 2 values, got {masses_kg!r}")
        nodes = [int(round(f * n_elements)) for f in imu_fractions]
        if any(abs(f * n_elements - n) > 1e-9 or n < 1 for f, n in zip(imu_fractions, nodes)):
            raise ValueError(f"IMU fractions {imu_fractions!r} are not nodes of a {n_elements}-element mesh")
        n_th = int(math.ceil((theta_max_rad - theta_min_rad) / step_rad)) + 1
        thetas = theta_min_rad + step_rad * np.arange(n_th)
        g = DEFAULT_GRAVITY_M_S2
        phi = np.empty((masses.size, n_th, len(nodes)))
        phi_acc = np.empty((masses.size, n_th, len(nodes)))
        y_tip = np.empty((masses.size, n_th))
        p_tip = np.empty((masses.size, n_th))
        radius = None
        for i, m in enumerate(masses):
            model = fem.assemble(fem.BeamFE.from_boom(boom.with_tip_mass(m), geometry), n_elements)
            if radius is None:
                radius = tuple(float(model.node_radius_m[n]) for n in nodes)
            k_g = geometric_stiffness(model)
            m_qt = np.asarray(model.mass)[1:, 0]
            for j, th in enumerate(thetas):
                rhs = -gravity_load(model, float(th), gravity_m_s2=g)[1:]
                k_eff = model.k_qq - g * math.sin(float(th)) * k_g
                q = scipy.linalg.solve(k_eff, rhs, assume_a="sym")
                qa = scipy.linalg.solve(k_eff, -m_qt, assume_a="sym")  # quasi-static bending per unit θ̈
                phi[i, j] = [q[2 * (n - 1) + 1] for n in nodes]
                phi_acc[i, j] = [qa[2 * (n - 1) + 1] for n in nodes]
                y_tip[i, j] = q[model.tip_deflection_index]
                p_tip[i, j] = q[model.tip_slope_index]
        self.theta0 = float(theta_min_rad)
        self.inv_step = 1.0 / float(step_rad)
        self.n_theta = n_th
        self.masses = masses
        self.phi_imu = phi
        self.phi_acc = phi_acc
        self.y_tip = y_tip
        self.phi_tip = p_tip
        self.radius_m = radius
        #: The grid and the tip's table as :func:`shape_tip` reads them: θ0, 1/step, the number of angles and of
        #: masses, the masses, then the tip deflection and slope (row-major, masses × angles).
        self.block = np.concatenate([[self.theta0, self.inv_step, float(n_th), float(masses.size)], masses,
                                     y_tip.ravel(), p_tip.ravel()])

    def imu_slopes(self, theta: float, mass_kg: float) -> tuple[np.ndarray, np.ndarray]:
        """``(φ_k, ∂φ_k/∂m)`` at every IMU (rad, rad/kg)."""
        i, j, ft, fm, inv_dm = shape_cell(self.block, theta, mass_kg)
        v, d = bilinear(self.phi_imu, i, j, ft, fm)
        return v, d * inv_dm

    def imu_slopes_per_accel(self, theta: float, mass_kg: float) -> np.ndarray:
        """Quasi-static slope at every IMU per unit base acceleration θ̈ (rad per rad/s²)."""
        i, j, ft, fm, _ = shape_cell(self.block, theta, mass_kg)
        v, _ = bilinear(self.phi_acc, i, j, ft, fm)
        return v

    def tip(self, theta: float, mass_kg: float) -> tuple[float, float]:
        """Static tip deflection and slope relative to the rigid line (m, rad) (:func:`shape_tip`)."""
        y, p = shape_tip(self.block, theta, mass_kg)
        return float(y), float(p)


def shape_cell(tab, theta, mass):
    """The interpolation cell of ``(θ, m)`` in a :attr:`StaticShapeTable.block`: ``(i, j, f_θ, f_m, 1/Δm)``
    (mass row i, angle column j, the fractions within the cell); clamped to the grid."""
    n_th = int(tab[2])
    n_m = int(tab[3])
    m = tab[4:4 + n_m]
    s = (theta - tab[0]) * tab[1]
    s = min(max(s, 0.0), n_th - 1.000001)
    j = int(s)
    ft = s - j
    mc = min(max(mass, m[0]), m[n_m - 1])
    i = int(np.searchsorted(m, mc, side="right")) - 1
    i = min(max(i, 0), n_m - 2)
    fm = (mc - m[i]) / (m[i + 1] - m[i])
    return i, j, ft, fm, 1.0 / (m[i + 1] - m[i])


def bilinear(a, i, j, ft, fm):
    """Bilinear interpolation of ``a[mass, angle(, ...)]`` in cell (i, j) and its change across the masses."""
    lo = a[i, j] * (1.0 - ft) + a[i, j + 1] * ft
    hi = a[i + 1, j] * (1.0 - ft) + a[i + 1, j + 1] * ft
    return lo * (1.0 - fm) + hi * fm, hi - lo


def shape_tip(tab, theta, mass):
    """Static tip deflection and slope at ``(θ, m)`` of a :attr:`StaticShapeTable.block` (m, rad)."""
    n_th = int(tab[2])
    n_m = int(tab[3])
    o = 4 + n_m
    size = n_m * n_th
    i, j, ft, fm, _ = shape_cell(tab, theta, mass)
    y, _ = bilinear(tab[o:o + size].reshape((n_m, n_th)), i, j, ft, fm)
    p, _ = bilinear(tab[o + size:o + 2 * size].reshape((n_m, n_th)), i, j, ft, fm)
    return y, p


# The estimator's constants ``p``: IMUs, samples per block, the reported mass's smoothing factor.  Its state
# ``s``: the reported and the fitted mass (kg), observable (0/1), warm-up samples left, samples in the block,
# Σθ, Σθ̇, Σθ̇² and per IMU Σ along reading, Σ slope rate.
E_N_IMU, E_BLOCK, E_SMOOTH = range(3)
E_P_SLOTS = 3
E_MASS, E_FIT_MASS, E_OBSERVABLE, E_WARMUP, E_COUNT, E_SUM_TH, E_SUM_THD, E_SUM_THD2 = range(8)
E_ACC = 8


def estimator_accumulate(p, s, theta, theta_rate, slope_rates, accel_along):
    """One sample into the estimator's block (:meth:`TipLoadEstimator.update`); True when the block is full.

    The reported mass first follows the fit (first order, no step in the tip estimate).
    """
    if s[E_OBSERVABLE] != 0.0:
        s[E_MASS] += p[E_SMOOTH] * (s[E_FIT_MASS] - s[E_MASS])
    if s[E_WARMUP] > 0.0:
        s[E_WARMUP] -= 1.0
        return False
    n = int(p[E_N_IMU])
    for k in range(n):
        s[E_ACC + k] += accel_along[k]
        s[E_ACC + n + k] += slope_rates[k]
    s[E_SUM_TH] += theta
    s[E_SUM_THD] += theta_rate
    s[E_SUM_THD2] += theta_rate * theta_rate
    s[E_COUNT] += 1.0
    return s[E_COUNT] >= p[E_BLOCK]


# LoadAwareObserver: its constants are the estimator's then the shape table's block; its state the gyro
# observer's design mass (kg), the estimator's state, then the IMUs' slope rates of the sample (scratch).
L_DESIGN_MASS = 0
L_EST = 1


def load_correction(p, s, y_t, phi_t, theta_hat):
    """The tip deflection and slope corrected by the static deflection of the estimated tip mass relative
    to the gyro observer's design mass (:class:`LoadAwareObserver`), m and rad."""
    m = s[L_EST + E_MASS]
    m0 = s[L_DESIGN_MASS]
    if m == m0:  # nothing to correct (e.g. before the load is observable)
        return y_t, phi_t
    tab = p[E_P_SLOTS:]
    y1, p1 = shape_tip(tab, theta_hat, m)
    y0, p0 = shape_tip(tab, theta_hat, m0)
    return y_t + (y1 - y0), phi_t + (p1 - p0)


def load_accumulate(p, s, theta, obs_out, accel):
    """The estimator's sample from the gyro observer's output ``obs_out`` (its estimate's floats) and the
    flattened accelerometer readings; True when a block is full."""
    n = int(p[E_N_IMU])
    j = L_EST + E_ACC + 2 * n
    rate = obs_out[5]
    for k in range(n):
        s[j + k] = obs_out[7 + k] - rate
    return estimator_accumulate(p, s[L_EST:], theta, rate, s[j:j + n], accel[0::2])


class TipLoadEstimator:
    """Tip mass and along-axis accelerometer biases from quasi-static inclination (module docstring).

    Parameters
    ----------
    table : StaticShapeTable
    nominal_mass_kg : float
        The controller's assumed tip mass (prior mean, and what the gyro
        observer's static model carries).
    config : LoadEstimatorConfig or None
    gravity_m_s2 : float
    """

    def __init__(self, table: StaticShapeTable, nominal_mass_kg: float, *, config: LoadEstimatorConfig | None = None,
                 gravity_m_s2: float = GRAVITY_M_S2, sample_time_s: float = 0.002) -> None:
        self.table = table
        self.config = LoadEstimatorConfig() if config is None else config
        self.nominal_mass_kg = float(nominal_mass_kg)
        self.g = float(gravity_m_s2)
        self.n_imu = len(table.radius_m)
        self._smooth = 1.0 - math.exp(-sample_time_s / self.config.smoothing_s)
        self.dt = float(sample_time_s)
        #: The constants and the state of :func:`estimator_accumulate` (``E_*``).
        self.p = np.array([float(self.n_imu), float(self.config.block_samples), self._smooth])
        self.s = np.zeros(E_ACC + 2 * self.n_imu)
        self.reset()

    def bind(self, s: np.ndarray) -> None:
        """Keep the state in ``s`` (a view into a controller's vector)."""
        s[:] = self.s
        self.s = s

    def _slot(i):  # noqa: N805 - property factory
        return property(lambda self: float(self.s[i]), lambda self, v: self.s.__setitem__(i, v))

    mass_kg = _slot(E_MASS)
    fit_mass_kg = _slot(E_FIT_MASS)
    del _slot

    @property
    def _acc(self) -> np.ndarray:
        return self.s[E_ACC:E_ACC + self.n_imu]

    @property
    def _rates(self) -> np.ndarray:
        return self.s[E_ACC + self.n_imu:E_ACC + 2 * self.n_imu]

    def reset(self) -> None:
        n = self.n_imu
        self.s[:] = 0.0
        self.mass_kg = self.nominal_mass_kg
        self.fit_mass_kg = self.nominal_mass_kg
        self.n_fits = 0
        self._last_rate = None
        self.s[E_WARMUP] = self.config.warmup_samples
        self.bias_m_s2 = np.zeros(n)
        self._bins: dict[int, list] = {}  # bin -> [count_blocks, Σθ, Σθ̇², Σa (n)]
        self._blocks = 0
        self.n_blocks_used = 0
        self.mass_std_kg = math.inf
        self._away_rates: list[float] = []
        #: Whether the load was reported before the poses spanned ``min_pose_span_rad`` (``early_sigmas``).
        self.early = False

    @property
    def observable(self) -> bool:
        """Whether the quasi-static data span ``min_pose_span_rad`` (the mass is then reported)."""
        return bool(self.s[E_OBSERVABLE] != 0.0)

    @property
    def n_poses(self) -> int:
        """Number of θ bins with data."""
        return len(self._bins)

    def update(self, theta: float, theta_rate: float, slope_rates, accel_along) -> None:
        """Add one sample: θ (rad), θ̇ (rad/s), the IMUs' vibration slope rates (rad/s), along readings (m/s²)."""
        if estimator_accumulate(self.p, self.s, theta, theta_rate, np.asarray(slope_rates, dtype=float),
                                np.asarray(accel_along, dtype=float)):
            self.close_block()

    def close_block(self) -> None:
        """A full block (:func:`estimator_accumulate` returned True): gate it, pool it, fit; start the next."""
        cfg = self.config
        s = self.s
        n = int(s[E_COUNT])
        # Gates on the block means: a vibration (e.g. the 17 Hz second mode) averages out of the
        # along axis and of its own rates; a slow drift of the pose does not.
        rate = s[E_SUM_THD] / n
        # θ̈ from successive block means of θ̇ (the observer's own θ̈ state carries the model error
        # of an unknown load, ~0.05 rad/s² at rest)
        accel = (rate - self._last_rate) / (n * self.dt) if self._last_rate is not None else 0.0
        self._last_rate = rate
        acc = self._acc.copy()
        quasi_static = (abs(rate) <= cfg.gate_rate_rad_s
                        and abs(accel) <= cfg.gate_accel_rad_s2
                        and float(np.max(np.abs(self._rates))) / n <= cfg.gate_slope_rate_rad_s)
        if not quasi_static and not self.observable and self._bins and cfg.early_sigmas > 0.0:
            self._check_early(s[E_SUM_TH] / n, rate)
        if quasi_static and np.all(np.isfinite(acc)):
            self._away_rates.clear()
            th = s[E_SUM_TH] / n
            key = int(math.floor(th / cfg.bin_width_rad))
            b = self._bins.get(key)
            if b is None:
                self._bins[key] = [1, th, s[E_SUM_THD2] / n, acc / n, accel]
            else:
                b[0] += 1
                b[1] += th
                b[2] += s[E_SUM_THD2] / n
                b[3] = b[3] + acc / n
                b[4] += accel
            self.n_blocks_used += 1
            self._blocks += 1
            if self._blocks >= cfg.update_every_blocks:
                self._blocks = 0
                self._fit()
        s[E_COUNT:] = 0.0

    def _check_early(self, theta: float, rate: float) -> None:
        """Count a rejected block at a new pose; report a far-off one-pose estimate after ``early_wait_blocks``
        (``early_sigmas`` in :class:`LoadEstimatorConfig`)."""
        cfg = self.config
        away = min(abs(theta - b[1] / b[0]) for b in self._bins.values()) >= cfg.min_pose_span_rad
        if not away:
            self._away_rates.clear()
            return
        # arrived: the mean θ̇ over the last early_wait_blocks blocks within the gate (a hold that oscillates
        # has block means of ±0.025 rad/s, a path ~0.1 rad/s of one sign)
        self._away_rates.append(rate)
        recent = self._away_rates[-cfg.early_wait_blocks:]
        if (len(recent) >= cfg.early_wait_blocks and abs(sum(recent) / len(recent)) <= cfg.gate_rate_rad_s
                and abs(self.fit_mass_kg - self.nominal_mass_kg) >= cfg.early_sigmas * self.mass_std_kg):
            self.s[E_OBSERVABLE] = 1.0
            self.early = True

    def _fit(self, iterations: int = 2) -> None:
        cfg = self.config
        g = self.g
        n = self.n_imu
        radius = np.asarray(self.table.radius_m)
        var_sample = (cfg.accel_noise_std_m_s2 ** 2) / cfg.block_samples
        p = np.concatenate([[self.fit_mass_kg], self.bias_m_s2])
        prior_mean = np.concatenate([[self.nominal_mass_kg], np.zeros(n)])
        prior_w = np.concatenate([[1.0 / cfg.mass_prior_std_kg ** 2], np.full(n, 1.0 / cfg.bias_prior_std_m_s2 ** 2)])
        lo, hi = cfg.mass_bounds_kg
        bins = list(self._bins.values())
        floor2 = np.asarray(cfg.model_floor_m_s2, dtype=float) ** 2
        for _ in range(iterations):
            jtj = np.diag(prior_w)
            jtr = -prior_w * (p - prior_mean)
            for cnt, s_th, s_thd2, s_a, s_thdd in bins:
                th = s_th / cnt
                a_mean = s_a / cnt
                w = 1.0 / (var_sample / cnt + floor2)
                phi, dphi = self.table.imu_slopes(th, p[0])
                psi = th + phi + self.table.imu_slopes_per_accel(th, p[0]) * (s_thdd / cnt)
                pred = g * np.sin(psi) - radius * (s_thd2 / cnt) + p[1:]
                r = a_mean - pred
                jm = g * np.cos(psi) * dphi
                # rows k: d a_k / d(m, b) = [jm_k, e_k], weights w_k
                jtj[0, 0] += float(np.sum(w * jm * jm))
                jtj[0, 1:] += w * jm
                jtj[1:, 0] += w * jm
                jtj[1:, 1:] += np.diag(w)
                jtr[0] += float(np.sum(w * jm * r))
                jtr[1:] += w * r
            step = np.linalg.solve(jtj, jtr)
            p = p + step
            p[0] = min(max(p[0], lo), hi)
        self.fit_mass_kg = float(p[0])
        self.bias_m_s2 = p[1:].copy()
        # the mass's posterior σ at the last linearisation (the Gauss-Newton normal matrix, priors included)
        self.mass_std_kg = float(math.sqrt(np.linalg.inv(jtj)[0, 0]))
        keys = self._bins.keys()
        span = (max(keys) - min(keys) + 1) * cfg.bin_width_rad
        self.n_fits += 1
        if span >= cfg.min_pose_span_rad:
            self.s[E_OBSERVABLE] = 1.0

    def tip_correction(self, theta: float) -> tuple[float, float]:
        """Static tip deflection and slope of the estimated mass minus those of the nominal (m, rad)."""
        y1, p1 = self.table.tip(theta, self.mass_kg)
        y0, p0 = self.table.tip(theta, self.nominal_mass_kg)
        return y1 - y0, p1 - p0


class LoadAwareObserver:
    """The gyro observer plus the accelerometer load estimate (:class:`TipLoadEstimator`).

    :meth:`reset` / :meth:`update` return the gyro observer's
    :class:`~systems.boom.controllers.vdc.observer.runtime.ObserverEstimate` with the tip deflection
    and slope corrected by the static deflection of the estimated tip mass
    relative to the mass the gyro observer is designed for.  The rates and
    every other field are the gyro observer's.

    Re-design.  A heavier or lighter load also moves the first mode (1.16 Hz
    at 60 kg, 0.98 Hz at 90 kg), which the static correction cannot repair:
    near resonance (the 1 Hz sine) the mismatched observer's error grows to
    tens of mm.  Once the load is observable, and whenever the estimate has
    settled at least ``redesign_kg`` away from the design mass, the gyro
    observer is designed anew for the estimated mass (Riccati and
    discretisation, ~30 ms, once or twice a run) and takes over the old
    one's rigid-body states, gyro biases and vibration (:meth:`_transfer`);
    it only happens right after a quasi-static block.  ``tip_mass_kg`` and ``accel_bias_m_s2`` expose
    the estimate, ``design_mass_kg`` the gyro observer's present mass,
    ``redesigns`` how often it changed.

    Build with :meth:`from_params`.
    """

    def __init__(self, observer: "BoomObserver", estimator: TipLoadEstimator, *, rebuild=None,
                 redesign_kg: float = 3.0) -> None:
        self.observer = observer
        self.estimator = estimator
        self.sample_time_s = observer.sample_time_s
        self._initial = observer.design
        self._rebuild = rebuild
        self.redesign_kg = float(redesign_kg)
        self.redesigns = 0
        self._fits_seen = 0
        #: The constants of :func:`load_accumulate` and :func:`load_correction`: the estimator's, then the
        #: shape table's block.
        self.p = np.concatenate([estimator.p, estimator.table.block])
        #: Their state: the gyro observer's design mass (kg), the estimator's state, scratch.
        self.s = np.zeros(L_EST + estimator.s.size + estimator.n_imu)
        self.s[L_EST:L_EST + estimator.s.size] = estimator.s
        estimator.s = self.s[L_EST:L_EST + estimator.s.size]
        self.design_mass_kg = estimator.nominal_mass_kg

    design_mass_kg = property(lambda self: float(self.s[L_DESIGN_MASS]),
                              lambda self, v: self.s.__setitem__(L_DESIGN_MASS, v),
                              doc="The tip mass the gyro observer is designed for (kg).")

    def bind(self, p: np.ndarray, s: np.ndarray, obs_p: np.ndarray, obs_s: np.ndarray) -> None:
        """Keep the constants and the state, and the gyro observer's, in views into a controller's vectors."""
        p[:] = self.p
        s[:] = self.s
        self.p, self.s = p, s
        self.estimator.s = s[L_EST:L_EST + self.estimator.s.size]
        self.observer.bind(obs_p, obs_s)

    @classmethod
    def from_params(cls, boom: "BoomParams", geometry: "ClosedChainGeometry", *, sample_time_s: float,
                    config: LoadEstimatorConfig | None = None, observer_config=None,
                    theta_range_rad: tuple[float, float] = (math.radians(-5.0), math.radians(95.0)),
                    redesign: bool = True) -> "LoadAwareObserver":
        from systems.boom.controllers.vdc.observer.runtime import BoomObserver

        def build(mass_kg: float) -> "BoomObserver":
            return BoomObserver.from_params(boom.with_tip_mass(mass_kg), geometry, sample_time_s=sample_time_s, config=observer_config)

        obs = BoomObserver.from_params(boom, geometry, sample_time_s=sample_time_s, config=observer_config)
        table = StaticShapeTable(boom, geometry, obs.design.config.imu_fractions,
                                 theta_min_rad=theta_range_rad[0], theta_max_rad=theta_range_rad[1])
        est = TipLoadEstimator(table, boom.tip.mass_kg, config=config, gravity_m_s2=obs.design.config.gravity_m_s2,
                               sample_time_s=sample_time_s)
        return cls(obs, est, rebuild=build if redesign else None)

    @property
    def tip_mass_kg(self) -> float:
        return self.estimator.mass_kg

    @property
    def accel_bias_m_s2(self) -> tuple[float, ...]:
        return tuple(float(b) for b in self.estimator.bias_m_s2)

    def after_block(self, meas: Measurements) -> "ObserverEstimate | None":
        """Close the estimator's full block (:meth:`TipLoadEstimator.close_block`) and, after a new fit of an
        observable load that has settled ``redesign_kg`` away from the design mass, design the gyro observer
        anew for it; returns the new observer's estimate at ``meas`` if it did (the raw one otherwise stands)."""
        e = self.estimator
        e.close_block()
        if self._rebuild is None or e.n_fits == self._fits_seen:
            return None
        self._fits_seen = e.n_fits
        m = e.fit_mass_kg
        if not (e.observable and abs(m - self.design_mass_kg) >= self.redesign_kg
                and abs(e.mass_kg - m) <= 0.25 * self.redesign_kg):
            return None
        new = self._rebuild(m)
        state = self._transfer(self.observer, new, meas)
        self.observer.load_design(new.design)
        self.design_mass_kg = m
        self.redesigns += 1
        return self.observer.reset(meas, state=state)

    @staticmethod
    def _transfer(old: "BoomObserver", new: "BoomObserver", meas: Measurements) -> np.ndarray:
        """The new design's state: its own static shape plus the old one's vibration, mode by mode.

        θ, θ̇, θ̈ and the gyro biases carry over; each mode's deviation from
        the old static shape (position and rate) is scaled by the ratio of
        the two designs' tip deflection per modal coordinate, so the
        estimated tip vibration is continuous across the re-design.
        """
        names = old.design.state_names
        if names != new.design.state_names:
            raise ValueError("observer designs with different state layouts")
        x_old = old.state
        x = new.static_state(meas)
        dyn = x_old - old.static_state(meas)
        h_old, h_new = old.design.h[0], new.design.h[0]  # tip deflection per state
        for i, name in enumerate(names):
            if name.startswith(("eta_rate_", "eta_")):
                mode = name.rsplit("_", 1)[1]
                j = names.index(f"eta_{mode}")
                scale = h_old[j] / h_new[j] if h_new[j] != 0.0 else 1.0
                x[i] += scale * dyn[i]
            elif name.startswith(("theta", "gyro_bias")):
                x[i] = x_old[i]
        return x

    def reset(self, meas: Measurements):
        """Start from the first sample (it reaches the load estimate with the first :meth:`update`)."""
        self.estimator.reset()
        if self.observer.design is not self._initial:
            self.observer.load_design(self._initial)
        self.design_mass_kg = self.estimator.nominal_mass_kg
        self.redesigns = 0
        self._fits_seen = 0
        return self.observer.reset(meas)

    def update(self, meas: Measurements):
        """The gyro observer's estimate, the load estimate's sample (:func:`load_accumulate`) and the corrected
        tip (:func:`load_correction`)."""
        est = self.observer.update(meas)
        acc = np.asarray(meas.accel_m_s2, dtype=float).ravel()
        out = np.array([est.tip_deflection_m, est.tip_slope_rad, est.tip_deflection_rate_m_s, est.tip_slope_rate_rad_s,
                        est.theta_rad, est.theta_rate_rad_s, est.theta_accel_rad_s2, *est.gyro_rad_s])
        if load_accumulate(self.p, self.s, meas.theta_rad, out, acc):
            new = self.after_block(meas)
            if new is not None:
                est = new
        y, p = load_correction(self.p, self.s, est.tip_deflection_m, est.tip_slope_rad, est.theta_rad)
        if y == est.tip_deflection_m and p == est.tip_slope_rad:
            return est
        return dataclasses.replace(est, tip_deflection_m=float(y), tip_slope_rad=float(p))
