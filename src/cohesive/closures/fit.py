"""Fitting a :class:`ClosureSpec` to simulation points with ``scipy.optimize.least_squares``.

Reported for every fit: parameters, standard errors from the Jacobian
(cov = s^2 (J^T J)^-1, s^2 = sum r^2/(n - p)), 95 % bootstrap intervals,
a stated uncertainty (``metadata["uncertainty"]``: the standard error; for
``series`` the expanded uncertainty 2 sqrt(stderr^2 + trunc^2) with the truncation estimate
max_k |C_j(order + k) - C_j(order)|, k = 1, 2, because on noise-free data the bias of the
truncated series dominates the scatter),
R^2 in the fit space (of ln y for ``log``, of y for ``relative``), RMS and
maximum relative error, k-fold cross-validated RMS relative error, the number
of points and the fitted range of every input (the closure's validity range).

Cross-validation folds: one shuffled split, :func:`kfold` (the folds of
``sklearn.model_selection.KFold(cv_folds, shuffle=True, random_state=seed)``,
written out in numpy), for everything.  For ``poly`` the total degree is chosen
on these folds (:func:`cv_rms_log`: least squares on the standardised log inputs,
mean of the per-fold RMS of ln y; the score of scikit-learn's ``PolynomialFeatures``
+ ``LinearRegression``, which the tests check); the reported ``cv_rms_rel`` refits
the chosen form on the same folds, so for ``poly`` it is slightly optimistic
(the degree choice is not nested).
"""
from __future__ import annotations

import logging

import numpy as np
import pandas as pd
from scipy.optimize import least_squares

from cohesive.closures import forms, quantities, support
from cohesive.closures.model import Closure
from cohesive.closures.spec import ClosureSpec

log = logging.getLogger(__name__)
DIM = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")


def target_values(df: pd.DataFrame, target: str) -> np.ndarray:
    """The SI target of every row (J_eff = m* (e_m - e) v0)."""
    if target == "J_eff":
        return (df["m_eff"] * (df["e_m"] - df["e"]) * df["v0"]).to_numpy(float)
    return df[target].to_numpy(float)


def select(df: pd.DataFrame, spec: ClosureSpec):
    """Rows used by ``spec``: (x [n, d], y dimensionless [n], row mask, reasons dict)."""
    y_si = target_values(df, spec.target)
    dims = [df[k].to_numpy(float) for k in DIM]
    x = np.stack([quantities.input_values(n, *dims) for n in spec.inputs], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        y = y_si / quantities.scale_values(spec.scale, *dims)
    mask = np.ones(len(df), bool)
    reasons = {}

    def drop(name, keep):
        nonlocal mask
        reasons[name] = int((mask & ~keep).sum())
        mask &= keep

    if spec.target != "v_stick" and spec.points != "all":
        drop("other design", (df["design"] == spec.points).to_numpy())
    if spec.target in ("J_c", "J_eff", "e", "t_col"):
        # stuck points (status 1, J_c = inf) are described by the v_stick closure instead
        drop("not separated (status != 0)", (df["status"] == 0).to_numpy())
    elif spec.target == "a_max":
        drop("failed (status < 0)", (df["status"] >= 0).to_numpy())
    for n, lo, hi in spec.where:
        v = quantities.input_values(n, *dims)
        drop(f"outside where.{n}", (v >= lo) & (v <= hi))
    drop("non-finite input", np.all(np.isfinite(x) & (x > 0), axis=1))
    ok = np.isfinite(y) & ((y > 0) if spec.fit_space == "log" else (y != 0))
    drop("non-finite or non-positive target", ok)
    return x, y, mask, reasons


def kfold(n: int, k: int, seed: int) -> list:
    """(train, test) index arrays of the shuffled k-fold split of ``n`` points (k capped at n).

    The split of ``sklearn.model_selection.KFold(k, shuffle=True, random_state=seed)``,
    index for index (tests/test_closures.py checks it against scikit-learn): the
    indices are shuffled by ``numpy.random.RandomState(seed)``, cut into k folds
    whose first ``n % k`` are one longer, and both halves are returned sorted.
    The one split chooses a ``poly`` degree and gives the reported CV error.
    Written out because importing scikit-learn cost ~1 s of CPU in every fit job.
    """
    k = min(k, n)
    order = np.arange(n)
    np.random.RandomState(seed).shuffle(order)
    sizes = np.full(k, n // k)
    sizes[: n % k] += 1
    folds, start = [], 0
    for size in sizes:
        test = np.zeros(n, dtype=bool)
        test[order[start:start + size]] = True
        folds.append((np.flatnonzero(~test), np.flatnonzero(test)))
        start += size
    return folds


def _residual_fn(spec, x, y, extra):
    """(residual, Jacobian) functions in the closure's fit space."""
    if spec.fit_space == "log":
        ly = np.log(y)

        def res(p):
            return np.log(np.maximum(forms.evaluate(spec.form, p, x, **extra), 1e-300)) - ly

        def jac(p):
            return forms.jacobian(spec.form, p, x) / np.maximum(forms.evaluate(spec.form, p, x), 1e-300)[:, None]
    else:
        def res(p):
            return (forms.evaluate(spec.form, p, x, **extra) - y) / y

        def jac(p):
            return forms.jacobian(spec.form, p, x) / y[:, None]
    return res, jac


def _initial(spec, x, y):
    names = forms.parameter_names(spec.form, spec.inputs, spec.order)
    if spec.form == "power":
        p0 = [float(np.exp(np.mean(np.log(y))))] + [0.0] * len(spec.inputs)
    elif spec.form == "exp":
        p0 = [float(np.exp(np.mean(np.log(y)))), 0.0, 0.0]
    else:  # series
        p0 = [1.0 / j for j in range(1, spec.order + 1)]
    init = dict(spec.initial)
    p0 = np.array([init.get(n, v) for n, v in zip(names, p0)], float)
    bd = dict((p, (lo, hi)) for p, lo, hi in spec.bounds)
    lo = np.array([bd.get(n, (-np.inf, np.inf))[0] for n in names])
    hi = np.array([bd.get(n, (-np.inf, np.inf))[1] for n in names])
    if spec.form in ("power", "exp"):
        lo[0] = max(lo[0], 0.0)  # C > 0 so that the log-space residual exists
    # least_squares needs a strictly feasible start
    p0 = np.clip(p0, np.nextafter(lo, np.inf), np.nextafter(hi, -np.inf))
    return names, p0, (lo, hi)


def _fit_nonlinear(spec, x, y, p0=None):
    names, q0, bounds = _initial(spec, x, y)
    fun, jac = _residual_fn(spec, x, y, {})
    res = least_squares(fun, q0 if p0 is None else p0, jac=jac, bounds=bounds,
                        method="trf", x_scale="jac", xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=2000)
    return names, res


def _poly_transform(x):
    lx = np.log(x)
    mu = lx.mean(axis=0)
    s = lx.std(axis=0)
    return mu, np.where(s > 0, s, 1.0)


def cv_rms_log(M, ly, folds) -> float:
    """Mean over ``folds`` of the test RMS of ln y from least squares on the training rows.

    ``M`` is the design matrix (constant column included), ``ly`` = ln y: the score
    scikit-learn's ``cross_val_score(..., scoring="neg_root_mean_squared_error")``
    reports (with the sign flipped) for a linear regression on those columns.
    """
    rms = []
    for tr, te in folds:
        c = np.linalg.lstsq(M[tr], ly[tr], rcond=None)[0]
        rms.append(float(np.sqrt(np.mean((M[te] @ c - ly[te]) ** 2))))
    return float(np.mean(rms))


def choose_degree(spec, x, y):
    """Total degree of ``poly`` minimising the k-fold CV RMS of ln y; returns (degree, {degree: score})."""
    mu, s = _poly_transform(x)
    ly = np.log(y)
    folds = kfold(len(y), spec.cv_folds, spec.seed)
    scores = {}
    for d in spec.degrees:
        terms = forms.poly_terms(len(spec.inputs), d)
        if terms.shape[0] >= len(y) * (1 - 1 / spec.cv_folds):
            continue  # under-determined in a fold
        scores[d] = cv_rms_log(forms.poly_design(x, terms, mu, s), ly, folds)
    if not scores:
        raise ValueError(f"closure {spec.name}: too few points ({len(y)}) for any of degrees {spec.degrees}")
    return min(scores, key=scores.get), scores


def _fit_poly(spec, x, y, degree, mu, s):
    terms = forms.poly_terms(len(spec.inputs), degree)
    M = forms.poly_design(x, terms, mu, s)
    c0 = np.linalg.lstsq(M, np.log(y), rcond=None)[0]
    # linear in c: least_squares with the exact Jacobian, started at the lstsq solution
    res = least_squares(lambda c: M @ c - np.log(y), c0, jac=lambda c: M, method="lm", xtol=1e-14, ftol=1e-14)
    return terms, res


def _refit(spec, x, y, p_hat, poly, rows=None):
    """Parameters refitted on rows ``rows`` of (x, y) (bootstrap, CV).

    For ``poly``, ``poly`` carries the full design matrix, so resamples only index it.
    """
    rows = slice(None) if rows is None else rows
    if spec.form == "poly":
        M = poly[3]
        return np.linalg.lstsq(M[rows], np.log(y[rows]), rcond=None)[0]
    return _fit_nonlinear(spec, x[rows], y[rows], p0=p_hat)[1].x


def _stderr(res, n):
    J = res.jac
    p = J.shape[1]
    if n <= p:
        return np.full(p, np.nan)
    s2 = 2.0 * res.cost / (n - p)
    cov = np.linalg.pinv(J.T @ J) * s2
    return np.sqrt(np.clip(np.diag(cov), 0.0, None))


def metrics(y, pred, fit_space):
    """n, r2 (fit space), rms_rel, max_rel, median_rel of ``pred`` against ``y``."""
    rel = (pred - y) / y
    a, b = (np.log(y), np.log(pred)) if fit_space == "log" else (y, pred)
    ss = np.sum((a - a.mean()) ** 2)
    return {"n": int(y.size), "r2": float(1.0 - np.sum((b - a) ** 2) / ss) if ss > 0 else float("nan"),
            "rms_rel": float(np.sqrt(np.mean(rel**2))), "max_rel": float(np.max(np.abs(rel))),
            "median_rel": float(np.median(np.abs(rel)))}


def _series_uncertainty(spec, xs, ys, p_hat, se):
    """(expanded uncertainty, truncation bias) of a ``series`` fit's parameters.

    Noise-free integrator data: the Jacobian error only measures scatter,
    the bias is the truncated terms.  Estimated by refitting with one and
    two terms more (the larger shift: one term more alone still carries its
    own, same-sign bias); uncertainty 2 sqrt(se^2 + bias^2) (coverage factor 2).
    """
    from dataclasses import replace

    trunc = np.zeros_like(p_hat)
    for extra_terms in (1, 2):
        nxt = _fit_nonlinear(replace(spec, order=spec.order + extra_terms, initial=(), bounds=()), xs, ys)[1].x
        trunc = np.maximum(trunc, np.abs(nxt[: p_hat.size] - p_hat))
    return 2.0 * np.sqrt(se**2 + trunc**2), trunc


def _bootstrap_ci(spec, xs, ys, p_hat, poly):
    """95 % percentile bootstrap interval of the parameters, shape (2, n_par); NaN without resamples."""
    n = ys.size
    rng = np.random.default_rng(spec.seed)
    boots = []
    for _ in range(spec.bootstrap):
        idx = rng.integers(0, n, n)
        boots.append(_refit(spec, xs, ys, p_hat, poly, idx))
    return np.percentile(np.array(boots), [2.5, 97.5], axis=0) if boots else np.full((2, p_hat.size), np.nan)


def _parity_table(df, mask, y, pred, cv):
    """Per-point table (``point``, ``used``, ``y_sim``, ``y_fit``, ``y_cv``) for parity plots."""
    table = pd.DataFrame({"point": df["point"].to_numpy() if "point" in df else np.arange(len(df)),
                          "used": mask, "y_sim": y})
    table["y_fit"] = np.nan
    table["y_cv"] = np.nan
    table.loc[mask, "y_fit"] = pred
    table.loc[mask, "y_cv"] = cv
    return table


def fit(spec: ClosureSpec, df: pd.DataFrame, study: str = "", metadata: dict | None = None):
    """Fit ``spec`` to the simulation table ``df``.

    Parameters
    ----------
    spec : ClosureSpec
    df : pandas.DataFrame
        ``points`` table (or the ``thresholds`` table for v_stick) with the
        dimensional inputs, outputs and ``status`` / ``design`` columns.
    study : str
    metadata : dict, optional
        Extra provenance stored in the closure file.

    Returns
    -------
    (Closure, pandas.DataFrame)
        The closure and a per-point table (``point``, ``used``, ``y_sim``,
        ``y_fit``, ``y_cv``; dimensionless) for parity plots.
    """
    x, y, mask, reasons = select(df, spec)
    xs, ys = x[mask], y[mask]
    n = ys.size
    log.info("closure %s on %s: %d of %d points used; dropped %s", spec.name, study, n, len(df), reasons)
    if n < 3:
        raise ValueError(f"closure {spec.name} on study {study}: only {n} usable points (dropped: {reasons})")
    info = {"dropped": reasons}
    poly = None
    if spec.form == "poly":
        degree, scores = choose_degree(spec, xs, ys)
        mu, s = _poly_transform(xs)
        terms, res = _fit_poly(spec, xs, ys, degree, mu, s)
        poly = (terms, mu, s, forms.poly_design(xs, terms, mu, s))
        names = forms.parameter_names("poly", spec.inputs, terms=terms)
        info.update(degree=int(degree), cv_rms_log_by_degree={str(k): v for k, v in scores.items()})
        extra = {"terms": terms, "mu": mu, "s": s}
    else:
        names, res = _fit_nonlinear(spec, xs, ys)
        info.update(optimizer_status=int(res.status), optimizer_message=str(res.message))
        extra = {}
    p_hat = res.x
    se = _stderr(res, n)
    unc = se.copy()
    if spec.form == "series":
        unc, trunc = _series_uncertainty(spec, xs, ys, p_hat, se)
        info["truncation"] = dict(zip(names, map(float, trunc)))
    pred = forms.evaluate(spec.form, p_hat, xs, **extra)
    ci = _bootstrap_ci(spec, xs, ys, p_hat, poly)
    cv = np.empty(n)
    for tr, te in kfold(n, spec.cv_folds, spec.seed):
        cv[te] = forms.evaluate(spec.form, _refit(spec, xs, ys, p_hat, poly, tr), xs[te], **extra)
    m = metrics(ys, pred, spec.fit_space)
    m["cv_rms_rel"] = float(np.sqrt(np.mean(((cv - ys) / ys) ** 2)))
    m["cv_max_rel"] = float(np.max(np.abs((cv - ys) / ys)))

    validity = tuple((nm, float(xs[:, j].min()), float(xs[:, j].max())) for j, nm in enumerate(spec.inputs))
    occupied = (support.occupancy(xs, [v[1] for v in validity], [v[2] for v in validity])
                if len(spec.inputs) == 2 else ())
    meta = {"study": study, "fit_space": spec.fit_space, "points": spec.points,
            "where": {k: [lo, hi] for k, lo, hi in spec.where},
            "uncertainty": dict(zip(names, map(float, unc))), **info, **(metadata or {})}
    closure = Closure(
        name=spec.name, target=spec.target, form=spec.form, scale=spec.scale, inputs=spec.inputs,
        parameters=tuple(zip(names, map(float, p_hat))), validity=validity,
        poly_terms=tuple(tuple(int(q) for q in t) for t in poly[0]) if poly else (),
        poly_mu=tuple(map(float, poly[1])) if poly else (), poly_s=tuple(map(float, poly[2])) if poly else (),
        support=occupied,
        stderr=dict(zip(names, map(float, se))),
        ci95={k: [float(a), float(b)] for k, a, b in zip(names, ci[0], ci[1])},
        metrics=m, metadata=meta,
    )
    table = _parity_table(df, mask, y, pred, cv)
    return closure, table
