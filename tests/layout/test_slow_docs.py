"""The slow generated blocks that name this file as their check (``System.slow_docs``): each regenerated and
compared with its page, in the numeric environment that made it (elsewhere it skips, as the default docs test)."""

from __future__ import annotations

import pytest

from scenarios import docs

HERE = "tests/layout/test_slow_docs.py"
KEYS = sorted(key for key, check in docs.SLOW_BLOCKS.items() if HERE in check)


def _stamp(key: str) -> str | None:
    page = docs.locate().get(key)
    for m in docs._BLOCK.finditer(page.read_text(encoding="utf-8")):
        if m.group("key") == key:
            return docs.stamp_of(m.group(0).split("\n", 1)[0])
    return None


@pytest.mark.slow
@pytest.mark.parametrize("key", KEYS)
def test_slow_block_is_current(key):
    from scenarios.numerics import fingerprint

    made_in = _stamp(key)
    if made_in is not None and made_in != fingerprint() and not docs.numerics_free(key):
        pytest.skip(f"block {key} was made in numeric environment {made_in}, not this one ({fingerprint()})")
    assert docs.block(key).strip() == docs.generators()[key]().strip(), f"stale block {key}: run `python -m scenarios.docs {key}`"


def test_the_slow_blocks_checked_here_exist():
    assert {"crane:models", "cart-arm:maneuvers"} <= set(KEYS), KEYS
