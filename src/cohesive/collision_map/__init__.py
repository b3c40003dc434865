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

import math

from cohesive.collision_map.build import BuildError, MapSpec, build
from cohesive.collision_map.cmap import EVAL_KEYS, FORMAT, FORMAT_VERSION, CollisionMap, MapFileError
from cohesive.collision_map.kernel import STATUS_OUTSIDE, in_domain_scaled, map_collide, map_impulse, map_scaled


def make_header(spec: MapSpec, built: dict) -> dict:
    """The self-description stored in a map file (docs/collision_map.md)."""
    from cohesive import __version__
    from cohesive.collision_map.build import BOUNDARY_OUTPUTS, COMP_OUTPUTS, STRIP_OUTPUTS, ZERO_OUTPUTS

    meta = built["meta"]
    return {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "package": "cohesive",
        "package_version": __version__,
        "dissipation": spec.dissipation,
        "break_point": spec.break_point,
        "domain": {"g_min": spec.g_min, "g_max": spec.g_max, "beta_min": spec.beta_min, "beta_max": spec.beta_max,
                   "beta_end": float(math.exp(meta[4])), "beta_comp": float(math.exp(meta[7])), "g_zero": True},
        "variables": {
            "delta_H": "(15 m* v0^2/(16 E* sqrt(R*)))^(2/5) [m], Hertz maximum overlap",
            "a_H": "sqrt(R* delta_H) [m]",
            "t_H": "delta_H/v0 [s] (time unit; the Hertz contact time is 2.94328 delta_H/v0)",
            "g": "sqrt(4 pi gamma/E*) R*^(1/4) delta_H^(-3/4) [-], gamma per surface [J/m^2]",
            "beta": "A v0/delta_H [-], A [s]",
            "X": "ln beta",
            "u": "sqrt(ln g_s(beta) - band - ln g), separated side only (stuck for ln g >= ln g_s - band)",
            "x_max": "sqrt(a_max/a_H)",
            "impulse unit": "m* v0 [kg m/s]",
        },
        "meta": ["ln_g_min", "ln_g_max", "ln_beta_min", "ln_beta_max", "ln_beta_end", "u_max", "band", "ln_beta_comp"],
        "trees": {
            "boundary": {"coordinates": ["X"], "outputs": list(BOUNDARY_OUTPUTS), "range": [meta[2], meta[4]]},
            "strip": {"coordinates": ["X", "u"], "outputs": list(STRIP_OUTPUTS), "range": [meta[2], meta[4], 0.0, meta[5]]},
            "zero": {"coordinates": ["X"], "outputs": list(ZERO_OUTPUTS), "range": [meta[2], meta[3]]},
            "comp": {"coordinates": ["X", "L"], "outputs": list(COMP_OUTPUTS), "range": [meta[2], meta[7], meta[0], meta[1]],
                     "note": "stuck side for X <= ln beta_comp only (patches wholly on the separated side are empty; "
                             "NaN beyond ln beta_comp); L = ln g"},
        },
        "index_grid": "{tree}_grid[cx, cy] = node to descend from, cx = floor((x - gbox[0]) gbox[1]) clamped to the grid, "
                      "cy likewise with gbox[2], gbox[3] (0 for 1-D trees); descending from node 0 gives the same patch",
        "stuck_outputs": "J_c = J_c_rec = t_col = inf, e = 0; a_max, delta_max from the comp tree for "
                         "beta <= beta_comp (NaN beyond); J_c_comp not represented (NaN)",
        "fallback_rtol": 1e-10,
        "build": built["stats"],
    }


def make(spec: MapSpec | None = None, log=print) -> CollisionMap:
    """Build a map for ``spec`` (default :class:`MapSpec`) from the integrator."""
    spec = MapSpec() if spec is None else spec
    built = build(spec, log=log)
    return CollisionMap.from_build(built, make_header(spec, built))


__all__ = [
    "BuildError",
    "CollisionMap",
    "EVAL_KEYS",
    "MapFileError",
    "MapSpec",
    "STATUS_OUTSIDE",
    "build",
    "in_domain_scaled",
    "make",
    "make_header",
    "map_collide",
    "map_impulse",
    "map_scaled",
]
