"""What the controller may read: six encoders, the drives' velocity estimate and the wrist F/T sensor.

* **Encoders**: 4096 counts per motor revolution (OCL ``KUKA361_ENC_RES``), so one
  count is 2π / (4096 |N_k|) of the link angle (1.6e-5 rad on axis 1); the
  reading is the true angle rounded to whole counts.
* **Velocity estimate**: OCL's tachometers are disabled (``KUKA361_TACHOSCALE`` 0),
  so the drive differences its encoder: the backward difference of the
  quantised angle over the control period, through a first-order low-pass
  (cut-off :attr:`SensorParams.velocity_filter_hz`, discretised exactly:
  v ← v + (1 − e^{−2π f_c T}) (Δq/T − v)).  The first sample reads 0 (at rest).
* **Wrist sensor** (SCHUNK F450/T45 at C): MuJoCo's ``wrist_force`` /
  ``wrist_torque`` on the site ``wrist_c``, plus white noise
  (:attr:`SensorParams.force_noise_n`, ``torque_noise_n_m``), rounded to the
  resolution and clipped to the 450 N / 45 N m range.  Values are those of the
  last physics step (≤ 0.5 ms old).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from systems.kuka.plant import JOINTS


class Measurement(NamedTuple):
    """One sample of the sensors (SI).

    Attributes
    ----------
    t_s : float
    q_rad : numpy.ndarray, shape (6,)
        Encoder-quantised joint angles (rad).
    qd_rad_s : numpy.ndarray, shape (6,)
        The drives' velocity estimate (rad/s): filtered difference of the
        quantised angles (module docstring).
    wrench_c : numpy.ndarray, shape (6,)
        (F_x, F_y, F_z N, M_x, M_y, M_z N m) at C in the end-effector frame:
        the wrench the ARM EXERTS ON THE END-EFFECTOR (MuJoCo's ``force`` /
        ``torque`` sensor convention), noise and quantisation added.  At rest
        without contact its force is minus the end-effector's weight vector:
        ``R_EEᵀ (0, 0, +m_ee g)`` (the arm holds it up), and its moment
        ``c_ee × R_EEᵀ (0, 0, m_ee g)``; pressing the plate with f_z adds
        ``R_EEᵀ (0, 0, −f_z)`` on a level plate (the arm pushes down through C).
    """

    t_s: float
    q_rad: np.ndarray
    qd_rad_s: np.ndarray
    wrench_c: np.ndarray

    def __eq__(self, other) -> bool:
        """Field by field, arrays by value (a tuple's ``==`` would ask an array for one truth value)."""
        if not isinstance(other, tuple) or len(other) != len(self):
            return NotImplemented
        return all(np.array_equal(a, b) for a, b in zip(self, other))

    def __ne__(self, other) -> bool:
        eq = self.__eq__(other)
        return eq if eq is NotImplemented else not eq

    __hash__ = None  # arrays are not hashable


class KukaSensors:
    """The sensors of a :class:`systems.kuka.plant.KukaPlant`.

    Parameters
    ----------
    plant : KukaPlant
    rng : numpy.random.Generator
        Seeded noise source.
    ideal : bool, optional
        No quantisation, no noise, the true velocity (for checks and linearisation).
    """

    def __init__(self, plant, rng: np.random.Generator, *, ideal: bool = False) -> None:
        p = plant.params
        s = p.sensors
        model = plant.model
        self.rng = rng
        self.ideal = ideal
        self.period_s = p.control_period_s
        self.quantum_rad = np.array([d.quantum_rad for d in p.drives])
        self.alpha = 1.0 - math.exp(-2.0 * math.pi * s.velocity_filter_hz * self.period_s)
        self.noise = np.array((s.force_noise_n,) * 3 + (s.torque_noise_n_m,) * 3)
        self.resolution = np.array((s.force_resolution_n,) * 3 + (s.torque_resolution_n_m,) * 3)
        self.range = np.array((s.force_range_n,) * 3 + (s.torque_range_n_m,) * 3)
        self._qadr = np.array([int(model.joint(j).qposadr[0]) for j in JOINTS])
        self._dadr = np.array([int(model.joint(j).dofadr[0]) for j in JOINTS])
        self._force = int(model.sensor_adr[model.sensor("wrist_force").id])
        self._torque = int(model.sensor_adr[model.sensor("wrist_torque").id])
        self._q_prev: np.ndarray | None = None
        self._v = np.zeros(6)

    def sample(self, t_s: float, data) -> Measurement:
        """The reading at ``t_s``."""
        q_true = data.qpos[self._qadr]
        raw = np.concatenate((data.sensordata[self._force:self._force + 3],
                              data.sensordata[self._torque:self._torque + 3]))
        if self.ideal:
            return Measurement(float(t_s), q_true.copy(), data.qvel[self._dadr].copy(), raw.copy())
        q = self.quantum_rad * np.round(q_true / self.quantum_rad)
        if self._q_prev is not None:
            self._v += self.alpha * ((q - self._q_prev) / self.period_s - self._v)
        self._q_prev = q.copy()  # the record's arrays are the controller's: no state shared with them
        w = raw + self.noise * self.rng.standard_normal(6)
        w = np.clip(self.resolution * np.round(w / self.resolution), -self.range, self.range)
        return Measurement(float(t_s), q, self._v.copy(), w)
