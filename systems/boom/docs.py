"""The tables of docs/boom.md, generated from runs (``python -m scenarios.docs``).

* ``boom:results`` — VDC and P on every closed-loop scenario (seed 0, the
  shipped settings): :func:`results_table`.
* ``boom:derivatives`` — the 2×2 of gain set × derivative scheme on
  measurement 1, with the root-force magnitudes: :func:`derivatives_table`.
* ``boom:modes``, ``boom:convergence`` — :mod:`systems.boom.studies.modes`.

Each generator runs the simulations it reports (no cached numbers), so the
docs test fails when a change moves a number.
"""

from __future__ import annotations

import math

import numpy as np

#: (case label, scenario, scenario options, plant options)
RESULT_CASES = (
    ("measurement1", "measurement1", {}, {}),
    ("measurement1, 72 kg plant", "measurement1", {}, {"tip_mass_kg": 72.0}),
    ("measurement1, noise ×2", "measurement1", {"sensor_noise_scale": 2.0}, {}),
    ("measurement2 (1 Hz)", "measurement2", {}, {}),
    ("measurement3 (3 Hz)", "measurement3", {}, {}),
    ("measurement4 (10 Hz)", "measurement4", {}, {}),
    ("payload (1 Hz, 90 kg)", "payload", {}, {}),
)


def _fmt(v, fmt: str) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    return fmt.format(v)


def _run(scenario: str, controller: str, options: dict, plant: dict, settings=None):
    import warnings

    from scenarios.runner import RunConfig, run

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return run(RunConfig(scenario, controller=controller, settings=settings, write=False, record=False,
                             options=dict(options), plant=dict(plant)))


def results_rows() -> list[dict]:
    """The metrics of every :data:`RESULT_CASES` entry with VDC and P."""
    rows = []
    for label, scenario, options, plant in RESULT_CASES:
        for controller in ("vdc", "p"):
            m = _run(scenario, controller, options, plant).metrics
            rows.append({"case": label, "controller": controller, **m})
    return rows


def results_table() -> str:
    """Markdown: the path/hold metrics of measurement 1 and the sine metrics of measurements 2-4."""
    rows = results_rows()
    out = ["| case | ctrl | tip err on path RMS (mm) | residual tip vib. p-p (mm) | angle err in hold RMS (°) "
           "| valve RMS in hold (V) | piston speed RMS in hold (mm/s) | sine: governed / requested (°) "
           "| sine: ratio to governed | sine: lag (°) | sine: ratio to requested | valve saturated (frac.) "
           "| tip estimate RMS err (mm) |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        sine = "sine_amplitude_ratio" in r
        out.append(" | ".join([
            f"| {r['case']}", r["controller"],
            _fmt(r.get("tip_rms_error_mm") if not sine else None, "{:.2f}"),
            _fmt(r.get("residual_tip_vibration_p2p_mm") if not sine else None, "{:.3f}"),
            _fmt(r.get("hold_boom_angle_rms_error_deg"), "{:.4f}"),
            _fmt(r.get("hold_valve_rms_v"), "{:.3f}"),
            _fmt(r.get("hold_piston_speed_rms_mm_s"), "{:.2f}"),
            (f"{r['sine_amplitude_gov_deg']:.2f} / {r['sine_amplitude_requested_deg']:.2f}" if sine else "–"),
            _fmt(r.get("sine_amplitude_ratio_gov"), "{:.3f}"),
            _fmt(r.get("sine_lag_gov_deg"), "{:+.1f}"),
            _fmt(r.get("sine_amplitude_ratio"), "{:.3f}"),
            _fmt(r.get("sine_saturation_fraction") if sine else r.get("valve_saturation_fraction"), "{:.3f}"),
            _fmt(r.get("tip_estimate_rms_error_mm"), "{:.2f}"),
        ]) + " |")
    return "\n".join(out)


def derivatives_rows() -> list[dict]:
    """Measurement 1 for each gain set × derivative scheme, with the root forces f_B, m_B."""
    from systems.boom.controllers import VDCSettings

    rows = []
    for gains in ("thesis", "tuned"):
        for scheme in ("printed", "regularised"):
            r = _run("measurement1", "vdc", {}, {}, VDCSettings.named(gains, derivatives=scheme))
            m, s = r.metrics, r.series
            t = s["t"]
            on = (t >= m["path_start_s"]) & (t <= m["path_end_s"] + 2.0)
            f_b, m_b = s["ctrl_f_b"][on], s["ctrl_m_b"][on]
            rows.append({
                "gains": gains, "derivatives": scheme, **m,
                "f_b_rms_n": float(np.sqrt(np.mean(f_b**2))), "f_b_max_n": float(np.max(np.abs(f_b))),
                "m_b_rms_n_m": float(np.sqrt(np.mean(m_b**2))), "m_b_max_n_m": float(np.max(np.abs(m_b))),
            })
    return rows


def derivatives_table() -> str:
    """Markdown of :func:`derivatives_rows`."""
    out = ["| gains | derivatives | angle err on path RMS (°) | tip err on path RMS (mm) "
           "| residual tip vib. p-p (mm) | valve saturated (frac.) | f_B RMS / max (N) | m_B RMS / max (N m) |",
           "|---|---|---|---|---|---|---|---|"]
    for r in derivatives_rows():
        out.append(f"| {r['gains']} | {r['derivatives']} | {r['boom_angle_rms_error_deg']:.3f} "
                   f"| {r['tip_rms_error_mm']:.1f} | {r['residual_tip_vibration_p2p_mm']:.2f} "
                   f"| {r['valve_saturation_fraction']:.3f} | {r['f_b_rms_n']:.3g} / {r['f_b_max_n']:.3g} "
                   f"| {r['m_b_rms_n_m']:.3g} / {r['m_b_max_n_m']:.3g} |")
    return "\n".join(out)


def feasibility_table() -> str:
    """Markdown: the pure-sine limit the governor's model puts on the actuator at 50°
    (:func:`systems.boom.scenarios.pure_sine_model`) and the governed amplitude of a 2° request per controller."""
    import hydraulics
    from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry
    from systems.boom.scenarios import GOVERNOR_MARGINS, pure_sine_model

    model = pure_sine_model(hydraulics.HydraulicsParams(), ClosedChainGeometry(), BoomParams(), ClosedChainBodies())
    th = math.radians(50.0)
    freqs = (0.5, 1.0, 2.0, 3.0, 5.0, 10.0)
    lims = [model.max_amplitude(th, f) for f in freqs]
    out = ["| frequency (Hz) | " + " | ".join(f"{f:g}" for f in freqs) + " |",
           "|---|" + "---|" * len(freqs),
           "| pure-sine limit, model (°) | " + " | ".join(f"{math.degrees(x.amplitude_rad):.3f}" for x in lims) + " |",
           "| binding constraint | " + " | ".join(x.limiting for x in lims) + " |"]
    for c, m in GOVERNOR_MARGINS.items():  # margins per limiting mechanism (the smaller one for another)
        margin = [m.get(x.limiting, min(m.values())) for x in lims]
        out.append(f"| governed 2° request, {c} (margin {', '.join(f'{k} {v:g}' for k, v in m.items())}) (°) | "
                   + " | ".join(f"{min(2.0, g * math.degrees(x.amplitude_rad)):.2f}" for g, x in zip(margin, lims))
                   + " |")
    return "\n".join(out)


def modes_table() -> str:
    from systems.boom.studies.modes import modes_markdown

    return modes_markdown()


def convergence_table() -> str:
    from systems.boom.studies.modes import convergence_markdown

    return convergence_markdown()


#: The payload sweep (issue: adaptation): plant tip loads, the controller's model always 60 kg.
PAYLOAD_LOADS_KG = (30.0, 60.0, 90.0, 120.0)
PAYLOAD_SCENARIOS = (("measurement1", "measurement 1"), ("measurement2", "measurement 2 (path + 1 Hz sine)"))


def payload_rows() -> list[dict]:
    """VDC fixed and ``--adapt`` on measurements 1 and 2 for every :data:`PAYLOAD_LOADS_KG` (seed 0)."""
    from systems.boom.controllers import default_settings

    rows = []
    for scenario, label in PAYLOAD_SCENARIOS:
        for load in PAYLOAD_LOADS_KG:
            for adapt in (False, True):
                m = _run(scenario, "vdc", {}, {"tip_mass_kg": load}, default_settings("vdc", adapt=adapt)).metrics
                rows.append({"scenario": scenario, "label": label, "load_kg": load, "variant":
                             "adaptive" if adapt else "fixed", **m})
    return rows


def payload_table(rows: list[dict] | None = None) -> str:
    """Markdown of :func:`payload_rows` (the ``payload-sweep`` table of docs/boom.md)."""
    rows = payload_rows() if rows is None else rows
    out = ["| path | plant load (kg) | VDC | tip estimate RMS err, last 5 s (mm) | m̂_L 10 s after path (kg) "
           "| observer mass (kg) | final angle err (°) | residual tip vib. p-p (mm) | valve saturated (frac.) "
           "| tip err on path RMS (mm) | sine ratio to governed | governed sine (°) |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        adaptive = r["variant"] == "adaptive"
        gov = r.get("regoverned_amplitude_deg", r.get("governed_amplitude_deg"))
        out.append(" | ".join([
            f"| {r['label']}", f"{r['load_kg']:g}", r["variant"],
            _fmt(r.get("tip_estimate_rms_error_last5_mm"), "{:.2f}"),
            (_fmt(r.get("tip_mass_at_10s_kg"), "{:.1f}") if adaptive else "60 (fixed)"),
            _fmt(r.get("observer_tip_mass_kg") if adaptive else None, "{:.1f}"),
            _fmt(r.get("final_boom_angle_error_deg"), "{:+.4f}"),
            _fmt(r.get("residual_tip_vibration_p2p_mm"), "{:.2f}"),
            _fmt(r.get("valve_saturation_fraction"), "{:.3f}"),
            _fmt(r.get("tip_rms_error_mm"), "{:.1f}"),
            _fmt(r.get("sine_amplitude_ratio_gov"), "{:.2f}"),
            _fmt(gov, "{:.2f}"),
        ]) + " |")
    return "\n".join(out)


def adaptation_groups_rows() -> list[dict]:
    """The adaptive VDC with each parameter group added to the default: measurement 1 at 90 kg, measurement 2 at 120 kg."""
    import dataclasses

    from systems.boom.controllers import default_settings
    from systems.boom.controllers.vdc.adaptive import GROUPS, AdaptationGains

    default = AdaptationGains().groups
    cases = [("nothing adapts", ())] + [("default (" + ", ".join(default) + ")", default)]
    cases += [(f"default + {g}", default + (g,)) for g in GROUPS if g not in default]
    rows = []
    for label, groups in cases:
        settings = dataclasses.replace(default_settings("vdc", adapt=True), adapt_groups=tuple(groups))
        m1 = _run("measurement1", "vdc", {}, {"tip_mass_kg": 90.0}, settings).metrics
        m2 = _run("measurement2", "vdc", {}, {"tip_mass_kg": 120.0}, settings).metrics
        rows.append({"case": label, "m1": m1, "m2": m2})
    return rows


def adaptation_groups_table() -> str:
    """Markdown of :func:`adaptation_groups_rows` (why only the tip mass adapts by default)."""
    out = ["| groups that adapt | m1 90 kg: residual tip vib. p-p (mm) | m1 90 kg: tip estimate, last 5 s (mm) "
           "| m2 120 kg: residual tip vib. p-p (mm) | m2 120 kg: angle err in hold RMS (°) "
           "| m2 120 kg: tip estimate, last 5 s (mm) |",
           "|---|---|---|---|---|---|"]
    for r in adaptation_groups_rows():
        a, b = r["m1"], r["m2"]
        out.append(f"| {r['case']} | {a['residual_tip_vibration_p2p_mm']:.2f} "
                   f"| {a['tip_estimate_rms_error_last5_mm']:.1f} | {b['residual_tip_vibration_p2p_mm']:.2f} "
                   f"| {b['hold_boom_angle_rms_error_deg']:.4f} | {b['tip_estimate_rms_error_last5_mm']:.1f} |")
    return "\n".join(out)


def limits_rows() -> dict:
    """The open-loop limits (:mod:`systems.boom.studies.limits`) at every frequency of its table, the pure-sine
    model's (:func:`systems.boom.scenarios.pure_sine_model`) beside them, the governed amplitudes per
    controller, and the plant under a pure 1 Hz sine of 1.0° (the docs' explanation of the 1 Hz limit)."""
    import hydraulics
    from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry
    from systems.boom.scenarios import GOVERNOR_MARGINS, pure_sine_model
    from systems.boom.studies.limits import FREQUENCIES_HZ, LimitFinder

    finder = LimitFinder()
    model = pure_sine_model(hydraulics.HydraulicsParams(), ClosedChainGeometry(), BoomParams(), ClosedChainBodies())
    rows = []
    for f in FREQUENCIES_HZ:
        lim = finder.limit(f)
        pred = model.max_amplitude(finder.theta0_rad, f)
        rows.append({"frequency_hz": f, "limit": lim, "measured_deg": lim.amplitude_deg, "mechanism": lim.mechanism,
                     "model_deg": math.degrees(pred.amplitude_rad), "model_limiting": pred.limiting,
                     "governed_deg": {c: min(2.0, m.get(pred.limiting, min(m.values()))
                                             * math.degrees(pred.amplitude_rad))
                                      for c, m in GOVERNOR_MARGINS.items()}})
    one, _, _ = finder.solve(math.radians(1.0), 1.0)
    return {"rows": rows, "one_degree": one, "margins": dict(GOVERNOR_MARGINS)}


def limits_table(data: dict | None = None) -> str:
    """Markdown of :func:`limits_rows`: the limits table and the sentence on the plant at 1° and 1 Hz."""
    data = limits_rows() if data is None else data
    rows, one = data["rows"], data["one_degree"]
    out = ["| frequency (Hz) | " + " | ".join(f"{r['frequency_hz']:g}" for r in rows) + " |",
           "|---|" + "---|" * len(rows),
           "| pure-sine limit, plant open loop (°) | " + " | ".join(f"{r['measured_deg']:.3f}" for r in rows) + " |",
           "| limiting mechanism | " + " | ".join(r["mechanism"] for r in rows) + " |",
           "| feasibility model (°) | " + " | ".join(f"{r['model_deg']:.3f}" for r in rows) + " |",
           "| model − plant | " + " | ".join(f"{100 * (r['model_deg'] / r['measured_deg'] - 1):+.1f} %" for r in rows)
           + " |"]
    for c, m in data["margins"].items():
        out.append(f"| governed 2° request, {c} (margin {', '.join(f'{k} {v:g}' for k, v in m.items())}) (°) | "
                   + " | ".join(f"{r['governed_deg'][c]:.2f}" for r in rows) + " |")
    out += ["",
            f"A pure 1 Hz sine of 1.0° at 50° (plant, open loop): the tip swings ±{one.tip_deflection_amplitude_m:.2f} m "
            f"about its static sag, the cylinder force between {one.force_min_n / 1e3:+.1f} and "
            f"{one.force_max_n / 1e3:+.1f} kN, the piston chamber down to {one.min_p_a_pa / 1e5:+.1f} bar "
            f"(valve at most {one.max_command_v:.2f} V)."]
    return "\n".join(out)
