"""Agglomerates: the rigid two-sphere body a sticking pair forms, and its
replacement by one sphere of the summed volume (paper Eqs. 14-17, docs/model.md §7).

Both keep the total linear momentum and the total angular momentum about
the centre of mass,

    L = sum_i [ m_i (x_i - x_c) x (v_i - v_c) + I_i w_i ],  I_i = (2/5) m_i r_i^2,

which is the quantity the paper's Eq. 17 intends; Eq. 17 takes the moments
about the contact point instead and is right only when m1 r1 = m2 r2 (the
contact point is then the centre of mass) or when v_c is parallel to the
line of centres (docs/hardsphere.md, section 5).

Rigid agglomerate.  Two spheres with centres a distance d apart have, about
their centre of mass, an axisymmetric inertia tensor with axis e along the
line of centres:

    I_par  = (2/5)(m1 r1^2 + m2 r2^2)            (about e)
    I_perp = I_par + m* d^2                      (about any axis normal to e)

(I_perp with d = r1 + r2 is the paper's Eq. 16.)  The agglomerate's angular
velocity is w = I^-1 L = (L.e/I_par) e + (L - (L.e) e)/I_perp, and each
sphere moves with the rigid body: v_i = v_c + w x (x_i - x_c), w_i = w.

Merged sphere.  One sphere at x_c with M = m1 + m2, volume r1^3 + r2^3
(density kept when rho1 = rho2), velocity v_c and w = L/((2/5) M r^2).
"""
from __future__ import annotations


import numpy as np
from numba import njit

from cohesive.hardsphere.vectors import cross, dot, norm
from cohesive.physics.properties import reduced

_TWO_FIFTHS = 0.4


@njit(cache=True)
def centre_of_mass(x1, v1, m1, x2, v2, m2):
    """Centre of mass x_c [m] and its velocity v_c [m/s] of two bodies."""
    M = m1 + m2
    xc = np.empty(3)
    vc = np.empty(3)
    for k in range(3):
        # x1 + (m2/M)(x2 - x1) keeps x_c exact when m2 << m1 or m1 << m2
        xc[k] = x1[k] + m2 / M * (x2[k] - x1[k])
        vc[k] = (m1 * v1[k] + m2 * v2[k]) / M
    return xc, vc


@njit(cache=True)
def angular_momentum_about(p, x1, v1, w1, r1, m1, x2, v2, w2, r2, m2, v_ref):
    """Angular momentum of two spheres about point p [kg m^2/s].

    Orbital parts m_i (x_i - p) x (v_i - v_ref) plus spins (2/5) m_i r_i^2 w_i.
    Passing p = x_c and v_ref = v_c gives L about the centre of mass without
    the round-off of the (exactly cancelling) m_i (x_i - x_c) x v_c terms.
    """
    L = np.zeros(3)
    d1 = x1 - p
    d2 = x2 - p
    o1 = cross(d1, v1 - v_ref)
    o2 = cross(d2, v2 - v_ref)
    I1 = _TWO_FIFTHS * m1 * r1 * r1
    I2 = _TWO_FIFTHS * m2 * r2 * r2
    for k in range(3):
        L[k] = m1 * o1[k] + m2 * o2[k] + I1 * w1[k] + I2 * w2[k]
    return L


@njit(cache=True)
def agglomerate_kernel(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2):
    """Rigid two-sphere agglomerate of a sticking pair.

    Parameters
    ----------
    x1, v1, w1 : ndarray, shape (3,)
        Centre [m], velocity [m/s], angular velocity [rad/s] of sphere 1.
    r1, m1 : float
        Radius [m] and mass [kg] of sphere 1.
    x2, v2, w2, r2, m2
        The same for sphere 2; |x2 - x1| > 0.

    Returns
    -------
    xc, vc, w : ndarray, shape (3,)
        Centre of mass [m], its velocity [m/s] and the agglomerate's angular
        velocity [rad/s].
    v1_new, v2_new : ndarray, shape (3,)
        Centre velocities of the spheres moving with the rigid body [m/s].
    """
    xc, vc = centre_of_mass(x1, v1, m1, x2, v2, m2)
    L = angular_momentum_about(xc, x1, v1, w1, r1, m1, x2, v2, w2, r2, m2, vc)
    sep = x2 - x1
    d = norm(sep)
    e = sep / d
    I_par = _TWO_FIFTHS * (m1 * r1 * r1 + m2 * r2 * r2)
    I_perp = I_par + reduced(m1, m2) * d * d
    L_par = dot(L, e)
    w = np.empty(3)
    for k in range(3):
        w[k] = L_par / I_par * e[k] + (L[k] - L_par * e[k]) / I_perp
    v1_new = vc + cross(w, x1 - xc)
    v2_new = vc + cross(w, x2 - xc)
    return xc, vc, w, v1_new, v2_new


@njit(cache=True)
def kinetic_energy_kernel(m, r, v, w):
    """Translational + rotational kinetic energy of one solid sphere [J].

    (1/2) m |v|^2 + (1/2) (2/5) m r^2 |w|^2 with m [kg], r [m], v [m/s], w [rad/s].
    """
    return 0.5 * m * dot(v, v) + 0.5 * _TWO_FIFTHS * m * r * r * dot(w, w)


@njit(cache=True)
def merge_kernel(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2):
    """One sphere of the summed volume replacing two spheres.

    Parameters as :func:`agglomerate_kernel`.

    Returns
    -------
    x : ndarray, shape (3,)
        Centre of mass [m].
    v : ndarray, shape (3,)
        Centre-of-mass velocity [m/s].
    w : ndarray, shape (3,)
        Angular velocity L/((2/5) M r^2) [rad/s].
    r : float
        Radius (r1^3 + r2^3)^(1/3) [m].
    m : float
        Mass m1 + m2 [kg].
    """
    xc, vc = centre_of_mass(x1, v1, m1, x2, v2, m2)
    L = angular_momentum_about(xc, x1, v1, w1, r1, m1, x2, v2, w2, r2, m2, vc)
    M = m1 + m2
    r = (r1 * r1 * r1 + r2 * r2 * r2) ** (1.0 / 3.0)
    I = _TWO_FIFTHS * M * r * r
    w = L / I
    return xc, vc, w, r, M


# --------------------------------------------------------------------------
# Python wrappers
# --------------------------------------------------------------------------
def _checked_pair(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2):
    from cohesive.hardsphere._checks import check_distinct, vector3
    from cohesive.physics.validation import check_positive

    args = (
        vector3("x1", x1), vector3("v1", v1), vector3("w1", w1), check_positive("r1", r1), check_positive("m1", m1),
        vector3("x2", x2), vector3("v2", v2), vector3("w2", w2), check_positive("r2", r2), check_positive("m2", m2),
    )
    check_distinct(args[0], args[5])
    return args


def agglomerate(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2):
    """Rigid two-sphere agglomerate (momentum and angular momentum kept).

    Parameters
    ----------
    x1, v1, w1 : array_like, shape (3,)
        Centre [m], velocity [m/s], angular velocity [rad/s] of sphere 1.
    r1, m1 : float
        Radius [m] and mass [kg] of sphere 1, > 0.
    x2, v2, w2, r2, m2
        The same for sphere 2 (centres must differ).

    Returns
    -------
    xc, vc, w : ndarray, shape (3,)
        Centre of mass [m], its velocity [m/s], angular velocity [rad/s].

    Raises
    ------
    cohesive.physics.validation.InputError
        On a non-finite vector, non-positive radius or mass, or x1 == x2.
    """
    xc, vc, w, _, _ = agglomerate_kernel(*_checked_pair(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2))
    return xc, vc, w


def merge(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2):
    """Replace two spheres by one of the summed volume at the centre of mass.

    Mass, volume, linear momentum and angular momentum (orbital + spin,
    about the centre of mass, hence about any fixed point) are conserved;
    the new sphere's inertia is (2/5) M r^2.  Kinetic energy is *not*: a
    rotation perpendicular to the line of centres speeds up (the sphere is
    more compact than the pair), one about it slows down.

    Parameters
    ----------
    x1, v1, w1 : array_like, shape (3,)
        Centre [m], velocity [m/s], angular velocity [rad/s] of sphere 1.
    r1, m1 : float
        Radius [m] and mass [kg] of sphere 1, > 0.
    x2, v2, w2, r2, m2
        The same for sphere 2 (centres must differ).

    Returns
    -------
    x, v, w : ndarray, shape (3,)
        Centre [m], velocity [m/s], angular velocity [rad/s] of the sphere.
    r : float
        Radius [m].
    m : float
        Mass [kg].
    """
    x, v, w, r, m = merge_kernel(*_checked_pair(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2))
    return x, v, w, float(r), float(m)
