"""Closure forms: parameter names and their numpy evaluation on an input matrix.

All forms act on ``x`` of shape (n, d), the closure's inputs in order, and
return the dimensionless target (``target/scale``, see
:mod:`cohesive.closures.quantities`):

* ``power``  y = C prod_i x_i^p_i              (Eq. 34 form; parameters C, p_<input>)
* ``exp``    y = C exp(k x_1) x_2^p            (Eq. 37 form; parameters C, k, p)
* ``series`` y = 1 + sum_j (-1)^j C_j x_1^j    (viscoelastic series in kappa; C1..C_order)
* ``poly``   y = exp(sum_t c_t prod_i z_i^q_ti), z_i = (ln x_i - mu_i)/s_i
             (a polynomial in the log inputs; terms q and centring mu, s are
             stored with the closure so the numba kernel can evaluate it)
"""
from __future__ import annotations

import itertools

import numpy as np

FORMS = ("power", "exp", "series", "poly")
FORM_CODES = {n: i for i, n in enumerate(FORMS)}


def parameter_names(form: str, inputs, order: int = 2, terms=None) -> list:
    """Names of the parameters of ``form`` with ``inputs``."""
    if form == "power":
        return ["C"] + [f"p_{n}" for n in inputs]
    if form == "exp":
        return ["C", "k", "p"]
    if form == "series":
        return [f"C{j}" for j in range(1, order + 1)]
    if form == "poly":
        return ["c[" + " ".join(f"{n}^{q}" for n, q in zip(inputs, t) if q) + "]" if any(t) else "c[1]"
                for t in terms]
    raise ValueError(f"form {form!r} is unknown; allowed: {FORMS}")


def formula(form: str, inputs, n_params: int = 0) -> str:
    """The dimensionless form as text, y = f(inputs), with the parameter names of :func:`parameter_names`."""
    if form == "power":
        return "y = C * " + " * ".join(f"{n}^p_{n}" for n in inputs)
    if form == "exp":
        return f"y = C * exp(k * {inputs[0]}) * {inputs[1]}^p"
    if form == "series":
        return f"y = 1 + sum_(j=1..{n_params}) (-1)^j C<j> {inputs[0]}^j"
    if form == "poly":
        z = ", ".join(f"z_{i + 1} = (ln {n} - mu[{i}])/s[{i}]" for i, n in enumerate(inputs))
        return (f"y = exp(sum_t c_t * prod_i z_i^q[t][i]), {z}; q = poly.terms, mu = poly.mu, s = poly.s, "
                "c_t = the parameters in the order of poly.terms")
    raise ValueError(f"form {form!r} is unknown; allowed: {FORMS}")


def poly_terms(d: int, degree: int) -> np.ndarray:
    """Exponent rows (total degree <= ``degree``) of a polynomial in ``d`` variables, shape (n_terms, d)."""
    rows = [t for k in range(degree + 1) for t in itertools.product(range(k + 1), repeat=d) if sum(t) == k]
    return np.array(rows, dtype=np.int64).reshape(-1, d)


def poly_design(x: np.ndarray, terms: np.ndarray, mu: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Matrix of the polynomial terms at z = (ln x - mu)/s, shape (n, n_terms)."""
    z = (np.log(x) - mu) / s
    return np.stack([np.prod(z**t, axis=1) for t in terms], axis=1)


def evaluate(form: str, params: np.ndarray, x: np.ndarray, *, terms=None, mu=None, s=None) -> np.ndarray:
    """Dimensionless target of ``form`` with ``params`` at inputs ``x`` (n, d)."""
    p = np.asarray(params, dtype=float)
    x = np.atleast_2d(np.asarray(x, dtype=float))
    if form == "power":
        return p[0] * np.prod(x ** p[1:], axis=1)
    if form == "exp":
        return p[0] * np.exp(p[1] * x[:, 0]) * x[:, 1] ** p[2]
    if form == "series":
        k = x[:, 0]
        return 1.0 + sum((-1.0) ** (j + 1) * p[j] * k ** (j + 1) for j in range(p.size))
    if form == "poly":
        return np.exp(poly_design(x, terms, mu, s) @ p)
    raise ValueError(f"form {form!r} is unknown; allowed: {FORMS}")


def jacobian(form: str, params: np.ndarray, x: np.ndarray) -> np.ndarray:
    """d model/d params for the nonlinear forms, shape (n, n_params) (analytic: faster, exact)."""
    p = np.asarray(params, dtype=float)
    x = np.atleast_2d(np.asarray(x, dtype=float))
    y = evaluate(form, p, x)
    if form == "power":
        # d ln y/dC = 1/C, d ln y/dp_i = ln x_i
        return y[:, None] * np.column_stack([np.full(len(x), 1.0 / p[0]), np.log(x)])
    if form == "exp":
        return y[:, None] * np.column_stack([np.full(len(x), 1.0 / p[0]), x[:, 0], np.log(x[:, 1])])
    if form == "series":
        k = x[:, 0]
        return np.column_stack([(-1.0) ** (j + 1) * k ** (j + 1) for j in range(p.size)])
    raise ValueError(f"no analytic Jacobian for form {form!r}")
