"""Kinematics of the two-cylinder crane (seed 001 eq. 45-50, 87), planar, no MuJoCo.

Joints: q1 = boom angle from X, q2 = jib angle relative to the boom (rad,
CCW positive, :mod:`systems.crane.params`).  Each cylinder closes one triangle
(Fig. 5-6): closed chain 1 (base / lift cylinder / boom about joint 1) and
closed chain 2 (boom / jib cylinder / jib about joint 2).  In the paper's
notation a triangle has the two sides L41, L42 from the revolute joint to the
two cylinder pins and the cylinder x3 + x30 between them (eq. 45):

    x3 = sqrt(L41² + L42² − 2 L41 L42 cos γ) − x30,

with γ the angle at the joint between the two sides (eq. 45 prints
``+ 2 L41 L42 cos(q4)`` with q4 measured as the supplement; here γ = γ0 ± q).
The barrel and rod angles follow from eq. 46-47 (law of cosines) and the
rates from eq. 48-50.  :class:`CraneKinematics` also gives the end-effector
point {G} (the contact sphere's centre), the Jacobian J_q of ṗ_G = J_q q̇ and
the actuator-space J_x of eq. 87 (ṗ_G = J_x ẋ).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from systems.crane.params import CraneGeometry


def _rot(a: float, p: tuple[float, float]) -> tuple[float, float]:
    c, s = math.cos(a), math.sin(a)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


@dataclass(frozen=True)
class Triangle:
    """One closed chain's triangle (eq. 45-50): sides from the joint to the two pins.

    Attributes
    ----------
    l41_m, l42_m : float
        |joint → upstream pin| and |joint → downstream pin| (m).
    gamma0_rad : float
        γ at q = 0: the angle at the joint from the downstream side to the upstream side.
    sign : float
        dγ/dq (±1).
    x30_m : float
        Closed (zero-stroke) pin-to-pin length (m).
    """

    l41_m: float
    l42_m: float
    gamma0_rad: float
    sign: float
    x30_m: float

    def gamma(self, q: float) -> float:
        return self.gamma0_rad + self.sign * q

    def stroke(self, q: float) -> float:
        """x3 (m) of eq. 45."""
        g = self.gamma(q)
        return math.sqrt(self.l41_m**2 + self.l42_m**2 - 2.0 * self.l41_m * self.l42_m * math.cos(g)) - self.x30_m

    def lever(self, q: float) -> float:
        """dx3/dq (m/rad): eq. 48 inverted, ẋ3 = (L41 L42 sin γ / (x3 + x30)) dγ/dq q̇."""
        g = self.gamma(q)
        length = self.stroke(q) + self.x30_m
        return self.sign * self.l41_m * self.l42_m * math.sin(g) / length

    def lever_rate(self, q: float, qd: float) -> float:
        """d/dt of :meth:`lever` (m/(rad s))."""
        h = 1e-6
        return (self.lever(q + h) - self.lever(q - h)) / (2.0 * h) * qd

    def joint_angle(self, x3: float) -> float:
        """q from the stroke x3 (inverse of eq. 45)."""
        length = x3 + self.x30_m
        c = (self.l41_m**2 + self.l42_m**2 - length**2) / (2.0 * self.l41_m * self.l42_m)
        c = min(1.0, max(-1.0, c))
        return (math.acos(c) - self.gamma0_rad) / self.sign


def _triangle(joint: tuple[float, float], up_pin: tuple[float, float], down_pin_at_zero: tuple[float, float],
              x30: float) -> Triangle:
    """Triangle from the joint and the two pins, all in the upstream frame at q = 0."""
    ux, uy = up_pin[0] - joint[0], up_pin[1] - joint[1]
    dx, dy = down_pin_at_zero[0] - joint[0], down_pin_at_zero[1] - joint[1]
    a_up = math.atan2(uy, ux)
    a_dn = math.atan2(dy, dx)
    # γ = angle from the downstream side to the upstream side; the downstream side turns with +q.
    gamma0 = (a_up - a_dn) % (2.0 * math.pi)
    sign = -1.0
    if gamma0 > math.pi:  # the short way round the other side
        gamma0 = 2.0 * math.pi - gamma0
        sign = 1.0
    return Triangle(math.hypot(ux, uy), math.hypot(dx, dy), gamma0, sign, x30)


class CraneKinematics:
    """Forward kinematics, triangles and Jacobians of the crane.

    Parameters
    ----------
    geometry : systems.crane.params.CraneGeometry
    """

    def __init__(self, geometry: CraneGeometry | None = None) -> None:
        g = CraneGeometry() if geometry is None else geometry
        self.geometry = g
        self.l1 = g.boom_length_m
        # Chain 1 (joint 1, upstream = base, downstream = boom).
        self.tri1 = _triangle((0.0, 0.0), g.cyl1_base_pin_m, g.cyl1_boom_pin_m, g.cyl1_closed_length_m)
        # Chain 2 (joint 2, upstream = boom, downstream = jib), in the boom frame at q2 = 0.
        j2 = (g.boom_length_m, 0.0)
        jib_pin0 = (j2[0] + g.cyl2_jib_pin_m[0], j2[1] + g.cyl2_jib_pin_m[1])
        self.tri2 = _triangle(j2, g.cyl2_boom_pin_m, jib_pin0, g.cyl2_closed_length_m)

    # ---------------------------------------------------------------- joints <-> strokes
    def strokes(self, q1: float, q2: float) -> tuple[float, float]:
        """(x1, x2): piston strokes (m) at the joint angles."""
        return self.tri1.stroke(q1), self.tri2.stroke(q2)

    def joints(self, x1: float, x2: float) -> tuple[float, float]:
        """(q1, q2) from the strokes (m)."""
        return self.tri1.joint_angle(x1), self.tri2.joint_angle(x2)

    def levers(self, q1: float, q2: float) -> tuple[float, float]:
        """(dx1/dq1, dx2/dq2) (m/rad)."""
        return self.tri1.lever(q1), self.tri2.lever(q2)

    # ---------------------------------------------------------------- points
    def points(self, q1: float, q2: float) -> dict[str, tuple[float, float]]:
        """Named points in the base frame (m): j2, pins, foot (G), jib tip."""
        g = self.geometry
        j2 = _rot(q1, (g.boom_length_m, 0.0))
        a2 = q1 + q2
        def on_jib(p):
            r = _rot(a2, p)
            return (j2[0] + r[0], j2[1] + r[1])
        return {
            "j2": j2,
            "cyl1_base": tuple(g.cyl1_base_pin_m),
            "cyl1_boom": _rot(q1, g.cyl1_boom_pin_m),
            "cyl2_boom": _rot(q1, g.cyl2_boom_pin_m),
            "cyl2_jib": on_jib(g.cyl2_jib_pin_m),
            "foot": on_jib(g.foot_m),
            "jib_tip": on_jib((g.jib_length_m, 0.0)),
        }

    def foot(self, q1: float, q2: float) -> tuple[float, float]:
        """p_G: the contact sphere's centre (m)."""
        g = self.geometry
        c1, s1 = math.cos(q1), math.sin(q1)
        a = q1 + q2
        c, s = math.cos(a), math.sin(a)
        fx, fy = g.foot_m
        return (g.boom_length_m * c1 + c * fx - s * fy, g.boom_length_m * s1 + s * fx + c * fy)

    def jacobian_q(self, q1: float, q2: float) -> tuple[tuple[float, float], tuple[float, float]]:
        """J_q with ṗ_G = J_q (q̇1, q̇2)."""
        g = self.geometry
        a = q1 + q2
        c, s = math.cos(a), math.sin(a)
        fx, fy = g.foot_m
        # d/dq2 of the jib part, d/dq1 adds the boom's.
        jx2 = -(s * fx + c * fy)
        jy2 = c * fx - s * fy
        jx1 = -g.boom_length_m * math.sin(q1) + jx2
        jy1 = g.boom_length_m * math.cos(q1) + jy2
        return ((jx1, jx2), (jy1, jy2))

    def jacobian_x(self, q1: float, q2: float) -> tuple[tuple[float, float], tuple[float, float]]:
        """J_x of eq. 87: ṗ_G = J_x (ẋ1, ẋ2) (columns of J_q divided by the levers)."""
        (a, b), (c, d) = self.jacobian_q(q1, q2)
        l1, l2 = self.levers(q1, q2)
        return ((a / l1, b / l2), (c / l1, d / l2))

    def inverse(self, x: float, y: float, *, elbow_down: bool = True) -> tuple[float, float]:
        """(q1, q2) that put the foot at (x, y) (m); the jib below the boom line (q2 < 0) by default."""
        g = self.geometry
        fx, fy = g.foot_m
        l2 = math.hypot(fx, fy)
        off = math.atan2(fy, fx)  # the foot's angle in the jib frame
        l1 = g.boom_length_m
        r2 = x * x + y * y
        c = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
        if not -1.0 <= c <= 1.0:
            raise ValueError(f"foot position ({x!r}, {y!r}) m is out of reach")
        b = -math.acos(c) if elbow_down else math.acos(c)  # angle of the foot line relative to the boom
        q1 = math.atan2(y, x) - math.atan2(l2 * math.sin(b), l1 + l2 * math.cos(b))
        q2 = b - off
        return q1, q2

    def barrel_angle(self, q1: float, q2: float, which: int) -> float:
        """World angle of cylinder ``which`` (1 or 2) from its barrel pin to its rod eye (rad)."""
        p = self.points(q1, q2)
        a, b = (p["cyl1_base"], p["cyl1_boom"]) if which == 1 else (p["cyl2_boom"], p["cyl2_jib"])
        return math.atan2(b[1] - a[1], b[0] - a[0])
