"""A closed chain of one actuated prismatic and one unactuated revolute open chain (seed 001 Sec. IV-B).

The triangle of a hydraulic cylinder between two bodies (seed 001 Fig. 3;
thesis Sec. 5.4 for the same structure): between the chain's base cut
``{BO}`` (on the upstream body) and its tip cut ``{TO}`` (on the downstream
one),

* open chain 3: the barrel (frame ``{B31}`` at its pin on the upstream
  body, x along the cylinder) and the rod (``{B32}`` at its eye, same
  axes), joined by the actuated prismatic joint;
* open chain 4: the link on the upstream body from ``{BO}`` to the joint
  and the link on the downstream body from the joint ``{B41}`` to
  ``{TO}``, joined by the unactuated revolute joint.

Backward (eq. 104-112 required, 62-70 actual): the force at ``{TO}`` is
split ``T3 = α3 F − η``, ``T4 = α4 F + η`` (eq. 105-106) with the internal
force η solved from the three zero-torque constraints (the rod's eye, the
revolute joint and the barrel's pin carry no moment, eq. 98-100; affine in
η, solved exactly from four evaluations), then carried down each open
chain with the barrel's and the rod's net forces (eq. 107-110; the two
links are massless: their mass belongs to the bodies they are fixed to)
and summed at ``{BO}`` (eq. 111).  The piston force is ``f_c = ^{B32}F_x``
(eq. 112).

Forward (eq. 49-57 in the plane): the downstream body turns about the
joint at the sample's joint rate; the barrel turns at the rate the pins'
relative velocity gives, ``ω_c = Δv_⊥ / L``, and the rod slides along it
at ``ẋ = Δv_∥`` (eq. 48-50).

Virtual power (Lemma 2 of seed 001, eq. 130): ``p_BO − p_TO = Σ (V_r −
V)ᵀ (F*_r − F*)`` over the barrel and the rod ``− (ẋ_r − ẋ)(f_cr − f_c)``;
the revolute joint adds nothing (its torque is zero in both passes).

Planar only (the cylinders of the boom and the crane move in a plane).
"""

from __future__ import annotations

from dataclasses import dataclass

from vdc.planar import add as _add, scale as _scale, sub as _sub, transform_force

__all__ = ["TriangleChain", "solve3", "triangle_forces"]


def solve3(cols, rhs):
    """Solve ``A x = rhs`` with A given by its columns (Cramer's rule, 3×3).

    Raises FloatingPointError where ``|det A| < 1e-12`` (a degenerate triangle).
    """
    (a11, a21, a31), (a12, a22, a32), (a13, a23, a33) = cols
    det = (a11 * (a22 * a33 - a23 * a32) - a12 * (a21 * a33 - a23 * a31) + a13 * (a21 * a32 - a22 * a31))
    if abs(det) < 1e-12:
        raise FloatingPointError("closed-chain constraints are singular (a triangle is degenerate)")
    b1, b2, b3 = rhs
    x1 = (b1 * (a22 * a33 - a23 * a32) - a12 * (b2 * a33 - a23 * b3) + a13 * (b2 * a32 - a22 * b3)) / det
    x2 = (a11 * (b2 * a33 - a23 * b3) - b1 * (a21 * a33 - a23 * a31) + a13 * (a21 * b3 - b2 * a31)) / det
    x3 = (a11 * (a22 * b3 - b2 * a32) - a12 * (a21 * b3 - b2 * a31) + b1 * (a21 * a32 - a22 * a31)) / det
    return (x1, x2, x3)


def triangle_forces(u_b32_t, u_b3_b31, u_b3_b32, u_b31_b3, u_b41_t, u_b4_b41, t_force, barrel_net, rod_net,
                    alpha3=0.5, alpha4=0.5):
    """The closed chain's force resolution (module docstring; seed 001 eq. 104-112 / 62-70), planar.

    Parameters
    ----------
    u_b32_t, u_b3_b31, u_b3_b32, u_b31_b3, u_b41_t, u_b4_b41 : PlanarTransform
        ``^{B32}U_T``, ``^{B3}U_{B31}``, ``^{B3}U_{B32}``, ``^{B31}U_{B3}``, ``^{B41}U_T``, ``^{B4}U_{B41}``
        (``{B3} = {B4} = {BO}``, ``{T} = {T3} = {T4} = {TO}``).
    t_force : (float, float, float)
        ``^{TO}F``: what the chain exerts on the downstream body at its tip cut (N, N, N m).
    barrel_net, rod_net : (float, float, float)
        ``^{B31}F*``, ``^{B32}F*`` (eq. 101).
    alpha3, alpha4 : float
        Load distribution factors of eq. 105-106 (α3 + α4 = 1; η absorbs the split).

    Returns
    -------
    dict
        ``T3``, ``T4``, ``B32``, ``B3``, ``B41``, ``B4``, ``BO`` (= B3 + B4,
        eq. 111), ``eta``, ``f_c`` (eq. 112, N) and the three constraint
        residuals ``residual`` (eq. 98-100, ≈ 0).
    """

    def resolve(eta):
        t3 = _sub(_scale(alpha3, t_force), eta)  # eq. 105
        t4 = _add(_scale(alpha4, t_force), eta)  # eq. 106
        b32f = _add(rod_net, transform_force(u_b32_t, t3))  # eq. 107
        b3f = _add(transform_force(u_b3_b31, barrel_net), transform_force(u_b3_b32, b32f))  # eq. 108
        b41f = transform_force(u_b41_t, t4)  # eq. 109 (massless link)
        b4f = transform_force(u_b4_b41, b41f)  # eq. 110 (massless link)
        c = (t3[2], b41f[2], transform_force(u_b31_b3, b3f)[2])  # eq. 98, 99, 100
        return c, (t3, t4, b32f, b3f, b41f, b4f)

    # The constraints are affine in η: solve the 3×3 system from four evaluations.
    c0, _ = resolve((0.0, 0.0, 0.0))
    cols = []
    for e in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)):
        ce, _ = resolve(e)
        cols.append((ce[0] - c0[0], ce[1] - c0[1], ce[2] - c0[2]))
    eta = solve3(cols, (-c0[0], -c0[1], -c0[2]))
    c, (t3, t4, b32f, b3f, b41f, b4f) = resolve(eta)
    return {"T3": t3, "T4": t4, "B32": b32f, "B3": b3f, "B41": b41f, "B4": b4f, "BO": _add(b3f, b4f),
            "eta": eta, "f_c": b32f[0], "residual": c}  # eq. 111, 112


@dataclass(frozen=True)
class TriangleChain:
    """The closed chain as a node of a :class:`vdc.graph.Graph` (module docstring).

    Its base cut is ``{BO}``, its one tip cut ``{TO}``.

    Attributes
    ----------
    name : str
        The subsystem; ``sample.joint_rate(name)`` is the revolute joint's rate (rad/s).
    joint : str
        ``{B41}``: the revolute joint's frame on the downstream link.
    barrel, rod : str
        ``{B31}``, ``{B32}``: the barrel's and the rod's frames.
    barrel_body, rod_body : str
        Their names for ``sample.net``.
    stroke_rate : str
        The key under which the forward pass reports ``ẋ`` (as ``(ẋ, 0, 0)``).
    alpha3, alpha4 : float
        eq. 105-106.
    """

    name: str
    joint: str
    barrel: str
    rod: str
    barrel_body: str
    rod_body: str
    stroke_rate: str
    alpha3: float = 0.5
    alpha4: float = 0.5

    def _cuts(self, graph):
        (tip,) = graph.tip_cuts(self.name)
        return graph.base_cut(self.name).name, tip.name

    def forward(self, graph, sample, v_base):
        tv = graph.algebra.transform_velocity
        bo, to = self._cuts(graph)
        w = sample.joint_rate(self.name)
        v_joint_base = tv(sample.transform(bo, self.joint), v_base)  # the joint on the upstream link
        v_joint = (v_joint_base[0], v_joint_base[1], v_joint_base[2] + w)
        v_to = tv(sample.transform(self.joint, to), v_joint)
        # The pins' velocities in the cylinder's axes: the barrel's pin moves with the upstream body, the rod's
        # eye with the downstream one (eq. 49-50).
        v_pin = tv(sample.transform(bo, self.barrel), v_base)
        c, s, _, _ = sample.transform(self.barrel, to)
        v_eye = (c * v_to[0] - s * v_to[1], s * v_to[0] + c * v_to[1])
        length = sample.transform(self.barrel, self.rod)[2]
        dvx, dvy = v_eye[0] - v_pin[0], v_eye[1] - v_pin[1]
        wc = dvy / length
        return {self.joint: v_joint, to: v_to, self.barrel: (v_pin[0], v_pin[1], wc),
                self.rod: (v_eye[0], v_eye[1], wc), self.stroke_rate: (dvx, 0.0, 0.0)}

    def backward(self, graph, sample, tip_forces):
        bo, to = self._cuts(graph)
        tr = sample.transform
        out = triangle_forces(tr(self.rod, to), tr(bo, self.barrel), tr(bo, self.rod), tr(self.barrel, bo),
                              tr(self.joint, to), tr(bo, self.joint), tip_forces[to], sample.net(self.barrel_body),
                              sample.net(self.rod_body), self.alpha3, self.alpha4)
        out["barrel_net"] = sample.net(self.barrel_body)
        out["rod_net"] = sample.net(self.rod_body)
        return out["BO"], out

    def net_power(self, graph, v_r, v, f_r, f):
        vp = graph.algebra.vpf
        er, ea = f_r.extras[self.name], f.extras[self.name]
        bodies = (vp(v_r[self.barrel], v[self.barrel], er["barrel_net"], ea["barrel_net"])
                  + vp(v_r[self.rod], v[self.rod], er["rod_net"], ea["rod_net"]))
        return bodies - (v_r[self.stroke_rate][0] - v[self.stroke_rate][0]) * (er["f_c"] - ea["f_c"])


