"""mjcf.solve_cache: a remembered least-squares solve is the solve, bit for bit, and a bad entry costs only a solve."""

import numpy as np
import pytest
import scipy.optimize

from mjcf import solve_cache

OPTIONS = dict(bounds=(-3.0, 3.0), xtol=1e-15, ftol=1e-15, gtol=1e-15)


def _problem(scale):
    target = np.array([1.0, 2.5, 4.0])

    def residual(c):
        return np.log(np.exp(c) * scale / target)

    return residual


@pytest.fixture
def where(tmp_path, monkeypatch):
    monkeypatch.setenv("FLEXBOOM_CACHE_DIR", str(tmp_path))
    return tmp_path / "solve_cache"


def test_the_second_call_reads_the_first_calls_solution(where, monkeypatch):
    residual = _problem(1.7)
    first = solve_cache.least_squares_cached(residual, np.zeros(3), key=(1.7,), **OPTIONS)
    direct = scipy.optimize.least_squares(residual, np.zeros(3), **OPTIONS).x
    assert first.tobytes() == direct.tobytes()
    assert len(list(where.glob("*.npy"))) == 1

    def no_solve(*a, **k):
        raise AssertionError("solved again")

    monkeypatch.setattr(scipy.optimize, "least_squares", no_solve)
    again = solve_cache.least_squares_cached(residual, np.zeros(3), key=(1.7,), **OPTIONS)
    assert again.tobytes() == direct.tobytes()


def test_another_input_or_option_is_another_entry(where):
    a = solve_cache.least_squares_cached(_problem(1.7), np.zeros(3), key=(1.7,), **OPTIONS)
    b = solve_cache.least_squares_cached(_problem(2.0), np.zeros(3), key=(2.0,), **OPTIONS)
    c = solve_cache.least_squares_cached(_problem(1.7), np.zeros(3), key=(1.7,), **{**OPTIONS, "xtol": 1e-10})
    assert len(list(where.glob("*.npy"))) == 3
    assert not np.array_equal(a, b)
    np.testing.assert_allclose(a, np.log(np.array([1.0, 2.5, 4.0]) / 1.7), atol=1e-12)
    np.testing.assert_allclose(c, a, atol=1e-6)


def test_a_corrupt_entry_is_solved_again(where):
    residual = _problem(1.7)
    solve_cache.least_squares_cached(residual, np.zeros(3), key=(1.7,), **OPTIONS)
    (entry,) = where.glob("*.npy")
    entry.write_bytes(b"not a numpy file")
    x = solve_cache.least_squares_cached(residual, np.zeros(3), key=(1.7,), **OPTIONS)
    np.testing.assert_allclose(x, np.log(np.array([1.0, 2.5, 4.0]) / 1.7), atol=1e-12)
    assert np.load(entry).tobytes() == x.tobytes()  # rewritten whole
    assert not list(where.glob("*.tmp"))


def test_no_writable_directory_only_costs_the_solve(monkeypatch):
    monkeypatch.setattr(solve_cache, "cache_dir", lambda: None)
    x = solve_cache.least_squares_cached(_problem(1.7), np.zeros(3), key=(1.7,), **OPTIONS)
    np.testing.assert_allclose(x, np.log(np.array([1.0, 2.5, 4.0]) / 1.7), atol=1e-12)
