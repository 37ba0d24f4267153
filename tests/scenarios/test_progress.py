"""The progress bars (tqdm) of run, sweep and tune: drawn on a terminal, nothing otherwise."""

from __future__ import annotations

import io
import sys

import pytest

from scenarios import progress


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_nothing_is_drawn_when_stderr_is_not_a_terminal(monkeypatch):
    monkeypatch.setattr(sys, "stderr", io.StringIO())
    b = progress.FractionBar("measurement1")
    for f in (0.0, 0.5, 1.0):
        b(f)
    b.end_line()
    counter = progress.bar(3, "sweep")
    counter.update(1)
    counter.close()
    assert sys.stderr.getvalue() == ""


@pytest.mark.parametrize("enabled", [True, False])
def test_a_terminal_gets_a_tqdm_bar_unless_disabled(monkeypatch, enabled):
    pytest.importorskip("tqdm")
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    b = progress.FractionBar("measurement1", enabled=enabled)
    for f in (0.25, 0.5, 1.0):
        b(f)
    b.end_line()  # idempotent after 1.0 closed it
    text = term.getvalue()
    if enabled:
        assert "measurement1" in text and "100%" in text
    else:
        assert text == ""


def test_the_cli_sweep_and_tune_use_it():
    import inspect

    from scenarios import cli, sweep, tune

    for module in (cli, sweep, tune):
        source = inspect.getsource(module)
        assert "scenarios.progress" in source
        assert "\\r" not in source.replace("\\\\r", ""), f"{module.__name__} draws its own bar"
