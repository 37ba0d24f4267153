"""The slider-crank's scenarios (seed 003, Sec. 4.1): the crank's prescribed motions.

``slider-crank-constant-speed`` (Fig. 6): dθ/dτ = 0.2 (693 rad/s) from θ = 0,
rod undeformed at rest relative to the rigid motion (the paper's
q(0) = 0, q̇(0) = [0.2 0 ...]).  ``slider-crank-trapezoid`` (Fig. 7): the
trapezoidal speed 0 → 0.2 → 0, ``case`` 1 (40, 110, 150) or 2 (50, 100, 150),
from rest.  Both last ``duration_tau`` (300: 86.6 ms) and may add the 49 N
disturbance on the slider (50 ≤ τ ≤ 200).  ``slider-crank-constant-speed``
with ``drive=constant_current`` drives the motor at the constant current of
the crank's viscous loss instead (an uncontrolled motor, its speed free).
"""

from __future__ import annotations

from functools import partial

import numpy as np

from scenarios.system import Setup
from systems.slider_crank.params import SliderCrankParams


def disturbance_force(params: SliderCrankParams):
    """``t_s -> F`` (N): F on the slider while start_tau ≤ ω_T t ≤ end_tau (Sec. 4.2.1)."""
    dist, wt = params.disturbance, params.omega_t_rad_s

    def force(t_s: float) -> float:
        return dist.force_n if dist.start_tau <= wt * t_s <= dist.end_tau else 0.0

    return force


def _setup(config, trajectory, duration_tau: float, disturbance: bool, metrics, theta_dot0: float,
           constant_current_a: float | None = None) -> Setup:
    from systems.slider_crank.controllers import ReferenceRecorder
    from systems.slider_crank.plant import SliderCrankPlant
    from systems.slider_crank.sensors import SliderCrankSensors

    params = SliderCrankParams()
    prescribed = trajectory if constant_current_a is None else None
    plant = SliderCrankPlant(params, segments=config.plant.segments, timestep_s=config.plant.timestep_s,
                             current_loop=config.plant.current_loop, prescribed=prescribed,
                             disturbance=disturbance_force(params) if disturbance else None)
    plant.reset(0.0, theta_dot0)
    sensors = SliderCrankSensors(plant, np.random.default_rng(config.seed))
    info = {"open_loop": True, "omega_t_rad_s": params.omega_t_rad_s, "duration_tau": duration_tau,
            "rod_frequencies_hz": [float(f) for f in plant.tuning.frequencies_hz[:3]],
            "fe_frequencies_hz": [float(f) for f in plant.tuning.targets.frequencies_hz],
            "rod_damping_ratios": [float(z) for z in plant.tuning.damping_ratios[:3]]}
    if constant_current_a is not None:
        info["constant_current_a"] = constant_current_a
    recorder = ReferenceRecorder(trajectory, 0.0 if constant_current_a is None else constant_current_a)
    return Setup(plant, sensors, recorder, duration_tau / params.omega_t_rad_s, "open-loop",
                 metrics, info=info)


def constant_speed(config) -> Setup:
    """``slider-crank-constant-speed`` (:class:`systems.slider_crank.options.ConstantSpeedOptions`)."""
    from systems.slider_crank.metrics import constant_speed_metrics
    from systems.slider_crank.trajectories import ConstantSpeed

    o, params = config.options, SliderCrankParams()
    trajectory = ConstantSpeed(o.speed, params.omega_t_rad_s)
    metrics = partial(constant_speed_metrics, params=params, speed=o.speed)
    current = None
    if o.drive == "constant_current":
        # the crank's viscous loss at the set speed: the mean current that keeps it on average (the rod's
        # own damping costs another ~0.5 %, a drift of ~0.2 % of the speed over τ = 300)
        motor = params.motor
        current = (motor.gear_ratio**2 * motor.viscous_damping_n_m_s_rad * o.speed * params.omega_t_rad_s
                   / (motor.gear_ratio * motor.torque_constant_n_m_a))
    return _setup(config, trajectory, o.duration_tau, o.disturbance, metrics, o.speed * params.omega_t_rad_s,
                  current)


def trapezoid(config) -> Setup:
    """``slider-crank-trapezoid`` (:class:`systems.slider_crank.options.TrapezoidOptions`)."""
    from systems.slider_crank.metrics import trapezoid_metrics
    from systems.slider_crank.trajectories import Trapezoid

    o, params = config.options, SliderCrankParams()
    trajectory = Trapezoid(*o.taus, omega_t_rad_s=params.omega_t_rad_s)
    metrics = partial(trapezoid_metrics, params=params, taus=o.taus)
    return _setup(config, trajectory, o.duration_tau, o.disturbance, metrics, 0.0)


def _vsc_setup(config, trajectory, gains, mode: str, metrics, theta_dot0: float) -> Setup:
    from systems.slider_crank.controllers.vsc import VSCController
    from systems.slider_crank.plant import SliderCrankPlant
    from systems.slider_crank.sensors import SliderCrankSensors

    from dataclasses import replace

    o, params = config.options, SliderCrankParams()
    chosen = config.resolved_settings
    gains = replace(gains, boundary=chosen.boundary, kappa=chosen.kappa, mapping=chosen.mapping,
                    rod_gain_scale=chosen.rod_gain_scale)
    plant = SliderCrankPlant(params, segments=config.plant.segments, timestep_s=config.plant.timestep_s,
                             current_loop=config.plant.current_loop,
                             disturbance=disturbance_force(params) if o.disturbance else None)
    plant.reset(0.0, theta_dot0)
    sensors = SliderCrankSensors(plant, np.random.default_rng(config.seed))
    tuning = plant.tuning
    controller = VSCController(params, gains, trajectory, mode,
                               omega1_rad_s=2 * np.pi * float(tuning.targets.frequencies_hz[0]),
                               zeta1=float(tuning.damping_ratios[0]))
    info = {"gains": gains.name, "boundary": gains.boundary, "kappa": gains.kappa, "mapping": gains.mapping,
            "rod_gain_scale": gains.rod_gain_scale, "omega_t_rad_s": params.omega_t_rad_s, "duration_tau": o.duration_tau,
            "disturbance": o.disturbance}
    return Setup(plant, sensors, controller, o.duration_tau / params.omega_t_rad_s, config.controller, metrics,
                 info=info)


def vsc_speed(config) -> Setup:
    """``slider-crank-vsc-speed``: eq. 30 holds dθ/dτ = 0.2 from the Fig. 6 start (Figs. 8, 9)."""
    from systems.slider_crank.controllers.vsc import SPEED_GAINS
    from systems.slider_crank.metrics import vsc_speed_metrics
    from systems.slider_crank.trajectories import ConstantSpeed

    params = SliderCrankParams()
    trajectory = ConstantSpeed(0.2, params.omega_t_rad_s)
    metrics = partial(vsc_speed_metrics, params=params, speed=0.2, boundary=SPEED_GAINS.boundary)
    return _vsc_setup(config, trajectory, SPEED_GAINS, "speed", metrics, 0.2 * params.omega_t_rad_s)


def vsc_track(config) -> Setup:
    """``slider-crank-vsc-track``: eq. 31 tracks case 1's trapezoid from rest (Figs. 10, 11)."""
    from systems.slider_crank.controllers.vsc import TRACK_GAINS
    from systems.slider_crank.metrics import vsc_track_metrics
    from systems.slider_crank.options import TRAPEZOID_CASES
    from systems.slider_crank.trajectories import Trapezoid

    params = SliderCrankParams()
    taus = TRAPEZOID_CASES[1]
    trajectory = Trapezoid(*taus, omega_t_rad_s=params.omega_t_rad_s)
    metrics = partial(vsc_track_metrics, params=params, taus=taus, boundary=TRACK_GAINS.boundary)
    return _vsc_setup(config, trajectory, TRACK_GAINS, "track", metrics, 0.0)
