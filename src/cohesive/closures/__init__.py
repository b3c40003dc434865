"""Closures: fitted algebraic models of collision outputs in dimensionless groups.

The contract for downstream stages is :class:`Closure` (``Closure.load(path)``,
``.predict(...)`` in SI units, ``.kernel_arrays()``) together with the numba
functions :func:`cohesive.closures.kernel.evaluate` and
:func:`cohesive.closures.kernel.in_range`.  Fitting lives in
:mod:`cohesive.closures.fit`; declarations in :mod:`cohesive.closures.spec`.
"""
from cohesive.closures.model import Closure, ClosureRangeError, ClosureRangeWarning
from cohesive.closures.spec import ClosureConfigError, ClosureSpec

__all__ = ["Closure", "ClosureRangeError", "ClosureRangeWarning", "ClosureSpec", "ClosureConfigError"]
