"""A toy graph for tests/vdc/test_kernel.py: a base body ``a`` carrying ``b`` and ``c``, each touching the
environment; every subsystem's base force is ``^base U_own (Σ tips + net)`` (eq. 3.18 of a rigid body).

``P``: per subsystem k (a, b, c) its required net force (3) and its base-cut transform (angle (rad), rx, ry
(m)); P[18] the VPF switch.  The actual pass halves the net and the contact forces.
"""

from __future__ import annotations

import math

from vdc.graph import Cut, Graph
from vdc.planar import PlanarTransform, add, scale, transform_force

NODES = ("a", "b", "c")


class Body:
    """The same subsystem for :meth:`vdc.graph.Graph.backward` (the reference)."""

    def __init__(self, name):
        self.name = name

    def backward(self, graph, sample, tips):
        total = sample.net(self.name)
        for f in tips.values():
            total = add(total, f)
        return transform_force(sample.transform(self.name), total), total

    def forward(self, graph, sample, v_base):  # pragma: no cover - not used
        return {}

    def net_power(self, graph, v_r, v, f_r, f):  # pragma: no cover - not used
        return None


GRAPH = Graph(subsystems=tuple(Body(n) for n in NODES),
              cuts=(Cut("A", None, "a"), Cut("ab", "a", "b"), Cut("ac", "a", "c"), Cut("eb", "b", None),
                    Cut("ec", "c", None)))


def _law(P, k, tips, half):
    net = (P[6 * k], P[6 * k + 1], P[6 * k + 2])
    total = scale(0.5, net) if half else net
    for i in range(len(tips)):
        total = add(total, tips[i])
    a = P[6 * k + 3]
    return transform_force(PlanarTransform(math.cos(a), math.sin(a), P[6 * k + 4], P[6 * k + 5]), total), total


def measure(P, S, off, W, y, i_0, i_1):
    y[0] = i_0
    y[1] = i_1
    return i_0 < 0.0


def require(P, S, off, W, y):
    return (y[0], y[1])


def contact_r(P, S, off, W, y, ctx):
    return ((ctx[0], 0.0, 0.0), (0.0, ctx[1], 0.5))


def contact_a(P, S, off, W, y, ctx):
    return ((0.5 * ctx[0], 0.0, 0.0), (0.0, 0.5 * ctx[1], 0.25))


def req_a(P, S, off, W, y, ctx, tips):
    return _law(P, 0, tips, False)


def req_b(P, S, off, W, y, ctx, tips):
    return _law(P, 1, tips, False)


def req_c(P, S, off, W, y, ctx, tips):
    return _law(P, 2, tips, False)


def act_a(P, S, off, W, y, ctx, own, tips):
    return _law(P, 0, tips, True)


def act_b(P, S, off, W, y, ctx, own, tips):
    return _law(P, 1, tips, True)


def act_c(P, S, off, W, y, ctx, own, tips):
    return _law(P, 2, tips, True)


def actuate(P, S, off, W, y, ctx, xr):
    return xr[0][0] + xr[1][1] + xr[2][2], 0.0


def adapt(P, S, off, W, y, ctx, xr, act):
    return 0.0


def vpf_on(P, S, off, W, y, ctx):
    return P[18] != 0.0


def vpf(P, S, off, W, y, ctx, xr, xa, forces_r, forces_a):
    return forces_r, forces_a


def no_vpf(P, S, off, W, y, ctx, xr):
    z = (0.0, 0.0, 0.0)
    return (z, z, z, z, z), (z, z, z, z, z)


def record(P, S, off, W, rec, y, ctx, xr, act, aux, vp):
    j = 0
    for forces in vp:
        for f in forces:
            for x in f:
                rec[j] = x
                j += 1
