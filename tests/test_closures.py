"""Closures: recovery of known coefficients, the kernel contract, range handling, JSON round trip."""
import math
import warnings

import numpy as np
import pandas as pd
import pytest

from cohesive.physics import scaling
from cohesive.closures import Closure, ClosureRangeError, ClosureRangeWarning, ClosureSpec
from cohesive.closures import kernel, quantities
from cohesive.closures.fit import fit
from cohesive.study.designs import Study

C1_EXACT = math.sqrt(math.pi) * math.gamma(0.6) / (2**0.2 * 5**0.4 * math.gamma(2.1))
DIMS = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")


def design(n=256, seed=0, ranges=None):
    ranges = ranges or {"Pi1": [1e4, 1e7], "Pi2": [1e7, 1e13], "Pi3": [10, 1e4]}
    st = Study.from_config("syn", {"seed": seed, "impulse": {"size": n, "ranges": ranges},
                                   "restitution": {"size": n, "ranges": {"X": [0.005, 0.5], "Y": [1e-7, 1e-4]}}})
    df = st.table()
    df["status"] = 0
    return df


def test_c1_value():
    assert abs(C1_EXACT - 1.15345) < 1e-5


def test_power_recovers_exponents_exactly():
    df = design()
    df["J_c"] = 3.7 * df.Pi1**0.4 * df.Pi2**0.7 * df.Pi3**-0.2 * df.v0 * df.gamma * df.A**2
    c, _ = fit(ClosureSpec.from_config("p", {"target": "J_c", "form": "power", "inputs": ["Pi1", "Pi2", "Pi3"],
                                             "bootstrap": 10}), df)
    p = dict(c.parameters)
    np.testing.assert_allclose([p["C"], p["p_Pi1"], p["p_Pi2"], p["p_Pi3"]], [3.7, 0.4, 0.7, -0.2], rtol=1e-8)
    assert c.metrics["max_rel"] < 1e-8 and c.metrics["n"] == 256


def test_power_with_noise_within_stderr():
    df = design(n=512, seed=4)
    rng = np.random.default_rng(1)
    df["J_c"] = (2.0 * df.Pi1**0.5 * df.Pi2**0.6 * df.Pi3**-0.3 * np.exp(0.02 * rng.standard_normal(len(df)))
                 * df.v0 * df.gamma * df.A**2)
    c, _ = fit(ClosureSpec.from_config("p", {"target": "J_c", "form": "power", "inputs": ["Pi1", "Pi2", "Pi3"],
                                             "bootstrap": 50}), df)
    p, se = dict(c.parameters), c.stderr
    for k, true in (("p_Pi1", 0.5), ("p_Pi2", 0.6), ("p_Pi3", -0.3)):
        assert abs(p[k] - true) < 4 * se[k], (k, p[k], se[k])
        lo, hi = c.ci95[k]
        assert lo < p[k] < hi and hi - lo < 10 * se[k]
    assert 0.015 < c.metrics["rms_rel"] < 0.025 and 0.015 < c.metrics["cv_rms_rel"] < 0.03


def test_exp_recovers_eq37_form():
    df = design()
    df["e_m"] = 0.9 * np.exp(-0.7 * df.X) * df.Y**-0.01
    c, _ = fit(ClosureSpec.from_config("e", {"target": "e_m", "form": "exp", "inputs": ["X", "Y"],
                                             "bootstrap": 5}), df)
    np.testing.assert_allclose([v for _, v in c.parameters], [0.9, -0.7, -0.01], rtol=1e-7)
    assert c.metadata["points"] == "restitution" and c.metrics["n"] == 256


def test_poly_picks_true_degree_and_recovers_function():
    df = design(n=400)
    with np.errstate(divide="ignore"):  # g = 0 on the gamma = 0 rows, which the fit does not use
        lg, lb = np.log(df.g), np.log(df.beta)
    df["J_c"] = np.exp(0.3 + 0.9 * lg - 0.1 * lb + 0.05 * lg * lb - 0.02 * lb**2) * df.m_eff * df.v0
    c, tab = fit(ClosureSpec.from_config("q", {"target": "J_c", "form": "poly", "scale": "momentum",
                                               "inputs": ["g", "beta"], "degrees": [1, 2, 3],
                                               "bootstrap": 5}), df)
    assert c.metadata["degree"] >= 2 and c.metrics["max_rel"] < 1e-8
    assert tab["used"].sum() == 400


def test_degree_choice_and_reported_cv_use_the_same_folds(monkeypatch):
    """Issue 11 item 9: the poly degree is chosen on sklearn KFold folds, and the reported
    cv_rms_rel refits on exactly those folds (it used a different, numpy-permutation split).
    The folds and the degree scores are written out in numpy (scikit-learn cost ~1 s of
    start-up per fit job): both are checked against scikit-learn, the independent reference."""
    import sklearn.model_selection as ms
    from sklearn.linear_model import LinearRegression
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import PolynomialFeatures

    from cohesive.closures import fit as F

    df = design(n=120)
    with np.errstate(divide="ignore", invalid="ignore"):  # g = 0 on the gamma = 0 rows, not used
        lg, lb = np.log(df.g), np.log(df.beta)
        df["J_c"] = np.exp(0.3 + 0.9 * lg - 0.1 * lb + 0.05 * lg * lb) * df.m_eff * df.v0 * (1 + 0.01 * np.sin(lg))
    chosen, reported, scored = [], [], []
    real_cv, real_refit = F.cv_rms_log, F._refit

    def spy_cv(M, ly, folds):
        chosen.append([tuple(np.sort(tr)) for tr, _ in folds])
        scored.append((M, ly, folds))
        return real_cv(M, ly, folds)

    def spy_refit(spec, x, y, p_hat, poly, rows=None):
        if rows is not None:
            reported.append(tuple(np.sort(rows)))
        return real_refit(spec, x, y, p_hat, poly, rows)

    monkeypatch.setattr(F, "cv_rms_log", spy_cv)
    monkeypatch.setattr(F, "_refit", spy_refit)
    spec = ClosureSpec.from_config("q", {"target": "J_c", "form": "poly", "scale": "momentum", "inputs": ["g", "beta"],
                                         "degrees": [1, 2], "bootstrap": 0, "cv_folds": 4, "seed": 5})
    c, _ = fit(spec, df)
    n = c.metrics["n"]
    assert len(chosen) == 2 and all(f == chosen[0] for f in chosen)  # one split for every degree
    assert sorted(reported) == sorted(chosen[0]) and len(reported) == 4
    sk = list(ms.KFold(4, shuffle=True, random_state=5).split(np.arange(n)))
    assert chosen[0] == [tuple(tr) for tr, _ in sk]
    assert all(np.array_equal(a, b) and np.array_equal(c_, d) for (a, c_), (b, d) in zip(F.kfold(n, 4, 5), sk))
    # the score of each degree is scikit-learn's (a linear regression on the same columns), to rounding
    for d, (M, ly, folds) in zip(spec.degrees, scored):
        z = M[:, 1:1 + len(spec.inputs)]  # the degree-1 columns are the standardised log inputs
        model = make_pipeline(PolynomialFeatures(d), LinearRegression())
        ref = -ms.cross_val_score(model, z, ly, cv=folds, scoring="neg_root_mean_squared_error").mean()
        assert c.metadata["cv_rms_log_by_degree"][str(d)] == pytest.approx(ref, rel=1e-9)

def test_series_recovers_c1_synthetic():
    df = design()
    k = df.kappa
    df["e_m"] = 1 - C1_EXACT * k + 0.6 * C1_EXACT**2 * k**2
    c, _ = fit(ClosureSpec.from_config("s", {"target": "e_m", "form": "series", "inputs": ["kappa"],
                                             "bootstrap": 5}), df)
    np.testing.assert_allclose(dict(c.parameters)["C1"], C1_EXACT, rtol=1e-9)


@pytest.mark.parametrize("order,xrange", [(2, [0.005, 0.05]), (3, [0.005, 0.05]), (2, [1e-4, 1e-2])])
def test_series_recovers_c1_from_integrator(order, xrange):
    """C1 from the integrator's e_m at small kappa, within the stated uncertainty."""
    integ = pytest.importorskip("cohesive.integrator")
    st = Study.from_config("k", {"seed": 5, "restitution": {"size": 128, "ranges": {"X": xrange,
                                                                                  "Y": [1e-6, 1.9e-5]}}})
    df = st.table()
    out = integ.collide_batch(*(df[k].to_numpy() for k in DIMS), partner=True)
    for key in ("e_m", "status"):
        df[key] = out[key]
    c, _ = fit(ClosureSpec.from_config("s", {"target": "e_m", "form": "series", "inputs": ["kappa"],
                                             "order": order, "where": {"kappa": [0, 0.05]},
                                             "bootstrap": 20}), df)
    c1, unc = dict(c.parameters)["C1"], c.metadata["uncertainty"]["C1"]
    assert unc >= c.stderr["C1"]
    assert abs(c1 - C1_EXACT) < unc, (c1, unc, c.metadata["truncation"])
    assert unc < 2e-3  # and the stated uncertainty is informative


# ---------------------------------------------------------------- contract
def closures_of_every_form():
    df = design(n=128)
    df["J_c"] = 3.0 * df.Pi1**0.4 * df.Pi2**0.7 * df.Pi3**-0.2 * df.v0 * df.gamma * df.A**2 * (1 + 0.1 * np.sin(df.Pi1))
    df["e_m"] = 1 - C1_EXACT * df.kappa + 0.7 * df.kappa**2
    df["v_stick"] = df.R_eff / df.A * (df.R_eff * df.E_eff / df.gamma) ** (-1 / 3) * (df.Pi2 ** -0.5)
    specs = {"power": {"target": "J_c", "form": "power", "inputs": ["Pi1", "Pi2", "Pi3"]},
             "poly": {"target": "J_c", "form": "poly", "scale": "momentum", "inputs": ["g", "beta"],
                      "degrees": [2, 3]},
             "exp": {"target": "e_m", "form": "exp", "inputs": ["X", "Y"]},
             "series": {"target": "e_m", "form": "series", "inputs": ["kappa"], "order": 3},
             "vstick": {"target": "v_stick", "form": "power", "inputs": ["Pi1Pi3", "Pi2"]}}
    out = []
    for name, s in specs.items():
        c, _ = fit(ClosureSpec.from_config(name, {**s, "bootstrap": 3}), df, "syn")
        out.append((c, df[df.design == c.metadata["points"]] if c.target != "v_stick" else df[df.design == "impulse"]))
    return out


@pytest.fixture(scope="module")
def fitted():
    return closures_of_every_form()


def test_kernel_equals_predict(fitted):
    for c, pts in fitted:
        ia, fa = c.kernel_arrays()
        assert ia.dtype == np.int64 and fa.dtype == np.float64
        args = [pts[k].to_numpy() for k in DIMS]
        pred = c.predict(*args, on_out_of_range="error")
        ker = np.array([kernel.evaluate(ia, fa, *row) for row in zip(*args)])
        np.testing.assert_allclose(ker, pred, rtol=1e-12, err_msg=c.name)
        assert all(kernel.in_range(ia, fa, *row) for row in zip(*args))


def test_predict_scalar_si_units(fitted):
    c, pts = fitted[0]
    r = pts.iloc[3]
    v = c.predict(*(r[k] for k in DIMS))
    assert isinstance(v, float)
    # target/scale times the scale: J_c in kg m/s
    x = c.input_matrix(*(r[k] for k in DIMS))
    assert v == pytest.approx(c.dimensionless(x)[0] * r.v0 * r.gamma * r.A**2, rel=1e-12)


def test_kernel_inputs_match_groups_and_scaling():
    df = design(n=16)
    for _, r in df[df.design == "impulse"].iterrows():
        args = [r[k] for k in DIMS]
        for name, code in quantities.INPUT_CODES.items():
            assert kernel.input_value(code, *args) == pytest.approx(float(quantities.input_values(name, *args)),
                                                                    rel=1e-13), name
        assert kernel.input_value(5, *args) == pytest.approx(
            scaling.adhesion_parameter(r.R_eff, r.m_eff, r.E_eff, r.gamma, r.v0), rel=1e-12)
        assert kernel.input_value(6, *args) == pytest.approx(
            scaling.damping_parameter(r.R_eff, r.m_eff, r.E_eff, r.A, r.v0), rel=1e-12)
        for name, code in quantities.SCALE_CODES.items():
            assert kernel.scale_value(code, *args) == pytest.approx(float(quantities.scale_values(name, *args)),
                                                                    rel=1e-13), name


def test_out_of_range_warn_error_ignore(fitted):
    c, pts = fitted[0]
    r = pts.iloc[0]
    args = [r[k] for k in DIMS]
    args[5] = r.v0 * 1e-3  # Pi1 x 1000: far outside the fitted range
    with pytest.warns(ClosureRangeWarning, match="Pi1"):
        c.predict(*args)
    with pytest.raises(ClosureRangeError, match="outside its fitted range"):
        c.predict(*args, on_out_of_range="error")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        v = c.predict(*args, on_out_of_range="ignore")
    ia, fa = c.kernel_arrays()
    assert not kernel.in_range(ia, fa, *args)
    assert kernel.evaluate(ia, fa, *args) == pytest.approx(v, rel=1e-12)
    with pytest.raises(ValueError, match="on_out_of_range"):
        c.predict(*args, on_out_of_range="loud")


def test_json_round_trip(fitted, tmp_path):
    for c, _ in fitted:
        p = tmp_path / f"{c.name}.json"
        c.save(p)
        d = Closure.load(p)
        assert d == c and d.metrics == c.metrics and d.stderr == c.stderr
        assert [n for n, _, _ in d.validity] == list(d.inputs)
        assert not list(tmp_path.glob(".tmp-*"))


def test_load_rejects_foreign_json(tmp_path):
    p = tmp_path / "x.json"
    p.write_text('{"schema": "other"}')
    with pytest.raises(ValueError, match="schema"):
        Closure.load(p)


def test_stuck_points_excluded_from_j_fits():
    df = design(n=64)
    df["J_c"] = 2.0 * df.Pi1**0.5 * df.v0 * df.gamma * df.A**2
    df.loc[:9, "status"] = 1
    df.loc[:9, "J_c"] = np.inf
    c, tab = fit(ClosureSpec.from_config("p", {"target": "J_c", "form": "power", "inputs": ["Pi1"],
                                               "bootstrap": 0}), df)
    assert c.metrics["n"] == 54 and not tab.loc[:9, "used"].any()
    assert "not separated (status != 0)" in c.metadata["dropped"]


def _reject_constant(name):
    raise ValueError(f"non-standard JSON constant {name}")


def test_json_is_strict_without_bootstrap(tmp_path):
    """bootstrap: 0 leaves ci95 undefined: written as null (strict JSON), read back as NaN."""
    import json

    df = design(n=64)
    df["J_c"] = 2.0 * df.Pi1**0.5 * df.v0 * df.gamma * df.A**2
    c, _ = fit(ClosureSpec.from_config("p", {"target": "J_c", "form": "power", "inputs": ["Pi1"],
                                             "bootstrap": 0}), df)
    assert math.isnan(c.ci95["C"][0])
    p = tmp_path / "p.json"
    c.save(p)
    d = json.loads(p.read_text(), parse_constant=_reject_constant)
    assert d["ci95"]["C"] == [None, None]
    back = Closure.load(p)
    assert back == c and math.isnan(back.ci95["C"][1])


def test_json_file_describes_itself(fitted, tmp_path):
    """The formula text of the file alone, with its parameters, reproduces predict (power and exp forms)."""
    import json

    for c, pts in fitted:
        p = tmp_path / f"{c.name}.json"
        c.save(p)
        d = json.loads(p.read_text())
        assert set(c.inputs) | {"delta_H", "R_eff", "m_eff", "E_eff", "gamma", "A", "v0"} <= set(d["definitions"])
        assert all(set(v) == {"definition", "unit"} for v in d["definitions"].values())
        assert d["cohesive_version"] and set(d["validity"]) == set(c.inputs)
        if c.form not in ("power", "exp"):
            continue
        r = pts.iloc[5]
        args = [float(r[k]) for k in DIMS]
        lhs, rhs = d["formula"].split("; y = ")
        env = {"exp": math.exp, "sqrt": math.sqrt, **d["parameters"], **dict(zip(DIMS, args)),
               "delta_H": (15 * args[1] * args[5] ** 2 / (16 * args[2] * math.sqrt(args[0]))) ** 0.4}
        env.update({n: float(quantities.input_values(n, *args)) for n in c.inputs})
        scale = eval(lhs.split(" = ")[1].removesuffix(" * y").replace("^", "**"), env)  # noqa: S307 (our own file)
        y = eval(rhs.replace("^", "**"), env)  # noqa: S307
        assert scale * y == pytest.approx(c.predict(*args, on_out_of_range="ignore"), rel=1e-12), c.name


def test_two_input_support_is_tighter_than_the_box(fitted):
    """A Pi-box design covers only part of its (g, beta) box; the occupancy grid of the
    fitted points marks the rest out of range in the Python and the kernel form (issue 11 item 6)."""
    from cohesive.physics.hertz import max_overlap

    c = next(c for c, _ in fitted if c.inputs == ("g", "beta"))
    occ = np.array([[ch == "1" for ch in r] for r in c.support])
    assert occ.shape == (len(c.support),) * 2 and 0.2 < occ.mean() < 0.9, c.support
    i, j = np.argwhere(~occ)[0]
    (_, glo, ghi), (_, blo, bhi) = c.validity
    b = occ.shape[0]
    g = math.exp(math.log(glo) + (i + 0.5) / b * math.log(ghi / glo))
    beta = math.exp(math.log(blo) + (j + 0.5) / b * math.log(bhi / blo))
    # (R*, m*, E*, v0) fixed: g ~ sqrt(gamma) and beta ~ A
    R, m, E, v0 = 1e-3, 1e-5, 1e9, 0.1
    dH = float(max_overlap(R, m, E, v0))
    gamma = (g / (math.sqrt(4 * math.pi / E) * R**0.25 * dH**-0.75)) ** 2
    args = (R, m, E, gamma, beta * dH / v0, v0)
    x = c.input_matrix(*args)
    np.testing.assert_allclose(x[0], [g, beta], rtol=1e-9)
    assert c.out_of_range(x)[0]
    ia, fa = c.kernel_arrays()
    assert not kernel.in_range(ia, fa, *args)
    with pytest.raises(ClosureRangeError):
        c.predict(*args, on_out_of_range="error")
    # a fitted point's cell is occupied (both forms)
    assert c.out_of_range(np.array([[glo, blo]]))[0] == (not occ[0, 0])
