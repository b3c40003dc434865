"""Numba kernels of the hard-sphere scene engine (docs/scenes.md, section 1).

Time-stepped hard-sphere dynamics with an exact, time-ordered event queue
inside every step:

* positions move on straight lines within a step; each particle carries its
  *virtual start position* ``x0`` (its trajectory extrapolated back to the
  start of the step), so that x_i(t) = x0_i + v_i t for 0 <= t <= dt;
* at the start of the step the particles are re-sorted along a cell grid
  on x0 (cell-ordered storage, :mod:`.order`), which gives the O(N) cell
  lists; a particle whose trajectory changes is moved to the cell of its
  new x0 (:mod:`.cells`); ``ids`` maps slots to the original particle ids,
  on which every index-dependent decision is taken, so that the run does
  not depend on the storage order;
* every particle holds its earliest event (a partner particle or a wall, a
  time in [t_now, dt], the partner's collision counter at prediction time;
  :mod:`.events`); a tournament tree over the slots yields the next
  event in O(log N); an event whose partner has collided since is stale:
  the owner is re-predicted from the current time (Rapaport's scheme);
* the sort, the predictions and the free flight run in parallel over
  fixed chunks of slots (numba ``prange``); the event loop is serial, so
  the result is the same bit for bit for any number of threads;
* collisions are processed by :mod:`cohesive.hardsphere` kernels with the
  outcome of the configured provider (:mod:`.collisions`);
* fluid coupling (channel scene): Strang splitting around the ballistic
  part of the step (:mod:`.coupling`).

Modules, by concern: :mod:`.layout` (named indices of the flat arrays and
status codes), :mod:`.order`, :mod:`.events`, :mod:`.cells`, :mod:`.collisions`,
:mod:`.coupling`, :mod:`.rigid` (rigid two-sphere bodies: motion, contact
times, drag), :mod:`.rigid_collisions` (their collisions and merges),
:mod:`.driver` (:func:`advance` in named phases) and
:mod:`.reference` (the O(N^2) brute force).  All kernels are in the plain
numba subset (they run with NUMBA_DISABLE_JIT=1).
"""
from __future__ import annotations

from cohesive.scenes.engine.layout import *  # noqa: F401,F403  (the named indices)
from cohesive.scenes.engine.collisions import process_pair, process_wall
from cohesive.scenes.engine.coupling import drag_kick
from cohesive.scenes.engine.driver import PARALLEL_MIN, advance, engine_threads
from cohesive.scenes.engine.events import contact_time, pair_time, wall_time
from cohesive.scenes.engine.reference import advance_reference

__all__ = ["PARALLEL_MIN", "advance", "engine_threads", "advance_reference", "contact_time", "pair_time", "wall_time", "process_pair",
           "process_wall", "drag_kick"]
