"""Why the VSC does not reduce the rod's deflection: ``python -m systems.slider_crank.studies.vsc_deflection``.

Prints, as Markdown, the tables of ``docs/slider_crank.md`` (section "Why the
VSC cannot reduce the deflection"): the quasi-static bound 1 - 2D over
crank-speed profiles within ±D, and the speed and tracking laws under each
gain reading (``VSCSettings.mapping``, ``rod_gain_scale``), each against its
uncontrolled (prescribed-motion) run: steady and whole-run peak |v_mid|
ratios, speed error or tracking error.  Nothing is written; about 2 min on
one core (a diverging reading stops early and prints as such).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

#: (mapping, rod_gain_scale) of the speed-law rows; the tracking rows use the first five.
READINGS = (("paper", 1.0), ("no_psi", 1.0), ("flipped", 1.0), ("paper", 10.0), ("paper", -3.0),
            ("paper", -5.0), ("paper", -10.0), ("paper", -20.0), ("paper", 30.0), ("swapped", 1.0))


def _run(scenario: str, settings=None, **options):
    from scenarios.runner import RunConfig, run

    return run(RunConfig(scenario, write=False, record=False, settings=settings, options=options or None))


def bound_table(ripples=(0.001, 0.0028, 0.005, 0.01, 0.03, 0.05, 0.1)) -> list[str]:
    """Rows: speed ripple D, the least quasi-static peak ratio, 1 - 2D."""
    from systems.slider_crank.params import SliderCrankParams
    from systems.slider_crank.reference import least_deflection_with_speed_ripple

    p = SliderCrankParams()
    rows = ["| ripple D | least peak ratio (LP) | 1 - 2D |", "|---|---|---|"]
    for d in ripples:
        r = least_deflection_with_speed_ripple(p, 0.2 * p.omega_t_rad_s, d)
        rows.append(f"| {100 * d:.2f} % | {r['ratio']:.4f} | {1 - 2 * d:.4f} |")
    return rows


def speed_table() -> list[str]:
    """Rows of the speed law's readings against the prescribed constant speed."""
    from systems.slider_crank.controllers import VSCSettings

    base = _run("slider-crank-constant-speed")
    steady0, whole0 = base.metrics["peak_v_mid_over_l"], float(np.max(np.abs(base.series["v_mid"])))
    rows = ["| mapping | rod scale | steady ratio | whole-run ratio | speed error mean / max (%) |", "|---|---|---|---|---|"]
    for mapping, scale in READINGS:
        r = _run("slider-crank-vsc-speed", VSCSettings(mapping=mapping, rod_gain_scale=scale))
        m, tau = r.metrics, r.series["tau"]
        # MuJoCo's instability check resets the data (time restarts) or the run ends early: either marks it
        if np.any(np.diff(tau) <= 0) or tau[-1] < 0.99 * 300.0:
            rows.append(f"| {mapping} | {scale:g} | unstable (MuJoCo's instability check tripped) | | |")
            continue
        ratio = m["peak_v_mid_over_l"] / steady0
        whole = float(np.max(np.abs(r.series["v_mid"]))) / whole0
        if not (math.isfinite(ratio) and ratio < 10):
            rows.append(f"| {mapping} | {scale:g} | diverged ({ratio:.1f}) | | |")
            continue
        rows.append(f"| {mapping} | {scale:g} | {ratio:.4f} | {whole:.4f} | "
                    f"{m['speed_error_pct']:.3f} / {m['max_speed_error_pct']:.3f} |")
    return rows


def track_table() -> list[str]:
    """Rows of the tracking law's readings against the prescribed trapezoid (case 1)."""
    from systems.slider_crank.controllers import VSCSettings

    base = _run("slider-crank-trapezoid")
    whole0, resid0 = float(np.max(np.abs(base.series["v_mid"]))), base.metrics["peak_g1_residual"]
    rows = ["| mapping | rod scale | whole-run ratio | residual ratio | max tracking error (rad) |", "|---|---|---|---|---|"]
    for mapping, scale in (("paper", 1.0), ("flipped", 1.0), ("paper", -10.0), ("paper", 10.0), ("paper", -30.0)):
        m_run = _run("slider-crank-vsc-track", VSCSettings(mapping=mapping, rod_gain_scale=scale))
        m = m_run.metrics
        whole = float(np.max(np.abs(m_run.series["v_mid"]))) / whole0
        rows.append(f"| {mapping} | {scale:g} | {whole:.4f} | {m['peak_g1_residual'] / resid0:.4f} | "
                    f"{m['max_tracking_error_rad']:.4f} |")
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-runs", action="store_true", help="print the bound only (no simulation)")
    args = parser.parse_args(argv)
    print("\n".join(bound_table()))
    if not args.skip_runs:
        print()
        print("\n".join(speed_table()))
        print()
        print("\n".join(track_table()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
