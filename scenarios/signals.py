"""One signal table per system: the single place a logged signal is named.

A system's table (``systems/<name>/signals.py``) is a tuple of
:class:`Signal`, one line each: name, SI unit, description, where the value
comes from and how it is shown.  Everything downstream is generated from it:

* the series of a run (:meth:`SignalTable.series`) from the loop's log,
* the CSV columns and their units (:meth:`SignalTable.csv_columns`),
* the Rerun entity tree, legends, scales and the blueprint tabs
  (:meth:`SignalTable.plot_specs`, :meth:`SignalTable.figures`),
* the summary the CLI prints (:class:`Metric` rows) and
* the column table of the system's page (:meth:`SignalTable.markdown`,
  ``python -m scenarios signals SYSTEM``).

Adding a signal is one line in one table.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

#: Where a signal's values come from.
SOURCES = ("time", "truth", "command", "controller", "derived")

PALETTE = _PALETTE = (
    (31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
    (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207),
)  # fmt: skip
GREY, BLUE, ORANGE, GREEN, RED = (60, 60, 60), _PALETTE[0], _PALETTE[1], _PALETTE[2], _PALETTE[3]

#: Prefix of controller-record entries outside the table in the series.
CONTROLLER_PREFIX = "ctrl_"


@dataclass(frozen=True)
class Signal:
    """One logged signal.

    Attributes
    ----------
    name : str
        Series and CSV column name.  A name ending in ``*`` is a pattern: it
        stands for every controller-record key with that prefix (sorted), e.g.
        ``vpf_*`` for the virtual power flows.
    unit : str
        SI unit of the value in the series and the CSV (``-`` for none).
    description : str
        One line for the column table of the system's page.
    source : str
        ``time`` (the sample time), ``truth`` (the plant's ground truth,
        :meth:`scenarios.protocols.Plant.truth`), ``command`` (the command
        vector the controller returned), ``controller`` (its ``record``) or
        ``derived`` (computed from other series by ``formula``).
    key : str, optional
        Name in the source (truth/command/record key); default ``name``.
    csv : bool
        Written to ``timeseries.csv``.
    tab, view : str, optional
        Recording: blueprint tab and the time-series view in it; no ``view``
        means the signal is not plotted.
    entity : str, optional
        Rerun entity path; default ``signals/<view slug>/<name>``.  For a
        pattern, the prefix of the per-key entity (``vpf`` → ``vpf/<key>``).
    label : str, optional
        Legend name (the plot unit is appended); default ``name``.
    plot_unit : str, optional
        Unit shown in the plot; default ``unit``.
    plot_scale : float
        Multiplier from the SI value to ``plot_unit``.
    color : tuple of int
        Line colour (RGB).
    formula : callable, optional
        ``formula(series) -> array`` for ``source="derived"``.
    optional : bool
        Left out of the series (and the CSV) when its source lacks the key
        (a controller that does not record it, a plant variant without it,
        e.g. the one-arm cart without an elbow).  A non-optional controller
        signal the record lacks is NaN ("not recorded"), so every run of a
        system has its core columns; a non-optional truth or command signal
        the plant lacks is an error.
    """

    name: str
    unit: str
    description: str
    source: str = "truth"
    key: str | None = None
    csv: bool = True
    tab: str | None = None
    view: str | None = None
    entity: str | None = None
    label: str | None = None
    plot_unit: str | None = None
    plot_scale: float = 1.0
    color: tuple[int, int, int] = BLUE
    formula: Callable[[Mapping[str, np.ndarray]], np.ndarray] | None = field(default=None, compare=False)
    optional: bool = False

    def __post_init__(self) -> None:
        if self.source not in SOURCES:
            raise ValueError(f"signal {self.name!r}: source must be one of {SOURCES}, got {self.source!r}")
        if self.source == "derived" and self.formula is None:
            raise ValueError(f"derived signal {self.name!r} needs a formula")
        if self.is_pattern and self.source != "controller":
            raise ValueError(f"pattern signal {self.name!r} must come from the controller record")
        if (self.view is None) != (self.tab is None):
            raise ValueError(f"signal {self.name!r}: give both tab and view, or neither")

    @property
    def is_pattern(self) -> bool:
        return self.name.endswith("*")

    @property
    def source_key(self) -> str:
        return self.key if self.key is not None else self.name

    @property
    def shown_unit(self) -> str:
        return self.plot_unit if self.plot_unit is not None else self.unit


@dataclass(frozen=True)
class Metric:
    """One line of the CLI's run summary: metrics-JSON key, label, unit."""

    key: str
    label: str
    unit: str = ""


@dataclass(frozen=True)
class PlotSpec:
    """How one series is drawn in the recording (entity, legend, scale, colour)."""

    path: str
    label: str
    scale: float = 1.0
    color: tuple[int, int, int] = BLUE


def _slug(text: str) -> str:
    out = []
    for ch in text.lower():
        out.append(ch if (ch.isascii() and ch.isalnum()) else "_")
    slug = "".join(out).strip("_")
    while "__" in slug:
        slug = slug.replace("__", "_")
    return slug or "signal"


def entity_part(text: str) -> str:
    """``text`` as one entity-path part (what Rerun's escaping would keep)."""
    return "".join(ch if (ch.isascii() and (ch.isalnum() or ch in "_-.")) else "_" for ch in text) or "_"


class SignalTable:
    """A system's signals (see the module docstring).

    Parameters
    ----------
    signals : sequence of Signal
        In CSV order.  Names must be unique.
    layout : sequence of (tab, sequence of view), optional
        Order of the blueprint's tabs and of the views in each; tabs and
        views not listed follow in table order.
    """

    def __init__(self, signals: Sequence[Signal], *, layout: Sequence[tuple[str, Sequence[str]]] = ()) -> None:
        names = [s.name for s in signals]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"duplicate signal names: {dup}")
        self.signals: tuple[Signal, ...] = tuple(signals)
        self._by_name = {s.name: s for s in self.signals}
        self.layout = tuple((tab, tuple(views)) for tab, views in layout)

    def __iter__(self):
        return iter(self.signals)

    def __contains__(self, name: str) -> bool:
        return name in self._by_name

    def __getitem__(self, name: str) -> Signal:
        return self._by_name[name]

    def names(self, source: str) -> tuple[str, ...]:
        """Source keys of the signals from ``source`` (table order)."""
        return tuple(s.source_key for s in self.signals if s.source == source)

    # ------------------------------------------------------------ series

    def series(
        self,
        *,
        t: np.ndarray,
        truth: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray],
        record: Mapping[str, np.ndarray],
    ) -> dict[str, np.ndarray]:
        """All series of a run, SI units, shape (n,) each.

        Table signals first (a controller signal missing from the record is
        NaN: "not recorded"), then the truth values outside the table, then
        every record entry outside the table as ``ctrl_<key>``.
        """
        n = len(t)
        out: dict[str, np.ndarray] = {}
        used_record: set[str] = set()
        nan = np.full(n, np.nan)
        for s in self.signals:
            if s.source == "time":
                out[s.name] = np.asarray(t, dtype=float)
            elif s.source in ("truth", "command"):
                values = truth if s.source == "truth" else commands
                if s.source_key in values:
                    out[s.name] = np.asarray(values[s.source_key], dtype=float)
                elif not s.optional:
                    raise KeyError(f"the plant logs no {s.source} value {s.source_key!r} for signal {s.name!r}")
            elif s.source == "controller":
                if s.is_pattern:
                    for key in self._matches(s, record):
                        out[key] = np.asarray(record[key], dtype=float)
                        used_record.add(key)
                else:
                    key = s.source_key
                    if key in record:
                        out[s.name] = np.asarray(record[key], dtype=float)
                        used_record.add(key)
                    elif not s.optional:
                        out[s.name] = nan
        for s in self.signals:
            if s.source == "derived":
                out[s.name] = np.asarray(s.formula(out), dtype=float)
        for name, values in truth.items():
            out.setdefault(name, np.asarray(values, dtype=float))
        for key, values in record.items():
            if key not in used_record:
                out.setdefault(CONTROLLER_PREFIX + key, np.asarray(values, dtype=float))
        return out

    def series_from_log(self, log) -> dict[str, np.ndarray]:
        """:meth:`series` of a :class:`scenarios.loop.SimulationLog`."""
        return self.series(t=log.t, truth=log.truth_dict(), commands=log.command_dict(), record=log.controller)

    # ------------------------------------------------------------ CSV

    def csv_columns(self, series: Mapping[str, np.ndarray]) -> list[str]:
        """CSV columns of a run, table order; patterns expand to the keys present.

        A controller signal the run's controller did not record is left out
        only if it is entirely absent from ``series``.
        """
        return self._present((s for s in self.signals if s.csv), series)

    def unit(self, column: str) -> str:
        """SI unit of a series or CSV column (patterns included)."""
        s = self._by_name.get(column) or self._pattern_for(column)
        return s.unit if s is not None else ""

    def column_docs(self, columns: Sequence[str]) -> dict[str, dict[str, str]]:
        """``{column: {"unit": ..., "description": ...}}`` for ``columns`` (patterns resolved)."""
        out = {}
        for c in columns:
            s = self._by_name.get(c) or self._pattern_for(c)
            out[c] = {"unit": self.unit(c), "description": s.description if s is not None else ""}
        return out

    # ------------------------------------------------------------ recording

    def _present(self, rows, series: Mapping[str, np.ndarray]) -> list[str]:
        """Series names of ``rows`` that ``series`` holds, in row order, patterns expanded."""
        out: list[str] = []
        for s in rows:
            if s.is_pattern:
                out += self._matches(s, series)
            elif s.name in series:
                out.append(s.name)
        return out

    def _matches(self, pattern: Signal, keys) -> list[str]:
        """The keys a pattern row stands for: its prefix plus something, not a table name (sorted)."""
        return sorted(k for k in keys if k not in self._by_name and self._pattern_for(k) is pattern)

    def _pattern_for(self, name: str) -> Signal | None:
        for s in self.signals:
            if s.is_pattern and name.startswith(s.name[:-1]) and len(name) > len(s.name) - 1:
                return s
        return None

    def plot_spec(self, name: str, index: int = 0) -> PlotSpec:
        """Entity, legend, scale and colour of series ``name``.

        Table signals follow their row; names matched by a pattern go to
        ``<entity>/<key without prefix>``; anything else to ``other/<name>``
        with a palette colour (``index`` picks it).
        """
        s = self._by_name.get(name)
        if s is not None and not s.is_pattern:
            label = s.label if s.label is not None else s.name
            path = s.entity or f"signals/{_slug(s.view or 'signals')}/{entity_part(s.name)}"
            return PlotSpec(path, f"{label} [{s.shown_unit}]", s.plot_scale, s.color)
        color = _PALETTE[index % len(_PALETTE)]
        p = self._pattern_for(name)
        if p is not None:
            rest = name[len(p.name) - 1:]
            root = p.entity or _slug(p.name[:-1])
            return PlotSpec(f"{root}/{entity_part(rest)}", f"{rest} [{p.shown_unit}]", p.plot_scale, color)
        return PlotSpec("other/" + entity_part(name), name, 1.0, color)

    def plotted(self, series: Mapping[str, np.ndarray]) -> list[str]:
        """Names of the series the recording draws (table order, then patterns)."""
        return self._present((s for s in self.signals if s.view is not None), series)

    def figures(self) -> tuple[tuple[str, tuple[tuple[str, tuple[str, ...]], ...]], ...]:
        """Blueprint: ``(tab, ((view, (entity, ...)), ...))`` in table order.

        Pattern signals give a whole-subtree view, written as the entity
        root followed by ``/**``.
        """
        tabs: dict[str, dict[str, list[str]]] = {tab: {v: [] for v in views} for tab, views in self.layout}
        for s in self.signals:
            if s.view is None:
                continue
            views = tabs.setdefault(s.tab, {})
            if s.is_pattern:
                views.setdefault(s.view, []).append((s.entity or _slug(s.name[:-1])) + "/**")
            else:
                views.setdefault(s.view, []).append(self.plot_spec(s.name).path)
        return tuple(
            (tab, tuple((v, tuple(paths)) for v, paths in views.items() if paths))
            for tab, views in tabs.items()
            if any(views.values())
        )

    # ------------------------------------------------------------ docs

    def markdown(self) -> str:
        """The column table of the system's page: CSV columns with unit and description."""
        lines = ["| column | unit | description |", "|---|---|---|"]
        for s in self.signals:
            if s.csv:
                lines.append(f"| `{s.name}` | {s.unit} | {s.description} |")
        return "\n".join(lines)


def format_summary(metrics: Mapping, rows: Sequence[Metric], *, title: str) -> str:
    """The CLI's run summary: one line per metric present (finite or not)."""
    lines = [title]
    for m in rows:
        value = metrics.get(m.key)
        if value is None:
            continue
        if m.key == "real_time_factor" and metrics.get("loop_real_time_factor") is not None:
            # The whole run's factor includes the set-up: the loop's and the set-up's apart.
            lines.append(f"  {m.label + ' (whole run)':<44} {value:>10.4g} {m.unit}")
            lines.append(f"  {m.label + ' (simulation loop)':<44} {metrics['loop_real_time_factor']:>10.4g} {m.unit}")
            if metrics.get("setup_s") is not None:
                lines.append(f"  {'set-up before the first step':<44} {metrics['setup_s']:>10.4g} s")
            if metrics.get("startup_s") is not None:
                lines.append(f"  {'start-up (process start to first step)':<44} {metrics['startup_s']:>10.4g} s")
            continue
        lines.append(f"  {m.label:<44} {value:>10.4g} {m.unit}")
    return "\n".join(lines)
