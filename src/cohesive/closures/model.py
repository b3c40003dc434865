"""The fitted-closure contract: :class:`Closure` and its JSON file.

JSON (``results/closures/<study>/<closure>.json``, ``"schema": "cohesive.closure/1"``)::

    name, target, form, scale, inputs, unit
    formula     text: "<target> [unit] = <scale> * y" and y = f(inputs) with the parameter names
    definitions {name: {"definition": text, "unit": text}} for every input, delta_H and R*, m*, E*, gamma, A, v0
    parameters  {name: value}          stderr {name: value}   ci95 {name: [lo, hi]}
    validity    {input: [min, max]}    (the fitted range)
    support     {"grid": "log_occupancy", "rows": [..]}   (two-input closures: occupied cells
                                        of the fitted points, :mod:`cohesive.closures.support`)
    poly        {"terms": [[q..]..], "mu": [..], "s": [..]}   (form "poly" only)
    metrics     {n, r2, rms_rel, max_rel, cv_rms_rel, ...}
    options     {dissipation, break_point, method} of the simulations it was fitted to
    metadata    {study, fit_space, points, where, ...}
    cohesive_version

Strict JSON (RFC 8259): a value that is not a finite number (a standard error
with too few points, ci95 without bootstrap) is written ``null`` and read back
as NaN.  ``formula``, ``definitions`` and ``cohesive_version`` are written
for a reader of the file and ignored on reading.
"""
from __future__ import annotations

import json
import math
import os
import warnings
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from cohesive.atomic import strict_json, write_json
from cohesive.closures import forms, layout, quantities, support as _support
from cohesive.closures.layout import LAYOUT_VERSION  # noqa: F401  (re-exported)

SCHEMA_ID = "cohesive.closure/1"
OUT_OF_RANGE = ("warn", "error", "ignore")


class ClosureRangeWarning(UserWarning):
    """A closure evaluated outside the range it was fitted on."""


class ClosureRangeError(ValueError):
    """A closure evaluated outside its fitted range with ``on_out_of_range="error"``."""


@dataclass(frozen=True)
class Closure:
    """A fitted closure for one target.

    Attributes
    ----------
    name : str
    target : str
        One of ``quantities.TARGETS`` (J_c, J_eff, e, e_m, t_col, a_max, v_stick).
    form : str
        One of ``forms.FORMS``.
    scale : str
        Normalisation of the target (``quantities.SCALES``).
    inputs : tuple of str
    parameters : tuple of (str, float)
    validity : tuple of (str, float, float)
        (input, min, max) of the fitted data.
    support : tuple of str
        Occupancy grid of the fitted points over the log validity box (two
        inputs only; :mod:`cohesive.closures.support`); () for none.
    poly_terms, poly_mu, poly_s : tuple
        Polynomial exponents and log-input centring ("poly" form only).
    stderr, ci95, metrics, metadata : dict
        Informational; not used for evaluation.
    """

    name: str
    target: str
    form: str
    scale: str
    inputs: tuple
    parameters: tuple
    validity: tuple
    poly_terms: tuple = ()
    poly_mu: tuple = ()
    poly_s: tuple = ()
    support: tuple = ()
    stderr: dict = field(default_factory=dict, compare=False, hash=False)
    ci95: dict = field(default_factory=dict, compare=False, hash=False)
    metrics: dict = field(default_factory=dict, compare=False, hash=False)
    metadata: dict = field(default_factory=dict, compare=False, hash=False)

    def __post_init__(self):
        if self.target not in quantities.TARGETS:
            raise ValueError(f"target {self.target!r} is unknown; allowed: {sorted(quantities.TARGETS)}")
        if self.form not in forms.FORMS:
            raise ValueError(f"form {self.form!r} is unknown; allowed: {forms.FORMS}")
        if self.scale not in quantities.TARGETS[self.target][0]:
            raise ValueError(f"scale {self.scale!r} is not allowed for {self.target}")
        for n in self.inputs:
            if n not in quantities.INPUT_CODES:
                raise ValueError(f"input {n!r} is unknown; allowed: {quantities.INPUTS}")
        if [v[0] for v in self.validity] != list(self.inputs):
            raise ValueError("validity must list the inputs in order")
        if self.support:
            b = len(self.support)
            if len(self.inputs) != 2 or any(len(r) != b or set(r) - {"0", "1"} for r in self.support):
                raise ValueError("support must be a square grid of '0'/'1' rows for a two-input closure")

    # ------------------------------------------------------------------ io
    @property
    def values(self) -> np.ndarray:
        return np.array([v for _, v in self.parameters], dtype=float)

    def formula(self) -> str:
        """The closure as text: ``<target> [unit] = <scale> * y; y = f(inputs)``."""
        unit = quantities.TARGETS[self.target][2]
        return (f"{self.target} [{unit}] = ({quantities.SCALE_FORMULAS[self.scale]}) * y; "
                + forms.formula(self.form, self.inputs, len(self.parameters)))

    def to_dict(self) -> dict:
        """The JSON object of the file (strict: non-finite numbers as ``None``)."""
        from cohesive import __version__

        names = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0", "delta_H") + tuple(self.inputs)
        d = {
            "schema": SCHEMA_ID,
            "name": self.name,
            "target": self.target,
            "unit": quantities.TARGETS[self.target][2],
            "form": self.form,
            "scale": self.scale,
            "inputs": list(self.inputs),
            "formula": self.formula(),
            "definitions": {n: dict(zip(("definition", "unit"), quantities.DEFINITIONS[n])) for n in names},
            "parameters": {k: v for k, v in self.parameters},
            "stderr": self.stderr,
            "ci95": self.ci95,
            "validity": {n: [lo, hi] for n, lo, hi in self.validity},
            "metrics": self.metrics,
            "options": self.metadata.get("options", {}),
            "metadata": self.metadata,
            "cohesive_version": __version__,
        }
        if self.form == "poly":
            d["poly"] = {"terms": [list(t) for t in self.poly_terms], "mu": list(self.poly_mu), "s": list(self.poly_s)}
        if self.support:
            d["support"] = {"grid": _support.GRID, "rows": list(self.support)}
        return strict_json(d)

    @classmethod
    def from_dict(cls, d: dict) -> "Closure":
        if d.get("schema") != SCHEMA_ID:
            raise ValueError(f"not a closure file: schema = {d.get('schema')!r}, expected {SCHEMA_ID!r}")
        poly = d.get("poly", {})
        return cls(
            name=d["name"], target=d["target"], form=d["form"], scale=d["scale"],
            inputs=tuple(d["inputs"]),
            parameters=tuple((k, float(v)) for k, v in d["parameters"].items()),
            validity=tuple((n, float(d["validity"][n][0]), float(d["validity"][n][1])) for n in d["inputs"]),
            poly_terms=tuple(tuple(int(q) for q in t) for t in poly.get("terms", ())),
            poly_mu=tuple(float(v) for v in poly.get("mu", ())),
            poly_s=tuple(float(v) for v in poly.get("s", ())),
            support=tuple(d.get("support", {}).get("rows", ())),
            stderr=_none_to_nan(d.get("stderr", {})), ci95=_none_to_nan(d.get("ci95", {})),
            metrics=_none_to_nan(d.get("metrics", {})), metadata=_none_to_nan(d.get("metadata", {})),
        )

    @classmethod
    def load(cls, path: str | os.PathLike) -> "Closure":
        """Read a closure JSON file."""
        with open(path) as fh:
            return cls.from_dict(json.load(fh))

    def save(self, path: str | os.PathLike) -> None:
        """Write the JSON file atomically (temp file in the same directory, then rename)."""
        write_json(path, self.to_dict(), indent=1)

    # ------------------------------------------------------------ evaluate
    def input_matrix(self, R_eff, m_eff, E_eff, gamma, A, v0) -> np.ndarray:
        """Inputs at the given points, shape (n, n_inputs)."""
        cols = [np.ravel(quantities.input_values(n, R_eff, m_eff, E_eff, gamma, A, v0)) for n in self.inputs]
        n = max(c.size for c in cols)
        return np.stack([np.broadcast_to(c, (n,)) for c in cols], axis=1)

    def dimensionless(self, x: np.ndarray) -> np.ndarray:
        """target/scale at inputs ``x`` (n, n_inputs); no range check."""
        return forms.evaluate(self.form, self.values, x, terms=np.array(self.poly_terms, dtype=np.int64),
                              mu=np.array(self.poly_mu), s=np.array(self.poly_s))

    def out_of_range(self, x: np.ndarray) -> np.ndarray:
        """Boolean mask of rows of ``x`` outside the fitted region (same test as the kernel).

        Outside the validity box (relative tolerance 1e-12), or in an empty
        cell of the support grid where the closure has one.
        """
        lo = np.array([v[1] for v in self.validity])
        hi = np.array([v[2] for v in self.validity])
        out = ~np.all((x >= lo * (1.0 - 1e-12)) & (x <= hi * (1.0 + 1e-12)), axis=1)
        if self.support:
            out |= ~_support.inside(x, lo, hi, self.support)
        return out

    def predict(self, R_eff: ArrayLike, m_eff: ArrayLike, E_eff: ArrayLike, gamma: ArrayLike, A: ArrayLike,
                v0: ArrayLike, on_out_of_range: str = "warn") -> float | np.ndarray:
        """The target in SI units (J_c, J_eff [kg m/s], t_col [s], a_max [m], v_stick [m/s], e, e_m [-]).

        Parameters
        ----------
        R_eff : float or array, R* [m]
        m_eff : float or array, m* [kg]
        E_eff : float or array, E* [Pa]
        gamma : float or array, surface energy per surface [J/m^2]
        A : float or array, viscoelastic constant [s]
        v0 : float or array, normal approach speed [m/s] (unused by v_stick closures)
        on_out_of_range : {"warn", "error", "ignore"}
            Outside the fitted range: emit :class:`ClosureRangeWarning`,
            raise :class:`ClosureRangeError`, or stay silent.

        Returns
        -------
        float or numpy.ndarray
        """
        if on_out_of_range not in OUT_OF_RANGE:
            raise ValueError(f"on_out_of_range = {on_out_of_range!r}; allowed: {OUT_OF_RANGE}")
        args = (R_eff, m_eff, E_eff, gamma, A, v0)
        shape = np.broadcast(*[np.asarray(a) for a in args]).shape
        x = self.input_matrix(*args)
        bad = self.out_of_range(x)
        if bad.any() and on_out_of_range != "ignore":
            i = int(np.flatnonzero(bad)[0])
            desc = ", ".join(f"{n} = {x[i, j]:.4g} (fitted {lo:.4g}..{hi:.4g})"
                             for j, (n, lo, hi) in enumerate(self.validity))
            msg = (f"closure {self.name!r} ({self.target}) evaluated outside its fitted range at "
                   f"{int(bad.sum())} of {bad.size} points; first: {desc}")
            if on_out_of_range == "error":
                raise ClosureRangeError(msg)
            warnings.warn(msg, ClosureRangeWarning, stacklevel=2)
        y = self.dimensionless(x) * np.ravel(np.broadcast_to(quantities.scale_values(self.scale, *args), shape))
        return float(y[0]) if shape == () else y.reshape(shape)

    def kernel_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(int64 array, float64 array) for :func:`cohesive.closures.kernel.evaluate` / ``in_range``.

        Positions: :mod:`cohesive.closures.layout`.
        """
        n_in, n_par = len(self.inputs), len(self.parameters)
        terms = np.array(self.poly_terms, dtype=np.int64).reshape(-1, n_in) if self.form == "poly" else np.zeros((0, n_in), np.int64)
        flags = _support.as_flags(self.support)
        iarr = np.zeros(layout.int_size(n_in, terms.shape[0], len(flags)), dtype=np.int64)
        iarr[layout.I_VERSION] = layout.LAYOUT_VERSION
        iarr[layout.I_FORM] = forms.FORM_CODES[self.form]
        iarr[layout.I_SCALE] = quantities.SCALE_CODES[self.scale]
        iarr[layout.I_N_IN] = n_in
        iarr[layout.I_CODES:layout.I_CODES + n_in] = [quantities.INPUT_CODES[n] for n in self.inputs]
        iarr[layout.i_n_par(n_in)] = n_par
        iarr[layout.i_n_terms(n_in)] = terms.shape[0]
        iarr[layout.i_terms(n_in):layout.i_n_bins(n_in, terms.shape[0])] = terms.ravel()
        iarr[layout.i_n_bins(n_in, terms.shape[0])] = len(self.support)
        iarr[layout.i_occupancy(n_in, terms.shape[0]):] = flags
        farr = np.zeros(layout.float_size(n_par, n_in), dtype=np.float64)
        farr[:n_par] = self.values
        for start, vals in ((layout.f_lo(n_par, n_in), [v[1] for v in self.validity]),
                            (layout.f_hi(n_par, n_in), [v[2] for v in self.validity]),
                            (layout.f_mu(n_par, n_in), list(self.poly_mu) if self.form == "poly" else [0.0] * n_in),
                            (layout.f_s(n_par, n_in), list(self.poly_s) if self.form == "poly" else [1.0] * n_in)):
            farr[start:start + n_in] = vals
        return iarr, farr


def _none_to_nan(obj):
    """Inverse of :func:`strict_json` for the informational numeric blocks: ``None`` -> NaN."""
    if isinstance(obj, dict):
        return {k: _none_to_nan(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_none_to_nan(v) for v in obj]
    return math.nan if obj is None else obj
