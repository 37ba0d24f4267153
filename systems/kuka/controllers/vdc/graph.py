"""The KUKA 361's virtual decomposition as a :class:`vdc.graph.Graph` (seed 002 Sec. 2).

"A cutting point is placed at the location of the force sensor such that the
robotic system is virtually decomposed into one object and one base-fixed
open chain": six :class:`~vdc.subsystems.open_chain.RevoluteLink` nodes
``link1..link6`` (each with joint k at its base cut ``j<k>``), the cut ``C``
at the wrist sensor, the object ``ee`` (:class:`~vdc.subsystems.rigid_object.RigidObject`
in {O}) and the environment cut ``contact`` (frame {O}: the object's force on
the plate, ``Y_f φ_f`` of eq. 3).

Joint frames: the base cut ``j<k>`` of link k is the frame fixed to link k−1
that coincides with {B_k} at the present q, so ``^{B_{k−1}}U_{j_k} = U_k(q)``
and ``^{j_k}U_{B_k} = I``.  :class:`KukaSample` hands the nodes these
transforms, the net forces and the joint rates of one pass.
"""

from __future__ import annotations

import numpy as np

from vdc.graph import SPATIAL, Cut, Graph
from vdc.subsystems.open_chain import RevoluteLink
from vdc.subsystems.rigid_object import RigidObject

__all__ = ["LINKS", "build_graph", "KukaSample"]

LINKS = tuple(f"link{k}" for k in range(1, 7))
_EYE6 = np.eye(6)


def build_graph() -> Graph:
    """base → j1 → link1 → … → link6 → C → ee → contact (the environment)."""
    subs = [RevoluteLink(name, f"B{k}") for k, name in enumerate(LINKS, start=1)] + [RigidObject("ee", "O")]
    cuts = [Cut("j1", None, "link1")]
    cuts += [Cut(f"j{k + 1}", LINKS[k - 1], LINKS[k]) for k in range(1, 6)]
    cuts += [Cut("C", "link6", "ee"), Cut("contact", "ee", None)]
    return Graph(tuple(subs), tuple(cuts), SPATIAL)


class KukaSample:
    """One pass's numbers for :func:`build_graph`'s nodes.

    Parameters
    ----------
    u : ndarray, shape (6, 6, 6)
        ``^{B_{k−1}}U_{B_k}`` at the present q.
    u_b6_c, u_c_o : ndarray, shape (6, 6)
        ``^{B_6}U_C``, ``^C U_O``.
    link_nets : ndarray, shape (6, 6)
        (Required or actual) net forces of the links in {B_k}.
    object_net : ndarray, shape (6,)
        Net force of the end-effector in {O}.
    rates : ndarray, shape (6,)
        ``q̇`` or ``q̇_r`` (rad/s).
    """

    __slots__ = ("_t", "_nets", "_rates")

    def __init__(self, u, u_b6_c, u_c_o, link_nets, object_net, rates) -> None:
        t = {}
        for k in range(6):
            if k:
                t[(f"B{k}", f"j{k + 1}")] = u[k]
            t[(f"j{k + 1}", f"B{k + 1}")] = _EYE6
        t[("B6", "C")] = u_b6_c
        t[("C", "O")] = u_c_o
        t[("O", "contact")] = _EYE6
        self._t = t
        self._nets = {name: link_nets[k] for k, name in enumerate(LINKS)}
        self._nets["ee"] = object_net
        self._rates = {name: float(rates[k]) for k, name in enumerate(LINKS)}

    def transform(self, a, b):
        return self._t[(a, b)]

    def net(self, name):
        return self._nets[name]

    def joint_rate(self, name):
        return self._rates[name]

    def weight(self, cut):
        return 1.0
