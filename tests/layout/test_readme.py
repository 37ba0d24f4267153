"""The README's generated blocks are current (``python -m scenarios.docs`` regenerates them)."""

from __future__ import annotations

from scenarios.docs import README, SLOW_BLOCKS, generators, render


def test_generated_blocks_are_current():
    """Every block but the slow ones (:data:`scenarios.docs.SLOW_BLOCKS`, checked by their slow tests)."""
    text = README.read_text(encoding="utf-8")
    _, changed = render(text, skip=SLOW_BLOCKS)
    assert not changed, f"stale README blocks {changed}: run `python -m scenarios.docs`"


def test_every_generator_has_a_block():
    text = README.read_text(encoding="utf-8")
    for key in generators():
        assert f"<!-- generated:{key} -->" in text, key
