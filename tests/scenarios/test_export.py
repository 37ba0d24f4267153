"""``python -m scenarios export``: a run as MAT (scipy.io) and Parquet (pyarrow), round-tripped bit for bit."""

from __future__ import annotations

import json

import numpy as np
import pytest

from scenarios.export import export, matlab_name, read_run

from short_runs import short_run


@pytest.fixture(scope="module")
def boom_run(tmp_path_factory):
    return short_run("measurement1", tmp_path_factory.mktemp("export") / "run")


def test_mat_round_trip(boom_run, tmp_path):
    from scipy.io import loadmat

    run = read_run(boom_run)
    path = export(boom_run, "mat", tmp_path / "run.mat")
    mat = loadmat(path, squeeze_me=True, struct_as_record=False)
    columns = [str(c) for c in mat["columns"]]
    assert columns == list(run.columns)
    ts = mat["timeseries"]
    for name, field in zip(columns, (str(f) for f in mat["fields"])):
        np.testing.assert_array_equal(np.atleast_1d(getattr(ts, field)), run.data[name])  # NaN where NaN
    assert getattr(mat["units"], "t") == "s"
    assert mat["metrics"].scenario == "measurement1"
    assert mat["metrics"].versions.mujoco == run.metrics["versions"]["mujoco"]


def test_parquet_round_trip_with_pandas(boom_run, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    run = read_run(boom_run)
    path = export(boom_run, "parquet")
    assert path == boom_run / "timeseries.parquet"
    table = pq.read_table(path)
    assert table.column_names == list(run.columns)
    for name in run.columns:
        np.testing.assert_array_equal(table.column(name).to_numpy(), run.data[name])
    assert table.schema.field("t").metadata[b"unit"] == b"s"
    metrics = json.loads(table.schema.metadata[b"flexboom.metrics"])
    assert metrics["scenario"] == "measurement1" and metrics["seed"] == 0
    pd = pytest.importorskip("pandas")
    frame = pd.read_parquet(path)
    assert list(frame.columns) == list(run.columns) and len(frame) == len(run.data["t"])


def test_the_csv_values_are_the_runs(boom_run):
    run = read_run(boom_run)
    assert run.columns[0] == "t" and np.all(np.diff(run.data["t"]) > 0)
    assert run.docs["t"]["unit"] == "s"


def test_matlab_names_are_identifiers_and_unique():
    taken: set[str] = set()
    assert matlab_name("tip_true", taken) == "tip_true"
    assert matlab_name("1st.value", taken) == "x1st_value"
    assert matlab_name("1st-value", taken) == "x1st_value_2"
    assert len(matlab_name("a" * 80)) == 63


def test_cli_export_and_its_errors(boom_run, tmp_path, capsys):
    from scenarios.cli import main

    out = tmp_path / "x.mat"
    assert main(["export", str(boom_run), "--format", "mat", "--out", str(out)]) == 0
    assert out.stat().st_size > 0 and capsys.readouterr().out.strip() == str(out)
    with pytest.raises(SystemExit) as exc:
        main(["export", str(tmp_path), "--format", "mat"])
    assert exc.value.code == 2
    assert "is not a run directory" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["export", str(boom_run), "--format", "parquet", "--out", str(tmp_path / "x.mat")])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        main(["export", str(boom_run), "--format", "hdf5"])
    assert exc.value.code == 2
    assert main(["export", str(boom_run), "--format", "mat", "--out", str(tmp_path / "no" / "x.mat")]) == 3
    assert "does not exist" in capsys.readouterr().err
