"""vdc.graph: the structure checks, and the two passes on a hand-solvable chain of rigid objects."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vdc import planar as pl
from vdc.graph import PLANAR, Cut, Graph
from vdc.subsystems.rigid_object import RigidObject


class _Sample:
    def __init__(self, frames, net, weights=None):
        self.frames, self._net, self.weights = frames, net, weights or {}

    def transform(self, a, b):
        return pl.frame_transform(self.frames[a], self.frames[b])

    def net(self, name):
        return self._net[name]

    def weight(self, cut):
        return self.weights.get(cut, 1.0)


def _two_links():
    g = Graph((RigidObject("link1", "O1"), RigidObject("link2", "O2")),
              (Cut("B", None, "link1"), Cut("J", "link1", "link2"), Cut("E", "link2", None)))
    return g


def test_structure_errors_name_the_culprit():
    a, b = RigidObject("a", "A"), RigidObject("b", "B")
    with pytest.raises(ValueError, match="'a' is used twice"):
        Graph((a, RigidObject("a", "X")), (Cut("c", None, "a"),))
    with pytest.raises(ValueError, match="unknown subsystem 'z'"):
        Graph((a,), (Cut("c", None, "a"), Cut("d", "z", None)))
    with pytest.raises(ValueError, match="two base cuts"):
        Graph((a,), (Cut("c", None, "a"), Cut("d", None, "a")))
    with pytest.raises(ValueError, match="without a base cut"):
        Graph((a, b), (Cut("c", None, "a"),))
    with pytest.raises(ValueError, match="cycle"):
        Graph((a, b), (Cut("c", "b", "a"), Cut("d", "a", "b")))
    with pytest.raises(ValueError, match="connects nothing"):
        Graph((a,), (Cut("c", None, "a"), Cut("d", None, None)))
    g = _two_links()
    assert g.order == ("link1", "link2") and g.algebra is PLANAR


def test_backward_pass_of_a_static_two_link_arm_is_the_hand_statics():
    """Two massive links hanging from a base pin, a tip load: the base cut's force is the total weight plus
    the load, its moment the moments of all of them about the base (statics by hand, base axes)."""
    q1, q2, l1, l2 = 0.4, -0.9, 1.2, 0.8
    m1, m2, g = 30.0, 20.0, 9.81
    fr = {"B": pl.PlanarFrame(0.0, 0.0, 0.0), "O1": pl.PlanarFrame(0.0, 0.0, q1),
          "J": pl.PlanarFrame(l1 * math.cos(q1), l1 * math.sin(q1), q1 + q2)}
    fr["O2"] = fr["J"]
    tip = (fr["J"].px + l2 * math.cos(q1 + q2), fr["J"].py + l2 * math.sin(q1 + q2))
    fr["E"] = pl.PlanarFrame(tip[0], tip[1], 0.0)
    # net force of a static body = what holds it against gravity (m g up at its CoM, the link's middle), in its frame
    def weight_holding(frame, m, half):
        c, s = math.cos(frame.phi), math.sin(frame.phi)
        f_world = (0.0, m * g)
        f = (c * f_world[0] + s * f_world[1], -s * f_world[0] + c * f_world[1])
        return (f[0], f[1], half * f[1])
    net = {"link1": weight_holding(fr["O1"], m1, l1 / 2), "link2": weight_holding(fr["O2"], m2, l2 / 2)}
    load = (150.0, -400.0, 25.0)  # what the tip exerts on the environment, base axes (N, N, N m)
    p = _two_links().backward(_Sample(fr, net), {"E": load})
    fb = p.forces["B"]
    c1 = (l1 / 2 * math.cos(q1), l1 / 2 * math.sin(q1))
    c2 = (fr["J"].px + l2 / 2 * math.cos(q1 + q2), fr["J"].py + l2 / 2 * math.sin(q1 + q2))
    fx = load[0]
    fy = load[1] + (m1 + m2) * g
    mz = load[2] + tip[0] * load[1] - tip[1] * load[0] + c1[0] * m1 * g + c2[0] * m2 * g
    assert fb == pytest.approx((fx, fy, mz), rel=1e-12)


def test_forward_pass_is_rigid_body_kinematics_and_vpfs_balance():
    """One rigid body from a moving base cut: the tip cut's velocity is v + ω × r (by hand), and with any
    forces satisfying the body's balance the base VPF equals the tip VPF plus the net-force power."""
    rng = np.random.default_rng(0)
    g = Graph((RigidObject("body", "O"),), (Cut("B", None, "body"), Cut("E", "body", None)))
    for _ in range(20):
        ang = rng.uniform(-3, 3, 3)
        pos = rng.normal(0, 1, (3, 2))
        fr = {k: pl.PlanarFrame(float(p[0]), float(p[1]), float(a)) for k, p, a in zip("BOE", pos, ang)}
        vb = tuple(float(x) for x in rng.normal(0, 1, 3))
        v = g.forward(_Sample(fr, {}), {"B": vb})
        # by hand: world velocity of E's origin = v_B(world) + ω × (p_E − p_B), expressed in E's axes
        cb, sb = math.cos(fr["B"].phi), math.sin(fr["B"].phi)
        vw = (cb * vb[0] - sb * vb[1], sb * vb[0] + cb * vb[1])
        d = (fr["E"].px - fr["B"].px, fr["E"].py - fr["B"].py)
        ve = (vw[0] - vb[2] * d[1], vw[1] + vb[2] * d[0])
        ce, se = math.cos(fr["E"].phi), math.sin(fr["E"].phi)
        assert v["E"] == pytest.approx((ce * ve[0] + se * ve[1], -se * ve[0] + ce * ve[1], vb[2]), abs=1e-12)
        vr = g.forward(_Sample(fr, {}), {"B": tuple(float(x) for x in rng.normal(0, 1, 3))})
        net_r, net_a = (tuple(float(x) for x in rng.normal(0, 100, 3)) for _ in range(2))
        pr = g.backward(_Sample(fr, {"body": net_r}), {"E": tuple(float(x) for x in rng.normal(0, 100, 3))})
        pa = g.backward(_Sample(fr, {"body": net_a}), {"E": tuple(float(x) for x in rng.normal(0, 100, 3))})
        assert g.power_balance(vr, v, pr, pa)["body"] == pytest.approx(0.0, abs=1e-10)
