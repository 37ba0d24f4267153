"""``'%.12g' % x`` for a whole block of floats as one numba kernel (the CSV writer's fast path).

:func:`format_rows` writes the rows of a float block as CSV text (``,``
between values, ``\\n`` after each row) into a byte buffer, every value
exactly as CPython's ``'%.12g' % x`` would (the bytes of
:func:`scenarios.output.write_csv` do not depend on the path taken).

How it stays exact: the value is scaled to 12 integer digits with
``10^k`` held as a double-double (``hi + lo`` from exact fractions) and
an error-free product (Dekker's split), i.e. with about 104 bits, so
the decision to round up or down is certain unless the scaled value lies
within ``1e-9`` of a half-way point, far beyond that error.  Such values
(exact ties like ``123456789012.5``), subnormals and magnitudes outside
[1e-250, 1e250] are *not* formatted here: the kernel reports them and
the caller formats that block with Python instead.  The digits are then
laid out by the ``%g`` rules (fixed notation for decimal exponents
-4..11, else ``d.ddde±XX``; trailing zeros removed).
"""

from __future__ import annotations

from fractions import Fraction

import numba
import numpy as np

__all__ = ["format_rows", "max_row_bytes"]

_K_MIN, _K_MAX = -245, 265  # 10^k for values in [1e-250, 1e250] (Dekker's split of 10^265 stays finite)


def _pow10_table() -> np.ndarray:
    """Rows k - _K_MIN: ``(hi, lo)`` with hi + lo = 10^k to about 2^-106 (hi = the nearest double)."""
    out = np.empty((_K_MAX - _K_MIN + 1, 2))
    for k in range(_K_MIN, _K_MAX + 1):
        exact = Fraction(10) ** k
        hi = float(exact)
        out[k - _K_MIN, 0] = hi
        out[k - _K_MIN, 1] = float(exact - Fraction(hi))
    return out


_POW10 = _pow10_table()
_PAIRS = np.frombuffer("".join(f"{i:02d}" for i in range(100)).encode(), dtype=np.uint8).copy()
_SPLIT = 134217729.0  # 2^27 + 1
#: the longest text of one value: '-' + 'd.ddddddddddde-XXX' (18) or fixed '-0.000ddddddddddddd' (19)
_MAX_VALUE_BYTES = 24


def max_row_bytes(n_columns: int) -> int:
    """An upper bound of one formatted row's length (bytes)."""
    return n_columns * (_MAX_VALUE_BYTES + 1)


@numba.njit(cache=True, inline="always")
def _two_prod(a, b):
    """Dekker: a * b = p + e exactly (no FMA needed)."""
    p = a * b
    t = _SPLIT * a
    a_hi = t - (t - a)
    a_lo = a - a_hi
    t = _SPLIT * b
    b_hi = t - (t - b)
    b_lo = b - b_hi
    e = ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo
    return p, e


@numba.njit(cache=True)
def _scaled(a, k, pow10):
    """a * 10^k as (hi, lo), |error| < 2^-100 relative."""
    row = k - _K_MIN
    p, e = _two_prod(a, pow10[row, 0])
    lo = e + a * pow10[row, 1]
    hi = p + lo
    return hi, lo - (hi - p)


@numba.njit(cache=True)
def _put(buf, pos, text_code):
    buf[pos] = text_code
    return pos + 1


@numba.njit(cache=True)
def _format_one(x, buf, pos, pow10, digits):
    """Write '%.12g' % x at buf[pos:]; returns the new position, or -1 where the value must be left to Python."""
    if x != x:  # NaN: CPython writes 'nan' whatever its sign bit
        buf[pos] = 110
        buf[pos + 1] = 97
        buf[pos + 2] = 110
        return pos + 3
    neg = np.signbit(x)
    a = -x if neg else x
    if neg:
        buf[pos] = 45  # '-'
        pos += 1
    if a == np.inf:
        buf[pos] = 105
        buf[pos + 1] = 110
        buf[pos + 2] = 102
        return pos + 3
    if a == 0.0:
        buf[pos] = 48
        return pos + 1
    if not (1e-250 <= a <= 1e250):
        return -1
    x_dec = int(np.floor(np.log10(a)))
    for _ in range(3):
        hi, lo = _scaled(a, 11 - x_dec, pow10)
        if hi > 1e12 or (hi == 1e12 and lo >= 0.0):
            x_dec += 1
        elif hi < 1e11:
            x_dec -= 1
        else:
            break
    else:
        return -1
    n_f = np.floor(hi)
    frac = (hi - n_f) + lo
    n = np.int64(n_f)
    if frac < 0.0:
        n -= 1
        frac += 1.0
    if frac > 0.5 + 1e-9:
        n += 1
    elif frac >= 0.5 - 1e-9:
        return -1  # too close to a tie to decide here (exact ties round half to even in CPython)
    if n >= 1000000000000:
        n = 100000000000
        x_dec += 1
    # the 12 digits, most significant first, and how many are left after stripping trailing zeros
    u = np.uint64(n)  # unsigned: division by a constant compiles to a multiply and a shift
    for i in range(10, -1, -2):
        q = u // np.uint64(100)
        r = u - q * np.uint64(100)
        digits[i] = _PAIRS[2 * r]
        digits[i + 1] = _PAIRS[2 * r + 1]
        u = q
    m = 12
    while m > 1 and digits[m - 1] == 48:
        m -= 1
    if -4 <= x_dec < 12:
        if x_dec >= 0:
            for i in range(x_dec + 1):
                buf[pos] = digits[i]
                pos += 1
            if m > x_dec + 1:
                buf[pos] = 46  # '.'
                pos += 1
                for i in range(x_dec + 1, m):
                    buf[pos] = digits[i]
                    pos += 1
        else:
            buf[pos] = 48
            buf[pos + 1] = 46
            pos += 2
            for _ in range(-x_dec - 1):
                buf[pos] = 48
                pos += 1
            for i in range(m):
                buf[pos] = digits[i]
                pos += 1
        return pos
    buf[pos] = digits[0]
    pos += 1
    if m > 1:
        buf[pos] = 46
        pos += 1
        for i in range(1, m):
            buf[pos] = digits[i]
            pos += 1
    buf[pos] = 101  # 'e'
    buf[pos + 1] = 45 if x_dec < 0 else 43
    pos += 2
    e = -x_dec if x_dec < 0 else x_dec
    if e >= 100:
        buf[pos] = 48 + e // 100
        pos += 1
        e %= 100
    buf[pos] = 48 + e // 10
    buf[pos + 1] = 48 + e % 10
    return pos + 2


@numba.njit(cache=True, nogil=True)
def _format_rows(block, buf, pow10):
    digits = np.empty(12, dtype=np.uint8)
    pos = 0
    n_rows, n_cols = block.shape
    for r in range(n_rows):
        for c in range(n_cols):
            if c:
                buf[pos] = 44  # ','
                pos += 1
            pos = _format_one(block[r, c], buf, pos, pow10, digits)
            if pos < 0:
                return -1
        buf[pos] = 10  # '\n'
        pos += 1
    return pos


def format_rows(block: np.ndarray, buf: np.ndarray | None = None) -> memoryview | None:
    """The CSV text of ``block`` (shape (rows, columns), float64) as bytes in a view of ``buf`` (allocated
    if None or too small), or None where some value must be formatted by Python (the caller then formats
    the whole block with ``'%.12g'``)."""
    block = np.ascontiguousarray(block, dtype=np.float64)
    need = block.shape[0] * max_row_bytes(block.shape[1])
    if buf is None or len(buf) < need:
        buf = np.empty(need, dtype=np.uint8)
    end = _format_rows(block, buf, _POW10)
    return None if end < 0 else memoryview(buf[:end])
