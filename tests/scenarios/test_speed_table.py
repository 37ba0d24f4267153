"""The speed table of docs/speed.md (``python -m scenarios bench --markdown``) against a fresh benchmark.

Timings are not reproducible bit for bit, so ``scenarios.docs`` does not check
this block; this slow test does.  It regenerates the table (measurement 2,
VDC and P, recording on, each time the minimum of 3 runs) and checks the
table's *ratios to bare* ``mj_step`` (same steps, same model, same process),
which carry over between machines, within ±20 %.

Band: three regenerations on the 2-core development machine (idle, after
the compiled controller and sub-steps; each ratio the minimum over 3 runs
of that run's own part over bare ``mj_step``) spread by up to 21 % on
physics + hydraulics, 18 % on sensors, 10-13 % on the totals, and by
0.02-0.04 absolute on the small parts (controller 0.07-0.09, logging
0.08-0.12; the table prints two decimals).  A row passes within ±25 % or
±0.04, whichever is wider.  Setup (~0.05 s), loop overhead, CSV and
recording are printed for information only.
"""

from __future__ import annotations

import pytest

from scenarios import bench, docs

BAND = 0.25
BAND_ABS = 0.04
CHECKED = ("physics + actuators (one compiled kernel)", "controller", "sensors", "logging", "total, vdc", "total, p")


def readme_speed_block() -> str:
    """The ``speed`` block, wherever it is (docs/speed.md)."""
    return docs.block("speed")


def test_readme_speed_block_is_a_bench_table():
    """Fast: the block parses and has every row the benchmark prints."""
    ratios = bench.parse_markdown_ratios(readme_speed_block())
    for label in CHECKED:
        assert label in ratios, label
    assert ratios["bare `mj_step` (same steps)"] == 1.0
    assert all(value > 0.0 for value in ratios.values())


def _synthetic_result() -> dict:
    """A :func:`bench.bench` result with made-up numbers (the parts 0.1, 0.2, ... s over 0.8 s bare)."""
    parts = ("setup", "physics", "actuators", "controller", "sensors", "logging", "loop_overhead", "csv",
             "recording")
    result = {
        "scenario": "measurement2", "controller": "vdc", "record": True, "sim_seconds": 41.0,
        "physics_steps": 82000, "control_steps": 20501, "wall_seconds": 4.0, "real_time_factor": 10.25,
        "bare_mj_step_s": 0.8, "breakdown_s": {k: 0.1 * (i + 1) for i, k in enumerate(parts)},
        "per_call_us": {"mj_step_bare": 9.76, "physics_step": 1.0, "actuators_step": 1.0,
                        "controller_step": 1.0, "sensor_sample": 1.0, "recording_sample": 1.0},
    }
    result["ratios_to_bare_mj_step"] = {k: v / 0.8 for k, v in result["breakdown_s"].items()}
    result["ratios_to_bare_mj_step"]["total"] = 5.0
    return result


def test_markdown_round_trips_through_the_parser():
    """Fast: :func:`bench.markdown` on a synthetic result gives back its ratios."""
    result = _synthetic_result()
    other = dict(result, controller="p", ratios_to_bare_mj_step={"total": 3.25})
    text = bench.markdown([result, other])
    ratios = bench.parse_markdown_ratios(text)
    assert ratios["controller"] == pytest.approx(0.4 / 0.8, abs=0.005)
    assert ratios["total, vdc"] == 5.0 and ratios["total, p"] == 3.25
    assert "82 000 physics steps" in text


def test_parser_reads_the_actuators_labels():
    """Fast: the labels of both layouts (compiled sub-steps or not) as :func:`bench.markdown` prints them."""
    text = "\n".join([
        "| part | ratio to bare `mj_step` | seconds | µs per call |",
        "|---|---|---|---|",
        "| physics + actuators (one compiled kernel) | 1.06 | 0.81 | 9.9 / step |",
        "| actuators | 0.88 | 0.70 | 8.5 / step |",
        "| bare `mj_step` (same steps) | 1 | 0.74 | 9.1 / step |",
        "| **total, vdc** | **1.91** | **1.43** | 28.8× real time |",
        "",
        "| case | N | total / bare | loop / bare | controller / bare | physics / bare | actuators / bare "
        "| sensors / bare | logging / bare | CSV + recording / bare | real time |",
        "| measurement2 vdc, recording | 9 | 2.05 | 1.72 | 0.08 | 0.94 | in physics | 0.13 | 0.10 | 0.36 | 22.1× |",
    ])
    assert bench.parse_markdown_ratios(text) == {"physics + actuators (one compiled kernel)": 1.06,
                                                 "actuators": 0.88, "bare `mj_step` (same steps)": 1.0,
                                                 "total, vdc": 1.91}
    fused = dict(_synthetic_result(), substeps_compiled=True)
    assert "physics + actuators (one compiled kernel)" in bench.parse_markdown_ratios(bench.markdown([fused]))
    unfused = bench.parse_markdown_ratios(bench.markdown([_synthetic_result()]))
    assert {"physics (`mj_step1`/`mj_step2`)", "actuators"} <= set(unfused)


@pytest.mark.slow
def test_readme_speed_ratios_hold_on_this_machine():
    """Slow (~30 s): regenerate and compare the ratios within the band."""
    readme = bench.parse_markdown_ratios(readme_speed_block())
    results = [bench.bench("measurement2", c, repeat=bench.MARKDOWN_REPEAT) for c in ("vdc", "p")]
    fresh = bench.parse_markdown_ratios(bench.markdown(results))
    assert set(fresh) == set(readme)
    off = {label: fresh[label] / readme[label] - 1.0 for label in CHECKED}
    bad = {label: f"{err:+.0%} (docs/speed.md {readme[label]}, now {fresh[label]:.2f})"
           for label, err in off.items() if abs(err) > BAND and abs(fresh[label] - readme[label]) > BAND_ABS}
    assert not bad, (f"docs/speed.md's speed ratios off by more than ±{BAND:.0%} and ±{BAND_ABS}: {bad}; "
                     "run `python -m scenarios bench --markdown`")
