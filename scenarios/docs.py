"""README blocks generated from the code: ``python -m scenarios.docs [--check]``.

A generated block sits between ``<!-- generated:KEY -->`` and
``<!-- /generated:KEY -->``; KEY names its generator (:func:`generators`):
``signals:NAME`` is system NAME's CSV column table from its signal table,
and each system adds its own (``System.docs``), e.g. ``cart-arm:paper-tables``.
Without ``--check`` the README is rewritten in place; with it the command
lists the stale blocks and exits 1 if there is any (a test does the same).
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Callable
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"
_BLOCK = re.compile(r"(<!-- generated:(?P<key>[\w:.-]+) -->\n)(?P<body>.*?)(<!-- /generated:(?P=key) -->)", re.S)


def _signals(system: str) -> Callable[[], str]:
    def make() -> str:
        from scenarios.registry import SYSTEMS

        return SYSTEMS[system].signals.markdown()

    return make


def generators() -> dict[str, Callable[[], str]]:
    """Block key → generator: every system's column table (``signals:NAME``) and its ``docs``."""
    from scenarios.registry import SYSTEMS

    out: dict[str, Callable[[], str]] = {}
    for name, system in SYSTEMS.items():
        out[f"signals:{name}"] = _signals(name)
        out.update(system.docs)
    return out


#: Generated blocks whose generator is too slow for this command (or not reproducible bit for bit);
#: each is checked by a slow test instead.  Key → the command that prints it and its check.
CHECKED_ELSEWHERE = {
    "robustness": "python -m scenarios sweep robustness --markdown (tests/scenarios/test_robustness_readme.py, slow)",
    "speed": "python -m scenarios bench --markdown (tests/scenarios/test_speed_table.py, slow, within a band)",
}


#: Blocks ``python -m scenarios.docs`` regenerates but the default README test
#: leaves to a slow test (each costs a minute or more of simulation).
SLOW_BLOCKS = {
    "boom:payload": "tests/systems/boom/vdc/test_payload_sweep.py (slow)",
    "boom:adaptation-groups": "tests/systems/boom/vdc/test_payload_sweep.py (slow)",
}


def render(text: str, *, skip=()) -> tuple[str, list[str]]:
    """``text`` with every generated block regenerated (but those in ``skip``), and the keys that changed."""
    changed: list[str] = []
    gens = generators()

    def repl(m: re.Match) -> str:
        key = m.group("key")
        if key in CHECKED_ELSEWHERE or key in skip:
            return m.group(0)
        if key not in gens:
            raise ValueError(f"README block {key!r} has no generator; known: {', '.join(gens)}")
        body = gens[key]().rstrip("\n") + "\n"
        if body != m.group("body"):
            changed.append(key)
        return m.group(1) + body + m.group(4)

    return _BLOCK.sub(repl, text), changed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m scenarios.docs", description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="only report stale blocks (exit 1 if any)")
    parser.add_argument("--readme", type=Path, default=README)
    args = parser.parse_args(argv)
    text = args.readme.read_text(encoding="utf-8")
    new, changed = render(text)
    if args.check:
        for key in changed:
            print(f"stale: {key}")
        return 1 if changed else 0
    if changed:
        args.readme.write_text(new, encoding="utf-8")
    print(f"updated: {', '.join(changed)}" if changed else "README is current")
    return 0


if __name__ == "__main__":
    sys.exit(main())
