"""Cost of the collision map against the integrator, one core, same run.

Times are process CPU time of one thread (best of N, interleaved).
Workload: random collisions log-uniform over the map's domain in (g, beta)
(dimensional inputs of the paper's ice pair, gamma and v0 solved for each
(g, beta)), or over a smaller box with ``--box`` (e.g. a study's box: the
collisions of one application touch a few patches, whose coefficients then
stay in the cache, where random points over the whole domain each fetch
another patch's from memory).  Times, best of ``--repeats``, interleaved;
each map path is timed right after an untimed run of itself over the same
points (the map's arrays in the cache, as for a simulation that calls it
every step), and the extra time of the first call after the integrator's
run (the map's arrays back from memory, once per call) is printed apart:

* ``map``: :meth:`CollisionMap.evaluate` (vectorised, one thread), the
  numba kernel ``map_collide`` in a plain loop called from another kernel
  (every output used, so that the compiler cannot drop any), and
  ``map_impulse`` (the impulse outputs only, what the scene providers call);
* ``integrator``: ``collide_batch`` per batch row (with its gamma = 0 partner
  for e_m, as a design row needs) at the default rtol = 1e-10.

    python benchmarks/bench_collision_map.py results/collision_map/consistent_pull-off.npz [--n 20000]
        [--box G_MIN G_MAX BETA_MIN BETA_MAX]
"""
import argparse
import math
import time

import numba
import numpy as np
from numba import njit

from cohesive.collision_map import CollisionMap, map_collide, map_impulse
from cohesive.integrator import collide_batch
from cohesive.physics import scaling


@njit(cache=True)
def _loop(data, R, m, E, gamma, A, v0):
    s = 0.0
    for i in range(R.shape[0]):
        r = map_collide(data, R[i], m[i], E[i], gamma[i], A[i], v0[i])
        s += r[0] + r[1] + r[2] + r[3] + r[4] + r[5] + r[6] + r[7] + r[8] + r[9]
    return s


@njit(cache=True)
def _loop_impulse(data, R, m, E, gamma, A, v0):
    s = 0.0
    for i in range(R.shape[0]):
        r = map_impulse(data, R[i], m[i], E[i], gamma[i], A[i], v0[i])
        s += r[0] + r[1] + r[2] + r[3] + r[4] + r[5]
    return s


def inputs_for(g, beta, R=0.0025, m=2.6179938779914945e-4, E=3.7333333333333335e9):
    """Dimensional inputs with the given (g, beta): v0 from g^2 = 4 pi gamma R^(1/2)/(E delta_H^(3/2)) at gamma
    fixed would couple them; instead fix v0 = 0.1 m/s (delta_H fixed) and solve gamma and A."""
    v0 = 0.1
    gamma = scaling.surface_energy(R, m, E, g, v0)
    A = scaling.damping_time(R, m, E, beta, v0)
    n = g.size
    return (np.full(n, R), np.full(n, m), np.full(n, E), gamma, A, np.full(n, v0))


def best(f, repeats, clock=time.process_time):
    """Best of ``repeats`` on ``clock``: process CPU time by default (one thread), so
    that a loaded machine inflates the numbers less than wall-clock time would."""
    t = math.inf
    for _ in range(repeats):
        t0 = clock()
        f()
        t = min(t, clock() - t0)
    return t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("map")
    ap.add_argument("--n", type=int, default=20000)
    ap.add_argument("--n-integrator", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--box", type=float, nargs=4, metavar=("G_MIN", "G_MAX", "BETA_MIN", "BETA_MAX"),
                    help="sample log-uniform in this box instead of the whole domain (inside it)")
    a = ap.parse_args(argv)
    numba.set_num_threads(1)
    cm = CollisionMap.load(a.map, outside="refuse")
    d = cm.header["domain"]
    g_lo, g_hi, b_lo, b_hi = a.box if a.box else (d["g_min"], d["g_max"], d["beta_min"], d["beta_max"])
    if not (d["g_min"] <= g_lo < g_hi <= d["g_max"] and d["beta_min"] <= b_lo < b_hi <= d["beta_max"]):
        ap.error(f"--box {a.box} must lie inside the map's domain g in [{d['g_min']}, {d['g_max']}], "
                 f"beta in [{d['beta_min']}, {d['beta_max']}]")
    rng = np.random.default_rng(a.seed)
    g = np.exp(rng.uniform(math.log(g_lo), math.log(g_hi), a.n))
    beta = np.exp(rng.uniform(math.log(b_lo), math.log(b_hi), a.n))
    args = inputs_for(g, beta)
    sub = tuple(x[: a.n_integrator] for x in args)
    cm.evaluate(*sub, threads=1)
    _loop(cm.data, *sub)
    _loop_impulse(cm.data, *sub)
    collide_batch(*(x[:10] for x in sub), threads=1)
    t_map = t_kernel = t_imp = t_int = t_cold = math.inf
    paths = {"map": lambda: cm.evaluate(*args, threads=1), "kernel": lambda: _loop(cm.data, *args),
             "imp": lambda: _loop_impulse(cm.data, *args)}
    for _ in range(a.repeats):  # interleaved: the machine's load hits all four alike
        t_int = min(t_int, best(lambda: collide_batch(*sub, threads=1), 1) / a.n_integrator)
        # the first map call after the integrator's run finds the map's arrays evicted from the caches
        t_cold = min(t_cold, best(paths["map"], 1))
        warm = {}
        for k, f in paths.items():  # each path timed right after an untimed run of itself: the map in the cache
            f()
            warm[k] = best(f, 1) / a.n
        t_map, t_kernel, t_imp = min(t_map, warm["map"]), min(t_kernel, warm["kernel"]), min(t_imp, warm["imp"])
    refill = t_cold - t_map * a.n
    stuck = cm.evaluate(*args, threads=1)["stuck"].mean()
    where = f"the box g in [{g_lo:g}, {g_hi:g}], beta in [{b_lo:g}, {b_hi:g}]" if a.box else "the domain"
    print(f"collision map {a.map}: {a.n} random collisions over {where} ({100 * stuck:.0f} % stuck)")
    print("| path | µs / collision | speed-up vs integrator row |")
    print("|---|---:|---:|")
    print(f"| map, numba kernel map_collide in a loop | {1e6 * t_kernel:.3f} | {t_int / t_kernel:.0f} |")
    print(f"| map, numba kernel map_impulse in a loop | {1e6 * t_imp:.3f} | {t_int / t_imp:.0f} |")
    print(f"| map, CollisionMap.evaluate | {1e6 * t_map:.3f} | {t_int / t_map:.0f} |")
    print(f"| integrator, collide_batch row (rtol 1e-10, with e_m partner) | {1e6 * t_int:.2f} | 1 |")
    size = sum(x.nbytes for x in cm.flat) / 2**20
    print(f"The first CollisionMap.evaluate after the integrator's run took {1e3 * refill:.2f} ms longer than a warm one "
          f"(the map's {size:.1f} MB back from memory: once per call, {1e9 * refill / a.n:.0f} ns per collision "
          f"of these {a.n})")


if __name__ == "__main__":
    main()
