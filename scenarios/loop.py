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
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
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
    measurements : list
        What the controller saw, per sample.
    controller : dict of str -> ndarray, shape (n,)
        The controller's ``record`` per sample.
    poses : ndarray, shape (n, nbody, 7) or None
        Body positions (m) and quaternions (w, x, y, z) per sample.
    control_period_s, timestep_s : float
    """

    t: np.ndarray
    truth: np.ndarray
    truth_names: tuple[str, ...]
    commands: np.ndarray
    command_names: tuple[str, ...]
    measurements: list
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
        progress: Callable[[float], None] | None = None,
        profile: dict | None = None,
    ) -> SimulationLog:
        """Simulate ``duration_s`` seconds (rounded to whole control periods).

        ``profile``, if given, receives the wall time (s) spent in
        ``sensors``, ``controller``, ``plant`` (the sub-steps) and
        ``logging``, plus whatever the plant itself reports through an
        optional ``profile()`` method (e.g. its actuator vs physics split).
        """
        if not (math.isfinite(duration_s) and duration_s > 0.0):
            raise ValueError(f"duration_s must be > 0, got {duration_s!r}")
        plant, sensors, controller = self.plant, self.sensors, self.controller
        model, data = plant.model, plant.data
        n_samples = int(round(duration_s / self.control_period_s)) + 1
        truth_names = tuple(plant.truth_names)
        command_names = tuple(plant.command_names)
        n_cmd = len(command_names)
        t_log = np.empty(n_samples)
        truth = np.empty((n_samples, len(truth_names)))
        commands = np.empty((n_samples, n_cmd))
        poses = np.empty((n_samples, model.nbody, 7)) if log_poses else None
        meas_log = []
        rec_rows: list[tuple] = []
        rec_keys: tuple = ()

        n_sub = self.n_substeps
        plant_step, plant_truth, sample = plant.step, plant.truth, sensors.sample
        prof = profile is not None
        clock = time.perf_counter
        acc = {"sensors": 0.0, "controller": 0.0, "plant": 0.0, "logging": 0.0}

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
            if len(command) != n_cmd or not all(isfinite(c) for c in command):
                raise FloatingPointError(
                    f"controller returned {command!r} at t={t:.4f} s; expected {n_cmd} finite values {command_names}"
                )
            meas_log.append(meas)
            rec = controller.record
            if k == 0:
                rec_keys = tuple(rec)
            # One tuple per sample (the record's keys keep their order); a
            # record with other keys is looked up by name.
            values = tuple(rec.values())
            if len(values) != len(rec_keys) or (k % 1000 == 0 and tuple(rec) != rec_keys):
                values = tuple(rec.get(name, math.nan) for name in rec_keys)
            rec_rows.append(values)
            t_log[k] = t
            truth[k] = plant_truth()
            commands[k] = command
            if poses is not None:
                poses[k, :, :3] = data.xpos
                poses[k, :, 3:] = data.xquat
            if prof:
                c3 = clock()
                acc["logging"] += c3 - c2
            if k == n_samples - 1:
                break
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
            profile.update(acc)
            extra = getattr(plant, "profile", None)
            if callable(extra):
                profile.update(extra())
        table = np.asarray(rec_rows, dtype=float).reshape(len(rec_rows), len(rec_keys))
        records = {name: table[:, j].copy() for j, name in enumerate(rec_keys)}
        return SimulationLog(
            t=t_log,
            truth=truth,
            truth_names=truth_names,
            commands=commands,
            command_names=command_names,
            measurements=meas_log,
            controller=records,
            poses=poses,
            control_period_s=self.control_period_s,
            timestep_s=float(model.opt.timestep),
        )
