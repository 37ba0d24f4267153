"""The boom's VDC as a :class:`vdc.graph.Graph`: the graph's backward pass reproduces the controller's, and
the closed chain's virtual power balance holds, on every sample of a closed-loop run."""

from __future__ import annotations

import dataclasses

import pytest

pytest.importorskip("mujoco")

from scenarios.runner import RunConfig, run  # noqa: E402
from systems.boom.controllers import VDCSettings  # noqa: E402
from systems.boom.controllers.vdc import step  # noqa: E402
from systems.boom.controllers.vdc.decomposition import GRAPH, BoomSample  # noqa: E402


def test_the_graph_is_the_decomposition_of_fig_5_2():
    assert GRAPH.order == ("chain", "link")
    assert [c.name for c in GRAPH.base_cuts] == ["Bcc"] and [c.name for c in GRAPH.environment_cuts] == ["tip"]


def test_graph_passes_match_the_step_and_balance_on_every_sample(monkeypatch):
    """Measurement 1's path (3 s, interpreted step): per sample, the graph's backward pass from the link's root
    force gives the step's ^Bcc F_r and f_cr bit for bit, and the chain's power balance (four links and
    the cylinder, thesis eq. 5.169-5.194) holds on the step's required and actual passes."""
    seen = []
    flex, required, actual = step.flex_step, step.chain_required, step.chain_actual
    box = {}

    def flex_spy(*a):
        out = flex(*a)
        box["fl"] = out
        return out

    def required_spy(cp, st, thd, qd_r, qdd_r, f_tcc_r, tr, ang):
        out = required(cp, st, thd, qd_r, qdd_r, f_tcc_r, tr, ang)
        box["req"] = (st, tr, out)
        return out

    def actual_spy(cp, st, thd, thdd, f_tcc, tr, ang):
        out = actual(cp, st, thd, thdd, f_tcc, tr, ang)
        st_r, tr_r, (cf_r, fs_r, v_r, v) = box["req"]
        fl = box["fl"]
        s_r = BoomSample(tr, st.q2, fs_r, v_r, (0.0, fl.f_b, fl.m_b))
        s_a = BoomSample(tr, st.q2, out[1], v, (0.0, fl.f_b_est, fl.m_b_est))
        p_r, p_a = GRAPH.backward(s_r), GRAPH.backward(s_a)
        vel_r, vel = GRAPH.forward(s_r), GRAPH.forward(s_a)
        bal = GRAPH.power_balance(vel_r, vel, p_r, p_a)
        scale = max(abs(x) for x in GRAPH.vpfs(vel_r, vel, p_r, p_a).values())
        seen.append((p_r.forces["Bcc"] == cf_r.bcc, p_r.extras["chain"]["f_c"] == cf_r.f_c,
                     p_a.forces["Bcc"] == out[0].bcc, abs(bal["chain"]), scale, set(bal)))
        return out

    monkeypatch.setattr(step, "flex_step", flex_spy)
    monkeypatch.setattr(step, "chain_required", required_spy)
    monkeypatch.setattr(step, "chain_actual", actual_spy)
    settings = dataclasses.replace(VDCSettings.named("tuned"), compiled=False)
    r = run(RunConfig("measurement1", controller="vdc", settings=settings, write=False, record=False,
                      duration_s=3.0))
    assert r.metrics["finite"]
    assert len(seen) >= 1400
    assert all(a and b and c for a, b, c, *_ in seen)
    assert all(keys == {"chain"} for *_, keys in seen)  # the link's balance is not instantaneous
    big = max(x[4] for x in seen)
    worst = max(x[3] for x in seen) / big
    assert big > 1.0  # the passes differ (measured 10.3 W at most): a real test of the balance
    assert worst < 2e-14, worst  # measured 3.5e-15 of the largest VPF
