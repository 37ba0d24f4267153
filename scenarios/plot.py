"""Figures from run directories: ``python -m scenarios.plot DIR [DIR ...] --out FILE.png``.

Draws the plot tabs of each run's system (the ones its Rerun recording
shows, :meth:`scenarios.signals.SignalTable.figures`) from the run's
``timeseries.csv`` on one page: a panel per tab (its name above it),
holding one axes per view of the tab (the view's name, with its unit, as
the y label) and a line per series in the table's colours and scales
(grey series, the tables' references and requirements, dashed); then the
system's figure-only series (:attr:`scenarios.system.System.plot_signals`).
One column per run, so that a VDC run and a P run sit side by side, with
the y axes of a view shared along the row; a view a run has no data for
says so.  Derived series the CSV does not hold (e.g. errors) are computed
from it by their formula where the columns it needs are there.

Each column's title is the run's scenario and controller and the first
entries of the system's CLI summary (:attr:`scenarios.system.System.metrics`)
that ``metrics.json`` holds.  The run's system is the one ``metrics.json``
names (else its scenario's, else the one system whose table's core columns
the CSV has).  Needs matplotlib (``pip install -e '.[plot]'``).
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

#: Figure width per run (in) and height per view row and per tab title (in); pixels at :data:`DPI`.
COLUMN_WIDTH_IN, ROW_HEIGHT_IN, TAB_TITLE_IN = 6.2, 1.7, 0.35
DPI = 90
#: Summary entries quoted in a column's title.
TITLE_METRICS = 2


class PlotError(ValueError):
    """A run directory that cannot be plotted (no system known for it)."""


@dataclass(frozen=True)
class Line:
    """One series of a view: its values in plot units and how it is drawn."""

    name: str
    label: str
    values: np.ndarray
    color: tuple[float, float, float]
    dashed: bool


@dataclass(frozen=True)
class Run:
    """A run directory read for plotting.

    Attributes
    ----------
    path : Path
    system : scenarios.system.System
    series : dict
        ``timeseries.csv``'s columns plus the derived series computed from them (SI units).
    metrics : dict
        ``metrics.json`` (empty when there is none).
    tabs : list of (tab, list of (view, list of Line))
        What to draw, in the recording's order, the figure-only series last.
    """

    path: Path
    system: object
    series: dict
    metrics: dict
    tabs: list


def read_header(run_dir: Path) -> list[str]:
    """Column names of ``run_dir/timeseries.csv`` (``OSError`` if it cannot be read)."""
    with open(Path(run_dir) / "timeseries.csv", encoding="utf-8") as fh:
        return fh.readline().strip().split(",")


def _read_metrics(run_dir: Path) -> dict:
    path = Path(run_dir) / "metrics.json"
    if not path.exists():
        return {}
    try:
        value = json.loads(path.read_text(encoding="utf-8"))
    except ValueError as exc:
        raise PlotError(f"{path} is not JSON: {exc}") from None
    return value if isinstance(value, dict) else {}


def _core_columns(system) -> set[str]:
    """CSV columns every run of ``system`` has (non-optional, non-pattern, written rows)."""
    return {s.name for s in system.signals if s.csv and not s.optional and not s.is_pattern
            and s.source != "derived"}


def system_of_run(run_dir: Path, header: list[str], metrics: dict):
    """The :class:`scenarios.system.System` of a run (see the module docstring); :class:`PlotError` if none."""
    from scenarios.registry import SCENARIOS, SYSTEMS

    if metrics.get("system") in SYSTEMS:
        return SYSTEMS[metrics["system"]]
    if metrics.get("scenario") in SCENARIOS:
        return SYSTEMS[SCENARIOS[metrics["scenario"]].system]
    fits = [s for s in SYSTEMS.values() if _core_columns(s) <= set(header)]
    if len(fits) == 1:
        return fits[0]
    known = ", ".join(SYSTEMS)
    why = "its columns fit several" if fits else "its columns fit none"
    raise PlotError(f"{run_dir} is not a run of a known system ({known}): metrics.json names none and "
                    f"timeseries.csv's {why}")


def _load_series(csv: Path) -> dict[str, np.ndarray]:
    import csv as _csv

    with open(csv, newline="", encoding="utf-8") as fh:
        rows = list(_csv.reader(fh))
    if len(rows) < 2:
        raise PlotError(f"{csv} holds no samples")
    header = rows[0]
    try:
        values = np.array([[float(v) for v in r] for r in rows[1:] if r], dtype=float)
    except ValueError as exc:
        raise PlotError(f"{csv} is not a table of numbers: {exc}") from None
    if values.ndim != 2 or values.shape[1] != len(header):
        raise PlotError(f"{csv} has rows of another length than its header")
    return {name: values[:, i] for i, name in enumerate(header)}


def _with_derived(signals, series: dict) -> dict:
    """``series`` plus every derived signal of ``signals`` it lacks and can be computed from it."""
    out = dict(series)
    for s in signals:
        if s.source == "derived" and s.name not in out:
            try:
                values = np.asarray(s.formula(out), dtype=float)
            except (KeyError, IndexError, ValueError, TypeError, ZeroDivisionError):
                continue
            if values.shape == out["t"].shape:
                out[s.name] = values
    return out


def _legend(label: str) -> str:
    """A legend entry without its trailing ``[unit]`` (the view's y label names it)."""
    return label.rsplit(" [", 1)[0] if label.endswith("]") and " [" in label else label


def _line(name: str, label: str, values, scale: float, rgb) -> Line:
    from scenarios.signals import GREY

    color = tuple(c / 255.0 for c in rgb)
    return Line(name, label, np.asarray(values, dtype=float) * scale, color, tuple(rgb) == tuple(GREY))


def _matches(path: str, member: str) -> bool:
    return path == member or (member.endswith("/**") and path.startswith(member[:-2]))


def panels(system, series: dict) -> list[tuple[str, list[tuple[str, list[Line]]]]]:
    """The tabs of ``system``'s table with the views and lines ``series`` holds data for.

    Parameters
    ----------
    system : scenarios.system.System
    series : dict
        A run's series (the CSV's columns, derived ones included).

    Returns
    -------
    list of (tab, list of (view, list of Line))
        In the recording's order (:meth:`scenarios.signals.SignalTable.figures`),
        then the system's ``plot_signals``; a series without a finite
        value (a signal the run's controller did not record) is left out,
        and so are a view without series and a tab without views.
    """
    table = system.signals
    names = table.plotted(series)
    specs = {name: table.plot_spec(name, i) for i, name in enumerate(names)}
    tabs: list[tuple[str, list[tuple[str, list[Line]]]]] = []
    for tab, views in table.figures():
        drawn = []
        for view, members in views:
            lines = []
            for member in members:
                for name in names:
                    spec = specs[name]
                    if (_matches(spec.path, member) and all(line.name != name for line in lines)
                            and np.any(np.isfinite(series[name]))):
                        lines.append(_line(name, _legend(spec.label), series[name], spec.scale, spec.color))
            if lines:
                drawn.append((view, lines))
        if drawn:
            tabs.append((tab, drawn))
    extra = _with_derived(getattr(system, "plot_signals", ()), series)
    for s in getattr(system, "plot_signals", ()):
        if s.name not in extra or s.view is None or not np.any(np.isfinite(extra[s.name])):
            continue
        line = _line(s.name, s.label or s.name, extra[s.name], s.plot_scale, s.color)
        tab = next((t for t in tabs if t[0] == s.tab), None)
        if tab is None:
            tab = (s.tab, [])
            tabs.append(tab)
        view = next((v for v in tab[1] if v[0] == s.view), None)
        if view is None:
            tab[1].append((s.view, [line]))
        else:
            view[1].append(line)
    return tabs


def load_run(run_dir: Path) -> Run:
    """Read ``run_dir`` for :func:`plot_runs` (:class:`PlotError` for a run of no known system)."""
    run_dir = Path(run_dir)
    metrics = _read_metrics(run_dir)
    series = _load_series(run_dir / "timeseries.csv")
    if "t" not in series:
        raise PlotError(f"{run_dir / 'timeseries.csv'} has no column 't'")
    system = system_of_run(run_dir, list(series), metrics)
    series = _with_derived(system.signals, series)
    return Run(run_dir, system, series, metrics, panels(system, series))


def title_of(run: Run) -> str:
    """A column's title: scenario — controller, then the first summary entries ``metrics.json`` holds."""
    m = run.metrics
    title = f"{m.get('scenario', run.path.name)} — {m.get('controller', '')}".rstrip(" —")
    quoted, missing = [], False
    for row in run.system.metrics:
        if row.key not in m:
            continue
        value = m[row.key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            missing = missing or value is None
            continue
        quoted.append(f"{row.label} {value:.4g}{' ' + row.unit if row.unit else ''}")
        if len(quoted) == TITLE_METRICS:
            break
    if quoted:
        title += "\n" + ", ".join(quoted)
    elif missing:  # null: the run ended before its metric windows
        title += "\n(run shorter than its metric windows)"
    return title


def figure_size(runs: list[Run]) -> tuple[float, float]:
    """(width, height) in inches of the figure of ``runs``."""
    tabs = _layout(runs)
    rows = sum(len(views) for _, views in tabs)
    return COLUMN_WIDTH_IN * len(runs), ROW_HEIGHT_IN * rows + TAB_TITLE_IN * len(tabs) + 0.6


def _layout(runs: list[Run]) -> list[tuple[str, list[str]]]:
    """Tabs and their views over all ``runs``, in first-seen order."""
    out: list[tuple[str, list[str]]] = []
    for run in runs:
        for tab, views in run.tabs:
            entry = next((e for e in out if e[0] == tab), None)
            if entry is None:
                entry = (tab, [])
                out.append(entry)
            entry[1].extend(v for v, _ in views if v not in entry[1])
    return out


def plot_runs(run_dirs: list[Path], out: Path, *, t_max: float | None = None) -> Path:
    """Write the figure of ``run_dirs`` (one column each) to ``out``.

    Parameters
    ----------
    run_dirs : list of Path
    out : Path
        Image file (its extension picks the format, e.g. ``.png``).
    t_max : float, optional
        Plot up to this time (s).

    Returns
    -------
    Path
        ``out``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = draw_figure([load_run(Path(d)) for d in run_dirs], t_max=t_max)
    from scenarios.output import file_beside

    out = Path(out)
    try:
        # beside the target, renamed when complete: a full disk leaves the old picture, not half of it
        with file_beside(out, "picture", parents=True) as tmp:
            fig.savefig(tmp, dpi=DPI, format=out.suffix.lstrip(".").lower() or "png")
    finally:
        plt.close(fig)
    return out


def draw_figure(runs: list[Run], *, t_max: float | None = None):
    """The figure of ``runs`` (:func:`load_run`): a panel per tab, a column per run.

    Each tab is a title row (an axes without frame holding the tab's name)
    followed by one row of axes per view; each axes' label is the JSON of
    ``["tab", tab]`` or ``["view", tab, view, column]``.  The caller closes
    the figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    layout = _layout(runs)
    if not layout:
        raise PlotError("nothing to plot: the runs' tables name no plotted series the CSVs hold")
    width, height = figure_size(runs)
    fig = plt.figure(figsize=(width, height))
    ratios = [h for _, views in layout for h in [TAB_TITLE_IN] + [ROW_HEIGHT_IN] * len(views)]
    grid = fig.add_gridspec(len(ratios), len(runs), height_ratios=ratios)
    first_axes: list = [None] * len(runs)
    t_end = [float(run.series["t"][-1]) if not t_max else min(t_max, float(run.series["t"][-1])) for run in runs]
    row = 0
    for i, (tab, views) in enumerate(layout):
        head = fig.add_subplot(grid[row, :], label=json.dumps(["tab", tab]))
        head.axis("off")
        head.text(0.0, 0.1, tab, transform=head.transAxes, fontsize=10, fontweight="bold", ha="left", va="bottom")
        row += 1
        for r, view in enumerate(views):
            row_first = None
            for j, run in enumerate(runs):
                ax = fig.add_subplot(grid[row, j], sharex=first_axes[j], sharey=row_first,
                                     label=json.dumps(["view", tab, view, j]))
                if first_axes[j] is None:
                    first_axes[j] = ax
                    ax.set_title(title_of(run), fontsize=9)
                row_first = row_first or ax
                _draw_view(ax, run, tab, view, t_max)
                ax.set_xlim(float(run.series["t"][0]), t_end[j])
                if j == 0:
                    ax.set_ylabel(view, fontsize=8)
                if i == len(layout) - 1 and r == len(views) - 1:
                    ax.set_xlabel("time (s)")
            row += 1
    fig.tight_layout(h_pad=0.3)
    return fig


def _draw_view(ax, run: Run, tab: str, view: str, t_max: float | None) -> None:
    t = run.series["t"]
    keep = t <= t_max if t_max else np.ones(len(t), dtype=bool)
    lines = next((ls for tb, vs in run.tabs if tb == tab for v, ls in vs if v == view), [])
    drawn = 0
    for line in lines:
        y = line.values[keep]
        if not np.any(np.isfinite(y)):
            continue
        ax.plot(t[keep], y, "--" if line.dashed else "-", color=line.color, lw=0.9 if line.dashed else 1.1,
                label=line.label)
        drawn += 1
    if drawn == 0:
        ax.text(0.5, 0.5, "not recorded in this run", transform=ax.transAxes, ha="center", va="center",
                fontsize=8, color="0.4")
    ax.grid(True, lw=0.3)
    ax.tick_params(labelsize=7)
    ax.ticklabel_format(axis="y", useOffset=False)  # values as they are (a cart at 1.5 m, not "+1.5")
    if drawn > 1:
        ax.legend(fontsize=6 if drawn > 6 else 7, loc="best", ncol=1 + (drawn - 1) // 6)


def main(argv: list[str] | None = None) -> int:
    """``python -m scenarios.plot``; returns the exit code (:mod:`scenarios.cli`'s)."""
    from scenarios.cli import EXIT_MISSING_EXTRA, EXIT_OUTPUT, Parser, _path, argument_type, one_line
    from scenarios.output import os_error_text

    parser = Parser(prog="python -m scenarios.plot", description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", type=_path, help="run directories (with timeseries.csv)")
    parser.add_argument("--out", type=_path, required=True, help="PNG file to write")
    parser.add_argument("--t-max", default=None, help="plot up to this time (s)",
                        type=argument_type(float, lambda v: math.isfinite(v) and v > 0.0, "must be > 0 s"))
    args = parser.parse_args(argv)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("error: python -m scenarios.plot needs matplotlib: pip install -e '.[plot]'", file=sys.stderr)
        return EXIT_MISSING_EXTRA
    for run_dir in args.runs:
        csv = Path(run_dir) / "timeseries.csv"
        try:
            header = read_header(run_dir)
        except OSError as exc:
            print(one_line(f"error: cannot read run directory {os_error_text(exc, csv)}"), file=sys.stderr)
            return EXIT_OUTPUT
        try:
            system_of_run(run_dir, header, _read_metrics(run_dir))
        except PlotError as exc:
            parser.error(str(exc))
    from scenarios.output import OutputError

    try:
        print(plot_runs(args.runs, args.out, t_max=args.t_max))
    except OutputError as exc:
        print(one_line(f"error: {exc}"), file=sys.stderr)
        return EXIT_OUTPUT
    except OSError as exc:
        print(one_line(f"error: cannot write {os_error_text(exc, args.out)}"), file=sys.stderr)
        return EXIT_OUTPUT
    except ValueError as exc:  # PlotError, an unknown image format, a CSV with too few rows
        parser.error(str(exc))
    except KeyboardInterrupt:
        print("interrupted (SIGINT)", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
