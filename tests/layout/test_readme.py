"""The documentation pages (README.md, docs/*.md): generated blocks current, each in one page, links alive.

``python -m scenarios.docs`` regenerates the blocks; the machinery itself is
tested on a scratch tree with stand-in generators (fast).
"""

from __future__ import annotations

import re
import unicodedata
from pathlib import Path

import pytest

from scenarios import docs
from scenarios.docs import CHECKED_ELSEWHERE, README, ROOT, SLOW_BLOCKS, generators, locate, pages, regenerate

#: The README stays an entry point; the material lives on the pages of docs/.
README_MAX_LINES = 300


def test_generated_blocks_are_current():
    """Every block of every page but the slow ones (:data:`scenarios.docs.SLOW_BLOCKS`, checked by their slow tests).

    A block made in another numeric environment (its marker's ``numerics=``) that comes out
    different here cannot be told from a stale one: it is not compared, and the test skips saying so
    once the rest passed (docs/numerics.md).
    """
    report = regenerate(write=False, skip=SLOW_BLOCKS)
    stale = {key: str(page.relative_to(ROOT)) for key, page in report.stale.items()}
    assert not stale, f"stale generated blocks {stale}: run `python -m scenarios.docs`"
    if report.other_numerics:
        pytest.skip(docs.other_numerics_reason(report))


def test_every_generator_has_exactly_one_block():
    where = locate()  # raises if a block is in two places
    missing = [key for key in [*generators(), *CHECKED_ELSEWHERE] if key not in where]
    assert not missing, f"blocks in no page: {missing} (`python -m scenarios.docs` adds them)"


def test_every_block_has_a_generator_or_its_own_check():
    known = set(generators()) | set(CHECKED_ELSEWHERE)
    assert set(locate()) <= known, set(locate()) - known


def test_the_readme_is_short():
    assert len(README.read_text(encoding="utf-8").splitlines()) <= README_MAX_LINES


def test_the_readme_test_command_is_what_ci_runs():
    command = next(line for line in README.read_text(encoding="utf-8").splitlines()
                   if "pip install -q -c constraints.txt" in line and "[dev]" in line)
    assert command in (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()


def test_every_readme_install_uses_the_tested_set():
    """Both quick-start commands install constraints.txt's versions (one set of libraries in .venv, the
    README's numbers on a fresh machine)."""
    installs = [line for line in README.read_text(encoding="utf-8").splitlines() if "pip install" in line]
    assert len(installs) >= 2
    assert all("-c constraints.txt" in line for line in installs), installs


def _slug(heading: str) -> str:
    """GitHub's anchor of a Markdown heading."""
    text = heading.strip().lower().replace("`", "")
    text = "".join(c for c in text if c in " -_" or unicodedata.category(c)[0] in "LNM")
    return text.replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    seen: dict[str, int] = {}
    out = set()
    for line in _prose(page.read_text(encoding="utf-8")).splitlines():
        m = re.match(r"#{1,6} (.*)", line)
        if m:
            slug = _slug(m.group(1))
            n = seen.get(slug, 0)
            seen[slug] = n + 1
            out.add(slug if n == 0 else f"{slug}-{n}")
    return out


def _prose(text: str) -> str:
    """``text`` without fenced code blocks."""
    return re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)


def _links(page: Path) -> list[str]:
    text = re.sub(r"`[^`\n]*`", "", _prose(page.read_text(encoding="utf-8")))
    return re.findall(r"\]\(([^)\s]+)\)", text) + re.findall(r'<img src="([^"]+)"', text)


@pytest.mark.parametrize("page", pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_links_resolve(page):
    """Every relative link and picture of a page points at a file, and every anchor at a heading."""
    bad = []
    for link in _links(page):
        if re.match(r"[a-z]+:", link):
            continue
        path, _, anchor = link.partition("#")
        target = (page.parent / path).resolve() if path else page
        if not target.exists():
            bad.append(link)
        elif anchor and target.suffix == ".md" and anchor not in _anchors(target):
            bad.append(link)
    assert not bad, bad


# --- the machinery, on a scratch tree -----------------------------------------------------------

def _tree(tmp_path: Path, readme: str, **pages_: str) -> Path:
    (tmp_path / "docs").mkdir()
    (tmp_path / "README.md").write_text(readme, encoding="utf-8")
    for name, text in pages_.items():
        (tmp_path / "docs" / f"{name}.md").write_text(text, encoding="utf-8")
    return tmp_path


def _block(key: str, body: str, note: str = "") -> str:
    return f"<!-- generated:{key}{note} -->\n{body}<!-- /generated:{key} -->\n"


GENS = {"a:one": lambda: "one\n", "b:two": lambda: "two", "b:three": lambda: "three\n"}
#: The numeric environments of the scratch tests (the blocks of GENS carry one, being no framework table).
FP, OTHER = "0123456789abcdef", "fedcba9876543210"
HERE = f" numerics={FP}"
ELSEWHERE = {"speed": "a benchmark and its slow test"}
HOMES = {"a:one": ("docs/a.md", "a — system A"), "b:two": ("docs/b.md", "b — system B"),
         "b:three": ("docs/b.md", "b — system B")}


def test_blocks_are_regenerated_in_whatever_page_holds_them(tmp_path):
    root = _tree(tmp_path, "# R\n\n" + _block("b:two", "old\n"), a=_block("a:one", "one\n"),
                 b="# B\n\n" + _block("b:three", "stale\n"))
    report = regenerate(root, write=False, gens=GENS, home=HOMES, elsewhere={}, numerics=FP)
    assert report.stale == {"b:two": root / "README.md", "b:three": root / "docs" / "b.md"}
    assert not report.missing
    report = regenerate(root, gens=GENS, home=HOMES, elsewhere={}, numerics=FP)
    assert (root / "README.md").read_text() == "# R\n\n" + _block("b:two", "two\n", HERE)
    assert (root / "docs" / "b.md").read_text() == "# B\n\n" + _block("b:three", "three\n", HERE)
    assert (root / "docs" / "a.md").read_text() == _block("a:one", "one\n", HERE)  # current: stamped, not stale
    assert regenerate(root, write=False, gens=GENS, home=HOMES, elsewhere={}, numerics=FP).ok


def test_a_missing_block_is_added_at_its_home(tmp_path):
    root = _tree(tmp_path, "# R\n", b="# B\n\ntext\n\n" + _block("b:two", "two\n", HERE))
    assert regenerate(root, write=False, gens=GENS, home=HOMES, elsewhere={}, numerics=FP).missing == {
        "a:one": root / "docs" / "a.md", "b:three": root / "docs" / "b.md"}
    report = regenerate(root, gens=GENS, home=HOMES, elsewhere={}, numerics=FP)
    assert set(report.added) == {"a:one", "b:three"}
    assert (root / "docs" / "a.md").read_text() == "# a — system A\n\n" + _block("a:one", "one\n", HERE)
    assert (root / "docs" / "b.md").read_text().endswith(_block("b:two", "two\n", HERE) + "\n"
                                                         + _block("b:three", "three\n", HERE))
    assert regenerate(root, write=False, gens=GENS, home=HOMES, elsewhere={}, numerics=FP).ok


def test_a_block_made_in_another_numeric_environment_is_compared_only_there(tmp_path):
    """Made in OTHER: equal here passes, different here is not stale but listed (the check skips on it);
    regenerating here makes it this environment's.  The framework's tables carry no fingerprint."""
    gens = {**GENS, "registry:scenarios": lambda: "table\n"}
    readme = "# R\n\n" + _block("registry:scenarios", "table\n") + _block("b:two", "two\n", f" numerics={OTHER}")
    root = _tree(tmp_path, readme,
                 b="# B\n\n" + _block("b:three", "other digits\n", f" numerics={OTHER} and a note"),
                 a=_block("a:one", "one\n", HERE))
    report = regenerate(root, write=False, gens=gens, home=HOMES, elsewhere={}, numerics=FP)
    assert report.ok and report.other_numerics == {"b:three": (root / "docs" / "b.md", OTHER)}
    assert "b:three" in docs.other_numerics_reason(report) and OTHER in docs.other_numerics_reason(report)
    before = (root / "README.md").read_text()
    report = regenerate(root, gens=gens, home=HOMES, elsewhere={}, numerics=FP)
    assert report.stale == {"b:three": root / "docs" / "b.md"} and not report.other_numerics
    assert (root / "README.md").read_text() == before  # same body: left as made
    assert (root / "docs" / "b.md").read_text() == "# B\n\n" + _block("b:three", "three\n", HERE + " and a note")
    assert docs.stamp_of("<!-- generated:b:three" + HERE + " and a note -->\n") == FP
    # the same block, different, but made here (or made nowhere said): stale
    (root / "docs" / "a.md").write_text(_block("a:one", "old\n", HERE))
    (root / "docs" / "b.md").write_text(_block("b:three", "old\n"))
    assert set(regenerate(root, write=False, gens=gens, home=HOMES, elsewhere={}, numerics=FP).stale) == {
        "a:one", "b:three"}
    # a framework table is compared in every environment and never stamped
    (root / "README.md").write_text(_block("registry:scenarios", "old\n"))
    assert "registry:scenarios" in regenerate(root, write=False, gens=gens, home=HOMES, elsewhere={},
                                              numerics=OTHER).stale
    regenerate(root, gens=gens, home=HOMES, elsewhere={}, numerics=OTHER)
    assert (root / "README.md").read_text() == _block("registry:scenarios", "table\n")


def test_a_block_in_two_pages_is_refused(tmp_path):
    root = _tree(tmp_path, _block("a:one", "one\n"), a=_block("a:one", "one\n"))
    with pytest.raises(ValueError, match="a:one in README.md, docs/a.md"):
        regenerate(root, write=False, gens=GENS, home=HOMES, elsewhere={})


def test_an_unknown_block_is_refused(tmp_path):
    root = _tree(tmp_path, _block("c:nope", "x\n"))
    with pytest.raises(ValueError, match="'c:nope' has no generator"):
        regenerate(root, write=False, gens=GENS, home=HOMES, elsewhere={})


def test_blocks_checked_elsewhere_keep_their_note_and_body(tmp_path):
    speed = _block("speed", "measured\n", note=" by `python -m scenarios bench --markdown`")
    root = _tree(tmp_path, "# R\n", speed=speed)
    report = regenerate(root, gens=GENS, home=HOMES, elsewhere=ELSEWHERE)
    assert "speed" not in report.stale and not report.missing
    assert (root / "docs" / "speed.md").read_text() == speed
    assert docs.block("speed", root) == "measured\n"
    with pytest.raises(KeyError, match="robustness"):
        docs.block("robustness", root)


def test_check_command_exit_codes(tmp_path, capsys):
    root = _tree(tmp_path, "# R\n\n" + _block("registry:scenarios", "old\n"))
    assert docs.main(["--check", "--root", str(root), "registry:scenarios"]) == 1
    assert "stale: registry:scenarios (README.md)" in capsys.readouterr().out
    assert docs.main(["--root", str(root), "registry:scenarios"]) == 0
    assert docs.main(["--check", "--root", str(root), "registry:scenarios"]) == 0
