"""Run options of the cart-arm: the plant's and the maneuvers' (frozen, validated)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from systems.cart_arm.params import CART_ARM_DEFAULT_SEGMENTS as DEFAULT_SEGMENTS
from systems.cart_arm.params import CART_ARM_DEFAULT_TIMESTEP_S as DEFAULT_TIMESTEP_S
from systems.cart_arm.params import CART_ARM_MAX_SEGMENTS as MAX_SEGMENTS
from systems.cart_arm.params import CART_ARM_MIN_SEGMENTS as MIN_SEGMENTS
from systems.cart_arm.params import SAMPLE_TIME_S


@dataclass(frozen=True)
class CartArmPlantOptions:
    """Run options of the cart-arm plant.

    Attributes
    ----------
    segments : int
        Hinges N per flexible arm.
    timestep_s : float
        Physics time step (s); the 2 ms control period must be a whole
        number of steps.
    """

    segments: int = DEFAULT_SEGMENTS
    timestep_s: float = DEFAULT_TIMESTEP_S

    def __post_init__(self) -> None:
        if not (isinstance(self.segments, int) and MIN_SEGMENTS <= self.segments <= MAX_SEGMENTS):
            raise ValueError(f"segments must be an integer in [{MIN_SEGMENTS}, {MAX_SEGMENTS}], got {self.segments!r}")
        if not (math.isfinite(self.timestep_s) and 1e-5 <= self.timestep_s <= SAMPLE_TIME_S):  # <= 1e-5: sub-steps
            raise ValueError(f"timestep_s must be in [1e-05, {SAMPLE_TIME_S}] s, got {self.timestep_s!r}")
        ratio = SAMPLE_TIME_S / self.timestep_s
        if abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ValueError(f"timestep_s must divide the {SAMPLE_TIME_S} s control period, got {self.timestep_s!r}")


#: The maneuvers' references (:class:`ManeuverOptions`).
REFERENCES = ("shaped", "blend")
#: The shapers of the shaped reference's first mode (as systems.cart_arm.controllers.shaping.SHAPERS).
SHAPERS = ("zv", "zvd")


@dataclass(frozen=True)
class ManeuverOptions:
    """A regulation maneuver: start at (cart, θ1[, θ2]) at rest, the controller brings it to 0.

    ``None`` keeps the scenario's start (the paper's Figs. 4-5).

    Attributes
    ----------
    cart_x0_m : float or None
        Initial cart position (m).
    theta1_0_deg, theta2_0_deg : float or None
        Initial hub and elbow angles (deg).
    sensor_noise_scale : float
        Multiplies every sensor noise standard deviation.
    reference_s : float or None
        Length (s) of the 7th-order rest-to-rest blend from the start to the
        origin (shaped, the reference lasts longer by the shaper: +1.6 s one
        arm, +4.2 s pm, +2.5 s mp); 0: the paper's step regulation (E_a = −G[ξ; ξ̇] from the start
        state, which saturates the 10 V motors and swings the arm tips by
        0.4-0.9 m).  None: the scenario's (2.5 s one arm, 3 s pm, 4 s mp).
    reference : {"shaped", "blend"} or None
        ``"shaped"``: the blend shaped for the arms' modes and inverted
        through the controllers' model
        (:mod:`systems.cart_arm.controllers.shaping`); ``"blend"``: the blend
        alone with the quasi-static arm deflection (the reference before
        issue 26).  None: the scenario's ("shaped").
    shaper : {"zv", "zvd"} or None
        The shaped reference's shaper on the first zero-dynamics mode (the
        others get a ZV).  None: the scenario's ("zvd"; "zv" for
        ``cart-arm-articulated-mp``).
    """

    cart_x0_m: float | None = None
    theta1_0_deg: float | None = None
    theta2_0_deg: float | None = None
    sensor_noise_scale: float = 1.0
    reference_s: float | None = None
    reference: str | None = None
    shaper: str | None = None

    def __post_init__(self) -> None:
        if self.cart_x0_m is not None and not (math.isfinite(self.cart_x0_m) and abs(self.cart_x0_m) <= 3.0):
            raise ValueError(f"cart_x0_m must be within ±3 m of the origin, got {self.cart_x0_m!r}")
        for name in ("theta1_0_deg", "theta2_0_deg"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and abs(v) <= 120.0):
                raise ValueError(f"{name} must be within ±120°, got {v!r}")
        if not (math.isfinite(self.sensor_noise_scale) and 0.0 <= self.sensor_noise_scale <= 100.0):
            raise ValueError(f"sensor_noise_scale must be in [0, 100], got {self.sensor_noise_scale!r}")
        if self.reference_s is not None and not (math.isfinite(self.reference_s) and 0.0 <= self.reference_s <= 60.0):
            raise ValueError(f"reference_s must be in [0, 60] s (0: step), got {self.reference_s!r}")
        if self.reference is not None and self.reference not in REFERENCES:
            raise ValueError(f"reference must be one of {REFERENCES}, got {self.reference!r}")
        if self.shaper is not None and self.shaper not in SHAPERS:
            raise ValueError(f"shaper must be one of {SHAPERS}, got {self.shaper!r}")
