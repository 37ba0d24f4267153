"""The boom's constants (SI units), importable without MuJoCo.

The controller sample time, the encoder's resolution and the model-size
limits of the MJCF builder (:mod:`systems.boom.model`), which the run options
validate against (``python -m scenarios list`` must not import MuJoCo).
Gravity is :data:`fem.constants.GRAVITY_M_S2`.
"""

from __future__ import annotations

import math


#: Control sample time of the boom's dSPACE system (s), thesis Sec. 6.1 (500 Hz).
SAMPLE_TIME_S: float = 0.002

#: Boom encoder resolution (rad): 10 000 pulses per 90° with 4× edge
#: evaluation, 360° / (4 · 10 000) = 0.009° (thesis eq. 6.1).
ENCODER_RESOLUTION_RAD: float = math.radians(360.0 / (4 * 10_000))

#: Rigid segments of the flexible span, and the physics step (s) of :mod:`systems.boom.model`.
BOOM_DEFAULT_SEGMENTS = 9
BOOM_DEFAULT_TIMESTEP_S = 0.0005
BOOM_MIN_SEGMENTS = 2
BOOM_MAX_SEGMENTS = 48
