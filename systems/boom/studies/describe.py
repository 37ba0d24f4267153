"""``describe``: the default model as built, as a JSON-ready dict."""

from __future__ import annotations

import math

from systems.boom.model import Plant, PlantConfig, build_plant


def describe_plant(plant: Plant) -> dict:
    """Geometry, physics, sensors and masses of a built plant (SI units)."""
    cfg = plant.config
    geo, boom, bodies = cfg.geometry, cfg.boom, cfg.bodies
    model = plant.model
    tuning = plant.tuning
    return {
        "geometry": {
            "rest_angle_deg": geo.rest_angle_deg,
            "cylinder_min_length_m": geo.cylinder_min_length_m,
            "stroke_m": cfg.cylinder.stroke_m,
            "full_stroke_angle_deg": math.degrees(geo.theta_at_stroke(cfg.cylinder.stroke_m)),
            "l1_m": geo.l1,
            "l2_m": geo.l2,
            "a1_deg": geo.a1_deg,
            "a2_deg": geo.a2_deg,
            "q_horizontal_deg": geo.q_horizontal_deg,
            "phi_q_deg": math.degrees(geo.phi_q_rad),
            "bore_m": cfg.cylinder.bore_m,
            "rod_m": cfg.cylinder.rod_m,
            "boom_length_m": boom.total_length_m,
            "clamp_offset_m": boom.clamp_offset_m(geo),
            "flexible_length_m": boom.flexible_length_m(geo),
            "imu_arc_positions_m": [f * boom.flexible_length_m(geo) for f in cfg.imu_arc_fractions],
        },
        "physics": {
            "timestep_s": model.opt.timestep,
            "integrator": cfg.integrator,
            "segments": cfg.segments,
            "nq": model.nq,
            "nv": model.nv,
            "nu": model.nu,
            "nbody": model.nbody,
            "stability_number": tuning.stability_number,
            "slowed_modes": tuning.slowed_modes,
            "boom_frequencies_hz": tuning.frequencies_hz[:5].tolist(),
            "fe_frequencies_hz": tuning.targets.frequencies_hz.tolist(),
            "boom_damping_ratios": tuning.damping_ratios[:5].tolist(),
            "rayleigh_alpha_1_s": tuning.targets.rayleigh[0],
            "rayleigh_beta_s": tuning.targets.rayleigh[1],
            "bending_stiffness_n_m2": boom.bending_stiffness_n_m2,
            "mass_per_length_kg_m": boom.mass_per_length_kg_m,
            "gravity_m_s2": cfg.gravity_m_s2,
        },
        "sensors": plant.sensor_names,
        "masses": {
            "base_kg": bodies.base.mass_kg,
            "boom_link_kg": bodies.boom_link.mass_kg,
            "cylinder_kg": bodies.cylinder.mass_kg,
            "piston_kg": bodies.piston.mass_kg,
            "flexible_beam_kg": boom.mass_per_length_kg_m * boom.flexible_length_m(geo),
            "tip_load_kg": boom.tip.mass_kg,
            "tip_load_inertia_kg_m2": boom.tip.rotary_inertia_kg_m2,
        },
    }


def describe(config: PlantConfig | None = None) -> dict:
    """:func:`describe_plant` of a freshly built plant, plus later sections."""
    out = describe_plant(build_plant(config))
    for name, provider in _SECTIONS:
        out[name] = provider()
    out["actuator"] = describe_actuator(config)
    return out


#: Boom angle and frequencies of the feasible-amplitude table (thesis Ch. 7 sines at 50°).
FEASIBILITY_THETA0_DEG = 50.0
FEASIBILITY_FREQUENCIES_HZ = (0.5, 1.0, 2.0, 3.0, 5.0, 10.0)


def describe_actuator(config: PlantConfig | None = None) -> dict:
    """Static limits of the cylinder drive and the largest feasible sine amplitudes.

    From :mod:`systems.boom.studies.feasibility` with the plant's geometry, boom, rigid bodies
    and cylinder and the default hydraulics: stall forces, full-opening
    speeds, lever-arm range, and for θ0 = 50° and each frequency of
    :data:`FEASIBILITY_FREQUENCIES_HZ` the largest amplitude the valve,
    supply and stroke allow, the constraint that binds there and the peak
    command and pressures at that amplitude.
    """
    import hydraulics
    from systems.boom.studies.feasibility import SineFeasibility

    cfg = PlantConfig() if config is None else config
    hyd = hydraulics.HydraulicsParams(cylinder=cfg.cylinder)
    from systems.boom.controllers.vdc.gains import TUNED_GAINS

    # the damping the reference governor assumes (systems.boom.scenarios): the VDC reference model's
    model = SineFeasibility.from_params(hyd, cfg.geometry, cfg.boom, cfg.bodies,
                                        mode1_damping_ratio=TUNED_GAINS.tip_reference_zeta)
    lim = model.limits()
    theta0 = math.radians(FEASIBILITY_THETA0_DEG)
    table = {}
    for f in FEASIBILITY_FREQUENCIES_HZ:
        limit = model.max_amplitude(theta0, f)
        req = limit.requirement
        table[f"{f:g} Hz"] = {
            "max_amplitude_deg": math.degrees(limit.amplitude_rad),
            "limiting": limit.limiting,
            "peak_command_v": req.max_abs_command_v,
            "peak_speed_m_s": req.max_speed_m_s,
            "piston_force_range_n": [req.min_piston_force_n, req.max_piston_force_n],
            "p_a_range_pa": [req.min_p_a_pa, req.max_p_a_pa],
            "p_b_range_pa": [req.min_p_b_pa, req.max_p_b_pa],
        }
    return {
        "stall_force_extend_n": lim.stall_force_extend_n,
        "stall_force_retract_n": lim.stall_force_retract_n,
        "no_load_speed_extend_m_s": lim.no_load_speed_extend_m_s,
        "no_load_speed_retract_m_s": lim.no_load_speed_retract_m_s,
        "rated_edge_flow_l_min": lim.rated_edge_flow_m3_per_s * 60e3,
        "lever_arm_min_m_per_rad": lim.lever_arm_min_m_per_rad,
        "lever_arm_max_m_per_rad": lim.lever_arm_max_m_per_rad,
        "lever_arm_min_at_deg": math.degrees(lim.lever_arm_min_theta_rad),
        "lever_arm_max_at_deg": math.degrees(lim.lever_arm_max_theta_rad),
        "stroke_angle_range_deg": [math.degrees(lim.theta_min_rad), math.degrees(lim.theta_max_rad)],
        "sine_feasibility": {
            "model": "systems.boom.studies.feasibility.SineFeasibility",
            "theta0_deg": FEASIBILITY_THETA0_DEG,
            "mode1_damping_ratio": model.mode1_damping_ratio,
            "margin": model.margin,
            "amplitudes": table,
        },
    }


def _hydraulics_section() -> dict:
    import hydraulics

    return hydraulics.describe(hydraulics.HydraulicsParams())


def _sensors_section() -> dict:
    from dataclasses import asdict

    from systems.boom.params.constants import SAMPLE_TIME_S
    from systems.boom.sensors import SensorParams

    sp = SensorParams()
    return {
        "encoder_resolution_deg": sp.encoder.resolution_deg,
        "imu": asdict(sp.imu),
        "imu_gyro_noise_std_rad_s": sp.imu.gyro_noise_std_rad_s,
        "imu_accel_noise_std_m_s2": sp.imu.accel_noise_std_m_s2,
        "sample_time_s": SAMPLE_TIME_S,
    }


def _controller_section() -> dict:
    from dataclasses import asdict

    from systems.boom.params.constants import SAMPLE_TIME_S
    from systems.boom.controllers import DEFAULT_CONDITIONING
    from systems.boom.controllers.p import get_p_gains
    from systems.boom.controllers.vdc.gains import GAIN_SETS, get_conditioning

    def _default_conditioning(name: str) -> str:
        return DEFAULT_CONDITIONING[name]

    return {
        "sample_time_s": SAMPLE_TIME_S,
        "vdc_gain_sets": {name: asdict(g) for name, g in GAIN_SETS.items()},
        "vdc_conditioning": {name: _default_conditioning(name) for name in GAIN_SETS},
        "vdc_conditioning_sets": {name: asdict(get_conditioning(_default_conditioning(name))) for name in GAIN_SETS},
        "default_gain_set": "tuned",
        "p_gain_v_per_m": get_p_gains("default").kp_v_per_m,
        "observer": "systems.boom.controllers.vdc.observer.BoomObserver (6-element FE, 3 modes, Riccati gain)",
    }


# Sections contributed by other packages.
_SECTIONS: list[tuple[str, object]] = [
    ("hydraulics", _hydraulics_section),
    ("sensor_models", _sensors_section),
    ("controller", _controller_section),
]


def format_table(desc: dict, prefix: str = "") -> str:
    """Readable nested key/value listing."""
    lines = []
    for key, value in desc.items():
        if isinstance(value, dict):
            lines.append(f"{prefix}{key}:")
            lines.append(format_table(value, prefix + "  "))
        elif isinstance(value, list) and value and all(isinstance(v, float) for v in value):
            lines.append(f"{prefix}{key}: " + ", ".join(f"{v:.6g}" for v in value))
        elif isinstance(value, list):
            lines.append(f"{prefix}{key}: " + ", ".join(str(v) for v in value))
        elif isinstance(value, float):
            lines.append(f"{prefix}{key}: {value:.6g}")
        else:
            lines.append(f"{prefix}{key}: {value}")
    return "\n".join(lines)
