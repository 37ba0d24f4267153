"""Sweep outputs a person can read (issue 28): pass rates named as such, ``nan`` for no value, a summary
figure with the goals' thresholds, pass/fail colouring and no empty panel.  From made-up rows (no run)."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from scenarios.sweep import SweepSpec, format_summary, goal_text, summarize, write_figure, write_results_csv
from short_runs import made_up_rows

GOALS = {"finite": {"equals": True}, "valve_saturation_fraction": {"max": 0.0},
         "final_boom_angle_error_deg": {"abs_max": 0.1}}


def _metrics(t):
    m = t["parameters"]["plant.tip_mass_kg"]
    return {"tip_mass_kg": m, "finite": True, "valve_saturation_fraction": 0.2 if m > 60 else 0.0,
            "final_boom_angle_error_deg": 0.05 if t["controller"] == "vdc" else -0.3,
            "residual_tip_vibration_p2p_mm": float("nan")}


def _rows(spec):
    return made_up_rows(spec, _metrics)


@pytest.fixture
def spec():
    return SweepSpec("measurement1", controllers=("vdc", "p"), duration_s=0.2, goals=GOALS,
                     parameters={"plant.tip_mass_kg": [50.0, 70.0], "hydraulics.friction_scale": [0.5, 1.0],
                                 "run.adapt": [False]})


def test_goal_text():
    assert goal_text("x", {"max": 0.0}) == "x <= 0"
    assert goal_text("x", {"abs_max": 0.1}) == "|x| <= 0.1"
    assert goal_text("x", {"min": 2}) == "x >= 2"
    assert goal_text("finite", {"equals": True}) == "finite = True"


def test_the_summary_says_pass_rate(spec):
    text = format_summary(summarize(_rows(spec), spec))
    assert "pass rate valve_saturation_fraction <= 0" in text and "pass rate |final_boom_angle_error_deg| <= 0.1" in text
    assert "  valve_saturation_fraction" not in text  # a bare metric name beside a percentage read as its value


def test_results_csv_one_column_per_quantity_nan_for_no_value(spec, tmp_path):
    write_results_csv(tmp_path / "results.csv", _rows(spec), spec)
    with open(tmp_path / "results.csv", newline="") as fh:
        table = list(csv.reader(fh))
    header, body = table[0], table[1:]
    assert len(header) == len(set(header))
    assert "tip_mass_kg" not in header and "plant_tip_mass_kg" not in header
    assert all(c != "" for r in body for c in r)
    assert {r[header.index("residual_tip_vibration_p2p_mm")] for r in body} == {"nan"}


def test_summary_figure_thresholds_colours_and_no_empty_panel(spec, tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    from matplotlib.colors import to_rgba
    from matplotlib.figure import Figure

    figures = []
    original = Figure.savefig
    monkeypatch.setattr(Figure, "savefig", lambda self, *a, **k: (figures.append(self), original(self, *a, **k)))
    rows = _rows(spec)
    path, note = write_figure(tmp_path / "summary.png", rows, spec)
    assert path.stat().st_size > 0 and note is None
    (fig,) = figures
    axes = [ax for ax in fig.axes]
    # 2 numeric goals (finite is no number) x (controllers + 2 numeric parameters; run.adapt is one value)
    assert len(axes) == 2 * 3
    for ax in axes:
        points = sum(len(c.get_offsets()) for c in ax.collections)
        assert points > 0 or any(t.get_text() == "no finite value" for t in ax.texts)
    thresholds = {round(float(line.get_ydata()[0]), 9) for ax in axes for line in ax.lines}
    assert {0.0, 0.1, -0.1} <= thresholds
    colours = {tuple(np.round(c, 3)) for ax in axes for coll in ax.collections for c in coll.get_facecolors()}
    assert tuple(np.round(to_rgba("tab:green"), 3)) in colours and tuple(np.round(to_rgba("tab:red"), 3)) in colours
    assert "finite = True: 8/8 pass" in fig._suptitle.get_text()


def test_a_panel_without_a_finite_value_says_so(spec, tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    figures = []
    original = Figure.savefig
    monkeypatch.setattr(Figure, "savefig", lambda self, *a, **k: (figures.append(self), original(self, *a, **k)))
    rows = _rows(spec)
    for r in rows:
        if r["controller"] == "p":
            r["final_boom_angle_error_deg"] = float("nan")
    write_figure(tmp_path / "summary.png", rows, spec)
    texts = [t.get_text() for ax in figures[0].axes for t in ax.texts]
    assert "no finite value" not in texts  # vdc's values fill every panel of that row
    for r in rows:
        r["final_boom_angle_error_deg"] = float("nan")
    figures.clear()
    write_figure(tmp_path / "summary.png", rows, spec)
    assert len(figures[0].axes) == 3  # a metric without any finite value gets no row of panels
