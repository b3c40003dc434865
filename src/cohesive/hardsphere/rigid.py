"""Rigid bodies made of spheres: the collision impulse at a sphere contact of two
rigid bodies, the free rotation of a two-sphere body and the kinetic energy of
a rigid cluster (docs/hardsphere.md, section 10).

Collision.  Body i has mass m_i [kg], inverse inertia tensor W_i about its
centre of mass [1/(kg m^2)], velocity v_i [m/s] and angular velocity w_i
[rad/s]; rho_i is the vector from its centre of mass to the contact point [m]
and n the unit normal from body 1 to body 2.  An impulse J on body 1 (-J on
body 2) changes the relative contact-point velocity g = c_1 - c_2 by K J with

    K = (1/m_1 + 1/m_2) 1 - S(rho_1) W_1 S(rho_1) - S(rho_2) W_2 S(rho_2),

S(a) x = a x x.  The extended hard-sphere law is applied with the contact's
normal effective mass m_n = 1/(n.K.n) in place of m*: N = (1 + e_m) m_n u - J_c
with u = n.g_0, and the pair agglomerates iff J_c > 0 and J_c >= e_m m_n u
(Eq. 12).  The tangential impulse J_t (in the contact plane) is the one that
stops the slip for the given N, P K P J_t = -P (g_0 - N K n); if
|J_t| > f N_load the contact slides and J_t is scaled to f N_load.  For two
spheres K = (1/m*)(n n + (7/2)(1 - n n)) and both reduce to
:func:`cohesive.hardsphere.collide_pair_kernel` exactly.  For a general K the
slip direction turns during the contact (Routh); scaling the sticking impulse
keeps its end direction, the standard impulse-based simplification, and
never adds energy: for fixed N the kinetic energy is a convex quadratic in
J_t with its minimum at the sticking impulse, and J_t = 0 dissipates.

Free rotation of a two-sphere body.  With centres on the axis a (unit
vector), the inertia tensor is axisymmetric (I_par about a, I_perp normal to
it; :mod:`cohesive.hardsphere.agglomerate`).  Without torque the angular
momentum L is constant and da/dt = w x a = (L/I_perp) x a: the axis, and so
both sphere centres, turn about L at the constant rate |L|/I_perp
(exactly; :func:`rotate_about`).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.hardsphere.contact import AGGLOMERATED, REBOUND_SLIDE, REBOUND_STICK, friction_normal_load
from cohesive.hardsphere.vectors import cross, dot, norm

_TWO_FIFTHS = 0.4


@njit(cache=True)
def matvec3(A, x):
    """A x of a 3x3 matrix and a 3-vector (written out: no BLAS call in the kernels)."""
    out = np.empty(3)
    for p in range(3):
        out[p] = A[p, 0] * x[0] + A[p, 1] * x[1] + A[p, 2] * x[2]
    return out


@njit(cache=True)
def solve3(A, b):
    """x with A x = b for a non-singular 3x3 A (Cramer's rule; A is an inertia tensor here)."""
    c00 = A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1]
    c01 = A[1, 2] * A[2, 0] - A[1, 0] * A[2, 2]
    c02 = A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]
    det = A[0, 0] * c00 + A[0, 1] * c01 + A[0, 2] * c02
    x = np.empty(3)
    x[0] = (b[0] * c00 + A[0, 1] * (b[2] * A[1, 2] - b[1] * A[2, 2]) + A[0, 2] * (b[1] * A[2, 1] - b[2] * A[1, 1])) / det
    x[1] = (A[0, 0] * (b[1] * A[2, 2] - b[2] * A[1, 2]) + b[0] * c01 + A[0, 2] * (b[2] * A[1, 0] - b[1] * A[2, 0])) / det
    x[2] = (A[0, 0] * (b[2] * A[1, 1] - b[1] * A[2, 1]) + A[0, 1] * (b[1] * A[2, 0] - b[2] * A[1, 0]) + b[0] * c02) / det
    return x


@njit(cache=True)
def rotate_about(v, k, angle):
    """v rotated by ``angle`` [rad] about the unit vector k (Rodrigues' formula; new array)."""
    c = math.cos(angle)
    s = math.sin(angle)
    kv = dot(k, v)
    kxv = cross(k, v)
    out = np.empty(3)
    for q in range(3):
        out[q] = v[q] * c + kxv[q] * s + k[q] * kv * (1.0 - c)
    return out


@njit(cache=True)
def axial_inverse_inertia(axis, I_perp, I_par):
    """Inverse inertia tensor [1/(kg m^2)] of an axisymmetric body with unit axis ``axis``."""
    W = np.empty((3, 3))
    for p in range(3):
        for q in range(3):
            delta = 1.0 if p == q else 0.0
            W[p, q] = (delta - axis[p] * axis[q]) / I_perp + axis[p] * axis[q] / I_par
    return W


@njit(cache=True)
def sphere_inverse_inertia(m, r):
    """Inverse inertia tensor 1/((2/5) m r^2) 1 of a solid sphere [1/(kg m^2)]."""
    W = np.zeros((3, 3))
    for p in range(3):
        W[p, p] = 1.0 / (_TWO_FIFTHS * m * r * r)
    return W


@njit(cache=True)
def _skew_sandwich(rho, W):
    """-S(rho) W S(rho) [1/kg] (the rotational part of K for one body)."""
    S = np.zeros((3, 3))
    S[0, 1] = -rho[2]
    S[0, 2] = rho[1]
    S[1, 0] = rho[2]
    S[1, 2] = -rho[0]
    S[2, 0] = -rho[1]
    S[2, 1] = rho[0]
    out = np.empty((3, 3))
    for p in range(3):
        for q in range(3):
            acc = 0.0
            for k in range(3):
                for l in range(3):
                    acc += S[p, k] * W[k, l] * S[l, q]
            out[p, q] = -acc
    return out


@njit(cache=True)
def contact_matrix(rho1, m1, W1, rho2, m2, W2):
    """K [1/kg] of the module docstring (m2 = inf and W2 = 0 for a wall)."""
    K = _skew_sandwich(rho1, W1) + _skew_sandwich(rho2, W2)
    inv_m = 1.0 / m1 + 1.0 / m2
    for p in range(3):
        K[p, p] += inv_m
    return K


@njit(cache=True)
def _tangent_basis(n):
    """Two unit vectors spanning the plane normal to the unit vector n."""
    a = np.zeros(3)
    k = 0
    for q in (1, 2):
        if abs(n[q]) < abs(n[k]):
            k = q
    a[k] = 1.0
    t1 = cross(n, a)
    t1 = t1 / norm(t1)
    t2 = cross(n, t1)
    return t1, t2


@njit(cache=True)
def sticking_tangential_impulse(K, n, g):
    """The contact-plane impulse J_t [kg m/s] with P (g + K J_t) = 0 (g: slip velocity to cancel [m/s])."""
    t1, t2 = _tangent_basis(n)
    Kt1 = matvec3(K, t1)
    Kt2 = matvec3(K, t2)
    a11 = dot(t1, Kt1)
    a12 = dot(t1, Kt2)
    a21 = dot(t2, Kt1)
    a22 = dot(t2, Kt2)
    b1 = -dot(t1, g)
    b2 = -dot(t2, g)
    det = a11 * a22 - a12 * a21
    x1 = (b1 * a22 - a12 * b2) / det
    x2 = (a11 * b2 - a21 * b1) / det
    return x1 * t1 + x2 * t2


@njit(cache=True)
def collide_bodies_kernel(n, g0, K, e_m, f, J_c, friction_load):
    """Impulse on body 1 at a sphere contact of two rigid bodies (numba kernel).

    Parameters
    ----------
    n : ndarray, shape (3,)
        Unit contact normal from body 1 to body 2.
    g0 : ndarray, shape (3,)
        Relative contact-point velocity c_1 - c_2 before the collision [m/s], n.g0 > 0.
    K : ndarray, shape (3, 3)
        :func:`contact_matrix` [1/kg].
    e_m, f, J_c, friction_load
        As :func:`cohesive.hardsphere.collide_pair_kernel` (J_c [kg m/s]).

    Returns
    -------
    J : ndarray, shape (3,)
        Impulse on body 1 [kg m/s] (zero if the pair agglomerates).
    m_n : float
        Normal effective mass 1/(n.K.n) [kg].
    regime : int
        REBOUND_STICK, REBOUND_SLIDE or AGGLOMERATED.
    """
    m_n = 1.0 / dot(n, matvec3(K, n))
    u = dot(n, g0)
    if J_c > 0.0 and J_c >= e_m * m_n * u:
        return np.zeros(3), m_n, AGGLOMERATED
    N = (1.0 + e_m) * m_n * u - J_c
    load = friction_normal_load(friction_load, N, (1.0 + e_m) * m_n * u + J_c, (1.0 + e_m) * m_n * u)
    g = g0 - N * matvec3(K, n)
    J_t = sticking_tangential_impulse(K, n, g)
    s = norm(J_t)
    limit = f * load
    regime = REBOUND_STICK
    if s > limit:
        J_t = J_t * (limit / s)
        regime = REBOUND_SLIDE
    return J_t - N * n, m_n, regime


@njit(cache=True)
def cluster_inertia(xs, rs, ms, xc):
    """Inertia tensor [kg m^2] about xc of solid spheres at xs (k, 3) with radii rs, masses ms."""
    I = np.zeros((3, 3))
    for k in range(xs.shape[0]):
        d = xs[k] - xc
        d2 = dot(d, d)
        own = _TWO_FIFTHS * ms[k] * rs[k] * rs[k]
        for p in range(3):
            I[p, p] += own + ms[k] * d2
            for q in range(3):
                I[p, q] -= ms[k] * d[p] * d[q]
    return I


@njit(cache=True)
def rigid_kinetic_energy(M, v, I, L):
    """(1/2) M |v|^2 + (1/2) L.I^-1.L [J] of a rigid body (I: inertia tensor [kg m^2], L [kg m^2/s])."""
    w = solve3(I, L)
    return 0.5 * M * dot(v, v) + 0.5 * dot(w, L)
