"""Building a collision map from the integrator (docs/collision_map.md).

Three adaptive Chebyshev trees (:mod:`cohesive.collision_map.chebyshev`):

1. the sticking boundary ln g_s(ln beta), every sample located by bisection
   with the integrator (:func:`cohesive.collision_map.sampling.sticking_boundary`);
2. the separated side in (ln beta, u) with u = sqrt(ln g_s(beta) - ln g):
   near the boundary e, t_col and J_c vary like sqrt(ln g_s - ln g) (the pair
   reaches the break point with vanishing speed), so they are smooth in u;
   the stuck side needs no patches (J_c = t_col = inf, e = 0);
3. the line g = 0 over ln beta (e_m and the gamma = 0 outputs);
4. the compression phase on the stuck side in (ln beta, ln g): x_max and
   delta_max, smooth across the boundary (the compression does not know the
   outcome), from the integrator, which integrates a trapped pair on to its
   maximum compression; up to ln beta_comp, where the creep transition
   enters the domain;
5. beyond ln beta_comp, the creep transition ln g_t(ln beta) (by bisection:
   above g_t a trapped pair creeps into the JKR equilibrium, x_max = x_eq in
   closed form) and the overshooting side below it in (ln beta, w),
   w = ln d + d with d = ln g_t - ln g: x_max/x_eq - 1 vanishes at the
   transition like d^p with p from ~1 (overdamped) to ~3 (beta ~ 1), which
   is smooth in ln d, not in ln g; far from it w ~ d keeps the patches as
   wide in ln g as those of the ``comp`` tree.

The stored layout (:func:`cohesive.collision_map.index.evaluation_layout`)
re-expands the 1-D trees on uniform patches and the 2-D trees on
lower-degree patches, and adds the index grids.
"""
from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass

import numpy as np
from scipy.special import lambertw

from cohesive.collision_map.chebyshev import FIXED_1D, FIXED_2D, build_tree, eval_points
from cohesive.collision_map.cmap import FORMAT, FORMAT_VERSION, CollisionMap
from cohesive.collision_map.index import evaluation_layout
from cohesive.collision_map.sampling import creep_transition, scaled_outputs, sticking_boundary, upper_side
from cohesive.physics import jkr

#: names of the strip outputs (as stored: logarithms except e)
STRIP_OUTPUTS = ("ln_J_over_g", "ln_J_comp_over_g", "e", "ln_t_col", "ln_x_max", "ln_delta_max")
ZERO_OUTPUTS = ("ln_e_m", "ln_t_col", "ln_x_max", "ln_delta_max")
BOUNDARY_OUTPUTS = ("ln_g_s",)
TRANSITION_OUTPUTS = ("ln_g_t",)
#: the stuck side's compression outputs (J_comp is not among them: for a trapped,
#: overdamped pair creeping into the well it is the adhesive impulse up to the
#: integrator's stop criterion, not a smooth property of the collision)
COMP_OUTPUTS = ("ln_x_max", "ln_delta_max")
#: Chebyshev terms per direction of the stored 2-D patches and of the uniform 1-D patches
#: (the only sizes the evaluation kernels take)
STORE_DEGREE_2D = FIXED_2D
STORE_DEGREE_1D = FIXED_1D
#: largest number of halvings per direction of the stuck side's trees (their cost cap)
COMP_DEPTH = 8
#: the creep transition as stored: the level set ln(x_max/x_eq) = S_CREEP of a stuck
#: pair's overshoot (sampling.creep_transition); above it the map returns x_max = x_eq,
#: within S_CREEP (relative) of the integrator, 10 S_CREEP in delta_max
S_CREEP = 1e-9
#: the overshooting side's tree starts at w = ln d + d = W_MIN (d = ln g_t - ln g): closer to the
#: curve the overshoot is below S_CREEP + 0.15 e^W_MIN (ln(x_max/x_eq) grows from the
#: transition with slope <= 0.15 in ln g at beta = 10..100, flatter below: measured 2026-12-22)
W_MIN = math.log(1e-9)
#: the creep transition's entry: ln g_t(ln beta_comp) = ln g_max + ENTRY_MARGIN
ENTRY_MARGIN = 0.2
#: noise allowances (:func:`build_tree`): the integrator's stuck/separated
#: decision is reproducible only to ~1e-7 in ln g for beta > 3 (overdamped
#: exits with e ~ 1e-10), its outputs to ~1e-10 relative
NOISE_BOUNDARY = 300.0
NOISE = 30.0
#: the map calls a pair stuck from ln g_s - BAND on (half the 1e-6 band of
#: issue 10 in which the stuck flag may disagree): the separated samples then
#: stay clear of the boundary's own noise
BAND = 3e-7


class BuildError(RuntimeError):
    """The integrator did not give what the map needs at a sample point."""


@dataclass(frozen=True)
class MapSpec:
    """What to build.

    Attributes
    ----------
    dissipation : {"consistent", "paper"}
    break_point : {"pull-off"}
        Only the pull-off break has the energy-based sticking test that makes
        the boundary sharp (docs/collision_map.md).
    g_min, g_max : float
        Adhesion-parameter range (g = 0 is always included) [-].
    beta_min, beta_max : float
        Damping-parameter range [-].
    degree : int
        Chebyshev points per patch and direction.
    tol : float
        Tolerance on the trailing coefficients (relative for the logarithmic
        outputs, absolute for e).
    tol_boundary : float
        Tolerance on ln g_s.
    rtol : float
        Integrator tolerance of the samples.
    tol_comp : float
        Tolerance of the stuck side's compression outputs (0: not built,
        NaN on the stuck side).
    """

    dissipation: str = "consistent"
    break_point: str = "pull-off"
    g_min: float = 1e-6
    g_max: float = 1e3
    beta_min: float = 1e-8
    beta_max: float = 100.0
    degree: int = 10
    tol: float = 1e-8
    tol_boundary: float = 1e-9
    rtol: float = 1e-13
    tol_comp: float = 1e-8

    def __post_init__(self):
        jkr.dissipation_code(self.dissipation)
        if self.break_point != "pull-off":
            raise ValueError(f"break_point = {self.break_point!r}: the collision map supports 'pull-off' only")
        if not (0 < self.g_min < 1.0 < 10.0 < self.g_max):
            raise ValueError(f"g range [{self.g_min}, {self.g_max}] must satisfy 0 < g_min < 1 and g_max > 10")
        if not (0 < self.beta_min < self.beta_max):
            raise ValueError(f"beta range [{self.beta_min}, {self.beta_max}] must satisfy 0 < beta_min < beta_max")
        if not (4 <= self.degree <= 32):
            raise ValueError(f"degree = {self.degree}; allowed: 4..32")
        for name in ("tol", "tol_boundary", "rtol"):
            v = getattr(self, name)
            if not (0 < v < 1e-3):
                raise ValueError(f"{name} = {v}; allowed: 0 < {name} < 1e-3")
        if not (0 <= self.tol_comp < 1e-3):
            raise ValueError(f"tol_comp = {self.tol_comp}; allowed: 0 <= tol_comp < 1e-3 (0: no stuck-side tree)")

    @property
    def codes(self) -> tuple:
        return jkr.dissipation_code(self.dissipation), jkr.break_code(self.break_point)


def _tree_eval_1d(tree, x):
    """Vectorised output 0 of a 1-D tree (Python side, for the builder)."""
    return eval_points(tree, x)[:, 0]


def _first_beta(spec: MapSpec, g: float, level: float) -> float:
    """ln beta from which a pair at g is on the upper side of :func:`sampling.upper_side` (stuck for
    ``level`` < 0, overshooting by less than ``level`` otherwise), by bisection in ln beta on the
    domain's beta range (the side changes once there); ln beta_max if it never is."""
    law, brk = spec.codes
    lo, hi = math.log(spec.beta_min), math.log(spec.beta_max)

    def upper(X):
        return bool(upper_side([math.exp(X)], g, law, brk, spec.rtol, level)[0])

    if not upper(hi):
        return hi
    if upper(lo):
        return lo
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        if upper(mid):
            hi = mid
        else:
            lo = mid
    return hi


def _end_of_boundary(spec: MapSpec) -> float:
    """ln beta at which g = g_min e^-0.2 starts to stick (beyond it the whole
    domain sticks), by bisection in ln beta; ln beta_max if it never does."""
    return _first_beta(spec, spec.g_min * math.exp(-0.2), -1.0)


def _entry_of_transition(spec: MapSpec) -> float:
    """ln beta_comp: where the creep transition enters the domain, g_t(beta_comp) = g_max e^ENTRY_MARGIN
    (g_t decreases with beta); ln beta_max if no pair of the domain creeps."""
    g = spec.g_max * math.exp(ENTRY_MARGIN)
    X = _first_beta(spec, g, S_CREEP)
    if X == math.log(spec.beta_min):
        raise BuildError(f"a trapped pair creeps at g = {g:.4g}, beta_min = {spec.beta_min}: the creep transition "
                         "lies above the domain's beta range (lower beta_min)")
    return X


def _check(out, where, g, beta):
    bad = out[:, 6] != 0
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise BuildError(f"{where}: {int(bad.sum())} samples did not separate (first: status {int(out[i, 6])} at "
                         f"g = {g[i]!r}, beta = {beta[i]!r}); the boundary or the domain is wrong")


def build(spec: MapSpec, log=print) -> dict:
    """Build the four trees of a collision map.

    Returns
    -------
    dict
        ``meta`` (float64 array, see :mod:`cohesive.collision_map.kernel`),
        ``strip``, ``boundary``, ``zero``, ``comp`` (tree dicts in the stored layout, with
        their index grids; ``comp`` empty when ``tol_comp`` is 0) and ``stats``.
    """
    law, brk = spec.codes
    n = spec.degree
    X0, X1 = math.log(spec.beta_min), math.log(spec.beta_max)
    L0, L1 = math.log(spec.g_min), math.log(spec.g_max)
    t0 = time.perf_counter()
    X_end = _end_of_boundary(spec)

    def boundary_f(X, _Y):
        # the boundary needs the integrator's sharpest stuck/separated decision
        return sticking_boundary(np.exp(X), law, brk, min(spec.rtol, 1e-13))[:, None]

    bnd = build_tree(boundary_f, (X0, X_end, 0.0, 0.0), 2 * n, 1, [spec.tol_boundary], max_depth=(8, 0),
                     noise=NOISE_BOUNDARY)
    if (np.diff(bnd["coef"][np.argsort(bnd["box"][:, 0]), 0, 0, 0]) > 0).any():
        raise BuildError("the sticking boundary ln g_s(ln beta) is not decreasing; the strip coordinates need it")
    t1 = time.perf_counter()
    log(f"boundary: {bnd['box'].shape[0]} patches ({bnd['noise_limited']} noise-limited), "
        f"{bnd['n_samples']} bisections, {t1 - t0:.1f} s")
    B0 = _tree_eval_1d(bnd, [X0])[0] - BAND
    u_max = math.sqrt(B0 - L0) + 0.05

    def strip_f(X, U):
        B = _tree_eval_1d(bnd, X)
        g = np.exp(B - BAND - U * U)
        out = scaled_outputs(g, np.exp(X), law, brk, spec.rtol)
        _check(out, "separated strip", g, np.exp(X))
        with np.errstate(divide="ignore"):
            return np.column_stack([np.log(out[:, 0] / g), np.log(out[:, 1] / g), out[:, 2],
                                    np.log(out[:, 3]), np.log(out[:, 4]), np.log(out[:, 5])])

    def keep(boxes):
        # ln g = B(X) - u^2 is largest at the patch's low X and low u (B decreases)
        return _tree_eval_1d(bnd, boxes[:, 0]) - BAND - boxes[:, 2] ** 2 >= L0 - 0.1

    strip = build_tree(strip_f, (X0, X_end, 0.0, u_max), n, n, [spec.tol] * len(STRIP_OUTPUTS), keep=keep,
                       max_depth=(14, 10), min_width=(1e-3, 1e-3), noise=NOISE)
    t2 = time.perf_counter()
    log(f"strip: {strip['box'].shape[0]} patches, {strip['n_samples']} collisions, "
        f"{strip['unresolved']} unresolved, {strip['noise_limited']} noise-limited, {t2 - t1:.1f} s")

    def zero_f(X, _Y):
        out = scaled_outputs(np.zeros(X.size), np.exp(X), law, brk, spec.rtol)
        _check(out, "g = 0 line", np.zeros(X.size), np.exp(X))
        return np.column_stack([np.log(out[:, 2]), np.log(out[:, 3]), np.log(out[:, 4]), np.log(out[:, 5])])

    zero = build_tree(zero_f, (X0, X1, 0.0, 0.0), 2 * n, 1, [spec.tol] * len(ZERO_OUTPUTS), max_depth=(12, 0),
                      noise=NOISE)
    t3 = time.perf_counter()
    log(f"g = 0 line: {zero['box'].shape[0]} patches, {t3 - t2:.1f} s")
    comp = trans = over = None
    X_comp, W1 = X0, W_MIN + 1.0
    if spec.tol_comp > 0:
        X_comp = _entry_of_transition(spec)
        comp = _comp_tree(spec, bnd, X0, X_comp, X_end, L0, L1)
        log(f"stuck side to beta_comp = {math.exp(X_comp):.4g}: {_tree_log(comp)}, {time.perf_counter() - t3:.1f} s")
    t4 = time.perf_counter()
    if spec.tol_comp > 0 and X_comp < X1:
        trans, over, W1, t_trans = _beyond_comp(spec, bnd, X_comp, X1, X_end, L0)
        log(f"creep transition: {trans['box'].shape[0]} patches ({trans['noise_limited']} noise-limited), "
            f"{trans['n_samples']} bisections, {t_trans:.1f} s; overshooting side: {_tree_log(over)}, "
            f"{time.perf_counter() - t4 - t_trans:.1f} s")
    t4 = time.perf_counter()
    meta = np.array([L0, L1, X0, X1, X_end, u_max, BAND, X_comp, W_MIN, W1])
    built = {"strip": strip, "boundary": bnd, "zero": zero, "comp": comp, "trans": trans, "over": over}
    tols = {"strip": spec.tol, "comp": spec.tol_comp, "over": spec.tol_comp}
    try:
        stored = evaluation_layout(built, meta, STORE_DEGREE_1D, STORE_DEGREE_2D, tols)
    except ValueError as err:
        raise BuildError(f"stored layout: {err}") from None
    t5 = time.perf_counter()
    sizes = ", ".join(f"{k} {v['coef'].shape[0]} patches" for k, v in stored.items())
    log(f"stored layout: {sizes}, {t5 - t4:.1f} s")
    stats = _stats(spec, built, stored, round(t5 - t0, 2))
    return {"meta": meta, **stored, "stats": stats}


def _stats(spec: MapSpec, built: dict, stored: dict, seconds: float) -> dict:
    """The build summary of the map's header: patches built and stored, unresolved and noise-limited ones, samples."""
    names = [k for k, v in built.items() if v is not None]
    return {
        "build_seconds": seconds,
        "patches": {k: int(built[k]["box"].shape[0]) for k in names},
        "stored_patches": {k: int(v["coef"].shape[0]) for k, v in stored.items()},
        "stored_max_change": {k: v.get("max_change") for k, v in stored.items()},
        "unresolved_patches": {k: built[k]["unresolved"] for k in names},
        "noise_limited_patches": {k: built[k]["noise_limited"] for k in names},
        "integrator_samples": sum(built[k]["n_samples"] for k in names if k not in ("boundary", "trans")),
        "bisections": sum(built[k]["n_samples"] for k in names if k in ("boundary", "trans")),
        "spec": asdict(spec),
    }


def _comp_tree(spec: MapSpec, bnd: dict, X0, X1, X_end, L0, L1) -> dict:
    """The stuck side's compression outputs (:data:`COMP_OUTPUTS`) over (ln beta, ln g) in [X0, X1] x [L0, L1].

    Patches that lie wholly on the separated side are never built; the
    others may straddle the boundary (the compression outputs are smooth
    across it).
    """
    law, brk = spec.codes

    def comp_f(X, L):
        out = scaled_outputs(np.exp(L), np.exp(X), law, brk, spec.rtol)
        _check_trapped(out, "stuck side", np.exp(L), np.exp(X))
        return np.column_stack([np.log(out[:, 4]), np.log(out[:, 5])])

    def keep(boxes):
        # a patch reaches the stuck side where ln g = y1 meets the boundary at its largest X (B decreases)
        x1 = np.minimum(boxes[:, 1], X_end)
        return (boxes[:, 1] >= X_end) | (boxes[:, 3] >= _tree_eval_1d(bnd, x1) - BAND - 0.05)

    return build_tree(comp_f, (X0, X1, L0, L1), spec.degree, spec.degree, [spec.tol_comp] * len(COMP_OUTPUTS),
                      keep=keep, max_depth=(COMP_DEPTH, COMP_DEPTH), min_width=(1e-3, 1e-3), noise=NOISE)


def _tree_log(t: dict) -> str:
    return (f"{t['box'].shape[0]} patches, {t['n_samples']} collisions, {t['unresolved']} unresolved, "
            f"{t['noise_limited']} noise-limited")


def _beyond_comp(spec: MapSpec, bnd: dict, X_comp, X1, X_end, L0) -> tuple:
    """The creep transition ln g_t over [X_comp, X1] and the overshooting side's compression outputs
    (:data:`COMP_OUTPUTS`) over (ln beta, w) in [X_comp, X1] x [W_MIN, W1], w = ln d + d, d = ln g_t - ln g.

    Returns (trans, over, W1, seconds spent on trans).  Patches of ``over`` that lie wholly on the
    separated side or below g_min are never built; the others may straddle
    the sticking boundary (the compression outputs are smooth across it).
    """
    law, brk = spec.codes
    L_hi = math.log(spec.g_max) + ENTRY_MARGIN + 1.0  # creeps (ln g_t <= ln g_max + ENTRY_MARGIN here)

    known_X, known_L = [], []

    def trans_f(X, _Y):
        # a pair below the domain separates or overshoots; after the first level the bracket is the
        # curve interpolated from the samples so far -+ 0.05 (checked; the full one where it fails)
        guess = None
        if known_X:
            order = np.argsort(np.concatenate(known_X))
            guess = np.interp(X, np.concatenate(known_X)[order], np.concatenate(known_L)[order])
        L = creep_transition(np.exp(X), law, brk, min(spec.rtol, 1e-13), L0 - 1.0, L_hi, S_CREEP, guess=guess)
        known_X.append(np.asarray(X, float))
        known_L.append(L)
        return L[:, None]

    t0 = time.perf_counter()
    trans = build_tree(trans_f, (X_comp, X1, 0.0, 0.0), 2 * spec.degree, 1, [spec.tol_boundary], max_depth=(8, 0),
                       noise=NOISE_BOUNDARY)
    t_trans = time.perf_counter() - t0

    def L_t(X):
        return _tree_eval_1d(trans, np.ravel(X)).reshape(np.shape(X))

    # the widest gap above g_min (at X_comp where L_t decreases; taken on a grid, not assumed)
    d1 = float(L_t(np.linspace(X_comp, X1, 513)).max()) - L0 + 0.1
    W1 = math.log(d1) + d1

    def over_f(X, W):
        L = L_t(X) - gap(W)
        out = scaled_outputs(np.exp(L), np.exp(X), law, brk, spec.rtol)
        _check_trapped(out, "overshooting side", np.exp(L), np.exp(X))
        return np.column_stack([np.log(out[:, 4]), np.log(out[:, 5])])

    def keep(boxes):
        # the patch's largest ln g (at its w0) reaches the domain's stuck side at one of nine X across it
        xs = boxes[:, :1] + (boxes[:, 1:2] - boxes[:, :1]) * np.linspace(0.0, 1.0, 9)
        lower = np.full(xs.shape, L0)
        inside = xs < X_end
        lower[inside] = np.maximum(L0, _tree_eval_1d(bnd, xs[inside]) - BAND)
        return (L_t(xs) - gap(boxes[:, 2:3]) >= lower - 0.05).any(axis=1)

    over = build_tree(over_f, (X_comp, X1, W_MIN, W1), spec.degree, spec.degree, [spec.tol_comp] * len(COMP_OUTPUTS),
                      keep=keep, max_depth=(COMP_DEPTH, COMP_DEPTH), min_width=(1e-3, 1e-3), noise=NOISE)
    return trans, over, W1, t_trans


def gap(w):
    """d = ln g_t - ln g of the ``over`` tree's coordinate w = ln d + d (d = W(e^w), Lambert's W)."""
    return lambertw(np.exp(np.asarray(w, dtype=float))).real


def _check_trapped(out, where, g, beta):
    bad = ~np.isin(out[:, 6], (0, 1))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise BuildError(f"{where}: the integrator failed (status {int(out[i, 6])}) at g = {g[i]!r}, beta = {beta[i]!r}")


def make_header(spec: MapSpec, built: dict) -> dict:
    """The self-description stored in a map file (docs/collision_map.md)."""
    from cohesive import __version__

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
            "w": "ln d + d, d = ln g_t(beta) - ln g: the stuck side beyond beta_comp below the creep transition g_t",
            "x_max": "sqrt(a_max/a_H)",
            "x_eq": "(3 g/2)^(1/3), the JKR zero-load equilibrium (delta_eq/delta_H = g x_eq/2)",
            "impulse unit": "m* v0 [kg m/s]",
        },
        "meta": ["ln_g_min", "ln_g_max", "ln_beta_min", "ln_beta_max", "ln_beta_end", "u_max", "band", "ln_beta_comp",
                 "w_min", "w_max"],
        "trees": {
            "boundary": {"coordinates": ["X"], "outputs": list(BOUNDARY_OUTPUTS), "range": [meta[2], meta[4]]},
            "strip": {"coordinates": ["X", "u"], "outputs": list(STRIP_OUTPUTS), "range": [meta[2], meta[4], 0.0, meta[5]]},
            "zero": {"coordinates": ["X"], "outputs": list(ZERO_OUTPUTS), "range": [meta[2], meta[3]]},
            "comp": {"coordinates": ["X", "L"], "outputs": list(COMP_OUTPUTS), "range": [meta[2], meta[7], meta[0], meta[1]],
                     "note": "stuck side for X <= ln beta_comp (patches wholly on the separated side are empty); L = ln g"},
            "trans": {"coordinates": ["X"], "outputs": list(TRANSITION_OUTPUTS), "range": [meta[7], meta[3]],
                      "note": "the creep transition ln g_t for X > ln beta_comp: a stuck pair with ln g > ln g_t - "
                              "exp(w_min) creeps, x_max = x_eq"},
            "over": {"coordinates": ["X", "w"], "outputs": list(COMP_OUTPUTS), "range": [meta[7], meta[3], meta[8], meta[9]],
                     "note": "stuck side for X > ln beta_comp below the creep transition (w >= w_min; patches wholly "
                             "on the separated side or below g_min are empty)"},
        },
        "index_grid": "{tree}_grid[cx, cy] = node to descend from, cx = floor((x - gbox[0]) gbox[1]) clamped to the grid, "
                      "cy likewise with gbox[2], gbox[3] (0 for 1-D trees); descending from node 0 gives the same patch",
        "stuck_outputs": "J_c = J_c_rec = t_col = inf, e = 0; a_max, delta_max from the comp tree for "
                         "beta <= beta_comp, beyond it from the over tree or, creeping, x_max = x_eq; J_c_comp not "
                         "represented (NaN)",
        "fallback_rtol": 1e-10,
        "build": built["stats"],
    }


def make(spec: MapSpec | None = None, log=print) -> CollisionMap:
    """Build a map for ``spec`` (default :class:`MapSpec`) from the integrator."""
    spec = MapSpec() if spec is None else spec
    built = build(spec, log=log)
    return CollisionMap.from_build(built, make_header(spec, built))
