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
    """|a| of a 3-vector."""
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
