"""Numba kernels of the hard-sphere scene engine (docs/scenes.md, section 1).

Time-stepped hard-sphere dynamics with an exact, time-ordered event queue
inside every step:

* positions move on straight lines within a step; each particle carries its
  *virtual start position* ``x0`` (its trajectory extrapolated back to the
  start of the step), so that x_i(t) = x0_i + v_i t for 0 <= t <= dt;
* an O(N) cell list is built on x0 at the start of the step; a particle
  whose trajectory changes is moved to the cell of its new x0.  A pair can
  touch within the step only if |x0_i - x0_j| <= r_i + r_j + |v_i - v_j| dt,
  so searching ceil(reach/w) cell layers with
  reach = r_i + r_max + (|v_i| + v_max) dt finds every partner (the cell
  index is a contraction of the position, also for clamped open axes);
* every particle holds its earliest event (a partner particle or a wall, a
  time in [t_now, dt], the partner's collision counter at prediction time);
  a tournament tree over the particles yields the next event in O(log N);
  an event whose partner has collided since is stale: the owner is
  re-predicted from the current time (Rapaport's scheme);
* contact time: the first root of |dx0 + dv t| = r_i + r_j of an approaching
  pair; a pair that overlaps and approaches (after a merge) collides now;
* collisions are processed by :mod:`cohesive.hardsphere` kernels with the
  (e_m, J_c) of :func:`cohesive.scenes.outcome.collision_outcome`;
  agglomerating pairs are merged into one sphere of the summed volume at the
  centre of mass (slot min(i, j) survives).

Fluid coupling (channel scene): Strang splitting, drag half-kick - ballistic
step with collisions - drag half-kick, then one implicit step of the 1-D
channel flow (:mod:`cohesive.scenes.fluid`).  The drag kick is the exact
exponential relaxation over the half step with the Schiller-Naumann drag
coefficient frozen at its start, stable for any step.

All kernels are in the plain numba subset (they run with NUMBA_DISABLE_JIT=1).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.hardsphere import AGGLOMERATED, collide_pair_kernel, collide_wall_kernel, kinetic_energy_kernel, merge_kernel
from cohesive.scenes.fluid import channel_step, unit_forcing_response
from cohesive.scenes.outcome import collision_outcome

# indices of the float material/model vector ``matf`` (MF_EMFIX: the constant
# e_m used instead of the provider's when mati[MI_EMFIX] != 0)
MF_ESTAR, MF_GAMMA, MF_A, MF_F, MF_EWALL, MF_FWALL, MF_GX, MF_GY, MF_GZ, MF_EMFIX = range(10)
N_MATF = 10
# indices of the integer model vector ``mati``; zero is the default model:
# MI_NOROT != 0 switches rotation off (no tangential impulse, agglomerates do
# not spin), MI_EMFIX != 0 replaces the provider's e_m by matf[MF_EMFIX]
MI_KIND, MI_FLOAD, MI_MAXEV, MI_NOROT, MI_EMFIX = range(5)
N_MATI = 5
# indices of the fluid parameter vector ``fluid``
FL_ON, FL_H, FL_NU, FL_RHO, FL_UBULK, FL_TWOWAY, FL_LX, FL_LZ = range(8)
N_FLUID = 8

# record columns: time [s], normal approach speed [m/s], e_m [-], J_c [kg m/s],
# tangential relative speed of the centres at contact [m/s], R* [m], m* [kg],
# kinetic-energy change of the collision [J] (to the rigid two-sphere body for
# an agglomeration) and of the merge that replaces that body by one sphere [J]
RF_T, RF_VN, RF_EM, RF_JC, RF_VT, RF_REFF, RF_MEFF, RF_DKE, RF_DKEM = range(9)
N_RF = 9
N_RX = 5  # the extras RF_VT ... RF_DKEM, in that order
RI_I, RI_J, RI_AGG = range(3)
N_RI = 3

STATUS_OK = 0
STATUS_EVENT_CAP = 1
STATUS_PROVIDER_FAILED = 2
STATUS_STEP_TOO_LARGE = 3


# ---------------------------------------------------------------------------
# contact times
# ---------------------------------------------------------------------------
@njit(cache=True)
def _min_image(d, L, periodic):
    """Minimum-image component of a separation d along a periodic axis."""
    if periodic:
        return d - L * math.floor(d / L + 0.5)
    return d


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
        _min_image(x0[a, 0] - x0[b, 0], hi[0] - lo[0], periodic[0]),
        _min_image(x0[a, 1] - x0[b, 1], hi[1] - lo[1], periodic[1]),
        _min_image(x0[a, 2] - x0[b, 2], hi[2] - lo[2], periodic[2]),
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
# collision processing (shared by the engine and the brute-force reference)
# ---------------------------------------------------------------------------
@njit(cache=True)
def _record(rec_f, rec_i, n_rec, t, vn, e_m, J_c, i, j, agg, xf):
    if n_rec == rec_f.shape[0]:
        cap = max(2 * rec_f.shape[0], 1024)
        nf = np.empty((cap, N_RF))
        ni = np.empty((cap, N_RI), dtype=np.int64)
        nf[:n_rec] = rec_f[:n_rec]
        ni[:n_rec] = rec_i[:n_rec]
        rec_f = nf
        rec_i = ni
    rec_f[n_rec, RF_T] = t
    rec_f[n_rec, RF_VN] = vn
    rec_f[n_rec, RF_EM] = e_m
    rec_f[n_rec, RF_JC] = J_c
    for k in range(N_RX):
        rec_f[n_rec, RF_VT + k] = xf[k]
    rec_i[n_rec, RI_I] = i
    rec_i[n_rec, RI_J] = j
    rec_i[n_rec, RI_AGG] = agg
    return rec_f, rec_i, n_rec + 1


@njit(cache=True)
def process_pair(i, j, t, x0, vel, omg, rad, mass, alive, lo, hi, periodic, matf, mati, ip, fp):
    """Collide spheres i and j at time t of the step (state updated in place).

    Returns
    -------
    vn, e_m, J_c : float
        Normal approach speed [m/s], restitution [-], cohesive impulse [kg m/s].
    dead : int
        Index of the slot removed by a merge, -1 for a rebound, -2 if the
        provider failed (NaN outcome; nothing changed).
    xf : ndarray, shape (N_RX,)
        Record extras: tangential speed [m/s], R* [m], m* [kg], kinetic-energy
        change of the collision and of the merge [J].
    """
    a = min(i, j)
    b = max(i, j)
    d = np.empty(3)
    dv = np.empty(3)
    for k in range(3):
        dv[k] = vel[a, k] - vel[b, k]
        d[k] = _min_image(x0[a, k] - x0[b, k], hi[k] - lo[k], periodic[k]) + dv[k] * t
    dist = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    vn = -(d[0] * dv[0] + d[1] * dv[1] + d[2] * dv[2]) / dist
    xa = np.empty(3)
    xb = np.empty(3)
    for k in range(3):
        xa[k] = x0[a, k] + vel[a, k] * t
        xb[k] = xa[k] - d[k]
    ra = rad[a]
    rb = rad[b]
    ma = mass[a]
    mb = mass[b]
    R_eff = ra * rb / (ra + rb)
    m_eff = ma * mb / (ma + mb)
    xf = np.zeros(N_RX)
    e_m, J_c, J_cc, J_cr = collision_outcome(
        mati[MI_KIND], ip, fp, R_eff, m_eff, matf[MF_ESTAR], matf[MF_GAMMA], matf[MF_A], vn
    )
    if e_m != e_m:
        return vn, e_m, J_c, -2, xf  # the provider failed: state untouched
    if mati[MI_EMFIX] != 0:
        e_m = matf[MF_EMFIX]
    norot = mati[MI_NOROT] != 0
    xf[0] = math.sqrt(max(0.0, dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2] - vn * vn))
    xf[1] = R_eff
    xf[2] = m_eff
    va = vel[a].copy()
    vb = vel[b].copy()
    wa = omg[a].copy()
    wb = omg[b].copy()
    ke0 = kinetic_energy_kernel(ma, ra, va, wa) + kinetic_energy_kernel(mb, rb, vb, wb)
    # a pair that overlaps (a merged sphere grown into a neighbour) gets no
    # tangential impulse: with lever arms r_a + r_b > |d| friction would not
    # conserve angular momentum
    f = matf[MF_F] if dist >= (ra + rb) * (1.0 - 1e-9) and not norot else 0.0
    va_n, wa_n, vb_n, wb_n, regime = collide_pair_kernel(
        xa, va, wa, ra, ma, xb, vb, wb, rb, mb, e_m, f, J_c, mati[MI_FLOAD]
    )
    if norot and regime != AGGLOMERATED:
        wa_n[:] = 0.0
        wb_n[:] = 0.0
    ke1 = kinetic_energy_kernel(ma, ra, va_n, wa_n) + kinetic_energy_kernel(mb, rb, vb_n, wb_n)
    xf[3] = ke1 - ke0
    if regime == AGGLOMERATED:
        xc, vc, wc, rc, mc = merge_kernel(xa, va, wa, ra, ma, xb, vb, wb, rb, mb)
        if norot:
            wc[:] = 0.0
        xf[4] = kinetic_energy_kernel(mc, rc, vc, wc) - ke1
        for k in range(3):
            vel[a, k] = vc[k]
            omg[a, k] = wc[k]
            x0[a, k] = xc[k] - vc[k] * t
            vel[b, k] = 0.0
            omg[b, k] = 0.0
        rad[a] = rc
        mass[a] = mc
        alive[b] = False
        return vn, e_m, J_c, b, xf
    for k in range(3):
        vel[a, k] = va_n[k]
        vel[b, k] = vb_n[k]
        omg[a, k] = wa_n[k]
        omg[b, k] = wb_n[k]
        x0[a, k] = xa[k] - va_n[k] * t
        x0[b, k] = xb[k] - vb_n[k] * t
    return vn, e_m, J_c, -1, xf


@njit(cache=True)
def process_wall(i, wall, t, x0, vel, omg, rad, mass, matf, mati):
    """Standard hard-sphere wall collision of sphere i at time t (in place).

    Returns the normal approach speed [m/s] and the record extras (as
    :func:`process_pair`, with R* = r, m* = m).
    """
    ax = int(wall[0])
    s = wall[2]
    n = np.zeros(3)
    n[ax] = -s  # from the particle into the wall
    xi = np.empty(3)
    for k in range(3):
        xi[k] = x0[i, k] + vel[i, k] * t
    v = vel[i].copy()
    w = omg[i].copy()
    vn = v[ax] * n[ax]
    norot = mati[MI_NOROT] != 0
    v_n, w_n, regime = collide_wall_kernel(
        v, w, rad[i], mass[i], n, matf[MF_EWALL], 0.0 if norot else matf[MF_FWALL], 0.0, 0.0, mati[MI_FLOAD]
    )
    if norot:
        w_n[:] = 0.0
    xf = np.zeros(N_RX)
    xf[0] = math.sqrt(max(0.0, v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - vn * vn))
    xf[1] = rad[i]
    xf[2] = mass[i]
    xf[3] = kinetic_energy_kernel(mass[i], rad[i], v_n, w_n) - kinetic_energy_kernel(mass[i], rad[i], v, w)
    for k in range(3):
        vel[i, k] = v_n[k]
        omg[i, k] = w_n[k]
        x0[i, k] = xi[k] - v_n[k] * t
    return vn, xf


# ---------------------------------------------------------------------------
# cell list
# ---------------------------------------------------------------------------
@njit(cache=True)
def _coord(x, glo, gw, gn, per):
    """Cell index along one axis: floor((x - glo)/gw), wrapped or clamped."""
    c = int(math.floor((x - glo) / gw))
    if per:
        c = c % gn
    elif c < 0:
        c = 0
    elif c >= gn:
        c = gn - 1
    return c


@njit(cache=True)
def _cell_coord(x, ax, glo, gw, gn, periodic):
    return _coord(x, glo[ax], gw[ax], gn[ax], periodic[ax])


@njit(cache=True)
def _cell_of(x0, i, glo, gw, gn, periodic):
    c0 = _cell_coord(x0[i, 0], 0, glo, gw, gn, periodic)
    c1 = _cell_coord(x0[i, 1], 1, glo, gw, gn, periodic)
    c2 = _cell_coord(x0[i, 2], 2, glo, gw, gn, periodic)
    return (c0 * gn[1] + c1) * gn[2] + c2


@njit(cache=True)
def _cell_insert(i, c, head, nxt, prv, cell_of):
    cell_of[i] = c
    prv[i] = -1
    nxt[i] = head[c]
    if head[c] >= 0:
        prv[head[c]] = i
    head[c] = i


@njit(cache=True)
def _cell_remove(i, head, nxt, prv, cell_of):
    c = cell_of[i]
    if prv[i] >= 0:
        nxt[prv[i]] = nxt[i]
    else:
        head[c] = nxt[i]
    if nxt[i] >= 0:
        prv[nxt[i]] = prv[i]
    nxt[i] = -1
    prv[i] = -1
    cell_of[i] = -1


@njit(cache=True)
def _wrap(a, n):
    """a mod n for -n <= a < 2n (a neighbour offset never exceeds one period)."""
    if a < 0:
        return a + n
    if a >= n:
        return a - n
    return a


@njit(cache=True)
def _axis_range(c, k, n, periodic):
    """(start, stop, wrap) of the cell indices within k layers of c."""
    if periodic:
        if 2 * k + 1 >= n:
            return 0, n, False
        return c - k, c + k + 1, True
    return max(0, c - k), min(n, c + k + 1), False


# ---------------------------------------------------------------------------
# event tree (tournament tree over particles, keyed by (event time, index))
# ---------------------------------------------------------------------------
@njit(cache=True)
def _better(a, b, ev_t):
    if a < 0:
        return False
    if b < 0:
        return True
    if ev_t[a] < ev_t[b]:
        return True
    if ev_t[a] == ev_t[b] and a < b:
        return True
    return False


@njit(cache=True)
def _tree_build(tree, M, n, ev_t):
    for k in range(M):
        tree[M + k] = k if k < n else -1
    for node in range(M - 1, 0, -1):
        l = tree[2 * node]
        r = tree[2 * node + 1]
        tree[node] = l if _better(l, r, ev_t) else r


@njit(cache=True)
def _tree_update(tree, M, i, ev_t):
    node = (M + i) // 2
    while node >= 1:
        l = tree[2 * node]
        r = tree[2 * node + 1]
        tree[node] = l if _better(l, r, ev_t) else r
        node //= 2


# ---------------------------------------------------------------------------
# prediction
# ---------------------------------------------------------------------------
@njit(cache=True)
def _predict(i, tnow, dt, x0, vel, rad, cnt, lo, hi, periodic, walls,
             head, nxt, glo, gw, gn, rmax, vmax, ev_t, ev_p, ev_c):
    """Earliest event of particle i in [tnow, dt] (writes ev_t/ev_p/ev_c).

    Candidates: the particles in the cells within ceil(reach/w) layers of
    i's cell, reach = r_i + r_max + (|v_i| + v_max) dt, and the walls.
    Ties go to the lower partner code (particles before walls).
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
    c0 = _coord(xi0, glo[0], gw[0], n0, p0)
    c1 = _coord(xi1, glo[1], gw[1], n1, p1)
    c2 = _coord(xi2, glo[2], gw[2], n2, p2)
    # layers: |cell(a) - cell(b)| <= ceil(|a - b|/w) for the floor (and clamped) index
    s0, e0, w0 = _axis_range(c0, max(1, int(math.ceil(reach / gw[0]))), n0, p0)
    s1, e1, w1 = _axis_range(c1, max(1, int(math.ceil(reach / gw[1]))), n1, p1)
    s2, e2, w2 = _axis_range(c2, max(1, int(math.ceil(reach / gw[2]))), n2, p2)
    for a0 in range(s0, e0):
        b0 = _wrap(a0, n0) if w0 else a0
        for a1 in range(s1, e1):
            b1 = _wrap(a1, n1) if w1 else a1
            base = (b0 * n1 + b1) * n2
            for a2 in range(s2, e2):
                b2 = _wrap(a2, n2) if w2 else a2
                j = head[base + b2]
                while j >= 0:
                    if j != i:
                        # evaluated as the ordered pair (min, max): bitwise symmetric
                        if i < j:
                            t = contact_time(
                                _min_image(xi0 - x0[j, 0], L0, p0), _min_image(xi1 - x0[j, 1], L1, p1),
                                _min_image(xi2 - x0[j, 2], L2, p2),
                                vi0 - vel[j, 0], vi1 - vel[j, 1], vi2 - vel[j, 2], ri + rad[j], tnow, dt)
                        else:
                            t = contact_time(
                                _min_image(x0[j, 0] - xi0, L0, p0), _min_image(x0[j, 1] - xi1, L1, p1),
                                _min_image(x0[j, 2] - xi2, L2, p2),
                                vel[j, 0] - vi0, vel[j, 1] - vi1, vel[j, 2] - vi2, rad[j] + ri, tnow, dt)
                        if t < best_t or (t == best_t and t < np.inf and j < best_p):
                            best_t = t
                            best_p = j
                    j = nxt[j]
    for w in range(walls.shape[0]):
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


@njit(cache=True)
def _speed(vel, i):
    return math.sqrt(vel[i, 0] ** 2 + vel[i, 1] ** 2 + vel[i, 2] ** 2)


# ---------------------------------------------------------------------------
# fluid coupling
# ---------------------------------------------------------------------------
@njit(cache=True)
def drag_kick(h, pos, vel, rad, mass, alive, u, fluid, g, src):
    """Exact exponential drag (+ body acceleration) update over h [s].

    dv/dt = (u_f - v)/tau + g with the Schiller-Naumann relaxation time
    tau = m/(3 pi mu d (1 + 0.15 Re^0.687)), Re = |u_f - v| d/nu, frozen at
    the start of the kick.  The fluid velocity is (u(y), 0, 0), u linear
    between the nodes y_k = k H/nf.  The x-momentum the drag gives the
    particles is subtracted from ``src`` [kg m/s per node] (two-way coupling).
    """
    H = fluid[FL_H]
    nu = fluid[FL_NU]
    mu = fluid[FL_RHO] * nu
    nf = u.shape[0] - 1
    dy = H / nf
    for i in range(pos.shape[0]):
        if not alive[i]:
            continue
        s = pos[i, 1] / dy
        k = int(math.floor(s))
        if k < 0:
            k = 0
        elif k > nf - 1:
            k = nf - 1
        wgt = s - k
        if wgt < 0.0:
            wgt = 0.0
        elif wgt > 1.0:
            wgt = 1.0
        uf = (1.0 - wgt) * u[k] + wgt * u[k + 1]
        d = 2.0 * rad[i]
        r0 = uf - vel[i, 0]
        r1 = -vel[i, 1]
        r2 = -vel[i, 2]
        Re = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2) * d / nu
        fc = 1.0 + 0.15 * Re ** 0.687
        tau = mass[i] / (3.0 * math.pi * mu * d * fc)
        decay = math.exp(-h / tau)
        px = 0.0
        for ax in range(3):
            ufa = uf if ax == 0 else 0.0
            target = ufa + g[ax] * tau
            vnew = target + (vel[i, ax] - target) * decay
            if ax == 0:
                px = mass[i] * (vnew - vel[i, 0] - g[0] * h)
            vel[i, ax] = vnew
        src[k] -= (1.0 - wgt) * px
        src[k + 1] -= wgt * px


# ---------------------------------------------------------------------------
# the engine
# ---------------------------------------------------------------------------
@njit(cache=True)
def advance(pos, vel, omg, rad, mass, alive, cnt, lo, hi, periodic, walls, matf, mati, ip, fp,
            u, fluid, t0, dt, nsteps, rec_f, rec_i, n_rec):
    """Advance the particles (and fluid) by ``nsteps`` steps of ``dt`` [s].

    Parameters
    ----------
    pos, vel, omg : ndarray, shape (N, 3)
        Positions [m], velocities [m/s], angular velocities [rad/s]; updated.
    rad, mass : ndarray, shape (N,)
        Radii [m] and masses [kg]; updated by merges.
    alive : ndarray of bool, shape (N,)
        False for slots removed by a merge.
    cnt : ndarray of int64, shape (N,)
        Collision counters (incremented at every velocity change).
    lo, hi : ndarray, shape (3,)
        Box bounds [m]; +-inf along open axes.
    periodic : ndarray of int64, shape (3,)
        1 for periodic axes (finite lo, hi).
    walls : ndarray, shape (nw, 3)
        Planes (axis, coordinate [m], side +1 below / -1 above the domain).
    matf, mati : ndarray
        Model vectors (see the ``MF_*`` / ``MI_*`` indices).
    ip, fp : ndarray
        Parameters of the collision outcome (``collision_outcome``).
    u : ndarray, shape (nf + 1,)
        Fluid velocity at the nodes [m/s] (updated when the fluid is on).
    fluid : ndarray, shape (N_FLUID,)
        Fluid parameters (see the ``FL_*`` indices); fluid[FL_ON] = 0: none.
    t0, dt : float
        Time at the start [s] and step [s].
    nsteps : int
    rec_f, rec_i : ndarray
        Collision record (grown as needed); n_rec: rows used.

    Returns
    -------
    rec_f, rec_i, n_rec
        The (possibly reallocated) record and its length.
    status : int
        STATUS_OK; STATUS_EVENT_CAP if a step exceeded the event cap;
        STATUS_PROVIDER_FAILED if the provider returned NaN; in both cases
        the run stops at that event's time (positions advanced to it, the
        event not processed, the second drag half-kick not applied);
        STATUS_STEP_TOO_LARGE if 2 r_max + 2 v_max dt >= L/2 along a
        periodic axis (positions at the start of that step, after its
        first drag half-kick).
    n_events : int
        Events popped (valid collisions and stale re-predictions).
    """
    n = pos.shape[0]
    M = 1
    while M < n:
        M *= 2
    tree = np.empty(2 * M, dtype=np.int64)
    ev_t = np.full(n, np.inf)
    ev_p = np.full(n, -1, dtype=np.int64)
    ev_c = np.zeros(n, dtype=np.int64)
    nxt = np.full(n, -1, dtype=np.int64)
    prv = np.full(n, -1, dtype=np.int64)
    cell_of = np.full(n, -1, dtype=np.int64)
    glo = np.zeros(3)
    gw = np.ones(3)
    gn = np.ones(3, dtype=np.int64)
    g = np.empty(3)
    g[0] = matf[MF_GX]
    g[1] = matf[MF_GY]
    g[2] = matf[MF_GZ]
    has_g = g[0] != 0.0 or g[1] != 0.0 or g[2] != 0.0
    fluid_on = fluid[FL_ON] != 0.0
    nf = u.shape[0] - 1
    src = np.zeros(u.shape[0])
    e_resp = np.zeros(u.shape[0])
    if fluid_on:
        e_resp = unit_forcing_response(nf, fluid[FL_H], fluid[FL_NU], dt)
    max_ev = mati[MI_MAXEV]
    status = STATUS_OK
    n_events = 0
    head = np.full(1, -1, dtype=np.int64)
    for step in range(nsteps):
        tstep = t0 + step * dt
        # --- first half of the fluid force / body acceleration
        if fluid_on:
            src[:] = 0.0
            drag_kick(0.5 * dt, pos, vel, rad, mass, alive, u, fluid, g, src)
        elif has_g:
            for i in range(n):
                if alive[i]:
                    for ax in range(3):
                        vel[i, ax] += 0.5 * dt * g[ax]
        # --- cell grid on the start positions (pos is x0 during the step)
        vmax = 0.0
        rmax = 0.0
        for i in range(n):
            if alive[i]:
                vmax = max(vmax, _speed(vel, i))
                rmax = max(rmax, rad[i])
        hcell = 2.0 * rmax + 2.0 * vmax * dt
        # periodic axes: the minimum image at the start of the step must stay
        # the colliding image for the whole step
        too_large = False
        for ax in range(3):
            if periodic[ax] and not hcell < 0.5 * (hi[ax] - lo[ax]):
                too_large = True
        if too_large:
            status = STATUS_STEP_TOO_LARGE
            break
        n_alive = 0
        for i in range(n):
            if alive[i]:
                n_alive += 1
        cap = max(64, 8 * n_alive)
        ext = np.zeros(3)
        for ax in range(3):
            if math.isinf(lo[ax]) or math.isinf(hi[ax]):
                mn = np.inf
                mx = -np.inf
                for i in range(n):
                    if alive[i]:
                        mn = min(mn, pos[i, ax])
                        mx = max(mx, pos[i, ax])
                glo[ax] = mn - rmax
                ext[ax] = mx - mn + 2.0 * rmax
            else:
                glo[ax] = lo[ax]
                ext[ax] = hi[ax] - lo[ax]
        while True:
            total = 1
            for ax in range(3):
                gn[ax] = max(1, int(ext[ax] / hcell))
                gw[ax] = ext[ax] / gn[ax]
                total *= gn[ax]
            if total <= cap:
                break
            hcell *= 1.25
        ncell = gn[0] * gn[1] * gn[2]
        if head.shape[0] < ncell:
            head = np.full(ncell, -1, dtype=np.int64)
        else:
            head[:ncell] = -1
        for i in range(n):
            if alive[i]:
                _cell_insert(i, _cell_of(pos, i, glo, gw, gn, periodic), head, nxt, prv, cell_of)
        # --- predict everybody, build the tree
        for i in range(n):
            if alive[i]:
                _predict(i, 0.0, dt, pos, vel, rad, cnt, lo, hi, periodic, walls,
                         head, nxt, glo, gw, gn, rmax, vmax, ev_t, ev_p, ev_c)
            else:
                ev_t[i] = np.inf
        _tree_build(tree, M, n, ev_t)
        # --- the event loop of this step
        n_step_events = 0
        t_flight = dt  # end of the free flight (earlier if the run stops in this step)
        while True:
            i = tree[1]
            t = ev_t[i]
            if not t <= dt:
                break
            n_events += 1
            n_step_events += 1
            if n_step_events > max_ev:
                status = STATUS_EVENT_CAP
                t_flight = t
                break
            p = ev_p[i]
            if p < n:
                if (not alive[p]) or cnt[p] != ev_c[i]:
                    _predict(i, t, dt, pos, vel, rad, cnt, lo, hi, periodic, walls,
                             head, nxt, glo, gw, gn, rmax, vmax, ev_t, ev_p, ev_c)
                    _tree_update(tree, M, i, ev_t)
                    continue
                vn, e_m, J_c, dead, xf = process_pair(i, p, t, pos, vel, omg, rad, mass, alive,
                                                      lo, hi, periodic, matf, mati, ip, fp)
                if dead == -2:
                    status = STATUS_PROVIDER_FAILED
                    t_flight = t
                    break
                a = min(i, p)
                b = max(i, p)
                rec_f, rec_i, n_rec = _record(rec_f, rec_i, n_rec, tstep + t, vn, e_m, J_c,
                                              a, b, 1 if dead >= 0 else 0, xf)
                cnt[a] += 1
                cnt[b] += 1
                _cell_remove(a, head, nxt, prv, cell_of)
                _cell_insert(a, _cell_of(pos, a, glo, gw, gn, periodic), head, nxt, prv, cell_of)
                vmax = max(vmax, _speed(vel, a))
                rmax = max(rmax, rad[a])
                if dead >= 0:
                    _cell_remove(b, head, nxt, prv, cell_of)
                    ev_t[b] = np.inf
                    ev_p[b] = -1
                    _tree_update(tree, M, b, ev_t)
                else:
                    _cell_remove(b, head, nxt, prv, cell_of)
                    _cell_insert(b, _cell_of(pos, b, glo, gw, gn, periodic), head, nxt, prv, cell_of)
                    vmax = max(vmax, _speed(vel, b))
                    _predict(b, t, dt, pos, vel, rad, cnt, lo, hi, periodic, walls,
                             head, nxt, glo, gw, gn, rmax, vmax, ev_t, ev_p, ev_c)
                    _tree_update(tree, M, b, ev_t)
                _predict(a, t, dt, pos, vel, rad, cnt, lo, hi, periodic, walls,
                         head, nxt, glo, gw, gn, rmax, vmax, ev_t, ev_p, ev_c)
                _tree_update(tree, M, a, ev_t)
            else:
                w = p - n
                vn, xf = process_wall(i, walls[w], t, pos, vel, omg, rad, mass, matf, mati)
                rec_f, rec_i, n_rec = _record(rec_f, rec_i, n_rec, tstep + t, vn, matf[MF_EWALL], 0.0,
                                              i, -1 - w, 0, xf)
                cnt[i] += 1
                _cell_remove(i, head, nxt, prv, cell_of)
                _cell_insert(i, _cell_of(pos, i, glo, gw, gn, periodic), head, nxt, prv, cell_of)
                vmax = max(vmax, _speed(vel, i))
                _predict(i, t, dt, pos, vel, rad, cnt, lo, hi, periodic, walls,
                         head, nxt, glo, gw, gn, rmax, vmax, ev_t, ev_p, ev_c)
                _tree_update(tree, M, i, ev_t)
        # --- free flight to the end of the step, periodic wrap, clear cells
        for i in range(n):
            if alive[i]:
                _cell_remove(i, head, nxt, prv, cell_of)
                for ax in range(3):
                    x = pos[i, ax] + vel[i, ax] * t_flight
                    if periodic[ax]:
                        L = hi[ax] - lo[ax]
                        x = x - L * math.floor((x - lo[ax]) / L)
                    pos[i, ax] = x
        if status != STATUS_OK:
            break
        # --- second half of the fluid force, then the fluid step
        if fluid_on:
            drag_kick(0.5 * dt, pos, vel, rad, mass, alive, u, fluid, g, src)
            if fluid[FL_TWOWAY] == 0.0:
                src[:] = 0.0
            channel_step(u, src, e_resp, fluid[FL_H], fluid[FL_NU], fluid[FL_RHO], fluid[FL_UBULK],
                         fluid[FL_LX], fluid[FL_LZ], dt)
        elif has_g:
            for i in range(n):
                if alive[i]:
                    for ax in range(3):
                        vel[i, ax] += 0.5 * dt * g[ax]
    return rec_f, rec_i, n_rec, status, n_events


# ---------------------------------------------------------------------------
# O(N^2) brute-force reference (no cells, no event queue)
# ---------------------------------------------------------------------------
@njit(cache=True)
def advance_reference(pos, vel, omg, rad, mass, alive, lo, hi, periodic, walls, matf, mati, ip, fp,
                      t0, dt, nsteps, rec_f, rec_i, n_rec):
    """Brute-force reference of :func:`advance` (no fluid, no body force).

    Within each step it repeatedly scans all pairs and walls for the earliest
    contact time >= the current time and processes it: O(N^2) per event,
    independent of the cell list, the event tree and the stale-event logic.
    """
    n = pos.shape[0]
    max_ev = mati[MI_MAXEV]
    status = STATUS_OK
    for step in range(nsteps):
        tstep = t0 + step * dt
        tnow = 0.0
        n_step_events = 0
        while True:
            best_t = np.inf
            best_a = -1
            best_b = -1
            for i in range(n):
                if not alive[i]:
                    continue
                for j in range(i + 1, n):
                    if not alive[j]:
                        continue
                    t = pair_time(pos, vel, rad, i, j, tnow, dt, lo, hi, periodic)
                    if t < best_t:
                        best_t = t
                        best_a = i
                        best_b = j
                for w in range(walls.shape[0]):
                    t = wall_time(pos, vel, rad, i, walls[w], tnow, dt)
                    if t < best_t:
                        best_t = t
                        best_a = i
                        best_b = n + w
            if not best_t <= dt:
                break
            n_step_events += 1
            if n_step_events > max_ev:
                status = STATUS_EVENT_CAP
                break
            tnow = best_t
            if best_b < n:
                vn, e_m, J_c, dead, xf = process_pair(best_a, best_b, tnow, pos, vel, omg, rad, mass, alive,
                                                      lo, hi, periodic, matf, mati, ip, fp)
                if dead == -2:
                    status = STATUS_PROVIDER_FAILED
                    break
                rec_f, rec_i, n_rec = _record(rec_f, rec_i, n_rec, tstep + tnow, vn, e_m, J_c,
                                              best_a, best_b, 1 if dead >= 0 else 0, xf)
            else:
                w = best_b - n
                vn, xf = process_wall(best_a, walls[w], tnow, pos, vel, omg, rad, mass, matf, mati)
                rec_f, rec_i, n_rec = _record(rec_f, rec_i, n_rec, tstep + tnow, vn, matf[MF_EWALL], 0.0,
                                              best_a, -1 - w, 0, xf)
        for i in range(n):
            if alive[i]:
                for ax in range(3):
                    x = pos[i, ax] + vel[i, ax] * dt
                    if periodic[ax]:
                        L = hi[ax] - lo[ax]
                        x = x - L * math.floor((x - lo[ax]) / L)
                    pos[i, ax] = x
        if status != STATUS_OK:
            break
    return rec_f, rec_i, n_rec, status
