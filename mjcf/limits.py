"""Model-size constants of the MJCF builders, importable without MuJoCo.

The run options of every system (``systems/*/options.py``) validate against
these; the registry imports those options to list the scenarios, and
``python -m scenarios list`` must not pay for importing MuJoCo, the FE code
or SciPy.  The builders (:mod:`mjcf.model`, :mod:`mjcf.cart_arm`,
:mod:`mjcf.crane`) re-export them under their own names.
"""

#: The boom (:mod:`mjcf.model`): rigid segments of the flexible span and the physics step (s).
BOOM_DEFAULT_SEGMENTS = 9
BOOM_DEFAULT_TIMESTEP_S = 0.0005
BOOM_MIN_SEGMENTS = 2
BOOM_MAX_SEGMENTS = 48

#: The cart-arm (:mod:`mjcf.cart_arm`).
CART_ARM_DEFAULT_SEGMENTS = 10
CART_ARM_DEFAULT_TIMESTEP_S = 0.0005
CART_ARM_MIN_SEGMENTS = 4
CART_ARM_MAX_SEGMENTS = 40

#: The crane (:mod:`mjcf.crane`).
CRANE_DEFAULT_TIMESTEP_S = 0.0005
