"""The generic pieces a VDC is assembled from (vdc.assembly, PlanarBodyLaw, the filters, the 2×2 solves), each
against an analytic result: a body in steady rotation about a pivot (centripetal force and gravity by hand),
the α-β filter on a ramp, the first-order lag at its sample instants, Cramer against LU, and a one-body graph
run by GraphVDC against its statics."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from vdc import planar as pl
from vdc.adaptation import AdaptedParameter, ProjectionAdapter
from vdc.assembly import GraphVDC
from vdc.filters import AlphaBetaFilter, FirstOrderLag
from vdc.graph import Cut, Graph
from vdc.rigid import RigidBodyParams
from vdc.subsystems.contact import planar_hybrid_velocity
from vdc.subsystems.rigid_object import PlanarBodyLaw, RigidObject

G = pl.G_MAGNITUDE


def _adapter(theta, *, rho=1.0, dt=0.01, enabled=True):
    names = ("m", "m_rx", "m_ry", "m_rx2", "m_ry2", "izz")
    return ProjectionAdapter(tuple(AdaptedParameter(n, "-", v, v - 10.0, v + 10.0, rho) for n, v in zip(names, theta)),
                             sample_time_s=dt, enabled=enabled)


def test_body_law_in_steady_rotation_about_a_pivot_is_centripetal_force_plus_gravity():
    """A body turning at constant ω about a pivot a distance d behind its frame origin (frame x along the radius):
    in its own frame V = (0, ω d, ω) is constant, so F* = m (−ω² R_c + ^A g) with R_c the pivot → CoM vector, and
    the moment about the origin r_c × F*/m·m (I_zz ω̇ = 0)."""
    m, rx, ry, izz, d, w = 12.0, 0.4, -0.07, 0.9, 0.3, 1.7
    body = RigidBodyParams(mass_kg=m, com_x_m=rx, com_y_m=ry, izz_kg_m2=izz)
    dt = 0.002
    law = PlanarBodyLaw("b", "A", _adapter(pl.theta_vector(body), enabled=False), k_gain=500.0,
                        accel_filter_s=0.01, sample_time_s=dt)
    v = (0.0, w * d, w)
    worst = 0.0
    for k in range(200):
        phi = 0.2 + w * k * dt
        net_r, _, net_a = law.net_forces(phi, v, v)
        ga = (G * math.sin(phi), G * math.cos(phi))  # ^A R_I (0, g): the support force per kg, frame axes
        ax, ay = -w * w * (d + rx) + ga[0], -w * w * ry + ga[1]
        expect = (m * ax, m * ay, m * (rx * ay - ry * ax))
        worst = max(worst, max(abs(a - b) for a, b in zip(net_r, expect)), max(abs(a - b) for a, b in zip(net_a, expect)))
    assert worst < 1e-13, worst  # measured 1.4e-14 N (about 120 N of force)


def test_body_law_velocity_error_and_adaptation_drive():
    """``F*_r − Y θ̂(V_r) = K (V_r − V)`` and ``s = Yᵀ (V_r − V)``: the drive's power θᵀ s equals the error's
    power against Y θ, and one projection step moves θ̂ by ρ s h (inside the bounds)."""
    rng = np.random.default_rng(3)
    theta = (5.0, 0.5, 0.1, 0.06, 0.01, 0.3)
    dt, k, rho = 0.003, 200.0, 0.5
    law = PlanarBodyLaw("b", "A", _adapter(theta, rho=rho, dt=dt), k_gain=k, accel_filter_s=0.01, sample_time_s=dt)
    v = tuple(rng.normal(0, 0.3, 3))
    vr = tuple(x + e for x, e in zip(v, rng.normal(0, 0.01, 3)))
    net_r, s, _ = law.net_forces(0.4, vr, v)
    y = pl.regressor((0.0, 0.0, 0.0), v[2], vr, pl.gravity_in_frame(0.4))
    yth = [sum(a * b for a, b in zip(row, theta)) for row in y]
    err = [a - b for a, b in zip(vr, v)]
    assert net_r == pytest.approx([yth[i] + k * err[i] for i in range(3)], rel=1e-14)
    assert sum(a * b for a, b in zip(s, theta)) == pytest.approx(sum(a * b for a, b in zip(err, yth)), rel=1e-12)
    law.update(s)
    assert law.adapter.values == pytest.approx([t + rho * si * dt for t, si in zip(theta, s)], rel=1e-14)


def test_alpha_beta_filter_tracks_a_ramp_without_error():
    f = AlphaBetaFilter(20.0, 0.003)
    f.reset(0.1)
    for k in range(1, 400):
        x, v = f.step(0.1 + 0.25 * k * 0.003)
    assert v == pytest.approx(0.25, rel=1e-9) and x == pytest.approx(0.1 + 0.25 * 399 * 0.003, abs=1e-12)
    with pytest.raises(ValueError, match="bandwidth_hz"):
        AlphaBetaFilter(-1.0, 0.003)


def test_first_order_lag_is_exact_at_the_samples_of_a_step():
    f = FirstOrderLag(10.0, 0.003)
    f.reset(0.0)
    got = [f.update(2.0) for _ in range(100)]
    t = 0.003 * np.arange(1, 101)
    assert np.max(np.abs(np.array(got) - 2.0 * (1 - np.exp(-10.0 * t)))) < 1e-13


def test_cramer_solves_against_lu():
    rng = np.random.default_rng(7)
    for _ in range(50):
        a = rng.normal(size=(2, 2)) + 2 * np.eye(2)
        b = rng.normal(size=2)
        at = tuple(map(tuple, a))
        assert pl.solve2(at, tuple(b)) == pytest.approx(np.linalg.solve(a, b), rel=1e-12, abs=1e-14)
        assert pl.solve2_transposed(at, tuple(b)) == pytest.approx(np.linalg.solve(a.T, b), rel=1e-12, abs=1e-14)


def test_planar_hybrid_velocity_switches_between_force_and_position_control():
    kw = dict(lambda_chi=5.0, a_f=2e-4)
    assert planar_hybrid_velocity(1.0, 0.2, 0.1, 0.19, -800.0, -700.0, 9.0, 9.0, 9.0, **kw) == \
        pytest.approx((0.1 + 5.0 * 0.01, 2e-4 * -100.0))
    assert planar_hybrid_velocity(0.0, 0.2, 0.1, 0.19, -800.0, -700.0, 0.3, 0.02, 0.28, **kw) == \
        pytest.approx((0.15, 0.02 + 5.0 * 0.02))


@dataclass
class _State:
    v: dict
    v_r: dict
    angles: dict
    contact_r: dict
    contact_a: dict


class _PendulumWiring:
    """A rigid pendulum on a joint at the base cut: the command is the base cut's moment."""

    def __init__(self, law):
        self.graph = Graph(subsystems=(RigidObject("link", "L"),), cuts=(Cut("J", None, "link"), Cut("tip", "link", None)))
        self.bodies = (law,)
        self.compute_vpf = True
        self.q = 0.0

    def reset(self, meas):
        pass

    def measure(self, t_s, meas):
        q, qd = meas
        self.q = q
        return _State({"L": (0.0, 0.0, qd), "J": (0.0, 0.0, qd), "tip": (0.0, 0.0, qd)}, {}, {"L": q}, {}, {})

    def require(self, t_s, s):
        w = s.v["L"][2] + 0.1
        s.v_r = {"L": (0.0, 0.0, w), "J": (0.0, 0.0, w), "tip": (0.0, 0.0, w)}
        s.contact_r = s.contact_a = {"tip": (0.0, 0.0, 0.0)}

    def sample(self, s, net):
        wiring = self

        class S:
            def transform(self, a, b):  # the joint and the link frames coincide in position; the link turns by q
                return pl.planar_transform(0.0, 0.0, 0.0)

            def net(self, name):
                return net[name]

            def weight(self, cut):
                return 1.0

        return S()

    def actuate(self, s, forces):
        return (forces.forces["J"][2],)

    def adapt(self, s):
        pass

    def record(self, s, forces):
        return {}

    def vpfs(self, s, required, actual):
        return self.graph.vpfs(s.v_r, s.v, required, actual)

    def adapters(self):
        return {}


def test_graph_vdc_runs_a_one_body_graph_as_its_statics():
    """At rest at q, with V_r = V + 0.1 rad/s: the joint moment is the gravity moment about the pivot plus K 0.1,
    the VPF of the base cut equals the body's net-force power, and the adapters are named."""
    m, rx = 3.0, 0.5
    law = PlanarBodyLaw("link", "L", _adapter((m, m * rx, 0.0, m * rx * rx, 0.0, 0.02), enabled=False), k_gain=40.0,
                        accel_filter_s=0.01, sample_time_s=0.01)
    ctl = GraphVDC(_PendulumWiring(law), sample_time_s=0.01)
    ctl.reset((0.3, 0.0))
    (tau,) = ctl.step(0.0, (0.3, 0.0))
    assert tau == pytest.approx(m * rx * G * math.cos(0.3) + 40.0 * 0.1, rel=1e-12)
    assert ctl.record["J"] == pytest.approx(ctl.record["vpf_net_link"], rel=1e-12)
    assert set(ctl.adapters()) == {"rigid_link"}
