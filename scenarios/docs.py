"""README blocks generated from the code: ``python -m scenarios.docs [--check]``.

A generated block sits between ``<!-- generated:KEY -->`` and
``<!-- /generated:KEY -->``; KEY names its generator (:data:`GENERATORS`),
e.g. ``signals:boom`` is the boom's CSV column table from its signal table.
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


def _paper_tables() -> str:
    """Open-loop eigenvalues of the linearised MuJoCo cart-arms vs seed 004 Tables 1-2."""
    from params.cart_arm_fit import TABLE1, TABLE2, match
    from scenarios.linearize import eigen_of_case

    lines = ["| system | eigenvalue | MuJoCo (FD) | paper | error | ζ MuJoCo | ζ paper |", "|---|---|---|---|---|---|---|"]
    for name, table, label in (("cart-arm", TABLE1, "Table 1"), ("cart-arm-articulated", TABLE2, "Table 2")):
        m = match(eigen_of_case(name, closed_loop=False).eigenvalues, table)
        for k, (model, paper) in enumerate(zip(m.real, table["real"])):
            lines.append(f"| {name} | real pole {k + 1} (1/s) | {model:.4f} | {paper:.4f} ({label}) | "
                         f"{100 * (model / paper - 1):+.2f} % | | |")
        for k, (w, z, (wp, zp)) in enumerate(zip(m.frequencies_rad_s, m.damping_ratios, table["flexible"])):
            lines.append(f"| {name} | mode {k + 1} (rad/s) | {w:.4f} | {wp:.4f} ({label}) | "
                         f"{100 * (w / wp - 1):+.2f} % | {100 * z:.2f} % | {100 * zp:.2f} % |")
    return "\n".join(lines)


#: Block key → generator of its text (without the trailing newline).
GENERATORS: dict[str, Callable[[], str]] = {
    "signals:boom": _signals("boom"),
    "signals:cart-arm": _signals("cart-arm"),
    "cart-arm:paper-tables": _paper_tables,
}


def render(text: str) -> tuple[str, list[str]]:
    """``text`` with every generated block regenerated, and the keys that changed."""
    changed: list[str] = []

    def repl(m: re.Match) -> str:
        key = m.group("key")
        if key not in GENERATORS:
            raise ValueError(f"README block {key!r} has no generator; known: {', '.join(GENERATORS)}")
        body = GENERATORS[key]().rstrip("\n") + "\n"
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
