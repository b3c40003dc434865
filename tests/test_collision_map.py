"""The collision map (issue 10): error bound on fresh points, boundary against
bisection, continuity across patch edges, fall-back outside the domain, file
round trip, the kernel called from numba."""
import json
import math
import warnings

import numpy as np
import pytest
from numba import njit

from cohesive.collision_map import CollisionMap, MapFileError, MapSpec, make, map_collide, map_impulse
from cohesive.collision_map import validate as V
from cohesive.collision_map.chebyshev import (FIXED_2D, build_tree, eval_output, find_leaf, find_patch, line_values,
                                              patch_values)
from cohesive.collision_map.cmap import LINE_TREES, TREES
from cohesive.collision_map.index import pad_2d
from cohesive.integrator import collide_batch
from cohesive.physics import hertz, scaling
from cohesive.physics.validation import InputError

#: a reduced domain (test time); the default pipeline validates the full one
MAP_SPEC = MapSpec(g_min=1e-3, g_max=1e2, beta_min=1e-4, beta_max=3.0, degree=10, tol=1e-8, rtol=1e-13, tol_comp=1e-7)


@pytest.fixture(scope="module")
def cmap(tmp_path_factory):
    cm = make(MAP_SPEC, log=lambda *_: None)
    path = tmp_path_factory.mktemp("cmap") / "consistent_pull-off.npz"
    cm.save(path)
    return CollisionMap.load(path)


def _ice(v0, gamma, A=1e-6):
    """The paper's ice pair (r = 5 mm) at speed v0 [m/s], gamma [J/m^2]."""
    R, m, E = 0.0025, 2.6179938779914945e-4, 3.7333333333333335e9
    n = np.broadcast(v0, gamma, A).shape
    return tuple(np.broadcast_to(np.asarray(q, float), n) for q in (R, m, E, gamma, A, v0))


def test_error_bound_on_fresh_points(cmap):
    df = V.compare(cmap, V.sample(cmap, 3000, seed=987), n_noise=10)
    t = V.table(df, V.boundary_check(cmap, 3, seed=987)).set_index("output")
    for k in ("J_c", "J_c_comp", "J_c_rec", "t_col", "a_max", "delta_max", "e_m", "e", "J_eff"):
        assert t.loc[k, "n"] > 500, k
        assert t.loc[k, "max"] <= 1e-6, (k, t.loc[k, "max"])
    for k in ("a_max (stuck side)", "delta_max (stuck side)"):  # the stuck side's compression outputs
        assert t.loc[k, "n"] > 300, k
        assert t.loc[k, "max_unflagged"] <= 1e-6, (k, t.loc[k, "max_unflagged"])
    # the whole stuck side has them, beyond the creep transition's entry too (no NaN dropped: inf counts)
    beyond = (df["status_ref"] == 1) & (df["status_map"] == 1) & (df["beta"] > cmap.header["domain"]["beta_comp"])
    assert beyond.sum() > 100 and np.isfinite(df.loc[beyond, "err_a_max_stuck"]).all()
    # a point over its bound is either flagged (the reference's own noise) or counted against the map
    assert (t["n_flagged"].fillna(0) <= t["n_over"].fillna(0)).all()
    assert ((t["max_unflagged"] <= t["bound"]) == t["pass_unflagged"]).loc[["J_c", "e", "t_col"]].all()
    assert t.loc["stuck", "max"] == 0  # disagreements outside the 1e-6 band
    assert t.loc["reference_failed", "max"] == 0


def test_boundary_against_bisection(cmap):
    # beta <= 1: the integrator's own stuck/separated decision is reproducible to < 1e-9 there
    # against bisection with the integrator's sharpest decision (rtol 1e-14); the boundary
    # is built at rtol 1e-13, with noise allowances: docs/collision_map.md
    err, noise, _ = V.boundary_check(cmap, 8, seed=5)
    assert err.max() <= max(1e-9, 3.0 * noise.max())
    beta_ok = np.exp(np.random.default_rng(6).uniform(math.log(1e-4), math.log(0.01), 6))
    from cohesive.collision_map.sampling import sticking_boundary

    exact = sticking_boundary(beta_ok, 0, 0, 1e-14)
    assert np.abs(cmap.boundary_ln_g(beta_ok) - exact).max() <= 1e-9
    # the map sticks just above the boundary and separates just below it (1e-6 band)
    g_s = np.exp(exact)
    hi = cmap.scaled_batch(g_s * (1 + 1e-6), beta_ok)["status"]
    lo = cmap.scaled_batch(g_s * (1 - 1e-6), beta_ok)["status"]
    assert (hi == 1).all() and (lo == 0).all()


def test_index_grid_finds_the_descent_patch(cmap):
    rng = np.random.default_rng(11)
    for tree, root in zip(cmap.data[1:], ("strip", "boundary", "zero", "comp", "trans", "over")):
        nodes, split, box, coef, grid, gbox = tree
        if not box.shape[0]:
            continue
        lo, hi = box[:, [0, 2]].min(axis=0), box[:, [1, 3]].max(axis=0)
        pts = rng.uniform(lo, hi, (400, 2))
        for x, y in pts:
            assert find_leaf(nodes, split, grid, gbox, x, y) == find_patch(nodes, split, x, y), (root, x, y)


def test_impulse_kernel_matches_collide(cmap):
    args = _ice(np.geomspace(1e-4, 1.0, 40), np.where(np.arange(40) % 4 == 0, 0.0, 0.3))

    @njit
    def both(data, R, m, E, gam, A, v0, out):
        for i in range(v0.shape[0]):
            a = map_collide(data, R[i], m[i], E[i], gam[i], A[i], v0[i])
            b = map_impulse(data, R[i], m[i], E[i], gam[i], A[i], v0[i])
            out[i, 0], out[i, 1], out[i, 2], out[i, 3] = a[4], a[0], a[3], a[8]
            out[i, 4], out[i, 5], out[i, 6], out[i, 7] = b[0], b[1], b[3], b[4]
            out[i, 8], out[i, 9] = (a[1] if a[8] == 0.0 else 0.0), (b[2] if b[4] == 0.0 else 0.0)

    out = np.empty((40, 10))
    both(cmap.data, *args, out)
    assert np.array_equal(out[:, :4], out[:, 4:8]) and np.array_equal(out[:, 8], out[:, 9])
    assert out[:, 3].any() and not out[:, 3].all()  # stuck and separated pairs


def test_continuity_across_patch_edges(cmap):
    nodes, split, box, coef = cmap.data[1][:4]
    rng = np.random.default_rng(3)
    inner = rng.choice(np.flatnonzero(nodes[:, 0] >= 0), 400, replace=False)
    checked = 0
    for i in inner:
        d, s = nodes[i, 0], split[i]
        # a point on the edge, inside the parent: the patches on both sides
        left, right = nodes[i, 1], nodes[i, 2]
        lb, rb = _leaf_box(nodes, box, left, d, s, -1), _leaf_box(nodes, box, right, d, s, +1)
        if lb is None or rb is None:
            continue
        (pl, bl), (pr, br) = lb, rb
        lo, hi = max(bl[2 - 2 * d], br[2 - 2 * d]), min(bl[3 - 2 * d], br[3 - 2 * d])
        if not lo < hi:
            continue
        other = rng.uniform(lo, hi)
        x, y = (s, other) if d == 0 else (other, s)
        for k in range(coef.shape[1]):
            a, b = eval_output(coef, box, pl, k, x, y), eval_output(coef, box, pr, k, x, y)
            assert abs(a - b) <= 1e-7 * max(1.0, abs(a)), (i, k, a, b)
        checked += 1
    assert checked > 10


def _leaf_box(nodes, box, i, d, s, side):
    """The leaf below node i that touches the split s along d from ``side`` (None if empty)."""
    while nodes[i, 0] >= 0:
        i = nodes[i, 2] if (side < 0) == (nodes[i, 0] == d) else nodes[i, 1]
    p = nodes[i, 1]
    return None if p < 0 else (p, box[p])


def test_patch_sums_against_the_reference_form(cmap):
    """The kernels' fixed-size sums (7 x 7 and 10 terms) against the Clenshaw
    reference form, to rounding (the outputs are logarithms and e, of order 1-30);
    every tree of the fixture is stored in those sizes (its comp and over trees,
    built with degree 10 at tol_comp = 1e-7, are re-expanded to a tenth of it)."""
    rng = np.random.default_rng(7)
    for t, (nodes, split, box, coef, grid, gbox) in zip(TREES, cmap.data[1:]):
        assert coef.shape[2:] == ((10, 1) if t in LINE_TREES else (FIXED_2D, FIXED_2D)), (t, coef.shape)
        out = np.zeros(8)
        for p in rng.integers(0, box.shape[0], 40):
            x = rng.uniform(box[p, 0], box[p, 1])
            y = rng.uniform(box[p, 2], box[p, 3]) if coef.shape[3] > 1 else 0.0
            if coef.shape[3] > 1:
                patch_values(coef, box, p, x, y, 0, coef.shape[1], out)
            else:
                line_values(coef, box, p, x, 0, coef.shape[1], out)
            ref = [eval_output(coef, box, p, k, x, y) for k in range(coef.shape[1])]
            assert np.allclose(out[:coef.shape[1]], ref, rtol=0, atol=1e-13), (t, p)


def test_a_tree_built_with_fewer_terms_is_padded_to_the_same_series():
    tree = build_tree(lambda X, Y: np.column_stack([np.exp(X) * np.sin(Y), np.cos(X * Y)]), (0.0, 1.0, 0.0, 2.0), 5, 5,
                      [1e-6, 1e-6])
    padded = pad_2d(tree, FIXED_2D)
    assert padded["coef"].shape[1:] == (2, FIXED_2D, FIXED_2D)
    rng = np.random.default_rng(3)
    out = np.zeros(8)
    for p in range(tree["box"].shape[0]):
        b = tree["box"][p]
        x, y = rng.uniform(b[0], b[1]), rng.uniform(b[2], b[3])
        patch_values(padded["coef"], padded["box"], p, x, y, 0, 2, out)
        for k in range(2):
            assert out[k] == pytest.approx(eval_output(tree["coef"], tree["box"], p, k, x, y), rel=1e-14, abs=1e-15)


def test_load_refuses_a_layout_the_kernels_cannot_read(cmap, tmp_path):
    path = tmp_path / "m.npz"
    _save_raw(path, cmap.header, dict(cmap.arrays, zero_coef=cmap.arrays["zero_coef"][:, :, :8]))
    with pytest.raises(MapFileError, match=r"m\.npz.*zero: 1-D patches of 8 x 1 terms"):
        CollisionMap.load(path)
    with pytest.raises(MapFileError, match="strip: shapes"):
        CollisionMap(header=cmap.header, arrays=dict(cmap.arrays, strip_box=cmap.arrays["strip_box"][:3]))


def _save_raw(path, header, arrays):
    """Write arrays as a map file without the class's checks (a damaged or foreign file)."""
    with open(path, "wb") as fh:
        np.savez(fh, header=np.array(json.dumps(header, sort_keys=True)), **arrays)


def test_kernels_call_beta_zero_outside(cmap):
    """A = 0 or v0 = 0 (beta = 0, ln beta = -inf or NaN): status outside, every value NaN, with or without gamma."""
    A = np.array([0.0, 1e-6, 0.0, 0.0, 1e-6, 1e-6])
    v0 = np.array([0.1, 0.0, 0.0, 0.1, 0.0, 0.1])
    gam = np.array([0.37, 0.37, 0.0, 0.0, 0.0, 0.37])
    R, m, E, gam, A, v0 = _ice(v0, gam, A)

    @njit
    def both(data, R, m, E, gam, A, v0, out):
        for i in range(v0.shape[0]):
            a = map_collide(data, R[i], m[i], E[i], gam[i], A[i], v0[i])
            b = map_impulse(data, R[i], m[i], E[i], gam[i], A[i], v0[i])
            for j in range(10):
                out[i, j] = a[j]
            for j in range(6):
                out[i, 10 + j] = b[j]

    out = np.empty((6, 16))
    both(cmap.data, R, m, E, gam, A, v0, out)
    assert (out[:5, 9] == -10.0).all() and (out[:5, 15] == -10.0).all()
    assert np.isnan(out[:5, :9]).all() and np.isnan(out[:5, 10:15]).all()
    assert out[5, 9] == 0.0 and out[5, 15] == 0.0  # the control: inside


def test_fallback_outside_domain(cmap):
    v0 = np.array([0.1, 0.1, 1e-9])  # last: g far beyond g_max (outside)
    gam = np.array([0.37, 0.0, 0.37])
    args = _ice(v0, gam)
    out = cmap.evaluate(*args)
    assert out["fallback"].tolist() == [False, False, True]
    assert cmap.n_fallback == 1
    ref = collide_batch(*args, rtol=1e-12)
    for k in ("J_c", "e", "e_m", "t_col", "a_max", "delta_max"):
        assert np.allclose(out[k][:2], ref[k][:2], rtol=1e-6, atol=1e-9), k
    assert out["status"][2] == ref["status"][2] and out["stuck"][2]
    refuse = CollisionMap(cmap.header, cmap.arrays, outside="refuse")
    with pytest.raises(InputError, match="outside the collision map's domain"):
        refuse.evaluate(*args)
    warn = CollisionMap(cmap.header, cmap.arrays, outside="warn")
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        res = warn.evaluate(*args)
    assert any("outside" in str(x.message) for x in w) and math.isnan(res["e"][2]) and warn.n_fallback == 0
    assert cmap.in_domain(*args).tolist() == [True, True, False]
    with pytest.raises(InputError, match="v0"):
        cmap.evaluate(*_ice(np.array([-1.0]), 0.37))


def test_stuck_and_gamma_zero_outputs(cmap):
    args = _ice(np.array([1e-4, 0.1]), np.array([0.37, 0.0]))
    out = cmap.evaluate(*args)
    assert out["stuck"][0] and out["status"][0] == 1
    assert math.isinf(out["J_c"][0]) and math.isinf(out["t_col"][0]) and out["e"][0] == 0.0
    assert math.isnan(out["J_c_comp"][0]) and math.isnan(out["J_eff"][0])
    ref = collide_batch(*args, rtol=1e-12)  # the stuck side's compression maxima are tabulated
    for k in ("a_max", "delta_max"):
        assert out[k][0] == pytest.approx(ref[k][0], rel=1e-6), k
    assert out["J_c"][1] == 0.0 and out["e"][1] == out["e_m"][1] and out["J_eff"][1] == 0.0


def test_file_round_trip(cmap, tmp_path):
    p = cmap.save(tmp_path / "m.npz")
    back = CollisionMap.load(p)
    assert back.header == cmap.header
    for k, a in cmap.arrays.items():
        assert np.array_equal(a, back.arrays[k]), k
    with np.load(p, allow_pickle=False) as z:  # numpy alone, no pickle
        h = json.loads(str(z["header"]))
        assert h["format"] == "cohesive-collision-map" and h["dissipation"] == "consistent"
        assert set(h["variables"]) >= {"g", "beta", "delta_H", "a_H", "t_H"}
    args = _ice(np.geomspace(1e-3, 1.0, 50), 0.1)
    a, b = cmap.evaluate(*args), back.evaluate(*args)
    assert all(np.array_equal(a[k], b[k], equal_nan=True) for k in a)
    bad = tmp_path / "bad.npz"
    bad.write_text("not a map")
    with pytest.raises(MapFileError, match="bad.npz"):
        CollisionMap.load(bad)
    with pytest.raises(MapFileError, match="does not exist"):
        CollisionMap.load(tmp_path / "missing.npz")


@njit
def _user_kernel(data, R, m, E, gamma, A, v0):
    s = 0.0
    for i in range(v0.shape[0]):
        s += map_collide(data, R[i], m[i], E[i], gamma[i], A[i], v0[i])[3]
    return s


def test_kernel_called_from_numba(cmap):
    args = _ice(np.geomspace(1e-2, 1.0, 20), 0.05)
    assert _user_kernel(cmap.data, *args) == pytest.approx(cmap.evaluate(*args)["e"].sum(), rel=1e-14)


def test_creep_transition_against_bisection(cmap):
    """The stored creep transition is the level set ln(x_max/x_eq) = 1e-9 of the integrator's overshoot,
    found afresh by bisection at rtol 1e-13; below it a stuck pair overshoots x_eq, above it it creeps."""
    from cohesive.collision_map.build import S_CREEP
    from cohesive.collision_map.sampling import creep_transition, scaled_outputs

    d = cmap.header["domain"]
    beta = np.exp(np.random.default_rng(21).uniform(math.log(d["beta_comp"]), math.log(d["beta_max"]), 8))
    exact = creep_transition(beta, 0, 0, 1e-13, math.log(d["g_min"]) - 1.0, math.log(d["g_max"]) + 1.2, S_CREEP)
    sharp = beta >= 2.0  # below beta ~ 2 the overshoot vanishes like d^3 and the level set is known to ~1e-7 only
    err = np.abs(cmap.transition_ln_g(beta) - exact)
    assert err[sharp].max(initial=0.0) <= 1e-8 and err.max() <= 1e-6, err
    for side, dL in (("overshoots", -0.05), ("creeps", 0.05)):
        g = np.exp(exact + dL)
        ref = scaled_outputs(g, beta, 0, 0, 1e-12)
        s = np.log(ref[:, 4] / (1.5 * g) ** (1 / 3))
        stuck = ref[:, 6] == 1
        if side == "overshoots":
            assert (s[stuck] > S_CREEP).all() and np.isfinite(ref[stuck, 1]).all()
        else:
            assert stuck.all() and (np.abs(s) < 1e-12).all() and np.isinf(ref[:, 1]).all()


def test_overshooting_stuck_side_against_solve_ivp(cmap):
    """Beyond beta_comp the stuck side's a_max, delta_max against an independent reference: scipy's
    solve_ivp on the dimensional equations (cohesive.integrator.reference), not the integrator."""
    from cohesive.integrator.reference import collide_reference

    g = np.array([1.0, 3.0, 0.5, 0.2])
    beta = np.array([0.5, 0.4, 1.0, 1.5])
    assert (beta > cmap.header["domain"]["beta_comp"]).all()
    m = cmap.scaled_batch(g, beta)
    assert (m["status"] == 1).all()
    R, mass, E, v0 = 0.0025, 2.6179938779914945e-4, 3.7333333333333335e9, 0.1
    d = float(hertz.max_overlap(R, mass, E, v0))
    gamma = scaling.surface_energy(R, mass, E, g, v0)
    A = scaling.damping_time(R, mass, E, beta, v0)
    for k in range(g.size):
        ref = collide_reference(R, mass, E, float(gamma[k]), float(A[k]), v0, rtol=1e-12)
        assert ref.stuck
        assert m["x_max"][k] ** 2 * math.sqrt(R * d) == pytest.approx(ref.a_max, rel=1e-6), (g[k], beta[k])
        assert m["delta_max"][k] * d == pytest.approx(ref.delta_max, rel=1e-6), (g[k], beta[k])


def test_creeping_pairs_are_at_the_equilibrium(cmap):
    """Above the creep transition the map's a_max, delta_max are the JKR equilibrium in closed form
    (x_eq^3 = 3g/2, delta_eq = g x_eq/2 in delta_H), and the integrator agrees."""
    from cohesive.collision_map.sampling import scaled_outputs

    d = cmap.header["domain"]
    rng = np.random.default_rng(22)
    beta = np.exp(rng.uniform(math.log(d["beta_comp"]), math.log(d["beta_max"]), 60))
    L = cmap.transition_ln_g(beta) + rng.uniform(0.01, 2.0, beta.size)
    keep = L < math.log(d["g_max"])
    g, beta = np.exp(L[keep]), beta[keep]
    assert g.size > 20
    m = cmap.scaled_batch(g, beta)
    x_eq = (1.5 * g) ** (1 / 3)
    assert (m["status"] == 1).all()
    np.testing.assert_allclose(m["x_max"], x_eq, rtol=1e-14)
    np.testing.assert_allclose(m["delta_max"], 0.5 * g * x_eq, rtol=1e-14)
    ref = scaled_outputs(g, beta, 0, 0, 1e-12)
    np.testing.assert_allclose(m["x_max"], ref[:, 4], rtol=1e-9)


def test_continuity_across_the_creep_transition(cmap):
    """x_max, delta_max do not jump where the map changes from the overshooting tree to the closed form
    (at ln g = ln g_t - d, ln d + d = w_min): the overshoot there is ~1e-9, the tree's error at most its tolerance."""
    d = cmap.header["domain"]
    beta = np.exp(np.linspace(math.log(d["beta_comp"]) + 0.01, math.log(d["beta_max"]), 25))
    from cohesive.collision_map.build import gap

    edge = cmap.transition_ln_g(beta) - gap(cmap.data[0][8])
    keep = edge < math.log(d["g_max"])
    lo = cmap.scaled_batch(np.exp(edge[keep] - 1e-11), beta[keep])
    hi = cmap.scaled_batch(np.exp(edge[keep] + 1e-11), beta[keep])
    assert keep.sum() > 10 and (lo["status"] == 1).all() and (hi["status"] == 1).all()
    # within the tree's tolerance; delta = x^4 - g x moves 10x as much as x at x_eq (d ln delta = 10 d ln x)
    for k, bound in (("x_max", MAP_SPEC.tol_comp), ("delta_max", 10 * MAP_SPEC.tol_comp)):
        assert np.abs(lo[k] / hi[k] - 1).max() <= bound, k


def test_spec_guards():
    with pytest.raises(ValueError, match="pull-off"):
        MapSpec(break_point="stable-branch-end")
    with pytest.raises(ValueError, match="dissipation"):
        MapSpec(dissipation="viscous")
    with pytest.raises(ValueError, match="degree"):
        MapSpec(degree=2)


def test_cli_map_single_and_batch(cmap, tmp_path, capsys):
    from cohesive.cli import main

    path = cmap.save(tmp_path / "consistent_pull-off.npz")
    args = ["collide", "--R-eff", "0.0025", "--m-eff", "2.618e-4", "--E-eff", "3.733e9", "--gamma", "0.37",
            "--A", "1e-6", "--v0", "0.1"]
    assert main(args + ["--map", str(path), "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert main(args + ["--json", "--rtol", "1e-12"]) == 0
    ref = json.loads(capsys.readouterr().out)
    assert got["fallback"] is False and got["e"] == pytest.approx(ref["e"], abs=1e-6)
    assert got["J_c"] == pytest.approx(ref["J_c"], rel=1e-6)
    inp = tmp_path / "in.csv"
    inp.write_text("R_eff,m_eff,E_eff,gamma,A,v0,tag\n0.0025,2.618e-4,3.733e9,0.37,1e-6,0.1,a\n"
                   "0.0025,2.618e-4,3.733e9,0.37,1e-6,1e-9,b\n")
    out = tmp_path / "out.csv"
    assert main(["collide", "--from", str(inp), "--out", str(out), "--map", str(path)]) == 0
    assert "1 of 2 rows outside" in capsys.readouterr().err
    import pandas as pd

    df = pd.read_csv(out)
    assert df["tag"].tolist() == ["a", "b"] and df["e"][0] == pytest.approx(ref["e"], abs=1e-6)
    assert main(args + ["--map", str(path), "--dissipation", "paper"]) == 2
    assert "is for dissipation 'consistent'" in capsys.readouterr().err


def test_collide_batch_takes_e_m_from_the_map(cmap):
    args = _ice(np.geomspace(1e-3, 1.0, 30), np.where(np.arange(30) % 3 == 0, 0.0, 0.2))
    ref = collide_batch(*args, rtol=1e-12)
    got = collide_batch(*args, rtol=1e-12, e_m_from=cmap)
    assert np.allclose(got["e_m"], ref["e_m"], rtol=1e-6, atol=0)
    assert np.array_equal(got["J_c"], ref["J_c"]) and np.array_equal(got["e"], ref["e"])
    # beyond the map's beta range the partner is integrated
    far = _ice(np.array([0.1]), 0.2, A=1e-2)
    assert np.allclose(collide_batch(*far, e_m_from=cmap)["e_m"], collide_batch(*far)["e_m"], rtol=1e-12)
    with pytest.raises(InputError, match="e_m_from"):
        collide_batch(*args, dissipation="paper", e_m_from=cmap)
