"""Virtual decomposition as an oriented graph of subsystems (thesis Ch. 5; seed 001 Sec. IV; seed 002 Sec. 2).

A system's VDC is a set of subsystems (rigid objects, open chains, closed
chains, a flexible link, the actuators) connected at cutting points.  This
module holds the connection and the two passes that every VDC runs:

* **nodes** are subsystems (any object with the :class:`Subsystem`
  methods), **edges** are :class:`Cut` s, each with its frame.  The graph is
  oriented from the fixed base to the tips: every subsystem has exactly one
  cut on its base side (``Cut.tip_side`` is that subsystem) and any number on
  its tip side; a cut whose ``tip_side`` is ``None`` is the environment (a
  contact) and one whose ``base_side`` is ``None`` is the fixed base.
* **forward pass** (:meth:`Graph.forward`): from the base's velocity, each
  subsystem gives the velocities of its tip-side cuts from that of its base
  cut (eq. 3.3, seed 001 eq. 19-28, seed 002 eq. 9-11), the same code for
  the measured and the required velocities.
* **backward pass** (:meth:`Graph.backward`): from the forces at the
  environment's cuts, each subsystem gives the force at its base cut from
  those at its tip cuts and its own net force (eq. 3.18, seed 001 eq. 32,
  104-112); closed chains and actuators put their internal results
  (internal force, actuator force) in :attr:`Pass.extras`.
* **virtual power flows** (Definition 4 of seed 001, eq. 3.16):
  ``p = (V_r − V)ᵀ (F_r − F)`` at every cut (:meth:`Graph.vpfs`) and the
  generic virtual-stability bookkeeping (:meth:`Graph.power_balance`): for
  every subsystem, the power of its net-force error plus what it hands on
  at its tip cuts equals what it receives at its base cut (plus its
  actuators' terms), so that summed over the graph the internal cuts cancel
  and only the base and the environment remain (seed 001 Theorem 1, thesis
  eq. 5.182).
* **contact force from actuator forces** (:func:`contact_force_estimate`):
  the backward pass with gravity-only net forces is affine in the contact
  force; its matrix, from unit contact forces, inverts measured actuator
  forces into the contact force of seed 001 eq. 15, for any graph.

What a subsystem needs at a sample (its frames' transforms, its net force,
a joint rate, a cut's weight δ_f) comes from a per-sample object the system
builds (:class:`Sample`); the graph itself holds no numbers.  The algebra
(planar 3-tuples or spatial 6-vectors) is an :class:`Algebra`.

No MuJoCo import.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Protocol, Sequence

from vdc import planar as _pl

__all__ = ["PLANAR", "SPATIAL", "Algebra", "Cut", "Graph", "Pass", "Sample", "Subsystem",
           "contact_force_estimate", "spatial_algebra"]


@dataclass(frozen=True)
class Algebra:
    """The vector operations a graph's passes use (planar tuples or spatial arrays).

    Attributes
    ----------
    name : str
    zero : object
        The zero force/velocity.
    add, sub : callable
        ``a + b``, ``a − b``.
    scale : callable
        ``k a`` (k a float).
    transform_force : callable
        ``(^A U_B, ^B F) → ^A F`` (eq. 3.4).
    transform_velocity : callable
        ``(^A U_B, ^A V) → ^B V = ^A U_Bᵀ ^A V`` (eq. 3.3).
    vpf : callable
        ``(V_r, V, F_r, F) → (V_r − V)ᵀ (F_r − F)`` (eq. 3.16, W).
    dot : callable
        ``aᵀ b``.
    """

    name: str
    zero: Any
    add: Callable
    sub: Callable
    scale: Callable
    transform_force: Callable
    transform_velocity: Callable
    vpf: Callable
    dot: Callable


def _dot3(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


#: Planar ``(x, y, z-rotation)`` tuples with :class:`vdc.planar.PlanarTransform` (the boom, the crane).
PLANAR = Algebra("planar", (0.0, 0.0, 0.0), _pl.add, _pl.sub, _pl.scale, _pl.transform_force, _pl.transform_velocity,
                 _pl.virtual_power_flow, _dot3)


@functools.cache
def _spatial() -> Algebra:
    return spatial_algebra()


def spatial_algebra() -> Algebra:
    """Spatial 6-vectors (numpy, ``[linear, angular]``) with 6×6 ``U`` matrices (:mod:`vdc.spatial`)."""
    import numpy as np

    from vdc import spatial as sp

    return Algebra("spatial", np.zeros(6), np.add, np.subtract, lambda k, a: k * a, sp.transform_force,
                   sp.transform_velocity, sp.virtual_power_flow, lambda a, b: float(np.dot(a, b)))


def __getattr__(name: str):
    if name == "SPATIAL":  # built on first use: numpy only where a spatial graph is used
        return _spatial()
    raise AttributeError(f"module 'vdc.graph' has no attribute {name!r}")


@dataclass(frozen=True)
class Cut:
    """A cutting point: a frame shared by two subsystems (seed 001 Sec. III-A; thesis Sec. 5.1).

    Its force is the one the base-side subsystem exerts on the tip-side one,
    expressed in the cut's frame (thesis Fig. 5.2: ``^{B}F`` at a driven cut,
    ``^{T}F`` at a driving one); its velocity is the frame's.

    Attributes
    ----------
    name : str
        The cut (and its frame).
    base_side : str or None
        The subsystem on the base side; None: the fixed base.
    tip_side : str or None
        The subsystem on the tip side; None: the environment.
    """

    name: str
    base_side: str | None
    tip_side: str | None


class Sample(Protocol):
    """What the subsystems read at one sample (built by the system)."""

    def transform(self, a: str, b: str) -> Any:
        """``^A U_B`` between two frames at this sample's configuration."""

    def net(self, name: str) -> Any:
        """Net force ``^A F*`` of subsystem ``name`` (required or actual, as the pass is), in its frame."""


class Subsystem(Protocol):
    """A node of the graph: one subsystem's part of the two passes."""

    name: str

    def forward(self, graph: "Graph", sample: Sample, v_base: Any) -> dict[str, Any]:
        """Velocities of this subsystem's frames and tip-side cuts from that of its base cut."""

    def backward(self, graph: "Graph", sample: Sample, tip_forces: Mapping[str, Any]) -> tuple[Any, dict]:
        """The force at its base cut from those at its tip cuts (and the extras: internal forces, ...)."""

    def net_power(self, graph: "Graph", v_r: Mapping, v: Mapping, f_r: "Pass", f: "Pass") -> float | None:
        """``Σ (V_r − V)ᵀ (F*_r − F*)`` over its bodies plus its actuators' terms (W); None where the
        subsystem's balance is not an instantaneous identity."""


@dataclass
class Pass:
    """The result of one backward pass.

    Attributes
    ----------
    forces : dict
        Cut name → force at the cut (in its frame).
    extras : dict
        Subsystem name → what its backward step returned besides (internal
        forces, actuator forces, constraint residuals).
    """

    forces: dict = field(default_factory=dict)
    extras: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Graph:
    """Subsystems connected by cuts, oriented from the base to the tips (module docstring).

    Parameters
    ----------
    subsystems : sequence of Subsystem
        Each with a unique ``name``.
    cuts : sequence of Cut
        Every subsystem is the ``tip_side`` of exactly one cut (its base
        cut); no cycles.
    algebra : Algebra
        :data:`PLANAR` (default) or :data:`SPATIAL`.

    Raises
    ------
    ValueError
        On a repeated name, a cut naming an unknown subsystem, a subsystem
        without (or with two) base cuts, or a cycle.
    """

    subsystems: tuple
    cuts: tuple[Cut, ...]
    algebra: Algebra = PLANAR
    _order: tuple = field(init=False, repr=False, compare=False)
    _by_name: dict = field(init=False, repr=False, compare=False)
    _base_cut: dict = field(init=False, repr=False, compare=False)
    _tip_cuts: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        subs = tuple(self.subsystems)
        cuts = tuple(self.cuts)
        object.__setattr__(self, "subsystems", subs)
        object.__setattr__(self, "cuts", cuts)
        by_name: dict = {}
        for s in subs:
            if s.name in by_name:
                raise ValueError(f"subsystem name {s.name!r} is used twice")
            by_name[s.name] = s
        names = set()
        base_cut: dict[str, Cut] = {}
        tip_cuts: dict[str, list[Cut]] = {s.name: [] for s in subs}
        for c in cuts:
            if c.name in names:
                raise ValueError(f"cut name {c.name!r} is used twice")
            names.add(c.name)
            for side in (c.base_side, c.tip_side):
                if side is not None and side not in by_name:
                    raise ValueError(f"cut {c.name!r} names an unknown subsystem {side!r}; known: {sorted(by_name)}")
            if c.base_side is None and c.tip_side is None:
                raise ValueError(f"cut {c.name!r} connects nothing (base_side and tip_side are both None)")
            if c.tip_side is not None:
                if c.tip_side in base_cut:
                    raise ValueError(f"subsystem {c.tip_side!r} has two base cuts: "
                                     f"{base_cut[c.tip_side].name!r} and {c.name!r}")
                base_cut[c.tip_side] = c
            if c.base_side is not None:
                tip_cuts[c.base_side].append(c)
        missing = [s.name for s in subs if s.name not in base_cut]
        if missing:
            raise ValueError(f"subsystems without a base cut: {missing}")
        order: list[str] = []  # base to tips
        state: dict[str, int] = {}

        def visit(name: str, path: tuple) -> None:
            if state.get(name) == 2:
                return
            if state.get(name) == 1:
                raise ValueError("the cuts form a cycle: " + " -> ".join(path + (name,)))
            state[name] = 1
            parent = base_cut[name].base_side
            if parent is not None:
                visit(parent, path + (name,))
            state[name] = 2
            order.append(name)

        for s in subs:
            visit(s.name, ())
        object.__setattr__(self, "_order", tuple(order))
        object.__setattr__(self, "_by_name", by_name)
        object.__setattr__(self, "_base_cut", base_cut)
        object.__setattr__(self, "_tip_cuts", {k: tuple(v) for k, v in tip_cuts.items()})

    # ------------------------------------------------------------------ structure
    @property
    def order(self) -> tuple[str, ...]:
        """Subsystem names from the base to the tips (the forward pass's order; backward is its reverse)."""
        return self._order

    def subsystem(self, name: str):
        """The subsystem called ``name``."""
        return self._by_name[name]

    def base_cut(self, name: str) -> Cut:
        """The cut on subsystem ``name``'s base side."""
        return self._base_cut[name]

    def tip_cuts(self, name: str) -> tuple[Cut, ...]:
        """The cuts on subsystem ``name``'s tip side, in the order they were given."""
        return self._tip_cuts[name]

    @property
    def environment_cuts(self) -> tuple[Cut, ...]:
        """Cuts to the environment (``tip_side`` None)."""
        return tuple(c for c in self.cuts if c.tip_side is None)

    @property
    def base_cuts(self) -> tuple[Cut, ...]:
        """Cuts to the fixed base (``base_side`` None)."""
        return tuple(c for c in self.cuts if c.base_side is None)

    # ------------------------------------------------------------------ passes
    def forward(self, sample: Sample, base_velocities: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """Velocities of every cut and subsystem frame, base to tips.

        ``base_velocities``: cut name → velocity of each base cut (default zero, a fixed base).
        """
        zero = self.algebra.zero
        v: dict[str, Any] = {c.name: (base_velocities or {}).get(c.name, zero) for c in self.base_cuts}
        for name in self._order:
            v.update(self._by_name[name].forward(self, sample, v[self._base_cut[name].name]))
        return v

    def backward(self, sample: Sample, environment: Mapping[str, Any] | None = None) -> Pass:
        """Forces at every cut, tips to base, from the environment's forces (cut name → force; default 0)."""
        zero = self.algebra.zero
        out = Pass({c.name: (environment or {}).get(c.name, zero) for c in self.environment_cuts})
        for name in reversed(self._order):
            tips = {c.name: out.forces[c.name] for c in self._tip_cuts[name]}
            f, extras = self._by_name[name].backward(self, sample, tips)
            out.forces[self._base_cut[name].name] = f
            out.extras[name] = extras
        return out

    # ------------------------------------------------------------------ virtual power
    def vpfs(self, v_r: Mapping[str, Any], v: Mapping[str, Any], f_r: Pass, f: Pass) -> dict[str, float]:
        """``p = (V_r − V)ᵀ (F_r − F)`` at every cut (W), cut name → value."""
        vp = self.algebra.vpf
        return {c.name: vp(v_r[c.name], v[c.name], f_r.forces[c.name], f.forces[c.name]) for c in self.cuts}

    def power_balance(self, v_r: Mapping[str, Any], v: Mapping[str, Any], f_r: Pass, f: Pass) -> dict[str, float]:
        """Per subsystem: ``p_base − Σ p_tips − net_power`` (W); zero up to rounding (module docstring).

        ``net_power`` is the subsystem's :meth:`Subsystem.net_power` (its
        bodies' ``(V_r − V)ᵀ (F*_r − F*)`` and its actuators' terms); a
        subsystem whose net power is None (no instantaneous identity) is
        left out.  Summed over the graph, the internal cuts cancel: the
        power at the base cuts minus that at the environment cuts equals the
        sum of all net powers.
        """
        out = {}
        for name in self._order:
            net = self._by_name[name].net_power(self, v_r, v, f_r, f)
            if net is None:  # no instantaneous identity (a flexible link's elastic energy)
                continue
            cuts = (self._base_cut[name],) + self._tip_cuts[name]
            p = {c.name: self.algebra.vpf(v_r[c.name], v[c.name], f_r.forces[c.name], f.forces[c.name])
                 for c in cuts}
            out[name] = p[cuts[0].name] - sum(p[c.name] for c in cuts[1:]) - net
        return out

    def vpf_sum(self, v_r: Mapping[str, Any], v: Mapping[str, Any], f_r: Pass, f: Pass) -> tuple[float, float] | None:
        """The graph's virtual-power identity (seed 001 Theorem 1, thesis eq. 5.182), its two sides (W).

        ``(Σ p at the base cuts − Σ p at the environment cuts, Σ every subsystem's net power)``: the cut
        VPFs summed over the graph telescope to the base and the environment, so the two are equal up to
        rounding.  None where a subsystem has no instantaneous identity (its net power is None).
        """
        net = 0.0
        for name in self._order:
            p = self._by_name[name].net_power(self, v_r, v, f_r, f)
            if p is None:
                return None
            net += p
        vp = self.algebra.vpf
        ends = sum(vp(v_r[c.name], v[c.name], f_r.forces[c.name], f.forces[c.name]) for c in self.base_cuts)
        ends -= sum(vp(v_r[c.name], v[c.name], f_r.forces[c.name], f.forces[c.name]) for c in self.environment_cuts)
        return ends, net


def contact_force_estimate(graph: Graph, gravity: Sample, unloaded: Sample, cut: str, measured: Sequence[float],
                           actuator_forces: Callable[[Pass], Sequence[float]],
                           directions: Sequence[Any]) -> tuple[float, ...]:
    """The environment's force at ``cut`` from measured actuator forces (seed 001 eq. 15 for any graph).

    The backward pass is linear in the net forces and the contact force
    together: the actuator forces are ``G + A c`` for a contact force
    ``F = Σ c_k d_k``, with G the pass with gravity-only net forces and no
    contact, and ``A``'s columns the passes with zero net forces and the
    contact ``d_k`` (``A = J_xᵀ`` of eq. 15, found by statics alone).  ``c``
    solves ``A c = f_measured − G`` (least squares where there are more
    actuators than directions).

    Parameters
    ----------
    graph : Graph
    gravity, unloaded : Sample
        One configuration with the gravity terms as net forces, and with zero net forces.
    cut : str
        An environment cut.
    measured : sequence of float
        Measured actuator forces (e.g. ``A_a p_a − A_b p_b``, N).
    actuator_forces : callable
        ``Pass → sequence of float``: the actuator forces of a backward pass.
    directions : sequence
        Force directions at the cut, in its frame (e.g. the X and Y of {C}).

    Returns
    -------
    tuple of float
        ``c``: the force components along ``directions``, with the sign of
        the cut's force (what the base side exerts on the environment).
    """
    import numpy as np

    g0 = np.asarray(actuator_forces(graph.backward(gravity, {cut: graph.algebra.zero})), dtype=float)
    a = np.column_stack([np.asarray(actuator_forces(graph.backward(unloaded, {cut: d})), dtype=float)
                         for d in directions])
    rhs = np.asarray(measured, dtype=float) - g0
    if a.shape[0] == a.shape[1]:
        return tuple(float(x) for x in np.linalg.solve(a, rhs))
    return tuple(float(x) for x in np.linalg.lstsq(a, rhs, rcond=None)[0])
