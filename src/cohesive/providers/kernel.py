"""The numba form of every provider: one dispatcher over the kinds.

:func:`provider_outcome` and :func:`provider_in_range` take
``(kind, iparams, fparams)`` of ``provider.kernel_arrays()`` and the pair's
R* [m], m* [kg], E* [Pa], gamma [J/m^2], A [s], v0 [m/s] (valid input
assumed); they are ``@njit`` and callable from the scene engine's kernels.
Each kind's kernel lives in its own module (:mod:`.fixed`,
:mod:`.integrated`, :mod:`.closure`, :mod:`.map`); a new kind adds its module and one
branch in each dispatcher.
"""
from __future__ import annotations

import math

from numba import njit, prange

from cohesive.providers.closure import closure_in_range, closure_outcome
from cohesive.providers.fixed import fixed_outcome
from cohesive.providers.integrated import direct_outcome, none_outcome
from cohesive.providers.map import map_in_range, map_outcome
from cohesive.providers.layout import (
    KIND_CLOSURE, KIND_DIRECT, KIND_FIXED, KIND_MAP, KIND_NONE, PO_E_M, PO_J_C, PO_J_C_COMP, PO_J_C_REC,
)


@njit(cache=True)
def provider_outcome(kind, iparams, fparams, R, m, E, gamma, A, v0):
    """e_m and cohesive impulses of one collision (numba form of a provider).

    Parameters
    ----------
    kind : int
        ``PROVIDER_KINDS`` code.
    iparams, fparams : ndarray of int64 / float64
        The kind's parameters (layouts in :mod:`cohesive.providers.layout`).
    R, m, E, gamma, A, v0 : float
        R* [m], m* [kg], E* [Pa], gamma [J/m^2], A [s], v0 [m/s] (valid).

    Returns
    -------
    tuple of float
        (e_m [-], J_c [kg m/s], J_c_comp [kg m/s], J_c_rec [kg m/s]); all NaN
        if the integrator failed or the kind is unknown.
    """
    if kind == KIND_FIXED:
        return fixed_outcome(iparams, fparams, R, m, E, gamma, A, v0)
    if kind == KIND_CLOSURE:
        return closure_outcome(iparams, fparams, R, m, E, gamma, A, v0)
    if kind == KIND_MAP:
        return map_outcome(iparams, fparams, R, m, E, gamma, A, v0)
    if kind == KIND_NONE:
        return none_outcome(iparams, fparams, R, m, E, gamma, A, v0)
    if kind == KIND_DIRECT:
        return direct_outcome(iparams, fparams, R, m, E, gamma, A, v0)
    return math.nan, math.nan, math.nan, math.nan


@njit(cache=True)
def provider_in_range(kind, iparams, fparams, R, m, E, gamma, A, v0):
    """True if the collision's inputs lie inside the provider's fitted region.

    Closure kinds: their fitted region; kind map: the map's domain (outside
    it the collision falls back to the integrator); fixed, none and direct
    are in range everywhere.
    """
    if kind == KIND_CLOSURE:
        return closure_in_range(iparams, fparams, R, m, E, gamma, A, v0)
    if kind == KIND_MAP:
        return map_in_range(iparams, fparams, R, m, E, gamma, A, v0)
    return True


@njit(parallel=True, cache=True)
def outcome_batch(kind, iparams, fparams, R, m, E, gamma, A, v0, out):
    """provider_outcome over flat arrays into ``out`` (n, N_PO), columns ``PO_*``."""
    for i in prange(R.shape[0]):
        e_m, J_c, J_cc, J_cr = provider_outcome(kind, iparams, fparams, R[i], m[i], E[i], gamma[i], A[i], v0[i])
        out[i, PO_E_M] = e_m
        out[i, PO_J_C] = J_c
        out[i, PO_J_C_COMP] = J_cc
        out[i, PO_J_C_REC] = J_cr


@njit(parallel=True, cache=True)
def in_range_batch(kind, iparams, fparams, R, m, E, gamma, A, v0, out):
    """provider_in_range over flat arrays into the boolean array ``out``."""
    for i in prange(R.shape[0]):
        out[i] = provider_in_range(kind, iparams, fparams, R[i], m[i], E[i], gamma[i], A[i], v0[i])
