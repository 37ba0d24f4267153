"""What a real drive measures: the crank encoder and its speed estimate (no MuJoCo state beyond sensor values).

The encoder (``encoder`` sensor of the model) is quantised to
``counts_per_rev``; the speed is the encoder's difference quotient over the
control period (what a drive computes), the first sample's from the exact
``crank_rate`` sensor (the drive's initial speed is known).  The rod's
modal estimate for the VSC controllers is not measured here: the paper's
controller reads the model state; stage 4 (not done) would add strain gauges.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from systems.slider_crank.params import CONTROL_PERIOD_S


class Measurement(NamedTuple):
    """One sample (SI)."""

    t_s: float
    theta_rad: float
    theta_dot_rad_s: float


class SliderCrankSensors:
    """Crank encoder with its differenced speed.

    Parameters
    ----------
    plant : SliderCrankPlant
    rng : numpy.random.Generator
        Unused (no noise); kept for the scenarios' common signature.
    counts_per_rev : int
        Encoder counts per crank turn (2²⁰, a 20-bit absolute encoder); 0 = exact.
    """

    def __init__(self, plant, rng: np.random.Generator, *, counts_per_rev: int = 2**20) -> None:
        model = plant.model
        self.rng = rng
        self.quantum_rad = 2 * math.pi / counts_per_rev if counts_per_rev else 0.0
        self._enc = int(model.sensor_adr[model.sensor("encoder").id])
        self._rate = int(model.sensor_adr[model.sensor("crank_rate").id])
        self._last: tuple[float, float] | None = None

    def sample(self, t_s: float, data) -> Measurement:
        theta = data.sensordata.item(self._enc)
        if self.quantum_rad:
            theta = self.quantum_rad * round(theta / self.quantum_rad)
        if self._last is None or t_s <= self._last[0]:
            rate = data.sensordata.item(self._rate)
        else:
            rate = (theta - self._last[1]) / (t_s - self._last[0])
        self._last = (float(t_s), float(theta))
        return Measurement(float(t_s), float(theta), float(rate))
