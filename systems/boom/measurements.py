"""What the boom's controllers may read: the simulated dSPACE inputs, nothing else.

(The controller protocol the loop drives is :class:`scenarios.protocols.Controller`;
this module only defines the boom's measurement record.)

The simulation loop builds one :class:`Measurements` per control sample
(2 ms) from the *simulated sensors* (quantised encoder, noisy IMUs, pressure
transducers).  MuJoCo's true state never reaches a controller: ground truth is
logged separately.  Units are SI.

Sign conventions (thesis planar frame: x along the boom, y up, z out of the
plane, angles counter-clockwise = lifting):

* ``theta_rad`` - boom angle from the horizontal, eq. 5.32 (encoder, Sec. 6.1).
* ``gyro_rad_s[k]`` - absolute in-plane angular rate of IMU k+1 (rad/s),
  positive when that section of the boom turns upward.
* ``accel_m_s2[k]`` - specific force (acceleration minus gravity, what a MEMS
  accelerometer reads) of IMU k+1 in its own frame, as (along the beam axis,
  transverse in the plane) (m/s²).  At rest on a horizontal boom it reads
  (0, +9.81).
* ``p_a_pa``, ``p_b_pa``, ``p_s_pa`` - transducer readings of the chamber
  and supply pressures (Pa, absolute or gauge as the hydraulics defines).
* ``u_applied_v`` - the valve voltage the controller commanded last (V).
"""

from __future__ import annotations

from typing import NamedTuple


class Measurements(NamedTuple):
    """One sample of the controller's inputs (see module docstring).

    An immutable record (a NamedTuple: built once per 2 ms sample in the hot
    loop, ~5× cheaper to construct than a frozen dataclass).
    """

    t_s: float
    theta_rad: float
    gyro_rad_s: tuple[float, ...]
    accel_m_s2: tuple[tuple[float, float], ...]
    p_a_pa: float
    p_b_pa: float
    p_s_pa: float
    u_applied_v: float = 0.0
