"""Tangential (Coulomb) impulse at a sphere contact, shared by pair and wall.

For two solid spheres touching at one point the contact-point slip velocity
G_ct changes by (7/2) J_t/m* under a tangential impulse J_t on body 1 (see
docs/hardsphere.md, section 2), independently of the normal impulse.  Given
the normal impulse magnitude N that loads the contact [kg m/s], Coulomb's law
|J_t| <= f N leaves two outcomes:

* slip stops during the contact iff (2/7) m* |G_ct0| <= f N; then
  J_t = -(2/7) m* G_ct0 (the impulse that brings the slip to zero);
* otherwise the contact slides throughout and J_t = -f N t, t = G_ct0/|G_ct0|.

Both give the same J_t on the boundary, so post-collision velocities are
continuous across it.

Which N loads the contact is a modelling choice (docs/hardsphere.md,
section 3).  ``FRICTION_LOADS`` names the two options the operators offer.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cohesive.hardsphere.vectors import norm

#: friction-load codes passed into kernels.  "net": N is the net normal
#: impulse the contact transmits (default); "paper": N as printed in the
#: paper's Eqs. 4 and 10 (the cohesive impulses enter with a + sign);
#: "repulsive": the mechanical (repulsive) impulse (1 + e_m) m* u alone.
FRICTION_NET, FRICTION_PAPER, FRICTION_REPULSIVE = 0, 1, 2
FRICTION_LOADS = {"net": FRICTION_NET, "paper": FRICTION_PAPER, "repulsive": FRICTION_REPULSIVE}

#: regime codes returned by the kernels
REBOUND_STICK = 0  #: rebound; the contact-point slip stopped during the contact
REBOUND_SLIDE = 1  #: rebound; the contact slid throughout
AGGLOMERATED = 2  #: pair agglomerated / particle deposited on the wall

_TWO_SEVENTHS = 2.0 / 7.0


def friction_load_code(name: str) -> int:
    """Kernel code of a friction-load name ('net', 'paper' or 'repulsive')."""
    try:
        return FRICTION_LOADS[name]
    except KeyError:
        raise ValueError(f"friction_load = {name!r} is unknown; allowed: {sorted(FRICTION_LOADS)}") from None


@njit(cache=True)
def friction_normal_load(friction_load, net, printed, repulsive):
    """The normal impulse that loads Coulomb friction [kg m/s].

    Parameters
    ----------
    friction_load : int
        ``FRICTION_LOADS`` code.
    net, printed, repulsive : float
        The contact's net normal impulse, the paper's printed load and the
        repulsive (1 + e_m) m* u alone [kg m/s]; the pair and wall operators
        differ only in how they form ``printed``.
    """
    if friction_load == FRICTION_PAPER:
        return printed
    if friction_load == FRICTION_REPULSIVE:
        return repulsive
    return net


@njit(cache=True)
def tangential_impulse(g_ct, m_eff, f, load):
    """Coulomb tangential impulse on body 1.

    Parameters
    ----------
    g_ct : ndarray, shape (3,)
        Contact-point slip velocity before the collision, G_ct0 [m/s]
        (tangential to the contact plane).
    m_eff : float
        m* [kg] (m for a wall).
    f : float
        Coulomb friction coefficient [-], >= 0.
    load : float
        Normal impulse magnitude N loading the contact [kg m/s], >= 0.

    Returns
    -------
    J_t : ndarray, shape (3,)
        Tangential impulse on body 1 [kg m/s].
    sliding : bool
        True if the contact slides throughout the collision.
    """
    s = norm(g_ct)
    if s == 0.0:
        # no slip: no direction t and nothing for friction to do
        return np.zeros(3), False
    stop = _TWO_SEVENTHS * m_eff * s
    limit = f * load
    if stop > limit:
        scale = limit / s
        sliding = True
    else:
        scale = _TWO_SEVENTHS * m_eff
        sliding = False
    J_t = np.empty(3)
    for k in range(3):
        J_t[k] = -scale * g_ct[k]
    return J_t, sliding
