"""The collision map is the same bit for bit at 1 and 2 threads (the project's promise for every
result), although its sampling kernels schedule points dynamically (cohesive.collision_map.sampling)."""
import math

import numba
import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from cohesive.collision_map import MapSpec, make
from cohesive.collision_map.sampling import scaled_outputs, sticking_boundary
from cohesive.integrator import collide_scaled
from cohesive.physics import jkr

SMALL = MapSpec(g_min=1e-3, g_max=100.0, beta_min=1e-3, beta_max=3.0, degree=8, tol=1e-6, rtol=1e-13, tol_comp=1e-6)
LAW, BRK = jkr.dissipation_code("consistent"), jkr.break_code("pull-off")
pytestmark = pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs 2 numba threads")


def _at(threads, fn, *args):
    old = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        with threadpool_limits(limits=threads):
            return fn(*args)
    finally:
        numba.set_num_threads(old)


def test_map_identical_at_one_and_two_threads():
    one = _at(1, make, SMALL, lambda *a: None)
    two = _at(2, make, SMALL, lambda *a: None)
    assert sorted(one.arrays) == sorted(two.arrays)
    for k in one.arrays:
        a, b = np.asarray(one.arrays[k]), np.asarray(two.arrays[k])
        assert a.dtype == b.dtype and a.shape == b.shape, k
        assert np.array_equal(a, b, equal_nan=True), k
    h1, h2 = dict(one.header), dict(two.header)
    b1, b2 = dict(h1.pop("build")), dict(h2.pop("build"))
    b1.pop("build_seconds"), b2.pop("build_seconds")
    assert h1 == h2 and b1 == b2


def test_dynamic_schedule_fills_every_row_with_its_own_collision():
    rng = np.random.default_rng(5)
    g = np.exp(rng.uniform(math.log(1e-6), math.log(1e3), 400))
    beta = np.exp(rng.uniform(math.log(1e-8), math.log(60.0), 400))
    ref = np.array([[*collide_scaled(gi, bi, 0, LAW, BRK, 1e-11, 2000.0, 200_000)[:6],
                     collide_scaled(gi, bi, 0, LAW, BRK, 1e-11, 2000.0, 200_000)[8]] for gi, bi in zip(g, beta)])
    for threads in (1, 2):
        assert np.array_equal(_at(threads, scaled_outputs, g, beta, LAW, BRK, 1e-11), ref, equal_nan=True), threads
    b = beta[:12]
    assert np.array_equal(_at(1, sticking_boundary, b, LAW, BRK, 1e-11), _at(2, sticking_boundary, b, LAW, BRK, 1e-11))
