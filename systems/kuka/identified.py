"""KU Leuven's identified joint-space model of the KUKA 361, transcribed (the independent reference).

Source: ``orocos-toolchain/ocl``, branch ``ocl-1.0-svn``,
``hardware/kuka/kuka361InvDynnf.cpp`` (``kuka361InvDynnf::invdyn361``), with
its constants ``Y_LS`` (26) and ``Y_LS2`` (12), ``D13 = 0.48``, ``g1 = 9.81``,
``r3 = 51.44118``, ``l = 0.488``, ``r = 0.1``.  Only what the tests and the
fit compare is transcribed: the mass matrix (``M[...]``) and the static
torque (``tau1..3`` at q̇ = 0, friction and offsets off), which holds gravity
and the axis-2 spring.  Nothing here is derived from the plant: it is the
published expression, term by term (the C code's temporaries are named in
the comments).
"""

from __future__ import annotations

import math

import numpy as np

#: ``Y_LS`` of ``kuka361InvDynnf.cpp`` (axes 1-3).
Y_LS = (29.0130, -10.9085, -0.2629, 2.6403, -0.0421, 0.0509, 3.0221, 2.4426, 0.0531, -0.2577, -0.2627,
        346.7819, -0.2651, 35.4666, 5.6321, 0.9935, 3.2192, 10.7823, 34.2604, 16.9902, 39.1594, 5.4501,
        16.1392, -12.7243, -6.1094, 1.9590)
#: ``Y_LS2`` (axes 4-6): inertia, viscous, Coulomb, offset (three each).
Y_LS2 = (3.4102, 3.2555, 2.2401, 29.5178, 35.0201, 28.1370, 16.3857, 15.5666, 14.5318, -0.5734, -2.1976, 5.8708)
D13, G1, R3, SPRING_L, SPRING_R = 0.48, 9.81, 51.44118, 0.488, 0.1


def mass_matrix(q) -> np.ndarray:
    """The published 6×6 joint-space mass matrix at ``q`` (kg m², rotor inertias included)."""
    y = Y_LS
    mt1, mt3 = math.cos(q[1]), math.sin(q[1])
    mt2, mt4 = mt1 * mt1, mt3 * mt3
    mt10 = math.sin(q[2])
    mt11 = D13 * mt10
    mt12 = q[1] + q[2]
    mt13, mt15 = math.sin(mt12), math.cos(mt12)
    mt17 = mt13 * mt13 - mt15 * mt15
    mt19 = math.cos(q[2])
    mt20 = D13 * mt19
    mt21 = mt13 * mt15
    M = np.zeros((6, 6))
    M[0, 0] = (y[0] + (mt2 - mt4) * y[1] - 2 * mt1 * mt3 * y[2] + (mt11 - mt11 * mt17 - 2 * mt20 * mt21) * y[5]
               + (mt20 - 2 * mt11 * mt21 + mt20 * mt17) * y[6] + mt17 * y[7] + 2 * mt21 * y[8])
    mt36, mt37 = mt13 * y[9], mt15 * y[10]
    M[0, 1] = M[1, 0] = mt1 * y[3] - mt3 * y[4] + mt36 + mt37
    M[0, 2] = M[2, 0] = mt36 + mt37
    mt38, mt40 = mt11 * y[5], mt20 * y[6]
    M[1, 1] = 2 * mt38 + 2 * mt40 + y[13] + y[14] + y[15] / 1000.0
    M[1, 2] = M[2, 1] = mt38 + mt40 + y[14] + R3 * y[15] / 1000.0
    M[2, 2] = y[14] + R3 * R3 * y[15] / 1000.0
    M[3, 3], M[4, 4], M[5, 5] = Y_LS2[0], Y_LS2[1], Y_LS2[2]
    return M


def static_torque(q) -> np.ndarray:
    """The published drive torque at rest (N m; q̇ = q̈ = 0, friction and offsets removed): gravity + spring.

    ``tau2`` divides by ``t94`` = d(q2), the spring's length; its term
    ``1000 l r sin q2 Y_LS[16] / d`` is the spring's (:func:`spring_torque`).
    """
    y = Y_LS
    s2, c2 = math.sin(q[1]), math.cos(q[1])
    s23, c23 = math.sin(q[1] + q[2]), math.cos(q[1] + q[2])
    tau1 = 0.0
    # -(t137 + t163)/t94 at dq = 0 without y24 (offset) and friction
    tau2 = (y[5] * G1 * c23 - y[6] * G1 * s23 + y[11] * s2 - y[12] * G1 * c2) - spring_torque(q[1])
    tau3 = -y[6] * G1 * s23 + y[5] * G1 * c23
    return np.array([tau1, tau2, tau3, 0.0, 0.0, 0.0])


def spring_torque(q2: float) -> float:
    """The spring's own torque on joint 2 in the model (N m, positive direction): 1000 l r sin q2 Y_LS[16] / d."""
    d = math.sqrt(SPRING_L**2 + SPRING_R**2 - 2 * SPRING_L * SPRING_R * math.cos(q2))
    return 1000.0 * SPRING_L * SPRING_R * math.sin(q2) * Y_LS[16] / d


def static_torque_from_invdyn(q) -> np.ndarray:
    """:func:`static_torque` computed from the C code's full expression (``tau1..3`` with all velocities 0).

    A second transcription, line by line from ``invdyn361`` (temporaries
    ``t94``, ``t137``, ``t163``), minus the offsets ``Y_LS[23..25]``: the test
    checks that the two agree, so the simplification above lost no term.
    """
    y = Y_LS
    t3 = q[1] + q[2]
    t4, t8 = math.sin(t3), math.cos(t3)
    t17, t38 = math.cos(q[1]), math.sin(q[1])
    t88, t89, t90 = SPRING_L**2, SPRING_R**2, SPRING_L * SPRING_R
    t94 = math.sqrt(t88 + t89 - 2 * t90 * t17)
    t110, t126 = y[5] * t94, y[6] * t94
    t115, t123 = math.cos(q[2]), math.sin(q[2])
    t119, t122 = G1 * t17, G1 * t38
    t137 = (-y[24] * t94 + 1000.0 * t90 * t38 * y[16] - t110 * t119 * t115 + t110 * t122 * t123)
    t163 = (t126 * t119 * t123 + t126 * t122 * t115 - t38 * y[11] * t94 + t119 * y[12] * t94)
    tau1 = y[23]
    tau2 = -(t137 + t163) / t94
    tau3 = y[25] - y[6] * G1 * t4 + y[5] * G1 * t8
    return np.array([tau1 - y[23], tau2 - y[24], tau3 - y[25], 0.0, 0.0, 0.0])
