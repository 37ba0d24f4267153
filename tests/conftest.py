"""Suite-wide options.

``--record-references``: the exact-reference tests (golden CSV bytes and recording
digests, result hashes) write the references of the current numeric environment
(:func:`scenarios.numerics.fingerprint`) instead of skipping where there are none,
then compare as usual.  Only from a tree that passes them in an environment that has
references (docs/numerics.md).
"""

from __future__ import annotations

import os

import pytest

# The CLI's first-run policy (scenarios.warmup) would run the Python path and start a background compile in
# every fresh checkout's first CLI runs: the suite compiles in the run, as it always did (a test of the
# policy sets it back).
os.environ.setdefault("FLEXBOOM_FIRST_RUN", "compile")


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--record-references", action="store_true", default=False,
                     help="exact-reference tests write the references of this numeric environment "
                          "(python -m scenarios.numerics; docs/numerics.md)")


@pytest.fixture
def record_references(request: pytest.FixtureRequest) -> bool:
    """Whether this run records the exact references of its numeric environment."""
    return bool(request.config.getoption("--record-references"))


def update_json_references(path, change) -> dict:
    """Read-modify-write the JSON reference file ``path`` under an exclusive lock (the suite runs on several
    pytest-xdist workers: without it two recording tests read the same old file and the last write drops
    the other's entry): ``change(refs)`` edits the dict in place; returns it."""
    import fcntl
    import json
    from pathlib import Path

    path = Path(path)
    with open(path.with_name(path.name + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        refs = json.loads(path.read_text()) if path.is_file() else {}
        change(refs)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(json.dumps(refs, indent=1, sort_keys=True) + "\n")
        tmp.replace(path)
    return refs

