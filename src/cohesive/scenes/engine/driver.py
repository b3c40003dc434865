"""The driver of the scene engine: :func:`advance` and its phases.

One step of dt, in phases:

1. ``first_half`` (:mod:`.coupling`): drag / body-force half kick;
2. :func:`grid_phase`: speed and radius bounds, the step-size check along
   periodic axes, the cell grid on the start positions (:mod:`.cells`);
3. :func:`predict_all`: every live particle's earliest event
   (:mod:`.events`) and the event tree;
4. :func:`event_loop`: pop the earliest event, drop stale ones
   (re-predict the owner), resolve collisions (:func:`pair_event`,
   :func:`wall_event` via :mod:`.collisions`), re-bin and re-predict the
   particles whose trajectories changed;
5. :func:`free_flight`: move to the end of the step (or to the event at
   which the run stopped), wrap periodic axes, empty the cells;
6. ``second_half`` (:mod:`.coupling`): second half kick and the fluid step.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.scenes.engine.cells import build_grid, cell_remove, rebin, tree_build, tree_update
from cohesive.scenes.engine.collisions import process_pair, process_wall, record
from cohesive.scenes.engine.coupling import first_half, second_half
from cohesive.scenes.engine.events import predict
from cohesive.scenes.engine.layout import (
    FL_H, FL_NU, FL_ON, MF_EWALL, MF_GX, MF_GY, MF_GZ, MI_MAXEV,
    STATUS_EVENT_CAP, STATUS_OK, STATUS_OUT_OF_RANGE, STATUS_PROVIDER_FAILED, STATUS_STEP_TOO_LARGE,
)
from cohesive.scenes.fluid import unit_forcing_response


@njit(cache=True)
def speed(vel, i):
    """|v_i| [m/s]."""
    return math.sqrt(vel[i, 0] ** 2 + vel[i, 1] ** 2 + vel[i, 2] ** 2)


@njit(cache=True)
def grid_phase(pos, vel, rad, alive, lo, hi, periodic, dt, glo, gw, gn, head, nxt, prv, cell_of):
    """Bounds of the step and the cell grid on the start positions.

    Returns
    -------
    head : ndarray
        Cell heads (possibly reallocated).
    vmax, rmax : float
        Largest speed [m/s] and radius [m] of the live particles.
    ok : bool
        False if 2 r_max + 2 v_max dt >= L/2 along a periodic axis (the
        minimum image at the start of the step must stay the colliding image
        for the whole step); the grid is then not built.
    """
    n = pos.shape[0]
    vmax = 0.0
    rmax = 0.0
    for i in range(n):
        if alive[i]:
            vmax = max(vmax, speed(vel, i))
            rmax = max(rmax, rad[i])
    hcell = 2.0 * rmax + 2.0 * vmax * dt
    for ax in range(3):
        if periodic[ax] and not hcell < 0.5 * (hi[ax] - lo[ax]):
            return head, vmax, rmax, False
    n_alive = 0
    for i in range(n):
        if alive[i]:
            n_alive += 1
    cap = max(64, 8 * n_alive)
    head = build_grid(pos, alive, lo, hi, periodic, rmax, hcell, cap, glo, gw, gn, head, nxt, prv, cell_of)
    return head, vmax, rmax, True


@njit(cache=True)
def predict_all(dt, pos, vel, rad, alive, cnt, lo, hi, periodic, walls, head, nxt, glo, gw, gn,
                rmax, vmax, ev_t, ev_p, ev_c, tree, M):
    """Earliest event in [0, dt] of every live particle, and the event tree."""
    n = pos.shape[0]
    for i in range(n):
        if alive[i]:
            predict(i, 0.0, dt, pos, vel, rad, cnt, lo, hi, periodic, walls,
                    head, nxt, glo, gw, gn, rmax, vmax, ev_t, ev_p, ev_c)
        else:
            ev_t[i] = np.inf
    tree_build(tree, M, n, ev_t)


@njit(cache=True)
def repredict(i, t, dt, pos, vel, rad, cnt, lo, hi, periodic, walls, head, nxt, glo, gw, gn,
              rmax, vmax, ev_t, ev_p, ev_c, tree, M):
    """Predict particle i's next event from time t and update the tree."""
    predict(i, t, dt, pos, vel, rad, cnt, lo, hi, periodic, walls,
            head, nxt, glo, gw, gn, rmax, vmax, ev_t, ev_p, ev_c)
    tree_update(tree, M, i, ev_t)


@njit(cache=True)
def pair_event(i, p, t, tstep, dt, pos, vel, omg, rad, mass, alive, cnt, lo, hi, periodic, walls,
               matf, mati, ip, fp, head, nxt, prv, cell_of, glo, gw, gn, rmax, vmax,
               ev_t, ev_p, ev_c, tree, M, rec_f, rec_i, n_rec):
    """Resolve the collision of i and p at time t, re-bin and re-predict both.

    Returns
    -------
    rec_f, rec_i, n_rec
        The record with the collision appended.
    vmax, rmax : float
        Updated bounds [m/s], [m].
    status : int
        STATUS_OK; STATUS_PROVIDER_FAILED if the provider failed,
        STATUS_OUT_OF_RANGE if it was out of range and the model refuses
        (in both cases nothing changed, nothing recorded).
    """
    vn, e_m, J_c, inside, dead, xf = process_pair(i, p, t, pos, vel, omg, rad, mass, alive,
                                                  lo, hi, periodic, matf, mati, ip, fp)
    if dead == -2:
        return rec_f, rec_i, n_rec, vmax, rmax, STATUS_PROVIDER_FAILED
    if dead == -3:
        return rec_f, rec_i, n_rec, vmax, rmax, STATUS_OUT_OF_RANGE
    a = min(i, p)
    b = max(i, p)
    rec_f, rec_i, n_rec = record(rec_f, rec_i, n_rec, tstep + t, vn, e_m, J_c, a, b, 1 if dead >= 0 else 0,
                                 inside, xf)
    cnt[a] += 1
    cnt[b] += 1
    rebin(a, pos, glo, gw, gn, periodic, head, nxt, prv, cell_of)
    vmax = max(vmax, speed(vel, a))
    rmax = max(rmax, rad[a])
    if dead >= 0:
        cell_remove(b, head, nxt, prv, cell_of)
        ev_t[b] = np.inf
        ev_p[b] = -1
        tree_update(tree, M, b, ev_t)
    else:
        rebin(b, pos, glo, gw, gn, periodic, head, nxt, prv, cell_of)
        vmax = max(vmax, speed(vel, b))
        repredict(b, t, dt, pos, vel, rad, cnt, lo, hi, periodic, walls, head, nxt, glo, gw, gn,
                  rmax, vmax, ev_t, ev_p, ev_c, tree, M)
    repredict(a, t, dt, pos, vel, rad, cnt, lo, hi, periodic, walls, head, nxt, glo, gw, gn,
              rmax, vmax, ev_t, ev_p, ev_c, tree, M)
    return rec_f, rec_i, n_rec, vmax, rmax, STATUS_OK


@njit(cache=True)
def wall_event(i, w, t, tstep, dt, pos, vel, omg, rad, mass, cnt, lo, hi, periodic, walls,
               matf, mati, head, nxt, prv, cell_of, glo, gw, gn, rmax, vmax,
               ev_t, ev_p, ev_c, tree, M, rec_f, rec_i, n_rec):
    """Resolve particle i's collision with wall w at time t, re-bin and re-predict it.

    Returns (rec_f, rec_i, n_rec, vmax).
    """
    n = pos.shape[0]
    vn, xf = process_wall(i, walls[w], t, pos, vel, omg, rad, mass, matf, mati)
    rec_f, rec_i, n_rec = record(rec_f, rec_i, n_rec, tstep + t, vn, matf[MF_EWALL], 0.0, i, -1 - w, 0, 1, xf)
    cnt[i] += 1
    rebin(i, pos, glo, gw, gn, periodic, head, nxt, prv, cell_of)
    vmax = max(vmax, speed(vel, i))
    repredict(i, t, dt, pos, vel, rad, cnt, lo, hi, periodic, walls, head, nxt, glo, gw, gn,
              rmax, vmax, ev_t, ev_p, ev_c, tree, M)
    return rec_f, rec_i, n_rec, vmax


@njit(cache=True)
def event_loop(tstep, dt, pos, vel, omg, rad, mass, alive, cnt, lo, hi, periodic, walls,
               matf, mati, ip, fp, head, nxt, prv, cell_of, glo, gw, gn, rmax, vmax,
               ev_t, ev_p, ev_c, tree, M, rec_f, rec_i, n_rec):
    """All events of one step, in time order.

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
    n = pos.shape[0]
    max_ev = mati[MI_MAXEV]
    n_step_events = 0
    while True:
        i = tree[1]
        t = ev_t[i]
        if not t <= dt:
            break
        n_step_events += 1
        if n_step_events > max_ev:
            return rec_f, rec_i, n_rec, STATUS_EVENT_CAP, n_step_events, t
        p = ev_p[i]
        if p < n:
            if (not alive[p]) or cnt[p] != ev_c[i]:  # stale: the partner collided since
                repredict(i, t, dt, pos, vel, rad, cnt, lo, hi, periodic, walls, head, nxt, glo, gw, gn,
                          rmax, vmax, ev_t, ev_p, ev_c, tree, M)
                continue
            rec_f, rec_i, n_rec, vmax, rmax, st = pair_event(
                i, p, t, tstep, dt, pos, vel, omg, rad, mass, alive, cnt, lo, hi, periodic, walls,
                matf, mati, ip, fp, head, nxt, prv, cell_of, glo, gw, gn, rmax, vmax,
                ev_t, ev_p, ev_c, tree, M, rec_f, rec_i, n_rec)
            if st != STATUS_OK:
                return rec_f, rec_i, n_rec, st, n_step_events, t
        else:
            rec_f, rec_i, n_rec, vmax = wall_event(
                i, p - n, t, tstep, dt, pos, vel, omg, rad, mass, cnt, lo, hi, periodic, walls,
                matf, mati, head, nxt, prv, cell_of, glo, gw, gn, rmax, vmax,
                ev_t, ev_p, ev_c, tree, M, rec_f, rec_i, n_rec)
    return rec_f, rec_i, n_rec, STATUS_OK, n_step_events, dt


@njit(cache=True)
def free_flight(t_flight, pos, vel, alive, lo, hi, periodic, head, nxt, prv, cell_of):
    """Move the live particles by t_flight [s], wrap periodic axes, empty the cells."""
    for i in range(pos.shape[0]):
        if alive[i]:
            cell_remove(i, head, nxt, prv, cell_of)
            for ax in range(3):
                x = pos[i, ax] + vel[i, ax] * t_flight
                if periodic[ax]:
                    L = hi[ax] - lo[ax]
                    x = x - L * math.floor((x - lo[ax]) / L)
                pos[i, ax] = x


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
    head = np.full(1, -1, dtype=np.int64)
    glo = np.zeros(3)
    gw = np.ones(3)
    gn = np.ones(3, dtype=np.int64)
    g = np.empty(3)
    g[0] = matf[MF_GX]
    g[1] = matf[MF_GY]
    g[2] = matf[MF_GZ]
    has_g = g[0] != 0.0 or g[1] != 0.0 or g[2] != 0.0
    fluid_on = fluid[FL_ON] != 0.0
    src = np.zeros(u.shape[0])
    e_resp = np.zeros(u.shape[0])
    if fluid_on:
        e_resp = unit_forcing_response(u.shape[0] - 1, fluid[FL_H], fluid[FL_NU], dt)
    status = STATUS_OK
    n_events = 0
    for step in range(nsteps):
        tstep = t0 + step * dt
        first_half(dt, pos, vel, rad, mass, alive, u, fluid, g, src, fluid_on, has_g)
        head, vmax, rmax, ok = grid_phase(pos, vel, rad, alive, lo, hi, periodic, dt,
                                          glo, gw, gn, head, nxt, prv, cell_of)
        if not ok:
            status = STATUS_STEP_TOO_LARGE
            break
        predict_all(dt, pos, vel, rad, alive, cnt, lo, hi, periodic, walls, head, nxt, glo, gw, gn,
                    rmax, vmax, ev_t, ev_p, ev_c, tree, M)
        rec_f, rec_i, n_rec, status, n_step_events, t_flight = event_loop(
            tstep, dt, pos, vel, omg, rad, mass, alive, cnt, lo, hi, periodic, walls,
            matf, mati, ip, fp, head, nxt, prv, cell_of, glo, gw, gn, rmax, vmax,
            ev_t, ev_p, ev_c, tree, M, rec_f, rec_i, n_rec)
        n_events += n_step_events
        free_flight(t_flight, pos, vel, alive, lo, hi, periodic, head, nxt, prv, cell_of)
        if status != STATUS_OK:
            break
        second_half(dt, pos, vel, rad, mass, alive, u, fluid, g, src, e_resp, fluid_on, has_g)
    return rec_f, rec_i, n_rec, status, n_events
