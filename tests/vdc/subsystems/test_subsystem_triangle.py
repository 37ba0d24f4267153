"""vdc.subsystems.triangle: the closed chain's internal force against hand statics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vdc import planar as pl
from vdc.graph import Cut, Graph
from vdc.subsystems.triangle import TriangleChain


class _Sample:
    def __init__(self, frames, net):
        self.frames, self._net = frames, net

    def transform(self, a, b):
        return pl.frame_transform(self.frames[a], self.frames[b])

    def net(self, name):
        return self._net[name]

    def weight(self, cut):
        return 1.0

    def joint_rate(self, name):
        return 0.0


def _triangle(q):
    """Base pin at the origin, joint at (1.0, 0.3), the rod's eye 0.6 m along a link at angle q from the joint."""
    joint = (1.0, 0.3)
    eye = (joint[0] + 0.6 * math.cos(q), joint[1] + 0.6 * math.sin(q))
    phi_c = math.atan2(eye[1], eye[0])
    fr = {"BO": pl.PlanarFrame(0.0, 0.0, 0.2), "B31": pl.PlanarFrame(0.0, 0.0, phi_c),
          "B32": pl.PlanarFrame(eye[0], eye[1], phi_c), "B41": pl.PlanarFrame(joint[0], joint[1], q),
          "TO": pl.PlanarFrame(eye[0], eye[1], q)}
    g = Graph((TriangleChain("chain", joint="B41", barrel="B31", rod="B32", barrel_body="barrel", rod_body="rod",
                             stroke_rate="xdot"),), (Cut("BO", None, "chain"), Cut("TO", "chain", None)))
    return g, fr, joint, eye, phi_c


@pytest.mark.parametrize("q", [0.3, 1.1, 2.0])
def test_piston_force_is_the_moment_about_the_joint_over_the_lever(q):
    """Massless cylinder (a two-force member): its force balances the load's moment about the joint,
    f_c = M_J / ((r_eye − r_J) × e); the base gets the whole load (statics by hand)."""
    g, fr, joint, eye, phi_c = _triangle(q)
    rng = np.random.default_rng(int(q * 10))
    zero = (0.0, 0.0, 0.0)
    for _ in range(10):
        f_to = tuple(float(x) for x in rng.normal(0, 1000, 3))  # in {TO} axes
        p = g.backward(_Sample(fr, {"barrel": zero, "rod": zero}), {"TO": f_to})
        c, s = math.cos(q), math.sin(q)
        fw = (c * f_to[0] - s * f_to[1], s * f_to[0] + c * f_to[1])
        r = (eye[0] - joint[0], eye[1] - joint[1])
        m_j = f_to[2] + r[0] * fw[1] - r[1] * fw[0]
        e = (math.cos(phi_c), math.sin(phi_c))
        f_c = m_j / (r[0] * e[1] - r[1] * e[0])
        ex = p.extras["chain"]
        assert ex["f_c"] == pytest.approx(f_c, rel=2e-10)  # measured 4.8e-11 (the η solve's rounding)
        # eq. 98-100 hold to the rounding of the η solve from four evaluations: measured 1.5e-7 N m on kN loads
        assert max(abs(x) for x in ex["residual"]) < 5e-7
        # the base (BO axes, rotated 0.2 rad) carries the load, moment about the base pin
        cb, sb = math.cos(0.2), math.sin(0.2)
        m_o = f_to[2] + eye[0] * fw[1] - eye[1] * fw[0]
        assert p.forces["BO"] == pytest.approx((cb * fw[0] + sb * fw[1], -sb * fw[0] + cb * fw[1], m_o),
                                               rel=5e-13, abs=1e-10)  # measured 1.0e-13 of |F|
