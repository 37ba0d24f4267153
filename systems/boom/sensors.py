"""Simulated sensors: what the controller sees, sampled at the control rate.

MuJoCo provides the ideal readings (the MJCF ``noise`` attribute adds none);
this module adds quantisation, noise and bias in Python with an explicit,
seeded :class:`numpy.random.Generator`.  The pressure transducers are
modelled in :mod:`hydraulics` (their range, noise and quantisation belong to
the hydraulic circuit); this module only calls them.

Encoder (thesis Sec. 6.1): Sick Stegmann DGS60, 10 000 pulses per 90° with
4× edge evaluation gives 0.009° per count (eq. 6.1); the reading is the count
times the resolution (no noise: an incremental encoder only quantises).

IMUs (thesis Sec. 6.1: "3 × MEMS", model not given; MEMS-grade values,
reconstructed from common 6-axis MEMS IMU data sheets of the MPU-6000/9250
and ADIS1646x classes):

==========================  ==========================  ===================
quantity                    value                       per 2 ms sample
==========================  ==========================  ===================
gyro noise density          0.01 °/s/√Hz                σ = 0.158 °/s
gyro residual bias          σ = 0.1 °/s, fixed per run  (after power-on
                                                        zeroing at rest)
accelerometer noise density 300 µg/√Hz                  σ = 0.047 m/s²
accelerometer bias          σ = 10 mg, fixed per run
sampling bandwidth          250 Hz (Nyquist of 500 Hz)
==========================  ==========================  ===================

Each reading is the in-plane part of the site-frame signal: the gyro's rate
about -y (positive = lifting) and the accelerometer's (x, z) specific force.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from systems.boom.model import ENCODER_SENSOR, imu_accel_sensor, imu_gyro_sensor
from systems.boom.params.constants import ENCODER_RESOLUTION_RAD
from systems.boom.measurements import Measurements

_BLOCK = 1024


@dataclass(frozen=True)
class EncoderParams:
    """Incremental boom-angle encoder (thesis eq. 6.1)."""

    resolution_deg: float = math.degrees(ENCODER_RESOLUTION_RAD)  # 10 000 pulses per 90°, 4× evaluation: eq. 6.1

    def __post_init__(self) -> None:
        if not self.resolution_deg > 0.0:
            raise ValueError(f"resolution_deg must be > 0, got {self.resolution_deg!r}")

    @property
    def resolution_rad(self) -> float:
        return math.radians(self.resolution_deg)


@dataclass(frozen=True)
class ImuParams:
    """MEMS IMU noise model (see the module docstring for the sources)."""

    gyro_noise_density_deg_s_rthz: float = 0.01
    gyro_bias_std_deg_s: float = 0.1
    accel_noise_density_ug_rthz: float = 300.0
    accel_bias_std_mg: float = 10.0
    bandwidth_hz: float = 250.0

    def __post_init__(self) -> None:
        for name in ("gyro_noise_density_deg_s_rthz", "gyro_bias_std_deg_s", "accel_noise_density_ug_rthz",
                     "accel_bias_std_mg"):
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)!r}")
        if not self.bandwidth_hz > 0.0:
            raise ValueError(f"bandwidth_hz must be > 0, got {self.bandwidth_hz!r}")

    @property
    def gyro_noise_std_rad_s(self) -> float:
        return math.radians(self.gyro_noise_density_deg_s_rthz * math.sqrt(self.bandwidth_hz))

    @property
    def gyro_bias_std_rad_s(self) -> float:
        return math.radians(self.gyro_bias_std_deg_s)

    @property
    def accel_noise_std_m_s2(self) -> float:
        return self.accel_noise_density_ug_rthz * 1e-6 * 9.80665 * math.sqrt(self.bandwidth_hz)

    @property
    def accel_bias_std_m_s2(self) -> float:
        return self.accel_bias_std_mg * 1e-3 * 9.80665


@dataclass(frozen=True)
class SensorParams:
    """All controller-side sensors.  ``noise_scale`` multiplies every noise
    and bias standard deviation (IMUs and pressure transducers) — the
    robustness scenarios double it."""

    encoder: EncoderParams = field(default_factory=EncoderParams)
    imu: ImuParams = field(default_factory=ImuParams)
    noise_scale: float = 1.0

    def __post_init__(self) -> None:
        if not self.noise_scale >= 0.0:
            raise ValueError(f"noise_scale must be >= 0, got {self.noise_scale!r}")


class SensorSuite:
    """Reads MuJoCo and the hydraulics, returns :class:`Measurements`
    (:class:`scenarios.protocols.Sensors`).

    ``sample(t, data)`` must be called after the position/velocity stage of
    the current state (``mj_step1`` or ``mj_forward``); the accelerometers
    read ``sensordata`` of the last acceleration stage.  The pressure
    transducers read ``plant.actuator``; the applied valve voltage is
    ``plant.last_command``.
    """

    __slots__ = (
        "params", "_rng", "_enc_adr", "_gyro_adr", "_acc_adr", "_q", "_gyro_bias", "_acc_bias",
        "_gyro_std", "_acc_std", "_transducers", "n_imu", "_noise", "_next", "_plant", "_imu",
    )

    def __init__(self, plant, params: SensorParams, rng: np.random.Generator, transducers) -> None:
        """``plant`` is the :class:`systems.boom.plant.BoomPlant` the suite reads."""
        model = plant.model
        self._plant = plant
        self.params = params
        self._rng = rng
        self._enc_adr = int(model.sensor_adr[model.sensor(ENCODER_SENSOR).id])
        self.n_imu = len(plant.built.imu_names)
        self._gyro_adr = [int(model.sensor_adr[model.sensor(imu_gyro_sensor(i)).id]) for i in range(1, self.n_imu + 1)]
        self._acc_adr = [int(model.sensor_adr[model.sensor(imu_accel_sensor(i)).id]) for i in range(1, self.n_imu + 1)]
        self._q = params.encoder.resolution_rad
        s = params.noise_scale
        imu = params.imu
        self._gyro_std = s * imu.gyro_noise_std_rad_s
        self._acc_std = s * imu.accel_noise_std_m_s2
        self._gyro_bias = tuple(float(b) for b in rng.normal(0.0, s * imu.gyro_bias_std_rad_s, self.n_imu))
        self._acc_bias = tuple(
            (float(a), float(b)) for a, b in rng.normal(0.0, s * imu.accel_bias_std_m_s2, (self.n_imu, 2))
        )
        self._transducers = transducers
        # Per IMU, what sample() reads: (gyro's in-plane component, its bias, its noise column, accelerometer
        # x and z, their biases, their noise columns).
        self._imu = tuple(
            (g + 1, self._gyro_bias[k], 3 * k, a, self._acc_bias[k][0], 3 * k + 1, a + 2, self._acc_bias[k][1],
             3 * k + 2)
            for k, (g, a) in enumerate(zip(self._gyro_adr, self._acc_adr))
        )
        self._noise: list = []
        self._next = _BLOCK

    def sample(self, t_s: float, data: mujoco.MjData) -> Measurements:
        sd = data.sensordata.tolist()  # Python floats: numpy scalars slow every later operation
        q = self._q
        theta = q * round(sd[self._enc_adr] / q)
        i = self._next
        if i >= _BLOCK:
            # Noise is drawn in blocks: same stream for a given seed, fewer numpy calls.
            self._noise = self._rng.standard_normal((_BLOCK, 3 * self.n_imu)).tolist()
            i = 0
        noise = self._noise[i]
        self._next = i + 1
        gs, as_ = self._gyro_std, self._acc_std
        imu = self._imu
        # In-plane rate: rotation about the site's -y axis (positive lifts).
        gyro = tuple([-sd[g] + gb + gs * noise[jg] for g, gb, jg, _, _, _, _, _, _ in imu])
        acc = tuple([(sd[ax] + bx + as_ * noise[jx], sd[az] + bz + as_ * noise[jz])
                     for _, _, _, ax, bx, jx, az, bz, jz in imu])
        plant = self._plant
        p_a, p_b, p_s = self._transducers.read(plant.actuator)
        return Measurements(t_s, theta, gyro, acc, p_a, p_b, p_s, plant.last_command[0])
