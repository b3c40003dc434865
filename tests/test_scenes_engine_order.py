"""Scene engine: cell-ordered storage and threads (issue 15 items 1-2, docs/scenes.md section 1).

The engine re-sorts its particles along the cell grid every step and works
on the sorted slots; ids keep every index-dependent decision on the original
particle ids.  Checked here: the collision list against the O(N^2) reference
(which never reorders) in cases with merges, walls and periodic axes, the
caller's arrays back in the original order, and bit-identical runs for 1 and
2 threads.
"""
import numba
import numpy as np
import pytest

from cohesive.providers import FixedOutcome
from cohesive.scenes.clouds import CloudsScene, initial_state
from cohesive.scenes.common import Material
from cohesive.scenes.placement import random_spheres
from cohesive.scenes.system import CollisionModel, Domain, ParticleSystem

MAT = Material()
R = MAT.radius


def clouds_system(n=150, seed=5, size=(0.12, 0.1, 0.1)):
    """Two colliding clouds in open space; the slower collisions agglomerate."""
    sc = CloudsScene(material=MAT, n_per_cloud=n, size=size, speed=0.05, gap=0.02,
                     t_end=4.0, t_efficiency=4.0, snapshots=(), dt=0.1)
    pos, vel = initial_state(sc, seed)
    oc = FixedOutcome(0.9, 0.9 * 0.5 * MAT.mass * 0.05)
    return pos, vel, Domain(), CollisionModel.for_material(oc, MAT, 0.37, 0.1)


def box_system(n=300, seed=6, L=0.25):
    """A gas in a box, periodic in x and z, walls in y (particles listed in random order)."""
    pos = random_spheres(n, R, (0.0, 0.0, 0.0), (L, L, L), seed, gap=1e-3)
    vel = np.random.default_rng(seed).normal(0.0, 0.1, (n, 3))
    dom = Domain(lo=(0.0, 0.0, 0.0), hi=(L, L, L), periodic=(True, False, True), walls=((1, "lo"), (1, "hi")))
    return pos, vel, dom, CollisionModel.fixed(0.9, 0.0, friction=0.2, e_wall=0.8, f_wall=0.1)


def system(case, **kw):
    pos, vel, dom, model = case(**kw)
    return ParticleSystem(pos.copy(), vel.copy(), R, MAT.density, dom, model)


#: systems above the engine's PARALLEL_MIN (smaller ones always run on one thread)
LARGE = {clouds_system: {"n": 8192, "size": (0.3, 0.3, 0.3)}, box_system: {"n": 16400, "L": 0.6}}


@pytest.mark.parametrize("case", [clouds_system, box_system])
def test_sorted_storage_matches_brute_force(case):
    eng, ref = system(case), system(case)
    pos0 = eng.pos.copy()
    eng.run(3.0, 0.05)
    ref.run_reference(3.0, 0.05)
    re, rr = eng.record, ref.record
    assert len(re) > 50 and len(re) == len(rr)
    np.testing.assert_array_equal(re.i, rr.i)
    np.testing.assert_array_equal(re.j, rr.j)
    np.testing.assert_array_equal(re.agglomerated, rr.agglomerated)
    np.testing.assert_allclose(re.t, rr.t, rtol=0, atol=1e-12)
    # the caller's arrays come back in the original order (slot k is particle k)
    np.testing.assert_allclose(eng.pos, ref.pos, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(eng.alive, ref.alive)
    np.testing.assert_array_equal(eng.radius, ref.radius)
    assert not np.array_equal(eng.pos, pos0)
    if case is clouds_system:
        assert re.agglomerated.sum() > 5  # merges: the survivor is the lower id
        assert np.all(re.i[re.j >= 0] < re.j[re.j >= 0])
    else:
        assert (re.j < 0).sum() > 5  # wall collisions


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs 2 numba threads")
@pytest.mark.parametrize("case", [clouds_system, box_system])
def test_one_and_two_threads_give_the_same_run_bit_for_bit(case):
    from cohesive.scenes.engine.driver import PARALLEL_MIN

    old = numba.get_num_threads()
    runs = []
    try:
        for k in (1, 2, 1):
            numba.set_num_threads(k)
            s = system(case, **LARGE[case])
            assert s.pos.shape[0] >= PARALLEL_MIN
            s.run(0.6, 0.05)
            assert numba.get_num_threads() == k  # the engine restores the caller's count
            runs.append(s)
    finally:
        numba.set_num_threads(old)
    a = runs[0]
    assert len(a.record) > 200
    for b in runs[1:]:
        for k, v in a.record.as_columns().items():
            np.testing.assert_array_equal(v, b.record.as_columns()[k], err_msg=k)
        for name in ("pos", "vel", "omega", "radius", "mass", "alive", "cnt"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
        assert a.n_events == b.n_events


def test_parallel_sort_and_tree_equal_their_serial_definitions():
    from cohesive.scenes.engine.cells import better, tree_build
    from cohesive.scenes.engine.order import N_CHUNKS, chunk, counting_sort, key_range

    rng = np.random.default_rng(1)
    for n, ncell in [(1, 1), (5, 3), (1000, 63), (1000, 64), (1000, 65), (5000, 40000), (3, 1000)]:
        key = rng.integers(0, ncell + 1, n)  # ncell: a dead slot
        dest, ks, head = np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros(ncell, np.int64)
        counts = np.zeros((N_CHUNKS + 1, N_CHUNKS), np.int64)  # slots of chunk c in key range r
        for c in range(N_CHUNKS):
            s0, s1 = chunk(c, n)
            for s in range(s0, s1):
                counts[c, key_range(key[s], ncell)] += 1
        counting_sort(key, ncell, np.zeros(ncell + 2, np.int64), dest, head, ks, np.zeros(n, np.int64), counts)
        order = np.argsort(key, kind="stable")
        np.testing.assert_array_equal(dest[order], np.arange(n))
        np.testing.assert_array_equal(ks, key[order])
        first = np.full(ncell, -1)
        cells, where = np.unique(key[order], return_index=True)
        first[cells[cells < ncell]] = where[cells < ncell]
        np.testing.assert_array_equal(head, first)
        # the tournament tree: every node the (time, id) winner of its children, as a serial build
        M = 1 << max(0, int(np.ceil(np.log2(n))))
        ev = rng.integers(0, 5, n).astype(float)
        ev[rng.random(n) < 0.3] = np.inf
        ids = rng.permutation(n)
        tree = np.zeros(2 * M, np.int64)
        tree_build(tree, M, n, ev, ids)
        ref = np.zeros(2 * M, np.int64)
        ref[M:] = [k if k < n else -1 for k in range(M)]
        for node in range(M - 1, 0, -1):
            l, r = ref[2 * node], ref[2 * node + 1]
            ref[node] = l if better(l, r, ev, ids) else r
        np.testing.assert_array_equal(tree[1:], ref[1:])
