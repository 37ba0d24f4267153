"""Constants defined once for the whole project (SI units).

Gravity, the controller sample time and the boom encoder's resolution used to
be typed in several modules; every module now reads them from here.
"""

from __future__ import annotations

import math

#: Standard gravity used by every model, plant and controller (m/s²).  The
#: thesis uses 9.81 (eq. 3.12); sensor data sheets quote 1 g = 9.80665 m/s²,
#: which stays local to the accelerometer noise conversion.
GRAVITY_M_S2: float = 9.81

#: Control sample time of the boom's dSPACE system (s), thesis Sec. 6.1 (500 Hz).
SAMPLE_TIME_S: float = 0.002

#: Boom encoder resolution (rad): 10 000 pulses per 90° with 4× edge
#: evaluation, 360° / (4 · 10 000) = 0.009° (thesis eq. 6.1).
ENCODER_RESOLUTION_RAD: float = math.radians(360.0 / (4 * 10_000))
