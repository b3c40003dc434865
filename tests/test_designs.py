"""Designs: samplers, the Pi -> dimensional mapping, Pi-invariance, the Section 6 ranges."""
import numpy as np
import pytest
import yaml
from pathlib import Path

from cohesive.physics import groups
from cohesive.study.designs import Box, DesignError, Study, sample, section6_grid, section6_ranges

ROOT = Path(__file__).resolve().parents[1]
RANGES = {"Pi1": [1.67e5, 1.167e6], "Pi2": [5.4e12, 2.76e13], "Pi3": [162, 1620]}


def study(sampler="sobol", size=64, mapping=None, seed=1):
    cfg = {"sampler": sampler, "seed": seed, "impulse": {"size": size, "ranges": RANGES},
           "restitution": {"size": size, "ranges": {"X": [0.005, 0.05], "Y": [1e-6, 1.9e-5]}}}
    if mapping:
        cfg["mapping"] = mapping
    return Study.from_config("s", cfg)


@pytest.mark.parametrize("sampler", ["sobol", "lhs", "grid"])
def test_samples_inside_box_and_deterministic(sampler):
    box = Box((("a", 1e2, 1e5), ("b", 3.0, 4.0)), 8)
    u = sample(box, sampler, 7)
    assert u.shape == ((64, 2) if sampler == "grid" else (8, 2))
    assert np.all(u[:, 0] >= 1e2) and np.all(u[:, 0] <= 1e5) and np.all(u[:, 1] >= 3) and np.all(u[:, 1] <= 4)
    np.testing.assert_array_equal(u, sample(box, sampler, 7))


def test_log_uniform():
    u = sample(Box((("a", 1e0, 1e6),), 4096), "sobol", 0)
    # log-uniform: a quarter of the points in each decade-and-a-half
    counts = np.histogram(np.log10(u[:, 0]), bins=4, range=(0, 6))[0]
    assert np.all(np.abs(counts - 1024) < 30)


def test_grid_includes_corners():
    u = sample(Box((("a", 1.0, 100.0), ("b", 2.0, 8.0)), 3), "grid", 0)
    np.testing.assert_allclose(sorted(set(np.round(u[:, 0], 12))), [1, 10, 100])
    np.testing.assert_allclose(sorted(set(np.round(u[:, 1], 12))), [2, 4, 8])


def test_lhs_is_stratified():
    u = sample(Box((("a", 1.0, np.e**10),), 10), "lhs", 3)
    assert sorted(np.floor(np.log(u[:, 0])).astype(int)) == list(range(10))


def test_table_realises_the_sampled_groups():
    st = study()
    df = st.table()
    imp = df[df.design == "impulse"]
    u = sample(st.impulse, "sobol", st.seed)
    np.testing.assert_allclose(imp[["Pi1", "Pi2", "Pi3"]].to_numpy(), u, rtol=1e-12)
    np.testing.assert_allclose(imp["R_eff"], 0.01)
    res = df[df.design == "restitution"]
    np.testing.assert_allclose(res[["X", "Y"]].to_numpy(), sample(st.restitution, "sobol", st.seed + 1), rtol=1e-12)
    assert (res["gamma"] == 0).all()
    assert list(df["point"]) == list(range(len(df))) == list(range(st.n_points()))


def test_mapping_changes_dimensions_not_groups():
    a = study().table()
    b = study(mapping={"R_eff": 3e-6, "v0": 2.0, "gamma": 0.02, "m_eff": 5.0, "A": 1e-3}).table()
    assert not np.allclose(a["R_eff"], b["R_eff"])
    for k in ("Pi1", "Pi2", "Pi3", "X", "Y", "g", "beta", "kappa"):
        np.testing.assert_allclose(a[k], b[k], rtol=1e-10, err_msg=k)


def test_outputs_do_not_depend_on_the_mapping():
    """Pi-invariance through the integrator: dimensionless outputs equal for two mappings."""
    integ = pytest.importorskip("cohesive.integrator")
    a = study(size=32).table()
    b = study(size=32, mapping={"R_eff": 2e-5, "v0": 0.3, "gamma": 0.9, "m_eff": 2e-9, "A": 1e-7}).table()
    dims = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")
    oa = integ.collide_batch(*(a[k].to_numpy() for k in dims), partner=True)
    ob = integ.collide_batch(*(b[k].to_numpy() for k in dims), partner=True)
    np.testing.assert_array_equal(oa["status"], ob["status"])
    sep = np.asarray(oa["status"]) == 0
    imp = (a["design"] == "impulse").to_numpy() & sep
    for name, sa, sb in (("J_c", groups.impulse_scale(a.gamma, a.A, a.v0), groups.impulse_scale(b.gamma, b.A, b.v0)),
                         ("t_col", a.A, b.A), ("a_max", a.R_eff, b.R_eff), ("e", 1.0, 1.0), ("e_m", 1.0, 1.0)):
        mask = imp if name == "J_c" else sep
        with np.errstate(divide="ignore", invalid="ignore"):  # gamma = 0 rows are masked out
            ra = np.asarray(oa[name] / np.asarray(sa))[mask]
            rb = np.asarray(ob[name] / np.asarray(sb))[mask]
        np.testing.assert_allclose(ra, rb, rtol=1e-6, atol=1e-12, err_msg=name)


def test_section6_ranges_and_config():
    r = section6_ranges(0.05)
    np.testing.assert_allclose(r["Pi1"], (2e3, 1e6), rtol=1e-12)
    np.testing.assert_allclose(r["Y"], (1e-6, 5e-4), rtol=1e-12)
    assert 1e6 < r["Pi2"][0] < 2e6 and 2e10 < r["Pi2"][1] < 3e10
    cfg = yaml.safe_load(open(ROOT / "config" / "config.yaml"))["studies"]["paper_cases"]
    for part, names in (("impulse", ("Pi1", "Pi2", "Pi3")), ("restitution", ("X", "Y"))):
        for n in names:
            lo, hi = cfg[part]["ranges"][n]
            # contains the grid's box (up to rounding of the computed ends)
            assert lo <= r[n][0] * (1 + 1e-12) and hi >= r[n][1] * (1 - 1e-12), n
            assert lo > 0.9 * r[n][0] and hi < 1.1 * r[n][1], n  # rounded outward only


def test_section6_grid_pairs():
    df = section6_grid([0.0, 0.5])
    assert len(df) == 16
    E_star = 7e9 / (2 * (1 - 0.25**2))
    np.testing.assert_allclose(df["E_eff"], E_star)
    small = df[df.R_eff == 0.01]
    np.testing.assert_allclose(small["m_eff"], 4 / 3 * np.pi * 1000 * 0.02**3 / 2)


@pytest.mark.parametrize("bad,key", [
    ({"Pi1": [1e6, 1e5]}, "impulse.ranges.Pi1"),
    ({"Pi2": [0.0, 1.0]}, "impulse.ranges.Pi2"),
    ({"Pi3": [5.0, 5.0]}, "impulse.ranges.Pi3"),
])
def test_bad_ranges_name_the_key(bad, key):
    with pytest.raises(DesignError, match=key.replace(".", r"\.")):
        Study.from_config("s", {"impulse": {"size": 4, "ranges": {**RANGES, **bad}}})
