"""``python -m systems.boom.export [--segments N] [--out FILE]``: write the plant as MJCF XML.

The plant is built in code (MjSpec) because the boom hinges are tuned to the
FE beam at build time; this writes the result, rest keyframe included, for
inspection or use in other MuJoCo tools (``python -m mujoco.viewer``).  Its
first line is a comment naming the numeric environment it was made in
(:mod:`scenarios.numerics`): the tuned hinges' last digits are the BLAS
kernel's (docs/numerics.md).

Errors are one line on stderr: exit 2 for a bad argument, 3 when FILE
cannot be written (its path and the system's reason), 130/143 when
interrupted; FILE is written to a temporary name beside it and renamed, so
it is never left half-written.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from scenarios.numerics import stamp_line
from systems.boom.model import DEFAULT_SEGMENTS, MAX_SEGMENTS, MIN_SEGMENTS, PlantConfig, to_xml

#: The first line of an exported file: where it was made.
HEADER = "<!-- {} -->\n"


def stamped_xml(config: PlantConfig | None = None) -> str:
    """:func:`systems.boom.model.to_xml` after a comment naming the numeric environment (:data:`HEADER`)."""
    return HEADER.format(stamp_line("the numeric environment this MJCF was generated in (python -m systems.boom.export "
                                    "export; docs/numerics.md)")) + to_xml(config)


def split_header(text: str) -> tuple[str | None, str]:
    """(the fingerprint the first-line comment of an exported file records or ``None``, the MJCF after it)."""
    from scenarios.numerics import made_in

    first, _, rest = text.partition("\n")
    if first.startswith("<!-- ") and first.endswith(" -->") and made_in(first):
        return made_in(first), rest
    return None, text


class _Parser(argparse.ArgumentParser):
    """Errors in one line: ``PROG: error: MESSAGE (see PROG --help)``."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} --help)\n")


def _segments(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if not MIN_SEGMENTS <= value <= MAX_SEGMENTS:
        raise argparse.ArgumentTypeError(f"must be in [{MIN_SEGMENTS}, {MAX_SEGMENTS}], got {text}")
    return value


def _path(text: str) -> Path:
    if not text.strip():
        raise argparse.ArgumentTypeError("must not be empty")
    return Path(text)


def main(argv: list[str] | None = None) -> int:
    parser = _Parser(prog="python -m systems.boom.export", description=__doc__.split("\n")[0])
    p = parser
    p.add_argument("--segments", type=_segments, default=DEFAULT_SEGMENTS,
                   help=f"boom hinges N, in [{MIN_SEGMENTS}, {MAX_SEGMENTS}] (default {DEFAULT_SEGMENTS})")
    p.add_argument("--out", type=_path, default=None, help="file to write (default: stdout)")
    args = parser.parse_args(argv)
    from scenarios._interrupt import Signals
    from scenarios.output import OutputError, check_output_file, write_file

    with Signals() as signals:
        try:
            if args.out is not None:
                # a link, a device (/dev/full, /dev/stdout), a directory: refused, never replaced
                check_output_file(args.out, "MJCF file")
            xml = stamped_xml(PlantConfig(segments=args.segments))
            if args.out is None:
                try:
                    sys.stdout.write(xml)
                    sys.stdout.flush()
                except BrokenPipeError:
                    devnull = os.open(os.devnull, os.O_WRONLY)
                    os.dup2(devnull, sys.stdout.fileno())
                    return 0
            else:
                write_file(args.out, xml, "MJCF file")  # beside the target, renamed when complete
        except OutputError as exc:
            print(f"error: {' '.join(str(exc).split())}", file=sys.stderr)
            return 3
        except OSError as exc:
            why = exc.strerror or str(exc)
            print(f"error: cannot write {args.out}: {' '.join(why.split())}", file=sys.stderr)
            return 3
        except KeyboardInterrupt as exc:
            signum = getattr(exc, "signum", 2)
            print(f"interrupted ({'SIGTERM' if signum == 15 else 'SIGINT'}); nothing written", file=sys.stderr)
            return 128 + signum
    return 128 + signals.received if signals.received is not None else 0


if __name__ == "__main__":
    raise SystemExit(main())
