"""A VDC controller assembled from its decomposition: the graph, the body laws, the system's wiring.

Every VDC sample is the same sequence (thesis Sec. 5.1-5.6; seed 001 Sec.
IV; seed 002 Sec. 3-4), and :class:`GraphVDC` runs it:

1. **measure** (wiring): the sensors' reading → the configuration (every
   frame of the decomposition) and the measured velocities ``V`` of the
   frames and cuts (the graph's forward pass or the system's kinematics);
2. **require** (wiring): the task → the required velocities ``V_r`` of the
   same frames (the same kinematics on the required joint rates, e.g. after
   a hybrid motion/force law at the tip), and the forces at the
   environment's cuts, required and actual;
3. **net forces** (library): every rigid body's ``F*_r = Y θ̂ + K (V_r − V)``
   and its actual ``F* = Y θ̂`` on the measured motion (a :class:`BodyLaw`, e.g.
   :class:`vdc.subsystems.rigid_object.PlanarBodyLaw`);
4. **backward pass** (library): :meth:`vdc.graph.Graph.backward` from the
   environment to the base with the required net forces (closed chains'
   internal forces and actuator forces in the pass's extras);
5. **actuate** (wiring → library laws): the actuator laws at the leaves
   (cylinders, valves, electric joints) from the required actuator forces;
6. **adapt** (library): every body's projection update, then the wiring's
   other adapted parameters;
7. **record**, and the **virtual power flows** (library): the backward pass
   again on the actual net forces and contact forces, the VPF at every cut
   (:meth:`vdc.graph.Graph.vpfs`) and each body's net-force power
   ``(V_r − V)ᵀ (F*_r − F*)`` (seed 001 Lemma 2, thesis eq. 5.182), plus
   the wiring's own (inside closed chains, actuators).

A system's VDC is then its graph (:mod:`vdc.graph`), its kinematics (the
frames), its parameters with their bounds, its gains, and a
:class:`Wiring` of the few hooks above that name its sensors and actuators.

No MuJoCo import.
"""

from __future__ import annotations

from typing import Any, Mapping, Protocol, Sequence

from vdc.adaptation import ProjectionAdapter
from vdc.graph import Graph, Pass

__all__ = ["BodyLaw", "GraphVDC", "Wiring"]


class BodyLaw(Protocol):
    """A rigid body's law in the assembly (e.g. :class:`vdc.subsystems.rigid_object.PlanarBodyLaw`)."""

    name: str
    frame: str
    adapter: ProjectionAdapter

    def reset(self) -> None:
        """Nominal parameters, no previous sample."""

    def sample(self, state: Any, *, actual: bool) -> tuple[Any, Any, Any]:
        """``(F*_r, s, F*)`` at the wiring's per-sample ``state`` (``F*`` None unless ``actual``)."""

    def update(self, drive: Any) -> None:
        """One adaptation step driven by ``s``."""


class Wiring(Protocol):
    """A system's hooks into :class:`GraphVDC` (module docstring).  ``state`` is the wiring's own per-sample
    object: it carries at least ``v`` and ``v_r`` (frame → velocity), ``contact_r`` and ``contact_a``
    (environment cut → force) and what its body laws read (planar: ``angles``, frame → angle)."""

    graph: Graph
    bodies: Sequence[BodyLaw]
    compute_vpf: bool

    def reset(self, meas: Any) -> None:
        """Filters and adapted parameters to their start from the first reading."""

    def measure(self, t_s: float, meas: Any) -> Any:
        """Step 1: a new per-sample state with the configuration and ``v``."""

    def require(self, t_s: float, state: Any) -> None:
        """Step 2: fill ``state.v_r``, ``state.contact_r``, ``state.contact_a``."""

    def sample(self, state: Any, net: Mapping[str, Any]) -> Any:
        """The graph's :class:`vdc.graph.Sample` at this state with these net forces."""

    def actuate(self, state: Any, forces: Pass) -> tuple[float, ...]:
        """Step 5: the command from the required pass."""

    def adapt(self, state: Any) -> None:
        """Step 6: the adapted parameters other than the bodies'."""

    def record(self, state: Any, forces: Pass) -> dict[str, float]:
        """Step 7: the logged values."""

    def vpfs(self, state: Any, required: Pass, actual: Pass) -> dict[str, float]:
        """The virtual power flows of the wiring's own cuts (closed chains' insides, actuators)."""

    def adapters(self) -> dict[str, ProjectionAdapter]:
        """The adapted tables other than the bodies', by name."""


class GraphVDC:
    """:class:`scenarios.protocols.Controller` of a VDC given by its :class:`Wiring` (module docstring).

    Parameters
    ----------
    wiring : Wiring
    sample_time_s : float
    """

    def __init__(self, wiring: Wiring, *, sample_time_s: float) -> None:
        self.wiring = wiring
        self.sample_time_s = float(sample_time_s)
        self._record: dict[str, float] = {}
        #: The last sample's ``(V_r, V, required pass, actual pass)`` (for
        #: :meth:`vdc.graph.Graph.power_balance`); None until a VPF sample.
        self.last_passes: tuple | None = None

    @property
    def record(self) -> dict[str, float]:
        return self._record

    def reset(self, meas: Any) -> None:
        for body in self.wiring.bodies:
            body.reset()
        self.last_passes = None
        self.wiring.reset(meas)

    def step(self, t_s: float, meas: Any) -> tuple[float, ...]:
        """One sample: the command for ``meas`` (steps 1-7 of the module docstring)."""
        w = self.wiring
        state = w.measure(t_s, meas)
        w.require(t_s, state)
        vpf = w.compute_vpf
        net_r, net_a, drive = {}, {}, {}
        for body in w.bodies:
            net_r[body.name], drive[body.name], net_a[body.name] = body.sample(state, actual=vpf)
        required = w.graph.backward(w.sample(state, net_r), state.contact_r)
        command = w.actuate(state, required)
        for body in w.bodies:
            body.update(drive[body.name])
        w.adapt(state)
        rec = w.record(state, required)
        if vpf:
            actual = w.graph.backward(w.sample(state, net_a), state.contact_a)
            self.last_passes = (state.v_r, state.v, required, actual)
            rec.update(w.vpfs(state, required, actual))
            power = w.graph.algebra.vpf
            for body in w.bodies:
                f = body.frame
                rec[f"vpf_net_{body.name}"] = power(state.v_r[f], state.v[f], net_r[body.name], net_a[body.name])
        self._record = rec
        return command

    def adapters(self) -> dict[str, ProjectionAdapter]:
        """Every adapted table by name: ``rigid_<body>`` and the wiring's (for the bounds checks)."""
        out = {f"rigid_{b.name}": b.adapter for b in self.wiring.bodies}
        out.update(self.wiring.adapters())
        return out
