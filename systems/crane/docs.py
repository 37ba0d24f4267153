"""The blocks of docs/crane.md (seed 001), generated from the code (``python -m scenarios.docs``)."""

from __future__ import annotations

import warnings

#: Seed 001 Table II: max |f_ref − f| (N) per phase (down-ramp, constrained motion, up-ramp) by f_max.
PAPER_TABLE2 = {-2000.0: (400.0, 178.0, 237.0), -4000.0: (454.0, 214.0, 352.0), -8000.0: (585.0, 331.0, 697.0)}
PHASES = ("down_ramp", "constrained_motion", "up_ramp")


def _run(scenario: str, **options) -> dict:
    from scenarios.runner import RunConfig, run

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return run(RunConfig(scenario, write=False, record=False, options=options)).metrics


def table2_results() -> list[dict]:
    """crane-constrained-motion at the three f_max of Table II (seed 0)."""
    return [{"f_max_n": f, **_run("crane-constrained-motion", f_max_n=f)} for f in PAPER_TABLE2]


def table2() -> str:
    """Table II measured (true contact force and the estimate) beside the paper's numbers."""
    lines = [
        "| f_max | phase | paper (N) | measured, true force (N) | measured, estimate (N) | estimate error max / RMS (N) |",
        "|---|---|---|---|---|---|",
    ]
    rows = table2_results()
    for r in rows:
        for k, (phase, paper) in enumerate(zip(PHASES, PAPER_TABLE2[r["f_max_n"]])):
            lines.append(f"| {r['f_max_n']:.0f} N | {phase.replace('_', ' ')} | {paper:.0f} | "
                         f"{r[f'max_force_error_true_{phase}_n']:.0f} | {r[f'max_force_error_est_{phase}_n']:.0f} | "
                         f"{r[f'estimate_error_{phase}_max_n']:.0f} / {r[f'estimate_error_{phase}_rms_n']:.0f} |")
    lines.append("")
    lines.append("| f_max | max X error (mm) | paper | bounced | valve RMS > 30 Hz (V) | valve RMS > 10 Hz (V) "
                 "| adapted outside bounds |")
    lines.append("|---|---|---|---|---|---|---|")
    for r in rows:
        lines.append(f"| {r['f_max_n']:.0f} N | {r['max_x_error_mm']:.2f} | < 10 | {r['bounced']} | "
                     f"{r['valve_rms_above_30hz_v']:.4f} | {r['valve_rms_above_10hz_v']:.3f} | "
                     f"{r['adapted_outside_bounds']} of {r['adapted_parameters']} |")
    return "\n".join(lines)


#: The free-space calibration phase of the models table (s, ``--option calibrate_s``).
CALIBRATE_S = 10.0


def models_table() -> str:
    """Table II and the adapted parameters with the controller's model exact and nominal (seed 0)."""
    from systems.crane.params import NOMINAL_MODEL_ERRORS, CraneParams

    plant = CraneParams()
    lines = ["| controller's model | f_max | down-ramp est / true (N) | constrained motion est / true (N) | "
             "up-ramp est / true (N) | true force at the end (N) | object-2 mass start → end (kg) | "
             "Coulomb 1 start → end (N) | β₁ start → end (GPa) | max X error (mm) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    start = {"exact": (plant.bodies.object2().mass_kg, plant.hydraulics.friction.k_cp_n,
                       plant.hydraulics.fluid.bulk_modulus_pa)}
    e = {k: v[0] for k, v in NOMINAL_MODEL_ERRORS.items()}
    b = plant.bodies
    start["nominal"] = (b.jib.mass_kg * e["structure_mass"] + b.payload.mass_kg * e["payload_mass"],
                        plant.hydraulics.friction.k_cp_n * e["friction"],
                        plant.hydraulics.fluid.bulk_modulus_pa * e["bulk_modulus"])
    start[f"nominal, calibrate_s={CALIBRATE_S:g}"] = start["nominal"]
    for model in ("exact", "nominal", f"nominal, calibrate_s={CALIBRATE_S:g}"):
        for f in PAPER_TABLE2:
            extra = {"calibrate_s": CALIBRATE_S} if "calibrate" in model else {}
            r = _run("crane-constrained-motion", f_max_n=f, model=model.split(",")[0], **extra)
            cells = " | ".join(f"{r[f'max_force_error_est_{p}_n']:.0f} / {r[f'max_force_error_true_{p}_n']:.0f}"
                               for p in PHASES)
            m0, c0, b0 = start[model]
            lines.append(f"| {model} | {f:.0f} N | {cells} | {r['final_force_true_n']:.0f} | "
                         f"{m0:.1f} → {r['object2_mass_final_kg']:.1f} | {c0:.0f} → {r['coulomb_final_n_1']:.0f} | "
                         f"{b0 / 1e9:.2f} → {r['bulk_modulus_final_pa_1'] / 1e9:.2f} | {r['max_x_error_mm']:.1f} |")
    lines.append("")
    lines.append(f"The plant: object-2 mass {plant.bodies.object2().mass_kg:.1f} kg, Coulomb "
                 f"{plant.hydraulics.friction.k_cp_n:.0f} N, β {plant.hydraulics.fluid.bulk_modulus_pa / 1e9:.2f} GPa. "
                 "The nominal model's errors: " + "; ".join(f"{k.replace('_', ' ')} ×{v:.3g} ({why})"
                                                            for k, (v, why) in NOMINAL_MODEL_ERRORS.items()) + ".")
    return "\n".join(lines)


def friction_table() -> str:
    """The estimate's error, f_max = −8 kN and −2 kN: eq. 15, eq. 15 minus the sliding-friction model, stick-hold."""
    lines = ["| f_max | estimate | phase | estimate error max / RMS / mean (N) | max \\|f_ref − f\\| true (N) | "
             "true force at 9 s (N) |", "|---|---|---|---|---|---|"]
    variants = (("f_p (eq. 15, the paper's)", {"estimate": "eq15"}),
                ("f_p − friction model (sliding part)", {"estimate": "eq15", "estimate_friction": True}),
                ("stick-hold (default)", {}))
    for f in (-8000.0, -2000.0):
        for label, opts in variants:
            r = _run("crane-constrained-motion", f_max_n=f, **opts)
            for phase in PHASES:
                lines.append(f"| {f:.0f} N | {label} | {phase.replace('_', ' ')} | {r[f'estimate_error_{phase}_max_n']:.0f} / "
                             f"{r[f'estimate_error_{phase}_rms_n']:.0f} / {r[f'estimate_error_{phase}_mean_n']:+.0f} | "
                             f"{r[f'max_force_error_true_{phase}_n']:.0f} | {r['final_force_true_n']:.0f} |")
    free = {label: _run("crane-free-motion", estimate=est) for label, est in (("eq. 15", "eq15"),
                                                                              ("stick-hold", "stick_hold"))}
    lines.append("")
    lines.append("Free motion (no contact), the estimate's RMS / max: " + "; ".join(
        f"{k} {v['free_estimate_rms_n']:.0f} / {v['max_force_error_est_free_motion_n']:.0f} N" for k, v in free.items()) + ".")
    return "\n".join(lines)


def noise_table() -> str:
    """Table II with the estimate, transmitter noise on (0.1 % FS) and off: how much of it is noise."""
    lines = ["| f_max | transmitter noise | down-ramp (N) | constrained motion (N) | up-ramp (N) | paper (N) |",
             "|---|---|---|---|---|---|"]
    for f, paper in PAPER_TABLE2.items():
        for scale in (1.0, 0.0):
            r = _run("crane-constrained-motion", f_max_n=f, sensor_noise_scale=scale)
            vals = " | ".join(f"{r[f'max_force_error_est_{p}_n']:.0f}" for p in PHASES)
            lines.append(f"| {f:.0f} N | {'0.1 % FS' if scale else 'off'} | {vals} | "
                         f"{' / '.join(f'{v:.0f}' for v in paper)} |")
    return "\n".join(lines)


def force_ramps() -> str:
    """crane-force-ramp at 1, 2 and 4 s (Fig. 8)."""
    lines = ["| ramp | max error down-ramp, true (N) | estimate (N) | first touch (s) | bounced | "
             "least push after touch (N) | valve RMS > 30 Hz (V) |", "|---|---|---|---|---|---|---|"]
    for ramp in (1.0, 2.0, 4.0):
        r = _run("crane-force-ramp", ramp_s=ramp)
        lines.append(f"| {ramp:.0f} s | {r['max_force_error_true_down_ramp_n']:.0f} | "
                     f"{r['max_force_error_est_down_ramp_n']:.0f} | {r['first_touch_s']:.3f} | {r['bounced']} | "
                     f"{r['min_force_after_touch_n']:.0f} | {r['valve_rms_above_30hz_v']:.4f} |")
    return "\n".join(lines)


SECTION = """\
The crane (seed 001: Koivumäki & Mattila, IEEE T-RO 2015) is a 2-DOF
heavy-duty manipulator — boom and jib of 1.6 m each, two 80/45×545
cylinders each closing a triangle, a 475 kg payload — pushing a sprung plate
(the paper's pallets on a rubber mat, ≈ 2.25e5 N/m, stiffening as Fig. 9)
with no force sensor: the controller estimates the contact force from the
four chamber pressures (eq. 15, the backward gravity recursion) and runs the
paper's VDC equation by equation (`systems/crane/controllers/vdc/`; the
decomposition is a `vdc.graph` of library subsystems): rigid-body laws with
projection adaptation (eq. 7, 29-31, 101-103), the hybrid motion/force
required velocities with force filters and ψ adaptation (eq. 33-40), the
closed-chain kinematics and internal forces (eq. 45-60, 87-112) and the
cylinder law with hydraulic and friction adaptation (eq. 113-126), Table I
gains.  Every reconstructed number (link lengths, pins, masses, supply
pressure, friction, environment law) is in `systems/crane/params.py` with its
reasoning.  Scenarios: `crane-force-ramp` (`--option ramp_s=1|2|4`),
`crane-constrained-motion` (`--option f_max_n=-2000|-4000|-8000`),
`crane-free-motion`.

Departures from the paper, each measured (see the docstrings): ψ of eq. 38
is the estimate's X component through the same force filter as φ (the raw
pressure estimate fed straight back through ^G F_r closes an algebraic loop
and the crane limit-cycles at 17 Hz in contact); c_f = 10 1/s (faster force
filters make the estimate → d/dt V_r → pressure loop oscillate at the 3 ms
sampling); the foot-plate contact is frictionless in MuJoCo and the plant
applies a regularised Coulomb friction (a stiff frictional MuJoCo contact
chattered at the physics step); the chamber volumes include the hoses.
Table II is given both with the true contact force (which the paper could
not measure) and with the pressure-based estimate (what the paper's
"measured contact force" is).  The geometry passes 0.10 N of lift-cylinder
and 0.07-0.08 N of jib-cylinder friction to the foot per N (the paper's
crane: "10 times, for example"), still enough to bias eq. 15 (a stuck
piston holds up to its 1.6 kN break-away).  The default contact-force
estimate is therefore the friction-aware stick-hold estimate
(`systems/crane/controllers/vdc/estimate.py`, issue 25): eq. 15 minus the
whole friction model, its presliding force tracked from the encoders'
strokes, trusted once both pistons have slipped; held before that and moved
by the foot's displacement on the Fig. 9 curve.  Options: `--option
estimate=eq15` (the paper's eq. 15 as printed), with `--option
estimate_friction=true` (eq. 15 minus the sliding friction model),
`--option model=nominal`."""


def section() -> str:
    return SECTION


def reflection_table() -> str:
    """Friction reflection: N at the foot (X, Y of {C}) per N of force at each piston, f_ee = J_x^{-T} f_c (eq. 15)."""
    import numpy as np

    from systems.crane.controllers.vdc.kinematics import CraneKinematics
    from systems.crane.params import CraneParams

    kin = CraneKinematics(CraneParams().geometry)
    lines = ["| foot X (m) | lever 1 / 2 (m) | foot Y per N at piston 1 | per N at piston 2 | "
             "foot X per N at piston 1 | per N at piston 2 |", "|---|---|---|---|---|---|"]
    for x in (2.5, 2.75, 3.0):
        q = kin.inverse(x, -0.55)
        r = np.linalg.inv(np.array(kin.jacobian_x(*q)).T)
        l1, l2 = kin.levers(*q)
        lines.append(f"| {x:.2f} | {l1:.3f} / {l2:.3f} | {abs(r[1, 0]):.3f} | {abs(r[1, 1]):.3f} | "
                     f"{abs(r[0, 0]):.3f} | {abs(r[0, 1]):.3f} |")
    return "\n".join(lines)


def seeds_table() -> str:
    """Table II for seeds 0-3 with eq. 15, eq. 15 minus the sliding friction and the stick-hold estimate."""
    from systems.crane.studies.table2 import table2_markdown

    return table2_markdown()


def margins_table() -> str:
    """The largest a_f and c_f multipliers free of limit cycles (seed 0, f_max −8 kN, the default estimate)."""
    from systems.crane.studies.table2 import margins_markdown

    return margins_markdown()
