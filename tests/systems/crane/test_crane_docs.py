"""The crane's docs generators (registered in SYSTEM.docs) run and carry the paper's Table II."""

from __future__ import annotations

import pytest

from systems.crane import SYSTEM
from systems.crane import docs


def test_docs_are_registered_and_the_section_text_renders():
    assert {"crane:table2", "crane:force-ramps", "crane:friction", "crane:noise", "crane:section"} <= set(SYSTEM.docs)
    text = SYSTEM.docs["crane:section"]()
    assert "seed 001" in text and text.strip().endswith(".")


@pytest.mark.slow
def test_table2_generator_lists_every_phase_with_the_paper_numbers():
    table = docs.table2()
    for f, paper in docs.PAPER_TABLE2.items():
        for v in paper:
            assert f"| {v:.0f} |" in table
    assert table.count("| -8000 N |") == 4  # three phases and the summary row
