"""The KUKA's VDC as a vdc.assembly.GraphVDC wiring (issue 22): the graph's virtual-power identity
(vdc.graph.Graph.vpf_sum, seed 001 Theorem 1 / thesis eq. 5.182: the VPF at the base cut minus that at the
contact cut equals the sum of the links' and the object's net-force powers and the joints' terms) on every
dynamics sample of a short run, on the controller's own required and actual passes."""

from __future__ import annotations

import pytest

pytest.importorskip("mujoco")

from scenarios.runner import RunConfig, run  # noqa: E402
from vdc.assembly import GraphVDC  # noqa: E402


def test_kuka_vpf_sum_on_every_dynamics_sample(monkeypatch):
    """kuka-force-regulation, 1.5 s: every 100 Hz sample (the VPFs are the dynamics sample's; the 400 Hz
    samples between reuse its passes), |ends − net| / max |VPF at a cut| per sample.  The powers are small
    in free space with exact priors (measured 2.4 mW at most), far above the
    rounding of a sum of products (1e-17 W), so the relative measure is used."""
    worst, big, seen = [], [], []
    step = GraphVDC.step

    def checked(self, t_s, meas):
        u = step(self, t_s, meas)
        if self.wiring.compute_vpf:  # a dynamics sample: last_passes are this sample's
            vr, v, pr, pa = self.last_passes
            g = self.wiring.graph
            ends, net = g.vpf_sum(vr, v, pr, pa)
            scale = max(1e-300, max(abs(x) for x in g.vpfs(vr, v, pr, pa).values()))
            worst.append(abs(ends - net) / scale)
            big.append(abs(net))
            seen.append(pr)  # kept alive, so distinct objects have distinct ids
        return u

    monkeypatch.setattr(GraphVDC, "step", checked)
    r = run(RunConfig("kuka-force-regulation", write=False, record=False, duration_s=1.5))
    assert r.metrics["finite"]
    assert len(worst) >= 150 and len({id(p) for p in seen}) == len(worst)  # 1.5 s at 100 Hz, a fresh pass each
    assert max(big) > 1e-4, max(big)  # the net power is not zero: the two sides are not trivially equal
    assert max(worst) < 5e-14, max(worst)  # measured 1.25e-14


def test_400hz_feedback_split_equals_the_graphs_one_pass(monkeypatch):
    """Between dynamics samples the joint moments are the held feed-forward ones plus those of the fresh
    feedback (vdc.multirate.split_torques, two passes added: the backward pass is linear); GraphVDC's own
    required pass of the same net forces (held Y θ̂ + fresh K (V_r − V)) at every 400 Hz sample is the
    independent one-pass result.  kuka-force-regulation, 1 s: 400 samples, 300 of them between dynamics
    samples."""
    import numpy as np

    from systems.kuka.controllers.vdc.wiring import KukaWiring
    from vdc import multirate as mr

    errors, sizes = {True: [], False: []}, []
    actuate = KukaWiring.actuate

    def checked(self, st, forces):
        command = actuate(self, st, forces)
        one = np.array([forces.extras[f"link{k}"]["joint"] for k in range(1, 7)])
        split = mr.split_torques(st.u, st.tau_ff, st.nets_fb, self.kin.u_b6_o @ (self._k_o @ (st.x_r - st.x)))
        errors[st.slow].append(float(np.abs(one - split).max()))
        sizes.append(float(np.abs(one).max()))
        return command

    monkeypatch.setattr(KukaWiring, "actuate", checked)
    r = run(RunConfig("kuka-force-regulation", write=False, record=False, duration_s=1.0))
    assert r.metrics["finite"]
    assert len(errors[False]) >= 300 and len(errors[True]) >= 100
    assert min(sizes) > 10.0  # N m: the moments carry the arm's weight (measured 194 N m at least)
    assert max(errors[False]) < 5e-13, max(errors[False])  # measured 8.5e-14 N m (dynamics samples: 5.7e-14)
    assert max(errors[True]) < 5e-13, max(errors[True])
