"""A closure declaration from the config (``closures.<name>``), checked with messages naming the key."""
from __future__ import annotations

import math
from dataclasses import dataclass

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

    The field defaults are the defaults of ``from_config`` (and equal the
    config schema's, tests/test_config_docs.py).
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
    order: int = 2
    degrees: tuple = (1, 2, 3, 4)
    cv_folds: int = 5
    bootstrap: int = 100
    seed: int = 0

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
        order = int(cfg.get("order", _default("order")))
        if order < 1:
            raise ClosureConfigError(f"{key}.order = {order}; allowed: >= 1")
        degrees = tuple(cfg.get("degrees", _default("degrees")))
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
        cv_folds = int(cfg.get("cv_folds", _default("cv_folds")))
        if cv_folds < 2:
            raise ClosureConfigError(f"{key}.cv_folds = {cv_folds}; allowed: >= 2")
        boot = int(cfg.get("bootstrap", _default("bootstrap")))
        if boot < 0:
            raise ClosureConfigError(f"{key}.bootstrap = {boot}; allowed: >= 0")
        return cls(name, target, form, inputs, scale, fit_space, points, tuple(where), tuple(initial),
                   tuple(bounds), order, degrees, cv_folds, boot, int(cfg.get("seed", _default("seed"))))


def _default(field: str):
    """The dataclass default of a ClosureSpec field: the only copy in Python of the settings' defaults
    (the config schema states the same values; tests/test_config_docs.py keeps them equal)."""
    return ClosureSpec.__dataclass_fields__[field].default


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _pair(key, v):
    if not (isinstance(v, (list, tuple)) and len(v) == 2 and all(_finite(u) for u in v)):
        raise ClosureConfigError(f"{key} = {v!r}; allowed: [low, high], two finite numbers")
    lo, hi = float(v[0]), float(v[1])
    if not lo < hi:
        raise ClosureConfigError(f"{key} = {v!r}: inverted or empty range, need low < high")
    return lo, hi
