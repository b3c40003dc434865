"""CSV writing of the batch table in one numba pass: float64 cells as shortest round-trip text.

pyarrow's CSV writer took most of the batch CLI's own cost per row (~130 ns
per float64 cell on the idle machine).  :func:`write_rows` writes the table
body (text, float64, int64 and boolean columns) into a byte buffer in one
pass, in the same text as pyarrow's writer (tests/test_cli_csvtext.py), and
without the GIL, so that :mod:`cohesive.cli.tables` writes one block of rows
to the file while the next is formatted:

* a float64 ``x`` is written with the fewest significant digits that parse
  back to exactly ``x`` (the shortest round-trip text; in rare exact ties of
  large integers one digit more); positional for decimal exponents -6..9
  (``0.000028003915975271556``, ``1500000000``), else ``1.5e-7``, ``1e+15``;
  ``0``, ``-0``, ``inf``, ``-inf``, ``nan``;
* booleans as ``true``/``false``, integers in decimal, text cells byte for byte.

How the digits are found: ``y = |x| * 10**(16 - k)`` (``k`` the decimal
exponent) in double-double arithmetic (error ~1e-31 relative, Dekker's
product) lies in [1e16, 1e17).  ``y`` rounded to 15 significant digits is
taken if its distance to ``y`` is below half the gap to the neighbouring
float64 (scaled alike, with a safety margin), else ``y`` rounded to 16
digits if that is, else ``y`` rounded to 17 digits, which always round-trips
(its rounding error is at most 0.5e-16 relative, half a gap at least
0.555e-16).  If a text of 15 or fewer digits round-trips, the nearest
15-digit one does (15-digit neighbours are 1e-15 relative apart, half a gap
at most 1.1e-16), and trailing zeros are dropped, so the text is the
shortest; the margin can only make it one digit longer, never wrong.  Magnitudes outside [1e-280, 1e280] (where 10**(16 - k) or the
split would leave the float64 range) are not handled: :func:`write_rows` then
returns -1 and the caller uses pyarrow's writer.
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np
from numba import njit

#: |x| range handled by the kernel (outside: the caller's fallback writer)
X_MIN, X_MAX = 1e-280, 1e280
_P_MIN, _P_MAX = -290, 300  #: exponents of the power-of-ten table: 10**(16 - k), and 10**(k + 1) for k >= -284
_SPLIT = 134217729.0  #: 2**27 + 1, Dekker's splitter
#: relative safety margin of the round-trip test (double-double error is ~1e-31)
_MARGIN = 1e-9
#: column kinds of write_rows' plan
KIND_TEXT, KIND_FLOAT, KIND_INT, KIND_BOOL = 0, 1, 2, 3
#: bytes a cell of each kind can take at most (floats: sign, 17 digits, point, 'e-', 3 digits and slack)
_MAX_BYTES = {KIND_FLOAT: 32, KIND_INT: 21, KIND_BOOL: 5}


def _power_table():
    """10**s for s in [_P_MIN, _P_MAX] as (hi, lo, hi's Dekker split high, low) rows, exact to ~1e-32."""
    rows = []
    for s in range(_P_MIN, _P_MAX + 1):
        exact = Fraction(10) ** s
        hi = float(exact)
        lo = float(exact - Fraction(hi))
        t = _SPLIT * hi
        h = t - (t - hi)
        rows.append((hi, lo, h, hi - h))
    return np.array(rows)


_POW10 = _power_table()
_NAN, _INF, _TRUE, _FALSE = (np.frombuffer(b, np.uint8) for b in (b"nan", b"inf", b"true", b"false"))
_ZERO_POINT = np.frombuffer(b"0.", np.uint8)
_E17 = 10**17
_LOG10_2 = 0.30102999566398120
_MANTISSA = (1 << 52) - 1
_PAIRS = np.frombuffer("".join(f"{i:02d}" for i in range(100)).encode(), np.uint8)


@njit(cache=True, inline="always")
def _scaled(x, k, pow10):
    """(F, t): ``x * 10**(16 - k) = F + t`` with F an integer-valued float and |t| small, double-double exact."""
    row = 16 - k - _P_MIN
    ph, pl, ph_hi, ph_lo = pow10[row, 0], pow10[row, 1], pow10[row, 2], pow10[row, 3]
    c = _SPLIT * x
    x_hi = c - (c - x)
    x_lo = x - x_hi
    yh = x * ph
    err = ((x_hi * ph_hi - yh) + x_hi * ph_lo + x_lo * ph_hi) + x_lo * ph_lo  # Dekker: x*ph - yh exactly
    yl = err + x * pl
    f = np.floor(yh)
    return f, (yh - f) + yl


@njit(cache=True, inline="always")
def _candidate(fi, t, unit, inv_unit, half_up, half_down):
    """``y = fi + t`` rounded to a multiple of ``unit`` (ties to even) if that is within half a float gap, else -1.

    ``inv_unit`` = 1/unit (rounded): only the choice of the multiple uses it, its distance to ``y`` is exact.
    """
    # unsigned integer division: numba's signed // and % carry Python's rounding rules (3x slower)
    q = fi // np.uint64(unit)
    rem = float(fi - q * np.uint64(unit)) + t  # y - q*unit, exact to ~1e-15 absolute
    d = np.floor(rem * inv_unit + 0.5)
    err = d * unit - rem  # candidate - y
    m = np.int64(q) + np.int64(d)
    if 2.0 * err == unit and (m & 1) == 1:  # an exact tie: to even
        m -= 1
        err -= unit
    if abs(err) < (half_up if err > 0 else half_down) * (1.0 - _MARGIN) - 1e-6:
        return m * np.int64(unit)
    return np.int64(-1)


@njit(cache=True, inline="always")
def _digits(x, fbits, ibits):
    """(N, k): 17 digits N in [1e16, 1e17) (the shortest round-trip text, padded with zeros) and the decimal
    exponent k, x ~ N * 10**(k - 16), for 0 < x in [X_MIN, X_MAX] (a normal float).

    ``fbits`` is a float64 scratch array of length 2, ``ibits`` its int64 view.
    """
    fbits[0] = x
    e = (ibits[0] >> 52) - 1023  # x = 1.f 2**e
    power_of_two = (ibits[0] & _MANTISSA) == 0
    ibits[1] = (e + 1023 - 52) << 52
    ulp = fbits[1]  # 2**(e - 52)
    k = int(np.floor(e * _LOG10_2))  # floor(log10 x) or one less
    if x >= _POW10[k + 1 - _P_MIN, 0]:
        k += 1
    f, t = _scaled(x, k, _POW10)
    if f + t < 1e16:  # a power of ten's float rounded up
        k -= 1
        f, t = _scaled(x, k, _POW10)
    elif f + t >= 1e17:
        k += 1
        f, t = _scaled(x, k, _POW10)
    half_up = 0.5 * ulp / x * (f + t)  # half the gap to the next float, in units of y
    half_down = 0.5 * half_up if power_of_two else half_up
    fi = np.uint64(f)
    # 15 digits: if a text of at most 15 digits round-trips, the nearest 15-digit one (padded) does
    # the three candidates are independent: computed side by side (no branch between them), then chosen
    n15 = _candidate(fi, t, np.int64(100), 0.01, half_up, half_down)
    n16 = _candidate(fi, t, np.int64(10), 0.1, half_up, half_down)  # 16 digits
    r = np.floor(t + 0.5)
    n = np.int64(fi) + np.int64(r)  # 17 digits always round-trip
    if r - t == 0.5 and (n & 1) == 1:  # an exact tie: to even, as other writers do
        n -= 1
    n = n15 if n15 >= 0 else (n16 if n16 >= 0 else n)
    if n >= _E17:  # rounded up to the next power of ten
        n //= 10
        k += 1
    return n, k


@njit(cache=True, inline="always")
def _put8(buf, pos, v):
    """The 8 decimal digits of the uint64 v < 1e8, with leading zeros."""
    a = v // np.uint64(10000)
    b = v - a * np.uint64(10000)
    a1 = a // np.uint64(100)
    b1 = b // np.uint64(100)
    _put2(buf, pos, a1)
    _put2(buf, pos + 2, a - a1 * np.uint64(100))
    _put2(buf, pos + 4, b1)
    _put2(buf, pos + 6, b - b1 * np.uint64(100))


@njit(cache=True, inline="always")
def _put2(buf, pos, w):
    """The 2 decimal digits of the uint64 w < 100."""
    buf[pos] = _PAIRS[2 * w]
    buf[pos + 1] = _PAIRS[2 * w + 1]


@njit(cache=True, inline="always")
def _put(buf, pos, text):
    for i in range(len(text)):
        buf[pos + i] = text[i]
    return pos + len(text)


@njit(cache=True, inline="always")
def _put_uint(buf, pos, n):
    """Decimal digits of the non-negative integer ``n``."""
    u = np.uint64(n)
    ten = np.uint64(10)
    j = 1
    m = u // ten
    while m > 0:
        m //= ten
        j += 1
    for i in range(j - 1, -1, -1):
        q = u // ten
        buf[pos + i] = 48 + (u - q * ten)
        u = q
    return pos + j


@njit(cache=True, inline="always")
def put_float(buf, pos, x, digits, fbits, ibits):
    """Write float64 ``x`` at ``buf[pos:]`` (module docstring); returns the new end, or -1 outside the range.

    Scratch space: ``digits`` a uint8 array of at least 17 bytes, ``fbits`` a
    float64 array of 2 and ``ibits`` its int64 view.
    """
    if x != x:
        return _put(buf, pos, _NAN)
    fbits[0] = x
    if ibits[0] < 0:  # the sign bit (-0 too)
        buf[pos] = 45  # '-'
        pos += 1
        x = -x
    if x == 0.0:
        buf[pos] = 48
        return pos + 1
    if x == np.inf:
        return _put(buf, pos, _INF)
    if x < X_MIN or x > X_MAX:
        return -1
    n, k = _digits(x, fbits, ibits)
    un = np.uint64(n)
    e8 = np.uint64(100000000)
    hi = un // e8
    d0 = hi // e8
    digits[0] = 48 + d0
    _put8(digits, 1, hi - d0 * e8)
    _put8(digits, 9, un - hi * e8)
    nd = 17
    while digits[nd - 1] == 48:
        nd -= 1
    if -6 <= k <= 9:
        if k < 0:
            pos = _put(buf, pos, _ZERO_POINT)
            for _ in range(-k - 1):
                buf[pos] = 48
                pos += 1
            for i in range(nd):
                buf[pos + i] = digits[i]
            return pos + nd
        for i in range(nd):
            if i == k + 1:
                buf[pos] = 46  # '.'
                pos += 1
            buf[pos] = digits[i]
            pos += 1
        for _ in range(k + 1 - nd):
            buf[pos] = 48
            pos += 1
        return pos
    buf[pos] = digits[0]
    pos += 1
    if nd > 1:
        buf[pos] = 46
        pos += 1
        for i in range(1, nd):
            buf[pos] = digits[i]
            pos += 1
    buf[pos] = 101  # 'e'
    buf[pos + 1] = 45 if k < 0 else 43
    return _put_uint(buf, pos + 2, abs(k))


@njit(cache=True, nogil=True)
def write_rows(start, stop, plan, floats, ints, bools, text, offsets, buf):
    """Write rows ``start:stop`` of the table body (no header) as CSV lines into ``buf``; returns the bytes
    used, or -1.  Runs without the GIL (a file write of the previous rows can proceed meanwhile).

    Parameters
    ----------
    start, stop : int
        Rows to write.
    plan : int64 array (n_columns, 2)
        Per output column, its kind (``KIND_*``) and its index into the array of that kind.
    floats, ints, bools : arrays (n_rows, n_float), (n_rows, n_int), (n_rows, n_bool)
        The float64, int64 and boolean columns.
    text : uint8 array
        The bytes of all text columns, one after the other.
    offsets : int64 array (n_text, n_rows + 1)
        Start of each text cell in ``text`` (cell ``i`` of column ``j`` is
        ``text[offsets[j, i]:offsets[j, i + 1]]``).
    buf : uint8 array
        Output, large enough (:func:`body_bytes` of the rows' count and text bytes).

    Returns
    -------
    int
        Bytes written, or -1 if a float is outside [X_MIN, X_MAX] in magnitude
        (nothing usable is written; the caller falls back).
    """
    pos = 0
    digits = np.empty(24, np.uint8)
    fbits = np.empty(2, np.float64)
    ibits = fbits.view(np.int64)
    for i in range(start, stop):
        for c in range(plan.shape[0]):
            if c > 0:
                buf[pos] = 44  # ','
                pos += 1
            kind, j = plan[c, 0], plan[c, 1]
            if kind == KIND_FLOAT:
                pos = put_float(buf, pos, floats[i, j], digits, fbits, ibits)
                if pos < 0:
                    return -1
            elif kind == KIND_INT:
                v = ints[i, j]
                if v < 0:  # (int64's minimum is refused by the caller)
                    buf[pos] = 45
                    pos += 1
                    v = -v
                pos = _put_uint(buf, pos, v)
            elif kind == KIND_BOOL:
                pos = _put(buf, pos, _TRUE if bools[i, j] else _FALSE)
            else:
                a, b = offsets[j, i], offsets[j, i + 1]
                for q in range(a, b):  # (a slice assignment would build two array views per cell)
                    buf[pos] = text[q]
                    pos += 1
        buf[pos] = 10  # '\n'
        pos += 1
    return pos


def body_bytes(n_rows: int, plan: np.ndarray, text_bytes: int) -> int:
    """Upper bound of :func:`write_rows`' output size [bytes] for ``n_rows`` rows holding ``text_bytes`` of text."""
    per_row = len(plan) + 1 + sum(_MAX_BYTES.get(int(kind), 0) for kind in plan[:, 0])
    return n_rows * per_row + text_bytes
