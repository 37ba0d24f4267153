"""The boom's virtual decomposition as a :class:`vdc.graph.Graph` (thesis Fig. 5.2-5.3, Sec. 5.1).

The ground, the four-link closed chain (:class:`vdc.subsystems.closed_chain.ClosedChain`: the base, the
boom link, the cylinder barrel and the piston, with the zero-mass objects at {Bcc} and {Tcc}) and the
flexible boom (:class:`vdc.subsystems.flexible_link.FlexibleLink`, rooted at {B3}, carrying the tip
load); the hydraulic cylinder's law (:mod:`systems.boom.controllers.vdc.actuator`) takes the chain's
``f_c``.  :mod:`vdc.kernel` runs this graph (:data:`systems.boom.controllers.vdc.wiring.WIRING`) as one
compiled kernel: the link's law, ``^{Tcc}F_r = ^{Tcc}U_{B3} (0, f_B, m_B)``, the chain's
:func:`~vdc.subsystems.closed_chain.chain_required`, then the cylinder.  :class:`BoomSample` gives a
graph pass what that kernel has at one sample (the tests run the graph on it and compare).
"""

from __future__ import annotations

from vdc.graph import Cut, Graph
from vdc.subsystems.closed_chain import ChainFrames, ChainTransforms, ClosedChain, NetForces
from vdc.subsystems.flexible_link import FlexibleLink

__all__ = ["GRAPH", "BoomSample"]

GRAPH = Graph(
    subsystems=(ClosedChain("chain"), FlexibleLink("link", root="B3")),
    cuts=(Cut("Bcc", None, "chain"), Cut("Tcc", "chain", "link"), Cut("tip", "link", None)),
)


class BoomSample:
    """One pass's inputs to :data:`GRAPH` (:class:`vdc.graph.Sample`), from the step's own values.

    Parameters
    ----------
    transforms : ChainTransforms
        The chain's transforms at the measured configuration (``tcc_b3`` is ``^{Tcc}U_{B3}``).
    q2 : float
        The chain's angle q2 (rad).
    net : NetForces
        The four links' net forces (required: eq. 5.104-5.107; actual: 5.49-5.52).
    velocities : ChainFrames
        The chain's frame velocities (required: 5.84-5.90; actual: 5.40-5.48).
    root_force : (float, float, float)
        ``(0, f_B, m_B)`` of the link in {B3} (N, N, N m).
    """

    __slots__ = ("tr", "q2", "_net", "v", "root_force")

    def __init__(self, transforms: ChainTransforms, q2: float, net: NetForces, velocities: ChainFrames,
                 root_force: tuple[float, float, float]) -> None:
        self.tr, self.q2, self._net, self.v, self.root_force = transforms, q2, net, velocities, root_force

    def transform(self, a: str, b: str):
        if (a, b) != ("Tcc", "B3"):
            raise KeyError(f"the boom's graph has no transform {a}->{b}")
        return self.tr.tcc_b3

    def net(self, name: str):
        return self._net

    def weight(self, cut: str) -> float:
        return 1.0

    def chain_transforms(self, name: str):
        return self.tr

    def chain_q2(self, name: str) -> float:
        return self.q2

    def chain_velocities(self, name: str):
        return self.v

    def stroke_rate(self, name: str) -> float:
        return self.v.b22[0]  # the piston's velocity along the barrel (the barrel's pin is on the ground)

    def link_root_force(self, name: str):
        return self.root_force

    def link_tip_velocity(self, name: str):
        return (0.0, 0.0, 0.0)
