"""Input checks of the hard-sphere wrappers (the kernels assume valid input)."""
from __future__ import annotations

import math

import numpy as np

from cohesive.physics.validation import InputError, check_interval, check_nonnegative


def vector3(name: str, value) -> np.ndarray:
    """A finite 3-vector as a new float64 array."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {value!r} is not a 3-vector; expected 3 finite real numbers") from None
    if arr.shape != (3,):
        raise InputError(f"{name} has shape {arr.shape}; expected a 3-vector of finite real numbers")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} = {arr.tolist()!r} is not finite; expected 3 finite real numbers")
    return arr


def check_distinct(x1: np.ndarray, x2: np.ndarray) -> None:
    """The line of centres must exist."""
    if not float(np.linalg.norm(x2 - x1)) > 0.0:
        raise InputError("x2 - x1 = 0: the centres coincide; allowed: |x2 - x1| > 0")


def restitution(name: str, value) -> float:
    return check_interval(name, value, 0.0, 1.0)


def friction(name: str, value) -> float:
    return check_nonnegative(name, value)


def impulse(name: str, value) -> float:
    """A cohesive impulse [kg m/s]: a real number or +inf (a stuck contact)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {value!r} is not a number; expected a real number or +inf") from None
    if math.isnan(v) or v == -math.inf:
        raise InputError(f"{name} = {v!r} is out of range; allowed: finite or +inf [kg m/s]")
    return v
