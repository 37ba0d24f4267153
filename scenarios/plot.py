"""Figures from run directories: ``python -m scenarios.plot DIR [DIR ...] --out FILE.png``.

Reads each ``DIR/timeseries.csv`` and draws the thesis' measurement figures
(Figs. 7.1-7.4) on one page: boom angle (reference and measured), tip arc
position (reference, estimate, true), piston position and velocity
(reference/required and measured), piston force (required and measured),
the valve voltage and the true tip height about its final value (the
residual vibration, in mm); one column per run, so a VDC run and a P run sit side by
side.  Needs matplotlib (``pip install -e '.[plot]'``).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np


def _load(run_dir: Path) -> tuple[dict, dict]:
    data = np.genfromtxt(run_dir / "timeseries.csv", delimiter=",", names=True)
    series = {name: data[name] for name in data.dtype.names}
    metrics_path = run_dir / "metrics.json"
    metrics = json.loads(metrics_path.read_text()) if metrics_path.exists() else {}
    return series, metrics


def plot_runs(run_dirs: list[Path], out: Path, *, t_max: float | None = None) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = [_load(Path(d)) for d in run_dirs]
    rows = 7
    fig, axes = plt.subplots(rows, len(runs), figsize=(6.2 * len(runs), 15), sharex="col", squeeze=False)
    for j, (s, m) in enumerate(runs):
        t = s["t"]
        keep = t <= t_max if t_max else np.ones_like(t, dtype=bool)
        t = t[keep]
        c = {k: v[keep] for k, v in s.items()}
        title = f"{m.get('scenario', Path(run_dirs[j]).name)} — {m.get('controller', '')}"
        rms_deg, vib_mm = m.get("boom_angle_rms_error_deg"), m.get("residual_tip_vibration_p2p_mm")
        if isinstance(rms_deg, (int, float)) and isinstance(vib_mm, (int, float)):
            title += f"\nRMS angle error {rms_deg:.3f}°, residual tip vibration {vib_mm:.1f} mm p-p"
        elif "residual_tip_vibration_p2p_mm" in m:  # null: the run ended before its metric windows
            title += "\n(run shorter than its metric windows)"
        ax = axes[0, j]
        ax.set_title(title, fontsize=10)
        ax.plot(t, np.degrees(c["theta_ref"]), "k--", lw=1, label="reference")
        ax.plot(t, np.degrees(c["theta"]), lw=1.2, label="measured")
        ax.set_ylabel("boom angle (°)")
        ax = axes[1, j]
        ax.plot(t, c["tip_ref"], "k--", lw=1, label="reference")
        ax.plot(t, c["tip_est"], lw=1.2, label="estimate")
        ax.plot(t, c["tip_true"], lw=0.8, alpha=0.8, label="true")
        ax.set_ylabel("tip arc position (m)")
        ax = axes[2, j]
        ax.plot(t, c["x_ref"], "k--", lw=1, label="reference")
        ax.plot(t, c["x"], lw=1.2, label="measured")
        ax.set_ylabel("piston position (m)")
        ax = axes[3, j]
        ax.plot(t, c["xdot_ref"], "k--", lw=0.8, label="required")
        ax.plot(t, c["xdot"], lw=1.0, label="measured")
        ax.set_ylabel("piston velocity (m/s)")
        ax = axes[4, j]
        ax.plot(t, 1e-3 * c["f_ref"], "k--", lw=0.8, label="required")
        ax.plot(t, 1e-3 * c["f"], lw=1.0, label="measured")
        ax.set_ylabel("piston force (kN)")
        ax = axes[5, j]
        ax.plot(t, c["u"], lw=0.8)
        ax.set_ylabel("valve voltage (V)")
        ax = axes[6, j]
        z = c["tip_z_world"]
        ax.plot(t, 1e3 * (z - np.mean(z[t >= t[-1] - 1.0])), lw=0.8)
        ax.set_ylim(-25, 25)
        ax.set_ylabel("tip height − final (mm)")
        ax.set_xlabel("time (s)")
        for i in range(rows):
            axes[i, j].grid(True, lw=0.3)
            if i < 5:
                axes[i, j].legend(fontsize=7, loc="best")
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out


#: The columns :func:`plot_runs` draws.
COLUMNS = ("t", "theta_ref", "theta", "tip_ref", "tip_est", "tip_true", "x_ref", "x", "xdot_ref", "xdot",
           "f_ref", "f", "u", "tip_z_world")


def main(argv: list[str] | None = None) -> int:
    from scenarios.cli import EXIT_MISSING_EXTRA, EXIT_OUTPUT, Parser, _path, argument_type, one_line
    from scenarios.output import os_error_text

    parser = Parser(prog="python -m scenarios.plot", description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", type=_path, help="run directories (with timeseries.csv)")
    parser.add_argument("--out", type=_path, required=True, help="PNG file to write")
    parser.add_argument("--t-max", type=argument_type(float, lambda v: math.isfinite(v) and v > 0.0, "must be > 0 s"),
                        default=None, help="plot up to this time (s)")
    args = parser.parse_args(argv)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("error: python -m scenarios.plot needs matplotlib: pip install -e '.[plot]'", file=sys.stderr)
        return EXIT_MISSING_EXTRA
    for run_dir in args.runs:
        csv = Path(run_dir) / "timeseries.csv"
        try:
            with open(csv, encoding="utf-8") as fh:
                header = fh.readline().strip().split(",")
        except OSError as exc:
            print(one_line(f"error: cannot read run directory {os_error_text(exc, csv)}"), file=sys.stderr)
            return EXIT_OUTPUT
        missing = [c for c in COLUMNS if c not in header]
        if missing:
            parser.error(f"{run_dir} is not a boom run: timeseries.csv has no column {missing[0]!r}")
    try:
        print(plot_runs(args.runs, args.out, t_max=args.t_max))
    except OSError as exc:
        print(one_line(f"error: cannot write {os_error_text(exc, args.out)}"), file=sys.stderr)
        return EXIT_OUTPUT
    except ValueError as exc:  # e.g. an unknown image format, a CSV with too few rows
        parser.error(str(exc))
    except KeyboardInterrupt:
        print("interrupted (SIGINT)", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
