"""What the controller may read: a quantising encoder and a noisy tachometer.

The sensors read MuJoCo's exact ``encoder``/``tachometer`` sensor values
(:mod:`systems.pendulum.model`) and add what the hardware does
(:class:`systems.pendulum.params.SensorParams`): the encoder rounds to whole
counts, the tachometer adds white noise from the seeded generator.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np


class Measurement(NamedTuple):
    """One sample of the sensors (SI)."""

    t_s: float
    theta_rad: float
    theta_dot_rad_s: float


class PendulumSensors:
    """Encoder and tachometer of a :class:`systems.pendulum.plant.PendulumPlant`.

    Parameters
    ----------
    plant : PendulumPlant
    rng : numpy.random.Generator
        Seeded noise source.
    ideal : bool, optional
        No quantisation and no noise (for linearisation).
    """

    def __init__(self, plant, rng: np.random.Generator, *, ideal: bool = False) -> None:
        p = plant.params.sensors
        model = plant.model
        self.rng = rng
        self.quantum_rad = 0.0 if ideal else 2 * math.pi / p.encoder_counts_per_rev
        self.noise_rad_s = 0.0 if ideal else p.tacho_noise_rad_s
        self._encoder = int(model.sensor_adr[model.sensor("encoder").id])
        self._tacho = int(model.sensor_adr[model.sensor("tachometer").id])

    def sample(self, t_s: float, data) -> Measurement:
        """The reading at ``t_s`` (after MuJoCo's position/velocity stage)."""
        theta = data.sensordata.item(self._encoder)
        if self.quantum_rad:
            theta = self.quantum_rad * round(theta / self.quantum_rad)
        rate = data.sensordata.item(self._tacho)
        if self.noise_rad_s:
            rate += self.noise_rad_s * self.rng.standard_normal()
        return Measurement(float(t_s), float(theta), float(rate))
