"""Collisions of rigid two-sphere bodies in the scene engine (``mati[MI_RIGID]``; docs/scenes.md, section 1).

:func:`body_contact` (the provider's inputs), :func:`resolve_body_pair` and
:func:`process_body_wall` resolve a contact of a two-sphere body (:mod:`.rigid`: geometry, motion and contact times) with
the rigid-body impulse of :mod:`cohesive.hardsphere.rigid`;
:func:`make_pair_body` turns a sticking pair of spheres into a body, and an
agglomeration that involves a body is merged into one sphere of the summed
volume (:func:`merge_bodies`): bodies of three or more spheres are not
modelled (their free rotation has no closed form).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.hardsphere.contact import AGGLOMERATED
from cohesive.hardsphere.rigid import (
    axial_inverse_inertia, cluster_inertia, collide_bodies_kernel, contact_matrix, matvec3, rigid_kinetic_energy,
    sphere_inverse_inertia,
)
from cohesive.hardsphere.vectors import cross, dot, norm
from cohesive.physics.properties import reduced
from cohesive.scenes.engine.layout import (
    BD_AX, BD_D1, BD_D2, BD_IPAR, BD_IPERP, BD_KIND, BD_L, BD_M1, BD_M2, BD_R1, BD_R2, BODY_PAIR, BODY_SPHERE,
    MF_EWALL, MF_FWALL, MI_FLOAD, N_RX,
)
from cohesive.scenes.engine.rigid import (
    EPS_GAP, axis_at, body_omega, closest_members, is_pair_body, members, place_survivor, separation,
    set_angular_momentum,
    slot_omega, wall_gap,
)

@njit(cache=True)
def body_kinetic_energy(bdy, idb, mass, rad, vel, omg, slot, t):
    """Kinetic energy [J] of a slot at time t: (1/2) M V^2 + (1/2) w.L for a body, the sphere's otherwise."""
    v = vel[slot]
    if is_pair_body(bdy, idb):
        w = body_omega(bdy, idb, axis_at(bdy, idb, t))
        return 0.5 * mass[slot] * dot(v, v) + 0.5 * dot(w, bdy[idb, BD_L:BD_L + 3])
    wv = omg[slot]
    return 0.5 * mass[slot] * dot(v, v) + 0.2 * mass[slot] * rad[slot] * rad[slot] * dot(wv, wv)


@njit(cache=True)
def make_pair_body(a, b, t, xa, xb, xc, vc, L, x0, vel, omg, rad, mass, alive, bdy, ids):
    """Turn touching spheres a, b (centres xa, xb at time t) into the rigid two-sphere body of slot a.

    xc, vc, L: centre of mass [m], its velocity [m/s] and the angular momentum
    about it [kg m^2/s] (kept); b is removed.
    """
    ia = ids[a]
    ma = mass[a]
    mb = mass[b]
    M = ma + mb
    sep = xb - xa
    d = norm(sep)
    I_par = 0.4 * (ma * rad[a] ** 2 + mb * rad[b] ** 2)
    row = bdy[ia]
    row[:] = 0.0
    row[BD_KIND] = BODY_PAIR
    row[BD_D1] = mb / M * d
    row[BD_D2] = ma / M * d
    row[BD_R1] = rad[a]
    row[BD_R2] = rad[b]
    row[BD_M1] = ma
    row[BD_M2] = mb
    row[BD_IPAR] = I_par
    row[BD_IPERP] = I_par + ma * mb / M * d * d
    for q in range(3):
        row[BD_AX + q] = sep[q] / d
    w = set_angular_momentum(bdy, ia, L, t)
    place_survivor(a, b, t, xc, vc, w, max(row[BD_D1] + row[BD_R1], row[BD_D2] + row[BD_R2]), M,
                   x0, vel, omg, rad, mass, alive)


@njit(cache=True)
def _own_angular_momentum(bdy, idb, mass, rad, omg, slot):
    """Angular momentum of a slot about its own centre of mass [kg m^2/s]."""
    if is_pair_body(bdy, idb):
        return bdy[idb, BD_L:BD_L + 3].copy()
    return 0.4 * mass[slot] * rad[slot] * rad[slot] * omg[slot]


@njit(cache=True)
def _sphere_masses(bdy, idb, mass, n):
    """Masses [kg] of a slot's n spheres."""
    ms = np.empty(n)
    if n == 2:
        ms[0] = bdy[idb, BD_M1]
        ms[1] = bdy[idb, BD_M2]
    else:
        ms[0] = mass
    return ms


@njit(cache=True)
def merge_bodies(a, b, t, xa, xb, x0, vel, omg, rad, mass, alive, bdy, ids):
    """Merge slots a and b (COMs xa, xb at time t, pre-collision state) into one sphere of the
    summed volume in slot a; b is removed.

    Returns the kinetic energies [J] of the rigid cluster of all their spheres
    (momentum and angular momentum kept) and of the merged sphere.
    """
    ia = ids[a]
    ib = ids[b]
    ma = mass[a]
    mb = mass[b]
    M = ma + mb
    xc = xa + mb / M * (xb - xa)
    vc = (ma * vel[a] + mb * vel[b]) / M
    L = (_own_angular_momentum(bdy, ia, mass, rad, omg, a) + _own_angular_momentum(bdy, ib, mass, rad, omg, b)
         + ma * cross(xa - xc, vel[a] - vc) + mb * cross(xb - xc, vel[b] - vc))
    oa, ra, na = members(bdy, ia, rad[a], t)
    ob, rb, nb = members(bdy, ib, rad[b], t)
    xs = np.empty((na + nb, 3))
    rs = np.empty(na + nb)
    ms = np.empty(na + nb)
    msa = _sphere_masses(bdy, ia, ma, na)
    msb = _sphere_masses(bdy, ib, mb, nb)
    for k in range(na):
        xs[k] = xa + oa[k]
        rs[k] = ra[k]
        ms[k] = msa[k]
    for k in range(nb):
        xs[na + k] = xb + ob[k]
        rs[na + k] = rb[k]
        ms[na + k] = msb[k]
    ke_rigid = rigid_kinetic_energy(M, vc, cluster_inertia(xs, rs, ms, xc), L)
    vol = 0.0
    for k in range(rs.shape[0]):
        vol += rs[k] ** 3
    r = vol ** (1.0 / 3.0)
    w = L / (0.4 * M * r * r)
    place_survivor(a, b, t, xc, vc, w, r, M, x0, vel, omg, rad, mass, alive)
    bdy[ia, BD_KIND] = BODY_SPHERE
    bdy[ib, BD_KIND] = BODY_SPHERE
    return ke_rigid, 0.5 * M * dot(vc, vc) + 0.5 * dot(w, L)


@njit(cache=True)
def _inverse_inertia(bdy, idb, mass, rad, slot, t):
    if is_pair_body(bdy, idb):
        return axial_inverse_inertia(axis_at(bdy, idb, t), bdy[idb, BD_IPERP], bdy[idb, BD_IPAR])
    return sphere_inverse_inertia(mass[slot], rad[slot])


@njit(cache=True)
def _apply(bdy, idb, x0, vel, omg, mass, rad, slot, x, rho, J, t):
    """Impulse J [kg m/s] at lever arm rho [m] on slot (COM x at time t)."""
    for q in range(3):
        vel[slot, q] += J[q] / mass[slot]
        x0[slot, q] = x[q] - vel[slot, q] * t
    dL = cross(rho, J)
    if is_pair_body(bdy, idb):
        w = set_angular_momentum(bdy, idb, bdy[idb, BD_L:BD_L + 3] + dL, t)
        omg[slot] = w
    else:
        omg[slot] += dL / (0.4 * mass[slot] * rad[slot] * rad[slot])


@njit(cache=True)
def _body_geometry(a, b, t, x0, vel, omg, rad, mass, lo, hi, periodic, bdy, ids):
    """The contact of slots a, b (at least one a body) at time t: that of their closest spheres.

    Returns the COMs xa, xb [m], the unit normal n (a -> b), the lever arms
    rho_a, rho_b [m], the relative contact-point velocity g0 [m/s], K [1/kg],
    the touching spheres' R* [m], their surface gap [m] and the relative
    velocity of their centres [m/s].
    """
    ia = ids[a]
    ib = ids[b]
    D, dv = separation(x0, vel, a, b, t, lo, hi, periodic)
    xa = np.empty(3)
    for q in range(3):
        xa[q] = x0[a, q] + vel[a, q] * t
    xb = xa - D
    oa, ra, na = members(bdy, ia, rad[a], t)
    ob, rb, nb = members(bdy, ib, rad[b], t)
    gap, k, l = closest_members(D, oa, ra, na, ob, rb, nb)
    pa = xa + oa[k]
    sep = (xb + ob[l]) - pa
    n = sep / norm(sep)
    contact = pa + ra[k] * n
    rho_a = contact - xa
    rho_b = contact - xb
    wa = slot_omega(bdy, ia, omg, a, t)
    wb = slot_omega(bdy, ib, omg, b, t)
    g0 = (vel[a] + cross(wa, rho_a)) - (vel[b] + cross(wb, rho_b))
    K = contact_matrix(rho_a, mass[a], _inverse_inertia(bdy, ia, mass, rad, a, t),
                       rho_b, mass[b], _inverse_inertia(bdy, ib, mass, rad, b, t))
    rel = dv + cross(wa, oa[k]) - cross(wb, ob[l])
    return xa, xb, n, rho_a, rho_b, g0, K, reduced(ra[k], rb[l]), gap, rel, ra[k] + rb[l]


@njit(cache=True)
def body_contact(a, b, t, x0, vel, omg, rad, mass, lo, hi, periodic, bdy, ids):
    """Provider inputs of slots a, b (at least one a two-sphere body) touching at time t.

    Returns the normal approach speed [m/s], the touching spheres' R* [m],
    the contact's normal effective mass m_n = 1/(n.K.n) [kg] (given to the
    provider and recorded as m*) and the tangential relative speed of the
    touching spheres' centres [m/s].
    """
    xa, xb, n, rho_a, rho_b, g0, K, R_eff, gap, rel, sig = _body_geometry(
        a, b, t, x0, vel, omg, rad, mass, lo, hi, periodic, bdy, ids)
    vn = dot(n, g0)
    return vn, R_eff, 1.0 / dot(n, matvec3(K, n)), math.sqrt(max(0.0, dot(rel, rel) - vn * vn))


@njit(cache=True)
def resolve_body_pair(a, b, t, x0, vel, omg, rad, mass, alive, lo, hi, periodic, f, friction_load, e_m, J_c,
                      bdy, ids):
    """Apply the outcome (e_m [-], J_c [kg m/s]) to slots a, b (at least one a body) at time t.

    The rigid-body impulse of :func:`cohesive.hardsphere.rigid.collide_bodies_kernel`
    (friction f [-]; none for overlapping spheres, a merged sphere grown into
    a body); an agglomeration merges both into one sphere (:func:`merge_bodies`).

    Returns (dead slot or -1, kinetic-energy change of the collision [J] and of the merge [J]).
    """
    ia = ids[a]
    ib = ids[b]
    xa, xb, n, rho_a, rho_b, g0, K, R_eff, gap, rel, sig = _body_geometry(
        a, b, t, x0, vel, omg, rad, mass, lo, hi, periodic, bdy, ids)
    ke0 = body_kinetic_energy(bdy, ia, mass, rad, vel, omg, a, t) + body_kinetic_energy(bdy, ib, mass, rad, vel, omg, b, t)
    f_eff = f if gap >= -EPS_GAP * sig else 0.0
    J, m_n, regime = collide_bodies_kernel(n, g0, K, e_m, f_eff, J_c, friction_load)
    if regime == AGGLOMERATED:
        ke_rigid, ke_merged = merge_bodies(a, b, t, xa, xb, x0, vel, omg, rad, mass, alive, bdy, ids)
        return b, ke_rigid - ke0, ke_merged - ke_rigid
    _apply(bdy, ia, x0, vel, omg, mass, rad, a, xa, rho_a, J, t)
    _apply(bdy, ib, x0, vel, omg, mass, rad, b, xb, rho_b, -J, t)
    ke1 = body_kinetic_energy(bdy, ia, mass, rad, vel, omg, a, t) + body_kinetic_energy(bdy, ib, mass, rad, vel, omg, b, t)
    return -1, ke1 - ke0, 0.0


@njit(cache=True)
def process_body_wall(i, wall, t, x0, vel, omg, rad, mass, matf, mati, bdy, ids):
    """Standard hard-sphere wall collision of a two-sphere body at time t (in place): the
    rigid-body impulse with the wall's restitution and friction at its sphere nearest the wall.

    Returns as :func:`cohesive.scenes.engine.collisions.process_wall` (R* = that sphere's
    radius, m* = the contact's normal effective mass).
    """
    idb = ids[i]
    ax = int(wall[0])
    s = wall[2]
    n = np.zeros(3)
    n[ax] = -s  # from the body into the wall
    x = np.empty(3)
    for q in range(3):
        x[q] = x0[i, q] + vel[i, q] * t
    offs, radii, nm = members(bdy, idb, rad[i], t)
    _, k = wall_gap(s * (x[ax] - wall[1]), s, ax, offs, radii, nm)
    rho = offs[k] + radii[k] * n
    om = body_omega(bdy, idb, axis_at(bdy, idb, t))
    g0 = vel[i] + cross(om, rho)
    vn = dot(n, g0)
    K = contact_matrix(rho, mass[i], _inverse_inertia(bdy, idb, mass, rad, i, t), rho, np.inf, np.zeros((3, 3)))
    J, m_n, regime = collide_bodies_kernel(n, g0, K, matf[MF_EWALL], matf[MF_FWALL], 0.0, mati[MI_FLOAD])
    xf = np.zeros(N_RX)
    rel = vel[i] + cross(om, offs[k])
    xf[0] = math.sqrt(max(0.0, dot(rel, rel) - vn * vn))
    xf[1] = radii[k]
    xf[2] = m_n
    ke0 = body_kinetic_energy(bdy, idb, mass, rad, vel, omg, i, t)
    _apply(bdy, idb, x0, vel, omg, mass, rad, i, x, rho, J, t)
    xf[3] = body_kinetic_energy(bdy, idb, mass, rad, vel, omg, i, t) - ke0
    return vn, xf
