"""Contact times and event prediction of the scene engine.

A pair can touch within the step only if |x0_i - x0_j| <= r_i + r_j +
|v_i - v_j| dt, so :func:`predict` searches ceil(reach/w) cell layers with
reach = r_i + r_max + (|v_i| + v_max) dt (the cell index is a contraction of
the position, also for clamped open axes).  Contact time: the first root of
|dx0 + dv t| = r_i + r_j of an approaching pair; a pair that overlaps and
approaches (after a merge) collides now.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.scenes.engine.cells import axis_range, coord, min_image, wrap
from cohesive.scenes.engine.rigid import body_pair_time, body_wall_time


@njit(cache=True)
def contact_time(dx0, dx1, dx2, dv0, dv1, dv2, sig, tnow, dt):
    """Contact time in [tnow, dt] of a pair with separation dx0 + dv t, or inf.

    Parameters
    ----------
    dx0, dx1, dx2 : float
        Separation x0_a - x0_b at the start of the step [m] (minimum image).
    dv0, dv1, dv2 : float
        Relative velocity v_a - v_b [m/s].
    sig : float
        Contact distance r_a + r_b [m].
    tnow, dt : float
        Current time and end of the step, from the start of the step [s].

    Returns
    -------
    float
        First root t >= tnow of |dx + dv t| = sig at which the pair
        approaches; tnow if the pair overlaps and approaches now; inf if
        none in [tnow, dt].
    """
    bb = dx0 * dv0 + dx1 * dv1 + dx2 * dv2
    if bb >= 0.0:
        return np.inf  # closest approach at t <= 0: separating for t >= 0
    aa = dv0 * dv0 + dv1 * dv1 + dv2 * dv2
    cc = dx0 * dx0 + dx1 * dx1 + dx2 * dx2 - sig * sig
    disc = bb * bb - aa * cc
    if disc < 0.0:
        return np.inf
    q = -bb + math.sqrt(disc)
    t1 = cc / q  # first root (stable form)
    if t1 >= tnow:
        t = t1
    elif tnow < q / aa:  # overlapping at tnow (t1 < tnow < t2)
        t = tnow
    else:
        return np.inf
    if t > dt:
        return np.inf
    # approaching at t, evaluated exactly as the collision will evaluate it
    s = (dx0 + dv0 * t) * dv0 + (dx1 + dv1 * t) * dv1 + (dx2 + dv2 * t) * dv2
    if s >= 0.0:
        return np.inf
    return t


@njit(cache=True)
def pair_time(x0, vel, rad, i, j, tnow, dt, lo, hi, periodic):
    """Contact time of spheres i and j in [tnow, dt], or inf.

    Parameters
    ----------
    x0, vel : ndarray, shape (N, 3)
        Virtual start positions [m] and velocities [m/s].
    rad : ndarray, shape (N,)
        Radii [m].
    i, j : int
        The pair (any order: evaluated as (min, max), so the result is
        bitwise symmetric).
    tnow, dt : float
        Current time and end of the step, both from the start of the step [s].
    lo, hi : ndarray, shape (3,)
        Box bounds [m] (used along periodic axes).
    periodic : ndarray of int, shape (3,)

    Returns
    -------
    float
        :func:`contact_time` of the pair.
    """
    a = min(i, j)
    b = max(i, j)
    return contact_time(
        min_image(x0[a, 0] - x0[b, 0], hi[0] - lo[0], periodic[0]),
        min_image(x0[a, 1] - x0[b, 1], hi[1] - lo[1], periodic[1]),
        min_image(x0[a, 2] - x0[b, 2], hi[2] - lo[2], periodic[2]),
        vel[a, 0] - vel[b, 0], vel[a, 1] - vel[b, 1], vel[a, 2] - vel[b, 2],
        rad[a] + rad[b], tnow, dt,
    )


@njit(cache=True)
def wall_time(x0, vel, rad, i, wall, tnow, dt):
    """Contact time of sphere i with a wall in [tnow, dt], or inf.

    ``wall`` = (axis, coordinate [m], side): side +1 for a wall bounding the
    domain from below along the axis, -1 from above.
    """
    ax = int(wall[0])
    c = wall[1]
    s = wall[2]
    sv = s * vel[i, ax]
    if sv >= 0.0:
        return np.inf
    t = (rad[i] - s * (x0[i, ax] - c)) / sv
    if t < tnow:
        t = tnow
    if t > dt:
        return np.inf
    return t


# ---------------------------------------------------------------------------
# prediction
# ---------------------------------------------------------------------------
@njit(cache=True)
def predict(i, tnow, dt, x0, vel, rad, cnt, ids, lo, hi, periodic, walls,
            head, nxt, glo, gw, gn, rmax, vmax, ev_t, ev_p, ev_c, rigid, bdy):
    """Earliest event of slot i in [tnow, dt] (writes ev_t/ev_p/ev_c).

    With ``rigid`` set, a pair with a two-sphere body (``bdy``, by original
    id) (or a body with a wall) is timed by :func:`cohesive.scenes.engine.rigid.body_pair_time`
    (:func:`~cohesive.scenes.engine.rigid.body_wall_time`).

    Candidates: the particles in the cells within ceil(reach/w) layers of
    i's cell, reach = r_i + r_max + (|v_i| + v_max) dt, and the walls.
    A pair is evaluated in the order (lower, higher) original id ``ids``;
    ties go to the partner of lower id, particles before walls.
    """
    n = x0.shape[0]
    best_t = np.inf
    best_p = -1
    xi0 = x0[i, 0]
    xi1 = x0[i, 1]
    xi2 = x0[i, 2]
    vi0 = vel[i, 0]
    vi1 = vel[i, 1]
    vi2 = vel[i, 2]
    ri = rad[i]
    idi = ids[i]
    best_id = -1
    L0 = hi[0] - lo[0]
    L1 = hi[1] - lo[1]
    L2 = hi[2] - lo[2]
    p0 = periodic[0]
    p1 = periodic[1]
    p2 = periodic[2]
    n0 = gn[0]
    n1 = gn[1]
    n2 = gn[2]
    reach = ri + rmax + (math.sqrt(vi0 * vi0 + vi1 * vi1 + vi2 * vi2) + vmax) * dt
    c0 = coord(xi0, glo[0], gw[0], n0, p0)
    c1 = coord(xi1, glo[1], gw[1], n1, p1)
    c2 = coord(xi2, glo[2], gw[2], n2, p2)
    # layers: |cell(a) - cell(b)| <= ceil(|a - b|/w) for the floor (and clamped) index
    s0, e0, w0 = axis_range(c0, max(1, int(math.ceil(reach / gw[0]))), n0, p0)
    s1, e1, w1 = axis_range(c1, max(1, int(math.ceil(reach / gw[1]))), n1, p1)
    s2, e2, w2 = axis_range(c2, max(1, int(math.ceil(reach / gw[2]))), n2, p2)
    for a0 in range(s0, e0):
        b0 = wrap(a0, n0) if w0 else a0
        for a1 in range(s1, e1):
            b1 = wrap(a1, n1) if w1 else a1
            base = (b0 * n1 + b1) * n2
            for a2 in range(s2, e2):
                b2 = wrap(a2, n2) if w2 else a2
                j = head[base + b2]
                while j >= 0:
                    if j != i:
                        # evaluated as the ordered pair (min, max): bitwise symmetric
                        if rigid and (bdy[idi, 0] != 0.0 or bdy[ids[j], 0] != 0.0):
                            t = body_pair_time(x0, vel, rad, bdy, ids, i, j, tnow, dt, lo, hi, periodic)
                        elif idi < ids[j]:
                            t = contact_time(
                                min_image(xi0 - x0[j, 0], L0, p0), min_image(xi1 - x0[j, 1], L1, p1),
                                min_image(xi2 - x0[j, 2], L2, p2),
                                vi0 - vel[j, 0], vi1 - vel[j, 1], vi2 - vel[j, 2], ri + rad[j], tnow, dt)
                        else:
                            t = contact_time(
                                min_image(x0[j, 0] - xi0, L0, p0), min_image(x0[j, 1] - xi1, L1, p1),
                                min_image(x0[j, 2] - xi2, L2, p2),
                                vel[j, 0] - vi0, vel[j, 1] - vi1, vel[j, 2] - vi2, rad[j] + ri, tnow, dt)
                        if t < best_t or (t == best_t and t < np.inf and ids[j] < best_id):
                            best_t = t
                            best_p = j
                            best_id = ids[j]
                    j = nxt[j]
    body = rigid and bdy[idi, 0] != 0.0
    for w in range(walls.shape[0]):
        if body:
            t = body_wall_time(x0, vel, rad, bdy, ids, i, walls[w], tnow, dt)
        else:
            t = wall_time(x0, vel, rad, i, walls[w], tnow, dt)
        if t < best_t:
            best_t = t
            best_p = n + w
    ev_t[i] = best_t
    ev_p[i] = best_p
    if 0 <= best_p < n:
        ev_c[i] = cnt[best_p]
    else:
        ev_c[i] = 0


