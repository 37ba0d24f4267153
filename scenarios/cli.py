"""Command-line interface: ``python -m scenarios <command>``.

Commands (stable; tests and tooling rely on them):

``boom-modes [--length M] [--tip-mass KG] [--segments N] [--elements E] [--json]``
    FEM vs MuJoCo on the textbook clamped-free beam.
``describe [--json]``
    The default model as built.
``list``
    The scenarios, one line each.
``bench [--json] [--scenario NAME] [--controller vdc|p] [--no-record]``
    Real-time factor of a fixed run and its breakdown (:mod:`scenarios.bench`).
``run NAME [--controller C] [--out DIR] [--duration S] [--segments N]
[--seed K] [--gains G] [--derivatives D] [--transition S] [--option KEY=VALUE] [--plant KEY=VALUE]
[--no-record] [--no-progress] [--json]``
    Run a scenario; writes ``DIR/timeseries.csv``, ``DIR/metrics.json`` and
    (unless ``--no-record``) ``DIR/recording.rrd``; default DIR is
    ``runs/NAME-CONTROLLER``.  The controllers, gain sets and options are
    the scenario's system's (``list`` shows them).
``eig SYSTEM [--closed-loop] [--json]``
    Eigenvalues of the MuJoCo model linearised by finite differences
    (:mod:`scenarios.linearize`), open loop or with the linear controller.
``signals SYSTEM [--markdown]``
    The system's signal table (the CSV columns with units).

Errors in the arguments print one line to stderr and exit with code 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def _argument(parse, check, requirement: str):
    """An argparse ``type``: ``parse`` the text, then require ``check(value)``."""

    def convert(text: str):
        try:
            value = parse(text)
        except ValueError:
            kind = "an integer" if parse is int else "a number"
            raise argparse.ArgumentTypeError(f"not {kind}: {text!r}") from None
        if not check(value):
            raise argparse.ArgumentTypeError(f"{requirement}, got {text}")
        return value

    return convert


def _segments_range():
    from mjcf.model import MAX_SEGMENTS, MIN_SEGMENTS

    return MIN_SEGMENTS, MAX_SEGMENTS


_positive_float = _argument(float, lambda v: v > 0.0, "must be > 0")
_nonnegative_float = _argument(float, lambda v: v >= 0.0, "must be >= 0")
_seed = _argument(int, lambda v: v >= 0, "must be >= 0")
_elements = _argument(int, lambda v: 1 <= v <= 400, "must be in [1, 400]")
_segments = _argument(
    int,
    lambda v: _segments_range()[0] <= v <= _segments_range()[1],
    "must be in [{}, {}]".format(*_segments_range()),
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m scenarios", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("boom-modes", help="FEM vs MuJoCo on the textbook clamped-free beam")
    p.add_argument("--length", type=_positive_float, default=None, help="flexible length (m); default: the boom's span")
    p.add_argument("--tip-mass", type=_nonnegative_float, default=None, help="point tip mass (kg); default 60")
    p.add_argument("--segments", type=_segments, default=None, help="MuJoCo hinges N")
    p.add_argument("--elements", type=_elements, default=None, help="FE elements")
    p.add_argument("--json", action="store_true", help="print JSON")

    p = sub.add_parser("describe", help="describe the default model as built")
    p.add_argument("--json", action="store_true", help="print JSON")

    sub.add_parser("list", help="list the scenarios")
    sub.add_parser("bench", help="time the simulation loop (see scenarios.bench)", add_help=False)

    p = sub.add_parser("eig", help="eigenvalues of the linearised MuJoCo model")
    p.add_argument("name", metavar="SYSTEM", help="linearisation case (see `list`)")
    p.add_argument("--closed-loop", action="store_true", help="with the system's linear controller")
    p.add_argument("--json", action="store_true", help="print JSON")

    p = sub.add_parser("signals", help="a system's signal table")
    p.add_argument("name", metavar="SYSTEM", help="system name (see `list`)")
    p.add_argument("--markdown", action="store_true", help="the README's Markdown table")

    p = sub.add_parser("run", help="run a scenario")
    p.add_argument("name", help="scenario name (see `list`)")
    p.add_argument("--controller", default=None, help="controller of the scenario's system (default: its first)")
    p.add_argument("--out", type=Path, default=None, help="output directory (default runs/NAME-CONTROLLER)")
    p.add_argument("--duration", type=_positive_float, default=None, help="simulated time (s)")
    p.add_argument("--segments", type=_segments, default=None, help="boom hinges N of the plant")
    p.add_argument("--seed", type=_seed, default=0, help="random seed (sensor noise)")
    p.add_argument("--gains", default=None, help="named gain set of the controller (boom VDC: thesis, tuned)")
    p.add_argument("--derivatives", default=None,
                   help="how the controller forms its derivatives (boom VDC: printed = the thesis' backward "
                        "differences, eq. 5.13, 5.20-5.21; regularised; default: the gain set's own)")
    p.add_argument("--transition", type=_positive_float, default=None,
                   help="path transition time (s); measurement1 default 3 (Fig. 6.1; Ch. 7 says 5)")
    p.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                   help="a scenario option (repeatable; see the scenario's options)")
    p.add_argument("--plant", action="append", default=[], metavar="KEY=VALUE",
                   help="a plant option (repeatable)")
    p.add_argument("--no-record", action="store_true", help="do not write recording.rrd")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print the metrics as JSON instead of a table")
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["bench"]:
        from scenarios.bench import main as bench_main

        return bench_main(argv[1:])
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command == "boom-modes":
        from scenarios.boom_modes import TextbookCase, compare, format_table

        case = TextbookCase.default(
            length_m=args.length, tip_mass_kg=args.tip_mass, segments=args.segments, elements=args.elements
        )
        result = compare(case)
        print(json.dumps(result, indent=2) if args.json else format_table(result))
        return 0
    if args.command == "describe":
        from scenarios.describe import describe, format_table

        desc = describe()
        print(json.dumps(desc, indent=2) if args.json else format_table(desc))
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
            parser.error(f"unknown system {args.name!r}; known: {', '.join(SYSTEMS)}")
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

        return eig_command(args, parser)
    if args.command == "run":
        return _run(args, parser)
    parser.error(f"unknown command {args.command!r}")
    return 2


class _ProgressBar:
    """A one-line progress bar on stderr."""

    def __init__(self, label: str, width: int = 40) -> None:
        self.label, self.width, self._last = label, width, -1

    def __call__(self, fraction: float) -> None:
        filled = int(self.width * fraction)
        if filled == self._last and fraction < 1.0:
            return
        self._last = filled
        sys.stderr.write(f"\r{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {100 * fraction:5.1f}%")
        if fraction >= 1.0:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _key_values(items: list[str], what: str, parser: argparse.ArgumentParser) -> dict:
    """``KEY=VALUE`` strings as a dict; values as int, float, true/false/none or text."""
    out: dict = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key:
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
        out[key.strip()] = value
    return out


def _run(args, parser: argparse.ArgumentParser) -> int:
    from scenarios.output import OutputError
    from scenarios.registry import SCENARIOS, system_of
    from scenarios.runner import RunConfig, run
    from scenarios.signals import format_summary

    if args.name not in SCENARIOS:
        parser.error(f"unknown scenario {args.name!r}; known: {', '.join(SCENARIOS)}")
    system = system_of(args.name)
    options = _key_values(args.option, "--option", parser)
    plant = _key_values(args.plant, "--plant", parser)
    if args.transition is not None:
        options["transition_s"] = args.transition
    if args.segments is not None:
        plant["segments"] = args.segments
    try:
        controller = args.controller if args.controller is not None else system.default_controller
        if controller not in system.controllers:
            raise ValueError(f"--controller must be one of {', '.join(system.controllers)} for {args.name!r}, "
                             f"got {controller!r}")
        settings = None
        if args.gains is not None and not system.gain_sets:
            raise ValueError(f"--gains does not apply to the {system.name} system")
        if args.derivatives is not None and not system.derivative_schemes:
            raise ValueError(f"--derivatives does not apply to the {system.name} system")
        if args.gains is not None or args.derivatives is not None:
            extra = {} if args.derivatives is None else {"derivatives": args.derivatives}
            settings = system.settings(controller, args.gains, **extra)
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
        )
    except (ValueError, TypeError) as exc:
        parser.error(str(exc))
    show = not args.no_progress and sys.stderr.isatty()
    try:
        result = run(config, progress=_ProgressBar(args.name) if show else None)
    except OutputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 3
    except (ValueError, FloatingPointError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 4
    m = result.metrics
    title = f"{m['scenario']} ({m['controller']}), {m['duration_s']:.1f} s simulated"
    print(json.dumps(m, indent=2) if args.json else format_summary(m, system.metrics, title=title))
    if result.out_dir is not None:
        print(f"wrote {result.out_dir}/", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
