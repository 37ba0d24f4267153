"""The three protocols the simulation loop knows, and nothing else.

A *system* (``systems/<name>/``) provides a plant, its sensors and its
controllers; :class:`scenarios.loop.Simulation` drives them in dm_control's
``before_step -> n physics sub-steps`` shape without knowing any system's
names:

per control period (``controller.sample_time_s``)::

    meas = sensors.sample(t, plant.data)     # what the controller may see
    command = controller.step(t, meas)       # tuple of floats, one per actuator
    row = plant.truth()                      # ground truth (never to the controller)
    for _ in range(n_substeps):              # control period / physics step
        plant.step(command)                  # actuator dynamics + one MuJoCo step

Units are SI everywhere; each system's signal table
(:mod:`scenarios.signals`) names and documents the values.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Plant(Protocol):
    """A MuJoCo model and data plus the actuator dynamics of every sub-step.

    Attributes
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
        The physics.  ``data`` holds the current state.
    command_names : tuple of str
        One name per entry of the command vector (e.g. ``("u",)`` valve
        voltage in V, or ``("v0", "v1")`` motor voltages in V).
    truth_names : tuple of str
        Names of :meth:`truth`'s values, in order (signals of the system's
        table with ``source="truth"``).

    Optional: ``advance(command, n)``, the same as ``n`` calls of
    :meth:`step` (e.g. all the sub-steps of a control period in one
    compiled kernel); the loop calls it instead when a plant has it.
    """

    model: Any
    data: Any
    command_names: tuple[str, ...]
    truth_names: tuple[str, ...]

    def start(self) -> None:
        """Compute the position/velocity stage of the initial state (``mj_step1``)."""

    def step(self, command: Sequence[float]) -> None:
        """Advance one physics step with ``command`` held (actuators, then MuJoCo)."""

    def truth(self) -> tuple[float, ...]:
        """Ground truth at the current state, one float per ``truth_names`` entry."""

    def check(self, t_s: float) -> None:
        """Raise ``FloatingPointError`` naming ``t_s`` if the state is not finite."""


@runtime_checkable
class Sensors(Protocol):
    """Simulated sensors: quantisation, noise and bias with a seeded generator."""

    def sample(self, t_s: float, data: Any) -> Any:
        """The measurement record at time ``t_s`` (after the position stage)."""


@runtime_checkable
class Controller(Protocol):
    """What the loop drives.

    ``reset`` is called once with the first measurement; ``step`` once per
    control period and returns the command vector (a tuple of floats, one
    per plant actuator, already saturated to the actuators' ranges);
    ``record`` holds the internal signals of the last step by name, in SI
    units (logging only).

    Optional fast path: a controller whose ``record_array`` is a float
    vector (not None) holding the same values in the order of its
    ``record_keys`` (e.g. a compiled step writing its record in place) is
    logged by copying that vector; ``record`` is then read only at the
    first sample, for the keys.
    """

    sample_time_s: float

    def reset(self, meas: Any) -> None: ...

    def step(self, t_s: float, meas: Any) -> tuple[float, ...]: ...

    @property
    def record(self) -> dict[str, float]: ...


def as_command(values: Sequence[float] | np.ndarray) -> tuple[float, ...]:
    """A command vector as a tuple of Python floats (the loop's fast path)."""
    return tuple(float(v) for v in values)
