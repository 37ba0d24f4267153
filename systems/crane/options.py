"""Run options of the crane: the plant's and the scenarios' (frozen, validated)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from systems.crane.params import CRANE_DEFAULT_TIMESTEP_S as DEFAULT_TIMESTEP_S
from systems.crane.params import CRANE_SAMPLE_TIME_S


def _check(name: str, value, lo: float, hi: float) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and lo <= value <= hi):
        raise ValueError(f"{name} must be a number in [{lo}, {hi}], got {value!r}")


def _check_estimate(estimate) -> None:
    if estimate not in ("eq15", "stick_hold"):
        raise ValueError(f"estimate must be 'eq15' or 'stick_hold', got {estimate!r}")


def _check_model(model) -> None:
    if model not in ("exact", "nominal"):
        raise ValueError(f"model must be 'exact' or 'nominal', got {model!r}")


@dataclass(frozen=True)
class CranePlantOptions:
    """Run options of the crane plant.

    Attributes
    ----------
    timestep_s : float
        Physics step (s); the 3 ms control period must be a whole number of steps.
    """

    timestep_s: float = DEFAULT_TIMESTEP_S

    def __post_init__(self) -> None:
        _check("timestep_s", self.timestep_s, 1e-5, CRANE_SAMPLE_TIME_S)
        ratio = CRANE_SAMPLE_TIME_S / self.timestep_s
        if abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ValueError(f"timestep_s must divide the {CRANE_SAMPLE_TIME_S} s control period, got {self.timestep_s!r}")


@dataclass(frozen=True)
class ContactOptions:
    """Options of the contact scenarios (seed 001 Sec. VI-B, VI-C).

    Attributes
    ----------
    f_max_n : float
        Desired contact force at the plateau (N, < 0 pushes down): −8000 (Fig. 8);
        Figs. 10-12 use −2000, −4000, −8000.
    ramp_s : float
        Down-ramp time (s): 1, 2 or 4 in Fig. 8; 2 in Figs. 10-12.
    gap_m : float
        Start height of the foot above the plate (m): "just above the wooden palettes"
        (Sec. VI-B), 1 mm (RECONSTRUCTED; with 5 mm the down-ramp's maximum error
        fell on the last sample before touch-down, the ramp running ahead of a
        foot that had not arrived: 864 N at −8 kN against 492 N with 1 mm, both measured with the
        0.01-s d/dt V_r and f_pr filters).
    friction : float
        Foot-on-plate sliding friction coefficient μ (-).
    sensor_noise_scale : float
        Multiplies the pressure transmitters' noise.
    adapt : bool
        Run the parameter adaptation (eq. 31, 40, 103, 124-126); false: the
        fixed nominal controller.
    estimate_friction : bool
        Subtract the friction model from the pressure forces in eq. 15.
    estimate : {"stick_hold", "eq15"}
        The contact-force estimate: the friction-aware stick-hold estimate (default, issue 25:
        :mod:`systems.crane.controllers.vdc.estimate`) or the paper's eq. 15 as printed
        (``estimate=eq15``; with ``estimate_friction`` eq. 15 minus the sliding friction model).
    model : {"exact", "nominal"}
        The controller's model of the crane: the plant's own parameters, or
        the nominal model of :func:`systems.crane.params.nominal_model`
        (masses, friction, bulk modulus and valve flow off by stated amounts).
    calibrate_s : float
        crane-constrained-motion only: 0 (default, the paper's run) or the length (s, ≥ 4) of a
        free-space phase before the task (issue 25, the nominal model): the foot rises 50 mm, travels
        0.5 m along X and back, and comes down to its start; meanwhile the rigid-body adaptation runs
        and eq. 15 uses the adapted G(x_c) (``estimate_model="adapted"``); in contact the rigid-body
        estimates are then held (``adapt_rigid_in_contact=False``: there the payload's weight and the
        contact force act along the same Y and no velocity error tells them apart).
    """

    f_max_n: float = -8000.0
    ramp_s: float = 2.0
    gap_m: float = 0.001
    friction: float = 0.3
    sensor_noise_scale: float = 1.0
    adapt: bool = True
    estimate_friction: bool = False
    estimate: str = "stick_hold"
    model: str = "exact"
    calibrate_s: float = 0.0

    def __post_init__(self) -> None:
        _check("f_max_n", self.f_max_n, -12000.0, 0.0)
        _check("calibrate_s", self.calibrate_s, 0.0, 60.0)
        if 0.0 < self.calibrate_s < 4.0:
            raise ValueError(f"calibrate_s must be 0 or at least 4 s, got {self.calibrate_s!r}")
        _check("ramp_s", self.ramp_s, 0.2, 10.0)
        _check("gap_m", self.gap_m, 0.0, 0.05)
        _check("friction", self.friction, 0.0, 1.0)
        _check("sensor_noise_scale", self.sensor_noise_scale, 0.0, 10.0)
        for name in ("adapt", "estimate_friction"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be true or false, got {getattr(self, name)!r}")
        _check_estimate(self.estimate)
        _check_model(self.model)


@dataclass(frozen=True)
class FreeMotionOptions:
    """Free-space motion: the foot travels ``travel_m`` along X in ``travel_s`` (Y held); ``estimate`` and
    ``model`` as :class:`ContactOptions`."""

    travel_m: float = 0.5
    travel_s: float = 5.0
    sensor_noise_scale: float = 1.0
    adapt: bool = True
    estimate: str = "stick_hold"
    model: str = "exact"

    def __post_init__(self) -> None:
        _check("travel_m", self.travel_m, -0.6, 0.6)
        _check("travel_s", self.travel_s, 0.5, 30.0)
        _check("sensor_noise_scale", self.sensor_noise_scale, 0.0, 10.0)
        if not isinstance(self.adapt, bool):
            raise ValueError(f"adapt must be true or false, got {self.adapt!r}")
        _check_estimate(self.estimate)
        _check_model(self.model)
