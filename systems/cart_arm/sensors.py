"""Simulated sensors of the cart arm (seed 004 eq. 8 and 15).

What the controller may read, as :class:`systems.cart_arm.measurements.CartArmMeasurements`:

* **Potentiometers** - 10-turn rotary pots on the hub, the elbow drive and
  the cart's pulley shaft.  RECONSTRUCTED (seed 004 gives only the type and
  a conversion factor c_p): range ±5 turns (±10π rad) about the centre, read
  by a 16-bit converter, i.e. a quantum of 20π/2¹⁶ = 0.959 mrad, plus white
  noise σ = 0.5 mrad (wiper noise and linearity, ~0.003 % of the range).
  The cart pot turns with the pulley, so its reading is r × angle: quantum
  r·0.959 mrad (0.57 mm at the default r), noise r·0.5 mrad.
* **Tachometers** - on the motor shafts: white noise σ = 5 mrad/s (cart:
  r × that), no quantisation (analogue).  RECONSTRUCTED.  Articulated, the
  forearm's tachometer sits on its motor, on the cart (seed 004: the motor is
  "concatenated axially" with the arm motor and drives the forearm "through a
  wire"), so it turns with the wire drive, φ̇2 = θ̇1 + ψ1'(L)ᵀq̇1 + θ̇2_hinge,
  and the record's θ̇2 is the difference of the two arm tachometers, φ̇2 − θ̇1:
  the rate of seed 004's θ2, measured from arm 1's undeformed x1 axis (eq. 15's
  θ̇2).  Why there and not at the elbow (whose relative rate θ̇2_hinge, fed back
  through the 2 ms hold to the drive on φ2, destabilised two chain modes at
  16 segments): docs/cart_arm.md (sensors.py, "The forearm tachometer").
* **Strain gauges** - two per arm (:attr:`systems.cart_arm.params.FlexibleArmParams.gauge_positions_m`),
  reading the surface strain ε = h κ(s) (eq. 8: ε = h ψ''(x) q), with h the
  strip's half-thickness and κ the curvature, positive when the arm bends
  toward +θ.  The curvature of the segmented link is read from its hinge
  angles, as the gauges sense the bending moment (seed 004: "strain gages
  are used to sense the bending moments"): hinge i carries the moment
  M_i = k_i θ_i, the beam's bending moment at the hinge (exact in statics),
  so κ_i = k_i θ_i / EI, interpolated linearly between neighbouring hinges,
  extrapolated to the clamp and falling to zero at the free end
  (:meth:`mjcf.flexible_link.SegmentLayout.curvature_weights`, which with
  k_i = EI/h_seg is the plain θ_i/h_seg).  Reading θ_i/h_seg directly would
  misread κ by the tuning's stiffness profile, k_i h_seg/EI = 0.80-1.31 at
  10 segments.  Noise σ = 0.5 µε (a bridge amplifier's), RECONSTRUCTED.
* ``v_applied`` - the motor voltages of the last step (from the plant's
  motors, what the amplifier was told).

The sensors read the MuJoCo ``sensordata`` (joint position and velocity
sensors of :mod:`systems.cart_arm.model`) and the hinges' ``qpos``, as a physical
sensor would see them; nothing else of the state.  Noise comes from the
seeded :class:`numpy.random.Generator` passed in; ``noise_scale`` multiplies
every σ (0: noise-free, quantisation kept unless ``quantize=False``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from systems.cart_arm.model import (
    CART_POS_SENSOR,
    CART_VEL_SENSOR,
    ELBOW_POS_SENSOR,
    FOREARM_DRIVE_VEL_SENSOR,
    HUB_POS_SENSOR,
    HUB_VEL_SENSOR,
)
from systems.cart_arm.measurements import CartArmMeasurements


@dataclass(frozen=True)
class CartArmSensorParams:
    """Sensor characteristics (SI; see the module docstring for their sources).

    Attributes
    ----------
    pot_range_rad : float
        Full range of the 10-turn potentiometers (rad), centred on 0.
    pot_bits : int
        Converter resolution over that range (bits).
    pot_noise_rad : float
        Potentiometer noise σ (rad).
    tacho_noise_rad_s : float
        Tachometer noise σ (rad/s at the shaft).
    strain_noise : float
        Strain-gauge noise σ (-).
    """

    pot_range_rad: float = 10.0 * 2.0 * math.pi
    pot_bits: int = 16
    pot_noise_rad: float = 0.5e-3
    tacho_noise_rad_s: float = 5e-3
    strain_noise: float = 0.5e-6

    def __post_init__(self) -> None:
        if not self.pot_range_rad > 0.0:
            raise ValueError(f"pot_range_rad must be > 0, got {self.pot_range_rad!r}")
        if not (isinstance(self.pot_bits, int) and 1 <= self.pot_bits <= 32):
            raise ValueError(f"pot_bits must be an integer in [1, 32], got {self.pot_bits!r}")
        for name in ("pot_noise_rad", "tacho_noise_rad_s", "strain_noise"):
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)!r}")

    @property
    def pot_quantum_rad(self) -> float:
        """One converter step (rad)."""
        return self.pot_range_rad / 2**self.pot_bits


class CartArmSensors:
    """Potentiometers, tachometers and strain gauges of the cart arm.

    Parameters
    ----------
    plant : systems.cart_arm.plant.CartArmPlant
        Gives the model (sensor and joint addresses, gauge weights) and the
        last applied voltages.
    rng : numpy.random.Generator
        Seeded noise source.
    params : CartArmSensorParams, optional
    noise_scale : float, optional
        Multiplies every σ (>= 0).
    quantize : bool, optional
        Apply the potentiometer converter's quantisation.
    """

    def __init__(
        self,
        plant,
        rng: np.random.Generator,
        *,
        params: CartArmSensorParams | None = None,
        noise_scale: float = 1.0,
        quantize: bool = True,
    ) -> None:
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        if not (math.isfinite(noise_scale) and noise_scale >= 0.0):
            raise ValueError(f"noise_scale must be finite and >= 0, got {noise_scale!r}")
        self.plant = plant
        self.rng = rng
        self.params = CartArmSensorParams() if params is None else params
        self.noise_scale = float(noise_scale)
        self.quantize = bool(quantize)
        built = plant.built
        model = plant.model
        self.articulated = built.articulated
        r = built.params.pulley_radius_m
        self._radius = r

        def adr(name: str) -> int:
            return int(model.sensor_adr[model.sensor(name).id])

        pos = [CART_POS_SENSOR, HUB_POS_SENSOR] + ([ELBOW_POS_SENSOR] if self.articulated else [])
        vel = [CART_VEL_SENSOR, HUB_VEL_SENSOR] + ([FOREARM_DRIVE_VEL_SENSOR] if self.articulated else [])
        self._pos_adr = tuple(adr(n) for n in pos)
        self._vel_adr = tuple(adr(n) for n in vel)
        # Shaft radians per unit of the coordinate: the cart pot turns with the pulley.
        self._shaft_per_unit = (1.0 / r,) + (1.0,) * (len(pos) - 1)
        arms = (built.params.arm, built.params.forearm)
        self._gauges = []
        for layout, hinges, arm in zip(built.layouts, built.hinge_names, arms):
            qadr = np.array([int(model.jnt_qposadr[model.joint(h).id]) for h in hinges])
            w = np.array([layout.curvature_weights(s) for s in arm.gauge_positions_m]).reshape(-1, len(hinges))
            k = np.array([float(model.jnt_stiffness[model.joint(h).id]) for h in hinges])
            moment_scale = k * layout.h / arm.bending_stiffness_n_m2  # κ_i = k_i θ_i / EI
            self._gauges.append((qadr, arm.half_thickness_m * w * moment_scale))

    # -- the model of each sensor --------------------------------------------
    def _pot(self, shaft_rad: float) -> float:
        p = self.params
        half = 0.5 * p.pot_range_rad
        x = shaft_rad + self.noise_scale * p.pot_noise_rad * self.rng.standard_normal()
        x = min(max(x, -half), half)
        if self.quantize:
            q = p.pot_quantum_rad
            x = q * round(x / q)
        return x

    def _tacho(self, shaft_rad_s: float) -> float:
        return shaft_rad_s + self.noise_scale * self.params.tacho_noise_rad_s * self.rng.standard_normal()

    def strains(self, data) -> tuple[tuple[float, ...], ...]:
        """Noise-free gauge strains per arm, ε = h κ (-), from the hinge angles in ``data``."""
        return tuple(tuple(float(v) for v in w @ data.qpos[qadr]) for qadr, w in self._gauges)

    def sample(self, t_s: float, data) -> CartArmMeasurements:
        """The measurement record at ``t_s`` (after the position stage)."""
        sd = data.sensordata
        pots = [self._pot(sd[a] * k) / k for a, k in zip(self._pos_adr, self._shaft_per_unit)]
        tachs = [self._tacho(sd[a] * k) / k for a, k in zip(self._vel_adr, self._shaft_per_unit)]
        if self.articulated:
            tachs[2] -= tachs[1]  # the forearm motor turns with φ2: θ̇2 = φ̇2 − θ̇1 (module docstring)
        sigma = self.noise_scale * self.params.strain_noise
        strains = []
        for qadr, w in self._gauges:
            eps = w @ data.qpos[qadr]
            if sigma > 0.0:
                eps = eps + sigma * self.rng.standard_normal(len(eps))
            strains.append(tuple(float(v) for v in eps))
        if not self.articulated:
            pots.append(0.0)
            tachs.append(0.0)
            strains.append(())
        return CartArmMeasurements(
            t_s=float(t_s),
            cart_x_m=float(pots[0]),
            theta1_rad=float(pots[1]),
            theta2_rad=float(pots[2]),
            cart_v_m_s=float(tachs[0]),
            theta1_dot_rad_s=float(tachs[1]),
            theta2_dot_rad_s=float(tachs[2]),
            strain1=strains[0],
            strain2=strains[1],
            v_applied=tuple(self.plant.last_voltages),
        )
