"""``python -m systems.boom.studies.report [--json]``: VDC vs P on every thesis measurement.

Runs measurements 1-4, the payload scenario and the two measurement-1
robustness variants (20 % heavier tip load, doubled sensor noise) with both
controllers (no files written) and prints a Markdown table of the main
metrics, the table docs/boom.md quotes.  About a minute on one core.
"""

from __future__ import annotations

import argparse
import json

from scenarios.runner import RunConfig, run

#: (scenario, scenario options, plant options)
CASES = (
    ("measurement1", {}, {}),
    ("measurement1", {}, {"tip_mass_kg": 72.0}),
    ("measurement1", {"sensor_noise_scale": 2.0}, {}),
    ("measurement2", {}, {}),
    ("measurement3", {}, {}),
    ("measurement4", {}, {}),
    ("payload", {}, {}),
)

COLUMNS = (
    ("boom_angle_rms_error_deg", "angle RMS err on path (°)", "{:.3f}"),
    ("boom_angle_max_error_deg", "angle max err (°)", "{:.3f}"),
    ("final_boom_angle_error_deg", "final angle err (°)", "{:+.4f}"),
    ("residual_tip_vibration_p2p_mm", "residual tip vib. p-p (mm)", "{:.2f}"),
    ("sine_boom_angle_rms_error_deg", "angle RMS err in sine (°)", "{:.3f}"),
    ("tip_estimate_rms_error_mm", "tip estimate RMS err (mm)", "{:.2f}"),
    ("peak_p_a_bar", "peak p_a (bar)", "{:.0f}"),
    ("peak_p_b_bar", "peak p_b (bar)", "{:.0f}"),
    ("valve_saturation_fraction", "valve saturated (frac.)", "{:.3f}"),
)


def label(scenario: str, options: dict) -> str:
    if not options:
        return scenario
    extra = ", ".join(f"{k}={v:g}" for k, v in options.items())
    return f"{scenario} ({extra})"


def collect(gains: str = "tuned") -> list[dict]:
    from systems.boom.controllers import default_settings

    rows = []
    for scenario, options, plant in CASES:
        for controller in ("vdc", "p"):
            settings = default_settings(controller, gains if controller == "vdc" else None)
            try:
                m = run(RunConfig(scenario, controller=controller, settings=settings, write=False, record=False,
                                  options=dict(options), plant=dict(plant))).metrics
                status = "ok" if m.get("finite", True) else "non-finite"
            except FloatingPointError as exc:
                m, status = {}, f"diverged: {exc}"
            rows.append({"case": label(scenario, {**options, **{f"plant_{k}": v for k, v in plant.items()}}),
                         "controller": controller, "status": status, **m})
    return rows


def markdown(rows: list[dict]) -> str:
    head = "| case | ctrl | " + " | ".join(c[1] for c in COLUMNS) + " |"
    sep = "|" + "---|" * (len(COLUMNS) + 2)
    lines = [head, sep]
    for r in rows:
        cells = []
        for key, _, fmt in COLUMNS:
            v = r.get(key)
            cells.append("–" if v is None or v != v else fmt.format(v))
        ctrl = r["controller"] if r["status"] == "ok" else f"{r['controller']} ({r['status']})"
        lines.append(f"| {r['case']} | {ctrl} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m systems.boom.studies.report", description=__doc__.split("\n")[0])
    parser.add_argument("--gains", default="tuned", choices=("thesis", "tuned"))
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    rows = collect(args.gains)
    print(json.dumps(rows, indent=2) if args.json else markdown(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
