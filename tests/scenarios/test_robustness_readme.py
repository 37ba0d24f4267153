"""The robustness tables (docs/boom.md) are what ``python -m scenarios sweep robustness --markdown`` prints.

The sweep is deterministic (per-variant seeds from the spec's seed), so the
check is exact.  128 runs of measurement 1: slow (about 4 min on 2 workers).
"""

from __future__ import annotations

import pytest


@pytest.mark.slow
def test_readme_robustness_tables_are_current(tmp_path):
    from scenarios import docs
    from scenarios.sweep import load_spec, run_sweep, summary_markdown

    result = run_sweep(load_spec("robustness"), tmp_path / "rob", workers=2, progress=False)
    assert docs.block("robustness").strip() == summary_markdown(result.summary).strip()
