"""The collision map: every soft-sphere collision output as a function of (g, beta).

After Hertz scaling (:mod:`cohesive.physics.scaling`) each output of one
collision depends on the adhesion parameter g and the damping parameter beta
only, for a given dissipation law and break point; e_m on beta alone.  A
:class:`CollisionMap` tabulates them with adaptive Chebyshev patches to the
integrator's accuracy, with the sticking boundary as its own curve
(docs/collision_map.md)::

    from cohesive.collision_map import CollisionMap
    cm = CollisionMap.load("results/collision_map/consistent_pull-off.npz")
    out = cm.evaluate(R_eff, m_eff, E_eff, gamma, A, v0)   # dict of arrays

Inside numba kernels use :func:`map_collide` (SI), :func:`map_impulse`
(SI, only what an impulse model needs) or :func:`map_scaled` with ``cm.data``.
"""
from __future__ import annotations

import importlib

from cohesive.collision_map.cmap import EVAL_KEYS, FORMAT, FORMAT_VERSION, CollisionMap, MapFileError
from cohesive.collision_map.kernel import STATUS_OUTSIDE, in_domain_scaled, map_collide, map_impulse, map_scaled

#: the builder's names, loaded on first access (PEP 562) so that the evaluation side
#: (cmap, kernel, chebyshev: what the scenes run) does not import the builder; the
#: workflow's import graph reads this table (cohesive.study.codedeps: an importer
#: depends on the builder only if it imports one of these names)
_LAZY = {
    "BuildError": "cohesive.collision_map.build",
    "MapSpec": "cohesive.collision_map.build",
    "make": "cohesive.collision_map.build",
    "make_header": "cohesive.collision_map.build",
}


def __getattr__(name: str):
    target = _LAZY.get(name)
    if target is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(target), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "BuildError",
    "CollisionMap",
    "EVAL_KEYS",
    "MapFileError",
    "MapSpec",
    "STATUS_OUTSIDE",
    "in_domain_scaled",
    "make",
    "make_header",
    "map_collide",
    "map_impulse",
    "map_scaled",
]
