"""``systems.crane.studies.figures`` makes seed 001's Figs. 8-9 and 11-15 from run outputs (two short runs)."""

from __future__ import annotations

import pytest

from scenarios.runner import RunConfig, run


def test_figures_are_made_from_run_outputs(tmp_path):
    from systems.crane.studies import figures

    dirs = []
    for scenario, f_max in (("crane-force-ramp", -8000.0), ("crane-constrained-motion", -2000.0)):
        out = tmp_path / scenario
        run(RunConfig(scenario, out_dir=out, record=False, duration_s=0.6, options={"f_max_n": f_max}))
        dirs.append(str(out))
    assert figures.main([*dirs, "--out", str(tmp_path / "figs")]) == 0
    for name in ("fig8.png", "fig9.png", "fig11.png", "fig12.png", "fig13-15_fmax2kN.png"):
        assert (tmp_path / "figs" / name).stat().st_size > 10_000, name


def test_figures_refuse_a_run_of_another_system(tmp_path):
    from systems.crane.studies import figures

    out = tmp_path / "p"
    run(RunConfig("pendulum-step", out_dir=out, record=False, duration_s=0.1))
    with pytest.raises(SystemExit, match="not a crane run"):
        figures.main([str(out), "--out", str(tmp_path / "figs")])
