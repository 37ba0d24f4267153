"""The graph's virtual-power identity (vdc.graph.Graph.vpf_sum: the base's VPF minus the environment's equals
the sum of every subsystem's net-force and actuator power, seed 001 Theorem 1) on every sample of a run of each
system whose controller is vdc.assembly.GraphVDC (the crane), on the controller's own passes; and on the
boom's closed chain (the sub-graph with an instantaneous identity: its flexible link stores elastic energy),
from the boom kernel's own forces."""

from __future__ import annotations

import dataclasses

import pytest

pytest.importorskip("mujoco")

from scenarios.runner import RunConfig, run  # noqa: E402
from vdc.assembly import GraphVDC  # noqa: E402


def test_crane_vpf_sum_on_every_sample(monkeypatch):
    """Constrained motion (contact at {G}), every 3 ms sample of 1.5 s: |ends − net| / (1 + max |VPF|)."""
    worst, big = [], []
    step = GraphVDC.step

    def checked(self, t_s, meas):
        u = step(self, t_s, meas)
        vr, v, pr, pa = self.last_passes
        g = self.wiring.graph
        ends, net = g.vpf_sum(vr, v, pr, pa)
        scale = 1.0 + max(abs(x) for x in g.vpfs(vr, v, pr, pa).values())
        worst.append(abs(ends - net) / scale)
        big.append(abs(net))
        return u

    monkeypatch.setattr(GraphVDC, "step", checked)
    r = run(RunConfig("crane-constrained-motion", write=False, record=False, duration_s=1.5))
    assert r.metrics["finite"]
    assert len(worst) >= 450
    assert max(big) > 1.0  # the net power is not zero (measured 9.9 W at most): a real test
    assert max(worst) < 5e-10, max(worst)  # measured 1.1e-10: the rounding of the zero-torque constraints (eq. 98-100)


def test_boom_vpf_sum_is_none_with_the_flexible_link_and_holds_on_the_chain(monkeypatch):
    """The boom's whole graph has no instantaneous identity (None); its closed chain's, Bcc − Tcc = the four
    links' and the cylinder's net power, holds on every sample of 2 s of measurement 1 (interpreted kernel)."""
    from systems.boom.controllers import VDCSettings
    from systems.boom.controllers.vdc import step
    from systems.boom.controllers.vdc.decomposition import GRAPH, BoomSample
    from vdc.graph import Cut, Graph

    chain_only = Graph(subsystems=(GRAPH.subsystem("chain"),),
                       cuts=(Cut("Bcc", None, "chain"), Cut("Tcc", "chain", None)))
    box, seen = {}, []
    flex, required, actual = step.flex_step, step.chain_required, step.chain_actual

    def flex_spy(*a):
        box["fl"] = out = flex(*a)
        return out

    def required_spy(cp, st, thd, qd_r, qdd_r, f_tcc_r, tr, ang):
        box["req"] = out = required(cp, st, thd, qd_r, qdd_r, f_tcc_r, tr, ang)
        return out

    def actual_spy(cp, st, thd, thdd, f_tcc, tr, ang):
        out = actual(cp, st, thd, thdd, f_tcc, tr, ang)
        _, fs_r, v_r, v = box["req"]
        fl = box["fl"]
        s_r = BoomSample(tr, st.q2, fs_r, v_r, (0.0, fl.f_b, fl.m_b))
        s_a = BoomSample(tr, st.q2, out[1], v, (0.0, fl.f_b_est, fl.m_b_est))
        vel_r, vel = GRAPH.forward(s_r), GRAPH.forward(s_a)
        p_r, p_a = GRAPH.backward(s_r), GRAPH.backward(s_a)
        assert GRAPH.vpf_sum(vel_r, vel, p_r, p_a) is None
        c_r = chain_only.backward(s_r, {"Tcc": p_r.forces["Tcc"]})
        c_a = chain_only.backward(s_a, {"Tcc": p_a.forces["Tcc"]})
        ends, net = chain_only.vpf_sum(vel_r, vel, c_r, c_a)
        scale = max(abs(x) for x in chain_only.vpfs(vel_r, vel, c_r, c_a).values())
        seen.append((abs(ends - net), scale))
        return out

    monkeypatch.setattr(step, "flex_step", flex_spy)
    monkeypatch.setattr(step, "chain_required", required_spy)
    monkeypatch.setattr(step, "chain_actual", actual_spy)
    settings = dataclasses.replace(VDCSettings.named("tuned"), compiled=False)
    r = run(RunConfig("measurement1", controller="vdc", settings=settings, write=False, record=False,
                      duration_s=2.0))
    assert r.metrics["finite"]
    assert len(seen) >= 900
    big = max(s for _, s in seen)
    assert big > 1.0  # measured 10.3 W: the passes differ
    worst = max(e for e, _ in seen) / big
    assert worst < 2e-14, worst  # measured 3.5e-15
