"""The tables of docs/cart_arm.md, generated from the code (``python -m scenarios.docs``)."""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np


def paper_tables() -> str:
    """Open-loop eigenvalues of the linearised MuJoCo cart-arms vs seed 004 Tables 1-2."""
    from systems.cart_arm.studies.fit import TABLE1, TABLE2, match
    from scenarios.linearize import eigen_of_case

    lines = ["| system | eigenvalue | MuJoCo (FD) | paper | error | ζ MuJoCo | ζ paper |",
             "|---|---|---|---|---|---|---|"]
    for name, table, label in (("cart-arm", TABLE1, "Table 1"), ("cart-arm-articulated", TABLE2, "Table 2")):
        m = match(eigen_of_case(name, closed_loop=False).eigenvalues, table)
        for k, (model, paper) in enumerate(zip(m.real, table["real"])):
            lines.append(f"| {name} | real pole {k + 1} (1/s) | {model:.4f} | {paper:.4f} ({label}) | "
                         f"{100 * (model / paper - 1):+.2f} % | | |")
        for k, (w, z, (wp, zp)) in enumerate(zip(m.frequencies_rad_s, m.damping_ratios, table["flexible"])):
            lines.append(f"| {name} | mode {k + 1} (rad/s) | {w:.4f} | {wp:.4f} ({label}) | "
                         f"{100 * (w / wp - 1):+.2f} % | {100 * z:.2f} % | {100 * zp:.2f} % |")
    return "\n".join(lines)


def closed_loop(articulated: bool):
    """(MuJoCo closed-loop eigenvalues (1/s), the FL design) at the origin, noise-free sensors.

    The ``eig --closed-loop`` case: one 2 ms period of the sampled loop, each eigenvalue on the
    branch of the one-physics-step map's (no aliasing of the chain's high modes).
    """
    from scenarios.linearize import eigen_of_built
    from systems.cart_arm.linear import build

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        built = build(True, articulated=articulated)
    return eigen_of_built(built).eigenvalues, built["controller"].design


def closed_loop_table() -> str:
    """The FL design's target poles vs the MuJoCo closed loop (matched one to one)."""
    from systems.cart_arm.controllers.eigenstructure import matched_poles

    lines = ["| system | target | MuJoCo closed loop | error |", "|---|---|---|---|"]
    for articulated, name in ((False, "cart-arm"), (True, "cart-arm-articulated")):
        lam, design = closed_loop(articulated)
        lam = lam[np.abs(lam) > 1e-6]
        tgt = np.asarray(design.target_poles, dtype=complex)
        ach = matched_poles(lam, tgt)
        seen = set()
        for t, a in sorted(zip(tgt, ach), key=lambda p: abs(p[0])):
            if t.imag < -1e-9:
                continue
            key = (round(abs(t), 6), round(t.imag, 6))
            if key in seen:
                continue
            seen.add(key)
            if abs(t.imag) > 1e-9:
                zt, za = -t.real / abs(t), -a.real / abs(a)
                lines.append(f"| {name} | {abs(t):.4f} rad/s, ζ {100 * zt:.2f} % | {abs(a):.4f} rad/s, "
                             f"ζ {100 * za:.2f} % | {100 * (abs(a) / abs(t) - 1):+.2f} %, {100 * (za - zt):+.2f} pts |")
            else:
                lines.append(f"| {name} | real {t.real:.4f} 1/s | {a.real:.4f} 1/s"
                             f"{'' if abs(a.imag) < 1e-6 else f' ± {abs(a.imag):.3f}j'} | "
                             f"{100 * (abs(a) / abs(t) - 1):+.2f} % |")
    return "\n".join(lines)


#: The maneuvers of Figs. 4-5 and what the paper reports for them (s).
MANEUVERS = (("cart-arm-maneuver", "about 4 s"), ("cart-arm-articulated-pm", "within 8 s"),
             ("cart-arm-articulated-mp", "within 8 s"))


def maneuver_results() -> list[dict]:
    """Metrics of every maneuver with ``fl`` and ``pd`` (seed 0, the scenarios' durations)."""
    from scenarios.runner import RunConfig, run

    rows = []
    for scenario, paper in MANEUVERS:
        for controller in ("fl", "pd"):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                m = run(RunConfig(scenario, controller=controller, write=False, record=False)).metrics
            rows.append({"scenario": scenario, "controller": controller, "paper": paper, **m})
    return rows


def maneuver_table() -> str:
    """Settling of the maneuvers (cart 1 cm, angles 1°, tips 1 mm, held ≥ 1 s to the end)."""

    def sec(v) -> str:
        return "not settled" if v is None or v != v else f"{v:.2f} s"

    lines = ["| maneuver | ctrl | run | settling (all bands) | cart & angles only | paper | max tip deflection "
             "| peak voltage | saturated |", "|---|---|---|---|---|---|---|---|---|"]
    for r in maneuver_results():
        lines.append(f"| {r['scenario']} | {r['controller']} | {r['duration_s']:.0f} s | {sec(r['settling_time_s'])} | "
                     f"{sec(r['rigid_settling_time_s'])} | {r['paper']} | {r['max_tip_deflection_mm']:.0f} mm | "
                     f"{r['peak_voltage_v']:.1f} V | {100 * r['saturation_fraction']:.1f} % |")
    return "\n".join(lines)


#: Generated blocks of this system (docs/cart_arm.md) (key → generator).
DOCS = {"cart-arm:paper-tables": paper_tables, "cart-arm:closed-loop": closed_loop_table,
        "cart-arm:maneuvers": maneuver_table}
