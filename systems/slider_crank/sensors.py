"""What a real drive measures: the crank encoder and its speed estimate (no MuJoCo state beyond sensor values).

The encoder (``encoder`` sensor of the model) is quantised to
``counts_per_rev``; the speed is the encoder's difference quotient over the
control period (what a drive computes), the first sample's from the exact
``crank_rate`` sensor (the drive's initial speed is known).

Two strain gauges on the rod's surface beside midspan (hinges N/2, N/2 + 1,
at ξ_k) read the bending strain ε_k = (d/2) κ_k, κ_k = (hinge angle)/h the
element's curvature.  The first mode's estimate: with v = l g Y1,
κ = -(√2 π²/l) g sin πξ, so g = -l Σκ_k / (√2 π² Σ sin πξ_k).  Each gauge adds
white noise of ``strain_noise`` (0.1 µε, a bridge amplifier's, from the seeded
generator): 5e-5 of the gauges' 1.7e-3 signal.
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
    strain_1: float
    strain_2: float
    g1: float


class SliderCrankSensors:
    """Crank encoder with its differenced speed.

    Parameters
    ----------
    plant : SliderCrankPlant
    rng : numpy.random.Generator
        Seeded source of the gauges' noise.
    counts_per_rev : int
        Encoder counts per crank turn (2²⁰, a 20-bit absolute encoder); 0 = exact.
    strain_noise : float
        σ of each gauge's white noise (strain, -); 0 = none.
    """

    def __init__(self, plant, rng: np.random.Generator, *, counts_per_rev: int = 2**20,
                 strain_noise: float = 1e-7) -> None:
        model = plant.model
        self.rng = rng
        self.quantum_rad = 2 * math.pi / counts_per_rev if counts_per_rev else 0.0
        self._enc = int(model.sensor_adr[model.sensor("encoder").id])
        self._rate = int(model.sensor_adr[model.sensor("crank_rate").id])
        self._last: tuple[float, float] | None = None
        self.strain_noise = float(strain_noise)
        from systems.slider_crank.model import gauge_hinges

        layout = plant.tuning.layout
        hinges = gauge_hinges(layout.segments)
        self._gauges = [int(model.sensor_adr[model.sensor(f"gauge_{k}").id]) for k in hinges]
        self._strain_per_rad = 0.5 * plant.params.rod.diameter_m / layout.h
        xi = layout.hinge_positions_m[[k - 1 for k in hinges]] / layout.flexible_length_m
        length = plant.params.rod.length_m
        # g = -l Σκ / (√2 π² Σ sin πξ), κ = ε / (d/2)
        self._g_per_strain = -length / (0.5 * plant.params.rod.diameter_m) / (math.sqrt(2) * math.pi**2
                                                                           * float(np.sum(np.sin(math.pi * xi))))

    def sample(self, t_s: float, data) -> Measurement:
        theta = data.sensordata.item(self._enc)
        if self.quantum_rad:
            theta = self.quantum_rad * round(theta / self.quantum_rad)
        if self._last is None or t_s <= self._last[0]:
            rate = data.sensordata.item(self._rate)
        else:
            rate = (theta - self._last[1]) / (t_s - self._last[0])
        self._last = (float(t_s), float(theta))
        e1, e2 = (self._strain_per_rad * data.sensordata.item(i) for i in self._gauges)
        if self.strain_noise:
            n1, n2 = self.rng.standard_normal(2)
            e1, e2 = e1 + self.strain_noise * n1, e2 + self.strain_noise * n2
        return Measurement(float(t_s), float(theta), float(rate), float(e1), float(e2), self._g_per_strain * (e1 + e2))
