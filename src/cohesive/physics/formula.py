"""One closed-form formula, two callers: numpy code and numba kernels.

The Hertz scales, the adhesion and damping parameters and the Pi groups are
one-line formulas used both from Python (over numpy arrays, pandas columns or
scalars) and from inside numba kernels (the closures' and the collision map's
evaluation).  They used to be eager ``@vectorize`` ufuncs; building those
costs ~0.2 s of CPU per ufunc at *import*, even from numba's cache, so every
pipeline job paid ~2.5 s before doing any work (11 ufuncs, ~190 Python
processes in the default pipeline: ~8 CPU-minutes).  :func:`formula` keeps
the single definition and makes it

* from Python: the function body evaluated with numpy broadcasting and ufunc
  float semantics (scalars become ``numpy.float64``, so ``x/0`` gives
  ``inf``/``nan`` instead of raising; no floating-point warnings), at no
  import cost;
* from a numba kernel: the same body compiled into the calling kernel
  (``numba.extending.overload``), so kernels keep calling ``groups.pi1(...)``
  and are cached with it.

The body must therefore use only operations both numpy and numba accept on
float64 scalars and arrays (``np.sqrt``, ``**``, arithmetic; not ``math.sqrt``).
"""
from __future__ import annotations

import functools
import inspect

import numpy as np
from numba.extending import overload


def _as_operand(x):
    """Arrays, numpy scalars and pandas columns as they are; Python numbers and
    sequences as float64 (numpy semantics for x/0 instead of ZeroDivisionError)."""
    return x if hasattr(x, "__array_ufunc__") else np.asarray(x, dtype=np.float64)


def formula(func):
    """Decorate a closed-form float formula for numpy callers and numba kernels.

    Parameters
    ----------
    func : callable
        Positional float arguments only; a body valid in numpy and numba.

    Returns
    -------
    callable
        The numpy-level function (same name, signature and docstring);
        numba kernels calling it compile ``func`` inline.
    """

    @functools.wraps(func)
    def numpy_level(*args):
        with np.errstate(all="ignore"):
            return func(*(_as_operand(a) for a in args))

    names = list(inspect.signature(func).parameters)
    # numba checks that the typing function's signature matches the call, so the
    # typer is built with func's own parameter names (a *args typer is refused).
    typer = eval(f"lambda {', '.join(names)}: _impl", {"_impl": func})  # noqa: S307 (names are identifiers)
    overload(numpy_level)(typer)
    return numpy_level
