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

Collisions of bodies: :mod:`.rigid_collisions`.  Walls: the same search
with the wall gap.  The drag of a body (channel) uses the orientation-averaged
Stokes resistance of a touching doublet (:func:`drag_diameter`).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.hardsphere.rigid import axial_inverse_inertia, matvec3, rotate_about
from cohesive.hardsphere.vectors import cross, dot, norm
from cohesive.scenes.engine.cells import min_image
from cohesive.scenes.engine.layout import (
    BD_AX, BD_D1, BD_D2, BD_IPAR, BD_IPERP, BD_KIND, BD_L, BD_R1, BD_R2, BODY_PAIR,
)

#: relative surface gap (of r_k + r_l) at which a contact is declared
EPS_GAP = 1e-10
#: conservative-advancement steps per prediction before giving up (no contact is predicted then: the
#: pair is predicted afresh at the next step, from its new positions; give-ups are not counted)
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
    return matvec3(axial_inverse_inertia(axis, bdy[idb, BD_IPERP], bdy[idb, BD_IPAR]), L)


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
def place_survivor(a, b, t, xc, vc, w, r, M, x0, vel, omg, rad, mass, alive):
    """Slot a becomes the agglomerate at centre xc [m] (at time t), velocity vc [m/s], angular
    velocity w [rad/s], radius r [m] and mass M [kg]; slot b is removed."""
    for q in range(3):
        vel[a, q] = vc[q]
        omg[a, q] = w[q]
        x0[a, q] = xc[q] - vc[q] * t
        vel[b, q] = 0.0
        omg[b, q] = 0.0
    rad[a] = r
    mass[a] = M
    alive[b] = False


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



#: Stokes resistance of two touching equal spheres, per sphere and in units of an
#: isolated sphere's 6 pi mu r: 0.645 moving along the line of centres, 0.716
#: across it (Stimson & Jeffery 1926; Happel & Brenner, Low Reynolds number
#: hydrodynamics, 1965); orientation-averaged as the mean mobility,
#: 3/(1/0.645 + 2/0.716) = 0.6907
DOUBLET_DRAG = 3.0 / (1.0 / 0.645 + 2.0 / 0.716)


@njit(cache=True)
def drag_diameter(bdy, idb, r_slot):
    """Diameter [m] of the sphere with the slot's Stokes drag: 2 r for a sphere, DOUBLET_DRAG (2 r1 + 2 r2)
    for a two-sphere body (the touching equal-sphere factor, also used for unequal spheres)."""
    if bdy[idb, BD_KIND] == BODY_PAIR:
        return DOUBLET_DRAG * 2.0 * (bdy[idb, BD_R1] + bdy[idb, BD_R2])
    return 2.0 * r_slot


@njit(cache=True)
def body_wall_time(x0, vel, rad, bdy, ids, i, wall, tnow, dt):
    """Contact time in [tnow, dt] of a two-sphere body with a wall (axis, coordinate [m], side), or inf.

    Conservative advancement inside the window in which the bounding sphere
    reaches the wall; the contact is returned only if its sphere approaches.
    """
    idb = ids[i]
    ax = int(wall[0])
    c = wall[1]
    s = wall[2]
    h0 = s * (x0[i, ax] - c)
    sv = s * vel[i, ax]
    R = rad[i]
    t = tnow
    t_out = dt
    if sv < 0.0:
        t = max(t, (R - h0) / sv)
    elif sv > 0.0:
        t_out = min(t_out, (R - h0) / sv)
    elif h0 > R:
        return np.inf
    if not t <= t_out:
        return np.inf
    w = abs(sv) + _arm_rate(bdy, idb)
    if w == 0.0:
        return np.inf
    for _ in range(MAX_ADVANCE):
        offs, radii, nm = members(bdy, idb, R, t)
        h = h0 + sv * t
        gap, k = wall_gap(h, s, ax, offs, radii, nm)
        eps = EPS_GAP * radii[k]
        if gap <= eps:
            om = body_omega(bdy, idb, axis_at(bdy, idb, t))
            if s * (vel[i, ax] + cross(om, offs[k])[ax]) < 0.0:
                return t
        t += max(abs(gap), eps) / w
        if t > t_out:
            return np.inf
    return np.inf


@njit(cache=True)
def wall_gap(h, s, ax, offs, radii, nm):
    """Smallest wall gap [m] of a slot's spheres (h: its centre of mass's distance from the wall) and which."""
    best = np.inf
    bk = 0
    for k in range(nm):
        gap = h + s * offs[k, ax] - radii[k]
        if gap < best:
            best = gap
            bk = k
    return best, bk
