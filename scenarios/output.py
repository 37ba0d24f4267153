"""Writing a run's outputs: ``timeseries.csv``, ``metrics.json``, ``recording.rrd``.

The columns of the CSV come from the system's signal table
(:meth:`scenarios.signals.SignalTable.csv_columns`).

Every file is written to a temporary name in the output directory and moved
into place with :func:`os.replace`, so an interrupted or failed run never
leaves a half-written file.  :func:`prepare_out_dir` checks up front that
the directory can be written, before any simulation time is spent.
"""

from __future__ import annotations

import io
import json
import math
import os
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

class OutputError(RuntimeError):
    """The output directory cannot be used."""


def prepare_out_dir(path: Path) -> Path:
    """Create ``path`` if needed and check it is a writable directory."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise OutputError(f"output path {str(path)!r} exists and is not a directory")
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".probe-", delete=True):
            pass
    except OSError as exc:
        raise OutputError(f"cannot write to output directory {str(path)!r}: {exc.strerror or exc}") from None
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _atomic_write_text(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}-", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file normal permissions
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_csv(path: Path, columns: Sequence[str], data: Mapping[str, np.ndarray]) -> None:
    """CSV with a header row; every float with 12 significant digits.

    The file is a deterministic function of the run (same seed, same bytes).
    12 digits resolve far below any sensor or model precision here and
    format twice as fast as the 17 a bit-exact round trip would need.
    """
    arrays = [np.asarray(data[c], dtype=float) for c in columns]
    n = len(arrays[0])
    if any(len(a) != n for a in arrays):
        raise ValueError("all CSV columns must have the same length")
    table = np.column_stack(arrays) if arrays else np.empty((0, 0))
    buf = io.StringIO()
    buf.write(",".join(columns) + "\n")
    np.savetxt(buf, table, fmt="%.12g", delimiter=",")
    _atomic_write_text(path, buf.getvalue())


def _json_safe(value):
    if isinstance(value, dict):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if isinstance(value, (np.floating, float)):
        v = float(value)
        return v if math.isfinite(v) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def write_json(path: Path, payload: Mapping) -> None:
    """Pretty JSON; NaN/inf become null."""
    _atomic_write_text(path, json.dumps(_json_safe(payload), indent=2, sort_keys=False) + "\n")
