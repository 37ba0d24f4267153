"""The crane's VDC as a :class:`vdc.graph.Graph`: its generic passes against the crane's own kinematics and
statics, and the virtual-power balance of every subsystem on every sample of a closed-loop run."""

from __future__ import annotations

import numpy as np
import pytest

from scenarios.runner import RunConfig, run
from systems.crane.controllers.vdc.chain import BODIES, BODY_FRAMES, GRAPH, Configuration, CraneSample, backward
from systems.crane.controllers.vdc.wiring import CraneWiring, CraneVDCGains
from systems.crane.controllers.vdc.kinematics import CraneKinematics
from systems.crane.params import CraneParams
from vdc import planar as pl
from vdc.assembly import GraphVDC
from vdc.graph import contact_force_estimate

KIN = CraneKinematics(CraneParams().geometry)


def test_the_graph_is_the_decomposition_of_fig_2():
    assert GRAPH.order == ("chain1", "object1", "chain2", "object2")
    assert [c.name for c in GRAPH.environment_cuts] == ["G"] and [c.name for c in GRAPH.base_cuts] == ["BO0"]


def test_forward_pass_gives_the_frame_velocities_of_the_crane_kinematics():
    """U-transforms from the base (the graph) against point velocities from the joint rates (the crane's
    Configuration.velocities, eq. 49-57): two computations of the same frame velocities."""
    rng = np.random.default_rng(4)
    worst = 0.0
    for _ in range(50):
        q1, q2 = float(rng.uniform(0.1, 0.8)), float(rng.uniform(-1.1, -0.1))
        qd = tuple(float(x) for x in rng.normal(0.0, 0.3, 2))
        cfg = Configuration.at(KIN, q1, q2)
        ref = cfg.velocities(*qd)
        got = GRAPH.forward(CraneSample(cfg, {}, joint_rates=qd))
        for key, v in got.items():
            worst = max(worst, float(np.max(np.abs(np.subtract(v, ref[key])))))
    assert worst < 2e-15, worst  # measured 4.4e-16 (m/s, rad/s)


def test_contact_force_from_the_graph_equals_eq_15_by_the_jacobian():
    """Seed 001 eq. 15 two ways: the graph's statics with gravity-only net forces (unit contact forces give
    J_xᵀ column by column) against the crane's kinematic Jacobian J_x."""
    ctl = CraneWiring(CraneParams(), task=None, gains=CraneVDCGains(), sample_time_s=0.003)
    rng = np.random.default_rng(5)
    for _ in range(20):
        q1, q2 = float(rng.uniform(0.1, 0.8)), float(rng.uniform(-1.1, -0.1))
        cfg = Configuration.at(KIN, q1, q2)
        net = {n: pl.regressor_product((0.0, 0.0, 0.0), 0.0, (0.0, 0.0, 0.0),
                                       pl.gravity_in_frame(cfg.frames[BODY_FRAMES[n]].phi),
                                       ctl.nominal_theta[n]) for n in BODIES}
        g1, g2 = backward(cfg, net, (0.0, 0.0, 0.0), 0.0)["f_c"]  # G(x_c): the piston forces holding it still
        fee = (float(rng.normal(0, 3000)), float(rng.normal(-6000, 2000)))
        (a, b), (c, d) = KIN.jacobian_x(q1, q2)
        f = (g1 + a * fee[0] + c * fee[1], g2 + b * fee[0] + d * fee[1])  # f_c = G + J_xᵀ f_ee
        zero = {n: (0.0, 0.0, 0.0) for n in BODIES}
        est = contact_force_estimate(GRAPH, CraneSample(cfg, net), CraneSample(cfg, zero), "G", f,
                                     lambda p: (p.extras["chain1"]["f_c"], p.extras["chain2"]["f_c"]),
                                     ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)))
        assert est == pytest.approx(fee, rel=5e-13)  # measured 8.4e-14


def test_power_balance_of_every_subsystem_on_every_sample_of_a_run(monkeypatch):
    """Generic virtual stability bookkeeping (vdc.graph.Graph.power_balance) on the controller's own passes:
    each subsystem's base-cut VPF minus its tip-cut VPFs minus its net-force and actuator power, every 3 ms
    sample of 2 s of constrained motion (contact at {G})."""
    worst = []
    step = GraphVDC.step

    def checked(self, t_s, meas):
        u = step(self, t_s, meas)
        vr, v, pr, pa = self.last_passes
        bal = GRAPH.power_balance(vr, v, pr, pa)
        scale = 1.0 + max(abs(x) for x in GRAPH.vpfs(vr, v, pr, pa).values())
        worst.append(max(abs(x) for x in bal.values()) / scale)
        return u

    monkeypatch.setattr(GraphVDC, "step", checked)
    r = run(RunConfig("crane-constrained-motion", write=False, record=False, duration_s=2.0))
    assert r.metrics["finite"]
    assert len(worst) >= 600
    # measured 9.6e-11 of the largest VPF: the zero-torque constraints are met to the rounding of the η solve
    # (eq. 98-100 from four evaluations), so the joint's term is not exactly zero
    assert max(worst) < 5e-10, max(worst)
