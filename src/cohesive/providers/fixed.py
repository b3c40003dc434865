"""Kind ``fixed``: a constant mechanical restitution and cohesive impulse at every contact.

e_m [-] and J_c [kg m/s] are the same for every collision (J_c acts on
recovery: J_c_comp = 0, J_c_rec = J_c).  e_m = 1, J_c = 0 is the elastic
gas of the engine tests; ``none`` with a ``restitution`` is this kind with
J_c = 0.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from cohesive.physics.validation import check_interval, check_nonnegative
from cohesive.providers.base import Provider
from cohesive.providers.layout import FP_FIXED_E_M, FP_FIXED_J_C, KIND_FIXED, N_FP_FIXED


@njit(cache=True)
def fixed_outcome(iparams, fparams, R, m, E, gamma, A, v0):
    """(e_m, J_c, J_c_comp, J_c_rec) of the fixed kind: the constants in fparams."""
    J = fparams[FP_FIXED_J_C]
    return fparams[FP_FIXED_E_M], J, 0.0, J


def fixed_arrays(e_m: float, J_c: float):
    """(kind, iparams, fparams) of the fixed kind."""
    fp = np.empty(N_FP_FIXED)
    fp[FP_FIXED_E_M] = e_m
    fp[FP_FIXED_J_C] = J_c
    return KIND_FIXED, np.zeros(1, dtype=np.int64), fp


@dataclass(frozen=True)
class FixedOutcome(Provider):
    """Constant e_m and J_c at every contact (kind ``fixed``).

    Attributes
    ----------
    e_m : float
        Mechanical restitution coefficient [-], in [0, 1].
    J_c : float
        Cohesive impulse [kg m/s], finite, >= 0.
    """

    e_m: float = 1.0
    J_c: float = 0.0

    def __post_init__(self):
        check_interval("e_m", self.e_m, 0.0, 1.0)
        check_nonnegative("J_c", self.J_c)

    def kernel_arrays(self):
        return fixed_arrays(float(self.e_m), float(self.J_c))
