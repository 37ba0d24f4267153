"""Frames, velocities and the backward force recursion of the crane's VDC (seed 001 Sec. IV-B, IV-C).

Virtual decomposition (Fig. 2-3), planar: object 2 (jib + payload, in
contact at {G}), closed chain 2 (the jib cylinder: actuated prismatic open
chain 3 = barrel link 31 + rod link 32, unactuated revolute open chain 4 =
link 4 on the boom + link 41 on the jib about joint 2), object 1 (the boom),
closed chain 1 (the lift cylinder, the same structure about joint 1), and
object 0 (the base).

Planar reduction.  Every 6-vector of the paper lives in the vertical plane:
``V = (v_x, v_y, ω)``, ``F = (f_x, f_y, m)`` in the frame's own axes
(:mod:`vdc.planar`), and the 13-parameter vector θ_A of eq. 6 reduces to the
planar 6 of :func:`vdc.planar.theta_vector` (m, m r_x, m r_y, m r_x², m r_y²,
I_zz); the regressor is :func:`vdc.planar.regressor` (rows f_x, f_y, m_z of
Y_A).  Links 4 and 41 of each closed chain are the parts of the boom/jib
between the joint and the pins: their mass is in the objects, so they are
massless here (Y θ = 0 in eq. 101 for them) and eq. 109-110 are pure
transformations.

Frames (all attached at the current configuration):

* ``O2``: jib frame at joint 2, x along the jib; ``G``: the foot centre,
  axes of {C} (= base axes, eq. 18: {C} aligned with {B}); ``TO2 = T3 = T4``:
  the jib-cylinder rod eye pin on the jib (jib axes); ``B41``: joint 2 on
  link 41 (jib axes).
* ``B32``: rod 2 at its eye, x along the cylinder; ``B31``: barrel 2 at its pin,
  x along the cylinder; ``BO1 = B3 = B4``: the barrel-2 pin on the boom (boom axes).
* ``O1``: boom frame at joint 1; ``TO1``: the lift cylinder's rod-eye pin on the
  boom (boom axes), and chain 1 as chain 2 with ``BO0`` the barrel-1 pin on the base.

:func:`chain_forces` is eq. 104-112 (and 62-70 for the actual forces): the
required force at the driving VCP split into the two open chains with the
internal force η solved from the three zero-torque constraints eq. 98-100
(58-60), giving the piston force f_cr (eq. 112) and the driven VCP's force.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from vdc import planar as pl
from vdc.graph import Cut, Graph
from vdc.subsystems.rigid_object import RigidObject
from vdc.subsystems.triangle import TriangleChain
from systems.crane.controllers.vdc.kinematics import CraneKinematics

Vec3 = tuple[float, float, float]

#: Load distribution factors α3, α4 of eq. 63-64 / 105-106 (α3 + α4 = 1; any split works, η absorbs it).
ALPHA3 = 0.5
ALPHA4 = 0.5


#: A frame in the plane (origin in base axes, angle from X).
Frame = pl.PlanarFrame
#: ``^A U_B`` (eq. 3-4) between two frames at the current configuration.
transform = pl.frame_transform


def body_velocity(frame: Frame, v_origin: tuple[float, float], omega: float) -> Vec3:
    """``^A V`` from the origin's velocity in base axes and the angular rate."""
    c, s = math.cos(frame.phi), math.sin(frame.phi)
    return (c * v_origin[0] + s * v_origin[1], -s * v_origin[0] + c * v_origin[1], omega)


def _point_velocity(o: tuple[float, float], v_o: tuple[float, float], w: float,
                    p: tuple[float, float]) -> tuple[float, float]:
    return (v_o[0] - w * (p[1] - o[1]), v_o[1] + w * (p[0] - o[0]))


#: Names of the rigid bodies with dynamics (eq. 29 / 101), in a fixed order.
BODIES = ("object2", "barrel2", "rod2", "object1", "barrel1", "rod1")


@dataclass(frozen=True)
class Configuration:
    """All frames at one configuration (q1, q2)."""

    frames: dict
    levers: tuple[float, float]
    strokes: tuple[float, float]
    lengths: tuple[float, float]

    @classmethod
    def at(cls, kin: CraneKinematics, q1: float, q2: float) -> "Configuration":
        p = kin.points(q1, q2)
        a_boom, a_jib = q1, q1 + q2
        phi1 = math.atan2(p["cyl1_boom"][1] - p["cyl1_base"][1], p["cyl1_boom"][0] - p["cyl1_base"][0])
        phi2 = math.atan2(p["cyl2_jib"][1] - p["cyl2_boom"][1], p["cyl2_jib"][0] - p["cyl2_boom"][0])
        f = {
            "O2": Frame(p["j2"][0], p["j2"][1], a_jib),
            "G": Frame(p["foot"][0], p["foot"][1], 0.0),
            "TO2": Frame(p["cyl2_jib"][0], p["cyl2_jib"][1], a_jib),
            "B41_2": Frame(p["j2"][0], p["j2"][1], a_jib),
            "B32_2": Frame(p["cyl2_jib"][0], p["cyl2_jib"][1], phi2),
            "B31_2": Frame(p["cyl2_boom"][0], p["cyl2_boom"][1], phi2),
            "BO1": Frame(p["cyl2_boom"][0], p["cyl2_boom"][1], a_boom),
            "O1": Frame(0.0, 0.0, a_boom),
            "TO1": Frame(p["cyl1_boom"][0], p["cyl1_boom"][1], a_boom),
            "B41_1": Frame(0.0, 0.0, a_boom),
            "B32_1": Frame(p["cyl1_boom"][0], p["cyl1_boom"][1], phi1),
            "B31_1": Frame(p["cyl1_base"][0], p["cyl1_base"][1], phi1),
            "BO0": Frame(p["cyl1_base"][0], p["cyl1_base"][1], 0.0),
        }
        x = kin.strokes(q1, q2)
        lengths = (x[0] + kin.tri1.x30_m, x[1] + kin.tri2.x30_m)
        return cls(f, kin.levers(q1, q2), x, lengths)

    def velocities(self, qd1: float, qd2: float) -> dict[str, Vec3]:
        """Frame velocities (eq. 51-57 and 19, 28) for the joint rates (q̇1, q̇2).

        Uses the triangle relations (ẋ_i = lever_i q̇_i, eq. 48) and the
        barrel rate from the two pins' velocities (eq. 49-50 in the plane).
        """
        f = self.frames
        w1, w2 = qd1, qd1 + qd2
        o = (0.0, 0.0)
        j2 = (f["O2"].px, f["O2"].py)
        v_j2 = _point_velocity(o, (0.0, 0.0), w1, j2)

        def on_boom(fr: Frame):
            return _point_velocity(o, (0.0, 0.0), w1, (fr.px, fr.py))

        def on_jib(fr: Frame):
            return _point_velocity(j2, v_j2, w2, (fr.px, fr.py))

        out: dict[str, Vec3] = {}
        out["O2"] = body_velocity(f["O2"], v_j2, w2)
        out["G"] = body_velocity(f["G"], on_jib(f["G"]), w2)
        out["TO2"] = body_velocity(f["TO2"], on_jib(f["TO2"]), w2)
        out["B41_2"] = body_velocity(f["B41_2"], v_j2, w2)
        out["O1"] = body_velocity(f["O1"], (0.0, 0.0), w1)
        out["TO1"] = body_velocity(f["TO1"], on_boom(f["TO1"]), w1)
        out["B41_1"] = body_velocity(f["B41_1"], (0.0, 0.0), w1)
        out["BO1"] = body_velocity(f["BO1"], on_boom(f["BO1"]), w1)
        out["BO0"] = (0.0, 0.0, 0.0)
        for k, (up, v_up, dn, v_dn, xd) in enumerate((
            ("B31_1", (0.0, 0.0), "B32_1", on_boom(f["B32_1"]), self.levers[0] * qd1),
            ("B31_2", on_boom(f["B31_2"]), "B32_2", on_jib(f["B32_2"]), self.levers[1] * qd2),
        ), start=1):
            a, b = f[up], f[dn]
            length = self.lengths[k - 1]
            ex, ey = math.cos(a.phi), math.sin(a.phi)
            dvx, dvy = v_dn[0] - v_up[0], v_dn[1] - v_up[1]
            wc = (ex * dvy - ey * dvx) / length  # eq. 49-50: the barrel's rate from the pins
            out[up] = body_velocity(a, v_up, wc)
            out[dn] = body_velocity(b, v_dn, wc)
            out[f"xdot{k}"] = (xd, 0.0, 0.0)
        return out


#: Which frame each rigid body's dynamics (eq. 5 / 101) is written in.
BODY_FRAMES = {"object2": "O2", "barrel2": "B31_2", "rod2": "B32_2", "object1": "O1", "barrel1": "B31_1",
               "rod1": "B32_1"}


#: The crane's virtual decomposition (Fig. 2-3) as a graph: chain 1 on the base, the boom, chain 2, the jib
#: with the payload, the contact at {G}.
GRAPH = Graph(
    subsystems=(
        TriangleChain("chain1", joint="B41_1", barrel="B31_1", rod="B32_1", barrel_body="barrel1", rod_body="rod1",
                      stroke_rate="xdot1", alpha3=ALPHA3, alpha4=ALPHA4),
        RigidObject("object1", "O1"),
        TriangleChain("chain2", joint="B41_2", barrel="B31_2", rod="B32_2", barrel_body="barrel2", rod_body="rod2",
                      stroke_rate="xdot2", alpha3=ALPHA3, alpha4=ALPHA4),
        RigidObject("object2", "O2"),
    ),
    cuts=(Cut("BO0", None, "chain1"), Cut("TO1", "chain1", "object1"), Cut("BO1", "object1", "chain2"),
          Cut("TO2", "chain2", "object2"), Cut("G", "object2", None)),
)


class CraneSample:
    """One pass's inputs to :data:`GRAPH` (:class:`vdc.graph.Sample`).

    Parameters
    ----------
    cfg : Configuration
    net : dict
        Net force of every body in :data:`BODIES`, in its frame (eq. 29/101 or 20/61).
    delta_f : float
        δ_f of eq. 22, the weight of the contact cut {G}.
    joint_rates : (float, float)
        (q̇1, q̇2) for the forward pass (rad/s).
    """

    __slots__ = ("frames", "_net", "delta_f", "joint_rates")

    def __init__(self, cfg: Configuration, net: dict, delta_f: float = 1.0,
                 joint_rates: tuple[float, float] = (0.0, 0.0)) -> None:
        self.frames = cfg.frames
        self._net = net
        self.delta_f = delta_f
        self.joint_rates = joint_rates

    def transform(self, a: str, b: str) -> pl.PlanarTransform:
        return transform(self.frames[a], self.frames[b])

    def net(self, name: str):
        return self._net[name]

    def weight(self, cut: str) -> float:
        return self.delta_f if cut == "G" else 1.0

    def joint_rate(self, name: str) -> float:
        return self.joint_rates[0] if name == "chain1" else self.joint_rates[1]


def chain_forces(cfg: Configuration, k: int, t_force: Vec3, barrel_net: Vec3, rod_net: Vec3) -> dict:
    """Closed chain ``k``'s force resolution alone (eq. 104-112 / 62-70; :func:`vdc.subsystems.triangle.triangle_forces`)."""
    sample = CraneSample(cfg, {f"barrel{k}": barrel_net, f"rod{k}": rod_net})
    _, out = GRAPH.subsystem(f"chain{k}").backward(GRAPH, sample, {"TO2" if k == 2 else "TO1": t_force})
    return out


def backward(cfg: Configuration, net: dict[str, Vec3], contact_g: Vec3, delta_f: float) -> dict:
    """The whole backward recursion from {G} to the base (eq. 32, 104-112, then object 1 and chain 1).

    :meth:`vdc.graph.Graph.backward` of :data:`GRAPH`.

    Parameters
    ----------
    net : dict
        Net force/moment of every body in :data:`BODIES`, in its frame (eq. 29/101 or 20/61).
    contact_g : (float, float, float)
        ``^G F``: force the end effector exerts on the environment, in {G} (= {C}) axes (eq. 26/37).
    delta_f : float
        δ_f of eq. 22 (0 free space, 1 constrained motion).

    Returns
    -------
    dict
        ``TO2``, ``chain2`` (:func:`chain_forces`), ``TO1``, ``chain1``, ``f_c`` = (f_c1, f_c2), and
        ``pass`` (the :class:`vdc.graph.Pass`).
    """
    p = GRAPH.backward(CraneSample(cfg, net, delta_f), {"G": contact_g})
    ch1, ch2 = p.extras["chain1"], p.extras["chain2"]
    return {"TO2": p.forces["TO2"], "chain2": ch2, "TO1": p.forces["TO1"], "chain1": ch1,
            "f_c": (ch1["f_c"], ch2["f_c"]), "O2_contact": contact_g, "pass": p}


def vpfs(vr: dict, v: dict, fr, fa) -> dict[str, float]:
    """Virtual power flows (Definition 4, eq. 10) at every cutting point of the decomposition.

    ``fr``, ``fa``: the required and actual :class:`vdc.graph.Pass` of :data:`GRAPH`.
    ``p_A = (^A V_r − ^A V)ᵀ (^A F_r − ^A F)`` at G, TO2, T3, T4, B3, B4, BO1
    (chain 2), TO1 and chain 1's (T3, T4, B3, B4, BO0), plus the actuator terms
    ``(ẋ_r − ẋ)(f_cr − f_c)`` of Lemma 2 (eq. 130).
    """
    cut = GRAPH.vpfs(vr, v, fr, fa)  # the five cuts of the graph
    out: dict[str, float] = {"vpf_g": cut["G"]}
    vp = pl.virtual_power_flow
    for k, t, bo in ((2, "TO2", "BO1"), (1, "TO1", "BO0")):
        ch_r, ch = fr.extras[f"chain{k}"], fa.extras[f"chain{k}"]  # inside each closed chain (eq. 143-144)
        out[f"vpf_{t.lower()}"] = cut[t]
        out[f"vpf_t3_{k}"] = vp(vr[t], v[t], ch_r["T3"], ch["T3"])
        out[f"vpf_t4_{k}"] = vp(vr[t], v[t], ch_r["T4"], ch["T4"])
        out[f"vpf_b3_{k}"] = vp(vr[bo], v[bo], ch_r["B3"], ch["B3"])
        out[f"vpf_b4_{k}"] = vp(vr[bo], v[bo], ch_r["B4"], ch["B4"])
        out[f"vpf_{bo.lower()}"] = cut[bo]
        out[f"vpf_act_{k}"] = (vr[f"xdot{k}"][0] - v[f"xdot{k}"][0]) * (ch_r["f_c"] - ch["f_c"])
    return out
