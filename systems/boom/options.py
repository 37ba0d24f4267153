"""Run options of the boom: the plant's and each scenario's (frozen, validated)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from systems.boom.params.constants import BOOM_DEFAULT_SEGMENTS as DEFAULT_SEGMENTS
from systems.boom.params.constants import BOOM_DEFAULT_TIMESTEP_S as DEFAULT_TIMESTEP_S
from systems.boom.params.constants import BOOM_MAX_SEGMENTS as MAX_SEGMENTS
from systems.boom.params.constants import BOOM_MIN_SEGMENTS as MIN_SEGMENTS
from systems.boom.params.constants import SAMPLE_TIME_S

# The physical ranges of the boom's numeric inputs, in one place (``run --plant/--option``, ``boom-modes``,
# sweeps and tunes all read them): beyond them the model is no longer the thesis' boom (a 1e6 kg tip load
# bends the 6 m steel boom 3.5 m, a 1e12 N pluck leaves the linear range of every joint).
#: Tip load of the plant (kg): 0 to 5x the thesis' 60 kg.
TIP_MASS_RANGE_KG = (0.0, 300.0)
#: Flexible length of the textbook beam of ``boom-modes`` (m).
LENGTH_RANGE_M = (0.1, 20.0)
#: The extra tip force of ``free-vibration`` (N, up +): at most about the tip load's weight, 3 kN.
TIP_FORCE_RANGE_N = (-3000.0, 3000.0)
#: Multiplier of every sensor noise and bias standard deviation.
NOISE_SCALE_RANGE = (0.0, 100.0)
#: The shortest physics step (s): 200 sub-steps of the 2 ms control period (a 1 ns step left a run of one
#: control period within the physics-step budget).
MIN_TIMESTEP_S = 1e-5
#: Start of a measurement's sine (s): within the longest run (600 s).
SINE_START_RANGE_S = (0.0, 600.0)


@dataclass(frozen=True)
class BoomPlantOptions:
    """Run options of the boom plant.

    Attributes
    ----------
    segments : int
        Boom hinges N of the segmented flexible boom.
    tip_mass_kg : float or None
        Tip load of the plant (kg); ``None``: the scenario's own (the
        thesis' 60 kg, or 90 kg in ``payload``).  The controller's model
        always carries the thesis load.
    timestep_s : float
        Physics step (s).  It changes only the integration step: the boom's
        modal armature, hinge stiffness and damping and the constraints'
        softness stay the ones tuned for the default 0.5 ms, so it must be
        at most 0.5 ms, and the 2 ms control period a whole number of steps.
    retune_for_timestep : bool
        Re-derive the Δt-dependent model (armature, damping tendons,
        constraint softness) for ``timestep_s`` instead (steps up to 2 ms;
        a different model for every step).

    Plant perturbations (robustness sweeps, :mod:`scenarios.sweep`).  They
    change the simulated plant only: the controller and its observer keep
    their nominal model (the thesis values), which is the point of a
    robustness study.  The defaults leave the plant exactly as it is.

    supply_pressure_pa : float or None
        Supply pressure p_s of the plant's circuit (Pa gauge); ``None``: 200 bar.
        The relief valve stays 30 bar above it.
    bulk_modulus_pa : float or None
        Effective bulk modulus β of the plant's oil (Pa); ``None``: 1.2 GPa.
    friction_scale : float
        Multiplies the piston friction's Coulomb, viscous and break-away
        coefficients (k_c, k_v, k_f of eq. 5.121-5.123).
    dead_volume_scale : float
        Multiplies both chambers' dead volumes (hose lengths and port volume).
    damping_scale : float
        Multiplies the boom's structural (modal) damping ratios of modes 1-2.
    l1_m, l2_m : float or None
        Arm lengths L1, L2 of the reconstructed base (m); ``None``: the
        equal-arm reconstruction (0.6203 m).  The chain is re-solved: with
        one of them given the other is solved so that the cylinder is still
        570 mm long at the 22.68° rest angle (both measurements kept); with
        both given the rest angle is kept and the cylinder's pin-to-pin
        length at x = 0 follows from them.
    """

    segments: int = DEFAULT_SEGMENTS
    tip_mass_kg: float | None = None
    timestep_s: float = DEFAULT_TIMESTEP_S
    retune_for_timestep: bool = False
    supply_pressure_pa: float | None = None
    bulk_modulus_pa: float | None = None
    friction_scale: float = 1.0
    dead_volume_scale: float = 1.0
    damping_scale: float = 1.0
    l1_m: float | None = None
    l2_m: float | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.segments, int) and MIN_SEGMENTS <= self.segments <= MAX_SEGMENTS):
            raise ValueError(f"segments must be an integer in [{MIN_SEGMENTS}, {MAX_SEGMENTS}], got {self.segments!r}")
        _check_real(self.tip_mass_kg, "tip_mass_kg", *TIP_MASS_RANGE_KG, optional=True, unit="kg")
        if not isinstance(self.retune_for_timestep, bool):
            raise ValueError(f"retune_for_timestep must be true or false, got {self.retune_for_timestep!r}")
        dt = self.timestep_s
        longest = SAMPLE_TIME_S if self.retune_for_timestep else DEFAULT_TIMESTEP_S
        if isinstance(dt, bool) or not (isinstance(dt, (int, float)) and math.isfinite(dt)
                                        and MIN_TIMESTEP_S <= dt <= longest):
            hint = "" if self.retune_for_timestep else (
                " (the step the model is tuned for; retune_for_timestep=true allows up to 0.002 s)")
            raise ValueError(f"timestep_s must be in [{MIN_TIMESTEP_S:g}, {longest:g}] s{hint}, got {dt!r}")
        steps = SAMPLE_TIME_S / dt
        if abs(steps - round(steps)) > 1e-9 * steps:
            raise ValueError(f"timestep_s must divide the {SAMPLE_TIME_S:g} s control period into whole steps "
                             f"(0.002/n s), got {dt!r} ({steps:.6g} steps)")
        _check_real(self.supply_pressure_pa, "supply_pressure_pa", 10e5, 400e5, optional=True, unit="Pa")
        _check_real(self.bulk_modulus_pa, "bulk_modulus_pa", 1e7, 1e11, optional=True, unit="Pa")
        _check_real(self.friction_scale, "friction_scale", 0.0, 10.0)
        _check_real(self.dead_volume_scale, "dead_volume_scale", 0.01, 100.0)
        _check_real(self.damping_scale, "damping_scale", 0.0, 50.0)
        _check_real(self.l1_m, "l1_m", 0.3, 1.5, optional=True, unit="m")
        _check_real(self.l2_m, "l2_m", 0.3, 1.5, optional=True, unit="m")
        if self.l1_m is not None or self.l2_m is not None:
            self.chain_geometry()  # raises ValueError for a chain that does not close or fit the stroke

    def chain_geometry(self):
        """The closed chain of the plant (:class:`params.ClosedChainGeometry`), re-solved for ``l1_m``/``l2_m``."""
        from hydraulics.params import CylinderParams
        from systems.boom.params import ClosedChainGeometry

        nominal = ClosedChainGeometry()
        if self.l1_m is None and self.l2_m is None:
            return nominal
        psi = math.radians(nominal.q_horizontal_deg + nominal.rest_angle_deg)
        c0 = nominal.cylinder_min_length_m
        if self.l1_m is not None and self.l2_m is not None:
            l1, l2 = float(self.l1_m), float(self.l2_m)
            c0 = math.sqrt(l1 * l1 + l2 * l2 - 2.0 * l1 * l2 * math.cos(psi))
        else:
            known = float(self.l1_m if self.l1_m is not None else self.l2_m)
            disc = c0 * c0 - (known * math.sin(psi)) ** 2
            if disc < 0.0:
                raise ValueError(f"no closed chain with an arm of {known!r} m keeps the cylinder at {c0} m at rest")
            other = known * math.cos(psi) + math.sqrt(disc)
            l1, l2 = (known, other) if self.l1_m is not None else (other, known)
        try:
            geo = ClosedChainGeometry(cylinder_min_length_m=c0, l1_m=l1, l2_m=l2)
            geo.check_stroke(CylinderParams().stroke_m)
        except ValueError as exc:
            raise ValueError(f"l1_m={self.l1_m!r}, l2_m={self.l2_m!r}: {exc}") from None
        return geo

    @property
    def perturbed(self) -> bool:
        """Any plant perturbation set (the plant differs from the controller's model beyond the load)."""
        return (self.supply_pressure_pa, self.bulk_modulus_pa, self.friction_scale, self.dead_volume_scale,
                self.damping_scale, self.l1_m, self.l2_m) != (None, None, 1.0, 1.0, 1.0, None, None)


def _check_real(value, name: str, lo: float, hi: float, *, optional: bool = False, unit: str = "") -> None:
    if value is None and optional:
        return
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and lo <= value <= hi):
        raise ValueError(f"{name} must be a number in [{lo:g}, {hi:g}]{(' ' + unit) if unit else ''}, got {value!r}")


@dataclass(frozen=True)
class ValveStepOptions:
    """``valve-step``: voltage step size ``u_v`` (V, in (0, 10]) from stroke ``x0_m`` (m)."""

    u_v: float = 0.5
    x0_m: float = 0.15

    def __post_init__(self) -> None:
        if not 0.0 < self.u_v <= 10.0:
            raise ValueError(f"valve-step voltage must be in (0, 10] V, got {self.u_v!r}")
        _check_stroke(self.x0_m)


@dataclass(frozen=True)
class FreeVibrationOptions:
    """``free-vibration``: held at stroke ``x0_m`` (m), plucked by ``tip_force_n`` (N, up +)."""

    x0_m: float = 0.15
    tip_force_n: float = -300.0

    def __post_init__(self) -> None:
        _check_stroke(self.x0_m)
        _check_real(self.tip_force_n, "tip_force_n", *TIP_FORCE_RANGE_N, unit="N")


def _check_stroke(x0_m: float) -> None:
    if not 0.0 <= x0_m <= 0.3:
        raise ValueError(f"x0_m must be a stroke in [0, 0.3] m, got {x0_m!r}")


@dataclass(frozen=True)
class PathOptions:
    """Options of the closed-loop measurements.

    Attributes
    ----------
    transition_s : float or None
        Duration of the cubic path (s); ``None``: the scenario's (3 s for
        measurement 1 as in Fig. 6.1 — Ch. 7 says 5 s —, 10 s for the sines).
    sensor_noise_scale : float
        Multiplies every sensor noise and bias standard deviation.
    path_order : {3, 5, 7}
        Polynomial order of the rest-to-rest path (:class:`vdc.trajectory.SmoothPath`):
        3 is the thesis' cubic (eq. 6.4-6.12); 5 and 7 keep the acceleration
        (and, for 7, the jerk) continuous, which the first-mode feed-forward
        needs for the tip to follow the path.
    governor : bool
        Scale a requested sine to the amplitude the actuator can deliver
        (:mod:`systems.boom.studies.feasibility`, :class:`systems.boom.controllers.vdc.reference.GovernedTrajectory`);
        ``theta_ref`` stays the request, ``theta_gov`` is followed.  False:
        the request as it is (the thesis' 2°).
    governor_margin : float or None
        The governor asks for at most this fraction of the plant's pure-sine
        limit (the feasibility model matched to the open-loop limit-finder,
        :func:`systems.boom.scenarios.pure_sine_model`), 0 < margin ≤ 1;
        ``None``: the controller's own for the mechanism that limits the
        sine (:data:`systems.boom.scenarios.GOVERNOR_MARGINS`, measured per
        controller and mechanism: docs/boom.md, "Governor margin"); a given
        margin applies whatever the mechanism.
    sine_amplitude_deg, sine_frequency_hz : float or None
        The requested sine (deg, Hz) of measurements 2-4 and ``payload``;
        ``None``: the scenario's (2° at 1, 3, 10 Hz, thesis Ch. 7).
    sine_start_s : float or None
        Start of the sine (s; ``None``: 30 s); it must leave the path at
        least 2 s to settle.
    """

    transition_s: float | None = None
    sensor_noise_scale: float = 1.0
    path_order: int = 7
    governor: bool = True
    governor_margin: float | None = None
    sine_amplitude_deg: float | None = None
    sine_frequency_hz: float | None = None
    sine_start_s: float | None = None

    def __post_init__(self) -> None:
        if self.transition_s is not None and not (math.isfinite(self.transition_s)
                                                  and 0.01 <= self.transition_s <= 3600.0):
            raise ValueError(f"transition_s must be a time in [0.01, 3600] s, got {self.transition_s!r}")
        _check_real(self.sensor_noise_scale, "sensor_noise_scale", *NOISE_SCALE_RANGE)
        _check_real(self.sine_start_s, "sine_start_s", *SINE_START_RANGE_S, optional=True, unit="s")
        if self.path_order not in (3, 5, 7) or isinstance(self.path_order, bool):
            raise ValueError(f"path_order must be 3, 5 or 7, got {self.path_order!r}")
        if self.sine_amplitude_deg is not None and not (
                math.isfinite(self.sine_amplitude_deg) and 0.0 < self.sine_amplitude_deg <= 10.0):
            raise ValueError(f"sine_amplitude_deg must be in (0, 10] deg, got {self.sine_amplitude_deg!r}")
        if self.sine_frequency_hz is not None and not (
                math.isfinite(self.sine_frequency_hz) and 0.0 < self.sine_frequency_hz <= 50.0):
            raise ValueError(f"sine_frequency_hz must be in (0, 50] Hz, got {self.sine_frequency_hz!r}")
        if self.governor_margin is not None and (
                isinstance(self.governor_margin, bool) or not isinstance(self.governor_margin, (int, float))
                or not (math.isfinite(self.governor_margin) and 0.0 < self.governor_margin <= 1.0)):
            raise ValueError(f"governor_margin must be in (0, 1], got {self.governor_margin!r}")
        if not isinstance(self.governor, bool):
            raise ValueError(f"governor must be true or false, got {self.governor!r}")
