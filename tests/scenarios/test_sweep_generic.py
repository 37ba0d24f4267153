"""Sweeps over any system (issue 21) and one column per parameter in results.csv (issue 28).

Everything is parametrized over :data:`scenarios.registry.SYSTEMS`, so a new
system is covered without a line here: its parameters are found in its
declaration (plant options, scenario options, controllers' settings), and a
2-variant sweep of its first closed-loop scenario (0.2 s) that varies one gain
and one plant option runs on a LocalCluster of 2 worker processes.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import pathlib
import re

import pytest

from scenarios import parameters as P
from scenarios.registry import SYSTEMS
from short_runs import fine_step_slow

ROOT = pathlib.Path(__file__).resolve().parents[2]
DUR = 0.2
#: The words tests/layout/test_layering.py forbids in the generic modules' code.
SYSTEM_WORDS = ("boom", "piston", "valve", "hydraulic", "cart", "arm", "theta", "tip_", "vdc")


def _first_closed_loop(system) -> str:
    return next(s.name for s in system.scenarios if s.closed_loop)


def gain_of(system, controller=None):
    """(parameter, value, other value) of the first float gain of the controller's settings (a non-zero default)."""
    controller = controller or system.default_controller
    scenario = _first_closed_loop(system)
    for par in P.parameters(scenario).values():
        if par.controller == controller and par.numeric and not par.integer and isinstance(par.default, float) \
                and par.default > 0.0:
            return par, par.default, par.default * 1.25
    pytest.skip(f"{system.name}'s {controller} has no float gain")


def plant_option_of(system):
    """(parameter, value): the physics step halved where the plant has one, else a float option at its default."""
    table = P.parameters(_first_closed_loop(system))
    if "plant.timestep_s" in table:
        par = table["plant.timestep_s"]
        return par, par.default / 2.0
    for par in table.values():
        if par.group == P.PLANT and isinstance(par.default, float):
            return par, par.default
    pytest.skip(f"{system.name} has no float plant option")


@pytest.mark.parametrize("module", ["sweep", "tune", "parameters"])
def test_generic_sweep_modules_name_no_system(module):
    text = (ROOT / "scenarios" / f"{module}.py").read_text(encoding="utf-8")
    text = re.sub(r'"""[\s\S]*?"""', "", text)
    code = "\n".join(line.split("#", 1)[0] for line in text.splitlines()).lower()
    for word in SYSTEM_WORDS:
        assert not re.search(rf"(?<![a-z]){word}", code), f"scenarios/{module}.py names {word!r}"
    assert not re.search(r"^\s*(from|import)\s+systems\b", text, flags=re.M), f"scenarios/{module}.py imports a system"


# -- the names --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(SYSTEMS))
def test_known_parameters_are_listed_from_the_declaration(name):
    system = SYSTEMS[name]
    for sc in system.scenarios:
        known = P.known_names(sc.name)
        assert len(known) == len(set(known))
        for f in dataclasses.fields(system.plant_options):
            assert f"plant.{f.name}" in known
        if dataclasses.is_dataclass(sc.options):
            for f in dataclasses.fields(sc.options):
                assert f"options.{f.name}" in known
        assert "run.duration_s" in known and "debug.fail" in known
        assert ("run.adapt" in known) == bool(system.adaptive_controllers)
        for alias, target in system.sweep.aliases.items():
            assert P.resolve(alias, sc.name).name == target
    scenario = _first_closed_loop(system)
    table = P.parameters(scenario)
    for controller in system.controllers:
        settings = system.settings(controller, None)
        mine = [p for p in table.values() if p.controller == controller]
        assert mine, f"{name}'s {controller} has no parameters"
        assert {p.path for p in mine} == {path for path, _, _ in P.leaves(settings)}
        for p in mine:  # every one replaceable by its own value, under every name
            assert P.get_path(settings, p.path) == p.default
            for n in (p.name,) + p.aliases:
                assert P.resolve(n, scenario) is not None
            same = P.replace_paths(settings, {".".join(p.path): p.default}, what=controller)
            assert P.get_path(same, p.path) == p.default
    with pytest.raises(P.UnknownParameter) as info:
        P.resolve("plant.no_such_field", scenario)
    msg = str(info.value)
    assert "\n" not in msg and "'plant.no_such_field'" in msg and "known:" in msg
    first_plant = dataclasses.fields(system.plant_options)[0].name
    assert first_plant in msg and system.default_controller + "." in msg


def test_boom_names_keep_the_shipped_spellings():
    """The shipped specs' names resolve to the fields they always meant."""
    m = "measurement1"
    assert P.resolve("vdc.k_mb", m).name == "vdc.gains.k_mb"
    assert P.resolve("vdc.root_filter_hz", m).name == "vdc.conditioning.root_filter_hz"
    assert P.resolve("p.kp_v_per_m", m).name == "p.gains.kp_v_per_m"
    assert P.resolve("hydraulics.bulk_modulus_pa", m).name == "plant.bulk_modulus_pa"
    assert P.resolve("geometry.l1_m", m).name == "plant.l1_m"
    assert P.resolve("plant.structural_damping_scale", m).name == "plant.damping_scale"
    assert P.resolve("vdc.cylinder.k_x_m", "crane-force-ramp").path == ("cylinder", "k_x_m")
    assert P.resolve("vdc.k_x_m", "crane-force-ramp").name == "vdc.cylinder.k_x_m"
    assert P.resolve("fl.rigid_pole_scale", "cart-arm-maneuver").numeric


def test_replace_paths_coerces_and_names_what_is_unknown():
    from systems.boom.controllers import default_settings

    s = default_settings("vdc")
    new = P.replace_paths(s, {"gains.k_mb": 3000, "gains.n_sections": 6.0, "conditioning.root_filter_hz": 5,
                              "gains.k_b1": [1, 2, 3]})
    assert new.gains.k_mb == 3000.0 and isinstance(new.gains.k_mb, float)
    assert new.gains.n_sections == 6 and isinstance(new.gains.n_sections, int)
    assert new.gains.k_b1 == (1.0, 2.0, 3.0)
    assert new.derivatives == "custom" and s.derivatives == "regularised"  # the settings' after_replace
    for bad, match in [({"gains.k_zz": 1.0}, r"unknown settings field 'gains.k_zz'; known: .*k_mb"),
                       ({"gains.n_sections": 5.5}, "must be an integer"),
                       ({"gains.k_mb": True}, "must be float"),
                       ({"gains.path_feedforward": 1}, "must be bool"),
                       ({"gains": 1.0}, "is a group"),
                       ({"name.x": 1.0}, "has no fields")]:
        with pytest.raises(ValueError, match=match):
            P.replace_paths(s, bad)


# -- settings files ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(SYSTEMS))
def test_settings_file_round_trip(name, tmp_path):
    system = SYSTEMS[name]
    for controller in system.controllers:
        par, _, value = gain_of(system, controller)
        base = system.settings(controller, None)
        changed = P.replace_paths(base, {".".join(par.path): value}, what=controller)
        f = P.write_settings_file(tmp_path / f"{controller}.toml", changed, base, controller=controller,
                                  tuning={"note": "test"})
        back = system.controller_settings(controller, str(f))
        assert P.get_path(back, par.path) == value
        assert getattr(back, "name", controller) == controller  # the label: the file's stem
        without_name = {k: v for k, v in P.changed_fields(back, base).items() if k != "name"}
        assert without_name == P.changed_fields(changed, base)
    bad = tmp_path / "bad.toml"
    bad.write_text(f'controller = "{system.default_controller}"\nno_such_gain = 1.0\n')
    with pytest.raises(ValueError, match="no_such_gain"):
        system.controller_settings(system.default_controller, str(bad))


def test_boom_settings_file_with_a_changed_conditioning(tmp_path):
    from scenarios.tune import TuneSpec
    from systems.boom.controllers import default_settings

    spec = TuneSpec(variables={"vdc.root_filter_hz": {"low": 3.0, "high": 9.0}, "vdc.k_mb": {"low": 1e3, "high": 9e3}},
                    base="tuned", scenarios=["measurement1"], name="cond")
    tuned = spec.settings_of({"vdc.root_filter_hz": 5.0, "vdc.k_mb": 3000.0})
    assert (tuned.name, tuned.derivatives, tuned.conditioning.root_filter_hz) == ("cond", "custom", 5.0)
    f = P.write_settings_file(tmp_path / "c.toml", tuned, spec.base_settings(), controller="vdc", base="tuned")
    assert default_settings("vdc", str(f)) == tuned
    p = P.write_settings_file(tmp_path / "p.toml", dataclasses.replace(default_settings("p"), name="x"),
                              default_settings("p"), controller="p", base="default")
    assert default_settings("p", str(p)).name == "x"


# -- results.csv ------------------------------------------------------------------------------------------


def test_csv_echo_columns_and_missing_values(tmp_path):
    from scenarios.sweep import SweepSpec, write_results_csv
    from short_runs import made_up_rows

    spec = SweepSpec("measurement1", controllers=("p",), duration_s=DUR,
                     parameters={"plant.tip_mass_kg": [50.0, 70.0], "hydraulics.friction_scale": [0.5]})
    rows = made_up_rows(spec, lambda t: {
        "tip_mass_kg": t["parameters"]["plant.tip_mass_kg"], "plant_tip_mass_kg": t["parameters"]["plant.tip_mass_kg"],
        "friction_scale": 0.5, "finite": True, "segments": 9, "noise_scale": 1.0, "kp_v_per_m": None,
        "residual_tip_vibration_p2p_mm": float("nan"), "controller_tip_mass_kg": 60.0 if t["variant"] else 50.0})
    write_results_csv(tmp_path / "results.csv", rows, spec)
    with open(tmp_path / "results.csv", newline="") as fh:
        table = list(csv.reader(fh))
    header, body = table[0], table[1:]
    for echo in ("tip_mass_kg", "plant_tip_mass_kg", "friction_scale", "hydraulics_friction_scale"):
        assert echo not in header
    assert header.count("plant.tip_mass_kg") == 1 and header.count("hydraulics.friction_scale") == 1
    assert "segments" in header and "controller_tip_mass_kg" in header  # echoes of no swept parameter
    # Issue 28 (the newcomer's first hour): a cell without a value is `nan`, never empty (it used to be the
    # empty cell; a table mixing both read as two kinds of missing), so pandas reads every one as NaN.
    cells = [c for r in body for c in r]
    assert "" not in cells and "None" not in cells
    col = header.index("residual_tip_vibration_p2p_mm")
    assert [r[col] for r in body] == ["nan", "nan"] and [r[header.index("kp_v_per_m")] for r in body] == ["nan"] * 2
    assert [r[header.index("error")] for r in body] == ["nan", "nan"]  # no error: nan, not an empty cell


# -- a 2-variant sweep on every system ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=":0", silence_logs=40)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.mark.parametrize("name", [fine_step_slow(n) for n in SYSTEMS])
def test_two_variant_sweep_varies_a_gain_and_a_plant_option(name, client, tmp_path):
    from scenarios.sweep import SweepSpec, _run_config, run_sweep

    system = SYSTEMS[name]
    scenario = _first_closed_loop(system)
    gain, v0, v1 = gain_of(system)
    plant, pv = plant_option_of(system)
    spec = SweepSpec(scenario, duration_s=DUR, goals={"finite": {"equals": True}},
                     parameters={gain.name: [v0, v1], plant.name: pv})
    assert spec.controllers == (system.default_controller,) and spec.n_variants == 2
    for task, value in zip(spec.tasks(), (v0, v1)):  # the values reach the run's configuration
        config = _run_config(task)
        assert P.get_path(config.resolved_settings, gain.path) == value
        assert getattr(config.plant, plant.path[0]) == pv
    res = run_sweep(spec, tmp_path, client=client, progress=False, figure=False)
    assert [r["status"] for r in res.rows] == ["ok", "ok"], [r["error"] for r in res.rows]
    raw = [json.loads(line) for line in (tmp_path / "results.jsonl").read_text().splitlines()]
    for r in raw:  # the run's own echo of its plant configuration
        assert r[plant.path[0]] == pv
    with open(tmp_path / "results.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r[gain.name]) for r in rows] == [v0, v1]
    assert {float(r[plant.name]) for r in rows} == {pv}
    assert plant.path[0] not in rows[0]  # the echo is the parameter's column, not a second one
    assert not any(v in ("", "None") for r in rows for v in r.values())  # issue 28: nan, never an empty cell
    assert rows[0]["pass"] == "True"


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_parameters_command_names_every_group(name, capsys):
    """``python -m scenarios parameters SCENARIO`` lists the plant, run and controller names of any system."""
    from scenarios.cli import main

    system = SYSTEMS[name]
    scenario = system.scenarios[0].name
    assert main(["parameters", scenario]) == 0
    out = capsys.readouterr().out
    assert ("run.duration_s" in out or "run.{duration_s" in out) and (not system.plant_options.__dataclass_fields__ or "plant." in out)
    assert any(f"{c}." in out for c in system.controllers) or not system.scenarios[0].closed_loop
    assert main(["parameters", "no-such-scenario"]) == 2
