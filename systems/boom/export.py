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
import tempfile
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


def _write(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".", prefix=f".{path.name}-", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def main(argv: list[str] | None = None) -> int:
    parser = _Parser(prog="python -m systems.boom.export", description=__doc__.split("\n")[0])
    p = parser
    p.add_argument("--segments", type=_segments, default=DEFAULT_SEGMENTS,
                   help=f"boom hinges N, in [{MIN_SEGMENTS}, {MAX_SEGMENTS}] (default {DEFAULT_SEGMENTS})")
    p.add_argument("--out", type=_path, default=None, help="file to write (default: stdout)")
    args = parser.parse_args(argv)
    try:
        if args.out is not None and (args.out.is_dir() or not args.out.parent.is_dir()):
            why = "Is a directory" if args.out.is_dir() else f"{args.out.parent} is not a directory"
            print(f"error: cannot write {args.out}: {why}", file=sys.stderr)
            return 3
        xml = stamped_xml(PlantConfig(segments=args.segments))
        if args.out is None:
            sys.stdout.write(xml)
        else:
            try:
                _write(args.out, xml)
            except OSError as exc:
                why = exc.strerror or str(exc)
                print(f"error: cannot write {args.out}: {' '.join(why.split())}", file=sys.stderr)
                return 3
    except KeyboardInterrupt:
        print("interrupted (SIGINT)", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
