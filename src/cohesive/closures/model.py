"""The fitted-closure contract: :class:`Closure` and its JSON file.

JSON (``results/closures/<study>/<closure>.json``, ``"schema": "cohesive.closure/1"``)::

    name, target, form, scale, inputs, unit
    parameters  {name: value}          stderr {name: value}   ci95 {name: [lo, hi]}
    validity    {input: [min, max]}    (the fitted range)
    poly        {"terms": [[q..]..], "mu": [..], "s": [..]}   (form "poly" only)
    metrics     {n, r2, rms_rel, max_rel, cv_rms_rel, ...}
    metadata    {study, fit_space, points, where, ...}
"""
from __future__ import annotations

import json
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from cohesive.atomic import write_text
from cohesive.closures import forms, quantities

SCHEMA_ID = "cohesive.closure/1"
#: version of the flat-array layout read by :mod:`cohesive.closures.kernel`
LAYOUT_VERSION = 1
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

    # ------------------------------------------------------------------ io
    @property
    def values(self) -> np.ndarray:
        return np.array([v for _, v in self.parameters], dtype=float)

    def to_dict(self) -> dict:
        d = {
            "schema": SCHEMA_ID,
            "name": self.name,
            "target": self.target,
            "unit": quantities.TARGETS[self.target][2],
            "form": self.form,
            "scale": self.scale,
            "inputs": list(self.inputs),
            "parameters": {k: v for k, v in self.parameters},
            "stderr": self.stderr,
            "ci95": self.ci95,
            "validity": {n: [lo, hi] for n, lo, hi in self.validity},
            "metrics": self.metrics,
            "metadata": self.metadata,
        }
        if self.form == "poly":
            d["poly"] = {"terms": [list(t) for t in self.poly_terms], "mu": list(self.poly_mu), "s": list(self.poly_s)}
        return d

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
            stderr=d.get("stderr", {}), ci95=d.get("ci95", {}),
            metrics=d.get("metrics", {}), metadata=d.get("metadata", {}),
        )

    @classmethod
    def load(cls, path) -> "Closure":
        """Read a closure JSON file."""
        with open(path) as fh:
            return cls.from_dict(json.load(fh))

    def save(self, path) -> None:
        """Write the JSON file atomically (temp file in the same directory, then rename)."""
        write_text(path, json.dumps(self.to_dict(), indent=1, allow_nan=True))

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
        """Boolean mask of rows of ``x`` outside the validity range (same tolerance as the kernel)."""
        lo = np.array([v[1] for v in self.validity]) * (1.0 - 1e-12)
        hi = np.array([v[2] for v in self.validity]) * (1.0 + 1e-12)
        return ~np.all((x >= lo) & (x <= hi), axis=1)

    def predict(self, R_eff, m_eff, E_eff, gamma, A, v0, on_out_of_range: str = "warn"):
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

    def kernel_arrays(self):
        """(int64 array, float64 array) for :func:`cohesive.closures.kernel.evaluate` / ``in_range``."""
        n_in = len(self.inputs)
        terms = np.array(self.poly_terms, dtype=np.int64).reshape(-1, n_in) if self.form == "poly" else np.zeros((0, n_in), np.int64)
        iarr = [LAYOUT_VERSION, forms.FORM_CODES[self.form], quantities.SCALE_CODES[self.scale], n_in]
        iarr += [quantities.INPUT_CODES[n] for n in self.inputs]
        iarr += [len(self.parameters), terms.shape[0]] + terms.ravel().tolist()
        mu = list(self.poly_mu) if self.form == "poly" else [0.0] * n_in
        s = list(self.poly_s) if self.form == "poly" else [1.0] * n_in
        farr = list(self.values) + [v[1] for v in self.validity] + [v[2] for v in self.validity] + mu + s
        return np.array(iarr, dtype=np.int64), np.array(farr, dtype=np.float64)


def finite_or_none(x):
    """JSON-friendly float (NaN/inf -> None)."""
    x = float(x)
    return x if math.isfinite(x) else None
