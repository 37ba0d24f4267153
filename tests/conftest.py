"""Suite-wide options.

``--record-references``: the exact-reference tests (golden CSV bytes and recording
digests, result hashes) write the references of the current numeric environment
(:func:`scenarios.numerics.fingerprint`) instead of skipping where there are none,
then compare as usual.  Only from a tree that passes them in an environment that has
references (docs/numerics.md).
"""

from __future__ import annotations

import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--record-references", action="store_true", default=False,
                     help="exact-reference tests write the references of this numeric environment "
                          "(python -m scenarios.numerics; docs/numerics.md)")


@pytest.fixture
def record_references(request: pytest.FixtureRequest) -> bool:
    """Whether this run records the exact references of its numeric environment."""
    return bool(request.config.getoption("--record-references"))
