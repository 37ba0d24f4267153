"""Design parameters of the boom observer (:class:`ObserverConfig`).

See the package docstring of :mod:`systems.boom.controllers.vdc.observer` for the reasoning behind
every default.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from systems.boom.params.constants import ENCODER_RESOLUTION_RAD
from fem.constants import GRAVITY_M_S2
from vdc.estimation import HOLDS, check_positive

__all__ = ["BASE_MODELS", "DISCRETISATIONS", "ObserverConfig"]

#: Models of the unmeasured base acceleration θ̈ (``ObserverConfig.base_model``).
BASE_MODELS = ("jerk", "accel")
#: Discretisations of the continuous observer (``ObserverConfig.discretisation``).
DISCRETISATIONS = HOLDS


@dataclass(frozen=True)
class ObserverConfig:
    """Design parameters of :class:`systems.boom.controllers.vdc.observer.BoomObserver`; defaults as chosen in the package docstring.

    Model
    -----
    n_elements : int
        Hermite elements of the observer's FE beam (6).  Every IMU must sit on
        a node (a multiple of 3 for the default IMU positions).
    n_modes : int
        Clamped-free modes kept after modal truncation (3: 1.2, 18, 56 Hz for
        the nominal boom).
    imu_fractions : tuple of float
        IMU positions along the flexible span, fractions of its length
        ((1/3, 2/3, 1), thesis Sec. 6.1; the plant's sites imu_1..imu_3).
    imu_offset_m : float or None
        Height of the accelerometers above the beam axis (m).  ``None``: the
        top face of the section (half its height) in
        :meth:`BoomObserver.from_params`, 0 in :func:`design_observer`.
        Only the accelerometer model uses it.
    base_model : {"jerk", "accel"}
        Model of the unmeasured base acceleration θ̈: ``"jerk"`` (default)
        makes θ̈ a state driven by white jerk; ``"accel"`` makes θ̈ white
        noise (it then also loads the beam through ``-M_qθ θ̈`` as correlated
        process noise).  The accelerometers need ``"jerk"``.
    gyro_bias : bool
        One random-walk bias state per gyro (default True).
    use_accelerometers : bool
        Fuse the accelerometers (default False); see the package docstring.
    tip_force_state : bool
        A random-walk tip-force disturbance state (N) that absorbs an error
        of the assumed tip load (default False; needs the accelerometers,
        without them it is unobservable and is ignored).  See
        :meth:`with_tip_load_estimation`.
    axial_gravity : bool
        Include the geometric (P-δ) stiffness of the axial gravity load
        ``g sin θ`` (default True).  The linear FE of :mod:`fem` omits it;
        the plant and the real boom have it (2 % softer at rest, 4 % at 50°).
    axial_design_angle_rad : float
        Angle θ_d at which the P-δ softening is built into the stiffness (and
        the modes); the static change away from it is the known input
        ``g cos θ · g (sin θ − sin θ_d)`` (default 40°, mid-workspace).
    discretisation : {"foh", "zoh"}
        Exact first-order-hold (triangle) discretisation of the continuous
        observer, which uses the current sample (default), or exact
        zero-order hold (the estimate lags one sample).
    gravity_m_s2 : float
        Gravity (m/s²), default :data:`systems.boom.params.constants.GRAVITY_M_S2`.

    Noise (one-sided densities; a white sample sequence of standard
    deviation σ at sample time T has the continuous intensity σ² T, i.e. a
    density d gives σ = d / √(2T))
    ---------------------------------------------------------------------
    encoder_resolution_rad : float
        Quantisation step q of eq. 6.1; σ = q/√12 (white model).
    gyro_noise_density_rad_s_rthz : float
        0.015 °/s/√Hz (industrial MEMS), σ = 0.24 °/s per 2 ms sample.
    accel_noise_density_m_s2_rthz : float
        0.1 m/s²/√Hz: a MEMS accelerometer (~150 µg/√Hz, 0.0015 m/s²/√Hz)
        is far better; the rest stands for what the accelerometer model
        misses (higher chain modes, large-deflection kinematics).
    gyro_bias_walk_rad_s_rts : float
        Bias random walk (rad/s/√s), 0.3 °/s/√s.  Much faster than a real
        MEMS bias drifts: a steady-state gain has no large initial
        covariance, so this is what makes the bias converge within ~2 s.
    tip_force_walk_n_rts : float
        Random walk of the tip-force disturbance (N/√s), 5.
    base_jerk_density : float
        ``"jerk"``: white jerk density (rad/s³/√Hz), 10.
    base_accel_density : float
        ``"accel"``: white θ̈ density (rad/s²/√Hz).
    load_accel_density_m_s2_rthz : float
        Model-error process noise: a white transverse acceleration
        (m/s²/√Hz) acting on beam and tip mass like the gravity load, 0.1.
    modal_accel_density : float
        Independent floor on every modal acceleration (√kg m/s²/√Hz).
    """

    n_elements: int = 6
    n_modes: int = 3
    imu_fractions: tuple[float, ...] = (1.0 / 3.0, 2.0 / 3.0, 1.0)
    imu_offset_m: float | None = None
    base_model: str = "jerk"
    gyro_bias: bool = True
    use_accelerometers: bool = False
    tip_force_state: bool = False
    axial_gravity: bool = True
    axial_design_angle_rad: float = math.radians(40.0)
    discretisation: str = "foh"
    gravity_m_s2: float = GRAVITY_M_S2
    encoder_resolution_rad: float = ENCODER_RESOLUTION_RAD
    gyro_noise_density_rad_s_rthz: float = math.radians(0.015)
    accel_noise_density_m_s2_rthz: float = 0.1
    gyro_bias_walk_rad_s_rts: float = math.radians(0.3)
    tip_force_walk_n_rts: float = 5.0
    base_jerk_density: float = 10.0
    base_accel_density: float = 1.0
    load_accel_density_m_s2_rthz: float = 0.1
    modal_accel_density: float = 1e-3

    def __post_init__(self) -> None:
        if not (isinstance(self.n_elements, (int, np.integer)) and self.n_elements >= 1):
            raise ValueError(f"n_elements must be an integer >= 1, got {self.n_elements!r}")
        if not (isinstance(self.n_modes, (int, np.integer)) and 1 <= self.n_modes <= 2 * self.n_elements):
            raise ValueError(f"n_modes must be an integer in [1, 2 n_elements], got {self.n_modes!r}")
        if self.base_model not in BASE_MODELS:
            raise ValueError(f"base_model must be one of {BASE_MODELS}, got {self.base_model!r}")
        if self.discretisation not in DISCRETISATIONS:
            raise ValueError(f"discretisation must be one of {DISCRETISATIONS}, got {self.discretisation!r}")
        if self.use_accelerometers and self.base_model != "jerk":
            raise ValueError('use_accelerometers needs base_model="jerk" (θ̈ must be a state)')
        if not self.imu_fractions:
            raise ValueError("imu_fractions must not be empty")
        for f in self.imu_fractions:
            node = f * self.n_elements
            if not (0.0 < f <= 1.0) or abs(node - round(node)) > 1e-9:
                raise ValueError(f"IMU fraction {f!r} is not a node of a {self.n_elements}-element mesh")
        if self.imu_offset_m is not None and not math.isfinite(float(self.imu_offset_m)):
            raise ValueError(f"imu_offset_m must be finite or None, got {self.imu_offset_m!r}")
        if not math.isfinite(float(self.axial_design_angle_rad)):
            raise ValueError(f"axial_design_angle_rad must be finite, got {self.axial_design_angle_rad!r}")
        check_positive("gravity_m_s2", self.gravity_m_s2, allow_zero=True)
        for name in (
            "encoder_resolution_rad",
            "gyro_noise_density_rad_s_rthz",
            "accel_noise_density_m_s2_rthz",
            "gyro_bias_walk_rad_s_rts",
            "tip_force_walk_n_rts",
            "base_jerk_density",
            "base_accel_density",
        ):
            check_positive(name, getattr(self, name))
        check_positive("load_accel_density_m_s2_rthz", self.load_accel_density_m_s2_rthz, allow_zero=True)
        check_positive("modal_accel_density", self.modal_accel_density, allow_zero=True)

    @classmethod
    def with_tip_load_estimation(cls, **changes: object) -> "ObserverConfig":
        """Accelerometers plus a tip-force disturbance state (see the package docstring).

        Recovers most of a tip-load error the controller does not know about
        (90 kg plant, 60 kg model: 8 mm instead of 74 mm RMS on the gentle
        plant test) but relies on calibrated accelerometers (a 2 mg bias
        costs ~7 mm) and tracks violent vibration worse (8 mm RMS).
        """
        base = dict(
            use_accelerometers=True,
            tip_force_state=True,
            tip_force_walk_n_rts=20.0,
            accel_noise_density_m_s2_rthz=0.03,
        )
        base.update(changes)
        return cls(**base)  # type: ignore[arg-type]

    @property
    def imu_nodes(self) -> tuple[int, ...]:
        """FE node of every IMU (1..n_elements)."""
        return tuple(int(round(f * self.n_elements)) for f in self.imu_fractions)

    @property
    def has_tip_force(self) -> bool:
        """Whether the tip-force state is in the model (it needs the accelerometers)."""
        return self.tip_force_state and self.use_accelerometers

