"""Simulated sensors of the crane (seed 001 Sec. VI-A).

* **Encoders** on joints 1 and 2: Heidenhain ROD 456, 5000 inc/rev with IVB
  interpolation (×512, :class:`systems.crane.params.CraneSensorParams`): the joint
  angle quantised to 2π/(5000·512) = 2.45 µrad (≈ 1.2 µm of piston), read
  from MuJoCo's joint-position sensors ``boom_encoder``/``jib_encoder``.
* **Pressure transmitters** (Druck PTX1400, 25 MPa): p_a, p_b and p_s of
  each cylinder, the project's :class:`hydraulics.PressureTransducers`
  (0-25 MPa, 0.1 % FS white noise, 16-bit), one seeded generator.

Nothing else of the state is read; the contact force is not measured.
"""

from __future__ import annotations

import math

import numpy as np

from hydraulics import PressureTransducers
from systems.crane.model import ENCODER_SENSORS
from systems.crane.params import CraneSensorParams
from systems.crane.measurements import CraneMeasurements


class CraneSensors:
    """Encoders and pressure transmitters.

    Parameters
    ----------
    plant : systems.crane.plant.CranePlant
    rng : numpy.random.Generator
    params : systems.crane.params.CraneSensorParams, optional
    noise_scale : float
        Multiplies the transmitter noise (0: noise-free, still quantised).
    """

    def __init__(self, plant, rng: np.random.Generator, *, params: CraneSensorParams | None = None,
                 noise_scale: float = 1.0) -> None:
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        if not (math.isfinite(noise_scale) and noise_scale >= 0.0):
            raise ValueError(f"noise_scale must be finite and >= 0, got {noise_scale!r}")
        self.plant = plant
        self.params = CraneSensorParams() if params is None else params
        self.rng = rng
        m = plant.model
        self._enc = tuple(int(m.sensor_adr[m.sensor(n).id]) for n in ENCODER_SENSORS)
        self._quantum = self.params.encoder_quantum_rad
        self._pressure = tuple(PressureTransducers(self.params.pressure, rng=rng, noise_scale=noise_scale)
                               for _ in plant.actuators)
        self.noise_scale = float(noise_scale)

    def _encoder(self, angle: float) -> float:
        q = self._quantum
        if self.params.encoder_noise_counts > 0.0:
            angle += self.noise_scale * self.params.encoder_noise_counts * q * self.rng.standard_normal()
        return q * math.floor(angle / q + 0.5)

    def sample(self, t_s: float, data) -> CraneMeasurements:
        sd = data.sensordata
        readings = [tr.read(act) for tr, act in zip(self._pressure, self.plant.actuators)]
        return CraneMeasurements(
            t_s=float(t_s),
            q1_rad=self._encoder(float(sd[self._enc[0]])),
            q2_rad=self._encoder(float(sd[self._enc[1]])),
            p_a_pa=(readings[0][0], readings[1][0]),
            p_b_pa=(readings[0][1], readings[1][1]),
            p_s_pa=(readings[0][2], readings[1][2]),
            u_applied_v=tuple(float(u) for u in self.plant.last_command),
        )
