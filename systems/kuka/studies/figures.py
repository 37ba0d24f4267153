"""Seed 002's Figs. 2-6 from run outputs: ``python -m systems.kuka.studies.figures --out DIR RUN_DIR ...``.

Each RUN_DIR is a ``python -m scenarios run kuka-... --out RUN_DIR`` directory;
its scenario (``metrics.json``) picks the figures: ``kuka-force-regulation`` →
Fig. 2 (desired and measured force along Z); ``kuka-hybrid`` → Fig. 3 (X, Y
position errors, force along Z) and Fig. 4 (moment errors about X, Y,
orientation error about Z); ``kuka-inclined`` → Figs. 5 and 6 (the same on the
tilted plate).  As the paper, the plots show the sensor readings the
controller sees (solid) and the reference (dashed); the true total normal
force is added thin.  Writes ``figN.png`` into ``--out``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

FIGURES = {"kuka-force-regulation": ((2, "force"),), "kuka-hybrid": ((3, "motion"), (4, "moments")),
           "kuka-inclined": ((5, "motion"), (6, "moments"))}


def _series(run_dir: Path) -> dict:
    from scenarios.plot import load_run

    return load_run(run_dir).series


def _force(ax, s) -> None:
    ax.plot(s["t"], s["f_z_ref"], "k--", label="desired")
    ax.plot(s["t"], s["f_z"], label="measured")
    ax.plot(s["t"], s["f_z_true"], lw=0.6, alpha=0.7, label="true (contact)")
    ax.set_ylabel("F_z [N]")
    ax.legend(loc="best", fontsize=8)


def figure(kind: str, s: dict, title: str):
    """The matplotlib figure of ``kind`` (force, motion, moments) for the series ``s``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = s["t"]
    if kind == "force":
        fig, ax = plt.subplots(figsize=(7, 3.5))
        _force(ax, s)
        ax.set_xlabel("t [s]")
    elif kind == "motion":
        fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
        axes[0].plot(t, 1e3 * (s["x_ref"] - s["x"]))
        axes[0].set_ylabel("X error [mm]")
        axes[1].plot(t, 1e3 * (s["y_ref"] - s["y"]))
        axes[1].set_ylabel("Y error [mm]")
        _force(axes[2], s)
        axes[2].set_xlabel("t [s]")
    else:
        fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
        axes[0].plot(t, s["m_x"] - s["m_x_ref"])
        axes[0].set_ylabel("M_x error [N m]")
        axes[1].plot(t, s["m_y"] - s["m_y_ref"])
        axes[1].set_ylabel("M_y error [N m]")
        if "yaw" in s and np.any(np.isfinite(s["yaw"])):
            axes[2].plot(t, np.degrees(s["yaw_ref"] - s["yaw"]))
        axes[2].set_ylabel("Z orientation error [deg]")
        axes[2].set_xlabel("t [s]")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path, help="run directories of kuka scenarios")
    ap.add_argument("--out", type=Path, required=True, help="directory for figN.png")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for run_dir in args.runs:
        scenario = json.loads((run_dir / "metrics.json").read_text(encoding="utf-8")).get("scenario")
        if scenario not in FIGURES:
            raise SystemExit(f"{run_dir}: scenario {scenario!r} has no figure; known: {', '.join(FIGURES)}")
        s = _series(run_dir)
        for number, kind in FIGURES[scenario]:
            fig = figure(kind, s, f"Fig. {number} (seed 002): {scenario}")
            path = args.out / f"fig{number}.png"
            fig.savefig(path, dpi=110)
            print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
