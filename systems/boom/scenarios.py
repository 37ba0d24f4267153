"""The boom's scenarios: plant, initial state, hydraulics, sensors, controller, metrics.

Each setup function takes a :class:`scenarios.runner.RunConfig` (its
``options`` already the scenario's frozen options, its ``plant`` a
:class:`BoomPlantOptions`) and returns a :class:`scenarios.system.Setup`.  Initial states are computed, not guessed:

* resting on the end stop (closed-loop measurements): the plant's ``rest``
  equilibrium (x = 0, boom hinges at their static deflection) with both
  chambers at the valve's null pressure p_s/2 (a critically lapped servo
  valve at null holds both control ports near half supply); the hydraulic
  force is then below the holding force and the stop carries the rest;
* held at a stroke (open-loop scenarios): :func:`systems.boom.model.static_state`
  gives the configuration and the cylinder force that holds it; the rod-side
  pressure is set to p_s/2 and the piston-side pressure balances the force.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

import hydraulics
from systems.boom.controllers.open_loop import CommandSchedule
from mjcf.analysis import solve_static_hinges
from systems.boom.model import Plant, PlantConfig, build_plant, static_state
from systems.boom.params.constants import SAMPLE_TIME_S
from scenarios.metrics import mean
from scenarios.system import Setup
from systems.boom.options import BoomPlantOptions, FreeVibrationOptions, PathOptions, ValveStepOptions
from systems.boom.plant import BoomPlant
from systems.boom.sensors import SensorParams, SensorSuite


def _plant(config, *, tip_mass_kg: float | None = None) -> Plant:
    """The compiled MuJoCo model; the run's plant option overrides the scenario's load.

    ``timestep_s`` changes only the integration step (the model stays the one
    tuned for the default step) unless ``retune_for_timestep`` is set.  The
    plant perturbations of :class:`BoomPlantOptions` that the model carries
    (structural damping, the arms L1/L2 with the chain re-solved, the
    cylinder's dead volumes) are applied here; without them the model is
    built exactly as before.
    """
    from systems.boom.model import DEFAULT_TIMESTEP_S

    opts: BoomPlantOptions = config.plant
    pc = PlantConfig(segments=opts.segments, timestep_s=float(opts.timestep_s),
                     tuning_timestep_s=None if opts.retune_for_timestep else DEFAULT_TIMESTEP_S)
    mass = opts.tip_mass_kg if opts.tip_mass_kg is not None else tip_mass_kg
    if mass is not None:
        boom = pc.boom.with_tip_mass(mass)
        pc = dataclasses.replace(pc, boom=boom)
    if opts.damping_scale != 1.0:
        ratios = tuple(float(z) * float(opts.damping_scale) for z in pc.boom.damping_ratios)
        pc = dataclasses.replace(pc, boom=dataclasses.replace(pc.boom, damping_ratios=ratios))
    if opts.l1_m is not None or opts.l2_m is not None:
        pc = dataclasses.replace(pc, geometry=opts.chain_geometry())
    if opts.dead_volume_scale != 1.0:
        cyl, k = pc.cylinder, float(opts.dead_volume_scale)
        pc = dataclasses.replace(pc, cylinder=dataclasses.replace(
            cyl, hose_length_a_m=cyl.hose_length_a_m * k, hose_length_b_m=cyl.hose_length_b_m * k,
            port_volume_m3=cyl.port_volume_m3 * k))
    return build_plant(pc)


def _hydraulics(built: Plant, opts: BoomPlantOptions | None = None) -> hydraulics.HydraulicsParams:
    """The hydraulics of the plant's own cylinder (one cylinder object for the model and the circuit),
    with the run's supply pressure, bulk modulus and friction perturbations (``opts``) if any."""
    params = hydraulics.HydraulicsParams(cylinder=built.config.cylinder)
    if opts is None:
        return params
    changes: dict = {}
    if opts.supply_pressure_pa is not None:
        sup = params.supply
        margin = sup.relief_pressure_pa - sup.supply_pressure_pa
        changes["supply"] = dataclasses.replace(sup, supply_pressure_pa=float(opts.supply_pressure_pa),
                                                relief_pressure_pa=float(opts.supply_pressure_pa) + margin)
    if opts.bulk_modulus_pa is not None:
        changes["fluid"] = dataclasses.replace(params.fluid, bulk_modulus_pa=float(opts.bulk_modulus_pa))
    if opts.friction_scale != 1.0:
        f, k = params.friction, float(opts.friction_scale)
        changes["friction"] = dataclasses.replace(
            f, k_cp_n=f.k_cp_n * k, k_cn_n=f.k_cn_n * k, k_vp_n_s_per_m=f.k_vp_n_s_per_m * k,
            k_vn_n_s_per_m=f.k_vn_n_s_per_m * k, k_fp_n=f.k_fp_n * k, k_fn_n=f.k_fn_n * k)
    return dataclasses.replace(params, **changes) if changes else params


def _sensors(plant: BoomPlant, config, hyd_params: hydraulics.HydraulicsParams, noise_scale: float = 1.0) -> SensorSuite:
    rng = np.random.default_rng(config.seed)
    params = SensorParams(noise_scale=noise_scale)
    transducers = hydraulics.PressureTransducers(hyd_params.transducer, rng=rng, noise_scale=noise_scale)
    return SensorSuite(plant, params, rng, transducers)


def held_state(plant: Plant, hyd_params: hydraulics.HydraulicsParams, x_m: float) -> tuple[mujoco.MjData, float, float]:
    """MjData held statically at stroke ``x_m`` and the chamber pressures that hold it."""
    qpos, force = static_state(plant, x_m)
    data = mujoco.MjData(plant.model)
    data.qpos[:] = qpos
    mujoco.mj_forward(plant.model, data)
    cyl = hyd_params.cylinder
    p_b = 0.5 * hyd_params.supply.supply_pressure_pa
    p_a = (force + cyl.piston_area_b_m2 * p_b) / cyl.piston_area_a_m2
    return data, p_a, p_b


# -- open-loop scenarios ---------------------------------------------------------


def _valve(schedule) -> CommandSchedule:
    return CommandSchedule([(t, (u,)) for t, u in schedule], ("u",), sample_time_s=SAMPLE_TIME_S)


def valve_step(config) -> Setup:
    """+u until steady speed, 0 (hold), -u; from mid-stroke (issue: hydraulics)."""
    opts: ValveStepOptions = config.options
    u_v, x0 = float(opts.u_v), float(opts.x0_m)
    built = _plant(config)
    hyd_params = _hydraulics(built, config.plant)
    data, p_a, p_b = held_state(built, hyd_params, x0)
    actuator = hydraulics.HydraulicActuator(hyd_params, p_a_pa=p_a, p_b_pa=p_b)
    phases = ((0.0, 0.0), (0.5, u_v), (2.0, 0.0), (3.5, -u_v), (5.0, 0.0))
    plant = BoomPlant(built, actuator, data)

    def metrics(series: dict) -> dict:
        t, x, xdot = series["t"], series["x"], series["xdot"]

        def window(a, b):
            return (t >= a) & (t <= b)

        ext = window(1.5, 2.0)
        hold = window(2.5, 3.5)
        ret = window(4.5, 5.0)
        return {
            "open_loop": True,
            "u_v": u_v,
            "x0_m": x0,
            "extend_speed_m_s": mean(xdot[ext]),
            "extend_speed_std_m_s": float(np.std(xdot[ext])) if ext.any() else float("nan"),
            "hold_drift_m_s": float(np.polyfit(t[hold], x[hold], 1)[0]) if hold.sum() > 2 else float("nan"),
            "retract_speed_m_s": mean(xdot[ret]),
            "peak_p_a_bar": float(np.max(series["p_a"])) / 1e5,
            "peak_p_b_bar": float(np.max(series["p_b"])) / 1e5,
            "min_p_a_bar": float(np.min(series["p_a"])) / 1e5,
            "min_p_b_bar": float(np.min(series["p_b"])) / 1e5,
            "x_min_m": float(np.min(x)),
            "x_max_m": float(np.max(x)),
            "finite": bool(np.all(np.isfinite(x)) and np.all(np.isfinite(series["p_a"]))),
        }

    return Setup(plant, _sensors(plant, config, hyd_params), _valve(phases), 5.5, "open-loop", metrics)


def free_vibration(config) -> Setup:
    """Valve closed at mid-stroke; the boom starts from the static shape it takes
    under an extra tip force and is released (the force vanishes at t = 0)."""
    opts: FreeVibrationOptions = config.options
    x0, pluck = float(opts.x0_m), float(opts.tip_force_n)
    built = _plant(config)
    hyd_params = _hydraulics(built, config.plant)
    data, p_a, p_b = held_state(built, hyd_params, x0)
    model = built.model
    # Static shape under the extra tip force: the hinge statics with the load added
    # (the closed chain is held where it is; the hydraulics then take the change).
    tip_body = model.body("tip_load").id

    data.xfrc_applied[tip_body, 2] = pluck
    solve_static_hinges(model, data, built.hinge_names)
    data.xfrc_applied[tip_body, :] = 0.0
    mujoco.mj_forward(model, data)
    actuator = hydraulics.HydraulicActuator(hyd_params, p_a_pa=p_a, p_b_pa=p_b)
    plant = BoomPlant(built, actuator, data)

    def metrics(series: dict) -> dict:
        t, z = series["t"], series["tip_z_world"]
        zc = z - mean(z[t > t[-1] - 1.0])
        i = np.where((zc[1:-1] > zc[:-2]) & (zc[1:-1] > zc[2:]) & (zc[1:-1] > 0))[0] + 1
        freq = float(1.0 / np.mean(np.diff(t[i]))) if len(i) > 2 else float("nan")
        decay = float(-np.polyfit(t[i], np.log(zc[i]), 1)[0]) if len(i) > 2 else float("nan")
        return {
            "open_loop": True,
            "tip_force_n": pluck,
            "x0_m": x0,
            "mode1_frequency_hz": freq,
            "mode1_decay_rate_1_s": decay,
            "mode1_damping_ratio": decay / (2 * math.pi * freq) if freq == freq else float("nan"),
            "initial_tip_offset_mm": 1e3 * float(zc[0]),
            "piston_drift_mm": 1e3 * float(series["x"][-1] - series["x"][0]),
            "finite": bool(np.all(np.isfinite(z))),
        }

    return Setup(plant, _sensors(plant, config, hyd_params), _valve([(0.0, 0.0)]), 8.0, "open-loop", metrics)


# -- closed-loop scenarios (thesis measurements, Ch. 6.4 and 7) -----------------

#: Settling time before the path starts (s): the controllers take over the
#: boom resting on its end stop.
SETTLE_S = 1.0
THESIS_TARGET_DEG = 50.0


@dataclass(frozen=True)
class PathSpec:
    """The reference of a measurement (thesis Sec. 6.4, Ch. 7)."""

    transition_s: float
    hold_s: float
    sine_amplitude_deg: float = 0.0
    sine_frequency_hz: float = 0.0
    sine_start_s: float = 30.0
    sine_duration_s: float = 11.0
    path_order: int = 3

    @property
    def path_start_s(self) -> float:
        return SETTLE_S

    @property
    def path_end_s(self) -> float:
        return SETTLE_S + self.transition_s

    @property
    def has_sine(self) -> bool:
        return self.sine_amplitude_deg > 0.0

    @property
    def duration_s(self) -> float:
        if self.has_sine:
            return max(self.sine_start_s + self.sine_duration_s, self.path_end_s + self.hold_s)
        return self.path_end_s + self.hold_s

    def trajectory(self, geometry):
        from vdc.trajectory import CubicPath, Sine, SmoothPath, Trajectory

        q0, qf = geometry.rest_angle_rad, math.radians(THESIS_TARGET_DEG)
        if self.path_order == 3:
            path = CubicPath(q0, qf, self.path_start_s, self.path_end_s)
        else:
            path = SmoothPath(q0, qf, self.path_start_s, self.path_end_s, order=self.path_order)
        sine = None
        if self.has_sine:
            sine = Sine(math.radians(self.sine_amplitude_deg), self.sine_frequency_hz, self.sine_start_s)
        return Trajectory(path, sine)


def _closed_loop(config, spec: PathSpec, *, plant_tip_mass_kg: float | None = None) -> Setup:
    from systems.boom.controllers.p import PController
    from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry
    from systems.boom.controllers import PSettings, VDCSettings
    from systems.boom.metrics import adaptation_metrics, tracking_metrics
    from systems.boom.controllers.vdc.controller import VDCController
    from systems.boom.controllers.vdc.observer import BoomObserver

    built = _plant(config, tip_mass_kg=plant_tip_mass_kg)
    plant_hyd = _hydraulics(built, config.plant)
    # The controller's own model: the thesis boom and circuit, whatever the plant carries.
    hyd_params = plant_hyd if not config.plant.perturbed else hydraulics.HydraulicsParams()
    boom, geometry, bodies = BoomParams(), ClosedChainGeometry(), ClosedChainBodies()
    trajectory = spec.trajectory(geometry)
    settings = config.resolved_settings
    adapt = bool(getattr(settings, "adapt", False))
    if adapt:
        from systems.boom.controllers.vdc.observer.load import LoadAwareObserver

        observer = LoadAwareObserver.from_params(boom, geometry, sample_time_s=SAMPLE_TIME_S)
    else:
        observer = BoomObserver.from_params(boom, geometry, sample_time_s=SAMPLE_TIME_S)
    opts: PathOptions = config.options
    info_gov: dict = {}
    regovern = None
    if spec.has_sine:
        requested_trajectory = trajectory
        trajectory, info_gov = _governed(trajectory, spec, opts, hyd_params, geometry, boom, bodies,
                                         config.controller)
        if adapt and opts.governor:
            regovern = _regovernor(requested_trajectory, spec, opts, hyd_params, geometry, boom, bodies,
                                   config.controller, info_gov)
    info: dict = {}
    if config.controller == "vdc":
        assert isinstance(settings, VDCSettings)
        controller = VDCController(boom, geometry, bodies, hyd_params, settings.gains, trajectory, observer,
                                   conditioning=settings.conditioning, adapt=adapt,
                                   adaptation_gains=_adaptation_gains(settings), regovern=regovern,
                                   compiled=settings.compiled)
        info["gains"] = settings.name
        info["derivatives"] = settings.derivatives
    else:
        assert isinstance(settings, PSettings)
        from systems.boom.controllers.vdc.flexible_link import StaticDeflectionTable
        from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics

        kin = ClosedChainKinematics(geometry, hyd_params.cylinder)
        table = StaticDeflectionTable(boom, geometry, theta_min_rad=kin.theta_min - 0.05,
                                      theta_max_rad=kin.theta_max + 0.05, axial_gravity=True)
        controller = PController(geometry, settings.gains, trajectory, observer, boom_length_m=boom.total_length_m,
                                 static_tip=lambda th: table.lookup(th)[0], cylinder=hyd_params.cylinder)
        info["gains"] = None
        info["kp_v_per_m"] = controller.kp_v_per_m
    p_null = 0.5 * plant_hyd.supply.supply_pressure_pa
    actuator = hydraulics.HydraulicActuator(plant_hyd, p_a_pa=p_null, p_b_pa=p_null)
    plant = BoomPlant(built, actuator)
    sensors = _sensors(plant, config, plant_hyd, noise_scale=opts.sensor_noise_scale)
    limit = hyd_params.valve.command_limit_v

    def metrics(series: dict) -> dict:
        out = {
            "transition_s": spec.transition_s,
            "plant_tip_mass_kg": built.config.boom.tip.mass_kg,
            "controller_tip_mass_kg": boom.tip.mass_kg,
            "noise_scale": sensors.params.noise_scale,
        }
        out.update(tracking_metrics(
            series, path_start_s=spec.path_start_s, path_end_s=spec.path_end_s, valve_limit_v=limit,
            sine_start_s=spec.sine_start_s if spec.has_sine else None,
            sine_frequency_hz=spec.sine_frequency_hz if spec.has_sine else None,
        ))
        out.update(info_gov)
        # the pressure limits' booked volumes over the run (m³): cavitation refill (> 0) and relief spill
        # (< 0, booked as a magnitude) of each chamber (hydraulics.HydraulicActuator's counters)
        out["cavitation_refill_m3"] = max(actuator.volume_limit_a_m3, 0.0) + max(actuator.volume_limit_b_m3, 0.0)
        out["relief_spill_m3"] = max(-actuator.volume_limit_a_m3, 0.0) + max(-actuator.volume_limit_b_m3, 0.0)
        if config.controller == "vdc":
            out["adapt"] = adapt
            # what ran (decided at the controller's reset), with the reason where it was not compiled
            why = controller.compiled_reason
            out["controller_step"] = "compiled" if controller.compiled else ("python" if why is None
                                                                            else f"python ({why})")
            if adapt:
                out.update(adaptation_metrics(series, controller.adaptation.adapter.parameters,
                                              path_end_s=spec.path_end_s,
                                              true_tip_mass_kg=built.config.boom.tip.mass_kg))
        return out

    def scene(series: dict) -> dict:
        return tip_points(built, series)

    return Setup(plant, sensors, controller, spec.duration_s, config.controller, metrics, info=info, scene=scene)


def _adaptation_gains(settings):
    groups = getattr(settings, "adapt_groups", None)
    if groups is None:
        return None
    from systems.boom.controllers.vdc.adaptive import AdaptationGains

    return AdaptationGains(groups=tuple(groups))


#: The governor's margin per controller and limiting mechanism of the pure-sine model (fraction of the
#: pure-sine limit the governed sine may use; ``"pressure"``: cavitation while braking, 1 Hz; ``"command"``:
#: the ±10 V valve command, 3-10 Hz) when ``governor_margin`` is not given; measured on measurements 2-4
#: (seed 0): docs/boom.md ("Governor margin").  Another mechanism (the stroke end) gets the smaller one.
#: The VDC's 0.895 at 1 Hz: the largest with no cavitation refill on seeds 0-4 (0.90 refilled on seed 3).
GOVERNOR_MARGINS = {"vdc": {"pressure": 0.895, "command": 0.96}, "p": {"pressure": 0.55, "command": 0.55}}


def governor_margin(opts: PathOptions, controller: str, limiting: str = "pressure") -> float:
    """The margin the governor applies for ``controller`` where ``limiting`` binds: the option's, else
    :data:`GOVERNOR_MARGINS`'."""
    if opts.governor_margin is not None:
        return float(opts.governor_margin)
    if controller not in GOVERNOR_MARGINS:
        raise ValueError(f"no governor margin for controller {controller!r}; known: {', '.join(GOVERNOR_MARGINS)}")
    margins = GOVERNOR_MARGINS[controller]
    return margins.get(limiting, min(margins.values()))


def pure_sine_model(hyd_params, geometry, boom, bodies):
    """The feasibility model of the plant's pure-sine limit (the one :mod:`systems.boom.studies.limits`
    measures open loop): the structural damping of the first mode (a pure joint sine leaves the beam to
    its own damping, whatever the controller), the plant's first clamped mode
    (:data:`~systems.boom.studies.feasibility.PLANT_MODE1_FREQUENCY_HZ`, scaled with the FE's for another
    tip load) and the plant's pressure limits (no cavitation refill, no relief spill)."""
    from systems.boom.studies.feasibility import PLANT_MODE1_FREQUENCY_HZ, SineFeasibility
    from systems.boom.params import BoomParams

    def fe_f1(b):
        return float(SineFeasibility.from_params(hyd_params, geometry, b, bodies).mode_frequencies_hz[0])

    f1 = PLANT_MODE1_FREQUENCY_HZ * fe_f1(boom) / fe_f1(BoomParams())
    return SineFeasibility.from_params(hyd_params, geometry, boom, bodies, mode1_damping_ratio=boom.damping_ratios[0],
                                       mode1_frequency_hz=f1, pressure_limits="plant", margin=1.0)


def _governed(trajectory, spec: PathSpec, opts: PathOptions, hyd_params, geometry, boom, bodies, controller: str):
    """The sine scaled to ``margin`` × the plant's pure-sine limit (:func:`pure_sine_model`), and its metrics entries."""
    from systems.boom.controllers.vdc.reference import GovernedTrajectory

    requested = math.radians(spec.sine_amplitude_deg)
    if not opts.governor:
        info = {"governor": False, "governor_margin": governor_margin(opts, controller)}
        info["governed_amplitude_deg"] = spec.sine_amplitude_deg
        return GovernedTrajectory(trajectory, trajectory), info
    limit = pure_sine_model(hyd_params, geometry, boom, bodies).max_amplitude(
        math.radians(THESIS_TARGET_DEG), spec.sine_frequency_hz)
    feasible = limit.amplitude_rad
    margin = governor_margin(opts, controller, limit.limiting)
    info = {"governor": True, "governor_margin": margin, "governor_limiting": limit.limiting}
    governed = min(requested, margin * feasible)
    info["feasible_amplitude_deg"] = math.degrees(feasible)
    info["governed_amplitude_deg"] = math.degrees(governed)
    return GovernedTrajectory(trajectory, trajectory.with_sine_amplitude(governed)), info


def _regovernor(trajectory, spec: PathSpec, opts: PathOptions, hyd_params, geometry, boom, bodies, controller, info):
    """``mass_kg -> governed trajectory`` for an adaptive VDC (the governor re-run for the adapted load).

    The chosen amplitudes land in ``info`` (``regoverned_*``) for ``metrics.json``.
    """

    def regovern(mass_kg: float):
        traj, inf = _governed(trajectory, spec, opts, hyd_params, geometry, boom.with_tip_mass(mass_kg), bodies,
                              controller)
        info["regoverned_tip_mass_kg"] = float(mass_kg)
        info["regoverned_feasible_amplitude_deg"] = inf.get("feasible_amplitude_deg")
        info["regoverned_amplitude_deg"] = inf.get("governed_amplitude_deg")
        return traj

    return regovern


def tip_points(built: Plant, series: dict) -> dict:
    """``write_recording`` keywords: the reference and estimated tip points (world, per sample)."""
    from systems.boom.scene import tip_arc_to_xz, xz_to_world

    data = built.make_data()
    pivot = data.site("pivot").xpos
    length = built.config.boom.total_length_m
    out = {}
    points: dict[str, np.ndarray] = {}
    if np.isfinite(series["tip_ref"]).any():
        points["world/tip/ref"] = xz_to_world(tip_arc_to_xz(series["theta_ref"], series["tip_ref"], length_m=length,
                                                            pivot_xz=(pivot[0], pivot[2])))
    if np.isfinite(series["tip_est"]).any():
        points["world/tip/estimate"] = xz_to_world(tip_arc_to_xz(series["theta"], series["tip_est"], length_m=length,
                                                                 pivot_xz=(pivot[0], pivot[2])))
    if points:
        out["points"] = points
    return out


def measurement1(config) -> Setup:
    """Thesis measurement 1: 22.68° → 50° (the thesis' cubic with ``path_order=3``,
    by default the septic path).  Fig. 6.1 says 3 s, Ch. 7
    says 5 s; 3 s is the default and ``transition_s`` selects either."""
    opts = config.options
    # measurement 1 has no sine: its options are refused, not ignored
    given = [f"{name}={getattr(opts, name)!r}" for name, default in
             (("sine_amplitude_deg", None), ("sine_frequency_hz", None), ("sine_start_s", None),
              ("governor", True), ("governor_margin", None)) if getattr(opts, name) != default]
    if given:
        raise ValueError(f"option {', '.join(given)} does not apply to measurement1 (no sine; the sine options are "
                         f"measurement2-4's and payload's); its options: transition_s, sensor_noise_scale, path_order")
    transition = opts.transition_s if opts.transition_s is not None else 3.0
    return _closed_loop(config, PathSpec(transition_s=transition, hold_s=9.0, path_order=opts.path_order))


def _sine_measurement(config, frequency_hz: float, *, plant_tip_mass_kg=None) -> Setup:
    transition = config.options.transition_s if config.options.transition_s is not None else 10.0
    opts = config.options
    amplitude = 2.0 if opts.sine_amplitude_deg is None else opts.sine_amplitude_deg
    frequency = frequency_hz if opts.sine_frequency_hz is None else opts.sine_frequency_hz
    spec = PathSpec(transition_s=transition, hold_s=0.0, sine_amplitude_deg=amplitude, sine_frequency_hz=frequency,
                    sine_start_s=30.0 if opts.sine_start_s is None else opts.sine_start_s,
                    path_order=opts.path_order)
    if spec.sine_start_s < spec.path_end_s + 2.0:
        raise ValueError(f"sine_start_s must be at least 2 s after the path ends ({spec.path_end_s + 2.0:g} s), "
                         f"got {spec.sine_start_s!r}")
    return _closed_loop(config, spec, plant_tip_mass_kg=plant_tip_mass_kg)


def measurement2(config) -> Setup:
    return _sine_measurement(config, 1.0)


def measurement3(config) -> Setup:
    return _sine_measurement(config, 3.0)


def measurement4(config) -> Setup:
    return _sine_measurement(config, 10.0)


def payload(config) -> Setup:
    """Measurement 2 with the plant's tip load 50 % above the controller's model."""
    from systems.boom.params import BoomParams

    return _sine_measurement(config, 1.0, plant_tip_mass_kg=1.5 * BoomParams().tip.mass_kg)
