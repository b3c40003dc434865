"""The flat-array layout of a closure for numba kernels: the one place its positions are defined.

:meth:`cohesive.closures.model.Closure.kernel_arrays` writes it and
:mod:`cohesive.closures.kernel` reads it; no other module knows a position.

Layout (version 2), n = number of inputs, p = number of parameters,
t = number of polynomial terms, b = support-grid cells per axis::

    iarr = [version, form, scale, n, code_1..code_n, p, t, q_11..q_tn,
            b, occ_11..occ_bb]
    farr = [param_1..param_p, lo_1..lo_n, hi_1..hi_n, mu_1..mu_n, s_1..s_n]

b = 0: no support grid (the validity box alone); otherwise the row-major
occupancy of the two-input support grid (:mod:`cohesive.closures.support`).

The fixed positions are constants; the offsets of the variable-length parts
are functions of (n, p), callable from numba code.
"""
from __future__ import annotations

from numba import njit

#: version of the layout, stored at iarr[I_VERSION]
LAYOUT_VERSION = 2
I_VERSION = 0
I_FORM = 1
I_SCALE = 2
I_N_IN = 3
I_CODES = 4  #: first input code; the n codes follow


@njit(cache=True)
def i_n_par(n_in):
    """Position of p (the parameter count) in iarr."""
    return I_CODES + n_in


@njit(cache=True)
def i_n_terms(n_in):
    """Position of t (the polynomial term count) in iarr."""
    return I_CODES + n_in + 1


@njit(cache=True)
def i_terms(n_in):
    """Position of the first polynomial exponent q_11 in iarr (row-major, t x n)."""
    return I_CODES + n_in + 2


@njit(cache=True)
def f_lo(n_par, n_in):
    """Position of the first lower range bound in farr (parameters start at 0)."""
    return n_par


@njit(cache=True)
def f_hi(n_par, n_in):
    """Position of the first upper range bound in farr."""
    return n_par + n_in


@njit(cache=True)
def f_mu(n_par, n_in):
    """Position of the first log-input centre mu in farr."""
    return n_par + 2 * n_in


@njit(cache=True)
def f_s(n_par, n_in):
    """Position of the first log-input scale s in farr."""
    return n_par + 3 * n_in


@njit(cache=True)
def i_n_bins(n_in, n_terms):
    """Position of b (support-grid cells per axis, 0 for none) in iarr."""
    return I_CODES + n_in + 2 + n_terms * n_in


@njit(cache=True)
def i_occupancy(n_in, n_terms):
    """Position of the first support-grid flag occ_11 in iarr (row-major, b x b)."""
    return I_CODES + n_in + 3 + n_terms * n_in


def int_size(n_in: int, n_terms: int, n_flags: int = 0) -> int:
    """Length of iarr with ``n_flags`` = b*b support-grid flags."""
    return i_occupancy(n_in, n_terms) + n_flags


def float_size(n_par: int, n_in: int) -> int:
    """Length of farr."""
    return f_s(n_par, n_in) + n_in
