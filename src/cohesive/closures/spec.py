"""A closure declaration from the config (``closures.<name>``), checked with messages naming the key."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cache

from cohesive.closures import forms, quantities

FIT_SPACES = ("log", "relative")
POINT_SETS = ("impulse", "restitution", "all")


class ClosureConfigError(ValueError):
    """An inconsistent closure declaration."""


@dataclass(frozen=True)
class ClosureSpec:
    """What to fit: target, form, inputs and fit settings.

    Attributes
    ----------
    name, target, form, scale : str
    inputs : tuple of str
    fit_space : {"log", "relative"}
        Residuals ln(model) - ln(data) or (model - data)/data.
    points : {"impulse", "restitution", "all"}
        Design points used (v_stick always uses the sticking-threshold table).
    where : tuple of (input, low, high)
        Extra restriction of the fitted points, e.g. small kappa for ``series``.
    initial, bounds : tuple of (param, value) / (param, low, high)
    order : int
        Number of terms of ``series``.
    degrees : tuple of int
        Candidate total degrees of ``poly`` (chosen by cross-validation).
    cv_folds, bootstrap, seed : int

    The defaults of order, degrees, cv_folds, bootstrap and seed are the
    config schema's (``closures.<name>.*.default`` in
    ``cohesive/schemas/config.schema.yaml``, :func:`schema_default`), read
    when first needed; the conditional defaults of scale, fit_space and points
    (by target and form) are :meth:`from_config`'s, stated in the schema's
    descriptions.
    """

    name: str
    target: str
    form: str
    inputs: tuple
    scale: str
    fit_space: str
    points: str
    where: tuple = ()
    initial: tuple = ()
    bounds: tuple = ()
    order: int = field(default_factory=lambda: schema_default("order"))
    degrees: tuple = field(default_factory=lambda: schema_default("degrees"))
    cv_folds: int = field(default_factory=lambda: schema_default("cv_folds"))
    bootstrap: int = field(default_factory=lambda: schema_default("bootstrap"))
    seed: int = field(default_factory=lambda: schema_default("seed"))

    @classmethod
    def from_config(cls, name: str, cfg: dict) -> "ClosureSpec":
        key = f"closures.{name}"
        target = cfg.get("target")
        if target not in quantities.TARGETS:
            raise ClosureConfigError(f"{key}.target = {target!r} is unknown; allowed: {sorted(quantities.TARGETS)}")
        form = cfg.get("form")
        if form not in forms.FORMS:
            raise ClosureConfigError(f"{key}.form = {form!r} is unknown; allowed: {forms.FORMS}")
        inputs = tuple(cfg.get("inputs", ()))
        for n in inputs:
            if n not in quantities.INPUT_CODES:
                raise ClosureConfigError(f"{key}.inputs: {n!r} is unknown; allowed: {quantities.INPUTS}")
        if len(set(inputs)) != len(inputs) or not inputs:
            raise ClosureConfigError(f"{key}.inputs = {list(inputs)} must be a non-empty list without repeats")
        if form == "exp" and len(inputs) != 2:
            raise ClosureConfigError(f"{key}.inputs: form 'exp' needs exactly 2 inputs (C exp(k x1) x2^p)")
        if form == "series" and len(inputs) != 1:
            raise ClosureConfigError(f"{key}.inputs: form 'series' needs exactly 1 input (kappa)")
        if target == "v_stick" and not set(inputs) <= set(quantities.V0_FREE_INPUTS):
            raise ClosureConfigError(f"{key}.inputs: v_stick does not depend on v0; allowed inputs "
                                     f"{quantities.V0_FREE_INPUTS}")
        allowed, default_scale, _ = quantities.TARGETS[target]
        scale = cfg.get("scale", default_scale)
        if scale not in allowed:
            raise ClosureConfigError(f"{key}.scale = {scale!r} is not allowed for target {target}; allowed: {allowed}")
        fit_space = cfg.get("fit_space", "relative" if form == "series" else "log")
        if fit_space not in FIT_SPACES:
            raise ClosureConfigError(f"{key}.fit_space = {fit_space!r}; allowed: {FIT_SPACES}")
        if form == "poly" and fit_space != "log":
            raise ClosureConfigError(f"{key}.fit_space: form 'poly' is a polynomial in log space; use 'log'")
        points = cfg.get("points", "restitution" if target == "e_m" else "impulse")
        if points not in POINT_SETS:
            raise ClosureConfigError(f"{key}.points = {points!r}; allowed: {POINT_SETS}")
        order = int(cfg.get("order", schema_default("order")))
        if order < 1:
            raise ClosureConfigError(f"{key}.order = {order}; allowed: >= 1")
        degrees = tuple(cfg.get("degrees", schema_default("degrees")))
        if not degrees or any((not isinstance(d, int)) or d < 0 for d in degrees):
            raise ClosureConfigError(f"{key}.degrees = {list(degrees)}; allowed: non-empty list of integers >= 0")
        where = []
        for n, rng in cfg.get("where", {}).items():
            if n not in quantities.INPUT_CODES:
                raise ClosureConfigError(f"{key}.where.{n} is unknown; allowed: {quantities.INPUTS}")
            lo, hi = _pair(f"{key}.where.{n}", rng)
            where.append((n, lo, hi))
        names = None if form == "poly" else forms.parameter_names(form, inputs, order)
        initial, bounds = [], []
        for kind, store in (("initial", initial), ("bounds", bounds)):
            for p, v in cfg.get(kind, {}).items():
                if names is None or p not in names:
                    raise ClosureConfigError(f"{key}.{kind}.{p} is not a parameter of form {form!r}; "
                                             f"allowed: {names}")
                if kind == "initial":
                    if not _finite(v):
                        raise ClosureConfigError(f"{key}.initial.{p} = {v!r}; allowed: a finite number")
                    store.append((p, float(v)))
                else:
                    lo, hi = v
                    if not (_finite(lo) or lo in ("-inf", float("-inf"))) or not (_finite(hi) or hi in ("inf", float("inf"))):
                        raise ClosureConfigError(f"{key}.bounds.{p} = {v!r}; allowed: [low, high]")
                    lo, hi = float(lo), float(hi)
                    if not lo < hi:
                        raise ClosureConfigError(f"{key}.bounds.{p} = {v!r}: inverted bounds, need low < high")
                    store.append((p, lo, hi))
        bd = {p: (lo, hi) for p, lo, hi in bounds}
        for p, v in initial:
            if p in bd and not bd[p][0] <= v <= bd[p][1]:
                raise ClosureConfigError(f"{key}.initial.{p} = {v} lies outside bounds.{p} = {list(bd[p])}")
        cv_folds = int(cfg.get("cv_folds", schema_default("cv_folds")))
        if cv_folds < 2:
            raise ClosureConfigError(f"{key}.cv_folds = {cv_folds}; allowed: >= 2")
        boot = int(cfg.get("bootstrap", schema_default("bootstrap")))
        if boot < 0:
            raise ClosureConfigError(f"{key}.bootstrap = {boot}; allowed: >= 0")
        return cls(name, target, form, inputs, scale, fit_space, points, tuple(where), tuple(initial),
                   tuple(bounds), order, degrees, cv_folds, boot, int(cfg.get("seed", schema_default("seed"))))


def schema_default(key: str):
    """The config schema's default of ``closures.<name>.<key>`` (a list there is a tuple here).

    The schema ships with the package (``cohesive/schemas/config.schema.yaml``;
    ``workflow/schemas/`` links to it for Snakemake's ``validate``) and is the
    only place the defaults are written.
    """
    value = _closure_defaults()[key]
    return tuple(value) if isinstance(value, list) else value


@cache
def _closure_defaults() -> dict:
    """{key: default} of a closure declaration, from the packaged config schema (parsed once)."""
    from importlib.resources import files

    import yaml

    text = (files("cohesive") / "schemas" / "config.schema.yaml").read_text(encoding="utf-8")
    schema = yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    props = schema["properties"]["closures"]["additionalProperties"]["properties"]
    return {k: v["default"] for k, v in props.items() if "default" in v}


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _pair(key, v):
    if not (isinstance(v, (list, tuple)) and len(v) == 2 and all(_finite(u) for u in v)):
        raise ClosureConfigError(f"{key} = {v!r}; allowed: [low, high], two finite numbers")
    lo, hi = float(v[0]), float(v[1])
    if not lo < hi:
        raise ClosureConfigError(f"{key} = {v!r}: inverted or empty range, need low < high")
    return lo, hi
