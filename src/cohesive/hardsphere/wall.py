"""Particle-wall collision of the extended hard-sphere model (paper Eqs. 1-5,
docs/model.md §7; derivation in docs/hardsphere.md, section 4).

Convention (the pair's with the wall as body 2): n_wall is the unit normal
pointing from the particle into the wall, approach <=> u = v.n_wall > 0,
contact point x + r n_wall, slip velocity G_ct0 = v - u n_wall + r w x n_wall.

Cohesive impulses are magnitudes of the attractive impulse (towards the
wall) during compression, J_comp, and recovery, J_rec [kg m/s]; e_m is the
ratio of the mechanical (repulsive) impulses of recovery and compression.
Compression ends at zero normal velocity, so its mechanical impulse is
m u + J_comp and the rebound speed is

    s = e_m u - (J_rec - e_m J_comp)/m = e_m u - J_eff/m,

the pair operator's rule with J_c = J_eff = J_rec - e_m J_comp and m* = m.
The particle deposits (v = w = 0) iff J_eff > 0 and J_eff >= e_m m u, i.e.
s <= 0 (Eq. 5).  The net normal impulse is N = (1 + e_m) m u - J_eff; the
paper's Eq. 4 bounds friction with (1 + e_m) m u + e_m J_comp + J_rec instead
(``friction_load="paper"``).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.physics.validation import InputError, check_positive
from cohesive.hardsphere import _checks
from cohesive.hardsphere.contact import (
    AGGLOMERATED, REBOUND_SLIDE, REBOUND_STICK, friction_load_code, friction_normal_load, tangential_impulse,
)
from cohesive.hardsphere.vectors import cross, dot

_FIVE_HALVES = 2.5


@njit(cache=True)
def collide_wall_kernel(v, w, r, m, n_wall, e_m, f, J_c_comp, J_c_rec, friction_load):
    """Post-collision state of a sphere hitting a flat wall (numba kernel).

    Parameters
    ----------
    v, w : ndarray, shape (3,)
        Velocity [m/s] and angular velocity [rad/s] of the sphere.
    r, m : float
        Radius [m] and mass [kg].
    n_wall : ndarray, shape (3,)
        Unit normal from the particle into the wall.
    e_m : float
        Mechanical restitution coefficient [-], 0 <= e_m <= 1.
    f : float
        Coulomb friction coefficient [-], >= 0.
    J_c_comp, J_c_rec : float
        Attractive impulse during compression and recovery [kg m/s]
        (J_c_rec = +inf for a contact that sticks).
    friction_load : int
        ``FRICTION_LOADS`` code (0 "net", 1 "paper", 2 "repulsive").

    Returns
    -------
    v, w : ndarray, shape (3,)
        Post-collision velocity [m/s] and angular velocity [rad/s]; zero if
        the particle deposits.
    regime : int
        REBOUND_STICK, REBOUND_SLIDE or AGGLOMERATED (deposited).

    Notes
    -----
    Assumes the input a wrapper would accept: u = v.n_wall > 0, |n_wall| = 1,
    positive r and m, 0 <= e_m <= 1, f >= 0, finite J_c_comp,
    J_c_rec - e_m J_c_comp >= -(1 - e_m) m u.
    """
    u = dot(v, n_wall)
    J_eff = J_c_rec - e_m * J_c_comp
    if J_eff > 0.0 and J_eff >= e_m * m * u:
        return np.zeros(3), np.zeros(3), AGGLOMERATED

    slip = v - u * n_wall + r * cross(w, n_wall)
    N = (1.0 + e_m) * m * u - J_eff
    load = friction_normal_load(friction_load, N, (1.0 + e_m) * m * u + e_m * J_c_comp + J_c_rec, (1.0 + e_m) * m * u)
    J_t, sliding = tangential_impulse(slip, m, f, load)
    J = J_t - N * n_wall
    v_new = v + J / m
    w_new = w + _FIVE_HALVES / (m * r) * cross(n_wall, J)
    regime = REBOUND_SLIDE if sliding else REBOUND_STICK
    return v_new, w_new, regime


def check_wall_input(v, w, r, m, n_wall, e_m, f, J_c_comp, J_c_rec):
    """Validated, converted arguments of :func:`collide_wall` (n_wall normalised).

    Raises
    ------
    cohesive.physics.validation.InputError
        Naming the parameter and its allowed range.
    """
    v, w = _checks.vector3("v", v), _checks.vector3("w", w)
    n_wall = _checks.vector3("n_wall", n_wall)
    length = float(np.linalg.norm(n_wall))
    if not length > 0.0:
        raise InputError("n_wall = [0, 0, 0] has no direction; allowed: |n_wall| > 0")
    n_wall = n_wall / length
    r, m = check_positive("r", r), check_positive("m", m)
    e_m = _checks.restitution("e_m", e_m)
    f = _checks.friction("f", f)
    J_c_comp = _checks.impulse("J_c_comp", J_c_comp)
    if math.isinf(J_c_comp):
        raise InputError("J_c_comp = inf is out of range; allowed: finite [kg m/s] (compression always ends)")
    J_c_rec = _checks.impulse("J_c_rec", J_c_rec)
    u = float(n_wall @ v)
    if not u > 0.0:
        raise InputError(
            f"v.n_wall = {u!r} m/s: the particle is not approaching the wall; allowed: v.n_wall > 0 "
            "with n_wall pointing from the particle into the wall"
        )
    J_min = -(1.0 - e_m) * m * u
    if J_c_rec - e_m * J_c_comp < J_min:
        raise InputError(
            f"J_c_rec - e_m J_c_comp = {J_c_rec - e_m * J_c_comp!r} kg m/s would make the rebound superelastic; "
            f"allowed: J_c_rec - e_m J_c_comp >= -(1 - e_m) m v.n_wall = {J_min!r} kg m/s"
        )
    return v, w, r, m, n_wall, e_m, f, J_c_comp, J_c_rec


def collide_wall(v, w, r, m, n_wall, e_m, f, J_c_comp=0.0, J_c_rec=0.0, *, friction_load="net"):
    """Collision of a cohesive sphere with a flat wall (extended hard-sphere model).

    Parameters
    ----------
    v, w : array_like, shape (3,)
        Velocity [m/s] and angular velocity [rad/s] of the sphere.
    r, m : float
        Radius [m] and mass [kg], > 0.
    n_wall : array_like, shape (3,)
        Normal pointing from the particle into the wall (normalised here).
    e_m : float
        Mechanical restitution coefficient [-], 0 <= e_m <= 1.
    f : float
        Coulomb friction coefficient [-], >= 0.
    J_c_comp, J_c_rec : float
        Attractive impulse during compression / recovery [kg m/s]; both 0
        give the standard model.  J_c_rec may be +inf (a contact that sticks).
    friction_load : {"net", "paper", "repulsive"}
        Normal impulse bounding friction: the net normal impulse, the
        paper's Eq. 4 (1 + e_m) m u + e_m J_c_comp + J_c_rec, or the
        repulsive impulse (1 + e_m) m u alone.

    Returns
    -------
    v, w : ndarray, shape (3,)
        Post-collision velocity [m/s] and angular velocity [rad/s].
    deposited : bool
        True if the particle sticks to the wall (then v = w = 0).

    Raises
    ------
    cohesive.physics.validation.InputError
        On a particle that is not approaching, non-finite vectors, a zero
        normal, non-positive r or m, e_m outside [0, 1], f < 0, NaN or
        infinite J_c_comp, or a superelastic combination of impulses.
    """
    args = check_wall_input(v, w, r, m, n_wall, e_m, f, J_c_comp, J_c_rec)
    v_new, w_new, regime = collide_wall_kernel(*args, friction_load_code(friction_load))
    return v_new, w_new, bool(regime == AGGLOMERATED)
