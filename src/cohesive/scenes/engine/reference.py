"""O(N^2) brute-force reference of the scene engine (no cells, no event queue).

Used by the tests and the benchmark to check :func:`cohesive.scenes.engine.advance`
independently of the cell list, the event tree and the stale-event logic.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.scenes.engine.collisions import process_pair, process_wall, record
from cohesive.scenes.engine.events import pair_time, wall_time
from cohesive.scenes.engine.layout import (
    MF_EWALL, MI_MAXEV, MI_RIGID, STATUS_EVENT_CAP, STATUS_OK, STATUS_OUT_OF_RANGE, STATUS_PROVIDER_FAILED,
)
from cohesive.scenes.engine.rigid import body_pair_time, body_wall_time, is_pair_body, rebase_body


@njit(cache=True)
def advance_reference(pos, vel, omg, rad, mass, alive, bdy, lo, hi, periodic, walls, matf, mati, ip, fp,
                      t0, dt, nsteps, rec_f, rec_i, n_rec):
    """Brute-force reference of :func:`advance` (no fluid, no body force).

    Within each step it repeatedly scans all pairs and walls for the earliest
    contact time >= the current time and processes it: O(N^2) per event,
    independent of the cell list, the event tree and the stale-event logic.
    """
    n = pos.shape[0]
    ids = np.arange(n)
    rigid = mati[MI_RIGID] != 0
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
                    if rigid and (is_pair_body(bdy, i) or is_pair_body(bdy, j)):
                        t = body_pair_time(pos, vel, rad, bdy, ids, i, j, tnow, dt, lo, hi, periodic)
                    else:
                        t = pair_time(pos, vel, rad, i, j, tnow, dt, lo, hi, periodic)
                    if t < best_t:
                        best_t = t
                        best_a = i
                        best_b = j
                for w in range(walls.shape[0]):
                    if rigid and is_pair_body(bdy, i):
                        t = body_wall_time(pos, vel, rad, bdy, ids, i, walls[w], tnow, dt)
                    else:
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
                vn, e_m, J_c, inside, dead, xf = process_pair(best_a, best_b, tnow, pos, vel, omg, rad, mass,
                                                              alive, lo, hi, periodic, matf, mati, ip, fp, bdy, ids)
                if dead == -2 or dead == -3:
                    status = STATUS_PROVIDER_FAILED if dead == -2 else STATUS_OUT_OF_RANGE
                    break
                rec_f, rec_i, n_rec = record(rec_f, rec_i, n_rec, tstep + tnow, vn, e_m, J_c,
                                             best_a, best_b, 1 if dead >= 0 else 0, inside, xf)
            else:
                w = best_b - n
                vn, xf = process_wall(best_a, walls[w], tnow, pos, vel, omg, rad, mass, matf, mati, bdy, ids)
                rec_f, rec_i, n_rec = record(rec_f, rec_i, n_rec, tstep + tnow, vn, matf[MF_EWALL], 0.0,
                                             best_a, -1 - w, 0, 1, xf)
        for i in range(n):
            if alive[i]:
                for ax in range(3):
                    x = pos[i, ax] + vel[i, ax] * dt
                    if periodic[ax]:
                        L = hi[ax] - lo[ax]
                        x = x - L * math.floor((x - lo[ax]) / L)
                    pos[i, ax] = x
                if rigid and is_pair_body(bdy, i):
                    rebase_body(bdy, i, omg, i, dt)
        if status != STATUS_OK:
            break
    return rec_f, rec_i, n_rec, status
