"""Generated blocks of the documentation pages: ``python -m scenarios.docs [--check] [KEY ...]``.

The pages are ``README.md`` and every ``docs/*.md``.  A generated block sits
between ``<!-- generated:KEY -->`` and ``<!-- /generated:KEY -->`` (a note may
follow the key in the opening marker); KEY names its generator
(:func:`generators`): ``signals:NAME`` is system NAME's CSV column table from
its signal table, ``registry:scenarios`` the README's table of every system's
scenarios, and each system adds its own (``System.docs``), e.g.
``cart-arm:paper-tables``.

A block lives in exactly one page and is found there by its marker, wherever
it is.  A generator whose block is in no page yet has a home (:func:`homes`):
a system's blocks go to ``docs/<package>.md`` (``systems.cart_arm`` →
``docs/cart_arm.md``), the framework's to the page :data:`FRAMEWORK_HOMES`
names (a sweep's table: the page of the system its spec runs);
``python -m scenarios.docs`` appends the block there (creating the page
if need be), so a new system's column table appears by itself.

Without ``--check`` every page is rewritten in place; with it the command
lists the stale and the missing blocks and exits 1 if there is any (a test
does the same).  KEY arguments restrict the run to those blocks.

Numeric environments (:mod:`scenarios.numerics`, ``docs/numerics.md``): a
block whose numbers are computed carries the fingerprint of the environment
it was generated in, in its opening marker (``<!-- generated:KEY
numerics=FINGERPRINT -->``, written here).  Where the current fingerprint is
another one and the block comes out different, it is not stale but
*unverifiable here* (the last digits of a number may be the BLAS kernel's):
the check lists it apart and does not fail on it.  The framework's own
blocks (:data:`NUMERICS_FREE`) are formatted from declarations alone, carry
no fingerprint and are compared in every environment.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
_STAMP = re.compile(r" numerics=(?P<fp>[0-9a-f]{16})")
#: Blocks the framework formats from declarations alone (tables of names and units, no arithmetic):
#: the same in every numeric environment, so they carry no fingerprint (key, or key prefix ending in ":").
NUMERICS_FREE = ("registry:scenarios", "signals:")
_BLOCK = re.compile(r"(<!-- generated:(?P<key>[\w:.-]+)(?P<note>(?: [^>]*?)?) -->\n)(?P<body>.*?)"
                    r"(<!-- /generated:(?P=key) -->)", re.S)


def pages(root: Path = ROOT) -> list[Path]:
    """The documentation pages: ``README.md``, then ``docs/*.md`` by name."""
    return [root / "README.md", *sorted((root / "docs").glob("*.md"))]


def _signals(system: str) -> Callable[[], str]:
    def make() -> str:
        from scenarios.registry import SYSTEMS

        return SYSTEMS[system].signals.markdown()

    return make


def _system_packages() -> dict[str, str]:
    """System name → the last part of its package (``cart-arm`` → ``cart_arm``)."""
    from scenarios.registry import SYSTEM_PACKAGES

    return {importlib.import_module(p).SYSTEM.name: p.rsplit(".", 1)[-1] for p in SYSTEM_PACKAGES}


def scenarios_table() -> str:
    """The README's table of every system's scenarios and controllers (from the registry; runs nothing)."""
    from scenarios.registry import SYSTEMS

    packages = _system_packages()
    lines = ["| system | scenario | controllers | what |", "|---|---|---|---|"]
    for name, system in SYSTEMS.items():
        first, *others = system.controllers
        controllers = ", ".join([f"`{first}`" + (" (default)" if others else ""), *(f"`{c}`" for c in others)])
        for i, scenario in enumerate(system.scenarios):
            cell = f"[{name}](docs/{packages[name]}.md)" if i == 0 else ""
            ctrl = controllers if scenario.closed_loop else "open loop"
            lines.append(f"| {cell} | `{scenario.name}` | {ctrl} | {scenario.summary.replace('|', '/')} |")
    return "\n".join(lines)


#: Homes (page relative to the repository) of the blocks no system declares; a sweep's
#: table (:data:`SWEEP_BLOCKS`) goes to the page of the system its spec runs.
FRAMEWORK_HOMES = {
    "registry:scenarios": "README.md",
    "speed": "docs/speed.md",
}

#: Blocks that are the table of a shipped sweep spec (block key → spec name).
SWEEP_BLOCKS = {"robustness": "robustness"}


def generators() -> dict[str, Callable[[], str]]:
    """Block key → generator: the scenarios table, every system's column table (``signals:NAME``) and its ``docs``."""
    from scenarios.registry import SYSTEMS

    out: dict[str, Callable[[], str]] = {"registry:scenarios": scenarios_table}
    for name, system in SYSTEMS.items():
        out[f"signals:{name}"] = _signals(name)
        out.update(system.docs)
    return out


def homes() -> dict[str, tuple[str, str]]:
    """Block key → (page relative to the repository, the title a new page gets) for every known block."""
    from scenarios.registry import SYSTEMS

    from scenarios.registry import system_of
    from scenarios.sweep import load_spec

    out = {key: (page, "flexboom") for key, page in FRAMEWORK_HOMES.items()}
    system_home = {}
    for name, package in _system_packages().items():
        system = SYSTEMS[name]
        system_home[name] = home = (f"docs/{package}.md", f"{name} — {system.summary}")
        out[f"signals:{name}"] = home
        out.update({key: home for key in system.docs})
    for key, spec in SWEEP_BLOCKS.items():
        out[key] = system_home[system_of(load_spec(spec).scenario).name]
    return out


#: Generated blocks whose generator is too slow for this command (or not reproducible bit for bit);
#: each is checked by a slow test instead.  Key → the command that prints it and its check.
CHECKED_ELSEWHERE = {
    "robustness": "python -m scenarios sweep robustness --markdown (tests/scenarios/test_robustness_readme.py, slow)",
    "speed": "python -m scenarios bench --markdown (tests/scenarios/test_speed_table.py, slow, within a band)",
}


#: Blocks ``python -m scenarios.docs`` regenerates but the default docs test
#: leaves to a slow test (each costs a minute or more of simulation).
def _slow_blocks() -> dict[str, str]:
    from scenarios.registry import SYSTEMS

    return {key: check for system in SYSTEMS.values() for key, check in system.slow_docs.items()}


SLOW_BLOCKS = _slow_blocks()


def numerics_free(key: str) -> bool:
    """Whether block ``key`` is one of :data:`NUMERICS_FREE` (no fingerprint, compared everywhere)."""
    return any(key == k or (k.endswith(":") and key.startswith(k)) for k in NUMERICS_FREE)


def stamp_of(marker: str) -> str | None:
    """The fingerprint an opening marker records (``numerics=...``), or ``None``."""
    m = _STAMP.search(marker)
    return m.group("fp") if m else None


def _stamped(marker: str, fingerprint: str) -> str:
    """The opening marker with ``numerics=fingerprint`` (replacing any earlier one) after its key."""
    m = re.match(r"(<!-- generated:[\w:.-]+)(.*?)( -->\n)", marker, re.S)
    note = _STAMP.sub("", m.group(2))
    return f"{m.group(1)} numerics={fingerprint}{note}{m.group(3)}"


def _fingerprint() -> str:
    from scenarios.numerics import fingerprint

    return fingerprint()


def render(text: str, *, skip: Iterable[str] = (), gens: Mapping[str, Callable[[], str]] | None = None,
           numerics: str | None = None, other: dict[str, str] | None = None) -> tuple[str, list[str]]:
    """``text`` with every generated block regenerated (but those in ``skip``), and the keys that changed.

    A regenerated block that computes numbers gets ``numerics`` (default: this process's
    :func:`scenarios.numerics.fingerprint`) in its marker when its body changes or it has none.  A
    block that differs but was made in another environment is entered in ``other`` (key → its
    fingerprint), where given, instead of the changed keys (it is still rewritten).
    """
    changed: list[str] = []
    gens = generators() if gens is None else gens
    skip = set(skip)

    def current() -> str:
        return numerics if numerics is not None else _fingerprint()

    def repl(m: re.Match) -> str:
        key = m.group("key")
        if key in CHECKED_ELSEWHERE or key in skip:
            return m.group(0)
        if key not in gens:
            raise ValueError(f"generated block {key!r} has no generator; known: {', '.join(gens)}")
        body = gens[key]().rstrip("\n") + "\n"
        marker, made_in = m.group(1), stamp_of(m.group(1))
        if numerics_free(key):
            if body != m.group("body"):
                changed.append(key)
            return marker + body + m.group(5)
        if body != m.group("body"):
            if made_in is not None and made_in != current() and other is not None:
                other[key] = made_in
            else:
                changed.append(key)
            marker = _stamped(marker, current())
        elif made_in is None:
            marker = _stamped(marker, current())  # same here: this environment gives it
        return marker + body + m.group(5)

    return _BLOCK.sub(repl, text), changed


def locate(root: Path = ROOT) -> dict[str, Path]:
    """Block key → the page that holds it; ``ValueError`` if a block is in two places."""
    where: dict[str, Path] = {}
    twice: dict[str, list[Path]] = {}
    for page in pages(root):
        for m in _BLOCK.finditer(page.read_text(encoding="utf-8")):
            key = m.group("key")
            if key in where:
                twice.setdefault(key, [where[key]]).append(page)
            else:
                where[key] = page
    if twice:
        raise ValueError("generated blocks in more than one place: " + "; ".join(
            f"{key} in {', '.join(str(p.relative_to(root)) for p in ps)}" for key, ps in twice.items()))
    return where


def block(key: str, root: Path = ROOT) -> str:
    """The body of block ``key``, wherever it is (``KeyError`` if no page has it)."""
    page = locate(root).get(key)
    if page is None:
        raise KeyError(f"no page has a generated block {key!r} (<!-- generated:{key} --> ... "
                       f"<!-- /generated:{key} -->)")
    for m in _BLOCK.finditer(page.read_text(encoding="utf-8")):
        if m.group("key") == key:
            return m.group("body")
    raise AssertionError(key)  # pragma: no cover - locate found it


@dataclass
class Report:
    """What :func:`regenerate` found: stale blocks (key → page) and missing ones (key → home page).

    ``other_numerics``: blocks made in another numeric environment that come out different in this
    one (key → (page, the fingerprint they were made in)); not stale, not comparable here.
    """

    stale: dict[str, Path] = field(default_factory=dict)
    missing: dict[str, Path] = field(default_factory=dict)
    added: dict[str, Path] = field(default_factory=dict)
    other_numerics: dict[str, tuple[Path, str]] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return not self.stale and not self.missing


def regenerate(root: Path = ROOT, *, write: bool = True, skip: Iterable[str] = (),
               gens: Mapping[str, Callable[[], str]] | None = None,
               home: Mapping[str, tuple[str, str]] | None = None,
               elsewhere: Mapping[str, str] = CHECKED_ELSEWHERE, numerics: str | None = None) -> Report:
    """Regenerate every page under ``root`` (in place if ``write``); a missing block is added at its home.

    ``skip``: keys left as they are (neither regenerated nor added).  Blocks
    of ``elsewhere`` (:data:`CHECKED_ELSEWHERE`) are never regenerated here,
    but a missing one is reported.  ``numerics``: the fingerprint written into
    the blocks (default: this process's, :mod:`scenarios.numerics`).
    """
    gens = generators() if gens is None else gens
    skip = set(skip) | set(elsewhere)
    where = locate(root)
    report = Report()
    for page in pages(root):
        text = page.read_text(encoding="utf-8")
        other: dict[str, str] = {}
        new, changed = render(text, skip=skip, gens=gens, numerics=numerics, other=None if write else other)
        report.stale.update({key: page for key in changed})
        report.other_numerics.update({key: (page, fp) for key, fp in other.items()})
        if write and new != text:
            _write_page(page, new)
    for key in [*gens, *elsewhere]:
        if key in where:
            continue
        home = homes() if home is None else home  # only now: it reads the sweep specs
        rel, title = home.get(key, ("README.md", "flexboom"))
        page = root / rel
        if not write or key in skip or key not in gens:
            report.missing[key] = page
            continue
        text = page.read_text(encoding="utf-8") if page.exists() else f"# {title}\n"
        body = gens[key]().rstrip("\n") + "\n"
        marker = f"<!-- generated:{key} -->\n"
        if not numerics_free(key):
            marker = _stamped(marker, numerics if numerics is not None else _fingerprint())
        page.parent.mkdir(parents=True, exist_ok=True)
        _write_page(page, f"{text.rstrip()}\n\n{marker}{body}<!-- /generated:{key} -->\n")
        report.added[key] = page
    return report


def _write_page(page: Path, text: str) -> None:
    """A page written beside itself and renamed (a link or a special file there is refused)."""
    from scenarios.output import write_file

    write_file(page, text, "page")


def other_numerics_reason(report: Report) -> str:
    """One line on ``report.other_numerics``: where they were made, why not compared, what to run."""
    from scenarios.numerics import description

    made = sorted({fp for _, fp in report.other_numerics.values()})
    return (f"generated blocks {', '.join(sorted(report.other_numerics))} were made in numeric environment "
            f"{', '.join(made)} and differ in this one, {_fingerprint()} ({description()}): not comparable here; "
            f"`python -m scenarios.docs` here would make the pages this environment's (docs/numerics.md)")


def main(argv: list[str] | None = None) -> int:
    """``python -m scenarios.docs``; every error one line (exit 2 usage, 3 a page cannot be read or written)."""
    from scenarios.cli import Parser
    from scenarios.output import OutputError, os_error_text

    parser = Parser(prog="python -m scenarios.docs", description=__doc__.split("\n")[0].split(": ")[0])
    parser.add_argument("keys", nargs="*", metavar="KEY", help="only these blocks (default: all)")
    parser.add_argument("--check", action="store_true", help="only report stale or missing blocks (exit 1 if any)")
    parser.add_argument("--root", type=Path, default=ROOT, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    gens = generators()
    unknown = [k for k in args.keys if k not in gens]
    if unknown:
        parser.error(f"unknown block {', '.join(unknown)}; known: {', '.join(gens)}")
    skip = [k for k in gens if k not in args.keys] if args.keys else []
    try:
        report = regenerate(args.root, write=not args.check, skip=skip, gens=gens)
    except OutputError as exc:
        print(f"python -m scenarios.docs: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 3
    except OSError as exc:
        print(f"python -m scenarios.docs: error: cannot read or write {os_error_text(exc)}", file=sys.stderr)
        return 3
    except UnicodeDecodeError as exc:
        print(f"python -m scenarios.docs: error: a page is not UTF-8 text ({exc.reason} at byte {exc.start})",
              file=sys.stderr)
        return 3
    if args.keys:
        report.missing = {k: p for k, p in report.missing.items() if k in args.keys}

    def rel(page: Path) -> str:
        return str(page.relative_to(args.root)) if page.is_relative_to(args.root) else str(page)

    for key, page in report.stale.items():
        print(f"{'stale' if args.check else 'updated'}: {key} ({rel(page)})")
    for key, page in report.added.items():
        print(f"added: {key} (end of {rel(page)})")
    for key, page in report.missing.items():
        how = CHECKED_ELSEWHERE.get(key, "run `python -m scenarios.docs` to add it")
        print(f"missing: {key} (its home: {rel(page)}; {how})")
    for key, (page, fp) in report.other_numerics.items():
        print(f"other numeric environment: {key} ({rel(page)}; made in {fp}, this is {_fingerprint()}; "
              f"not compared)")
    if args.check:
        return 0 if report.ok else 1
    if not (report.stale or report.added or report.missing):
        print("every page is current")
    return 1 if report.missing else 0


if __name__ == "__main__":
    sys.exit(main())
