"""The driver of the scene engine: :func:`advance` and its phases.

One step of dt, in phases (:func:`one_step`):

1. ``first_half`` (:mod:`.coupling`): drag / body-force half kick;
2. :func:`grid_phase`: speed and radius bounds, the step-size check along
   periodic axes, the cell grid on the start positions and the particles
   re-sorted along it (:mod:`.order`);
3. :func:`predict_all`: every live particle's earliest event
   (:mod:`.events`) and the event tree;
4. :func:`event_loop`: pop the earliest event, drop stale ones
   (re-predict the owner), resolve collisions (:func:`pair_event`,
   :func:`wall_event` via :mod:`.collisions`), re-bin and re-predict the
   particles whose trajectories changed;
5. :func:`free_flight`: move to the end of the step (or to the event at
   which the run stopped), wrap periodic axes;
6. ``second_half`` (:mod:`.coupling`): second half kick and the fluid step.

Phases 2, 3 and 5 run in parallel over fixed chunks of slots (numba's
thread count, ``scenes.threads``; one thread below :data:`PARALLEL_MIN`
particles); 4 is serial.  The result does not depend on the thread count,
bit for bit.
"""
from __future__ import annotations

import contextlib
import math

import numba
import numpy as np
from numba import njit, prange

from cohesive.scenes.engine.cells import Grid, Queue, cell_remove, rebin, tree_build, tree_update
from cohesive.scenes.engine.collisions import process_pair, process_wall, record
from cohesive.scenes.engine.coupling import first_half, second_half
from cohesive.scenes.engine.events import predict
from cohesive.scenes.engine.layout import (
    FL_H, FL_NU, FL_ON, MF_EWALL, MF_GX, MF_GY, MF_GZ, MI_MAXEV, MI_RIGID,
    STATUS_EVENT_CAP, STATUS_OK, STATUS_OUT_OF_RANGE, STATUS_PROVIDER_FAILED, STATUS_STEP_TOO_LARGE,
)
from cohesive.scenes.engine.rigid import is_pair_body, rebase_body
from cohesive.scenes.engine.order import (
    N_BOUNDS, N_CHUNKS, State, bounds, cell_keys, chunk, counting_sort, grid_shape, inverse, permute,
)
from cohesive.scenes.fluid import unit_forcing_response

#: Fewer particles run on one thread whatever numba's thread count
#: (:func:`engine_threads`, applied by ``ParticleSystem``): a step's
#: parallel regions would be too short to pay for waking the other threads
#: (and on an oversubscribed machine every region waits for a descheduled
#: thread: 2 threads were 15x slower than 1 at 8 192 particles under load 11).
PARALLEL_MIN = 16384


@contextlib.contextmanager
def engine_threads(n):
    """numba's thread count for an engine call on n slots: 1 below PARALLEL_MIN, else unchanged
    (restored on exit; not inside the kernel, where it would stop numba from caching it)."""
    k = numba.get_num_threads()
    if n < PARALLEL_MIN and k > 1:
        numba.set_num_threads(1)
    try:
        yield
    finally:
        numba.set_num_threads(k)


@njit(cache=True)
def speed(vel, i):
    """|v_i| [m/s]."""
    return math.sqrt(vel[i, 0] ** 2 + vel[i, 1] ** 2 + vel[i, 2] ** 2)


@njit(cache=True)
def grid_phase(a, b, lo, hi, periodic, dt, g, start, scratch):
    """Bounds of the step, the cell grid on the start positions, state a sorted along it into b.

    Returns
    -------
    s, spare : State
        The sorted state (b, or a if the grid was not built) and the other one.
    g : Grid
        The cell lists of s (``head`` possibly reallocated).
    start : ndarray
        Counting-sort scratch (possibly reallocated).
    vmax, rmax : float
        Largest speed [m/s] and radius [m] of the live particles.
    ok : bool
        False if 2 r_max + 2 v_max dt >= L/2 along a periodic axis (the
        minimum image at the start of the step must stay the colliding image
        for the whole step); nothing is sorted then.
    """
    dest, part, tmp, counts = scratch
    vmax, rmax, mn, mx, n_alive = bounds(a.pos, a.vel, a.rad, a.alive, part)
    hcell = 2.0 * rmax + 2.0 * vmax * dt
    for ax in range(3):
        if periodic[ax] and not hcell < 0.5 * (hi[ax] - lo[ax]):
            return a, b, g, start, vmax, rmax, False
    ncell = grid_shape(lo, hi, mn, mx, rmax, hcell, max(64, 8 * n_alive), g.glo, g.gw, g.gn)
    head = g.head
    if head.shape[0] < ncell:
        head = np.empty(ncell, dtype=np.int64)
        g = Grid(head, g.nxt, g.prv, g.cell_of, g.glo, g.gw, g.gn)
    if start.shape[0] < ncell + 2:
        start = np.empty(ncell + 2, dtype=np.int64)
    cell_keys(a.pos, a.alive, g.glo, g.gw, g.gn, periodic, ncell, a.key, counts)
    counting_sort(a.key, ncell, start, dest, g.head, b.key, tmp, counts)
    permute(dest, a, b, ncell, g.nxt, g.prv, g.cell_of)
    return b, a, g, start, vmax, rmax, True


@njit(cache=True)
def predict_all(dt, s, lo, hi, periodic, walls, g, q, rmax, vmax, rigid):
    """Earliest event in [0, dt] of every live particle, and the event tree."""
    predict_slots(dt, s.pos, s.vel, s.rad, s.alive, s.cnt, s.ids, lo, hi, periodic, walls,
                  g.head, g.nxt, g.glo, g.gw, g.gn, rmax, vmax, q.ev_t, q.ev_p, q.ev_c, rigid, s.bdy)
    tree_build(q.tree, q.tree.shape[0] // 2, s.pos.shape[0], q.ev_t, s.ids)


@njit(cache=True, parallel=True)
def predict_slots(dt, pos, vel, rad, alive, cnt, ids, lo, hi, periodic, walls, head, nxt, glo, gw, gn,
                  rmax, vmax, ev_t, ev_p, ev_c, rigid, bdy):
    """The predictions of :func:`predict_all`, in parallel over chunks of slots."""
    n = pos.shape[0]
    for c in prange(N_CHUNKS):
        s0, s1 = chunk(c, n)
        for i in range(s0, s1):
            if alive[i]:
                predict(i, 0.0, dt, pos, vel, rad, cnt, ids, lo, hi, periodic, walls,
                        head, nxt, glo, gw, gn, rmax, vmax, ev_t, ev_p, ev_c, rigid, bdy)
            else:
                ev_t[i] = np.inf


@njit(cache=True)
def repredict(i, t, dt, s, lo, hi, periodic, walls, g, q, rmax, vmax, rigid):
    """Predict slot i's next event from time t and update the tree."""
    predict(i, t, dt, s.pos, s.vel, s.rad, s.cnt, s.ids, lo, hi, periodic, walls,
            g.head, g.nxt, g.glo, g.gw, g.gn, rmax, vmax, q.ev_t, q.ev_p, q.ev_c, rigid, s.bdy)
    tree_update(q.tree, q.tree.shape[0] // 2, i, q.ev_t, s.ids)


@njit(cache=True)
def pair_event(i, p, t, tstep, dt, s, lo, hi, periodic, walls, matf, mati, ip, fp, g, q, rmax, vmax,
               rec_f, rec_i, n_rec):
    """Resolve the collision of slots i and p at time t, re-bin and re-predict both.

    Returns
    -------
    rec_f, rec_i, n_rec
        The record with the collision appended (original ids, lower first).
    vmax, rmax : float
        Updated bounds [m/s], [m].
    status : int
        STATUS_OK; STATUS_PROVIDER_FAILED if the provider failed,
        STATUS_OUT_OF_RANGE if it was out of range and the model refuses
        (in both cases nothing changed, nothing recorded).
    """
    a, b = (i, p) if s.ids[i] < s.ids[p] else (p, i)
    vn, e_m, J_c, inside, dead, xf = process_pair(a, b, t, s.pos, s.vel, s.omg, s.rad, s.mass, s.alive,
                                                  lo, hi, periodic, matf, mati, ip, fp, s.bdy, s.ids)
    rigid = mati[MI_RIGID] != 0
    if dead == -2:
        return rec_f, rec_i, n_rec, vmax, rmax, STATUS_PROVIDER_FAILED
    if dead == -3:
        return rec_f, rec_i, n_rec, vmax, rmax, STATUS_OUT_OF_RANGE
    rec_f, rec_i, n_rec = record(rec_f, rec_i, n_rec, tstep + t, vn, e_m, J_c, s.ids[a], s.ids[b],
                                 1 if dead >= 0 else 0, inside, xf)
    s.cnt[a] += 1
    s.cnt[b] += 1
    rebin(a, s.pos, g.glo, g.gw, g.gn, periodic, g.head, g.nxt, g.prv, g.cell_of)
    vmax = max(vmax, speed(s.vel, a))
    rmax = max(rmax, s.rad[a])
    if dead >= 0:
        cell_remove(b, g.head, g.nxt, g.prv, g.cell_of)
        q.ev_t[b] = np.inf
        q.ev_p[b] = -1
        tree_update(q.tree, q.tree.shape[0] // 2, b, q.ev_t, s.ids)
    else:
        rebin(b, s.pos, g.glo, g.gw, g.gn, periodic, g.head, g.nxt, g.prv, g.cell_of)
        vmax = max(vmax, speed(s.vel, b))
        repredict(b, t, dt, s, lo, hi, periodic, walls, g, q, rmax, vmax, rigid)
    repredict(a, t, dt, s, lo, hi, periodic, walls, g, q, rmax, vmax, rigid)
    return rec_f, rec_i, n_rec, vmax, rmax, STATUS_OK


@njit(cache=True)
def wall_event(i, w, t, tstep, dt, s, lo, hi, periodic, walls, matf, mati, g, q, rmax, vmax, rec_f, rec_i, n_rec):
    """Resolve slot i's collision with wall w at time t, re-bin and re-predict it.

    Returns (rec_f, rec_i, n_rec, vmax).
    """
    vn, xf = process_wall(i, walls[w], t, s.pos, s.vel, s.omg, s.rad, s.mass, matf, mati, s.bdy, s.ids)
    rec_f, rec_i, n_rec = record(rec_f, rec_i, n_rec, tstep + t, vn, matf[MF_EWALL], 0.0, s.ids[i], -1 - w, 0, 1, xf)
    s.cnt[i] += 1
    rebin(i, s.pos, g.glo, g.gw, g.gn, periodic, g.head, g.nxt, g.prv, g.cell_of)
    vmax = max(vmax, speed(s.vel, i))
    repredict(i, t, dt, s, lo, hi, periodic, walls, g, q, rmax, vmax, mati[MI_RIGID] != 0)
    return rec_f, rec_i, n_rec, vmax


@njit(cache=True)
def event_loop(tstep, dt, s, lo, hi, periodic, walls, matf, mati, ip, fp, g, q, rmax, vmax, rec_f, rec_i, n_rec):
    """All events of one step, in time order (ties: lower original id first).

    Returns
    -------
    rec_f, rec_i, n_rec
        The record.
    status : int
        STATUS_OK, STATUS_EVENT_CAP, STATUS_PROVIDER_FAILED or STATUS_OUT_OF_RANGE.
    n_step_events : int
        Events popped (collisions and stale re-predictions).
    t_flight : float
        End of the free flight of this step [s from its start]: dt, or the
        time of the event at which the run stopped.
    """
    n = s.pos.shape[0]
    max_ev = mati[MI_MAXEV]
    n_step_events = 0
    while True:
        i = q.tree[1]
        t = q.ev_t[i]
        if not t <= dt:
            break
        n_step_events += 1
        if n_step_events > max_ev:
            return rec_f, rec_i, n_rec, STATUS_EVENT_CAP, n_step_events, t
        p = q.ev_p[i]
        if p < n:
            if (not s.alive[p]) or s.cnt[p] != q.ev_c[i]:  # stale: the partner collided since
                repredict(i, t, dt, s, lo, hi, periodic, walls, g, q, rmax, vmax, mati[MI_RIGID] != 0)
                continue
            rec_f, rec_i, n_rec, vmax, rmax, st = pair_event(
                i, p, t, tstep, dt, s, lo, hi, periodic, walls, matf, mati, ip, fp, g, q, rmax, vmax,
                rec_f, rec_i, n_rec)
            if st != STATUS_OK:
                return rec_f, rec_i, n_rec, st, n_step_events, t
        else:
            rec_f, rec_i, n_rec, vmax = wall_event(
                i, p - n, t, tstep, dt, s, lo, hi, periodic, walls, matf, mati, g, q, rmax, vmax,
                rec_f, rec_i, n_rec)
    return rec_f, rec_i, n_rec, STATUS_OK, n_step_events, dt


@njit(cache=True, parallel=True)
def free_flight(t_flight, pos, vel, alive, lo, hi, periodic):
    """Move the live particles by t_flight [s] and wrap periodic axes."""
    n = pos.shape[0]
    for c in prange(N_CHUNKS):
        s0, s1 = chunk(c, n)
        for i in range(s0, s1):
            if alive[i]:
                for ax in range(3):
                    x = pos[i, ax] + vel[i, ax] * t_flight
                    if periodic[ax]:
                        L = hi[ax] - lo[ax]
                        x = x - L * math.floor((x - lo[ax]) / L)
                    pos[i, ax] = x


@njit(cache=True)
def rebase_bodies(s, t_flight):
    """Carry every two-sphere body's axis to the end of the free flight (serial; bodies are few)."""
    for i in range(s.pos.shape[0]):
        if s.alive[i] and is_pair_body(s.bdy, s.ids[i]):
            rebase_body(s.bdy, s.ids[i], s.omg, i, t_flight)


@njit(cache=True)
def load_state(pos, vel, omg, rad, mass, alive, cnt, bdy):
    """The working state (a copy in the caller's order, ids 0..N-1) and the spare one; both
    share the caller's body table ``bdy`` (rows by original id: never permuted, updated in place)."""
    n = pos.shape[0]
    a = State(pos.copy(), vel.copy(), omg.copy(), rad.copy(), mass.copy(), alive.copy(), cnt.copy(),
              np.arange(n), np.zeros(n, dtype=np.int64), bdy)
    b = State(np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3)), np.empty(n), np.empty(n),
              np.empty(n, dtype=np.bool_), np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64),
              np.empty(n, dtype=np.int64), bdy)
    return a, b


@njit(cache=True)
def store_state(s, pos, vel, omg, rad, mass, alive, cnt):
    """Write the working state back into the caller's arrays, in original-id order."""
    n = s.pos.shape[0]
    for k in range(n):
        j = s.ids[k]
        for ax in range(3):
            pos[j, ax] = s.pos[k, ax]
            vel[j, ax] = s.vel[k, ax]
            omg[j, ax] = s.omg[k, ax]
        rad[j] = s.rad[k]
        mass[j] = s.mass[k]
        alive[j] = s.alive[k]
        cnt[j] = s.cnt[k]


@njit(cache=True)
def workspace(n):
    """Cell grid, event queue and scratch of an N-slot engine (allocated once per call of :func:`advance`)."""
    M = 1
    while M < n:
        M *= 2
    g = Grid(np.full(1, -1, dtype=np.int64), np.full(n, -1, dtype=np.int64), np.full(n, -1, dtype=np.int64),
             np.full(n, -1, dtype=np.int64), np.zeros(3), np.ones(3), np.ones(3, dtype=np.int64))
    q = Queue(np.full(n, np.inf), np.full(n, -1, dtype=np.int64), np.zeros(n, dtype=np.int64),
              np.empty(2 * M, dtype=np.int64))
    scratch = (np.empty(n, dtype=np.int64), np.empty((N_CHUNKS, N_BOUNDS)), np.empty(n, dtype=np.int64),
               np.empty((N_CHUNKS + 1, N_CHUNKS), dtype=np.int64))  # dest, bounds, tmp, counts
    return g, q, np.zeros(2, dtype=np.int64), scratch


@njit(cache=True)
def forcing(matf, u, fluid, dt):
    """Body acceleration g [m/s^2], whether it is on, whether the fluid is on, the drag
    source [kg m/s per node] and the fluid's unit-forcing response."""
    g = np.empty(3)
    g[0] = matf[MF_GX]
    g[1] = matf[MF_GY]
    g[2] = matf[MF_GZ]
    has_g = g[0] != 0.0 or g[1] != 0.0 or g[2] != 0.0
    fluid_on = fluid[FL_ON] != 0.0
    e_resp = np.zeros(u.shape[0])
    if fluid_on:
        e_resp = unit_forcing_response(u.shape[0] - 1, fluid[FL_H], fluid[FL_NU], dt)
    return g, has_g, fluid_on, np.zeros(u.shape[0]), e_resp


@njit(cache=True)
def one_step(tstep, dt, a, b, lo, hi, periodic, walls, matf, mati, ip, fp, u, fluid, force, g, q, start, scratch,
             order, rec_f, rec_i, n_rec):
    """One step of dt [s] starting at tstep [s] (the phases of the module docstring).

    Returns the working and spare states, the grid and sort scratch (possibly
    reallocated), the record, the status and the events popped.
    """
    acc, has_g, fluid_on, src, e_resp = force
    first_half(dt, order, a.pos, a.vel, a.rad, a.mass, a.alive, a.bdy, u, fluid, acc, src, fluid_on, has_g)
    a, b, g, start, vmax, rmax, ok = grid_phase(a, b, lo, hi, periodic, dt, g, start, scratch)
    if not ok:
        return a, b, g, start, rec_f, rec_i, n_rec, STATUS_STEP_TOO_LARGE, 0
    if fluid_on:
        inverse(a.ids, order)
    rigid = mati[MI_RIGID] != 0
    predict_all(dt, a, lo, hi, periodic, walls, g, q, rmax, vmax, rigid)
    rec_f, rec_i, n_rec, status, n_step_events, t_flight = event_loop(
        tstep, dt, a, lo, hi, periodic, walls, matf, mati, ip, fp, g, q, rmax, vmax, rec_f, rec_i, n_rec)
    free_flight(t_flight, a.pos, a.vel, a.alive, lo, hi, periodic)
    if rigid:
        rebase_bodies(a, t_flight)
    if status == STATUS_OK:
        second_half(dt, order, a.pos, a.vel, a.rad, a.mass, a.alive, a.bdy, u, fluid, acc, src, e_resp, fluid_on, has_g)
    return a, b, g, start, rec_f, rec_i, n_rec, status, n_step_events


@njit(cache=True)
def advance(pos, vel, omg, rad, mass, alive, cnt, bdy, lo, hi, periodic, walls, matf, mati, ip, fp,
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
    bdy : ndarray, shape (N, N_BD)
        Body table by original id (columns ``BD_*`` of :mod:`.layout`; all
        zero: spheres only); updated when mati[MI_RIGID] forms two-sphere bodies.
    lo, hi : ndarray, shape (3,)
        Box bounds [m]; +-inf along open axes.
    periodic : ndarray of int64, shape (3,)
        1 for periodic axes (finite lo, hi).
    walls : ndarray, shape (nw, 3)
        Planes (axis, coordinate [m], side +1 below / -1 above the domain).
    matf, mati : ndarray
        Model vectors (see the ``MF_*`` / ``MI_*`` indices of :mod:`.layout`).
    ip, fp : ndarray
        Provider parameters of ``model.provider.kernel_arrays()`` (:func:`cohesive.providers.provider_outcome`).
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
        STATUS_PROVIDER_FAILED if the provider returned NaN;
        STATUS_OUT_OF_RANGE if a collision was outside the provider's fitted
        region and mati[MI_REFUSE] is set; in these cases
        the run stops at that event's time (positions advanced to it, the
        event not processed, the second drag half-kick not applied);
        STATUS_STEP_TOO_LARGE if 2 r_max + 2 v_max dt >= L/2 along a
        periodic axis (positions at the start of that step, after its
        first drag half-kick).
    n_events : int
        Events popped (valid collisions and stale re-predictions).
    """
    a, b = load_state(pos, vel, omg, rad, mass, alive, cnt, bdy)
    g, q, start, scratch = workspace(pos.shape[0])
    force = forcing(matf, u, fluid, dt)
    order = np.arange(pos.shape[0])
    status = STATUS_OK
    n_events = 0
    for step in range(nsteps):
        a, b, g, start, rec_f, rec_i, n_rec, status, n_step_events = one_step(
            t0 + step * dt, dt, a, b, lo, hi, periodic, walls, matf, mati, ip, fp, u, fluid, force, g, q, start,
            scratch, order, rec_f, rec_i, n_rec)
        n_events += n_step_events
        if status != STATUS_OK:
            break
    store_state(a, pos, vel, omg, rad, mass, alive, cnt)
    return rec_f, rec_i, n_rec, status, n_events
