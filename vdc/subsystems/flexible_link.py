"""A flexible link as a node of a :class:`vdc.graph.Graph` (thesis Sec. 5.2, 5.5).

The link's required root force comes from its own per-sample law: the
required tip motion and force (eq. 5.22-5.26), the backward spatial
recursion along the span (:mod:`vdc.subsystems.beam_recursion`, eq.
5.13-5.21, which holds the time history of every section) and the root
terms (eq. 5.27-5.28).  That law runs once per sample inside the system's
step (it is stateful); the node puts its result at the link's base cut,
``^{Tcc}F = ^{Tcc}U_{B3} (0, f_B, m_B)`` (eq. 5.29-5.31: only the
transverse force and the moment pass the root of an axially rigid beam).

The link's virtual power balance is not an instantaneous identity: its
root and tip VPFs (eq. 5.160-5.161) enter the derivative of its
accompanying function (eq. 5.162-5.166), which involves the link's elastic
energy.  :meth:`FlexibleLink.net_power` therefore returns None and
:meth:`vdc.graph.Graph.power_balance` reports nothing for the link.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["FlexibleLink"]


@dataclass(frozen=True)
class FlexibleLink:
    """The flexible link between its base cut and its tip (module docstring).

    Attributes
    ----------
    name : str
        The subsystem; ``sample.link_root_force(name)`` is ``(0, f_B, m_B)`` in ``{root}`` (N, N, N m) and,
        for the forward pass, ``sample.link_tip_velocity(name)`` the velocity of the tip cut.
    root : str
        The frame ``{B3}`` at the root of the span (``sample.transform(base cut, root)`` is ``^{Tcc}U_{B3}``).
    """

    name: str
    root: str

    def forward(self, graph, sample, v_base):
        base = graph.base_cut(self.name).name
        out = {self.root: graph.algebra.transform_velocity(sample.transform(base, self.root), v_base)}
        for c in graph.tip_cuts(self.name):
            out[c.name] = sample.link_tip_velocity(self.name)
        return out

    def backward(self, graph, sample, tip_forces):
        base = graph.base_cut(self.name).name
        f = sample.link_root_force(self.name)
        return graph.algebra.transform_force(sample.transform(base, self.root), f), {"root": f}

    def net_power(self, graph, v_r, v, f_r, f):
        return None
