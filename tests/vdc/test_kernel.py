"""vdc.kernel: the generated per-sample pass of a graph against vdc.graph.Graph.backward (the dict recursion,
a second method), as Python and compiled (the same floats); the wiring's checks; the boom's generated file
is fresh (what vdc.kernel.kernel_source writes for systems.boom.controllers.vdc.wiring.WIRING)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tests.vdc import kernel_toy as toy
from vdc import jit
from vdc.kernel import KernelWiring, build, kernel_functions, kernel_source
from vdc.planar import planar_transform


def _wiring(**kw):
    args = dict(name="toy", graph=toy.GRAPH, n_inputs=2, measure=toy.measure, require=toy.require,
                contact_r=toy.contact_r, contact_a=toy.contact_a, actuate=toy.actuate, adapt=toy.adapt,
                vpf_on=toy.vpf_on, vpf=toy.vpf, no_vpf=toy.no_vpf, record=toy.record,
                required={"a": toy.req_a, "b": toy.req_b, "c": toy.req_c},
                actual={"a": toy.act_a, "b": toy.act_b, "c": toy.act_c})
    args.update(kw)
    return KernelWiring(**args)


class _Sample:
    def __init__(self, P, half):
        self.P, self.half = P, half

    def net(self, name):
        k = toy.NODES.index(name)
        return tuple((0.5 if self.half else 1.0) * self.P[6 * k + i] for i in range(3))

    def transform(self, name):
        k = toy.NODES.index(name)
        return planar_transform(self.P[6 * k + 3], self.P[6 * k + 4], self.P[6 * k + 5])


def _reference(P, i0, i1):
    """Required and actual forces at every cut (GRAPH.cuts order) by Graph.backward."""
    env_r = {"eb": (i0, 0.0, 0.0), "ec": (0.0, i1, 0.5)}
    env_a = {"eb": (0.5 * i0, 0.0, 0.0), "ec": (0.0, 0.5 * i1, 0.25)}
    out = []
    for half, env in ((False, env_r), (True, env_a)):
        p = toy.GRAPH.backward(_Sample(P, half), env)
        out.extend(x for c in toy.GRAPH.cuts for x in p.forces[c.name])
    return np.array(out), toy.GRAPH.backward(_Sample(P, False), env_r)


def _run(fns, P, i0, i1):
    step, tail = fns
    rec, W, y = np.zeros(30), np.zeros(1), np.zeros(2)
    u = step(P, np.zeros(0), np.zeros(1, dtype=np.int64), W, rec, y, i0, i1)
    return u, rec


@pytest.mark.parametrize("compiled", [False, True])
def test_generated_backward_pass_is_the_graphs(tmp_path, compiled):
    """Random loads and transforms on a branched graph: every cut's required and actual force equals
    Graph.backward's (measured: equal to the last bit; the same additions in the same order), u is the
    actuate step's, NaN where measure stops the sample; the VPF switch off gives the no_vpf values."""
    mod = build(_wiring(), tmp_path, write=True)
    fns = (mod.graph_step, mod.graph_tail)
    if compiled:
        pytest.importorskip("numba")
        fns = (jit.compiled(mod.graph_step), jit.compiled(mod.graph_tail))
    rng = np.random.default_rng(7)
    for _ in range(20):
        P = np.concatenate([rng.normal(0.0, 10.0, 18), [1.0]])
        for k in range(3):
            P[6 * k + 3] = rng.uniform(-math.pi, math.pi)
        i0, i1 = rng.normal(0.0, 5.0, 2)
        i0 = abs(i0)
        u, rec = _run(fns, P, i0, i1)
        want, p_r = _reference(P, i0, i1)
        assert np.array_equal(rec, want)
        assert u == p_r.extras["a"][0] + p_r.extras["b"][1] + p_r.extras["c"][2]  # extras in graph order
        # a hand case: the base force is the sum of everything where every transform is the identity
        Q = P.copy()
        for k in range(3):
            Q[6 * k + 3:6 * k + 6] = 0.0
        _, rec = _run(fns, Q, i0, i1)
        total = Q[0:3] + Q[6:9] + Q[12:15] + np.array([i0, i1, 0.5])
        assert np.allclose(rec[0:3], total, rtol=0.0, atol=1e-12 * np.abs(total).max())
    Q[18] = 0.0
    _, rec = _run(fns, Q, 1.0, 2.0)
    assert not rec.any()
    u, rec = _run(fns, P, -1.0, 2.0)
    assert math.isnan(u) and not rec.any()


def test_wiring_checks():
    with pytest.raises(ValueError, match="required must name every subsystem"):
        _wiring(required={"a": toy.req_a, "b": toy.req_b})
    with pytest.raises(ValueError, match="module-level function"):
        _wiring(adapt=lambda *a: 0.0)
    with pytest.raises(ValueError, match="name must be an identifier"):
        _wiring(name="a toy")
    with pytest.raises(ValueError, match="n_inputs"):
        _wiring(n_inputs=-1)


def test_a_stale_kernel_is_refused_and_rewritten_on_request(tmp_path):
    (tmp_path / "toy_kernel.py").write_text("# stale\n")
    with pytest.raises(ValueError, match="missing or stale"):
        build(_wiring(), tmp_path)
    assert build(_wiring(), tmp_path, write=True).graph_step is not None
    assert (tmp_path / "toy_kernel.py").read_text() == kernel_source(_wiring())


def test_the_boom_kernel_in_the_repository_is_fresh():
    from systems.boom.controllers.vdc import wiring

    path = Path(wiring.__file__).with_name("boom_kernel.py")
    assert path.read_text() == kernel_source(wiring.WIRING)


def test_kernel_functions_choose_the_path(monkeypatch):
    from systems.boom.controllers.vdc.wiring import WIRING

    step, tail, compiled, reason = kernel_functions(WIRING, False)
    assert not compiled and reason is None and step is build(WIRING).graph_step
    monkeypatch.setattr(jit, "available", lambda: False)
    monkeypatch.setattr(jit, "unavailable_reason", lambda: "numba is not installed")
    assert kernel_functions(WIRING, "auto")[2:] == (False, "numba is not installed")
    with pytest.raises(ValueError, match="numba is not installed"):
        kernel_functions(WIRING, True)
    with pytest.raises(ValueError, match="compiled must be"):
        kernel_functions(WIRING, "yes")
