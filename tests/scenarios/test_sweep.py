"""Sweeps on a LocalCluster of 2 worker processes (started and closed here): row counts, determinism
whatever the workers, failing variants, --resume, bad specs refused before anything runs; the plant
perturbations; gain-set files."""

from __future__ import annotations

import csv
import hashlib
import json
from pathlib import Path

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")

from scenarios import cli  # noqa: E402
from scenarios.sweep import Distribution, Grid, SpecError, SweepSpec, load_spec, run_sweep  # noqa: E402

DUR = 0.3


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=":0", silence_logs=40)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def _cli(argv) -> int:
    try:
        return cli.main(argv)
    except SystemExit as exc:  # argparse's one-line errors
        return int(exc.code)


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _without_wall(rows):
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]


def test_grid_gives_the_product_of_the_grids(client, tmp_path):
    spec = SweepSpec("measurement1", controllers=("vdc",), duration_s=DUR, samples=5,
                     parameters={"plant.tip_mass_kg": [50.0, 70.0], "hydraulics.friction_scale": [0.5, 1.0, 1.5]})
    assert spec.n_variants == 6  # no distribution: one sample per grid point, samples ignored
    res = run_sweep(spec, tmp_path, client=client, progress=False, figure=False)
    rows = _rows(tmp_path / "results.csv")
    assert len(rows) == 6 and [int(r["variant"]) for r in rows] == list(range(6))
    assert {r["status"] for r in rows} == {"ok"}
    assert {(float(r["plant.tip_mass_kg"]), float(r["hydraulics.friction_scale"])) for r in rows} == {
        (m, f) for m in (50.0, 70.0) for f in (0.5, 1.0, 1.5)}
    assert res.summary["n_rows"] == 6
    assert json.loads((tmp_path / "summary.json").read_text())["controllers"]["vdc"]["rows"] == 6


def test_monte_carlo_rows_and_identical_results_with_1_and_2_workers(client, tmp_path):
    spec = load_spec("smoke")  # 2 controllers x 2 grid points x 2 samples
    assert spec.n_variants == 8
    run_sweep(spec, tmp_path / "two", client=client, progress=False)
    one = distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0",
                                   silence_logs=40)
    with distributed.Client(one) as c1:
        run_sweep(spec, tmp_path / "one", client=c1, progress=False, figure=False)
    one.close()
    a, b = _rows(tmp_path / "two" / "results.csv"), _rows(tmp_path / "one" / "results.csv")
    assert len(a) == 8
    assert _without_wall(a) == _without_wall(b)
    # The same plant variant for both controllers; distinct draws and seeds across plant variants.
    by = {(r["controller"], r["plant_variant"]): r for r in a}
    for k in range(4):
        assert by[("vdc", str(k))]["plant.tip_mass_kg"] == by[("p", str(k))]["plant.tip_mass_kg"]
        assert by[("vdc", str(k))]["seed"] == by[("p", str(k))]["seed"]
    assert len({by[("vdc", str(k))]["seed"] for k in range(4)}) == 4
    assert (tmp_path / "two" / "summary.png").exists()


def test_failing_variant_is_a_row_and_the_others_finish(client, tmp_path):
    spec = SweepSpec("measurement1", controllers=("p",), duration_s=DUR,
                     parameters={"debug.fail": [False, True, False]})
    res = run_sweep(spec, tmp_path, client=client, progress=False, figure=False)
    rows = _rows(tmp_path / "results.csv")
    assert [r["status"] for r in rows] == ["ok", "error", "ok"]
    assert "deliberate failure" in rows[1]["error"] and rows[1]["pass"] == "False"
    assert res.summary["controllers"]["p"]["errors"] == 1


def test_resume_reruns_nothing_finished(client, tmp_path):
    spec = SweepSpec("measurement1", controllers=("p",), duration_s=DUR, samples=4, seed=7,
                     parameters={"plant.tip_mass_kg": Distribution("uniform", 40.0, 80.0)})
    run_sweep(spec, tmp_path, client=client, progress=False, figure=False)
    full = _rows(tmp_path / "results.csv")
    again = run_sweep(spec, tmp_path, client=client, resume=True, progress=False, figure=False)
    assert again.ran == 0 and again.skipped == 4
    # An interrupted sweep: only two rows had finished.
    lines = (tmp_path / "results.jsonl").read_text().splitlines()
    (tmp_path / "results.jsonl").write_text("\n".join(lines[:2]) + "\n")
    kept = {json.loads(line)["variant"] for line in lines[:2]}
    part = run_sweep(spec, tmp_path, client=client, resume=True, progress=False, figure=False)
    assert part.ran == 2 and part.skipped == 2
    assert {r["variant"] for r in part.rows} == {0, 1, 2, 3} and kept <= {0, 1, 2, 3}
    assert _without_wall(_rows(tmp_path / "results.csv")) == _without_wall(full)
    other = SweepSpec("measurement1", controllers=("p",), duration_s=DUR, samples=4, seed=8,
                      parameters={"plant.tip_mass_kg": Distribution("uniform", 40.0, 80.0)})
    with pytest.raises(SpecError, match="different sweep"):
        run_sweep(other, tmp_path, client=client, resume=True, progress=False, figure=False)


@pytest.mark.parametrize("body, message", [
    ('scenario = "measurement1"\n[parameters]\n"plant.tip_mas_kg" = [50.0]\n', "unknown parameter 'plant.tip_mas_kg'"),
    ('scenario = "measurement1"\n[parameters]\n"plant.tip_mass_kg" = { dist = "gamma", low = 1, high = 2 }\n',
     "unknown distribution"),
    ('scenario = "measurement1"\n[parameters]\n"plant.tip_mass_kg" = { dist = "uniform", low = 2, high = 1 }\n',
     "low <= high"),
    ('scenario = "measurement1"\n[parameters]\n"plant.segments" = [9, 100]\n', "segments must be an integer"),
    ('scenario = "nope"\n', "unknown scenario"),
    ('scenario = "measurement1"\ncontrollers = ["lqr"]\n', "unknown controller"),
    ('scenario = "measurement1"\nsamplez = 3\n', "unknown spec key"),
])
def test_bad_spec_is_refused_before_anything_runs(tmp_path, capsys, body, message):
    spec = tmp_path / "bad.toml"
    spec.write_text(body)
    out = tmp_path / "out"
    assert _cli(["sweep", str(spec), "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err, err
    assert not out.exists()


def test_unknown_spec_name_and_python_spec_errors(capsys, tmp_path):
    assert _cli(["sweep", "no-such-spec", "--out", str(tmp_path / "o")]) == 2
    assert "robustness" in capsys.readouterr().err  # the shipped specs are listed
    with pytest.raises(SpecError, match="unknown parameter"):
        SweepSpec("measurement1", parameters={"hydraulics.bulk_modulus": [1e9]})
    assert isinstance(SweepSpec("measurement1", parameters={"vdc.k_mb": 3000.0}).parameters[0][1], Grid)


def test_shipped_robustness_spec():
    spec = load_spec("robustness")
    assert spec.n_variants == 128 and spec.controllers == ("vdc", "p") and spec.samples == 64
    values = [v for v, _ in spec.plant_variants()]
    masses = [v["plant.tip_mass_kg"] for v in values]
    assert 30.0 <= min(masses) and max(masses) <= 90.0
    assert spec.plant_variants() == spec.plant_variants()  # seeds derived, not drawn at run time


# -- the plant perturbations ------------------------------------------------------------------------------

KEYS = ("t", "theta", "x", "p_a", "p_b", "u", "tip_z_world")
#: sha256 of the KEYS series of a 2 s measurement-1 run per numeric environment (scenarios.numerics,
#: docs/numerics.md): no override must leave the run bit-identical.  Those of 48737fc32badf9e4 were made with
#: the tree before the plant perturbations were added (commit 97a457d~1); another environment's by a tree
#: that reproduces those bit for bit there.
BEFORE = Path(__file__).parent / "data" / "measurement1_bit_identity.json"
RECORD = ("python -m pytest --record-references "
          "tests/scenarios/test_sweep.py::test_no_override_is_bit_identical_to_before")


def _digest(series) -> str:
    return hashlib.sha256(b"".join(np.ascontiguousarray(series[k], dtype=np.float64).tobytes()
                                   for k in KEYS)).hexdigest()


@pytest.mark.parametrize("controller", ["vdc", "p"])
def test_no_override_is_bit_identical_to_before(controller, record_references):
    from scenarios.numerics import description, fingerprint, no_reference
    from scenarios.runner import RunConfig, run

    before = json.loads(BEFORE.read_text())
    here = before.get(fingerprint(), {})
    if controller not in here and not record_references:
        pytest.skip(no_reference(f"bit-identity hash ({controller})", [k for k, v in before.items() if controller in v],
                                 RECORD))
    s = run(RunConfig("measurement1", controller=controller, duration_s=2.0, write=False, record=False)).series
    if record_references:
        from tests.conftest import update_json_references

        before = update_json_references(BEFORE, lambda refs: refs.setdefault(fingerprint(), {}).update(
            {"environment": description(), controller: _digest(s)}))
        here = before[fingerprint()]
    assert _digest(s) == here[controller]


def test_perturbations_reach_the_plant_not_the_controller():
    from systems.boom.options import BoomPlantOptions
    from systems.boom.scenarios import _hydraulics, _plant

    class C:
        plant = BoomPlantOptions(supply_pressure_pa=150e5, bulk_modulus_pa=0.8e9, friction_scale=0.5,
                                 dead_volume_scale=1.5, damping_scale=2.0, l1_m=0.65)

    built = _plant(C)
    hyd = _hydraulics(built, C.plant)
    assert hyd.supply.supply_pressure_pa == 150e5 and hyd.supply.relief_pressure_pa == 180e5
    assert hyd.fluid.bulk_modulus_pa == 0.8e9 and hyd.friction.k_cp_n == 300.0
    assert hyd.cylinder.hose_length_a_m == 1.5
    assert built.config.boom.damping_ratios == (0.02, 0.02)
    geo = built.config.geometry
    assert geo.l1 == 0.65 and abs(geo.cylinder_length(geo.rest_angle_rad) - 0.570) < 1e-12  # chain re-solved
    both = BoomPlantOptions(l1_m=0.6, l2_m=0.66).chain_geometry()
    assert (both.l1, both.l2, both.rest_angle_deg) == (0.6, 0.66, 22.68)
    with pytest.raises(ValueError, match="friction_scale"):
        BoomPlantOptions(friction_scale=-1.0)


def test_gain_set_file_is_accepted_by_run(tmp_path, capsys):
    from systems.boom.controllers import VDCSettings, default_settings, load_gain_file, write_gain_file

    f = tmp_path / "g.toml"
    f.write_text('controller = "vdc"\nname = "mine"\n[gains]\nk_mb = 3000.0\n')
    s = VDCSettings.named(str(f))
    assert s.gains.k_mb == 3000.0 and s.name == "mine" and s.derivatives == "regularised"
    p = tmp_path / "p.toml"
    write_gain_file(p, default_settings("p"))
    assert load_gain_file(p) == default_settings("p").__class__(default_settings("p").gains, "default")
    bad = tmp_path / "bad.toml"
    bad.write_text('controller = "vdc"\n[gains]\nk_zz = 1.0\n')
    assert _cli(["run", "measurement1", "--gains", str(bad), "--out", str(tmp_path / "r"), "--no-record"]) == 2
    assert "k_zz" in capsys.readouterr().err
    assert _cli(["run", "measurement1", "--gains", str(f), "--duration", "0.1", "--out", str(tmp_path / "r"),
                     "--no-record", "--no-progress", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["gains"] == "mine"


def test_tune_writes_a_gain_file_that_run_accepts(client, tmp_path, capsys):
    from scenarios.tune import PENALTY, TuneSpec, load_tune_spec, run_tune
    from systems.boom.controllers import default_settings

    spec = TuneSpec(variables={"p.kp_v_per_m": {"low": 100.0, "high": 400.0}}, controller="p", generations=1,
                    population=2, plants=1, duration_s=1.6, objective="boom_angle_rms_error_deg", name="tiny",
                    perturbations={"plant.tip_mass_kg": {"dist": "uniform", "low": 50.0, "high": 70.0}},
                    goals={"finite": {"equals": True}})
    assert len(spec.plants_list()) == 2  # nominal + 1 perturbed
    res = run_tune(spec, tmp_path / "g.toml", client=client, progress=False)
    assert res.evaluations == (1 + 2) * 2  # (base + population) x plants, one batch
    assert res.best_fitness <= res.base_fitness < PENALTY
    s = default_settings("p", str(tmp_path / "g.toml"))
    assert s.name == "tiny" and 100.0 <= s.gains.kp_v_per_m <= 400.0
    for name in ("tune_p", "tune_vdc"):
        assert load_tune_spec(name).variables
    with pytest.raises(SpecError, match="vdc"):
        TuneSpec(variables={"p.kp_v_per_m": {"low": 1.0, "high": 2.0}}, controller="vdc")
