"""Butcher tableau of the Dormand-Prince 8(5,3) pair (DOP853).

Taken from scipy's implementation (Hairer, Norsett & Wanner, *Solving ODEs I*,
2nd ed.) and copied into contiguous float64 arrays that numba freezes as
compile-time constants.
"""
import importlib.util
from pathlib import Path

import numpy as np
import scipy


def _coefficients():
    """scipy's ``integrate/_ivp/dop853_coefficients.py`` (numpy only), loaded by itself.

    Importing it as ``scipy.integrate._ivp.dop853_coefficients`` would run
    ``scipy.integrate``'s ``__init__`` (~0.2 s of CPU in every simulation job).
    """
    path = Path(scipy.__file__).parent / "integrate" / "_ivp" / "dop853_coefficients.py"
    if not path.is_file():  # another layout: the ordinary import
        from scipy.integrate._ivp import dop853_coefficients

        return dop853_coefficients
    spec = importlib.util.spec_from_file_location("cohesive_dop853_coefficients", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_c = _coefficients()

N_STAGES = _c.N_STAGES  # 12 stages; a 13th is the FSAL evaluation at the new point
A = np.ascontiguousarray(_c.A[:N_STAGES, :N_STAGES], dtype=np.float64)
B = np.ascontiguousarray(_c.B, dtype=np.float64)
C = np.ascontiguousarray(_c.C[:N_STAGES], dtype=np.float64)
E3 = np.ascontiguousarray(_c.E3, dtype=np.float64)
E5 = np.ascontiguousarray(_c.E5, dtype=np.float64)


def _csr(M):
    ptr, col, val = [0], [], []
    for row in M:
        nz = np.flatnonzero(row)
        col.extend(nz.tolist())
        val.extend(row[nz].tolist())
        ptr.append(len(col))
    return np.array(ptr, dtype=np.int64), np.array(col, dtype=np.int64), np.array(val, dtype=np.float64)


# the tableau is half zeros: the kernel loops over the non-zero entries only
A_PTR, A_COL, A_VAL = _csr(A)
B_COL = np.flatnonzero(B).astype(np.int64)
E_COL = np.flatnonzero((E3 != 0) | (E5 != 0)).astype(np.int64)
