"""Particle-particle collision of the extended hard-sphere model (paper
Eqs. 6-13, docs/model.md §7; derivation in docs/hardsphere.md, section 2).

Conventions: n = (x2 - x1)/|x2 - x1|, G0 = v1 - v2, approach <=> n.G0 > 0,
contact point x1 + r1 n, slip velocity

    G_ct0 = G0 - (G0.n) n + r1 w1 x n + r2 w2 x n,   t = G_ct0/|G_ct0|.

With u = n.G0 the impulse on sphere 1 (-J on sphere 2) is

    J = -N n + J_t,   N = (1 + e_m) m* u - J_c,

so that n.G_after = -e_m u + J_c/m*.  J_t is the Coulomb impulse of
:mod:`cohesive.hardsphere.contact` with the friction load N ("net", default)
or (1 + e_m) m* u + J_c (the paper's Eq. 10, "paper"), or (1 + e_m) m* u
("repulsive").  The pair
agglomerates iff J_c > 0 and J_c >= e_m m* u (Eq. 12); it then moves as the
rigid body of :mod:`cohesive.hardsphere.agglomerate`.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cohesive.physics.properties import reduced
from cohesive.physics.validation import InputError, check_positive
from cohesive.hardsphere import _checks
from cohesive.hardsphere.agglomerate import agglomerate_kernel
from cohesive.hardsphere.contact import (
    AGGLOMERATED, REBOUND_SLIDE, REBOUND_STICK, friction_load_code, friction_normal_load, tangential_impulse,
)
from cohesive.hardsphere.vectors import cross, dot, norm

_FIVE_HALVES = 2.5


@njit(cache=True)
def collide_pair_kernel(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2, e_m, f, J_c, friction_load):
    """Post-collision state of two approaching spheres (numba kernel).

    Parameters
    ----------
    x1, v1, w1 : ndarray, shape (3,)
        Centre [m], velocity [m/s], angular velocity [rad/s] of sphere 1.
    r1, m1 : float
        Radius [m], mass [kg] of sphere 1.
    x2, v2, w2, r2, m2
        The same for sphere 2.
    e_m : float
        Mechanical restitution coefficient [-], 0 <= e_m <= 1.
    f : float
        Coulomb friction coefficient [-], >= 0.
    J_c : float
        Cohesive impulse [kg m/s]; +inf for a contact that sticks.
    friction_load : int
        ``FRICTION_LOADS`` code (0 "net", 1 "paper", 2 "repulsive").

    Returns
    -------
    v1, w1, v2, w2 : ndarray, shape (3,)
        Post-collision velocities [m/s] and angular velocities [rad/s].
    regime : int
        REBOUND_STICK, REBOUND_SLIDE or AGGLOMERATED.

    Notes
    -----
    Assumes the input a wrapper would accept: n.G0 > 0, positive r and m,
    0 <= e_m <= 1, f >= 0, J_c >= -(1 - e_m) m* n.G0 (no superelastic
    rebound).  For exact angular-momentum conservation the spheres must touch,
    |x2 - x1| = r1 + r2.
    """
    m_eff = reduced(m1, m2)
    sep = x2 - x1
    n = sep / norm(sep)
    G0 = v1 - v2
    u = dot(G0, n)
    if J_c > 0.0 and J_c >= e_m * m_eff * u:
        xc, vc, w, v1_new, v2_new = agglomerate_kernel(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2)
        return v1_new, w.copy(), v2_new, w.copy(), AGGLOMERATED

    slip = G0 - u * n + r1 * cross(w1, n) + r2 * cross(w2, n)
    N = (1.0 + e_m) * m_eff * u - J_c
    load = friction_normal_load(friction_load, N, (1.0 + e_m) * m_eff * u + J_c, (1.0 + e_m) * m_eff * u)
    J_t, sliding = tangential_impulse(slip, m_eff, f, load)
    J = J_t - N * n
    nxJ = cross(n, J)
    v1_new = v1 + J / m1
    v2_new = v2 - J / m2
    # I_i dw_i = r_i n x J with I_i = (2/5) m_i r_i^2 (Eq. 6c, 6d)
    w1_new = w1 + _FIVE_HALVES / (m1 * r1) * nxJ
    w2_new = w2 + _FIVE_HALVES / (m2 * r2) * nxJ
    regime = REBOUND_SLIDE if sliding else REBOUND_STICK
    return v1_new, w1_new, v2_new, w2_new, regime


def check_pair_input(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2, e_m, f, J_c):
    """Validated, converted arguments of :func:`collide_pair` (a tuple).

    Raises
    ------
    cohesive.physics.validation.InputError
        Naming the parameter and its allowed range.
    """
    x1, v1, w1 = _checks.vector3("x1", x1), _checks.vector3("v1", v1), _checks.vector3("w1", w1)
    x2, v2, w2 = _checks.vector3("x2", x2), _checks.vector3("v2", v2), _checks.vector3("w2", w2)
    r1, m1 = check_positive("r1", r1), check_positive("m1", m1)
    r2, m2 = check_positive("r2", r2), check_positive("m2", m2)
    e_m = _checks.restitution("e_m", e_m)
    f = _checks.friction("f", f)
    J_c = _checks.impulse("J_c", J_c)
    _checks.check_distinct(x1, x2)
    n = (x2 - x1) / np.linalg.norm(x2 - x1)
    u = float(n @ (v1 - v2))
    if not u > 0.0:
        raise InputError(
            f"n.(v1 - v2) = {u!r} m/s: the pair is not approaching; allowed: n.(v1 - v2) > 0 "
            "with n = (x2 - x1)/|x2 - x1|"
        )
    m_eff = reduced(m1, m2)
    J_min = -(1.0 - e_m) * m_eff * u
    if J_c < J_min:
        raise InputError(
            f"J_c = {J_c!r} kg m/s would make the rebound superelastic; allowed: "
            f"J_c >= -(1 - e_m) m* n.(v1 - v2) = {J_min!r} kg m/s"
        )
    return x1, v1, w1, r1, m1, x2, v2, w2, r2, m2, e_m, f, J_c


def collide_pair(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2, e_m, f, J_c, *, friction_load="net"):
    """Collision of two cohesive spheres in the extended hard-sphere model.

    Parameters
    ----------
    x1, v1, w1 : array_like, shape (3,)
        Centre [m], velocity [m/s], angular velocity [rad/s] of sphere 1 at
        contact.
    r1, m1 : float
        Radius [m] and mass [kg] of sphere 1, > 0.
    x2, v2, w2, r2, m2
        The same for sphere 2.
    e_m : float
        Mechanical restitution coefficient [-], 0 <= e_m <= 1.
    f : float
        Coulomb friction coefficient [-], >= 0.
    J_c : float
        Cohesive impulse [kg m/s], >= -(1 - e_m) m* n.G0 (0 gives the
        standard hard-sphere model); +inf for a contact that sticks.
    friction_load : {"net", "paper", "repulsive"}
        Normal impulse bounding friction: the net normal impulse
        (1 + e_m) m* n.G0 - J_c, the paper's (1 + e_m) m* n.G0 + J_c, or the
        repulsive impulse (1 + e_m) m* n.G0 alone.

    Returns
    -------
    v1, w1, v2, w2 : ndarray, shape (3,)
        Post-collision velocities [m/s] and angular velocities [rad/s].  An
        agglomerated pair moves as one rigid body: both spheres get its
        angular velocity and v_i = v_c + w x (x_i - x_c).
    agglomerated : bool
        True if the pair sticks (J_c > 0 and J_c >= e_m m* n.G0).

    Raises
    ------
    cohesive.physics.validation.InputError
        On a pair that is not approaching, non-finite vectors, non-positive
        r or m, e_m outside [0, 1], f < 0, NaN J_c, or a superelastic J_c.
    """
    args = check_pair_input(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2, e_m, f, J_c)
    v1n, w1n, v2n, w2n, regime = collide_pair_kernel(*args, friction_load_code(friction_load))
    return v1n, w1n, v2n, w2n, bool(regime == AGGLOMERATED)
