"""Flat memory (issue 12): what a run keeps per sample, and the streamed writers.

The peak-RSS figures (whole runs of 20 s and 80 s in fresh interpreters)
are a benchmark (``python -m scenarios bench --json``, ``memory``); these
tests check the mechanisms with ``tracemalloc`` (numpy reports its buffers
to it), with bounds far from the measured values, not timings.
"""

from __future__ import annotations

import tracemalloc
from collections import namedtuple

import numpy as np
import pytest

from scenarios.loop import PackedRecords, Simulation, _LogBuilder
from scenarios.output import write_csv


def _traced_peak(fn) -> int:
    """Peak traced bytes above the start while ``fn()`` runs."""
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        start = tracemalloc.get_traced_memory()[0]
        fn()
        return tracemalloc.get_traced_memory()[1] - start
    finally:
        tracemalloc.stop()


@pytest.mark.parametrize("compiled", [True, False])
def test_csv_is_written_in_chunks_not_built_whole(tmp_path, monkeypatch, compiled):
    """The peak is a few chunks (rows, their text, the formatter's buffer; with the compiled formatter up to
    three chunks in flight between its two threads and the writer), the same for a file twice as long."""
    if not compiled:
        import scenarios.output as output

        monkeypatch.setattr(output, "_csv_formatter", lambda: None)
    m = 40
    write_csv(tmp_path / "warm.csv", ["a"], {"a": np.zeros(3)})  # the formatter's import and kernel load
    peaks, sizes = [], []
    for n in (20_000, 40_000):
        table = np.random.default_rng(0).standard_normal((n, m))
        data = {f"c{j}": table[:, j] for j in range(m)}
        path = tmp_path / f"{n}.csv"
        peaks.append(_traced_peak(lambda: write_csv(path, list(data), data, chunk_rows=1024)))
        sizes.append(path.stat().st_size)
    assert sizes[0] > 10_000_000
    # A chunk: 1024 x 40 floats = 0.33 MB and a formatter buffer of 1 MB (25 bytes per value at most), three
    # in flight: ~4 MB (measured 4.1 MB; Python's savetxt 0.5 MB), not the text (12-24 MB).
    assert peaks[1] < 1.25 * peaks[0] + 100_000, peaks
    assert peaks[1] < 6_000_000, (peaks, sizes)


def test_csv_bytes_do_not_depend_on_the_chunking(tmp_path):
    t = np.arange(1001) * 0.002
    data = {"t": t, "x": np.sin(t) * 1e-7, "y": np.where(t > 1.0, np.nan, np.exp(t)), "z": -np.cos(t) * 1e9}
    texts = []
    for chunk in (1, 7, 1000, 1001, 10**6):
        write_csv(tmp_path / f"{chunk}.csv", list(data), data, chunk_rows=chunk)
        texts.append((tmp_path / f"{chunk}.csv").read_bytes())
    assert all(text == texts[0] for text in texts)
    assert texts[0].startswith(b"t,x,y,z\n0,0,1,-1000000000\n")
    with pytest.raises(ValueError, match="chunk_rows"):
        write_csv(tmp_path / "bad.csv", list(data), data, chunk_rows=0)


def test_a_run_keeps_arrays_not_per_sample_objects():
    """Traced peak memory per extra sample of a closed-loop run ≈ 8 bytes per logged value.

    A first run takes what a process allocates once (kernels, caches), so that the two measured runs
    differ only by their samples (without it the first measured run carried ~15 MB of first-time
    allocations and the difference was negative: the check could not fail)."""
    from scenarios.registry import SCENARIOS
    from scenarios.runner import RunConfig

    config = RunConfig("measurement2", controller="vdc", write=False, record=False)
    grown = []
    for duration in (0.2, 0.6, 1.4):
        setup = SCENARIOS["measurement2"].setup(config)
        simulation = Simulation(setup.plant, setup.sensors, setup.controller)
        box = {}
        grown.append(_traced_peak(lambda: box.setdefault("log", simulation.run(duration))))
        log = box["log"]
    assert isinstance(log.measurements, PackedRecords)
    values = 1 + log.truth.shape[1] + log.commands.shape[1] + len(log.controller) + log.measurements._rows.shape[1]
    per_sample = (grown[2] - grown[1]) / 400.0  # 0.8 s more = 400 samples
    # measured 1207 bytes for 115 values (1.31 × 8 B: the log's arrays, their growth and the sensors' noise
    # blocks); per-sample objects (a record or a dict per sample) would be several kB
    assert 0 < per_sample < 1.6 * 8 * values, (per_sample, values)


Inner = namedtuple("Inner", "a b")
Record = namedtuple("Record", "t x pair nested tail")


def _record(k: float) -> Record:
    return Record(k, -0.0 if k == 0 else k / 3, (k, 2.0 * k), ((1.5, k), (float("nan"), k)), Inner(k, 7.0))


def test_packed_measurements_rebuild_the_same_records():
    builder = _LogBuilder(5, ("q",), ("u",), 1, keep_poses=False, control_period_s=0.002, timestep_s=0.0005)
    records = [_record(float(k)) for k in range(5)]
    builder.start_measurements(records[0])
    assert builder.meas_rows is not None and builder.meas_rows.shape == (5, 10)
    for k, r in enumerate(records):
        builder.meas_rows[k] = builder.flatten(r)
    packed = builder.measurements(5)
    assert isinstance(packed, PackedRecords) and len(packed) == 5
    for got, want in zip(packed, records):
        assert type(got) is Record and type(got.tail) is Inner
        assert repr(got) == repr(want)  # NaN and -0.0 included, bit for bit
    assert repr(packed[1:3]) == repr(records[1:3])
    assert repr(packed[-1]) == repr(records[-1])


def test_measurements_that_are_not_float_records_are_kept_as_objects():
    builder = _LogBuilder(3, (), (), 1, keep_poses=False, control_period_s=0.002, timestep_s=0.0005)
    builder.start_measurements(Record(0, 1.0, (1.0, 2.0), ((1.0, 1.0), (1.0, 1.0)), Inner(1.0, 1.0)))  # int t
    assert builder.meas_list == [] and builder.meas_rows is None


def test_a_measurement_of_another_shape_unpacks_the_log():
    builder = _LogBuilder(3, (), (), 1, keep_poses=False, control_period_s=0.002, timestep_s=0.0005)
    first = _record(0.0)
    builder.start_measurements(first)
    builder.meas_rows[0] = builder.flatten(first)
    builder.unpack_measurements(1)
    other = ("something", "else")
    builder.meas_list.append(other)
    got = builder.measurements(2)
    assert repr(got[0]) == repr(first) and got[1] == other


def test_pose_sink_and_log_poses_are_exclusive():
    from scenarios.registry import SCENARIOS
    from scenarios.runner import RunConfig

    setup = SCENARIOS["valve-step"].setup(RunConfig("valve-step", write=False, record=False))
    simulation = Simulation(setup.plant, setup.sensors, setup.controller)
    with pytest.raises(ValueError, match="exclusive"):
        simulation.run(0.01, log_poses=True, pose_sink=lambda t, p: None)
    chunks = []
    log = simulation.run(0.02, pose_sink=lambda t, p: chunks.append((t.copy(), p.copy())), chunk_samples=4)
    assert log.poses is None
    assert [len(t) for t, _ in chunks] == [4, 4, 3]  # 11 samples
    np.testing.assert_array_equal(np.concatenate([t for t, _ in chunks]), log.t)
