"""Seed 001's Figs. 8-9 and 11-15 from run outputs: ``python -m systems.crane.studies.figures --out DIR RUN_DIR ...``.

Each RUN_DIR is a ``python -m scenarios run crane-... --out RUN_DIR`` directory;
``metrics.json`` says which scenario, f_max and ramp it is:

* ``fig8.png``: the ``crane-force-ramp`` runs overlaid (the paper: ramps of
  1, 2 and 4 s to −8 kN), desired and true contact force and the estimate;
* ``fig9.png``: contact force against the plate's deflection over every
  contact run, with the environment law F(d) of
  :class:`systems.crane.params.EnvironmentParams` (the paper's measured curve);
* ``fig11.png``, ``fig12.png``: the ``crane-constrained-motion`` runs (f_max
  −2, −4, −8 kN): force tracking (desired, estimate, true) and the X error;
* ``fig13.png``-``fig15.png``: for each constrained-motion run, the piston
  velocities, piston forces and valve voltages against their required values
  (one figure per f_max, in the order given).

The paper plots what its controller measured; the true contact force, which
it could not measure, is drawn thin beside the estimate.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def _load(run_dir: Path) -> tuple[dict, dict]:
    from scenarios.plot import load_run

    meta = json.loads((run_dir / "metrics.json").read_text(encoding="utf-8"))
    return meta, load_run(run_dir).series


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def fig8(runs: list) -> object:
    """Force ramps overlaid (kN against s)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 3.8))
    for meta, s in runs:
        label = f"ramp {meta.get('ramp_s', float('nan')):g} s"
        line, = ax.plot(s["t"], 1e-3 * s["f_contact_true"], lw=1.2, label=f"{label}: true")
        ax.plot(s["t"], 1e-3 * s["f_est"], lw=0.6, color=line.get_color(), alpha=0.6, label=f"{label}: estimate")
        ax.plot(s["t"], 1e-3 * s["f_ref"], "--", lw=0.8, color=line.get_color())
    ax.set_xlabel("t [s]")
    ax.set_ylabel("contact force Y of {C} [kN]")
    ax.legend(fontsize=7, ncol=2)
    ax.set_title("Fig. 8 (seed 001): force ramps to f_max (dashed: desired)", fontsize=10)
    fig.tight_layout()
    return fig


def _estimate_label(meta: dict) -> str:
    """Legend of the estimate: which one the run used (metrics.json's ``estimate_mode``)."""
    mode = meta.get("estimate_mode", "eq15")
    if mode == "stick_hold":
        return "estimate (stick-hold)"
    return "estimate (eq. 15 − sliding friction)" if meta.get("estimate_friction") else "estimate (eq. 15)"


def fig9(runs: list) -> object:
    """Contact force against plate deflection, with the environment law."""
    from systems.crane.params import EnvironmentParams

    plt = _pyplot()
    env = EnvironmentParams()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    dmax = 0.0
    for meta, s in runs:
        d = s["plate_deflection"]
        ax.plot(1e3 * d, -1e-3 * s["f_contact_true"], ".", ms=1.5, alpha=0.5, label=meta["scenario"])
        dmax = max(dmax, float(np.nanmax(d)))
    d = np.linspace(0.0, max(dmax, 0.035), 100)
    ax.plot(1e3 * d, 1e-3 * np.array([env.spring_force_n(x) for x in d]), "k-", lw=1.2, label="F(d) law")
    ax.set_xlabel("plate deflection [mm]")
    ax.set_ylabel("contact force [kN]")
    ax.legend(fontsize=7)
    ax.set_title("Fig. 9 (seed 001): the environment", fontsize=10)
    fig.tight_layout()
    return fig


def fig11_12(runs: list) -> tuple[object, object]:
    """Force tracking and X error of the constrained-motion runs."""
    plt = _pyplot()
    f11, axes = plt.subplots(len(runs), 1, figsize=(7, 2.6 * len(runs)), sharex=True, squeeze=False)
    f12, ax12 = plt.subplots(figsize=(7, 3.4))
    for ax, (meta, s) in zip(axes[:, 0], runs):
        ax.plot(s["t"], 1e-3 * s["f_ref"], "k--", lw=0.8, label="desired")
        ax.plot(s["t"], 1e-3 * s["f_est"], lw=0.8, label=_estimate_label(meta))
        ax.plot(s["t"], 1e-3 * s["f_contact_true"], lw=0.6, label="true")
        ax.set_ylabel(f"f_max {1e-3 * meta['f_max_n']:g} kN\nforce [kN]")
        ax.legend(fontsize=7, loc="lower right")
        ax12.plot(s["t"], 1e3 * (s["x_ref"] - s["x"]), lw=0.9, label=f"f_max {1e-3 * meta['f_max_n']:g} kN")
    axes[-1, 0].set_xlabel("t [s]")
    f11.suptitle("Fig. 11 (seed 001): contact force tracking in constrained motion", fontsize=10)
    f11.tight_layout()
    ax12.set_xlabel("t [s]")
    ax12.set_ylabel("X error [mm]")
    ax12.legend(fontsize=8)
    ax12.set_title("Fig. 12 (seed 001): position error along X of {C}", fontsize=10)
    f12.tight_layout()
    return f11, f12


def fig13_15(meta: dict, s: dict) -> object:
    """Piston velocities, piston forces and valve voltages against their required values (one run)."""
    plt = _pyplot()
    fig, axes = plt.subplots(3, 2, figsize=(9, 7), sharex=True)
    t = s["t"]
    for k, col in ((1, 0), (2, 1)):
        ax = axes[0, col]
        ax.plot(t, 1e3 * s[f"xdot_r{k}"], "k--", lw=0.8, label="required")
        ax.plot(t, 1e3 * s[f"xdot{k}"], lw=0.8, label="controller's estimate")
        ax.plot(t, 1e3 * s[f"x{k}_dot"], lw=0.6, label="true")
        ax.set_ylabel(f"piston {k} velocity [mm/s]")
        ax = axes[1, col]
        ax.plot(t, 1e-3 * s[f"f_cr{k}"], "k--", lw=0.8, label="required f_cr")
        ax.plot(t, 1e-3 * s[f"f_c{k}"], lw=0.8, label="true f_c")
        ax.set_ylabel(f"piston {k} force [kN]")
        axes[2, col].plot(t, s[f"u{k}"], lw=0.7)
        axes[2, col].set_ylabel(f"valve {k} [V]")
        axes[2, col].set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=7)
    axes[1, 0].legend(fontsize=7)
    fig.suptitle(f"Figs. 13-15 (seed 001): actuators, f_max {1e-3 * meta['f_max_n']:g} kN", fontsize=10)
    fig.tight_layout()
    return fig


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path, help="run directories of crane scenarios")
    ap.add_argument("--out", type=Path, required=True, help="directory for the figN.png files")
    args = ap.parse_args(argv)
    loaded = [_load(r) for r in args.runs]
    for r, (meta, _) in zip(args.runs, loaded):
        if meta.get("system") != "crane":
            raise SystemExit(f"{r}: not a crane run (system {meta.get('system')!r})")
    ramps = [x for x in loaded if x[0]["scenario"] == "crane-force-ramp"]
    moves = [x for x in loaded if x[0]["scenario"] == "crane-constrained-motion"]
    contact = ramps + moves
    args.out.mkdir(parents=True, exist_ok=True)
    figures = []
    if ramps:
        figures.append(("fig8.png", fig8(ramps)))
    if contact:
        figures.append(("fig9.png", fig9(contact)))
    if moves:
        f11, f12 = fig11_12(moves)
        figures += [("fig11.png", f11), ("fig12.png", f12)]
        for meta, s in moves:
            figures.append((f"fig13-15_fmax{abs(meta['f_max_n']) / 1e3:g}kN.png", fig13_15(meta, s)))
    if not figures:
        raise SystemExit("no crane-force-ramp or crane-constrained-motion run among the arguments")
    for name, fig in figures:
        fig.savefig(args.out / name, dpi=110)
        print(args.out / name)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
