"""Numba evaluation of a closure from its flat arrays (:meth:`Closure.kernel_arrays`).

Scene kernels call :func:`evaluate` and :func:`in_range` inside ``@njit`` code.
The inputs and scales come from the numba ufuncs of :mod:`cohesive.physics.groups`,
:mod:`cohesive.physics.scaling` and :mod:`cohesive.physics.hertz`, the same
functions :mod:`cohesive.closures.quantities` uses; the array layout is read
through the named positions of :mod:`cohesive.closures.layout` (which also
describes the optional support grid of :func:`in_range`).

Codes are those of :mod:`cohesive.closures.forms` (form),
:mod:`cohesive.closures.quantities` (inputs, scale).  Units: R [m], m [kg],
E [Pa], gamma [J/m^2], A [s], v0 [m/s]; the result is in SI units.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.closures import layout as L
from cohesive.closures.layout import LAYOUT_VERSION  # noqa: F401  (re-exported: the layout this kernel reads)
from cohesive.physics import groups
from cohesive.physics.hertz import max_overlap
from cohesive.physics.scaling import adhesion_parameter, damping_parameter, viscoelastic_kappa


@njit(cache=True)
def input_value(code, R, m, E, gamma, A, v0):
    """Input number ``code`` (order of ``quantities.INPUTS``)."""
    if code == 0:
        return groups.pi1(R, A, v0)
    if code == 1:
        return groups.pi2(m, gamma, A)
    if code == 2:
        return groups.pi3(E, gamma, A, v0)
    if code == 3:
        return groups.restitution_x(R, m, E, A)
    if code == 4:
        return groups.restitution_y(R, A, v0)
    if code == 5:
        return adhesion_parameter(R, m, E, gamma, v0)
    if code == 6:
        return damping_parameter(R, m, E, A, v0)
    if code == 7:
        return viscoelastic_kappa(R, m, E, A, v0)
    if code == 8:
        return groups.pi1_pi3(R, E, gamma)
    return math.nan


@njit(cache=True)
def scale_value(code, R, m, E, gamma, A, v0):
    """Scale number ``code`` (order of ``quantities.SCALES``)."""
    if code == 0:
        return 1.0
    if code == 1:
        return groups.impulse_scale(gamma, A, v0)
    if code == 2:
        return m * v0
    if code == 3:
        return A
    if code == 4:
        return max_overlap(R, m, E, v0) / v0
    if code == 5:
        return R
    if code == 6:
        return math.sqrt(R * max_overlap(R, m, E, v0))
    if code == 7:
        return R / A
    return math.nan


@njit(cache=True)
def evaluate(iarr, farr, R, m, E, gamma, A, v0):
    """Closure value in SI units at one point; no range check (see :func:`in_range`)."""
    form = iarr[L.I_FORM]
    n_in = iarr[L.I_N_IN]
    n_par = iarr[L.i_n_par(n_in)]
    n_terms = iarr[L.i_n_terms(n_in)]
    q0 = L.i_terms(n_in)
    x = np.empty(n_in)
    for i in range(n_in):
        x[i] = input_value(iarr[L.I_CODES + i], R, m, E, gamma, A, v0)
    if form == 0:  # power
        y = farr[0]
        for i in range(n_in):
            y *= x[i] ** farr[1 + i]
    elif form == 1:  # exp
        y = farr[0] * math.exp(farr[1] * x[0]) * x[1] ** farr[2]
    elif form == 2:  # series
        y = 1.0
        sign = -1.0
        for j in range(n_par):
            y += sign * farr[j] * x[0] ** (j + 1)
            sign = -sign
    elif form == 3:  # poly in log inputs
        mu0 = L.f_mu(n_par, n_in)
        s0 = L.f_s(n_par, n_in)
        for i in range(n_in):
            x[i] = (math.log(x[i]) - farr[mu0 + i]) / farr[s0 + i]
        acc = 0.0
        for t in range(n_terms):
            term = farr[t]
            for i in range(n_in):
                q = iarr[q0 + t * n_in + i]
                for _ in range(q):
                    term *= x[i]
            acc += term
        y = math.exp(acc)
    else:
        return math.nan
    return y * scale_value(iarr[L.I_SCALE], R, m, E, gamma, A, v0)


@njit(cache=True)
def _cell(x, lo, hi, bins):
    """Support-grid cell of x along one axis (log grid over [lo, hi], clamped)."""
    u = (math.log(x) - math.log(lo)) / (math.log(hi) - math.log(lo)) * bins
    c = int(math.floor(u)) if u == u else 0
    return min(max(c, 0), bins - 1)


@njit(cache=True)
def in_range(iarr, farr, R, m, E, gamma, A, v0):
    """True if the inputs lie inside the closure's fitted region.

    Inside the validity box (relative tolerance 1e-12) and, where the
    closure has a support grid, in an occupied cell.
    """
    n_in = iarr[L.I_N_IN]
    n_par = iarr[L.i_n_par(n_in)]
    n_terms = iarr[L.i_n_terms(n_in)]
    bins = iarr[L.i_n_bins(n_in, n_terms)]
    flat = 0  # row-major support cell (two-input closures)
    for i in range(n_in):
        x = input_value(iarr[L.I_CODES + i], R, m, E, gamma, A, v0)
        lo = farr[L.f_lo(n_par, n_in) + i]
        hi = farr[L.f_hi(n_par, n_in) + i]
        if not (x >= lo * (1.0 - 1e-12) and x <= hi * (1.0 + 1e-12)):
            return False
        if bins > 0:
            flat = flat * bins + _cell(x, lo, hi, bins)
    if bins > 0:
        return iarr[L.i_occupancy(n_in, n_terms) + flat] != 0
    return True
