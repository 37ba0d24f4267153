"""``scenarios tune`` over any system's gains (issue 21): specs validated from the system's declaration, a
2-generation CMA-ES run of population 2 on each system's first closed-loop scenario (0.2 s, nominal plant)
on a LocalCluster of 2 worker processes, and the result a settings file that ``controller_settings(controller, FILE)``
(so ``scenarios run --gains FILE``) reads back."""

from __future__ import annotations

import math

import pytest

from scenarios import parameters as P
from scenarios.registry import SYSTEMS
from scenarios.sweep import SpecError
from short_runs import fine_step_slow

DUR = 0.2


def _scenario(system) -> str:
    return next(s.name for s in system.scenarios if s.closed_loop)


def _gain(system, controller=None):
    controller = controller or system.default_controller
    for par in P.parameters(_scenario(system)).values():
        if par.controller == controller and par.numeric and not par.integer and isinstance(par.default, float) \
                and par.default > 0.0:
            return par
    pytest.skip(f"{system.name}'s {controller} has no float gain")


def _objective(system, scenario: str) -> str:
    """The system's declared objective if a 0.2 s run reports it finite, else the simulated time (a number)."""
    from scenarios.runner import RunConfig, run

    declared = system.sweep.objective
    if declared is not None:
        m = run(RunConfig(scenario, duration_s=DUR, write=False, record=False)).metrics
        v = m.get(declared)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
            return declared
    return "duration_s"


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    pytest.importorskip("cma")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=":0", silence_logs=40)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.mark.parametrize("name", list(SYSTEMS))
def test_spec_defaults_come_from_the_system(name):
    from scenarios.tune import TuneSpec

    system = SYSTEMS[name]
    scenario = _scenario(system)
    gain = _gain(system)
    low, high = 0.5 * gain.default, 2.0 * gain.default
    spec = TuneSpec(variables={gain.name: {"low": low, "high": high}}, scenarios=[scenario])
    assert spec.controller == system.default_controller
    assert spec.objective == system.sweep.objective
    assert spec.base_values() == {gain.name: gain.default}
    assert spec.decode(spec.encode(spec.base_values()))[gain.name] == pytest.approx(gain.default)
    assert dict(spec.plant_spec().goal_items()).keys() == (dict(system.sweep.goals) or {"finite": 0}).keys()
    with pytest.raises(SpecError, match="unknown parameter"):
        TuneSpec(variables={f"{system.default_controller}.no_such_gain": {"low": 1.0, "high": 2.0}},
                 scenarios=[scenario])
    with pytest.raises(SpecError, match="variables are"):
        TuneSpec(variables={"plant.timestep_s": {"low": 1e-4, "high": 2e-4}}, scenarios=[scenario])
    strings = [p for p in P.parameters(scenario).values()
               if p.controller == system.default_controller and str in p.types]
    if strings:
        with pytest.raises(SpecError, match="not a numeric field"):
            TuneSpec(variables={strings[0].name: {"low": 1.0, "high": 2.0}}, scenarios=[scenario])


def test_shipped_boom_tune_specs_still_load():
    from scenarios.tune import load_tune_spec

    p, v = load_tune_spec("tune_p"), load_tune_spec("tune_vdc")
    assert (p.controller, p.scenarios, p.base, p.objective) == ("p", ("measurement1",), None, "tip_rms_error_mm")
    assert p.base_values() == {"p.kp_v_per_m": 200.0}
    assert v.base == "tuned" and set(v.base_values()) == {"vdc.k_mb", "vdc.lambda_f", "vdc.lambda_m"}
    assert len(p.plants_list()) == len(v.plants_list()) == 4
    with pytest.raises(SpecError, match="one system"):
        from scenarios.tune import TuneSpec

        TuneSpec(variables={"vdc.k_mb": {"low": 1.0, "high": 2.0}}, scenarios=["measurement1", "crane-force-ramp"])


@pytest.mark.parametrize("name", [fine_step_slow(n) for n in SYSTEMS])
def test_tune_two_generations_on_each_system(name, client, tmp_path):
    from scenarios.tune import PENALTY, TuneSpec, run_tune

    system = SYSTEMS[name]
    scenario = _scenario(system)
    gain = _gain(system)
    low, high = 0.5 * gain.default, 2.0 * gain.default
    spec = TuneSpec(variables={gain.name: {"low": low, "high": high}}, scenarios=[scenario], generations=2,
                    population=2, plants=0, duration_s=DUR, objective=_objective(system, scenario),
                    goals={"finite": {"equals": True}}, name=f"tiny-{name}")
    res = run_tune(spec, tmp_path / "g.toml", client=client, progress=False)
    assert res.evaluations == (1 + 2) + 2  # generation 0: the base + the population; then the population
    assert len(res.history) == 2
    assert res.best_fitness <= res.base_fitness < PENALTY
    best = res.best_values[gain.name]
    assert low <= best <= high
    settings = system.controller_settings(spec.controller, str(res.path))
    assert P.get_path(settings, gain.path) == pytest.approx(best)
    if hasattr(settings, "name"):
        assert settings.name == spec.name
    assert "[tuning]" in res.path.read_text()
