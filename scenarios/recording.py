"""Headless Rerun recordings of a simulation run (the product's results view).

:func:`write_recording` turns a run (a :class:`scenarios.loop.SimulationLog`
plus any extra series) into one ``.rrd`` file: the animated 3-D MuJoCo scene,
the system's time series and a default blueprint laying them out.  Nothing
is shown or sent over a network; the file is opened later with
``rerun path/to/run.rrd``.  This module is generic: what a series is called,
its entity, unit and plot tab come from the system's signal table
(:class:`scenarios.signals.SignalTable`); which body goes to which entity
from the system's ``body_entities``/``body_patterns``.

Entity tree
-----------
Everything time-varying is on the ``sim_time`` timeline (a duration, s)::

    world                          ViewCoordinates (right-handed, z up), static
    ├── <body>                     Transform3D (the body's world pose) per MuJoCo body
    │   └── <geom>                 Boxes3D/Capsules3D/Cylinders3D/Ellipsoids3D, static,
    │                              in the body frame (the floor plane as a 1 mm slab)
    └── <point entities>           Points3D given by the system (e.g. tip reference)
    signals/...                    Scalars: the table's signals (entity per row)
    <pattern>/<key>                Scalars: pattern rows (e.g. ``vpf/<name>``)
    other/<name>                   Scalars, as given (series not in the table)

Body entities are siblings (never nested), each carrying its MuJoCo *world*
pose, so a geometry entity's pose is exactly ``xpos``/``xquat`` composed with
the geom's ``geom_pos``/``geom_quat``.  Bodies whose pose never changes get
one static transform instead of a column.  Geom names drop the body prefix
and a trailing ``_geom`` (an empty result becomes the geom type, e.g. ``box``).

Series
------
:func:`plot_series` picks, from a run's series, those the table plots (its
rows with a ``view``, pattern rows expanded).  Units: each row's plot unit
and scale (e.g. degrees for angles); the unit is part of each series' legend
name (``SeriesLines.names``, e.g. ``"ref [deg]"``); entity paths carry none.
Non-finite samples are dropped per series (NaN marks "not recorded"), and a
series with no finite sample is skipped.

Blueprint
---------
The 3-D view on the left (camera along the system's ``camera`` axis), and
on the right one tab per table tab (:meth:`SignalTable.figures`), then
"Other" when present.  Views with no logged entity are left out.
"""

from __future__ import annotations

import errno
import os
import re
import shutil
import threading
import time
import uuid
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from rerun.chunk import RrdReader
from rerun.error_utils import catch_and_log_exceptions

from scenarios.signals import GREY, PALETTE, PlotSpec, SignalTable

if TYPE_CHECKING:
    from scenarios.loop import SimulationLog

#: The timeline every temporal entity is logged on (durations in seconds).
TIMELINE = "sim_time"

#: The longest one flush of a recording may wait for Rerun's file writer (s).  On a full or failing
#: disk the writer stops draining and an unbounded flush blocked the main thread for good (SIGTERM
#: included); past this the recording fails with one line.
FLUSH_TIMEOUT_S = 20.0
#: A flush waits in slices this long, so that a signal is handled between them.
_FLUSH_SLICE_S = 0.2
#: A flush that has not drained after this long on a full disk (< 64 kB free) fails at once.
_FULL_DISK_GRACE_S = 2.0


def _disk_full(path: Path) -> bool:
    try:
        return shutil.disk_usage(path).free < (64 << 10)
    except OSError:
        return False


class RecordingFailed(RuntimeError):
    """Rerun's file writer failed or stopped: ``str()`` is ``PATH: REASON``; ``reason`` alone names the
    writer's error and the free space (taken at the failure, before the temporary files go)."""

    def __init__(self, path: Path, reason: str) -> None:
        super().__init__(f"{path}: {reason}")
        self.reason = reason


def _disk_note(path: Path) -> str:
    try:
        usage = shutil.disk_usage(path)
    except OSError:
        return ""
    if usage.free < (1 << 20):
        return f" (disk full: {usage.free // 1024} kB free)"
    return f" ({usage.free // 1024} kB free)"


def _flush(rec: rr.RecordingStream, path: Path, timeout_s: float | None = None) -> None:
    """``rec.flush()``, bounded by ``timeout_s`` (default :data:`FLUSH_TIMEOUT_S`); raises
    :class:`RecordingFailed` when Rerun's writer fails or does not drain in time."""
    limit = FLUSH_TIMEOUT_S if timeout_s is None else timeout_s
    deadline = time.monotonic() + limit
    while True:
        try:
            rec.flush(timeout_sec=_FLUSH_SLICE_S)
            return
        except Exception as exc:  # noqa: BLE001 - Rerun raises its own types (a timeout, a dead writer)
            text = " ".join(str(exc).split("\n", 1)[0].split())
            if "timeout" not in text.lower() and "timed out" not in text.lower():
                raise RecordingFailed(path, f"the Rerun file writer failed ({text or type(exc).__name__})"
                                      f"{_disk_note(path.parent)}") from None
        now = time.monotonic()
        if now >= deadline or (now + limit - deadline > _FULL_DISK_GRACE_S and _disk_full(path.parent)):
            raise RecordingFailed(path, f"the Rerun file writer did not finish within {now + limit - deadline:.2g} s"
                                  f"{_disk_note(path.parent)}")


def _close(rec: rr.RecordingStream, path: Path, timeout_s: float) -> bool:
    """Flush (bounded) and disconnect ``rec``; a disconnect that does not return within ``timeout_s``
    is left to a daemon thread.  False if the stream could not be closed cleanly."""
    try:
        _flush(rec, path, timeout_s)
    except RecordingFailed:
        ok = False
    else:
        ok = True
    done = threading.Event()

    def disconnect() -> None:
        try:
            rec.disconnect()
        except Exception:  # noqa: BLE001 - closing a failed stream
            pass
        finally:
            done.set()

    worker = threading.Thread(target=disconnect, name="rerun-disconnect", daemon=True)
    worker.start()
    closed = done.wait(timeout_s)
    if not closed:
        # The stream's writer is stuck (a full disk): Rerun's exit handler would flush it, and wait,
        # for ever.  Nothing of it is wanted any more (its file is removed).
        rr.unregister_shutdown()
    return closed and ok

#: Camera axes: the direction the default 3-D view looks along.
CAMERAS = ("+y", "-z")

_PLANE_THICKNESS_M = 0.001
_POINT_RADIUS_M = 0.04
_GEOM_TYPE_NAMES = {
    int(mujoco.mjtGeom.mjGEOM_PLANE): "plane",
    int(mujoco.mjtGeom.mjGEOM_SPHERE): "sphere",
    int(mujoco.mjtGeom.mjGEOM_CAPSULE): "capsule",
    int(mujoco.mjtGeom.mjGEOM_ELLIPSOID): "ellipsoid",
    int(mujoco.mjtGeom.mjGEOM_CYLINDER): "cylinder",
    int(mujoco.mjtGeom.mjGEOM_BOX): "box",
}


def plot_series(table: SignalTable, series: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The series of a run that ``table`` plots, in table order (SI units)."""
    return {name: series[name] for name in table.plotted(series)}


# ---------------------------------------------------------------- scene


def body_entity_path(
    model: mujoco.MjModel,
    body_id: int,
    *,
    body_entities: Mapping[str, str] | None = None,
    body_patterns: tuple[tuple[str, str], ...] = (),
) -> str:
    """Entity path of a MuJoCo body (``world`` for the world body).

    ``body_entities`` maps body names to paths; ``body_patterns`` are
    ``(regex, format)`` pairs whose first group (an int) fills the format;
    any other body is ``world/<name>``.
    """
    if body_id == 0:
        return "world"
    name = model.body(body_id).name
    if body_entities and name in body_entities:
        return body_entities[name]
    for pattern, fmt in body_patterns:
        m = re.match(pattern, name)
        if m:
            return fmt.format(int(m.group(1)))
    return "world/" + rr.escape_entity_path_part(name or f"body_{body_id}")


def _geom_child_name(model: mujoco.MjModel, geom_id: int) -> str:
    gname = model.geom(geom_id).name
    body_id = int(model.geom_bodyid[geom_id])
    bname = model.body(body_id).name if body_id else ""
    short = gname
    for prefix in (f"{bname}_", f"{bname.split('_')[0]}_"):
        if bname and short.startswith(prefix):
            short = short[len(prefix):]
            break
    if short.endswith("_geom"):
        short = short[: -len("_geom")]
    if short in ("", "geom"):
        short = _GEOM_TYPE_NAMES.get(int(model.geom_type[geom_id]), "geom")
    return rr.escape_entity_path_part(short)


def _wxyz_to_xyzw(q: np.ndarray) -> np.ndarray:
    return q[..., [1, 2, 3, 0]]


def _geom_archetype(model: mujoco.MjModel, geom_id: int) -> Any | None:
    """The static archetype of one geom in its body's frame (None: not drawn)."""
    gtype = int(model.geom_type[geom_id])
    size = np.asarray(model.geom_size[geom_id], dtype=float)
    pos = np.asarray(model.geom_pos[geom_id], dtype=float)
    quat_wxyz = np.asarray(model.geom_quat[geom_id], dtype=float)
    quat = _wxyz_to_xyzw(quat_wxyz)
    rgba = np.asarray(model.geom_rgba[geom_id], dtype=float)
    if rgba[3] <= 0.0:
        return None
    color = np.clip(np.round(rgba * 255.0), 0, 255).astype(np.uint8)
    solid = rr.components.FillMode.Solid
    G = mujoco.mjtGeom
    if gtype == G.mjGEOM_BOX:
        return rr.Boxes3D(half_sizes=[size], centers=[pos], quaternions=[quat], colors=[color], fill_mode=solid)
    if gtype == G.mjGEOM_PLANE:
        half = [size[0] if size[0] > 0 else 5.0, size[1] if size[1] > 0 else 5.0, 0.5 * _PLANE_THICKNESS_M]
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, quat_wxyz)
        center = pos - 0.5 * _PLANE_THICKNESS_M * rot.reshape(3, 3)[:, 2]  # top face on the plane
        return rr.Boxes3D(half_sizes=[half], centers=[center], quaternions=[quat], colors=[color], fill_mode=solid)
    if gtype == G.mjGEOM_CYLINDER:
        return rr.Cylinders3D(
            lengths=[2.0 * size[1]], radii=[size[0]], centers=[pos], quaternions=[quat], colors=[color], fill_mode=solid
        )
    if gtype == G.mjGEOM_CAPSULE:
        # MuJoCo: centred on geom_pos along the local z axis, half-length size[1];
        # Rerun: one end at the translation, extending along the rotated +z.
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, quat_wxyz)
        start = pos - size[1] * rot.reshape(3, 3)[:, 2]
        return rr.Capsules3D(
            lengths=[2.0 * size[1]],
            radii=[size[0]],
            translations=[start],
            quaternions=[quat],
            colors=[color],
            fill_mode=solid,
        )
    if gtype == G.mjGEOM_SPHERE or gtype == G.mjGEOM_ELLIPSOID:
        half = [size[0]] * 3 if gtype == G.mjGEOM_SPHERE else size
        return rr.Ellipsoids3D(half_sizes=[half], centers=[pos], quaternions=[quat], colors=[color], fill_mode=solid)
    return None  # meshes, height fields, ...: not drawn


def _rest_poses(model: mujoco.MjModel) -> np.ndarray:
    """Body world poses (nbody, 7) at keyframe ``rest`` (or ``qpos0``)."""
    data = mujoco.MjData(model)
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "rest")
    if key >= 0:
        data.qpos[:] = model.key_qpos[key]
    mujoco.mj_kinematics(model, data)
    return np.concatenate([data.xpos, data.xquat], axis=1)


# ---------------------------------------------------------------- blueprint


def _extent(poses: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Lowest and highest finite body position over ``poses`` (..., 7); None if none is finite."""
    pts = poses[..., :3].reshape(-1, 3)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    if len(pts) == 0:
        return None
    return pts.min(axis=0), pts.max(axis=0)


def _merge_extent(a, b):
    """The extent covering two extents (either may be None); min/max are exact, so merging
    the extents of the chunks of a run gives the extent of the whole run."""
    if a is None or b is None:
        return b if a is None else a
    return np.minimum(a[0], b[0]), np.maximum(a[1], b[1])


def _eye(poses: np.ndarray, camera: str) -> rrb.EyeControls3D:
    """Camera along ``camera`` (``+y``: from -y at the x-z plane; ``-z``: from above) at the swept region."""
    return _eye_at(_extent(poses), camera)


def _eye_at(extent, camera: str) -> rrb.EyeControls3D:
    """:func:`_eye` of a region given by its extent (None: the origin)."""
    lo, hi = extent if extent is not None else (np.zeros(3), np.zeros(3))
    center = 0.5 * (lo + hi)
    extent = max(float(np.max(hi - lo)), 1.0)
    if camera == "-z":
        return rrb.EyeControls3D(
            position=[center[0], center[1] - 0.3 * extent, center[2] + 1.6 * extent],
            look_target=center.tolist(),
            eye_up=[0.0, 1.0, 0.0],
        )
    return rrb.EyeControls3D(
        position=[center[0], center[1] - 1.6 * extent, center[2] + 0.15 * extent],
        look_target=center.tolist(),
        eye_up=[0.0, 0.0, 1.0],
    )


def build_blueprint(
    entity_paths: set[str] | list[str],
    *,
    table: SignalTable,
    poses: np.ndarray | None = None,
    camera: str = "+y",
    scene_name: str = "Scene",
    extent: tuple[np.ndarray, np.ndarray] | None = None,
) -> rrb.Blueprint:
    """Default layout for the logged ``entity_paths`` (see the module docstring).

    The camera looks at the region the ``poses`` sweep, or at ``extent``
    (lowest and highest body position) when the poses were streamed.
    """
    present = set(entity_paths)
    tabs: list[rrb.Container | rrb.View] = []
    for tab_name, views in table.figures():
        tab_views = []
        for view_name, members in views:
            subtree = [p[:-3] for p in members if p.endswith("/**")]
            if subtree:
                if any(p.startswith(root + "/") for root in subtree for p in present):
                    tab_views.append(rrb.TimeSeriesView(origin=subtree[0], name=view_name))
                continue
            contents = [p for p in members if p in present]
            if contents:
                tab_views.append(rrb.TimeSeriesView(origin="/", contents=contents, name=view_name))
        if len(tab_views) == 1 and tab_views[0].origin != "/":  # type: ignore[attr-defined]
            tabs.append(tab_views[0])
        elif tab_views:
            tabs.append(rrb.Vertical(*tab_views, name=tab_name))
    if any(p.startswith("other/") for p in present):
        tabs.append(rrb.TimeSeriesView(origin="other", name="Other"))
    scene = rrb.Spatial3DView(
        origin="world",
        name=scene_name,
        eye_controls=(_eye(poses, camera) if poses is not None
                      else _eye_at(extent, camera) if extent is not None else None),
    )
    layout = rrb.Horizontal(scene, rrb.Tabs(*tabs), column_shares=[2, 3]) if tabs else scene
    return rrb.Blueprint(layout, rrb.TimePanel(timeline=TIMELINE), auto_views=False, collapse_panels=False)


# ---------------------------------------------------------------- writing


def _as_points(name: str, value: Any, n: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (n, 3):
        raise ValueError(f"points {name!r} must have shape ({n}, 3) (world x, y, z per sample), got {arr.shape}")
    return arr


def write_recording(
    path: str | os.PathLike[str],
    *,
    model: mujoco.MjModel,
    recording_name: str,
    table: SignalTable,
    log: SimulationLog | None = None,
    series: Mapping[str, np.ndarray | None] | None = None,
    t: np.ndarray | None = None,
    points: Mapping[str, np.ndarray] | None = None,
    body_entities: Mapping[str, str] | None = None,
    body_patterns: tuple[tuple[str, str], ...] = (),
    camera: str = "+y",
    scene_name: str = "Scene",
    application_id: str = "flexboom",
    recording_id: str | None = None,
    blueprint: bool = True,
) -> Path:
    """Write a run to a headless Rerun recording ``path`` (``.rrd``), atomically.

    The whole run at once; :class:`RecordingWriter` is the same written
    while the run goes on (the body poses chunk by chunk), which this
    function uses with one chunk.

    Parameters
    ----------
    path
        Output file; its directory must exist.  The file is written to a
        temporary file beside it and renamed into place, so a failure leaves
        neither a partial file nor a changed old one.
    model
        The plant's MjModel (geometry, colours, body names).
    recording_name
        Shown in the viewer's recording list.
    table
        The system's signal table: entities, legends, scales, tabs.
    log
        The run.  Gives the body poses (``log.poses``; without them the
        bodies are drawn still, at keyframe ``rest``), the time ``t`` and the
        series the table plots (:meth:`SignalTable.series_from_log`).
    series
        Extra or overriding series by name (SI units, shape (n,)), merged
        over those from ``log``; a value ``None`` removes a series.  Table
        names go to their entity, pattern names to the pattern's subtree,
        anything else to ``other/<name>``.
    t
        Sample times (s), shape (n,), finite and non-decreasing.  Default:
        ``log.t``; required without a log.
    points
        Entity path → world points per sample, shape (n, 3) (e.g. the tip
        reference); rows with a non-finite value draw no point.  The label is
        the path's last part; ``ref`` points are grey.
    body_entities, body_patterns
        See :func:`body_entity_path`.
    camera : {"+y", "-z"}
        Direction the 3-D view looks along: ``+y`` for motion in the x-z
        plane, ``-z`` (from above) for motion in the x-y plane.
    scene_name
        Title of the 3-D view.
    application_id, recording_id
        Rerun store identity (default recording id: a fresh UUID).
    blueprint
        Send the default layout (:func:`build_blueprint`) with the file.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError
        On inconsistent shapes or times (checked before anything is written).
    FileNotFoundError
        If the output directory does not exist.
    RuntimeError
        If Rerun logging is disabled (``RERUN=off``), rather than write an
        empty file.  Any error from Rerun itself propagates (strict mode is
        on for the duration of the write, on this thread only).
    """
    path = Path(path)
    if not path.parent.is_dir():
        raise FileNotFoundError(f"directory {path.parent} does not exist")
    if camera not in CAMERAS:
        raise ValueError(f"camera must be one of {CAMERAS}, got {camera!r}")
    t_run = _checked_times(t, log)
    poses = None if log is None else log.poses
    if poses is not None:
        poses = np.asarray(poses, dtype=float)
        if poses.shape != (len(t_run), model.nbody, 7):
            raise ValueError(f"log.poses has shape {poses.shape}, expected ({len(t_run)}, {model.nbody}, 7)")
    # everything is checked before the file is opened
    _columns(table, log, series, len(t_run))
    _point_sets(points, len(t_run))
    writer = RecordingWriter(path, model=model, recording_name=recording_name, table=table,
                             body_entities=body_entities, body_patterns=body_patterns, camera=camera,
                             scene_name=scene_name, application_id=application_id, recording_id=recording_id,
                             blueprint=blueprint)
    try:
        if poses is not None:
            writer.poses(t_run, poses)
        return writer.finish(log=log, series=series, t=t_run, points=points)
    except BaseException:
        writer.abort()
        raise


def _checked_times(t, log) -> np.ndarray:
    if t is None:
        if log is None:
            raise ValueError("t is required when no log is given")
        t = log.t
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or len(t) == 0:
        raise ValueError(f"t must be a non-empty 1-D array, got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError("t must be finite")
    if np.any(np.diff(t) < 0.0):
        raise ValueError("t must be non-decreasing")
    return t


def _columns(table: SignalTable, log, series, n: int) -> list[tuple[str, PlotSpec, np.ndarray]]:
    """(name, plot spec, values) of every plotted series, checked (shapes, one entity each)."""
    merged: dict[str, np.ndarray] = plot_series(table, table.series_from_log(log)) if log is not None else {}
    for name, value in (series or {}).items():
        if value is None:
            merged.pop(name, None)
        else:
            merged[name] = value
    columns: list[tuple[str, PlotSpec, np.ndarray]] = []
    n_extra = 0  # palette index of the series outside the table
    for name, value in merged.items():
        arr = np.asarray(value, dtype=float)
        if arr.shape != (n,):
            raise ValueError(f"series {name!r} has shape {arr.shape}, expected ({n},) like t")
        spec = table.plot_spec(name, n_extra)
        n_extra += name not in table
        columns.append((name, spec, arr))
    paths = [spec.path for _, spec, _ in columns]
    if len(set(paths)) != len(paths):
        dup = sorted({p for p in paths if paths.count(p) > 1})
        raise ValueError(f"several series map to the same entity: {dup}")
    return columns


def _point_sets(points, n: int) -> dict[str, np.ndarray]:
    return {entity: _as_points(entity, value, n) for entity, value in (points or {}).items()}


class RecordingWriter:
    """A recording written while the run goes on: the scene first, the body poses chunk by chunk
    (:meth:`poses`, e.g. as the loop's ``pose_sink``), the series, points and blueprint at
    :meth:`finish`.

    The content is that of :func:`write_recording` on the whole run (which
    is this writer with one chunk): a body whose pose never changes gets one
    static transform; the others get every sample.  A body is "fixed so far"
    until a chunk shows it moving, and the samples before are then sent with
    its first pose, so nothing of a chunk is kept after it is sent (only the
    sample times, 8 bytes each, while a body is still fixed).

    The poses go to a side file beside ``path`` while the run goes on.  The
    blueprint needs the region the bodies swept and which series have
    values, so it is known only at the end, and it must come first in the
    file: a viewer that has already made up a layout from the data ignores
    a default blueprint that arrives after it.  :meth:`finish` therefore
    opens the recording with the blueprint (``save(default_blueprint=...)``),
    forwards the side file's chunks one by one (read lazily, so the poses
    are never all in memory) and adds the series and points.

    The files are written under temporary names beside ``path``; the
    recording is renamed in place by :meth:`finish`; :meth:`abort` (or an
    error in :meth:`finish`) removes them.  Parameters: as :func:`write_recording`, and ``chunk_rows``,
    the samples per message of the series and points sent at the end
    (each flushed to the file before the next, which keeps the memory flat).
    """

    def __init__(self, path: str | os.PathLike[str], *, model: mujoco.MjModel, recording_name: str,
                 table: SignalTable, body_entities: Mapping[str, str] | None = None,
                 body_patterns: tuple[tuple[str, str], ...] = (), camera: str = "+y", scene_name: str = "Scene",
                 application_id: str = "flexboom", recording_id: str | None = None,
                 blueprint: bool = True, chunk_rows: int = 8192) -> None:
        path = Path(path)
        if not (isinstance(chunk_rows, int) and chunk_rows >= 1):
            raise ValueError(f"chunk_rows must be a positive integer, got {chunk_rows!r}")
        self.chunk_rows = chunk_rows
        if not path.parent.is_dir():
            raise FileNotFoundError(f"directory {path.parent} does not exist")
        if camera not in CAMERAS:
            raise ValueError(f"camera must be one of {CAMERAS}, got {camera!r}")
        self.path, self.model, self.table = path, model, table
        self.camera, self.scene_name, self.blueprint = camera, scene_name, blueprint
        self._entity = [body_entity_path(model, b, body_entities=body_entities, body_patterns=body_patterns)
                        for b in range(model.nbody)]
        self._first: np.ndarray | None = None  # (nbody, 7): sample 0's poses
        self._moving = np.zeros(model.nbody, dtype=bool)
        self._times: list[np.ndarray] = []  # sample times sent so far, while a body is still fixed
        self._n_posed = 0
        self._extent = None
        # (fresh names beside the target, created by the Rerun sink with the
        # usual permissions, so the rename is atomic and keeps them)
        tag = uuid.uuid4().hex
        self._tmp = path.with_name(f".{path.name}.{tag}.tmp")
        self._side = path.with_name(f".{path.name}.{tag}.poses.tmp")
        self.application_id = application_id
        self.recording_id = recording_id or uuid.uuid4().hex
        self.recording_name = recording_name
        self._rec: rr.RecordingStream | None = None  # the recording itself, opened by finish()
        self._poses_rec: rr.RecordingStream | None = rr.RecordingStream(application_id, recording_id=self.recording_id)
        try:
            if not self._poses_rec.is_enabled():
                raise RuntimeError("Rerun logging is disabled (RERUN=off?); no recording written")
            with self._strict():
                self._poses_rec.save(self._side)
        except BaseException:
            self.abort()
            raise

    def _strict(self):
        # Strict mode for this thread only: a bad argument raises instead of
        # being logged as a warning and silently dropped.
        return catch_and_log_exceptions(context="write_recording", strict=True)

    def poses(self, t: np.ndarray, poses: np.ndarray) -> None:
        """The body poses (m, nbody, 7) at the times ``t`` (m,) following those already sent."""
        t = np.asarray(t, dtype=float)
        poses = np.asarray(poses, dtype=float)
        if poses.shape != (len(t), self.model.nbody, 7):
            raise ValueError(f"poses have shape {poses.shape}, expected ({len(t)}, {self.model.nbody}, 7)")
        if len(t) == 0:
            return
        if self._first is None:
            self._first = poses[0].copy()
        with self._strict():
            index = rr.TimeColumn(TIMELINE, duration=t)
            for b in range(1, self.model.nbody):
                body_poses = poses[:, b, :]
                if not self._moving[b]:
                    if np.all(body_poses == self._first[b]):
                        continue  # still fixed: sent at the end, static, or with the samples before a move
                    self._moving[b] = True
                    if self._n_posed:
                        before = np.concatenate(self._times)
                        self._send_transforms(b, rr.TimeColumn(TIMELINE, duration=before),
                                              np.broadcast_to(self._first[b], (len(before), 7)))
                self._send_transforms(b, index, body_poses)
            _flush(self._poses_rec, self._side)  # the chunk goes to the file now, not into Rerun's buffers
        self._extent = _merge_extent(self._extent, _extent(poses))
        self._n_posed += len(t)
        if self._moving[1:].all():
            self._times = []
        else:
            self._times.append(t.copy())

    def _send_transforms(self, body: int, index, body_poses: np.ndarray) -> None:
        self._poses_rec.send_columns(
            self._entity[body],
            indexes=[index],
            columns=rr.Transform3D.columns(translation=body_poses[:, :3],
                                           quaternion=_wxyz_to_xyzw(body_poses[:, 3:])),
        )

    def finish(self, *, log: SimulationLog | None = None, series: Mapping[str, np.ndarray | None] | None = None,
               t: np.ndarray | None = None, points: Mapping[str, np.ndarray] | None = None) -> Path:
        """The series (from ``log`` and ``series``, as :func:`write_recording`), the points and the
        blueprint; then the file is put in place.  Returns the path."""
        try:
            t = _checked_times(t, log)
            n = len(t)
            if self._n_posed not in (0, n):
                raise ValueError(f"{self._n_posed} pose samples were written for {n} sample times")
            columns = _columns(self.table, log, series, n)
            point_sets = _point_sets(points, n)
            model = self.model
            if self._first is None:  # no poses: the bodies drawn still, at keyframe ``rest``
                rest = _rest_poses(model)
                statics, extent = range(1, model.nbody), _extent(rest[None])
            else:
                rest = self._first
                statics, extent = np.flatnonzero(~self._moving[1:]) + 1, self._extent
            bp = None
            if self.blueprint:
                bp_paths = {spec.path for _, spec, arr in columns if np.isfinite(arr).any()}
                if extent is None:  # no finite position: the origin, as _eye does
                    extent = (np.zeros(3), np.zeros(3))
                bp = build_blueprint(bp_paths, table=self.table, camera=self.camera,
                                     scene_name=self.scene_name, extent=extent)
            side, self._poses_rec = self._poses_rec, None
            if not _close(side, self._side, FLUSH_TIMEOUT_S):
                raise RecordingFailed(self._side, "the Rerun file writer did not finish"
                                      f"{_disk_note(self._side.parent)}")
            rec = self._rec = rr.RecordingStream(self.application_id, recording_id=self.recording_id)
            with self._strict():
                rec.save(self._tmp, default_blueprint=bp)
                rec.send_recording_name(self.recording_name)
                _log_static_scene(rec, model, self._entity)
                if self._n_posed:
                    # One chunk at a time, each flushed to the file (given the whole stream, Rerun
                    # holds every chunk before writing); the side file's own recording properties
                    # (its start time) are not the run's.
                    for ch in RrdReader(self._side).stream():
                        if not ch.entity_path.startswith("/__properties"):
                            rec.send_chunks(ch)
                            _flush(rec, self._tmp)
                for b in statics:
                    pose = rest[b]
                    rec.log(self._entity[b], rr.Transform3D(translation=pose[:3],
                                                            quaternion=_wxyz_to_xyzw(pose[3:])), static=True)
                # In chunks of rows, each column flushed to the file before the next: sent whole
                # and unflushed, Rerun's buffers (and the allocator behind them) grew the peak
                # RSS by about the series' size again, ~0.4 MB per simulated second.
                step = self.chunk_rows
                for k, (entity, xyz) in enumerate(point_sets.items()):
                    label = entity.rsplit("/", 1)[-1]
                    color = GREY if label == "ref" else PALETTE[k % len(PALETTE)]
                    _log_points(rec, entity, xyz, t, color, label, chunk_rows=step)
                    _flush(rec, self._tmp)
                for _, spec, arr in columns:
                    finite = np.isfinite(arr)
                    if not finite.any():
                        continue
                    rec.log(spec.path, rr.SeriesLines(names=spec.label, colors=[spec.color]), static=True)
                    for start in range(0, n, step):
                        part = slice(start, start + step)
                        ok = finite[part]
                        if not ok.any():
                            continue
                        times = t[part] if ok.all() else t[part][ok]
                        scalars = rr.Scalars.columns(scalars=arr[part][ok] * spec.scale)
                        rec.send_columns(spec.path, indexes=[rr.TimeColumn(TIMELINE, duration=times)],
                                         columns=scalars)
                    _flush(rec, self._tmp)
            _flush(rec, self._tmp)
            self._rec = None
            if not _close(rec, self._tmp, FLUSH_TIMEOUT_S):
                raise RecordingFailed(self._tmp, "the Rerun file writer did not finish"
                                      f"{_disk_note(self._tmp.parent)}")
            os.replace(self._tmp, self.path)
            self._side.unlink(missing_ok=True)
        except BaseException:
            self.abort()
            raise
        return self.path

    def abort(self) -> None:
        """Close the streams and remove the temporary files (nothing is put in place)."""
        try:
            for name in ("_poses_rec", "_rec"):
                stream = getattr(self, name, None)
                setattr(self, name, None)
                if stream is not None:
                    _close(stream, self._tmp, 2.0)  # bounded: a failed writer may never drain
        finally:
            self._tmp.unlink(missing_ok=True)
            self._side.unlink(missing_ok=True)


def _log_static_scene(rec: rr.RecordingStream, model: mujoco.MjModel, entity_of: list[str]) -> None:
    """The world's view coordinates and every drawn geom, static, in its body's frame."""
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    used: set[str] = set()
    for g in range(model.ngeom):
        archetype = _geom_archetype(model, g)
        if archetype is None:
            continue
        body = int(model.geom_bodyid[g])
        entity = f"{entity_of[body]}/{_geom_child_name(model, g)}"
        if entity in used:
            entity = f"{entity}_{g}"
        used.add(entity)
        rec.log(entity, archetype, static=True)


def _log_points(
    rec: rr.RecordingStream, entity: str, xyz: np.ndarray, t: np.ndarray, color: tuple[int, int, int], label: str,
    *, chunk_rows: int | None = None,
) -> None:
    finite = np.all(np.isfinite(xyz), axis=1)
    if not finite.any():
        return
    rec.log(
        entity,
        rr.Points3D.from_fields(colors=[color], radii=[_POINT_RADIUS_M], labels=[label], show_labels=False),
        static=True,
    )
    # One point per finite row, an empty batch (no point) for the others.
    step = len(t) if chunk_rows is None else chunk_rows
    for start in range(0, len(t), step):
        part = slice(start, start + step)
        ok = finite[part]
        rec.send_columns(
            entity,
            indexes=[rr.TimeColumn(TIMELINE, duration=t[part])],
            columns=rr.Points3D.columns(positions=xyz[part][ok]).partition(ok.astype(np.int64)),
        )
