"""Small 3-vector kernels (numba) shared by the hard-sphere operators.

Written out by hand rather than with ``np.cross``/``np.dot`` so that every
kernel stays in the plain numba subset (and runs unchanged with
``NUMBA_DISABLE_JIT=1``).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def dot(a, b):
    """a . b of two 3-vectors."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True)
def cross(a, b):
    """a x b of two 3-vectors (new array)."""
    out = np.empty(3)
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]
    return out


@njit(cache=True)
def norm(a):
    """|a| of a 3-vector, scaled so that squaring neither under- nor overflows
    (a slip of 1e-200 m/s still has a direction)."""
    s = max(abs(a[0]), abs(a[1]), abs(a[2]))
    if s == 0.0 or not math.isfinite(s):
        return s
    x, y, z = a[0] / s, a[1] / s, a[2] / s
    return s * math.sqrt(x * x + y * y + z * z)
