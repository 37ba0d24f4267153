"""What the cart-arm controllers may read: the paper's sensors (seed 004 eq. 8, 15).

The controllers' input record lives with the controllers (as the boom's
:class:`systems.boom.measurements.Measurements` lives with the VDC); the simulated
sensors (:mod:`systems.cart_arm.sensors`) and the model simulation
(:mod:`systems.cart_arm.controllers.simulation`) both build it.

Potentiometers give the cart position (through the pulley), the hub angle and
the elbow angle; tachometers their rates; two strain gauges per arm give the
surface strain ε = h ψ''(x) q at the gauge.  SI units; angles in rad,
counter-clockwise positive seen from above.  Fields of the one-arm system that
do not exist (elbow, forearm gauges) are 0.0 / empty.
"""

from __future__ import annotations

from typing import NamedTuple


class CartArmMeasurements(NamedTuple):
    """One sample of the controller's inputs.

    Attributes
    ----------
    t_s : float
        Sample time (s).
    cart_x_m, theta1_rad, theta2_rad : float
        Potentiometers: cart position y (m), hub angle θ1, elbow angle θ2
        relative to arm 1 (rad).
    cart_v_m_s, theta1_dot_rad_s, theta2_dot_rad_s : float
        Tachometers (m/s, rad/s).  θ̇2 is the rate of seed 004's θ2, to arm 1's
        undeformed axis (the forearm motor's tachometer less the arm motor's),
        not of the elbow hinge's θ2_hinge.
    strain1, strain2 : tuple of float
        Strain-gauge readings (-) of arm 1 and of the forearm, one per gauge,
        positive when the arm bends toward +θ (its curvature is positive).
    v_applied : tuple of float
        Motor voltages applied during the last period (V).
    """

    t_s: float
    cart_x_m: float
    theta1_rad: float
    theta2_rad: float
    cart_v_m_s: float
    theta1_dot_rad_s: float
    theta2_dot_rad_s: float
    strain1: tuple[float, ...]
    strain2: tuple[float, ...]
    v_applied: tuple[float, ...]
