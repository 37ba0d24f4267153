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
from systems.crane.controllers.vdc.kinematics import CraneKinematics

Vec3 = tuple[float, float, float]

#: Load distribution factors α3, α4 of eq. 63-64 / 105-106 (α3 + α4 = 1; any split works, η absorbs it).
ALPHA3 = 0.5
ALPHA4 = 0.5


@dataclass(frozen=True)
class Frame:
    """A frame in the plane: origin ``p`` (m, base axes) and angle ``phi`` (rad from X)."""

    px: float
    py: float
    phi: float


def transform(a: Frame, b: Frame) -> pl.PlanarTransform:
    """``^A U_B`` (eq. 3-4) between two frames at the current configuration."""
    c, s = math.cos(a.phi), math.sin(a.phi)
    dx, dy = b.px - a.px, b.py - a.py
    return pl.planar_transform(b.phi - a.phi, c * dx + s * dy, -s * dx + c * dy)


def body_velocity(frame: Frame, v_origin: tuple[float, float], omega: float) -> Vec3:
    """``^A V`` from the origin's velocity in base axes and the angular rate."""
    c, s = math.cos(frame.phi), math.sin(frame.phi)
    return (c * v_origin[0] + s * v_origin[1], -s * v_origin[0] + c * v_origin[1], omega)


def _point_velocity(o: tuple[float, float], v_o: tuple[float, float], w: float,
                    p: tuple[float, float]) -> tuple[float, float]:
    return (v_o[0] - w * (p[1] - o[1]), v_o[1] + w * (p[0] - o[0]))


def _add(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _sub(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _scale(k: float, a: Vec3) -> Vec3:
    return (k * a[0], k * a[1], k * a[2])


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


def chain_forces(cfg: Configuration, k: int, t_force: Vec3, barrel_net: Vec3, rod_net: Vec3) -> dict:
    """One closed chain's force resolution, eq. 104-112 (required) / 62-70 (actual), planar.

    Parameters
    ----------
    cfg : Configuration
    k : int
        1 (lift cylinder, joint 1) or 2 (jib cylinder, joint 2).
    t_force : (float, float, float)
        ``^{TO} F``: the force/moment at the chain's driving VCP (rod pin on the
        downstream object), in that frame.
    barrel_net, rod_net : (float, float, float)
        Net forces ``^{B31}F*`` and ``^{B32}F*`` of the barrel and the rod (eq. 101).

    Returns
    -------
    dict
        ``T3``, ``T4``, ``B32``, ``B3``, ``B41``, ``B4``, ``BO`` (the driven VCP's
        force, in the BO frame), ``eta`` and ``f_c`` (eq. 112, N), with the
        three constraint residuals ``residual`` (eq. 98-100, ≈ 0).
    """
    f = cfg.frames
    t = f["TO2"] if k == 2 else f["TO1"]
    b41 = f[f"B41_{k}"]
    b32 = f[f"B32_{k}"]
    b31 = f[f"B31_{k}"]
    bo = f["BO1"] if k == 2 else f["BO0"]
    u_b32_t = transform(b32, t)
    u_b3_b31 = transform(bo, b31)
    u_b3_b32 = transform(bo, b32)
    u_b31_b3 = transform(b31, bo)
    u_b41_t = transform(b41, t)
    u_b4_b41 = transform(bo, b41)

    def resolve(eta: Vec3):
        t3 = _sub(_scale(ALPHA3, t_force), eta)  # eq. 105
        t4 = _add(_scale(ALPHA4, t_force), eta)  # eq. 106
        b32f = _add(rod_net, pl.transform_force(u_b32_t, t3))  # eq. 107
        b3f = _add(pl.transform_force(u_b3_b31, barrel_net), pl.transform_force(u_b3_b32, b32f))  # eq. 108
        b41f = pl.transform_force(u_b41_t, t4)  # eq. 109 (link 41 massless)
        b4f = pl.transform_force(u_b4_b41, b41f)  # eq. 110 (link 4 massless)
        c = (t3[2], b41f[2], pl.transform_force(u_b31_b3, b3f)[2])  # eq. 98, 99, 100
        return c, (t3, t4, b32f, b3f, b41f, b4f)

    # The constraints are affine in η: solve the 3×3 system from four evaluations.
    c0, _ = resolve((0.0, 0.0, 0.0))
    cols = []
    for e in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)):
        ce, _ = resolve(e)
        cols.append((ce[0] - c0[0], ce[1] - c0[1], ce[2] - c0[2]))
    eta = _solve3(cols, (-c0[0], -c0[1], -c0[2]))
    c, (t3, t4, b32f, b3f, b41f, b4f) = resolve(eta)
    return {"T3": t3, "T4": t4, "B32": b32f, "B3": b3f, "B41": b41f, "B4": b4f, "BO": _add(b3f, b4f),
            "eta": eta, "f_c": b32f[0], "residual": c}  # eq. 111, 112


def _solve3(cols, rhs) -> Vec3:
    """Solve ``A x = rhs`` with A given by its columns (Cramer's rule, 3×3)."""
    (a11, a21, a31), (a12, a22, a32), (a13, a23, a33) = cols
    det = (a11 * (a22 * a33 - a23 * a32) - a12 * (a21 * a33 - a23 * a31) + a13 * (a21 * a32 - a22 * a31))
    if abs(det) < 1e-12:
        raise FloatingPointError("closed-chain constraints are singular (a triangle is degenerate)")
    b1, b2, b3 = rhs
    x1 = (b1 * (a22 * a33 - a23 * a32) - a12 * (b2 * a33 - a23 * b3) + a13 * (b2 * a32 - a22 * b3)) / det
    x2 = (a11 * (b2 * a33 - a23 * b3) - b1 * (a21 * a33 - a23 * a31) + a13 * (a21 * b3 - b2 * a31)) / det
    x3 = (a11 * (a22 * b3 - b2 * a32) - a12 * (a21 * b3 - b2 * a31) + b1 * (a21 * a32 - a22 * a31)) / det
    return (x1, x2, x3)


def backward(cfg: Configuration, net: dict[str, Vec3], contact_g: Vec3, delta_f: float) -> dict:
    """The whole backward recursion from {G} to the base (eq. 32, 104-112, then object 1 and chain 1).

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
        ``TO2``, ``chain2`` (:func:`chain_forces`), ``TO1``, ``chain1``, ``f_c`` = (f_c1, f_c2).
    """
    f = cfg.frames
    # eq. 32: O2F* = O2U_TO2 TO2F − δf O2U_G GF  →  TO2F = (O2U_TO2)⁻¹ (O2F* + δf O2U_G GF).
    o2 = _add(net["object2"], _scale(delta_f, pl.transform_force(transform(f["O2"], f["G"]), contact_g)))
    to2 = pl.transform_force(transform(f["TO2"], f["O2"]), o2)
    ch2 = chain_forces(cfg, 2, to2, net["barrel2"], net["rod2"])
    # Object 1: O1F* = O1U_TO1 TO1F − O1U_BO1 BO1F (BO1F is what the boom exerts on chain 2).
    o1 = _add(net["object1"], pl.transform_force(transform(f["O1"], f["BO1"]), ch2["BO"]))
    to1 = pl.transform_force(transform(f["TO1"], f["O1"]), o1)
    ch1 = chain_forces(cfg, 1, to1, net["barrel1"], net["rod1"])
    return {"TO2": to2, "chain2": ch2, "TO1": to1, "chain1": ch1, "f_c": (ch1["f_c"], ch2["f_c"]),
            "O2_contact": contact_g}


def vpfs(vr: dict, v: dict, fr: dict, fa: dict) -> dict[str, float]:
    """Virtual power flows (Definition 4, eq. 10) at every cutting point of the decomposition.

    ``p_A = (^A V_r − ^A V)ᵀ (^A F_r − ^A F)`` at G, TO2, T3, T4, B3, B4, BO1
    (chain 2), TO1 and chain 1's (T3, T4, B3, B4, BO0), plus the actuator terms
    ``(ẋ_r − ẋ)(f_cr − f_c)`` of Lemma 2 (eq. 130).
    """
    out: dict[str, float] = {}
    vp = pl.virtual_power_flow
    out["vpf_g"] = vp(vr["G"], v["G"], fr["O2_contact"], fa["O2_contact"])
    for k, t, bo in ((2, "TO2", "BO1"), (1, "TO1", "BO0")):
        ch_r, ch = fr[f"chain{k}"], fa[f"chain{k}"]
        out[f"vpf_{t.lower()}"] = vp(vr[t], v[t], fr[t], fa[t])
        out[f"vpf_t3_{k}"] = vp(vr[t], v[t], ch_r["T3"], ch["T3"])
        out[f"vpf_t4_{k}"] = vp(vr[t], v[t], ch_r["T4"], ch["T4"])
        out[f"vpf_b3_{k}"] = vp(vr[bo], v[bo], ch_r["B3"], ch["B3"])
        out[f"vpf_b4_{k}"] = vp(vr[bo], v[bo], ch_r["B4"], ch["B4"])
        out[f"vpf_{bo.lower()}"] = vp(vr[bo], v[bo], ch_r["BO"], ch["BO"])
        out[f"vpf_act_{k}"] = (vr[f"xdot{k}"][0] - v[f"xdot{k}"][0]) * (ch_r["f_c"] - ch["f_c"])
    return out
