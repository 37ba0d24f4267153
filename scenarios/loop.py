"""The simulation loop: a plant, its sensors and a controller, nothing else.

Structure (after dm_control's ``rl/control.py``): per control period,
``before_step`` (sample the sensors, run the controller, log) then ``n``
physics sub-steps, where ``n = control period / physics time step`` must be
a whole number (refused otherwise).  The control period is the controller's
``sample_time_s``.

The loop knows only the protocols of :mod:`scenarios.protocols`: what a
sub-step does (hydraulics, DC motors, ...) is the plant's business, what the
controller may see is the sensors' business.  Ground truth
(:meth:`~scenarios.protocols.Plant.truth`) is logged at every control sample
for the CSV and the recording; it never reaches the controller.

Memory: every logged value goes into arrays preallocated for the whole run
(``np.empty``: pages become resident only as samples are written), never into
per-sample Python objects, so a run costs about 8 bytes per logged value per
control sample (the boom at N = 9: ~0.9 kB per sample, ~0.45 MB per simulated
second).  The measurements are kept as float rows (:class:`PackedRecords`).
Body poses, which only the recording needs, go to a ``pose_sink`` chunk by
chunk instead of being kept (``log_poses=True`` still keeps them all).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from scenarios.protocols import Controller, Plant, Sensors


@dataclass(frozen=True, eq=False)
class SimulationLog:
    """Arrays logged by :meth:`Simulation.run` (SI units).

    Attributes
    ----------
    t : ndarray, shape (n,)
        Sample times (s).
    truth : ndarray, shape (n, len(truth_names))
        Ground truth per control sample.
    truth_names : tuple of str
    commands : ndarray, shape (n, len(command_names))
        The command vector the controller returned at each sample.
    command_names : tuple of str
    measurements : sequence
        What the controller saw, per sample (a :class:`PackedRecords` of
        float rows rebuilt on access, or a list where the records are not
        tuples of floats).
    controller : dict of str -> ndarray, shape (n,)
        The controller's ``record`` per sample (columns of one (n, keys)
        table: views, not copies).
    poses : ndarray, shape (n, nbody, 7) or None
        Body positions (m) and quaternions (w, x, y, z) per sample.
    control_period_s, timestep_s : float
    """

    t: np.ndarray
    truth: np.ndarray
    truth_names: tuple[str, ...]
    commands: np.ndarray
    command_names: tuple[str, ...]
    measurements: Sequence
    controller: dict
    poses: np.ndarray | None
    control_period_s: float
    timestep_s: float

    def column(self, name: str) -> np.ndarray:
        """A time, truth or command column by name."""
        if name == "t":
            return self.t
        if name in self.truth_names:
            return self.truth[:, self.truth_names.index(name)]
        if name in self.command_names:
            return self.commands[:, self.command_names.index(name)]
        raise KeyError(f"no logged column {name!r}")

    def truth_dict(self) -> dict[str, np.ndarray]:
        return {name: self.truth[:, j] for j, name in enumerate(self.truth_names)}

    def command_dict(self) -> dict[str, np.ndarray]:
        return {name: self.commands[:, j] for j, name in enumerate(self.command_names)}


#: Control samples per chunk handed to a ``pose_sink`` (8192 samples of the boom's 16 bodies: 7 MB).
#: Larger chunks cost a constant buffer; smaller ones cost memory per chunk in the recording
#: writer (the peak RSS of a run at N = 9 grew by 0.55 MB per simulated second with 1024-sample
#: chunks, 0.51 with 2048, 0.44 with 8192, against 0.46 without a recording).
CHUNK_SAMPLES = 8192


def _float_structure(value) -> object | None:
    """The shape of a record made of floats and (named) tuples of them, or None if it is not one.

    A float leaf is ``None``; a tuple is ``(type, (child, ...))``.
    """
    if type(value) is float:
        return None
    if isinstance(value, tuple):
        children = []
        for item in value:
            child = _float_structure(item)
            if child is _NOT_FLOATS:
                return _NOT_FLOATS
            children.append(child)
        return (type(value), tuple(children))
    return _NOT_FLOATS


_NOT_FLOATS = object()


def _flattener(structure) -> Callable[[tuple], tuple]:
    """A function ``record -> tuple of floats`` for records of ``structure`` (leaves in order).

    Built once per run as one expression of indices (e.g. ``(m[0], *m[2], *m[3][0])``),
    because a generic recursive walk would cost several µs per sample in the loop.
    """
    parts: list[str] = []

    def walk(node, expr: str) -> None:
        _, children = node
        for i, child in enumerate(children):
            if child is None:
                parts.append(f"{expr}[{i}]")
            elif all(c is None for c in child[1]):
                parts.append(f"*{expr}[{i}]")
            else:
                walk(child, f"{expr}[{i}]")

    walk(structure, "m")
    return eval(f"lambda m: ({', '.join(parts)},)", {})  # noqa: S307 - only indices, generated here


def _count_leaves(structure) -> int:
    return 1 if structure is None else sum(_count_leaves(c) for c in structure[1])


def _rebuild(structure, values: list, start: int = 0):
    """The record of ``structure`` from ``values[start:]``; returns (record, next index)."""
    cls, children = structure
    items = []
    i = start
    for child in children:
        if child is None:
            items.append(values[i])
            i += 1
        else:
            item, i = _rebuild(child, values, i)
            items.append(item)
    record = cls._make(items) if hasattr(cls, "_make") else cls(items)
    return record, i


class PackedRecords(Sequence):
    """Records of one structure (a NamedTuple of floats and tuples of floats) stored as float rows.

    Indexing rebuilds a record equal to the one stored (same type, same
    float values bit for bit); slicing gives a list of records.

    Parameters
    ----------
    structure
        From :func:`_float_structure` of the first record.
    rows : ndarray, shape (n, leaves)
        The leaves of each record in order (a view: the builder's table).
    """

    def __init__(self, structure, rows: np.ndarray) -> None:
        self._structure = structure
        self._rows = rows

    def __len__(self) -> int:
        return len(self._rows)

    def __getitem__(self, index):
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self)))]
        return _rebuild(self._structure, self._rows[index].tolist())[0]

    def __iter__(self):
        structure = self._structure
        for row in self._rows:
            yield _rebuild(structure, row.tolist())[0]

    def __repr__(self) -> str:
        return f"PackedRecords({len(self)} records)"


class _LogBuilder:
    """The arrays of one run, preallocated for ``n`` samples; :meth:`log` gives the first ``k`` as a log."""

    def __init__(self, n: int, truth_names: tuple, command_names: tuple, nbody: int, *, keep_poses: bool,
                 control_period_s: float, timestep_s: float) -> None:
        self.n = n
        self.truth_names, self.command_names = truth_names, command_names
        self.t = np.empty(n)
        self.truth = np.empty((n, len(truth_names)))
        self.commands = np.empty((n, len(command_names)))
        self.poses = np.empty((n, nbody, 7)) if keep_poses else None
        self.control_period_s, self.timestep_s = control_period_s, timestep_s
        self.rec_keys: tuple = ()
        self.records = np.empty((n, 0))
        self.meas_structure = None
        self.meas_rows: np.ndarray | None = None
        self.meas_list: list | None = None
        self.flatten: Callable | None = None

    def start_records(self, record: dict) -> None:
        """Size the controller's table from its first ``record`` (the keys keep their order)."""
        self.rec_keys = tuple(record)
        self.records = np.empty((self.n, len(self.rec_keys)))

    def start_measurements(self, meas) -> None:
        """Pack the measurements as float rows if they are records of floats, else keep a list."""
        structure = _float_structure(meas)
        if structure is _NOT_FLOATS or structure is None or not structure[1]:
            self.meas_list = []
            return
        self.meas_structure = structure
        self.meas_rows = np.empty((self.n, _count_leaves(structure)))
        self.flatten = _flattener(structure)

    def unpack_measurements(self, k: int) -> None:
        """From sample ``k`` on, keep the measurements as objects (a record of another shape came)."""
        packed = PackedRecords(self.meas_structure, self.meas_rows[:k])
        self.meas_list = list(packed)
        self.meas_rows = self.flatten = None

    def measurements(self, k: int) -> Sequence:
        if self.meas_list is None and self.meas_rows is None:  # no sample yet
            return []
        if self.meas_list is not None:
            return self.meas_list[:k] if k < len(self.meas_list) else self.meas_list
        return PackedRecords(self.meas_structure, self.meas_rows[:k])

    def log(self, k: int | None = None, *, copy: bool = False) -> SimulationLog:
        """The first ``k`` samples (all by default); ``copy`` for arrays of their own (an interrupted run)."""
        k = self.n if k is None else k

        def part(a):
            return None if a is None else (a[:k].copy() if copy else a[:k])

        records = part(self.records)
        return SimulationLog(
            t=part(self.t),
            truth=part(self.truth),
            truth_names=self.truth_names,
            commands=part(self.commands),
            command_names=self.command_names,
            measurements=self.measurements(k),
            controller={name: records[:, j] for j, name in enumerate(self.rec_keys)},
            poses=part(self.poses),
            control_period_s=self.control_period_s,
            timestep_s=self.timestep_s,
        )


def substeps(control_period_s: float, timestep_s: float) -> int:
    """Physics steps per control period; refuses a period that is not a whole number of steps."""
    ratio = control_period_s / timestep_s
    n_sub = int(round(ratio))
    if n_sub < 1 or abs(ratio - n_sub) > 1e-9 * max(1.0, ratio):
        raise ValueError(
            f"control period {control_period_s} s is not a whole number of physics steps "
            f"(timestep {timestep_s} s gives {ratio:.6g})"
        )
    return n_sub


class Simulation:
    """Plant + sensors + controller.

    Parameters
    ----------
    plant : scenarios.protocols.Plant
        State already set (the loop calls ``plant.start()``).
    sensors : scenarios.protocols.Sensors
    controller : scenarios.protocols.Controller
        Its ``sample_time_s`` is the control period; it must be a whole
        number of the plant's physics steps.
    """

    def __init__(self, plant: Plant, sensors: Sensors, controller: Controller) -> None:
        self.plant = plant
        self.sensors = sensors
        self.controller = controller
        self.control_period_s = float(controller.sample_time_s)
        self.n_substeps = substeps(self.control_period_s, plant.model.opt.timestep)

    def run(
        self,
        duration_s: float,
        *,
        log_poses: bool = False,
        pose_sink: Callable[[np.ndarray, np.ndarray], None] | None = None,
        chunk_samples: int = CHUNK_SAMPLES,
        progress: Callable[[float], None] | None = None,
        profile: dict | None = None,
    ) -> SimulationLog:
        """Simulate ``duration_s`` seconds (rounded to whole control periods).

        ``log_poses`` keeps every body pose in ``log.poses``; ``pose_sink``,
        if given, is called instead with each chunk of at most
        ``chunk_samples`` samples as ``pose_sink(t, poses)`` (shapes (m,)
        and (m, nbody, 7); the arrays are reused for the next chunk, so the
        sink must copy what it keeps), and the poses are not kept.

        ``profile``, if given, receives the wall time (s) spent in
        ``sensors``, ``controller``, ``plant`` (the sub-steps),
        ``logging`` and ``pose_sink`` (not part of ``logging``), plus whatever the plant
        itself reports through an optional ``profile()`` method (e.g. its
        actuator vs physics split).
        """
        if not (math.isfinite(duration_s) and duration_s > 0.0):
            raise ValueError(f"duration_s must be > 0, got {duration_s!r}")
        if log_poses and pose_sink is not None:
            raise ValueError("log_poses and pose_sink are exclusive: poses are either kept or streamed")
        if not (isinstance(chunk_samples, int) and chunk_samples >= 1):
            raise ValueError(f"chunk_samples must be a positive integer, got {chunk_samples!r}")
        plant, sensors, controller = self.plant, self.sensors, self.controller
        model, data = plant.model, plant.data
        n_samples = int(round(duration_s / self.control_period_s)) + 1
        truth_names = tuple(plant.truth_names)
        command_names = tuple(plant.command_names)
        n_cmd = len(command_names)
        builder = _LogBuilder(n_samples, truth_names, command_names, model.nbody, keep_poses=log_poses,
                              control_period_s=self.control_period_s, timestep_s=float(model.opt.timestep))
        t_log, truth, commands, poses = builder.t, builder.truth, builder.commands, builder.poses
        chunk = min(chunk_samples, n_samples) if pose_sink is not None else 0
        pose_buf = np.empty((chunk, model.nbody, 7)) if pose_sink is not None else None
        chunk_start = 0
        rec_keys: tuple = ()
        records = meas_rows = flatten = meas_list = row = None

        n_sub = self.n_substeps
        plant_step, plant_truth, sample = plant.step, plant.truth, sensors.sample
        advance = getattr(plant, "advance", None)  # Plant.advance(command, n): the sub-steps at once (optional)
        prof = profile is not None
        clock = time.perf_counter
        acc = {"sensors": 0.0, "controller": 0.0, "plant": 0.0, "logging": 0.0, "pose_sink": 0.0}

        plant.start()
        t0 = float(data.time)
        meas = sample(t0, data)
        controller.reset(meas)
        report_every = max(1, n_samples // 200)
        isfinite = math.isfinite
        for k in range(n_samples):
            t = t0 + k * self.control_period_s
            if prof:
                c0 = clock()
            if k > 0:
                meas = sample(t, data)
            if prof:
                c1 = clock()
            command = controller.step(t, meas)
            if prof:
                c2 = clock()
                acc["sensors"] += c1 - c0
                acc["controller"] += c2 - c1
            if len(command) != n_cmd or not (isfinite(command[0]) if n_cmd == 1
                                             else all(isfinite(c) for c in command)):
                raise FloatingPointError(
                    f"controller returned {command!r} at t={t:.4f} s; expected {n_cmd} finite values {command_names}"
                )
            if k == 0:
                rec = controller.record
                builder.start_records(rec)
                builder.start_measurements(meas)
                rec_keys, records = builder.rec_keys, builder.records
                meas_rows, flatten, meas_list = builder.meas_rows, builder.flatten, builder.meas_list
                row = getattr(controller, "record_array", None)
                if row is not None and tuple(getattr(controller, "record_keys", ())) != rec_keys:
                    row = None  # the vector does not hold the record's keys in order: log by name
            if meas_rows is not None:
                # The record's leaves as one float row; a record of another shape (a different
                # length fails the assignment, a different structure the periodic check) is kept
                # as an object from here on.
                try:
                    if k % 1000 == 0 and _float_structure(meas) != builder.meas_structure:
                        raise ValueError("measurement structure changed")
                    meas_rows[k] = flatten(meas)
                except (ValueError, TypeError, IndexError):
                    builder.unpack_measurements(k)
                    meas_rows, meas_list = None, builder.meas_list
            if meas_list is not None:
                meas_list.append(meas)
            # One row per sample (the record's keys keep their order); a record with other keys
            # is looked up by name.
            if row is not None:  # Controller.record_array (the protocol's fast path)
                records[k] = row
            else:
                if k > 0:
                    rec = controller.record
                values = tuple(rec.values())
                if len(values) != len(rec_keys) or (k % 1000 == 0 and tuple(rec) != rec_keys):
                    values = tuple(rec.get(name, math.nan) for name in rec_keys)
                records[k] = values
            t_log[k] = t
            truth[k] = plant_truth()
            commands[k] = command
            if poses is not None:
                poses[k, :, :3] = data.xpos
                poses[k, :, 3:] = data.xquat
            elif pose_buf is not None:
                j = k - chunk_start
                pose_buf[j, :, :3] = data.xpos
                pose_buf[j, :, 3:] = data.xquat
                if j == chunk - 1 or k == n_samples - 1:
                    if prof:
                        s0 = clock()
                    pose_sink(t_log[chunk_start:k + 1], pose_buf[:j + 1])
                    if prof:
                        acc["pose_sink"] += clock() - s0
                    chunk_start = k + 1
            if prof:
                c3 = clock()
                acc["logging"] += c3 - c2
            if k == n_samples - 1:
                break
            if advance is not None:
                advance(command, n_sub)
            else:
                for _ in range(n_sub):
                    plant_step(command)
            if prof:
                acc["plant"] += clock() - c3
            plant.check(t)
            if progress is not None and k % report_every == 0:
                progress((k + 1) / n_samples)
        if progress is not None:
            progress(1.0)
        if prof:
            acc["logging"] -= acc["pose_sink"]  # timed inside the logging interval; reported on its own
            profile.update(acc)
            extra = getattr(plant, "profile", None)
            if callable(extra):
                profile.update(extra())
        return builder.log()
