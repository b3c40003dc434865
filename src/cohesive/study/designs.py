"""Designs of numerical experiments in the dimensionless groups (docs/model.md §6).

A *study* samples two boxes, each log-uniformly:

* the **impulse design** over (Pi1, Pi2, Pi3) of Eq. 33, for J_c and the
  other gamma > 0 outputs (each point also runs its gamma = 0 partner, which
  gives e_m at the same point);
* the **restitution design** over (X, Y) of Eq. 36, run with gamma = 0 only,
  for the e_m closures (the impulse box does not reach the printed Eq. 37
  range: X = Pi1 Pi3/Pi2 and Y = 1/Pi1 there).

Mapping a dimensionless point to dimensional inputs
----------------------------------------------------
Three of the six dimensional inputs are free (three groups, six inputs);
a study fixes them once (``mapping`` in the config):

* impulse points: R* [m], v0 [m/s], gamma [J/m^2] fixed; then
  A = R*/(v0 Pi1), m* = Pi2 gamma A^2, E* = Pi3 gamma/(v0 A)
  (:func:`cohesive.physics.groups.from_impulse_groups`);
* restitution points: R* [m], m* [kg], A [s] fixed, gamma = 0; then
  v0 = Y R*/A, E* = X m*/(R* A^2)
  (:func:`cohesive.physics.groups.from_restitution_groups`).

Every dimensionless output depends on the point only (Pi-invariance), so the
choice does not change J_c/(v0 gamma A^2), e, e_m, t_col/A or a_max/R*;
``tests/test_designs.py`` checks that with the integrator.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from cohesive.physics import groups, scaling
from cohesive.physics.properties import identical_pair

SAMPLERS = ("sobol", "lhs", "grid")
IMPULSE_INPUTS = ("Pi1", "Pi2", "Pi3")
RESTITUTION_INPUTS = ("X", "Y")
#: defaults of the free dimensional choices (see module docstring)
DEFAULT_MAPPING = {"R_eff": 0.01, "v0": 0.01, "gamma": 0.1, "m_eff": 0.01, "A": 1e-5}


class DesignError(ValueError):
    """An inconsistent design description; the message names the config key."""


@dataclass(frozen=True)
class Box:
    """A log-uniform box in named dimensionless groups.

    Attributes
    ----------
    ranges : tuple of (str, float, float)
        (name, low, high) per group, 0 < low < high.
    size : int
        Number of points (``sobol``, ``lhs``) or points per axis (``grid``).
    """

    ranges: tuple
    size: int

    @property
    def names(self) -> tuple:
        return tuple(r[0] for r in self.ranges)


@dataclass(frozen=True)
class Study:
    """A named study: sampler, seed, the two boxes and the free dimensional choices.

    Attributes
    ----------
    name : str
    sampler : {"sobol", "lhs", "grid"}
    seed : int
    impulse : Box or None
        Box in (Pi1, Pi2, Pi3).
    restitution : Box or None
        Box in (X, Y).
    mapping : dict
        R_eff [m], v0 [m/s], gamma [J/m^2] for impulse points; R_eff [m],
        m_eff [kg], A [s] for restitution points.
    """

    name: str
    sampler: str
    seed: int
    impulse: Box | None
    restitution: Box | None
    mapping: dict = field(default_factory=lambda: dict(DEFAULT_MAPPING))

    @classmethod
    def from_config(cls, name: str, cfg: dict) -> "Study":
        """Build from the ``studies.<name>`` config block, checking what the schema cannot."""
        key = f"studies.{name}"
        sampler = cfg.get("sampler", "sobol")
        if sampler not in SAMPLERS:
            raise DesignError(f"{key}.sampler = {sampler!r} is unknown; allowed: {SAMPLERS}")
        boxes = {}
        for part, inputs in (("impulse", IMPULSE_INPUTS), ("restitution", RESTITUTION_INPUTS)):
            block = cfg.get(part)
            if block is None:
                boxes[part] = None
                continue
            size = block.get("size")
            if not isinstance(size, int) or isinstance(size, bool) or size < 1:
                raise DesignError(f"{key}.{part}.size = {size!r}; allowed: an integer >= 1")
            rng = block.get("ranges", {})
            missing = [n for n in inputs if n not in rng]
            extra = [n for n in rng if n not in inputs]
            if missing or extra:
                raise DesignError(f"{key}.{part}.ranges must name exactly {inputs}; missing {missing}, unknown {extra}")
            ranges = []
            for n in inputs:
                lo, hi = _check_range(f"{key}.{part}.ranges.{n}", rng[n])
                ranges.append((n, lo, hi))
            boxes[part] = Box(tuple(ranges), size)
        if boxes["impulse"] is None and boxes["restitution"] is None:
            raise DesignError(f"{key} needs an 'impulse' or a 'restitution' block")
        mapping = dict(DEFAULT_MAPPING)
        for k, v in cfg.get("mapping", {}).items():
            if k not in DEFAULT_MAPPING:
                raise DesignError(f"{key}.mapping.{k} is unknown; allowed: {sorted(DEFAULT_MAPPING)}")
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise DesignError(f"{key}.mapping.{k} = {v!r}; allowed: a finite number > 0")
            mapping[k] = float(v)
        return cls(name, sampler, int(cfg.get("seed", 0)), boxes["impulse"], boxes["restitution"], mapping)

    def n_points(self) -> int:
        """Total number of design points (both boxes)."""
        return sum(_box_size(b, self.sampler) for b in (self.impulse, self.restitution) if b is not None)

    def table(self) -> pd.DataFrame:
        """All design points with their groups and dimensional inputs.

        Returns
        -------
        pandas.DataFrame
            One row per point, ordered impulse box first; columns ``point``
            (0..n-1), ``design`` ("impulse" or "restitution"), R_eff [m],
            m_eff [kg], E_eff [Pa], gamma [J/m^2], A [s], v0 [m/s], the
            groups Pi1, Pi2, Pi3, X, Y (Pi2, Pi3 = inf where gamma = 0) and
            the integrator parameters g, beta (:mod:`cohesive.physics.scaling`).
        """
        parts = []
        if self.impulse is not None:
            u = sample(self.impulse, self.sampler, self.seed)
            pi = dict(zip(self.impulse.names, u.T))
            dim = groups.from_impulse_groups(
                pi["Pi1"], pi["Pi2"], pi["Pi3"], self.mapping["R_eff"], self.mapping["v0"], self.mapping["gamma"]
            )
            parts.append(_frame("impulse", dim))
        if self.restitution is not None:
            # a different seed stream, so that the two boxes are not the same Sobol points
            u = sample(self.restitution, self.sampler, self.seed + 1)
            xy = dict(zip(self.restitution.names, u.T))
            dim = groups.from_restitution_groups(
                xy["X"], xy["Y"], self.mapping["R_eff"], self.mapping["m_eff"], self.mapping["A"]
            )
            dim["gamma"] = np.zeros_like(dim["R_eff"])
            parts.append(_frame("restitution", dim))
        df = pd.concat(parts, ignore_index=True)
        df.insert(0, "point", np.arange(len(df), dtype=np.int64))
        return add_groups(df)


def _check_range(key: str, value) -> tuple:
    if not (isinstance(value, (list, tuple)) and len(value) == 2):
        raise DesignError(f"{key} = {value!r}; allowed: [low, high]")
    lo, hi = value
    for v in (lo, hi):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise DesignError(f"{key} = {value!r}; allowed: two finite numbers")
    if not lo > 0:
        raise DesignError(f"{key} = {value!r}: low must be > 0 (log-uniform sampling)")
    if not hi > lo:
        raise DesignError(f"{key} = {value!r}: inverted or empty range, need low < high")
    return float(lo), float(hi)


def _box_size(box: Box, sampler: str) -> int:
    return box.size ** len(box.ranges) if sampler == "grid" else box.size


def sample(box: Box, sampler: str, seed: int) -> np.ndarray:
    """Log-uniform points in ``box``, shape (n, d); deterministic for a given seed.

    ``grid`` takes ``box.size`` points per axis (endpoints included, C order);
    ``sobol`` uses a scrambled Sobol sequence (best balance for sizes that are
    powers of two) and ``lhs`` a Latin hypercube.
    """
    from scipy.stats import qmc  # imported here: scipy.stats costs ~1 s, most jobs never sample

    d = len(box.ranges)
    if sampler == "grid":
        axes = [np.linspace(0.0, 1.0, box.size) if box.size > 1 else np.array([0.5]) for _ in range(d)]
        u = np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")], axis=1)
    elif sampler == "sobol":
        with warnings.catch_warnings():
            # non-power-of-two sizes lose the balance property; acceptable, not an error
            warnings.simplefilter("ignore", UserWarning)
            u = qmc.Sobol(d, scramble=True, rng=seed).random(box.size)
    elif sampler == "lhs":
        u = qmc.LatinHypercube(d, rng=seed).random(box.size)
    else:
        raise DesignError(f"sampler = {sampler!r} is unknown; allowed: {SAMPLERS}")
    lo = np.array([r[1] for r in box.ranges])
    hi = np.array([r[2] for r in box.ranges])
    # clip: exp(log(hi)) may round one ulp past hi, and a grid's corners are the range ends
    return np.clip(np.exp(np.log(lo) + u * np.log(hi / lo)), lo, hi)


def _frame(design: str, dim: dict) -> pd.DataFrame:
    n = max(np.asarray(v).size for v in dim.values())
    cols = {"design": [design] * n}
    for k in ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0"):
        cols[k] = np.broadcast_to(np.asarray(dim[k], dtype=float), (n,)).copy()
    return pd.DataFrame(cols)


def add_groups(df: pd.DataFrame) -> pd.DataFrame:
    """Add Pi1, Pi2, Pi3, X, Y, g, beta, kappa columns computed from the dimensional ones."""
    R, m, E, gam, A, v = (df[k].to_numpy(float) for k in ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0"))
    with np.errstate(divide="ignore"):
        df["Pi1"], df["Pi2"], df["Pi3"] = groups.impulse_groups(R, m, E, gam, A, v)
    df["X"], df["Y"] = groups.restitution_groups(R, m, E, A, v)
    df["g"] = scaling.adhesion_parameter(R, m, E, gam, v)
    df["beta"] = scaling.damping_parameter(R, m, E, A, v)
    df["kappa"] = scaling.viscoelastic_kappa(R, m, E, A, v)
    return df


# --------------------------------------------------------------------------
# The paper's Section 6 grid
# --------------------------------------------------------------------------
#: Section 6: ice crystals, identical particles
SECTION6 = {"density": 1000.0, "youngs_modulus": 7.0e9, "poisson_ratio": 0.25,
            "R_eff": (0.01, 0.02), "v0": (0.002, 0.05), "A": (1e-4, 1e-5)}


def section6_pairs() -> list:
    """(R* [m], m* [kg], E* [Pa]) of the Section 6 pairs: identical spheres of radius 2 R*."""
    out = []
    for R in SECTION6["R_eff"]:
        p = identical_pair(2.0 * R, SECTION6["density"], SECTION6["youngs_modulus"], SECTION6["poisson_ratio"])
        out.append((p.R_eff, p.m_eff, p.E_eff))
    return out


def section6_grid(gammas) -> pd.DataFrame:
    """The Section 6 grid (R*, v0, A) x gamma [J/m^2] as a design table (``design`` = "section6")."""
    rows = []
    for R, m, E in section6_pairs():
        for v in SECTION6["v0"]:
            for A in SECTION6["A"]:
                for gam in gammas:
                    rows.append((R, m, E, float(gam), A, v))
    df = pd.DataFrame(rows, columns=["R_eff", "m_eff", "E_eff", "gamma", "A", "v0"])
    df.insert(0, "design", "section6")
    df.insert(0, "point", np.arange(len(df), dtype=np.int64))
    return add_groups(df)


def section6_ranges(gamma_min: float, gamma_max: float = 1.0) -> dict:
    """Ranges of Pi1, Pi2, Pi3, X, Y spanned by the Section 6 grid for gamma in [gamma_min, gamma_max].

    gamma -> 0 sends Pi2 and Pi3 to infinity, so a lower bound is needed.
    """
    df = section6_grid([gamma_min, gamma_max])
    return {k: (float(df[k].min()), float(df[k].max())) for k in ("Pi1", "Pi2", "Pi3", "X", "Y")}


# --------------------------------------------------------------------------
# Random Pi samples for benchmarks and stress studies
# --------------------------------------------------------------------------
def random_pi_sample(n: int, seed: int, log10_lo, log10_hi, R_eff: float = 0.01, v0: float = 0.05,
                     gamma: float = 0.3) -> pd.DataFrame:
    """``n`` seeded log-uniform (Pi1, Pi2, Pi3) with log10(Pi) in [log10_lo, log10_hi], as dimensional inputs.

    The outputs depend on the Pi groups only, so R* [m], v0 [m/s] and
    gamma [J/m^2] are fixed freely and m*, E*, A follow from the groups.

    Returns
    -------
    pandas.DataFrame
        ``R_eff, m_eff, E_eff, gamma, A, v0`` (SI) and ``Pi1, Pi2, Pi3``.
    """
    rng = np.random.default_rng(seed)
    P = 10 ** rng.uniform(log10_lo, log10_hi, (n, 3))
    d = groups.from_impulse_groups(P[:, 0], P[:, 1], P[:, 2], R_eff, v0, gamma)
    out = pd.DataFrame({k: np.broadcast_to(d[k], (n,)).astype(float) for k in ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")})
    out["Pi1"], out["Pi2"], out["Pi3"] = P[:, 0], P[:, 1], P[:, 2]
    return out

