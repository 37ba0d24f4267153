"""A run directory in the formats of other tools: MAT for Matlab/Simulink, Parquet for pandas/xarray/Arrow.

``python -m scenarios export RUN_DIR --format mat|parquet [--out FILE]``
writes ``RUN_DIR/timeseries.mat`` or ``RUN_DIR/timeseries.parquet`` (or
``FILE``) from the run's ``timeseries.csv``, ``columns.json`` and
``metrics.json``; the values are the CSV's, bit for bit.

MAT (:func:`write_mat`, :func:`scipy.io.savemat`, MAT 5, compressed): the
variables

``timeseries``
    a struct, one field per CSV column (a column vector, float64; SI units);
    a column name that is not a Matlab identifier is made one (letters,
    digits and ``_``, starting with a letter, at most 63 characters);
``columns``
    the CSV column names, in order (a cell array of strings), and
    ``fields``, the struct field of each;
``units``, ``descriptions``
    structs with the same fields: each column's unit and description
    (``columns.json``);
``metrics``
    ``metrics.json`` as a struct (a number, a string, or a nested struct;
    ``null`` is NaN, a list a vector or a cell array).

Matlab: ``s = load('timeseries.mat'); plot(s.timeseries.t, s.timeseries.tip_true)``.

Parquet (:func:`write_parquet`, :mod:`pyarrow`): one float64 column per CSV
column, in order; each field's metadata holds its ``unit`` and
``description``, the schema's metadata ``flexboom.metrics`` (the JSON of
``metrics.json``).  pandas: ``pandas.read_parquet("timeseries.parquet")``;
the metrics: ``json.loads(pyarrow.parquet.read_schema(path).metadata[b"flexboom.metrics"])``.

Each file is written to a temporary name beside it and renamed.
"""

from __future__ import annotations

import csv
import json
import keyword
import math
import os
import re
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

FORMATS = ("mat", "parquet")
#: Matlab's longest variable or field name.
MATLAB_NAME_MAX = 63
#: The Parquet schema's metadata key of ``metrics.json``.
PARQUET_METRICS_KEY = b"flexboom.metrics"


class ExportError(ValueError):
    """A run directory that cannot be read, or an output that cannot be written (one line)."""


@dataclass(frozen=True)
class Run:
    """The files of a run directory as read by :func:`read_run`.

    Attributes
    ----------
    columns : tuple of str
        The CSV's column names, in order.
    data : dict of str to ndarray
        Each column (float64, the CSV's values).
    docs : dict of str to dict
        ``columns.json``: each column's ``unit`` and ``description`` (empty where absent).
    metrics : dict
        ``metrics.json`` (empty where absent).
    """

    columns: tuple[str, ...]
    data: dict
    docs: dict
    metrics: dict


def read_run(run_dir: str | os.PathLike[str]) -> Run:
    """Read ``timeseries.csv`` (required), ``columns.json`` and ``metrics.json`` of ``run_dir``."""
    run_dir = Path(run_dir)
    path = run_dir / "timeseries.csv"
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            header = next(csv.reader(fh), None)
            if not header:
                raise ExportError(f"{path} has no header line")
            values = np.loadtxt(fh, delimiter=",", dtype=np.float64, ndmin=2)
    except OSError as exc:
        raise ExportError(f"cannot read {path}: {exc.strerror or exc}") from None
    except ValueError as exc:
        raise ExportError(f"cannot read {path}: {' '.join(str(exc).split())}") from None
    if values.size == 0:
        values = np.zeros((0, len(header)))
    if values.shape[1] != len(header):
        raise ExportError(f"{path}: {values.shape[1]} values a row for {len(header)} columns")
    columns = tuple(header)
    data = {name: np.ascontiguousarray(values[:, i]) for i, name in enumerate(columns)}
    return Run(columns, data, _read_json(run_dir / "columns.json"), _read_json(run_dir / "metrics.json"))


def _read_json(path: Path) -> dict:
    if not path.exists():
        return {}
    try:
        value = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ExportError(f"cannot read {path}: {' '.join(str(exc).split())}") from None
    return value if isinstance(value, dict) else {}


def matlab_name(name: str, taken: set[str] | None = None) -> str:
    """``name`` as a Matlab identifier (letters, digits, ``_``; a letter first; at most 63 characters),
    made unique against ``taken`` (which it is added to) by a ``_2``, ``_3``, ... suffix."""
    out = re.sub(r"[^0-9A-Za-z_]", "_", name)
    if not out or not out[0].isalpha():
        out = "x" + out
    if keyword.iskeyword(out):
        out += "_"
    out = out[:MATLAB_NAME_MAX]
    if taken is not None:
        base, k = out, 2
        while out in taken:
            suffix = f"_{k}"
            out, k = base[:MATLAB_NAME_MAX - len(suffix)] + suffix, k + 1
        taken.add(out)
    return out


def _mat_value(value):
    """A JSON value as savemat takes it (``None`` as NaN, a dict as a struct of Matlab names)."""
    if value is None:
        return math.nan
    if isinstance(value, bool):
        return value
    if isinstance(value, Mapping):
        taken: set[str] = set()
        return {matlab_name(str(k), taken): _mat_value(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        items = [_mat_value(v) for v in value]
        if items and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in items):
            return np.asarray(items, dtype=float)
        cell = np.empty((len(items),), dtype=object)
        for i, v in enumerate(items):
            cell[i] = v
        return cell
    return value


def _atomic(path: Path, write) -> Path:
    """``write(tmp_path)`` then rename onto ``path``; the temporary file is removed on failure."""
    path = Path(path)
    from scenarios.output import OutputError, check_output_file

    try:
        check_output_file(path, "export")  # a link or a device there is refused, not replaced (issue 27)
    except OutputError as exc:
        raise ExportError(str(exc)) from None
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}-", suffix=".tmp")
    except OSError as exc:
        raise ExportError(f"cannot write {path}: {exc.strerror or exc}") from None
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise ExportError(f"cannot write {path}: {exc.strerror or exc}") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_mat(run: Run, path: str | os.PathLike[str]) -> Path:
    """Write ``run`` as a MAT 5 file (see the module docstring); returns the path."""
    from scipy.io import savemat

    taken: set[str] = set()
    fields = [matlab_name(c, taken) for c in run.columns]
    cols = np.empty((len(run.columns),), dtype=object)
    names = np.empty((len(fields),), dtype=object)
    for i, (c, f) in enumerate(zip(run.columns, fields)):
        cols[i], names[i] = c, f
    doc = {c: run.docs.get(c, {}) if isinstance(run.docs.get(c), Mapping) else {} for c in run.columns}
    payload = {
        "timeseries": {f: run.data[c].reshape(-1, 1) for c, f in zip(run.columns, fields)},
        "columns": cols,
        "fields": names,
        "units": {f: str(doc[c].get("unit", "")) for c, f in zip(run.columns, fields)},
        "descriptions": {f: str(doc[c].get("description", "")) for c, f in zip(run.columns, fields)},
        "metrics": _mat_value(run.metrics),
    }
    return _atomic(Path(path), lambda tmp: savemat(tmp, payload, do_compression=True, long_field_names=True,
                                                   oned_as="column"))


def write_parquet(run: Run, path: str | os.PathLike[str]) -> Path:
    """Write ``run`` as a Parquet file (see the module docstring); returns the path."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise ExportError("Parquet needs pyarrow: pip install -c constraints.txt -e '.[export]'") from None
    fields = []
    for c in run.columns:
        doc = run.docs.get(c) if isinstance(run.docs.get(c), Mapping) else {}
        meta = {"unit": str(doc.get("unit", "")), "description": str(doc.get("description", ""))}
        fields.append(pa.field(c, pa.float64(), metadata=meta))
    from scenarios.output import dumps_json

    schema = pa.schema(fields, metadata={PARQUET_METRICS_KEY: dumps_json(run.metrics, indent=None).encode()})
    table = pa.Table.from_arrays([pa.array(run.data[c], type=pa.float64()) for c in run.columns], schema=schema)
    return _atomic(Path(path), lambda tmp: pq.write_table(table, tmp))


def export(run_dir: str | os.PathLike[str], fmt: str, out: str | os.PathLike[str] | None = None) -> Path:
    """Write ``run_dir``'s run as ``fmt`` (one of :data:`FORMATS`) to ``out`` (default
    ``RUN_DIR/timeseries.<fmt>``); returns the path written."""
    if fmt not in FORMATS:
        raise ExportError(f"format must be one of {', '.join(FORMATS)}, got {fmt!r}")
    run = read_run(run_dir)
    target = Path(out) if out is not None else Path(run_dir) / f"timeseries.{fmt}"
    if target.suffix != f".{fmt}":
        raise ExportError(f"the output of --format {fmt} must end in .{fmt}, got {str(target)!r}")
    if not target.parent.is_dir():
        raise ExportError(f"cannot write {target}: its directory {target.parent} does not exist")
    return (write_mat if fmt == "mat" else write_parquet)(run, target)


def add_arguments(p) -> None:
    """The ``export`` subcommand's arguments."""
    p.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run directory (python -m scenarios run ... --out)")
    p.add_argument("--format", required=True, choices=FORMATS, help="mat (Matlab, scipy.io.savemat) or parquet (pyarrow)")
    p.add_argument("--out", type=Path, default=None, help="the file (default RUN_DIR/timeseries.FORMAT)")


def command(args, parser) -> int:
    """Run ``python -m scenarios export``: a bad run directory or output is a one-line error (exit 2 / 3)."""
    run_dir = Path(args.run_dir)
    if not (run_dir / "timeseries.csv").is_file():
        parser.error(f"{run_dir} is not a run directory (no timeseries.csv)")
    if args.out is not None and Path(args.out).suffix != f".{args.format}":
        parser.error(f"--out of --format {args.format} must end in .{args.format}, got {str(args.out)!r}")
    try:
        out = export(run_dir, args.format, args.out)
    except ExportError as exc:
        import sys

        print(f"error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 3
    print(out)
    return 0
