"""Electric actuators, plain Python (no MuJoCo): the DC motors of seed 004.

:class:`DCMotor` is the armature-controlled DC motor with gear train of
seed 004 eq. 7, optionally through a transmission (the cart's pulley, the
forearm's wire) so that it acts on any joint coordinate.
"""

from motors.dc_motor import DCMotor, DCMotorConstants, MotorSample

__all__ = ["DCMotor", "DCMotorConstants", "MotorSample"]
