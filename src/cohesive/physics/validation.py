"""Checks of physical inputs.

Every check raises :class:`InputError` (a :class:`ValueError`) whose message
names the parameter, the offending value and the allowed range, so that a bad
config key or CSV cell can be found without reading code.
"""
from __future__ import annotations

import math

import numpy as np


class InputError(ValueError):
    """A physical input outside its allowed range."""


def _describe(value) -> str:
    try:
        return repr(float(value))
    except (TypeError, ValueError):
        return repr(value)


def check_finite(name: str, value) -> float:
    """Return ``value`` as float; raise if it is not a finite real number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {value!r} is not a number; expected a finite real number") from None
    if not math.isfinite(v):
        raise InputError(f"{name} = {_describe(value)} is not finite; expected a finite real number")
    return v


def check_positive(name: str, value) -> float:
    """Finite and > 0."""
    v = check_finite(name, value)
    if not v > 0.0:
        raise InputError(f"{name} = {v!r} is out of range; allowed: {name} > 0")
    return v


def check_nonnegative(name: str, value) -> float:
    """Finite and >= 0."""
    v = check_finite(name, value)
    if not v >= 0.0:
        raise InputError(f"{name} = {v!r} is out of range; allowed: {name} >= 0")
    return v


def check_poisson(name: str, value) -> float:
    """Poisson ratio, 0 <= nu < 0.5."""
    v = check_finite(name, value)
    if not (0.0 <= v < 0.5):
        raise InputError(f"{name} = {v!r} is out of range; allowed: 0 <= {name} < 0.5")
    return v


def check_interval(name: str, value, low: float, high: float) -> float:
    """Finite and low <= value <= high."""
    v = check_finite(name, value)
    if not (low <= v <= high):
        raise InputError(f"{name} = {v!r} is out of range; allowed: {low} <= {name} <= {high}")
    return v


def check_array(name: str, values, kind: str = "positive") -> np.ndarray:
    """Vectorised check of a 1-D array; the message names the first bad index.

    Parameters
    ----------
    name : str
        Parameter name used in the message.
    values : array_like
        Values to check.
    kind : {"positive", "nonnegative", "finite"}
        Allowed range.
    """
    arr = np.asarray(values, dtype=float)
    bad = ~np.isfinite(arr)
    if kind == "positive":
        bad |= ~(arr > 0.0)
        rng = f"{name} > 0"
    elif kind == "nonnegative":
        bad |= ~(arr >= 0.0)
        rng = f"{name} >= 0"
    elif kind == "finite":
        rng = "finite"
    else:  # pragma: no cover - programming error
        raise ValueError(f"unknown kind {kind!r}")
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InputError(f"{name}[{i}] = {arr.flat[i]!r} is out of range; allowed: {rng} (finite)")
    return arr
