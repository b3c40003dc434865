"""Rigid two-sphere bodies in the scene engine (``mati[MI_RIGID]``; docs/scenes.md, section 1).

A sticking pair of spheres becomes one slot that stands for a rigid
two-sphere body (the row ``bdy[ids[slot]]``, columns ``BD_*`` of
:mod:`.layout`): x0/vel hold its centre of mass, which moves on a straight
line, and its axis turns about the constant angular momentum at the rate
|L|/I_perp (:mod:`cohesive.hardsphere.rigid`), so the sphere centres move on
exact helices.  The slot's radius is the bounding radius max(d_k + r_k), so
the cell lists and the bounding-sphere contact window are those of a sphere.

Contact times of a body pair: inside the window in which the bounding
spheres overlap (the roots of a quadratic), by conservative advancement
over the member pairs: the surface gap g of every member pair changes at a
rate of at most w = |dV| + Omega_a d_a + Omega_b d_b, so stepping by g_min/w
never passes a contact; the contact is declared at g <= EPS_GAP (sigma) if
the pair approaches there.  Walls: the same with the wall gap.

An agglomeration involving a two-sphere body is merged into one sphere of
the summed volume (as in the default model): bodies of three or more
spheres are not modelled (their free rotation is not a fixed-axis one).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.hardsphere.contact import AGGLOMERATED
from cohesive.hardsphere.rigid import (
    axial_inverse_inertia, cluster_inertia, collide_bodies_kernel, contact_matrix, rigid_kinetic_energy,
    rotate_about, sphere_inverse_inertia,
)
from cohesive.hardsphere.vectors import cross, dot, norm
from cohesive.scenes.engine.cells import min_image
from cohesive.providers.kernel import provider_in_range, provider_outcome
from cohesive.scenes.engine.layout import (
    MF_A, MF_EMFIX, MF_ESTAR, MF_F, MF_GAMMA, MI_EMFIX, MI_FLOAD, MI_KIND, MI_REFUSE, N_RX,
    BD_AX, BD_D1, BD_D2, BD_IPAR, BD_IPERP, BD_KIND, BD_L, BD_M1, BD_M2, BD_R1, BD_R2, BODY_PAIR, BODY_SPHERE,
)

#: relative surface gap (of r_k + r_l) at which a contact is declared
EPS_GAP = 1e-10
#: conservative-advancement steps per prediction before giving up (the contact is then taken at once)
MAX_ADVANCE = 1_000_000


@njit(cache=True)
def is_pair_body(bdy, idb):
    """True if original id idb stands for a rigid two-sphere body."""
    return bdy[idb, BD_KIND] == BODY_PAIR


@njit(cache=True)
def spin(bdy, idb):
    """(unit L, turning rate |L|/I_perp [rad/s], largest centre distance from the COM [m]) of a body."""
    L = bdy[idb, BD_L:BD_L + 3].copy()
    ln = norm(L)
    if ln == 0.0:
        return L, 0.0, max(bdy[idb, BD_D1], bdy[idb, BD_D2])
    return L / ln, ln / bdy[idb, BD_IPERP], max(bdy[idb, BD_D1], bdy[idb, BD_D2])


@njit(cache=True)
def axis_at(bdy, idb, t):
    """The body's axis (sphere 1 -> sphere 2) at time t of the step [s]."""
    k, rate, _ = spin(bdy, idb)
    a0 = bdy[idb, BD_AX:BD_AX + 3].copy()
    if rate == 0.0:
        return a0
    return rotate_about(a0, k, rate * t)


@njit(cache=True)
def body_omega(bdy, idb, axis):
    """Angular velocity w = I^-1 L [rad/s] of a two-sphere body with the given axis."""
    L = bdy[idb, BD_L:BD_L + 3]
    return axial_inverse_inertia(axis, bdy[idb, BD_IPERP], bdy[idb, BD_IPAR]) @ L


@njit(cache=True)
def members(bdy, idb, r_slot, t):
    """Centre offsets from the COM (2, 3) [m], radii (2,) [m] and count of a slot's spheres at time t."""
    offs = np.zeros((2, 3))
    radii = np.empty(2)
    if not is_pair_body(bdy, idb):
        radii[0] = r_slot
        return offs, radii, 1
    a = axis_at(bdy, idb, t)
    for q in range(3):
        offs[0, q] = -bdy[idb, BD_D1] * a[q]
        offs[1, q] = bdy[idb, BD_D2] * a[q]
    radii[0] = bdy[idb, BD_R1]
    radii[1] = bdy[idb, BD_R2]
    return offs, radii, 2


@njit(cache=True)
def closest_members(D, oa, ra, na, ob, rb, nb):
    """Smallest surface gap [m] between the spheres of a (COM at D from b's) and of b, and the pair (k, l)."""
    best = np.inf
    bk = 0
    bl = 0
    for k in range(na):
        for l in range(nb):
            s0 = D[0] + oa[k, 0] - ob[l, 0]
            s1 = D[1] + oa[k, 1] - ob[l, 1]
            s2 = D[2] + oa[k, 2] - ob[l, 2]
            gap = math.sqrt(s0 * s0 + s1 * s1 + s2 * s2) - (ra[k] + rb[l])
            if gap < best:
                best = gap
                bk = k
                bl = l
    return best, bk, bl


@njit(cache=True)
def member_velocity(vel, slot, omg_body, off):
    """Centre velocity V + w x off [m/s] of a body's sphere."""
    return vel[slot] + cross(omg_body, off)


@njit(cache=True)
def slot_omega(bdy, idb, omg, slot, t):
    """The slot's angular velocity [rad/s] at time t (a body's from L, a sphere's stored one)."""
    if is_pair_body(bdy, idb):
        return body_omega(bdy, idb, axis_at(bdy, idb, t))
    return omg[slot].copy()


@njit(cache=True)
def separation(x0, vel, a, b, t, lo, hi, periodic):
    """COM separation x_a - x_b at time t (minimum image at the start of the step) and dv = v_a - v_b."""
    D = np.empty(3)
    dv = np.empty(3)
    for q in range(3):
        dv[q] = vel[a, q] - vel[b, q]
        D[q] = min_image(x0[a, q] - x0[b, q], hi[q] - lo[q], periodic[q]) + dv[q] * t
    return D, dv


@njit(cache=True)
def window(D0, dv, sig, tnow, dt):
    """[t_in, t_out] within [tnow, dt] in which |D0 + dv t| <= sig (t_in > t_out: empty)."""
    aa = dot(dv, dv)
    bb = dot(D0, dv)
    cc = dot(D0, D0) - sig * sig
    if aa == 0.0:
        return (tnow, dt) if cc <= 0.0 else (np.inf, -np.inf)
    disc = bb * bb - aa * cc
    if disc < 0.0:
        return np.inf, -np.inf
    sq = math.sqrt(disc)
    return max(tnow, (-bb - sq) / aa), min(dt, (-bb + sq) / aa)


@njit(cache=True)
def _arm_rate(bdy, idb):
    """Turning rate [rad/s] times the largest centre distance [m]: the body's extra surface speed bound."""
    if not is_pair_body(bdy, idb):
        return 0.0
    _, rate, arm = spin(bdy, idb)
    return rate * arm


@njit(cache=True)
def body_pair_time(x0, vel, rad, bdy, ids, i, j, tnow, dt, lo, hi, periodic):
    """Contact time in [tnow, dt] of slots i and j, at least one a two-sphere body, or inf.

    Evaluated as the pair (lower, higher original id), so the result is
    bitwise symmetric.  Conservative advancement inside the bounding-sphere
    window (module docstring); a contact is returned only if its spheres
    approach there.
    """
    a, b = (i, j) if ids[i] < ids[j] else (j, i)
    ia = ids[a]
    ib = ids[b]
    D0, dv = separation(x0, vel, a, b, 0.0, lo, hi, periodic)
    t, t_out = window(D0, dv, rad[a] + rad[b], tnow, dt)
    if not t <= t_out:
        return np.inf
    w = norm(dv) + _arm_rate(bdy, ia) + _arm_rate(bdy, ib)
    if w == 0.0:
        return np.inf  # rigidly at rest relative to each other: no new contact
    D = np.empty(3)
    for _ in range(MAX_ADVANCE):
        for q in range(3):
            D[q] = D0[q] + dv[q] * t
        oa, ra, na = members(bdy, ia, rad[a], t)
        ob, rb, nb = members(bdy, ib, rad[b], t)
        gap, k, l = closest_members(D, oa, ra, na, ob, rb, nb)
        eps = EPS_GAP * (ra[k] + rb[l])
        if gap <= eps:
            wa = body_omega(bdy, ia, axis_at(bdy, ia, t)) if na == 2 else np.zeros(3)
            wb = body_omega(bdy, ib, axis_at(bdy, ib, t)) if nb == 2 else np.zeros(3)
            rel = dv + cross(wa, oa[k]) - cross(wb, ob[l])
            s = D + oa[k] - ob[l]
            if dot(s, rel) < 0.0:
                return t
        # an overlap (a merged sphere grown into a body) that does not approach is
        # stepped over like a gap of its depth
        t += max(abs(gap), eps) / w
        if t > t_out:
            return np.inf
    return np.inf  # given up; the pair is predicted afresh at the next step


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
def set_angular_momentum(bdy, idb, L, t):
    """Give a body a new angular momentum at time t; its axis stays where it is at t."""
    a_t = axis_at(bdy, idb, t)
    for q in range(3):
        bdy[idb, BD_L + q] = L[q]
    k, rate, _ = spin(bdy, idb)
    a0 = rotate_about(a_t, k, -rate * t) if rate != 0.0 else a_t
    for q in range(3):
        bdy[idb, BD_AX + q] = a0[q]
    return body_omega(bdy, idb, a_t)


@njit(cache=True)
def rebase_body(bdy, idb, omg, slot, t):
    """Carry a body's axis to time t (the start of the next step) and store its w there in omg."""
    a_t = axis_at(bdy, idb, t)
    for q in range(3):
        bdy[idb, BD_AX + q] = a_t[q]
    w = body_omega(bdy, idb, a_t)
    for q in range(3):
        omg[slot, q] = w[q]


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
    for q in range(3):
        vel[a, q] = vc[q]
        omg[a, q] = w[q]
        x0[a, q] = xc[q] - vc[q] * t
        vel[b, q] = 0.0
        omg[b, q] = 0.0
    rad[a] = max(row[BD_D1] + row[BD_R1], row[BD_D2] + row[BD_R2])
    mass[a] = M
    alive[b] = False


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
    r = np.sum(rs ** 3) ** (1.0 / 3.0)
    w = L / (0.4 * M * r * r)
    for q in range(3):
        vel[a, q] = vc[q]
        omg[a, q] = w[q]
        x0[a, q] = xc[q] - vc[q] * t
        vel[b, q] = 0.0
        omg[b, q] = 0.0
    rad[a] = r
    mass[a] = M
    bdy[ia, BD_KIND] = BODY_SPHERE
    bdy[ib, BD_KIND] = BODY_SPHERE
    alive[b] = False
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
def process_body_pair(a, b, t, x0, vel, omg, rad, mass, alive, lo, hi, periodic, matf, mati, ip, fp, bdy, ids):
    """Collide slots a and b, at least one a two-sphere body, at time t (in place).

    The contact is that of their closest spheres; the provider sees those
    spheres' R* and the contact's normal effective mass m_n = 1/(n.K.n)
    (:mod:`cohesive.hardsphere.rigid`), which is also recorded as m*.
    Returns as :func:`cohesive.scenes.engine.collisions.process_pair`; an
    agglomeration merges both into one sphere (:func:`merge_bodies`).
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
    vn = dot(n, g0)
    K = contact_matrix(rho_a, mass[a], _inverse_inertia(bdy, ia, mass, rad, a, t),
                       rho_b, mass[b], _inverse_inertia(bdy, ib, mass, rad, b, t))
    m_n = 1.0 / dot(n, K @ n)
    R_eff = ra[k] * rb[l] / (ra[k] + rb[l])
    xf = np.zeros(N_RX)
    E = matf[MF_ESTAR]
    gamma = matf[MF_GAMMA]
    A = matf[MF_A]
    inside = 1 if provider_in_range(mati[MI_KIND], ip, fp, R_eff, m_n, E, gamma, A, vn) else 0
    if inside == 0 and mati[MI_REFUSE] != 0:
        return vn, math.nan, math.nan, inside, -3, xf
    e_m, J_c, J_cc, J_cr = provider_outcome(mati[MI_KIND], ip, fp, R_eff, m_n, E, gamma, A, vn)
    if e_m != e_m:
        return vn, e_m, J_c, inside, -2, xf
    if mati[MI_EMFIX] != 0:
        e_m = matf[MF_EMFIX]
    rel = dv + cross(wa, oa[k]) - cross(wb, ob[l])  # centre velocities of the touching spheres
    xf[0] = math.sqrt(max(0.0, dot(rel, rel) - vn * vn))
    xf[1] = R_eff
    xf[2] = m_n
    ke0 = body_kinetic_energy(bdy, ia, mass, rad, vel, omg, a, t) + body_kinetic_energy(bdy, ib, mass, rad, vel, omg, b, t)
    # overlapping spheres (a merged sphere grown into a neighbour) get no tangential impulse
    f = matf[MF_F] if gap >= -EPS_GAP * (ra[k] + rb[l]) else 0.0
    J, m_n, regime = collide_bodies_kernel(n, g0, K, e_m, f, J_c, mati[MI_FLOAD])
    if regime == AGGLOMERATED:
        ke_rigid, ke_merged = merge_bodies(a, b, t, xa, xb, x0, vel, omg, rad, mass, alive, bdy, ids)
        xf[3] = ke_rigid - ke0
        xf[4] = ke_merged - ke_rigid
        return vn, e_m, J_c, inside, b, xf
    _apply(bdy, ia, x0, vel, omg, mass, rad, a, xa, rho_a, J, t)
    _apply(bdy, ib, x0, vel, omg, mass, rad, b, xb, rho_b, -J, t)
    xf[3] = (body_kinetic_energy(bdy, ia, mass, rad, vel, omg, a, t)
             + body_kinetic_energy(bdy, ib, mass, rad, vel, omg, b, t) - ke0)
    return vn, e_m, J_c, inside, -1, xf
