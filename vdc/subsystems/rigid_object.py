"""A rigid object between its base cut and its tip cuts (seed 001 eq. 19-32; thesis eq. 3.3, 3.18, 5.104).

Velocities: the object's frame from its base cut, ``^O V = ^B U_Oᵀ ^B V``,
and every tip cut from the object's, ``^T V = ^O U_Tᵀ ^O V`` (eq. 3.3).

Forces: the object's net force balances what its base cut gives and what
its tip cuts take (seed 001 eq. 32: ``^O F* = ^O U_B ^B F − Σ δ ^O U_T ^T F``),
so the base cut's force is

    ^B F = ^B U_O (^O F* + Σ_T δ_T ^O U_T ^T F),

with ``δ_T`` the sample's weight of the cut (δ_f of seed 001 eq. 22 at a
contact, 1 elsewhere).  Its virtual power balance: ``p_B − Σ δ_T p_T =
(^O V_r − ^O V)ᵀ (^O F*_r − ^O F*)`` (Lemma 1 of seed 001).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["RigidObject"]


@dataclass(frozen=True)
class RigidObject:
    """A rigid body of the graph (module docstring).

    Attributes
    ----------
    name : str
        The subsystem (its net force is ``sample.net(name)``).
    frame : str
        The frame its dynamics is written in (``{O}``).
    """

    name: str
    frame: str

    def forward(self, graph, sample, v_base):
        a = graph.algebra
        v_o = a.transform_velocity(sample.transform(graph.base_cut(self.name).name, self.frame), v_base)
        out = {self.frame: v_o}
        for c in graph.tip_cuts(self.name):
            out[c.name] = a.transform_velocity(sample.transform(self.frame, c.name), v_o)
        return out

    def frame_force(self, graph, sample, tip_forces):
        """``(^O F*, ^O F*  + Σ_T δ_T ^O U_T ^T F)``: the net force and what the base cut must give, in {O}."""
        a = graph.algebra
        net = sample.net(self.name)
        f = net
        for c in graph.tip_cuts(self.name):
            f = a.add(f, a.scale(sample.weight(c.name), a.transform_force(sample.transform(self.frame, c.name),
                                                                            tip_forces[c.name])))
        return net, f

    def backward(self, graph, sample, tip_forces):
        net, f = self.frame_force(graph, sample, tip_forces)
        a = graph.algebra
        return a.transform_force(sample.transform(graph.base_cut(self.name).name, self.frame), f), {"net": net}

    def net_power(self, graph, v_r, v, f_r, f):
        return graph.algebra.vpf(v_r[self.frame], v[self.frame], f_r.extras[self.name]["net"],
                                 f.extras[self.name]["net"])
