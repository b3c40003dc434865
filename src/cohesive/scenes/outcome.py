"""Collision outcome (e_m, J_c) the scene engine asks for at every contact.

The engine calls :func:`collision_outcome` from inside its kernels with the
pair properties of the two spheres that touch.  Two families of outcome:

* ``FIXED`` (code -1): a constant mechanical restitution e_m = fparams[0]
  [-] and a constant cohesive impulse J_c = fparams[1] [kg m/s]; used by the
  verification tests (e_m = 1, J_c = 0 is the elastic gas) and for walls.
* ``CLOSURE`` (code -2): fitted or printed closures of
  :mod:`cohesive.closures` evaluated by their njit kernel: e_m (clipped to
  [0, 1]), the cohesive impulse (a J_c closure: the paper's model; a J_eff
  closure: the soft-sphere-consistent one) and optionally the sticking
  speed v_stick (v0 <= v_stick: stuck, J_c = +inf).  gamma = 0 gives J_c = 0.
  The closures are evaluated wherever the scene needs them, also outside the
  range they were fitted on (docs/scenes.md, section 5).
* every other code is a cohesion provider of :mod:`cohesive.providers`
  (``none``, ``direct``), evaluated by
  ``provider_outcome(kind, iparams, fparams, R, m, E, gamma, A, v0)``.

Layout of a ``CLOSURE`` outcome's arrays: iparams = [n_e, iarr_e..., n_j,
iarr_j..., n_v, iarr_v...] and fparams = [len_e, farr_e..., len_j,
farr_j..., len_v, farr_v...] with the closures' ``kernel_arrays()``
(n_v = len_v = 0: no sticking closure); see :func:`closure_arrays`.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.closures.kernel import evaluate
from cohesive.providers import provider_outcome

#: code of the constant outcome (not a provider)
FIXED = -1
#: code of the closure-fed outcome
CLOSURE = -2


def closure_arrays(e_m, impulse, v_stick=None):
    """(iparams, fparams) of a ``CLOSURE`` outcome from :class:`cohesive.closures.Closure` objects."""
    ints = []
    flts = []
    for c in (e_m, impulse, v_stick):
        if c is None:
            ints.append(0)
            flts.append(0.0)
            continue
        ia, fa = c.kernel_arrays()
        ints.append(len(ia))
        ints.extend(int(v) for v in ia)
        flts.append(float(len(fa)))
        flts.extend(float(v) for v in fa)
    return np.array(ints, dtype=np.int64), np.array(flts, dtype=np.float64)


@njit(cache=True)
def _closure_outcome(iparams, fparams, R_eff, m_eff, E_eff, gamma, A, v0):
    ni_e = iparams[0]
    nf_e = int(fparams[0])
    ie = iparams[1:1 + ni_e]
    fe = fparams[1:1 + nf_e]
    oi = 1 + ni_e
    of = 1 + nf_e
    ni_j = iparams[oi]
    nf_j = int(fparams[of])
    ij = iparams[oi + 1:oi + 1 + ni_j]
    fj = fparams[of + 1:of + 1 + nf_j]
    oi2 = oi + 1 + ni_j
    of2 = of + 1 + nf_j
    ni_v = iparams[oi2]
    nf_v = int(fparams[of2])
    e_m = evaluate(ie, fe, R_eff, m_eff, E_eff, gamma, A, v0)
    if e_m > 1.0:
        e_m = 1.0
    elif e_m < 0.0:
        e_m = 0.0
    if gamma <= 0.0:
        return e_m, 0.0, 0.0, 0.0
    if ni_v > 0:
        iv = iparams[oi2 + 1:oi2 + 1 + ni_v]
        fv = fparams[of2 + 1:of2 + 1 + nf_v]
        if v0 <= evaluate(iv, fv, R_eff, m_eff, E_eff, gamma, A, v0):
            return e_m, math.inf, 0.0, math.inf
    J = evaluate(ij, fj, R_eff, m_eff, E_eff, gamma, A, v0)
    if not J > 0.0:
        J = 0.0
    return e_m, J, 0.0, J


@njit(cache=True)
def collision_outcome(kind, iparams, fparams, R_eff, m_eff, E_eff, gamma, A, v0):
    """Mechanical restitution and cohesive impulse of one collision.

    Parameters
    ----------
    kind : int
        ``FIXED`` or a provider code of :mod:`cohesive.providers`.
    iparams, fparams : ndarray
        Integer / float parameters of the provider (``FIXED``: fparams =
        [e_m, J_c]; ``CLOSURE``: :func:`closure_arrays`).
    R_eff, m_eff, E_eff : float
        R* [m], m* [kg], E* [Pa] of the pair.
    gamma : float
        Surface energy per surface [J/m^2].
    A : float
        Viscoelastic dissipation constant [s].
    v0 : float
        Normal approach speed [m/s], > 0.

    Returns
    -------
    e_m : float
        Mechanical restitution coefficient [-].
    J_c, J_c_comp, J_c_rec : float
        Cohesive impulse and its compression / recovery parts [kg m/s].
    """
    if kind == FIXED:
        return fparams[0], fparams[1], 0.0, fparams[1]
    if kind == CLOSURE:
        return _closure_outcome(iparams, fparams, R_eff, m_eff, E_eff, gamma, A, v0)
    return provider_outcome(kind, iparams, fparams, R_eff, m_eff, E_eff, gamma, A, v0)
