"""The compiled CSV formatter (:mod:`scenarios._csvformat`) writes exactly CPython's ``'%.12g' % x``.

Independent of the formatter: the reference is CPython's own formatting
(David Gay's correctly rounded dtoa), value by value.  The cases cover
random bit patterns (every exponent, subnormals, NaN/inf), random
magnitudes 1e-20..1e20, decimal-looking values (what sensors and
parameters give), the ``%g`` switch points (1e-4 / 1e-5, 1e11 / 1e12),
values that round up into the next decade (9.9999999999995), exact ties
(left to Python) and signed zeros.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

pytest.importorskip("numba")

from scenarios._csvformat import format_rows  # noqa: E402
from scenarios.output import write_csv  # noqa: E402


def _reference(block: np.ndarray) -> bytes:
    return "".join(",".join("%.12g" % v for v in row) + "\n" for row in block.tolist()).encode()


def _near_tie(v: float) -> bool:
    """Whether v, scaled to 12 integer digits, lies within 1e-9 of a half-way point (exactly, by fractions)."""
    a = Fraction(abs(v))
    x_dec = math.floor(math.log10(abs(v)))
    for _ in range(3):
        s = a * Fraction(10) ** (11 - x_dec)
        if s >= 10**12:
            x_dec += 1
        elif s < 10**11:
            x_dec -= 1
        else:
            break
    return abs((s - math.floor(s)) - Fraction(1, 2)) <= Fraction(1, 10**9)


def _check(values: np.ndarray, cols: int = 7, rows_per_block: int = 64) -> list[float]:
    """Formats ``values`` in blocks; every block must be the reference or refused (None).  Returns the
    values the refused blocks refused (each one alone is refused)."""
    n = len(values) // cols * cols
    blocks = values[:n].reshape(-1, cols)
    refused = []
    for s in range(0, len(blocks), rows_per_block):
        blk = blocks[s:s + rows_per_block]
        got = format_rows(blk)
        if got is None:
            refused += [v for v in blk.ravel().tolist() if format_rows(np.array([[v]])) is None]
            assert refused, "a block was refused but none of its values alone"
            continue
        assert bytes(got) == _reference(blk), next((a, b) for a, b in zip(bytes(got).decode().split("\n"),
                                                                   _reference(blk).decode().split("\n")) if a != b)
    return refused


def test_random_magnitudes_and_decimals_are_exact():
    """Refused only where the value is (within 1e-9 of) a tie: large integers ending in 5 (3 of 140 000)."""
    rng = np.random.default_rng(0)
    mags = rng.standard_normal(140000) * 10.0 ** rng.integers(-20, 21, 140000)
    decimals = np.concatenate([np.round(rng.standard_normal(10000) * 1e4, d) for d in range(8)])
    grid = np.arange(-20000, 20000) * 0.001
    refused = _check(np.concatenate([mags, decimals, grid]))
    assert len(refused) <= 5 and all(_near_tie(v) for v in refused), refused


def test_random_bit_patterns():
    rng = np.random.default_rng(1)
    bits = rng.integers(0, 2**64, 70000, dtype=np.uint64).view(np.float64)
    in_range = bits[(np.abs(bits) >= 1e-250) & (np.abs(bits) <= 1e250) | ~np.isfinite(bits)]
    refused = _check(in_range)
    assert all(_near_tie(v) for v in refused), refused
    refused = _check(bits)  # with the extremes: exact where formatted, the rest refused
    assert all(not (1e-250 <= abs(v) <= 1e250) or _near_tie(v) for v in refused)


def test_switch_points_decades_ties_and_specials():
    edge = [9.9999999999995, 9.99999999999949, 9.9999999999995e-5, 9.99999999999949e-5, 0.0001, 0.00001,
            0.000099999999999995, 1e11, 99999999999.95, 999999999999.4, 999999999999.6, 1e12, 1e16, 1e-250,
            1e250, 0.5, 1.5, 2.5, 100.0, -0.0, 0.0, math.inf, -math.inf, math.nan, -math.nan, 123.456,
            1.0 / 3.0, 2.0 / 3.0, 1e22, 1e23, 5e-324]
    vals = np.array(edge)
    for v in vals:
        one = np.array([[v]])
        got = format_rows(one)
        assert got is None or got == _reference(one), v
    for near in (np.nextafter(9.9999999999995, 0.0), np.nextafter(9.9999999999995, 20.0)):
        assert format_rows(np.array([[near]])) == _reference(np.array([[near]]))


def test_exact_ties_are_left_to_python():
    tie = np.array([[123456789012.5, 1.0]])  # 13 digits ending in 5, exactly representable: half to even
    assert format_rows(tie) is None


def test_write_csv_is_the_same_bytes_either_way(tmp_path, monkeypatch):
    rng = np.random.default_rng(2)
    data = {"t": np.arange(3000) * 0.002, "a": rng.standard_normal(3000) * 1e5, "b": np.full(3000, math.nan),
            "c": np.where(np.arange(3000) == 1234, 123456789012.5, rng.standard_normal(3000))}  # one chunk refused
    write_csv(tmp_path / "fast.csv", list(data), data, chunk_rows=500)
    import scenarios.output as output

    monkeypatch.setattr(output, "_csv_formatter", lambda: None)
    write_csv(tmp_path / "slow.csv", list(data), data, chunk_rows=500)
    assert (tmp_path / "fast.csv").read_bytes() == (tmp_path / "slow.csv").read_bytes()
