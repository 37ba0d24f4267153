"""Streamed logging (issue 12): the same CSV bytes and the same recording content as before.

The reference files in ``tests/scenarios/data/streaming/FINGERPRINT/`` are
those of one numeric environment (:mod:`scenarios.numerics`, docs/numerics.md;
its ``environment.json`` says which): the bytes are a BLAS kernel's.  Those of
48737fc32badf9e4 were written by the implementation that kept every sample as
Python objects and built the CSV whole in a ``StringIO`` (commit cb84a98),
*before* the loop was changed to preallocated arrays, a chunked CSV writer and
a recording streamed during the run; another environment's were recorded by a
tree that reproduces those bit for bit there.  Where the current environment
has none the test skips saying so; ``python -m pytest --record-references
tests/scenarios/test_streaming.py`` records them (only ever from a trusted
implementation), from runs written whole at once.

Each case is a short run (0.3 s = 151 control samples) with a chunk size
of 64 samples, so that the chunk boundaries of the CSV and of the streamed
poses fall inside the run.  The CSV is compared byte for byte (stored
gzipped).  The recording is compared by content: for every entity and
component of the recording store, the static values and the
``(sim_time, value)`` rows sorted by time, hashed; the store's row ids,
the wall-clock timelines and how Rerun cut the data into chunks are not
content.  The blueprint is compared by its view and container names and the
3-D eye (view ids are fresh UUIDs in every run).

The systems change too (a new signal adds an entity): the reference's
entities must all be there with the same content, and its views; new
ones are not compared.  The second test compares, in this tree, a
streamed run with the same run kept whole and written at once.
"""

from __future__ import annotations

import dataclasses
import gzip
import hashlib
import json
import types
from pathlib import Path

import pytest

DATA = Path(__file__).parent / "data" / "streaming"

#: (case name, scenario, controller, record): the VDC and the P controller of the boom,
#: an open-loop scenario and the second system.
CASES = (
    ("measurement2-vdc", "measurement2", "vdc", True),
    ("measurement1-p", "measurement1", "p", True),
    ("valve-step", "valve-step", None, True),
    ("cart-arm-maneuver-fl", "cart-arm-maneuver", "fl", True),
)
DURATION_S = 0.3
CHUNK = 64
RUN_ID = "0123456789abcdef0123456789abcdef"


def _run(scenario: str, controller: str | None, record: bool, out: Path, *, chunk: int | None = CHUNK) -> Path:
    """One short run into ``out`` with a fixed recording id."""
    import scenarios.runner as runner

    config = runner.RunConfig(scenario, controller=controller, duration_s=DURATION_S, out_dir=out, seed=0,
                              record=record)
    kwargs = {} if chunk is None else {"chunk_samples": chunk}  # None: the reference, written before chunking
    original = runner.uuid
    # The run id is the recording's id: fixed (in the runner only) so that recordings compare.
    runner.uuid = types.SimpleNamespace(uuid4=lambda: types.SimpleNamespace(hex=RUN_ID))
    try:
        runner.run(config, **kwargs)
    finally:
        runner.uuid = original
    return out


def _canonical(value):
    """A JSON-able form of an Arrow cell (floats exact, via their hex form)."""
    if isinstance(value, float):
        return value.hex()
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    if isinstance(value, dict):
        return {k: _canonical(v) for k, v in sorted(value.items())}
    if isinstance(value, bytes):
        return value.hex()
    return value


#: Columns that are not content: row ids, wall-clock timelines, the wall-clock start time.
_NOT_CONTENT_PREFIXES = ("rerun.controls.RowId", "log_time", "log_tick", "RecordingInfo:start_time")


def recording_digest(path: Path) -> dict:
    """``{"store": {entity: {component: sha256}}, "blueprint": {...}}`` of a recording (see the docstring)."""
    import pyarrow as pa
    from rerun.chunk import RrdReader

    reader = RrdReader(path)
    rows: dict[str, dict[str, list]] = {}
    for ch in reader.store().stream():
        rb = ch.to_record_batch()
        names = rb.schema.names
        times = rb.column("sim_time").cast(pa.int64()).to_pylist() if "sim_time" in names else None
        for name in names:
            if name.startswith(_NOT_CONTENT_PREFIXES) or name == "sim_time":
                continue
            cells = rb.column(name).to_pylist()
            bucket = rows.setdefault(ch.entity_path, {}).setdefault(name, [])
            for i, cell in enumerate(cells):
                if cell is None:
                    continue
                bucket.append((None if times is None else times[i], _canonical(cell)))
    store = {}
    for entity, comps in sorted(rows.items()):
        store[entity] = {}
        for comp, values in sorted(comps.items()):
            values.sort(key=lambda tv: (tv[0] is not None, tv[0] if tv[0] is not None else 0))
            text = json.dumps(values, sort_keys=True, separators=(",", ":"))
            store[entity][comp] = hashlib.sha256(text.encode()).hexdigest()
    blueprint: dict[str, list] = {}
    for bp in reader.blueprints():
        for ch in reader.store(store=bp).stream():
            rb = ch.to_record_batch()
            for name in rb.schema.names:
                if name.endswith(":display_name") or "EyeControls3D" in name:
                    blueprint.setdefault(name, []).extend(_canonical(c) for c in rb.column(name).to_pylist())
    return {"store": store, "blueprint": {k: sorted(json.dumps(v, sort_keys=True) for v in vals)
                                          for k, vals in sorted(blueprint.items())}}


RECORD = "python -m pytest --record-references tests/scenarios/test_streaming.py"


def reference_dir(record: bool = False) -> Path:
    """The references of the current numeric environment; the test skips where there are none (unless recording)."""
    from scenarios.numerics import fingerprint, no_reference, stamp

    here = DATA / fingerprint()
    if record:
        here.mkdir(parents=True, exist_ok=True)
        env = here / "environment.json"
        info = {**(json.loads(env.read_text()) if env.is_file() else {}), **stamp()}  # a note stays
        env.write_text(json.dumps(info, indent=1, sort_keys=True) + "\n")
    elif not here.is_dir():
        pytest.skip(no_reference("streaming references", [p.name for p in DATA.iterdir() if p.is_dir()], RECORD))
    return here


def write_reference(ref: Path, name: str, scenario: str, controller: str | None, record: bool, tmp: Path) -> None:
    """Write case ``name``'s reference files into ``ref`` from a run of this working tree, written whole."""
    out = _run(scenario, controller, record, tmp / "reference", chunk=None)
    with gzip.GzipFile(ref / f"{name}.csv.gz", "wb", mtime=0) as fh:
        fh.write((out / "timeseries.csv").read_bytes())
    if record:
        digest = recording_digest(out / "recording.rrd")
        (ref / f"{name}.recording.json").write_text(json.dumps(digest, indent=1, sort_keys=True) + "\n")


@pytest.mark.parametrize("name, scenario, controller, record", CASES, ids=[c[0] for c in CASES])
def test_same_csv_bytes_and_recording_as_the_reference(tmp_path, name, scenario, controller, record,
                                                       record_references):
    ref = reference_dir(record_references)
    if record_references:
        write_reference(ref, name, scenario, controller, record, tmp_path)
    if not (ref / f"{name}.csv.gz").is_file():  # a case re-recorded elsewhere after a change of its system
        pytest.skip(f"no streaming reference of {name} in numeric environment {ref.name}; record with: {RECORD}")
    out = _run(scenario, controller, record, tmp_path / "run")
    expected = gzip.decompress((ref / f"{name}.csv.gz").read_bytes())
    got = (out / "timeseries.csv").read_bytes()
    assert got == expected, f"{name}: the CSV differs from the reference"
    if record:
        want = json.loads((ref / f"{name}.recording.json").read_text())
        have = recording_digest(out / "recording.rrd")
        # Every entity of the reference with the same content; an entity added since (a new
        # signal of a system) is not the logging's business and not compared.
        missing = sorted(set(want["store"]) - set(have["store"]))
        assert not missing, f"{name}: entities missing from the recording: {missing}"
        for entity in want["store"]:
            assert have["store"][entity] == want["store"][entity], f"{name}: {entity} differs from the reference"
        for key, names in want["blueprint"].items():
            if "EyeControls3D" in key:
                assert have["blueprint"].get(key) == names, f"{name}: the 3-D eye differs ({key})"
            else:
                assert set(names) <= set(have["blueprint"].get(key, ())), f"{name}: blueprint {key} lost views"


@pytest.mark.parametrize("name, scenario, controller, record", CASES[:1] + CASES[3:], ids=["measurement2-vdc",
                                                                                     "cart-arm-maneuver-fl"])
def test_streamed_run_equals_the_whole_run_written_at_once(tmp_path, name, scenario, controller, record):
    """In this tree, whatever the systems log: poses streamed in chunks of 64 and the CSV in chunks
    give the recording content and CSV bytes of the log kept whole and written at once."""
    from scenarios import runner
    from scenarios.loop import Simulation
    from scenarios.output import write_csv
    from scenarios.registry import SCENARIOS

    streamed = _run(scenario, controller, record, tmp_path / "streamed")
    config = runner.RunConfig(scenario, controller=controller, duration_s=DURATION_S, seed=0, write=False)
    setup = SCENARIOS[scenario].setup(config)
    log = Simulation(setup.plant, setup.sensors, setup.controller).run(DURATION_S, log_poses=True)
    series = config.system.signals.series_from_log(log)
    whole = tmp_path / "whole"
    whole.mkdir()
    write_csv(whole / "timeseries.csv", config.system.signals.csv_columns(series), series, chunk_rows=10**6)
    runner.write_run_recording(whole / "recording.rrd", config, setup, log, series, recording_id=RUN_ID)
    assert (streamed / "timeseries.csv").read_bytes() == (whole / "timeseries.csv").read_bytes()
    assert recording_digest(streamed / "recording.rrd") == recording_digest(whole / "recording.rrd")


def test_writer_sends_a_body_that_starts_moving_late_like_the_whole_run(tmp_path):
    """A body fixed for the first chunks, then moving: the streamed writer sends its earlier samples
    (its first pose) when it first moves; a body fixed throughout gets one static pose."""
    import mujoco
    import numpy as np

    from systems.boom.model import build_plant
    from scenarios.recording import RecordingWriter, write_recording
    from systems.boom import SYSTEM
    from systems.boom.signals import BODY_ENTITIES, BODY_PATTERNS, SIGNALS

    plant = build_plant()
    model = plant.model
    data = mujoco.MjData(model)
    data.qpos[:] = plant.rest_qpos
    mujoco.mj_kinematics(model, data)
    n = 150
    t = np.arange(n) * 0.002
    poses = np.empty((n, model.nbody, 7))
    poses[:, :, :3], poses[:, :, 3:] = data.xpos, data.xquat
    late, early = model.nbody - 1, model.nbody - 2
    poses[100:, late, 0] += 0.001 * np.arange(n - 100)  # still until sample 100 (chunk 3 of 32)
    poses[:, early, 2] += 0.002 * np.sin(20.0 * t)
    keywords = dict(model=model, table=SIGNALS, recording_name="late", body_entities=BODY_ENTITIES,
                    body_patterns=BODY_PATTERNS, camera=SYSTEM.camera, scene_name=SYSTEM.scene_name,
                    recording_id=RUN_ID)
    series = {"theta": np.sin(t), "u": np.where(t < 0.1, np.nan, t)}
    write_recording(tmp_path / "whole.rrd", t=t, series=series, **keywords)  # no poses: bodies at rest
    writer = RecordingWriter(tmp_path / "streamed.rrd", chunk_rows=32, **keywords)
    for start in range(0, n, 32):
        writer.poses(t[start:start + 32], poses[start:start + 32])
    from scenarios.loop import SimulationLog
    from systems.boom.signals import TRUTH_NAMES

    log = SimulationLog(t=t, truth=np.zeros((n, len(TRUTH_NAMES))), truth_names=TRUTH_NAMES,
                        commands=np.zeros((n, 1)), command_names=("u",), measurements=[], controller={},
                        poses=poses, control_period_s=0.002, timestep_s=0.0005)
    writer.finish(log=dataclasses.replace(log, poses=None), series=series)
    write_recording(tmp_path / "whole_posed.rrd", log=log, series=series, **keywords)
    streamed, whole = recording_digest(tmp_path / "streamed.rrd"), recording_digest(tmp_path / "whole_posed.rrd")
    assert streamed == whole
    assert recording_digest(tmp_path / "whole.rrd") != whole  # the poses are content
    with pytest.raises(ValueError, match="pose samples"):
        bad = RecordingWriter(tmp_path / "bad.rrd", **keywords)
        bad.poses(t[:10], poses[:10])
        bad.finish(t=t, series=series)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["streamed.rrd", "whole.rrd", "whole_posed.rrd"]


def test_the_blueprint_comes_first_in_the_streamed_recording(tmp_path, monkeypatch):
    """A viewer applies a default blueprint only if it comes before the data (one that arrives
    after the viewer made up its own layout is ignored): the recording must be opened with it."""
    import rerun as rr

    calls: list[tuple[int, str, bool]] = []
    for name in ("save", "send_columns", "send_chunks", "log", "send_blueprint"):
        real = getattr(rr.RecordingStream, name)

        def spy(self, *args, _real=real, _name=name, **kwargs):
            calls.append((id(self), _name, kwargs.get("default_blueprint") is not None))
            return _real(self, *args, **kwargs)

        monkeypatch.setattr(rr.RecordingStream, name, spy)
    _run("measurement1", "vdc", True, tmp_path / "run")
    final = calls[-1][0]  # the stream that wrote the recording (the poses went to a side file first)
    mine = [(name, bp) for stream, name, bp in calls if stream == final]
    assert mine[0] == ("save", True)
    assert "send_blueprint" not in [name for name, _ in mine]
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == ["columns.json", "metrics.json", "recording.rrd",
                                                                    "timeseries.csv"]
