"""Collision outcome (e_m, J_c) the scene engine asks for at every contact.

The engine calls :func:`collision_outcome` from inside its kernels with the
pair properties of the two spheres that touch.  Two families of outcome:

* ``FIXED`` (code -1): a constant mechanical restitution e_m = fparams[0]
  [-] and a constant cohesive impulse J_c = fparams[1] [kg m/s]; used by the
  verification tests (e_m = 1, J_c = 0 is the elastic gas) and for walls.
* every other code is a cohesion provider of :mod:`cohesive.providers`
  (``none``, ``direct``, ``closure`` = the fitted/printed closures of the
  ``paper`` and ``consistent`` models), evaluated by
  ``provider_outcome(kind, iparams, fparams, R, m, E, gamma, A, v0)``.
  Closures are evaluated wherever the scene needs them, also outside the
  range they were fitted on (docs/scenes.md, section 5).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.providers import KIND_CLOSURE, provider_outcome

#: code of the constant outcome (not a provider)
FIXED = -1
#: code of the closure-fed outcome (a provider kind of :mod:`cohesive.providers`)
CLOSURE = KIND_CLOSURE


@njit(cache=True)
def collision_outcome(kind, iparams, fparams, R_eff, m_eff, E_eff, gamma, A, v0):
    """Mechanical restitution and cohesive impulse of one collision.

    Parameters
    ----------
    kind : int
        ``FIXED`` or a provider code of :mod:`cohesive.providers`.
    iparams, fparams : ndarray
        Integer / float parameters of the provider (``FIXED``: fparams =
        [e_m, J_c]; ``CLOSURE``: :func:`cohesive.providers.closure_arrays`).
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
    return provider_outcome(kind, iparams, fparams, R_eff, m_eff, E_eff, gamma, A, v0)
