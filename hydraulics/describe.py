"""The hydraulic parameters as a JSON-ready dict (for ``describe --json``)."""

from __future__ import annotations

from hydraulics.params import ATMOSPHERIC_PRESSURE_PA, HydraulicsParams

__all__ = ["describe"]


def describe(params: HydraulicsParams | None = None) -> dict:
    """Return the parameters of ``params`` (default: the thesis defaults) as a dict.

    Only floats, ints, bools, strings and nested dicts; SI units, named in
    the keys.  Pressures are gauge.

    Raises
    ------
    ValueError
        If ``params`` is not a :class:`HydraulicsParams`.
    """
    if params is None:
        params = HydraulicsParams()
    if not isinstance(params, HydraulicsParams):
        raise ValueError(f"params must be a HydraulicsParams, got {params!r}")
    val, sup, flu, cyl, fri, tra = (params.valve, params.supply, params.fluid, params.cylinder,
                                    params.friction, params.transducer)
    return {
        "pressures_are": "gauge",
        "atmospheric_pressure_pa": ATMOSPHERIC_PRESSURE_PA,
        "supply_pressure_pa": sup.supply_pressure_pa,
        "relief_pressure_pa": sup.relief_pressure_pa,
        "return_pressure_pa": sup.return_pressure_pa,
        "pump_flow_limit_m3_per_s": sup.pump_flow_limit_m3_per_s,
        "bulk_modulus_pa": flu.bulk_modulus_pa,
        "entrained_air_fraction": flu.entrained_air_fraction,
        "polytropic_index": flu.polytropic_index,
        "cavitation_pressure_abs_pa": flu.cavitation_pressure_abs_pa,
        "cavitation_pressure_pa": flu.cavitation_pressure_pa,
        "piston_area_a_m2": cyl.piston_area_a_m2,
        "piston_area_b_m2": cyl.piston_area_b_m2,
        "stroke_m": cyl.stroke_m,
        "bore_m": cyl.bore_m,
        "rod_m": cyl.rod_m,
        "dead_volume_a_m3": cyl.dead_volume_a_m3,
        "dead_volume_b_m3": cyl.dead_volume_b_m3,
        "hose_inner_diameter_m": cyl.hose_inner_diameter_m,
        "hose_length_a_m": cyl.hose_length_a_m,
        "hose_length_b_m": cyl.hose_length_b_m,
        "port_volume_m3": cyl.port_volume_m3,
        "piston_leakage_m3_per_s_pa": cyl.piston_leakage_m3_per_s_pa,
        "flow_coefficients": {"c_p1": val.c_p1, "c_n1": val.c_n1, "c_p2": val.c_p2,
                              "c_n2": val.c_n2},
        "flow_coefficient_unit": "m3 s-1 Pa-0.5 V-1",
        "valve": {
            "command_limit_v": val.command_limit_v,
            "spool_dynamics": val.spool_dynamics,
            "spool_bandwidth_hz": val.spool_bandwidth_hz,
            "spool_damping_ratio": val.spool_damping_ratio,
            "valve_leakage_m3_per_s_pa": val.valve_leakage_m3_per_s_pa,
        },
        "friction": {
            "k_cp_n": fri.k_cp_n, "k_cn_n": fri.k_cn_n,
            "k_vp_n_s_per_m": fri.k_vp_n_s_per_m, "k_vn_n_s_per_m": fri.k_vn_n_s_per_m,
            "phi": fri.phi,
            "k_fp_n": fri.k_fp_n, "k_fn_n": fri.k_fn_n,
            "z_ss_m": fri.z_ss_m,
            "delta_per_n": fri.delta_per_n,
            "delta1_s_per_m": fri.delta1_s_per_m,
            "k0_n": fri.k0_n,
            "speed_filter_rate_per_s": fri.speed_filter_rate_per_s,
            "plant_presliding": "elastic-plastic contact: k_f y / z_ss, |y| <= z_ss (F_out = contact force)",
        },
        "transducer": {
            "range_min_pa": tra.range_min_pa,
            "range_max_pa": tra.range_max_pa,
            "noise_std_fraction_fs": tra.noise_std_fraction_fs,
            "noise_std_pa": tra.noise_std_pa,
            "adc_bits": tra.adc_bits,
            "quantisation_step_pa": tra.quantisation_step_pa,
        },
    }
