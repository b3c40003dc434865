"""Cohesion providers: e_m and J_c for the extended hard-sphere model (the one owner of the collision outcome).

A provider turns a pair's properties (R* [m], m* [kg], E* [Pa], gamma
[J/m^2], A [s]) and its normal approach speed v0 [m/s] into the inputs of
:mod:`cohesive.hardsphere`:

    e_m [-], J_c [kg m/s] (pair operator), J_c_comp, J_c_rec [kg m/s] (wall)

Kinds (one module each)
-----------------------
``fixed`` (:mod:`.fixed`)
    Constant e_m and J_c (tests, walls).
``none`` / ``direct`` (:mod:`.integrated`)
    The soft-sphere integrator at each collision's conditions: e_m at
    gamma = 0 and no cohesion, or the integrator's own impulse (``paper``)
    or J_eff = m*(e_m - e) v0 (``consistent``).
``closure`` (:mod:`.closure`; config kinds ``paper`` / ``consistent``)
    Fitted or printed closures of :mod:`cohesive.closures`.
``map`` (:mod:`.map`)
    The collision map of :mod:`cohesive.collision_map` (``impulse``
    ``paper``: its J_c, ``consistent``: J_eff); the integrator outside the
    map's domain.

Two forms of each provider:

* a frozen dataclass with ``outcome(R_eff, m_eff, E_eff, gamma, A, v0)``
  (arrays in, arrays out, validated input; closure kinds warn or refuse
  outside their fitted range as configured);
* a numba form: ``provider.kernel_arrays()`` returns (kind, iparams,
  fparams) for :func:`provider_outcome` -> (e_m, J_c, J_c_comp, J_c_rec)
  and :func:`provider_in_range` -> bool (closure kinds: inside the fitted
  region; kind map: inside the map's domain), both ``@njit`` (:mod:`.kernel`);
  NaN in all four fields when the integrator fails (status < 0).

Array layouts and kind codes: :mod:`.layout`; config mappings:
:func:`make_provider` (:mod:`.config`).
"""
from cohesive.closures.printed import PRINTED
from cohesive.providers.base import Provider
from cohesive.providers.closure import CLOSURE_KINDS, ClosureProvider, closure_arrays, closure_files, load_closure
from cohesive.providers.config import make_provider, provider_files
from cohesive.providers.fixed import FixedOutcome
from cohesive.providers.integrated import DirectIntegrator, NoCohesion
from cohesive.providers.kernel import provider_in_range, provider_outcome
from cohesive.providers.layout import (
    IMPULSE_CONSISTENT, IMPULSE_PAPER, IMPULSES, KIND_CLOSURE, KIND_DIRECT, KIND_FIXED, KIND_MAP, KIND_NONE,
    PROVIDER_KINDS,
)
from cohesive.providers.map import MapProvider, map_files

__all__ = [
    "PRINTED", "Provider", "CLOSURE_KINDS", "ClosureProvider", "closure_arrays", "closure_files", "load_closure",
    "make_provider", "provider_files", "MapProvider", "map_files", "FixedOutcome", "DirectIntegrator", "NoCohesion", "provider_in_range", "provider_outcome",
    "IMPULSE_CONSISTENT", "IMPULSE_PAPER", "IMPULSES", "KIND_CLOSURE", "KIND_DIRECT", "KIND_FIXED", "KIND_MAP", "KIND_NONE",
    "PROVIDER_KINDS",
]
