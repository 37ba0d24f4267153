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

Its required net force (:class:`PlanarBodyLaw`, seed 001 eq. 29-31, 101-103;
thesis eq. 5.91-5.103), planar: ``^O F*_r = Y_O θ̂_O + K_O (^O V_r − ^O V)``
with the regressor of :func:`vdc.planar.regressor` (θ_O the six of
:func:`vdc.planar.theta_vector`), ``d/dt ^O V_r`` by a filtered backward
difference, ``θ̂_O`` adapted by the projection function driven by
``s_O = Y_Oᵀ (^O V_r − ^O V)``; and the "actual" net force ``^O F* = Y_O θ̂_O``
on the measured motion (eq. 20/61), for the virtual power flows.
"""

from __future__ import annotations

from dataclasses import dataclass

from vdc import planar as _pl
from vdc.adaptation import ProjectionAdapter

__all__ = ["PlanarBodyLaw", "RigidObject"]

_ZERO3 = (0.0, 0.0, 0.0)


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


class PlanarBodyLaw:
    """One planar rigid body's required net force and its adaptation (module docstring).

    Parameters
    ----------
    name : str
        The body (the key of its net force in the graph's sample).
    frame : str
        The frame its dynamics is written in.
    adapter : vdc.adaptation.ProjectionAdapter
        Its six parameters θ_O (nominal values, bounds, update gains).
    k_gain : float
        K_O, the same on the three planar rows (N s/m).
    accel_filter_s : float
        Time constant of the filtered ``d/dt V_r`` (s).
    sample_time_s : float
    """

    __slots__ = ("name", "frame", "adapter", "k_gain", "accel_filter_s", "dt", "_vr_prev", "_v_prev", "_dvr", "_dv")

    def __init__(self, name: str, frame: str, adapter: ProjectionAdapter, *, k_gain: float, accel_filter_s: float,
                 sample_time_s: float) -> None:
        self.name, self.frame, self.adapter = name, frame, adapter
        self.k_gain, self.accel_filter_s, self.dt = float(k_gain), float(accel_filter_s), float(sample_time_s)
        self.reset()

    def reset(self) -> None:
        """Nominal parameters, no previous sample."""
        self.adapter.reset()
        self._vr_prev = self._v_prev = None
        self._dvr = self._dv = _ZERO3

    def _derivative(self, old, prev, now):
        if prev is None:
            return _ZERO3
        dt = self.dt
        a = dt / (self.accel_filter_s + dt)
        raw = tuple((n - p) / dt for n, p in zip(now, prev))
        return tuple(o + a * (r - o) for o, r in zip(old, raw))

    def net_forces(self, angle_rad: float, v_r, v, *, actual: bool = True):
        """``(^O F*_r, s_O, ^O F*)`` at this sample (the last None unless ``actual``).

        Parameters
        ----------
        angle_rad : float
            The frame's angle in the plane (for ``^O g``).
        v_r, v : (float, float, float)
            Required and measured ``^O V`` (m/s, m/s, rad/s).
        """
        ga = _pl.gravity_in_frame(angle_rad)
        self._dvr = dvr = self._derivative(self._dvr, self._vr_prev, v_r)
        th = self.adapter.values
        y = _pl.regressor(dvr, v[2], v_r, ga)
        err = (v_r[0] - v[0], v_r[1] - v[1], v_r[2] - v[2])
        yth = tuple(sum(a * b for a, b in zip(row, th)) for row in y)
        k = self.k_gain
        net_r = tuple(yth[i] + k * err[i] for i in range(3))
        drive = tuple(sum(y[i][j] * err[i] for i in range(3)) for j in range(6))  # eq. 30/102
        net_a = None
        if actual:
            self._dv = dva = self._derivative(self._dv, self._v_prev, v)
            net_a = _pl.regressor_product(dva, v[2], v, ga, th)
        self._vr_prev, self._v_prev = v_r, v
        return net_r, drive, net_a

    def sample(self, state, *, actual: bool = True):
        """:meth:`net_forces` at a :class:`vdc.assembly.GraphVDC` state (``state.angles``, ``v_r``, ``v``)."""
        f = self.frame
        return self.net_forces(state.angles[f], state.v_r[f], state.v[f], actual=actual)

    def update(self, drive) -> None:
        """Eq. 31/103: one projection step of θ̂_O driven by ``s_O``."""
        self.adapter.update(drive)
