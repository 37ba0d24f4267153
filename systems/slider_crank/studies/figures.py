"""The paper's Figs. 6 and 7 from this project's runs: ``python -m systems.slider_crank.studies.figures``.

Writes ``docs/slider_crank_fig6.png`` (constant speed 0.2: f1, g1, ψ1, h,
V(1/2) against τ), ``docs/slider_crank_fig7.png`` (trapezoid, cases 1 and
2: θ, θ̇, f1, g1, ψ1, h, V(1/2)) and ``slider_crank_fig8_9.png``,
``slider_crank_fig10_11.png`` (the VSC runs without and with the disturbance
against the open-loop run).  Every curve is a run of the scenario (no files
kept but the PNGs); about 40 s.
"""

from __future__ import annotations

import argparse
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]


def _series(scenario: str, **options) -> dict:
    from scenarios.runner import RunConfig, run

    return run(RunConfig(scenario, write=False, record=False, options=options or None)).series


def figure6(path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = _series("slider-crank-constant-speed")
    tau = s["tau"]
    panels = [("f1", "(a) longitudinal f1"), ("g1", "(b) transverse g1"), ("psi1", "(c) rotation ψ1"),
              ("h", "(d) axial h = U(1)"), ("v_mid_over_l", "(f) V(1/2) = v_mid / l")]
    s = dict(s, v_mid_over_l=s["v_mid"] / 0.1524)
    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 9), sharex=True)
    for ax, (key, title) in zip(axes, panels):
        ax.plot(tau, s[key], lw=0.8)
        if key == "g1":
            ax.plot(tau, s["g2"], "--", lw=0.8, label="g2")
            ax.plot(tau, s["g3"], "-.", lw=0.8, label="g3")
            ax.legend(loc="upper right", fontsize=7)
        ax.set_ylabel(title, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("τ = ω_T t")
    fig.suptitle("Constant crank speed dθ/dτ = 0.2 (seed 003 Fig. 6), MuJoCo rod tuned to the Timoshenko FE", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure7(path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = {case: _series("slider-crank-trapezoid", case=case) for case in (1, 2)}
    panels = [("theta", "(a) θ [rad]"), ("theta_dot_tau", "(b) dθ/dτ"), ("f1", "(c) f1"), ("g1", "(d) g1"),
              ("psi1", "(e) ψ1"), ("h", "(f) h"), ("v_mid_over_l", "(h) V(1/2)")]
    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 11), sharex=True)
    for case, s in runs.items():
        s = dict(s, v_mid_over_l=s["v_mid"] / 0.1524, theta_dot_tau=s["theta_dot"] / (s["tau"][1] / s["t"][1]))
        for ax, (key, title) in zip(axes, panels):
            ax.plot(s["tau"], s[key], "-" if case == 1 else "--", lw=0.8, label=f"case {case}")
            ax.set_ylabel(title, fontsize=8)
            ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[-1].set_xlabel("τ = ω_T t")
    fig.suptitle("Trapezoidal crank speed, case 1 (40, 110, 150) and 2 (50, 100, 150) (seed 003 Fig. 7)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure_vsc(path: Path, scenario: str, uncontrolled: tuple[str, dict], title: str) -> None:
    """Controlled (solid, without and with the 49 N disturbance) against the prescribed open-loop run (dashed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = {"VSC": _series(scenario), "VSC, F = 49 N": _series(scenario, disturbance=True),
            "uncontrolled": _series(uncontrolled[0], **uncontrolled[1])}
    panels = [("theta", "(a) θ [rad]"), ("theta_dot_tau", "(b) dθ/dτ"), ("i_q", "(d) i_q [A]"), ("f1", "(e) f1"),
              ("g1", "(f) g1"), ("psi1", "(g) ψ1"), ("h", "(h) h")]
    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 11), sharex=True)
    for (label, s), style in zip(runs.items(), ("-", ":", "--")):
        s = dict(s, theta_dot_tau=s["theta_dot"] / (s["tau"][1] / s["t"][1]))
        for ax, (key, name) in zip(axes, panels):
            ax.plot(s["tau"], s[key], style, lw=0.8, label=label)
            ax.set_ylabel(name, fontsize=8)
            ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[-1].set_xlabel("τ = ω_T t")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out-dir", type=Path, default=REPO / "docs")
    args = parser.parse_args(argv)
    figure6(args.out_dir / "slider_crank_fig6.png")
    figure7(args.out_dir / "slider_crank_fig7.png")
    figure_vsc(args.out_dir / "slider_crank_fig8_9.png", "slider-crank-vsc-speed",
               ("slider-crank-constant-speed", {}), "Speed VSC, eq. 30 (seed 003 Figs. 8-9)")
    figure_vsc(args.out_dir / "slider_crank_fig10_11.png", "slider-crank-vsc-track",
               ("slider-crank-trapezoid", {"case": 1}), "Tracking VSC, eq. 31, case 1 (seed 003 Figs. 10-11)")
    print(f"wrote the figures to {args.out_dir}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
