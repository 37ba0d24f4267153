"""Command-line interface: ``python -m scenarios <command>``.

Commands (stable; tests and tooling rely on them):

``boom-modes [--length M] [--tip-mass KG] [--segments N] [--elements E] [--timestep S] [--retune] [--json]``
    FEM vs MuJoCo on the textbook clamped-free beam.
``describe [--json]``
    The default model as built.
``list``
    The scenarios, one line each.
``bench [--json | --markdown] [--system NAME] [--scenario NAME] [--controller C] [--no-record] [--plant KEY=VALUE]``
    Real-time factor of a system's speed study and its breakdown (:mod:`scenarios.bench`).
``run NAME [--controller C] [--out DIR] [--duration S] [--segments N]
[--seed K] [--gains G] [--derivatives D] [--transition S] [--option KEY=VALUE] [--plant KEY=VALUE]
[--no-record] [--keep-partial] [--no-progress] [--json]``
    Run a scenario; writes ``DIR/timeseries.csv``, ``DIR/columns.json``,
    ``DIR/metrics.json`` and (unless ``--no-record``) ``DIR/recording.rrd``;
    default DIR is ``runs/NAME-CONTROLLER``.  The controllers, gain sets and
    options are the scenario's system's (``list`` shows them).  DIR is
    replaced as a whole, only once the run is complete, and never by two
    runs at once (:mod:`scenarios.output`); an interrupted run leaves it as
    it was and, with ``--keep-partial``, what it simulated in
    ``DIR.partial-<id>/`` (metrics ``"partial": true``).  A run has at least
    one control period and at most :data:`scenarios.runner.MAX_SAMPLES`
    control samples (600 s at 500 Hz); a ``--duration`` shorter than the
    scenario's own that leaves metrics null says so in one warning line.
``export RUN_DIR --format mat|parquet [--out FILE]``
    A run as ``RUN_DIR/timeseries.mat`` (Matlab) or ``.parquet`` (pandas) (:mod:`scenarios.export`).
``eig SYSTEM [--closed-loop] [--segments N] [--json]``
    Eigenvalues of the MuJoCo model linearised by finite differences
    (:mod:`scenarios.linearize`), open loop or with the linear controller.
``parameters SCENARIO``
    The names a sweep or a tune may vary on the scenario (:mod:`scenarios.parameters`).
``signals SYSTEM [--markdown]``
    The system's signal table (the CSV columns with units).
``sweep SPEC --out DIR [--workers N] [--scheduler ADDRESS] [--samples K] [--resume] [--no-progress] [--json]``
    Grid / Monte Carlo sweep on Dask distributed (:mod:`scenarios.sweep`);
    a bad spec is refused (exit 2) before anything runs.
``tune SPEC --out FILE [--workers N] [--scheduler ADDRESS] [--generations G] [--no-progress]``
    CMA-ES over controller gains, each generation one Dask batch (:mod:`scenarios.tune`).

Errors
------
Every failure a user can cause prints one line to stderr
(``... error: MESSAGE``, naming the bad value and what is allowed) and exits
with one of these codes; ``--json`` prints strict JSON (``null`` for NaN
and infinities):

===  ===========================================================================
0    success
1    an internal error (a bug: the traceback is printed)
2    usage: a bad argument, option or value; an option that does not apply;
     a duration outside the run's limits (before anything is simulated or written)
3    output / I-O: the output directory cannot be used or a file cannot be
     written (the path and the system's reason, e.g. "No space left on device")
4    the simulation failed (a non-finite command or state) or ran out of memory
5    busy: another run is writing to the same output directory
6    a missing optional extra (``python -m scenarios.plot``: ``pip install -e '.[plot]'``)
130  interrupted by SIGINT (Ctrl-C): one line, the previous results left as they were
143  interrupted by SIGTERM, likewise
===  ===========================================================================

Rerun's own log output is off (``RUST_LOG=off``) unless ``RUST_LOG`` is set.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import signal
import sys
from pathlib import Path

EXIT_OK, EXIT_USAGE, EXIT_OUTPUT, EXIT_SIMULATION, EXIT_BUSY, EXIT_MISSING_EXTRA = 0, 2, 3, 4, 5, 6
EXIT_SIGINT, EXIT_SIGTERM = 128 + signal.SIGINT, 128 + signal.SIGTERM

#: ``--transition`` bounds (s): at least a few control periods, at most an hour.
MIN_TRANSITION_S, MAX_TRANSITION_S = 0.01, 3600.0


def one_line(text: object) -> str:
    """``text`` on one line (inner newlines and runs of spaces collapsed)."""
    return " ".join(str(text).split())


class Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose errors are one line: ``PROG: error: MESSAGE (see PROG --help)``.

    Sub-parsers made by ``add_subparsers().add_parser`` are of the same class.
    """

    def error(self, message: str):  # type: ignore[override]
        self.exit(EXIT_USAGE, f"{self.prog}: error: {one_line(message)} (see {self.prog} --help)\n")


def exit_code(signum: int) -> int:
    return 128 + int(signum)


from scenarios._interrupt import Signals as _Signals  # noqa: E402  (standard library only)


def argument_type(parse, check, requirement):
    """An argparse ``type``: ``parse`` the text, then require ``check(value)``.

    ``requirement`` is the message's text, or a function giving it (called
    only for the message, so that a bound read from a heavy module, e.g. the
    range of a heavy module, costs nothing at import).
    """

    def convert(text: str):
        try:
            value = parse(text)
        except ValueError:
            kind = "an integer" if parse is int else "a number"
            raise argparse.ArgumentTypeError(f"not {kind}: {text!r}") from None
        if not check(value):
            needed = requirement() if callable(requirement) else requirement
            raise argparse.ArgumentTypeError(f"{needed}, got {text}")
        return value

    return convert


def _path(text: str) -> Path:
    if not text.strip():
        raise argparse.ArgumentTypeError("must not be empty")
    return Path(text)


positive_float = argument_type(float, lambda v: math.isfinite(v) and v > 0.0, "must be > 0 and finite")
nonnegative_float = argument_type(float, lambda v: math.isfinite(v) and v >= 0.0, "must be >= 0 and finite")
_duration = argument_type(float, lambda v: math.isfinite(v) and v > 0.0, "must be > 0 s and finite")
_transition = argument_type(
    float, lambda v: MIN_TRANSITION_S <= v <= MAX_TRANSITION_S,
    f"must be a time in [{MIN_TRANSITION_S:g}, {MAX_TRANSITION_S:g}] s",
)
_seed = argument_type(int, lambda v: v >= 0, "must be >= 0")
_segments = argument_type(int, lambda v: v >= 1, "must be >= 1 (the plant checks its own range)")


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="python -m scenarios", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    from scenarios.registry import SYSTEMS

    for system in SYSTEMS.values():
        for command in system.commands:
            command.add_arguments(sub.add_parser(command.name, help=command.help))

    sub.add_parser("list", help="list the scenarios")
    sub.add_parser("bench", help="time the simulation loop (see scenarios.bench)", add_help=False)

    p = sub.add_parser("eig", help="eigenvalues of the linearised MuJoCo model")
    p.add_argument("name", metavar="SYSTEM", help="linearisation case (see `list`)")
    p.add_argument("--closed-loop", action="store_true", help="with the system's linear controller")
    p.add_argument("--segments", type=int, default=None,
                   help="segments per flexible link, for a case that has them (default: the plant's)")
    p.add_argument("--json", action="store_true", help="print JSON")

    p = sub.add_parser("parameters", help="the names a sweep or a tune may vary on a scenario")
    p.add_argument("name", metavar="SCENARIO", help="scenario name (see `list`)")

    p = sub.add_parser("signals", help="a system's signal table")
    p.add_argument("name", metavar="SYSTEM", help="system name (see `list`)")
    p.add_argument("--markdown", action="store_true", help="the Markdown tables of the docs (pass rates, worst variants)")

    p = sub.add_parser("run", help="run a scenario")
    p.add_argument("name", help="scenario name (see `list`)")
    p.add_argument("--controller", default=None, help="controller of the scenario's system (default: its first)")
    p.add_argument("--out", type=_path, default=None,
                   help="output directory, replaced as a whole (default runs/NAME-CONTROLLER)")
    p.add_argument("--duration", type=_duration, default=None,
                   help="simulated time (s; at least one control period, at most 600 s at 500 Hz)")
    p.add_argument("--segments", type=_segments, default=None, help="rigid segments N of the plant's flexible link(s)")
    p.add_argument("--timestep", type=positive_float, default=None,
                   help="physics step (s) = --plant timestep_s=S (the plant's own model is kept)")
    p.add_argument("--seed", type=_seed, default=0, help="random seed (sensor noise)")
    def per_system(attr):
        return "; ".join(f"{s.name}: {', '.join(getattr(s, attr))}" for s in SYSTEMS.values() if getattr(s, attr))

    p.add_argument("--gains", default=None, help=f"named gain set of the controller ({per_system('gain_sets')})")
    p.add_argument("--adapt", action="store_true",
                   help=f"parameter adaptation with projection (controllers: {per_system('adaptive_controllers')})")
    p.add_argument("--derivatives", default=None,
                   help=f"how the controller forms its derivatives ({per_system('derivative_schemes')}; "
                        "default: the gain set's own)")
    p.add_argument("--transition", type=_transition, default=None,
                   help="path transition time (s); measurement1 default 3 (Fig. 6.1; Ch. 7 says 5)")
    p.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                   help="a scenario option (repeatable; see the scenario's options)")
    p.add_argument("--plant", action="append", default=[], metavar="KEY=VALUE",
                   help="a plant option (repeatable)")
    p.add_argument("--no-record", action="store_true", help="do not write recording.rrd")
    p.add_argument("--keep-partial", action="store_true",
                   help="if interrupted, keep what was simulated in DIR.partial-<id>/")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print the metrics as JSON instead of a table")

    p = sub.add_parser("render", help="a PNG, GIF or MP4 of a run's 3-D scene (MuJoCo offscreen renderer)")
    from scenarios.render import add_arguments as _render_arguments

    _render_arguments(p)

    from scenarios.export import add_arguments as _export_arguments

    _export_arguments(sub.add_parser("export", help="a run as a MAT (Matlab) or Parquet (pandas) file"))

    from scenarios import sweep as _sweep

    _sweep.add_arguments(sub.add_parser("sweep", help="grid / Monte Carlo sweep on Dask distributed"))
    try:
        from scenarios import tune as _tune
    except ImportError:  # pragma: no cover - tune is optional
        _tune = None
    if _tune is not None:
        _tune.add_arguments(sub.add_parser("tune", help="CMA-ES gain tuning over scenarios and perturbed plants"))
    return parser


def _subparser(parser: argparse.ArgumentParser, name: str) -> argparse.ArgumentParser:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action.choices[name]
    return parser


def main(argv: list[str] | None = None) -> int:
    """The CLI; returns the exit code (see the module docstring).

    Called without ``argv`` (the process's entry point: ``python -m scenarios``, ``flexboom``) it
    does not return: :meth:`scenarios._interrupt.Signals.late` ends the process, so that a signal
    after the command is still one line and 128 + signum, never a silent death in the teardown.
    """
    entry = argv is None
    argv = sys.argv[1:] if argv is None else argv
    # Rerun's own log lines (a failing file writer prints three) would break the one-line errors;
    # RUST_LOG set by the user wins.  Read when rerun is first imported, which the commands do lazily.
    os.environ.setdefault("RUST_LOG", "off")
    with _Signals() as signals:
        if not entry:
            return _reported(_guarded(argv, signals), signals)
        try:
            code = _guarded(argv, signals)
        except SystemExit as exc:  # argparse's usage errors and --help (their text already printed)
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else EXIT_USAGE)
        return signals.late(code)  # does not return: the process ends here


def _reported(code: int, signals) -> int:
    if signals.received is not None and code < 128:
        from scenarios._interrupt import signal_name

        print(f"interrupted ({signal_name(signals.received)}) as the command finished", file=sys.stderr)
        return exit_code(signals.received)
    return code


def _guarded(argv: list[str], signals) -> int:
    """``_main`` with every interrupt (and whatever a signal broke, e.g. an import) as one line."""
    try:
        try:
            return _main(argv)
        finally:
            sys.stdout.flush()
    except KeyboardInterrupt as exc:
        signum = getattr(exc, "signum", signal.SIGINT)
        print(f"interrupted ({signal.Signals(signum).name})", file=sys.stderr)
        return exit_code(signum)
    except BrokenPipeError:
        return _broken_pipe()
    except SystemExit:
        raise
    except Exception:
        if signals.received is None:
            raise
        # The signal cut something that then failed (an import, a worker pool): the interrupt is the cause.
        print(f"interrupted ({signal.Signals(signals.received).name})", file=sys.stderr)
        return exit_code(signals.received)


def _broken_pipe() -> int:
    """stdout's reader went away (``| head``): quietly, as the shell's own tools do."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):
        pass
    return EXIT_OK


def _main(argv: list[str]) -> int:
    from scenarios.output import dumps_json

    if argv[:1] == ["bench"]:
        from scenarios.bench import main as bench_main

        return bench_main(argv[1:])
    parser = build_parser()
    args = parser.parse_args(argv)
    from scenarios.registry import SYSTEMS

    for system in SYSTEMS.values():
        for command in system.commands:
            if args.command == command.name:
                return command.run(args)
    if args.command == "parameters":
        from scenarios.parameters import describe_known
        from scenarios.registry import system_of

        try:
            system_of(args.name)
        except ValueError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return EXIT_USAGE
        print(describe_known(args.name))
        return 0
    if args.command == "list":
        from scenarios.registry import SCENARIOS, SYSTEMS, linearizations

        width = max(len(n) for n in SCENARIOS)
        for system in SYSTEMS.values():
            if not system.scenarios:
                continue
            print(f"{system.name}: {system.summary} (controllers: {', '.join(system.controllers)})")
            for scenario in system.scenarios:
                print(f"  {scenario.name:<{width}}  {scenario.summary}")
        print("eig: " + ", ".join(linearizations()))
        return 0
    if args.command == "signals":
        from scenarios.registry import SYSTEMS

        if args.name not in SYSTEMS:
            _subparser(parser, "signals").error(f"unknown system {args.name!r}; known: {', '.join(SYSTEMS)}")
        table = SYSTEMS[args.name].signals
        if args.markdown:
            print(table.markdown())
        else:
            for sig in table:
                if sig.csv:
                    print(f"{sig.name:<22} {sig.unit:<6} {sig.description}")
        return 0
    if args.command == "eig":
        from scenarios.linearize import eig_command

        return eig_command(args, _subparser(parser, "eig"))
    if args.command == "run":
        return _run(args, _subparser(parser, "run"))
    if args.command == "render":
        from scenarios.render import command as render_command

        return render_command(args, _subparser(parser, "render"))
    if args.command == "export":
        from scenarios.export import command as export_command

        return export_command(args, _subparser(parser, "export"))
    if args.command == "sweep":
        from scenarios.sweep import command as sweep_command

        return sweep_command(args, _subparser(parser, "sweep"))
    if args.command == "tune":
        from scenarios.tune import command as tune_command

        return tune_command(args, _subparser(parser, "tune"))
    parser.error(f"unknown command {args.command!r}")
    return EXIT_USAGE


def _key_values(items: list[str], what: str, parser: argparse.ArgumentParser) -> dict:
    """``KEY=VALUE`` strings as a dict; values as int, float, true/false/none or text."""
    out: dict = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            parser.error(f"{what} must be KEY=VALUE, got {item!r}")
        low = text.strip().lower()
        value: object
        if low in ("true", "false"):
            value = low == "true"
        elif low == "none":
            value = None
        else:
            try:
                value = int(text)
            except ValueError:
                try:
                    value = float(text)
                except ValueError:
                    value = text
        if key.strip() in out:
            parser.error(f"{what} {key.strip()} given twice ({out[key.strip()]!r} and {value!r}); give it once")
        out[key.strip()] = value
    return out


def _fields(cls) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)] if dataclasses.is_dataclass(cls) else []


def _check_applicable(args, parser: argparse.ArgumentParser, scenario, system) -> None:
    """Refuse the options that do not apply to ``scenario`` (one line each, exit 2)."""
    options = _fields(scenario.options)
    if args.transition is not None and "transition_s" not in options:
        known = f"its options: {', '.join(options)}" if options else "it has no options"
        parser.error(f"--transition does not apply to {scenario.name} ({known})")
    if args.segments is not None and "segments" not in _fields(system.plant_options):
        parser.error(f"--segments does not apply to the {system.name} system")
    if not scenario.closed_loop:
        for flag, value in (("--controller", args.controller), ("--gains", args.gains),
                            ("--derivatives", args.derivatives)):
            if value is not None:
                parser.error(f"{flag} does not apply to {scenario.name} (an open-loop scenario)")
    if args.gains is not None and not system.gain_sets:
        parser.error(f"--gains does not apply to the {system.name} system")
    if args.derivatives is not None and not system.derivative_schemes:
        parser.error(f"--derivatives does not apply to the {system.name} system")
    if getattr(args, "adapt", False):
        if not scenario.closed_loop:
            parser.error(f"--adapt does not apply to {scenario.name} (an open-loop scenario)")
        if not system.adaptive_controllers:
            parser.error(f"--adapt does not apply to the {system.name} system")


def _check_transition(value, flag: str, parser: argparse.ArgumentParser) -> None:
    if value is None:
        return
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    if not ok or not MIN_TRANSITION_S <= value <= MAX_TRANSITION_S:
        parser.error(f"{flag} must be a time in [{MIN_TRANSITION_S:g}, {MAX_TRANSITION_S:g}] s, got {value!r}")


def _run(args, parser: argparse.ArgumentParser) -> int:
    from scenarios.output import OutputBusy, OutputError, dumps_json, os_error_text
    from scenarios.registry import SCENARIOS, system_of
    from scenarios.runner import RunConfig, RunConfigError, RunInterrupted, run
    from scenarios.signals import format_summary

    if args.name not in SCENARIOS:
        parser.error(f"unknown scenario {args.name!r}; known: {', '.join(SCENARIOS)}")
    scenario, system = SCENARIOS[args.name], system_of(args.name)
    _check_applicable(args, parser, scenario, system)
    options = _key_values(args.option, "--option", parser)
    plant = _key_values(args.plant, "--plant", parser)
    if "transition_s" in options:
        if args.transition is not None:
            parser.error("--transition and --option transition_s=... both given; give one")
        _check_transition(options["transition_s"], "--option transition_s", parser)
    if args.transition is not None:
        options["transition_s"] = args.transition
    if args.segments is not None:
        if "segments" in plant:
            parser.error("--segments and --plant segments=... both given; give one")
        plant["segments"] = args.segments
    if args.timestep is not None:
        if "timestep_s" in plant:
            parser.error("--timestep and --plant timestep_s=... both given; give one")
        plant["timestep_s"] = args.timestep
    try:
        controller = args.controller if args.controller is not None else system.default_controller
        if controller not in system.controllers:
            raise ValueError(f"--controller must be one of {', '.join(system.controllers)} for {args.name!r}, "
                             f"got {controller!r}")
        settings = None
        adapt = getattr(args, "adapt", False)
        if adapt and controller not in system.adaptive_controllers:
            raise ValueError(f"--adapt applies to the {', '.join(system.adaptive_controllers)} controller, "
                             f"not {controller!r}")
        if args.gains is not None or args.derivatives is not None or adapt:
            extra = {} if args.derivatives is None else {"derivatives": args.derivatives}
            if adapt:
                extra["adapt"] = True
            settings = system.controller_settings(controller, args.gains, **extra)
        config = RunConfig(
            scenario=args.name,
            controller=controller,
            out_dir=args.out,
            duration_s=args.duration,
            seed=args.seed,
            record=not args.no_record,
            plant=plant,
            options=options,
            settings=settings,
            keep_partial=args.keep_partial,
        )
    except (ValueError, TypeError) as exc:
        parser.error(str(exc))
    except RecursionError:  # a gain file whose base leads back to itself
        parser.error(f"--gains {args.gains!r}: its base never ends in a gain set (a file whose base is itself, "
                     f"or a cycle of files); name a gain set as the base")
    from scenarios.progress import FractionBar, shown

    from scenarios import warmup

    try:
        first_run = warmup.prepare(system.name, args.name, controller)
    except ValueError as exc:
        parser.error(str(exc))
    if first_run is not None:
        print(one_line(f"note: {first_run}"), file=sys.stderr)
    bar = FractionBar(args.name) if shown(not args.no_progress) else None
    age_at_run = _process_age_s()
    try:
        result = run(config, progress=bar)
    except RunConfigError as exc:
        message = str(exc)
        if exc.option == "duration" and message.startswith("duration "):
            message = "--" + message
        parser.error(message)
    except OutputBusy as exc:
        _error(bar, exc)
        return EXIT_BUSY
    except OutputError as exc:
        _error(bar, exc)
        return EXIT_OUTPUT
    except OSError as exc:  # anything the output layer did not name itself
        _error(bar, os_error_text(exc))
        return EXIT_OUTPUT
    except MemoryError:
        _error(bar, "out of memory while simulating; give a shorter --duration or --no-record")
        return EXIT_SIMULATION
    except (ValueError, FloatingPointError) as exc:
        _error(bar, f"simulation failed: {exc}")
        return EXIT_SIMULATION
    except RunInterrupted as exc:
        if bar is not None:
            bar.end_line()
        name = signal.Signals(exc.signum).name
        if exc.committed:
            what = f"after the run was complete: {exc.out_dir} holds it"
        else:
            what = f"after {exc.simulated_s:.3g} s simulated: {exc.out_dir} left as it was"
            if exc.partial_dir is not None:
                what += f"; what was simulated is in {exc.partial_dir}"
            elif exc.partial_error is not None:
                what += f"; the partial run could not be kept ({exc.partial_error})"
        print(one_line(f"interrupted ({name}) {what}"), file=sys.stderr)
        return exit_code(exc.signum)
    except KeyboardInterrupt as exc:  # before the output directory was opened
        if bar is not None:
            bar.end_line()
        signum = getattr(exc, "signum", signal.SIGINT)
        print(f"interrupted ({signal.Signals(signum).name}) before simulating; nothing written", file=sys.stderr)
        return exit_code(signum)
    if first_run is None and os.environ.get("NUMBA_DISABLE_JIT", "0") in ("", "0") and not os.environ.get(
            "FLEXBOOM_PYTHON_KERNELS"):
        warmup.mark_compiled(system.name, controller)  # numba's cache now holds what this run compiled
    try:
        m = result.metrics
        if age_at_run is not None and m.get("setup_s") is not None:
            # The process's, not the run's (metrics.json has the run's set-up only): printed, not written.
            m = {**m, "startup_s": age_at_run + m["setup_s"]}
        title = f"{m['scenario']} ({m['controller']}), {m['duration_s']:.1f} s simulated"
        print(dumps_json(m) if args.json else format_summary(m, system.metrics, title=title))
        for note in result.notes:
            print(one_line(f"warning: {note}"), file=sys.stderr)
        if result.out_dir is not None:
            print(f"wrote {result.out_dir}/", file=sys.stderr)
    except KeyboardInterrupt as exc:  # the run is complete and in place: say so
        signum = getattr(exc, "signum", signal.SIGINT)
        where = f": {result.out_dir} holds it" if result.out_dir is not None else ""
        print(f"interrupted ({signal.Signals(signum).name}) after the run was complete{where}", file=sys.stderr)
        return exit_code(signum)
    return EXIT_OK


def _process_age_s() -> float | None:
    """Seconds since this process started (Linux ``/proc``, 10 ms resolution); None where unknown."""
    try:
        with open("/proc/self/stat", encoding="ascii") as fh:
            fields = fh.read().rsplit(")", 1)[1].split()  # after the command name, which may hold spaces
        with open("/proc/uptime", encoding="ascii") as fh:
            uptime_s = float(fh.read().split()[0])
        return uptime_s - int(fields[19]) / os.sysconf("SC_CLK_TCK")  # field 22: start time, clock ticks
    except (OSError, ValueError, IndexError, AttributeError):
        return None


def _error(bar, exc) -> None:
    if bar is not None:
        bar.end_line()
    print(one_line(f"error: {exc}"), file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
