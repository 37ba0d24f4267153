"""`python -m scenarios.plot`: a panel per plot tab of the run's signal table, on every system.

Each registered system (``scenarios.registry.SYSTEMS``: a new one is
covered without an edit here) gets a short run of its first scenario; its
figure must hold a panel for every tab of the table that the run has data
for, an axes per view, and be a PNG of the size the layout gives.
"""

from __future__ import annotations

import json
import pathlib
import re
import struct

import numpy as np
import pytest

from scenarios.registry import SYSTEMS
from short_runs import short_run

pytest.importorskip("matplotlib")

from scenarios import plot  # noqa: E402





@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """(system, controller) → the directory of its short run (made on first use)."""
    root = tmp_path_factory.mktemp("plot")
    made: dict[tuple[str, str | None], pathlib.Path] = {}

    def get(system: str, controller: str | None = None) -> pathlib.Path:
        key = (system, controller)
        if key not in made:
            scenario = SYSTEMS[system].scenarios[0].name
            out = root / f"{system}-{controller or 'default'}"
            made[key] = short_run(scenario, out, controller=controller, seed=1)
        return made[key]

    return get


def _png_size(path: pathlib.Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR"
    return struct.unpack(">II", head[16:24])


def _expected_views(system, run_dir) -> list[tuple[str, str]]:
    """(tab, view) of every CSV column the table plots and the run has numbers for (table order)."""
    data = np.genfromtxt(run_dir / "timeseries.csv", delimiter=",", names=True)
    out = []
    for s in system.signals:
        if s.view is None or s.is_pattern or s.name not in data.dtype.names:
            continue
        if np.any(np.isfinite(data[s.name])) and (s.tab, s.view) not in out:
            out.append((s.tab, s.view))
    return out


def _kind(ax) -> list:
    """The JSON label :func:`scenarios.plot.draw_figure` gives an axes (``[]`` for another)."""
    try:
        value = json.loads(ax.get_label())
    except ValueError:
        return []
    return value if isinstance(value, list) else []


def _panels(fig) -> tuple[list[str], list[tuple[str, str]]]:
    """Tab titles and (tab, view) of the first column's axes, top to bottom."""
    tabs = [_kind(ax)[1] for ax in fig.axes if _kind(ax)[:1] == ["tab"]]
    views = [tuple(_kind(ax)[1:3]) for ax in fig.axes if _kind(ax)[:1] == ["view"] and _kind(ax)[3] == 0]
    return tabs, views


@pytest.mark.parametrize("system", list(SYSTEMS))
def test_a_panel_per_tab_and_an_axes_per_view(system, runs, tmp_path):
    import matplotlib.pyplot as plt

    sys_ = SYSTEMS[system]
    run_dir = runs(system)
    run = plot.load_run(run_dir)
    assert run.system is sys_
    fig = plot.draw_figure([run])
    png = tmp_path / "fig.png"
    try:
        tabs, views = _panels(fig)
        ylabels = [ax.get_ylabel() for ax in fig.axes if _kind(ax)[:1] == ["view"] and _kind(ax)[3] == 0]
        lines = sum(len(ax.get_lines()) for ax in fig.axes)
        fig.savefig(png, dpi=plot.DPI)  # as plot_runs does
    finally:
        plt.close(fig)
    table_tabs = [tab for tab, _ in sys_.signals.figures()] + [s.tab for s in sys_.plot_signals]
    # the tabs in the recording's order, a subset of the table's
    assert tabs == [t for t in dict.fromkeys(table_tabs) if t in tabs] and tabs
    # every view of a CSV column with numbers has its axes, labelled with the view (and so its unit)
    for tab, view in _expected_views(sys_, run_dir):
        assert (tab, view) in views, f"{system}: no panel for {tab!r} / {view!r}"
    assert ylabels == [v for _, v in views]
    assert lines >= len(views)  # no empty panel
    width, height = plot.figure_size([run])
    assert _png_size(png) == (round(width * plot.DPI), round(height * plot.DPI))
    assert png.stat().st_size > 10_000


def test_the_command_writes_the_png(runs, tmp_path, capsys):
    # the system with the smallest figure: the command's path, not the layout, is tested here
    system = min(SYSTEMS, key=lambda name: plot.figure_size([plot.load_run(runs(name))])[1])
    png = tmp_path / "out" / "fig.png"
    assert plot.main([str(runs(system)), "--out", str(png), "--t-max", "0.1"]) == 0
    assert capsys.readouterr().out.strip() == str(png)
    width, height = plot.figure_size([plot.load_run(runs(system))])
    assert _png_size(png) == (round(width * plot.DPI), round(height * plot.DPI))


def test_two_runs_side_by_side_share_their_views(runs, tmp_path):
    """The boom's VDC vs P figure keeps every quantity of its former fixed page."""
    import matplotlib.pyplot as plt

    system = next(iter(SYSTEMS))
    controllers = SYSTEMS[system].controllers[:2]
    dirs = [runs(system, c) for c in controllers]
    fig = plot.draw_figure([plot.load_run(d) for d in dirs])
    try:
        titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
        columns = {_kind(ax)[3] for ax in fig.axes if _kind(ax)[:1] == ["view"]}
        ylabels = [ax.get_ylabel() for ax in fig.axes if ax.get_ylabel()]
    finally:
        plt.close(fig)
    assert len(titles) == len(dirs) and all(f"— {c}" in t for t, c in zip(titles, controllers))
    assert columns == set(range(len(dirs)))
    if system == "boom":
        for view in ("Boom angle [deg]", "Tip position [m]", "Piston position [m]", "Piston velocity [m/s]",
                     "Piston force [kN]", "Valve voltage [V]", "Tip height − final [mm]"):
            assert view in ylabels, view


def test_a_run_without_metrics_is_known_by_its_columns(runs, tmp_path):
    import shutil

    for system in SYSTEMS:
        bare = tmp_path / system
        shutil.copytree(runs(system), bare)
        (bare / "metrics.json").unlink()
        assert plot.load_run(bare).system is SYSTEMS[system]


def test_a_csv_of_no_system_is_a_usage_error(tmp_path, capsys):
    (tmp_path / "x").mkdir()
    (tmp_path / "x" / "timeseries.csv").write_text("t,y_unknown\n0,0\n")
    with pytest.raises(SystemExit) as exc:
        plot.main([str(tmp_path / "x"), "--out", str(tmp_path / "f.png")])
    assert exc.value.code == 2
    assert "is not a run of a known system" in capsys.readouterr().err


def test_the_module_names_no_system():
    """The word list of tests/layout/test_layering.py, on this generic module's code (docstrings aside)."""
    path = pathlib.Path(plot.__file__)
    text = re.sub(r'"""[\s\S]*?"""', "", path.read_text(encoding="utf-8"))
    code = "\n".join(line.split("#", 1)[0] for line in text.splitlines()).lower()
    for word in ("boom", "piston", "valve", "hydraulic", "cart", "arm", "theta", "tip_", "vdc", "crane", "jib"):
        assert not re.search(rf"(?<![a-z]){word}", code), f"scenarios/plot.py names {word!r}"
    assert len(path.read_text(encoding="utf-8").splitlines()) <= 500  # the layering test's module length
