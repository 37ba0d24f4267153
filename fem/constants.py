"""Physical constants shared by every model, plant and controller (SI units)."""

from __future__ import annotations

#: Standard gravity used by every model, plant and controller (m/s²).  The
#: thesis uses 9.81 (eq. 3.12); sensor data sheets quote 1 g = 9.80665 m/s²,
#: which stays local to the accelerometer noise conversion.
GRAVITY_M_S2: float = 9.81
