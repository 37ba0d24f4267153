"""Every failure a user can cause is one line on stderr with a documented exit code (issue 14).

Each bad input is refused at the edge, before anything is simulated or
written: the output directory does not appear.  The CLIs run in-process
(``main(argv)``), so a refusal costs no interpreter start.
"""

from __future__ import annotations

import json
import math
import sys

import pytest

import scenarios.runner as runner
from scenarios.cli import EXIT_MISSING_EXTRA, EXIT_OK, EXIT_OUTPUT, EXIT_USAGE, main


def _call(entry, args, capsys) -> tuple[int, str, str]:
    try:
        code = entry(list(args))
    except SystemExit as exc:
        code = exc.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _one_line(err: str) -> str:
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err and "usage:" not in err
    return lines[0]


@pytest.fixture
def no_simulation(monkeypatch):
    """A refused run must not simulate."""

    def never(*args, **kwargs):
        raise AssertionError("simulated a refused run")

    monkeypatch.setattr(runner.Simulation, "run", never)


RUN_REFUSALS = [
    # (arguments after `run`, exit code, text the line contains)
    (["measurement1", "--duration", "1e9"], EXIT_USAGE, "--duration 1e+09 s is 500,000,000,001 control samples at 500 Hz; allowed: [0.002, 600] s"),
    (["measurement1", "--duration", "1e300"], EXIT_USAGE, "--duration 1e+300 s is 5e+302 control samples"),
    (["measurement1", "--duration", "601"], EXIT_USAGE, "allowed: [0.002, 600] s for measurement1"),
    (["measurement1", "--duration", "1e-9"], EXIT_USAGE, "shorter than one control period (0.002 s); allowed: [0.002, 600] s"),
    (["measurement1", "--duration", "inf"], EXIT_USAGE, "argument --duration: must be > 0 s and finite, got inf"),
    (["measurement1", "--duration", "nan"], EXIT_USAGE, "argument --duration: must be > 0 s and finite"),
    (["measurement1", "--duration", "-1"], EXIT_USAGE, "must be > 0"),
    (["measurement1", "--transition", "inf"], EXIT_USAGE, "argument --transition: must be a time in [0.01, 3600] s, got inf"),
    (["measurement1", "--transition", "1e-300"], EXIT_USAGE, "argument --transition: must be a time in [0.01, 3600] s"),
    (["measurement1", "--option", "transition_s=1e-300"], EXIT_USAGE, "--option transition_s must be a time in [0.01, 3600] s"),
    (["measurement1", "--transition", "3000"], EXIT_USAGE, "measurement1's own duration 3010 s is 1,505,001 control samples"),
    (["measurement1", "--transition", "3", "--option", "transition_s=5"], EXIT_USAGE, "both given"),
    (["valve-step", "--transition", "2"], EXIT_USAGE, "--transition does not apply to valve-step (its options: u_v, x0_m)"),
    (["valve-step", "--controller", "p"], EXIT_USAGE, "--controller does not apply to valve-step"),
    (["free-vibration", "--gains", "thesis"], EXIT_USAGE, "--gains does not apply to free-vibration"),
    (["cart-arm-maneuver", "--transition", "2"], EXIT_USAGE, "--transition does not apply to cart-arm-maneuver"),
    (["cart-arm-maneuver", "--derivatives", "printed"], EXIT_USAGE, "--derivatives does not apply to the cart-arm system"),
    (["measurement1", "--out", ""], EXIT_USAGE, "argument --out: must not be empty"),
    (["measurement1", "--out", "   "], EXIT_USAGE, "argument --out: must not be empty"),
    (["measurement1", "--segments", "1"], EXIT_USAGE, "segments must be an integer in [2, 48], got 1"),
    (["measurement1", "--controller", "pid"], EXIT_USAGE, "must be one of"),
    (["measurement1", "--option", "transiton_s=3"], EXIT_USAGE, "unknown option of measurement1 'transiton_s'"),
    (["measurement1", "--option", "=3"], EXIT_USAGE, "--option must be KEY=VALUE"),
    (["measurement1", "--plant", "segmnts=3"], EXIT_USAGE, "unknown plant option 'segmnts'"),
    (["no-such-scenario"], EXIT_USAGE, "unknown scenario 'no-such-scenario'"),
    ([], EXIT_USAGE, "the following arguments are required: name"),
]


@pytest.mark.parametrize("args, code, text", RUN_REFUSALS, ids=lambda v: " ".join(v) if isinstance(v, list) else None)
def test_bad_run_input_is_one_line(args, code, text, tmp_path, capsys, no_simulation, monkeypatch):
    monkeypatch.chdir(tmp_path)  # `--out ""` would have been the current directory
    out = tmp_path / "out"
    argv = ["run", *args, "--no-progress"]
    if "--out" not in args and args:
        argv += ["--out", str(out)]
    got, stdout, err = _call(main, argv, capsys)
    line = _one_line(err)
    assert got == code and text in line, line
    assert line.startswith("python -m scenarios run: error: ") and line.endswith("(see python -m scenarios run --help)")
    assert stdout == "" and list(tmp_path.iterdir()) == []  # nothing written


@pytest.mark.parametrize("where, text", [
    (".", "is the current directory"),
    ("..", "above the current directory"),
    ("afile", "exists and is not a directory"),
    ("afile/sub", "is not a directory"),
])
def test_bad_output_paths_are_one_line(where, text, tmp_path, capsys, no_simulation, monkeypatch):
    work = tmp_path / "work"
    work.mkdir()
    (work / "afile").write_text("x")
    monkeypatch.chdir(work)
    code, _, err = _call(main, ["run", "valve-step", "--out", where, "--no-progress"], capsys)
    assert code == EXIT_OUTPUT and text in _one_line(err)
    assert sorted(p.name for p in work.iterdir()) == ["afile"] and (work / "afile").read_text() == "x"


@pytest.mark.parametrize("argv, text", [
    ([], "the following arguments are required: COMMAND"),
    (["nope"], "invalid choice: 'nope'"),
    (["boom-modes", "--segments", "1"], "argument --segments: must be in"),
    (["boom-modes", "--length", "inf"], "argument --length: must be a length in [0.1, 20] m"),
    (["describe", "--bogus"], "unrecognized arguments: --bogus"),
    (["list", "extra"], "unrecognized arguments: extra"),
    (["signals", "nope"], "unknown system 'nope'"),
    (["eig"], "the following arguments are required: SYSTEM"),
    (["eig", "nope"], "unknown eig case 'nope'"),
    (["bench", "--controller", "pid"], "--controller must be one of vdc, p"),
    (["bench", "--scenario", "nope"], "argument --scenario: invalid choice: 'nope'"),
])
def test_every_subcommand_reports_argument_errors_in_one_line(argv, text, capsys):
    code, _, err = _call(main, argv, capsys)
    line = _one_line(err)
    assert code == EXIT_USAGE and text in line and ": error: " in line and line.endswith("--help)")


@pytest.mark.parametrize("argv, code, text", [
    (["export"], EXIT_USAGE, "python -m systems.boom.export: error: unrecognized arguments: export"),
    (["--segments", "1"], EXIT_USAGE, "python -m systems.boom.export: error: argument --segments: must be in [2, 48], got 1"),
    (["--segments", "x"], EXIT_USAGE, "not an integer: 'x'"),
    (["--out", ""], EXIT_USAGE, "argument --out: must not be empty"),
    (["--out", "{missing}/plant.xml"], 3,
     "error: cannot write MJCF file '{missing}/plant.xml': its directory '{missing}' does not exist"),
    (["--out", "{tmp}"], 3, "error: MJCF file '{tmp}' is a directory; name a file"),
    (["--out", "{tmp}/link.xml"], 3, "is a symbolic link; it is not followed or replaced"),
    (["--out", "/dev/null"], 3, "error: MJCF file '/dev/null' exists and is not a regular file"),
])
def test_mjcf_export_errors_are_one_line(argv, code, text, tmp_path, capsys):
    from systems.boom.export import main as mjcf_main

    fill = {"missing": str(tmp_path / "missing"), "tmp": str(tmp_path)}
    argv = [a.format(**fill) for a in argv]
    target = tmp_path / "target.xml"
    if "link.xml" in " ".join(argv):  # a link to a file of the user's: not followed, not replaced
        target.write_text("keep")
        (tmp_path / "link.xml").symlink_to(target)
    got, _, err = _call(mjcf_main, argv, capsys)
    assert got == code and text.format(**fill) in _one_line(err)
    if target.exists():
        assert target.read_text() == "keep" and (tmp_path / "link.xml").is_symlink()
        assert sorted(p.name for p in tmp_path.iterdir()) == ["link.xml", "target.xml"]
    else:
        assert list(tmp_path.iterdir()) == []


def test_mjcf_export_writes_the_file(tmp_path, capsys):
    from systems.boom.export import main as mjcf_main

    from scenarios.numerics import fingerprint
    from systems.boom.export import split_header

    code, _, err = _call(mjcf_main, ["--segments", "3", "--out", str(tmp_path / "p.xml")], capsys)
    made_in, xml = split_header((tmp_path / "p.xml").read_text())  # a first line naming its numeric environment
    assert code == 0 and err == "" and made_in == fingerprint() and xml.startswith("<mujoco")
    assert [p.name for p in tmp_path.iterdir()] == ["p.xml"]


def test_plot_without_matplotlib_names_the_extra(tmp_path, capsys, monkeypatch):
    from scenarios.plot import main as plot_main

    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import fails as if not installed
    code, _, err = _call(plot_main, [str(tmp_path), "--out", str(tmp_path / "f.png")], capsys)
    assert code == EXIT_MISSING_EXTRA
    assert _one_line(err) == "error: python -m scenarios.plot needs matplotlib: pip install -e '.[plot]'"


@pytest.mark.parametrize("argv, code, text", [
    ([], EXIT_USAGE, "python -m scenarios.plot: error: the following arguments are required: runs, --out"),
    (["{tmp}", "--out", ""], EXIT_USAGE, "argument --out: must not be empty"),
    (["{tmp}", "--out", "f.png", "--t-max", "-1"], EXIT_USAGE, "argument --t-max: must be > 0 s"),
    (["{tmp}/nope", "--out", "f.png"], EXIT_OUTPUT, "error: cannot read run directory {tmp}/nope/timeseries.csv: No such file"),
    (["{tmp}/cart", "--out", "f.png"], EXIT_USAGE, "{tmp}/cart is not a run of a known system"),
])
def test_plot_errors_are_one_line(argv, code, text, tmp_path, capsys):
    pytest.importorskip("matplotlib")
    from scenarios.plot import main as plot_main

    (tmp_path / "cart").mkdir()
    (tmp_path / "cart" / "timeseries.csv").write_text("t,x_cart\n0,0\n")
    argv = [a.format(tmp=tmp_path) for a in argv]
    got, _, err = _call(plot_main, argv, capsys)
    assert got == code and text.format(tmp=tmp_path) in _one_line(err)


def _strict(text: str):
    def refuse(name):
        raise ValueError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def test_run_json_is_strict_json(tmp_path, capsys):
    out = tmp_path / "out"
    code, stdout, err = _call(main, ["run", "measurement1", "--duration", "0.3", "--out", str(out), "--no-record",
                                     "--no-progress", "--json"], capsys)
    assert code == EXIT_OK
    metrics = _strict(stdout)  # no NaN / Infinity
    assert None in metrics.values() and metrics["partial"] is False and len(metrics["run_id"]) == 32
    assert _strict((out / "metrics.json").read_text())["run_id"] == metrics["run_id"]
    # The short run says, in one warning line, which metrics it leaves null.
    lines = err.splitlines()
    assert len(lines) == 2 and lines[0].startswith("warning: ") and "metrics are null" in lines[0]
    assert lines[1] == f"wrote {out}/"


def test_dumps_json_refuses_nothing_and_writes_no_nan():
    from scenarios.output import dumps_json

    text = dumps_json({"a": math.nan, "b": [math.inf, -math.inf, 1.5], "c": {"d": float("nan")}})
    assert _strict(text) == {"a": None, "b": [None, None, 1.5], "c": {"d": None}}


def test_the_exit_codes_are_documented():
    import scenarios.cli as cli

    doc = cli.__doc__
    for code in ("0 ", "1 ", "2 ", "3 ", "4 ", "5 ", "6 ", "130", "143"):
        assert f"\n{code}" in doc, code
    assert (cli.EXIT_USAGE, cli.EXIT_OUTPUT, cli.EXIT_SIMULATION, cli.EXIT_BUSY) == (2, 3, 4, 5)
    assert (cli.EXIT_SIGINT, cli.EXIT_SIGTERM) == (130, 143)


def test_a_simulation_failure_is_one_line(tmp_path, capsys, monkeypatch):
    def diverge(*args, **kwargs):
        raise FloatingPointError("controller returned (nan,) at t=0.1000 s; expected 1 finite values ('u',)")

    monkeypatch.setattr(runner.Simulation, "run", diverge)
    code, _, err = _call(main, ["run", "valve-step", "--out", str(tmp_path / "out"), "--no-progress"], capsys)
    assert code == 4 and _one_line(err).startswith("error: simulation failed: controller returned (nan,)")
    assert list(tmp_path.iterdir()) == []
